/* Illumination and shadow masks: lit fraction and lit centroid per facet.
 *
 * Sampling ("strips"): facet ABC, with BC its longest edge, is cut into m
 * strips parallel to BC, strip i between the lines u = i/m and (i+1)/m
 * (u = fraction of the way from A to BC, m = ceil(height / spacing)), and
 * strip i into n_i cells of equal area by lines through A
 * (n_i = ceil((i+1)/m |BC| / spacing)).  Every cell is at most about one
 * spacing across in both directions, whatever the facet's shape, so the
 * number of samples follows the facet's area (a sliver 8 m long and 5 cm
 * wide gets ~150 cells, not the ~50,000 a subdivision by its longest edge
 * would give).  One occlusion ray per cell centroid goes towards the
 * source; the lit fraction is the area-weighted count of unoccluded cells
 * and the lit centroid the area-weighted mean of their centroids: the
 * midpoint rule of the indicator function, converging at first order in the
 * spacing for a shadow edge in general position (tests/test-illum.c
 * measures it).  The counts are kept as exact integers per strip (lit cells
 * and the sum of 2j+1 over them), so the result does not depend on the order
 * in which rays come back.  UMB_ILLUM_CULLED (the default) decides most
 * rays without Embree, with the same outcome ray by ray: see "projection
 * culling" below.
 *
 * Cell geometry: with P(u, v) = A + u (B - A) + u v (C - B), cell (i, j) is
 * u in [i/m, (i+1)/m], v in [j/n_i, (j+1)/n_i]; its area is
 * area (2i+1) / (m^2 n_i) and its centroid P(U_i, (j + 1/2) / n_i) with
 * U_i = (2/3) (u1^3 - u0^3) / (u1^2 - u0^2).
 *
 * Self-hits: every ray starts eps (umb_scene_epsilon) off the facet along its
 * normal n.  With n.u > 0 the ray's height above the facet's plane is
 * eps + t n.u > 0 for all t >= 0, so neither the facet nor any coplanar
 * neighbour (shared edges included) can be hit, whatever the grazing angle,
 * as long as eps exceeds the float error of the coordinates (scene.c).
 * Sample points are cell centroids, never on an edge.
 */
#include "embree_internal.h"
#include "umbra/illum.h"
#include "umbra-config.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "umbra/vecmath.h"

#if UMBRA_HAVE_OPENMP
#include <omp.h>
#endif

const double umb_six_dirs[6][3] = {
	{ 1, 0, 0 }, { -1, 0, 0 }, { 0, 1, 0 }, { 0, -1, 0 }, { 0, 0, 1 }, { 0, 0, -1 },
};

/* Most strips per facet and cells per strip: 4096^2 = 16.8 million rays for
 * one facet.  A spacing finer than that allows is clamped. */
#define MAX_K 4096u
/* Most rays one mask may cast (~10 minutes of one core). */
#define MAX_RAYS 1e10

/* Default spacing as a fraction of the bounding-box diagonal.  A straight
 * shadow edge in the worst position (parallel to a row of sample centroids)
 * misplaces the shadowed area by at most ~1/2 spacing per unit length of the
 * edge.  For a plate of side b shadowing a plate of side a (the reference case
 * of the HPS paper's masks), the relative error of the lit fraction is then
 * <= 2 b s / (a^2 - b^2), which stays below 0.5 % for b = a/2 and a diagonal
 * of ~1.5 a when s <= diag / 400: see tests/test-illum.c, which measures it. */
#define DEFAULT_SPACING_PER_SIZE (1.0 / 400.0)

const char *umb_facet_class_str(enum umb_facet_class c)
{
	switch (c) {
	case UMB_FACET_BACK: return "back";
	case UMB_FACET_LIT: return "lit";
	case UMB_FACET_SHADOWED: return "shadowed";
	}
	return "?";
}

double umb_illum_default_spacing(const struct umb_scene *scene)
{
	return scene->size_m * DEFAULT_SPACING_PER_SIZE;
}

enum umb_status umb_illum_init(struct umb_illum *il, size_t n, struct umb_err *err)
{
	memset(il, 0, sizeof *il);
	il->cls = calloc(n ? n : 1, 1);
	il->lit_fraction = calloc(n ? n : 1, sizeof(double));
	il->lit_centroid = calloc(3 * (n ? n : 1), sizeof(double));
	if (!il->cls || !il->lit_fraction || !il->lit_centroid) {
		umb_illum_finish(il);
		return umb_err_set(err, UMB_ERR_NOMEM, "out of memory for the mask of %zu facets", n);
	}
	il->n_facets = n;
	return UMB_OK;
}

void umb_illum_finish(struct umb_illum *il)
{
	if (!il)
		return;
	free(il->cls);
	free(il->lit_fraction);
	free(il->lit_centroid);
	memset(il, 0, sizeof *il);
}


/* Cells of a facet: see the top of this file. */
struct layout {
	const double *a, *b, *c; /* A, B, C (BC the longest edge, orientation kept) */
	unsigned m;              /* strips */
	double cells_per_u;      /* |BC| / spacing: n_i = ceil((i+1)/m cells_per_u) */
};

static unsigned count_of(double x)
{
	double k = ceil(x);
	if (!(k >= 1.0))
		return 1;
	return k > MAX_K ? MAX_K : (unsigned)k;
}

static void layout_of(const struct umb_mesh *m, size_t f, double spacing_m, struct layout *lay)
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

static size_t facet_cells(const struct layout *lay)
{
	size_t n = 0;
	for (unsigned i = 0; i < lay->m; i++)
		n += strip_cells(lay, i);
	return n;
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
};

static void batch_flush(struct batch *b)
{
	if (b->pk.n == 0)
		return;
	umb_occ_packet_trace(b->scene, &b->pk, &b->ctx);
	for (int i = 0; i < b->pk.n; i++) {
		if (umb_occ_packet_hit(&b->pk, i))
			continue;
		b->ty->count[b->facet[i]] += 1.0;
		b->ty->lit[b->strip[i]] += 1;
		b->ty->odd[b->strip[i]] += 2 * (uint64_t)b->cell[i] + 1;
	}
	b->rays += (size_t)b->pk.n;
	umb_occ_packet_clear(&b->pk);
}

/* Ray origin (Embree's frame) of the cell centroid A + si e1 + ti e2, moved
 * by off_b off the facet. */
static inline void cell_origin(const struct umb_scene *scene, const double A[3],
			       const double e1[3], const double e2[3], double si, double ti,
			       const double off_b[3], float o_l[3])
{
	double o[3];
	for (int q = 0; q < 3; q++)
		o[q] = (A[q] + si * e1[q] + ti * e2[q]) + off_b[q];
	umb_scene_to_local(scene, o, o_l);
}

