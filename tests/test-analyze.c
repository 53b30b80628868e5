/* umbra analyze on synthetic series with known indices, on a real sim CSV, and
 * its bad-input refusals (exit 2). */
#include <glib.h>
#include <glib/gstdio.h>
#include <math.h>
#include <string.h>

#include "testutil.h"
#include "umbra/vecmath.h"

static char *tmpdir;

static char *tpath(const char *name)
{
	return g_build_filename(tmpdir, name, NULL);
}

/* The number after "key": following each of the keys in order (a path into the
 * pretty JSON: "ape", "angle", "max_rad"). */
static double json_num(const char *json, const char *const *keys)
{
	const char *p = json;
	for (int i = 0; keys[i]; i++) {
		char *k = g_strdup_printf("\"%s\":", keys[i]);
		p = strstr(p, k);
		if (!p)
			g_error("no key %s in %s", k, json);
		p += strlen(k);
		g_free(k);
	}
	while (*p == ' ' || *p == '[' || *p == '\n')
		p++; /* an array: its first value */
	if (!strncmp(p, "null", 4))
		return NAN;
	double v;
	g_assert_cmpint(umb_test_sscanf_c(p, "%lg", &v), ==, 1);
	return v;
}
#define J(json, ...) json_num((json), (const char *const[]){ __VA_ARGS__, NULL })

/* Rotation about body z by theta(t) = b + A sin(2 pi t / P) from a target that is
 * not the identity; the star tracker's estimate off by k about x, invalid (and
 * garbage) every 7th row; a wheel ramp h = 0.1 + 0.01 t; a constant SRP torque.
 * Known answers: APE z and angle max b + A, MPE b, RPE max A (window P), AKE x = k on
 * the valid rows, wheel max = final = 0.1 + 0.01 T, torque integral T_srp * T. */
static const double b = 3e-4, A = 1e-4, P = 10, k_ake = 2e-5, T_end = 100;

static void write_series_csv(const char *path)
{
	GString *s = g_string_new("# synthetic\ntime_s,q_bi_w,q_bi_x,q_bi_y,q_bi_z,q_target_bi_w,q_target_bi_x,"
				  "q_target_bi_y,q_target_bi_z,st_q_bi_w,st_q_bi_x,st_q_bi_y,st_q_bi_z,st_valid,"
				  "h_w_1_Nms,t_srp_b_x_Nm,t_srp_b_y_Nm,t_srp_b_z_Nm,rate_b_x_rad_s,rate_b_y_rad_s,rate_b_z_rad_s\n");
	double axt[3] = { 0.6, 0, 0.8 }, zax[3] = { 0, 0, 1 }, xax[3] = { 1, 0, 0 }, qt[4], qe[4], qb[4], qk[4], qs[4];
	umb_q_from_axis_angle(qt, axt, 0.7);
	umb_q_from_axis_angle(qk, xax, k_ake);
	for (int i = 0; i <= 1000; i++) {
		double t = i * 0.1, th = b + A * sin(2 * G_PI * i / 100.0);
		int valid = i % 7 != 3;
		umb_q_from_axis_angle(qe, zax, th);
		umb_q_mul(qb, qe, qt);
		umb_q_mul(qs, qk, qb);
		if (!valid)
			qs[0] = 0.3, qs[1] = qs[2] = qs[3] = 0.5;
		char *row = umb_test_strdup_printf_c(
			"%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%.17g,1e-5,-2e-5,3e-6,0,0,%.17g\n",
			t, qb[0], qb[1], qb[2], qb[3], qt[0], qt[1], qt[2], qt[3], qs[0], qs[1], qs[2], qs[3], valid,
			0.1 + 0.01 * t, i == 1000 ? 1e-3 : 2e-3);
		g_string_append(s, row);
		g_free(row);
	}
	g_assert_true(g_file_set_contents(path, s->str, (gssize)s->len, NULL));
	g_string_free(s, TRUE);
}

/* Tolerance 1e-12 rad: the CSV's 17-digit quaternions and the error quaternion's
 * roundings are ~1e-16 rad each. */
