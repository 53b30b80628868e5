/* The installed SDK works on its own (issue 14, "Done means"): the build is
 * installed with `meson install --destdir STAGE`, the staged prefix is moved
 * to another folder (so neither the configured prefix nor any build or source
 * path can serve), and from a third folder with UMBRA_DATA_DIR unset:
 *   - no installed binary contains the source or build path;
 *   - umbra env igrf / msis / albedo give the library's answer, read from
 *     the installed data;
 *   - umbra sim runs a shipped scenario, umbra table get reads a shipped
 *     table, umbra info and umbra check --png load their modules;
 *   - the man pages, headers, readers and pkg-config files are there;
 *   - examples/third-party/umbra-query.c builds through pkg-config against
 *     the moved tree and prints what the library computes here.
 * Known answers: the same library functions called in this process on the
 * source tree's files (exact: every number is printed with %.17g). */
#include <elf.h>
#include <glib.h>
#include <glib/gstdio.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "umbra/igrf.h"
#include "umbra/table.h"
#include "testutil.h"
#include "test_csv.h"

static char *moved; /* the installed prefix after the move */
static char *work;  /* the folder the installed programs run in */

/* Run argv in work with a clean environment; returns the exit status. */
static int run_in(char **out, char **errs, const char *const *argv)
{
	char **envp = g_get_environ();
	static const char *const drop[] = { "UMBRA_DATA_DIR", "UMBRA_SOURCE_DIR", "UMBRA_BUILD_DIR", "UMBRA_EXE",
					    "LD_LIBRARY_PATH", "UMBRA_EXAMPLE_CONTROLLER", "PKG_CONFIG_PATH" };
	for (size_t i = 0; i < G_N_ELEMENTS(drop); i++)
		envp = g_environ_unsetenv(envp, drop[i]);
	envp = g_environ_setenv(envp, "ASAN_OPTIONS", "detect_leaks=0", TRUE);
	int status = -1;
	GError *ge = NULL;
	char *o = NULL, *e = NULL;
	if (!g_spawn_sync(work, (char **)argv, envp, G_SPAWN_DEFAULT, NULL, NULL, &o, &e, &status, &ge))
		g_error("cannot run %s: %s", argv[0], ge->message);
	g_strfreev(envp);
	g_assert_true(WIFEXITED(status));
	if (WEXITSTATUS(status))
		g_test_message("%s: exit %d, stderr: %s", argv[0], WEXITSTATUS(status), e);
	if (out) *out = o; else g_free(o);
	if (errs) *errs = e; else g_free(e);
	return WEXITSTATUS(status);
}

static char *inst(const char *rel)
{
	return g_build_filename(moved, rel, NULL);
}

/* The libdir below the prefix: lib/<triplet> as meson chose it. */
static const char *libdir(void)
{
	const char *l = g_getenv("UMBRA_LIBDIR");
	g_assert_nonnull(l);
	return l;
}

static void setup_install(void)
{
	const char *meson = g_getenv("UMBRA_MESON"), *build = g_getenv("UMBRA_BUILD_DIR"),
		   *prefix = g_getenv("UMBRA_PREFIX");
	g_assert_nonnull(meson);
	g_assert_nonnull(build);
	g_assert_nonnull(prefix);
	char *tmp = g_dir_make_tmp("umbra-install-XXXXXX", NULL);
	char *stage = g_build_filename(tmp, "stage", NULL);
	const char *argv[] = { meson, "install", "-C", build, "--destdir", stage, "--no-rebuild", "--quiet", NULL };
	int status;
	char *o = NULL, *e = NULL;
	g_assert_true(g_spawn_sync(NULL, (char **)argv, NULL, G_SPAWN_DEFAULT, NULL, NULL, &o, &e, &status, NULL));
	if (!g_spawn_check_wait_status(status, NULL))
		g_error("meson install failed: %s%s", o, e);
	g_free(o);
	g_free(e);
	char *staged = g_build_filename(stage, prefix, NULL);
	moved = g_build_filename(tmp, "elsewhere", NULL);
	g_assert_cmpint(g_rename(staged, moved), ==, 0);
	work = g_build_filename(tmp, "work", NULL);
	g_assert_cmpint(g_mkdir(work, 0755), ==, 0);
	g_free(staged);
	g_free(stage);
	g_free(tmp);
}

