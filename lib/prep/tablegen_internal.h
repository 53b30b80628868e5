/* Internal to lib/prep/tablegen*.c: the coarse-direction codes of an
 * adaptive table (tablegen_adaptive.c; see the top of that file). */
#ifndef UMBRA_TABLEGEN_INTERNAL_H
#define UMBRA_TABLEGEN_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "illum_internal.h"
#include "umbra/illum.h"
#include "umbra/status.h"
#include "umbra/table.h"

/* Most grids kept: the coarse one and finer ones at half its step, a
 * quarter, ... */
#define UMB_ADAPT_MAX_LEVELS 4

struct umb_adapt {
	const struct umb_table *t;
	size_t nf;                 /* facets */
	size_t k_az, k_el;         /* table nodes per coarse cell */
	int levels;                /* grids kept: level l every (k >> l)-th node (1..MAX) */
	/* per level l < levels, 0 the coarse grid: */
	size_t *el_c[UMB_ADAPT_MAX_LEVELS], *az_c[UMB_ADAPT_MAX_LEVELS]; /* node indices */
	size_t n_el_c[UMB_ADAPT_MAX_LEVELS], n_az_c[UMB_ADAPT_MAX_LEVELS];
	/* [n_el], [n_az] grid positions below/above each node (equal on one;
	 * az_hi == n_az_c: the cell that wraps to 0) */
	uint32_t *el_lo[UMB_ADAPT_MAX_LEVELS], *el_hi[UMB_ADAPT_MAX_LEVELS];
	uint32_t *az_lo[UMB_ADAPT_MAX_LEVELS], *az_hi[UMB_ADAPT_MAX_LEVELS];
	int32_t *slot;             /* [n_el_c n_az_c of the finest kept grid] slot of a needed
				    * node, or -1 */
	struct umb_illum_plan *plan; /* cells, ray origins and guards of the mesh */
	size_t w_lit;              /* words of the cell bits of one node */
	uint64_t *bits;            /* [n_slots][w_lit]: lit bits of the cells */
	size_t n_slots;            /* nodes needed (of every kept grid) */
	size_t *items[UMB_ADAPT_MAX_LEVELS]; /* [n_items[l]] directions of the needed nodes of
					      * level l, increasing */
	size_t n_items[UMB_ADAPT_MAX_LEVELS];
};

/* The coarse grid of table t (whole or part: the coarse nodes its
 * directions [d0, d1) need) at about coarse_deg, for the mesh of scene
 * sampled at spacing_m (> 0) with guard cells guard_rel (the tolerance)
 * of a facet's longest edge apart.  UMB_ERR_NOMEM, or UMB_ERR_RANGE when
 * the bits would take more than 2 GiB. */
enum umb_status umb_adapt_new(const struct umb_table *t, const struct umb_scene *scene, double spacing_m,
			      double coarse_deg, double guard_rel, struct umb_adapt **out,
			      struct umb_err *err);
void umb_adapt_free(struct umb_adapt *a);

/* Level of direction d: 0 a coarse node (sampled in full), l < levels a
 * node of kept grid l (decided from the nodes of grid l - 1 around it, its
 * bits kept), levels another (decided from the nodes of the finest kept
 * grid around it). */
int umb_adapt_level(const struct umb_adapt *a, size_t d);

/* The bits of node d of a kept grid (w_lit words), for
 * umb_illum_compute_prior's bits_lit, or NULL when d is not a needed one.
 * Distinct d are distinct memory (threads may fill them at once). */
uint64_t *umb_adapt_slot(struct umb_adapt *a, size_t d);

/* The prior of direction d of level l >= 1 (every node of grid l - 1
 * around it filled); n = 0 for a coarse node. */
void umb_adapt_prior(const struct umb_adapt *a, size_t d, struct umb_illum_prior *pr);

/* Shared by tablegen.c and tablegen_check.c. */
struct umb_tablegen_options;
/* UMB_ERR_INVALID naming the option when o cannot make a table. */
enum umb_status umb_tablegen_check_opts(const struct umb_tablegen_options *o, struct umb_err *err);
/* Non-zero when the extra axes of t are those of o. */
int umb_tablegen_axes_match(const struct umb_tablegen_options *o, const struct umb_table *t);
/* Worker threads for n_items work items: want, or the online CPUs when 0; 1..256. */
unsigned umb_tablegen_n_threads(unsigned want, size_t n_items);

#endif
