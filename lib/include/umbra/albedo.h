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
#include <stdint.h>

#include "umbra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Mean Earth radius used for the albedo sphere (m): IUGG R1 */
#define UMB_ALBEDO_R_EARTH_M 6371008.8

/* A node of the map's quadtree: a rectangle of cells with the moments of
 * the reflected light, so that a block far from the spacecraft and fully
 * lit is one source (lib/rt/albedo.c). */
struct umb_albedo_node {
	double w_m2;          /* sum of rho A over the cells (m^2) */
	double m_e[3];        /* sum of rho int e dA over the cells (m^2, ECEF unit vectors) */
	double m2_e[6];       /* sum of rho int e e^T dA: xx yy zz xy xz yz (m^2) */
	double c_e[3];        /* unit vector of the rectangle's centre */
	double cos_r, sin_r;  /* angular radius of the rectangle about c_e (bound) */
	double cos_rn, sin_rn; /* nested radius: holds the caps of every node below
				* (the per-cell walk's drop test) */
	double lat0, lat1, lon0, lon1; /* rad */
	int32_t child[2];     /* -1: a single cell */
	uint32_t cell;        /* index of the cell when a leaf */
	/* for the block scheme's remainder bound (lib/rt/albedo_blocks.c), n
	 * the unit normal and c = m_e / w_m2 the light centroid: */
	double s2_m2;         /* int rho |n - c|^2 dA = w (1 - |c|^2) (m^2) */
	double s3_m2;         /* bound of int rho |n - c|^3 dA: s2 max |n - c| over the nested cap */
	double s2_cells_m2, s3_cells_m2; /* the same summed over its cells, each about its own centroid */
	double sin_r_cells;   /* largest sin of its cells' cap radius */
};

#define UMB_ALBEDO_ROW_CELL 10

struct umb_albedo_map {
	size_t n_lat, n_lon;  /* latitude bands (south to north) x longitude bands (from -180 deg east) */
	double *refl;         /* [n_lat * n_lon] reflectivity fraction, row 0 = south */
	double *cell_e;       /* [3 n_lat n_lon] unit vector of each cell's centre (ECEF) */
	double *cell_area_m2; /* [n_lat] area of a cell of each band on the sphere */
	double global_mean;   /* area-weighted mean reflectivity */
	double refl_max;      /* largest reflectivity */
	struct umb_albedo_node *node; /* quadtree, node[0] = the whole sphere */
	size_t n_nodes;
	int32_t *leaf;        /* [n_lat * n_lon] the leaf node of each cell */
	double *row_rad;      /* [2 n_lat] least and largest cap radius (rad) of the
			       * cells of each band (the flat pass) */
	double *row_cell;     /* [UMB_ALBEDO_ROW_CELL n_lat] a cell of each band of
			       * reflectivity 1: area (m^2), |M1| / area, the centroid's
			       * cos and sin of latitude, the spread M2 - W c c^T (m^2)
			       * in its frame (centroid, north, east): cc, cn, nn, ee;
			       * the half-sizes (rad) of its soft piece (the flat pass) */
	double *col_cs;       /* [2 n_lon] cos and sin of each column's centre longitude */
	double *cut_row;      /* [10 n_lat] the south and north halves of each band: cos
			       * and sin of their mid-latitude, their widest parallel's
			       * cos, sin of their bounds (a cell cut in 2 x 2 pieces) */
	double *cut_col;      /* [4 n_lon] the west and east halves of each column: cos
			       * and sin of their mid-longitude */
	/* the patches (umbra/albedo_force.h UMB_ALBEDO_SCHEME_PATCHES): */
	double *patch_sat;    /* [(n_lat + 1) (n_lon + 1) UMB_ALBEDO_SAT_CH] summed-area
			       * tables of the cells' W, M1 (3), M2 (6) (m^2): entry (i, j)
			       * sums rows < i and columns < j */
	double *patch_lat_cs; /* [2 (2 n_lat + 1)] cos, sin of the latitudes of the
			       * half-rows -90 + t 90 / n_lat deg */
	double *patch_lon_cs; /* [2 (4 n_lon + 1)] cos, sin of the longitudes of the
			       * half-columns -180 + t 180 / n_lon deg */
	double *patch_hw_cs;  /* [2 (n_lon + 1)] cos, sin of k 180 / n_lon deg */
};
#define UMB_ALBEDO_SAT_CH 10

/* Read a grid: a CSV of n_lat rows (latitude bands from the South Pole
 * northwards, each 180/n_lat deg) of n_lon values (longitude bands from -180
 * deg eastwards, each 360/n_lon deg), no header, values in [0, 1.5]; or an
 * albedo map file (.ualb, umbra/albedo_map.h; recognised by its magic).
 * Errors (UMB_ERR_IO, UMB_ERR_PARSE, UMB_ERR_FORMAT) name the file, line
 * and column or offset; *out untouched on failure. */
enum umb_status umb_albedo_load(const char *path, struct umb_albedo_map **out,
				struct umb_err *err);

/* A uniform grid of n_lat x n_lon cells of reflectivity refl (tests, what-ifs). */
enum umb_status umb_albedo_uniform(size_t n_lat, size_t n_lon, double refl,
				   struct umb_albedo_map **out, struct umb_err *err);

/* A grid of the given values (n_lat n_lon, row 0 south, in [0, 1.5]). */
enum umb_status umb_albedo_from_values(size_t n_lat, size_t n_lon, const double *refl,
				       struct umb_albedo_map **out, struct umb_err *err);

void umb_albedo_free(struct umb_albedo_map *m);

/* rho int e e^T dA over a lat/lon rectangle of the sphere of radius
 * UMB_ALBEDO_R_EARTH_M (rad; out: xx yy zz xy xz yz, m^2). */
