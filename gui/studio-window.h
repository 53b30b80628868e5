/* Umbra Studio: the main window (private to gui/).
 *
 * The window owns the document (studio-doc.h), the GL drawing module
 * (gldraw.h, created in the GtkGLArea's realize handler), the table being
 * shown in the force-map tab and the running table-generation job.  Every
 * user command is a GAction of the window ("win.check", "win.flip-suspects",
 * ...), so menus, buttons, keyboard shortcuts and the headless --action
 * script run the same code.
 */
#ifndef STUDIO_WINDOW_H
#define STUDIO_WINDOW_H

#include <gtk/gtk.h>

#include "studio-doc.h"
#include "studio-albedo.h"
#include "studio-plot.h"
#include "umbra/gldraw.h"
#include "umbra/table.h"
#include "umbra/tablegen.h"

G_BEGIN_DECLS

#define STUDIO_TYPE_WINDOW (studio_window_get_type())
G_DECLARE_FINAL_TYPE(StudioWindow, studio_window, STUDIO, WINDOW, GtkApplicationWindow)

enum studio_mode {
	STUDIO_MODE_SHADED = 0,
	STUDIO_MODE_WIREFRAME,
	STUDIO_MODE_NORMALS,
	STUDIO_MODE_MATERIALS,
	STUDIO_MODE_SIX,
	STUDIO_MODE_DIR,
	STUDIO_MODE_LITFRAC,
};

/* Table-generation request (dialog or script). */
struct studio_tablegen_request {
	enum umb_tablegen_kind kind;
	double step_deg;        /* full-sphere grid step (deg) */
	double spacing_m;       /* ray spacing (m), <= 0: library default */
	int bounces;            /* srp specular bounces */
	int ref_default;        /* 1: umb_tablegen_default_ref, else ref_m */
	double ref_m[3];
	unsigned threads;       /* 0: all processors */
	enum umb_illum_shadows shadows; /* sampled (default) or exact lit polygons */
	char *out_path;         /* table file to write */
	char *az_spec, *el_spec; /* "START:STEP:END" (deg, umb_table_grid_parse); NULL: full sphere at step_deg */
	int band_ir;            /* srp: the materials' infrared properties (umbra tables --band ir) */
	char *speed_spec;       /* drag: speed ratio "S" or nodes "START:STEP:END" (a speed_ratio
				 * axis, umbra tables --speed-ratio); NULL: the library default */
	double adaptive_tol;    /* sampled shadows: > 0 adaptive across directions (umbra tables
				 * --adaptive TOL); 0: every direction sampled in full */
};

/* Job state shared with the worker thread (fields marked atomic). */
struct studio_job {
	GCancellable *cancel;
	gint done, total;       /* atomic: directions finished / all */
	gint updates;           /* atomic: progress callbacks seen */
	gint64 start_us;
	guint timer;
	int running;
};

struct _StudioWindow {
	GtkApplicationWindow parent;

	/* template children */
	GtkWidget *header, *infobar, *info_label, *report_label, *check_label, *facet_label;
	GtkWidget *material_combo, *assign_button, *selmat_button, *notebook, *mode_combo;
	GtkWidget *overlay, *glarea, *hud, *dir_box, *az_scale, *el_scale;
	GtkWidget *channel_combo, *plot_combo, *cut_spin, *plot_readout, *plot_area, *export_button;
	GtkWidget *status_label, *job_progress, *job_cancel;
	GtkAdjustment *az_adj, *el_adj, *cut_adj;

	struct studio_doc *doc;
	unsigned doc_gen, uploaded_gen;  /* bumped on every change of the mesh */
	struct umb_mesh_load_options load_opts;
	char *materials_arg;             /* --materials */

	struct umb_gl *gl;
	struct umb_gl_camera cam;
	enum studio_mode mode;
	double ref_m[3];                 /* default torque reference point (m, body frame) */
	int ref_cov;                     /* 1: it is the centre of volume */
	long picked;                     /* facet shown in the side panel, or -1 */
	int picked_panel;                /* six-direction panel of the pick, or -1 */
	unsigned render_count;
	char *gl_error;

	/* mouse */
	int dragging, drag_button, drag_moved;
	double drag_x, drag_y, press_x, press_y;
	GdkModifierType drag_state;
	int box_on;                      /* box selection in progress */
	double box[4];                   /* its corners (view pixels) */

	/* force map */
	struct umb_table *table;
	char *table_path;
	struct studio_plot plot;

	/* table generation */
	struct studio_job job;
	char *job_status;                /* "none", "running", "done", "cancelled", "error" */
	char *job_message;
	char *job_out;

	/* albedo view */
	struct studio_albedo *albedo;
	GtkWidget *albedo_area, *albedo_alt, *albedo_inc;
	guint albedo_timer;

