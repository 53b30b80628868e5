/* Umbra Studio's force-map plots (gui/studio-plot.c), drawn with cairo into memory, no X:
 *
 *   - the same pixels in a comma-decimal locale as in C: GTK applies the user's LC_NUMERIC,
 *     where a plain printf writes the colour bar's and the value axis's ticks as "0,002"
 *     (the known answer is the C-locale image itself, compared byte for byte);
 *   - the title stays readable in a narrow window: never below 12 px type (it was shrunk
 *     down to 9 px), on two lines when one does not fit, every line inside the frame, and
 *     at the frame widths of a window down to Studio's minimum (942 px) nothing of it cut. */
#include <locale.h>
#include <string.h>

#include <cairo.h>
#include <glib.h>

#include "studio-plot.h"
#include "testutil.h"
#include "umbra/table.h"

static struct umb_table *open_table(const char *rel)
{
	char *path = umb_test_src_path(rel);
	struct umb_table *t = NULL;
	struct umb_err err = { 0 };
	if (umb_table_open(path, 0, &t, &err))
		g_error("%s: %s", rel, err.msg);
	g_free(path);
	return t;
}

static int channel_of(const struct umb_table *t, const char *name)
{
	for (size_t i = 0; i < t->n_channels; i++)
		if (!strcmp(t->channels[i].name, name))
			return (int)i;
	g_error("no channel %s", name);
}

static cairo_surface_t *draw(const struct studio_plot *p, int w, int h)
{
	cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
	cairo_t *cr = cairo_create(s);
	studio_plot_draw(p, cr, w, h);
	cairo_destroy(cr);
	cairo_surface_flush(s);
	return s;
}

static void same_pixels(cairo_surface_t *a, cairo_surface_t *b, const char *what)
{
	int h = cairo_image_surface_get_height(a), stride = cairo_image_surface_get_stride(a);
	g_assert_cmpint(stride, ==, cairo_image_surface_get_stride(b));
	const unsigned char *pa = cairo_image_surface_get_data(a), *pb = cairo_image_surface_get_data(b);
	for (int y = 0; y < h; y++)
		if (memcmp(pa + (size_t)y * stride, pb + (size_t)y * stride, (size_t)stride))
			g_error("%s: row %d differs between the C and the comma locale", what, y);
}

/* Kepler's Tx torque (a few 1e-3 m^3: ticks 0.002 apart) as a map with its colour bar and
 * as both line plots, 900 x 560 (the export size) and 420 x 300. */
static void test_locale_pixels(void)
{
	if (!umb_test_comma_locale()) {
		g_test_skip("no comma-decimal locale installed (localedef -i de_DE -f UTF-8 de_DE.UTF-8)");
		return;
	}
	setlocale(LC_ALL, "C");
	struct umb_table *t = open_table("tables/kepler-srp-10deg.utab");
	static const enum studio_plot_kind kinds[] = { STUDIO_PLOT_MAP, STUDIO_PLOT_ALONG_AZ, STUDIO_PLOT_ALONG_EL };
	static const int sizes[][2] = { { STUDIO_PLOT_EXPORT_W, STUDIO_PLOT_EXPORT_H }, { 420, 300 } };
	for (size_t k = 0; k < G_N_ELEMENTS(kinds); k++)
		for (size_t z = 0; z < G_N_ELEMENTS(sizes); z++) {
			struct studio_plot p = { .table = t, .channel = channel_of(t, "Tx"), .kind = kinds[k],
						 .cut_deg = 20, .title = "kepler-srp-10deg.utab" };
			setlocale(LC_ALL, "C");
			cairo_surface_t *c = draw(&p, sizes[z][0], sizes[z][1]);
			g_assert_nonnull(umb_test_comma_locale());
			cairo_surface_t *d = draw(&p, sizes[z][0], sizes[z][1]);
			setlocale(LC_ALL, "C");
			char *what = g_strdup_printf("plot kind %d at %d x %d", (int)kinds[k], sizes[z][0], sizes[z][1]);
			same_pixels(c, d, what);
			g_free(what);
			cairo_surface_destroy(c);
			cairo_surface_destroy(d);
		}
	umb_table_free(t);
}

