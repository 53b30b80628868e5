/* Umbra: time scales (UTC, TAI, TT, UT1, TDB) via ERFA.
 *
 * An epoch is held in every scale at once, each as a two-part Julian date
 * (jd1 + jd2, days) exactly as ERFA uses them: the sum is the Julian date,
 * the split keeps precision (jd1 is normally the integral part + 0.5 or
 * 2400000.5).  UTC is the quasi-JD of ERFA (a UTC day with a leap second
 * is 86401 s long).  Leap seconds come from ERFA's built-in table (eraDat),
 * so they are as current as the installed liberfa.
 *
 * UT1 = UTC + dUT1 with the dUT1 (s) given at construction (0 when no EOP
 * is known: UT1 is then UTC, good to 0.9 s).  TDB - TT is the geocentric
 * series of USNO Circular 179 eq. 2.6 (|TDB - TT| < 1.7 ms, series error
 * about 10 us; umb_time_tdb_tt).
 *
 * All functions are pure: no globals, thread-safe, no allocation.
 */
#ifndef UMBRA_TIME_H
#define UMBRA_TIME_H

#include "umbra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Modified Julian date offset: MJD = JD - 2400000.5. */
#define UMB_MJD_OFFSET 2400000.5
/* Julian date of J2000.0 (TT). */
#define UMB_JD_J2000 2451545.0
#define UMB_DAY_S 86400.0

/* One epoch in every time scale (two-part Julian dates, days). */
struct umb_time {
	double utc[2];
	double tai[2];
	double tt[2];
	double ut1[2];
	double tdb[2];
	double dut1_s; /* UT1 - UTC used (s) */
	/* 1 when ERFA flags the UTC date as dubious for leap seconds (before
	 * 1960, or more than ~5 years after the release of its leap-second
	 * table): TAI - UTC is then extrapolated with the last known value. */
	int utc_dubious;
};

/* A civil UTC date and time of day. */
struct umb_utc_cal {
	int year, month, day;
	int hour, minute;
	double second; /* 0 <= second < 60 (61 on a leap-second day at 23:59) */
};

/* Build an epoch from a UTC calendar date.
 * cal: UTC date/time (Gregorian; ERFA accepts years -4799 .. ; leap second
 *      tables start 1960, earlier dates are accepted with "dubious" ERFA status
 *      treated as OK since TAI-UTC is then extrapolated by ERFA).
 * dut1_s: UT1 - UTC (s), |dut1| < 1 (use 0 without EOP).
 * t: output.  Returns UMB_ERR_RANGE for fields out of range (month 13,
 * second 60 on a day without a leap second, ...), UMB_ERR_INVALID for NaN. */
enum umb_status umb_time_from_utc(const struct umb_utc_cal *cal, double dut1_s,
				  struct umb_time *t, struct umb_err *err);

/* Parse ISO-8601 UTC text "YYYY-MM-DDTHH:MM:SS[.fff][Z]" (a space is accepted
 * instead of 'T'; seconds may be omitted: "YYYY-MM-DDTHH:MM").  Checks ranges
 * (month 1-12, day within the month, hour < 24, minute < 60, second < 60, or
 * < 61 on a leap-second day).  cal untouched on failure (UMB_ERR_PARSE for bad
 * text, UMB_ERR_RANGE for out-of-range fields). */
enum umb_status umb_time_parse_utc(const char *text, struct umb_utc_cal *cal,
				   struct umb_err *err);

/* Build an epoch from a TT Julian date (two parts, days). dut1_s as above. */
enum umb_status umb_time_from_tt(double tt1, double tt2, double dut1_s,
				 struct umb_time *t, struct umb_err *err);

/* Advance t by dt_s seconds of TT (= TAI = SI seconds); UTC and UT1 follow
 * (through leap seconds), dUT1 is kept.  t untouched on failure. */
enum umb_status umb_time_add_seconds(struct umb_time *t, double dt_s, struct umb_err *err);

/* MJD of a two-part JD (days). */
static inline double umb_time_mjd(const double jd[2])
{
	return (jd[0] - UMB_MJD_OFFSET) + jd[1];
}

/* UTC calendar date of t (second in [0, 61)). */
enum umb_status umb_time_to_utc(const struct umb_time *t, struct umb_utc_cal *cal,
				struct umb_err *err);

/* Day of year of the UTC date (1 = 1 January) and seconds into the UTC day. */
enum umb_status umb_time_doy(const struct umb_time *t, int *doy, double *sec_of_day,
			     struct umb_err *err);

/* Decimal year of the UTC epoch: year + (elapsed days of the year) / (days in
 * the year), e.g. 2020-07-02T00:00 -> 2020.5 (2020 has 366 days). */
enum umb_status umb_time_decimal_year(const struct umb_time *t, double *year,
				      struct umb_err *err);

/* TAI - UTC (s) on a UTC date (leap seconds from ERFA's table). */
enum umb_status umb_time_tai_utc(int year, int month, int day, double fraction_of_day,
				 double *tai_utc_s, struct umb_err *err);

/* Calendar date (Gregorian) -> MJD at 0h (days). */
enum umb_status umb_mjd_from_cal(int year, int month, int day, double *mjd,
				 struct umb_err *err);
/* MJD (days) -> Gregorian calendar date and fraction of day. */
enum umb_status umb_mjd_to_cal(double mjd, int *year, int *month, int *day, double *fd,
			       struct umb_err *err);

/* Greenwich mean sidereal time, IAU 2006 (eraGmst06), radians in [0, 2pi). */
double umb_time_gmst06(const struct umb_time *t);
/* Greenwich mean sidereal time, IAU 1982 (eraGmst82, used for TEME), radians. */
double umb_time_gmst82(const struct umb_time *t);
/* Earth rotation angle (IAU 2000, eraEra00), radians in [0, 2pi). */
double umb_time_era(const struct umb_time *t);
/* TDB - TT at the geocentre (s) for a TT two-part JD (Kaplan 2005, USNO
 * Circular 179 eq. 2.6, good to about 10 us in 1600-2200). */
double umb_time_tdb_tt(double tt1, double tt2);
/* Julian centuries of TT since J2000.0. */
double umb_time_tt_centuries(const struct umb_time *t);

#ifdef __cplusplus
}
#endif

#endif
