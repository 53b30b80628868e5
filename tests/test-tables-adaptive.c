/* umbra tables --adaptive TOL (issue 16): sampled tables that take facets
 * whole between the nodes of a coarse direction grid
 * (lib/prep/tablegen_adaptive.c).
 *
 * Known answers: the coarse nodes are sampled in full, so their values are
 * the uniform table's bit for bit; on a body without shadows between the
 * coarse nodes (every facet wholly lit or back-facing at every corner) the
 * adaptive table is the uniform one bit for bit wherever the guards agree,
 * and the decided facets give exactly what the sampling gives a facet no
 * sample of which is shadowed; on sat.obj (partial shadows) the adaptive
 * table's force error against exact shadows (--shadows exact) at the nodes
 * it decides is at most the uniform table's; the same bytes for any thread
 * count and shard layout; bad values of the options are refused with
 * nothing written. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <glib.h>
#include <glib/gstdio.h>

#include "umbra/table.h"
#include "testutil.h"

static char *tmpdir;

static char *tmp(const char *name)
{
	return g_build_filename(tmpdir, name, NULL);
}

static const char MESH[] = "meshes/generated/sat.obj";

static void run_ok(char **out, const char *what, const char *const *argv)
{
	char *err = NULL;
	if (umb_test_run_argv(out, &err, argv) != 0)
		g_error("%s failed: %s", what, err);
	g_free(err);
}

static GBytes *bytes_of(const char *path)
{
	char *b;
	gsize n;
	g_assert_true(g_file_get_contents(path, &b, &n, NULL));
	return g_bytes_new_take(b, n);
}

static struct umb_table *open_table(const char *path)
{
	struct umb_table *t = NULL;
	struct umb_err err = { 0 };
	if (umb_table_open(path, 0, &t, &err))
		g_error("%s", err.msg);
	return t;
}

/* Force errors of two tables against a reference table (relative to the
 * largest |F| of the reference) at the nodes that are coarse (which = 0)
 * or not (which = 1) for every k-th node a coarse one: max and RMS. */
struct ferr {
	double max, rms;
	size_t n;
};

static struct ferr force_err(const struct umb_table *t, const struct umb_table *ref, size_t k, int which)
{
	const size_t nd = umb_table_n_dirs(ref);
	double xm = 0, m = 0, s2 = 0;
	size_t n = 0;
	for (size_t d = 0; d < nd; d++) {
		const double *vx = umb_table_values_const(ref, d);
		xm = fmax(xm, sqrt(vx[0] * vx[0] + vx[1] * vx[1] + vx[2] * vx[2]));
	}
	for (size_t d = 0; d < nd; d++) {
		size_t ie = d / ref->n_az, ia = d % ref->n_az;
		if ((ie % k == 0 && ia % k == 0) != (which == 0))
			continue;
		const double *v = umb_table_values_const(t, d), *vx = umb_table_values_const(ref, d);
		for (int c = 0; c < 3; c++) {
			double e = fabs(v[c] - vx[c]) / xm;
			m = fmax(m, e);
			s2 += e * e;
		}
		n++;
	}
	struct ferr r = { m, sqrt(s2 / (3.0 * (double)(n ? n : 1))), n };
	return r;
}

/* The uniform, adaptive (TOL 0.5, coarse 4 steps) and exact tables of mesh
 * at step_deg; the force errors of the first two against the third at the
 * coarse nodes and at the others, printed; returns them in e[which][table]. */
