/* umbra albedo: world maps of reflectivity (render) and the animation of
 * the averaging (frames), drawn with the plot helpers (cairo).
 *
 * Equirectangular map, cells as pixels (nearest-neighbour scaling, so a
 * cell is a crisp rectangle in PNG, SVG and PDF alike), cells without data
 * light grey, a 30-degree graticule, longitude/latitude axes, a colour bar
 * 0..1 and a title line.  No coastlines (no coastline data is shipped).
 * Frames are PNG files frame-NNNN.png; with libwebp an animated WebP of
 * the same frames as well (averaging.webp).  All files atomic. */
#include "umbra-config.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <glib.h>

#include "albedo_tool.h"
#include "plot.h"
#include "tool.h"
#include "umbra/atomic_file.h"
#include "umbra/cnum.h"

#if UMBRA_HAVE_CAIRO
#include <cairo.h>
#if UMBRA_HAVE_WEBP
#include <webp/encode.h>
#include <webp/mux.h>
#endif

#define MAP_W 1000
#define MAP_H 500
#define FRAME_MS 500

/* values (n_lat x n_lon, row 0 south; NaN: no data) as a world map */
static void draw_map(cairo_t *cr, const double *v, size_t n_lat, size_t n_lon, const char *title,
		     const char *subtitle, const char *bar_label)
{
	struct plot_frame f = { 80, 50, 720, 360, -180, 180, -90, 90 };
	double xt[16], yt[16];
	cairo_set_source_rgb(cr, 1, 1, 1);
	cairo_paint(cr);
	cairo_surface_t *img = cairo_image_surface_create(CAIRO_FORMAT_RGB24, (int)n_lon, (int)n_lat);
	unsigned char *px = cairo_image_surface_get_data(img);
	int stride = cairo_image_surface_get_stride(img);
	cairo_surface_flush(img);
	for (size_t i = 0; i < n_lat; i++)
		for (size_t j = 0; j < n_lon; j++) {
			double rgb[3] = { 0.82, 0.82, 0.82 }, x = v[i * n_lon + j];
			if (!isnan(x))
				plot_colormap(x, 0, rgb);
			uint32_t c = (uint32_t)lround(rgb[0] * 255) << 16 | (uint32_t)lround(rgb[1] * 255) << 8 |
				     (uint32_t)lround(rgb[2] * 255);
			memcpy(px + (size_t)(n_lat - 1 - i) * (size_t)stride + 4 * j, &c, 4);
		}
	cairo_surface_mark_dirty(img);
	cairo_save(cr);
	cairo_rectangle(cr, f.x0, f.y0, f.w, f.h);
	cairo_clip(cr);
	cairo_translate(cr, f.x0, f.y0);
	cairo_scale(cr, f.w / (double)n_lon, f.h / (double)n_lat);
	cairo_set_source_surface(cr, img, 0, 0);
	cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
	cairo_paint(cr);
	cairo_restore(cr);
	cairo_surface_destroy(img);
	/* graticule every 30 deg */
	cairo_save(cr);
	cairo_set_source_rgba(cr, 1, 1, 1, 0.7);
	cairo_set_line_width(cr, 0.8);
	for (int lo = -150; lo <= 150; lo += 30) {
		cairo_move_to(cr, floor(plot_px(&f, lo)) + 0.5, f.y0);
		cairo_line_to(cr, floor(plot_px(&f, lo)) + 0.5, f.y0 + f.h);
	}
	for (int la = -60; la <= 60; la += 30) {
		cairo_move_to(cr, f.x0, floor(plot_py(&f, la)) + 0.5);
		cairo_line_to(cr, f.x0 + f.w, floor(plot_py(&f, la)) + 0.5);
	}
	cairo_stroke(cr);
	cairo_restore(cr);
	int nx = 0, ny = 0;
	for (int lo = -180; lo <= 180; lo += 60)
		xt[nx++] = lo;
	for (int la = -90; la <= 90; la += 30)
		yt[ny++] = la;
	plot_axes(cr, &f, "longitude (deg)", "latitude (deg)", xt, nx, yt, ny);
	plot_colorbar(cr, f.x0 + f.w + 30, f.y0, 20, f.h, 0.0, 1.0, 0, bar_label);
	cairo_set_source_rgb(cr, 0, 0, 0);
	plot_text_centered(cr, f.x0 + f.w / 2, 24, 15, title);
	if (subtitle)
		plot_text_centered(cr, f.x0 + f.w / 2, f.y0 + f.h + 66, 12, subtitle);
	/* no-data key */
	cairo_set_source_rgb(cr, 0.82, 0.82, 0.82);
	cairo_rectangle(cr, f.x0 + f.w + 30, f.y0 + f.h + 30, 20, 12);
	cairo_fill(cr);
	cairo_set_source_rgb(cr, 0, 0, 0);
	cairo_move_to(cr, f.x0 + f.w + 56, f.y0 + f.h + 41);
	cairo_set_font_size(cr, 11);
	cairo_show_text(cr, "no data");
}

