/* Propellant consumption of the thrusters (lib/rt/thrusters.c, [thrusters]
 * propellant_kg, tank_position_m) against known answers:
 *  - mass properties: taking the propellant (a point mass at the tank) out
 *    of a wet spacecraft built from a dry one by the parallel-axis theorem
 *    gives the dry one back, and half of it the composite of the dry body and
 *    the other half (rounding, 1e-13 of the inertia);
 *  - through umbra sim, far from the Earth (gravity and its gradient below
 *    1e-9 of the thrust acceleration), a pair of thrusters pushing along +x
 *    through the centre of mass: the mass falls as m0 - F t / (Isp g0) (the
 *    mass-flow closed form) and the velocity change is the rocket equation
 *    Isp g0 ln(m0 / m) (Tsiolkovsky) to the step's bound: the mass is held
 *    over each step, so the sum of F dt / m_k exceeds the integral by at
 *    most mdot dt / (2 m) relative; a tank that empties stops the thrust at
 *    m0 - propellant_kg exactly;
 *  - the body rate of a spin about a principal axis stays while the
 *    inertia falls (the expelled mass carries its angular momentum; no jet
 *    damping), which a momentum-keeping mass change would not do;
 *  - bad loads are refused naming [thrusters] propellant_kg;
 *  - a multi-body spacecraft burns its propellant out of the hub. */
#include <glib.h>
#include <glib/gstdio.h>
#include <math.h>
#include <string.h>

#include "testutil.h"
#include "umbra/thrusters.h"
#include "umbra/vecmath.h"

#define G0 9.80665

/* six couples: thrusters 1, 2 along +x at y = +-0.5 (a pure +x force together) */
static const char thr_positions[] =
	"0,0.5,0, 0,-0.5,0, 0,0,0.5, 0,0,-0.5, 0.5,0,0, -0.5,0,0, "
	"0,0.5,0, 0,-0.5,0, 0,0,0.5, 0,0,-0.5, 0.5,0,0, -0.5,0,0";
static const char thr_directions[] =
	"1,0,0, 1,0,0, 0,1,0, 0,1,0, 0,0,1, 0,0,1, -1,0,0, -1,0,0, 0,-1,0, 0,-1,0, 0,0,-1, 0,0,-1";

static struct umb_thr_config twelve(void)
{
	struct umb_thr_config c;
	static const double r[18] = { 0, 0.5, 0, 0, -0.5, 0, 0, 0, 0.5, 0, 0, -0.5, 0.5, 0, 0, -0.5, 0, 0 };
	static const double d[18] = { 1, 0, 0, 1, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0, 1, 0, 0, 1 };
	memset(&c, 0, sizeof c);
	for (int k = 0; k < 3 * UMB_THR_MAX; k++)
		c.positions_m[k] = c.directions[k] = NAN;
	for (int k = 0; k < 18; k++) {
		c.positions_m[k] = c.positions_m[18 + k] = r[k];
		c.directions[k] = d[k];
		c.directions[18 + k] = -d[k];
	}
	c.count = 12;
	c.thrust_N = 1;
	c.isp_s = 220;
	return c;
}

/* inertia of the composite of body (m, I about c) and a point mass mp at r, about their CoM */
static void composite(double m, const double I[3][3], const double c[3], double mp, const double r[3],
		      double *m_out, double I_out[3][3], double c_out[3])
{
	double M = m + mp, dc[3], dr[3];
	for (int i = 0; i < 3; i++)
		c_out[i] = (m * c[i] + mp * r[i]) / M;
	umb_v3_sub(dc, c, c_out);
	umb_v3_sub(dr, r, c_out);
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			I_out[i][j] = I[i][j] + m * ((i == j) * umb_v3_dot(dc, dc) - dc[i] * dc[j]) +
				      mp * ((i == j) * umb_v3_dot(dr, dr) - dr[i] * dr[j]);
	*m_out = M;
}

