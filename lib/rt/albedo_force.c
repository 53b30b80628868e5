/* The clustered albedo force (umbra/albedo_force.h). */
#include "umbra/albedo_force.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "umbra/frames.h"
#include "umbra/vecmath.h"

#include "albedo_bins.h"

#define MAX_SOURCES 65536
#define C_LIGHT 299792458.0
#define UMB_ALBEDO_PATCH_HEAP 16384 /* patches in the heap: > the cells in view at 300 km on a 1-degree map */

struct umb_albedo_force {
	const struct umb_table *t;
	int ch[6];
	double tol_N;
	double (*src)[8]; /* u_e, E, nadir angle, azimuth + pi, spread, edge (W/m^2) */
	size_t n, n_total;
	double zen[3], ex[3], ey[3];
	/* direct lookups of sources beyond the buffer (full sum only) */
	double over_f[3], over_t[3];
	size_t n_over;
	enum umb_status over_st;
	enum umb_interp interp;
	const double (*dcm_be)[3];
	/* clusters: per refinement level, the first cluster of each ring */
	size_t n_rings[UMB_ALBEDO_FORCE_REFINE + 1];
	uint32_t *ring0[UMB_ALBEDO_FORCE_REFINE + 1], *ring_n[UMB_ALBEDO_FORCE_REFINE + 1];
	size_t n_cl_cap;
	double *ce, (*cs)[3];
	int32_t *used;
	size_t n_used;
	double e_total;
	/* the bound at the table's local curvature (and largest |F_n|) about
	 * the body-frame direction of a source or cluster: cube maps of
	 * CUBE_N x CUBE_N texels a face, for the walk's sources and for each
	 * cluster level (umb_albedo_force_new) */
	double (*node_u)[3], *node_h, *node_f;
	float *cube_walk_h, *cube_walk_f, *cube_cl_h[UMB_ALBEDO_FORCE_REFINE + 1];
	/* exact binning on the table's cells (bilinear lookups, albedo_bins.c) */
	struct umb_alb_bins bins;
	int bins_ok;
	enum umb_albedo_scheme scheme;
	/* the patches (albedo_patches.c): their cube maps of the curvature and
	 * |F_n| (margin: half the largest patch and a table cell's diagonal) */
	float *cube_patch_h[UMB_ALB_PATCH_LEVELS], *cube_patch_f[UMB_ALB_PATCH_LEVELS];
	double patch_rad, edge_rad;
	struct umb_alb_patch *patch_heap; /* [UMB_ALBEDO_PATCH_HEAP] */
	double diag_rad;      /* the table's largest cell diagonal */
};

void umb_albedo_force_set_patches(struct umb_albedo_force *w, double patch_rad, double edge_rad)
{
	w->patch_rad = patch_rad > 0.0 ? fmin(patch_rad, UMB_ALBEDO_PATCH_RAD_MAX) : UMB_ALBEDO_PATCH_RAD_MAX;
	w->edge_rad = edge_rad > 0.0 ? edge_rad : UMB_ALBEDO_PATCH_EDGE_RAD;
}

/* the blocks serve (bilinear, exact bins allowed): only when chosen; AUTO
 * takes the exact bins, faster than the blocks at every tolerance measured
 * (docs/physics.md "Albedo force") */
static int use_blocks(const struct umb_albedo_force *w)
{
	return w->scheme == UMB_ALBEDO_SCHEME_BLOCKS;
}

#define CUBE_N UMB_ALB_CUBE_N
#define CUBE_TEXELS UMB_ALB_CUBE_TEXELS

/* Largest second derivative over a unit angle of the force channels at
 * node (i el, j az) of t, from its 3-point stencils (m^2/rad^2). */
