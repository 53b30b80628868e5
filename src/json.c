/* Minimal streaming JSON writer (see json.h). */
#include "json.h"

#include <math.h>

#include "umbra-config.h"
#include "umbra/cnum.h"

void json_init(struct json *j, FILE *f, int pretty)
{
	j->f = f;
	j->depth = 0;
	j->need_comma[0] = 0;
	j->pretty = pretty;
}

static void indent(struct json *j)
{
	if (!j->pretty)
		return;
	fputc('\n', j->f);
	for (int i = 0; i < j->depth; i++)
		fputs("  ", j->f);
}

/* Called before every value or key in a container. */
static void value_prefix(struct json *j)
{
	if (j->depth > 0 && j->need_comma[j->depth] == 2) {
		/* right after a key: no comma */
		j->need_comma[j->depth] = 1;
		return;
	}
	if (j->need_comma[j->depth])
		fputc(',', j->f);
	if (j->depth > 0)
		indent(j);
	j->need_comma[j->depth] = 1;
}

static void open(struct json *j, char c)
{
	value_prefix(j);
	fputc(c, j->f);
	if (j->depth < 63)
		j->depth++;
	j->need_comma[j->depth] = 0;
}

static void close(struct json *j, char c)
{
	int had = j->need_comma[j->depth];
	if (j->depth > 0)
		j->depth--;
	if (had)
		indent(j);
	fputc(c, j->f);
}

/* Every document's top-level object starts with the tool version: one place,
 * so no output can miss it (docs/CODING_STYLE.md, JSON keys). */
void json_begin_object(struct json *j)
{
	int top = j->depth == 0;
	open(j, '{');
	if (top)
		json_kv_string(j, "umbra_version", UMBRA_VERSION);
}
void json_end_object(struct json *j) { close(j, '}'); }
void json_begin_array(struct json *j) { open(j, '['); }
void json_end_array(struct json *j) { close(j, ']'); }

static void write_string(FILE *f, const char *s)
{
	fputc('"', f);
	for (const unsigned char *p = (const unsigned char *)s; p && *p; p++) {
		switch (*p) {
		case '"': fputs("\\\"", f); break;
		case '\\': fputs("\\\\", f); break;
		case '\n': fputs("\\n", f); break;
		case '\r': fputs("\\r", f); break;
		case '\t': fputs("\\t", f); break;
		default:
			if (*p < 0x20)
				fprintf(f, "\\u%04x", *p);
			else
				fputc(*p, f);
		}
	}
	fputc('"', f);
}

void json_key(struct json *j, const char *key)
{
	value_prefix(j);
	write_string(j->f, key);
	fputs(j->pretty ? ": " : ":", j->f);
	j->need_comma[j->depth] = 2;
}

void json_string(struct json *j, const char *s)
{
	value_prefix(j);
	if (s)
		write_string(j->f, s);
	else
		fputs("null", j->f);
}

void json_double(struct json *j, double v)
{
	value_prefix(j);
	if (isfinite(v))
		umb_fprintf_c(j->f, "%.17g", umb_plus_zero(v)); /* 0, never "-0" */
	else
		fputs("null", j->f);
}

void json_int(struct json *j, long long v)
{
	value_prefix(j);
	fprintf(j->f, "%lld", v);
}

void json_bool(struct json *j, int v)
{
	value_prefix(j);
	fputs(v ? "true" : "false", j->f);
}

void json_null(struct json *j)
{
	value_prefix(j);
	fputs("null", j->f);
}

void json_doubles(struct json *j, const double *v, size_t n)
{
	int pretty = j->pretty;
	json_begin_array(j);
	j->pretty = 0;
	for (size_t i = 0; i < n; i++)
		json_double(j, v[i]);
	j->need_comma[j->depth] = 0; /* keep the closing bracket on the line */
	close(j, ']');
	j->pretty = pretty;
}

void json_kv_string(struct json *j, const char *key, const char *s) { json_key(j, key); json_string(j, s); }
void json_kv_double(struct json *j, const char *key, double v) { json_key(j, key); json_double(j, v); }
void json_kv_int(struct json *j, const char *key, long long v) { json_key(j, key); json_int(j, v); }
void json_kv_bool(struct json *j, const char *key, int v) { json_key(j, key); json_bool(j, v); }
void json_kv_doubles(struct json *j, const char *key, const double *v, size_t n) { json_key(j, key); json_doubles(j, v, n); }

void json_finish(struct json *j)
{
	fputc('\n', j->f);
	fflush(j->f);
}
