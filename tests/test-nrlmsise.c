/* NRLMSISE-00: the 17 standard test cases of the model's distribution, the
 * embedded coefficients against the data file, switches and bad input. */
#include "umbra/nrlmsise.h"
#include "../lib/rt/atmos_tables.h"
#include "testutil.h"

#include <string.h>

/* Reference output of the standard test program of the NRLMSISE-00
 * distribution (NRL FORTRAN NRLMSISE-00.DIST17 test driver, as reproduced to 7
 * significant digits by D. Brodowski's C release 20041227, file DOCUMENTATION /
 * nrlmsise-00_test.c "should generate the following output"; the FORTRAN
 * file nrlmsise00_output.txt prints the same values to 4 digits).  CGS units:
 * He O N2 O2 Ar (cm^-3), rho (g/cm^3), H N anomalous-O (cm^-3), TINF, TG (K).
 * Case inputs: all start from doy 172, 29000 s, 400 km, lat 60, lon -70,
 * lst 16 h, F10.7a 150, F10.7 150, Ap 4, switches all 1; then
 *  2 doy 81; 3 sec 75000 alt 1000; 4 alt 100; 5 lat 0; 6 lon 0; 7 lst 4;
 *  8 f107a 70; 9 f107 180; 10 ap 40; 11-15 alt 0, 10, 30, 50, 70;
 *  16 switch 9 = -1 with Ap history all 100; 17 the same at alt 100. */
static const double ref[17][11] = {
	{ 6.665177E+05, 1.138806E+08, 1.998211E+07, 4.022764E+05, 3.557465E+03, 4.074714E-15, 3.475312E+04, 4.095913E+06, 2.667273E+04, 1.250540E+03, 1.241416E+03 },
	{ 3.407293E+06, 1.586333E+08, 1.391117E+07, 3.262560E+05, 1.559618E+03, 5.001846E-15, 4.854208E+04, 4.380967E+06, 6.956682E+03, 1.166754E+03, 1.161710E+03 },
	{ 1.123767E+05, 6.934130E+04, 4.247105E+01, 1.322750E-01, 2.618848E-05, 2.756772E-18, 2.016750E+04, 5.741256E+03, 2.374394E+04, 1.239892E+03, 1.239891E+03 },
	{ 5.411554E+07, 1.918893E+11, 6.115826E+12, 1.225201E+12, 6.023212E+10, 3.584426E-10, 1.059880E+07, 2.615737E+05, 2.819879E-42, 1.027318E+03, 2.068878E+02 },
	{ 1.851122E+06, 1.476555E+08, 1.579356E+07, 2.633795E+05, 1.588781E+03, 4.809630E-15, 5.816167E+04, 5.478984E+06, 1.264446E+03, 1.212396E+03, 1.208135E+03 },
	{ 8.673095E+05, 1.278862E+08, 1.822577E+07, 2.922214E+05, 2.402962E+03, 4.355866E-15, 3.686389E+04, 3.897276E+06, 2.667273E+04, 1.220146E+03, 1.212712E+03 },
	{ 5.776251E+05, 6.979139E+07, 1.236814E+07, 2.492868E+05, 1.405739E+03, 2.470651E-15, 5.291986E+04, 1.069814E+06, 2.667273E+04, 1.116385E+03, 1.112999E+03 },
	{ 3.740304E+05, 4.782720E+07, 5.240380E+06, 1.759875E+05, 5.501649E+02, 1.571889E-15, 8.896776E+04, 1.979741E+06, 9.121815E+03, 1.031247E+03, 1.024848E+03 },
	{ 6.748339E+05, 1.245315E+08, 2.369010E+07, 4.911583E+05, 4.578781E+03, 4.564420E-15, 3.244595E+04, 5.370833E+06, 2.667273E+04, 1.306052E+03, 1.293374E+03 },
	{ 5.528601E+05, 1.198041E+08, 3.495798E+07, 9.339618E+05, 1.096255E+04, 4.974543E-15, 2.686428E+04, 4.889974E+06, 2.805445E+04, 1.361868E+03, 1.347389E+03 },
	{ 1.375488E+14, 0.000000E+00, 2.049687E+19, 5.498695E+18, 2.451733E+17, 1.261066E-03, 0.000000E+00, 0.000000E+00, 0.000000E+00, 1.027318E+03, 2.814648E+02 },
	{ 4.427443E+13, 0.000000E+00, 6.597567E+18, 1.769929E+18, 7.891680E+16, 4.059139E-04, 0.000000E+00, 0.000000E+00, 0.000000E+00, 1.027318E+03, 2.274180E+02 },
	{ 2.127829E+12, 0.000000E+00, 3.170791E+17, 8.506280E+16, 3.792741E+15, 1.950822E-05, 0.000000E+00, 0.000000E+00, 0.000000E+00, 1.027318E+03, 2.374389E+02 },
	{ 1.412184E+11, 0.000000E+00, 2.104370E+16, 5.645392E+15, 2.517142E+14, 1.294709E-06, 0.000000E+00, 0.000000E+00, 0.000000E+00, 1.027318E+03, 2.795551E+02 },
	{ 1.254884E+10, 0.000000E+00, 1.874533E+15, 4.923051E+14, 2.239685E+13, 1.147668E-07, 0.000000E+00, 0.000000E+00, 0.000000E+00, 1.027318E+03, 2.190732E+02 },
	{ 5.196477E+05, 1.274494E+08, 4.850450E+07, 1.720838E+06, 2.354487E+04, 5.881940E-15, 2.500078E+04, 6.279210E+06, 2.667273E+04, 1.426412E+03, 1.408608E+03 },
	{ 4.260860E+07, 1.241342E+11, 4.929562E+12, 1.048407E+12, 4.993465E+10, 2.914304E-10, 8.831229E+06, 2.252516E+05, 2.415246E-42, 1.027318E+03, 1.934071E+02 },
};

