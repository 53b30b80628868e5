/* Umbra: modified Harris-Priester atmosphere (Montenbruck & Gill 2000, sec. 3.5.2).
 *
 * Density from the table of minimum (antapex) and maximum (apex of the diurnal
 * bulge) densities at 50 altitudes from 100 to 1000 km for mean solar activity
 * (M&G table 3.8, embedded from data/atmosphere/harris_priester_table.csv):
 *
 *   rho_m(h) = rho_m(h_i) exp((h_i - h) / H_m),  H_m = (h_i - h_i+1) / ln(rho_m(h_i+1) / rho_m(h_i))
 *   rho(h)   = rho_min(h) + (rho_max(h) - rho_min(h)) cos^n(psi / 2)         (M&G eq. 3.100-3.104)
 *
 * (same for rho_max), with psi the angle between the satellite position and the
 * bulge apex: the Sun direction turned by a lag of 30 deg in right ascension,
 * cos^n(psi/2) = ((1 + e_r . e_b) / 2)^(n/2).  h is the geodetic height above the
 * WGS84 ellipsoid (ERFA eraGc2gd).  Pure function: thread-safe, no allocation.
 */
#ifndef UMBRA_HARRIS_PRIESTER_H
#define UMBRA_HARRIS_PRIESTER_H

#include "umbra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define UMB_HP_H_MIN_KM 100.0
#define UMB_HP_H_MAX_KM 1000.0
#define UMB_HP_LAG_RAD 0.523599   /* 30 deg lag of the bulge apex in right ascension (M&G) */

/* Flags of umb_harris_priester_density(). */
enum {
	UMB_HP_ABOVE_TABLE = 1,   /* h > 1000 km: density 0, as in M&G */
};

/* Harris-Priester density at a satellite position.
 * r_sun_m: Sun position (m), true-of-date equatorial (M&G; any equatorial
 *          geocentric frame of the date, the result depends on its right ascension).
 * r_sat_m: satellite position (m), same frame.
 * n:       cosine exponent, 2 (low inclination) .. 6 (polar orbits) (M&G).
 * rho_kg_m3: density (kg/m^3).  flags: optional (may be NULL), UMB_HP_* bits.
 * Returns UMB_ERR_INVALID for non-finite input, a zero Sun vector or n outside
 * 2..6; UMB_ERR_RANGE below 100 km (no table).  Outputs untouched on failure. */
enum umb_status umb_harris_priester_density(const double r_sun_m[3], const double r_sat_m[3],
					    int n, double *rho_kg_m3, int *flags,
					    struct umb_err *err);

#ifdef __cplusplus
}
#endif

#endif