int albedo_render(int argc, char **argv)
{
	const char *CMD = "albedo render";
	gchar *out = NULL, *what = NULL;
	GOptionEntry entries[] = {
		{ "output", 'o', 0, G_OPTION_ARG_FILENAME, &out, "Picture to write (.png, .svg, .pdf)", "FILE" },
		{ "field", 0, 0, G_OPTION_ARG_STRING, &what, "mean (default), std or filled (filled cells "
		  "grey)", "NAME" },
		{ NULL },
	};
	GOptionContext *ctx = g_option_context_new("MAP - draw an albedo map as a world map");
	tool_options_add(ctx, entries);
	g_option_context_set_description(ctx,
		"MAP: an albedo map (.ualb) or a CSV grid.  Equirectangular world map, colour bar\n"
		"0..1, 30-degree graticule.  Outputs are written atomically, their folder created.\n"
		"Units: reflectivity fraction; longitude and latitude deg.\n"
		"Exit status: 0 written, 2 bad input or usage (nothing written).\n"
		"Example: umbra albedo render data/albedo/Earth_ALB_2018_CERES_All_5x5.csv -o out/ceres.png");
	GError *gerr = NULL;
	struct umb_err err = { 0 };
	struct umb_albedo_grid *g = NULL;
	double *v = NULL;
	int rc = TOOL_EXIT_USAGE, field = 0;
	if (!g_option_context_parse(ctx, &argc, &argv, &gerr)) {
		tool_fail(CMD, "%s", gerr->message);
		g_error_free(gerr);
		goto out;
	}
	if (argc != 2 || !out) {
		tool_fail(CMD, "expected one MAP and -o FILE (see --help)");
		goto out;
	}
	if (what && strcmp(what, "mean") && strcmp(what, "std") && strcmp(what, "filled")) {
		tool_fail(CMD, "--field %s: not one of mean, std, filled", what);
		goto out;
	}
	field = !what || !strcmp(what, "mean") ? 0 : !strcmp(what, "std") ? 1 : 2;
	if (albedo_tool_load(CMD, argv[1], &g))
		goto out;
	size_t n = g->n_lat * g->n_lon;
	v = g_new(double, n);
	for (size_t k = 0; k < n; k++)
		v[k] = field == 1 ? g->std[k] : (field == 2 && g->flag[k]) ? NAN : g->mean[k];
	const char *base = strrchr(argv[1], '/');
	char title[256], sub[256];
	snprintf(title, sizeof title, "%s: %s", base ? base + 1 : argv[1],
		 field == 1 ? "standard deviation of the reflectivity" : "reflectivity");
	const char *files = umb_albedo_grid_prov(g, "files");
	umb_snprintf_c(sub, sizeof sub, "%zu x %zu cells (%.4g x %.4g deg)%s%s%s", g->n_lat, g->n_lon,
		       180.0 / g->n_lat, 360.0 / g->n_lon, files ? ", mean of " : "",
		       files ? files : "", files ? " daily files" : "");
	struct plot_out po;
	if (plot_out_open(&po, out, MAP_W, MAP_H, &err)) {
		tool_fail(CMD, "%s", err.msg);
		goto out;
	}
	cairo_t *cr = cairo_create(po.s);
	draw_map(cr, v, g->n_lat, g->n_lon, title, sub, field == 1 ? "std (fraction)" : "reflectivity");
	cairo_destroy(cr);
	if (plot_out_close(&po, 1, &err)) {
		tool_fail(CMD, "%s", err.msg);
		goto out;
	}
	rc = TOOL_EXIT_OK;
out:
	plot_release_caches();
	g_free(v);
	umb_albedo_grid_free(g);
	g_option_context_free(ctx);
	g_free(out);
	g_free(what);
	return rc;
}

static cairo_status_t sink(void *closure, const unsigned char *data, unsigned int len)
{
	return fwrite(data, 1, len, closure) == len ? CAIRO_STATUS_SUCCESS : CAIRO_STATUS_WRITE_ERROR;
}

int albedo_frames_begin(const char *cmd, const char *dir, size_t n_lat, size_t n_lon,
			struct albedo_frames *fr)
{
	memset(fr, 0, sizeof *fr);
	if (g_mkdir_with_parents(dir, 0777))
		return tool_fail(cmd, "--frames %s: cannot create the folder", dir);
	fr->dir = g_strdup(dir);
	fr->n_lat = n_lat;
	fr->n_lon = n_lon;
	fr->mean = g_new(double, n_lat * n_lon);
	fr->w = MAP_W;
	fr->h = MAP_H;
#if UMBRA_HAVE_WEBP
	WebPAnimEncoderOptions ao;
	if (WebPAnimEncoderOptionsInit(&ao)) {
		ao.anim_params.loop_count = 0;
		ao.allow_mixed = 0;
		fr->anim = WebPAnimEncoderNew(MAP_W, MAP_H, &ao);
	}
#endif
	return 0;
}

