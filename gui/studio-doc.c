/* Umbra Studio: the document (model state), see studio-doc.h. */
#include "studio-doc.h"
#include "studio-num.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "umbra/atomic_file.h"
#include "umbra/mesh_export.h"
#include "umbra/sha256.h"

static void masks_finish(struct studio_doc *d)
{
	for (int k = 0; k < 6; k++)
		umb_illum_finish(&d->six[k]);
	umb_illum_finish(&d->one);
	d->six_ok = 0;
	d->one_ok = 0;
}

void studio_edit_free(struct studio_edit *e)
{
	if (!e)
		return;
	g_free(e->facets);
	g_free(e->old_mat);
	g_free(e->label);
	g_free(e);
}

void studio_doc_free(struct studio_doc *d)
{
	if (!d)
		return;
	masks_finish(d);
	if (d->checked)
		umb_orient_report_finish(&d->orient);
	if (d->valid_ok)
		umb_validation_finish(&d->valid);
	umb_scene_free(d->scene);
	umb_mesh_free(d->mesh);
	umb_materials_free(d->mats);
	g_free(d->materials_path);
	g_free(d->mats_text);
	g_free(d->path);
	g_free(d->suspect);
	g_free(d->matched);
	g_free(d->selected);
	g_free(d->problem);
	g_ptr_array_free(d->undo, TRUE);
	g_ptr_array_free(d->redo, TRUE);
	g_free(d);
}

/* The bytes of path (NUL-terminated), for the tables' provenance. */
static enum umb_status read_text(const char *path, char **text, gsize *len, struct umb_err *err)
{
	GError *ge = NULL;
	if (g_file_get_contents(path, text, len, &ge))
		return UMB_OK;
	enum umb_status st = umb_err_set(err, UMB_ERR_IO, "%s: %s", path, ge->message);
	g_error_free(ge);
	return st;
}

/* <dir>/<stem>.materials.ini, else <dir>/<stem up to the first '_'>.materials.ini. */
static char *find_materials(const char *mesh_path)
{
	char *dir = g_path_get_dirname(mesh_path), *base = g_path_get_basename(mesh_path);
	char *dot = strrchr(base, '.'), *found = NULL;
	if (dot)
		*dot = 0;
	for (int pass = 0; pass < 2 && !found; pass++) {
		if (pass == 1) {
			char *us = strchr(base, '_');
			if (!us)
				break;
			*us = 0;
		}
		char *name = g_strconcat(base, ".materials.ini", NULL);
		char *p = g_build_filename(dir, name, NULL);
		g_free(name);
		if (g_file_test(p, G_FILE_TEST_IS_REGULAR))
			found = p;
		else
			g_free(p);
	}
	g_free(dir);
	g_free(base);
	return found;
}

static enum umb_status update_report(struct studio_doc *d, struct umb_err *err)
{
	struct umb_validation v;
	g_free(d->matched);
	d->matched = g_malloc0(d->mesh->n_facets ? d->mesh->n_facets : 1);
	struct umb_surface *tmp = g_new(struct umb_surface, d->mesh->n_facets ? d->mesh->n_facets : 1);
	d->unmatched = umb_materials_assign(d->mats, d->mesh, tmp, d->matched);
	g_free(tmp);
	enum umb_status st = umb_mesh_validate(d->mesh, &d->stats, d->mats ? d->matched : NULL, &v, err);
	if (st)
		return st;
	if (d->valid_ok)
		umb_validation_finish(&d->valid);
	d->valid = v;
	d->valid_ok = 1;
	/* facets on problem edges, for the view */
	struct umb_mesh_edges *e = NULL;
	if (umb_mesh_edges_build(d->mesh, &e, NULL) == UMB_OK) {
		g_free(d->problem);
		d->problem = g_malloc0(d->mesh->n_facets ? d->mesh->n_facets : 1);
		d->n_problem = 0;
		for (size_t k = 0; k < d->mesh->n_facets; k++) {
			for (int i = 0; i < 3; i++) {
				size_t j = 3 * k + (size_t)i;
				if (e->uses[j] != 2)
					d->problem[k] = 1;
				else if (!d->problem[k] && e->neighbour[j] >= 0 && !e->opposite[j])
					d->problem[k] = 2;
			}
			d->n_problem += d->problem[k] != 0;
		}
		umb_mesh_edges_free(e);
	}
	return UMB_OK;
}

