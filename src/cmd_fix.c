/* umbra fix MESH -o OUT: flip the facets judged inward-facing (or a chosen
 * list), re-run the check, write the corrected mesh atomically. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <glib.h>

#include "json.h"
#include "tool.h"
#include "tool_mesh.h"
#include "umbra/mesh_export.h"
#include "umbra/orient.h"
#include "umbra/scene.h"

#define CMD "fix"

/* Orientation check of mesh (a scene is built for it). */
static int check_mesh(const struct umb_mesh *m, struct umb_orient_report *r, struct umb_err *err)
{
	struct umb_scene *s = NULL;
	int rc = umb_scene_new(m, &s, err) || umb_orient_check(s, NULL, r, err);
	umb_scene_free(s);
	return rc;
}

int cmd_fix(int argc, char **argv)
{
	gchar *out = NULL, *only = NULL;
	gboolean json = FALSE, quiet = FALSE;
	GOptionEntry entries[] = {
		{ "output", 'o', 0, G_OPTION_ARG_FILENAME, &out, "corrected mesh to write (atomically; format from the extension: .obj .stl .ply .gltf .glb .dae .fbx .3ds)", "OUT" },
		{ "only", 0, 0, G_OPTION_ARG_STRING, &only, "flip only these facets (file triangle indices) instead of every suspect", "I,J,..." },
		{ "json", 0, 0, G_OPTION_ARG_NONE, &json, "print one JSON object on stdout", NULL },
		{ "quiet", 'q', 0, G_OPTION_ARG_NONE, &quiet, "no warnings on stderr", NULL },
		{ NULL },
	};
	GOptionContext *ctx = g_option_context_new("MESH - flip inward-facing facets and write the corrected mesh");
	struct umb_err err = { 0 };
	struct tool_mesh_opts mo = { 0 };
	struct tool_mesh tm = { 0 };
	struct umb_orient_report before = { 0 }, after = { 0 };
	size_t *list = NULL, n_list = 0, *flip = NULL, n_flip = 0;
	int rc = TOOL_EXIT_USAGE;

	tool_options_add(ctx, entries);
	tool_mesh_add_options(ctx, &mo, 0);
	g_option_context_set_description(ctx,
		"Without --only, every facet 'umbra check' judges inward-facing is flipped; the\n"
		"check is then run again on the result.  Facet indices count triangles in file\n"
		"order after triangulation; the output keeps the facet order, groups and material\n"
		"names (degenerate or duplicate triangles dropped on load are not written).\n"
		"Coordinates are written in single precision (assimp export).  .dae and .fbx carry\n"
		"a creation time: SOURCE_DATE_EPOCH (s since 1970, UTC) fixes it for reproducible files.\n"
		"Units: the output mesh is in m (the input converted by --unit/--scale).\n"
		"Exit status: 0 written and nothing left to fix, 1 written but suspects remain,\n"
		"2 bad input (nothing written).\n"
		"Example: umbra fix meshes/generated/sat_flipped.obj -o sat_fixed.obj");
	if ((rc = tool_parse_mesh_command(CMD, ctx, &argc, &argv)))
		goto done;
	rc = TOOL_EXIT_USAGE;
	if (!out) {
		rc = tool_fail(CMD, "missing -o OUT");
		goto done;
	}
	if (!umb_mesh_export_format_for(out)) {
		rc = tool_fail(CMD, "%s: unknown output format (use .obj, .stl, .ply, .gltf, .glb, "
				    ".dae, .fbx or .3ds)", out);
		goto done;
	}
	if (only && tool_parse_index_list(only, &list, &n_list)) {
		rc = tool_fail(CMD, "--only '%s': expected facet indices I,J,...", only);
		goto done;
	}
	rc = tool_mesh_load(CMD, argv[1], &mo, quiet, &tm);
	if (rc)
		goto done;
	rc = TOOL_EXIT_USAGE;
	if (check_mesh(tm.mesh, &before, &err)) {
		rc = tool_fail_err(CMD, &err);
		goto done;
	}
	flip = g_new(size_t, (only ? n_list : before.n_suspects) + 1);
	if (only) {
		for (size_t i = 0; i < n_list; i++) {
			size_t k = list[i] <= UINT32_MAX ? umb_mesh_find_orig(tm.mesh, (uint32_t)list[i])
							 : SIZE_MAX;
			if (k == SIZE_MAX) {
				rc = tool_fail(CMD, "--only: %s has no facet %zu (%zu facets)", argv[1],
					       list[i], tm.mesh->n_facets);
				goto done;
			}
			flip[n_flip++] = k;
		}
	} else {
		for (size_t i = 0; i < before.n_suspects; i++)
			flip[n_flip++] = before.suspects[i].facet;
	}
	if (umb_orient_flip_list(tm.mesh, flip, n_flip, &err) || check_mesh(tm.mesh, &after, &err)) {
		rc = tool_fail_err(CMD, &err);
		goto done;
	}
	/* umb_mesh_export writes atomically (temporary folder, then rename) */
	if (tool_make_parent(out, &err) || umb_mesh_export(tm.mesh, out, NULL, &err)) {
		rc = tool_fail_err(CMD, &err);
		goto done;
	}
	if (json) {
		struct json j;
		json_init(&j, stdout, 1);
		json_begin_object(&j);
		json_kv_string(&j, "file", argv[1]);
		json_kv_string(&j, "output", out);
		json_key(&j, "flipped");
		json_begin_array(&j);
		for (size_t i = 0; i < n_flip; i++)
			json_int(&j, tm.mesh->orig_index[flip[i]]);
		json_end_array(&j);
		json_key(&j, "remaining");
		json_begin_array(&j);
		for (size_t i = 0; i < after.n_suspects; i++)
			json_int(&j, tm.mesh->orig_index[after.suspects[i].facet]);
		json_end_array(&j);
		json_end_object(&j);
		json_finish(&j);
	} else {
		printf("flipped %zu facet(s):", n_flip);
		for (size_t i = 0; i < n_flip; i++)
			printf(" %u", tm.mesh->orig_index[flip[i]]);
		printf("\nafter the fix: %zu facet(s) judged inward-facing\nwrote %s\n",
		       after.n_suspects, out);
	}
	rc = after.n_suspects ? TOOL_EXIT_PROBLEMS : TOOL_EXIT_OK;
done:
	umb_orient_report_finish(&before);
	umb_orient_report_finish(&after);
	tool_mesh_finish(&tm);
	tool_mesh_opts_finish(&mo);
	g_free(list);
	g_free(flip);
	g_free(out);
	g_free(only);
	g_option_context_free(ctx);
	return rc;
}