/* Whether a loaded section (SHF_ALLOC: what the program can read at run
 * time, not the debug information, which names the compile folder) of the
 * ELF file data contains needle. */
static int elf_loaded_contains(const char *data, gsize len, const char *needle)
{
	const Elf64_Ehdr *eh = (const void *)data;
	g_assert_cmpuint(len, >, sizeof *eh);
	g_assert_cmpint(memcmp(eh->e_ident, ELFMAG, SELFMAG), ==, 0);
	g_assert_cmpint(eh->e_ident[EI_CLASS], ==, ELFCLASS64);
	g_assert_cmpuint(eh->e_shoff + (gsize)eh->e_shnum * sizeof(Elf64_Shdr), <=, len);
	const Elf64_Shdr *sh = (const void *)(data + eh->e_shoff);
	int loaded = 0;
	for (int i = 0; i < eh->e_shnum; i++) {
		if (!(sh[i].sh_flags & SHF_ALLOC) || sh[i].sh_type == SHT_NOBITS)
			continue;
		g_assert_cmpuint(sh[i].sh_offset + sh[i].sh_size, <=, len);
		loaded++;
		if (memmem(data + sh[i].sh_offset, sh[i].sh_size, needle, strlen(needle)))
			return 1;
	}
	g_assert_cmpint(loaded, >, 3);
	return 0;
}

/* No installed program, module or library names the source or build folder
 * in what it loads (run paths, strings, data). */
static void test_no_build_paths(void)
{
	const char *src = g_getenv("UMBRA_SOURCE_DIR"), *build = g_getenv("UMBRA_BUILD_DIR");
	char *bin = inst("bin"), *lib = inst(libdir()), *mod = g_build_filename(lib, "umbra", NULL);
	const char *dirs[] = { bin, lib, mod };
	int files = 0;
	for (size_t d = 0; d < G_N_ELEMENTS(dirs); d++) {
		GDir *dir = g_dir_open(dirs[d], 0, NULL);
		g_assert_nonnull(dir);
		for (const char *n; (n = g_dir_read_name(dir));) {
			char *p = g_build_filename(dirs[d], n, NULL), *data;
			gsize len;
			if (g_file_test(p, G_FILE_TEST_IS_REGULAR) && !g_file_test(p, G_FILE_TEST_IS_SYMLINK) &&
			    (strstr(n, ".so") || d == 0)) {
				g_assert_true(g_file_get_contents(p, &data, &len, NULL));
				if (elf_loaded_contains(data, len, src) || elf_loaded_contains(data, len, build))
					g_error("%s contains the source or build path", p);
				files++;
				g_free(data);
			}
			g_free(p);
		}
		g_dir_close(dir);
	}
	g_test_message("%d installed binaries free of %s and %s", files, src, build);
	g_assert_cmpint(files, >=, 8); /* umbra, 3 libraries, 4 modules */
	g_free(mod);
	g_free(lib);
	g_free(bin);
}

/* umbra env igrf/msis/albedo with their default data files, installed. */
static void test_env(void)
{
	char *umbra = inst("bin/umbra"), *o;
	const char *igrf[] = { umbra, "env", "igrf", "--year", "2024.5", "--geodetic", "45,7,500", NULL };
	g_assert_cmpint(run_in(&o, NULL, igrf), ==, 0);
	struct umb_igrf *m = NULL;
	struct umb_igrf_field f;
	struct umb_err err = { 0 };
	char *coef = umb_test_src_path("data/magnetic/igrf14coeffs.txt");
	g_assert_cmpint(umb_igrf_load(coef, &m, &err), ==, UMB_OK);
	g_assert_cmpint(umb_igrf_geodetic(m, 2024.5, 45 * M_PI / 180, 7 * M_PI / 180, 500e3, 0, &f, &err), ==, UMB_OK);
	umb_assert_abs(umb_test_json_num(o, "total_nT"), f.total_nT, 0, "installed env igrf = library");
	umb_igrf_free(m);
	g_free(coef);
	g_free(o);

	/* --utc takes F10.7 and Ap from the installed space-weather file
	 * (2026-08-21: F10.7 124.7, tests/test-env-atmos.c) */
	const char *msis[] = { umbra, "env", "msis", "--utc", "2026-08-21T04:30:00", "--alt-km", "400",
			       "--lat", "60", "--lon", "-70", NULL };
	g_assert_cmpint(run_in(&o, NULL, msis), ==, 0);
	g_assert_nonnull(strstr(o, "124.7"));
	g_free(o);

	const char *albedo[] = { umbra, "env", "albedo", "--utc", "2020-03-20T12:00:00Z", "--r-gcrf", "7000e3,0,0", NULL };
	g_assert_cmpint(run_in(&o, NULL, albedo), ==, 0);
	char *map = g_build_filename("share", "umbra", "data", "albedo", NULL);
	g_assert_nonnull(strstr(o, map)); /* the installed grid */
	g_assert_nonnull(strstr(o, "elsewhere"));
	g_assert_cmpfloat(umb_test_json_num(o, "map_global_mean"), >, 0.2);
	g_free(map);
	g_free(o);
	g_free(umbra);
}

