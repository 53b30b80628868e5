/* Internal to lib/rt: the albedo force through a bilinear SRP table by
 * exact binning of the sources on the table's cells (lib/rt/albedo_bins.c,
 * used by lib/rt/albedo_force.c). */
#ifndef UMBRA_ALBEDO_BINS_H
#define UMBRA_ALBEDO_BINS_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>

#include "umbra/table.h"

struct umb_alb_bins {
	const struct umb_table *t;
	int ch[6];                 /* Fx Fy Fz Tx Ty Tz */
	double (*acc)[4];          /* [n_el - 1][n_az]: sum E w00, E w01, E w10, E w11 */
	uint32_t *used;            /* cells with a source, in the order first met */
	size_t n_used, n_cells;
	uint32_t *stamp, gen;      /* a cell's sums are current when its stamp is gen */
	long naz, nel;             /* the table's axes, as the lookup reads them */
	double el0, el_inv_step, az0, az_inv_step, az_last;
	double slope_az, slope_el; /* largest |dF_n| per rad of azimuth / elevation (m^2/rad) */
	double f_max;              /* largest |F_n| of the nodes (m^2) */
	double e_sum;              /* sum of the binned E (W/m^2) */
	double dcm_be[3][3];       /* body from ECEF */
};

/* Workspace for t with the force and torque channels ch; 0: ready, 1: the
 * table does not allow exact binning (not a whole table with uniform axes
 * closing the azimuth circle and both poles, i.e. not t->direct_bilinear
 * with pole rows), -1: out of memory. */
int umb_alb_bins_init(struct umb_alb_bins *b, const struct umb_table *t, const int ch[6]);
void umb_alb_bins_free(struct umb_alb_bins *b);

/* Empty the bins for the attitude dcm_be (body from ECEF). */
void umb_alb_bins_begin(struct umb_alb_bins *b, const double dcm_be[3][3]);

/* One source: unit direction u_e (ECEF) and irradiance e (W/m^2). */
void umb_alb_bins_add(struct umb_alb_bins *b, const double u_e[3], double e_W_m2);

/* Force f (N) and torque t (N m, about the table's reference point) of
 * the binned sources, one blend per occupied table cell; *bound_N: bound
 * on |f - sum of one bilinear lookup per source| (the bins' azimuth and
 * elevation within UMB_ALB_BIN_ANGLE_RAD, and rounding); returns the
 * number of occupied cells. */
size_t umb_alb_bins_end(struct umb_alb_bins *b, double f[3], double t[3], double *bound_N);

/* The per-cell albedo sum (umb_albedo_irradiance_flat) straight into the
 * bins (begun by the caller): the cells wholly lit, seen and small in the
 * frame of their band (the same sources as the per-cell walk's to
 * rounding), the others exactly as the walk takes them
 * (lib/rt/albedo_flat.c).  res as umb_albedo_irradiance's, but for the
 * sources of the band-frame pieces only e_total_W_m2 and n_sources (s_e,
 * e_nadir_W_m2 and u_mean_e are partial). */
struct umb_albedo_map;
struct umb_albedo_opts;
struct umb_albedo_result;
void umb_alb_flat_bins(const struct umb_albedo_map *m, const double r_e[3], const double sun_e[3],
		       double phi_W_m2, const struct umb_albedo_opts *opts, struct umb_alb_bins *bins,
		       struct umb_albedo_result *res);

/* The albedo force by blocks (lib/rt/albedo_blocks.c): the per-cell walk
 * into the bins (begun by the caller), but for nodes wholly lit and seen
 * whose certified bound against their cells' sum is within their share of
 * tol_N (N), which are one source each; *bound_N: the sum of the accepted
 * nodes' bounds (the bins' own part comes from umb_alb_bins_end);
 * *n_blocks: the nodes taken as one source.  res as umb_albedo_irradiance's. */
void umb_alb_blocks_bins(const struct umb_albedo_map *m, const double r_e[3], const double sun_e[3],
			 double phi_W_m2, const struct umb_albedo_opts *opts, double tol_N,
			 struct umb_alb_bins *bins, struct umb_albedo_result *res, double *bound_N,
			 size_t *n_blocks);

/* The albedo force by patches (lib/rt/albedo_patches.c): rectangles of
 * map cells as one source each (moments from the map's summed-area
 * tables), those crossed by an edge one soft source, single cells as the
 * full sum, the patch of the largest error estimate halved until the sum of
 * the estimates is within cfg->tol_N; into the bins (begun by the caller).
 * res as umb_albedo_irradiance's; *est_N: that sum (N, an estimate against
 * the full sum, not a certified bound); *n_patches: the rectangles of
 * several cells taken as one source. */
#define UMB_ALB_PATCH_LEVELS 4
#define UMB_ALB_PATCH_CUBE_N 16
/* The estimate's scales: on its spread term (the largest curvature near
 * the direction, an upper estimate of the table's second derivative); on
 * its kernel term (the largest error of a sweep: a quarter of it, since
 * near nadir the cells the full sum cuts make the error one-signed); on a
 * soft edge patch's irradiance range (between 0 and an upper bound, so
 * its soft value may be off by the larger of itself and what the bound
 * leaves above it).  Calibrated on the benchmark's orbit (HST table at 700
 * km, and the Kepler table tumbling, reflection and emission; checked at
 * 300, 400, 2,000 km and GEO): the error stayed below 0.74 of the estimate
 * at every point (0.44 below GEO) for tolerances of 1e-3 .. 0.1 of the
 * mean force (docs/physics.md "Albedo
 * force"; tests/test-albedo-patches.c checks that it holds).  With the
 * kernel's at 0.06, as the spread's, it held as well, but not when the
 * patches were first cut smaller (an a-priori split by share of the
 * tolerance): at 1e-3, 44 of 63 points, error/estimate 5.1; at 0.25, 62 of
 * 63 (1.4). */
