/* Mesh import (assimp): formats, file order, units, node transforms, NaN,
 * degenerate/duplicate facets, bad input; the real models of meshes/nasa42. */
#include <math.h>
#include <string.h>
#include <unistd.h>

#include <glib.h>
#include <glib/gstdio.h>

#include "umbra/mesh.h"
#include "umbra/mesh_export.h"
#include "umbra/sha256.h"
#include "testutil.h"

/* Sanitizer builds: assimp 5.2 leaks a few objects when one of its importers
 * gives up on a damaged file (/mesh/load/truncated); only allocations made
 * inside libassimp are ignored. */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void)
{
	return "leak:libassimp.so\n";
}

static struct umb_mesh *load_ok(const char *rel, const struct umb_mesh_load_options *opts,
				struct umb_mesh_load_stats *stats)
{
	char *path = umb_test_src_path(rel);
	struct umb_mesh *m = NULL;
	struct umb_err err = { 0 };
	enum umb_status st = umb_mesh_load(path, opts, &m, stats, &err);
	if (st != UMB_OK)
		g_error("%s: %s", path, err.msg);
	g_free(path);
	return m;
}

/* Write text to a fresh temporary file named like "xxx-NAME" (g_free the path). */
static char *write_tmp(const char *name, const void *data, size_t len)
{
	char *dir = g_dir_make_tmp("umbra-mesh-XXXXXX", NULL);
	char *path = g_build_filename(dir, name, NULL);
	g_assert_true(g_file_set_contents(path, data, (gssize)len, NULL));
	g_free(dir);
	return path;
}

static void remove_tmp(char *path)
{
	char *dir = g_path_get_dirname(path);
	g_unlink(path);
	g_rmdir(dir);
	g_free(dir);
	g_free(path);
}

/* Load must fail with status st and a message containing each of the
 * fragments; the output pointer stays untouched. */
static void load_fails(const char *path, enum umb_status st, const char *frag1, const char *frag2)
{
	struct umb_mesh *sentinel = (struct umb_mesh *)(void *)&st, *m = sentinel;
	struct umb_err err = { 0 };
	enum umb_status got = umb_mesh_load(path, NULL, &m, NULL, &err);
	g_test_message("%s -> %s", path, err.msg);
	g_assert_cmpint(got, ==, st);
	g_assert_true(m == sentinel);
	if (frag1 && !strstr(err.msg, frag1))
		g_error("message '%s' lacks '%s'", err.msg, frag1);
	if (frag2 && !strstr(err.msg, frag2))
		g_error("message '%s' lacks '%s'", err.msg, frag2);
}

static double total_area(const struct umb_mesh *m)
{
	double a = 0;
	for (size_t k = 0; k < m->n_facets; k++)
		a += m->areas[k];
	return a;
}

/* Facet k of a and b have the same corners in the same cyclic order within tol (m). */
static int same_facet(const struct umb_mesh *a, size_t ka, const struct umb_mesh *b, size_t kb,
		      double tol)
{
	for (int r = 0; r < 3; r++) {
		int ok = 1;
		for (int i = 0; i < 3 && ok; i++) {
			const double *p = a->vertices + 3 * a->indices[3 * ka + i];
			const double *q = b->vertices + 3 * b->indices[3 * kb + (i + r) % 3];
			for (int c = 0; c < 3; c++)
				if (fabs(p[c] - q[c]) > tol)
					ok = 0;
		}
		if (ok)
			return 1;
	}
	return 0;
}

static const char *mat_of(const struct umb_mesh *m, size_t k)
{
	return m->material_names[m->facet_material[k]];
}

/* The generated satellite (tools/make-test-meshes.py): 36 triangles in file
 * order bus (12, +z face "radiator"), array +y (12), array -y (12), each array's
 * +z face "solar_cell".  Known exactly from the script's geometry. */
