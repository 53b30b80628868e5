/* Umbra Studio: the main window (see studio-window.h): messages, the side
 * panel, the GL view's drawing, opening files, the display mode, the
 * force-map and albedo tabs, and construction.  The actions, the file
 * dialogs, the mouse and the state dump have their own files. */
#include "studio-window.h"
#include "studio-num.h"
#include "studio-view.h"

#include <epoxy/gl.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "umbra/vecmath.h"

G_DEFINE_TYPE(StudioWindow, studio_window, GTK_TYPE_APPLICATION_WINDOW)


/* ---- GL loader: the drawing module resolves its entry points through epoxy ---- */

struct gl_entry {
	const char *name;
	void *fn;
};

/* epoxy #defines glFoo to its dispatch pointer epoxy_glFoo: the pasted name
 * below expands to that pointer, which resolves the function for the
 * current context on first call. */
#define E(n) { "gl" #n, (void *)gl##n }
static void *epoxy_get_proc(const char *name)
{
	const struct gl_entry table[] = {
		E(GetString), E(GetError), E(GetIntegerv), E(GetFloatv), E(Viewport), E(Scissor),
		E(Enable), E(Disable), E(ClearColor), E(ClearDepth), E(Clear), E(DepthFunc),
		E(DepthMask), E(PolygonOffset), E(PolygonMode), E(LineWidth), E(ReadPixels),
		E(PixelStorei), E(Finish), E(CreateShader), E(ShaderSource), E(CompileShader),
		E(GetShaderiv), E(GetShaderInfoLog), E(DeleteShader), E(CreateProgram),
		E(AttachShader), E(LinkProgram), E(GetProgramiv), E(GetProgramInfoLog),
		E(DeleteProgram), E(UseProgram), E(GetUniformLocation), E(UniformMatrix4fv),
		E(Uniform3f), E(Uniform4f), E(Uniform1i), E(Uniform1f), E(GenVertexArrays),
		E(BindVertexArray), E(DeleteVertexArrays), E(GenBuffers), E(BindBuffer),
		E(BufferData), E(BufferSubData), E(DeleteBuffers), E(VertexAttribPointer),
		E(EnableVertexAttribArray), E(DisableVertexAttribArray), E(VertexAttrib4f),
		E(VertexAttrib3f), E(VertexAttrib1f), E(DrawArrays), E(BlendFunc),
		E(BindFramebuffer), E(GetTexImage),
	};
	for (size_t i = 0; i < G_N_ELEMENTS(table); i++)
		if (!strcmp(table[i].name, name))
			return table[i].fn;
	return NULL;
}
#undef E

/* ---- messages ---- */

void studio_window_error(StudioWindow *w, GtkMessageType type, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	char *msg = studio_strdup_vprintf(fmt, ap);
	va_end(ap);
	gtk_info_bar_set_message_type(GTK_INFO_BAR(w->infobar), type);
	gtk_label_set_text(GTK_LABEL(w->info_label), msg);
	gtk_info_bar_set_revealed(GTK_INFO_BAR(w->infobar), TRUE);
	if (type == GTK_MESSAGE_ERROR) {
		g_free(w->last_error);
		w->last_error = g_strdup(msg);
		w->n_errors++;
	}
	g_free(msg);
}

void studio_window_status(StudioWindow *w, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	char *msg = studio_strdup_vprintf(fmt, ap);
	va_end(ap);
	gtk_label_set_text(GTK_LABEL(w->status_label), msg);
	g_free(msg);
}

static void on_infobar_response(GtkInfoBar *bar, int response, StudioWindow *w)
{
	gtk_info_bar_set_revealed(bar, FALSE);
}

/* ---- side panel ---- */

