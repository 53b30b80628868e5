/* D-SPOSE monthly albedo / infrared emissivity grids (umbra/albedo_dspose.h). */
#include "umbra/albedo_dspose.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "umbra/cnum.h"

#define MAX_LINE 16384
#define N_BLOCKS 24

int umb_dspose_file_is(const char *path)
{
	char head[8];
	FILE *fp = fopen(path, "rb");
	if (!fp)
		return 0;
	size_t n = fread(head, 1, sizeof head, fp);
	fclose(fp);
	return n == sizeof head && memcmp(head, "FLUX AL ", 8) == 0;
}

int umb_dspose_month_of_mjd(double mjd_utc)
{
	/* civil date from the Julian day number (Fliegel & Van Flandern 1968) */
	long jd = (long)floor(mjd_utc + 2400001.0);
	long l = jd + 68569, n = 4 * l / 146097;
	l -= (146097 * n + 3) / 4;
	long i = 4000 * (l + 1) / 1461001;
	l = l - 1461 * i / 4 + 31;
	long j = 80 * l / 2447;
	l = j / 11;
	return (int)(j + 2 - 12 * l);
}

/* "FLUX AL 9.0 9.0 m": band, steps, month */
static enum umb_status header(const char *path, size_t line_no, char *s, int want_band, int want_month,
			      double *step, struct umb_err *err)
{
	static const char *const bands[2] = { "AL", "IR" };
	char *p = s, *end;
	if (strncmp(p, "FLUX ", 5) != 0 || strncmp(p + 5, bands[want_band], 2) != 0 ||
	    (p[7] != ' ' && p[7] != '\t'))
		return umb_err_set(err, UMB_ERR_PARSE, "%s:%zu: expected the header 'FLUX %s <lat step> <lon "
				   "step> %d' (block %d of %d)", path, line_no, bands[want_band], want_month,
				   2 * (want_month - 1) + want_band + 1, N_BLOCKS);
	p += 8;
	double dlat = umb_strtod_c(p, &end);
	if (end == p)
		goto bad;
	p = end;
	double dlon = umb_strtod_c(p, &end);
	if (end == p)
		goto bad;
	p = end;
	double m = umb_strtod_c(p, &end);
	if (end == p)
		goto bad;
	for (p = end; *p == ' ' || *p == '\t' || *p == '\r' || *p == '\n'; p++)
		;
	if (*p)
		goto bad;
	if (!(dlat == dlon) || !(dlat >= 0.5 && dlat <= 90.0) || fabs(180.0 / dlat - round(180.0 / dlat)) > 1e-9)
		return umb_err_set(err, UMB_ERR_PARSE, "%s:%zu: grid step %g x %g deg: expected one step that "
				   "divides 180 deg", path, line_no, dlat, dlon);
	if (m != want_month)
		return umb_err_set(err, UMB_ERR_PARSE, "%s:%zu: month %g, expected %d (blocks in month order)",
				   path, line_no, m, want_month);
	if (*step > 0 && dlat != *step)
		return umb_err_set(err, UMB_ERR_PARSE, "%s:%zu: grid step %g deg differs from the first block's %g",
				   path, line_no, dlat, *step);
	*step = dlat;
	return UMB_OK;
bad:
	return umb_err_set(err, UMB_ERR_PARSE, "%s:%zu: header: expected 'FLUX %s <lat step> <lon step> <month>'",
			   path, line_no, bands[want_band]);
}