/* Queue the ray of cell j of strip s (global index) of facet f, from the
 * cell centroid A + si e1 + ti e2 moved by off_b. */
static inline void batch_add(struct batch *b, size_t f, size_t s, unsigned j, const double A[3],
			     const double e1[3], const double e2[3], double si, double ti,
			     const double off_b[3])
{
	float o_l[3];
	int lane;

	cell_origin(b->scene, A, e1, e2, si, ti, off_b, o_l);
	lane = umb_occ_packet_add(&b->pk, o_l, INFINITY);
	b->facet[lane] = (uint32_t)f;
	b->strip[lane] = s;
	b->cell[lane] = j;
	if (b->pk.n == UMB_PACKET)
		batch_flush(b);
}

/* Queue cells j0..j1 of strip i of facet f. */
static void queue_cells(struct batch *b, size_t f, const struct layout *lay, const double e1[3],
			const double e2[3], const double off[3], unsigned i, unsigned j0, unsigned j1)
{
	unsigned n = strip_cells(lay, i);
	double U = strip_u(i, lay->m);
	size_t s = b->ty->strip0[f] + i;
	for (unsigned j = j0; j <= j1; j++) {
		double si, ti;
		cell_st(U, n, j, &si, &ti);
		batch_add(b, f, s, j, lay->a, e1, e2, si, ti, off);
	}
}

/* Queue every cell of front-facing facet f. */
static void sample_facet(struct batch *b, size_t f, const struct layout *lay)
{
	const struct umb_mesh *m = b->scene->mesh;
	double e1[3], e2[3], off[3];
	umb_v3_sub(e1, lay->b, lay->a);
	umb_v3_sub(e2, lay->c, lay->a);
	umb_v3_scale(off, m->normals + 3 * f, b->scene->eps_m);
	for (unsigned i = 0; i < lay->m; i++)
		queue_cells(b, f, lay, e1, e2, off, i, 0, strip_cells(lay, i) - 1);
}

/* ---- projection culling (UMB_ILLUM_CULLED) -------------------------------
 *
 * The ray of a sample point o (already offset eps along the facet normal)
 * towards the source is o + t u, t >= 0.  Project everything along u onto
 * the plane spanned by ex, ey (perpendicular to u): the ray is a single
 * point q(o) there, and it meets a triangle g iff q(o) lies in g's projected
 * triangle and g's plane is crossed at t >= 0.  Embree decides the same
 * question in float: its vertices, the ray origin and direction carry
 * rounding errors below ~1e-6 of the model size (scene.c), so with a margin
 * delta (CULL_DELTA_PER_SIZE, 10x larger) a sample is
 *  - certainly lit when q(o) is more than delta outside the projection of
 *    every triangle that could be in front (or its crossing is at t < -delta),
 *  - certainly occluded when q(o) is more than delta inside the projection of
 *    one triangle whose crossing is at t > delta,
 * and only the samples in between (within delta of a shadow edge or of an
 * edge between two occluders, a fraction ~ delta / spacing of the samples
 * along those edges) are traced with Embree.  The decisions are the ones the
 * rays would take, so the integer tallies, and therefore the lit fractions
 * and the lit centroids, are bit-identical to the regular sampling
 * (tests/test-illum.c compares both on the NASA 42 models).  The samples of
 * a strip lie on one line, so every candidate's possible and certain
 * regions cut it in one run each: the work is per strip and candidate
 * (merging the runs of all candidates), not per sample.
 *
 * Candidate occluders of a facet f come from a uniform grid over the
 * projected bounding boxes of all facets (front- and back-facing: Embree does
 * not cull back faces), filtered by (1) bounding boxes overlapping within
 * delta, (2) some vertex of g ahead of f's rearmost vertex along u (minus
 * delta), and (3) some vertex of g strictly above f's plane: a ray leaves f
 * at height eps above its plane and climbs (n.u > 0), so a triangle with no
 * vertex above the plane can only be touched through rounding errors, which
 * eps exceeds by construction (the same argument that excludes self-hits,
 * see the top of this file).  A facet with no candidate left is exactly 1
 * without any sampling. */

/* Decision margin, as a fraction of the model diagonal, on top of twice the
 * ray offset eps (itself >= 2e-6 of the diagonal, scene.c). */
#define CULL_DELTA_PER_SIZE 1e-5
/* Which facets are culled: those of at least max(CULL_MIN_CELLS, facets /
 * CULL_FACETS_PER_CELL) cells; the others are traced whole, which is cheaper
 * than finding their candidates (a scan of every facet, ~1/25 ray per
 * facet, plus the constraints of each candidate).  Tuned on the NASA 42
 * models at the default spacing (1 thread, 10x20-degree grid): HST (7658
 * facets) runs as fast as tracing everything, Kepler 2.3x and the CubeSats
 * 4-40x faster than that (a 1U face of 50,000 cells is decided without a
 * ray). */
#define CULL_MIN_CELLS 300u
#define CULL_FACETS_PER_CELL 8u
/* Up to this many facets to cull in a direction, their candidates come from
 * scanning every facet; beyond, from a grid over the projection (building
 * it costs more than ~256 scans on HST). */
#define CULL_SCAN_MAX 256u
/* Grid cells per side: CULL_GRID_PER_ROOT sqrt(facets), at most CULL_MAX_GRID */
#define CULL_GRID_PER_ROOT 2.0
#define CULL_MAX_GRID 1024
/* Relative costs of deciding one strip against one candidate and of tracing
 * one ray (tuned with the thresholds above). */
#define CULL_ROW_COST 100.0
#define CULL_RAY_COST 70.0


/* What one candidate does to one strip of samples: it possibly occludes
 * cells p0..p1 and certainly occludes c0..c1 (empty when c0 > c1; always
 * inside p0..p1). */
struct riv {
	uint32_t strip;
	int32_t p0, p1, c0, c1;
};

/* a run of cells a..b of one strip */
struct seg {
	int32_t a, b;
};

/* An affine function w + ws s + wt t of f's barycentric parameters. */
struct lin {
	double w, ws, wt;
};

/* The constraints of one candidate occluder g on f's samples: g possibly
 * occludes a sample where every P[i] >= 0, certainly where every C[i] >= 0
 * (nc = 0: nowhere); only strips i0..i1 can be concerned. */
struct gcons {
	struct lin P[8], C[4];
	int np, nc;
	unsigned i0, i1;
};