void studio_window_update_report(StudioWindow *w)
{
	struct studio_doc *d = w->doc;
	if (!d) {
		gtk_label_set_text(GTK_LABEL(w->report_label), "No model: open a mesh (Ctrl+O).");
		return;
	}
	const struct umb_validation *v = &d->valid;
	GString *s = g_string_new(NULL);
	char *base = g_path_get_basename(d->path);
	char *esc = g_markup_escape_text(base, -1);
	g_string_append_printf(s, "<b>%s</b>\n", esc);
	g_free(esc);
	g_free(base);
	studio_string_append_printf(s, "facets        %zu\nvertices      %zu\narea          %.4g m²\n",
			       v->facets, v->vertices, v->area_m2);
	studio_string_append_printf(s, "size (diag.)  %.4g m\nbbox x  [%.3g, %.3g] m\n"
			       "     y  [%.3g, %.3g] m\n     z  [%.3g, %.3g] m\n",
			       v->size_m, v->bbox_min_m[0], v->bbox_max_m[0], v->bbox_min_m[1],
			       v->bbox_max_m[1], v->bbox_min_m[2], v->bbox_max_m[2]);
#define FLAG(cond, txt) ((cond) ? "<span foreground='#c01c28'><b>" txt "</b></span>" : txt)
	g_string_append_printf(s, "%s  %zu\n", FLAG(v->open_edges, "open edges   "), v->open_edges);
	g_string_append_printf(s, "%s  %zu\n", FLAG(v->nonmanifold_edges, "non-manifold "),
			       v->nonmanifold_edges);
	g_string_append_printf(s, "%s  %zu\n", FLAG(v->inconsistent_edges, "inconsistent "),
			       v->inconsistent_edges);
	g_string_append_printf(s, "%s  %zu\n", FLAG(v->degenerate + v->duplicate, "dropped      "),
			       v->degenerate + v->duplicate);
	g_string_append_printf(s, "components    %zu\n", v->components);
	if (d->n_problem)
		g_string_append_printf(s, "<span foreground='#008fa3'>facets on open/non-manifold/inconsistent edges %zu</span>\n",
				       d->n_problem);
	if (v->has_volume)
		studio_string_append_printf(s, "volume        %.4g m³\n", v->volume_m3);
	else
		g_string_append(s, "volume        — (not closed)\n");
	esc = g_markup_escape_text(d->materials_path ? d->materials_path : "none (built-in default surface)", -1);
	g_string_append_printf(s, "materials file: %s\n", esc);
	g_free(esc);
	for (size_t i = 0; i < v->n_materials; i++) {
		esc = g_markup_escape_text(v->materials[i].name, -1);
		int bad = d->mats && !v->materials[i].matched && v->materials[i].facets;
		studio_string_append_printf(s, " %s%-14s%s %5zu  %.3g m²\n", bad ? "<span foreground='#c01c28'>" : "",
				       esc, bad ? " (no group)</span>" : "", v->materials[i].facets,
				       v->materials[i].area_m2);
		g_free(esc);
	}
	if (d->mats)
		g_string_append_printf(s, "%s  %zu\n", FLAG(d->unmatched, "unmatched    "), d->unmatched);
	g_string_append(s, "\n<b>six-direction check</b>\n dir   lit shad back  lit m²\n");
	static const char *names[6] = { "+X", "−X", "+Y", "−Y", "+Z", "−Z" };
	for (int k = 0; k < 6 && d->six_ok; k++)
		studio_string_append_printf(s, " %s %5zu %4zu %4zu  %.3g\n", names[k], d->six_sum[k].lit,
				       d->six_sum[k].shadowed, d->six_sum[k].back, d->six_sum[k].lit_area_m2);
	gtk_label_set_markup(GTK_LABEL(w->report_label), s->str);
	g_string_free(s, TRUE);

	s = g_string_new(NULL);
	if (!d->checked) {
		g_string_append(s, "Not checked yet: press Check.");
	} else {
		const struct umb_orient_report *r = &d->orient;
		g_string_append_printf(s, "patches %zu, suspects %s%zu%s\n", r->n_patches,
				       r->n_suspects ? "<span foreground='#c01c28'><b>" : "", r->n_suspects,
				       r->n_suspects ? "</b></span>" : "");
		for (size_t i = 0; i < r->n_suspects && i < 40; i++) {
			const struct umb_orient_suspect *q = &r->suspects[i];
			studio_string_append_printf(s, " facet %zu (file #%u)  conf %.2f\n   %s\n", q->facet,
					       d->mesh->orig_index[q->facet], q->confidence,
					       umb_orient_reason_str(q->reason));
		}
		if (r->n_suspects > 40)
			g_string_append_printf(s, " … %zu more\n", r->n_suspects - 40);
		if (!r->n_suspects)
			g_string_append(s, "every normal points outwards");
	}
	g_string_append_printf(s, "\nundo %u · redo %u%s", d->undo->len, d->redo->len,
			       d->dirty ? " · modified" : "");
	if (d->undo->len) {
		struct studio_edit *e = g_ptr_array_index(d->undo, d->undo->len - 1);
		esc = g_markup_escape_text(e->label, -1);
		g_string_append_printf(s, "\nlast edit: %s", esc);
		g_free(esc);
	}
	g_string_append_printf(s, "\nselected %zu facet%s", d->n_selected, d->n_selected == 1 ? "" : "s");
	gtk_label_set_markup(GTK_LABEL(w->check_label), s->str);
	g_string_free(s, TRUE);
#undef FLAG
}

static const struct umb_illum *current_illum(StudioWindow *w, int panel)
{
	struct studio_doc *d = w->doc;
	if (!d)
		return NULL;
	if (panel >= 0 && panel < 6 && d->six_ok)
		return &d->six[panel];
	if (d->one_ok)
		return &d->one;
	return NULL;
}

