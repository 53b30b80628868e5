/* umbra table export TABLE --csv|--spad|--hdf5 OUT, and umbra table merge PARTS... -o OUT. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <glib.h>
#include <glib/gstdio.h>

#include "umbra/cnum.h"
#include "table_tool.h"
#include "tool.h"

/* File of slice k of a SPAD export to OUT: "STEM-NAME-VALUE[-NAME-VALUE]EXT"
 * (EXT the extension of OUT's file name, VALUE %.10g, angles in deg with
 * "deg" appended): out/drag.spo -> out/drag-speed_ratio-7.spo. */
static char *spad_slice_path(const struct umb_table *t, size_t k, const char *out)
{
	const char *base = strrchr(out, '/');
	const char *dot = strrchr(base ? base + 1 : out, '.');
	size_t stem = dot && dot != (base ? base + 1 : out) ? (size_t)(dot - out) : strlen(out);
	size_t ix[UMB_TABLE_MAX_X];
	GString *p = g_string_new_len(out, (gssize)stem);
	umb_table_slice_index(t, k, ix);
	for (size_t j = 0; j < t->n_x; j++) {
		char v[48];
		int rad = !strcmp(t->x[j].unit, "rad");
		double x = umb_plus_zero(t->x[j].nodes[ix[j]]);
		umb_snprintf_c(v, sizeof v, "%.10g%s", rad ? x * 180.0 / M_PI : x, rad ? "deg" : "");
		g_string_append_printf(p, "-%s-%s", t->x[j].name, v);
	}
	if (stem < strlen(out))
		g_string_append(p, out + stem);
	return g_string_free(p, FALSE);
}

/* A SPAD export of a table with extra axes: one file per node (SPAD has no
 * third axis); on an error the files already written are removed. */
static enum umb_status export_spad_slices(const struct umb_table *t, const char *out,
					  struct umb_err *err)
{
	const size_t ns = t->n_slices;
	char **paths = g_new0(char *, ns + 1);
	enum umb_status st = UMB_OK;
	size_t done = 0;
	for (size_t k = 0; k < ns; k++) {
		paths[k] = spad_slice_path(t, k, out);
		for (size_t i = 0; i < k; i++)
			if (!strcmp(paths[i], paths[k])) {
				st = umb_err_set(err, UMB_ERR_UNSUPPORTED,
						 "%s: two extra-axis nodes give the same file name %s "
						 "(nodes closer than 10 digits)", out, paths[k]);
				goto done;
			}
	}
	for (; done < ns; done++)
		if ((st = umb_table_export_spad_slice(t, done, paths[done], err)))
			break;
	if (st)
		for (size_t i = 0; i < done; i++)
			g_unlink(paths[i]);
	else
		for (size_t k = 0; k < ns; k++)
			fprintf(stderr, "umbra table export: wrote %s\n", paths[k]);
done:
	g_strfreev(paths);
	return st;
}

