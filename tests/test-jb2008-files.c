/* JB2008 index readers on SET's real SOLFSMY.TXT and DTCFILE.TXT.  These
 * files are restricted (SET licence: internal development only) and are not
 * in the tree: the test reads them from UMBRA_JB2008_DIR (default
 * /work/shared/data/atmosphere/jb2008, see that folder's PROVENANCE) and is
 * skipped (exit 77) where they are absent.
 *
 * Known answer: the inputs of the 13 "testAltitude" cases of Orekit's
 * JB2008Test.java (CS-SI/Orekit, Apache-2.0; numbers quoted in
 * orekit_jb2008_reference_cases.txt section C), which Orekit took from these
 * files with the JB2008 lags.  F10 .. Y10B must agree exactly (the files
 * print one decimal and the 2003 rows are unchanged between releases);
 * Orekit lists dTc rounded to whole K, so dTc within 0.5 K (it is the linear
 * interpolation between the hourly values, which that rounding confirms:
 * the hour's own value would miss cases 1, 3, 4, 5, 7, 8 and 13). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <glib.h>

#include "umbra/ephem.h"
#include "umbra/frames.h"
#include "umbra/jb2008.h"
#include "umbra/time.h"
#include "test-jb2008-ref.h"

/* half a unit of the reference's 5th digit */
#define DRIVER_TOL 7.5e-6

struct ref {
	int year, doy, hh, mm, ss;
	double in[9]; /* F10 F10B S10 S10B XM10 XM10B Y10 Y10B DSTDTC */
};

static const struct ref cases[13] = {
	{ 2003, 312, 0, 6, 33, { 91.00, 137.10, 108.80, 123.80, 116.70, 128.50, 168.00, 138.60, 43 } },
	{ 2003, 312, 12, 5, 13, { 91.00, 137.10, 108.80, 123.80, 116.70, 128.50, 168.00, 138.60, 30 } },
	{ 2003, 312, 18, 45, 3, { 91.00, 137.10, 108.80, 123.80, 116.70, 128.50, 168.00, 138.60, 67 } },
	{ 2003, 313, 0, 6, 44, { 92.70, 136.90, 104.20, 123.70, 109.60, 128.00, 147.90, 138.40, 90 } },
	{ 2003, 313, 12, 5, 24, { 92.70, 136.90, 104.20, 123.70, 109.60, 128.00, 147.90, 138.40, 87 } },
	{ 2003, 314, 0, 0, 0, { 93.00, 136.80, 102.60, 123.60, 100.20, 127.70, 131.60, 138.10, 115 } },
	{ 2003, 314, 12, 8, 0, { 93.00, 136.80, 102.60, 123.60, 100.20, 127.70, 131.60, 138.10, 114 } },
	{ 2003, 315, 0, 1, 16, { 94.60, 136.70, 100.30, 123.50, 97.00, 127.60, 122.60, 137.90, 106 } },
	{ 2003, 315, 12, 9, 16, { 94.60, 136.70, 100.30, 123.50, 97.00, 127.60, 122.60, 137.90, 148 } },
	{ 2003, 316, 0, 7, 49, { 95.60, 136.70, 99.50, 123.50, 95.40, 127.60, 114.30, 137.90, 148 } },
	{ 2003, 316, 12, 6, 29, { 95.60, 136.70, 99.50, 123.50, 95.40, 127.60, 114.30, 137.90, 105 } },
	{ 2003, 317, 0, 0, 0, { 98.70, 136.90, 101.20, 123.60, 95.40, 127.70, 112.70, 137.80, 146 } },
	{ 2003, 317, 12, 8, 0, { 98.70, 136.90, 101.20, 123.60, 95.40, 127.70, 112.70, 137.80, 119 } },
};

static char *dir;