static double node_curvature(const struct umb_table *t, const int f_ch[3], size_t i, size_t j)
{
	double h = 0.0;
	const size_t na = t->n_az, ne = t->n_el, nc = t->n_channels;
	double cl = fmax(cos(t->el[i]), cos(80.0 * M_PI / 180.0));
	const double *v = t->data + (i * na + j) * nc;
	for (int q = 0; q < 3; q++) {
		double x = v[f_ch[q]];
		if (na >= 3 && (t->az_wrap || (j > 0 && j + 1 < na))) {
			size_t jm = (j + na - 1) % na, jp = (j + 1) % na;
			double dm = fmod(t->az[j] - t->az[jm] + 4.0 * M_PI, 2.0 * M_PI);
			double dp = fmod(t->az[jp] - t->az[j] + 4.0 * M_PI, 2.0 * M_PI);
			double a = t->data[(i * na + jm) * nc + f_ch[q]];
			double b = t->data[(i * na + jp) * nc + f_ch[q]];
			/* second derivative on a non-uniform 3-point stencil, on the sphere */
			double d2 = 2.0 * (dm * b - (dm + dp) * x + dp * a) / (dm * dp * (dm + dp));
			h = fmax(h, fabs(d2) / (cl * cl));
		}
		if (i > 0 && i + 1 < ne) {
			double dm = t->el[i] - t->el[i - 1], dp = t->el[i + 1] - t->el[i];
			double a = t->data[((i - 1) * na + j) * nc + f_ch[q]];
			double b = t->data[((i + 1) * na + j) * nc + f_ch[q]];
			double d2 = 2.0 * (dm * b - (dm + dp) * x + dp * a) / (dm * dp * (dm + dp));
			h = fmax(h, fabs(d2));
		}
	}
	return h;
}

double umb_albedo_table_curvature(const struct umb_table *t, const int f_ch[3])
{
	double h = 0.0;
	if (t->d0 != 0 || t->d1 != t->n_az * t->n_el)
		return 0.0;
	for (size_t i = 0; i < t->n_el; i++)
		for (size_t j = 0; j < t->n_az; j++)
			h = fmax(h, node_curvature(t, f_ch, i, j));
	return h;
}

/* A cube map: per texel the largest node curvature (and |F_n|) of the
 * table nodes within the texel's radius plus margin_rad of its centre:
 * the nodes whose bilinear cells and stencils the directions within
 * margin_rad - (cell diagonal) of any direction of the texel use. */
static void cube_build_n(const struct umb_albedo_force *w, int cn, double margin_rad, float *cube_h,
			 float *cube_f)
{
	const struct umb_table *t = w->t;
	const size_t na = t->n_az, ne = t->n_el;
	for (size_t face = 0; face < 6; face++)
		for (int a = 0; a < cn; a++)
			for (int b = 0; b < cn; b++) {
				double c[3], corner[4][3], rad = 0.0, h = 0.0, f = 0.0;
				double pa[2] = { -1.0 + 2.0 * a / cn, -1.0 + 2.0 * (a + 1) / cn };
				double pb[2] = { -1.0 + 2.0 * b / cn, -1.0 + 2.0 * (b + 1) / cn };
				double sg = face % 2 ? -1.0 : 1.0;
				for (int k = 0; k < 5; k++) {
					double p = k < 4 ? pa[k / 2] : 0.5 * (pa[0] + pa[1]);
					double q = k < 4 ? pb[k % 2] : 0.5 * (pb[0] + pb[1]);
					double *v = k < 4 ? corner[k] : c;
					if (face < 2)
						umb_v3_set(v, sg, p, q);
					else if (face < 4)
						umb_v3_set(v, p, sg, q);
					else
						umb_v3_set(v, p, q, sg);
					umb_v3_normalize(v, v);
				}
				for (int k = 0; k < 4; k++)
					rad = fmax(rad, acos(fmin(1.0, umb_v3_dot(c, corner[k]))));
				double cos_lim = cos(fmin(M_PI, rad + margin_rad));
				for (size_t n = 0; n < ne * na; n++) {
					if (umb_v3_dot(w->node_u[n], c) < cos_lim)
						continue;
					h = fmax(h, w->node_h[n]);
					f = fmax(f, w->node_f[n]);
				}
				size_t k = (face * cn + (size_t)a) * cn + (size_t)b;
				/* rounded up to float */
				cube_h[k] = nextafterf((float)h, INFINITY);
				if (cube_f)
					cube_f[k] = nextafterf((float)f, INFINITY);
			}
}

static void cube_build(const struct umb_albedo_force *w, double margin_rad, float *cube_h,
		       float *cube_f)
{
	cube_build_n(w, CUBE_N, margin_rad, cube_h, cube_f);
}

