/* Umbra: two-body orbits (elliptic): classical elements <-> Cartesian state,
 * Kepler's equation and Kepler propagation.
 *
 * Elements are in the frame of the state (normally GCRF): a (m), e, i, RAAN,
 * argument of periapsis, true anomaly (radians).  Degenerate geometries are
 * given fixed conventions so the mapping stays defined and round-trips:
 *  - circular (e < UMB_ORBIT_E_TINY): argp = 0, nu = argument of latitude
 *    (angle from the ascending node);
 *  - equatorial (sin i < UMB_ORBIT_I_TINY): raan = 0, argp = longitude of
 *    periapsis (from +x);
 *  - circular and equatorial: raan = argp = 0, nu = true longitude.
 * Propagation does not use the angles at all (f and g functions in the eccentric
 * anomaly difference), so it is exact for any elliptic state, circular and
 * equatorial included.
 * Pure functions: thread-safe, no allocation.
 */
#ifndef UMBRA_ORBIT_H
#define UMBRA_ORBIT_H

#include "umbra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Earth GM (EGM2008 / WGS84 value), m^3/s^2. */
#define UMB_GM_EARTH 3.986004418e14
#define UMB_ORBIT_E_TINY 1e-11
#define UMB_ORBIT_I_TINY 1e-11

struct umb_kep {
	double a_m;      /* semi-major axis (m), > 0 */
	double e;        /* eccentricity, 0 <= e < 1 */
	double i_rad;    /* inclination [0, pi] */
	double raan_rad; /* right ascension of the ascending node [0, 2pi) */
	double argp_rad; /* argument of periapsis [0, 2pi) */
	double nu_rad;   /* true anomaly [0, 2pi) */
};

/* Solve Kepler's equation M = E - e sin E for E (radians, same revolution as
 * M), 0 <= e < 1.  Newton-Raphson from Danby's starting guess, kept inside a
 * bracket by bisection, until the step is below 4 ulp (residual ~1e-15 rad up to
 * e = 0.999 in the tests).  UMB_ERR_RANGE for e outside [0, 1),
 * UMB_ERR_INVALID for non-finite input. */
enum umb_status umb_kepler_solve(double mean_anom_rad, double e, double *ecc_anom_rad,
				 struct umb_err *err);

/* True anomaly from eccentric anomaly and back (radians, e < 1). */
double umb_orbit_ecc_to_true(double ecc_anom_rad, double e);
double umb_orbit_true_to_ecc(double nu_rad, double e);

/* Elements -> state (m, m/s) for gravitational parameter mu (m^3/s^2).
 * UMB_ERR_RANGE (outputs untouched) for a <= 0, e outside [0, 1), non-finite. */
enum umb_status umb_orbit_kep_to_rv(double mu, const struct umb_kep *kep,
				    double r[3], double v[3], struct umb_err *err);

/* State (m, m/s) -> elements.  UMB_ERR_RANGE when the orbit is not elliptic
 * (e >= 1 or energy >= 0), UMB_ERR_INVALID for r = 0, r parallel to v or
 * non-finite input. */
enum umb_status umb_orbit_rv_to_kep(double mu, const double r[3], const double v[3],
				    struct umb_kep *kep, struct umb_err *err);

/* Two-body propagation of an elliptic state by dt_s (any sign, any length).
 * Outputs may alias inputs; untouched on failure (non-elliptic state). */
enum umb_status umb_orbit_propagate(double mu, const double r0[3], const double v0[3],
				    double dt_s, double r[3], double v[3], struct umb_err *err);

#ifdef __cplusplus
}
#endif

#endif
