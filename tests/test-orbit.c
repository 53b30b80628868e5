/* Two-body orbits: elements <-> state, Kepler's equation, propagation (umbra/orbit.h). */
#include "umbra/orbit.h"
#include "umbra/vecmath.h"
#include "testutil.h"

#define MU_VALLADO 3.986004418e14 /* Vallado's 398600.4418 km^3/s^2 */
#define D2R (M_PI / 180.0)

/* Vallado (4th ed.) Example 2-1: M = 235.4 deg, e = 0.4 -> E = 220.512074767522
 * deg (printed to 1e-12 deg; we allow 1e-10 deg). Then the residual of Kepler's
 * equation on a grid up to e = 0.999 (a solver property: 1e-14 rad). */
static void test_kepler_equation(void)
{
	double E;
	g_assert_cmpint(umb_kepler_solve(235.4 * D2R, 0.4, &E, NULL), ==, UMB_OK);
	E = fmod(E, 2 * M_PI);
	if (E < 0) E += 2 * M_PI;
	umb_assert_abs(E / D2R, 220.512074767522, 1e-10, "E of Vallado Ex. 2-1");
	g_test_message("VALIDATION|orbit Kepler equation|Vallado Ex. 2-1|1|%.3g|1e-10|deg",
		       fabs(E / D2R - 220.512074767522));
	static const double es[] = { 0, 1e-9, 0.1, 0.5, 0.9, 0.99, 0.999 };
	for (size_t k = 0; k < G_N_ELEMENTS(es); k++)
		for (double m = -20.0; m <= 20.0; m += 0.0137) {
			g_assert_cmpint(umb_kepler_solve(m, es[k], &E, NULL), ==, UMB_OK);
			umb_assert_abs(E - es[k] * sin(E), m, 1e-13 * (1 + fabs(m)), "Kepler residual");
		}
	struct umb_err e = { 0 };
	double keep = 7;
	g_assert_cmpint(umb_kepler_solve(1.0, 1.0, &keep, &e), ==, UMB_ERR_RANGE);
	g_assert_cmpint(umb_kepler_solve(NAN, 0.1, &keep, &e), ==, UMB_ERR_INVALID);
	g_assert_cmpfloat(keep, ==, 7);
}

/* Vallado (4th ed.) Example 2-5 (RV2COE): r = (6524.834, 6862.875, 6448.296) km,
 * v = (4.901327, 5.533756, -1.976341) km/s -> p = 11067.790 km, a = 36127.343 km,
 * e = 0.832853, i = 87.870 deg, RAAN = 227.898 deg, argp = 53.38 deg,
 * nu = 92.335 deg.  Tolerances: the book's intermediate rounding (canonical
 * units, ~7 digits) shows as 9e-4 deg in i and 5-8 m in a and p against a
 * plain double-precision evaluation of the same formulas (checked by hand:
 * acos(h_z/|h|) = 87.86913 deg, 1/(2/r - v^2/mu) = 36127.3376 km), so i
 * 1.5e-3 deg, a and p 0.015 km, the other angles half their last digit. */
static void test_rv2coe_vallado(void)
{
	const double r[3] = { 6524.834e3, 6862.875e3, 6448.296e3 };
	const double v[3] = { 4.901327e3, 5.533756e3, -1.976341e3 };
	struct umb_kep k;
	g_assert_cmpint(umb_orbit_rv_to_kep(MU_VALLADO, r, v, &k, NULL), ==, UMB_OK);
	umb_assert_abs(k.a_m / 1e3, 36127.343, 0.015, "a (km)");
	umb_assert_abs(k.a_m * (1 - k.e * k.e) / 1e3, 11067.790, 0.015, "p (km)");
	umb_assert_abs(k.e, 0.832853, 5e-7, "e");
	umb_assert_abs(k.i_rad / D2R, 87.870, 1.5e-3, "i");
	umb_assert_abs(k.raan_rad / D2R, 227.898, 5e-4, "raan");
	umb_assert_abs(k.argp_rad / D2R, 53.38, 5e-3, "argp");
	umb_assert_abs(k.nu_rad / D2R, 92.335, 5e-4, "nu");
	double worst = fmax(fabs(k.i_rad / D2R - 87.870), fabs(k.nu_rad / D2R - 92.335));
	worst = fmax(worst, fmax(fabs(k.raan_rad / D2R - 227.898), fabs(k.argp_rad / D2R - 53.38)));
	g_test_message("VALIDATION|orbit RV2COE angles|Vallado Ex. 2-5|4|%.3g|5e-3|deg", worst);
	g_test_message("VALIDATION|orbit RV2COE a|Vallado Ex. 2-5|1|%.3g|0.015|km",
		       fabs(k.a_m / 1e3 - 36127.343));
}

