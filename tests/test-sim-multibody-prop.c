/* Propellant use on a multi-body spacecraft ([thrusters] propellant_kg with
 * [body:NAME] groups, [multibody] propellant_body), through umbra sim,
 * against known answers.  Far from the Earth (r = 1e12 m: GM/r^2 =
 * 4e-10 m/s^2, accounted for where it matters), no disturbances, RK4.
 *  (a) a hub with a welded tank body carrying the propellant equals the
 *      rigid spacecraft of the combined mass properties with the same tank
 *      (same mass history; same attitude, rate and, with the tank at the
 *      centre of mass, velocity) to the rounding of the two formulations;
 *  (b) the mass the dynamics fly (mass_sys) is m0 - F t / (Isp g0) exactly
 *      and stops at m0 - propellant_kg when the tank is empty;
 *  (c) with a hinged panel: the total linear momentum of the spacecraft plus
 *      the momentum the expelled propellant carried away (dm times the
 *      tank's velocity at expulsion) equals the initial momentum plus the
 *      thrusters' impulse (and the tiny gravity impulse); a tumbling welded
 *      spacecraft whose tank sits at the centre of mass, pushed by
 *      thrusters selected for no torque about the current centre of mass,
 *      keeps its angular momentum about it;
 *  (d) Tsiolkovsky: the centre of mass's velocity change of a long burn is
 *      Isp g0 ln(m0 / m1) to the bound of the mass held over each step;
 *  the thrusters' set-up check is about the system's centre of mass at t0
 *  (the point the forces act through), not the hub's;
 *  the IMU senses the specific force of the hub's point at the system's
 *  centre of mass: the welded tank spacecraft's equal the rigid one's, and
 *  a hub with a sliding spring mass senses the joint reaction exactly;
 *  bad input: an unknown propellant_body, a tank's body, a flexible body, a
 *  load not less than the body's mass, a dry inertia that is not positive
 *  definite: exit 2 naming group and key, nothing written. */
#include <glib.h>
#include <glib/gstdio.h>
#include <math.h>
#include <string.h>

#include "testutil.h"
#include "umbra/vecmath.h"

#define G0 9.80665
#define GM 3.986004418e14
#define R0 1e12

static char *tmpdir;

/* six couples of thrusters: 1, 2 along +x at y = +-0.5 (a pure +x force together) */
static const char thr_positions[] =
	"0,0.5,0, 0,-0.5,0, 0,0,0.5, 0,0,-0.5, 0.5,0,0, -0.5,0,0, "
	"0,0.5,0, 0,-0.5,0, 0,0,0.5, 0,0,-0.5, 0.5,0,0, -0.5,0,0";
static const char thr_directions[] =
	"1,0,0, 1,0,0, 0,1,0, 0,1,0, 0,0,1, 0,0,1, -1,0,0, -1,0,0, 0,-1,0, 0,-1,0, 0,0,-1, 0,0,-1";

/* The scenario: common part + the spacecraft text sc + [thrusters] with the
 * force command, load and tank position. */
static char *scenario(const char *tag, double duration_s, double step_s, const char *channels, const char *w_b,
		      const char *sc, const char *force, double propellant_kg, const char *tank)
{
	char *path = g_strdup_printf("%s/%s.ini", tmpdir, tag);
	char *text = umb_test_strdup_printf_c(
		"[simulation]\nepoch = 2024-06-21T00:00:00\nduration_s = %.17g\nstep_s = %.17g\nintegrator = rk4\nseed = 1\n"
		"[environment]\natmosphere = none\nmagnetic = none\n"
		"[output]\nfile = out.csv\nevery = 1\nchannels = %s\n"
		"[orbit]\ntype = state\nr_m = %.17g, 0, 0\nv_m_s = 0, 0, 0\n"
		"[attitude]\ntype = quaternion\nq_bi = 1, 0, 0, 0\nw_b_rad_s = %s\n"
		"%s"
		"[thrusters]\ncount = 12\npositions_m = %s\ndirections = %s\nthrust_N = 20\nisp_s = 200\n"
		"control_force = true\nforce_cmd_b_N = %s\npropellant_kg = %.17g\ntank_position_m = %s\n",
		duration_s, step_s, channels, R0, w_b, sc, thr_positions, thr_directions, force, propellant_kg, tank);
	g_assert_true(g_file_set_contents(path, text, -1, NULL));
	g_free(text);
	return path;
}

/* A CSV: header and rows of numbers. */
struct csv {
	char **head;
	GPtrArray *rows; /* of GArray of double */
};

