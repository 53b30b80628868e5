/* Umbra Studio under Xvfb + Mesa llvmpipe, driven through its GActions
 * (--action), checked through its state dump (--state) and the pixels of its
 * screenshots (--screenshot / screenshot= steps).
 *
 * The test starts its own X server (Xvfb -displayfd) and skips every case,
 * saying why, when Xvfb is not installed.  Colours: the six-direction view
 * draws facets flat in the HPS Figure 4 code (gldraw.h: UMB_GL_RGB_*), so a
 * pixel at a facet's centroid has exactly the facet's class colour; the
 * tolerance of 3 per channel only allows for a different GL rasteriser
 * rounding. */
#include <errno.h>
#include <math.h>
#include <fcntl.h>
#include <gdk-pixbuf/gdk-pixbuf.h>
#include <glib.h>
#include <glib/gstdio.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "studio-harness.h"
#include "testutil.h"
#include "umbra/illum.h"
#include "umbra/material.h"
#include "umbra/mesh.h"
#include "umbra/scene.h"
#include "umbra/sha256.h"
#include "umbra/table.h"

static const uint8_t rgb_lit[3] = { 255, 212, 0 }, rgb_back[3] = { 31, 94, 196 };

/* The string at jpath contains sub. */
static void assert_str_has(JsonNode *st, const char *jpath, const char *sub)
{
	char *v = studio_state_str(st, jpath);
	if (!strstr(v, sub))
		g_error("%s is '%s', expected it to contain '%s'", jpath, v, sub);
	g_free(v);
}

/* The HPS Figure 4 case: the bus +x face (triangles 2 and 3) wound inwards is
 * blue (back-facing) in the "Sun from +X" panel, found by the check, yellow
 * after the flip, blue again after undo and yellow after redo. */
static void test_figure4(gconstpointer data)
{
	const struct studio_ctx *c = data;
	SKIP_IF_NEEDED(c);
	char *s0 = studio_tmp_path(c, "f4-0.png"), *s1 = studio_tmp_path(c, "f4-1.png"), *s2 = studio_tmp_path(c, "f4-2.png"),
	     *s3 = studio_tmp_path(c, "f4-3.png");
	char *j0 = studio_tmp_path(c, "f4-0.json"), *j1 = studio_tmp_path(c, "f4-1.json"), *j2 = studio_tmp_path(c, "f4-2.json"),
	     *j3 = studio_tmp_path(c, "f4-3.json");
	char *a0 = g_strconcat("screenshot=", s0, NULL), *b0 = g_strconcat("state=", j0, NULL);
	char *a1 = g_strconcat("screenshot=", s1, NULL), *b1 = g_strconcat("state=", j1, NULL);
	char *a2 = g_strconcat("screenshot=", s2, NULL), *b2 = g_strconcat("state=", j2, NULL);
	const char *args[] = { "--open", "meshes/generated/sat_flipped.obj", "--view", "six", "--probe", "2:0",
			       "--action", a0, "--action", "check", "--action", b0,
			       "--action", "flip-suspects", "--action", a1, "--action", b1,
			       "--action", "undo", "--action", a2, "--action", b2,
			       "--action", "redo", "--screenshot", s3, "--state", j3, NULL };
	g_assert_cmpint(studio_run(c, args, NULL, NULL), ==, 0);

	JsonNode *st = studio_state_load(j0);
	char *sus = studio_state_list(st, "$.model.suspects");
	g_assert_cmpstr(sus, ==, "2, 3"); /* the two triangles of the flipped face */
	g_assert_cmpint(studio_state_int(st, "$.model.checked"), ==, 1);
	int x = (int)studio_state_int(st, "$.model.probe.x"), y = (int)studio_state_int(st, "$.model.probe.y");
	studio_assert_color(s0, x, y, rgb_back, "flipped face before the fix");
	g_free(sus);
	json_node_unref(st);

	st = studio_state_load(j1);
	sus = studio_state_list(st, "$.model.suspects");
	g_assert_cmpstr(sus, ==, ""); /* re-checked after the flip */
	g_assert_cmpint(studio_state_int(st, "$.model.undo"), ==, 1);
	g_assert_cmpint(studio_state_int(st, "$.model.dirty"), ==, 1);
	studio_assert_color(s1, x, y, rgb_lit, "face after the fix");
	g_free(sus);
	json_node_unref(st);

	st = studio_state_load(j2);
	sus = studio_state_list(st, "$.model.suspects");
	g_assert_cmpstr(sus, ==, "2, 3");
	g_assert_cmpint(studio_state_int(st, "$.model.undo"), ==, 0);
	g_assert_cmpint(studio_state_int(st, "$.model.redo"), ==, 1);
	studio_assert_color(s2, x, y, rgb_back, "face after undo");
	g_free(sus);
	json_node_unref(st);

	st = studio_state_load(j3);
	g_assert_cmpint(studio_state_int(st, "$.model.undo"), ==, 1);
	g_assert_cmpint(studio_state_int(st, "$.model.redo"), ==, 0);
	g_assert_cmpint(studio_state_int(st, "$.errors"), ==, 0);
	studio_assert_color(s3, x, y, rgb_lit, "face after redo");
	json_node_unref(st);
	for (char **p = (char *[]){ s0, s1, s2, s3, j0, j1, j2, j3, a0, a1, a2, b0, b1, b2, NULL }; *p; p++)
		g_free(*p);
}

/* A real model (NASA 42 1U CubeSat): flip its largest facet lit from +X on
 * purpose, see it turn blue in the +X panel, let the check find it, fix it. */
static void test_cubesat(gconstpointer data)
{
	const struct studio_ctx *c = data;
	SKIP_IF_NEEDED(c);
	const char *mesh_rel = "meshes/nasa42/Cubesat_1U.obj";
	char *mesh_path = umb_test_src_path(mesh_rel);
	struct umb_mesh *m = NULL;
	struct umb_scene *sc = NULL;
	struct umb_illum il;
	struct umb_err err = { 0 };
	g_assert_cmpint(umb_mesh_load(mesh_path, NULL, &m, NULL, &err), ==, UMB_OK);
	g_assert_cmpint(umb_scene_new(m, &sc, &err), ==, UMB_OK);
	g_assert_cmpint(umb_illum_init(&il, m->n_facets, &err), ==, UMB_OK);
	g_assert_cmpint(umb_illum_compute(sc, umb_six_dirs[0], 0, &il, &err), ==, UMB_OK);
	size_t best = SIZE_MAX;
	for (size_t k = 0; k < m->n_facets; k++)
		if (il.cls[k] == UMB_FACET_LIT && il.lit_fraction[k] == 1 &&
		    (best == SIZE_MAX || m->areas[k] > m->areas[best]))
			best = k;
	g_assert_cmpuint(best, !=, SIZE_MAX);
	umb_illum_finish(&il);
	umb_scene_free(sc);
	umb_mesh_free(m);
	g_free(mesh_path);

	char probe[32], flip[48];
	snprintf(probe, sizeof probe, "%zu:0", best);
	snprintf(flip, sizeof flip, "flip=%zu", best);
	char *s0 = studio_tmp_path(c, "cs-0.png"), *s1 = studio_tmp_path(c, "cs-1.png"), *s2 = studio_tmp_path(c, "cs-2.png");
	char *j1 = studio_tmp_path(c, "cs-1.json"), *j2 = studio_tmp_path(c, "cs-2.json");
	char *a0 = g_strconcat("screenshot=", s0, NULL), *a1 = g_strconcat("screenshot=", s1, NULL);
	char *b1 = g_strconcat("state=", j1, NULL);
	const char *args[] = { "--open", mesh_rel, "--view", "six", "--probe", probe,
			       "--action", a0, "--action", flip, "--action", "check",
			       "--action", a1, "--action", b1, "--action", "flip-suspects",
			       "--screenshot", s2, "--state", j2, NULL };
	g_assert_cmpint(studio_run(c, args, NULL, NULL), ==, 0);
	JsonNode *st = studio_state_load(j1);
	int x = (int)studio_state_int(st, "$.model.probe.x"), y = (int)studio_state_int(st, "$.model.probe.y");
	studio_assert_color(s0, x, y, rgb_lit, "CubeSat facet before the deliberate flip");
	studio_assert_color(s1, x, y, rgb_back, "CubeSat facet after the deliberate flip");
	char *sus = studio_state_list(st, "$.model.suspects");
	char want[32];
	snprintf(want, sizeof want, "%zu", best);
	g_assert_cmpstr(sus, ==, want); /* exactly the flipped facet is suspect */
	g_free(sus);
	json_node_unref(st);
	st = studio_state_load(j2);
	sus = studio_state_list(st, "$.model.suspects");
	g_assert_cmpstr(sus, ==, "");
	g_assert_cmpint(studio_state_int(st, "$.model.undo"), ==, 2);
	studio_assert_color(s2, x, y, rgb_lit, "CubeSat facet after flip-suspects");
	g_free(sus);
	json_node_unref(st);
	for (char **p = (char *[]){ s0, s1, s2, j1, j2, a0, a1, b1, NULL }; *p; p++)
		g_free(*p);
}

