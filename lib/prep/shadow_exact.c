/* Exact shadows (UMB_SHADOWS_EXACT): the lit part of every facet as a
 * polygon, by clipping in double precision instead of sampling.
 *
 * For the unit direction u towards the source and a front-facing facet f
 * (n.u > 0, vertex a), a point p of f is lit iff the ray p + t u, t > 0,
 * meets no other facet.  A point q of facet g is on such a ray iff
 * p = q - t u with t = h(q) / (n.u) > 0, h(q) = (q - a).n its height above
 * f's plane: the shadow g casts on f's plane is the parallel projection
 * along u of the part of g above that plane.  So for each possible occluder
 * g (umb_cull_each_candidate: the culling grid of illum_cull.c, a superset),
 *  1. g is clipped to h >= 0 (Sutherland-Hodgman, one plane: at most 4 corners),
 *  2. projected along u onto f's plane (affine, so it stays convex) and
 *     expressed in a 2-D frame of the plane with origin a,
 *  3. subtracted from the lit region, kept as a list of convex pieces
 *     (starting with the triangle): a piece that meets the occluder's
 *     polygon P is cut along each edge line of P in turn; the part outside
 *     the edge is a new lit piece (convex), the part inside goes on to the
 *     next edge, and what is inside every edge is in P and dropped.  No
 *     union of occluders is needed and every operation is a half-plane
 *     clip of a convex polygon, which cannot fail.
 * Before the grid is asked, the occluders that last shadowed a facet whole
 * (EXACT_HINTS, most recent first: neighbouring facets tend to share them)
 * are tried alone on the triangle: one that leaves nothing decides f as
 * shadowed, which is what all candidates would give (every lit piece would
 * lie inside it; it is a candidate, as its shadow covers f).  On HST ~60 %
 * of the wholly shadowed facets are decided so, most by the first hint.
 * The candidates are clipped one by one as the grid query finds them
 * (exact_visit), and the query stops as soon as nothing of f is left lit.
 * An occluder whose box in the culling projection (perpendicular to u)
 * misses the image there of the lit pieces' box is skipped before anything
 * is computed for it, and a piece wholly on one side of an occluder's edge
 * line is not copied (what the split would give, found from the signs).
 * The lit area is the sum of the pieces' areas and the lit centroid their
 * area-weighted centroid (fan triangulation of each convex piece).  A facet
 * from which nothing was removed gets exactly 1 and its exact centroid.
 *
 * Degenerate cases, with the tolerances they use (size = the model's
 * bounding-box diagonal):
 *  - a corner closer than EXACT_LINE_EPS size to a cutting line is on it and
 *    goes to both sides, so occluders that touch (a shared edge, collinear
 *    edges, a corner on an edge) make no sliver between them;
 *  - pieces and projected occluders of area below EXACT_AREA_EPS times the
 *    facet's area are dropped (slivers: the lit area they could carry is
 *    below 1e-13 of the facet per piece);
 *  - occluders with no corner more than eps / 4 above f's plane (eps the ray
 *    offset of the sampled masks, umb_scene_epsilon: above the float error of
 *    the vertices) are coplanar neighbours and cast nothing, as in the
 *    sampled masks; an occluder edge-on to u projects to no area and casts
 *    nothing (its neighbours do).
 * The candidates come in an order fixed by the mesh and the direction (the
 * culling grid's cells), so the result (and its rounding) does not depend on
 * threads or shards.  docs/physics.md, "Exact shadows".
 */
#include "illum_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "umbra/vecmath.h"

#define EXACT_LINE_EPS 1e-12
#define EXACT_AREA_EPS 1e-13
/* Margin of the occluder reject in the culling projection, per model size */
#define EXACT_MAP_PAD 1e-9
/* Most corners of one convex piece: each corner is on a different cutting
 * line, so this takes more than 60 occluder edges bounding one piece. */
#define EXACT_MAX_CORNERS 64
/* Occluders that shadowed recent facets whole, tried first on the next */
#define EXACT_HINTS 4

struct pt {
	double x, y;
};

/* A convex piece: corners counter-clockwise. */
struct piece {
	int n;
	double box[4]; /* x min, x max, y min, y max */
	struct pt p[EXACT_MAX_CORNERS];
};

