/* Adaptive sampled tables (umb_tablegen_options.adaptive_tol): coherence of
 * the masks across directions.
 *
 * The table's direction grid is cut into coarse cells of about
 * adaptive_coarse_deg (every K-th node in elevation and azimuth, the last
 * node of a partial axis added).  The coarse nodes are sampled in full, and
 * the outcome of every sample cell is kept as one bit (its ray unoccluded;
 * 0 on a facet facing away); the cells of a facet at one spacing do not
 * depend on the direction.  Finer grids are kept too while K halves
 * evenly to at least 2 (K = 4: one at every 2nd node): their nodes are
 * decided from the grid below as described next and keep the bits of the
 * mask so decided, and the other directions are decided from the finest
 * kept grid, whose cells are half as wide, so the bands the shadow edges
 * sweep between corners are too (HST 1-degree region of docs/physics.md:
 * 16 % fewer rays, the same error).  The cells are those of umb_illum_compute (the
 * same rays, bit for bit) except on facets where those would be long
 * needles, which get compact cells of the same number (umb_illum_plan,
 * illum.c): there the adaptive table samples shadow edges better than the
 * uniform one, and differs from it at the coarse nodes too.  A
 * direction inside a coarse cell then decides, on every facet facing it,
 * each cell on which all corners agree (lit, or not lit) without a ray,
 * and traces the others (the cells the shadow edges cross between the
 * corners, and those of a facet turning away, which no corner where it
 * faces away sees lit) and a lattice of guard cells about adaptive_tol x
 * the facet's longest edge apart (at most 7 cells apart on a facet with
 * shadow edges; none on a facet of fewer than 64 cells the corners agree
 * on wholly), whose rays must agree with the corners
 * (umb_illum_compute_prior, illum.c): a facet whose guard disagrees is
 * sampled whole.  The cells' layouts, ray origins and guard lattices
 * are computed once per table (umb_illum_plan).
 *
 * What can go wrong: a cell whose outcome is the same at the four corners
 * but another in between, i.e. a shadow (or a gap between shadows) that
 * sweeps over it between coarse directions without touching it at any
 * corner, on a facet where it covers none of the guard cells either: a
 * shadow feature narrower than about adaptive_tol of the facet and
 * narrower (in angle, seen from the facet) than the coarse step.  docs/physics.md measures it on HST.
 *
 * Determinism: a coarse node's codes are a function of its direction only
 * (whichever thread or shard computes it), a finer grid's node's of its
 * direction and the codes of the grid below (computed first, level by
 * level), so every direction's result is the same for any thread count,
 * shard layout or MPI rank count; how many grids are kept depends on the
 * whole table, not on the part.  A shard computes the nodes its own
 * directions need, some of them outside its range (their values are not
 * kept), and those their corners need, down to the coarse grid.
 */
#include "tablegen_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "umbra/checked.h"

/* Most bytes of coarse cell bits one table may hold. */
#define MAX_CODE_BYTES ((size_t)1 << 31)

/* Coarse indices of an axis of n nodes: every k-th, plus the last unless
 * wrap; lo[i], hi[i]: positions in c[] of the coarse nodes around node i
 * (hi = nc for the cell that wraps to c[0]). */
static int axis_coarse(size_t n, size_t k, int wrap, size_t **c, size_t *nc, uint32_t **lo,
		       uint32_t **hi)
{
	size_t m = 0;
	*c = malloc((n + 1) * sizeof **c);
	*lo = malloc(n * sizeof **lo);
	*hi = malloc(n * sizeof **hi);
	if (!*c || !*lo || !*hi)
		return -1;
	for (size_t i = 0; i < n; i += k)
		(*c)[m++] = i;
	if (!wrap && m && (*c)[m - 1] != n - 1)
		(*c)[m++] = n - 1;
	*nc = m;
	size_t p = 0;
	for (size_t i = 0; i < n; i++) {
		while (p + 1 < m && (*c)[p + 1] <= i)
			p++;
		(*lo)[i] = (uint32_t)p;
		(*hi)[i] = (*c)[p] == i ? (uint32_t)p : (uint32_t)(p + 1); /* p + 1 == m: wraps */
	}
	return 0;
}

/* Steps of the coarse grid: about coarse_deg over the axis' mean step. */
static size_t coarse_k(size_t n, double span, double coarse_deg)
{
	if (n < 2)
		return 1;
	double step = span / (double)(n - 1);
	double k = floor(coarse_deg * M_PI / 180.0 / step + 0.5);
	return k < 1 ? 1 : k > (double)n ? n : (size_t)k;
}

