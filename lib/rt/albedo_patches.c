/* The albedo force by patches (umbra/albedo_force.h
 * UMB_ALBEDO_SCHEME_PATCHES, docs/physics.md "Albedo force").
 *
 * The full sum takes every map cell in view and lit as one source, so its
 * cost grows with the map's resolution (~1,700 sources at 700 km on the
 * 1 x 1.25 degree grid).  Here rectangles of cells are the sources:
 *  1. The visible cap's bounding rectangle of cells is halved (kd
 *     fashion) down to fixed limits: a rectangle wholly beyond the horizon
 *     or dark is dropped; a single cell is taken as the full sum takes it;
 *     one at most rad_max across seen from the spacecraft (and twice that
 *     on the ground over the distance) is a patch if wholly lit and in
 *     view, a soft edge patch if an edge crosses it and it is at most
 *     edge_rad across on the ground.
 *     - A patch's moments W = sum rho A, M1 = sum rho int e dA, M2 = sum
 *       rho int e e^T dA come in O(1) from the map's summed-area tables
 *       (umbra/albedo.h patch_sat); it is one source by the second-order
 *       rule (umb_alb_piece2), its direction shifted to the irradiance-
 *       weighted mean of its cells' (dir_shift).
 *     - A soft edge patch is one source with the mean of the positive
 *       parts of the lit and seen factors across it (umb_alb_piece_soft).
 *  2. Each patch has an error estimate against its cells' sum (the full
 *     sum's part): it hides the spread of its cells' directions, at the
 *     table's local curvature H (second differences of the nodes near its
 *     direction) about H E tr(S_u) / 2, tr(S_u) = (a_n^2 + a_e^2) / 12 for
 *     apparent sides a_n, a_e (rad, foreshortened along the line of
 *     sight); the kernel's third-order error F_loc E g (0.01 + 0.4 g^2), g
 *     its size on the ground over the distance; for a soft patch its
 *     direction (a quarter of its size) and its irradiance (all of it).
 *     The patch of the largest estimate is halved until the sum is within
 *     the tolerance (globally adaptive, as QUADPACK's QAG): the sources
 *     go where the error is.
 *  3. The patches are binned on the table's cells (albedo_bins.c).
 * The sum of the estimates is reported.  It is an estimate, not a
 * certified bound (a bilinear table's curvature is not bounded; its scales
 * UMB_ALB_PATCH_CAL, _CAL_KERN, _SOFT are calibrated, docs/physics.md gives
 * how it held).
 * Nothing is allocated: the heap is the caller's.
 */
#include "umbra/albedo.h"
#include "umbra/albedo_force.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "umbra/vecmath.h"

#include "albedo_bins.h"
#include "albedo_walk.h"

#define SAT_CH UMB_ALBEDO_SAT_CH
#define RECT_STACK 256 /* > 2 x the depth: log2 of the cap's rectangle of cells */
#define C_LIGHT 299792458.0

static inline double max2(double a, double b)
{
	return a > b ? a : b;
}

