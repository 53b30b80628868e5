/* JB2008 index readers (SOLFSMY.TXT and DTCFILE.TXT layouts) on the test's
 * own small files: the documented lags (F10, S10 1 day; M10 2 days; Y10 5
 * days; the 81-day means with the same lags), the hourly dTc interpolation,
 * and the bad-input errors (short or malformed row named file:line, an
 * index outside JB2008's range named file:line:column, SET's 0.0 of a
 * missing value refused where needed, days not consecutive, an epoch
 * outside the span naming file and day). */
#include <math.h>
#include <string.h>

#include <glib.h>

#include "umbra/jb2008.h"
#include "testutil.h"

/* 2024 day 60 .. 69 (MJD 60369 .. 60378).  Index k of day d carries
 * V(k, d) = 100 + 20 k + d - 60 sfu (F10 = 0, F81c = 1, ... Y81c = 7), so a
 * lag is read off the value (and every value is inside JB2008's range). */
#define V(k, d) (100 + 20 * (k) + (d) - 60)
static char *sol_text(int first_doy, int ndays)
{
	GString *s = g_string_new("# test file in the SOLFSMY.TXT layout\n"
				  "# YYYY DDD   JulianDay  F10   F81c  S10   S81c  M10   M81c  Y10   Y81c  Ssrc\n");
	for (int d = first_doy; d < first_doy + ndays; d++) {
		char jd[32];
		/* MJD of 2024-01-01 is 60310; JD at 12 UT = MJD + 2400001 */
		g_ascii_formatd(jd, sizeof jd, "%.1f", 60310.0 + d - 1 + 2400001.0);
		g_string_append_printf(s, "  2024 %3d   %s", d, jd);
		for (int k = 0; k < 8; k++)
			g_string_append_printf(s, " %d.0", V(k, d));
		g_string_append(s, "  1B11\n");
	}
	return g_string_free(s, FALSE);
}

/* dTc of day d, hour h: 30 (d - 60) + h (K), so consecutive hours differ by 1
 * and 23 h -> 0 h of the next day by 30 - 23 = 7. */
static char *dtc_text(int first_doy, int ndays)
{
	GString *s = g_string_new("");
	for (int d = first_doy; d < first_doy + ndays; d++) {
		g_string_append_printf(s, "DTC 2024 %3d", d);
		for (int h = 0; h < 24; h++)
			g_string_append_printf(s, " %4d", 30 * (d - 60) + h);
		g_string_append_c(s, '\n');
	}
	return g_string_free(s, FALSE);
}

static double mjd_of(int doy, double hours)
{
	return 60310.0 + doy - 1 + hours / 24.0;
}

