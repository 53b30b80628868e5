/* SRP element law (HPS Eq. 1) against closed-form answers. */
#include <math.h>

#include "umbra/srp.h"
#include "umbra/vecmath.h"
#include "testutil.h"

/* Flat plate, c_s = 0.3, c_d = 0.4 (issue 3): per unit pressure and area,
 *   F_n = (1 + c_s) cos^2 a + (2/3) c_d cos a,  F_t = (1 - c_s) sin a cos a.
 * Closed form of the same law, so only rounding separates them: 1e-9 rel. */
static void test_flat_plate(void)
{
	const double cs = 0.3, cd = 0.4, area = 2.5;
	const double n[3] = { 0, 0, 1 }, t[3] = { 1, 0, 0 };
	const double deg[3] = { 0, 30, 60 };
	double worst = 0;
	for (int k = 0; k < 3; k++) {
		double a = deg[k] * M_PI / 180, f[3];
		double u[3] = { sin(a), 0, cos(a) };
		umb_srp_element(u, n, area, cs, cd, f);
		double fn = -umb_v3_dot(f, n) / area;  /* pushes into the plate */
		double ft = -umb_v3_dot(f, t) / area;  /* away from the Sun along the plate */
		double fn_ok = (1 + cs) * cos(a) * cos(a) + 2.0 / 3.0 * cd * cos(a);
		double ft_ok = (1 - cs) * sin(a) * cos(a);
		umb_assert_rel(fn, fn_ok, 1e-9, "F_n");
		if (k == 0)
			umb_assert_abs(ft, 0, 1e-15, "F_t at normal incidence");
		else
			umb_assert_rel(ft, ft_ok, 1e-9, "F_t");
		umb_assert_abs(f[1], 0, 1e-15, "out-of-plane force");
		worst = fmax(worst, fabs(fn - fn_ok) / fn_ok);
		if (k)
			worst = fmax(worst, fabs(ft - ft_ok) / ft_ok);
	}
	g_test_message("VALIDATION|SRP element (HPS Eq. 1)|flat plate closed form c_s=0.3 c_d=0.4|3|%.2g|1e-9|rel",
		       worst);
}

/* A face turned away from the Sun feels nothing; grazing incidence gives zero. */
static void test_back_facing(void)
{
	const double n[3] = { 0, 0, 1 }, u[3] = { 0.6, 0, -0.8 }, u2[3] = { 1, 0, 0 };
	double f[3] = { 1, 1, 1 };
	g_assert_cmpfloat(umb_srp_element(u, n, 1.0, 0.2, 0.2, f), <, 0);
	for (int i = 0; i < 3; i++)
		g_assert_cmpfloat(f[i], ==, 0);
	umb_srp_element(u2, n, 1.0, 0.2, 0.2, f);
	for (int i = 0; i < 3; i++)
		g_assert_cmpfloat(f[i], ==, 0);
}

/* Cube of edge a lit along the body diagonal, summing the law over the three
 * lit faces: |F| = p a^2 [sqrt(3)(1 - c_s) + 2 c_s/sqrt(3) + 2 c_d/3] along -u
 * (issue 3).  Face-on: p a^2 (1 + c_s + 2 c_d/3).  1e-9 rel: rounding only. */
static void test_cube_sum(void)
{
	const double cs = 0.3, cd = 0.4, a = 1.7;
	const double normals[6][3] = { { 1, 0, 0 }, { -1, 0, 0 }, { 0, 1, 0 },
				       { 0, -1, 0 }, { 0, 0, 1 }, { 0, 0, -1 } };
	const double dirs[2][3] = { { 1, 1, 1 }, { 0, 0, 1 } };
	const double ok[2] = { sqrt(3.0) * (1 - cs) + 2 * cs / sqrt(3.0) + 2 * cd / 3, 1 + cs + 2 * cd / 3 };
	double worst = 0;
	for (int d = 0; d < 2; d++) {
		double u[3], sum[3] = { 0, 0, 0 };
		umb_v3_normalize(u, dirs[d]);
		for (int k = 0; k < 6; k++) {
			double f[3];
			umb_srp_element(u, normals[k], a * a, cs, cd, f);
			umb_v3_add(sum, sum, f);
		}
		double along = -umb_v3_dot(sum, u) / (a * a);
		double cr[3];
		umb_v3_cross(cr, sum, u);
		umb_assert_rel(along, ok[d], 1e-9, "cube force along -u");
		umb_assert_abs(umb_v3_norm(cr), 0, 1e-12, "cube force off the Sun line");
		worst = fmax(worst, fabs(along - ok[d]) / ok[d]);
	}
	g_test_message("VALIDATION|SRP element (HPS Eq. 1)|cube face-on and diagonal closed form|2|%.2g|1e-9|rel",
		       worst);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/srp/element/flat-plate", test_flat_plate);
	g_test_add_func("/srp/element/back-facing", test_back_facing);
	g_test_add_func("/srp/element/cube-sum", test_cube_sum);
	return g_test_run();
}
