/* umbra albedo SUBCOMMAND: albedo data preparation (average daily TOMS/OMI
 * files into a map, convert CSV grids, inspect, draw and export maps).
 * Lives in the umbra-albedo module (lib/prep, cairo). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include <glib.h>

#include "umbra-config.h"
#include "umbra/albedo.h"
#include "umbra/albedo_map.h"
#include "umbra/albedo_prep.h"
#include "umbra/atomic_file.h"
#include "umbra/cnum.h"
#include "umbra/sha256.h"

#include "albedo_tool.h"
#include "json.h"
#include "tool.h"

#define FILL_METHOD "zonal linear interpolation between the nearest observed cells of the row, " \
		    "then rows without observations from the nearest observed row (docs/albedo-format.md)"

/* Load a map file (.ualb) or a CSV grid (mean only) as a grid. */
int albedo_tool_load(const char *cmd, const char *path, struct umb_albedo_grid **g)
{
	struct umb_err err = { 0 };
	enum umb_status st = umb_albedo_file_is_map(path) ? umb_albedo_grid_read(path, g, &err) :
			     umb_albedo_grid_from_csv(path, NULL, g, &err);
	return st ? tool_fail_err(cmd, &err) : 0;
}

struct grid_stats {
	size_t observed, zonal, nearest;
	double global_mean, min, max;
	uint32_t count_min, count_max;
};

static void grid_stats(const struct umb_albedo_grid *g, struct grid_stats *s)
{
	double sum = 0.0, wsum = 0.0;
	memset(s, 0, sizeof *s);
	s->min = INFINITY;
	s->max = -INFINITY;
	s->count_min = UINT32_MAX;
	for (size_t i = 0; i < g->n_lat; i++) {
		double l0 = -M_PI_2 + M_PI * (double)i / g->n_lat, l1 = l0 + M_PI / g->n_lat;
		double w = sin(l1) - sin(l0);
		for (size_t j = 0; j < g->n_lon; j++) {
			size_t k = i * g->n_lon + j;
			sum += w * g->mean[k];
			wsum += w;
			s->min = fmin(s->min, g->mean[k]);
			s->max = fmax(s->max, g->mean[k]);
			if (g->flag[k] == UMB_ALBEDO_FILLED_ZONAL)
				s->zonal++;
			else if (g->flag[k] == UMB_ALBEDO_FILLED_NEAREST)
				s->nearest++;
			else {
				s->observed++;
				s->count_min = g->count[k] < s->count_min ? g->count[k] : s->count_min;
				s->count_max = g->count[k] > s->count_max ? g->count[k] : s->count_max;
			}
		}
	}
	if (!s->observed)
		s->count_min = 0;
	s->global_mean = sum / wsum;
}

static void json_stats(struct json *j, const struct umb_albedo_grid *g, const struct grid_stats *s)
{
	json_kv_int(j, "n_lat", (long long)g->n_lat);
	json_kv_int(j, "n_lon", (long long)g->n_lon);
	json_kv_double(j, "lat_step_deg", 180.0 / g->n_lat);
	json_kv_double(j, "lon_step_deg", 360.0 / g->n_lon);
	json_kv_double(j, "global_mean", s->global_mean);
	json_kv_double(j, "min", s->min);
	json_kv_double(j, "max", s->max);
	json_kv_int(j, "cells_observed", (long long)s->observed);
	json_kv_int(j, "cells_filled_zonal", (long long)s->zonal);
	json_kv_int(j, "cells_filled_nearest", (long long)s->nearest);
	json_kv_int(j, "count_min", s->count_min);
	json_kv_int(j, "count_max", s->count_max);
}

static void text_stats(const struct umb_albedo_grid *g, const struct grid_stats *s)
{
	umb_fprintf_c(stdout, "grid: %zu x %zu cells (%.6g x %.6g deg, row 0 south, column 0 from "
		      "-180 deg)\n", g->n_lat, g->n_lon, 180.0 / g->n_lat, 360.0 / g->n_lon);
	umb_fprintf_c(stdout, "global mean (area-weighted): %.6f, min %.6f, max %.6f\n",
		      s->global_mean, s->min, s->max);
	umb_fprintf_c(stdout, "cells: %zu observed (count %u..%u), %zu filled zonally, %zu filled "
		      "from the nearest row\n", s->observed, s->count_min, s->count_max, s->zonal,
		      s->nearest);
}

/* ---- average ---------------------------------------------------------- */