int umb_alb_patches_build(struct umb_albedo_map *m)
{
	const size_t nl = m->n_lat, nn = m->n_lon, w = nn + 1;
	const double dlat = M_PI / (double)nl, dlon = 2.0 * M_PI / (double)nn;
	m->patch_sat = malloc((nl + 1) * w * SAT_CH * sizeof *m->patch_sat);
	m->patch_lat_cs = malloc(2 * (2 * nl + 1) * sizeof *m->patch_lat_cs);
	m->patch_lon_cs = malloc(2 * (4 * nn + 1) * sizeof *m->patch_lon_cs);
	m->patch_hw_cs = malloc(2 * (nn + 1) * sizeof *m->patch_hw_cs);
	if (!m->patch_sat || !m->patch_lat_cs || !m->patch_lon_cs || !m->patch_hw_cs)
		return 1;
	double *s = m->patch_sat;
	memset(s, 0, w * SAT_CH * sizeof *s);
	for (size_t i = 0; i < nl; i++) {
		double row[SAT_CH] = { 0 };
		const double *prev = s + i * w * SAT_CH;
		double *cur = s + (i + 1) * w * SAT_CH;
		memset(cur, 0, SAT_CH * sizeof *cur);
		for (size_t j = 0; j < nn; j++) {
			const struct umb_albedo_node *nd = m->node + m->leaf[i * nn + j];
			row[0] += nd->w_m2;
			for (int q = 0; q < 3; q++)
				row[1 + q] += nd->m_e[q];
			for (int q = 0; q < 6; q++)
				row[4 + q] += nd->m2_e[q];
			for (int q = 0; q < SAT_CH; q++)
				cur[(j + 1) * SAT_CH + q] = prev[(j + 1) * SAT_CH + q] + row[q];
		}
	}
	for (size_t t = 0; t <= 2 * nl; t++) {
		double lat = -M_PI_2 + 0.5 * dlat * (double)t;
		m->patch_lat_cs[2 * t] = cos(lat);
		m->patch_lat_cs[2 * t + 1] = sin(lat);
	}
	/* 0 .. 4 n_lon half-columns: the middles of rectangles reaching past
	 * the last column (the longitude wraps) */
	for (size_t t = 0; t <= 4 * nn; t++) {
		double lon = -M_PI + 0.5 * dlon * (double)t;
		m->patch_lon_cs[2 * t] = cos(lon);
		m->patch_lon_cs[2 * t + 1] = sin(lon);
	}
	for (size_t k = 0; k <= nn; k++) {
		m->patch_hw_cs[2 * k] = cos(0.5 * dlon * (double)k);
		m->patch_hw_cs[2 * k + 1] = sin(0.5 * dlon * (double)k);
	}
	return 0;
}

/* the summed-area moments of rows [i0, i1) and columns [j0, j1) (j1 <=
 * n_lon) added to mo */
static inline void sat_add(const struct umb_albedo_map *m, size_t i0, size_t i1, size_t j0,
			   size_t j1, double mo[SAT_CH])
{
	const size_t w = (m->n_lon + 1) * SAT_CH;
	const double *a = m->patch_sat + i0 * w + j0 * SAT_CH, *b = m->patch_sat + i0 * w + j1 * SAT_CH;
	const double *c = m->patch_sat + i1 * w + j0 * SAT_CH, *d = m->patch_sat + i1 * w + j1 * SAT_CH;
	for (int q = 0; q < SAT_CH; q++)
		mo[q] += (d[q] - c[q]) - (b[q] - a[q]);
}

/* the moments of a rectangle whose columns [j0, j1) may reach past the
 * last one (j0 < n_lon, j1 - j0 <= n_lon) */
static void rect_moments(const struct umb_albedo_map *m, size_t i0, size_t i1, size_t j0, size_t j1,
			 double mo[SAT_CH])
{
	for (int q = 0; q < SAT_CH; q++)
		mo[q] = 0.0;
	if (j1 <= m->n_lon) {
		sat_add(m, i0, i1, j0, j1, mo);
	} else {
		sat_add(m, i0, i1, j0, m->n_lon, mo);
		sat_add(m, i0, i1, 0, j1 - m->n_lon, mo);
	}
}

/* The shift of a patch's E u (s, W/m^2) from its light centroid's
 * direction to the irradiance-weighted mean of its cells' directions, to
 * first order in the spread of the cells' centroids C_b: int rho f u dA ~
 * W f u + J_u C_b grad f, J_u = (R / |p|) (I - u u^T) the change of the
 * direction with the point, f = (n.s)(n.r_e - R) |p|^-3 the kernel.  The
 * full sum takes each cell at its centroid, so C_b is the patch's spread
 * M2 - W c c^T less its cells' own (those of flat rectangles, va and vb
 * per unit of W along north and east). */