struct cull {
	const struct umb_mesh *m;
	double u[3], ex[3], ey[3], delta, size;
	double h_skip;       /* eps / 4: occluders not above this height over f's plane are skipped */
	double *vq;          /* [3 n_vertices]: x, y, depth along u */
	double *box;         /* [4 n_facets]: projected xmin, xmax, ymin, ymax */
	double *dmax;        /* [n_facets]: largest depth of the facet's vertices */
	int gn;              /* grid cells per side */
	double g0[2], ginv[2];
	uint32_t *cell_start; /* [gn^2 + 1] */
	int (*span)[2];      /* [gn] cells x0..x1 of each grid row a triangle covers */
	double bin_pad, query_pad; /* how far outside a triangle its cells reach, binned / queried */
	uint32_t *cell_item;
	uint32_t *stamp;     /* [n_facets]: last facet (+1) that looked at it */
	uint32_t *cand;      /* [n_facets] candidates of the current facet */
	struct gcons *gc;    /* [n_facets] their constraints */
	size_t n_cand;
	struct riv *iv, *iv2; /* [iv_cap] strip runs of the current facet, by candidate / by strip */
	size_t iv_n, iv_cap;
	uint32_t *strip_start; /* [max strips + 1] */
	struct seg *sp, *sc; /* [n_facets] merged possible / certain runs of one strip */
};

static void cull_free(struct cull *c)
{
	free(c->vq);
	free(c->box);
	free(c->dmax);
	free(c->cell_start);
	free(c->span);
	free(c->cell_item);
	free(c->stamp);
	free(c->cand);
	free(c->gc);
	free(c->iv);
	free(c->iv2);
	free(c->strip_start);
	free(c->sp);
	free(c->sc);
}
static void cell_range(const struct cull *c, const double *bx, double pad, int r[4])
{
	double lo[2] = { bx[0] - pad, bx[2] - pad }, hi[2] = { bx[1] + pad, bx[3] + pad };
	for (int a = 0; a < 2; a++) {
		double l = floor((lo[a] - c->g0[a]) * c->ginv[a]);
		double h = floor((hi[a] - c->g0[a]) * c->ginv[a]);
		l = fmin(fmax(l, 0.0), c->gn - 1.0);
		h = fmin(fmax(h, 0.0), c->gn - 1.0);
		r[2 * a] = (int)l;
		r[2 * a + 1] = (int)h;
	}
}

/* The grid cells that projected facet f, grown by pad, may overlap: rows
 * *y0 .. *y0 + n - 1 (n returned), cells c->span[r][0..1] of row *y0 + r.
 * Exact per grid row (the x extent of the triangle's part inside the row's
 * band, both grown by pad), so a long diagonal sliver gets the cells along
 * it, not its bounding box. */
static int tri_spans(const struct cull *c, size_t f, double pad, int *y0)
{
	const uint32_t *t = c->m->indices + 3 * f;
	const double *q[3] = { c->vq + 3 * t[0], c->vq + 3 * t[1], c->vq + 3 * t[2] };
	const double *bx = c->box + 4 * f;
	int r[4], n = 0;
	cell_range(c, bx, pad, r);
	*y0 = r[2];
	if (c->ginv[0] == 0.0 || c->ginv[1] == 0.0) {
		for (int y = r[2]; y <= r[3]; y++, n++) {
			c->span[n][0] = r[0];
			c->span[n][1] = r[1];
		}
		return n;
	}
	double h = 1.0 / c->ginv[1];
	for (int y = r[2]; y <= r[3]; y++, n++) {
		double ylo = c->g0[1] + y * h - pad, yhi = c->g0[1] + (y + 1) * h + pad;
		double lo = INFINITY, hi = -INFINITY;
		for (int e = 0; e < 3; e++) {
			const double *a = q[e], *b = q[(e + 1) % 3];
			double t0 = 0.0, t1 = 1.0, dy = b[1] - a[1];
			if (dy != 0.0) {
				double ta = (ylo - a[1]) / dy, tb = (yhi - a[1]) / dy;
				if (ta > tb) {
					double x = ta;
					ta = tb;
					tb = x;
				}
				t0 = ta > t0 ? ta : t0;
				t1 = tb < t1 ? tb : t1;
				if (t0 > t1)
					continue;
			} else if (a[1] < ylo || a[1] > yhi) {
				continue;
			}
			double xa = a[0] + t0 * (b[0] - a[0]), xb = a[0] + t1 * (b[0] - a[0]);
			lo = fmin(lo, fmin(xa, xb));
			hi = fmax(hi, fmax(xa, xb));
		}
		if (!(lo <= hi)) { /* rounding at a band's edge: keep the box's cells */
			lo = bx[0];
			hi = bx[1];
		}
		double lo_b[4] = { lo, hi, 0.0, 0.0 };
		int rr[4];
		cell_range(c, lo_b, pad, rr);
		c->span[n][0] = rr[0] > r[0] ? rr[0] : r[0];
		c->span[n][1] = rr[1] < r[1] ? rr[1] : r[1];
	}
	return n;
}