static void test_obj_sat(void)
{
	struct umb_mesh_load_stats stats;
	struct umb_mesh *m = load_ok("meshes/generated/sat.obj", NULL, &stats);
	uint8_t sha[32];
	char *path = umb_test_src_path("meshes/generated/sat.obj");

	g_assert_cmpuint(m->n_facets, ==, 36);
	g_assert_cmpuint(m->n_vertices, ==, 24);
	g_assert_cmpuint(stats.triangles_read, ==, 36);
	g_assert_cmpuint(stats.degenerate_dropped + stats.duplicate_dropped, ==, 0);
	for (size_t k = 0; k < 36; k++)
		g_assert_cmpuint(m->orig_index[k], ==, k);
	g_assert_cmpstr(mat_of(m, 0), ==, "bus_mli");
	g_assert_cmpstr(mat_of(m, 10), ==, "radiator");
	g_assert_cmpstr(mat_of(m, 12), ==, "array_back");
	g_assert_cmpstr(mat_of(m, 22), ==, "solar_cell");
	g_assert_cmpstr(m->group_names[m->facet_group[0]], ==, "bus");
	g_assert_cmpstr(m->group_names[m->facet_group[12]], ==, "array_py");
	g_assert_cmpstr(m->group_names[m->facet_group[35]], ==, "array_my");
	/* bus 2(1 + 1.5 + 1.5) = 8 m^2, arrays 2 x 2(2 + 0.02 + 0.04) = 8.24 m^2;
	 * coordinates are decimal in the file but float inside assimp: 1e-6 rel */
	umb_assert_rel(total_area(m), 16.24, 1e-6, "sat area");
	/* facet 0 = bus -x face, outward normal -x */
	umb_assert_abs(m->normals[0], -1.0, 1e-9, "facet 0 normal x");
	g_assert_true(umb_sha256_file(path, sha, NULL) == UMB_OK);
	g_assert_cmpmem(sha, 32, m->sha256, 32);
	g_assert_cmpstr(m->source_path, ==, path);
	g_free(path);
	umb_mesh_free(m);
}

/* The same model through every other format the generator writes: same
 * triangles in the same order (glTF also exercises node translations). */
static void test_formats(void)
{
	static const char *const files[] = {
		"meshes/generated/sat_ascii.stl", "meshes/generated/sat_binary.stl",
		"meshes/generated/sat.ply", "meshes/generated/sat.gltf", "meshes/generated/sat.dae",
		"meshes/generated/sat_mirror.gltf",
	};
	struct umb_mesh *ref = load_ok("meshes/generated/sat.obj", NULL, NULL);
	size_t n_files = sizeof files / sizeof files[0];
	double worst = 0;

	for (size_t f = 0; f < n_files; f++) {
		struct umb_mesh *m = load_ok(files[f], NULL, NULL);
		g_test_message("%s: %zu facets, %zu vertices, %zu materials", files[f], m->n_facets,
			       m->n_vertices, m->n_materials);
		g_assert_cmpuint(m->n_facets, ==, ref->n_facets);
		g_assert_cmpuint(m->n_vertices, ==, ref->n_vertices);
		for (size_t k = 0; k < m->n_facets; k++) {
			if (!same_facet(ref, k, m, k, 1e-6))
				g_error("%s: facet %zu differs from sat.obj", files[f], k);
		}
		worst = fmax(worst, fabs(total_area(m) - 16.24) / 16.24);
		if (strstr(files[f], ".gltf") || strstr(files[f], ".dae")) {
			/* formats with materials keep them per facet; the mirrored node
			 * gives the same corners in the same order (winding undone) */
			for (size_t k = 0; k < m->n_facets; k++)
				g_assert_cmpstr(mat_of(m, k), ==, mat_of(ref, k));
			g_assert_cmpstr(m->group_names[m->facet_group[12]], ==, "array_py");
		}
		umb_mesh_free(m);
	}
	/* float32 storage in STL/glTF: 1e-6 relative */
	g_test_message("VALIDATION|mesh import|sat model in 7 files vs exact area 16.24 m^2|%zu|%.3g|1e-6|rel",
		       n_files, worst);
	g_assert_cmpfloat(worst, <=, 1e-6);
	umb_mesh_free(ref);
}

