/* Umbra Studio: what the headless script reads back (see studio-window.h):
 * the window's pixels as PNG and the window's state as JSON.
 *
 * The JSON goes through json-glib (numbers printed locale-independently,
 * strings escaped), one object with the members listed in docs/studio.md:
 * mode, errors, the model (facets, area, check, undo/redo, selection, six
 * summaries, probe), the camera and where the view is on the screen (so a
 * test can drive the real pointer at a known pixel), the table job and the
 * albedo view. */
#include "studio-window.h"
#include "studio-view.h"

#include <errno.h>
#include <json-glib/json-glib.h>
#include <math.h>
#include <stdio.h>

#include <glib/gstdio.h>

#include "umbra/atomic_file.h"
#include "umbra/cnum.h"

/* data to path whole or not at all (umb_atomic_write: temporary file in the
 * same folder, fsync, rename; the old file is kept on any failure). */
static gboolean write_atomic(const char *path, const void *data, size_t len, GError **err)
{
	struct umb_err ue = { 0 };
	if (umb_atomic_write(path, data, len, &ue)) {
		g_set_error(err, G_IO_ERROR, G_IO_ERROR_FAILED, "%s", ue.msg);
		return FALSE;
	}
	return TRUE;
}

/* Pixels (x, y, width, height) of the toplevel's GdkWindow as a PNG file,
 * written whole or not at all (write_atomic). */
static gboolean window_png(StudioWindow *w, int x, int y, int width, int height, const char *path, GError **err)
{
	GdkWindow *gw = gtk_widget_get_window(GTK_WIDGET(w));
	if (!gw || !gtk_widget_get_mapped(GTK_WIDGET(w))) {
		g_set_error(err, G_IO_ERROR, G_IO_ERROR_FAILED, "%s: the window is not shown", path);
		return FALSE;
	}
	GdkPixbuf *pb = width > 0 && height > 0 ? gdk_pixbuf_get_from_window(gw, x, y, width, height) : NULL;
	if (!pb) {
		g_set_error(err, G_IO_ERROR, G_IO_ERROR_FAILED, "%s: cannot read the window's pixels", path);
		return FALSE;
	}
	gchar *buf = NULL, *dir = g_path_get_dirname(path);
	gsize len = 0;
	gboolean ok;
	/* like the command-line tool: "--screenshot out/studio.png" creates out/ */
	if (!g_file_test(dir, G_FILE_TEST_IS_DIR) && g_mkdir_with_parents(dir, 0777)) {
		g_set_error(err, G_IO_ERROR, G_IO_ERROR_FAILED, "%s: cannot create the folder %s: %s", path, dir,
			    g_strerror(errno));
		g_free(dir);
		g_object_unref(pb);
		return FALSE;
	}
	g_free(dir);
	ok = gdk_pixbuf_save_to_buffer(pb, &buf, &len, "png", err, NULL) &&
	     write_atomic(path, buf, len, err);
	g_free(buf);
	g_object_unref(pb);
	return ok;
}

gboolean studio_window_screenshot(StudioWindow *w, const char *path, GError **err)
{
	GdkWindow *gw = gtk_widget_get_window(GTK_WIDGET(w));
	return window_png(w, 0, 0, gw ? gdk_window_get_width(gw) : 0, gw ? gdk_window_get_height(gw) : 0, path, err);
}

/* Offset of widget's top-left corner in the toplevel GdkWindow (the
 * screenshot's pixels): the toplevel's GdkWindow may have a frame offset
 * (client-side decorations), hence the allocation. */
static void widget_origin(StudioWindow *w, GtkWidget *widget, int *x, int *y)
{
	GtkAllocation al;
	*x = *y = 0;
	gtk_widget_translate_coordinates(widget, GTK_WIDGET(w), 0, 0, x, y);
	gtk_widget_get_allocation(GTK_WIDGET(w), &al);
	*x += al.x;
	*y += al.y;
}

gboolean studio_window_save_view(StudioWindow *w, const char *path, GError **err)
{
	if (!gtk_widget_is_drawable(w->overlay)) {
		g_set_error(err, G_IO_ERROR, G_IO_ERROR_FAILED, "%s: the 3D view is not shown", path);
		return FALSE;
	}
	int x, y;
	widget_origin(w, w->overlay, &x, &y);
	return window_png(w, x, y, gtk_widget_get_allocated_width(w->overlay),
			  gtk_widget_get_allocated_height(w->overlay), path, err);
}

static void member_str(JsonBuilder *b, const char *name, const char *v)
{
	json_builder_set_member_name(b, name);
	if (v)
		json_builder_add_string_value(b, v);
	else
		json_builder_add_null_value(b);
}

