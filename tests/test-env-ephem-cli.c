/* umbra env time|frames|sun|moon|eclipse: the command-line contracts (keys, exit
 * codes, error messages naming the option), run through the umbra executable. */
#include "umbra/eclipse.h"
#include "umbra/ephem.h"
#include "umbra/frames.h"
#include "umbra/time.h"
#include "umbra/vecmath.h"
#include "testutil.h"
#include "test_csv.h"

#include <stdlib.h>
#include <string.h>

struct run {
	int status;
	char *out, *err;
};

/* umb_test_run_argv into a struct run (a crash fails the test). */
static struct run run_umbra(const char *const *args)
{
	struct run r = { 0 };
	r.status = umb_test_run_argv(&r.out, &r.err, args);
	return r;
}

static void run_free(struct run *r)
{
	g_free(r->out);
	g_free(r->err);
}

static void json_vec(const char *json, const char *key, double v[3])
{
	char *pat = g_strdup_printf("\"%s\":", key);
	const char *p = strstr(json, pat);
	char *end;
	if (!p)
		g_error("key %s missing in output:\n%s", key, json);
	p = strchr(p, '[');
	g_assert_nonnull(p);
	p++;
	for (int k = 0; k < 3; k++) {
		v[k] = g_ascii_strtod(p, &end);
		g_assert_true(end != p);
		p = end + 1;
	}
	g_free(pat);
}

static int json_has_string(const char *json, const char *key, const char *val)
{
	char *pat = g_strdup_printf("\"%s\": \"%s\"", key, val);
	int ok = strstr(json, pat) != NULL;
	g_free(pat);
	return ok;
}

static void test_time(void)
{
	const char *a[] = { "env", "time", "--utc", "2020-01-01T12:00:00", "--json", NULL };
	struct run r = run_umbra(a);
	g_assert_cmpint(r.status, ==, 0);
	umb_assert_abs(umb_test_json_num(r.out, "mjd_utc"), 58849.5, 1e-11, "mjd_utc");
	umb_assert_abs(umb_test_json_num(r.out, "mjd_tai"), 58849.5 + 37.0 / 86400, 1e-11, "mjd_tai");
	umb_assert_abs(umb_test_json_num(r.out, "mjd_tt"), 58849.5 + 69.184 / 86400, 1e-11, "mjd_tt");
	umb_assert_abs(umb_test_json_num(r.out, "day_of_year"), 1, 0, "day_of_year");
	umb_assert_abs(umb_test_json_num(r.out, "decimal_year"), 2020.0 + 0.5 / 366.0, 1e-12, "decimal_year");
	struct umb_utc_cal c = { 2020, 1, 1, 12, 0, 0.0 };
	struct umb_time t;
	g_assert_cmpint(umb_time_from_utc(&c, 0.0, &t, NULL), ==, UMB_OK);
	umb_assert_abs(umb_test_json_num(r.out, "gmst_rad"), umb_time_gmst06(&t), 1e-15, "gmst_rad");
	run_free(&r);
}

/* Vallado Example 3-15 through the command line (see test-frames.c). */
static void test_frames(void)
{
	const char *a[] = { "env", "frames", "--utc", "2004-04-06T07:51:28.386009",
			    "--itrf", "-1033479.3830,7901295.2754,6380356.5958",
			    "--eop", "-0.4399619,-0.140682,0.333309", NULL };
	static const double ok[3] = { 5102508.9579, 6123011.4007, 6378136.9282 };
	struct run r = run_umbra(a);
	double v[3];
	g_assert_cmpint(r.status, ==, 0);
	json_vec(r.out, "r_gcrf_m", v);
	for (int k = 0; k < 3; k++)
		umb_assert_abs(v[k], ok[k], 0.05, "r_gcrf_m (Vallado Ex. 3-15)");
	json_vec(r.out, "r_itrf_m", v);
	umb_assert_abs(v[1], 7901295.2754, 1e-6, "r_itrf_m echoed");
	run_free(&r);
	const char *b[] = { "env", "frames", "--utc", "2004-04-06T07:51:28.386009",
			    "--gcrf", "5102508.9579,6123011.4007,6378136.9282",
			    "--eop", "-0.4399619,-0.140682,0.333309", NULL };
	r = run_umbra(b);
	g_assert_cmpint(r.status, ==, 0);
	json_vec(r.out, "r_itrf_m", v);
	umb_assert_abs(v[0], -1033479.3830, 0.05, "r_itrf_m from GCRF");
	run_free(&r);
}

