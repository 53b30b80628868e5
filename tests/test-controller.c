/* Built-in controllers, wheel distribution, sensors and the RNG. */
#include "umbra/controller.h"
#include "umbra/ode.h"
#include "umbra/rigidbody.h"
#include "umbra/sensors.h"
#include "umbra/vecmath.h"
#include "testutil.h"

#include <string.h>

/* The least-norm distribution reproduces the demanded body torque. */
static void test_distribute(void)
{
	const double s = 1.0 / sqrt(3.0);
	const double axes[4][3] = { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, { s, s, s } };
	const double demand[3] = { 0.01, -0.02, 0.005 };
	double tau[4], body[3] = { 0, 0, 0 };
	g_assert_cmpint(umb_ctrl_wheel_distribute(axes, 4, demand, tau), ==, 0);
	for (int k = 0; k < 4; k++)
		umb_v3_axpy(body, body, -tau[k], axes[k]);
	for (int i = 0; i < 3; i++)
		umb_assert_abs(body[i], demand[i], 1e-15, "body torque from wheels");
	/* two wheels cannot give a torque about z: reported */
	g_assert_cmpint(umb_ctrl_wheel_distribute(axes, 2, demand, tau), ==, -1);
}

struct loop {
	struct umb_rb_body body;
	struct umb_rb_loads loads;
};

static int rhs(double t, const double *y, double *dy, void *p)
{
	struct loop *l = p;
	return umb_rb_deriv(&l->body, &l->loads, NULL, NULL, t, y, dy);
}

/* Quaternion PD slew of 40 deg with three orthogonal wheels.  Near the
 * target each axis obeys I theta'' + kd theta' + (kp/2) theta = 0 (dq_v is
 * half the rotation vector; Wie sec. 7.3.1), here overdamped with a slowest
 * pole of about kp / (2 kd) = 0.083 /s, so after 300 s (25 time constants)
 * the error is far below 1e-5 rad; the total angular momentum stays zero
 * because no external torque acts. */
static void test_quat_pd_slew(void)
{
	const double I[3][3] = { { 10, 0, 0 }, { 0, 12, 0 }, { 0, 0, 8 } };
	struct umb_wheel w[3] = { { { 1, 0, 0 }, 0.01, 0, 0 }, { { 0, 1, 0 }, 0.01, 0, 0 }, { { 0, 0, 1 }, 0.01, 0, 0 } };
	struct loop l;
	struct umb_ode ode;
	struct umb_ctrl_builtin c = { UMB_CTRL_QUAT_PD, 1.0, 6.0, 0 };
	const double axis[3] = { 0.48, 0.6, 0.64 };
	double y[16] = { 0 }, dq[4], qc[4], err_rad = 0;
	const double dt = 0.5;

	memset(&l, 0, sizeof l);
	g_assert_cmpint(umb_rb_body_init(&l.body, 100, I, NULL, w, 3, NULL), ==, UMB_OK);
	umb_q_from_axis_angle(y + UMB_RB_Q, axis, 40.0 * M_PI / 180.0);
	g_assert_cmpint(umb_ode_init(&ode, UMB_ODE_RK4, 16, 0.1, 0, 0, NULL), ==, UMB_OK);
	for (int k = 0; k < 600; k++) {
		struct umb_ctrl_input in;
		struct umb_ctrl_output out;
		memset(&in, 0, sizeof in);
		in.abi_version = UMB_CTRL_ABI_VERSION;
		in.size = sizeof in;
		memcpy(in.q_bi_meas, y + UMB_RB_Q, sizeof in.q_bi_meas);
		in.q_valid = 1;
		memcpy(in.w_b_meas_rad_s, y + UMB_RB_W, sizeof in.w_b_meas_rad_s);
		umb_q_identity(in.q_target_bi);
		memcpy(in.inertia_b, I, sizeof I);
		in.n_wheels = 3;
		for (int j = 0; j < 3; j++) {
			in.wheel_momentum_Nms[j] = y[UMB_RB_HW + j];
			memcpy(in.wheel_axis_b[j], w[j].axis_b, sizeof w[j].axis_b);
		}
		g_assert_cmpint(umb_ctrl_builtin_step(&c, &in, &out), ==, 0);
		memcpy(l.loads.wheel_torque_Nm, out.wheel_torque_Nm, 3 * sizeof(double));
		g_assert_cmpint(umb_ode_advance(&ode, rhs, &l, k * dt, (k + 1) * dt, y, NULL), ==, UMB_OK);
		umb_rb_normalize(y);
	}
	umb_q_identity(qc);
	umb_q_mul(dq, y + UMB_RB_Q, qc);
	err_rad = 2.0 * asin(fmin(1.0, sqrt(dq[1] * dq[1] + dq[2] * dq[2] + dq[3] * dq[3])));
	umb_assert_abs(err_rad, 0, 1e-5, "attitude error after 300 s");
	double h[3];
	umb_rb_momentum_b(&l.body, y, h);
	umb_assert_abs(umb_v3_norm(h), 0, 1e-12, "total momentum stays zero");
	umb_ode_finish(&ode);
}