/* Broken files give an error in the window naming the file; the session
 * stays usable (the next open works). */
static void test_broken(gconstpointer data)
{
	const struct studio_ctx *c = data;
	SKIP_IF_NEEDED(c);
	char *j0 = studio_tmp_path(c, "br-0.json"), *j1 = studio_tmp_path(c, "br-1.json"), *s1 = studio_tmp_path(c, "br.png"),
	     *j2 = studio_tmp_path(c, "br-2.json");
	char *b0 = g_strconcat("state=", j0, NULL), *a1 = g_strconcat("screenshot=", s1, NULL),
	     *b1 = g_strconcat("state=", j1, NULL);
	const char *args[] = { "--open", "meshes/generated/nan_vertex.obj", "--action", a1, "--action", b0,
			       "--action", "open-file=meshes/generated/no-such-file.obj",
			       "--action", "open-file=meshes/generated/sat.obj", "--view", "shaded",
			       "--action", b1, "--action", "open-file=meshes/generated/box_open.obj",
			       "--state", j2, NULL };
	char *serr = NULL;
	/* the headless run fails (exit 1) when an action failed, naming the error */
	g_assert_cmpint(studio_run(c, args, NULL, &serr), ==, 1);
	g_assert_nonnull(strstr(serr, "nan_vertex.obj"));
	g_assert_nonnull(strstr(serr, "no-such-file.obj"));
	g_free(serr);
	JsonNode *st = studio_state_load(j0);
	g_assert_true(studio_state_is_null(st, "$.model"));
	g_assert_cmpint(studio_state_int(st, "$.errors"), ==, 1);
	assert_str_has(st, "$.last_error", "nan_vertex.obj");
	json_node_unref(st);
	st = studio_state_load(j1);
	g_assert_cmpint(studio_state_int(st, "$.errors"), ==, 2);
	assert_str_has(st, "$.last_error", "no-such-file.obj");
	g_assert_cmpint(studio_state_int(st, "$.model.facets"), ==, 36); /* sat.obj opened after the errors */
	g_assert_cmpint(studio_state_int(st, "$.model.problem_facets"), ==, 0); /* closed */
	json_node_unref(st);
	/* the open box: its 4 boundary edges (the missing +z face's rim) belong to
	 * one facet each, highlighted as problem facets */
	st = studio_state_load(j2);
	g_assert_cmpint(studio_state_int(st, "$.model.facets"), ==, 10);
	g_assert_cmpint(studio_state_int(st, "$.model.problem_facets"), ==, 4);
	json_node_unref(st);
	g_assert_true(g_file_test(s1, G_FILE_TEST_EXISTS));
	for (char **p = (char *[]){ j0, j1, j2, s1, b0, b1, a1, NULL }; *p; p++)
		g_free(*p);
}

/* A 5-degree SRP table generated in the worker (progress reported), shown as
 * a force map and exported; a second, slow one is cancelled and writes nothing. */
static void test_table(gconstpointer data)
{
	const struct studio_ctx *c = data;
	SKIP_IF_NEEDED(c);
	char *t = studio_tmp_path(c, "sat.utb"), *tc = studio_tmp_path(c, "cancelled.utb"), *png = studio_tmp_path(c, "map.png"),
	     *svg = studio_tmp_path(c, "map.svg"), *j0 = studio_tmp_path(c, "tb-0.json"), *j1 = studio_tmp_path(c, "tb-1.json"),
	     *shot = studio_tmp_path(c, "tb.png");
	char *g0 = g_strdup_printf("generate-table-to=kind=srp,step=5,spacing=0.05,threads=2,out=%s", t);
	char *g1 = g_strdup_printf("generate-table-to=kind=srp,step=1,spacing=0.01,threads=2,out=%s", tc);
	char *b0 = g_strconcat("state=", j0, NULL), *e0 = g_strconcat("export-plot=", png, NULL),
	     *e1 = g_strconcat("export-plot=", svg, NULL);
	const char *args[] = { "--open", "meshes/generated/sat.obj", "--action", g0, "--action", "wait-table",
			       "--action", b0, "--action", "plot=Fx:map", "--action", e0, "--action", e1,
			       "--action", g1, "--action", "frame", "--action", "cancel-table",
			       "--action", "wait-table", "--screenshot", shot, "--state", j1, NULL };
	g_assert_cmpint(studio_run(c, args, NULL, NULL), ==, 0);
	JsonNode *st = studio_state_load(j0);
	assert_str_has(st, "$.table.status", "done");
	g_assert_cmpint(studio_state_int(st, "$.table.progress_updates"), >=, 1);
	g_assert_cmpint(studio_state_int(st, "$.table.n_az"), ==, 72);
	g_assert_cmpint(studio_state_int(st, "$.table.n_el"), ==, 37);
	g_assert_cmpint(studio_state_int(st, "$.table.done"), ==, 72 * 37);
	json_node_unref(st);
	g_assert_true(g_file_test(t, G_FILE_TEST_EXISTS));
	g_assert_true(g_file_test(png, G_FILE_TEST_EXISTS));
	g_assert_true(g_file_test(svg, G_FILE_TEST_EXISTS));
	st = studio_state_load(j1);
	assert_str_has(st, "$.table.status", "cancelled");
	g_assert_cmpint(studio_state_int(st, "$.table.done"), <, studio_state_int(st, "$.table.total"));
	json_node_unref(st);
	g_assert_false(g_file_test(tc, G_FILE_TEST_EXISTS));
	for (char **p = (char *[]){ t, tc, png, svg, j0, j1, shot, g0, g1, b0, e0, e1, NULL }; *p; p++)
		g_free(*p);
}

/* The shadows mode: "shadows=exact" recomputes the view masks with exact
 * lit polygons (state model.shadows; on sat.obj the six lit areas may only
 * move by the sampled mode's error, < 1 %), an unknown mode is an error in
 * the window that keeps the mode, and a table generated with shadows=exact
 * records tablegen.shadows = exact in its provenance. */
