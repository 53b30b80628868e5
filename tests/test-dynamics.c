/* Rigid-body dynamics with wheels and the integrators, against analytic answers. */
#include "umbra/ode.h"
#include "umbra/rigidbody.h"
#include "umbra/vecmath.h"
#include "testutil.h"

#include <string.h>

struct ctx {
	const struct umb_rb_body *body;
	struct umb_rb_loads loads;
};

static int rhs(double t, const double *y, double *dy, void *p)
{
	struct ctx *c = p;
	return umb_rb_deriv(c->body, &c->loads, NULL, NULL, t, y, dy);
}

static void inertial_momentum(const struct umb_rb_body *b, const double *y, double h_i[3])
{
	double h_b[3], m[3][3];
	umb_rb_momentum_b(b, y, h_b);
	umb_q_to_dcm(m, y + UMB_RB_Q);
	umb_m3t_mul_v3(h_i, m, h_b); /* h_i = dcm_bi^T h_b */
}

/* Torque-free asymmetric body, DOPRI5(4) at rtol 1e-13: kinetic energy and
 * the inertial angular-momentum vector are invariants of the exact solution
 * (Euler's equations); 1e-10 relative over 10,000 s is the bound and
 * leaves margin for round-off accumulated over ~1e5 steps. */
static void test_torque_free(void)
{
	const double I[3][3] = { { 10, 0.5, -0.2 }, { 0.5, 14, 0.3 }, { -0.2, 0.3, 20 } };
	struct umb_rb_body body;
	struct umb_ode ode;
	struct ctx c = { &body };
	double y[13] = { 7e6, 0, 0, 0, 7.5e3, 0, 1, 0, 0, 0, 0.05, -0.02, 0.1 };
	double h0[3], h1[3], e0, e1, worst_e = 0, worst_h = 0;

	g_assert_cmpint(umb_rb_body_init(&body, 100, I, NULL, NULL, 0, NULL), ==, UMB_OK);
	g_assert_cmpint(umb_ode_init(&ode, UMB_ODE_DOPRI54, 13, 1.0, 1e-13, 1e-16, NULL), ==, UMB_OK);
	e0 = umb_rb_energy(&body, y);
	inertial_momentum(&body, y, h0);
	for (int k = 0; k < 100; k++) {
		g_assert_cmpint(umb_ode_advance(&ode, rhs, &c, 100.0 * k, 100.0 * (k + 1), y, NULL), ==, UMB_OK);
		umb_rb_normalize(y);
		e1 = umb_rb_energy(&body, y);
		inertial_momentum(&body, y, h1);
		worst_e = fmax(worst_e, fabs(e1 / e0 - 1));
		double d[3];
		umb_v3_sub(d, h1, h0);
		worst_h = fmax(worst_h, umb_v3_norm(d) / umb_v3_norm(h0));
	}
	g_test_message("VALIDATION|rigid body, torque-free|energy & momentum invariants|100|%.2e|1e-10|rel", fmax(worst_e, worst_h));
	umb_assert_abs(worst_e, 0, 1e-10, "energy drift over 10,000 s");
	umb_assert_abs(worst_h, 0, 1e-10, "inertial momentum drift over 10,000 s");
	umb_ode_finish(&ode);
}

/* Axisymmetric body: w_z constant and the transverse rate turns at
 * lambda = (I_a - I_t)/I_t w_z in body axes (Euler's equations, e.g. Wie,
 * Space Vehicle Dynamics and Control, sec. 6.4). */
static void test_axisymmetric_precession(void)
{
	const double It = 8, Ia = 12, wz = 0.2, wp = 0.03;
	const double I[3][3] = { { It, 0, 0 }, { 0, It, 0 }, { 0, 0, Ia } };
	const double lambda = (Ia - It) / It * wz;
	struct umb_rb_body body;
	struct umb_ode ode;
	struct ctx c = { &body };
	double y[13] = { 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, wp, 0, wz };
	double worst = 0;

	g_assert_cmpint(umb_rb_body_init(&body, 1, I, NULL, NULL, 0, NULL), ==, UMB_OK);
	g_assert_cmpint(umb_ode_init(&ode, UMB_ODE_DOPRI54, 13, 0.5, 1e-12, 1e-15, NULL), ==, UMB_OK);
	for (int k = 1; k <= 50; k++) {
		double t = 20.0 * k;
		g_assert_cmpint(umb_ode_advance(&ode, rhs, &c, t - 20, t, y, NULL), ==, UMB_OK);
		worst = fmax(worst, fabs(y[UMB_RB_W] - wp * cos(lambda * t)));
		worst = fmax(worst, fabs(y[UMB_RB_W + 1] - wp * sin(lambda * t)));
		worst = fmax(worst, fabs(y[UMB_RB_W + 2] - wz));
	}
	/* 1e-10 rad/s: rtol 1e-12 on rates of 0.03 rad/s over 1000 s */
	g_test_message("VALIDATION|rigid body, axisymmetric|analytic body-frame precession|150|%.2e|1e-10|rad/s", worst);
	umb_assert_abs(worst, 0, 1e-10, "precession rate error");
	umb_ode_finish(&ode);
}