static void test_synthetic(void)
{
	char *csv = tpath("series.csv"), *ser = tpath("sub/ape.csv"), *out = NULL, *wnd;
	write_series_csv(csv);
	wnd = umb_test_strdup_printf_c("%g", P);
	g_assert_cmpint(umb_test_run(&out, NULL, "analyze", csv, "--window", wnd, "--json", "--series", ser, NULL), ==, 0);
	g_assert_nonnull(strstr(out, "\"umbra_version\""));
	g_assert_nonnull(strstr(out, "temporal"));
	umb_assert_abs(J(out, "ape", "z", "max_rad"), b + A, 1e-12, "APE z max");
	umb_assert_abs(J(out, "ape", "angle", "max_rad"), b + A, 1e-12, "APE angle max");
	umb_assert_abs(J(out, "ape", "x", "max_rad"), 0, 1e-12, "APE x max");
	umb_assert_abs(J(out, "mpe", "z", "max_rad"), b, 1e-12, "MPE z");
	umb_assert_abs(J(out, "rpe", "z", "max_rad"), A, 1e-12, "RPE z max");
	umb_assert_abs(J(out, "windows"), 10, 0, "windows");
	/* the RMS of A sin over whole periods is A / sqrt(2) */
	umb_assert_abs(J(out, "rpe", "z", "rms_rad"), A / sqrt(2), 1e-12, "RPE z rms");
	umb_assert_abs(J(out, "ake", "x", "max_rad"), k_ake, 1e-12, "AKE x");
	umb_assert_abs(J(out, "ake", "angle", "p95_rad"), k_ake, 1e-12, "AKE angle p95");
	umb_assert_abs(J(out, "ake", "angle", "samples"), 1001 - 143, 0, "AKE samples (valid rows)");
	umb_assert_rel(J(out, "momentum", "wheel_max_abs_Nms"), 0.1 + 0.01 * T_end, 1e-12, "wheel peak");
	umb_assert_rel(J(out, "torque", "t_srp_b", "integral_Nms"), 1e-5 * T_end, 1e-12, "SRP torque integral x");
	umb_assert_rel(J(out, "rate_final_rad_s"), 1e-3, 1e-15, "final rate");
	umb_assert_rel(J(out, "rate_max_rad_s"), 2e-3, 1e-15, "max rate");
	/* settling: the APE angle stays within 0.1 deg (1.7e-3 rad) from the first sample */
	umb_assert_abs(J(out, "settling", "time_s"), 0, 0, "settled at once");
	g_free(out);
	/* the per-sample series: plotted by umbra plot */
	char *text = NULL;
	g_assert_true(g_file_get_contents(ser, &text, NULL, NULL));
	g_assert_nonnull(strstr(text, "time_s,ape_x_rad,ape_y_rad,ape_z_rad,ape_rad,mpe_x_rad"));
	g_free(text);
	char *png = tpath("ape.png");
	int rc = umb_test_run(NULL, NULL, "plot", ser, "--x", "time", "--y", "ape_rad,rpe_rad", "-o", png, NULL);
	g_assert_true(rc == 0 || rc == 2); /* 2: a build without cairo */
	if (rc == 0)
		g_assert_true(g_file_test(png, G_FILE_TEST_EXISTS));
	/* --from: the span starts at 50 s: 501 samples, 5 windows */
	g_assert_cmpint(umb_test_run(&out, NULL, "analyze", csv, "--window", wnd, "--from", "50", "--json", NULL), ==, 0);
	umb_assert_abs(J(out, "samples"), 501, 0, "samples from 50 s");
	umb_assert_abs(J(out, "windows"), 5, 0, "windows from 50 s");
	umb_assert_rel(J(out, "torque", "t_srp_b", "integral_Nms"), 1e-5 * 50, 1e-12, "SRP integral from 50 s");
	g_free(out);
	/* the text report */
	g_assert_cmpint(umb_test_run(&out, NULL, "analyze", csv, NULL), ==, 0);
	g_assert_nonnull(strstr(out, "APE"));
	g_assert_nonnull(strstr(out, "RPE"));
	g_assert_nonnull(strstr(out, "AKE"));
	g_free(out);
	g_free(png);
	g_free(wnd);
	g_free(csv);
	g_free(ser);
}