static inline double dmin(double a, double b) { return a < b ? a : b; }
static inline double dmax(double a, double b) { return a > b ? a : b; }

static void piece_box(struct piece *pc)
{
	double b0 = pc->p[0].x, b1 = b0, b2 = pc->p[0].y, b3 = b2;
	for (int i = 1; i < pc->n; i++) {
		b0 = dmin(b0, pc->p[i].x);
		b1 = dmax(b1, pc->p[i].x);
		b2 = dmin(b2, pc->p[i].y);
		b3 = dmax(b3, pc->p[i].y);
	}
	pc->box[0] = b0;
	pc->box[1] = b1;
	pc->box[2] = b2;
	pc->box[3] = b3;
}

/* The lit pieces of the facet being clipped, and the occluders that last
 * shadowed a facet whole (most recent first). */
struct exact_work {
	struct piece *a;
	size_t na, cap_a;
	int overflow;
	int n_hint;
	uint32_t hint[EXACT_HINTS];
	double box[4]; /* of all the lit pieces */
};

/* w->box from the pieces' boxes. */
static void work_box(struct exact_work *w)
{
	double b0 = INFINITY, b1 = -INFINITY, b2 = INFINITY, b3 = -INFINITY;
	for (size_t k = 0; k < w->na; k++) {
		const double *bx = w->a[k].box;
		b0 = dmin(b0, bx[0]);
		b1 = dmax(b1, bx[1]);
		b2 = dmin(b2, bx[2]);
		b3 = dmax(b3, bx[3]);
	}
	w->box[0] = b0;
	w->box[1] = b1;
	w->box[2] = b2;
	w->box[3] = b3;
}

/* Move hint h (or, h == n_hint < EXACT_HINTS, a new one) to the front as g. */
static void hint_front(struct exact_work *w, int h, uint32_t g)
{
	if (h == w->n_hint)
		w->n_hint++;
	for (int i = h; i > 0; i--)
		w->hint[i] = w->hint[i - 1];
	w->hint[0] = g;
}

static double poly_area2(const struct pt *p, int n)
{
	double s = 0.0;
	for (int i = 1; i + 1 < n; i++)
		s += (p[i].x - p[0].x) * (p[i + 1].y - p[0].y) -
		     (p[i].y - p[0].y) * (p[i + 1].x - p[0].x);
	return s;
}

/* Area-weighted centroid sum (2 area * centroid * 3) and twice the area. */
static double poly_moments(const struct pt *p, int n, double *mx, double *my)
{
	double s = 0.0, sx = 0.0, sy = 0.0;
	for (int i = 1; i + 1 < n; i++) {
		double a2 = (p[i].x - p[0].x) * (p[i + 1].y - p[0].y) -
			    (p[i].y - p[0].y) * (p[i + 1].x - p[0].x);
		s += a2;
		sx += a2 * (p[0].x + p[i].x + p[i + 1].x);
		sy += a2 * (p[0].y + p[i].y + p[i + 1].y);
	}
	*mx = sx;
	*my = sy;
	return s;
}

/* *d = *s, only the corners in use (a piece is ~1 KiB, most use few) */
static inline void piece_copy(struct piece *d, const struct piece *s)
{
	d->n = s->n;
	memcpy(d->box, s->box, sizeof d->box);
	memcpy(d->p, s->p, (size_t)s->n * sizeof *d->p);
}

/* Room for one more piece in w->a (pointers into it move). */
static int grow(struct exact_work *w)
{
	if (w->na < w->cap_a)
		return 1;
	size_t cap = 2 * w->cap_a;
	struct piece *na = realloc(w->a, cap * sizeof *na);
	if (!na)
		return 0;
	w->a = na;
	w->cap_a = cap;
	return 1;
}

/* The lit region is triangle tri again. */
static void reset_triangle(struct exact_work *w, const struct pt tri[3])
{
	w->na = 1;
	w->a[0].n = 3;
	memcpy(w->a[0].p, tri, 3 * sizeof *tri);
	piece_box(&w->a[0]);
	memcpy(w->box, w->a[0].box, sizeof w->box);
}

/* Signed distances d of the n corners of p from the line through o with
 * direction e (left positive), times |e|; 0 within tol, that is where
 * d^2 <= tl2 = (tol |e|)^2 (no square root or division per edge); returns
 * which signs occur (1: some positive, 2: some negative) and sets *nz to the
 * corners on it. */