void studio_window_update_facet_info(StudioWindow *w)
{
	struct studio_doc *d = w->doc;
	if (!d || w->picked < 0 || (size_t)w->picked >= d->mesh->n_facets) {
		gtk_label_set_text(GTK_LABEL(w->facet_label),
				   "Click a facet in the view (Ctrl+click adds to the selection).");
		return;
	}
	size_t k = (size_t)w->picked;
	const struct umb_mesh *m = d->mesh;
	GString *s = g_string_new(NULL);
	char *mat = g_markup_escape_text(m->material_names[m->facet_material[k]], -1);
	char *grp = g_markup_escape_text(m->n_groups ? m->group_names[m->facet_group[k]] : "-", -1);
	studio_string_append_printf(s, "<b>facet %zu</b> (file triangle %u)\narea     %.4g m²\n"
			       "normal   (%.3f, %.3f, %.3f)\ncentroid (%.3f, %.3f, %.3f) m\n"
			       "material %s%s\ngroup    %s\n",
			       k, m->orig_index[k], m->areas[k], m->normals[3 * k], m->normals[3 * k + 1],
			       m->normals[3 * k + 2], m->centroids[3 * k], m->centroids[3 * k + 1],
			       m->centroids[3 * k + 2], mat, d->mats && !d->matched[k] ? " (no group)" : "", grp);
	g_free(mat);
	g_free(grp);
	const struct umb_illum *il = current_illum(w, w->mode == STUDIO_MODE_SIX ? w->picked_panel : -1);
	if (il)
		studio_string_append_printf(s, "source   (%.3f, %.3f, %.3f)\nclass    %s\nlit      %.3f\n",
				       il->dir[0], il->dir[1], il->dir[2],
				       umb_facet_class_str((enum umb_facet_class)il->cls[k]), il->lit_fraction[k]);
	if (d->checked) {
		const char *v = "outward (ok)";
		for (size_t i = 0; i < d->orient.n_suspects; i++)
			if (d->orient.suspects[i].facet == k)
				v = "<span foreground='#c01c28'><b>suspect: inward</b></span>";
		g_string_append_printf(s, "check    %s\n", v);
	}
	g_string_append_printf(s, "selected %s", d->selected[k] ? "yes" : "no");
	gtk_label_set_markup(GTK_LABEL(w->facet_label), s->str);
	g_string_free(s, TRUE);
}

void studio_window_update_materials_combo(StudioWindow *w)
{
	GtkComboBoxText *c = GTK_COMBO_BOX_TEXT(w->material_combo);
	GtkEntry *entry = GTK_ENTRY(gtk_bin_get_child(GTK_BIN(c)));
	char *keep = g_strdup(gtk_entry_get_text(entry));
	gtk_combo_box_text_remove_all(c);
	if (w->doc)
		for (size_t i = 0; i < w->doc->mesh->n_materials; i++)
			gtk_combo_box_text_append_text(c, w->doc->mesh->material_names[i]);
	gtk_entry_set_text(entry, keep);
	g_free(keep);
}


void studio_window_doc_changed(StudioWindow *w)
{
	w->doc_gen++;
	if (w->doc)
		w->ref_cov = umb_tablegen_default_ref(w->doc->mesh, w->ref_m);
	studio_window_update_report(w);
	studio_window_update_facet_info(w);
	studio_window_update_actions(w);
	if (w->doc) {
		char *base = g_path_get_basename(w->doc->path);
		char *title = g_strdup_printf("%s%s — Umbra Studio", w->doc->dirty ? "• " : "", base);
		gtk_header_bar_set_title(GTK_HEADER_BAR(w->header), title);
		gtk_window_set_title(GTK_WINDOW(w), title);
		g_free(title);
		g_free(base);
	}
	gtk_widget_queue_draw(w->glarea);
	gtk_widget_queue_draw(w->hud);
}

/* ---- colours ---- */

static void set_colors(StudioWindow *w, const struct umb_illum *il, struct umb_err *err)
{
	struct studio_doc *d = w->doc;
	size_t n = d->mesh->n_facets;
	uint8_t *rgb = g_malloc(3 * n);
	for (size_t k = 0; k < n; k++) {
		uint8_t *p = rgb + 3 * k;
		switch (w->mode) {
		case STUDIO_MODE_MATERIALS:
			studio_material_color(d->mesh->facet_material[k], p);
			break;
		case STUDIO_MODE_WIREFRAME:
			p[0] = p[1] = p[2] = 248;
			break;
		case STUDIO_MODE_LITFRAC:
			if (il && il->cls[k] != UMB_FACET_BACK)
				studio_litfrac_color(il->lit_fraction[k], p);
			else
				p[0] = p[1] = p[2] = 150;
			break;
		default:
			p[0] = 196, p[1] = 200, p[2] = 208;
			if (d->problem && d->problem[k] == 1)
				p[0] = 0, p[1] = 175, p[2] = 200;   /* cyan: open / non-manifold edge */
			if (d->checked && d->suspect[k])
				p[0] = 255, p[1] = 128, p[2] = 0;   /* orange: suspect */
			break;
		}
	}
	umb_gl_set_facet_colors(w->gl, rgb, err);
	g_free(rgb);
}

