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

static char *write_grid(const char *dir, const char *name, const char *az_spec,
			const char *el_spec, int damaged)
{
	static const struct umb_table_channel ch[4] = {
		{ "Fx", "m^2" }, { "Fy", "m^2" }, { "Fz", "m^2" }, { "area_lit", "m^2" },
	};
	struct umb_err err = { 0 };
	double *az, *el;
	size_t naz, nel;
	struct umb_table *t;
	g_assert_cmpint(umb_table_grid_parse(az_spec, UMB_TABLE_AXIS_AZ, &az, &naz, &err), ==, UMB_OK);
	g_assert_cmpint(umb_table_grid_parse(el_spec, UMB_TABLE_AXIS_EL, &el, &nel, &err), ==, UMB_OK);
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
	char *path = g_build_filename(dir, name, NULL);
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

/* The full-sphere sample (a closing azimuth axis and both poles; the
 * area_lit channel varies along the pole rows, so the pole rule matters). */
static char *write_sample(const char *dir, int damaged)
{
	return write_grid(dir, damaged ? "damaged.utab" : "sample.utab", "-180:15:165", "-90:15:90",
			  damaged);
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

static void test_python(void)
{
	char *py = umb_test_find_python("numpy");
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

/* Directions (az, el in degrees) where the readers' interpolation is
 * compared with the C code: nodes, mid-cells, both sides of the azimuth
 * seam, on and near both poles, outside the partial grid (clamped). */
static const double probe[][2] = {
	{ 0, 0 }, { 15, 30 }, { -180, -45 }, { 7.5, 7.5 }, { -97.5, 52.5 }, { 33.3, -21.7 },
	{ 172.5, 10 }, { 179.9, -10 }, { -179.9, 20 }, { 180, 5 }, { 177, 89 }, { 0, 90 },
	{ 120, 89.99 }, { 0, -90 }, { -60, -89.5 }, { 100, 75 }, { -30, 70 }, { 95, -40 },
};
/* (umbra table get --azel takes an exact pole as (0, 0, +-1), azimuth 0: the
 * pole probes have azimuth 0 so that a partial grid, where the azimuth still
 * matters there, sees the same direction) */

/* A reader's "name value" line against the channel's line of umbra table
 * get ("  name value unit") in got, to 1e-12: the same bilinear formula; the
 * weights and the pole means may differ in the last bits.  Returns 1 when
 * the line was a channel (worst updated), 0 for any other line. */
static int compare_channel(const char *line, const char *got, double *worst)
{
	char name[40];
	double v;
	if (umb_test_sscanf_c(line, "%39s %lf", name, &v) != 2)
		return 0;
	char *key = g_strdup_printf("  %s ", name), *p = strstr(got, key);
	if (!p)
		g_error("umbra table get has no channel %s", name);
	double want = g_ascii_strtod(p + strlen(key), NULL);
	umb_assert_abs(v, want, 1e-12, name);
	*worst = fmax(*worst, fabs(v - want));
	g_free(key);
	return 1;
}

/* "name value" lines of a reader, compared with umbra table get --azel at
 * probe k (the reader prints the block "P k" before each direction). */
static void compare_interp(const char *out, const char *path, const char *reader)
{
	gchar **lines = g_strsplit(out, "\n", -1);
	int k = -1, n = 0;
	char *got = NULL;
	double worst = 0.0;
	for (int i = 0; lines[i]; i++) {
		if (sscanf(lines[i], "P %d", &k) == 1) {
			char az[32], el[32];
			g_ascii_formatd(az, sizeof az, "%.17g", probe[k][0]);
			g_ascii_formatd(el, sizeof el, "%.17g", probe[k][1]);
			g_free(got);
			g_assert_cmpint(umb_test_run(&got, NULL, "table", "get", path, "--azel", az, el, NULL),
					==, 0);
			continue;
		}
		if (k >= 0)
			n += compare_channel(lines[i], got, &worst);
	}
	g_assert_cmpint(n, >=, (int)G_N_ELEMENTS(probe));
	g_test_message("VALIDATION|table interpolation, %s|umbra table get (C, bilinear), %s|%d|%.3g|"
		       "1e-12|channel unit", reader, strstr(path, "partial") ? "partial grid" :
		       "full sphere", n, worst);
	g_free(got);
	g_strfreev(lines);
}

/* The probes as "az el" pairs of a script's array literal. */
static char *probe_list(const char *sep_pair, const char *sep)
{
	GString *s = g_string_new(NULL);
	for (size_t i = 0; i < G_N_ELEMENTS(probe); i++) {
		char az[UMB_FMT_G17_LEN], el[UMB_FMT_G17_LEN];
		g_string_append_printf(s, "%s%s%s%s", i ? sep : "", umb_fmt_g17(az, probe[i][0]),
				       sep_pair, umb_fmt_g17(el, probe[i][1]));
	}
	return g_string_free(s, FALSE);
}

/* Python code printing t.interp at the probes, by az/el and by direction. */
static char *python_code(const char *tools, const char *path)
{
	char *pairs = probe_list(", ", "], [");
	char *code = g_strdup_printf(
		"import sys; sys.path.insert(0, '%s'); import numpy as np, umbra_table\n"
		"t = umbra_table.read('%s'); p = np.array([[%s]])\n"
		"v = t.interp(p[:, 0], p[:, 1])\n"
		"u = np.stack([np.cos(np.radians(p[:, 1])) * np.cos(np.radians(p[:, 0])),"
		" np.cos(np.radians(p[:, 1])) * np.sin(np.radians(p[:, 0])), np.sin(np.radians(p[:, 1]))], -1)\n"
		"w = t.interp(direction=u)\n"
		"for k in range(len(p)):\n"
		"    print('P', k)\n"
		"    for (n, _), x, y in zip(t.channels, v[k], w[k]):\n"
		"        print(n, repr(float(x))); print(n, repr(float(y)))\n",
		tools, path, pairs);
	g_free(pairs);
	return code;
}

/* Octave code printing umbra_table_interp at the probes. */
static char *octave_code(const char *tools, const char *path)
{
	char *pairs = probe_list(" ", "; ");
	char *code = g_strdup_printf(
		"addpath('%s'); t = umbra_table_read('%s'); p = [%s];"
		"v = umbra_table_interp(t, p(:, 1), p(:, 2));"
		"for k = 1:rows(p), printf('P %%d\\n', k - 1);"
		" for c = 1:numel(t.names), printf('%%s %%.17g\\n', t.names{c}, v(k, c)); end, end",
		tools, path, pairs);
	g_free(pairs);
	return code;
}

/* Run reader code (argv_head + code) on a full-sphere and a partial grid and
 * compare its interpolation with umbra table get. */
static void reader_interp(const char *reader, char **argv_head, int n_head,
			  char *(*code_for)(const char *tools, const char *path))
{
	char *dir = g_dir_make_tmp("umbra-readers-XXXXXX", NULL), *tools = umb_test_src_path("tools");
	char *paths[2] = { write_sample(dir, 0),
			   write_grid(dir, "partial.utab", "-30:15:60", "-45:15:45", 0) };
	for (int g = 0; g < 2; g++) {
		char *code = code_for(tools, paths[g]), *argv[8], *out = NULL, *errs = NULL;
		int status;
		for (int i = 0; i < n_head; i++)
			argv[i] = argv_head[i];
		argv[n_head] = code;
		argv[n_head + 1] = NULL;
		g_assert_true(g_spawn_sync(NULL, argv, NULL, G_SPAWN_DEFAULT, NULL, NULL, &out, &errs,
					   &status, NULL));
		if (!g_spawn_check_wait_status(status, NULL))
			g_error("%s interpolation failed: %s", reader, errs);
		compare_interp(out, paths[g], reader);
		g_free(out);
		g_free(errs);
		g_free(code);
		g_unlink(paths[g]);
		g_free(paths[g]);
	}
	g_rmdir(dir);
	g_free(tools);
	g_free(dir);
}

static void test_python_interp(void)
{
	char *py = umb_test_find_python("numpy");
	if (!py) {
		g_test_skip("no python3 with numpy found (apt-get install python3-numpy)");
		return;
	}
	char *head[] = { py, "-c" };
	reader_interp("Python reader", head, 2, python_code);
	g_free(py);
}

static void test_octave_interp(void)
{
	char *oct = g_find_program_in_path("octave-cli");
	if (!oct)
		oct = g_find_program_in_path("octave");
	if (!oct) {
		g_test_skip("octave is not installed: tools/umbra_table_interp.m not tested here");
		return;
	}
	char *head[] = { oct, "--no-gui", "--quiet", "--eval" };
	reader_interp("Octave reader", head, 4, octave_code);
	g_free(oct);
}

/* ---- extra axes (format 2.0) ---------------------------------------------- */

static const double x_s[6] = { 3.0, 4.0, 5.3, 7.9, 12.0, 14.0 }; /* below, node, between, above */

/* A 15-degree table over speed_ratio 4:2:12: the sample's values times
 * (1 + 0.1 s + 0.01 s^2) per slice, so the blend in s is visible. */
static char *write_x(const char *dir)
{
	char *p0 = write_grid(dir, "x0.utab", "-180:15:165", "-90:15:90", 0);
	struct umb_err err = { 0 };
	struct umb_table *a = NULL, *t = NULL;
	g_assert_cmpint(umb_table_open(p0, 0, &a, &err), ==, UMB_OK);
	g_assert_cmpint(umb_table_new("drag", a->az, a->n_az, a->el, a->n_el, a->channels, a->n_channels,
				      &t, &err), ==, UMB_OK);
	const double sn[5] = { 4, 6, 8, 10, 12 };
	g_assert_cmpint(umb_table_add_axis(t, "speed_ratio", "1", sn, 5, &err), ==, UMB_OK);
	for (size_t k = 0; k < 5; k++)
		for (size_t d = 0; d < umb_table_n_dirs(t); d++)
			for (size_t c = 0; c < t->n_channels; c++)
				umb_table_values_x(t, k, d)[c] = umb_table_values(a, d)[c] *
								 (1 + 0.1 * sn[k] + 0.01 * sn[k] * sn[k]);
	char *path = g_build_filename(dir, "x.utab", NULL);
	g_assert_cmpint(umb_table_write(t, path, &err), ==, UMB_OK);
	umb_table_free(t);
	umb_table_free(a);
	g_unlink(p0);
	g_free(p0);
	return path;
}

/* Lines "P k j" then "name value": probe k at speed ratio x_s[j], against
 * umbra table get --azel --at speed_ratio= (1e-12, as compare_interp). */
static void compare_interp_x(const char *out, const char *path, const char *reader)
{
	gchar **lines = g_strsplit(out, "\n", -1);
	int k = -1, j = -1, n = 0;
	char *got = NULL;
	double worst = 0.0;
	for (int i = 0; lines[i]; i++) {
		if (sscanf(lines[i], "P %d %d", &k, &j) == 2) {
			char az[32], el[32], at[64];
			g_ascii_formatd(az, sizeof az, "%.17g", probe[k][0]);
			g_ascii_formatd(el, sizeof el, "%.17g", probe[k][1]);
			snprintf(at, sizeof at, "speed_ratio=");
			g_ascii_formatd(at + strlen(at), sizeof at - strlen(at), "%.17g", x_s[j]);
			g_free(got);
			g_assert_cmpint(umb_test_run(&got, NULL, "table", "get", path, "--azel", az, el, "--at", at,
						  NULL), ==, 0);
			continue;
		}
		if (k >= 0)
			n += compare_channel(lines[i], got, &worst);
	}
	g_assert_cmpint(n, >=, (int)(G_N_ELEMENTS(probe) * G_N_ELEMENTS(x_s)));
	g_test_message("VALIDATION|table interpolation over an extra axis, %s|umbra table get --at (C), speed_ratio below, on, between and above the nodes|%d|%.3g|1e-12|channel unit",
		       reader, n, worst);
	g_free(got);
	g_strfreev(lines);
}

static void x_readers(const char *reader, char **head, int n_head, const char *fmt)
{
	char *dir = g_dir_make_tmp("umbra-readers-XXXXXX", NULL), *tools = umb_test_src_path("tools");
	char *path = write_x(dir), *pairs = probe_list(reader[0] == 'P' ? ", " : " ", reader[0] == 'P' ? "], [" : "; ");
	char *code = g_strdup_printf(fmt, tools, path, pairs), *argv[8], *out = NULL, *errs = NULL;
	int status;
	for (int i = 0; i < n_head; i++)
		argv[i] = head[i];
	argv[n_head] = code;
	argv[n_head + 1] = NULL;
	g_assert_true(g_spawn_sync(NULL, argv, NULL, G_SPAWN_DEFAULT, NULL, NULL, &out, &errs, &status, NULL));
	if (!g_spawn_check_wait_status(status, NULL))
		g_error("%s over the extra axis failed: %s", reader, errs);
	compare_interp_x(out, path, reader);
	g_free(out);
	g_free(errs);
	g_free(code);
	g_free(pairs);
	g_unlink(path);
	g_free(path);
	g_rmdir(dir);
	g_free(tools);
	g_free(dir);
}

static void test_python_x(void)
{
	char *py = umb_test_find_python("numpy");
	if (!py) {
		g_test_skip("no python3 with numpy found (apt-get install python3-numpy)");
		return;
	}
	char *head[] = { py, "-c" };
	x_readers("Python reader", head, 2,
		  "import sys; sys.path.insert(0, '%s'); import numpy as np, umbra_table\n"
		  "t = umbra_table.read('%s'); p = np.array([[%s]])\n"
		  "assert t.axes[0][0] == 'speed_ratio' and t.values.shape[0] == 5\n"
		  "for j, s in enumerate([3.0, 4.0, 5.3, 7.9, 12.0, 14.0]):\n"
		  "    v = t.interp(p[:, 0], p[:, 1], at={'speed_ratio': s})\n"
		  "    for k in range(len(p)):\n"
		  "        print('P', k, j)\n"
		  "        for (n, _), x in zip(t.channels, v[k]):\n"
		  "            print(n, repr(float(x)))\n");
	g_free(py);
}

static void test_octave_x(void)
{
	char *oct = g_find_program_in_path("octave-cli");
	if (!oct)
		oct = g_find_program_in_path("octave");
	if (!oct) {
		g_test_skip("octave is not installed: tools/umbra_table_interp.m not tested here");
		return;
	}
	char *head[] = { oct, "--no-gui", "--quiet", "--eval" };
	x_readers("Octave reader", head, 4,
		  "addpath('%s'); t = umbra_table_read('%s'); p = [%s];"
		  "assert(strcmp(t.axes(1).name, 'speed_ratio')); assert(size(t.values, 4) == 5);"
		  "xs = [3.0 4.0 5.3 7.9 12.0 14.0];"
		  "for j = 1:numel(xs), v = umbra_table_interp(t, p(:, 1), p(:, 2), 'clamp', struct('speed_ratio', xs(j)));"
		  " for k = 1:rows(p), printf('P %%d %%d\\n', k - 1, j - 1);"
		  " for c = 1:numel(t.names), printf('%%s %%.17g\\n', t.names{c}, v(k, c)); end, end, end");
	g_free(oct);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/table-readers/python/extra-axis", test_python_x);
	g_test_add_func("/table-readers/octave/extra-axis", test_octave_x);
	g_test_add_func("/table-readers/python", test_python);
	g_test_add_func("/table-readers/octave", test_octave);
	g_test_add_func("/table-readers/python/interp", test_python_interp);
	g_test_add_func("/table-readers/octave/interp", test_octave_interp);
	return g_test_run();
}
