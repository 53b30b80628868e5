/* The albedo force by blocks of cells with a certified bound against the
 * full cell sum (lib/rt/albedo_bins.h umb_alb_blocks_bins, docs/physics.md
 * "Albedo force").
 *
 * The map's quadtree is walked as the per-cell walk walks it (a node is
 * dropped when its nested cap is beyond the horizon or dark; a cell is
 * taken by umb_alb_leaf, the full sum's own treatment, so its source is
 * the full sum's to the bit), but a node wholly lit and seen whose cells
 * the full sum takes each by the second-order rule may be one source, the
 * second-order rule on the node's own moments, when the bound of what that
 * changes in the force is within the node's share of the tolerance.  The
 * bound of a node B against the sum over its cells k, F = sum E_k F_n(u_k)
 * / c (bilinear lookups):
 *
 *   |F_B - F_cells| <= (eps_E F_max + (E_B + eps_E)(G_el t + G_az t_az)) / c
 *
 * - eps_E >= |E_B - sum E_k|: both are the second-order rule about a
 *   centroid (B's and each cell's) of f(x) = (x.s)(x.r - R)|R x - r|^-3
 *   (times phi / pi); the rule is exact for quadratics, so each differs
 *   from the integral by the third-order Taylor remainder, at most
 *   (1/6) int rho |D^3 f(xi)[d, d, d]| dA, xi on the segment from the
 *   centroid to the point, inside the hull of B's nested cap.  With
 *   |D^n |p|^-3 [v..v]| <= n! C_n^(3/2)(1) |p|^-3-n (the Gegenbauer
 *   polynomials' largest value, at 1: 3, 12, 60 for n = 1, 2, 3), a = x.s
 *   <= a_max, b = x.r - R <= b_max, |p| = |R x - r| >= d_min over the hull
 *   and |d.r| <= |d| r_t + |d.c_e| r (r_t = |r x c_e|, |d.c_e| <= h):
 *     |D^3 f[d^3]| <= |d|^3 (60 R^3 a b / p^6 + 36 R^2 (b + a r_t) / p^5
 *                    + 18 R r_t / p^4) + |d|^2 h r (36 R^2 a / p^5 + 18 R / p^4),
 *   integrated with int rho |d|^2 = w (1 - |c|^2) and int rho |d|^3 <=
 *   max |d| times that (made at load, umbra/albedo.h s2_m2 .. s3_cells_m2).
 * - the directions: a cell's centroid and B's are in the hull of B's
 *   nested cap (diameter 2 R sin r_n, at least d_min from the spacecraft),
 *   so their directions are within t = 2 asin(R sin r_n / d_min); in the
 *   table's (azimuth, elevation) that is t of elevation and t_az = asin(sin
 *   t / cos el) of azimuth (pi when the cone holds a pole); the bilinear
 *   table is piecewise bilinear and continuous in (az, el), so F_n moves by
 *   at most G_az t_az + G_el t (G the largest node difference per unit
 *   angle along each axis, albedo_bins.c).
 * - F_max: the largest |F_n| of the table.
 *
 * Shares: B is one source when its bound is within tol_N (E_B - eps_E) /
 * E_U, E_U = (phi / pi) rho_max Omega (Omega the Earth's solid angle seen
 * from the spacecraft) an upper bound of the exact irradiance, so that the
 * accepted bounds add up to about tol_N at most; the bound reported is
 * their sum (and the bins' angle and rounding part), whatever the shares.
 * No allocation (a fixed stack).
 */

#include <math.h>

#include "umbra/albedo.h"
#include "umbra/vecmath.h"

#include "albedo_bins.h"
#include "albedo_walk.h"

#define C_LIGHT 299792458.0
#define NODE_STACK 128 /* > tree depth: 2 log2(cells) + 2 */

static void bins_sink(void *ctx, const double u_e[3], double e_W_m2)
{
	umb_alb_bins_add(ctx, u_e, e_W_m2);
}

/* B as one source when its bound fits its share: 1 (done, *bound_Nc the
 * bound times c), 0 (descend). */
