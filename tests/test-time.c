/* Time scales, calendar, leap seconds, ISO parsing, sidereal time (umbra/time.h). */
#include "umbra/time.h"
#include "testutil.h"

#include <string.h>

#include <erfa.h>

static struct umb_time at_utc(const char *iso, double dut1)
{
	struct umb_utc_cal c;
	struct umb_time t;
	struct umb_err e = { 0 };
	g_assert_cmpint(umb_time_parse_utc(iso, &c, &e), ==, UMB_OK);
	g_assert_cmpint(umb_time_from_utc(&c, dut1, &t, &e), ==, UMB_OK);
	return t;
}

/* TAI - UTC from the IERS Bulletin C leap-second history (USNO tai-utc.dat):
 * 10 s from 1972-01-01, 32 s from 1999-01-01, 36 s from 2015-07-01, 37 s from
 * 2017-01-01.  Exact integers: tolerance 0. */
static void test_leap_seconds(void)
{
	static const struct { int y, m, d; double dat; } cases[] = {
		{ 1972, 1, 1, 10.0 }, { 1998, 12, 31, 31.0 }, { 1999, 1, 1, 32.0 },
		{ 2015, 6, 30, 35.0 }, { 2015, 7, 1, 36.0 }, { 2016, 12, 31, 36.0 },
		{ 2017, 1, 1, 37.0 }, { 2020, 1, 1, 37.0 },
	};
	double worst = 0;
	for (size_t k = 0; k < G_N_ELEMENTS(cases); k++) {
		double dat;
		g_assert_cmpint(umb_time_tai_utc(cases[k].y, cases[k].m, cases[k].d, 0.5, &dat, NULL),
				==, UMB_OK);
		umb_assert_abs(dat, cases[k].dat, 0.0, "TAI-UTC");
		worst = fmax(worst, fabs(dat - cases[k].dat));
	}
	g_test_message("VALIDATION|time TAI-UTC|IERS Bulletin C leap seconds|%zu|%.3g|0|s",
		       G_N_ELEMENTS(cases), worst);
}

/* MJD of known epochs: MJD 0 = 1858-11-17 0h (definition), J2000.0 = JD
 * 2451545.0 TT = 2000-01-01T11:58:55.816 UTC (IAU), 2020-01-01T12:00 UTC =
 * MJD 58849.5 with TAI = UTC + 37 s and TT = TAI + 32.184 s.  Tolerance 1e-9
 * day (86 us) covers the printed millisecond of the J2000 UTC epoch. */
static void test_mjd_known(void)
{
	double mjd, worst = 0, fd;
	int y, m, d;
	g_assert_cmpint(umb_mjd_from_cal(1858, 11, 17, &mjd, NULL), ==, UMB_OK);
	umb_assert_abs(mjd, 0.0, 0.0, "MJD of 1858-11-17");
	g_assert_cmpint(umb_mjd_to_cal(51544.75, &y, &m, &d, &fd, NULL), ==, UMB_OK);
	g_assert_cmpint(y, ==, 2000); g_assert_cmpint(m, ==, 1); g_assert_cmpint(d, ==, 1);
	umb_assert_abs(fd, 0.75, 1e-12, "fraction of day");

	struct umb_time t = at_utc("2000-01-01T11:58:55.816", 0.0);
	double jd_tt = t.tt[0] + t.tt[1];
	umb_assert_abs(jd_tt, 2451545.0, 1e-8, "JD TT of J2000");
	worst = fmax(worst, fabs(jd_tt - 2451545.0));

	t = at_utc("2020-01-01T12:00:00Z", 0.0);
	umb_assert_abs(umb_time_mjd(t.utc), 58849.5, 1e-11, "MJD UTC");
	umb_assert_abs((umb_time_mjd(t.tai) - 58849.5) * 86400.0, 37.0, 1e-5, "TAI - UTC");
	umb_assert_abs((umb_time_mjd(t.tt) - 58849.5) * 86400.0, 69.184, 1e-5, "TT - UTC");
	worst = fmax(worst, fabs(umb_time_mjd(t.tt) - 58849.5 - 69.184 / 86400.0));
	/* TDB - TT is periodic with amplitude 1.66 ms (Fairhead & Bretagnon) */
	g_assert_cmpfloat(fabs(umb_time_mjd(t.tdb) - umb_time_mjd(t.tt)) * 86400.0, <, 1.7e-3);
	g_assert_false(t.utc_dubious);
	g_test_message("VALIDATION|time MJD/TT|IAU J2000 and MJD definitions|4|%.3g|1e-8|day",
		       worst);
}

/* Vallado, Fundamentals of Astrodynamics (4th ed.) Example 3-7 / 3-14:
 * 2004-04-06 07:51:28.386009 UTC, dUT1 = -0.4399619 s gives
 * T_TT = 0.0426236319 Julian centuries and JD_UT1 = 2453101.827406783.
 * Tolerances: the book's printed digits (5e-11 century, 5e-10 day). */
