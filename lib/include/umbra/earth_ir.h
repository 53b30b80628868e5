/* Umbra: Earth infrared emission at the spacecraft (lib/rt/earth_ir.c,
 * docs/physics.md "Earth infrared").
 *
 * The Earth emits as a Lambertian surface with exitance e(lat) M, M =
 * phi / 4 (phi the solar irradiance: the absorbed sunlight re-emitted over
 * the whole sphere), e the "emissivity" of Knocke, Ries & Tapley (1988,
 * AIAA 88-4292): the zonal model
 *
 *     e = e0 + e1 cos(w (t - t0)) sin(lat) + e2 P2(sin lat),
 *     e0 = 0.68, e1 = -0.07, e2 = -0.18, w = 2 pi / 365.25 d,
 *     t0 = 1981-12-22 (JD 2444960.5), P2(x) = (3 x^2 - 1) / 2.
 *
 * (global mean e0: 0.68 x 1361 / 4 = 231 W/m^2, near the CERES outgoing
 * longwave 240 W/m^2).  The irradiance integral is the albedo one
 * (umbra/albedo.h) without the Sun factor; an emissivity map of any
 * resolution can be given instead of the zonal model (e.g. the D-SPOSE
 * monthly grids, umbra/albedo_dspose.h).  The force: the sources push
 * through an SRP table of the materials' infrared optical properties
 * (umbra tables --band ir, umb_surface_ir in umbra/material.h), given to the
 * simulator as umb_sim_sc.ir; without it through the solar SRP table
 * (placeholder).
 */
#ifndef UMBRA_EARTH_IR_H
#define UMBRA_EARTH_IR_H

#include "umbra/albedo.h"
#include "umbra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define UMB_EARTH_IR_E0 0.68
#define UMB_EARTH_IR_E1 (-0.07)
#define UMB_EARTH_IR_E2 (-0.18)
#define UMB_EARTH_IR_T0_JD 2444960.5

/* Knocke emissivity at geocentric latitude lat_rad and Julian date jd. */
double umb_earth_ir_knocke(double lat_rad, double jd);

/* The Knocke model as an emissivity map of n_lat x n_lon cells at jd (each
 * cell the band mean of the zonal law, exact for its sin and P2 terms). */
enum umb_status umb_earth_ir_knocke_map(size_t n_lat, size_t n_lon, double jd,
					struct umb_albedo_map **out, struct umb_err *err);

/* Irradiance from the Earth's emission at r_e (m, ECEF) for the solar
 * irradiance phi_W_m2 (exitance e phi/4): res as umb_albedo_irradiance,
 * src per source (may be NULL). */
void umb_earth_ir_irradiance(const struct umb_albedo_map *emissivity, const double r_e[3],
			     double phi_W_m2, umb_albedo_source_fn src, void *ctx,
			     struct umb_albedo_result *res);

#ifdef __cplusplus
}
#endif

#endif
