/* Tables: grid specs, construction, provenance, validation (see umbra/table.h). */
#include "umbra/table.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "umbra/checked.h"
#include "umbra/cnum.h"

#include "table_internal.h"

#define MAX_NODES 10000000u /* per axis; a 0.0001 deg grid is not a table */

/* ---- grid specs ------------------------------------------------------------ */

/* Degrees to radians, exact at the values a grid names most often. */
static double deg2rad(double deg)
{
	if (deg == 90.0)
		return M_PI_2;
	if (deg == -90.0)
		return -M_PI_2;
	if (deg == 180.0)
		return M_PI;
	if (deg == -180.0)
		return -M_PI;
	return deg * (M_PI / 180.0);
}

/* One number of a grid spec, whole text consumed. */
static int parse_number(const char *s, size_t len, double *out)
{
	char buf[64];
	char *end;
	if (len == 0 || len >= sizeof buf)
		return -1;
	memcpy(buf, s, len);
	buf[len] = '\0';
	errno = 0;
	double v = umb_strtod_c(buf, &end);
	while (*end == ' ' || *end == '\t')
		end++;
	if (end == buf || *end != '\0' || errno == ERANGE || !isfinite(v))
		return -1;
	*out = v;
	return 0;
}

static enum umb_status grid_make(const char *text, enum umb_table_axis_id axis,
				 double start, double step, double end,
				 double **out_rad, size_t *n_out, struct umb_err *err)
{
	const char *what = axis == UMB_TABLE_AXIS_AZ ? "azimuth" : "elevation";
	if (!(step > 0.0))
		return umb_err_set(err, UMB_ERR_RANGE, "%s grid '%s': step must be positive (got %g deg)",
				   what, text, step);
	if (end < start)
		return umb_err_set(err, UMB_ERR_RANGE,
				   "%s grid '%s': empty range (end %g deg is below start %g deg)",
				   what, text, end, start);
	double span = end - start;
	double steps = span / step;
	if (steps > (double)MAX_NODES)
		return umb_err_set(err, UMB_ERR_RANGE, "%s grid '%s': more than %u nodes",
				   what, text, MAX_NODES);
	/* END is included when it lies on the grid within a tolerance. */
	size_t n = (size_t)floor(steps + UMB_TABLE_GRID_TOL) + 1;
	double last = start + (double)(n - 1) * step;
	if (axis == UMB_TABLE_AXIS_AZ) {
		if (start < -360.0 || start > 360.0)
			return umb_err_set(err, UMB_ERR_RANGE,
					   "%s grid '%s': start %g deg outside [-360, 360]",
					   what, text, start);
		double tol = UMB_TABLE_GRID_TOL * fmax(step, 1.0);
		if (last - start > 360.0 + tol)
			return umb_err_set(err, UMB_ERR_RANGE,
					   "%s grid '%s': span %g deg exceeds 360 deg",
					   what, text, last - start);
		/* START:STEP:START+360 names START twice: drop the repeat. */
		if (fabs(last - start - 360.0) <= tol)
			n--;
		if (n == 0)
			n = 1;
	} else {
		double tol = 1e-9;
		if (start < -90.0 - tol || last > 90.0 + tol)
			return umb_err_set(err, UMB_ERR_RANGE,
					   "%s grid '%s': nodes outside [-90, 90] deg (%g .. %g)",
					   what, text, start, last);
	}
	double *v = malloc(n * sizeof *v);
	if (!v)
		return umb_err_set(err, UMB_ERR_NOMEM, "%s grid '%s': out of memory", what, text);
	for (size_t i = 0; i < n; i++) {
		double deg = start + (double)i * step;
		if (axis == UMB_TABLE_AXIS_EL) {
			if (fabs(deg - 90.0) <= 1e-9)
				deg = 90.0;
			if (fabs(deg + 90.0) <= 1e-9)
				deg = -90.0;
		}
		v[i] = deg2rad(deg);
	}
	*out_rad = v;
	*n_out = n;
	return UMB_OK;
}

/* "START:STEP:END" or "VALUE" into v[0..*nv-1] (blanks allowed before each
 * number); -1 on anything else (two numbers included). */
