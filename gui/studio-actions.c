/* Umbra Studio: the window's GActions (see studio-window.h).  Every command
 * of the window is one of these ("win.NAME"), so menus, buttons, shortcuts
 * and the headless --action script run the same code; the dialogs
 * (studio-dialogs.c) end in them too. */
#include "studio-window.h"
#include "studio-num.h"
#include "studio-view.h"

#include <math.h>
#include <string.h>

/* ---- actions ---- */

static void report_edit(StudioWindow *w, enum umb_status st, const struct umb_err *err, const char *what)
{
	if (st)
		studio_window_error(w, GTK_MESSAGE_ERROR, "%s: %s", what, err->msg);
	studio_window_doc_changed(w);
}

static void act_check(GSimpleAction *a, GVariant *p, gpointer user)
{
	StudioWindow *w = user;
	struct umb_err err = { 0 };
	if (!w->doc)
		return;
	gint64 t0 = g_get_monotonic_time();
	if (studio_doc_check(w->doc, &err) || studio_doc_update_masks(w->doc, &err)) {
		studio_window_error(w, GTK_MESSAGE_ERROR, "Check of %s: %s", w->doc->path, err.msg);
		return;
	}
	studio_window_status(w, "Orientation check: %zu suspect facet%s in %zu patches (%.2f s)",
			     w->doc->orient.n_suspects, w->doc->orient.n_suspects == 1 ? "" : "s",
			     w->doc->orient.n_patches, (g_get_monotonic_time() - t0) * 1e-6);
	studio_window_doc_changed(w);
}

static void act_flip_suspects(GSimpleAction *a, GVariant *p, gpointer user)
{
	StudioWindow *w = user;
	struct umb_err err = { 0 };
	if (!w->doc)
		return;
	if (!w->doc->checked && studio_doc_check(w->doc, &err)) {
		studio_window_error(w, GTK_MESSAGE_ERROR, "Check: %s", err.msg);
		return;
	}
	const struct umb_orient_report *r = &w->doc->orient;
	if (!r->n_suspects) {
		studio_window_status(w, "No suspect facets to flip.");
		return;
	}
	size_t *list = g_new(size_t, r->n_suspects);
	for (size_t i = 0; i < r->n_suspects; i++)
		list[i] = r->suspects[i].facet;
	size_t n = r->n_suspects;
	enum umb_status st = studio_doc_apply(w->doc, studio_edit_flip(list, n), &err);
	g_free(list);
	report_edit(w, st, &err, "Flip");
	if (!st)
		studio_window_status(w, "Flipped %zu facet%s; re-checked: %zu suspects left", n, n == 1 ? "" : "s",
				     w->doc->orient.n_suspects);
}

static void flip_list(StudioWindow *w, size_t *list, size_t n)
{
	struct umb_err err = { 0 };
	if (!n) {
		studio_window_status(w, "Nothing selected to flip.");
		return;
	}
	enum umb_status st = studio_doc_apply(w->doc, studio_edit_flip(list, n), &err);
	report_edit(w, st, &err, "Flip");
	if (!st)
		studio_window_status(w, "Flipped %zu facet%s", n, n == 1 ? "" : "s");
}

static void act_flip_selected(GSimpleAction *a, GVariant *p, gpointer user)
{
	StudioWindow *w = user;
	if (!w->doc)
		return;
	size_t n;
	size_t *list = studio_doc_selection(w->doc, &n);
	flip_list(w, list, n);
	g_free(list);
}

/* "2,3,17": mesh facet indices */
static size_t *parse_list(const char *s, size_t *n)
{
	char **parts = g_strsplit(s, ",", -1);
	size_t c = 0, *list = g_new(size_t, g_strv_length(parts) + 1);
	for (char **q = parts; *q; q++) {
		char *end;
		guint64 v = g_ascii_strtoull(*q, &end, 10);
		if (end != *q && !*end)
			list[c++] = (size_t)v;
	}
	g_strfreev(parts);
	*n = c;
	return list;
}

static void act_flip(GSimpleAction *a, GVariant *p, gpointer user)
{
	StudioWindow *w = user;
	if (!w->doc)
		return;
	size_t n;
	size_t *list = parse_list(g_variant_get_string(p, NULL), &n);
	flip_list(w, list, n);
	g_free(list);
}