static void test_sun_moon(void)
{
	const char *a[] = { "env", "sun", "--utc", "2020-01-01T12:00:00", NULL };
	const char *b[] = { "env", "moon", "--mjd-tt", "58849.5", NULL };
	struct run r = run_umbra(a);
	double v[3], ref[3];
	struct umb_utc_cal c = { 2020, 1, 1, 12, 0, 0.0 };
	struct umb_time t;
	g_assert_cmpint(r.status, ==, 0);
	json_vec(r.out, "r_gcrf_m", v);
	g_assert_cmpint(umb_time_from_utc(&c, 0.0, &t, NULL), ==, UMB_OK);
	g_assert_cmpint(umb_sun_pos_gcrf(t.tt[0], t.tt[1], ref, NULL), ==, UMB_OK);
	for (int k = 0; k < 3; k++)
		umb_assert_rel(v[k], ref[k], 1e-15, "sun r_gcrf_m");
	run_free(&r);
	r = run_umbra(b);
	g_assert_cmpint(r.status, ==, 0);
	json_vec(r.out, "r_gcrf_m", v);
	g_assert_cmpint(umb_moon_pos_gcrf(UMB_MJD_OFFSET, 58849.5, ref, NULL), ==, UMB_OK);
	for (int k = 0; k < 3; k++)
		umb_assert_rel(v[k], ref[k], 1e-15, "moon r_gcrf_m");
	run_free(&r);
}

/* The Sun at 2020-03-20T00:00:00 UTC: position s (m, GCRF) and unit u. */
static void sun_2020_03_20(double s[3], double u[3])
{
	struct umb_utc_cal c = { 2020, 3, 20, 0, 0, 0.0 };
	struct umb_time t;
	g_assert_cmpint(umb_time_from_utc(&c, 0.0, &t, NULL), ==, UMB_OK);
	g_assert_cmpint(umb_sun_pos_gcrf(t.tt[0], t.tt[1], s, NULL), ==, UMB_OK);
	umb_v3_normalize(u, s);
}

/* Anti-sunward at 7000 km is in the umbra; sunward is lit with P0 (1 AU/d)^2. */
static void test_eclipse(void)
{
	double s[3], u[3];
	sun_2020_03_20(s, u);
	char *behind = umb_test_strdup_printf_c("%.9g,%.9g,%.9g", -7e6 * u[0], -7e6 * u[1], -7e6 * u[2]);
	char *front = umb_test_strdup_printf_c("%.9g,%.9g,%.9g", 7e6 * u[0], 7e6 * u[1], 7e6 * u[2]);
	const char *a[] = { "env", "eclipse", "--utc", "2020-03-20T00:00:00", "--r-gcrf", behind,
			    NULL };
	const char *b[] = { "env", "eclipse", "--utc", "2020-03-20T00:00:00", "--r-gcrf", front,
			    "--json", NULL };
	struct run r = run_umbra(a);
	g_assert_cmpint(r.status, ==, 0);
	umb_assert_abs(umb_test_json_num(r.out, "lit_fraction"), 0.0, 0.0, "lit_fraction in umbra");
	umb_assert_abs(umb_test_json_num(r.out, "srp_pressure_Pa"), 0.0, 0.0, "srp in umbra");
	g_assert_true(json_has_string(r.out, "type", "total"));
	run_free(&r);
	r = run_umbra(b);
	g_assert_cmpint(r.status, ==, 0);
	umb_assert_abs(umb_test_json_num(r.out, "lit_fraction"), 1.0, 0.0, "lit_fraction sunward");
	double d = umb_v3_norm(s) - 7e6;
	umb_assert_rel(umb_test_json_num(r.out, "srp_pressure_Pa"),
		       1361.0 / 299792458.0 * pow(UMB_AU_M / d, 2), 1e-9, "srp sunward");
	g_assert_true(json_has_string(r.out, "type", "none"));
	run_free(&r);
	g_free(behind);
	g_free(front);
}

/* Bad input: exit status 2, a message on stderr naming the option, nothing on stdout. */
/* umbra env albedo: sources on the day side (pressure = irradiance / c),
 * none on the night side; a missing grid or a point inside the Earth is
 * refused (exit 2, the message names it).  The model itself is checked
 * against known answers in test-albedo.c. */
static void test_albedo(void)
{
	double s[3], u[3];
	sun_2020_03_20(s, u);
	char *day = umb_test_strdup_printf_c("%.9g,%.9g,%.9g", 7e6 * u[0], 7e6 * u[1], 7e6 * u[2]);
	char *night = umb_test_strdup_printf_c("%.9g,%.9g,%.9g", -7e6 * u[0], -7e6 * u[1], -7e6 * u[2]);
	const char *a[] = { "env", "albedo", "--utc", "2020-03-20T00:00:00", "--r-gcrf", day, NULL };
	const char *b[] = { "env", "albedo", "--utc", "2020-03-20T00:00:00", "--r-gcrf", night, NULL };
	const char *bad[] = { "env", "albedo", "--utc", "2020-03-20T00:00:00", "--r-gcrf", day,
			      "--map", "/nonexistent/grid.csv", NULL };
	const char *inside[] = { "env", "albedo", "--utc", "2020-03-20T00:00:00", "--r-gcrf",
				 "1000,0,0", NULL };
	struct run r = run_umbra(a);
	g_assert_cmpint(r.status, ==, 0);
	double e = umb_test_json_num(r.out, "irradiance_W_m2");
	g_test_message("albedo at 629 km under the Sun (CERES 5x5): %.1f W/m^2 from %.0f sources", e,
		       umb_test_json_num(r.out, "sources"));
	g_assert_cmpfloat(umb_test_json_num(r.out, "sources"), >, 10);
	g_assert_cmpfloat(e, >, 100);
	g_assert_cmpfloat(e, <, 1361);
	umb_assert_rel(umb_test_json_num(r.out, "pressure_Pa"), e / 299792458.0, 1e-12, "albedo pressure");
	run_free(&r);
	r = run_umbra(b);
	g_assert_cmpint(r.status, ==, 0);
	g_assert_cmpfloat(umb_test_json_num(r.out, "sources"), ==, 0);
	run_free(&r);
	r = run_umbra(bad);
	g_assert_cmpint(r.status, ==, 2);
	g_assert_nonnull(strstr(r.err, "/nonexistent/grid.csv"));
	run_free(&r);
	r = run_umbra(inside);
	g_assert_cmpint(r.status, ==, 2);
	g_assert_nonnull(strstr(r.err, "above the Earth's surface"));
	run_free(&r);
	g_free(day);
	g_free(night);
}

