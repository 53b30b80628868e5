/* umbra env albedo: sunlight reflected by the Earth onto a spacecraft. */
#include <math.h>
#include <stdio.h>

#include <glib.h>

#include "umbra-config.h"
#include "umbra/albedo.h"
#include "umbra/albedo_dspose.h"
#include "umbra/earth_ir.h"
#include "umbra/eclipse.h"
#include "umbra/ephem.h"
#include "umbra/frames.h"
#include "umbra/time.h"
#include "umbra/vecmath.h"

#include "env.h"
#include "env_epoch.h"
#include "json.h"
#include "tool.h"

#define CMD "env albedo"
#define DEFAULT_MAP "data/albedo/Earth_ALB_2018_CERES_All_5x5.csv" /* below tool_data_dir() */

/* sum of E u over the sources: the direction the light comes from, weighted */
struct sum {
	double e_u[3];
};

static void add(void *ctx, const double u_e[3], double e_W_m2)
{
	struct sum *s = ctx;
	umb_v3_axpy(s->e_u, s->e_u, e_W_m2, u_e);
}

int env_albedo(int argc, char **argv)
{
	char *o_utc = NULL, *o_mjd = NULL, *o_r = NULL, *o_map = NULL;
	gboolean o_json = FALSE;
	GOptionEntry entries[] = {
		{ "utc", 0, 0, G_OPTION_ARG_STRING, &o_utc, "UTC epoch, ISO-8601",
		  "YYYY-MM-DDTHH:MM:SS[.fff][Z]" },
		{ "mjd-tt", 0, 0, G_OPTION_ARG_STRING, &o_mjd, "Epoch as a TT modified Julian date",
		  "MJD" },
		{ "r-gcrf", 0, 0, G_OPTION_ARG_STRING, &o_r, "Spacecraft position, GCRF (m)", "X,Y,Z" },
		{ "map", 0, 0, G_OPTION_ARG_FILENAME, &o_map,
		  "Reflectivity grid CSV, albedo map .ualb or D-SPOSE monthly grid file (its albedo and infrared "
		  "blocks of the epoch's UTC month; default data/albedo/Earth_ALB_2018_CERES_All_5x5.csv)", "FILE" },
		{ "json", 0, 0, G_OPTION_ARG_NONE, &o_json, "JSON output (the default and only format)",
		  NULL },
		{ NULL },
	};
	GOptionContext *ctx = g_option_context_new("- Earth albedo irradiance at a spacecraft");
	g_option_context_set_description(ctx, "Units: position m (GCRF), irradiance W/m^2, pressure Pa, angles deg.\n"
						 "Exit status: 0 ok, 2 bad input.\n"
						 "Example: umbra env albedo --utc 2024-03-20T12:00:00 --r-gcrf 7000000,0,0");
	g_option_context_set_summary(ctx,
		"Prints the albedo sources seen from the spacecraft (cells of the grid that are lit\n"
		"and in view, each a Lambertian reflector: docs/physics.md \"Earth albedo\"):\n"
		"sources, irradiance_W_m2 (their sum), nadir_irradiance_W_m2 (on a plate facing the\n"
		"Earth's centre), pressure_Pa (sum / c) and u_mean_gcrf (irradiance-weighted mean\n"
		"direction towards the sources).  Sun from the Meeus series, ITRF from IAU 2006/2000A.\n"
		"A D-SPOSE file (docs/albedo-format.md) adds map_month and the Earth infrared of its\n"
		"emissivity block: ir_irradiance_W_m2, ir_nadir_irradiance_W_m2 (docs/physics.md\n"
		"\"Earth infrared\").");
	tool_options_add(ctx, entries);
	int rc = TOOL_EXIT_USAGE;
	struct umb_time t;
	struct umb_err err = { 0 };
	struct umb_albedo_map *map = NULL, *ir = NULL;
	double r_i[3], r_e[3], sun_i[3], sun_e[3], dcm_ei[3][3], tot, nad;
	struct sum s = { { 0, 0, 0 } };

	if (env_parse_options(CMD, ctx, &argc, &argv))
		goto out;
	if (env_epoch_position(CMD, o_utc, o_mjd, o_r, &t, r_i))
		goto out;
	if (!(umb_v3_norm(r_i) > UMB_ALBEDO_R_EARTH_M)) {
		tool_fail(CMD, "--r-gcrf: the spacecraft must be above the Earth's surface (|r| = %.0f m)",
			  umb_v3_norm(r_i));
		goto out;
	}
	if (umb_sun_pos_gcrf(t.tt[0], t.tt[1], sun_i, &err)) {
		tool_fail(CMD, "%s: %s", o_utc ? "--utc" : "--mjd-tt", err.msg);
		goto out;
	}
	if (!o_map)
		o_map = tool_data_path(DEFAULT_MAP);
	int month = 0;
	if (umb_dspose_file_is(o_map)) {
		month = umb_dspose_month_of_mjd(umb_time_mjd(t.utc));
		if (umb_dspose_load(o_map, UMB_DSPOSE_ALBEDO, month, &map, &err) ||
		    umb_dspose_load(o_map, UMB_DSPOSE_IR, month, &ir, &err)) {
			tool_fail(CMD, "--map: %s", err.msg);
			goto out;
		}
	} else if (umb_albedo_load(o_map, &map, &err)) {
		tool_fail(CMD, "%s", err.msg);
		goto out;
	}
	umb_frames_dcm_ei(&t, NULL, dcm_ei);
	umb_m3_mul_v3(r_e, dcm_ei, r_i);
	umb_m3_mul_v3(sun_e, dcm_ei, sun_i);
	double d_sun = umb_v3_norm(sun_e);
	umb_v3_scale(sun_e, sun_e, 1.0 / d_sun);
	double phi = UMB_SOLAR_IRRADIANCE_W_M2 * (UMB_AU_M / d_sun) * (UMB_AU_M / d_sun);
	size_t n = umb_albedo_sources(map, r_e, sun_e, phi, add, &s, &tot, &nad);
	double u_i[3] = { 0, 0, 0 };
	if (n) {
		umb_m3t_mul_v3(u_i, dcm_ei, s.e_u);
		umb_v3_normalize(u_i, u_i);
	}
	struct json j;
	json_init(&j, stdout, 1);
	json_begin_object(&j);
	json_kv_string(&j, "map", o_map);
	json_kv_double(&j, "map_global_mean", map->global_mean);
	json_kv_double(&j, "sources", (double)n);
	json_kv_double(&j, "irradiance_W_m2", tot);
	json_kv_double(&j, "nadir_irradiance_W_m2", nad);
	json_kv_double(&j, "pressure_Pa", tot / UMB_SPEED_OF_LIGHT_M_S);
	json_kv_doubles(&j, "u_mean_gcrf", u_i, 3);
	json_kv_double(&j, "solar_irradiance_W_m2", phi);
	json_kv_double(&j, "mjd_tt", umb_time_mjd(t.tt));
	if (ir) {
		struct umb_albedo_result res;
		umb_earth_ir_irradiance(ir, r_e, phi, NULL, NULL, &res);
		json_kv_int(&j, "map_month", month);
		json_kv_double(&j, "ir_irradiance_W_m2", res.e_total_W_m2);
		json_kv_double(&j, "ir_nadir_irradiance_W_m2", res.e_nadir_W_m2);
	}
	json_end_object(&j);
	json_finish(&j);
	rc = TOOL_EXIT_OK;
out:
	umb_albedo_free(map);
	umb_albedo_free(ir);
	g_option_context_free(ctx);
	g_free(o_utc);
	g_free(o_mjd);
	g_free(o_r);
	g_free(o_map);
	return rc;
}
