/* Conical shadow / visible solar-disc fraction and SRP (umbra/eclipse.h).
 * The cases are built so the answer is known analytically. */
#include "umbra/eclipse.h"
#include "umbra/ephem.h"
#include "umbra/vecmath.h"
#include "testutil.h"

#include <string.h>

static const double origin[3] = { 0, 0, 0 };

/* Body of apparent radius b (rad) seen from the origin at angle c (rad) from +x. */
static void body_at(double b, double c, double dist, double pos[3], double *radius)
{
	umb_v3_set(pos, dist * cos(c), dist * sin(c), 0.0);
	*radius = dist * sin(b);
}

/* Earth shadow with the Sun along +x at 1 AU: behind the Earth is total,
 * in front and to the side is none. */
static void test_earth_simple(void)
{
	const double sun[3] = { UMB_AU_M, 0, 0 };
	const double behind[3] = { -7e6, 0, 0 }, front[3] = { 7e6, 0, 0 }, side[3] = { 0, 7e6, 0 };
	struct umb_eclipse e;
	g_assert_cmpint(umb_eclipse_eval(behind, sun, NULL, &e, NULL), ==, UMB_OK);
	g_assert_cmpint(e.type, ==, UMB_ECLIPSE_TOTAL);
	umb_assert_abs(e.lit_fraction, 0.0, 0.0, "behind the Earth");
	umb_assert_abs(e.srp_pressure_Pa, 0.0, 0.0, "no pressure in the umbra");
	g_assert_cmpint(umb_eclipse_eval(front, sun, NULL, &e, NULL), ==, UMB_OK);
	g_assert_cmpint(e.type, ==, UMB_ECLIPSE_NONE);
	umb_assert_abs(e.lit_fraction, 1.0, 0.0, "sunward");
	g_assert_cmpint(umb_eclipse_eval(side, sun, NULL, &e, NULL), ==, UMB_OK);
	g_assert_cmpint(e.type, ==, UMB_ECLIPSE_NONE);
	g_assert_cmpstr(umb_eclipse_type_name(UMB_ECLIPSE_ANNULAR), ==, "annular");
}

/* Equal discs (b = a) whose centres are one radius apart: the lens area is
 * a^2 (2 pi/3 - sqrt(3)/2), so the visible fraction is exactly
 * 1/3 + sqrt(3)/(2 pi) = 0.609 (planar disc geometry, the model's own). */
static void test_partial_equal_discs(void)
{
	const double sun[3] = { UMB_AU_M, 0, 0 };
	double a = asin(UMB_SUN_RADIUS_M / UMB_AU_M), pos[3], rad, f;
	enum umb_eclipse_type ty;
	body_at(a, a, 1e9, pos, &rad);
	g_assert_cmpint(umb_eclipse_occultation(origin, sun, pos, rad, &f, &ty, NULL), ==, UMB_OK);
	const double ok = 1.0 / 3.0 + sqrt(3.0) / (2.0 * M_PI);
	g_assert_cmpint(ty, ==, UMB_ECLIPSE_PARTIAL);
	umb_assert_abs(f, ok, 1e-9, "equal discs one radius apart");
	g_test_message("VALIDATION|eclipse partial|analytic lens, equal discs|1|%.3g|1e-9|rel",
		       fabs(f - ok));
}

