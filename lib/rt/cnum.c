/* Numbers in the C locale (see umbra/cnum.h).
 *
 * Method: each call makes the "C" locale current for the calling thread with uselocale(),
 * runs the libc function, and restores the thread's previous locale, so the process
 * locale and other threads are never affected.  newlocale(LC_NUMERIC_MASK, "C", 0) is
 * the static C locale object in glibc (no allocation, freelocale is a no-op), so asking
 * for it per call costs nothing measurable and keeps the library free of globals.
 */
#include "umbra/cnum.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int umb_cnum_enter(struct umb_cnum_scope *s)
{
	int e = errno;
	s->c_ = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
	if (s->c_ == (locale_t)0) {
		s->old_ = (locale_t)0;
		errno = ENOMEM;
		return -1;
	}
	s->old_ = uselocale(s->c_);
	errno = e;
	return 0;
}

void umb_cnum_leave(struct umb_cnum_scope *s)
{
	if (s->c_ == (locale_t)0)
		return;
	int e = errno;
	uselocale(s->old_);
	freelocale(s->c_);
	s->c_ = (locale_t)0;
	errno = e;
}

double umb_strtod_c(const char *s, char **end)
{
	struct umb_cnum_scope c;
	if (umb_cnum_enter(&c)) {
		if (end)
			*end = (char *)s;
		return 0.0;
	}
	double v = strtod(s, end);
	umb_cnum_leave(&c);
	return v;
}

int umb_vsnprintf_c(char *buf, size_t n, const char *fmt, va_list ap)
{
	struct umb_cnum_scope c;
	if (umb_cnum_enter(&c)) {
		if (n > 0)
			buf[0] = '\0';
		return -1;
	}
	int r = vsnprintf(buf, n, fmt, ap);
	umb_cnum_leave(&c);
	return r;
}

int umb_snprintf_c(char *buf, size_t n, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	int r = umb_vsnprintf_c(buf, n, fmt, ap);
	va_end(ap);
	return r;
}

int umb_vfprintf_c(FILE *f, const char *fmt, va_list ap)
{
	struct umb_cnum_scope c;
	if (umb_cnum_enter(&c))
		return -1;
	int r = vfprintf(f, fmt, ap);
	umb_cnum_leave(&c);
	return r;
}

int umb_fprintf_c(FILE *f, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	int r = umb_vfprintf_c(f, fmt, ap);
	va_end(ap);
	return r;
}

#ifdef __SIZEOF_INT128__
/* "%.17g" of v in exact integer arithmetic, for 0 and 1e-30 <= |v| < 2^53 (v = m 2^-s
 * with m < 2^53, s <= 152): N = m 10^p / 2^s rounded to nearest, ties to even
 * (glibc's printf in the default rounding mode), has 17 digits for p = 16 - k,
 * k the decimal exponent; m 10^p < 2^53 10^46 < 2^206 fits four 64-bit limbs.
 * Returns the length written, or 0 outside that range (the caller uses printf). */
