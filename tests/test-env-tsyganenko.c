/* umbra env tsyganenko and [environment] magnetic = igrf+t89: the calculator
 * against the published T89c test point, its IGRF composition, bad input
 * (exit 2, a message naming the option, nothing on stdout) and the
 * simulator's field = IGRF + T89c at sampled steps. */
#include "testutil.h"

#include <string.h>
#include <glib/gstdio.h>

#include "umbra/frames.h"
#include "umbra/igrf.h"
#include "umbra/time.h"
#include "umbra/tsyganenko.h"
#include "umbra/vecmath.h"

/* i-th number of the value after "key": (a number or an array). */
static double num(const char *json, const char *k, int i)
{
	char *pat = g_strdup_printf("\"%s\":", k);
	const char *p = strstr(json, pat);
	if (!p)
		g_error("key %s missing in %s", k, json);
	p += strlen(pat);
	for (int n = 0;; n++) {
		while (*p && !(g_ascii_isdigit(*p) || *p == '-' || *p == '.'))
			p++;
		char *end;
		double v = g_ascii_strtod(p, &end);
		if (end == p)
			g_error("key %s: no value %d", k, i);
		if (n == i) {
			g_free(pat);
			return v;
		}
		p = end;
	}
}

/* The published T89c point (tests/test-tsyganenko.c: geopack's Fortran
 * REAL*4 output, tolerance 1e-5 nT) through the command line, by --iopt 2
 * and by --kp 1 (the same bin); the JSON prints %.17g. */
static void test_published(void)
{
	const double ref[3] = { 20.7721329, -0.646554828, -15.0716438 };
	const char *sel[2][2] = { { "--iopt", "2" }, { "--kp", "1" } };
	double worst = 0;
	for (int s = 0; s < 2; s++) {
		char *out = NULL, *err = NULL;
		int rc = umb_test_run(&out, &err, "env", "tsyganenko", "--model", "t89", sel[s][0], sel[s][1],
				      "--gsm-re", "-5.1,0.3,2.8", "--tilt-rad", "-0.533585131", "--json", NULL);
		g_assert_cmpint(rc, ==, 0);
		g_assert_cmpint((int)num(out, "iopt", 0), ==, 2);
		for (int i = 0; i < 3; i++) {
			double v = num(out, "b_gsm_nT", i);
			worst = fmax(worst, fabs(v - ref[i]));
			umb_assert_abs(v, ref[i], 1e-5, "CLI T89c vs Fortran test point");
		}
		g_free(out);
		g_free(err);
	}
	g_test_message("VALIDATION|Tsyganenko T89c (umbra env tsyganenko)|geopack Fortran T89C test point "
		       "(IOPT 2, PS -0.5336, GSM -5.1,0.3,2.8)|3|%.2g|1e-05|abs nT", worst);
}

/* --model t96 at the published T96 point (tests/test-tsyganenko-t96.c:
 * Tsyganenko's Fortran T96_01 REAL*4 output, PS -0.533585131, GSM (-5.1, 0.3,
 * 2.8) Re, Pdyn 2, Dst -87, By 2, Bz -5; tolerance 2e-5 |B| = 1.5e-3 nT, the
 * Fortran's float32 rounding), and with --utc/--geocentric: total = IGRF +
 * T96 and the same field as --gsm-re at the printed GSM position and tilt
 * (%.17g round trip: 1e-9 nT). */