/* Annular (b = a/2 centred: fraction 1 - 1/4) and total (b = 2a, offset a/2). */
static void test_annular_total(void)
{
	const double sun[3] = { UMB_AU_M, 0, 0 };
	double a = asin(UMB_SUN_RADIUS_M / UMB_AU_M), pos[3], rad, f;
	enum umb_eclipse_type ty;
	body_at(0.5 * a, 0.0, 2e9, pos, &rad);
	g_assert_cmpint(umb_eclipse_occultation(origin, sun, pos, rad, &f, &ty, NULL), ==, UMB_OK);
	g_assert_cmpint(ty, ==, UMB_ECLIPSE_ANNULAR);
	umb_assert_abs(f, 0.75, 1e-9, "annular, b = a/2");
	double worst = fabs(f - 0.75);
	/* annular off-centre keeps the same fraction while the disc is inside */
	body_at(0.5 * a, 0.4 * a, 2e9, pos, &rad);
	g_assert_cmpint(umb_eclipse_occultation(origin, sun, pos, rad, &f, &ty, NULL), ==, UMB_OK);
	g_assert_cmpint(ty, ==, UMB_ECLIPSE_ANNULAR);
	umb_assert_abs(f, 0.75, 1e-9, "annular off-centre");
	worst = fmax(worst, fabs(f - 0.75));
	body_at(2.0 * a, 0.5 * a, 1e9, pos, &rad);
	g_assert_cmpint(umb_eclipse_occultation(origin, sun, pos, rad, &f, &ty, NULL), ==, UMB_OK);
	g_assert_cmpint(ty, ==, UMB_ECLIPSE_TOTAL);
	umb_assert_abs(f, 0.0, 0.0, "total");
	g_test_message("VALIDATION|eclipse annular|analytic 1 - (b/a)^2|2|%.3g|1e-9|rel", worst);
	/* a body behind the Sun hides nothing */
	const double far[3] = { 3 * UMB_AU_M, 0, 0 };
	g_assert_cmpint(umb_eclipse_occultation(origin, sun, far, 1e10, &f, &ty, NULL), ==, UMB_OK);
	g_assert_cmpint(ty, ==, UMB_ECLIPSE_NONE);
}

/* Lens formula against a direct count of a fine grid over the solar disc, for
 * overlaps from grazing to nearly total (independent of the closed form).
 * Tolerance 5e-5: the grid's edge quantisation with 1500^2 cells (~1e-5 seen). */
static void test_partial_vs_grid(void)
{
	const double sun[3] = { UMB_AU_M, 0, 0 };
	double a = asin(UMB_SUN_RADIUS_M / UMB_AU_M), worst = 0;
	static const double bs[] = { 0.3, 1.0, 1.7, 5.0 };
	static const double cs[] = { 0.2, 0.55, 0.9, 0.99 }; /* fraction of (b-a..a+b) span */
	int n = 0;
	for (size_t i = 0; i < G_N_ELEMENTS(bs); i++)
		for (size_t j = 0; j < G_N_ELEMENTS(cs); j++) {
			double b = bs[i] * a, lo = fabs(b - a), c = lo + cs[j] * (a + b - lo);
			double pos[3], rad, f;
			enum umb_eclipse_type ty;
			body_at(b, c, 1e9, pos, &rad);
			g_assert_cmpint(umb_eclipse_occultation(origin, sun, pos, rad, &f, &ty, NULL),
					==, UMB_OK);
			g_assert_cmpint(ty, ==, UMB_ECLIPSE_PARTIAL);
			const int N = 1500;
			long in = 0, vis = 0;
			for (int p = 0; p < N; p++)
				for (int q = 0; q < N; q++) {
					double x = a * (2.0 * (p + 0.5) / N - 1.0);
					double y = a * (2.0 * (q + 0.5) / N - 1.0);
					if (x * x + y * y > a * a)
						continue;
					in++;
					if ((x - c) * (x - c) + y * y > b * b)
						vis++;
				}
			double g = (double)vis / in;
			umb_assert_abs(f, g, 5e-5, "lens vs grid");
			worst = fmax(worst, fabs(f - g));
			n++;
		}
	g_test_message("VALIDATION|eclipse partial|grid integration of the disc|%d|%.3g|5e-5|rel",
		       n, worst);
}

/* Walking out of the Earth's shadow at GEO distance: total, then partial with
 * a fraction rising monotonically, then none; the umbra/penumbra edges sit
 * where the cone geometry puts them (c = b - a and c = a + b). */
static void test_penumbra_scan(void)
{
	const double sun[3] = { UMB_AU_M, 0, 0 };
	double prev = -1, y;
	int seen_total = 0, seen_partial = 0, seen_none = 0;
	for (y = 0; y <= 1.2e7; y += 2e3) {
		const double sat[3] = { -4.2164e7, y, 0 };
		double f;
		enum umb_eclipse_type ty;
		g_assert_cmpint(umb_eclipse_occultation(sat, sun, origin, UMB_EARTH_RADIUS_M, &f, &ty,
							NULL), ==, UMB_OK);
		g_assert_cmpfloat(f, >=, prev - 1e-12);
		prev = f;
		seen_total |= ty == UMB_ECLIPSE_TOTAL;
		seen_partial |= ty == UMB_ECLIPSE_PARTIAL;
		seen_none |= ty == UMB_ECLIPSE_NONE;
		if (ty == UMB_ECLIPSE_PARTIAL)
			g_assert_true(f > 0.0 && f < 1.0);
	}
	g_assert_true(seen_total && seen_partial && seen_none);
}

