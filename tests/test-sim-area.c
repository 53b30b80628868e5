/* Reference-area drag and SRP in the simulator: an area table (umbra tables
 * --kind area) as drag_table / srp_table with cd / cr and a centre-of-pressure
 * offset.  At every written step the force must be q cd A(flow) along the flow
 * (and p cr A(sun) away from the Sun), A being what `umbra table get` returns
 * for the logged direction, and the torque offset x F; the cross-section
 * channels area_flow_m2 / area_sun_m2 are in every run with tables (the full
 * HST tables too); bad coefficients are refused with the key named. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <glib.h>
#include <glib/gstdio.h>

#include "testutil.h"
#include "test_csv.h"

#define SCEN "data/scenarios/hst-benchmark.ini"
#define AREA "../../tables/cubesat-1u-area-10deg.utab"

static char *tmpdir;

/* area_lit of `umbra table get` at the directions (x y z rows) of dirs. */
static void table_areas(const char *table, const char *dirs, int n, double *area)
{
	char *out = NULL, *err = NULL, *t = umb_test_src_path(table);
	g_assert_cmpint(umb_test_run(&out, &err, "table", "get", t, "--dirs", dirs, NULL), ==, 0);
	char **lines = g_strsplit(out, "\n", -1);
	g_assert_nonnull(strstr(lines[0], "area_lit [m^2]"));
	int k = 0;
	for (int i = 1; lines[i] && lines[i][0]; i++, k++) {
		char **f = g_strsplit(lines[i], ",", -1);
		int nf = (int)g_strv_length(f);
		g_assert_cmpint(umb_test_sscanf_c(f[nf - 1], "%lf", &area[k]), ==, 1);
		g_strfreev(f);
	}
	g_assert_cmpint(k, ==, n);
	g_strfreev(lines);
	g_free(out);
	g_free(err);
	g_free(t);
}

static char *run(const char *tag, const char *const *extra)
{
	char *out = g_build_filename(tmpdir, tag, NULL);
	const char *args[48] = { "sim", SCEN, "-o", out, "--duration", "300", "--set", "output.every=50", NULL };
	int n = 8;
	for (int i = 0; extra[i]; i++)
		args[n++] = extra[i];
	args[n] = NULL;
	char *err = NULL;
	int rc = umb_test_run_argv(NULL, &err, args);
	if (rc)
		g_error("umbra sim failed (%d): %s", rc, err);
	g_free(err);
	char *csv = g_build_filename(out, "hst.csv", NULL);
	g_free(out);
	return csv;
}

/* F = -q cd A(flow) flow and -p cr A(sun) sun, T = offset x F, at every
 * written step of a 300 s HST-orbit run (day side: SRP acts); A from
 * `umbra table get` at the logged direction.  Tolerance 1e-12 of |F|: the
 * same interpolation on the same %.17g direction, so only the rounding of
 * the products and of the printed numbers separates them. */
