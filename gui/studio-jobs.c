/* Umbra Studio: table generation in a worker thread (GTask) with progress,
 * time left and Cancel; the dialog that sets it up. */
#include "studio-window.h"
#include "studio-num.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "umbra-config.h"
#include "umbra/cnum.h"
#include "umbra/sha256.h"

/* What the worker owns: a copy of the mesh (the user may keep editing), the
 * facets' surfaces, the options and the output path. */
struct job_data {
	struct umb_mesh *mesh;
	struct umb_surface *surf;
	struct studio_tablegen_request req;
	char *mesh_path;
	char *materials_path;
	char *mats_text;          /* the materials file's bytes as read, or NULL */
	gsize mats_len;
	double mesh_factor;       /* metres per unit of mesh_path */
	int edited;               /* the mesh has edits not saved to mesh_path */
	StudioWindow *w;          /* only for the atomic counters (the window outlives the job) */
	GCancellable *cancel;
	struct umb_table *table;  /* result */
	struct umb_tablegen_stats stats;
	struct umb_err err;
	enum umb_status st;
	double secs;
};

static void job_data_free(struct job_data *j)
{
	umb_mesh_free(j->mesh);
	g_free(j->surf);
	studio_tablegen_request_clear(&j->req);
	g_free(j->mesh_path);
	g_free(j->materials_path);
	g_free(j->mats_text);
	umb_table_free(j->table);
	g_clear_object(&j->cancel);
	g_free(j);
}

void studio_tablegen_request_clear(struct studio_tablegen_request *req)
{
	g_free(req->out_path);
	g_free(req->az_spec);
	g_free(req->el_spec);
	g_free(req->speed_spec);
	req->out_path = req->az_spec = req->el_spec = req->speed_spec = NULL;
}

/* Check a range spec now (so a bad one is reported before the job starts). */
static gboolean check_range(const char *spec, enum umb_table_axis_id axis, GError **err)
{
	double *v = NULL;
	size_t n = 0;
	struct umb_err e = { 0 };
	if (umb_table_grid_parse(spec, axis, &v, &n, &e)) {
		g_set_error(err, G_OPTION_ERROR, G_OPTION_ERROR_BAD_VALUE, "%s %s",
			    axis == UMB_TABLE_AXIS_AZ ? "azimuth" : "elevation", e.msg);
		return FALSE;
	}
	free(v);
	return TRUE;
}

/* Check a speed-ratio spec now: one ratio or START:STEP:END nodes, > 0. */
static gboolean check_speed(const char *spec, GError **err)
{
	double *v = NULL;
	size_t n = 0;
	int range = 0;
	struct umb_err e = { 0 };
	if (umb_table_range_parse(spec, "speed ratio", 0.0, 0, &v, &n, &range, &e)) {
		g_set_error(err, G_OPTION_ERROR, G_OPTION_ERROR_BAD_VALUE, "%s", e.msg);
		return FALSE;
	}
	free(v);
	return TRUE;
}

/* The options that apply to one kind or shadow mode only, checked together
 * (the dialog greys them out; a script gets the error). */
static gboolean check_combination(const struct studio_tablegen_request *req, GError **err)
{
	const char *why = NULL;
	if (req->band_ir && req->kind != UMB_TABLEGEN_SRP)
		why = "band=ir applies to kind=srp (the infrared pressure table)";
	else if (req->speed_spec && req->kind != UMB_TABLEGEN_DRAG)
		why = "speed_ratio applies to kind=drag";
	else if (req->adaptive_tol > 0 && req->shadows != UMB_SHADOWS_SAMPLED)
		why = "adaptive applies to shadows=sampled, not exact";
	if (why)
		g_set_error(err, G_OPTION_ERROR, G_OPTION_ERROR_BAD_VALUE, "%s", why);
	return !why;
}

/* The dialog's default output: MESH-KIND.utab beside the mesh (.utab as the
 * command line's, docs/table-format.md). */
static char *default_table_name(const char *stem, const char *kind)
{
	return g_strdup_printf("%s-%s.utab", stem, kind);
}

/* Changing the kind renames the output while it is still a default name
 * (the user's own name is kept), and allows bounces for srp only. */
static void on_kind_changed(GtkComboBox *kind, gpointer user)
{
	GtkEntry *out = user;
	GtkWidget *bounces = g_object_get_data(G_OBJECT(kind), "umbra-bounces");
	GtkWidget *band = g_object_get_data(G_OBJECT(kind), "umbra-band");
	GtkWidget *speed = g_object_get_data(G_OBJECT(kind), "umbra-speed");
	int srp = !g_strcmp0(gtk_combo_box_get_active_id(kind), "srp");
	int drag = !g_strcmp0(gtk_combo_box_get_active_id(kind), "drag");
	if (bounces) { /* reflections apply to srp tables only */
		if (!srp)
			gtk_spin_button_set_value(GTK_SPIN_BUTTON(bounces), 0);
		gtk_widget_set_sensitive(bounces, srp);
	}
	if (band) { /* the infrared band is an srp table of the infrared properties */
		if (!srp)
			gtk_combo_box_set_active_id(GTK_COMBO_BOX(band), "solar");
		gtk_widget_set_sensitive(band, srp);
	}
	if (speed) /* the molecular speed ratio belongs to drag */
		gtk_widget_set_sensitive(speed, drag);
	const char *stem = g_object_get_data(G_OBJECT(out), "umbra-stem"), *now = gtk_entry_get_text(out);
	static const char *const kinds[] = { "srp", "drag", "area" };
	for (size_t i = 0; i < G_N_ELEMENTS(kinds); i++) {
		char *d = default_table_name(stem, kinds[i]);
		int was_default = !strcmp(d, now);
		g_free(d);
		if (was_default) {
			char *n = default_table_name(stem, gtk_combo_box_get_active_id(kind));
			gtk_entry_set_text(out, n);
			g_free(n);
			return;
		}
	}
}