static int parse_triplet(const char *text, double v[3], size_t *nv)
{
	const char *p = text;
	*nv = 0;
	for (;;) {
		const char *colon = strchr(p, ':');
		size_t len = colon ? (size_t)(colon - p) : strlen(p);
		while (len && (*p == ' ' || *p == '\t')) {
			p++;
			len--;
		}
		if (*nv == 3 || parse_number(p, len, &v[*nv]) != 0)
			return -1;
		(*nv)++;
		if (!colon)
			break;
		p = colon + 1;
	}
	return *nv == 2 ? -1 : 0;
}

enum umb_status umb_table_grid_parse(const char *text, enum umb_table_axis_id axis,
				     double **out_rad, size_t *n_out, struct umb_err *err)
{
	const char *what = axis == UMB_TABLE_AXIS_AZ ? "azimuth" : "elevation";
	double v[3];
	size_t nv = 0;

	if (!text || !out_rad || !n_out)
		return umb_err_set(err, UMB_ERR_INVALID, "%s grid: missing argument", what);
	if (parse_triplet(text, v, &nv))
		return umb_err_set(err, UMB_ERR_PARSE,
				   "%s grid '%s': expected START:STEP:END in degrees (or one number)",
				   what, text);
	if (nv == 1) {
		/* one node: any positive step */
		return grid_make(text, axis, v[0], 1.0, v[0], out_rad, n_out, err);
	}
	return grid_make(text, axis, v[0], v[1], v[2], out_rad, n_out, err);
}

enum umb_status umb_table_range_parse(const char *text, const char *what, double min,
				      int min_inclusive, double **out, size_t *n_out, int *is_range,
				      struct umb_err *err)
{
	double v[3];
	size_t nv = 0;
	const char *w = what ? what : "range";

	if (!text || !out || !n_out)
		return umb_err_set(err, UMB_ERR_INVALID, "%s: missing argument", w);
	if (parse_triplet(text, v, &nv))
		return umb_err_set(err, UMB_ERR_PARSE, "%s '%s': expected START:STEP:END (or one number)",
				   w, text);
	double start = v[0], step = nv == 3 ? v[1] : 1.0, end = nv == 3 ? v[2] : v[0];
	if (!(step > 0.0))
		return umb_err_set(err, UMB_ERR_RANGE, "%s '%s': step must be positive", w, text);
	if (end < start)
		return umb_err_set(err, UMB_ERR_RANGE, "%s '%s': empty range (END below START)", w, text);
	double steps = (end - start) / step;
	if (steps > (double)UMB_TABLE_X_MAX_NODES)
		return umb_err_set(err, UMB_ERR_RANGE, "%s '%s': more than %u nodes", w, text,
				   UMB_TABLE_X_MAX_NODES);
	if (min_inclusive ? !(start >= min) : !(start > min)) {
		char mb[32];
		umb_snprintf_c(mb, sizeof mb, "%g", min);
		return umb_err_set(err, UMB_ERR_RANGE, "%s '%s': values must be %s %s", w, text,
				   min_inclusive ? ">=" : ">", mb);
	}
	size_t n = (size_t)floor(steps + UMB_TABLE_GRID_TOL) + 1;
	double *r = malloc(n * sizeof *r);
	if (!r)
		return umb_err_set(err, UMB_ERR_NOMEM, "%s '%s': out of memory", w, text);
	for (size_t i = 0; i < n; i++)
		r[i] = start + (double)i * step;
	/* END itself when the last node lies on it within the tolerance */
	if (n > 1 && fabs(r[n - 1] - end) <= UMB_TABLE_GRID_TOL * step)
		r[n - 1] = end;
	for (size_t i = 1; i < n; i++)
		if (!(r[i] > r[i - 1])) {
			free(r);
			return umb_err_set(err, UMB_ERR_RANGE, "%s '%s': step too small for the values", w,
					   text);
		}
	*out = r;
	*n_out = n;
	if (is_range)
		*is_range = nv == 3;
	return UMB_OK;
}

enum umb_status umb_table_grid_full(enum umb_table_axis_id axis, double step_deg,
				    double **out_rad, size_t *n_out, struct umb_err *err)
{
	char text[96];
	if (axis == UMB_TABLE_AXIS_AZ) {
		umb_snprintf_c(text, sizeof text, "-180:%.17g:180", step_deg);
		/* grid_make drops +180 when it repeats -180; when 360/step is
		 * not an integer the last node stays below +180 anyway. */
		return grid_make(text, axis, -180.0, step_deg, 180.0, out_rad, n_out, err);
	}
	umb_snprintf_c(text, sizeof text, "-90:%.17g:90", step_deg);
	return grid_make(text, axis, -90.0, step_deg, 90.0, out_rad, n_out, err);
}