/* Vallado (4th ed.) Example 2-4 (KEPLER): r0 = (1131.340, -2282.343, 6672.423)
 * km, v0 = (-5.64305, 4.30333, 2.42879) km/s, 40 min later r = (-4219.7527,
 * 4363.0292, -3958.7666) km, v = (3.689866, -1.916735, -6.112511) km/s.
 * Tolerances: 1 m and 1 mm/s (the inputs have 7 and 6 significant digits). */
static void test_propagate_vallado(void)
{
	const double r0[3] = { 1131.340e3, -2282.343e3, 6672.423e3 };
	const double v0[3] = { -5.64305e3, 4.30333e3, 2.42879e3 };
	const double rx[3] = { -4219.7527e3, 4363.0292e3, -3958.7666e3 };
	const double vx[3] = { 3.689866e3, -1.916735e3, -6.112511e3 };
	double r[3], v[3], wr = 0, wv = 0;
	g_assert_cmpint(umb_orbit_propagate(MU_VALLADO, r0, v0, 2400.0, r, v, NULL), ==, UMB_OK);
	for (int j = 0; j < 3; j++) {
		umb_assert_abs(r[j], rx[j], 1.0, "r after 40 min (m)");
		umb_assert_abs(v[j], vx[j], 1e-3, "v after 40 min (m/s)");
		wr = fmax(wr, fabs(r[j] - rx[j]));
		wv = fmax(wv, fabs(v[j] - vx[j]));
	}
	g_test_message("VALIDATION|orbit Kepler propagation position|Vallado Ex. 2-4|3|%.3g|1|m",
		       wr);
	g_test_message("VALIDATION|orbit Kepler propagation velocity|Vallado Ex. 2-4|3|%.3g|1e-3|"
		       "m/s", wv);
}

/* Elements -> state -> elements, including the circular and equatorial
 * conventions, and propagation against the mean-anomaly advance. */