/* Adaptive sampling applies to sampled shadows only. */
/* The number typed into a spin button of the dialog (studio_spin_text_value):
 * the spin button then shows it; FALSE and ge naming the field otherwise. */
static gboolean spin_read(GtkWidget *spin, const char *what, int integer, double *v, GError **ge)
{
	GtkSpinButton *sb = GTK_SPIN_BUTTON(spin);
	double lo, hi, cur = gtk_spin_button_get_value(sb);
	gtk_spin_button_get_range(sb, &lo, &hi);
	/* the text GTK shows for the current value (its default output: the
	 * user's locale, the button's digits), only compared with what is typed */
	char *shown = g_strdup_printf("%0.*f", (int)gtk_spin_button_get_digits(sb), cur), *why = NULL;
	gboolean ok = studio_spin_text_value(gtk_entry_get_text(GTK_ENTRY(spin)), shown, cur, lo, hi, integer, v, &why);
	g_free(shown);
	if (!ok) {
		g_set_error(ge, G_OPTION_ERROR, G_OPTION_ERROR_BAD_VALUE, "%s: %s", what, why);
		g_free(why);
		return FALSE;
	}
	if (*v != cur)
		gtk_spin_button_set_value(sb, *v);
	return TRUE;
}

static void show_refusal(GtkWidget *info, const char *msg)
{
	char *m = g_markup_printf_escaped("<span foreground='#c01c28'>%s</span>", msg);
	gtk_label_set_markup(GTK_LABEL(info), m);
	g_free(m);
}

/* "activate" (Enter) of a spin button, before GTK's own handler clamps or
 * reverts what was typed and the dialog's default (Generate) runs. */
static void on_spin_activate(GtkEntry *e, GtkWidget *info)
{
	GError *ge = NULL;
	double v;
	if (!spin_read(GTK_WIDGET(e), g_object_get_data(G_OBJECT(e), "umbra-what"),
		       GPOINTER_TO_INT(g_object_get_data(G_OBJECT(e), "umbra-integer")), &v, &ge)) {
		show_refusal(info, ge->message);
		g_error_free(ge);
		g_signal_stop_emission_by_name(e, "activate");
	}
}

static void on_shadows_changed(GtkComboBox *shadows, gpointer user)
{
	GtkWidget *adaptive = user;
	int sampled = !g_strcmp0(gtk_combo_box_get_active_id(shadows), "sampled");
	if (!sampled)
		gtk_spin_button_set_value(GTK_SPIN_BUTTON(adaptive), 0);
	gtk_widget_set_sensitive(adaptive, sampled);
}

/* "kind=srp,step=5,az=-90:10:90,el=0:10:60,spacing=0.01,bounces=0,ref=x;y;z,threads=2,
 *  shadows=sampled|exact,band=solar|ir,speed_ratio=S|START:STEP:END,adaptive=TOL,out=PATH"
 * (out last: it may hold commas; az/el default to the full sphere at step) */
