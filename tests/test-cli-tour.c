/* The command-line tool as a newcomer meets it (issue 14): every command of
 * README.md's tour runs as written, in order, from a temporary copy of the
 * tree, with out/ missing; every help text states units, exit status and an
 * example; every JSON output follows the naming rule of docs/CODING_STYLE.md
 * and carries umbra_version; dropped zero-area triangles are a warning;
 * umbra tables reports traced rays apart from sample rays and keeps nothing
 * half-done when interrupted. */
#include <signal.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <glib.h>
#include <glib/gstdio.h>

#include "testutil.h"

static char *tmpdir;

/* Run argv (argv[0] a program path) in dir; exit status, stdout, stderr. */
static int run_in(const char *dir, char **argv, char **out, char **err)
{
	GError *ge = NULL;
	int status;
	/* as umb_test_run_argv: in sanitizer builds, the leaks inside libOSMesa are not ours */
	char *supp = umb_test_src_path("tests/lsan-osmesa.supp"), *lsan = g_strdup_printf("suppressions=%s", supp);
	char **envp = g_environ_setenv(g_get_environ(), "LSAN_OPTIONS", lsan, FALSE);
	if (!g_spawn_sync(dir, argv, envp, G_SPAWN_SEARCH_PATH, NULL, NULL, out, err, &status, &ge))
		g_error("cannot run %s: %s", argv[0], ge->message);
	g_strfreev(envp);
	g_free(lsan);
	g_free(supp);
	if (!WIFEXITED(status))
		g_error("%s ended on signal %d (a crash?): %s", argv[0], WTERMSIG(status), err && *err ? *err : "");
	return WEXITSTATUS(status);
}

/* The backticked spans of a Markdown table cell, in order. */
static GPtrArray *code_spans(const char *cell)
{
	GPtrArray *a = g_ptr_array_new_with_free_func(g_free);
	const char *p = cell, *q;
	while ((p = strchr(p, '`')) && (q = strchr(p + 1, '`'))) {
		g_ptr_array_add(a, g_strndup(p + 1, (gsize)(q - p - 1)));
		p = q + 1;
	}
	return a;
}

/* Paths a command writes (after -o, --png, --csv, --screenshot). */
static void expect_outputs(const char *dir, char **argv, const char *cmd)
{
	for (int i = 0; argv[i] && argv[i + 1]; i++)
		if (!strcmp(argv[i], "-o") || !strcmp(argv[i], "--png") || !strcmp(argv[i], "--csv") ||
		    !strcmp(argv[i], "--screenshot")) {
			char *p = g_build_filename(dir, argv[i + 1], NULL);
			if (!g_file_test(p, G_FILE_TEST_EXISTS))
				g_error("README tour: '%s' did not write %s", cmd, argv[i + 1]);
			g_free(p);
		}
}

static void copy_tree(const char *dst)
{
	static const char *const parts[] = { "meshes", "tables", "data" };
	for (size_t i = 0; i < G_N_ELEMENTS(parts); i++) {
		char *src = umb_test_src_path(parts[i]);
		char *argv[] = { (char *)"cp", (char *)"-r", src, (char *)dst, NULL };
		g_assert_cmpint(run_in(NULL, argv, NULL, NULL), ==, 0);
		g_free(src);
	}
}

/* Every command of the tour table of README.md, in the order written: the
 * example column's `umbra ...` commands and a headless `xvfb-run ...` of the
 * GUI (when it is built and xvfb-run is there; the interactive one is
 * skipped).  Exit 1 where the row says "(exit 1", else 0; outputs exist. */