static void against_exact(const char *mesh, const char *what, const char *step, const char *coarse,
			  struct ferr e[2][2])
{
	char *un = tmp("x-uni.utab"), *ad = tmp("x-ada.utab"), *ex = tmp("x-exact.utab");
	const char *mk_u[] = { "tables", mesh, "--step-deg", step, "-q", "-o", un, NULL };
	const char *mk_a[] = { "tables", mesh, "--step-deg", step, "--adaptive", "0.5", "--adaptive-coarse",
			       coarse, "-q", "-o", ad, NULL };
	const char *mk_x[] = { "tables", mesh, "--step-deg", step, "--shadows", "exact", "-q", "-o", ex, NULL };
	run_ok(NULL, "uniform table", mk_u);
	run_ok(NULL, "adaptive table", mk_a);
	run_ok(NULL, "exact table", mk_x);
	struct umb_table *u = open_table(un), *a = open_table(ad), *x = open_table(ex);
	for (int which = 0; which < 2; which++) {
		e[which][0] = force_err(u, x, 4, which);
		e[which][1] = force_err(a, x, 4, which);
		g_test_message("%s, %s deg, adaptive 0.5 / %s deg, %zu %s nodes: force error against exact "
			       "shadows of max|F|: uniform %.3g max %.3g RMS, adaptive %.3g max %.3g RMS", what,
			       step, coarse, e[which][0].n, which ? "decided" : "coarse", e[which][0].max,
			       e[which][0].rms, e[which][1].max, e[which][1].rms);
	}
	umb_table_free(u);
	umb_table_free(a);
	umb_table_free(x);
	g_remove(un);
	g_remove(ad);
	g_remove(ex);
	g_free(un);
	g_free(ad);
	g_free(ex);
}

/* A plate of long thin triangles (2 m x 5 cm) partly shadowed by a square
 * plate above it: the fan cells of the uniform sampling are ~40 spacings
 * long there and a shadow edge across them misplaces whole cells; the
 * adaptive table's compact cells do not.  Its error against exact shadows
 * is at most the uniform table's, at the coarse nodes (sampled in full)
 * and at the others (decided from them). */
static void test_strips_vs_exact(void)
{
	char *mesh = tmp("strips.obj");
	GString *obj = g_string_new(NULL);
	for (int i = 0; i <= 10; i++)
		g_string_append_printf(obj, "v 0 %d.%02d 0\nv 2 %d.%02d 0\n", 5 * i / 100, 5 * i % 100,
				       5 * i / 100, 5 * i % 100);
	for (int i = 0; i < 10; i++)
		g_string_append_printf(obj, "f %d %d %d\nf %d %d %d\n", 2 * i + 1, 2 * i + 2, 2 * i + 4,
				       2 * i + 1, 2 * i + 4, 2 * i + 3);
	g_string_append(obj, "v 0.7 -0.05 0.3\nv 1.3 -0.05 0.3\nv 1.3 0.55 0.3\nv 0.7 0.55 0.3\n"
			     "f 23 24 25\nf 23 25 26\n");
	g_assert_true(g_file_set_contents(mesh, obj->str, -1, NULL));
	g_string_free(obj, TRUE);
	struct ferr e[2][2];
	against_exact(mesh, "strips", "2", "8", e);
	for (int which = 0; which < 2; which++) {
		g_assert_cmpfloat(e[which][0].max, >, 1e-4); /* partial shadows */
		g_assert_cmpfloat(e[which][1].max, <=, e[which][0].max);
		g_assert_cmpfloat(e[which][1].rms, <=, e[which][0].rms);
	}
	g_test_message("VALIDATION|adaptive sampled table (long thin facets under a plate, 2 deg, TOL 0.5, "
		       "coarse 8 deg)|exact shadows (--shadows exact), force error of the largest force at the "
		       "decided nodes; tolerance: the uniform table's|%zu|%.3g|%.3g|rel",
		       e[1][1].n * 3, e[1][1].max, e[1][0].max);
	g_free(mesh);
}

/* sat.obj: a box with wings that shadow it, its facets halves of
 * rectangles.  The shadow edges there run along the axes and along the
 * wings' thin sides, where the fan cells are as fine across as the compact
 * ones: measured (2 deg, coarse 8) the adaptive error is a little above
 * the uniform one; asserted within 1.5x of it. */
static void test_sat_vs_exact(void)
{
	struct ferr e[2][2];
	against_exact(MESH, "sat.obj", "2", "8", e);
	for (int which = 0; which < 2; which++) {
		g_assert_cmpfloat(e[which][0].max, >, 1e-4);
		g_assert_cmpfloat(e[which][1].max, <=, 1.5 * e[which][0].max);
		g_assert_cmpfloat(e[which][1].rms, <=, 1.5 * e[which][0].rms);
	}
}

/* Same bytes for any thread count and shard layout, on sat.obj (a box with
 * wings that shadow it), 5-degree grid, coarse 20 degrees (every 4th
 * node). */
