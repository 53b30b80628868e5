/* The flat pass of the per-cell albedo sum (lib/rt/albedo_flat.c,
 * umb_albedo_irradiance_flat) against the per-cell quadtree walk
 * (umb_albedo_irradiance with per_cell = 1): the same sources, to the bit
 * (sorted, compared with ==), and the same sums to rounding, on three grids
 * (10, 5 and 1 x 1.25 degrees, a non-uniform field), from 300 km to GEO,
 * sub-satellite points on the equator, across the date line, near and on
 * the poles, the Sun at full, quarter and night phase, reflection and
 * emission.  And the force of the fused pass (the flat pass straight into
 * the bins of the table's cells, umb_albedo_force_eval with a tolerance
 * and bilinear lookups) against the full cell sum in the same cases: the
 * bound holds. */
#include <glib.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "umbra/albedo.h"
#include "umbra/albedo_force.h"
#include "umbra/table.h"
#include "umbra/vecmath.h"

#define MAXS 60000

struct srcs {
	size_t n;
	double v[MAXS][4];
};

static void collect(void *ctx, const double u_e[3], double e_W_m2)
{
	struct srcs *s = ctx;
	g_assert_cmpuint(s->n, <, MAXS);
	double *v = s->v[s->n++];
	v[0] = u_e[0];
	v[1] = u_e[1];
	v[2] = u_e[2];
	v[3] = e_W_m2;
}

static int cmp4(const void *a, const void *b)
{
	const double *x = a, *y = b;
	for (int q = 0; q < 4; q++)
		if (x[q] != y[q])
			return x[q] < y[q] ? -1 : 1;
	return 0;
}

static struct srcs sa, sb;

static size_t compare(const struct umb_albedo_map *m, const double r_e[3], const double sun[3],
		      int emit)
{
	struct umb_albedo_opts per_cell = { .per_cell = 1, .emit = emit };
	struct umb_albedo_result ra, rb;
	sa.n = sb.n = 0;
	umb_albedo_irradiance(m, r_e, sun, 1361.0, &per_cell, collect, &sa, &ra);
	umb_albedo_irradiance_flat(m, r_e, sun, 1361.0, &per_cell, collect, &sb, &rb);
	g_assert_cmpuint(sa.n, ==, sb.n);
	g_assert_cmpuint(ra.n_sources, ==, rb.n_sources);
	qsort(sa.v, sa.n, sizeof sa.v[0], cmp4);
	qsort(sb.v, sb.n, sizeof sb.v[0], cmp4);
	for (size_t k = 0; k < sa.n; k++)
		for (int q = 0; q < 4; q++)
			g_assert_cmpfloat(sa.v[k][q], ==, sb.v[k][q]);
	double tol = 1e-12 * fmax(ra.e_total_W_m2, 1e-300);
	g_assert_cmpfloat(fabs(ra.e_total_W_m2 - rb.e_total_W_m2), <=, tol);
	g_assert_cmpfloat(fabs(ra.e_nadir_W_m2 - rb.e_nadir_W_m2), <=, tol);
	for (int q = 0; q < 3; q++)
		g_assert_cmpfloat(fabs(ra.s_e[q] - rb.s_e[q]), <=, tol);
	return sa.n;
}

static struct umb_table *kepler;
static struct umb_albedo_force *f_full, *f_bins;
static double worst_rel, worst_bound_rel;
static size_t n_force;

static void compare_force(const struct umb_albedo_map *m, const double r_e[3], const double sun[3],
			  int emit)
{
	struct umb_albedo_opts per_cell = { .per_cell = 1, .emit = emit }, fast = { .emit = emit };
	struct umb_albedo_force_report rf, rb;
	double dcm[3][3] = { { 0.36, 0.48, -0.8 }, { -0.8, 0.6, 0.0 }, { 0.48, 0.64, 0.6 } };
	double ff[3], fb[3], tf[3], tb[3], d[3];
	g_assert_cmpint(umb_albedo_force_eval(f_full, m, r_e, sun, 1361.0, (const double (*)[3])dcm,
					      &per_cell, UMB_INTERP_BILINEAR, ff, tf, &rf), ==, UMB_OK);
	g_assert_cmpint(umb_albedo_force_eval(f_bins, m, r_e, sun, 1361.0, (const double (*)[3])dcm,
					      &fast, UMB_INTERP_BILINEAR, fb, tb, &rb), ==, UMB_OK);
	n_force++;
	g_assert_cmpuint(rf.n_sources, ==, rb.n_sources);
	g_assert_cmpfloat(fabs(rf.e_total_W_m2 - rb.e_total_W_m2), <=, 1e-12 * rf.e_total_W_m2);
	umb_v3_sub(d, fb, ff);
	double fn = umb_v3_norm(ff), e = umb_v3_norm(d);
	g_assert_cmpfloat(e, <=, rb.bound_N);
	if (fn > 0.0) {
		worst_rel = fmax(worst_rel, e / fn);
		worst_bound_rel = fmax(worst_bound_rel, rb.bound_N / fn);
	} else {
		g_assert_cmpfloat(umb_v3_norm(fb), ==, 0.0);
	}
}