static void test_readme_tour(void)
{
	char *readme = umb_test_src_path("README.md"), *text, **lines;
	char *dir = g_build_filename(tmpdir, "tour", NULL);
	const char *bdir = g_getenv("UMBRA_BUILD_DIR");
	char *studio = g_build_filename(bdir ? bdir : "build", "gui", "umbra-studio", NULL);
	char *xvfb = g_find_program_in_path("xvfb-run");
	int in_table = 0, ran = 0;

	g_assert_cmpint(g_mkdir_with_parents(dir, 0755), ==, 0);
	copy_tree(dir);
	g_assert_true(g_file_get_contents(readme, &text, NULL, NULL));
	lines = g_strsplit(text, "\n", -1);
	for (int l = 0; lines[l]; l++) {
		if (g_str_has_prefix(lines[l], "| command | example |")) {
			in_table = 1;
			continue;
		}
		if (!in_table || g_str_has_prefix(lines[l], "|---"))
			continue;
		if (lines[l][0] != '|')
			break;
		char **cells = g_strsplit(lines[l], "|", -1); /* "", command, example, what, "" */
		g_assert_nonnull(cells[1] && cells[2] && cells[3] ? cells[3] : NULL);
		int want = strstr(lines[l], "(exit 1") ? 1 : 0;
		GPtrArray *cmds = code_spans(cells[2]), *what = code_spans(cells[3]);
		for (guint k = 0; k < what->len; k++)
			if (g_str_has_prefix(what->pdata[k], "xvfb-run "))
				g_ptr_array_add(cmds, g_strdup(what->pdata[k]));
		for (guint k = 0; k < cmds->len; k++) {
			const char *c = cmds->pdata[k];
			char **argv = NULL, *o = NULL, *e = NULL;
			int studio_cmd = strstr(c, "build/gui/umbra-studio") != NULL;
			if (!g_str_has_prefix(c, "umbra ") && !studio_cmd)
				continue;
			if (studio_cmd && (!strstr(c, "--quit") || !xvfb || !g_file_test(studio, G_FILE_TEST_IS_EXECUTABLE))) {
				g_test_message("README tour: skipped '%s' (interactive, or no GUI build / xvfb-run)", c);
				continue;
			}
			g_assert_true(g_shell_parse_argv(c, NULL, &argv, NULL));
			for (int i = 0; argv[i]; i++) {
				if (i == 0 && !strcmp(argv[i], "umbra")) {
					g_free(argv[i]);
					argv[i] = g_strdup(umb_test_exe());
				} else if (!strcmp(argv[i], "build/gui/umbra-studio")) {
					g_free(argv[i]);
					argv[i] = g_strdup(studio);
				} else if (i == 0 && !strcmp(argv[i], "xvfb-run")) {
					g_free(argv[i]);
					argv[i] = g_strdup(xvfb);
				}
			}
			int rc = run_in(dir, argv, &o, &e);
			g_test_message("README tour: '%s' -> exit %d", c, rc);
			/* a row's stated exit 1 is its check command's; the others exit 0 */
			int expect = want && g_str_has_prefix(c, "umbra check") ? 1 : 0;
			if (rc != expect)
				g_error("README tour: '%s' exited %d, the README says %d: %s%s", c, rc, expect, o, e);
			expect_outputs(dir, argv, c);
			ran++;
			g_strfreev(argv);
			g_free(o);
			g_free(e);
		}
		g_ptr_array_free(cmds, TRUE);
		g_ptr_array_free(what, TRUE);
		g_strfreev(cells);
	}
	/* 13 rows, 16 umbra commands (merge needs its two parts, sim its plot) */
	g_assert_cmpint(ran, >=, 16);
	g_strfreev(lines);
	g_free(text);
	g_free(readme);
	g_free(dir);
	g_free(studio);
	g_free(xvfb);
}

/* Names listed under a heading line ("Commands:", "Subcommands:", "Models:")
 * of a usage text: the first word of each indented line up to a blank line. */
static GPtrArray *listed(const char *usage, const char *heading)
{
	GPtrArray *a = g_ptr_array_new_with_free_func(g_free);
	char **lines = g_strsplit(usage, "\n", -1);
	int in = 0;
	for (int i = 0; lines[i]; i++) {
		if (!strcmp(lines[i], heading)) {
			in = 1;
			continue;
		}
		if (in && !lines[i][0])
			break;
		if (in) {
			char **w = g_strsplit_set(g_strstrip(lines[i]), " ", 2);
			g_ptr_array_add(a, g_strdup(w[0]));
			g_strfreev(w);
		}
	}
	g_strfreev(lines);
	return a;
}