static void test_mass_properties(void)
{
	struct umb_thr_config c = twelve();
	struct umb_thr t;
	const double dry_I[3][3] = { { 10, 0.3, -0.2 }, { 0.3, 12, 0.1 }, { -0.2, 0.1, 8 } };
	const double dry_c[3] = { 0.02, -0.01, 0.05 }, tank[3] = { 0.1, 0.05, -0.4 };
	double wet_m, wet_I[3][3], wet_c[3], m, I[3][3], cm[3], half_m, half_I[3][3], half_c[3], worst = 0;
	c.propellant_kg = 5;
	memcpy(c.tank_position_m, tank, sizeof tank);
	composite(100, dry_I, dry_c, 5, tank, &wet_m, wet_I, wet_c);
	g_assert_cmpint(umb_thr_init(&t, &c, wet_c, NULL), ==, UMB_OK);
	g_assert_cmpint(umb_thr_set_wet(&t, wet_m, wet_I, wet_c, NULL), ==, UMB_OK);
	/* all burnt: the dry body */
	umb_thr_mass_properties(&t, 5, &m, I, cm);
	umb_assert_rel(m, 100, 1e-15, "dry mass");
	for (int i = 0; i < 3; i++) {
		umb_assert_abs(cm[i], dry_c[i], 1e-15, "dry centre of mass");
		for (int j = 0; j < 3; j++) {
			umb_assert_abs(I[i][j], dry_I[i][j], 1e-13 * 12, "dry inertia");
			worst = fmax(worst, fabs(I[i][j] - dry_I[i][j]) / 12);
		}
	}
	/* half burnt: dry body + 2.5 kg at the tank */
	composite(100, dry_I, dry_c, 2.5, tank, &half_m, half_I, half_c);
	umb_thr_mass_properties(&t, 2.5, &m, I, cm);
	umb_assert_rel(m, half_m, 1e-15, "half-burnt mass");
	for (int i = 0; i < 3; i++) {
		umb_assert_abs(cm[i], half_c[i], 1e-15, "half-burnt centre of mass");
		for (int j = 0; j < 3; j++) {
			umb_assert_abs(I[i][j], half_I[i][j], 1e-13 * 12, "half-burnt inertia");
			worst = fmax(worst, fabs(I[i][j] - half_I[i][j]) / 12);
		}
	}
	g_test_message("VALIDATION|thruster propellant: mass properties|dry body + point mass at the tank (parallel axes), all and half burnt|18|%.2g|1e-13|rel",
		       worst);
	/* a tank heavier than the spacecraft, or one that leaves no rigid body */
	struct umb_err err = { 0 };
	c.propellant_kg = 200;
	g_assert_cmpint(umb_thr_init(&t, &c, wet_c, NULL), ==, UMB_OK);
	g_assert_cmpint(umb_thr_set_wet(&t, wet_m, wet_I, wet_c, &err), ==, UMB_ERR_INVALID);
	g_assert_nonnull(strstr(err.msg, "propellant_kg = 200"));
	c.propellant_kg = 90;
	memcpy(c.tank_position_m, (double[3]){ 0, 0, 3 }, sizeof tank);
	g_assert_cmpint(umb_thr_init(&t, &c, wet_c, NULL), ==, UMB_OK);
	g_assert_cmpint(umb_thr_set_wet(&t, wet_m, wet_I, wet_c, &err), ==, UMB_ERR_INVALID);
	g_assert_nonnull(strstr(err.msg, "not positive definite"));
}