/* ---- construction ---------------------------------------------------------- */

void umb_table_part_range(size_t n_dirs, uint32_t i, uint32_t n, size_t *d0, size_t *d1)
{
	if (n == 0)
		n = 1;
	/* floor(n_dirs * i / n) without overflow for any n_dirs: with
	 * n_dirs = q n + r, it is q i + floor(r i / n), and r i < n^2 < 2^64 */
	unsigned long long q = n_dirs / n, r = n_dirs % n;
	*d0 = (size_t)(q * i + r * i / n);
	*d1 = (size_t)(q * (i + 1ull) + r * (i + 1ull) / n);
}

static enum umb_status check_axis(const double *v, size_t n, int is_el, struct umb_err *err)
{
	const char *what = is_el ? "elevation" : "azimuth";
	if (n == 0 || n > MAX_NODES)
		return umb_err_set(err, UMB_ERR_INVALID, "%s axis: %zu nodes (need 1 .. %u)",
				   what, n, MAX_NODES);
	for (size_t i = 0; i < n; i++) {
		if (!isfinite(v[i]))
			return umb_err_set(err, UMB_ERR_INVALID, "%s axis: node %zu is not finite",
					   what, i);
		if (i > 0 && !(v[i] > v[i - 1]))
			return umb_err_set(err, UMB_ERR_INVALID,
					   "%s axis: not strictly increasing at node %zu (%.17g after %.17g rad)",
					   what, i, v[i], v[i - 1]);
	}
	if (is_el) {
		if (v[0] < -M_PI_2 || v[n - 1] > M_PI_2)
			return umb_err_set(err, UMB_ERR_INVALID,
					   "elevation axis: nodes outside [-pi/2, pi/2] (%.17g .. %.17g rad)",
					   v[0], v[n - 1]);
	} else {
		if (v[0] < -2.0 * M_PI || v[0] > 2.0 * M_PI)
			return umb_err_set(err, UMB_ERR_INVALID,
					   "azimuth axis: first node %.17g rad outside [-2 pi, 2 pi]", v[0]);
		if (!(v[n - 1] - v[0] < 2.0 * M_PI))
			return umb_err_set(err, UMB_ERR_INVALID,
					   "azimuth axis: span %.17g rad is not below 2 pi",
					   v[n - 1] - v[0]);
	}
	return UMB_OK;
}

static int str_fits(const char *s, size_t cap)
{
	return s && memchr(s, '\0', cap) != NULL;
}

double *umb_table_alloc_payload(size_t n)
{
	size_t bytes = (n ? n : 1) * sizeof(double);
	return aligned_alloc(64, (bytes + 63) / 64 * 64);
}

enum umb_status umb_table_new_part(const char *kind, const double *az, size_t n_az,
				   const double *el, size_t n_el,
				   const struct umb_table_channel *channels, size_t n_channels,
				   uint32_t part_index, uint32_t part_count,
				   struct umb_table **out, struct umb_err *err)
{
	enum umb_status st;
	struct umb_table *t;