static void test_shadows(gconstpointer data)
{
	const struct studio_ctx *c = data;
	SKIP_IF_NEEDED(c);
	char *t = studio_tmp_path(c, "sat-exact.utb"), *j0 = studio_tmp_path(c, "sh-0.json"),
	     *j1 = studio_tmp_path(c, "sh-1.json"), *j2 = studio_tmp_path(c, "sh-2.json"),
	     *shot = studio_tmp_path(c, "sh.png");
	char *g0 = g_strdup_printf("generate-table-to=kind=area,step=30,threads=2,shadows=exact,out=%s", t);
	char *b0 = g_strconcat("state=", j0, NULL), *b1 = g_strconcat("state=", j1, NULL);
	const char *args[] = { "--open", "meshes/generated/sat.obj", "--view", "litfrac:30,20",
			       "--action", b0, "--action", "shadows=exact", "--action", b1,
			       "--action", "shadows=polygons", "--action", g0, "--action", "wait-table",
			       "--screenshot", shot, "--state", j2, NULL };
	char *serr = NULL;
	/* exit 1: the unknown mode failed, naming it */
	g_assert_cmpint(studio_run(c, args, NULL, &serr), ==, 1);
	g_assert_nonnull(strstr(serr, "shadows 'polygons'"));
	g_free(serr);
	JsonNode *s0 = studio_state_load(j0), *s1 = studio_state_load(j1), *s2 = studio_state_load(j2);
	assert_str_has(s0, "$.model.shadows", "sampled");
	assert_str_has(s1, "$.model.shadows", "exact");
	assert_str_has(s2, "$.model.shadows", "exact");
	assert_str_has(s2, "$.last_error", "shadows 'polygons'");
	for (int k = 0; k < 6; k++) {
		char *q = g_strdup_printf("$.model.six[%d].lit_area_m2", k);
		double a0 = studio_state_dbl(s0, q), a1 = studio_state_dbl(s1, q);
		g_test_message("sat.obj %s: sampled %.9f exact %.9f m^2", q, a0, a1);
		g_assert_cmpfloat(fabs(a1 - a0), <=, 0.01 * a1 + 1e-12);
		g_free(q);
	}
	assert_str_has(s2, "$.table.status", "done");
	char *bytes = NULL;
	gsize len = 0;
	g_assert_true(g_file_get_contents(t, &bytes, &len, NULL));
	const char *key = "tablegen.shadows";
	char *at = memmem(bytes, len, key, strlen(key));
	g_assert_nonnull(at);
	g_assert_nonnull(memmem(at, len - (gsize)(at - bytes), "exact", 5));
	g_assert_true(g_file_test(shot, G_FILE_TEST_EXISTS));
	json_node_unref(s0);
	json_node_unref(s1);
	json_node_unref(s2);
	g_free(bytes);
	for (char **p = (char *[]){ t, j0, j1, j2, shot, g0, b0, b1, NULL }; *p; p++)
		g_free(*p);
}

/* The same mesh opened in metres, in millimetres and in centimetres scaled
 * by 2 (the Open dialog's unit and scale, through open-with-units): areas
 * scale by the square of the length factor (1e-6 and 4e-4); a bad unit is an
 * error in the window and keeps the model. */
static void test_open_units(gconstpointer data)
{
	const struct studio_ctx *c = data;
	SKIP_IF_NEEDED(c);
	char *j0 = studio_tmp_path(c, "un-0.json"), *j1 = studio_tmp_path(c, "un-1.json"), *j2 = studio_tmp_path(c, "un-2.json"),
	     *j3 = studio_tmp_path(c, "un-3.json");
	char *b0 = g_strconcat("state=", j0, NULL), *b1 = g_strconcat("state=", j1, NULL),
	     *b2 = g_strconcat("state=", j2, NULL);
	const char *args[] = { "--open", "meshes/generated/sat.obj", "--action", b0,
			       "--action", "open-with-units=meshes/generated/sat.obj|mm|1", "--action", b1,
			       "--action", "open-with-units=meshes/generated/sat.obj|cm|2", "--action", b2,
			       "--action", "open-with-units=meshes/generated/sat.obj|ft|1", "--state", j3, NULL };
	char *serr = NULL;
	/* the headless run fails (exit 1) when an action failed, naming the error */
	g_assert_cmpint(studio_run(c, args, NULL, &serr), ==, 1);
	g_assert_nonnull(strstr(serr, "unit 'ft'"));
	g_free(serr);
	JsonNode *s0 = studio_state_load(j0), *s1 = studio_state_load(j1), *s2 = studio_state_load(j2),
		 *s3 = studio_state_load(j3);
	double a0 = studio_state_dbl(s0, "$.model.area_m2"), a1 = studio_state_dbl(s1, "$.model.area_m2"),
	       a2 = studio_state_dbl(s2, "$.model.area_m2"), a3 = studio_state_dbl(s3, "$.model.area_m2");
	/* the metre area against the mesh library directly; the state prints 9 digits */
	struct umb_mesh *m = NULL;
	struct umb_err err = { 0 };
	char *obj = umb_test_src_path("meshes/generated/sat.obj");
	g_assert_cmpint(umb_mesh_load(obj, NULL, &m, NULL, &err), ==, UMB_OK);
	double ref = 0;
	for (size_t k = 0; k < m->n_facets; k++)
		ref += m->areas[k];
	umb_mesh_free(m);
	g_free(obj);
	g_test_message("area m %.9g, mm %.9g, cm x2 %.9g m^2 (library, m: %.9g)", a0, a1, a2, ref);
	g_assert_cmpfloat(fabs(a0 - ref), <=, 1e-8 * ref);
	g_assert_cmpfloat(fabs(a1 - 1e-6 * ref), <=, 1e-8 * 1e-6 * ref);
	g_assert_cmpfloat(fabs(a2 - 4e-4 * ref), <=, 1e-8 * 4e-4 * ref);
	g_assert_cmpfloat(a3, ==, a2);
	g_assert_cmpint(studio_state_int(s3, "$.errors"), ==, 1);
	assert_str_has(s3, "$.last_error", "unit 'ft'");
	for (JsonNode **p = (JsonNode *[]){ s0, s1, s2, s3, NULL }; *p; p++)
		json_node_unref(*p);
	for (char **p = (char *[]){ j0, j1, j2, j3, b0, b1, b2, NULL }; *p; p++)
		g_free(*p);
}

/* A table over azimuth -90:10:90 and elevation 0:10:60 (the dialog's range
 * entries, through generate-table-to az=/el=): the written file has exactly
 * those axes; an invalid range is refused with the parser's message. */
static void test_table_ranges(gconstpointer data)
{
	const struct studio_ctx *c = data;
	SKIP_IF_NEEDED(c);
	char *t = studio_tmp_path(c, "ranges.utb"), *tb = studio_tmp_path(c, "bad-range.utb"), *j = studio_tmp_path(c, "rg.json");
	char *g0 = g_strdup_printf("generate-table-to=kind=area,az=-90:10:90,el=0:10:60,spacing=0.05,threads=2,out=%s", t);
	char *g1 = g_strdup_printf("generate-table-to=kind=area,el=0:10:100,out=%s", tb);
	const char *args[] = { "--open", "meshes/generated/sat.obj", "--action", g0, "--action", "wait-table",
			       "--action", g1, "--state", j, NULL };
	char *serr = NULL;
	/* the headless run fails (exit 1) when an action failed, naming the error */
	g_assert_cmpint(studio_run(c, args, NULL, &serr), ==, 1);
	g_assert_nonnull(strstr(serr, "0:10:100"));
	g_free(serr);
	JsonNode *st = studio_state_load(j);
	assert_str_has(st, "$.table.status", "done");
	g_assert_cmpint(studio_state_int(st, "$.errors"), ==, 1);
	assert_str_has(st, "$.last_error", "0:10:100");
	json_node_unref(st);
	g_assert_false(g_file_test(tb, G_FILE_TEST_EXISTS));
	struct umb_table *tab = NULL;
	struct umb_err err = { 0 };
	if (umb_table_open(t, 0, &tab, &err))
		g_error("%s", err.msg);
	g_assert_cmpuint(tab->n_az, ==, 19);
	g_assert_cmpuint(tab->n_el, ==, 7);
	/* grid nodes are START + i * STEP in radians: rounding only */
	g_assert_cmpfloat(fabs(tab->az[0] + G_PI / 2), <, 1e-12);
	g_assert_cmpfloat(fabs(tab->az[18] - G_PI / 2), <, 1e-12);
	g_assert_cmpfloat(fabs(tab->el[0]), <, 1e-12);
	g_assert_cmpfloat(fabs(tab->el[6] - G_PI / 3), <, 1e-12);
	umb_table_free(tab);
	for (char **p = (char *[]){ t, tb, j, g0, g1, NULL }; *p; p++)
		g_free(*p);
}

/* The dialog's kind- and mode-specific options through generate-table-to:
 * a drag table over speed_ratio=4:4:12 has that axis, and its slice at 8
 * equals a one-ratio table at speed_ratio=8 value for value (same rays); an
 * srp table with band=ir records tables.band = ir (what umbra sim checks for
 * ir_table) and differs from the solar one; adaptive=0.5 is recorded; an
 * option of another kind or mode is refused naming it, nothing written. */
