/* HWM93 (umbra/hwm93.h) against published values and properties:
 * - Hedin's HWM93 test driver (20 cases, 400 km to 0 km, quiet and Ap = 40,
 *   F10.7 variations), printed to 0.01 m/s;
 * - two points of pyhwm93's regression test / README (gfortran, 8 digits);
 * - quiet part independent of Ap; continuity in local time (across 24 h),
 *   day, latitude and altitude (across every spline-node switch);
 * - plausibility against NRL's HWM14 quiet height profile;
 * - damaged coefficient files refused naming file:line, *out untouched;
 *   inputs out of range refused. */
#include "umbra/hwm93.h"
#include "umbra/sha256.h"
#include "testutil.h"

#include <string.h>
#include <glib/gstdio.h>

static char *data_path(void)
{
	return umb_test_src_path("data/atmosphere/hwm/hwm93_coefficients.txt");
}

static struct umb_hwm93 *load(void)
{
	char *p = data_path();
	struct umb_hwm93 *m = NULL;
	struct umb_err err = { 0 };
	if (umb_hwm93_load(p, &m, &err))
		g_error("%s", err.msg);
	g_free(p);
	return m;
}

/* The file is Hedin's numbers as listed in data/atmosphere/PROVENANCE.md. */
static void test_file(void)
{
	char *p = data_path(), *text;
	gsize len;
	g_assert_true(g_file_get_contents(p, &text, &len, NULL));
	struct umb_sha256 s;
	uint8_t h[32];
	char got[65];
	umb_sha256_init(&s);
	umb_sha256_update(&s, text, len);
	umb_sha256_final(&s, h);
	for (int i = 0; i < 32; i++)
		snprintf(got + 2 * i, 3, "%02x", h[i]);
	g_assert_cmpstr(got, ==, "1d0c0314d0a3cd268cdec072d0cf08eab018959f953b0c805094c31861c840e8");
	g_free(text);
	g_free(p);
	struct umb_hwm93 *m = load();
	/* first and last coefficients (PBA1(2), PCU2(49)), nodes, constants */
	g_assert_cmpfloat(m->p[1], ==, -1.31640E+01);
	g_assert_cmpfloat(m->p[99], ==, 3.0);
	g_assert_cmpfloat(m->p[5099], ==, 5.0);
	g_assert_cmpfloat(m->zn1_km[2], ==, 130.0);
	g_assert_cmpfloat(m->zn2_km[13], ==, 0.0);
	g_assert_cmpfloat(m->s_per_km, ==, 0.016);
	g_assert_cmpfloat(m->dgtr, ==, 0.017453);
	umb_hwm93_free(m);
}

/* Hedin's test driver for GWS5 (as distributed with HWM93; output of the
 * gfortran build in space-physics/hwm93 tests/test.log).  The driver gives
 * the local time independently of UT and longitude.  Printed with F12.2:
 * tolerance half the last digit, 0.005 m/s, plus 1e-4 m/s for the
 * single-precision reference (the 20 cases agree to <= 0.00498 m/s). */