void umb_albedo_force_free(struct umb_albedo_force *w)
{
	if (!w)
		return;
	umb_alb_bins_free(&w->bins);
	free(w->src);
	free(w->ce);
	free(w->cs);
	free(w->used);
	free(w->node_u);
	free(w->node_h);
	free(w->node_f);
	free(w->cube_walk_h);
	free(w->cube_walk_f);
	free(w->patch_heap);
	for (int l = 0; l < UMB_ALB_PATCH_LEVELS; l++) {
		free(w->cube_patch_h[l]);
		free(w->cube_patch_f[l]);
	}
	for (int l = 0; l <= UMB_ALBEDO_FORCE_REFINE; l++) {
		free(w->cube_cl_h[l]);
		free(w->ring0[l]);
		free(w->ring_n[l]);
	}
	free(w);
}

/* The table nodes (directions, curvature, |F_n|) and the cube maps: for
 * the walk's sources (directions within UMB_ALBEDO_BLOCK_RAD of the
 * source's, the blocks' size seen from the spacecraft) and for each
 * cluster level (its cells' diagonal); plus one table cell's diagonal.
 * Nonzero: out of memory. */
static int local_bounds(struct umb_albedo_force *w)
{
	const struct umb_table *t = w->t;
	const size_t na = t->n_az, ne = t->n_el, nn = na * ne;
	double d_az = 0.0, d_el = 0.0;
	w->node_u = malloc(nn * sizeof *w->node_u);
	w->node_h = malloc(nn * sizeof *w->node_h);
	w->node_f = malloc(nn * sizeof *w->node_f);
	w->cube_walk_h = malloc(CUBE_TEXELS * sizeof *w->cube_walk_h);
	w->cube_walk_f = malloc(CUBE_TEXELS * sizeof *w->cube_walk_f);
	for (int l = 0; l <= UMB_ALBEDO_FORCE_REFINE; l++)
		if (!(w->cube_cl_h[l] = malloc(CUBE_TEXELS * sizeof *w->cube_cl_h[l])))
			return 1;
	if (!w->node_u || !w->node_h || !w->node_f || !w->cube_walk_h || !w->cube_walk_f)
		return 1;
	if (t->d0 != 0 || t->d1 != nn)
		return 2;
	for (size_t i = 0; i < ne; i++)
		for (size_t j = 0; j < na; j++) {
			size_t n = i * na + j;
			const double *v = t->data + n * t->n_channels;
			umb_v3_set(w->node_u[n], cos(t->el[i]) * cos(t->az[j]), cos(t->el[i]) * sin(t->az[j]),
				   sin(t->el[i]));
			w->node_h[n] = node_curvature(t, w->ch, i, j);
			w->node_f[n] = sqrt(v[w->ch[0]] * v[w->ch[0]] + v[w->ch[1]] * v[w->ch[1]] +
					    v[w->ch[2]] * v[w->ch[2]]);
		}
	for (size_t j = 0; j + 1 < na; j++)
		d_az = fmax(d_az, t->az[j + 1] - t->az[j]);
	if (t->az_wrap && na > 0)
		d_az = fmax(d_az, 2.0 * M_PI - (t->az[na - 1] - t->az[0]));
	for (size_t i = 0; i + 1 < ne; i++)
		d_el = fmax(d_el, t->el[i + 1] - t->el[i]);
	double diag = hypot(d_az, d_el);
	w->diag_rad = diag;
	cube_build(w, diag + UMB_ALBEDO_BLOCK_RAD, w->cube_walk_h, w->cube_walk_f);
	for (int l = 0; l <= UMB_ALBEDO_FORCE_REFINE; l++)
		cube_build(w, diag + M_SQRT2 * UMB_ALBEDO_FORCE_CLUSTER_RAD / (double)(1 << l),
			   w->cube_cl_h[l], NULL);
	return 0;
}

/* The patches' heap and cube maps (UMB_ALB_PATCH_LEVELS levels, for
 * patches up to UMB_ALBEDO_PATCH_RAD_MAX / 2^l: margin half that and a
 * table cell's diagonal), made when the scheme is chosen: ~12 ms and 1.3 MB
 * that the other schemes do not pay.  Nonzero: out of memory. */
