/* Locale independence of the libraries' readers and writers (issue 13): every file reads to
 * the same numbers, and every export is the same bytes, in a comma-decimal locale
 * (de_DE.UTF-8, where plain strtod stops at the '.' of "0.25" and printf writes "0,25") as
 * in "C".  The known answer is the C-locale result itself, compared exactly (tolerance zero:
 * the same text must give the same bits), plus one published value per file so that both
 * runs cannot be wrong together.  Skipped where no comma locale is installed (CI generates
 * de_DE.UTF-8 and requires it). */
#include <locale.h>
#include <math.h>
#include <string.h>

#include <glib.h>
#include <glib/gstdio.h>

#include "umbra/albedo.h"
#include "umbra/gravity.h"
#include "umbra/igrf.h"
#include "umbra/mesh.h"
#include "umbra/mesh_export.h"
#include "umbra/spaceweather.h"
#include "umbra/table.h"
#include "umbra/time.h"
#include "testutil.h"

static int comma_on(void)
{
	if (!umb_test_comma_locale()) {
		g_test_skip("no comma-decimal locale installed (localedef -i de_DE -f UTF-8 de_DE.UTF-8)");
		return 0;
	}
	g_assert_cmpstr(localeconv()->decimal_point, ==, ",");
	return 1;
}

static void comma_off(void)
{
	setlocale(LC_ALL, "C");
}

static void same_doubles(const double *a, const double *b, size_t n, const char *what)
{
	for (size_t i = 0; i < n; i++)
		if (memcmp(&a[i], &b[i], sizeof a[i]))
			g_error("%s[%zu]: %.17g in C, %.17g in the comma locale", what, i, a[i], b[i]);
}

static struct umb_mesh *mesh_of(const char *rel)
{
	char *path = umb_test_src_path(rel);
	struct umb_mesh *m = NULL;
	struct umb_err err = { 0 };
	if (umb_mesh_load(path, NULL, &m, NULL, &err))
		g_error("%s (LC_NUMERIC %s): %s", rel, setlocale(LC_NUMERIC, NULL), err.msg);
	g_free(path);
	return m;
}

/* OBJ, ASCII PLY and ASCII STL (Umbra's own prescan parses their numbers, assimp the rest):
 * the same vertices.  sat.obj is a 1 x 1 x 1.5 m box, so x = -0.5 is the first vertex. */
static void test_meshes(void)
{
	static const char *const files[] = { "meshes/generated/sat.obj", "meshes/generated/sat.ply",
					     "meshes/generated/sat_ascii.stl", "meshes/nasa42/Kepler.obj" };
	if (!comma_on())
		return;
	for (size_t i = 0; i < G_N_ELEMENTS(files); i++) {
		comma_off();
		struct umb_mesh *ref = mesh_of(files[i]);
		g_assert_true(comma_on());
		struct umb_mesh *m = mesh_of(files[i]);
		g_assert_cmpuint(m->n_vertices, ==, ref->n_vertices);
		g_assert_cmpuint(m->n_facets, ==, ref->n_facets);
		same_doubles(m->vertices, ref->vertices, 3 * m->n_vertices, files[i]);
		g_assert_cmpmem(m->indices, 3 * m->n_facets * sizeof *m->indices, ref->indices,
				3 * ref->n_facets * sizeof *ref->indices);
		if (i == 0)
			g_assert_cmpfloat(fabs(m->vertices[0]), ==, 0.5);
		umb_mesh_free(m);
		umb_mesh_free(ref);
	}
	comma_off();
}

static GBytes *file_bytes(const char *path)
{
	char *text = NULL;
	size_t len = 0;
	g_assert_true(g_file_get_contents(path, &text, &len, NULL));
	return g_bytes_new_take(text, len);
}

/* Mesh export through assimp (FBX ASCII wrote "0,500000" under de_DE before the exporter
 * ran in the C locale): the same bytes in every format; COLLADA and FBX carry a time stamp,
 * which SOURCE_DATE_EPOCH fixes (without it two exports a second apart differed). */
