/* Thrusters (lib/rt/thrusters.c) against known answers:
 *  - impulse = thrust x on-time for a firing at or above the minimum impulse
 *    bit, nothing below it (exact); on-times rounded down to the PWM quantum;
 *    a level above the thrust saturates at the whole step;
 *  - the selection law: for a set of six thrusters (one per torque axis and
 *    sign) the NNLS levels are the unique non-negative solution (1e-12), and
 *    for twelve (six couples) with the force controlled too, random torque
 *    and force commands are met exactly (residual 1e-12) with levels >= 0;
 *  - the torque about the current centre of mass: moving the CoM changes
 *    the torque by -(dr x F) (exact);
 *  - thrust noise: the impulse's relative standard deviation over 20,000
 *    firings is the configured one (2 %), the propellant F t / (Isp g0);
 *  - sets that cannot produce a torque about an axis (or a pure force with
 *    control_force), list lengths that do not match count: errors naming
 *    the keys. */
#include <glib.h>
#include <math.h>
#include <string.h>

#include "testutil.h"
#include "umbra/thrusters.h"
#include "umbra/vecmath.h"

/* Six thrusters, each a torque of 0.5 N m per newton about one axis and sign:
 * +x at (0, +-0.5, 0) for -+z, +y at (0, 0, +-0.5) for -+x, +z at (+-0.5, 0, 0) for -+y. */
static struct umb_thr_config six(void)
{
	struct umb_thr_config c;
	static const double r[18] = { 0, 0.5, 0, 0, -0.5, 0, 0, 0, 0.5, 0, 0, -0.5, 0.5, 0, 0, -0.5, 0, 0 };
	static const double d[18] = { 1, 0, 0, 1, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0, 1, 0, 0, 1 };
	memset(&c, 0, sizeof c);
	for (int k = 0; k < 3 * UMB_THR_MAX; k++)
		c.positions_m[k] = c.directions[k] = NAN;
	memcpy(c.positions_m, r, sizeof r);
	memcpy(c.directions, d, sizeof d);
	c.count = 6;
	c.thrust_N = 1;
	c.isp_s = 220;
	return c;
}

/* The six and their opposites at the same points: six couples. */
static struct umb_thr_config twelve(void)
{
	struct umb_thr_config c = six();
	for (int k = 0; k < 6; k++)
		for (int i = 0; i < 3; i++) {
			c.positions_m[18 + 3 * k + i] = c.positions_m[3 * k + i];
			c.directions[18 + 3 * k + i] = -c.directions[3 * k + i];
		}
	c.count = 12;
	return c;
}

static const double com0[3] = { 0, 0, 0 };

static void test_impulse_mib(void)
{
	struct umb_thr t;
	struct umb_thr_config c = six();
	struct umb_rng rng;
	struct umb_err err = { 0 };
	double u[UMB_THR_MAX] = { 0 }, worst = 0;
	c.min_impulse_bit_Ns = 0.05;
	umb_rng_seed(&rng, 1);
	g_assert_cmpint(umb_thr_init(&t, &c, com0, &err), ==, UMB_OK);
	/* levels from 0 to 0.3 N over a 1 s step: on-time u/F, impulse F t above the MIB */
	for (int k = 0; k <= 300; k++) {
		double level = k * 1e-3, before = t.impulse_Ns;
		u[0] = level;
		umb_thr_fire(&t, &rng, u, 1.0, com0);
		double want = level >= 0.05 - 1e-15 ? level : 0;
		umb_assert_abs(t.on_time_s[0], want, 1e-15, "on-time");
		/* the impulse is read off the running total (up to 45 N s): rounding 1e-14 */
		umb_assert_abs(t.impulse_Ns - before, 1.0 * want, 1e-13, "impulse = thrust x on-time");
		umb_assert_abs(t.force_b[0], want, 1e-15, "step-mean force");
		umb_assert_abs(t.torque_b[2], -0.5 * want, 1e-15, "torque about the CoM");
		worst = fmax(worst, fabs(t.impulse_Ns - before - want));
	}
	g_test_message("VALIDATION|thrusters, minimum impulse bit|impulse = thrust x on-time at or above the MIB (0.05 N s), 0 below|301|%.2e|1e-13|N s",
		       worst);
	/* saturation: 3 N asked of a 1 N thruster over 0.5 s: on the whole step */
	u[0] = 3;
	umb_thr_fire(&t, &rng, u, 0.5, com0);
	g_assert_cmpfloat(t.on_time_s[0], ==, 0.5);
	/* PWM quantum 10 ms: 0.1234 s -> 0.12 s */
	c.pwm_quantum_s = 0.01;
	c.min_impulse_bit_Ns = 0;
	g_assert_cmpint(umb_thr_init(&t, &c, com0, &err), ==, UMB_OK);
	u[0] = 0.1234;
	umb_thr_fire(&t, &rng, u, 1.0, com0);
	umb_assert_abs(t.on_time_s[0], 0.12, 1e-15, "quantised on-time");
	/* the propellant F t / (Isp g0) */
	umb_assert_rel(t.propellant_kg, 0.12 / (220 * UMB_G0_M_S2), 1e-15, "mass flow");
}

