/* Umbra: the Horizontal Wind Model HWM93 (Hedin et al. 1996, J. Atmos.
 * Terr. Phys. 58, 1421; model GWS5, parameter set of 28-JAN-93; thermosphere
 * part after Hedin et al. 1991, JGR 96, 7657), 0 km to the exosphere.
 *
 * The wind is the sum of a divergent (B) and a rotational (C) vector
 * spherical-harmonic field (Legendre functions of latitude up to degree 12,
 * order 3) whose amplitudes vary with local time (diurnal, semidiurnal,
 * terdiurnal), day of year (annual, semiannual), longitude, universal time,
 * F10.7 and the daily Ap.  Three parameter families are evaluated the same
 * way: the exospheric wind WINF, the thermospheric nodes (200 km value and
 * derivative, 150, 130, 115, 100 km and the 100 km derivative) and the 13
 * lower-atmosphere nodes 90 .. 0 km.  Above 200 km the profile relaxes
 * exponentially to WINF (shape S = 0.016 /km); 100..200 km and 0..100 km are
 * cubic splines through the nodes (lib/rt/hwm93.c).
 *
 * The coefficients are read at run time from
 * data/atmosphere/hwm/hwm93_coefficients.txt (Hedin's DATA numbers, 102
 * arrays of 50 values, with the node constants): umb_hwm93_load.  The
 * evaluation allocates nothing and keeps no state: one context may be used
 * from any number of threads.
 *
 * "Quiet" below means the same model with Ap = 4 (where every Ap term of
 * HWM93 vanishes); "disturbed" = total - quiet.  HWM93 has no separate
 * disturbance model (unlike HWM14's DWM07).
 */
#ifndef UMBRA_HWM93_H
#define UMBRA_HWM93_H

#include "umbra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define UMB_HWM93_NCOEF 5100 /* 102 DATA statements x 50 values */
#define UMB_HWM93_ALT_MAX_KM 10000.0

struct umb_hwm93 {
	double p[UMB_HWM93_NCOEF];  /* COMMON /PARMW5/ in storage order */
	double s_per_km;            /* exospheric shape parameter S */
	double zl_km;               /* lower boundary of the exospheric profile */
	double zn1_km[5];           /* thermospheric nodes 200 .. 100 km */
	double zn2_km[14];          /* lower nodes 100 .. 0 km */
	double dgtr, sr, hr, dr;    /* the model's own angle constants (rad/deg, rad/s, rad/h, rad/day) */
};

/* Inputs of one evaluation. */
struct umb_hwm93_in {
	double doy;       /* day of year (1..366; the model was fitted with whole days) */
	double ut_s;      /* universal time, s of day (0..86400) */
	double alt_km;    /* geodetic altitude, km (0..UMB_HWM93_ALT_MAX_KM) */
	double lat_deg;   /* geodetic latitude, deg (-90..90) */
	double lon_deg;   /* geodetic longitude, deg (any, periodic) */
	double stl_h;     /* local apparent solar time, h (any, periodic) */
	double f107a;     /* 81-day mean F10.7, sfu (> 0; 150 in the lower atmosphere) */
	double f107;      /* previous day's F10.7, sfu (> 0) */
	double ap;        /* daily Ap (>= 0; 4 = quiet) */
};

struct umb_hwm93_out {
	double meridional_m_s;  /* + northward */
	double zonal_m_s;       /* + eastward */
};

/* Read the coefficient file.  UMB_ERR_IO (cannot read), UMB_ERR_PARSE naming
 * file:line (a malformed header or number, a wrong count, an array out of
 * storage order, a missing array or constant, a parameter-set check value
 * PSET other than 3/4/5); *out untouched on failure.  Free with
 * umb_hwm93_free. */
enum umb_status umb_hwm93_load(const char *path, struct umb_hwm93 **out, struct umb_err *err);
void umb_hwm93_free(struct umb_hwm93 *m);

/* Check the inputs (UMB_ERR_RANGE naming the input; altitude below 0 km is
 * below the model's range). */
enum umb_status umb_hwm93_check(const struct umb_hwm93_in *in, struct umb_err *err);

/* The wind (GWS5).  in must have passed umb_hwm93_check (outside it the
 * result is meaningless).  No allocation, no state. */
void umb_hwm93_wind(const struct umb_hwm93 *m, const struct umb_hwm93_in *in, struct umb_hwm93_out *out);

/* Convenience: local solar time from UT and longitude (stl = ut/3600 +
 * lon/15), checked, then umb_hwm93_wind; *quiet (may be NULL) = the same
 * with Ap = 4. */
enum umb_status umb_hwm93_eval(const struct umb_hwm93 *m, double doy, double ut_s, double alt_km,
			       double lat_deg, double lon_deg, double f107a, double f107, double ap,
			       struct umb_hwm93_out *out, struct umb_hwm93_out *quiet, struct umb_err *err);

#ifdef __cplusplus
}
#endif

#endif
