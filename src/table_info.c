/* umbra table info TABLE [--json]: what a table file holds. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <glib.h>

#include "json.h"
#include "umbra/cnum.h"
#include "table_tool.h"
#include "tool.h"

#define CMD "table info"

/* Format version and stored CRC straight from the file bytes. */
static int file_facts(const char *path, unsigned *major, unsigned *minor, unsigned long *crc,
		      long *size)
{
	unsigned char h[12], c[4];
	FILE *f = fopen(path, "rb");
	if (!f)
		return -1;
	int ok = fread(h, 1, 12, f) == 12 && fseek(f, -4, SEEK_END) == 0 && fread(c, 1, 4, f) == 4;
	*size = ftell(f);
	fclose(f);
	if (!ok)
		return -1;
	*major = h[8] | (unsigned)h[9] << 8;
	*minor = h[10] | (unsigned)h[11] << 8;
	*crc = c[0] | (unsigned long)c[1] << 8 | (unsigned long)c[2] << 16 | (unsigned long)c[3] << 24;
	return 0;
}

static double deg(double rad)
{
	return rad * 180.0 / M_PI;
}

static void axis_json(struct json *j, const char *key, const double *v, size_t n, int uniform,
		      double step)
{
	json_key(j, key);
	json_begin_object(j);
	json_kv_int(j, "n", (long long)n);
	json_kv_double(j, "first_deg", deg(v[0]));
	json_kv_double(j, "last_deg", deg(v[n - 1]));
	json_key(j, "step_deg");
	if (uniform)
		json_double(j, deg(step));
	else
		json_null(j);
	json_end_object(j);
}

static void axis_text(const char *what, const double *v, size_t n, int uniform, double step,
		      const char *extra)
{
	printf("%-16s %zu nodes, %.10g .. %.10g deg", what, n, deg(v[0]), deg(v[n - 1]));
	if (uniform)
		printf(", step %.10g deg", deg(step));
	else if (n > 1)
		printf(", non-uniform");
	printf("%s\n", extra);
}

