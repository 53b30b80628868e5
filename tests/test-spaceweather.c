/* Space-weather file reader: values taken from the rows of
 * data/spaceweather/sw19571001.txt (CelesTrak, updated 2026-08-22) typed
 * into the test, the NRLMSISE-00 Ap-history layout, coverage and malformed files. */
#include "umbra/spaceweather.h"
#include "testutil.h"

#include <erfa.h>
#include <string.h>
#include <glib/gstdio.h>

static struct umb_sw *load_real(void)
{
	char *path = umb_test_src_path("data/spaceweather/sw19571001.txt");
	struct umb_sw *sw = NULL;
	struct umb_err err = { 0 };
	if (umb_sw_load(path, &sw, &err) != UMB_OK)
		g_error("%s", err.msg);
	g_free(path);
	return sw;
}

static double mjd_of(int y, int m, int d, double hour)
{
	double djm0, djm;
	g_assert_cmpint(eraCal2jd(y, m, d, &djm0, &djm), ==, 0);
	return djm + hour / 24.0;
}

/* Observed days (file rows 2026-08-18 .. 21):
 *   18: ap 27 39 22  6  9  5 56 32  Ap 24  F10.7obs 124.7  Ctr81obs 115.4
 *   19: ap 12 39 32 27  7  6 12 15  Ap 19  F10.7obs 126.1  Ctr81obs 115.3
 *   20: ap 12  7  7  6 18  7 22  9  Ap 11  F10.7obs 124.7  Ctr81obs 115.3
 *   21: ap 15  9  5  4  6  3  4  6  Ap  6  F10.7obs 125.6  Ctr81obs 115.1
 * At 2026-08-21 04:30 UTC (3-hour interval 3-6 h): F10.7 of the 20th, the
 * 81-day mean of the 21st, Ap of the 21st, history [6, 9, 15, 9, 22,
 * mean(7 18 6 7 7 12 15 12) = 10.5, mean(6 7 27 32 39 12 32 56) = 26.375]. */
static void test_observed(void)
{
	struct umb_sw *sw = load_real();
	struct umb_sw_msis r;
	struct umb_err err = { 0 };
	g_assert_cmpint(umb_sw_msis_inputs(sw, mjd_of(2026, 8, 21, 4.5), &r, &err), ==, UMB_OK);
	const double hist[7] = { 6, 9, 15, 9, 22, 10.5, 26.375 };
	umb_assert_abs(r.f107, 124.7, 1e-12, "f107 (previous day, observed)");
	umb_assert_abs(r.f107a, 115.1, 1e-12, "f107a (81-day centred, observed)");
	umb_assert_abs(r.ap, 6, 0, "daily Ap");
	for (int k = 0; k < 7; k++)
		umb_assert_abs(r.ap_array[k], hist[k], 1e-12, "Ap history");
	g_assert_cmpint(r.flags, ==, 0);

	/* the first row of the file: 1957-10-01, ap 32 27 15 7 22 9 32 22, Ap 21,
	 * F10.7 adj 269.8, obs 269.3, Ctr81 obs 266.6 */
	struct umb_sw_day d;
	g_assert_cmpint(umb_sw_get_day(sw, (int)mjd_of(1957, 10, 1, 0), &d, &err), ==, UMB_OK);
	const double ap3[8] = { 32, 27, 15, 7, 22, 9, 32, 22 };
	for (int k = 0; k < 8; k++)
		umb_assert_abs(d.ap3[k], ap3[k], 0, "1957-10-01 ap");
	umb_assert_abs(d.ap, 21, 0, "1957-10-01 Ap");
	umb_assert_abs(d.f107_adj, 269.8, 1e-12, "1957-10-01 F10.7 adj");
	umb_assert_abs(d.f107_obs, 269.3, 1e-12, "1957-10-01 F10.7 obs");
	umb_assert_abs(d.f107_obs_ctr81, 266.6, 1e-12, "1957-10-01 Ctr81 obs");
	g_assert_cmpint(d.year * 10000 + d.month * 100 + d.day, ==, 19571001);

	/* the last 3-hour interval of a day (23:59) and the first (00:00) */
	g_assert_cmpint(umb_sw_msis_inputs(sw, mjd_of(2026, 8, 21, 0.0), &r, &err), ==, UMB_OK);
	umb_assert_abs(r.ap_array[1], 15, 0, "00:00 current ap");
	umb_assert_abs(r.ap_array[2], 9, 0, "00:00 ap 3 h before");
	g_assert_cmpint(umb_sw_msis_inputs(sw, mjd_of(2026, 8, 20, 23.99), &r, &err), ==, UMB_OK);
	umb_assert_abs(r.ap_array[1], 9, 0, "23:59 current ap");
	umb_assert_abs(r.ap, 11, 0, "23:59 daily Ap");
	umb_sw_free(sw);
}