static void test_units(void)
{
	struct umb_mesh_load_options mm = { UMB_UNIT_MM, 0.0, 0 };
	struct umb_mesh_load_options in2 = { UMB_UNIT_IN, 2.0, 0 };
	struct umb_mesh_load_options bad = { UMB_UNIT_M, -1.0, 0 };
	struct umb_mesh *m = load_ok("meshes/generated/cube.obj", &mm, NULL);
	struct umb_mesh *n = NULL;
	struct umb_err err = { 0 };
	char *path = umb_test_src_path("meshes/generated/cube.obj");
	double lo[3], hi[3];

	umb_mesh_bbox(m, lo, hi);
	umb_assert_abs(hi[0], 1e-3, 1e-15, "1 mm cube edge");
	umb_assert_rel(total_area(m), 6e-6, 1e-12, "1 mm cube area");
	umb_mesh_free(m);
	m = load_ok("meshes/generated/cube.obj", &in2, NULL);
	umb_mesh_bbox(m, lo, hi);
	umb_assert_abs(hi[2], 2 * 0.0254, 1e-15, "2 in cube edge");
	umb_mesh_free(m);
	g_assert_cmpint(umb_mesh_load(path, &bad, &n, NULL, &err), ==, UMB_ERR_INVALID);
	g_assert_null(n);
	g_assert_nonnull(strstr(err.msg, "scale"));
	g_free(path);
}

/* Interleaved materials and groups, a quad and a pentagon: triangles keep the
 * order of the file after triangulation. */
static void test_obj_order(void)
{
	static const char obj[] =
		"mtllib none.mtl\n"
		"v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\nv 3 0.5 0\n"
		"v 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
		"o first\nusemtl A\nf 1 2 3\nusemtl B\nf 1 3 4\nusemtl A\nf 2 5 6\n"
		"o second\nusemtl B\nf 8 9 10 11\nusemtl A\nf 2 5 7 6 3\n";
	char *path = write_tmp("order.obj", obj, sizeof obj - 1);
	struct umb_mesh *m = NULL;
	struct umb_err err = { 0 };
	static const char *const mats[] = { "A", "B", "A", "B", "B", "A", "A", "A" };

	g_assert_cmpint(umb_mesh_load(path, NULL, &m, NULL, &err), ==, UMB_OK);
	g_assert_cmpuint(m->n_facets, ==, 8);
	for (size_t k = 0; k < 8; k++)
		g_assert_cmpstr(mat_of(m, k), ==, mats[k]);
	g_assert_cmpstr(m->group_names[m->facet_group[2]], ==, "first");
	g_assert_cmpstr(m->group_names[m->facet_group[3]], ==, "second");
	/* facet 2 is triangle 2 5 6 */
	umb_assert_abs(m->vertices[3 * m->indices[6 + 1]], 2.0, 0, "facet 2 corner 1 x");
	/* the quad and the pentagon keep the face normal +z and their area */
	umb_assert_rel(m->areas[3] + m->areas[4], 1.0, 1e-7, "quad area");
	umb_assert_rel(m->areas[5] + m->areas[6] + m->areas[7], 1.5, 1e-7, "pentagon area");
	for (size_t k = 0; k < 8; k++)
		umb_assert_abs(m->normals[3 * k + 2], 1.0, 1e-12, "normal z");
	umb_mesh_free(m);
	remove_tmp(path);
}

/* Degenerate (zero-area, collinear) and duplicate triangles are dropped and
 * counted with their source index; --strict makes them errors. */
static void test_degenerate(void)
{
	struct umb_mesh_load_stats stats;
	struct umb_mesh_load_options strict = { UMB_UNIT_M, 1.0, 1 };
	struct umb_mesh *m = load_ok("meshes/generated/degenerate.obj", NULL, &stats), *n = NULL;
	struct umb_err err = { 0 };
	char *path = umb_test_src_path("meshes/generated/degenerate.obj");

	g_assert_cmpuint(stats.triangles_read, ==, 15);
	g_assert_cmpuint(stats.degenerate_dropped, ==, 2);
	g_assert_cmpuint(stats.first_degenerate, ==, 12);
	g_assert_cmpuint(stats.duplicate_dropped, ==, 1);
	g_assert_cmpuint(stats.first_duplicate, ==, 14);
	g_assert_cmpuint(m->n_facets, ==, 12);
	g_assert_cmpuint(m->orig_index[11], ==, 11);
	umb_mesh_free(m);
	g_assert_cmpint(umb_mesh_load(path, &strict, &n, NULL, &err), ==, UMB_ERR_INVALID);
	g_assert_null(n);
	g_assert_nonnull(strstr(err.msg, "triangle 12"));
	g_free(path);
}

