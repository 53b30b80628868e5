/* The per-cell albedo sum by a flat pass over the map's bands
 * (umbra/albedo.h umb_albedo_irradiance_flat, docs/physics.md "Albedo
 * force").
 *
 * The per-cell walk (umb_albedo_irradiance with per_cell) counts every map
 * cell by its own cap: dropped, one second-order piece (wholly lit, seen
 * and small seen from the spacecraft), one soft piece (crossed by the
 * horizon or the terminator) or cut.  Here the cells are taken band by
 * band without the quadtree: in a band of latitude phi the angle th from a
 * unit axis a (the zenith, the Sun) of the cell centre at longitude lon is
 * cos th = sin phi a_z + cos phi |a_xy| cos(lon - lon_a), so the cells
 * that can be seen and lit, and those that surely are wholly seen, lit and
 * small, are arcs of longitude in closed form (margins of FLAT_MARGIN_RAD
 * on the angles, far above rounding).  The surely-inner cells take the
 * second-order rule directly; every other candidate cell is classified by
 * the same function as in the walk (umb_alb_leaf).  Each cell so gives the
 * same source, to the bit, as the per-cell walk; only the order of the
 * sources differs.  No allocation.
 */
#include "umbra/albedo.h"

#include <math.h>

#include "umbra/vecmath.h"

#include "albedo_bins.h"
#include "albedo_walk.h"

#define FLAT_MARGIN_RAD 1e-7

/* Half-width (rad) of the arc of longitudes about the axis's where the
 * band's cell centres (sl, cl: sine and cosine of its latitude) are within
 * the angle t of the unit axis (a_z, |a_xy| = rho): -1 none, M_PI all. */
static double arc_half(double sl, double cl, double a_z, double rho, double t)
{
	if (t >= M_PI)
		return M_PI;
	if (t <= 0.0)
		return -1.0;
	double ct = cos(t), A = sl * a_z, B = cl * rho;
	if (!(B > 1e-300))
		return A > ct ? M_PI : -1.0;
	double x = (ct - A) / B;
	if (x >= 1.0)
		return -1.0;
	if (x <= -1.0)
		return M_PI;
	return acos(x);
}

/* The columns whose centres are within dh of the longitude lon (start j0
 * in [0, n), count; a count of n: all), one more on each side. */
static void arc_columns(double lon, double dh, size_t n, long *j0, long *cnt)
{
	const double dlon = 2.0 * M_PI / (double)n;
	if (dh >= M_PI) {
		*j0 = 0;
		*cnt = (long)n;
		return;
	}
	long lo = (long)ceil((lon - dh + M_PI) / dlon - 0.5) - 1;
	long hi = (long)floor((lon + dh + M_PI) / dlon - 0.5) + 1;
	long c = hi - lo + 1;
	if (c >= (long)n) {
		*j0 = 0;
		*cnt = (long)n;
		return;
	}
	lo %= (long)n;
	if (lo < 0)
		lo += (long)n;
	*j0 = lo;
	*cnt = c;
}

static double wrap_pi(double x)
{
	if (x > M_PI)
		x -= 2.0 * M_PI;
	else if (x < -M_PI)
		x += 2.0 * M_PI;
	return x;
}

/* One band: the cells of columns [j0, j1) (taken modulo n_lon). */
struct band {
	size_t i;
	double dz_in, ds_in, dsm; /* surely inner: |dlon_z| < dz_in, |dlon_s| < ds_in, |dlon_z| > dsm */
	double lon_z, lon_s;
	int exact;                /* every cell through umb_alb_leaf */
	struct umb_alb_bins *bins; /* the fused pass: inner cells straight to the bins */
};

/* A source of the fused pass: the bins, and of the result's sums only the
 * total and the count (what the force reports) */
static void inner_source(const struct umb_alb_walk *w, struct umb_alb_bins *bins, const double u[3],
			 double E)
{
	struct umb_albedo_result *res = w->res;
	res->e_total_W_m2 += E;
	res->n_sources++;
	umb_alb_bins_add(bins, u, E);
}

