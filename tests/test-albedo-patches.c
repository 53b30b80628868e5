/* The albedo force by patches (lib/rt/albedo_patches.c,
 * UMB_ALBEDO_SCHEME_PATCHES) against the full cell sum (one source per
 * map cell, one SRP-table lookup each):
 *  - at a vanishing tolerance every patch is halved down to single cells,
 *    taken as the full sum takes them: the exact bins' force (the full
 *    sum's sources on the table's cells) to rounding, on three grids, over
 *    the date line and the poles, reflection and emission; this checks the
 *    summed-area tables, the longitude wrap and the halving;
 *  - over one 700 km orbit of a real mesh's table (HST, the benchmark's
 *    case) at tolerances of 1e-3 .. 0.1 of the mean |F|, and tumbling with
 *    the Kepler table (sources over the whole table, its poles and seam),
 *    and HST at 300, 400, 2,000 km and GEO:
 *    |F - F_full| is within the tolerance at every lit point, and within
 *    the reported estimate (which is calibrated, not certified: this is
 *    the check of that calibration), with fewer sources than cells;
 *  - the same inputs give the same bytes in any order of calls (no state). */
#include <glib.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "umbra/albedo.h"
#include "umbra/albedo_force.h"
#include "umbra/table.h"
#include "umbra/vecmath.h"

#define PHI 1361.0

static struct umb_table *open_table(const char *rel)
{
	struct umb_err err = { 0 };
	struct umb_table *t = NULL;
	char *path = umb_test_src_path(rel);
	g_assert_cmpint(umb_table_open(path, 0, &t, &err), ==, UMB_OK);
	g_free(path);
	return t;
}

/* the benchmark's smooth field 0.05..0.75, on an n_lat x n_lon grid */
static struct umb_albedo_map *field_map(size_t n_lat, size_t n_lon)
{
	struct umb_err err = { 0 };
	double *v = g_new(double, n_lat * n_lon);
	for (size_t i = 0; i < n_lat; i++)
		for (size_t j = 0; j < n_lon; j++) {
			double a = (double)i * 180.0 / (double)n_lat, b = (double)j * 288.0 / (double)n_lon;
			v[i * n_lon + j] = 0.4 + 0.25 * sin(0.11 * a) * cos(0.07 * b) + 0.1 * cos(0.031 * a * b);
		}
	struct umb_albedo_map *m = NULL;
	g_assert_cmpint(umb_albedo_from_values(n_lat, n_lon, v, &m, &err), ==, UMB_OK);
	g_free(v);
	return m;
}

static void nadir_frame(const double r_e[3], double dcm[3][3])
{
	double z[3], a[3] = { 0, 0, 1 }, x[3], y[3];
	umb_v3_scale(z, r_e, -1.0 / umb_v3_norm(r_e));
	if (fabs(z[2]) > 0.9)
		umb_v3_set(a, 1, 0, 0);
	umb_v3_cross(x, a, z);
	umb_v3_normalize(x, x);
	umb_v3_cross(y, z, x);
	for (int q = 0; q < 3; q++) {
		dcm[0][q] = x[q];
		dcm[1][q] = y[q];
		dcm[2][q] = z[q];
	}
}

/* At a tolerance far below anything a patch could meet, the patches are
 * the full sum's single cells: the same number of sources and irradiance
 * (to 1e-12), and the force of the full sum (one table lookup per cell)
 * within the bound of the bins' angles that the report gives. */
