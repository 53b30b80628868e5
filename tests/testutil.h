/* Test helpers: ERFA-style known-answer checks with explicit tolerances. */
#ifndef UMBRA_TESTUTIL_H
#define UMBRA_TESTUTIL_H

#include <glib.h>
#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <sys/wait.h>

#include "umbra/cnum.h"

/* Every test program runs in the locale its environment names, as the umbra CLI and Umbra
 * Studio do (g_test_init does not call setlocale): the suite's second run under
 * LC_ALL=de_DE.UTF-8 (tools/bootstrap test) then reads and writes every file with a
 * comma-decimal LC_NUMERIC, and whatever is not locale-independent fails there. */
__attribute__((constructor)) static void umb_test_env_locale(void)
{
	setlocale(LC_ALL, "");
}

/* Fail unless |val - ok| <= tol (absolute).  what names the quantity. */
#define umb_assert_abs(val, ok, tol, what) do { \
	double v_ = (val), o_ = (ok), t_ = (tol); \
	if (!(fabs(v_ - o_) <= t_)) \
		g_error("%s: got %.17g, expected %.17g, |diff| %.3g > tol %.3g (%s:%d)", \
			(what), v_, o_, fabs(v_ - o_), t_, __FILE__, __LINE__); \
} while (0)

/* Fail unless |val - ok| <= tol |ok| (relative; absolute tol when ok == 0). */
#define umb_assert_rel(val, ok, tol, what) do { \
	double v_ = (val), o_ = (ok), t_ = (tol); \
	double s_ = fabs(o_) > 0 ? fabs(o_) : 1.0; \
	if (!(fabs(v_ - o_) <= t_ * s_)) \
		g_error("%s: got %.17g, expected %.17g, rel diff %.3g > tol %.3g (%s:%d)", \
			(what), v_, o_, fabs(v_ - o_) / s_, t_, __FILE__, __LINE__); \
} while (0)

/* Path of a file in the source tree (g_free the result). */
static inline char *umb_test_src_path(const char *rel)
{
	const char *top = g_getenv("UMBRA_SOURCE_DIR");
	return g_build_filename(top ? top : ".", rel, NULL);
}

/* A python3 that imports every module of `modules` ("numpy" or "h5py,
 * xarray"): the one on PATH, else the system one; NULL when none does
 * (g_free the result). */
static inline char *umb_test_find_python(const char *modules)
{
	const char *cands[] = { "python3", "/usr/bin/python3" };
	char *code = g_strdup_printf("import %s", modules);
	for (size_t i = 0; i < G_N_ELEMENTS(cands); i++) {
		char *exe = g_find_program_in_path(cands[i]);
		if (!exe)
			continue;
		char *argv[] = { exe, "-c", code, NULL };
		int status = -1;
		if (g_spawn_sync(NULL, argv, NULL, G_SPAWN_STDOUT_TO_DEV_NULL | G_SPAWN_STDERR_TO_DEV_NULL,
				 NULL, NULL, NULL, NULL, &status, NULL) && g_spawn_check_wait_status(status, NULL)) {
			g_free(code);
			return exe;
		}
		g_free(exe);
	}
	g_free(code);
	return NULL;
}

/* Remove a test's temporary folder and everything in it. */
static inline void umb_test_rm_rf(const char *dir)
{
	char *argv[] = { "rm", "-rf", "--", (char *)dir, NULL };
	int status = -1;
	if (!g_spawn_sync(NULL, argv, NULL, G_SPAWN_SEARCH_PATH, NULL, NULL, NULL, NULL, &status, NULL) ||
	    !g_spawn_check_wait_status(status, NULL))
		g_error("cannot remove %s", dir);
}

/* Path of the umbra executable under test (from the environment). */
static inline const char *umb_test_exe(void)
{
	const char *exe = g_getenv("UMBRA_EXE");
	return exe ? exe : "umbra";
}

/* Run the umbra executable with args (NULL-terminated, without the program
 * name) in the source tree; returns the exit status and fills *out / *err_out
 * with stdout / stderr when not NULL (g_free).  A process that cannot be
 * started or that ends on a signal (a crash) fails the test: no caller
 * accepts a crash as an outcome.  stderr, when not empty, is logged as a
 * TAP comment.  In sanitizer builds LSAN_OPTIONS (when not set already)
 * suppresses the leaks inside libOSMesa (--png), which are not ours. */