int table_info(int argc, char **argv)
{
	gboolean as_json = FALSE;
	GOptionEntry entries[] = {
		{ "json", 0, 0, G_OPTION_ARG_NONE, &as_json, "Print one JSON object", NULL },
		{ NULL },
	};
	GOptionContext *ctx = g_option_context_new("TABLE - axes, channels, kind, reference point, provenance, size");
	GError *gerr = NULL;
	struct umb_err err = { 0 };
	struct umb_table *t = NULL;
	int rc = TOOL_EXIT_USAGE;

	tool_options_add(ctx, entries);
	g_option_context_set_description(ctx,
		"Units: axes in deg, reference point in m, channels per unit pressure (force m^2,\n"
		"torque m^3, area m^2), sizes in bytes.\n"
		"Exit status: 0 ok, 2 bad input (not a table, damaged).\n"
		"Example: umbra table info tables/kepler-srp-10deg.utab");
	if (!g_option_context_parse(ctx, &argc, &argv, &gerr)) {
		rc = tool_fail(CMD, "%s", gerr->message);
		goto out;
	}
	if (argc != 2) {
		rc = tool_fail(CMD, "expected one TABLE (see --help)");
		goto out;
	}
	const char *path = argv[1];
	if (umb_table_open(path, UMB_TABLE_OPEN_MMAP, &t, &err)) {
		rc = tool_fail_err(CMD, &err);
		goto out;
	}
	unsigned major = 0, minor = 0;
	unsigned long crc = 0;
	long size = 0;
	if (file_facts(path, &major, &minor, &crc, &size)) {
		rc = tool_fail(CMD, "%s: cannot read", path);
		goto out;
	}
	char crc_s[16];
	snprintf(crc_s, sizeof crc_s, "0x%08lx", crc);
	if (as_json) {
		struct json j;
		char ver[32];
		snprintf(ver, sizeof ver, "%u.%u", major, minor);
		json_init(&j, stdout, 1);
		json_begin_object(&j);
		json_kv_string(&j, "file", path);
		json_kv_string(&j, "format_version", ver);
		json_kv_int(&j, "size_bytes", size);
		json_kv_string(&j, "crc32", crc_s);
		json_kv_string(&j, "kind", t->kind);
		axis_json(&j, "azimuth_deg", t->az, t->n_az, t->az_uniform, t->az_step);
		axis_json(&j, "elevation_deg", t->el, t->n_el, t->el_uniform, t->el_step);
		/* extra axes (format 2.0): name, unit, nodes in that unit */
		json_key(&j, "extra_axes");
		json_begin_array(&j);
		for (size_t k = 0; k < t->n_x; k++) {
			json_begin_object(&j);
			json_kv_string(&j, "name", t->x[k].name);
			json_kv_string(&j, "unit", t->x[k].unit);
			json_kv_doubles(&j, "nodes", t->x[k].nodes, t->x[k].n);
			json_end_object(&j);
		}
		json_end_array(&j);
		json_kv_bool(&j, "azimuth_closes_circle", t->az_wrap);
		json_kv_bool(&j, "south_pole", t->pole_lo);
		json_kv_bool(&j, "north_pole", t->pole_hi);
		json_kv_int(&j, "n_directions", (long long)umb_table_n_dirs(t));
		json_kv_int(&j, "part_index", t->part_index);
		json_kv_int(&j, "part_count", t->part_count);
		json_kv_int(&j, "first_direction", (long long)t->d0);
		json_kv_int(&j, "end_direction", (long long)t->d1);
		json_key(&j, "channels");
		json_begin_array(&j);
		for (size_t i = 0; i < t->n_channels; i++) {
			json_begin_object(&j);
			json_kv_string(&j, "name", t->channels[i].name);
			json_kv_string(&j, "unit", t->channels[i].unit);
			json_end_object(&j);
		}
		json_end_array(&j);
		json_kv_doubles(&j, "r_ref_m", t->r_ref_m, 3);
		json_kv_double(&j, "speed_ratio", t->speed_ratio);
		json_kv_double(&j, "temp_ratio", t->temp_ratio);
		json_key(&j, "provenance");
		json_begin_object(&j);
		for (size_t i = 0; i < t->n_prov; i++)
			json_kv_string(&j, t->prov[i].key, t->prov[i].value);
		json_end_object(&j);
		json_end_object(&j);
		json_finish(&j);
	} else {
		printf("%-16s %s\n", "file", path);
		printf("%-16s %u.%u, %ld bytes, CRC-32 %s\n", "format", major, minor, size, crc_s);
		printf("%-16s %s\n", "kind", t->kind);
		axis_text("azimuth", t->az, t->n_az, t->az_uniform, t->az_step,
			  t->az_wrap ? ", closes the circle" : ", partial range");
		axis_text("elevation", t->el, t->n_el, t->el_uniform, t->el_step,
			  t->pole_lo && t->pole_hi ? ", both poles" :
			  t->pole_lo ? ", south pole" : t->pole_hi ? ", north pole" : "");
		for (size_t k = 0; k < t->n_x; k++) {
			const struct umb_table_axis *a = &t->x[k];
			printf("%-16s %s [%s]: %zu nodes,", k ? "" : "extra axes", a->name, a->unit, a->n);
			for (size_t i = 0; i < a->n && i < 12; i++)
				umb_fprintf_c(stdout, " %.10g", a->nodes[i]);
			printf("%s\n", a->n > 12 ? " ..." : "");
		}
		if (t->n_x)
			printf("%-16s %zu (the direction grid once per node combination)\n", "slices",
			       t->n_slices);
		printf("%-16s %zu", "directions", umb_table_n_dirs(t));
		if (t->part_count > 1)
			printf(" (this file: part %u of %u, directions [%zu, %zu))", t->part_index + 1,
			       t->part_count, t->d0, t->d1);
		printf("\n%-16s", "channels");
		for (size_t i = 0; i < t->n_channels; i++)
			printf(" %s [%s]", t->channels[i].name, t->channels[i].unit);
		printf("\n%-16s %.17g %.17g %.17g m (body frame)\n", "reference point", t->r_ref_m[0],
		       t->r_ref_m[1], t->r_ref_m[2]);
		if (t->speed_ratio != 0.0 || t->temp_ratio != 0.0 || t->n_x) {
			int sx = umb_table_axis_index(t, UMB_TABLE_AXIS_SPEED_RATIO) >= 0;
			int tx = umb_table_axis_index(t, UMB_TABLE_AXIS_TEMP_RATIO) >= 0;
			printf("%-16s speed ratio ", "flow");
			if (sx)
				printf("over its axis");
			else
				umb_fprintf_c(stdout, "%.10g", t->speed_ratio);
			printf(", temperature ratio ");
			if (tx)
				printf("over its axis\n");
			else if (t->temp_ratio == 0.0 && umb_table_get_prov(t, "tablegen.freestream_temp_K"))
				printf("per facet (wall_temperature_K / %s K)\n",
				       umb_table_get_prov(t, "tablegen.freestream_temp_K"));
			else
				umb_fprintf_c(stdout, "%.10g\n", t->temp_ratio);
		}
		printf("provenance\n");
		for (size_t i = 0; i < t->n_prov; i++) {
			/* multi-line values (a materials file's text): first line and size */
			const char *v = t->prov[i].value, *nl = strchr(v, '\n');
			if (!nl) {
				printf("  %-14s %s\n", t->prov[i].key, v);
				continue;
			}
			size_t lines = 1;
			for (const char *q = v; *q; q++)
				lines += *q == '\n' && q[1];
			printf("  %-14s %.*s ... (%zu lines, %zu bytes; all of it with --json)\n",
			       t->prov[i].key, (int)(nl - v), v, lines, strlen(v));
		}
	}
	rc = TOOL_EXIT_OK;
out:
	if (gerr)
		g_error_free(gerr);
	umb_table_free(t);
	g_option_context_free(ctx);
	return rc;
}
