/* Rate- and acceleration-limited eigen-axis slews (umbra/guidance.h, [slew]).
 * Known answers: the closed-form slew time and peak rate of the trapezoidal
 * and the bang-bang profile (T = Theta / w_max + w_max / a_max, or
 * 2 sqrt(Theta / a_max) with peak sqrt(Theta a_max)); the limits hold at
 * every instant; the profile's angle is the integral of its rate; the
 * reference quaternion's derivative is -1/2 [0 w_ref] (x) q_ref.  In closed
 * loop (umbra sim, ideal sensors, quaternion-pd with feed-forward) a 30 deg
 * rest-to-rest slew about a principal axis is tracked to the integration
 * error, its peak body rate is the rate limit, and it ends at T; the
 * q_target_bi channel is that reference while it runs; bad keys
 * exit 2 naming [slew] and the key, nothing written. */
#include <math.h>
#include <string.h>

#include <glib.h>
#include <glib/gstdio.h>

#include "testutil.h"
#include "umbra/guidance.h"
#include "umbra/vecmath.h"

#define DEG (M_PI / 180.0)

static char *tmpdir;

/* Sample the profile densely: limits hold, angle = integral of rate
 * (Simpson over each piece is exact for the quadratic pieces). */
static void check_profile(const struct umb_slew_profile *p)
{
	const int n = 200000;
	double h = p->t_total_s / n, integ = 0, worst = 0, w_prev = 0;
	for (int k = 0; k <= n + 10; k++) {
		double t = k * h, th, w, a;
		umb_slew_eval(p, t, &th, &w, &a);
		g_assert_cmpfloat(w, <=, p->max_rate_rad_s * (1 + 1e-15));
		g_assert_cmpfloat(w, >=, 0);
		g_assert_cmpfloat(fabs(a), <=, p->max_accel_rad_s2);
		/* the rate moves by at most a_max h per sample (continuity) */
		g_assert_cmpfloat(fabs(w - w_prev), <=, p->max_accel_rad_s2 * h * (1 + 1e-9));
		if (k > 0)
			integ += 0.5 * (w + w_prev) * h;
		if (k <= n)
			worst = fmax(worst, fabs(integ - th));
		w_prev = w;
	}
	/* the trapezoid rule on a piecewise-linear rate: exact but for the
	 * samples straddling a corner, O(a_max h^2) each */
	g_assert_cmpfloat(worst, <=, 4 * p->max_accel_rad_s2 * h * h + 1e-12 * p->angle_rad);
	{
		double th_end, w_end;
		umb_slew_eval(p, p->t_total_s, &th_end, &w_end, NULL);
		g_assert_cmpfloat(th_end, ==, p->angle_rad);
		g_assert_cmpfloat(w_end, ==, 0);
	}
}

static void test_profile_trapezoid(void)
{
	/* 30 deg, 0.5 deg/s, 0.02 deg/s^2: w^2/a = 12.5 deg < 30 deg, so the rate
	 * limit is reached: T = 30/0.5 + 0.5/0.02 = 85 s, coast 35 s */
	struct umb_slew_profile p;
	g_assert_cmpint(umb_slew_plan(30 * DEG, 0.5 * DEG, 0.02 * DEG, &p, NULL), ==, UMB_OK);
	umb_assert_rel(p.t_total_s, 85.0, 1e-14, "trapezoid slew time");
	umb_assert_rel(p.t_accel_s, 25.0, 1e-14, "acceleration time");
	umb_assert_rel(p.t_coast_s, 35.0, 1e-14, "coast time");
	umb_assert_rel(p.peak_rate_rad_s, 0.5 * DEG, 1e-15, "peak rate");
	check_profile(&p);
	g_test_message("VALIDATION|eigen-axis slew profile, trapezoid|closed form T = Theta/w + w/a (30 deg, 85 s), peak rate w|2|%.2g|1e-14|relative",
		       fabs(p.t_total_s - 85.0) / 85.0);
}