enum umb_status umb_dspose_load(const char *path, enum umb_dspose_band band, int month,
				struct umb_albedo_map **out, struct umb_err *err)
{
	if (month < 1 || month > 12 || (band != UMB_DSPOSE_ALBEDO && band != UMB_DSPOSE_IR))
		return umb_err_set(err, UMB_ERR_INVALID, "%s: month %d (1..12) or band %d", path, month, (int)band);
	FILE *fp = fopen(path, "r");
	if (!fp)
		return umb_err_set(err, UMB_ERR_IO, "%s: %s", path, strerror(errno));
	char *line = malloc(MAX_LINE);
	double *vals = NULL, step = 0.0;
	size_t n_lat = 0, n_lon = 0, line_no = 0, row = 0;
	int block = -1; /* 0..23 */
	enum umb_status st = UMB_OK;
	if (!line)
		st = umb_err_set(err, UMB_ERR_NOMEM, "%s: out of memory", path);
	while (!st && fgets(line, MAX_LINE, fp)) {
		size_t len = strlen(line);
		line_no++;
		if (len == MAX_LINE - 1 && line[len - 1] != '\n') {
			st = umb_err_set(err, UMB_ERR_PARSE, "%s:%zu: line longer than %d bytes", path, line_no,
					 MAX_LINE - 2);
			break;
		}
		char *p = line;
		while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n')
			p++;
		if (!*p)
			continue; /* blank line */
		if (block >= 0 && row < n_lat && strncmp(p, "FLUX", 4) == 0) {
			st = umb_err_set(err, UMB_ERR_PARSE, "%s:%zu: block %d ends after %zu rows, expected %zu (a "
					 "%g-deg grid)", path, line_no, block + 1, row, n_lat, step);
			break;
		}
		if (block < 0 || row == n_lat) {
			if (++block == N_BLOCKS) {
				st = umb_err_set(err, UMB_ERR_PARSE, "%s:%zu: text after the %d blocks", path, line_no,
						 N_BLOCKS);
				break;
			}
			if ((st = header(path, line_no, p, block % 2, block / 2 + 1, &step, err)))
				break;
			if (!vals) {
				n_lat = (size_t)lround(180.0 / step);
				n_lon = 2 * n_lat;
				if (!(vals = malloc(n_lat * n_lon * sizeof *vals)))
					st = umb_err_set(err, UMB_ERR_NOMEM, "%s: out of memory", path);
			}
			row = 0;
			continue;
		}
		int keep = block == 2 * (month - 1) + (int)band;
		size_t c = 0;
		for (;;) {
			while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n')
				p++;
			if (!*p)
				break;
			char *end;
			double v = umb_strtod_c(p, &end);
			if (end == p || (*end && *end != ' ' && *end != '\t' && *end != '\r' && *end != '\n')) {
				st = umb_err_set(err, UMB_ERR_PARSE, "%s:%zu: column %zu: not a number", path, line_no, c + 1);
				break;
			}
			if (!isfinite(v) || v < 0.0 || v > 1000.0) {
				st = umb_err_set(err, UMB_ERR_PARSE, "%s:%zu: column %zu: %g outside 0..1000 (the file's "
						 "values are the %s x 1000)", path, line_no, c + 1, v,
						 block % 2 ? "emissivity" : "albedo");
				break;
			}
			if (c == n_lon) {
				st = umb_err_set(err, UMB_ERR_PARSE, "%s:%zu: more than %zu values (a %g-deg grid)", path,
						 line_no, n_lon, step);
				break;
			}
			if (keep) {
				/* file row 0 north, column 0 from 0 deg east; map row 0 south, column 0 from -180 */
				size_t i = n_lat - 1 - row, j = (c + n_lon / 2) % n_lon;
				vals[i * n_lon + j] = v / 1000.0;
			}
			c++;
			p = end;
		}
		if (!st && c < n_lon)
			st = umb_err_set(err, UMB_ERR_PARSE, "%s:%zu: %zu values, expected %zu (a %g-deg grid)", path,
					 line_no, c, n_lon, step);
		row++;
	}
	if (!st && ferror(fp))
		st = umb_err_set(err, UMB_ERR_IO, "%s: read error", path);
	if (!st && (block < N_BLOCKS - 1 || row < n_lat))
		st = umb_err_set(err, UMB_ERR_PARSE, "%s:%zu: file ends inside block %d of %d (row %zu of %zu)", path,
				 line_no, block + 1, N_BLOCKS, row, n_lat);
	fclose(fp);
	free(line);
	if (!st) {
		st = umb_albedo_from_values(n_lat, n_lon, vals, out, err);
		if (st)
			umb_err_prefix(err, "%s: ", path);
	}
	free(vals);
	return st;
}