/* Daily-predicted row 2026-08-22: ap 3 10 10 10 10 10 10 10, Ap 9, F10.7 obs
 * 117.3, Ctr81 obs 115.0; the previous day is observed (F10.7obs 125.6).
 * Monthly-predicted row 2027-01: F10.7 obs 119.5, Ctr81 obs 120.0 (no Ap);
 * first monthly row 2026-11: F10.7 obs 121.1, Ctr81 obs 118.4. */
static void test_predicted(void)
{
	struct umb_sw *sw = load_real();
	struct umb_sw_msis r;
	struct umb_err err = { 0 };
	g_assert_cmpint(umb_sw_msis_inputs(sw, mjd_of(2026, 8, 22, 12.0), &r, &err), ==, UMB_OK);
	umb_assert_abs(r.f107, 125.6, 1e-12, "f107 of the last observed day");
	umb_assert_abs(r.f107a, 115.0, 1e-12, "f107a daily predicted");
	umb_assert_abs(r.ap, 9, 0, "Ap daily predicted");
	umb_assert_abs(r.ap_array[1], 10, 0, "ap daily predicted");
	g_assert_cmpint(r.flags, ==, UMB_SW_DAILY_PREDICTED);

	g_assert_cmpint(umb_sw_msis_inputs(sw, mjd_of(2027, 1, 15, 6.0), &r, &err), ==, UMB_OK);
	umb_assert_abs(r.f107, 119.5, 1e-12, "f107 monthly");
	umb_assert_abs(r.f107a, 120.0, 1e-12, "f107a monthly");
	umb_assert_abs(r.ap, UMB_SW_AP_NOMINAL_VALUE, 0, "nominal Ap");
	g_assert_cmpint(r.flags, ==, UMB_SW_MONTHLY_PREDICTED | UMB_SW_AP_NOMINAL);

	/* gap 2026-10-06 .. 10-31 between the daily and monthly sections */
	g_assert_cmpint(umb_sw_msis_inputs(sw, mjd_of(2026, 10, 20, 0.0), &r, &err), ==, UMB_OK);
	umb_assert_abs(r.f107a, 118.4, 1e-12, "gap takes the first monthly row");
	g_assert_true(r.flags & UMB_SW_MONTHLY_PREDICTED);
	umb_sw_free(sw);
}

