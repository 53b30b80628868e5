/* JB2008 density model (lib/rt/jb2008.c) against the model's published
 * outputs and its own properties:
 *  - the 12 classic JB2008 test cases (every input explicit; the reference
 *    densities are the JB2008 reference code's, as quoted with 8 digits in
 *    Orekit's JB2008Test.java "testLegacy", Apache-2.0, numbers only), and
 *    the code's printed temperatures of the same cases (0.1 K, Orekit's
 *    2016 JB2008Test tInfRef / tAltRef);
 *  - the direct call at 91 km (all inputs explicit) and the 13-point
 *    altitude profile 91-2300 km (Orekit "testAltitude"), both with the
 *    reference run's own inputs (reconstructed; they round to the published
 *    ones) and as umbra env jb2008 computes them (Meeus Sun, GCRF);
 *  - density decreasing with height and continuous across the model's
 *    internal seams (105, 120, 200, 240, 300, 500, 600, 800, 1000, 1500 km);
 *  - the inputs' errors (height below 90 km, a negative index, NaN). */
#include <math.h>
#include <string.h>

#include <glib.h>

#include "umbra/ephem.h"
#include "umbra/frames.h"
#include "umbra/jb2008.h"
#include "umbra/nrlmsise.h"
#include "umbra/time.h"
#include "testutil.h"
#include "test-jb2008-ref.h"

/* case, D1950 day, fraction, Sun RA (rad), Sun Dec (rad), longitude (deg),
 * latitude (deg), height (km), F10 F10B S10 S10B M10 M10B Y10 Y10B, dTc (K),
 * rho (kg/m^3).  The point's right ascension is the Greenwich angle of the
 * JB2008 test driver plus the longitude. */
static const double legacy[12][18] = {
	{ 1, 20035, 0.00454861111, 3.8826, -0.2847, 73.46, -85.24, 398.91, 128.80, 105.60, 103.50, 103.80, 110.90, 106.90, 127.90, 112.90, 3., 0.18730056e-11 },
	{ 2, 20035, 0.50362, 3.8914, -0.2873, 218.68, -18.65, 376.75, 128.80, 105.60, 103.50, 103.80, 110.90, 106.90, 127.90, 112.90, 80., 0.25650339e-11 },
	{ 3, 20036, 0.00468, 3.9001, -0.2898, 34.55, 37.71, 373.45, 129.60, 105.60, 110.20, 103.80, 115.60, 106.90, 125.90, 112.90, 240., 0.57428913e-11 },
	{ 4, 20036, 0.50375, 3.9089, -0.2923, 46.25, 74.36, 380.61, 129.60, 105.60, 110.20, 103.80, 115.60, 106.90, 125.90, 112.90, 307., 0.83266893e-11 },
	{ 5, 20037, 0., 3.9176, -0.2948, 216.56, -8.85, 374.03, 124.10, 105.60, 109.40, 103.80, 110.00, 106.90, 127.70, 113.00, 132., 0.82238726e-11 },
	{ 6, 20037, 0.50556, 3.9265, -0.2973, 32.00, -39.64, 385.05, 124.10, 105.60, 109.40, 103.80, 110.00, 106.90, 127.70, 113.00, 40., 0.48686457e-11 },
	{ 7, 20038, 0.00088, 3.9352, -0.2998, 38.83, -51.93, 389.83, 140.90, 105.60, 108.60, 103.70, 110.00, 107.00, 125.60, 113.20, 327., 0.67210914e-11 },
	{ 8, 20038, 0.50644, 3.9441, -0.3022, 213.67, -21.25, 376.98, 140.90, 105.60, 108.60, 103.70, 110.00, 107.00, 125.60, 113.20, 327., 0.74215571e-11 },
	{ 9, 20039, 0.00543, 3.9529, -0.3046, 29.37, 46.43, 374.56, 104.60, 105.70, 107.40, 103.70, 106.90, 107.10, 126.60, 113.20, 118., 0.31821075e-11 },
	{ 10, 20039, 0.50450, 3.9618, -0.3070, 38.12, 65.97, 378.97, 104.60, 105.70, 107.40, 103.70, 106.90, 107.10, 126.60, 113.20, 25., 0.29553578e-11 },
	{ 11, 20040, 0., 3.9706, -0.3094, 211.78, -21.31, 377.76, 94.90, 105.90, 110.90, 103.70, 102.20, 107.10, 126.80, 113.30, 85., 0.64122627e-11 },
	{ 12, 20040, 0.50556, 3.9795, -0.3117, 26.64, -51.87, 390.09, 94.90, 105.90, 110.90, 103.70, 102.20, 107.10, 126.80, 113.30, 251., 0.79559727e-11 },
};

