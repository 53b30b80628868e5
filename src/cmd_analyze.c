/* umbra analyze OUT.csv [--window S] [--json]: ECSS-E-ST-60-10C pointing indices
 * (APE, MPE and RPE over a window, AKE), settling time, momentum and torque
 * budgets of a simulation CSV; --series writes the indices per sample for umbra plot. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <glib.h>

#include "umbra/cnum.h"
#include "analyze.h"
#include "analyze_psd.h"
#include "json.h"
#include "tool.h"
#include "umbra-config.h"

#define CMD "analyze"
#define RAD2ARCSEC (180.0 / G_PI * 3600.0)

static const char *const axis_name[4] = { "x", "y", "z", "angle" };

static const char *const interpretation =
	"temporal (ECSS-E-ST-60-10C 4.2.3: one realisation, statistics over the samples of the span); "
	"p95 and p99_73 are the levels the absolute error stays below for 95 % and 99.73 % of the time";

static void json_index(struct json *j, const char *key, const struct analyze_index *ix)
{
	json_key(j, key);
	json_begin_object(j);
	for (int k = 0; k < 4; k++) {
		const struct umb_stats *s = &ix->axis[k];
		json_key(j, axis_name[k]);
		json_begin_object(j);
		json_kv_int(j, "samples", (long long)s->n);
		json_kv_double(j, "max_rad", s->max);
		json_kv_double(j, "p99_73_rad", s->p99_73);
		json_kv_double(j, "p95_rad", s->p95);
		json_kv_double(j, "rms_rad", s->rms);
		json_kv_double(j, "mean_rad", s->mean);
		json_end_object(j);
	}
	json_end_object(j);
}

static void print_index(const char *label, const struct analyze_index *ix)
{
	printf("  %-4s %-6s %12s %12s %12s %12s  (arcsec)\n", label, "axis", "max", "p99.73", "p95", "rms");
	for (int k = 0; k < 4; k++) {
		const struct umb_stats *s = &ix->axis[k];
		printf("       %-6s %12.4f %12.4f %12.4f %12.4f\n", axis_name[k], s->max * RAD2ARCSEC,
		       s->p99_73 * RAD2ARCSEC, s->p95 * RAD2ARCSEC, s->rms * RAD2ARCSEC);
	}
}

static void write_json(FILE *f, const char *path, const struct analyze_result *r)
{
	struct json j;
	json_init(&j, f, 1);
	json_begin_object(&j);
	json_kv_string(&j, "file", path);
	json_kv_int(&j, "rows", (long long)r->rows);
	json_kv_int(&j, "samples", (long long)r->used);
	json_kv_double(&j, "from_s", r->from_s);
	json_kv_double(&j, "to_s", r->to_s);
	json_kv_string(&j, "statistics", interpretation);
	if (r->has_att) {
		json_kv_string(&j, "target", r->target_from);
		json_kv_double(&j, "window_s", r->window_s);
		json_kv_int(&j, "windows", (long long)r->windows);
		json_index(&j, "ape", &r->ape);
		json_index(&j, "mpe", &r->mpe);
		json_index(&j, "rpe", &r->rpe);
		if (r->has_ake) {
			json_kv_string(&j, "estimate", r->estimate);
			json_index(&j, "ake", &r->ake);
		}
		json_key(&j, "settling");
		json_begin_object(&j);
		json_kv_double(&j, "bound_rad", r->settle_bound_rad);
		json_kv_double(&j, "time_s", r->settle_s); /* null: not settled */
		json_kv_double(&j, "ape_final_rad", r->ape_final_rad);
		json_end_object(&j);
	}
	if (r->has_rate) {
		json_kv_double(&j, "rate_max_rad_s", r->rate_max_rad_s);
		json_kv_double(&j, "rate_final_rad_s", r->rate_final_rad_s);
	}
	json_key(&j, "momentum");
	json_begin_object(&j);
	json_kv_double(&j, "wheel_max_abs_Nms", r->wheel_max_abs_all_Nms);
	json_key(&j, "wheels");
	json_begin_array(&j);
	for (int w = 0; w < r->n_wheels; w++) {
		json_begin_object(&j);
		json_kv_string(&j, "column", r->wheel_col[w]);
		json_kv_double(&j, "max_abs_Nms", r->wheel_max_abs_Nms[w]);
		json_kv_double(&j, "final_Nms", r->wheel_final_Nms[w]);
		json_end_object(&j);
	}
	json_end_array(&j);
	json_end_object(&j);
	json_key(&j, "torque");
	json_begin_object(&j);
	for (int t = 0; t < ANALYZE_N_TORQUES; t++) {
		const struct analyze_torque *q = &r->torque[t];
		if (!q->present)
			continue;
		json_key(&j, q->name);
		json_begin_object(&j);
		json_kv_doubles(&j, "max_abs_Nm", q->max_abs_Nm, 3);
		json_kv_doubles(&j, "rms_Nm", q->rms_Nm, 3);
		json_kv_doubles(&j, "integral_Nms", q->integral_Nms, 3);
		json_end_object(&j);
	}
	json_end_object(&j);
	json_end_object(&j);
	json_finish(&j);
}

