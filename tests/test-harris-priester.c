/* Harris-Priester atmosphere (Montenbruck & Gill 2000, sec. 3.5.2) and the
 * co-rotating atmosphere velocity. */
#include "umbra/harris_priester.h"
#include "umbra/atmos.h"
#include "../lib/rt/atmos_tables.h"
#include "testutil.h"

#include <string.h>

static const double A_WGS84 = 6378137.0, F_WGS84 = 1.0 / 298.257223563;
static const double AU = 1.495978707e11;

/* Sun on the equator at right ascension -lag: the bulge apex is the +x axis. */
static void sun_apex_x(double r_sun[3])
{
	r_sun[0] = AU * cos(-UMB_HP_LAG_RAD);
	r_sun[1] = AU * sin(-UMB_HP_LAG_RAD);
	r_sun[2] = 0.0;
}

static double hp(const double r_sun[3], const double r_sat[3], int n)
{
	double rho = -1;
	struct umb_err err = { 0 };
	if (umb_harris_priester_density(r_sun, r_sat, n, &rho, NULL, &err) != UMB_OK)
		g_error("%s", err.msg);
	return rho;
}

/* Known answer: at every table node on the equator (geodetic height = r - a),
 * at the bulge apex (cos^n(psi/2) = 1) the density is the tabulated maximum and
 * at the antapex (= 0) the tabulated minimum of M&G table 3.8. The two-ulp
 * tolerance covers eraGc2gd's height (exact to ~1e-9 m) and the rounding of
 * rho_min + (rho_max - rho_min). */
static void test_nodes(void)
{
	/* M&G table 3.8 rows typed from the book (h km, rho_min, rho_max in g/km^3) */
	static const double book[][3] = {
		{ 100, 497400.0, 497400.0 }, { 200, 255.7, 316.2 }, { 400, 2.249, 7.492 },
		{ 600, 0.0807, 0.639 }, { 800, 0.007069, 0.08059 }, { 1000, 0.00115, 0.0181 },
	};
	double r_sun[3], worst = 0.0;
	int count = 0;
	sun_apex_x(r_sun);
	for (int i = 0; i < UMB__HP_ROWS; i++) {
		double h = umb__hp_table[i][0] * 1e3;
		const double apex[3] = { A_WGS84 + h, 0, 0 }, anti[3] = { -(A_WGS84 + h), 0, 0 };
		for (int n = 2; n <= 6; n += 4) {
			double a = hp(r_sun, apex, n), b = hp(r_sun, anti, n);
			umb_assert_rel(a, umb__hp_table[i][2], 1e-12, "apex = rho_max");
			umb_assert_rel(b, umb__hp_table[i][1], 1e-12, "antapex = rho_min");
			worst = fmax(worst, fabs(a / umb__hp_table[i][2] - 1));
			worst = fmax(worst, fabs(b / umb__hp_table[i][1] - 1));
			count += 2;
		}
	}
	for (size_t k = 0; k < sizeof book / sizeof book[0]; k++) {
		double h = book[k][0] * 1e3;
		const double apex[3] = { A_WGS84 + h, 0, 0 }, anti[3] = { -(A_WGS84 + h), 0, 0 };
		umb_assert_rel(hp(r_sun, apex, 2), book[k][2] * 1e-12, 1e-12, "book rho_max");
		umb_assert_rel(hp(r_sun, anti, 2), book[k][1] * 1e-12, 1e-12, "book rho_min");
	}
	g_test_message("VALIDATION|Harris-Priester|M&G table 3.8 nodes, apex/antapex|%d|%.2e|1e-12|rel",
		       count, worst);
}

/* Between nodes and off the bulge axis: satellite over the pole (geodetic
 * height = z - b) with the Sun on the equator, psi = 90 deg, cos^n(psi/2) =
 * 2^(-n/2); exponential interpolation halfway between 400 and 420 km is the
 * geometric mean of the two tabulated values (M&G eq. 3.101), computed here
 * from the book's numbers. */
