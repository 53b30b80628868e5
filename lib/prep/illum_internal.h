/* Internal to lib/prep/illum.c and illum_cull.c: the cell layout of a
 * facet, the tallies of a mask, the ray batch, and the projection culling.
 * See the top of illum.c for the sampling and of illum_cull.c for the
 * culling. */
#ifndef UMBRA_ILLUM_INTERNAL_H
#define UMBRA_ILLUM_INTERNAL_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>

#include "embree_internal.h"
#include "umbra/illum.h"
#include "umbra/mesh.h"
#include "umbra/vecmath.h"

/* Most strips per facet and cells per strip: 4096^2 = 16.8 million rays for
 * one facet.  A spacing finer than that allows is clamped. */
#define MAX_K 4096u

/* Cells of a facet: see the top of illum.c. */
struct layout {
	const double *a, *b, *c; /* A, B, C (BC the longest edge, orientation kept) */
	unsigned m;              /* strips */
	double cells_per_u;      /* |BC| / spacing: n_i = ceil((i+1)/m cells_per_u) */
};

static inline unsigned count_of(double x)
{
	double k = ceil(x);
	if (!(k >= 1.0))
		return 1;
	return k > MAX_K ? MAX_K : (unsigned)k;
}

static inline void layout_of(const struct umb_mesh *m, size_t f, double spacing_m,
			     struct layout *lay)
{
	const uint32_t *t = m->indices + 3 * f;
	const double *v[3] = { m->vertices + 3 * t[0], m->vertices + 3 * t[1], m->vertices + 3 * t[2] };
	double l2[3];
	int o = 0;
	for (int i = 0; i < 3; i++) {
		double e[3];
		umb_v3_sub(e, v[(i + 2) % 3], v[(i + 1) % 3]);
		l2[i] = umb_v3_dot(e, e); /* edge opposite vertex i */
	}
	if (l2[1] > l2[o])
		o = 1;
	if (l2[2] > l2[o])
		o = 2;
	lay->a = v[o];
	lay->b = v[(o + 1) % 3];
	lay->c = v[(o + 2) % 3];
	double len = sqrt(l2[o]);
	double height = len > 0 ? 2.0 * m->areas[f] / len : 0.0;
	lay->m = count_of(height / spacing_m);
	lay->cells_per_u = len / spacing_m;
}

static inline unsigned strip_cells(const struct layout *lay, unsigned i)
{
	return count_of((i + 1.0) / lay->m * lay->cells_per_u);
}

/* U_i: the u of the centroids of strip i */
static inline double strip_u(unsigned i, unsigned m)
{
	double x = i;
	return (2.0 / 3.0) * (3.0 * x * x + 3.0 * x + 1.0) / ((2.0 * x + 1.0) * m);
}

/* Barycentric (s, t) of the centroid of cell j of a strip at u = U with n
 * cells: the point A + s (B - A) + t (C - A). */
static inline void cell_st(double U, unsigned n, unsigned j, double *s, double *t)
{
	double x = (j + 0.5) / n;
	*s = U * (1.0 - x);
	*t = U * x;
}

/* The lit cells of a mask while it is computed: per facet their number, per
 * strip their number and the sum of 2j+1 over them, exact integers whatever
 * the order rays come back in. */
struct tally {
	size_t *strip0;  /* [n_facets + 1] first strip of each facet (none when back-facing) */
	size_t *cells;   /* [n_facets] cells of each front-facing facet */
	uint64_t *lit;   /* [n_strips] */
	uint64_t *odd;   /* [n_strips] */
	double *count;   /* [n_facets] lit cells (il->lit_fraction until the end) */
	struct layout *lay; /* [n_facets] cells of each front-facing facet */
};

