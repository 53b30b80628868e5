/* Umbra: Earth albedo, sunlight reflected by the Earth onto the spacecraft
 * (lib/rt, libm only).
 *
 * The Earth is a sphere of radius UMB_ALBEDO_R_EARTH_M cut into the cells of
 * a latitude/longitude grid of reflectivities (CERES albedo or TOMS
 * reflectivity fractions, docs/physics.md "Albedo").  Each cell reflects as
 * a Lambertian surface: with the Sun at elevation s above the cell's
 * horizon (cos t_sun = n.s_hat > 0) and the spacecraft at distance d and at
 * elevation e above it (cos t_sat = n.e_hat > 0), the cell of area A and
 * reflectivity rho gives at the spacecraft the irradiance (on a surface
 * facing the cell)
 *
 *     E = phi rho cos t_sun cos t_sat A / (pi d^2)          (W/m^2)
 *
 * with phi the solar irradiance.  The method is the one of Bhanderi's Earth
 * Albedo Toolbox and of the HPS simulator: the cells seen and lit are
 * independent collimated sources, each pushing on the spacecraft with the
 * pressure E / c from its direction, so a normalised SRP table gives the
 * albedo force as sum_k (E_k / c) F_n(u_k).  Not modelled: the Earth's
 * oblateness and terrain, the angular reflectance of clouds and oceans
 * (beyond the Lambertian law), Earth infrared emission.
 */
#ifndef UMBRA_ALBEDO_H
#define UMBRA_ALBEDO_H

#include <stddef.h>

#include "umbra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Mean Earth radius used for the albedo sphere (m): IUGG R1 */
#define UMB_ALBEDO_R_EARTH_M 6371008.8

struct umb_albedo_map {
	size_t n_lat, n_lon;  /* latitude bands (south to north) x longitude bands (from -180 deg east) */
	double *refl;         /* [n_lat * n_lon] reflectivity fraction, row 0 = south */
	double *cell_e;       /* [3 n_lat n_lon] unit vector of each cell's centre (ECEF) */
	double *cell_area_m2; /* [n_lat] area of a cell of each band on the sphere */
	double global_mean;   /* area-weighted mean reflectivity */
};

/* Read a grid: a CSV of n_lat rows (latitude bands from the South Pole
 * northwards, each 180/n_lat deg) of n_lon values (longitude bands from -180
 * deg eastwards, each 360/n_lon deg), no header, values in [0, 1.5].
 * Errors (UMB_ERR_IO, UMB_ERR_PARSE) name the file, line and column;
 * *out untouched on failure. */
enum umb_status umb_albedo_load(const char *path, struct umb_albedo_map **out,
				struct umb_err *err);

/* A uniform grid of n_lat x n_lon cells of reflectivity refl (tests, what-ifs). */
enum umb_status umb_albedo_uniform(size_t n_lat, size_t n_lon, double refl,
				   struct umb_albedo_map **out, struct umb_err *err);

void umb_albedo_free(struct umb_albedo_map *m);

/* Called for each cell that is lit and seen: unit direction towards the
 * cell u_e (ECEF, from the spacecraft) and its irradiance E (W/m^2). */
typedef void (*umb_albedo_source_fn)(void *ctx, const double u_e[3], double e_W_m2);

/* The albedo sources at spacecraft position r_e (m, ECEF, above the
 * surface) with the Sun in the unit direction sun_e (ECEF, from the Earth)
 * and solar irradiance phi_W_m2 (at the Earth; 1361 at 1 au).  src may be
 * NULL.  Returns the number of sources; *e_total_W_m2 (may be NULL) gets
 * the sum of their irradiances, and *e_nadir_W_m2 (may be NULL) the
 * irradiance on a plate facing the Earth's centre.  No allocation. */
size_t umb_albedo_sources(const struct umb_albedo_map *m, const double r_e[3],
			  const double sun_e[3], double phi_W_m2, umb_albedo_source_fn src,
			  void *ctx, double *e_total_W_m2, double *e_nadir_W_m2);

#ifdef __cplusplus
}
#endif

#endif