static void case_input(int i, struct umb_nrlmsise_input *in)
{
	memset(in, 0, sizeof *in);
	in->doy = 172;
	in->ut_s = 29000;
	in->alt_km = 400;
	in->lat_deg = 60;
	in->lon_deg = -70;
	in->lst_h = 16;
	in->f107a = 150;
	in->f107 = 150;
	in->ap = 4;
	for (int k = 0; k < 7; k++)
		in->ap_array[k] = 100;
	static const double low_alt[5] = { 0, 10, 30, 50, 70 };
	switch (i) {
	case 1: in->doy = 81; break;
	case 2: in->ut_s = 75000; in->alt_km = 1000; break;
	case 3: in->alt_km = 100; break;
	case 4: in->lat_deg = 0; break;
	case 5: in->lon_deg = 0; break;
	case 6: in->lst_h = 4; break;
	case 7: in->f107a = 70; break;
	case 8: in->f107 = 180; break;
	case 9: in->ap = 40; break;
	case 10: case 11: case 12: case 13: case 14: in->alt_km = low_alt[i - 10]; break;
	case 16: in->alt_km = 100; break;
	default: break;
	}
}

/* Model output of case i in the order and CGS units of the reference table. */
static void eval_case(int i, double got[11], double *rho_eff_cgs)
{
	struct umb_nrlmsise m;
	struct umb_nrlmsise_input in;
	struct umb_nrlmsise_output o;
	struct umb_err err = { 0 };
	umb_nrlmsise_init(&m);
	if (i >= 15)
		g_assert_cmpint(umb_nrlmsise_set_switch(&m, 9, -1, &err), ==, UMB_OK);
	case_input(i, &in);
	if (umb_nrlmsise_eval(&m, &in, &o, &err) != UMB_OK)
		g_error("case %d: %s", i + 1, err.msg);
	const double m3 = 1e-6, kgm3 = 1e-3; /* SI -> CGS */
	const double v[11] = { o.n_he_m3 * m3, o.n_o_m3 * m3, o.n_n2_m3 * m3, o.n_o2_m3 * m3,
			       o.n_ar_m3 * m3, o.rho_kg_m3 * kgm3, o.n_h_m3 * m3, o.n_n_m3 * m3,
			       o.n_anom_o_m3 * m3, o.t_exo_K, o.t_K };
	memcpy(got, v, sizeof v);
	if (rho_eff_cgs)
		*rho_eff_cgs = o.rho_eff_kg_m3 * kgm3;
	g_assert_cmpint(o.extrapolated, ==, 0);
}

/* The reference values carry 7 significant digits: rounding is at most
 * 5e-7 relative, so 1e-6 checks the algorithm and every coefficient used. */