/* theta = e0 exp(-t / tau): settles below x at tau ln(e0 / x), within a sample (0.1 s). */
static void test_settling(void)
{
	const double e0 = 0.05, tau = 20, x_deg = 0.01;
	char *csv = tpath("settle.csv"), *out = NULL;
	GString *s = g_string_new("time_s,q_bi_w,q_bi_x,q_bi_y,q_bi_z\n");
	for (int i = 0; i <= 2000; i++) {
		double t = i * 0.1, th = e0 * exp(-t / tau), yax[3] = { 0, 1, 0 }, q[4];
		umb_q_from_axis_angle(q, yax, th);
		char *row = umb_test_strdup_printf_c("%.17g,%.17g,%.17g,%.17g,%.17g\n", t, q[0], q[1], q[2], q[3]);
		g_string_append(s, row);
		g_free(row);
	}
	g_assert_true(g_file_set_contents(csv, s->str, (gssize)s->len, NULL));
	g_string_free(s, TRUE);
	g_assert_cmpint(umb_test_run(&out, NULL, "analyze", csv, "--target", "1,0,0,0", "--settle-deg", "0.01",
				     "--json", NULL), ==, 0);
	double want = tau * log(e0 / (x_deg * G_PI / 180)), ts = J(out, "settling", "time_s");
	g_assert_cmpfloat(ts, >=, want - 1e-9);
	g_assert_cmpfloat(ts, <=, want + 0.1 + 1e-9);
	g_free(out);
	g_free(csv);
}

/* A [slew] reference in the CSV (slew_q_ref_bi, NaN before the start) is the target
 * where it is set, q_target_bi before: the body at 0.2 rad about y, the fixed target at
 * the identity, the reference equal to the body from t = 5 s on.  Known answers: APE
 * 0.2 rad before 5 s and 0 after, settled at 5 s.  Without q_target_bi the rows before
 * the start have no reference: exit 2 naming the row. */
static void test_slew_reference(void)
{
	char *csv = tpath("slew.csv"), *out = NULL, *err = NULL;
	const double yax[3] = { 0, 1, 0 };
	double q[4];
	umb_q_from_axis_angle(q, yax, 0.2);
	for (int with_target = 1; with_target >= 0; with_target--) {
		GString *s = g_string_new(with_target ? "time_s,q_bi_w,q_bi_x,q_bi_y,q_bi_z,q_target_bi_w,q_target_bi_x,"
							 "q_target_bi_y,q_target_bi_z,slew_q_ref_bi_w,slew_q_ref_bi_x,"
							 "slew_q_ref_bi_y,slew_q_ref_bi_z\n"
						      : "time_s,q_bi_w,q_bi_x,q_bi_y,q_bi_z,slew_q_ref_bi_w,slew_q_ref_bi_x,"
							"slew_q_ref_bi_y,slew_q_ref_bi_z\n");
		for (int i = 0; i <= 100; i++) {
			double t = 0.1 * i;
			char *row = umb_test_strdup_printf_c("%.17g,%.17g,%.17g,%.17g,%.17g", t, q[0], q[1], q[2], q[3]);
			g_string_append(s, row);
			g_free(row);
			if (with_target)
				g_string_append(s, ",1,0,0,0");
			if (t < 5 - 1e-9)
				g_string_append(s, ",nan,nan,nan,nan\n");
			else {
				row = umb_test_strdup_printf_c(",%.17g,%.17g,%.17g,%.17g\n", q[0], q[1], q[2], q[3]);
				g_string_append(s, row);
				g_free(row);
			}
		}
		g_assert_true(g_file_set_contents(csv, s->str, (gssize)s->len, NULL));
		g_string_free(s, TRUE);
		if (!with_target) {
			g_assert_cmpint(umb_test_run(&out, &err, "analyze", csv, "--json", NULL), ==, 2);
			g_assert_nonnull(strstr(err, "row 1 "));
			g_assert_nonnull(strstr(err, "before the slew starts"));
			g_free(out);
			g_free(err);
			continue;
		}
		g_assert_cmpint(umb_test_run(&out, NULL, "analyze", csv, "--settle-deg", "0.01", "--json", NULL), ==, 0);
		g_assert_nonnull(strstr(out, "slew_q_ref_bi columns (q_target_bi before the slew)"));
		umb_assert_rel(J(out, "ape", "angle", "max_rad"), 0.2, 1e-12, "APE against q_target_bi before the slew");
		umb_assert_abs(J(out, "ape_final_rad"), 0, 1e-15, "APE against the slew reference");
		umb_assert_abs(J(out, "settling", "time_s"), 5, 1e-9, "settled when the reference is set");
		g_free(out);
		/* --target still wins */
		g_assert_cmpint(umb_test_run(&out, NULL, "analyze", csv, "--target", "1,0,0,0", "--json", NULL), ==, 0);
		umb_assert_rel(J(out, "ape_final_rad"), 0.2, 1e-12, "--target");
		g_free(out);
	}
	g_free(csv);
}