static void check_help(const char *what, const char *text)
{
	if (!strstr(text, "Units: ") || !strstr(text, "Exit status: ") || !strstr(text, "Example: umbra "))
		g_error("'%s --help' lacks %s%s%s:\n%s", what, strstr(text, "Units: ") ? "" : "a Units: line ",
			strstr(text, "Exit status: ") ? "" : "an Exit status: line ",
			strstr(text, "Example: umbra ") ? "" : "an Example: line", text);
}

/* Every command and subcommand, found from the listings themselves so that
 * a new one is checked too: "Units:", "Exit status:" and "Example: umbra". */
static void test_help_texts(void)
{
	char *top = NULL, *csv = g_build_filename(tmpdir, "series.csv", NULL);
	const char *args[] = { "--help", NULL };
	int n = 0;
	g_assert_cmpint(umb_test_run_argv(&top, NULL, args), ==, 0);
	check_help("umbra", top);
	/* plot draws tables and time series (was described as tables only) */
	g_assert_nonnull(strstr(top, "time series of a simulation CSV"));
	g_assert_true(g_file_set_contents(csv, "time_s,rate_b_x_rad_s\n0,1\n1,2\n", -1, NULL));
	GPtrArray *cmds = listed(top, "Commands:");
	g_assert_cmpint(cmds->len, >=, 9);
	for (guint i = 0; i < cmds->len; i++) {
		const char *c = cmds->pdata[i];
		char *o = NULL;
		const char *a[] = { c, "--help", NULL };
		g_assert_cmpint(umb_test_run_argv(&o, NULL, a), ==, 0);
		check_help(c, o);
		n++;
		const char *heading = !strcmp(c, "table") || !strcmp(c, "albedo") ? "Subcommands:" : !strcmp(c, "env") ? "Models:" : NULL;
		if (heading) {
			GPtrArray *subs = listed(o, heading);
			g_assert_cmpint(subs->len, >=, 5);
			for (guint k = 0; k < subs->len; k++) {
				char *so = NULL, *name = g_strdup_printf("%s %s", c, (char *)subs->pdata[k]);
				const char *sa[] = { c, subs->pdata[k], "--help", NULL };
				g_assert_cmpint(umb_test_run_argv(&so, NULL, sa), ==, 0);
				check_help(name, so);
				n++;
				g_free(so);
				g_free(name);
			}
			g_ptr_array_free(subs, TRUE);
		}
		if (!strcmp(c, "plot")) {
			/* the two kinds: a table and a time series */
			const char *kinds[][4] = { { "plot", "tables/kepler-srp-10deg.utab", "--help", NULL },
						   { "plot", csv, "--help", NULL } };
			for (int k = 0; k < 2; k++) {
				char *ko = NULL;
				g_assert_cmpint(umb_test_run_argv(&ko, NULL, kinds[k]), ==, 0);
				check_help(k ? "plot OUT.csv" : "plot TABLE", ko);
				n++;
				g_free(ko);
			}
		}
		g_free(o);
	}
	g_test_message("%d help texts checked", n);
	g_assert_cmpint(n, >=, 26);
	g_ptr_array_free(cmds, TRUE);
	g_free(top);
	g_free(csv);
}

/* The JSON rule: keys snake_case, a unit suffix where a value has a unit
 * (letters, digits and '_' only, starting lower case: f107_sfu, irradiance_W_m2,
 * time_of_day_s), and "umbra_version" as the first key of every document.
 * The objects "channels" and "provenance" are maps keyed by a table's own
 * names (Fx, mesh.sha256), written as the table spells them. */