/* SET's printed TEMP(1) (= Tc (1 + 0.31 D) + dTc, without the local
 * correction) and TEMP(2) (temperature at the point) of the 12 cases, K. */
static const double legacy_tinf[12] = { 867.4, 833.7, 1002.1, 1159.4, 1115.7, 1015.3,
					1140.6, 1098.5, 867.9, 876.6, 1062.3, 1204.7 };
static const double legacy_talt[12] = { 857.5, 831.1, 995.0, 1148.3, 1105.7, 1008.8,
					1128.9, 1089.9, 864.7, 868.3, 1050.7, 1191.3 };

/* The reference run's own inputs.  The published inputs are rounded: the
 * times to 1e-5 day (0.43 s), the Sun's right ascension and declination to
 * 1e-4 rad.  The run behind them used whole seconds of UTC (the clocks of
 * the altitude profile below: 00:06:33, 12:05:13, ...) and the Sun of SET's
 * driver, the Astronomical Almanac's low-precision formula (section C,
 * "Low precision formulas for the Sun", 0.01 deg 1950-2050), unrounded.
 * The tests check that both reconstructions round to the published
 * numbers, so they cannot be chosen to fit. */
static const int legacy_clock_s[12] = { 393, 43513, 404, 43524, 0, 43680, 76, 43756, 469, 43589, 0, 43680 };

static struct umb_jb2008_out legacy_eval(int k, double d1950, double sun_ra, double sun_dec)
{
	const double *c = legacy[k];
	struct umb_jb2008_point p = { d1950 + 33281.0, sun_ra, sun_dec, driver_theta(d1950) + c[5] * G_PI / 180,
				      c[6] * G_PI / 180, c[7] };
	struct umb_jb2008_indices ix = { c[8], c[9], c[10], c[11], c[12], c[13], c[14], c[15], c[16] };
	struct umb_jb2008_out o;
	struct umb_err err = { 0 };
	g_assert_cmpint(umb_jb2008_eval(&p, &ix, &o, &err), ==, UMB_OK);
	return o;
}

static void test_legacy(void)
{
	double worst = 0, worst_listed = 0, worst_t = 0;
	for (int k = 0; k < 12; k++) {
		const double *c = legacy[k];
		/* the reconstruction rounds to the published inputs */
		double frac = legacy_clock_s[k] / 86400.0, sun_ra, sun_dec;
		g_assert_true(fabs(frac - c[2]) <= 5e-6);
		almanac_sun(c[1] + frac + 33281.0, &sun_ra, &sun_dec);
		g_assert_true(fabs(sun_ra - c[3]) <= 5e-5 && fabs(sun_dec - c[4]) <= 5e-5);

		struct umb_jb2008_out o = legacy_eval(k, c[1] + frac, sun_ra, sun_dec);
		double rel = o.rho_kg_m3 / c[17] - 1;
		struct umb_jb2008_out ol = legacy_eval(k, c[1] + c[2], c[3], c[4]);
		double rel_listed = ol.rho_kg_m3 / c[17] - 1;
		g_test_message("classic case %2d: rho %.8e, reference %.8e, %+.2e rel (published rounded inputs: %+.2e)",
			       k + 1, o.rho_kg_m3, c[17], rel, rel_listed);
		worst = fmax(worst, fabs(rel));
		worst_listed = fmax(worst_listed, fabs(rel_listed));
		/* Measured per case (1..12): +4.6e-8, +2.2e-8, -5.1e-8, -5.8e-8, +1.8e-8,
		 * +3.5e-8, +7.0e-9, -2.1e-9, -6.0e-8, -8.7e-8, -1.5e-10, +3.4e-9: the
		 * 8-digit references' rounding (up to 2.7e-8), the reference code's pi/2
		 * rounded to 1.5707963 in its temperature profile (up to ~5e-8; not
		 * copied here) and the driver's Sun constants held in single precision
		 * (with them 5.8e-8 at worst).  2e-7: those and a margin; the issue
		 * asks 1e-6. */
		umb_assert_rel(o.rho_kg_m3, c[17], 2e-7, "JB2008 classic case density");
		/* With the published (rounded) inputs the same model is up to 1.47e-5
		 * off (cases 1, 4, 7, 10, 12): the rounding of the Sun's declination
		 * (5e-5 rad moves rho by up to 3.4e-5 here) and of the times. */
		umb_assert_rel(ol.rho_kg_m3, c[17], 1.6e-5, "JB2008 classic case density, rounded inputs");
		/* SET prints 0.1 K: the exact values round to the printed ones */
		double t1 = o.t_exo_K - o.dtc_local_K;
		worst_t = fmax(worst_t, fmax(fabs(t1 - legacy_tinf[k]), fabs(o.t_K - legacy_talt[k])));
		umb_assert_abs(t1, legacy_tinf[k], 0.05, "JB2008 classic case TEMP(1)");
		umb_assert_abs(o.t_K, legacy_talt[k], 0.05, "JB2008 classic case TEMP(2)");
	}
	g_test_message("VALIDATION|JB2008 density, all inputs explicit (the reference run's whole-second UTC and Almanac Sun, which round to the published inputs)|JB2008 reference code's 12 classic cases (Orekit testLegacy, 8 digits)|12|%.2e|2e-07|rel",
		       worst);
	g_test_message("VALIDATION|JB2008 density from the published rounded inputs (Sun 1e-4 rad, time 1e-5 d)|JB2008 reference code's 12 classic cases (Orekit testLegacy, 8 digits)|12|%.2e|1.6e-05|rel",
		       worst_listed);
	g_test_message("VALIDATION|JB2008 temperatures T_inf, T(z)|JB2008 reference code's 12 classic cases (printed to 0.1 K)|24|%.3f|0.05|abs K",
		       worst_t);
}