static void test_orekit_inputs(void)
{
	char *sp = g_build_filename(dir, "SOLFSMY.TXT", NULL), *dp = g_build_filename(dir, "DTCFILE.TXT", NULL);
	struct umb_jb2008_sol *sol = NULL;
	struct umb_jb2008_dtc *dtc = NULL;
	struct umb_err err = { 0 };
	if (umb_jb2008_sol_load(sp, &sol, &err) || umb_jb2008_dtc_load(dp, &dtc, &err))
		g_error("%s", err.msg);
	int a, b;
	umb_jb2008_sol_span(sol, &a, &b);
	g_test_message("SOLFSMY: MJD %d .. %d (%d days)", a, b - 1, b - a);
	g_assert_cmpint(a, ==, 50449); /* 1997-001 */
	umb_jb2008_dtc_span(dtc, &a, &b);
	g_test_message("DTCFILE: MJD %d .. %d (%d days)", a, b - 1, b - a);
	double worst_idx = 0, worst_dtc = 0;
	for (int c = 0; c < 13; c++) {
		const struct ref *r = &cases[c];
		/* The reference lists TT epochs, but its dTc values are the hourly
		 * interpolation at the listed clock reading (at UTC = TT - 64.184 s
		 * case 3 would be 65.99 K, listed 67): look up the clock reading. */
		double mjd_utc = 52640.0 + r->doy - 1 + (r->hh * 3600.0 + r->mm * 60.0 + r->ss) / 86400.0;
		struct umb_jb2008_indices in;
		if (umb_jb2008_indices_at(sol, dtc, mjd_utc, &in, &err))
			g_error("case %d: %s", c + 1, err.msg);
		const double got[9] = { in.f10, in.f10b, in.s10, in.s10b, in.m10, in.m10b, in.y10, in.y10b, in.dtc_K };
		for (int k = 0; k < 8; k++) {
			worst_idx = fmax(worst_idx, fabs(got[k] - r->in[k]));
			if (fabs(got[k] - r->in[k]) > 1e-9)
				g_error("case %d index %d: %.2f, Orekit %.2f", c + 1, k, got[k], r->in[k]);
		}
		worst_dtc = fmax(worst_dtc, fabs(got[8] - r->in[8]));
		if (!(fabs(got[8] - r->in[8]) <= 0.5))
			g_error("case %d dTc %.3f K, Orekit (rounded) %.0f K", c + 1, got[8], r->in[8]);
	}
	g_test_message("VALIDATION|JB2008 index files + lags (SOLFSMY F10..Y10B)|Orekit JB2008Test testAltitude inputs|104|%.2g|1e-9|abs sfu",
		       worst_idx);
	g_test_message("VALIDATION|JB2008 DTCFILE hourly dTc, linear in time|Orekit JB2008Test testAltitude inputs (whole K)|13|%.2g|0.5|abs K",
		       worst_dtc);
	/* case D of the reference file: 2004-01-02 12:00 UTC is inside both files */
	struct umb_jb2008_indices in;
	g_assert_cmpint(umb_jb2008_indices_at(sol, dtc, 53006.5, &in, &err), ==, UMB_OK);
	/* after the DTC file's end (2025-130), a clear range error */
	g_assert_cmpint(umb_jb2008_indices_at(sol, dtc, 60900.0, &in, &err), ==, UMB_ERR_RANGE);
	g_assert_nonnull(strstr(err.msg, "DTCFILE.TXT"));
	g_test_message("%s", err.msg);
	umb_jb2008_sol_free(sol);
	umb_jb2008_dtc_free(dtc);
	g_free(sp);
	g_free(dp);
}

/* Orekit's JB2008Test "testComparisonWithReference" (the JB2008 reference
 * code with these files): 2004-01-02 12:00 UTC, geodetic 45N 45E, 250 km ->
 * 6.6862e-11 kg/m^3 (5 digits).  Twice:
 *  - the point as umbra env jb2008 builds it (Meeus Sun, GCRF vectors
 *    turned to the mean equator of date): measured 1.1e-5 (3.2e-5 with
 *    GCRF's angles, -0.27 % before the seasonal-latitudinal term); the Meeus
 *    Sun differs from the driver's by ~1e-4 rad: tolerance 3e-5;
 *  - with the reference driver's Sun and Greenwich angle: measured 1.1e-6,
 *    tolerance 7.5e-6 (the 5-digit reference's own rounding). */