enum umb_status studio_doc_update_masks(struct studio_doc *d, struct umb_err *err)
{
	size_t nf = d->mesh->n_facets;
	struct umb_illum il[6];
	int k;
	for (k = 0; k < 6; k++) {
		if (umb_illum_init(&il[k], nf, err)) {
			while (k--)
				umb_illum_finish(&il[k]);
			return UMB_ERR_NOMEM;
		}
	}
	enum umb_status st = umb_illum_compute_many_shadows(d->scene, 6, umb_six_dirs, d->spacing_m,
								  d->shadows, il, err);
	if (st) {
		for (k = 0; k < 6; k++)
			umb_illum_finish(&il[k]);
		return st;
	}
	for (k = 0; k < 6; k++) {
		umb_illum_finish(&d->six[k]);
		d->six[k] = il[k];
		umb_illum_summarize(&d->six[k], d->mesh, &d->six_sum[k]);
	}
	d->six_ok = 1;
	if (d->one_ok) {
		double dir[3] = { d->one_dir[0], d->one_dir[1], d->one_dir[2] };
		if ((st = studio_doc_set_dir(d, dir, err)))
			return st;
	}
	return update_report(d, err);
}

enum umb_status studio_doc_set_dir(struct studio_doc *d, const double dir[3], struct umb_err *err)
{
	struct umb_illum il;
	if (umb_illum_init(&il, d->mesh->n_facets, err))
		return UMB_ERR_NOMEM;
	enum umb_status st = umb_illum_compute_shadows(d->scene, dir, d->spacing_m, d->shadows, &il, err);
	if (st) {
		umb_illum_finish(&il);
		return st;
	}
	umb_illum_finish(&d->one);
	d->one = il;
	memcpy(d->one_dir, il.dir, sizeof d->one_dir);
	d->one_ok = 1;
	return UMB_OK;
}

enum umb_status studio_doc_open(const char *path, const char *materials_path,
				const struct umb_mesh_load_options *opts, struct studio_doc **out,
				struct umb_err *err)
{
	struct studio_doc *d = g_new0(struct studio_doc, 1);
	enum umb_status st;
	d->undo = g_ptr_array_new_with_free_func((GDestroyNotify)studio_edit_free);
	d->redo = g_ptr_array_new_with_free_func((GDestroyNotify)studio_edit_free);
	d->path = g_strdup(path);
	if ((st = umb_mesh_load(path, opts, &d->mesh, &d->stats, err)))
		goto fail;
	d->mesh_factor = umb_mesh_unit_factor(opts ? opts->unit : UMB_UNIT_M) *
			 (opts && opts->scale > 0 ? opts->scale : 1.0);
	d->materials_path = materials_path ? g_strdup(materials_path) : find_materials(path);
	if (d->materials_path && (st = umb_materials_load(d->materials_path, &d->mats, err)))
		goto fail;
	if (d->materials_path && (st = read_text(d->materials_path, &d->mats_text, &d->mats_len, err)))
		goto fail;
	if ((st = umb_scene_new(d->mesh, &d->scene, err))) {
		umb_err_prefix(err, "%s: ", path);
		goto fail;
	}
	d->spacing_m = umb_illum_default_spacing(d->scene);
	d->suspect = g_malloc0(d->mesh->n_facets);
	d->selected = g_malloc0(d->mesh->n_facets);
	if ((st = studio_doc_update_masks(d, err))) {
		umb_err_prefix(err, "%s: ", path);
		goto fail;
	}
	*out = d;
	return UMB_OK;
fail:
	studio_doc_free(d);
	return st;
}

enum umb_status studio_doc_check(struct studio_doc *d, struct umb_err *err)
{
	struct umb_orient_report r;
	enum umb_status st = umb_orient_check(d->scene, NULL, &r, err);
	if (st)
		return st;
	if (d->checked)
		umb_orient_report_finish(&d->orient);
	d->orient = r;
	d->checked = 1;
	memset(d->suspect, 0, d->mesh->n_facets);
	for (size_t i = 0; i < r.n_suspects; i++)
		d->suspect[r.suspects[i].facet] = 1;
	return UMB_OK;
}

struct studio_edit *studio_edit_flip(const size_t *facets, size_t n)
{
	struct studio_edit *e = g_new0(struct studio_edit, 1);
	e->kind = STUDIO_EDIT_FLIP;
	e->n = n;
	e->facets = g_memdup2(facets, n * sizeof *facets);
	e->label = n == 1 ? g_strdup_printf("Flip facet %zu", facets[0])
			  : g_strdup_printf("Flip %zu facets", n);
	return e;
}