static void test_coverage(void)
{
	struct umb_sw *sw = load_real();
	struct umb_sw_msis r, sentinel;
	struct umb_err err = { 0 };
	double first, dend, end;
	umb_sw_coverage(sw, &first, &dend, &end);
	umb_assert_abs(first, mjd_of(1957, 10, 1, 0), 0, "first day");
	umb_assert_abs(dend, mjd_of(2026, 10, 6, 0), 0, "end of the daily rows");
	umb_assert_abs(end, mjd_of(2041, 11, 1, 0), 0, "end of the last month");
	memset(&sentinel, 0x3c, sizeof sentinel);
	r = sentinel;
	g_assert_cmpint(umb_sw_msis_inputs(sw, mjd_of(1957, 10, 3, 12), &r, &err), ==, UMB_ERR_RANGE);
	g_assert_nonnull(strstr(err.msg, "outside the file"));
	g_assert_cmpint(umb_sw_msis_inputs(sw, mjd_of(2041, 11, 1, 0), &r, &err), ==, UMB_ERR_RANGE);
	g_assert_cmpint(umb_sw_msis_inputs(sw, NAN, &r, &err), ==, UMB_ERR_INVALID);
	g_assert_true(memcmp(&r, &sentinel, sizeof r) == 0);
	g_assert_cmpint(umb_sw_msis_inputs(sw, mjd_of(1957, 10, 4, 0), &r, &err), ==, UMB_OK);
	g_assert_cmpint(umb_sw_msis_inputs(sw, mjd_of(2041, 10, 31, 23), &r, &err), ==, UMB_OK);
	struct umb_sw_day d;
	g_assert_cmpint(umb_sw_get_day(sw, (int)mjd_of(2027, 1, 1, 0), &d, &err), ==, UMB_ERR_RANGE);
	umb_sw_free(sw);
}

/* Malformed files: the error names the file and line. */
static const char *good_rows[] = {
	"1957 10 01 1700 19 43 40 30 20 37 23 43 37 273  32  27  15   7  22   9  32  22  21 1.1 5 334 269.8 0 266.8 235.5 269.3 266.6 230.9",
	"1957 10 02 1700 20 37 37 17 17 27 23 17 30 203  22  22   6   6  12   9   6  15  12 0.7 3 331 253.6 0 267.5 236.2 253.3 267.4 231.7",
	"1957 10 03 1700 21 27 20 13 33 37 47 43 30 250  12   7   5  18  22  39  32  15  19 1.0 5 343 266.4 0 268.1 237.1 266.3 268.1 232.7",
	"1957 10 04 1700 22 30 30 23 27 23 27 30 27 217  15  15   9  12   9  12  15  12  12 0.7 3 307 238.2 0 268.7 237.7 238.2 268.8 233.3",
	"1957 10 05 1700 23 30 30 17 23 20 27 27 20 193  15  15   6   9   7  12  12   7  10 0.6 3 310 246.0 0 269.1 238.1 246.2 269.3 233.9",
};

/* Write a small file: header, 5 observed rows (row k replaced by bad when
 * bad_row == k), optionally without END; return the path. */
static char *write_file(const char *dir, const char *name, int bad_row, const char *bad,
			int with_end, int num)
{
	GString *s = g_string_new("DATATYPE CssiSpaceWeather\nVERSION 1.2\n# comment\n");
	g_string_append_printf(s, "NUM_OBSERVED_POINTS %d\nBEGIN OBSERVED\n", num);
	for (int k = 0; k < 5; k++)
		g_string_append_printf(s, "%s\n", k == bad_row ? bad : good_rows[k]);
	if (with_end)
		g_string_append(s, "END OBSERVED\n");
	char *path = g_build_filename(dir, name, NULL);
	g_assert_true(g_file_set_contents(path, s->str, -1, NULL));
	g_string_free(s, TRUE);
	return path;
}

static void expect_parse_error(const char *path, const char *needle)
{
	struct umb_sw *sw = (struct umb_sw *)(void *)0x1;
	struct umb_err err = { 0 };
	g_assert_cmpint(umb_sw_load(path, &sw, &err), ==, UMB_ERR_PARSE);
	g_assert_true(sw == (struct umb_sw *)(void *)0x1);
	if (!strstr(err.msg, needle) || !strstr(err.msg, path))
		g_error("message '%s' lacks '%s' or the path", err.msg, needle);
}

