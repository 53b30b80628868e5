/* Umbra Studio: camera, panel layout and HUD of the 3D view (see studio-view.h). */
#include "studio-view.h"
#include "studio-num.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "umbra/render.h"
#include "umbra/render_marks.h"
#include "umbra/vecmath.h"

#define LEGEND_PX 40   /* band at the bottom of the view for the legend */
#define TITLE_PX 26    /* band at the top of every six-direction panel */

/* ---- colours ---- */

static const uint8_t palette[10][3] = {
	{ 78, 121, 167 }, { 242, 142, 43 }, { 89, 161, 79 }, { 225, 87, 89 }, { 118, 183, 178 },
	{ 237, 201, 72 }, { 176, 122, 161 }, { 255, 157, 167 }, { 156, 117, 95 }, { 186, 176, 172 },
};

void studio_material_color(size_t i, uint8_t rgb[3])
{
	memcpy(rgb, palette[i % 10], 3);
}

void studio_litfrac_color(double t, uint8_t rgb[3])
{
	/* dark purple (0, shadowed) .. teal .. yellow (1, fully lit) */
	static const double c[5][3] = {
		{ 68, 1, 84 }, { 59, 82, 139 }, { 33, 145, 140 }, { 94, 201, 98 }, { 253, 231, 37 },
	};
	t = t < 0 ? 0 : t > 1 ? 1 : t;
	double s = t * 4;
	int i = (int)s;
	if (i > 3)
		i = 3;
	double f = s - i;
	for (int k = 0; k < 3; k++)
		rgb[k] = (uint8_t)lround(c[i][k] + f * (c[i + 1][k] - c[i][k]));
}

/* ---- camera ---- */

/* Zoom so that the model's projection fills `fill` of a w x h viewport
 * (orthographic: the camera shows radius_m / zoom over half the shorter side). */
static void camera_fit_extent(struct umb_gl_camera *cam, const struct umb_mesh *m, int w, int h,
			      double fill)
{
	double right[3], mx = 0, my = 0;
	right[0] = cam->up[1] * cam->eye_dir[2] - cam->up[2] * cam->eye_dir[1];
	right[1] = cam->up[2] * cam->eye_dir[0] - cam->up[0] * cam->eye_dir[2];
	right[2] = cam->up[0] * cam->eye_dir[1] - cam->up[1] * cam->eye_dir[0];
	for (size_t i = 0; i < m->n_vertices; i++) {
		const double *v = &m->vertices[3 * i];
		double d[3] = { v[0] - cam->target[0], v[1] - cam->target[1], v[2] - cam->target[2] };
		mx = fmax(mx, fabs(d[0] * right[0] + d[1] * right[1] + d[2] * right[2]));
		my = fmax(my, fabs(d[0] * cam->up[0] + d[1] * cam->up[1] + d[2] * cam->up[2]));
	}
	if (w < 1 || h < 1 || (mx <= 0 && my <= 0))
		return;
	double s = w < h ? w : h, z = 1e9;
	if (mx > 0)
		z = fmin(z, fill * cam->radius_m * w / (s * mx));
	if (my > 0)
		z = fmin(z, fill * cam->radius_m * h / (s * my));
	cam->zoom = z;
}


void studio_view_camera_from(StudioWindow *w, const double eye[3], const double *up)
{
	if (!w->doc)
		return;
	int r[4];
	umb_gl_camera_fit(&w->cam, w->doc->mesh, eye, up);
	w->cam.zoom = 0.92;
	studio_view_rect(w, gtk_widget_get_allocated_width(w->glarea), gtk_widget_get_allocated_height(w->glarea), -1, r);
	if (r[2] > 10 && r[3] > 10)
		camera_fit_extent(&w->cam, w->doc->mesh, r[2], r[3], 0.85);
}

void studio_view_camera_iso(StudioWindow *w)
{
	static const double iso[3] = { 1.0, 0.8, 0.6 };
	studio_view_camera_from(w, iso, NULL);
}

