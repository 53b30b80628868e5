/* umbra plot: shared drawing helpers (cairo) for the plot kinds.
 *
 * `umbra plot INPUT ...` (src/cmd_plot.c) picks the plot kind from INPUT:
 * a table file (src/plot_table.c) or, later, other inputs such as the
 * simulator's CSV time series (add src/plot_series.c and one line in the
 * kinds[] list of cmd_plot.c).  The helpers here draw the frame, ticks,
 * labels, colour bar and write the PNG atomically; images are
 * deterministic (no time stamps, fixed sizes and fonts).
 */
#ifndef UMBRA_TOOL_PLOT_H
#define UMBRA_TOOL_PLOT_H

#include "umbra-config.h"
#include "umbra/status.h"

/* Plot kinds: detect returns non-zero when it handles the input file;
 * run gets the full argv of `umbra plot` (argv[0] = "plot"). */
int plot_table_detect(const char *path);
int plot_table(int argc, char **argv);
int plot_series_detect(const char *path);
int plot_series(int argc, char **argv);

#if UMBRA_HAVE_CAIRO
#include <cairo.h>

/* Rectangle of the data area in pixels and the data range it shows. */
struct plot_frame {
	double x0, y0, w, h;        /* pixels, y0 at the top */
	double xmin, xmax, ymin, ymax;
};

/* Data coordinates to pixels. */
double plot_px(const struct plot_frame *f, double x);
double plot_py(const struct plot_frame *f, double y);

/* Colour of t in [0, 1]: sequential (dark blue .. yellow) or diverging
 * (blue .. white .. red, white at 0.5). */
void plot_colormap(double t, int diverging, double rgb[3]);

/* "Nice" tick values (1-2-5 steps) covering [lo, hi]; returns the count
 * (at most cap). */
int plot_nice_ticks(double lo, double hi, int target, double *ticks, int cap);

/* Frame, ticks with labels, axis labels. */
void plot_axes(cairo_t *cr, const struct plot_frame *f, const char *xlabel, const char *ylabel,
	       const double *xt, int nxt, const double *yt, int nyt);

/* Vertical colour bar at (x, y, w, h) for [vmin, vmax], labelled. */
void plot_colorbar(cairo_t *cr, double x, double y, double w, double h, double vmin, double vmax,
		   int diverging, const char *label);

/* Text centred at (cx, y baseline), at size px. */
void plot_text_centered(cairo_t *cr, double cx, double y, double size, const char *text);

/* Write the surface as PNG to path atomically.  Returns 0 or fills err. */
int plot_save_png(cairo_surface_t *s, const char *path, struct umb_err *err);
#endif

#endif
