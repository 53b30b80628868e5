/* umbra env igrf: IGRF magnetic field at a geodetic or geocentric point. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <glib.h>

#include "umbra/cnum.h"
#include "umbra-config.h"
#include "umbra/frames.h"
#include "umbra/igrf.h"
#include "umbra/time.h"

#include "env.h"
#include "env_epoch.h"
#include "json.h"
#include "tool.h"

#define CMD "env igrf"
#define DEFAULT_MODEL "data/magnetic/igrf14coeffs.txt" /* below tool_data_dir() */

int env_igrf(int argc, char **argv)
{
	char *o_utc = NULL, *o_year = NULL, *o_gd = NULL, *o_gc = NULL, *o_model = NULL;
	gint o_nmax = 0;
	gboolean o_json = FALSE;
	GOptionEntry entries[] = {
		{ "utc", 0, 0, G_OPTION_ARG_STRING, &o_utc, "UTC epoch, ISO-8601", "YYYY-MM-DDTHH:MM:SS[.fff][Z]" },
		{ "year", 0, 0, G_OPTION_ARG_STRING, &o_year, "Epoch as a decimal year (e.g. 2024.5)", "DECIMAL" },
		{ "geodetic", 0, 0, G_OPTION_ARG_STRING, &o_gd,
		  "Geodetic (WGS84) latitude and longitude (deg), height (km)", "LAT_DEG,LON_DEG,H_KM" },
		{ "geocentric", 0, 0, G_OPTION_ARG_STRING, &o_gc,
		  "Geocentric latitude and longitude (deg), radius (km)", "LAT_DEG,LON_DEG,R_KM" },
		{ "model", 0, 0, G_OPTION_ARG_FILENAME, &o_model,
		  "IGRF coefficients: igrfNNcoeffs.txt or SHC (default data/magnetic/igrf14coeffs.txt)", "FILE" },
		{ "nmax", 0, 0, G_OPTION_ARG_INT, &o_nmax, "Truncation degree (default: all)", "N" },
		{ "json", 0, 0, G_OPTION_ARG_NONE, &o_json, "JSON output (the default and only format)", NULL },
		{ NULL },
	};
	GOptionContext *ctx = g_option_context_new("- IGRF geomagnetic field");
	g_option_context_set_description(ctx, "Units: field nT (north, east, down, total; ECEF), latitude/longitude deg, height and radius km.\n"
						 "Exit status: 0 ok, 2 bad input.\n"
						 "Example: umbra env igrf --year 2020.5 --geodetic 45,10,400");
	g_option_context_set_summary(ctx,
		"Prints north_nT, east_nT, down_nT (X, Y, Z in the geodetic or geocentric local\n"
		"frame of the input), total_nT, horizontal_nT, inclination_deg, declination_deg,\n"
		"b_ecef_nT (Earth-fixed vector), decimal_year and extrapolated (true after the\n"
		"model's last epoch, where the secular variation is extrapolated).\n"
		"--utc is converted to a decimal year of the UTC calendar and also gives\n"
		"b_gcrf_nT (GCRF vector, IAU 2006/2000A, without EOP).");
	tool_options_add(ctx, entries);
	int rc = TOOL_EXIT_USAGE;
	struct umb_igrf *model = NULL;
	struct umb_err err = { 0 };
	double year = 0, pos[3], dcm_ei[3][3];
	int have_dcm = 0;

	if (env_parse_options(CMD, ctx, &argc, &argv))
		goto out;
	if (!o_utc == !o_year) {
		tool_fail(CMD, "give exactly one of --utc or --year (see --help)");
		goto out;
	}
	if (!o_gd == !o_gc) {
		tool_fail(CMD, "give exactly one of --geodetic or --geocentric (see --help)");
		goto out;
	}
	if (o_year && tool_parse_number(o_year, &year)) {
		tool_fail(CMD, "--year: expected a decimal year, got '%s'", o_year);
		goto out;
	}
	if (o_utc) {
		struct umb_utc_cal cal;
		struct umb_time t;
		if (umb_time_parse_utc(o_utc, &cal, &err) || umb_time_from_utc(&cal, 0.0, &t, &err) ||
		    umb_time_decimal_year(&t, &year, &err)) {
			tool_fail(CMD, "--utc: %s", err.msg);
			goto out;
		}
		umb_frames_dcm_ei(&t, NULL, dcm_ei); /* no EOP: UT1 = UTC, no polar motion */
		have_dcm = 1;
	}
	const char *opt = o_gd ? "--geodetic" : "--geocentric";
	if (tool_parse_doubles(o_gd ? o_gd : o_gc, pos, 3)) {
		tool_fail(CMD, "%s: expected 3 comma-separated numbers, got '%s'", opt, o_gd ? o_gd : o_gc);
		goto out;
	}
	if (fabs(pos[0]) > 90) {
		tool_fail(CMD, "%s: latitude %g deg outside [-90, 90]", opt, pos[0]);
		goto out;
	}
	if (!o_model)
		o_model = tool_data_path(DEFAULT_MODEL);
	const char *path = o_model;
	if (umb_igrf_load(path, &model, &err)) {
		tool_fail(CMD, "--model: %s", err.msg);
		goto out;
	}
	struct umb_igrf_field f;
	const double d2r = M_PI / 180.0;
	enum umb_status st = o_gd
		? umb_igrf_geodetic(model, year, pos[0] * d2r, pos[1] * d2r, pos[2] * 1000.0, o_nmax, &f, &err)
		: umb_igrf_geocentric(model, year, pos[0] * d2r, pos[1] * d2r, pos[2] * 1000.0, o_nmax, &f, &err);
	if (st) {
		tool_fail(CMD, "%s", err.msg);
		goto out;
	}
	if (f.extrapolated)
		fprintf(stderr, "umbra %s: warning: %.4f is after the last epoch %.1f of %s: "
			"secular variation extrapolated\n", CMD, year, model->valid_end, model->name);
	struct json j;
	json_init(&j, stdout, 1);
	json_begin_object(&j);
	json_kv_double(&j, "north_nT", f.north_nT);
	json_kv_double(&j, "east_nT", f.east_nT);
	json_kv_double(&j, "down_nT", f.down_nT);
	json_kv_double(&j, "total_nT", f.total_nT);
	json_kv_double(&j, "horizontal_nT", f.horizontal_nT);
	json_kv_double(&j, "inclination_deg", f.inclination_rad / d2r);
	json_kv_double(&j, "declination_deg", f.declination_rad / d2r);
	json_kv_doubles(&j, "b_ecef_nT", f.b_ecef_nT, 3);
	if (have_dcm) {
		double bi[3]; /* b_i = dcm_ei^T b_e */
		for (int i = 0; i < 3; i++)
			bi[i] = dcm_ei[0][i] * f.b_ecef_nT[0] + dcm_ei[1][i] * f.b_ecef_nT[1] +
				dcm_ei[2][i] * f.b_ecef_nT[2];
		json_kv_doubles(&j, "b_gcrf_nT", bi, 3);
	}
	json_kv_string(&j, "frame", o_gd ? "geodetic" : "geocentric");
	json_kv_double(&j, "decimal_year", year);
	json_kv_bool(&j, "extrapolated", f.extrapolated);
	json_kv_string(&j, "model", model->name);
	json_end_object(&j);
	json_finish(&j);
	rc = TOOL_EXIT_OK;
out:
	umb_igrf_free(model);
	g_option_context_free(ctx);
	g_free(o_utc);
	g_free(o_year);
	g_free(o_gd);
	g_free(o_gc);
	g_free(o_model);
	return rc;
}