static void dir_shift(const struct umb_alb_walk *w, const double mo[SAT_CH], double va, double vb,
		      double s[3])
{
	const double R = UMB_ALBEDO_R_EARTH_M;
	double W = mo[0], c[3] = { mo[1] / W, mo[2] / W, mo[3] / W }, p[3];
	double cl = sqrt(c[0] * c[0] + c[1] * c[1]);
	if (!(cl > 1e-9))
		return; /* a patch about a pole: no shift */
	double ex = -c[1] / cl, ey = c[0] / cl, nx = -c[2] * ey, ny = c[2] * ex, nz = cl;
	va *= W;
	vb *= W * cl * cl;
	double C[6] = { mo[4] - W * c[0] * c[0] - va * nx * nx - vb * ex * ex,
			mo[5] - W * c[1] * c[1] - va * ny * ny - vb * ey * ey,
			mo[6] - W * c[2] * c[2] - va * nz * nz,
			mo[7] - W * c[0] * c[1] - va * nx * ny - vb * ex * ey,
			mo[8] - W * c[0] * c[2] - va * nx * nz,
			mo[9] - W * c[1] * c[2] - va * ny * nz };
	for (int q = 0; q < 3; q++)
		p[q] = R * c[q] - w->r_e[q];
	double P2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2], iP = 1.0 / sqrt(P2), g = iP * iP * iP;
	double a = w->emit ? 1.0 : c[0] * w->sun[0] + c[1] * w->sun[1] + c[2] * w->sun[2];
	double b = c[0] * w->r_e[0] + c[1] * w->r_e[1] + c[2] * w->r_e[2] - R;
	double gf[3], v[3], u[3];
	for (int q = 0; q < 3; q++)
		gf[q] = g * (b * w->sun[q] + a * w->r_e[q]) - 3.0 * a * b * R * g * iP * iP * p[q];
	v[0] = C[0] * gf[0] + C[3] * gf[1] + C[4] * gf[2];
	v[1] = C[3] * gf[0] + C[1] * gf[1] + C[5] * gf[2];
	v[2] = C[4] * gf[0] + C[5] * gf[1] + C[2] * gf[2];
	for (int q = 0; q < 3; q++)
		u[q] = p[q] * iP;
	double uv = u[0] * v[0] + u[1] * v[1] + u[2] * v[2], k = w->k * R * iP;
	for (int q = 0; q < 3; q++)
		s[q] += k * (v[q] - u[q] * uv);
}

struct rect {
	uint32_t i0, i1, j0, j1;
};

/* the walk's constants */
struct pwalk {
	struct umb_alb_walk w;
	const struct umb_albedo_map *m;
	const struct umb_alb_patch_cfg *cfg;
	struct umb_alb_bins *bins;
	const double (*dcm_be)[3];
	double rad2_max, edge_sin, va, vb;
	double dlat, dlon;    /* a cell's sides (rad) */
	double rad2_level0;   /* (UMB_ALBEDO_PATCH_RAD_MAX)^2: the cube maps' level 0 */
	size_t n_heap;
	double est;           /* sum of the estimates of the patches in the heap (W/m^2 m^2) */
};

/* the local curvature (m^2/rad^2) and largest |F_n| (m^2) of the table
 * about the ECEF direction p (any length), from the cube map of the
 * finest level whose patches are at least a2max^(1/2) across */
static inline void local_table(const struct pwalk *pw, const double p[3], double a2max, double *h,
			       double *f)
{
	const double (*d)[3] = pw->dcm_be;
	double u[3] = { d[0][0] * p[0] + d[0][1] * p[1] + d[0][2] * p[2],
			d[1][0] * p[0] + d[1][1] * p[1] + d[1][2] * p[2],
			d[2][0] * p[0] + d[2][1] * p[1] + d[2][2] * p[2] };
	size_t x = umb_alb_cube_texel_n(u, UMB_ALB_PATCH_CUBE_N);
	int l = 0;
	double lim2 = 0.25 * pw->rad2_level0;
	while (l + 1 < UMB_ALB_PATCH_LEVELS && a2max <= lim2) {
		l++;
		lim2 *= 0.25;
	}
	*h = (double)pw->cfg->cube_h[l][x];
	*f = (double)pw->cfg->cube_f[l][x];
}