#define UMB_ALB_PATCH_CAL 0.06
#define UMB_ALB_PATCH_CAL_KERN 0.25
#define UMB_ALB_PATCH_SOFT 0.1
/* A patch waiting in the heap: its rectangle of cells (j0 < n_lon, j1 - j0
 * <= n_lon), irradiance, E u, spread (W/m^2), estimate (W/m^2 m^2) and the
 * side to halve. */
struct umb_alb_patch {
	uint32_t i0, i1, j0, j1;
	double e, s[3], spread, est;
	uint8_t split_lat;
};
struct umb_alb_patch_cfg {
	/* per level l, for patches at most rad_max / 2^l across: the local
	 * curvature of the force channels (m^2/rad^2) and largest |F_n| (m^2)
	 * per texel of umb_alb_cube_texel_n (UMB_ALB_PATCH_CUBE_N), over the
	 * nodes within half that size and a table cell's diagonal */
	const float *cube_h[UMB_ALB_PATCH_LEVELS];
	const float *cube_f[UMB_ALB_PATCH_LEVELS];
	double tol_N;         /* tolerance (N) on the sum of the estimates */
	struct umb_alb_patch *heap; /* [heap_cap] workspace */
	size_t heap_cap;
	double rad_max;       /* largest apparent size of a patch (rad) */
	double edge_rad;      /* largest size on the ground of a soft edge patch (rad) */
};
void umb_alb_patches_bins(const struct umb_albedo_map *m, const double r_e[3], const double sun_e[3],
			  double phi_W_m2, const struct umb_albedo_opts *opts,
			  const struct umb_alb_patch_cfg *cfg, struct umb_alb_bins *bins,
			  struct umb_albedo_result *res, double *est_N, size_t *n_patches);

/* A cube map of directions: n x n texels on each of the 6 faces (the
 * clusters' bounds: UMB_ALB_CUBE_N); the texel of the nonzero vector u
 * (the face of its largest component, then the other two over it). */
#define UMB_ALB_CUBE_N 8
#define UMB_ALB_CUBE_TEXELS (6 * UMB_ALB_CUBE_N * UMB_ALB_CUBE_N)
static inline size_t umb_alb_cube_texel_n(const double u[3], int n)
{
	double ax = fabs(u[0]), ay = fabs(u[1]), az = fabs(u[2]), m, p, q;
	size_t face;
	if (ax >= ay && ax >= az) {
		face = u[0] > 0.0 ? 0 : 1;
		m = ax, p = u[1], q = u[2];
	} else if (ay >= az) {
		face = u[1] > 0.0 ? 2 : 3;
		m = ay, p = u[0], q = u[2];
	} else {
		face = u[2] > 0.0 ? 4 : 5;
		m = az, p = u[0], q = u[1];
	}
	if (!(m > 0.0))
		return 0;
	int a = (int)((p / m + 1.0) * 0.5 * n), b = (int)((q / m + 1.0) * 0.5 * n);
	a = a < 0 ? 0 : a >= n ? n - 1 : a;
	b = b < 0 ? 0 : b >= n ? n - 1 : b;
	return (face * (size_t)n + (size_t)a) * (size_t)n + (size_t)b;
}
static inline size_t umb_alb_cube_texel(const double u[3])
{
	return umb_alb_cube_texel_n(u, UMB_ALB_CUBE_N);
}

/* Largest error (rad) of the bins' azimuth and elevation (albedo_bins.c). */
#define UMB_ALB_BIN_ANGLE_RAD 2.5e-6

/* atan2(y, x) in [-pi, pi] within UMB_ALB_BIN_ANGLE_RAD (odd polynomial
 * on [0, 1] after the octant reduction; its largest error over a sweep of
 * 1e7 points is 1.66e-6 rad) */
#define UMB_ALB_BIN_ATAN_POLY(t, t2)                                                                    \
	((t) * (0.99997726 + (t2) * (-0.33262347 + (t2) * (0.19354346 + (t2) * (-0.11643287 +     \
	 (t2) * (0.05265332 - (t2) * 0.01172120))))))

/* atan2(y, x) in [-pi, pi] within UMB_ALB_BIN_ANGLE_RAD by that polynomial
 * after the octant reduction ((0, 0) gives 0): the bins' angles, and the
 * direction clusters' (albedo_force.c), which need only some partition of
 * the directions (libm's atan2 and hypot were 17 % of the clustered
 * evaluation). */
static inline double umb_alb_bin_atan2(double y, double x)
{
	double ax = fabs(x), ay = fabs(y), mx = ax > ay ? ax : ay, mn = ax > ay ? ay : ax;
	if (!(mx > 0.0))
		return 0.0;
	double t = mn / mx, t2 = t * t;
	double a = UMB_ALB_BIN_ATAN_POLY(t, t2);
	if (ay > ax)
		a = M_PI_2 - a;
	if (x < 0.0)
		a = M_PI - a;
	return y < 0.0 ? -a : a;
}

#endif
