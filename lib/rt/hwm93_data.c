/* HWM93 coefficient file reader (data/atmosphere/hwm/hwm93_coefficients.txt).
 *
 * Layout: '#' comment lines; "ARRAY <name> 50 storage=<first word> ..."
 * followed by the 50 values of one DATA statement (any number per line),
 * the 102 arrays in storage order; "CONST <ROUTINE.NAME> <count> <values>
 * [# comment]" lines with the node altitudes and angle constants.  Numbers
 * are parsed in the C locale; every error names file:line. */
#include "umbra/hwm93.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "umbra/cnum.h"

enum { NARRAY = UMB_HWM93_NCOEF / 50, LINE_MAX_LEN = 1024 };

struct reader {
	const char *path;
	int line;
	struct umb_err *err;
};

static enum umb_status bad(struct reader *r, const char *what)
{
	return umb_err_set(r->err, UMB_ERR_PARSE, "%s:%d: %s", r->path, r->line, what);
}

/* Parse up to max numbers of text into v; *n = how many.  Stops at '#'. */
static enum umb_status numbers(struct reader *r, const char *text, double *v, int max, int *n)
{
	*n = 0;
	const char *s = text;
	for (;;) {
		while (*s == ' ' || *s == '\t' || *s == '\r' || *s == '\n')
			s++;
		if (!*s || *s == '#')
			return UMB_OK;
		if (*n >= max)
			return bad(r, "too many values");
		char *end;
		errno = 0;
		double x = umb_strtod_c(s, &end);
		if (end == s || (*end && *end != ' ' && *end != '\t' && *end != '\r' && *end != '\n'))
			return bad(r, "malformed number");
		if (!isfinite(x) || errno == ERANGE)
			return bad(r, "number out of range");
		v[(*n)++] = x;
		s = end;
	}
}

struct konst {
	const char *name;
	int count;
	double *dst;
	int seen;
};

static enum umb_status parse_const(struct reader *r, char *rest, struct konst *k, int nk)
{
	char name[64];
	int count, used = 0;
	if (sscanf(rest, "%63s %d %n", name, &count, &used) != 2 || count < 1 || count > 64)
		return bad(r, "malformed CONST line (want CONST <name> <count> <values>)");
	for (int i = 0; i < nk; i++) {
		if (strcmp(name, k[i].name))
			continue;
		double v[64];
		int n;
		enum umb_status st = numbers(r, rest + used, v, 64, &n);
		if (st)
			return st;
		if (count != k[i].count || n != count)
			return umb_err_set(r->err, UMB_ERR_PARSE, "%s:%d: %s wants %d values, found %d",
					   r->path, r->line, name, k[i].count, n);
		memcpy(k[i].dst, v, sizeof(double) * (size_t)n);
		k[i].seen = 1;
	}
	return UMB_OK;   /* other constants (switches, cache initialisers) are not needed */
}

/* The parameter-set check value (element 100 of every set). */
static enum umb_status check_pset(const struct umb_hwm93 *m, const char *path, struct umb_err *err)
{
	struct { int first, len, n; double pset; } sets[] = {
		{ 0, 200, 2, 3.0 },     /* PWB, PWC: exosphere (GLBW5E) */
		{ 400, 150, 14, 4.0 },  /* PWBL .. PC15D: thermospheric nodes (GLBW5M) */
		{ 2500, 100, 26, 5.0 }, /* PWP columns: lower atmosphere (GLBW5S) */
	};
	for (size_t s = 0; s < sizeof sets / sizeof sets[0]; s++)
		for (int j = 0; j < sets[s].n; j++) {
			int w = sets[s].first + j * sets[s].len + 99;
			if (m->p[w] != sets[s].pset)
				return umb_err_set(err, UMB_ERR_PARSE,
						   "%s: parameter set check value (word %d) is %g, want %g",
						   path, w + 1, m->p[w], sets[s].pset);
		}
	return UMB_OK;
}

