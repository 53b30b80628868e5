/* Umbra Studio: the file dialogs (see studio-window.h): open a mesh (with its
 * unit and scale), save the conditioned mesh, open a table, export the plot,
 * open an albedo grid, and the header bar's recent-files menu.  Each ends in
 * the same function the headless actions call (open-file, save-to, ...). */
#include "studio-window.h"
#include "studio-num.h"

#include <float.h>
#include <math.h>
#include <string.h>

/* Start a file dialog in the folder of path (the open mesh or table), not in
 * the folder Studio was started from (Save offered the start folder, so
 * sat-fixed.obj went wherever the terminal was). */
static void start_in_folder_of(GtkFileChooser *fc, const char *path)
{
	if (!path)
		return;
	char *abs = g_canonicalize_filename(path, NULL), *dir = g_path_get_dirname(abs);
	if (g_file_test(dir, G_FILE_TEST_IS_DIR))
		gtk_file_chooser_set_current_folder(fc, dir);
	g_free(dir);
	g_free(abs);
}

void studio_dialog_save(GSimpleAction *a, GVariant *p, gpointer user)
{
	StudioWindow *w = user;
	if (!w->doc)
		return;
	GtkFileChooserNative *fc = gtk_file_chooser_native_new("Save the conditioned mesh", GTK_WINDOW(w),
							       GTK_FILE_CHOOSER_ACTION_SAVE, "_Save", "_Cancel");
	gtk_file_chooser_set_do_overwrite_confirmation(GTK_FILE_CHOOSER(fc), TRUE);
	start_in_folder_of(GTK_FILE_CHOOSER(fc), w->doc->path);
	char *base = g_path_get_basename(w->doc->path), *dot = strrchr(base, '.');
	if (dot)
		*dot = 0;
	char *name = g_strconcat(base, "-fixed.obj", NULL);
	gtk_file_chooser_set_current_name(GTK_FILE_CHOOSER(fc), name);
	g_free(name);
	g_free(base);
	if (gtk_native_dialog_run(GTK_NATIVE_DIALOG(fc)) == GTK_RESPONSE_ACCEPT) {
		char *f = gtk_file_chooser_get_filename(GTK_FILE_CHOOSER(fc));
		studio_window_save(w, f);
		g_free(f);
	}
	g_object_unref(fc);
}

gboolean studio_dialog_confirm_discard(StudioWindow *w, const char *doing, int closing)
{
	int edited = w->doc && w->doc->dirty, job = closing && w->job.running;
	if (!edited && !job)
		return TRUE;
	GString *q = g_string_new(NULL);
	if (edited) {
		char *base = g_path_get_basename(w->doc->path);
		g_string_append_printf(q, "%s has edits that are not saved.", base);
		g_free(base);
	}
	if (job)
		g_string_append_printf(q, "%sA table is being generated (%d of %d directions): closing cancels it and writes nothing.",
				       edited ? " " : "", g_atomic_int_get(&w->job.done), g_atomic_int_get(&w->job.total));
	g_string_append_printf(q, " %s %s?", edited ? "Save the mesh before" : "Go on", doing);
	g_free(w->last_question);
	w->last_question = g_string_free(q, FALSE);
	w->n_questions++;
	int r;
	if (w->answer) { /* scripted (answer=cancel|discard) */
		r = w->answer;
		w->answer = 0;
	} else {
		GtkWidget *dlg = gtk_message_dialog_new(GTK_WINDOW(w), GTK_DIALOG_MODAL | GTK_DIALOG_DESTROY_WITH_PARENT,
							GTK_MESSAGE_QUESTION, GTK_BUTTONS_NONE, "%s", w->last_question);
		gtk_dialog_add_button(GTK_DIALOG(dlg), "_Cancel", GTK_RESPONSE_CANCEL);
		gtk_dialog_add_button(GTK_DIALOG(dlg), edited ? "_Discard edits" : "_Close anyway", GTK_RESPONSE_REJECT);
		if (edited)
			gtk_dialog_add_button(GTK_DIALOG(dlg), "_Save…", GTK_RESPONSE_ACCEPT);
		gtk_dialog_set_default_response(GTK_DIALOG(dlg), edited ? GTK_RESPONSE_ACCEPT : GTK_RESPONSE_CANCEL);
		w->question_open = 1;
		r = gtk_dialog_run(GTK_DIALOG(dlg));
		w->question_open = 0;
		gtk_widget_destroy(dlg);
	}
	if (r == GTK_RESPONSE_ACCEPT && edited) {
		studio_dialog_save(NULL, NULL, w);
		return w->doc && !w->doc->dirty; /* a cancelled or failed save keeps the window as it is */
	}
	return r == GTK_RESPONSE_REJECT;
}