/* Rate damping: torque opposes the rate. */
static void test_rate_damping(void)
{
	struct umb_ctrl_builtin c = { UMB_CTRL_RATE_DAMP, 0, 2.0, 0.05 };
	struct umb_ctrl_input in;
	struct umb_ctrl_output out;
	memset(&in, 0, sizeof in);
	in.w_b_meas_rad_s[0] = 0.01;
	in.w_b_meas_rad_s[2] = -0.1;
	g_assert_cmpint(umb_ctrl_builtin_step(&c, &in, &out), ==, 0);
	/* no wheels: ideal torque, limited to 0.05 N m along -w */
	double n = umb_v3_norm(out.torque_b_Nm);
	umb_assert_rel(n, 0.05, 1e-14, "torque limit");
	g_assert_cmpfloat(umb_v3_dot(out.torque_b_Nm, in.w_b_meas_rad_s), <, 0);
}

/* xoshiro256**: from state {1,2,3,4} the first output is rotl(2*5, 7)*9 =
 * 11520 (by the definition, Blackman & Vigna 2018); the normal generator has
 * mean 0 and variance 1 (1e5 samples: 5-sigma bounds 0.016 and 0.022). */
static void test_rng(void)
{
	struct umb_rng r = { { 1, 2, 3, 4 }, 0, 0 };
	g_assert_cmpuint(umb_rng_next(&r), ==, 11520u);
	umb_rng_seed(&r, 42);
	double s1 = 0, s2 = 0;
	const int n = 100000;
	for (int i = 0; i < n; i++) {
		double x = umb_rng_normal(&r);
		s1 += x;
		s2 += x * x;
	}
	umb_assert_abs(s1 / n, 0, 0.016, "normal mean");
	umb_assert_abs(s2 / n, 1, 0.022, "normal variance");
	/* same seed, same sequence */
	struct umb_rng a, b;
	umb_rng_seed(&a, 7);
	umb_rng_seed(&b, 7);
	for (int i = 0; i < 100; i++)
		g_assert_cmpuint(umb_rng_next(&a), ==, umb_rng_next(&b));
}

/* Sensors: zero noise gives the truth; eclipse invalidates the Sun sensor. */
static void test_sensors(void)
{
	struct umb_rng r;
	struct umb_gyro g = { 0, { 1e-4, 0, 0 }, 0, { 0 } };
	struct umb_star_tracker st = { 0 };
	struct umb_sun_sensor ss = { 0, 0.5 };
	const double w[3] = { 0.1, 0.2, 0.3 }, q[4] = { 0.5, 0.5, 0.5, 0.5 }, sun[3] = { 0, 0, 2 };
	double wm[3], qm[4], sm[3];
	umb_rng_seed(&r, 1);
	umb_gyro_init(&g);
	umb_gyro_measure(&g, &r, w, 0.1, wm);
	umb_assert_abs(wm[0], 0.1001, 1e-15, "gyro bias");
	umb_star_tracker_measure(&st, &r, q, qm);
	for (int i = 0; i < 4; i++)
		umb_assert_abs(qm[i], q[i], 1e-15, "star tracker without noise");
	g_assert_cmpint(umb_sun_sensor_measure(&ss, &r, sun, 1.0, sm), ==, 1);
	umb_assert_abs(sm[2], 1, 1e-15, "unit sun vector");
	g_assert_cmpint(umb_sun_sensor_measure(&ss, &r, sun, 0.2, sm), ==, 0);
	/* star tracker noise statistics: 1e4 samples at 1e-4 rad */
	struct umb_star_tracker st2 = { 1e-4 };
	double s2 = 0;
	for (int i = 0; i < 10000; i++) {
		double qq[4], qc[4], dq[4];
		umb_star_tracker_measure(&st2, &r, q, qq);
		umb_q_conj(qc, q);
		umb_q_mul(dq, qq, qc);
		s2 += 4 * dq[1] * dq[1];
	}
	umb_assert_rel(sqrt(s2 / 10000), 1e-4, 0.05, "star tracker noise sigma");
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/controller/distribute", test_distribute);
	g_test_add_func("/controller/quat-pd-slew", test_quat_pd_slew);
	g_test_add_func("/controller/rate-damping", test_rate_damping);
	g_test_add_func("/sensors/rng", test_rng);
	g_test_add_func("/sensors/models", test_sensors);
	return g_test_run();
}
