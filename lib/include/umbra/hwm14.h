/* Umbra: the Horizontal Wind Model HWM14 (Drob et al. 2015, Earth Space
 * Sci. 2, 301), with the DWM07 disturbance winds (Emmert et al. 2008, JGR 113,
 * A11319) in quasi-dipole coordinates (Richmond 1995; Emmert et al. 2010).
 *
 * Quiet-time winds: vector spherical harmonics in geodetic latitude and
 * longitude (stationary planetary waves m <= maxm), migrating tides in solar
 * local time (l <= maxl), annual/semiannual harmonics of the day of year
 * (s <= maxs), a sin(n theta) zonal mean, each on the levels of a cubic
 * B-spline profile in altitude (nodes vnode, 0 .. 250 km), above 200 km an
 * exponential relaxation (scale 60 km) to a constant upper-level wind.
 * Disturbance winds: DWM07 vector spherical harmonics in quasi-dipole
 * latitude and magnetic local time, quadratic B-splines in Kp (Kp from the
 * 3-hour ap), a high-latitude mask of width twidth and the height factor
 * 1 / (1 + exp(-(h - 125 km) / twidth)); rotated to geographic north/east
 * with the QD base vectors of the gd2qd expansion (epoch 1994, 250 km).
 *
 * umb_hwm14_new() loads NRL's release HWM14.123114 files (all little-endian;
 * data/atmosphere/hwm/, byte-identical to NRL's) with the checked reader below:
 *
 * - hwm123114.bin (stream, no record markers): int32 nbf, maxs, maxm, maxl,
 *   maxn, ncomp, nlev, p; float64 vnode[0..nlev+p] (altitude nodes, km); for
 *   each of the nlev - p levels: int32 order[ncomp], int32 nb, float64
 *   mparm[nbf]; then float64 e1[5], e2[5].
 * - dwm07b104i.dat (Fortran unformatted sequential: every record framed by its
 *   int32 byte length before and after): {int32 nterm, mmax, nmax},
 *   {int32 termarr[nterm][3]}, {float32 coeff[nterm]}, {float32 twidth}.
 * - gd2qd.dat (sequential): {int32 nmax, mmax, nterm, float32 epoch, alt},
 *   {float64 coeff[3][nterm]} (Fortran coeff(0:nterm-1, 0:2)).
 *
 * Every count is checked against the bytes present (checked arithmetic) and
 * against the limits below before anything is allocated; umb_hwm14_new()
 * also checks that each level's spectral orders give its coefficient count
 * and that every DWM07 term index points into its tables.
 *
 * The evaluation functions do not allocate and only read the context, so one
 * context may serve several threads.
 */
#ifndef UMBRA_HWM14_H
#define UMBRA_HWM14_H

#include "umbra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define UMB_HWM14_MAX_NBF 4096      /* basis functions per level */
#define UMB_HWM14_MAX_NLEV 256      /* levels of the vertical profile */
#define UMB_HWM14_MAX_NCOMP 16
#define UMB_HWM14_MAX_TERMS 4096    /* DWM07 and QD expansion terms */
#define UMB_HWM14_MAX_DEGREE 16     /* spherical-harmonic degree and order, all parts */

struct umb_hwm14_data {
	/* quiet-time model (hwm123114.bin) */
	int nbf, maxs, maxm, maxl, maxn, ncomp, nlev, p;
	double *vnode_km;   /* nlev + p + 1 altitude nodes */
	int *order;         /* (nlev - p) x ncomp */
	int *nb;            /* nlev - p */
	double *mparm;      /* (nlev - p) x nbf, level-major */
	double e1[5], e2[5];
	/* disturbance winds (dwm07b104i.dat) */
	int dwm_nterm, dwm_mmax, dwm_nmax;
	int *dwm_termarr;   /* nterm x 3 */
	double *dwm_coeff;  /* nterm (from float32) */
	double dwm_twidth;
	/* geodetic -> quasi-dipole expansion (gd2qd.dat) */
	int qd_nmax, qd_mmax, qd_nterm;
	double qd_epoch, qd_alt_km;
	double *qd_coeff;   /* 3 x nterm, component-major */
};

