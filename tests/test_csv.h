/* Test helpers for reading back what umbra writes: the CSV of a run (header
 * names and rows of numbers, '#' comment lines skipped) and numbers of a JSON
 * key.  Numbers are read in the C locale (umb_test_sscanf_c, g_ascii_strtod):
 * the suite also runs under LC_ALL=de_DE.UTF-8. */
#ifndef UMBRA_TEST_CSV_H
#define UMBRA_TEST_CSV_H

#include <glib.h>
#include <math.h>
#include <string.h>

#include "testutil.h"

/* The CSV of a run. */
struct umb_test_csv {
	char **head;     /* column names */
	int ncol, nrow;
	double *v;       /* nrow * ncol, row-major */
	char *data;      /* the header and rows (the lines after the '#' lines), as written */
};

/* Read path into c (fails the test on an unreadable file, a row whose field
 * count differs from the header's, or a field that is not a number; "nan",
 * "-nan" and "NaN" read as NAN).  umb_test_csv_free when done. */
static inline void umb_test_csv_read(const char *path, struct umb_test_csv *c)
{
	char *text;
	g_assert_true(g_file_get_contents(path, &text, NULL, NULL));
	char **lines = g_strsplit(text, "\n", -1);
	GString *data = g_string_new("");
	memset(c, 0, sizeof *c);
	for (int i = 0; lines[i]; i++) {
		if (!lines[i][0] || lines[i][0] == '#')
			continue;
		g_string_append(data, lines[i]);
		g_string_append_c(data, '\n');
		if (!c->head) {
			c->head = g_strsplit(lines[i], ",", -1);
			c->ncol = (int)g_strv_length(c->head);
			continue;
		}
		char **f = g_strsplit(lines[i], ",", -1);
		g_assert_cmpint((int)g_strv_length(f), ==, c->ncol);
		c->v = g_realloc(c->v, sizeof(double) * (size_t)(c->nrow + 1) * (size_t)c->ncol);
		for (int k = 0; k < c->ncol; k++) {
			double *x = &c->v[(size_t)c->nrow * (size_t)c->ncol + (size_t)k];
			if (!strcmp(f[k], "nan") || !strcmp(f[k], "-nan") || !strcmp(f[k], "NaN"))
				*x = NAN;
			else
				g_assert_cmpint(umb_test_sscanf_c(f[k], "%lf", x), ==, 1);
		}
		c->nrow++;
		g_strfreev(f);
	}
	c->data = g_string_free(data, FALSE);
	g_strfreev(lines);
	g_free(text);
}

/* Index of the column called name; fails the test when there is none. */
static inline int umb_test_csv_col(const struct umb_test_csv *c, const char *name)
{
	for (int k = 0; k < c->ncol; k++)
		if (!strcmp(c->head[k], name))
			return k;
	g_error("column %s missing", name);
}

/* The value at row, column k. */
static inline double umb_test_csv_at(const struct umb_test_csv *c, int row, int k)
{
	return c->v[(size_t)row * (size_t)c->ncol + (size_t)k];
}

static inline void umb_test_csv_free(struct umb_test_csv *c)
{
	g_strfreev(c->head);
	g_free(c->v);
	g_free(c->data);
}

/* n numbers of a JSON key ("key": x or "key": [x, y, z]); fails the test
 * when the key is missing or a value is not a number. */
static inline void umb_test_json_nums(const char *json, const char *key, double *v, int n)
{
	char *pat = g_strdup_printf("\"%s\":", key);
	const char *p = strstr(json, pat);
	if (!p)
		g_error("key %s missing in %s", key, json);
	p += strlen(pat);
	for (int i = 0; i < n; i++) {
		while (*p == ' ' || *p == '[' || *p == ',')
			p++;
		char *end;
		v[i] = g_ascii_strtod(p, &end);
		g_assert_true(end != p);
		p = end;
	}
	g_free(pat);
}

/* The number of a JSON key ("key": x). */
static inline double umb_test_json_num(const char *json, const char *key)
{
	double v;
	umb_test_json_nums(json, key, &v, 1);
	return v;
}

#endif
