/* Umbra Studio: force-distribution plots (see studio-plot.h). */
#include "studio-plot.h"
#include "studio-num.h"

#include <cairo-svg.h>
#include "umbra/atomic_file.h"
#include <glib.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#define DEG (180.0 / G_PI)

struct frame {
	double x0, y0, w, h;   /* data frame in user units */
	double bar_x;          /* colour bar left edge (map) */
	double lo, hi;         /* value range */
	double xa, xb, ya, yb; /* axis ranges (deg for angles) */
	double wrap_deg;       /* map over the whole circle of azimuth: the width of the
				* strip at the right end that belongs to the first node
				* (across the seam), else 0 */
};

/* Sequential map (perceptually ordered, dark blue -> green -> yellow), t in [0,1]. */
static void seq_color(double t, double rgb[3])
{
	static const double c[5][3] = {
		{ 0.267, 0.005, 0.329 }, { 0.231, 0.322, 0.545 }, { 0.129, 0.569, 0.549 },
		{ 0.369, 0.788, 0.384 }, { 0.993, 0.906, 0.144 },
	};
	t = t < 0 ? 0 : t > 1 ? 1 : t;
	double s = t * 4;
	int i = (int)s;
	if (i > 3)
		i = 3;
	double f = s - i;
	for (int k = 0; k < 3; k++)
		rgb[k] = c[i][k] + f * (c[i + 1][k] - c[i][k]);
}

/* Diverging map: blue (-1) .. white (0) .. red (+1), t in [0,1]. */
static void div_color(double t, double rgb[3])
{
	static const double lo[3] = { 0.129, 0.400, 0.675 }, mid[3] = { 0.969, 0.969, 0.969 },
			    hi[3] = { 0.698, 0.094, 0.169 };
	t = t < 0 ? 0 : t > 1 ? 1 : t;
	for (int k = 0; k < 3; k++)
		rgb[k] = t < 0.5 ? lo[k] + 2 * t * (mid[k] - lo[k]) : mid[k] + (2 * t - 1) * (hi[k] - mid[k]);
}

static size_t nearest(const double *ax, size_t n, double v_rad);

/* Range of the values shown: the whole table for the map, the cut for a line. */
static void value_range(const struct studio_plot *p, double *lo, double *hi, int *diverging)
{
	const struct umb_table *t = p->table;
	double a = INFINITY, b = -INFINITY;
	size_t n = umb_table_n_dirs(t);
	size_t fixed_el = nearest(t->el, t->n_el, p->cut_deg * G_PI / 180);
	size_t fixed_az = nearest(t->az, t->n_az, p->cut_deg * G_PI / 180);
	for (size_t d = 0; d < n; d++) {
		if ((p->kind == STUDIO_PLOT_ALONG_AZ && d / t->n_az != fixed_el) ||
		    (p->kind == STUDIO_PLOT_ALONG_EL && d % t->n_az != fixed_az))
			continue;
		double v = umb_table_values_const(t, d)[p->channel];
		a = fmin(a, v);
		b = fmax(b, v);
	}
	if (!(a <= b))
		a = 0, b = 1;
	*diverging = a < 0 && b > 0;
	if (*diverging && p->kind == STUDIO_PLOT_MAP) {
		double m = fmax(-a, b);
		a = -m, b = m;
	}
	if (b - a < 1e-300)
		a -= 0.5, b += 0.5;
	*lo = a, *hi = b;
}