static void test_dist17(void)
{
	static const char *names[11] = { "He", "O", "N2", "O2", "Ar", "rho", "H", "N",
					  "anomalous O", "TINF", "TG" };
	const double tol = 1e-6;
	double worst = 0.0;
	for (int i = 0; i < 17; i++) {
		double got[11];
		eval_case(i, got, NULL);
		for (int k = 0; k < 11; k++) {
			char what[64];
			double e = ref[i][k] != 0.0 ? fabs(got[k] / ref[i][k] - 1.0) : fabs(got[k]);
			if (e > worst)
				worst = e;
			g_snprintf(what, sizeof what, "case %d %s", i + 1, names[k]);
			if (ref[i][k] == 0.0)
				umb_assert_abs(got[k], 0.0, 0.0, what);
			else
				umb_assert_rel(got[k], ref[i][k], tol, what);
		}
	}
	g_test_message("worst relative error over 17 x 11 values: %.3g", worst);
	g_test_message("VALIDATION|NRLMSISE-00|DIST17 standard test output (17 cases x 11 outputs)|187|%.2e|%.0e|rel",
		       worst, tol);
}

/* GTD7D: the effective density adds the anomalous oxygen mass (16 amu x
 * 1.66e-24 g) to the GTD7 density, nothing else (definition of GTD7D). */
static void test_gtd7d(void)
{
	for (int i = 0; i < 17; i++) {
		double got[11], rho_eff;
		eval_case(i, got, &rho_eff);
		umb_assert_rel(rho_eff, got[5] + 16.0 * 1.66e-24 * got[8], 1e-14, "rho_eff");
	}
}

/* Embedded arrays equal the numbers of data/atmosphere/nrlmsise00_coefficients.txt
 * (parsed here independently of the generator script). */
static void test_coeffs_equal_file(void)
{
	struct { const char *name; const double *v; size_t n; } arrays[] = {
		{ "pt", umb__msis_pt, 150 }, { "pd", &umb__msis_pd[0][0], 9 * 150 },
		{ "ps", umb__msis_ps, 150 }, { "pdl", &umb__msis_pdl[0][0], 50 },
		{ "ptm", umb__msis_ptm, 50 }, { "pdm", &umb__msis_pdm[0][0], 80 },
		{ "ptl", &umb__msis_ptl[0][0], 400 }, { "pma", &umb__msis_pma[0][0], 1000 },
		{ "sam", umb__msis_sam, 100 }, { "pavgm", umb__msis_pavgm, 10 },
		{ "zn1", umb__msis_zn1, 5 }, { "zn2", umb__msis_zn2, 4 }, { "zn3", umb__msis_zn3, 5 },
		{ "alpha", umb__msis_alpha, 9 }, { "altl", umb__msis_altl, 8 },
	};
	const size_t na = sizeof arrays / sizeof arrays[0];
	char *path = umb_test_src_path("data/atmosphere/nrlmsise00_coefficients.txt");
	char *text = NULL;
	GError *gerr = NULL;
	if (!g_file_get_contents(path, &text, NULL, &gerr))
		g_error("%s", gerr->message);
	char **lines = g_strsplit(text, "\n", -1);
	int cur = -1;
	size_t k = 0, seen = 0, total = 0;
	for (int ln = 0; lines[ln]; ln++) {
		char *s = g_strstrip(lines[ln]);
		if (!*s || *s == '#' || g_str_has_prefix(s, "SECTION") || g_str_has_prefix(s, "ROW"))
			continue;
		if (g_str_has_prefix(s, "ARRAY")) {
			char **f = g_strsplit_set(s, " \t", -1);
			cur = -1;
			for (size_t a = 0; a < na; a++)
				if (!strcmp(f[1], arrays[a].name))
					cur = (int)a;
			if (cur < 0)
				g_error("line %d: unknown array %s", ln + 1, f[1]);
			g_strfreev(f);
			k = 0;
			continue;
		}
		if (!strcmp(s, "END")) {
			if (cur >= 0) {
				if (k != arrays[cur].n)
					g_error("array %s: %zu values in the file, %zu embedded",
						arrays[cur].name, k, arrays[cur].n);
				seen++;
			}
			cur = -1;
			continue;
		}
		g_assert_cmpint(cur, >=, 0);
		char **tok = g_strsplit_set(s, " \t", -1);
		for (int t = 0; tok[t]; t++) {
			if (!*tok[t])
				continue;
			char *end;
			double v = g_ascii_strtod(tok[t], &end);
			if (*end || k >= arrays[cur].n)
				g_error("line %d: bad token '%s'", ln + 1, tok[t]);
			if (v != arrays[cur].v[k])
				g_error("%s[%zu]: file %.17g, embedded %.17g (line %d)", arrays[cur].name,
					k, v, arrays[cur].v[k], ln + 1);
			k++;
			total++;
		}
		g_strfreev(tok);
	}
	g_assert_cmpuint(seen, ==, na);
	g_test_message("%zu coefficients equal to the file", total);
	g_strfreev(lines);
	g_free(text);
	g_free(path);
}

