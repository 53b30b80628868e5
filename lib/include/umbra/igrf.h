/* Umbra: International Geomagnetic Reference Field (IGRF) and tilted dipole.
 *
 * Reads the official IAGA coefficient table ("igrfNNcoeffs.txt": g/h rows
 * with one column per 5-year epoch and a final secular-variation column
 * "YYYY-YY") or the SHC format (header "nmin nmax nepochs order steps first
 * last", an epoch row, then "n m value..." rows; h rows carry a negative m
 * or repeat (n, m) after the g row).  Epochs and degrees are taken from the
 * file, so later IGRF generations of the same layout work unchanged.
 *
 * Time dependence: linear between epochs; the SV column of the .txt table
 * becomes one more epoch at the end of its span (2025 + 5 SV = 2030 for
 * IGRF-14), exactly as the IAGA software applies it.  After the last epoch
 * the last segment is extrapolated (flagged, allowed for
 * UMB_IGRF_EXTRAPOLATION_YEARS); before the first epoch is an error.
 *
 * Field: Schmidt semi-normalised spherical harmonics, reference radius
 * 6371.2 km, nT.  Components X (north), Y (east), Z (down) in the local
 * frame of the input (geodetic WGS84 or geocentric), the Earth-fixed vector
 * and the GCRF vector through a caller-supplied dcm_ei.  Regular at the
 * poles (the longitude given fixes the local frame there).
 *
 * A model is read-only after loading and may be shared by threads; the
 * evaluations allocate nothing.
 */
#ifndef UMBRA_IGRF_H
#define UMBRA_IGRF_H

#include "umbra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define UMB_IGRF_NMAX 20             /* highest degree the reader accepts */
#define UMB_IGRF_MAX_EPOCHS 64
#define UMB_IGRF_RADIUS_KM 6371.2    /* reference radius of the IGRF */
#define UMB_IGRF_EXTRAPOLATION_YEARS 10.0
/* Points deeper than this below the WGS84 surface are refused. */
#define UMB_IGRF_MAX_DEPTH_KM 100.0

struct umb_igrf {
	char name[64];
	int nmax;                          /* highest degree in the file */
	int nepochs;                       /* including the SV end point */
	double epoch[UMB_IGRF_MAX_EPOCHS]; /* decimal years, increasing */
	double valid_end;                  /* last epoch: later dates are extrapolated */
	double *g, *h;                     /* nepochs x ncoef, index n(n+1)/2 + m (nT) */
	int ncoef;
	/* Schmidt recursion constants (filled at load), index n(n+1)/2 + m:
	 * P_nm = ka t P_n-1,m - kb P_n-2,m; sectorial factor kd[m]. */
	double ka[(UMB_IGRF_NMAX + 1) * (UMB_IGRF_NMAX + 2) / 2];
	double kb[(UMB_IGRF_NMAX + 1) * (UMB_IGRF_NMAX + 2) / 2];
	double kd[UMB_IGRF_NMAX + 1];
};

/* Load an IGRF coefficient file (format recognised from the content).
 * Returns UMB_ERR_IO, UMB_ERR_PARSE (file:line and the element at fault:
 * truncated row, bad number or NaN, degree/order out of range, duplicate or
 * missing coefficient, epochs not increasing), UMB_ERR_UNSUPPORTED (SHC
 * spline order other than 2); *out untouched on failure. */
enum umb_status umb_igrf_load(const char *path, struct umb_igrf **out, struct umb_err *err);
/* The same from text in memory (name is used in messages). */
enum umb_status umb_igrf_parse(const char *text, size_t len, const char *name,
			       struct umb_igrf **out, struct umb_err *err);
void umb_igrf_free(struct umb_igrf *model);

/* One field evaluation. */
struct umb_igrf_field {
	double north_nT, east_nT, down_nT; /* X, Y, Z in the local frame of the input */
	double horizontal_nT, total_nT;
	double inclination_rad;            /* dip, positive down */
	double declination_rad;            /* east of north */
	double b_ecef_nT[3];               /* the vector in Earth-fixed axes */
	int extrapolated;                  /* 1 when year > model->valid_end */
};

/* Field at a geodetic (WGS84) position.
 * year: decimal year (UTC calendar: year + elapsed fraction of the year).
 * lat_rad: geodetic latitude, [-pi/2, pi/2].  lon_rad: east longitude.
 * h_m: height above the ellipsoid (m), > -UMB_IGRF_MAX_DEPTH_KM.
 * nmax: degree to use (0 or > model->nmax: all).  Components are in the
 * geodetic north/east/down frame.  Returns UMB_ERR_RANGE (latitude, height,
 * date before the first epoch or past the extrapolation limit),
 * UMB_ERR_INVALID (NaN, NULL); out untouched on failure. */
enum umb_status umb_igrf_geodetic(const struct umb_igrf *model, double year, double lat_rad,
				  double lon_rad, double h_m, int nmax, struct umb_igrf_field *out,
				  struct umb_err *err);

/* Field at a geocentric position: lat_rad geocentric latitude, r_m distance
 * from the Earth's centre (m).  Components in the geocentric
 * north/east/down frame.  Errors as umb_igrf_geodetic. */
enum umb_status umb_igrf_geocentric(const struct umb_igrf *model, double year, double lat_rad,
				    double lon_rad, double r_m, int nmax,
				    struct umb_igrf_field *out, struct umb_err *err);

/* Field vector (nT, Earth-fixed axes) at an Earth-fixed position r_e (m).
 * extrapolated may be NULL.  Errors as umb_igrf_geocentric. */
enum umb_status umb_igrf_ecef(const struct umb_igrf *model, double year, const double r_e[3],
			      int nmax, double b_e_nT[3], int *extrapolated, struct umb_err *err);

/* Field vector (nT, GCRF axes) at an inertial position r_i (m), with dcm_ei
 * the GCRF -> ITRF matrix of the epoch (r_e = dcm_ei r_i; e.g. from the
 * frames module).  Errors as umb_igrf_ecef. */
enum umb_status umb_igrf_gcrf(const struct umb_igrf *model, double year, const double dcm_ei[3][3],
			      const double r_i[3], int nmax, double b_i_nT[3], int *extrapolated,
			      struct umb_err *err);

/* Tilted (centred) dipole of the degree-1 coefficients at `year`:
 * B = (a/r)^3 [3 (g.r^) r^ - g], g = (g11, h11, g10) in Earth-fixed axes.
 * r_e: Earth-fixed position (m).  b_e_nT: output (nT, Earth-fixed).
 * axis_e (may be NULL): unit vector of the dipole moment (points to the
 * southern hemisphere for the present field).  Errors as umb_igrf_ecef. */
enum umb_status umb_igrf_dipole(const struct umb_igrf *model, double year, const double r_e[3],
				double b_e_nT[3], double axis_e[3], struct umb_err *err);

#ifdef __cplusplus
}
#endif

#endif
