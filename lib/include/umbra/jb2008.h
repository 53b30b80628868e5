/* Umbra: Jacchia-Bowman 2008 (JB2008) inputs: the solar and geomagnetic
 * indices of the Space Environment Technologies (SET) files.
 *
 * SOLFSMY.TXT: '#' header lines, then one row per UTC day
 *   YYYY DDD JulianDay F10 F81c S10 S81c M10 M81c Y10 Y81c Ssrc
 * (JulianDay = JD at 12 UT of the date; indices in sfu, daily values for
 * 0-24 UT of the date; Ssrc four source characters).
 * DTCFILE.TXT: one row per UTC day "DTC YYYY DDD" + 24 integers, the
 * Dst-driven exospheric temperature change dTc (K) at 00, 01, ... 23 UT.
 *
 * Lags (SET's header of SOLFSMY.TXT, Bowman et al. 2008, AIAA 2008-6438):
 * at an epoch of UTC day D, F10, S10 and their 81-day centred means are the
 * values of day D - 1, M10 and its mean of day D - 2, Y10 and its mean of
 * day D - 5.  dTc is interpolated linearly in time between the hourly
 * values (the value of hour h applies at h:00 UT).
 *
 * The files are the user's (SET's licence: not redistributable); Umbra
 * reads them at run time and ships none.  Loading allocates once; queries
 * do not allocate and only read, so a loaded object may be shared by
 * threads.
 */
#ifndef UMBRA_JB2008_H
#define UMBRA_JB2008_H

#include "umbra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Lags of the indices (days). */
#define UMB_JB2008_LAG_F10_DAYS 1
#define UMB_JB2008_LAG_S10_DAYS 1
#define UMB_JB2008_LAG_M10_DAYS 2
#define UMB_JB2008_LAG_Y10_DAYS 5

/* Valid ranges of the inputs.  Solar indices (F10, S10, M10, Y10 and their
 * 81-day means): 40 .. 400 sfu.  SET's data release 8_1_0 (1997-2025) spans
 * 52 .. 336 sfu (Y10 52, F10 64 .. 336); JB2008 was fitted to 1997-2007
 * (F10 up to ~300); 40 and 400 leave room for quieter and stronger cycles
 * without accepting the 0.0 that marks a missing value in SET's files (303
 * days of S81c in 1998) or a misplaced column.  dTc: 0 .. 1000 K (the files
 * hold 0 .. 579 K, the 2003 and 2024 storms included; the Dst-driven dTc is
 * not negative). */
#define UMB_JB2008_INDEX_MIN_SFU 40.0
#define UMB_JB2008_INDEX_MAX_SFU 400.0
#define UMB_JB2008_DTC_MIN_K 0.0
#define UMB_JB2008_DTC_MAX_K 1000.0

/* The inputs of the JB2008 density function for one epoch (sfu, K). */
struct umb_jb2008_indices {
	double f10, f10b;   /* F10.7 and its 81-day centred mean, day - 1 */
	double s10, s10b;   /* EUV index S10 and mean, day - 1 */
	double m10, m10b;   /* Mg II index M10 and mean, day - 2 */
	double y10, y10b;   /* X-ray / Lyman-alpha index Y10 and mean, day - 5 */
	double dtc_K;       /* dTc (K), interpolated between the hourly values */
};

/* Check every index against the ranges above.  Returns UMB_ERR_INVALID with
 * the index named ("F10 = 500 sfu is outside JB2008's 40 .. 400 sfu") and
 * *which (if not NULL) = 0..8 in the order f10, f10b, s10, s10b, m10, m10b,
 * y10, y10b, dtc_K; UMB_OK otherwise. */
enum umb_status umb_jb2008_indices_check(const struct umb_jb2008_indices *ix, int *which, struct umb_err *err);

/* One loaded SOLFSMY.TXT (consecutive days). */
struct umb_jb2008_sol;
/* One loaded DTCFILE.TXT (consecutive days). */
struct umb_jb2008_dtc;

