/* Umbra: illumination and shadow masks of a mesh for a source direction.
 *
 * For a unit direction u towards the source (body frame), every facet is
 * back-facing (n.u <= 0), lit, or shadowed (front-facing and fully occluded
 * by other facets).  Each front-facing facet gets its lit fraction in [0,1]
 * and the centroid of its lit part.  The facet is sampled on cells about
 * `spacing_m` across (strips parallel to its longest edge, cut into cells of
 * equal area: the number of samples follows the area, whatever the shape);
 * a facet on which no shadow falls gets exactly 1 and its exact centroid.
 *
 * Each cell centroid stands for one occlusion ray towards the source.  The
 * default method (UMB_ILLUM_CULLED) decides most samples of the facets of
 * many cells without tracing: it projects the mesh along the direction and
 * proves, with a margin of 1e-5 of the model size plus twice the ray offset
 * (ten times Embree's float error), that a sample is outside every possible
 * occluder's shadow (lit) or well inside one (occluded); only the samples
 * within that margin of a shadow edge are traced, and small facets are
 * traced whole.  The result is bit-identical to tracing every sample
 * (UMB_ILLUM_REGULAR): same lit fractions, classes and centroids, so every
 * guarantee below holds for all methods:
 *  - exactly 1 and the exact facet centroid where no shadow falls;
 *  - partial fractions converge as spacing_m -> 0 (midpoint rule of the
 *    indicator function, first order in the spacing for a straight shadow
 *    edge in general position);
 *  - a shadow feature is missed only when it falls between sample points,
 *    i.e. when it covers no cell centroid: anything narrower than
 *    the spacing can be missed, as by the regular sampling at that spacing.
 * See docs/physics.md, "Illumination masks".
 *
 * Exact shadows (UMB_SHADOWS_EXACT, umb_illum_compute_exact) compute the lit
 * part of every facet as a polygon instead: the facet minus the projections
 * along u of the parts of the possible occluders above its plane, in double
 * precision (lib/prep/shadow_exact.c); lit fraction and lit centroid come
 * from the polygons, no sample and no ray.  See docs/physics.md, "Exact
 * shadows".
 */
#ifndef UMBRA_ILLUM_H
#define UMBRA_ILLUM_H

#include <stddef.h>
#include <stdint.h>

#include "umbra/scene.h"
#include "umbra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

enum umb_facet_class {
	UMB_FACET_BACK = 0,     /* n.u <= 0 */
	UMB_FACET_LIT = 1,      /* front-facing, lit fraction > 0 */
	UMB_FACET_SHADOWED = 2, /* front-facing, lit fraction == 0 */
};

/* "back", "lit", "shadowed" */
const char *umb_facet_class_str(enum umb_facet_class c);

struct umb_illum {
	size_t n_facets;
	double dir[3];           /* unit direction towards the source (body frame) */
	double spacing_m;        /* sampling spacing used */
	uint8_t *cls;            /* [n_facets] enum umb_facet_class */
	double *lit_fraction;    /* [n_facets] in [0,1]; 0 for back-facing */
	double *lit_centroid;    /* [3 n_facets] centroid of the lit part (m); facet centroid if unlit */
	size_t rays;             /* sample rays the mask stands for: one per sample point of
				  * every front-facing facet (what UMB_ILLUM_REGULAR traces) */
	size_t rays_traced;      /* of those, rays actually traced with Embree */
	size_t decided;          /* cells decided from nearby directions (adaptive tables; else 0) */
};

/* How umb_illum_compute_method decides the samples (results are identical). */
enum umb_illum_method {
	UMB_ILLUM_CULLED = 0,     /* projection culling on facets of many cells, trace the rest
				   * and the undecidable samples (default) */
	UMB_ILLUM_REGULAR = 1,    /* trace every sample */
	UMB_ILLUM_CULLED_ALL = 2, /* projection culling on every facet, however small (slower
				   * on most models; tests exercise the culling with it) */
};

/* How the lit part of a facet is found. */
enum umb_illum_shadows {
	UMB_SHADOWS_SAMPLED = 0, /* cells of about spacing_m, one ray each (default) */
	UMB_SHADOWS_EXACT = 1,   /* polygon clipping, no spacing (shadow_exact.c) */
};

/* Parse "sampled" | "exact".  Returns UMB_ERR_INVALID (naming the text and
 * the modes in err) otherwise, *out untouched. */
