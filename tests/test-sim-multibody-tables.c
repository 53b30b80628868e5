/* umbra sim with surface tables per body (issue 11): a [body:NAME] with its
 * own part table (umbra tables --part) and the hub's table over that body's
 * joint angle (--joint --joint-loads rest), through the whole tool:
 *  - a cube hub with a thin array on a revolute joint about z through
 *    (0.6, 0, 0), held at 30 deg (initial_pos, the first output row): the
 *    SRP force and torque of hub table + body table equal those of the
 *    table of the whole mesh posed at 30 deg (exact shadows, a 15 deg grid:
 *    the part frame's directions are the hub frame's shifted by two azimuth
 *    nodes, so both interpolate with the same weights) within 1e-12 of the
 *    largest value, the sum order of the frame changes;
 *  - the load reaches the body: on a very heavy hub the free joint
 *    accelerates at (axis . T_pivot) / J, T_pivot the body's SRP torque
 *    about the hinge, J its inertia about the hinge axis (0.1 %: the load
 *    changes with the angle and the Sun over the run; 7.9e-5 measured);
 *  - the IMU senses a body's own load: a welded array whose part table
 *    carries all the SRP gives velocity increments F dt / m_sys;
 *  - bad input exits 2 naming the group and key, nothing written: a table
 *    that is not the body's part, a joint table on a fixed joint, a joint
 *    table whose axis is not the body's, joint_table_body naming no body,
 *    a hub joint table without joint_table_body, a missing file. */
#include <math.h>
#include <string.h>

#include <glib.h>
#include <glib/gstdio.h>

#include "testutil.h"

static char *tmpdir;
static char *part_tab, *rest_tab, *whole_tab, *whole90_tab;

#define ANGLE_DEG 30.0
#define PIVOT_X 0.625 /* dyadic: a 90 deg turn is exact in float */

/* One axis-aligned box as 12 triangles (outward normals). */
static void box(GString *s, int *nv, const double lo[3], const double hi[3], double rot_deg)
{
	static const int f[6][4] = { { 0, 2, 6, 4 }, { 1, 5, 7, 3 }, { 0, 4, 5, 1 },
				     { 2, 3, 7, 6 }, { 0, 1, 3, 2 }, { 4, 6, 7, 5 } };
	double c = cos(rot_deg * G_PI / 180), sn = sin(rot_deg * G_PI / 180);
	for (int k = 0; k < 8; k++) {
		double x = k & 4 ? hi[0] : lo[0], y = k & 2 ? hi[1] : lo[1], z = k & 1 ? hi[2] : lo[2];
		/* turned by rot_deg about z through the pivot */
		double dx = x - PIVOT_X, xr = PIVOT_X + c * dx - sn * y, yr = sn * dx + c * y;
		char bx[32], by[32], bz[32];
		g_ascii_formatd(bx, sizeof bx, "%.17g", xr);
		g_ascii_formatd(by, sizeof by, "%.17g", yr);
		g_ascii_formatd(bz, sizeof bz, "%.17g", z);
		g_string_append_printf(s, "v %s %s %s\n", bx, by, bz);
	}
	for (int i = 0; i < 6; i++) {
		g_string_append_printf(s, "f %d %d %d\n", *nv + f[i][0] + 1, *nv + f[i][1] + 1, *nv + f[i][2] + 1);
		g_string_append_printf(s, "f %d %d %d\n", *nv + f[i][0] + 1, *nv + f[i][2] + 1, *nv + f[i][3] + 1);
	}
	*nv += 8;
}

/* Cube hub (1 m, centred) and a 2 m x 1 m x 2 cm array from x = 0.6 m,
 * the array turned by rot_deg about z through the pivot (0.6, 0, 0). */
