/* C-locale numbers (umbra/cnum.h): parsing and printing give the same answer in a
 * comma-decimal locale as in "C".  The known answers are C99 strtod/printf semantics
 * (ISO C 7.22.1.3, 7.21.6.1) with '.' as the radix character; a double printed with 17
 * significant digits converts back to the same double (IEEE 754-2008 5.12.2), so the
 * round trip is exact (tolerance zero).  Each comma-locale case first checks that plain
 * libc really uses ',' there, so it can tell a C-locale helper from a plain one. */
#include <errno.h>
#include <float.h>
#include <locale.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include <glib.h>

#include "umbra/cnum.h"
#include "umbra/status.h"
#include "testutil.h"

/* Enter a comma locale and confirm libc now uses ','; 0 when the test must skip. */
static int enter_comma(void)
{
	const char *name = umb_test_comma_locale();
	if (!name) {
		g_test_skip("no comma-decimal locale installed (localedef -i de_DE -f UTF-8 de_DE.UTF-8)");
		return 0;
	}
	char buf[16];
	snprintf(buf, sizeof buf, "%.1f", 1.5);
	g_assert_cmpstr(buf, ==, "1,5");
	g_assert_cmpfloat(strtod("1,5", NULL), ==, 1.5);
	return 1;
}

static void leave_comma(void)
{
	setlocale(LC_ALL, "C");
}

/* '.' is the decimal separator and ',' ends the number, in "C" and in the comma locale;
 * the thread's locale is the comma locale again after each call. */
static void check_parse_dot(void)
{
	char *end;
	const char *s = "1.5";
	g_assert_cmpfloat(umb_strtod_c(s, &end), ==, 1.5);
	g_assert_true(end == s + 3);
	s = "1,5";
	g_assert_cmpfloat(umb_strtod_c(s, &end), ==, 1.0);
	g_assert_true(end == s + 1);
	s = " \t-2.5e-3x";
	g_assert_cmpfloat(umb_strtod_c(s, &end), ==, -2.5e-3);
	g_assert_cmpint(*end, ==, 'x');
	g_assert_cmpfloat(umb_strtod_c("0x1.8p1", NULL), ==, 3.0);
	g_assert_true(isinf(umb_strtod_c("-inf", NULL)));
	g_assert_true(isnan(umb_strtod_c("nan", NULL)));
}

static void test_parse_c(void)
{
	check_parse_dot();
}

static void test_parse_comma(void)
{
	if (!enter_comma())
		return;
	check_parse_dot();
	/* the comma locale is still current for the thread and the process */
	g_assert_cmpstr(localeconv()->decimal_point, ==, ",");
	g_assert_cmpfloat(strtod("2,25", NULL), ==, 2.25);
	leave_comma();
}

/* errno and end as strtod: ERANGE on overflow and underflow, untouched otherwise, end = s
 * when nothing converts. */
static void test_parse_errno(void)
{
	int comma = enter_comma();
	char *end;
	const char *s = "abc";
	errno = EDOM;
	g_assert_cmpfloat(umb_strtod_c(s, &end), ==, 0.0);
	g_assert_true(end == s);
	errno = EDOM;
	g_assert_cmpfloat(umb_strtod_c("2.5", NULL), ==, 2.5);
	g_assert_cmpint(errno, ==, EDOM);
	errno = 0;
	g_assert_cmpfloat(umb_strtod_c("1e999", &end), ==, HUGE_VAL);
	g_assert_cmpint(errno, ==, ERANGE);
	g_assert_cmpint(*end, ==, '\0');
	errno = 0;
	double tiny = umb_strtod_c("1e-400", NULL);
	g_assert_cmpint(errno, ==, ERANGE);
	g_assert_cmpfloat(fabs(tiny), <=, DBL_MIN);
	errno = 0;
	s = "";
	g_assert_cmpfloat(umb_strtod_c(s, &end), ==, 0.0);
	g_assert_true(end == s);
	if (comma)
		leave_comma();
}

/* xorshift64*: reproducible bit patterns */
static uint64_t next_bits(uint64_t *s)
{
	*s ^= *s >> 12;
	*s ^= *s << 25;
	*s ^= *s >> 27;
	return *s * 2685821657736338717ull;
}

/* Every double (random bit patterns over all exponents, and the edge values) printed by
 * umb_fmt_g17 in the comma locale has no ',' and converts back to the same bits. */
static void test_roundtrip(void)
{
	if (!enter_comma())
		return;
	static const double edge[] = { 0.0, -0.0, 0.1, 1.5, -1.5, 1e300, DBL_MAX, -DBL_MAX, DBL_MIN,
				       4.9406564584124654e-324, 2.2250738585072009e-308, 1.0 / 3.0,
				       299792458.0, 6.02214076e23 };
	uint64_t seed = 0x9e3779b97f4a7c15ull;
	char buf[UMB_FMT_G17_LEN];
	size_t n = 0;
	for (size_t i = 0; i < G_N_ELEMENTS(edge) + 20000; i++) {
		double v;
		if (i < G_N_ELEMENTS(edge)) {
			v = edge[i];
		} else {
			uint64_t b = next_bits(&seed);
			memcpy(&v, &b, sizeof v);
			if (!isfinite(v))
				continue;
		}
		umb_fmt_g17(buf, v);
		g_assert_null(strchr(buf, ','));
		char *end;
		double back = umb_strtod_c(buf, &end);
		g_assert_cmpint(*end, ==, '\0');
		if (memcmp(&back, &v, sizeof v))
			g_error("round trip of %a: printed %s, read back %a", v, buf, back);
		n++;
	}
	g_assert_cmpuint(n, >, 19000);
	umb_fmt_g17(buf, -INFINITY);
	g_assert_cmpstr(buf, ==, "-inf");
	leave_comma();
}