static void test_table_options(gconstpointer data)
{
	const struct studio_ctx *c = data;
	SKIP_IF_NEEDED(c);
	char *ts = studio_tmp_path(c, "drag-s.utab"), *t8 = studio_tmp_path(c, "drag-8.utab"),
	     *tir = studio_tmp_path(c, "ir.utab"), *tsol = studio_tmp_path(c, "solar.utab"),
	     *tad = studio_tmp_path(c, "adaptive.utab"), *tb = studio_tmp_path(c, "bad.utab"),
	     *j = studio_tmp_path(c, "opt.json");
	char *g[6] = {
		g_strdup_printf("generate-table-to=kind=drag,step=30,spacing=0.05,threads=2,speed_ratio=4:4:12,out=%s", ts),
		g_strdup_printf("generate-table-to=kind=drag,step=30,spacing=0.05,threads=2,speed_ratio=8,out=%s", t8),
		g_strdup_printf("generate-table-to=kind=srp,step=30,spacing=0.05,threads=2,band=ir,out=%s", tir),
		g_strdup_printf("generate-table-to=kind=srp,step=30,spacing=0.05,threads=2,band=solar,out=%s", tsol),
		g_strdup_printf("generate-table-to=kind=srp,step=10,spacing=0.05,threads=2,adaptive=0.5,out=%s", tad),
		g_strdup_printf("generate-table-to=kind=drag,step=30,band=ir,out=%s", tb),
	};
	char *g6 = g_strdup_printf("generate-table-to=kind=area,step=30,shadows=exact,adaptive=0.5,out=%s", tb);
	char *g7 = g_strdup_printf("generate-table-to=kind=srp,step=30,speed_ratio=0:1:3,out=%s", tb);
	const char *args[] = { "--open", "meshes/generated/sat.obj", "--action", g[0], "--action", "wait-table",
			       "--action", g[1], "--action", "wait-table", "--action", g[2], "--action", "wait-table",
			       "--action", g[3], "--action", "wait-table", "--action", g[4], "--action", "wait-table",
			       "--action", g[5], "--action", g6, "--action", g7, "--state", j, NULL };
	char *serr = NULL;
	g_assert_cmpint(studio_run(c, args, NULL, &serr), ==, 1); /* the refused ones */
	g_assert_nonnull(strstr(serr, "band=ir applies to kind=srp"));
	g_assert_nonnull(strstr(serr, "adaptive applies to shadows=sampled"));
	g_assert_nonnull(strstr(serr, "speed ratio"));
	g_free(serr);
	JsonNode *st = studio_state_load(j);
	g_assert_cmpint(studio_state_int(st, "$.errors"), ==, 3);
	assert_str_has(st, "$.table.status", "done");
	json_node_unref(st);
	g_assert_false(g_file_test(tb, G_FILE_TEST_EXISTS));
	struct umb_table *a = NULL, *b = NULL;
	struct umb_err err = { 0 };
	if (umb_table_open(ts, 0, &a, &err) || umb_table_open(t8, 0, &b, &err))
		g_error("%s", err.msg);
	g_assert_cmpuint(a->n_x, ==, 1);
	g_assert_cmpstr(a->x[0].name, ==, "speed_ratio");
	g_assert_cmpuint(a->x[0].n, ==, 3);
	g_assert_cmpfloat(a->x[0].nodes[1], ==, 8.0);
	g_assert_cmpuint(b->n_x, ==, 0);
	size_t nd = umb_table_n_dirs(a);
	double worst = 0, peak = 0;
	for (size_t d = 0; d < nd; d++)
		for (size_t i = 0; i < a->n_channels; i++) {
			double va = umb_table_values_x_const(a, 1, d)[i], vb = umb_table_values_const(b, d)[i];
			worst = fmax(worst, fabs(va - vb));
			peak = fmax(peak, fabs(vb));
		}
	g_test_message("speed-ratio slice 8 vs one-ratio table: max |diff| %.3g of peak %.3g", worst, peak);
	g_assert_cmpfloat(peak, >, 0);
	g_assert_cmpfloat(worst, ==, 0);
	umb_table_free(a);
	umb_table_free(b);
	a = b = NULL;
	if (umb_table_open(tir, 0, &a, &err) || umb_table_open(tsol, 0, &b, &err))
		g_error("%s", err.msg);
	g_assert_cmpstr(umb_table_get_prov(a, "tables.band"), ==, "ir");
	g_assert_null(umb_table_get_prov(b, "tables.band"));
	double diff = 0;
	for (size_t d = 0; d < umb_table_n_dirs(a); d++)
		for (size_t i = 0; i < a->n_channels; i++)
			diff = fmax(diff, fabs(umb_table_values_const(a, d)[i] - umb_table_values_const(b, d)[i]));
	g_test_message("infrared vs solar srp table: max |diff| %.3g", diff);
	g_assert_cmpfloat(diff, >, 0);
	umb_table_free(a);
	umb_table_free(b);
	a = NULL;
	if (umb_table_open(tad, 0, &a, &err))
		g_error("%s", err.msg);
	g_assert_cmpstr(umb_table_get_prov(a, "tablegen.adaptive_tol"), ==, "0.5");
	umb_table_free(a);
	for (int i = 0; i < 6; i++)
		g_free(g[i]);
	for (char **p = (char *[]){ ts, t8, tir, tsol, tad, tb, j, g6, g7, NULL }; *p; p++)
		g_free(*p);
}

static char *file_sha_hex(const char *path)
{
	uint8_t d[32];
	struct umb_err err = { 0 };
	char *hx = g_malloc(65);
	if (umb_sha256_file(path, d, &err))
		g_error("%s", err.msg);
	umb_sha256_hex(d, hx);
	return hx;
}

/* A table the Studio makes records the files it can be checked against, as
 * umbra tables does: after a save the saved mesh's and materials file's
 * names, SHA-256 and text (before, it kept the opened file's hash, so
 * umbra table check refused the saved mesh it was made from, and it left
 * out the materials hash: the check refused the materials file); an
 * edited, unsaved mesh is named as such and has no hash; a mesh opened in
 * mm records mesh.factor.  The saved materials file keeps every key
 * (drag_specular and drag_diffuse of the HPS drag form were dropped). */