static void test_malformed(void)
{
	char *dir = g_dir_make_tmp("umbra-sw-XXXXXX", NULL);
	struct umb_sw *sw = NULL;
	struct umb_err err = { 0 };
	char *p = write_file(dir, "ok.txt", -1, NULL, 1, 5);
	g_assert_cmpint(umb_sw_load(p, &sw, &err), ==, UMB_OK);
	umb_sw_free(sw);
	g_unlink(p);
	g_free(p);

	/* CRLF line ends (a file saved on Windows) load the same */
	p = g_build_filename(dir, "crlf.txt", NULL);
	{
		GString *t = g_string_new("DATATYPE CssiSpaceWeather\r\nNUM_OBSERVED_POINTS 5\r\nBEGIN OBSERVED\r\n");
		for (int k = 0; k < 5; k++)
			g_string_append_printf(t, "%s\r\n", good_rows[k]);
		g_string_append(t, "END OBSERVED\r\n");
		g_assert_true(g_file_set_contents(p, t->str, -1, NULL));
		g_string_free(t, TRUE);
	}
	g_assert_cmpint(umb_sw_load(p, &sw, &err), ==, UMB_OK);
	struct umb_sw_msis r;
	double djm0, djm;
	eraCal2jd(1957, 10, 5, &djm0, &djm);
	g_assert_cmpint(umb_sw_msis_inputs(sw, djm + 0.5, &r, &err), ==, UMB_OK);
	umb_assert_abs(r.f107, 238.2, 1e-12, "CRLF file: F10.7 obs of 1957-10-04");
	umb_assert_abs(r.ap_array[1], 7, 0, "CRLF file: ap 12-15 h of 1957-10-05 (15 15 6 9 [7] 12 12 7)");
	umb_sw_free(sw);
	g_unlink(p);
	g_free(p);

	char trunc[80];
	g_strlcpy(trunc, good_rows[2], 61);
	char badnum[200], baddate[200], badap[200];
	g_strlcpy(badnum, good_rows[3], sizeof badnum);
	memcpy(badnum + 112, "12x.3 ", 6);      /* observed F10.7 */
	g_strlcpy(baddate, good_rows[3], sizeof baddate);
	memcpy(baddate + 8, "07", 2);            /* 1957-10-07 after 10-03 */
	g_strlcpy(badap, good_rows[1], sizeof badap);
	memcpy(badap + 46, "    ", 4);           /* empty ap 1 */
	struct { const char *name; int row; const char *bad; int end, num; const char *needle; } cases[] = {
		{ "trunc.txt", 2, trunc, 1, 5, ":8: row truncated" },
		{ "badnum.txt", 3, badnum, 1, 5, ":9: bad observed F10.7 '12x.3'" },
		{ "baddate.txt", 3, baddate, 1, 5, ":9: 1957-10-07 does not follow" },
		{ "badap.txt", 1, badap, 1, 5, ":7: empty ap 1" },
		{ "noend.txt", -1, NULL, 0, 5, "no END" },
		{ "count.txt", -1, NULL, 1, 6, "NUM_OBSERVED_POINTS says 6" },
	};
	for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		p = write_file(dir, cases[i].name, cases[i].row, cases[i].bad, cases[i].end, cases[i].num);
		expect_parse_error(p, cases[i].needle);
		g_unlink(p);
		g_free(p);
	}
	p = g_build_filename(dir, "other.txt", NULL);
	g_assert_true(g_file_set_contents(p, "hello\n", -1, NULL));
	expect_parse_error(p, "not a CelesTrak space-weather file");
	g_unlink(p);
	g_assert_cmpint(umb_sw_load(p, &sw, &err), ==, UMB_ERR_IO);
	g_assert_nonnull(strstr(err.msg, "cannot open"));
	g_free(p);
	g_rmdir(dir);
	g_free(dir);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/spaceweather/known/observed", test_observed);
	g_test_add_func("/spaceweather/known/predicted", test_predicted);
	g_test_add_func("/spaceweather/coverage", test_coverage);
	g_test_add_func("/spaceweather/malformed", test_malformed);
	return g_test_run();
}