/* Project the mesh along u and bin the facets; returns 0 when out of memory. */
static int cull_build(struct cull *c, const struct umb_scene *scene, const double u[3],
		      unsigned max_strips, int use_grid)
{
	const struct umb_mesh *m = scene->mesh;
	size_t nf = m->n_facets, nv = m->n_vertices;
	double a[3] = { 1, 0, 0 };

	memset(c, 0, sizeof *c);
	c->m = m;
	umb_v3_copy(c->u, u);
	if (fabs(u[0]) > 0.6)
		umb_v3_set(a, 0, 1, 0);
	umb_v3_cross(c->ex, a, u);
	umb_v3_normalize(c->ex, c->ex);
	umb_v3_cross(c->ey, u, c->ex);
	c->size = scene->size_m;
	c->delta = CULL_DELTA_PER_SIZE * scene->size_m + 2.0 * scene->eps_m;
	c->h_skip = 0.25 * scene->eps_m;
	/* binned triangles reach delta out (their possible region), queried ones
	 * 2 delta (their sample origins, as fb below), plus rounding */
	c->bin_pad = c->delta + 1e-9 * c->size;
	c->query_pad = 2.0 * c->delta + 1e-9 * c->size;
	c->vq = malloc(3 * (nv ? nv : 1) * sizeof(double));
	c->box = malloc(4 * (nf ? nf : 1) * sizeof(double));
	c->dmax = malloc((nf ? nf : 1) * sizeof(double));
	c->stamp = calloc(nf ? nf : 1, sizeof(uint32_t));
	c->cand = malloc((nf ? nf : 1) * sizeof(uint32_t));
	c->gc = malloc((nf ? nf : 1) * sizeof *c->gc);
	c->iv_cap = 4096;
	c->iv = malloc(c->iv_cap * sizeof *c->iv);
	c->iv2 = malloc(c->iv_cap * sizeof *c->iv2);
	c->strip_start = malloc(((size_t)max_strips + 1) * sizeof(uint32_t));
	c->sp = malloc((nf ? nf : 1) * sizeof *c->sp);
	c->sc = malloc((nf ? nf : 1) * sizeof *c->sc);
	if (!c->vq || !c->box || !c->dmax || !c->stamp || !c->cand || !c->gc ||
	    !c->iv || !c->iv2 || !c->strip_start || !c->sp || !c->sc)
		return 0;
	for (size_t v = 0; v < nv; v++) {
		const double *p = m->vertices + 3 * v;
		c->vq[3 * v + 0] = umb_v3_dot(p, c->ex);
		c->vq[3 * v + 1] = umb_v3_dot(p, c->ey);
		c->vq[3 * v + 2] = umb_v3_dot(p, u);
	}
	double glo[2] = { INFINITY, INFINITY }, ghi[2] = { -INFINITY, -INFINITY };
	for (size_t f = 0; f < nf; f++) {
		const uint32_t *t = m->indices + 3 * f;
		double *bx = c->box + 4 * f;
		bx[0] = bx[2] = INFINITY;
		bx[1] = bx[3] = c->dmax[f] = -INFINITY;
		for (int i = 0; i < 3; i++) {
			const double *q = c->vq + 3 * t[i];
			bx[0] = fmin(bx[0], q[0]);
			bx[1] = fmax(bx[1], q[0]);
			bx[2] = fmin(bx[2], q[1]);
			bx[3] = fmax(bx[3], q[1]);
			c->dmax[f] = fmax(c->dmax[f], q[2]);
		}
		glo[0] = fmin(glo[0], bx[0]);
		ghi[0] = fmax(ghi[0], bx[1]);
		glo[1] = fmin(glo[1], bx[2]);
		ghi[1] = fmax(ghi[1], bx[3]);
	}
	if (!use_grid)
		return 1; /* candidates by scanning every facet */
	double gn = ceil(CULL_GRID_PER_ROOT * sqrt((double)nf));
	c->gn = gn < 1 ? 1 : gn > CULL_MAX_GRID ? CULL_MAX_GRID : (int)gn;
	for (int i = 0; i < 2; i++) {
		double w = nf ? ghi[i] - glo[i] : 0.0;
		c->g0[i] = nf ? glo[i] : 0.0;
		c->ginv[i] = w > 0 ? c->gn / w : 0.0;
	}
	size_t ncell = (size_t)c->gn * (size_t)c->gn, nitems = 0;
	c->cell_start = calloc(ncell + 1, sizeof(uint32_t));
	c->span = malloc((size_t)c->gn * sizeof *c->span);
	if (!c->cell_start || !c->span)
		return 0;
	for (size_t f = 0; f < nf; f++) {
		int y0, n = tri_spans(c, f, c->bin_pad, &y0);
		for (int r = 0; r < n; r++) {
			size_t row = (size_t)(y0 + r) * c->gn;
			for (int x = c->span[r][0]; x <= c->span[r][1]; x++)
				c->cell_start[row + x + 1]++;
			nitems += (size_t)(c->span[r][1] - c->span[r][0] + 1);
		}
	}
	for (size_t i = 0; i < ncell; i++)
		c->cell_start[i + 1] += c->cell_start[i];
	c->cell_item = malloc((nitems ? nitems : 1) * sizeof(uint32_t));
	uint32_t *fill = malloc((ncell ? ncell : 1) * sizeof(uint32_t));
	if (!c->cell_item || !fill) {
		free(fill);
		return 0;
	}
	memcpy(fill, c->cell_start, ncell * sizeof(uint32_t));
	for (size_t f = 0; f < nf; f++) {
		int y0, n = tri_spans(c, f, c->bin_pad, &y0);
		for (int r = 0; r < n; r++) {
			size_t row = (size_t)(y0 + r) * c->gn;
			for (int x = c->span[r][0]; x <= c->span[r][1]; x++)
				c->cell_item[fill[row + x]++] = (uint32_t)f;
		}
	}
	free(fill);
	return 1;
}

/* Is facet g (not f) a possible occluder of front-facing facet f? */
static int cull_keep(const struct cull *c, size_t f, size_t g, const double fb[4], double fdmin)
{
	const struct umb_mesh *m = c->m;
	const double *gb = c->box + 4 * g, *n = m->normals + 3 * f;
	const double *va = m->vertices + 3 * m->indices[3 * f];
	if (gb[0] > fb[1] || gb[1] < fb[0] || gb[2] > fb[3] || gb[3] < fb[2])
		return 0;
	if (!(c->dmax[g] > fdmin - c->delta))
		return 0;
	for (int i = 0; i < 3; i++) {
		const double *v = m->vertices + 3 * m->indices[3 * g + i];
		double d[3];
		umb_v3_sub(d, v, va);
		if (umb_v3_dot(d, n) > c->h_skip)
			return 1;
	}
	return 0;
}

/* Candidates of facet f into c->cand; fb is f's projected box padded by delta. */
static void cull_candidates(struct cull *c, size_t f, const double fb[4], double fdmin)
{
	uint32_t mark = (uint32_t)f + 1;
	c->n_cand = 0;
	if (!c->cell_start) {
		for (size_t g = 0; g < c->m->n_facets; g++)
			if (g != f && cull_keep(c, f, g, fb, fdmin))
				c->cand[c->n_cand++] = (uint32_t)g;
		return;
	}
	c->stamp[f] = mark;
	int y0, n = tri_spans(c, f, c->query_pad, &y0);
	for (int y = 0; y < n; y++)
		for (int x = c->span[y][0]; x <= c->span[y][1]; x++) {
			size_t cell = (size_t)(y0 + y) * c->gn + x;
			for (uint32_t i = c->cell_start[cell]; i < c->cell_start[cell + 1]; i++) {
				uint32_t g = c->cell_item[i];
				if (c->stamp[g] != mark) {
					c->stamp[g] = mark;
					if (cull_keep(c, f, g, fb, fdmin))
						c->cand[c->n_cand++] = g;
				}
			}
		}
}

/* Build the constraints of candidate g for facet f (m strips, sample
 * origins A + s e1 + t e2).  Returns 0 when g's possible region misses f's
 * triangle, 2 when g's certain region covers it whole, 1 otherwise. */
