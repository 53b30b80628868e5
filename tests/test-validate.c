/* Mesh validation report and edge map: known answers on the generated meshes
 * (exact geometry of tools/make-test-meshes.py) and small hand-made cases. */
#include <math.h>
#include <string.h>

#include <glib.h>

#include "umbra/mesh.h"
#include "umbra/validate.h"
#include "testutil.h"

static struct umb_mesh *load(const char *rel, struct umb_mesh_load_stats *stats)
{
	char *path = umb_test_src_path(rel);
	struct umb_mesh *m = NULL;
	struct umb_err err = { 0 };
	if (umb_mesh_load(path, NULL, &m, stats, &err))
		g_error("%s", err.msg);
	g_free(path);
	return m;
}

static void validate(const struct umb_mesh *m, const struct umb_mesh_load_stats *st,
		     const uint8_t *matched, struct umb_validation *v)
{
	struct umb_err err = { 0 };
	if (umb_mesh_validate(m, st, matched, v, &err))
		g_error("%s", err.msg);
}

static const struct umb_material_stat *mat(const struct umb_validation *v, const char *name)
{
	for (size_t i = 0; i < v->n_materials; i++)
		if (!strcmp(v->materials[i].name, name))
			return &v->materials[i];
	g_error("material %s missing", name);
	return NULL;
}

/* Unit cube [0,1]^3: area 6, volume 1, centres (0.5, 0.5, 0.5).  The file has
 * decimal integers, exact in float: only summation rounding, 1e-14. */
static void test_cube(void)
{
	struct umb_mesh *m = load("meshes/generated/cube.obj", NULL);
	struct umb_validation v;

	validate(m, NULL, NULL, &v);
	g_assert_cmpuint(v.facets, ==, 12);
	g_assert_cmpuint(v.vertices, ==, 8);
	g_assert_true(v.closed);
	g_assert_cmpuint(v.open_edges, ==, 0);
	g_assert_cmpuint(v.nonmanifold_edges, ==, 0);
	g_assert_cmpuint(v.inconsistent_edges, ==, 0);
	g_assert_cmpuint(v.components, ==, 1);
	g_assert_true(v.has_volume);
	umb_assert_abs(v.area_m2, 6.0, 1e-14, "cube area");
	umb_assert_abs(v.volume_m3, 1.0, 1e-14, "cube volume");
	for (int i = 0; i < 3; i++) {
		umb_assert_abs(v.centroid_m[i], 0.5, 1e-14, "cube centroid");
		umb_assert_abs(v.center_of_volume_m[i], 0.5, 1e-14, "cube centre of volume");
		umb_assert_abs(v.bbox_min_m[i], 0.0, 0, "bbox min");
		umb_assert_abs(v.bbox_max_m[i], 1.0, 0, "bbox max");
	}
	g_assert_false(umb_validation_has_problems(&v));
	umb_validation_finish(&v);
	umb_mesh_free(m);
	g_test_message("VALIDATION|mesh validation|unit cube: area 6, volume 1, centre 0.5 (exact)|3|0|1e-14|m^3");
}

/* The satellite: area 16.24 m^2, volume 1.58 m^3, centre of volume at the
 * origin by symmetry, 3 components (bus and two arrays), per-material areas
 * from the box dimensions.  Float storage of 0.6, 2.6, 0.01, 0.75 in assimp:
 * 1e-7 relative. */
static void test_sat(void)
{
	struct umb_mesh *m = load("meshes/generated/sat.obj", NULL);
	struct umb_validation v;
	double worst = 0;

	validate(m, NULL, NULL, &v);
	g_assert_true(v.closed);
	g_assert_cmpuint(v.components, ==, 3);
	g_assert_cmpuint(v.components_by_vertex, ==, 3);
	g_assert_cmpuint(v.inconsistent_edges, ==, 0);
	umb_assert_rel(v.area_m2, 16.24, 1e-7, "sat area");
	umb_assert_rel(v.volume_m3, 1.58, 1e-7, "sat volume");
	worst = fmax(fabs(v.area_m2 - 16.24) / 16.24, fabs(v.volume_m3 - 1.58) / 1.58);
	for (int i = 0; i < 3; i++) {
		umb_assert_abs(v.center_of_volume_m[i], 0.0, 1e-7, "sat centre of volume");
		umb_assert_abs(v.centroid_m[i], 0.0, 1e-7, "sat centroid");
	}
	umb_assert_abs(v.bbox_min_m[1], -2.6, 1e-7, "bbox y min");
	umb_assert_abs(v.bbox_max_m[2], 0.75, 0, "bbox z max");
	g_assert_cmpuint(mat(&v, "bus_mli")->facets, ==, 10);
	umb_assert_rel(mat(&v, "bus_mli")->area_m2, 7.0, 1e-7, "bus_mli area");
	umb_assert_rel(mat(&v, "radiator")->area_m2, 1.0, 1e-7, "radiator area");
	g_assert_cmpuint(mat(&v, "solar_cell")->facets, ==, 4);
	umb_assert_rel(mat(&v, "solar_cell")->area_m2, 4.0, 1e-7, "solar cell area");
	umb_assert_rel(mat(&v, "array_back")->area_m2, 4.24, 1e-7, "array back area");
	g_test_message("VALIDATION|mesh validation|sat: area 16.24 m^2, volume 1.58 m^3 (exact geometry)|2|%.3g|1e-7|rel",
		       worst);
	umb_validation_finish(&v);
	umb_mesh_free(m);
}

