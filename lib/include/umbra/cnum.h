/* Umbra: numbers read and written in the C locale, whatever LC_NUMERIC the program runs with.
 *
 * A program that calls setlocale(LC_ALL, "") (GTK does, and the umbra CLI does for the
 * character set) gets the user's decimal separator in strtod() and printf("%g"): under
 * de_DE.UTF-8 strtod("1.5") stops at the '.', and printf("%g", 1.5) writes "1,5".  Every
 * number that Umbra reads from a file or writes into one (meshes, tables, CSV, JSON, grids,
 * coefficient files) goes through these functions instead, so files mean the same and
 * output bytes are identical in every locale.
 *
 * They switch the calling thread to the "C" locale for the duration of the call
 * (POSIX newlocale/uselocale), so they are safe in threads and never touch the process
 * locale.  With glibc the "C" locale object is static (newlocale returns it without
 * allocating), so a call costs a few nanoseconds more than the plain function
 * (tests/bench-cnum.c).
 */
#ifndef UMBRA_CNUM_H
#define UMBRA_CNUM_H

#include <locale.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/* strtod() with '.' as the decimal separator in every locale.  Same contract as strtod:
 * s: text (leading white space skipped; decimal, hex, "inf", "nan" accepted); end (may be
 * NULL): set to the first character not used, or to s when nothing was converted.
 * Returns the value; on overflow +-HUGE_VAL and on underflow a value of at most the
 * smallest normal magnitude, both with errno = ERANGE; errno is otherwise left as it was.
 * "1,5" converts as 1 with end at the ','. */
double umb_strtod_c(const char *s, char **end);

/* snprintf()/vsnprintf() in the C locale (the decimal separator of %f %e %g %a is '.').
 * Same arguments and return value as snprintf: the length the full output would have,
 * negative on an encoding error. */
int umb_snprintf_c(char *buf, size_t n, const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));
int umb_vsnprintf_c(char *buf, size_t n, const char *fmt, va_list ap)
	__attribute__((format(printf, 3, 0)));

/* fprintf()/vfprintf() in the C locale.  Returns the number of bytes written, negative on
 * a write error (errno set by the stream), as fprintf. */
int umb_fprintf_c(FILE *f, const char *fmt, ...)
	__attribute__((format(printf, 2, 3)));
int umb_vfprintf_c(FILE *f, const char *fmt, va_list ap)
	__attribute__((format(printf, 2, 0)));

/* The C locale made current for the calling thread between umb_cnum_enter and
 * umb_cnum_leave: for code that formats or parses numbers inside a library Umbra does not
 * control (assimp's exporters write with the thread's locale), and for a writer's loop of
 * many numbers.  Caller-owned; the fields are private. */
struct umb_cnum_scope {
	locale_t c_, old_;
};

/* Enter the C locale for this thread.  Returns 0, or -1 with errno = ENOMEM (the thread's
 * locale unchanged; umb_cnum_leave is then a no-op). */
int umb_cnum_enter(struct umb_cnum_scope *s);

/* Go back to the locale the thread had at umb_cnum_enter.  errno is preserved. */
void umb_cnum_leave(struct umb_cnum_scope *s);

/* v, with a negative zero made +0 (every other value, NaN included, unchanged).  Writers of
 * JSON, CSV and other text files pass their numbers through it: "-0" is a valid number, but
 * in a diff, a GMAT or xarray import or a reviewer's eye it reads as a sign bug (a product
 * with a negative zero factor, -0.0 * x).  umb_fmt_g17 itself stays printf's "%.17g". */
static inline double umb_plus_zero(double v)
{
	return v == 0.0 ? 0.0 : v;
}

/* Characters umb_fmt_g17 needs, with the terminating NUL ("-2.2250738585072014e-308"). */
#define UMB_FMT_G17_LEN 32

/* Write v as "%.17g" in the C locale into buf (round-trips every finite double exactly
 * through umb_strtod_c; "inf", "-inf", "nan" otherwise).  Returns buf. */
char *umb_fmt_g17(char buf[UMB_FMT_G17_LEN], double v);

/* umb_fmt_g17 returning the length written (0 if nothing could be written).  The same
 * bytes as snprintf "%.17g" in the C locale; for 0 and 1e-30 <= |v| < 2^53 they come from exact
 * integer arithmetic (round to nearest, ties to even, as glibc), ~10x faster than printf,
 * other values go through printf. */
int umb_fmt_g17_n(char buf[UMB_FMT_G17_LEN], double v);

#ifdef __cplusplus
}
#endif

#endif
