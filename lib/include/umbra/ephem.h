/* Umbra: analytical Sun and Moon ephemerides (geocentric, geometric).
 *
 *  - Sun: J. Meeus, "Astronomical Algorithms" (2nd ed., 1998), chapter 25,
 *    the lower-accuracy solution (mean longitude, equation of the centre,
 *    Earth eccentricity); stated accuracy 0.01 deg.  No aberration, no
 *    nutation: the geometric position referred to the mean ecliptic and
 *    equinox of date, latitude 0.
 *  - Moon: Meeus chapter 47 (ELP-2000/82 truncated), the full tables 47.A
 *    (60 longitude/distance terms) and 47.B (60 latitude terms) with the
 *    Venus, Jupiter and flattening additive terms; stated accuracy about 10"
 *    in longitude, 4" in latitude.  Geometric, mean ecliptic and equinox of date.
 *  - Both are rotated from the mean ecliptic and equinox of date to GCRF with
 *    the IAU 2006 ecliptic matrix (eraEcm06: mean obliquity of date and the
 *    frame-bias/precession matrix).
 *
 * Time argument: TT as a two-part Julian date (TDB - TT < 2 ms is irrelevant
 * here).  Valid 1800-2200 (|T| <= 2 Julian centuries from J2000); outside that
 * UMB_ERR_RANGE, outputs untouched.  Positions in metres, GCRF (ICRF axes,
 * geocentric).  Pure functions: thread-safe, no allocation.
 */
#ifndef UMBRA_EPHEM_H
#define UMBRA_EPHEM_H

#include "umbra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* IAU 2012 astronomical unit (m). */
#define UMB_AU_M 149597870700.0
#define UMB_EPHEM_MAX_CENTURIES 2.0

/* Geometric ecliptic coordinates of the Sun, mean ecliptic and equinox of
 * date: longitude (rad, [0, 2pi)), latitude (rad, 0 for this theory) and
 * distance (m). */
enum umb_status umb_sun_ecliptic(double tt1, double tt2, double *lon_rad, double *lat_rad,
				 double *dist_m, struct umb_err *err);
/* Geocentric position of the Sun in GCRF (m). */
enum umb_status umb_sun_pos_gcrf(double tt1, double tt2, double r_i[3], struct umb_err *err);

/* Geometric ecliptic coordinates of the Moon (Meeus 47), mean ecliptic and
 * equinox of date: longitude (rad, [0, 2pi)), latitude (rad), distance (m,
 * centre to centre). */
enum umb_status umb_moon_ecliptic(double tt1, double tt2, double *lon_rad, double *lat_rad,
				  double *dist_m, struct umb_err *err);
/* Geocentric position of the Moon in GCRF (m). */
enum umb_status umb_moon_pos_gcrf(double tt1, double tt2, double r_i[3], struct umb_err *err);

#ifdef __cplusplus
}
#endif

#endif
