/* umbra info MESH: the validation report of a mesh (and its materials). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <glib.h>

#include "json.h"
#include "tool.h"
#include "tool_mesh.h"
#include "umbra/sha256.h"
#include "umbra/validate.h"

/* Which materials-file group a mesh material gets, or NULL. */
static const char *group_of(const struct tool_mesh *tm, const char *material)
{
	long g = umb_materials_find(tm->mats, material);
	return g >= 0 ? tm->mats->names[g] : NULL;
}

/* used[g] != 0 if materials group g applies to some material of the mesh (a
 * group that matches nothing is often a typo; it is listed, not an error:
 * one materials file may serve several meshes).  Computed once per mesh
 * material: asking per group was quadratic (20,000 groups: 11-23 s). */
static uint8_t *groups_used(const struct tool_mesh *tm)
{
	uint8_t *used = g_new0(uint8_t, tm->mats && tm->mats->n ? tm->mats->n : 1);
	for (size_t i = 0; tm->mats && i < tm->mesh->n_materials; i++) {
		long g = umb_materials_find(tm->mats, tm->mesh->material_names[i]);
		if (g >= 0)
			used[g] = 1;
	}
	return used;
}

static void print_json(const char *path, const struct tool_mesh *tm, const struct umb_validation *v)
{
	struct json j;
	char hex[65];
	size_t *group_facets = g_new0(size_t, tm->mesh->n_groups);

	umb_sha256_hex(tm->mesh->sha256, hex);
	json_init(&j, stdout, 1);
	json_begin_object(&j);
	json_kv_string(&j, "file", path);
	json_kv_string(&j, "sha256", hex);
	json_kv_int(&j, "facets", (long long)v->facets);
	json_kv_int(&j, "vertices", (long long)v->vertices);
	json_kv_int(&j, "triangles_read", (long long)tm->stats.triangles_read);
	json_kv_double(&j, "area_m2", v->area_m2);
	json_kv_doubles(&j, "bbox_min_m", v->bbox_min_m, 3);
	json_kv_doubles(&j, "bbox_max_m", v->bbox_max_m, 3);
	json_kv_double(&j, "size_m", v->size_m);
	json_kv_doubles(&j, "centroid_m", v->centroid_m, 3);
	json_kv_bool(&j, "closed", v->closed);
	json_kv_int(&j, "open_edges", (long long)v->open_edges);
	json_kv_int(&j, "nonmanifold_edges", (long long)v->nonmanifold_edges);
	json_kv_int(&j, "inconsistent_edges", (long long)v->inconsistent_edges);
	json_kv_int(&j, "degenerate", (long long)v->degenerate);
	json_kv_int(&j, "duplicate", (long long)v->duplicate);
	json_key(&j, "first_degenerate");
	if (v->first_degenerate == SIZE_MAX)
		json_null(&j);
	else
		json_int(&j, (long long)v->first_degenerate);
	json_key(&j, "first_duplicate");
	if (v->first_duplicate == SIZE_MAX)
		json_null(&j);
	else
		json_int(&j, (long long)v->first_duplicate);
	json_kv_int(&j, "ignored_primitives", (long long)tm->stats.ignored_primitives);
	json_kv_int(&j, "nonfinite_vertices", (long long)v->nonfinite_vertices);
	json_kv_int(&j, "components", (long long)v->components);
	json_kv_int(&j, "components_by_vertex", (long long)v->components_by_vertex);
	json_key(&j, "volume_m3");
	if (v->has_volume)
		json_double(&j, v->volume_m3);
	else
		json_null(&j);
	json_key(&j, "center_of_volume_m");
	if (v->has_volume)
		json_doubles(&j, v->center_of_volume_m, 3);
	else
		json_null(&j);
	json_key(&j, "materials");
	json_begin_array(&j);
	for (size_t i = 0; i < v->n_materials; i++) {
		const char *g = group_of(tm, v->materials[i].name);
		json_begin_object(&j);
		json_kv_string(&j, "name", v->materials[i].name);
		json_kv_int(&j, "facets", (long long)v->materials[i].facets);
		json_kv_double(&j, "area_m2", v->materials[i].area_m2);
		json_key(&j, "group");
		if (g)
			json_string(&j, g);
		else
			json_null(&j);
		json_kv_bool(&j, "matched", g != NULL);
		json_end_object(&j);
	}
	json_end_array(&j);
	json_key(&j, "materials_file");
	if (tm->mats && tm->mats->source_path)
		json_string(&j, tm->mats->source_path);
	else
		json_null(&j);
	json_kv_int(&j, "unmatched_facets", (long long)v->unmatched_facets);
	json_key(&j, "unmatched_materials");
	json_begin_array(&j);
	for (size_t i = 0; i < v->n_materials; i++)
		if (tm->mats && v->materials[i].facets && !group_of(tm, v->materials[i].name))
			json_string(&j, v->materials[i].name);
	json_end_array(&j);
	json_key(&j, "unused_groups");
	json_begin_array(&j);
	uint8_t *used = groups_used(tm);
	for (size_t i = 0; tm->mats && i < tm->mats->n; i++)
		if (!used[i])
			json_string(&j, tm->mats->names[i]);
	g_free(used);
	json_end_array(&j);
	for (size_t k = 0; k < tm->mesh->n_facets; k++)
		group_facets[tm->mesh->facet_group[k]]++;
	json_key(&j, "groups");
	json_begin_array(&j);
	for (size_t i = 0; i < tm->mesh->n_groups; i++) {
		json_begin_object(&j);
		json_kv_string(&j, "name", tm->mesh->group_names[i]);
		json_kv_int(&j, "facets", (long long)group_facets[i]);
		json_end_object(&j);
	}
	json_end_array(&j);
	json_kv_bool(&j, "problems", tool_mesh_has_problems(v));
	json_end_object(&j);
	json_finish(&j);
	g_free(group_facets);
}

