/* The D-SPOSE monthly albedo / infrared emissivity grid reader
 * (umbra/albedo_dspose.h) on files this test writes in the same layout:
 * every value lands in its cell (north-first rows and 0..360 deg east
 * columns turned into the map's south-first, -180-east grid), the month of
 * the epoch, a uniform emitter through umbra env albedo against the closed
 * form, umbra sim with earth_ir = dspose, and malformed files (error
 * naming file:line, exit 2). */
#include <glib.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "umbra/albedo.h"
#include "umbra/albedo_dspose.h"
#include "testutil.h"
#include "test_csv.h"

static char *tmpdir;

/* known field: value x 1000 of block b (0..23), file row r, column c */
static double field(int b, int r, int c)
{
	return (double)((b * 37 + r * 11 + c * 3) % 1000) + 0.25;
}

/* a D-SPOSE layout file of step deg; uniform >= 0: every AL value that, IR
 * 1000 - that; flaws: 0 none, 1 a short block, 2 a value 1200, 3 a missing
 * value, 4 truncated, 5 month out of order */
static char *write_dspose(const char *name, double step, double uniform, int flaw)
{
	char *path = g_build_filename(tmpdir, name, NULL);
	GString *s = g_string_new("");
	int nlat = (int)lround(180.0 / step), nlon = 2 * nlat;
	for (int b = 0; b < 24; b++) {
		char hs[32];
		umb_snprintf_c(hs, sizeof hs, "%.1f", step);
		int month = b / 2 + 1;
		if (flaw == 5 && b == 6)
			month = 5;
		g_string_append_printf(s, "FLUX %s %s %s %d\n", b % 2 ? "IR" : "AL", hs, hs, month);
		for (int r = 0; r < nlat; r++) {
			if (flaw == 1 && b == 3 && r == nlat - 1)
				continue;
			if (flaw == 4 && b == 23 && r == 2)
				break;
			for (int c = 0; c < nlon; c++) {
				char v[32];
				double x = uniform >= 0 ? (b % 2 ? 1000 - uniform : uniform) : field(b, r, c);
				if (flaw == 2 && b == 5 && r == 1 && c == 7)
					x = 1200;
				if (flaw == 3 && b == 8 && r == 4 && c == nlon - 1)
					break;
				umb_snprintf_c(v, sizeof v, "%.2f", x);
				g_string_append_printf(s, "%s%s", c ? "\t" : "", v);
			}
			g_string_append_c(s, '\n');
		}
	}
	g_assert_true(g_file_set_contents(path, s->str, (gssize)s->len, NULL));
	g_string_free(s, TRUE);
	return path;
}

/* Every value of the chosen block, in its cell: map row i (south first) =
 * file row n_lat - 1 - i, map column j (from -180 east) = file column
 * (j + n_lon / 2) mod n_lon (file columns from 0 east); exact to the
 * division by 1000. */
static void test_cells(void)
{
	char *p = write_dspose("cells.txt", 9.0, -1, 0);
	struct umb_err err = { 0 };
	g_assert_true(umb_dspose_file_is(p));
	for (int month = 1; month <= 12; month += 11)
		for (int band = 0; band < 2; band++) {
			struct umb_albedo_map *m = NULL;
			g_assert_cmpint(umb_dspose_load(p, band, month, &m, &err), ==, 0);
			g_assert_cmpuint(m->n_lat, ==, 20);
			g_assert_cmpuint(m->n_lon, ==, 40);
			int b = 2 * (month - 1) + band;
			for (int i = 0; i < 20; i++)
				for (int j = 0; j < 40; j++)
					umb_assert_abs(m->refl[i * 40 + j], field(b, 19 - i, (j + 20) % 40) / 1000.0,
						       1e-15, "cell value");
			/* the cell centred at 85.5 N, 4.5 E is file row 0, column 0 */
			umb_assert_abs(m->refl[19 * 40 + 20], field(b, 0, 0) / 1000.0, 1e-15, "85.5 N 4.5 E");
			/* 85.5 S, 175.5 W: map (0, 0) = file row 19, column 20 (184.5 E) */
			umb_assert_abs(m->refl[0], field(b, 19, 20) / 1000.0, 1e-15, "85.5 S 175.5 W");
			umb_albedo_free(m);
		}
	/* another step dividing 180 deg reads too */
	char *p30 = write_dspose("cells30.txt", 30.0, -1, 0);
	struct umb_albedo_map *m = NULL;
	g_assert_cmpint(umb_dspose_load(p30, UMB_DSPOSE_IR, 7, &m, &err), ==, 0);
	g_assert_cmpuint(m->n_lat, ==, 6);
	g_assert_cmpuint(m->n_lon, ==, 12);
	umb_assert_abs(m->refl[0], field(13, 5, 6) / 1000.0, 1e-15, "30-deg grid cell");
	umb_albedo_free(m);
	g_assert_false(umb_dspose_file_is("data/albedo/Earth_ALB_2018_CERES_All_5x5.csv"));
	g_free(p);
	g_free(p30);
}