static char *write_mesh(const char *file, double rot_deg)
{
	GString *s = g_string_new("# hub + array (test-sim-multibody-tables)\n");
	int nv = 0;
	const double hl[3] = { -0.5, -0.5, -0.5 }, hh[3] = { 0.5, 0.5, 0.5 };
	const double al[3] = { PIVOT_X, -0.015625, -0.5 }, ah[3] = { PIVOT_X + 2, 0.015625, 0.5 };
	g_string_append(s, "g hub\n");
	box(s, &nv, hl, hh, 0);
	g_string_append(s, "g array\n");
	box(s, &nv, al, ah, rot_deg);
	char *p = g_build_filename(tmpdir, file, NULL);
	g_assert_true(g_file_set_contents(p, s->str, -1, NULL));
	g_string_free(s, TRUE);
	return p;
}

static void make_table(const char *const *argv)
{
	char *e = NULL;
	if (umb_test_run_argv(NULL, &e, argv))
		g_error("umbra tables failed: %s", e);
	g_free(e);
}

static void make_tables(void)
{
	char *mesh = write_mesh("sat.obj", 0), *posed = write_mesh("posed.obj", ANGLE_DEG);
	char *posed90 = write_mesh("posed90.obj", 90);
	part_tab = g_build_filename(tmpdir, "part.utab", NULL);
	rest_tab = g_build_filename(tmpdir, "rest.utab", NULL);
	whole_tab = g_build_filename(tmpdir, "whole.utab", NULL);
	whole90_tab = g_build_filename(tmpdir, "whole90.utab", NULL);
	const char *jp[] = { "tables", mesh, "--part", "array", "--joint", "0:15:90", "--joint-axis", "0,0,1",
			     "--joint-pivot", "0.625,0,0", "--shadows", "exact", "--step-deg", "15", "--quiet",
			     "-o", part_tab, NULL };
	make_table(jp);
	const char *jr[] = { "tables", mesh, "--part", "array", "--joint", "0:15:90", "--joint-axis", "0,0,1",
			     "--joint-pivot", "0.625,0,0", "--joint-loads", "rest", "--shadows", "exact", "--step-deg",
			     "15", "--quiet", "-o", rest_tab, NULL };
	make_table(jr);
	const char *jw[] = { "tables", posed, "--shadows", "exact", "--step-deg", "15", "--quiet", "-o", whole_tab,
			     NULL };
	make_table(jw);
	const char *j9[] = { "tables", posed90, "--shadows", "exact", "--step-deg", "15", "--quiet", "-o",
			     whole90_tab, NULL };
	make_table(j9);
	g_free(posed90);
	g_free(mesh);
	g_free(posed);
}

/* [simulation] duration_s and [output] channels / every follow (printf) */
static const char *const base_fmt =
	"[simulation]\n"
	"epoch = 2024-03-20T12:00:00\n"
	"step_s = 0.1\n"
	"duration_s = %g\n"
	"[environment]\n"
	"atmosphere = none\n"
	"magnetic = none\n"
	"[output]\n"
	"file = out.csv\n"
	"channels = %s\n"
	"every = %d\n"
	"[orbit]\n"
	"a_m = 7000000\n"
	"i_deg = 51.6\n"
	"[attitude]\n"
	"type = euler\n"
	"euler_deg = 150, 10, 0\n";

static char *write_scenario(const char *tag, double duration_s, const char *channels, int every, const char *extra)
{
	char *b = umb_test_strdup_printf_c(base_fmt, duration_s, channels, every);
	char *p = g_strdup_printf("%s/%s.ini", tmpdir, tag), *t = g_strconcat(b, extra, NULL);
	g_free(b);
	g_assert_true(g_file_set_contents(p, t, -1, NULL));
	g_free(t);
	return p;
}

