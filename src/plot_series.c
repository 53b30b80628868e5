/* umbra plot OUT.csv --x time --y rate_b[,CHANNEL...] -o OUT.png: time series
 * of the simulator's CSV output (lines with axes, units and a legend). */
#include "plot.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <glib.h>

#include "csv_read.h"
#include "tool.h"

#define CMD "plot"
#define W 960
#define H 540

int plot_series_detect(const char *path)
{
	/* the simulator's CSV starts with "# umbra sim"; any CSV with a header works too */
	size_t n = strlen(path);
	char head[16] = "";
	FILE *f;
	if (n >= 4 && !g_ascii_strcasecmp(path + n - 4, ".csv"))
		return 1;
	if (!(f = fopen(path, "rb")))
		return 0;
	n = fread(head, 1, sizeof head - 1, f);
	fclose(f);
	head[n] = '\0';
	return !strncmp(head, "# umbra sim", 11);
}

/* Column matches a channel name: equal, or the name followed by '_'. */
static int matches(const char *col, const char *name)
{
	size_t k = strlen(name);
	return !strcmp(col, name) || (!strncmp(col, name, k) && col[k] == '_');
}

#if UMBRA_HAVE_CAIRO
static const double palette[8][3] = {
	{ 0.00, 0.45, 0.70 }, { 0.84, 0.37, 0.00 }, { 0.00, 0.62, 0.45 }, { 0.80, 0.47, 0.65 },
	{ 0.34, 0.71, 0.91 }, { 0.90, 0.62, 0.00 }, { 0.10, 0.10, 0.10 }, { 0.60, 0.60, 0.60 },
};

static int draw(const struct csv *c, int xcol, const int *ycols, int ny, const char *ylabel, const char *title,
		const char *out)
{
	const double *v = (const double *)(void *)c->v->data;
	struct plot_frame fr = { 90, 50, W - 90 - 190, H - 50 - 70, INFINITY, -INFINITY, INFINITY, -INFINITY };
	double xt[16], yt[16];
	struct umb_err err = { 0 };
	char xlabel[96];
	for (size_t r = 0; r < c->rows; r++) {
		double x = v[r * c->ncols + xcol];
		fr.xmin = fmin(fr.xmin, x);
		fr.xmax = fmax(fr.xmax, x);
		for (int k = 0; k < ny; k++) {
			double y = v[r * c->ncols + ycols[k]];
			if (isfinite(y)) {
				fr.ymin = fmin(fr.ymin, y);
				fr.ymax = fmax(fr.ymax, y);
			}
		}
	}
	if (!(fr.xmax > fr.xmin))
		fr.xmax = fr.xmin + 1;
	if (!(fr.ymax > fr.ymin)) {
		double m = fabs(fr.ymin) > 0 ? 0.1 * fabs(fr.ymin) : 1;
		fr.ymin -= m;
		fr.ymax += m;
	} else {
		double m = 0.05 * (fr.ymax - fr.ymin);
		fr.ymin -= m;
		fr.ymax += m;
	}
	int nxt = plot_nice_ticks(fr.xmin, fr.xmax, 8, xt, 16), nyt = plot_nice_ticks(fr.ymin, fr.ymax, 6, yt, 16);
	cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, W, H);
	cairo_t *cr = cairo_create(s);
	cairo_set_source_rgb(cr, 1, 1, 1);
	cairo_paint(cr);
	/* zero line */
	if (fr.ymin < 0 && fr.ymax > 0) {
		cairo_set_source_rgb(cr, 0.8, 0.8, 0.8);
		cairo_set_line_width(cr, 1);
		cairo_move_to(cr, fr.x0, plot_py(&fr, 0));
		cairo_line_to(cr, fr.x0 + fr.w, plot_py(&fr, 0));
		cairo_stroke(cr);
	}
	cairo_save(cr);
	cairo_rectangle(cr, fr.x0, fr.y0, fr.w, fr.h);
	cairo_clip(cr);
	cairo_set_line_width(cr, 1.6);
	cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
	for (int k = 0; k < ny; k++) {
		cairo_set_source_rgb(cr, palette[k % 8][0], palette[k % 8][1], palette[k % 8][2]);
		int pen = 0;
		for (size_t r = 0; r < c->rows; r++) {
			double x = v[r * c->ncols + xcol], y = v[r * c->ncols + ycols[k]];
			if (!isfinite(y)) {
				pen = 0;
				continue;
			}
			if (pen)
				cairo_line_to(cr, plot_px(&fr, x), plot_py(&fr, y));
			else
				cairo_move_to(cr, plot_px(&fr, x), plot_py(&fr, y));
			pen = 1;
		}
		cairo_stroke(cr);
	}
	cairo_restore(cr);
	snprintf(xlabel, sizeof xlabel, "%s%s%s%s", c->cols[xcol], *csv_column_unit(c->cols[xcol]) ? " [" : "",
		 csv_column_unit(c->cols[xcol]), *csv_column_unit(c->cols[xcol]) ? "]" : "");
	cairo_set_source_rgb(cr, 0, 0, 0);
	plot_axes(cr, &fr, xlabel, ylabel, xt, nxt, yt, nyt);
	plot_text_centered(cr, fr.x0 + fr.w / 2, 30, 16, title);
	/* legend */
	for (int k = 0; k < ny; k++) {
		double ly = fr.y0 + 14 + 22 * k, lx = fr.x0 + fr.w + 20;
		cairo_set_source_rgb(cr, palette[k % 8][0], palette[k % 8][1], palette[k % 8][2]);
		cairo_set_line_width(cr, 3);
		cairo_move_to(cr, lx, ly);
		cairo_line_to(cr, lx + 24, ly);
		cairo_stroke(cr);
		cairo_set_source_rgb(cr, 0, 0, 0);
		cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
		cairo_set_font_size(cr, 12);
		cairo_move_to(cr, lx + 30, ly + 4);
		cairo_show_text(cr, c->cols[ycols[k]]);
	}
	cairo_destroy(cr);
	int rc = plot_save_png(s, out, &err);
	cairo_surface_destroy(s);
	if (rc)
		return tool_fail_err(CMD, &err);
	return TOOL_EXIT_OK;
}
#endif