static void test_table_provenance(gconstpointer data)
{
	const struct studio_ctx *c = data;
	SKIP_IF_NEEDED(c);
	char *mi = studio_tmp_path(c, "pv-in.materials.ini"), *out = studio_tmp_path(c, "pv-out.obj"),
	     *mo = studio_tmp_path(c, "pv-out.materials.ini"), *t1 = studio_tmp_path(c, "pv-1.utab"),
	     *t2 = studio_tmp_path(c, "pv-2.utab"), *t3 = studio_tmp_path(c, "pv-3.utab");
	const char *ini = "[default]\naccommodation = 0.9\n\n[bus_mli]\nspecular = 0.2\ndiffuse = 0.3\n"
			  "drag_model = hps\ndrag_specular = 0.3\ndrag_diffuse = 0.5\n";
	g_assert_true(g_file_set_contents(mi, ini, -1, NULL));
	char *sv = g_strconcat("save-to=", out, NULL);
	char *g1 = g_strdup_printf("generate-table-to=kind=drag,step=30,out=%s", t1);
	char *g2 = g_strdup_printf("generate-table-to=kind=drag,step=30,out=%s", t2);
	char *ou = g_strdup_printf("open-with-units=%s|mm|2", out);
	char *g3 = g_strdup_printf("generate-table-to=kind=area,step=30,out=%s", t3);
	char *j2 = studio_tmp_path(c, "pv-2.json"), *b2 = g_strconcat("state=", j2, NULL);
	const char *args[] = { "--open", "meshes/generated/sat.obj", "--materials", mi, "--action", "flip=0,1",
			       "--action", sv, "--action", g1, "--action", "wait-table", "--action", "flip=2",
			       "--action", g2, "--action", "wait-table", "--action", b2, "--action", ou,
			       "--action", g3, "--action", "wait-table", NULL };
	g_assert_cmpint(studio_run(c, args, NULL, NULL), ==, 0);
	JsonNode *st = studio_state_load(j2);
	assert_str_has(st, "$.table.message", "edits not saved");
	json_node_unref(st);
	struct umb_table *a = NULL;
	struct umb_err err = { 0 };
	char *sha_mesh = file_sha_hex(out), *sha_mats = file_sha_hex(mo), *text = studio_read_text(mo);
	if (umb_table_open(t1, 0, &a, &err))
		g_error("%s", err.msg);
	g_assert_cmpstr(umb_table_get_prov(a, "mesh.file"), ==, "pv-out.obj");
	g_assert_cmpstr(umb_table_get_prov(a, "mesh.sha256"), ==, sha_mesh);
	g_assert_cmpstr(umb_table_get_prov(a, "materials.file"), ==, "pv-out.materials.ini");
	g_assert_cmpstr(umb_table_get_prov(a, "materials.sha256"), ==, sha_mats);
	g_assert_cmpstr(umb_table_get_prov(a, "materials.text"), ==, text);
	g_assert_null(umb_table_get_prov(a, "mesh.factor"));
	umb_table_free(a);
	a = NULL;
	if (umb_table_open(t2, 0, &a, &err))
		g_error("%s", err.msg);
	g_assert_nonnull(strstr(umb_table_get_prov(a, "mesh.file"), "not saved"));
	g_assert_null(umb_table_get_prov(a, "mesh.sha256"));
	umb_table_free(a);
	a = NULL;
	if (umb_table_open(t3, 0, &a, &err))
		g_error("%s", err.msg);
	double f = 0;
	g_assert_cmpint(umb_test_sscanf_c(umb_table_get_prov(a, "mesh.factor"), "%lf", &f), ==, 1);
	g_assert_cmpfloat(f, ==, 0.002); /* 1 mm x 2 */
	g_assert_cmpstr(umb_table_get_prov(a, "mesh.sha256"), ==, sha_mesh);
	umb_table_free(a);
	/* the saved materials file resolves bus_mli to what the input did */
	struct umb_materials *m0 = NULL, *m1 = NULL;
	if (umb_materials_load(mi, &m0, &err) || umb_materials_load(mo, &m1, &err))
		g_error("%s", err.msg);
	long i0 = umb_materials_find(m0, "bus_mli"), i1 = umb_materials_find(m1, "bus_mli");
	g_assert_cmpint(i0, >=, 0);
	g_assert_cmpint(i1, >=, 0);
	const struct umb_surface *p0 = &m0->props[i0], *p1 = &m1->props[i1];
	g_assert_cmpint(p1->drag_model, ==, UMB_DRAG_HPS);
	g_assert_cmpfloat(p1->drag_specular, ==, p0->drag_specular);
	g_assert_cmpfloat(p1->drag_diffuse, ==, p0->drag_diffuse);
	g_assert_cmpfloat(p1->drag_diffuse, ==, 0.5);
	g_assert_cmpfloat(p1->accommodation, ==, p0->accommodation);
	g_assert_cmpfloat(p1->specular, ==, p0->specular);
	g_assert_cmpfloat(p1->wall_temperature_K, ==, p0->wall_temperature_K);
	/* written as a person would (0.2, 300), not 0.20000000000000001, 3e+02 */
	g_assert_nonnull(strstr(text, "\nspecular = 0.2\n"));
	g_assert_nonnull(strstr(text, "\nwall_temperature_K = 300\n"));
	umb_materials_free(m0);
	umb_materials_free(m1);
	for (char **p = (char *[]){ mi, out, mo, t1, t2, t3, sv, g1, g2, ou, g3, j2, b2, sha_mesh, sha_mats, text, NULL }; *p; p++)
		g_free(*p);
}

/* Assign a new material to two facets, save mesh + materials, reload the
 * saved mesh: the facets carry it, the materials file has its group; undo
 * restores the old material. */
static void test_material_save(gconstpointer data)
{
	const struct studio_ctx *c = data;
	SKIP_IF_NEEDED(c);
	char *out = studio_tmp_path(c, "sat-fixed.obj"), *mats = studio_tmp_path(c, "sat-fixed.materials.ini"),
	     *j0 = studio_tmp_path(c, "ms-0.json");
	char *sv = g_strconcat("save-to=", out, NULL), *b0 = g_strconcat("state=", j0, NULL);
	const char *args[] = { "--open", "meshes/generated/sat.obj", "--view", "materials",
			       "--action", "select=0,1", "--action", "assign-material=gold_foil",
			       "--action", sv, "--action", b0, "--action", "undo", NULL };
	g_assert_cmpint(studio_run(c, args, NULL, NULL), ==, 0);
	JsonNode *st = studio_state_load(j0);
	g_assert_cmpint(studio_state_int(st, "$.model.undo"), ==, 1);
	g_assert_cmpint(studio_state_int(st, "$.model.dirty"), ==, 0); /* saved */
	JsonNode *mn = studio_state_get(st, "$.model.materials");
	char *mj = json_to_string(mn, FALSE);
	g_assert_nonnull(strstr(mj, "\"gold_foil\""));
	g_free(mj);
	json_node_unref(mn);
	json_node_unref(st);
	struct umb_mesh *m = NULL;
	struct umb_err err = { 0 };
	g_assert_cmpint(umb_mesh_load(out, NULL, &m, NULL, &err), ==, UMB_OK);
	g_assert_cmpuint(m->n_facets, ==, 36);
	g_assert_cmpstr(m->material_names[m->facet_material[0]], ==, "gold_foil");
	g_assert_cmpstr(m->material_names[m->facet_material[1]], ==, "gold_foil");
	g_assert_cmpstr(m->material_names[m->facet_material[2]], ==, "bus_mli");
	umb_mesh_free(m);
	char *ini = studio_read_text(mats);
	g_assert_nonnull(strstr(ini, "[gold_foil]"));
	g_assert_nonnull(strstr(ini, "[bus_mli]"));
	g_free(ini);
	for (char **p = (char *[]){ out, mats, j0, sv, b0, NULL }; *p; p++)
		g_free(*p);
}

/* Closing the window (the window manager's button, Ctrl+W: win.close) with
 * edits not saved, or while a table is generated, asks first: Cancel keeps
 * the window, the edits and the job; Discard closes.  Before, the window
 * closed at once and the edits (or an hour of table job) were lost.  An
 * unedited window closes without a question.  The scripted answer=
 * replaces the click on the dialog's button. */
static void test_close_asks(gconstpointer data)
{
	const struct studio_ctx *c = data;
	SKIP_IF_NEEDED(c);
	char *j0 = studio_tmp_path(c, "close-0.json"), *j1 = studio_tmp_path(c, "close-1.json"),
	     *j2 = studio_tmp_path(c, "close-2.json"), *j3 = studio_tmp_path(c, "close-3.json"),
	     *tab = studio_tmp_path(c, "close.utab");
	char *b0 = g_strconcat("state=", j0, NULL), *b1 = g_strconcat("state=", j1, NULL),
	     *b2 = g_strconcat("state=", j2, NULL), *b3 = g_strconcat("state=", j3, NULL),
	     *gen = g_strconcat("generate-table-to=kind=srp,step=1,out=", tab, NULL);
	const char *edited[] = { "--open", "meshes/generated/sat_flipped.obj", "--action", "flip=2",
				 "--action", "answer=cancel", "--action", "close", "--action", b0,
				 "--action", "answer=discard", "--action", "close", "--action", b1, NULL };
	g_assert_cmpint(studio_run(c, edited, NULL, NULL), ==, 0);
	JsonNode *st = studio_state_load(j0);
	g_assert_cmpint(studio_state_int(st, "$.questions"), ==, 1);
	char *q = studio_state_str(st, "$.last_question");
	g_assert_nonnull(strstr(q, "sat_flipped.obj has edits that are not saved"));
	g_assert_nonnull(strstr(q, "closing the window"));
	g_free(q);
	g_assert_cmpint(studio_state_int(st, "$.model.dirty"), ==, 1); /* still open, edits kept */
	json_node_unref(st);
	g_assert_false(g_file_test(j1, G_FILE_TEST_EXISTS)); /* discarded: closed before that step */

	const char *clean[] = { "--open", "meshes/generated/sat.obj", "--action", "close", "--action", b2, NULL };
	g_assert_cmpint(studio_run(c, clean, NULL, NULL), ==, 0);
	g_assert_false(g_file_test(j2, G_FILE_TEST_EXISTS)); /* closed without asking */

	const char *job[] = { "--open", "meshes/generated/sat.obj", "--action", gen, "--action", "answer=cancel",
			      "--action", "close", "--action", b3, "--action", "cancel-table", "--action", "wait-table", NULL };
	g_assert_cmpint(studio_run(c, job, NULL, NULL), ==, 0);
	st = studio_state_load(j3);
	g_assert_cmpint(studio_state_int(st, "$.questions"), ==, 1);
	q = studio_state_str(st, "$.last_question");
	g_assert_nonnull(strstr(q, "A table is being generated"));
	g_free(q);
	char *status = studio_state_str(st, "$.table.status");
	g_assert_cmpstr(status, ==, "running"); /* Cancel kept the job */
	g_free(status);
	json_node_unref(st);
	for (char **p = (char *[]){ j0, j1, j2, j3, tab, b0, b1, b2, b3, gen, NULL }; *p; p++)
		g_free(*p);
}

