/* The albedo irradiance integral (umbra/albedo.h, docs/physics.md "Earth
 * albedo").
 *
 * Each cell k of reflectivity rho_k reflects as a Lambertian surface, so
 * the irradiance at the spacecraft (on a surface facing the piece) is
 *
 *     E = phi / pi  int_cell rho max(0, n.s) max(0, cos t_sat) / d^2 dA
 *
 * (Bhanderi 2005, eq. 4.9, written as an integral).  Summing the cell
 * centres (the toolbox's method) misses the terminator and the horizon by
 * half a cell and samples the 1/d^2 peak under the spacecraft with cells
 * larger than the altitude: -4 % at nadir from 300 km on the 5-degree map.
 * Here the map's quadtree is walked from the whole sphere down:
 *  - a node wholly beyond the horizon or on the night side is dropped
 *    (bounds from its centre and angular radius);
 *  - a node wholly lit and in view and small seen from the spacecraft
 *    (angular size <= block_rad) is one source: the lit factor is exact,
 *    phi/pi s.M with M = sum rho int e dA precomputed per node, and the
 *    kernel cos t_sat / d^2 is taken at the light centroid M/|M|, an error
 *    of second order in the angular size;
 *  - a single cell that is still crossed by the horizon or terminator, or
 *    too large seen from the spacecraft, is cut into 2 x 2 pieces, down to
 *    pieces of edge_fraction times the horizon radius at the edges, where
 *    the last pieces are clipped at their centroid (the integrand vanishes
 *    linearly there, so the clipping error is of second order too).
 * Nothing is allocated; the walk uses two fixed stacks.
 */
#include "umbra/albedo.h"

#include <math.h>
#include <string.h>

#include "umbra/vecmath.h"

#include "albedo_walk.h"

#define NODE_STACK 128 /* > tree depth: 2 log2(cells) + 2 */
#define PIECE_STACK 256 /* 3 per level x depth <= 40 */
#define MAX_PIECE_DEPTH 16

/* A piece with moment mo (sum rho int e dA, m^2), half-sizes a (rad,
 * north-south) and b (rad, east-west) about its centroid, or a = b = 0
 * when it lies wholly in the lit, seen region: adds its irradiance to *e
 * and E u to s.  The lit factor s.n and the seen factor n.zen - R/r are
 * each linear across a small piece, so a piece crossed by the terminator
 * or the horizon counts the mean of their positive parts. */
void umb_alb_piece_soft(const struct umb_alb_walk *w, const double mo[3], double a, double b, double *e,
		  double s[3])
{
	const double R = UMB_ALBEDO_R_EARTH_M;
	double mn = umb_v3_norm(mo), c[3], p[3];
	w->res->n_evals++;
	if (!(mn > 0.0))
		return;
	umb_v3_scale(c, mo, 1.0 / mn);
	double x_sun = w->emit ? 1.0 : umb_v3_dot(c, w->sun), x_zen = umb_v3_dot(c, w->zen) - w->cos_h;
	double lit = mn * x_sun, seen = x_zen;
	if (a > 0.0) {
		/* local north and east at c, and the spans of the two factors */
		double cl = hypot(c[0], c[1]), north[3], east[3];
		if (cl > 1e-12) {
			umb_v3_set(east, -c[1] / cl, c[0] / cl, 0.0);
			umb_v3_set(north, -c[2] * c[0] / cl, -c[2] * c[1] / cl, cl);
		} else {
			umb_v3_set(east, 0.0, 1.0, 0.0);
			umb_v3_set(north, 1.0, 0.0, 0.0);
		}
		double hs = a * fabs(umb_v3_dot(north, w->sun)) + b * fabs(umb_v3_dot(east, w->sun));
		double hz = a * fabs(umb_v3_dot(north, w->zen)) + b * fabs(umb_v3_dot(east, w->zen));
		lit = w->emit ? mn : mn * umb_alb_soft_pos(x_sun, hs);
		seen = umb_alb_soft_pos(x_zen, hz);
	}
	if (!(lit > 0.0) || !(seen > 0.0))
		return;
	for (int q = 0; q < 3; q++)
		p[q] = R * c[q] - w->r_e[q];
	double d2 = umb_v3_dot(p, p), d = sqrt(d2);
	double cos_sat = w->r * seen / d; /* (r c.zen - R) / d */
	double E = w->k * lit * cos_sat / d2;
	*e += E;
	umb_v3_axpy(s, s, E / d, p);
}