static int patch_tables(struct umb_albedo_force *w)
{
	const size_t n_pt = 6 * UMB_ALB_PATCH_CUBE_N * UMB_ALB_PATCH_CUBE_N;
	if (w->patch_heap)
		return 0;
	for (int l = 0; l < UMB_ALB_PATCH_LEVELS; l++) {
		free(w->cube_patch_h[l]);
		free(w->cube_patch_f[l]);
		w->cube_patch_h[l] = malloc(n_pt * sizeof *w->cube_patch_h[l]);
		w->cube_patch_f[l] = malloc(n_pt * sizeof *w->cube_patch_f[l]);
		if (!w->cube_patch_h[l] || !w->cube_patch_f[l])
			return 1;
	}
	struct umb_alb_patch *heap = malloc(UMB_ALBEDO_PATCH_HEAP * sizeof *heap);
	if (!heap)
		return 1;
	for (int l = 0; l < UMB_ALB_PATCH_LEVELS; l++)
		cube_build_n(w, UMB_ALB_PATCH_CUBE_N,
			     w->diag_rad + 0.5 * UMB_ALBEDO_PATCH_RAD_MAX / (double)(1 << l), w->cube_patch_h[l],
			     w->cube_patch_f[l]);
	w->patch_heap = heap;
	return 0;
}

enum umb_status umb_albedo_force_set_scheme(struct umb_albedo_force *w, enum umb_albedo_scheme scheme)
{
	if (scheme == UMB_ALBEDO_SCHEME_PATCHES && patch_tables(w))
		return UMB_ERR_NOMEM;
	w->scheme = scheme;
	return UMB_OK;
}

static size_t clusters_for(double rad)
{
	size_t n = 0, rings = (size_t)ceil(M_PI_2 / rad);
	for (size_t i = 0; i < rings; i++)
		n += (size_t)fmax(1.0, ceil(2.0 * M_PI * sin(((double)i + 1.0) * rad) / rad));
	return n;
}

enum umb_status umb_albedo_force_new(const struct umb_table *srp, double tol_N,
				     struct umb_albedo_force **out, struct umb_err *err)
{
	static const char *const names[6] = { UMB_TABLE_CH_FX, UMB_TABLE_CH_FY, UMB_TABLE_CH_FZ,
					      UMB_TABLE_CH_TX, UMB_TABLE_CH_TY, UMB_TABLE_CH_TZ };
	struct umb_albedo_force *w = calloc(1, sizeof *w);
	if (!w)
		return umb_err_set(err, UMB_ERR_NOMEM, "albedo force: out of memory");
	w->t = srp;
	w->tol_N = tol_N;
	w->patch_rad = UMB_ALBEDO_PATCH_RAD_MAX;
	w->edge_rad = UMB_ALBEDO_PATCH_EDGE_RAD;
	for (int q = 0; q < 6; q++)
		if ((w->ch[q] = umb_table_channel_index(srp, names[q])) < 0) {
			umb_albedo_force_free(w);
			return umb_err_set(err, UMB_ERR_INVALID, "albedo force: the table has no %s channel",
					   names[q]);
		}
	int bb = umb_alb_bins_init(&w->bins, srp, w->ch);
	if (bb < 0) {
		umb_albedo_force_free(w);
		return umb_err_set(err, UMB_ERR_NOMEM, "albedo force: out of memory");
	}
	w->bins_ok = bb == 0;
	int lb = local_bounds(w);
	if (lb) {
		umb_albedo_force_free(w);
		return lb == 2 ? umb_err_set(err, UMB_ERR_INVALID, "albedo force: the SRP table is a part "
					     "(directions %zu..%zu), the bound needs all of it", srp->d0, srp->d1) :
				 umb_err_set(err, UMB_ERR_NOMEM, "albedo force: out of memory");
	}
	double rmin = UMB_ALBEDO_FORCE_CLUSTER_RAD / (double)(1 << UMB_ALBEDO_FORCE_REFINE);
	w->n_cl_cap = clusters_for(rmin);
	w->src = malloc(MAX_SOURCES * sizeof *w->src);
	w->ce = calloc(w->n_cl_cap, sizeof *w->ce);
	w->cs = calloc(w->n_cl_cap, sizeof *w->cs);
	w->used = malloc(w->n_cl_cap * sizeof *w->used);
	for (int l = 0; l <= UMB_ALBEDO_FORCE_REFINE; l++) {
		double rad = UMB_ALBEDO_FORCE_CLUSTER_RAD / (double)(1 << l);
		size_t rings = (size_t)ceil(M_PI_2 / rad), base = 0;
		w->n_rings[l] = rings;
		w->ring0[l] = malloc(rings * sizeof *w->ring0[l]);
		w->ring_n[l] = malloc(rings * sizeof *w->ring_n[l]);
		if (!w->ring0[l] || !w->ring_n[l])
			continue;
		for (size_t i = 0; i < rings; i++) {
			size_t m = (size_t)fmax(1.0, ceil(2.0 * M_PI * sin(((double)i + 1.0) * rad) / rad));
			w->ring0[l][i] = (uint32_t)base;
			w->ring_n[l][i] = (uint32_t)m;
			base += m;
		}
	}
	for (int l = 0; l <= UMB_ALBEDO_FORCE_REFINE; l++)
		if (!w->ring0[l] || !w->ring_n[l])
			w->used = (free(w->used), NULL);
	if (!w->src || !w->ce || !w->cs || !w->used) {
		umb_albedo_force_free(w);
		return umb_err_set(err, UMB_ERR_NOMEM, "albedo force: out of memory");
	}
	*out = w;
	return UMB_OK;
}