static int cull_cons(const struct cull *c, size_t g, const double A[3], const double e1[3],
		     const double e2[3], unsigned m_strips, struct gcons *gc)
{
	const struct umb_mesh *m = c->m;
	const uint32_t *t = m->indices + 3 * g;
	const double *gq[3], *gv[3];
	const double dl = c->delta;
	struct lin X, Y;
	int np = 0, nc = 0;

	for (int i = 0; i < 3; i++) {
		gq[i] = c->vq + 3 * t[i];
		gv[i] = m->vertices + 3 * t[i];
	}
	/* projected position of the sample origin as a function of (s, t) */
	X.w = umb_v3_dot(A, c->ex);
	X.ws = umb_v3_dot(e1, c->ex);
	X.wt = umb_v3_dot(e2, c->ex);
	Y.w = umb_v3_dot(A, c->ey);
	Y.ws = umb_v3_dot(e1, c->ey);
	Y.wt = umb_v3_dot(e2, c->ey);
	const double *gb = c->box + 4 * g;
	gc->P[np++] = (struct lin){ X.w - (gb[0] - dl), X.ws, X.wt };
	gc->P[np++] = (struct lin){ (gb[1] + dl) - X.w, -X.ws, -X.wt };
	gc->P[np++] = (struct lin){ Y.w - (gb[2] - dl), Y.ws, Y.wt };
	gc->P[np++] = (struct lin){ (gb[3] + dl) - Y.w, -Y.ws, -Y.wt };

	double cr = (gq[1][0] - gq[0][0]) * (gq[2][1] - gq[0][1]) -
		    (gq[1][1] - gq[0][1]) * (gq[2][0] - gq[0][0]);
	int nondeg = fabs(cr) > 1e-14 * c->size * c->size;
	if (nondeg) {
		double sg = cr > 0 ? 1.0 : -1.0;
		for (int e = 0; e < 3; e++) {
			const double *pa = gq[e], *pb = gq[(e + 1) % 3];
			double dx = pb[0] - pa[0], dy = pb[1] - pa[1], len = sqrt(dx * dx + dy * dy);
			if (!(len > 0)) {
				nondeg = 0;
				break;
			}
			/* signed distance inside: sg (dx (y - ay) - dy (x - ax)) / len */
			double cx = -sg * dy / len, cy = sg * dx / len;
			struct lin d = { cx * (X.w - pa[0]) + cy * (Y.w - pa[1]), cx * X.ws + cy * Y.ws,
					 cx * X.wt + cy * Y.wt };
			gc->P[np++] = (struct lin){ d.w + dl, d.ws, d.wt };
			gc->C[nc++] = (struct lin){ d.w - dl, d.ws, d.wt };
		}
	}
	/* distance along u to g's plane: ((g0 - o).ng) / (u.ng) */
	/* the facet's unit normal (zero when degenerate); its sign cancels */
	const double *ng = m->normals + 3 * g;
	double un = umb_v3_dot(c->u, ng);
	if (fabs(un) > 1e-9) {
		double g0a[3];
		umb_v3_sub(g0a, gv[0], A);
		struct lin T = { umb_v3_dot(g0a, ng) / un, -umb_v3_dot(e1, ng) / un,
				 -umb_v3_dot(e2, ng) / un };
		gc->P[np++] = (struct lin){ T.w + dl, T.ws, T.wt };
		gc->C[nc++] = (struct lin){ T.w - dl, T.ws, T.wt };
	} else {
		nondeg = 0;
	}
	gc->np = np;
	gc->nc = nondeg ? nc : 0;

	/* the samples lie in the triangle (s, t) >= 0, s + t <= 1: an affine
	 * constraint negative at its three corners excludes them all */
	for (int i = 0; i < np; i++) {
		const struct lin *l = gc->P + i;
		if (l->w < 0 && l->w + l->ws < 0 && l->w + l->wt < 0)
			return 0;
	}
	int cover = gc->nc > 0;
	for (int i = 0; i < gc->nc && cover; i++) {
		const struct lin *l = gc->C + i;
		cover = l->w >= 0 && l->w + l->ws >= 0 && l->w + l->wt >= 0;
	}
	if (cover)
		return 2;

	/* strips that can be concerned: a strip's samples have s + t = U_i in
	 * [i/m, (i+1)/m]; the box padded by 2 delta maps to a parallelogram in
	 * (s, t), whose corners bound s + t */
	gc->i0 = 0;
	gc->i1 = m_strips - 1;
	double det = X.ws * Y.wt - X.wt * Y.ws;
	if (fabs(det) > 0) {
		double umin = INFINITY, umax = -INFINITY, pad = 2.0 * dl;
		const double cx[4] = { gb[0] - pad, gb[1] + pad, gb[0] - pad, gb[1] + pad };
		const double cy[4] = { gb[2] - pad, gb[2] - pad, gb[3] + pad, gb[3] + pad };
		for (int i = 0; i < 4; i++) {
			double dx = cx[i] - X.w, dy = cy[i] - Y.w;
			double uu = ((dx * Y.wt - X.wt * dy) + (X.ws * dy - Y.ws * dx)) / det;
			umin = uu < umin ? uu : umin;
			umax = uu > umax ? uu : umax;
		}
		double a0 = floor(umin * m_strips) - 1.0, a1 = ceil(umax * m_strips);
		if (isfinite(a0) && isfinite(a1)) {
			if (a1 < 0 || a0 > m_strips - 1.0)
				return 0;
			gc->i0 = a0 > 0 ? (unsigned)a0 : 0;
			gc->i1 = a1 < m_strips - 1.0 ? (unsigned)a1 : m_strips - 1;
		}
	}
	return 1;
}

/* Run [*j0, *j1] (empty when *j0 > *j1) of the cells of a strip (centroids
 * at s = U (1 - x_j), t = U x_j, x_j = (j + 1/2) / n, j in 0..n-1) on which
 * every one of the n_l constraints l holds. */
static void strip_interval(const struct lin *l, int n_l, double U, unsigned n, int *j0, int *j1)
{
	double lo = -INFINITY, hi = INFINITY, jmax = n - 1.0;
	*j0 = 1;
	*j1 = 0;
	for (int i = 0; i < n_l; i++) {
		/* w + ws s + wt t = al + be j */
		double be = (l[i].wt - l[i].ws) * U / n;
		double al = l[i].w + l[i].ws * U + 0.5 * be;
		if (be > 0) {
			double v = -al / be;
			lo = v > lo ? v : lo;
		} else if (be < 0) {
			double v = -al / be;
			hi = v < hi ? v : hi;
		} else if (!(al >= 0)) {
			return;
		}
	}
	/* clamp first (also NaN-safe), then integer ceil / floor */
	lo = lo > -1.0 ? lo : -1.0;
	lo = lo < jmax + 1.0 ? lo : jmax + 1.0;
	hi = hi < jmax + 1.0 ? hi : jmax + 1.0;
	hi = hi > -1.0 ? hi : -1.0;
	int n0 = (int)lo, n1 = (int)hi;
	n0 += n0 < lo;
	n1 -= n1 > hi;
	*j0 = n0 > 0 ? n0 : 0;
	*j1 = n1 < (int)jmax ? n1 : (int)jmax;
}