static int line_dist(const struct pt *p, int n, struct pt o, struct pt e, double tl2, double *d,
		     int *nz)
{
	int sides = 0, z = 0;
	for (int i = 0; i < n; i++) {
		double v = e.x * (p[i].y - o.y) - e.y * (p[i].x - o.x);
		/* without branches (the signs are not predictable) */
		int on = v * v <= tl2, s = v > 0 ? 1 : 2;
		d[i] = on ? 0.0 : v;
		z += on;
		sides |= on ? 0 : s;
	}
	*nz = z;
	return sides;
}

/* Split convex polygon p (n corners, distances d from a line: line_dist)
 * into its part inside (left, d >= 0) in and outside out.  Corners on the
 * line go to both.  Returns 0 when a part would exceed EXACT_MAX_CORNERS. */
static int split(const struct pt *p, int n, const double *d, struct pt *in, int *nin,
		 struct pt *out, int *nout)
{
	int ni = 0, no = 0;
	for (int i = 0; i < n; i++) {
		int j = i + 1 == n ? 0 : i + 1;
		if (ni + 2 > EXACT_MAX_CORNERS || no + 2 > EXACT_MAX_CORNERS)
			return 0;
		if (d[i] >= 0)
			in[ni++] = p[i];
		if (d[i] <= 0)
			out[no++] = p[i];
		if ((d[i] > 0 && d[j] < 0) || (d[i] < 0 && d[j] > 0)) {
			double t = d[i] / (d[i] - d[j]);
			struct pt x = { p[i].x + t * (p[j].x - p[i].x), p[i].y + t * (p[j].y - p[i].y) };
			in[ni++] = x;
			out[no++] = x;
		}
	}
	*nin = ni;
	*nout = no;
	return 1;
}

/* Subtract convex polygon q (nq corners, counter-clockwise, bounding box
 * qb) from the lit pieces w->a; returns 1 when some area was removed.  A
 * piece that loses area is replaced by its first remaining part, the others
 * go to the end of the list (they are outside q: not cut again); pieces q
 * leaves alone stay where they are.  Sets w->overflow when out of memory or
 * corners. */
static int subtract(struct exact_work *w, const struct pt *q, int nq, const double qb[4],
		    double tol, double area_eps2)
{
	int removed = 0, ne = -1;
	size_t n0 = w->na, dead = 0;
	struct pt eo[8], ed[8];
	double etl2[8], tol2 = tol * tol;
	for (size_t k = 0; k < n0; k++) {
		const double *bx = w->a[k].box;
		if (bx[0] >= qb[1] - tol || bx[1] <= qb[0] + tol || bx[2] >= qb[3] - tol ||
		    bx[3] <= qb[2] + tol)
			continue;
		if (ne < 0) { /* the edge lines of q: origin and unit direction */
			ne = 0;
			for (int e = 0; e < nq; e++) {
				struct pt a = q[e], b = q[e + 1 == nq ? 0 : e + 1];
				double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
				if (!(l2 > tol2))
					continue;
				eo[ne] = a;
				ed[ne] = (struct pt){ dx, dy };
				etl2[ne] = tol2 * l2;
				ne++;
			}
		}
		/* the parts of the piece outside each edge line in turn (at most
		 * one per edge), and what is left inside them all */
		struct piece out[8];
		struct pt buf[2][EXACT_MAX_CORNERS];
		const struct pt *cur = w->a[k].p;
		int nc = w->a[k].n, n_out = 0, side = 0;
		for (int e = 0; e < ne && nc >= 3; e++) {
			int nin, nz;
			double d[EXACT_MAX_CORNERS];
			struct piece *o = &out[n_out];
			int sides = line_dist(cur, nc, eo[e], ed[e], etl2[e], d, &nz);
			/* what split would give, without copying: all inside (the
			 * outside part is the < 3 corners on the line), or all
			 * outside (nothing inside: the piece stays whole) */
			if (nz < 3 && nc + 2 <= EXACT_MAX_CORNERS) {
				if (!(sides & 2))
					continue;
				if (!(sides & 1)) {
					nc = 0;
					break;
				}
			}
			if (!split(cur, nc, d, buf[side], &nin, o->p, &o->n))
				goto oom;
			if (o->n >= 3 && poly_area2(o->p, o->n) > area_eps2)
				n_out++;
			cur = buf[side];
			nc = nin;
			side ^= 1;
		}
		if (!(nc >= 3 && poly_area2(cur, nc) > area_eps2))
			continue; /* nothing (of measure) inside q: the piece stays whole */
		removed = 1;
		if (n_out == 0) {
			w->a[k].n = 0;
			dead++;
			continue;
		}
		for (int i = 0; i < n_out; i++) {
			struct piece *d;
			if (i == 0) {
				d = &w->a[k];
			} else {
				if (!grow(w))
					goto oom;
				d = &w->a[w->na++];
			}
			d->n = out[i].n;
			memcpy(d->p, out[i].p, (size_t)out[i].n * sizeof *d->p);
			piece_box(d);
		}
	}
	if (dead) {
		size_t j = 0;
		for (size_t k = 0; k < w->na; k++)
			if (w->a[k].n) {
				if (j != k)
					piece_copy(&w->a[j], &w->a[k]);
				j++;
			}
		w->na = j;
	}
	return removed;
oom:
	w->overflow = 1;
	return 0;
}