/* A context below GL 3.3 (Mesa told to report 2.1): the drawing module's
 * error is shown in the viewport (gtk_gl_area_set_error) and the info bar,
 * and the rest of the window still works (the model opens, the check runs). */
static void test_gl_error(gconstpointer data)
{
	const struct studio_ctx *c = data;
	SKIP_IF_NEEDED(c);
	char *j = studio_tmp_path(c, "gl.json");
	const char *args[] = { "--open", "meshes/generated/sat_flipped.obj", "--view", "six",
			       "--action", "check", "--state", j, NULL };
	char *serr = NULL;
	/* the headless run fails (exit 1) when an action failed, naming the error */
	g_assert_cmpint(studio_run(c, args, "MESA_GL_VERSION_OVERRIDE=2.1", &serr), ==, 1);
	g_assert_nonnull(strstr(serr, "need 3.3"));
	g_free(serr);
	JsonNode *st = studio_state_load(j);
	assert_str_has(st, "$.gl_error", "GL: version 2.1");
	assert_str_has(st, "$.gl_error", "need 3.3");
	char *sus = studio_state_list(st, "$.model.suspects");
	g_assert_cmpstr(sus, ==, "2, 3");
	g_free(sus);
	json_node_unref(st);
	g_free(j);
}

/* Box selection over the view seen from +X (the six-direction panels share
 * one oblique camera, so the shaded view along +x is used) selects exactly
 * the facets seen from +X: the +x faces of the bus (2, 3) and of the two
 * arrays (14, 15 and 26, 27), not the hidden -x faces; flipping the
 * selection makes those three faces inward, as the check then reports. */
static void test_box_select(gconstpointer data)
{
	const struct studio_ctx *c = data;
	SKIP_IF_NEEDED(c);
	char *j0 = studio_tmp_path(c, "bx-0.json"), *j1 = studio_tmp_path(c, "bx-1.json");
	char *b0 = g_strconcat("state=", j0, NULL);
	const char *args[] = { "--open", "meshes/generated/sat.obj", "--view", "shaded",
			       "--action", "view-axis=+x", "--action", "select-box=10,40,2000,2000",
			       "--action", b0,
			       "--action", "flip-selected", "--action", "check", "--state", j1, NULL };
	g_assert_cmpint(studio_run(c, args, NULL, NULL), ==, 0);
	JsonNode *st = studio_state_load(j0);
	char *sel = studio_state_list(st, "$.model.selection");
	g_assert_cmpstr(sel, ==, "2, 3, 14, 15, 26, 27");
	g_free(sel);
	json_node_unref(st);
	st = studio_state_load(j1);
	char *sus = studio_state_list(st, "$.model.suspects");
	g_assert_cmpstr(sus, ==, "2, 3, 14, 15, 26, 27");
	g_free(sus);
	json_node_unref(st);
	for (char **p = (char *[]){ j0, j1, b0, NULL }; *p; p++)
		g_free(*p);
}

/* Albedo view: the CERES 5 x 5 deg grid loads (36 x 72 cells); the
 * animation's ground track of a circular orbit of inclination 98 deg never
 * goes beyond latitude 180 - 98 = 82 deg and reaches it within one orbit
 * (sampled every 60 s: within 1 deg); the visible-cap mean lies within the
 * grid's range; a malformed grid is an error naming file, line and column. */
static void test_albedo(gconstpointer data)
{
	const struct studio_ctx *c = data;
	SKIP_IF_NEEDED(c);
	char *bad = studio_tmp_path(c, "bad-albedo.csv"), *j = studio_tmp_path(c, "al.json");
	g_assert_true(g_file_set_contents(bad, "0.1,0.2\n0.3,zz\n", -1, NULL));
	char *ob = g_strconcat("albedo-open=", bad, NULL);
	GString *args_s = g_string_new(NULL);
	GPtrArray *args = g_ptr_array_new_with_free_func(g_free);
	g_ptr_array_add(args, g_strdup("--action"));
	g_ptr_array_add(args, g_strdup("albedo-open=data/albedo/Earth_ALB_2018_CERES_All_5x5.csv"));
	/* one orbit at 700 km is ~5930 s: 100 steps of 60 s, one state each 5 steps */
	char *states[20];
	for (int i = 0; i < 20; i++) {
		char name[32];
		snprintf(name, sizeof name, "al-%02d.json", i);
		states[i] = studio_tmp_path(c, name);
		g_ptr_array_add(args, g_strdup("--action"));
		g_ptr_array_add(args, g_strdup("albedo-step=5"));
		g_ptr_array_add(args, g_strdup("--action"));
		g_ptr_array_add(args, g_strconcat("state=", states[i], NULL));
	}
	g_ptr_array_add(args, g_strdup("--action"));
	g_ptr_array_add(args, g_strdup(ob));
	g_ptr_array_add(args, g_strdup("--state"));
	g_ptr_array_add(args, g_strdup(j));
	g_ptr_array_add(args, NULL);
	char *serr = NULL;
	/* the headless run fails (exit 1) when an action failed, naming the error */
	g_assert_cmpint(studio_run(c, (const char *const *)args->pdata, NULL, &serr), ==, 1);
	g_assert_nonnull(strstr(serr, "bad-albedo.csv:2: column 2"));
	g_free(serr);
	double max_lat = 0;
	for (int i = 0; i < 20; i++) {
		JsonNode *st = studio_state_load(states[i]);
		double lat = studio_state_dbl(st, "$.albedo.lat_deg");
		g_assert_cmpfloat(fabs(lat), <=, 82.0 + 1e-6);
		max_lat = fmax(max_lat, fabs(lat));
		double cm = studio_state_dbl(st, "$.albedo.cap_mean");
		g_assert_cmpfloat(cm, >, 0.0);
		g_assert_cmpfloat(cm, <, 1.0);
		if (i == 0) {
			g_assert_cmpint(studio_state_int(st, "$.albedo.rows"), ==, 36);
			g_assert_cmpint(studio_state_int(st, "$.albedo.cols"), ==, 72);
		}
		json_node_unref(st);
		g_free(states[i]);
	}
	g_assert_cmpfloat(max_lat, >=, 81.0);
	JsonNode *st = studio_state_load(j);
	assert_str_has(st, "$.last_error", "bad-albedo.csv:2: column 2");
	g_assert_cmpint(studio_state_int(st, "$.albedo.rows"), ==, 36); /* the good grid stays */
	json_node_unref(st);
	g_ptr_array_free(args, TRUE);
	g_string_free(args_s, TRUE);
	g_free(ob);
	g_free(bad);
	g_free(j);
}

/* A narrow window (960 x 600: half of a 1920-pixel screen)
 * keeps every control in sight: the toolbars of the 3D view, the force map
 * and the albedo tab wrap onto a second row, and the window's minimum width
 * fits.  Before, the notebook was clipped under the side panel's pane
 * below about 1,290 px: Iso, Fit, the elevation slider, the scale bar and
 * Export PNG/SVG were out of the window at 1,024 px. */