static void test_mesh_export(void)
{
	static const char *const names[] = { "m.obj", "m.stl", "m.ply", "m.fbx", "m.dae" };
	if (!comma_on())
		return;
	comma_off();
	struct umb_mesh *m = mesh_of("meshes/generated/sat.obj");
	g_setenv("SOURCE_DATE_EPOCH", "1797724800", TRUE); /* 2026-12-20T00:00:00Z */
	char *dir = g_dir_make_tmp("umbra-locale-XXXXXX", NULL);
	g_assert_nonnull(dir);
	for (size_t i = 0; i < G_N_ELEMENTS(names); i++) {
		char *path = g_build_filename(dir, names[i], NULL);
		struct umb_err err = { 0 };
		comma_off();
		g_assert_cmpint(umb_mesh_export(m, path, NULL, &err), ==, UMB_OK);
		GBytes *ref = file_bytes(path);
		g_assert_true(comma_on());
		g_assert_cmpint(umb_mesh_export(m, path, NULL, &err), ==, UMB_OK);
		GBytes *got = file_bytes(path);
		if (!g_bytes_equal(ref, got))
			g_error("%s: export differs in the comma locale", names[i]);
		if (strstr(names[i], ".dae"))
			g_assert_nonnull(g_strstr_len(g_bytes_get_data(got, NULL), g_bytes_get_size(got),
						      "<created>2026-12-20T00:00:00</created>"));
		if (strstr(names[i], ".fbx"))
			g_assert_nonnull(g_strstr_len(g_bytes_get_data(got, NULL), g_bytes_get_size(got),
						      "Year: 2026\n\t\tMonth: 12\n\t\tDay: 20\n\t\tHour: 0\n"));
		if (strstr(names[i], ".fbx"))
			g_assert_nonnull(g_strstr_len(g_bytes_get_data(got, NULL), g_bytes_get_size(got),
						      "-0.500000"));
		g_bytes_unref(ref);
		g_bytes_unref(got);
		g_free(path);
	}
	comma_off();
	char *rm = g_strdup_printf("rm -rf '%s'", dir);
	g_assert_cmpint(system(rm), ==, 0);
	g_free(rm);
	g_free(dir);
	umb_mesh_free(m);
}

static struct umb_albedo_map *albedo_of(void)
{
	char *path = umb_test_src_path("data/albedo/Earth_ALB_2018_CERES_All_5x5.csv");
	struct umb_albedo_map *a = NULL;
	struct umb_err err = { 0 };
	if (umb_albedo_load(path, &a, &err))
		g_error("albedo grid (LC_NUMERIC %s): %s", setlocale(LC_NUMERIC, NULL), err.msg);
	g_free(path);
	return a;
}

/* The CERES 5x5 grid: 36 x 72 cells, the same reflectivities (failed with "column 1" under
 * de_DE); its global mean is CERES's ~0.29 Bond albedo within the grid's rounding (0.2-0.4). */
static void test_albedo(void)
{
	if (!comma_on())
		return;
	comma_off();
	struct umb_albedo_map *ref = albedo_of();
	g_assert_true(comma_on());
	struct umb_albedo_map *a = albedo_of();
	g_assert_cmpuint(a->n_lat, ==, 36);
	g_assert_cmpuint(a->n_lon, ==, 72);
	same_doubles(a->refl, ref->refl, a->n_lat * a->n_lon, "reflectivity");
	g_assert_cmpfloat(a->global_mean, >, 0.2);
	g_assert_cmpfloat(a->global_mean, <, 0.4);
	umb_albedo_free(a);
	umb_albedo_free(ref);
	comma_off();
}

static struct umb_gravity_model *gravity_of(const char *rel)
{
	char *path = umb_test_src_path(rel);
	struct umb_gravity_model *g = NULL;
	struct umb_gravity_load_opts o = { .max_degree = 20 };
	struct umb_err err = { 0 };
	if (umb_gravity_model_load(path, &o, &g, &err))
		g_error("%s (LC_NUMERIC %s): %s", rel, setlocale(LC_NUMERIC, NULL), err.msg);
	g_free(path);
	return g;
}

/* ICGEM .gfc (JGM3) and the plain table with a header row (GGM03S): the same GM, radius and
 * coefficients; JGM-3's C20 is -4.84165...e-4 (Tapley et al. 1996). */
static void test_gravity(void)
{
	static const char *const files[] = { "data/gravity/JGM3.gfc", "data/gravity/GGM03S.txt" };
	if (!comma_on())
		return;
	for (size_t i = 0; i < G_N_ELEMENTS(files); i++) {
		comma_off();
		struct umb_gravity_model *ref = gravity_of(files[i]);
		g_assert_true(comma_on());
		struct umb_gravity_model *g = gravity_of(files[i]);
		g_assert_cmpint(g->nmax, ==, ref->nmax);
		g_assert_cmpfloat(g->gm_m3_s2, ==, ref->gm_m3_s2);
		g_assert_cmpfloat(g->radius_m, ==, ref->radius_m);
		size_t n = umb_gravity_model_index(g, g->nmax, g->nmax) + 1;
		same_doubles(g->c, ref->c, n, "C");
		same_doubles(g->s, ref->s, n, "S");
		umb_assert_rel(g->c[umb_gravity_model_index(g, 2, 0)], -4.8416e-4, 1e-3, "C20");
		umb_gravity_model_free(g);
		umb_gravity_model_free(ref);
	}
	comma_off();
}