static int albedo_average(int argc, char **argv)
{
	const char *CMD = "albedo average";
	gchar *out = NULL, *frames = NULL, *anim = NULL;
	gboolean json = FALSE, quiet = FALSE;
	GOptionEntry entries[] = {
		{ "output", 'o', 0, G_OPTION_ARG_FILENAME, &out, "Albedo map to write (.ualb)", "MAP" },
		{ "frames", 0, 0, G_OPTION_ARG_FILENAME, &frames,
		  "Write the animation of the averaging: DIR/frame-0001.png ... (running mean after "
		  "each file) and, where built with libwebp, DIR/averaging.webp", "DIR" },
		{ "json", 0, 0, G_OPTION_ARG_NONE, &json, "Summary as JSON", NULL },
		{ "quiet", 'q', 0, G_OPTION_ARG_NONE, &quiet, "No progress on stderr", NULL },
		{ NULL },
	};
	GOptionContext *ctx = g_option_context_new("FILES... - average daily reflectivity files into a map");
	tool_options_add(ctx, entries);
	g_option_context_set_summary(ctx,
		"Averages TOMS/OMI Level-3 daily reflectivity files (or the converted text layout\n"
		"of data/albedo, docs/albedo-format.md) cell by cell over their valid values (999 =\n"
		"missing), records per cell the count and the sample standard deviation, fills the\n"
		"cells never observed (" FILL_METHOD ")\n"
		"and writes an albedo map (.ualb) that umbra env albedo and umbra sim read.");
	g_option_context_set_description(ctx,
		"All files are read and checked before anything is written; a file of another grid\n"
		"is an error.  Outputs are written atomically, their folder created if missing.\n"
		"Units: reflectivity as a fraction (the files' percent / 100); angles deg.\n"
		"Exit status: 0 written, 2 bad input or usage (nothing written).\n"
		"Example: umbra albedo average day1.txt day2.txt day3.txt -o out/jan.ualb --frames out/jan-frames");
	GError *gerr = NULL;
	struct umb_err err = { 0 };
	struct umb_albedo_daily **days = NULL;
	struct umb_albedo_average *avg = NULL;
	struct umb_albedo_grid *g = NULL;
	int rc = TOOL_EXIT_USAGE, nf = 0;
	if (!g_option_context_parse(ctx, &argc, &argv, &gerr)) {
		tool_fail(CMD, "%s", gerr->message);
		g_error_free(gerr);
		goto out;
	}
	if (argc < 2) {
		tool_fail(CMD, "expected at least one daily FILE (see --help)");
		goto out;
	}
	if (!out) {
		tool_fail(CMD, "-o MAP: the map to write is required");
		goto out;
	}
	nf = argc - 1;
	days = g_new0(struct umb_albedo_daily *, nf);
	quiet = quiet || !isatty(2);
	if (umb_albedo_average_new(&avg, &err))
		goto fail_err;
	for (int i = 0; i < nf; i++) {
		if (umb_albedo_daily_read(argv[i + 1], &days[i], &err))
			goto fail_err;
		if (i > 0 && (days[i]->n_lat != days[0]->n_lat || days[i]->n_lon != days[0]->n_lon)) {
			tool_fail(CMD, "%s: grid of %zu latitudes x %zu longitudes differs from %s (%zu x "
				  "%zu): a set to average must share one grid; nothing written",
				  argv[i + 1], days[i]->n_lat, days[i]->n_lon, argv[1], days[0]->n_lat,
				  days[0]->n_lon);
			goto out;
		}
	}
	struct albedo_frames fr = { 0 };
	if (frames && albedo_frames_begin(CMD, frames, days[0]->n_lat, days[0]->n_lon, &fr))
		goto out;
	for (int i = 0; i < nf; i++) {
		if (umb_albedo_average_add(avg, days[i], argv[i + 1], &err)) {
			albedo_frames_end(&fr, 0);
			goto fail_err;
		}
		if (frames && albedo_frames_add(CMD, &fr, avg, days[i]->date[0] ? days[i]->date : argv[i + 1],
						i + 1, nf)) {
			albedo_frames_end(&fr, 0);
			goto out;
		}
		if (!quiet && frames)
			fprintf(stderr, "\rumbra %s: frame %d of %d", CMD, i + 1, nf);
	}
	if (!quiet && frames)
		fprintf(stderr, "\n");
	if (umb_albedo_average_finish(avg, &g, &err)) {
		albedo_frames_end(&fr, 0);
		goto fail_err;
	}
	char key[64], hex[65], num[32];
	for (int i = 0; i < nf; i++) {
		uint8_t dig[32];
		const char *base = strrchr(argv[i + 1], '/');
		if (umb_sha256_file(argv[i + 1], dig, &err))
			goto fail_err;
		umb_sha256_hex(dig, hex);
		snprintf(key, sizeof key, "source.%04d.file", i + 1);
		if (umb_albedo_grid_set_prov(g, key, base ? base + 1 : argv[i + 1], &err))
			goto fail_err;
		snprintf(key, sizeof key, "source.%04d.sha256", i + 1);
		if (umb_albedo_grid_set_prov(g, key, hex, &err))
			goto fail_err;
		snprintf(key, sizeof key, "source.%04d.date", i + 1);
		if (days[i]->date[0] && umb_albedo_grid_set_prov(g, key, days[i]->date, &err))
			goto fail_err;
	}
	snprintf(num, sizeof num, "%d", nf);
	if (umb_albedo_grid_set_prov(g, "files", num, &err) ||
	    umb_albedo_grid_set_prov(g, "method", "per-cell mean of the valid values (999 = missing), "
				     "sample standard deviation (n - 1); gaps: " FILL_METHOD, &err) ||
	    umb_albedo_grid_set_prov(g, "producer", "umbra albedo average " UMBRA_VERSION, &err) ||
	    umb_albedo_grid_set_prov(g, "quantity", "reflectivity fraction (TOMS/OMI L3 percent / 100)",
				     &err))
		goto fail_err;
	if (tool_make_parent(out, &err) || umb_albedo_grid_write(g, out, &err)) {
		albedo_frames_end(&fr, 0);
		goto fail_err;
	}
	if (albedo_frames_end(&fr, 1))
		goto out;
	struct grid_stats s;
	grid_stats(g, &s);
	if (json) {
		struct json j;
		json_init(&j, stdout, 1);
		json_begin_object(&j);
		json_kv_string(&j, "map", out);
		json_kv_int(&j, "files", nf);
		json_stats(&j, g, &s);
		if (frames) {
			json_kv_string(&j, "frames_dir", frames);
			json_kv_int(&j, "frames", fr.n_written);
			json_kv_bool(&j, "animation", fr.anim_written);
		}
		json_end_object(&j);
		json_finish(&j);
	} else {
		printf("%s: average of %d files\n", out, nf);
		text_stats(g, &s);
		if (frames)
			printf("frames: %d PNG in %s%s\n", fr.n_written, frames,
			       fr.anim_written ? ", animation averaging.webp" : "");
	}
	rc = TOOL_EXIT_OK;
	goto out;
fail_err:
	rc = tool_fail(CMD, "%s; nothing written", err.msg);
out:
	for (int i = 0; days && i < nf; i++)
		umb_albedo_daily_free(days[i]);
	g_free(days);
	umb_albedo_average_free(avg);
	umb_albedo_grid_free(g);
	g_option_context_free(ctx);
	g_free(out);
	g_free(frames);
	g_free(anim);
	return rc;
}

