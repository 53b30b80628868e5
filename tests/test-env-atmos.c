/* umbra env msis / harris-priester: the calculator against the same known
 * answers as the library tests, and its handling of bad input. */
#include "testutil.h"
#include "test_csv.h"

#include <string.h>
#include <glib/gstdio.h>

/* DIST17 cases 1, 4 (100 km), 11 (0 km) and 16 (Ap history) through the
 * command line; reference values of the NRLMSISE-00 distribution (see
 * tests/test-nrlmsise.c), CGS converted to SI.  7-digit references: 1e-6. */
static void test_msis_dist17(void)
{
	struct { const char *alt; const char *extra; double rho, he, tinf, t; } c[] = {
		{ "400", NULL, 4.074714E-15, 6.665177E+05, 1.250540E+03, 1.241416E+03 },
		{ "100", NULL, 3.584426E-10, 5.411554E+07, 1.027318E+03, 2.068878E+02 },
		{ "0", NULL, 1.261066E-03, 1.375488E+14, 1.027318E+03, 2.814648E+02 },
		{ "400", "100,100,100,100,100,100,100", 5.881940E-15, 5.196477E+05, 1.426412E+03, 1.408608E+03 },
	};
	double worst = 0;
	for (size_t i = 0; i < G_N_ELEMENTS(c); i++) {
		char *out = NULL, *err = NULL;
		int rc = c[i].extra
			 ? umb_test_run(&out, &err, "env", "msis", "--doy", "172", "--sec", "29000", "--alt-km", c[i].alt,
			       "--lat", "60", "--lon", "-70", "--lst", "16", "--f107a", "150", "--f107", "150",
			       "--ap", "4", "--ap-array", c[i].extra, NULL)
			 : umb_test_run(&out, &err, "env", "msis", "--doy", "172", "--sec", "29000", "--alt-km", c[i].alt,
			       "--lat", "60", "--lon", "-70", "--lst", "16", "--f107a", "150", "--f107", "150",
			       "--ap", "4", "--json", NULL);
		if (rc != 0)
			g_error("rc %d: %s", rc, err);
		const double got[4] = { umb_test_json_num(out, "rho_kg_m3"), umb_test_json_num(out, "n_he_m3"), umb_test_json_num(out, "t_exo_K"), umb_test_json_num(out, "t_K") };
		const double ok[4] = { c[i].rho * 1e3, c[i].he * 1e6, c[i].tinf, c[i].t };
		for (int k = 0; k < 4; k++) {
			umb_assert_rel(got[k], ok[k], 1e-6, "umbra env msis");
			worst = fmax(worst, fabs(got[k] / ok[k] - 1));
		}
		g_assert_nonnull(strstr(out, "\"n_anom_o_m3\""));
		g_free(out);
		g_free(err);
	}
	g_test_message("VALIDATION|NRLMSISE-00 (umbra env msis)|DIST17 cases 1, 4, 11, 16|16|%.2e|1e-06|rel", worst);
}

/* --utc takes the indices from the space-weather file (rows hand-read in
 * tests/test-spaceweather.c: 2026-08-21 04:30 UTC -> F10.7 124.7, F10.7a
 * 115.1, Ap 6, doy 233, 16200 s). */
static void test_msis_utc(void)
{
	char *out = NULL, *err = NULL;
	int rc = umb_test_run(&out, &err, "env", "msis", "--utc", "2026-08-21T04:30:00", "--alt-km", "400",
		     "--lat", "60", "--lon", "-70", NULL);
	if (rc != 0)
		g_error("rc %d: %s", rc, err);
	umb_assert_abs(umb_test_json_num(out, "f107_sfu"), 124.7, 1e-12, "f107_sfu");
	umb_assert_abs(umb_test_json_num(out, "f107a_sfu"), 115.1, 1e-12, "f107a_sfu");
	umb_assert_abs(umb_test_json_num(out, "ap"), 6, 0, "ap");
	umb_assert_abs(umb_test_json_num(out, "day_of_year"), 233, 0, "day_of_year");
	umb_assert_abs(umb_test_json_num(out, "time_of_day_s"), 16200, 0, "time_of_day_s");
	g_assert_null(strstr(out, "\"ap_array\""));
	g_free(out);
	g_free(err);
	/* with switch 9 = -1 the Ap history of the file is used and printed */
	rc = umb_test_run(&out, &err, "env", "msis", "--utc", "2026-08-21T04:30:00", "--alt-km", "400",
		 "--lat", "60", "--lon", "-70", "--switch", "9=-1", NULL);
	if (rc != 0)
		g_error("rc %d: %s", rc, err);
	g_assert_nonnull(strstr(out, "\"ap_array\": [6,9,15,9,22,10.5,26.375]"));
	g_free(out);
	g_free(err);
}

/* Harris-Priester at the 400 km node on the bulge apex (equator, Sun at
 * right ascension -30 deg): the tabulated maximum 7.492e-12 kg/m^3 of M&G
 * table 3.8; antapex the minimum 2.249e-12. */