/* Orekit "testDensityWithLocalSolarActivityData": the direct call at 91 km,
 * every input explicit.  Below 105 km only the barometric integration, the
 * semiannual and the seasonal-latitudinal terms act (the latter -3.05 %
 * here: without it the model was 3.2 % high; with Jacchia's argon fraction
 * 9.343e-3 instead of the reference code's 9.340e-3, 4.8e-6 high).
 * Measured 4.0e-7: Orekit's epoch for this call is the first profile
 * point's clock 00:06:33 read as TT, the reference run read it as UTC
 * (64.184 s later, which moves the seasonal-latitudinal phase); at the
 * reference run's epoch the same point is within 2.1e-9 (the profile test
 * below).  5e-7: that and a margin. */
static void test_direct_91km(void)
{
	struct umb_jb2008_point p = { 52951.003805740744, 3.046653643566772, -0.285987757544287, 1.28211886851503,
				      -1.4877186543999, 91.0 };
	struct umb_jb2008_indices ix = { 91.00, 137.10, 108.80, 123.80, 116.70, 128.50, 168.00, 138.60, 43. };
	struct umb_jb2008_out o;
	g_assert_cmpint(umb_jb2008_eval(&p, &ix, &o, NULL), ==, UMB_OK);
	double rel = fabs(o.rho_kg_m3 / 0.27945654e-05 - 1);
	g_test_message("91 km: %.8e vs 2.7945654e-06 (%.2e rel), seasonal-latitudinal %.5f (log10)", o.rho_kg_m3,
		       rel, o.seasonal_lat_log10);
	umb_assert_rel(o.rho_kg_m3, 0.27945654e-05, 5e-7, "JB2008 91 km direct call");
	g_assert_true(o.seasonal_lat_log10 < -0.013 && o.seasonal_lat_log10 > -0.014);
	g_test_message("VALIDATION|JB2008 density at 91 km, all inputs explicit|JB2008 reference code (Orekit testDensityWithLocalSolarActivityData, its epoch 64.184 s before the reference run's)|1|%.2e|5e-07|rel",
		       rel);
}

