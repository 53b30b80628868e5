/* umbra render MESH -o OUT.png [--six | --dir X,Y,Z | --normals]: check images. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <glib.h>

#include "tool.h"
#include "tool_mesh.h"
#include "umbra/illum.h"
#include "umbra/mesh.h"
#include "umbra/orient.h"
#include "umbra/render.h"
#include "umbra/scene.h"

#define CMD "render"

/* "WxH" with both in 1..99999; 0 on success. */
static int parse_size(const char *text, int *w, int *h)
{
	char *end;
	long a, b;
	if (!text || *text < '0' || *text > '9')
		return -1;
	a = strtol(text, &end, 10);
	if (*end != 'x' && *end != 'X')
		return -1;
	if (end[1] < '0' || end[1] > '9')
		return -1;
	b = strtol(end + 1, &end, 10);
	if (*end || a < 1 || b < 1 || a > 99999 || b > 99999)
		return -1;
	*w = (int)a;
	*h = (int)b;
	return 0;
}

int cmd_render(int argc, char **argv)
{
	gchar *out = NULL, *dir_text = NULL, *size_text = NULL, *from_text = NULL, *name = NULL;
	gboolean six = FALSE, normals = FALSE, quiet = FALSE;
	double spacing_m = 0;
	GOptionEntry entries[] = {
		{ "output", 'o', 0, G_OPTION_ARG_FILENAME, &out, "PNG file to write (atomically)", "OUT.png" },
		{ "six", 0, 0, G_OPTION_ARG_NONE, &six, "six-direction check, 3x2 panels +X -X +Y / -Y +Z -Z (default)", NULL },
		{ "dir", 0, 0, G_OPTION_ARG_STRING, &dir_text, "one illumination direction (body frame, towards the source); with --normals: the view direction", "X,Y,Z" },
		{ "normals", 0, 0, G_OPTION_ARG_NONE, &normals, "normals view: false colour of n.v and normal arrows, seen from --dir (default 1,1,1)", NULL },
		{ "view-from", 0, 0, G_OPTION_ARG_STRING, &from_text, "--six: the common eye direction of the six panels (body frame; default 1,-1,1)", "X,Y,Z" },
		{ "size", 0, 0, G_OPTION_ARG_STRING, &size_text, "image size in pixels (default 1200x800 for --six, 800x800 otherwise)", "WxH" },
		{ "spacing", 0, 0, G_OPTION_ARG_DOUBLE, &spacing_m, "illumination sampling spacing (m; default from the model size)", "M" },
		{ "quiet", 'q', 0, G_OPTION_ARG_NONE, &quiet, "no message on success", NULL },
		{ NULL },
	};
	GOptionContext *ctx = g_option_context_new("MESH - draw check images of a mesh");
	struct umb_err err = { 0 };
	struct tool_mesh_opts mo = { 0 };
	struct tool_mesh tm = { 0 };
	const struct umb_mesh *mesh;
	struct umb_scene *scene = NULL;
	struct umb_illum il[6];
	struct umb_orient_report orient;
	struct umb_render_opts ro;
	size_t *marked = NULL;
	char date[16];
	int n_il = 0, rc = TOOL_EXIT_USAGE, width = 0, height = 0;
	double dir[3] = { 1, 1, 1 };

	memset(il, 0, sizeof il);
	memset(&orient, 0, sizeof orient);
	umb_render_opts_default(&ro);
	tool_options_add(ctx, entries);
	tool_mesh_add_options(ctx, &mo, 1);
	g_option_context_set_description(ctx,
		"Colour code (HPS paper, Fig. 4): yellow lit, red shadowed, blue back-facing or\n"
		"not exposed; a partly lit facet is shaded from red (0) to yellow (1) by its lit\n"
		"fraction.  --six: all panels are seen from one oblique camera (--view-from, default\n"
		"+1,-1,+1) at one scale, so faces turned away from the light show too; the light of\n"
		"each panel is an arrow (hollow sun and dashed: light from behind the view plane).\n"
		"--dir: seen from the light.  Facets the orientation check judges inward-facing are\n"
		"outlined in magenta and numbered (file triangle index; dashed where hidden).  Scale\n"
		"bar per panel (m); caption: file name, facets, size (m), spacing, date (UTC; the day\n"
		"of SOURCE_DATE_EPOCH when set).  The same mesh, options and date give the same PNG\n"
		"bytes; the folder of OUT.png is created if missing.\n"
		"Units: --size in pixels, --spacing in m, --dir and --view-from body-frame vectors.\n"
		"Exit status: 0 written, 2 bad input (nothing written).\n"
		"Example: umbra render meshes/generated/sat_flipped.obj -o check.png --size 1500x1000");
	if ((rc = tool_parse_mesh_command(CMD, ctx, &argc, &argv)))
		goto out;
	rc = TOOL_EXIT_USAGE;
	if (!out) {
		rc = tool_fail(CMD, "missing -o OUT.png");
		goto out;
	}
	if (six + normals > 1 || (six && dir_text) || (from_text && (dir_text || normals))) {
		rc = tool_fail(CMD, "give one of --six, --dir X,Y,Z, --normals");
		goto out;
	}
	if (dir_text && (rc = tool_parse_direction(CMD, "--dir", dir_text, dir)))
		goto out;
	if (from_text && (rc = tool_parse_direction(CMD, "--view-from", from_text, ro.view_from)))
		goto out;
	if (size_text && parse_size(size_text, &width, &height)) {
		rc = tool_fail(CMD, "--size '%s': expected WxH in pixels, e.g. 1200x800", size_text);
		goto out;
	}
	if (!(spacing_m >= 0) || !isfinite(spacing_m)) {
		rc = tool_fail(CMD, "--spacing %g: expected a length > 0 (m)", spacing_m);
		goto out;
	}
	rc = tool_mesh_load(CMD, argv[1], &mo, quiet, &tm);
	if (rc)
		goto out;
	rc = TOOL_EXIT_USAGE;
	mesh = tm.mesh;

	enum umb_status st;
	if (tool_make_parent(out, &err)) {
		rc = tool_fail_err(CMD, &err);
		goto out;
	}
	if (normals) {
		st = umb_render_normals_png(mesh, dir, width, height, out, &err);
	} else {
		const double (*dirs)[3] = dir_text ? (const double (*)[3])&dir : umb_six_dirs;
		n_il = dir_text ? 1 : 6;
		if (umb_scene_new(mesh, &scene, &err)) {
			rc = tool_fail_err(CMD, &err);
			goto out;
		}
		for (int k = 0; k < n_il; k++)
			if (umb_illum_init(&il[k], mesh->n_facets, &err)) {
				rc = tool_fail_err(CMD, &err);
				goto out;
			}
		if (umb_illum_compute_many(scene, (size_t)n_il, dirs, spacing_m, il, &err) ||
		    umb_orient_check(scene, NULL, &orient, &err)) {
			rc = tool_fail_err(CMD, &err);
			goto out;
		}
		marked = g_new0(size_t, orient.n_suspects + 1);
		for (size_t i = 0; i < orient.n_suspects; i++)
			marked[i] = orient.suspects[i].facet;
		name = g_path_get_basename(argv[1]);
		tool_image_date(date, sizeof date);
		ro.width = width;
		ro.height = height;
		ro.name = name;
		ro.date = date;
		ro.marked = marked;
		ro.n_marked = orient.n_suspects;
		st = umb_render_check_png(mesh, il, n_il, &ro, out, &err);
	}
	if (st) {
		rc = tool_fail_err(CMD, &err);
		goto out;
	}
	if (!quiet)
		fprintf(stderr, "umbra render: wrote %s (%zu facets)\n", out, mesh->n_facets);
	rc = TOOL_EXIT_OK;
out:
	for (int k = 0; k < 6; k++)
		umb_illum_finish(&il[k]);
	umb_orient_report_finish(&orient);
	umb_scene_free(scene);
	g_free(marked);
	g_free(name);
	g_free(from_text);
	tool_mesh_finish(&tm);
	tool_mesh_opts_finish(&mo);
	g_free(out);
	g_free(dir_text);
	g_free(size_text);
	g_option_context_free(ctx);
	return rc;
}