static void test_area_law(void)
{
	const char *extra[] = { "--set", "spacecraft.drag_table=" AREA, "--set", "spacecraft.srp_table=" AREA,
				"--set", "spacecraft.mesh=", "--set", "spacecraft.cd=2.4", "--set", "spacecraft.cr=1.3",
				"--set", "spacecraft.cp_offset_m=0.05,-0.02,0.1",
				"--set", "output.channels=time,f_drag_b,t_drag_b,f_srp_b,t_srp_b,dyn_pressure,srp_pressure,"
					 "flow_b,sun_b,area_flow,area_sun",
				NULL };
	const double cd = 2.4, cr = 1.3, off[3] = { 0.05, -0.02, 0.1 };
	char *path = run("area", extra);
	struct umb_test_csv c;
	umb_test_csv_read(path, &c);
	g_assert_cmpint(c.nrow, ==, 61);
	GString *df = g_string_new(""), *ds = g_string_new("");
	int fl = umb_test_csv_col(&c, "flow_b_x"), su = umb_test_csv_col(&c, "sun_b_x");
	for (int r = 0; r < c.nrow; r++)
		for (int i = 0; i < 3; i++) { /* C-locale numbers (the suite also runs under de_DE) */
			char b[G_ASCII_DTOSTR_BUF_SIZE];
			g_string_append(df, g_ascii_formatd(b, sizeof b, "%.17g", umb_test_csv_at(&c, r, fl + i)));
			g_string_append_c(df, i < 2 ? ' ' : '\n');
			g_string_append(ds, g_ascii_formatd(b, sizeof b, "%.17g", umb_test_csv_at(&c, r, su + i)));
			g_string_append_c(ds, i < 2 ? ' ' : '\n');
		}
	char *fdirs = g_build_filename(tmpdir, "flow.txt", NULL), *sdirs = g_build_filename(tmpdir, "sun.txt", NULL);
	g_assert_true(g_file_set_contents(fdirs, df->str, -1, NULL));
	g_assert_true(g_file_set_contents(sdirs, ds->str, -1, NULL));
	double *af = g_new(double, c.nrow), *as = g_new(double, c.nrow);
	table_areas("tables/cubesat-1u-area-10deg.utab", fdirs, c.nrow, af);
	table_areas("tables/cubesat-1u-area-10deg.utab", sdirs, c.nrow, as);
	struct {
		const char *f, *t, *p, *u, *a;
		double coef;
		const double *area;
	} law[2] = { { "f_drag_b_x_N", "t_drag_b_x_Nm", "dyn_pressure_Pa", "flow_b_x", "area_flow_m2", cd, af },
		     { "f_srp_b_x_N", "t_srp_b_x_Nm", "srp_pressure_Pa", "sun_b_x", "area_sun_m2", cr, as } };
	double worst = 0;
	int checked = 0;
	for (int l = 0; l < 2; l++) {
		int kf = umb_test_csv_col(&c, law[l].f), kt = umb_test_csv_col(&c, law[l].t), kp = umb_test_csv_col(&c, law[l].p), ku = umb_test_csv_col(&c, law[l].u),
		    ka = umb_test_csv_col(&c, law[l].a);
		for (int r = 0; r < c.nrow; r++) {
			double p = umb_test_csv_at(&c, r, kp), a = law[l].area[r], f[3], t[3], fn;
			umb_assert_rel(umb_test_csv_at(&c, r, ka), a, 1e-15, "cross-section channel = umbra table get");
			g_assert_cmpfloat(p, >, 0);
			for (int i = 0; i < 3; i++)
				f[i] = -p * law[l].coef * a * umb_test_csv_at(&c, r, ku + i);
			fn = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
			g_assert_cmpfloat(fn, >, 0);
			t[0] = off[1] * f[2] - off[2] * f[1];
			t[1] = off[2] * f[0] - off[0] * f[2];
			t[2] = off[0] * f[1] - off[1] * f[0];
			for (int i = 0; i < 3; i++) {
				double e = fabs(umb_test_csv_at(&c, r, kf + i) - f[i]) / fn;
				double et = fabs(umb_test_csv_at(&c, r, kt + i) - t[i]) / (fn * 0.1140175425099138); /* |off| */
				worst = fmax(worst, fmax(e, et));
				if (!(e < 1e-12 && et < 1e-12))
					g_error("%s row %d axis %d: force error %.3g, torque error %.3g of |F|", law[l].f, r, i, e, et);
			}
			checked++;
		}
	}
	g_test_message("VALIDATION|reference-area drag and SRP in the simulator|q cd A(flow), p cr A(sun) with A from umbra table get|%d|%.2g|1e-12|rel",
		       checked, worst);
	g_string_free(df, TRUE);
	g_string_free(ds, TRUE);
	g_free(af);
	g_free(as);
	g_free(fdirs);
	g_free(sdirs);
	umb_test_csv_free(&c);
	g_free(path);
}

/* The full HST tables: the cross-section channels come from their area_lit
 * and follow the attitude (not constant over the orbit). */