/* Offset of the '}' closing the flat object that starts at text[pos]. */
static gint skip_flat_object(const char *text, gint pos)
{
	int in_str = 0;
	for (gint i = pos + 1; text[i]; i++) {
		if (in_str && text[i] == '\\')
			i++;
		else if (text[i] == '"')
			in_str = !in_str;
		else if (!in_str && text[i] == '}')
			return i;
	}
	g_error("unterminated JSON object");
}

/* No number in text is a negative zero ("-0", "-0.0", "-0e+00"): JSON readers and CSV
 * importers take it, but in a diff or a GMAT/xarray import it reads as a sign bug, so every
 * writer prints 0 for any zero (umb_plus_zero, umbra/cnum.h).  before: what precedes a number
 * (a JSON value follows '[', ':' or ','; a CSV field starts a line or follows ','). */
static void no_negative_zero(const char *what, const char *text, const char *before)
{
	char *pat = g_strconcat("(", before, ")-0(\\.0*)?([eE][-+]?[0-9]+)?(?![0-9.eE])", NULL);
	GRegex *re = g_regex_new(pat, G_REGEX_MULTILINE, 0, NULL);
	GMatchInfo *mi = NULL;
	g_assert_nonnull(re);
	if (g_regex_match(re, text, 0, &mi)) {
		gint at;
		g_match_info_fetch_pos(mi, 0, &at, NULL);
		g_error("%s: a negative zero at byte %d: ...%.60s...", what, at, text + at);
	}
	g_match_info_free(mi);
	g_regex_unref(re);
	g_free(pat);
}

static void check_json(const char *what, const char *text)
{
	GRegex *key = g_regex_new("\"([^\"]*)\":\\s*", 0, 0, NULL);
	GRegex *rule = g_regex_new("^[a-z][a-z0-9]*(_[A-Za-z0-9]+)*$", 0, 0, NULL);
	GMatchInfo *mi = NULL;
	int first = 1, keys = 0;
	gint pos = 0, end;
	while (g_regex_match_full(key, text, -1, pos, 0, &mi, NULL)) {
		char *k = g_match_info_fetch(mi, 1);
		g_match_info_fetch_pos(mi, 0, NULL, &end);
		pos = end;
		if (first && strcmp(k, "umbra_version"))
			g_error("%s: the first key is '%s', not umbra_version:\n%s", what, k, text);
		first = 0;
		if (!g_regex_match(rule, k, 0, NULL))
			g_error("%s: JSON key '%s' breaks the naming rule (docs/CODING_STYLE.md)", what, k);
		if ((!strcmp(k, "channels") || !strcmp(k, "provenance")) && text[pos] == '{')
			pos = skip_flat_object(text, pos); /* maps of the table's own names */
		keys++;
		g_free(k);
		g_match_info_free(mi);
		mi = NULL;
	}
	g_match_info_free(mi);
	g_assert_cmpint(keys, >, 1);
	g_regex_unref(key);
	g_regex_unref(rule);
	no_negative_zero(what, text, "[\\[:,]\\s*");
}

