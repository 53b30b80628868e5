/* Umbra Studio in a comma-decimal locale (LC_ALL=de_DE.UTF-8): gtk_init
 * applies the user's LC_NUMERIC, in which printf("%g") writes 16,24 and
 * strtod stops at a '.'.  Studio must read and write every number the same
 * as in the C locale (issue 13):
 *
 *   - `--view litfrac:10,10` and `set-dir=12.5,-7.25` are two numbers each
 *     (not "Unknown view"), and `--state` is valid JSON;
 *   - every mesh in meshes/ opens with the facet count and total area the
 *     library gives in the C locale (this test process never calls
 *     setlocale), or fails the same way; the side panel shows areas with a
 *     decimal point; the CERES grid(s) in data/albedo load with the size and
 *     global mean the library gives in the C locale.
 *
 * The area is summed in the same order from the same doubles, and json-glib
 * writes doubles with 17 significant digits, so it must agree to rounding
 * (1e-12 relative).  Skipped, saying why, when de_DE.UTF-8 is not generated
 * (tools/bootstrap test generates it) or Xvfb is missing. */
#include <locale.h>
#include <stdio.h>
#include <string.h>

#include "studio-harness.h"
#include "testutil.h"
#include "umbra/albedo.h"
#include "umbra/mesh.h"

#define LOCALE "de_DE.UTF-8"

static const char *no_locale;  /* reason to skip, or NULL */

static void check_locale(void)
{
	if (!setlocale(LC_ALL, LOCALE))
		no_locale = LOCALE " is not generated (localedef -i de_DE -f UTF-8 de_DE.UTF-8)";
	setlocale(LC_ALL, "C");
}

#define SKIP_LOCALE(c) do { SKIP_IF_NEEDED(c); if (no_locale) { g_test_skip(no_locale); return; } } while (0)

static void test_view_args(gconstpointer data)
{
	const struct studio_ctx *c = data;
	SKIP_LOCALE(c);
	char *j0 = studio_tmp_path(c, "lc-0.json"), *j1 = studio_tmp_path(c, "lc-1.json");
	char *b0 = g_strconcat("state=", j0, NULL);
	const char *args[] = { "--view", "litfrac:10,10", "--action", b0, "--action", "set-dir=12.5,-7.25",
			       "--state", j1, NULL };
	g_assert_cmpint(studio_run(c, args, "LC_ALL=" LOCALE, NULL), ==, 0);
	JsonNode *s0 = studio_state_load(j0), *s1 = studio_state_load(j1);
	char *mode = studio_state_str(s0, "$.mode");
	g_assert_cmpstr(mode, ==, "litfrac");
	g_free(mode);
	g_assert_cmpint(studio_state_int(s0, "$.errors"), ==, 0);
	g_assert_cmpfloat(studio_state_dbl(s0, "$.source.az_deg"), ==, 10);
	g_assert_cmpfloat(studio_state_dbl(s0, "$.source.el_deg"), ==, 10);
	g_assert_cmpfloat(studio_state_dbl(s1, "$.source.az_deg"), ==, 12.5);
	g_assert_cmpfloat(studio_state_dbl(s1, "$.source.el_deg"), ==, -7.25);
	g_assert_cmpint(studio_state_int(s1, "$.errors"), ==, 0);
	json_node_unref(s0);
	json_node_unref(s1);
	g_free(j0);
	g_free(j1);
	g_free(b0);
}

/* --scale reads a decimal point in every locale: under de_DE.UTF-8 "2.5" scales sat.obj's
 * 16.24 m^2 (its exact geometry) by 2.5^2 = 6.25, and "2,5" is refused, exit 2 naming the
 * option, as are "abc" and "0" (GOption's double option took "2,5" there and exited 1 for
 * "abc").  Tolerance 1e-7 relative, as tests/test-validate.c: the file's vertices are
 * rounded decimals, 3e-8 off the exact area. */