/* A piece wholly lit and seen, of moments W = sum rho A, M1 = sum rho
 * int e dA, M2 = sum rho int e e^T dA: second-order rule about the light
 * centroid c = M1 / W.  The integrand is f(n) = (n.s)(r_e.n - R) |R n -
 * r_e|^-3 (times phi / pi), a quadratic times g = |p|^-3; with C = M2 - W c
 * c^T the spread of the piece about c,
 *     int f ~ W f(c) + 1/2 tr(H_f(c) C)
 * (the linear term vanishes about the centroid), the error is of third
 * order in the angular size of the piece seen from the spacecraft. */
void umb_alb_piece2(const struct umb_alb_walk *w, double W, const double m1[3], const double m2[6],
		    double *e, double s[3], double *spread)
{
	const double R = UMB_ALBEDO_R_EARTH_M;
	w->res->n_evals++;
	if (!(W > 0.0))
		return;
	double c[3], p[3];
	umb_v3_scale(c, m1, 1.0 / W);
	double C[6] = { m2[0] - W * c[0] * c[0], m2[1] - W * c[1] * c[1], m2[2] - W * c[2] * c[2],
			m2[3] - W * c[0] * c[1], m2[4] - W * c[0] * c[2], m2[5] - W * c[1] * c[2] };
	for (int q = 0; q < 3; q++)
		p[q] = R * c[q] - w->r_e[q];
	double P2 = umb_v3_dot(p, p), P = sqrt(P2), iP = 1.0 / P;
	double g = iP * iP * iP, g5 = g * iP * iP, g7 = g5 * iP * iP;
	double a = w->emit ? 1.0 : umb_v3_dot(c, w->sun), b = umb_v3_dot(c, w->r_e) - R;
	if (!(a > 0.0) || !(b > 0.0))
		return;
	/* C v for the vectors needed: C p, C s, C r_e */
#define CV(o, v) do { \
		o[0] = C[0] * v[0] + C[3] * v[1] + C[4] * v[2]; \
		o[1] = C[3] * v[0] + C[1] * v[1] + C[5] * v[2]; \
		o[2] = C[4] * v[0] + C[5] * v[1] + C[2] * v[2]; \
	} while (0)
	double Cp[3], Cs[3];
	CV(Cp, p);
	CV(Cs, w->sun);
	double trC = C[0] + C[1] + C[2];
	/* H_g = R^2 (15 |p|^-7 p p^T - 3 |p|^-5 I), grad g = -3 R |p|^-5 p */
	double tr_Hg_C = R * R * (15.0 * g7 * umb_v3_dot(p, Cp) - 3.0 * g5 * trC);
	/* grad(ab) = a r_e + b s */
	double gab[3];
	for (int q = 0; q < 3; q++)
		gab[q] = a * w->r_e[q] + b * w->sun[q];
	double cross = 2.0 * (-3.0 * R * g5) * umb_v3_dot(gab, Cp);
	double ab2 = 2.0 * g * umb_v3_dot(Cs, w->r_e);
#undef CV
	double E = w->k * (W * a * b * g + 0.5 * (a * b * tr_Hg_C + cross + ab2));
	if (!(E > 0.0))
		return;
	*e += E;
	umb_v3_axpy(s, s, E * iP, p);
	/* the directions u = p / |p| of the pieces spread about p by the mean
	 * square angle R^2 (tr C - p.Cp / |p|^2) / (W |p|^2), and 1 - cos t =
	 * t^2 / 2 to second order */
	if (spread)
		*spread += 0.5 * E * R * R * fmax(0.0, trC - umb_v3_dot(p, Cp) / P2) / (W * P2);
}

