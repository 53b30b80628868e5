/* Tests of the Embree scene: build, closest hit, occlusion, ray offset. */
#include <float.h>
#include <glib.h>
#include <math.h>
#include <string.h>

#include "testmesh.h"
#include "testutil.h"
#include "umbra/scene.h"
#include "umbra/vecmath.h"

static struct umb_mesh *unit_cube(double shift)
{
	struct tm_build b;
	double lo[3] = { shift - 0.5, shift - 0.5, shift - 0.5 };
	double hi[3] = { shift + 0.5, shift + 0.5, shift + 0.5 };
	tm_init(&b);
	tm_box(&b, lo, hi, 0);
	struct umb_mesh *m = tm_mesh(&b, NULL, 0);
	tm_clear(&b);
	return m;
}

/* The box helper winds every face outwards: the normals are the face axes. */
static void test_cube_normals(void)
{
	struct umb_mesh *m = unit_cube(0.0);
	g_assert_cmpuint(m->n_facets, ==, 12);
	for (size_t f = 0; f < 12; f++) {
		const double *n = m->normals + 3 * f;
		const double *ax = (const double[6][3]){ { 1, 0, 0 }, { -1, 0, 0 }, { 0, 1, 0 },
							 { 0, -1, 0 }, { 0, 0, 1 }, { 0, 0, -1 } }[f / 2];
		umb_assert_abs(umb_v3_dot(n, ax), 1.0, 1e-15, "cube face normal");
		umb_assert_abs(m->areas[f], 0.5, 1e-15, "cube triangle area");
	}
	umb_mesh_free(m);
}

/* Known answer: a ray from (-2, 0.1, 0.2) along +x enters the unit cube
 * centred at the origin through x = -0.5 at t = 1.5.  Tolerance: Embree
 * computes t in float from coordinates of order 1: a few 1e-7. */
static void test_intersect_known(void)
{
	struct umb_mesh *m = unit_cube(0.0);
	struct umb_scene *s = NULL;
	struct umb_err err = { 0 };
	double org[3] = { -2, 0.1, 0.2 }, dir[3] = { 1, 0, 0 }, t = -1;
	double worst = 0;

	g_assert_cmpint(umb_scene_new(m, &s, &err), ==, UMB_OK);
	g_assert_true(umb_scene_mesh(s) == m);
	long f = umb_scene_intersect(s, org, dir, 0, INFINITY, &t);
	g_assert_cmpint(f, >=, 0);
	umb_assert_abs(m->normals[3 * f], -1.0, 0, "hit facet is on the -X face");
	umb_assert_abs(t, 1.5, 1e-6, "hit distance");
	worst = fmax(worst, fabs(t - 1.5));
	/* from inside, along -z: leaves through z = -0.5 at t = 0.7 */
	double org2[3] = { 0.1, -0.3, 0.2 }, dir2[3] = { 0, 0, -2 };
	f = umb_scene_intersect(s, org2, dir2, 0, INFINITY, &t);
	g_assert_cmpint(f, >=, 0);
	umb_assert_abs(m->normals[3 * f + 2], -1.0, 0, "hit facet is on the -Z face");
	umb_assert_abs(t, 0.35, 1e-6, "hit distance in units of |dir|");
	worst = fmax(worst, fabs(t - 0.35));
	/* a miss, and tfar shorter than the hit */
	double up[3] = { 0, 0, 1 };
	g_assert_cmpint(umb_scene_intersect(s, org, up, 0, INFINITY, NULL), ==, -1);
	g_assert_cmpint(umb_scene_intersect(s, org, dir, 0, 1.4, NULL), ==, -1);
	g_assert_true(umb_scene_occluded(s, org, dir, 0, INFINITY));
	g_assert_false(umb_scene_occluded(s, org, dir, 0, 1.4));
	g_assert_false(umb_scene_occluded(s, org, up, 0, INFINITY));
	g_test_message("VALIDATION|Embree scene|analytic ray-cube distances|2|%.2g|1e-6|m", worst);
	umb_scene_free(s);
	umb_mesh_free(m);
}

/* The offset is derived from the model size: it scales with the model, is a
 * few 1e-6 of the diagonal, and does not grow with the distance of the model
 * from the body origin (float coordinates are stored about the box centre). */