int albedo_frames_add(const char *cmd, struct albedo_frames *fr,
		      const struct umb_albedo_average *avg, const char *label, int index, int total)
{
	struct umb_err err = { 0 };
	struct umb_atomic_file af = { 0 };
	char title[256], sub[128];
	umb_albedo_average_mean(avg, fr->mean);
	snprintf(title, sizeof title, "Running mean reflectivity after file %d of %d (%s)", index,
		 total, label);
	snprintf(sub, sizeof sub, "%zu x %zu cells; grey: not observed yet (filled only in the map)",
		 fr->n_lat, fr->n_lon);
	cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, MAP_W, MAP_H);
	cairo_t *cr = cairo_create(s);
	draw_map(cr, fr->mean, fr->n_lat, fr->n_lon, title, sub, "reflectivity");
	cairo_destroy(cr);
	cairo_surface_flush(s);
	char name[32];
	snprintf(name, sizeof name, "frame-%04d.png", index);
	char *path = g_build_filename(fr->dir, name, NULL);
	int rc = 0;
	if (umb_atomic_open(&af, path, &err) ||
	    cairo_surface_write_to_png_stream(s, sink, af.f) != CAIRO_STATUS_SUCCESS ||
	    umb_atomic_commit(&af, &err)) {
		umb_atomic_discard(&af);
		rc = tool_fail(cmd, "%s: %s", path, err.msg[0] ? err.msg : "cannot write the frame");
	} else {
		fr->n_written++;
	}
#if UMBRA_HAVE_WEBP
	if (!rc && fr->anim) {
		WebPConfig cfg;
		WebPPicture pic;
		if (WebPConfigInit(&cfg) && WebPPictureInit(&pic)) {
			cfg.lossless = 1;
			cfg.method = 0;
			pic.width = MAP_W;
			pic.height = MAP_H;
			pic.use_argb = 1;
			if (WebPPictureImportBGRX(&pic, cairo_image_surface_get_data(s),
						  cairo_image_surface_get_stride(s)))
				WebPAnimEncoderAdd(fr->anim, &pic, (index - 1) * FRAME_MS, &cfg);
			WebPPictureFree(&pic);
		}
	}
#endif
	cairo_surface_destroy(s);
	g_free(path);
	return rc;
}

int albedo_frames_end(struct albedo_frames *fr, int commit)
{
	int rc = 0;
	if (!fr->dir)
		return 0;
#if UMBRA_HAVE_WEBP
	if (fr->anim) {
		WebPData data;
		WebPDataInit(&data);
		if (commit && fr->n_written &&
		    WebPAnimEncoderAdd(fr->anim, NULL, fr->n_written * FRAME_MS, NULL) &&
		    WebPAnimEncoderAssemble(fr->anim, &data)) {
			struct umb_err err = { 0 };
			char *path = g_build_filename(fr->dir, "averaging.webp", NULL);
			if (umb_atomic_write(path, data.bytes, data.size, &err))
				rc = tool_fail("albedo average", "%s", err.msg);
			else
				fr->anim_written = 1;
			g_free(path);
		}
		WebPDataClear(&data);
		WebPAnimEncoderDelete(fr->anim);
		fr->anim = NULL;
	}
#endif
	(void)commit;
	plot_release_caches();
	g_free(fr->dir);
	g_free(fr->mean);
	fr->dir = NULL;
	fr->mean = NULL;
	return rc;
}

#else /* no cairo */

int albedo_render(int argc, char **argv)
{
	(void)argc;
	(void)argv;
	return tool_fail("albedo render", "this umbra was built without cairo");
}

int albedo_frames_begin(const char *cmd, const char *dir, size_t n_lat, size_t n_lon,
			struct albedo_frames *fr)
{
	(void)dir;
	(void)n_lat;
	(void)n_lon;
	memset(fr, 0, sizeof *fr);
	return tool_fail(cmd, "--frames: this umbra was built without cairo");
}

int albedo_frames_add(const char *cmd, struct albedo_frames *fr,
		      const struct umb_albedo_average *avg, const char *label, int index, int total)
{
	(void)cmd, (void)fr, (void)avg, (void)label, (void)index, (void)total;
	return 0;
}

int albedo_frames_end(struct albedo_frames *fr, int commit)
{
	(void)fr;
	(void)commit;
	return 0;
}
#endif