static void test_month(void)
{
	g_assert_cmpint(umb_dspose_month_of_mjd(60389.5), ==, 3);  /* 2024-03-20T12 */
	g_assert_cmpint(umb_dspose_month_of_mjd(60309.999), ==, 12); /* 2023-12-31T23:58 */
	g_assert_cmpint(umb_dspose_month_of_mjd(60310.0), ==, 1);  /* 2024-01-01T00 */
	g_assert_cmpint(umb_dspose_month_of_mjd(51603.0), ==, 2);  /* 2000-02-29 */
	g_assert_cmpint(umb_dspose_month_of_mjd(51604.0), ==, 3);  /* 2000-03-01 */
	g_assert_cmpint(umb_dspose_month_of_mjd(51543.9), ==, 12); /* 1999-12-31 */
}

/* A uniform emissivity e = 0.7 (IR 700): on a nadir plate the Lambertian
 * sphere gives e (phi / 4) (R / r)^2 exactly; the reader's map through the
 * irradiance integral within its stated accuracy (docs/physics.md "Earth
 * infrared": 5e-3; measured below).  The albedo block (0.3) gives the map
 * mean. */
static void test_env_uniform(void)
{
	char *p = write_dspose("uniform.txt", 9.0, 300.0, 0), *out = NULL;
	g_assert_cmpint(umb_test_run(&out, NULL, "env", "albedo", "--utc", "2024-07-10T06:00:00", "--r-gcrf",
				     "7000000,1000000,-500000", "--map", p, NULL), ==, 0);
	double phi = umb_test_json_num(out, "solar_irradiance_W_m2"), nad = umb_test_json_num(out, "ir_nadir_irradiance_W_m2");
	double r = sqrt(7e6 * 7e6 + 1e12 + 0.25e12), q = UMB_ALBEDO_R_EARTH_M / r;
	double exact = 0.7 * phi / 4.0 * q * q;
	g_test_message("uniform e = 0.7, 9-deg D-SPOSE grid: nadir IR %.6f W/m^2, exact %.6f (%.2e)", nad, exact,
		       nad / exact - 1.0);
	g_test_message("VALIDATION|earth infrared, D-SPOSE grid|uniform e = 0.7 in the D-SPOSE layout (9 deg), nadir "
		       "e (phi/4) (R/r)^2 through umbra env albedo|1|%.2g|5e-3|rel", fabs(nad / exact - 1.0));
	umb_assert_rel(nad, exact, 5e-3, "uniform IR nadir irradiance");
	umb_assert_abs(umb_test_json_num(out, "map_month"), 7, 0, "map_month from the epoch");
	umb_assert_abs(umb_test_json_num(out, "map_global_mean"), 0.3, 1e-12, "albedo block mean");
	g_free(out);
	g_free(p);
}

/* umbra sim with earth_ir = dspose: the irradiance summed over the
 * sources of a uniform e = 0.7 at 500 km is (e M / pi) Omega, Omega the
 * Earth's solid angle (M = phi / 4; phi within 3.4 % of 1361 over the
 * year); keys given inconsistently are refused naming them. */