/* snprintf/fprintf in the C locale: the exact bytes of C's %f %g %e, the snprintf return
 * value on truncation, and a file's bytes. */
static void test_print(void)
{
	if (!enter_comma())
		return;
	char buf[64];
	int r = umb_snprintf_c(buf, sizeof buf, "%.3f|%g|%e|%s", 1.5, 0.25, -2.0, "x,y");
	g_assert_cmpstr(buf, ==, "1.500|0.25|-2.000000e+00|x,y");
	g_assert_cmpint(r, ==, (int)strlen(buf));
	r = umb_snprintf_c(buf, 4, "%.17g", 0.1);
	g_assert_cmpint(r, ==, 19); /* "0.10000000000000001" */
	g_assert_cmpstr(buf, ==, "0.1");

	FILE *f = tmpfile();
	g_assert_nonnull(f);
	r = umb_fprintf_c(f, "%.17g,%.2f\n", 0.5, 1e3);
	g_assert_cmpint(r, ==, 12);
	rewind(f);
	char line[64] = "";
	g_assert_nonnull(fgets(line, sizeof line, f));
	g_assert_cmpstr(line, ==, "0.5,1000.00\n");
	fclose(f);
	g_assert_cmpstr(localeconv()->decimal_point, ==, ",");
	leave_comma();
}

/* umb_fmt_g17_n (exact integer arithmetic for 1e-30 <= |v| < 2^53, printf elsewhere)
 * gives the very bytes of libc's "%.17g" in the C locale (the known answer: glibc's
 * exact, round-to-nearest-even conversion), tolerance zero, for values of every kind
 * where an approximate conversion would go wrong: random bit patterns, log-uniform
 * magnitudes 1e-35..1e20 of both signs, exact binary fractions odd / 2^s (their
 * 18th significant digit is often an exact 5: the ties), the neighbours of powers of
 * ten (the exponent decided after rounding, "0.0001" from 9.99...e-5), integers and
 * cents, and the edges of the exact range. */
static void test_g17_bytes(void)
{
	uint64_t seed = 0x2545f4914f6cdd1dull;
	size_t n = 0;
	char want[64], got[UMB_FMT_G17_LEN];
	for (int i = 0; i < 40000; i++) {
		double v[8];
		uint64_t b = next_bits(&seed);
		memcpy(&v[0], &b, sizeof v[0]);
		v[1] = pow(10, -35 + 55 * (double)(next_bits(&seed) >> 11) / 9007199254740992.0) *
		       (next_bits(&seed) & 1 ? -1 : 1);
		v[2] = ldexp((double)((next_bits(&seed) >> (11 + next_bits(&seed) % 50)) | 1), -(int)(1 + next_bits(&seed) % 120));
		double p = pow(10, (int)(next_bits(&seed) % 50) - 32);
		v[3] = nextafter(p, 0);
		v[4] = p;
		v[5] = nextafter(p, 1e300);
		v[6] = (double)(next_bits(&seed) % 100000) / 100.0;
		v[7] = (double)(int64_t)(next_bits(&seed) >> (next_bits(&seed) % 64));
		for (int k = 0; k < 8; k++) {
			if (!isfinite(v[k]))
				continue;
			int len = umb_fmt_g17_n(got, v[k]);
			umb_snprintf_c(want, sizeof want, "%.17g", v[k]);
			if (strcmp(got, want) || len != (int)strlen(want))
				g_error("%a: umb_fmt_g17_n gave %s (%d), printf %s", v[k], got, len, want);
			n++;
		}
	}
	static const double edge[] = { 0.0, -0.0, 1.0, -1.0, 3.1416, 0.01, 1e-30, -1e-30, 9.9999999999999e-31,
				       9007199254740991.0, 9007199254740992.0, 1e-5, 1e-4, 9.9999999999999991e-5,
				       0.5, 2.5, 123456789012345.6, 1e15, 1e16, DBL_MIN, 4.9406564584124654e-324 };
	for (size_t k = 0; k < G_N_ELEMENTS(edge); k++) {
		umb_fmt_g17_n(got, edge[k]);
		umb_snprintf_c(want, sizeof want, "%.17g", edge[k]);
		g_assert_cmpstr(got, ==, want);
	}
	g_assert_cmpuint(n, >, 250000);
	if (enter_comma()) { /* the fallback path in a comma locale */
		umb_fmt_g17_n(got, 1e300);
		g_assert_cmpstr(got, ==, "1.0000000000000001e+300");
		umb_fmt_g17_n(got, 0.5);
		g_assert_cmpstr(got, ==, "0.5");
		leave_comma();
	}
}

/* Error messages (umb_err_set) print their numbers in the C locale too. */
static void test_err_message(void)
{
	if (!enter_comma())
		return;
	struct umb_err err = { 0 };
	umb_err_set(&err, UMB_ERR_RANGE, "step %g s", 0.5);
	g_assert_cmpstr(err.msg, ==, "step 0.5 s");
	umb_err_prefix(&err, "%.1f: ", 2.5);
	g_assert_cmpstr(err.msg, ==, "2.5: step 0.5 s");
	leave_comma();
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/cnum/parse/c-locale", test_parse_c);
	g_test_add_func("/cnum/parse/comma-locale", test_parse_comma);
	g_test_add_func("/cnum/parse/errno-end", test_parse_errno);
	g_test_add_func("/cnum/print/roundtrip-17-digits", test_roundtrip);
	g_test_add_func("/cnum/print/bytes", test_print);
	g_test_add_func("/cnum/print/g17-bytes-as-printf", test_g17_bytes);
	g_test_add_func("/cnum/print/error-message", test_err_message);
	return g_test_run();
}