enum { R_DROP, R_PATCH, R_SPLIT, R_SOFT, R_CELL };

/* What to do with rectangle q: R_DROP (wholly beyond the horizon or dark),
 * R_CELL (a single cell), R_SPLIT (larger than the fixed limits: rad_max
 * seen from the spacecraft, twice that on the ground over the distance,
 * edge_rad on the ground for one an edge crosses), else R_PATCH (wholly
 * lit and seen) or R_SOFT with *rate, the error estimate per W/m^2 of its
 * irradiance (m^2; times 1 / c in N), and *split_lat, the side to halve
 * when it is refined; for R_SOFT also *e_up_rate, its irradiance's upper
 * bound per unit of W (W/m^2 / m^2), and *f_loc, the local largest |F_n|. */
static int classify_rect(const struct pwalk *pw, const struct rect *q, double *rate, int *split_lat,
			 double *e_up_rate, double *f_loc)
{
	const double R = UMB_ALBEDO_R_EARTH_M;
	const struct umb_albedo_map *m = pw->m;
	const struct umb_alb_walk *w = &pw->w;
	const size_t nl = m->n_lat, nn = m->n_lon;
	const uint32_t nr = q->i1 - q->i0, nc = q->j1 - q->j0;
	if (nr == 1 && nc == 1)
		return R_CELL;
	const double dlat = pw->dlat, dlon = pw->dlon;
	const double *lat_cs = m->patch_lat_cs, *lon_cs = m->patch_lon_cs, *hw_cs = m->patch_hw_cs;
	/* centre and angular radius: the farthest point of a rectangle at most
	 * pi wide and pi / 2 tall is a corner */
	const double *cl = lat_cs + 2 * (q->i0 + q->i1), *ol = lon_cs + 2 * (q->j0 + q->j1);
	double c[3] = { cl[0] * ol[0], cl[0] * ol[1], cl[1] }, cr = -1.0, sr = 0.0;
	if (2 * nc <= nn && 2 * nr <= nl) {
		const double *l0 = lat_cs + 4 * q->i0, *l1 = lat_cs + 4 * q->i1, *h = hw_cs + 2 * nc;
		double a = cl[0] * l0[0] * h[0] + cl[1] * l0[1];
		double b = cl[0] * l1[0] * h[0] + cl[1] * l1[1];
		cr = (a < b ? a : b) - 1e-12;
		sr = sqrt(max2(0.0, 1.0 - cr * cr));
	}
	double zn, zf, sn, sf;
	umb_alb_cap_bounds(c, cr, sr, w->zen, &zn, &zf);
	if (w->emit) {
		sn = sf = 1.0;
	} else {
		umb_alb_cap_bounds(c, cr, sr, w->sun, &sn, &sf);
	}
	if (zn <= w->cos_h || sn <= 0.0)
		return R_DROP;
	double tall = dlat * nr;
	double wide = dlon * nc * (2 * q->i0 < nl && 2 * q->i1 > nl ? 1.0 :
				   max2(lat_cs[4 * q->i0], lat_cs[4 * q->i1]));
	*split_lat = tall >= wide;
	if (!(cr > 0.0))
		return R_SPLIT;
	/* apparent sides, from the nearest distance: each side times the sine
	 * of its angle to the line of sight */
	double p[3] = { R * c[0] - w->r_e[0], R * c[1] - w->r_e[1], R * c[2] - w->r_e[2] };
	double d2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
	double pn = -cl[1] * (ol[0] * p[0] + ol[1] * p[1]) + cl[0] * p[2];
	double pe = -ol[1] * p[0] + ol[0] * p[1];
	double idl2 = 1.0 / max2(R * R + w->r * w->r - 2.0 * R * w->r * zn, 1.0);
	double an2 = R * R * tall * tall * (1.0 - pn * pn / d2) * idl2;
	double ae2 = R * R * wide * wide * (1.0 - pe * pe / d2) * idl2;
	double g2 = R * R * max2(tall * tall, wide * wide) * idl2, a2 = an2 + ae2;
	int edge = !(zf > w->cos_h && sf > 0.0);
	if (max2(an2, ae2) > pw->rad2_max || g2 > 4.0 * pw->rad2_max || (edge && sr > pw->edge_sin))
		return R_SPLIT;
	double h, f;
	local_table(pw, p, max2(an2, ae2), &h, &f);
	/* the kernel's error relative to the cells' own sum, g = the size on
	 * the ground over the nearest distance: within g (0.01 + 0.4 g^2) over a
	 * sweep of 20,000 rectangles of 1..12 x 1..12 cells at 700 km (third
	 * order; below g = 0.2 the cells cut near nadir, ~1e-3 of theirs,
	 * dominate) */
	double g1 = sqrt(g2), kern = f * g1 * (0.01 + 0.4 * g2), spread = h * a2 / 24.0;
	/* refine the side that looks larger, or is larger on the ground when
	 * the kernel's part leads */
	if (!(kern > spread))
		*split_lat = an2 >= ae2;
	if (!edge) {
		*rate = UMB_ALB_PATCH_CAL * spread + UMB_ALB_PATCH_CAL_KERN * kern;
		return R_PATCH;
	}
	/* an edge: its direction within a quarter of its size; its irradiance
	 * anywhere between 0 and the upper bound k W max(n.s) max(cos t_sat) /
	 * d_min^2 (its soft value may be 0 with some light in a corner):
	 * *e_up_rate times W */
	*rate = UMB_ALB_PATCH_CAL * 0.25 * f * sqrt(a2) + UMB_ALB_PATCH_CAL_KERN * kern;
	*e_up_rate = w->k * (w->emit ? 1.0 : sn) * w->r * (zn - w->cos_h) * idl2 * sqrt(idl2);
	*f_loc = f;
	return R_SOFT;
}