static void test_json_keys(void)
{
	char *out = g_build_filename(tmpdir, "json", NULL), *sum = g_build_filename(out, "summary.json", NULL);
	const char *const runs[][12] = {
		{ "info", "meshes/generated/sat.obj", "--json", "--materials", "meshes/generated/sat.materials.ini", NULL },
		{ "check", "meshes/generated/sat.obj", "--json", "--facets", NULL },
		{ "table", "info", "tables/kepler-srp-10deg.utab", "--json", NULL },
		{ "table", "get", "tables/kepler-srp-10deg.utab", "--azel", "30", "-20", "--json", NULL },
		{ "table", "check", "tables/cubesat-1u-area-10deg.utab", "meshes/nasa42/Cubesat_1U.obj", "-n", "10", "--json", NULL },
		/* the zonal field on the x axis: accel_m_s2 y is -0.0 before it is printed */
		{ "env", "gravity", "--model", "simple6", "--ecef", "7000000,0,0", NULL },
	};
	for (size_t i = 0; i < G_N_ELEMENTS(runs); i++) {
		char *o = NULL;
		int rc = umb_test_run_argv(&o, NULL, runs[i]);
		g_assert_cmpint(rc, <=, 1);
		check_json(runs[i][0], o);
		g_free(o);
	}
	/* every env model, run with the example of its own help text */
	char *envh = NULL;
	const char *ea[] = { "env", "--help", NULL };
	g_assert_cmpint(umb_test_run_argv(&envh, NULL, ea), ==, 0);
	GPtrArray *models = listed(envh, "Models:");
	for (guint k = 0; k < models->len; k++) {
		char *h = NULL, *o = NULL, **argv = NULL;
		const char *ha[] = { "env", models->pdata[k], "--help", NULL };
		g_assert_cmpint(umb_test_run_argv(&h, NULL, ha), ==, 0);
		char *ex = strstr(h, "Example: umbra ");
		g_assert_nonnull(ex);
		char *eol = strchr(ex, '\n');
		char *line = g_strndup(ex + strlen("Example: umbra "), eol ? (gsize)(eol - ex) - strlen("Example: umbra ") : strlen(ex));
		g_assert_true(g_shell_parse_argv(line, NULL, &argv, NULL));
		g_assert_cmpint(umb_test_run_argv(&o, NULL, (const char *const *)argv), ==, 0);
		check_json(line, o);
		g_strfreev(argv);
		g_free(line);
		g_free(h);
		g_free(o);
	}
	g_ptr_array_free(models, TRUE);
	g_free(envh);
	const char *sim[] = { "sim", "data/scenarios/kepler-leo-pd.ini", "-o", out, "--duration", "1", "--quiet", NULL };
	char *text = NULL;
	g_assert_cmpint(umb_test_run_argv(NULL, NULL, sim), ==, 0);
	g_assert_true(g_file_get_contents(sum, &text, NULL, NULL));
	check_json("sim summary.json", text);
	g_free(text);
	/* its CSV too: t_mag_b_x_Nm is -0.0 (a product with a zero factor) in the first second */
	char *csv = g_build_filename(out, "kepler.csv", NULL);
	g_assert_true(g_file_get_contents(csv, &text, NULL, NULL));
	no_negative_zero("sim kepler.csv", text, "^|,");
	g_free(text);
	g_free(csv);
	g_free(sum);
	g_free(out);
}

/* Kepler.obj's 20 zero-area triangles: a warning and exit 0 (the bootstrap
 * demo's mesh); --strict refuses the mesh. */
static void test_degenerate_warning(void)
{
	char *e = NULL;
	const char *ok[] = { "check", "meshes/nasa42/Kepler.obj", "--materials", "meshes/nasa42/Kepler.materials.ini", NULL };
	const char *info[] = { "info", "meshes/nasa42/Kepler.obj", NULL };
	const char *strict[] = { "check", "meshes/nasa42/Kepler.obj", "--strict", NULL };
	g_assert_cmpint(umb_test_run_argv(NULL, &e, ok), ==, 0);
	g_assert_nonnull(strstr(e, "warning: meshes/nasa42/Kepler.obj: 20 degenerate triangle(s) dropped"));
	g_free(e);
	g_assert_cmpint(umb_test_run_argv(NULL, NULL, info), ==, 0);
	g_assert_cmpint(umb_test_run_argv(NULL, NULL, strict), ==, 2);
	/* the check report says what shadowed m^2 of lit facets means */
	char *o = NULL;
	const char *sat[] = { "check", "meshes/generated/sat.obj", NULL };
	g_assert_cmpint(umb_test_run_argv(&o, NULL, sat), ==, 0);
	g_assert_nonnull(strstr(o, "shadowed m^2 the front-facing area in shadow"));
	g_free(o);
}

/* The summary keeps sample rays, traced rays and traced rays/s apart; the
 * output folder is created. */