static void test_t96(void)
{
	const double ref[3] = { 61.1784935, -1.46160448, -40.4486618 };
	const char *in[] = { "--pdyn", "2", "--dst", "-87", "--by", "2", "--bz", "-5" };
	char *out = NULL, *err = NULL;
	int rc = umb_test_run(&out, &err, "env", "tsyganenko", "--model", "t96", in[0], in[1], in[2], in[3],
			      in[4], in[5], in[6], in[7], "--gsm-re", "-5.1,0.3,2.8", "--tilt-rad", "-0.533585131",
			      "--json", NULL);
	g_assert_cmpint(rc, ==, 0);
	g_assert_nonnull(strstr(out, "\"model\": \"t96_01\""));
	g_assert_nonnull(strstr(out, "\"region\": \"inside\""));
	double worst = 0;
	for (int i = 0; i < 3; i++) {
		double v = num(out, "b_gsm_nT", i);
		worst = fmax(worst, fabs(v - ref[i]));
		umb_assert_abs(v, ref[i], 1.5e-3, "CLI T96 vs Fortran test point");
	}
	g_test_message("VALIDATION|Tsyganenko T96_01 (umbra env tsyganenko)|geopack Fortran T96_01 test point "
		       "(PS -0.5336, GSM -5.1,0.3,2.8, Pdyn 2, Dst -87, By 2, Bz -5)|3|%.2g|0.0015|abs nT", worst);
	g_free(out);
	g_free(err);
	rc = umb_test_run(&out, &err, "env", "tsyganenko", "--model", "t96", in[0], in[1], in[2], in[3], in[4],
			  in[5], in[6], in[7], "--utc", "2001-01-01T02:03:04", "--geocentric", "40,-40,40000", NULL);
	g_assert_cmpint(rc, ==, 0);
	char *pos = umb_test_strdup_printf_c("%.17g,%.17g,%.17g", num(out, "r_gsm_re", 0), num(out, "r_gsm_re", 1),
				    num(out, "r_gsm_re", 2));
	char *tilt = umb_test_strdup_printf_c("%.17g", num(out, "tilt_rad", 0)), *o2 = NULL;
	g_assert_cmpint(umb_test_run(&o2, NULL, "env", "tsyganenko", "--model", "t96", in[0], in[1], in[2], in[3],
				     in[4], in[5], in[6], in[7], "--gsm-re", pos, "--tilt-rad", tilt, NULL), ==, 0);
	for (int i = 0; i < 3; i++) {
		double be = num(out, "b_gsm_nT", i);
		umb_assert_abs(num(o2, "b_gsm_nT", i), be, 1e-9, "T96 by time = T96 at the GSM point");
		umb_assert_abs(num(out, "b_total_gsm_nT", i), num(out, "b_igrf_gsm_nT", i) + be, 1e-12 * 300,
			       "total = IGRF + T96");
	}
	g_free(out);
	g_free(err);
	g_free(o2);
	g_free(pos);
	g_free(tilt);
}

/* With --utc and --geocentric: the IGRF part in GSM has the magnitude of
 * umbra env igrf at the same point (a rotation; %.17g output: 1e-12), the
 * total is IGRF + external, the tilt is geopack's for 2001-01-01T02:03:04
 * within 1e-4 rad (Sun models, see test-tsyganenko.c). */
static void test_with_igrf(void)
{
	char *out = NULL, *err = NULL, *o2 = NULL;
	int rc = umb_test_run(&out, &err, "env", "tsyganenko", "--kp", "3", "--utc", "2001-01-01T02:03:04",
			      "--geocentric", "40,-40,40000", NULL);
	g_assert_cmpint(rc, ==, 0);
	umb_assert_abs(num(out, "tilt_rad", 0), -0.533585131, 1e-4, "tilt vs geopack");
	g_assert_cmpint(umb_test_run(&o2, NULL, "env", "igrf", "--utc", "2001-01-01T02:03:04", "--geocentric",
				     "40,-40,40000", NULL), ==, 0);
	double m = 0, t_gsm = 0, t_e = 0;
	for (int i = 0; i < 3; i++) {
		double bi = num(out, "b_igrf_gsm_nT", i), be = num(out, "b_gsm_nT", i);
		umb_assert_abs(num(out, "b_total_gsm_nT", i), bi + be, 1e-12 * 300, "total = IGRF + T89");
		m += bi * bi;
		t_gsm += num(out, "b_total_gsm_nT", i) * num(out, "b_total_gsm_nT", i);
		t_e += num(out, "b_total_ecef_nT", i) * num(out, "b_total_ecef_nT", i);
	}
	umb_assert_rel(sqrt(m), num(o2, "total_nT", 0), 1e-12, "|IGRF| in GSM = env igrf total");
	umb_assert_rel(sqrt(t_e), sqrt(t_gsm), 1e-12, "|total| the same in GSM and ECEF");
	g_free(out);
	g_free(err);
	g_free(o2);
}

static void expect_usage(const char *what, int rc, char *out, char *err, const char *want)
{
	if (rc != 2 || (out && *out) || !strstr(err, want))
		g_error("%s: expected exit 2, no output and '%s'; got %d, out '%s', err '%s'", what, want, rc,
			out ? out : "", err);
	g_free(out);
	g_free(err);
}

