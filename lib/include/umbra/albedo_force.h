/* Umbra: the multi-directional albedo (and Earth infrared) force through
 * the SRP table, with its sources summed per table cell or grouped into
 * direction clusters (lib/rt/albedo_force.c, docs/physics.md "Albedo
 * force").
 *
 * Every albedo source k (umbra/albedo.h) pushes with E_k / c from its
 * direction u_k, so the force is F = sum_k (E_k / c) F_n(u_k), one table
 * lookup per source (the "full sum").
 *
 * Bilinear lookups on a whole table with uniform axes closing the azimuth
 * circle and both pole rows: the exact bins (lib/rt/albedo_bins.c).  Inside
 * a table cell F_n is bilinear, so the sources in it add up exactly to one
 * blend of the cell's four nodes with the sums of E times the four
 * bilinear weights; the sources are the full sum's own (the per-cell sum
 * by the flat pass, umb_albedo_irradiance_flat), so bound_N holds only the
 * bins' angle error (polynomial atan2) and rounding, ~1e-5 of |F|.
 *
 * Otherwise (bicubic): the sources are binned into cells
 * of a polar grid about nadir of angular size cluster_rad; a cluster with
 * irradiance E_c = sum E_k and S_c = sum E_k u_k is looked up once at u_c =
 * S_c / |S_c|.  About u_c the first-order term vanishes, and the error is
 * at most (H / 2c) sum_k E_k |u_k - u_c|^2 = (H / c) sum_c (E_c - |S_c|)
 * with H the second derivative of the table's force channels over a unit
 * angle (m^2/rad^2) about u_c: the largest of the table nodes within the
 * cluster's diagonal plus one table cell of u_c (second differences of the
 * nodes, an estimate for a bilinear table), from a cube map of the body
 * directions built by umb_albedo_force_new (the whole table's largest,
 * umb_albedo_table_curvature, made the bound some 25x the error).  The
 * sources of the walk are themselves merged cells: the directions each
 * hides add H spread / c (umbra/albedo.h umb_albedo_irradiance_ex), H
 * about it within UMB_ALBEDO_BLOCK_RAD; the cells the horizon or the
 * terminator crosses are single sources here (opts edge_cells), so no
 * merged edge piece adds its 2 F_max bound.
 * That bound (bound_N) is computed every call against the full cell sum;
 * the clusters are halved (at most UMB_ALBEDO_FORCE_REFINE times) until
 * their own part is within what the walk's part leaves of the tolerance
 * (and at least within half of it; where the walk's part alone is above
 * the tolerance, until it is a tenth of the walk's); a bound above the tolerance is
 * reported, not hidden.  No allocation after umb_albedo_force_new.
 */
#ifndef UMBRA_ALBEDO_FORCE_H
#define UMBRA_ALBEDO_FORCE_H

#include <stddef.h>

#include "umbra/albedo.h"
#include "umbra/status.h"
#include "umbra/table.h"