static void test_lags(void)
{
	struct umb_jb2008_sol *sol = NULL;
	struct umb_jb2008_dtc *dtc = NULL;
	struct umb_err err = { 0 };
	char *st = sol_text(60, 10), *dt = dtc_text(60, 10);
	g_assert_cmpint(umb_jb2008_sol_parse(st, "own-solfsmy", &sol, &err), ==, UMB_OK);
	g_assert_cmpint(umb_jb2008_dtc_parse(dt, "own-dtc", &dtc, &err), ==, UMB_OK);
	int a, b;
	umb_jb2008_sol_span(sol, &a, &b);
	g_assert_cmpint(a, ==, 60369);
	g_assert_cmpint(b, ==, 60379);
	umb_jb2008_dtc_span(dtc, &a, &b);
	g_assert_cmpint(b - a, ==, 10);
	/* day 66 at 06:30 UTC: F10/S10 of day 65, M10 of 64, Y10 of 61 */
	struct umb_jb2008_indices in;
	g_assert_cmpint(umb_jb2008_indices_at(sol, dtc, mjd_of(66, 6.5), &in, &err), ==, UMB_OK);
	g_assert_cmpfloat(in.f10, ==, V(0, 65));
	g_assert_cmpfloat(in.f10b, ==, V(1, 65));
	g_assert_cmpfloat(in.s10, ==, V(2, 65));
	g_assert_cmpfloat(in.s10b, ==, V(3, 65));
	g_assert_cmpfloat(in.m10, ==, V(4, 64));
	g_assert_cmpfloat(in.m10b, ==, V(5, 64));
	g_assert_cmpfloat(in.y10, ==, V(6, 61));
	g_assert_cmpfloat(in.y10b, ==, V(7, 61));
	/* dTc halfway between 06 and 07 UT of day 66 */
	umb_assert_abs(in.dtc_K, 30 * (66 - 60) + 6.5, 1e-9, "dTc between hours");
	/* exactly on the hour, and across midnight (23:45 -> next day's 00 h) */
	g_assert_cmpint(umb_jb2008_indices_at(sol, dtc, mjd_of(66, 0), &in, &err), ==, UMB_OK);
	umb_assert_abs(in.dtc_K, 30 * (66 - 60), 1e-9, "dTc on the hour");
	g_assert_cmpint(umb_jb2008_indices_at(sol, dtc, mjd_of(66, 23.75), &in, &err), ==, UMB_OK);
	umb_assert_abs(in.dtc_K, (30 * (66 - 60) + 23) + 0.75 * 7, 1e-9, "dTc across midnight");
	g_assert_cmpfloat(in.f10, ==, V(0, 65));
	/* a second before midnight still uses the previous day's lags */
	g_assert_cmpint(umb_jb2008_indices_at(sol, dtc, mjd_of(67, 0) - 1.0 / 86400, &in, &err), ==, UMB_OK);
	g_assert_cmpfloat(in.f10, ==, V(0, 65));
	g_assert_cmpint(umb_jb2008_indices_at(sol, dtc, mjd_of(67, 0), &in, &err), ==, UMB_OK);
	g_assert_cmpfloat(in.f10, ==, V(0, 66));
	/* without a DTC file the given dTc stays */
	in.dtc_K = 42;
	g_assert_cmpint(umb_jb2008_indices_at(sol, NULL, mjd_of(66, 3), &in, &err), ==, UMB_OK);
	g_assert_cmpfloat(in.dtc_K, ==, 42);

	/* span: the first usable day is 65 (Y10 needs day 60); the last is 70
	 * (lag 1 from day 69); dTc ends at 23 h of day 69 */
	struct umb_jb2008_indices keep = in;
	g_assert_cmpint(umb_jb2008_indices_at(sol, dtc, mjd_of(64, 12), &in, &err), ==, UMB_ERR_RANGE);
	g_assert_nonnull(strstr(err.msg, "own-solfsmy"));
	g_assert_nonnull(strstr(err.msg, "Y10 (5-day lag) of day 2024-059"));
	g_assert_nonnull(strstr(err.msg, "2024-060..2024-069"));
	g_assert_true(memcmp(&in, &keep, sizeof in) == 0);
	g_assert_cmpint(umb_jb2008_indices_at(sol, NULL, mjd_of(70, 12), &in, &err), ==, UMB_OK);
	g_assert_cmpint(umb_jb2008_indices_at(sol, NULL, mjd_of(71, 0), &in, &err), ==, UMB_ERR_RANGE);
	g_assert_nonnull(strstr(err.msg, "F10 (1-day lag) of day 2024-070"));
	g_assert_cmpint(umb_jb2008_indices_at(sol, dtc, mjd_of(69, 23), &in, &err), ==, UMB_OK);
	g_assert_cmpint(umb_jb2008_indices_at(sol, dtc, mjd_of(69, 23.5), &in, &err), ==, UMB_ERR_RANGE);
	g_assert_nonnull(strstr(err.msg, "own-dtc"));
	g_assert_cmpint(umb_jb2008_indices_at(sol, dtc, NAN, &in, &err), ==, UMB_ERR_INVALID);
	umb_jb2008_sol_free(sol);
	umb_jb2008_dtc_free(dtc);
	g_free(st);
	g_free(dt);
}

/* Replace line `line` (1-based) of text by repl. */
static char *with_line(const char *text, int line, const char *repl)
{
	char **l = g_strsplit(text, "\n", -1);
	g_free(l[line - 1]);
	l[line - 1] = g_strdup(repl);
	char *r = g_strjoinv("\n", l);
	g_strfreev(l);
	return r;
}

static void expect_sol_error(const char *text, const char *want)
{
	struct umb_jb2008_sol *sol = (struct umb_jb2008_sol *)&want; /* must stay untouched */
	struct umb_err err = { 0 };
	g_assert_cmpint(umb_jb2008_sol_parse(text, "bad.txt", &sol, &err), ==, UMB_ERR_PARSE);
	if (!strstr(err.msg, want))
		g_error("expected '%s' in '%s'", want, err.msg);
	g_assert_true(sol == (struct umb_jb2008_sol *)&want);
}

static void expect_dtc_error(const char *text, const char *want)
{
	struct umb_jb2008_dtc *dtc = NULL;
	struct umb_err err = { 0 };
	g_assert_cmpint(umb_jb2008_dtc_parse(text, "bad-dtc.txt", &dtc, &err), ==, UMB_ERR_PARSE);
	if (!strstr(err.msg, want))
		g_error("expected '%s' in '%s'", want, err.msg);
	g_assert_null(dtc);
}