static void test_driver(void)
{
	static const struct { double day, ut, alt, lat, lon, stl, f107a, f107, ap, mer, zon; } c[] = {
		{ 172, 29000, 400, 60, -70, 16, 150, 150, 4, 23.58, -66.62 },
		{ 81, 29000, 400, 60, -70, 16, 150, 150, 4, 76.31, -33.88 },
		{ 172, 75000, 400, 60, -70, 16, 150, 150, 4, 62.25, -90.75 },
		{ 172, 29000, 200, 60, -70, 16, 150, 150, 4, 2.78, 16.13 },
		{ 172, 29000, 400, 0, -70, 16, 150, 150, 4, -5.15, -7.74 },
		{ 172, 29000, 400, 60, 0, 16, 150, 150, 4, 37.71, -50.67 },
		{ 172, 29000, 400, 60, -70, 4, 150, 150, 4, -129.73, -141.08 },
		{ 172, 29000, 400, 60, -70, 16, 70, 150, 4, 5.70, -24.94 },
		{ 172, 29000, 400, 60, -70, 16, 150, 180, 4, 24.32, -68.35 },
		{ 172, 29000, 400, 60, -70, 16, 150, 150, 40, 90.77, -132.60 },
		{ 81, 29000, 100, 45, 0, 0, 150, 150, 4, -3.47, -8.45 },
		{ 81, 29000, 100, 45, 0, 6, 150, 150, 40, -6.82, 9.08 },
		{ 81, 29000, 100, 45, 0, 9, 150, 150, 4, -14.19, 4.24 },
		{ 182, 29000, 100, 45, 0, 12, 150, 150, 4, 12.27, 21.31 },
		{ 182, 29000, 100, 0, 0, 0, 150, 150, 4, 1.38, 7.15 },
		{ 182, 29000, 80, 45, 90, 0, 150, 150, 4, -13.39, -22.08 },
		{ 182, 29000, 60, 45, 90, 0, 150, 150, 4, -0.02, -65.97 },
		{ 182, 29000, 40, -45, 0, 0, 150, 150, 4, -0.68, 75.78 },
		{ 182, 29000, 20, 45, -90, 0, 150, 150, 4, -0.45, -3.81 },
		{ 182, 29000, 0, 45, -90, 0, 150, 150, 4, 0.00, 1.74 },
	};
	struct umb_hwm93 *m = load();
	double worst = 0;
	for (size_t i = 0; i < G_N_ELEMENTS(c); i++) {
		struct umb_hwm93_in in = { c[i].day, c[i].ut, c[i].alt, c[i].lat, c[i].lon, c[i].stl,
					   c[i].f107a, c[i].f107, c[i].ap };
		struct umb_err err = { 0 };
		g_assert_cmpint(umb_hwm93_check(&in, &err), ==, UMB_OK);
		struct umb_hwm93_out o;
		umb_hwm93_wind(m, &in, &o);
		char what[64];
		snprintf(what, sizeof what, "driver case %zu meridional", i + 1);
		umb_assert_abs(o.meridional_m_s, c[i].mer, 0.0051, what);
		snprintf(what, sizeof what, "driver case %zu zonal", i + 1);
		umb_assert_abs(o.zonal_m_s, c[i].zon, 0.0051, what);
		worst = fmax(worst, fmax(fabs(o.meridional_m_s - c[i].mer), fabs(o.zonal_m_s - c[i].zon)));
	}
	g_test_message("VALIDATION|HWM93 winds|Hedin's GWS5 test driver, 20 cases 0..400 km (F12.2)|40|%.2g|0.0051|m/s",
		       worst);
	umb_hwm93_free(m);
}

/* pyhwm93 (space-physics/hwm93): tests/test_all.py, 2013-03-31 12 UT, 150 km,
 * 65 N 148 W, F10.7 100, Ap 4 -> -110.16133881, -12.40071201 (their
 * tolerance rtol 1e-4 across gfortran versions; the reference is single
 * precision, so 1e-5 here); README, 2017-11-12 08 UT, F10.7 150 -> 4.827,
 * -20.5 (printed digits).  Local time = UT + longitude / 15. */
static void test_pyhwm93(void)
{
	struct umb_hwm93 *m = load();
	struct umb_hwm93_out o;
	struct umb_err err = { 0 };
	g_assert_cmpint(umb_hwm93_eval(m, 90, 43200, 150, 65, -148, 100, 100, 4, &o, NULL, &err), ==, UMB_OK);
	umb_assert_rel(o.meridional_m_s, -110.16133881, 1e-5, "pyhwm93 test meridional");
	umb_assert_rel(o.zonal_m_s, -12.40071201, 1e-5, "pyhwm93 test zonal");
	g_test_message("VALIDATION|HWM93 winds|pyhwm93 test_all.py (gfortran, 150 km 65N 148W)|2|%.2g|1e-05|rel",
		       fmax(fabs(o.meridional_m_s / -110.16133881 - 1), fabs(o.zonal_m_s / -12.40071201 - 1)));
	g_assert_cmpint(umb_hwm93_eval(m, 316, 8 * 3600, 150, 65, -148, 150, 150, 4, &o, NULL, &err), ==, UMB_OK);
	umb_assert_abs(o.meridional_m_s, 4.827, 0.0005, "pyhwm93 README meridional");
	umb_assert_abs(o.zonal_m_s, -20.5, 0.05, "pyhwm93 README zonal");
	umb_hwm93_free(m);
}

/* Quiet = Ap 4, where every Ap term vanishes: the quiet part does not move
 * with Ap (bit-equal), the total equals it at Ap 4, and the disturbance is
 * real where the model has Ap terms (400 km, 60 N: Hedin's case 10 differs
 * from case 1 by 67 m/s). */
