/* Umbra Studio: force-distribution plots of a table (HPS Figure 5), cairo.
 *
 * A colour map of one channel over azimuth x elevation of the direction
 * towards the source (body frame, degrees), or a line plot of the channel
 * along azimuth at a fixed elevation (or along elevation at a fixed
 * azimuth), with axes, units and a colour bar.  The same function draws on
 * the screen and into PNG/SVG files.
 */
#ifndef STUDIO_PLOT_H
#define STUDIO_PLOT_H

#include <cairo.h>

#include "umbra/status.h"
#include "umbra/table.h"

enum studio_plot_kind {
	STUDIO_PLOT_MAP = 0,   /* colour map over (az, el) */
	STUDIO_PLOT_ALONG_AZ,  /* channel vs azimuth at elevation cut_deg */
	STUDIO_PLOT_ALONG_EL,  /* channel vs elevation at azimuth cut_deg */
};

struct studio_plot {
	const struct umb_table *table;  /* whole, prepared */
	int channel;
	enum studio_plot_kind kind;
	double cut_deg;
	const char *title;              /* e.g. the table file name, or NULL */
	int cursor;                     /* non-zero: draw a cross-hair at cursor_az/el */
	double cursor_az_deg, cursor_el_deg;
};

/* Draw into a width x height (user units) area of cr. */
void studio_plot_draw(const struct studio_plot *p, cairo_t *cr, double width, double height);

/* Map a point of the plot area (same width x height) to the data under it:
 * for the map, *az_deg, *el_deg and the interpolated *value; for the line
 * plots the abscissa angle (the cut angle fills the other) and the value.
 * Returns 0 if the point is outside the data frame. */
int studio_plot_probe(const struct studio_plot *p, double width, double height, double x,
		      double y, double *az_deg, double *el_deg, double *value);

/* The data frame of a width x height plot: out = x0, y0, w, h (user units)
 * and the axis ranges xa, xb, ya, yb (deg for angles); zeros without a table. */
void studio_plot_frame(const struct studio_plot *p, double width, double height, double out[8]);

/* A 1-2-5 tick step giving about n ticks over range. */
double studio_plot_nice_step(double range, int n);

/* The plot title's type size (px): 14, or 12 (never smaller) when it does not
 * fit the frame on one line; and the longest title (bytes, with the NUL). */
#define STUDIO_PLOT_TITLE_PX 14.0
#define STUDIO_PLOT_TITLE_MIN_PX 12.0
#define STUDIO_PLOT_TITLE_MAX 320

/* The title as drawn over a frame w px wide with cr's font face: one line of
 * STUDIO_PLOT_TITLE_PX type when it fits, else lines of STUDIO_PLOT_TITLE_MIN_PX
 * type: one, or two split after the " — " between the quantity and the table
 * (else after the last blank that lets the first line fit), the second cut
 * with an ellipsis when it does not fit (a narrow window, a long file name).
 * Fills lines (lines[1] empty for one line) and *size_px; returns the number
 * of lines; leaves cr's font size at *size_px. */
int studio_plot_title_lines(cairo_t *cr, const char *title, double w, char lines[2][STUDIO_PLOT_TITLE_MAX],
			    double *size_px);

/* Size of export-plot's image (px, or pt for SVG). */
#define STUDIO_PLOT_EXPORT_W 900
#define STUDIO_PLOT_EXPORT_H 560

/* Write the plot to a PNG or SVG file (by extension), width x height px/pt. */
enum umb_status studio_plot_export(const struct studio_plot *p, const char *path, int width,
				   int height, struct umb_err *err);

#endif