static void test_single_cells(void)
{
	struct umb_err err = { 0 };
	struct umb_table *t = open_table("tables/hst-srp-10deg.utab");
	static const size_t grids[3][2] = { { 18, 36 }, { 36, 72 }, { 180, 288 } };
	static const double lat_lon_deg[5][2] = { { 0, 0 }, { 10, 179.9 }, { -35, -180 }, { 88, 40 },
						  { -90, 0 } };
	static const double alt_m[2] = { 300e3, 2000e3 };
	double worst = 0.0;
	size_t n_cases = 0;
	for (int g = 0; g < 3; g++) {
		struct umb_albedo_map *m = field_map(grids[g][0], grids[g][1]);
		for (int emit = 0; emit < 2; emit++) {
			struct umb_albedo_force *bins = NULL, *pt = NULL;
			g_assert_cmpint(umb_albedo_force_new(t, 0.0, &bins, &err), ==, UMB_OK);
			g_assert_cmpint(umb_albedo_force_new(t, 1e-30, &pt, &err), ==, UMB_OK);
			umb_albedo_force_set_scheme(pt, UMB_ALBEDO_SCHEME_PATCHES);
			struct umb_albedo_opts o = { .emit = emit }, pc = { .per_cell = 1, .emit = emit };
			for (int p = 0; p < 5; p++)
				for (int a = 0; a < 2; a++) {
					double la = lat_lon_deg[p][0] * M_PI / 180, lo = lat_lon_deg[p][1] * M_PI / 180;
					double r = UMB_ALBEDO_R_EARTH_M + alt_m[a], r_e[3], dcm[3][3];
					umb_v3_set(r_e, r * cos(la) * cos(lo), r * cos(la) * sin(lo), r * sin(la));
					double sun[3] = { cos(la) * cos(lo + 0.6), cos(la) * sin(lo + 0.6), sin(la) + 0.2 };
					umb_v3_normalize(sun, sun);
					nadir_frame(r_e, dcm);
					double fb[3], fp[3], d[3];
					struct umb_albedo_force_report rb, rp;
					g_assert_cmpint(umb_albedo_force_eval(bins, m, r_e, sun, PHI,
									      (const double (*)[3])dcm, &pc,
									      UMB_INTERP_BILINEAR, fb, NULL, &rb), ==,
							UMB_OK);
					g_assert_cmpint(umb_albedo_force_eval(pt, m, r_e, sun, PHI,
									      (const double (*)[3])dcm, &o,
									      UMB_INTERP_BILINEAR, fp, NULL, &rp), ==,
							UMB_OK);
					g_assert_cmpuint(rp.n_sources, ==, rb.n_sources);
					g_assert_cmpuint(rp.n_blocks, ==, 0);
					g_assert_cmpfloat(fabs(rp.e_total_W_m2 - rb.e_total_W_m2), <=,
							  1e-12 * rb.e_total_W_m2);
					umb_v3_sub(d, fp, fb);
					double fn = umb_v3_norm(fb), e = umb_v3_norm(d);
					g_assert_cmpfloat(fn, >, 0.0);
					g_assert_cmpfloat(e, <=, rp.bound_N);
					g_assert_cmpfloat(rp.bound_N, <=, 1e-4 * fn);
					worst = fmax(worst, e / fn);
					n_cases++;
				}
			umb_albedo_force_free(bins);
			umb_albedo_force_free(pt);
		}
		umb_albedo_free(m);
	}
	g_test_message("patches at a vanishing tolerance vs the full sum: %zu cases, worst %.2g of |F|",
		       n_cases, worst);
	umb_table_free(t);
}

struct orbit {
	size_t n, n_in, n_held, src_full, src_pt, n_patches;
	double worst, worst_est, ratio, fmean;
};

/* One circular orbit at alt_m (51.6 deg, the Sun 30 deg off the orbit
 * plane) on the 1 x 1.25 degree grid, body z to nadir and x along the
 * track, or tumbling; tol_rel of the full sum's mean |F| over the orbit. */