#ifdef __cplusplus
extern "C" {
#endif

#define UMB_ALBEDO_FORCE_REFINE 4
#define UMB_ALBEDO_FORCE_CLUSTER_RAD 0.25 /* first cluster size */

struct umb_albedo_force;

/* What one evaluation did. */
struct umb_albedo_force_report {
	double e_total_W_m2;  /* summed irradiance of the sources */
	size_t n_sources;     /* sources of the irradiance walk */
	size_t n_lookups;     /* table lookups (clusters, or sources for the full sum), or
			       * blends of occupied table cells (exact bins) */
	double cluster_rad;   /* cluster size used (0: full sum or exact bins) */
	double bound_N;       /* bound on |F - F_full| (N), 0 for the full sum; for the
			       * patches an error estimate (certified = 0) */
	size_t n_blocks;      /* nodes of several cells taken as one source (blocks), or
			       * rectangles of several cells (patches) */
	int certified;        /* 1: bound_N is a bound; 0: an estimate (patches) */
};

/* How a tolerance above 0 is met with bilinear lookups (bicubic: always
 * the direction clusters):
 *  - BINS (AUTO, the default): the exact bins over the full sum's own
 *    sources; certified, ~1e-6 of |F|; about 2x faster than the full sum.
 *  - BLOCKS: nodes of the map's quadtree as one source each where a
 *    certified bound of what that changes against their cells fits their
 *    share of the tolerance (lib/rt/albedo_blocks.c; report n_blocks, and
 *    their bounds in bound_N); the bound is far above the error, no block
 *    fits below ~1 x the force on the benchmark.
 *  - PATCHES: rectangles of cells as one source each, as large as an
 *    error estimate lets them be within the tolerance (lib/rt/albedo_patches.c):
 *    the cost follows the tolerance, not the map's resolution; bound_N is
 *    then that estimate (certified = 0), docs/physics.md "Albedo force"
 *    gives how it compared with the error.
 */
enum umb_albedo_scheme {
	UMB_ALBEDO_SCHEME_AUTO = 0,
	UMB_ALBEDO_SCHEME_BINS,
	UMB_ALBEDO_SCHEME_BLOCKS,
	UMB_ALBEDO_SCHEME_PATCHES,
};
/* UMB_ERR_NOMEM (the scheme unchanged): the patches' tables (~1.3 MB, made
 * here, so that the other schemes do not pay for them). */
enum umb_status umb_albedo_force_set_scheme(struct umb_albedo_force *w, enum umb_albedo_scheme scheme);

/* The patches' largest sizes (UMB_ALBEDO_SCHEME_PATCHES): seen from the
 * spacecraft (rad, at most and by default UMB_ALBEDO_PATCH_RAD_MAX), and on
 * the ground for one crossed by the horizon or the terminator (rad, default
 * UMB_ALBEDO_PATCH_EDGE_RAD); 0: the default.  Below these, the tolerance
 * sets the sizes. */
#define UMB_ALBEDO_PATCH_RAD_MAX 1.0
#define UMB_ALBEDO_PATCH_EDGE_RAD 0.3
void umb_albedo_force_set_patches(struct umb_albedo_force *w, double patch_rad, double edge_rad);

/* Workspace for the SRP table srp (kept, not copied; a whole table, not a
 * part), with the force channels Fx Fy Fz and torque channels Tx Ty Tz;
 * tol_N: the largest acceptable |F - F_full| (N); 0 or less: the full sum,
 * one lookup per source.  UMB_ERR_INVALID (channels missing, a part of a
 * table), UMB_ERR_NOMEM. */
enum umb_status umb_albedo_force_new(const struct umb_table *srp, double tol_N,
				     struct umb_albedo_force **out, struct umb_err *err);
void umb_albedo_force_free(struct umb_albedo_force *w);

/* Force and torque (about the table's reference point r_ref) of the light
 * of map at the spacecraft r_e (m, ECEF) with the Sun along sun_e (unit,
 * ECEF) of irradiance phi_W_m2; dcm_be: body from ECEF; opts: the
 * irradiance walk (NULL: defaults); interp: the table interpolation.  f_b
 * (N), t_ref_b (N m), report may be NULL.  Returns the table's error. */
enum umb_status umb_albedo_force_eval(struct umb_albedo_force *w, const struct umb_albedo_map *map,
				      const double r_e[3], const double sun_e[3], double phi_W_m2,
				      const double dcm_be[3][3], const struct umb_albedo_opts *opts,
				      enum umb_interp interp, double f_b[3], double t_ref_b[3],
				      struct umb_albedo_force_report *report);

/* The same in three steps, for sources of the caller's (Earth infrared):
 * begin at the spacecraft r_e (m, ECEF), give each source to
 * umb_albedo_force_source (an umb_albedo_source_fn with ctx = w), end. */
void umb_albedo_force_begin(struct umb_albedo_force *w, const double r_e[3]);
void umb_albedo_force_source(void *w, const double u_e[3], double e_W_m2);
enum umb_status umb_albedo_force_end(struct umb_albedo_force *w, const double dcm_be[3][3],
				     enum umb_interp interp, double f_b[3], double t_ref_b[3],
				     struct umb_albedo_force_report *report);

/* Largest second derivative over a unit angle of the force channels of t
 * (m^2/rad^2): from second differences of the nodes along azimuth (on the
 * sphere: times 1/cos^2 el) and elevation. */
double umb_albedo_table_curvature(const struct umb_table *t, const int f_ch[3]);

#ifdef __cplusplus
}
#endif

#endif