/* A plate and its reverse (a double-sided plate) are not duplicates. */
static void test_two_sided(void)
{
	static const char obj[] = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 3 2\nf 2 3 1\n";
	char *path = write_tmp("two.obj", obj, sizeof obj - 1);
	struct umb_mesh_load_stats stats;
	struct umb_mesh *m = NULL;

	g_assert_cmpint(umb_mesh_load(path, NULL, &m, &stats, NULL), ==, UMB_OK);
	g_assert_cmpuint(m->n_facets, ==, 2);            /* third is a rotation of the first */
	g_assert_cmpuint(stats.duplicate_dropped, ==, 1);
	g_assert_cmpuint(stats.first_duplicate, ==, 2);
	umb_mesh_free(m);
	remove_tmp(path);
}

static void test_bad_input(void)
{
	static const char idx0[] = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 0 1 2\n";
	static const char idx_far[] = "v 0 0 0\nv 1 0 0\nv 0 1 0\n# c\nf 1 2 3\nf 1 2 9\n";
	static const char idx_neg[] = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n";
	static const char junk[] = "\x01\x02garbage that no importer reads\x7f\n";
	unsigned char stl[84 + 50 * 2] = "binary STL";
	char *path;

	path = write_tmp("empty.obj", "", 0);
	load_fails(path, UMB_ERR_FORMAT, "empty.obj", "empty");
	remove_tmp(path);
	path = write_tmp("empty.stl", "", 0);
	load_fails(path, UMB_ERR_FORMAT, "empty.stl", "empty");
	remove_tmp(path);

	path = write_tmp("zero.obj", idx0, sizeof idx0 - 1);
	load_fails(path, UMB_ERR_INVALID, "zero.obj:5", "index 0");
	remove_tmp(path);
	path = write_tmp("far.obj", idx_far, sizeof idx_far - 1);
	load_fails(path, UMB_ERR_INVALID, "far.obj:6", "triangle 1): vertex index 9 out of range");
	remove_tmp(path);
	path = write_tmp("neg.obj", idx_neg, sizeof idx_neg - 1);
	load_fails(path, UMB_ERR_INVALID, "neg.obj:4", "-4 out of range");
	remove_tmp(path);

	path = umb_test_src_path("meshes/generated/nan_vertex.obj");
	load_fails(path, UMB_ERR_INVALID, "nan_vertex.obj:10", "vertex 7 has a non-finite");
	g_free(path);

	/* truncated binary STL: header says 3 facets, file holds 2 */
	stl[80] = 3;
	path = write_tmp("cut.stl", stl, sizeof stl);
	load_fails(path, UMB_ERR_FORMAT, "cut.stl", "truncated binary STL");
	remove_tmp(path);
	path = write_tmp("short.stl", stl, 50);
	load_fails(path, UMB_ERR_FORMAT, "short.stl", "84-byte header");
	remove_tmp(path);
	/* binary STL with a NaN coordinate in facet 1 */
	{
		unsigned char ok[84 + 50 * 2] = "binary STL";
		float nan = NAN;
		ok[80] = 2;
		memcpy(ok + 84 + 50 + 12 + 4, &nan, 4);
		path = write_tmp("nan.stl", ok, sizeof ok);
		load_fails(path, UMB_ERR_INVALID, "nan.stl", "facet 1 has a non-finite vertex");
		remove_tmp(path);
	}

	/* PLY: assimp 5.2 hangs or aborts on these, the pre-scan names the element */
	{
		static const char hdr[] = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
					  "property float y\nproperty float z\nelement face 2\n"
					  "property list uchar int vertex_indices\nend_header\n"
					  "0 0 0\n1 0 0\n0 1 0\n";
		char *text = g_strconcat(hdr, "3 0 1 2\n3 0 1\n", NULL);
		path = write_tmp("cut.ply", text, strlen(text));
		load_fails(path, UMB_ERR_FORMAT, "cut.ply", "face 1 of 2 is incomplete");
		remove_tmp(path);
		g_free(text);
		text = g_strconcat(hdr, "3 0 1 2\n3 0 1 7\n", NULL);
		path = write_tmp("far.ply", text, strlen(text));
		load_fails(path, UMB_ERR_INVALID, "far.ply", "face 1: vertex index 7 out of range");
		remove_tmp(path);
		g_free(text);
		path = write_tmp("head.ply", hdr, 40);
		load_fails(path, UMB_ERR_FORMAT, "head.ply", "PLY");
		remove_tmp(path);
	}

	path = write_tmp("junk.xyz", junk, sizeof junk - 1);
	load_fails(path, UMB_ERR_FORMAT, "junk.xyz", "cannot import");
	remove_tmp(path);
	path = write_tmp("junk.obj", junk, sizeof junk - 1);
	load_fails(path, UMB_ERR_FORMAT, "junk.obj", NULL);
	remove_tmp(path);

	load_fails("/nonexistent/dir/model.obj", UMB_ERR_IO, "/nonexistent/dir/model.obj", "cannot read");
	path = umb_test_src_path("meshes");
	load_fails(path, UMB_ERR_IO, "meshes", NULL);
	g_free(path);
}