/* Orekit "testAltitude": 13 geodetic points at 2003 days 312-317, indices
 * given, references from the JB2008 reference code's run.  Two checks:
 *  - the reference run's own inputs: its clock read as UTC (Orekit reads it
 *    as TT; with TT the densities are up to 2.8e-4 off), the Sun of SET's
 *    driver (almanac_sun), the point's right ascension = the driver's
 *    Greenwich angle + longitude, the geodetic latitude as given.  Measured
 *    per point 91..2300 km: +2.1e-9, -5.2e-9, -2.7e-8, -3.0e-10, -3.7e-9,
 *    +1.3e-10, +2.4e-8, +4.1e-8, -1.2e-8, -5.4e-8, -8.2e-8, -1.8e-8,
 *    -1.5e-8 (tolerance 2e-7, the causes as for the classic cases), and the
 *    printed TEMP(1) (0.01 K) reproduced within its rounding (0.0048 K);
 *  - as umbra env jb2008 does it, given the reference run's UTC: the Meeus
 *    Sun and the GCRF vectors (umb_jb2008_point_from_vectors turns them to
 *    the mean equator and equinox of date).  The Sun model differs from the
 *    driver's by ~1e-4 rad: measured 91-150 km within 6.1e-7 (tolerance
 *    2e-6), 220-2300 km within 3.2e-5 (tolerance 6e-5; 3.1e-4 before the
 *    rotation to the equator of date, when the Sun's declination was
 *    GCRF's). */
struct alt_case {
	int doy, hh, mm, ss;
	double lat, lon, alt, in[9], rho;
};
static const struct alt_case alt_cases[13] = {
	{ 312, 0, 6, 33, -85.24, 73.46, 91.0, { 91.00, 137.10, 108.80, 123.80, 116.70, 128.50, 168.00, 138.60, 43 }, 0.27945654e-05 },
	{ 312, 12, 5, 13, -18.65, 218.68, 110.0, { 91.00, 137.10, 108.80, 123.80, 116.70, 128.50, 168.00, 138.60, 30 }, 0.94115202e-07 },
	{ 312, 18, 45, 3, -68.05, 145.28, 122.0, { 91.00, 137.10, 108.80, 123.80, 116.70, 128.50, 168.00, 138.60, 67 }, 0.15025977e-07 },
	{ 313, 0, 6, 44, 37.71, 34.55, 150.0, { 92.70, 136.90, 104.20, 123.70, 109.60, 128.00, 147.90, 138.40, 90 }, 0.21128330e-08 },
	{ 313, 12, 5, 24, 74.36, 46.25, 220.0, { 92.70, 136.90, 104.20, 123.70, 109.60, 128.00, 147.90, 138.40, 87 }, 0.15227435e-09 },
	{ 314, 0, 0, 0, -8.85, 216.56, 270.0, { 93.00, 136.80, 102.60, 123.60, 100.20, 127.70, 131.60, 138.10, 115 }, 0.54609767e-10 },
	{ 314, 12, 8, 0, -39.64, 32.00, 400.0, { 93.00, 136.80, 102.60, 123.60, 100.20, 127.70, 131.60, 138.10, 114 }, 0.45899746e-11 },
	{ 315, 0, 1, 16, -51.93, 38.83, 550.0, { 94.60, 136.70, 100.30, 123.50, 97.00, 127.60, 122.60, 137.90, 106 }, 0.14922800e-12 },
	{ 315, 12, 9, 16, -21.25, 213.67, 700.0, { 94.60, 136.70, 100.30, 123.50, 97.00, 127.60, 122.60, 137.90, 148 }, 0.17392987e-13 },
	{ 316, 0, 7, 49, 46.43, 29.37, 900.0, { 95.60, 136.70, 99.50, 123.50, 95.40, 127.60, 114.30, 137.90, 148 }, 0.35250121e-14 },
	{ 316, 12, 6, 29, 65.97, 38.12, 1200.0, { 95.60, 136.70, 99.50, 123.50, 95.40, 127.60, 114.30, 137.90, 105 }, 0.13482414e-14 },
	{ 317, 0, 0, 0, -21.31, 211.78, 1700.0, { 98.70, 136.90, 101.20, 123.60, 95.40, 127.70, 112.70, 137.80, 146 }, 0.77684879e-15 },
	{ 317, 12, 8, 0, -51.87, 26.64, 2300.0, { 98.70, 136.90, 101.20, 123.60, 95.40, 127.70, 112.70, 137.80, 119 }, 0.19900569e-15 },
};

/* SET's printed TEMP(1) (T_inf without the local correction, 0.01 K) of the
 * reference run of the 13 points (Orekit's 2016 JB2008Test tInfRef). */
