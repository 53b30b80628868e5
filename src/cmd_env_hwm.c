/* umbra env hwm: horizontal winds at one point, HWM14 (quiet + DWM07) or
 * HWM93 (Hedin et al. 1996). */
#include <math.h>
#include <string.h>

#include <glib.h>

#include "umbra/hwm14.h"
#include "umbra/hwm93.h"

#include "env.h"
#include "env_epoch.h"
#include "json.h"
#include "tool.h"

#define CMD "env hwm"

#define parse_num(opt, text, v) env_parse_num(CMD, opt, text, v)

/* An HWM14 context from the data folder (tool_data_path); NULL and a
 * message naming the file on failure. */
static struct umb_hwm14 *env_hwm14_open(const char *cmd)
{
	char *q = tool_data_path("data/atmosphere/hwm/hwm123114.bin");
	char *w = tool_data_path("data/atmosphere/hwm/dwm07b104i.dat");
	char *g = tool_data_path("data/atmosphere/hwm/gd2qd.dat");
	struct umb_hwm14 *m = NULL;
	struct umb_err err = { 0 };
	if (umb_hwm14_new(q, w, g, &m, &err) != UMB_OK) {
		tool_fail_err(cmd, &err);
		m = NULL;
	}
	g_free(q);
	g_free(w);
	g_free(g);
	return m;
}

/* --model 93: HWM93 with the daily Ap (quiet part = Ap 4) and F10.7; the
 * local time from UT and longitude unless given. */
static int run_hwm93(double doy, double sec, double alt, double lat, double lon, const char *o_ap, double ap,
		     const char *o_f107a, const char *o_f107, const char *o_stl)
{
	double f107a = 150.0, f107 = 150.0, stl = sec / 3600.0 + lon / 15.0;
	if (!o_ap)
		ap = 4.0;
	if ((o_f107a && parse_num("--f107a", o_f107a, &f107a)) || (o_f107 && parse_num("--f107", o_f107, &f107)) ||
	    (o_stl && parse_num("--stl-h", o_stl, &stl)))
		return TOOL_EXIT_USAGE;
	struct umb_hwm93_in in = { doy, sec, alt, lat, lon, stl, f107a, f107, ap };
	struct umb_err err = { 0 };
	if (umb_hwm93_check(&in, &err) != UMB_OK) {
		tool_fail_err(CMD, &err);
		return TOOL_EXIT_USAGE;
	}
	char *path = tool_data_path("data/atmosphere/hwm/hwm93_coefficients.txt");
	struct umb_hwm93 *m = NULL;
	enum umb_status st = umb_hwm93_load(path, &m, &err);
	g_free(path);
	if (st) {
		tool_fail_err(CMD, &err);
		return TOOL_EXIT_USAGE;
	}
	struct umb_hwm93_out w, q;
	umb_hwm93_wind(m, &in, &w);
	in.ap = 4.0;
	umb_hwm93_wind(m, &in, &q);
	umb_hwm93_free(m);
	struct json j;
	json_init(&j, stdout, 1);
	json_begin_object(&j);
	json_kv_string(&j, "model", "HWM93");
	json_kv_double(&j, "meridional_m_s", w.meridional_m_s);
	json_kv_double(&j, "zonal_m_s", w.zonal_m_s);
	json_kv_double(&j, "quiet_meridional_m_s", q.meridional_m_s);
	json_kv_double(&j, "quiet_zonal_m_s", q.zonal_m_s);
	json_kv_double(&j, "disturbed_meridional_m_s", w.meridional_m_s - q.meridional_m_s);
	json_kv_double(&j, "disturbed_zonal_m_s", w.zonal_m_s - q.zonal_m_s);
	json_kv_double(&j, "day_of_year", doy);
	json_kv_double(&j, "time_of_day_s", sec);
	json_kv_double(&j, "alt_km", alt);
	json_kv_double(&j, "lat_deg", lat);
	json_kv_double(&j, "lon_deg", lon);
	json_kv_double(&j, "stl_h", stl);
	json_kv_double(&j, "f107a_sfu", f107a);
	json_kv_double(&j, "f107_sfu", f107);
	json_kv_double(&j, "ap", ap);
	json_end_object(&j);
	json_finish(&j);
	return TOOL_EXIT_OK;
}