static void act_select(GSimpleAction *a, GVariant *p, gpointer user)
{
	StudioWindow *w = user;
	if (!w->doc)
		return;
	size_t n;
	size_t *list = parse_list(g_variant_get_string(p, NULL), &n);
	studio_doc_select_none(w->doc);
	for (size_t i = 0; i < n; i++)
		studio_doc_select(w->doc, list[i], 1);
	if (n)
		w->picked = (long)list[0], w->picked_panel = -1;
	g_free(list);
	studio_window_doc_changed(w);
}

static void act_select_box(GSimpleAction *a, GVariant *p, gpointer user)
{
	/* "X0,Y0,X1,Y1" in pixels of the 3D view (origin top-left) */
	StudioWindow *w = user;
	double b[4];
	if (!studio_parse_numbers(g_variant_get_string(p, NULL), ',', b, 4)) {
		studio_window_error(w, GTK_MESSAGE_ERROR, "select-box '%s': expected X0,Y0,X1,Y1",
				    g_variant_get_string(p, NULL));
		return;
	}
	studio_input_box_select(w, b[0], b[1], b[2], b[3], 0);
}

/* Undo (redo = 0) or redo the last edit and say which. */
static void undo_redo(StudioWindow *w, int redo)
{
	struct umb_err err = { 0 };
	GPtrArray *stack = w->doc ? (redo ? w->doc->redo : w->doc->undo) : NULL;
	if (!stack || !stack->len)
		return;
	struct studio_edit *e = g_ptr_array_index(stack, stack->len - 1);
	char *label = g_strdup(e->label);
	enum umb_status st = redo ? studio_doc_redo(w->doc, &err) : studio_doc_undo(w->doc, &err);
	report_edit(w, st, &err, redo ? "Redo" : "Undo");
	studio_window_status(w, "%s: %s", redo ? "Redone" : "Undone", label);
	g_free(label);
}

static void act_undo(GSimpleAction *a, GVariant *p, gpointer user)
{
	undo_redo(user, 0);
}

static void act_redo(GSimpleAction *a, GVariant *p, gpointer user)
{
	undo_redo(user, 1);
}

static void act_select_suspects(GSimpleAction *a, GVariant *p, gpointer user)
{
	StudioWindow *w = user;
	if (!w->doc)
		return;
	studio_doc_select_suspects(w->doc);
	studio_window_doc_changed(w);
}

static void act_select_none(GSimpleAction *a, GVariant *p, gpointer user)
{
	StudioWindow *w = user;
	if (!w->doc)
		return;
	studio_doc_select_none(w->doc);
	studio_window_doc_changed(w);
}

static void act_select_component(GSimpleAction *a, GVariant *p, gpointer user)
{
	StudioWindow *w = user;
	struct umb_mesh_edges *e = NULL;
	struct umb_err err = { 0 };
	if (!w->doc || !w->doc->n_selected)
		return;
	if (umb_mesh_edges_build(w->doc->mesh, &e, &err)) {
		studio_window_error(w, GTK_MESSAGE_ERROR, "Select component: %s", err.msg);
		return;
	}
	uint8_t *comp = g_malloc0(e->n_components);
	for (size_t k = 0; k < w->doc->mesh->n_facets; k++)
		if (w->doc->selected[k])
			comp[e->component[k]] = 1;
	for (size_t k = 0; k < w->doc->mesh->n_facets; k++)
		if (comp[e->component[k]])
			studio_doc_select(w->doc, k, 1);
	g_free(comp);
	umb_mesh_edges_free(e);
	studio_window_doc_changed(w);
}

static void assign_material(StudioWindow *w, const char *name)
{
	struct umb_err err = { 0 };
	if (!w->doc)
		return;
	if (!name || !*name) {
		studio_window_error(w, GTK_MESSAGE_ERROR, "Assign material: type or pick a material name first");
		return;
	}
	if (!w->doc->n_selected) {
		studio_window_error(w, GTK_MESSAGE_ERROR, "Assign material %s: select facets first (click, Ctrl+click, Component, Suspects)", name);
		return;
	}
	size_t n;
	size_t *list = studio_doc_selection(w->doc, &n);
	uint32_t m = studio_doc_material_index(w->doc, name);
	enum umb_status st = studio_doc_apply(w->doc, studio_edit_material(w->doc, list, n, m), &err);
	g_free(list);
	studio_window_update_materials_combo(w);
	report_edit(w, st, &err, "Assign material");
	if (!st)
		studio_window_status(w, "Assigned %s to %zu facet%s", name, n, n == 1 ? "" : "s");
}