static const double alt_tinf[13] = { 955.24, 825.33, 941.87, 860.71, 948.95, 1104.19, 1094.84,
				     913.21, 913.36, 902.48, 961.74, 1130.35, 1079.56 };

static void test_altitude_profile(void)
{
	double worst_lo = 0, worst_hi = 0, worst_ref = 0, worst_t = 0;
	for (int c = 0; c < 13; c++) {
		const struct alt_case *r = &alt_cases[c];
		struct umb_jb2008_indices ix = { r->in[0], r->in[1], r->in[2], r->in[3], r->in[4], r->in[5], r->in[6],
						 r->in[7], r->in[8] };
		double clock_s = r->hh * 3600.0 + r->mm * 60.0 + r->ss;

		/* the reference run: 2003-01-01 0h UTC = MJD 52640 */
		double mjd = 52640.0 + (r->doy - 1) + clock_s / 86400.0, sun_ra, sun_dec;
		almanac_sun(mjd, &sun_ra, &sun_dec);
		struct umb_jb2008_point pr = { mjd, sun_ra, sun_dec, driver_theta(mjd - 33281.0) + r->lon * G_PI / 180,
					       r->lat * G_PI / 180, r->alt };
		struct umb_jb2008_out oref;
		g_assert_cmpint(umb_jb2008_eval(&pr, &ix, &oref, NULL), ==, UMB_OK);
		double rel_ref = oref.rho_kg_m3 / r->rho - 1;
		worst_ref = fmax(worst_ref, fabs(rel_ref));
		worst_t = fmax(worst_t, fabs(oref.t_exo_K - oref.dtc_local_K - alt_tinf[c]));
		umb_assert_rel(oref.rho_kg_m3, r->rho, 2e-7, "JB2008 profile, the reference run's inputs");
		umb_assert_abs(oref.t_exo_K - oref.dtc_local_K, alt_tinf[c], 0.005, "JB2008 profile TEMP(1)");

		/* as umbra env jb2008 (given the reference run's UTC) */
		struct umb_utc_cal cal = { 2003, 1, 1, 0, 0, 0.0 };
		struct umb_time t;
		g_assert_cmpint(umb_time_from_utc(&cal, 0, &t, NULL), ==, UMB_OK);
		g_assert_cmpint(umb_time_add_seconds(&t, (r->doy - 1) * 86400.0 + clock_s, NULL), ==, UMB_OK);
		double r_e[3], r_i[3], r_s[3];
		g_assert_cmpint(umb_geodetic_to_ecef(r->lat * G_PI / 180, r->lon * G_PI / 180, r->alt * 1e3, r_e, NULL),
				==, UMB_OK);
		umb_frames_itrf_to_gcrf(&t, NULL, r_e, NULL, r_i, NULL);
		g_assert_cmpint(umb_sun_pos_gcrf(t.tt[0], t.tt[1], r_s, NULL), ==, UMB_OK);
		struct umb_jb2008_point p;
		g_assert_cmpint(umb_jb2008_point_from_vectors(umb_time_mjd(t.utc), r_s, r_i, r->lat * G_PI / 180, r->alt,
							    &p, NULL), ==, UMB_OK);
		struct umb_jb2008_out o;
		g_assert_cmpint(umb_jb2008_eval(&p, &ix, &o, NULL), ==, UMB_OK);
		double rel = o.rho_kg_m3 / r->rho - 1;
		g_test_message("altitude %6.0f km: reference run's inputs %.8e vs %.8e (%+.2e rel); Meeus Sun %+.2e",
			       r->alt, oref.rho_kg_m3, r->rho, rel_ref, rel);
		if (r->alt < 200) {
			worst_lo = fmax(worst_lo, fabs(rel));
			umb_assert_rel(o.rho_kg_m3, r->rho, 2e-6, "JB2008 profile 91-150 km (Meeus Sun)");
		} else {
			worst_hi = fmax(worst_hi, fabs(rel));
			umb_assert_rel(o.rho_kg_m3, r->rho, 6e-5, "JB2008 profile 220-2300 km (Meeus Sun)");
		}
	}
	g_test_message("VALIDATION|JB2008 density profile 91-2300 km, the reference run's inputs (UTC clock, Almanac Sun)|JB2008 reference code via Orekit testAltitude (13 points)|13|%.2e|2e-07|rel",
		       worst_ref);
	g_test_message("VALIDATION|JB2008 TEMP(1) of the profile, the reference run's inputs|JB2008 reference code via Orekit testAltitude (printed to 0.01 K)|13|%.4f|0.005|abs K",
		       worst_t);
	g_test_message("VALIDATION|JB2008 density profile 91-150 km as umbra env jb2008 (Meeus Sun, GCRF to mean of date)|JB2008 reference code via Orekit testAltitude (4 points)|4|%.2e|2e-06|rel",
		       worst_lo);
	g_test_message("VALIDATION|JB2008 density profile 220-2300 km as umbra env jb2008 (Meeus Sun, GCRF to mean of date)|JB2008 reference code via Orekit testAltitude (9 points)|9|%.2e|6e-05|rel",
		       worst_hi);
}