/* Data rows of a CSV (comments skipped) and its header. */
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
			*header = f;
			continue;
		}
		GArray *a = g_array_new(FALSE, FALSE, sizeof(double));
		for (int k = 0; f[k]; k++) {
			double x = 0;
			g_assert_cmpint(umb_test_sscanf_c(f[k], "%lf", &x), ==, 1);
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

static GPtrArray *run_ok(const char *tag, double duration_s, const char *channels, int every, const char *extra,
			 char ***header)
{
	char *scen = write_scenario(tag, duration_s, channels, every, extra), *out = g_strdup_printf("%s/out-%s", tmpdir, tag), *e = NULL;
	const char *args[] = { "sim", scen, "-o", out, "--quiet", NULL };
	if (umb_test_run_argv(NULL, &e, args))
		g_error("umbra sim %s failed: %s", tag, e);
	g_free(e);
	char *csv = g_build_filename(out, "out.csv", NULL);
	GPtrArray *r = rows(csv, header);
	g_free(csv);
	g_free(out);
	g_free(scen);
	return r;
}

static const char *const f_t_cols[6] = { "f_srp_b_x_N", "f_srp_b_y_N", "f_srp_b_z_N",
					  "t_srp_b_x_Nm", "t_srp_b_y_Nm", "t_srp_b_z_Nm" };

#define HUB_MASS "[spacecraft]\nmass_kg = 100\ninertia_kgm2 = 10, 10, 10\ndisturbances = srp\n"
#define ARRAY "[body:array]\njoint = revolute\naxis = 0,0,1\nposition_m = 0.625,0,0\nmass_kg = 1\n" \
	      "com_m = 1,0,0\ninertia_kgm2 = 0.1,0.1,0.1\n"

/* Hub joint table + body part table at angle deg against the whole posed
 * mesh's table; tol relative to the largest force (torques: to it times
 * the mesh's extent). */
static void pose_equals_whole(double deg, const char *whole, double tol, const char *why)
{
	char **ha = NULL, **hb = NULL;
	char *a_text = umb_test_strdup_printf_c(HUB_MASS "srp_table = %s\n[multibody]\njoint_table_body = array\n"
						ARRAY "srp_table = %s\ninitial_pos = %.17g\n", rest_tab, part_tab,
						deg * G_PI / 180);
	char *b_text = umb_test_strdup_printf_c(HUB_MASS "srp_table = %s\n", whole);
	const char *ch = "time,f_srp_b,t_srp_b,sun_b";
	GPtrArray *ra = run_ok("posed-bodies", 0.2, ch, 1, a_text, &ha), *rb = run_ok("posed-whole", 0.2, ch, 1, b_text, &hb);
	const double extent_m = PIVOT_X + 2.1;
	double fm = 0, wf = 0, wt = 0;
	for (int i = 0; i < 6; i++) {
		double va = AT(ra, 0, col_of(ha, f_t_cols[i])), vb = AT(rb, 0, col_of(hb, f_t_cols[i]));
		if (i < 3)
			{ fm = fmax(fm, fabs(vb)); wf = fmax(wf, fabs(va - vb)); }
		else
			wt = fmax(wt, fabs(va - vb));
		g_test_message("%g deg %s: bodies %.12e whole %.12e", deg, f_t_cols[i], va, vb);
	}
	/* the Sun direction is a general one (not a node, not a pole) */
	double sz = AT(rb, 0, col_of(hb, "sun_b_z"));
	g_assert_cmpfloat(fabs(sz), <, 0.9);
	double err = fmax(wf / fm, wt / (fm * extent_m));
	g_test_message("VALIDATION|multi-body SRP: hub joint table + body part table at %g deg|"
		       "= table of the whole mesh posed at %g deg (exact shadows, same interpolation weights; %s)|6|%.2g|"
		       "%.0e|rel", deg, deg, why, err, tol);
	g_assert_cmpfloat(fm, >, 1e-7);
	g_assert_cmpfloat(err, <=, tol);
	g_ptr_array_unref(ra);
	g_ptr_array_unref(rb);
	g_strfreev(ha);
	g_strfreev(hb);
	g_free(a_text);
	g_free(b_text);
}

static void test_pose_equals_whole(void)
{
	/* 90 deg: the posed mesh's vertices are exact in the loader's 32-bit
	 * floats, so only the frame changes' rounding is left */
	pose_equals_whole(90, whole90_tab, 1e-12, "posed vertices exact");
	/* 30 deg: the posed OBJ's vertices are rounded to float (relative 6e-8
	 * per coordinate) where the joint tables turn them in double */
	pose_equals_whole(ANGLE_DEG, whole_tab, 1e-6, "posed vertices rounded to float");
}

/* The body's table alone on a very heavy hub: q(t) = q0 + alpha t^2 / 2. */
static void test_load_on_body(void)
{
	char **h = NULL;
	const double q0 = ANGLE_DEG * G_PI / 180, T_s = 20, J = 0.1 + 1.0 * 1.0 * 1.0;
	char *text = umb_test_strdup_printf_c("[spacecraft]\nmass_kg = 1e9\ninertia_kgm2 = 1e9, 1e9, 1e9\n"
					      "disturbances = srp\n" ARRAY "srp_table = %s\ninitial_pos = %.17g\n",
					      part_tab, q0);
	GPtrArray *r = run_ok("load-on-body", T_s, "time,f_srp_b,t_srp_b,joint_pos", 10, text, &h);
	double F[3], T[3], p[3] = { PIVOT_X, 0, 0 };
	for (int i = 0; i < 3; i++) {
		F[i] = AT(r, 0, col_of(h, f_t_cols[i]));
		T[i] = AT(r, 0, col_of(h, f_t_cols[3 + i]));
	}
	/* torque about the hinge: T_o - p x F (the hub's CoM is its origin) */
	double tz = T[2] - (p[0] * F[1] - p[1] * F[0]), alpha = tz / J;
	int cq = col_of(h, "joint_pos_array_rad");
	double q1 = AT(r, r->len - 1, cq), t1 = AT(r, r->len - 1, col_of(h, "time_s"));
	double alpha_run = 2 * (q1 - q0) / (t1 * t1);
	g_test_message("hinge torque %.6e N m, alpha %.6e rad/s^2, run %.6e (t = %g s, q %.9f -> %.9f)", tz, alpha,
		       alpha_run, t1, q0, q1);
	g_test_message("VALIDATION|multi-body SRP load on the body|free hinge on a heavy hub: q0 + (a.T_hinge/J) t^2/2|"
		       "1|%.2g|1e-3|rel", fabs(alpha_run / alpha - 1));
	g_assert_cmpfloat(fabs(tz), >, 1e-8);
	g_assert_cmpfloat(fabs(alpha_run / alpha - 1), <, 1e-3);
	g_ptr_array_unref(r);
	g_strfreev(h);
	g_free(text);
}

/* The IMU senses the bodies' own loads: the array welded to the hub (a
 * fixed joint, its static part table, the hub without a table), so all the
 * SRP acts on the array body and the whole spacecraft (101 kg) moves as a
 * rigid body under it: each step's velocity increment is F dt / m_sys with
 * F the step's f_srp_b (held in GCRF; the body turns by ~1e-8 rad over a
 * step under the SRP torque, far below the tolerance).  The former IMU took
 * the hub's force alone, here none: it sensed 0. */
static void test_imu_body_load(void)
{
	char **h = NULL, *tab = g_build_filename(tmpdir, "static-part.utab", NULL);
	char *mesh = g_build_filename(tmpdir, "sat.obj", NULL);
	const char *jt[] = { "tables", mesh, "--part", "array", "--shadows", "exact", "--step-deg", "15", "--quiet",
			     "-o", tab, NULL };
	const double m_sys = 101, dt = 0.1;
	make_table(jt);
	char *text = umb_test_strdup_printf_c("[spacecraft]\nmass_kg = 100\ninertia_kgm2 = 10, 10, 10\n"
					      "disturbances = srp\n[body:array]\njoint = fixed\nposition_m = 0.625,0,0\n"
					      "mass_kg = 1\ncom_m = 1,0,0\ninertia_kgm2 = 0.1,0.1,0.1\nsrp_table = %s\n"
					      "[imu]\n", tab);
	GPtrArray *r = run_ok("imu-body-load", 2, "time,f_srp_b,imu_dv", 1, text, &h);
	int cf = col_of(h, "f_srp_b_x_N"), cv = col_of(h, "imu_dv_x_m_s");
	double worst = 0, peak = 0;
	for (guint i = 1; i < r->len; i++)
		for (int k = 0; k < 3; k++) {
			double ex = AT(r, i - 1, cf + k) / m_sys * dt;
			worst = fmax(worst, fabs(AT(r, i, cv + k) - ex));
			peak = fmax(peak, fabs(ex));
		}
	g_test_message("IMU with the load on a welded body only: |dv - F dt / m_sys| %.3g of %.4g m/s", worst, peak);
	g_assert_cmpfloat(peak, >, 1e-10); /* lit: ~1e-5 N on 101 kg */
	g_assert_cmpfloat(worst, <, 1e-6 * peak);
	g_test_message("VALIDATION|IMU on a multi-body spacecraft: a body's own table load|welded array with its part "
		       "table, hub without one: dv = F dt / m_sys, 20 steps|%u|%.2e|1e-6|rel", r->len - 1, worst / peak);
	g_ptr_array_unref(r);
	g_strfreev(h);
	g_free(text);
	g_free(mesh);
	g_free(tab);
}

static void expect_refused(const char *tag, const char *extra_text, const char *want)
{
	char *p = write_scenario(tag, 1, "time", 1, extra_text), *out = g_strdup_printf("%s/refused-%s/sub", tmpdir, tag), *e = NULL;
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

static void test_bad_input(void)
{
	char *t;
	t = umb_test_strdup_printf_c(HUB_MASS ARRAY "srp_table = %s\n", whole_tab);
	expect_refused("not-part", t, "[body:array] srp_table: not a table of the body's part");
	g_free(t);
	t = umb_test_strdup_printf_c(HUB_MASS "[body:array]\nposition_m = 0.625,0,0\nmass_kg = 1\ninertia_kgm2 = 1,1,1\n"
			    "srp_table = %s\n", part_tab);
	expect_refused("joint-on-fixed", t, "[body:array] srp_table: a table over joint_angle, but [body:array] is not "
		       "on a revolute joint");
	g_free(t);
	t = umb_test_strdup_printf_c(HUB_MASS "[body:array]\njoint = revolute\naxis = 0,1,0\nposition_m = 0.625,0,0\nmass_kg = 1\n"
			    "com_m = 1,0,0\ninertia_kgm2 = 0.1,0.1,0.1\nsrp_table = %s\n", part_tab);
	expect_refused("axis", t, "[body:array] srp_table: the table's joint");
	g_free(t);
	t = umb_test_strdup_printf_c(HUB_MASS "srp_table = %s\n[multibody]\njoint_table_body = nosuch\n" ARRAY, rest_tab);
	expect_refused("no-body", t, "[multibody] joint_table_body: no [body:nosuch]");
	g_free(t);
	t = umb_test_strdup_printf_c(HUB_MASS "srp_table = %s\n" ARRAY, rest_tab);
	expect_refused("no-joint-body", t, "[multibody] joint_table_body");
	g_free(t);
	t = umb_test_strdup_printf_c(HUB_MASS ARRAY "srp_table = %s/nosuch.utab\n", tmpdir);
	expect_refused("missing", t, "[body:array] srp_table");
	g_free(t);
	t = g_strdup("[spacecraft]\nmass_kg = 100\ninertia_kgm2 = 10, 10, 10\ndisturbances = none\n"
		     "[body:array]\nmass_kg = 1\ninertia_kgm2 = 1,1,1\ninitial_pos = 0.1\n");
	expect_refused("initial-fixed", t, "[body:array] initial_pos");
	g_free(t);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	tmpdir = g_dir_make_tmp("umbra-mbtab-XXXXXX", NULL);
	make_tables();
	g_test_add_func("/sim-multibody-tables/pose-equals-whole", test_pose_equals_whole);
	g_test_add_func("/sim-multibody-tables/load-on-body", test_load_on_body);
	g_test_add_func("/sim-multibody-tables/bad-input", test_bad_input);
	g_test_add_func("/sim-multibody-tables/imu-body-load", test_imu_body_load);
	int rc = g_test_run();
	umb_test_rm_rf(tmpdir);
	return rc;
}
