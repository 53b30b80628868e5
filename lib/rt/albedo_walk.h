/* Internal to lib/rt: the pieces of the albedo irradiance integral
 * (lib/rt/albedo_integrate.c), shared by the quadtree walk
 * (umb_albedo_irradiance) and the flat pass over the map's rows
 * (lib/rt/albedo_flat.c, umb_albedo_irradiance_flat), so that a map cell
 * gives the same source, to the bit, in both. */
#ifndef UMBRA_ALBEDO_WALK_H
#define UMBRA_ALBEDO_WALK_H

#include <math.h>

#include "umbra/albedo.h"

struct umb_alb_walk {
	const struct umb_albedo_map *m;
	double r_e[3], zen[3], sun[3], r, cos_h, gamma_h, k; /* k = phi / pi */
	double block_rad, edge_sin;
	int per_cell, emit, edge_cells;
	umb_albedo_source_fn src;
	umb_albedo_source_ex_fn src_ex;
	void *ctx;
	struct umb_albedo_result *res;
};

/* Set up w (and zero res) for the spacecraft at r_e; 0: nothing to
 * integrate (inside the Earth or no light). */
int umb_alb_walk_init(struct umb_alb_walk *w, const struct umb_albedo_map *m, const double r_e[3],
		      const double sun_e[3], double phi_W_m2, const struct umb_albedo_opts *opts,
		      struct umb_albedo_result *res);

/* A piece wholly lit and seen: the second-order rule on its moments
 * W, M1, M2; *spread (may be NULL) gets the spread of its directions. */
void umb_alb_piece2(const struct umb_alb_walk *w, double W, const double m1[3], const double m2[6],
		    double *e, double s[3], double *spread);

/* A piece of moment mo (sum rho int e dA, m^2) and half-sizes a (rad,
 * north-south) and b (rad, east-west) about its centroid, crossed by the
 * horizon or the terminator (a = b = 0: wholly lit and seen): the mean of
 * the positive parts of the lit and seen factors across it, the kernel at
 * its centroid; adds its irradiance to *e and E u to s. */
void umb_alb_piece_soft(const struct umb_alb_walk *w, const double mo[3], double a, double b,
			double *e, double s[3]);

/* The map's summed-area tables and trigonometry for the patches
 * (lib/rt/albedo_patches.c); nonzero: out of memory. */
int umb_alb_patches_build(struct umb_albedo_map *m);

/* A map cell (its leaf node) as the per-cell walk takes it: classified by
 * its own cap, then one second-order piece, one soft piece or cut; adds
 * its irradiance to *e and E u to s. */
void umb_alb_leaf(const struct umb_alb_walk *w, const struct umb_albedo_node *nd, double *e,
		  double s[3]);

/* Cosines of the nearest and farthest angle between the unit vector a and
 * the points of the cap of angular radius (cos_r, sin_r) about c (inline:
 * the per-cell walk's inner loop). */
static inline void umb_alb_cap_bounds(const double c[3], double cos_r, double sin_r,
				      const double a[3], double *cos_near, double *cos_far)
{
	double ca = c[0] * a[0] + c[1] * a[1] + c[2] * a[2], sa = sqrt(fmax(0.0, 1.0 - ca * ca));
	*cos_near = ca >= cos_r ? 1.0 : ca * cos_r + sa * sin_r;
	*cos_far = ca <= -cos_r ? -1.0 : ca * cos_r - sa * sin_r;
}

/* 1: the node's nested cap (which holds the caps of all the cells below
 * it, umbra/albedo.h) is wholly beyond the horizon or dark: then every cell
 * below it would drop itself, so the per-cell walk drops the node and its
 * sum is that of the cells by their own caps (what the flat pass,
 * umb_albedo_irradiance_flat, adds up). */
static inline int umb_alb_nested_dropped(const struct umb_alb_walk *w,
					 const struct umb_albedo_node *nd)
{
	double zn, zf, sn, sf;
	umb_alb_cap_bounds(nd->c_e, nd->cos_rn, nd->sin_rn, w->zen, &zn, &zf);
	if (zn <= w->cos_h)
		return 1;
	if (w->emit)
		return 0;
	umb_alb_cap_bounds(nd->c_e, nd->cos_rn, nd->sin_rn, w->sun, &sn, &sf);
	return sn <= 0.0;
}

/* Mean of max(0, x') for x' uniform in [x - h, x + h]: the lit (or seen)
 * share of a piece whose centre is at x from the terminator (horizon) and
 * that spans +-h across it (the soft piece). */
static inline double umb_alb_soft_pos(double x, double h)
{
	if (x >= h)
		return x;
	if (x <= -h)
		return 0.0;
	return (x + h) * (x + h) / (4.0 * h);
}

/* What to do with a piece of centre c, angular radius (cr, sr): 0 drop,
 * 1 integrate as one piece, 2 cut, 3 one soft piece (crossed by an edge).
 * Inline: every candidate cell of the walk and of the flat pass. */
static inline int umb_alb_classify(const struct umb_alb_walk *w, const double c[3], double cr,
				   double sr)
{
	const double R = UMB_ALBEDO_R_EARTH_M;
	double zn, zf, sn, sf;
	umb_alb_cap_bounds(c, cr, sr, w->zen, &zn, &zf);
	if (w->emit) {
		sn = sf = 1.0; /* emission: no terminator */
	} else {
		umb_alb_cap_bounds(c, cr, sr, w->sun, &sn, &sf);
	}
	if (zn <= w->cos_h || sn <= 0.0)
		return 0; /* wholly beyond the horizon or dark */
	double dl = sqrt(fmax(R * R + w->r * w->r - 2.0 * R * w->r * zn, 0.0));
	/* small seen from the spacecraft: the 1/d^2 kernel is smooth over it */
	int small = cr > 0.0 && 2.0 * R * sr <= w->block_rad * dl;
	if (!small)
		return 2;
	if (zf > w->cos_h && sf > 0.0)
		return 1; /* wholly lit and seen: the second-order rule */
	/* crossed by the horizon or the terminator: cut down to edge_rad */
	return sr > w->edge_sin ? 2 : 3;
}

/* What the walk does with a cell by its own cap: 0 drop, 1 one
 * second-order piece, 2 cut, 3 one soft piece; umb_alb_leaf_as: do it. */
static inline int umb_alb_leaf_kind(const struct umb_alb_walk *w, const struct umb_albedo_node *nd)
{
	return umb_alb_classify(w, nd->c_e, nd->cos_r, nd->sin_r);
}
void umb_alb_leaf_as(const struct umb_alb_walk *w, const struct umb_albedo_node *nd, int kind,
		     double *e, double s[3]);

/* Report a source of irradiance e and sum E u = s (nothing when e <= 0). */
void umb_alb_emit(const struct umb_alb_walk *w, double e, const double s[3], double spread,
		  double edge);

#endif
