/* umbra star-image --q-bi W,X,Y,Z --fov DEG [--epoch T] -o sky.png: the virtual
 * sky image of a star-tracker head.  The stars and their spots come from the
 * library (umbra/star_image.h); this file only maps the flux to grey levels
 * (an asinh stretch, so magnitude reads as brightness over the whole range),
 * labels the brightest stars and writes the picture atomically (cairo). */
#include "plot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <glib.h>

#include "tool.h"
#include "umbra/cnum.h"
#include "umbra/star_catalog.h"
#include "umbra/star_image.h"
#include "umbra/time.h"
#include "umbra/vecmath.h"

#define CMD "star-image"
#define CAPTION_H 58 /* caption band under the sky (px) */

#if UMBRA_HAVE_CAIRO

struct opts {
	double q_bi[4], q_sb[4], fov_deg, mag_limit, psf_px, jyear;
	int size_px, labels, format;
	const char *catalog, *out, *epoch_text;
};

/* Grey level in [0, 1] of flux per pixel I: asinh stretch with the knee at
 * half the peak pixel of a star at the magnitude limit, white at the peak of
 * a star six magnitudes brighter. */
static double grey(double i, double knee, double top)
{
	double g = asinh(i / knee) / asinh(top / knee);
	return g > 1 ? 1 : g < 0 ? 0 : g;
}

static void label(cairo_t *cr, const struct umb_star_spot *s, double psf_px)
{
	char buf[64];
	double r = 3 * psf_px + 3;
	cairo_set_source_rgb(cr, 0.45, 0.75, 1.0);
	cairo_set_line_width(cr, 1.0);
	cairo_new_sub_path(cr);
	cairo_arc(cr, s->x_px, s->y_px, r, 0, 2 * M_PI);
	cairo_stroke(cr);
	umb_snprintf_c(buf, sizeof buf, "HR %lld  V %.2f", (long long)s->id, s->vmag);
	cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
	cairo_set_font_size(cr, 11);
	cairo_move_to(cr, s->x_px + r + 2, s->y_px - r);
	cairo_show_text(cr, buf);
}