/* ---- GL area ---- */

static void on_realize(GtkGLArea *area, StudioWindow *w)
{
	gtk_gl_area_make_current(area);
	if (gtk_gl_area_get_error(area)) {
		GError *e = gtk_gl_area_get_error(area);
		w->gl_error = g_strdup(e->message);
		studio_window_error(w, GTK_MESSAGE_ERROR, "OpenGL: %s", e->message);
		return;
	}
	struct umb_err err = { 0 };
	if (umb_gl_new(epoxy_get_proc, &w->gl, &err)) {
		w->gl_error = g_strdup(err.msg);
		gtk_gl_area_set_error(area, g_error_new(GDK_GL_ERROR, GDK_GL_ERROR_NOT_AVAILABLE,
							"Umbra Studio cannot draw: %s", err.msg));
		studio_window_error(w, GTK_MESSAGE_ERROR, "OpenGL: %s", err.msg);
		return;
	}
	w->uploaded_gen = w->doc_gen - 1;
	g_message("GL renderer: %s, version %s", umb_gl_renderer(w->gl), umb_gl_version(w->gl));
}

static void on_unrealize(GtkGLArea *area, StudioWindow *w)
{
	gtk_gl_area_make_current(area);
	if (!gtk_gl_area_get_error(area))
		umb_gl_free(w->gl);
	w->gl = NULL;
}

static void gl_fail(StudioWindow *w, GtkGLArea *area, const struct umb_err *err)
{
	gtk_gl_area_set_error(area, g_error_new(GDK_GL_ERROR, GDK_GL_ERROR_NOT_AVAILABLE,
						"drawing failed: %s", err->msg));
	studio_window_error(w, GTK_MESSAGE_ERROR, "OpenGL drawing failed: %s", err->msg);
}

static gboolean on_render(GtkGLArea *area, GdkGLContext *ctx, StudioWindow *w)
{
	if (!w->gl || gtk_gl_area_get_error(area))
		return FALSE;
	static const uint8_t bg[4] = { 255, 255, 255, 255 };
	int sc = gtk_widget_get_scale_factor(GTK_WIDGET(area));
	int W = gtk_widget_get_allocated_width(GTK_WIDGET(area));
	int H = gtk_widget_get_allocated_height(GTK_WIDGET(area));
	struct umb_err err = { 0 };
	umb_gl_clear(w->gl, bg);
	if (!w->doc) {
		w->render_count++;
		return TRUE;
	}
	if (w->uploaded_gen != w->doc_gen) {
		if (umb_gl_set_mesh(w->gl, w->doc->mesh, &err)) {
			gl_fail(w, area, &err);
			return FALSE;
		}
		w->uploaded_gen = w->doc_gen;
	}
	umb_gl_set_highlight(w->gl, w->doc->n_selected ? w->doc->selected : NULL, NULL, &err);
	struct umb_gl_style st;
	umb_gl_style_default(&st);
	st.line_width_px = sc;
	int panels = w->mode == STUDIO_MODE_SIX ? 6 : 1;
	for (int k = 0; k < panels; k++) {
		int r[4];
		struct umb_gl_camera cam;
		studio_view_rect(w, W, H, panels == 6 ? k : -1, r);
		studio_view_panel_camera(w, panels == 6 ? k : -1, &cam);
		st.mode = UMB_GL_MODE_COLORS;
		st.edges = 1;
		st.normals = 0;
		switch (w->mode) {
		case STUDIO_MODE_SIX:
			umb_gl_set_illum(w->gl, &w->doc->six[k], &err);
			break;
		case STUDIO_MODE_DIR:
			if (w->doc->one_ok)
				umb_gl_set_illum(w->gl, &w->doc->one, &err);
			break;
		case STUDIO_MODE_NORMALS:
			st.mode = UMB_GL_MODE_NDOTV;
			st.normals = 1;
			st.normal_rgb[0] = 20, st.normal_rgb[1] = 20, st.normal_rgb[2] = 20;
			break;
		case STUDIO_MODE_WIREFRAME:
			st.edges = 2;
			set_colors(w, NULL, &err);
			break;
		case STUDIO_MODE_LITFRAC:
			set_colors(w, w->doc->one_ok ? &w->doc->one : NULL, &err);
			break;
		default:
			st.mode = UMB_GL_MODE_SHADED;
			set_colors(w, NULL, &err);
			break;
		}
		if (umb_gl_draw(w->gl, &cam, &st, r[0] * sc, (H - r[1] - r[3]) * sc, r[2] * sc, r[3] * sc,
				&err)) {
			gl_fail(w, area, &err);
			return FALSE;
		}
	}
	w->render_count++;
	return TRUE;
}