void umb_alb_emit(const struct umb_alb_walk *w, double e, const double s[3], double spread, double edge)
{
	struct umb_albedo_result *res = w->res;
	double sn = umb_v3_norm(s), u[3];
	if (!(e > 0.0) || !(sn > 0.0))
		return;
	umb_v3_scale(u, s, 1.0 / sn);
	res->e_total_W_m2 += e;
	umb_v3_add(res->s_e, res->s_e, s);
	res->e_nadir_W_m2 += -umb_v3_dot(s, w->zen);
	res->n_sources++;
	res->spread_W_m2 += spread;
	res->edge_W_m2 += edge;
	if (w->src_ex)
		w->src_ex(w->ctx, u, e, spread, edge);
	else if (w->src)
		w->src(w->ctx, u, e);
}

/* Upper bound of a node's irradiance (W/m^2): k W max(n.s) max(cos t_sat)
 * / d_min^2, each factor at its extreme over the node's cap. */
static double node_bound(const struct umb_alb_walk *w, const struct umb_albedo_node *nd)
{
	const double R = UMB_ALBEDO_R_EARTH_M;
	double zn, zf, sn = 1.0, sf;
	umb_alb_cap_bounds(nd->c_e, nd->cos_r, nd->sin_r, w->zen, &zn, &zf);
	if (!w->emit)
		umb_alb_cap_bounds(nd->c_e, nd->cos_r, nd->sin_r, w->sun, &sn, &sf);
	double dl = sqrt(fmax(R * R + w->r * w->r - 2.0 * R * w->r * zn, 1.0));
	return w->k * nd->w_m2 * fmax(0.0, sn) * w->r * fmax(0.0, zn - w->cos_h) / (dl * dl * dl);
}

/* A piece of a cell.  The first four (depth 1) read their trigonometry
 * from the map's tables (rt, ct); deeper ones carry their edges' sines and
 * cosines (sl0 .. co1), so that no piece below depth 1 calls libm. */
struct rect {
	double l0, l1, o0, o1;
	int depth;
	const double *rt, *ct; /* the map's tables for a first piece (umbra/albedo.h), or NULL */
	double sl0, cl0, sl1, cl1, so0, co0, so1, co1;
};

/* sin and cos of x: for |x| <= 0.25 rad their series to x^11 / x^10, within
 * 1 ulp (the next terms are below 1.3e-16 of the value there), else libm. */
static void small_sincos(double x, double *s, double *c)
{
	if (!(fabs(x) <= 0.25)) {
		*s = sin(x);
		*c = cos(x);
		return;
	}
	double x2 = x * x;
	*c = 1.0 - 0.5 * x2 * (1.0 - x2 / 12.0 * (1.0 - x2 / 30.0 * (1.0 - x2 / 56.0 * (1.0 - x2 / 90.0))));
	*s = x * (1.0 - x2 / 6.0 * (1.0 - x2 / 20.0 * (1.0 - x2 / 42.0 * (1.0 - x2 / 72.0 * (1.0 - x2 / 110.0)))));
}

/* The four quarters of q (cut at lm, om, whose sines and cosines are given),
 * pushed on st in the order south-west, south-east, north-west, north-east. */
static int push_quarters(struct rect *st, int top, const struct rect *q, double lm, double sm_l,
			 double cm_l, double om, double sm_o, double cm_o)
{
	for (int a = 0; a < 2; a++)
		for (int b = 0; b < 2; b++) {
			struct rect *r = &st[top++];
			*r = *q;
			r->depth = q->depth + 1;
			r->rt = r->ct = NULL;
			if (a == 0)
				r->l1 = lm, r->sl1 = sm_l, r->cl1 = cm_l;
			else
				r->l0 = lm, r->sl0 = sm_l, r->cl0 = cm_l;
			if (b == 0)
				r->o1 = om, r->so1 = sm_o, r->co1 = cm_o;
			else
				r->o0 = om, r->so0 = sm_o, r->co0 = cm_o;
		}
	return top;
}