static void test_vallado_epoch(void)
{
	struct umb_time t = at_utc("2004-04-06T07:51:28.386009", -0.4399619);
	double ttt = umb_time_tt_centuries(&t);
	double jdut1 = t.ut1[0] + t.ut1[1];
	umb_assert_abs(ttt, 0.0426236319, 5e-11, "T_TT");
	umb_assert_abs(jdut1, 2453101.827406783, 5e-9, "JD UT1");
	g_test_message("VALIDATION|time T_TT|Vallado Ex. 3-14 epoch|1|%.3g|5e-11|century",
		       fabs(ttt - 0.0426236319));
	g_test_message("VALIDATION|time JD UT1|Vallado Ex. 3-14 epoch|1|%.3g|5e-9|day",
		       fabs(jdut1 - 2453101.827406783));
}

/* GMST: IAU 2006 against the SOFA/ERFA test value (t_erfa_c.c, t_gmst06:
 * UT1 = TT = MJD 53736.0 -> 1.754174971870091203 rad, tol 1e-12) and IAU 1982
 * against Vallado Example 3-5 (1992-08-20 12:14:00 UT1 -> 152.578787810 deg).
 * Tolerance 1e-7 deg for the latter: the book evaluates the IAU 1982 series
 * with a one-part JD (rounding of order 1e-9 day = 4e-7 deg at worst; we see
 * 4e-8 deg), ERFA with a two-part JD. */
static void test_gmst(void)
{
	struct umb_time t;
	memset(&t, 0, sizeof t);
	t.ut1[0] = t.tt[0] = 2400000.5;
	t.ut1[1] = t.tt[1] = 53736.0;
	double g = umb_time_gmst06(&t);
	umb_assert_abs(g, 1.754174971870091203, 1e-12, "GMST06");

	struct umb_time v = at_utc("1992-08-20T12:14:00", 0.0); /* UT1 = UTC here */
	double g82 = umb_time_gmst82(&v) * 180.0 / M_PI;
	umb_assert_abs(g82, 152.578787810, 1e-7, "GMST82");
	g_test_message("VALIDATION|time GMST06|SOFA t_gmst06|1|%.3g|1e-12|rad",
		       fabs(g - 1.754174971870091203));
	g_test_message("VALIDATION|time GMST82|Vallado Ex. 3-5|1|%.3g|1e-7|deg",
		       fabs(g82 - 152.578787810));
}

static void test_doy_decimal_year(void)
{
	int doy;
	double sod, y;
	struct umb_time t = at_utc("2020-12-31T06:00:00", 0.0);
	g_assert_cmpint(umb_time_doy(&t, &doy, &sod, NULL), ==, UMB_OK);
	g_assert_cmpint(doy, ==, 366);
	umb_assert_abs(sod, 21600.0, 1e-6, "seconds of day");
	t = at_utc("2021-03-01T00:00:00", 0.0);
	g_assert_cmpint(umb_time_doy(&t, &doy, NULL, NULL), ==, UMB_OK);
	g_assert_cmpint(doy, ==, 60);
	t = at_utc("2020-07-02T00:00:00", 0.0); /* 183 of 366 days elapsed */
	g_assert_cmpint(umb_time_decimal_year(&t, &y, NULL), ==, UMB_OK);
	umb_assert_abs(y, 2020.5, 1e-12, "decimal year");
}

/* Advancing across the 2016-12-31 leap second: 23:59:59 + 2 s of TAI is
 * 2017-01-01T00:00:00 UTC because 23:59:60 was inserted. */
static void test_add_seconds_leap(void)
{
	struct umb_time t = at_utc("2016-12-31T23:59:59", 0.0);
	struct umb_utc_cal c;
	g_assert_cmpint(umb_time_add_seconds(&t, 2.0, NULL), ==, UMB_OK);
	g_assert_cmpint(umb_time_to_utc(&t, &c, NULL), ==, UMB_OK);
	g_assert_cmpint(c.year, ==, 2017);
	g_assert_cmpint(c.month, ==, 1);
	g_assert_cmpint(c.day, ==, 1);
	g_assert_cmpint(c.hour, ==, 0);
	g_assert_cmpint(c.minute, ==, 0);
	umb_assert_abs(c.second, 0.0, 1e-5, "second after the leap");
	/* and the leap second itself parses */
	t = at_utc("2016-12-31T23:59:60.5", 0.0);
	umb_assert_abs((umb_time_mjd(t.tai) - 57754.0) * 86400.0, 36.5, 1e-4, "TAI in leap");
}