/* GLOB7S checks that its parameter sets carry the marker 2.0 at index 99
 * (PSET); the lower-atmosphere rows must have it. */
static void test_coeff_parameter_set(void)
{
	for (int r = 0; r < 4; r++)
		g_assert_cmpfloat(umb__msis_ptl[r][99], ==, 2.0);
	for (int r = 0; r < 10; r++)
		g_assert_cmpfloat(umb__msis_pma[r][99], ==, 2.0);
}

/* Switches: TSELEC semantics, and invalid switches rejected untouched. */
static void test_switches(void)
{
	struct umb_nrlmsise m, m0;
	struct umb_err err = { 0 };
	umb_nrlmsise_init(&m);
	g_assert_cmpint(umb_nrlmsise_set_switch(&m, 7, 2, &err), ==, UMB_OK);
	g_assert_cmpfloat(m.sw[7], ==, 0.0);
	g_assert_cmpfloat(m.swc[7], ==, 1.0);
	g_assert_cmpint(umb_nrlmsise_set_switch(&m, 9, -1, &err), ==, UMB_OK);
	g_assert_cmpfloat(m.sw[9], ==, -1.0);
	g_assert_cmpfloat(m.swc[9], ==, -1.0);
	m0 = m;
	g_assert_cmpint(umb_nrlmsise_set_switch(&m, 0, 1, &err), ==, UMB_ERR_INVALID);
	g_assert_cmpint(umb_nrlmsise_set_switch(&m, 24, 1, &err), ==, UMB_ERR_INVALID);
	g_assert_cmpint(umb_nrlmsise_set_switch(&m, 7, -1, &err), ==, UMB_ERR_INVALID);
	g_assert_nonnull(strstr(err.msg, "switch 7"));
	g_assert_cmpint(umb_nrlmsise_set_switch(&m, 9, 3, &err), ==, UMB_ERR_INVALID);
	g_assert_true(memcmp(&m, &m0, sizeof m) == 0);

	/* switch 7 off removes the diurnal term: the result differs from case 1
	 * and turning it back on restores case 1 exactly */
	struct umb_nrlmsise_input in;
	struct umb_nrlmsise_output a, b;
	case_input(0, &in);
	umb_nrlmsise_init(&m);
	g_assert_cmpint(umb_nrlmsise_set_switch(&m, 7, 0, &err), ==, UMB_OK);
	g_assert_cmpint(umb_nrlmsise_eval(&m, &in, &a, &err), ==, UMB_OK);
	g_assert_cmpint(umb_nrlmsise_set_switch(&m, 7, 1, &err), ==, UMB_OK);
	g_assert_cmpint(umb_nrlmsise_eval(&m, &in, &b, &err), ==, UMB_OK);
	g_assert_cmpfloat(fabs(a.t_exo_K - b.t_exo_K), >, 1.0);
	umb_assert_rel(b.n_he_m3, ref[0][0] * 1e6, 1e-6, "case 1 after switch toggle");

	/* switches 9 and 13 off: no Ap dependence at all (switch 9 alone leaves
	 * the mixed Ap/UT/longitude term of switch 13, as in the NRL code) */
	umb_nrlmsise_init(&m);
	g_assert_cmpint(umb_nrlmsise_set_switch(&m, 9, 0, &err), ==, UMB_OK);
	g_assert_cmpint(umb_nrlmsise_set_switch(&m, 13, 0, &err), ==, UMB_OK);
	in.ap = 4;
	g_assert_cmpint(umb_nrlmsise_eval(&m, &in, &a, &err), ==, UMB_OK);
	in.ap = 200;
	g_assert_cmpint(umb_nrlmsise_eval(&m, &in, &b, &err), ==, UMB_OK);
	g_assert_cmpfloat(a.rho_kg_m3, ==, b.rho_kg_m3);
}

