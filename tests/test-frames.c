/* GCRF/ITRF/TEME, geodetic and orbital frames (umbra/frames.h). */
#include "umbra/frames.h"
#include "umbra/vecmath.h"
#include "testutil.h"

#include <string.h>

/* Vallado, "Fundamentals of Astrodynamics and Applications" (4th ed.),
 * Example 3-15 (values also in Table 3-6): 2004-04-06 07:51:28.386009 UTC, dUT1 = -0.4399619 s,
 * xp = -0.140682", yp = 0.333309", LOD = 0.0015563 s. */
static void vallado_epoch(struct umb_time *t, struct umb_eop *eop)
{
	struct umb_utc_cal c = { 2004, 4, 6, 7, 51, 28.386009 };
	g_assert_cmpint(umb_time_from_utc(&c, -0.4399619, t, NULL), ==, UMB_OK);
	eop->xp_rad = -0.140682 * UMB_ARCSEC_RAD;
	eop->yp_rad = 0.333309 * UMB_ARCSEC_RAD;
	eop->lod_s = 0.0015563;
}

static const double r_itrf_km[3] = { -1033.4793830, 7901.2952754, 6380.3565958 };
static const double v_itrf_km_s[3] = { -3.225636520, -2.872451450, 5.531924446 };

/* ITRF -> GCRF.  Vallado's GCRF answer r = (5102.5089579, 6123.0114007,
 * 6378.1369282) km, v = (-4.743220157, 0.790536497, 5.533755727) km/s comes from
 * IAU-76/FK5 with the EOP nutation corrections ddpsi/ddeps; his IAU-2006 CIO
 * result differs from it by a few mm.  We use IAU 2006/2000A without dX, dY
 * (-0.000205", -0.000136": < 1 cm at this radius).  Tolerance 0.05 m in
 * position (about 1 mas at 11,000 km: the spread between the theories and
 * the book's printed 1e-6 km), 1e-5 m/s in velocity (1e-9 km/s printed). */
static void test_vallado_itrf_to_gcrf(void)
{
	static const double r_gcrf_km[3] = { 5102.5089579, 6123.0114007, 6378.1369282 };
	static const double v_gcrf_km_s[3] = { -4.743220157, 0.790536497, 5.533755727 };
	struct umb_time t;
	struct umb_eop eop = { 0 };
	double re[3], ve[3], ri[3], vi[3], wr = 0, wv = 0;
	vallado_epoch(&t, &eop);
	for (int k = 0; k < 3; k++) {
		re[k] = r_itrf_km[k] * 1e3;
		ve[k] = v_itrf_km_s[k] * 1e3;
	}
	umb_frames_itrf_to_gcrf(&t, &eop, re, ve, ri, vi);
	for (int k = 0; k < 3; k++) {
		umb_assert_abs(ri[k], r_gcrf_km[k] * 1e3, 0.05, "r_GCRF (m)");
		umb_assert_abs(vi[k], v_gcrf_km_s[k] * 1e3, 1e-5, "v_GCRF (m/s)");
		wr = fmax(wr, fabs(ri[k] - r_gcrf_km[k] * 1e3));
		wv = fmax(wv, fabs(vi[k] - v_gcrf_km_s[k] * 1e3));
	}
	g_test_message("VALIDATION|frames ITRF->GCRF position|Vallado Ex. 3-15|3|%.3g|0.05|m", wr);
	g_test_message("VALIDATION|frames ITRF->GCRF velocity|Vallado Ex. 3-15|3|%.3g|1e-5|m/s",
		       wv);

	/* and back: GCRF -> ITRF reproduces the ITRF input */
	double re2[3], ve2[3];
	umb_frames_gcrf_to_itrf(&t, &eop, ri, vi, re2, ve2);
	for (int k = 0; k < 3; k++) {
		umb_assert_abs(re2[k], re[k], 1e-6, "ITRF round trip (m)");
		umb_assert_abs(ve2[k], ve[k], 1e-9, "ITRF velocity round trip (m/s)");
	}
	/* the matrix path gives the same position */
	double m[3][3], c[3][3], m2[3][3], r3[3];
	umb_frames_dcm_ei(&t, &eop, m);
	umb_frames_c2i(&t, c);
	umb_frames_dcm_ei_from_c2i(c, &t, &eop, m2);
	umb_m3_mul_v3(r3, m, ri);
	for (int k = 0; k < 3; k++) {
		umb_assert_abs(r3[k], re[k], 1e-6, "dcm_ei r_i");
		for (int j = 0; j < 3; j++)
			umb_assert_abs(m2[k][j], m[k][j], 1e-15, "dcm from c2i");
	}
}

/* TEME: Vallado et al. (2006), "Revisiting Spacetrack Report #3", AIAA
 * 2006-6753, sec. on TEME, same epoch and EOP: r_TEME = (5094.18016210,
 * 6127.64465950, 6380.34453270) km, v_TEME = (-4.746131487, 0.785818041,
 * 5.531931288) km/s is the ITRF state above.  Tolerance 0.05 m and 1e-5 m/s
 * as above (the book's GMST82 and ours are the same formula; the residual is
 * the printed digits). */