void studio_dialog_open_mesh(GSimpleAction *a, GVariant *p, gpointer user)
{
	StudioWindow *w = user;
	if (!studio_dialog_confirm_discard(w, "opening another mesh", 0))
		return;
	/* a GtkFileChooserDialog, not a native one: the native chooser has no extra widget */
	GtkWidget *fc = gtk_file_chooser_dialog_new("Open a mesh", GTK_WINDOW(w), GTK_FILE_CHOOSER_ACTION_OPEN,
						    "_Cancel", GTK_RESPONSE_CANCEL, "_Open", GTK_RESPONSE_ACCEPT, NULL);
	gtk_dialog_set_default_response(GTK_DIALOG(fc), GTK_RESPONSE_ACCEPT);
	start_in_folder_of(GTK_FILE_CHOOSER(fc), w->doc ? w->doc->path : NULL);
	GtkFileFilter *f = gtk_file_filter_new();
	gtk_file_filter_set_name(f, "Meshes (OBJ, STL, PLY, glTF, COLLADA, 3DS, FBX)");
	const char *pats[] = { "*.obj", "*.stl", "*.ply", "*.gltf", "*.glb", "*.dae", "*.3ds", "*.fbx",
			       "*.OBJ", "*.STL", "*.PLY" };
	for (size_t i = 0; i < G_N_ELEMENTS(pats); i++)
		gtk_file_filter_add_pattern(f, pats[i]);
	gtk_file_chooser_add_filter(GTK_FILE_CHOOSER(fc), f);
	GtkFileFilter *all = gtk_file_filter_new();
	gtk_file_filter_set_name(all, "All files");
	gtk_file_filter_add_pattern(all, "*");
	gtk_file_chooser_add_filter(GTK_FILE_CHOOSER(fc), all);
	/* unit and scale of the file's coordinates, as --unit / --scale */
	static const char *const units[] = { "m", "mm", "cm", "in" };
	GtkWidget *box = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 6);
	GtkWidget *unit = gtk_combo_box_text_new();
	for (size_t i = 0; i < G_N_ELEMENTS(units); i++)
		gtk_combo_box_text_append(GTK_COMBO_BOX_TEXT(unit), units[i], units[i]);
	gtk_combo_box_set_active(GTK_COMBO_BOX(unit), (gint)w->load_opts.unit);
	GtkWidget *scale = gtk_entry_new();
	char buf[32];
	g_ascii_dtostr(buf, sizeof buf, w->load_opts.scale > 0 ? w->load_opts.scale : 1);
	gtk_entry_set_text(GTK_ENTRY(scale), buf);
	gtk_entry_set_width_chars(GTK_ENTRY(scale), 10);
	gtk_box_pack_start(GTK_BOX(box), gtk_label_new("Units"), FALSE, FALSE, 0);
	gtk_box_pack_start(GTK_BOX(box), unit, FALSE, FALSE, 0);
	gtk_box_pack_start(GTK_BOX(box), gtk_label_new("Scale"), FALSE, FALSE, 0);
	gtk_box_pack_start(GTK_BOX(box), scale, FALSE, FALSE, 0);
	gtk_widget_show_all(box);
	gtk_file_chooser_set_extra_widget(GTK_FILE_CHOOSER(fc), box);
	if (gtk_dialog_run(GTK_DIALOG(fc)) == GTK_RESPONSE_ACCEPT) {
		char *fn = gtk_file_chooser_get_filename(GTK_FILE_CHOOSER(fc));
		struct umb_mesh_load_options o = w->load_opts;
		const char *st = gtk_entry_get_text(GTK_ENTRY(scale));
		char *why = NULL;
		/* as typed: a decimal point, or the locale's decimal comma as in the
		 * spin buttons (0,001 was refused as "not a positive number" in de_DE) */
		if (!studio_spin_text_value(st, NULL, 0, 0, DBL_MAX, 0, &o.scale, &why) || !(o.scale > 0))
			studio_window_error(w, GTK_MESSAGE_ERROR, "Open %s: scale '%s' is not a positive number", fn, st);
		else if (umb_mesh_unit_parse(gtk_combo_box_get_active_id(GTK_COMBO_BOX(unit)), &o.unit))
			studio_window_error(w, GTK_MESSAGE_ERROR, "Open %s: no unit chosen", fn);
		else
			studio_window_open_with(w, fn, &o);
		g_free(why);
		g_free(fn);
	}
	gtk_widget_destroy(fc);
}

