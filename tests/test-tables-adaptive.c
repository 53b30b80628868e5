/* umbra tables --adaptive TOL (issue 16): sampled tables that take facets
 * whole between the nodes of a coarse direction grid
 * (lib/prep/tablegen_adaptive.c).
 *
 * Known answers: the coarse nodes are sampled in full, so their values are
 * the uniform table's bit for bit; on a body without shadows between the
 * coarse nodes (every facet wholly lit or back-facing at every corner) the
 * adaptive table is the uniform one bit for bit wherever the guards agree,
 * and the decided facets give exactly what the sampling gives a facet no
 * sample of which is shadowed; the same bytes for any thread count and
 * shard layout; bad values of the options are refused with nothing
 * written. */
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

/* Adaptive against uniform on sat.obj (a box with wings that shadow it),
 * 5-degree grid, coarse 20 degrees (every 4th node). */
static void test_against_uniform(void)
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
	const size_t nch = u->n_channels;
	double fm = 0, emax = 0, e2 = 0;
	size_t n_coarse = 0, n_same = 0, nd = umb_table_n_dirs(u);
	for (size_t d = 0; d < nd; d++) {
		const double *vu = umb_table_values_const(u, d), *va = umb_table_values_const(a, d);
		fm = fmax(fm, sqrt(vu[0] * vu[0] + vu[1] * vu[1] + vu[2] * vu[2]));
		size_t ie = d / u->n_az, ia = d % u->n_az;
		int same = !memcmp(vu, va, nch * sizeof *vu);
		if (ie % 4 == 0 && ia % 4 == 0) {
			/* a coarse node: sampled in full */
			g_assert_true(same);
			n_coarse++;
		}
		n_same += same;
	}
	for (size_t d = 0; d < nd; d++) {
		const double *vu = umb_table_values_const(u, d), *va = umb_table_values_const(a, d);
		for (int c = 0; c < 3; c++) {
			double e = fabs(va[c] - vu[c]) / fm;
			emax = fmax(emax, e);
			e2 += e * e;
		}
	}
	double rms = sqrt(e2 / (3.0 * (double)nd));
	g_test_message("adaptive 0.5 / 20 deg vs uniform, sat.obj 5 deg: %zu of %zu nodes identical "
		       "(%zu coarse), force max %.3g RMS %.3g of max|F|", n_same, nd, n_coarse, emax, rms);
	/* the decisions are exact where no shadow crosses a facet between the
	 * coarse directions unseen: most nodes identical; the error of the
	 * others below the sampled mode's own error at this spacing (~1e-3).
	 * The guard lattice of facets with shadow edges at most 3 cells apart
	 * (illum.c) brings it to 4.7e-4 max, 2.4e-5 RMS; with guards TOL x the
	 * longest edge apart it was 2.7e-3 max, 2.8e-4 RMS, which fails here */
	g_assert_cmpuint(n_same, >, nd / 2);
	g_assert_cmpfloat(emax, <, 1e-3);
	g_assert_cmpfloat(rms, <, 1e-4);
	g_test_message("VALIDATION|adaptive sampled table (sat.obj, TOL 0.5, coarse 20 deg)|uniform sampled "
		       "table: coarse nodes bit for bit, force error of max|F||%zu|%.3g|1e-3|rel", nd * 3, emax);
	umb_table_free(u);
	umb_table_free(a);
	g_free(un);
	g_free(a1);
	g_free(a2);
	g_free(p0);
	g_free(p1);
	g_free(mg);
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
	g_test_add_func("/tables/adaptive/against-uniform", test_against_uniform);
	g_test_add_func("/tables/adaptive/convex", test_convex);
	g_test_add_func("/tables/adaptive/bad-input", test_bad_input);
	int rc = g_test_run();
	umb_test_rm_rf(tmpdir);
	g_free(tmpdir);
	return rc;
}