/* The real models of meshes/nasa42: triangle counts of PROVENANCE.md. */
static void test_nasa42(void)
{
	static const struct { const char *file; size_t triangles; } models[] = {
		{ "meshes/nasa42/Cubesat_1U.obj", 144 },
		{ "meshes/nasa42/Cubesat_3U.obj", 296 },
		{ "meshes/nasa42/Cubesat_6U.obj", 448 },
		{ "meshes/nasa42/Kepler.obj", 392 },
		{ "meshes/nasa42/HST.obj", 7670 },
		{ "meshes/nasa42/ISS_SimpleMainBody.obj", 4672 },
	};
	for (size_t i = 0; i < sizeof models / sizeof models[0]; i++) {
		struct umb_mesh_load_stats st;
		struct umb_mesh *m = load_ok(models[i].file, NULL, &st);
		g_test_message("%s: %zu triangles read, %zu facets kept, %zu degenerate, %zu duplicate, "
			       "%zu vertices, %zu materials, %zu groups, size %.3f m",
			       models[i].file, st.triangles_read, m->n_facets, st.degenerate_dropped,
			       st.duplicate_dropped, m->n_vertices, m->n_materials, m->n_groups,
			       umb_mesh_size(m));
		g_assert_cmpuint(st.triangles_read, ==, models[i].triangles);
		g_assert_cmpuint(m->n_facets + st.degenerate_dropped + st.duplicate_dropped, ==,
				 models[i].triangles);
		umb_mesh_free(m);
	}
}

/* Export then load gives the same facets in the same order, with materials
 * (and groups) where the format has them; nothing else is left in the folder. */