static void test_quiet(void)
{
	struct umb_hwm93 *m = load();
	struct umb_err err = { 0 };
	const double aps[] = { 0, 4, 15, 40, 150, 400 };
	const double alts[] = { 400, 150, 100, 80, 20 };
	for (size_t a = 0; a < G_N_ELEMENTS(alts); a++) {
		struct umb_hwm93_out t0, q0;
		g_assert_cmpint(umb_hwm93_eval(m, 172, 29000, alts[a], 60, -70, 150, 150, 4, &t0, &q0, &err), ==, 0);
		g_assert_cmpfloat(t0.meridional_m_s, ==, q0.meridional_m_s);
		g_assert_cmpfloat(t0.zonal_m_s, ==, q0.zonal_m_s);
		for (size_t i = 0; i < G_N_ELEMENTS(aps); i++) {
			struct umb_hwm93_out t, q;
			g_assert_cmpint(umb_hwm93_eval(m, 172, 29000, alts[a], 60, -70, 150, 150, aps[i], &t, &q, &err), ==, 0);
			g_assert_cmpfloat(q.meridional_m_s, ==, q0.meridional_m_s);
			g_assert_cmpfloat(q.zonal_m_s, ==, q0.zonal_m_s);
		}
	}
	struct umb_hwm93_out t, q;
	g_assert_cmpint(umb_hwm93_eval(m, 172, 29000, 400, 60, -70, 150, 150, 40, &t, &q, &err), ==, 0);
	g_assert_cmpfloat(hypot(t.meridional_m_s - q.meridional_m_s, t.zonal_m_s - q.zonal_m_s), >, 10.0);
	umb_hwm93_free(m);
}

/* Largest |change| of either component over a step h of one input, over a
 * grid of the others. */
enum { VAR_STL, VAR_DAY, VAR_LAT, VAR_ALT };

static double max_step(const struct umb_hwm93 *m, int var, double x, double h)
{
	double worst = 0;
	for (int lat = -85; lat <= 85; lat += 17)
		for (int alt = 0; alt <= 500; alt += 25)
			for (int lt = 0; lt < 24; lt += 5) {
				struct umb_hwm93_in a = { 100, 40000, alt, lat, 20, lt, 150, 150, 30 };
				double *v = var == VAR_STL ? &a.stl_h : var == VAR_DAY ? &a.doy :
					    var == VAR_LAT ? &a.lat_deg : &a.alt_km;
				*v = x;
				struct umb_hwm93_in b = a;
				*(var == VAR_STL ? &b.stl_h : var == VAR_DAY ? &b.doy :
				  var == VAR_LAT ? &b.lat_deg : &b.alt_km) = x + h;
				struct umb_hwm93_out oa, ob;
				umb_hwm93_wind(m, &a, &oa);
				umb_hwm93_wind(m, &b, &ob);
				double d = fmax(fabs(oa.meridional_m_s - ob.meridional_m_s),
						fabs(oa.zonal_m_s - ob.zonal_m_s));
				if (d > worst)
					worst = d;
			}
	return worst;
}

/* Continuity: steps of 1e-6 (h, day, deg, km) change the wind by at most
 * 1e-3 m/s.  Bound: the steepest terms are ~300 m/s amplitudes in the
 * terdiurnal tide (3 x 0.2618 rad/h), the annual/semiannual terms (2 x
 * 0.0172 rad/day), degree-12 latitude functions (12 x 0.01745 rad/deg) and
 * ~30 m/s/km vertical shear: slopes below 300 m/s per unit, i.e. 3e-4 m/s
 * per 1e-6 step; a branch switch or a spline-node jump would show as 0.1 to
 * 10 m/s.  Probed at the local-time wrap (23.999999 h -> 0 h), across the
 * year, at the equator and near the poles, and just below every node. */
static void test_continuity(void)
{
	struct umb_hwm93 *m = load();
	const double h = 1e-6, tol = 1e-3;
	/* local time: across the 24 h wrap the model is periodic */
	umb_assert_abs(max_step(m, VAR_STL, 24.0 - h, h), 0, tol, "local time across 24 h");
	umb_assert_abs(max_step(m, VAR_STL, 0.0, h), 0, tol, "local time at 0 h");
	for (double lt = 0.5; lt < 24; lt += 2.9)
		umb_assert_abs(max_step(m, VAR_STL, lt, h), 0, tol, "local time");
	for (double d = 1; d < 366; d += 36.6)
		umb_assert_abs(max_step(m, VAR_DAY, d, h), 0, tol, "day of year");
	const double lats[] = { -89.9, -60, -0.5 * h, 0.0, 33.3, 89.9 - h };
	for (size_t i = 0; i < G_N_ELEMENTS(lats); i++)
		umb_assert_abs(max_step(m, VAR_LAT, lats[i], h), 0, tol, "latitude");
	/* altitude: the profile changes formula at 200 and 100 km and its node
	 * set at every lower node */
	const double zs[] = { 200, 150, 130, 115, 100, 90, 82.5, 75, 67.5, 60, 52.5, 45, 37.5, 30, 22.5, 15, 7.5 };
	for (size_t i = 0; i < G_N_ELEMENTS(zs); i++)
		umb_assert_abs(max_step(m, VAR_ALT, zs[i] - h, h), 0, tol, "altitude across a node");
	umb_hwm93_free(m);
}