static void layout(const struct studio_plot *p, double w, double h, struct frame *f)
{
	const struct umb_table *t = p->table;
	int div;
	value_range(p, &f->lo, &f->hi, &div);
	f->x0 = 72;
	f->y0 = 40;
	f->w = w - f->x0 - (p->kind == STUDIO_PLOT_MAP ? 120 : 30);
	f->h = h - f->y0 - 56;
	if (f->w < 10)
		f->w = 10;
	if (f->h < 10)
		f->h = 10;
	f->bar_x = f->x0 + f->w + 24;
	double az0 = t->az[0] * DEG, az1 = t->az[t->n_az - 1] * DEG;
	double el0 = t->el[0] * DEG, el1 = t->el[t->n_el - 1] * DEG;
	if (p->kind == STUDIO_PLOT_MAP) {
		/* node cells: half a step beyond the first and last nodes */
		double haz = t->n_az > 1 ? 0.5 * (t->az[1] - t->az[0]) * DEG : 0.5;
		double hel = t->n_el > 1 ? 0.5 * (t->el[1] - t->el[0]) * DEG : 0.5;
		f->xa = az0 - haz, f->xb = az1 + haz;
		f->wrap_deg = 0;
		if (t->n_az > 1 && fabs(az1 - az0 + 2 * haz - 360) < 1e-6) {
			/* the whole circle (e.g. -180:10:170): the axis spans exactly
			 * 360 deg from the first node, whose cell is split across the
			 * seam (its west half drawn at the east end), so no strip stays
			 * empty and the axis reads -180 .. 180 */
			f->xa = az0, f->xb = az0 + 360;
			f->wrap_deg = haz;
		}
		/* the pole nodes' cells end at the poles (half cells) */
		f->ya = fmax(-90, el0 - hel), f->yb = fmin(90, el1 + hel);
	} else if (p->kind == STUDIO_PLOT_ALONG_AZ) {
		f->xa = az0, f->xb = az1 > az0 ? az1 : az0 + 1;
		f->ya = f->lo, f->yb = f->hi;
	} else {
		f->xa = el0, f->xb = el1 > el0 ? el1 : el0 + 1;
		f->ya = f->lo, f->yb = f->hi;
	}
	if (p->kind != STUDIO_PLOT_MAP) {
		double pad = 0.05 * (f->yb - f->ya);
		f->ya -= pad, f->yb += pad;
	}
}

static double fx(const struct frame *f, double v) { return f->x0 + (v - f->xa) / (f->xb - f->xa) * f->w; }
static double fy(const struct frame *f, double v) { return f->y0 + f->h - (v - f->ya) / (f->yb - f->ya) * f->h; }

/* A "nice" (1-2-5) tick step for a range. */
double studio_plot_nice_step(double range, int n)
{
	double raw = range / n, p = pow(10, floor(log10(raw))), m = raw / p;
	return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
}

static void text(cairo_t *cr, double x, double y, double ax, double ay, const char *s)
{
	cairo_text_extents_t e;
	cairo_text_extents(cr, s, &e);
	cairo_move_to(cr, x - ax * e.width - e.x_bearing, y - ay * e.height - e.y_bearing);
	cairo_show_text(cr, s);
}

/* Cut text (in buf of cap bytes) with an ellipsis until it is at most w wide in the
 * current font; whole UTF-8 characters. */
static void ellipsize(cairo_t *cr, char *buf, size_t cap, double w)
{
	cairo_text_extents_t e;
	size_t n = strlen(buf);
	for (;;) {
		cairo_text_extents(cr, buf, &e);
		if (e.x_advance <= w || n == 0)
			break;
		/* drop one UTF-8 character before the ellipsis */
		if (n >= 3 && !strcmp(buf + n - 3, "\u2026"))
			n -= 3;
		do { /* whole UTF-8 characters, until the ellipsis fits in cap */
			while (n > 0 && ((unsigned char)buf[n - 1] & 0xC0) == 0x80)
				n--;
			if (n > 0)
				n--;
		} while (n > 0 && n + 4 > cap);
		strcpy(buf + n, "\u2026");
		n += 3;
		if (n == 3)
			break;
	}
}

static double advance(cairo_t *cr, const char *s)
{
	cairo_text_extents_t e;
	cairo_text_extents(cr, s, &e);
	return e.x_advance;
}