/* ---- opening ---- */

gboolean studio_window_open(StudioWindow *w, const char *path)
{
	return studio_window_open_with(w, path, &w->load_opts);
}

gboolean studio_window_open_with(StudioWindow *w, const char *path, const struct umb_mesh_load_options *opts)
{
	struct studio_doc *d = NULL;
	struct umb_err err = { 0 };
	studio_window_status(w, "Loading %s …", path);
	if (studio_doc_open(path, w->materials_arg, opts, &d, &err)) {
		if (strstr(err.msg, path)) /* the loader's messages name the file already */
			studio_window_error(w, GTK_MESSAGE_ERROR, "Cannot open the mesh: %s", err.msg);
		else
			studio_window_error(w, GTK_MESSAGE_ERROR, "Cannot open %s: %s", path, err.msg);
		studio_window_status(w, "Open failed: %s", path);
		return FALSE;
	}
	studio_doc_free(w->doc);
	w->doc = d;
	w->picked = -1;
	w->picked_panel = -1;
	if (!w->gl_error) /* keep a GL error in sight: nothing can be drawn */
		gtk_info_bar_set_revealed(GTK_INFO_BAR(w->infobar), FALSE);
	double az = gtk_adjustment_get_value(w->az_adj) * G_PI / 180, el = gtk_adjustment_get_value(w->el_adj) * G_PI / 180;
	double u[3] = { cos(el) * cos(az), cos(el) * sin(az), sin(el) };
	studio_doc_set_dir(d, u, &err);
	studio_view_camera_iso(w);
	studio_window_update_materials_combo(w);
	studio_window_doc_changed(w);
	GtkRecentManager *rm = gtk_recent_manager_get_default();
	char *uri = g_filename_to_uri(path, NULL, NULL);
	if (uri && !g_path_is_absolute(path)) {
		g_free(uri);
		char *abs = g_canonicalize_filename(path, NULL);
		uri = g_filename_to_uri(abs, NULL, NULL);
		g_free(abs);
	}
	if (uri)
		gtk_recent_manager_add_item(rm, uri);
	g_free(uri);
	studio_window_status(w, "Opened %s: %zu facets, %zu materials%s", path, d->mesh->n_facets,
			     d->mesh->n_materials, d->materials_path ? "" : " (no materials file found)");
	if (d->valid.degenerate + d->valid.duplicate)
		studio_window_error(w, GTK_MESSAGE_WARNING, "%s: %zu degenerate and %zu duplicate triangles were dropped on load (first at file triangle %zd)",
				    path, d->valid.degenerate, d->valid.duplicate,
				    d->valid.first_degenerate != SIZE_MAX ? (ssize_t)d->valid.first_degenerate
									   : (ssize_t)d->valid.first_duplicate);
	return TRUE;
}

gboolean studio_window_open_table(StudioWindow *w, const char *path)
{
	struct umb_table *t = NULL;
	struct umb_err err = { 0 };
	if (umb_table_open(path, 0, &t, &err)) {
		studio_window_error(w, GTK_MESSAGE_ERROR, "Cannot open table %s: %s", path, err.msg);
		return FALSE;
	}
	if (t->part_count != 1) {
		studio_window_error(w, GTK_MESSAGE_ERROR, "Cannot show %s: it is part %u of %u (merge the parts first)",
				    path, t->part_index + 1, t->part_count);
		umb_table_free(t);
		return FALSE;
	}
	umb_table_free(w->table);
	w->table = t;
	g_free(w->table_path);
	w->table_path = g_strdup(path);
	GtkComboBoxText *c = GTK_COMBO_BOX_TEXT(w->channel_combo);
	gtk_combo_box_text_remove_all(c);
	for (size_t i = 0; i < t->n_channels; i++) {
		char *lab = g_strdup_printf("%s (%s)", t->channels[i].name, t->channels[i].unit);
		gtk_combo_box_text_append(c, t->channels[i].name, lab);
		g_free(lab);
	}
	gtk_combo_box_set_active(GTK_COMBO_BOX(c), 0);
	studio_window_plot_changed(w);
	studio_window_status(w, "Table %s: %s, %zu x %zu directions, %zu channels", path, t->kind,
			     t->n_az, t->n_el, t->n_channels);
	return TRUE;
}

void studio_window_set_mode(StudioWindow *w, enum studio_mode mode)
{
	static const char *ids[] = { "shaded", "wireframe", "normals", "materials", "six", "dir", "litfrac" };
	gtk_combo_box_set_active_id(GTK_COMBO_BOX(w->mode_combo), ids[mode]);
}

