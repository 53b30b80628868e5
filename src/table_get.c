/* umbra table get TABLE (--dir X,Y,Z | --azel AZ_DEG EL_DEG | --dirs FILE|-) [--method M] [--json]. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <glib.h>

#include "umbra/cnum.h"
#include "json.h"
#include "table_tool.h"
#include "tool.h"

#define CMD "table get"

/* "--azel AZ EL" takes two values, which may be negative numbers that
 * GOption would read as options: take them out of argv first. */
static int take_azel(int *argc, char **argv, double azel[2], int *found)
{
	for (int i = 1; i < *argc; i++) {
		if (strcmp(argv[i], "--azel"))
			continue;
		if (i + 2 >= *argc)
			return -1;
		for (int k = 0; k < 2; k++)
			if (tool_parse_number(argv[i + 1 + k], &azel[k]))
				return -1;
		for (int k = i; k + 3 <= *argc; k++)
			argv[k] = argv[k + 3];
		*argc -= 3;
		*found = 1;
		return 0;
	}
	return 0;
}

/* Unit vector of azimuth/elevation in degrees (the poles exactly). */
static void azel_unit(double az_deg, double el_deg, double u[3])
{
	double a = az_deg * M_PI / 180.0, e = el_deg * M_PI / 180.0;
	if (fabs(el_deg) == 90.0) {
		u[0] = u[1] = 0.0;
		u[2] = el_deg > 0 ? 1.0 : -1.0;
	} else {
		u[0] = cos(e) * cos(a);
		u[1] = cos(e) * sin(a);
		u[2] = sin(e);
	}
}

static double az_of(const double u[3])
{
	return (u[0] == 0 && u[1] == 0) ? 0.0 : atan2(u[1], u[0]) * 180.0 / M_PI;
}

static double el_of(const double u[3])
{
	return asin(fmax(-1.0, fmin(1.0, u[2]))) * 180.0 / M_PI;
}

/* One direction of a --dirs file. */
struct dirs_row {
	double u[3];
	double az_deg, el_deg; /* as given, or of u */
	unsigned line;
};

/* Read a --dirs file ("-" is stdin): one direction a line, "AZ_DEG EL_DEG"
 * or "X Y Z" (need not be unit), numbers separated by blanks or commas, '#'
 * starts a comment.  Numbers are read in the C locale.  On error prints
 * FILE:LINE and returns TOOL_EXIT_USAGE with *rows untouched. */
static int read_dirs(const char *path, GArray **rows)
{
	char *text = NULL;
	gsize len = 0;
	GError *gerr = NULL;
	int rc = TOOL_EXIT_USAGE;
	if (!strcmp(path, "-")) {
		GString *b = g_string_new(NULL);
		char buf[4096];
		size_t n;
		while ((n = fread(buf, 1, sizeof buf, stdin)) > 0)
			g_string_append_len(b, buf, (gssize)n);
		len = b->len;
		text = g_string_free(b, FALSE);
	} else if (!g_file_get_contents(path, &text, &len, &gerr)) {
		tool_fail(CMD, "--dirs: %s", gerr->message);
		g_error_free(gerr);
		return TOOL_EXIT_USAGE;
	}
	const char *name = strcmp(path, "-") ? path : "(stdin)";
	GArray *a = g_array_new(FALSE, FALSE, sizeof(struct dirs_row));
	char **lines = g_strsplit(text, "\n", -1);
	for (unsigned i = 0; lines[i]; i++) {
		char *hash = strchr(lines[i], '#');
		if (hash)
			*hash = '\0';
		double v[4];
		int n = 0;
		const char *p = lines[i];
		for (;;) {
			while (*p == ' ' || *p == '\t' || *p == ',' || *p == '\r')
				p++;
			if (!*p)
				break;
			char *end;
			double x = g_ascii_strtod(p, &end);
			if (end == p || !isfinite(x) || n == 4 ||
			    (*end && *end != ' ' && *end != '\t' && *end != ',' && *end != '\r')) {
				n = -1;
				break;
			}
			v[n++] = x;
			p = end;
		}
		if (n == 0)
			continue;
		struct dirs_row r = { .line = i + 1 };
		if (n == 2 && fabs(v[1]) <= 90.0) {
			azel_unit(v[0], v[1], r.u);
			r.az_deg = v[0];
			r.el_deg = v[1];
		} else if (n == 3 && v[0] * v[0] + v[1] * v[1] + v[2] * v[2] > 0) {
			double nrm = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
			for (int k = 0; k < 3; k++)
				r.u[k] = v[k] / nrm;
			r.az_deg = az_of(r.u);
			r.el_deg = el_of(r.u);
		} else {
			tool_fail(CMD, "%s:%u: expected 'AZ_DEG EL_DEG' (elevation in [-90, 90]) or 'X Y Z' "
				  "(not all zero), got '%s'", name, i + 1, g_strstrip(lines[i]));
			goto out;
		}
		g_array_append_val(a, r);
	}
	if (a->len == 0) {
		tool_fail(CMD, "%s: no directions", name);
		goto out;
	}
	*rows = a;
	a = NULL;
	rc = TOOL_EXIT_OK;
out:
	if (a)
		g_array_free(a, TRUE);
	g_strfreev(lines);
	g_free(text);
	return rc;
}

