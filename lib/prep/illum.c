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

enum umb_status umb_illum_compute(const struct umb_scene *scene, const double dir[3],
				  double spacing_m, struct umb_illum *il, struct umb_err *err)
{
	const struct umb_mesh *m;
	double u[3];
	float u_f[3];
	struct batch *b;
	unsigned fp;

	if (!scene || !il || !dir)
		return umb_err_set(err, UMB_ERR_INVALID, "illumination: NULL argument");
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
			double k = subdivisions(longest_edge(m->vertices + 3 * t[0], m->vertices + 3 * t[1],
							     m->vertices + 3 * t[2]), spacing_m);
			total += k * k;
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
			sample_facet(b, f, spacing_m);
		} else {
			il->cls[f] = UMB_FACET_BACK;
		}
	}
	batch_flush(b);
	umb_fp_leave(fp);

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
	il->rays = b->rays;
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