static void test_narrow_window(gconstpointer data)
{
	const struct studio_ctx *c = data;
	SKIP_IF_NEEDED(c);
	char *j0 = studio_tmp_path(c, "narrow-0.json"), *j1 = studio_tmp_path(c, "narrow-1.json");
	char *b0 = g_strconcat("state=", j0, NULL), *b1 = g_strconcat("state=", j1, NULL);
	const char *args[] = { "--open", "meshes/nasa42/HST.obj", "--size", "960x600", "--action", "frame",
			       "--action", b0, "--action", "open-table-file=tables/kepler-srp-10deg.utab",
			       "--action", "frame", "--action", b1, NULL };
	g_assert_cmpint(studio_run(c, args, NULL, NULL), ==, 0);
	JsonNode *st = studio_state_load(j0);
	gint64 W = studio_state_int(st, "$.controls.window_width");
	g_test_message("window %" G_GINT64_FORMAT " px wide, minimum %" G_GINT64_FORMAT " x %" G_GINT64_FORMAT, W,
		       studio_state_int(st, "$.controls.min_width"), studio_state_int(st, "$.controls.min_height"));
	g_assert_cmpint(studio_state_int(st, "$.controls.min_width"), <=, 960);
	g_assert_cmpint(W, <=, 960 + 64); /* the size asked for (plus client-side shadow) */
	g_assert_cmpint(studio_state_int(st, "$.controls.el_scale.shown"), ==, 1);
	g_assert_cmpint(studio_state_int(st, "$.controls.el_scale.x") + studio_state_int(st, "$.controls.el_scale.width"),
			<=, W);
	g_assert_cmpint(studio_state_int(st, "$.view.x") + studio_state_int(st, "$.view.width"), <=, W);
	g_assert_cmpint(studio_state_int(st, "$.scale_bar.right_x") + studio_state_int(st, "$.view.x"), <=, W);
	json_node_unref(st);
	st = studio_state_load(j1); /* the force-map tab */
	g_assert_cmpint(studio_state_int(st, "$.controls.export_button.shown"), ==, 1);
	g_assert_cmpint(studio_state_int(st, "$.controls.export_button.x") +
			studio_state_int(st, "$.controls.export_button.width"), <=, W);
	json_node_unref(st);
	for (char **p = (char *[]){ j0, j1, b0, b1, NULL }; *p; p++)
		g_free(*p);
}

/* At the default 1280 x 800 the side panel's commands stay in the window
 * when the reports are long: 30 facets of the CubeSat flipped on purpose
 * give a check report of 30 suspects (and Kepler's validation report is
 * long too); the last command row (Assign) must lie inside the window. */
static void test_side_panel_size(gconstpointer data)
{
	const struct studio_ctx *c = data;
	SKIP_IF_NEEDED(c);
	char *j = studio_tmp_path(c, "side.json"), *shot = studio_tmp_path(c, "side.png");
	GString *flip = g_string_new("flip=");
	for (int k = 0; k < 30; k++)
		g_string_append_printf(flip, "%s%d", k ? "," : "", 4 * k);
	const char *args[] = { "--open", "meshes/nasa42/Cubesat_1U.obj", "--size", "1280x800", "--action", flip->str,
			       "--action", "check", "--screenshot", shot, "--state", j, NULL };
	g_assert_cmpint(studio_run(c, args, NULL, NULL), ==, 0);
	JsonNode *st = studio_state_load(j);
	JsonNode *sus = studio_state_get(st, "$.model.suspects");
	g_assert_cmpint(json_array_get_length(json_node_get_array(sus)), >=, 20);
	json_node_unref(sus);
	gint64 H = studio_state_int(st, "$.controls.window_height"), W = studio_state_int(st, "$.controls.window_width");
	gint64 y = studio_state_int(st, "$.controls.assign_button.y"), h = studio_state_int(st, "$.controls.assign_button.height");
	gint64 x = studio_state_int(st, "$.controls.assign_button.x"), bw = studio_state_int(st, "$.controls.assign_button.width");
	g_test_message("window %" G_GINT64_FORMAT " x %" G_GINT64_FORMAT ", Assign at y %" G_GINT64_FORMAT "..%" G_GINT64_FORMAT,
		       W, H, y, y + h);
	g_assert_cmpint(W, <=, 1280 + 64); /* the window is the size asked for (plus client-side shadow) */
	g_assert_cmpint(H, <=, 800 + 64);
	g_assert_cmpint(y, >=, 0);
	g_assert_cmpint(x, >=, 0);
	g_assert_cmpint(h, >, 10);
	g_assert_cmpint(y + h, <=, H);
	g_assert_cmpint(x + bw, <=, W);
	json_node_unref(st);
	g_string_free(flip, TRUE);
	g_free(j);
	g_free(shot);
}

/* Pixel (x, y) of png is not white (the map's background). */
static void assert_not_white(const char *png, int x, int y, const char *what)
{
	uint8_t rgb[3];
	studio_pixel(png, x, y, rgb);
	if (rgb[0] > 245 && rgb[1] > 245 && rgb[2] > 245)
		g_error("%s: pixel (%d, %d) of %s is white", what, x, y, png);
}

/* The force map of a 10-degree full-sphere table (azimuth nodes -180:10:170,
 * elevation -90:10:90) covers azimuth -180 .. 180 and elevation -90 .. 90:
 * the strip 175 .. 180 is the -180 node's cell across the seam (the same
 * colour as at -177.5, and Fx is far from 0 there: not white), and the pole
 * rows are filled (Fz at the poles is the +-z faces' area, not 0). */
static void test_map_seam(gconstpointer data)
{
	const struct studio_ctx *c = data;
	SKIP_IF_NEEDED(c);
	char *t = studio_tmp_path(c, "t10.utb"), *px = studio_tmp_path(c, "fx.png"), *pz = studio_tmp_path(c, "fz.png"),
	     *j = studio_tmp_path(c, "seam.json");
	char *g = g_strdup_printf("generate-table-to=kind=srp,step=10,spacing=0.05,threads=2,out=%s", t);
	char *ex = g_strconcat("export-plot=", px, NULL), *ez = g_strconcat("export-plot=", pz, NULL),
	     *b = g_strconcat("state=", j, NULL);
	const char *args[] = { "--open", "meshes/generated/sat.obj", "--action", g, "--action", "wait-table",
			       "--action", "plot=Fx:map", "--action", ex, "--action", b,
			       "--action", "plot=Fz:map", "--action", ez, NULL };
	g_assert_cmpint(studio_run(c, args, NULL, NULL), ==, 0);
	JsonNode *st = studio_state_load(j);
	double x0 = studio_state_dbl(st, "$.table.export_frame.x0"), y0 = studio_state_dbl(st, "$.table.export_frame.y0");
	double w = studio_state_dbl(st, "$.table.export_frame.w"), h = studio_state_dbl(st, "$.table.export_frame.h");
	g_assert_cmpfloat(studio_state_dbl(st, "$.table.export_frame.xa"), ==, -180);
	g_assert_cmpfloat(studio_state_dbl(st, "$.table.export_frame.xb"), ==, 180);
	g_assert_cmpfloat(studio_state_dbl(st, "$.table.export_frame.ya"), ==, -90);
	g_assert_cmpfloat(studio_state_dbl(st, "$.table.export_frame.yb"), ==, 90);
#define PX(az) ((int)lround(x0 + ((az) + 180) / 360 * w))
#define PY(el) ((int)lround(y0 + h - ((el) + 90) / 180 * h))
	for (double el = -60; el <= 60; el += 40) {
		uint8_t west[3];
		studio_pixel(px, PX(-177.5), PY(el), west);
		studio_assert_color(px, PX(177.5), PY(el), west, "Fx east of 175 deg (the -180 node across the seam)");
		assert_not_white(px, PX(177.5), PY(el), "Fx at azimuth 177.5 deg");
	}
	for (double az = -150; az <= 150; az += 100) {
		assert_not_white(pz, PX(az), PY(88), "Fz next to the north pole");
		assert_not_white(pz, PX(az), PY(-88), "Fz next to the south pole");
	}
#undef PX
#undef PY
	json_node_unref(st);
	for (char **p = (char *[]){ t, px, pz, j, g, ex, ez, b, NULL }; *p; p++)
		g_free(*p);
}