static void on_mode_changed(GtkComboBox *c, StudioWindow *w)
{
	static const char *ids[] = { "shaded", "wireframe", "normals", "materials", "six", "dir", "litfrac" };
	const char *id = gtk_combo_box_get_active_id(c);
	for (int i = 0; id && i < 7; i++)
		if (!strcmp(id, ids[i]))
			w->mode = (enum studio_mode)i;
	gtk_widget_set_sensitive(w->dir_box, w->mode == STUDIO_MODE_DIR || w->mode == STUDIO_MODE_LITFRAC);
	if ((w->mode == STUDIO_MODE_DIR || w->mode == STUDIO_MODE_LITFRAC) && w->doc && w->doc->one_ok)
		studio_view_camera_from(w, w->doc->one_dir, NULL);
	gtk_widget_queue_draw(w->glarea);
	gtk_widget_queue_draw(w->hud);
}

void studio_window_dir_changed_cb(GtkAdjustment *adj, StudioWindow *w)
{
	if (!w->doc)
		return;
	double az = gtk_adjustment_get_value(w->az_adj) * G_PI / 180, el = gtk_adjustment_get_value(w->el_adj) * G_PI / 180;
	double u[3] = { cos(el) * cos(az), cos(el) * sin(az), sin(el) };
	struct umb_err err = { 0 };
	if (studio_doc_set_dir(w->doc, u, &err)) {
		studio_window_error(w, GTK_MESSAGE_ERROR, "Illumination: %s", err.msg);
		return;
	}
	if (w->mode == STUDIO_MODE_DIR || w->mode == STUDIO_MODE_LITFRAC)
		studio_view_camera_from(w, u, NULL);
	studio_window_update_facet_info(w);
	gtk_widget_queue_draw(w->glarea);
	gtk_widget_queue_draw(w->hud);
}

static gboolean on_albedo_draw(GtkWidget *wid, cairo_t *cr, StudioWindow *w)
{
	studio_albedo_draw(w->albedo, cr, gtk_widget_get_allocated_width(wid), gtk_widget_get_allocated_height(wid));
	return FALSE;
}

static void on_albedo_orbit(GtkSpinButton *b, StudioWindow *w)
{
	if (!w->albedo)
		return;
	w->albedo->alt_km = gtk_spin_button_get_value(GTK_SPIN_BUTTON(w->albedo_alt));
	w->albedo->inc_deg = gtk_spin_button_get_value(GTK_SPIN_BUTTON(w->albedo_inc));
	w->albedo->n_hist = 0;
	studio_albedo_step(w->albedo, 0);
	gtk_widget_queue_draw(w->albedo_area);
}

static void albedo_page(StudioWindow *w)
{
	GtkWidget *box = gtk_box_new(GTK_ORIENTATION_VERTICAL, 0);
	/* a flow box, as the other toolbars: its groups wrap in a narrow window */
	GtkWidget *bar = gtk_flow_box_new();
	gtk_flow_box_set_selection_mode(GTK_FLOW_BOX(bar), GTK_SELECTION_NONE);
	gtk_flow_box_set_column_spacing(GTK_FLOW_BOX(bar), 6);
	gtk_flow_box_set_row_spacing(GTK_FLOW_BOX(bar), 4);
	gtk_flow_box_set_max_children_per_line(GTK_FLOW_BOX(bar), 8);
	gtk_container_set_border_width(GTK_CONTAINER(bar), 4);
	GtkWidget *orbit = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 6);
	GtkWidget *open = gtk_button_new_with_label("Open albedo…");
	gtk_actionable_set_action_name(GTK_ACTIONABLE(open), "win.albedo-open-dialog");
	GtkWidget *play = gtk_button_new_with_label("Play / Pause");
	gtk_actionable_set_action_name(GTK_ACTIONABLE(play), "win.albedo-play");
	w->albedo_alt = gtk_spin_button_new_with_range(200, 40000, 50);
	gtk_spin_button_set_value(GTK_SPIN_BUTTON(w->albedo_alt), 700);
	w->albedo_inc = gtk_spin_button_new_with_range(0, 180, 1);
	gtk_spin_button_set_value(GTK_SPIN_BUTTON(w->albedo_inc), 98);
	g_signal_connect(w->albedo_alt, "value-changed", G_CALLBACK(on_albedo_orbit), w);
	g_signal_connect(w->albedo_inc, "value-changed", G_CALLBACK(on_albedo_orbit), w);
	GtkWidget *files = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 6);
	gtk_box_pack_start(GTK_BOX(files), open, FALSE, FALSE, 0);
	gtk_box_pack_start(GTK_BOX(files), play, FALSE, FALSE, 0);
	gtk_box_pack_start(GTK_BOX(orbit), gtk_label_new("orbit altitude (km)"), FALSE, FALSE, 0);
	gtk_box_pack_start(GTK_BOX(orbit), w->albedo_alt, FALSE, FALSE, 0);
	gtk_box_pack_start(GTK_BOX(orbit), gtk_label_new("inclination (deg)"), FALSE, FALSE, 0);
	gtk_box_pack_start(GTK_BOX(orbit), w->albedo_inc, FALSE, FALSE, 0);
	gtk_widget_set_halign(files, GTK_ALIGN_START);
	gtk_widget_set_halign(orbit, GTK_ALIGN_START);
	gtk_container_add(GTK_CONTAINER(bar), files);
	gtk_container_add(GTK_CONTAINER(bar), orbit);
	w->albedo_area = gtk_drawing_area_new();
	gtk_widget_set_vexpand(w->albedo_area, TRUE);
	g_signal_connect(w->albedo_area, "draw", G_CALLBACK(on_albedo_draw), w);
	gtk_box_pack_start(GTK_BOX(box), bar, FALSE, FALSE, 0);
	gtk_box_pack_start(GTK_BOX(box), w->albedo_area, TRUE, TRUE, 0);
	gtk_widget_show_all(box);
	gtk_notebook_append_page(GTK_NOTEBOOK(w->notebook), box, gtk_label_new("Albedo"));
}

