/* Tables with extra axes through the executable (issue 16): umbra table
 * check checks every node of a speed_ratio or joint_angle axis, the SPAD
 * export writes one file per node, the HDF5 export gives each channel the
 * extra dimensions with their coordinate variables (read back by xarray).
 *
 * Known answers: a slice of an extra-axis table is bit for bit the table
 * made at that node alone (the speed-ratio slices, and the joint table's
 * angle-0 slice against the static part table: docs/physics.md), so its
 * check must report the same errors, and its SPAD file the same bytes, as
 * the plain table's. */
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

/* Every number after "key": in a JSON text, in order. */
static GArray *json_numbers(const char *json, const char *key)
{
	char *k = g_strdup_printf("\"%s\": ", key);
	GArray *a = g_array_new(FALSE, FALSE, sizeof(double));
	for (const char *p = strstr(json, k); p; p = strstr(p + 1, k)) {
		double v;
		g_assert_cmpint(umb_test_sscanf_c(p + strlen(k), "%lf", &v), ==, 1);
		g_array_append_val(a, v);
	}
	g_free(k);
	return a;
}

/* Values [first, first + n) of a equal those of b from 0 within tol
 * (absolute).  The direct values and the node values are bit-identical;
 * the interpolation of a slice goes through its slice view
 * (umb_table_interp_x), which may round the last bit differently from the
 * plain table's lookup: 1e-12 of the scale (~12 m^2) is 4,000x that. */
static double same_values(const GArray *a, size_t first, const GArray *b, size_t n, double tol,
			  const char *what)
{
	double worst = 0;
	g_assert_cmpuint(a->len, >=, first + n);
	g_assert_cmpuint(b->len, >=, n);
	for (size_t i = 0; i < n; i++)
		if (!(fabs(g_array_index(a, double, first + i) - g_array_index(b, double, i)) <= tol))
			g_error("%s %zu: %.17g != %.17g", what, i, g_array_index(a, double, first + i),
				g_array_index(b, double, i));
		else
			worst = fmax(worst, fabs(g_array_index(a, double, first + i) - g_array_index(b, double, i)));
	return worst;
}

static gboolean same_file(const char *a, const char *b)
{
	char *x, *y;
	gsize nx, ny;
	g_assert_true(g_file_get_contents(a, &x, &nx, NULL));
	g_assert_true(g_file_get_contents(b, &y, &ny, NULL));
	gboolean eq = nx == ny && !memcmp(x, y, nx);
	g_free(x);
	g_free(y);
	return eq;
}

/* The drag tables of the cases: over s = 4, 6, 8, and at s = 6 alone
 * (made once, by whichever case runs first). */
static void make_drag_tables(char **sx, char **s6)
{
	*sx = tmp("sx.utab");
	*s6 = tmp("s6.utab");
	if (g_file_test(*sx, G_FILE_TEST_EXISTS) && g_file_test(*s6, G_FILE_TEST_EXISTS))
		return;
	const char *mk_x[] = { "tables", MESH, "--kind", "drag", "--speed-ratio", "4:2:8", "--step-deg", "30",
			       "--quiet", "-o", *sx, NULL };
	const char *mk_6[] = { "tables", MESH, "--kind", "drag", "--speed-ratio", "6", "--step-deg", "30",
			       "--quiet", "-o", *s6, NULL };
	run_ok(NULL, "umbra tables --speed-ratio 4:2:8", mk_x);
	run_ok(NULL, "umbra tables --speed-ratio 6", mk_6);
}

/* The check of a drag table over s: each node's errors are those of the
 * plain table at that s (7 channels, 3 nodes). */