static int try_block(const struct umb_alb_walk *w, const struct umb_albedo_node *nd,
		     const struct umb_alb_bins *bins, double share_m2, double *bound_Nc)
{
	const double R = UMB_ALBEDO_R_EARTH_M, r = w->r;
	double zn, zf, sn = 1.0, sf = 1.0;
	if (!(nd->cos_rn > 0.0))
		return 0;
	umb_alb_cap_bounds(nd->c_e, nd->cos_rn, nd->sin_rn, w->zen, &zn, &zf);
	if (!(zf > w->cos_h + 1e-12))
		return 0; /* not wholly seen */
	if (!w->emit) {
		umb_alb_cap_bounds(nd->c_e, nd->cos_rn, nd->sin_rn, w->sun, &sn, &sf);
		if (!(sf > 1e-12))
			return 0; /* not wholly lit */
	}
	double dl = sqrt(fmax(R * R + r * r - 2.0 * R * r * zn, 0.0));
	/* every cell small seen from the spacecraft (the full sum's second-order
	 * piece, not cut): the cells' caps are within the nested cap */
	if (!(2.0 * R * nd->sin_r_cells <= (1.0 - 1e-9) * w->block_rad * dl))
		return 0;
	/* |R x - r| over the hull: |x| >= cos r_n */
	double dmin = dl - R * (1.0 - nd->cos_rn);
	if (!(dmin > 0.0))
		return 0;
	if (!(nd->w_m2 > 0.0))
		return 1; /* all dark cells: nothing from any */
	/* the cells' centroids are within s3 / s2 (max |n - c| over the nested
	 * cap, whose hull holds them) of B's centroid c, so their directions
	 * within t of B's; the bound below is at least G_el t E_B, so no share
	 * below that can hold it */
	double t = 2.0 * asin(fmin(1.0, 0.5 * R * (nd->s3_m2 / nd->s2_m2) / dmin));
	if (!(bins->slope_el * t < share_m2))
		return 0;
	double e = 0.0, s[3] = { 0, 0, 0 };
	umb_alb_piece2(w, nd->w_m2, nd->m_e, nd->m2_e, &e, s, NULL);
	/* the irradiance remainders */
	double a = w->emit ? 1.0 : sn, b = r * zn - R, cx[3];
	umb_v3_cross(cx, w->r_e, nd->c_e);
	double rt = umb_v3_norm(cx);
	double cos_rc = sqrt(fmax(0.0, 1.0 - nd->sin_r_cells * nd->sin_r_cells));
	double h = 1.0 - cos_rc * nd->cos_rn;
	double id = 1.0 / dmin, id2 = id * id, id4 = id2 * id2, id5 = id4 * id, id6 = id4 * id2;
	double k3, k2;
	if (w->emit) {
		/* no Sun factor: f = b g, D^3 f = b g''' + 3 b' g'' */
		k3 = 60.0 * R * R * R * b * id6 + 36.0 * R * R * rt * id5;
		k2 = r * 36.0 * R * R * id5;
	} else {
		k3 = 60.0 * R * R * R * a * b * id6 + 36.0 * R * R * (b + a * rt) * id5 + 18.0 * R * rt * id4;
		k2 = r * (36.0 * R * R * a * id5 + 18.0 * R * id4);
	}
	double eps = w->k * (k3 * (nd->s3_m2 + nd->s3_cells_m2) + k2 * h * (nd->s2_m2 + nd->s2_cells_m2)) /
		     6.0 * (1.0 + 1e-9) + 1e-12 * e;
	if (!(e > eps))
		return 0;
	/* the directions, in the table's azimuth and elevation */
	double sn3 = umb_v3_norm(s), ub[3];
	const double (*D)[3] = bins->dcm_be;
	for (int q = 0; q < 3; q++)
		ub[q] = (D[q][0] * s[0] + D[q][1] * s[1] + D[q][2] * s[2]) / sn3;
	double el = asin(fmax(-1.0, fmin(1.0, ub[2])));
	double taz = t + fabs(el) < M_PI_2 - 1e-9 ? asin(fmin(1.0, sin(t) / cos(el))) : M_PI;
	double bnd = eps * bins->f_max + (e + eps) * (bins->slope_el * t + bins->slope_az * taz);
	if (!(bnd <= share_m2 * (e - eps)))
		return 0;
	umb_alb_emit(w, e, s, 0.0, 0.0);
	*bound_Nc += bnd;
	return 1;
}

void umb_alb_blocks_bins(const struct umb_albedo_map *m, const double r_e[3], const double sun_e[3],
			 double phi_W_m2, const struct umb_albedo_opts *opts, double tol_N,
			 struct umb_alb_bins *bins, struct umb_albedo_result *res, double *bound_N,
			 size_t *n_blocks)
{
	const double R = UMB_ALBEDO_R_EARTH_M;
	struct umb_alb_walk w;
	*bound_N = 0.0;
	*n_blocks = 0;
	if (!umb_alb_walk_init(&w, m, r_e, sun_e, phi_W_m2, opts, res))
		return;
	w.per_cell = 1;
	w.src = bins_sink;
	w.ctx = bins;
	double q = R / w.r, omega = 2.0 * M_PI * (1.0 - sqrt(fmax(0.0, 1.0 - q * q)));
	double e_u = w.k * m->refl_max * omega, share = e_u > 0.0 ? tol_N * C_LIGHT / e_u : 0.0;
	double bound_c = 0.0;
	int32_t st[NODE_STACK];
	int top = 0;
	st[top++] = 0;
	while (top) {
		const struct umb_albedo_node *nd = m->node + st[--top];
		if (nd->child[0] < 0) {
			double e = 0.0, s[3] = { 0, 0, 0 };
			umb_alb_leaf(&w, nd, &e, s);
			umb_alb_emit(&w, e, s, 0.0, 0.0);
			continue;
		}
		if (umb_alb_nested_dropped(&w, nd))
			continue;
		if (share > 0.0 && try_block(&w, nd, bins, share, &bound_c)) {
			++*n_blocks;
			continue;
		}
		st[top++] = nd->child[1];
		st[top++] = nd->child[0];
	}
	double sn = umb_v3_norm(res->s_e);
	if (sn > 0.0)
		umb_v3_scale(res->u_mean_e, res->s_e, 1.0 / sn);
	*bound_N = bound_c / C_LIGHT;
}