int env_hwm(int argc, char **argv)
{
	char *o_model = NULL, *o_doy = NULL, *o_sec = NULL, *o_alt = NULL, *o_lat = NULL, *o_lon = NULL,
	     *o_ap = NULL, *o_f107a = NULL, *o_f107 = NULL, *o_stl = NULL;
	gboolean o_json = FALSE;
	GOptionEntry entries[] = {
		{ "model", 0, 0, G_OPTION_ARG_STRING, &o_model, "Wind model: 14 (HWM14 + DWM07; default) or 93 (HWM93)", "14|93" },
		{ "doy", 0, 0, G_OPTION_ARG_STRING, &o_doy, "Day of year, 1..366 (required)", "D" },
		{ "sec", 0, 0, G_OPTION_ARG_STRING, &o_sec, "Universal time of day (s, 0..86400) (required)", "S" },
		{ "alt-km", 0, 0, G_OPTION_ARG_STRING, &o_alt, "Geodetic altitude (km, >= 0) (required)", "H" },
		{ "lat", 0, 0, G_OPTION_ARG_STRING, &o_lat, "Geodetic latitude (deg, -90..90) (required)", "DEG" },
		{ "lon", 0, 0, G_OPTION_ARG_STRING, &o_lon, "East longitude (deg) (required)", "DEG" },
		{ "ap", 0, 0, G_OPTION_ARG_STRING, &o_ap,
		  "HWM14: current 3-hour ap index (0..400; omitted: quiet winds only); HWM93: daily Ap "
		  "(0..400; omitted: 4 = quiet)", "AP" },
		{ "f107a", 0, 0, G_OPTION_ARG_STRING, &o_f107a, "HWM93: 81-day mean F10.7 (sfu; default 150)", "SFU" },
		{ "f107", 0, 0, G_OPTION_ARG_STRING, &o_f107, "HWM93: previous day's F10.7 (sfu; default 150)", "SFU" },
		{ "stl-h", 0, 0, G_OPTION_ARG_STRING, &o_stl,
		  "HWM93: local solar time (h; default UT/3600 + lon/15)", "H" },
		{ "json", 0, 0, G_OPTION_ARG_NONE, &o_json, "JSON output (the default and only format)", NULL },
		{ NULL },
	};
	GOptionContext *ctx = g_option_context_new("- horizontal neutral winds (HWM14 or HWM93) at one point");
	g_option_context_set_description(ctx,
		"Units: winds m/s (meridional + northward, zonal + eastward, geographic); altitude km,\n"
		"latitude/longitude deg, time of day s, local time h, F10.7 sfu; ap dimensionless (HWM14:\n"
		"3-hour index, HWM93: daily Ap).\n"
		"Exit status: 0 ok, 2 bad input (a missing or malformed option, an altitude below 0 km,\n"
		"a latitude outside -90..90, an ap outside 0..400, an F10.7 outside 0..1000, a model not\n"
		"available).\n"
		"Example: umbra env hwm --model 14 --doy 150 --sec 43200 --alt-km 400 --lat -45 --lon -85 "
		"--ap 80 --json\n"
		"Example: umbra env hwm --model 93 --doy 172 --sec 29000 --alt-km 400 --lat 60 --lon -70 "
		"--stl-h 16 --json");
	g_option_context_set_summary(ctx,
		"Prints meridional_m_s and zonal_m_s (quiet + disturbed), their parts quiet_meridional_m_s,\n"
		"quiet_zonal_m_s, disturbed_meridional_m_s, disturbed_zonal_m_s (zero without --ap), and\n"
		"with --ap the quasi-dipole latitude/longitude qd_lat_deg, qd_lon_deg, the magnetic local\n"
		"time mlt_h and kp.  HWM14: Drob et al. 2015 (quiet), DWM07: Emmert et al. 2008\n"
		"(disturbance winds in magnetic coordinates); NRL's data files in data/atmosphere/hwm/.\n"
		"HWM93 (--model 93): Hedin et al. 1996, coefficients in data/atmosphere/hwm/; the same keys\n"
		"without the magnetic ones, plus stl_h, f107a_sfu, f107_sfu and ap (quiet = Ap 4).\n"
		"The models and their checks (NRL's checkhwm14 output, Hedin's HWM93 test driver):\n"
		"docs/physics.md.");
	tool_options_add(ctx, entries);
	int rc = TOOL_EXIT_USAGE;
	struct umb_hwm14 *m = NULL;
	double doy, sec, alt, lat, lon, ap = -1.0;

	if (env_parse_options(CMD, ctx, &argc, &argv))
		goto out;
	int hwm93 = o_model && !strcmp(o_model, "93");
	if (o_model && strcmp(o_model, "14") && !hwm93) {
		tool_fail(CMD, "--model: unknown model '%s' (14 or 93)", o_model);
		goto out;
	}
	if (!hwm93 && (o_f107a || o_f107 || o_stl)) {
		tool_fail(CMD, "--f107a, --f107 and --stl-h are options of --model 93 (HWM14 uses neither)");
		goto out;
	}
	if (!o_doy || !o_sec || !o_alt || !o_lat || !o_lon) {
		tool_fail(CMD, "--doy, --sec, --alt-km, --lat and --lon are required (see --help)");
		goto out;
	}
	if (parse_num("--doy", o_doy, &doy) || parse_num("--sec", o_sec, &sec) ||
	    parse_num("--alt-km", o_alt, &alt) || parse_num("--lat", o_lat, &lat) ||
	    parse_num("--lon", o_lon, &lon) || (o_ap && parse_num("--ap", o_ap, &ap)))
		goto out;
	if (doy < 1 || doy > 366) {
		tool_fail(CMD, "--doy %s: outside 1..366", o_doy);
		goto out;
	}
	if (sec < 0 || sec > 86400) {
		tool_fail(CMD, "--sec %s: outside 0..86400 s", o_sec);
		goto out;
	}
	if (alt < 0) {
		tool_fail(CMD, "--alt-km %s: below the model's range (0 km and above)", o_alt);
		goto out;
	}
	if (lat < -90 || lat > 90) {
		tool_fail(CMD, "--lat %s: outside -90..90 deg", o_lat);
		goto out;
	}
	if (o_ap && (ap < 0 || ap > 400)) {
		tool_fail(CMD, "--ap %s: outside 0..400", o_ap);
		goto out;
	}
	if (hwm93) {
		rc = run_hwm93(doy, sec, alt, lat, lon, o_ap, ap, o_f107a, o_f107, o_stl);
		goto out;
	}
	m = env_hwm14_open(CMD);
	if (!m)
		goto out;
	struct umb_hwm14_wind w;
	struct umb_err err = { 0 };
	if (umb_hwm14_eval(m, doy, sec, alt, lat, lon, ap, &w, &err) != UMB_OK) {
		tool_fail_err(CMD, &err);
		goto out;
	}
	struct json j;
	json_init(&j, stdout, 1);
	json_begin_object(&j);
	json_kv_string(&j, "model", "HWM14");
	json_kv_double(&j, "meridional_m_s", w.meridional_m_s);
	json_kv_double(&j, "zonal_m_s", w.zonal_m_s);
	json_kv_double(&j, "quiet_meridional_m_s", w.quiet_meridional_m_s);
	json_kv_double(&j, "quiet_zonal_m_s", w.quiet_zonal_m_s);
	json_kv_double(&j, "disturbed_meridional_m_s", w.disturbed_meridional_m_s);
	json_kv_double(&j, "disturbed_zonal_m_s", w.disturbed_zonal_m_s);
	json_kv_double(&j, "day_of_year", doy);
	json_kv_double(&j, "time_of_day_s", sec);
	json_kv_double(&j, "alt_km", alt);
	json_kv_double(&j, "lat_deg", lat);
	json_kv_double(&j, "lon_deg", lon);
	if (o_ap) {
		double qlat, qlon, mlt;
		umb_hwm14_qd(m, lat, lon, doy, sec, &qlat, &qlon, &mlt);
		json_kv_double(&j, "ap", ap);
		json_kv_double(&j, "kp", umb_hwm14_ap_to_kp(ap));
		json_kv_double(&j, "qd_lat_deg", qlat);
		json_kv_double(&j, "qd_lon_deg", qlon);
		json_kv_double(&j, "mlt_h", fmod(fmod(mlt, 24.0) + 24.0, 24.0));
	}
	json_end_object(&j);
	json_finish(&j);
	rc = TOOL_EXIT_OK;
out:
	umb_hwm14_free(m);
	g_option_context_free(ctx);
	g_free(o_model);
	g_free(o_doy);
	g_free(o_sec);
	g_free(o_alt);
	g_free(o_lat);
	g_free(o_lon);
	g_free(o_ap);
	g_free(o_f107a);
	g_free(o_f107);
	g_free(o_stl);
	return rc;
}