/* pressure E / c along u_e: table force and torque (about r_ref) */
static enum umb_status lookup(struct umb_albedo_force *w, const double u_e[3], double e,
			      double f[3], double t[3])
{
	double u_b[3], ch[64];
	if (w->t->n_channels > 64)
		return UMB_ERR_INVALID;
	umb_m3_mul_v3(u_b, w->dcm_be, u_e);
	umb_v3_normalize(u_b, u_b);
	enum umb_status st = umb_table_interp(w->t, u_b, w->interp, ch);
	if (st)
		return st;
	double p = e / C_LIGHT;
	for (int q = 0; q < 3; q++) {
		f[q] += p * ch[w->ch[q]];
		t[q] += p * ch[w->ch[3 + q]];
	}
	return UMB_OK;
}

void umb_albedo_force_begin(struct umb_albedo_force *w, const double r_e[3])
{
	double r = umb_v3_norm(r_e);
	w->n = w->n_total = w->n_over = 0;
	w->e_total = 0.0;
	w->over_st = UMB_OK;
	umb_v3_set(w->over_f, 0, 0, 0);
	umb_v3_set(w->over_t, 0, 0, 0);
	/* nadir frame: zen points down (towards the Earth), ex, ey across */
	umb_v3_scale(w->zen, r_e, -1.0 / r);
	double a[3] = { 1, 0, 0 };
	if (fabs(w->zen[0]) > 0.9)
		umb_v3_set(a, 0, 1, 0);
	umb_v3_cross(w->ex, w->zen, a);
	umb_v3_normalize(w->ex, w->ex);
	umb_v3_cross(w->ey, w->zen, w->ex);
}

/* a source of the walk with its part of the spread and of the edges */
static void source_ex(void *ctx, const double u_e[3], double e_W_m2, double spread_W_m2,
		      double edge_W_m2)
{
	struct umb_albedo_force *w = ctx;
	w->n_total++;
	w->e_total += e_W_m2;
	if (w->n < MAX_SOURCES) {
		double *s = w->src[w->n++];
		s[0] = u_e[0];
		s[1] = u_e[1];
		s[2] = u_e[2];
		s[3] = e_W_m2;
		s[6] = spread_W_m2;
		s[7] = edge_W_m2;
		return;
	}
	w->n_over++; /* looked up at the end, when the frame is known */
}

void umb_albedo_force_source(void *ctx, const double u_e[3], double e_W_m2)
{
	source_ex(ctx, u_e, e_W_m2, 0.0, 0.0);
}

/* the texel of the ECEF direction u_e in the body frame */
static size_t texel_of(const struct umb_albedo_force *w, const double u_e[3])
{
	double u_b[3];
	umb_m3_mul_v3(u_b, w->dcm_be, u_e);
	return umb_alb_cube_texel(u_b);
}

/* the walk's part of the bound (N): what the merged blocks hide, at the
 * local curvature, and the merged edge pieces, at the local |F_n| */
static double walk_part(const struct umb_albedo_force *w)
{
	double b = 0.0;
	for (size_t k = 0; k < w->n; k++) {
		const double *s = w->src[k];
		if (s[6] > 0.0 || s[7] > 0.0) {
			size_t x = texel_of(w, s);
			b += (double)w->cube_walk_h[x] * s[6] + 2.0 * (double)w->cube_walk_f[x] * s[7];
		}
	}
	return b / C_LIGHT;
}