static void print_text(const char *path, const struct analyze_result *r)
{
	printf("%s: %zu samples, t = %.9g .. %.9g s (of %zu rows)\n", path, r->used, r->from_s, r->to_s, r->rows);
	printf("statistics: %s\n", interpretation);
	if (r->has_att) {
		printf("pointing (ECSS-E-ST-60-10C), target from %s, window %g s (%zu complete):\n", r->target_from,
		       r->window_s, r->windows);
		print_index("APE", &r->ape);
		print_index("MPE", &r->mpe);
		print_index("RPE", &r->rpe);
		if (r->has_ake) {
			printf("  knowledge: %s against the truth\n", r->estimate);
			print_index("AKE", &r->ake);
		}
		if (isfinite(r->settle_s))
			printf("settling: APE below %.6g deg from t = %.9g s after the first sample (final APE %.6g deg)\n",
			       r->settle_bound_rad * 180 / G_PI, r->settle_s, r->ape_final_rad * 180 / G_PI);
		else
			printf("settling: APE not below %.6g deg at the end (final APE %.6g deg)\n",
			       r->settle_bound_rad * 180 / G_PI, r->ape_final_rad * 180 / G_PI);
	} else {
		printf("pointing: no q_bi columns\n");
	}
	if (r->has_rate)
		printf("rate: max %.6g deg/s, final %.6g deg/s\n", r->rate_max_rad_s * 180 / G_PI,
		       r->rate_final_rad_s * 180 / G_PI);
	if (r->n_wheels) {
		printf("momentum budget (wheels):\n");
		for (int w = 0; w < r->n_wheels; w++)
			printf("  %-16s max |h| %.6g N m s, final %.6g N m s\n", r->wheel_col[w], r->wheel_max_abs_Nms[w],
			       r->wheel_final_Nms[w]);
	}
	int any = 0;
	for (int t = 0; t < ANALYZE_N_TORQUES; t++) {
		const struct analyze_torque *q = &r->torque[t];
		if (!q->present)
			continue;
		if (!any++)
			printf("torque budget (per axis x, y, z):\n");
		printf("  %-10s max |T| %.4g %.4g %.4g N m, rms %.4g %.4g %.4g N m, integral %.4g %.4g %.4g N m s\n",
		       q->name, q->max_abs_Nm[0], q->max_abs_Nm[1], q->max_abs_Nm[2], q->rms_Nm[0], q->rms_Nm[1],
		       q->rms_Nm[2], q->integral_Nms[0], q->integral_Nms[1], q->integral_Nms[2]);
	}
}

