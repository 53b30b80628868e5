/* JB2008 index files of Space Environment Technologies: SOLFSMY.TXT (daily
 * F10, S10, M10, Y10 and 81-day centred means) and DTCFILE.TXT (hourly dTc),
 * and the indices of an epoch with the model's lags (see umbra/jb2008.h).
 * Rows are read as whitespace-separated fields through the C-locale number
 * parser; every row must be the day after the previous one, with the day of
 * year (and, in SOLFSMY, the Julian day) consistent with the date. */
#include "umbra/jb2008.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <erfa.h>

#include "umbra/checked.h"
#include "umbra/cnum.h"

enum { SOL_NIDX = 8 };     /* F10 F81c S10 S81c M10 M81c Y10 Y81c */

struct umb_jb2008_sol {
	int mjd0;              /* MJD of 0 h UTC of the first row */
	size_t n;              /* days */
	double *v;             /* n * SOL_NIDX; 0.0 = missing in SET's file */
	int *line;             /* n: the row's line in the file */
	unsigned char *col;    /* n * SOL_NIDX: the field's column (capped at 255) */
	char name[256];
};

struct umb_jb2008_dtc {
	int mjd0;
	size_t n;
	double *v;             /* n * 24 (K) */
	char name[256];
};

/* Whole file into a NUL-terminated buffer. */
static enum umb_status read_text(const char *path, char **out, struct umb_err *err)
{
	FILE *f = fopen(path, "rb");
	if (!f)
		return umb_err_set(err, UMB_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
	char *buf = NULL;
	size_t len = 0, cap = 0;
	enum umb_status st = UMB_OK;
	for (;;) {
		if (cap - len < 65537) {
			size_t ncap;
			if (!umb_mul_size(cap ? cap : 1 << 19, 2, &ncap)) {
				st = umb_err_set(err, UMB_ERR_NOMEM, "%s: file too large", path);
				break;
			}
			char *nb = realloc(buf, ncap);
			if (!nb) {
				st = umb_err_set(err, UMB_ERR_NOMEM, "%s: out of memory", path);
				break;
			}
			buf = nb;
			cap = ncap;
		}
		size_t got = fread(buf + len, 1, cap - len - 1, f);
		len += got;
		if (got == 0)
			break;
	}
	if (!st && ferror(f))
		st = umb_err_set(err, UMB_ERR_IO, "%s: read error", path);
	fclose(f);
	if (st) {
		free(buf);
		return st;
	}
	buf[len] = '\0';
	if (strlen(buf) != len) {
		free(buf);
		return umb_err_set(err, UMB_ERR_PARSE, "%s: contains a NUL byte (not a text file)", path);
	}
	*out = buf;
	return UMB_OK;
}

/* Split line (modified in place) into at most max whitespace-separated fields. */
static int split(char *line, char **f, int max)
{
	int n = 0;
	char *p = line;
	for (;;) {
		while (*p == ' ' || *p == '\t' || *p == '\r')
			p++;
		if (!*p)
			return n;
		if (n == max)
			return max + 1;
		f[n++] = p;
		while (*p && *p != ' ' && *p != '\t' && *p != '\r')
			p++;
		if (*p)
			*p++ = '\0';
	}
}

static int number(const char *s, double *v)
{
	char *end;
	errno = 0;
	*v = umb_strtod_c(s, &end);
	return end != s && !*end && !errno && isfinite(*v);
}

/* Year and day of year of fields y, d -> MJD of 0 h UTC; -1 on a bad date. */
static int date_mjd(const char *y, const char *d, int *mjd)
{
	double vy, vd, djm0, djm;
	if (!number(y, &vy) || !number(d, &vd) || vy != floor(vy) || vd != floor(vd) || vy < 1900 || vy > 2200)
		return -1;
	double ylen = ((int)vy % 4 == 0 && ((int)vy % 100 != 0 || (int)vy % 400 == 0)) ? 366 : 365;
	if (vd < 1 || vd > ylen || eraCal2jd((int)vy, 1, 1, &djm0, &djm))
		return -1;
	*mjd = (int)djm + (int)vd - 1;
	return 0;
}

/* Grow *v (cap rows of `width` doubles) to hold row n; with line and col
 * (SOLFSMY), also the rows' line numbers and the fields' columns. */
static int grow(double **v, size_t *cap, size_t n, size_t width, int **line, unsigned char **col)
{
	if (n < *cap)
		return 0;
	size_t nc, bytes, lbytes, cbytes;
	if (!umb_mul_size(*cap ? *cap : 512, 2, &nc) || !umb_mul3_size(nc, width, sizeof(double), &bytes) ||
	    !umb_mul_size(nc, sizeof(int), &lbytes) || !umb_mul_size(nc, width, &cbytes))
		return -1;
	double *q = realloc(*v, bytes);
	if (!q)
		return -1;
	*v = q;
	if (line) {
		int *l = realloc(*line, lbytes);
		if (!l)
			return -1;
		*line = l;
		unsigned char *c = realloc(*col, cbytes);
		if (!c)
			return -1;
		*col = c;
	}
	*cap = nc;
	return 0;
}

/* Next line of *pos (NUL-terminated in place); NULL at the end. */
static char *next_line(char **pos)
{
	char *s = *pos;
	if (!*s)
		return NULL;
	char *nl = strchr(s, '\n');
	if (nl) {
		*nl = '\0';
		*pos = nl + 1;
	} else {
		*pos = s + strlen(s);
	}
	return s;
}

static int blank(const char *s)
{
	for (; *s; s++)
		if (*s != ' ' && *s != '\t' && *s != '\r')
			return 0;
	return 1;
}

/* Consecutive-day check shared by both readers. */
static enum umb_status check_day(const char *name, int lineno, size_t n, int mjd0, int mjd, struct umb_err *err)
{
	if (n > 0 && mjd != mjd0 + (int)n)
		return umb_err_set(err, UMB_ERR_PARSE, "%s:%d: day MJD %d is not the day after the previous row "
				   "(MJD %d): the rows must be consecutive days", name, lineno, mjd, mjd0 + (int)n - 1);
	return UMB_OK;
}

enum umb_status umb_jb2008_sol_parse(const char *text, const char *name, struct umb_jb2008_sol **out,
				     struct umb_err *err)
{
	static const char *const what[SOL_NIDX] = { "F10", "F81c", "S10", "S81c", "M10", "M81c", "Y10", "Y81c" };
	if (!text || !name || !out)
		return umb_err_set(err, UMB_ERR_INVALID, "SOLFSMY: NULL argument");
	char *copy = strdup(text), *pos = copy, *line;
	struct umb_jb2008_sol *sol = calloc(1, sizeof *sol);
	size_t cap = 0;
	int lineno = 0;
	enum umb_status st = UMB_OK;
	if (!copy || !sol) {
		st = umb_err_set(err, UMB_ERR_NOMEM, "%s: out of memory", name);
		goto fail;
	}
	snprintf(sol->name, sizeof sol->name, "%s", name);
	while ((line = next_line(&pos))) {
		char *f[13];
		int mjd;
		double jd;
		lineno++;
		if (line[0] == '#' || blank(line))
			continue;
		int nf = split(line, f, 12);
		if (nf != 12) {
			st = umb_err_set(err, UMB_ERR_PARSE, "%s:%d: %s row: expected 12 fields "
					 "(YYYY DDD JulianDay F10 F81c S10 S81c M10 M81c Y10 Y81c Ssrc), got %s%d",
					 name, lineno, nf < 12 ? "short" : "long", nf > 12 ? "more than " : "", nf > 12 ? 12 : nf);
			goto fail;
		}
		if (date_mjd(f[0], f[1], &mjd)) {
			st = umb_err_set(err, UMB_ERR_PARSE, "%s:%d: bad date '%s %s' (year and day of year)", name, lineno,
					 f[0], f[1]);
			goto fail;
		}
		if (!number(f[2], &jd) || fabs(jd - (mjd + 2400001.0)) > 1e-6) {
			st = umb_err_set(err, UMB_ERR_PARSE, "%s:%d: Julian day '%s' is not 12 UT of %s-%s (%.1f)", name,
					 lineno, f[2], f[0], f[1], mjd + 2400001.0);
			goto fail;
		}
		if ((st = check_day(name, lineno, sol->n, sol->mjd0, mjd, err)))
			goto fail;
		if (grow(&sol->v, &cap, sol->n, SOL_NIDX, &sol->line, &sol->col)) {
			st = umb_err_set(err, UMB_ERR_NOMEM, "%s: out of memory", name);
			goto fail;
		}
		for (int k = 0; k < SOL_NIDX; k++) {
			double v;
			long col = (long)(f[3 + k] - line) + 1;
			if (!number(f[3 + k], &v)) {
				st = umb_err_set(err, UMB_ERR_PARSE, "%s:%d:%ld: %s (field %d) '%s' is not a number", name,
						 lineno, col, what[k], 4 + k, f[3 + k]);
				goto fail;
			}
			if (v != 0.0 && !(v >= UMB_JB2008_INDEX_MIN_SFU && v <= UMB_JB2008_INDEX_MAX_SFU)) {
				st = umb_err_set(err, UMB_ERR_PARSE, "%s:%d:%ld: %s (field %d) = %s sfu is outside "
						 "JB2008's %g .. %g sfu (0.0 marks a missing value)", name, lineno, col,
						 what[k], 4 + k, f[3 + k], UMB_JB2008_INDEX_MIN_SFU, UMB_JB2008_INDEX_MAX_SFU);
				goto fail;
			}
			sol->v[sol->n * SOL_NIDX + (size_t)k] = v;
			sol->col[sol->n * SOL_NIDX + (size_t)k] = (unsigned char)(col > 255 ? 255 : col);
		}
		sol->line[sol->n] = lineno;
		if (sol->n == 0)
			sol->mjd0 = mjd;
		sol->n++;
	}
	if (sol->n == 0) {
		st = umb_err_set(err, UMB_ERR_PARSE, "%s: no data rows (not a SOLFSMY.TXT file?)", name);
		goto fail;
	}
	free(copy);
	*out = sol;
	return UMB_OK;
fail:
	free(copy);
	umb_jb2008_sol_free(sol);
	return st;
}

enum umb_status umb_jb2008_dtc_parse(const char *text, const char *name, struct umb_jb2008_dtc **out,
				     struct umb_err *err)
{
	if (!text || !name || !out)
		return umb_err_set(err, UMB_ERR_INVALID, "DTCFILE: NULL argument");
	char *copy = strdup(text), *pos = copy, *line;
	struct umb_jb2008_dtc *dtc = calloc(1, sizeof *dtc);
	size_t cap = 0;
	int lineno = 0;
	enum umb_status st = UMB_OK;
	if (!copy || !dtc) {
		st = umb_err_set(err, UMB_ERR_NOMEM, "%s: out of memory", name);
		goto fail;
	}
	snprintf(dtc->name, sizeof dtc->name, "%s", name);
	while ((line = next_line(&pos))) {
		char *f[28];
		int mjd;
		lineno++;
		if (line[0] == '#' || blank(line))
			continue;
		int nf = split(line, f, 27);
		if (nf != 27 || strcmp(f[0], "DTC")) {
			st = umb_err_set(err, UMB_ERR_PARSE, "%s:%d: %s: expected 'DTC YYYY DDD' and 24 hourly values "
					 "(27 fields), got %s%d fields", name, lineno,
					 nf >= 1 && strcmp(f[0], "DTC") ? "row does not start with DTC" :
					 nf < 27 ? "short row" : "long row", nf > 27 ? "more than " : "", nf > 27 ? 27 : nf);
			goto fail;
		}
		if (date_mjd(f[1], f[2], &mjd)) {
			st = umb_err_set(err, UMB_ERR_PARSE, "%s:%d: bad date '%s %s' (year and day of year)", name, lineno,
					 f[1], f[2]);
			goto fail;
		}
		if ((st = check_day(name, lineno, dtc->n, dtc->mjd0, mjd, err)))
			goto fail;
		if (grow(&dtc->v, &cap, dtc->n, 24, NULL, NULL)) {
			st = umb_err_set(err, UMB_ERR_NOMEM, "%s: out of memory", name);
			goto fail;
		}
		for (int h = 0; h < 24; h++) {
			double v;
			if (!number(f[3 + h], &v) || v != floor(v) || v < UMB_JB2008_DTC_MIN_K || v > UMB_JB2008_DTC_MAX_K) {
				st = umb_err_set(err, UMB_ERR_PARSE, "%s:%d:%ld: dTc of hour %02d (field %d) '%s' is not a "
						 "whole number of K within JB2008's %g .. %g K", name, lineno,
						 (long)(f[3 + h] - line) + 1, h, 4 + h, f[3 + h], UMB_JB2008_DTC_MIN_K,
						 UMB_JB2008_DTC_MAX_K);
				goto fail;
			}
			dtc->v[dtc->n * 24 + (size_t)h] = v;
		}
		if (dtc->n == 0)
			dtc->mjd0 = mjd;
		dtc->n++;
	}
	if (dtc->n == 0) {
		st = umb_err_set(err, UMB_ERR_PARSE, "%s: no data rows (not a DTCFILE.TXT file?)", name);
		goto fail;
	}
	free(copy);
	*out = dtc;
	return UMB_OK;
fail:
	free(copy);
	umb_jb2008_dtc_free(dtc);
	return st;
}

enum umb_status umb_jb2008_sol_load(const char *path, struct umb_jb2008_sol **out, struct umb_err *err)
{
	char *text;
	if (!path || !out)
		return umb_err_set(err, UMB_ERR_INVALID, "SOLFSMY: NULL argument");
	enum umb_status st = read_text(path, &text, err);
	if (st)
		return st;
	st = umb_jb2008_sol_parse(text, path, out, err);
	free(text);
	return st;
}

enum umb_status umb_jb2008_dtc_load(const char *path, struct umb_jb2008_dtc **out, struct umb_err *err)
{
	char *text;
	if (!path || !out)
		return umb_err_set(err, UMB_ERR_INVALID, "DTCFILE: NULL argument");
	enum umb_status st = read_text(path, &text, err);
	if (st)
		return st;
	st = umb_jb2008_dtc_parse(text, path, out, err);
	free(text);
	return st;
}

void umb_jb2008_sol_free(struct umb_jb2008_sol *sol)
{
	if (!sol)
		return;
	free(sol->v);
	free(sol->line);
	free(sol->col);
	free(sol);
}

void umb_jb2008_dtc_free(struct umb_jb2008_dtc *dtc)
{
	if (!dtc)
		return;
	free(dtc->v);
	free(dtc);
}

void umb_jb2008_sol_span(const struct umb_jb2008_sol *sol, int *mjd_first, int *mjd_end)
{
	*mjd_first = sol->mjd0;
	*mjd_end = sol->mjd0 + (int)sol->n;
}

void umb_jb2008_dtc_span(const struct umb_jb2008_dtc *dtc, int *mjd_first, int *mjd_end)
{
	*mjd_first = dtc->mjd0;
	*mjd_end = dtc->mjd0 + (int)dtc->n;
}

/* "YYYY-DDD" of an MJD day. */
static void day_name(int mjd, char *buf, size_t n)
{
	int y, m, d;
	double fd, djm0, djm;
	if (eraJd2cal(2400000.5, mjd, &y, &m, &d, &fd) || eraCal2jd(y, 1, 1, &djm0, &djm)) {
		snprintf(buf, n, "MJD %d", mjd);
		return;
	}
	snprintf(buf, n, "%04d-%03d", y, mjd - (int)djm + 1);
}

static enum umb_status out_of_span(const char *file, const char *what, int need, int first, int end,
				   struct umb_err *err)
{
	char a[32], b[32], c[32];
	day_name(need, a, sizeof a);
	day_name(first, b, sizeof b);
	day_name(end - 1, c, sizeof c);
	return umb_err_set(err, UMB_ERR_RANGE, "%s: the epoch needs %s of day %s, outside the file's span %s..%s",
			   file, what, a, b, c);
}

enum umb_status umb_jb2008_indices_at(const struct umb_jb2008_sol *sol, const struct umb_jb2008_dtc *dtc,
				      double mjd_utc, struct umb_jb2008_indices *out, struct umb_err *err)
{
	static const struct { int lag; const char *what; } lag[4] = {
		{ UMB_JB2008_LAG_F10_DAYS, "F10 (1-day lag)" }, { UMB_JB2008_LAG_S10_DAYS, "S10 (1-day lag)" },
		{ UMB_JB2008_LAG_M10_DAYS, "M10 (2-day lag)" }, { UMB_JB2008_LAG_Y10_DAYS, "Y10 (5-day lag)" },
	};
	if (!sol || !out || !isfinite(mjd_utc) || fabs(mjd_utc) > 1e7)
		return umb_err_set(err, UMB_ERR_INVALID, "JB2008 indices: NULL argument or epoch MJD %g not finite",
				   mjd_utc);
	const double day = floor(mjd_utc);
	const int iday = (int)day;
	double v[SOL_NIDX], dtc_K = out->dtc_K;
	for (int k = 0; k < 4; k++) {
		int need = iday - lag[k].lag;
		if (need < sol->mjd0 || need >= sol->mjd0 + (int)sol->n)
			return out_of_span(sol->name, lag[k].what, need, sol->mjd0, sol->mjd0 + (int)sol->n, err);
		size_t r = (size_t)(need - sol->mjd0);
		const double *row = sol->v + r * SOL_NIDX;
		for (int j = 2 * k; j < 2 * k + 2; j++) {
			if (row[j] == 0.0) {
				static const char *const what[SOL_NIDX] = { "F10", "F81c", "S10", "S81c", "M10", "M81c",
									    "Y10", "Y81c" };
				char a[32];
				day_name(need, a, sizeof a);
				return umb_err_set(err, UMB_ERR_RANGE, "%s:%d:%d: %s of day %s (for %s) is 0.0, SET's mark "
						   "of a missing value (this file gives no JB2008 density for the epoch)",
						   sol->name, sol->line[r], sol->col[r * SOL_NIDX + (size_t)j], what[j], a,
						   lag[k].what);
			}
			v[j] = row[j];
		}
	}
	if (dtc) {
		/* hour h holds at h:00 UT; linear in between */
		double hours = (mjd_utc - day) * 24.0;
		int h = (int)floor(hours);
		double w = hours - h;
		/* within a microsecond of an hour: that hour's value (the MJD's
		 * rounding must not ask for the next hour at 23:00 of the last day) */
		if (w * 3600.0 < 1e-6) {
			w = 0;
		} else if ((1 - w) * 3600.0 < 1e-6) {
			h++;
			w = 0;
		}
		if (h > 23) {
			h = 23;
			w = 1; /* 24:00 is 00 h of the next day */
		}
		long i0 = (long)(iday - dtc->mjd0) * 24 + h, ntot = (long)dtc->n * 24;
		long i1 = w > 0 ? i0 + 1 : i0;
		if (i0 < 0 || i1 >= ntot)
			return out_of_span(dtc->name, "the hourly dTc", i0 < 0 ? iday : iday + (h == 23 ? 1 : 0),
					   dtc->mjd0, dtc->mjd0 + (int)dtc->n, err);
		dtc_K = dtc->v[i0] + w * (dtc->v[i1] - dtc->v[i0]);
	}
	out->f10 = v[0];
	out->f10b = v[1];
	out->s10 = v[2];
	out->s10b = v[3];
	out->m10 = v[4];
	out->m10b = v[5];
	out->y10 = v[6];
	out->y10b = v[7];
	out->dtc_K = dtc_K;
	return UMB_OK;
}