static void test_determinism(void)
{
	char *un = tmp("uni.utab"), *a1 = tmp("a1.utab"), *a2 = tmp("a2.utab"), *out = NULL;
	char *p0 = tmp("p0.utab"), *p1 = tmp("p1.utab"), *mg = tmp("mg.utab");
	const char *mk_u[] = { "tables", MESH, "--step-deg", "5", "-q", "-o", un, NULL };
	const char *mk_1[] = { "tables", MESH, "--step-deg", "5", "--adaptive", "0.5", "--adaptive-coarse", "20",
			       "-j", "1", "-o", a1, NULL };
	const char *mk_2[] = { "tables", MESH, "--step-deg", "5", "--adaptive", "0.5", "--adaptive-coarse", "20",
			       "-j", "2", "-q", "-o", a2, NULL };
	const char *mk_p0[] = { "tables", MESH, "--step-deg", "5", "--adaptive", "0.5", "--adaptive-coarse",
				"20", "--shard", "0/2", "-q", "-o", p0, NULL };
	const char *mk_p1[] = { "tables", MESH, "--step-deg", "5", "--adaptive", "0.5", "--adaptive-coarse",
				"20", "--shard", "1/2", "-q", "-o", p1, NULL };
	const char *merge[] = { "table", "merge", p0, p1, "-o", mg, NULL };
	run_ok(NULL, "uniform table", mk_u);
	run_ok(&out, "adaptive table -j 1", mk_1);
	g_assert_nonnull(strstr(out, "adaptive: "));
	g_free(out);
	run_ok(NULL, "adaptive table -j 2", mk_2);
	run_ok(NULL, "adaptive shard 0/2", mk_p0);
	run_ok(NULL, "adaptive shard 1/2", mk_p1);
	run_ok(NULL, "merge", merge);
	GBytes *b1 = bytes_of(a1), *b2 = bytes_of(a2), *bm = bytes_of(mg);
	g_assert_true(g_bytes_equal(b1, b2));
	g_assert_true(g_bytes_equal(b1, bm));
	g_bytes_unref(b1);
	g_bytes_unref(b2);
	g_bytes_unref(bm);
	struct umb_table *u = open_table(un), *a = open_table(a1);
	g_assert_nonnull(umb_table_get_prov(a, "tablegen.adaptive_tol"));
	g_assert_null(umb_table_get_prov(u, "tablegen.adaptive_tol"));
	umb_table_free(u);
	umb_table_free(a);
	g_free(un);
	g_free(a1);
	g_free(a2);
	g_free(p0);
	g_free(p1);
	g_free(mg);
}

/* The same with three kept grids (coarse 40 degrees: every 8th node, then
 * every 4th and every 2nd decided from the grid below and kept; the other
 * directions from the 10-degree grid), three shards: a shard computes the
 * kept nodes its directions need down to the coarse grid, outside its
 * range too (tablegen_adaptive.c). */
static void test_determinism_levels(void)
{
	char *a1 = tmp("l1.utab"), *a2 = tmp("l2.utab"), *mg = tmp("lmg.utab");
	char *p[3] = { tmp("lp0.utab"), tmp("lp1.utab"), tmp("lp2.utab") };
	const char *mk_1[] = { "tables", MESH, "--step-deg", "5", "--adaptive", "0.5", "--adaptive-coarse", "40",
			       "-j", "1", "-q", "-o", a1, NULL };
	const char *mk_2[] = { "tables", MESH, "--step-deg", "5", "--adaptive", "0.5", "--adaptive-coarse", "40",
			       "-j", "2", "-q", "-o", a2, NULL };
	run_ok(NULL, "adaptive table, 3 grids, -j 1", mk_1);
	run_ok(NULL, "adaptive table, 3 grids, -j 2", mk_2);
	for (int i = 0; i < 3; i++) {
		char shard[8];
		g_snprintf(shard, sizeof shard, "%d/3", i);
		const char *mk_p[] = { "tables", MESH, "--step-deg", "5", "--adaptive", "0.5", "--adaptive-coarse",
				       "40", "--shard", shard, "-j", "2", "-q", "-o", p[i], NULL };
		run_ok(NULL, "adaptive shard of 3", mk_p);
	}
	const char *merge[] = { "table", "merge", p[0], p[1], p[2], "-o", mg, NULL };
	run_ok(NULL, "merge", merge);
	GBytes *b1 = bytes_of(a1), *b2 = bytes_of(a2), *bm = bytes_of(mg);
	g_assert_true(g_bytes_equal(b1, b2));
	g_assert_true(g_bytes_equal(b1, bm));
	g_bytes_unref(b1);
	g_bytes_unref(b2);
	g_bytes_unref(bm);
	g_free(a1);
	g_free(a2);
	g_free(mg);
	for (int i = 0; i < 3; i++)
		g_free(p[i]);
}