static void test_scale_option(gconstpointer data)
{
	const struct studio_ctx *c = data;
	SKIP_LOCALE(c);
	char *j = studio_tmp_path(c, "lc-scale.json");
	const char *ok[] = { "meshes/generated/sat.obj", "--scale", "2.5", "--state", j, NULL };
	g_assert_cmpint(studio_run(c, ok, "LC_ALL=" LOCALE, NULL), ==, 0);
	JsonNode *st = studio_state_load(j);
	umb_assert_rel(studio_state_dbl(st, "$.model.area_m2"), 16.24 * 6.25, 1e-7, "sat.obj area at --scale 2.5");
	json_node_unref(st);
	static const char *const bad[] = { "2,5", "abc", "0" };
	for (size_t i = 0; i < G_N_ELEMENTS(bad); i++) {
		const char *args[] = { "meshes/generated/sat.obj", "--scale", bad[i], NULL };
		char *e = NULL;
		g_assert_cmpint(studio_run(c, args, "LC_ALL=" LOCALE, &e), ==, 2);
		char *want = g_strdup_printf("--scale '%s': expected a finite positive number", bad[i]);
		if (!strstr(e, want))
			g_error("--scale %s: stderr %s", bad[i], e);
		g_free(want);
		g_free(e);
	}
	g_free(j);
}

static int is_mesh(const char *name)
{
	static const char *ext[] = { ".obj", ".stl", ".ply", ".gltf", ".glb", ".dae", ".3ds", ".fbx" };
	for (size_t i = 0; i < G_N_ELEMENTS(ext); i++)
		if (g_str_has_suffix(name, ext[i]))
			return 1;
	return 0;
}

/* Meshes under dir (relative to the source tree), sorted. */
static void list_meshes(const char *dir, GPtrArray *out)
{
	char *abs = umb_test_src_path(dir);
	GDir *d = g_dir_open(abs, 0, NULL);
	g_assert_nonnull(d);
	const char *n;
	while ((n = g_dir_read_name(d))) {
		char *rel = g_build_filename(dir, n, NULL), *full = umb_test_src_path(rel);
		if (g_file_test(full, G_FILE_TEST_IS_DIR))
			list_meshes(rel, out);
		else if (is_mesh(n))
			g_ptr_array_add(out, g_strdup(rel));
		g_free(rel);
		g_free(full);
	}
	g_dir_close(d);
	g_free(abs);
}

static int cmp_str(gconstpointer a, gconstpointer b)
{
	return strcmp(*(char *const *)a, *(char *const *)b);
}