static void csv_read(const char *path, struct csv *c)
{
	char *text = NULL, **lines;
	c->head = NULL;
	c->rows = g_ptr_array_new_with_free_func((GDestroyNotify)g_array_unref);
	g_assert_true(g_file_get_contents(path, &text, NULL, NULL));
	lines = g_strsplit(text, "\n", -1);
	for (int l = 0; lines[l]; l++) {
		if (!*lines[l] || lines[l][0] == '#')
			continue;
		char **f = g_strsplit(lines[l], ",", -1);
		if (!c->head) {
			c->head = f;
			continue;
		}
		GArray *a = g_array_new(FALSE, FALSE, sizeof(double));
		for (int k = 0; f[k]; k++) {
			double x = NAN;
			g_assert_cmpint(umb_test_sscanf_c(f[k], "%lf", &x), ==, 1);
			g_array_append_val(a, x);
		}
		g_strfreev(f);
		g_ptr_array_add(c->rows, a);
	}
	g_strfreev(lines);
	g_free(text);
}

static void csv_free(struct csv *c)
{
	g_strfreev(c->head);
	g_ptr_array_free(c->rows, TRUE);
}

static int col(const struct csv *c, const char *name)
{
	for (int k = 0; c->head[k]; k++)
		if (!strcmp(c->head[k], name))
			return k;
	g_error("no column %s", name);
	return -1;
}

#define AT(c, i, k) g_array_index((GArray *)(c)->rows->pdata[i], double, (k))

/* Run ini into out-<tag>; read its CSV. */
static void run(const char *ini, const char *tag, struct csv *c)
{
	char *out = g_strdup_printf("%s/out-%s", tmpdir, tag), *csvp = g_build_filename(out, "out.csv", NULL);
	char *err = NULL;
	const char *sim[] = { "sim", ini, "-o", out, "--quiet", NULL };
	if (umb_test_run_argv(NULL, &err, sim))
		g_error("umbra sim %s failed: %s", ini, err);
	g_free(err);
	csv_read(csvp, c);
	g_free(out);
	g_free(csvp);
}

/* Hub 80 kg (10, 12, 8 kg m^2 about its CoM at z = 0.3) and a welded tank
 * body of 30 kg wet (20, 20, 2 kg m^2 about its CoM at its origin, z = -0.8):
 * the system's CoM is the hub origin (80 0.3 = 30 0.8).  The rigid
 * spacecraft: 110 kg, Ixx = 10 + 80 0.09 + 20 + 30 0.64 = 56.4, Iyy = 58.4,
 * Izz = 10 kg m^2 about the origin; its tank at the tank body's point minus
 * 0.8 m in z. */
static const char mb_sc[] =
	"[spacecraft]\nmass_kg = 80\ninertia_kgm2 = 10, 12, 8\ncom_m = 0, 0, 0.3\ndisturbances = none\n"
	"[body:tank]\njoint = fixed\nposition_m = 0, 0, -0.8\nmass_kg = 30\ncom_m = 0, 0, 0\ninertia_kgm2 = 20, 20, 2\n"
	"[multibody]\npropellant_body = tank\n";
static const char rigid_sc[] =
	"[spacecraft]\nmass_kg = 110\ninertia_kgm2 = 56.4, 58.4, 10\ncom_m = 0, 0, 0\ndisturbances = none\n";