static void test_bad_input(void)
{
	char *out = NULL, *err = NULL;
	const char *g[] = { "--gsm-re", "-6,0,0", "--tilt-rad", "0" };
	int rc = umb_test_run(&out, &err, "env", "tsyganenko", "--kp", "9.5", g[0], g[1], g[2], g[3], NULL);
	expect_usage("kp 9.5", rc, out, err, "--kp");
	rc = umb_test_run(&out, &err, "env", "tsyganenko", "--kp", "-0.3", g[0], g[1], g[2], g[3], NULL);
	expect_usage("kp -0.3", rc, out, err, "outside [0, 9]");
	rc = umb_test_run(&out, &err, "env", "tsyganenko", "--kp", "2,5", g[0], g[1], g[2], g[3], NULL);
	expect_usage("kp 2,5", rc, out, err, "--kp");
	rc = umb_test_run(&out, &err, "env", "tsyganenko", "--iopt", "8", g[0], g[1], g[2], g[3], NULL);
	expect_usage("iopt 8", rc, out, err, "--iopt");
	rc = umb_test_run(&out, &err, "env", "tsyganenko", "--iopt", "2", "--kp", "1", g[0], g[1], g[2], g[3], NULL);
	expect_usage("iopt and kp", rc, out, err, "exactly one");
	rc = umb_test_run(&out, &err, "env", "tsyganenko", "--kp", "1", "--gsm-re", "0.5,0,0", "--tilt-rad", "0", NULL);
	expect_usage("inside the Earth", rc, out, err, "inside the Earth");
	rc = umb_test_run(&out, &err, "env", "tsyganenko", "--kp", "1", "--gsm-re", "-6,0,0", NULL);
	expect_usage("no tilt", rc, out, err, "--tilt-rad");
	rc = umb_test_run(&out, &err, "env", "tsyganenko", "--kp", "1", "--gsm-re", "-6,0", "--tilt-rad", "0", NULL);
	expect_usage("2 numbers", rc, out, err, "--gsm-re");
	rc = umb_test_run(&out, &err, "env", "tsyganenko", "--kp", "1", "--gsm-re", "-6,0,0", "--tilt-rad", "2", NULL);
	expect_usage("tilt 2 rad", rc, out, err, "tilt");
	rc = umb_test_run(&out, &err, "env", "tsyganenko", "--kp", "1", "--utc", "1850-01-01T00:00:00",
			  "--geocentric", "0,0,30000", NULL);
	expect_usage("before IGRF", rc, out, err, "1900");
	rc = umb_test_run(&out, &err, "env", "tsyganenko", "--model", "t01", "--kp", "1", g[0], g[1], g[2], g[3], NULL);
	expect_usage("model t01", rc, out, err, "--model");
	/* T96: each input outside its validity range names its option and the range */
	const char *t96[][9] = {
		{ "--pdyn", "0", "--dst", "-10", "--by", "1", "--bz", "1", "--pdyn" },
		{ "--pdyn", "-2", "--dst", "-10", "--by", "1", "--bz", "1", "--pdyn" },
		{ "--pdyn", "10.5", "--dst", "-10", "--by", "1", "--bz", "1", "validity range [0.5, 10]" },
		{ "--pdyn", "2", "--dst", "-150", "--by", "1", "--bz", "1", "--dst" },
		{ "--pdyn", "2", "--dst", "25", "--by", "1", "--bz", "1", "[-100, 20]" },
		{ "--pdyn", "2", "--dst", "-10", "--by", "11", "--bz", "1", "--by" },
		{ "--pdyn", "2", "--dst", "-10", "--by", "1", "--bz", "-12", "--bz" },
		{ "--pdyn", "2,5", "--dst", "-10", "--by", "1", "--bz", "1", "--pdyn" },
	};
	for (size_t i = 0; i < G_N_ELEMENTS(t96); i++) {
		const char *const *a = t96[i];
		rc = umb_test_run(&out, &err, "env", "tsyganenko", "--model", "t96", a[0], a[1], a[2], a[3], a[4],
				  a[5], a[6], a[7], g[0], g[1], g[2], g[3], NULL);
		expect_usage(a[8], rc, out, err, a[8]);
	}
	rc = umb_test_run(&out, &err, "env", "tsyganenko", "--model", "t96", "--pdyn", "2", "--dst", "-10", "--by",
			  "1", g[0], g[1], g[2], g[3], NULL);
	expect_usage("t96 without --bz", rc, out, err, "--bz missing");
	rc = umb_test_run(&out, &err, "env", "tsyganenko", "--model", "t96", "--kp", "2", "--pdyn", "2", "--dst",
			  "-10", "--by", "1", "--bz", "1", g[0], g[1], g[2], g[3], NULL);
	expect_usage("t96 with --kp", rc, out, err, "--kp");
	rc = umb_test_run(&out, &err, "env", "tsyganenko", "--kp", "2", "--pdyn", "2", g[0], g[1], g[2], g[3], NULL);
	expect_usage("t89 with --pdyn", rc, out, err, "--pdyn");
	rc = umb_test_run(&out, &err, "env", "tsyganenko", "--model", "t96", "--pdyn", "2", "--dst", "-10", "--by",
			  "1", "--bz", "1", "--gsm-re", "0.5,0,0", "--tilt-rad", "0", NULL);
	expect_usage("t96 inside the Earth", rc, out, err, "inside the Earth");
}