static void on_recent_activated(GtkRecentChooser *rc, StudioWindow *w)
{
	char *uri = gtk_recent_chooser_get_current_uri(rc);
	char *fn = uri ? g_filename_from_uri(uri, NULL, NULL) : NULL;
	if (fn && studio_dialog_confirm_discard(w, "opening another mesh", 0))
		studio_window_open(w, fn);
	g_free(fn);
	g_free(uri);
}

/* A native file chooser: the chosen file name (g_free it), or NULL.  save:
 * a save dialog suggesting name, with overwrite confirmation. */
static char *choose_file(StudioWindow *w, const char *title, int save, const char *name, const char *near)
{
	GtkFileChooserNative *fc = gtk_file_chooser_native_new(title, GTK_WINDOW(w),
							       save ? GTK_FILE_CHOOSER_ACTION_SAVE : GTK_FILE_CHOOSER_ACTION_OPEN,
							       save ? "_Save" : "_Open", "_Cancel");
	start_in_folder_of(GTK_FILE_CHOOSER(fc), near);
	if (save) {
		gtk_file_chooser_set_do_overwrite_confirmation(GTK_FILE_CHOOSER(fc), TRUE);
		gtk_file_chooser_set_current_name(GTK_FILE_CHOOSER(fc), name);
	}
	char *fn = NULL;
	if (gtk_native_dialog_run(GTK_NATIVE_DIALOG(fc)) == GTK_RESPONSE_ACCEPT)
		fn = gtk_file_chooser_get_filename(GTK_FILE_CHOOSER(fc));
	g_object_unref(fc);
	return fn;
}

void studio_dialog_open_table(GSimpleAction *a, GVariant *p, gpointer user)
{
	StudioWindow *w = user;
	char *fn = choose_file(w, "Open a table", 0, NULL, w->table_path ? w->table_path : w->doc ? w->doc->path : NULL);
	if (fn && studio_window_open_table(w, fn))
		gtk_notebook_set_current_page(GTK_NOTEBOOK(w->notebook), 1);
	g_free(fn);
}

void studio_dialog_export_plot(GSimpleAction *a, GVariant *p, gpointer user)
{
	StudioWindow *w = user;
	char *fn = w->table ? choose_file(w, "Export the plot (.png or .svg)", 1, "force-map.png", w->table_path) : NULL;
	if (fn)
		g_action_group_activate_action(G_ACTION_GROUP(w), "export-plot", g_variant_new_string(fn));
	g_free(fn);
}