static void test_bad_input(void)
{
	static const struct { const char *args[12]; const char *needle; } cases[] = {
		{ { "env", "time", "--utc", "2020-13-01T00:00:00", NULL }, "--utc" },
		{ { "env", "time", "--utc", "2020-01-01T12:00:60", NULL }, "--utc" },
		{ { "env", "time", "--utc", "not-a-date", NULL }, "--utc" },
		{ { "env", "time", NULL }, "--utc" },
		{ { "env", "time", "--utc", "2020-01-01T00:00:00", "--dut1", "nan", NULL }, "--dut1" },
		{ { "env", "frames", "--utc", "2020-01-01T00:00:00", "--itrf", "1,2", NULL }, "--itrf" },
		{ { "env", "frames", "--utc", "2020-01-01T00:00:00", "--gcrf", "nan,0,0", NULL },
		  "--gcrf" },
		{ { "env", "frames", "--utc", "2020-01-01T00:00:00", "--gcrf", "1,2,3", "--itrf",
		    "1,2,3", NULL }, "--itrf" },
		{ { "env", "frames", "--utc", "2020-01-01T00:00:00", "--gcrf", "7e6,0,0", "--eop",
		    "0.1,0.2", NULL }, "--eop" },
		{ { "env", "frames", "--utc", "2020-02-30T00:00:00", "--gcrf", "7e6,0,0", NULL },
		  "--utc" },
		{ { "env", "sun", "--mjd-tt", "nan", NULL }, "--mjd-tt" },
		{ { "env", "sun", "--mjd-tt", "1e7", NULL }, "--mjd-tt" },
		{ { "env", "moon", NULL }, "--utc" },
		/* out of the series' range: the date and the range, not a Julian date */
		{ { "env", "sun", "--utc", "2300-01-01T00:00:00", NULL },
		  "2300-01-01T00 TT is outside the range of the analytical series, 1799-12-30T12 .. 2200-01-02T12 TT" },
		{ { "env", "moon", "--utc", "1700-06-01T00:00:00", NULL }, "1700-06-01T00 TT is outside" },
		{ { "env", "moon", "--utc", "2020-01-01T00:00:00", "--mjd-tt", "58849", NULL },
		  "--mjd-tt" },
		{ { "env", "eclipse", "--utc", "2020-01-01T00:00:00", "--r-gcrf", "7e6,0", NULL },
		  "--r-gcrf" },
		{ { "env", "eclipse", "--utc", "2020-01-01T00:00:00", "--r-gcrf", "1e6,0,0", NULL },
		  "--r-gcrf" },
		{ { "env", "eclipse", "--r-gcrf", "7e6,0,0", NULL }, "--utc" },
		{ { "env", "eclipse", "--utc", "2020-01-01T00:00:00", "--bogus", NULL }, "bogus" },
	};
	for (size_t k = 0; k < G_N_ELEMENTS(cases); k++) {
		struct run r = run_umbra(cases[k].args);
		if (r.status != 2 || !strstr(r.err, cases[k].needle) || r.out[0])
			g_error("case %zu (%s %s): status %d, stderr '%s', stdout '%s'", k,
				cases[k].args[1], cases[k].args[2] ? cases[k].args[2] : "", r.status,
				r.err, r.out);
		run_free(&r);
	}
	static const char *models[] = { "time", "frames", "sun", "moon", "eclipse" };
	for (size_t k = 0; k < G_N_ELEMENTS(models); k++) {
		const char *a[] = { "env", models[k], "--help", NULL };
		struct run r = run_umbra(a);
		g_assert_cmpint(r.status, ==, 0);
		g_assert_nonnull(strstr(r.out, "Usage"));
		run_free(&r);
	}
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/env-ephem-cli/time", test_time);
	g_test_add_func("/env-ephem-cli/frames", test_frames);
	g_test_add_func("/env-ephem-cli/sun-moon", test_sun_moon);
	g_test_add_func("/env-ephem-cli/eclipse", test_eclipse);
	g_test_add_func("/env-ephem-cli/albedo", test_albedo);
	g_test_add_func("/env-ephem-cli/bad-input", test_bad_input);
	return g_test_run();
}