void umb_albedo_rect_m2(double lat0, double lat1, double lon0, double lon1, double rho,
			double m2[6]);

/* Called for each source: unit direction towards it u_e (ECEF, from the
 * spacecraft) and its irradiance E (W/m^2, on a surface facing it). */
typedef void (*umb_albedo_source_fn)(void *ctx, const double u_e[3], double e_W_m2);

/* How finely to integrate (umb_albedo_irradiance).  Zero-initialised
 * fields take the defaults, which meet the accuracy of docs/physics.md
 * "Earth albedo" (0.5 % from 300 km up on the 5-degree map). */
struct umb_albedo_opts {
	/* largest angular size (rad, seen from the spacecraft) of a block
	 * integrated as one piece (kernel at its light centroid); default
	 * UMB_ALBEDO_BLOCK_RAD */
	double block_rad;
	/* largest size (rad, on the Earth) of the pieces a cell crossed by the
	 * horizon or the terminator is cut into, as a fraction of the horizon
	 * radius; default UMB_ALBEDO_EDGE_FRACTION */
	double edge_fraction;
	/* 1: one source per map cell (never merge cells into blocks), the
	 * reference "full sum"; 0: blocks as above */
	int per_cell;
	/* 1: blocks that the horizon or the terminator crosses are never merged
	 * into one source (down to single cells, as per_cell), so edge_W_m2 is
	 * 0 (the albedo force's bound, umbra/albedo_force.h) */
	int edge_cells;
	/* 1: thermal emission (Earth infrared, umbra/earth_ir.h): no Sun factor,
	 * the map holds emissivities and phi_W_m2 is the exitance scale M, the
	 * element emitting e M (W/m^2) as a Lambertian surface */
	int emit;
};
#define UMB_ALBEDO_BLOCK_RAD 0.2
#define UMB_ALBEDO_EDGE_FRACTION 0.1

/* What umb_albedo_irradiance found. */
struct umb_albedo_result {
	double e_total_W_m2;  /* sum of the sources' irradiances */
	double e_nadir_W_m2;  /* on a plate facing the Earth's centre */
	double u_mean_e[3];   /* irradiance-weighted mean direction towards the sources
			       * (ECEF unit vector; zero when there is none) */
	double s_e[3];        /* sum of E u (W/m^2) */
	size_t n_sources;     /* sources reported */
	size_t n_evals;       /* kernel evaluations (cost) */
	double spread_W_m2;   /* sum over the sources merged from several cells of
			       * E (1 - u_piece.u) about their direction (W/m^2): the
			       * spread of directions a merged source hides, from its
			       * second moments (umbra/albedo_force.h bound) */
	double edge_W_m2;     /* sum of the upper bounds of the sources merged from
			       * several cells that the horizon or the terminator
			       * crosses (W/m^2): how far they may be from their cells'
			       * sum (umbra/albedo_force.h bound) */
};

/* The albedo irradiance at spacecraft position r_e (m, ECEF, above the
 * surface) with the Sun in the unit direction sun_e (ECEF, from the
 * Earth) and solar irradiance phi_W_m2 (at the Earth; 1361 at 1 au): the
 * Lambertian integral over the part of the map that is lit and in view,
 * with the cells crossed by the horizon or the terminator cut into pieces
 * and blocks of cells far away merged into one source.  opts may be NULL
 * (defaults), src may be NULL.  No allocation. */
void umb_albedo_irradiance(const struct umb_albedo_map *m, const double r_e[3],
			   const double sun_e[3], double phi_W_m2,
			   const struct umb_albedo_opts *opts, umb_albedo_source_fn src, void *ctx,
			   struct umb_albedo_result *res);

/* A source with what it hides (umb_albedo_irradiance_ex): besides u_e and
 * E, its part of spread_W_m2 and of edge_W_m2 (umb_albedo_result; 0 for a
 * source that is a single cell). */
typedef void (*umb_albedo_source_ex_fn)(void *ctx, const double u_e[3], double e_W_m2,
					double spread_W_m2, double edge_W_m2);

/* umb_albedo_irradiance with the source's spread and edge parts given to
 * src (for a bound per source, umbra/albedo_force.h). */
void umb_albedo_irradiance_ex(const struct umb_albedo_map *m, const double r_e[3],
			      const double sun_e[3], double phi_W_m2,
			      const struct umb_albedo_opts *opts, umb_albedo_source_ex_fn src,
			      void *ctx, struct umb_albedo_result *res);

/* The per-cell sum (umb_albedo_irradiance with per_cell = 1, whatever
 * opts->per_cell says) by a flat pass over the map's latitude bands
 * (lib/rt/albedo_flat.c): the cells that may be seen and lit are arcs of
 * longitude in closed form per band, no quadtree descent.  Every source
 * equals the walk's to the bit; they come in another order (band by band),
 * so the sums agree to rounding.  No allocation. */
void umb_albedo_irradiance_flat(const struct umb_albedo_map *m, const double r_e[3],
				const double sun_e[3], double phi_W_m2,
				const struct umb_albedo_opts *opts, umb_albedo_source_fn src, void *ctx,
				struct umb_albedo_result *res);

/* umb_albedo_irradiance with the default options; returns the number of
 * sources; *e_total_W_m2 and *e_nadir_W_m2 may be NULL. */
size_t umb_albedo_sources(const struct umb_albedo_map *m, const double r_e[3],
			  const double sun_e[3], double phi_W_m2, umb_albedo_source_fn src,
			  void *ctx, double *e_total_W_m2, double *e_nadir_W_m2);

#ifdef __cplusplus
}
#endif

#endif
