/* Projection culling (UMB_ILLUM_CULLED): deciding most sample rays of a
 * mask without tracing them.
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
 * Candidate occluders of a facet f are the facets (front- and back-facing:
 * Embree does not cull back faces) found by scanning them all or, when many
 * facets are culled, in the cells of a uniform grid over the projection that
 * f's projected triangle covers; they are filtered by (1) bounding boxes overlapping within
 * delta, (2) some vertex of g ahead of f's rearmost vertex along u (minus
 * delta), and (3) some vertex of g strictly above f's plane: a ray leaves f
 * at height eps above its plane and climbs (n.u > 0), so a triangle with no
 * vertex above the plane can only be touched through rounding errors, which
 * eps exceeds by construction (the same argument that excludes self-hits,
 * see the top of illum.c).  A facet with no candidate left is exactly 1
 * without any sampling.  The grid's cells hold their facets nearest first
 * (largest depth along u) with float boxes rounded outwards, so a query
 * stops in a cell at the first facet behind f and rejects by box on memory
 * read in order; the exact shadows (umb_cull_each_candidate) do test (3)
 * themselves, with the heights they need anyway, and stop the query as soon
 * as the facet is found shadowed whole. */
#include "illum_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Decision margin, as a fraction of the model diagonal, on top of twice the
 * ray offset eps (itself >= 2e-6 of the diagonal, scene.c). */
#define CULL_DELTA_PER_SIZE 1e-5
/* Grid cells per side: CULL_GRID_PER_ROOT sqrt(facets), at most CULL_MAX_GRID */
#define CULL_GRID_PER_ROOT 2.0
#define CULL_MAX_GRID 1024
/* ... for umb_cull_each_candidate (the exact shadows): coarser, as a query there
 * visits every cell of the facet's triangle and the binning is per
 * direction (HST, 24 directions: 1.92e9 instructions at 2, 1.85e9 at 0.7,
 * 1.84e9 at 1, 1.92e9 at 0.5, 2.31e9 at 4) */
#define CULL_EXACT_GRID_PER_ROOT 1.0
/* Relative costs of deciding one strip against one candidate and of tracing
 * one ray (tuned with the thresholds in illum_internal.h). */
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

/* A facet binned in a grid cell, with its projected box and largest depth
 * rounded outwards to float: a cheap first test on memory read in order,
 * which only rejects what cull_keep rejects. */
struct cell_item {
	float box[4], dmax;
	uint32_t g;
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
	struct cell_item *cell_item; /* [cell_start[gn^2]] the facets binned in each cell */
	uint32_t *stamp;     /* [n_facets]: last facet (+1) that looked at it */
	uint32_t *cand;      /* [n_facets] candidates of the current facet */
	struct gcons *gc;    /* [n_facets] their constraints */
	size_t n_cand;
	struct riv *iv, *iv2; /* [iv_cap] strip runs of the current facet, by candidate / by strip */
	size_t iv_n, iv_cap;
	uint32_t *strip_start; /* [max strips + 1] */
	struct seg *sp, *sc; /* [n_facets] merged possible / certain runs of one strip */
};

void umb_cull_free(struct cull *c)
{
	if (!c)
		return;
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
	free(c);
}
/* fmin / fmax of an accumulator and x (x NaN: acc), inlined */
static inline double acc_min(double acc, double x) { return x < acc ? x : acc; }
static inline double acc_max(double acc, double x) { return x > acc ? x : acc; }

/* x rounded to a float not above / not below it (the neighbour of a float
 * towards -inf / +inf by its bits, as nextafterf: the float after 0 is the
 * smallest subnormal of the sign wanted, an infinity steps to the largest
 * finite float) */
static inline float float_down(double x)
{
	float f = (float)x;
	if (!((double)f > x))
		return f;
	uint32_t b;
	memcpy(&b, &f, sizeof b);
	b = f > 0.0f ? b - 1 : f < 0.0f ? b + 1 : UINT32_C(0x80000001);
	memcpy(&f, &b, sizeof f);
	return f;
}

static inline float float_up(double x)
{
	float f = (float)x;
	if (!((double)f < x))
		return f;
	uint32_t b;
	memcpy(&b, &f, sizeof b);
	b = f > 0.0f ? b + 1 : f < 0.0f ? b - 1 : UINT32_C(0x00000001);
	memcpy(&f, &b, sizeof f);
	return f;
}

/* Grid cell of coordinate x along axis a, clamped to the grid (NaN: 0).
 * The clamp comes first, so truncation is floor. */
static inline int cell_of(const struct cull *c, int a, double x)
{
	double l = (x - c->g0[a]) * c->ginv[a], top = c->gn - 1.0;
	l = l > 0.0 ? l : 0.0;
	l = l < top ? l : top;
	return (int)l;
}