/* Append to c->iv the runs of the candidate of constraints gc on the strips
 * of a facet.  Returns 0 when out of memory. */
static int cull_runs(struct cull *c, const struct gcons *gc, const struct layout *lay)
{
	for (unsigned i = gc->i0; i <= gc->i1; i++) {
		unsigned n = strip_cells(lay, i);
		double U = strip_u(i, lay->m);
		int p0, p1, c0 = 1, c1 = 0;
		strip_interval(gc->P, gc->np, U, n, &p0, &p1);
		if (p0 > p1)
			continue;
		if (gc->nc) {
			strip_interval(gc->C, gc->nc, U, n, &c0, &c1);
			if (c0 <= c1) {
				/* C lies inside P; keep it so whatever the rounding */
				p0 = c0 < p0 ? c0 : p0;
				p1 = c1 > p1 ? c1 : p1;
			}
		}
		if (c->iv_n == c->iv_cap) {
			size_t cap = 2 * c->iv_cap;
			struct riv *n1 = realloc(c->iv, cap * sizeof *n1);
			if (!n1)
				return 0;
			c->iv = n1;
			struct riv *n2 = realloc(c->iv2, cap * sizeof *n2);
			if (!n2)
				return 0;
			c->iv2 = n2;
			c->iv_cap = cap;
		}
		c->iv[c->iv_n++] = (struct riv){ i, p0, p1, c0, c1 };
	}
	return 1;
}

/* Sort runs by start (few per strip: insertion sort) and merge the ones
 * that overlap or touch; returns the count left. */
static size_t seg_merge(struct seg *r, size_t n)
{
	size_t m = 0;
	for (size_t i = 1; i < n; i++) {
		struct seg x = r[i];
		size_t j = i;
		for (; j > 0 && r[j - 1].a > x.a; j--)
			r[j] = r[j - 1];
		r[j] = x;
	}
	for (size_t i = 0; i < n; i++) {
		if (m > 0 && r[i].a <= r[m - 1].b + 1) {
			if (r[i].b > r[m - 1].b)
				r[m - 1].b = r[i].b;
		} else {
			r[m++] = r[i];
		}
	}
	return m;
}

/* Cells a..b of strip s are lit. */
static inline void tally_lit(struct tally *ty, size_t f, size_t s, int a, int b)
{
	uint64_t n = (uint64_t)(b - a + 1);
	ty->count[f] += (double)n;
	ty->lit[s] += n;
	ty->odd[s] += (uint64_t)(b + 1) * (uint64_t)(b + 1) - (uint64_t)a * (uint64_t)a;
}

/* Sample front-facing facet f with projection culling: the cells no
 * candidate possibly occludes are lit, the ones a candidate certainly
 * occludes are not, and only the rest are traced (queued in b, tallied when
 * it is flushed).  Decided strip by strip from the merged runs of the
 * candidates, so the cost grows with strips x candidates, not with the
 * cells.  Returns 1 (and touches nothing) when tracing every cell of f is
 * expected to be cheaper. */
static int cull_facet(struct cull *c, struct batch *b, size_t f, const struct layout *lay)
{
	const struct umb_scene *scene = b->scene;
	const struct umb_mesh *m = c->m;
	struct tally *ty = b->ty;
	const uint32_t *t = m->indices + 3 * f;
	double e1[3], e2[3], off[3], A[3], fb[4], fdmin = INFINITY;
	double n_cells = (double)ty->cells[f];

	umb_v3_sub(e1, lay->b, lay->a);
	umb_v3_sub(e2, lay->c, lay->a);
	umb_v3_scale(off, m->normals + 3 * f, scene->eps_m);
	umb_v3_add(A, lay->a, off);
	/* the origins are within eps of the facet: pad its box by 2 delta */
	for (int i = 0; i < 4; i++)
		fb[i] = c->box[4 * f + i] + ((i & 1) ? 2.0 : -2.0) * c->delta;
	for (int i = 0; i < 3; i++)
		fdmin = fmin(fdmin, c->vq[3 * t[i] + 2]);
	cull_candidates(c, f, fb, fdmin);
	if (c->n_cand == 0) {
		ty->count[f] = n_cells;
		return 0;
	}
	/* keep the candidates that reach f's samples; one covering f whole
	 * shadows it whole.  Many candidates over a large part of f: deciding
	 * would cost more than tracing; trace every cell then (same rays as
	 * UMB_ILLUM_REGULAR), as soon as that is clear */
	size_t nk = 0;
	double strips = 0, budget = n_cells * CULL_RAY_COST / CULL_ROW_COST;
	for (size_t i = 0; i < c->n_cand; i++) {
		int r = cull_cons(c, c->cand[i], A, e1, e2, lay->m, c->gc + nk);
		if (r == 2)
			return 0; /* count[f] stays 0 */
		if (r == 1) {
			strips += c->gc[nk].i1 - c->gc[nk].i0 + 1.0;
			nk++;
			if (strips > budget)
				return 1;
		}
	}
	if (nk == 0) {
		ty->count[f] = n_cells;
		return 0;
	}
	c->iv_n = 0;
	for (size_t i = 0; i < nk; i++)
		if (!cull_runs(c, c->gc + i, lay))
			return 1; /* out of memory for the runs: trace them all */
	if (c->iv_n == 0) {
		ty->count[f] = n_cells;
		return 0;
	}
	/* runs by strip (counting sort) */
	size_t ns = lay->m;
	memset(c->strip_start, 0, (ns + 1) * sizeof(uint32_t));
	for (size_t i = 0; i < c->iv_n; i++)
		c->strip_start[c->iv[i].strip + 1]++;
	for (size_t i = 0; i < ns; i++)
		c->strip_start[i + 1] += c->strip_start[i];
	for (size_t i = 0; i < c->iv_n; i++)
		c->iv2[c->strip_start[c->iv[i].strip]++] = c->iv[i];
	for (size_t i = ns; i > 0; i--)
		c->strip_start[i] = c->strip_start[i - 1];
	c->strip_start[0] = 0;

	for (unsigned i = 0; i < lay->m; i++) {
		size_t s = ty->strip0[f] + i, np = 0, nc = 0, ic = 0;
		int jmax = (int)strip_cells(lay, i) - 1, cur = 0;
		for (uint32_t q = c->strip_start[i]; q < c->strip_start[i + 1]; q++) {
			const struct riv *v = c->iv2 + q;
			c->sp[np++] = (struct seg){ v->p0, v->p1 };
			if (v->c0 <= v->c1)
				c->sc[nc++] = (struct seg){ v->c0, v->c1 };
		}
		np = seg_merge(c->sp, np);
		nc = seg_merge(c->sc, nc);
		/* lit before and between the possible runs; inside them certain
		 * runs are occluded and the rest is traced */
		for (size_t ip = 0; ip <= np; ip++) {
			int a = ip < np ? c->sp[ip].a : jmax + 1;
			if (a > cur)
				tally_lit(ty, f, s, cur, a - 1);
			if (ip == np)
				break;
			int e = c->sp[ip].b, pos = a;
			while (pos <= e) {
				while (ic < nc && c->sc[ic].b < pos)
					ic++;
				if (ic < nc && c->sc[ic].a <= pos) {
					pos = (c->sc[ic].b < e ? c->sc[ic].b : e) + 1;
				} else {
					int z = ic < nc && c->sc[ic].a - 1 < e ? c->sc[ic].a - 1 : e;
					queue_cells(b, f, lay, e1, e2, off, i, (unsigned)pos, (unsigned)z);
					pos = z + 1;
				}
			}
			cur = e + 1;
		}
	}
	return 0;
}