void umb_adapt_free(struct umb_adapt *a)
{
	if (!a)
		return;
	for (int l = 0; l < UMB_ADAPT_MAX_LEVELS; l++) {
		free(a->el_c[l]);
		free(a->az_c[l]);
		free(a->el_lo[l]);
		free(a->el_hi[l]);
		free(a->az_lo[l]);
		free(a->az_hi[l]);
		free(a->items[l]);
	}
	free(a->slot);
	free(a->bits);
	umb_illum_plan_free(a->plan);
	free(a);
}

/* Slot of the node at positions (ie1, ia1) of the finest kept grid (or
 * -1); ia1 == its n_az_c wraps. */
static int32_t *slot_at(const struct umb_adapt *a, size_t ie1, size_t ia1)
{
	const int f = a->levels - 1;
	if (ia1 == a->n_az_c[f])
		ia1 = 0;
	return &a->slot[ie1 * a->n_az_c[f] + ia1];
}

/* Slot of the corner at level-l positions (p, q) of the grid (q == n_az_c[l]
 * wraps to the first). */
static int32_t *corner_slot(const struct umb_adapt *a, int l, size_t p, size_t q)
{
	size_t ie = a->el_c[l][p], ia = q == a->n_az_c[l] ? a->az_c[l][0] : a->az_c[l][q];
	return slot_at(a, a->el_lo[a->levels - 1][ie], a->az_lo[a->levels - 1][ia]);
}

int umb_adapt_level(const struct umb_adapt *a, size_t d)
{
	size_t ie = d / a->t->n_az, ia = d % a->t->n_az;
	for (int l = 0; l < a->levels; l++)
		if (a->el_lo[l][ie] == a->el_hi[l][ie] && a->az_lo[l][ia] == a->az_hi[l][ia])
			return l;
	return a->levels;
}

/* The corners of direction d on the grid of level l (1, 2 or 4 distinct):
 * their slots' addresses. */
static unsigned corners_of(const struct umb_adapt *a, int l, size_t d, int32_t *out[4])
{
	size_t ie = d / a->t->n_az, ia = d % a->t->n_az;
	uint32_t e2[2] = { a->el_lo[l][ie], a->el_hi[l][ie] }, z2[2] = { a->az_lo[l][ia], a->az_hi[l][ia] };
	unsigned n = 0;
	for (int p = 0; p < 2; p++)
		for (int q = 0; q < 2; q++) {
			if ((p && e2[1] == e2[0]) || (q && z2[1] == z2[0]))
				continue;
			out[n++] = corner_slot(a, l, e2[p], z2[q]);
		}
	return n;
}