/* nadir angle and azimuth (+ pi) of each stored source, once per call */
static void angles(struct umb_albedo_force *w)
{
	for (size_t k = 0; k < w->n; k++) {
		double *u = w->src[k];
		double cz = umb_v3_dot(u, w->zen), cx = umb_v3_dot(u, w->ex), cy = umb_v3_dot(u, w->ey);
		u[4] = umb_alb_bin_atan2(sqrt(cx * cx + cy * cy), cz);
		u[5] = umb_alb_bin_atan2(cy, cx) + M_PI;
	}
}

static size_t cluster_of(const struct umb_albedo_force *w, const double s[6], int level,
			 double rad)
{
	size_t ring = (size_t)(s[4] / rad);
	if (ring >= w->n_rings[level])
		ring = w->n_rings[level] - 1;
	size_t m = w->ring_n[level][ring], k = (size_t)(s[5] / (2.0 * M_PI) * (double)m);
	return w->ring0[level][ring] + (k < m ? k : m - 1);
}

/* bin the stored sources; returns the clusters' part of the bound,
 * sum H_c (E_c - |S_c|) / c (N), H_c the level's local curvature about the
 * cluster's direction */
static double bin(struct umb_albedo_force *w, int level, double rad)
{
	for (size_t i = 0; i < w->n_used; i++) {
		w->ce[w->used[i]] = 0.0;
		umb_v3_set(w->cs[w->used[i]], 0, 0, 0);
	}
	w->n_used = 0;
	for (size_t k = 0; k < w->n; k++) {
		const double *s = w->src[k];
		size_t c = cluster_of(w, s, level, rad);
		if (w->ce[c] == 0.0)
			w->used[w->n_used++] = (int32_t)c;
		w->ce[c] += s[3];
		umb_v3_axpy(w->cs[c], w->cs[c], s[3], s);
	}
	double part = 0.0;
	for (size_t i = 0; i < w->n_used; i++) {
		size_t c = (size_t)w->used[i];
		double sp = w->ce[c] - umb_v3_norm(w->cs[c]);
		if (sp > 0.0)
			part += (double)w->cube_cl_h[level][texel_of(w, w->cs[c])] * sp;
	}
	return part / C_LIGHT;
}

/* the exact bins serve: a table they allow and bilinear lookups */
static int exact_bins(const struct umb_albedo_force *w, enum umb_interp interp)
{
	return w->bins_ok && ((unsigned)interp & UMB_INTERP_METHOD_MASK) == UMB_INTERP_BILINEAR;
}

/* The force, torque and report of an evaluation to the caller's outputs. */
static void put_result(const struct umb_albedo_force *w, const double f[3], const double t[3],
		       size_t lookups, double rad, double bound, double f_b[3], double t_ref_b[3],
		       struct umb_albedo_force_report *report)
{
	if (f_b)
		umb_v3_copy(f_b, f);
	if (t_ref_b)
		umb_v3_copy(t_ref_b, t);
	if (report) {
		report->e_total_W_m2 = w->e_total;
		report->n_sources = w->n_total;
		report->n_lookups = lookups;
		report->cluster_rad = rad;
		report->bound_N = bound;
		report->n_blocks = 0;
		report->certified = 1;
	}
}

enum umb_status umb_albedo_force_end(struct umb_albedo_force *w, const double dcm_be[3][3],
				     enum umb_interp interp, double f_b[3], double t_ref_b[3],
				     struct umb_albedo_force_report *report)
{
	double f[3] = { 0, 0, 0 }, t[3] = { 0, 0, 0 }, rad = 0.0, bound = 0.0;
	size_t lookups = 0;
	enum umb_status st = UMB_OK;
	w->dcm_be = dcm_be;
	w->interp = interp;
	if (w->n_over)
		return UMB_ERR_RANGE; /* more sources than the buffer: never with the walk's blocks */
	if (w->tol_N > 0.0 && w->n > 0 && exact_bins(w, interp)) {
		/* bilinear: the sources binned on the table's cells, exact but for
		 * the bins' angles; the merged sources' hidden directions remain */
		umb_alb_bins_begin(&w->bins, dcm_be);
		for (size_t k = 0; k < w->n; k++)
			umb_alb_bins_add(&w->bins, w->src[k], w->src[k][3]);
		lookups = umb_alb_bins_end(&w->bins, f, t, &bound);
		bound += walk_part(w);
	} else if (w->tol_N > 0.0 && w->n > 1) {
		rad = UMB_ALBEDO_FORCE_CLUSTER_RAD;
		angles(w);
		/* the walk's part cannot shrink with the clusters: they are refined
		 * until their own part is within what the walk leaves of the
		 * tolerance, and at least within half of it; where the walk's part
		 * alone is above the tolerance (which no clusters can then meet),
		 * only until their part is a tenth of the walk's: the bound stays
		 * within 10 % of the least any clusters could give */
		double walk = walk_part(w);
		double target = fmax(fmax(w->tol_N - walk, 0.5 * w->tol_N), walk > w->tol_N ? 0.1 * walk : 0.0);
		for (int it = 0;; it++) {
			double part = bin(w, it, rad);
			bound = walk + part;
			if (part <= target || it == UMB_ALBEDO_FORCE_REFINE)
				break;
			rad *= 0.5;
		}
		for (size_t i = 0; i < w->n_used && !st; i++) {
			size_t c = (size_t)w->used[i];
			double u[3];
			umb_v3_normalize(u, w->cs[c]);
			st = lookup(w, u, w->ce[c], f, t);
			lookups++;
		}
	} else {
		for (size_t k = 0; k < w->n && !st; k++) {
			st = lookup(w, w->src[k], w->src[k][3], f, t);
			lookups++;
		}
	}
	if (st)
		return st;
	put_result(w, f, t, lookups, rad, bound, f_b, t_ref_b, report);
	return UMB_OK;
}