/* Interpolate at u; on failure print "WHERE: ..." and return TOOL_EXIT_USAGE. */
static int interp_at(const struct umb_table *t, const char *path, const char *where, const double u[3],
		     const double *x, unsigned method, double *vals)
{
	enum umb_status st = umb_table_interp_x(t, u, x, (enum umb_interp)method, vals);
	if (st == UMB_ERR_RANGE)
		return tool_fail(CMD, "%s: direction (%g, %g, %g)%s is outside the table's grid (--outside error)",
				 where, u[0], u[1], u[2], t->n_x ? " or the --at values" : "");
	if (st)
		return tool_fail(CMD, "%s: cannot interpolate: %s", path, umb_status_str(st));
	return TOOL_EXIT_OK;
}

/* The JSON keys of one direction: dir_b, az_deg, el_deg, force_m2,
 * torque_m3, area_m2, area_total_m2 (where the table has them), channels. */
static void json_direction(struct json *j, const struct umb_table *t, const double u[3], double az_deg,
			   double el_deg, const double *v)
{
	struct table_sample s;
	table_sample_group(t, v, &s);
	json_kv_doubles(j, "dir_b", u, 3);
	json_kv_double(j, "az_deg", az_deg);
	json_kv_double(j, "el_deg", el_deg);
	if (s.has_force)
		json_kv_doubles(j, "force_m2", s.force_m2, 3);
	if (s.has_torque)
		json_kv_doubles(j, "torque_m3", s.torque_m3, 3);
	if (s.has_area)
		json_kv_double(j, "area_m2", s.area_m2);
	if (s.has_area_total)
		json_kv_double(j, "area_total_m2", s.area_total_m2);
	json_key(j, "channels");
	json_begin_object(j);
	for (size_t c = 0; c < t->n_channels; c++)
		json_kv_double(j, t->channels[c].name, v[c]);
	json_end_object(j);
}

static const char *method_name(unsigned method)
{
	return (method & UMB_INTERP_METHOD_MASK) == UMB_INTERP_BICUBIC ? "bicubic" : "bilinear";
}

/* Start the JSON object on stdout: file, kind, method, r_ref_m. */
static void json_head(struct json *j, const struct umb_table *t, const char *path, unsigned method)
{
	json_init(j, stdout, 1);
	json_begin_object(j);
	json_kv_string(j, "file", path);
	json_kv_string(j, "kind", t->kind);
	json_kv_string(j, "method", method_name(method));
	json_kv_doubles(j, "r_ref_m", t->r_ref_m, 3);
}

/* The --at values of the extra axes, in the JSON object. */
static void json_at(struct json *j, const struct umb_table *t, const double *x)
{
	if (!t->n_x)
		return;
	json_key(j, "at");
	json_begin_object(j);
	for (size_t k = 0; k < t->n_x; k++)
		json_kv_double(j, t->x[k].name, x[k]);
	json_end_object(j);
}