/* One cell of reflectivity rho (its leaf node nd, which needs cutting).
 * A piece of depth d spans 2^-d of the cell each way; below depth 1 the
 * sines and cosines of its middle follow from its edges' by sum to product,
 *     cos m = (cos a + cos b) / (2 cos h),  sin m = (sin a + sin b) / (2 cos h),
 * m = (a + b) / 2, h = (b - a) / 2, with cos h of each depth from the cell's
 * by the half-angle recurrence cos(h/2) = sqrt((1 + cos h) / 2). */
static void cell(const struct umb_alb_walk *w, const struct umb_albedo_node *nd, double rho,
		 double *e, double s[3])
{
	struct rect st[PIECE_STACK];
	double ch_l[MAX_PIECE_DEPTH + 2], ch_o[MAX_PIECE_DEPTH + 2];
	int top = 0, n_ch = 0;
	double lh = 0.5 * (nd->lat0 + nd->lat1), oh = 0.5 * (nd->lon0 + nd->lon1);
	/* the first four pieces' trigonometry, from the map's tables (the same
	 * expressions of the same bounds: the same bits) */
	const size_t ci = nd->cell / w->m->n_lon, cj = nd->cell % w->m->n_lon;
	const double *rt = w->m->cut_row + 10 * ci, *ct = w->m->cut_col + 4 * cj;
	st[top++] = (struct rect){ nd->lat0, lh, nd->lon0, oh, 1, rt, ct };
	st[top++] = (struct rect){ nd->lat0, lh, oh, nd->lon1, 1, rt, ct + 2 };
	st[top++] = (struct rect){ lh, nd->lat1, nd->lon0, oh, 1, rt + 5, ct };
	st[top++] = (struct rect){ lh, nd->lat1, oh, nd->lon1, 1, rt + 5, ct + 2 };
	while (top) {
		struct rect q = st[--top];
		double lm = 0.5 * (q.l0 + q.l1), om = 0.5 * (q.o0 + q.o1), c[3], mo[3];
		double cl, sl, co, so, cmax, s0, s1, cr, sr;
		double rad0 = 0.5 * (q.l1 - q.l0), rad1 = 0.5 * (q.o1 - q.o0);
		if (q.rt) {
			cl = q.rt[0], sl = q.rt[1], cmax = q.rt[2], s0 = q.rt[3], s1 = q.rt[4];
			co = q.ct[0], so = q.ct[1];
			cr = cos(rad0 + rad1 * cmax);
			sr = sin(rad0 + rad1 * cmax);
		} else {
			double il = 0.5 / ch_l[q.depth], io = 0.5 / ch_o[q.depth];
			sl = (q.sl0 + q.sl1) * il, cl = (q.cl0 + q.cl1) * il;
			so = (q.so0 + q.so1) * io, co = (q.co0 + q.co1) * io;
			/* angular radius bound: half the meridian side plus half the
			 * widest parallel (the cosine of the edge nearer the equator) */
			cmax = (q.l0 < 0.0 && q.l1 > 0.0) ? 1.0 : fmax(q.cl0, q.cl1);
			s0 = q.sl0, s1 = q.sl1;
			small_sincos(rad0 + rad1 * cmax, &sr, &cr);
		}
		umb_v3_set(c, cl * co, cl * so, sl);
		int k = umb_alb_classify(w, c, cr, sr);
		if (k == 0)
			continue;
		if (k == 2 && q.depth < MAX_PIECE_DEPTH && top + 4 <= PIECE_STACK) {
			if (q.rt) { /* a first piece: its edges once, then the recurrences */
				q.sl0 = sin(q.l0), q.cl0 = cos(q.l0), q.sl1 = sin(q.l1), q.cl1 = cos(q.l1);
				q.so0 = sin(q.o0), q.co0 = cos(q.o0), q.so1 = sin(q.o1), q.co1 = cos(q.o1);
				/* the middles of q itself by libm as the tables hold them */
			}
			if (!n_ch) { /* cos of a piece's half sizes at each depth */
				ch_l[0] = cos(0.5 * (nd->lat1 - nd->lat0));
				ch_o[0] = cos(0.5 * (nd->lon1 - nd->lon0));
				for (int d = 1; d < MAX_PIECE_DEPTH + 2; d++) {
					ch_l[d] = sqrt(0.5 * (1.0 + ch_l[d - 1]));
					ch_o[d] = sqrt(0.5 * (1.0 + ch_o[d - 1]));
				}
				n_ch = 1;
			}
			top = push_quarters(st, top, &q, lm, sl, cl, om, so, co);
			continue;
		}
		/* midpoint moment: rho A c, A = R^2 dlon (sin l1 - sin l0) */
		double A = UMB_ALBEDO_R_EARTH_M * UMB_ALBEDO_R_EARTH_M * (q.o1 - q.o0) * (s1 - s0);
		umb_v3_scale(mo, c, rho * A);
		double ha = rad0, hb = rad1 * cl;
		if (k == 3) {
			umb_alb_piece_soft(w, mo, ha, hb, e, s);
			continue;
		}
		/* spread of a small flat rectangle: (a^2/3) N N^T + (b^2/3) E E^T */
		double N[3] = { -sl * co, -sl * so, cl }, Ea[3] = { -so, co, 0.0 };
		double va = ha * ha / 3.0, vb = hb * hb / 3.0, W = rho * A, m2[6];
		m2[0] = W * (c[0] * c[0] + va * N[0] * N[0] + vb * Ea[0] * Ea[0]);
		m2[1] = W * (c[1] * c[1] + va * N[1] * N[1] + vb * Ea[1] * Ea[1]);
		m2[2] = W * (c[2] * c[2] + va * N[2] * N[2] + vb * Ea[2] * Ea[2]);
		m2[3] = W * (c[0] * c[1] + va * N[0] * N[1] + vb * Ea[0] * Ea[1]);
		m2[4] = W * (c[0] * c[2] + va * N[0] * N[2] + vb * Ea[0] * Ea[2]);
		m2[5] = W * (c[1] * c[2] + va * N[1] * N[2] + vb * Ea[1] * Ea[2]);
		umb_alb_piece2(w, W, mo, m2, e, s, NULL);
	}
}