/* Scenario far from the Earth (r = 1e11 m: GM/r^2 = 4e-8 m/s^2), no disturbances. */
static char *write_scenario(const char *dir, const char *name, double duration_s, double step_s,
			    double propellant_kg, const char *tank, const char *force, const char *w_b,
			    const char *inertia)
{
	char *path = g_build_filename(dir, name, NULL);
	char *text = umb_test_strdup_printf_c(
		"[simulation]\nepoch = 2024-06-21T00:00:00\nduration_s = %.17g\nstep_s = %.17g\nintegrator = rk4\nseed = 1\n"
		"[environment]\natmosphere = none\nmagnetic = none\n"
		"[output]\nfile = out.csv\nevery = 1\nchannels = time,v_i,rate_b,thr_mass,thr_propellant,thr_impulse\n"
		"[spacecraft]\nmass_kg = 100\ninertia_kgm2 = %s\ndisturbances = none\n"
		"[orbit]\ntype = state\nr_m = 1e11, 0, 0\nv_m_s = 0, 0, 0\n"
		"[attitude]\ntype = quaternion\nq_bi = 1, 0, 0, 0\nw_b_rad_s = %s\n"
		"[thrusters]\ncount = 12\npositions_m = %s\ndirections = %s\nthrust_N = 10\nisp_s = 200\n"
		"control_force = true\nforce_cmd_b_N = %s\npropellant_kg = %.17g\ntank_position_m = %s\n",
		duration_s, step_s, inertia, w_b, thr_positions, thr_directions, force, propellant_kg, tank);
	g_assert_true(g_file_set_contents(path, text, -1, NULL));
	g_free(text);
	return path;
}

/* Columns of the last row (and of the row at time t_s, if found) of a CSV. */
struct csv_last {
	char **head, **last;
};

static void read_last(const char *path, struct csv_last *c)
{
	char *text = NULL, **lines;
	g_assert_true(g_file_get_contents(path, &text, NULL, NULL));
	lines = g_strsplit(text, "\n", -1);
	c->head = c->last = NULL;
	for (int l = 0; lines[l]; l++) {
		if (!*lines[l] || lines[l][0] == '#')
			continue;
		if (!c->head)
			c->head = g_strsplit(lines[l], ",", -1);
		else {
			g_strfreev(c->last);
			c->last = g_strsplit(lines[l], ",", -1);
		}
	}
	g_assert_nonnull(c->last);
	g_strfreev(lines);
	g_free(text);
}

static double col(const struct csv_last *c, const char *name)
{
	for (int k = 0; c->head[k]; k++)
		if (!strcmp(c->head[k], name))
			return g_ascii_strtod(c->last[k], NULL);
	g_error("no column %s", name);
	return NAN;
}

static void csv_free(struct csv_last *c)
{
	g_strfreev(c->head);
	g_strfreev(c->last);
}

/* Run a scenario into dir/<tag>/out.csv and read its last row. */
static void run(const char *dir, const char *ini, const char *tag, struct csv_last *c)
{
	char *out = g_build_filename(dir, tag, NULL), *csv = g_build_filename(out, "out.csv", NULL);
	const char *sim[] = { "sim", ini, "-o", out, "--quiet", NULL };
	g_assert_cmpint(umb_test_run_argv(NULL, NULL, sim), ==, 0);
	read_last(csv, c);
	g_free(out);
	g_free(csv);
}