static void test_profile_bang_bang(void)
{
	/* 5 deg under 0.5 deg/s, 0.02 deg/s^2: 5 < 12.5 deg, no coast:
	 * T = 2 sqrt(5 / 0.02) = 31.6228 s, peak sqrt(5 * 0.02) = 0.31623 deg/s */
	struct umb_slew_profile p;
	g_assert_cmpint(umb_slew_plan(5 * DEG, 0.5 * DEG, 0.02 * DEG, &p, NULL), ==, UMB_OK);
	umb_assert_rel(p.t_total_s, 2 * sqrt(250.0), 1e-14, "bang-bang slew time");
	umb_assert_rel(p.peak_rate_rad_s, sqrt(5 * 0.02) * DEG, 1e-14, "bang-bang peak rate");
	g_assert_cmpfloat(p.t_coast_s, ==, 0);
	check_profile(&p);
	/* the boundary case: Theta = w^2 / a reaches the limit for an instant */
	g_assert_cmpint(umb_slew_plan(12.5 * DEG, 0.5 * DEG, 0.02 * DEG, &p, NULL), ==, UMB_OK);
	umb_assert_rel(p.t_total_s, 50.0, 1e-14, "boundary slew time");
	umb_assert_abs(p.t_coast_s, 0, 1e-13, "boundary coast");
	check_profile(&p);
	/* zero angle: nothing to do */
	g_assert_cmpint(umb_slew_plan(0, 0.5 * DEG, 0.02 * DEG, &p, NULL), ==, UMB_OK);
	g_assert_cmpfloat(p.t_total_s, ==, 0);
	/* bad limits */
	struct umb_err e = { 0 };
	g_assert_cmpint(umb_slew_plan(1, 0, 1, &p, &e), ==, UMB_ERR_INVALID);
	g_assert_nonnull(strstr(e.msg, "max_rate_rad_s"));
	g_assert_cmpint(umb_slew_plan(1, 1, -1, &p, &e), ==, UMB_ERR_INVALID);
	g_assert_nonnull(strstr(e.msg, "max_accel_rad_s2"));
	g_assert_cmpint(umb_slew_plan(NAN, 1, 1, &p, &e), ==, UMB_ERR_INVALID);
}

/* The reference moves as the kinematics q' = -1/2 [0 w] (x) q say, and its
 * rate is the derivative of w (central differences, error O(h^2)). */
static void test_reference_kinematics(void)
{
	struct umb_slew_profile p;
	const double axis[3] = { 0.48, -0.6, 0.64 }; /* unit */
	double q0[4] = { 0.9, 0.1, -0.3, 0.3 }, worst_q = 0, worst_w = 0;
	umb_q_normalize(q0);
	g_assert_cmpint(umb_slew_plan(40 * DEG, 1 * DEG, 0.05 * DEG, &p, NULL), ==, UMB_OK);
	for (double t = 0.37; t < p.t_total_s; t += 1.3) {
		const double h = 1e-3;
		double qa[4], qb[4], q[4], wa[3], wb[3], w[3], dwa[3], dw[3], dq[4];
		umb_slew_reference(&p, q0, axis, t - h, qa, wa, dwa);
		umb_slew_reference(&p, q0, axis, t + h, qb, wb, dwa);
		umb_slew_reference(&p, q0, axis, t, q, w, dw);
		umb_q_deriv(dq, q, w);
		for (int i = 0; i < 4; i++)
			worst_q = fmax(worst_q, fabs((qb[i] - qa[i]) / (2 * h) - dq[i]));
		/* skip the corners of the profile, where w' jumps */
		if (fabs(t - p.t_accel_s) > 2 * h && fabs(t - p.t_accel_s - p.t_coast_s) > 2 * h)
			for (int i = 0; i < 3; i++)
				worst_w = fmax(worst_w, fabs((wb[i] - wa[i]) / (2 * h) - dw[i]));
	}
	/* |q'''| h^2 / 6 with |q'''| ~ (w_max / 2)^3 + ...: far below 1e-10 */
	g_assert_cmpfloat(worst_q, <=, 1e-10);
	g_assert_cmpfloat(worst_w, <=, 1e-12);
	{
		/* the end: q_ref(T) = [cos(Theta/2), u sin(Theta/2)] (x) q0 */
		double q[4], w[3], dw[3], dq[4], qc[4], r[4];
		umb_slew_reference(&p, q0, axis, p.t_total_s + 5, q, w, dw);
		umb_q_from_axis_angle(dq, axis, 40 * DEG);
		umb_q_mul(r, dq, q0);
		umb_q_conj(qc, r);
		umb_q_mul(dq, q, qc);
		umb_assert_abs(2 * asin(umb_v3_norm(dq + 1)), 0, 1e-15, "slew end attitude");
		g_assert_cmpfloat(umb_v3_norm(w), ==, 0);
	}
}