static void member_int(JsonBuilder *b, const char *name, gint64 v)
{
	json_builder_set_member_name(b, name);
	json_builder_add_int_value(b, v);
}

/* JSON has no NaN or infinity (json-glib would print "-nan.0"): null. */
static void add_dbl(JsonBuilder *b, double v)
{
	if (isfinite(v))
		json_builder_add_double_value(b, umb_plus_zero(v)); /* 0, never "-0" */
	else
		json_builder_add_null_value(b);
}

static void member_dbl(JsonBuilder *b, const char *name, double v)
{
	json_builder_set_member_name(b, name);
	add_dbl(b, v);
}

static void member_vec3(JsonBuilder *b, const char *name, const double v[3])
{
	json_builder_set_member_name(b, name);
	json_builder_begin_array(b);
	for (int i = 0; i < 3; i++)
		add_dbl(b, v[i]);
	json_builder_end_array(b);
}

static void view_origin(StudioWindow *w, int *x, int *y)
{
	widget_origin(w, w->glarea, x, y);
}

static void add_probe(JsonBuilder *b, StudioWindow *w, size_t k, int panel)
{
	const struct studio_doc *d = w->doc;
	int W = gtk_widget_get_allocated_width(w->glarea), H = gtk_widget_get_allocated_height(w->glarea);
	int r[4], pk = w->mode == STUDIO_MODE_SIX ? panel : -1, vx, vy;
	struct umb_gl_camera cam;
	studio_view_rect(w, W, H, pk, r);
	studio_view_panel_camera(w, pk, &cam);
	double px[2] = { -1, -1 };
	int wx = -1, wy = -1;
	view_origin(w, &vx, &vy);
	if (umb_gl_project(&cam, r[2], r[3], &d->mesh->centroids[3 * k], px)) {
		wx = vx + (int)lround(r[0] + px[0]);
		wy = vy + (int)lround(r[1] + px[1]);
	}
	json_builder_set_member_name(b, "probe");
	json_builder_begin_object(b);
	member_int(b, "facet", (gint64)k);
	member_int(b, "panel", pk);
	member_int(b, "x", wx);
	member_int(b, "y", wy);
	member_str(b, "material", d->mesh->material_names[d->mesh->facet_material[k]]);
	member_vec3(b, "normal", &d->mesh->normals[3 * k]);
	member_str(b, "class", pk >= 0 ? umb_facet_class_str((enum umb_facet_class)d->six[pk].cls[k]) : "");
	json_builder_end_object(b);
}

static void add_model(JsonBuilder *b, StudioWindow *w, long probe, int panel)
{
	const struct studio_doc *d = w->doc;
	json_builder_set_member_name(b, "model");
	if (!d) {
		json_builder_add_null_value(b);
		return;
	}
	json_builder_begin_object(b);
	member_str(b, "path", d->path);
	double area = 0;
	for (size_t k = 0; k < d->mesh->n_facets; k++)
		area += d->mesh->areas[k];
	member_int(b, "facets", (gint64)d->mesh->n_facets);
	member_dbl(b, "area_m2", area);
	member_int(b, "checked", d->checked);
	json_builder_set_member_name(b, "suspects");
	json_builder_begin_array(b);
	for (size_t i = 0; d->checked && i < d->orient.n_suspects; i++)
		json_builder_add_int_value(b, (gint64)d->orient.suspects[i].facet);
	json_builder_end_array(b);
	member_int(b, "undo", d->undo->len);
	member_int(b, "redo", d->redo->len);
	member_int(b, "dirty", d->dirty);
	member_int(b, "selected", (gint64)d->n_selected);
	member_int(b, "unmatched", (gint64)d->unmatched);
	member_int(b, "problem_facets", (gint64)d->n_problem);
	member_int(b, "picked", w->picked);
	json_builder_set_member_name(b, "materials");
	json_builder_begin_array(b);
	for (size_t i = 0; i < d->mesh->n_materials; i++)
		json_builder_add_string_value(b, d->mesh->material_names[i]);
	json_builder_end_array(b);
	json_builder_set_member_name(b, "selection");  /* the first 200 selected facets */
	json_builder_begin_array(b);
	for (size_t k = 0, c = 0; k < d->mesh->n_facets && c < 200; k++)
		if (d->selected[k])
			json_builder_add_int_value(b, (gint64)k), c++;
	json_builder_end_array(b);
	member_str(b, "shadows", umb_illum_shadows_str(d->shadows));
	json_builder_set_member_name(b, "six");
	json_builder_begin_array(b);
	for (int k = 0; k < 6; k++) {
		json_builder_begin_object(b);
		member_int(b, "lit", (gint64)d->six_sum[k].lit);
		member_int(b, "shadowed", (gint64)d->six_sum[k].shadowed);
		member_int(b, "back", (gint64)d->six_sum[k].back);
		member_dbl(b, "lit_area_m2", d->six_sum[k].lit_area_m2);
		json_builder_end_object(b);
	}
	json_builder_end_array(b);
	if (probe >= 0 && (size_t)probe < d->mesh->n_facets)
		add_probe(b, w, (size_t)probe, panel);
	json_builder_end_object(b);
}