/* time, then x, y, z, angle of each index (rad), NaN where not defined. */
static int write_series(const char *path, const struct analyze_result *r, struct umb_err *err)
{
	static const char *const ix[4] = { "ape", "mpe", "rpe", "ake" };
	const double *v[4] = { r->ape_s, r->mpe_s, r->rpe_s, r->ake_s };
	GString *s = g_string_new("");
	char buf[64];
	int rc;
	g_string_append_printf(s, "# umbra analyze %s\n# ECSS-E-ST-60-10C indices per sample, rad, body axes\ntime_s",
			       UMBRA_VERSION);
	for (int i = 0; i < 4; i++)
		for (int k = 0; k < 4; k++)
			g_string_append_printf(s, ",%s%s%s_rad", ix[i], k < 3 ? "_" : "", k < 3 ? axis_name[k] : "");
	g_string_append_c(s, '\n');
	for (size_t n = 0; n < r->used; n++) {
		umb_snprintf_c(buf, sizeof buf, "%.17g", umb_plus_zero(r->t_s[n]));
		g_string_append(s, buf);
		for (int i = 0; i < 4; i++)
			for (int k = 0; k < 4; k++) {
				umb_snprintf_c(buf, sizeof buf, ",%.17g", umb_plus_zero(v[i][4 * n + k]));
				g_string_append(s, buf);
			}
		g_string_append_c(s, '\n');
	}
	rc = tool_make_parent(path, err) ? -1 : tool_write_atomic(path, s->str, s->len, err);
	g_string_free(s, TRUE);
	return rc;
}

static int parse_number(const char *opt, const char *text, double *v, int positive)
{
	double d = 0;
	if (tool_parse_number(text, &d) || (positive ? !(d > 0) : 0))
		return tool_fail(CMD, "%s '%s': expected a finite%s number", opt, text, positive ? " positive" : "");
	*v = d;
	return 0;
}