/* Spinning up a wheel with no external torque: the total angular momentum is
 * conserved (the body counter-rotates), wheel momentum grows as tau t. */
static void test_wheel_spinup(void)
{
	const double I[3][3] = { { 5, 0, 0 }, { 0, 6, 0 }, { 0, 0, 7 } };
	struct umb_wheel w[2] = { { { 0, 0, 1 }, 0.01, 0, 0 }, { { 0.6, 0.8, 0 }, 0.02, 0, 0 } };
	struct umb_rb_body body;
	struct umb_ode ode;
	struct ctx c = { &body };
	double y[15] = { 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0.01, 0.02, -0.01, 0, 0 };
	double h0[3], h1[3], d[3];

	g_assert_cmpint(umb_rb_body_init(&body, 1, I, NULL, w, 2, NULL), ==, UMB_OK);
	c.loads.wheel_torque_Nm[0] = 0.002;
	c.loads.wheel_torque_Nm[1] = -0.001;
	g_assert_cmpint(umb_ode_init(&ode, UMB_ODE_RK4, 15, 0.1, 0, 0, NULL), ==, UMB_OK);
	inertial_momentum(&body, y, h0);
	g_assert_cmpint(umb_ode_advance(&ode, rhs, &c, 0, 100, y, NULL), ==, UMB_OK);
	inertial_momentum(&body, y, h1);
	umb_v3_sub(d, h1, h0);
	/* RK4 at 0.1 s with rates ~0.05 rad/s: truncation ~1e-12 relative */
	umb_assert_abs(umb_v3_norm(d) / umb_v3_norm(h0), 0, 1e-9, "total momentum with wheels");
	umb_assert_rel(y[UMB_RB_HW], 0.2, 1e-12, "wheel 0 momentum = tau t");
	umb_assert_rel(y[UMB_RB_HW + 1], -0.1, 1e-12, "wheel 1 momentum = tau t");
	umb_ode_finish(&ode);
}

static int f(double t, const double *yy, double *dy, void *p)
{
	dy[0] = -yy[0];
	return 0;
}

/* RK4 and DOPRI on y' = -y: known exponential. */
static void test_ode_exponential(void)
{
	struct umb_ode ode;
	double y[1] = { 1 };
	struct umb_err err = { 0 };
	g_assert_cmpint(umb_ode_init(&ode, UMB_ODE_DOPRI54, 1, 0.1, 1e-12, 0, NULL), ==, UMB_OK);
	g_assert_cmpint(umb_ode_advance(&ode, f, NULL, 0, 10, y, &err), ==, UMB_OK);
	umb_assert_rel(y[0], exp(-10.0), 1e-10, "dopri exp(-10)");
	umb_ode_finish(&ode);
	y[0] = 1;
	g_assert_cmpint(umb_ode_init(&ode, UMB_ODE_RK4, 1, 0.01, 0, 0, NULL), ==, UMB_OK);
	g_assert_cmpint(umb_ode_advance(&ode, f, NULL, 0, 1, y, NULL), ==, UMB_OK);
	umb_assert_rel(y[0], exp(-1.0), 1e-10, "rk4 exp(-1)"); /* error ~ h^4/120 */
	g_assert_cmpint(umb_ode_advance(&ode, f, NULL, 1, 1, y, &err), ==, UMB_ERR_INVALID);
	umb_ode_finish(&ode);
}

static void test_bad_body(void)
{
	const double bad[3][3] = { { 1, 0, 0 }, { 0, -1, 0 }, { 0, 0, 1 } };
	const double asym[3][3] = { { 1, 0.5, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
	const double ok[3][3] = { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
	struct umb_wheel big = { { 0, 0, 1 }, 2.0, 0, 0 };
	struct umb_rb_body b;
	struct umb_err err = { 0 };
	memset(&b, 0x5a, sizeof b);
	g_assert_cmpint(umb_rb_body_init(&b, -1, ok, NULL, NULL, 0, &err), ==, UMB_ERR_INVALID);
	g_assert_nonnull(strstr(err.msg, "mass"));
	g_assert_cmpint(umb_rb_body_init(&b, 1, bad, NULL, NULL, 0, &err), ==, UMB_ERR_INVALID);
	g_assert_nonnull(strstr(err.msg, "positive definite"));
	g_assert_cmpint(umb_rb_body_init(&b, 1, asym, NULL, NULL, 0, &err), ==, UMB_ERR_INVALID);
	g_assert_cmpint(umb_rb_body_init(&b, 1, ok, NULL, &big, 1, &err), ==, UMB_ERR_INVALID);
	/* output untouched on failure */
	unsigned char *p = (unsigned char *)&b;
	for (size_t i = 0; i < sizeof b; i++)
		g_assert_cmpint(p[i], ==, 0x5a);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/dynamics/torque-free", test_torque_free);
	g_test_add_func("/dynamics/axisymmetric-precession", test_axisymmetric_precession);
	g_test_add_func("/dynamics/wheel-spinup", test_wheel_spinup);
	g_test_add_func("/dynamics/ode-exponential", test_ode_exponential);
	g_test_add_func("/dynamics/bad-body", test_bad_body);
	return g_test_run();
}