/* A scenario with ideal sensors, no disturbances, three orthogonal wheels
 * (no limits) and a 30 deg slew about body x from start_s = 10 s. */
static char *write_scenario(const char *name, const char *slew_extra)
{
	char *path = g_build_filename(tmpdir, name, NULL);
	/* q_from: 30 deg about body x off the final attitude (identity) */
	char *text = g_strdup_printf(
		"[simulation]\nepoch = 2024-06-21T00:00:00\nduration_s = 140\nstep_s = 0.1\nintegrator = rk4\nseed = 3\n"
		"[output]\nfile = slew.csv\nevery = 1\n"
		"channels = time,q_bi,rate_b,slew_q_ref_bi,slew_w_ref,slew_angle,slew_active,t_ctrl_b\n"
		"[spacecraft]\nmass_kg = 130\ninertia_kgm2 = 22, 25, 14\ndisturbances = none\n"
		"[orbit]\ntype = elements\na_m = 6978137\ne = 0.001\ni_deg = 5\nraan_deg = 0\nargp_deg = 0\nnu_deg = 0\n"
		"[attitude]\ntype = quaternion\nq_bi = 0.9659258262890683, 0.25881904510252074, 0, 0\nw_b_rad_s = 0, 0, 0\n"
		"[wheels]\ncount = 3\naxes = 1,0,0, 0,1,0, 0,0,1\ninertia_kgm2 = 0.005\n"
		"[controller]\nlaw = quaternion-pd\nkp_Nm = 0.12\nkd_Nms = 2.2\n"
		"target_q_bi = 0.9659258262890683, 0.25881904510252074, 0, 0\n"
		"[slew]\nstart_s = 10\nto_q_bi = 1, 0, 0, 0\nmax_rate_rad_s = 0.008726646259971648\n"
		"max_accel_rad_s2 = 0.00034906585039886593\n%s",
		slew_extra);
	g_assert_true(g_file_set_contents(path, text, -1, NULL));
	g_free(text);
	return path;
}

struct loop_result {
	double peak_rad_s, t_peak_s, worst_track_rad, worst_end_rad, t_active_end_s;
};

