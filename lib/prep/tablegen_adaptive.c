/* Adaptive sampled tables (umb_tablegen_options.adaptive_tol): coherence of
 * the masks across directions.
 *
 * The table's direction grid is cut into coarse cells of about
 * adaptive_coarse_deg (every K-th node in elevation and azimuth, the last
 * node of a partial axis added).  The coarse nodes are sampled in full, and
 * the outcome of every sample cell is kept as one bit (its ray unoccluded;
 * 0 on a facet facing away); the cells of a facet at one spacing do not
 * depend on the direction.  The cells are those of umb_illum_compute (the
 * same rays, bit for bit) except on facets where those would be long
 * needles, which get compact cells of the same number (umb_illum_plan,
 * illum.c): there the adaptive table samples shadow edges better than the
 * uniform one, and differs from it at the coarse nodes too.  A
 * direction inside a coarse cell then decides, on every facet facing it,
 * each cell on which all corners agree (lit, or not lit) without a ray,
 * and traces the others (the cells the shadow edges cross between the
 * corners, and those of a facet turning away, which no corner where it
 * faces away sees lit) and a lattice of guard cells about adaptive_tol x
 * the facet's longest edge apart (at most 5 cells apart on a facet with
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
 * (whichever thread or shard computes it), so every direction's result is
 * the same for any thread count, shard layout or MPI rank count.  A shard
 * computes the coarse nodes its own directions need, some of them outside
 * its range (their values are not kept).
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
	free(a->el_c);
	free(a->az_c);
	free(a->el_lo);
	free(a->el_hi);
	free(a->az_lo);
	free(a->az_hi);
	free(a->slot);
	free(a->bits);
	umb_illum_plan_free(a->plan);
	free(a->items);
	free(a);
}

/* Coarse position (ie_c, ia_c) -> slot index (or -1); ia_c == n_az_c wraps. */
static int32_t *slot_at(const struct umb_adapt *a, size_t ie_c, size_t ia_c)
{
	if (ia_c == a->n_az_c)
		ia_c = 0;
	return &a->slot[ie_c * a->n_az_c + ia_c];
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
	if (axis_coarse(t->n_el, a->k_el, 0, &a->el_c, &a->n_el_c, &a->el_lo, &a->el_hi) ||
	    axis_coarse(t->n_az, a->k_az, wrap, &a->az_c, &a->n_az_c, &a->az_lo, &a->az_hi))
		goto nomem;
	size_t nc;
	if (!umb_mul_size(a->n_el_c, a->n_az_c, &nc))
		goto nomem;
	a->slot = malloc(nc * sizeof *a->slot);
	if (!a->slot)
		goto nomem;
	for (size_t i = 0; i < nc; i++)
		a->slot[i] = -1;
	/* the coarse nodes the directions [d0, d1) need: their corners */
	for (size_t d = t->d0; d < t->d1; d++) {
		size_t ie = d / t->n_az, ia = d % t->n_az;
		uint32_t e2[2] = { a->el_lo[ie], a->el_hi[ie] }, z2[2] = { a->az_lo[ia], a->az_hi[ia] };
		for (int p = 0; p < 2; p++)
			for (int q = 0; q < 2; q++) {
				int32_t *s = slot_at(a, e2[p], z2[q]);
				if (*s < 0) {
					*s = 0;
					a->n_slots++;
				}
			}
	}
	size_t bytes;
	if (!umb_mul3_size(a->n_slots, a->w_lit, sizeof(uint64_t), &bytes) || bytes > MAX_CODE_BYTES) {
		size_t ns = a->n_slots, ncells = a->plan->n_cells;
		umb_adapt_free(a);
		return umb_err_set(err, UMB_ERR_RANGE,
				   "adaptive: %zu coarse directions x %zu sample cells is more than 2 GiB of "
				   "bits (use a larger adaptive coarse step or spacing)", ns, ncells);
	}
	a->bits = malloc(bytes ? bytes : 1);
	a->items = malloc((a->n_slots ? a->n_slots : 1) * sizeof *a->items);
	if (!a->bits || !a->items)
		goto nomem;
	/* slots and items in direction order (deterministic) */
	for (size_t ie_c = 0; ie_c < a->n_el_c; ie_c++)
		for (size_t ia_c = 0; ia_c < a->n_az_c; ia_c++) {
			int32_t *s = slot_at(a, ie_c, ia_c);
			if (*s < 0)
				continue;
			*s = (int32_t)a->n_items;
			a->items[a->n_items++] = a->el_c[ie_c] * t->n_az + a->az_c[ia_c];
		}
	*out = a;
	return UMB_OK;
nomem:
	umb_adapt_free(a);
	return umb_err_set(err, UMB_ERR_NOMEM, "adaptive: out of memory");
}

int umb_adapt_is_coarse(const struct umb_adapt *a, size_t d)
{
	size_t ie = d / a->t->n_az, ia = d % a->t->n_az;
	return a->el_lo[ie] == a->el_hi[ie] && a->az_lo[ia] == a->az_hi[ia];
}

uint64_t *umb_adapt_slot(struct umb_adapt *a, size_t d)
{
	size_t ie = d / a->t->n_az, ia = d % a->t->n_az;
	int32_t s = *slot_at(a, a->el_lo[ie], a->az_lo[ia]);
	return s < 0 ? NULL : a->bits + (size_t)s * a->w_lit;
}

void umb_adapt_prior(const struct umb_adapt *a, size_t d, struct umb_illum_prior *pr)
{
	size_t ie = d / a->t->n_az, ia = d % a->t->n_az;
	uint32_t e2[2] = { a->el_lo[ie], a->el_hi[ie] }, z2[2] = { a->az_lo[ia], a->az_hi[ia] };
	memset(pr, 0, sizeof *pr);
	/* the distinct corners (1, 2 or 4) */
	for (int p = 0; p < 2; p++)
		for (int q = 0; q < 2; q++) {
			if ((p && e2[1] == e2[0]) || (q && z2[1] == z2[0]))
				continue;
			const uint64_t *b = a->bits + (size_t)*slot_at(a, e2[p], z2[q]) * a->w_lit;
			pr->lit[pr->n++] = b;
		}
}