static void test_vallado_teme(void)
{
	static const double r_teme_km[3] = { 5094.18016210, 6127.64465950, 6380.34453270 };
	static const double v_teme_km_s[3] = { -4.746131487, 0.785818041, 5.531931288 };
	struct umb_time t;
	struct umb_eop eop = { 0 };
	double rt[3], vt[3], re[3], ve[3], wr = 0, wv = 0;
	vallado_epoch(&t, &eop);
	for (int k = 0; k < 3; k++) {
		rt[k] = r_teme_km[k] * 1e3;
		vt[k] = v_teme_km_s[k] * 1e3;
	}
	umb_frames_teme_to_itrf(&t, &eop, rt, vt, re, ve);
	for (int k = 0; k < 3; k++) {
		umb_assert_abs(re[k], r_itrf_km[k] * 1e3, 0.05, "r_ITRF from TEME (m)");
		umb_assert_abs(ve[k], v_itrf_km_s[k] * 1e3, 1e-5, "v_ITRF from TEME (m/s)");
		wr = fmax(wr, fabs(re[k] - r_itrf_km[k] * 1e3));
		wv = fmax(wv, fabs(ve[k] - v_itrf_km_s[k] * 1e3));
	}
	g_test_message("VALIDATION|frames TEME->ITRF position|Vallado 2006 AIAA 2006-6753|3|%.3g|"
		       "0.05|m", wr);
	g_test_message("VALIDATION|frames TEME->ITRF velocity|Vallado 2006 AIAA 2006-6753|3|%.3g|"
		       "1e-5|m/s", wv);
	/* inverse and the GCRF path */
	double rt2[3], vt2[3], ri[3], vi[3];
	umb_frames_itrf_to_teme(&t, &eop, re, ve, rt2, vt2);
	umb_frames_teme_to_gcrf(&t, &eop, rt, vt, ri, vi);
	umb_frames_gcrf_to_teme(&t, &eop, ri, vi, rt, vt);
	for (int k = 0; k < 3; k++) {
		umb_assert_abs(rt2[k], r_teme_km[k] * 1e3, 1e-6, "TEME round trip");
		umb_assert_abs(vt2[k], v_teme_km_s[k] * 1e3, 1e-9, "TEME velocity round trip");
		umb_assert_abs(rt[k], r_teme_km[k] * 1e3, 1e-6, "TEME via GCRF round trip");
	}
}

/* WGS84: the equator/prime meridian point is (a, 0, 0) and the pole
 * (0, 0, b) with b = a (1 - f) = 6356752.314245 m (NIMA TR8350.2 Table 3.1,
 * printed to 1e-6 m); then random round trips. */
static void test_geodetic(void)
{
	double r[3], lat, lon, h;
	g_assert_cmpint(umb_geodetic_to_ecef(0, 0, 0, r, NULL), ==, UMB_OK);
	umb_assert_abs(r[0], 6378137.0, 1e-6, "equator x");
	g_assert_cmpint(umb_geodetic_to_ecef(M_PI / 2, 0.3, 100.0, r, NULL), ==, UMB_OK);
	umb_assert_abs(r[2], 6356752.314245 + 100.0, 1e-5, "pole z");
	umb_assert_abs(hypot(r[0], r[1]), 0.0, 1e-6, "pole xy");
	g_test_message("VALIDATION|frames WGS84 geodetic|NIMA TR8350.2 a and b|2|%.3g|1e-5|m",
		       fabs(r[2] - 6356752.314245 - 100.0));
	GRand *rnd = g_rand_new_with_seed(4);
	for (int k = 0; k < 200; k++) {
		double la = g_rand_double_range(rnd, -M_PI / 2, M_PI / 2);
		double lo = g_rand_double_range(rnd, -M_PI, M_PI);
		double hh = g_rand_double_range(rnd, -1000.0, 4e7);
		g_assert_cmpint(umb_geodetic_to_ecef(la, lo, hh, r, NULL), ==, UMB_OK);
		g_assert_cmpint(umb_ecef_to_geodetic(r, &lat, &lon, &h, NULL), ==, UMB_OK);
		/* eraGc2gd is iterative-free (Fukushima); 1e-10 rad = 0.6 mm */
		umb_assert_abs(lat, la, 1e-10, "latitude round trip");
		umb_assert_abs(remainder(lon - lo, 2 * M_PI), 0.0, 1e-12, "longitude round trip");
		umb_assert_abs(h, hh, 1e-6 * (1 + fabs(hh) / 1e7), "height round trip");
	}
	g_rand_free(rnd);
	/* bad input leaves the output untouched */
	double keep[3] = { 1, 2, 3 };
	struct umb_err e = { 0 };
	g_assert_cmpint(umb_geodetic_to_ecef(2.0, 0, 0, keep, &e), ==, UMB_ERR_RANGE);
	g_assert_nonnull(strstr(e.msg, "latitude"));
	g_assert_cmpint(umb_geodetic_to_ecef(NAN, 0, 0, keep, NULL), ==, UMB_ERR_INVALID);
	g_assert_cmpfloat(keep[0], ==, 1);
	double nanv[3] = { NAN, 0, 0 };
	g_assert_cmpint(umb_ecef_to_geodetic(nanv, &lat, &lon, &h, NULL), ==, UMB_ERR_INVALID);
}