/* A shipped scenario, a shipped table, and the mesh and drawing modules. */
static void test_commands(void)
{
	char *umbra = inst("bin/umbra"), *o, *e;
	char *scen = inst("share/umbra/data/scenarios/kepler-leo-pd.ini");
	const char *sim[] = { umbra, "sim", scen, "-o", "sim", "--duration", "10", NULL };
	g_assert_cmpint(run_in(NULL, NULL, sim), ==, 0);
	char *csv = g_build_filename(work, "sim", "kepler.csv", NULL), *text;
	g_assert_true(g_file_get_contents(csv, &text, NULL, NULL));
	g_assert_cmpuint(strlen(text), >, 1000);
	g_free(text);
	g_free(csv);

	char *table = inst("share/umbra/tables/kepler-srp-10deg.utab");
	const char *get[] = { umbra, "table", "get", table, "--azel", "30", "-20", "--json", NULL };
	g_assert_cmpint(run_in(&o, NULL, get), ==, 0);
	g_assert_nonnull(strstr(o, "force_m2"));
	g_free(o);

	char *mesh = inst("share/umbra/meshes/generated/cube.obj");
	const char *info[] = { umbra, "info", mesh, "--json", NULL };
	g_assert_cmpint(run_in(&o, &e, info), ==, 0);
	g_assert_nonnull(strstr(o, "\"facets\""));
	g_free(o);
	g_free(e);
	const char *check[] = { umbra, "check", mesh, "--png", "cube.png", NULL };
	g_assert_cmpint(run_in(NULL, NULL, check), <=, 1);
	char *png = g_build_filename(work, "cube.png", NULL);
	g_assert_true(g_file_test(png, G_FILE_TEST_IS_REGULAR));
	g_free(png);
	g_free(mesh);
	g_free(table);
	g_free(scen);
	g_free(umbra);
}

static void test_files(void)
{
	static const char *const rel[] = {
		"include/umbra/table.h", "include/umbra/igrf.h", "include/umbra/status.h",
		"share/man/man1/umbra.1", "share/man/man1/umbra-table-get.1", "share/man/man1/umbra-env-igrf.1",
		"share/umbra/python/umbra_table.py", "share/umbra/octave/umbra_table_read.m",
		"share/umbra/octave/umbra_table_interp.m",
		"share/doc/umbra/user-guide.md",
	};
	for (size_t i = 0; i < G_N_ELEMENTS(rel); i++) {
		char *p = inst(rel[i]);
		if (!g_file_test(p, G_FILE_TEST_IS_REGULAR))
			g_error("not installed: %s", rel[i]);
		g_free(p);
	}
	static const char *const pc[] = { "umbra-rt.pc", "umbra-prep.pc", "umbra-render.pc" };
	for (size_t i = 0; i < G_N_ELEMENTS(pc); i++) {
		char *p = g_build_filename(moved, libdir(), "pkgconfig", pc[i], NULL);
		g_assert_true(g_file_test(p, G_FILE_TEST_IS_REGULAR));
		g_free(p);
	}
}