static inline int umb_test_run_argv(char **out, char **err_out, const char *const *args)
{
	GPtrArray *argv = g_ptr_array_new();
	GError *ge = NULL;
	int status = -1;
	char *o = NULL, *e = NULL, *top = umb_test_src_path(".");
	char *supp = umb_test_src_path("tests/lsan-osmesa.supp");
	char *lsan = g_strdup_printf("suppressions=%s", supp);
	char **envp = g_environ_setenv(g_get_environ(), "LSAN_OPTIONS", lsan, FALSE);
	g_ptr_array_add(argv, (gpointer)umb_test_exe());
	for (int i = 0; args[i]; i++)
		g_ptr_array_add(argv, (gpointer)args[i]);
	g_ptr_array_add(argv, NULL);
	if (!g_spawn_sync(top, (char **)argv->pdata, envp, G_SPAWN_DEFAULT, NULL, NULL, &o, &e, &status, &ge))
		g_error("cannot run %s: %s", umb_test_exe(), ge->message);
	if (!WIFEXITED(status))
		g_error("umbra %s did not exit normally (signal %d: a crash?); stderr: %s",
			args[0] ? args[0] : "", WIFSIGNALED(status) ? WTERMSIG(status) : -1, e ? e : "");
	if (e && *e)
		g_test_message("umbra %s: exit %d, stderr: %s", args[0] ? args[0] : "",
			       WEXITSTATUS(status), e);
	g_strfreev(envp);
	g_free(lsan);
	g_free(supp);
	g_free(top);
	g_ptr_array_free(argv, TRUE);
	if (out) *out = o; else g_free(o);
	if (err_out) *err_out = e; else g_free(e);
	return WEXITSTATUS(status);
}

/* The same with the arguments listed: umb_test_run(&out, &err, "info",
 * path, "--json", NULL).  The list ends with NULL. */
static inline int umb_test_run(char **out, char **err_out, const char *first, ...)
	__attribute__((sentinel));
static inline int umb_test_run(char **out, char **err_out, const char *first, ...)
{
	GPtrArray *args = g_ptr_array_new();
	va_list ap;
	va_start(ap, first);
	for (const char *a = first; a; a = va_arg(ap, const char *))
		g_ptr_array_add(args, (gpointer)a);
	va_end(ap);
	g_ptr_array_add(args, NULL);
	int rc = umb_test_run_argv(out, err_out, (const char *const *)args->pdata);
	g_ptr_array_free(args, TRUE);
	return rc;
}

/* g_strdup_printf and sscanf in the C locale, for numbers a test writes into command lines
 * and fixture files or reads back from the tool's output: the suite also runs under
 * LC_ALL=de_DE.UTF-8, where plain printf writes "1,5". */
static inline char *umb_test_strdup_printf_c(const char *fmt, ...)
	__attribute__((format(printf, 1, 2)));
static inline char *umb_test_strdup_printf_c(const char *fmt, ...)
{
	struct umb_cnum_scope cs;
	va_list ap;
	g_assert_cmpint(umb_cnum_enter(&cs), ==, 0);
	va_start(ap, fmt);
	char *s = g_strdup_vprintf(fmt, ap);
	va_end(ap);
	umb_cnum_leave(&cs);
	return s;
}

/* g_test_message in the C locale.  The VALIDATION lines that tools/validation-report.py turns
 * into docs/validation.md, and every other figure a test logs, are then the same bytes under
 * LC_ALL=de_DE.UTF-8 as in C ("3.03e-08", not "3,03e-08"): every test that includes this
 * header gets it through the macro below, without a special call to remember. */
static inline void umb_test_message_c(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static inline void umb_test_message_c(const char *fmt, ...)
{
	struct umb_cnum_scope cs;
	va_list ap;
	g_assert_cmpint(umb_cnum_enter(&cs), ==, 0);
	va_start(ap, fmt);
	char *s = g_strdup_vprintf(fmt, ap);
	va_end(ap);
	umb_cnum_leave(&cs);
	(g_test_message)("%s", s); /* the parentheses call GLib's function, not the macro */
	g_free(s);
}
#define g_test_message(...) umb_test_message_c(__VA_ARGS__)

static inline int umb_test_sscanf_c(const char *text, const char *fmt, ...)
	__attribute__((format(scanf, 2, 3)));
static inline int umb_test_sscanf_c(const char *text, const char *fmt, ...)
{
	struct umb_cnum_scope cs;
	va_list ap;
	g_assert_cmpint(umb_cnum_enter(&cs), ==, 0);
	va_start(ap, fmt);
	int n = vsscanf(text, fmt, ap);
	va_end(ap);
	umb_cnum_leave(&cs);
	return n;
}

/* Make a locale whose decimal separator is ',' current for the whole process (de_DE.UTF-8,
 * or another installed comma locale) and return its name; the caller goes back with
 * setlocale(LC_ALL, "C").  Returns NULL, locale unchanged, when none is installed: the
 * caller skips, except where UMBRA_NEED_COMMA_LOCALE is set (tools/bootstrap test, which
 * generates de_DE.UTF-8), where its absence fails the test. */
static inline const char *umb_test_comma_locale(void)
{
	static const char *const names[] = { "de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8",
					     "nl_NL.UTF-8", "de_DE", NULL };
	for (int i = 0; names[i]; i++) {
		if (!setlocale(LC_ALL, names[i]))
			continue;
		if (!strcmp(localeconv()->decimal_point, ","))
			return names[i];
		setlocale(LC_ALL, "C");
	}
	if (g_getenv("UMBRA_NEED_COMMA_LOCALE"))
		g_error("no comma-decimal locale installed (UMBRA_NEED_COMMA_LOCALE is set): "
			"localedef -i de_DE -f UTF-8 de_DE.UTF-8");
	return NULL;
}

#endif