static struct umb_jb2008_out at(double z_km, double f10, double dtc, double lst_h, double lat_deg, double doy)
{
	struct umb_jb2008_point p = { 60310.0 + doy - 1, 0.0, 0.2, (lst_h - 12.0) * G_PI / 12, lat_deg * G_PI / 180,
				      z_km };
	struct umb_jb2008_indices ix = { f10, f10 * 0.98, f10 * 0.9, f10 * 0.88, f10 * 0.95, f10 * 0.93,
					 f10 * 1.05, f10, dtc };
	struct umb_jb2008_out o;
	struct umb_err err = { 0 };
	g_assert_cmpint(umb_jb2008_eval(&p, &ix, &o, &err), ==, UMB_OK);
	return o;
}

/* Density falls with height over 90..2500 km (steps of 0.5 km), temperature
 * rises towards T_inf; across each internal seam the density changes by no
 * more than the smooth neighbours' change (continuity). */
static void test_profile(void)
{
	const double f10s[] = { 70, 150, 250 }, dtcs[] = { 0, 150, 400 }, lsts[] = { 3, 14 }, lats[] = { -60, 10, 80 };
	int n = 0;
	for (int a = 0; a < 3; a++)
		for (int b = 0; b < 2; b++)
			for (int c = 0; c < 3; c++) {
				double prev = INFINITY, prev_t = 0;
				for (double z = 90; z <= 2500; z += 0.5) {
					struct umb_jb2008_out o = at(z, f10s[a], dtcs[a], lsts[b], lats[c], 100);
					if (!(o.rho_kg_m3 < prev))
						g_error("density not decreasing at %g km (F10 %g, LST %g, lat %g)", z,
							f10s[a], lsts[b], lats[c]);
					g_assert_true(o.t_K <= o.t_exo_K + 1e-9 && o.t_K >= 183.0 - 1e-9);
					if (z <= 120)
						g_assert_true(o.t_K >= prev_t - 1e-9);
					prev = o.rho_kg_m3;
					prev_t = o.t_K;
					n++;
				}
			}
	/* seams: relative jump over +-1e-7 km against the slope's share */
	const double seams[] = { 105, 120, 200, 240, 300, 500, 600, 800, 1000, 1500 };
	double worst = 0;
	for (size_t s = 0; s < G_N_ELEMENTS(seams); s++)
		for (int a = 0; a < 3; a++) {
			double z = seams[s], h = 1e-7;
			double lo = at(z - h, f10s[a], dtcs[a], 14, 10, 200).rho_kg_m3;
			double hi = at(z + h, f10s[a], dtcs[a], 14, 10, 200).rho_kg_m3;
			double rel = fabs(hi / lo - 1);
			if (rel > worst)
				worst = rel;
			/* the local scale height is > 5 km: 2e-7 km moves rho by < 4e-8; the
			 * integration grid changes at 105 and 500 km (Boole panels, ~1e-9) */
			if (rel > 1e-7)
				g_error("JB2008 density jumps by %.3g at %g km (F10 %g)", rel, z, f10s[a]);
		}
	g_test_message("VALIDATION|JB2008 continuity at the internal seams|relative density jump at 105..1500 km, 2e-7 km apart|30|%.2e|1e-07|rel",
		       worst);
	g_assert_cmpint(n, >, 1000);
}