/* one source of irradiance e with E u = s into the bins */
static inline void put(const struct pwalk *pw, double e, const double s[3], double spread)
{
	const struct umb_alb_walk *w = &pw->w;
	double sn = sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]), u[3];
	if (!(e > 0.0) || !(sn > 0.0))
		return;
	for (int q = 0; q < 3; q++)
		u[q] = s[q] / sn;
	struct umb_albedo_result *res = w->res;
	res->e_total_W_m2 += e;
	umb_v3_add(res->s_e, res->s_e, s);
	res->e_nadir_W_m2 += -umb_v3_dot(s, w->zen);
	res->n_sources++;
	res->spread_W_m2 += spread;
	umb_alb_bins_add(pw->bins, u, e);
}

/* a single cell, as the full sum takes it */
static void put_cell(struct pwalk *pw, const struct rect *q)
{
	const struct umb_albedo_map *m = pw->m;
	const struct umb_albedo_node *nd = m->node + m->leaf[q->i0 * m->n_lon + (q->j0 % m->n_lon)];
	int k = umb_alb_classify(&pw->w, nd->c_e, nd->cos_r, nd->sin_r);
	if (k) {
		double e = 0.0, s[3] = { 0, 0, 0 };
		umb_alb_leaf_as(&pw->w, nd, k, &e, s);
		put(pw, e, s, 0.0);
	}
}

/* the two halves of q: of its latitude side (split_lat, and more than one
 * row) or of its columns; j0 stays below n_lon (a right half wholly past
 * the last column wraps) */
static void halves(const struct rect *q, int split_lat, uint32_t n_lon, struct rect *a,
		   struct rect *b)
{
	*a = *q;
	*b = *q;
	if ((split_lat && q->i1 - q->i0 > 1) || q->j1 - q->j0 == 1) {
		a->i1 = b->i0 = q->i0 + (q->i1 - q->i0) / 2;
	} else {
		uint32_t jm = q->j0 + (q->j1 - q->j0) / 2;
		a->j1 = jm;
		b->j0 = jm >= n_lon ? jm - n_lon : jm;
		b->j1 = jm >= n_lon ? q->j1 - n_lon : q->j1;
	}
}

