/* umbra plot: the picture format follows the extension of -o (PNG, SVG and
 * PDF through cairo's own surfaces; anything else refused with exit 2 and
 * nothing written), and a time series gets one panel per unit group.  The
 * panels are counted in the SVG: each is framed by one closed black stroke
 * (the only closed black path a series plot draws). */
#include <glib.h>
#include <glib/gstdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "umbra/star_image.h"
#include "umbra/vecmath.h"

static char *tmpdir;

static char *tpath(const char *name)
{
	return g_build_filename(tmpdir, name, NULL);
}

static gchar *slurp(const char *path, gsize *len)
{
	gchar *b = NULL;
	if (!g_file_get_contents(path, &b, len, NULL))
		g_error("%s was not written", path);
	return b;
}

/* Closed black stroked paths of a cairo SVG: the panel frames. */
static int svg_frames(const char *svg)
{
	int n = 0;
	for (const char *p = strstr(svg, "<path"); p; p = strstr(p + 1, "<path")) {
		const char *end = strstr(p, "/>");
		g_assert_nonnull(end);
		char *el = g_strndup(p, (gsize)(end - p));
		if (strstr(el, "stroke:rgb(0%,0%,0%)") && strstr(el, "fill:none") && strstr(el, " Z"))
			n++;
		g_free(el);
	}
	return n;
}

static void check_magic(const char *path, const char *magic, size_t n)
{
	gsize len;
	gchar *b = slurp(path, &len);
	g_assert_cmpuint(len, >, n);
	if (memcmp(b, magic, n))
		g_error("%s does not start with the expected signature", path);
	g_free(b);
}

static void test_formats(void)
{
	static const char *table = "tables/kepler-srp-10deg.utab";
	char *png = tpath("t.png"), *svg = tpath("t.svg"), *pdf = tpath("t.PDF");
	g_assert_cmpint(umb_test_run(NULL, NULL, "plot", table, "--channel", "Fx", "-o", png, NULL), ==, 0);
	check_magic(png, "\x89PNG\r\n\x1a\n", 8);
	g_assert_cmpint(umb_test_run(NULL, NULL, "plot", table, "--channel", "Fx", "-o", svg, NULL), ==, 0);
	gsize len;
	gchar *b = slurp(svg, &len);
	g_assert_true(g_str_has_prefix(b, "<?xml"));
	g_assert_nonnull(strstr(b, "<svg"));
	g_assert_nonnull(strstr(b, "</svg>"));
	/* the colour map is embedded once, the frame and the colour bar drawn as vectors */
	g_assert_cmpint(svg_frames(b), >=, 2);
	g_free(b);
	g_assert_cmpint(umb_test_run(NULL, NULL, "plot", table, "-o", pdf, NULL), ==, 0);
	check_magic(pdf, "%PDF-", 5);
	b = slurp(pdf, &len);
	g_assert_nonnull(g_strstr_len(b + len - 16, 16, "%%EOF")); /* the trailer */
	g_free(b);
	/* reproducible: SOURCE_DATE_EPOCH is the PDF's date (cairo would stamp
	 * the clock), so the same table gives the same bytes */
	{
		char *pdf2 = tpath("t2.pdf");
		gsize len2;
		gchar *b2;
		g_setenv("SOURCE_DATE_EPOCH", "1700000000", TRUE);
		g_assert_cmpint(umb_test_run(NULL, NULL, "plot", table, "-o", pdf, NULL), ==, 0);
		g_assert_cmpint(umb_test_run(NULL, NULL, "plot", table, "-o", pdf2, NULL), ==, 0);
		g_unsetenv("SOURCE_DATE_EPOCH");
		b = slurp(pdf, &len);
		b2 = slurp(pdf2, &len2);
		g_assert_nonnull(memmem(b, len, "/CreationDate (20231114221320Z)", 31));
		g_assert_true(len == len2 && !memcmp(b, b2, len));
		g_free(b);
		g_free(b2);
		g_unlink(pdf2);
		g_free(pdf2);
	}
	/* unknown or missing extension: exit 2, the reason, nothing written */
	static const char *bad[] = { "t.jpg", "t", "t.png.gz", "dir.svg/t" };
	for (size_t i = 0; i < G_N_ELEMENTS(bad); i++) {
		char *o = tpath(bad[i]), *e = NULL;
		g_assert_cmpint(umb_test_run(NULL, &e, "plot", table, "-o", o, NULL), ==, 2);
		g_assert_nonnull(strstr(e, "unknown picture format"));
		g_assert_false(g_file_test(o, G_FILE_TEST_EXISTS));
		g_free(e);
		g_free(o);
	}
	/* no temporary files left next to the pictures */
	GDir *d = g_dir_open(tmpdir, 0, NULL);
	for (const char *n; (n = g_dir_read_name(d));)
		if (n[0] == '.')
			g_error("temporary file %s left in %s", n, tmpdir);
	g_dir_close(d);
	g_unlink(png);
	g_unlink(svg);
	g_unlink(pdf);
	g_free(png);
	g_free(svg);
	g_free(pdf);
}