static void test_export_roundtrip(void)
{
	static const struct { const char *name; int materials, groups; } outs[] = {
		{ "out.obj", 1, 1 }, { "out.stl", 0, 0 }, { "out.ply", 0, 0 }, { "out.gltf", 1, 1 },
		{ "out.glb", 1, 1 }, { "out.dae", 1, 1 }, { "out.fbx", 1, 1 }, { "out.3ds", 0, 0 },
	};
	struct umb_mesh *ref = load_ok("meshes/generated/sat.obj", NULL, NULL);
	char *dir = g_dir_make_tmp("umbra-export-XXXXXX", NULL);

	for (size_t i = 0; i < sizeof outs / sizeof outs[0]; i++) {
		char *path = g_build_filename(dir, outs[i].name, NULL);
		struct umb_mesh *m = NULL;
		struct umb_err err = { 0 };
		if (umb_mesh_export(ref, path, NULL, &err) != UMB_OK)
			g_error("export %s: %s", outs[i].name, err.msg);
		if (umb_mesh_load(path, NULL, &m, NULL, &err) != UMB_OK)
			g_error("reload %s: %s", outs[i].name, err.msg);
		g_test_message("%s: %zu facets, %zu materials, %zu groups", outs[i].name, m->n_facets,
			       m->n_materials, m->n_groups);
		g_assert_cmpuint(m->n_facets, ==, ref->n_facets);
		for (size_t k = 0; k < m->n_facets; k++) {
			if (!same_facet(ref, k, m, k, 1e-6))
				g_error("%s: facet %zu differs after the round trip", outs[i].name, k);
			if (outs[i].materials && strcmp(mat_of(m, k), mat_of(ref, k)))
				g_error("%s: facet %zu material %s, expected %s", outs[i].name, k,
					mat_of(m, k), mat_of(ref, k));
			if (outs[i].groups && strcmp(m->group_names[m->facet_group[k]],
						     ref->group_names[ref->facet_group[k]]))
				g_error("%s: facet %zu group %s", outs[i].name, k,
					m->group_names[m->facet_group[k]]);
		}
		umb_mesh_free(m);
		g_free(path);
	}
	/* only the outputs (and their .mtl/.bin companions) are in the folder */
	{
		GDir *d = g_dir_open(dir, 0, NULL);
		const char *name;
		while ((name = g_dir_read_name(d))) {
			char *p = g_build_filename(dir, name, NULL);
			g_test_message("left: %s", name);
			g_assert_true(g_str_has_prefix(name, "out."));
			g_unlink(p);
			g_free(p);
		}
		g_dir_close(d);
	}
	g_rmdir(dir);
	g_free(dir);
	umb_mesh_free(ref);
}

static void test_export_errors(void)
{
	struct umb_mesh *ref = load_ok("meshes/generated/cube.obj", NULL, NULL);
	struct umb_err err = { 0 };

	g_assert_cmpint(umb_mesh_export(ref, "/nonexistent/dir/out.obj", NULL, &err), ==, UMB_ERR_IO);
	g_assert_nonnull(strstr(err.msg, "/nonexistent/dir/out.obj"));
	g_assert_cmpint(umb_mesh_export(ref, "out.unknownext", NULL, &err), ==, UMB_ERR_INVALID);
	g_assert_nonnull(strstr(err.msg, "extension"));
	g_assert_cmpint(umb_mesh_export(ref, "out.obj", "no-such-format", &err), ==, UMB_ERR_INVALID);
	g_assert_false(g_file_test("out.obj", G_FILE_TEST_EXISTS));
	umb_mesh_free(ref);
}

/* Truncated copies of every generated file: loading returns OK or an error
 * naming the file, never crashes, and leaves the output untouched on error. */
static void test_truncated(void)
{
	static const char *const files[] = {
		"sat.obj", "sat_ascii.stl", "sat_binary.stl", "sat.ply", "sat.gltf", "sat.dae",
		"plate_shadow.obj", "degenerate.obj",
	};
	char *dir = g_dir_make_tmp("umbra-trunc-XXXXXX", NULL);
	size_t n_err = 0, n_ok = 0;

	for (size_t f = 0; f < sizeof files / sizeof files[0]; f++) {
		char *rel = g_build_filename("meshes/generated", files[f], NULL);
		char *src = umb_test_src_path(rel), *data = NULL;
		gsize len = 0;
		g_assert_true(g_file_get_contents(src, &data, &len, NULL));
		for (int cut = 1; cut < 8; cut++) {
			char *path = g_build_filename(dir, files[f], NULL);
			struct umb_mesh *sentinel = (struct umb_mesh *)(void *)&len, *m = sentinel;
			struct umb_err err = { 0 };
			g_assert_true(g_file_set_contents(path, data, (gssize)(len * cut / 8), NULL));
			if (umb_mesh_load(path, NULL, &m, NULL, &err) == UMB_OK) {
				n_ok++;
				umb_mesh_free(m);
			} else {
				n_err++;
				g_assert_true(m == sentinel);
				g_assert_nonnull(strstr(err.msg, files[f]));
			}
			g_unlink(path);
			g_free(path);
		}
		g_free(data);
		g_free(src);
		g_free(rel);
	}
	g_test_message("truncated files: %zu loaded (a prefix can be a valid mesh), %zu rejected",
		       n_ok, n_err);
	g_assert_cmpuint(n_err, >, 0);
	g_rmdir(dir);
	g_free(dir);
}

