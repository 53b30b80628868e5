/* Illumination and shadow masks: lit fraction and lit centroid per facet.
 *
 * Sampling: facet ABC is cut into k^2 equal sub-triangles by the regular
 * barycentric subdivision with k segments per edge, k = ceil(longest edge /
 * spacing).  One occlusion ray per sub-triangle centroid goes towards the
 * source.  Because the sub-triangles have equal areas, the lit fraction is
 * (unoccluded rays) / k^2 and the centroid of the lit part is the mean of the
 * unoccluded centroids (midpoint rule of the indicator function: both
 * converge as the spacing is refined, at first order in the spacing for a
 * shadow edge in general position; tests/test-illum.c measures it).
 * UMB_ILLUM_CULLED (the default) decides most of those rays without Embree,
 * with the same outcome ray by ray: see "projection culling" below.
 *
 * Self-hits: every ray starts eps (umb_scene_epsilon) off the facet along its
 * normal n.  With n.u > 0 the ray's height above the facet's plane is
 * eps + t n.u > 0 for all t >= 0, so neither the facet nor any coplanar
 * neighbour (shared edges included) can be hit, whatever the grazing angle,
 * as long as eps exceeds the float error of the coordinates (scene.c).
 * Sample points are sub-triangle centroids, never on an edge.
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

/* Largest subdivision per edge: 4096^2 = 16.8 million rays for one facet.
 * A spacing finer than longest edge / 4096 is clamped to it. */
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

/* Subdivision count for a facet with longest edge len_m. */
static unsigned subdivisions(double len_m, double spacing_m)
{
	double k = ceil(len_m / spacing_m);
	if (!(k >= 1.0))
		return 1;
	return k > MAX_K ? MAX_K : (unsigned)k;
}

static double longest_edge(const double *a, const double *b, const double *c)
{
	double ab[3], bc[3], ca[3];
	umb_v3_sub(ab, b, a);
	umb_v3_sub(bc, c, b);
	umb_v3_sub(ca, a, c);
	return sqrt(fmax(umb_v3_dot(ab, ab), fmax(umb_v3_dot(bc, bc), umb_v3_dot(ca, ca))));
}

/* Rays in flight: the packet plus, per lane, the facet and the sample point. */
struct batch {
	struct umb_occ_packet pk;
	size_t facet[UMB_PACKET];
	double p_b[UMB_PACKET][3];
	struct RTCIntersectContext ctx;
	const struct umb_scene *scene;
	double *count;   /* il->lit_fraction used as the unoccluded counter */
	double *sum;     /* il->lit_centroid used as the sum of unoccluded points */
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
		size_t f = b->facet[i];
		b->count[f] += 1.0;
		b->sum[3 * f + 0] += b->p_b[i][0];
		b->sum[3 * f + 1] += b->p_b[i][1];
		b->sum[3 * f + 2] += b->p_b[i][2];
	}
	b->rays += (size_t)b->pk.n;
	umb_occ_packet_clear(&b->pk);
}

/* Queue the ray of the sample point p_b (body frame) of facet f, whose
 * origin is p_b + off_b. */
static inline void batch_add(struct batch *b, size_t f, const double p_b[3], const double off_b[3])
{
	double o[3];
	float o_l[3];
	int lane;

	umb_v3_add(o, p_b, off_b);
	umb_scene_to_local(b->scene, o, o_l);
	lane = umb_occ_packet_add(&b->pk, o_l, INFINITY);
	b->facet[lane] = f;
	umb_v3_copy(b->p_b[lane], p_b);
	if (b->pk.n == UMB_PACKET)
		batch_flush(b);
}

