/* Umbra Studio: the document (model state) behind the window.
 *
 * Plain GLib C, no GTK: the mesh, its ray-casting scene, the masks of the
 * six check directions (and of one free direction), the orientation report,
 * the materials, the selection and the undo/redo stack of edits.  Every edit
 * (flip of a facet list, material assignment) goes through studio_doc_apply()
 * so that it can be undone; after an edit the masks are recomputed.
 */
#ifndef STUDIO_DOC_H
#define STUDIO_DOC_H

#include <glib.h>
#include <stddef.h>
#include <stdint.h>

#include "umbra/illum.h"
#include "umbra/material.h"
#include "umbra/mesh.h"
#include "umbra/orient.h"
#include "umbra/scene.h"
#include "umbra/validate.h"

enum studio_edit_kind {
	STUDIO_EDIT_FLIP = 0,     /* reverse the winding of facets[] (self-inverse) */
	STUDIO_EDIT_MATERIAL,     /* facets[] get material new_mat (old_mat[] kept for undo) */
};

struct studio_edit {
	enum studio_edit_kind kind;
	size_t n;
	size_t *facets;           /* [n] mesh facet indices */
	uint32_t *old_mat;        /* [n] material before (STUDIO_EDIT_MATERIAL) */
	uint32_t new_mat;
	char *label;              /* "Flip 2 facets", for menus and the status bar */
};

struct studio_doc {
	char *path;                       /* mesh file */
	struct umb_mesh *mesh;
	struct umb_mesh_load_stats stats;
	struct umb_scene *scene;
	double spacing_m;                 /* mask sampling spacing (m) */
	enum umb_illum_shadows shadows;   /* how the masks find the lit parts (default sampled) */

	struct umb_illum six[6];          /* masks of umb_six_dirs */
	struct umb_illum_summary six_sum[6];
	int six_ok;
	struct umb_illum one;             /* mask of the free direction */
	double one_dir[3];
	int one_ok;

	int checked;                      /* orient report valid for the current mesh */
	struct umb_orient_report orient;
	uint8_t *suspect;                 /* [n_facets] 1 if a suspect of the last check */

	struct umb_validation valid;
	int valid_ok;

	char *materials_path;             /* or NULL */
	struct umb_materials *mats;       /* or NULL */
	char *mats_text;                  /* bytes of materials_path as read (the tables' provenance) */
	gsize mats_len;
	double mesh_factor;               /* metres per file unit of path (the load's unit x scale;
					   * 1 after a save, which writes metres) */
	uint8_t *matched;                 /* [n_facets] from umb_materials_assign */
	size_t unmatched;

	uint8_t *problem;                 /* [n_facets] 1: on an open or non-manifold edge,
					   * 2: on an inconsistently wound edge */
	size_t n_problem;
	uint8_t *selected;                /* [n_facets] */
	size_t n_selected;

	GPtrArray *undo;                  /* of struct studio_edit *, last = most recent */
	GPtrArray *redo;
	int dirty;                        /* edited since open/save */
};

/* Load a mesh (and materials_path if not NULL; else <stem>.materials.ini
 * next to the mesh when it exists) and compute the validation report and
 * the six masks.  On failure *out is untouched and err names the file. */
enum umb_status studio_doc_open(const char *path, const char *materials_path,
				const struct umb_mesh_load_options *opts,
				struct studio_doc **out, struct umb_err *err);
void studio_doc_free(struct studio_doc *d);

/* Recompute the six masks (and the free direction if set) and the report. */
enum umb_status studio_doc_update_masks(struct studio_doc *d, struct umb_err *err);

/* Set and compute the free direction (body frame, towards the source). */
enum umb_status studio_doc_set_dir(struct studio_doc *d, const double dir[3],
				   struct umb_err *err);

/* Run the normal-orientation check (suspects, d->checked = 1). */
enum umb_status studio_doc_check(struct studio_doc *d, struct umb_err *err);

/* Apply a new edit (takes ownership), push it on the undo stack, clear redo. */
enum umb_status studio_doc_apply(struct studio_doc *d, struct studio_edit *e,
				 struct umb_err *err);
enum umb_status studio_doc_undo(struct studio_doc *d, struct umb_err *err);
enum umb_status studio_doc_redo(struct studio_doc *d, struct umb_err *err);

/* Edits. */
struct studio_edit *studio_edit_flip(const size_t *facets, size_t n);
struct studio_edit *studio_edit_material(const struct studio_doc *d, const size_t *facets,
					 size_t n, uint32_t new_mat);
void studio_edit_free(struct studio_edit *e);

/* Index of a material name in the mesh, adding it if new. */
uint32_t studio_doc_material_index(struct studio_doc *d, const char *name);

/* Selection helpers. */
void studio_doc_select_none(struct studio_doc *d);
void studio_doc_select(struct studio_doc *d, size_t k, int on);
void studio_doc_select_suspects(struct studio_doc *d);
void studio_doc_select_material(struct studio_doc *d, uint32_t mat);
/* Facet indices of the selection: malloc'ed array of *n (g_free). */
size_t *studio_doc_selection(const struct studio_doc *d, size_t *n);

/* Save the mesh (format by extension, umb_mesh_export) and, when
 * materials_out is not NULL, a materials file with one group per material
 * of the mesh (its resolved properties, every key of the file format).
 * The document then is the saved files: path, the mesh's SHA-256, the
 * materials path and text follow them, so that a table generated next
 * records the files it can be checked against (umbra table check). */
enum umb_status studio_doc_save(struct studio_doc *d, const char *mesh_out,
				const char *materials_out, struct umb_err *err);

/* Surfaces of every facet (g_free), for table generation. */
struct umb_surface *studio_doc_surfaces(const struct studio_doc *d);

#endif