static void compare_rigid(const char *tag, const char *tank_mb, const char *tank_rigid, int with_velocity)
{
	const char *ch = "time,q_bi,rate_b,v_i,thr_mass,thr_propellant,thr_impulse,mass_sys";
	char *tm = g_strdup_printf("%s-mb", tag), *tr = g_strdup_printf("%s-rigid", tag);
	char *pm = scenario(tm, 200, 0.5, ch, "0.01, -0.02, 0.03", mb_sc, "20, 5, 0", 5, tank_mb);
	char *pr = scenario(tr, 200, 0.5, ch, "0.01, -0.02, 0.03", rigid_sc, "20, 5, 0", 5, tank_rigid);
	struct csv a, b;
	double dq = 0, dw = 0, dv = 0, dm = 0, vmax = 0, moved = 0;
	run(pm, tm, &a);
	run(pr, tr, &b);
	g_assert_cmpuint(a.rows->len, ==, 401);
	g_assert_cmpuint(b.rows->len, ==, a.rows->len);
	int q = col(&a, "q_bi_w"), w = col(&a, "rate_b_x_rad_s"), v = col(&a, "v_i_x_m_s"), m = col(&a, "mass_sys_kg");
	int mt = col(&a, "thr_mass_kg"), mr = col(&b, "mass_sys_kg"), ci = col(&a, "thr_impulse_Ns");
	g_assert_cmpint(col(&b, "q_bi_w"), ==, q);
	for (guint i = 0; i < a.rows->len; i++) {
		for (int k = 0; k < 4; k++)
			dq = fmax(dq, fabs(AT(&a, i, q + k) - AT(&b, i, q + k)));
		for (int k = 0; k < 3; k++) {
			dw = fmax(dw, fabs(AT(&a, i, w + k) - AT(&b, i, w + k)) / 0.0374);
			dv = fmax(dv, fabs(AT(&a, i, v + k) - AT(&b, i, v + k)));
			vmax = fmax(vmax, fabs(AT(&b, i, v + k)));
		}
		/* the same mass history: the dynamics' (mass_sys) and the thrusters' (thr_mass) */
		dm = fmax(dm, fabs(AT(&a, i, m) - AT(&b, i, mr)) / 110);
		dm = fmax(dm, fabs(AT(&a, i, mt) - AT(&a, i, m)) / 110);
		/* and the integral of the mass flow: m0 - impulse / (Isp g0) */
		dm = fmax(dm, fabs(AT(&a, i, m) - (110 - AT(&a, i, ci) / (200 * G0))) / 110);
		moved = fmax(moved, fabs(AT(&a, i, q) - 1));
	}
	double used = 110 - AT(&a, a.rows->len - 1, m);
	g_test_message("%s: welded tank vs rigid over 200 s (%.4f kg burnt): |dq| %.3g, |dw|/|w| %.3g, |dv| %.3g of "
		       "%.4g m/s, mass %.3g", tag, used, dq, dw, dv, vmax, dm);
	g_assert_cmpfloat(used, >, 2.0);   /* 25 N for 199.5 s at Isp 200 s: 2.54 kg */
	g_assert_cmpfloat(moved, >, 0.01); /* the tumble turned the attitude */
	/* same model through two formulations (Newton-Euler about the CoM vs the
	 * articulated-body algorithm about the hub origin): equal to rounding,
	 * as the welded-boom test of test-sim-multibody (1e-10) */
	g_assert_cmpfloat(dq, <, 1e-10);
	g_assert_cmpfloat(dw, <, 1e-10);
	g_assert_cmpfloat(dm, <, 1e-14);
	if (with_velocity) {
		g_assert_cmpfloat(vmax, >, 10);
		g_assert_cmpfloat(dv, <, 1e-10 * vmax);
	}
	g_test_message("VALIDATION|umbra sim multi-body propellant (%s)|rigid spacecraft of the combined mass properties, same tank, 200 s|401|%.2e|1e-10|rel",
		       tag, fmax(fmax(dq, dw), with_velocity ? dv / vmax : 0));
	csv_free(&a);
	csv_free(&b);
	g_free(pm);
	g_free(pr);
	g_free(tm);
	g_free(tr);
}

/* (a) propellant at the system's CoM: the CoM never moves, so the rigid
 * simulator (whose state is the CoM) and the multi-body one (the hub origin,
 * here the CoM) fly the same translation too. */
static void test_rigid_centred(void)
{
	compare_rigid("centred", "0, 0, 0.8", "0, 0, 0", 1);
}

/* (a) propellant off the CoM: the inertia and the CoM change with the burn.
 * Attitude and mass are compared; the rigid simulator keeps its state (the
 * CoM) where it was when the CoM moves inside the body (1 cm here), the
 * multi-body one keeps every remaining particle where it was, so their
 * translations differ by that shift, as the docs say. */
static void test_rigid_offset(void)
{
	compare_rigid("offset", "0.1, 0.05, 0.3", "0.1, 0.05, -0.5", 0);
}

/* (b) and (d): a pure +x push, no rotation, the tank at the CoM (which then
 * stays, so the +x pair alone fires: the mass flow is F / (Isp g0)): mass
 * and the rocket equation. */
