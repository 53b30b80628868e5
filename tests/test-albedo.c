/* Earth albedo sources (lib/rt/albedo.c) against known answers:
 *  - a uniform Lambertian Earth lit at the sub-satellite point: the
 *    irradiance on a nadir-facing plate and the summed irradiance against
 *    the exact 1-D integral over the visible cap (independent quadrature);
 *  - far away, the full-phase Lambert sphere: E = (2/3) rho phi (R/r)^2
 *    (geometric albedo 2/3 of the Bond albedo);
 *  - night side: no source; the CERES grid's global mean; bad files. */
#include <glib.h>
#include <glib/gstdio.h>
#include <math.h>
#include <stdio.h>

#include "testutil.h"
#include "umbra/albedo.h"
#include "umbra/vecmath.h"

#define PHI 1361.0
#define RHO 0.3

/* Exact irradiance of a uniform Lambertian sphere (reflectivity RHO, Sun at
 * the sub-satellite point) at distance r from its centre: on a plate facing
 * the centre (nadir = 1) or summed over the cells (nadir = 0), Simpson's
 * rule in the central angle gamma over the cap gamma < acos(R/r). */
static double cap_integral(double r, int nadir)
{
	const double R = UMB_ALBEDO_R_EARTH_M, gmax = acos(R / r);
	const int n = 200000;
	double s = 0.0, h = gmax / n;
	for (int i = 0; i <= n; i++) {
		double g = i * h, d2 = R * R + r * r - 2.0 * R * r * cos(g), d = sqrt(d2);
		double cos_k = (r * cos(g) - R) / d, cos_p = (r - R * cos(g)) / d;
		double f = RHO * PHI / M_PI * cos(g) * cos_k * (nadir ? cos_p : 1.0) / d2 * 2.0 * M_PI *
			   R * R * sin(g);
		s += f * (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0));
	}
	return s * h / 3.0;
}

static void sat_at(double r, double lat_deg, double lon_deg, double r_e[3], double zen[3])
{
	double la = lat_deg * M_PI / 180, lo = lon_deg * M_PI / 180;
	umb_v3_set(zen, cos(la) * cos(lo), cos(la) * sin(lo), sin(la));
	umb_v3_scale(r_e, zen, r);
}

static void test_cap(void)
{
	struct umb_albedo_map *m = NULL;
	struct umb_err err = { 0 };
	const double R = UMB_ALBEDO_R_EARTH_M;
	const double alt[] = { 400e3, 700e3, 2000e3 };
	double worst = 0.0;
	g_assert_cmpint(umb_albedo_uniform(180, 360, RHO, &m, &err), ==, UMB_OK);
	for (size_t k = 0; k < G_N_ELEMENTS(alt); k++) {
		double r = R + alt[k], r_e[3], zen[3], tot, nad;
		/* off the grid's symmetry: the cells do not line up with the cap */
		sat_at(r, 23.37, -41.41, r_e, zen);
		size_t n = umb_albedo_sources(m, r_e, zen, PHI, NULL, NULL, &tot, &nad);
		double ref_n = cap_integral(r, 1), ref_t = cap_integral(r, 0);
		g_test_message("altitude %.0f km: %zu sources, nadir %.4f W/m^2 (exact %.4f, %.2e), "
			       "sum %.4f (exact %.4f, %.2e)", alt[k] / 1e3, n, nad, ref_n,
			       nad / ref_n - 1, tot, ref_t, tot / ref_t - 1);
		/* 1-degree cells counted by their centre: the cap edge is where the
		 * integrand vanishes, the rest is the midpoint rule on the sphere,
		 * second order in the cell size (measured 1.5e-5) */
		umb_assert_rel(nad, ref_n, 1e-4, "nadir irradiance against the cap integral");
		umb_assert_rel(tot, ref_t, 1e-4, "summed irradiance against the cap integral");
		worst = fmax(worst, fmax(fabs(nad / ref_n - 1), fabs(tot / ref_t - 1)));
	}
	g_test_message("VALIDATION|albedo|uniform Lambertian Earth, Sun at the sub-satellite point, "
		       "1-deg grid vs exact cap integral|%zu|%.2g|1e-4|rel", 2 * G_N_ELEMENTS(alt), worst);
	umb_albedo_free(m);
}

static void test_far_field(void)
{
	struct umb_albedo_map *m = NULL;
	struct umb_err err = { 0 };
	const double R = UMB_ALBEDO_R_EARTH_M, r = 200.0 * R;
	double r_e[3], zen[3], nad;
	g_assert_cmpint(umb_albedo_uniform(360, 720, RHO, &m, &err), ==, UMB_OK);
	sat_at(r, -12.3, 101.7, r_e, zen);
	umb_albedo_sources(m, r_e, zen, PHI, NULL, NULL, NULL, &nad);
	double lambert = 2.0 / 3.0 * RHO * PHI * (R / r) * (R / r);
	double ref = cap_integral(r, 1);
	g_test_message("r = 200 R: nadir %.6e W/m^2, cap integral %.6e, (2/3) rho phi (R/r)^2 %.6e",
		       nad, ref, lambert);
	/* the cap integral tends to the Lambert-sphere law as R/r -> 0, with a
	 * finite-distance correction of order R/r = 5e-3: tolerance 2 R/r */
	umb_assert_rel(ref, lambert, 1e-2, "cap integral vs Lambert sphere");
	umb_assert_rel(nad, lambert, 1e-2, "grid vs Lambert sphere at full phase");
	umb_assert_rel(nad, ref, 1e-4, "grid vs cap integral at r = 200 R");
	g_test_message("VALIDATION|albedo|full-phase Lambert sphere (2/3) rho phi (R/r)^2 at r = 200 R|1|%.2g|1e-2|rel",
		       fabs(nad / lambert - 1));
	umb_albedo_free(m);
}