/* The facet frame: origin a, unit ex along AB, ey = n x ex. */
struct frame {
	const double *a, *n;
	double ex[3], ey[3], un, inv_un, ux, uy;
};

/* The corners v of facet g, their offsets d from f's frame origin and
 * heights h above f's plane; 0 when no corner is more than h_skip above it
 * (g casts nothing: inlined where the candidates come, as most are
 * rejected so). */
static inline int occluder_heights(const struct umb_mesh *m, size_t g, const struct frame *fr,
				   double h_skip, const double *v[3], double d[3][3], double h[3])
{
	const uint32_t *t = m->indices + 3 * g;
	double hmax = -INFINITY;
	for (int i = 0; i < 3; i++) {
		v[i] = m->vertices + 3 * t[i];
		umb_v3_sub(d[i], v[i], fr->a);
		h[i] = umb_v3_dot(d[i], fr->n);
		hmax = dmax(hmax, h[i]);
	}
	return hmax > h_skip;
}

/* Shadow on f's plane of the facet of corners v (offsets d, heights h:
 * occluder_heights) into q (corners, counter-clockwise); returns their
 * number (0: casts nothing of measure, or nothing within tol of the box lb
 * of the lit pieces). */
static int occluder_polygon(const double *v[3], const double d[3][3], const double h[3],
			    const struct frame *fr, double tol, double area_eps2, const double lb[4],
			    struct pt q[6], double qb[4])
{
	/* project the corners along u: x = (q - a).ex - h u.ex / u.n; the
	 * part above the plane projects inside their box (the map is affine) */
	struct pt pj[3];
	double b0 = INFINITY, b1 = -INFINITY, b2 = INFINITY, b3 = -INFINITY;
	for (int i = 0; i < 3; i++) {
		double s = h[i] * fr->inv_un;
		pj[i].x = umb_v3_dot(d[i], fr->ex) - s * fr->ux;
		pj[i].y = umb_v3_dot(d[i], fr->ey) - s * fr->uy;
		b0 = dmin(b0, pj[i].x);
		b1 = dmax(b1, pj[i].x);
		b2 = dmin(b2, pj[i].y);
		b3 = dmax(b3, pj[i].y);
	}
	if (!(b1 > lb[0] + tol && b0 < lb[1] - tol && b3 > lb[2] + tol && b2 < lb[3] - tol))
		return 0;
	/* clip to h >= 0 */
	int n = 0;
	for (int i = 0; i < 3; i++) {
		int j = i == 2 ? 0 : i + 1;
		if (h[i] >= 0)
			q[n++] = pj[i];
		if ((h[i] > 0 && h[j] < 0) || (h[i] < 0 && h[j] > 0)) {
			double tt = h[i] / (h[i] - h[j]), p[3], e[3];
			for (int c = 0; c < 3; c++)
				p[c] = v[i][c] + tt * (v[j][c] - v[i][c]);
			umb_v3_sub(e, p, fr->a);
			q[n].x = umb_v3_dot(e, fr->ex);
			q[n].y = umb_v3_dot(e, fr->ey);
			n++;
		}
	}
	double a2 = n >= 3 ? poly_area2(q, n) : 0.0;
	if (!(fabs(a2) > area_eps2))
		return 0;
	if (a2 < 0)
		for (int i = 0; i < n / 2; i++) {
			struct pt x = q[i];
			q[i] = q[n - 1 - i];
			q[n - 1 - i] = x;
		}
	/* drop corners that coincide (zero-length edges have no line) */
	int k = 0;
	for (int i = 0; i < n; i++)
		if (k == 0 || (q[i].x - q[k - 1].x) * (q[i].x - q[k - 1].x) +
				      (q[i].y - q[k - 1].y) * (q[i].y - q[k - 1].y) > tol * tol)
			q[k++] = q[i];
	if (k > 1 && (q[k - 1].x - q[0].x) * (q[k - 1].x - q[0].x) +
			     (q[k - 1].y - q[0].y) * (q[k - 1].y - q[0].y) <= tol * tol)
		k--;
	if (k < 3)
		return 0;
	qb[0] = qb[2] = INFINITY;
	qb[1] = qb[3] = -INFINITY;
	for (int i = 0; i < k; i++) {
		qb[0] = dmin(qb[0], q[i].x);
		qb[1] = dmax(qb[1], q[i].x);
		qb[2] = dmin(qb[2], q[i].y);
		qb[3] = dmax(qb[3], q[i].y);
	}
	return k;
}