static void orbit_run(const char *table, double alt_m, double tol_rel, int npt, int tumble, int emit,
		      struct orbit *o)
{
	struct umb_err err = { 0 };
	struct umb_table *t = open_table(table);
	struct umb_albedo_map *m = field_map(180, 288);
	const double R = UMB_ALBEDO_R_EARTH_M, r = R + alt_m, inc = 51.6 * M_PI / 180;
	double sun[3] = { cos(0.5), sin(0.5) * 0.5, 0.8 };
	umb_v3_normalize(sun, sun);
	struct umb_albedo_opts per_cell = { .per_cell = 1, .emit = emit }, fast = { .emit = emit };
	double (*r_e)[3] = g_malloc((size_t)npt * sizeof *r_e);
	double (*dcm)[3][3] = g_malloc((size_t)npt * sizeof *dcm);
	double (*ff)[3] = g_malloc((size_t)npt * sizeof *ff);
	size_t *nf = g_new(size_t, npt);
	for (int k = 0; k < npt; k++) {
		double u = 2 * M_PI * k / npt;
		double p[3] = { cos(u), sin(u) * cos(inc), sin(u) * sin(inc) };
		double x[3] = { -sin(u), cos(u) * cos(inc), cos(u) * sin(inc) }, z[3], y[3];
		umb_v3_scale(r_e[k], p, r);
		umb_v3_scale(z, p, -1.0);
		umb_v3_cross(y, z, x);
		for (int q = 0; q < 3; q++) {
			dcm[k][0][q] = x[q];
			dcm[k][1][q] = y[q];
			dcm[k][2][q] = z[q];
		}
		if (tumble) {
			double ax[3] = { cos(0.7 * k), sin(0.7 * k) * cos(1.3 * k), sin(0.7 * k) * sin(1.3 * k) };
			double an = 2.4 * k, c = cos(an), sn = sin(an);
			for (int i = 0; i < 3; i++)
				for (int j = 0; j < 3; j++)
					dcm[k][i][j] = (i == j ? c : 0.0) + (1.0 - c) * ax[i] * ax[j] +
						       sn * (i == j ? 0.0 : ((j - i + 3) % 3 == 1 ? -1.0 : 1.0) *
							     ax[3 - i - j]);
		}
	}
	memset(o, 0, sizeof *o);
	struct umb_albedo_force *full = NULL, *pt = NULL;
	g_assert_cmpint(umb_albedo_force_new(t, 0.0, &full, &err), ==, UMB_OK);
	for (int k = 0; k < npt; k++) {
		struct umb_albedo_force_report rf;
		g_assert_cmpint(umb_albedo_force_eval(full, m, r_e[k], sun, PHI, (const double (*)[3])dcm[k],
						      &per_cell, UMB_INTERP_BILINEAR, ff[k], NULL, &rf), ==,
				UMB_OK);
		nf[k] = rf.n_sources;
		o->fmean += umb_v3_norm(ff[k]) / npt;
	}
	double tol = tol_rel * o->fmean;
	g_assert_cmpint(umb_albedo_force_new(t, tol, &pt, &err), ==, UMB_OK);
	umb_albedo_force_set_scheme(pt, UMB_ALBEDO_SCHEME_PATCHES);
	for (int k = 0; k < npt; k++) {
		double fp[3], d[3];
		struct umb_albedo_force_report rp;
		g_assert_cmpint(umb_albedo_force_eval(pt, m, r_e[k], sun, PHI, (const double (*)[3])dcm[k],
						      &fast, UMB_INTERP_BILINEAR, fp, NULL, &rp), ==, UMB_OK);
		umb_v3_sub(d, fp, ff[k]);
		double e = umb_v3_norm(d);
		g_assert_cmpint(rp.certified, ==, 0);
		if (umb_v3_norm(ff[k]) == 0.0 && rp.n_sources == 0) {
			g_assert_cmpfloat(umb_v3_norm(fp), ==, 0.0); /* night: nothing either way */
			continue;
		}
		/* at the terminator a soft patch may find light where no cell's own
		 * cap does: within the tolerance and the estimate as anywhere */
		o->n++;
		o->n_in += e <= tol;
		o->n_held += e <= rp.bound_N;
		o->worst = fmax(o->worst, e);
		o->worst_est = fmax(o->worst_est, rp.bound_N);
		o->ratio = fmax(o->ratio, e / rp.bound_N);
		o->src_full += nf[k];
		o->src_pt += rp.n_sources;
		o->n_patches += rp.n_blocks;
	}
	umb_albedo_force_free(full);
	umb_albedo_force_free(pt);
	umb_albedo_free(m);
	umb_table_free(t);
	g_free(r_e);
	g_free(dcm);
	g_free(ff);
	g_free(nf);
}

static void check_orbit(const char *what, const struct orbit *o, double tol_rel)
{
	g_test_message("%s, tolerance %.0e of the mean |F| (%.3g N): %zu lit points, worst |F - F_full| "
		       "%.3g N (%.2g of the mean |F|), within the tolerance at %zu; worst estimate %.3g N, "
		       "error within it at %zu, largest error/estimate %.2f; sources %.0f per point "
		       "(full sum %.0f), of which %.0f patches", what, tol_rel, tol_rel * o->fmean, o->n,
		       o->worst, o->worst / o->fmean, o->n_in, o->worst_est, o->n_held, o->ratio,
		       (double)o->src_pt / (double)o->n, (double)o->src_full / (double)o->n,
		       (double)o->n_patches / (double)o->n);
	g_assert_cmpuint(o->n, >, 0);
	g_assert_cmpuint(o->n_in, ==, o->n);
	g_assert_cmpuint(o->n_held, ==, o->n);
	g_assert_cmpfloat(o->worst_est, <=, tol_rel * o->fmean);
	g_assert_cmpuint(o->src_pt, <, o->src_full);
	g_assert_cmpuint(o->n_patches, >, 0);
}

