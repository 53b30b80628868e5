/* Umbra: normal-orientation check and fix (docs/orientation.md).
 *
 * Finds facets whose normal points into the body.  The mesh is cut into
 * patches: facets connected through manifold edges (edges with exactly two
 * facets, from umb_mesh_edges_build: vertex indices, which umb_mesh_load
 * has welded by position).  Within a patch the
 * winding is made consistent by a breadth-first walk (two facets sharing an
 * edge must traverse it in opposite directions), which splits the patch into
 * two classes; one of them is outward:
 *
 *  - closed patch (no boundary edge) with a clear enclosed volume: the class
 *    that makes the signed volume positive is outward;
 *  - open patch (plates, antennas, open shells, triangle soups) or a closed
 *    shell too thin to have a clear volume: a visibility vote from far away,
 *    over a Fibonacci sphere of directions d: from each facet (centroid), a
 *    ray towards d from the side of the facet that faces d; an unblocked ray
 *    means that side is seen from outside.  Front seen votes for the
 *    facet's class, back seen against it, weighted by area |n.d|.  When both
 *    sides are seen about equally (a single-sheet plate), the vote cannot
 *    tell and the area majority of the two classes decides.
 *
 * The facets of the losing class are the suspects, with a confidence in
 * [0,1] and the reason.
 */
#ifndef UMBRA_ORIENT_H
#define UMBRA_ORIENT_H

#include <stddef.h>
#include <stdint.h>

#include "umbra/mesh.h"
#include "umbra/scene.h"
#include "umbra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

enum umb_orient_reason {
	/* normal disagrees with the winding of its closed patch, whose outward
	 * side is given by the signed volume */
	UMB_ORIENT_CLOSED_WINDING = 0,
	/* the whole closed patch is inside out (negative volume) */
	UMB_ORIENT_CLOSED_INSIDE_OUT,
	/* normal disagrees with the winding of its open patch, whose outward
	 * side is given by the visibility vote */
	UMB_ORIENT_OPEN_WINDING,
	/* the whole open patch is seen from its back side from outside */
	UMB_ORIENT_OPEN_BACK_SEEN,
	/* the patch's two sides are seen alike (a single sheet): the facet
	 * disagrees with the winding of the larger part of the patch */
	UMB_ORIENT_SHEET_MINORITY,
};

/* Short text of a reason, for reports. */
const char *umb_orient_reason_str(enum umb_orient_reason r);

struct umb_orient_suspect {
	size_t facet;                  /* mesh facet index (orig_index for users) */
	double confidence;             /* in [0,1] */
	enum umb_orient_reason reason;
	size_t patch;                  /* index into umb_orient_report.patches */
};

struct umb_orient_patch {
	size_t n_facets;
	size_t first_facet;            /* lowest facet index in the patch */
	int closed;                    /* no boundary edge */
	double area_m2;
	double signed_volume_m3;       /* with the outward orientation chosen (closed patches) */
	double vote;                   /* visibility vote in [-1,1] for the chosen side (open) */
	size_t n_suspects;
};

struct umb_orient_options {
	size_t n_directions;           /* visibility directions (0: 96) */
	double min_confidence;         /* suspects below this are not reported (0: 0.5) */
};

struct umb_orient_report {
	size_t n_facets;
	size_t n_patches;
	struct umb_orient_patch *patches;
	uint32_t *facet_patch;         /* [n_facets] patch of each facet */
	size_t n_suspects;
	struct umb_orient_suspect *suspects; /* sorted by facet index */
	size_t open_edges;             /* edges with one facet (after welding) */
	size_t nonmanifold_edges;      /* edges with three or more facets */
	size_t conflict_edges;         /* manifold edges whose winding cannot be made
					  consistent (non-orientable patch) */
	size_t rays;                   /* visibility rays cast */
};

/* Check the orientation of every facet of the scene's mesh.
 * opts may be NULL (defaults).  out is filled (free with
 * umb_orient_report_finish); on error it is untouched.  Thread-safe. */
enum umb_status umb_orient_check(const struct umb_scene *scene,
				 const struct umb_orient_options *opts,
				 struct umb_orient_report *out, struct umb_err *err);

void umb_orient_report_finish(struct umb_orient_report *r);

/* Flip every suspect of the report in mesh (the mesh the report was made
 * of).  Returns the number of facets flipped.  The scene's geometry does not
 * depend on the winding, so a scene of the mesh stays valid. */
size_t umb_orient_fix_all(struct umb_mesh *mesh, const struct umb_orient_report *r);

/* Flip the facets list[0..n-1] (mesh facet indices).  Returns
 * UMB_ERR_RANGE naming the first index out of range, with nothing flipped. */
enum umb_status umb_orient_flip_list(struct umb_mesh *mesh, const size_t *list, size_t n,
				     struct umb_err *err);

#ifdef __cplusplus
}
#endif

#endif
