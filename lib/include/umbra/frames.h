/* Umbra: reference frames.
 *
 *  - GCRF (inertial, suffix _i) <-> ITRF (Earth-fixed, suffix _e): IAU 2006/2000A,
 *    CIO based, through ERFA: [ITRF] = W(xp, yp, s') R3(ERA) C(X, Y, s) [GCRF]
 *    (eraC2i06a, eraEra00, eraSp00, eraPom00).  UT1 comes from the struct
 *    umb_time (its dUT1), polar motion and length of day from struct umb_eop.
 *    Velocities include the Earth rotation: v_e = W (R C v_i - w x r_TIRS),
 *    w = [0, 0, OMEGA (1 - LOD/86400)].  Celestial-pole offsets dX, dY are
 *    not applied (< 1 mas today).
 *  - TEME (the frame of SGP4/TLE output, suffix _teme): Vallado et al. 2006,
 *    "Revisiting Spacetrack Report #3": [PEF] = R3(GMST82(UT1)) [TEME], then
 *    [ITRF] = W(xp, yp) [PEF]; TEME <-> GCRF goes through ITRF.
 *  - Geodetic latitude, longitude, height on WGS84 <-> ITRF (eraGd2gc/eraGc2gd).
 *  - Orbital frames (suffix _o), both built from an inertial state r_i, v_i:
 *      RTN : R = r/|r| (radial, outwards), N = (r x v)/|r x v| (orbit normal),
 *            T = N x R (transverse, along v for a circular orbit);
 *      LVLH: z = -r/|r| (nadir), y = -(r x v)/|r x v| (minus orbit normal),
 *            x = y x z (= T: along v for a circular orbit).
 *    dcm_oi has the three axes as its rows, so v_o = dcm_oi v_i.
 *
 * Matrices are double[3][3] row-major with the umbra/vecmath.h convention
 * (dcm_ei maps inertial coordinates to Earth-fixed ones: r_e = dcm_ei r_i).
 * Pure functions: thread-safe, no allocation, no globals.
 */
#ifndef UMBRA_FRAMES_H
#define UMBRA_FRAMES_H

#include "umbra/status.h"
#include "umbra/time.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Nominal mean angular velocity of the Earth (IERS Conventions 2010), rad/s. */
#define UMB_EARTH_OMEGA_RAD_S 7.292115146706979e-5
/* WGS84 ellipsoid. */
#define UMB_WGS84_A_M 6378137.0
#define UMB_WGS84_F (1.0 / 298.257223563)
/* One arcsecond in radians. */
#define UMB_ARCSEC_RAD (M_PI / 648000.0)

/* Earth orientation parameters other than dUT1 (which is in struct umb_time).
 * A zero-initialised struct means "no EOP". */
struct umb_eop {
	double xp_rad; /* polar motion x (radians) */
	double yp_rad; /* polar motion y (radians) */
	double lod_s;  /* excess length of day (s), only scales the rotation rate */
};

/* Celestial-to-intermediate matrix C (GCRF -> CIRS, IAU 2006/2000A: bias,
 * precession, nutation and CIO locator s).  This is the slow, expensive part
 * (about 30 us): a simulator may compute it every few minutes and call
 * umb_frames_dcm_ei_from_c2i() every step. */
void umb_frames_c2i(const struct umb_time *t, double rc2i[3][3]);

/* dcm_ei = W R3(ERA) rc2i for the epoch t (UT1 from t) and EOP (NULL = none). */
void umb_frames_dcm_ei_from_c2i(const double rc2i[3][3], const struct umb_time *t,
				const struct umb_eop *eop, double dcm_ei[3][3]);

/* GCRF -> ITRF rotation at t: r_e = dcm_ei r_i.  eop may be NULL. */
void umb_frames_dcm_ei(const struct umb_time *t, const struct umb_eop *eop,
		       double dcm_ei[3][3]);

/* Position (m) and velocity (m/s) from GCRF to ITRF at t; v_i and v_e may
 * both be NULL for a position only.  eop may be NULL.  Outputs may alias
 * inputs. */
void umb_frames_gcrf_to_itrf(const struct umb_time *t, const struct umb_eop *eop,
			     const double r_i[3], const double v_i[3],
			     double r_e[3], double v_e[3]);
/* Inverse of umb_frames_gcrf_to_itrf (ITRF m, m/s -> GCRF m, m/s). */
void umb_frames_itrf_to_gcrf(const struct umb_time *t, const struct umb_eop *eop,
			     const double r_e[3], const double v_e[3],
			     double r_i[3], double v_i[3]);

/* TEME -> ITRF (Vallado 2006): position m, velocity m/s (v may be NULL). */
void umb_frames_teme_to_itrf(const struct umb_time *t, const struct umb_eop *eop,
			     const double r_teme[3], const double v_teme[3],
			     double r_e[3], double v_e[3]);
void umb_frames_itrf_to_teme(const struct umb_time *t, const struct umb_eop *eop,
			     const double r_e[3], const double v_e[3],
			     double r_teme[3], double v_teme[3]);
/* TEME <-> GCRF through ITRF (m, m/s; v may be NULL). */
void umb_frames_teme_to_gcrf(const struct umb_time *t, const struct umb_eop *eop,
			     const double r_teme[3], const double v_teme[3],
			     double r_i[3], double v_i[3]);
void umb_frames_gcrf_to_teme(const struct umb_time *t, const struct umb_eop *eop,
			     const double r_i[3], const double v_i[3],
			     double r_teme[3], double v_teme[3]);

/* Geodetic (WGS84) -> ITRF.  lat_rad geodetic latitude (radians, north +ve,
 * |lat| <= pi/2), lon_rad east longitude (radians), h_m ellipsoidal height (m).
 * r_e untouched and UMB_ERR_RANGE on a latitude outside [-pi/2, pi/2] or a
 * non-finite input. */
enum umb_status umb_geodetic_to_ecef(double lat_rad, double lon_rad, double h_m,
				     double r_e[3], struct umb_err *err);
/* ITRF (m) -> geodetic WGS84 latitude (rad), east longitude (rad, -pi..pi),
 * height (m).  Fails (outputs untouched) on a non-finite input. */
enum umb_status umb_ecef_to_geodetic(const double r_e[3], double *lat_rad, double *lon_rad,
				     double *h_m, struct umb_err *err);

/* RTN axes as rows of dcm_oi from the inertial state (m, m/s).  Fails with
 * UMB_ERR_INVALID (dcm untouched) when r = 0 or r is parallel to v. */
enum umb_status umb_frames_dcm_rtn_i(const double r_i[3], const double v_i[3],
				     double dcm_oi[3][3], struct umb_err *err);
/* LVLH axes (x = y x z, y = -orbit normal, z = nadir) as rows of dcm_oi. */
enum umb_status umb_frames_dcm_lvlh_i(const double r_i[3], const double v_i[3],
				      double dcm_oi[3][3], struct umb_err *err);

#ifdef __cplusplus
}
#endif

#endif
