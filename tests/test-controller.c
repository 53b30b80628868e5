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


/* quaternion-pd's gyroscopic term is w x H with the total angular momentum
 * H = I w + sum J_k w_rel,k a_k: I (inertia_b) holds the wheels' spin inertia, so the
 * wheels add their momentum relative to the body (adding the absolute h_k would count
 * J_k (a_k . w) twice).  kp = kd = 0 at the target: the body torque is the term alone. */
static void test_gyroscopic_term(void)
{
	const double I[3][3] = { { 20, 0.5, 0 }, { 0.5, 25, 0.2 }, { 0, 0.2, 14 } };
	/* unequal wheels: with equal ones on orthogonal axes the double count J w is along w */
	const double J[3] = { 0.05, 0.02, 0.08 }, w[3] = { 0.1, -0.05, 0.08 }, w_rel[3] = { 300, -150, 40 };
	struct umb_ctrl_builtin c = { UMB_CTRL_QUAT_PD, 0, 0, 0 };
	struct umb_ctrl_input in;
	struct umb_ctrl_output out;
	double H[3], want[3], body[3] = { 0, 0, 0 };
	memset(&in, 0, sizeof in);
	in.abi_version = UMB_CTRL_ABI_VERSION;
	in.size = sizeof in;
	umb_q_identity(in.q_bi_meas);
	umb_q_identity(in.q_target_bi);
	in.q_valid = 1;
	memcpy(in.w_b_meas_rad_s, w, sizeof w);
	memcpy(in.inertia_b, I, sizeof I);
	in.n_wheels = 3;
	for (int k = 0; k < 3; k++) {
		in.wheel_axis_b[k][k] = 1;
		in.wheel_speed_rad_s[k] = w_rel[k];
		in.wheel_inertia_kgm2[k] = J[k];
		in.wheel_momentum_Nms[k] = J[k] * (w_rel[k] + w[k]);
	}
	g_assert_cmpint(umb_ctrl_builtin_step(&c, &in, &out), ==, 0);
	umb_m3_mul_v3(H, I, w);
	for (int k = 0; k < 3; k++)
		H[k] += J[k] * w_rel[k];
	umb_v3_cross(want, w, H);
	for (int k = 0; k < 3; k++)
		umb_v3_axpy(body, body, -out.wheel_torque_Nm[k], in.wheel_axis_b[k]);
	for (int i = 0; i < 3; i++)
		umb_assert_abs(body[i], want[i], 1e-15, "w x (I w + sum J w_rel a)");
}

/* x = a^-1 y by the adjugate (a regular 3x3) */
static void solve3_cramer(const double a[3][3], const double y[3], double x[3])
{
	double c[3][3], det;
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			c[j][i] = a[(i + 1) % 3][(j + 1) % 3] * a[(i + 2) % 3][(j + 2) % 3] -
				  a[(i + 1) % 3][(j + 2) % 3] * a[(i + 2) % 3][(j + 1) % 3];
	det = a[0][0] * c[0][0] + a[0][1] * c[1][0] + a[0][2] * c[2][0];
	for (int i = 0; i < 3; i++)
		x[i] = (c[i][0] * y[0] + c[i][1] * y[1] + c[i][2] * y[2]) / det;
}

/* Input of the magnetic-gg law on a circular equatorial orbit: r along x, v along y
 * (orbit rate n about +z inertial), field b, measured rate w, attitude q. */
static void gg_input(struct umb_ctrl_input *in, const double I[3][3], const double q[4], const double w[3],
		     const double b[3])
{
	const double r = 7e6, n = sqrt(3.986004418e14 / (r * r * r));
	memset(in, 0, sizeof *in);
	in->abi_version = UMB_CTRL_ABI_VERSION;
	in->size = sizeof *in;
	in->dt_s = 0.5;
	memcpy(in->q_bi_meas, q, 4 * sizeof *q);
	in->q_valid = 1;
	memcpy(in->w_b_meas_rad_s, w, 3 * sizeof *w);
	memcpy(in->b_b_T, b, 3 * sizeof *b);
	umb_v3_set(in->r_i_m, r, 0, 0);
	umb_v3_set(in->v_i_m_s, 0, n * r, 0);
	memcpy(in->inertia_b, I, 9 * sizeof(double));
}

/* The magnetic-gg law (umbra/controller.h):
 *  - with an isotropic inertia its dipole is the cross-product law m = (B x T) / |B|^2
 *    (Wisniewski 1996) to rounding, and m . B = 0;
 *  - with a boom inertia (I_z = I_x / 300) it is the least-squares dipole: no dipole
 *    normal to B gives an angular acceleration closer to the demand (checked against
 *    2,000 perturbed dipoles), and it is closer than the plain law's;
 *  - the switch: B-dot (m = -k dB/dt) while the boom axis turns relative to the orbit
 *    frame faster than the threshold, pointing below it, B-dot again above twice it; a
 *    spin about the boom alone does not hold it in B-dot;
 *  - gg_direction nearest latches the vertical the boom is nearer to. */