static void test_open_everything(gconstpointer data)
{
	const struct studio_ctx *c = data;
	SKIP_LOCALE(c);
	GPtrArray *meshes = g_ptr_array_new_with_free_func(g_free);
	list_meshes("meshes", meshes);
	g_ptr_array_sort(meshes, cmp_str);
	g_assert_cmpuint(meshes->len, >=, 19);
	const char *grids[] = { "data/albedo/Earth_ALB_2018_CERES_All_5x5.csv" };

	GPtrArray *args = g_ptr_array_new_with_free_func(g_free);
	GPtrArray *states = g_ptr_array_new_with_free_func(g_free);
	for (guint i = 0; i < meshes->len + G_N_ELEMENTS(grids); i++) {
		char n[32];
		snprintf(n, sizeof n, "every-%02u.json", i);
		char *st = studio_tmp_path(c, n);
		g_ptr_array_add(args, g_strdup("--action"));
		if (i < meshes->len)
			g_ptr_array_add(args, g_strconcat("open-file=", (char *)meshes->pdata[i], NULL));
		else
			g_ptr_array_add(args, g_strconcat("albedo-open=", grids[i - meshes->len], NULL));
		g_ptr_array_add(args, g_strdup("--action"));
		g_ptr_array_add(args, g_strconcat("state=", st, NULL));
		g_ptr_array_add(states, st);
	}
	g_ptr_array_add(args, NULL);
	int rc = studio_run(c, (const char *const *)args->pdata, "LC_ALL=" LOCALE, NULL);
	int refused = 0;

	gint64 errors = 0;
	for (guint i = 0; i < meshes->len; i++) {
		const char *rel = meshes->pdata[i];
		char *path = umb_test_src_path(rel);
		struct umb_mesh *m = NULL;
		struct umb_err err = { 0 };
		enum umb_status ref = umb_mesh_load(path, NULL, &m, NULL, &err);
		JsonNode *st = studio_state_load(states->pdata[i]);
		gint64 e = studio_state_int(st, "$.errors");
		g_test_message("%s: library (C locale) %s, Studio (" LOCALE ") errors %" G_GINT64_FORMAT, rel,
			       ref ? err.msg : "ok", e - errors);
		if (ref) {
			g_assert_cmpint(e, ==, errors + 1); /* refused in both locales */
			refused++;
		} else {
			g_assert_cmpint(e, ==, errors);
			char *sp = studio_state_str(st, "$.model.path");
			g_assert_true(g_str_has_suffix(sp, rel));
			g_free(sp);
			g_assert_cmpint(studio_state_int(st, "$.model.facets"), ==, (gint64)m->n_facets);
			double area = 0;
			for (size_t k = 0; k < m->n_facets; k++)
				area += m->areas[k];
			umb_assert_rel(studio_state_dbl(st, "$.model.area_m2"), area, 1e-12, rel);
			/* what the user reads: "area          16.24 m²", never "16,24" */
			char *rep = studio_state_str(st, "$.report");
			const char *al = strstr(rep, "\narea");
			g_assert_nonnull(al);
			char *line = g_strndup(al + 1, strcspn(al + 1, "\n"));
			char want[64];
			g_ascii_formatd(want, sizeof want, "%.4g", area);
			if (!strstr(line, want) || strchr(line, ','))
				g_error("%s: side panel shows '%s', expected %s m²", rel, line, want);
			g_free(line);
			g_free(rep);
			umb_mesh_free(m);
		}
		errors = e;
		json_node_unref(st);
		g_free(path);
	}
	/* a refused file (nan_vertex.obj) makes the headless run exit 1, nothing else may */
	g_assert_cmpint(rc, ==, refused ? 1 : 0);
	for (guint i = 0; i < G_N_ELEMENTS(grids); i++) {
		char *path = umb_test_src_path(grids[i]);
		struct umb_albedo_map *a = NULL;
		struct umb_err err = { 0 };
		if (umb_albedo_load(path, &a, &err))
			g_error("%s", err.msg);
		JsonNode *st = studio_state_load(states->pdata[meshes->len + i]);
		g_assert_cmpint(studio_state_int(st, "$.errors"), ==, errors);
		g_assert_cmpint(studio_state_int(st, "$.albedo.rows"), ==, (gint64)a->n_lat);
		g_assert_cmpint(studio_state_int(st, "$.albedo.cols"), ==, (gint64)a->n_lon);
		umb_assert_rel(studio_state_dbl(st, "$.albedo.global_mean"), a->global_mean, 1e-12, grids[i]);
		umb_albedo_free(a);
		json_node_unref(st);
		g_free(path);
	}
	g_ptr_array_free(args, TRUE);
	g_ptr_array_free(states, TRUE);
	g_ptr_array_free(meshes, TRUE);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	check_locale();
	struct studio_ctx c;
	studio_ctx_init(&c);
	g_test_add_data_func("/studio/locale/view-and-set-dir-arguments", &c, test_view_args);
	g_test_add_data_func("/studio/locale/open-every-mesh-and-albedo-grid", &c, test_open_everything);
	g_test_add_data_func("/studio/locale/scale-option", &c, test_scale_option);
	int rc = g_test_run();
	studio_ctx_finish(&c);
	return rc;
}
