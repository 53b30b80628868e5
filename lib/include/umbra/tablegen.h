/* Umbra: generation of surface force/torque/area tables (lib/prep).
 *
 * For every direction u of a table's grid (body frame, towards the source:
 * the Sun for SRP, where the flow comes from for drag), the illumination of
 * the mesh is computed by ray casting (umb_illum_compute: per facet class,
 * lit fraction and lit centroid) and the element law of every facet is
 * summed, in facet order, at the centroid of its lit part:
 *
 *   srp:  HPS Eq. 1 (srp.h) with the facet's c_s, c_d on its lit area;
 *         optional specular multiple reflections (bounces > 0);
 *   drag: the facet's drag model (drag.h: Sentman, Schaaf-Chambre or the
 *         HPS form), normalised by q = 1/2 rho V^2; windward facets count
 *         their flow-exposed (lit) area, leeward facets count whole;
 *   area: projected area, total (no shadowing) and lit (the silhouette).
 *
 * Channels: srp, drag: Fx Fy Fz (m^2), Tx Ty Tz (m^3, about r_ref_m),
 * area_lit (m^2); area: area_total, area_lit (m^2).  docs/physics.md.
 *
 * Determinism: each direction is computed by one thread, with sums in fixed
 * facet order, so the payload does not depend on the number of threads or
 * on sharding.
 */
#ifndef UMBRA_TABLEGEN_H
#define UMBRA_TABLEGEN_H

#include <stddef.h>
#include <stdint.h>

#include "umbra/illum.h"
#include "umbra/material.h"
#include "umbra/mesh.h"
#include "umbra/scene.h"
#include "umbra/status.h"
#include "umbra/table.h"