/* Run the slew scenario with the given wheel spin inertia and measure it. */
static void run_loop(const char *tag, const char *wheel_inertia, struct loop_result *r)
{
	char *scen = write_scenario("slew.ini", ""), *out = g_build_filename(tmpdir, tag, NULL);
	char *csv = g_build_filename(out, "slew.csv", NULL), *text, **lines, *set;
	int n = 0;
	memset(r, 0, sizeof *r);
	r->t_active_end_s = -1;
	set = g_strdup_printf("wheels.inertia_kgm2=%s", wheel_inertia);
	g_assert_cmpint(umb_test_run(NULL, NULL, "sim", scen, "-o", out, "--set", set, NULL), ==, 0);
	g_assert_true(g_file_get_contents(csv, &text, NULL, NULL));
	lines = g_strsplit(text, "\n", -1);
	for (int i = 0; lines[i]; i++) {
		double v[20], qc[4], dq[4];
		if (!*lines[i] || lines[i][0] == '#' || lines[i][0] == 't')
			continue;
		char **f = g_strsplit(lines[i], ",", -1);
		g_assert_cmpuint(g_strv_length(f), ==, 20);
		for (int k = 0; k < 20; k++)
			v[k] = g_ascii_strtod(f[k], NULL);
		g_strfreev(f);
		n++;
		/* columns: t, q_bi (4), rate_b (3), slew_q_ref_bi (4), slew_w_ref (3), angle, active, t_ctrl_b (3) */
		double w = umb_v3_norm(v + 5);
		if (w > r->peak_rad_s) {
			r->peak_rad_s = w;
			r->t_peak_s = v[0];
		}
		if (v[0] < 10) {
			g_assert_true(isnan(v[8]));  /* no reference before the start */
			continue;
		}
		umb_q_conj(qc, v + 8);
		umb_q_mul(dq, v + 1, qc);
		r->worst_track_rad = fmax(r->worst_track_rad, 2 * asin(fmin(1, umb_v3_norm(dq + 1))));
		if (v[16] == 1)
			r->t_active_end_s = v[0];
		if (v[0] >= 95) {
			/* after T = 85 s from the start: at rest on the final attitude */
			double qf[4] = { 1, 0, 0, 0 };
			umb_q_conj(qc, qf);
			umb_q_mul(dq, v + 1, qc);
			r->worst_end_rad = fmax(r->worst_end_rad, 2 * asin(fmin(1, umb_v3_norm(dq + 1))));
			g_assert_cmpfloat(v[15], ==, 30 * DEG);
			g_assert_cmpfloat(v[16], ==, 0);
		}
	}
	g_assert_cmpint(n, ==, 1401);
	g_test_message("closed-loop slew, wheel inertia %s kg m^2: peak rate %.10g deg/s at %.1f s, worst tracking "
		       "error %.3g deg, end error %.3g deg", wheel_inertia, r->peak_rad_s / DEG, r->t_peak_s,
		       r->worst_track_rad / DEG, r->worst_end_rad / DEG);
	g_strfreev(lines);
	g_free(set);
	g_free(text);
	g_free(csv);
	g_free(out);
	g_free(scen);
}

static void test_closed_loop(void)
{
	struct loop_result r;
	/* Wheels of negligible spin inertia: the controller's nominal inertia
	 * (wheels included) is the body's, the feed-forward I a_max is exact and
	 * the loop follows the reference to the RK4 error (principal axis, no
	 * disturbance).  Measured: peak rate 1.3e-9 relative, tracking 1.5e-8 deg. */
	run_loop("out-ideal", "1e-7", &r);
	/* the reference turns until 10 + 85 s (its last moving row one step before) */
	umb_assert_abs(r.t_active_end_s, 94.9, 1e-9, "end of the slew (s)");
	umb_assert_rel(r.peak_rad_s, 0.5 * DEG, 1e-7, "peak body rate of the slew");
	g_assert_cmpfloat(r.t_peak_s, >=, 10 + 25 - 0.1);  /* in the coast */
	g_assert_cmpfloat(r.t_peak_s, <=, 10 + 60 + 0.1);
	g_assert_cmpfloat(r.worst_track_rad, <=, 1e-7 * DEG);
	g_assert_cmpfloat(r.worst_end_rad, <=, 1e-7 * DEG);
	g_test_message("VALIDATION|eigen-axis slew in closed loop (quaternion-pd + feed-forward, ideal sensors)|peak rate = w_max, 30 deg done at T = 85 s, tracking error|1|%.2g|1e-7|deg",
		       r.worst_track_rad / DEG);
	/* 5 g m^2 wheels: the body's inertia about x is 22 - 0.005 kg m^2, so
	 * the feed-forward over-accelerates by 0.005/22 = 2.3e-4 until the PD
	 * catches it: peak rate within 1e-3, tracking within 0.002 deg (measured
	 * 0.00077 deg), the end attitude within 0.002 deg */
	run_loop("out-wheels", "0.005", &r);
	umb_assert_rel(r.peak_rad_s, 0.5 * DEG, 1e-3, "peak body rate, 5 g m^2 wheels");
	g_assert_cmpfloat(r.worst_track_rad, <=, 0.002 * DEG);
	g_assert_cmpfloat(r.worst_end_rad, <=, 0.002 * DEG);
}

/* Text from `from` to `to` (exclusive) of s, newly allocated. */
static char *between(const char *s, const char *from, const char *to)
{
	const char *a = strstr(s, from), *b = a ? strstr(a, to) : NULL;
	g_assert_nonnull(a);
	g_assert_nonnull(b);
	return g_strndup(a, (gsize)(b - a));
}