/* The colour map's embedded image of a cairo SVG (the one base64 PNG). */
static char *svg_image(const char *svg_path)
{
	gsize len;
	gchar *b = slurp(svg_path, &len);
	char **parts = g_strsplit(b, "data:image/png;base64,", 3);
	g_free(b);
	g_assert_cmpuint(g_strv_length(parts), ==, 2); /* exactly one embedded image */
	size_t n = strspn(parts[1], "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/=");
	g_assert_cmpuint(n, >, 100);
	char *img = g_strndup(parts[1], n);
	g_strfreev(parts);
	return img;
}

/* A table with an extra axis is drawn at --at NAME=VALUE: at a node the
 * colour map is pixel for pixel the one of a table made at that speed ratio
 * alone (it used to ignore the interpolation's refusal and draw
 * uninitialised values); without --at, or with an unknown axis, exit 2
 * naming the axis and nothing written. */
static void test_extra_axis(void)
{
	char *ts = tpath("drag-s.utab"), *t8 = tpath("drag-8.utab"), *a = tpath("s.svg"), *b = tpath("8.svg"),
	     *c = tpath("none.png"), *e = NULL;
	const char *mesh = "meshes/generated/sat.obj";
	g_assert_cmpint(umb_test_run(NULL, NULL, "tables", mesh, "--kind", "drag", "--step-deg", "30", "--speed-ratio",
				     "4:4:12", "--threads", "2", "-q", "-o", ts, NULL), ==, 0);
	g_assert_cmpint(umb_test_run(NULL, NULL, "tables", mesh, "--kind", "drag", "--step-deg", "30", "--speed-ratio",
				     "8", "--threads", "2", "-q", "-o", t8, NULL), ==, 0);
	g_assert_cmpint(umb_test_run(NULL, NULL, "plot", ts, "--channel", "Fx", "--at", "speed_ratio=8", "-o", a,
				     NULL), ==, 0);
	g_assert_cmpint(umb_test_run(NULL, NULL, "plot", t8, "--channel", "Fx", "-o", b, NULL), ==, 0);
	char *ia = svg_image(a), *ib = svg_image(b);
	g_assert_cmpstr(ia, ==, ib);
	g_assert_cmpint(umb_test_run(NULL, &e, "plot", ts, "--channel", "Fx", "-o", c, NULL), ==, 2);
	g_assert_nonnull(strstr(e, "give --at speed_ratio=VALUE"));
	g_free(e);
	e = NULL;
	g_assert_cmpint(umb_test_run(NULL, &e, "plot", ts, "--at", "temp_ratio=1", "-o", c, NULL), ==, 2);
	g_assert_nonnull(strstr(e, "no extra axis 'temp_ratio'"));
	g_free(e);
	e = NULL;
	g_assert_cmpint(umb_test_run(NULL, &e, "plot", ts, "--at", "speed_ratio=13", "-o", c, NULL), ==, 2);
	g_assert_nonnull(strstr(e, "outside the nodes 4 .. 12"));
	g_free(e);
	e = NULL;
	g_assert_cmpint(umb_test_run(NULL, &e, "plot", ts, "--at", "speed_ratio=5", "--at", "speed_ratio=6", "-o", c,
				     NULL), ==, 2);
	g_assert_nonnull(strstr(e, "given twice"));
	g_free(e);
	g_assert_false(g_file_test(c, G_FILE_TEST_EXISTS));
	for (char **p = (char *[]){ ts, t8, a, b, ia, ib, NULL }; *p; p++) {
		if (*p != ia && *p != ib)
			g_unlink(*p);
		g_free(*p);
	}
	g_free(c);
}