static void test_between_nodes(void)
{
	double r_sun[3];
	sun_apex_x(r_sun);
	const double b = A_WGS84 * (1 - F_WGS84);
	const double sat[3] = { 0, 0, b + 410e3 };
	double rmin = sqrt(2.249e-12 * 1.558e-12), rmax = sqrt(7.492e-12 * 5.684e-12);
	double worst = 0;
	for (int n = 2; n <= 6; n++) {
		double ok = rmin + (rmax - rmin) * pow(0.5, 0.5 * n);
		double got = hp(r_sun, sat, n);
		umb_assert_rel(got, ok, 1e-12, "410 km, psi 90 deg");
		worst = fmax(worst, fabs(got / ok - 1));
	}
	/* a third of the way from 700 to 720 km at the apex: rho_max(700) *
	 * (rho_max(720) / rho_max(700))^(1/3) */
	const double apex[3] = { A_WGS84 + 700e3 + 20e3 / 3.0, 0, 0 };
	double ok = 2.185e-13 * cbrt(1.779e-13 / 2.185e-13);
	umb_assert_rel(hp(r_sun, apex, 6), ok, 1e-12, "706.67 km apex");
	worst = fmax(worst, fabs(hp(r_sun, apex, 6) / ok - 1));
	g_test_message("VALIDATION|Harris-Priester|M&G eq. 3.101-3.104 by hand between nodes|6|%.2e|1e-12|rel",
		       worst);
}

/* The lag: a satellite on the Sun line is 30 deg off the apex, so
 * cos^n(psi/2) = cos^n(15 deg). */
static void test_lag(void)
{
	const double r_sun[3] = { AU, 0, 0 };
	const double sat[3] = { A_WGS84 + 400e3, 0, 0 };
	double c = cos(0.5 * UMB_HP_LAG_RAD);
	double ok = 2.249e-12 + (7.492e-12 - 2.249e-12) * pow(c, 6);
	umb_assert_rel(hp(r_sun, sat, 6), ok, 1e-12, "Sun line, n = 6");
}

/* Cross-check against an independent implementation: the cross-validation
 * table of duncaneddy/brahe (src/earth_models/harris_priester.rs, test
 * test_harris_priester_cross_validation; M&G algorithm with n = 6, printed to
 * 6 significant digits, so 1e-5 relative covers the rounding).  Sun at its
 * GCRF position of MJD 60310; satellites over the south pole and along a
 * 45 deg line, 110 .. 910 km. */
static void test_cross_brahe(void)
{
	const double sun[3] = { 24622331959.580, -133060326832.922, -57688711921.833 };
	static const double c[][4] = {
		{ 0.000, 0.000, -6466752.314, 1.11289e-07 }, { 0.000, 0.000, -6566752.314, 2.02686e-10 },
		{ 0.000, 0.000, -6666752.314, 1.91155e-11 }, { 0.000, 0.000, -6766752.314, 3.44149e-12 },
		{ 0.000, 0.000, -6866752.314, 8.3078e-13 }, { 0.000, 0.000, -6966752.314, 2.39134e-13 },
		{ 0.000, 0.000, -7066752.314, 7.85043e-14 }, { 0.000, 0.000, -7166752.314, 2.91971e-14 },
		{ 0.000, 0.000, -7266752.314, 1.29753e-14 },
		{ 4595372.625, 0.000, -4565130.155, 1.11289e-07 }, { 4666083.303, 0.000, -4635840.833, 2.18111e-10 },
		{ 4736793.981, 0.000, -4706551.511, 2.35614e-11 }, { 4807504.659, 0.000, -4777262.189, 4.7302e-12 },
		{ 4878215.337, 0.000, -4847972.867, 1.24008e-12 }, { 4948926.015, 0.000, -4918683.545, 3.78277e-13 },
		{ 5019636.693, 0.000, -4989394.224, 1.28079e-13 }, { 5090347.372, 0.000, -5060104.902, 4.79319e-14 },
		{ 5161058.050, 0.000, -5130815.580, 2.16372e-14 },
	};
	double worst = 0;
	for (size_t i = 0; i < G_N_ELEMENTS(c); i++) {
		double got = hp(sun, c[i], 6);
		umb_assert_rel(got, c[i][3], 1e-5, "brahe cross-validation");
		worst = fmax(worst, fabs(got / c[i][3] - 1));
	}
	g_test_message("VALIDATION|Harris-Priester|brahe cross-validation table (n = 6, 6 digits)|%d|%.2e|1e-05|rel",
		       (int)G_N_ELEMENTS(c), worst);
}