/* Copy the n bytes of src at s into a line buffer, without blanks at either end. */
static void copy_line(char line[STUDIO_PLOT_TITLE_MAX], const char *s, size_t n)
{
	while (n > 0 && *s == ' ')
		s++, n--;
	while (n > 0 && s[n - 1] == ' ')
		n--;
	if (n >= STUDIO_PLOT_TITLE_MAX)
		n = STUDIO_PLOT_TITLE_MAX - 1;
	memcpy(line, s, n);
	line[n] = '\0';
}

int studio_plot_title_lines(cairo_t *cr, const char *title, double w, char lines[2][STUDIO_PLOT_TITLE_MAX],
			    double *size_px)
{
	static const char dash[] = " \u2014 ";
	lines[1][0] = '\0';
	copy_line(lines[0], title, strlen(title));
	*size_px = STUDIO_PLOT_TITLE_PX;
	cairo_set_font_size(cr, *size_px);
	if (w <= 0 || advance(cr, lines[0]) <= w)
		return 1;
	*size_px = STUDIO_PLOT_TITLE_MIN_PX;
	cairo_set_font_size(cr, *size_px);
	if (advance(cr, lines[0]) <= w)
		return 1;
	/* two lines: after the dash between the quantity and the table when the first part
	 * fits, else after the last blank that lets the first line fit */
	const char *d = strstr(title, dash), *brk = NULL;
	if (d) {
		copy_line(lines[0], title, (size_t)(d - title));
		if (advance(cr, lines[0]) <= w)
			brk = d;
	}
	if (!brk) {
		for (const char *b = strchr(title, ' '); b; b = strchr(b + 1, ' ')) {
			copy_line(lines[0], title, (size_t)(b - title));
			if (advance(cr, lines[0]) > w)
				break;
			brk = b;
		}
	}
	if (!brk) { /* not even the first word fits: one line, cut */
		copy_line(lines[0], title, strlen(title));
		ellipsize(cr, lines[0], STUDIO_PLOT_TITLE_MAX, w);
		return 1;
	}
	copy_line(lines[0], title, (size_t)(brk - title));
	const char *rest = brk;
	if (!strncmp(rest, dash, strlen(dash)))
		rest += strlen(dash);
	copy_line(lines[1], rest, strlen(rest));
	/* a line that ends or starts at the dash reads as a fragment: drop the dash */
	size_t n0 = strlen(lines[0]);
	if (n0 >= 4 && !strcmp(lines[0] + n0 - 4, " \u2014"))
		lines[0][n0 - 4] = '\0';
	if (!strncmp(lines[1], "\u2014 ", 4))
		memmove(lines[1], lines[1] + 4, strlen(lines[1] + 4) + 1);
	ellipsize(cr, lines[1], STUDIO_PLOT_TITLE_MAX, w);
	return 2;
}

/* Draw the title over the plot frame (x0, width w px, not over the colour bar): one line
 * at the top as before, or two lines of 12 px above the frame (y0 40). */
static void draw_title(cairo_t *cr, const char *title, double x0, double w)
{
	char lines[2][STUDIO_PLOT_TITLE_MAX];
	double px;
	int n = studio_plot_title_lines(cr, title, w, lines, &px);
	cairo_set_font_size(cr, px);
	if (n == 1) {
		text(cr, x0, 14, 0, 0, lines[0]);
		return;
	}
	cairo_font_extents_t fe;
	cairo_font_extents(cr, &fe);
	for (int i = 0; i < 2; i++) {
		cairo_move_to(cr, x0, 3 + fe.ascent + i * fe.height);
		cairo_show_text(cr, lines[i]);
	}
}

static void fmt_value(char *buf, size_t n, double v, double step)
{
	if (v != 0 && (step < 1e-4 || fabs(v) >= 1e5))
		studio_snprintf(buf, n, "%.2e", v);
	else {
		int dec = step >= 1 ? 0 : (int)ceil(-log10(step) - 1e-9);
		studio_snprintf(buf, n, "%.*f", dec > 6 ? 6 : dec, v); /* "0.5" in every locale */
	}
}

