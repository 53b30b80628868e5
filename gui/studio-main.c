/* Umbra Studio: application entry point, command line and headless script.
 *
 *   umbra-studio [MESH] [--open MESH] [--materials F] [--unit U] [--scale S]
 *                [--view six|dir:AZ,EL|litfrac:AZ,EL|normals|shaded|...]
 *                [--action NAME[=ARG]]... [--screenshot OUT.png] [--state OUT.json]
 *                [--probe FACET[:PANEL]] [--size WxH] [--table FILE] [--quit]
 *
 * The headless steps run in order once the window is shown: open, view,
 * every --action (a window GAction, e.g. check, flip-suspects, undo, redo,
 * generate-table-to=step=5,out=t.utab, cancel-table; plus the script-only
 * steps wait-table, screenshot=PATH and state=PATH), then --screenshot,
 * --state and --quit.
 */
#include <gtk/gtk.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include "studio-num.h"
#include "studio-window.h"

struct script {
	StudioWindow *w;
	GtkApplication *app;
	char **steps;
	guint pos;
	int waiting;          /* 1: for a frame, 2: for the table job, 4: for a file */
	char *wait_path;      /* wait-file=PATH */
	gint64 wait_until_us; /* give up waiting for it then */
	unsigned frame_mark;
	int settle;
	long probe;
	int probe_panel;
	int failed;
	guint errors_seen;    /* errors of the window already reported */
	int quit;
};

static void script_fail(struct script *s, const char *fmt, const char *arg)
{
	fprintf(stderr, "umbra-studio: ");
	fprintf(stderr, fmt, arg);
	fputc('\n', stderr);
	s->failed = 1;
}

static gboolean script_tick(gpointer user)
{
	struct script *s = user;
	StudioWindow *w = s->w;
	if (!w) /* closed (close step, answered discard): the steps after it do not run */
		return G_SOURCE_REMOVE;
	if (w->n_errors > s->errors_seen) {
		/* an action failed (now, or a job or the GL view since the last
		 * tick): the headless run exits non-zero, naming it */
		fprintf(stderr, "umbra-studio: error%s in the window: %s\n",
			w->n_errors - s->errors_seen > 1 ? "s" : "", w->last_error ? w->last_error : "");
		s->errors_seen = w->n_errors;
		s->failed = 1;
	}
	if (s->waiting == 1) {
		/* a frame drawn after the request, then one more tick so that GTK has copied it to the window */
		/* (the GL view draws nothing while another notebook page is shown) */
		if (w->render_count <= s->frame_mark && !w->gl_error && gtk_widget_is_drawable(w->glarea))
			return G_SOURCE_CONTINUE;
		if (s->settle++ < 2)
			return G_SOURCE_CONTINUE;
		s->waiting = 0;
	} else if (s->waiting == 2) {
		if (w->job.running)
			return G_SOURCE_CONTINUE;
		s->waiting = 0;
	} else if (s->waiting == 4) {
		if (!g_file_test(s->wait_path, G_FILE_TEST_EXISTS)) {
			if (g_get_monotonic_time() < s->wait_until_us)
				return G_SOURCE_CONTINUE;
			script_fail(s, "wait-file: %s did not appear within 60 s", s->wait_path);
			s->waiting = 0;
		} else {
			/* the file is made after the pointer input it announces: a round
			 * trip to the X server reads every event sent before, then a
			 * drawn frame lets GTK handle them and show the result */
			gdk_display_sync(gtk_widget_get_display(GTK_WIDGET(w)));
			s->frame_mark = w->render_count;
			s->settle = 0;
			s->waiting = 1;
			gtk_widget_queue_draw(GTK_WIDGET(w));
			gtk_widget_queue_draw(w->glarea);
			return G_SOURCE_CONTINUE;
		}
	}
	while (s->steps[s->pos]) {
		const char *step = s->steps[s->pos];
		const char *eq = strchr(step, '=');
		char *name = eq ? g_strndup(step, (gsize)(eq - step)) : g_strdup(step);
		const char *arg = eq ? eq + 1 : NULL;
		g_debug("step %u: %s (renders %u)", s->pos, step, w->render_count);
		if (!strcmp(name, "frame") || (!strcmp(name, "screenshot") && s->waiting != 3)) {
			/* request a redraw and wait for it before reading the pixels */
			s->frame_mark = w->render_count;
			s->settle = 0;
			s->waiting = 1;
			gtk_widget_queue_draw(GTK_WIDGET(w));
			gtk_widget_queue_draw(w->glarea);
			if (!strcmp(name, "screenshot"))
				s->waiting = 1, s->steps[s->pos][0] = 'S'; /* marks: frame requested */
			else
				s->pos++;
			g_free(name);
			return G_SOURCE_CONTINUE;
		}
		s->pos++;
		if (!strcmp(name, "Screenshot")) {
			GError *ge = NULL;
			if (!arg || !studio_window_screenshot(w, arg, &ge)) {
				script_fail(s, "screenshot failed: %s", ge ? ge->message : "no file name");
				g_clear_error(&ge);
			} else {
				printf("screenshot %s\n", arg);
			}
		} else if (!strcmp(name, "state")) {
			GError *ge = NULL;
			if (!arg || !studio_window_write_state(w, arg, s->probe, s->probe_panel, &ge)) {
				script_fail(s, "state failed: %s", ge ? ge->message : "no file name");
				g_clear_error(&ge);
			}
		} else if (!strcmp(name, "wait-file")) {
			/* a test drives the real pointer (xdotool) meanwhile, then makes the file */
			g_free(s->wait_path);
			s->wait_path = g_strdup(arg ? arg : "");
			s->wait_until_us = g_get_monotonic_time() + 60 * G_USEC_PER_SEC;
			g_free(name);
			s->waiting = 4;
			return G_SOURCE_CONTINUE;
		} else if (!strcmp(name, "wait-table")) {
			g_free(name);
			s->waiting = 2;
			return G_SOURCE_CONTINUE;
		} else if (!strcmp(name, "quit")) {
			g_free(name);
			gtk_widget_destroy(GTK_WIDGET(w));
			return G_SOURCE_REMOVE;
		} else {
			GAction *a = g_action_map_lookup_action(G_ACTION_MAP(w), name);
			if (!a) {
				script_fail(s, "unknown action '%s'", name);
			} else if (!g_action_get_enabled(a)) {
				script_fail(s, "action '%s' is disabled now", name);
			} else {
				const GVariantType *t = g_action_get_parameter_type(a);
				if (t && !arg)
					script_fail(s, "action '%s' needs =ARG", name);
				else
					g_action_activate(a, t ? g_variant_new_string(arg) : NULL);
			}
		}
		g_free(name);
		/* let GTK process the consequences (redraws) before the next step */
		return G_SOURCE_CONTINUE;
	}
	return G_SOURCE_REMOVE;
}