static void test_sim(void)
{
	char *p = write_dspose("uniform-sim.txt", 9.0, 300.0, 0), *o = g_build_filename(tmpdir, "sim", NULL);
	char *set_f = g_strdup_printf("environment.earth_ir_file=%s", p), *e = NULL;
	char *set_a = g_strdup_printf("environment.albedo=%s", p);
	const char *args[] = { "sim", "data/scenarios/kepler-leo-pd.ini", "-o", o, "--duration", "5",
			       "--set", "environment.earth_ir=dspose", "--set", set_f, "--set", set_a,
			       "--set", "spacecraft.disturbances=srp,albedo,earth_ir",
			       "--set", "output.channels=time,earth_ir,albedo", NULL };
	g_assert_cmpint(umb_test_run_argv(NULL, NULL, args), ==, 0);
	char *csv = g_build_filename(o, "kepler.csv", NULL), *text = NULL;
	g_assert_true(g_file_get_contents(csv, &text, NULL, NULL));
	char **lines = g_strsplit(text, "\n", -1);
	int last = -1;
	for (int i = 0; lines[i]; i++)
		if (g_ascii_isdigit(lines[i][0]))
			last = i;
	g_assert_cmpint(last, >=, 0);
	double t, ir;
	g_assert_cmpint(umb_test_sscanf_c(lines[last], "%lf,%lf", &t, &ir), ==, 2);
	const double R = UMB_ALBEDO_R_EARTH_M, r = 6878137.0, q = R / r, M = 1361.0 / 4.0;
	double omega = 2.0 * M_PI * (1.0 - sqrt(1.0 - q * q)), want = 0.7 * M / M_PI * omega;
	g_test_message("sim earth_ir from the D-SPOSE file: %.3f W/m^2, (e M / pi) Omega at 1 au %.3f", ir, want);
	g_assert_cmpfloat(fabs(ir / want - 1.0), <, 0.04);
	g_strfreev(lines);
	g_free(text);
	g_free(csv);
	const char *a2[] = { "sim", "data/scenarios/kepler-leo-pd.ini", "-o", o, "--duration", "1",
			     "--set", "environment.earth_ir=dspose", NULL };
	g_assert_cmpint(umb_test_run_argv(NULL, &e, a2), ==, 2);
	g_assert_nonnull(strstr(e, "earth_ir = dspose needs earth_ir_file"));
	g_free(e);
	char *bad = write_dspose("bad-sim.txt", 9.0, -1, 2), *set_b = g_strdup_printf("environment.earth_ir_file=%s", bad);
	const char *a3[] = { "sim", "data/scenarios/kepler-leo-pd.ini", "-o", o, "--duration", "1",
			     "--set", "environment.earth_ir=dspose", "--set", set_b, NULL };
	g_assert_cmpint(umb_test_run_argv(NULL, &e, a3), ==, 2);
	g_assert_nonnull(strstr(e, "[environment] earth_ir_file"));
	g_assert_nonnull(strstr(e, "bad-sim.txt:"));
	g_free(e);
	g_free(bad);
	g_free(set_b);
	g_free(set_f);
	g_free(set_a);
	g_free(o);
	g_free(p);
}

/* Malformed files: each a clear error naming file:line, nothing read. */
static void test_bad(void)
{
	static const struct { int flaw; const char *line, *what; } cases[] = {
		{ 1, ":84:", "block 4 ends after 19 rows" },
		{ 2, ":108:", "1200 outside 0..1000" },
		{ 3, ":174:", "39 values, expected 40" },
		{ 4, ":486:", "file ends inside block 24" },
		{ 5, ":127:", "month 5, expected 4" },
	};
	for (size_t k = 0; k < G_N_ELEMENTS(cases); k++) {
		char name[32], *e = NULL;
		snprintf(name, sizeof name, "bad%d.txt", cases[k].flaw);
		char *p = write_dspose(name, 9.0, -1, cases[k].flaw);
		struct umb_err err = { 0 };
		struct umb_albedo_map *m = (struct umb_albedo_map *)&err; /* must stay untouched */
		g_assert_cmpint(umb_dspose_load(p, UMB_DSPOSE_ALBEDO, 1, &m, &err), !=, 0);
		g_assert_true(m == (struct umb_albedo_map *)&err);
		g_test_message("%s", err.msg);
		g_assert_nonnull(strstr(err.msg, name));
		g_assert_nonnull(strstr(err.msg, cases[k].line));
		g_assert_nonnull(strstr(err.msg, cases[k].what));
		g_assert_cmpint(umb_test_run(NULL, &e, "env", "albedo", "--utc", "2024-01-10T00:00:00", "--r-gcrf",
					     "7000000,0,0", "--map", p, NULL), ==, 2);
		g_assert_nonnull(strstr(e, cases[k].what));
		g_free(e);
		g_free(p);
	}
	struct umb_err err = { 0 };
	struct umb_albedo_map *m = NULL;
	char *p = write_dspose("ok.txt", 9.0, -1, 0);
	g_assert_cmpint(umb_dspose_load(p, UMB_DSPOSE_ALBEDO, 13, &m, &err), ==, UMB_ERR_INVALID);
	g_assert_cmpint(umb_dspose_load("no-such-file.txt", UMB_DSPOSE_IR, 1, &m, &err), ==, UMB_ERR_IO);
	g_assert_null(m);
	g_free(p);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	tmpdir = g_dir_make_tmp("umbra-dspose-XXXXXX", NULL);
	g_test_add_func("/albedo-dspose/cells", test_cells);
	g_test_add_func("/albedo-dspose/month", test_month);
	g_test_add_func("/albedo-dspose/env-uniform", test_env_uniform);
	g_test_add_func("/albedo-dspose/sim", test_sim);
	g_test_add_func("/albedo-dspose/bad", test_bad);
	int rc = g_test_run();
	char *cmd = g_strdup_printf("rm -rf '%s'", tmpdir);
	if (system(cmd)) {}
	g_free(cmd);
	return rc;
}