/* ---- force map tab ---- */

void studio_window_plot_changed(StudioWindow *w)
{
	w->plot.table = w->table;
	w->plot.channel = gtk_combo_box_get_active(GTK_COMBO_BOX(w->channel_combo));
	const char *k = gtk_combo_box_get_active_id(GTK_COMBO_BOX(w->plot_combo));
	w->plot.kind = !k || !strcmp(k, "map") ? STUDIO_PLOT_MAP : !strcmp(k, "az") ? STUDIO_PLOT_ALONG_AZ : STUDIO_PLOT_ALONG_EL;
	w->plot.cut_deg = gtk_adjustment_get_value(w->cut_adj);
	g_free((char *)w->plot.title);
	w->plot.title = w->table_path ? g_path_get_basename(w->table_path) : NULL;
	gtk_widget_set_sensitive(w->cut_spin, w->plot.kind != STUDIO_PLOT_MAP);
	gtk_widget_queue_draw(w->plot_area);
	studio_window_update_actions(w);
}

static void on_plot_combo(GtkWidget *c, StudioWindow *w)
{
	studio_window_plot_changed(w);
}

static gboolean on_plot_draw(GtkWidget *wid, cairo_t *cr, StudioWindow *w)
{
	studio_plot_draw(&w->plot, cr, gtk_widget_get_allocated_width(wid), gtk_widget_get_allocated_height(wid));
	return FALSE;
}

static gboolean on_plot_motion(GtkWidget *wid, GdkEventMotion *ev, StudioWindow *w)
{
	double az, el, v;
	if (studio_plot_probe(&w->plot, gtk_widget_get_allocated_width(wid), gtk_widget_get_allocated_height(wid),
			      ev->x, ev->y, &az, &el, &v)) {
		char buf[160];
		const struct umb_table_channel *ch = &w->table->channels[w->plot.channel];
		studio_snprintf(buf, sizeof buf, "az %7.2f°  el %6.2f°   %s = %.5g %s", az, el, ch->name, v, ch->unit);
		gtk_label_set_text(GTK_LABEL(w->plot_readout), buf);
		w->plot.cursor = 1;
		w->plot.cursor_az_deg = az;
		w->plot.cursor_el_deg = el;
	} else {
		gtk_label_set_text(GTK_LABEL(w->plot_readout), "");
		w->plot.cursor = 0;
	}
	gtk_widget_queue_draw(wid);
	return FALSE;
}

/* ---- drag and drop ---- */

static void on_drop(GtkWidget *wid, GdkDragContext *ctx, int x, int y, GtkSelectionData *data,
		    guint info, guint time, StudioWindow *w)
{
	char **uris = gtk_selection_data_get_uris(data);
	if (uris && uris[0]) {
		char *fn = g_filename_from_uri(uris[0], NULL, NULL);
		if (fn && studio_dialog_confirm_discard(w, "opening another mesh", 0))
			studio_window_open(w, fn);
		g_free(fn);
	}
	g_strfreev(uris);
	gtk_drag_finish(ctx, TRUE, FALSE, time);
}

/* ---- construction ---- */

/* The window manager's close button, Ctrl+W (win.close): edits not saved and a
 * running table job are not dropped without asking. */
static gboolean on_delete(GtkWidget *wid, GdkEvent *ev, StudioWindow *w)
{
	return !studio_dialog_confirm_discard(w, "closing the window", 1);
}

static void studio_window_dispose(GObject *obj)
{
	StudioWindow *w = STUDIO_WINDOW(obj);
	if (w->job.running)
		studio_jobs_cancel(w);
	if (w->albedo_timer)
		g_source_remove(w->albedo_timer);
	w->albedo_timer = 0;
	G_OBJECT_CLASS(studio_window_parent_class)->dispose(obj);
}