static void test_mass_and_rocket(void)
{
	const char *ch = "time,p_total_i,mass_sys,thr_mass,thr_propellant";
	const double F = 20, isp = 200, step = 0.5, mdot = F / (isp * G0), m0 = 110;
	char *pb = scenario("rocket", 1000, step, ch, "0, 0, 0", mb_sc, "20, 0, 0", 12, "0, 0, 0.8");
	char *pe = scenario("empty", 1000, step, ch, "0, 0, 0", mb_sc, "20, 0, 0", 5, "0, 0, 0.8");
	struct csv b, e;
	double worst = 0;
	run(pb, "rocket", &b);
	run(pe, "empty", &e);
	int m = col(&b, "mass_sys_kg"), p = col(&b, "p_total_i_x_kg_m_s");
	for (guint i = 0; i < b.rows->len; i++)
		worst = fmax(worst, fabs(AT(&b, i, m) - (m0 - mdot * AT(&b, i, 0))) / m0);
	g_test_message("mass: worst |m - (m0 - F t / (Isp g0))| / m0 = %.3g over %u rows", worst, b.rows->len);
	g_assert_cmpfloat(worst, <, 1e-13);
	g_test_message("VALIDATION|umbra sim multi-body propellant: mass flown|m0 - F t / (Isp g0) at every row, 1000 s|%u|%.2e|1e-13|rel",
		       b.rows->len, worst);
	/* Tsiolkovsky on the CoM's velocity p / m; gravity's 4e-10 m/s^2 along -x
	 * over 1000 s (4e-7 m/s) taken out */
	guint n = b.rows->len - 1;
	double t1 = AT(&b, n, 0), m1 = AT(&b, n, m), g = GM / (R0 * R0);
	double dv = AT(&b, n, p) / m1 - AT(&b, 0, p) / m0 + g * t1;
	double dv_rocket = isp * G0 * log(m0 / m1), bound = mdot * step / (2 * m1);
	g_test_message("rocket: dv %.12g m/s, Isp g0 ln(m0/m1) %.12g m/s, rel %.3g (bound mdot dt / 2m %.3g)", dv,
		       dv_rocket, fabs(dv / dv_rocket - 1), bound);
	g_assert_cmpfloat(m1, <, 100); /* 10.2 kg burnt */
	g_assert_cmpfloat(fabs(dv / dv_rocket - 1), <=, bound);
	/* held over each step, the mass gives sum F dt / m_k, which the rocket
	 * equation undercuts by about mdot dt / 2m: not much less either */
	g_assert_cmpfloat(fabs(dv / dv_rocket - 1), >, 0.5 * bound);
	g_test_message("VALIDATION|umbra sim multi-body propellant: rocket equation|dv = Isp g0 ln(m0/m1), welded tank body, 1000 s (%.1f m/s)|1|%.2g|%.2g|rel",
		       dv_rocket, fabs(dv / dv_rocket - 1), bound);
	/* the emptied tank: 5 kg in 490 s, then the dry mass */
	n = e.rows->len - 1;
	umb_assert_rel(AT(&e, n, col(&e, "mass_sys_kg")), m0 - 5, 1e-14, "empty tank: dry mass");
	umb_assert_rel(AT(&e, n, col(&e, "thr_mass_kg")), m0 - 5, 1e-14, "empty tank: thr_mass");
	double dv_e = AT(&e, n, p) / (m0 - 5) - AT(&e, 0, p) / m0 + g * AT(&e, n, 0);
	umb_assert_rel(dv_e, isp * G0 * log(m0 / (m0 - 5)), mdot * step / (2 * (m0 - 5)), "empty tank: rocket equation");
	csv_free(&b);
	csv_free(&e);
	g_free(pb);
	g_free(pe);
}

