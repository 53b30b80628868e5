/* umbra env harris-priester: modified Harris-Priester density (Montenbruck & Gill 3.5.2). */
#include <stdio.h>
#include <string.h>

#include <glib.h>

#include "umbra/harris_priester.h"

#include "env.h"
#include "env_epoch.h"
#include "json.h"
#include "tool.h"

#define CMD "env harris-priester"

int env_harris_priester(int argc, char **argv)
{
	char *o_sun = NULL, *o_sat = NULL;
	int o_n = 2;
	gboolean o_json = FALSE;
	GOptionEntry entries[] = {
		{ "r-sun", 0, 0, G_OPTION_ARG_STRING, &o_sun, "Sun position, true of date (m)", "X,Y,Z" },
		{ "r-sat", 0, 0, G_OPTION_ARG_STRING, &o_sat, "Satellite position, true of date (m)", "X,Y,Z" },
		{ "n", 0, 0, G_OPTION_ARG_INT, &o_n,
		  "Cosine exponent: 2 low inclination (default) .. 6 polar orbits", "2..6" },
		{ "json", 0, 0, G_OPTION_ARG_NONE, &o_json, "JSON output (the default and only format)", NULL },
		{ NULL },
	};
	GOptionContext *ctx = g_option_context_new("- modified Harris-Priester atmosphere density");
	g_option_context_set_description(ctx, "Units: positions m, density kg/m^3, altitude m.\n"
						 "Exit status: 0 ok, 2 bad input.\n"
						 "Example: umbra env harris-priester --r-sun 1.496e11,0,0 --r-sat 6778137,0,0");
	g_option_context_set_summary(ctx,
		"Prints rho_kg_m3 (kg/m^3) from the Montenbruck & Gill table 3.8 (mean solar activity,\n"
		"100..1000 km geodetic height; above 1000 km the density is 0 and above_table is true).");
	tool_options_add(ctx, entries);
	int rc = TOOL_EXIT_USAGE;
	double r_sun[3], r_sat[3], rho;
	int flags = 0;
	struct umb_err err = { 0 };

	if (env_parse_options(CMD, ctx, &argc, &argv))
		goto out;
	if (!o_sun || !o_sat) {
		tool_fail(CMD, "--r-sun and --r-sat are required (see --help)");
		goto out;
	}
	if (tool_parse_doubles(o_sun, r_sun, 3)) {
		tool_fail(CMD, "--r-sun: expected X,Y,Z in metres, got '%s'", o_sun);
		goto out;
	}
	if (tool_parse_doubles(o_sat, r_sat, 3)) {
		tool_fail(CMD, "--r-sat: expected X,Y,Z in metres, got '%s'", o_sat);
		goto out;
	}
	if (umb_harris_priester_density(r_sun, r_sat, o_n, &rho, &flags, &err) != UMB_OK) {
		tool_fail_err(CMD, &err);
		goto out;
	}
	struct json j;
	json_init(&j, stdout, 1);
	json_begin_object(&j);
	json_kv_string(&j, "model", "Harris-Priester");
	json_kv_double(&j, "rho_kg_m3", rho);
	json_kv_int(&j, "n", o_n);
	json_kv_bool(&j, "above_table", (flags & UMB_HP_ABOVE_TABLE) != 0);
	json_end_object(&j);
	json_finish(&j);
	rc = TOOL_EXIT_OK;
out:
	g_option_context_free(ctx);
	g_free(o_sun);
	g_free(o_sat);
	return rc;
}
