/* umbra plot TABLE -o OUT.png --channel Fx|Fy|Fz|Tx|Ty|Tz|area|norm|<name>:
 * colour map of one channel over azimuth and elevation (HPS paper, Fig. 5). */
#include "plot.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <glib.h>

#include "umbra/cnum.h"
#include "umbra/table.h"
#include "table_tool.h"
#include "tool.h"

#define CMD "plot"

int plot_table_detect(const char *path)
{
	unsigned char m[UMB_TABLE_MAGIC_LEN];
	FILE *f = fopen(path, "rb");
	if (!f)
		return 0;
	size_t n = fread(m, 1, sizeof m, f);
	fclose(f);
	/* also claim damaged tables (first bytes right) so the reader reports them */
	return n >= 4 && !memcmp(m, UMB_TABLE_MAGIC, 4);
}

#if UMBRA_HAVE_CAIRO

#define W 960
#define H 540

/* Channel to draw: an index, or the norm of the force. */
struct chan {
	int index;      /* channel index, or -1 for norm */
	int f[3];       /* force channels for the norm */
	char label[96];
};

static int pick_channel(const struct umb_table *t, const char *name, struct chan *c, const char *path)
{
	static const char *const fn[3] = { UMB_TABLE_CH_FX, UMB_TABLE_CH_FY, UMB_TABLE_CH_FZ };
	memset(c, 0, sizeof *c);
	if (!strcmp(name, "norm")) {
		for (int k = 0; k < 3; k++)
			if ((c->f[k] = umb_table_channel_index(t, fn[k])) < 0)
				return tool_fail(CMD, "%s: --channel norm needs Fx, Fy, Fz; this %s table has "
						 "no %s", path, t->kind, fn[k]), -1;
		c->index = -1;
		snprintf(c->label, sizeof c->label, "|F| [%s]", t->channels[c->f[0]].unit);
		return 0;
	}
	if (!strcmp(name, "area")) {
		c->index = umb_table_channel_index(t, UMB_TABLE_CH_AREA_LIT);
		if (c->index < 0)
			c->index = umb_table_channel_index(t, UMB_TABLE_CH_AREA_TOTAL);
	} else {
		c->index = umb_table_channel_index(t, name);
	}
	if (c->index < 0) {
		GString *s = g_string_new(NULL);
		for (size_t i = 0; i < t->n_channels; i++)
			g_string_append_printf(s, " %s", t->channels[i].name);
		tool_fail(CMD, "%s: no channel '%s' in this %s table (channels:%s%s)", path, name,
			  t->kind, s->str, umb_table_channel_index(t, "Fx") >= 0 ? ", norm" : "");
		g_string_free(s, TRUE);
		return -1;
	}
	snprintf(c->label, sizeof c->label, "%s [%s]", t->channels[c->index].name,
		 t->channels[c->index].unit);
	return 0;
}

static double chan_value(const struct chan *c, const double *v)
{
	if (c->index >= 0)
		return v[c->index];
	return sqrt(v[c->f[0]] * v[c->f[0]] + v[c->f[1]] * v[c->f[1]] + v[c->f[2]] * v[c->f[2]]);
}