gboolean studio_tablegen_request_parse(const char *text, struct studio_tablegen_request *req,
				       GError **err)
{
	memset(req, 0, sizeof *req);
	req->kind = UMB_TABLEGEN_SRP;
	req->step_deg = 5;
	req->ref_default = 1;
	const char *out = strstr(text, "out=");
	char *head = out ? g_strndup(text, (gsize)(out - text)) : g_strdup(text);
	char **kv = g_strsplit(head, ",", -1);
	g_free(head);
	gboolean ok = TRUE;
	for (char **p = kv; *p && ok; p++) {
		if (!**p)
			continue;
		char *eq = strchr(*p, '=');
		if (!eq) {
			g_set_error(err, G_OPTION_ERROR, G_OPTION_ERROR_BAD_VALUE, "'%s': expected KEY=VALUE", *p);
			ok = FALSE;
			break;
		}
		*eq = 0;
		const char *k = *p, *v = eq + 1;
		char *end = NULL;
		if (!strcmp(k, "kind")) {
			if (umb_tablegen_kind_parse(v, &req->kind)) {
				g_set_error(err, G_OPTION_ERROR, G_OPTION_ERROR_BAD_VALUE, "kind '%s': srp, drag or area", v);
				ok = FALSE;
			}
		} else if (!strcmp(k, "step")) {
			req->step_deg = g_ascii_strtod(v, &end);
			ok = end != v && !*end && req->step_deg > 0 && req->step_deg <= 90;
		} else if (!strcmp(k, "az") || !strcmp(k, "el")) {
			int az = k[0] == 'a';
			if (!check_range(v, az ? UMB_TABLE_AXIS_AZ : UMB_TABLE_AXIS_EL, err)) {
				ok = FALSE;
				break;
			}
			g_free(az ? req->az_spec : req->el_spec);
			*(az ? &req->az_spec : &req->el_spec) = g_strdup(v);
		} else if (!strcmp(k, "spacing")) {
			req->spacing_m = g_ascii_strtod(v, &end);
			ok = end != v && !*end && req->spacing_m >= 0;
		} else if (!strcmp(k, "bounces")) {
			req->bounces = (int)g_ascii_strtoll(v, &end, 10);
			ok = end != v && !*end && req->bounces >= 0 && req->bounces <= UMB_TABLEGEN_MAX_BOUNCES;
		} else if (!strcmp(k, "threads")) {
			req->threads = (unsigned)g_ascii_strtoull(v, &end, 10);
			ok = end != v && !*end;
		} else if (!strcmp(k, "shadows")) {
			struct umb_err e = { 0 };
			if (umb_illum_shadows_parse(v, &req->shadows, &e)) {
				g_set_error(err, G_OPTION_ERROR, G_OPTION_ERROR_BAD_VALUE,
					    "shadows '%s': sampled or exact", v);
				ok = FALSE;
			}
		} else if (!strcmp(k, "ref")) {
			ok = studio_parse_numbers(v, ';', req->ref_m, 3);
			req->ref_default = 0;
		} else if (!strcmp(k, "band")) {
			ok = !strcmp(v, "solar") || !strcmp(v, "ir");
			req->band_ir = ok && !strcmp(v, "ir");
			if (!ok)
				g_set_error(err, G_OPTION_ERROR, G_OPTION_ERROR_BAD_VALUE, "band '%s': solar or ir", v);
		} else if (!strcmp(k, "speed_ratio")) {
			/* START:STEP:END holds no comma, so the key list still splits */
			ok = check_speed(v, err);
			g_free(req->speed_spec);
			req->speed_spec = ok ? g_strdup(v) : NULL;
		} else if (!strcmp(k, "adaptive")) {
			req->adaptive_tol = g_ascii_strtod(v, &end);
			ok = end != v && !*end && req->adaptive_tol >= 0 && req->adaptive_tol <= 1;
			if (!ok)
				g_set_error(err, G_OPTION_ERROR, G_OPTION_ERROR_BAD_VALUE,
					    "adaptive '%s': a tolerance in (0, 1] (0: off)", v);
		} else {
			g_set_error(err, G_OPTION_ERROR, G_OPTION_ERROR_BAD_VALUE, "unknown key '%s'", k);
			ok = FALSE;
			break;
		}
		if (!ok && err && !*err)
			g_set_error(err, G_OPTION_ERROR, G_OPTION_ERROR_BAD_VALUE, "bad value '%s' for %s", v, k);
	}
	g_strfreev(kv);
	if (ok)
		ok = check_combination(req, err);
	if (ok && out)
		req->out_path = g_strdup(out + 4);
	if (ok && (!req->out_path || !*req->out_path)) {
		g_set_error(err, G_OPTION_ERROR, G_OPTION_ERROR_BAD_VALUE, "no out=PATH for the table file");
		ok = FALSE;
	}
	if (!ok)
		studio_tablegen_request_clear(req);
	return ok;
}

static int on_progress(void *user, size_t done, size_t total)
{
	struct job_data *j = user;
	g_atomic_int_set(&j->w->job.done, (gint)done);
	g_atomic_int_set(&j->w->job.total, (gint)total);
	g_atomic_int_inc(&j->w->job.updates);
	return g_cancellable_is_cancelled(j->cancel);
}

static char *hex(const uint8_t *b, size_t n)
{
	char *s = g_malloc(2 * n + 1);
	for (size_t i = 0; i < n; i++)
		snprintf(s + 2 * i, 3, "%02x", b[i]);
	return s;
}

static enum umb_status set_input_prov(struct job_data *j, struct umb_table *t)
{
	struct umb_err *err = &j->err;
	char *base = g_path_get_basename(j->mesh_path), *file;
	enum umb_status st;
	/* a mesh with unsaved edits is no file's: say so, record no hash */
	file = j->edited ? g_strconcat(base, " (with edits not saved, umbra-studio)", NULL) : g_strdup(base);
	g_free(base);
	st = umb_table_set_prov(t, "mesh.file", file, err);
	g_free(file);
	if (!st && !j->edited) {
		char *sha = hex(j->mesh->sha256, 32);
		st = umb_table_set_prov(t, "mesh.sha256", sha, err);
		g_free(sha);
	}
	if (!st && j->materials_path && j->mats_text) {
		uint8_t dig[32];
		char hx[65];
		base = g_path_get_basename(j->materials_path);
		umb_sha256(j->mats_text, j->mats_len, dig);
		umb_sha256_hex(dig, hx);
		st = umb_table_set_prov(t, "materials.file", base, err);
		if (!st)
			st = umb_table_set_prov(t, "materials.sha256", hx, err);
		if (!st)
			st = umb_table_set_prov(t, "materials.text", j->mats_text, err);
		g_free(base);
	} else if (!st) {
		st = umb_table_set_prov(t, "materials.file", "(none: built-in default surface)", err);
	}
	if (!st && j->mesh_factor != 1.0) {
		char g[UMB_FMT_G17_LEN];
		st = umb_table_set_prov(t, "mesh.factor", umb_fmt_g17(g, j->mesh_factor), err);
	}
	if (!st)
		st = umb_table_set_prov(t, "umbra.version", UMBRA_VERSION, err);
	if (!st)
		st = umb_table_set_prov(t, "generator", "umbra-studio", err);
	return st;
}