/* CSV columns of one row: the value of column `name`. */
static double col(char **head, char **row, const char *name)
{
	for (int i = 0; head[i]; i++)
		if (!strcmp(head[i], name))
			return g_ascii_strtod(row[i], NULL);
	g_error("column %s missing", name);
}

/* Data rows of a CSV (header first). */
static char ***read_csv(const char *path, int *n)
{
	char *text;
	g_assert_true(g_file_get_contents(path, &text, NULL, NULL));
	char **lines = g_strsplit(text, "\n", -1);
	int k = 0;
	char ***rows = g_new0(char **, g_strv_length(lines) + 1);
	for (int i = 0; lines[i]; i++)
		if (lines[i][0] && lines[i][0] != '#')
			rows[k++] = g_strsplit(lines[i], ",", -1);
	*n = k;
	g_strfreev(lines);
	g_free(text);
	return rows;
}

static void free_csv(char ***rows)
{
	for (int i = 0; rows[i]; i++)
		g_strfreev(rows[i]);
	g_free(rows);
}

/* The simulator with magnetic = igrf+t89 (t89_kp = 4: IOPT 5) against
 * magnetic = igrf on the same scenario: at the first two rows (before the
 * attitudes part by more than 1e-12 rad) b_b(igrf+t89) - b_b(igrf) equals
 * the T89c field at the row's position computed here through the library
 * (GSM from the IGRF-14 dipole and the Sun, body axes from q_bi).  The CSV
 * prints %.17g and the simulator caches precession-nutation for 60 s
 * (~1e-9 rad): tolerance 1e-15 T on fields of ~5e-8 T. */