static void test_series_panels(void)
{
	char *dir = tpath("sim"), *csv = g_build_filename(dir, "kepler.csv", NULL);
	g_assert_cmpint(umb_test_run(NULL, NULL, "sim", "data/scenarios/kepler-leo-pd.ini", "-o", dir,
				     "--duration", "20", "--quiet", NULL), ==, 0);
	static const struct { const char *y; int panels; } cases[] = {
		{ "rate_b", 1 },                  /* rad/s */
		{ "t_srp_b,t_gg_b", 1 },          /* both N m */
		{ "rate_b,t_srp_b,density", 3 },  /* rad/s, N m, kg/m^3 */
		{ "t_gg_b,q_bi,t_srp_b,albedo", 3 }, /* N m, 1, W/m^2 */
	};
	for (size_t i = 0; i < G_N_ELEMENTS(cases); i++) {
		char *svg = tpath("series.svg");
		g_assert_cmpint(umb_test_run(NULL, NULL, "plot", csv, "--y", cases[i].y, "-o", svg, NULL), ==, 0);
		gchar *b = slurp(svg, NULL);
		if (svg_frames(b) != cases[i].panels)
			g_error("--y %s: %d panels, expected %d", cases[i].y, svg_frames(b), cases[i].panels);
		g_free(b);
		g_unlink(svg);
		g_free(svg);
	}
	/* the PNG of the three-panel case is three panels high */
	char *png = tpath("series.png");
	g_assert_cmpint(umb_test_run(NULL, NULL, "plot", csv, "--y", "rate_b,t_srp_b,density", "-o", png, NULL), ==, 0);
	gsize len;
	guchar *b = (guchar *)slurp(png, &len);
	g_assert_cmpuint(len, >, 24);
	guint32 h = (guint32)b[20] << 24 | (guint32)b[21] << 16 | (guint32)b[22] << 8 | b[23];
	g_assert_cmpuint(h, ==, 50 + 3 * 220 + 2 * 46 + 70);
	g_free(b);
	g_unlink(png);
	g_free(png);
	g_free(csv);
	g_free(dir);
}

/* umbra star-image: the picture (PNG of --size x --size + caption), the count it
 * prints equal to the library's (umbra/star_image.h, tested against a
 * brute-force scan in test-star-tracker), Orion's brightest star Rigel (HR 1713)
 * brightest in the example field; bad options exit 2 naming the option, nothing written. */