/* The culling projection (umb_cull_boxes: every facet's box along ex, ey
 * perpendicular to u) and, for the facet being clipped, the affine map of
 * its frame into it (a point of f's plane goes where its ray along u
 * does) and the box there of the lit pieces' box, grown by pad. */
struct cull_map {
	const double *box;
	double ex[3], ey[3], pad;
	double x0, xx, xy, y0, yx, yy;
	double lb[4];
};

static void cull_map_facet(struct cull_map *cm, const struct frame *fr)
{
	cm->x0 = umb_v3_dot(fr->a, cm->ex);
	cm->xx = umb_v3_dot(fr->ex, cm->ex);
	cm->xy = umb_v3_dot(fr->ey, cm->ex);
	cm->y0 = umb_v3_dot(fr->a, cm->ey);
	cm->yx = umb_v3_dot(fr->ex, cm->ey);
	cm->yy = umb_v3_dot(fr->ey, cm->ey);
}

/* cm->lb from the lit pieces' box b (the map is affine: the image of a box
 * is a parallelogram inside this box) */
static void cull_map_box(struct cull_map *cm, const double b[4])
{
	double xa = cm->xx * b[0], xb = cm->xx * b[1], ya = cm->xy * b[2], yb = cm->xy * b[3];
	cm->lb[0] = cm->x0 + dmin(xa, xb) + dmin(ya, yb) - cm->pad;
	cm->lb[1] = cm->x0 + dmax(xa, xb) + dmax(ya, yb) + cm->pad;
	xa = cm->yx * b[0];
	xb = cm->yx * b[1];
	ya = cm->yy * b[2];
	yb = cm->yy * b[3];
	cm->lb[2] = cm->y0 + dmin(xa, xb) + dmin(ya, yb) - cm->pad;
	cm->lb[3] = cm->y0 + dmax(xa, xb) + dmax(ya, yb) + cm->pad;
}

/* Does g's projection miss the lit pieces' box (by more than pad)?  Then
 * its shadow misses every lit piece: occluder_polygon and subtract would
 * change nothing. */
static inline int cull_map_misses(const struct cull_map *cm, size_t g)
{
	const double *gb = cm->box + 4 * g;
	return (gb[0] > cm->lb[1]) | (gb[1] < cm->lb[0]) | (gb[2] > cm->lb[3]) | (gb[3] < cm->lb[2]);
}

/* The same with g's float box from umb_cull_each_candidate (rounded outwards:
 * it misses only where the exact box misses), read in order. */
static inline int cull_map_misses_box(const struct cull_map *cm, const float gb[4])
{
	return (gb[0] > cm->lb[1]) | (gb[1] < cm->lb[0]) | (gb[2] > cm->lb[3]) | (gb[3] < cm->lb[2]);
}

/* What exact_visit needs of the facet being clipped. */
struct visit {
	const struct umb_mesh *m;
	const struct frame *fr;
	struct cull_map *cm;
	struct exact_work *w;
	double h_skip, tol, area_eps2;
	int removed; /* some area was removed */
};