static int draw(const struct umb_table *t, const struct chan *c, const double *x_at, const char *path,
		const char *outp, struct umb_err *err)
{
	struct plot_frame fr = { .x0 = 90, .y0 = 56, .w = 680, .h = 400 };
	const double deg = 180.0 / M_PI;
	/* data range: the full circle for a closing azimuth axis */
	fr.xmin = t->az[0] * deg;
	fr.xmax = t->az_wrap ? fr.xmin + 360.0 : t->az[t->n_az - 1] * deg;
	fr.ymin = t->el[0] * deg;
	fr.ymax = t->el[t->n_el - 1] * deg;
	if (fr.xmax <= fr.xmin) {
		fr.xmin -= 1.0;
		fr.xmax += 1.0;
	}
	if (fr.ymax <= fr.ymin) {
		fr.ymin -= 1.0;
		fr.ymax += 1.0;
	}

	const int pw = (int)fr.w, ph = (int)fr.h;
	double *val = g_new(double, (size_t)pw * ph);
	double *v = g_new(double, t->n_channels);
	double vmin = INFINITY, vmax = -INFINITY;
	for (int py = 0; py < ph; py++) {
		double el = fr.ymax - (py + 0.5) / ph * (fr.ymax - fr.ymin);
		for (int px = 0; px < pw; px++) {
			double az = fr.xmin + (px + 0.5) / pw * (fr.xmax - fr.xmin);
			enum umb_status st;
			if (t->n_x) { /* at the --at values of the extra axes */
				double a = az / deg, e = el / deg;
				double u[3] = { cos(e) * cos(a), cos(e) * sin(a), sin(e) };
				st = umb_table_interp_x(t, u, x_at, UMB_INTERP_BILINEAR | UMB_INTERP_CLAMP, v);
			} else {
				st = umb_table_interp_azel(t, az / deg, el / deg, UMB_INTERP_BILINEAR | UMB_INTERP_CLAMP, v);
			}
			if (st) {
				g_free(val);
				g_free(v);
				return umb_err_set(err, st, "%s: cannot interpolate at azimuth %g, elevation %g deg",
						   path, az, el);
			}
			double y = chan_value(c, v);
			val[(size_t)py * pw + px] = y;
			vmin = fmin(vmin, y);
			vmax = fmax(vmax, y);
		}
	}
	/* signed data: symmetric range, diverging colours, white at zero */
	int diverging = vmin < 0.0 && vmax > 0.0;
	if (diverging) {
		double m = fmax(-vmin, vmax);
		vmin = -m;
		vmax = m;
	}
	if (!(vmax > vmin)) {
		double pad = fabs(vmin) > 0 ? 0.01 * fabs(vmin) : 1.0;
		vmin -= pad;
		vmax += pad;
	}

	cairo_surface_t *img = cairo_image_surface_create(CAIRO_FORMAT_RGB24, pw, ph);
	unsigned char *px = cairo_image_surface_get_data(img);
	int stride = cairo_image_surface_get_stride(img);
	cairo_surface_flush(img);
	for (int y = 0; y < ph; y++) {
		uint32_t *row = (uint32_t *)(void *)(px + (size_t)y * stride);
		for (int x = 0; x < pw; x++) {
			double rgb[3];
			plot_colormap((val[(size_t)y * pw + x] - vmin) / (vmax - vmin), diverging, rgb);
			row[x] = (uint32_t)lround(rgb[0] * 255) << 16 | (uint32_t)lround(rgb[1] * 255) << 8 |
				 (uint32_t)lround(rgb[2] * 255);
		}
	}
	cairo_surface_mark_dirty(img);

	struct plot_out po;
	if (plot_out_open(&po, outp, W, H, err)) {
		cairo_surface_destroy(img);
		g_free(val);
		g_free(v);
		return -1;
	}
	cairo_t *cr = cairo_create(po.s);
	cairo_set_source_rgb(cr, 1, 1, 1);
	cairo_paint(cr);
	cairo_set_source_surface(cr, img, fr.x0, fr.y0);
	cairo_paint(cr);

	double xt[32], yt[32];
	int nxt = plot_nice_ticks(fr.xmin, fr.xmax, 8, xt, 32);
	int nyt = plot_nice_ticks(fr.ymin, fr.ymax, 6, yt, 32);
	if (t->az_wrap && fabs(fr.xmax - fr.xmin - 360.0) < 1e-9) {
		nxt = 0;
		for (double a = ceil(fr.xmin / 45.0 - 1e-9) * 45.0; a <= fr.xmax + 1e-9; a += 45.0)
			xt[nxt++] = a;
	}
	if (fr.ymin == -90.0 && fr.ymax == 90.0) {
		nyt = 0;
		for (double e = -90.0; e <= 90.0; e += 30.0)
			yt[nyt++] = e;
	}
	plot_grid(cr, &fr, xt, nxt, yt, nyt);
	plot_axes(cr, &fr, "azimuth (deg)", "elevation (deg)", xt, nxt, yt, nyt);
	plot_colorbar(cr, fr.x0 + fr.w + 30, fr.y0, 22, fr.h, vmin, vmax, diverging, c->label);

	char *base = g_path_get_basename(path);
	char title[320], at[96] = "";
	for (size_t k = 0, o = 0; k < t->n_x && o < sizeof at; k++) /* the --at values */
		o += (size_t)umb_snprintf_c(at + o, sizeof at - o, "%s %s = %g", k ? "," : " at", t->x[k].name, x_at[k]);
	snprintf(title, sizeof title, "%s table %s%s: %s, direction towards the source (body frame)",
		 t->kind, base, at, c->label);
	g_free(base);
	cairo_set_source_rgb(cr, 0, 0, 0);
	plot_text_centered(cr, fr.x0 + fr.w / 2, 32, 15, title);

	cairo_destroy(cr);
	int rc = plot_out_close(&po, 1, err);
	cairo_surface_destroy(img);
	g_free(val);
	g_free(v);
	return rc;
}