/* The q_target_bi channel is what the controller is commanded to: the
 * scenario's target_q_bi before the [slew] starts, its reference (the same
 * bytes as slew_q_ref_bi) from the start on, the end attitude after it.
 * umbra analyze then gives the same indices from q_target_bi alone as from
 * the slew_q_ref_bi columns. */
static void test_target_channel(void)
{
	static const char *const old_ch = "channels = time,q_bi,rate_b,slew_q_ref_bi,slew_w_ref,slew_angle,slew_active,t_ctrl_b\n";
	char *scen = write_scenario("target.ini", ""), *text, *csv_text, **lines;
	char *out = g_build_filename(tmpdir, "out-target", NULL), *csv = g_build_filename(out, "slew.csv", NULL);
	char *csv2 = g_build_filename(tmpdir, "target-only.csv", NULL), *j1 = NULL, *j2 = NULL;
	const double q_scen[4] = { 0.9659258262890683, 0.25881904510252074, 0, 0 };
	GString *s, *stripped = g_string_new("");
	int n_before = 0, n_slew = 0;
	double worst_before = 0;
	g_assert_true(g_file_get_contents(scen, &text, NULL, NULL));
	char *p = strstr(text, old_ch);
	g_assert_nonnull(p);
	s = g_string_new_len(text, p - text);
	g_string_append(s, "channels = time,q_bi,q_target_bi,slew_q_ref_bi\n");
	g_string_append(s, p + strlen(old_ch));
	g_assert_true(g_file_set_contents(scen, s->str, -1, NULL));
	g_assert_cmpint(umb_test_run(NULL, NULL, "sim", scen, "-o", out, NULL), ==, 0);
	g_assert_true(g_file_get_contents(csv, &csv_text, NULL, NULL));
	lines = g_strsplit(csv_text, "\n", -1);
	for (int i = 0; lines[i]; i++) {
		char **f;
		double t, qt[4];
		if (!*lines[i] || lines[i][0] == '#') {
			g_string_append_printf(stripped, "%s\n", lines[i]);
			continue;
		}
		f = g_strsplit(lines[i], ",", -1);
		g_assert_cmpuint(g_strv_length(f), ==, 13);
		/* the same CSV without the slew columns (header included) */
		g_string_append_printf(stripped, "%s,%s,%s,%s,%s,%s,%s,%s,%s\n", f[0], f[1], f[2], f[3], f[4], f[5],
				       f[6], f[7], f[8]);
		if (lines[i][0] == 't') {
			g_assert_cmpstr(f[5], ==, "q_target_bi_w");
			g_assert_cmpstr(f[9], ==, "slew_q_ref_bi_w");
			g_strfreev(f);
			continue;
		}
		g_assert_cmpint(umb_test_sscanf_c(f[0], "%lf", &t), ==, 1);
		for (int k = 0; k < 4; k++)
			g_assert_cmpint(umb_test_sscanf_c(f[5 + k], "%lf", &qt[k]), ==, 1);
		if (t < 10) {
			for (int k = 0; k < 4; k++)
				worst_before = fmax(worst_before, fabs(qt[k] - q_scen[k]));
			n_before++;
		} else {
			/* the reference the controller follows, printed identically */
			for (int k = 0; k < 4; k++)
				g_assert_cmpstr(f[5 + k], ==, f[9 + k]);
			if (t >= 95) {
				g_assert_cmpfloat(qt[0], ==, 1);
				g_assert_cmpfloat(qt[1], ==, 0);
			}
			n_slew++;
		}
		g_strfreev(f);
	}
	g_assert_cmpint(n_before, ==, 100);
	g_assert_cmpint(n_slew, ==, 1301);
	g_assert_cmpfloat(worst_before, <=, 1e-16);
	g_assert_true(g_file_set_contents(csv2, stripped->str, -1, NULL));
	/* analyze: slew_q_ref_bi columns (q_target_bi before) vs q_target_bi alone */
	g_assert_cmpint(umb_test_run(&j1, NULL, "analyze", csv, "--json", NULL), ==, 0);
	g_assert_cmpint(umb_test_run(&j2, NULL, "analyze", csv2, "--json", NULL), ==, 0);
	g_assert_nonnull(strstr(j1, "slew_q_ref_bi columns (q_target_bi before the slew)"));
	g_assert_nonnull(strstr(j2, "\"q_target_bi columns\""));
	char *i1 = between(j1, "\"window_s\"", "\"momentum\""), *i2 = between(j2, "\"window_s\"", "\"momentum\"");
	g_assert_cmpstr(i1, ==, i2);
	g_test_message("q_target_bi: scenario target before the slew (%d rows, within %.2g), = slew_q_ref_bi "
		       "byte for byte on %d rows; umbra analyze indices identical from either", n_before, worst_before,
		       n_slew);
	g_free(i1);
	g_free(i2);
	g_free(j1);
	g_free(j2);
	g_strfreev(lines);
	g_string_free(stripped, TRUE);
	g_string_free(s, TRUE);
	g_free(csv_text);
	g_free(text);
	g_free(csv2);
	g_free(csv);
	g_free(out);
	g_free(scen);
}