int cmd_analyze(int argc, char **argv)
{
	char *window = NULL, *from = NULL, *settle = NULL, *target = NULL, *estimate = NULL, *series = NULL;
	char *psd = NULL, *psd_out = NULL, *psd_seg = NULL;
	gboolean as_json = FALSE;
	GOptionEntry entries[] = {
		{ "window", 0, 0, G_OPTION_ARG_STRING, &window, "RPE/MPE window length (s, default 10)", "S" },
		{ "from", 0, 0, G_OPTION_ARG_STRING, &from, "Statistics over t >= S only (s since the epoch; default: all)", "S" },
		{ "settle-deg", 0, 0, G_OPTION_ARG_STRING, &settle, "Settling bound on the APE angle (deg, default 0.1)", "DEG" },
		{ "target", 0, 0, G_OPTION_ARG_STRING, &target, "Target attitude q_bi (default: the slew_q_ref_bi columns where set, else q_target_bi)", "W,X,Y,Z" },
		{ "estimate", 0, 0, G_OPTION_ARG_STRING, &estimate, "Estimated-attitude channel for the AKE (default ekf_q_bi, else st_q_bi)", "CHANNEL" },
		{ "series", 0, 0, G_OPTION_ARG_FILENAME, &series, "Write the indices per sample as CSV (for umbra plot)", "FILE.csv" },
		{ "json", 0, 0, G_OPTION_ARG_NONE, &as_json, "JSON output", NULL },
		{ "psd", 0, 0, G_OPTION_ARG_STRING, &psd, "Power spectral density of these channels' columns instead of the indices (e.g. los_i,rate_b)", "CHANNELS" },
		{ "psd-out", 0, 0, G_OPTION_ARG_FILENAME, &psd_out, "CSV the PSD is written to (with --psd; for umbra plot --x frequency_Hz)", "FILE.csv" },
		{ "psd-segment-s", 0, 0, G_OPTION_ARG_STRING, &psd_seg, "Welch segment length (s, default 100: resolution 0.01 Hz)", "S" },
		{ NULL },
	};
	GOptionContext *ctx = g_option_context_new("OUT.csv - pointing indices, settling, momentum and torque budgets");
	GError *gerr = NULL;
	struct analyze_opts o = { .window_s = 10, .from_s = -INFINITY, .settle_rad = 0.1 * G_PI / 180 };
	struct analyze_result r;
	struct csv c;
	struct umb_err err = { 0 };
	int rc = TOOL_EXIT_USAGE;

	memset(&r, 0, sizeof r);
	memset(&c, 0, sizeof c);
	tool_options_add(ctx, entries);
	g_option_context_set_description(ctx,
		"Reads a CSV of umbra sim (columns time_s, q_bi_w..z, and q_target_bi_w..z or --target;\n"
		"a [slew] reference slew_q_ref_bi_w..z is the target from the slew's start on;\n"
		"st_q_bi/ekf_q_bi for the knowledge error; h_w_K_Nms; t_ctrl_b/t_srp_b/t_drag_b/t_gg_b/\n"
		"t_mag_b/t_albedo_b) and prints the ECSS-E-ST-60-10C indices: APE (target to actual),\n"
		"MPE (mean of the APE over consecutive windows of --window s from the first sample),\n"
		"RPE (APE minus its window's MPE), AKE (actual to estimated), per body axis and as the\n"
		"angle, with the temporal statistical interpretation (max, 99.73 and 95 percentiles, RMS\n"
		"of the absolute error over the samples); the settling time (APE angle within\n"
		"--settle-deg to the end); wheel momentum peaks; torque peaks, RMS and integrals.\n"
		"Units: time in s, angles in arcsec (text) and rad (JSON, --series), momentum N m s,\n"
		"torque N m.\n"
		"With --psd CHANNELS: the power spectral density of those columns instead (Welch's method:\n"
		"segments of --psd-segment-s with 50 % overlap, linear trend removed, Hann window; one-sided,\n"
		"the column's unit squared per Hz), written to --psd-out, and the largest peaks printed;\n"
		"time_s must be evenly spaced ([output] every = 1).\n"
		"Exit status: 0 ok, 2 bad input (unreadable CSV naming file:line, missing columns, bad option).\n"
		"Example: umbra analyze out/kepler/kepler.csv --window 10 --series out/kepler-ape.csv\n"
		"Example: umbra analyze out/flex/flex.csv --psd los_i --psd-out out/flex/psd.csv");
	if (!g_option_context_parse(ctx, &argc, &argv, &gerr)) {
		tool_fail(CMD, "%s", gerr->message);
		g_error_free(gerr);
		goto out;
	}
	if (argc != 2) {
		tool_fail(CMD, "expected one CSV file (see --help)");
		goto out;
	}
	if ((window && parse_number("--window", window, &o.window_s, 1)) ||
	    (from && parse_number("--from", from, &o.from_s, 0)))
		goto out;
	if (settle) {
		double d = 0;
		if (parse_number("--settle-deg", settle, &d, 1))
			goto out;
		o.settle_rad = d * G_PI / 180;
	}
	if (target) {
		if (tool_parse_doubles(target, o.target_bi, 4) ||
		    !(fabs(o.target_bi[0]) + fabs(o.target_bi[1]) + fabs(o.target_bi[2]) + fabs(o.target_bi[3]) > 0)) {
			tool_fail(CMD, "--target '%s': expected four numbers W,X,Y,Z, not all zero", target);
			goto out;
		}
		o.have_target = 1;
	}
	o.estimate = estimate;
	if ((psd_out || psd_seg) && !psd) {
		tool_fail(CMD, "--psd-out and --psd-segment-s go with --psd");
		goto out;
	}
	if (psd) {
		double seg = 100;
		if (!psd_out) {
			tool_fail(CMD, "--psd needs --psd-out FILE.csv");
			goto out;
		}
		if ((psd_seg && parse_number("--psd-segment-s", psd_seg, &seg, 1)) || csv_read(argv[1], &c, CMD) ||
		    analyze_psd(&c, argv[1], psd, seg, psd_out, as_json, CMD))
			goto out;
		rc = fflush(stdout) ? TOOL_EXIT_USAGE : TOOL_EXIT_OK;
		goto out;
	}
	if (csv_read(argv[1], &c, CMD))
		goto out;
	if (analyze_csv(&c, argv[1], &o, &r, CMD))
		goto out;
	if (series && write_series(series, &r, &err)) {
		tool_fail_err(CMD, &err);
		goto out;
	}
	if (as_json)
		write_json(stdout, argv[1], &r);
	else
		print_text(argv[1], &r);
	rc = fflush(stdout) ? TOOL_EXIT_USAGE : TOOL_EXIT_OK;
out:
	analyze_free(&r);
	csv_free(&c);
	g_free(window);
	g_free(from);
	g_free(settle);
	g_free(target);
	g_free(estimate);
	g_free(series);
	g_free(psd);
	g_free(psd_out);
	g_free(psd_seg);
	g_option_context_free(ctx);
	return rc;
}