static void worker(GTask *task, gpointer source, gpointer data, GCancellable *cancel)
{
	struct job_data *j = data;
	struct umb_scene *scene = NULL;
	struct umb_tablegen_options o;
	double *az = NULL, *el = NULL, *speeds = NULL;
	size_t naz = 0, nel = 0, nch, n_speeds = 0;
	int speed_range = 0;
	const struct umb_table_channel *ch;
	struct umb_table *t = NULL;
	gint64 t0 = g_get_monotonic_time();
	umb_tablegen_options_default(&o);
	o.kind = j->req.kind;
	o.spacing_m = j->req.spacing_m;
	o.bounces = j->req.bounces;
	o.threads = j->req.threads;
	o.shadows = j->req.shadows;
	o.adaptive_tol = j->req.adaptive_tol;
	o.progress = on_progress;
	o.progress_user = j;
	if (j->req.ref_default)
		umb_tablegen_default_ref(j->mesh, o.r_ref_m);
	else
		memcpy(o.r_ref_m, j->req.ref_m, sizeof o.r_ref_m);
	if (j->req.band_ir) /* Kirchhoff: the infrared optical properties, as umbra tables --band ir */
		for (size_t k = 0; k < j->mesh->n_facets; k++)
			umb_surface_ir(&j->surf[k], &j->surf[k]);
	if (j->req.speed_spec) {
		if ((j->st = umb_table_range_parse(j->req.speed_spec, "speed ratio", 0.0, 0, &speeds, &n_speeds,
						   &speed_range, &j->err)))
			goto out;
		if (speed_range) {
			o.speed_ratios = speeds;
			o.n_speed_ratios = n_speeds;
		} else {
			o.speed_ratio = speeds[0];
		}
	}
	umb_tablegen_channels(o.kind, &ch, &nch);
	if ((j->st = umb_scene_new(j->mesh, &scene, &j->err)) ||
	    (j->st = j->req.az_spec ? umb_table_grid_parse(j->req.az_spec, UMB_TABLE_AXIS_AZ, &az, &naz, &j->err)
				    : umb_table_grid_full(UMB_TABLE_AXIS_AZ, j->req.step_deg, &az, &naz, &j->err)) ||
	    (j->st = j->req.el_spec ? umb_table_grid_parse(j->req.el_spec, UMB_TABLE_AXIS_EL, &el, &nel, &j->err)
				    : umb_table_grid_full(UMB_TABLE_AXIS_EL, j->req.step_deg, &el, &nel, &j->err)) ||
	    (j->st = umb_table_new(umb_tablegen_kind_str(o.kind), az, naz, el, nel, ch, nch, &t, &j->err)) ||
	    (j->st = umb_tablegen_add_axes(&o, t, &j->err)) ||
	    /* the key umbra sim checks for an infrared table (src/tables_tool.h TABLES_PROV_BAND) */
	    (j->req.band_ir && (j->st = umb_table_set_prov(t, "tables.band", "ir", &j->err))))
		goto out;
	/* the inputs, under the keys umbra tables writes (src/tables_tool.h),
	 * so that umbra table check finds the mesh, materials and unit */
	if ((j->st = set_input_prov(j, t)))
		goto out;
	g_atomic_int_set(&j->w->job.total, (gint)umb_table_n_dirs(t));
	if ((j->st = umb_tablegen_fill(scene, j->surf, &o, t, &j->stats, &j->err)))
		goto out;
	if ((j->st = umb_table_write(t, j->req.out_path, &j->err)))
		goto out;
	if ((j->st = umb_table_prepare(t, &j->err)))
		goto out;
	j->table = t;
	t = NULL;
out:
	j->secs = (g_get_monotonic_time() - t0) * 1e-6;
	umb_table_free(t);
	free(az);
	free(el);
	free(speeds);
	umb_scene_free(scene);
	g_task_return_boolean(task, j->st == UMB_OK);
}

static void fmt_time(char *buf, size_t n, double s)
{
	if (s < 60)
		studio_snprintf(buf, n, "%.0f s", s);
	else if (s < 3600)
		snprintf(buf, n, "%d min %02d s", (int)(s / 60), (int)fmod(s, 60));
	else
		snprintf(buf, n, "%d h %02d min", (int)(s / 3600), (int)fmod(s / 60, 60));
}