/* (c) linear momentum with a hinged panel, propellant in the hub. */
static void test_momentum(void)
{
	const char *sc = "[spacecraft]\nmass_kg = 100\ninertia_kgm2 = 20, 25, 30\ncom_m = 0.02, -0.01, 0\n"
			 "disturbances = none\n"
			 "[body:panel]\njoint = revolute\naxis = 1, 0, 0\nposition_m = 0, 0.6, 0\nmass_kg = 8\n"
			 "com_m = 0, 1, 0\ninertia_kgm2 = 1, 0.1, 1\nstiffness = 5\ndamping = 0.5\n";
	const char *ch = "time,q_bi,rate_b,v_i,thr_force_b,thr_propellant,p_total_i,mass_sys,joint_pos";
	const double tank_b[3] = { 0.1, -0.2, 0.05 }, dt = 0.05;
	char *p = scenario("momentum", 100, dt, ch, "0.01, -0.02, 0.03", sc, "15, 5, -3", 10, "0.1, -0.2, 0.05");
	struct csv c;
	run(p, "momentum", &c);
	int cq = col(&c, "q_bi_w"), cw = col(&c, "rate_b_x_rad_s"), cv = col(&c, "v_i_x_m_s");
	int cf = col(&c, "thr_force_b_x_N"), cu = col(&c, "thr_propellant_kg"), cp = col(&c, "p_total_i_x_kg_m_s");
	int cm = col(&c, "mass_sys_kg"), cj = col(&c, "joint_pos_panel_rad");
	double P0[3], imp[3] = { 0, 0, 0 }, gimp[3] = { 0, 0, 0 }, exp_p[3] = { 0, 0, 0 }, worst = 0, nimp = 0, flap = 0;
	double g[3] = { -GM / (R0 * R0), 0, 0 };
	for (int k = 0; k < 3; k++)
		P0[k] = AT(&c, 0, cp + k);
	for (guint i = 1; i < c.rows->len; i++) {
		double C[3][3], q[4], f_i[3], wxr[3], vt_b[3], vt_i[3], w[3];
		/* the step from row i - 1: its force at its start attitude, its mass */
		for (int k = 0; k < 4; k++)
			q[k] = AT(&c, i - 1, cq + k);
		umb_q_to_dcm(C, q); /* v_b = C v_i (umbra/vecmath.h) */
		double fb[3] = { AT(&c, i - 1, cf), AT(&c, i - 1, cf + 1), AT(&c, i - 1, cf + 2) };
		umb_m3t_mul_v3(f_i, C, fb);
		for (int k = 0; k < 3; k++) {
			imp[k] += f_i[k] * dt;
			gimp[k] += AT(&c, i - 1, cm) * g[k] * dt;
		}
		/* the propellant of that step leaves at row i with the tank's velocity */
		for (int k = 0; k < 4; k++)
			q[k] = AT(&c, i, cq + k);
		umb_q_to_dcm(C, q); /* v_b = C v_i (umbra/vecmath.h) */
		for (int k = 0; k < 3; k++)
			w[k] = AT(&c, i, cw + k);
		wxr[0] = w[1] * tank_b[2] - w[2] * tank_b[1];
		wxr[1] = w[2] * tank_b[0] - w[0] * tank_b[2];
		wxr[2] = w[0] * tank_b[1] - w[1] * tank_b[0];
		for (int k = 0; k < 3; k++)
			vt_b[k] = wxr[k];
		umb_m3t_mul_v3(vt_i, C, vt_b);
		double dm = AT(&c, i, cu) - AT(&c, i - 1, cu);
		for (int k = 0; k < 3; k++)
			exp_p[k] += dm * (AT(&c, i, cv + k) + vt_i[k]);
		nimp = sqrt(imp[0] * imp[0] + imp[1] * imp[1] + imp[2] * imp[2]);
		for (int k = 0; k < 3; k++)
			worst = fmax(worst, fabs(AT(&c, i, cp + k) + exp_p[k] - P0[k] - imp[k] - gimp[k]));
		flap = fmax(flap, fabs(AT(&c, i, cj)));
	}
	worst /= nimp; /* relative to the whole impulse */
	g_test_message("momentum: |P + P_expelled - P0 - impulse| / |impulse| = %.3g (impulse %.6g N s, propellant "
		       "%.4g kg, panel up to %.3g rad)", worst, nimp, AT(&c, c.rows->len - 1, cu), flap);
	g_assert_cmpfloat(flap, >, 1e-3); /* the panel moved (the push and the tumble) */
	g_assert_cmpfloat(nimp, >, 900);
	/* RK4 at 0.05 s: the momentum is not linear in the state (body velocities
	 * turn with the joint angle), so it holds to the truncation error: 1.5e-11
	 * at 0.1 s, 9.4e-13 at 0.05 s, 5.9e-14 at 0.025 s (dt^4) */
	g_assert_cmpfloat(worst, <, 1e-10);
	g_test_message("VALIDATION|umbra sim multi-body propellant: linear momentum|P + expelled = P0 + thrust impulse, hinged panel, 100 s|%u|%.2e|1e-10|rel",
		       c.rows->len, worst);
	csv_free(&c);
	g_free(p);
}

/* (c) angular momentum: tumbling, welded tank at the CoM, thrusters selected
 * for no torque about the current CoM. */
static void test_angular_momentum(void)
{
	const char *ch = "time,h_total_i,mass_sys";
	char *p = scenario("angular", 200, 0.1, ch, "0.01, -0.02, 0.03", mb_sc, "20, 5, -4", 5, "0, 0, 0.8");
	struct csv c;
	double h0[3], hn, worst = 0;
	run(p, "angular", &c);
	int ch0 = col(&c, "h_total_i_x_Nms"), cm = col(&c, "mass_sys_kg");
	for (int k = 0; k < 3; k++)
		h0[k] = AT(&c, 0, ch0 + k);
	hn = sqrt(h0[0] * h0[0] + h0[1] * h0[1] + h0[2] * h0[2]);
	for (guint i = 0; i < c.rows->len; i++)
		for (int k = 0; k < 3; k++)
			worst = fmax(worst, fabs(AT(&c, i, ch0 + k) - h0[k]) / hn);
	double used = 110 - AT(&c, c.rows->len - 1, cm);
	g_test_message("angular momentum about the CoM: |dH|/|H| %.3g (|H| %.6g N m s, %.4f kg burnt)", worst, hn, used);
	g_assert_cmpfloat(used, >, 2);
	g_assert_cmpfloat(worst, <, 1e-10);
	g_test_message("VALIDATION|umbra sim multi-body propellant: angular momentum|h_total_i kept, torque-free push, tumbling, 200 s|%u|%.2e|1e-10|rel",
		       c.rows->len, worst);
	csv_free(&c);
	g_free(p);
}

/* Exit 2, want on stderr, no output folder. */
static void refused(const char *tag, const char *sc, double propellant_kg, const char *tank, const char *want)
{
	char *p = scenario(tag, 10, 0.5, "time", "0, 0, 0", sc, "20, 0, 0", propellant_kg, tank);
	char *out = g_strdup_printf("%s/refused-%s", tmpdir, tag), *e = NULL;
	const char *args[] = { "sim", p, "-o", out, "--quiet", NULL };
	g_assert_cmpint(umb_test_run_argv(NULL, &e, args), ==, 2);
	g_test_message("%s: %s", tag, e);
	if (!strstr(e, want))
		g_error("%s: wanted '%s' in: %s", tag, want, e);
	g_assert_false(g_file_test(out, G_FILE_TEST_EXISTS));
	g_free(e);
	g_free(out);
	g_free(p);
}

