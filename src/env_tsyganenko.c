/* umbra env tsyganenko: Tsyganenko external magnetospheric field in GSM
 * (T89c or T96_01), alone at a GSM point and tilt, or with IGRF at a time and
 * an Earth-fixed position. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <glib.h>

#include "umbra/cnum.h"
#include "umbra/frames.h"
#include "umbra/igrf.h"
#include "umbra/time.h"
#include "umbra/tsyganenko.h"

#include "env.h"
#include "env_epoch.h"
#include "json.h"
#include "tool.h"

#define CMD "env tsyganenko"
#define DEFAULT_IGRF "data/magnetic/igrf14coeffs.txt" /* below tool_data_dir() */

static int parse_num(const char *opt, const char *text, double *v)
{
	if (tool_parse_number(text, v))
		return tool_fail(CMD, "%s: expected a number, got '%s'", opt, text), -1;
	return 0;
}

/* The T96 input given by option opt: a number inside [lo, hi] (the model's
 * validity range, umbra/tsyganenko.h). */
static int parse_t96(const char *opt, const char *text, double lo, double hi, const char *unit,
		     double *v)
{
	if (!text)
		return tool_fail(CMD, "--model t96 needs --pdyn, --dst, --by and --bz (%s missing)", opt), -1;
	if (parse_num(opt, text, v))
		return -1;
	if (*v < lo || *v > hi)
		return tool_fail(CMD, "%s: %g %s outside the T96 validity range [%g, %g] %s "
				 "(Tsyganenko's T96_01 release notes)", opt, *v, unit, lo, hi, unit), -1;
	return 0;
}

/* External field of the selected model. */
static enum umb_status ext_field(int t96, int iopt, const struct umb_t96_input *in, double tilt,
				 const double r_gsm[3], double b[3], struct umb_err *err)
{
	if (t96)
		return umb_t96_field(in, tilt, r_gsm, b, err);
	return umb_t89_field(iopt, tilt, r_gsm, b, err);
}

static void mat_vec(const double m[3][3], const double v[3], double out[3])
{
	for (int i = 0; i < 3; i++)
		out[i] = m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2];
}

static void mat_t_vec(const double m[3][3], const double v[3], double out[3])
{
	for (int i = 0; i < 3; i++)
		out[i] = m[0][i] * v[0] + m[1][i] * v[1] + m[2][i] * v[2];
}