/* the heap (largest estimate first) */
static void heap_up(struct umb_alb_patch *hp, size_t i)
{
	struct umb_alb_patch x = hp[i];
	while (i > 0) {
		size_t up = (i - 1) / 2;
		if (!(hp[up].est < x.est))
			break;
		hp[i] = hp[up];
		i = up;
	}
	hp[i] = x;
}

static void heap_down(struct umb_alb_patch *hp, size_t n, size_t i)
{
	struct umb_alb_patch x = hp[i];
	for (;;) {
		size_t l = 2 * i + 1, r = l + 1, big = i;
		double be = x.est;
		if (l < n && hp[l].est > be)
			big = l, be = hp[l].est;
		if (r < n && hp[r].est > be)
			big = r;
		if (big == i)
			break;
		hp[i] = hp[big];
		i = big;
	}
	hp[i] = x;
}

/* Take rectangle q: drop it, bin a single cell, halve one over the fixed
 * limits (onto the stack st), or evaluate a patch into the heap (binned at
 * once when the heap is full). */
static void take(struct pwalk *pw, const struct rect *q, struct rect *st, int *top)
{
	double rate = 0.0, e_up_rate = 0.0, f_loc = 0.0;
	int split_lat = 0;
	int k = classify_rect(pw, q, &rate, &split_lat, &e_up_rate, &f_loc);
	if (k == R_DROP)
		return;
	if (k == R_CELL) {
		put_cell(pw, q);
		return;
	}
	if (k == R_SPLIT) {
		if (*top + 2 > RECT_STACK)
			return; /* never: the depth is at most log2 of the cells */
		halves(q, split_lat, (uint32_t)pw->m->n_lon, &st[*top], &st[*top + 1]);
		*top += 2;
		return;
	}
	struct umb_alb_patch pt = { .i0 = q->i0, .i1 = q->i1, .j0 = q->j0, .j1 = q->j1,
				    .split_lat = (uint8_t)split_lat };
	double mo[SAT_CH];
	const struct umb_albedo_map *m = pw->m;
	rect_moments(m, q->i0, q->i1, q->j0, q->j1, mo);
	if (k == R_PATCH) {
		umb_alb_piece2(&pw->w, mo[0], mo + 1, mo + 4, &pt.e, pt.s, &pt.spread);
		if (pt.e > 0.0)
			dir_shift(&pw->w, mo, pw->va, pw->vb, pt.s);
	} else {
		double ha = 0.5 * pw->dlat * (q->i1 - q->i0);
		double hb = 0.5 * pw->dlon * (q->j1 - q->j0) * m->patch_lat_cs[2 * (q->i0 + q->i1)];
		umb_alb_piece_soft(&pw->w, mo + 1, ha, hb, &pt.e, pt.s);
	}
	pt.est = rate * pt.e;
	if (k == R_SOFT) {
		/* its irradiance within the larger of itself and what the bound
		 * leaves above it: kept, and halved, even when it is 0 */
		double e_up = e_up_rate * mo[0];
		pt.est += UMB_ALB_PATCH_SOFT * f_loc * max2(pt.e, e_up - pt.e);
	}
	if (!(pt.est > 0.0) && !(pt.e > 0.0))
		return;
	if (pw->n_heap < pw->cfg->heap_cap) {
		pw->cfg->heap[pw->n_heap] = pt;
		heap_up(pw->cfg->heap, pw->n_heap++);
		pw->est += pt.est;
	} else {
		put(pw, pt.e, pt.s, pt.spread); /* no room: as it is, its estimate kept */
		pw->est += pt.est;
	}
}