static void test_bad(void)
{
	const char *hub = "[spacecraft]\nmass_kg = 80\ninertia_kgm2 = 10, 12, 8\ndisturbances = none\n"
			  "[body:tank]\njoint = fixed\nposition_m = 0, 0, -0.8\nmass_kg = 30\ninertia_kgm2 = 8, 8, 2\n";
	char *t;
	t = g_strconcat(hub, "[multibody]\npropellant_body = nosuch\n", NULL);
	refused("unknown", t, 5, "0,0,0", "[multibody] propellant_body: 'nosuch' is no [body:NAME]");
	g_free(t);
	t = g_strconcat(hub, "[tank:lox]\nslosh_mass_kg = 2\nlength_m = 0.2\n[multibody]\npropellant_body = lox\n", NULL);
	refused("tank", t, 5, "0,0,0", "[multibody] propellant_body: 'lox' is a tank's slosh body");
	g_free(t);
	t = g_strconcat(hub, "[body:boom]\njoint = flexible\nposition_m = 0, 1, 0\naxis = 0,1,0\nbend_axis = 0,0,1\n"
			"beam_length_m = 2\nbeam_mass_kg = 6\nbeam_ei_Nm2 = 900\nbeam_modes = 1\n"
			"[multibody]\npropellant_body = boom\n", NULL);
	refused("flexible", t, 1, "0,0,0", "[multibody] propellant_body: [body:boom] is flexible");
	g_free(t);
	t = g_strconcat(hub, "[multibody]\npropellant_body = tank\n", NULL);
	refused("heavy", t, 30, "0,0,0", "[thrusters] propellant_kg = 30: must be less than the mass 30 kg of the body "
		"carrying it ([body:tank]");
	/* 20 kg 1 m from the tank's CoM: 8 - 20 (1 - ...) < 0 */
	refused("dry", t, 20, "1, 0, 0", "[thrusters] (carried by [body:tank]) propellant_kg, tank_position_m");
	g_free(t);
	refused("hub-heavy", hub, 80, "0,0,0", "[thrusters] propellant_kg = 80: must be less than the mass 80 kg of the "
		"body carrying it (the hub");
}

/* The IMU on a multi-body spacecraft senses the specific force of the hub's
 * point at the system's centre of mass: the welded tank spacecraft of (a),
 * tumbling under the 20.6 N push while 2.5 kg burn, gives the same velocity
 * (and angle) increments as the rigid spacecraft of the combined mass
 * properties (F / m_sys; the hub's F / m_hub was 110/80 of it). */
static void test_imu_welded(void)
{
	const char *ch = "time,imu_dv,imu_dtheta,mass_sys";
	char *smb = g_strconcat(mb_sc, "[imu]\n", NULL), *sr = g_strconcat(rigid_sc, "[imu]\n", NULL);
	char *pm = scenario("imu-mb", 200, 0.5, ch, "0.01, -0.02, 0.03", smb, "20, 5, 0", 5, "0, 0, 0.8");
	char *pr = scenario("imu-rigid", 200, 0.5, ch, "0.01, -0.02, 0.03", sr, "20, 5, 0", 5, "0, 0, 0");
	struct csv a, b;
	double ddv = 0, dth = 0, dvmax = 0, thmax = 0;
	run(pm, "imu-mb", &a);
	run(pr, "imu-rigid", &b);
	g_assert_cmpuint(a.rows->len, ==, 401);
	g_assert_cmpuint(b.rows->len, ==, a.rows->len);
	int v = col(&a, "imu_dv_x_m_s"), th = col(&a, "imu_dtheta_x_rad");
	g_assert_cmpint(col(&b, "imu_dv_x_m_s"), ==, v);
	for (guint i = 0; i < a.rows->len; i++)
		for (int k = 0; k < 3; k++) {
			ddv = fmax(ddv, fabs(AT(&a, i, v + k) - AT(&b, i, v + k)));
			dth = fmax(dth, fabs(AT(&a, i, th + k) - AT(&b, i, th + k)));
			dvmax = fmax(dvmax, fabs(AT(&b, i, v + k)));
			thmax = fmax(thmax, fabs(AT(&b, i, th + k)));
		}
	g_test_message("IMU, welded tank vs rigid over 200 s: |d dv| %.3g of %.4g m/s, |d dtheta| %.3g of %.4g rad",
		       ddv, dvmax, dth, thmax);
	/* F/m dt = 20.6 / 110 0.5 = 0.094 m/s a step, the rate 0.04 rad/s */
	g_assert_cmpfloat(dvmax, >, 0.05);
	g_assert_cmpfloat(thmax, >, 0.01);
	/* the two formulations agree to rounding (as the attitude, 1e-10) */
	g_assert_cmpfloat(ddv, <, 1e-10 * dvmax);
	g_assert_cmpfloat(dth, <, 1e-10 * thmax);
	g_test_message("VALIDATION|IMU on a multi-body spacecraft: welded tank|rigid spacecraft of the combined mass "
		       "properties, velocity increments under thrust, 2.5 kg burnt, 200 s|401|%.2e|1e-10|rel", ddv / dvmax);
	csv_free(&a);
	csv_free(&b);
	g_free(pm);
	g_free(pr);
	g_free(smb);
	g_free(sr);
}