/* RTN and LVLH of a circular equatorial orbit r = (R,0,0), v = (0,V,0):
 * RTN = identity; LVLH x = +y_i, y = -z_i, z = -x_i (the definitions). */
static void test_orbital_frames(void)
{
	const double r[3] = { 7e6, 0, 0 }, v[3] = { 0, 7.5e3, 0 };
	double m[3][3], l[3][3], keep[3][3] = { { 9 } };
	g_assert_cmpint(umb_frames_dcm_rtn_i(r, v, m, NULL), ==, UMB_OK);
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			umb_assert_abs(m[i][j], i == j ? 1.0 : 0.0, 1e-15, "RTN");
	g_assert_cmpint(umb_frames_dcm_lvlh_i(r, v, l, NULL), ==, UMB_OK);
	const double lx[3][3] = { { 0, 1, 0 }, { 0, 0, -1 }, { -1, 0, 0 } };
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			umb_assert_abs(l[i][j], lx[i][j], 1e-15, "LVLH");
	/* right-handed for a general state */
	const double r2[3] = { 1e6, -6e6, 2e6 }, v2[3] = { 3e3, 1e3, 6e3 };
	g_assert_cmpint(umb_frames_dcm_lvlh_i(r2, v2, l, NULL), ==, UMB_OK);
	double z[3];
	umb_v3_cross(z, l[0], l[1]);
	for (int k = 0; k < 3; k++)
		umb_assert_abs(z[k], l[2][k], 1e-15, "LVLH right-handed");
	/* degenerate: v parallel to r */
	const double vr[3] = { 1, 0, 0 };
	g_assert_cmpint(umb_frames_dcm_rtn_i(r, vr, keep, NULL), ==, UMB_ERR_INVALID);
	g_assert_cmpfloat(keep[0][0], ==, 9);
}

/* The ITRF velocity is the time derivative of the ITRF position of the same
 * inertial motion: central difference over +-0.5 s of a straight-line GCRF
 * trajectory (exact to O(dt^2): ~1e-6 m/s here).  Checks the sign and size
 * of the Earth-rotation term independently of the book example. */
static void test_velocity_derivative(void)
{
	struct umb_time t, tm, tp;
	struct umb_eop eop = { 0 };
	const double r_i[3] = { -4.1e6, 5.2e6, 1.9e6 }, v_i[3] = { -3.1e3, -4.4e3, 5.6e3 };
	double re[3], ve[3], rm[3], rp[3], a[3], b[3];
	vallado_epoch(&t, &eop);
	tm = t;
	tp = t;
	g_assert_cmpint(umb_time_add_seconds(&tm, -0.5, NULL), ==, UMB_OK);
	g_assert_cmpint(umb_time_add_seconds(&tp, 0.5, NULL), ==, UMB_OK);
	umb_frames_gcrf_to_itrf(&t, &eop, r_i, v_i, re, ve);
	umb_v3_axpy(a, r_i, -0.5, v_i);
	umb_v3_axpy(b, r_i, 0.5, v_i);
	umb_frames_gcrf_to_itrf(&tm, &eop, a, NULL, rm, NULL);
	umb_frames_gcrf_to_itrf(&tp, &eop, b, NULL, rp, NULL);
	for (int k = 0; k < 3; k++)
		umb_assert_abs(ve[k], rp[k] - rm[k], 1e-4, "v_e vs d r_e / dt (m/s)");
	/* TEME velocity likewise */
	double vt[3], rt[3], rtm[3], rtp[3];
	umb_frames_gcrf_to_teme(&t, &eop, r_i, v_i, rt, vt);
	umb_frames_gcrf_to_teme(&tm, &eop, a, NULL, rtm, NULL);
	umb_frames_gcrf_to_teme(&tp, &eop, b, NULL, rtp, NULL);
	for (int k = 0; k < 3; k++)
		umb_assert_abs(vt[k], rtp[k] - rtm[k], 1e-4, "v_teme vs d r_teme / dt (m/s)");
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/frames/vallado/itrf-to-gcrf", test_vallado_itrf_to_gcrf);
	g_test_add_func("/frames/vallado/teme", test_vallado_teme);
	g_test_add_func("/frames/geodetic", test_geodetic);
	g_test_add_func("/frames/orbital", test_orbital_frames);
	g_test_add_func("/frames/velocity-derivative", test_velocity_derivative);
	return g_test_run();
}