static void test_epsilon_scales(void)
{
	struct umb_mesh *m1 = unit_cube(0.0), *m2 = unit_cube(1e4);
	struct umb_scene *s1 = NULL, *s2 = NULL;
	struct tm_build b;
	double lo[3] = { -500, -500, -500 }, hi[3] = { 500, 500, 500 };

	tm_init(&b);
	tm_box(&b, lo, hi, 0);
	struct umb_mesh *m3 = tm_mesh(&b, NULL, 0);
	struct umb_scene *s3 = NULL;
	tm_clear(&b);
	g_assert_cmpint(umb_scene_new(m1, &s1, NULL), ==, UMB_OK);
	g_assert_cmpint(umb_scene_new(m2, &s2, NULL), ==, UMB_OK);
	g_assert_cmpint(umb_scene_new(m3, &s3, NULL), ==, UMB_OK);
	double e1 = umb_scene_epsilon(s1), d1 = umb_scene_size(s1);
	umb_assert_rel(d1, sqrt(3.0), 1e-15, "cube diagonal");
	g_assert_cmpfloat(e1 / d1, >, 1e-6);
	g_assert_cmpfloat(e1 / d1, <, 1e-5);
	umb_assert_rel(umb_scene_epsilon(s2), e1, 1e-9, "offset independent of position");
	umb_assert_rel(umb_scene_epsilon(s3), 1000 * e1, 1e-9, "offset scales with size");

	/* far from the origin, a ray leaving a face by the offset does not hit it */
	double n[3] = { 0, 0, 1 };
	for (int i = 0; i < 50; i++) {
		double p[3] = { 1e4 - 0.49 + 0.0196 * i, 1e4 + 0.3 - 0.012 * i, 1e4 + 0.5 };
		double org[3], dir[3] = { 0.3, -0.2, 1e-3 };
		umb_v3_axpy(org, p, umb_scene_epsilon(s2), n);
		g_assert_false(umb_scene_occluded(s2, org, dir, 0, INFINITY));
		/* while the same face is found going back into it */
		double back[3] = { 0, 0, -1 }, t;
		long f = umb_scene_intersect(s2, org, back, 0, INFINITY, &t);
		g_assert_cmpint(f, >=, 0);
		umb_assert_abs(m2->normals[3 * f + 2], 1.0, 0, "hit the +Z face");
		umb_assert_abs(t, umb_scene_epsilon(s2), 0.5 * umb_scene_epsilon(s2), "offset distance");
	}
	umb_scene_free(s1);
	umb_scene_free(s2);
	umb_scene_free(s3);
	umb_mesh_free(m1);
	umb_mesh_free(m2);
	umb_mesh_free(m3);
}

static void test_bad_arguments(void)
{
	struct umb_scene *s = (struct umb_scene *)(void *)&s; /* sentinel: must stay */
	struct umb_err err = { 0 };
	g_assert_cmpint(umb_scene_new(NULL, &s, &err), ==, UMB_ERR_INVALID);
	g_assert_true(s == (struct umb_scene *)(void *)&s);
	g_assert_nonnull(strstr(err.msg, "empty"));

	struct umb_mesh *m = unit_cube(0.0);
	s = NULL;
	g_assert_cmpint(umb_scene_new(m, &s, &err), ==, UMB_OK);
	double org[3] = { -2, 0, 0 }, zero[3] = { 0, 0, 0 }, dir[3] = { 1, 0, 0 };
	g_assert_cmpint(umb_scene_intersect(s, org, zero, 0, INFINITY, NULL), ==, -1);
	g_assert_false(umb_scene_occluded(s, org, zero, 0, INFINITY));
	g_assert_cmpint(umb_scene_intersect(s, org, dir, 2, 1, NULL), ==, -1);
	g_assert_cmpint(umb_scene_intersect(s, org, dir, -1, INFINITY, NULL), ==, -1);
	umb_scene_free(s);
	umb_scene_free(NULL);
	umb_mesh_free(m);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/scene/build/cube-normals", test_cube_normals);
	g_test_add_func("/scene/intersect/known", test_intersect_known);
	g_test_add_func("/scene/epsilon/scales", test_epsilon_scales);
	g_test_add_func("/scene/bad-arguments", test_bad_arguments);
	return g_test_run();
}
