/* Umbra: eclipses (Earth and optionally Moon shadow) and solar radiation
 * pressure at the spacecraft.
 *
 * Shadow model: the conical (umbra/penumbra) shadow of a spherical occulting
 * body, evaluated as the overlap of the apparent discs seen from the
 * spacecraft (Montenbruck & Gill, "Satellite Orbits", sec. 3.4.2):
 *   a = asin(R_sun / |r_sun - r|)      apparent radius of the Sun
 *   b = asin(R_body / |r_body - r|)    apparent radius of the occulting body
 *   c = angle between the two directions
 *   c >= a + b         none      (visible fraction 1)
 *   c <= b - a         total     (umbra, fraction 0)
 *   c <= a - b         annular   (antumbra, fraction 1 - b^2/a^2)
 *   otherwise          partial   (penumbra, fraction 1 - A / (pi a^2), A the
 *                                 circle-overlap area of the two discs)
 * The discs are treated as flat circles of uniform brightness (no limb
 * darkening); the Earth is a sphere of the WGS84 equatorial radius (the
 * oblateness moves the shadow boundary by up to ~21 km at the poles).
 *
 * Solar radiation pressure: P = P0 (1 AU / d)^2 * f with P0 = 1361 W/m^2 / c
 * (4.5398e-6 Pa), d the spacecraft-Sun distance (not the Earth-Sun one) and f
 * the visible fraction of the solar disc.  This fraction is the finite-disc
 * correction: a point Sun would switch the pressure on and off at the shadow
 * cone, the finite disc ramps it through the penumbra (and leaves 1 - b^2/a^2
 * in an annular eclipse).
 *
 * All positions geocentric, in one inertial frame (GCRF), metres.
 * Pure functions: thread-safe, no allocation.
 */
#ifndef UMBRA_ECLIPSE_H
#define UMBRA_ECLIPSE_H

#include "umbra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define UMB_SUN_RADIUS_M 6.957e8          /* IAU 2015 nominal solar radius */
#define UMB_EARTH_RADIUS_M 6378137.0      /* WGS84 equatorial radius */
#define UMB_MOON_RADIUS_M 1737400.0       /* IAU mean lunar radius */
#define UMB_SOLAR_IRRADIANCE_W_M2 1361.0  /* total solar irradiance at 1 AU */
#define UMB_SPEED_OF_LIGHT_M_S 299792458.0

enum umb_eclipse_type {
	UMB_ECLIPSE_NONE = 0,
	UMB_ECLIPSE_PARTIAL,
	UMB_ECLIPSE_ANNULAR,
	UMB_ECLIPSE_TOTAL,
};

/* "none", "partial", "annular", "total". */
const char *umb_eclipse_type_name(enum umb_eclipse_type type);

/* Visible fraction of the solar disc from r_sat when a sphere of radius
 * body_radius_m at r_body may hide it.  r_sat, r_sun, r_body: positions in one
 * frame (m).  Fails (outputs untouched) with UMB_ERR_RANGE when the spacecraft
 * is inside the body or the Sun, UMB_ERR_INVALID on non-finite input. */
enum umb_status umb_eclipse_occultation(const double r_sat[3], const double r_sun[3],
					const double r_body[3], double body_radius_m,
					double *visible_fraction, enum umb_eclipse_type *type,
					struct umb_err *err);

struct umb_eclipse {
	double lit_fraction;        /* visible fraction of the solar disc [0, 1] */
	enum umb_eclipse_type type; /* the deeper of the Earth and Moon cases */
	double srp_pressure_Pa;     /* P0 (1 AU/d)^2 lit_fraction (N/m^2) */
	double sun_dist_m;          /* spacecraft-Sun distance d (m) */
	double u_sun_i[3];          /* unit vector spacecraft -> Sun (inertial) */
	double earth_fraction;      /* visible fraction with the Earth alone */
	double moon_fraction;       /* visible fraction with the Moon alone (1 if not used) */
};

/* Eclipse by the Earth (at the origin) and, when r_moon_i is not NULL, the
 * Moon, and the solar pressure at the spacecraft.  r_sat_i, r_sun_i, r_moon_i
 * geocentric inertial positions (m).  The occulted areas of the two bodies
 * are added (their discs overlapping each other on the Sun at the same time
 * is not modelled; the fraction is clamped at 0).  out untouched on failure
 * (see umb_eclipse_occultation). */
enum umb_status umb_eclipse_eval(const double r_sat_i[3], const double r_sun_i[3],
				 const double r_moon_i[3], struct umb_eclipse *out,
				 struct umb_err *err);

/* Solar radiation pressure (Pa) at spacecraft-Sun distance sun_dist_m with
 * visible disc fraction lit_fraction: P0 (AU/d)^2 f. */
double umb_srp_pressure(double sun_dist_m, double lit_fraction);

#ifdef __cplusplus
}
#endif

#endif
