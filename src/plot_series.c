/* umbra plot OUT.csv --x time --y rate_b[,CHANNEL...] -o OUT.png|.svg|.pdf: time
 * series of the simulator's CSV output, one panel per unit (lines with grid,
 * axes, units and a legend; the panels share the x axis). */
#include "plot.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <glib.h>

#include "csv_read.h"
#include "tool.h"

#define CMD "plot"
#define W 960
#define MAX_Y 32 /* columns on the y axis */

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

#define PANEL_H 220 /* data height of one panel (px) */
#define PANEL_GAP 46

/* Columns on the y axis, grouped by unit: one panel per group, in the
 * order the units first appear. */
struct panels {
	int n;
	const char *unit[MAX_Y];
	int ncol[MAX_Y], col[MAX_Y][MAX_Y];
};

static void group_by_unit(const struct csv *c, const int *ycols, int ny, struct panels *p)
{
	p->n = 0;
	for (int k = 0; k < ny; k++) {
		const char *u = csv_column_unit(c->cols[ycols[k]]);
		int g = 0;
		while (g < p->n && strcmp(p->unit[g], u))
			g++;
		if (g == p->n) {
			p->unit[g] = u;
			p->ncol[g] = 0;
			p->n++;
		}
		p->col[g][p->ncol[g]++] = ycols[k];
	}
}

/* Data range of the columns cols over all rows, padded by 5 %. */
static void y_range(const struct csv *c, const int *cols, int n, double *lo, double *hi)
{
	const double *v = (const double *)(void *)c->v->data;
	*lo = INFINITY;
	*hi = -INFINITY;
	for (size_t r = 0; r < c->rows; r++)
		for (int k = 0; k < n; k++) {
			double y = v[r * c->ncols + cols[k]];
			if (isfinite(y)) {
				*lo = fmin(*lo, y);
				*hi = fmax(*hi, y);
			}
		}
	if (!(*hi >= *lo)) {
		*lo = -1;
		*hi = 1;
	} else if (!(*hi > *lo)) {
		double m = fabs(*lo) > 0 ? 0.1 * fabs(*lo) : 1;
		*lo -= m;
		*hi += m;
	} else {
		double m = 0.05 * (*hi - *lo);
		*lo -= m;
		*hi += m;
	}
}

static void set_rgb(cairo_t *cr, int k)
{
	cairo_set_source_rgb(cr, palette[k % 8][0], palette[k % 8][1], palette[k % 8][2]);
}