static struct umb_igrf *igrf_of(const char *rel)
{
	char *path = umb_test_src_path(rel);
	struct umb_igrf *m = NULL;
	struct umb_err err = { 0 };
	if (umb_igrf_load(path, &m, &err))
		g_error("%s (LC_NUMERIC %s): %s", rel, setlocale(LC_NUMERIC, NULL), err.msg);
	g_free(path);
	return m;
}

/* IGRF-14 as SHC and as the IAGA table: the same epochs and coefficients; g10 of DGRF 2020
 * is -29403.41 nT (IGRF-14, Alken et al. 2025, table of coefficients). */
static void test_igrf(void)
{
	static const char *const files[] = { "data/magnetic/IGRF14.shc", "data/magnetic/igrf14coeffs.txt" };
	if (!comma_on())
		return;
	for (size_t i = 0; i < G_N_ELEMENTS(files); i++) {
		comma_off();
		struct umb_igrf *ref = igrf_of(files[i]);
		g_assert_true(comma_on());
		struct umb_igrf *m = igrf_of(files[i]);
		g_assert_cmpint(m->nepochs, ==, ref->nepochs);
		g_assert_cmpint(m->ncoef, ==, ref->ncoef);
		same_doubles(m->epoch, ref->epoch, (size_t)m->nepochs, "epoch");
		same_doubles(m->g, ref->g, (size_t)(m->nepochs * m->ncoef), "g");
		same_doubles(m->h, ref->h, (size_t)(m->nepochs * m->ncoef), "h");
		for (int e = 0; e < m->nepochs; e++)
			if (m->epoch[e] == 2020.0)
				umb_assert_abs(m->g[e * m->ncoef + 1], -29403.41, 1e-9, "g10 2020");
		umb_igrf_free(m);
		umb_igrf_free(ref);
	}
	comma_off();
}

static struct umb_sw *sw_of(void)
{
	char *path = umb_test_src_path("data/spaceweather/sw19571001.txt");
	struct umb_sw *sw = NULL;
	struct umb_err err = { 0 };
	if (umb_sw_load(path, &sw, &err))
		g_error("space weather (LC_NUMERIC %s): %s", setlocale(LC_NUMERIC, NULL), err.msg);
	g_free(path);
	return sw;
}

/* CelesTrak space weather: the same day record (2003-10-29, the Halloween storm: Ap 204,
 * observed F10.7 291.7 sfu, adjusted 287.7 sfu, on that day's line of sw19571001.txt). */
static void test_spaceweather(void)
{
	if (!comma_on())
		return;
	int mjd = 52941; /* 2003-10-29 */
	struct umb_sw_day ref, d;
	struct umb_err err = { 0 };
	comma_off();
	struct umb_sw *a = sw_of();
	g_assert_cmpint(umb_sw_get_day(a, mjd, &ref, &err), ==, UMB_OK);
	g_assert_true(comma_on());
	struct umb_sw *b = sw_of();
	g_assert_cmpint(umb_sw_get_day(b, mjd, &d, &err), ==, UMB_OK);
	g_assert_cmpint(d.year, ==, 2003);
	same_doubles(d.ap3, ref.ap3, 8, "ap3");
	same_doubles(&d.f107_obs, &ref.f107_obs, 1, "f107_obs");
	same_doubles(&d.f107_adj, &ref.f107_adj, 1, "f107_adj");
	g_assert_cmpfloat(d.ap, ==, 204.0);
	umb_assert_abs(d.f107_obs, 291.7, 1e-9, "F10.7 obs");
	umb_assert_abs(d.f107_adj, 287.7, 1e-9, "F10.7 adj");
	umb_sw_free(a);
	umb_sw_free(b);
	comma_off();
}

/* Table grid specs ("-180:2.5:180") parse with '.' (2.5 deg: 144 azimuths), and the CSV and
 * SPAD exports are the same bytes. */