static int draw(const struct opts *o, const struct umb_star_spot *spots, size_t n, struct umb_err *err)
{
	int w = o->size_px, h = o->size_px;
	double *img = g_try_malloc0_n((gsize)w * (gsize)h, sizeof *img);
	double g0 = erf(0.5 / (M_SQRT2 * o->psf_px)), peak_unit = g0 * g0; /* centre pixel of a V = 0 spot */
	double knee = 0.5 * pow(10.0, -0.4 * o->mag_limit) * peak_unit;
	double top = pow(10.0, -0.4 * (o->mag_limit - 6)) * peak_unit;
	cairo_surface_t *sky;
	unsigned char *px;
	int stride;
	char buf[512];
	struct plot_out po;

	if (!img) {
		umb_err_set(err, UMB_ERR_NOMEM, "out of memory for a %d x %d image", w, h);
		return -1;
	}
	umb_star_image_render(spots, n, o->psf_px, w, h, img);
	sky = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
	if (cairo_surface_status(sky) != CAIRO_STATUS_SUCCESS) {
		umb_err_set(err, UMB_ERR_NOMEM, "cannot create a %d x %d image", w, h);
		cairo_surface_destroy(sky);
		g_free(img);
		return -1;
	}
	cairo_surface_flush(sky);
	px = cairo_image_surface_get_data(sky);
	stride = cairo_image_surface_get_stride(sky);
	for (int j = 0; j < h; j++)
		for (int i = 0; i < w; i++) {
			unsigned v = (unsigned)lround(255 * grey(img[(size_t)j * w + i], knee, top));
			((uint32_t *)(void *)(px + (size_t)j * stride))[i] = 0xff000000u | v << 16 | v << 8 | v;
		}
	cairo_surface_mark_dirty(sky);
	g_free(img);

	if (plot_out_open(&po, o->out, w, h + CAPTION_H, err)) {
		cairo_surface_destroy(sky);
		return -1;
	}
	cairo_t *cr = cairo_create(po.s);
	cairo_set_source_rgb(cr, 1, 1, 1);
	cairo_paint(cr);
	cairo_set_source_surface(cr, sky, 0, 0);
	cairo_paint(cr);
	cairo_surface_destroy(sky);
	/* the tracker's circular field (inscribed) and the brightest stars */
	cairo_set_source_rgba(cr, 0.6, 0.6, 0.6, 0.6);
	cairo_set_line_width(cr, 1.0);
	cairo_set_dash(cr, (const double[]){ 6, 6 }, 2, 0);
	cairo_arc(cr, 0.5 * w, 0.5 * h, 0.5 * w - 1, 0, 2 * M_PI);
	cairo_stroke(cr);
	cairo_set_dash(cr, NULL, 0, 0);
	for (size_t k = 0; k < n && k < (size_t)o->labels; k++)
		label(cr, &spots[k], o->psf_px);
	/* sensor axes: columns along +x, rows along +y */
	cairo_set_source_rgb(cr, 1, 0.85, 0.3);
	cairo_move_to(cr, 16, 16);
	cairo_line_to(cr, 56, 16);
	cairo_move_to(cr, 16, 16);
	cairo_line_to(cr, 16, 56);
	cairo_stroke(cr);
	cairo_set_font_size(cr, 12);
	cairo_move_to(cr, 60, 20);
	cairo_show_text(cr, "+x");
	cairo_move_to(cr, 10, 70);
	cairo_show_text(cr, "+y");
	/* caption */
	cairo_set_source_rgb(cr, 0, 0, 0);
	umb_snprintf_c(buf, sizeof buf, "q_bi = %.6f, %.6f, %.6f, %.6f   q_sb = %.4f, %.4f, %.4f, %.4f", o->q_bi[0],
		       o->q_bi[1], o->q_bi[2], o->q_bi[3], o->q_sb[0], o->q_sb[1], o->q_sb[2], o->q_sb[3]);
	plot_text_centered(cr, 0.5 * w, h + 20, 12, buf);
	umb_snprintf_c(buf, sizeof buf, "field %.3g deg across, epoch %s, V <= %.2f: %zu stars, PSF %.2g px, "
		       "boresight +z", o->fov_deg, o->epoch_text, o->mag_limit, n, o->psf_px);
	plot_text_centered(cr, 0.5 * w, h + 42, 12, buf);
	cairo_destroy(cr);
	return plot_out_close(&po, 1, err);
}

static int parse_quat(const char *opt, const char *text, double q[4])
{
	double n;
	if (tool_parse_doubles(text, q, 4))
		return tool_fail(CMD, "%s: expected W,X,Y,Z (four numbers), got '%s'", opt, text);
	n = umb_q_norm(q);
	if (!(fabs(n - 1.0) <= 1e-6))
		return tool_fail(CMD, "%s: not a unit quaternion (|q| = %.9g); give W,X,Y,Z with norm 1", opt, n);
	umb_q_normalize(q);
	return 0;
}

static int parse_num(const char *opt, const char *text, double lo, double hi, int open_lo, double *v)
{
	if (tool_parse_doubles(text, v, 1) || !(open_lo ? *v > lo : *v >= lo) || !(*v <= hi))
		return tool_fail(CMD, "%s: expected a number in %s%g, %g], got '%s'", opt, open_lo ? "(" : "[", lo,
				 hi, text);
	return 0;
}