/* One panel: grid, zero line, the columns' lines, frame, ticks, labels and legend. */
static void draw_panel(cairo_t *cr, const struct csv *c, int xcol, const struct plot_frame *proto,
		       double y0, const int *cols, int n, int colour0, const char *ylabel,
		       const char *xlabel)
{
	const double *v = (const double *)(void *)c->v->data;
	struct plot_frame fr = *proto;
	double xt[16], yt[16];
	fr.y0 = y0;
	y_range(c, cols, n, &fr.ymin, &fr.ymax);
	int nxt = plot_nice_ticks(fr.xmin, fr.xmax, 8, xt, 16), nyt = plot_nice_ticks(fr.ymin, fr.ymax, 5, yt, 16);
	plot_grid(cr, &fr, xt, nxt, yt, nyt);
	if (fr.ymin < 0 && fr.ymax > 0) {
		cairo_set_source_rgb(cr, 0.55, 0.55, 0.55);
		cairo_set_line_width(cr, 1);
		cairo_move_to(cr, fr.x0, floor(plot_py(&fr, 0)) + 0.5);
		cairo_line_to(cr, fr.x0 + fr.w, floor(plot_py(&fr, 0)) + 0.5);
		cairo_stroke(cr);
	}
	cairo_save(cr);
	cairo_rectangle(cr, fr.x0, fr.y0, fr.w, fr.h);
	cairo_clip(cr);
	cairo_set_line_width(cr, 1.6);
	cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
	for (int k = 0; k < n; k++) {
		set_rgb(cr, colour0 + k);
		int pen = 0;
		for (size_t r = 0; r < c->rows; r++) {
			double x = v[r * c->ncols + xcol], y = v[r * c->ncols + cols[k]];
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
	/* the x tick labels and the x label on the bottom panel only */
	plot_axes(cr, &fr, xlabel ? xlabel : "", ylabel, xt, xlabel ? nxt : 0, yt, nyt);
	for (int k = 0; k < n; k++) {
		double ly = fr.y0 + 14 + 20 * k, lx = fr.x0 + fr.w + 20;
		set_rgb(cr, colour0 + k);
		cairo_set_line_width(cr, 3);
		cairo_move_to(cr, lx, ly);
		cairo_line_to(cr, lx + 24, ly);
		cairo_stroke(cr);
		cairo_set_source_rgb(cr, 0, 0, 0);
		cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
		cairo_set_font_size(cr, 12);
		cairo_move_to(cr, lx + 30, ly + 4);
		cairo_show_text(cr, c->cols[cols[k]]);
	}
}

static int draw(const struct csv *c, int xcol, const int *ycols, int ny, const char *title,
		const char *out)
{
	const double *v = (const double *)(void *)c->v->data;
	struct panels p;
	struct umb_err err = { 0 };
	struct plot_out po;
	char xlabel[96];
	group_by_unit(c, ycols, ny, &p);
	/* the panels share the x range; the picture grows with their number */
	struct plot_frame fr = { 110, 50, W - 110 - 190, PANEL_H, INFINITY, -INFINITY, 0, 0 };
	for (size_t r = 0; r < c->rows; r++) {
		fr.xmin = fmin(fr.xmin, v[r * c->ncols + xcol]);
		fr.xmax = fmax(fr.xmax, v[r * c->ncols + xcol]);
	}
	if (!(fr.xmax > fr.xmin))
		fr.xmax = fr.xmin + 1;
	const int h = 50 + p.n * PANEL_H + (p.n - 1) * PANEL_GAP + 70;
	if (plot_out_open(&po, out, W, h, &err))
		return tool_fail_err(CMD, &err);
	cairo_t *cr = cairo_create(po.s);
	cairo_set_source_rgb(cr, 1, 1, 1);
	cairo_paint(cr);
	const char *xu = csv_column_unit(c->cols[xcol]);
	snprintf(xlabel, sizeof xlabel, "%s%s%s%s", c->cols[xcol], *xu ? " [" : "", xu, *xu ? "]" : "");
	for (int g = 0, colour = 0; g < p.n; g++) {
		/* y label: the unit of the panel ("1" for dimensionless columns) */
		char ylabel[64];
		snprintf(ylabel, sizeof ylabel, "[%s]", *p.unit[g] ? p.unit[g] : "1");
		draw_panel(cr, c, xcol, &fr, 50 + g * (PANEL_H + PANEL_GAP), p.col[g], p.ncol[g], colour,
			   ylabel, g == p.n - 1 ? xlabel : NULL);
		colour += p.ncol[g];
	}
	cairo_set_source_rgb(cr, 0, 0, 0);
	plot_text_centered(cr, fr.x0 + fr.w / 2, 30, 16, title);
	cairo_destroy(cr);
	if (plot_out_close(&po, 1, &err))
		return tool_fail_err(CMD, &err);
	return TOOL_EXIT_OK;
}
#endif

int plot_series(int argc, char **argv)
{
	char *out = NULL, *x = NULL, *y = NULL, *title = NULL;
	GOptionEntry entries[] = {
		{ "output", 'o', 0, G_OPTION_ARG_FILENAME, &out, "Picture to write; the extension chooses PNG, SVG or PDF", "OUT.png|.svg|.pdf" },
		{ "x", 0, 0, G_OPTION_ARG_STRING, &x, "Channel on the x axis (default time)", "CHANNEL" },
		{ "y", 0, 0, G_OPTION_ARG_STRING, &y, "Channel(s) on the y axis, comma-separated (e.g. rate_b or t_srp_b,t_gg_b)", "CHANNELS" },
		{ "title", 0, 0, G_OPTION_ARG_STRING, &title, "Title (default: the file name)", "TEXT" },
		{ NULL },
	};
	GOptionContext *ctx = g_option_context_new("OUT.csv --y CHANNELS -o OUT.png - time series of umbra sim output");
	GError *ge = NULL;
	struct csv c = { 0 };
	int rc = TOOL_EXIT_USAGE, xcol = -1, ycols[MAX_Y], ny = 0;
	char **ys = NULL;

	tool_options_add(ctx, entries);
	g_option_context_set_description(ctx, "A channel names every column it starts (rate_b: rate_b_x/y/z), or one column.\n"
					      "Columns with different units go to separate panels (one per unit, sharing the\n"
					      "x axis); the unit comes from the column suffix (_rad_s: rad/s).  960 px wide,\n"
					      "266 px per panel (points for PDF).  Units: from the column suffixes (_s, _rad_s,\n"
					      "_Nm, ...), shown on the axes.\n"
					      "Exit status: 0 written, 2 bad input or usage (unknown extension or column):\n"
					      "nothing written.\n"
					      "Example: umbra plot out/sim.csv --x time --y rate_b,t_srp_b -o rate.svg");
	if (!g_option_context_parse(ctx, &argc, &argv, &ge)) {
		tool_fail(CMD, "%s", ge->message);
		g_error_free(ge);
		goto out;
	}
	if (argc != 2 || !out || !y) {
		tool_fail(CMD, "expected INPUT.csv, --y CHANNELS and -o OUT.png (see --help)");
		goto out;
	}
	struct umb_err ferr = { 0 };
	enum plot_format fmt;
	if (plot_format_of(out, &fmt, &ferr)) {
		rc = tool_fail_err(CMD, &ferr);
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
		for (int k = 0; k < c.ncols && ny < MAX_Y; k++)
			if (matches(c.cols[k], name)) {
				ycols[ny++] = k;
				found = 1;
			}
		if (!found) {
			tool_fail(CMD, "%s: no column for --y %s", argv[1], name);
			goto out;
		}
	}
	{
		char *base = g_path_get_basename(argv[1]);
#if UMBRA_HAVE_CAIRO
		rc = draw(&c, xcol, ycols, ny, title ? title : base, out);
#else
		rc = tool_fail(CMD, "built without cairo: no plots");
#endif
		g_free(base);
	}
out:
	csv_free(&c);
	g_strfreev(ys);
	g_free(out);
	g_free(x);
	g_free(y);
	g_free(title);
	g_option_context_free(ctx);
#if UMBRA_HAVE_CAIRO
	plot_release_caches();
#endif
	return rc;
}
