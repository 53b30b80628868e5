/* HWM93 in the tools: `umbra env hwm --model 93` reproduces Hedin's test
 * driver (cases 1, 10 and 20: 400 km quiet and Ap 40, 0 km) with the quiet
 * and disturbed parts, refuses bad input with exit 2 and no output; and the
 * simulator's [environment] winds = hwm93 logs as wind_i the wind of
 * `umbra env hwm --model 93` at the step's day, time and geodetic point
 * (north/east rotated to GCRF), horizontal, with the scenario's F10.7 and
 * Ap keys or, with a space_weather file, the file's indices at the step
 * (read back through umbra env msis --utc). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <glib.h>
#include <glib/gstdio.h>

#include "testutil.h"
#include "test_csv.h"

#define SCEN "data/scenarios/hst-benchmark.ini"
#define EPOCH_DOY 173 /* 2024-06-21, the scenario's epoch at 00:00:00 UTC */

static char *tmpdir;

/* Hedin's driver, printed to 0.01 m/s (tolerance as tests/test-hwm93.c). */
static void test_cli_driver(void)
{
	char *out = NULL;
	g_assert_cmpint(umb_test_run(&out, NULL, "env", "hwm", "--model", "93", "--doy", "172", "--sec", "29000",
				     "--alt-km", "400", "--lat", "60", "--lon", "-70", "--stl-h", "16", "--json", NULL),
			==, 0);
	umb_assert_abs(umb_test_json_num(out, "meridional_m_s"), 23.58, 0.0051, "case 1 meridional");
	umb_assert_abs(umb_test_json_num(out, "zonal_m_s"), -66.62, 0.0051, "case 1 zonal");
	umb_assert_abs(umb_test_json_num(out, "disturbed_zonal_m_s"), 0, 0, "case 1 (Ap 4) disturbed");
	g_assert_nonnull(strstr(out, "\"model\": \"HWM93\""));
	g_free(out);
	g_assert_cmpint(umb_test_run(&out, NULL, "env", "hwm", "--model", "93", "--doy", "172", "--sec", "29000",
				     "--alt-km", "400", "--lat", "60", "--lon", "-70", "--stl-h", "16", "--ap", "40",
				     "--json", NULL), ==, 0);
	double m = umb_test_json_num(out, "meridional_m_s"), z = umb_test_json_num(out, "zonal_m_s");
	umb_assert_abs(m, 90.77, 0.0051, "case 10 meridional");
	umb_assert_abs(z, -132.60, 0.0051, "case 10 zonal");
	/* quiet part = case 1, disturbed = total - quiet */
	umb_assert_abs(umb_test_json_num(out, "quiet_meridional_m_s"), 23.58, 0.0051, "case 10 quiet = case 1");
	umb_assert_abs(umb_test_json_num(out, "quiet_zonal_m_s"), -66.62, 0.0051, "case 10 quiet = case 1");
	umb_assert_abs(umb_test_json_num(out, "disturbed_meridional_m_s") + umb_test_json_num(out, "quiet_meridional_m_s"), m, 1e-12,
		       "quiet + disturbed");
	g_free(out);
	g_assert_cmpint(umb_test_run(&out, NULL, "env", "hwm", "--model", "93", "--doy", "182", "--sec", "29000",
				     "--alt-km", "0", "--lat", "45", "--lon", "-90", "--stl-h", "0", "--json", NULL),
			==, 0);
	umb_assert_abs(umb_test_json_num(out, "meridional_m_s"), 0.00, 0.0051, "case 20 meridional");
	umb_assert_abs(umb_test_json_num(out, "zonal_m_s"), 1.74, 0.0051, "case 20 zonal");
	g_free(out);
}