int env_tsyganenko(int argc, char **argv)
{
	char *o_model = NULL, *o_gsm = NULL, *o_tilt = NULL, *o_utc = NULL, *o_gc = NULL, *o_kp = NULL;
	char *o_igrf = NULL, *o_pdyn = NULL, *o_dst = NULL, *o_by = NULL, *o_bz = NULL;
	gint o_iopt = 0;
	gboolean o_json = FALSE;
	GOptionEntry entries[] = {
		{ "model", 0, 0, G_OPTION_ARG_STRING, &o_model, "Field model: t89 (T89c; default) or t96 (T96_01)", "t89|t96" },
		{ "gsm-re", 0, 0, G_OPTION_ARG_STRING, &o_gsm, "Position in GSM (Earth radii of 6371.2 km)", "X,Y,Z" },
		{ "tilt-rad", 0, 0, G_OPTION_ARG_STRING, &o_tilt, "Dipole tilt (rad, positive: north pole towards the Sun), with --gsm-re", "PS" },
		{ "utc", 0, 0, G_OPTION_ARG_STRING, &o_utc, "UTC epoch (ISO-8601): the tilt and GSM axes from IGRF and the Sun", "YYYY-MM-DDTHH:MM:SS" },
		{ "geocentric", 0, 0, G_OPTION_ARG_STRING, &o_gc, "Geocentric latitude, longitude (deg) and radius (km), with --utc", "LAT_DEG,LON_DEG,R_KM" },
		{ "iopt", 0, 0, G_OPTION_ARG_INT, &o_iopt, "T89 Kp bin 1..7 (1: Kp 0,0+ ... 7: Kp >= 6-)", "N" },
		{ "kp", 0, 0, G_OPTION_ARG_STRING, &o_kp, "Planetary Kp 0..9 (thirds as decimals: 2+ = 2.333); gives the T89 bin", "KP" },
		{ "pdyn", 0, 0, G_OPTION_ARG_STRING, &o_pdyn, "Solar-wind dynamic pressure (nPa; T96, 0.5..10)", "NPA" },
		{ "dst", 0, 0, G_OPTION_ARG_STRING, &o_dst, "Dst index (nT; T96, -100..20)", "NT" },
		{ "by", 0, 0, G_OPTION_ARG_STRING, &o_by, "IMF By in GSM (nT; T96, -10..10)", "NT" },
		{ "bz", 0, 0, G_OPTION_ARG_STRING, &o_bz, "IMF Bz in GSM (nT; T96, -10..10)", "NT" },
		{ "igrf-model", 0, 0, G_OPTION_ARG_FILENAME, &o_igrf,
		  "IGRF coefficients for --utc (default data/magnetic/igrf14coeffs.txt)", "FILE" },
		{ "json", 0, 0, G_OPTION_ARG_NONE, &o_json, "JSON output (the default and only format)", NULL },
		{ NULL },
	};
	GOptionContext *ctx = g_option_context_new("- Tsyganenko magnetospheric field (GSM)");
	g_option_context_set_description(ctx,
		"Units: field nT, positions Earth radii (6371.2 km) in GSM, tilt rad, latitude/longitude deg, radius km.\n"
		"Exit status: 0 ok, 2 bad input (Kp outside 0..9, IOPT outside 1..7, a T96 input outside its\n"
		"validity range, a point inside the Earth, ...).\n"
		"Example: umbra env tsyganenko --model t89 --kp 1 --gsm-re -5.1,0.3,2.8 --tilt-rad -0.533585131\n"
		"Example: umbra env tsyganenko --model t96 --pdyn 2 --dst -87 --by 2 --bz -5 --gsm-re -5.1,0.3,2.8 "
		"--tilt-rad -0.533585131");
	g_option_context_set_summary(ctx,
		"Prints b_gsm_nT, the EXTERNAL field of the model in GSM (X to the Sun, Z the\n"
		"northern dipole axis projected normal to X), with iopt, tilt_rad and r_gsm_re.\n"
		"With --utc and --geocentric the tilt and the GSM axes come from the IGRF\n"
		"dipole of the date and the Sun, and the output adds b_igrf_gsm_nT,\n"
		"b_total_gsm_nT (IGRF + external), b_total_ecef_nT and decimal_year.\n"
		"T89c (Tsyganenko 1989, PSS 37, 5-20): give exactly one of --iopt or --kp.\n"
		"T96_01 (Tsyganenko 1995, JGR 100, 5599; Tsyganenko & Stern 1996, JGR 101,\n"
		"27187): give --pdyn, --dst, --by and --bz, within the ranges its author\n"
		"states (Pdyn 0.5..10 nPa, Dst -100..20 nT, |By|, |Bz| <= 10 nT); the output\n"
		"adds the inputs, magnetopause_sigma (1.08 on the model magnetopause) and\n"
		"region (inside, boundary_layer, outside: there the external field is the\n"
		"model's IMF minus its dipole).");
	tool_options_add(ctx, entries);
	int rc = TOOL_EXIT_USAGE;
	struct umb_igrf *igrf = NULL;
	struct umb_err err = { 0 };

	if (env_parse_options(CMD, ctx, &argc, &argv))
		goto out;
	if (o_model && strcmp(o_model, "t89") && strcmp(o_model, "t96")) {
		tool_fail(CMD, "--model: unknown model '%s' (t89, t96)", o_model);
		goto out;
	}
	int t96 = o_model && !strcmp(o_model, "t96");
	struct umb_t96_input in96 = { 0 };
	if (!t96 && (o_pdyn || o_dst || o_by || o_bz)) {
		tool_fail(CMD, "--pdyn/--dst/--by/--bz are inputs of --model t96; T89 takes --kp or --iopt");
		goto out;
	}
	if (t96 && (o_iopt || o_kp)) {
		tool_fail(CMD, "--iopt/--kp are inputs of --model t89; T96 takes --pdyn, --dst, --by and --bz");
		goto out;
	}
	if (t96 && (parse_t96("--pdyn", o_pdyn, UMB_T96_PDYN_MIN_NPA, UMB_T96_PDYN_MAX_NPA, "nPa",
			      &in96.pdyn_nPa) ||
		    parse_t96("--dst", o_dst, UMB_T96_DST_MIN_NT, UMB_T96_DST_MAX_NT, "nT", &in96.dst_nT) ||
		    parse_t96("--by", o_by, -UMB_T96_IMF_MAX_NT, UMB_T96_IMF_MAX_NT, "nT", &in96.by_imf_nT) ||
		    parse_t96("--bz", o_bz, -UMB_T96_IMF_MAX_NT, UMB_T96_IMF_MAX_NT, "nT", &in96.bz_imf_nT)))
		goto out;
	if (!t96 && !o_iopt == !o_kp) {
		tool_fail(CMD, "give exactly one of --iopt or --kp (see --help)");
		goto out;
	}
	int iopt = o_iopt;
	double kp = NAN;
	if (t96) {
		/* no Kp bin */
	} else if (o_kp) {
		if (parse_num("--kp", o_kp, &kp))
			goto out;
		if (umb_t89_iopt_from_kp(kp, &iopt, &err)) {
			tool_fail(CMD, "--kp: %s", err.msg);
			goto out;
		}
	} else if (iopt < 1 || iopt > UMB_T89_NLEVEL) {
		tool_fail(CMD, "--iopt: %d outside 1..%d", iopt, UMB_T89_NLEVEL);
		goto out;
	}
	int by_gsm = o_gsm || o_tilt, by_time = o_utc || o_gc;
	if (by_gsm == by_time || (by_gsm && !(o_gsm && o_tilt)) || (by_time && !(o_utc && o_gc))) {
		tool_fail(CMD, "give either --gsm-re and --tilt-rad, or --utc and --geocentric (see --help)");
		goto out;
	}
	double r_gsm[3], tilt = 0, b_ext[3], year = 0, b_igrf_gsm[3], b_tot_gsm[3], b_tot_e[3];
	if (by_gsm) {
		if (tool_parse_doubles(o_gsm, r_gsm, 3)) {
			tool_fail(CMD, "--gsm-re: expected 3 comma-separated numbers, got '%s'", o_gsm);
			goto out;
		}
		if (parse_num("--tilt-rad", o_tilt, &tilt))
			goto out;
	} else {
		double pos[3], r_e[3], rc2i[3][3], dcm_ge[3][3], b_e[3];
		struct umb_utc_cal cal;
		struct umb_time t;
		if (umb_time_parse_utc(o_utc, &cal, &err) || umb_time_from_utc(&cal, 0.0, &t, &err) ||
		    umb_time_decimal_year(&t, &year, &err)) {
			tool_fail(CMD, "--utc: %s", err.msg);
			goto out;
		}
		if (tool_parse_doubles(o_gc, pos, 3)) {
			tool_fail(CMD, "--geocentric: expected 3 comma-separated numbers, got '%s'", o_gc);
			goto out;
		}
		if (fabs(pos[0]) > 90 || !(pos[2] > 0)) {
			tool_fail(CMD, "--geocentric: latitude %g deg outside [-90, 90] or radius %g km not positive",
				  pos[0], pos[2]);
			goto out;
		}
		if (!o_igrf)
			o_igrf = tool_data_path(DEFAULT_IGRF);
		if (umb_igrf_load(o_igrf, &igrf, &err)) {
			tool_fail(CMD, "--igrf-model: %s", err.msg);
			goto out;
		}
		const double d2r = M_PI / 180.0;
		double cl = cos(pos[0] * d2r);
		r_e[0] = pos[2] * 1e3 * cl * cos(pos[1] * d2r);
		r_e[1] = pos[2] * 1e3 * cl * sin(pos[1] * d2r);
		r_e[2] = pos[2] * 1e3 * sin(pos[0] * d2r);
		umb_frames_c2i(&t, rc2i);
		int extrap = 0;
		if (umb_gsm_dcm_at(igrf, year, &t, rc2i, NULL, dcm_ge, &tilt, &err) ||
		    umb_igrf_ecef(igrf, year, r_e, 0, b_e, &extrap, &err)) {
			tool_fail(CMD, "--utc/--geocentric: %s", err.msg);
			goto out;
		}
		if (extrap)
			fprintf(stderr, "umbra %s: warning: %.4f is after the last epoch %.1f of %s: "
				"secular variation extrapolated\n", CMD, year, igrf->valid_end, igrf->name);
		double r_re[3] = { r_e[0] / (UMB_TSY_RE_KM * 1e3), r_e[1] / (UMB_TSY_RE_KM * 1e3),
				   r_e[2] / (UMB_TSY_RE_KM * 1e3) };
		mat_vec(dcm_ge, r_re, r_gsm);
		mat_vec(dcm_ge, b_e, b_igrf_gsm);
		if (ext_field(t96, iopt, &in96, tilt, r_gsm, b_ext, &err)) {
			tool_fail(CMD, "%s", err.msg);
			goto out;
		}
		for (int i = 0; i < 3; i++)
			b_tot_gsm[i] = b_igrf_gsm[i] + b_ext[i];
		mat_t_vec(dcm_ge, b_tot_gsm, b_tot_e);
	}
	if (by_gsm && ext_field(t96, iopt, &in96, tilt, r_gsm, b_ext, &err)) {
		tool_fail(CMD, "%s", err.msg);
		goto out;
	}
	struct json j;
	json_init(&j, stdout, 1);
	json_begin_object(&j);
	if (t96) {
		double sigma = umb_t96_sigma(in96.pdyn_nPa, r_gsm);
		json_kv_string(&j, "model", "t96_01");
		json_kv_double(&j, "pdyn_nPa", in96.pdyn_nPa);
		json_kv_double(&j, "dst_nT", in96.dst_nT);
		json_kv_double(&j, "by_imf_nT", in96.by_imf_nT);
		json_kv_double(&j, "bz_imf_nT", in96.bz_imf_nT);
		json_kv_double(&j, "magnetopause_sigma", sigma);
		json_kv_string(&j, "region", sigma < UMB_T96_SIGMA_MP - UMB_T96_SIGMA_LAYER ? "inside"
					     : sigma < UMB_T96_SIGMA_MP + UMB_T96_SIGMA_LAYER ? "boundary_layer"
											 : "outside");
	} else {
		json_kv_string(&j, "model", "t89c");
		json_kv_int(&j, "iopt", iopt);
		if (o_kp)
			json_kv_double(&j, "kp", kp);
	}
	json_kv_double(&j, "tilt_rad", tilt);
	json_kv_doubles(&j, "r_gsm_re", r_gsm, 3);
	json_kv_doubles(&j, "b_gsm_nT", b_ext, 3);
	if (by_time) {
		json_kv_doubles(&j, "b_igrf_gsm_nT", b_igrf_gsm, 3);
		json_kv_doubles(&j, "b_total_gsm_nT", b_tot_gsm, 3);
		json_kv_doubles(&j, "b_total_ecef_nT", b_tot_e, 3);
		json_kv_double(&j, "decimal_year", year);
		json_kv_string(&j, "igrf_model", igrf->name);
	}
	json_end_object(&j);
	json_finish(&j);
	rc = TOOL_EXIT_OK;
out:
	umb_igrf_free(igrf);
	g_option_context_free(ctx);
	g_free(o_model);
	g_free(o_gsm);
	g_free(o_tilt);
	g_free(o_utc);
	g_free(o_gc);
	g_free(o_kp);
	g_free(o_igrf);
	g_free(o_pdyn);
	g_free(o_dst);
	g_free(o_by);
	g_free(o_bz);
	return rc;
}