/* Load the three files.  Returns UMB_ERR_IO (cannot read), UMB_ERR_FORMAT
 * naming the file and byte offset (a record marker that disagrees with its
 * length or with the other marker, a count outside the limits or
 * inconsistent with the file size, trailing bytes, a non-finite number);
 * *out untouched on failure. */
enum umb_status umb_hwm14_data_load(const char *quiet_bin, const char *dwm_dat, const char *qd_dat,
				    struct umb_hwm14_data **out, struct umb_err *err);
void umb_hwm14_data_free(struct umb_hwm14_data *d);

/* ---- the model ---- */

struct umb_hwm14; /* opaque: the data and the precomputed recursion constants */

/* One evaluation: the winds at a point (m/s; meridional + northward, zonal +
 * eastward, geographic).  disturbed_* are zero when ap < 0. */
struct umb_hwm14_wind {
	double quiet_meridional_m_s, quiet_zonal_m_s;
	double disturbed_meridional_m_s, disturbed_zonal_m_s;
	double meridional_m_s, zonal_m_s; /* quiet + disturbed */
};

/* Load the three files (paths as umb_hwm14_data_load) and precompute.
 * Errors: those of umb_hwm14_data_load, and UMB_ERR_FORMAT when a level's
 * orders do not give its nb coefficients, a degree exceeds
 * UMB_HWM14_MAX_DEGREE or a DWM07 term index is out of range. */
enum umb_status umb_hwm14_new(const char *quiet_bin, const char *dwm_dat, const char *qd_dat,
			      struct umb_hwm14 **out, struct umb_err *err);
void umb_hwm14_free(struct umb_hwm14 *m);

/* The full model, as NRL's hwm14(): quiet winds plus, when ap_3h >= 0, the
 * DWM07 disturbance winds.
 *   doy        day of year (NRL passes the integer day, 1..366)
 *   ut_s       universal time of day (s)
 *   alt_km     geodetic altitude (km, >= 0; above 250 km the profile
 *              relaxes to its upper-level value)
 *   glat_deg   geodetic latitude (deg, -90..90), glon_deg east longitude (deg)
 *   ap_3h      current 3-hour ap index (0..400 used; < 0 = quiet winds only)
 * Returns UMB_ERR_RANGE (an argument non-finite, alt_km < 0, |glat_deg| > 90)
 * naming the argument; *out untouched on failure. */
enum umb_status umb_hwm14_eval(const struct umb_hwm14 *m, double doy, double ut_s, double alt_km,
			       double glat_deg, double glon_deg, double ap_3h,
			       struct umb_hwm14_wind *out, struct umb_err *err);

/* DWM07 in magnetic coordinates (NRL's dwm07b): disturbance winds in
 * quasi-dipole north/east (m/s) at magnetic local time mlt_h (hours),
 * quasi-dipole latitude qdlat_deg (deg) and Kp (0..8 used, clamped), without
 * the height factor.  No checks (inputs must be finite). */
void umb_hwm14_dwm_magnetic(const struct umb_hwm14 *m, double mlt_h, double qdlat_deg, double kp,
			    double *mer_m_s, double *zon_m_s);

/* Kp from the 3-hour ap (NRL's ap-to-Kp table, linear between its entries;
 * ap clamped to 0..400). */
double umb_hwm14_ap_to_kp(double ap);

/* Quasi-dipole latitude and longitude (deg) of a geodetic point (the gd2qd
 * expansion; altitude fixed at the expansion's 250 km) and magnetic local
 * time (hours, not wrapped) at day of year doy and universal time ut_s. */
void umb_hwm14_qd(const struct umb_hwm14 *m, double glat_deg, double glon_deg, double doy,
		  double ut_s, double *qdlat_deg, double *qdlon_deg, double *mlt_h);

#ifdef __cplusplus
}
#endif

#endif