static gboolean on_tick(gpointer user)
{
	StudioWindow *w = user;
	int done = g_atomic_int_get(&w->job.done), total = g_atomic_int_get(&w->job.total);
	double frac = total > 0 ? (double)done / total : 0;
	double el = (g_get_monotonic_time() - w->job.start_us) * 1e-6;
	char txt[128], left[48];
	if (done > 0 && done < total) {
		fmt_time(left, sizeof left, el * (total - done) / done);
		snprintf(txt, sizeof txt, "%d / %d directions — %s left", done, total, left);
	} else {
		snprintf(txt, sizeof txt, "%d / %d directions", done, total);
	}
	gtk_progress_bar_set_fraction(GTK_PROGRESS_BAR(w->job_progress), frac);
	gtk_progress_bar_set_text(GTK_PROGRESS_BAR(w->job_progress), txt);
	return G_SOURCE_CONTINUE;
}

static void job_finish_ui(StudioWindow *w)
{
	w->job.running = 0;
	if (w->job.timer)
		g_source_remove(w->job.timer);
	w->job.timer = 0;
	gtk_widget_hide(w->job_progress);
	gtk_widget_hide(w->job_cancel);
	g_clear_object(&w->job.cancel);
	studio_window_doc_changed(w);
}

static void on_done(GObject *src, GAsyncResult *res, gpointer user)
{
	StudioWindow *w = STUDIO_WINDOW(src);
	struct job_data *j = g_task_get_task_data(G_TASK(res));
	g_free(w->job_status);
	g_free(w->job_message);
	if (j->st == UMB_OK) {
		w->job_status = g_strdup("done");
		if (j->table->n_x)
			w->job_message = studio_strdup_printf("%s: %zu directions x %zu %s nodes, %zu rays in %.1f s; "
							 "the force map shows the first node (%g)", j->req.out_path,
							 j->stats.directions, j->table->x[0].n, j->table->x[0].name,
							 j->stats.rays, j->secs, j->table->x[0].nodes[0]);
		else
			w->job_message = studio_strdup_printf("%s: %zu directions, %zu rays in %.1f s", j->req.out_path,
							 j->stats.directions, j->stats.rays, j->secs);
		if (j->edited) { /* set_input_prov recorded no mesh hash */
			char *m = w->job_message;
			w->job_message = g_strconcat(m, "; made from edits not saved: the table records no mesh "
						     "hash (save, then generate, to check it with umbra table check)", NULL);
			g_free(m);
		}
		umb_table_free(w->table);
		w->table = j->table;
		j->table = NULL;
		g_free(w->table_path);
		w->table_path = g_strdup(j->req.out_path);
		GtkComboBoxText *c = GTK_COMBO_BOX_TEXT(w->channel_combo);
		gtk_combo_box_text_remove_all(c);
		for (size_t i = 0; i < w->table->n_channels; i++) {
			char *lab = g_strdup_printf("%s (%s)", w->table->channels[i].name, w->table->channels[i].unit);
			gtk_combo_box_text_append(c, w->table->channels[i].name, lab);
			g_free(lab);
		}
		gtk_combo_box_set_active(GTK_COMBO_BOX(c), 0);
		studio_window_plot_changed(w);
		studio_window_status(w, "Table written: %s", w->job_message);
	} else if (j->st == UMB_ERR_CANCELLED) {
		w->job_status = g_strdup("cancelled");
		w->job_message = g_strdup_printf("cancelled after %d of %d directions; %s not written",
						 g_atomic_int_get(&w->job.done), g_atomic_int_get(&w->job.total),
						 j->req.out_path);
		studio_window_error(w, GTK_MESSAGE_INFO, "Table generation %s", w->job_message);
		studio_window_status(w, "Table generation cancelled.");
	} else {
		w->job_status = g_strdup("error");
		w->job_message = g_strdup(j->err.msg);
		studio_window_error(w, GTK_MESSAGE_ERROR, "Table generation for %s failed: %s", j->mesh_path,
				    j->err.msg);
	}
	job_finish_ui(w);
}

void studio_jobs_start(StudioWindow *w, const struct studio_tablegen_request *req)
{
	struct umb_err err = { 0 };
	if (w->job.running) {
		studio_window_error(w, GTK_MESSAGE_ERROR, "A table is already being generated: cancel it first");
		return;
	}
	struct job_data *j = g_new0(struct job_data, 1);
	if (umb_mesh_clone(w->doc->mesh, &j->mesh, &err)) {
		studio_window_error(w, GTK_MESSAGE_ERROR, "Generate table: %s", err.msg);
		g_free(j);
		return;
	}
	j->surf = studio_doc_surfaces(w->doc);
	j->req = *req;
	j->req.out_path = g_strdup(req->out_path);
	j->req.az_spec = g_strdup(req->az_spec);
	j->req.el_spec = g_strdup(req->el_spec);
	j->req.speed_spec = g_strdup(req->speed_spec);
	j->mesh_path = g_strdup(w->doc->path);
	j->materials_path = g_strdup(w->doc->materials_path);
	j->mats_text = w->doc->mats_text ? g_strndup(w->doc->mats_text, w->doc->mats_len) : NULL;
	j->mats_len = w->doc->mats_len;
	j->mesh_factor = w->doc->mesh_factor;
	j->edited = w->doc->dirty;
	j->w = w;
	j->cancel = g_cancellable_new();
	w->job.cancel = g_object_ref(j->cancel);
	g_atomic_int_set(&w->job.done, 0);
	g_atomic_int_set(&w->job.total, 0);
	g_atomic_int_set(&w->job.updates, 0);
	w->job.start_us = g_get_monotonic_time();
	w->job.running = 1;
	g_free(w->job_status);
	w->job_status = g_strdup("running");
	g_free(w->job_message);
	w->job_message = NULL;
	gtk_widget_show(w->job_progress);
	gtk_widget_show(w->job_cancel);
	w->job.timer = g_timeout_add(100, on_tick, w);
	on_tick(w);
	if (req->az_spec || req->el_spec)
		studio_window_status(w, "Generating a %s table (az %s, el %s) into %s …", umb_tablegen_kind_str(req->kind),
				     req->az_spec ? req->az_spec : "full", req->el_spec ? req->el_spec : "full", req->out_path);
	else
		studio_window_status(w, "Generating a %s table (%.3g° grid) into %s …", umb_tablegen_kind_str(req->kind),
				     req->step_deg, req->out_path);
	/* the window is kept alive by the task's source object reference */
	GTask *task = g_task_new(w, NULL, on_done, NULL);
	g_task_set_task_data(task, j, (GDestroyNotify)job_data_free);
	g_task_run_in_thread(task, worker);
	g_object_unref(task);
	studio_window_doc_changed(w);
}

