/* Test helpers: ERFA-style known-answer checks with explicit tolerances. */
#ifndef UMBRA_TESTUTIL_H
#define UMBRA_TESTUTIL_H

#include <glib.h>
#include <math.h>
#include <stdio.h>
#include <sys/wait.h>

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

/* Path of the umbra executable under test (from the environment). */
static inline const char *umb_test_exe(void)
{
	const char *exe = g_getenv("UMBRA_EXE");
	return exe ? exe : "umbra";
}

/* Run the umbra executable with argv (NULL-terminated, without the program
 * name) in the source tree; returns the exit status (128 when killed) and
 * fills *out / *err_out with stdout / stderr when not NULL (g_free). */
static inline int umb_test_run_argv(char **out, char **err_out, const char *const *args)
{
	GPtrArray *argv = g_ptr_array_new();
	GError *ge = NULL;
	int status = -1;
	char *o = NULL, *e = NULL, *top = umb_test_src_path(".");
	g_ptr_array_add(argv, (gpointer)umb_test_exe());
	for (int i = 0; args[i]; i++)
		g_ptr_array_add(argv, (gpointer)args[i]);
	g_ptr_array_add(argv, NULL);
	if (!g_spawn_sync(top, (char **)argv->pdata, NULL, G_SPAWN_DEFAULT, NULL, NULL, &o, &e, &status, &ge))
		g_error("cannot run %s: %s", umb_test_exe(), ge->message);
	g_free(top);
	g_ptr_array_free(argv, TRUE);
	if (out) *out = o; else g_free(o);
	if (err_out) *err_out = e; else g_free(e);
	return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

#endif