static void act_assign_material(GSimpleAction *a, GVariant *p, gpointer user)
{
	assign_material(user, g_variant_get_string(p, NULL));
}

static void on_assign_clicked(GtkButton *b, StudioWindow *w)
{
	GtkEntry *entry = GTK_ENTRY(gtk_bin_get_child(GTK_BIN(w->material_combo)));
	char *name = g_strdup(gtk_entry_get_text(entry));
	assign_material(w, g_strstrip(name));
	g_free(name);
}

/* Enter in the material name: Assign, when it can be pressed (facets selected) */
static void on_material_activate(GtkEntry *e, StudioWindow *w)
{
	if (gtk_widget_is_sensitive(w->assign_button))
		on_assign_clicked(GTK_BUTTON(w->assign_button), w);
	else
		studio_window_status(w, "Assign: select facets first (click, Ctrl+click, a box or Suspects)");
}

static void on_selmat_clicked(GtkButton *b, StudioWindow *w)
{
	if (!w->doc)
		return;
	GtkEntry *entry = GTK_ENTRY(gtk_bin_get_child(GTK_BIN(w->material_combo)));
	const char *name = gtk_entry_get_text(entry);
	for (size_t i = 0; i < w->doc->mesh->n_materials; i++)
		if (!strcmp(w->doc->mesh->material_names[i], name)) {
			studio_doc_select_material(w->doc, (uint32_t)i);
			studio_window_doc_changed(w);
			return;
		}
	studio_window_error(w, GTK_MESSAGE_ERROR, "Select material: the mesh has no material '%s'", name);
}

void studio_window_save(StudioWindow *w, const char *mesh_out)
{
	struct umb_err err = { 0 };
	char *mat = NULL;
	const char *dot = strrchr(mesh_out, '.');
	char *stem = dot ? g_strndup(mesh_out, (gsize)(dot - mesh_out)) : g_strdup(mesh_out);
	mat = g_strconcat(stem, ".materials.ini", NULL);
	g_free(stem);
	if (studio_doc_save(w->doc, mesh_out, mat, &err))
		studio_window_error(w, GTK_MESSAGE_ERROR, "Cannot save %s: %s", mesh_out, err.msg);
	else
		studio_window_status(w, "Saved %s and %s", mesh_out, mat);
	g_free(mat);
	studio_window_doc_changed(w);
}

static void act_save_to(GSimpleAction *a, GVariant *p, gpointer user)
{
	StudioWindow *w = user;
	if (w->doc)
		studio_window_save(w, g_variant_get_string(p, NULL));
}

/* "PATH|UNIT|SCALE" (UNIT m, mm, cm or in; SCALE optional, default 1) */
static void act_open_with_units(GSimpleAction *a, GVariant *p, gpointer user)
{
	StudioWindow *w = user;
	const char *arg = g_variant_get_string(p, NULL);
	char **f = g_strsplit(arg, "|", 3);
	struct umb_mesh_load_options o = w->load_opts;
	char *end = NULL;
	o.scale = 1;
	if (!f[0] || !*f[0] || !f[1]) {
		studio_window_error(w, GTK_MESSAGE_ERROR, "open-with-units '%s': expected PATH|UNIT|SCALE", arg);
	} else if (umb_mesh_unit_parse(f[1], &o.unit)) {
		studio_window_error(w, GTK_MESSAGE_ERROR, "open-with-units '%s': unit '%s': expected m, mm, cm or in", arg, f[1]);
	} else if (f[2] && *f[2] && ((o.scale = g_ascii_strtod(f[2], &end)), *end || !(o.scale > 0) || !isfinite(o.scale))) {
		studio_window_error(w, GTK_MESSAGE_ERROR, "open-with-units '%s': scale '%s' is not a positive number", arg, f[2]);
	} else {
		studio_window_open_with(w, f[0], &o);
	}
	g_strfreev(f);
}

static void act_open_file(GSimpleAction *a, GVariant *p, gpointer user)
{
	studio_window_open(user, g_variant_get_string(p, NULL));
}

static void act_close(GSimpleAction *a, GVariant *p, gpointer user)
{
	gtk_window_close(GTK_WINDOW(user)); /* as the window manager's close button */
}

