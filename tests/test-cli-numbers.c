/* Number options of the umbra commands read the same in every locale: "2.5" with a decimal
 * point, never "2,5", under LC_ALL=C and LC_ALL=de_DE.UTF-8 alike, whatever the process
 * locale (src/tool_options.c reads every G_OPTION_ARG_DOUBLE entry with umb_strtod_c).  A
 * bad value ("2,5", "nan", "inf", "1e999", "2.5 s") is a usage error, exit 2, naming the
 * option and the value, before any work.  The option list is checked against the sources,
 * so that a new number option cannot miss this test. */
#include <string.h>
#include <sys/wait.h>

#include <glib.h>
#include <glib/gstdio.h>

#include "testutil.h"

/* One number option and a command line that reaches it (the value is appended). */
struct num_opt {
	const char *name;
	const char *args[10];
};

static const struct num_opt opts[] = {
	{ "--spacing", { "check", "meshes/generated/sat.obj", NULL } },
	{ "--spacing", { "render", "meshes/generated/sat.obj", NULL } },
	{ "--gm", { "env", "gravity", "--model", "data/gravity/JGM3.gfc", "--ecef", "7000000,0,0", NULL } },
	{ "--radius", { "env", "gravity", "--model", "data/gravity/JGM3.gfc", "--ecef", "7000000,0,0", NULL } },
	{ "--step-deg", { "tables", "meshes/generated/sat.obj", "--kind", "area", NULL } },
	{ "--spacing", { "tables", "meshes/generated/sat.obj", "--kind", "area", NULL } },
	{ "--adaptive", { "tables", "meshes/generated/sat.obj", "--kind", "area", NULL } },
	{ "--adaptive-coarse", { "tables", "meshes/generated/sat.obj", "--kind", "area", NULL } },
	{ "--freestream-temp-K", { "tables", "meshes/generated/sat.obj", "--kind", "drag", NULL } },
	{ "--max-rel-error", { "table", "check", "tables/cubesat-1u-area-10deg.utab", "meshes/nasa42/Cubesat_1U.obj", NULL } },
};

/* Run umbra with args under LC_ALL=lc in the source tree; exit status, stdout, stderr. */
static int run_lc(const char *lc, const char *const *args, char **out, char **err)
{
	GPtrArray *argv = g_ptr_array_new();
	char *top = umb_test_src_path("."), *o = NULL, *e = NULL;
	char **envp = g_environ_setenv(g_get_environ(), "LC_ALL", lc, TRUE);
	int status = -1;
	GError *ge = NULL;
	g_ptr_array_add(argv, (gpointer)umb_test_exe());
	for (int i = 0; args[i]; i++)
		g_ptr_array_add(argv, (gpointer)args[i]);
	g_ptr_array_add(argv, NULL);
	if (!g_spawn_sync(top, (char **)argv->pdata, envp, G_SPAWN_DEFAULT, NULL, NULL, &o, &e, &status, &ge))
		g_error("cannot run %s: %s", umb_test_exe(), ge->message);
	if (!WIFEXITED(status))
		g_error("umbra %s under LC_ALL=%s: signal %d (a crash?); stderr: %s", args[0], lc,
			WIFSIGNALED(status) ? WTERMSIG(status) : -1, e);
	g_strfreev(envp);
	g_free(top);
	g_ptr_array_free(argv, TRUE);
	if (out) *out = o; else g_free(o);
	if (err) *err = e; else g_free(e);
	return WEXITSTATUS(status);
}

/* The locales to run under: C, and the comma locale when one is installed (the process
 * itself stays in its own). */
static GPtrArray *locales(void)
{
	GPtrArray *l = g_ptr_array_new_with_free_func(g_free);
	g_ptr_array_add(l, g_strdup("C"));
	char *was = g_strdup(setlocale(LC_ALL, NULL));
	const char *comma = umb_test_comma_locale();
	if (comma)
		g_ptr_array_add(l, g_strdup(comma));
	else
		g_test_message("no comma-decimal locale installed: C only");
	setlocale(LC_ALL, was);
	g_free(was);
	return l;
}

/* Every bad value of every number option: exit 2, "umbra CMD: --OPT 'VALUE': expected a
 * finite number" on stderr, nothing on stdout. */
