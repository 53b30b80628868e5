/* Test helpers: ERFA-style known-answer checks with explicit tolerances. */
#ifndef UMBRA_TESTUTIL_H
#define UMBRA_TESTUTIL_H

#include <glib.h>
#include <math.h>
#include <stdio.h>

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

#endif