static void studio_window_finalize(GObject *obj)
{
	StudioWindow *w = STUDIO_WINDOW(obj);
	studio_doc_free(w->doc);
	umb_table_free(w->table);
	studio_albedo_free(w->albedo);
	g_free(w->table_path);
	g_free((char *)w->plot.title);
	g_free(w->gl_error);
	g_free(w->last_error);
	g_free(w->last_question);
	g_free(w->job_status);
	g_free(w->job_message);
	g_free(w->job_out);
	g_free(w->materials_arg);
	G_OBJECT_CLASS(studio_window_parent_class)->finalize(obj);
}

static void studio_window_init(StudioWindow *w)
{
	gtk_widget_init_template(GTK_WIDGET(w));
	w->picked = -1;
	w->picked_panel = -1;
	w->mode = STUDIO_MODE_SHADED;
	w->job_status = g_strdup("none");
	studio_actions_install(w);
	gtk_gl_area_set_required_version(GTK_GL_AREA(w->glarea), 3, 3);
	gtk_widget_add_events(w->plot_area, GDK_POINTER_MOTION_MASK | GDK_LEAVE_NOTIFY_MASK);
	g_signal_connect(w->glarea, "realize", G_CALLBACK(on_realize), w);
	g_signal_connect(w->glarea, "unrealize", G_CALLBACK(on_unrealize), w);
	g_signal_connect(w->glarea, "render", G_CALLBACK(on_render), w);
	g_signal_connect(w->hud, "draw", G_CALLBACK(studio_view_hud_draw), w);
	studio_input_connect(w);
	g_signal_connect(w->infobar, "response", G_CALLBACK(on_infobar_response), w);
	g_signal_connect(w->mode_combo, "changed", G_CALLBACK(on_mode_changed), w);
	g_signal_connect(w->az_adj, "value-changed", G_CALLBACK(studio_window_dir_changed_cb), w);
	g_signal_connect(w->el_adj, "value-changed", G_CALLBACK(studio_window_dir_changed_cb), w);
	g_signal_connect(w->channel_combo, "changed", G_CALLBACK(on_plot_combo), w);
	g_signal_connect(w->plot_combo, "changed", G_CALLBACK(on_plot_combo), w);
	g_signal_connect(w->cut_adj, "value-changed", G_CALLBACK(on_plot_combo), w);
	g_signal_connect(w->plot_area, "draw", G_CALLBACK(on_plot_draw), w);
	g_signal_connect(w->plot_area, "motion-notify-event", G_CALLBACK(on_plot_motion), w);
	albedo_page(w);
	studio_dialogs_header_menus(w);
	gtk_drag_dest_set(GTK_WIDGET(w), GTK_DEST_DEFAULT_ALL, NULL, 0, GDK_ACTION_COPY);
	gtk_drag_dest_add_uri_targets(GTK_WIDGET(w));
	g_signal_connect(w, "drag-data-received", G_CALLBACK(on_drop), w);
	g_signal_connect(w, "delete-event", G_CALLBACK(on_delete), w);
	/* keyboard focus on the view, not on the first selectable label */
	gtk_window_set_focus(GTK_WINDOW(w), w->glarea);
	gtk_combo_box_set_active_id(GTK_COMBO_BOX(w->mode_combo), "shaded");
	gtk_combo_box_set_active_id(GTK_COMBO_BOX(w->plot_combo), "map");
	on_mode_changed(GTK_COMBO_BOX(w->mode_combo), w);
	studio_window_update_actions(w);
}

static void studio_window_class_init(StudioWindowClass *klass)
{
	GtkWidgetClass *wc = GTK_WIDGET_CLASS(klass);
	G_OBJECT_CLASS(klass)->dispose = studio_window_dispose;
	G_OBJECT_CLASS(klass)->finalize = studio_window_finalize;
	gtk_widget_class_set_template_from_resource(wc, "/org/umbra/Studio/studio-window.ui");
#define CHILD(n) gtk_widget_class_bind_template_child(wc, StudioWindow, n)
	CHILD(header); CHILD(infobar); CHILD(info_label); CHILD(report_label); CHILD(check_label);
	CHILD(facet_label); CHILD(material_combo); CHILD(assign_button); CHILD(selmat_button);
	CHILD(notebook); CHILD(mode_combo); CHILD(overlay); CHILD(glarea); CHILD(hud); CHILD(dir_box);
	CHILD(az_scale); CHILD(el_scale); CHILD(channel_combo); CHILD(plot_combo); CHILD(cut_spin);
	CHILD(plot_readout); CHILD(plot_area); CHILD(export_button); CHILD(status_label); CHILD(job_progress); CHILD(job_cancel);
	CHILD(az_adj); CHILD(el_adj); CHILD(cut_adj);
#undef CHILD
}

StudioWindow *studio_window_new(GtkApplication *app)
{
	return g_object_new(STUDIO_TYPE_WINDOW, "application", app, NULL);
}