static void rotate_about(double v[3], const double axis[3], double a)
{
	/* Rodrigues' rotation of v about the unit axis by angle a (rad) */
	double c = cos(a), s = sin(a), k[3] = { axis[0], axis[1], axis[2] };
	double kv = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
	double x[3] = { k[1] * v[2] - k[2] * v[1], k[2] * v[0] - k[0] * v[2], k[0] * v[1] - k[1] * v[0] };
	for (int i = 0; i < 3; i++)
		v[i] = v[i] * c + x[i] * s + k[i] * kv * (1 - c);
}

static void normalize3(double v[3])
{
	double n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
	if (n > 0)
		v[0] /= n, v[1] /= n, v[2] /= n;
}

static void cross3(const double a[3], const double b[3], double c[3])
{
	c[0] = a[1] * b[2] - a[2] * b[1];
	c[1] = a[2] * b[0] - a[0] * b[2];
	c[2] = a[0] * b[1] - a[1] * b[0];
}

void studio_view_camera_orbit(StudioWindow *w, double dx, double dy)
{
	struct umb_gl_camera *c = &w->cam;
	double right[3];
	cross3(c->up, c->eye_dir, right);
	normalize3(right);
	rotate_about(c->eye_dir, c->up, -dx * 0.008);
	cross3(c->up, c->eye_dir, right);
	normalize3(right);
	rotate_about(c->eye_dir, right, -dy * 0.008);
	rotate_about(c->up, right, -dy * 0.008);
	normalize3(c->eye_dir);
	/* re-orthogonalise up */
	double d = c->up[0] * c->eye_dir[0] + c->up[1] * c->eye_dir[1] + c->up[2] * c->eye_dir[2];
	for (int i = 0; i < 3; i++)
		c->up[i] -= d * c->eye_dir[i];
	normalize3(c->up);
}

void studio_view_camera_pan(StudioWindow *w, double dx, double dy, double view_px)
{
	struct umb_gl_camera *c = &w->cam;
	double right[3];
	cross3(c->up, c->eye_dir, right);
	normalize3(right);
	double mpp = 2 * c->radius_m / (c->zoom * (view_px > 1 ? view_px : 1));
	for (int i = 0; i < 3; i++)
		c->target[i] -= (dx * right[i] - dy * c->up[i]) * mpp;
}

/* ---- layout of the view (widget pixels, origin top-left) ---- */

int studio_view_has_legend(enum studio_mode m)
{
	return m != STUDIO_MODE_SHADED && m != STUDIO_MODE_WIREFRAME;
}

/* Rectangle {x, y, w, h} (top-left origin) where panel k is drawn; k = -1 for
 * the single view. */
void studio_view_rect(StudioWindow *w, int W, int H, int k, int r[4])
{
	int lh = studio_view_has_legend(w->mode) ? LEGEND_PX : 0;
	if (w->mode != STUDIO_MODE_SIX || k < 0) {
		r[0] = 0, r[1] = 0, r[2] = W, r[3] = H - lh;
		return;
	}
	int vp[4];
	umb_gl_grid_cell(W, H - lh, 3, 2, k, vp);
	/* GL origin over the area above the legend band -> top-left origin */
	int top = (H - lh) - vp[1] - vp[3];
	r[0] = vp[0] + 3;
	r[1] = top + TITLE_PX;
	r[2] = vp[2] - 6;
	r[3] = vp[3] - TITLE_PX - 3;
}

void studio_view_panel_camera(StudioWindow *w, int k, struct umb_gl_camera *cam)
{
	if (w->mode == STUDIO_MODE_SIX && k >= 0) {
		/* one oblique camera for the six panels, as in umbra check --png: faces
		 * turned away from a panel's light show too (HPS Fig. 4); one scale:
		 * the fit of the smallest panel, corrected for each panel's size */
		int W = gtk_widget_get_allocated_width(w->glarea);
		int H = gtk_widget_get_allocated_height(w->glarea);
		double eye[3], px_m = INFINITY;
		int r[4];
		umb_render_six_eye(NULL, eye);
		umb_gl_camera_fit(cam, w->doc->mesh, eye, NULL);
		for (int j = 0; j < 6; j++) {
			struct umb_gl_camera c = *cam;
			studio_view_rect(w, W, H, j, r);
			camera_fit_extent(&c, w->doc->mesh, r[2], r[3], 0.8);
			double s = umb_render_px_per_m(&c, r[2], r[3]);
			if (s > 0 && s < px_m)
				px_m = s;
		}
		studio_view_rect(w, W, H, k, r);
		double s = umb_render_px_per_m(cam, r[2], r[3]);
		if (isfinite(px_m) && s > 0)
			cam->zoom *= px_m / s;
	} else {
		*cam = w->cam;
	}
}

