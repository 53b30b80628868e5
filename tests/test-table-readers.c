/* The user readers tools/umbra_table.py (numpy) and tools/umbra_table_read.m
 * (MATLAB/Octave) against the C writer: same sizes, axes and every payload
 * value, bit for bit (%.17g round-trips a double). */
#include <glib.h>
#include <glib/gstdio.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "umbra/table.h"
#include "testutil.h"

static char *write_sample(const char *dir, int damaged)
{
	static const struct umb_table_channel ch[4] = {
		{ "Fx", "m^2" }, { "Fy", "m^2" }, { "Fz", "m^2" }, { "area_lit", "m^2" },
	};
	struct umb_err err = { 0 };
	double *az, *el;
	size_t naz, nel;
	struct umb_table *t;
	g_assert_cmpint(umb_table_grid_parse("-180:15:165", UMB_TABLE_AXIS_AZ, &az, &naz, &err), ==, UMB_OK);
	g_assert_cmpint(umb_table_grid_parse("-90:15:90", UMB_TABLE_AXIS_EL, &el, &nel, &err), ==, UMB_OK);
	g_assert_cmpint(umb_table_new("srp", az, naz, el, nel, ch, 4, &t, &err), ==, UMB_OK);
	free(az);
	free(el);
	for (size_t d = 0; d < umb_table_n_dirs(t); d++) {
		double u[3];
		umb_table_dir(t, d, u, NULL, NULL);
		double *v = umb_table_values(t, d);
		/* values with full 53-bit mantissas, and one tiny one */
		v[0] = -u[0] / 3.0;
		v[1] = -u[1] * M_PI;
		v[2] = -u[2] * exp(1.0) + 1e-300 * (double)(d % 3);
		v[3] = sqrt(2.0) + (double)d / 7.0;
	}
	t->r_ref_m[1] = 0.125;
	umb_table_set_prov(t, "tool", "umbra test-table-readers", &err);
	char *path = g_build_filename(dir, damaged ? "damaged.utab" : "sample.utab", NULL);
	g_assert_cmpint(umb_table_write(t, path, &err), ==, UMB_OK);
	umb_table_free(t);
	if (damaged) {
		gchar *b;
		gsize len;
		g_assert_true(g_file_get_contents(path, &b, &len, NULL));
		b[len / 2] ^= 0x40;
		g_assert_true(g_file_set_contents(path, b, (gssize)len, NULL));
		g_free(b);
	}
	return path;
}

/* Compare "n_az n_el n_ch" then az, el, payload (one number a line) with the C reader. */
static void compare_dump(const char *dump, const char *path)
{
	struct umb_err err = { 0 };
	struct umb_table *t;
	g_assert_cmpint(umb_table_open(path, 0, &t, &err), ==, UMB_OK);
	gchar **lines = g_strsplit(dump, "\n", -1);
	unsigned naz, nel, nch;
	g_assert_cmpint(sscanf(lines[0], "%u %u %u", &naz, &nel, &nch), ==, 3);
	g_assert_cmpuint(naz, ==, t->n_az);
	g_assert_cmpuint(nel, ==, t->n_el);
	g_assert_cmpuint(nch, ==, t->n_channels);
	size_t nv = t->n_az + t->n_el + umb_table_n_dirs(t) * t->n_channels;
	g_assert_cmpuint(g_strv_length(lines), >=, nv + 1);
	size_t worst = 0;
	for (size_t k = 0; k < nv; k++) {
		double want = k < t->n_az ? t->az[k] : k < t->n_az + t->n_el ? t->el[k - t->n_az]
			    : t->data[k - t->n_az - t->n_el];
		double got = g_ascii_strtod(lines[k + 1], NULL);
		if (got != want)
			g_error("value %zu: reader %.17g, C %.17g", k, got, want);
		worst++;
	}
	g_test_message("VALIDATION|table user reader|C writer/reader, bit-identical|%zu|0|0|1", worst);
	g_strfreev(lines);
	umb_table_free(t);
}

/* A python3 with numpy: the one on PATH, else the system one. */
static char *find_python(void)
{
	const char *cands[] = { "python3", "/usr/bin/python3" };
	for (size_t i = 0; i < G_N_ELEMENTS(cands); i++) {
		char *exe = g_find_program_in_path(cands[i]);
		if (!exe)
			continue;
		char *argv[] = { exe, "-c", "import numpy", NULL };
		int status = -1;
		if (g_spawn_sync(NULL, argv, NULL, G_SPAWN_STDOUT_TO_DEV_NULL | G_SPAWN_STDERR_TO_DEV_NULL,
				 NULL, NULL, NULL, NULL, &status, NULL) && g_spawn_check_wait_status(status, NULL))
			return exe;
		g_free(exe);
	}
	return NULL;
}