uint32_t studio_doc_material_index(struct studio_doc *d, const char *name)
{
	struct umb_mesh *m = d->mesh;
	for (size_t i = 0; i < m->n_materials; i++)
		if (!strcmp(m->material_names[i], name))
			return (uint32_t)i;
	/* the mesh's arrays are malloc'ed by the library: grow with realloc */
	char **names = realloc(m->material_names, (m->n_materials + 1) * sizeof *names);
	if (!names)
		return 0;
	m->material_names = names;
	m->material_names[m->n_materials] = strdup(name);
	return (uint32_t)m->n_materials++;
}

struct studio_edit *studio_edit_material(const struct studio_doc *d, const size_t *facets,
					 size_t n, uint32_t new_mat)
{
	struct studio_edit *e = g_new0(struct studio_edit, 1);
	e->kind = STUDIO_EDIT_MATERIAL;
	e->n = n;
	e->facets = g_memdup2(facets, n * sizeof *facets);
	e->old_mat = g_new(uint32_t, n ? n : 1);
	for (size_t i = 0; i < n; i++)
		e->old_mat[i] = d->mesh->facet_material[facets[i]];
	e->new_mat = new_mat;
	e->label = g_strdup_printf("Assign %s to %zu facet%s", d->mesh->material_names[new_mat], n,
				   n == 1 ? "" : "s");
	return e;
}

static enum umb_status run_edit(struct studio_doc *d, const struct studio_edit *e, int undo,
				struct umb_err *err)
{
	for (size_t i = 0; i < e->n; i++)
		if (e->facets[i] >= d->mesh->n_facets)
			return umb_err_set(err, UMB_ERR_RANGE, "facet %zu out of range (mesh has %zu)",
					   e->facets[i], d->mesh->n_facets);
	if (e->kind == STUDIO_EDIT_FLIP) {
		for (size_t i = 0; i < e->n; i++)
			umb_mesh_flip_facet(d->mesh, e->facets[i]);
		/* the check's suspects no longer describe the mesh: re-check */
		if (d->checked)
			return studio_doc_check(d, err) ? err->status : studio_doc_update_masks(d, err);
		return studio_doc_update_masks(d, err);
	}
	for (size_t i = 0; i < e->n; i++)
		d->mesh->facet_material[e->facets[i]] = undo ? e->old_mat[i] : e->new_mat;
	return update_report(d, err);
}

enum umb_status studio_doc_apply(struct studio_doc *d, struct studio_edit *e, struct umb_err *err)
{
	enum umb_status st = run_edit(d, e, 0, err);
	if (st) {
		studio_edit_free(e);
		return st;
	}
	g_ptr_array_add(d->undo, e);
	g_ptr_array_set_size(d->redo, 0);
	d->dirty = 1;
	return UMB_OK;
}

enum umb_status studio_doc_undo(struct studio_doc *d, struct umb_err *err)
{
	if (!d->undo->len)
		return umb_err_set(err, UMB_ERR_INVALID, "nothing to undo");
	struct studio_edit *e = g_ptr_array_steal_index(d->undo, d->undo->len - 1);
	enum umb_status st = run_edit(d, e, 1, err);
	g_ptr_array_add(d->redo, e);
	d->dirty = 1;
	return st;
}

enum umb_status studio_doc_redo(struct studio_doc *d, struct umb_err *err)
{
	if (!d->redo->len)
		return umb_err_set(err, UMB_ERR_INVALID, "nothing to redo");
	struct studio_edit *e = g_ptr_array_steal_index(d->redo, d->redo->len - 1);
	enum umb_status st = run_edit(d, e, 0, err);
	g_ptr_array_add(d->undo, e);
	d->dirty = 1;
	return st;
}

void studio_doc_select_none(struct studio_doc *d)
{
	memset(d->selected, 0, d->mesh->n_facets);
	d->n_selected = 0;
}

void studio_doc_select(struct studio_doc *d, size_t k, int on)
{
	if (k >= d->mesh->n_facets || !!d->selected[k] == !!on)
		return;
	d->selected[k] = on ? 1 : 0;
	if (on)
		d->n_selected++;
	else
		d->n_selected--;
}

void studio_doc_select_suspects(struct studio_doc *d)
{
	studio_doc_select_none(d);
	for (size_t k = 0; k < d->mesh->n_facets; k++)
		if (d->suspect[k])
			studio_doc_select(d, k, 1);
}

