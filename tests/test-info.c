/* umbra info: report values, exit status 0/1/2, and bad input (each case a
 * clear message naming the file and element, exit 2, never a crash). */
#include <stdlib.h>
#include <string.h>

#include <glib.h>
#include <glib/gstdio.h>

#include "testutil.h"
#include "test_csv.h"

/* One run of "umbra info ARGS..." (umb_test_run: relative mesh paths are under
 * the source tree, a crash fails the test). */
struct run {
	char *out, *err;
	int rc;
};

static void run_free(struct run *r)
{
	g_free(r->out);
	g_free(r->err);
}

static void has(const char *text, const char *frag)
{
	if (!strstr(text, frag))
		g_error("'%s' not found in: %s", frag, text);
}

/* The generated satellite: exact geometry (meshes/generated/PROVENANCE.md). */
static void test_sat(void)
{
	struct run r;
	r.rc = umb_test_run(&r.out, &r.err, "info", "meshes/generated/sat.obj", "--json", "--materials",
			    "meshes/generated/sat.materials.ini", NULL);
	g_assert_cmpint(r.rc, ==, 0);
	umb_assert_abs(umb_test_json_num(r.out, "facets"), 36, 0, "facets");
	umb_assert_abs(umb_test_json_num(r.out, "components"), 3, 0, "components");
	umb_assert_rel(umb_test_json_num(r.out, "area_m2"), 16.24, 1e-7, "area");
	umb_assert_rel(umb_test_json_num(r.out, "volume_m3"), 1.58, 1e-7, "volume");
	umb_assert_abs(umb_test_json_num(r.out, "open_edges"), 0, 0, "open edges");
	umb_assert_abs(umb_test_json_num(r.out, "unmatched_facets"), 0, 0, "unmatched");
	has(r.out, "\"closed\": true");
	has(r.out, "\"name\": \"solar_cell\"");
	/* the shared file's [plate_*] group has nothing to match in sat.obj */
	has(r.out, "\"unused_groups\": [\n    \"plate_*\"\n  ]");
	run_free(&r);

	r.rc = umb_test_run(&r.out, &r.err, "info", "meshes/generated/sat.obj", NULL);
	g_assert_cmpint(r.rc, ==, 0);
	has(r.out, "closed");
	has(r.out, "1.58 m^3");
	run_free(&r);

	r.rc = umb_test_run(&r.out, &r.err, "info", "meshes/generated/sat.obj", "--json", "--unit", "mm", NULL);
	umb_assert_rel(umb_test_json_num(r.out, "area_m2"), 16.24e-6, 1e-7, "area in mm");
	run_free(&r);

	r.rc = umb_test_run(&r.out, &r.err, "info", "--help", NULL);
	g_assert_cmpint(r.rc, ==, 0);
	has(r.out, "--materials");
	run_free(&r);
}

/* Problems give exit 1 with the counts in the report. */
static void test_problems(void)
{
	char *dir = g_dir_make_tmp("umbra-info-XXXXXX", NULL);
	char *ini = g_build_filename(dir, "partial.ini", NULL);
	struct run r;

	r.rc = umb_test_run(&r.out, &r.err, "info", "meshes/generated/box_open.obj", "--json", NULL);
	g_assert_cmpint(r.rc, ==, 1);
	umb_assert_abs(umb_test_json_num(r.out, "open_edges"), 4, 0, "open edges");
	has(r.out, "\"closed\": false");
	has(r.out, "\"volume_m3\": null");
	run_free(&r);

	r.rc = umb_test_run(&r.out, &r.err, "info", "meshes/generated/sat_flipped.obj", "--json", NULL);
	g_assert_cmpint(r.rc, ==, 1);
	umb_assert_abs(umb_test_json_num(r.out, "inconsistent_edges"), 4, 0, "inconsistent edges");
	run_free(&r);

	r.rc = umb_test_run(&r.out, &r.err, "info", "meshes/generated/degenerate.obj", "--json", NULL);
	g_assert_cmpint(r.rc, ==, 1);
	umb_assert_abs(umb_test_json_num(r.out, "degenerate"), 2, 0, "degenerate");
	umb_assert_abs(umb_test_json_num(r.out, "duplicate"), 1, 0, "duplicate");
	umb_assert_abs(umb_test_json_num(r.out, "first_degenerate"), 12, 0, "first degenerate");
	has(r.err, "2 degenerate");
	run_free(&r);

	r.rc = umb_test_run(&r.out, &r.err, "info", "meshes/generated/degenerate.obj", "--strict", NULL);
	g_assert_cmpint(r.rc, ==, 2);
	has(r.err, "triangle 12 is degenerate");
	run_free(&r);

	/* a materials file that misses "radiator" (2 facets) */
	g_assert_true(g_file_set_contents(ini, "[bus_mli]\nspecular = 0.1\n[*_*]\ndiffuse = 0.2\n", -1, NULL));
	r.rc = umb_test_run(&r.out, &r.err, "info", "meshes/generated/sat.obj", "--json", "--materials", ini, NULL);
	g_assert_cmpint(r.rc, ==, 1);
	umb_assert_abs(umb_test_json_num(r.out, "unmatched_facets"), 2, 0, "unmatched");
	has(r.out, "\"unmatched_materials\": [\n    \"radiator\"\n  ]");
	run_free(&r);
	g_unlink(ini);
	g_rmdir(dir);
	g_free(ini);
	g_free(dir);
}