/* The titles Studio writes (studio_plot_draw), long file names included, laid out for frame
 * widths from a 2,000 px window down to 120 px.  In Studio's narrowest window (942 px) the
 * plot area is 561 px wide: a map's frame 561 - 72 - 120 = 369 px, a line plot's 561 - 72 - 30
 * = 459 px; there, and wider, nothing of these titles is cut. */
static void test_title_narrow(void)
{
	static const struct {
		const char *text;
		double whole_from_px; /* not cut at frames this wide and wider */
	} titles[] = {
		{ "Fx (m^2) over the direction towards the source \u2014 srp table, kepler-srp-10deg.utab", 369 },
		{ "Tz (m^3) along azimuth at elevation -90.0 deg \u2014 drag table at speed_ratio 4, "
		  "nanosat-boom-drag-10deg.utab", 459 },
		{ "area_lit (m^2) along elevation at azimuth 170.0 deg \u2014 area table, cubesat-1u-area-10deg.utab",
		  459 },
		{ "Tx (m^3) over the direction towards the source \u2014 srp table, nanosat-boom-srp-10deg.utab", 369 },
	};
	cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 8, 8);
	cairo_t *cr = cairo_create(s);
	cairo_select_font_face(cr, "Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
	int two = 0;
	for (size_t i = 0; i < G_N_ELEMENTS(titles); i++)
		for (double w = 1800; w >= 120; w -= 1) {
			char lines[2][STUDIO_PLOT_TITLE_MAX];
			double px = 0;
			int n = studio_plot_title_lines(cr, titles[i].text, w, lines, &px);
			g_assert_cmpfloat(px, >=, STUDIO_PLOT_TITLE_MIN_PX);
			g_assert_true(n == 1 || n == 2);
			cairo_set_font_size(cr, px);
			for (int l = 0; l < n; l++) {
				cairo_text_extents_t e;
				cairo_text_extents(cr, lines[l], &e);
				if (e.x_advance > w)
					g_error("'%s' at %g px: line %d '%s' is %g px wide", titles[i].text, w, l, lines[l],
						e.x_advance);
				g_assert_cmpuint(strlen(lines[l]), >, 0);
			}
			int cut = strstr(lines[n - 1], "\u2026") != NULL;
			if (n == 1 && !cut)
				g_assert_cmpstr(lines[0], ==, titles[i].text);
			if (n == 2) {
				two++;
				/* the first line is the title's start, whole words */
				g_assert_true(g_str_has_prefix(titles[i].text, lines[0]));
				char next = titles[i].text[strlen(lines[0])];
				g_assert_true(next == ' ');
				if (!cut) { /* nothing lost: the two lines are the title, less the dash */
					char *joined = g_strconcat(lines[0], " ", lines[1], NULL);
					char *dashed = g_strconcat(lines[0], " \u2014 ", lines[1], NULL);
					if (strcmp(joined, titles[i].text) && strcmp(dashed, titles[i].text))
						g_error("'%s' at %g px: '%s' / '%s'", titles[i].text, w, lines[0], lines[1]);
					g_free(joined);
					g_free(dashed);
				}
			}
			if (w >= titles[i].whole_from_px && cut)
				g_error("'%s' cut at a %g px frame: '%s' / '%s'", titles[i].text, w, lines[0], lines[1]);
		}
	g_assert_cmpint(two, >, 0);
	cairo_destroy(cr);
	cairo_surface_destroy(s);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/studio-plot/locale/same-pixels", test_locale_pixels);
	g_test_add_func("/studio-plot/title/narrow", test_title_narrow);
	return g_test_run();
}