int table_export(int argc, char **argv)
{
	gchar *csv = NULL, *spad = NULL, *h5 = NULL;
	GOptionEntry entries[] = {
		{ "csv", 0, 0, G_OPTION_ARG_FILENAME, &csv, "CSV, one row per direction: az_deg, el_deg, channels", "OUT" },
		{ "spad", 0, 0, G_OPTION_ARG_FILENAME, &spad, "SPAD area-vector file, force and torque (GMAT SPADSRPFile/SPADDragFile, STK .spo)", "OUT" },
		{ "hdf5", 0, 0, G_OPTION_ARG_FILENAME, &h5, "HDF5 file (needs the hdf5 build feature)", "OUT" },
		{ NULL },
	};
	GOptionContext *ctx = g_option_context_new("TABLE - write a table in another format");
	GError *gerr = NULL;
	struct umb_err err = { 0 };
	struct umb_table *t = NULL;
	int rc = TOOL_EXIT_USAGE;

	tool_options_add(ctx, entries);
	g_option_context_set_description(ctx,
		"Formats: docs/table-format.md.  Outputs are written atomically, their folder created\n"
		"if missing.  A table with extra axes (speed_ratio, temp_ratio, joint_angle): CSV has a\n"
		"column per axis, HDF5 a leading dimension per axis with its coordinate variable,\n"
		"and --spad OUT writes one SPAD file per node (SPAD has no third axis), named\n"
		"STEM-AXIS-VALUE.EXT after OUT (out/drag.spo -> out/drag-speed_ratio-7.spo; joint\n"
		"angles in deg: out/arm-joint_angle-30deg.spo); on an error none is left.\n"
		"Units: as in the table: angles deg, force per unit pressure m^2, torque m^3, area m^2.\n"
		"Exit status: 0 written, 2 bad input (nothing written).\n"
		"Example: umbra table export tables/kepler-srp-10deg.utab --csv out/kepler-srp.csv");
	if (!g_option_context_parse(ctx, &argc, &argv, &gerr)) {
		rc = tool_fail("table export", "%s", gerr->message);
		goto out;
	}
	if (argc != 2) {
		rc = tool_fail("table export", "expected one TABLE (see --help)");
		goto out;
	}
	if (!!csv + !!spad + !!h5 != 1) {
		rc = tool_fail("table export", "give exactly one of --csv OUT, --spad OUT, --hdf5 OUT");
		goto out;
	}
	if (umb_table_open(argv[1], UMB_TABLE_OPEN_MMAP, &t, &err)) {
		rc = tool_fail_err("table export", &err);
		goto out;
	}
	enum umb_status st;
	const char *outp = csv ? csv : spad ? spad : h5;
	if (tool_make_parent(outp, &err))
		st = UMB_ERR_IO;
	else if (csv)
		st = umb_table_export_csv(t, csv, &err);
	else if (spad && t->n_x)
		st = export_spad_slices(t, spad, &err);
	else if (spad)
		st = umb_table_export_spad(t, spad, &err);
	else
		st = table_export_hdf5(t, h5, &err);
	if (st) {
		rc = tool_fail_err("table export", &err);
		goto out;
	}
	if (spad && t->n_x)
		fprintf(stderr, "umbra table export: %zu SPAD files (%zu directions each)\n", t->n_slices,
			umb_table_n_dirs(t));
	else
		fprintf(stderr, "umbra table export: wrote %s (%zu directions)\n", outp, umb_table_n_dirs(t));
	rc = TOOL_EXIT_OK;
out:
	if (gerr)
		g_error_free(gerr);
	umb_table_free(t);
	g_free(csv);
	g_free(spad);
	g_free(h5);
	g_option_context_free(ctx);
	return rc;
}

int table_merge(int argc, char **argv)
{
	gchar *outp = NULL;
	GOptionEntry entries[] = {
		{ "output", 'o', 0, G_OPTION_ARG_FILENAME, &outp, "Merged table to write", "OUT" },
		{ NULL },
	};
	GOptionContext *ctx = g_option_context_new("PARTS... - merge the parts of a sharded table (umbra tables --shard I/N)");
	GError *gerr = NULL;
	struct umb_err err = { 0 };
	int rc = TOOL_EXIT_USAGE;

	tool_options_add(ctx, entries);
	g_option_context_set_description(ctx,
		"Every part's CRC is checked; the parts must come from the same mesh, options and grid\n"
		"and cover every direction exactly once (any order).  The result is byte-identical to\n"
		"the table a single process writes; the folder of OUT is created if missing.\n"
		"Units: none of its own (the parts' units are kept).\n"
		"Exit status: 0 written, 2 bad input (parts that do not fit; nothing written).\n"
		"Example: umbra table merge out/p0.utab out/p1.utab -o out/sat.utab");
	if (!g_option_context_parse(ctx, &argc, &argv, &gerr)) {
		rc = tool_fail("table merge", "%s", gerr->message);
		goto out;
	}
	if (!outp) {
		rc = tool_fail("table merge", "missing -o OUT");
		goto out;
	}
	if (argc < 2) {
		rc = tool_fail("table merge", "expected one or more PARTS (see --help)");
		goto out;
	}
	if (tool_make_parent(outp, &err) ||
	    umb_table_merge_files((const char *const *)(argv + 1), (size_t)(argc - 1), outp, &err)) {
		rc = tool_fail_err("table merge", &err);
		goto out;
	}
	fprintf(stderr, "umbra table merge: %d parts -> %s\n", argc - 1, outp);
	rc = TOOL_EXIT_OK;
out:
	if (gerr)
		g_error_free(gerr);
	g_free(outp);
	g_option_context_free(ctx);
	return rc;
}