static void test_cli_bad(void)
{
	const char *base[] = { "--doy", "150", "--sec", "43200", "--alt-km", "400", "--lat", "-45", "--lon", "-85" };
	struct {
		const char *opt, *val, *msg;
	} bad[] = {
		{ "--alt-km", "-1", "--alt-km -1: below the model's range" },
		{ "--alt-km", "20000", "HWM93: altitude 20000 km outside" },
		{ "--f107", "0", "HWM93: F10.7" },
		{ "--f107a", "abc", "--f107a: not a number" },
		{ "--stl-h", "1x", "--stl-h: not a number" },
		{ "--ap", "401", "--ap 401: outside 0..400" },
		{ "--lat", "-91", "--lat -91: outside" },
	};
	for (size_t i = 0; i < G_N_ELEMENTS(bad); i++) {
		const char *args[32] = { "env", "hwm", "--model", "93" };
		int n = 4;
		for (size_t k = 0; k < G_N_ELEMENTS(base); k += 2)
			if (strcmp(base[k], bad[i].opt)) {
				args[n++] = base[k];
				args[n++] = base[k + 1];
			}
		args[n++] = bad[i].opt;
		args[n++] = bad[i].val;
		args[n] = NULL;
		char *out = NULL, *err = NULL;
		int rc = umb_test_run_argv(&out, &err, args);
		if (rc != 2 || !strstr(err, bad[i].msg) || *out)
			g_error("%s %s: expected exit 2, '%s' and no output; got %d: %s%s", bad[i].opt, bad[i].val,
				bad[i].msg, rc, err, out);
		g_free(out);
		g_free(err);
	}
}

/* One run; with_sw: the indices from the space-weather file (as NRLMSISE-00's,
 * read back through umbra env msis --utc), else the scenario's keys. */