int table_parse_at(const char *cmd, const struct umb_table *t, const char *path, char **at, double *x)
{
	int have[UMB_TABLE_MAX_X] = { 0 };
	for (size_t i = 0; at && at[i]; i++) {
		const char *eq = strchr(at[i], '=');
		char name[UMB_TABLE_NAME_LEN];
		if (!eq || eq == at[i] || (size_t)(eq - at[i]) >= sizeof name)
			return tool_fail(cmd, "--at '%s': expected NAME=VALUE (an extra axis of the table)",
					 at[i]);
		memcpy(name, at[i], (size_t)(eq - at[i]));
		name[eq - at[i]] = '\0';
		int k = umb_table_axis_index(t, name);
		if (k < 0)
			return tool_fail(cmd, "--at '%s': %s has no extra axis '%s'%s", at[i], path, name,
					 t->n_x ? "" : " (it has only azimuth and elevation)");
		double v;
		if (tool_parse_number(eq + 1, &v))
			return tool_fail(cmd, "--at '%s': '%s' is not a number", at[i], eq + 1);
		if (have[k])
			return tool_fail(cmd, "--at '%s': the axis '%s' is given twice", at[i], name);
		x[k] = v;
		have[k] = 1;
	}
	for (size_t k = 0; k < t->n_x; k++)
		if (!have[k]) {
			char lo[32], hi[32];
			umb_snprintf_c(lo, sizeof lo, "%g", t->x[k].nodes[0]);
			umb_snprintf_c(hi, sizeof hi, "%g", t->x[k].nodes[t->x[k].n - 1]);
			return tool_fail(cmd, "%s has the extra axis '%s' [%s] (nodes %s .. %s): give --at %s=VALUE",
					 path, t->x[k].name, t->x[k].unit, lo, hi, t->x[k].name);
		}
	return TOOL_EXIT_OK;
}

/* Many directions: CSV (one row a direction, as "umbra table export --csv"
 * plus the unit vector) or one JSON object with an array of rows.  Every
 * direction is interpolated before anything is printed. */
static int get_many(const struct umb_table *t, const char *path, const char *dirs_path, const double *x,
		    unsigned method, int as_json)
{
	GArray *rows = NULL;
	if (read_dirs(dirs_path, &rows))
		return TOOL_EXIT_USAGE;
	size_t nc = t->n_channels;
	double *vals = g_new0(double, nc * rows->len);
	int rc = TOOL_EXIT_USAGE;
	for (unsigned i = 0; i < rows->len; i++) {
		const struct dirs_row *r = &g_array_index(rows, struct dirs_row, i);
		char *where = g_strdup_printf("%s:%u", strcmp(dirs_path, "-") ? dirs_path : "(stdin)", r->line);
		int bad = interp_at(t, path, where, r->u, x, method, vals + i * nc);
		g_free(where);
		if (bad)
			goto out;
	}
	if (as_json) {
		struct json j;
		json_head(&j, t, path, method);
		json_at(&j, t, x);
		json_key(&j, "units");
		json_begin_object(&j);
		for (size_t c = 0; c < nc; c++)
			json_kv_string(&j, t->channels[c].name, t->channels[c].unit);
		json_end_object(&j);
		json_key(&j, "rows");
		json_begin_array(&j);
		for (unsigned i = 0; i < rows->len; i++) {
			const struct dirs_row *r = &g_array_index(rows, struct dirs_row, i);
			json_begin_object(&j);
			json_direction(&j, t, r->u, r->az_deg, r->el_deg, vals + i * nc);
			json_end_object(&j);
		}
		json_end_array(&j);
		json_end_object(&j);
		json_finish(&j);
	} else {
		printf("az_deg,el_deg,dir_x,dir_y,dir_z");
		for (size_t c = 0; c < nc; c++)
			printf(",%s [%s]", t->channels[c].name, t->channels[c].unit);
		printf("\n");
		for (unsigned i = 0; i < rows->len; i++) {
			const struct dirs_row *r = &g_array_index(rows, struct dirs_row, i);
			umb_fprintf_c(stdout, "%.17g,%.17g,%.17g,%.17g,%.17g", umb_plus_zero(r->az_deg),
				      umb_plus_zero(r->el_deg), umb_plus_zero(r->u[0]), umb_plus_zero(r->u[1]),
				      umb_plus_zero(r->u[2]));
			for (size_t c = 0; c < nc; c++)
				umb_fprintf_c(stdout, ",%.17g", umb_plus_zero(vals[i * nc + c]));
			printf("\n");
		}
	}
	rc = TOOL_EXIT_OK;
out:
	g_free(vals);
	g_array_free(rows, TRUE);
	return rc;
}