/* Queue the k^2 sample rays of front-facing facet f. */
static void sample_facet(struct batch *b, size_t f, double spacing_m)
{
	const struct umb_mesh *m = b->scene->mesh;
	const uint32_t *t = m->indices + 3 * f;
	const double *va = m->vertices + 3 * t[0], *vb = m->vertices + 3 * t[1];
	const double *vc = m->vertices + 3 * t[2];
	double e1[3], e2[3], off[3], p[3];
	unsigned k = subdivisions(longest_edge(va, vb, vc), spacing_m);
	double inv_k = 1.0 / k;

	umb_v3_sub(e1, vb, va);
	umb_v3_sub(e2, vc, va);
	umb_v3_scale(off, m->normals + 3 * f, b->scene->eps_m);
	/* upward sub-triangles (i, j), i + j <= k - 1: centroid at ((i+1/3)/k, (j+1/3)/k);
	 * downward ones, i + j <= k - 2: centroid at ((i+2/3)/k, (j+2/3)/k) */
	for (unsigned j = 0; j < k; j++) {
		double tj1 = (j + 1.0 / 3.0) * inv_k, tj2 = (j + 2.0 / 3.0) * inv_k;
		for (unsigned i = 0; i + j < k; i++) {
			double si = (i + 1.0 / 3.0) * inv_k;
			for (int c = 0; c < 3; c++)
				p[c] = va[c] + si * e1[c] + tj1 * e2[c];
			batch_add(b, f, p, off);
			if (i + j + 2 <= k) {
				si = (i + 2.0 / 3.0) * inv_k;
				for (int c = 0; c < 3; c++)
					p[c] = va[c] + si * e1[c] + tj2 * e2[c];
				batch_add(b, f, p, off);
			}
		}
	}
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
 * rays would take, so the lit counts, and therefore the lit fractions and,
 * summed in the same order, the lit centroids, are bit-identical to the
 * regular sampling (tests/test-illum.c compares both on the NASA 42 models).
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
/* Facets whose projected box covers more grid cells go to a list that every
 * query scans. */
#define CULL_BIG_CELLS 64u
#define CULL_MAX_GRID 1024
/* Relative costs (instructions, measured with callgrind on HST) of deciding
 * one row of samples against one candidate and of tracing one ray. */
#define CULL_ROW_COST 200.0
#define CULL_RAY_COST 350.0

/* per-sample state bits */
#define S_POSSIBLE 1u /* within delta of some candidate's shadow */
#define S_CERTAIN 2u  /* more than delta inside some candidate's shadow, t > delta */
#define S_HIT 4u      /* traced and occluded */

/* An affine function w + ws s + wt t of f's barycentric parameters. */
struct lin {
	double w, ws, wt;
};

/* The constraints of one candidate occluder g on f's samples: g possibly
 * occludes a sample where every P[i] >= 0, certainly where every C[i] >= 0
 * (nc = 0: nowhere); only rows j0..j1 can be concerned. */
struct gcons {
	struct lin P[8], C[4];
	int np, nc;
	unsigned j0, j1;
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
	uint32_t *cell_item;
	uint32_t *big;
	size_t n_big;
	uint32_t *stamp;     /* [n_facets]: last facet (+1) that looked at it */
	uint32_t *cand;      /* [n_facets] candidates of the current facet */
	struct gcons *gc;    /* [n_facets] their constraints */
	size_t n_cand;
	uint8_t *state;      /* [2 k^2] per-sample state of the current facet */
	size_t state_cap;
};

static void cull_free(struct cull *c)
{
	free(c->vq);
	free(c->box);
	free(c->dmax);
	free(c->cell_start);
	free(c->cell_item);
	free(c->big);
	free(c->stamp);
	free(c->cand);
	free(c->gc);
	free(c->state);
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

/* Project the mesh along u and bin the facets; returns 0 when out of memory. */
static int cull_build(struct cull *c, const struct umb_scene *scene, const double u[3],
		      size_t max_states)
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
	c->vq = malloc(3 * (nv ? nv : 1) * sizeof(double));
	c->box = malloc(4 * (nf ? nf : 1) * sizeof(double));
	c->dmax = malloc((nf ? nf : 1) * sizeof(double));
	c->stamp = calloc(nf ? nf : 1, sizeof(uint32_t));
	c->cand = malloc((nf ? nf : 1) * sizeof(uint32_t));
	c->big = malloc((nf ? nf : 1) * sizeof(uint32_t));
	c->gc = malloc((nf ? nf : 1) * sizeof *c->gc);
	c->state_cap = max_states ? max_states : 1;
	c->state = malloc(c->state_cap);
	if (!c->vq || !c->box || !c->dmax || !c->stamp || !c->cand || !c->big || !c->gc || !c->state)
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
	double gn = ceil(sqrt((double)nf));
	c->gn = gn < 1 ? 1 : gn > CULL_MAX_GRID ? CULL_MAX_GRID : (int)gn;
	for (int i = 0; i < 2; i++) {
		double w = nf ? ghi[i] - glo[i] : 0.0;
		c->g0[i] = nf ? glo[i] : 0.0;
		c->ginv[i] = w > 0 ? c->gn / w : 0.0;
	}
	size_t ncell = (size_t)c->gn * (size_t)c->gn, nitems = 0;
	c->cell_start = calloc(ncell + 1, sizeof(uint32_t));
	if (!c->cell_start)
		return 0;
	for (size_t f = 0; f < nf; f++) {
		int r[4];
		cell_range(c, c->box + 4 * f, 0.0, r);
		size_t cells = (size_t)(r[1] - r[0] + 1) * (size_t)(r[3] - r[2] + 1);
		if (cells > CULL_BIG_CELLS) {
			c->big[c->n_big++] = (uint32_t)f;
			continue;
		}
		for (int y = r[2]; y <= r[3]; y++)
			for (int x = r[0]; x <= r[1]; x++)
				c->cell_start[(size_t)y * c->gn + x + 1]++;
		nitems += cells;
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
	for (size_t f = 0, b = 0; f < nf; f++) {
		int r[4];
		if (b < c->n_big && c->big[b] == f) {
			b++;
			continue;
		}
		cell_range(c, c->box + 4 * f, 0.0, r);
		for (int y = r[2]; y <= r[3]; y++)
			for (int x = r[0]; x <= r[1]; x++)
				c->cell_item[fill[(size_t)y * c->gn + x]++] = (uint32_t)f;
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
	int r[4];
	uint32_t mark = (uint32_t)f + 1;
	c->n_cand = 0;
	c->stamp[f] = mark;
	for (size_t i = 0; i < c->n_big; i++) {
		uint32_t g = c->big[i];
		if (c->stamp[g] != mark) {
			c->stamp[g] = mark;
			if (cull_keep(c, f, g, fb, fdmin))
				c->cand[c->n_cand++] = g;
		}
	}
	cell_range(c, fb, 0.0, r);
	for (int y = r[2]; y <= r[3]; y++)
		for (int x = r[0]; x <= r[1]; x++) {
			size_t cell = (size_t)y * c->gn + x;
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

/* Build the constraints of candidate g for facet f (k per edge, sample
 * origins A + s e1 + t e2).  Returns 0 when g's possible region misses f's
 * triangle, 2 when g's certain region covers it whole, 1 otherwise. */
static int cull_cons(const struct cull *c, size_t g, const double A[3], const double e1[3],
		     const double e2[3], unsigned k, struct gcons *gc)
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
	double ng[3], ab[3], ac[3], un;
	umb_v3_sub(ab, gv[1], gv[0]);
	umb_v3_sub(ac, gv[2], gv[0]);
	umb_v3_cross(ng, ab, ac);
	if (umb_v3_normalize(ng, ng) > 0 && fabs(un = umb_v3_dot(c->u, ng)) > 1e-9) {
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

	/* rows of samples that can be concerned: t range of the padded box */
	gc->j0 = 0;
	gc->j1 = k - 1;
	double det = X.ws * Y.wt - X.wt * Y.ws;
	if (fabs(det) > 0) {
		double tmin = INFINITY, tmax = -INFINITY;
		double pad = 2.0 * dl * sqrt(X.ws * X.ws + Y.ws * Y.ws) / fabs(det);
		const double cx[4] = { gb[0], gb[1], gb[0], gb[1] }, cy[4] = { gb[2], gb[2], gb[3], gb[3] };
		for (int i = 0; i < 4; i++) {
			double tt = (X.ws * (cy[i] - Y.w) - Y.ws * (cx[i] - X.w)) / det;
			tmin = tt < tmin ? tt : tmin;
			tmax = tt > tmax ? tt : tmax;
		}
		double a0 = floor((tmin - pad) * k - 1.0), a1 = ceil((tmax + pad) * k);
		if (!(a1 >= 0) || !(a0 <= k - 1.0))
			return 0;
		gc->j0 = a0 > 0 ? (unsigned)a0 : 0;
		gc->j1 = a1 < k - 1.0 ? (unsigned)a1 : k - 1;
	}
	return 1;
}

/* Constraints in sample-index form for rows of samples s = (i + off) / k at
 * t = (j + off) / k: with x = j + off, i >= lo[n].a + lo[n].b x - off for
 * every lower bound, i <= hi[n].a + hi[n].b x - off for every upper bound,
 * and row[n].a + row[n].b x >= 0 (constraints that do not depend on s). */
struct ab {
	double a, b;
};
struct icons {
	struct ab lo[8], hi[8], row[8];
	int nlo, nhi, nrow;
};

static void to_index(const struct lin *l, int n, unsigned k, struct icons *ic)
{
	ic->nlo = ic->nhi = ic->nrow = 0;
	for (int i = 0; i < n; i++) {
		/* k w + ws (i + off) + wt x >= 0 */
		double kw = k * l[i].w;
		if (l[i].ws > 0)
			ic->lo[ic->nlo++] = (struct ab){ -kw / l[i].ws, -l[i].wt / l[i].ws };
		else if (l[i].ws < 0)
			ic->hi[ic->nhi++] = (struct ab){ -kw / l[i].ws, -l[i].wt / l[i].ws };
		else
			ic->row[ic->nrow++] = (struct ab){ kw, l[i].wt };
	}
}

/* Index interval [*i0, *i1] (empty when *i0 > *i1) of the samples of a row
 * (x = j + off, i in [0, imax]) on which every constraint holds. */
static void row_interval(const struct icons *ic, double x, double off, int imax, int *i0, int *i1)
{
	double lo = -INFINITY, hi = INFINITY;
	*i0 = 1;
	*i1 = 0;
	for (int i = 0; i < ic->nrow; i++)
		if (ic->row[i].a + ic->row[i].b * x < 0)
			return;
	for (int i = 0; i < ic->nlo; i++) {
		double v = ic->lo[i].a + ic->lo[i].b * x;
		lo = v > lo ? v : lo;
	}
	for (int i = 0; i < ic->nhi; i++) {
		double v = ic->hi[i].a + ic->hi[i].b * x;
		hi = v < hi ? v : hi;
	}
	/* clamp first (also NaN-safe), then integer ceil / floor */
	double x0 = lo - off, x1 = hi - off;
	x0 = x0 > -1.0 ? x0 : -1.0;
	x0 = x0 < imax + 1.0 ? x0 : imax + 1.0;
	x1 = x1 < imax + 1.0 ? x1 : imax + 1.0;
	x1 = x1 > -1.0 ? x1 : -1.0;
	int n0 = (int)x0, n1 = (int)x1;
	n0 += n0 < x0;
	n1 -= n1 > x1;
	*i0 = n0 > 0 ? n0 : 0;
	*i1 = n1 < imax ? n1 : imax;
}

/* Mark in c->state the samples of facet f (k per edge) that the candidate of
 * constraints gc possibly / certainly occludes.  Returns whether any sample
 * was marked possible. */
static int cull_mark(struct cull *c, const struct gcons *gc, unsigned k)
{
	struct icons P, C;
	int any = 0;

	to_index(gc->P, gc->np, k, &P);
	to_index(gc->C, gc->nc, k, &C);
	for (unsigned j = gc->j0; j <= gc->j1; j++)
		for (int d = 0; d < 2; d++) {
			int imax = (int)k - 1 - (int)j - d, i0, i1;
			double off = (1.0 + d) / 3.0, x = j + off;
			if (imax < 0)
				continue;
			uint8_t *row = c->state + 2 * ((size_t)j * k) + d;
			row_interval(&P, x, off, imax, &i0, &i1);
			if (i0 > i1)
				continue;
			any = 1;
			for (int i = i0; i <= i1; i++)
				row[2 * i] |= S_POSSIBLE;
			if (gc->nc) {
				row_interval(&C, x, off, imax, &i0, &i1);
				for (int i = i0; i <= i1; i++)
					row[2 * i] |= S_CERTAIN;
			}
		}
	return any;
}

/* Trace the queued rays and record their hits in the state bytes. */
static void cull_flush(const struct umb_scene *scene, struct umb_occ_packet *pk,
		       struct RTCIntersectContext *ctx, uint8_t **lane_state, size_t *traced,
		       size_t *hits)
{
	if (pk->n == 0)
		return;
	umb_occ_packet_trace(scene, pk, ctx);
	for (int i = 0; i < pk->n; i++)
		if (umb_occ_packet_hit(pk, i)) {
			*lane_state[i] |= S_HIT;
			++*hits;
		}
	*traced += (size_t)pk->n;
	umb_occ_packet_clear(pk);
}

/* Sample front-facing facet f (k per edge) with projection culling: on
 * return count[f] and sum[3f..] hold what sample_facet's rays would give.
 * Returns 1 (and touches nothing) when tracing every sample of f is
 * expected to be cheaper than deciding them. */
static int cull_facet(struct cull *c, const struct umb_scene *scene, struct umb_occ_packet *pk,
		       struct RTCIntersectContext *ctx, uint8_t **lane_state, size_t f, unsigned k,
		       double *count, double *sum, size_t *traced)
{
	const struct umb_mesh *m = c->m;
	const uint32_t *t = m->indices + 3 * f;
	const double *va = m->vertices + 3 * t[0], *vb = m->vertices + 3 * t[1];
	const double *vc = m->vertices + 3 * t[2];
	double e1[3], e2[3], off[3], A[3], fb[4], fdmin = INFINITY, p[3];
	double inv_k = 1.0 / k, n_samples = (double)k * (double)k;
	size_t ns = 2 * (size_t)k * k;
	int any = 0;

	umb_v3_sub(e1, vb, va);
	umb_v3_sub(e2, vc, va);
	umb_v3_scale(off, m->normals + 3 * f, scene->eps_m);
	umb_v3_add(A, va, off);
	/* the origins are within eps of the facet: pad its box by 2 delta */
	for (int i = 0; i < 4; i++)
		fb[i] = c->box[4 * f + i] + ((i & 1) ? 2.0 : -2.0) * c->delta;
	for (int i = 0; i < 3; i++)
		fdmin = fmin(fdmin, c->vq[3 * t[i] + 2]);
	cull_candidates(c, f, fb, fdmin);
	if (c->n_cand == 0) {
		count[f] = n_samples;
		return 0;
	}
	/* keep the candidates that reach f's samples; one covering f whole
	 * shadows it whole */
	size_t nk = 0;
	double rows = 0;
	for (size_t i = 0; i < c->n_cand; i++) {
		int r = cull_cons(c, c->cand[i], A, e1, e2, k, c->gc + nk);
		if (r == 2)
			return 0; /* count[f] stays 0 */
		if (r == 1) {
			rows += c->gc[nk].j1 - c->gc[nk].j0 + 1.0;
			nk++;
		}
	}
	if (nk == 0) {
		count[f] = n_samples;
		return 0;
	}
	/* many candidates over a large part of f: deciding costs more than
	 * tracing; trace every sample then (same rays as UMB_ILLUM_REGULAR) */
	if (rows * CULL_ROW_COST > n_samples * CULL_RAY_COST) {
		return 1;
	}
	memset(c->state, 0, ns);
	for (size_t i = 0; i < nk; i++)
		any |= cull_mark(c, c->gc + i, k);
	if (!any) {
		count[f] = n_samples;
		return 0;
	}
	/* trace the undecided samples, count the occluded ones */
	size_t occluded = 0;
	for (unsigned j = 0; j < k; j++) {
		double tj1 = (j + 1.0 / 3.0) * inv_k, tj2 = (j + 2.0 / 3.0) * inv_k;
		for (unsigned i = 0; i + j < k; i++)
			for (int d = 0; d < 2 && i + j + d < k; d++) {
				uint8_t *st = c->state + 2 * ((size_t)j * k + i) + d;
				if (*st & S_CERTAIN)
					occluded++;
				if ((*st & (S_POSSIBLE | S_CERTAIN)) != S_POSSIBLE)
					continue;
				double si = (i + (d ? 2.0 : 1.0) / 3.0) * inv_k, tj = d ? tj2 : tj1, o[3];
				float o_l[3];
				for (int q = 0; q < 3; q++)
					p[q] = va[q] + si * e1[q] + tj * e2[q];
				umb_v3_add(o, p, off);
				umb_scene_to_local(scene, o, o_l);
				lane_state[umb_occ_packet_add(pk, o_l, INFINITY)] = st;
				if (pk->n == UMB_PACKET)
					cull_flush(scene, pk, ctx, lane_state, traced, &occluded);
			}
	}
	cull_flush(scene, pk, ctx, lane_state, traced, &occluded);
	/* all lit or all occluded: the sums are not needed (see the final loop
	 * of umb_illum_compute_method) */
	if (occluded == 0) {
		count[f] = n_samples;
		return 0;
	}
	if ((double)occluded == n_samples)
		return 0;
	/* sum the lit samples in sample_facet's order, with its arithmetic */
	for (unsigned j = 0; j < k; j++) {
		double tj1 = (j + 1.0 / 3.0) * inv_k, tj2 = (j + 2.0 / 3.0) * inv_k;
		for (unsigned i = 0; i + j < k; i++) {
			const uint8_t *st = c->state + 2 * ((size_t)j * k + i);
			double si = (i + 1.0 / 3.0) * inv_k;
			if (!(st[0] & (S_CERTAIN | S_HIT))) {
				for (int q = 0; q < 3; q++)
					p[q] = va[q] + si * e1[q] + tj1 * e2[q];
				count[f] += 1.0;
				for (int q = 0; q < 3; q++)
					sum[3 * f + q] += p[q];
			}
			if (i + j + 2 <= k && !(st[1] & (S_CERTAIN | S_HIT))) {
				si = (i + 2.0 / 3.0) * inv_k;
				for (int q = 0; q < 3; q++)
					p[q] = va[q] + si * e1[q] + tj2 * e2[q];
				count[f] += 1.0;
				for (int q = 0; q < 3; q++)
					sum[3 * f + q] += p[q];
			}
		}
	}
	return 0;
}

enum umb_status umb_illum_compute(const struct umb_scene *scene, const double dir[3],
				  double spacing_m, struct umb_illum *il, struct umb_err *err)
{
	return umb_illum_compute_method(scene, dir, spacing_m, UMB_ILLUM_CULLED, il, err);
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
	uint8_t *lane_state[UMB_PACKET];
	unsigned fp, kmax = 1;

	if (!scene || !il || !dir)
		return umb_err_set(err, UMB_ERR_INVALID, "illumination: NULL argument");
	if (method != UMB_ILLUM_CULLED && method != UMB_ILLUM_REGULAR)
		return umb_err_set(err, UMB_ERR_INVALID, "illumination: unknown method %d", (int)method);
	m = scene->mesh;
	if (!isfinite(dir[0]) || !isfinite(dir[1]) || !isfinite(dir[2]) ||
	    !(umb_v3_normalize(u, dir) > 0.0))
		return umb_err_set(err, UMB_ERR_INVALID,
				   "illumination direction (%g, %g, %g) is zero or not finite", dir[0],
				   dir[1], dir[2]);
	if (il->n_facets != m->n_facets)
		return umb_err_set(err, UMB_ERR_INVALID,
				   "illumination mask holds %zu facets, the mesh has %zu", il->n_facets,
				   m->n_facets);
	if (!(spacing_m > 0.0) || !isfinite(spacing_m))
		spacing_m = umb_illum_default_spacing(scene);
	/* refuse a spacing that would take hours rather than start the work */
	double total = 0.0;
	for (size_t f = 0; f < m->n_facets; f++) {
		const uint32_t *t = m->indices + 3 * f;
		if (umb_v3_dot(m->normals + 3 * f, u) > 0.0) {
			unsigned k = subdivisions(longest_edge(m->vertices + 3 * t[0],
							       m->vertices + 3 * t[1],
							       m->vertices + 3 * t[2]), spacing_m);
			total += (double)k * k;
			if (k > kmax)
				kmax = k;
		}
	}
	if (total > MAX_RAYS)
		return umb_err_set(err, UMB_ERR_RANGE,
				   "illumination spacing %g m would cast %.3g rays for one direction "
				   "(limit %.0e): use a larger spacing", spacing_m, total, MAX_RAYS);
	/* batch holds a 64-byte aligned packet */
	b = aligned_alloc(64, (sizeof *b + 63) / 64 * 64);
	if (!b)
		return umb_err_set(err, UMB_ERR_NOMEM, "out of memory for ray packets");
	memset(b, 0, sizeof *b);
	if (method == UMB_ILLUM_CULLED &&
	    !cull_build(&cu, scene, u, 2 * (size_t)kmax * kmax)) {
		cull_free(&cu);
		free(b);
		return umb_err_set(err, UMB_ERR_NOMEM, "out of memory for the projection of %zu facets",
				   m->n_facets);
	}

	for (int c = 0; c < 3; c++)
		u_f[c] = (float)u[c];
	umb_occ_packet_reset(&b->pk, u_f, INFINITY);
	rtcInitIntersectContext(&b->ctx);
	b->ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT; /* parallel rays from nearby points */
	b->scene = scene;
	b->count = il->lit_fraction;
	b->sum = il->lit_centroid;
	memset(il->lit_fraction, 0, m->n_facets * sizeof(double));
	memset(il->lit_centroid, 0, 3 * m->n_facets * sizeof(double));

	fp = umb_fp_enter();
	for (size_t f = 0; f < m->n_facets; f++) {
		if (umb_v3_dot(m->normals + 3 * f, u) > 0.0) {
			il->cls[f] = UMB_FACET_LIT; /* provisional, settled below */
			if (method == UMB_ILLUM_REGULAR) {
				sample_facet(b, f, spacing_m);
			} else {
				const uint32_t *t = m->indices + 3 * f;
				unsigned k = subdivisions(longest_edge(m->vertices + 3 * t[0],
								       m->vertices + 3 * t[1],
								       m->vertices + 3 * t[2]), spacing_m);
				if (cull_facet(&cu, scene, &b->pk, &b->ctx, lane_state, f, k,
					       b->count, b->sum, &b->rays)) {
					sample_facet(b, f, spacing_m);
					batch_flush(b); /* cull_facet shares the packet */
				}
			}
		} else {
			il->cls[f] = UMB_FACET_BACK;
		}
	}
	batch_flush(b);
	umb_fp_leave(fp);
	if (method == UMB_ILLUM_CULLED)
		cull_free(&cu);

	for (size_t f = 0; f < m->n_facets; f++) {
		double *c = il->lit_centroid + 3 * f;
		const double *c0 = m->centroids + 3 * f;
		if (il->cls[f] == UMB_FACET_BACK) {
			il->lit_fraction[f] = 0.0;
			umb_v3_copy(c, c0);
			continue;
		}
		const double *t = m->vertices;
		const uint32_t *ix = m->indices + 3 * f;
		unsigned k = subdivisions(longest_edge(t + 3 * ix[0], t + 3 * ix[1], t + 3 * ix[2]),
					  spacing_m);
		double n_samples = (double)k * (double)k, lit = il->lit_fraction[f];
		if (lit == n_samples) {
			/* no shadow falls on the facet: exactly 1 and its exact centroid */
			il->lit_fraction[f] = 1.0;
			umb_v3_copy(c, c0);
		} else if (lit == 0.0) {
			il->cls[f] = UMB_FACET_SHADOWED;
			umb_v3_copy(c, c0);
		} else {
			il->lit_fraction[f] = lit / n_samples;
			umb_v3_scale(c, c, 1.0 / lit);
		}
	}
	umb_v3_copy(il->dir, u);
	il->spacing_m = spacing_m;
	il->rays = (size_t)total;
	il->rays_traced = b->rays;
	free(b);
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