static void test_selection(void)
{
	struct umb_thr t;
	struct umb_thr_config c = six();
	struct umb_rng rng;
	struct umb_err err = { 0 };
	double u[UMB_THR_MAX], worst = 0;
	umb_rng_seed(&rng, 2);
	g_assert_cmpint(umb_thr_init(&t, &c, com0, &err), ==, UMB_OK);
	for (int n = 0; n < 200; n++) {
		double tau[3];
		for (int i = 0; i < 3; i++)
			tau[i] = umb_rng_normal(&rng) * 0.1;
		double res = umb_thr_select(&t, tau, NULL, com0, u);
		g_assert_cmpfloat(res, <, 1e-12);
		/* unique: 2 |tau_i| on the thruster of axis i and sign */
		for (int i = 0; i < 3; i++) {
			int on = (i == 2 ? 0 : i == 0 ? 2 : 4) + (tau[i] > 0);
			umb_assert_abs(u[on], 2 * fabs(tau[i]), 1e-12, "NNLS level");
			umb_assert_abs(u[on ^ 1], 0, 1e-12, "opposite thruster off");
			worst = fmax(worst, fabs(u[on] - 2 * fabs(tau[i])));
		}
	}
	g_test_message("VALIDATION|thrusters, selection law (NNLS)|unique non-negative levels of a 6-thruster set|200|%.2e|1e-12|N",
		       worst);
	/* twelve, torque and force together */
	c = twelve();
	c.control_force = 1;
	g_assert_cmpint(umb_thr_init(&t, &c, com0, &err), ==, UMB_OK);
	worst = 0;
	for (int n = 0; n < 200; n++) {
		double tau[3], f[3];
		for (int i = 0; i < 3; i++) {
			tau[i] = umb_rng_normal(&rng) * 0.1;
			f[i] = umb_rng_normal(&rng) * 0.1;
		}
		double res = umb_thr_select(&t, tau, f, com0, u);
		g_assert_cmpfloat(res, <, 1e-12);
		worst = fmax(worst, res);
		for (int k = 0; k < 12; k++)
			g_assert_cmpfloat(u[k], >=, 0);
	}
	g_test_message("VALIDATION|thrusters, selection law (NNLS)|12 thrusters, torque and force met exactly|200|%.2e|1e-12|N, N m",
		       worst);
	/* a CoM shifted by dr: the torque changes by -(dr x F) */
	struct umb_rng r2;
	umb_rng_seed(&r2, 3);
	c = six();
	g_assert_cmpint(umb_thr_init(&t, &c, com0, &err), ==, UMB_OK);
	for (int k = 0; k < 6; k++)
		u[k] = 0.1 * (k + 1);
	umb_thr_fire(&t, &r2, u, 1.0, com0);
	double t0[3], f0[3], dr[3] = { 0.05, -0.02, 0.1 }, dt[3];
	umb_v3_copy(t0, t.torque_b);
	umb_v3_copy(f0, t.force_b);
	umb_thr_fire(&t, &r2, u, 1.0, dr);
	umb_v3_cross(dt, dr, f0);
	for (int i = 0; i < 3; i++)
		umb_assert_abs(t.torque_b[i], t0[i] - dt[i], 1e-15, "torque about the moved CoM");
}

static void test_noise(void)
{
	struct umb_thr t;
	struct umb_thr_config c = six();
	struct umb_rng rng;
	double u[UMB_THR_MAX] = { 0.2 }, sum = 0, sum2 = 0;
	const int N = 20000;
	c.thrust_noise = 0.03;
	umb_rng_seed(&rng, 4);
	g_assert_cmpint(umb_thr_init(&t, &c, com0, NULL), ==, UMB_OK);
	for (int n = 0; n < N; n++) {
		double before = t.impulse_Ns;
		umb_thr_fire(&t, &rng, u, 1.0, com0);
		double i = (t.impulse_Ns - before) / 0.2 - 1;
		sum += i;
		sum2 += i * i;
	}
	umb_assert_rel(sqrt(sum2 / N - (sum / N) * (sum / N)), 0.03, 0.02, "relative thrust noise");
	umb_assert_abs(sum / N, 0, 5 * 0.03 / sqrt(N), "thrust noise mean");
}