/* Load SOLFSMY.TXT.  Returns UMB_ERR_IO (cannot read), UMB_ERR_PARSE with
 * "path:line:column: ..." for a short or malformed row (a field missing or
 * not a number, an index outside UMB_JB2008_INDEX_MIN_SFU ..
 * UMB_JB2008_INDEX_MAX_SFU, a day-of-year or Julian day that disagrees with
 * the date, days not consecutive) or a file without rows.  An index of
 * exactly 0.0 is SET's mark of a missing value: loaded, and refused by
 * umb_jb2008_indices_at when an epoch needs it.  *out untouched on failure. */
enum umb_status umb_jb2008_sol_load(const char *path, struct umb_jb2008_sol **out, struct umb_err *err);
/* The same from text in memory (name used in messages). */
enum umb_status umb_jb2008_sol_parse(const char *text, const char *name, struct umb_jb2008_sol **out,
				     struct umb_err *err);
void umb_jb2008_sol_free(struct umb_jb2008_sol *sol);

/* Load DTCFILE.TXT; errors as umb_jb2008_sol_load (rows need "DTC", year,
 * day and 24 whole numbers of K within UMB_JB2008_DTC_MIN_K ..
 * UMB_JB2008_DTC_MAX_K). */
enum umb_status umb_jb2008_dtc_load(const char *path, struct umb_jb2008_dtc **out, struct umb_err *err);
enum umb_status umb_jb2008_dtc_parse(const char *text, const char *name, struct umb_jb2008_dtc **out,
				     struct umb_err *err);
void umb_jb2008_dtc_free(struct umb_jb2008_dtc *dtc);

/* Days covered (MJD of 0 h UTC of the first day, and of the day after the
 * last). */
void umb_jb2008_sol_span(const struct umb_jb2008_sol *sol, int *mjd_first, int *mjd_end);
void umb_jb2008_dtc_span(const struct umb_jb2008_dtc *dtc, int *mjd_first, int *mjd_end);

/* Indices at mjd_utc (MJD, UTC) with the lags applied.  dtc may be NULL:
 * then out->dtc_K is left as given.  Returns UMB_ERR_RANGE naming the file
 * and the day needed when a lagged day or an hourly value is outside the
 * files' span (dTc after 23 UT of the last day needs the next day), and
 * "path:line:column: ... missing" when a needed index is SET's 0.0;
 * UMB_ERR_INVALID for NULL or a non-finite epoch.  out untouched on failure. */
enum umb_status umb_jb2008_indices_at(const struct umb_jb2008_sol *sol, const struct umb_jb2008_dtc *dtc,
				      double mjd_utc, struct umb_jb2008_indices *out, struct umb_err *err);

/* ---- The density model (lib/rt/jb2008.c) ------------------------------
 *
 * Jacchia-Bowman 2008: Bowman, Tobiska, Marcos, Huang, Lin & Burke (2008),
 * "A New Empirical Thermospheric Density Model JB2008 Using New Solar and
 * Geomagnetic Indices", AIAA 2008-6438, on the Jacchia (1970, 1971) / CIRA-72
 * integration form (temperature profile, barometric equation 90-105 km,
 * diffusion of N2, O2, O, Ar, He, H above).  Details in docs/physics.md.
 */

/* Altitude range of the model (km).  Below 90 km the boundary conditions do
 * not hold; above 2500 km the high-altitude correction is an extrapolation
 * (the published checks stop at 2300 km). */
#define UMB_JB2008_ALT_MIN_KM 90.0
#define UMB_JB2008_ALT_MAX_KM 2500.0

/* One evaluation point, in the model's own convention.  Right ascensions in
 * any one geocentric equatorial frame (the model uses the hour angle
 * ra_rad - sun_ra_rad). */