int umb_alb_walk_init(struct umb_alb_walk *w, const struct umb_albedo_map *m, const double r_e[3],
		      const double sun_e[3], double phi_W_m2, const struct umb_albedo_opts *opts,
		      struct umb_albedo_result *res)
{
	const double R = UMB_ALBEDO_R_EARTH_M;
	memset(res, 0, sizeof *res);
	memset(w, 0, sizeof *w);
	w->m = m;
	w->res = res;
	w->r = umb_v3_norm(r_e);
	if (!(w->r > R) || !(phi_W_m2 > 0.0))
		return 0;
	umb_v3_copy(w->r_e, r_e);
	umb_v3_scale(w->zen, r_e, 1.0 / w->r);
	if (!(opts && opts->emit)) {
		umb_v3_copy(w->sun, sun_e);
		umb_v3_normalize(w->sun, w->sun);
	}
	w->cos_h = R / w->r;
	w->gamma_h = acos(w->cos_h);
	w->k = phi_W_m2 / M_PI;
	w->block_rad = opts && opts->block_rad > 0.0 ? opts->block_rad : UMB_ALBEDO_BLOCK_RAD;
	double ef = opts && opts->edge_fraction > 0.0 ? opts->edge_fraction : UMB_ALBEDO_EDGE_FRACTION;
	w->edge_sin = sin(0.5 * ef * w->gamma_h);
	w->per_cell = opts && opts->per_cell;
	w->edge_cells = opts && opts->edge_cells;
	w->emit = opts && opts->emit;
	if (w->emit)
		umb_v3_set(w->sun, 0.0, 0.0, 0.0); /* a = 1, grad a = 0 in piece2 */
	return 1;
}

void umb_alb_leaf_as(const struct umb_alb_walk *w, const struct umb_albedo_node *nd, int k,
		     double *e, double s[3])
{
	if (k == 0)
		return;
	if (k == 1) {
		umb_alb_piece2(w, nd->w_m2, nd->m_e, nd->m2_e, e, s, NULL);
		return;
	}
	if (k == 3) {
		double a = 0.5 * (nd->lat1 - nd->lat0);
		double b = 0.5 * (nd->lon1 - nd->lon0) * hypot(nd->c_e[0], nd->c_e[1]);
		umb_alb_piece_soft(w, nd->m_e, a, b, e, s);
		return;
	}
	double rho = w->m->refl[nd->cell];
	if (rho > 0.0)
		cell(w, nd, rho, e, s);
}

