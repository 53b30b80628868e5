/* umbra sim with a multi-body spacecraft (issue 11): [body:NAME] / [tank:NAME]
 * groups through the whole tool, against known answers:
 *  - a hub with two welded booms is the rigid spacecraft of the combined
 *    inertia (gravity-gradient on: the torque must use the system inertia);
 *  - a hinged body with a torsional spring on a very heavy hub oscillates at
 *    sqrt(k (1/I + 1/J)) (the two-body closed form, = sqrt(k/I) to 1e-6);
 *  - a driven joint follows a rate command and never exceeds its motor limit;
 *  - a free hub with hinged and flexible bodies keeps the angular momentum
 *    (h_total_i) and the energy (energy channel);
 *  - bad input (a cycle, a non-positive-definite inertia, a negative modal
 *    frequency, a participation matrix of the wrong size, a fill fraction
 *    outside 0..1, ...) exits 2 naming the group and key, writing nothing. */
#include <math.h>
#include <string.h>

#include <glib.h>
#include <glib/gstdio.h>

#include "umbra/multibody.h"
#include "testutil.h"

static char *tmpdir;

static const char *const base_text =
	"[simulation]\n"
	"epoch = 2024-03-20T12:00:00\n"
	"duration_s = 600\n"
	"step_s = 0.1\n"
	"[environment]\n"
	"atmosphere = none\n"
	"magnetic = none\n"
	"[output]\n"
	"file = out.csv\n"
	"every = 10\n"
	"channels = time,q_bi,rate_b\n"
	"[orbit]\n"
	"a_m = 7000000\n"
	"i_deg = 51.6\n"
	"[attitude]\n"
	"type = quaternion\n"
	"q_bi = 1,0,0,0\n"
	"w_b_rad_s = 0.002, -0.003, 0.001\n";

/* Write base_text + extra as a scenario file; returns its path (g_free). */
static char *write_scenario(const char *tag, const char *extra)
{
	char *p = g_strdup_printf("%s/%s.ini", tmpdir, tag), *t = g_strconcat(base_text, extra, NULL);
	g_assert_true(g_file_set_contents(p, t, -1, NULL));
	g_free(t);
	return p;
}

/* Data rows of a CSV (comment lines and the header skipped) and the header. */
static GPtrArray *rows(const char *path, char ***header)
{
	char *text, **lines;
	GPtrArray *r = g_ptr_array_new_with_free_func((GDestroyNotify)g_array_unref);
	int seen = 0;
	g_assert_true(g_file_get_contents(path, &text, NULL, NULL));
	lines = g_strsplit(text, "\n", -1);
	for (int i = 0; lines[i]; i++) {
		if (!lines[i][0] || lines[i][0] == '#')
			continue;
		char **f = g_strsplit(lines[i], ",", -1);
		if (!seen++) {
			if (header)
				*header = f;
			else
				g_strfreev(f);
			continue;
		}
		GArray *a = g_array_new(FALSE, FALSE, sizeof(double));
		for (int k = 0; f[k]; k++) {
			double x = g_ascii_strtod(f[k], NULL);
			g_array_append_val(a, x);
		}
		g_strfreev(f);
		g_ptr_array_add(r, a);
	}
	g_strfreev(lines);
	g_free(text);
	return r;
}

static int col_of(char **header, const char *name)
{
	for (int i = 0; header[i]; i++)
		if (!strcmp(header[i], name))
			return i;
	g_error("no column %s", name);
	return -1;
}

#define AT(r, i, c) g_array_index((GArray *)(r)->pdata[i], double, (c))

/* Run a scenario into out/<tag>; returns the CSV path (g_free). */
static char *run_ok(const char *tag, const char *scen, const char *const *extra)
{
	char *out = g_strdup_printf("%s/out-%s", tmpdir, tag), *e = NULL;
	const char *args[40] = { "sim", scen, "-o", out, "--quiet" };
	int n = 5;
	for (int i = 0; extra && extra[i]; i++)
		args[n++] = extra[i];
	args[n] = NULL;
	if (umb_test_run_argv(NULL, &e, args))
		g_error("umbra sim %s failed: %s", scen, e);
	g_free(e);
	char *csv = g_build_filename(out, "out.csv", NULL);
	g_free(out);
	return csv;
}