	if (!out || !az || !el || !channels)
		return umb_err_set(err, UMB_ERR_INVALID, "table: missing argument");
	if (!str_fits(kind, UMB_TABLE_KIND_LEN) || !kind[0])
		return umb_err_set(err, UMB_ERR_INVALID, "table: kind must be 1 to %d characters",
				   UMB_TABLE_KIND_LEN - 1);
	if ((st = check_axis(az, n_az, 0, err)) || (st = check_axis(el, n_el, 1, err)))
		return st;
	if (n_channels == 0 || n_channels > 4096)
		return umb_err_set(err, UMB_ERR_INVALID, "table: %zu channels (need 1 .. 4096)",
				   n_channels);
	for (size_t i = 0; i < n_channels; i++) {
		if (!str_fits(channels[i].name, UMB_TABLE_NAME_LEN) || !channels[i].name[0] ||
		    !str_fits(channels[i].unit, UMB_TABLE_UNIT_LEN))
			return umb_err_set(err, UMB_ERR_INVALID,
					   "table: channel %zu: name must be 1 to %d characters, unit below %d",
					   i, UMB_TABLE_NAME_LEN - 1, UMB_TABLE_UNIT_LEN);
		for (size_t j = 0; j < i; j++)
			if (!strcmp(channels[i].name, channels[j].name))
				return umb_err_set(err, UMB_ERR_INVALID,
						   "table: channel %zu: duplicate name '%s'", i,
						   channels[i].name);
	}
	if (part_count == 0 || part_index >= part_count)
		return umb_err_set(err, UMB_ERR_INVALID, "table: part %u of %u is not a valid part",
				   part_index, part_count);
	size_t n_dirs = n_az * n_el;
	if (n_dirs / n_az != n_el || n_dirs > ((size_t)1 << 40) / n_channels)
		return umb_err_set(err, UMB_ERR_INVALID, "table: %zu x %zu directions is too large",
				   n_az, n_el);

	t = calloc(1, sizeof *t);
	if (!t)
		goto nomem;
	snprintf(t->kind, sizeof t->kind, "%s", kind);
	t->n_az = n_az;
	t->n_el = n_el;
	t->n_channels = n_channels;
	t->part_index = part_index;
	t->part_count = part_count;
	t->n_slices = 1;
	umb_table_part_range(n_dirs, part_index, part_count, &t->d0, &t->d1);
	t->az = malloc(n_az * sizeof *t->az);
	t->el = malloc(n_el * sizeof *t->el);
	t->channels = calloc(n_channels, sizeof *t->channels);
	t->data = umb_table_alloc_payload((t->d1 - t->d0) * n_channels);
	if (!t->az || !t->el || !t->channels || !t->data)
		goto nomem;
	memset(t->data, 0, (t->d1 - t->d0) * n_channels * sizeof *t->data);
	memcpy(t->az, az, n_az * sizeof *az);
	memcpy(t->el, el, n_el * sizeof *el);
	for (size_t i = 0; i < n_channels; i++) {
		snprintf(t->channels[i].name, UMB_TABLE_NAME_LEN, "%s", channels[i].name);
		snprintf(t->channels[i].unit, UMB_TABLE_UNIT_LEN, "%s", channels[i].unit);
	}
	t->owns_ = UMB_TABLE_OWNS_DATA;
	*out = t;
	return UMB_OK;
nomem:
	umb_table_free(t);
	return umb_err_set(err, UMB_ERR_NOMEM, "table: out of memory");
}

enum umb_status umb_table_new(const char *kind, const double *az, size_t n_az,
			      const double *el, size_t n_el,
			      const struct umb_table_channel *channels, size_t n_channels,
			      struct umb_table **out, struct umb_err *err)
{
	return umb_table_new_part(kind, az, n_az, el, n_el, channels, n_channels, 0, 1, out, err);
}

void umb_table_free(struct umb_table *t)
{
	if (!t)
		return;
	free(t->az);
	free(t->el);
	free(t->channels);
	for (size_t i = 0; i < t->n_prov; i++) {
		free(t->prov[i].key);
		free(t->prov[i].value);
	}
	free(t->prov);
	free(t->pole_avg);
	umb_table_free_slices_(t);
	for (size_t j = 0; j < t->n_x; j++)
		free(t->x[j].nodes);
	if (t->owns_ == UMB_TABLE_OWNS_DATA)
		free(t->data);
	else if (t->owns_ == UMB_TABLE_OWNS_BUF)
		free(t->map_);
	else if (t->owns_ == UMB_TABLE_OWNS_MAP && t->map_)
		umb_table_unmap_(t->map_, t->map_len_);
	free(t);
}

void umb_table_free_slices_(struct umb_table *t)
{
	if (t->slice_)
		for (size_t k = 0; k < t->n_slices; k++)
			free(t->slice_[k].pole_avg);
	if (t->pair_)
		for (size_t k = 0; k < t->n_slices; k++)
			free(t->pair_[k].pole_avg);
	free(t->slice_);
	free(t->pair_);
	t->slice_ = NULL;
	t->pair_ = NULL;
}