/* An inner cell (wholly lit, seen and small) of reflectivity rho in the
 * band of row constants rc (umbra/albedo.h row_cell) at the column of
 * cos, sin (cl, sl): the second-order rule of umb_alb_piece2 written in
 * the cell's frame (centroid, north, east), where its spread has four
 * entries the same for the whole band; the same value as umb_alb_piece2
 * on the cell's own moments to rounding.  The source goes to the bins. */
static void inner_cell(const struct umb_alb_walk *w, struct umb_alb_bins *bins, const double *rc,
		       double rho, double cl, double sl)
{
	const double R = UMB_ALBEDO_R_EARTH_M, *x = w->r_e, *sv = w->sun;
	const double al = rc[1], cxy = rc[2], cz = rc[3];
	double A = x[0] * cl + x[1] * sl, As = sv[0] * cl + sv[1] * sl;
	/* r and s in the cell's frame */
	double r1 = cxy * A + cz * x[2], r2 = -cz * A + cxy * x[2], r3 = -x[0] * sl + x[1] * cl;
	double s1 = cxy * As + cz * sv[2], s2 = -cz * As + cxy * sv[2], s3 = -sv[0] * sl + sv[1] * cl;
	double a = w->emit ? 1.0 : al * s1, b = al * r1 - R;
	w->res->n_evals++;
	if (!(a > 0.0) || !(b > 0.0) || !(rho > 0.0))
		return;
	double p1 = R * al - r1, p2 = -r2, p3 = -r3;
	double P2 = p1 * p1 + p2 * p2 + p3 * p3, P = sqrt(P2), iP = 1.0 / P;
	double g = iP * iP * iP, g5 = g * iP * iP, g7 = g5 * iP * iP;
	double cc = rho * rc[4], cn = rho * rc[5], nn = rho * rc[6], ee = rho * rc[7];
	double Cp1 = cc * p1 + cn * p2, Cp2 = cn * p1 + nn * p2, Cp3 = ee * p3;
	double Cs1 = cc * s1 + cn * s2, Cs2 = cn * s1 + nn * s2, Cs3 = ee * s3;
	double pCp = p1 * Cp1 + p2 * Cp2 + p3 * Cp3, trC = cc + nn + ee;
	double tr_Hg_C = R * R * (15.0 * g7 * pCp - 3.0 * g5 * trC);
	double gCp = (a * r1 + b * s1) * Cp1 + (a * r2 + b * s2) * Cp2 + (a * r3 + b * s3) * Cp3;
	double cross = 2.0 * (-3.0 * R * g5) * gCp;
	double ab2 = 2.0 * g * (Cs1 * r1 + Cs2 * r2 + Cs3 * r3);
	double E = w->k * (rho * rc[0] * a * b * g + 0.5 * (a * b * tr_Hg_C + cross + ab2));
	if (!(E > 0.0))
		return;
	double Rc = R * al * cxy, u[3] = { (Rc * cl - x[0]) * iP, (Rc * sl - x[1]) * iP,
					  (R * al * cz - x[2]) * iP };
	inner_source(w, bins, u, E);
}

/* A cell crossed by the horizon or the terminator, small enough to be one
 * soft piece (classify's 3): umb_alb_leaf's piece written in the frame of
 * the band (its centroid direction, north and east at it, and its
 * half-sizes the same for the whole band), the same value to rounding:
 * the lit and the seen factors, each linear across the piece, count by
 * the mean of their positive parts. */
static void soft_cell(const struct umb_alb_walk *w, struct umb_alb_bins *bins, const double *rc,
		      double rho, double cl, double sl)
{
	const double R = UMB_ALBEDO_R_EARTH_M, *x = w->r_e, *sv = w->sun;
	const double cxy = rc[2], cz = rc[3], ha = rc[8], hb = rc[9], r = w->r;
	w->res->n_evals++;
	double mn = rho * rc[0] * rc[1]; /* |M1| */
	if (!(mn > 0.0))
		return;
	double A = x[0] * cl + x[1] * sl, As = sv[0] * cl + sv[1] * sl;
	double r1 = cxy * A + cz * x[2], r2 = -cz * A + cxy * x[2], r3 = -x[0] * sl + x[1] * cl;
	double s1 = cxy * As + cz * sv[2], s2 = -cz * As + cxy * sv[2], s3 = -sv[0] * sl + sv[1] * cl;
	double x_zen = r1 / r - w->cos_h, hz = ha * fabs(r2 / r) + hb * fabs(r3 / r);
	double lit = w->emit ? mn : mn * umb_alb_soft_pos(s1, ha * fabs(s2) + hb * fabs(s3));
	double seen = umb_alb_soft_pos(x_zen, hz);
	if (!(lit > 0.0) || !(seen > 0.0))
		return;
	double p1 = R - r1, p2 = -r2, p3 = -r3, d2 = p1 * p1 + p2 * p2 + p3 * p3, d = sqrt(d2);
	double E = w->k * lit * (r * seen / d) / d2;
	double Rc = R * cxy, iP = 1.0 / d;
	double u[3] = { (Rc * cl - x[0]) * iP, (Rc * sl - x[1]) * iP, (R * cz - x[2]) * iP };
	inner_source(w, bins, u, E);
}