typedef struct {
	size_t n;
	double e;
	double away;
} src_acc;

static void acc(void *ctx, const double u_e[3], double e_W_m2)
{
	src_acc *a = ctx;
	a->n++;
	a->e += e_W_m2;
	a->away = fmax(a->away, fabs(umb_v3_norm(u_e) - 1.0));
}

static void test_night_and_callback(void)
{
	struct umb_albedo_map *m = NULL;
	struct umb_err err = { 0 };
	double r_e[3], zen[3], anti[3], tot;
	src_acc a = { 0 };
	g_assert_cmpint(umb_albedo_uniform(90, 180, RHO, &m, &err), ==, UMB_OK);
	sat_at(UMB_ALBEDO_R_EARTH_M + 700e3, 5, 5, r_e, zen);
	umb_v3_scale(anti, zen, -1.0);
	g_assert_cmpuint(umb_albedo_sources(m, r_e, anti, PHI, acc, &a, &tot, NULL), ==, 0);
	g_assert_cmpfloat(tot, ==, 0.0);
	size_t n = umb_albedo_sources(m, r_e, zen, PHI, acc, &a, &tot, NULL);
	g_assert_cmpuint(n, ==, a.n);
	g_assert_cmpuint(n, >, 10);
	umb_assert_rel(a.e, tot, 1e-12, "callback irradiances sum to the total");
	g_assert_cmpfloat(a.away, <, 1e-12);
	/* inside the Earth: nothing */
	umb_v3_scale(r_e, zen, 0.5 * UMB_ALBEDO_R_EARTH_M);
	g_assert_cmpuint(umb_albedo_sources(m, r_e, zen, PHI, NULL, NULL, &tot, NULL), ==, 0);
	umb_albedo_free(m);
}

static void test_ceres(void)
{
	struct umb_albedo_map *m = NULL;
	struct umb_err err = { 0 };
	char *path = umb_test_src_path("data/albedo/Earth_ALB_2018_CERES_All_5x5.csv");
	g_assert_cmpint(umb_albedo_load(path, &m, &err), ==, UMB_OK);
	g_assert_cmpuint(m->n_lat, ==, 36);
	g_assert_cmpuint(m->n_lon, ==, 72);
	g_test_message("CERES 2018 all-sky 5x5: global mean albedo %.4f", m->global_mean);
	/* CERES EBAF global mean all-sky albedo is ~0.29 */
	g_assert_cmpfloat(m->global_mean, >, 0.26);
	g_assert_cmpfloat(m->global_mean, <, 0.33);
	umb_albedo_free(m);
	g_free(path);
}

static void expect_error(const char *text, const char *what)
{
	char *dir = g_dir_make_tmp("umbra-albedo-XXXXXX", NULL);
	char *path = g_build_filename(dir, "bad.csv", NULL);
	struct umb_albedo_map *m = (struct umb_albedo_map *)0x1;
	struct umb_err err = { 0 };
	g_assert_true(g_file_set_contents(path, text, -1, NULL));
	g_assert_cmpint(umb_albedo_load(path, &m, &err), !=, UMB_OK);
	g_assert_true(m == (struct umb_albedo_map *)0x1);
	g_assert_nonnull(strstr(err.msg, "bad.csv"));
	g_assert_nonnull(strstr(err.msg, what));
	g_test_message("%s", err.msg);
	g_unlink(path);
	g_rmdir(dir);
	g_free(path);
	g_free(dir);
}

static void test_bad(void)
{
	struct umb_albedo_map *m = NULL;
	struct umb_err err = { 0 };
	g_assert_cmpint(umb_albedo_load("/nonexistent/alb.csv", &m, &err), ==, UMB_ERR_IO);
	g_assert_null(m);
	expect_error("0.1,0.2\n0.3,x\n", ":2: column 2");
	expect_error("0.1,0.2\n0.3,0.4,0.5\n", ":2: 3 values, the first row has 2");
	expect_error("0.1,0.2\n0.3,2.5\n", ":2: column 2");
	expect_error("0.1,0.2\n", "at least 2 x 2");
	expect_error("0.1;0.2\n0.3;0.4\n", ":1: column 1: unexpected ';'");
	g_assert_cmpint(umb_albedo_uniform(0, 4, 0.3, &m, &err), ==, UMB_ERR_INVALID);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/albedo/cap-integral", test_cap);
	g_test_add_func("/albedo/lambert-sphere", test_far_field);
	g_test_add_func("/albedo/night-and-callback", test_night_and_callback);
	g_test_add_func("/albedo/ceres", test_ceres);
	g_test_add_func("/albedo/bad-input", test_bad);
	return g_test_run();
}