/* Embedded table equals data/atmosphere/harris_priester_table.csv. */
static void test_table_equals_file(void)
{
	char *path = umb_test_src_path("data/atmosphere/harris_priester_table.csv");
	char *text = NULL;
	GError *gerr = NULL;
	if (!g_file_get_contents(path, &text, NULL, &gerr))
		g_error("%s", gerr->message);
	char **lines = g_strsplit(text, "\n", -1);
	int row = 0;
	for (int ln = 0; lines[ln]; ln++) {
		const char *s = lines[ln];
		if (!*s || *s == '#' || g_str_has_prefix(s, "altitude"))
			continue;
		char **f = g_strsplit(s, ",", -1);
		g_assert_cmpuint(g_strv_length(f), ==, 3);
		g_assert_cmpint(row, <, UMB__HP_ROWS);
		for (int c = 0; c < 3; c++)
			g_assert_cmpfloat(g_ascii_strtod(f[c], NULL), ==, umb__hp_table[row][c]);
		g_strfreev(f);
		row++;
	}
	g_assert_cmpint(row, ==, UMB__HP_ROWS);
	g_strfreev(lines);
	g_free(text);
	g_free(path);
}

static void test_bad_input(void)
{
	double r_sun[3], rho = 42.0;
	int flags = 7;
	struct umb_err err = { 0 };
	sun_apex_x(r_sun);
	const double low[3] = { A_WGS84 + 99e3, 0, 0 }, zero[3] = { 0, 0, 0 };
	const double ok[3] = { A_WGS84 + 400e3, 0, 0 }, nan3[3] = { NAN, 0, 0 };
	g_assert_cmpint(umb_harris_priester_density(r_sun, low, 2, &rho, &flags, &err), ==, UMB_ERR_RANGE);
	g_assert_nonnull(strstr(err.msg, "below the table"));
	g_assert_cmpint(umb_harris_priester_density(r_sun, zero, 2, &rho, &flags, &err), ==, UMB_ERR_RANGE);
	g_assert_cmpint(umb_harris_priester_density(zero, ok, 2, &rho, &flags, &err), ==, UMB_ERR_INVALID);
	g_assert_cmpint(umb_harris_priester_density(r_sun, nan3, 2, &rho, &flags, &err), ==, UMB_ERR_INVALID);
	g_assert_cmpint(umb_harris_priester_density(r_sun, ok, 7, &rho, &flags, &err), ==, UMB_ERR_INVALID);
	g_assert_cmpint(umb_harris_priester_density(r_sun, ok, 1, &rho, &flags, &err), ==, UMB_ERR_INVALID);
	g_assert_cmpfloat(rho, ==, 42.0);
	g_assert_cmpint(flags, ==, 7);
	/* above 1000 km: zero, flagged (M&G) */
	const double high[3] = { A_WGS84 + 1200e3, 0, 0 };
	g_assert_cmpint(umb_harris_priester_density(r_sun, high, 2, &rho, &flags, &err), ==, UMB_OK);
	g_assert_cmpfloat(rho, ==, 0.0);
	g_assert_cmpint(flags, ==, UMB_HP_ABOVE_TABLE);
	/* exactly 1000 km: last interval, not flagged */
	const double top[3] = { A_WGS84 + 1000e3, 0, 0 };
	g_assert_cmpint(umb_harris_priester_density(r_sun, top, 2, &rho, &flags, &err), ==, UMB_OK);
	g_assert_cmpint(flags, ==, 0);
	umb_assert_rel(rho, 1.81e-14, 1e-9, "1000 km apex");
}

/* Co-rotation: omega_E x r; at 7000 km on the x axis v = [0, omega r, 0]. */
static void test_corotation(void)
{
	const double r[3] = { 7000e3, 0, 1000e3 }, v[3] = { 0, 7500, 0 };
	double va[3], vr[3];
	umb_atm_corotation_velocity(r, va);
	umb_assert_abs(va[0], 0, 0, "v_atm x");
	umb_assert_rel(va[1], 7.292115e-5 * 7000e3, 1e-15, "v_atm y");
	umb_assert_abs(va[2], 0, 0, "v_atm z");
	umb_atm_relative_velocity(r, v, vr);
	umb_assert_rel(vr[1], 7500 - 7.292115e-5 * 7000e3, 1e-15, "v_rel y");
	const double r2[3] = { 0, 6778e3, 0 };
	umb_atm_corotation_velocity(r2, va);
	umb_assert_rel(va[0], -7.292115e-5 * 6778e3, 1e-15, "v_atm x at +y");
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/harris-priester/known/nodes", test_nodes);
	g_test_add_func("/harris-priester/known/between-nodes", test_between_nodes);
	g_test_add_func("/harris-priester/known/lag", test_lag);
	g_test_add_func("/harris-priester/known/brahe", test_cross_brahe);
	g_test_add_func("/harris-priester/table-equals-file", test_table_equals_file);
	g_test_add_func("/harris-priester/bad-input", test_bad_input);
	g_test_add_func("/harris-priester/corotation", test_corotation);
	return g_test_run();
}
