/* umbra env msis: NRLMSISE-00 at one point, indices given or from the space-weather file. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <glib.h>

#include "umbra/cnum.h"
#include "umbra-config.h"
#include "umbra/nrlmsise.h"
#include "umbra/spaceweather.h"
#include "umbra/time.h"

#include "env.h"
#include "env_epoch.h"
#include "json.h"
#include "tool.h"

#define CMD "env msis"
#define DEFAULT_SW "data/spaceweather/sw19571001.txt" /* below tool_data_dir() */

#define parse_num(opt, text, v) env_parse_num(CMD, opt, text, v)

int env_msis(int argc, char **argv)
{
	char *o_doy = NULL, *o_sec = NULL, *o_alt = NULL, *o_lat = NULL, *o_lon = NULL;
	char *o_lst = NULL, *o_f107a = NULL, *o_f107 = NULL, *o_ap = NULL, *o_aparr = NULL;
	char *o_utc = NULL, *o_sw = NULL, **o_switch = NULL;
	gboolean o_json = FALSE;
	GOptionEntry entries[] = {
		{ "doy", 0, 0, G_OPTION_ARG_STRING, &o_doy, "Day of year 1..366", "D" },
		{ "sec", 0, 0, G_OPTION_ARG_STRING, &o_sec, "UT seconds of the day 0..86400", "S" },
		{ "utc", 0, 0, G_OPTION_ARG_STRING, &o_utc,
		  "UTC epoch YYYY-MM-DDTHH:MM:SS (instead of --doy/--sec; indices from the space-weather file)", "T" },
		{ "space-weather", 0, 0, G_OPTION_ARG_FILENAME, &o_sw,
		  "CelesTrak space-weather file for --utc (default data/spaceweather/sw19571001.txt)", "FILE" },
		{ "alt-km", 0, 0, G_OPTION_ARG_STRING, &o_alt, "Geodetic altitude (km), 0..1000 (to 2000 flagged)", "H" },
		{ "lat", 0, 0, G_OPTION_ARG_STRING, &o_lat, "Geodetic latitude (deg)", "DEG" },
		{ "lon", 0, 0, G_OPTION_ARG_STRING, &o_lon, "Geodetic longitude (deg, east +)", "DEG" },
		{ "lst", 0, 0, G_OPTION_ARG_STRING, &o_lst,
		  "Local solar time (h; default sec/3600 + lon/15)", "HOURS" },
		{ "f107a", 0, 0, G_OPTION_ARG_STRING, &o_f107a, "81-day centred mean F10.7 (sfu)", "X" },
		{ "f107", 0, 0, G_OPTION_ARG_STRING, &o_f107, "Observed F10.7 of the previous day (sfu)", "Y" },
		{ "ap", 0, 0, G_OPTION_ARG_STRING, &o_ap, "Daily Ap", "Z" },
		{ "ap-array", 0, 0, G_OPTION_ARG_STRING, &o_aparr,
		  "Ap history (daily, 0h, -3h, -6h, -9h, mean -12..-33h, mean -36..-57h); sets switch 9 = -1 "
		  "unless --switch 9=V is given", "A1,...,A7" },
		{ "switch", 0, 0, G_OPTION_ARG_STRING_ARRAY, &o_switch,
		  "Model switch K (1..23) = V (0 off, 1 on, 2 cross terms only; 9 also -1); repeatable", "K=V" },
		{ "json", 0, 0, G_OPTION_ARG_NONE, &o_json, "JSON output (the default and only format)", NULL },
		{ NULL },
	};
	GOptionContext *ctx = g_option_context_new("- NRLMSISE-00 neutral atmosphere at one point");
	g_option_context_set_description(ctx, "Units: altitude km, latitude/longitude deg; densities per m^3 and kg/m^3, temperatures K.\n"
						 "Exit status: 0 ok, 2 bad input.\n"
						 "Example: umbra env msis --utc 2026-08-21T04:30:00 --alt-km 400 --lat 60 --lon -70");
	g_option_context_set_summary(ctx,
		"Prints rho_kg_m3 (GTD7), rho_eff_kg_m3 (GTD7D, with anomalous O), t_exo_K, t_K and the\n"
		"number densities n_he_m3, n_o_m3, n_n2_m3, n_o2_m3, n_ar_m3, n_h_m3, n_n_m3, n_anom_o_m3.\n"
		"Either --doy --sec --f107a --f107 --ap (or --ap-array), or --utc with the indices from the\n"
		"space-weather file (explicit --f107a/--f107/--ap/--ap-array override them).");
	tool_options_add(ctx, entries);
	int rc = TOOL_EXIT_USAGE;
	struct umb_sw *sw = NULL;
	struct umb_err err = { 0 };
	struct umb_nrlmsise m;
	struct umb_nrlmsise_input in;
	struct umb_sw_msis idx;
	int have_idx = 0, sw9_set = 0;

	memset(&in, 0, sizeof in);
	umb_nrlmsise_init(&m);
	if (env_parse_options(CMD, ctx, &argc, &argv))
		goto out;
	if (!o_alt || !o_lat || !o_lon) {
		tool_fail(CMD, "--alt-km, --lat and --lon are required (see --help)");
		goto out;
	}
	if (parse_num("--alt-km", o_alt, &in.alt_km) || parse_num("--lat", o_lat, &in.lat_deg)
	    || parse_num("--lon", o_lon, &in.lon_deg))
		goto out;

	if (o_utc) {
		struct umb_utc_cal cal;
		struct umb_time t;
		if (o_doy || o_sec) {
			tool_fail(CMD, "--utc excludes --doy and --sec");
			goto out;
		}
		if (umb_time_parse_utc(o_utc, &cal, &err) != UMB_OK
		    || umb_time_from_utc(&cal, 0.0, &t, &err) != UMB_OK
		    || umb_time_doy(&t, &in.doy, &in.ut_s, &err) != UMB_OK) {
			umb_err_prefix(&err, "--utc '%s': ", o_utc);
			tool_fail_err(CMD, &err);
			goto out;
		}
		double mjd = umb_time_mjd(t.utc);
		char *def_sw = o_sw ? NULL : tool_data_path(DEFAULT_SW);
		const char *path = o_sw ? o_sw : def_sw;
		enum umb_status sw_st = umb_sw_load(path, &sw, &err);
		g_free(def_sw);
		if (sw_st != UMB_OK || umb_sw_msis_inputs(sw, mjd, &idx, &err) != UMB_OK) {
			tool_fail_err(CMD, &err);
			goto out;
		}
		have_idx = 1;
		in.f107a = idx.f107a;
		in.f107 = idx.f107;
		in.ap = idx.ap;
		memcpy(in.ap_array, idx.ap_array, sizeof in.ap_array);
	} else {
		double doy;
		if (o_sw) {
			tool_fail(CMD, "--space-weather needs --utc");
			goto out;
		}
		if (!o_doy || !o_sec || !o_f107a || !o_f107 || (!o_ap && !o_aparr)) {
			tool_fail(CMD, "without --utc, --doy, --sec, --f107a, --f107 and --ap (or --ap-array) "
				  "are required");
			goto out;
		}
		if (parse_num("--doy", o_doy, &doy) || parse_num("--sec", o_sec, &in.ut_s))
			goto out;
		if (doy != floor(doy) || doy < 1 || doy > 366) {
			tool_fail(CMD, "--doy: day of year must be an integer 1..366, got '%s'", o_doy);
			goto out;
		}
		in.doy = (int)doy;
	}
	if ((o_f107a && parse_num("--f107a", o_f107a, &in.f107a))
	    || (o_f107 && parse_num("--f107", o_f107, &in.f107))
	    || (o_ap && parse_num("--ap", o_ap, &in.ap)))
		goto out;
	if (o_aparr) {
		if (tool_parse_doubles(o_aparr, in.ap_array, 7)) {
			tool_fail(CMD, "--ap-array: expected 7 comma-separated numbers, got '%s'", o_aparr);
			goto out;
		}
		if (!o_ap)
			in.ap = in.ap_array[0];
	}
	in.lst_h = umb_nrlmsise_lst_h(in.ut_s, in.lon_deg);
	if (o_lst && parse_num("--lst", o_lst, &in.lst_h))
		goto out;

	for (char **s = o_switch; s && *s; s++) {
		int k, v, n = 0;
		if (sscanf(*s, "%d=%d%n", &k, &v, &n) != 2 || (*s)[n] != '\0') {
			tool_fail(CMD, "--switch: expected K=V, got '%s'", *s);
			goto out;
		}
		if (umb_nrlmsise_set_switch(&m, k, v, &err) != UMB_OK) {
			tool_fail_err(CMD, &err);
			goto out;
		}
		if (k == 9)
			sw9_set = 1;
	}
	if (o_aparr && !sw9_set)
		umb_nrlmsise_set_switch(&m, 9, -1, NULL);

	struct umb_nrlmsise_output o;
	if (umb_nrlmsise_eval(&m, &in, &o, &err) != UMB_OK) {
		tool_fail_err(CMD, &err);
		goto out;
	}

	struct json j;
	json_init(&j, stdout, 1);
	json_begin_object(&j);
	json_kv_string(&j, "model", "NRLMSISE-00");
	json_kv_double(&j, "rho_kg_m3", o.rho_kg_m3);
	json_kv_double(&j, "rho_eff_kg_m3", o.rho_eff_kg_m3);
	json_kv_double(&j, "t_exo_K", o.t_exo_K);
	json_kv_double(&j, "t_K", o.t_K);
	json_kv_double(&j, "n_he_m3", o.n_he_m3);
	json_kv_double(&j, "n_o_m3", o.n_o_m3);
	json_kv_double(&j, "n_n2_m3", o.n_n2_m3);
	json_kv_double(&j, "n_o2_m3", o.n_o2_m3);
	json_kv_double(&j, "n_ar_m3", o.n_ar_m3);
	json_kv_double(&j, "n_h_m3", o.n_h_m3);
	json_kv_double(&j, "n_n_m3", o.n_n_m3);
	json_kv_double(&j, "n_anom_o_m3", o.n_anom_o_m3);
	json_kv_bool(&j, "extrapolated", o.extrapolated);
	json_kv_int(&j, "day_of_year", in.doy);
	json_kv_double(&j, "time_of_day_s", in.ut_s);
	json_kv_double(&j, "lst_h", in.lst_h);
	json_kv_double(&j, "f107a_sfu", in.f107a);
	json_kv_double(&j, "f107_sfu", in.f107);
	json_kv_double(&j, "ap", in.ap);
	if (m.sw[9] == -1.0)
		json_kv_doubles(&j, "ap_array", in.ap_array, 7);
	if (have_idx) {
		json_kv_bool(&j, "indices_daily_predicted", (idx.flags & UMB_SW_DAILY_PREDICTED) != 0);
		json_kv_bool(&j, "indices_monthly_predicted", (idx.flags & UMB_SW_MONTHLY_PREDICTED) != 0);
		json_kv_bool(&j, "ap_nominal", (idx.flags & UMB_SW_AP_NOMINAL) != 0);
	}
	json_end_object(&j);
	json_finish(&j);
	rc = TOOL_EXIT_OK;
out:
	umb_sw_free(sw);
	g_option_context_free(ctx);
	g_free(o_doy); g_free(o_sec); g_free(o_alt); g_free(o_lat); g_free(o_lon); g_free(o_lst);
	g_free(o_f107a); g_free(o_f107); g_free(o_ap); g_free(o_aparr); g_free(o_utc); g_free(o_sw);
	g_strfreev(o_switch);
	return rc;
}