int cmd_star_image(int argc, char **argv)
{
	gchar *q_text = NULL, *q_sb_text = NULL, *fov_text = NULL, *epoch = NULL, *out = NULL, *mag_text = NULL;
	gchar *psf_text = NULL, *catalog = NULL, *fmt_text = NULL;
	gint size = 1024, labels = 12;
	GOptionEntry entries[] = {
		{ "q-bi", 0, 0, G_OPTION_ARG_STRING, &q_text, "Attitude: body axes from inertial (GCRF/ICRF) axes, unit quaternion, scalar first (required)", "W,X,Y,Z" },
		{ "fov", 0, 0, G_OPTION_ARG_STRING, &fov_text, "Full field angle across the image width, degrees, (0, 120] (required)", "DEG" },
		{ "epoch", 0, 0, G_OPTION_ARG_STRING, &epoch, "UTC date of the sky (proper motion to it; default the J2000.0 positions)", "YYYY-MM-DDTHH:MM:SS" },
		{ "output", 'o', 0, G_OPTION_ARG_FILENAME, &out, "Picture to write; the extension chooses PNG, SVG or PDF (required)", "OUT.png" },
		{ "q-sb", 0, 0, G_OPTION_ARG_STRING, &q_sb_text, "Mounting: sensor axes from body axes (default 1,0,0,0: boresight = body +z)", "W,X,Y,Z" },
		{ "mag-limit", 0, 0, G_OPTION_ARG_STRING, &mag_text, "Faintest visual magnitude drawn (default 6.5)", "V" },
		{ "size", 0, 0, G_OPTION_ARG_INT, &size, "Image width and height in pixels, 64..4096 (default 1024)", "PX" },
		{ "psf-sigma", 0, 0, G_OPTION_ARG_STRING, &psf_text, "Point-spread function, 1 sigma in pixels, (0, 5] (default 1.2)", "PX" },
		{ "labels", 0, 0, G_OPTION_ARG_INT, &labels, "Label the N brightest stars with HR number and V (default 12, 0 none)", "N" },
		{ "catalog", 0, 0, G_OPTION_ARG_FILENAME, &catalog, "Star catalogue CSV (default data/stars/bsc5_j2000.csv)", "FILE" },
		{ "catalog-format", 0, 0, G_OPTION_ARG_STRING, &fmt_text, "Column mapping of the catalogue: bsc5 or hip2 (default bsc5)", "F" },
		{ NULL },
	};
	GOptionContext *ctx = g_option_context_new("- virtual sky image of a star-tracker head");
	GError *gerr = NULL;
	struct umb_err err = { 0 };
	struct umb_star_catalog *cat = NULL;
	struct umb_star_spot *spots = NULL;
	struct opts o;
	char *cat_path = NULL;
	double q_si[4], tt = UMB_JD_J2000;
	size_t n = 0;
	int rc = TOOL_EXIT_USAGE;

	memset(&o, 0, sizeof o);
	tool_options_add(ctx, entries);
	g_option_context_set_description(ctx,
		"The stars of the catalogue brighter than --mag-limit are projected through the\n"
		"star tracker's pinhole (boresight = sensor +z, columns along sensor +x, rows along\n"
		"+y; the field spans the image width) and drawn as pixel-integrated Gaussian spots\n"
		"of flux 10^(-0.4 V), grey levels by an asinh stretch; the dashed circle is the\n"
		"tracker's circular field; the brightest stars are labelled.  Prints the number of\n"
		"stars and the brightest one.  docs/physics.md (star tracker) has the model.\n"
		"Units: --fov in degrees, --size and --psf-sigma in pixels, magnitudes Johnson V,\n"
		"quaternions scalar first (Hamilton, docs/conventions.md).\n"
		"Exit status: 0 written, 2 bad input or usage (nothing written).\n"
		"Example: umbra star-image --q-bi 0.698720,0.713510,-0.037081,0.036313 --fov 30 --epoch 2026-01-01T00:00:00 -o out/orion.png\n"
		"(Orion: boresight at RA 84.05 deg, Dec -1.2 deg, north up)");
	if (!g_option_context_parse(ctx, &argc, &argv, &gerr)) {
		rc = tool_fail(CMD, "%s", gerr->message);
		goto out;
	}
	if (argc != 1) {
		rc = tool_fail(CMD, "unexpected argument '%s' (see --help)", argv[1]);
		goto out;
	}
	if (!q_text || !fov_text || !out) {
		rc = tool_fail(CMD, "--q-bi, --fov and -o are required (see --help)");
		goto out;
	}
	o.q_sb[0] = 1;
	o.mag_limit = 6.5;
	o.psf_px = 1.2;
	if (parse_quat("--q-bi", q_text, o.q_bi) || (q_sb_text && parse_quat("--q-sb", q_sb_text, o.q_sb)) ||
	    parse_num("--fov", fov_text, 0, 120, 1, &o.fov_deg) ||
	    (mag_text && parse_num("--mag-limit", mag_text, -2, 12, 0, &o.mag_limit)) ||
	    (psf_text && parse_num("--psf-sigma", psf_text, 0, UMB_STAR_IMAGE_MAX_SIGMA_PX, 1, &o.psf_px)))
		goto out;
	if (size < 64 || size > 4096) {
		rc = tool_fail(CMD, "--size: %d pixels, expected 64..4096", size);
		goto out;
	}
	if (labels < 0) {
		rc = tool_fail(CMD, "--labels: %d, expected 0 or more", labels);
		goto out;
	}
	if (fmt_text && strcmp(fmt_text, "bsc5") && strcmp(fmt_text, "hip2")) {
		rc = tool_fail(CMD, "--catalog-format: '%s', expected bsc5 or hip2", fmt_text);
		goto out;
	}
	o.format = fmt_text && !strcmp(fmt_text, "hip2") ? UMB_STARS_HIP2 : UMB_STARS_BSC5;
	o.size_px = size;
	o.labels = labels;
	o.out = out;
	o.epoch_text = epoch ? epoch : "J2000.0";
	if (epoch) {
		struct umb_utc_cal cal;
		struct umb_time t;
		if (umb_time_parse_utc(epoch, &cal, &err) || umb_time_from_utc(&cal, 0.0, &t, &err)) {
			rc = tool_fail(CMD, "--epoch: %s", err.msg);
			goto out;
		}
		tt = t.tt[0] + t.tt[1];
	}
	o.jyear = 2000.0 + (tt - UMB_JD_J2000) / 365.25;
	if (plot_format_of(out, &(enum plot_format){ 0 }, &err)) {
		rc = tool_fail_err(CMD, &err);
		goto out;
	}
	cat_path = catalog ? g_strdup(catalog) : tool_data_path("data/stars/bsc5_j2000.csv");
	if (umb_star_catalog_load(cat_path, umb_star_columns_of((enum umb_star_format)o.format), o.jyear, o.mag_limit,
				  &cat, &err)) {
		rc = tool_fail_err(CMD, &err);
		goto out;
	}
	umb_q_mul(q_si, o.q_sb, o.q_bi);
	if (umb_star_image_spots(cat, q_si, o.fov_deg, size, size, &spots, &n, &err) || draw(&o, spots, n, &err)) {
		rc = tool_fail_err(CMD, &err);
		goto out;
	}
	if (n)
		umb_fprintf_c(stdout, "%s: %zu stars with V <= %.2f; brightest HR %lld (V %.2f) at x %.3f, y %.3f px\n",
			      out, n, o.mag_limit, (long long)spots[0].id, spots[0].vmag, spots[0].x_px, spots[0].y_px);
	else
		umb_fprintf_c(stdout, "%s: no star with V <= %.2f in the field\n", out, o.mag_limit);
	rc = TOOL_EXIT_OK;
out:
	if (gerr)
		g_error_free(gerr);
	free(spots);
	umb_star_catalog_free(cat);
	g_free(cat_path);
	g_free(q_text);
	g_free(q_sb_text);
	g_free(fov_text);
	g_free(epoch);
	g_free(out);
	g_free(mag_text);
	g_free(psf_text);
	g_free(catalog);
	g_free(fmt_text);
	g_option_context_free(ctx);
	plot_release_caches();
	return rc;
}

#else

int cmd_star_image(int argc, char **argv)
{
	(void)argc;
	(void)argv;
	return tool_fail(CMD, "this umbra was built without cairo (install libcairo2-dev and reconfigure)");
}

#endif