/* The camera of the single view and where the view and the window are:
 * view x, y in the screenshot's pixels, the window's origin on the screen
 * (root window pixels), so screen = root + screenshot pixel. */
static void add_view(JsonBuilder *b, StudioWindow *w)
{
	json_builder_set_member_name(b, "camera");
	json_builder_begin_object(b);
	member_vec3(b, "eye_dir", w->cam.eye_dir);
	member_vec3(b, "up", w->cam.up);
	member_vec3(b, "target_m", w->cam.target);
	member_dbl(b, "radius_m", w->cam.radius_m);
	member_dbl(b, "zoom", w->cam.zoom);
	json_builder_end_object(b);
	int vx, vy, ox = 0, oy = 0;
	view_origin(w, &vx, &vy);
	GdkWindow *gw = gtk_widget_get_window(GTK_WIDGET(w));
	if (gw)
		gdk_window_get_origin(gw, &ox, &oy);
	json_builder_set_member_name(b, "view");
	json_builder_begin_object(b);
	member_int(b, "x", vx);
	member_int(b, "y", vy);
	member_int(b, "width", gtk_widget_get_allocated_width(w->glarea));
	member_int(b, "height", gtk_widget_get_allocated_height(w->glarea));
	member_int(b, "root_x", ox);
	member_int(b, "root_y", oy);
	json_builder_end_object(b);
	/* the scale bar of the single view (drawn at its bottom right) */
	if (!w->doc)
		return;
	int r[4];
	double len_m, len_px;
	studio_view_rect(w, gtk_widget_get_allocated_width(w->glarea), gtk_widget_get_allocated_height(w->glarea), -1, r);
	studio_view_scale_bar(w, r, &len_m, &len_px);
	json_builder_set_member_name(b, "scale_bar");
	json_builder_begin_object(b);
	member_dbl(b, "length_m", len_m);
	member_dbl(b, "length_px", len_px);
	member_int(b, "right_x", r[0] + r[2] - 24);  /* its right end and baseline (view pixels) */
	member_int(b, "y", r[1] + r[3] - 17);
	json_builder_end_object(b);
}

/* A widget's box in the window (screenshot pixels) and whether it is shown. */
static void member_box(JsonBuilder *b, StudioWindow *w, const char *name, GtkWidget *widget)
{
	int x, y;
	widget_origin(w, widget, &x, &y);
	json_builder_set_member_name(b, name);
	json_builder_begin_object(b);
	member_int(b, "x", x);
	member_int(b, "y", y);
	member_int(b, "width", gtk_widget_get_allocated_width(widget));
	member_int(b, "height", gtk_widget_get_allocated_height(widget));
	member_int(b, "shown", gtk_widget_is_drawable(widget));
	json_builder_end_object(b);
}

/* Where the side panel's last command row (the material combo with Assign
 * and Select) is in the window (screenshot pixels), and the window's size:
 * the commands must stay in sight at 1280 x 800 however long the reports. */
static void add_controls(JsonBuilder *b, StudioWindow *w)
{
	GdkWindow *gw = gtk_widget_get_window(GTK_WIDGET(w));
	GtkRequisition min;
	gtk_widget_get_preferred_size(GTK_WIDGET(w), &min, NULL);
	json_builder_set_member_name(b, "controls");
	json_builder_begin_object(b);
	member_int(b, "window_width", gw ? gdk_window_get_width(gw) : 0);
	member_int(b, "window_height", gw ? gdk_window_get_height(gw) : 0);
	member_int(b, "min_width", min.width);   /* the window's minimum size */
	member_int(b, "min_height", min.height);
	member_box(b, w, "assign_button", w->assign_button);
	member_box(b, w, "material_entry", gtk_bin_get_child(GTK_BIN(w->material_combo)));
	/* the right-most controls of the 3D view and force-map pages */
	member_box(b, w, "el_scale", w->el_scale);
	member_box(b, w, "export_button", w->export_button);
	json_builder_end_object(b);
}