/* examples/third-party: built with pkg-config against the moved tree. */
static void test_third_party(void)
{
	const char *cc = g_getenv("UMBRA_CC");
	g_assert_nonnull(cc);
	char *src = umb_test_src_path("examples/third-party/umbra-query.c");
	char *pcdir = g_build_filename(moved, libdir(), "pkgconfig", NULL);
	char *exe = g_build_filename(work, "umbra-query", NULL);
	/* the .pc files say prefix=<configured prefix>; the tree was moved */
	char *script = g_strdup_printf(
		"set -e; export PKG_CONFIG_PATH=\"$1\"; pc=\"pkg-config --define-variable=prefix=$2\";"
		"%s \"$3\" $($pc --cflags umbra-rt) $($pc --libs umbra-rt) -lm -Wl,-rpath,$($pc --variable=libdir umbra-rt) -o \"$4\"",
		cc);
	const char *build[] = { "/bin/sh", "-c", script, "sh", pcdir, moved, src, exe, NULL };
	char *o, *e;
	if (run_in(&o, &e, build))
		g_error("cannot build the example: %s%s", o, e);
	g_free(o);
	g_free(e);
	char *table = inst("share/umbra/tables/kepler-srp-10deg.utab");
	char *coef = inst("share/umbra/data/magnetic/igrf14coeffs.txt");
	const char *argv[] = { exe, table, coef, NULL };
	g_assert_cmpint(run_in(&o, NULL, argv), ==, 0);

	/* the same numbers from the library here, on the source tree's files */
	struct umb_err err = { 0 };
	struct umb_table *t;
	char *st = umb_test_src_path("tables/kepler-srp-10deg.utab");
	g_assert_cmpint(umb_table_open(st, 0, &t, &err), ==, UMB_OK);
	char **lines = g_strsplit(o, "\n", -1);
	g_assert_cmpuint(g_strv_length(lines), ==, 6);
	for (int i = 0; i < 4; i++) {
		double az, el, f[3], v[16];
		g_assert_cmpint(umb_test_sscanf_c(lines[i], "%lf %lf %lf %lf %lf", &az, &el, &f[0], &f[1], &f[2]), ==, 5);
		g_assert_cmpint(umb_table_interp_azel(t, az * M_PI / 180, el * M_PI / 180, UMB_INTERP_BILINEAR, v), ==, UMB_OK);
		for (int k = 0; k < 3; k++)
			umb_assert_abs(f[k], v[umb_table_channel_index(t, k == 0 ? "Fx" : k == 1 ? "Fy" : "Fz")], 0,
				       "example force = library");
	}
	umb_table_free(t);
	double b[4];
	g_assert_cmpint(umb_test_sscanf_c(lines[4], "igrf %lf %lf %lf %lf", &b[0], &b[1], &b[2], &b[3]), ==, 4);
	struct umb_igrf *m = NULL;
	struct umb_igrf_field fl;
	char *sc = umb_test_src_path("data/magnetic/igrf14coeffs.txt");
	g_assert_cmpint(umb_igrf_load(sc, &m, &err), ==, UMB_OK);
	g_assert_cmpint(umb_igrf_geodetic(m, 2024.5, 45 * M_PI / 180, 7 * M_PI / 180, 500e3, 0, &fl, &err), ==, UMB_OK);
	umb_assert_abs(b[3], fl.total_nT, 0, "example IGRF total = library");
	umb_igrf_free(m);
	g_strfreev(lines);
	g_free(sc);
	g_free(st);
	g_free(o);
	g_free(coef);
	g_free(table);
	g_free(script);
	g_free(exe);
	g_free(pcdir);
	g_free(src);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	setup_install();
	g_test_add_func("/install/no-build-paths", test_no_build_paths);
	g_test_add_func("/install/env", test_env);
	g_test_add_func("/install/commands", test_commands);
	g_test_add_func("/install/files", test_files);
	g_test_add_func("/install/third-party", test_third_party);
	int rc = g_test_run();
	char *top = g_path_get_dirname(moved);
	const char *rm[] = { "rm", "-rf", top, NULL };
	g_spawn_sync(NULL, (char **)rm, NULL, G_SPAWN_SEARCH_PATH, NULL, NULL, NULL, NULL, NULL, NULL);
	g_free(top);
	g_free(work);
	g_free(moved);
	return rc;
}