static void act_answer(GSimpleAction *a, GVariant *p, gpointer user)
{
	StudioWindow *w = user;
	const char *v = g_variant_get_string(p, NULL);
	if (!strcmp(v, "cancel"))
		w->answer = GTK_RESPONSE_CANCEL;
	else if (!strcmp(v, "discard"))
		w->answer = GTK_RESPONSE_REJECT;
	else
		studio_window_error(w, GTK_MESSAGE_ERROR, "answer=%s: expected cancel or discard", v);
}

static void act_open_table_file(GSimpleAction *a, GVariant *p, gpointer user)
{
	StudioWindow *w = user;
	if (studio_window_open_table(w, g_variant_get_string(p, NULL)))
		gtk_notebook_set_current_page(GTK_NOTEBOOK(w->notebook), 1);
}

static void act_view(GSimpleAction *a, GVariant *p, gpointer user)
{
	StudioWindow *w = user;
	const char *v = g_variant_get_string(p, NULL);
	double az, el, ae[2];
	if (!strcmp(v, "six"))
		studio_window_set_mode(w, STUDIO_MODE_SIX);
	else if (!strcmp(v, "normals"))
		studio_window_set_mode(w, STUDIO_MODE_NORMALS);
	else if (!strcmp(v, "shaded"))
		studio_window_set_mode(w, STUDIO_MODE_SHADED);
	else if (!strcmp(v, "wireframe"))
		studio_window_set_mode(w, STUDIO_MODE_WIREFRAME);
	else if (!strcmp(v, "materials"))
		studio_window_set_mode(w, STUDIO_MODE_MATERIALS);
	else if ((!strncmp(v, "dir:", 4) || !strncmp(v, "litfrac:", 8)) &&
		 studio_parse_numbers(strchr(v, ':') + 1, ',', ae, 2)) {
		az = ae[0], el = ae[1];
		gtk_adjustment_set_value(w->az_adj, az);
		gtk_adjustment_set_value(w->el_adj, el);
		studio_window_dir_changed_cb(w->az_adj, w);
		studio_window_set_mode(w, v[0] == 'd' ? STUDIO_MODE_DIR : STUDIO_MODE_LITFRAC);
	} else {
		studio_window_error(w, GTK_MESSAGE_ERROR, "Unknown view '%s' (six, dir:AZ,EL, litfrac:AZ,EL, normals, shaded, wireframe, materials)", v);
		return;
	}
	gtk_notebook_set_current_page(GTK_NOTEBOOK(w->notebook), 0);
}

static void act_view_axis(GSimpleAction *a, GVariant *p, gpointer user)
{
	StudioWindow *w = user;
	const char *v = g_variant_get_string(p, NULL);
	double e[3] = { 0, 0, 0 };
	if (!w->doc)
		return;
	if (!strcmp(v, "iso")) {
		studio_view_camera_iso(w);
	} else if (strlen(v) == 2 && strchr("xyz", v[1])) {
		e[v[1] - 'x'] = v[0] == '-' ? -1 : 1;
		studio_view_camera_from(w, e, NULL);
	}
	if (w->mode == STUDIO_MODE_SIX)
		studio_window_set_mode(w, STUDIO_MODE_SHADED);
	gtk_widget_queue_draw(w->glarea);
	gtk_widget_queue_draw(w->hud);
}

static void act_fit(GSimpleAction *a, GVariant *p, gpointer user)
{
	StudioWindow *w = user;
	if (!w->doc)
		return;
	double e[3] = { w->cam.eye_dir[0], w->cam.eye_dir[1], w->cam.eye_dir[2] };
	double up[3] = { w->cam.up[0], w->cam.up[1], w->cam.up[2] };
	studio_view_camera_from(w, e, up);
	gtk_widget_queue_draw(w->glarea);
	gtk_widget_queue_draw(w->hud);
}

static void act_generate_table(GSimpleAction *a, GVariant *p, gpointer user)
{
	StudioWindow *w = user;
	if (!w->doc) {
		studio_window_error(w, GTK_MESSAGE_ERROR, "Generate table: open a mesh first");
		return;
	}
	studio_jobs_dialog(w);
}