/* "Save view as image" writes the 3D view alone (the GL view's size) with
 * its HUD; the scale bar in it is as long as the state says, and that
 * length is length_m at the camera's scale (orthographic: 2 R / (zoom x
 * shorter side) metres per pixel; 1e-9: the same double arithmetic).  A
 * save into a missing folder fails the headless run (exit 1) naming the
 * path, and writes nothing. */
static void test_save_view(gconstpointer data)
{
	const struct studio_ctx *c = data;
	SKIP_IF_NEEDED(c);
	char *v = studio_tmp_path(c, "view.png"), *j0 = studio_tmp_path(c, "sv-0.json"), *j1 = studio_tmp_path(c, "sv-1.json");
	char *bad = studio_tmp_path(c, "no-such-folder/sat.obj");
	char *a0 = g_strconcat("save-view-to=", v, NULL), *b0 = g_strconcat("state=", j0, NULL);
	char *a1 = g_strconcat("save-to=", bad, NULL);
	const char *args[] = { "--open", "meshes/generated/sat.obj", "--view", "shaded", "--action", "frame",
			       "--action", a0, "--action", b0, "--action", a1, "--state", j1, NULL };
	char *serr = NULL;
	g_assert_cmpint(studio_run(c, args, NULL, &serr), ==, 1);
	g_assert_nonnull(strstr(serr, bad));
	g_free(serr);
	g_assert_false(g_file_test(bad, G_FILE_TEST_EXISTS));
	JsonNode *st = studio_state_load(j0);
	g_assert_cmpint(studio_state_int(st, "$.errors"), ==, 0);
	double W = (double)studio_state_int(st, "$.view.width"), H = (double)studio_state_int(st, "$.view.height");
	double len_m = studio_state_dbl(st, "$.scale_bar.length_m"), len_px = studio_state_dbl(st, "$.scale_bar.length_px");
	double mpp = 2 * studio_state_dbl(st, "$.camera.radius_m") / (studio_state_dbl(st, "$.camera.zoom") * fmin(W, H));
	umb_assert_rel(len_px, len_m / mpp, 1e-9, "scale bar length (px)");
	double mant = len_m / pow(10, floor(log10(len_m) + 1e-9));
	g_assert_true(fabs(mant - 1) < 1e-9 || fabs(mant - 2) < 1e-9 || fabs(mant - 5) < 1e-9);
	g_assert_cmpfloat(len_px, <=, 0.2 * W + 1e-9);
	g_assert_cmpfloat(len_px, >, 0.2 * W / 5 - 1e-9); /* the 1-2-5 step below a fifth of the width */
	GError *ge = NULL;
	GdkPixbuf *pb = gdk_pixbuf_new_from_file(v, &ge);
	g_assert_no_error(ge);
	g_assert_cmpint(gdk_pixbuf_get_width(pb), ==, (int)W);
	g_assert_cmpint(gdk_pixbuf_get_height(pb), ==, (int)H);
	/* the dark run along the bar's row through its middle is the bar (±2 px: line caps, rounding) */
	int y = (int)studio_state_int(st, "$.scale_bar.y"), xr = (int)studio_state_int(st, "$.scale_bar.right_x");
	int xm = (int)lround(xr - len_px / 2), n = gdk_pixbuf_get_n_channels(pb), rs = gdk_pixbuf_get_rowstride(pb);
	const guchar *row = gdk_pixbuf_get_pixels(pb) + y * rs;
#define DARK(x) (row[(x) * n] < 80 && row[(x) * n + 1] < 80 && row[(x) * n + 2] < 80)
	g_assert_true(DARK(xm));
	int x0 = xm, x1 = xm;
	while (x0 > 0 && DARK(x0 - 1))
		x0--;
	while (x1 < (int)W - 1 && DARK(x1 + 1))
		x1++;
#undef DARK
	g_test_message("scale bar %g m: %d px drawn, %.2f px expected", len_m, x1 - x0 + 1, len_px);
	g_assert_cmpfloat(fabs((x1 - x0 + 1) - len_px), <=, 2);
	g_object_unref(pb);
	json_node_unref(st);
	st = studio_state_load(j1);
	g_assert_cmpint(studio_state_int(st, "$.errors"), ==, 1);
	assert_str_has(st, "$.last_error", "no-such-folder");
	json_node_unref(st);
	for (char **p = (char *[]){ v, j0, j1, bad, a0, b0, a1, NULL }; *p; p++)
		g_free(*p);
}

/* `umbra-studio --help` names every action of the window (the list the
 * window itself reports in its state), says the units and the exit status,
 * and gives an example. */
static void test_help(gconstpointer data)
{
	const struct studio_ctx *c = data;
	SKIP_IF_NEEDED(c);
	char *j = studio_tmp_path(c, "help.json");
	const char *args[] = { "--state", j, NULL };
	g_assert_cmpint(studio_run(c, args, NULL, NULL), ==, 0);
	const char *exe = g_getenv("UMBRA_STUDIO_EXE");
	char *argv[] = { (char *)(exe ? exe : "umbra-studio"), "--help", NULL };
	char *out = NULL;
	int status = -1;
	GError *ge = NULL;
	if (!g_spawn_sync(NULL, argv, NULL, G_SPAWN_SEARCH_PATH, NULL, NULL, &out, NULL, &status, &ge))
		g_error("%s", ge->message);
	g_assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 0);
	JsonNode *st = studio_state_load(j);
	JsonNode *an = studio_state_get(st, "$.actions");
	JsonArray *a = json_node_get_array(an);
	g_assert_cmpuint(json_array_get_length(a), >=, 30);
	for (guint i = 0; i < json_array_get_length(a); i++) {
		const char *name = json_array_get_string_element(a, i);
		char *l1 = g_strdup_printf("\n  %s ", name), *l2 = g_strdup_printf("\n  %s=", name),
		     *l3 = g_strdup_printf("\n  %s\n", name);
		if (!strstr(out, l1) && !strstr(out, l2) && !strstr(out, l3))
			g_error("--help does not list action '%s':\n%s", name, out);
		g_free(l1);
		g_free(l2);
		g_free(l3);
	}
	for (const char **p = (const char *[]){ "metres", "degrees", "Exit status", "Example", "save-view-to=", NULL }; *p; p++)
		if (!strstr(out, *p))
			g_error("--help lacks '%s'", *p);
	json_node_unref(an);
	json_node_unref(st);
	g_free(out);
	g_free(j);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	struct studio_ctx c;
	studio_ctx_init(&c);
	g_test_add_data_func("/studio/figure4-check-flip-undo-redo", &c, test_figure4);
	g_test_add_data_func("/studio/cubesat-flip-check-fix", &c, test_cubesat);
	g_test_add_data_func("/studio/broken-file-error-in-window", &c, test_broken);
	g_test_add_data_func("/studio/shadows-mode", &c, test_shadows);
	g_test_add_data_func("/studio/table-progress-cancel-force-map", &c, test_table);
	g_test_add_data_func("/studio/open-with-units", &c, test_open_units);
	g_test_add_data_func("/studio/table-az-el-ranges", &c, test_table_ranges);
	g_test_add_data_func("/studio/table-band-speed-ratio-adaptive", &c, test_table_options);
	g_test_add_data_func("/studio/material-assign-save", &c, test_material_save);
	g_test_add_data_func("/studio/close-asks-before-losing-edits", &c, test_close_asks);
	g_test_add_data_func("/studio/table-provenance", &c, test_table_provenance);
	g_test_add_data_func("/studio/gl-error-in-viewport", &c, test_gl_error);
	g_test_add_data_func("/studio/box-select", &c, test_box_select);
	g_test_add_data_func("/studio/albedo-view", &c, test_albedo);
	g_test_add_data_func("/studio/save-view-scale-bar-failed-save", &c, test_save_view);
	g_test_add_data_func("/studio/help-lists-actions", &c, test_help);
	g_test_add_data_func("/studio/force-map-seam-and-poles", &c, test_map_seam);
	g_test_add_data_func("/studio/side-panel-at-1280x800", &c, test_side_panel_size);
	g_test_add_data_func("/studio/narrow-window-nothing-clipped", &c, test_narrow_window);
	int rc = g_test_run();
	studio_ctx_finish(&c);
	return rc;
}