static void add_table(JsonBuilder *b, StudioWindow *w)
{
	json_builder_set_member_name(b, "table");
	json_builder_begin_object(b);
	member_str(b, "status", w->job_status);
	member_str(b, "message", w->job_message);
	member_int(b, "progress_updates", g_atomic_int_get(&w->job.updates));
	member_int(b, "done", g_atomic_int_get(&w->job.done));
	member_int(b, "total", g_atomic_int_get(&w->job.total));
	member_str(b, "loaded", w->table_path);
	if (w->table) {
		/* the data frame of an exported plot (export-plot: 900 x 560) */
		double fr[8];
		static const char *const fn[8] = { "x0", "y0", "w", "h", "xa", "xb", "ya", "yb" };
		studio_plot_frame(&w->plot, STUDIO_PLOT_EXPORT_W, STUDIO_PLOT_EXPORT_H, fr);
		json_builder_set_member_name(b, "export_frame");
		json_builder_begin_object(b);
		for (int i = 0; i < 8; i++)
			member_dbl(b, fn[i], fr[i]);
		json_builder_end_object(b);
		member_int(b, "n_az", (gint64)w->table->n_az);
		member_int(b, "n_el", (gint64)w->table->n_el);
		member_int(b, "channels", (gint64)w->table->n_channels);
	}
	json_builder_end_object(b);
}

static void add_albedo(JsonBuilder *b, StudioWindow *w)
{
	json_builder_set_member_name(b, "albedo");
	if (!w->albedo) {
		json_builder_add_null_value(b);
		return;
	}
	double lat, lon;
	studio_albedo_subpoint(w->albedo, &lat, &lon);
	json_builder_begin_object(b);
	member_int(b, "rows", (gint64)w->albedo->rows);
	member_int(b, "cols", (gint64)w->albedo->cols);
	member_dbl(b, "global_mean", w->albedo->global_mean);
	member_dbl(b, "t_s", w->albedo->t_s);
	member_dbl(b, "lat_deg", lat);
	member_dbl(b, "lon_deg", lon);
	member_dbl(b, "cap_mean", studio_albedo_cap_mean(w->albedo, lat, lon));
	member_int(b, "samples", (gint64)w->albedo->n_hist);
	json_builder_end_object(b);
}

gboolean studio_window_write_state(StudioWindow *w, const char *path, long probe, int panel,
				   GError **err)
{
	static const char *modes[] = { "shaded", "wireframe", "normals", "materials", "six", "dir", "litfrac" };
	JsonBuilder *b = json_builder_new();
	json_builder_begin_object(b);
	member_str(b, "mode", modes[w->mode]);
	member_int(b, "errors", w->n_errors);
	member_str(b, "last_error", w->last_error);
	member_int(b, "questions", w->n_questions);
	member_str(b, "last_question", w->last_question);
	member_int(b, "question_open", w->question_open);
	member_str(b, "gl_error", w->gl_error);
	member_int(b, "renders", w->render_count);
	/* the source direction of the dir/litfrac views (deg, body frame) */
	json_builder_set_member_name(b, "source");
	json_builder_begin_object(b);
	member_dbl(b, "az_deg", gtk_adjustment_get_value(w->az_adj));
	member_dbl(b, "el_deg", gtk_adjustment_get_value(w->el_adj));
	json_builder_end_object(b);
	/* the side panel's model report as the user reads it (markup removed) */
	member_str(b, "report", gtk_label_get_text(GTK_LABEL(w->report_label)));
	/* the window's actions (the names --action takes) */
	json_builder_set_member_name(b, "actions");
	json_builder_begin_array(b);
	char **names = g_action_group_list_actions(G_ACTION_GROUP(w));
	for (char **n = names; n && *n; n++)
		json_builder_add_string_value(b, *n);
	g_strfreev(names);
	json_builder_end_array(b);
	add_model(b, w, probe, panel);
	add_view(b, w);
	add_controls(b, w);
	add_table(b, w);
	add_albedo(b, w);
	json_builder_end_object(b);
	JsonNode *root = json_builder_get_root(b);
	JsonGenerator *g = json_generator_new();
	json_generator_set_pretty(g, TRUE);
	json_generator_set_root(g, root);
	gsize len = 0;
	char *text = json_generator_to_data(g, &len);
	gboolean ok = write_atomic(path, text, len, err);
	g_free(text);
	g_object_unref(g);
	json_node_unref(root);
	g_object_unref(b);
	return ok;
}