int table_get(int argc, char **argv)
{
	gchar *dir_s = NULL, *dirs_s = NULL, *method_s = NULL, *outside_s = NULL, **at_s = NULL;
	gboolean as_json = FALSE;
	GOptionEntry entries[] = {
		{ "dir", 0, 0, G_OPTION_ARG_STRING, &dir_s, "Direction towards the source, body frame (need not be unit)", "X,Y,Z" },
		{ "azel", 0, 0, G_OPTION_ARG_NONE, NULL, "Direction as azimuth and elevation (degrees); takes two values", "AZ_DEG EL_DEG" },
		{ "dirs", 0, 0, G_OPTION_ARG_FILENAME, &dirs_s, "Many directions, one a line: 'AZ_DEG EL_DEG' or 'X Y Z' ('-': standard input); CSV out, or JSON with --json", "FILE" },
		{ "method", 0, 0, G_OPTION_ARG_STRING, &method_s, "bilinear (default) or bicubic", "M" },
		{ "outside", 0, 0, G_OPTION_ARG_STRING, &outside_s, "Outside a partial grid: clamp (default), extrapolate or error", "P" },
		{ "at", 0, 0, G_OPTION_ARG_STRING_ARRAY, &at_s, "Value on an extra axis of the table (e.g. speed_ratio=6.2 of a drag table over the speed ratio); once per extra axis", "NAME=VALUE" },
		{ "json", 0, 0, G_OPTION_ARG_NONE, &as_json, "Print one JSON object", NULL },
		{ NULL },
	};
	GOptionContext *ctx = g_option_context_new("TABLE - interpolated force, torque and area at one or many directions");
	GError *gerr = NULL;
	struct umb_err err = { 0 };
	struct umb_table *t = NULL;
	double *vals = NULL;
	int rc = TOOL_EXIT_USAGE;
	double azel[2];
	int have_azel = 0;
	gboolean dummy = FALSE;

	entries[1].arg_data = &dummy;
	tool_options_add(ctx, entries);
	g_option_context_set_description(ctx,
		"The direction is the unit vector towards the source in body axes: towards the Sun\n"
		"for SRP, the direction the flow comes from for drag (docs/conventions.md).\n"
		"JSON keys: force_m2, torque_m3, area_m2 (lit projected area) where present.\n"
		"Units: --azel in deg; per unit pressure force m^2, torque m^3 (about the table's\n"
		"reference point), area m^2; multiply by the pressure (Pa) for N and N m; --at in the\n"
		"axis' unit (umbra table info lists the extra axes; speed and temperature ratios are\n"
		"dimensionless), linear between its nodes, --outside applies beyond them.\n"
		"--dirs FILE: one direction a line, 'AZ_DEG EL_DEG' (degrees) or 'X Y Z' (body frame,\n"
		"normalised), separated by blanks or commas, '#' starts a comment.  Output: CSV with\n"
		"the header az_deg,el_deg,dir_x,dir_y,dir_z,CHANNEL [UNIT]...  (units m^2, m^3), or\n"
		"with --json one object with \"units\" and \"rows\" (keys as for one direction).\n"
		"Exit status: 0 ok, 2 bad input (a bad --dirs line is named FILE:LINE; nothing is printed;\n"
		"or a direction outside the grid with --outside error).\n"
		"Example: umbra table get tables/kepler-srp-10deg.utab --azel 30 -20\n"
		"         printf '0 0\\n90 45\\n0 0 1\\n' | umbra table get tables/kepler-srp-10deg.utab --dirs -\n"
		"         umbra table get drag-s.utab --azel 0 0 --at speed_ratio=6.2");
	if (take_azel(&argc, argv, azel, &have_azel)) {
		rc = tool_fail(CMD, "--azel needs two numbers: AZ_DEG EL_DEG");
		goto out;
	}
	if (!g_option_context_parse(ctx, &argc, &argv, &gerr)) {
		rc = tool_fail(CMD, "%s", gerr->message);
		goto out;
	}
	if (argc != 2) {
		rc = tool_fail(CMD, "expected one TABLE (see --help)");
		goto out;
	}
	if (!!dir_s + have_azel + !!dirs_s != 1) {
		rc = tool_fail(CMD, "give exactly one of --dir X,Y,Z, --azel AZ_DEG EL_DEG and --dirs FILE");
		goto out;
	}
	unsigned method = UMB_INTERP_BILINEAR;
	if (method_s && !strcmp(method_s, "bicubic"))
		method = UMB_INTERP_BICUBIC;
	else if (method_s && strcmp(method_s, "bilinear")) {
		rc = tool_fail(CMD, "--method '%s': expected bilinear or bicubic", method_s);
		goto out;
	}
	if (!outside_s || !strcmp(outside_s, "clamp"))
		method |= UMB_INTERP_CLAMP;
	else if (!strcmp(outside_s, "extrapolate"))
		method |= UMB_INTERP_EXTRAPOLATE;
	else if (!strcmp(outside_s, "error"))
		method |= UMB_INTERP_STRICT;
	else {
		rc = tool_fail(CMD, "--outside '%s': expected clamp, extrapolate or error", outside_s);
		goto out;
	}
	double u[3] = { 0, 0, 1 };
	if (dirs_s) {
		/* read after the table: a missing table is reported first */
	} else if (dir_s) {
		if (tool_parse_direction(CMD, "--dir", dir_s, u)) {
			rc = TOOL_EXIT_USAGE;
			goto out;
		}
		double n = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
		for (int k = 0; k < 3; k++)
			u[k] /= n;
	} else {
		if (azel[1] < -90.0 || azel[1] > 90.0) {
			rc = tool_fail(CMD, "--azel: elevation %g deg outside [-90, 90]", azel[1]);
			goto out;
		}
		azel_unit(azel[0], azel[1], u);
	}
	const char *path = argv[1];
	if (umb_table_open(path, UMB_TABLE_OPEN_MMAP, &t, &err)) {
		rc = tool_fail_err(CMD, &err);
		goto out;
	}
	if (t->part_count != 1) {
		rc = tool_fail(CMD, "%s: part %u of %u of a sharded table; merge the parts first "
			       "(umbra table merge)", path, t->part_index + 1, t->part_count);
		goto out;
	}
	double x[UMB_TABLE_MAX_X] = { 0 };
	if ((rc = table_parse_at(CMD, t, path, at_s, x)))
		goto out;
	rc = TOOL_EXIT_USAGE;
	if (dirs_s) {
		rc = get_many(t, path, dirs_s, x, method, as_json);
		goto out;
	}
	vals = g_new0(double, t->n_channels);
	if (interp_at(t, path, path, u, x, method, vals))
		goto out;
	struct table_sample s;
	table_sample_group(t, vals, &s);
	double az_deg = az_of(u), el_deg = el_of(u);
	const char *mname = method_name(method);
	if (as_json) {
		struct json j;
		json_head(&j, t, path, method);
		json_at(&j, t, x);
		json_direction(&j, t, u, az_deg, el_deg, vals);
		json_end_object(&j);
		json_finish(&j);
	} else {
		printf("direction (body, towards the source) %.10g %.10g %.10g  (az %.6g deg, el %.6g deg)\n",
		       u[0], u[1], u[2], az_deg, el_deg);
		printf("method %s\n", mname);
		for (size_t k = 0; k < t->n_x; k++)
			umb_fprintf_c(stdout, "at %s = %.10g%s%s\n", t->x[k].name, x[k],
				      strcmp(t->x[k].unit, "1") ? " " : "", strcmp(t->x[k].unit, "1") ? t->x[k].unit : "");
		if (s.has_force)
			printf("force_m2   %.10g %.10g %.10g\n", s.force_m2[0], s.force_m2[1], s.force_m2[2]);
		if (s.has_torque)
			printf("torque_m3  %.10g %.10g %.10g  (about %.6g %.6g %.6g m)\n", s.torque_m3[0],
			       s.torque_m3[1], s.torque_m3[2], t->r_ref_m[0], t->r_ref_m[1], t->r_ref_m[2]);
		if (s.has_area)
			printf("area_m2    %.10g\n", s.area_m2);
		for (size_t i = 0; i < t->n_channels; i++)
			printf("  %-12s %.17g %s\n", t->channels[i].name, vals[i], t->channels[i].unit);
	}
	rc = TOOL_EXIT_OK;
out:
	if (gerr)
		g_error_free(gerr);
	g_free(vals);
	g_free(dir_s);
	g_free(dirs_s);
	g_free(method_s);
	g_free(outside_s);
	g_strfreev(at_s);
	umb_table_free(t);
	g_option_context_free(ctx);
	return rc;
}
