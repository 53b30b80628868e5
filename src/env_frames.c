/* umbra env frames: a position (and velocity) between GCRF, ITRF and TEME. */
#include <math.h>
#include <stdio.h>

#include <glib.h>

#include "umbra/frames.h"
#include "umbra/time.h"
#include "umbra/vecmath.h"

#include "env.h"
#include "env_epoch.h"
#include "json.h"
#include "tool.h"

#define CMD "env frames"

int env_frames(int argc, char **argv)
{
	char *o_utc = NULL, *o_itrf = NULL, *o_gcrf = NULL, *o_teme = NULL, *o_vel = NULL;
	char *o_eop = NULL;
	gboolean o_json = FALSE;
	GOptionEntry entries[] = {
		{ "utc", 0, 0, G_OPTION_ARG_STRING, &o_utc, "UTC epoch, ISO-8601 (required)",
		  "YYYY-MM-DDTHH:MM:SS[.fff][Z]" },
		{ "itrf", 0, 0, G_OPTION_ARG_STRING, &o_itrf, "Position in ITRF (m)", "X,Y,Z" },
		{ "gcrf", 0, 0, G_OPTION_ARG_STRING, &o_gcrf, "Position in GCRF (m)", "X,Y,Z" },
		{ "teme", 0, 0, G_OPTION_ARG_STRING, &o_teme, "Position in TEME (m, SGP4 output frame)",
		  "X,Y,Z" },
		{ "velocity", 0, 0, G_OPTION_ARG_STRING, &o_vel,
		  "Velocity in the frame of the position (m/s), optional", "VX,VY,VZ" },
		{ "eop", 0, 0, G_OPTION_ARG_STRING, &o_eop,
		  "Earth orientation: UT1-UTC (s), polar motion x, y (arcsec); default 0,0,0",
		  "DUT1_S,XP_ARCSEC,YP_ARCSEC" },
		{ "json", 0, 0, G_OPTION_ARG_NONE, &o_json, "JSON output (the default and only format)",
		  NULL },
		{ NULL },
	};
	GOptionContext *ctx = g_option_context_new("- transform a position between GCRF, ITRF and TEME");
	g_option_context_set_description(ctx, "Units: positions m, geodetic latitude/longitude deg, height m.\n"
						 "Exit status: 0 ok, 2 bad input.\n"
						 "Example: umbra env frames --utc 2004-04-06T07:51:28.386009 --itrf -1033479.383,7901295.2754,6380356.5958");
	g_option_context_set_summary(ctx,
		"Give exactly one of --itrf, --gcrf, --teme.  Prints r_gcrf_m, r_itrf_m, r_teme_m\n"
		"(and v_*_m_s with --velocity) and the WGS84 geodetic latitude/longitude (deg) and\n"
		"height (m) of the point.  GCRF <-> ITRF: IAU 2006/2000A CIO based (ERFA), with the\n"
		"EOP when given; TEME: GMST 1982 (Vallado et al. 2006).");
	tool_options_add(ctx, entries);
	int rc = TOOL_EXIT_USAGE, nin;
	struct umb_time t;
	struct umb_eop eop = { 0 };
	double dut1 = 0.0, r[3], v[3], ri[3], re[3], rt[3], vi[3], ve[3], vt[3];
	const char *which;

	if (env_parse_options(CMD, ctx, &argc, &argv))
		goto out;
	nin = (o_itrf != NULL) + (o_gcrf != NULL) + (o_teme != NULL);
	if (nin != 1) {
		tool_fail(CMD, "give exactly one of --itrf, --gcrf, --teme (see --help)");
		goto out;
	}
	which = o_itrf ? "--itrf" : o_gcrf ? "--gcrf" : "--teme";
	if (tool_parse_doubles(o_itrf ? o_itrf : o_gcrf ? o_gcrf : o_teme, r, 3)) {
		tool_fail(CMD, "%s: expected X,Y,Z in metres (3 finite numbers), got '%s'", which,
			  o_itrf ? o_itrf : o_gcrf ? o_gcrf : o_teme);
		goto out;
	}
	if (o_vel && tool_parse_doubles(o_vel, v, 3)) {
		tool_fail(CMD, "--velocity: expected VX,VY,VZ in m/s (3 finite numbers), got '%s'",
			  o_vel);
		goto out;
	}
	if (o_eop && env_eop_parse(CMD, o_eop, &dut1, &eop))
		goto out;
	if (!o_utc) {
		tool_fail(CMD, "--utc is required (see --help)");
		goto out;
	}
	if (env_epoch_make(CMD, o_utc, NULL, dut1, &t))
		goto out;
	const double *vin = o_vel ? v : NULL;
	if (o_itrf) {
		for (int k = 0; k < 3; k++) { re[k] = r[k]; ve[k] = o_vel ? v[k] : 0.0; }
		umb_frames_itrf_to_gcrf(&t, &eop, re, vin ? ve : NULL, ri, vin ? vi : NULL);
		umb_frames_itrf_to_teme(&t, &eop, re, vin ? ve : NULL, rt, vin ? vt : NULL);
	} else if (o_gcrf) {
		for (int k = 0; k < 3; k++) { ri[k] = r[k]; vi[k] = o_vel ? v[k] : 0.0; }
		umb_frames_gcrf_to_itrf(&t, &eop, ri, vin ? vi : NULL, re, vin ? ve : NULL);
		umb_frames_itrf_to_teme(&t, &eop, re, vin ? ve : NULL, rt, vin ? vt : NULL);
	} else {
		for (int k = 0; k < 3; k++) { rt[k] = r[k]; vt[k] = o_vel ? v[k] : 0.0; }
		umb_frames_teme_to_itrf(&t, &eop, rt, vin ? vt : NULL, re, vin ? ve : NULL);
		umb_frames_itrf_to_gcrf(&t, &eop, re, vin ? ve : NULL, ri, vin ? vi : NULL);
	}
	struct json j;
	json_init(&j, stdout, 1);
	json_begin_object(&j);
	json_kv_string(&j, "input_frame", which + 2);
	json_kv_doubles(&j, "r_gcrf_m", ri, 3);
	json_kv_doubles(&j, "r_itrf_m", re, 3);
	json_kv_doubles(&j, "r_teme_m", rt, 3);
	if (vin) {
		json_kv_doubles(&j, "v_gcrf_m_s", vi, 3);
		json_kv_doubles(&j, "v_itrf_m_s", ve, 3);
		json_kv_doubles(&j, "v_teme_m_s", vt, 3);
	}
	double lat, lon, h;
	if (umb_v3_norm(re) > 0.0 &&
	    umb_ecef_to_geodetic(re, &lat, &lon, &h, NULL) == UMB_OK) {
		json_kv_double(&j, "lat_deg", lat * 180.0 / M_PI);
		json_kv_double(&j, "lon_deg", lon * 180.0 / M_PI);
		json_kv_double(&j, "h_m", h);
	}
	json_kv_double(&j, "dut1_s", t.dut1_s);
	json_kv_double(&j, "xp_arcsec", eop.xp_rad / UMB_ARCSEC_RAD);
	json_kv_double(&j, "yp_arcsec", eop.yp_rad / UMB_ARCSEC_RAD);
	json_end_object(&j);
	json_finish(&j);
	rc = TOOL_EXIT_OK;
out:
	g_option_context_free(ctx);
	g_free(o_utc);
	g_free(o_itrf);
	g_free(o_gcrf);
	g_free(o_teme);
	g_free(o_vel);
	g_free(o_eop);
	return rc;
}