/* ---- convert ---------------------------------------------------------- */

static int albedo_convert(int argc, char **argv)
{
	const char *CMD = "albedo convert";
	gchar *out = NULL, *std = NULL;
	GOptionEntry entries[] = {
		{ "output", 'o', 0, G_OPTION_ARG_FILENAME, &out, "Albedo map to write (.ualb)", "MAP" },
		{ "std", 0, 0, G_OPTION_ARG_FILENAME, &std,
		  "Standard deviation grid of the same size (TOMS yearly std CSV)", "CSV" },
		{ NULL },
	};
	GOptionContext *ctx = g_option_context_new("GRID.csv - convert a CERES or TOMS yearly CSV grid to a map");
	tool_options_add(ctx, entries);
	g_option_context_set_description(ctx,
		"The CSV: rows = latitude bands from the South Pole, columns = longitude bands from\n"
		"-180 deg, fractions in [0, 1.5] (data/albedo/PROVENANCE.md).  Counts are unknown (0),\n"
		"every cell is flagged observed; the provenance names the files and their SHA-256.\n"
		"Units: reflectivity fraction.\n"
		"Exit status: 0 written, 2 bad input or usage (nothing written).\n"
		"Example: umbra albedo convert data/albedo/Earth_ALB_2018_CERES_All_5x5.csv -o out/ceres.ualb");
	GError *gerr = NULL;
	struct umb_err err = { 0 };
	struct umb_albedo_grid *g = NULL;
	int rc = TOOL_EXIT_USAGE;
	if (!g_option_context_parse(ctx, &argc, &argv, &gerr)) {
		tool_fail(CMD, "%s", gerr->message);
		g_error_free(gerr);
		goto out;
	}
	if (argc != 2 || !out) {
		tool_fail(CMD, "expected one GRID.csv and -o MAP (see --help)");
		goto out;
	}
	if (umb_albedo_grid_from_csv(argv[1], std, &g, &err) ||
	    umb_albedo_grid_set_prov(g, "producer", "umbra albedo convert " UMBRA_VERSION, &err) ||
	    tool_make_parent(out, &err) || umb_albedo_grid_write(g, out, &err)) {
		tool_fail(CMD, "%s; nothing written", err.msg);
		goto out;
	}
	printf("%s: %zu x %zu cells from %s\n", out, g->n_lat, g->n_lon, argv[1]);
	rc = TOOL_EXIT_OK;
out:
	umb_albedo_grid_free(g);
	g_option_context_free(ctx);
	g_free(out);
	g_free(std);
	return rc;
}