/* Plausibility only: HWM93 and HWM14 are different fits; NRL's checkhwm14
 * quiet height profile (day 150, 12 UT, 45 S 85 W, Ap 80 but quiet part)
 * from /work/shared/data/atmosphere/hwm/reference/checkhwm14_gfortran.txt.
 * HWM93 (quiet, local time 6.33 h as UT + lon/15) stays within 100 m/s of
 * it at every height and 60 m/s rms (Drob et al. 2008 report HWM93 vs data
 * differences of several tens of m/s); measured: max 67.6, rms 41.0 m/s. */
static void test_hwm14_bound(void)
{
	static const double q14[17][2] = {
		{ 0.031, 6.271 }, { 2.965, 25.115 }, { -6.627, 96.343 }, { 2.238, 44.845 }, { -14.339, 31.627 },
		{ 15.125, 21.110 }, { -1.683, -14.391 }, { -24.280, -31.019 }, { -19.531, -49.623 },
		{ -10.261, -61.057 }, { -4.150, -68.595 }, { -0.122, -73.564 }, { 2.534, -76.840 },
		{ 4.285, -79.000 }, { 5.439, -80.424 }, { 6.200, -81.362 }, { 6.702, -81.981 },
	};
	struct umb_hwm93 *m = load();
	struct umb_err err = { 0 };
	double ss = 0, mx = 0;
	for (int i = 0; i < 17; i++) {
		struct umb_hwm93_out t, q;
		g_assert_cmpint(umb_hwm93_eval(m, 150, 43200, 25.0 * i, -45, -85, 150, 150, 80, &t, &q, &err), ==, 0);
		double dm = q.meridional_m_s - q14[i][0], dz = q.zonal_m_s - q14[i][1];
		ss += dm * dm + dz * dz;
		mx = fmax(mx, fmax(fabs(dm), fabs(dz)));
	}
	g_assert_cmpfloat(mx, <, 100.0);
	g_assert_cmpfloat(sqrt(ss / 34), <, 60.0);
	g_test_message("HWM93 - HWM14 quiet height profile: max %.1f m/s, rms %.1f m/s", mx, sqrt(ss / 34));
	umb_hwm93_free(m);
}

static void expect_range(struct umb_hwm93_in in, const char *needle)
{
	struct umb_err err = { 0 };
	g_assert_cmpint(umb_hwm93_check(&in, &err), ==, UMB_ERR_RANGE);
	if (!strstr(err.msg, needle))
		g_error("'%s' does not name '%s'", err.msg, needle);
}

static void test_range(void)
{
	const struct umb_hwm93_in ok = { 100, 40000, 300, 10, 20, 12, 150, 150, 4 };
	struct umb_hwm93_in in = ok;
	in.alt_km = -0.001;
	expect_range(in, "altitude");
	in = ok;
	in.alt_km = NAN;
	expect_range(in, "altitude");
	in = ok;
	in.lat_deg = 90.5;
	expect_range(in, "latitude");
	in = ok;
	in.doy = 0;
	expect_range(in, "day of year");
	in = ok;
	in.ut_s = 90000;
	expect_range(in, "UT");
	in = ok;
	in.f107 = 0;
	expect_range(in, "F10.7");
	in = ok;
	in.ap = -1;
	expect_range(in, "Ap");
	in = ok;
	in.lon_deg = INFINITY;
	expect_range(in, "longitude");
	struct umb_hwm93 *m = load();
	struct umb_hwm93_out o = { 7, 7 }, q = { 8, 8 };
	struct umb_err err = { 0 };
	g_assert_cmpint(umb_hwm93_eval(m, 100, 40000, -5, 10, 20, 150, 150, 4, &o, &q, &err), ==, UMB_ERR_RANGE);
	g_assert_cmpfloat(o.zonal_m_s, ==, 7);
	g_assert_cmpfloat(q.zonal_m_s, ==, 8);
	umb_hwm93_free(m);
}