static void test_rocket_equation(void)
{
	char *dir = g_dir_make_tmp("umbra-propellant-XXXXXX", NULL);
	const double F = 20, isp = 200, step = 0.5, T = 1000, mdot = F / (isp * G0);
	struct csv_last burn, coast, empty;
	char *a = write_scenario(dir, "burn.ini", T, step, 20, "0,0,0", "20,0,0", "0,0,0", "10,12,8");
	char *b = write_scenario(dir, "coast.ini", T, step, 20, "0,0,0", "0,0,0", "0,0,0", "10,12,8");
	char *e = write_scenario(dir, "empty.ini", T, step, 5, "0,0,0", "20,0,0", "0,0,0", "10,12,8");
	run(dir, a, "burn", &burn);
	run(dir, b, "coast", &coast);
	run(dir, e, "empty", &empty);
	/* mass flow closed form: two 10 N thrusters on for the whole run */
	/* thr_mass, thr_propellant, thr_impulse: the firings integrated up to the row's time
	 * (the last row's own firing is never integrated, so it is not counted: the mass
	 * is the one the state at t_end flew with, m0 - mdot t) */
	double t_end = col(&burn, "time_s"), m_end = col(&burn, "thr_mass_kg");
	double m_closed = 100 - mdot * t_end;
	umb_assert_rel(m_end, m_closed, 1e-12, "mass = m0 - F t / (Isp g0)");
	umb_assert_rel(col(&burn, "thr_propellant_kg"), mdot * t_end, 1e-12, "propellant used");
	umb_assert_rel(col(&burn, "thr_impulse_Ns"), F * t_end, 1e-12, "impulse");
	/* rocket equation on the velocity change against the coasting twin; the CSV row
	 * at t_end holds the state after the last step, whose mass is m at t_end */
	double dv = col(&burn, "v_i_x_m_s") - col(&coast, "v_i_x_m_s");
	double dv_rocket = isp * G0 * log(100 / m_closed);
	double bound = mdot * step / (2 * m_closed);
	g_test_message("rocket: dv %.9g m/s, Isp g0 ln(m0/m) %.9g m/s, rel %.3g (bound mdot dt / 2m %.3g)", dv,
		       dv_rocket, fabs(dv / dv_rocket - 1), bound);
	g_assert_cmpfloat(fabs(dv / dv_rocket - 1), <=, bound);
	g_assert_cmpfloat(fabs(col(&burn, "v_i_y_m_s") - col(&coast, "v_i_y_m_s")), <, 1e-9 * dv);
	g_test_message("VALIDATION|thruster propellant: rocket equation|dv = Isp g0 ln(m0/m), mass m0 - F t/(Isp g0) (%.1f m/s)|1|%.2g|%.2g|rel",
		       dv_rocket, fabs(dv / dv_rocket - 1), bound);
	/* an emptying tank: 5 kg last 5 / mdot = 490 s, then the mass stays */
	umb_assert_rel(col(&empty, "thr_mass_kg"), 95, 1e-14, "empty tank: dry mass");
	umb_assert_rel(col(&empty, "thr_impulse_Ns"), 5 * isp * G0, 1e-12, "empty tank: impulse = m_p Isp g0");
	double dv_e = col(&empty, "v_i_x_m_s") - col(&coast, "v_i_x_m_s");
	umb_assert_rel(dv_e, isp * G0 * log(100.0 / 95), mdot * step / (2 * 95), "empty tank: rocket equation");
	csv_free(&burn);
	csv_free(&coast);
	csv_free(&empty);
	g_free(a);
	g_free(b);
	g_free(e);
	umb_test_rm_rf(dir);
	g_free(dir);
}

static void test_spin_rate_kept(void)
{
	char *dir = g_dir_make_tmp("umbra-propellant-XXXXXX", NULL);
	struct csv_last c;
	/* 10 kg at x = 0.3 (principal axes stay): I_yy, I_zz fall by m_u 0.3^2 (1 - m_u / m),
	 * spin about z at 0.05 rad/s; keeping I w instead would raise the rate by ~2 % */
	char *ini = write_scenario(dir, "spin.ini", 400, 0.5, 10, "0.3,0,0", "0,0,0", "0,0,0.05", "10,12,8");
	/* a burn along x would turn with the body: fire a pure +z force instead (along the
	 * spin; the selection balances the torque about the moving centre of mass, both +z
	 * thrusters below their 10 N) */
	char *text = NULL;
	g_assert_true(g_file_get_contents(ini, &text, NULL, NULL));
	char **parts = g_strsplit(text, "force_cmd_b_N = 0,0,0", -1);
	char *fixed = g_strjoinv("force_cmd_b_N = 0,0,10", parts);
	g_strfreev(parts);
	g_assert_true(g_file_set_contents(ini, fixed, -1, NULL));
	run(dir, ini, "spin", &c);
	double m = col(&c, "thr_mass_kg");
	g_assert_cmpfloat(m, <, 98.5); /* 10 N for 400 s: 2.04 kg */
	umb_assert_abs(col(&c, "rate_b_z_rad_s"), 0.05, 1e-12, "spin rate kept while the inertia falls");
	umb_assert_abs(col(&c, "rate_b_x_rad_s"), 0, 1e-10, "no cross-axis rate");
	umb_assert_abs(col(&c, "rate_b_y_rad_s"), 0, 1e-10, "no cross-axis rate");
	g_test_message("spin: mass %.6g kg, rate_z %.15g rad/s", m, col(&c, "rate_b_z_rad_s"));
	csv_free(&c);
	g_free(text);
	g_free(fixed);
	g_free(ini);
	umb_test_rm_rf(dir);
	g_free(dir);
}

