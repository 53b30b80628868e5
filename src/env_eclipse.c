/* umbra env eclipse: Earth (and Moon) shadow and solar radiation pressure at a spacecraft. */
#include <stdio.h>

#include <glib.h>

#include "umbra/eclipse.h"
#include "umbra/ephem.h"
#include "umbra/time.h"

#include "env.h"
#include "env_epoch.h"
#include "json.h"
#include "tool.h"

#define CMD "env eclipse"

int env_eclipse(int argc, char **argv)
{
	char *o_utc = NULL, *o_mjd = NULL, *o_r = NULL;
	gboolean o_json = FALSE, o_no_moon = FALSE;
	GOptionEntry entries[] = {
		{ "utc", 0, 0, G_OPTION_ARG_STRING, &o_utc, "UTC epoch, ISO-8601",
		  "YYYY-MM-DDTHH:MM:SS[.fff][Z]" },
		{ "mjd-tt", 0, 0, G_OPTION_ARG_STRING, &o_mjd, "Epoch as a TT modified Julian date",
		  "MJD" },
		{ "r-gcrf", 0, 0, G_OPTION_ARG_STRING, &o_r, "Spacecraft position, GCRF (m)", "X,Y,Z" },
		{ "no-moon", 0, 0, G_OPTION_ARG_NONE, &o_no_moon, "Ignore the Moon's shadow", NULL },
		{ "json", 0, 0, G_OPTION_ARG_NONE, &o_json, "JSON output (the default and only format)",
		  NULL },
		{ NULL },
	};
	GOptionContext *ctx = g_option_context_new("- eclipse and solar radiation pressure");
	g_option_context_set_description(ctx, "Units: positions m (GCRF), lit fraction 0..1, pressure Pa.\n"
						 "Exit status: 0 ok, 2 bad input.\n"
						 "Example: umbra env eclipse --utc 2020-03-20T00:00:00 --r-gcrf 7000000,0,0");
	g_option_context_set_summary(ctx,
		"Prints lit_fraction (visible fraction of the solar disc), type (none, partial,\n"
		"annular, total) and srp_pressure_Pa = 1361 W/m^2 / c * (1 AU / d)^2 * lit_fraction,\n"
		"d the spacecraft-Sun distance.  Conical shadows of the Earth (sphere, WGS84 a) and\n"
		"the Moon, Sun and Moon from the Meeus series.");
	tool_options_add(ctx, entries);
	int rc = TOOL_EXIT_USAGE;
	struct umb_time t;
	struct umb_err err = { 0 };
	struct umb_eclipse e;
	double r[3], sun[3], moon[3];

	if (env_parse_options(CMD, ctx, &argc, &argv))
		goto out;
	if (env_epoch_position(CMD, o_utc, o_mjd, o_r, &t, r))
		goto out;
	if (umb_sun_pos_gcrf(t.tt[0], t.tt[1], sun, &err) ||
	    umb_moon_pos_gcrf(t.tt[0], t.tt[1], moon, &err)) {
		tool_fail(CMD, "%s: %s", o_utc ? "--utc" : "--mjd-tt", err.msg);
		goto out;
	}
	if (umb_eclipse_eval(r, sun, o_no_moon ? NULL : moon, &e, &err)) {
		tool_fail(CMD, "--r-gcrf: %s", err.msg);
		goto out;
	}
	struct json j;
	json_init(&j, stdout, 1);
	json_begin_object(&j);
	json_kv_double(&j, "lit_fraction", e.lit_fraction);
	json_kv_string(&j, "type", umb_eclipse_type_name(e.type));
	json_kv_double(&j, "srp_pressure_Pa", e.srp_pressure_Pa);
	json_kv_double(&j, "earth_lit_fraction", e.earth_fraction);
	json_kv_double(&j, "moon_lit_fraction", e.moon_fraction);
	json_kv_bool(&j, "moon_shadow", !o_no_moon);
	json_kv_double(&j, "sun_distance_m", e.sun_dist_m);
	json_kv_doubles(&j, "u_sun_gcrf", e.u_sun_i, 3);
	json_kv_doubles(&j, "r_sun_gcrf_m", sun, 3);
	json_kv_double(&j, "mjd_tt", umb_time_mjd(t.tt));
	json_end_object(&j);
	json_finish(&j);
	rc = TOOL_EXIT_OK;
out:
	g_option_context_free(ctx);
	g_free(o_utc);
	g_free(o_mjd);
	g_free(o_r);
	return rc;
}