/* Rays in flight: the packet plus, per lane, the facet, strip and cell. */
struct batch {
	struct umb_occ_packet pk;
	uint32_t facet[UMB_PACKET], cell[UMB_PACKET];
	size_t strip[UMB_PACKET];
	struct RTCIntersectContext ctx;
	const struct umb_scene *scene;
	struct tally *ty;
	size_t rays;
	/* umb_illum_compute_prior: the lit bit of each traced cell (bits, with
	 * the first cell of each strip in cellbase), and guard lanes (guard[i]:
	 * 0 none, 1 predicted shadowed, 2 predicted lit) marking bad[f] when
	 * the ray disagrees; all NULL otherwise */
	uint64_t *bits;
	const size_t *cellbase;
	uint8_t *bad;
	uint8_t guard[UMB_PACKET];
	const struct umb_illum_plan *plan; /* umb_illum_compute_prior: the cells' origins */
	int record;                 /* prior and bits_lit: bits must end complete */
};

/* Queue cells j0..j1 of strip i of facet f (offset off off the facet,
 * e1 = B - A, e2 = C - A of lay) in b; b tallies them when it is flushed. */
void umb_illum_queue_cells(struct batch *b, size_t f, const struct layout *lay, const double e1[3],
			   const double e2[3], const double off[3], unsigned i, unsigned j0,
			   unsigned j1);

/* The direction-independent part of the masks of one mesh at one spacing,
 * built once per adaptive table (umb_illum_plan_new): cells are numbered
 * over the whole mesh, facet f's cells cell0[f] .. cell0[f+1]-1 strip by
 * strip, strips likewise (strip0, strip_k0), as many as umb_illum_compute
 * samples; the fan cells of umb_illum_compute, or on a facet where those
 * would be needles (compact[f]) compact cells (illum.c, top); the area,
 * centroid and ray origin of every cell (its centroid moved eps along the
 * normal, in Embree's frame: on fan cells the floats umb_illum_compute
 * traces from); and the two guard lattices of
 * umb_illum_compute_prior (every G-th strip and cell of a facet: on a
 * facet shadow edges cross G = min(guard_rel x its longest edge /
 * spacing, 7), on one taken whole G = guard_rel x its longest edge /
 * spacing and only from 64 cells on; ILLUM_GUARD_* in illum.c). */
struct umb_illum_plan {
	size_t nf, n_cells, n_strips;
	double spacing_m;
	size_t *cell0;            /* [nf + 1] */
	size_t *strip0;           /* [nf + 1] first strip of each facet */
	size_t *strip_k0;         /* [n_strips + 1] first cell of each strip */
	struct layout *lay;       /* [nf] */
	float *org_l;             /* [3 n_cells] */
	double *cell_area;        /* [n_cells] area of each cell (m^2) */
	double *cells_area;       /* [nf] sum of its cells' cell_area in cell order (m^2) */
	double (*pre)[4];         /* [n_cells + nf + 1]: pre[k + f], k = cell0[f] .. cell0[f+1]:
				   * the sums over its cells before k of the area and of
				   * area x (centroid - A) (m^2, m^3) */
	double (*cell_c)[3];      /* [n_cells] its centroid (body frame) */
	uint8_t *compact;         /* [nf] 1: compact cells, 0: the fan cells of umb_illum_compute */
	uint64_t *guard;          /* [(n_cells + 63) / 64] guard bit of every cell (shadow edges) */
	size_t *n_guard;          /* [nf] guard cells of each facet */
	uint64_t *guard_w;        /* the same for facets taken whole */
	size_t *n_guard_w;        /* [nf] */
};

/* The plan of scene's mesh at spacing_m (> 0) with guards guard_rel
 * (> 0) of a facet's longest edge apart.  UMB_ERR_NOMEM, UMB_ERR_INVALID,
 * or UMB_ERR_RANGE when the ray origins would take more than 2 GiB. */
enum umb_status umb_illum_plan_new(const struct umb_scene *scene, double spacing_m, double guard_rel,
				   struct umb_illum_plan **out, struct umb_err *err);
void umb_illum_plan_free(struct umb_illum_plan *p);

/* Cell outcomes of nearby directions for umb_illum_compute_prior
 * (adaptive tables, tablegen_adaptive.c), in the plan's cell numbering. */