/* The joint reactions: a hub (M = 80 kg) and a body (m = 20 kg) on a
 * prismatic spring (k = 50 N/m) along x through both centres of mass,
 * released at rest from x0 = 0.1 m, no thrust: x = x0 cos wt, w^2 = k (1/M
 * + 1/m), and the hub moves by -m/(M+m) x (its centre of mass with the
 * system's at rest), so the IMU on the hub senses velocity increments
 * m/(M+m) x0 w (sin w t1 - sin w t0) along x, and -m/(M+m) times the change
 * of the simulated joint rate (momentum: at every stage M a_hub = -m (a_hub
 * + x'')).  The hub's own F / m is 0 here: the former IMU saw nothing. */
static void test_imu_spring(void)
{
	const char *sc = "[spacecraft]\nmass_kg = 80\ninertia_kgm2 = 10, 12, 8\ncom_m = 0, 0, 0\ndisturbances = none\n"
			 "[body:slide]\njoint = prismatic\naxis = 1, 0, 0\nposition_m = 0.5, 0, 0\nmass_kg = 20\n"
			 "com_m = 0, 0, 0\ninertia_kgm2 = 1, 1, 1\nstiffness = 50\ninitial_pos = 0.1\n[imu]\n";
	const char *ch = "time,imu_dv,joint_pos,joint_rate";
	const double M = 80, m = 20, k = 50, x0 = 0.1, w = sqrt(k * (1 / M + 1 / m)), dt = 0.01;
	char *p = scenario("imu-spring", 20, dt, ch, "0, 0, 0", sc, "0, 0, 0", 0, "0, 0, 0");
	struct csv c;
	double worst = 0, peak = 0, worst_x = 0, worst_p = 0;
	run(p, "imu-spring", &c);
	int v = col(&c, "imu_dv_x_m_s"), jp = col(&c, "joint_pos_slide_m"), jr = col(&c, "joint_rate_slide_m_s");
	for (guint i = 1; i < c.rows->len; i++) {
		double t1 = AT(&c, i, 0), t0 = AT(&c, i - 1, 0);
		double ex = m / (M + m) * x0 * w * (sin(w * t1) - sin(w * t0));
		double mom = -m / (M + m) * (AT(&c, i, jr) - AT(&c, i - 1, jr));
		worst = fmax(worst, fabs(AT(&c, i, v) - ex));
		worst_p = fmax(worst_p, fabs(AT(&c, i, v) - mom));
		peak = fmax(peak, fabs(ex));
		worst_x = fmax(worst_x, fabs(AT(&c, i, jp) - x0 * cos(w * t1)));
		g_assert_cmpfloat(fabs(AT(&c, i, v + 1)), <, 1e-15);
		g_assert_cmpfloat(fabs(AT(&c, i, v + 2)), <, 1e-15);
	}
	g_test_message("IMU on a hub with a sliding spring mass: |dv - closed form| %.3g, |dv - momentum| %.3g of "
		       "%.4g m/s (joint %.3g m from x0 cos wt), w = %.6f rad/s", worst, worst_p, peak, worst_x, w);
	/* RK4 at w dt = 0.018: the phase error w t (w dt)^4 / 120 ~ 3e-8 after
	 * 20 s dominates the closed-form comparison; the momentum balance holds
	 * stage by stage, to rounding */
	g_assert_cmpfloat(worst, <, 2e-7 * peak);
	g_assert_cmpfloat(worst_p, <, 1e-13 * peak);
	g_test_message("VALIDATION|IMU on a multi-body spacecraft: joint reaction|hub of a prismatic spring-mass pair, "
		       "dv = m/(M+m) x0 w (sin w t1 - sin w t0), RK4 0.01 s, 20 s|%u|%.2e|2e-7|rel", c.rows->len - 1,
		       worst / peak);
	csv_free(&c);
	g_free(p);
}