size_t umb_illum_facet_cells(const struct umb_mesh *m, size_t f, double spacing_m,
			     void (*cell)(void *ctx, const double p_b[3], double w), void *ctx)
{
	struct layout lay;
	size_t n = 0;
	layout_of(m, f, spacing_m, &lay);
	double mm = (double)lay.m * lay.m, e1[3], e2[3];
	umb_v3_sub(e1, lay.b, lay.a);
	umb_v3_sub(e2, lay.c, lay.a);
	for (unsigned i = 0; i < lay.m; i++) {
		unsigned nc = strip_cells(&lay, i);
		double U = strip_u(i, lay.m), w = (2.0 * i + 1.0) / (mm * nc);
		for (unsigned j = 0; j < nc; j++) {
			double si, ti, p[3];
			cell_st(U, nc, j, &si, &ti);
			for (int q = 0; q < 3; q++)
				p[q] = lay.a[q] + si * e1[q] + ti * e2[q];
			cell(ctx, p, w);
			n++;
		}
	}
	return n;
}

size_t umb_illum_ray_origins(const struct umb_scene *scene, const double u[3], double spacing_m,
			     void (*add)(void *ctx, const float org_l[3]), void *ctx)
{
	const struct umb_mesh *m = scene->mesh;
	struct layout lay;
	size_t n = 0;
	if (!(spacing_m > 0.0) || !isfinite(spacing_m))
		spacing_m = umb_illum_default_spacing(scene);
	for (size_t f = 0; f < m->n_facets; f++) {
		double e1[3], e2[3], off[3];
		if (!(umb_v3_dot(m->normals + 3 * f, u) > 0.0))
			continue;
		layout_of(m, f, spacing_m, &lay);
		umb_v3_sub(e1, lay.b, lay.a);
		umb_v3_sub(e2, lay.c, lay.a);
		umb_v3_scale(off, m->normals + 3 * f, scene->eps_m);
		for (unsigned i = 0; i < lay.m; i++) {
			unsigned nc = strip_cells(&lay, i);
			double U = strip_u(i, lay.m);
			for (unsigned j = 0; j < nc; j++) {
				double si, ti;
				float o_l[3];
				cell_st(U, nc, j, &si, &ti);
				cell_origin(scene, lay.a, e1, e2, si, ti, off, o_l);
				if (add)
					add(ctx, o_l);
				n++;
			}
		}
	}
	return n;
}

enum umb_status umb_illum_compute(const struct umb_scene *scene, const double dir[3],
				  double spacing_m, struct umb_illum *il, struct umb_err *err)
{
	return umb_illum_compute_method(scene, dir, spacing_m, UMB_ILLUM_CULLED, il, err);
}

static void tally_free(struct tally *ty)
{
	free(ty->strip0);
	free(ty->cells);
	free(ty->lit);
	free(ty->odd);
}

/* Lit fraction and lit centroid of a partly lit facet from its tallies. */
static void facet_result(const struct tally *ty, size_t f, const struct layout *lay,
			 double *fraction, double centroid[3])
{
	double w_sum = 0.0, ss = 0.0, st = 0.0, mm = (double)lay->m * lay->m;
	for (unsigned i = 0; i < lay->m; i++) {
		size_t s = ty->strip0[f] + i;
		if (ty->lit[s] == 0)
			continue;
		unsigned n = strip_cells(lay, i);
		double w = (2.0 * i + 1.0) / (mm * n), U = strip_u(i, lay->m);
		double lit = (double)ty->lit[s], x_sum = (double)ty->odd[s] / (2.0 * n);
		w_sum += w * lit;
		ss += w * U * (lit - x_sum);
		st += w * U * x_sum;
	}
	*fraction = w_sum;
	for (int q = 0; q < 3; q++)
		centroid[q] = lay->a[q] + (ss / w_sum) * (lay->b[q] - lay->a[q]) +
			      (st / w_sum) * (lay->c[q] - lay->a[q]);
}

enum umb_status umb_illum_compute_method(const struct umb_scene *scene, const double dir[3],
					 double spacing_m, enum umb_illum_method method,
					 struct umb_illum *il, struct umb_err *err)
{
	const struct umb_mesh *m;
	double u[3];
	float u_f[3];
	struct batch *b;
	struct cull cu;
	struct tally ty = { 0 };
	struct layout lay;
	unsigned fp, mmax = 1;
	size_t nf, n_strips = 0, n_cull = 0;
	size_t min_cells;