static double sim_wind(int with_sw)
{
	char *dir = g_build_filename(tmpdir, with_sw ? "wind93-sw" : "wind93", NULL);
	const char *args[] = { "sim", SCEN, "-o", dir, "--duration", "300", "--set", "output.every=50",
			       "--set", "environment.winds=hwm93", "--set", "environment.ap=40",
			       "--set", "environment.f107_sfu=180", "--set", "environment.f107a_sfu=160",
			       "--set", "output.channels=time,r_i,wind_i",
			       with_sw ? "--set" : NULL, "environment.space_weather=../spaceweather/sw19571001.txt",
			       NULL };
	double worst = 0;
	char *err = NULL;
	int rc = umb_test_run_argv(NULL, &err, args);
	if (rc)
		g_error("umbra sim failed (%d): %s", rc, err);
	g_free(err);
	char *csv = g_build_filename(dir, "hst.csv", NULL), *text;
	g_assert_true(g_file_get_contents(csv, &text, NULL, NULL));
	char **lines = g_strsplit(text, "\n", -1);
	char **head = NULL;
	int rows = 0;
	for (int i = 0; lines[i]; i++) {
		if (!lines[i][0] || lines[i][0] == '#')
			continue;
		char **f = g_strsplit(lines[i], ",", -1);
		if (!head) {
			head = f;
			g_assert_cmpstr(head[0], ==, "time_s");
			g_assert_cmpstr(head[1], ==, "r_i_x_m");
			g_assert_cmpstr(head[4], ==, "wind_i_x_m_s");
			continue;
		}
		double v[7];
		for (int k = 0; k < 7; k++)
			g_assert_cmpint(umb_test_sscanf_c(f[k], "%lf", &v[k]), ==, 1);
		g_strfreev(f);
		if (rows++ % 30)
			continue;
		int s = (int)lround(v[0]);
		char *utc = g_strdup_printf("2024-06-21T%02d:%02d:%02d", s / 3600, s / 60 % 60, s % 60);
		char *rt = umb_test_strdup_printf_c("%.17g,%.17g,%.17g", v[1], v[2], v[3]);
		char *wt = umb_test_strdup_printf_c("%.17g,%.17g,%.17g", v[4], v[5], v[6]);
		char *out = NULL;
		double geo[3], wi[3];
		g_assert_cmpint(umb_test_run(&out, NULL, "env", "frames", "--utc", utc, "--gcrf", rt, NULL), ==, 0);
		geo[0] = umb_test_json_num(out, "lat_deg");
		geo[1] = umb_test_json_num(out, "lon_deg");
		geo[2] = umb_test_json_num(out, "h_m");
		g_free(out);
		g_assert_cmpint(umb_test_run(&out, NULL, "env", "frames", "--utc", utc, "--gcrf", wt, NULL), ==, 0);
		umb_test_json_nums(out, "r_itrf_m", wi, 3);
		g_free(out);
		char *ap = g_strdup("40"), *f107 = g_strdup("180"), *f107a = g_strdup("160");
		if (with_sw) {
			g_assert_cmpint(umb_test_run(&out, NULL, "env", "msis", "--utc", utc, "--alt-km", "400", "--lat",
						     "0", "--lon", "0", NULL), ==, 0);
			g_free(ap);
			g_free(f107);
			g_free(f107a);
			ap = umb_test_strdup_printf_c("%.17g", umb_test_json_num(out, "ap"));
			f107 = umb_test_strdup_printf_c("%.17g", umb_test_json_num(out, "f107_sfu"));
			f107a = umb_test_strdup_printf_c("%.17g", umb_test_json_num(out, "f107a_sfu"));
			g_assert_cmpstr(ap, !=, "40");
			g_free(out);
		}
		char *doy = g_strdup_printf("%d", EPOCH_DOY), *sec = umb_test_strdup_printf_c("%.17g", v[0]);
		char *alt = umb_test_strdup_printf_c("%.17g", geo[2] / 1000.0);
		char *lat = umb_test_strdup_printf_c("%.17g", geo[0]), *lon = umb_test_strdup_printf_c("%.17g", geo[1]);
		g_assert_cmpint(umb_test_run(&out, NULL, "env", "hwm", "--model", "93", "--doy", doy, "--sec", sec,
					     "--alt-km", alt, "--lat", lat, "--lon", lon, "--ap", ap, "--f107", f107,
					     "--f107a", f107a, "--json", NULL), ==, 0);
		double mer = umb_test_json_num(out, "meridional_m_s"), zon = umb_test_json_num(out, "zonal_m_s");
		g_free(out);
		double la = geo[0] * G_PI / 180, lo = geo[1] * G_PI / 180;
		double north = -sin(la) * cos(lo) * wi[0] - sin(la) * sin(lo) * wi[1] + cos(la) * wi[2];
		double east = -sin(lo) * wi[0] + cos(lo) * wi[1];
		double up = cos(la) * cos(lo) * wi[0] + cos(la) * sin(lo) * wi[1] + sin(la) * wi[2];
		umb_assert_abs(north, mer, 1e-6, "wind_i north = umbra env hwm --model 93 meridional (m/s)");
		umb_assert_abs(east, zon, 1e-6, "wind_i east = umbra env hwm --model 93 zonal (m/s)");
		umb_assert_abs(up, 0, 1e-6, "wind_i horizontal (m/s)");
		g_assert_cmpfloat(hypot(mer, zon), >, 1.0);
		worst = fmax(worst, fmax(fabs(north - mer), fabs(east - zon)));
		g_free(ap); g_free(f107); g_free(f107a);
		g_free(utc); g_free(rt); g_free(wt); g_free(doy); g_free(sec); g_free(alt); g_free(lat); g_free(lon);
	}
	g_assert_cmpint(rows, ==, 61);
	g_strfreev(head);
	g_strfreev(lines);
	g_free(text);
	g_free(csv);
	g_free(dir);
	return worst;
}

static void test_sim_wind(void)
{
	double w = fmax(sim_wind(0), sim_wind(1));
	g_test_message("VALIDATION|HWM93 winds in the simulator|wind_i rotated to north/east = umbra env hwm --model 93 at "
		       "the step (HST orbit; scenario indices and space-weather file)|6|%.2g|1e-6|m/s", w);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	tmpdir = g_dir_make_tmp("umbra-hwm93-sim-XXXXXX", NULL);
	g_assert_nonnull(tmpdir);
	g_test_add_func("/hwm93-cli/driver", test_cli_driver);
	g_test_add_func("/hwm93-cli/bad", test_cli_bad);
	g_test_add_func("/hwm93-sim/wind", test_sim_wind);
	int rc = g_test_run();
	char *argv_rm[] = { "rm", "-rf", tmpdir, NULL };
	g_spawn_sync(NULL, argv_rm, NULL, G_SPAWN_SEARCH_PATH, NULL, NULL, NULL, NULL, NULL, NULL);
	g_free(tmpdir);
	return rc;
}
