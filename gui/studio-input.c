/* Umbra Studio: the mouse in the 3D view (see studio-window.h).
 *
 *   left drag        orbit (single view); box selection (six-direction view, or
 *                    with Ctrl): the facets whose ids an id pass draws there
 *   Shift+left or middle drag   pan;   right drag   zoom;   wheel   zoom x 1.15
 *   left click       pick the facet under the pointer (Ctrl: toggle it)
 *
 * Picking and box selection read the GL view's own id pass (umb_gl_pick,
 * UMB_GL_MODE_FACET_ID), so what is selected is exactly what is seen. */
#include "studio-window.h"
#include "studio-view.h"

#include <math.h>

/* ---- mouse ---- */

static int panel_at(StudioWindow *w, double x, double y, int r[4])
{
	int W = gtk_widget_get_allocated_width(w->glarea), H = gtk_widget_get_allocated_height(w->glarea);
	int n = w->mode == STUDIO_MODE_SIX ? 6 : 1;
	for (int k = 0; k < n; k++) {
		studio_view_rect(w, W, H, n == 6 ? k : -1, r);
		if (x >= r[0] && x < r[0] + r[2] && y >= r[1] && y < r[1] + r[3])
			return n == 6 ? k : -1;
	}
	return -2;
}

static void pick_at(StudioWindow *w, double x, double y, int add)
{
	if (!w->doc || !w->gl)
		return;
	int r[4];
	int k = panel_at(w, x, y, r);
	if (k == -2)
		return;
	struct umb_gl_camera cam;
	studio_view_panel_camera(w, k, &cam);
	int sc = gtk_widget_get_scale_factor(w->glarea);
	int H = gtk_widget_get_allocated_height(w->glarea);
	gtk_gl_area_make_current(GTK_GL_AREA(w->glarea));
	gtk_gl_area_attach_buffers(GTK_GL_AREA(w->glarea));
	long f = umb_gl_pick(w->gl, &cam, r[0] * sc, (H - r[1] - r[3]) * sc, r[2] * sc, r[3] * sc,
			     (int)((x - r[0]) * sc), (int)((y - r[1]) * sc));
	if (!add)
		studio_doc_select_none(w->doc);
	if (f >= 0) {
		studio_doc_select(w->doc, (size_t)f, add ? !w->doc->selected[f] : 1);
		w->picked = f;
		w->picked_panel = k;
	}
	studio_window_update_facet_info(w);
	studio_window_update_report(w);
	studio_window_update_actions(w);
	gtk_widget_queue_draw(w->glarea);
	gtk_widget_queue_draw(w->hud);
}

/* Select every facet visible in a rectangle of the view (widget pixels, any
 * two corners): an id pass (UMB_GL_MODE_FACET_ID) of the panel under the
 * first corner is read back over the rectangle.  add: keep the selection. */
