/* Umbra Studio: numbers read and written the same in every locale.
 *
 * gtk_init applies the user's LC_NUMERIC (a decimal comma in de_DE), so the
 * C library's printf/strtod would print "16,24" into the side panel, the
 * state file and the messages, and read "10,10" as one number.  Everything
 * Studio prints with a floating-point conversion goes through these (the C
 * locale for this thread, for the one call), everything it parses through
 * g_ascii_strtod. */
#ifndef STUDIO_NUM_H
#define STUDIO_NUM_H

#include <glib.h>
#include <stdarg.h>

/* Parse exactly n numbers separated by sep (blanks allowed around each):
 * "10,10" with sep ',' is two numbers.  FALSE (out untouched) otherwise. */
gboolean studio_parse_numbers(const char *s, char sep, double *out, int n);

/* The number typed into a spin button: text as typed, with a decimal point
 * or the user's decimal comma (g_strtod: the locale's strtod, then the C
 * locale's), blanks around it allowed.  shown is the text the spin button
 * shows for its current value cur: text equal to it keeps cur at full
 * precision (not the shown rounding).  FALSE, and *why (g_free it) saying
 * so, when the text is not a number, not a whole number (integer set) or
 * outside lo .. hi; else *v.  (GTK itself keeps the old value, or clamps
 * to the range, without a word.) */
gboolean studio_spin_text_value(const char *text, const char *shown, double cur, double lo, double hi,
				int integer, double *v, char **why);

/* A point X, Y, Z as a person types it: "0.1, 0.2, 0" (comma-separated,
 * decimal points), or "0,1; 0,2; 0" (semicolon-separated, each number with a
 * decimal point or the locale's decimal comma).  FALSE (out untouched) otherwise. */
gboolean studio_parse_point(const char *s, double out[3]);

/* printf family in the C locale ("%.3g" prints 1.5, never 1,5). */
char *studio_strdup_printf(const char *fmt, ...) G_GNUC_PRINTF(1, 2);
char *studio_strdup_vprintf(const char *fmt, va_list ap) G_GNUC_PRINTF(1, 0);
void studio_string_append_printf(GString *s, const char *fmt, ...) G_GNUC_PRINTF(2, 3);
int studio_snprintf(char *buf, size_t n, const char *fmt, ...) G_GNUC_PRINTF(3, 4);

/* The shortest "%.Ng" (N = 1..17, C locale, no exponent for 1e-4 <= |v| < 1e15) that reads back as v exactly
 * through g_ascii_strtod: 0.2, not 0.20000000000000001, in files a person
 * edits.  buf of G_ASCII_DTOSTR_BUF_SIZE; returns buf. */
char *studio_dtostr_short(char *buf, double v);

#endif