static void test_tables_summary(void)
{
	char *p = g_build_filename(tmpdir, "new", "folder", "sat.utab", NULL), *o = NULL;
	const char *args[] = { "tables", "meshes/generated/sat.obj", "--kind", "area", "--step-deg", "30", "-o", p, NULL };
	g_assert_cmpint(umb_test_run_argv(&o, NULL, args), ==, 0);
	g_assert_true(g_file_test(p, G_FILE_TEST_EXISTS));
	GRegex *re = g_regex_new("([0-9]+) sample rays, ([0-9]+) traced \\(the rest decided without a ray\\), "
				 "[0-9.]+ s, [0-9.e+]+ traced rays/s", 0, 0, NULL);
	GMatchInfo *mi;
	if (!g_regex_match(re, o, 0, &mi))
		g_error("tables summary: %s", o);
	char *s = g_match_info_fetch(mi, 1), *t = g_match_info_fetch(mi, 2);
	g_assert_cmpuint(g_ascii_strtoull(t, NULL, 10), <=, g_ascii_strtoull(s, NULL, 10));
	g_free(s);
	g_free(t);
	g_match_info_free(mi);
	g_regex_unref(re);
	g_free(o);
	g_free(p);
}

/* SIGINT during umbra tables: exit 130, the directions done reported,
 * nothing written and no temporary file. */
static void test_tables_interrupt(void)
{
	char *dir = g_build_filename(tmpdir, "tint", NULL), *p = g_build_filename(dir, "hst.utab", NULL);
	char *top = umb_test_src_path("."), *e = NULL;
	const char *argv[] = { umb_test_exe(), "tables", "meshes/nasa42/HST.obj", "--kind", "srp", "--step-deg", "1",
			       "--rays-across", "400", "--threads", "1", "-o", p, NULL };
	GPid pid;
	int err_fd, status;
	GError *ge = NULL;
	g_assert_cmpint(g_mkdir_with_parents(dir, 0755), ==, 0);
	if (!g_spawn_async_with_pipes(top, (char **)argv, NULL, G_SPAWN_DO_NOT_REAP_CHILD, NULL, NULL, &pid, NULL,
				      NULL, &err_fd, &ge))
		g_error("spawn: %s", ge->message);
	g_usleep(3000000);
	kill(pid, SIGINT);
	g_assert_cmpint(waitpid(pid, &status, 0), ==, pid);
	g_spawn_close_pid(pid);
	{
		GIOChannel *ch = g_io_channel_unix_new(err_fd);
		g_io_channel_read_to_end(ch, &e, NULL, NULL);
		g_io_channel_unref(ch);
		close(err_fd);
	}
	g_assert_true(WIFEXITED(status));
	if (WEXITSTATUS(status) != 130 || !strstr(e, "interrupted by signal 2 after "))
		g_error("umbra tables under SIGINT: exit %d, stderr %s", WEXITSTATUS(status), e);
	g_assert_nonnull(strstr(e, "nothing written"));
	GDir *d = g_dir_open(dir, 0, NULL);
	g_assert_null(g_dir_read_name(d)); /* no table, no temporary file */
	g_dir_close(d);
	g_free(e);
	g_free(top);
	g_free(p);
	g_free(dir);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	tmpdir = g_dir_make_tmp("umbra-cli-tour-XXXXXX", NULL);
	g_test_add_func("/cli/readme-tour", test_readme_tour);
	g_test_add_func("/cli/help-texts", test_help_texts);
	g_test_add_func("/cli/json-keys", test_json_keys);
	g_test_add_func("/cli/degenerate-warning", test_degenerate_warning);
	g_test_add_func("/cli/tables-summary", test_tables_summary);
	g_test_add_func("/cli/tables-interrupt", test_tables_interrupt);
	int rc = g_test_run();
	char *cmd = g_strdup_printf("rm -rf '%s'", tmpdir);
	if (system(cmd)) {}
	g_free(cmd);
	return rc;
}
