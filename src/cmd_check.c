/* umbra check MESH: validation, illumination masks (six directions or one),
 * normal-orientation check, and the check image.  JSON layout: docs/user-guide.md. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <glib.h>

#include "json.h"
#include "tool.h"
#include "tool_mesh.h"
#include "umbra/illum.h"
#include "umbra/orient.h"
#include "umbra/render.h"
#include "umbra/scene.h"
#include "umbra/validate.h"

#define CMD "check"

struct check_result {
	const struct tool_mesh *tm;
	struct umb_validation val;
	struct umb_illum il[6];
	struct umb_illum_summary sum[6];
	int n_dirs;
	struct umb_orient_report orient;
	double spacing_m;
	size_t rays;
	enum umb_illum_shadows shadows;
};

static void print_text(const char *path, const struct check_result *c)
{
	const struct umb_mesh *m = c->tm->mesh;
	const struct umb_validation *v = &c->val;

	printf("%s: %zu facets, area %.6g m^2, size %.6g m\n", path, v->facets, v->area_m2, v->size_m);
	printf("edges: %zu open, %zu non-manifold, %zu inconsistently wound; %zu degenerate and "
	       "%zu duplicate triangles dropped\n", v->open_edges, v->nonmanifold_edges,
	       v->inconsistent_edges, v->degenerate, v->duplicate);
	if (c->shadows == UMB_SHADOWS_EXACT)
		printf("illumination (exact shadows: lit polygons, no rays):\n");
	else
		printf("illumination (spacing %.4g m, %zu rays):\n", c->spacing_m, c->rays);
	printf("  %-24s %8s %8s %8s %14s %14s\n", "direction", "lit", "shadowed", "back", "lit m^2",
	       "shadowed m^2");
	for (int d = 0; d < c->n_dirs; d++) {
		const struct umb_illum_summary *s = &c->sum[d];
		char dir[64];
		snprintf(dir, sizeof dir, "(%.4g, %.4g, %.4g)", s->dir[0], s->dir[1], s->dir[2]);
		printf("  %-24s %8zu %8zu %8zu %14.6g %14.6g\n", dir, s->lit, s->shadowed, s->back,
		       s->lit_area_m2, s->shadowed_area_m2);
	}
	printf("  (lit, shadowed, back: facet counts; a partly lit facet counts as lit. lit m^2 is the\n"
	       "   front-facing area the source reaches, shadowed m^2 the front-facing area in shadow,\n"
	       "   the shadowed parts of partly lit facets included)\n");
	printf("orientation: %zu patches, %zu facets judged inward-facing\n", c->orient.n_patches,
	       c->orient.n_suspects);
	for (size_t i = 0; i < c->orient.n_suspects; i++) {
		const struct umb_orient_suspect *s = &c->orient.suspects[i];
		printf("  facet %u (%s, %s): confidence %.2f: %s\n", m->orig_index[s->facet],
		       m->group_names[m->facet_group[s->facet]],
		       m->material_names[m->facet_material[s->facet]], s->confidence,
		       umb_orient_reason_str(s->reason));
	}
}

static void print_facets_json(struct json *j, const struct check_result *c)
{
	const struct umb_mesh *m = c->tm->mesh;
	json_key(j, "facet_list");
	json_begin_array(j);
	for (size_t f = 0; f < m->n_facets; f++) {
		json_begin_object(j);
		json_kv_int(j, "index", m->orig_index[f]);
		json_kv_double(j, "area_m2", m->areas[f]);
		json_kv_doubles(j, "normal", m->normals + 3 * f, 3);
		json_kv_string(j, "material", m->material_names[m->facet_material[f]]);
		json_key(j, "class");
		json_begin_array(j);
		for (int d = 0; d < c->n_dirs; d++)
			json_string(j, umb_facet_class_str((enum umb_facet_class)c->il[d].cls[f]));
		json_end_array(j);
		json_key(j, "lit_fraction");
		json_begin_array(j);
		for (int d = 0; d < c->n_dirs; d++)
			json_double(j, c->il[d].lit_fraction[f]);
		json_end_array(j);
		json_key(j, "lit_centroid");
		json_begin_array(j);
		for (int d = 0; d < c->n_dirs; d++)
			json_doubles(j, c->il[d].lit_centroid + 3 * f, 3);
		json_end_array(j);
		json_end_object(j);
	}
	json_end_array(j);
}

static void print_json(const char *path, const struct check_result *c, int facets, int problems)
{
	const struct umb_mesh *m = c->tm->mesh;
	const struct umb_validation *v = &c->val;
	struct json j;

	json_init(&j, stdout, 1);
	json_begin_object(&j);
	json_kv_string(&j, "file", path);
	json_kv_int(&j, "facets", (long long)v->facets);
	json_kv_double(&j, "area_m2", v->area_m2);
	json_kv_double(&j, "size_m", v->size_m);
	json_kv_int(&j, "open_edges", (long long)v->open_edges);
	json_kv_int(&j, "nonmanifold_edges", (long long)v->nonmanifold_edges);
	json_kv_int(&j, "inconsistent_edges", (long long)v->inconsistent_edges);
	json_kv_int(&j, "degenerate", (long long)v->degenerate);
	json_kv_int(&j, "duplicate", (long long)v->duplicate);
	json_kv_int(&j, "unmatched_facets", (long long)v->unmatched_facets);
	json_key(&j, "inward");
	json_begin_array(&j);
	for (size_t i = 0; i < c->orient.n_suspects; i++)
		json_int(&j, m->orig_index[c->orient.suspects[i].facet]);
	json_end_array(&j);
	json_key(&j, "suspects");
	json_begin_array(&j);
	for (size_t i = 0; i < c->orient.n_suspects; i++) {
		const struct umb_orient_suspect *s = &c->orient.suspects[i];
		json_begin_object(&j);
		json_kv_int(&j, "index", m->orig_index[s->facet]);
		json_kv_double(&j, "confidence", s->confidence);
		json_kv_string(&j, "reason", umb_orient_reason_str(s->reason));
		json_kv_int(&j, "patch", (long long)s->patch);
		json_end_object(&j);
	}
	json_end_array(&j);
	json_kv_int(&j, "patches", (long long)c->orient.n_patches);
	json_kv_string(&j, "shadows", umb_illum_shadows_str(c->shadows));
	json_kv_double(&j, "spacing_m", c->spacing_m);
	json_kv_int(&j, "rays", (long long)c->rays);
	json_key(&j, "directions");
	json_begin_array(&j);
	for (int d = 0; d < c->n_dirs; d++) {
		const struct umb_illum_summary *s = &c->sum[d];
		json_begin_object(&j);
		json_kv_doubles(&j, "dir", s->dir, 3);
		json_kv_int(&j, "lit", (long long)s->lit);
		json_kv_int(&j, "shadowed", (long long)s->shadowed);
		json_kv_int(&j, "back", (long long)s->back);
		json_kv_double(&j, "lit_area_m2", s->lit_area_m2);
		json_kv_double(&j, "shadowed_area_m2", s->shadowed_area_m2);
		json_kv_double(&j, "back_area_m2", s->back_area_m2);
		json_end_object(&j);
	}
	json_end_array(&j);
	if (facets)
		print_facets_json(&j, c);
	json_kv_bool(&j, "problems", problems);
	json_end_object(&j);
	json_finish(&j);
}

/* The check image: the masks, the orientation suspects outlined and
 * numbered, a caption with the file name, the spacing and the date. */