static void test_bad_files(void)
{
	char *st = sol_text(60, 5), *dt = dtc_text(60, 5), *b;
	/* line 3 is the first row (2 header lines) */
	b = with_line(st, 4, "  2024  61   2460371.0 101.0 161.0 261.0 361.0 461.0");
	expect_sol_error(b, "bad.txt:4: short row: expected 12 fields");
	g_free(b);
	b = with_line(st, 5, "  2024  62   2460372.0 102.0 122.0 2x62.0 162.0 182.0 202.0 222.0 242.0  1B11");
	expect_sol_error(b, "bad.txt:5:36: S10 (field 6) '2x62.0' is not a number");
	g_free(b);
	/* outside the model's range: file:line:column and the field */
	const char *row = "  2024  62   2460372.0 102.0 122.0 -262.0 162.0 182.0 202.0 222.0 242.0  1B11";
	char *want = g_strdup_printf("bad.txt:5:%d: S10 (field 6) = -262.0 sfu is outside JB2008's 40 .. 400 sfu",
				     (int)(strstr(row, "-262.0") - row) + 1);
	b = with_line(st, 5, row);
	expect_sol_error(b, want);
	g_free(b);
	g_free(want);
	b = with_line(st, 5, "  2024  62   2460372.0 102.0 122.0 142.0 162.0 182.0 202.0 222.0 400.5  1B11");
	expect_sol_error(b, "Y81c (field 11) = 400.5 sfu is outside");
	g_free(b);
	b = with_line(st, 5, "  2024  62   2460372.0 39.9 122.0 142.0 162.0 182.0 202.0 222.0 242.0  1B11");
	expect_sol_error(b, "bad.txt:5:24: F10 (field 4) = 39.9 sfu is outside");
	g_free(b);
	b = with_line(st, 5, "  2024  63   2460373.0 102.0 122.0 142.0 162.0 182.0 202.0 222.0 242.0  1B11");
	expect_sol_error(b, "bad.txt:5: day MJD 60372 is not the day after the previous row");
	g_free(b);
	b = with_line(st, 5, "  2024  62   2460999.0 102.0 122.0 142.0 162.0 182.0 202.0 222.0 242.0  1B11");
	expect_sol_error(b, "bad.txt:5: Julian day '2460999.0' is not 12 UT of 2024-62");
	g_free(b);
	b = with_line(st, 3, "  2023 366   2460370.0 100.0 120.0 140.0 160.0 180.0 200.0 220.0 240.0  1B11");
	expect_sol_error(b, "bad.txt:3: bad date '2023 366'");
	g_free(b);
	expect_sol_error("# header only\n", "bad.txt: no data rows");

	b = with_line(dt, 2, "DTC 2024  61 1000 1001");
	expect_dtc_error(b, "bad-dtc.txt:2: short row");
	g_free(b);
	b = with_line(dt, 2, "XYZ 2024  61 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24");
	expect_dtc_error(b, "bad-dtc.txt:2: row does not start with DTC");
	g_free(b);
	b = with_line(dt, 3, "DTC 2024  62 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15.5 16 17 18 19 20 21 22 23 24");
	expect_dtc_error(b, "bad-dtc.txt:3:47: dTc of hour 14 (field 18) '15.5' is not a whole number");
	g_free(b);
	b = with_line(dt, 3, "DTC 2024  62 -5 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24");
	expect_dtc_error(b, "bad-dtc.txt:3:14: dTc of hour 00 (field 4) '-5' is not a whole number of K within "
			 "JB2008's 0 .. 1000 K");
	g_free(b);
	b = with_line(dt, 3, "DTC 2024  62 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 1001");
	expect_dtc_error(b, "dTc of hour 23 (field 27) '1001'");
	g_free(b);
	b = with_line(dt, 3, "DTC 2024  60 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24");
	expect_dtc_error(b, "bad-dtc.txt:3: day MJD 60369 is not the day after");
	g_free(b);
	g_free(st);
	g_free(dt);

	/* SET's 0.0 (a missing value): loaded, refused where an epoch needs it,
	 * naming file:line:column, the index and the day */
	{
		const char *mrow = "  2024  62   2460372.0 102.0 122.0 142.0   0.0 182.0 202.0 222.0 242.0  1B11";
		char *st2 = sol_text(60, 5), *m = with_line(st2, 5, mrow);
		g_free(st2);
		struct umb_jb2008_sol *ms = NULL;
		struct umb_err e2 = { 0 };
		struct umb_jb2008_indices in;
		g_assert_cmpint(umb_jb2008_sol_parse(m, "gap.txt", &ms, &e2), ==, UMB_OK);
		g_assert_cmpint(umb_jb2008_indices_at(ms, NULL, mjd_of(65, 12), &in, &e2), ==, UMB_OK);
		g_assert_cmpint(umb_jb2008_indices_at(ms, NULL, mjd_of(63, 12), &in, &e2), ==, UMB_ERR_RANGE);
		char *w = g_strdup_printf("gap.txt:5:%d: S81c of day 2024-062 (for S10 (1-day lag)) is 0.0, SET's mark of a missing value",
					  (int)(strstr(mrow, "  0.0") - mrow) + 3);
		if (!strstr(e2.msg, w))
			g_error("expected '%s' in '%s'", w, e2.msg);
		g_free(w);
		umb_jb2008_sol_free(ms);
		g_free(m);
	}

	/* loading: a missing file is an I/O error naming it */
	struct umb_jb2008_sol *sol = NULL;
	struct umb_err err = { 0 };
	g_assert_cmpint(umb_jb2008_sol_load("/nonexistent/SOLFSMY.TXT", &sol, &err), ==, UMB_ERR_IO);
	g_assert_nonnull(strstr(err.msg, "/nonexistent/SOLFSMY.TXT"));
	g_assert_null(sol);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/jb2008/indices/lags", test_lags);
	g_test_add_func("/jb2008/indices/bad-files", test_bad_files);
	return g_test_run();
}