enum umb_status umb_albedo_force_eval(struct umb_albedo_force *w, const struct umb_albedo_map *map,
				      const double r_e[3], const double sun_e[3], double phi_W_m2,
				      const double dcm_be[3][3], const struct umb_albedo_opts *opts,
				      enum umb_interp interp, double f_b[3], double t_ref_b[3],
				      struct umb_albedo_force_report *report)
{
	struct umb_albedo_result res;
	umb_albedo_force_begin(w, r_e);
	if (w->tol_N > 0.0 && exact_bins(w, interp)) {
		/* bilinear: the full sum's own sources (the per-cell sum by the
		 * flat pass, the same to the bit) on the table's cells */
		double f[3], t[3], bound, bound_blocks = 0.0;
		size_t n_blocks = 0;
		umb_alb_bins_begin(&w->bins, dcm_be);
		if (w->scheme == UMB_ALBEDO_SCHEME_PATCHES) {
			/* a tenth of the tolerance left for the bins' angles */
			struct umb_alb_patch_cfg cfg = { .tol_N = 0.9 * w->tol_N, .heap = w->patch_heap,
							 .heap_cap = UMB_ALBEDO_PATCH_HEAP,
							 .rad_max = w->patch_rad, .edge_rad = w->edge_rad };
			for (int l = 0; l < UMB_ALB_PATCH_LEVELS; l++) {
				cfg.cube_h[l] = w->cube_patch_h[l];
				cfg.cube_f[l] = w->cube_patch_f[l];
			}
			umb_alb_patches_bins(map, r_e, sun_e, phi_W_m2, opts, &cfg, &w->bins, &res,
					     &bound_blocks, &n_blocks);
		}
		else if (use_blocks(w))
			umb_alb_blocks_bins(map, r_e, sun_e, phi_W_m2, opts, w->tol_N, &w->bins, &res,
					    &bound_blocks, &n_blocks);
		else
			umb_alb_flat_bins(map, r_e, sun_e, phi_W_m2, opts, &w->bins, &res);
		w->n_total = res.n_sources;
		w->e_total = res.e_total_W_m2;
		size_t n_cells = umb_alb_bins_end(&w->bins, f, t, &bound);
		put_result(w, f, t, n_cells, 0.0, bound + bound_blocks, f_b, t_ref_b, report);
		if (report) {
			report->n_blocks = n_blocks;
			/* the patches' part is an estimate */
			report->certified = w->scheme != UMB_ALBEDO_SCHEME_PATCHES;
		}
		return UMB_OK;
	}
	/* clustered: the cells that the horizon or the terminator crosses stay
	 * single sources (the walk's edge pieces, bounded only by 2 F_max times
	 * their upper bound, were 7/8 of the bound on the HST benchmark) */
	struct umb_albedo_opts o = { 0 };
	if (opts)
		o = *opts;
	if (w->tol_N > 0.0)
		o.edge_cells = 1;
	umb_albedo_irradiance_ex(map, r_e, sun_e, phi_W_m2, &o, source_ex, w, &res);
	return umb_albedo_force_end(w, dcm_be, interp, f_b, t_ref_b, report);
}