/* Bad [slew] keys: exit 2 naming the group and the key, nothing written. */
static void test_bad_keys(void)
{
	static const struct { const char *extra, *key; } cases[] = {
		{ "to_q_bi = 1, 1, 0, 0\n", "to_q_bi" },
	};
	static const char *const sets[][2] = {
		{ "slew.max_rate_rad_s=0", "max_rate_rad_s" },
		{ "slew.max_accel_rad_s2=-1", "max_accel_rad_s2" },
		{ "slew.start_s=-5", "start_s" },
	};
	for (size_t i = 0; i < G_N_ELEMENTS(cases); i++) {
		char *scen = write_scenario("bad.ini", ""), *text, *err = NULL;
		char *out = g_build_filename(tmpdir, "bad-out", NULL);
		g_assert_true(g_file_get_contents(scen, &text, NULL, NULL));
		/* replace the to_q_bi line */
		char *p = strstr(text, "to_q_bi = 1, 0, 0, 0\n");
		g_assert_nonnull(p);
		GString *s = g_string_new_len(text, p - text);
		g_string_append(s, cases[i].extra);
		g_string_append(s, p + strlen("to_q_bi = 1, 0, 0, 0\n"));
		g_assert_true(g_file_set_contents(scen, s->str, -1, NULL));
		g_assert_cmpint(umb_test_run(NULL, &err, "sim", scen, "-o", out, NULL), ==, 2);
		g_assert_nonnull(strstr(err, "[slew]"));
		g_assert_nonnull(strstr(err, cases[i].key));
		g_assert_false(g_file_test(out, G_FILE_TEST_EXISTS));
		g_string_free(s, TRUE);
		g_free(text);
		g_free(err);
		g_free(out);
		g_free(scen);
	}
	for (size_t i = 0; i < G_N_ELEMENTS(sets); i++) {
		char *scen = write_scenario("bad2.ini", ""), *err = NULL;
		char *out = g_build_filename(tmpdir, "bad2-out", NULL);
		g_assert_cmpint(umb_test_run(NULL, &err, "sim", scen, "-o", out, "--set", sets[i][0], NULL), ==, 2);
		g_assert_nonnull(strstr(err, "slew"));
		g_assert_nonnull(strstr(err, sets[i][1]));
		g_assert_false(g_file_test(out, G_FILE_TEST_EXISTS));
		g_free(err);
		g_free(out);
		g_free(scen);
	}
}

int main(int argc, char **argv)
{
	int rc;
	g_test_init(&argc, &argv, NULL);
	tmpdir = g_dir_make_tmp("umbra-slew-XXXXXX", NULL);
	g_test_add_func("/slew/profile/trapezoid", test_profile_trapezoid);
	g_test_add_func("/slew/profile/bang-bang", test_profile_bang_bang);
	g_test_add_func("/slew/reference/kinematics", test_reference_kinematics);
	g_test_add_func("/slew/closed-loop/30deg", test_closed_loop);
	g_test_add_func("/slew/target-channel", test_target_channel);
	g_test_add_func("/slew/bad-keys", test_bad_keys);
	rc = g_test_run();
	umb_test_rm_rf(tmpdir);
	g_free(tmpdir);
	return rc;
}