#if defined(__GNUC__) && !defined(UMB_ALB_NO_VEC)
typedef double alb_v2d __attribute__((vector_size(16)));

/* Two inner cells of a band at once (columns of cos, sin cs0 and cs1):
 * inner_cell's operations lane by lane (a pair of doubles in one SIMD
 * register where the target has one), so each source is inner_cell's
 * (-DUMB_ALB_NO_VEC: the scalar path alone, to check it; the sources then
 * reach the bins in another order, so the sums differ by rounding). */
static void inner_pair(const struct umb_alb_walk *w, struct umb_alb_bins *bins, const double *rc,
		       double rho0, double rho1, const double *cs0, const double *cs1)
{
	const double R = UMB_ALBEDO_R_EARTH_M, *x = w->r_e, *sv = w->sun;
	const double al = rc[1], cxy = rc[2], cz = rc[3];
	const alb_v2d cl = { cs0[0], cs1[0] }, sl = { cs0[1], cs1[1] }, rho = { rho0, rho1 };
	alb_v2d A = x[0] * cl + x[1] * sl, As = sv[0] * cl + sv[1] * sl;
	alb_v2d r1 = cxy * A + cz * x[2], r2 = -cz * A + cxy * x[2], r3 = -x[0] * sl + x[1] * cl;
	alb_v2d s1 = cxy * As + cz * sv[2], s2 = -cz * As + cxy * sv[2], s3 = -sv[0] * sl + sv[1] * cl;
	alb_v2d a = al * s1, b = al * r1 - R;
	if (w->emit)
		a = (alb_v2d){ 1.0, 1.0 };
	w->res->n_evals += 2;
	alb_v2d p1 = R * al - r1, p2 = -r2, p3 = -r3;
	alb_v2d P2 = p1 * p1 + p2 * p2 + p3 * p3, P = { sqrt(P2[0]), sqrt(P2[1]) }, iP = 1.0 / P;
	alb_v2d g = iP * iP * iP, g5 = g * iP * iP, g7 = g5 * iP * iP;
	alb_v2d cc = rho * rc[4], cn = rho * rc[5], nn = rho * rc[6], ee = rho * rc[7];
	alb_v2d Cp1 = cc * p1 + cn * p2, Cp2 = cn * p1 + nn * p2, Cp3 = ee * p3;
	alb_v2d Cs1 = cc * s1 + cn * s2, Cs2 = cn * s1 + nn * s2, Cs3 = ee * s3;
	alb_v2d pCp = p1 * Cp1 + p2 * Cp2 + p3 * Cp3, trC = cc + nn + ee;
	alb_v2d tr_Hg_C = R * R * (15.0 * g7 * pCp - 3.0 * g5 * trC);
	alb_v2d gCp = (a * r1 + b * s1) * Cp1 + (a * r2 + b * s2) * Cp2 + (a * r3 + b * s3) * Cp3;
	alb_v2d cross = 2.0 * (-3.0 * R * g5) * gCp;
	alb_v2d ab2 = 2.0 * g * (Cs1 * r1 + Cs2 * r2 + Cs3 * r3);
	alb_v2d E = w->k * (rho * rc[0] * a * b * g + 0.5 * (a * b * tr_Hg_C + cross + ab2));
	double Rc = R * al * cxy;
	alb_v2d u0 = (Rc * cl - x[0]) * iP, u1 = (Rc * sl - x[1]) * iP, u2 = (R * al * cz - x[2]) * iP;
	for (int k = 0; k < 2; k++) {
		if (!(a[k] > 0.0) || !(b[k] > 0.0) || !(rho[k] > 0.0) || !(E[k] > 0.0))
			continue;
		double u[3] = { u0[k], u1[k], u2[k] };
		inner_source(w, bins, u, E[k]);
	}
}
#endif