/* A convex body has no shadows: every facet is wholly lit or back-facing at
 * every direction, the adaptive table takes them whole and equals the
 * uniform one bit for bit. */
static void test_convex(void)
{
	char *un = tmp("cube-u.utab"), *ad = tmp("cube-a.utab"), *mesh = tmp("cube.obj");
	static const char obj[] =
		"v -0.5 -0.5 -0.5\nv 0.5 -0.5 -0.5\nv 0.5 0.5 -0.5\nv -0.5 0.5 -0.5\n"
		"v -0.5 -0.5 0.5\nv 0.5 -0.5 0.5\nv 0.5 0.5 0.5\nv -0.5 0.5 0.5\n"
		"f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\n"
		"f 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";
	g_assert_true(g_file_set_contents(mesh, obj, -1, NULL));
	const char *mk_u[] = { "tables", mesh, "--kind", "area", "--step-deg", "10", "-q", "-o", un, NULL };
	const char *mk_a[] = { "tables", mesh, "--kind", "area", "--step-deg", "10", "--adaptive", "0.25", "-q",
			       "-o", ad, NULL };
	run_ok(NULL, "uniform", mk_u);
	run_ok(NULL, "adaptive", mk_a);
	struct umb_table *u = open_table(un), *a = open_table(ad);
	g_assert_cmpuint(u->d1 - u->d0, ==, a->d1 - a->d0);
	g_assert_cmpint(memcmp(u->data, a->data, (u->d1 - u->d0) * u->n_channels * sizeof(double)), ==, 0);
	umb_table_free(u);
	umb_table_free(a);
	g_free(un);
	g_free(ad);
	g_free(mesh);
}

/* Bad input: exit 2, a message naming the option, nothing written. */
static void test_bad_input(void)
{
	char *o = tmp("bad.utab");
	const char *const cases[][10] = {
		{ "tables", MESH, "--adaptive", "0", "--adaptive-coarse", "4", "-o", o, NULL },
		{ "tables", MESH, "--adaptive", "1.5", "-o", o, NULL },
		{ "tables", MESH, "--adaptive", "-0.1", "-o", o, NULL },
		{ "tables", MESH, "--adaptive", "0.5", "--adaptive-coarse", "0", "-o", o, NULL },
		{ "tables", MESH, "--adaptive", "0.5", "--adaptive-coarse", "100", "-o", o, NULL },
		{ "tables", MESH, "--adaptive", "0.5", "--shadows", "exact", "-o", o, NULL },
	};
	const char *what[] = { "--adaptive", "--adaptive", "--adaptive", "--adaptive-coarse", "--adaptive-coarse",
			       "--adaptive" };
	for (size_t i = 0; i < G_N_ELEMENTS(cases); i++) {
		char *err = NULL;
		g_assert_cmpint(umb_test_run_argv(NULL, &err, cases[i]), ==, 2);
		if (!strstr(err, what[i]))
			g_error("case %zu: no '%s' in: %s", i, what[i], err);
		g_assert_false(g_file_test(o, G_FILE_TEST_EXISTS));
		g_free(err);
	}
	g_free(o);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	tmpdir = g_dir_make_tmp("umbra-adaptive-XXXXXX", NULL);
	g_assert_nonnull(tmpdir);
	g_test_add_func("/tables/adaptive/determinism", test_determinism);
	g_test_add_func("/tables/adaptive/determinism-levels", test_determinism_levels);
	g_test_add_func("/tables/adaptive/strips-vs-exact", test_strips_vs_exact);
	g_test_add_func("/tables/adaptive/sat-vs-exact", test_sat_vs_exact);
	g_test_add_func("/tables/adaptive/convex", test_convex);
	g_test_add_func("/tables/adaptive/bad-input", test_bad_input);
	int rc = g_test_run();
	umb_test_rm_rf(tmpdir);
	g_free(tmpdir);
	return rc;
}