static void test_reference_case(void)
{
	char *sp = g_build_filename(dir, "SOLFSMY.TXT", NULL), *dp = g_build_filename(dir, "DTCFILE.TXT", NULL);
	struct umb_jb2008_sol *sol = NULL;
	struct umb_jb2008_dtc *dtc = NULL;
	struct umb_err err = { 0 };
	if (umb_jb2008_sol_load(sp, &sol, &err) || umb_jb2008_dtc_load(dp, &dtc, &err))
		g_error("%s", err.msg);
	struct umb_utc_cal cal = { 2004, 1, 2, 12, 0, 0.0 };
	struct umb_time t;
	double r_e[3], r_i[3], r_s[3], lat = 45 * G_PI / 180;
	struct umb_jb2008_indices ix;
	struct umb_jb2008_point p;
	struct umb_jb2008_out o;
	g_assert_cmpint(umb_time_from_utc(&cal, 0, &t, &err), ==, UMB_OK);
	g_assert_cmpint(umb_jb2008_indices_at(sol, dtc, umb_time_mjd(t.utc), &ix, &err), ==, UMB_OK);
	g_assert_cmpint(umb_geodetic_to_ecef(lat, lat, 250e3, r_e, &err), ==, UMB_OK);
	umb_frames_itrf_to_gcrf(&t, NULL, r_e, NULL, r_i, NULL);
	g_assert_cmpint(umb_sun_pos_gcrf(t.tt[0], t.tt[1], r_s, &err), ==, UMB_OK);
	g_assert_cmpint(umb_jb2008_point_from_vectors(umb_time_mjd(t.utc), r_s, r_i, lat, 250, &p, &err), ==, UMB_OK);
	g_assert_cmpint(umb_jb2008_eval(&p, &ix, &o, &err), ==, UMB_OK);
	double rel = fabs(o.rho_kg_m3 / 6.6862e-11 - 1);
	printf("# JB2008 2004-01-02 12:00 UTC 45N 45E 250 km: %.6e kg/m^3 (reference 6.6862e-11, %.2e rel)\n",
	       o.rho_kg_m3, rel);
	if (!(rel <= 3e-5))
		g_error("JB2008 with SET's files: %.6e vs 6.6862e-11 (%.3g rel > 3e-5)", o.rho_kg_m3, rel);
	g_test_message("VALIDATION|JB2008 with SET's index files, end to end (Meeus Sun)|Orekit testComparisonWithReference 2004-01-02 250 km (5 digits)|1|%.2e|3e-05|rel",
		       rel);
	/* the same indices with the reference driver's Sun and Greenwich angle
	 * (tests/test-jb2008-ref.h) */
	double mjd = umb_time_mjd(t.utc), sun_ra, sun_dec;
	almanac_sun(mjd, &sun_ra, &sun_dec);
	struct umb_jb2008_point pd = { mjd, sun_ra, sun_dec, driver_theta(mjd - 33281.0) + lat, lat, 250 };
	g_assert_cmpint(umb_jb2008_eval(&pd, &ix, &o, &err), ==, UMB_OK);
	double rel_d = fabs(o.rho_kg_m3 / 6.6862e-11 - 1);
	printf("# the same with the reference driver's Sun and Greenwich angle: %.6e kg/m^3 (%.2e rel)\n",
	       o.rho_kg_m3, rel_d);
	if (!(rel_d <= DRIVER_TOL))
		g_error("JB2008 with SET's files, driver conventions: %.6e vs 6.6862e-11 (%.3g rel)", o.rho_kg_m3, rel_d);
	g_test_message("VALIDATION|JB2008 with SET's index files, the reference driver's Sun and Greenwich angle|Orekit testComparisonWithReference 2004-01-02 250 km (5 digits)|1|%.2e|%.1e|rel",
		       rel_d, DRIVER_TOL);
	umb_jb2008_sol_free(sol);
	umb_jb2008_dtc_free(dtc);
	g_free(sp);
	g_free(dp);
}

int main(int argc, char **argv)
{
	const char *d = getenv("UMBRA_JB2008_DIR");
	dir = g_strdup(d && *d ? d : "/work/shared/data/atmosphere/jb2008");
	char *sp = g_build_filename(dir, "SOLFSMY.TXT", NULL), *dp = g_build_filename(dir, "DTCFILE.TXT", NULL);
	int have = g_file_test(sp, G_FILE_TEST_IS_REGULAR) && g_file_test(dp, G_FILE_TEST_IS_REGULAR);
	g_free(sp);
	g_free(dp);
	if (!have) {
		printf("SET's JB2008 index files are not in %s (restricted, not shipped): skipped\n", dir);
		return 77;
	}
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/jb2008/files/orekit-inputs", test_orekit_inputs);
	g_test_add_func("/jb2008/files/reference-case", test_reference_case);
	int rc = g_test_run();
	g_free(dir);
	return rc;
}