static void axis_ticks(cairo_t *cr, const struct frame *f, int xaxis, int angle)
{
	double a = xaxis ? f->xa : f->ya, b = xaxis ? f->xb : f->yb;
	double step = angle ? ((b - a) > 200 ? 45 : (b - a) > 90 ? 30 : studio_plot_nice_step(b - a, 6))
			    : studio_plot_nice_step(b - a, 6);
	char buf[48];
	for (double v = ceil(a / step - 1e-9) * step; v <= b + 1e-9 * step; v += step) {
		double vv = fabs(v) < 1e-12 * step ? 0 : v;
		if (angle)
			studio_snprintf(buf, sizeof buf, "%g", vv);
		else
			fmt_value(buf, sizeof buf, vv, step);
		cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
		cairo_set_line_width(cr, 1);
		if (xaxis) {
			double x = fx(f, vv);
			cairo_move_to(cr, x, f->y0);
			cairo_line_to(cr, x, f->y0 + f->h);
		} else {
			double y = fy(f, vv);
			cairo_move_to(cr, f->x0, y);
			cairo_line_to(cr, f->x0 + f->w, y);
		}
		cairo_stroke(cr);
		cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
		if (xaxis)
			text(cr, fx(f, vv), f->y0 + f->h + 6, 0.5, 0, buf);
		else
			text(cr, f->x0 - 6, fy(f, vv), 1, 0.5, buf);
	}
}

static const double *row_value(const struct umb_table *t, size_t iel, size_t iaz, int ch)
{
	return &umb_table_values_const(t, iel * t->n_az + iaz)[ch];
}

static size_t nearest(const double *ax, size_t n, double v_rad)
{
	size_t best = 0;
	for (size_t i = 1; i < n; i++)
		if (fabs(ax[i] - v_rad) < fabs(ax[best] - v_rad))
			best = i;
	return best;
}