enum umb_status umb_table_check_x_axis(const char *name, const char *unit, const double *v,
				       size_t n, struct umb_err *err)
{
	if (!str_fits(name, UMB_TABLE_NAME_LEN) || !name[0] || !str_fits(unit, UMB_TABLE_UNIT_LEN))
		return umb_err_set(err, UMB_ERR_INVALID,
				   "table: extra axis name must be 1 to %d characters, unit below %d",
				   UMB_TABLE_NAME_LEN - 1, UMB_TABLE_UNIT_LEN);
	if (n == 0 || n > UMB_TABLE_X_MAX_NODES || !v)
		return umb_err_set(err, UMB_ERR_INVALID, "table: extra axis '%s': %zu nodes (need 1 .. %u)",
				   name, n, UMB_TABLE_X_MAX_NODES);
	for (size_t i = 0; i < n; i++) {
		if (!isfinite(v[i]))
			return umb_err_set(err, UMB_ERR_INVALID,
					   "table: extra axis '%s': node %zu is not finite", name, i);
		if (i > 0 && !(v[i] > v[i - 1]))
			return umb_err_set(err, UMB_ERR_INVALID,
					   "table: extra axis '%s': not strictly increasing at node %zu "
					   "(%.17g after %.17g)", name, i, v[i], v[i - 1]);
	}
	return UMB_OK;
}

enum umb_status umb_table_add_axis(struct umb_table *t, const char *name, const char *unit,
				   const double *nodes, size_t n, struct umb_err *err)
{
	enum umb_status st;
	if (!t)
		return umb_err_set(err, UMB_ERR_INVALID, "table: missing argument");
	if ((st = umb_table_check_x_axis(name, unit, nodes, n, err)))
		return st;
	if (t->n_x >= UMB_TABLE_MAX_X)
		return umb_err_set(err, UMB_ERR_INVALID, "table: at most %d extra axes ('%s')",
				   UMB_TABLE_MAX_X, name);
	if (t->n_channels > UMB_TABLE_X_MAX_CHANNELS)
		return umb_err_set(err, UMB_ERR_INVALID,
				   "table: a table with extra axes has at most %d channels (has %zu)",
				   UMB_TABLE_X_MAX_CHANNELS, t->n_channels);
	if (umb_table_axis_index(t, name) >= 0)
		return umb_err_set(err, UMB_ERR_INVALID, "table: duplicate extra axis '%s'", name);
	if (t->owns_ != UMB_TABLE_OWNS_DATA)
		return umb_err_set(err, UMB_ERR_INVALID, "table: cannot add an axis to a read table");
	size_t ns = (t->n_slices ? t->n_slices : 1), nv;
	if (!umb_mul_size(ns, n, &ns) || !umb_mul_size(ns, t->d1 - t->d0, &nv) ||
	    !umb_mul_size(nv, t->n_channels, &nv) || nv > ((size_t)1 << 40))
		return umb_err_set(err, UMB_ERR_INVALID, "table: extra axis '%s': table too large", name);
	double *cp = malloc(n * sizeof *cp);
	double *data = umb_table_alloc_payload(nv);
	if (!cp || !data) {
		free(cp);
		free(data);
		return umb_err_set(err, UMB_ERR_NOMEM, "table: out of memory");
	}
	memcpy(cp, nodes, n * sizeof *cp);
	memset(data, 0, nv * sizeof *data);
	struct umb_table_axis *a = &t->x[t->n_x];
	memset(a, 0, sizeof *a);
	snprintf(a->name, sizeof a->name, "%s", name);
	snprintf(a->unit, sizeof a->unit, "%s", unit);
	a->n = n;
	a->nodes = cp;
	t->n_x++;
	t->n_slices = ns;
	free(t->data);
	t->data = data;
	umb_table_free_slices_(t);
	t->prepared = 0;
	t->direct_bilinear = 0;
	return UMB_OK;
}

int umb_table_axis_index(const struct umb_table *t, const char *name)
{
	for (size_t j = 0; j < t->n_x; j++)
		if (!strcmp(t->x[j].name, name))
			return (int)j;
	return -1;
}

double *umb_table_values_x(struct umb_table *t, size_t k, size_t d)
{
	if (!t || d < t->d0 || d >= t->d1 || k >= (t->n_slices ? t->n_slices : 1))
		return NULL;
	return t->data + ((d - t->d0) * (t->n_slices ? t->n_slices : 1) + k) * t->n_channels;
}