static void act_generate_table_to(GSimpleAction *a, GVariant *p, gpointer user)
{
	StudioWindow *w = user;
	struct studio_tablegen_request req;
	GError *ge = NULL;
	if (!w->doc) {
		studio_window_error(w, GTK_MESSAGE_ERROR, "Generate table: open a mesh first");
		return;
	}
	if (!studio_tablegen_request_parse(g_variant_get_string(p, NULL), &req, &ge)) {
		studio_window_error(w, GTK_MESSAGE_ERROR, "Generate table: %s", ge->message);
		g_error_free(ge);
		return;
	}
	studio_jobs_start(w, &req);
	studio_tablegen_request_clear(&req);
}

static void act_cancel_table(GSimpleAction *a, GVariant *p, gpointer user)
{
	studio_jobs_cancel(user);
}

static void act_export_plot(GSimpleAction *a, GVariant *p, gpointer user)
{
	StudioWindow *w = user;
	struct umb_err err = { 0 };
	const char *path = g_variant_get_string(p, NULL);
	if (!w->table) {
		studio_window_error(w, GTK_MESSAGE_ERROR, "Export plot %s: no table to plot", path);
		return;
	}
	if (studio_plot_export(&w->plot, path, STUDIO_PLOT_EXPORT_W, STUDIO_PLOT_EXPORT_H, &err))
		studio_window_error(w, GTK_MESSAGE_ERROR, "Export plot: %s", err.msg);
	else
		studio_window_status(w, "Plot written to %s", path);
}

static void act_save_view_to(GSimpleAction *a, GVariant *p, gpointer user)
{
	StudioWindow *w = user;
	const char *path = g_variant_get_string(p, NULL);
	GError *ge = NULL;
	if (!studio_window_save_view(w, path, &ge)) {
		studio_window_error(w, GTK_MESSAGE_ERROR, "Save view as image: %s", ge->message);
		g_error_free(ge);
	} else {
		studio_window_status(w, "3D view written to %s", path);
	}
}

static void act_plot(GSimpleAction *a, GVariant *p, gpointer user)
{
	/* "CHANNEL[:map|az|el[:CUT]]" */
	StudioWindow *w = user;
	char **parts = g_strsplit(g_variant_get_string(p, NULL), ":", 3);
	if (parts[0])
		gtk_combo_box_set_active_id(GTK_COMBO_BOX(w->channel_combo), parts[0]);
	if (parts[0] && parts[1])
		gtk_combo_box_set_active_id(GTK_COMBO_BOX(w->plot_combo), parts[1]);
	if (parts[0] && parts[1] && parts[2])
		gtk_adjustment_set_value(w->cut_adj, g_ascii_strtod(parts[2], NULL));
	g_strfreev(parts);
	gtk_notebook_set_current_page(GTK_NOTEBOOK(w->notebook), 1);
	studio_window_plot_changed(w);
}

static void act_shadows(GSimpleAction *a, GVariant *p, gpointer user)
{
	StudioWindow *w = user;
	struct umb_err err = { 0 };
	enum umb_illum_shadows mode;
	const char *text = g_variant_get_string(p, NULL);
	if (umb_illum_shadows_parse(text, &mode, &err)) {
		studio_window_error(w, GTK_MESSAGE_ERROR, "shadows '%s': expected sampled or exact", text);
		return;
	}
	if (!w->doc)
		return;
	enum umb_illum_shadows old = w->doc->shadows;
	gint64 t0 = g_get_monotonic_time();
	w->doc->shadows = mode;
	if (studio_doc_update_masks(w->doc, &err)) {
		w->doc->shadows = old;
		studio_window_error(w, GTK_MESSAGE_ERROR, "Shadows of %s: %s", w->doc->path, err.msg);
		return;
	}
	studio_window_status(w, "Shadows: %s (%.2f s)", umb_illum_shadows_str(mode),
			     (g_get_monotonic_time() - t0) * 1e-6);
	studio_window_doc_changed(w);
}

static void act_set_dir(GSimpleAction *a, GVariant *p, gpointer user)
{
	StudioWindow *w = user;
	double ae[2];
	if (studio_parse_numbers(g_variant_get_string(p, NULL), ',', ae, 2)) {
		gtk_adjustment_set_value(w->az_adj, ae[0]);
		gtk_adjustment_set_value(w->el_adj, ae[1]);
	} else {
		studio_window_error(w, GTK_MESSAGE_ERROR, "set-dir '%s': expected AZ,EL in degrees",
				    g_variant_get_string(p, NULL));
	}
}

/* ---- albedo view ---- */