static void test_bad(void)
{
	struct umb_thr t;
	struct umb_thr_config c = six();
	struct umb_err err = { 0 };
	/* five of the six: no torque about +y (the sixth's axis and sign) */
	c.count = 5;
	for (int k = 15; k < 18; k++)
		c.positions_m[k] = c.directions[k] = NAN;
	g_assert_cmpint(umb_thr_init(&t, &c, com0, &err), ==, UMB_ERR_INVALID);
	g_assert_nonnull(strstr(err.msg, "positions_m, directions: the 5 thrusters cannot produce a torque along +y"));
	/* the six with the force controlled: no pure force */
	c = six();
	c.control_force = 1;
	g_assert_cmpint(umb_thr_init(&t, &c, com0, &err), ==, UMB_ERR_INVALID);
	g_assert_nonnull(strstr(err.msg, "cannot produce"));
	/* list lengths */
	c = six();
	c.count = 7;
	g_assert_cmpint(umb_thr_init(&t, &c, com0, &err), ==, UMB_ERR_INVALID);
	g_assert_nonnull(strstr(err.msg, "positions_m: 18 numbers for 7 thrusters"));
	c = six();
	c.directions[3] = c.directions[4] = c.directions[5] = 0;
	g_assert_cmpint(umb_thr_init(&t, &c, com0, &err), ==, UMB_ERR_INVALID);
	g_assert_nonnull(strstr(err.msg, "directions: thruster 2 has a zero direction"));
}

/* The component's step: a command beyond the thrust scales the whole selection (the
 * torque keeps its direction; clipping each thruster alone turns it), and the impulse
 * channel counts the firings integrated up to the row's time: a row's own firing (of the
 * step that starts there) shows in the next row. */
static void test_component_limit(void)
{
	struct umb_thr_config c = six();
	struct umb_thr t;
	struct umb_rb_body body;
	struct umb_comp_setup setup;
	struct umb_comp_io io;
	struct umb_ctrl_output cmd;
	struct umb_rng rng;
	struct umb_err err = { 0 };
	const double I[3][3] = { { 10, 0, 0 }, { 0, 10, 0 }, { 0, 0, 10 } };
	double tb[3] = { 0, 0, 0 }, fb[3] = { 0, 0, 0 }, cross[3];

	g_assert_cmpint(umb_rb_body_init(&body, 100, I, com0, NULL, 0, &err), ==, UMB_OK);
	memset(&setup, 0, sizeof setup);
	setup.body = &body;
	umb_v3_copy(setup.com_sys_b, body.com_b);
	setup.dt_s = 1;
	memset(&t, 0, sizeof t);
	g_assert_cmpint(umb_thrusters_type.init(&t, &c, &setup, &err), ==, UMB_OK);
	umb_rng_seed(&rng, 1);
	memset(&io, 0, sizeof io);
	memset(&cmd, 0, sizeof cmd);
	io.dt_s = 1;
	io.body = &body;
	io.cmd = &cmd;
	io.torque_b = tb;
	io.force_b = fb;
	/* 3 N m about x and 0.5 about y: levels 6 N and 1 N for 1 N thrusters */
	umb_v3_set(cmd.torque_b_Nm, 3, 0.5, 0);
	umb_thrusters_type.step(&t, &io, &rng);
	umb_v3_cross(cross, t.torque_b, cmd.torque_b_Nm);
	g_test_message("commanded (3, 0.5, 0) N m: thrusters give (%.6g, %.6g, %.6g) N m", t.torque_b[0], t.torque_b[1],
		       t.torque_b[2]);
	umb_assert_abs(umb_v3_norm(cross) / (umb_v3_norm(t.torque_b) * umb_v3_norm(cmd.torque_b_Nm)), 0, 1e-15,
		       "saturated torque along the command");
	umb_assert_rel(t.torque_b[0], 0.5, 1e-15, "the largest level at the thrust: 1 N x 0.5 m");
	umb_assert_rel(t.torque_b[1], 0.5 / 6, 1e-15, "the other scaled by 1/6");
	for (int i = 0; i < 3; i++)
		umb_assert_abs(t.residual_b[i], cmd.torque_b_Nm[i] - t.torque_b[i], 1e-15, "residual after the limit");
	/* the first row's impulse: nothing integrated yet; the next row has the first firing */
	g_assert_cmpfloat(t.impulse_row_Ns, ==, 0);
	double fired = t.impulse_Ns;
	umb_assert_rel(fired, 1 + 1.0 / 6, 1e-15, "impulse of the first step");
	io.t_s = 1;
	umb_thrusters_type.step(&t, &io, &rng);
	g_assert_cmpfloat(t.impulse_row_Ns, ==, fired);
	umb_assert_rel(t.propellant_row_kg, fired / (220 * 9.80665), 1e-15, "propellant integrated up to the row");
	umb_assert_rel(t.mass_row_kg, 100, 0, "fixed mass (propellant_kg = 0)");
	umb_thrusters_type.finish(&t);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/thrusters/impulse-mib-pwm", test_impulse_mib);
	g_test_add_func("/thrusters/selection", test_selection);
	g_test_add_func("/thrusters/noise", test_noise);
	g_test_add_func("/thrusters/bad-config", test_bad);
	g_test_add_func("/thrusters/component-limit", test_component_limit);
	return g_test_run();
}
