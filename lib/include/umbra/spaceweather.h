/* Umbra: solar and geomagnetic indices from the CelesTrak space-weather file.
 *
 * Reads the legacy TXT format ("DATATYPE CssiSpaceWeather", version 1.2,
 * https://celestrak.org/SpaceData/SpaceWx-format.php): the OBSERVED,
 * DAILY_PREDICTED and MONTHLY_PREDICTED sections, fixed columns
 * FORMAT(I4,I3,I3,I5,I3,8I3,I4,8I4,I4,F4.1,I2,I4,F6.1,I2,5F6.1).  Per day it
 * keeps the eight 3-hourly ap, the daily Ap, and the F10.7 flux (observed and
 * adjusted to 1 AU) with its observed 81-day centred average; per predicted
 * month the F10.7 values (monthly rows carry no Ap).
 *
 * umb_sw_msis_inputs() returns what NRLMSISE-00 needs for an epoch: the
 * OBSERVED F10.7 of the previous day, the observed 81-day centred average of
 * the day, the daily Ap and the 7-element Ap history (NRLMSISE-00 conventions;
 * days are UTC days).
 *
 * Loading allocates once; queries do not allocate and only read the object,
 * so one loaded object may be shared by threads.
 */
#ifndef UMBRA_SPACEWEATHER_H
#define UMBRA_SPACEWEATHER_H

#include "umbra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

struct umb_sw;

/* Nominal Ap used where the file has none (monthly-predicted months): 15,
 * i.e. Kp = 3, flagged UMB_SW_AP_NOMINAL. */
#define UMB_SW_AP_NOMINAL_VALUE 15.0

/* Flags of a query result (bit set). */
enum {
	UMB_SW_DAILY_PREDICTED = 1,   /* some value came from the daily-predicted section */
	UMB_SW_MONTHLY_PREDICTED = 2, /* some value came from the monthly-predicted section */
	UMB_SW_AP_NOMINAL = 4,        /* Ap not in the file: UMB_SW_AP_NOMINAL_VALUE used */
};

/* One day of the file. */
struct umb_sw_day {
	int mjd;              /* MJD of 0h UTC of the day */
	int year, month, day;
	double ap3[8];        /* 3-hourly ap, 0-3 h, 3-6 h, ... 21-24 h UTC */
	double ap;            /* daily Ap (mean of the eight) */
	double f107_obs;      /* observed F10.7 (sfu) */
	double f107_adj;      /* F10.7 adjusted to 1 AU (sfu) */
	double f107_obs_ctr81;/* 81-day centred average of the observed F10.7 (sfu) */
	int predicted;        /* 0 observed, UMB_SW_DAILY_PREDICTED */
};

/* NRLMSISE-00 inputs for an epoch. */
struct umb_sw_msis {
	double f107;          /* observed F10.7 of the previous day (sfu) */
	double f107a;         /* observed 81-day centred average of the day (sfu) */
	double ap;            /* daily Ap of the day */
	double ap_array[7];   /* Ap history, the layout of umb_nrlmsise_input.ap_array */
	int flags;            /* UMB_SW_* */
};

/* Load a space-weather file.  Returns UMB_ERR_IO if it cannot be read,
 * UMB_ERR_PARSE with "path:line: ..." for a malformed row, a missing or
 * repeated section, a point count that disagrees with NUM_..._POINTS, or
 * days that are not consecutive.  *out untouched on failure. */
enum umb_status umb_sw_load(const char *path, struct umb_sw **out, struct umb_err *err);

/* Free a loaded file (NULL accepted). */
void umb_sw_free(struct umb_sw *sw);

/* Coverage (MJD UTC): first day, first day after the daily table, and the end
 * of the last predicted month (exclusive). */
void umb_sw_coverage(const struct umb_sw *sw, double *mjd_first, double *mjd_daily_end,
		     double *mjd_end);

/* The daily record of day mjd (integer MJD of 0h UTC).  UMB_ERR_RANGE outside
 * the observed + daily-predicted sections.  out untouched on failure. */
enum umb_status umb_sw_get_day(const struct umb_sw *sw, int mjd, struct umb_sw_day *out,
			       struct umb_err *err);

/* NRLMSISE-00 inputs at mjd_utc (MJD, UTC).  The Ap history needs the three
 * days before, F10.7 the previous day.  In the monthly-predicted range (and the
 * gap between the last daily and the first monthly row, which takes the first
 * monthly row) F10.7 comes from the month's row and every Ap is the nominal
 * value, flagged.  Returns UMB_ERR_RANGE, naming the file's coverage, for an
 * epoch before the fourth day of the file or after the last month;
 * UMB_ERR_INVALID for a non-finite epoch.  out untouched on failure. */
enum umb_status umb_sw_msis_inputs(const struct umb_sw *sw, double mjd_utc,
				   struct umb_sw_msis *out, struct umb_err *err);

#ifdef __cplusplus
}
#endif

#endif