enum umb_status umb_hwm93_load(const char *path, struct umb_hwm93 **out, struct umb_err *err)
{
	FILE *f = fopen(path, "r");
	if (!f)
		return umb_err_set(err, UMB_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
	struct umb_hwm93 *m = calloc(1, sizeof *m);
	if (!m) {
		fclose(f);
		return umb_err_set(err, UMB_ERR_NOMEM, "%s: out of memory", path);
	}
	struct reader r = { path, 0, err };
	struct konst k[] = {
		{ "GWS5.S", 1, &m->s_per_km, 0 },
		{ "GWS5.ZL", 1, &m->zl_km, 0 },
		{ "GWS5.ZN1", 5, m->zn1_km, 0 },
		{ "GWS5.ZN2", 14, m->zn2_km, 0 },
		{ "GLBW5E.DGTR", 1, &m->dgtr, 0 },
		{ "GLBW5E.SR", 1, &m->sr, 0 },
		{ "GLBW5E.HR", 1, &m->hr, 0 },
		{ "GLBW5E.DR", 1, &m->dr, 0 },
	};
	const int nk = (int)(sizeof k / sizeof k[0]);
	enum umb_status st = UMB_OK;
	char line[LINE_MAX_LEN];
	int narray = 0, filled = 50;   /* values still wanted by the current array */
	while (!st && fgets(line, sizeof line, f)) {
		r.line++;
		if (!strchr(line, '\n') && !feof(f)) {
			st = bad(&r, "line too long");
			break;
		}
		char *s = line;
		while (*s == ' ' || *s == '\t')
			s++;
		if (*s == '#' || *s == '\n' || *s == '\r' || !*s)
			continue;
		if (!strncmp(s, "ARRAY", 5) && (s[5] == ' ' || s[5] == '\t')) {
			if (filled != 50) {
				st = bad(&r, "previous ARRAY has fewer than 50 values");
				break;
			}
			char name[32];
			int count, storage;
			if (sscanf(s + 5, "%31s %d storage=%d", name, &count, &storage) != 3) {
				st = bad(&r, "malformed ARRAY header (want ARRAY <name> 50 storage=<n> ...)");
				break;
			}
			if (count != 50) {
				st = bad(&r, "ARRAY count must be 50");
				break;
			}
			if (narray >= NARRAY || storage != 1 + 50 * narray) {
				st = bad(&r, "ARRAY out of storage order (arrays must follow one another from word 1)");
				break;
			}
			narray++;
			filled = 0;
			continue;
		}
		if (!strncmp(s, "CONST", 5) && (s[5] == ' ' || s[5] == '\t')) {
			if (filled != 50) {
				st = bad(&r, "ARRAY has fewer than 50 values");
				break;
			}
			st = parse_const(&r, s + 5, k, nk);
			continue;
		}
		if (filled >= 50) {
			st = bad(&r, "values outside an ARRAY");
			break;
		}
		int n;
		st = numbers(&r, s, m->p + 50 * (narray - 1) + filled, 50 - filled, &n);
		filled += n;
	}
	if (!st && ferror(f))
		st = umb_err_set(err, UMB_ERR_IO, "%s: read error", path);
	fclose(f);
	if (!st && filled != 50) {
		r.line++;
		st = bad(&r, "last ARRAY has fewer than 50 values");
	}
	if (!st && narray != NARRAY)
		st = umb_err_set(err, UMB_ERR_PARSE, "%s: %d ARRAY blocks, want %d", path, narray, NARRAY);
	for (int i = 0; !st && i < nk; i++)
		if (!k[i].seen)
			st = umb_err_set(err, UMB_ERR_PARSE, "%s: missing CONST %s", path, k[i].name);
	if (!st)
		st = check_pset(m, path, err);
	if (!st) {
		/* the profile needs descending nodes, ZN1 ending where ZN2 starts */
		for (int i = 1; i < 5; i++)
			if (!(m->zn1_km[i] < m->zn1_km[i - 1]))
				st = umb_err_set(err, UMB_ERR_PARSE, "%s: GWS5.ZN1 not descending", path);
		for (int i = 1; i < 14; i++)
			if (!(m->zn2_km[i] < m->zn2_km[i - 1]))
				st = umb_err_set(err, UMB_ERR_PARSE, "%s: GWS5.ZN2 not descending", path);
		if (!st && (m->zn1_km[0] != m->zl_km || m->zn1_km[4] != m->zn2_km[0] || m->zn2_km[13] != 0.0 ||
			    !(m->s_per_km > 0)))
			st = umb_err_set(err, UMB_ERR_PARSE,
					 "%s: GWS5.ZN1/ZN2/ZL/S inconsistent (ZN1 from ZL down to ZN2(1), ZN2 to 0 km, S > 0)", path);
	}
	if (st) {
		free(m);
		return st;
	}
	*out = m;
	return UMB_OK;
}

void umb_hwm93_free(struct umb_hwm93 *m)
{
	free(m);
}