static inline void cell_range(const struct cull *c, const double *bx, double pad, int r[4])
{
	r[0] = cell_of(c, 0, bx[0] - pad);
	r[1] = cell_of(c, 0, bx[1] + pad);
	r[2] = cell_of(c, 1, bx[2] - pad);
	r[3] = cell_of(c, 1, bx[3] + pad);
}

/* The grid cells that projected facet f, grown by pad, may overlap: rows
 * *y0 .. *y0 + n - 1 (n returned), cells span[r][0..1] of row *y0 + r.
 * Exact per grid row (the x extent of the triangle's part inside the row's
 * band, both grown by pad), so a long diagonal sliver gets the cells along
 * it, not its bounding box; a triangle within one row or column of cells
 * gets its box's cells. */
static int tri_spans(const struct cull *c, size_t f, double pad, int *y0, int (*span)[2])
{
	const uint32_t *t = c->m->indices + 3 * f;
	const double *q[3] = { c->vq + 3 * t[0], c->vq + 3 * t[1], c->vq + 3 * t[2] };
	const double *bx = c->box + 4 * f;
	int r[4], n = 0;
	cell_range(c, bx, pad, r);
	*y0 = r[2];
	if (c->ginv[0] == 0.0 || c->ginv[1] == 0.0 || r[2] == r[3] || r[0] == r[1]) {
		for (int y = r[2]; y <= r[3]; y++, n++) {
			span[n][0] = r[0];
			span[n][1] = r[1];
		}
		return n;
	}
	double h = 1.0 / c->ginv[1];
	for (int y = r[2]; y <= r[3]; y++, n++) {
		double ylo = c->g0[1] + y * h - pad, yhi = c->g0[1] + (y + 1) * h + pad;
		double lo = INFINITY, hi = -INFINITY;
		for (int e = 0; e < 3; e++) {
			const double *a = q[e], *b = q[e == 2 ? 0 : e + 1];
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
			/* as fmin / fmax: a NaN argument is ignored */
			lo = xa < lo ? xa : lo;
			lo = xb < lo ? xb : lo;
			hi = xa > hi ? xa : hi;
			hi = xb > hi ? xb : hi;
		}
		if (!(lo <= hi)) { /* rounding at a band's edge: keep the box's cells */
			lo = bx[0];
			hi = bx[1];
		}
		int x0 = cell_of(c, 0, lo - pad), x1 = cell_of(c, 0, hi + pad);
		span[n][0] = x0 > r[0] ? x0 : r[0];
		span[n][1] = x1 < r[1] ? x1 : r[1];
	}
	return n;
}

/* The facets 0..n-1 by largest depth d first, equal depths in facet order
 * (LSD radix sort on the order-preserving integer image of the doubles, 8
 * bits a pass, stable); 0 when out of memory. */