/* Subtract candidate g (float box gb in the culling projection) from the
 * lit pieces; nonzero (stop) when none is left or on overflow. */
static int exact_visit(void *ctx, uint32_t g, const float gb[4])
{
	struct visit *vs = ctx;
	struct exact_work *w = vs->w;
	struct pt q[6];
	double qb[4];
	const double *v[3];
	double d[3][3], hg[3];
	if (cull_map_misses_box(vs->cm, gb) ||
	    !occluder_heights(vs->m, g, vs->fr, vs->h_skip, v, d, hg))
		return 0;
	int nq = occluder_polygon(v, d, hg, vs->fr, vs->tol, vs->area_eps2, w->box, q, qb);
	if (nq == 0)
		return 0;
	if (subtract(w, q, nq, qb, vs->tol, vs->area_eps2)) {
		vs->removed = 1;
		work_box(w);
		cull_map_box(vs->cm, w->box);
	}
	if (w->na == 0) { /* g took the last lit piece */
		int h = 0;
		while (h < w->n_hint && w->hint[h] != g)
			h++;
		hint_front(w, h < EXACT_HINTS ? h : EXACT_HINTS - 1, g);
	}
	return w->overflow || w->na == 0;
}

/* Lit fraction and lit centroid of front-facing facet f.  Returns 0 on
 * overflow (out of memory or corners). */
static int exact_facet(const struct umb_scene *scene, struct cull *cu, struct cull_map *cm,
		       struct exact_work *w, size_t f, const double u[3], double *fraction,
		       double centroid[3], uint8_t *cls)
{
	const struct umb_mesh *m = scene->mesh;
	const uint32_t *t = m->indices + 3 * f;
	const double *v[3] = { m->vertices + 3 * t[0], m->vertices + 3 * t[1], m->vertices + 3 * t[2] };
	struct frame fr;
	double ab[3], ac[3];
	double tol = EXACT_LINE_EPS * scene->size_m, h_skip = 0.25 * scene->eps_m;

	*cls = UMB_FACET_LIT;
	*fraction = 1.0;
	umb_v3_copy(centroid, m->centroids + 3 * f);
	fr.a = v[0];
	fr.n = m->normals + 3 * f;
	umb_v3_sub(ab, v[1], v[0]);
	umb_v3_sub(ac, v[2], v[0]);
	if (!(umb_v3_normalize(fr.ex, ab) > 0))
		return 1;
	umb_v3_cross(fr.ey, fr.n, fr.ex);
	fr.un = umb_v3_dot(u, fr.n);
	fr.inv_un = 1.0 / fr.un;
	fr.ux = umb_v3_dot(u, fr.ex);
	fr.uy = umb_v3_dot(u, fr.ey);
	struct pt tri[3] = { { 0, 0 },
			     { umb_v3_dot(ab, fr.ex), umb_v3_dot(ab, fr.ey) },
			     { umb_v3_dot(ac, fr.ex), umb_v3_dot(ac, fr.ey) } };
	double tri2 = poly_area2(tri, 3);
	if (!(tri2 > 0))
		return 1;
	double area_eps2 = EXACT_AREA_EPS * tri2;
	/* the occluders that shadowed the last facets whole, most recent first:
	 * one that shadows f whole decides it (fraction 0, whatever the other
	 * occluders and their order: every lit piece would be inside it) */
	reset_triangle(w, tri);
	cull_map_facet(cm, &fr);
	cull_map_box(cm, w->box);
	for (int h = 0; h < w->n_hint; h++) {
		struct pt q[6];
		double qb[4], d[3][3], hg[3];
		const double *vg[3];
		size_t g = w->hint[h];
		int nq = g == f || cull_map_misses(cm, g) ||
				 !occluder_heights(m, g, &fr, h_skip, vg, d, hg)
			 ? 0
			 : occluder_polygon(vg, d, hg, &fr, tol, area_eps2, w->box, q, qb);
		if (nq == 0)
			continue;
		if (subtract(w, q, nq, qb, tol, area_eps2) && w->na > 0)
			reset_triangle(w, tri);
		if (w->overflow)
			return 0;
		if (w->na == 0) {
			hint_front(w, h, (uint32_t)g);
			*cls = UMB_FACET_SHADOWED;
			*fraction = 0.0;
			return 1;
		}
	}
	reset_triangle(w, tri);
	struct visit vis = { m, &fr, cm, w, h_skip, tol, area_eps2, 0 };
	umb_cull_each_candidate(cu, f, exact_visit, &vis);
	if (w->overflow)
		return 0;
	int removed = vis.removed;
	if (!removed)
		return 1;
	double s2 = 0.0, mx = 0.0, my = 0.0;
	for (size_t k = 0; k < w->na; k++) {
		double px, py;
		s2 += poly_moments(w->a[k].p, w->a[k].n, &px, &py);
		mx += px;
		my += py;
	}
	if (!(s2 > 0)) {
		*cls = UMB_FACET_SHADOWED;
		*fraction = 0.0;
		return 1;
	}
	double x = mx / (3.0 * s2), y = my / (3.0 * s2);
	*fraction = fmin(1.0, s2 / tri2);
	for (int c = 0; c < 3; c++)
		centroid[c] = v[0][c] + x * fr.ex[c] + y * fr.ey[c];
	return 1;
}