int plot_series(int argc, char **argv)
{
	char *out = NULL, *x = NULL, *y = NULL, *title = NULL;
	GOptionEntry entries[] = {
		{ "output", 'o', 0, G_OPTION_ARG_FILENAME, &out, "PNG file to write", "OUT.png" },
		{ "x", 0, 0, G_OPTION_ARG_STRING, &x, "Channel on the x axis (default time)", "CHANNEL" },
		{ "y", 0, 0, G_OPTION_ARG_STRING, &y, "Channel(s) on the y axis, comma-separated (e.g. rate_b or t_srp_b,t_gg_b)", "CHANNELS" },
		{ "title", 0, 0, G_OPTION_ARG_STRING, &title, "Title (default: the file name)", "TEXT" },
		{ NULL },
	};
	GOptionContext *ctx = g_option_context_new("OUT.csv --y CHANNELS -o OUT.png - time series of umbra sim output");
	GError *ge = NULL;
	struct csv c = { 0 };
	int rc = TOOL_EXIT_USAGE, xcol = -1, ycols[32], ny = 0;
	char **ys = NULL;
	GString *ylabel = g_string_new("");

	g_option_context_add_main_entries(ctx, entries, NULL);
	g_option_context_set_description(ctx, "A channel names every column it starts (rate_b: rate_b_x/y/z), or one column.\n"
					      "Example: umbra plot out/sim.csv --x time --y rate_b -o rate.png");
	if (!g_option_context_parse(ctx, &argc, &argv, &ge)) {
		tool_fail(CMD, "%s", ge->message);
		g_error_free(ge);
		goto out;
	}
	if (argc != 2 || !out || !y) {
		tool_fail(CMD, "expected INPUT.csv, --y CHANNELS and -o OUT.png (see --help)");
		goto out;
	}
	if (csv_read(argv[1], &c, CMD))
		goto out;
	for (int k = 0; k < c.ncols && xcol < 0; k++)
		if (matches(c.cols[k], x ? x : "time"))
			xcol = k;
	if (xcol < 0) {
		tool_fail(CMD, "%s: no column for --x %s", argv[1], x ? x : "time");
		goto out;
	}
	ys = g_strsplit(y, ",", -1);
	for (int i = 0; ys[i]; i++) {
		int found = 0;
		const char *name = g_strstrip(ys[i]);
		for (int k = 0; k < c.ncols && ny < 32; k++)
			if (matches(c.cols[k], name)) {
				const char *u = csv_column_unit(c.cols[k]);
				ycols[ny++] = k;
				found = 1;
				if (*u && !strstr(ylabel->str, u))
					g_string_append_printf(ylabel, "%s%s", ylabel->len ? ", " : "", u);
			}
		if (!found) {
			tool_fail(CMD, "%s: no column for --y %s", argv[1], name);
			goto out;
		}
	}
	{
		char *yl = g_strdup_printf("%s%s%s%s", y, ylabel->len ? " [" : "", ylabel->str, ylabel->len ? "]" : "");
		char *base = g_path_get_basename(argv[1]);
#if UMBRA_HAVE_CAIRO
		rc = draw(&c, xcol, ycols, ny, yl, title ? title : base, out);
#else
		rc = tool_fail(CMD, "built without cairo: no plots");
#endif
		g_free(yl);
		g_free(base);
	}
out:
	csv_free(&c);
	g_strfreev(ys);
	g_string_free(ylabel, TRUE);
	g_free(out);
	g_free(x);
	g_free(y);
	g_free(title);
	g_option_context_free(ctx);
	return rc;
}