/* Hub + two welded booms (5 kg at +-2 m along y) against the rigid spacecraft
 * of the combined mass properties: Ixx = 10 + 2 (0.5 + 5 * 4) = 51,
 * Iyy = 12 + 2 * 0.2 = 12.4, Izz = 8 + 2 (0.5 + 20) = 49 kg m^2.  Point-mass
 * gravity with the gravity-gradient torque on: with the hub's inertia alone
 * the attitudes part by ~1e-3 rad in 600 s. */
static void test_fixed_equals_rigid(void)
{
	const char *sc_rigid = "[spacecraft]\nmass_kg = 110\ninertia_kgm2 = 51, 12.4, 49\ndisturbances = gg\n";
	const char *sc_mb = "[spacecraft]\nmass_kg = 100\ninertia_kgm2 = 10, 12, 8\ndisturbances = gg\n"
			    "[body:boom1]\njoint = fixed\nmass_kg = 5\ninertia_kgm2 = 0.5, 0.2, 0.5\nposition_m = 0, 2, 0\n"
			    "[body:boom2]\njoint = fixed\nmass_kg = 5\ninertia_kgm2 = 0.5, 0.2, 0.5\nposition_m = 0, -2, 0\n";
	char *p1 = write_scenario("rigid", sc_rigid), *p2 = write_scenario("welded", sc_mb);
	char *c1 = run_ok("rigid", p1, NULL), *c2 = run_ok("welded", p2, NULL);
	GPtrArray *a = rows(c1, NULL), *b = rows(c2, NULL);
	double worst_q = 0, worst_w = 0, moved = 0;
	g_assert_cmpuint(a->len, ==, 601);
	g_assert_cmpuint(b->len, ==, a->len);
	for (guint i = 0; i < a->len; i++) {
		for (int k = 1; k <= 4; k++)
			worst_q = fmax(worst_q, fabs(AT(a, i, k) - AT(b, i, k)));
		for (int k = 5; k <= 7; k++)
			worst_w = fmax(worst_w, fabs(AT(a, i, k) - AT(b, i, k)) / 0.0037);
		moved = fmax(moved, fabs(AT(a, i, 1) - 1));
	}
	g_test_message("welded booms vs rigid over 600 s: |dq| %.3g, |dw|/|w| %.3g (attitude moved %.3g)", worst_q,
		       worst_w, moved);
	g_test_message("VALIDATION|umbra sim [body:NAME] fixed joints, gravity gradient|rigid spacecraft of the combined inertia, 600 s|601|%.2e|1e-10|rel",
		       fmax(worst_q, worst_w));
	g_assert_cmpfloat(moved, >, 0.01);
	/* RK4 at 0.1 s on both paths: equal up to the rounding of the two formulations */
	g_assert_cmpfloat(worst_q, <, 1e-10);
	g_assert_cmpfloat(worst_w, <, 1e-10);
	g_ptr_array_free(a, TRUE);
	g_ptr_array_free(b, TRUE);
	g_free(c1);
	g_free(c2);
	g_free(p1);
	g_free(p2);
}

/* Zero crossings of column c minus level (linear interpolation), first and
 * last, and their count. */
static int crossings(GPtrArray *r, int tc, int c, double level, double *first, double *last)
{
	int n = 0;
	for (guint i = 1; i < r->len; i++) {
		double y0 = AT(r, i - 1, c) - level, y1 = AT(r, i, c) - level;
		if ((y0 < 0) != (y1 < 0)) {
			double t = AT(r, i - 1, tc) + (AT(r, i, tc) - AT(r, i - 1, tc)) * y0 / (y0 - y1);
			if (!n)
				*first = t;
			*last = t;
			n++;
		}
	}
	return n;
}