static void print_v3(const char *label, const double *x, const char *unit)
{
	printf("%-18s [%.6g, %.6g, %.6g] %s\n", label, x[0], x[1], x[2], unit);
}

static void print_text(const char *path, const struct tool_mesh *tm, const struct umb_validation *v)
{
	char hex[65];

	umb_sha256_hex(tm->mesh->sha256, hex);
	printf("%-18s %s\n", "mesh", path);
	printf("%-18s %s\n", "sha256", hex);
	printf("%-18s %zu (%zu triangles read, %zu degenerate and %zu duplicate dropped)\n", "facets",
	       v->facets, tm->stats.triangles_read, v->degenerate, v->duplicate);
	if (v->degenerate)
		printf("%-18s first dropped degenerate: triangle %zu\n", "", v->first_degenerate);
	if (v->duplicate)
		printf("%-18s first dropped duplicate: triangle %zu\n", "", v->first_duplicate);
	printf("%-18s %zu\n", "vertices", v->vertices);
	printf("%-18s %.6g m^2\n", "area", v->area_m2);
	print_v3("bbox min", v->bbox_min_m, "m");
	print_v3("bbox max", v->bbox_max_m, "m");
	printf("%-18s %.6g m\n", "size (diagonal)", v->size_m);
	print_v3("centroid (area)", v->centroid_m, "m");
	printf("%-18s %s (%zu open, %zu non-manifold, %zu inconsistently wound edges)\n", "edges",
	       v->closed ? "closed" : "OPEN", v->open_edges, v->nonmanifold_edges,
	       v->inconsistent_edges);
	printf("%-18s %zu through shared edges, %zu through shared vertices\n", "components",
	       v->components, v->components_by_vertex);
	if (v->has_volume) {
		printf("%-18s %.6g m^3\n", "volume", v->volume_m3);
		print_v3("centre of volume", v->center_of_volume_m, "m");
	} else {
		printf("%-18s n/a (%s)\n", "volume", v->closed ? "inconsistent winding" : "not closed");
	}
	printf("materials%s%s:\n", tm->mats ? " from " : "",
	       tm->mats && tm->mats->source_path ? tm->mats->source_path : "");
	for (size_t i = 0; i < v->n_materials; i++) {
		const char *g = group_of(tm, v->materials[i].name);
		printf("  %-24s %6zu facets %12.6g m^2  %s%s%s\n", v->materials[i].name,
		       v->materials[i].facets, v->materials[i].area_m2,
		       g ? "[" : tm->mats ? "UNMATCHED" : "", g ? g : "", g ? "]" : "");
	}
	if (tm->mats) {
		printf("%-18s %zu\n", "unmatched facets", v->unmatched_facets);
		uint8_t *used = groups_used(tm);
		for (size_t i = 0; i < tm->mats->n; i++)
			if (!used[i])
				printf("%-18s [%s] matches no material of this mesh\n", "unused group",
				       tm->mats->names[i]);
		g_free(used);
	}
	printf("%-18s %s\n", "result", tool_mesh_has_problems(v) ? "problems found" : "ok");
}

int cmd_info(int argc, char **argv)
{
	struct tool_mesh_opts mo = { 0 };
	struct tool_mesh tm = { 0 };
	struct umb_validation v;
	struct umb_err err = { 0 };
	gboolean json = FALSE;
	GOptionEntry entries[] = {
		{ "json", 0, 0, G_OPTION_ARG_NONE, &json, "Print one JSON object", NULL },
		{ NULL },
	};
	GOptionContext *ctx = g_option_context_new("MESH - validation report of a mesh");
	int rc;

	g_option_context_set_summary(ctx,
		"Loads MESH (any format assimp reads) and reports facets, area, bounding box,\n"
		"centroid, open/non-manifold edges, degenerate and duplicate facets, components,\n"
		"volume and centre of volume, and per-material facet counts and areas.\n"
		"Units: lengths m, areas m^2, volumes m^3 (after --unit/--scale).\n"
		"Exit status: 0 ok, 1 problems found (open, non-manifold or inconsistently\n"
		"wound edges, dropped duplicate facets, unmatched materials; dropped zero-area\n"
		"triangles are a warning, --strict refuses them), 2 bad input or usage.\n"
		"Example: umbra info meshes/nasa42/Kepler.obj --materials meshes/nasa42/Kepler.materials.ini");
	tool_options_add(ctx, entries);
	tool_mesh_add_options(ctx, &mo, 1);
	if ((rc = tool_parse_mesh_command("info", ctx, &argc, &argv)))
		goto done;
	rc = TOOL_EXIT_USAGE;
	if ((rc = tool_mesh_load("info", argv[1], &mo, 0, &tm)))
		goto done;
	if (umb_mesh_validate(tm.mesh, &tm.stats, tm.mats ? tm.matched : NULL, &v, &err)) {
		rc = tool_fail_err("info", &err);
		goto done;
	}
	if (json)
		print_json(argv[1], &tm, &v);
	else
		print_text(argv[1], &tm, &v);
	rc = tool_mesh_has_problems(&v) ? TOOL_EXIT_PROBLEMS : TOOL_EXIT_OK;
	umb_validation_finish(&v);
done:
	tool_mesh_finish(&tm);
	tool_mesh_opts_finish(&mo);
	g_option_context_free(ctx);
	return rc;
}