static void test_roundtrip_and_propagation(void)
{
	static const double es[] = { 0.0, 1e-6, 0.01, 0.3, 0.8, 0.97 };
	static const double is[] = { 0.0, 1e-3, 0.9, M_PI / 2, 2.5, M_PI };
	for (size_t a = 0; a < G_N_ELEMENTS(es); a++)
		for (size_t b = 0; b < G_N_ELEMENTS(is); b++) {
			int circ = es[a] == 0.0, equ = is[b] == 0.0 || is[b] == M_PI;
			struct umb_kep k = { 7.2e6 / (1 - es[a]), es[a], is[b],
					     equ ? 0.0 : 1.1, circ ? 0.0 : 4.0, 2.2 }, k2;
			double r[3], v[3], r2[3], v2[3];
			g_assert_cmpint(umb_orbit_kep_to_rv(UMB_GM_EARTH, &k, r, v, NULL), ==, UMB_OK);
			g_assert_cmpint(umb_orbit_rv_to_kep(UMB_GM_EARTH, r, v, &k2, NULL), ==, UMB_OK);
			umb_assert_rel(k2.a_m, k.a_m, 1e-12, "a round trip");
			umb_assert_abs(k2.e, k.e, 1e-12, "e round trip");
			umb_assert_abs(k2.i_rad, k.i_rad, 1e-9, "i round trip");
			/* angles: compare the state they rebuild (robust at the conventions) */
			g_assert_cmpint(umb_orbit_kep_to_rv(UMB_GM_EARTH, &k2, r2, v2, NULL), ==, UMB_OK);
			for (int j = 0; j < 3; j++) {
				umb_assert_abs(r2[j], r[j], 1e-5, "r via elements");
				umb_assert_abs(v2[j], v[j], 1e-8, "v via elements");
			}
			if (!circ && !equ) {
				umb_assert_abs(k2.raan_rad, k.raan_rad, 1e-9, "raan");
				umb_assert_abs(k2.argp_rad, k.argp_rad, 1e-6, "argp");
				umb_assert_abs(k2.nu_rad, k.nu_rad, 1e-6, "nu");
			}
			/* propagate 3.3 periods: same as advancing the mean anomaly */
			double n = sqrt(UMB_GM_EARTH / pow(k.a_m, 3)), dt = 3.3 * 2 * M_PI / n;
			double E0 = umb_orbit_true_to_ecc(k.nu_rad, k.e), E1;
			double M1 = E0 - k.e * sin(E0) + n * dt;
			g_assert_cmpint(umb_kepler_solve(M1, k.e, &E1, NULL), ==, UMB_OK);
			struct umb_kep k3 = k;
			k3.nu_rad = umb_orbit_ecc_to_true(E1, k.e);
			double r3[3], v3[3], rp[3], vp[3];
			g_assert_cmpint(umb_orbit_kep_to_rv(UMB_GM_EARTH, &k3, r3, v3, NULL), ==, UMB_OK);
			g_assert_cmpint(umb_orbit_propagate(UMB_GM_EARTH, r, v, dt, rp, vp, NULL), ==,
					UMB_OK);
			for (int j = 0; j < 3; j++) {
				umb_assert_abs(rp[j], r3[j], 1e-3, "propagated r (m)");
				umb_assert_abs(vp[j], v3[j], 1e-6, "propagated v (m/s)");
			}
			/* and back */
			g_assert_cmpint(umb_orbit_propagate(UMB_GM_EARTH, rp, vp, -dt, rp, vp, NULL), ==,
					UMB_OK);
			for (int j = 0; j < 3; j++)
				umb_assert_abs(rp[j], r[j], 1e-3, "propagated back (m)");
		}
	/* bad input */
	const double r[3] = { 7e6, 0, 0 }, vesc[3] = { 0, 12e3, 0 }, vpar[3] = { 1e3, 0, 0 };
	struct umb_kep keep = { .a_m = 1 };
	double out[3] = { 5, 5, 5 }, outv[3];
	g_assert_cmpint(umb_orbit_rv_to_kep(UMB_GM_EARTH, r, vesc, &keep, NULL), ==, UMB_ERR_RANGE);
	g_assert_cmpint(umb_orbit_rv_to_kep(UMB_GM_EARTH, r, vpar, &keep, NULL), ==, UMB_ERR_INVALID);
	g_assert_cmpfloat(keep.a_m, ==, 1);
	g_assert_cmpint(umb_orbit_propagate(UMB_GM_EARTH, r, vesc, 10, out, outv, NULL), ==,
			UMB_ERR_RANGE);
	g_assert_cmpfloat(out[0], ==, 5);
	struct umb_kep hyp = { 7e6, 1.2, 0, 0, 0, 0 };
	g_assert_cmpint(umb_orbit_kep_to_rv(UMB_GM_EARTH, &hyp, out, outv, NULL), ==, UMB_ERR_RANGE);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/orbit/kepler-equation", test_kepler_equation);
	g_test_add_func("/orbit/rv2coe-vallado", test_rv2coe_vallado);
	g_test_add_func("/orbit/propagate-vallado", test_propagate_vallado);
	g_test_add_func("/orbit/roundtrip-propagation", test_roundtrip_and_propagation);
	return g_test_run();
}