struct umb_illum_prior {
	const uint64_t *lit[4];    /* lit bit of every cell at each corner direction (0 on a
				    * facet facing away there) */
	unsigned n;                /* corners (1..4) */
};

/* umb_illum_compute at the plan's spacing that (a) with bits_lit not NULL
 * also records, for every cell, whether its ray is unoccluded (cells of
 * back-facing facets 0; without a prior the whole mask then traced
 * regularly, the same mask); (b) with prior not NULL decides a
 * front-facing facet's cell without a ray where every corner agrees on
 * it, tracing the others and the plan's guard cells; a facet whose guard
 * disagrees with its prediction is sampled whole.  il->decided counts the
 * cells decided without a ray.  Both: bits_lit gets the outcome of every
 * cell of the decided mask (decided or traced), for the directions
 * between this one and its neighbours (tablegen_adaptive.c). */
enum umb_status umb_illum_compute_prior(const struct umb_scene *scene, const double dir[3],
					const struct umb_illum_plan *plan,
					const struct umb_illum_prior *prior, uint64_t *bits_lit,
					struct umb_illum *il, struct umb_err *err);

/* Which facets are culled: those of at least max(CULL_MIN_CELLS, facets /
 * CULL_FACETS_PER_CELL) cells; the others are traced whole, which is cheaper
 * than finding their candidates (a scan of every facet, ~1/25 ray per
 * facet, plus the constraints of each candidate).  Tuned on the NASA 42
 * models at the default spacing (bench-illum, 54 directions, 1 thread):
 * culled against regular 29x faster on the 1U CubeSat (facets of up to
 * 15,000 cells decided without a ray), ~4x on the 3U/6U, 2x on Kepler, and as
 * fast on ISS and HST (whose facets are small: tracing wins). */
#define CULL_MIN_CELLS 300u
#define CULL_FACETS_PER_CELL 2u
/* Up to this many facets to cull in a direction, their candidates come from
 * scanning every facet; beyond, from a grid over the projection (on HST,
 * with up to ~120 facets culled per direction, the scan was faster than the
 * grid: 6.4 s against 9.8 s for 612 directions). */
#define CULL_SCAN_MAX 256u
/* Projection culling for one direction (illum_cull.c). */
struct cull;

/* Project the mesh along unit u (max_strips: most strips of a facet to
 * cull; use_grid: bin the projection in a grid rather than scan every facet
 * for candidates, 2: a coarser grid for umb_cull_each_candidate).  NULL when out
 * of memory. */
struct cull *umb_cull_new(const struct umb_scene *scene, const double u[3], unsigned max_strips,
			  int use_grid);
void umb_cull_free(struct cull *c);

/* Decide the cells of front-facing facet f (layout lay) into b's tallies,
 * queueing in b only the ones that need a ray.  Returns 1 (and touches
 * nothing) when tracing every cell of f is expected to be cheaper. */
int umb_cull_facet(struct cull *c, struct batch *b, size_t f, const struct layout *lay);

/* Called for each possible occluder g of a facet with g's projected box
 * (as umb_cull_boxes, rounded outwards to float); nonzero stops the query. */
typedef int (*umb_cull_visit_fn)(void *ctx, uint32_t g, const float box[4]);

/* Visit the possible occluders of front-facing facet f (a superset:
 * projected boxes overlapping within the culling margin and some vertex
 * ahead along u; whether a vertex is above f's plane is left to visit), in
 * an order fixed by the mesh and u (grid cells, or facets when scanned), for
 * the exact shadows (shadow_exact.c).  Returns 1 when visit stopped it. */
int umb_cull_each_candidate(struct cull *c, size_t f, umb_cull_visit_fn visit, void *ctx);

/* The projection of c: unit ex, ey (perpendicular to u, ex x ey = u) and
 * the projected box of every facet along them (x min, x max, y min, y max;
 * [4 n_facets], valid while c lives). */
const double *umb_cull_boxes(const struct cull *c, double ex[3], double ey[3]);

#endif