	/* last error shown in the info bar, for the headless state dump */
	char *last_error;
	guint n_errors;

	/* questions before edits or a running table job are dropped
	 * (studio_dialog_confirm_discard), for the state dump; answer: the
	 * scripted answer to the next one (answer=cancel|discard), 0: ask */
	char *last_question;
	guint n_questions;
	int question_open;               /* 1 while the question waits for its answer */
	int answer;
};

StudioWindow *studio_window_new(GtkApplication *app);

/* Show an error in the info bar (and remember it); also used for warnings. */
void studio_window_error(StudioWindow *w, GtkMessageType type, const char *fmt, ...)
	G_GNUC_PRINTF(3, 4);
void studio_window_status(StudioWindow *w, const char *fmt, ...) G_GNUC_PRINTF(2, 3);

/* Open a mesh; errors go to the info bar and the previous model stays. */
gboolean studio_window_open(StudioWindow *w, const char *path);
/* Open with these load options (unit, scale) instead of the command line's. */
gboolean studio_window_open_with(StudioWindow *w, const char *path, const struct umb_mesh_load_options *opts);
gboolean studio_window_open_table(StudioWindow *w, const char *path);
void studio_window_set_mode(StudioWindow *w, enum studio_mode mode);
void studio_window_doc_changed(StudioWindow *w);

/* Write the window's pixels to a PNG file; FALSE (and err) on failure. */
gboolean studio_window_screenshot(StudioWindow *w, const char *path, GError **err);
/* Write the 3D view's pixels (GL drawing and HUD: scale bar, legends) to a
 * PNG file; FALSE (and err) on failure, nothing written. */
gboolean studio_window_save_view(StudioWindow *w, const char *path, GError **err);

/* Headless state dump (JSON); probe_facet >= 0 adds its pixel position. */
gboolean studio_window_write_state(StudioWindow *w, const char *path, long probe_facet,
				   int probe_panel, GError **err);

/* Table generation (studio-jobs.c). */
void studio_jobs_start(StudioWindow *w, const struct studio_tablegen_request *req);
void studio_jobs_cancel(StudioWindow *w);
void studio_jobs_dialog(StudioWindow *w);
gboolean studio_tablegen_request_parse(const char *text, struct studio_tablegen_request *req,
				       GError **err);
void studio_tablegen_request_clear(struct studio_tablegen_request *req);

/* Force-map tab. */
void studio_window_plot_changed(StudioWindow *w);

/* Within the window's files (studio-window.c: the window, its side panel and
 * GL view; studio-actions.c; studio-dialogs.c; studio-input.c; studio-state.c). */
void studio_window_update_report(StudioWindow *w);
void studio_window_update_facet_info(StudioWindow *w);
void studio_window_update_actions(StudioWindow *w);
void studio_window_update_materials_combo(StudioWindow *w);
/* "value-changed" of the source azimuth/elevation adjustments. */
void studio_window_dir_changed_cb(GtkAdjustment *adj, StudioWindow *w);
/* Save the mesh to mesh_out and its materials next to it (<stem>.materials.ini). */
void studio_window_save(StudioWindow *w, const char *mesh_out);
void studio_window_albedo_open(StudioWindow *w, const char *path);

/* Add the window's GActions (studio-actions.c). */
void studio_actions_install(StudioWindow *w);
/* One line per action, NAME[=ARG] and what it does (g_free the result). */
char *studio_actions_help(void);
/* Mouse bindings of the 3D view (studio-input.c); box selection over view
 * pixels (any two corners), add: keep the current selection. */
void studio_input_connect(StudioWindow *w);
void studio_input_box_select(StudioWindow *w, double x0, double y0, double x1, double y1, int add);
/* File dialogs (studio-dialogs.c), as GAction handlers; the header bar's
 * recent-files menu and main menu. */
void studio_dialog_open_mesh(GSimpleAction *a, GVariant *p, gpointer user);
void studio_dialog_save(GSimpleAction *a, GVariant *p, gpointer user);
void studio_dialog_open_table(GSimpleAction *a, GVariant *p, gpointer user);
void studio_dialog_export_plot(GSimpleAction *a, GVariant *p, gpointer user);
void studio_dialog_open_albedo(GSimpleAction *a, GVariant *p, gpointer user);
void studio_dialog_save_view(GSimpleAction *a, GVariant *p, gpointer user);
void studio_dialogs_header_menus(StudioWindow *w);
/* Before the open mesh's edits not saved (and, closing, a running table job)
 * are dropped by `doing` ("opening X", "closing the window"): ask Save /
 * Discard / Cancel.  TRUE: go on (nothing to lose, saved, or discarded). */
gboolean studio_dialog_confirm_discard(StudioWindow *w, const char *doing, int closing);

G_END_DECLS

#endif