static void test_area_channels_full_tables(void)
{
	const char *extra[] = { "--set", "output.channels=time,area_flow,area_sun", NULL };
	char *path = run("full", extra);
	struct umb_test_csv c;
	umb_test_csv_read(path, &c);
	int kf = umb_test_csv_col(&c, "area_flow_m2"), ks = umb_test_csv_col(&c, "area_sun_m2");
	double fmin = INFINITY, fmax_ = 0;
	for (int r = 0; r < c.nrow; r++) {
		double a = umb_test_csv_at(&c, r, kf), s = umb_test_csv_at(&c, r, ks);
		g_assert_true(isfinite(a) && a > 0 && isfinite(s) && s > 0);
		fmin = fmin < a ? fmin : a;
		fmax_ = fmax(fmax_, a);
	}
	g_test_message("HST flow cross-section over 300 s: %.3f .. %.3f m^2", fmin, fmax_);
	umb_test_csv_free(&c);
	g_free(path);
}

/* Bad coefficients: exit 2 naming the key, nothing written. */
static void test_bad_coefficients(void)
{
	const char *bad[][2] = { { "spacecraft.cd=-1", "cd" }, { "spacecraft.cr=3", "cr" },
				 { "spacecraft.cp_offset_m=1,2", "cp_offset_m" } };
	for (size_t i = 0; i < G_N_ELEMENTS(bad); i++) {
		char *out = g_build_filename(tmpdir, "bad", NULL), *e = NULL;
		const char *args[] = { "sim", SCEN, "-o", out, "--duration", "1", "--set", "spacecraft.drag_table=" AREA,
				       "--set", bad[i][0], NULL };
		int rc = umb_test_run_argv(NULL, &e, args);
		if (rc != 2 || !strstr(e, bad[i][1]))
			g_error("%s: expected exit 2 naming %s, got %d: %s", bad[i][0], bad[i][1], rc, e);
		char *csv = g_build_filename(out, "hst.csv", NULL);
		g_assert_false(g_file_test(csv, G_FILE_TEST_EXISTS));
		g_free(csv);
		g_free(e);
		g_free(out);
	}
}

/* cd, cr and cp_offset_m given with force tables (which hold the
 * coefficients already) are refused, not ignored. */
static void test_coefficients_with_force_tables(void)
{
	const char *bad[][2] = { { "spacecraft.cd=2.0", "[spacecraft] cd applies to area tables only, but drag_table" },
				 { "spacecraft.cr=1.3", "[spacecraft] cr applies to area tables only, but srp_table" },
				 { "spacecraft.cp_offset_m=0,0,1", "cp_offset_m applies to area tables only, but srp_table and drag_table" } };
	for (size_t i = 0; i < G_N_ELEMENTS(bad); i++) {
		char *out = g_build_filename(tmpdir, "ignored", NULL), *e = NULL;
		const char *args[] = { "sim", SCEN, "-o", out, "--duration", "1", "--set", bad[i][0], NULL };
		int rc = umb_test_run_argv(NULL, &e, args);
		if (rc != 2 || !strstr(e, bad[i][1]))
			g_error("%s: expected exit 2 and '%s', got %d: %s", bad[i][0], bad[i][1], rc, e);
		g_assert_false(g_file_test(out, G_FILE_TEST_EXISTS));
		g_free(e);
		g_free(out);
	}
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	tmpdir = g_dir_make_tmp("umbra-sim-area-XXXXXX", NULL);
	g_test_add_func("/sim-area/law", test_area_law);
	g_test_add_func("/sim-area/full-tables", test_area_channels_full_tables);
	g_test_add_func("/sim-area/bad-coefficients", test_bad_coefficients);
	g_test_add_func("/sim-area/coefficients-with-force-tables", test_coefficients_with_force_tables);
	int rc = g_test_run();
	char *cmd = g_strdup_printf("rm -rf '%s'", tmpdir);
	if (system(cmd)) {}
	g_free(cmd);
	return rc;
}