void studio_input_box_select(StudioWindow *w, double x0, double y0, double x1, double y1, int add)
{
	if (!w->doc || !w->gl)
		return;
	int r[4];
	int k = panel_at(w, x0, y0, r);
	if (k == -2)
		return;
	struct umb_gl_camera cam;
	studio_view_panel_camera(w, k, &cam);
	int sc = gtk_widget_get_scale_factor(w->glarea);
	int H = gtk_widget_get_allocated_height(w->glarea);
	/* clamp the rectangle to the panel */
	int bx0 = (int)fmax(r[0], fmin(x0, x1)), bx1 = (int)fmin(r[0] + r[2], fmax(x0, x1));
	int by0 = (int)fmax(r[1], fmin(y0, y1)), by1 = (int)fmin(r[1] + r[3], fmax(y0, y1));
	if (bx1 <= bx0 || by1 <= by0)
		return;
	gtk_gl_area_make_current(GTK_GL_AREA(w->glarea));
	gtk_gl_area_attach_buffers(GTK_GL_AREA(w->glarea));
	struct umb_gl_style st;
	struct umb_err err = { 0 };
	umb_gl_style_default(&st);
	st.mode = UMB_GL_MODE_FACET_ID;
	st.edges = 0;
	st.normals = 0;
	st.triad = 0;
	static const uint8_t black[4] = { 0, 0, 0, 0 };
	umb_gl_clear(w->gl, black);
	if (umb_gl_draw(w->gl, &cam, &st, r[0] * sc, (H - r[1] - r[3]) * sc, r[2] * sc, r[3] * sc, &err)) {
		studio_window_error(w, GTK_MESSAGE_ERROR, "Box selection: %s", err.msg);
		return;
	}
	int bw = (bx1 - bx0) * sc, bh = (by1 - by0) * sc;
	uint8_t *px = g_malloc((size_t)4 * bw * bh);
	if (umb_gl_read_rgba(w->gl, bx0 * sc, (H - by1) * sc, bw, bh, px, &err)) {
		g_free(px);
		studio_window_error(w, GTK_MESSAGE_ERROR, "Box selection: %s", err.msg);
		return;
	}
	if (!add)
		studio_doc_select_none(w->doc);
	for (long i = 0; i < (long)bw * bh; i++) {
		uint32_t id = px[4 * i] | (uint32_t)px[4 * i + 1] << 8 | (uint32_t)px[4 * i + 2] << 16;
		if (id)
			studio_doc_select(w->doc, id - 1, 1);
	}
	g_free(px);
	studio_window_status(w, "Selected %zu facets", w->doc->n_selected);
	studio_window_doc_changed(w);
}

/* The HUD is a GtkDrawingArea over the GL view in the GtkOverlay: its own
 * GdkWindow would take every pointer event even with the overlay's
 * pass-through packing (which only covers the overlay's child window, not
 * the drawing area's window inside it).  Pass-through on the drawing area's
 * window too, so presses, motion and wheel reach the GtkGLArea below. */
static void on_hud_realize(GtkWidget *hud, StudioWindow *w)
{
	(void)w;
	GdkWindow *gw = gtk_widget_get_window(hud);
	if (gw)
		gdk_window_set_pass_through(gw, TRUE);
}

static gboolean on_press(GtkWidget *wid, GdkEventButton *ev, StudioWindow *w)
{
	gtk_widget_grab_focus(wid);
	w->dragging = 1;
	w->drag_button = ev->button;
	w->drag_moved = 0;
	w->drag_x = w->press_x = ev->x;
	w->drag_y = w->press_y = ev->y;
	w->drag_state = ev->state;
	return TRUE;
}

static gboolean on_motion(GtkWidget *wid, GdkEventMotion *ev, StudioWindow *w)
{
	if (!w->dragging || !w->doc)
		return FALSE;
	double dx = ev->x - w->drag_x, dy = ev->y - w->drag_y;
	if (fabs(ev->x - w->press_x) + fabs(ev->y - w->press_y) > 4)
		w->drag_moved = 1;
	if (!w->drag_moved)
		return TRUE;
	if (w->drag_button == 1 && ((w->drag_state & GDK_CONTROL_MASK) || w->mode == STUDIO_MODE_SIX)) {
		/* rubber band of the box selection, drawn by the HUD */
		w->box_on = 1;
		w->box[0] = w->press_x, w->box[1] = w->press_y, w->box[2] = ev->x, w->box[3] = ev->y;
		gtk_widget_queue_draw(w->hud);
		return TRUE;
	}
	if (w->mode == STUDIO_MODE_SIX)
		return TRUE;
	int r[4];
	studio_view_rect(w, gtk_widget_get_allocated_width(wid), gtk_widget_get_allocated_height(wid), -1, r);
	if (w->drag_button == 2 || (w->drag_button == 1 && (ev->state & GDK_SHIFT_MASK)))
		studio_view_camera_pan(w, dx, dy, MIN(r[2], r[3]));
	else if (w->drag_button == 1)
		studio_view_camera_orbit(w, dx, dy);
	else if (w->drag_button == 3)
		w->cam.zoom *= exp(-dy * 0.01);
	w->drag_x = ev->x;
	w->drag_y = ev->y;
	gtk_widget_queue_draw(w->glarea);
	gtk_widget_queue_draw(w->hud);
	return TRUE;
}

