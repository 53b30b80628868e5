/* Illumination and shadow masks: lit fraction and lit centroid per facet.
 *
 * Sampling ("strips"): facet ABC, with BC its longest edge, is cut into m
 * strips parallel to BC, strip i between the lines u = i/m and (i+1)/m
 * (u = fraction of the way from A to BC, m = ceil(height / spacing)), and
 * strip i into n_i cells of equal area by lines through A
 * (n_i = ceil((i+1)/m |BC| / spacing)).  Every cell is at most about one
 * spacing across in both directions, whatever the facet's shape, so the
 * number of samples follows the facet's area (HST's sliver 12.7 m long and
 * 5 cm wide gets 234 cells at the default spacing, not the 54,756 a
 * subdivision by its longest edge would give).  One occlusion ray per cell centroid goes towards the
 * source; the lit fraction is the area-weighted count of unoccluded cells
 * and the lit centroid the area-weighted mean of their centroids: the
 * midpoint rule of the indicator function, converging at first order in the
 * spacing for a shadow edge in general position (tests/test-illum.c
 * measures it).  The counts are kept as exact integers per strip (lit cells
 * and the sum of 2j+1 over them), so the result does not depend on the order
 * in which rays come back.  UMB_ILLUM_CULLED (the default) decides most
 * rays of the facets of many cells without Embree, with the same outcome ray
 * by ray: see illum_cull.c.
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
 *
 * Adaptive tables (umb_illum_compute_prior, tablegen_adaptive.c): the cells
 * do not depend on the direction, so a mask may record every cell's
 * outcome as a bit, and a nearby direction may take the cells on which the
 * recorded corners agree without a ray (guard cells excepted); the tallies
 * are the same integers, so the results stay independent of the order.
 * Their plan (umb_illum_plan_new) gives a facet whose fan cells above
 * would be long needles (a side from A longer than
 * ILLUM_COMPACT_ELONGATION spacings per strip) compact cells instead: the
 * same strips and counts, cut by lines perpendicular to BC (slab_cell), of
 * unequal areas, so its lit fraction and centroid are area-weighted sums
 * over its cells' bits (plan_result: prefix sums over the runs of lit
 * cells), again independent of the order rays come back in.  A shadow edge across the needles misplaces
 * up to a whole needle; across compact cells, at most a cell.
 */
#include "illum_internal.h"
#include "umbra-config.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "umbra/checked.h"
#include "umbra/vecmath.h"

#if UMBRA_HAVE_OPENMP
#include <omp.h>
#endif

const double umb_six_dirs[6][3] = {
	{ 1, 0, 0 }, { -1, 0, 0 }, { 0, 1, 0 }, { 0, -1, 0 }, { 0, 0, 1 }, { 0, 0, -1 },
};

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

enum umb_status umb_illum_shadows_parse(const char *text, enum umb_illum_shadows *out,
					struct umb_err *err)
{
	if (text && !strcmp(text, "sampled")) {
		*out = UMB_SHADOWS_SAMPLED;
		return UMB_OK;
	}
	if (text && !strcmp(text, "exact")) {
		*out = UMB_SHADOWS_EXACT;
		return UMB_OK;
	}
	return umb_err_set(err, UMB_ERR_INVALID, "unknown shadows mode '%s': expected sampled or exact",
			   text ? text : "(null)");
}

const char *umb_illum_shadows_str(enum umb_illum_shadows s)
{
	return s == UMB_SHADOWS_EXACT ? "exact" : "sampled";
}

