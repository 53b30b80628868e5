/* umbra env jb2008: JB2008 density at one geodetic point, indices from SET's
 * SOLFSMY.TXT / DTCFILE.TXT (lags applied) or given. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <glib.h>

#include "umbra/cnum.h"
#include "umbra/ephem.h"
#include "umbra/frames.h"
#include "umbra/jb2008.h"
#include "umbra/time.h"

#include "env.h"
#include "env_epoch.h"
#include "json.h"
#include "tool.h"

#define CMD "env jb2008"
#define DEG (G_PI / 180.0)

#define parse_num(opt, text, v) env_parse_num(CMD, opt, text, v)

int env_jb2008(int argc, char **argv)
{
	char *o_utc = NULL, *o_geo = NULL, *o_sol = NULL, *o_dtcf = NULL;
	char *o_idx[9] = { NULL };
	gboolean o_json = FALSE;
	static const char *const idx_opt[9] = { "--f107", "--f107b", "--s10", "--s10b", "--m10",
						"--m10b", "--y10", "--y10b", "--dtc" };
	GOptionEntry entries[] = {
		{ "utc", 0, 0, G_OPTION_ARG_STRING, &o_utc, "UTC epoch YYYY-MM-DDTHH:MM:SS (required)", "T" },
		{ "geodetic", 0, 0, G_OPTION_ARG_STRING, &o_geo,
		  "Geodetic latitude (deg), east longitude (deg), height above WGS84 (km, 90..2500) (required)",
		  "LAT,LON,H_KM" },
		{ "solfsmy", 0, 0, G_OPTION_ARG_FILENAME, &o_sol,
		  "SET SOLFSMY.TXT: F10, S10, M10, Y10 and 81-day means with the JB2008 lags", "FILE" },
		{ "dtcfile", 0, 0, G_OPTION_ARG_FILENAME, &o_dtcf, "SET DTCFILE.TXT: hourly dTc (K)", "FILE" },
		{ "f107", 0, 0, G_OPTION_ARG_STRING, &o_idx[0], "F10.7 of the day before (sfu)", "X" },
		{ "f107b", 0, 0, G_OPTION_ARG_STRING, &o_idx[1], "81-day centred mean of F10.7, day before (sfu)", "X" },
		{ "s10", 0, 0, G_OPTION_ARG_STRING, &o_idx[2], "S10 of the day before (sfu)", "X" },
		{ "s10b", 0, 0, G_OPTION_ARG_STRING, &o_idx[3], "81-day mean of S10 (sfu)", "X" },
		{ "m10", 0, 0, G_OPTION_ARG_STRING, &o_idx[4], "M10 of two days before (sfu)", "X" },
		{ "m10b", 0, 0, G_OPTION_ARG_STRING, &o_idx[5], "81-day mean of M10 (sfu)", "X" },
		{ "y10", 0, 0, G_OPTION_ARG_STRING, &o_idx[6], "Y10 of five days before (sfu)", "X" },
		{ "y10b", 0, 0, G_OPTION_ARG_STRING, &o_idx[7], "81-day mean of Y10 (sfu)", "X" },
		{ "dtc", 0, 0, G_OPTION_ARG_STRING, &o_idx[8], "Dst-driven exospheric temperature change dTc (K)", "K" },
		{ "json", 0, 0, G_OPTION_ARG_NONE, &o_json, "JSON output (the default and only format)", NULL },
		{ NULL },
	};
	GOptionContext *ctx = g_option_context_new("- Jacchia-Bowman 2008 thermospheric density at one point");
	g_option_context_set_description(ctx,
		"Units: latitude/longitude deg, height km; indices sfu (40..400), dTc K (0..1000); density\n"
		"kg/m^3, number densities per m^3, temperatures K.\n"
		"Exit status: 0 ok, 2 bad input (an index file's short or malformed line or a value outside\n"
		"the ranges, named file:line:column; an epoch outside the files' span or needing a value SET\n"
		"marks missing (0.0); a height outside 90..2500 km; an index missing or outside its range).\n"
		"Example: umbra env jb2008 --utc 2024-05-11T12:00:00 --geodetic 45,45,400 --f107 180 --f107b 170 "
		"--s10 175 --s10b 165 --m10 172 --m10b 166 --y10 160 --y10b 150 --dtc 60 --json");
	g_option_context_set_summary(ctx,
		"Prints rho_kg_m3, t_exo_K (above the point), t_K (at the point), tc_K, the number densities\n"
		"n_n2_m3, n_o2_m3, n_o_m3, n_ar_m3, n_he_m3, n_h_m3 (before the semiannual and high-altitude\n"
		"factors), semiannual_log10, seasonal_lat_log10, high_alt_factor, dtc_local_K (the local-time\n"
		"correction inside t_exo_K) and the indices used.  Indices: from --solfsmy\n"
		"(and --dtcfile for dTc) with the model's lags (F10, S10 1 day; M10 2 days; Y10 5 days), or\n"
		"all nine given; a given index overrides the file's.  The Sun from Meeus (umbra env sun) and the\n"
		"point in GCRF (IAU 2006/2000A, dUT1 = 0), both turned to the mean equator and equinox of date\n"
		"(IAU 2006 precession) for sun_ra_rad, sun_dec_rad and ra_rad, as the model's angles are of date.\n"
		"The model and its checks against the reference code are in docs/physics.md.");
	tool_options_add(ctx, entries);
	int rc = TOOL_EXIT_USAGE;
	struct umb_jb2008_sol *sol = NULL;
	struct umb_jb2008_dtc *dtc = NULL;
	struct umb_err err = { 0 };
	struct umb_time t;
	double geo[3];
	struct umb_jb2008_indices ix;
	memset(&ix, 0, sizeof ix);

	if (env_parse_options(CMD, ctx, &argc, &argv))
		goto out;
	if (!o_utc || !o_geo) {
		tool_fail(CMD, "--utc and --geodetic are required (see --help)");
		goto out;
	}
	if (env_epoch_parse(CMD, o_utc, NULL, NULL, &t))
		goto out;
	if (tool_parse_doubles(o_geo, geo, 3)) {
		tool_fail(CMD, "--geodetic: expected LAT,LON,H_KM (three comma-separated numbers), got '%s'", o_geo);
		goto out;
	}
	double mjd = umb_time_mjd(t.utc);
	double *slot[9] = { &ix.f10, &ix.f10b, &ix.s10, &ix.s10b, &ix.m10, &ix.m10b, &ix.y10, &ix.y10b, &ix.dtc_K };
	int given[9] = { 0 };
	for (int k = 0; k < 9; k++) {
		if (o_idx[k]) {
			if (parse_num(idx_opt[k], o_idx[k], slot[k]))
				goto out;
			given[k] = 1;
		}
	}
	if (o_dtcf && !o_sol) {
		tool_fail(CMD, "--dtcfile needs --solfsmy");
		goto out;
	}
	if (o_sol) {
		struct umb_jb2008_indices fx;
		if (umb_jb2008_sol_load(o_sol, &sol, &err) != UMB_OK
		    || (o_dtcf && umb_jb2008_dtc_load(o_dtcf, &dtc, &err) != UMB_OK)) {
			tool_fail_err(CMD, &err);
			goto out;
		}
		fx.dtc_K = 0;
		if (umb_jb2008_indices_at(sol, dtc, mjd, &fx, &err) != UMB_OK) {
			umb_err_prefix(&err, "--utc %s: ", o_utc);
			tool_fail_err(CMD, &err);
			goto out;
		}
		double *fslot[9] = { &fx.f10, &fx.f10b, &fx.s10, &fx.s10b, &fx.m10, &fx.m10b, &fx.y10, &fx.y10b,
				     &fx.dtc_K };
		for (int k = 0; k < 9; k++)
			if (!given[k] && (k < 8 || dtc)) {
				*slot[k] = *fslot[k];
				given[k] = 1;
			}
	}
	for (int k = 0; k < 9; k++)
		if (!given[k]) {
			tool_fail(CMD, "%s is required (%s)", idx_opt[k],
				  k == 8 ? "or --dtcfile" : "or --solfsmy");
			goto out;
		}

	int bad = -1;
	if (umb_jb2008_indices_check(&ix, &bad, &err) != UMB_OK) {
		/* a file's values are checked when loaded: this is an option's */
		tool_fail(CMD, "%s: %s", idx_opt[bad], err.msg);
		goto out;
	}

	double r_e[3], r_i[3], r_sun[3];
	if (umb_geodetic_to_ecef(geo[0] * DEG, geo[1] * DEG, geo[2] * 1000.0, r_e, &err) != UMB_OK) {
		umb_err_prefix(&err, "--geodetic: ");
		tool_fail_err(CMD, &err);
		goto out;
	}
	umb_frames_itrf_to_gcrf(&t, NULL, r_e, NULL, r_i, NULL);
	struct umb_jb2008_point p;
	struct umb_jb2008_out o;
	if (umb_sun_pos_gcrf(t.tt[0], t.tt[1], r_sun, &err) != UMB_OK
	    || umb_jb2008_point_from_vectors(mjd, r_sun, r_i, geo[0] * DEG, geo[2], &p, &err) != UMB_OK
	    || umb_jb2008_eval(&p, &ix, &o, &err) != UMB_OK) {
		tool_fail_err(CMD, &err);
		goto out;
	}

	struct json j;
	json_init(&j, stdout, 1);
	json_begin_object(&j);
	json_kv_string(&j, "model", "JB2008");
	json_kv_double(&j, "rho_kg_m3", o.rho_kg_m3);
	json_kv_double(&j, "t_exo_K", o.t_exo_K);
	json_kv_double(&j, "t_K", o.t_K);
	json_kv_double(&j, "tc_K", o.tc_K);
	json_kv_double(&j, "n_n2_m3", o.n_m3[0]);
	json_kv_double(&j, "n_o2_m3", o.n_m3[1]);
	json_kv_double(&j, "n_o_m3", o.n_m3[2]);
	json_kv_double(&j, "n_ar_m3", o.n_m3[3]);
	json_kv_double(&j, "n_he_m3", o.n_m3[4]);
	json_kv_double(&j, "n_h_m3", o.n_m3[5]);
	json_kv_double(&j, "semiannual_log10", o.semiannual_log10);
	json_kv_double(&j, "seasonal_lat_log10", o.seasonal_lat_log10);
	json_kv_double(&j, "high_alt_factor", o.high_alt_factor);
	json_kv_double(&j, "dtc_local_K", o.dtc_local_K);
	json_kv_double(&j, "f107_sfu", ix.f10);
	json_kv_double(&j, "f107b_sfu", ix.f10b);
	json_kv_double(&j, "s10_sfu", ix.s10);
	json_kv_double(&j, "s10b_sfu", ix.s10b);
	json_kv_double(&j, "m10_sfu", ix.m10);
	json_kv_double(&j, "m10b_sfu", ix.m10b);
	json_kv_double(&j, "y10_sfu", ix.y10);
	json_kv_double(&j, "y10b_sfu", ix.y10b);
	json_kv_double(&j, "dtc_K", ix.dtc_K);
	json_kv_double(&j, "sun_ra_rad", p.sun_ra_rad);
	json_kv_double(&j, "sun_dec_rad", p.sun_dec_rad);
	json_kv_double(&j, "ra_rad", p.ra_rad);
	json_end_object(&j);
	json_finish(&j);
	rc = TOOL_EXIT_OK;
out:
	umb_jb2008_sol_free(sol);
	umb_jb2008_dtc_free(dtc);
	g_option_context_free(ctx);
	g_free(o_utc); g_free(o_geo); g_free(o_sol); g_free(o_dtcf);
	for (int k = 0; k < 9; k++)
		g_free(o_idx[k]);
	return rc;
}