/* A rod on a revolute joint about its own centre of mass (Izz = 2 kg m^2),
 * spring k = 8 N m/rad with rest 0.1 rad, on a hub of Izz = 1e6 kg m^2:
 * omega^2 = k (1/I + 1/J) (both turn about the common centre of mass). */
static void test_spring_frequency(void)
{
	const char *txt = "[spacecraft]\nmass_kg = 10000\ninertia_kgm2 = 1e6, 1e6, 1e6\ndisturbances = none\n"
			  "[body:rod]\njoint = revolute\naxis = 0,0,1\nmass_kg = 1\ninertia_kgm2 = 2, 2, 2\n"
			  "position_m = 1, 0, 0\nstiffness = 8\nrest = 0.1\n";
	char *p = write_scenario("spring", txt);
	const char *extra[] = { "--set", "simulation.step_s=0.01", "--set", "output.every=1", "--set",
				"output.channels=time,joint_pos", "--duration", "40", "--set",
				"attitude.w_b_rad_s=0,0,0", NULL };
	char *csv = run_ok("spring", p, extra), **h = NULL;
	GPtrArray *r = rows(csv, &h);
	int c = col_of(h, "joint_pos_rod_rad");
	double t0 = 0, t1 = 0, w_ref = sqrt(8 * (1 / 2.0 + 1 / 1e6));
	int n = crossings(r, 0, c, 0.1, &t0, &t1);
	double period = 2 * (t1 - t0) / (n - 1), w = 2 * M_PI / period;
	g_test_message("spring: %d crossings, omega %.9f rad/s, closed form %.9f (rel %.2g; sqrt(k/I) %.9f)", n, w,
		       w_ref, w / w_ref - 1, 2.0);
	g_test_message("VALIDATION|umbra sim [body:NAME] revolute spring on a heavy hub|sqrt(k (1/I + 1/J)), zero crossings|%d|%.2e|1e-4|rel",
		       n, fabs(w / w_ref - 1));
	g_assert_cmpint(n, >, 20);
	g_assert_cmpfloat(fabs(w / w_ref - 1), <, 1e-4);
	g_assert_cmpfloat(fabs(w / 2.0 - 1), <, 1e-3); /* the 0.1 % against sqrt(k/I) */
	g_ptr_array_free(r, TRUE);
	g_strfreev(h);
	g_free(csv);
	g_free(p);
}

/* A solar-array drive: rate command 0.05 rad/s from t = 0, PD motor limited
 * to 0.05 N m.  The rod (Izz 2 kg m^2) needs 0.1 N m to reach the rate at
 * kp = 20: the motor saturates at its limit first (exactly 0.05 N m, never
 * more), then the joint tracks x_c = 0.05 t within 1e-6 rad. */