static void test_hp(void)
{
	const double au = 1.495978707e11, lag = 0.523599;
	char *sun = umb_test_strdup_printf_c("%.17g,%.17g,0", au * cos(-lag), au * sin(-lag));
	char *out = NULL, *err = NULL;
	g_assert_cmpint(umb_test_run(&out, &err, "env", "harris-priester", "--r-sun", sun, "--r-sat", "6778137,0,0",
			    "--n", "6", NULL), ==, 0);
	umb_assert_rel(umb_test_json_num(out, "rho_kg_m3"), 7.492e-12, 1e-12, "apex");
	g_free(out);
	g_free(err);
	g_assert_cmpint(umb_test_run(&out, &err, "env", "harris-priester", "--r-sun", sun, "--r-sat", "-6778137,0,0",
			    NULL), ==, 0);
	umb_assert_rel(umb_test_json_num(out, "rho_kg_m3"), 2.249e-12, 1e-12, "antapex");
	g_free(out);
	g_free(err);
	g_free(sun);
}

/* Bad input: exit status 2 and a message naming the problem, nothing on stdout. */
static void expect_fail(const char *needle, ...)
{
	const char *args[40];
	int n = 0;
	va_list ap;
	va_start(ap, needle);
	for (const char *s; (s = va_arg(ap, const char *)) && n < 38;)
		args[n++] = s;
	va_end(ap);
	args[n] = NULL;
	char *out = NULL, *err = NULL;
	g_assert_cmpint(umb_test_run_argv(&out, &err, args), ==, 2);
	if (!strstr(err, needle))
		g_error("stderr '%s' lacks '%s'", err, needle);
	g_assert_cmpstr(out, ==, "");
	g_free(out);
	g_free(err);
}

#define MSIS "env", "msis", "--doy", "172", "--sec", "29000", "--lat", "60", "--lon", "-70", \
	"--f107a", "150", "--ap", "4"
static void test_bad_input(void)
{
	expect_fail("below the surface", MSIS, "--f107", "150", "--alt-km", "-1", NULL);
	expect_fail("beyond the model range", MSIS, "--f107", "150", "--alt-km", "3000", NULL);
	expect_fail("latitude", "env", "msis", "--doy", "172", "--sec", "0", "--lat", "95", "--lon", "0",
		    "--f107a", "150", "--f107", "150", "--ap", "4", "--alt-km", "400", NULL);
	expect_fail("F10.7", MSIS, "--f107", "-5", "--alt-km", "400", NULL);
	expect_fail("not a number", MSIS, "--f107", "nan", "--alt-km", "400", NULL);
	expect_fail("required", "env", "msis", "--alt-km", "400", "--lat", "0", "--lon", "0", NULL);
	expect_fail("switch 24", MSIS, "--f107", "150", "--alt-km", "400", "--switch", "24=1", NULL);
	expect_fail("7 comma-separated", MSIS, "--f107", "150", "--alt-km", "400", "--ap-array", "1,2,3", NULL);
	expect_fail("outside the file", "env", "msis", "--utc", "1950-01-01T00:00:00", "--alt-km", "400",
		    "--lat", "0", "--lon", "0", NULL);
	expect_fail("month 13", "env", "msis", "--utc", "2026-13-01T00:00:00", "--alt-km", "400",
		    "--lat", "0", "--lon", "0", NULL);
	expect_fail("excludes", "env", "msis", "--utc", "2026-01-01T00:00:00", "--doy", "3",
		    "--alt-km", "400", "--lat", "0", "--lon", "0", NULL);
	expect_fail("below the table", "env", "harris-priester", "--r-sun", "1.5e11,0,0", "--r-sat",
		    "6400000,0,0", NULL);
	expect_fail("exponent", "env", "harris-priester", "--r-sun", "1.5e11,0,0", "--r-sat",
		    "6778137,0,0", "--n", "9", NULL);
	expect_fail("--r-sat", "env", "harris-priester", "--r-sun", "1.5e11,0,0", "--r-sat", "1,2", NULL);

	/* a malformed space-weather file: file and line named */
	char *dir = g_dir_make_tmp("umbra-envatmos-XXXXXX", NULL);
	char *path = g_build_filename(dir, "sw.txt", NULL);
	g_assert_true(g_file_set_contents(path, "DATATYPE CssiSpaceWeather\nBEGIN OBSERVED\n"
					  "1957 10 01 1700 19 43\nEND OBSERVED\n", -1, NULL));
	expect_fail("sw.txt:3: row truncated", "env", "msis", "--utc", "2000-01-01T00:00:00",
		    "--space-weather", path, "--alt-km", "400", "--lat", "0", "--lon", "0", NULL);
	g_unlink(path);
	g_rmdir(dir);
	g_free(path);
	g_free(dir);
}

static void test_help(void)
{
	char *out = NULL, *err = NULL;
	g_assert_cmpint(umb_test_run(&out, &err, "env", "msis", "--help", NULL), ==, 0);
	g_assert_nonnull(strstr(out, "--ap-array"));
	g_free(out);
	g_free(err);
	g_assert_cmpint(umb_test_run(&out, &err, "env", "harris-priester", "--help", NULL), ==, 0);
	g_assert_nonnull(strstr(out, "--r-sun"));
	g_free(out);
	g_free(err);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/env-atmos/msis/dist17", test_msis_dist17);
	g_test_add_func("/env-atmos/msis/utc", test_msis_utc);
	g_test_add_func("/env-atmos/harris-priester", test_hp);
	g_test_add_func("/env-atmos/bad-input", test_bad_input);
	g_test_add_func("/env-atmos/help", test_help);
	return g_test_run();
}