/* Light arrow (upper-right), scale bar (lower-right) and the orientation
 * suspects outlined and numbered in six-view panel k, drawn by the same
 * code as the check images of the command line (umbra/render_marks.h). */
static void six_marks(StudioWindow *w, cairo_t *cr, int k, const int r[4],
		      const struct umb_gl_camera *cam)
{
	struct studio_doc *d = w->doc;
	double rad = fmax(14, 0.085 * fmin(r[2], r[3]));
	umb_render_mark_light(cr, cam, umb_six_dirs[k], r[0] + r[2] - rad - 8, r[1] + rad + 6, rad,
			      1.2);
	umb_render_mark_scale(cr, cam, r, r[0] + r[2] - 8, r[1] + r[3] - 6, 0.25 * r[2], 11, 1.2);
	if (d->checked && d->orient.n_suspects) {
		size_t n = d->orient.n_suspects, *f = g_new(size_t, n);
		for (size_t i = 0; i < n; i++)
			f[i] = d->orient.suspects[i].facet;
		/* tags above the centroids: the probe pixel of a facet stays its colour */
		umb_render_mark_facets(cr, cam, r, d->mesh, f, n, NULL, 40, 13, 10, 1.0);
		g_free(f);
	}
}

/* ---- HUD: titles, legends and axis labels drawn with cairo over the GL view ---- */