enum umb_status umb_illum_shadows_parse(const char *text, enum umb_illum_shadows *out,
					struct umb_err *err);
/* "sampled", "exact" */
const char *umb_illum_shadows_str(enum umb_illum_shadows s);

/* Default sampling spacing (m) for a scene: derived from the model size. */
double umb_illum_default_spacing(const struct umb_scene *scene);

/* Allocate the arrays of an illum for n facets. */
enum umb_status umb_illum_init(struct umb_illum *il, size_t n_facets, struct umb_err *err);
void umb_illum_finish(struct umb_illum *il);

/* Compute the mask for direction dir (need not be unit; must not be zero).
 * spacing_m <= 0 selects umb_illum_default_spacing().  Thread-safe for
 * distinct il.  Returns UMB_ERR_INVALID for a zero or non-finite dir, and
 * UMB_ERR_RANGE when spacing_m would need more than 1e10 rays; il is
 * untouched on error. */
enum umb_status umb_illum_compute(const struct umb_scene *scene, const double dir[3],
				  double spacing_m, struct umb_illum *il, struct umb_err *err);

/* umb_illum_compute with an explicit method (UMB_ILLUM_CULLED is what
 * umb_illum_compute uses).  Both give bit-identical masks; they differ only
 * in il->rays_traced and time.  UMB_ERR_INVALID for an unknown method. */
enum umb_status umb_illum_compute_method(const struct umb_scene *scene, const double dir[3],
					 double spacing_m, enum umb_illum_method method,
					 struct umb_illum *il, struct umb_err *err);

/* The mask for direction dir (need not be unit; not zero) with exact
 * shadows: lit fractions and lit centroids of the lit polygons (exact up to
 * the documented tolerances of shadow_exact.c: corners within 1e-12 of the
 * model size of a line are on it, pieces below 1e-13 of the facet's area are
 * dropped).  il->spacing_m, rays and rays_traced are 0.  Thread-safe for
 * distinct il.  UMB_ERR_INVALID for a zero or non-finite dir, UMB_ERR_NOMEM;
 * il is untouched on error. */
enum umb_status umb_illum_compute_exact(const struct umb_scene *scene, const double dir[3],
					struct umb_illum *il, struct umb_err *err);

/* umb_illum_compute (sampled, spacing_m) or umb_illum_compute_exact. */
enum umb_status umb_illum_compute_shadows(const struct umb_scene *scene, const double dir[3],
					  double spacing_m, enum umb_illum_shadows shadows,
					  struct umb_illum *il, struct umb_err *err);

/* umb_illum_compute_many with the given shadows mode. */
enum umb_status umb_illum_compute_many_shadows(const struct umb_scene *scene, size_t n_dirs,
					       const double (*dirs)[3], double spacing_m,
					       enum umb_illum_shadows shadows, struct umb_illum *il,
					       struct umb_err *err);

/* umb_illum_compute for n_dirs directions dirs[d] into il[d] (each already
 * umb_illum_init'ed for the mesh), in parallel with OpenMP when built in.
 * Every direction is checked before any work: a zero or non-finite one
 * returns UMB_ERR_INVALID naming its index, with every il untouched. */
enum umb_status umb_illum_compute_many(const struct umb_scene *scene, size_t n_dirs,
				       const double (*dirs)[3], double spacing_m,
				       struct umb_illum *il, struct umb_err *err);

/* The cells of facet f at spacing_m (> 0), as the masks sample it: cell gets
 * each cell's centroid p_b (body frame) and its share w of the facet's area
 * (the shares sum to 1), in the order the masks trace them.  Returns the
 * number of cells.  The multiple-reflection tracing of the tables uses it. */
size_t umb_illum_facet_cells(const struct umb_mesh *m, size_t f, double spacing_m,
			     void (*cell)(void *ctx, const double p_b[3], double w), void *ctx);

/* Per-direction summary (six-direction check). */
struct umb_illum_summary {
	double dir[3];
	size_t lit, shadowed, back;    /* facet counts */
	double lit_area_m2;            /* sum of lit_fraction * area */
	double shadowed_area_m2;       /* front-facing area not lit */
	double back_area_m2;
};
void umb_illum_summarize(const struct umb_illum *il, const struct umb_mesh *mesh,
			 struct umb_illum_summary *out);

/* The six directions +X, -X, +Y, -Y, +Z, -Z in that order. */
extern const double umb_six_dirs[6][3];

#ifdef __cplusplus
}
#endif

#endif