/* tools/make-test-meshes.py rewrites meshes/generated byte for byte. */
static void test_generator(void)
{
	char *script = umb_test_src_path("tools/make-test-meshes.py");
	char *gen = umb_test_src_path("meshes/generated");
	char *dir = g_dir_make_tmp("umbra-gen-XXXXXX", NULL);
	char *py = g_find_program_in_path("python3");
	char *argv[] = { py, script, dir, NULL };
	GDir *d;
	const char *name;
	int status = 0;
	size_t n = 0;

	if (!py) {
		g_test_skip("python3 not found");
		goto out;
	}
	g_assert_true(g_spawn_sync(NULL, argv, NULL, G_SPAWN_DEFAULT, NULL, NULL, NULL, NULL, &status, NULL));
	g_assert_cmpint(status, ==, 0);
	d = g_dir_open(dir, 0, NULL);
	while ((name = g_dir_read_name(d))) {
		char *a = g_build_filename(dir, name, NULL), *b = g_build_filename(gen, name, NULL);
		char *da = NULL, *db = NULL;
		gsize la = 0, lb = 0;
		g_assert_true(g_file_get_contents(a, &da, &la, NULL));
		if (!g_file_get_contents(b, &db, &lb, NULL))
			g_error("%s is generated but not in meshes/generated", name);
		if (la != lb || memcmp(da, db, la))
			g_error("meshes/generated/%s differs from what the generator writes", name);
		n++;
		g_unlink(a);
		g_free(da);
		g_free(db);
		g_free(a);
		g_free(b);
	}
	g_dir_close(d);
	g_test_message("%zu generated files identical", n);
	g_assert_cmpuint(n, >=, 12);
out:
	g_rmdir(dir);
	g_free(dir);
	g_free(py);
	g_free(gen);
	g_free(script);
}

/* Collinear is relative to the model size (threshold 1e-7 of it): in a 14.1 m
 * model a sliver 1e-7 m high (7e-9 of the size) is degenerate, one 1e-4 m high
 * (7e-6) is a thin but real facet. */
static void test_sliver(void)
{
	static const char obj[] = "v 0 0 0\nv 10 0 0\nv 0 10 0\nv 5 1e-7 0\nv 5 -1e-4 0\n"
				  "f 1 2 3\nf 1 4 2\nf 1 2 5\n";
	char *path = write_tmp("sliver.obj", obj, sizeof obj - 1);
	struct umb_mesh_load_stats stats;
	struct umb_mesh *m = NULL;

	g_assert_cmpint(umb_mesh_load(path, NULL, &m, &stats, NULL), ==, UMB_OK);
	g_assert_cmpuint(stats.degenerate_dropped, ==, 1);
	g_assert_cmpuint(stats.first_degenerate, ==, 1);
	g_assert_cmpuint(m->n_facets, ==, 2);
	g_assert_cmpuint(m->orig_index[1], ==, 2);
	umb_mesh_free(m);
	remove_tmp(path);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/mesh/load/obj-sat", test_obj_sat);
	g_test_add_func("/mesh/load/formats", test_formats);
	g_test_add_func("/mesh/load/units", test_units);
	g_test_add_func("/mesh/load/obj-order", test_obj_order);
	g_test_add_func("/mesh/load/degenerate", test_degenerate);
	g_test_add_func("/mesh/load/two-sided", test_two_sided);
	g_test_add_func("/mesh/load/sliver", test_sliver);
	g_test_add_func("/mesh/load/bad-input", test_bad_input);
	g_test_add_func("/mesh/load/nasa42", test_nasa42);
	g_test_add_func("/mesh/load/truncated", test_truncated);
	g_test_add_func("/mesh/generated/reproducible", test_generator);
	g_test_add_func("/mesh/export/roundtrip", test_export_roundtrip);
	g_test_add_func("/mesh/export/errors", test_export_errors);
	return g_test_run();
}