enum umb_status umb_illum_compute_exact(const struct umb_scene *scene, const double dir[3],
					struct umb_illum *il, struct umb_err *err)
{
	const struct umb_mesh *m;
	struct exact_work w = { 0 };
	struct cull_map cm;
	struct cull *cu = NULL;
	double u[3], *frac = NULL, *cen = NULL;
	uint8_t *cls = NULL;
	enum umb_status st = UMB_OK;
	size_t nf;

	if (!scene || !il || !dir)
		return umb_err_set(err, UMB_ERR_INVALID, "exact shadows: NULL argument");
	m = scene->mesh;
	nf = m->n_facets;
	if (!isfinite(dir[0]) || !isfinite(dir[1]) || !isfinite(dir[2]) ||
	    !(umb_v3_normalize(u, dir) > 0.0))
		return umb_err_set(err, UMB_ERR_INVALID,
				   "illumination direction (%g, %g, %g) is zero or not finite", dir[0],
				   dir[1], dir[2]);
	if (il->n_facets != nf)
		return umb_err_set(err, UMB_ERR_INVALID,
				   "illumination mask holds %zu facets, the mesh has %zu", il->n_facets,
				   nf);
	w.cap_a = 64;
	w.a = malloc(w.cap_a * sizeof *w.a);
	frac = malloc((nf ? nf : 1) * sizeof *frac);
	cen = malloc(3 * (nf ? nf : 1) * sizeof *cen);
	cls = malloc(nf ? nf : 1);
	cu = umb_cull_new(scene, u, 1, nf > CULL_SCAN_MAX ? 2 : 0);
	if (!w.a || !frac || !cen || !cls || !cu) {
		st = umb_err_set(err, UMB_ERR_NOMEM, "out of memory for the exact shadows of %zu facets",
				 nf);
		goto done;
	}
	/* far above the rounding of the boxes and the map (~1e-15 size) */
	cm.box = umb_cull_boxes(cu, cm.ex, cm.ey);
	cm.pad = EXACT_MAP_PAD * scene->size_m;
	for (size_t f = 0; f < nf; f++) {
		if (!(umb_v3_dot(m->normals + 3 * f, u) > 0.0)) {
			cls[f] = UMB_FACET_BACK;
			frac[f] = 0.0;
			umb_v3_copy(cen + 3 * f, m->centroids + 3 * f);
			continue;
		}
		if (!exact_facet(scene, cu, &cm, &w, f, u, &frac[f], cen + 3 * f, &cls[f])) {
			st = umb_err_set(err, UMB_ERR_NOMEM,
					 "exact shadows: facet %zu: out of memory or a lit piece of more "
					 "than %d corners", f, EXACT_MAX_CORNERS);
			goto done;
		}
	}
	memcpy(il->cls, cls, nf);
	memcpy(il->lit_fraction, frac, nf * sizeof *frac);
	memcpy(il->lit_centroid, cen, 3 * nf * sizeof *cen);
	umb_v3_copy(il->dir, u);
	il->spacing_m = 0.0;
	il->rays = 0;
	il->rays_traced = 0;
done:
	umb_cull_free(cu);
	free(w.a);
	free(frac);
	free(cen);
	free(cls);
	return st;
}