const double *umb_table_values_x_const(const struct umb_table *t, size_t k, size_t d)
{
	return umb_table_values_x((struct umb_table *)(uintptr_t)t, k, d);
}

void umb_table_slice_index(const struct umb_table *t, size_t k, size_t *i)
{
	for (size_t j = t->n_x; j-- > 0;) {
		i[j] = k % t->x[j].n;
		k /= t->x[j].n;
	}
}

size_t umb_table_n_dirs(const struct umb_table *t)
{
	return t->n_az * t->n_el;
}

/* Slice 0 (the slices of a direction are adjacent: stride n_slices n_channels). */
double *umb_table_values(struct umb_table *t, size_t d)
{
	return umb_table_values_x(t, 0, d);
}

const double *umb_table_values_const(const struct umb_table *t, size_t d)
{
	return umb_table_values_x_const(t, 0, d);
}

void umb_table_dir(const struct umb_table *t, size_t d, double u_b[3],
		   double *az_rad, double *el_rad)
{
	size_t iel = d / t->n_az, iaz = d % t->n_az;
	double az = t->az[iaz], el = t->el[iel < t->n_el ? iel : t->n_el - 1];
	if (az_rad)
		*az_rad = az;
	if (el_rad)
		*el_rad = el;
	if (u_b) {
		if (el == M_PI_2 || el == -M_PI_2) {
			u_b[0] = 0.0;
			u_b[1] = 0.0;
			u_b[2] = el > 0 ? 1.0 : -1.0;
		} else {
			double ce = cos(el);
			u_b[0] = ce * cos(az);
			u_b[1] = ce * sin(az);
			u_b[2] = sin(el);
		}
	}
}

int umb_table_channel_index(const struct umb_table *t, const char *name)
{
	for (size_t i = 0; i < t->n_channels; i++)
		if (!strcmp(t->channels[i].name, name))
			return (int)i;
	return -1;
}

/* ---- provenance ------------------------------------------------------------ */

static char *dup_str(const char *s)
{
	size_t n = strlen(s) + 1;
	char *r = malloc(n);
	if (r)
		memcpy(r, s, n);
	return r;
}

enum umb_status umb_table_set_prov(struct umb_table *t, const char *key, const char *value,
				   struct umb_err *err)
{
	size_t lo = 0, hi;
	if (!t || !key || !key[0] || !value)
		return umb_err_set(err, UMB_ERR_INVALID, "table provenance: empty key or value");
	if (strlen(key) > 4096 || strlen(value) > (1u << 24))
		return umb_err_set(err, UMB_ERR_INVALID, "table provenance '%.64s': too long", key);
	hi = t->n_prov;
	while (lo < hi) {
		size_t mid = (lo + hi) / 2;
		int c = strcmp(t->prov[mid].key, key);
		if (c == 0) {
			char *v = dup_str(value);
			if (!v)
				return umb_err_set(err, UMB_ERR_NOMEM, "table provenance: out of memory");
			free(t->prov[mid].value);
			t->prov[mid].value = v;
			return UMB_OK;
		}
		if (c < 0)
			lo = mid + 1;
		else
			hi = mid;
	}
	struct umb_table_prov *np = realloc(t->prov, (t->n_prov + 1) * sizeof *np);
	if (!np)
		return umb_err_set(err, UMB_ERR_NOMEM, "table provenance: out of memory");
	t->prov = np;
	char *k = dup_str(key), *v = dup_str(value);
	if (!k || !v) {
		free(k);
		free(v);
		return umb_err_set(err, UMB_ERR_NOMEM, "table provenance: out of memory");
	}
	memmove(&t->prov[lo + 1], &t->prov[lo], (t->n_prov - lo) * sizeof *np);
	t->prov[lo].key = k;
	t->prov[lo].value = v;
	t->n_prov++;
	return UMB_OK;
}

const char *umb_table_get_prov(const struct umb_table *t, const char *key)
{
	for (size_t i = 0; i < t->n_prov; i++)
		if (!strcmp(t->prov[i].key, key))
			return t->prov[i].value;
	return NULL;
}

/* ---- validation and derived fields ---------------------------------------- */