void umb_alb_leaf(const struct umb_alb_walk *w, const struct umb_albedo_node *nd, double *e,
		  double s[3])
{
	umb_alb_leaf_as(w, nd, umb_alb_classify(w, nd->c_e, nd->cos_r, nd->sin_r), e, s);
}

static void irradiance(const struct umb_albedo_map *m, const double r_e[3], const double sun_e[3],
		       double phi_W_m2, const struct umb_albedo_opts *opts, umb_albedo_source_fn src,
		       umb_albedo_source_ex_fn src_ex, void *ctx, struct umb_albedo_result *res)
{
	struct umb_alb_walk w;
	if (!umb_alb_walk_init(&w, m, r_e, sun_e, phi_W_m2, opts, res))
		return;
	w.src = src;
	w.src_ex = src_ex;
	w.ctx = ctx;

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
		int k = w.per_cell ? (umb_alb_nested_dropped(&w, nd) ? 0 : 2)
				   : umb_alb_classify(&w, nd->c_e, nd->cos_r, nd->sin_r);
		if (k == 0)
			continue;
		if (k == 1) {
			double e = 0.0, s[3] = { 0, 0, 0 }, sp = 0.0;
			umb_alb_piece2(&w, nd->w_m2, nd->m_e, nd->m2_e, &e, s, &sp);
			umb_alb_emit(&w, e, s, sp, 0.0);
			continue;
		}
		if (k == 3 && !w.edge_cells) {
			double e = 0.0, s[3] = { 0, 0, 0 };
			double a = 0.5 * (nd->lat1 - nd->lat0);
			double b = 0.5 * (nd->lon1 - nd->lon0) * hypot(nd->c_e[0], nd->c_e[1]);
			umb_alb_piece_soft(&w, nd->m_e, a, b, &e, s);
			umb_alb_emit(&w, e, s, 0.0, e > 0.0 ? fmax(e, node_bound(&w, nd)) : 0.0);
			continue;
		}
		/* child[0] follows its parent in memory (depth-first build):
		 * visit it first, so the walk reads the nodes in order */
		st[top++] = nd->child[1];
		st[top++] = nd->child[0];
	}
	double sn = umb_v3_norm(res->s_e);
	if (sn > 0.0)
		umb_v3_scale(res->u_mean_e, res->s_e, 1.0 / sn);
}

void umb_albedo_irradiance(const struct umb_albedo_map *m, const double r_e[3],
			   const double sun_e[3], double phi_W_m2,
			   const struct umb_albedo_opts *opts, umb_albedo_source_fn src, void *ctx,
			   struct umb_albedo_result *res)
{
	irradiance(m, r_e, sun_e, phi_W_m2, opts, src, NULL, ctx, res);
}

void umb_albedo_irradiance_ex(const struct umb_albedo_map *m, const double r_e[3],
			      const double sun_e[3], double phi_W_m2,
			      const struct umb_albedo_opts *opts, umb_albedo_source_ex_fn src,
			      void *ctx, struct umb_albedo_result *res)
{
	irradiance(m, r_e, sun_e, phi_W_m2, opts, NULL, src, ctx, res);
}

size_t umb_albedo_sources(const struct umb_albedo_map *m, const double r_e[3],
			  const double sun_e[3], double phi_W_m2, umb_albedo_source_fn src,
			  void *ctx, double *e_total_W_m2, double *e_nadir_W_m2)
{
	struct umb_albedo_result res;
	umb_albedo_irradiance(m, r_e, sun_e, phi_W_m2, NULL, src, ctx, &res);
	if (e_total_W_m2)
		*e_total_W_m2 = res.e_total_W_m2;
	if (e_nadir_W_m2)
		*e_nadir_W_m2 = res.e_nadir_W_m2;
	return res.n_sources;
}
