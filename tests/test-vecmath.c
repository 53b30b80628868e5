/* Quaternion and DCM convention of docs/conventions.md. */
#include "umbra/vecmath.h"
#include "umbra/status.h"
#include "testutil.h"

/* Known answer: a frame rotated by +90 deg about z sees the inertial x axis
 * along its -y axis.  dcm_bi = Rz(90)^T. */
static void test_frame_rotation(void)
{
	const double z[3] = { 0, 0, 1 }, x_i[3] = { 1, 0, 0 };
	double q_bi[4], x_b[3], m[3][3], x_b2[3];
	umb_q_from_axis_angle(q_bi, z, -M_PI / 2); /* body turned +90 deg: use -angle */
	umb_q_rotate(x_b, q_bi, x_i);
	umb_assert_abs(x_b[0], 0, 1e-15, "x_b[0]");
	umb_assert_abs(x_b[1], -1, 1e-15, "x_b[1]");
	umb_q_to_dcm(m, q_bi);
	umb_m3_mul_v3(x_b2, m, x_i);
	for (int i = 0; i < 3; i++)
		umb_assert_abs(x_b2[i], x_b[i], 1e-15, "dcm vs quaternion");
}

/* q_ci = q_cb (x) q_bi gives the same as applying the two dcms in turn. */
static void test_composition(void)
{
	const double a1[3] = { 0.6, 0, 0.8 }, a2[3] = { 0, 1, 0 }, v[3] = { 0.3, -1.2, 2.0 };
	double q_bi[4], q_cb[4], q_ci[4], m_bi[3][3], m_cb[3][3], m_ci[3][3], r1[3], r2[3], t[3];
	umb_q_from_axis_angle(q_bi, a1, 0.7);
	umb_q_from_axis_angle(q_cb, a2, -1.9);
	umb_q_mul(q_ci, q_cb, q_bi);
	umb_q_to_dcm(m_bi, q_bi);
	umb_q_to_dcm(m_cb, q_cb);
	umb_m3_mul(m_ci, m_cb, m_bi);
	umb_m3_mul_v3(r1, m_ci, v);
	umb_m3_mul_v3(t, m_bi, v);
	umb_m3_mul_v3(r2, m_cb, t);
	umb_q_rotate(t, q_ci, v);
	for (int i = 0; i < 3; i++) {
		umb_assert_abs(r1[i], r2[i], 1e-14, "dcm composition");
		umb_assert_abs(t[i], r2[i], 1e-14, "quaternion composition");
	}
}

/* Round trip dcm -> q -> dcm for the four branches of Shepperd's method. */
static void test_dcm_roundtrip(void)
{
	const double axes[4][3] = { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, { 0.48, 0.6, 0.64 } };
	const double angles[4] = { 3.0, 3.0, 3.0, 0.4 };
	for (int k = 0; k < 4; k++) {
		double q[4], q2[4], m[3][3];
		umb_q_from_axis_angle(q, axes[k], angles[k]);
		umb_q_normalize(q);
		umb_q_to_dcm(m, q);
		umb_dcm_to_q(q2, m);
		for (int i = 0; i < 4; i++)
			umb_assert_abs(q2[i], q[i], 1e-14, "dcm -> q round trip");
	}
}

/* Kinematics: integrating dq/dt = -1/2 w (x) q for a constant rate about z
 * gives dcm_bi = Rz(w t)^T, i.e. the body turns by +w t. */
static void test_kinematics(void)
{
	const double w_b[3] = { 0, 0, 0.1 }, x_i[3] = { 1, 0, 0 };
	double q[4] = { 1, 0, 0, 0 }, x_b[3];
	const double dt = 1e-3;
	for (int n = 0; n < 10000; n++) { /* RK4 */
		double k1[4], k2[4], k3[4], k4[4], t[4];
		umb_q_deriv(k1, q, w_b);
		for (int i = 0; i < 4; i++) t[i] = q[i] + 0.5 * dt * k1[i];
		umb_q_deriv(k2, t, w_b);
		for (int i = 0; i < 4; i++) t[i] = q[i] + 0.5 * dt * k2[i];
		umb_q_deriv(k3, t, w_b);
		for (int i = 0; i < 4; i++) t[i] = q[i] + dt * k3[i];
		umb_q_deriv(k4, t, w_b);
		for (int i = 0; i < 4; i++) q[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
	}
	/* after 10 s at 0.1 rad/s the body has turned 1 rad about z */
	umb_q_rotate(x_b, q, x_i);
	umb_assert_abs(x_b[0], cos(1.0), 1e-12, "x_b[0]");
	umb_assert_abs(x_b[1], -sin(1.0), 1e-12, "x_b[1]");
}

static void test_status(void)
{
	struct umb_err err = { 0 };
	g_assert_cmpint(umb_err_set(&err, UMB_ERR_PARSE, "line %d", 7), ==, UMB_ERR_PARSE);
	umb_err_prefix(&err, "%s: ", "f.txt");
	g_assert_cmpstr(err.msg, ==, "f.txt: line 7");
	g_assert_cmpstr(umb_status_str(UMB_OK), ==, "ok");
	g_assert_cmpint(umb_err_set(NULL, UMB_ERR_IO, "x"), ==, UMB_ERR_IO);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/vecmath/frame-rotation", test_frame_rotation);
	g_test_add_func("/vecmath/composition", test_composition);
	g_test_add_func("/vecmath/dcm-roundtrip", test_dcm_roundtrip);
	g_test_add_func("/vecmath/kinematics", test_kinematics);
	g_test_add_func("/status/messages", test_status);
	return g_test_run();
}