/* A box without its +z face: 4 open edges, no volume. */
static void test_open(void)
{
	struct umb_mesh *m = load("meshes/generated/box_open.obj", NULL);
	struct umb_validation v;

	validate(m, NULL, NULL, &v);
	g_assert_false(v.closed);
	g_assert_cmpuint(v.open_edges, ==, 4);
	g_assert_false(v.has_volume);
	g_assert_true(isnan(v.volume_m3));
	g_assert_true(umb_validation_has_problems(&v));
	umb_assert_abs(v.area_m2, 5.0, 1e-14, "open box area");
	umb_validation_finish(&v);
	umb_mesh_free(m);

	m = load("meshes/generated/plate_shadow.obj", NULL);
	validate(m, NULL, NULL, &v);
	g_assert_cmpuint(v.components, ==, 2);
	g_assert_cmpuint(v.open_edges, ==, 8);
	umb_assert_abs(v.area_m2, 5.0, 1e-14, "plates area 4 + 1");
	umb_validation_finish(&v);
	umb_mesh_free(m);
}

/* One face flipped: still closed, its 4 border edges are inconsistent, the
 * edge map says which neighbours disagree. */
static void test_flipped(void)
{
	struct umb_mesh *m = load("meshes/generated/sat_flipped.obj", NULL);
	struct umb_mesh_edges *e = NULL;
	struct umb_validation v;
	size_t disagree = 0;

	validate(m, NULL, NULL, &v);
	g_assert_true(v.closed);
	g_assert_cmpuint(v.inconsistent_edges, ==, 4);
	g_assert_false(v.has_volume);
	umb_validation_finish(&v);

	g_assert_cmpint(umb_mesh_edges_build(m, &e, NULL), ==, UMB_OK);
	g_assert_cmpuint(e->n_components, ==, 3);
	for (size_t k = 0; k < m->n_facets; k++)
		for (int c = 0; c < 3; c++) {
			int64_t nb = e->neighbour[3 * k + c];
			g_assert_cmpint(nb, >=, 0);
			g_assert_cmpuint(e->uses[3 * k + c], ==, 2);
			/* symmetric: the neighbour sees k across the same edge */
			int back = 0;
			for (int d = 0; d < 3; d++)
				back |= e->neighbour[3 * nb + d] == (int64_t)k &&
					e->opposite[3 * nb + d] == e->opposite[3 * k + c];
			g_assert_true(back);
			if (!e->opposite[3 * k + c]) {
				disagree++;
				/* one side of each bad edge is a flipped facet (2 or 3) */
				g_assert_true(k == 2 || k == 3 || nb == 2 || nb == 3);
			}
		}
	g_assert_cmpuint(disagree, ==, 8); /* 4 edges seen from both sides */
	g_assert_cmpuint(e->component[0], ==, 0);
	g_assert_cmpuint(e->component[12], ==, 1);
	g_assert_cmpuint(e->component[35], ==, 2);
	umb_mesh_edges_free(e);
	umb_mesh_free(m);
}

/* Small hand-made meshes: a regular-ish tetrahedron (V = 1/6, centre 1/4),
 * a far-off translated cube (volume must not suffer from the offset), a
 * non-manifold fan and two triangles touching at one vertex. */