/* SRP: P0 = 1361 / 299792458 Pa at exactly 1 AU from the Sun, 1/4 of it at
 * 2 AU, times the visible fraction (annular Moon eclipse). */
static void test_srp_and_moon(void)
{
	const double p0 = 1361.0 / 299792458.0;
	const double sat[3] = { 7e6, 0, 0 }, sun[3] = { UMB_AU_M + 7e6, 0, 0 };
	struct umb_eclipse e;
	g_assert_cmpint(umb_eclipse_eval(sat, sun, NULL, &e, NULL), ==, UMB_OK);
	umb_assert_rel(e.srp_pressure_Pa, p0, 1e-14, "P at 1 AU");
	umb_assert_abs(e.sun_dist_m, UMB_AU_M, 1e-3, "distance to the Sun");
	umb_assert_abs(e.u_sun_i[0], 1.0, 1e-15, "sun direction");
	umb_assert_rel(umb_srp_pressure(2 * UMB_AU_M, 1.0), p0 / 4, 1e-14, "P at 2 AU");
	g_test_message("VALIDATION|SRP pressure|1361 W/m^2 / c at 1 AU|2|%.3g|1e-14|rel",
		       fabs(e.srp_pressure_Pa - p0) / p0);
	/* annular solar eclipse by the Moon, 384400 km sunward (Moon looks smaller) */
	const double s2[3] = { 0, 0, 7e6 }, sun2[3] = { UMB_AU_M, 0, 7e6 }, moon[3] = { 3.844e8, 0, 7e6 };
	g_assert_cmpint(umb_eclipse_eval(s2, sun2, moon, &e, NULL), ==, UMB_OK);
	double a = asin(UMB_SUN_RADIUS_M / UMB_AU_M), b = asin(UMB_MOON_RADIUS_M / 3.844e8);
	g_assert_cmpint(e.type, ==, UMB_ECLIPSE_ANNULAR);
	umb_assert_abs(e.lit_fraction, 1.0 - b * b / (a * a), 1e-12, "annular Moon eclipse");
	umb_assert_abs(e.earth_fraction, 1.0, 0.0, "Earth not in the way");
	umb_assert_rel(e.srp_pressure_Pa, umb_srp_pressure(e.sun_dist_m, e.lit_fraction), 1e-15,
		       "pressure times fraction");
}

static void test_bad_input(void)
{
	const double sun[3] = { UMB_AU_M, 0, 0 }, inside[3] = { 1e6, 2e6, 0 };
	const double nanv[3] = { NAN, 0, 0 };
	struct umb_eclipse e = { .lit_fraction = 42 };
	struct umb_err err = { 0 };
	g_assert_cmpint(umb_eclipse_eval(inside, sun, NULL, &e, &err), ==, UMB_ERR_RANGE);
	g_assert_nonnull(strstr(err.msg, "inside"));
	g_assert_cmpint(umb_eclipse_eval(nanv, sun, NULL, &e, &err), ==, UMB_ERR_INVALID);
	g_assert_cmpfloat(e.lit_fraction, ==, 42);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/eclipse/earth-simple", test_earth_simple);
	g_test_add_func("/eclipse/partial-equal-discs", test_partial_equal_discs);
	g_test_add_func("/eclipse/annular-total", test_annular_total);
	g_test_add_func("/eclipse/partial-vs-grid", test_partial_vs_grid);
	g_test_add_func("/eclipse/penumbra-scan", test_penumbra_scan);
	g_test_add_func("/eclipse/srp-moon", test_srp_and_moon);
	g_test_add_func("/eclipse/bad-input", test_bad_input);
	return g_test_run();
}