static int g17_exact(char *buf, double v)
{
	double a = fabs(v);
	if (a == 0) {
		memcpy(buf, signbit(v) ? "-0" : "0", signbit(v) ? 3 : 2);
		return signbit(v) ? 2 : 1;
	}
	if (!(a >= 1e-30 && a < 9007199254740992.0))
		return 0;
	int e2;
	double fr = frexp(a, &e2); /* a = fr 2^e2, fr in [0.5, 1) */
	uint64_t m = (uint64_t)ldexp(fr, 53);
	int s = 53 - e2;           /* a = m 2^-s, s >= 0 here */
	int k = (int)floor(log10(a));
	uint64_t n = 0;
	for (int tries = 0; tries < 3; tries++) {
		int p = 16 - k;
		if (p < 0 || p > 46 || s > 200)
			return 0;
		uint64_t x[4] = { m, 0, 0, 0 };
		for (int q = p; q > 0;) { /* x *= 10^min(q, 19) */
			int t = q < 19 ? q : 19;
			uint64_t f = 1;
			for (int i = 0; i < t; i++)
				f *= 10;
			unsigned __int128 c = 0;
			for (int i = 0; i < 4; i++) {
				c += (unsigned __int128)x[i] * f;
				x[i] = (uint64_t)c;
				c >>= 64;
			}
			q -= t;
		}
		/* n = bits s .. s+63 of x; bits above them mean k is too small */
		int w = s / 64, b = s % 64, over = 0;
		uint64_t lo = w < 4 ? x[w] : 0, hi = w + 1 < 4 ? x[w + 1] : 0;
		for (int i = w + 2; i < 4; i++)
			over |= x[i] != 0;
		over |= b ? (hi >> b) != 0 : hi != 0;
		n = b ? (lo >> b) | (hi << (64 - b)) : lo;
		if (over) {
			if (tries == 2)
				return 0;
			k++;
			continue;
		}
		/* the bits below: half = bit s-1, sticky = bits below it */
		int half = 0, sticky = 0;
		if (s > 0) {
			int hb = s - 1;
			half = (int)((x[hb / 64] >> (hb % 64)) & 1);
			for (int i = 0; i < hb / 64; i++)
				sticky |= x[i] != 0;
			if (hb % 64)
				sticky |= (x[hb / 64] & ((UINT64_C(1) << (hb % 64)) - 1)) != 0;
		}
		/* k is right when the truncated n has 17 digits; rounding may then
		 * carry to 10^17, the next decade (as printf's exponent) */
		if (n >= UINT64_C(100000000000000000) || n < UINT64_C(10000000000000000)) {
			if (tries == 2)
				return 0;
			k += n >= UINT64_C(100000000000000000) ? 1 : -1;
			continue;
		}
		if (half && (sticky || (n & 1)))
			n++;
		if (n == UINT64_C(100000000000000000)) {
			n = UINT64_C(10000000000000000);
			k++;
		}
		break;
	}
	char d[17];
	for (int i = 16; i >= 0; i--) {
		d[i] = (char)('0' + n % 10);
		n /= 10;
	}
	int nd = 17; /* significant digits left after dropping trailing zeros */
	while (nd > 1 && d[nd - 1] == '0')
		nd--;
	char *o = buf;
	if (v < 0)
		*o++ = '-';
	if (k >= -4) { /* k <= 15 here: fixed notation */
		int i = 0;
		if (k >= 0) {
			for (; i <= k; i++)
				*o++ = d[i];
		} else {
			*o++ = '0';
		}
		if (nd > k + 1) {
			*o++ = '.';
			for (int z = -1; z > k; z--)
				*o++ = '0';
			for (i = k >= 0 ? k + 1 : 0; i < nd; i++)
				*o++ = d[i];
		}
	} else {
		int x = -k;
		*o++ = d[0];
		if (nd > 1) {
			*o++ = '.';
			for (int i = 1; i < nd; i++)
				*o++ = d[i];
		}
		*o++ = 'e';
		*o++ = '-';
		if (x >= 100)
			*o++ = (char)('0' + x / 100);
		*o++ = (char)('0' + x / 10 % 10);
		*o++ = (char)('0' + x % 10);
	}
	*o = '\0';
	return (int)(o - buf);
}
#endif

int umb_fmt_g17_n(char buf[UMB_FMT_G17_LEN], double v)
{
	int r;
#ifdef __SIZEOF_INT128__
	r = g17_exact(buf, v);
	if (r > 0)
		return r;
#endif
	r = umb_snprintf_c(buf, UMB_FMT_G17_LEN, "%.17g", v);
	if (r < 0) {
		buf[0] = '\0';
		r = 0;
	}
	return r;
}

char *umb_fmt_g17(char buf[UMB_FMT_G17_LEN], double v)
{
	umb_fmt_g17_n(buf, v);
	return buf;
}