struct app_state {
	struct script *script;
	int exit_status;
};

static gboolean start_script(gpointer user)
{
	struct script *s = user;
	g_timeout_add(40, script_tick, s);
	return G_SOURCE_REMOVE;
}

static void script_free(struct script *s)
{
	if (!s)
		return;
	if (s->w)
		g_object_remove_weak_pointer(G_OBJECT(s->w), (gpointer *)&s->w);
	g_strfreev(s->steps);
	g_free(s->wait_path);
	g_free(s);
}

static int on_command_line(GApplication *gapp, GApplicationCommandLine *cl, struct app_state *as)
{
	GVariantDict *o = g_application_command_line_get_options_dict(cl);
	const char *open = NULL, *materials = NULL, *view = NULL, *shot = NULL, *state = NULL, *probe = NULL,
		   *size = NULL, *unit = NULL, *table = NULL, *scale_text = NULL;
	const char **actions = NULL, **rest = NULL;
	gboolean quit = FALSE;
	double scale = 0;
	g_variant_dict_lookup(o, "open", "^&ay", &open);
	g_variant_dict_lookup(o, "materials", "^&ay", &materials);
	g_variant_dict_lookup(o, "view", "&s", &view);
	g_variant_dict_lookup(o, "screenshot", "^&ay", &shot);
	g_variant_dict_lookup(o, "state", "^&ay", &state);
	g_variant_dict_lookup(o, "probe", "&s", &probe);
	g_variant_dict_lookup(o, "size", "&s", &size);
	g_variant_dict_lookup(o, "unit", "&s", &unit);
	g_variant_dict_lookup(o, "table", "^&ay", &table);
	g_variant_dict_lookup(o, "scale", "&s", &scale_text);
	g_variant_dict_lookup(o, "action", "^a&s", &actions);
	g_variant_dict_lookup(o, G_OPTION_REMAINING, "^a&ay", &rest);
	g_variant_dict_lookup(o, "quit", "b", &quit);
	if (!open && rest && rest[0])
		open = rest[0];

	StudioWindow *w = studio_window_new(GTK_APPLICATION(gapp));
	if (materials)
		w->materials_arg = g_strdup(materials);
	if (unit && umb_mesh_unit_parse(unit, &w->load_opts.unit)) {
		g_application_command_line_printerr(cl, "umbra-studio: --unit '%s': expected mm, cm, m or in\n", unit);
		gtk_widget_destroy(GTK_WIDGET(w));
		g_free(actions);
		g_free(rest);
		return 2;
	}
	/* a string, read here with a decimal point in every locale: GOption's own double option
	 * takes the user's decimal comma ("2,5") under de_DE.UTF-8 and exits 1 on a bad value */
	if (scale_text && (!studio_parse_numbers(scale_text, ',', &scale, 1) || !isfinite(scale) || !(scale > 0))) {
		g_application_command_line_printerr(cl, "umbra-studio: --scale '%s': expected a finite positive "
						    "number written with a decimal point (2.5)\n", scale_text);
		gtk_widget_destroy(GTK_WIDGET(w));
		g_free(actions);
		g_free(rest);
		return 2;
	}
	w->load_opts.scale = scale;
	int W = 1280, H = 800;
	if (size && sscanf(size, "%dx%d", &W, &H) != 2) {
		g_application_command_line_printerr(cl, "umbra-studio: --size '%s': expected WxH\n", size);
		gtk_widget_destroy(GTK_WIDGET(w));
		g_free(actions);
		g_free(rest);
		return 2;
	}
	gtk_window_set_default_size(GTK_WINDOW(w), W, H);

	GPtrArray *steps = g_ptr_array_new();
	if (open)
		g_ptr_array_add(steps, g_strconcat("open-file=", open, NULL));
	if (table)
		g_ptr_array_add(steps, g_strconcat("open-table-file=", table, NULL));
	if (view)
		g_ptr_array_add(steps, g_strconcat("view=", view, NULL));
	for (int i = 0; actions && actions[i]; i++)
		g_ptr_array_add(steps, g_strdup(actions[i]));
	if (shot)
		g_ptr_array_add(steps, g_strconcat("screenshot=", shot, NULL));
	if (state)
		g_ptr_array_add(steps, g_strconcat("state=", state, NULL));
	if (quit)
		g_ptr_array_add(steps, g_strdup("quit"));
	g_ptr_array_add(steps, NULL);

	struct script *s = g_new0(struct script, 1);
	s->w = w;
	g_object_add_weak_pointer(G_OBJECT(w), (gpointer *)&s->w);
	s->app = GTK_APPLICATION(gapp);
	s->steps = (char **)g_ptr_array_free(steps, FALSE);
	s->probe = -1;
	if (probe) {
		s->probe = strtol(probe, NULL, 10);
		const char *c = strchr(probe, ':');
		s->probe_panel = c ? atoi(c + 1) : 0;
	}
	script_free(as->script);
	as->script = s;
	gtk_window_present(GTK_WINDOW(w));
	g_idle_add(start_script, s);
	g_free(actions);
	g_free(rest);
	return 0;
}