static void test_driven_joint(void)
{
	const char *txt = "[spacecraft]\nmass_kg = 10000\ninertia_kgm2 = 1e6, 1e6, 1e6\ndisturbances = none\n"
			  "[body:array]\njoint = revolute\naxis = 0,0,1\nmass_kg = 1\ninertia_kgm2 = 2, 2, 2\n"
			  "position_m = 1, 0, 0\ndrive = rate\ndrive_times_s = 0\ndrive_values = 0.05\n"
			  "motor_kp = 20\nmotor_kd = 20\nmotor_max = 0.05\n";
	char *p = write_scenario("drive", txt);
	const char *extra[] = { "--set", "simulation.step_s=0.01", "--set", "output.every=1", "--set",
				"output.channels=time,joint_pos,joint_rate,joint_load", "--duration", "120", "--set",
				"attitude.w_b_rad_s=0,0,0", NULL };
	char *csv = run_ok("drive", p, extra), **h = NULL;
	GPtrArray *r = rows(csv, &h);
	int cx = col_of(h, "joint_pos_array_rad"), cv = col_of(h, "joint_rate_array_rad_s"),
	    cm = col_of(h, "joint_load_array_motor_Nm");
	double worst_m = 0, t_end = AT(r, r->len - 1, 0);
	for (guint i = 1; i < r->len; i++)
		worst_m = fmax(worst_m, fabs(AT(r, i, cm)));
	double err_x = fabs(AT(r, r->len - 1, cx) - 0.05 * t_end), err_v = fabs(AT(r, r->len - 1, cv) - 0.05);
	g_test_message("drive: largest motor torque %.17g N m (limit 0.05), at %.0f s angle error %.3g rad, "
		       "rate error %.3g rad/s", worst_m, t_end, err_x, err_v);
	g_test_message("VALIDATION|umbra sim [body:NAME] drive = rate|x_c = 0.05 t after 120 s, motor at its 0.05 N m limit|1|%.2e|1e-6|rad", err_x);
	g_assert_cmpfloat(worst_m, <=, 0.05);
	g_assert_cmpfloat(worst_m, >, 0.05 * (1 - 1e-12)); /* it did saturate */
	g_assert_cmpfloat(err_x, <, 1e-6);
	g_assert_cmpfloat(err_v, <, 1e-6);
	g_ptr_array_free(r, TRUE);
	g_strfreev(h);
	g_free(csv);
	g_free(p);
}

/* A free hub (no disturbance torque; point-mass gravity is uniform over the
 * system) with two hinged bodies on springs (one a child of the other), a
 * spherical joint and a flexible beam: the momentum and energy channels stay
 * constant (RK4, 0.01 s, 200 s). */
static void test_conservation(void)
{
	const char *txt = "[spacecraft]\nmass_kg = 200\ninertia_kgm2 = 40, 50, 60, 1, 0.5, -0.3\ndisturbances = none\n"
			  "[body:arm]\njoint = revolute\naxis = 0,0,1\nmass_kg = 4\ncom_m = 0.5, 0, 0\n"
			  "inertia_kgm2 = 0.1, 0.4, 0.4\nposition_m = 1, 0, 0\nstiffness = 2\nrest = 0.05\n"
			  "[body:forearm]\nparent = arm\njoint = revolute\naxis = 0,1,0\nmass_kg = 2\ncom_m = 0.4, 0, 0\n"
			  "inertia_kgm2 = 0.05, 0.2, 0.2\nposition_m = 1, 0, 0\nstiffness = 1\nrest = -0.05\n"
			  "[body:ball]\njoint = spherical\nmass_kg = 3\ncom_m = 0, 0, -0.3\ninertia_kgm2 = 0.2, 0.3, 0.25\n"
			  "position_m = 0, 0, -1\nstiffness = 0.5\n"
			  "[body:panel]\njoint = flexible\nposition_m = 0, 1, 0\naxis = 0,1,0\nbend_axis = 0,0,1\n"
			  "beam_length_m = 2\nbeam_mass_kg = 6\nbeam_ei_Nm2 = 900\nbeam_modes = 2\nbeam_zeta = 0\n";
	char *p = write_scenario("free", txt);
	const char *extra[] = { "--set", "simulation.step_s=0.01", "--set", "output.every=100", "--set",
				"output.channels=time,h_total_i,energy,joint_pos,modal,tip,body_q,joint_force",
				"--duration", "200", NULL };
	char *csv = run_ok("free", p, extra), **h = NULL;
	GPtrArray *r = rows(csv, &h);
	int ch = col_of(h, "h_total_i_x_Nms"), ce = col_of(h, "energy_J"), cm = col_of(h, "modal_panel_1"),
	    ca = col_of(h, "joint_pos_arm_rad");
	col_of(h, "tip_panel_dz_m");
	col_of(h, "body_q_ball_w");
	col_of(h, "joint_force_forearm_fz_N");
	col_of(h, "joint_pos_ball_w");
	double h0[3] = { AT(r, 0, ch), AT(r, 0, ch + 1), AT(r, 0, ch + 2) }, e0 = AT(r, 0, ce);
	double hn = sqrt(h0[0] * h0[0] + h0[1] * h0[1] + h0[2] * h0[2]), dh = 0, de = 0, amp = 0, arm = 0;
	for (guint i = 0; i < r->len; i++) {
		for (int k = 0; k < 3; k++)
			dh = fmax(dh, fabs(AT(r, i, ch + k) - h0[k]) / hn);
		de = fmax(de, fabs(AT(r, i, ce) - e0) / e0);
		amp = fmax(amp, fabs(AT(r, i, cm)));
		arm = fmax(arm, fabs(AT(r, i, ca)));
	}
	g_test_message("free system 200 s: |dH|/|H| %.3g, |dE|/E %.3g (E %.6g J, |H| %.6g N m s); panel mode "
		       "amplitude %.3g, arm angle up to %.3g rad", dh, de, e0, hn, amp, arm);
	g_test_message("VALIDATION|umbra sim multi-body, free (2 hinges, spherical, beam)|h_total_i, RK4 0.01 s, 200 s|%u|%.2e|1e-10|rel", r->len, dh);
	g_test_message("VALIDATION|umbra sim multi-body, free (2 hinges, spherical, beam)|energy channel, RK4 0.01 s, 200 s|%u|%.2e|1e-8|rel", r->len, de);
	g_assert_cmpfloat(arm, >, 0.08);  /* the springs moved the bodies */
	g_assert_cmpfloat(amp, >, 1e-6);  /* and the hub's motion the panel */
	g_assert_cmpfloat(dh, <, 1e-10);
	g_assert_cmpfloat(de, <, 1e-8);
	g_ptr_array_free(r, TRUE);
	g_strfreev(h);
	g_free(csv);
	g_free(p);
}