void studio_jobs_cancel(StudioWindow *w)
{
	if (w->job.running && w->job.cancel) {
		g_cancellable_cancel(w->job.cancel);
		studio_window_status(w, "Cancelling …");
	}
}

/* ---- dialog ---- */

void studio_jobs_dialog(StudioWindow *w)
{
	GtkWidget *dlg = gtk_dialog_new_with_buttons("Generate a force/torque table", GTK_WINDOW(w),
						     GTK_DIALOG_MODAL | GTK_DIALOG_DESTROY_WITH_PARENT |
						     GTK_DIALOG_USE_HEADER_BAR,
						     "_Cancel", GTK_RESPONSE_CANCEL, "_Generate", GTK_RESPONSE_OK, NULL);
	gtk_dialog_set_default_response(GTK_DIALOG(dlg), GTK_RESPONSE_OK);
	GtkWidget *grid = gtk_grid_new();
	gtk_grid_set_row_spacing(GTK_GRID(grid), 6);
	gtk_grid_set_column_spacing(GTK_GRID(grid), 10);
	gtk_container_set_border_width(GTK_CONTAINER(grid), 12);
	gtk_container_add(GTK_CONTAINER(gtk_dialog_get_content_area(GTK_DIALOG(dlg))), grid);
	int row = 0;
#define LABEL(t) do { GtkWidget *l_ = gtk_label_new(t); gtk_label_set_xalign(GTK_LABEL(l_), 1); \
	gtk_grid_attach(GTK_GRID(grid), l_, 0, row, 1, 1); } while (0)
	LABEL("Kind");
	GtkWidget *kind = gtk_combo_box_text_new();
	gtk_combo_box_text_append(GTK_COMBO_BOX_TEXT(kind), "srp", "Solar radiation pressure (srp)");
	gtk_combo_box_text_append(GTK_COMBO_BOX_TEXT(kind), "drag", "Free-molecular drag (drag)");
	gtk_combo_box_text_append(GTK_COMBO_BOX_TEXT(kind), "area", "Cross-section area (area)");
	gtk_combo_box_set_active_id(GTK_COMBO_BOX(kind), "srp");
	gtk_grid_attach(GTK_GRID(grid), kind, 1, row++, 2, 1);
	LABEL("Angle increment (deg)");
	GtkWidget *step = gtk_spin_button_new_with_range(0.5, 45, 0.5);
	gtk_spin_button_set_value(GTK_SPIN_BUTTON(step), 5);
	gtk_grid_attach(GTK_GRID(grid), step, 1, row, 1, 1);
	gtk_grid_attach(GTK_GRID(grid), gtk_label_new("full sphere: azimuth −180…180, elevation −90…90"), 2, row++, 1, 1);
	LABEL("Azimuth range (deg)");
	GtkWidget *aze = gtk_entry_new();
	gtk_entry_set_placeholder_text(GTK_ENTRY(aze), "full sphere at the increment");
	gtk_grid_attach(GTK_GRID(grid), aze, 1, row, 1, 1);
	gtk_grid_attach(GTK_GRID(grid), gtk_label_new("START:STEP:END, e.g. -90:10:90"), 2, row++, 1, 1);
	LABEL("Elevation range (deg)");
	GtkWidget *ele = gtk_entry_new();
	gtk_entry_set_placeholder_text(GTK_ENTRY(ele), "full sphere at the increment");
	gtk_grid_attach(GTK_GRID(grid), ele, 1, row, 1, 1);
	gtk_grid_attach(GTK_GRID(grid), gtk_label_new("START:STEP:END, e.g. 0:10:60"), 2, row++, 1, 1);
	LABEL("Ray spacing (m)");
	GtkWidget *spacing = gtk_spin_button_new_with_range(0, 10, 0.001);
	gtk_spin_button_set_digits(GTK_SPIN_BUTTON(spacing), 4);
	gtk_spin_button_set_value(GTK_SPIN_BUTTON(spacing), w->doc->spacing_m);
	gtk_grid_attach(GTK_GRID(grid), spacing, 1, row, 1, 1);
	gtk_grid_attach(GTK_GRID(grid), gtk_label_new("0: default from the model size"), 2, row++, 1, 1);
	LABEL("Shadows");
	GtkWidget *shadows = gtk_combo_box_text_new();
	gtk_combo_box_text_append(GTK_COMBO_BOX_TEXT(shadows), "sampled",
				  "Sampled: one ray per cell of the spacing");
	gtk_combo_box_text_append(GTK_COMBO_BOX_TEXT(shadows), "exact",
				  "Exact: lit polygons by clipping (no spacing, ~5x slower)");
	gtk_combo_box_set_active_id(GTK_COMBO_BOX(shadows), umb_illum_shadows_str(w->doc->shadows));
	gtk_grid_attach(GTK_GRID(grid), shadows, 1, row++, 2, 1);
	LABEL("Adaptive tolerance");
	GtkWidget *adaptive = gtk_spin_button_new_with_range(0, 1, 0.05);
	gtk_spin_button_set_digits(GTK_SPIN_BUTTON(adaptive), 2);
	gtk_widget_set_tooltip_text(adaptive, "Sampled shadows: sample a coarse direction grid in full and "
				    "trace only where its corners disagree (umbra tables --adaptive TOL)");
	gtk_grid_attach(GTK_GRID(grid), adaptive, 1, row, 1, 1);
	gtk_grid_attach(GTK_GRID(grid), gtk_label_new("0: off; e.g. 0.5, sampled shadows only"), 2, row++, 1, 1);
	g_signal_connect(shadows, "changed", G_CALLBACK(on_shadows_changed), adaptive);
	on_shadows_changed(GTK_COMBO_BOX(shadows), adaptive);
	LABEL("Specular bounces (srp)");
	GtkWidget *bounces = gtk_spin_button_new_with_range(0, UMB_TABLEGEN_MAX_BOUNCES, 1);
	gtk_grid_attach(GTK_GRID(grid), bounces, 1, row++, 1, 1);
	g_object_set_data(G_OBJECT(kind), "umbra-bounces", bounces);
	LABEL("Band (srp)");
	GtkWidget *band = gtk_combo_box_text_new();
	gtk_combo_box_text_append(GTK_COMBO_BOX_TEXT(band), "solar", "Solar: the materials' solar properties");
	gtk_combo_box_text_append(GTK_COMBO_BOX_TEXT(band), "ir",
				  "Infrared: absorptivity = emissivity, for Earth-infrared pressure (ir_table)");
	gtk_combo_box_set_active_id(GTK_COMBO_BOX(band), "solar");
	gtk_grid_attach(GTK_GRID(grid), band, 1, row++, 2, 1);
	g_object_set_data(G_OBJECT(kind), "umbra-band", band);
	LABEL("Speed ratio (drag)");
	GtkWidget *speed = gtk_entry_new();
	gtk_entry_set_placeholder_text(GTK_ENTRY(speed), "default 7.5");
	gtk_widget_set_tooltip_text(speed, "Molecular speed ratio s = V / sqrt(2 k T / m): one value, or "
				    "START:STEP:END for a speed_ratio axis that umbra sim interpolates");
	gtk_widget_set_sensitive(speed, FALSE);
	gtk_grid_attach(GTK_GRID(grid), speed, 1, row, 1, 1);
	gtk_grid_attach(GTK_GRID(grid), gtk_label_new("S, or START:STEP:END, e.g. 4:2:12"), 2, row++, 1, 1);
	g_object_set_data(G_OBJECT(kind), "umbra-speed", speed);
	LABEL("Reference point (m)");
	double ref[3];
	int cov = umb_tablegen_default_ref(w->doc->mesh, ref);
	for (int i = 0; i < 3; i++) /* show the centre of volume's rounding residue (~1e-16 m) as 0 */
		if (fabs(ref[i]) < 1e-12 * umb_mesh_size(w->doc->mesh))
			ref[i] = 0;
	GtkWidget *refe = gtk_entry_new();
	char buf[128];
	studio_snprintf(buf, sizeof buf, "%.6g, %.6g, %.6g", ref[0], ref[1], ref[2]);
	gtk_entry_set_text(GTK_ENTRY(refe), buf);
	gtk_grid_attach(GTK_GRID(grid), refe, 1, row, 1, 1);
	gtk_grid_attach(GTK_GRID(grid), gtk_label_new(cov ? "default: centre of volume" : "default: origin"), 2, row++, 1, 1);
	LABEL("Materials");
	GtkWidget *ml = gtk_label_new(w->doc->materials_path ? w->doc->materials_path : "none: built-in default surface");
	gtk_label_set_xalign(GTK_LABEL(ml), 0);
	gtk_grid_attach(GTK_GRID(grid), ml, 1, row++, 2, 1);
	LABEL("Output table");
	GtkWidget *out = gtk_entry_new();
	char *dir = g_path_get_dirname(w->doc->path), *base = g_path_get_basename(w->doc->path), *dot = strrchr(base, '.');
	if (dot)
		*dot = 0;
	char *stem = g_build_filename(dir, base, NULL), *def = default_table_name(stem, "srp");
	gtk_entry_set_text(GTK_ENTRY(out), def);
	gtk_entry_set_width_chars(GTK_ENTRY(out), 48);
	g_object_set_data_full(G_OBJECT(out), "umbra-stem", stem, g_free);
	g_signal_connect(kind, "changed", G_CALLBACK(on_kind_changed), out);
	g_free(def);
	g_free(dir);
	g_free(base);
	gtk_grid_attach(GTK_GRID(grid), out, 1, row++, 2, 1);
	GtkWidget *info = gtk_label_new(NULL);   /* why the ranges were refused */
	gtk_label_set_xalign(GTK_LABEL(info), 0);
	gtk_label_set_line_wrap(GTK_LABEL(info), TRUE);
	gtk_grid_attach(GTK_GRID(grid), info, 0, row++, 3, 1);