/* The phase table made by umb_nrlmsise_init: cos and sin of the phase
 * constants at the coefficient positions of the NRL code (GLOBE7: PT(14)
 * and PD(14,k) with DR, PT(125) with HR, PT(72) with SR, PT(64) with DGTR;
 * GLOB7S: PTL(82) with DR, PMA(89) with 2 DR), recomputed here from the
 * coefficient arrays.  The evaluation forms cos(k (x - p)) from these by
 * the angle-difference identity; the DIST17 cases check the result, this
 * checks the layout entry by entry.  Both sides call the same libm cos on
 * the same double, so they agree to the last bit; 2e-16 allows for a libm
 * that is not correctly rounded. */
static void test_phase_table(void)
{
	const double DR = 1.72142E-2, HR = 0.2618, SR = 7.2722E-5, DGTR = 1.74533E-2;
	struct umb_nrlmsise m;
	const double tol = 2e-16;
	umb_nrlmsise_init(&m);
	struct { int set, ph; double angle; const char *what; } c[] = {
		{ 0, 2, DR * umb__msis_pt[13], "PT(14), annual" },
		{ 0, 1, 2 * DR * umb__msis_pt[17], "PT(18), semiannual" },
		{ 0, 4, HR * umb__msis_pt[124], "PT(125), local time" },
		{ 0, 6, SR * umb__msis_pt[71], "PT(72), UT" },
		{ 0, 10, DGTR * umb__msis_pt[63], "PT(64), longitude" },
		{ 1, 0, DR * umb__msis_ps[31], "PS(32), annual" },
		{ 2 + 3, 2, DR * umb__msis_pd[3][13], "PD(14,4), annual" },
		{ 2 + 8, 13, DGTR * umb__msis_pd[8][136], "PD(137,9), longitude" },
		{ 11 + 0, 4, DR * umb__msis_ptl[0][81], "PTL(82,1), annual" },
		{ 15 + 8, 7, 2 * DR * umb__msis_pma[8][88], "PMA(89,9), semiannual" },
	};
	for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
		umb_assert_abs(m.phase_cs[c[i].set][c[i].ph][0], cos(c[i].angle), tol, c[i].what);
		umb_assert_abs(m.phase_cs[c[i].set][c[i].ph][1], sin(c[i].angle), tol, c[i].what);
	}
	/* every used entry is a unit vector, unused ones (GLOB7S has 8) are zero */
	for (int set = 0; set < UMB_NRLMSISE_NSET; set++)
		for (int j = 0; j < UMB_NRLMSISE_NPHASE; j++) {
			double n2 = m.phase_cs[set][j][0] * m.phase_cs[set][j][0] +
				    m.phase_cs[set][j][1] * m.phase_cs[set][j][1];
			umb_assert_abs(n2, set >= 11 && j >= 8 ? 0.0 : 1.0, 1e-15, "phase table entry");
		}
}

