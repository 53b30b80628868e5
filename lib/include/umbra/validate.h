/* Umbra: mesh validation report and edge adjacency.
 *
 * The edge map is shared with the orientation repair (winding consistency
 * across shared edges): for each facet and each of its three edges, the facet
 * on the other side and whether that facet traverses the shared edge in the
 * opposite direction (consistent winding) or the same one (one of the two is
 * flipped).  Edges are undirected vertex pairs of the welded mesh.
 */
#ifndef UMBRA_VALIDATE_H
#define UMBRA_VALIDATE_H

#include <stddef.h>
#include <stdint.h>

#include "umbra/mesh.h"
#include "umbra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Edge adjacency of a mesh.  Edge e of facet k (e = 0, 1, 2) runs from corner e
 * to corner (e + 1) % 3, i.e. from indices[3k + e] to indices[3k + (e + 1) % 3]. */
struct umb_mesh_edges {
	size_t n_facets;
	int64_t *neighbour;      /* [3 n_facets] facet across edge e, or -1 (boundary or non-manifold) */
	uint8_t *opposite;       /* [3 n_facets] 1: the neighbour runs the edge the other way (consistent) */
	uint32_t *uses;          /* [3 n_facets] facets using this undirected edge (1 open, 2 manifold, >2 non-manifold) */
	size_t n_edges;          /* distinct undirected edges */
	size_t n_boundary;       /* edges used by one facet (open edges) */
	size_t n_nonmanifold;    /* edges used by more than two facets */
	size_t n_inconsistent;   /* two-facet edges both facets run the same way (a flipped facet) */
	size_t n_components;     /* connected components of facets through shared edges */
	uint32_t *component;     /* [n_facets] component index 0..n_components-1, numbered by first facet */
};

/* Build the edge map of mesh.  Returns UMB_OK and *out (free with
 * umb_mesh_edges_free), or UMB_ERR_NOMEM with *out untouched. */
enum umb_status umb_mesh_edges_build(const struct umb_mesh *mesh, struct umb_mesh_edges **out,
				     struct umb_err *err);

/* Free an edge map; accepts NULL. */
void umb_mesh_edges_free(struct umb_mesh_edges *edges);

/* Facet count and area of one material of the mesh. */
struct umb_material_stat {
	const char *name;        /* points into the mesh's material_names */
	size_t facets;
	double area_m2;
	int matched;             /* 1 if a materials group matched it (always 0 without one) */
};

/* The validation report (umbra info). */
struct umb_validation {
	size_t facets;
	size_t vertices;              /* welded vertices used by facets */
	double area_m2;               /* total surface area */
	double bbox_min_m[3], bbox_max_m[3];  /* axis-aligned bounding box (body frame) */
	double size_m;                /* bounding-box diagonal */
	double centroid_m[3];         /* area-weighted centroid of the surface */
	size_t open_edges;            /* boundary edges (used by one facet) */
	size_t nonmanifold_edges;     /* edges used by more than two facets */
	size_t inconsistent_edges;    /* manifold edges with inconsistent winding */
	int closed;                   /* no open and no non-manifold edges */
	size_t degenerate;            /* degenerate triangles dropped on load */
	size_t duplicate;             /* duplicate triangles dropped on load */
	size_t first_degenerate, first_duplicate; /* source triangle indices or SIZE_MAX */
	size_t nonfinite_vertices;    /* NaN/Inf vertices (0 after a successful load) */
	size_t components;            /* connected components through shared edges */
	size_t components_by_vertex;  /* connected components through shared vertices */
	int has_volume;               /* closed and consistently wound: volume is meaningful */
	double volume_m3;             /* enclosed volume (divergence theorem); NaN unless has_volume */
	double center_of_volume_m[3]; /* centre of the enclosed volume; NaN unless has_volume */
	size_t n_materials;
	struct umb_material_stat *materials;  /* [n_materials] in the mesh's material order */
	size_t unmatched_facets;      /* facets whose material no group matched (0 without a check) */
	int materials_checked;        /* 1 if a matched array was given */
};

/* Compute the report.  mesh: the mesh; stats: load statistics or NULL;
 * matched: [n_facets] from umb_materials_assign, or NULL if no materials
 * file is used.  Returns UMB_OK and fills out (release with
 * umb_validation_finish), or UMB_ERR_NOMEM with out untouched. */
enum umb_status umb_mesh_validate(const struct umb_mesh *mesh,
				  const struct umb_mesh_load_stats *stats, const uint8_t *matched,
				  struct umb_validation *out, struct umb_err *err);

/* Release the arrays of a report. */
void umb_validation_finish(struct umb_validation *v);

/* Non-zero if the report shows a problem: open, non-manifold or
 * inconsistently wound edges, dropped degenerate/duplicate facets, NaN
 * vertices, or facets no materials group matched. */
int umb_validation_has_problems(const struct umb_validation *v);

#ifdef __cplusplus
}
#endif

#endif