enum umb_status umb_illum_compute_shadows(const struct umb_scene *scene, const double dir[3],
					  double spacing_m, enum umb_illum_shadows shadows,
					  struct umb_illum *il, struct umb_err *err)
{
	if (shadows == UMB_SHADOWS_EXACT)
		return umb_illum_compute_exact(scene, dir, il, err);
	if (shadows != UMB_SHADOWS_SAMPLED)
		return umb_err_set(err, UMB_ERR_INVALID, "illumination: unknown shadows mode %d",
				   (int)shadows);
	return umb_illum_compute(scene, dir, spacing_m, il, err);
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

static size_t facet_cells(const struct layout *lay)
{
	size_t n = 0;
	for (unsigned i = 0; i < lay->m; i++)
		n += strip_cells(lay, i);
	return n;
}

static void batch_flush(struct batch *b)
{
	if (b->pk.n == 0)
		return;
	umb_occ_packet_trace(b->scene, &b->pk, &b->ctx);
	for (int i = 0; i < b->pk.n; i++) {
		int hit = umb_occ_packet_hit(&b->pk, i) != 0;
		if (b->guard[i] && hit != (b->guard[i] == 1))
			b->bad[b->facet[i]] = 1;
		if (hit)
			continue;
		b->ty->count[b->facet[i]] += 1.0;
		b->ty->lit[b->strip[i]] += 1;
		b->ty->odd[b->strip[i]] += 2 * (uint64_t)b->cell[i] + 1;
		if (b->bits) {
			size_t k = b->cellbase[b->strip[i]] + b->cell[i];
			b->bits[k >> 6] |= (uint64_t)1 << (k & 63);
		}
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

/* Queue the ray of cell j of strip s (global index) of facet f from the
 * plan's origin o_l. */
static inline void batch_add_o(struct batch *b, size_t f, size_t s, unsigned j, const float o_l[3],
			       uint8_t guard)
{
	int lane = umb_occ_packet_add(&b->pk, o_l, INFINITY);
	b->guard[lane] = guard;
	b->facet[lane] = (uint32_t)f;
	b->strip[lane] = s;
	b->cell[lane] = j;
	if (b->pk.n == UMB_PACKET)
		batch_flush(b);
}

/* Queue the ray of cell j of strip s (global index) of facet f, from the
 * cell centroid A + si e1 + ti e2 moved by off_b. */
static inline void batch_add_g(struct batch *b, size_t f, size_t s, unsigned j, const double A[3],
			       const double e1[3], const double e2[3], double si, double ti,
			       const double off_b[3], uint8_t guard)
{
	float o_l[3];
	cell_origin(b->scene, A, e1, e2, si, ti, off_b, o_l);
	batch_add_o(b, f, s, j, o_l, guard);
}

static inline void batch_add(struct batch *b, size_t f, size_t s, unsigned j, const double A[3],
			     const double e1[3], const double e2[3], double si, double ti,
			     const double off_b[3])
{
	batch_add_g(b, f, s, j, A, e1, e2, si, ti, off_b, 0);
}

void umb_illum_queue_cells(struct batch *b, size_t f, const struct layout *lay, const double e1[3],
			   const double e2[3], const double off[3], unsigned i, unsigned j0,
			   unsigned j1)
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
		umb_illum_queue_cells(b, f, lay, e1, e2, off, i, 0, strip_cells(lay, i) - 1);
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

/* umb_illum_ray_origins: a cell centroid -> its ray origin, as batch_add */
struct origins {
	const struct umb_scene *scene;
	const double *off;
	void (*add)(void *ctx, const float org_l[3]);
	void *ctx;
};

static void origin_of_cell(void *ctx, const double p_b[3], double w)
{
	const struct origins *o = ctx;
	double org[3];
	float o_l[3];
	(void)w;
	for (int q = 0; q < 3; q++)
		org[q] = p_b[q] + o->off[q]; /* the arithmetic of cell_origin() */
	umb_scene_to_local(o->scene, org, o_l);
	if (o->add)
		o->add(o->ctx, o_l);
}

size_t umb_illum_ray_origins(const struct umb_scene *scene, const double u[3], double spacing_m,
			     void (*add)(void *ctx, const float org_l[3]), void *ctx)
{
	const struct umb_mesh *m = scene->mesh;
	size_t n = 0;
	if (!(spacing_m > 0.0) || !isfinite(spacing_m))
		spacing_m = umb_illum_default_spacing(scene);
	for (size_t f = 0; f < m->n_facets; f++) {
		double off[3];
		if (!(umb_v3_dot(m->normals + 3 * f, u) > 0.0))
			continue;
		umb_v3_scale(off, m->normals + 3 * f, scene->eps_m);
		struct origins o = { scene, off, add, ctx };
		n += umb_illum_facet_cells(m, f, spacing_m, origin_of_cell, &o);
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
	free(ty->lay);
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

/* Set bits of x: inline (without -mpopcnt, __builtin_popcountll is a
 * libgcc call, ~1.4 % of an adaptive table's CPU time on HST). */
static inline unsigned popcount64(uint64_t x)
{
#if defined(__POPCNT__)
	return (unsigned)__builtin_popcountll(x);
#else
	x = x - ((x >> 1) & 0x5555555555555555ull);
	x = (x & 0x3333333333333333ull) + ((x >> 2) & 0x3333333333333333ull);
	x = (x + (x >> 4)) & 0x0F0F0F0F0F0F0F0Full;
	return (unsigned)((x * 0x0101010101010101ull) >> 56);
#endif
}

/* Bits of word w inside the cell range [k0, k1) (k1 > k0). */
static inline uint64_t word_mask(size_t w, size_t k0, size_t k1)
{
	uint64_t mask = ~(uint64_t)0;
	if (w == k0 >> 6)
		mask &= ~(uint64_t)0 << (k0 & 63);
	if (w == (k1 - 1) >> 6 && (k1 & 63))
		mask &= ~(uint64_t)0 >> (64 - (k1 & 63));
	return mask;
}

/* Guard lattices of umb_illum_compute_prior (see umb_illum_plan): on a
 * facet whose cells the corners do not all agree on, every G-th strip and
 * cell with G = min(guard_rel x longest edge / spacing, EDGE_MAX); on a
 * facet they agree on wholly, G = guard_rel x longest edge / spacing, and
 * only on facets of at least WHOLE_MIN cells.  EDGE_MAX 5 since the
 * compact cells (HST 1-degree region of docs/physics.md, TOL 0.5, 4-degree
 * coarse cells, against exact shadows): 3 traced 24,052 rays per direction,
 * 2.3e-3 / 5.5e-4 of max|F| (max / RMS); 4 20,374, 2.7e-3 / 6.1e-4; 5
 * 18,803, 2.8e-3 / 6.2e-4; the uniform default 4.8e-3 / 1.07e-3.  7 since
 * the kept 2-degree grid (tablegen_adaptive.c): region 5 15,754, 2.88e-3 /
 * 5.95e-4; 7 14,493, 2.88e-3 / 6.16e-4; 10 13,743, 2.85e-3 / 6.17e-4;
 * whole 1-degree sphere (200 nodes) 5 15,141, 2.16e-3 / 4.89e-4; 7
 * 13,744, 2.16e-3 / 5.09e-4 (uniform 4.70e-3 / 8.08e-4). */
#define ILLUM_GUARD_EDGE_MAX 7u
#define ILLUM_GUARD_WHOLE_MIN 64u

/* Most bytes of ray origins one plan may hold. */
#define MAX_PLAN_BYTES ((size_t)1 << 31)

/* The compact cells of an adaptive table's plan (see umb_illum_plan):
 * strip i of facet ABC (BC its longest edge) as above, cut into its n
 * cells by lines perpendicular to BC, evenly spaced over the strip's
 * extent along BC (the width of its base, u = (i+1)/m, so n = strip_cells
 * as before).  In the plane: x along BC from B, y towards A. */
struct slab_frame {
	const double *b;
	double ex[3], ey[3];
	double xa, ya, len; /* A = (xa, ya), C = (len, 0) */
};

static void slab_frame_of(const struct layout *lay, struct slab_frame *sf)
{
	double bc[3], ba[3], t[3];
	sf->b = lay->b;
	umb_v3_sub(bc, lay->c, lay->b);
	umb_v3_sub(ba, lay->a, lay->b);
	sf->len = umb_v3_normalize(sf->ex, bc);
	sf->xa = umb_v3_dot(ba, sf->ex);
	umb_v3_scale(t, sf->ex, sf->xa);
	umb_v3_sub(t, ba, t);
	sf->ya = umb_v3_normalize(sf->ey, t);
}

/* Clip polygon p (n corners, n <= 6) to x >= x0 (side > 0) or x <= x0
 * (side < 0) into q; returns its corners. */
static int clip_x(const double (*p)[2], int n, double x0, double side, double (*q)[2])
{
	int k = 0;
	for (int i = 0; i < n; i++) {
		const double *a = p[i], *c = p[(i + 1) % n];
		double da = side * (a[0] - x0), dc = side * (c[0] - x0);
		if (da >= 0) {
			q[k][0] = a[0];
			q[k][1] = a[1];
			k++;
		}
		if ((da > 0 && dc < 0) || (da < 0 && dc > 0)) {
			double t = da / (da - dc);
			q[k][0] = x0;
			q[k][1] = a[1] + t * (c[1] - a[1]);
			k++;
		}
	}
	return k;
}

/* Area and centroid (body frame) of cell j of strip i (of m, n cells). */
static void slab_cell(const struct slab_frame *sf, unsigned m, unsigned i, unsigned n, unsigned j,
		      double *area, double c[3])
{
	double u0 = (double)i / m, u1 = (double)(i + 1) / m;
	/* the strip: P(u) = A + u (B - A), Q(u) = A + u (C - A) */
	double p[4][2] = { { sf->xa * (1 - u0), sf->ya * (1 - u0) },
			   { sf->xa * (1 - u1), sf->ya * (1 - u1) },
			   { sf->xa + u1 * (sf->len - sf->xa), sf->ya * (1 - u1) },
			   { sf->xa + u0 * (sf->len - sf->xa), sf->ya * (1 - u0) } };
	double x_lo = sf->xa * (1 - u1), w = u1 * sf->len / n;
	double x0 = x_lo + w * j, x1 = j + 1 == n ? x_lo + u1 * sf->len : x_lo + w * (j + 1);
	double q1[8][2], q2[8][2];
	int k1 = clip_x((const double (*)[2])p, 4, x0, 1.0, q1);
	int k2 = clip_x((const double (*)[2])q1, k1, x1, -1.0, q2);
	double s = 0, sx = 0, sy = 0;
	for (int t = 1; t + 1 < k2; t++) {
		double a2 = (q2[t][0] - q2[0][0]) * (q2[t + 1][1] - q2[0][1]) -
			    (q2[t][1] - q2[0][1]) * (q2[t + 1][0] - q2[0][0]);
		s += a2;
		sx += a2 * (q2[0][0] + q2[t][0] + q2[t + 1][0]);
		sy += a2 * (q2[0][1] + q2[t][1] + q2[t + 1][1]);
	}
	double x, y;
	if (s != 0) {
		x = sx / (3 * s);
		y = sy / (3 * s);
	} else { /* a cell of no area (a degenerate facet): its slab's middle on the base */
		x = 0.5 * (x0 + x1);
		y = sf->ya * (1 - 0.5 * (u0 + u1));
	}
	*area = 0.5 * fabs(s);
	for (int q = 0; q < 3; q++)
		c[q] = sf->b[q] + x * sf->ex[q] + y * sf->ey[q];
}

/* Lit fraction and lit centroid of partly lit facet f of a plan's mask
 * from the lit bits of its cells: over each run of consecutive lit cells
 * (found word by word from the bits' changes) the difference of the
 * plan's prefix sums of the cells' areas and area moments (pre), so the
 * cost follows the shadow edges, not the cells; the same sums whatever
 * order the rays came back in. */
static void plan_result(const struct umb_illum_plan *pl, const uint64_t *bits, size_t f,
			double *fraction, double centroid[3])
{
	const size_t k0 = pl->cell0[f], k1 = pl->cell0[f + 1];
	const double (*pre)[4] = pl->pre + f; /* pre[k]: the sums over cells k0 .. k - 1 */
	double s[4] = { 0, 0, 0, 0 };
	uint64_t carry = 0; /* the lit bit of the cell before the word */
	size_t start = 0;
	for (size_t w = k0 >> 6; w <= (k1 - 1) >> 6; w++) {
		uint64_t L = bits[w] & word_mask(w, k0, k1);
		uint64_t X = L ^ (L << 1 | carry); /* a run starts (bit lit) or ends (not) */
		carry = L >> 63;
		while (X) {
			unsigned q = (unsigned)__builtin_ctzll(X);
			size_t k = w * 64 + q;
			X &= X - 1;
			if (L >> q & 1) {
				start = k;
			} else {
				for (int i = 0; i < 4; i++)
					s[i] += pre[k][i] - pre[start][i];
			}
		}
	}
	if (carry) /* a run up to the last cell, k1 at a word's start (else it ended above) */
		for (int i = 0; i < 4; i++)
			s[i] += pre[k1][i] - pre[start][i];
	double a_all = pre[k1][0];
	*fraction = a_all > 0 ? s[0] / a_all : 0.0;
	for (int q = 0; q < 3; q++)
		centroid[q] = s[0] > 0 ? pl->lay[f].a[q] + s[1 + q] / s[0] : pl->cell_c[k0][q];
}

/* Facets whose fan cells would be longer than this many spacings get
 * compact cells in a plan (see umb_illum_plan).  Measured (projected lit
 * area against exact shadows, 80 directions at the default spacing, all
 * cells traced): HST RMS 0.062 m^2 against the fan cells' 0.125 with 2,
 * 0.115 with 4, 0.107 with 16 (its cylinder's facets, 2-4 spacings per
 * strip, gain most); Kepler 0.00250 against 0.00223 and sat.obj 0.00100
 * against 0.00091 with 2 (their shadow edges run along the long facets,
 * where the needles are as fine as compact cells). */
#define ILLUM_COMPACT_ELONGATION 2.0

void umb_illum_plan_free(struct umb_illum_plan *p)
{
	if (!p)
		return;
	free(p->cell0);
	free(p->strip0);
	free(p->strip_k0);
	free(p->lay);
	free(p->org_l);
	free(p->cell_area);
	free(p->cells_area);
	free(p->pre);
	free(p->cell_c);
	free(p->compact);
	free(p->guard);
	free(p->n_guard);
	free(p->guard_w);
	free(p->n_guard_w);
	free(p);
}

enum umb_status umb_illum_plan_new(const struct umb_scene *scene, double spacing_m, double guard_rel,
				   struct umb_illum_plan **out, struct umb_err *err)
{
	const struct umb_mesh *m = scene->mesh;
	const size_t nf = m->n_facets;
	size_t nc = 0, ns = 0, bytes;
	if (!(spacing_m > 0.0) || !isfinite(spacing_m) || !(guard_rel > 0.0) || !isfinite(guard_rel))
		return umb_err_set(err, UMB_ERR_INVALID, "illumination: bad spacing or guard step");
	struct umb_illum_plan *p = calloc(1, sizeof *p);
	if (!p)
		goto nomem;
	p->nf = nf;
	p->spacing_m = spacing_m;
	p->cell0 = malloc((nf + 1) * sizeof *p->cell0);
	p->strip0 = malloc((nf + 1) * sizeof *p->strip0);
	p->lay = malloc((nf ? nf : 1) * sizeof *p->lay);
	p->n_guard = calloc(nf ? nf : 1, sizeof *p->n_guard);
	p->n_guard_w = calloc(nf ? nf : 1, sizeof *p->n_guard_w);
	if (!p->cell0 || !p->strip0 || !p->lay || !p->n_guard || !p->n_guard_w)
		goto nomem;
	for (size_t f = 0; f < nf; f++) {
		layout_of(m, f, spacing_m, &p->lay[f]);
		p->cell0[f] = nc;
		p->strip0[f] = ns;
		nc += facet_cells(&p->lay[f]); /* < 2^24 per facet: no overflow below 2^40 facets */
		ns += p->lay[f].m;
	}
	p->cell0[nf] = nc;
	p->strip0[nf] = ns;
	p->n_cells = nc;
	p->n_strips = ns;
	if (!umb_mul3_size(nc, 3, sizeof *p->org_l, &bytes) || bytes > MAX_PLAN_BYTES) {
		umb_illum_plan_free(p);
		return umb_err_set(err, UMB_ERR_RANGE,
				   "illumination: %zu sample cells need more than 2 GiB of ray origins "
				   "(use a larger spacing)", nc);
	}
	p->org_l = malloc(bytes ? bytes : 1);
	p->cell_area = malloc((nc ? nc : 1) * sizeof *p->cell_area);
	p->cells_area = calloc(nf ? nf : 1, sizeof *p->cells_area);
	p->pre = malloc((nc + nf + 1) * sizeof *p->pre);
	p->cell_c = malloc((nc ? nc : 1) * sizeof *p->cell_c);
	p->compact = malloc(nf ? nf : 1);
	p->strip_k0 = malloc((ns + 1) * sizeof *p->strip_k0);
	p->guard = calloc((nc + 63) / 64 + 1, sizeof *p->guard);
	p->guard_w = calloc((nc + 63) / 64 + 1, sizeof *p->guard_w);
	if (!p->org_l || !p->cell_area || !p->cells_area || !p->pre || !p->cell_c || !p->compact || !p->strip_k0 || !p->guard ||
	    !p->guard_w)
		goto nomem;
	for (size_t f = 0; f < nf; f++) {
		const struct layout *lay = &p->lay[f];
		double e1[3], e2[3], off[3];
		struct slab_frame sf = { 0 };
		size_t k = p->cell0[f];
		double gd = floor(guard_rel * lay->cells_per_u);
		unsigned gw = gd < 1 ? 1 : gd > 65536 ? 65536 : (unsigned)gd;
		unsigned ge = gw < ILLUM_GUARD_EDGE_MAX ? gw : ILLUM_GUARD_EDGE_MAX;
		int whole = p->cell0[f + 1] - p->cell0[f] >= ILLUM_GUARD_WHOLE_MIN;
		umb_v3_sub(e1, lay->b, lay->a);
		umb_v3_sub(e2, lay->c, lay->a);
		umb_v3_scale(off, m->normals + 3 * f, scene->eps_m);
		slab_frame_of(lay, &sf);
		/* the fan cells' length: a side from A over the strips, against the spacing */
		double d_ab[3], d_ac[3];
		umb_v3_sub(d_ab, lay->b, lay->a);
		umb_v3_sub(d_ac, lay->c, lay->a);
		double ab = umb_v3_norm(d_ab), ac = umb_v3_norm(d_ac);
		p->compact[f] = fmax(ab, ac) / lay->m > ILLUM_COMPACT_ELONGATION * spacing_m;
		const double mm = (double)lay->m * lay->m;
		for (unsigned i = 0; i < lay->m; i++) {
			unsigned n = strip_cells(lay, i);
			double U = strip_u(i, lay->m);
			p->strip_k0[p->strip0[f] + i] = k;
			for (unsigned j = 0; j < n; j++, k++) {
				if (p->compact[f]) {
					double o[3];
					slab_cell(&sf, lay->m, i, n, j, &p->cell_area[k], p->cell_c[k]);
					umb_v3_add(o, p->cell_c[k], off);
					umb_scene_to_local(scene, o, p->org_l + 3 * k);
				} else { /* the cells and rays of umb_illum_compute */
					double si, ti;
					cell_st(U, n, j, &si, &ti);
					cell_origin(scene, lay->a, e1, e2, si, ti, off, p->org_l + 3 * k);
					p->cell_area[k] = m->areas[f] * (2.0 * i + 1.0) / (mm * n);
					for (int q = 0; q < 3; q++)
						p->cell_c[k][q] = lay->a[q] + si * e1[q] + ti * e2[q];
				}
				/* lattices centred on the middle strip and cell */
				if (i % ge == ((lay->m - 1) / 2) % ge && j % ge == ((n - 1) / 2) % ge) {
					p->guard[k >> 6] |= (uint64_t)1 << (k & 63);
					p->n_guard[f]++;
				}
				if (whole && i % gw == ((lay->m - 1) / 2) % gw && j % gw == ((n - 1) / 2) % gw) {
					p->guard_w[k >> 6] |= (uint64_t)1 << (k & 63);
					p->n_guard_w[f]++;
				}
			}
		}
	}
	p->strip_k0[ns] = nc;
	/* each facet's cell areas summed once, in cell order; the prefix sums
	 * of the areas and the area moments about A (plan_result) */
	for (size_t f = 0; f < nf; f++) {
		double (*pre)[4] = p->pre + f, acc[4] = { 0, 0, 0, 0 };
		for (size_t k = p->cell0[f]; k < p->cell0[f + 1]; k++) {
			double a = p->cell_area[k];
			for (int i = 0; i < 4; i++)
				pre[k][i] = acc[i];
			p->cells_area[f] += a;
			acc[0] += a;
			for (int q = 0; q < 3; q++)
				acc[1 + q] += a * (p->cell_c[k][q] - p->lay[f].a[q]);
		}
		for (int i = 0; i < 4; i++)
			pre[p->cell0[f + 1]][i] = acc[i];
	}
	*out = p;
	return UMB_OK;
nomem:
	umb_illum_plan_free(p);
	return umb_err_set(err, UMB_ERR_NOMEM, "illumination: out of memory for the cells of %zu facets",
			   nf);
}


/* Queue every cell of front-facing facet f from the plan's origins (the
 * rays of sample_facet). */
static void sample_facet_plan(struct batch *b, size_t f)
{
	const struct umb_illum_plan *pl = b->plan;
	for (size_t s = pl->strip0[f]; s < pl->strip0[f + 1]; s++)
		for (size_t k = pl->strip_k0[s]; k < pl->strip_k0[s + 1]; k++)
			batch_add_o(b, f, s, (unsigned)(k - pl->strip_k0[s]), pl->org_l + 3 * k, 0);
}

/* Facet f from the prior (see umb_illum_compute_prior): cells every corner
 * agrees on are tallied (lit) or skipped (shadowed) without a ray, except
 * the guard cells, which are traced and checked; the rest is traced.  A
 * facet every corner sees wholly lit (or wholly shadowed) takes its count
 * at once: unless a guard disagrees (then it is sampled whole) it ends
 * lit (shadowed) as a whole, so its strips need no tallies.  Returns the
 * cells decided without a ray. */
static size_t prior_facet(struct batch *b, const struct umb_illum_prior *pr, size_t f)
{
	const struct umb_illum_plan *pl = b->plan;
	struct tally *ty = b->ty;
	const size_t k0 = pl->cell0[f], k1 = pl->cell0[f + 1];
	int all_lit = 1, none_lit = 1;
	for (size_t w = k0 >> 6; w <= (k1 - 1) >> 6 && (all_lit || none_lit); w++) {
		uint64_t mask = word_mask(w, k0, k1), a = ~(uint64_t)0, o = 0;
		for (unsigned c = 0; c < pr->n; c++) {
			a &= pr->lit[c][w];
			o |= pr->lit[c][w];
		}
		all_lit &= (a & mask) == mask;
		none_lit &= (o & mask) == 0;
	}
	if (all_lit || none_lit) {
		const uint8_t flag = all_lit ? 2 : 1;
		if (all_lit)
			ty->count[f] += (double)(k1 - k0 - pl->n_guard_w[f]);
		if (all_lit && b->record) /* every bit (cleared again if a guard disagrees) */
			for (size_t w = k0 >> 6; w <= (k1 - 1) >> 6; w++)
				b->bits[w] |= word_mask(w, k0, k1);
		for (size_t s = pl->strip0[f]; pl->n_guard_w[f] && s < pl->strip0[f + 1]; s++) {
			size_t ks = pl->strip_k0[s], ke = pl->strip_k0[s + 1];
			for (size_t w = ks >> 6; w <= (ke - 1) >> 6; w++) {
				uint64_t G = pl->guard_w[w] & word_mask(w, ks, ke);
				while (G) {
					size_t k = w * 64 + (unsigned)__builtin_ctzll(G);
					G &= G - 1;
					batch_add_o(b, f, s, (unsigned)(k - ks), pl->org_l + 3 * k, flag);
				}
			}
		}
		return k1 - k0 - pl->n_guard_w[f];
	}
	uint64_t lit_f = 0;
	size_t traced = 0;
	if (pl->compact[f]) {
		/* compact cells: plan_result sums the bits; strips need no tallies,
		 * so the facet's words are walked once (not per strip) */
		size_t s = pl->strip0[f];
		for (size_t w = k0 >> 6; w <= (k1 - 1) >> 6; w++) {
			uint64_t mask = word_mask(w, k0, k1), a = ~(uint64_t)0, o = 0;
			for (unsigned c = 0; c < pr->n; c++) {
				a &= pr->lit[c][w];
				o |= pr->lit[c][w];
			}
			uint64_t G = pl->guard[w] & mask;
			uint64_t L = a & mask & ~G, T = ((o & ~a) | G) & mask;
			b->bits[w] |= L;
			lit_f += popcount64(L);
			while (T) {
				unsigned q = (unsigned)__builtin_ctzll(T);
				uint64_t bit = (uint64_t)1 << q;
				size_t k = w * 64 + q;
				T &= T - 1;
				while (pl->strip_k0[s + 1] <= k)
					s++;
				uint8_t flag = !(G & bit) ? 0 : (a & bit) ? 2 : (o & bit) ? 0 : 1;
				batch_add_o(b, f, s, (unsigned)(k - pl->strip_k0[s]), pl->org_l + 3 * k, flag);
				traced++;
			}
		}
		ty->count[f] += (double)lit_f;
		return k1 - k0 - traced;
	}
	static const uint64_t bitm[6] = { 0xAAAAAAAAAAAAAAAAull, 0xCCCCCCCCCCCCCCCCull,
					  0xF0F0F0F0F0F0F0F0ull, 0xFF00FF00FF00FF00ull,
					  0xFFFF0000FFFF0000ull, 0xFFFFFFFF00000000ull };
	for (size_t s = pl->strip0[f]; s < pl->strip0[f + 1]; s++) {
		size_t ks = pl->strip_k0[s], ke = pl->strip_k0[s + 1];
		uint64_t lit = 0, odd = 0;
		for (size_t w = ks >> 6; w <= (ke - 1) >> 6; w++) {
			uint64_t mask = word_mask(w, ks, ke), a = ~(uint64_t)0, o = 0;
			for (unsigned c = 0; c < pr->n; c++) {
				a &= pr->lit[c][w];
				o |= pr->lit[c][w];
			}
			uint64_t G = pl->guard[w] & mask;
			/* decided lit: every corner lit, not a guard; traced: the
			 * corners disagree, or a guard */
			uint64_t L = a & mask & ~G, T = ((o & ~a) | G) & mask;
			b->bits[w] |= L; /* for plan_result */
			/* j of bit q of word w: w * 64 + q - ks */
			int64_t base = (int64_t)(w * 64) - (int64_t)ks;
			uint64_t cnt = (uint64_t)popcount64(L), pos = 0;
			if (cnt)
				for (int q = 0; q < 6; q++)
					pos += (uint64_t)popcount64(L & bitm[q]) << q;
			lit += cnt;
			/* sum of 2j + 1 over the lit bits */
			odd += 2 * (pos + (uint64_t)((int64_t)cnt * base)) + cnt;
			while (T) {
				unsigned q = (unsigned)__builtin_ctzll(T);
				uint64_t bit = (uint64_t)1 << q;
				T &= T - 1;
				/* a guard predicts what the corners agree on */
				uint8_t flag = !(G & bit) ? 0 : (a & bit) ? 2 : (o & bit) ? 0 : 1;
				batch_add_o(b, f, s, (unsigned)(base + (int64_t)q), pl->org_l + 3 * (w * 64 + q),
					    flag);
				traced++;
			}
		}
		lit_f += lit;
		ty->lit[s] += lit;
		ty->odd[s] += odd;
	}
	ty->count[f] += (double)lit_f; /* whole numbers: exact in any order */
	return k1 - k0 - traced;
}

static enum umb_status compute_core(const struct umb_scene *scene, const double dir[3],
				    double spacing_m, enum umb_illum_method method,
				    const struct umb_illum_plan *plan,
				    const struct umb_illum_prior *prior, uint64_t *bits_lit,
				    struct umb_illum *il, struct umb_err *err);

enum umb_status umb_illum_compute_method(const struct umb_scene *scene, const double dir[3],
					 double spacing_m, enum umb_illum_method method,
					 struct umb_illum *il, struct umb_err *err)
{
	return compute_core(scene, dir, spacing_m, method, NULL, NULL, NULL, il, err);
}

enum umb_status umb_illum_compute_prior(const struct umb_scene *scene, const double dir[3],
					const struct umb_illum_plan *plan,
					const struct umb_illum_prior *prior, uint64_t *bits_lit,
					struct umb_illum *il, struct umb_err *err)
{
	if (!scene || !plan || plan->nf != scene->mesh->n_facets ||
	    (prior && !(prior->n >= 1 && prior->n <= 4)))
		return umb_err_set(err, UMB_ERR_INVALID, "illumination: bad plan, prior or bit outputs");
	return compute_core(scene, dir, plan->spacing_m,
			    bits_lit && !prior ? UMB_ILLUM_REGULAR : UMB_ILLUM_CULLED,
			    plan, prior, bits_lit, il, err);
}

/* plan: NULL, or the cells of an adaptive table (umb_illum_compute_prior),
 * whose layouts, strip numbering and ray origins are then used. */
static enum umb_status compute_core(const struct umb_scene *scene, const double dir[3],
				    double spacing_m, enum umb_illum_method method,
				    const struct umb_illum_plan *plan,
				    const struct umb_illum_prior *prior, uint64_t *bits_lit,
				    struct umb_illum *il, struct umb_err *err)
{
	const struct umb_mesh *m;
	double u[3];
	float u_f[3];
	struct batch *b;
	struct cull *cu = NULL;
	struct tally ty = { 0 };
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
	/* with a plan, its strip numbering (every facet's strips) and layouts */
	ty.strip0 = plan ? NULL : malloc((nf + 1) * sizeof(size_t));
	ty.cells = malloc((nf ? nf : 1) * sizeof(size_t));
	ty.lay = plan ? NULL : malloc((nf ? nf : 1) * sizeof *ty.lay);
	/* with a plan, the front-facing facets in increasing order: the loops
	 * below walk them without a branch per facet on its side (which
	 * mispredicts about every other facet) */
	size_t *front = plan ? malloc((nf ? nf : 1) * sizeof *front) : NULL, n_front = 0;
	if ((!plan && (!ty.strip0 || !ty.lay)) || !ty.cells || (plan && !front)) {
		free(front);
		tally_free(&ty);
		return umb_err_set(err, UMB_ERR_NOMEM, "out of memory for the mask of %zu facets", nf);
	}
	/* refuse a spacing that would take hours rather than start the work */
	double total = 0.0;
	for (size_t f = 0; plan && f < nf; f++) {
		size_t fr = umb_v3_dot(m->normals + 3 * f, u) > 0.0;
		size_t c = fr * (plan->cell0[f + 1] - plan->cell0[f]);
		unsigned ms = fr ? plan->lay[f].m : 0;
		ty.cells[f] = c;
		front[n_front] = f;
		n_front += fr;
		total += (double)c;
		n_cull += c >= min_cells && c > 0;
		mmax = ms > mmax ? ms : mmax;
	}
	for (size_t f = 0; !plan && f < nf; f++) {
		ty.cells[f] = 0;
		ty.strip0[f] = n_strips;
		if (umb_v3_dot(m->normals + 3 * f, u) > 0.0) {
			const struct layout *lay = &ty.lay[f];
			layout_of(m, f, spacing_m, &ty.lay[f]);
			ty.cells[f] = facet_cells(lay);
			total += (double)ty.cells[f];
			n_cull += ty.cells[f] >= min_cells;
			n_strips += lay->m;
			mmax = lay->m > mmax ? lay->m : mmax;
		}
	}
	if (plan) {
		ty.strip0 = plan->strip0;
		ty.lay = plan->lay;
		n_strips = plan->n_strips;
	} else {
		ty.strip0[nf] = n_strips;
	}
	if (total > MAX_RAYS) {
		if (plan)
			ty.strip0 = NULL, ty.lay = NULL;
		free(front);
		tally_free(&ty);
		return umb_err_set(err, UMB_ERR_RANGE,
				   "illumination spacing %g m would cast %.3g rays for one direction "
				   "(limit %.0e): use a larger spacing", spacing_m, total, MAX_RAYS);
	}
	ty.lit = calloc(n_strips ? n_strips : 1, sizeof(uint64_t));
	ty.odd = calloc(n_strips ? n_strips : 1, sizeof(uint64_t));
	/* batch holds a 64-byte aligned packet */
	b = aligned_alloc(64, (sizeof *b + 63) / 64 * 64);
	uint8_t *bad = plan ? calloc(nf ? nf : 1, 1) : NULL;
	/* with a plan, the lit bit of every cell of this direction: bits_lit
	 * (a coarse node keeps them), else our own */
	const size_t n_words = plan ? (plan->n_cells + 63) / 64 : 0;
	uint64_t *bits_own = plan && !bits_lit ? malloc((n_words ? n_words : 1) * sizeof *bits_own) : NULL;
	if (!b || !ty.lit || !ty.odd || (plan && !bad) || (plan && !bits_lit && !bits_own)) {
		free(b);
		free(bad);
		free(bits_own);
		free(front);
		if (plan)
			ty.strip0 = NULL, ty.lay = NULL;
		tally_free(&ty);
		return umb_err_set(err, UMB_ERR_NOMEM, "out of memory for the mask of %zu facets", nf);
	}
	memset(b, 0, sizeof *b);
	size_t n_decided = 0;
	if (plan) {
		b->plan = plan;
		b->cellbase = plan->strip_k0;
		b->bad = bad;
		b->bits = bits_lit ? bits_lit : bits_own;
		b->record = prior && bits_lit;
		memset(b->bits, 0, n_words * sizeof *b->bits);
	}
	int culling = method != UMB_ILLUM_REGULAR && n_cull > 0 && !prior; /* a prior decides alone */
	if (culling && !(cu = umb_cull_new(scene, u, mmax, n_cull > CULL_SCAN_MAX))) {
		free(b);
		free(bad);
		free(bits_own);
		free(front);
		if (plan)
			ty.strip0 = NULL, ty.lay = NULL;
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

	/* the facets to walk: with a plan the front-facing ones (the others
	 * back-facing from the start), else all */
	const size_t n_walk = plan ? n_front : nf;
	if (plan)
		memset(il->cls, UMB_FACET_BACK, nf);
	fp = umb_fp_enter();
	for (size_t i = 0; i < n_walk; i++) {
		const size_t f = plan ? front[i] : i;
		if (ty.cells[f] == 0) {
			il->cls[f] = UMB_FACET_BACK;
			continue;
		}
		il->cls[f] = UMB_FACET_LIT; /* provisional, settled below */
		if (prior) {
			/* at a corner it faces away from, its cells are not lit (bits 0):
			 * the facet is taken like any other (a face turning away is
			 * lit at no corner, then the corners disagree wherever it is
			 * lit at one) */
			n_decided += prior_facet(b, prior, f);
			continue;
		}
		if (!culling || ty.cells[f] < min_cells || umb_cull_facet(cu, b, f, &ty.lay[f])) {
			if (plan)
				sample_facet_plan(b, f);
			else
				sample_facet(b, f, &ty.lay[f]);
		}
	}
	batch_flush(b);
	if (prior) {
		/* a guard that disagrees with the corners: the facet is sampled whole */
		size_t redo = 0;
		for (size_t i = 0; i < n_front; i++) {
			const size_t f = front[i];
			if (!bad[f])
				continue;
			ty.count[f] = 0;
			for (unsigned t = 0; t < ty.lay[f].m; t++) {
				ty.lit[ty.strip0[f] + t] = 0;
				ty.odd[ty.strip0[f] + t] = 0;
			}
			const size_t k0 = plan->cell0[f], k1 = plan->cell0[f + 1];
			for (size_t w = k0 >> 6; w <= (k1 - 1) >> 6; w++)
				b->bits[w] &= ~word_mask(w, k0, k1);
			redo++;
		}
		if (redo) {
			b->bad = NULL; /* no guards queued now */
			for (size_t i = 0; i < n_front; i++)
				if (bad[front[i]])
					sample_facet_plan(b, front[i]);
			batch_flush(b);
			/* the decided cells of those facets were traced after all */
		}
	}
	umb_fp_leave(fp);
	umb_cull_free(cu);

	if (plan && nf) /* the back-facing facets' centroids */
		memcpy(il->lit_centroid, m->centroids, 3 * nf * sizeof *il->lit_centroid);
	for (size_t i = 0; i < n_walk; i++) {
		const size_t f = plan ? front[i] : i;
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
		} else if (plan && plan->compact[f]) {
			plan_result(plan, b->bits, f, &il->lit_fraction[f], c);
		} else {
			facet_result(&ty, f, &ty.lay[f], &il->lit_fraction[f], c);
		}
	}
	umb_v3_copy(il->dir, u);
	il->spacing_m = spacing_m;
	il->rays = (size_t)total;
	il->rays_traced = b->rays;
	il->decided = n_decided;
	free(b);
	free(bad);
	free(bits_own);
	free(front);
	if (plan)
		ty.strip0 = NULL, ty.lay = NULL;
	tally_free(&ty);
	return UMB_OK;
}

enum umb_status umb_illum_compute_many(const struct umb_scene *scene, size_t n_dirs,
				       const double (*dirs)[3], double spacing_m,
				       struct umb_illum *il, struct umb_err *err)
{
	return umb_illum_compute_many_shadows(scene, n_dirs, dirs, spacing_m, UMB_SHADOWS_SAMPLED,
					      il, err);
}

enum umb_status umb_illum_compute_many_shadows(const struct umb_scene *scene, size_t n_dirs,
					       const double (*dirs)[3], double spacing_m,
					       enum umb_illum_shadows shadows, struct umb_illum *il,
					       struct umb_err *err)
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
		enum umb_status s =
			umb_illum_compute_shadows(scene, dirs[d], spacing_m, shadows, &il[d], &e);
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