enum umb_status umb_table_validate(const struct umb_table *t, const char *name,
				   struct umb_err *err)
{
	enum umb_status st;
	const char *nm = name ? name : "table";
	if (!t)
		return umb_err_set(err, UMB_ERR_INVALID, "%s: no table", nm);
	if ((st = check_axis(t->az, t->n_az, 0, err)) || (st = check_axis(t->el, t->n_el, 1, err))) {
		umb_err_prefix(err, "%s: ", nm);
		return st;
	}
	if (t->part_count == 0 || t->part_index >= t->part_count)
		return umb_err_set(err, UMB_ERR_INVALID, "%s: part %u of %u", nm, t->part_index,
				   t->part_count);
	size_t d0, d1;
	umb_table_part_range(umb_table_n_dirs(t), t->part_index, t->part_count, &d0, &d1);
	if (d0 != t->d0 || d1 != t->d1)
		return umb_err_set(err, UMB_ERR_INVALID,
				   "%s: part %u of %u must hold directions [%zu, %zu), holds [%zu, %zu)",
				   nm, t->part_index, t->part_count, d0, d1, t->d0, t->d1);
	for (int i = 0; i < 3; i++)
		if (!isfinite(t->r_ref_m[i]))
			return umb_err_set(err, UMB_ERR_INVALID, "%s: reference point is not finite", nm);
	if (!isfinite(t->speed_ratio) || !isfinite(t->temp_ratio))
		return umb_err_set(err, UMB_ERR_INVALID, "%s: flow parameters are not finite", nm);
	if (t->n_x > UMB_TABLE_MAX_X)
		return umb_err_set(err, UMB_ERR_INVALID, "%s: %zu extra axes (at most %d)", nm, t->n_x,
				   UMB_TABLE_MAX_X);
	size_t ns = 1;
	for (size_t j = 0; j < t->n_x; j++) {
		if ((st = umb_table_check_x_axis(t->x[j].name, t->x[j].unit, t->x[j].nodes, t->x[j].n,
						 err))) {
			umb_err_prefix(err, "%s: ", nm);
			return st;
		}
		for (size_t i = 0; i < j; i++)
			if (!strcmp(t->x[i].name, t->x[j].name))
				return umb_err_set(err, UMB_ERR_INVALID, "%s: duplicate extra axis '%s'",
						   nm, t->x[j].name);
		ns *= t->x[j].n; /* bounded by add_axis / the reader */
	}
	if (t->n_x && t->n_channels > UMB_TABLE_X_MAX_CHANNELS)
		return umb_err_set(err, UMB_ERR_INVALID,
				   "%s: a table with extra axes has at most %d channels (has %zu)", nm,
				   UMB_TABLE_X_MAX_CHANNELS, t->n_channels);
	if (t->n_x && t->n_slices != ns)
		return umb_err_set(err, UMB_ERR_INVALID, "%s: %zu slices, the extra axes give %zu", nm,
				   t->n_slices, ns);
	const size_t nd = t->d1 - t->d0;
	size_t nv = ns * nd * t->n_channels;
	for (size_t k = 0; k < nv; k++) {
		if (!isfinite(t->data[k])) {
			size_t d = t->d0 + k / t->n_channels / ns;
			return umb_err_set(err, UMB_ERR_INVALID,
					   "%s: channel %s at direction %zu (az %.6g deg, el %.6g deg)%s%zu "
					   "is not finite",
					   nm, t->channels[k % t->n_channels].name, d,
					   t->az[d % t->n_az] * 180.0 / M_PI,
					   t->el[d / t->n_az] * 180.0 / M_PI, t->n_x ? ", slice " : "",
					   t->n_x ? k / t->n_channels % ns : 0);
		}
	}
	return UMB_OK;
}

static int axis_uniform(const double *v, size_t n, double *step)
{
	if (n < 2) {
		*step = 0.0;
		return 0;
	}
	double s = (v[n - 1] - v[0]) / (double)(n - 1);
	for (size_t i = 1; i < n; i++)
		if (fabs((v[i] - v[i - 1]) - s) > UMB_TABLE_GRID_TOL * s)
			return *step = 0.0, 0;
	*step = s;
	return 1;
}

/* The derived fields of a validated table or slice view (node_stride set):
 * wrap, uniform steps, pole means. */