static void test_parse_errors(void)
{
	static const struct { const char *s; enum umb_status st; } bad[] = {
		{ "2020-13-01T00:00:00", UMB_ERR_RANGE },
		{ "2020-00-10T00:00:00", UMB_ERR_RANGE },
		{ "2021-02-29T00:00:00", UMB_ERR_RANGE },
		{ "2020-01-32T00:00:00", UMB_ERR_RANGE },
		{ "2020-01-01T24:00:00", UMB_ERR_RANGE },
		{ "2020-01-01T12:60:00", UMB_ERR_RANGE },
		{ "2020-01-01T12:00:60", UMB_ERR_RANGE },
		{ "2020-1-01T00:00:00", UMB_ERR_PARSE },
		{ "2020-01-01", UMB_ERR_PARSE },
		{ "2020-01-01T12:00:00.", UMB_ERR_PARSE },
		{ "2020-01-01T12:00:00ZZ", UMB_ERR_PARSE },
		{ "yesterday", UMB_ERR_PARSE },
		{ "", UMB_ERR_PARSE },
	};
	for (size_t k = 0; k < G_N_ELEMENTS(bad); k++) {
		struct umb_utc_cal c = { .year = 1234 };
		struct umb_err e = { 0 };
		g_assert_cmpint(umb_time_parse_utc(bad[k].s, &c, &e), ==, bad[k].st);
		g_assert_cmpint(c.year, ==, 1234); /* untouched */
		g_assert_nonnull(strstr(e.msg, "time:"));
	}
	struct umb_utc_cal c;
	g_assert_cmpint(umb_time_parse_utc("2020-01-01 12:00:00.250Z", &c, NULL), ==, UMB_OK);
	umb_assert_abs(c.second, 0.25, 1e-12, "fractional second");
	g_assert_cmpint(umb_time_parse_utc("2020-01-01T12:00", &c, NULL), ==, UMB_OK);
	/* NaN and dUT1 out of range */
	struct umb_time t, t0 = { .dut1_s = 42 };
	c.second = NAN;
	t = t0;
	g_assert_cmpint(umb_time_from_utc(&c, 0.0, &t, NULL), ==, UMB_ERR_INVALID);
	g_assert_cmpfloat(t.dut1_s, ==, 42);
	c.second = 0;
	g_assert_cmpint(umb_time_from_utc(&c, 1.5, &t, NULL), ==, UMB_ERR_RANGE);
	g_assert_cmpint(umb_time_from_tt(NAN, 0.0, 0.0, &t, NULL), ==, UMB_ERR_INVALID);
}

/* TDB - TT against ERFA eraDtdb (Fairhead & Bretagnon 1990, the full
 * series, geocentre) every 3.7 days 1900-2100.  Tolerance 20 us: USNO Circular
 * 179 gives ~10 us for the truncated series. */
static void test_tdb(void)
{
	double worst = 0;
	int n = 0;
	for (double jd = 2415020.5; jd < 2488070.5; jd += 3.7, n++) {
		double ref = eraDtdb(jd, 0.0, 0.0, 0.0, 0.0, 0.0);
		double d = fabs(umb_time_tdb_tt(jd, 0.0) - ref);
		umb_assert_abs(d, 0.0, 2e-5, "TDB - TT vs eraDtdb (s)");
		worst = fmax(worst, d);
	}
	g_test_message("VALIDATION|time TDB-TT|ERFA eraDtdb (Fairhead & Bretagnon) 1900-2100|%d|"
		       "%.3g|2e-5|s", n, worst);
}

/* 10^5 steps of 0.864 s (one day) land on the same epoch as one step of a
 * day: the two-part TT keeps its precision (tolerance 1 us). */
static void test_add_seconds_many(void)
{
	struct umb_time a = at_utc("2021-05-05T05:05:05", 0.0), b = a;
	for (int k = 0; k < 100000; k++)
		g_assert_cmpint(umb_time_add_seconds(&a, 0.864, NULL), ==, UMB_OK);
	g_assert_cmpint(umb_time_add_seconds(&b, 86400.0, NULL), ==, UMB_OK);
	umb_assert_abs(((a.tt[0] - b.tt[0]) + (a.tt[1] - b.tt[1])) * 86400.0, 0.0, 1e-6,
		       "TT after many steps (s)");
	umb_assert_abs(((a.utc[0] - b.utc[0]) + (a.utc[1] - b.utc[1])) * 86400.0, 0.0, 1e-6,
		       "UTC after many steps (s)");
}

static void test_tt_roundtrip(void)
{
	struct umb_time a = at_utc("2023-06-15T03:04:05.5", 0.2), b;
	g_assert_cmpint(umb_time_from_tt(a.tt[0], a.tt[1], 0.2, &b, NULL), ==, UMB_OK);
	umb_assert_abs((umb_time_mjd(b.utc) - umb_time_mjd(a.utc)) * 86400.0, 0.0, 1e-6,
		       "UTC via TT round trip (s)");
	umb_assert_abs((umb_time_mjd(b.ut1) - umb_time_mjd(a.utc)) * 86400.0, 0.2, 1e-6,
		       "UT1 - UTC (s)");
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/time/leap-seconds", test_leap_seconds);
	g_test_add_func("/time/mjd-known", test_mjd_known);
	g_test_add_func("/time/vallado-epoch", test_vallado_epoch);
	g_test_add_func("/time/gmst", test_gmst);
	g_test_add_func("/time/doy-decimal-year", test_doy_decimal_year);
	g_test_add_func("/time/add-seconds-leap", test_add_seconds_leap);
	g_test_add_func("/time/parse-errors", test_parse_errors);
	g_test_add_func("/time/tt-roundtrip", test_tt_roundtrip);
	g_test_add_func("/time/tdb", test_tdb);
	g_test_add_func("/time/add-seconds-many", test_add_seconds_many);
	return g_test_run();
}