static void test_flat_equals_walk(void)
{
	static const size_t grids[4][2] = { { 4, 6 }, { 18, 36 }, { 36, 72 }, { 180, 288 } };
	static const double alt_m[] = { 300e3, 700e3, 2000e3, 35786e3 };
	/* sub-satellite latitude, longitude (deg): equator, date line, near
	 * the pole, on the pole, mid-latitude */
	static const double sub[][2] = { { 0, 10 }, { 3, 179.9 }, { -20, -180 }, { 88.7, 40 },
					 { 90, 0 }, { -90, 0 }, { 51.6, -73 } };
	/* Sun from the sub-satellite point: phase 0, 60, 90, 120 deg, night */
	static const double phase[] = { 0, 60, 90, 120, 180 };
	struct umb_err err = { 0 };
	size_t n_cases = 0, n_src = 0;
	char *path = umb_test_src_path("tables/kepler-srp-10deg.utab");
	g_assert_cmpint(umb_table_open(path, 0, &kepler, &err), ==, UMB_OK);
	g_assert_cmpint(umb_albedo_force_new(kepler, 0.0, &f_full, &err), ==, UMB_OK);
	g_assert_cmpint(umb_albedo_force_new(kepler, 1e-9, &f_bins, &err), ==, UMB_OK);
	for (int g = 0; g < 4; g++) {
		size_t nl = grids[g][0], no = grids[g][1];
		double *v = g_new(double, nl * no);
		for (size_t i = 0; i < nl; i++)
			for (size_t j = 0; j < no; j++)
				v[i * no + j] = 0.4 + 0.25 * sin(0.11 * i * 180.0 / nl) * cos(0.07 * j) +
						0.1 * cos(0.031 * i * j);
		v[3] = 0.0; /* a cell that reflects nothing */
		struct umb_albedo_map *m = NULL;
		g_assert_cmpint(umb_albedo_from_values(nl, no, v, &m, &err), ==, UMB_OK);
		for (size_t a = 0; a < G_N_ELEMENTS(alt_m); a++)
			for (size_t p = 0; p < G_N_ELEMENTS(sub); p++)
				for (size_t f = 0; f < G_N_ELEMENTS(phase); f++) {
					double la = sub[p][0] * M_PI / 180, lo = sub[p][1] * M_PI / 180;
					double z[3] = { cos(la) * cos(lo), cos(la) * sin(lo), sin(la) }, r_e[3];
					double east[3] = { -sin(lo), cos(lo), 0.0 }, sun[3];
					double ph = phase[f] * M_PI / 180;
					umb_v3_scale(r_e, z, UMB_ALBEDO_R_EARTH_M + alt_m[a]);
					for (int q = 0; q < 3; q++)
						sun[q] = cos(ph) * z[q] + sin(ph) * east[q];
					n_src += compare(m, r_e, sun, 0);
					compare_force(m, r_e, sun, 0);
					n_cases++;
					if (f == 0) {
						n_src += compare(m, r_e, sun, 1); /* emission */
						compare_force(m, r_e, sun, 1);
					}
				}
		umb_albedo_free(m);
		g_free(v);
	}
	g_test_message("flat pass = per-cell walk, source for source, in %zu cases (%zu sources); "
		       "force of the fused pass: worst |F - F_full| %.2g of |F|, worst bound %.2g of |F|",
		       n_cases, n_src, worst_rel, worst_bound_rel);
	g_test_message("VALIDATION|albedo per-cell sum, flat pass|per-cell quadtree walk, source for source (==), 4 grids, 300 km..GEO, poles, date line, phases 0..180 deg, reflection and emission|%zu|0|0|W/m^2",
		       n_src);
	g_test_message("VALIDATION|albedo force, fused flat pass and exact bins|full cell sum (one bilinear lookup per source), same cases, Kepler table, error relative to the force|%zu|%.2g|bound_N at every case|rel",
		       n_force, worst_rel);
	umb_albedo_force_free(f_full);
	umb_albedo_force_free(f_bins);
	umb_table_free(kepler);
	g_free(path);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/albedo-flat/equals-per-cell-walk", test_flat_equals_walk);
	return g_test_run();
}