static int write_png(const char *mesh_path, const char *png, const struct check_result *c)
{
	struct umb_render_opts o;
	struct umb_err err = { 0 };
	size_t *marked = g_new0(size_t, c->orient.n_suspects + 1);
	char date[16];
	gchar *name = g_path_get_basename(mesh_path);
	int rc = TOOL_EXIT_OK;

	umb_render_opts_default(&o);
	for (size_t i = 0; i < c->orient.n_suspects; i++)
		marked[i] = c->orient.suspects[i].facet;
	tool_image_date(date, sizeof date);
	o.name = name;
	o.date = date;
	o.spacing_m = c->spacing_m;
	o.marked = marked;
	o.n_marked = c->orient.n_suspects;
	if (umb_render_check_png(c->tm->mesh, c->il, c->n_dirs, &o, png, &err))
		rc = tool_fail_err(CMD, &err);
	g_free(marked);
	g_free(name);
	return rc;
}

int cmd_check(int argc, char **argv)
{
	gchar *png = NULL, *dir_text = NULL, *shadows = NULL;
	gboolean json = FALSE, facets = FALSE, quiet = FALSE;
	double spacing_m = 0, dir[3] = { 0, 0, 0 };
	GOptionEntry entries[] = {
		{ "dir", 0, 0, G_OPTION_ARG_STRING, &dir_text, "one illumination direction (body frame, towards the source) instead of the six axes", "X,Y,Z" },
		{ "spacing", 0, 0, G_OPTION_ARG_DOUBLE, &spacing_m, "illumination sampling spacing (m; default: bounding-box diagonal / 400)", "M" },
		{ "shadows", 0, 0, G_OPTION_ARG_STRING, &shadows, "sampled (default) or exact (lit polygons by clipping; --spacing unused)", "MODE" },
		{ "png", 0, 0, G_OPTION_ARG_FILENAME, &png, "write the check image (3x2 panels, or one view with --dir)", "OUT.png" },
		{ "json", 0, 0, G_OPTION_ARG_NONE, &json, "print one JSON object on stdout", NULL },
		{ "facets", 0, 0, G_OPTION_ARG_NONE, &facets, "with --json: add the per-facet list \"facet_list\"", NULL },
		{ "quiet", 'q', 0, G_OPTION_ARG_NONE, &quiet, "no warnings on stderr", NULL },
		{ NULL },
	};
	GOptionContext *ctx = g_option_context_new("MESH - check a mesh: validation, illumination masks, normal orientation");
	struct umb_err err = { 0 };
	struct tool_mesh_opts mo = { 0 };
	struct tool_mesh tm = { 0 };
	struct umb_scene *scene = NULL;
	struct check_result c;
	int rc = TOOL_EXIT_USAGE, problems;

	memset(&c, 0, sizeof c);
	tool_options_add(ctx, entries);
	tool_mesh_add_options(ctx, &mo, 1);
	g_option_context_set_description(ctx,
		"Masks: for each direction u, a facet is back-facing (n.u <= 0), lit, or shadowed\n"
		"(front-facing, fully occluded); partly lit facets count as lit with their lit\n"
		"fraction.  Orientation: facets whose normal points into the body are listed with\n"
		"a confidence (docs/orientation.md); 'umbra fix' flips them.  Facet indices count\n"
		"triangles in file order after triangulation.\n"
		"Units: areas m^2, --spacing m, --dir a body-frame vector towards the source.\n"
		"'shadowed m^2' is the front-facing area in shadow, the shadowed parts of partly lit\n"
		"facets (which count as lit) included.\n"
		"Exit status: 0 no problem, 1 problems found (inward facets, open, non-manifold or\n"
		"inconsistent edges, dropped duplicate facets, facets without a material group;\n"
		"dropped zero-area triangles are a warning, --strict refuses them), 2 bad input.\n"
		"Image (--png): all six panels seen from one oblique camera from (+1, -1, +1), at one\n"
		"scale, the light of each panel as an arrow (hollow sun, dashed: light from behind);\n"
		"yellow lit, red shadowed, blue back-facing; inward-facing suspects outlined in\n"
		"magenta with their facet numbers (dashed where hidden); a scale bar per panel (m);\n"
		"the caption has the file name, facets, size (m), spacing and the date (UTC; the day\n"
		"of SOURCE_DATE_EPOCH when set, for reproducible images).\n"
		"Example: umbra check meshes/nasa42/Kepler.obj --materials meshes/nasa42/Kepler.materials.ini\n"
		"         --png kepler-check.png");
	if ((rc = tool_parse_mesh_command(CMD, ctx, &argc, &argv)) ||
	    (dir_text && (rc = tool_parse_direction(CMD, "--dir", dir_text, dir))))
		goto out;
	rc = TOOL_EXIT_USAGE;
	if (!(spacing_m >= 0) || !isfinite(spacing_m)) {
		rc = tool_fail(CMD, "--spacing %g: expected a length > 0 (m)", spacing_m);
		goto out;
	}
	if (shadows && umb_illum_shadows_parse(shadows, &c.shadows, &err)) {
		rc = tool_fail(CMD, "--shadows: %s", err.msg);
		goto out;
	}
	if (facets && !json) {
		rc = tool_fail(CMD, "--facets needs --json");
		goto out;
	}
	rc = tool_mesh_load(CMD, argv[1], &mo, quiet, &tm);
	if (rc)
		goto out;
	rc = TOOL_EXIT_USAGE;
	c.tm = &tm;
	if (umb_mesh_validate(tm.mesh, &tm.stats, tm.mats ? tm.matched : NULL, &c.val, &err) ||
	    umb_scene_new(tm.mesh, &scene, &err)) {
		rc = tool_fail_err(CMD, &err);
		goto out;
	}
	c.n_dirs = dir_text ? 1 : 6;
	for (int d = 0; d < c.n_dirs; d++)
		if (umb_illum_init(&c.il[d], tm.mesh->n_facets, &err)) {
			rc = tool_fail_err(CMD, &err);
			goto out;
		}
	if (umb_illum_compute_many_shadows(scene, (size_t)c.n_dirs,
					   dir_text ? (const double (*)[3])&dir : umb_six_dirs, spacing_m,
					   c.shadows, c.il, &err) ||
	    umb_orient_check(scene, NULL, &c.orient, &err)) {
		rc = tool_fail_err(CMD, &err);
		goto out;
	}
	c.spacing_m = c.il[0].spacing_m;
	for (int d = 0; d < c.n_dirs; d++) {
		umb_illum_summarize(&c.il[d], tm.mesh, &c.sum[d]);
		c.rays += c.il[d].rays;
	}
	if (png && tool_make_parent(png, &err)) {
		rc = tool_fail_err(CMD, &err);
		goto out;
	}
	if (png && (rc = write_png(argv[1], png, &c)))
		goto out;
	problems = c.orient.n_suspects > 0 || tool_mesh_has_problems(&c.val);
	if (json)
		print_json(argv[1], &c, facets, problems);
	else
		print_text(argv[1], &c);
	if (png && !quiet)
		fprintf(stderr, "umbra check: wrote %s\n", png);
	rc = problems ? TOOL_EXIT_PROBLEMS : TOOL_EXIT_OK;
out:
	for (int d = 0; d < 6; d++)
		umb_illum_finish(&c.il[d]);
	umb_orient_report_finish(&c.orient);
	umb_validation_finish(&c.val);
	umb_scene_free(scene);
	tool_mesh_finish(&tm);
	tool_mesh_opts_finish(&mo);
	g_free(png);
	g_free(dir_text);
	g_free(shadows);
	g_option_context_free(ctx);
	return rc;
}