/* A copy of the file with the first occurrence of `from` replaced by `to`. */
static char *damaged(const char *dir, const char *from, const char *to)
{
	char *p = data_path(), *text;
	g_assert_true(g_file_get_contents(p, &text, NULL, NULL));
	char *at = strstr(text, from);
	g_assert_nonnull(at);
	*at = 0;
	char *out = g_strconcat(text, to, at + strlen(from), NULL);
	char *path = g_build_filename(dir, "hwm93_coefficients.txt", NULL);
	g_assert_true(g_file_set_contents(path, out, -1, NULL));
	g_free(out);
	g_free(text);
	g_free(p);
	return path;
}

static void expect_fail(const char *path, enum umb_status want, const char *needle)
{
	struct umb_hwm93 *sentinel = (struct umb_hwm93 *)&sentinel, *m = sentinel;
	struct umb_err err = { 0 };
	g_assert_cmpint(umb_hwm93_load(path, &m, &err), ==, want);
	g_assert_true(m == sentinel);
	if (!strstr(err.msg, needle))
		g_error("'%s' does not name '%s'", err.msg, needle);
}

static void test_damaged(void)
{
	char *dir = g_dir_make_tmp("umbra-hwm93-XXXXXX", NULL);
	g_assert_nonnull(dir);
	struct { const char *from, *to, *needle; enum umb_status st; } c[] = {
		/* line 32 holds PBA1's first values */
		{ "  0.00000E+00 -1.31640E+01", "  0.00000E+00 -1.31x40E+01", "hwm93_coefficients.txt:32: malformed number", UMB_ERR_PARSE },
		{ "  0.00000E+00 -1.31640E+01", "  0.00000E+00 -1.31640E+9999", ":32: number out of range", UMB_ERR_PARSE },
		{ "  0.00000E+00 -1.31640E+01 -1.52352E+01  1.00718E+02  3.94962E+00\n",
		  "  0.00000E+00 -1.31640E+01 -1.52352E+01  1.00718E+02\n", ":42: previous ARRAY has fewer than 50", UMB_ERR_PARSE },
		{ "ARRAY PBA2 50 storage=51", "ARRAY PBA2 50 storage=52", ":42: ARRAY out of storage order", UMB_ERR_PARSE },
		{ "ARRAY PBA2 50 storage=51", "ARRAY PBA2 49 storage=51", ":42: ARRAY count must be 50", UMB_ERR_PARSE },
		{ "CONST GWS5.ZN1 5 200. 150. 130. 115. 100.", "CONST GWS5.ZN1 5 200. 150. 130. 115.", "GWS5.ZN1 wants 5 values, found 4", UMB_ERR_PARSE },
		{ "CONST GWS5.S 1 .016", "CONST GWS5.SX 1 .016", "missing CONST GWS5.S", UMB_ERR_PARSE },
		{ "CONST GWS5.ZN2 14 100. 90. 82.5", "CONST GWS5.ZN2 14 100. 82.5 90.", "ZN2 not descending", UMB_ERR_PARSE },
		{ "2.10211E-02  3.00000E+00", "2.10211E-02  3.50000E+00", "parameter set check value (word 100)", UMB_ERR_PARSE },
	};
	for (size_t i = 0; i < G_N_ELEMENTS(c); i++) {
		char *path = damaged(dir, c[i].from, c[i].to);
		expect_fail(path, c[i].st, c[i].needle);
		g_unlink(path);
		g_free(path);
	}
	char *missing = g_build_filename(dir, "absent.txt", NULL);
	expect_fail(missing, UMB_ERR_IO, "absent.txt: cannot open");
	g_free(missing);
	g_rmdir(dir);
	g_free(dir);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/hwm93/file", test_file);
	g_test_add_func("/hwm93/driver", test_driver);
	g_test_add_func("/hwm93/pyhwm93", test_pyhwm93);
	g_test_add_func("/hwm93/quiet", test_quiet);
	g_test_add_func("/hwm93/continuity", test_continuity);
	g_test_add_func("/hwm93/hwm14-bound", test_hwm14_bound);
	g_test_add_func("/hwm93/range", test_range);
	g_test_add_func("/hwm93/damaged", test_damaged);
	return g_test_run();
}