static void hud_text(cairo_t *cr, double x, double y, const char *s, int bold, double size)
{
	cairo_select_font_face(cr, "Sans", CAIRO_FONT_SLANT_NORMAL,
			       bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
	cairo_set_font_size(cr, size);
	cairo_move_to(cr, x, y);
	cairo_show_text(cr, s);
}

static double hud_width(cairo_t *cr, const char *s)
{
	cairo_text_extents_t e;
	cairo_text_extents(cr, s, &e);
	return e.x_advance;
}

static double swatch(cairo_t *cr, double x, double y, const uint8_t rgb[3], const char *label)
{
	cairo_set_source_rgb(cr, rgb[0] / 255.0, rgb[1] / 255.0, rgb[2] / 255.0);
	cairo_rectangle(cr, x, y - 11, 16, 14);
	cairo_fill_preserve(cr);
	cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
	cairo_set_line_width(cr, 1);
	cairo_stroke(cr);
	cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
	hud_text(cr, x + 21, y, label, 0, 12);
	return x + 21 + hud_width(cr, label) + 18;
}

typedef void (*ramp_fn)(double t, uint8_t rgb[3]);

static void lit_ramp(double t, uint8_t rgb[3]) { umb_gl_illum_color(UMB_FACET_LIT, t, rgb); }
static void ndotv_ramp(double t, uint8_t rgb[3]) { umb_gl_ndotv_color(2 * t - 1, rgb); }

static double colour_bar(cairo_t *cr, double x, double y, ramp_fn f, const char *lo,
			 const char *title, const char *hi)
{
	cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
	hud_text(cr, x, y, title, 0, 12);
	x += hud_width(cr, title) + 8;
	hud_text(cr, x, y, lo, 0, 11);
	x += hud_width(cr, lo) + 4;
	for (int i = 0; i < 120; i++) {
		uint8_t rgb[3];
		f((i + 0.5) / 120, rgb);
		cairo_set_source_rgb(cr, rgb[0] / 255.0, rgb[1] / 255.0, rgb[2] / 255.0);
		cairo_rectangle(cr, x + i, y - 11, 1.5, 14);
		cairo_fill(cr);
	}
	cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
	cairo_rectangle(cr, x + 0.5, y - 10.5, 120, 14);
	cairo_stroke(cr);
	x += 124;
	cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
	hud_text(cr, x, y, hi, 0, 11);
	return x + hud_width(cr, hi) + 18;
}

static void triad_labels(StudioWindow *w, cairo_t *cr, int H, const struct umb_gl_camera *cam,
			 const int r[4])
{
	static const char *const name[3] = { "X", "Y", "Z" };
	static const double col[3][3] = { { 0.75, 0.08, 0.08 }, { 0.05, 0.55, 0.1 }, { 0.1, 0.25, 0.8 } };
	struct umb_gl_style st;
	umb_gl_style_default(&st);
	int vp[4];
	struct umb_gl_camera tc;
	umb_gl_triad_layout(cam, &st, r[0], H - r[1] - r[3], r[2], r[3], vp, &tc);
	for (int a = 0; a < 3; a++) {
		double e[3] = { 0, 0, 0 }, px[2];
		e[a] = 1.22;
		if (!umb_gl_project(&tc, vp[2], vp[3], e, px))
			continue;
		cairo_set_source_rgb(cr, col[a][0], col[a][1], col[a][2]);
		hud_text(cr, vp[0] + px[0] - 4, (H - vp[1] - vp[3]) + px[1] + 5, name[a], 1, 12);
	}
}

void studio_view_scale_bar(StudioWindow *w, const int r[4], double *len_m, double *len_px)
{
	/* orthographic: radius_m / zoom over half the shorter side */
	double side = r[2] < r[3] ? r[2] : r[3];
	double mpp = 2 * w->cam.radius_m / (w->cam.zoom * (side > 1 ? side : 1));
	/* the 1-2-5 length closest below a fifth of the view's width */
	double target = 0.2 * r[2] * mpp, p = pow(10, floor(log10(target))), best = p;
	for (int i = 0; i < 3; i++) {
		static const double f[3] = { 1, 2, 5 };
		if (f[i] * p <= target)
			best = f[i] * p;
	}
	*len_m = best;
	*len_px = best / mpp;
}

static void scale_bar(StudioWindow *w, cairo_t *cr, const int r[4])
{
	double len_m, px;
	studio_view_scale_bar(w, r, &len_m, &px);
	if (!(px > 4) || !isfinite(px))
		return;
	double x1 = r[0] + r[2] - 24.5, x0 = x1 - px, y = r[1] + r[3] - 16.5;
	cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
	cairo_set_line_width(cr, 2);
	cairo_move_to(cr, x0, y - 5);
	cairo_line_to(cr, x0, y);
	cairo_line_to(cr, x1, y);
	cairo_line_to(cr, x1, y - 5);
	cairo_stroke(cr);
	char buf[48];
	studio_snprintf(buf, sizeof buf, "%g m", len_m);
	hud_text(cr, (x0 + x1) / 2 - hud_width(cr, buf) / 2, y - 6, buf, 0, 11);
}

gboolean studio_view_hud_draw(GtkWidget *hud, cairo_t *cr, StudioWindow *w)
{
	int W = gtk_widget_get_allocated_width(hud), H = gtk_widget_get_allocated_height(hud);
	struct studio_doc *d = w->doc;
	if (w->gl_error)
		return FALSE;
	if (!d) {
		cairo_set_source_rgb(cr, 0.45, 0.45, 0.45);
		hud_text(cr, W / 2.0 - 190, H / 2.0, "Open a mesh: Ctrl+O, drag a file here, or umbra-studio MESH", 0, 14);
		return FALSE;
	}
	static const char *pname[6] = { "+X", "−X", "+Y", "−Y", "+Z", "−Z" };
	char buf[256];
	if (w->mode == STUDIO_MODE_SIX) {
		for (int k = 0; k < 6; k++) {
			int r[4];
			studio_view_rect(w, W, H, k, r);
			const struct umb_illum_summary *s = &d->six_sum[k];
			cairo_save(cr);
			cairo_rectangle(cr, r[0], r[1] - TITLE_PX, r[2], TITLE_PX);
			cairo_clip(cr);
			/* the longest title and form of the counts that fit the panel (the
			 * count of back facets ran out of the panel on HST at 1280 px):
			 * "Sun from +X" or "+X", then the counts long, short or shortest */
			static const char *const heads[] = { "Sun from %s", "%s" };
			static const char *const forms[] = { "lit %zu · shadowed %zu · back %zu",
							     "lit %zu · shad. %zu · back %zu", "L %zu · S %zu · B %zu" };
			char head[32];
			double x = 0;
			for (size_t h = 0; h < G_N_ELEMENTS(heads); h++) {
				snprintf(head, sizeof head, heads[h], pname[k]);
				cairo_select_font_face(cr, "Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
				cairo_set_font_size(cr, 13);
				x = r[0] + 6 + hud_width(cr, head) + 10;
				cairo_select_font_face(cr, "Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
				cairo_set_font_size(cr, 11);
				int fits = 0;
				for (size_t f = 0; f < G_N_ELEMENTS(forms) && !fits; f++) {
					snprintf(buf, sizeof buf, forms[f], s->lit, s->shadowed, s->back);
					fits = x + hud_width(cr, buf) <= r[0] + r[2] - 4;
				}
				if (fits)
					break;
			}
			cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
			hud_text(cr, r[0] + 6, r[1] - 8, head, 1, 13);
			cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
			hud_text(cr, x, r[1] - 8, buf, 0, 11);
			cairo_restore(cr);
			cairo_set_source_rgb(cr, 0.8, 0.8, 0.8);
			cairo_set_line_width(cr, 1);
			cairo_rectangle(cr, r[0] - 2.5, r[1] - TITLE_PX + 2.5, r[2] + 5, r[3] + TITLE_PX - 2);
			cairo_stroke(cr);
			struct umb_gl_camera cam;
			studio_view_panel_camera(w, k, &cam);
			triad_labels(w, cr, H, &cam, r);
			six_marks(w, cr, k, r, &cam);
		}
	} else {
		int r[4];
		studio_view_rect(w, W, H, -1, r);
		triad_labels(w, cr, H, &w->cam, r);
		scale_bar(w, cr, r);
		/* body-frame origin and the default torque reference point */
		static const double origin[3] = { 0, 0, 0 };
		double px[2], *ref = w->ref_m;
		int cov = w->ref_cov;
		if (umb_gl_project(&w->cam, r[2], r[3], origin, px)) {
			double x = r[0] + px[0], y = r[1] + px[1];
			cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
			cairo_set_line_width(cr, 1.5);
			cairo_move_to(cr, x - 7, y);
			cairo_line_to(cr, x + 7, y);
			cairo_move_to(cr, x, y - 7);
			cairo_line_to(cr, x, y + 7);
			cairo_stroke(cr);
			hud_text(cr, x + 5, y - 5, "O", 0, 11);
		}
		if (cov && umb_gl_project(&w->cam, r[2], r[3], ref, px)) {
			double x = r[0] + px[0], y = r[1] + px[1];
			cairo_set_source_rgb(cr, 0.85, 0.1, 0.55);
			cairo_arc(cr, x, y, 4, 0, 2 * G_PI);
			cairo_fill(cr);
			hud_text(cr, x + 6, y + 14, "ref (centre of volume)", 0, 11);
		}
		const char *what = "";
		switch (w->mode) {
		case STUDIO_MODE_SHADED:
			what = d->checked ? "Shaded — orange: suspect (inward) facets, cyan: on open/non-manifold edges, magenta: selection"
					  : "Shaded — cyan: facets on open or non-manifold edges, magenta: selection";
			break;
		case STUDIO_MODE_WIREFRAME: what = "Wireframe (all edges, hidden lines removed)"; break;
		case STUDIO_MODE_NORMALS: what = "Normals: facet colour by n·v, arrows along the normals"; break;
		case STUDIO_MODE_MATERIALS: what = "Materials"; break;
		case STUDIO_MODE_DIR: what = "Illumination from one direction"; break;
		case STUDIO_MODE_LITFRAC: what = "Lit fraction from one direction"; break;
		default: break;
		}
		cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
		hud_text(cr, 10, 20, what, 1, 13);
		if ((w->mode == STUDIO_MODE_DIR || w->mode == STUDIO_MODE_LITFRAC) && d->one_ok) {
			struct umb_illum_summary s;
			umb_illum_summarize(&d->one, d->mesh, &s);
			studio_snprintf(buf, sizeof buf, "source az %.0f°, el %.0f° (body frame) — lit %zu · shadowed %zu · back %zu · lit area %.4g m² · %s shadows",
				 gtk_adjustment_get_value(w->az_adj), gtk_adjustment_get_value(w->el_adj),
				 s.lit, s.shadowed, s.back, s.lit_area_m2, umb_illum_shadows_str(d->shadows));
			cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
			hud_text(cr, 10, 38, buf, 0, 11);
		}
	}
	if (w->box_on) {
		cairo_set_source_rgba(cr, 0.9, 0.0, 0.9, 0.12);
		cairo_rectangle(cr, fmin(w->box[0], w->box[2]), fmin(w->box[1], w->box[3]),
				fabs(w->box[2] - w->box[0]), fabs(w->box[3] - w->box[1]));
		cairo_fill_preserve(cr);
		cairo_set_source_rgb(cr, 0.7, 0.0, 0.7);
		cairo_set_line_width(cr, 1);
		cairo_stroke(cr);
	}
	if (studio_view_has_legend(w->mode)) {
		double y = H - LEGEND_PX / 2.0 + 5, x = 12;
		cairo_set_source_rgb(cr, 0.97, 0.97, 0.97);
		cairo_rectangle(cr, 0, H - LEGEND_PX, W, LEGEND_PX);
		cairo_fill(cr);
		if (w->mode == STUDIO_MODE_SIX || w->mode == STUDIO_MODE_DIR) {
			static const uint8_t lit[3] = { UMB_GL_RGB_LIT }, sh[3] = { UMB_GL_RGB_SHADOWED },
					     back[3] = { UMB_GL_RGB_BACK }, hl[3] = { UMB_GL_RGB_HIGHLIGHT };
			x = swatch(cr, x, y, lit, "lit");
			x = swatch(cr, x, y, sh, "shadowed");
			x = swatch(cr, x, y, back, "back-facing / not exposed");
			x = colour_bar(cr, x, y, lit_ramp, "0", "partly lit:", "1");
			if (d->n_selected)
				x = swatch(cr, x, y, hl, "selected");
			if (w->mode == STUDIO_MODE_SIX && d->checked && d->orient.n_suspects) {
				/* the outline drawn by six_marks() */
				cairo_set_source_rgb(cr, 230 / 255.0, 0, 230 / 255.0);
				cairo_set_line_width(cr, 2);
				cairo_move_to(cr, x, y + 2);
				cairo_line_to(cr, x + 14, y + 2);
				cairo_line_to(cr, x + 7, y - 10);
				cairo_close_path(cr);
				cairo_stroke(cr);
				cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
				hud_text(cr, x + 20, y, "suspect (file no.)", 0, 12);
			}
		} else if (w->mode == STUDIO_MODE_LITFRAC) {
			static const uint8_t back[3] = { 150, 150, 150 };
			x = colour_bar(cr, x, y, studio_litfrac_color, "0", "lit fraction", "1");
			swatch(cr, x, y, back, "back-facing");
		} else if (w->mode == STUDIO_MODE_NORMALS) {
			x = colour_bar(cr, x, y, ndotv_ramp, "−1 (facing away)", "n·v", "+1 (facing the eye)");
			cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
			hud_text(cr, x, y, "red facets seen from the front point inwards", 0, 12);
		} else if (w->mode == STUDIO_MODE_MATERIALS) {
			for (size_t i = 0; i < d->mesh->n_materials && x < W - 100; i++)
				x = swatch(cr, x, y, palette[i % 10], d->mesh->material_names[i]);
		}
	}
	return FALSE;
}