static void test_small(void)
{
	static const double tv[] = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1 };
	static const uint32_t tt[] = { 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3 };
	static const double fv[] = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1 };
	static const uint32_t ft[] = { 0, 1, 2, 1, 0, 3, 0, 1, 4 };
	static const double bv[] = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 2, 0, 0, 2, 1, 0 };
	static const uint32_t bt[] = { 0, 1, 2, 1, 3, 4 };
	struct umb_mesh *m = NULL, *c = NULL;
	struct umb_validation v;
	double far = 1e6;

	g_assert_cmpint(umb_mesh_new_from_arrays(tv, 4, tt, 4, NULL, NULL, 0, &m, NULL), ==, UMB_OK);
	validate(m, NULL, NULL, &v);
	g_assert_true(v.has_volume);
	umb_assert_abs(v.volume_m3, 1.0 / 6.0, 1e-15, "tetrahedron volume");
	for (int i = 0; i < 3; i++)
		umb_assert_abs(v.center_of_volume_m[i], 0.25, 1e-15, "tetrahedron centre");
	umb_assert_abs(v.area_m2, 1.5 + sqrt(3.0) / 2.0, 1e-15, "tetrahedron area");
	umb_validation_finish(&v);
	umb_mesh_free(m);

	c = load("meshes/generated/cube.obj", NULL);
	for (size_t i = 0; i < c->n_vertices; i++)
		c->vertices[3 * i] += far;
	umb_mesh_update_geometry(c);
	validate(c, NULL, NULL, &v);
	/* 1e6 m offset: coordinates keep ~1e-10 m; the volume about the box
	 * centre stays exact to ~1e-9 */
	umb_assert_abs(v.volume_m3, 1.0, 1e-9, "offset cube volume");
	umb_assert_abs(v.center_of_volume_m[0], far + 0.5, 1e-9, "offset cube centre");
	umb_validation_finish(&v);
	umb_mesh_free(c);

	g_assert_cmpint(umb_mesh_new_from_arrays(fv, 5, ft, 3, NULL, NULL, 0, &m, NULL), ==, UMB_OK);
	validate(m, NULL, NULL, &v);
	g_assert_cmpuint(v.nonmanifold_edges, ==, 1);
	g_assert_false(v.closed);
	g_assert_cmpuint(v.components, ==, 1);
	umb_validation_finish(&v);
	umb_mesh_free(m);

	g_assert_cmpint(umb_mesh_new_from_arrays(bv, 5, bt, 2, NULL, NULL, 0, &m, NULL), ==, UMB_OK);
	validate(m, NULL, NULL, &v);
	g_assert_cmpuint(v.components, ==, 2);
	g_assert_cmpuint(v.components_by_vertex, ==, 1);
	g_assert_cmpuint(v.open_edges, ==, 6);
	umb_validation_finish(&v);
	umb_mesh_free(m);
}

/* Load statistics and material matching flow into the report. */
static void test_stats_and_materials(void)
{
	struct umb_mesh_load_stats st;
	struct umb_mesh *m = load("meshes/generated/degenerate.obj", &st);
	struct umb_validation v;
	uint8_t *matched = g_new0(uint8_t, m->n_facets);

	matched[0] = 1;
	validate(m, &st, matched, &v);
	g_assert_cmpuint(v.degenerate, ==, 2);
	g_assert_cmpuint(v.first_degenerate, ==, 12);
	g_assert_cmpuint(v.duplicate, ==, 1);
	g_assert_cmpuint(v.unmatched_facets, ==, 11);
	g_assert_true(v.materials_checked);
	g_assert_true(v.closed);
	g_assert_true(umb_validation_has_problems(&v));
	umb_validation_finish(&v);
	g_free(matched);
	umb_mesh_free(m);
}

/* Every real model validates; the numbers go to the log for the report. */
static void test_nasa42(void)
{
	static const char *const files[] = {
		"meshes/nasa42/Cubesat_1U.obj", "meshes/nasa42/Cubesat_3U.obj",
		"meshes/nasa42/Cubesat_6U.obj", "meshes/nasa42/Kepler.obj", "meshes/nasa42/HST.obj",
		"meshes/nasa42/ISS_SimpleMainBody.obj",
	};
	for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
		struct umb_mesh_load_stats st;
		struct umb_mesh *m = load(files[i], &st);
		struct umb_validation v;
		validate(m, &st, NULL, &v);
		g_test_message("%s: %zu facets, area %.4g m^2, %s, %zu open, %zu non-manifold, "
			       "%zu inconsistent edges, %zu components (%zu by vertex), volume %.4g m^3",
			       files[i], v.facets, v.area_m2, v.closed ? "closed" : "open", v.open_edges,
			       v.nonmanifold_edges, v.inconsistent_edges, v.components,
			       v.components_by_vertex, v.volume_m3);
		g_assert_cmpuint(v.facets, ==, m->n_facets);
		g_assert_cmpfloat(v.area_m2, >, 0);
		umb_validation_finish(&v);
		umb_mesh_free(m);
	}
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/validate/cube", test_cube);
	g_test_add_func("/validate/sat", test_sat);
	g_test_add_func("/validate/open", test_open);
	g_test_add_func("/validate/flipped-edges", test_flipped);
	g_test_add_func("/validate/small", test_small);
	g_test_add_func("/validate/stats-materials", test_stats_and_materials);
	g_test_add_func("/validate/nasa42", test_nasa42);
	return g_test_run();
}
