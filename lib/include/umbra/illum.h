/* Umbra: illumination and shadow masks of a mesh for a source direction.
 *
 * For a unit direction u towards the source (body frame), every facet is
 * back-facing (n.u <= 0), lit, or shadowed (front-facing and fully occluded
 * by other facets).  Each front-facing facet gets its lit fraction in [0,1]
 * and the centroid of its lit part.  The facet is sampled on a regular
 * barycentric subdivision whose edge length is `spacing_m`; a facet on which
 * no shadow falls gets exactly 1 and its exact centroid.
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
	size_t rays;             /* rays cast for this mask */
};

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

/* umb_illum_compute for n_dirs directions dirs[d] into il[d] (each already
 * umb_illum_init'ed for the mesh), in parallel with OpenMP when built in.
 * Every direction is checked before any work: a zero or non-finite one
 * returns UMB_ERR_INVALID naming its index, with every il untouched. */
enum umb_status umb_illum_compute_many(const struct umb_scene *scene, size_t n_dirs,
				       const double (*dirs)[3], double spacing_m,
				       struct umb_illum *il, struct umb_err *err);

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