#undef LABEL
	/* Enter in any field is Generate, as the default button */
	for (GtkWidget **e = (GtkWidget *[]){ step, aze, ele, spacing, adaptive, bounces, speed, refe, out, NULL }; *e; e++)
		gtk_entry_set_activates_default(GTK_ENTRY(*e), TRUE);
	/* Enter in a spin button with a value out of range or no number: the
	 * message, not GTK's silent clamping or reverting and then Generate */
	static const char *const spin_names[] = { "Angle increment (deg)", "Ray spacing (m)", "Adaptive tolerance",
						  "Specular bounces" };
	GtkWidget *spins[] = { step, spacing, adaptive, bounces };
	for (int i = 0; i < 4; i++) {
		/* not "numeric": GTK's numeric filter dropped keys past the shown
		 * digits without a word (2.25 deg became 2.2, a 0.00005 m spacing
		 * 0.0000 = the default); spin_read refuses what is no number */
		gtk_spin_button_set_numeric(GTK_SPIN_BUTTON(spins[i]), FALSE);
		g_object_set_data(G_OBJECT(spins[i]), "umbra-what", (gpointer)spin_names[i]);
		g_object_set_data(G_OBJECT(spins[i]), "umbra-integer", GINT_TO_POINTER(spins[i] == bounces));
		g_signal_connect(spins[i], "activate", G_CALLBACK(on_spin_activate), info);
	}
	gtk_widget_show_all(dlg);
	while (gtk_dialog_run(GTK_DIALOG(dlg)) == GTK_RESPONSE_OK) {
		struct studio_tablegen_request req = { 0 };
		const char *spec[2] = { gtk_entry_get_text(GTK_ENTRY(aze)), gtk_entry_get_text(GTK_ENTRY(ele)) };
		const char *speed_text = gtk_entry_get_text(GTK_ENTRY(speed));
		GError *ge = NULL;
		for (int i = 0; i < 2 && !ge; i++)
			if (*spec[i] && !check_range(spec[i], i ? UMB_TABLE_AXIS_EL : UMB_TABLE_AXIS_AZ, &ge))
				break;
		if (!ge && gtk_widget_get_sensitive(speed) && *speed_text)
			check_speed(speed_text, &ge);
		/* the numbers as typed (GTK's spin buttons keep their old value until
		 * Enter or Tab, so a value typed before a click on Generate was not used) */
		if (!ge)
			spin_read(step, "Angle increment (deg)", 0, &req.step_deg, &ge);
		if (!ge)
			spin_read(spacing, "Ray spacing (m)", 0, &req.spacing_m, &ge);
		if (!ge && gtk_widget_get_sensitive(adaptive))
			spin_read(adaptive, "Adaptive tolerance", 0, &req.adaptive_tol, &ge);
		double nb = 0;
		if (!ge && gtk_widget_get_sensitive(bounces))
			spin_read(bounces, "Specular bounces", 1, &nb, &ge);
		if (!ge && !studio_parse_point(gtk_entry_get_text(GTK_ENTRY(refe)), req.ref_m))
			g_set_error(&ge, G_OPTION_ERROR, G_OPTION_ERROR_BAD_VALUE,
				    "Reference point '%s': expected X, Y, Z in metres (with decimal commas: X; Y; Z)",
				    gtk_entry_get_text(GTK_ENTRY(refe)));
		if (ge) { /* keep the dialog open with the parser's message */
			show_refusal(info, ge->message);
			g_error_free(ge);
			continue;
		}
		req.az_spec = *spec[0] ? g_strdup(spec[0]) : NULL;
		req.el_spec = *spec[1] ? g_strdup(spec[1]) : NULL;
		umb_tablegen_kind_parse(gtk_combo_box_get_active_id(GTK_COMBO_BOX(kind)), &req.kind);
		req.bounces = (int)nb;
		umb_illum_shadows_parse(gtk_combo_box_get_active_id(GTK_COMBO_BOX(shadows)), &req.shadows,
					NULL);
		req.band_ir = !g_strcmp0(gtk_combo_box_get_active_id(GTK_COMBO_BOX(band)), "ir");
		req.speed_spec = req.kind == UMB_TABLEGEN_DRAG && *speed_text ? g_strdup(speed_text) : NULL;
		req.ref_default = 0;
		req.out_path = g_strdup(gtk_entry_get_text(GTK_ENTRY(out)));
		studio_jobs_start(w, &req);
		studio_tablegen_request_clear(&req);
		break;
	}
	gtk_widget_destroy(dlg);
}