void studio_dialog_open_albedo(GSimpleAction *a, GVariant *p, gpointer user)
{
	char *fn = choose_file(user, "Open an albedo grid (CSV)", 0, NULL, NULL);
	if (fn)
		studio_window_albedo_open(user, fn);
	g_free(fn);
}

/* "Save view as image...": the 3D view as PNG, named after the mesh. */
void studio_dialog_save_view(GSimpleAction *a, GVariant *p, gpointer user)
{
	StudioWindow *w = user;
	char *base = w->doc ? g_path_get_basename(w->doc->path) : g_strdup("view"), *dot = strrchr(base, '.');
	if (dot)
		*dot = 0;
	char *name = g_strconcat(base, "-view.png", NULL);
	char *fn = choose_file(w, "Save the 3D view as a PNG image", 1, name, w->doc ? w->doc->path : NULL);
	if (fn)
		g_action_group_activate_action(G_ACTION_GROUP(w), "save-view-to", g_variant_new_string(fn));
	g_free(fn);
	g_free(name);
	g_free(base);
}

void studio_dialogs_header_menus(StudioWindow *w)
{
	/* recent meshes: a menu button in the header bar */
	GtkWidget *recent = gtk_recent_chooser_menu_new();
	GtkRecentFilter *rf = gtk_recent_filter_new();
	const char *pats[] = { "*.obj", "*.stl", "*.ply", "*.gltf", "*.glb", "*.dae", "*.3ds", "*.fbx" };
	for (size_t i = 0; i < G_N_ELEMENTS(pats); i++)
		gtk_recent_filter_add_pattern(rf, pats[i]);
	gtk_recent_chooser_add_filter(GTK_RECENT_CHOOSER(recent), rf);
	gtk_recent_chooser_set_limit(GTK_RECENT_CHOOSER(recent), 12);
	gtk_recent_chooser_set_sort_type(GTK_RECENT_CHOOSER(recent), GTK_RECENT_SORT_MRU);
	g_signal_connect(recent, "item-activated", G_CALLBACK(on_recent_activated), w);
	GtkWidget *mb = gtk_menu_button_new();
	gtk_button_set_label(GTK_BUTTON(mb), "Recent");
	gtk_widget_set_tooltip_text(mb, "Recently opened meshes");
	gtk_menu_button_set_popup(GTK_MENU_BUTTON(mb), recent);
	gtk_widget_show(mb);
	gtk_header_bar_pack_start(GTK_HEADER_BAR(w->header), mb);

	/* the main menu (right of the header bar): every file command */
	GMenu *menu = g_menu_new(), *files = g_menu_new(), *out = g_menu_new();
	g_menu_append(files, "Open mesh…", "win.open");
	g_menu_append(files, "Open table…", "win.open-table");
	g_menu_append(files, "Open albedo grid…", "win.albedo-open-dialog");
	g_menu_append(out, "Save mesh…", "win.save");
	g_menu_append(out, "Save view as image…", "win.save-view");
	g_menu_append(out, "Export plot…", "win.export-plot-dialog");
	g_menu_append(out, "Generate table…", "win.generate-table");
	g_menu_append_section(menu, NULL, G_MENU_MODEL(files));
	g_menu_append_section(menu, NULL, G_MENU_MODEL(out));
	GtkWidget *main_menu = gtk_menu_button_new();
	gtk_menu_button_set_menu_model(GTK_MENU_BUTTON(main_menu), G_MENU_MODEL(menu));
	gtk_button_set_image(GTK_BUTTON(main_menu), gtk_image_new_from_icon_name("open-menu-symbolic", GTK_ICON_SIZE_BUTTON));
	gtk_widget_set_tooltip_text(main_menu, "Menu");
	gtk_widget_show(main_menu);
	gtk_header_bar_pack_end(GTK_HEADER_BAR(w->header), main_menu);
	g_object_unref(files);
	g_object_unref(out);
	g_object_unref(menu);
}