void studio_window_albedo_open(StudioWindow *w, const char *path)
{
	struct studio_albedo *a = NULL;
	struct umb_err err = { 0 };
	if (studio_albedo_load(path, &a, &err)) {
		studio_window_error(w, GTK_MESSAGE_ERROR, "Cannot open the albedo grid: %s", err.msg);
		return;
	}
	studio_albedo_free(w->albedo);
	w->albedo = a;
	a->alt_km = gtk_spin_button_get_value(GTK_SPIN_BUTTON(w->albedo_alt));
	a->inc_deg = gtk_spin_button_get_value(GTK_SPIN_BUTTON(w->albedo_inc));
	studio_albedo_step(a, 0);
	gtk_notebook_set_current_page(GTK_NOTEBOOK(w->notebook), 2);
	gtk_widget_queue_draw(w->albedo_area);
	studio_window_status(w, "Albedo grid %s: %zu x %zu, global mean %.3f", path, a->rows, a->cols, a->global_mean);
}

static void act_albedo_open(GSimpleAction *a, GVariant *p, gpointer user)
{
	studio_window_albedo_open(user, g_variant_get_string(p, NULL));
}

#define ALBEDO_DT_S 60.0 /* simulated seconds per animation frame */

static gboolean albedo_tick(gpointer user)
{
	StudioWindow *w = user;
	if (!w->albedo)
		return G_SOURCE_CONTINUE;
	studio_albedo_step(w->albedo, ALBEDO_DT_S);
	gtk_widget_queue_draw(w->albedo_area);
	return G_SOURCE_CONTINUE;
}

static void act_albedo_play(GSimpleAction *a, GVariant *p, gpointer user)
{
	StudioWindow *w = user;
	if (w->albedo_timer) {
		g_source_remove(w->albedo_timer);
		w->albedo_timer = 0;
	} else {
		w->albedo_timer = g_timeout_add(40, albedo_tick, w);
	}
}

static void act_albedo_step(GSimpleAction *a, GVariant *p, gpointer user)
{
	StudioWindow *w = user;
	long n = strtol(g_variant_get_string(p, NULL), NULL, 10);
	for (long i = 0; w->albedo && i < n; i++)
		studio_albedo_step(w->albedo, ALBEDO_DT_S);
	gtk_widget_queue_draw(w->albedo_area);
}

/* Every action with the argument it takes (if any) and one line of help,
 * for `umbra-studio --help` (studio_actions_help). */
struct action_def {
	GActionEntry e;
	const char *arg;
	const char *help;
};