static int depth_order(const double *d, size_t n, uint32_t *order)
{
	uint64_t *key = malloc((n ? n : 1) * 2 * sizeof *key);
	uint32_t *tmp = malloc((n ? n : 1) * sizeof *tmp);
	if (!key || !tmp) {
		free(key);
		free(tmp);
		return 0;
	}
	uint64_t *k2 = key + n;
	if (n == 0)
		goto done;
	for (size_t i = 0; i < n; i++) {
		uint64_t b;
		memcpy(&b, d + i, sizeof b);
		/* ascending for ascending doubles, then inverted: largest first */
		b = (b >> 63) ? ~b : b | (UINT64_C(1) << 63);
		key[i] = ~b;
		order[i] = (uint32_t)i;
	}
	for (int shift = 0; shift < 64; shift += 8) {
		size_t count[257] = { 0 };
		for (size_t i = 0; i < n; i++)
			count[((key[i] >> shift) & 0xff) + 1]++;
		if (count[((key[0] >> shift) & 0xff) + 1] == n)
			continue; /* one digit value: the pass would keep the order */
		for (int b = 0; b < 256; b++)
			count[b + 1] += count[b];
		for (size_t i = 0; i < n; i++) {
			size_t p = count[(key[i] >> shift) & 0xff]++;
			k2[p] = key[i];
			tmp[p] = order[i];
		}
		memcpy(key, k2, n * sizeof *key);
		memcpy(order, tmp, n * sizeof *order);
	}
done:
	free(key);
	free(tmp);
	return 1;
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
			bx[0] = acc_min(bx[0], q[0]);
			bx[1] = acc_max(bx[1], q[0]);
			bx[2] = acc_min(bx[2], q[1]);
			bx[3] = acc_max(bx[3], q[1]);
			c->dmax[f] = acc_max(c->dmax[f], q[2]);
		}
		glo[0] = acc_min(glo[0], bx[0]);
		ghi[0] = acc_max(ghi[0], bx[1]);
		glo[1] = acc_min(glo[1], bx[2]);
		ghi[1] = acc_max(ghi[1], bx[3]);
	}
	if (!use_grid)
		return 1; /* candidates by scanning every facet */
	double gn = ceil((use_grid == 2 ? CULL_EXACT_GRID_PER_ROOT : CULL_GRID_PER_ROOT) *
			 sqrt((double)nf));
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
	/* the spans of every facet, computed once for both passes: rows
	 * row0[f] .. row0[f + 1] - 1 of spans, the first of them grid row y0[f] */
	size_t rows_cap = nf + 64, n_rows = 0;
	int (*spans)[2] = malloc(rows_cap * sizeof *spans);
	uint32_t *row0 = malloc((nf + 1) * sizeof *row0);
	int *fy0 = malloc((nf ? nf : 1) * sizeof *fy0);
	uint32_t *fill = NULL;
	uint32_t *order = NULL;
	int ok = 0;
	if (!spans || !row0 || !fy0)
		goto out;
	for (size_t f = 0; f < nf; f++) {
		if (rows_cap - n_rows < (size_t)c->gn) {
			size_t cap = 2 * rows_cap + (size_t)c->gn;
			int (*ns)[2] = realloc(spans, cap * sizeof *ns);
			if (!ns)
				goto out;
			spans = ns;
			rows_cap = cap;
		}
		row0[f] = (uint32_t)n_rows;
		int n = tri_spans(c, f, c->bin_pad, &fy0[f], spans + n_rows);
		for (int r = 0; r < n; r++) {
			const int *sr = spans[n_rows + r];
			size_t row = (size_t)(fy0[f] + r) * c->gn;
			for (int x = sr[0]; x <= sr[1]; x++)
				c->cell_start[row + x + 1]++;
			nitems += (size_t)(sr[1] - sr[0] + 1);
		}
		n_rows += (size_t)n;
	}
	row0[nf] = (uint32_t)n_rows;
	for (size_t i = 0; i < ncell; i++)
		c->cell_start[i + 1] += c->cell_start[i];
	c->cell_item = malloc((nitems ? nitems : 1) * sizeof *c->cell_item);
	fill = malloc((ncell ? ncell : 1) * sizeof(uint32_t));
	if (!c->cell_item || !fill)
		goto out;
	memcpy(fill, c->cell_start, ncell * sizeof(uint32_t));
	/* binned nearest first (largest depth along u), so that a query can stop
	 * in a cell at the first facet wholly behind the querying one */
	order = malloc((nf ? nf : 1) * sizeof *order);
	if (!order || !depth_order(c->dmax, nf, order))
		goto out;
	for (size_t k = 0; k < nf; k++) {
		size_t f = order[k];
		const double *bx = c->box + 4 * f;
		struct cell_item it = { { float_down(bx[0]), float_up(bx[1]), float_down(bx[2]),
					  float_up(bx[3]) }, float_up(c->dmax[f]), (uint32_t)f };
		for (uint32_t r = row0[f]; r < row0[f + 1]; r++) {
			const int *sr = spans[r];
			size_t row = (size_t)(fy0[f] + (int)(r - row0[f])) * c->gn;
			for (int x = sr[0]; x <= sr[1]; x++)
				c->cell_item[fill[row + x]++] = it;
		}
	}
	ok = 1;
out:
	free(spans);
	free(row0);
	free(fy0);
	free(fill);
	free(order);
	return ok;
}