int plot_table(int argc, char **argv)
{
	gchar *outp = NULL, *channel = NULL, **at = NULL;
	double x[UMB_TABLE_MAX_X] = { 0 };
	GOptionEntry entries[] = {
		{ "output", 'o', 0, G_OPTION_ARG_FILENAME, &outp, "Picture to write; the extension chooses PNG, SVG or PDF", "OUT.png|.svg|.pdf" },
		{ "channel", 0, 0, G_OPTION_ARG_STRING, &channel, "Fx|Fy|Fz|Tx|Ty|Tz|area|norm or any channel name (default norm, or area for area tables)", "C" },
		{ "at", 0, 0, G_OPTION_ARG_STRING_ARRAY, &at, "Value on an extra axis of the table (e.g. speed_ratio=8 of a drag table over the speed ratio); once per extra axis, as umbra table get", "NAME=VALUE" },
		{ NULL },
	};
	GOptionContext *ctx = g_option_context_new("TABLE - colour map of a table channel over azimuth/elevation");
	GError *gerr = NULL;
	struct umb_err err = { 0 };
	struct umb_table *t = NULL;
	int rc = TOOL_EXIT_USAGE;

	tool_options_add(ctx, entries);
	g_option_context_set_description(ctx,
		"Units: azimuth and elevation in degrees (direction towards the source, body frame); the\n"
		"colour bar is in the channel's unit (m^2, m^3).  960 x 540 px (points for PDF).\n"
		"Exit status: 0 written, 2 bad input or usage (unknown extension, missing channel):\n"
		"nothing written.\n"
		"A table with extra axes (umbra tables --speed-ratio, --joint) is drawn at one value on each:\n"
		"--at NAME=VALUE, interpolated linearly between its nodes.\n"
		"Example: umbra plot tables/kepler-srp-10deg.utab --channel Fx -o out/kepler-fx.svg\n"
		"         umbra plot drag-s.utab --channel Fx --at speed_ratio=8 -o drag-fx.png");
	if (!g_option_context_parse(ctx, &argc, &argv, &gerr)) {
		rc = tool_fail(CMD, "%s", gerr->message);
		goto out;
	}
	if (argc != 2 || !outp) {
		rc = tool_fail(CMD, "usage: umbra plot TABLE -o OUT.png|.svg|.pdf [--channel C] (see --help)");
		goto out;
	}
	enum plot_format fmt;
	if (plot_format_of(outp, &fmt, &err)) {
		rc = tool_fail_err(CMD, &err);
		goto out;
	}
	if (umb_table_open(argv[1], UMB_TABLE_OPEN_MMAP, &t, &err)) {
		rc = tool_fail_err(CMD, &err);
		goto out;
	}
	if (t->part_count != 1) {
		rc = tool_fail(CMD, "%s: part %u of %u of a sharded table; merge the parts first",
			       argv[1], t->part_index + 1, t->part_count);
		goto out;
	}
	const char *cname = channel ? channel :
			    umb_table_channel_index(t, UMB_TABLE_CH_FX) >= 0 ? "norm" : "area";
	struct chan c;
	if (pick_channel(t, cname, &c, argv[1]))
		goto out;
	if (table_parse_at(CMD, t, argv[1], at, x))
		goto out;
	for (size_t k = 0; k < t->n_x; k++) /* a picture is not extrapolated, nor clamped silently */
		if (!(x[k] >= t->x[k].nodes[0] && x[k] <= t->x[k].nodes[t->x[k].n - 1])) {
			char v[32], lo[32], hi[32];
			umb_snprintf_c(v, sizeof v, "%g", x[k]);
			umb_snprintf_c(lo, sizeof lo, "%g", t->x[k].nodes[0]);
			umb_snprintf_c(hi, sizeof hi, "%g", t->x[k].nodes[t->x[k].n - 1]);
			rc = tool_fail(CMD, "--at %s=%s: outside the nodes %s .. %s of %s", t->x[k].name, v, lo, hi,
				       argv[1]);
			goto out;
		}
	if (draw(t, &c, x, argv[1], outp, &err)) {
		rc = tool_fail_err(CMD, &err);
		goto out;
	}
	rc = TOOL_EXIT_OK;
out:
	if (gerr)
		g_error_free(gerr);
	umb_table_free(t);
	g_free(outp);
	g_free(channel);
	g_strfreev(at);
	g_option_context_free(ctx);
	plot_release_caches();
	return rc;
}

#else

int plot_table(int argc, char **argv)
{
	(void)argc;
	(void)argv;
	return tool_fail(CMD, "this umbra was built without cairo (install libcairo2-dev and "
			 "reconfigure)");
}

#endif