#define A(name, fn, arg, help) { { name, fn, arg ? "s" : NULL, NULL, NULL, { 0 } }, arg, help }
static const struct action_def win_actions[] = {
	A("open", studio_dialog_open_mesh, NULL, "Open dialog (with unit and scale)"),
	A("open-file", act_open_file, "PATH", "open a mesh"),
	A("open-with-units", act_open_with_units, "PATH|UNIT|SCALE", "open with unit m, mm, cm or in and a scale factor"),
	A("save", studio_dialog_save, NULL, "Save dialog"),
	A("save-to", act_save_to, "PATH", "save the mesh and PATH-stem.materials.ini"),
	A("save-view", studio_dialog_save_view, NULL, "Save view as image dialog"),
	A("save-view-to", act_save_view_to, "PATH.png", "write the 3D view (with scale bar and legend) as PNG"),
	A("close", act_close, NULL, "close the window (asks first when there are edits not saved or a table job runs)"),
	A("answer", act_answer, "cancel|discard", "the answer to the next such question, instead of asking"),
	A("open-table", studio_dialog_open_table, NULL, "Open table dialog"),
	A("open-table-file", act_open_table_file, "PATH", "show a table in the force-map tab"),
	A("check", act_check, NULL, "normal-orientation check"),
	A("flip-suspects", act_flip_suspects, NULL, "flip the facets the check found"),
	A("flip-selected", act_flip_selected, NULL, "flip the selected facets"),
	A("flip", act_flip, "I,J,...", "flip these facets (mesh facet indices)"),
	A("select", act_select, "I,J,...", "select these facets"),
	A("select-box", act_select_box, "X0,Y0,X1,Y1", "select what is seen in a rectangle (3D view pixels, top-left origin)"),
	A("select-suspects", act_select_suspects, NULL, "select the check's suspects"),
	A("select-none", act_select_none, NULL, "clear the selection"),
	A("select-component", act_select_component, NULL, "grow the selection to its connected components"),
	A("undo", act_undo, NULL, "undo the last edit"),
	A("redo", act_redo, NULL, "redo"),
	A("assign-material", act_assign_material, "NAME", "give the selected facets material NAME"),
	A("view", act_view, "MODE", "six, dir:AZ,EL, litfrac:AZ,EL (deg), normals, shaded, wireframe, materials"),
	A("view-axis", act_view_axis, "AXIS", "look from +x, -x, +y, -y, +z, -z or iso"),
	A("fit", act_fit, NULL, "fit the model in the view"),
	A("set-dir", act_set_dir, "AZ,EL", "source direction of the dir/litfrac views (deg, body frame)"),
	A("generate-table", act_generate_table, NULL, "Generate table dialog"),
	A("generate-table-to", act_generate_table_to, "SPEC",
	  "kind=srp|drag|area,step=DEG[,az=START:STEP:END][,el=...][,spacing=M][,bounces=N][,ref=X;Y;Z][,threads=N][,shadows=sampled|exact][,band=solar|ir][,speed_ratio=S|START:STEP:END][,adaptive=TOL],out=PATH"),
	A("shadows", act_shadows, "MODE",
	  "sampled (rays on cells of the spacing) or exact (lit polygons by clipping): the masks of the six/dir/litfrac views"),
	A("cancel-table", act_cancel_table, NULL, "cancel the table job (nothing written)"),
	A("plot", act_plot, "CHANNEL[:map|az|el[:CUT]]", "force-map plot of a channel (CUT in deg)"),
	A("export-plot", act_export_plot, "PATH.png|PATH.svg", "write the plot"),
	A("export-plot-dialog", studio_dialog_export_plot, NULL, "Export plot dialog"),
	A("albedo-open", act_albedo_open, "PATH", "open a CERES/TOMS albedo grid (CSV)"),
	A("albedo-open-dialog", studio_dialog_open_albedo, NULL, "Open albedo grid dialog"),
	A("albedo-play", act_albedo_play, NULL, "start/stop the albedo animation"),
	A("albedo-step", act_albedo_step, "N", "advance the albedo animation by N frames of 60 s"),
};
#undef A

char *studio_actions_help(void)
{
	GString *s = g_string_new(NULL);
	for (size_t i = 0; i < G_N_ELEMENTS(win_actions); i++) {
		const struct action_def *d = &win_actions[i];
		char *lhs = d->arg ? g_strconcat(d->e.name, "=", d->arg, NULL) : g_strdup(d->e.name);
		if (strlen(lhs) > 26)
			g_string_append_printf(s, "  %s\n  %-26s  %s\n", lhs, "", d->help);
		else
			g_string_append_printf(s, "  %-26s  %s\n", lhs, d->help);
		g_free(lhs);
	}
	return g_string_free(s, FALSE);
}

static void enable(StudioWindow *w, const char *name, gboolean on)
{
	GAction *a = g_action_map_lookup_action(G_ACTION_MAP(w), name);
	if (a)
		g_simple_action_set_enabled(G_SIMPLE_ACTION(a), on);
}

void studio_window_update_actions(StudioWindow *w)
{
	gboolean doc = w->doc != NULL;
	enable(w, "save", doc);
	enable(w, "check", doc);
	enable(w, "flip-suspects", doc);
	enable(w, "flip-selected", doc && w->doc->n_selected);
	enable(w, "undo", doc && w->doc->undo->len);
	enable(w, "redo", doc && w->doc->redo->len);
	enable(w, "generate-table", doc && !w->job.running);
	enable(w, "cancel-table", w->job.running);
	enable(w, "select-component", doc && w->doc->n_selected);
	enable(w, "export-plot-dialog", w->table != NULL);
	gtk_widget_set_sensitive(w->assign_button, doc && w->doc->n_selected);
}
void studio_actions_install(StudioWindow *w)
{
	for (size_t i = 0; i < G_N_ELEMENTS(win_actions); i++)
		g_action_map_add_action_entries(G_ACTION_MAP(w), &win_actions[i].e, 1, w);
	g_signal_connect(w->assign_button, "clicked", G_CALLBACK(on_assign_clicked), w);
	g_signal_connect(w->selmat_button, "clicked", G_CALLBACK(on_selmat_clicked), w);
	g_signal_connect(gtk_bin_get_child(GTK_BIN(w->material_combo)), "activate", G_CALLBACK(on_material_activate), w);
}