static void band_run(const struct umb_alb_walk *w, const struct band *b, long j0, long j1)
{
	const struct umb_albedo_map *m = w->m;
	const long n = (long)m->n_lon;
	const double dlon = 2.0 * M_PI / (double)n;
	const int32_t *leaf = m->leaf + b->i * m->n_lon;
	const double *rc = m->row_cell + UMB_ALBEDO_ROW_CELL * b->i, *rho = m->refl + b->i * m->n_lon;
	long held = -1; /* an inner cell waiting for a second one (the fused pass) */
	for (long j = j0; j < j1; j++) {
		long jj = j >= n ? j - n : j;
		double lon = -M_PI + dlon * ((double)jj + 0.5), e = 0.0, s[3] = { 0, 0, 0 };
		double dz = fabs(wrap_pi(lon - b->lon_z)), ds = fabs(wrap_pi(lon - b->lon_s));
		int inner = !b->exact && dz < b->dz_in && ds < b->ds_in && dz > b->dsm;
		if (inner && b->bins) {
#if defined(__GNUC__) && !defined(UMB_ALB_NO_VEC)
			if (held < 0) {
				held = jj;
				continue;
			}
			inner_pair(w, b->bins, rc, rho[held], rho[jj], m->col_cs + 2 * held,
				   m->col_cs + 2 * jj);
			held = -1;
#else
			inner_cell(w, b->bins, rc, rho[jj], m->col_cs[2 * jj], m->col_cs[2 * jj + 1]);
#endif
			continue;
		}
		const struct umb_albedo_node *nd = m->node + leaf[jj];
		if (b->bins) {
			/* the cell's own classification, then the band-frame pieces */
			int k = umb_alb_leaf_kind(w, nd);
			if (k == 1) {
				inner_cell(w, b->bins, rc, rho[jj], m->col_cs[2 * jj], m->col_cs[2 * jj + 1]);
				continue;
			}
			if (k == 3) {
				soft_cell(w, b->bins, rc, rho[jj], m->col_cs[2 * jj], m->col_cs[2 * jj + 1]);
				continue;
			}
			umb_alb_leaf_as(w, nd, k, &e, s);
		} else if (inner) {
			umb_alb_piece2(w, nd->w_m2, nd->m_e, nd->m2_e, &e, s, NULL);
		} else {
			umb_alb_leaf(w, nd, &e, s);
		}
		umb_alb_emit(w, e, s, 0.0, 0.0);
	}
	if (held >= 0)
		inner_cell(w, b->bins, rc, rho[held], m->col_cs[2 * held], m->col_cs[2 * held + 1]);
}

static void bins_sink(void *ctx, const double u_e[3], double e_W_m2)
{
	umb_alb_bins_add(ctx, u_e, e_W_m2);
}