enum umb_status umb_adapt_new(const struct umb_table *t, const struct umb_scene *scene, double spacing_m,
			      double coarse_deg, double guard_rel, struct umb_adapt **out,
			      struct umb_err *err)
{
	struct umb_adapt *a = calloc(1, sizeof *a);
	const size_t n_facets = umb_scene_mesh(scene)->n_facets;
	enum umb_status st;
	if (!a)
		return umb_err_set(err, UMB_ERR_NOMEM, "adaptive: out of memory");
	a->t = t;
	a->nf = n_facets;
	if ((st = umb_illum_plan_new(scene, spacing_m, guard_rel, &a->plan, err))) {
		umb_adapt_free(a);
		umb_err_prefix(err, "adaptive: ");
		return st;
	}
	a->w_lit = (a->plan->n_cells + 63) / 64;
	/* the azimuth axis closes the circle as umb_table_prepare decides it */
	int wrap = 0;
	if (t->n_az >= 2) {
		double maxgap = 0.0;
		for (size_t i = 1; i < t->n_az; i++)
			maxgap = fmax(maxgap, t->az[i] - t->az[i - 1]);
		wrap = t->az[0] + 2.0 * M_PI - t->az[t->n_az - 1] <= maxgap * (1.0 + 1e-6);
	}
	double az_span = t->n_az > 1 ? t->az[t->n_az - 1] - t->az[0] : 0;
	double el_span = t->n_el > 1 ? t->el[t->n_el - 1] - t->el[0] : 0;
	a->k_az = coarse_k(t->n_az, az_span, coarse_deg);
	a->k_el = coarse_k(t->n_el, el_span, coarse_deg);
	/* the finer kept grids: every k/2-th, k/4-th, ... node while both
	 * steps halve evenly to at least 2 nodes and the bits of all the finest grid's nodes fit
	 * (decided on the whole table, so that a part decides the same) */
	a->levels = 1;
	while (a->levels < UMB_ADAPT_MAX_LEVELS && a->k_az % ((size_t)2 << (a->levels - 1)) == 0 &&
	       a->k_el % ((size_t)2 << (a->levels - 1)) == 0) {
		size_t s_az = a->k_az >> a->levels, s_el = a->k_el >> a->levels, b1;
		if (s_az < 2 || s_el < 2)
			break; /* a grid of every node keeps nothing the others need */
		size_t n1 = ((t->n_el + s_el - 1) / s_el + 1) * ((t->n_az + s_az - 1) / s_az + 1);
		if (!umb_mul3_size(n1, a->w_lit, sizeof(uint64_t), &b1) || b1 > MAX_CODE_BYTES)
			break;
		a->levels++;
	}
	for (int l = 0; l < a->levels; l++)
		if (axis_coarse(t->n_el, a->k_el >> l, 0, &a->el_c[l], &a->n_el_c[l], &a->el_lo[l],
				&a->el_hi[l]) ||
		    axis_coarse(t->n_az, a->k_az >> l, wrap, &a->az_c[l], &a->n_az_c[l], &a->az_lo[l],
				&a->az_hi[l]))
			goto nomem;
	size_t nc;
	const int fl = a->levels - 1; /* the finest kept grid */
	if (!umb_mul_size(a->n_el_c[fl], a->n_az_c[fl], &nc))
		goto nomem;
	a->slot = malloc(nc * sizeof *a->slot);
	if (!a->slot)
		goto nomem;
	for (size_t i = 0; i < nc; i++)
		a->slot[i] = -1;
	/* the nodes the directions [d0, d1) need: a kept grid's node itself,
	 * the corners of the others on the finest kept grid, and then, level by
	 * level down, the corners of every node needed on the grid below */
	for (size_t d = t->d0; d < t->d1; d++) {
		int l = umb_adapt_level(a, d);
		int32_t *c[4];
		unsigned n = corners_of(a, l == a->levels ? fl : l, d, c);
		for (unsigned i = 0; i < n; i++)
			*c[i] = 0;
	}
	for (int l = fl; l >= 1; l--)
		for (size_t ie1 = 0; ie1 < a->n_el_c[fl]; ie1++)
			for (size_t ia1 = 0; ia1 < a->n_az_c[fl]; ia1++) {
				size_t d = a->el_c[fl][ie1] * t->n_az + a->az_c[fl][ia1];
				int32_t *c[4];
				if (*slot_at(a, ie1, ia1) < 0 || umb_adapt_level(a, d) != l)
					continue;
				unsigned n = corners_of(a, l - 1, d, c);
				for (unsigned i = 0; i < n; i++)
					*c[i] = 0;
			}
	for (size_t i = 0; i < nc; i++)
		a->n_slots += a->slot[i] == 0;
	size_t bytes;
	if (!umb_mul3_size(a->n_slots, a->w_lit, sizeof(uint64_t), &bytes) || bytes > MAX_CODE_BYTES) {
		size_t ns = a->n_slots, ncells = a->plan->n_cells;
		umb_adapt_free(a);
		return umb_err_set(err, UMB_ERR_RANGE,
				   "adaptive: %zu kept directions x %zu sample cells is more than 2 GiB of "
				   "bits (use a larger adaptive coarse step or spacing)", ns, ncells);
	}
	a->bits = malloc(bytes ? bytes : 1);
	for (int l = 0; l < a->levels; l++)
		if (!(a->items[l] = malloc((a->n_slots ? a->n_slots : 1) * sizeof *a->items[l])))
			goto nomem;
	if (!a->bits)
		goto nomem;
	/* slots and items in direction order (deterministic) */
	int32_t next = 0;
	for (size_t ie1 = 0; ie1 < a->n_el_c[fl]; ie1++)
		for (size_t ia1 = 0; ia1 < a->n_az_c[fl]; ia1++) {
			int32_t *s = slot_at(a, ie1, ia1);
			if (*s < 0)
				continue;
			*s = next++;
			size_t d = a->el_c[fl][ie1] * t->n_az + a->az_c[fl][ia1];
			int l = umb_adapt_level(a, d);
			a->items[l][a->n_items[l]++] = d;
		}
	*out = a;
	return UMB_OK;
nomem:
	umb_adapt_free(a);
	return umb_err_set(err, UMB_ERR_NOMEM, "adaptive: out of memory");
}

uint64_t *umb_adapt_slot(struct umb_adapt *a, size_t d)
{
	size_t ie = d / a->t->n_az, ia = d % a->t->n_az;
	if (umb_adapt_level(a, d) == a->levels)
		return NULL;
	int32_t s = *slot_at(a, a->el_lo[a->levels - 1][ie], a->az_lo[a->levels - 1][ia]);
	return s < 0 ? NULL : a->bits + (size_t)s * a->w_lit;
}

void umb_adapt_prior(const struct umb_adapt *a, size_t d, struct umb_illum_prior *pr)
{
	int32_t *c[4];
	int l = umb_adapt_level(a, d);
	memset(pr, 0, sizeof *pr);
	if (l == 0)
		return;
	pr->n = corners_of(a, l - 1, d, c);
	for (unsigned i = 0; i < pr->n; i++)
		pr->lit[i] = a->bits + (size_t)*c[i] * a->w_lit;
}