/* atmosphere = auto: the blend of NRLMSISE-00 and JB2008 over 115..125 km.
 * The weight: 0 / 1 outside, 1/2 at 120 km, monotonic, flat at both ends.
 * The density: in 12 cases (4 days / places / local times x F10 70, 150,
 * 250 with Ap 4, 15, 50 and dTc 0, 40, 150; all JB2008 solar indices =
 * F10) JB2008 / NRLMSISE-00 at 120 km is measured (the jump the unblended
 * switch had), and the blended density is continuous: across 115, 120 and
 * 125 km its ratio over +-1e-9 km is 1 within 1e-9 (the profiles' own
 * slope moves it by ~2e-10), and on a 0.01 km grid over 114..126 km no
 * step changes ln rho by more than the steeper model's step plus the
 * blend's share |ln(JB/MSIS)| max(w') 0.01 km. */
static double msis_rho(int doy, double lat, double lst, double z, double f10, double ap)
{
	struct umb_nrlmsise m;
	umb_nrlmsise_init(&m);
	struct umb_nrlmsise_input in = { 0 };
	in.doy = doy;
	in.ut_s = 43200;
	in.alt_km = z;
	in.lat_deg = lat;
	in.lon_deg = (lst - 12.0) * 15.0;
	in.lst_h = lst;
	in.f107 = in.f107a = f10;
	in.ap = ap;
	struct umb_nrlmsise_output o;
	g_assert_cmpint(umb_nrlmsise_eval(&m, &in, &o, NULL), ==, UMB_OK);
	return o.rho_eff_kg_m3;
}

static double jb_rho(int doy, double lat, double lst, double z, double f10, double dtc)
{
	struct umb_jb2008_point p = { 60310.5 + doy - 1, 0.0, 0.2, (lst - 12.0) * G_PI / 12, lat * G_PI / 180, z };
	struct umb_jb2008_indices ix = { f10, f10, f10, f10, f10, f10, f10, f10, dtc };
	struct umb_jb2008_out o;
	g_assert_cmpint(umb_jb2008_eval(&p, &ix, &o, NULL), ==, UMB_OK);
	return o.rho_kg_m3;
}

static void test_auto_blend(void)
{
	g_assert_cmpfloat(umb_jb2008_auto_weight(90), ==, 0);
	g_assert_cmpfloat(umb_jb2008_auto_weight(115), ==, 0);
	g_assert_cmpfloat(umb_jb2008_auto_weight(120), ==, 0.5);
	g_assert_cmpfloat(umb_jb2008_auto_weight(125), ==, 1);
	g_assert_cmpfloat(umb_jb2008_auto_weight(400), ==, 1);
	double prev = 0;
	for (double z = 114; z <= 126; z += 0.01) {
		double w = umb_jb2008_auto_weight(z);
		g_assert_true(w >= prev && w >= 0 && w <= 1);
		prev = w;
	}
	/* flat at the ends: w(115 + h) = 3 (h/10)^2 - ... ~ 3e-8 for h = 1e-3 */
	g_assert_true(umb_jb2008_auto_weight(115.001) < 4e-8 && 1 - umb_jb2008_auto_weight(124.999) < 4e-8);
	g_assert_true(umb_jb2008_auto_blend(110, 2.0, 3.0) == 2.0 && umb_jb2008_auto_blend(130, 2.0, 3.0) == 3.0);
	umb_assert_rel(umb_jb2008_auto_blend(120, 2.0, 8.0), 4.0, 1e-15, "geometric mean at 120 km");

	static const int doys[4] = { 15, 100, 200, 300 };
	static const double lats[4] = { -60, 0, 35, 75 }, lsts[4] = { 3, 9, 15, 21 };
	static const double f10s[3] = { 70, 150, 250 }, aps[3] = { 4, 15, 50 }, dtcs[3] = { 0, 40, 150 };
	double ratio_min = INFINITY, ratio_max = 0, worst_jump = 0, worst_step = 0;
	for (int c = 0; c < 4; c++)
		for (int a = 0; a < 3; a++) {
			double r = jb_rho(doys[c], lats[c], lsts[c], 120, f10s[a], dtcs[a]) /
				   msis_rho(doys[c], lats[c], lsts[c], 120, f10s[a], aps[a]);
			ratio_min = fmin(ratio_min, r);
			ratio_max = fmax(ratio_max, r);
			const double seams[3] = { 115, 120, 125 };
			for (int k = 0; k < 3; k++) {
				double z = seams[k], h = 1e-9;
				double lo = umb_jb2008_auto_blend(z - h, msis_rho(doys[c], lats[c], lsts[c], z - h, f10s[a], aps[a]),
								  jb_rho(doys[c], lats[c], lsts[c], z - h, f10s[a], dtcs[a]));
				double hi = umb_jb2008_auto_blend(z + h, msis_rho(doys[c], lats[c], lsts[c], z + h, f10s[a], aps[a]),
								  jb_rho(doys[c], lats[c], lsts[c], z + h, f10s[a], dtcs[a]));
				worst_jump = fmax(worst_jump, fabs(hi / lo - 1));
				if (!(fabs(hi / lo - 1) <= 1e-9))
					g_error("auto density jumps by %.3g at %g km (case %d, F10 %g)", hi / lo - 1, z, c, f10s[a]);
			}
			double pm = 0, pj = 0, pb = 0;
			for (int i = 0; i <= 1200; i++) {
				double z = 114 + 0.01 * i;
				double m = log(msis_rho(doys[c], lats[c], lsts[c], z, f10s[a], aps[a]));
				double j = log(jb_rho(doys[c], lats[c], lsts[c], z, f10s[a], dtcs[a]));
				double b = log(umb_jb2008_auto_blend(z, exp(m), exp(j)));
				if (i > 0) {
					/* max w' = 1.5 / 10 km */
					double bound = fmax(fabs(m - pm), fabs(j - pj)) +
						       fmax(fabs(j - m), fabs(pj - pm)) * 0.15 * 0.01 + 1e-12;
					worst_step = fmax(worst_step, fabs(b - pb) / bound);
					if (!(fabs(b - pb) <= bound))
						g_error("auto: ln rho steps by %.3g at %g km (bound %.3g)", b - pb, z, bound);
				}
				pm = m;
				pj = j;
				pb = b;
			}
		}
	g_test_message("auto: JB2008 / NRLMSISE-00 at 120 km %.3f .. %.3f (the jump without the blend); "
		       "blended: jump %.2e, worst grid step %.3f of its bound", ratio_min, ratio_max, worst_jump, worst_step);
	g_test_message("VALIDATION|atmosphere = auto, continuity of the NRLMSISE-00/JB2008 blend|density ratio over +-1e-9 km at 115, 120, 125 km (12 solar/geomagnetic cases)|36|%.2e|1e-09|rel",
		       worst_jump);
}