struct umb_jb2008_point {
	double mjd_utc;     /* epoch (MJD, UTC): day of year of the semiannual term */
	double sun_ra_rad;  /* right ascension of the Sun */
	double sun_dec_rad; /* declination of the Sun */
	double ra_rad;      /* right ascension of the point */
	double lat_rad;     /* latitude of the point (geodetic, as SET's driver) */
	double alt_km;      /* height, UMB_JB2008_ALT_MIN_KM .. UMB_JB2008_ALT_MAX_KM */
};

struct umb_jb2008_out {
	double rho_kg_m3;   /* total mass density */
	double t_exo_K;     /* exospheric temperature above the point, the one of
			     * the profile: Tc (1 + 0.31 D) + dTc + dtc_local_K (SET's
			     * code prints it without dtc_local_K as TEMP(1)) */
	double dtc_local_K; /* local-time/latitude/height correction of T_inf
			     * (JB2006; 0 below 120 and above 800 km) */
	double t_K;         /* temperature at the point */
	double tc_K;        /* global nighttime minimum exospheric temperature Tc */
	double n_m3[6];     /* N2, O2, O, Ar, He, H number densities (before the
			     * semiannual, seasonal-latitudinal and high-altitude
			     * factors) */
	double semiannual_log10; /* the semiannual term F(z) G(t) (log10 density) */
	double seasonal_lat_log10; /* Jacchia 1970 seasonal-latitudinal term of the
				    * lower thermosphere (log10 density) */
	double high_alt_factor;  /* the > 1000 km correction (1 below 1000 km) */
};

/* Density, temperatures at one point for the given indices (dtc_K included).
 * Returns UMB_ERR_RANGE for a height outside the range, UMB_ERR_INVALID for
 * NULL, non-finite inputs or indices outside their ranges
 * (umb_jb2008_indices_check; the message names the input).  No
 * allocation; thread-safe.  out untouched on failure. */
enum umb_status umb_jb2008_eval(const struct umb_jb2008_point *p, const struct umb_jb2008_indices *ix,
				struct umb_jb2008_out *out, struct umb_err *err);

/* The point from geocentric GCRF vectors: both are rotated to the mean
 * equator and equinox of date (IAU 2006 precession; the model's angles are
 * of date, as in SET's driver: without the rotation, in 2003, T_inf moved
 * by up to 0.03 K and the reference profile's densities by up to 1.7e-4,
 * growing with the years since J2000), then the Sun's right ascension and
 * declination from r_sun (any length unit) and the point's right ascension
 * from r (its latitude and height given, as the model takes the geodetic
 * ones).  UMB_ERR_INVALID for a zero or non-finite vector or epoch. */
enum umb_status umb_jb2008_point_from_vectors(double mjd_utc, const double r_sun[3], const double r[3],
					      double lat_rad, double alt_km, struct umb_jb2008_point *p,
					      struct umb_err *err);

/* atmosphere = auto: NRLMSISE-00 below, JB2008 above UMB_JB2008_AUTO_SWITCH_KM
 * (ECSS-E-ST-10-04C recommends JB2008 above 120 km), blended in ln rho over
 * switch +- UMB_JB2008_AUTO_HALF_WIDTH_KM with the weight of JB2008
 * w = 3 t^2 - 2 t^3, t = (z - (switch - half)) / (2 half): 0 below 115 km,
 * 1 above 125 km, 1/2 at 120 km, w' = 0 at both ends, so the density and
 * its height derivative are continuous (docs/physics.md). */
#define UMB_JB2008_AUTO_SWITCH_KM 120.0
#define UMB_JB2008_AUTO_HALF_WIDTH_KM 5.0

/* The weight of JB2008 at a height (km). */
double umb_jb2008_auto_weight(double alt_km);
/* exp((1 - w) ln rho_msis + w ln rho_jb2008) with w = umb_jb2008_auto_weight;
 * either density alone where its weight is 1 (also when the other is 0). */
double umb_jb2008_auto_blend(double alt_km, double rho_msis_kg_m3, double rho_jb2008_kg_m3);

#ifdef __cplusplus
}
#endif

#endif