	if (!scene || !il || !dir)
		return umb_err_set(err, UMB_ERR_INVALID, "illumination: NULL argument");
	if (method != UMB_ILLUM_CULLED && method != UMB_ILLUM_REGULAR &&
	    method != UMB_ILLUM_CULLED_ALL)
		return umb_err_set(err, UMB_ERR_INVALID, "illumination: unknown method %d", (int)method);
	m = scene->mesh;
	nf = m->n_facets;
	/* facets worth culling: see CULL_MIN_CELLS */
	min_cells = nf / CULL_FACETS_PER_CELL;
	min_cells = min_cells > CULL_MIN_CELLS ? min_cells : CULL_MIN_CELLS;
	if (method == UMB_ILLUM_CULLED_ALL)
		min_cells = 1;
	if (!isfinite(dir[0]) || !isfinite(dir[1]) || !isfinite(dir[2]) ||
	    !(umb_v3_normalize(u, dir) > 0.0))
		return umb_err_set(err, UMB_ERR_INVALID,
				   "illumination direction (%g, %g, %g) is zero or not finite", dir[0],
				   dir[1], dir[2]);
	if (il->n_facets != nf)
		return umb_err_set(err, UMB_ERR_INVALID,
				   "illumination mask holds %zu facets, the mesh has %zu", il->n_facets,
				   nf);
	if (!(spacing_m > 0.0) || !isfinite(spacing_m))
		spacing_m = umb_illum_default_spacing(scene);
	ty.strip0 = malloc((nf + 1) * sizeof(size_t));
	ty.cells = malloc((nf ? nf : 1) * sizeof(size_t));
	if (!ty.strip0 || !ty.cells) {
		tally_free(&ty);
		return umb_err_set(err, UMB_ERR_NOMEM, "out of memory for the mask of %zu facets", nf);
	}
	/* refuse a spacing that would take hours rather than start the work */
	double total = 0.0;
	for (size_t f = 0; f < nf; f++) {
		ty.strip0[f] = n_strips;
		ty.cells[f] = 0;
		if (umb_v3_dot(m->normals + 3 * f, u) > 0.0) {
			layout_of(m, f, spacing_m, &lay);
			ty.cells[f] = facet_cells(&lay);
			total += (double)ty.cells[f];
			n_cull += ty.cells[f] >= min_cells;
			n_strips += lay.m;
			mmax = lay.m > mmax ? lay.m : mmax;
		}
	}
	ty.strip0[nf] = n_strips;
	if (total > MAX_RAYS) {
		tally_free(&ty);
		return umb_err_set(err, UMB_ERR_RANGE,
				   "illumination spacing %g m would cast %.3g rays for one direction "
				   "(limit %.0e): use a larger spacing", spacing_m, total, MAX_RAYS);
	}
	ty.lit = calloc(n_strips ? n_strips : 1, sizeof(uint64_t));
	ty.odd = calloc(n_strips ? n_strips : 1, sizeof(uint64_t));
	/* batch holds a 64-byte aligned packet */
	b = aligned_alloc(64, (sizeof *b + 63) / 64 * 64);
	if (!b || !ty.lit || !ty.odd) {
		free(b);
		tally_free(&ty);
		return umb_err_set(err, UMB_ERR_NOMEM, "out of memory for the mask of %zu facets", nf);
	}
	memset(b, 0, sizeof *b);
	int culling = method != UMB_ILLUM_REGULAR && n_cull > 0;
	if (culling && !cull_build(&cu, scene, u, mmax, n_cull > CULL_SCAN_MAX)) {
		cull_free(&cu);
		free(b);
		tally_free(&ty);
		return umb_err_set(err, UMB_ERR_NOMEM, "out of memory for the projection of %zu facets",
				   nf);
	}

	for (int c = 0; c < 3; c++)
		u_f[c] = (float)u[c];
	umb_occ_packet_reset(&b->pk, u_f, INFINITY);
	rtcInitIntersectContext(&b->ctx);
	b->ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT; /* parallel rays from nearby points */
	b->scene = scene;
	b->ty = &ty;
	ty.count = il->lit_fraction;
	memset(il->lit_fraction, 0, nf * sizeof(double));

	fp = umb_fp_enter();
	for (size_t f = 0; f < nf; f++) {
		if (ty.cells[f] == 0) {
			il->cls[f] = UMB_FACET_BACK;
			continue;
		}
		il->cls[f] = UMB_FACET_LIT; /* provisional, settled below */
		layout_of(m, f, spacing_m, &lay);
		if (!culling || ty.cells[f] < min_cells ||
		    cull_facet(&cu, b, f, &lay))
			sample_facet(b, f, &lay);
	}
	batch_flush(b);
	umb_fp_leave(fp);
	if (culling)
		cull_free(&cu);

	for (size_t f = 0; f < nf; f++) {
		double *c = il->lit_centroid + 3 * f;
		const double *c0 = m->centroids + 3 * f;
		double lit = il->lit_fraction[f];
		if (il->cls[f] == UMB_FACET_BACK) {
			il->lit_fraction[f] = 0.0;
			umb_v3_copy(c, c0);
		} else if (lit == (double)ty.cells[f]) {
			/* no shadow falls on the facet: exactly 1 and its exact centroid */
			il->lit_fraction[f] = 1.0;
			umb_v3_copy(c, c0);
		} else if (lit == 0.0) {
			il->cls[f] = UMB_FACET_SHADOWED;
			umb_v3_copy(c, c0);
		} else {
			layout_of(m, f, spacing_m, &lay);
			facet_result(&ty, f, &lay, &il->lit_fraction[f], c);
		}
	}
	umb_v3_copy(il->dir, u);
	il->spacing_m = spacing_m;
	il->rays = (size_t)total;
	il->rays_traced = b->rays;
	free(b);
	tally_free(&ty);
	return UMB_OK;
}

enum umb_status umb_illum_compute_many(const struct umb_scene *scene, size_t n_dirs,
				       const double (*dirs)[3], double spacing_m,
				       struct umb_illum *il, struct umb_err *err)
{
	enum umb_status st = UMB_OK;
	struct umb_err first = { 0 };

	for (size_t d = 0; d < n_dirs; d++)
		if (!isfinite(dirs[d][0]) || !isfinite(dirs[d][1]) || !isfinite(dirs[d][2]) ||
		    !(umb_v3_norm(dirs[d]) > 0.0))
			return umb_err_set(err, UMB_ERR_INVALID,
					   "illumination direction %zu (%g, %g, %g) is zero or not finite",
					   d, dirs[d][0], dirs[d][1], dirs[d][2]);
#if UMBRA_HAVE_OPENMP
#pragma omp parallel for schedule(dynamic, 1)
#endif
	for (long d = 0; d < (long)n_dirs; d++) {
		struct umb_err e = { 0 };
		enum umb_status s = umb_illum_compute(scene, dirs[d], spacing_m, &il[d], &e);
		if (s != UMB_OK) {
#if UMBRA_HAVE_OPENMP
#pragma omp critical(umb_illum_many)
#endif
			if (st == UMB_OK) {
				st = s;
				first = e;
			}
		}
	}
	if (st != UMB_OK && err)
		*err = first;
	return st;
}

void umb_illum_summarize(const struct umb_illum *il, const struct umb_mesh *m,
			 struct umb_illum_summary *out)
{
	memset(out, 0, sizeof *out);
	umb_v3_copy(out->dir, il->dir);
	for (size_t f = 0; f < il->n_facets && f < m->n_facets; f++) {
		double a = m->areas[f];
		switch (il->cls[f]) {
		case UMB_FACET_BACK:
			out->back++;
			out->back_area_m2 += a;
			break;
		case UMB_FACET_LIT:
			out->lit++;
			out->lit_area_m2 += il->lit_fraction[f] * a;
			out->shadowed_area_m2 += (1.0 - il->lit_fraction[f]) * a;
			break;
		case UMB_FACET_SHADOWED:
			out->shadowed++;
			out->shadowed_area_m2 += a;
			break;
		}
	}
}