static void test_check_speed_ratio(void)
{
	char *sx, *s6, *ox = NULL, *o6 = NULL, *txt = NULL;
	make_drag_tables(&sx, &s6);
	const char *ck_x[] = { "table", "check", sx, MESH, "-n", "40", "--json", NULL };
	const char *ck_6[] = { "table", "check", s6, MESH, "-n", "40", "--json", NULL };
	const char *ck_t[] = { "table", "check", sx, MESH, "-n", "40", NULL };
	run_ok(&ox, "table check (speed-ratio axis)", ck_x);
	run_ok(&o6, "table check (s = 6)", ck_6);
	run_ok(&txt, "table check (text)", ck_t);
	g_assert_nonnull(strstr(ox, "\"slices\""));
	g_assert_nonnull(strstr(txt, "at speed_ratio = 6"));
	g_assert_nonnull(strstr(txt, "over all 3 nodes"));
	GArray *sr = json_numbers(ox, "speed_ratio");
	g_assert_cmpuint(sr->len, ==, 3);
	g_assert_cmpfloat(g_array_index(sr, double, 1), ==, 6.0);
	/* channels: the combined list first, then one list per node */
	const char *keys[] = { "max_abs", "rms", "scale", "max_rel" };
	double worst = 0;
	for (size_t k = 0; k < G_N_ELEMENTS(keys); k++) {
		GArray *a = json_numbers(ox, keys[k]), *b = json_numbers(o6, keys[k]);
		g_assert_cmpuint(b->len, ==, 7);
		g_assert_cmpuint(a->len, ==, 4 * 7);
		/* node 1 (s = 6) */
		worst = fmax(worst, same_values(a, 7 + 7, b, 7, k == 2 ? 0.0 : 1e-11, keys[k]));
		g_array_free(a, TRUE);
		g_array_free(b, TRUE);
	}
	/* the combined max_abs is the largest over the nodes */
	GArray *m = json_numbers(ox, "max_abs");
	for (size_t c = 0; c < 7; c++) {
		double w = 0;
		for (size_t k = 0; k < 3; k++)
			w = fmax(w, g_array_index(m, double, 7 + 7 * k + c));
		g_assert_cmpfloat(g_array_index(m, double, c), ==, w);
	}
	GArray *mr = json_numbers(ox, "max_rel_error");
	g_assert_cmpuint(mr->len, ==, 4);
	g_test_message("VALIDATION|table check over the speed ratio|node s = 6 of a 3-node table = the plain s = 6 "
		       "table's check (scales bit for bit; max |err| Fx %.3g m^2)|28|%.2g|1e-11|abs",
		       g_array_index(m, double, 7 + 7), worst);
	g_array_free(mr, TRUE);
	g_array_free(m, TRUE);
	g_array_free(sr, TRUE);
	g_free(ox);
	g_free(o6);
	g_free(txt);
	g_free(sx);
	g_free(s6);
}

/* A joint table's check poses the mesh at every angle; at angle 0 the
 * slice is the static part table, whose check only sums the part's facets. */
static void test_check_joint(void)
{
	char *j = tmp("j.utab"), *st = tmp("st.utab"), *oj = NULL, *os = NULL;
	const char *mk_j[] = { "tables", MESH, "--part", "array_py", "--joint", "0:45:90", "--joint-axis", "0,1,0",
			       "--joint-pivot", "0,0.6,0", "--step-deg", "30", "--quiet", "-o", j, NULL };
	const char *mk_s[] = { "tables", MESH, "--part", "array_py", "--step-deg", "30", "--quiet", "-o", st,
			       NULL };
	const char *ck_j[] = { "table", "check", j, MESH, "-n", "40", "--json", NULL };
	const char *ck_s[] = { "table", "check", st, MESH, "-n", "40", "--json", NULL };
	run_ok(NULL, "umbra tables --joint", mk_j);
	run_ok(NULL, "umbra tables --part", mk_s);
	run_ok(&oj, "table check (joint)", ck_j);
	run_ok(&os, "table check (part)", ck_s);
	GArray *ang = json_numbers(oj, "joint_angle_rad");
	g_assert_cmpuint(ang->len, ==, 3);
	g_assert_cmpfloat(g_array_index(ang, double, 0), ==, 0.0);
	g_assert_cmpfloat(fabs(g_array_index(ang, double, 2) - M_PI / 2), <, 1e-15);
	const char *keys[] = { "max_abs", "rms", "scale" };
	for (size_t k = 0; k < G_N_ELEMENTS(keys); k++) {
		GArray *a = json_numbers(oj, keys[k]), *b = json_numbers(os, keys[k]);
		g_assert_cmpuint(a->len, ==, 4 * 7);
		same_values(a, 7, b, 7, k == 2 ? 0.0 : 1e-11, keys[k]); /* angle 0 */
		g_array_free(a, TRUE);
		g_array_free(b, TRUE);
	}
	/* the part's own loads: a check that summed the whole mesh would be
	 * off by the hub's loads, far above the interpolation error */
	GArray *wr = json_numbers(os, "max_rel_error");
	g_assert_cmpuint(wr->len, ==, 1);
	g_test_message("part table check: largest relative error %.3g", g_array_index(wr, double, 0));
	g_assert_cmpfloat(g_array_index(wr, double, 0), <, 0.2);
	g_array_free(wr, TRUE);
	g_array_free(ang, TRUE);
	g_free(oj);
	g_free(os);
	g_free(j);
	g_free(st);
}