/* Exit 2, want on stderr, no output folder. */
static void expect_refused(const char *tag, const char *extra_text, const char *want)
{
	char *p = write_scenario(tag, extra_text), *out = g_strdup_printf("%s/refused-%s/sub", tmpdir, tag), *e = NULL;
	const char *args[] = { "sim", p, "-o", out, "--quiet", NULL };
	int rc = umb_test_run_argv(NULL, &e, args);
	if (rc != 2 || !strstr(e, want))
		g_error("%s: expected exit 2 and '%s', got %d: %s", tag, want, rc, e);
	if (g_file_test(out, G_FILE_TEST_EXISTS))
		g_error("%s: %s left behind after exit 2", tag, out);
	g_free(e);
	g_free(out);
	g_free(p);
}

#define HUB "[spacecraft]\nmass_kg = 100\ninertia_kgm2 = 10, 12, 8\ndisturbances = none\n"

static void test_bad_input(void)
{
	char *mf = g_strdup_printf("%s/neg.modal", tmpdir);
	g_assert_true(g_file_set_contents(mf, "umbra-modal 1\nmass_kg 6\ncom_m 0 1 0\ninertia_kgm2 2 0 2 0 0 0\n"
					  "mode -2.4 0.005 2.787 0 0 0 0 1.918\n", -1, NULL));
	expect_refused("cycle", HUB "[body:a]\nparent = b\nmass_kg = 1\ninertia_kgm2 = 1,1,1\n"
		       "[body:b]\nparent = a\nmass_kg = 1\ninertia_kgm2 = 1,1,1\n",
		       "[body:a] parent: the chain a -> b -> a");
	expect_refused("self", HUB "[body:a]\nparent = a\nmass_kg = 1\ninertia_kgm2 = 1,1,1\n",
		       "[body:a] parent: a body cannot be its own parent");
	expect_refused("noparent", HUB "[body:a]\nparent = boom\nmass_kg = 1\ninertia_kgm2 = 1,1,1\n",
		       "[body:a] parent: no [body:boom]");
	expect_refused("notpd", HUB "[body:a]\nmass_kg = 1\ninertia_kgm2 = 1,1,1,2,0,0\n",
		       "[body:a] inertia_kgm2: the inertia of a body with mass is not positive definite");
	expect_refused("zeroinertia", HUB "[body:a]\nmass_kg = 1\n",
		       "[body:a] inertia_kgm2: the inertia of a body with mass is not positive definite");
	expect_refused("negfreq", HUB "[body:p]\njoint = flexible\nmass_kg = 6\ninertia_kgm2 = 2,0.1,2\n"
		       "modal_freq_hz = 2.4, -15\nmodal_zeta = 0.01, 0.01\nmodal_partic = 2,0,0,0,0,1.9, 0.4,0,0,0,0,1\n",
		       "[body:p] modal_freq_hz: mode 2 frequency -15 Hz is not positive");
	expect_refused("partic", HUB "[body:p]\njoint = flexible\nmass_kg = 6\ninertia_kgm2 = 2,0.1,2\n"
		       "modal_freq_hz = 2.4, 15\nmodal_zeta = 0.01, 0.01\nmodal_partic = 2,0,0,0,0,1.9, 0.4,0,0,0,0\n",
		       "[body:p] modal_partic: 11 numbers for 2 modes: the participation matrix is 2 x 6");
	char *t = g_strdup_printf(HUB "[body:p]\njoint = flexible\nmodal_file = %s\n", mf);
	expect_refused("modalfile", t, "[body:p] modal_file: ");
	expect_refused("modalfile2", t, "neg.modal:5");
	g_free(t);
	expect_refused("fill", HUB "[tank:fuel]\nfill_fraction = 1.5\nslosh_mass_kg = 10\nlength_m = 0.3\n",
		       "[tank:fuel] fill_fraction = 1.5: outside [0, 1]");
	expect_refused("fillpoints", HUB "[tank:fuel]\nfill_fraction = 0.9\nfill_points = 0.2, 0.8\n"
		       "slosh_mass_kg = 10, 5\nlength_m = 0.3, 0.2\n",
		       "[tank:fuel] fill_fraction = 0.9: outside the fill_points 0.2 .. 0.8");
	expect_refused("slosh", HUB "[tank:fuel]\nfill_fraction = 0.5\nslosh_mass_kg = 0\nlength_m = 0.3\n",
		       "[tank:fuel] slosh");
	expect_refused("drive", HUB "[body:a]\njoint = revolute\nmass_kg = 1\ninertia_kgm2 = 1,1,1\ndrive = angle\n"
		       "drive_times_s = 0, 10\ndrive_values = 0, 1\n",
		       "[body:a] motor_max: a driven joint needs a motor limit > 0");
	expect_refused("axis", HUB "[body:a]\njoint = revolute\naxis = 1,1,0\nmass_kg = 1\ninertia_kgm2 = 1,1,1\n",
		       "[body:a] axis: (1, 1, 0) is not a unit vector");
	{
		/* named points: a shape of an undeclared point, a point short of a mode */
		static const char *const bad[][2] = {
			{ "shape tip 1 0 0 0 0 0 1\n", "shape of point tip before its 'point' record" },
			{ "point tip 0 2 0\n", "point tip has no shape for mode 1" },
			{ "point tip 0 2 0\nshape tip 1 0 0 0 0 0 1\nshape tip 2 0 0 0 0 0 1\n", "mode 2, the file has 1 modes" },
			{ "point t.p 0 2 0\n", "point needs a point name" },
		};
		for (size_t k = 0; k < G_N_ELEMENTS(bad); k++) {
			char *pf = g_strdup_printf("%s/points%zu.modal", tmpdir, k), *tag = g_strdup_printf("points%zu", k);
			char *txt = g_strconcat("umbra-modal 1\nmass_kg 6\ncom_m 0 1 0\ninertia_kgm2 2 0 2 0 0 0\n"
						"mode 2.4 0.005 2.787 0 0 0 0 1.918\n", bad[k][0], NULL);
			g_assert_true(g_file_set_contents(pf, txt, -1, NULL));
			char *sc = g_strdup_printf(HUB "[body:p]\njoint = flexible\nmodal_file = %s\n", pf);
			expect_refused(tag, sc, bad[k][1]);
			g_free(sc);
			g_free(txt);
			g_free(tag);
			g_free(pf);
		}
	}
	expect_refused("name", HUB "[body:a.b]\nmass_kg = 1\ninertia_kgm2 = 1,1,1\n",
		       "a body or tank name is letters");
	expect_refused("key", HUB "[body:a]\nmass_kg = 1\ninertia_kgm2 = 1,1,1\nstifness = 3\n",
		       "[body:a] unknown key 'stifness' (did you mean 'stiffness'");
	g_free(mf);
}