/* ---- info ------------------------------------------------------------- */

static int albedo_info(int argc, char **argv)
{
	const char *CMD = "albedo info";
	gboolean json = FALSE;
	GOptionEntry entries[] = {
		{ "json", 0, 0, G_OPTION_ARG_NONE, &json, "JSON output", NULL },
		{ NULL },
	};
	GOptionContext *ctx = g_option_context_new("MAP - grid, statistics and provenance of an albedo map");
	tool_options_add(ctx, entries);
	g_option_context_set_description(ctx,
		"MAP: an albedo map (.ualb, docs/albedo-format.md) or a CSV grid.\n"
		"Units: reflectivity fraction; grid steps deg.\n"
		"Exit status: 0 ok, 2 bad input (damaged file, CRC mismatch) or usage.\n"
		"Example: umbra albedo info out/jan.ualb --json");
	GError *gerr = NULL;
	struct umb_albedo_grid *g = NULL;
	int rc = TOOL_EXIT_USAGE;
	if (!g_option_context_parse(ctx, &argc, &argv, &gerr)) {
		tool_fail(CMD, "%s", gerr->message);
		g_error_free(gerr);
		goto out;
	}
	if (argc != 2) {
		tool_fail(CMD, "expected one MAP (see --help)");
		goto out;
	}
	if (albedo_tool_load(CMD, argv[1], &g))
		goto out;
	struct grid_stats s;
	grid_stats(g, &s);
	if (json) {
		struct json j;
		json_init(&j, stdout, 1);
		json_begin_object(&j);
		json_kv_string(&j, "map", argv[1]);
		json_stats(&j, g, &s);
		json_key(&j, "provenance");
		json_begin_object(&j);
		for (size_t i = 0; i < g->n_prov; i++)
			json_kv_string(&j, g->prov[i].key, g->prov[i].value);
		json_end_object(&j);
		json_end_object(&j);
		json_finish(&j);
	} else {
		printf("%s\n", argv[1]);
		text_stats(g, &s);
		for (size_t i = 0; i < g->n_prov; i++)
			printf("  %s = %s\n", g->prov[i].key, g->prov[i].value);
	}
	rc = TOOL_EXIT_OK;
out:
	umb_albedo_grid_free(g);
	g_option_context_free(ctx);
	return rc;
}

/* ---- export ----------------------------------------------------------- */