void umb_alb_patches_bins(const struct umb_albedo_map *m, const double r_e[3], const double sun_e[3],
			  double phi_W_m2, const struct umb_albedo_opts *opts,
			  const struct umb_alb_patch_cfg *cfg, struct umb_alb_bins *bins,
			  struct umb_albedo_result *res, double *est_N, size_t *n_patches)
{
	struct pwalk pw;
	struct umb_alb_walk *w = &pw.w;
	*n_patches = 0;
	*est_N = 0.0;
	if (!umb_alb_walk_init(w, m, r_e, sun_e, phi_W_m2, opts, res))
		return;
	const size_t nl = m->n_lat, nn = m->n_lon;
	const double dlat = M_PI / (double)nl, dlon = 2.0 * M_PI / (double)nn;
	pw.m = m;
	pw.cfg = cfg;
	pw.bins = bins;
	pw.dcm_be = bins->dcm_be;
	pw.rad2_max = cfg->rad_max * cfg->rad_max;
	pw.rad2_level0 = UMB_ALBEDO_PATCH_RAD_MAX * UMB_ALBEDO_PATCH_RAD_MAX;
	pw.edge_sin = sin(0.5 * cfg->edge_rad);
	pw.dlat = dlat;
	pw.dlon = dlon;
	pw.va = dlat * dlat / 12.0;
	pw.vb = dlon * dlon / 12.0;
	pw.n_heap = 0;
	pw.est = 0.0;
	/* the cap's bounding rectangle of cells */
	double lat_s = asin(fmax(-1.0, fmin(1.0, w->zen[2]))), lon_s = atan2(w->zen[1], w->zen[0]);
	double g = w->gamma_h;
	long i0 = (long)floor((lat_s - g + M_PI_2) / dlat), i1 = (long)ceil((lat_s + g + M_PI_2) / dlat);
	i0 = i0 < 0 ? 0 : i0;
	i1 = i1 > (long)nl ? (long)nl : i1;
	long j0 = 0, j1 = (long)nn;
	if (fabs(lat_s) + g < M_PI_2 - 1e-9) {
		double hw = asin(fmin(1.0, sin(g) / cos(lat_s)));
		j0 = (long)floor((lon_s - hw + M_PI) / dlon);
		j1 = (long)ceil((lon_s + hw + M_PI) / dlon);
		if (j1 - j0 >= (long)nn) {
			j0 = 0;
			j1 = (long)nn;
		} else if (j0 < 0) {
			j0 += (long)nn;
			j1 += (long)nn;
		} else if (j0 >= (long)nn) {
			j0 -= (long)nn;
			j1 -= (long)nn;
		}
	}
	/* 1: down to the fixed limits */
	struct rect st[RECT_STACK];
	int top = 0;
	if (i1 > i0)
		st[top++] = (struct rect){ (uint32_t)i0, (uint32_t)i1, (uint32_t)j0, (uint32_t)j1 };
	while (top) {
		struct rect q = st[--top];
		take(&pw, &q, st, &top);
	}
	/* 2: halve the patch of the largest estimate until their sum is within
	 * the tolerance (times c: the estimates are per unit of c) */
	const double target = cfg->tol_N * C_LIGHT;
	struct umb_alb_patch *hp = cfg->heap;
	while (pw.est > target && pw.n_heap > 0) {
		struct umb_alb_patch pt = hp[0];
		hp[0] = hp[--pw.n_heap];
		if (pw.n_heap)
			heap_down(hp, pw.n_heap, 0);
		pw.est -= pt.est;
		struct rect half[RECT_STACK], whole = { pt.i0, pt.i1, pt.j0, pt.j1 };
		int nh = 2;
		halves(&whole, pt.split_lat, (uint32_t)nn, &half[0], &half[1]);
		while (nh) {
			struct rect q = half[--nh];
			take(&pw, &q, half, &nh);
		}
	}
	/* 3: the patches into the bins, in the heap's order */
	for (size_t i = 0; i < pw.n_heap; i++)
		put(&pw, hp[i].e, hp[i].s, hp[i].spread);
	*n_patches = pw.n_heap;
	*est_N = (pw.est > 0.0 ? pw.est : 0.0) / C_LIGHT;
}