static void test_table(void)
{
	if (!comma_on())
		return;
	double *az = NULL;
	size_t n = 0;
	struct umb_err err = { 0 };
	g_assert_cmpint(umb_table_grid_parse("-180:2.5:180", UMB_TABLE_AXIS_AZ, &az, &n, &err), ==, UMB_OK);
	g_assert_cmpuint(n, ==, 144);
	free(az);

	char *tpath = umb_test_src_path("tables/kepler-srp-10deg.utab");
	struct umb_table *t = NULL;
	g_assert_cmpint(umb_table_open(tpath, 0, &t, &err), ==, UMB_OK);
	char *dir = g_dir_make_tmp("umbra-locale-XXXXXX", NULL);
	char *csv = g_build_filename(dir, "t.csv", NULL), *spad = g_build_filename(dir, "t.spad", NULL);
	comma_off();
	g_assert_cmpint(umb_table_export_csv(t, csv, &err), ==, UMB_OK);
	g_assert_cmpint(umb_table_export_spad(t, spad, &err), ==, UMB_OK);
	GBytes *ref_csv = file_bytes(csv), *ref_spad = file_bytes(spad);
	g_assert_true(comma_on());
	g_assert_cmpint(umb_table_export_csv(t, csv, &err), ==, UMB_OK);
	g_assert_cmpint(umb_table_export_spad(t, spad, &err), ==, UMB_OK);
	GBytes *got_csv = file_bytes(csv), *got_spad = file_bytes(spad);
	g_assert_true(g_bytes_equal(ref_csv, got_csv));
	g_assert_true(g_bytes_equal(ref_spad, got_spad));
	/* the second row starts at azimuth -180, elevation -90: "-180,-90," */
	g_assert_nonnull(strstr(g_bytes_get_data(got_csv, NULL), "\n-180,-90,"));
	g_bytes_unref(ref_csv);
	g_bytes_unref(ref_spad);
	g_bytes_unref(got_csv);
	g_bytes_unref(got_spad);
	g_unlink(csv);
	g_unlink(spad);
	g_rmdir(dir);
	g_free(csv);
	g_free(spad);
	g_free(dir);
	g_free(tpath);
	umb_table_free(t);
	comma_off();
}

/* The child of test_log_lines (run only when UMB_TEST_LOG_CHILD is set): logs a VALIDATION
 * line with two figures in the comma locale. */
static void log_lines_child(void)
{
	g_assert_nonnull(umb_test_comma_locale());
	g_test_message("VALIDATION|locale|test log|1|%.3g|%g|rel", 3.03e-8, 1e-7);
	comma_off();
}

/* The VALIDATION lines the tests log (docs/validation.md is made from them) are the same bytes
 * in a comma locale as in C: the known answer is the C text "3.03e-08", where a plain
 * g_test_message writes "3,03e-08" (tests/testutil.h formats them in the C locale).  The test
 * runs this program again for the child case, because GLib prints a test's messages only to
 * the TAP stream. */
static void test_log_lines(void)
{
	if (!comma_on())
		return;
	comma_off();
	char *self = g_file_read_link("/proc/self/exe", NULL);
	g_assert_nonnull(self);
	char *argv[] = { self, "--tap", "-p", "/locale/test-log/child", NULL };
	char **envp = g_environ_setenv(g_get_environ(), "UMB_TEST_LOG_CHILD", "1", TRUE);
	char *out = NULL;
	int status = -1;
	g_assert_true(g_spawn_sync(NULL, argv, envp, G_SPAWN_STDERR_TO_DEV_NULL, NULL, NULL, &out, NULL,
				   &status, NULL));
	g_assert_true(g_spawn_check_wait_status(status, NULL));
	g_assert_nonnull(strstr(out, "\n# VALIDATION|locale|test log|1|3.03e-08|1e-07|rel\n"));
	g_free(out);
	g_strfreev(envp);
	g_free(self);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	if (g_getenv("UMB_TEST_LOG_CHILD")) {
		g_test_add_func("/locale/test-log/child", log_lines_child);
		return g_test_run();
	}
	g_test_add_func("/locale/read/meshes", test_meshes);
	g_test_add_func("/locale/write/mesh-export", test_mesh_export);
	g_test_add_func("/locale/read/albedo-grid", test_albedo);
	g_test_add_func("/locale/read/gravity", test_gravity);
	g_test_add_func("/locale/read/igrf", test_igrf);
	g_test_add_func("/locale/read/spaceweather", test_spaceweather);
	g_test_add_func("/locale/table/grid-and-exports", test_table);
	g_test_add_func("/locale/test-log/validation-lines", test_log_lines);
	return g_test_run();
}