#ifdef __cplusplus
extern "C" {
#endif

enum umb_tablegen_kind {
	UMB_TABLEGEN_SRP = 0,
	UMB_TABLEGEN_DRAG,
	UMB_TABLEGEN_AREA,
};

/* Progress callback: done of total directions finished.  Called from the
 * thread that called umb_tablegen_fill(), about every 0.1 s and once at
 * the end.  Return non-zero to cancel (umb_tablegen_fill then returns
 * UMB_ERR_CANCELLED). */
typedef int (*umb_tablegen_progress_fn)(void *user, size_t done, size_t total);

#define UMB_TABLEGEN_MAX_BOUNCES 16

struct umb_tablegen_options {
	enum umb_tablegen_kind kind;
	double spacing_m;      /* ray spacing on the facets (m); <= 0: umb_illum_default_spacing() */
	enum umb_illum_shadows shadows; /* sampled (default) or exact lit polygons (spacing_m
					 * then only sets the cells of the bounces) */
	int bounces;           /* srp: specular reflections traced (0..UMB_TABLEGEN_MAX_BOUNCES) */
	double r_ref_m[3];     /* torque reference point (m, body frame) */
	double speed_ratio;    /* drag: molecular speed ratio s (> 0) */
	double temp_ratio;     /* drag: T_wall / T_freestream for every facet (>= 0) */
	double freestream_temp_K; /* drag: > 0 uses each facet's wall_temperature_K / this instead */
	/* drag, optional extra axes (docs/table-format.md, "Extra axes"): with
	 * n_speed_ratios > 0 the table has the axis "speed_ratio" over these
	 * nodes (> 0, strictly increasing; speed_ratio is then not used); with
	 * n_temp_ratios > 0 the axis "temp_ratio" (>= 0, strictly increasing;
	 * not with freestream_temp_K), after the speed-ratio axis.  The arrays
	 * are not copied; umb_tablegen_add_axes() puts the axes on a table. */
	const double *speed_ratios;
	size_t n_speed_ratios;
	const double *temp_ratios;
	size_t n_temp_ratios;
	unsigned threads;      /* worker threads; 0: number of online processors */
	const uint8_t *facet_mask; /* [n_facets] or NULL (all): only facets with a non-zero
				    * entry carry loads and areas; the others still cast
				    * shadows and reflect (a part of a mesh, umbra/joint.h) */
	int no_lit_check;      /* non-zero: a whole table lit nowhere is not an error (the
				* caller checks, as umb_joint_table_fill does over all angles) */
	umb_tablegen_progress_fn progress; /* may be NULL */
	void *progress_user;
	/* Adaptive sampling across directions (sampled shadows only; docs/physics.md,
	 * lib/prep/tablegen_adaptive.c): with adaptive_tol > 0 the nodes of a coarse
	 * grid of about adaptive_coarse_deg are sampled in full, and a direction
	 * between them decides each sample cell on which every corner of its
	 * coarse cell agrees without a ray, tracing the rest and a lattice of guard
	 * cells adaptive_tol x the facet's longest edge apart, at most 3 cells
	 * apart on a facet the corners do not wholly agree on, none on a facet of
	 * fewer than 64 cells they do (a facet whose guard disagrees is sampled
	 * whole).
	 * adaptive_tol in (0, 1]; 0 (default): every direction sampled in full. */
	double adaptive_tol;
	double adaptive_coarse_deg; /* > 0; 0: UMB_TABLEGEN_ADAPTIVE_COARSE_DEG */
};

#define UMB_TABLEGEN_ADAPTIVE_COARSE_DEG 4.0

/* Defaults: srp, default spacing, no bounces, r_ref at the origin,
 * s = 7.5 and T_w/T = 0.3 (atomic oxygen at ~1000 K, 7.7 km/s, 300 K wall),
 * all processors, no progress. */
void umb_tablegen_options_default(struct umb_tablegen_options *o);

/* Parse "srp" | "drag" | "area".  Returns UMB_ERR_INVALID otherwise. */
enum umb_status umb_tablegen_kind_parse(const char *text, enum umb_tablegen_kind *kind);
const char *umb_tablegen_kind_str(enum umb_tablegen_kind kind);

/* Default torque reference point: the centre of volume when the mesh is
 * closed (every edge shared by exactly two facets with opposite windings)
 * and encloses a positive volume, else the origin.  r_ref_m: out (m, body
 * frame).  Returns 1 for the centre of volume, 0 for the origin. */
int umb_tablegen_default_ref(const struct umb_mesh *mesh, double r_ref_m[3]);

/* Channels of a kind: *out points to a static array of *n entries. */
void umb_tablegen_channels(enum umb_tablegen_kind kind, const struct umb_table_channel **out,
			   size_t *n);

/* Workspace of one thread for umb_tablegen_direction(). */
struct umb_tablegen_work;
enum umb_status umb_tablegen_work_new(const struct umb_scene *scene,
				      struct umb_tablegen_work **out, struct umb_err *err);
void umb_tablegen_work_free(struct umb_tablegen_work *w);

/* Channel values of one direction, computed directly.
 * scene: the mesh's scene; surf: [n_facets] surface of every facet
 * (umb_materials_assign); o: options (threads and progress ignored);
 * u_b: direction towards the source (body frame, need not be unit, not
 * zero); w: workspace (one per thread); values: [n channels of o->kind];
 * rays: out, rays cast (may be NULL); lit_area_m2: out, lit projected
 * area (may be NULL).  Returns the error of umb_illum_compute or
 * UMB_ERR_INVALID for bad options; outputs untouched on failure. */
enum umb_status umb_tablegen_direction(const struct umb_scene *scene,
				       const struct umb_surface *surf,
				       const struct umb_tablegen_options *o, const double u_b[3],
				       struct umb_tablegen_work *w, double *values, size_t *rays,
				       double *lit_area_m2, struct umb_err *err);

/* Put the extra axes of o (speed_ratio, temp_ratio; none for srp/area or
 * without the node arrays) on a new table t before umb_tablegen_fill().
 * Errors: UMB_ERR_INVALID naming the axis (non-positive speed ratio,
 * negative temperature ratio, not strictly increasing), UMB_ERR_NOMEM. */
enum umb_status umb_tablegen_add_axes(const struct umb_tablegen_options *o, struct umb_table *t,
				      struct umb_err *err);

/* Number of flow slices of o: the product of the extra axes' node counts
 * (1 without them). */
size_t umb_tablegen_n_slices(const struct umb_tablegen_options *o);

/* Like umb_tablegen_direction() for every flow slice at once: the
 * illumination is computed once and the panel laws summed for each (s,
 * T_w/T) of the extra axes.  values: [umb_tablegen_n_slices(o)][n channels],
 * slice k = i_s * n_temp_ratios + i_t as in the table. */
enum umb_status umb_tablegen_direction_x(const struct umb_scene *scene,
					 const struct umb_surface *surf,
					 const struct umb_tablegen_options *o, const double u_b[3],
					 struct umb_tablegen_work *w, double *values, size_t *rays,
					 double *lit_area_m2, struct umb_err *err);

struct umb_tablegen_stats {
	size_t directions;     /* directions computed */
	size_t rays;           /* sample rays (one per mask sample point, as regular sampling
				* casts them, + bounces): the work measure of a table */
	size_t rays_traced;    /* of them actually traced by Embree (the culled masks decide
				* most samples without a ray, see umbra/illum.h) */
	size_t coarse;         /* adaptive: coarse directions sampled in full (some outside a
				* part's range) */
	size_t facets_decided; /* adaptive: sample cells decided from the coarse corners without a
				* ray, summed over the directions */
};

/* Fill the payload of table t (directions [t->d0, t->d1), whole or part),
 * created with the channels of o->kind (and the extra axes of
 * umb_tablegen_add_axes, every slice), in o->threads threads, and set
 * t->r_ref_m, speed_ratio, temp_ratio and the provenance of every option
 * that affects the values (kind, spacing, bounces, reference point, flow).
 * Errors: UMB_ERR_INVALID (bad options, channels that do not match, or, for
 * a whole table, no facet lit in any direction: "no lit facets", e.g.
 * inward normals; a part is not checked, see umb_tablegen_any_lit),
 * UMB_ERR_CANCELLED, errors of umb_illum_compute.  The payload is
 * untouched on failure.  stats may be NULL. */
enum umb_status umb_tablegen_fill(const struct umb_scene *scene, const struct umb_surface *surf,
				  const struct umb_tablegen_options *o, struct umb_table *t,
				  struct umb_tablegen_stats *stats, struct umb_err *err);

/* Non-zero when the area_lit channel of the directions [t->d0, t->d1) of t
 * is positive somewhere (some facet is lit in some direction). */
int umb_tablegen_any_lit(const struct umb_table *t);

/* ---- interpolation error of a table (umbra table check) ------------------ */

#define UMB_TABLEGEN_CHECK_MAX_CHANNELS 16

struct umb_tablegen_check {
	size_t n_candidates;  /* cell centres and edge midpoints of the grid */
	size_t n_samples;     /* of them computed (an evenly spread subset) */
	size_t n_channels;
	double max_abs[UMB_TABLEGEN_CHECK_MAX_CHANNELS];  /* max |interp - direct| (channel unit) */
	double rms[UMB_TABLEGEN_CHECK_MAX_CHANNELS];      /* RMS of interp - direct */
	double scale[UMB_TABLEGEN_CHECK_MAX_CHANNELS];    /* over the nodes: max |F| (force
							     channels), max(max |T|, max |F| x half
							     the model size) (torques), max |value|
							     (others) */
	double worst_az_rad[UMB_TABLEGEN_CHECK_MAX_CHANNELS]; /* where max_abs occurs */
	double worst_el_rad[UMB_TABLEGEN_CHECK_MAX_CHANNELS];
	size_t rays;
};

/* Interpolation error of a whole, prepared table t generated from scene and
 * surf with options o (o->kind must match t): the channel values computed
 * directly at between-node directions (centres of the grid cells and
 * midpoints of their edges; when there are more than max_samples of them an
 * evenly spread subset of max_samples, 0 meaning all) are compared with
 * umb_table_interp(method); a table with extra axes is refused
 * (UMB_ERR_INVALID: use umb_tablegen_check_slices).  Runs in o->threads threads; o->progress is
 * called as in umb_tablegen_fill.  res: out.  Errors as
 * umb_tablegen_direction, UMB_ERR_INVALID for a part or a mismatched kind,
 * UMB_ERR_CANCELLED. */
enum umb_status umb_tablegen_check(const struct umb_scene *scene, const struct umb_surface *surf,
				   const struct umb_tablegen_options *o, const struct umb_table *t,
				   size_t max_samples, enum umb_interp method,
				   struct umb_tablegen_check *res, struct umb_err *err);

/* Interpolation error of slices k0 .. k0 + nk - 1 of a whole, prepared
 * table t with extra axes (or of a plain table: k0 = 0, nk = 1), each
 * slice checked as umb_tablegen_check checks a plain table (same
 * between-node directions, the interpolation at the slice's own extra-axis
 * node coordinates, the scales over the slice's nodes).  When o has flow
 * axes (speed_ratios / temp_ratios, drag) they must be t's extra axes and
 * one ray cast per direction gives every slice (k0 + nk <= t->n_slices);
 * without them o computes one slice (nk = 1) and the caller gives the scene
 * of slice k0 (e.g. the mesh posed at a joint angle node, with o->facet_mask
 * the loaded facets).  res: out [nk]; rays counts the whole run.  Errors as
 * umb_tablegen_check, UMB_ERR_INVALID for slices or axes that do not fit. */
enum umb_status umb_tablegen_check_slices(const struct umb_scene *scene,
					  const struct umb_surface *surf,
					  const struct umb_tablegen_options *o,
					  const struct umb_table *t, size_t k0, size_t nk,
					  size_t max_samples, enum umb_interp method,
					  struct umb_tablegen_check *res, struct umb_err *err);

#ifdef __cplusplus
}
#endif

#endif