static enum umb_status prepare_grid(struct umb_table *t, struct umb_err *err)
{
	const size_t nc = t->n_channels, ns = t->node_stride;
	double *pole = calloc(2 * nc, sizeof *pole);
	if (!pole)
		return umb_err_set(err, UMB_ERR_NOMEM, "table: out of memory");

	t->az_uniform = axis_uniform(t->az, t->n_az, &t->az_step);
	t->el_uniform = axis_uniform(t->el, t->n_el, &t->el_step);
	t->az_inv_step = t->az_uniform ? 1.0 / t->az_step : 0.0;
	t->el_inv_step = t->el_uniform ? 1.0 / t->el_step : 0.0;
	/* The azimuth axis closes the circle when the gap from the last node
	 * round to the first is no wider than the widest interior cell. */
	t->az_wrap = 0;
	if (t->n_az >= 2) {
		double maxgap = 0.0;
		for (size_t i = 1; i < t->n_az; i++)
			maxgap = fmax(maxgap, t->az[i] - t->az[i - 1]);
		double gap = t->az[0] + 2.0 * M_PI - t->az[t->n_az - 1];
		t->az_wrap = gap <= maxgap * (1.0 + 1e-6);
	}
	t->pole_lo = t->el[0] == -M_PI_2;
	t->pole_hi = t->el[t->n_el - 1] == M_PI_2;
	/* Pole-row means, summed in azimuth order (deterministic). */
	if (t->part_count == 1) {
		for (int p = 0; p < 2; p++) {
			size_t iel = p == 0 ? 0 : t->n_el - 1;
			for (size_t ic = 0; ic < nc; ic++) {
				double s = 0.0;
				for (size_t ia = 0; ia < t->n_az; ia++)
					s += t->data[(iel * t->n_az + ia) * ns + ic];
				pole[p * nc + ic] = s / (double)t->n_az;
			}
		}
	}
	free(t->pole_avg);
	t->pole_avg = pole;
	t->direct_bilinear = t->part_count == 1 && t->az_wrap && t->az_uniform && t->el_uniform &&
			     t->n_el >= 2 && t->az[0] >= -M_PI && t->az[0] < M_PI;
	return UMB_OK;
}

enum umb_status umb_table_prepare(struct umb_table *t, struct umb_err *err)
{
	enum umb_status st = umb_table_validate(t, NULL, err);
	if (st)
		return st;
	if (!t->n_x)
		t->n_slices = 1;
	t->node_stride = t->n_slices * t->n_channels;
	if ((st = prepare_grid(t, err))) /* the table itself: slice 0 */
		return st;
	umb_table_free_slices_(t);
	if (t->n_x) {
		/* one prepared plain view per slice, its nodes n_slices n_channels
		 * apart; the table itself is looked up through them
		 * (umb_table_interp_x) */
		t->direct_bilinear = 0;
		t->slice_ = calloc(t->n_slices, sizeof *t->slice_);
		t->pair_ = calloc(t->n_slices, sizeof *t->pair_);
		if (!t->slice_ || !t->pair_) {
			umb_table_free_slices_(t);
			return umb_err_set(err, UMB_ERR_NOMEM, "table: out of memory");
		}
		const size_t n_last = t->x[t->n_x - 1].n;
		for (size_t k = 0; k < t->n_slices; k++) {
			/* slice k alone, and (when it has a successor along the last
			 * axis) slices k and k + 1 as one view of 2 n_channels
			 * channels: they are adjacent in every direction's values,
			 * so one direction lookup gives both */
			for (int pr = 0; pr < 2; pr++) {
				struct umb_table *v = pr ? &t->pair_[k] : &t->slice_[k];
				if (pr && k % n_last == n_last - 1)
					continue;
				*v = *t;
				v->n_x = 0;
				v->n_slices = 1;
				v->slice_ = NULL;
				v->pair_ = NULL;
				v->pole_avg = NULL;
				v->n_channels = (pr ? 2 : 1) * t->n_channels;
				v->data = t->data + k * t->n_channels;
				v->owns_ = UMB_TABLE_OWNS_VIEW;
				v->map_ = NULL;
				if ((st = prepare_grid(v, err))) {
					umb_table_free_slices_(t);
					return st;
				}
				v->prepared = 1;
			}
		}
	}
	t->prepared = 1;
	return UMB_OK;
}