/* A real run: the PD scenario with the target channel; the APE is finite and below the
 * initial error. */
static void test_sim_csv(void)
{
	char *dir = tpath("kepler"), *csv = g_build_filename(dir, "kepler.csv", NULL), *out = NULL;
	g_assert_cmpint(umb_test_run(NULL, NULL, "sim", "data/scenarios/kepler-leo-pd.ini", "-o", dir, "--duration", "20",
				     "--set", "output.channels=time,q_bi,q_target_bi,rate_b,h_w,t_ctrl_b,t_srp_b", "--quiet",
				     NULL), ==, 0);
	g_assert_cmpint(umb_test_run(&out, NULL, "analyze", csv, "--window", "5", "--json", NULL), ==, 0);
	double ape = J(out, "ape", "angle", "max_rad");
	g_assert_true(isfinite(ape) && ape >= 0 && ape < G_PI);
	g_assert_nonnull(strstr(out, "\"t_ctrl_b\""));
	g_free(out);
	g_free(csv);
	g_free(dir);
}

static void expect_refused(const char *what, const char *needle, const char *const *args)
{
	char *err = NULL;
	int rc = umb_test_run_argv(NULL, &err, args);
	if (rc != 2 || !strstr(err, needle))
		g_error("%s: exit %d, stderr '%s' (expected 2 and '%s')", what, rc, err, needle);
	g_free(err);
}

static void test_bad_input(void)
{
	char *csv = tpath("series.csv"), *bad = tpath("bad.csv"), *not = tpath("notime.csv"), *ser = tpath("never.csv");
	write_series_csv(csv);
	g_assert_true(g_file_set_contents(bad, "time_s,q_bi_w\n0,1\n0.1,x1\n", -1, NULL));
	g_assert_true(g_file_set_contents(not, "t,q_bi_w\n0,1\n", -1, NULL));
	expect_refused("bad field", ":3: field 2", (const char *const[]){ "analyze", bad, NULL });
	expect_refused("no time", "no time_s column", (const char *const[]){ "analyze", not, NULL });
	expect_refused("window 0", "--window '0'", (const char *const[]){ "analyze", csv, "--window", "0", "--series", ser, NULL });
	expect_refused("window nan", "--window 'nan'", (const char *const[]){ "analyze", csv, "--window", "nan", NULL });
	expect_refused("bad target", "--target", (const char *const[]){ "analyze", csv, "--target", "0,0,0,0", NULL });
	expect_refused("bad estimate", "--estimate", (const char *const[]){ "analyze", csv, "--estimate", "ekf_q_bi", NULL });
	expect_refused("from after the end", "--from", (const char *const[]){ "analyze", csv, "--from", "1e6", NULL });
	expect_refused("missing file", "analyze", (const char *const[]){ "analyze", "/nonexistent.csv", NULL });
	g_assert_false(g_file_test(ser, G_FILE_TEST_EXISTS));
	g_free(csv);
	g_free(bad);
	g_free(not);
	g_free(ser);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	tmpdir = g_dir_make_tmp("umbra-analyze-XXXXXX", NULL);
	g_test_add_func("/analyze/synthetic", test_synthetic);
	g_test_add_func("/analyze/settling", test_settling);
	g_test_add_func("/analyze/slew-reference", test_slew_reference);
	g_test_add_func("/analyze/sim-csv", test_sim_csv);
	g_test_add_func("/analyze/bad-input", test_bad_input);
	int rc = g_test_run();
	umb_test_rm_rf(tmpdir);
	g_free(tmpdir);
	return rc;
}