/* Bad input: exit 2, message naming the file and the element. */
static void test_bad_input(void)
{
	char *dir = g_dir_make_tmp("umbra-info-XXXXXX", NULL);
	char *empty = g_build_filename(dir, "empty.stl", NULL);
	char *cut = g_build_filename(dir, "cut.stl", NULL);
	char *zero = g_build_filename(dir, "zero.obj", NULL);
	char *far = g_build_filename(dir, "far.obj", NULL);
	char *junk = g_build_filename(dir, "model.xyz", NULL);
	char *ini = g_build_filename(dir, "bad.ini", NULL);
	char stl[84 + 50] = "binary";
	struct run r;

	stl[80] = 2; /* declares 2 facets, holds 1 */
	g_assert_true(g_file_set_contents(empty, "", 0, NULL));
	g_assert_true(g_file_set_contents(cut, stl, sizeof stl, NULL));
	g_assert_true(g_file_set_contents(zero, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", -1, NULL));
	g_assert_true(g_file_set_contents(far, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\n", -1, NULL));
	g_assert_true(g_file_set_contents(junk, "\x01\x02\x03 not a mesh", -1, NULL));
	g_assert_true(g_file_set_contents(ini, "[bus_mli]\nspecular = 0.1\nshininess = 3\n", -1, NULL));

	r.rc = umb_test_run(&r.out, &r.err, "info", empty, NULL);
	g_assert_cmpint(r.rc, ==, 2);
	has(r.err, "empty.stl: file is empty");
	run_free(&r);
	r.rc = umb_test_run(&r.out, &r.err, "info", cut, NULL);
	g_assert_cmpint(r.rc, ==, 2);
	has(r.err, "cut.stl: truncated binary STL");
	has(r.err, "facet 1 is incomplete");
	run_free(&r);
	r.rc = umb_test_run(&r.out, &r.err, "info", zero, NULL);
	g_assert_cmpint(r.rc, ==, 2);
	has(r.err, "zero.obj:4");
	has(r.err, "index 0");
	run_free(&r);
	r.rc = umb_test_run(&r.out, &r.err, "info", far, NULL);
	g_assert_cmpint(r.rc, ==, 2);
	has(r.err, "far.obj:5");
	has(r.err, "index 4 out of range");
	run_free(&r);
	r.rc = umb_test_run(&r.out, &r.err, "info", "meshes/generated/nan_vertex.obj", NULL);
	g_assert_cmpint(r.rc, ==, 2);
	has(r.err, "nan_vertex.obj:10: vertex 7 has a non-finite coordinate");
	run_free(&r);
	r.rc = umb_test_run(&r.out, &r.err, "info", junk, NULL);
	g_assert_cmpint(r.rc, ==, 2);
	has(r.err, "model.xyz: cannot import");
	run_free(&r);
	r.rc = umb_test_run(&r.out, &r.err, "info", "/nonexistent/model.obj", NULL);
	g_assert_cmpint(r.rc, ==, 2);
	has(r.err, "/nonexistent/model.obj");
	run_free(&r);
	r.rc = umb_test_run(&r.out, &r.err, "info", "meshes/generated/sat.obj", "--materials", ini, NULL);
	g_assert_cmpint(r.rc, ==, 2);
	has(r.err, "bad.ini:3: group [bus_mli]: unknown key 'shininess'");
	run_free(&r);
	r.rc = umb_test_run(&r.out, &r.err, "info", "meshes/generated/sat.obj", "--unit", "furlong", NULL);
	g_assert_cmpint(r.rc, ==, 2);
	has(r.err, "furlong");
	run_free(&r);
	r.rc = umb_test_run(&r.out, &r.err, "info", "meshes/generated/sat.obj", "--scale", "-2", NULL);
	g_assert_cmpint(r.rc, ==, 2);
	run_free(&r);
	r.rc = umb_test_run(&r.out, &r.err, "info", NULL);
	g_assert_cmpint(r.rc, ==, 2);
	run_free(&r);
	r.rc = umb_test_run(&r.out, &r.err, "info", "meshes/generated/sat.obj", "--bogus", NULL);
	g_assert_cmpint(r.rc, ==, 2);
	run_free(&r);

	g_unlink(empty); g_unlink(cut); g_unlink(zero); g_unlink(far); g_unlink(junk); g_unlink(ini);
	g_rmdir(dir);
	g_free(empty); g_free(cut); g_free(zero); g_free(far); g_free(junk); g_free(ini);
	g_free(dir);
}

/* Every real model loads; triangle counts of meshes/nasa42/PROVENANCE.md. */
static void test_nasa42(void)
{
	static const struct { const char *mesh, *ini; double triangles; } models[] = {
		{ "meshes/nasa42/Cubesat_1U.obj", "meshes/nasa42/Cubesat.materials.ini", 144 },
		{ "meshes/nasa42/Cubesat_3U.obj", "meshes/nasa42/Cubesat.materials.ini", 296 },
		{ "meshes/nasa42/Cubesat_6U.obj", "meshes/nasa42/Cubesat.materials.ini", 448 },
		{ "meshes/nasa42/Kepler.obj", "meshes/nasa42/Kepler.materials.ini", 392 },
		{ "meshes/nasa42/HST.obj", "meshes/nasa42/HST.materials.ini", 7670 },
		{ "meshes/nasa42/ISS_SimpleMainBody.obj", "meshes/nasa42/ISS_SimpleMainBody.materials.ini", 4672 },
	};
	for (size_t i = 0; i < sizeof models / sizeof models[0]; i++) {
		struct run r;
		r.rc = umb_test_run(&r.out, &r.err, "info", models[i].mesh, "--json", "--materials",
				    models[i].ini, NULL);
		g_assert_cmpint(r.rc, <=, 1);
		umb_assert_abs(umb_test_json_num(r.out, "triangles_read"), models[i].triangles, 0, models[i].mesh);
		umb_assert_abs(umb_test_json_num(r.out, "facets") + umb_test_json_num(r.out, "degenerate") +
			       umb_test_json_num(r.out, "duplicate"), models[i].triangles, 0, models[i].mesh);
		umb_assert_abs(umb_test_json_num(r.out, "unmatched_facets"), 0, 0, "unmatched");
		run_free(&r);
	}
}

static void copy_to(const char *rel, const char *dest)
{
	char *src = umb_test_src_path(rel), *text = NULL;
	size_t len = 0;
	g_assert_true(g_file_get_contents(src, &text, &len, NULL));
	g_assert_true(g_file_set_contents(dest, text, (gssize)len, NULL));
	g_free(text);
	g_free(src);
}

/* Non-ASCII file names and option values (issue 17: "Invalid byte sequence in conversion
 * input" before the tool took its character set from the environment): the mesh and
 * materials open and report as under ASCII names, in a UTF-8 locale and in a comma-decimal
 * one, with '.' numbers in the JSON (sat.obj: 16.24 m^2, meshes/generated/PROVENANCE.md);
 * a non-ASCII unit is refused by name, exit 2. */
static void test_non_ascii(void)
{
	const char *locales[] = { "C.UTF-8", NULL };
	const char *comma = umb_test_comma_locale();
	locales[1] = comma;
	setlocale(LC_ALL, "");
	char *dir = g_dir_make_tmp("umbra-info-XXXXXX", NULL);
	char *mesh = g_build_filename(dir, "W\u00fcrfel \u03b1.obj", NULL);
	char *mat = g_build_filename(dir, "Materialien \u00e4.ini", NULL);
	copy_to("meshes/generated/sat.obj", mesh);
	copy_to("meshes/generated/sat.materials.ini", mat);
	char *old = g_strdup(g_getenv("LC_ALL"));
	for (size_t i = 0; i < G_N_ELEMENTS(locales) && locales[i]; i++) {
		struct run r;
		g_setenv("LC_ALL", locales[i], TRUE);
		r.rc = umb_test_run(&r.out, &r.err, "info", mesh, "--json", "--materials", mat, NULL);
		g_assert_cmpint(r.rc, ==, 0);
		umb_assert_rel(umb_test_json_num(r.out, "area_m2"), 16.24, 1e-7, "area");
		umb_assert_abs(umb_test_json_num(r.out, "unmatched_facets"), 0, 0, "unmatched");
		has(r.out, "\"area_m2\": 16.2");
		run_free(&r);

		r.rc = umb_test_run(&r.out, &r.err, "info", mesh, "--unit", "\u00b5m", NULL);
		g_assert_cmpint(r.rc, ==, 2);
		has(r.err, "\u00b5m");
		g_assert_null(strstr(r.err, "Invalid byte sequence"));
		run_free(&r);
	}
	if (old)
		g_setenv("LC_ALL", old, TRUE);
	else
		g_unsetenv("LC_ALL");
	g_unlink(mesh);
	g_unlink(mat);
	g_rmdir(dir);
	g_free(old);
	g_free(mesh);
	g_free(mat);
	g_free(dir);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/info/sat", test_sat);
	g_test_add_func("/info/problems", test_problems);
	g_test_add_func("/info/bad-input", test_bad_input);
	g_test_add_func("/info/nasa42", test_nasa42);
	g_test_add_func("/info/non-ascii-names", test_non_ascii);
	return g_test_run();
}