static void test_python(void)
{
	char *py = find_python();
	if (!py) {
		g_test_skip("no python3 with numpy found (apt-get install python3-numpy)");
		return;
	}
	char *dir = g_dir_make_tmp("umbra-readers-XXXXXX", NULL);
	char *path = write_sample(dir, 0), *bad = write_sample(dir, 1);
	char *script = umb_test_src_path("tools/umbra_table.py");
	char *out = NULL, *errs = NULL;
	int status;
	char *argv[] = { py, script, path, "--values", NULL };
	g_assert_true(g_spawn_sync(NULL, argv, NULL, G_SPAWN_DEFAULT, NULL, NULL, &out, &errs, &status, NULL));
	if (!g_spawn_check_wait_status(status, NULL))
		g_error("umbra_table.py failed: %s", errs);
	compare_dump(out, path);
	g_free(out);
	g_free(errs);
	/* the damaged copy is refused with the file name and "CRC" */
	char *argv2[] = { py, script, bad, NULL };
	g_assert_true(g_spawn_sync(NULL, argv2, NULL, G_SPAWN_DEFAULT, NULL, NULL, &out, &errs, &status, NULL));
	g_assert_false(g_spawn_check_wait_status(status, NULL));
	g_assert_nonnull(strstr(errs, "damaged.utab"));
	g_assert_nonnull(strstr(errs, "CRC"));
	g_free(out);
	g_free(errs);
	g_unlink(path);
	g_unlink(bad);
	g_rmdir(dir);
	g_free(path);
	g_free(bad);
	g_free(script);
	g_free(dir);
	g_free(py);
}

static void test_octave(void)
{
	char *oct = g_find_program_in_path("octave-cli");
	if (!oct)
		oct = g_find_program_in_path("octave");
	if (!oct) {
		g_test_skip("octave is not installed: tools/umbra_table_read.m not tested here");
		return;
	}
	char *dir = g_dir_make_tmp("umbra-readers-XXXXXX", NULL);
	char *path = write_sample(dir, 0);
	char *tools = umb_test_src_path("tools");
	char *code = g_strdup_printf(
		"addpath('%s'); t = umbra_table_read('%s'); "
		"printf('%%d %%d %%d\\n', numel(t.az_rad), numel(t.el_rad), numel(t.names)); "
		"v = permute(t.values, [3 2 1]); printf('%%.17g\\n', [t.az_rad; t.el_rad; v(:)]);",
		tools, path);
	char *argv[] = { oct, "--no-gui", "--quiet", "--eval", code, NULL };
	char *out = NULL, *errs = NULL;
	int status;
	g_assert_true(g_spawn_sync(NULL, argv, NULL, G_SPAWN_DEFAULT, NULL, NULL, &out, &errs, &status, NULL));
	if (!g_spawn_check_wait_status(status, NULL))
		g_error("umbra_table_read.m failed: %s", errs);
	compare_dump(out, path);
	g_free(out);
	g_free(errs);
	g_free(code);
	/* the damaged copy is refused with the file name and "CRC" */
	char *bad = write_sample(dir, 1);
	code = g_strdup_printf("addpath('%s'); try, umbra_table_read('%s'); exit(0); "
			       "catch e, disp(e.message); exit(3); end", tools, bad);
	argv[4] = code;
	g_assert_true(g_spawn_sync(NULL, argv, NULL, G_SPAWN_DEFAULT, NULL, NULL, &out, &errs, &status, NULL));
	g_assert_false(g_spawn_check_wait_status(status, NULL));
	g_assert_nonnull(strstr(out, "damaged.utab"));
	g_assert_nonnull(strstr(out, "CRC"));
	g_free(out);
	g_free(errs);
	g_free(code);
	g_unlink(bad);
	g_free(bad);
	g_unlink(path);
	g_rmdir(dir);
	g_free(path);
	g_free(tools);
	g_free(dir);
	g_free(oct);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/table-readers/python", test_python);
	g_test_add_func("/table-readers/octave", test_octave);
	return g_test_run();
}