static double sim_check(const char *sw_set, int iopt, const struct umb_t96_input *t96)
{
	char *tmp = g_dir_make_tmp("umbra-tsy-XXXXXX", NULL);
	char *scen = umb_test_src_path("data/scenarios/kepler-leo-pd.ini");
	const char *mags[2] = { "environment.magnetic=igrf",
				t96 ? "environment.magnetic=igrf+t96" : "environment.magnetic=igrf+t89" };
	char ***csv[2];
	int n[2];
	for (int k = 0; k < 2; k++) {
		char *o = g_strdup_printf("%s/%d", tmp, k), *e = NULL;
		const char *args[] = { "sim", scen, "-o", o, "--duration", "2", "--set", mags[k], "--set",
				       "environment.t89_kp=4", "--set", "output.every=10", "--set",
				       "output.channels=time,r_i,q_bi,b_b", "--set", "environment.t96_pdyn_nPa=3",
				       "--set", "environment.t96_dst_nT=-30", "--set", "environment.t96_by_nT=2",
				       "--set", "environment.t96_bz_nT=-4", sw_set ? "--set" : NULL, sw_set, NULL };
		if (umb_test_run_argv(NULL, &e, args))
			g_error("sim failed: %s", e);
		char *path = g_strdup_printf("%s/kepler.csv", o);
		csv[k] = read_csv(path, &n[k]);
		g_free(path);
		g_free(o);
		g_free(e);
	}
	g_assert_cmpint(n[0], ==, n[1]);
	g_assert_cmpint(n[0], >=, 3);
	char *ipath = umb_test_src_path("data/magnetic/igrf14coeffs.txt");
	struct umb_igrf *igrf = NULL;
	struct umb_err err = { 0 };
	g_assert_cmpint(umb_igrf_load(ipath, &igrf, &err), ==, UMB_OK);
	double worst = 0;
	for (int r = 1; r <= 2; r++) {
		char **h = csv[1][0], **row = csv[1][r], **row0 = csv[0][r];
		double t_s = col(h, row, "time_s");
		struct umb_utc_cal cal;
		struct umb_time t;
		g_assert_cmpint(umb_time_parse_utc("2024-03-20T12:00:00", &cal, &err), ==, UMB_OK);
		g_assert_cmpint(umb_time_from_utc(&cal, 0, &t, &err), ==, UMB_OK);
		double year0;
		umb_time_decimal_year(&t, &year0, NULL);
		umb_time_add_seconds(&t, t_s, NULL);
		double year = year0 + t_s / (365.25 * 86400.0);
		double rc2i[3][3], dcm_ei[3][3], dcm_ge[3][3], tilt, r_i[3], r_e[3], r_gsm[3], b_gsm[3];
		double b_e[3], b_i[3], b_b[3], dcm_bi[3][3], q[4];
		umb_frames_c2i(&t, rc2i);
		umb_frames_dcm_ei_from_c2i(rc2i, &t, NULL, dcm_ei);
		const char *rn[3] = { "r_i_x_m", "r_i_y_m", "r_i_z_m" }, *qn[4] = { "q_bi_w", "q_bi_x", "q_bi_y", "q_bi_z" };
		const char *bn[3] = { "b_b_x_T", "b_b_y_T", "b_b_z_T" };
		for (int i = 0; i < 3; i++)
			r_i[i] = col(h, row, rn[i]);
		for (int i = 0; i < 4; i++)
			q[i] = col(h, row, qn[i]);
		umb_m3_mul_v3(r_e, dcm_ei, r_i);
		g_assert_cmpint(umb_gsm_dcm_at(igrf, year, &t, rc2i, NULL, dcm_ge, &tilt, &err), ==, UMB_OK);
		umb_m3_mul_v3(r_gsm, dcm_ge, r_e);
		umb_v3_scale(r_gsm, r_gsm, 1.0 / (UMB_TSY_RE_KM * 1e3));
		if (t96)
			g_assert_cmpint(umb_t96_field(t96, tilt, r_gsm, b_gsm, &err), ==, UMB_OK);
		else
			g_assert_cmpint(umb_t89_field(iopt, tilt, r_gsm, b_gsm, &err), ==, UMB_OK);
		umb_m3t_mul_v3(b_e, dcm_ge, b_gsm);
		umb_m3t_mul_v3(b_i, dcm_ei, b_e);
		umb_q_to_dcm(dcm_bi, q);
		umb_m3_mul_v3(b_b, dcm_bi, b_i);
		for (int i = 0; i < 3; i++) {
			double d = col(h, row, bn[i]) - col(csv[0][0], row0, bn[i]);
			worst = fmax(worst, fabs(d - 1e-9 * b_b[i]));
			umb_assert_abs(d, 1e-9 * b_b[i], 1e-15, "sim b_b(igrf+ext) - b_b(igrf) = T89c / T96");
		}
		g_test_message("t = %g s: %s |B| = %.3f nT, worst %.3g T", t_s,
			       t96 ? "T96" : "T89c", sqrt(b_b[0] * b_b[0] + b_b[1] * b_b[1] + b_b[2] * b_b[2]), worst);
	}
	umb_igrf_free(igrf);
	free_csv(csv[0]);
	free_csv(csv[1]);
	umb_test_rm_rf(tmp);
	g_free(tmp);
	g_free(scen);
	g_free(ipath);
	return worst;
}

/* t89_kp = 4 (IOPT 5); then with the space-weather file, whose ap at
 * 2024-03-20 12-15 h UT is 2 (Kp 0+, file line "2024 03 20 ... 13 3 13 7 3
 * 0 10 23 ..."): IOPT 1 overrides the key. */
static void test_sim(void)
{
	double w1 = sim_check(NULL, 5, NULL);
	char *sw = umb_test_src_path("data/spaceweather/sw19571001.txt");
	char *set = g_strdup_printf("environment.space_weather=%s", sw);
	double w2 = sim_check(set, 1, NULL);
	g_test_message("VALIDATION|umbra sim magnetic = igrf+t89|library IGRF-14 + T89c at the output rows "
		       "(kepler-leo-pd; t89_kp 4, and Kp from the space-weather file)|12|%.2g|1e-15|abs T",
		       fmax(w1, w2));
	g_free(set);
	g_free(sw);
}

