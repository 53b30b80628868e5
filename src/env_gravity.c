/* umbra env gravity: spherical-harmonic gravity at an Earth-fixed point, or
 * the simple degree-6 zonal model (--model simple6). */
#include <stdio.h>
#include <string.h>

#include <glib.h>

#include "umbra/gravity.h"

#include "env.h"
#include "env_epoch.h"
#include "json.h"
#include "tool.h"

#define CMD "env gravity"

/* Opens the document and writes the result keys (the caller adds the rest). */
static void print_result(struct json *j, const struct umb_gravity_result *res)
{
	json_init(j, stdout, 1);
	json_begin_object(j);
	json_kv_doubles(j, "accel_m_s2", res->accel_m_s2, 3);
	json_kv_double(j, "potential_m2_s2", res->potential_m2_s2);
	json_key(j, "gradient_s2");
	json_begin_array(j);
	for (int i = 0; i < 3; i++)
		json_doubles(j, res->gradient_s2[i], 3);
	json_end_array(j);
}

/* --model simple6: the zonal J2..J6 model of EGM2008 (umb_gravity_zonal_eval). */
static int simple6(const char *ecef, int degree, int order, const char *method, double gm, double radius)
{
	struct umb_gravity_zonal z;
	struct umb_gravity_result res;
	struct umb_err err = { 0 };
	double r[3];
	if (!ecef) {
		tool_fail(CMD, "--ecef is required (see --help)");
		return TOOL_EXIT_USAGE;
	}
	if (degree >= 0 || order >= 0 || method || gm != 0 || radius != 0) {
		tool_fail(CMD, "--model simple6 takes no --degree, --order, --method, --gm or --radius "
			  "(it is the fixed zonal J2..J6 model of EGM2008)");
		return TOOL_EXIT_USAGE;
	}
	if (tool_parse_doubles(ecef, r, 3)) {
		tool_fail(CMD, "--ecef: expected X,Y,Z in metres (3 finite numbers), got '%s'", ecef);
		return TOOL_EXIT_USAGE;
	}
	umb_gravity_zonal_egm2008(&z);
	if (umb_gravity_zonal_eval(&z, r, &res, &err)) {
		tool_fail(CMD, "--ecef: %s", err.msg);
		return TOOL_EXIT_USAGE;
	}
	struct json j;
	print_result(&j, &res);
	json_kv_string(&j, "model", "simple6");
	json_kv_string(&j, "tide_system", "tide_free");
	json_kv_int(&j, "degree", 6);
	json_kv_int(&j, "order", 0);
	json_kv_double(&j, "gm_m3_s2", z.gm_m3_s2);
	json_kv_double(&j, "radius_m", z.radius_m);
	json_kv_doubles(&j, "r_ecef_m", r, 3);
	json_end_object(&j);
	json_finish(&j);
	return TOOL_EXIT_OK;
}