/* Bad input: an error naming the input, output untouched. */
static void test_bad_input(void)
{
	struct umb_nrlmsise m;
	struct umb_nrlmsise_input in;
	struct umb_nrlmsise_output o, sentinel;
	struct umb_err err = { 0 };
	umb_nrlmsise_init(&m);
	memset(&sentinel, 0x5a, sizeof sentinel);

#define BAD(stmt, status, needle) do { \
		case_input(0, &in); stmt; o = sentinel; umb_err_clear(&err); \
		g_assert_cmpint(umb_nrlmsise_eval(&m, &in, &o, &err), ==, status); \
		if (!strstr(err.msg, needle)) g_error("message '%s' lacks '%s'", err.msg, needle); \
		g_assert_true(memcmp(&o, &sentinel, sizeof o) == 0); \
	} while (0)

	BAD(in.alt_km = -0.5, UMB_ERR_RANGE, "below the surface");
	BAD(in.alt_km = 2500, UMB_ERR_RANGE, "beyond the model range");
	BAD(in.lat_deg = 90.5, UMB_ERR_RANGE, "latitude");
	BAD(in.lat_deg = -91, UMB_ERR_RANGE, "latitude");
	BAD(in.f107 = -1, UMB_ERR_RANGE, "F10.7");
	BAD(in.f107a = -10, UMB_ERR_RANGE, "F10.7");
	BAD(in.ap = -3, UMB_ERR_RANGE, "ap");
	BAD(in.doy = 0, UMB_ERR_RANGE, "doy");
	BAD(in.doy = 367, UMB_ERR_RANGE, "doy");
	BAD(in.ut_s = 90000, UMB_ERR_RANGE, "ut_s");
	BAD(in.alt_km = NAN, UMB_ERR_INVALID, "alt_km");
	BAD(in.f107 = INFINITY, UMB_ERR_INVALID, "f107");
	BAD(in.lon_deg = 400, UMB_ERR_RANGE, "longitude");
	g_assert_cmpint(umb_nrlmsise_set_switch(&m, 9, -1, &err), ==, UMB_OK);
	BAD(in.ap_array[3] = NAN, UMB_ERR_RANGE, "ap_array[3]");
	BAD(in.ap_array[6] = -1, UMB_ERR_RANGE, "ap_array[6]");
#undef BAD
	g_assert_cmpint(umb_nrlmsise_eval(&m, NULL, &o, &err), ==, UMB_ERR_INVALID);

	/* flagged extrapolation above 1000 km: finite, positive, flagged */
	umb_nrlmsise_init(&m);
	case_input(0, &in);
	in.alt_km = 1500;
	g_assert_cmpint(umb_nrlmsise_eval(&m, &in, &o, &err), ==, UMB_OK);
	g_assert_cmpint(o.extrapolated, ==, 1);
	g_assert_true(isfinite(o.rho_kg_m3) && o.rho_kg_m3 > 0);
	/* the ends of the valid range: finite, not flagged */
	for (double h = 0; h <= 1000; h += 0.5) {
		in.alt_km = h;
		g_assert_cmpint(umb_nrlmsise_eval(&m, &in, &o, &err), ==, UMB_OK);
		g_assert_cmpint(o.extrapolated, ==, 0);
		g_assert_true(isfinite(o.rho_kg_m3) && o.rho_kg_m3 > 0 && isfinite(o.t_K));
	}
	/* poles */
	in.alt_km = 300;
	in.lat_deg = 90;
	g_assert_cmpint(umb_nrlmsise_eval(&m, &in, &o, &err), ==, UMB_OK);
	in.lat_deg = -90;
	g_assert_cmpint(umb_nrlmsise_eval(&m, &in, &o, &err), ==, UMB_OK);
}

/* Thread safety: two threads evaluating different cases concurrently get
 * the single-threaded results bit for bit. */
struct thr_arg { int c; double out[11]; };
static gpointer thr_main(gpointer data)
{
	struct thr_arg *a = data;
	for (int rep = 0; rep < 200; rep++)
		eval_case(a->c, a->out, NULL);
	return NULL;
}

static void test_threads(void)
{
	struct thr_arg a = { .c = 15 }, b = { .c = 10 };
	double ra[11], rb[11];
	eval_case(15, ra, NULL);
	eval_case(10, rb, NULL);
	GThread *ta = g_thread_new("a", thr_main, &a);
	GThread *tb = g_thread_new("b", thr_main, &b);
	g_thread_join(ta);
	g_thread_join(tb);
	g_assert_true(memcmp(a.out, ra, sizeof ra) == 0);
	g_assert_true(memcmp(b.out, rb, sizeof rb) == 0);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/nrlmsise/known/dist17", test_dist17);
	g_test_add_func("/nrlmsise/known/gtd7d", test_gtd7d);
	g_test_add_func("/nrlmsise/coeffs/equal-file", test_coeffs_equal_file);
	g_test_add_func("/nrlmsise/coeffs/parameter-set", test_coeff_parameter_set);
	g_test_add_func("/nrlmsise/switches", test_switches);
	g_test_add_func("/nrlmsise/phase-table", test_phase_table);
	g_test_add_func("/nrlmsise/bad-input", test_bad_input);
	g_test_add_func("/nrlmsise/threads", test_threads);
	return g_test_run();
}
