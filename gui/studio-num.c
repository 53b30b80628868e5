/* Umbra Studio: locale-independent number parsing and printing (see studio-num.h). */
#include "studio-num.h"

#include <float.h>
#include <locale.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

gboolean studio_parse_numbers(const char *s, char sep, double *out, int n)
{
	double v[16];
	if (!s || n < 1 || n > 16)
		return FALSE;
	const char *p = s;
	for (int i = 0; i < n; i++) {
		while (*p == ' ' || *p == '\t')
			p++;
		char *end;
		v[i] = g_ascii_strtod(p, &end);
		if (end == p)
			return FALSE;
		p = end;
		while (*p == ' ' || *p == '\t')
			p++;
		if (i < n - 1) {
			if (*p != sep)
				return FALSE;
			p++;
		}
	}
	if (*p)
		return FALSE;
	for (int i = 0; i < n; i++)
		out[i] = v[i];
	return TRUE;
}

gboolean studio_spin_text_value(const char *text, const char *shown, double cur, double lo, double hi,
				int integer, double *v, char **why)
{
	*why = NULL;
	while (*text == ' ' || *text == '\t')
		text++;
	if (shown && !strcmp(text, shown)) {
		*v = cur;
		return TRUE;
	}
	char *end;
	double x = g_strtod(text, &end);
	const char *e = end;
	while (*e == ' ' || *e == '\t')
		e++;
	if (end == text || *e || !isfinite(x)) {
		*why = g_strdup_printf("'%s' is not a number", text);
		return FALSE;
	}
	char a[G_ASCII_DTOSTR_BUF_SIZE], b[G_ASCII_DTOSTR_BUF_SIZE], c[G_ASCII_DTOSTR_BUF_SIZE];
	if (integer && x != floor(x)) {
		*why = g_strdup_printf("%s is not a whole number", studio_dtostr_short(a, x));
		return FALSE;
	}
	if (x < lo || x > hi) {
		*why = g_strdup_printf("%s is outside %s … %s", studio_dtostr_short(a, x), studio_dtostr_short(b, lo),
				       studio_dtostr_short(c, hi));
		return FALSE;
	}
	*v = x;
	return TRUE;
}

gboolean studio_parse_point(const char *s, double out[3])
{
	if (!s)
		return FALSE;
	if (!strchr(s, ';'))
		return studio_parse_numbers(s, ',', out, 3);
	char **f = g_strsplit(s, ";", -1);
	double v[3];
	gboolean ok = g_strv_length(f) == 3;
	for (int i = 0; ok && i < 3; i++) {
		char *why = NULL;
		ok = studio_spin_text_value(g_strstrip(f[i]), NULL, 0, -DBL_MAX, DBL_MAX, 0, &v[i], &why);
		g_free(why);
	}
	g_strfreev(f);
	if (ok)
		for (int i = 0; i < 3; i++)
			out[i] = v[i];
	return ok;
}

/* The C locale for this thread while f runs (POSIX 2008 uselocale). */
static locale_t c_locale_enter(void)
{
	locale_t c = newlocale(LC_ALL_MASK, "C", (locale_t)0);
	return c ? uselocale(c) : (locale_t)0;
}

static void c_locale_leave(locale_t old)
{
	if (!old)
		return;
	locale_t c = uselocale(old);
	freelocale(c);
}

char *studio_strdup_vprintf(const char *fmt, va_list ap)
{
	locale_t old = c_locale_enter();
	char *r = g_strdup_vprintf(fmt, ap);
	c_locale_leave(old);
	return r;
}

char *studio_strdup_printf(const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	char *r = studio_strdup_vprintf(fmt, ap);
	va_end(ap);
	return r;
}

void studio_string_append_printf(GString *s, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	locale_t old = c_locale_enter();
	g_string_append_vprintf(s, fmt, ap);
	c_locale_leave(old);
	va_end(ap);
}

int studio_snprintf(char *buf, size_t n, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	locale_t old = c_locale_enter();
	int r = vsnprintf(buf, n, fmt, ap);
	c_locale_leave(old);
	va_end(ap);
	return r;
}

char *studio_dtostr_short(char *buf, double v)
{
	for (int prec = 1; prec <= 17; prec++) {
		char fmt[8];
		g_snprintf(fmt, sizeof fmt, "%%.%dg", prec);
		g_ascii_formatd(buf, G_ASCII_DTOSTR_BUF_SIZE, fmt, v);
		/* plain digits where %g would use them at full precision (300, not 3e+02) */
		double a = fabs(v);
		if (strchr(buf, 'e') && a >= 1e-4 && a < 1e15)
			continue;
		if (g_ascii_strtod(buf, NULL) == v)
			return buf;
	}
	return g_ascii_dtostr(buf, G_ASCII_DTOSTR_BUF_SIZE, v);
}