static void on_startup(GApplication *app, gpointer user)
{
	GtkCssProvider *css = gtk_css_provider_new();
	gtk_css_provider_load_from_resource(css, "/org/umbra/Studio/studio.css");
	gtk_style_context_add_provider_for_screen(gdk_screen_get_default(), GTK_STYLE_PROVIDER(css),
						  GTK_STYLE_PROVIDER_PRIORITY_APPLICATION);
	g_object_unref(css);
	static const struct { const char *action; const char *accel[3]; } keys[] = {
		{ "win.open", { "<Control>o", NULL } },
		{ "win.close", { "<Control>w", NULL } },
		{ "win.save", { "<Control>s", NULL } },
		{ "win.undo", { "<Control>z", NULL } },
		{ "win.redo", { "<Control><Shift>z", "<Control>y", NULL } },
		{ "win.check", { "<Control>k", NULL } },
		{ "win.generate-table", { "<Control>t", NULL } },
		{ "win.select-none", { "Escape", NULL } },
		{ "win.save-view", { "<Control><Shift>e", NULL } },
	};
	for (size_t i = 0; i < G_N_ELEMENTS(keys); i++)
		gtk_application_set_accels_for_action(GTK_APPLICATION(app), keys[i].action, keys[i].accel);
}

int main(int argc, char **argv)
{
	/* a full disk or a file-size limit is a failed write (EFBIG), reported
	 * with the old file kept, not a death by SIGXFSZ (as the umbra tool) */
	signal(SIGXFSZ, SIG_IGN);
	GtkApplication *app = gtk_application_new("org.umbra.Studio",
						  G_APPLICATION_HANDLES_COMMAND_LINE | G_APPLICATION_NON_UNIQUE);
	static const GOptionEntry entries[] = {
		{ "open", 0, 0, G_OPTION_ARG_FILENAME, NULL, "Mesh to open", "MESH" },
		{ "materials", 0, 0, G_OPTION_ARG_FILENAME, NULL, "Materials file (default: <stem>.materials.ini next to the mesh)", "FILE" },
		{ "unit", 0, 0, G_OPTION_ARG_STRING, NULL, "Unit of the mesh coordinates: mm, cm, m (default), in", "UNIT" },
		{ "scale", 0, 0, G_OPTION_ARG_STRING, NULL, "Extra scale factor after the unit (positive, decimal point: 2.5)", "S" },
		{ "view", 0, 0, G_OPTION_ARG_STRING, NULL, "Display: six, dir:AZ,EL, litfrac:AZ,EL, normals, shaded, wireframe, materials", "VIEW" },
		{ "action", 0, 0, G_OPTION_ARG_STRING_ARRAY, NULL, "Run a window action after opening (repeatable, in order): NAME or NAME=ARG", "ACTION" },
		{ "screenshot", 0, 0, G_OPTION_ARG_FILENAME, NULL, "Save the window as PNG after the actions", "OUT.png" },
		{ "state", 0, 0, G_OPTION_ARG_FILENAME, NULL, "Write the model state as JSON after the actions", "OUT.json" },
		{ "probe", 0, 0, G_OPTION_ARG_STRING, NULL, "Add the window pixel of a facet's centroid to --state (six view: in PANEL 0..5)", "FACET[:PANEL]" },
		{ "size", 0, 0, G_OPTION_ARG_STRING, NULL, "Window size (default 1280x800)", "WxH" },
		{ "table", 0, 0, G_OPTION_ARG_FILENAME, NULL, "Table file to show in the force-map tab", "FILE" },
		{ "quit", 0, 0, G_OPTION_ARG_NONE, NULL, "Quit after the steps above", NULL },
		{ G_OPTION_REMAINING, 0, 0, G_OPTION_ARG_FILENAME_ARRAY, NULL, NULL, "[MESH]" },
		{ NULL, 0, 0, 0, NULL, NULL, NULL },
	};
	g_application_add_main_option_entries(G_APPLICATION(app), entries);
	g_application_set_option_context_summary(G_APPLICATION(app),
		"Umbra Studio: check and condition a spacecraft mesh (six-direction illumination check,\n"
		"normal orientation, materials) and generate its force/torque tables.\n"
		"Lengths in metres (after --unit/--scale), angles in degrees, areas in m^2.");
	char *acts = studio_actions_help();
	char *desc = g_strconcat(
		"Actions (--action NAME or NAME=ARG, run in order once the window is shown):\n", acts,
		"Script-only steps: frame (wait for a drawn frame), wait-table (until the table job ends),\n"
		"  wait-file=PATH (until PATH exists, at most 60 s), screenshot=PATH.png, state=PATH.json.\n"
		"\n"
		"Exit status: 0; 1 when a step could not run (unknown or disabled action) or an action\n"
		"failed (an error shown in the window: a file that does not open or save, ...), each\n"
		"named on stderr; 2 for a bad --unit, --scale or --size.\n"
		"\n"
		"Example (headless, e.g. under xvfb-run):\n"
		"  umbra-studio meshes/generated/sat_flipped.obj --view six --action check \\\n"
		"    --action flip-suspects --action save-to=sat-fixed.obj --screenshot six.png --quit\n", NULL);
	g_application_set_option_context_description(G_APPLICATION(app), desc);
	g_free(acts);
	struct app_state as = { 0 };
	g_signal_connect(app, "startup", G_CALLBACK(on_startup), NULL);
	g_signal_connect(app, "command-line", G_CALLBACK(on_command_line), &as);
	int rc = g_application_run(G_APPLICATION(app), argc, argv);
	if (rc == 0 && as.script && as.script->failed)
		rc = 1;
	script_free(as.script);
	g_object_unref(app);
	g_free(desc);
	return rc;
}