int env_gravity(int argc, char **argv)
{
	char *o_model = NULL, *o_ecef = NULL, *o_method = NULL;
	gint o_degree = -1, o_order = -1;
	gdouble o_gm = 0, o_radius = 0;
	gboolean o_json = FALSE;
	GOptionEntry entries[] = {
		{ "model", 0, 0, G_OPTION_ARG_FILENAME, &o_model,
		  "Coefficient file: ICGEM .gfc or plain 'n m C S' table (e.g. data/gravity/EGM2008_120.gfc), "
		  "or simple6 (zonal J2..J6 of EGM2008, no file)", "FILE|simple6" },
		{ "degree", 0, 0, G_OPTION_ARG_INT, &o_degree, "Maximum degree N (<= the model's)", "N" },
		{ "order", 0, 0, G_OPTION_ARG_INT, &o_order, "Maximum order M (<= N; default N)", "M" },
		{ "ecef", 0, 0, G_OPTION_ARG_STRING, &o_ecef, "Earth-fixed (ITRF) position (m)", "X,Y,Z" },
		{ "method", 0, 0, G_OPTION_ARG_STRING, &o_method,
		  "legendre (geocentric, HPS pole interpolation) or pines (default)", "METHOD" },
		{ "gm", 0, 0, G_OPTION_ARG_DOUBLE, &o_gm,
		  "GM (m^3/s^2); required for files without a header, overrides the file's", "GM" },
		{ "radius", 0, 0, G_OPTION_ARG_DOUBLE, &o_radius,
		  "Reference radius (m); required for files without a header", "A" },
		{ "json", 0, 0, G_OPTION_ARG_NONE, &o_json, "JSON output (the default and only format)", NULL },
		{ NULL },
	};
	GOptionContext *ctx = g_option_context_new("- spherical-harmonic gravity field");
	g_option_context_set_description(ctx, "Units: positions m (ECEF), acceleration m/s^2, potential m^2/s^2, gradient 1/s^2.\n"
						 "Exit status: 0 ok, 2 bad input.\n"
						 "Example: umbra env gravity --model data/gravity/JGM3.gfc --degree 8 --ecef 7000000,0,0\n"
						 "Example: umbra env gravity --model simple6 --ecef 7000000,0,0");
	g_option_context_set_summary(ctx,
		"Prints accel_m_s2 (grad U, Earth-fixed axes), potential_m2_s2 (U, positive,\n"
		"GM/r for a point mass) and gradient_s2 (grad grad U, 3x3) of a fully normalised\n"
		"spherical-harmonic model truncated at degree N and order M.\n"
		"EGM2008_to360_TideFree.txt and EGM96_deg18_from42.txt have no header: give\n"
		"--gm 3.986004415e14 --radius 6378136.3 (EGM2008) or --gm 3.986004418e14\n"
		"--radius 6378136.3 (EGM96).\n"
		"--model simple6 is HPS's simple model: the zonal terms J2..J6 of EGM2008\n"
		"(tide free, GM 3.986004415e14, a 6378136.3 m) in closed form, equal to the\n"
		"series truncated at degree 6, order 0; --degree and --order do not apply.");
	tool_options_add(ctx, entries);
	int rc = TOOL_EXIT_USAGE;
	struct umb_gravity_model *model = NULL;
	struct umb_gravity_workspace ws;
	struct umb_err err = { 0 };
	double r[3];
	enum umb_gravity_method method = UMB_GRAVITY_PINES;

	memset(&ws, 0, sizeof ws);
	if (env_parse_options(CMD, ctx, &argc, &argv))
		goto out;
	if (o_model && !strcmp(o_model, "simple6")) {
		rc = simple6(o_ecef, o_degree, o_order, o_method, o_gm, o_radius);
		goto out;
	}
	if (!o_model || !o_ecef || o_degree < 0) {
		tool_fail(CMD, "--model, --degree and --ecef are required (see --help)");
		goto out;
	}
	if (tool_parse_doubles(o_ecef, r, 3)) {
		tool_fail(CMD, "--ecef: expected X,Y,Z in metres (3 finite numbers), got '%s'", o_ecef);
		goto out;
	}
	if (o_method) {
		if (!strcmp(o_method, "legendre"))
			method = UMB_GRAVITY_LEGENDRE;
		else if (strcmp(o_method, "pines")) {
			tool_fail(CMD, "--method: expected legendre or pines, got '%s'", o_method);
			goto out;
		}
	}
	if (o_gm < 0 || o_radius < 0) {
		tool_fail(CMD, "--gm and --radius must be positive");
		goto out;
	}
	if (o_order < 0)
		o_order = o_degree;
	if (o_order > o_degree) {
		tool_fail(CMD, "--order %d exceeds --degree %d", o_order, o_degree);
		goto out;
	}
	struct umb_gravity_load_opts lo = { .gm_m3_s2 = o_gm, .radius_m = o_radius,
					    .max_degree = o_degree > 0 ? o_degree : 1 };
	if (umb_gravity_model_load(o_model, &lo, &model, &err)) {
		tool_fail(CMD, "--model: %s", err.msg);
		goto out;
	}
	if (o_degree > model->nmax) {
		tool_fail(CMD, "--degree %d exceeds the degree %d of %s", o_degree, model->nmax, o_model);
		goto out;
	}
	if (umb_gravity_workspace_init(&ws, model->nmax, &err)) {
		tool_fail_err(CMD, &err);
		goto out;
	}
	struct umb_gravity_result res;
	if (umb_gravity_sh(model, &ws, method, o_degree, o_order, r, 1, &res, &err)) {
		tool_fail(CMD, "--ecef: %s", err.msg);
		goto out;
	}
	struct json j;
	print_result(&j, &res);
	json_kv_string(&j, "model", model->name);
	json_kv_string(&j, "tide_system", model->tide_system);
	json_kv_string(&j, "method", method == UMB_GRAVITY_LEGENDRE ? "legendre" : "pines");
	json_kv_int(&j, "degree", o_degree);
	json_kv_int(&j, "order", o_order);
	json_kv_double(&j, "gm_m3_s2", model->gm_m3_s2);
	json_kv_double(&j, "radius_m", model->radius_m);
	json_kv_doubles(&j, "r_ecef_m", r, 3);
	json_end_object(&j);
	json_finish(&j);
	rc = TOOL_EXIT_OK;
out:
	umb_gravity_workspace_finish(&ws);
	umb_gravity_model_free(model);
	g_option_context_free(ctx);
	g_free(o_model);
	g_free(o_ecef);
	g_free(o_method);
	return rc;
}