static gboolean on_release(GtkWidget *wid, GdkEventButton *ev, StudioWindow *w)
{
	if (w->dragging && !w->drag_moved && ev->button == 1)
		pick_at(w, ev->x, ev->y, (ev->state & GDK_CONTROL_MASK) != 0);
	else if (w->box_on) {
		w->box_on = 0;
		studio_input_box_select(w, w->box[0], w->box[1], w->box[2], w->box[3], (ev->state & GDK_SHIFT_MASK) != 0);
	}
	w->dragging = 0;
	return TRUE;
}

static gboolean on_scroll(GtkWidget *wid, GdkEventScroll *ev, StudioWindow *w)
{
	if (!w->doc || w->mode == STUDIO_MODE_SIX)
		return FALSE;
	double f = 1;
	if (ev->direction == GDK_SCROLL_UP)
		f = 1.15;
	else if (ev->direction == GDK_SCROLL_DOWN)
		f = 1 / 1.15;
	else if (ev->direction == GDK_SCROLL_SMOOTH)
		f = exp(-ev->delta_y * 0.14);
	w->cam.zoom *= f;
	gtk_widget_queue_draw(w->glarea);
	return TRUE;
}
/* F fits the model, when the view has the keyboard focus: as a window-wide
 * accelerator it took the letter from every text box ("gold_foil" typed as
 * a material name became "gold_oil"). */
static gboolean on_key(GtkWidget *wid, GdkEventKey *ev, StudioWindow *w)
{
	if ((ev->keyval == GDK_KEY_f || ev->keyval == GDK_KEY_F) &&
	    !(ev->state & (GDK_CONTROL_MASK | GDK_MOD1_MASK | GDK_SUPER_MASK))) {
		g_action_group_activate_action(G_ACTION_GROUP(w), "fit", NULL);
		return TRUE;
	}
	return FALSE;
}

/* Keys the text boxes own: while a text box (material name, a number) has
 * the keyboard, Escape and Ctrl+Z / Ctrl+Shift+Z / Ctrl+Y go to it, not to
 * the window-wide Escape (select none) and Undo / Redo of the mesh: Escape
 * typed to leave the material box dropped the facets just selected for it,
 * and Ctrl+Z undid the last mesh edit.  The window's handlers run before
 * its accelerators (key-press-event is run-last). */
static gboolean on_window_key(GtkWidget *win, GdkEventKey *ev, StudioWindow *w)
{
	GtkWidget *f = gtk_window_get_focus(GTK_WINDOW(win));
	if (!f || !GTK_IS_EDITABLE(f))
		return FALSE;
	const guint mods = ev->state & gtk_accelerator_get_default_mod_mask();
	const int undo_key = ev->keyval == GDK_KEY_z || ev->keyval == GDK_KEY_Z || ev->keyval == GDK_KEY_y ||
			     ev->keyval == GDK_KEY_Y;
	if (!(ev->keyval == GDK_KEY_Escape && !mods) && !((mods & GDK_CONTROL_MASK) && undo_key))
		return FALSE;
	gtk_window_propagate_key_event(GTK_WINDOW(win), ev);
	return TRUE;
}

void studio_input_connect(StudioWindow *w)
{
	g_signal_connect(w, "key-press-event", G_CALLBACK(on_window_key), w);
	gtk_widget_add_events(w->glarea, GDK_BUTTON_PRESS_MASK | GDK_BUTTON_RELEASE_MASK |
						 GDK_POINTER_MOTION_MASK | GDK_SCROLL_MASK | GDK_SMOOTH_SCROLL_MASK |
						 GDK_KEY_PRESS_MASK);
	g_signal_connect(w->glarea, "key-press-event", G_CALLBACK(on_key), w);
	g_signal_connect(w->glarea, "button-press-event", G_CALLBACK(on_press), w);
	g_signal_connect(w->glarea, "button-release-event", G_CALLBACK(on_release), w);
	g_signal_connect(w->glarea, "motion-notify-event", G_CALLBACK(on_motion), w);
	g_signal_connect(w->glarea, "scroll-event", G_CALLBACK(on_scroll), w);
	g_signal_connect_after(w->hud, "realize", G_CALLBACK(on_hud_realize), w);
}