static void test_bad(void)
{
	char *dir = g_dir_make_tmp("umbra-propellant-XXXXXX", NULL), *err = NULL;
	char *ini = write_scenario(dir, "bad.ini", 10, 0.5, 150, "0,0,0", "0,0,0", "0,0,0", "10,12,8");
	char *out = g_build_filename(dir, "out", NULL);
	const char *sim[] = { "sim", ini, "-o", out, "--quiet", NULL };
	g_assert_cmpint(umb_test_run_argv(NULL, &err, sim), ==, 2);
	g_assert_nonnull(strstr(err, "[thrusters] propellant_kg = 150"));
	char *csv = g_build_filename(out, "out.csv", NULL);
	g_assert_false(g_file_test(csv, G_FILE_TEST_EXISTS));
	g_free(csv);
	g_free(err);
	g_free(out);
	g_free(ini);
	umb_test_rm_rf(dir);
	g_free(dir);
}

/* A multi-body spacecraft takes the burnt propellant out of the body that
 * carries it ([multibody] propellant_body, default the hub;
 * tests/test-sim-multibody-prop.c checks it against known answers): with a
 * welded [body:NAME] the run goes, and the mass falls as the rigid one's. */
static void test_multibody(void)
{
	char *dir = g_dir_make_tmp("umbra-propellant-XXXXXX", NULL);
	char *ini = write_scenario(dir, "mb.ini", 10, 0.5, 5, "0,0,0", "20,0,0", "0,0,0", "10,12,8");
	char *text = NULL;
	struct csv_last c;
	g_assert_true(g_file_get_contents(ini, &text, NULL, NULL));
	char *with = g_strconcat(text, "[body:boom]\njoint = fixed\nposition_m = 0, 0, 0.5\nmass_kg = 1\n"
				 "com_m = 0, 0, 1\ninertia_kgm2 = 0.1, 0.1, 0.01\n", NULL);
	g_assert_true(g_file_set_contents(ini, with, -1, NULL));
	run(dir, ini, "mb", &c);
	/* 101 kg wet; the x pair about the moving CoM: at least 20 N for 10 s */
	g_assert_cmpfloat(col(&c, "thr_mass_kg"), <, 101 - 20 * 10 / (200 * G0) * 0.999);
	umb_assert_rel(col(&c, "thr_mass_kg"), 101 - col(&c, "thr_impulse_Ns") / (200 * G0), 1e-13,
		       "multi-body: mass = m0 - impulse / (Isp g0)");
	csv_free(&c);
	g_free(text);
	g_free(with);
	g_free(ini);
	umb_test_rm_rf(dir);
	g_free(dir);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/mission/propellant/mass-properties", test_mass_properties);
	g_test_add_func("/mission/propellant/rocket-equation", test_rocket_equation);
	g_test_add_func("/mission/propellant/spin-rate", test_spin_rate_kept);
	g_test_add_func("/mission/propellant/bad", test_bad);
	g_test_add_func("/mission/propellant/multibody", test_multibody);
	return g_test_run();
}