void studio_doc_select_material(struct studio_doc *d, uint32_t mat)
{
	studio_doc_select_none(d);
	for (size_t k = 0; k < d->mesh->n_facets; k++)
		if (d->mesh->facet_material[k] == mat)
			studio_doc_select(d, k, 1);
}

size_t *studio_doc_selection(const struct studio_doc *d, size_t *n)
{
	size_t *list = g_new(size_t, d->n_selected ? d->n_selected : 1), c = 0;
	for (size_t k = 0; k < d->mesh->n_facets; k++)
		if (d->selected[k])
			list[c++] = k;
	*n = c;
	return list;
}

struct umb_surface *studio_doc_surfaces(const struct studio_doc *d)
{
	struct umb_surface *s = g_new(struct umb_surface, d->mesh->n_facets ? d->mesh->n_facets : 1);
	umb_materials_assign(d->mats, d->mesh, s, NULL);
	return s;
}

static const char *drag_model_str(enum umb_drag_model m)
{
	return m == UMB_DRAG_SCHAAF_CHAMBRE ? "schaaf-chambre" : m == UMB_DRAG_HPS ? "hps" : "sentman";
}

static enum umb_status save_materials(const struct studio_doc *d, const char *path,
				      struct umb_err *err)
{
	GString *s = g_string_new(NULL);
	g_string_append_printf(s, "# Surface properties written by Umbra Studio for %s\n"
			       "# (one group per material of the mesh, values resolved from %s).\n",
			       d->path, d->materials_path ? d->materials_path : "the built-in default");
	for (size_t i = 0; i < d->mesh->n_materials; i++) {
		long g = umb_materials_find(d->mats, d->mesh->material_names[i]);
		struct umb_surface def, p;
		umb_surface_default(&def);
		p = g >= 0 ? d->mats->props[g] : d->mats ? d->mats->fallback : def;
		char buf[9][G_ASCII_DTOSTR_BUF_SIZE];
		g_string_append_printf(s, "\n[%s]\nspecular = %s\ndiffuse = %s\naccommodation = %s\n"
				       "normal_accommodation = %s\ntangential_accommodation = %s\n"
				       "drag_specular = %s\ndrag_diffuse = %s\n"
				       "wall_temperature_K = %s\ndrag_model = %s\nemissivity = %s\n",
				       d->mesh->material_names[i],
				       studio_dtostr_short(buf[0], p.specular),
				       studio_dtostr_short(buf[1], p.diffuse),
				       studio_dtostr_short(buf[2], p.accommodation),
				       studio_dtostr_short(buf[3], p.normal_accommodation),
				       studio_dtostr_short(buf[4], p.tangential_accommodation),
				       studio_dtostr_short(buf[7], p.drag_specular),
				       studio_dtostr_short(buf[8], p.drag_diffuse),
				       studio_dtostr_short(buf[5], p.wall_temperature_K),
				       drag_model_str(p.drag_model),
				       studio_dtostr_short(buf[6], p.emissivity));
	}
	/* written whole or not at all (umb_atomic_write: temporary file, fsync, rename) */
	enum umb_status st = umb_atomic_write(path, s->str, s->len, err);
	g_string_free(s, TRUE);
	return st;
}

enum umb_status studio_doc_save(struct studio_doc *d, const char *mesh_out,
				const char *materials_out, struct umb_err *err)
{
	enum umb_status st = umb_mesh_export(d->mesh, mesh_out, NULL, err);
	uint8_t sha[32];
	struct umb_materials *mats = NULL;
	char *text = NULL;
	gsize len = 0;
	if (st)
		return st;
	if (materials_out && (st = save_materials(d, materials_out, err)))
		return st;
	/* what a table made next is checked against: the files just written */
	if ((st = umb_sha256_file(mesh_out, sha, err)) ||
	    (materials_out && ((st = umb_materials_load(materials_out, &mats, err)) ||
			       (st = read_text(materials_out, &text, &len, err))))) {
		umb_materials_free(mats);
		return st;
	}
	memcpy(d->mesh->sha256, sha, sizeof sha);
	g_free(d->path);
	d->path = g_strdup(mesh_out);
	d->mesh_factor = 1.0;
	if (materials_out) {
		umb_materials_free(d->mats);
		d->mats = mats;
		g_free(d->materials_path);
		d->materials_path = g_strdup(materials_out);
		g_free(d->mats_text);
		d->mats_text = text;
		d->mats_len = len;
	}
	d->dirty = 0;
	return UMB_OK;
}