/* magnetic = igrf+t96 with the scenario's T96 inputs (t96_pdyn_nPa = 3,
 * t96_dst_nT = -30, t96_by_nT = 2, t96_bz_nT = -4, set in sim_check): the
 * same check as for T89, same tolerance. */
static void test_sim_t96(void)
{
	const struct umb_t96_input in = { 3.0, -30.0, 2.0, -4.0 };
	double w = sim_check(NULL, 0, &in);
	g_test_message("VALIDATION|umbra sim magnetic = igrf+t96|library IGRF-14 + T96_01 at the output rows "
		       "(kepler-leo-pd; t96_pdyn_nPa 3, t96_dst_nT -30, t96_by_nT 2, t96_bz_nT -4)|6|%.2g|1e-15|abs T",
		       w);
}

/* Scenario errors: t89_kp outside 0..9 names the key, exit 2; an epoch
 * outside the space-weather file stops the run with a message. */
static void test_sim_bad(void)
{
	char *tmp = g_dir_make_tmp("umbra-tsy-XXXXXX", NULL);
	char *scen = umb_test_src_path("data/scenarios/kepler-leo-pd.ini"), *e = NULL;
	char *o = g_strdup_printf("%s/bad", tmp);
	const char *args[] = { "sim", scen, "-o", o, "--duration", "1", "--set", "environment.magnetic=igrf+t89",
			       "--set", "environment.t89_kp=9.5", NULL };
	int rc = umb_test_run_argv(NULL, &e, args);
	if (rc != 2 || !strstr(e, "t89_kp"))
		g_error("t89_kp 9.5: expected exit 2 naming t89_kp, got %d: %s", rc, e);
	char *csv = g_build_filename(o, "kepler.csv", NULL);
	g_assert_false(g_file_test(csv, G_FILE_TEST_EXISTS));
	const char *t96_bad[][2] = { { "environment.t96_pdyn_nPa=0", "t96_pdyn_nPa" },
				     { "environment.t96_pdyn_nPa=12", "t96_pdyn_nPa" },
				     { "environment.t96_dst_nT=-150", "t96_dst_nT" },
				     { "environment.t96_bz_nT=11", "t96_bz_nT" } };
	for (size_t i = 0; i < G_N_ELEMENTS(t96_bad); i++) {
		g_free(e);
		e = NULL;
		const char *a96[] = { "sim", scen, "-o", o, "--duration", "1", "--set", "environment.magnetic=igrf+t96",
				      "--set", t96_bad[i][0], NULL };
		rc = umb_test_run_argv(NULL, &e, a96);
		if (rc != 2 || !strstr(e, t96_bad[i][1]))
			g_error("%s: expected exit 2 naming the key, got %d: %s", t96_bad[i][0], rc, e);
		g_assert_false(g_file_test(csv, G_FILE_TEST_EXISTS));
	}
	g_free(e);
	e = NULL;
	char *sw = umb_test_src_path("data/spaceweather/sw19571001.txt");
	char *set = g_strdup_printf("environment.space_weather=%s", sw);
	const char *late[] = { "sim", scen, "-o", o, "--duration", "1", "--set", "environment.magnetic=igrf+t89",
			       "--set", set, "--set", "simulation.epoch=2026-12-01T00:00:00", NULL };
	rc = umb_test_run_argv(NULL, &e, late);
	if (rc != 2 || !strstr(e, "space_weather") || !strstr(e, "3-hourly ap"))
		g_error("epoch after the file: expected exit 2 naming space_weather, got %d: %s", rc, e);
	g_assert_false(g_file_test(csv, G_FILE_TEST_EXISTS));
	g_free(csv);
	g_free(sw);
	g_free(set);
	g_free(e);
	umb_test_rm_rf(tmp);
	g_free(tmp);
	g_free(o);
	g_free(scen);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/env-tsyganenko/published", test_published);
	g_test_add_func("/env-tsyganenko/with-igrf", test_with_igrf);
	g_test_add_func("/env-tsyganenko/t96", test_t96);
	g_test_add_func("/env-tsyganenko/bad-input", test_bad_input);
	g_test_add_func("/env-tsyganenko/sim", test_sim);
	g_test_add_func("/env-tsyganenko/sim-t96", test_sim_t96);
	g_test_add_func("/env-tsyganenko/sim-bad", test_sim_bad);
	return g_test_run();
}
