/* Shared mesh-loading options of the umbra subcommands (see tool_mesh.h). */
#include "tool_mesh.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "tool.h"

void tool_mesh_add_options(GOptionContext *ctx, struct tool_mesh_opts *o, int with_materials)
{
	const GOptionEntry e[5] = {
		{ "unit", 0, 0, G_OPTION_ARG_STRING, &o->unit,
		  "Unit of the mesh file's coordinates: mm, cm, m (default) or in", "U" },
		{ "scale", 0, 0, G_OPTION_ARG_STRING, &o->scale,
		  "Extra scale factor applied after --unit (positive, default 1)", "S" },
		{ "strict", 0, 0, G_OPTION_ARG_NONE, &o->strict,
		  "Degenerate or duplicate facets are errors instead of being dropped", NULL },
		{ "materials", 0, 0, G_OPTION_ARG_FILENAME, &o->materials,
		  "Materials file (key-file INI, see docs/materials.md)", "FILE" },
		{ NULL },
	};
	memcpy(o->entries, e, sizeof e);
	if (!with_materials)
		memset(&o->entries[3], 0, sizeof o->entries[3]);
	g_option_context_add_main_entries(ctx, o->entries, NULL);
}

int tool_mesh_parse_units(const char *cmd, const char *unit, const char *scale,
			  struct umb_mesh_load_options *lo)
{
	if (unit && umb_mesh_unit_parse(unit, &lo->unit) != UMB_OK)
		return tool_fail(cmd, "--unit '%s': expected mm, cm, m or in", unit);
	if (scale) {
		double v;
		/* 0 is refused, not read as "default": the API's 0-means-1 is not
		 * the user's */
		if (tool_parse_number(scale, &v) || v <= 0.0)
			return tool_fail(cmd, "--scale '%s': expected a finite positive number", scale);
		lo->scale = v;
	}
	return 0;
}

void tool_mesh_opts_finish(struct tool_mesh_opts *o)
{
	g_free(o->unit);
	g_free(o->scale);
	g_free(o->materials);
	o->unit = NULL;
	o->scale = NULL;
	o->materials = NULL;
}

void tool_mesh_finish(struct tool_mesh *tm)
{
	umb_mesh_free(tm->mesh);
	umb_materials_free(tm->mats);
	g_free(tm->surf);
	g_free(tm->matched);
	memset(tm, 0, sizeof *tm);
}

int tool_mesh_load(const char *cmd, const char *path, const struct tool_mesh_opts *o, int quiet,
		   struct tool_mesh *out)
{
	struct umb_mesh_load_options lo = { UMB_UNIT_M, 1.0, 0 };
	struct tool_mesh tm = { 0 };
	struct umb_err err = { 0 };

	if (!path)
		return tool_fail(cmd, "no mesh file given");
	if (o && tool_mesh_parse_units(cmd, o->unit, o->scale, &lo))
		return TOOL_EXIT_USAGE;
	lo.strict = o ? o->strict : 0;
	if (umb_mesh_load(path, &lo, &tm.mesh, &tm.stats, &err) != UMB_OK)
		return tool_fail_err(cmd, &err);
	if (o && o->materials && umb_materials_load(o->materials, &tm.mats, &err) != UMB_OK) {
		tool_mesh_finish(&tm);
		return tool_fail_err(cmd, &err);
	}
	tm.surf = g_new(struct umb_surface, tm.mesh->n_facets);
	tm.matched = g_new(uint8_t, tm.mesh->n_facets);
	tm.unmatched = umb_materials_assign(tm.mats, tm.mesh, tm.surf, tm.matched);
	if (!quiet) {
		if (tm.stats.degenerate_dropped)
			fprintf(stderr, "umbra %s: warning: %s: %zu degenerate triangle(s) dropped "
					"(first: triangle %zu; zero area, no effect on the results; "
					"--strict refuses the mesh)\n", cmd, path, tm.stats.degenerate_dropped,
				tm.stats.first_degenerate);
		if (tm.stats.duplicate_dropped)
			fprintf(stderr, "umbra %s: warning: %s: %zu duplicate triangle(s) dropped "
					"(first: triangle %zu)\n", cmd, path, tm.stats.duplicate_dropped,
				tm.stats.first_duplicate);
		if (tm.stats.ignored_primitives)
			fprintf(stderr, "umbra %s: warning: %s: %zu point/line primitive(s) ignored\n",
				cmd, path, tm.stats.ignored_primitives);
		if (tm.mats && tm.unmatched)
			fprintf(stderr, "umbra %s: warning: %s: %zu facet(s) match no group of %s\n",
				cmd, path, tm.unmatched, o->materials);
	}
	*out = tm;
	return 0;
}

int tool_mesh_has_problems(const struct umb_validation *v)
{
	struct umb_validation c = *v;
	c.degenerate = 0;
	return umb_validation_has_problems(&c);
}