static void test_orbit_hst(void)
{
	static const double tols[4] = { 1e-3, 1e-2, 3e-2, 1e-1 };
	for (int q = 0; q < 4; q++) {
		struct orbit o;
		orbit_run("tables/hst-srp-10deg.utab", 700e3, tols[q], 96, 0, 0, &o);
		check_orbit("HST, 700 km orbit", &o, tols[q]);
		if (q == 1)
			g_test_message("VALIDATION|albedo force|patches (estimate) vs full cell sum, HST SRP table, bilinear, 1x1.25 deg grid, 700 km orbit, tolerance 1e-2 x the mean force|%zu|%.2g|%.2g N (the tolerance, met at every point)|N",
				       o.n, o.worst, tols[q] * o.fmean);
	}
}

static void test_orbit_tumbling(void)
{
	for (int emit = 0; emit < 2; emit++) {
		struct orbit o;
		orbit_run("tables/kepler-srp-10deg.utab", 700e3, 1e-2, 40, 1, emit, &o);
		check_orbit(emit ? "Kepler tumbling, emission" : "Kepler tumbling, reflection", &o, 1e-2);
	}
}

/* The calibration at other heights: 300, 400, 2,000 km and GEO (the
 * kernel's sweep was at 700 km), HST, tolerances 1e-2 and 0.1. */
static void test_orbit_heights(void)
{
	static const double alt_m[4] = { 300e3, 400e3, 2000e3, 35786e3 }, tols[2] = { 1e-2, 1e-1 };
	for (int a = 0; a < 4; a++)
		for (int q = 0; q < 2; q++) {
			struct orbit o;
			char what[64];
			orbit_run("tables/hst-srp-10deg.utab", alt_m[a], tols[q], 48, 0, 0, &o);
			g_snprintf(what, sizeof what, "HST, %.0f km orbit", alt_m[a] / 1e3);
			check_orbit(what, &o, tols[q]);
		}
}

/* No state between calls: a point evaluated after another gives the same
 * bytes as evaluated first. */
static void test_deterministic(void)
{
	struct umb_err err = { 0 };
	struct umb_table *t = open_table("tables/hst-srp-10deg.utab");
	struct umb_albedo_map *m = field_map(180, 288);
	struct umb_albedo_force *a = NULL, *b = NULL;
	g_assert_cmpint(umb_albedo_force_new(t, 5e-7, &a, &err), ==, UMB_OK);
	g_assert_cmpint(umb_albedo_force_new(t, 5e-7, &b, &err), ==, UMB_OK);
	umb_albedo_force_set_scheme(a, UMB_ALBEDO_SCHEME_PATCHES);
	umb_albedo_force_set_scheme(b, UMB_ALBEDO_SCHEME_PATCHES);
	const double r = UMB_ALBEDO_R_EARTH_M + 700e3;
	double p1[3] = { r, 0, 0 }, p2[3] = { 0, r * 0.8, r * 0.6 }, sun[3] = { 0.8, 0.6, 0 };
	double d1[3][3], d2[3][3], fa[3], fb[3], fx[3], ta[3], tb[3];
	nadir_frame(p1, d1);
	nadir_frame(p2, d2);
	umb_albedo_force_eval(a, m, p1, sun, PHI, (const double (*)[3])d1, NULL, UMB_INTERP_BILINEAR, fa,
			      ta, NULL);
	umb_albedo_force_eval(b, m, p2, sun, PHI, (const double (*)[3])d2, NULL, UMB_INTERP_BILINEAR, fx,
			      NULL, NULL);
	umb_albedo_force_eval(b, m, p1, sun, PHI, (const double (*)[3])d1, NULL, UMB_INTERP_BILINEAR, fb,
			      tb, NULL);
	g_assert_cmpmem(fa, sizeof fa, fb, sizeof fb);
	g_assert_cmpmem(ta, sizeof ta, tb, sizeof tb);
	g_assert_cmpfloat(umb_v3_norm(fa), >, 0.0);
	umb_albedo_force_free(a);
	umb_albedo_force_free(b);
	umb_albedo_free(m);
	umb_table_free(t);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/albedo/patches/single-cells", test_single_cells);
	g_test_add_func("/albedo/patches/orbit-hst", test_orbit_hst);
	g_test_add_func("/albedo/patches/orbit-tumbling", test_orbit_tumbling);
	g_test_add_func("/albedo/patches/orbit-heights", test_orbit_heights);
	g_test_add_func("/albedo/patches/deterministic", test_deterministic);
	return g_test_run();
}
