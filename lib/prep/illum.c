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
 */
#include "illum_internal.h"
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

/* Queue the ray of cell j of strip s (global index) of facet f, from the
 * cell centroid A + si e1 + ti e2 moved by off_b. */
static inline void batch_add_g(struct batch *b, size_t f, size_t s, unsigned j, const double A[3],
			       const double e1[3], const double e2[3], double si, double ti,
			       const double off_b[3], uint8_t guard)
{
	float o_l[3];
	int lane;

	cell_origin(b->scene, A, e1, e2, si, ti, off_b, o_l);
	lane = umb_occ_packet_add(&b->pk, o_l, INFINITY);
	b->guard[lane] = guard;
	b->facet[lane] = (uint32_t)f;
	b->strip[lane] = s;
	b->cell[lane] = j;
	if (b->pk.n == UMB_PACKET)
		batch_flush(b);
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

void umb_illum_cell_offsets(const struct umb_mesh *m, double spacing_m, size_t *cell0)
{
	size_t n = 0;
	for (size_t f = 0; f < m->n_facets; f++) {
		struct layout lay;
		cell0[f] = n;
		layout_of(m, f, spacing_m, &lay);
		n += facet_cells(&lay);
	}
	cell0[m->n_facets] = n;
}

static inline int bit_at(const uint64_t *b, size_t k)
{
	return (int)((b[k >> 6] >> (k & 63)) & 1u);
}

/* 1 when every corner has every cell of [k0, k1) lit (want 1) or none lit
 * (want 0). */
static int range_uniform(const struct umb_illum_prior *pr, size_t k0, size_t k1, int want)
{
	for (size_t w = k0 >> 6; w <= (k1 - 1) >> 6; w++) {
		uint64_t mask = ~(uint64_t)0;
		if (w == k0 >> 6)
			mask &= ~(uint64_t)0 << (k0 & 63);
		if (w == (k1 - 1) >> 6 && (k1 & 63))
			mask &= ~(uint64_t)0 >> (64 - (k1 & 63));
		for (unsigned c = 0; c < pr->n; c++) {
			uint64_t v = pr->lit[c][w] & mask;
			if (want ? v != mask : v != 0)
				return 0;
		}
	}
	return 1;
}

/* Facet f from the prior (see umb_illum_compute_prior): cells every corner
 * agrees on are tallied (lit) or skipped (shadowed) without a ray, except
 * the guard lattice, which is traced and checked; the rest is traced.
 * Returns the cells decided without a ray. */
static size_t prior_facet(struct batch *b, const struct umb_illum_prior *pr, size_t f,
			  const struct layout *lay)
{
	const struct umb_mesh *m = b->scene->mesh;
	struct tally *ty = b->ty;
	double e1[3], e2[3], off[3];
	size_t decided = 0, k = pr->cell0[f];
	double gd = floor(pr->guard_rel * lay->cells_per_u);
	unsigned g = gd < 1 ? 1 : gd > 65536 ? 65536 : (unsigned)gd;
	unsigned gi = ((lay->m - 1) / 2) % g;
	umb_v3_sub(e1, lay->b, lay->a);
	umb_v3_sub(e2, lay->c, lay->a);
	umb_v3_scale(off, m->normals + 3 * f, b->scene->eps_m);
	size_t k1 = pr->cell0[f + 1];
	int all_lit = range_uniform(pr, k, k1, 1), none_lit = !all_lit && range_uniform(pr, k, k1, 0);
	if (all_lit || none_lit) {
		/* the whole facet agreed on: tally it, trace only its guards */
		for (unsigned i = 0; i < lay->m; i++) {
			unsigned n = strip_cells(lay, i), gj = ((n - 1) / 2) % g;
			size_t s = ty->strip0[f] + i, ng = 0;
			double U = strip_u(i, lay->m);
			uint64_t lit = n, odd = (uint64_t)n * n; /* sum of 2j+1 over j < n */
			if (i % g == gi)
				for (unsigned j = gj; j < n; j += g) {
					double si, ti;
					cell_st(U, n, j, &si, &ti);
					batch_add_g(b, f, s, j, lay->a, e1, e2, si, ti, off,
						    (uint8_t)(all_lit ? 2 : 1));
					lit -= 1;
					odd -= 2 * (uint64_t)j + 1;
					ng++;
				}
			decided += n - ng;
			if (all_lit) {
				ty->count[f] += (double)lit;
				ty->lit[s] += lit;
				ty->odd[s] += odd;
			}
		}
		return decided;
	}
	uint64_t lit_f = 0;
	for (unsigned i = 0; i < lay->m; i++) {
		unsigned n = strip_cells(lay, i), gj = ((n - 1) / 2) % g;
		double U = strip_u(i, lay->m);
		size_t s = ty->strip0[f] + i;
		if (i % g != gi) {
			/* no guard in this strip: a word of cells at a time */
			size_t k0 = k, k1s = k + n;
			uint64_t lit = 0, odd = 0;
			for (size_t w = k0 >> 6; w <= (k1s - 1) >> 6; w++) {
				uint64_t mask = ~(uint64_t)0, a = ~(uint64_t)0, o = 0;
				if (w == k0 >> 6)
					mask &= ~(uint64_t)0 << (k0 & 63);
				if (w == (k1s - 1) >> 6 && (k1s & 63))
					mask &= ~(uint64_t)0 >> (64 - (k1s & 63));
				for (unsigned c = 0; c < pr->n; c++) {
					a &= pr->lit[c][w];
					o |= pr->lit[c][w];
				}
				uint64_t L = a & mask, Und = o & ~a & mask;
				/* j of bit q of word w: w * 64 + q - k0 */
				int64_t base = (int64_t)(w * 64) - (int64_t)k0;
				uint64_t cnt = (uint64_t)__builtin_popcountll(L), pos = 0;
				static const uint64_t bitm[6] = { 0xAAAAAAAAAAAAAAAAull, 0xCCCCCCCCCCCCCCCCull,
								  0xF0F0F0F0F0F0F0F0ull, 0xFF00FF00FF00FF00ull,
								  0xFFFF0000FFFF0000ull, 0xFFFFFFFF00000000ull };
				for (int q = 0; q < 6; q++)
					pos += (uint64_t)__builtin_popcountll(L & bitm[q]) << q;
				lit += cnt;
				/* sum of 2j + 1 over the lit bits */
				odd += 2 * (pos + (uint64_t)((int64_t)cnt * base)) + cnt;
				decided += (size_t)__builtin_popcountll(mask & ~Und);
				while (Und) {
					unsigned q = (unsigned)__builtin_ctzll(Und);
					Und &= Und - 1;
					unsigned j = (unsigned)(base + (int64_t)q);
					double si, ti;
					cell_st(U, n, j, &si, &ti);
					batch_add_g(b, f, s, j, lay->a, e1, e2, si, ti, off, 0);
				}
			}
			lit_f += lit;
			ty->lit[s] += lit;
			ty->odd[s] += odd;
			k += n;
			continue;
		}
		for (unsigned j = 0; j < n; j++, k++) {
			int all = 1, any = 0;
			for (unsigned c = 0; c < pr->n; c++) {
				int v = bit_at(pr->lit[c], k);
				all &= v;
				any |= v;
			}
			int guard = i % g == gi && j % g == gj;
			if ((all || !any) && !guard) {
				decided++;
				if (all) {
					lit_f++;
					ty->lit[s] += 1;
					ty->odd[s] += 2 * (uint64_t)j + 1;
				}
				continue;
			}
			double si, ti;
			cell_st(U, n, j, &si, &ti);
			batch_add_g(b, f, s, j, lay->a, e1, e2, si, ti, off,
				    (uint8_t)(all ? 2 : !any ? 1 : 0));
		}
	}
	ty->count[f] += (double)lit_f; /* whole numbers: exact in any order */
	return decided;
}

static enum umb_status compute_core(const struct umb_scene *scene, const double dir[3],
				    double spacing_m, enum umb_illum_method method,
				    const struct umb_illum_prior *prior, uint64_t *bits_lit,
				    uint64_t *bits_front, struct umb_illum *il, struct umb_err *err);

enum umb_status umb_illum_compute_method(const struct umb_scene *scene, const double dir[3],
					 double spacing_m, enum umb_illum_method method,
					 struct umb_illum *il, struct umb_err *err)
{
	return compute_core(scene, dir, spacing_m, method, NULL, NULL, NULL, il, err);
}

enum umb_status umb_illum_compute_prior(const struct umb_scene *scene, const double dir[3],
					double spacing_m, const struct umb_illum_prior *prior,
					uint64_t *bits_lit, uint64_t *bits_front,
					struct umb_illum *il, struct umb_err *err)
{
	if (!(spacing_m > 0.0) || (prior && !(prior->n >= 1 && prior->n <= 4 && prior->guard_rel > 0)) ||
	    (!bits_lit != !bits_front))
		return umb_err_set(err, UMB_ERR_INVALID, "illumination: bad prior or bit outputs");
	return compute_core(scene, dir, spacing_m, bits_lit ? UMB_ILLUM_REGULAR : UMB_ILLUM_CULLED, prior,
			    bits_lit, bits_front, il, err);
}

static enum umb_status compute_core(const struct umb_scene *scene, const double dir[3],
				    double spacing_m, enum umb_illum_method method,
				    const struct umb_illum_prior *prior, uint64_t *bits_lit,
				    uint64_t *bits_front, struct umb_illum *il, struct umb_err *err)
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
	ty.strip0 = malloc((nf + 1) * sizeof(size_t));
	ty.cells = malloc((nf ? nf : 1) * sizeof(size_t));
	ty.lay = malloc((nf ? nf : 1) * sizeof *ty.lay);
	if (!ty.strip0 || !ty.cells || !ty.lay) {
		tally_free(&ty);
		return umb_err_set(err, UMB_ERR_NOMEM, "out of memory for the mask of %zu facets", nf);
	}
	/* refuse a spacing that would take hours rather than start the work */
	double total = 0.0;
	for (size_t f = 0; f < nf; f++) {
		ty.strip0[f] = n_strips;
		ty.cells[f] = 0;
		if (umb_v3_dot(m->normals + 3 * f, u) > 0.0) {
			const struct layout *lay = &ty.lay[f];
			layout_of(m, f, spacing_m, &ty.lay[f]);
			/* the prior's offsets hold every facet's cell count */
			ty.cells[f] = prior ? prior->cell0[f + 1] - prior->cell0[f] : facet_cells(lay);
			total += (double)ty.cells[f];
			n_cull += ty.cells[f] >= min_cells;
			n_strips += lay->m;
			mmax = lay->m > mmax ? lay->m : mmax;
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
	size_t *cellbase = NULL, n_decided = 0;
	uint8_t *bad = NULL;
	if (prior || bits_lit) {
		const size_t *cell0 = prior ? prior->cell0 : NULL;
		size_t *own0 = NULL;
		if (!cell0 && (own0 = malloc((nf + 1) * sizeof *own0)))
			umb_illum_cell_offsets(m, spacing_m, own0);
		cellbase = malloc((n_strips ? n_strips : 1) * sizeof *cellbase);
		bad = calloc(nf ? nf : 1, 1);
		if (!cellbase || !bad || (!cell0 && !own0)) {
			free(own0);
			free(cellbase);
			free(bad);
			free(b);
			tally_free(&ty);
			return umb_err_set(err, UMB_ERR_NOMEM, "out of memory for the mask of %zu facets", nf);
		}
		for (size_t f = 0; bits_lit && f < nf; f++) { /* only the bits need them */
			size_t k = (cell0 ? cell0 : own0)[f];
			for (unsigned i = 0; ty.cells[f] && i < ty.lay[f].m; i++) {
				cellbase[ty.strip0[f] + i] = k;
				k += strip_cells(&ty.lay[f], i);
			}
		}
		free(own0);
		b->cellbase = cellbase;
		b->bad = bad;
		b->bits = bits_lit;
		if (bits_lit) {
			size_t total_cells = 0;
			for (size_t f = 0; f < nf; f++) {
				struct layout lay;
				layout_of(m, f, spacing_m, &lay);
				total_cells += facet_cells(&lay);
			}
			memset(bits_lit, 0, (total_cells + 63) / 64 * sizeof *bits_lit);
			memset(bits_front, 0, (nf + 63) / 64 * sizeof *bits_front);
			for (size_t f = 0; f < nf; f++)
				if (ty.cells[f])
					bits_front[f >> 6] |= (uint64_t)1 << (f & 63);
		}
	}
	int culling = method != UMB_ILLUM_REGULAR && n_cull > 0;
	if (culling && !(cu = umb_cull_new(scene, u, mmax, n_cull > CULL_SCAN_MAX))) {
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
		if (prior) {
			int front_all = 1;
			for (unsigned c = 0; c < prior->n; c++)
				front_all &= bit_at(prior->front[c], f);
			if (front_all) {
				n_decided += prior_facet(b, prior, f, &ty.lay[f]);
				continue;
			}
		}
		if (!culling || ty.cells[f] < min_cells || umb_cull_facet(cu, b, f, &ty.lay[f]))
			sample_facet(b, f, &ty.lay[f]);
	}
	batch_flush(b);
	if (prior) {
		/* a guard that disagrees with the corners: the facet is sampled whole */
		size_t redo = 0;
		for (size_t f = 0; f < nf; f++) {
			if (!bad[f])
				continue;
			ty.count[f] = 0;
			for (unsigned i = 0; i < ty.lay[f].m; i++) {
				ty.lit[ty.strip0[f] + i] = 0;
				ty.odd[ty.strip0[f] + i] = 0;
			}
			redo++;
		}
		if (redo) {
			b->bad = NULL; /* no guards queued now */
			for (size_t f = 0; f < nf; f++)
				if (bad[f])
					sample_facet(b, f, &ty.lay[f]);
			batch_flush(b);
			/* the decided cells of those facets were traced after all */
		}
	}
	umb_fp_leave(fp);
	umb_cull_free(cu);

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
			facet_result(&ty, f, &ty.lay[f], &il->lit_fraction[f], c);
		}
	}
	umb_v3_copy(il->dir, u);
	il->spacing_m = spacing_m;
	il->rays = (size_t)total;
	il->rays_traced = b->rays;
	il->decided = n_decided;
	free(b);
	free(cellbase);
	free(bad);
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