void studio_plot_draw(const struct studio_plot *p, cairo_t *cr, double width, double height)
{
	cairo_save(cr);
	cairo_set_source_rgb(cr, 1, 1, 1);
	cairo_rectangle(cr, 0, 0, width, height);
	cairo_fill(cr);
	cairo_select_font_face(cr, "Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
	cairo_set_font_size(cr, 12);
	if (!p->table || p->channel < 0 || (size_t)p->channel >= p->table->n_channels) {
		cairo_set_source_rgb(cr, 0.4, 0.4, 0.4);
		text(cr, width / 2, height / 2, 0.5, 0.5,
		     "No table: Generate table… (Ctrl+T) or Open table…");
		cairo_restore(cr);
		return;
	}
	const struct umb_table *t = p->table;
	const struct umb_table_channel *ch = &t->channels[p->channel];
	struct frame f;
	int div;
	layout(p, width, height, &f);
	value_range(p, &f.lo, &f.hi, &div);
	char title[STUDIO_PLOT_TITLE_MAX], unit[40], kind[96];
	snprintf(unit, sizeof unit, "%s", ch->unit[0] ? ch->unit : "1");
	/* a table with extra axes is drawn at their first nodes: say which */
	if (t->n_x == 1)
		studio_snprintf(kind, sizeof kind, "%s table at %s %g", t->kind, t->x[0].name, t->x[0].nodes[0]);
	else if (t->n_x == 2)
		studio_snprintf(kind, sizeof kind, "%s table at %s %g, %s %g", t->kind, t->x[0].name,
				t->x[0].nodes[0], t->x[1].name, t->x[1].nodes[0]);
	else
		snprintf(kind, sizeof kind, "%s table", t->kind);
	if (p->kind == STUDIO_PLOT_MAP)
		snprintf(title, sizeof title, "%s (%s) over the direction towards the source — %s%s%s",
			 ch->name, unit, kind, p->title ? ", " : "", p->title ? p->title : "");
	else if (p->kind == STUDIO_PLOT_ALONG_AZ)
		studio_snprintf(title, sizeof title, "%s (%s) along azimuth at elevation %.1f deg — %s%s%s",
			 ch->name, unit, t->el[nearest(t->el, t->n_el, p->cut_deg / DEG)] * DEG, kind,
			 p->title ? ", " : "", p->title ? p->title : "");
	else
		studio_snprintf(title, sizeof title, "%s (%s) along elevation at azimuth %.1f deg — %s%s%s",
			 ch->name, unit, t->az[nearest(t->az, t->n_az, p->cut_deg / DEG)] * DEG, kind,
			 p->title ? ", " : "", p->title ? p->title : "");
	cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
	draw_title(cr, title, f.x0, f.w);
	cairo_set_font_size(cr, 12);

	if (p->kind == STUDIO_PLOT_MAP) {
		double rgb[3];
		for (size_t iel = 0; iel < t->n_el; iel++) {
			double e0 = iel ? 0.5 * (t->el[iel - 1] + t->el[iel]) * DEG : f.ya;
			double e1 = iel + 1 < t->n_el ? 0.5 * (t->el[iel] + t->el[iel + 1]) * DEG : f.yb;
			for (size_t iaz = 0; iaz < t->n_az; iaz++) {
				double a0 = iaz ? 0.5 * (t->az[iaz - 1] + t->az[iaz]) * DEG : f.xa;
				double a1 = iaz + 1 < t->n_az ? 0.5 * (t->az[iaz] + t->az[iaz + 1]) * DEG : f.xb - f.wrap_deg;
				double v = *row_value(t, iel, iaz, p->channel);
				double s = (v - f.lo) / (f.hi - f.lo);
				if (div)
					div_color(s, rgb);
				else
					seq_color(s, rgb);
				cairo_set_source_rgb(cr, rgb[0], rgb[1], rgb[2]);
				/* overlap by a hair so that no seams show */
				cairo_rectangle(cr, fx(&f, a0), fy(&f, e1), fx(&f, a1) - fx(&f, a0) + 0.5,
						fy(&f, e0) - fy(&f, e1) + 0.5);
				if (iaz == 0 && f.wrap_deg > 0) /* its half across the seam */
					cairo_rectangle(cr, fx(&f, f.xb - f.wrap_deg) - 0.5, fy(&f, e1),
							fx(&f, f.xb) - fx(&f, f.xb - f.wrap_deg) + 0.5, fy(&f, e0) - fy(&f, e1) + 0.5);
				cairo_fill(cr);
			}
		}
		/* colour bar */
		int nb = 128;
		for (int i = 0; i < nb; i++) {
			double s = (i + 0.5) / nb;
			if (div)
				div_color(s, rgb);
			else
				seq_color(s, rgb);
			cairo_set_source_rgb(cr, rgb[0], rgb[1], rgb[2]);
			cairo_rectangle(cr, f.bar_x, f.y0 + f.h * (1 - (double)(i + 1) / nb), 18,
					f.h / nb + 0.5);
			cairo_fill(cr);
		}
		cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
		cairo_set_line_width(cr, 1);
		cairo_rectangle(cr, f.bar_x + 0.5, f.y0 + 0.5, 18, f.h);
		cairo_stroke(cr);
		double step = studio_plot_nice_step(f.hi - f.lo, 6);
		char buf[48];
		for (double v = ceil(f.lo / step - 1e-9) * step; v <= f.hi + 1e-9 * step; v += step) {
			double vv = fabs(v) < 1e-12 * step ? 0 : v;
			double y = f.y0 + f.h * (1 - (vv - f.lo) / (f.hi - f.lo));
			cairo_move_to(cr, f.bar_x + 18, y);
			cairo_line_to(cr, f.bar_x + 22, y);
			cairo_stroke(cr);
			fmt_value(buf, sizeof buf, vv, step);
			text(cr, f.bar_x + 25, y, 0, 0.5, buf);
		}
		text(cr, f.bar_x, f.y0 - 8, 0, 1, unit);
		axis_ticks(cr, &f, 1, 1);
		axis_ticks(cr, &f, 0, 1);
		/* grid lines drawn under? redraw nothing: ticks drew grid over the map lightly */
	} else {
		axis_ticks(cr, &f, 1, 1);
		axis_ticks(cr, &f, 0, 0);
		cairo_set_source_rgb(cr, 0.12, 0.35, 0.75);
		cairo_set_line_width(cr, 2);
		size_t n = p->kind == STUDIO_PLOT_ALONG_AZ ? t->n_az : t->n_el;
		size_t fixed = p->kind == STUDIO_PLOT_ALONG_AZ ? nearest(t->el, t->n_el, p->cut_deg / DEG)
							       : nearest(t->az, t->n_az, p->cut_deg / DEG);
		for (size_t i = 0; i < n; i++) {
			double a = (p->kind == STUDIO_PLOT_ALONG_AZ ? t->az[i] : t->el[i]) * DEG;
			double v = p->kind == STUDIO_PLOT_ALONG_AZ ? *row_value(t, fixed, i, p->channel)
								   : *row_value(t, i, fixed, p->channel);
			if (i)
				cairo_line_to(cr, fx(&f, a), fy(&f, v));
			else
				cairo_move_to(cr, fx(&f, a), fy(&f, v));
		}
		cairo_stroke(cr);
		if (f.ya < 0 && f.yb > 0) {
			cairo_set_source_rgb(cr, 0.4, 0.4, 0.4);
			cairo_set_line_width(cr, 1);
			cairo_move_to(cr, f.x0, fy(&f, 0));
			cairo_line_to(cr, f.x0 + f.w, fy(&f, 0));
			cairo_stroke(cr);
		}
	}
	/* frame and axis titles */
	cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
	cairo_set_line_width(cr, 1);
	cairo_rectangle(cr, f.x0 + 0.5, f.y0 + 0.5, f.w, f.h);
	cairo_stroke(cr);
	text(cr, f.x0 + f.w / 2, f.y0 + f.h + 26, 0.5, 0,
	     p->kind == STUDIO_PLOT_ALONG_EL ? "elevation of the source direction (deg, body frame)"
					    : "azimuth of the source direction (deg, body frame)");
	cairo_save(cr);
	cairo_translate(cr, 16, f.y0 + f.h / 2);
	cairo_rotate(cr, -G_PI / 2);
	char ylab[80];
	if (p->kind == STUDIO_PLOT_MAP)
		snprintf(ylab, sizeof ylab, "elevation (deg)");
	else
		snprintf(ylab, sizeof ylab, "%s (%s)", ch->name, unit);
	text(cr, 0, 0, 0.5, 0.5, ylab);
	cairo_restore(cr);
	if (p->cursor) {
		double cx = p->kind == STUDIO_PLOT_ALONG_EL ? p->cursor_el_deg : p->cursor_az_deg;
		cairo_set_source_rgba(cr, 0, 0, 0, 0.7);
		cairo_set_line_width(cr, 1);
		cairo_move_to(cr, fx(&f, cx), f.y0);
		cairo_line_to(cr, fx(&f, cx), f.y0 + f.h);
		if (p->kind == STUDIO_PLOT_MAP) {
			cairo_move_to(cr, f.x0, fy(&f, p->cursor_el_deg));
			cairo_line_to(cr, f.x0 + f.w, fy(&f, p->cursor_el_deg));
		}
		cairo_stroke(cr);
	}
	cairo_restore(cr);
}

void studio_plot_frame(const struct studio_plot *p, double width, double height, double out[8])
{
	struct frame f = { 0 };
	if (p->table)
		layout(p, width, height, &f);
	double v[8] = { f.x0, f.y0, f.w, f.h, f.xa, f.xb, f.ya, f.yb };
	memcpy(out, v, sizeof v);
}

int studio_plot_probe(const struct studio_plot *p, double width, double height, double x,
		      double y, double *az_deg, double *el_deg, double *value)
{
	if (!p->table || p->channel < 0 || (size_t)p->channel >= p->table->n_channels)
		return 0;
	const struct umb_table *t = p->table;
	struct frame f;
	layout(p, width, height, &f);
	if (x < f.x0 || x > f.x0 + f.w || y < f.y0 || y > f.y0 + f.h)
		return 0;
	double a = f.xa + (x - f.x0) / f.w * (f.xb - f.xa);
	double vals[64];
	if (t->n_channels > 64)
		return 0;
	if (p->kind == STUDIO_PLOT_MAP) {
		*az_deg = fmax(-180, fmin(180, a));
		*el_deg = fmax(-90, fmin(90, f.yb - (y - f.y0) / f.h * (f.yb - f.ya)));
	} else if (p->kind == STUDIO_PLOT_ALONG_AZ) {
		*az_deg = a;
		*el_deg = t->el[nearest(t->el, t->n_el, p->cut_deg / DEG)] * DEG;
	} else {
		*el_deg = a;
		*az_deg = t->az[nearest(t->az, t->n_az, p->cut_deg / DEG)] * DEG;
	}
	/* a table with extra axes is shown at their first nodes (slice 0, as the map) */
	double xs[UMB_TABLE_MAX_X] = { 0 }, azr = *az_deg / DEG, elr = *el_deg / DEG;
	double u[3] = { cos(elr) * cos(azr), cos(elr) * sin(azr), sin(elr) };
	for (size_t j = 0; j < t->n_x; j++)
		xs[j] = t->x[j].nodes[0];
	if (t->n_x ? umb_table_interp_x(t, u, xs, UMB_INTERP_BILINEAR, vals)
		   : umb_table_interp_azel(t, azr, elr, UMB_INTERP_BILINEAR, vals))
		return 0;
	*value = vals[p->channel];
	return 1;
}

/* cairo's write callback: into the atomic file's stream (a failed write is a
 * write error for cairo, and the stream's error flag makes the commit fail). */
static cairo_status_t plot_sink(void *closure, const unsigned char *data, unsigned int len)
{
	return fwrite(data, 1, len, closure) == len ? CAIRO_STATUS_SUCCESS : CAIRO_STATUS_WRITE_ERROR;
}

enum umb_status studio_plot_export(const struct studio_plot *p, const char *path, int width,
				   int height, struct umb_err *err)
{
	const char *dot = strrchr(path, '.');
	int svg = dot && !g_ascii_strcasecmp(dot, ".svg");
	if (!dot || (!svg && g_ascii_strcasecmp(dot, ".png")))
		return umb_err_set(err, UMB_ERR_INVALID, "%s: plot export needs a .png or .svg name", path);
	/* written whole or not at all: umb_atomic_* (temporary file next to the
	 * target, fsync, rename); cairo writes through plot_sink */
	struct umb_atomic_file af = { 0 };
	if (umb_atomic_open(&af, path, err))
		return UMB_ERR_IO;
	cairo_surface_t *s = svg ? cairo_svg_surface_create_for_stream(plot_sink, af.f, width, height)
				 : cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
	cairo_t *cr = cairo_create(s);
	studio_plot_draw(p, cr, width, height);
	cairo_destroy(cr);
	cairo_status_t cs = CAIRO_STATUS_SUCCESS;
	if (!svg)
		cs = cairo_surface_write_to_png_stream(s, plot_sink, af.f);
	cairo_surface_finish(s); /* the SVG surface writes its end here */
	if (cs == CAIRO_STATUS_SUCCESS)
		cs = cairo_surface_status(s);
	cairo_surface_destroy(s);
	if (cs != CAIRO_STATUS_SUCCESS) {
		umb_atomic_discard(&af);
		return umb_err_set(err, UMB_ERR_IO, "%s: cannot write the plot (%s); the old file is kept",
				   path, cairo_status_to_string(cs));
	}
	return umb_atomic_commit(&af, err);
}