/* Named points of a modal file (docs/modal-data.md point / shape records):
 * the cantilever generator's data written to a file with a point "tip"
 * that carries the generator's tip shapes; the hub spun up so that the
 * rotation excites the modes.  The file body's point_panel_tip columns must
 * equal the generator body's tip columns (%.17g round trip: exact, bound
 * 1e-12 of the largest deflection), which the issue names as the check. */
static void test_modal_points(void)
{
	struct umb_mb_body_def d;
	struct umb_err err = { 0 };
	double tip[10][6];
	const double axis[3] = { 0, 1, 0 }, bend[3] = { 0, 0, 1 };
	memset(&d, 0, sizeof d);
	g_assert_cmpint(umb_mb_cantilever(&d, 2.0, 6.0, 900.0, 3, 0.002, axis, bend, tip, &err), ==, UMB_OK);
	GString *f = g_string_new("umbra-modal 1\n");
	char *t = umb_test_strdup_printf_c("mass_kg %.17g\ncom_m %.17g %.17g %.17g\ninertia_kgm2 %.17g %.17g %.17g %.17g "
					   "%.17g %.17g\n", d.mass_kg, d.com_c[0], d.com_c[1], d.com_c[2],
					   d.inertia_c[0][0], d.inertia_c[1][1], d.inertia_c[2][2], d.inertia_c[0][1],
					   d.inertia_c[0][2], d.inertia_c[1][2]);
	g_string_append(f, t);
	g_free(t);
	for (size_t k = 0; k < d.n_modes; k++) {
		t = umb_test_strdup_printf_c("mode %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n",
					     d.freq_rad_s[k] / (2 * G_PI), d.zeta[k], d.partic[k][0], d.partic[k][1],
					     d.partic[k][2], d.partic[k][3], d.partic[k][4], d.partic[k][5]);
		g_string_append(f, t);
		g_free(t);
	}
	g_string_append(f, "point root 0 0 0   # the clamp: no deflection\npoint tip 0 2 0\n");
	for (size_t k = 0; k < d.n_modes; k++) {
		t = umb_test_strdup_printf_c("shape tip %zu %.17g %.17g %.17g %.17g %.17g %.17g\nshape root %zu 0 0 0 0 0 0\n",
					     k + 1, tip[k][0], tip[k][1], tip[k][2], tip[k][3], tip[k][4], tip[k][5], k + 1);
		g_string_append(f, t);
		g_free(t);
	}
	char *mf = g_strdup_printf("%s/panel.modal", tmpdir);
	g_assert_true(g_file_set_contents(mf, f->str, -1, NULL));
	g_string_free(f, TRUE);
	const char *hub = "[spacecraft]\nmass_kg = 60\ninertia_kgm2 = 10, 12, 8\ndisturbances = none\n";
	char *gen_txt = g_strconcat(hub, "[body:panel]\njoint = flexible\nposition_m = 0, 0.5, 0\naxis = 0,1,0\n"
				    "bend_axis = 0,0,1\nbeam_length_m = 2\nbeam_mass_kg = 6\nbeam_ei_Nm2 = 900\n"
				    "beam_modes = 3\nbeam_zeta = 0.002\n", NULL);
	char *file_txt = g_strdup_printf("%s[body:panel]\njoint = flexible\nposition_m = 0, 0.5, 0\nmodal_file = %s\n",
					 hub, mf);
	char *pg = write_scenario("points-gen", gen_txt), *pf = write_scenario("points-file", file_txt);
	const char *xg[] = { "--set", "simulation.step_s=0.01", "--set", "output.every=10", "--set",
			     "output.channels=time,tip", "--set", "attitude.w_b_rad_s=0.02,0.01,0.05", "--duration", "60",
			     NULL };
	const char *xf[] = { "--set", "simulation.step_s=0.01", "--set", "output.every=10", "--set",
			     "output.channels=time,point", "--set", "attitude.w_b_rad_s=0.02,0.01,0.05", "--duration", "60",
			     NULL };
	char *cg = run_ok("points-gen", pg, xg), *cf = run_ok("points-file", pf, xf), **hg = NULL, **hf = NULL;
	GPtrArray *rg = rows(cg, &hg), *rf = rows(cf, &hf);
	static const char *const comp[6] = { "rx_rad", "ry_rad", "rz_rad", "dx_m", "dy_m", "dz_m" };
	double scale = 0, worst = 0, root = 0;
	g_assert_cmpuint(rg->len, ==, rf->len);
	for (int c = 0; c < 6; c++) {
		char *ng = g_strdup_printf("tip_panel_%s", comp[c]), *nf = g_strdup_printf("point_panel_tip_%s", comp[c]);
		char *nr = g_strdup_printf("point_panel_root_%s", comp[c]);
		int ig = col_of(hg, ng), jf = col_of(hf, nf), jr = col_of(hf, nr);
		for (guint i = 0; i < rg->len; i++) {
			if (c >= 3)
				scale = fmax(scale, fabs(AT(rg, i, ig)));
			worst = fmax(worst, fabs(AT(rg, i, ig) - AT(rf, i, jf)));
			root = fmax(root, fabs(AT(rf, i, jr)));
		}
		g_free(ng);
		g_free(nf);
		g_free(nr);
	}
	g_test_message("modal-file point tip vs generator tip: max diff %.3g, largest deflection %.3g m, root %.3g",
		       worst, scale, root);
	g_test_message("VALIDATION|modal-file named point|point 'tip' (generator's tip shapes in the file) = cantilever "
		       "generator's tip channel, spinning hub|%u|%.2g|1e-12|rel", rg->len * 6, worst / scale);
	g_assert_cmpfloat(scale, >, 1e-7);
	g_assert_cmpfloat(worst, <=, 1e-12 * scale);
	g_assert_cmpfloat(root, ==, 0);
	g_ptr_array_unref(rg);
	g_ptr_array_unref(rf);
	g_strfreev(hg);
	g_strfreev(hf);
	g_free(cg);
	g_free(cf);
	g_free(pg);
	g_free(pf);
	g_free(gen_txt);
	g_free(file_txt);
	g_free(mf);
}

int main(int argc, char **argv)
{
	int rc;
	g_test_init(&argc, &argv, NULL);
	tmpdir = g_dir_make_tmp("umbra-test-sim-mb-XXXXXX", NULL);
	g_test_add_func("/sim-multibody/fixed-equals-rigid", test_fixed_equals_rigid);
	g_test_add_func("/sim-multibody/spring-frequency", test_spring_frequency);
	g_test_add_func("/sim-multibody/driven-joint", test_driven_joint);
	g_test_add_func("/sim-multibody/conservation", test_conservation);
	g_test_add_func("/sim-multibody/modal-points", test_modal_points);
	g_test_add_func("/sim-multibody/bad-input", test_bad_input);
	rc = g_test_run();
	umb_test_rm_rf(tmpdir);
	g_free(tmpdir);
	return rc;
}