static int albedo_export(int argc, char **argv)
{
	const char *CMD = "albedo export";
	gchar *csv = NULL, *h5 = NULL, *what = NULL;
	GOptionEntry entries[] = {
		{ "csv", 0, 0, G_OPTION_ARG_FILENAME, &csv,
		  "CSV grid (the layout of data/albedo: rows from the South Pole, no header)", "OUT" },
		{ "hdf5", 0, 0, G_OPTION_ARG_FILENAME, &h5,
		  "HDF5 file with datasets mean, std, count, flag and the provenance as attributes", "OUT" },
		{ "field", 0, 0, G_OPTION_ARG_STRING, &what,
		  "For --csv: mean (default), std, count or flag", "NAME" },
		{ NULL },
	};
	GOptionContext *ctx = g_option_context_new("MAP - write an albedo map as CSV or HDF5");
	tool_options_add(ctx, entries);
	g_option_context_set_description(ctx,
		"Outputs are written atomically, their folder created if missing.\n"
		"Units: reflectivity fraction (mean, std), counts, flags 0 observed, 1 filled\n"
		"zonally, 2 filled from the nearest row.\n"
		"Exit status: 0 written, 2 bad input or usage (nothing written).\n"
		"Example: umbra albedo export out/jan.ualb --csv out/jan-mean.csv");
	GError *gerr = NULL;
	struct umb_err err = { 0 };
	struct umb_albedo_grid *g = NULL;
	struct umb_atomic_file af = { 0 };
	int rc = TOOL_EXIT_USAGE, field = 0;
	if (!g_option_context_parse(ctx, &argc, &argv, &gerr)) {
		tool_fail(CMD, "%s", gerr->message);
		g_error_free(gerr);
		goto out;
	}
	if (argc != 2 || !!csv + !!h5 != 1) {
		tool_fail(CMD, "expected one MAP and exactly one of --csv OUT, --hdf5 OUT (see --help)");
		goto out;
	}
	static const char *const fields[] = { "mean", "std", "count", "flag" };
	if (what) {
		for (field = 0; field < 4 && strcmp(what, fields[field]); field++)
			;
		if (field == 4) {
			tool_fail(CMD, "--field %s: not one of mean, std, count, flag", what);
			goto out;
		}
	}
	if (albedo_tool_load(CMD, argv[1], &g))
		goto out;
	if (h5) {
		enum umb_status (*fn)(const struct umb_albedo_grid *, const char *, struct umb_err *);
		*(void **)&fn = tool_module_symbol("umbra-hdf5", "albedo_export_hdf5", &err);
		if (!fn || tool_make_parent(h5, &err) || fn(g, h5, &err)) {
			tool_fail(CMD, "%s; nothing written", err.msg);
			goto out;
		}
		rc = TOOL_EXIT_OK;
		goto out;
	}
	if (tool_make_parent(csv, &err) || umb_atomic_open(&af, csv, &err)) {
		tool_fail(CMD, "%s; nothing written", err.msg);
		goto out;
	}
	for (size_t i = 0; i < g->n_lat; i++)
		for (size_t j = 0; j < g->n_lon; j++) {
			size_t k = i * g->n_lon + j;
			char b[UMB_FMT_G17_LEN];
			if (field == 0 || field == 1)
				fputs(umb_fmt_g17(b, field ? g->std[k] : g->mean[k]), af.f);
			else
				fprintf(af.f, "%u", field == 2 ? g->count[k] : (unsigned)g->flag[k]);
			fputc(j + 1 < g->n_lon ? ',' : '\n', af.f);
		}
	if (umb_atomic_commit(&af, &err)) {
		tool_fail(CMD, "%s; nothing written", err.msg);
		goto out;
	}
	rc = TOOL_EXIT_OK;
out:
	umb_atomic_discard(&af);
	umb_albedo_grid_free(g);
	g_option_context_free(ctx);
	g_free(csv);
	g_free(h5);
	g_free(what);
	return rc;
}

/* ---- dispatch ---------------------------------------------------------- */

static const struct tool_sub subs[] = {
	{ "average", "average daily TOMS/OMI reflectivity files into a map, with gap filling and frames", albedo_average },
	{ "convert", "convert a CERES or TOMS yearly CSV grid into a map", albedo_convert },
	{ "info", "grid, statistics and provenance of a map or grid", albedo_info },
	{ "render", "draw a map as a world map with colour bar and graticule (PNG, SVG, PDF)", albedo_render },
	{ "export", "write a map as CSV or HDF5", albedo_export },
	{ NULL, NULL, NULL },
};

static void usage(FILE *f)
{
	fprintf(f, "Usage: umbra albedo SUBCOMMAND [OPTIONS...]\n\n"
		   "Albedo data preparation: maps of the Earth's reflectivity from TOMS/OMI daily\n"
		   "files or CERES/TOMS grids, for umbra env albedo and umbra sim.\n\n"
		   "Subcommands:\n");
	tool_subs_print(f, subs);
	fprintf(f, "\nRun 'umbra albedo SUBCOMMAND --help' for the options of a subcommand.\n"
		   "Formats: docs/albedo-format.md.\n"
		   "Units: reflectivity as a fraction; angles deg.\n"
		   "Exit status: 0 ok, 2 bad input or usage.\n"
		   "Example: umbra albedo info data/albedo/Earth_ALB_2018_CERES_All_5x5.csv\n");
}

int cmd_albedo(int argc, char **argv)
{
	return tool_subs_dispatch("umbra albedo", subs, usage, argc, argv);
}