/* SPAD: one file per node, named after OUT, each the plain table's export. */
static void test_spad(void)
{
	char *sx, *s6, *out = tmp("spad/d.spo"), *ref = tmp("ref6.spo");
	make_drag_tables(&sx, &s6);
	char *f4 = tmp("spad/d-speed_ratio-4.spo"), *f6 = tmp("spad/d-speed_ratio-6.spo");
	char *f8 = tmp("spad/d-speed_ratio-8.spo");
	const char *ex[] = { "table", "export", sx, "--spad", out, NULL };
	const char *er[] = { "table", "export", s6, "--spad", ref, NULL };
	run_ok(NULL, "table export --spad (speed-ratio axis)", ex);
	run_ok(NULL, "table export --spad (s = 6)", er);
	g_assert_true(g_file_test(f4, G_FILE_TEST_EXISTS));
	g_assert_true(g_file_test(f8, G_FILE_TEST_EXISTS));
	g_assert_false(g_file_test(out, G_FILE_TEST_EXISTS));
	g_assert_true(same_file(f6, ref));
	g_assert_false(same_file(f4, ref));

	/* a grid SPAD cannot hold: exit 2, no file of any node left */
	char *px = tmp("px.utab"), *pout = tmp("bad/p.spo"), *perr = NULL;
	const char *mk[] = { "tables", MESH, "--kind", "drag", "--speed-ratio", "4:2:8", "--az", "-90:30:90",
			     "--el", "-60:30:60", "--quiet", "-o", px, NULL };
	run_ok(NULL, "umbra tables (partial grid)", mk);
	const char *bad[] = { "table", "export", px, "--spad", pout, NULL };
	g_assert_cmpint(umb_test_run_argv(NULL, &perr, bad), ==, 2);
	g_assert_nonnull(strstr(perr, "full-sphere"));
	char *bdir = tmp("bad");
	GDir *d = g_dir_open(bdir, 0, NULL);
	if (d) {
		g_assert_null(g_dir_read_name(d));
		g_dir_close(d);
	}
	g_free(bdir);
	g_free(perr);
	g_free(px);
	g_free(pout);
	g_free(sx);
	g_free(s6);
	g_free(out);
	g_free(ref);
	g_free(f4);
	g_free(f6);
	g_free(f8);
}

/* HDF5: [speed_ratio][elevation_deg][azimuth_deg] per channel, the axis a
 * coordinate variable; xarray reads every value bit for bit. */
static void test_hdf5(void)
{
	char *sx, *s6, *h5 = tmp("sx.h5"), *e = NULL;
	make_drag_tables(&sx, &s6);
	const char *ex[] = { "table", "export", sx, "--hdf5", h5, NULL };
	int rc = umb_test_run_argv(NULL, &e, ex);
	if (e && strstr(e, "without HDF5")) {
		g_test_skip("umbra built without HDF5");
		goto out;
	}
	g_assert_cmpint(rc, ==, 0);
	char *py = umb_test_find_python("h5py, xarray, netCDF4");
	if (!py) {
		g_test_skip("no python3 with h5py, xarray and netCDF4 (Debian: python3-h5py python3-xarray "
			    "python3-netcdf4)");
		goto out;
	}
	char *script = umb_test_src_path("tests/test-table-check-x.py"), *o = NULL, *errs = NULL;
	char *argv[] = { py, script, h5, NULL };
	int status;
	g_assert_true(g_spawn_sync(NULL, argv, NULL, G_SPAWN_DEFAULT, NULL, NULL, &o, &errs, &status, NULL));
	if (!g_spawn_check_wait_status(status, NULL))
		g_error("test-table-check-x.py %s failed: %s", h5, errs);
	struct umb_err err = { 0 };
	struct umb_table *t;
	g_assert_cmpint(umb_table_open(sx, 0, &t, &err), ==, UMB_OK);
	g_assert_nonnull(strstr(o, "DIMS speed_ratio elevation_deg azimuth_deg\n"));
	size_t n = 0;
	for (size_t c = 0; c < t->n_channels; c++) {
		char *key = g_strdup_printf("V %s ", t->channels[c].name);
		const char *p = strstr(o, key);
		g_assert_nonnull(p);
		p += strlen(key);
		/* xarray's C order: [s][el][az] */
		for (size_t k = 0; k < t->n_slices; k++)
			for (size_t d = 0; d < umb_table_n_dirs(t); d++) {
				char *end;
				double v = g_ascii_strtod(p, &end);
				g_assert_true(end != p);
				g_assert_cmpfloat(v, ==, umb_table_values_x_const(t, k, d)[c]);
				p = end;
				n++;
			}
		g_free(key);
	}
	const char *p = strstr(o, "V speed_ratio ");
	g_assert_nonnull(p);
	double s[3];
	g_assert_cmpint(umb_test_sscanf_c(p + 14, "%lf %lf %lf", &s[0], &s[1], &s[2]), ==, 3);
	for (int i = 0; i < 3; i++)
		g_assert_cmpfloat(s[i], ==, t->x[0].nodes[i]);
	g_test_message("VALIDATION|HDF5 export over the speed ratio|xarray opens [speed_ratio][elevation_deg]"
		       "[azimuth_deg], every value bit for bit|%zu|0|0|1", n);
	umb_table_free(t);
	g_free(o);
	g_free(errs);
	g_free(script);
	g_free(py);
out:
	g_free(e);
	g_free(sx);
	g_free(s6);
	g_free(h5);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	tmpdir = g_dir_make_tmp("umbra-check-x-XXXXXX", NULL);
	g_assert_nonnull(tmpdir);
	g_test_add_func("/table-check-x/check/speed-ratio", test_check_speed_ratio);
	g_test_add_func("/table-check-x/check/joint", test_check_joint);
	g_test_add_func("/table-check-x/export/spad", test_spad);
	g_test_add_func("/table-check-x/export/hdf5", test_hdf5);
	int rc = g_test_run();
	umb_test_rm_rf(tmpdir);
	g_free(tmpdir);
	return rc;
}