static void test_bad_values(void)
{
	static const char *const bad[] = { "2,5", "nan", "inf", "-inf", "1e999", "2.5 s", "", "0x" };
	GPtrArray *lcs = locales();
	for (guint l = 0; l < lcs->len; l++)
		for (size_t i = 0; i < G_N_ELEMENTS(opts); i++)
			for (size_t b = 0; b < G_N_ELEMENTS(bad); b++) {
				const char *args[16];
				size_t n = 0;
				for (; opts[i].args[n]; n++)
					args[n] = opts[i].args[n];
				args[n++] = opts[i].name;
				args[n++] = bad[b];
				args[n] = NULL;
				char *out = NULL, *err = NULL;
				int rc = run_lc(lcs->pdata[l], args, &out, &err);
				char *want = g_strdup_printf("%s '%s': expected a finite number written with a decimal point",
							     opts[i].name, bad[b]);
				if (rc != 2 || !strstr(err, want) || *out)
					g_error("umbra %s %s '%s' under LC_ALL=%s: exit %d, stderr %s", args[0], opts[i].name,
						bad[b], (char *)lcs->pdata[l], rc, err);
				if (!strcmp(bad[b], "2,5"))
					g_assert_nonnull(strstr(err, "not a decimal comma"));
				g_free(want);
				g_free(out);
				g_free(err);
			}
	g_ptr_array_free(lcs, TRUE);
}

/* Good values read as written in both locales: --gm 3.5e14 and --radius 6.5e6 come back
 * exactly in env gravity's JSON, --step-deg 22.5 makes 16 azimuths. */
static void test_good_values(void)
{
	GPtrArray *lcs = locales();
	char *dir = g_dir_make_tmp("umbra-cli-numbers-XXXXXX", NULL);
	char *utab = g_build_filename(dir, "t.utab", NULL);
	for (guint l = 0; l < lcs->len; l++) {
		const char *lc = lcs->pdata[l];
		char *out = NULL;
		const char *grav[] = { "env", "gravity", "--model", "data/gravity/JGM3.gfc", "--degree", "2", "--ecef",
				       "7000000,0,0", "--gm", "3.5e14", "--radius", "6500000.25", NULL };
		g_assert_cmpint(run_lc(lc, grav, &out, NULL), ==, 0);
		g_assert_nonnull(strstr(out, "\"gm_m3_s2\": 350000000000000,"));
		g_assert_nonnull(strstr(out, "\"radius_m\": 6500000.25,"));
		g_free(out);
		const char *tab[] = { "tables", "meshes/generated/sat.obj", "--kind", "area", "--step-deg", "22.5",
				      "-o", utab, NULL };
		g_assert_cmpint(run_lc(lc, tab, NULL, NULL), ==, 0);
		const char *info[] = { "table", "info", utab, "--json", NULL };
		g_assert_cmpint(run_lc(lc, info, &out, NULL), ==, 0);
		if (!strstr(out, "\"azimuth_deg\": {\n    \"n\": 16,"))
			g_error("--step-deg 22.5 under LC_ALL=%s: %s", lc, out);
		g_free(out);
		g_unlink(utab);
	}
	g_rmdir(dir);
	g_free(utab);
	g_free(dir);
	g_ptr_array_free(lcs, TRUE);
}

/* Every G_OPTION_ARG_DOUBLE long name in the .c files of src/ is in opts[] (a new one must be added
 * there, and so tested). */
static void test_list_complete(void)
{
	char *src = umb_test_src_path("src");
	GDir *d = g_dir_open(src, 0, NULL);
	GRegex *re = g_regex_new("\\{\\s*\"([a-zA-Z0-9-]+)\",[^,]*,[^,]*,\\s*G_OPTION_ARG_DOUBLE\\b", 0, 0, NULL);
	const char *name;
	int found = 0;
	g_assert_nonnull(d);
	while ((name = g_dir_read_name(d))) {
		if (!g_str_has_suffix(name, ".c"))
			continue;
		char *path = g_build_filename(src, name, NULL), *text = NULL;
		g_assert_true(g_file_get_contents(path, &text, NULL, NULL));
		GMatchInfo *mi = NULL;
		g_regex_match(re, text, 0, &mi);
		while (g_match_info_matches(mi)) {
			char *opt = g_match_info_fetch(mi, 1), *dashed = g_strconcat("--", opt, NULL);
			int listed = 0;
			for (size_t i = 0; i < G_N_ELEMENTS(opts); i++)
				listed |= !strcmp(opts[i].name, dashed);
			if (!listed)
				g_error("src/%s: number option %s is not in tests/test-cli-numbers.c", name, dashed);
			found++;
			g_free(dashed);
			g_free(opt);
			g_match_info_next(mi, NULL);
		}
		g_match_info_free(mi);
		g_free(text);
		g_free(path);
	}
	g_assert_cmpint(found, >=, 10);
	g_regex_unref(re);
	g_dir_close(d);
	g_free(src);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/cli-numbers/bad-values", test_bad_values);
	g_test_add_func("/cli-numbers/good-values", test_good_values);
	g_test_add_func("/cli-numbers/list-complete", test_list_complete);
	return g_test_run();
}