static void test_magnetic_gg(void)
{
	const double iso[3][3] = { { 5, 0, 0 }, { 0, 5, 0 }, { 0, 0, 5 } };
	const double boom[3][3] = { { 17.5, 0.1, 0 }, { 0.1, 17.4, 0.02 }, { 0, 0.02, 0.058 } };
	const double b[3] = { 2e-5, -1.2e-5, 3.1e-5 }, axis[3] = { 0.6, 0.8, 0 };
	const double r = 7e6, n = sqrt(3.986004418e14 / (r * r * r));
	struct umb_ctrl_builtin c;
	struct umb_ctrl_input in;
	struct umb_ctrl_output out;
	double q[4], w[3], up_b[3], w_o_b[3], w_r[3], e[3], tau[3], t[3], m0[3], dcm[3][3];

	/* body 20 deg off the zenith about (0.6, 0.8, 0) from "boom (z) up" at r = +x:
	 * q_bi turns inertial x onto body z */
	double q_up[4], q_off[4], yaxis[3] = { 0, 1, 0 };
	umb_q_from_axis_angle(q_up, yaxis, -M_PI / 2);
	umb_q_from_axis_angle(q_off, axis, 20 * M_PI / 180);
	umb_q_mul(q, q_off, q_up);
	umb_q_to_dcm(dcm, q);
	{
		double rx[3] = { 1, 0, 0 }, h[3] = { 0, 0, n };
		umb_m3_mul_v3(up_b, dcm, rx);
		umb_m3_mul_v3(w_o_b, dcm, h);
	}
	umb_assert_abs(acos(up_b[2]) * 180 / M_PI, 20, 1e-9, "boom 20 deg off the zenith");
	umb_v3_set(w, w_o_b[0] + 1e-4, w_o_b[1] - 2e-4, w_o_b[2] + 3e-4);
	umb_v3_sub(w_r, w, w_o_b);
	memset(&c, 0, sizeof c);
	c.law = UMB_CTRL_MAG_GG;
	c.kbdot_Am2_s_T = 1e6;
	umb_v3_set(c.gg_axis_b, 0, 0, 2); /* normalised by the law */
	c.gg_kp_1_s2 = 4e-6;
	c.gg_kd_1_s = 2e-3;
	c.gg_switch_rate_rad_s = 1e-3;
	/* the demand T = I (kp (a x d) - kd w_r), d the zenith (nearest) */
	{
		double a[3] = { 0, 0, 1 };
		umb_v3_cross(e, a, up_b);
	}
	for (int i = 0; i < 3; i++)
		tau[i] = c.gg_kp_1_s2 * e[i] - c.gg_kd_1_s * w_r[i];

	gg_input(&in, iso, q, w, b);
	g_assert_cmpint(umb_ctrl_builtin_step(&c, &in, &out), ==, 0);
	g_assert_cmpint(c.gg_pointing, ==, 1);
	g_assert_cmpfloat(c.gg_sign, ==, 1.0);
	umb_m3_mul_v3(t, iso, tau);
	umb_v3_cross(m0, b, t);
	umb_v3_scale(m0, m0, 1 / umb_v3_dot(b, b));
	for (int i = 0; i < 3; i++)
		umb_assert_rel(out.mtq_dipole_Am2[i], m0[i], 1e-12, "isotropic inertia: m = (B x T)/|B|^2");
	umb_assert_abs(umb_v3_dot(out.mtq_dipole_Am2, b) / (umb_v3_norm(b) * umb_v3_norm(m0)), 0, 1e-14, "m . B");

	/* the boom: least squares of |I^-1 (m x B) - tau| */
	memset(&c.gg_pointing, 0, sizeof c.gg_pointing);
	gg_input(&in, boom, q, w, b);
	g_assert_cmpint(umb_ctrl_builtin_step(&c, &in, &out), ==, 0);
	g_assert_cmpint(c.gg_pointing, ==, 1);
	{
		struct umb_rng rng;
		double best, plain, mt[3];
		umb_rng_seed(&rng, 5);
		/* angular-acceleration error of a dipole */
#define ACC_ERR(mm, res)                                                                          \
	do {                                                                                      \
		double tq_[3], ac_[3], d_[3];                                                     \
		umb_v3_cross(tq_, mm, b);                                                         \
		solve3_cramer(boom, tq_, ac_);                                  \
		umb_v3_sub(d_, ac_, tau);                                                         \
		res = umb_v3_norm(d_);                                                            \
	} while (0)
		ACC_ERR(out.mtq_dipole_Am2, best);
		umb_m3_mul_v3(t, boom, tau);
		umb_v3_cross(mt, b, t);
		umb_v3_scale(mt, mt, 1 / umb_v3_dot(b, b));
		ACC_ERR(mt, plain);
		g_test_message("boom inertia: acceleration error %.3g rad/s^2 (plain cross-product law %.3g), demand %.3g",
			       best, plain, umb_v3_norm(tau));
		g_assert_cmpfloat(best, <, 0.5 * plain);
		for (int k = 0; k < 2000; k++) {
			double dm[3], bn[3] = { 0, 0, 0 }, p[3], err;
			for (int i = 0; i < 3; i++)
				dm[i] = 1e-3 * umb_v3_norm(out.mtq_dipole_Am2) * umb_rng_normal(&rng);
			umb_v3_normalize(bn, b);
			umb_v3_axpy(dm, dm, -umb_v3_dot(dm, bn), bn);
			umb_v3_add(p, out.mtq_dipole_Am2, dm);
			ACC_ERR(p, err);
			g_assert_cmpfloat(err, >=, best * (1 - 1e-12));
		}
#undef ACC_ERR
	}

	/* the switch and its hysteresis */
	{
		double w_fast[3], b2[3] = { b[0] + 1e-8, b[1], b[2] - 2e-8 };
		memset(&c.gg_pointing, 0, sizeof c.gg_pointing);
		c.have_prev = 0;
		/* across the boom 1.5e-3 rad/s relative to the orbit frame: B-dot */
		umb_v3_set(w_fast, w_o_b[0] + 1.5e-3, w_o_b[1], w_o_b[2]);
		gg_input(&in, boom, q, w_fast, b);
		g_assert_cmpint(umb_ctrl_builtin_step(&c, &in, &out), ==, 0);
		g_assert_cmpint(c.gg_pointing, ==, 0);
		gg_input(&in, boom, q, w_fast, b2);
		g_assert_cmpint(umb_ctrl_builtin_step(&c, &in, &out), ==, 0);
		g_assert_cmpint(c.gg_pointing, ==, 0);
		for (int i = 0; i < 3; i++)
			umb_assert_rel(out.mtq_dipole_Am2[i], -1e6 * (b2[i] - b[i]) / 0.5, 1e-6, "B-dot dipole");
		/* a spin of 0.1 rad/s about the boom alone: pointing */
		double w_spin[3] = { w_o_b[0], w_o_b[1], w_o_b[2] + 0.1 };
		gg_input(&in, boom, q, w_spin, b);
		g_assert_cmpint(umb_ctrl_builtin_step(&c, &in, &out), ==, 0);
		g_assert_cmpint(c.gg_pointing, ==, 1);
		/* 1.5e-3 (between the threshold and twice it): stays pointing; 2.5e-3: B-dot */
		gg_input(&in, boom, q, w_fast, b);
		g_assert_cmpint(umb_ctrl_builtin_step(&c, &in, &out), ==, 0);
		g_assert_cmpint(c.gg_pointing, ==, 1);
		umb_v3_set(w_fast, w_o_b[0], w_o_b[1] + 2.5e-3, w_o_b[2]);
		gg_input(&in, boom, q, w_fast, b);
		g_assert_cmpint(umb_ctrl_builtin_step(&c, &in, &out), ==, 0);
		g_assert_cmpint(c.gg_pointing, ==, 0);
	}

	/* nearest latches the nadir for a boom pointing down; nadir forced on a boom up */
	{
		double q_down[4], xaxis[3] = { 1, 0, 0 }, qd[4];
		umb_q_from_axis_angle(qd, xaxis, M_PI);
		umb_q_mul(q_down, qd, q);
		memset(&c.gg_pointing, 0, sizeof c.gg_pointing);
		gg_input(&in, boom, q_down, w_o_b, b);
		g_assert_cmpint(umb_ctrl_builtin_step(&c, &in, &out), ==, 0);
		g_assert_cmpint(c.gg_pointing, ==, 1);
		g_assert_cmpfloat(c.gg_sign, ==, -1.0);
		c.gg_pointing = 0;
		c.gg_dir = UMB_CTRL_GG_NADIR;
		gg_input(&in, boom, q, w_o_b, b);
		g_assert_cmpint(umb_ctrl_builtin_step(&c, &in, &out), ==, 0);
		g_assert_cmpfloat(c.gg_sign, ==, -1.0);
	}
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/controller/distribute", test_distribute);
	g_test_add_func("/controller/quat-pd-slew", test_quat_pd_slew);
	g_test_add_func("/controller/rate-damping", test_rate_damping);
	g_test_add_func("/controller/magnetic-gg", test_magnetic_gg);
	g_test_add_func("/controller/gyroscopic-term", test_gyroscopic_term);
	g_test_add_func("/sensors/rng", test_rng);
	g_test_add_func("/sensors/models", test_sensors);
	return g_test_run();
}