struct cull *umb_cull_new(const struct umb_scene *scene, const double u[3], unsigned max_strips,
			  int use_grid)
{
	struct cull *c = malloc(sizeof *c);
	if (!c)
		return NULL;
	if (!cull_build(c, scene, u, max_strips, use_grid)) {
		umb_cull_free(c);
		return NULL;
	}
	return c;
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

/* The grid's candidates of facet f in cell order (a cell's nearest first,
 * each facet once), fixed by the mesh and the direction whatever the threads
 * or shards; fb is f's projected box padded by 2 delta.  The items' float
 * boxes and depths are rounded outwards, so these tests reject only what the
 * exact ones would (a superset is visited).  visit returns non-zero to stop;
 * inlined into both callers so that the sampled masks' collector is no
 * indirect call. */
static inline __attribute__((always_inline)) int
grid_each(struct cull *c, size_t f, const double fb[4], double dlim, umb_cull_visit_fn visit, void *ctx)
{
	uint32_t mark = (uint32_t)f + 1;
	c->stamp[f] = mark;
	float fl[4] = { float_down(fb[0]), float_up(fb[1]), float_down(fb[2]), float_up(fb[3]) };
	float dl = float_down(dlim);
	int y0, n = tri_spans(c, f, c->query_pad, &y0, c->span);
	for (int y = 0; y < n; y++)
		for (int x = c->span[y][0]; x <= c->span[y][1]; x++) {
			size_t cell = (size_t)(y0 + y) * c->gn + x;
			const struct cell_item *it = c->cell_item + c->cell_start[cell];
			const struct cell_item *end = c->cell_item + c->cell_start[cell + 1];
			/* nearest first: the rest of the cell is behind f */
			for (; it < end && it->dmax > dl; it++) {
				uint32_t g = it->g;
				if (c->stamp[g] == mark)
					continue; /* seen in an earlier cell */
				c->stamp[g] = mark;
				if ((it->box[0] > fl[1]) | (it->box[1] < fl[0]) | (it->box[2] > fl[3]) |
				    (it->box[3] < fl[2]))
					continue;
				if (visit(ctx, g, it->box))
					return 1;
			}
		}
	return 0;
}

struct keep_ctx {
	struct cull *c;
	size_t f;
	const double *fb;
	double fdmin;
};

static inline int keep_visit(void *ctx, uint32_t g, const float box[4])
{
	struct keep_ctx *k = ctx;
	(void)box;
	if (cull_keep(k->c, k->f, g, k->fb, k->fdmin))
		k->c->cand[k->c->n_cand++] = g;
	return 0;
}

/* Candidates of facet f into c->cand; fb is f's projected box padded by
 * 2 delta. */
static void cull_candidates(struct cull *c, size_t f, const double fb[4], double fdmin)
{
	c->n_cand = 0;
	if (!c->cell_start) {
		for (size_t g = 0; g < c->m->n_facets; g++)
			if (g != f && cull_keep(c, f, g, fb, fdmin))
				c->cand[c->n_cand++] = (uint32_t)g;
		return;
	}
	struct keep_ctx k = { c, f, fb, fdmin };
	grid_each(c, f, fb, fdmin - c->delta, keep_visit, &k);
}

const double *umb_cull_boxes(const struct cull *c, double ex[3], double ey[3])
{
	umb_v3_copy(ex, c->ex);
	umb_v3_copy(ey, c->ey);
	return c->box;
}

int umb_cull_each_candidate(struct cull *c, size_t f, umb_cull_visit_fn visit, void *ctx)
{
	const uint32_t *t = c->m->indices + 3 * f;
	double fb[4], fdmin = INFINITY;
	for (int i = 0; i < 4; i++)
		fb[i] = c->box[4 * f + i] + ((i & 1) ? 2.0 : -2.0) * c->delta;
	for (int i = 0; i < 3; i++)
		fdmin = acc_min(fdmin, c->vq[3 * t[i] + 2]);
	double dlim = fdmin - c->delta;
	/* in grid-cell order (or facet order when scanned): fixed by the mesh
	 * and the direction, whatever the threads or shards */
	if (!c->cell_start) {
		for (size_t g = 0; g < c->m->n_facets; g++) {
			const double *gb = c->box + 4 * g;
			if (g == f || gb[0] > fb[1] || gb[1] < fb[0] || gb[2] > fb[3] || gb[3] < fb[2] ||
			    !(c->dmax[g] > dlim))
				continue;
			float b[4] = { float_down(gb[0]), float_up(gb[1]), float_down(gb[2]),
				       float_up(gb[3]) };
			if (visit(ctx, (uint32_t)g, b))
				return 1;
		}
		return 0;
	}
	return grid_each(c, f, fb, dlim, visit, ctx);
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

static int seg_cmp(const void *pa, const void *pb)
{
	const struct seg *a = pa, *b = pb;
	return (a->a > b->a) - (a->a < b->a);
}

/* Sort runs by start (usually few per strip: insertion sort, qsort for
 * many) and merge the ones that overlap or touch; returns the count left.
 * The merged runs do not depend on the order of equal starts. */
static size_t seg_merge(struct seg *r, size_t n)
{
	size_t m = 0;
	if (n > 32)
		qsort(r, n, sizeof *r, seg_cmp);
	for (size_t i = 1; i < n && n <= 32; i++) {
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
int umb_cull_facet(struct cull *c, struct batch *b, size_t f, const struct layout *lay)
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
		fdmin = acc_min(fdmin, c->vq[3 * t[i] + 2]);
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
					umb_illum_queue_cells(b, f, lay, e1, e2, off, i, (unsigned)pos, (unsigned)z);
					pos = z + 1;
				}
			}
			cur = e + 1;
		}
	}
	return 0;
}