static void flat(const struct umb_albedo_map *m, const double r_e[3], const double sun_e[3],
		 double phi_W_m2, const struct umb_albedo_opts *opts, umb_albedo_source_fn src,
		 void *ctx, struct umb_alb_bins *bins, struct umb_albedo_result *res)
{
	const double R = UMB_ALBEDO_R_EARTH_M, eps = FLAT_MARGIN_RAD;
	struct umb_alb_walk w;
	if (!umb_alb_walk_init(&w, m, r_e, sun_e, phi_W_m2, opts, res))
		return;
	w.per_cell = 1;
	w.src = bins ? bins_sink : src;
	w.ctx = bins ? (void *)bins : ctx;
	const size_t nlat = m->n_lat, nlon = m->n_lon;
	const double dlat = M_PI / (double)nlat, dlon = 2.0 * M_PI / (double)nlon;
	const double rho_z = hypot(w.zen[0], w.zen[1]), lon_z = atan2(w.zen[1], w.zen[0]);
	const double lat_z = atan2(w.zen[2], rho_z);
	double rho_s = 0.0, lon_s = 0.0;
	if (!w.emit) {
		rho_s = hypot(w.sun[0], w.sun[1]);
		lon_s = atan2(w.sun[1], w.sun[0]);
	}
	/* bands that can hold a seen cell: a cell's cap radius is at most
	 * half its meridian side plus half its widest parallel */
	double r_all = 0.5 * (dlat + dlon) + 1e-9, reach = w.gamma_h + r_all + eps + dlat;
	long i0 = (long)floor((lat_z - reach + M_PI_2) / dlat), i1 = (long)ceil((lat_z + reach + M_PI_2) / dlat);
	i0 = i0 < 0 ? 0 : i0;
	i1 = i1 > (long)nlat - 1 ? (long)nlat - 1 : i1;
	for (long i = i0; i <= i1; i++) {
		double rmax = m->row_rad[2 * i + 1], lat = -M_PI_2 + dlat * ((double)i + 0.5);
		double sl = sin(lat), cl = cos(lat);
		struct band b = { .i = (size_t)i, .lon_z = lon_z, .lon_s = lon_s, .bins = bins };
		double dz_out = arc_half(sl, cl, w.zen[2], rho_z, w.gamma_h + rmax + eps);
		if (dz_out < 0.0)
			continue;
		double ds_out = M_PI;
		b.ds_in = M_PI;
		if (!w.emit) {
			ds_out = arc_half(sl, cl, w.sun[2], rho_s, M_PI_2 + rmax + eps);
			if (ds_out < 0.0)
				continue;
			b.ds_in = arc_half(sl, cl, w.sun[2], rho_s, M_PI_2 - rmax - eps);
		}
		b.dz_in = arc_half(sl, cl, w.zen[2], rho_z, w.gamma_h - rmax - eps);
		/* small seen from the spacecraft (classify): the nearest distance
		 * at least 2 R sin(r) / block_rad, i.e. the nearest angle from the
		 * zenith at least th_small */
		double dmin = 2.0 * R * sin(rmax) / w.block_rad;
		double zs = (R * R + w.r * w.r - dmin * dmin) / (2.0 * R * w.r);
		double th_small = zs >= 1.0 ? 0.0 : zs <= -1.0 ? M_PI : acos(zs);
		b.dsm = th_small <= 0.0 ? -1.0 : arc_half(sl, cl, w.zen[2], rho_z, th_small + rmax + eps);
		b.exact = !(rmax < M_PI_2);
		/* the candidate columns: the seen arc and the lit arc */
		long za, zc, sa, sc;
		arc_columns(lon_z, dz_out, nlon, &za, &zc);
		arc_columns(lon_s, ds_out, nlon, &sa, &sc);
		const long n = (long)nlon;
		if (zc >= n && sc >= n) {
			band_run(&w, &b, 0, n);
			continue;
		}
		if (zc >= n || sc >= n) {
			long a = zc >= n ? sa : za, c = zc >= n ? sc : zc;
			band_run(&w, &b, a, a + c);
			continue;
		}
		for (long sh = -n; sh <= n; sh += n) {
			long lo = za > sa + sh ? za : sa + sh, hi = za + zc < sa + sh + sc ? za + zc : sa + sh + sc;
			if (hi <= lo)
				continue;
			if (lo < 0) {
				lo += n;
				hi += n;
			}
			band_run(&w, &b, lo, hi);
		}
	}
	double sn = umb_v3_norm(res->s_e);
	if (sn > 0.0)
		umb_v3_scale(res->u_mean_e, res->s_e, 1.0 / sn);
}

void umb_albedo_irradiance_flat(const struct umb_albedo_map *m, const double r_e[3],
				const double sun_e[3], double phi_W_m2,
				const struct umb_albedo_opts *opts, umb_albedo_source_fn src, void *ctx,
				struct umb_albedo_result *res)
{
	flat(m, r_e, sun_e, phi_W_m2, opts, src, ctx, NULL, res);
}

void umb_alb_flat_bins(const struct umb_albedo_map *m, const double r_e[3], const double sun_e[3],
		       double phi_W_m2, const struct umb_albedo_opts *opts, struct umb_alb_bins *bins,
		       struct umb_albedo_result *res)
{
	flat(m, r_e, sun_e, phi_W_m2, opts, NULL, NULL, bins, res);
}