static void test_errors(void)
{
	struct umb_jb2008_point p = { 60310.0, 0.0, 0.2, 0.0, 0.0, 89.0 };
	struct umb_jb2008_indices ix = { 100, 100, 100, 100, 100, 100, 100, 100, 0 };
	struct umb_jb2008_out o;
	memset(&o, 0x55, sizeof o);
	unsigned char before[sizeof o];
	memcpy(before, &o, sizeof o);
	struct umb_err err = { 0 };
	g_assert_cmpint(umb_jb2008_eval(&p, &ix, &o, &err), ==, UMB_ERR_RANGE);
	g_assert_nonnull(strstr(err.msg, "89 km"));
	g_assert_true(memcmp(before, &o, sizeof o) == 0);
	p.alt_km = 400;
	ix.s10 = -1;
	g_assert_cmpint(umb_jb2008_eval(&p, &ix, &o, &err), ==, UMB_ERR_INVALID);
	g_assert_nonnull(strstr(err.msg, "S10"));
	ix.s10 = 100;
	p.lat_rad = NAN;
	g_assert_cmpint(umb_jb2008_eval(&p, &ix, &o, &err), ==, UMB_ERR_INVALID);
	g_assert_nonnull(strstr(err.msg, "latitude"));
	p.lat_rad = 0;
	p.alt_km = 2600;
	g_assert_cmpint(umb_jb2008_eval(&p, &ix, &o, &err), ==, UMB_ERR_RANGE);
	g_assert_true(memcmp(before, &o, sizeof o) == 0);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/jb2008/legacy", test_legacy);
	g_test_add_func("/jb2008/direct-91km", test_direct_91km);
	g_test_add_func("/jb2008/altitude-profile", test_altitude_profile);
	g_test_add_func("/jb2008/auto-blend", test_auto_blend);
	g_test_add_func("/jb2008/profile", test_profile);
	g_test_add_func("/jb2008/errors", test_errors);
	return g_test_run();
}