static void test_star_image(void)
{
	static const char *q = "0.698720,0.713510,-0.037081,0.036313";
	char *png = tpath("sky/orion.png"), *out = NULL, *err = NULL;
	g_assert_cmpint(umb_test_run(&out, NULL, "star-image", "--q-bi", q, "--fov", "30", "--size", "512",
				     "-o", png, NULL), ==, 0);
	check_magic(png, "\x89PNG\r\n\x1a\n", 8);
	gsize len;
	guchar *b = (guchar *)slurp(png, &len);
	g_assert_cmpuint(len, >, 24);
	unsigned w = (unsigned)b[16] << 24 | b[17] << 16 | b[18] << 8 | b[19];
	unsigned h = (unsigned)b[20] << 24 | b[21] << 16 | b[22] << 8 | b[23];
	g_assert_cmpuint(w, ==, 512);
	g_assert_cmpuint(h, ==, 512 + 58);
	g_free(b);

	/* the same stars as the library finds */
	struct umb_star_catalog *c = NULL;
	struct umb_star_spot *sp = NULL;
	struct umb_err e = { 0 };
	double qq[4];
	size_t n = 0, printed = 0;
	char *cat = umb_test_src_path("data/stars/bsc5_j2000.csv");
	long long hr = 0;
	g_assert_cmpint(umb_test_sscanf_c(q, "%lf,%lf,%lf,%lf", &qq[0], &qq[1], &qq[2], &qq[3]), ==, 4);
	umb_q_normalize(qq);
	g_assert_cmpint(umb_star_catalog_load(cat, umb_star_columns_of(UMB_STARS_BSC5), 2000.0, 6.5, &c, &e), ==, 0);
	g_assert_cmpint(umb_star_image_spots(c, qq, 30, 512, 512, &sp, &n, &e), ==, 0);
	const char *p = strstr(out, ": ");
	g_assert_nonnull(p);
	g_assert_cmpint(umb_test_sscanf_c(p, ": %zu stars with V <= 6.50; brightest HR %lld", &printed, &hr), ==, 2);
	g_assert_cmpuint(printed, ==, n);
	g_assert_cmpuint(n, >, 100);
	g_assert_cmpint(hr, ==, 1713);
	g_assert_cmpint(sp[0].id, ==, 1713);
	free(sp);
	umb_star_catalog_free(c);
	g_free(cat);
	g_free(out);

	/* an SVG too, and an epoch (proper motion) */
	char *svg = tpath("sky.svg");
	g_assert_cmpint(umb_test_run(NULL, NULL, "star-image", "--q-bi", q, "--fov", "12", "--epoch",
				     "2030-06-01T00:00:00", "--labels", "3", "-o", svg, NULL), ==, 0);
	check_magic(svg, "<?xml", 5);

	/* bad input: exit 2, the option named, nothing written */
	static const char *bad[][8] = {
		{ "--fov", "0", "--q-bi", "1,0,0,0", NULL },
		{ "--fov", "20", "--q-bi", "1,1,0,0", NULL },
		{ "--fov", "20", "--q-bi", "1,0,0", NULL },
		{ "--fov", "20", "--q-bi", "1,0,0,0", "--size", "10", NULL },
		{ "--fov", "20", "--q-bi", "1,0,0,0", "--psf-sigma", "0", NULL },
		{ "--fov", "20", "--q-bi", "1,0,0,0", "--epoch", "2026-13-01T00:00:00", NULL },
		{ "--fov", "20", "--q-bi", "1,0,0,0", "--catalog", "/nonexistent/stars.csv", NULL },
		{ "--fov", "20", "--q-bi", "1,0,0,0", "--catalog-format", "tycho", NULL },
	};
	static const char *named[] = { "--fov", "--q-bi", "--q-bi", "--size", "--psf-sigma", "--epoch",
				       "/nonexistent/stars.csv", "--catalog-format" };
	char *never = tpath("never.png");
	for (size_t k = 0; k < G_N_ELEMENTS(bad); k++) {
		const char *args[16] = { "star-image" };
		int a = 1;
		for (int i = 0; bad[k][i]; i++)
			args[a++] = bad[k][i];
		args[a++] = "-o";
		args[a++] = never;
		args[a] = NULL;
		g_assert_cmpint(umb_test_run_argv(NULL, &err, args), ==, 2);
		if (!strstr(err, named[k]))
			g_error("case %zu: '%s' not named in: %s", k, named[k], err);
		g_assert_false(g_file_test(never, G_FILE_TEST_EXISTS));
		g_free(err);
	}
	char *bmp = tpath("sky.bmp");
	g_assert_cmpint(umb_test_run(NULL, &err, "star-image", "--q-bi", q, "--fov", "20", "-o", bmp, NULL), ==, 2);
	g_assert_nonnull(strstr(err, "unknown picture format"));
	g_assert_false(g_file_test(bmp, G_FILE_TEST_EXISTS));
	g_free(err);
	g_free(bmp);
	g_free(never);
	g_free(svg);
	g_free(png);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	tmpdir = g_dir_make_tmp("umbra-plot-XXXXXX", NULL);
	g_test_add_func("/plot/formats", test_formats);
	g_test_add_func("/plot/table-extra-axis", test_extra_axis);
	g_test_add_func("/plot/series/panels", test_series_panels);
	g_test_add_func("/plot/star-image", test_star_image);
	int rc = g_test_run();
	umb_test_rm_rf(tmpdir);
	return rc;
}