/* The thrusters' set-up check is about the system's centre of mass at t0,
 * the point the forces act through: a hub (80 kg, CoM at its origin) with a
 * welded body (80 kg at z = -1) has its CoM at z = -0.5.  Eight thrusters
 * in the plane z = z0, pushing along +-x and +-y, make torques (r - c) x d
 * with no x or y part about a point c in that plane: they control all three
 * axes about the hub's CoM but not about the system's when z0 = -0.5, and
 * the other way round when z0 = 0.  Returns the exit status of umbra sim;
 * its stderr into *err_out. */
static int thruster_check(const char *tag, double z0, char **err_out)
{
	char *path = g_strdup_printf("%s/%s.ini", tmpdir, tag);
	char *out = g_strdup_printf("%s/out-%s", tmpdir, tag);
	char *text = umb_test_strdup_printf_c(
		"[simulation]\nepoch = 2024-06-21T00:00:00\nduration_s = 2\nstep_s = 0.5\nintegrator = rk4\nseed = 1\n"
		"[environment]\natmosphere = none\nmagnetic = none\n"
		"[output]\nfile = out.csv\nevery = 1\nchannels = time,thr_torque_b\n"
		"[orbit]\ntype = state\nr_m = %.17g, 0, 0\nv_m_s = 0, 0, 0\n"
		"[attitude]\ntype = quaternion\nq_bi = 1, 0, 0, 0\nw_b_rad_s = 0, 0, 0\n"
		"[spacecraft]\nmass_kg = 80\ninertia_kgm2 = 10, 12, 8\ncom_m = 0, 0, 0\ndisturbances = none\n"
		"[body:tank]\njoint = fixed\nposition_m = 0, 0, -1\nmass_kg = 80\ncom_m = 0, 0, 0\n"
		"inertia_kgm2 = 5, 5, 5\n"
		"[thrusters]\ncount = 8\npositions_m = 1,0,%.17g, -1,0,%.17g, 1,0,%.17g, -1,0,%.17g, "
		"0,1,%.17g, 0,-1,%.17g, 0,1,%.17g, 0,-1,%.17g\n"
		"directions = 0,1,0, 0,-1,0, 0,-1,0, 0,1,0, 1,0,0, -1,0,0, -1,0,0, 1,0,0\nthrust_N = 1\nisp_s = 200\n",
		R0, z0, z0, z0, z0, z0, z0, z0, z0);
	const char *args[] = { "sim", path, "-o", out, "--quiet", NULL };
	int rc;
	g_assert_true(g_file_set_contents(path, text, -1, NULL));
	rc = umb_test_run_argv(NULL, err_out, args);
	g_test_message("%s (thrusters in the plane z = %g m): exit %d: %s", tag, z0, rc, *err_out ? *err_out : "");
	if (rc)
		g_assert_false(g_file_test(out, G_FILE_TEST_EXISTS));
	g_free(text);
	g_free(out);
	g_free(path);
	return rc;
}

static void test_thruster_check_com(void)
{
	char *e = NULL;
	/* through the system's CoM: no x or y torque about it (the hub-CoM check
	 * accepted this set, whose x and y torques then came from the arm of
	 * 0.5 m to a point the forces do not act through) */
	g_assert_cmpint(thruster_check("thr-sys-plane", -0.5, &e), ==, 2);
	g_assert_nonnull(strstr(e, "[thrusters] positions_m, directions: the 8 thrusters cannot produce a torque "
				   "along +x (body), about the centre of mass at (0, 0, -0.5) m"));
	g_free(e);
	e = NULL;
	/* through the hub's CoM, 0.5 m from the system's: controllable (the
	 * hub-CoM check refused it) */
	g_assert_cmpint(thruster_check("thr-hub-plane", 0, &e), ==, 0);
	g_free(e);
}

int main(int argc, char **argv)
{
	int rc;
	g_test_init(&argc, &argv, NULL);
	tmpdir = g_dir_make_tmp("umbra-mbprop-XXXXXX", NULL);
	g_test_add_func("/sim-multibody-prop/rigid-centred", test_rigid_centred);
	g_test_add_func("/sim-multibody-prop/rigid-offset", test_rigid_offset);
	g_test_add_func("/sim-multibody-prop/mass-rocket", test_mass_and_rocket);
	g_test_add_func("/sim-multibody-prop/momentum", test_momentum);
	g_test_add_func("/sim-multibody-prop/angular-momentum", test_angular_momentum);
	g_test_add_func("/sim-multibody-prop/bad-input", test_bad);
	g_test_add_func("/sim-multibody-prop/thruster-check-com", test_thruster_check_com);
	g_test_add_func("/sim-multibody-prop/imu-welded", test_imu_welded);
	g_test_add_func("/sim-multibody-prop/imu-spring", test_imu_spring);
	rc = g_test_run();
	umb_test_rm_rf(tmpdir);
	g_free(tmpdir);
	return rc;
}
