/* Umbra Studio's document model (gui/studio-doc.c) without GTK: the edit
 * stack (flip, material assignment, undo, redo) keeps the mesh, the masks of
 * the six-direction check and the orientation check consistent, and saving
 * writes a mesh and a materials file that the library reads back.  Built in
 * every configuration (also the sanitizer build, which has no GUI). */
#include <glib.h>
#include <glib/gstdio.h>
#include <locale.h>
#include <math.h>
#include <string.h>

#include "../gui/studio-doc.h"
#include "../gui/studio-num.h"
#include "testutil.h"
#include "umbra/material.h"

static struct studio_doc *open_doc(const char *rel)
{
	char *p = umb_test_src_path(rel);
	struct studio_doc *d = NULL;
	struct umb_err err = { 0 };
	if (studio_doc_open(p, NULL, NULL, &d, &err))
		g_error("open %s: %s", p, err.msg);
	g_free(p);
	return d;
}

/* Figure 4 case: facets 2 and 3 (the bus +x face) are wound inwards. */
static void test_flip_undo_redo(void)
{
	struct studio_doc *d = open_doc("meshes/generated/sat_flipped.obj");
	struct umb_err err = { 0 };
	g_assert_nonnull(d->materials_path); /* sat.materials.ini found by the stem rule */
	g_assert_cmpint(d->six[0].cls[2], ==, UMB_FACET_BACK);
	g_assert_cmpint(studio_doc_check(d, &err), ==, UMB_OK);
	g_assert_cmpuint(d->orient.n_suspects, ==, 2);
	g_assert_cmpuint(d->orient.suspects[0].facet, ==, 2);
	g_assert_cmpuint(d->orient.suspects[1].facet, ==, 3);
	size_t list[2] = { 2, 3 };
	g_assert_cmpint(studio_doc_apply(d, studio_edit_flip(list, 2), &err), ==, UMB_OK);
	g_assert_cmpuint(d->orient.n_suspects, ==, 0); /* re-checked */
	g_assert_cmpint(d->six[0].cls[2], ==, UMB_FACET_LIT);
	g_assert_cmpfloat(d->six[0].lit_fraction[2], ==, 1.0); /* nothing shadows the +x face */
	g_assert_cmpfloat(d->mesh->normals[6], ==, 1.0);
	g_assert_cmpuint(d->undo->len, ==, 1);
	g_assert_true(d->dirty);
	g_assert_cmpint(studio_doc_undo(d, &err), ==, UMB_OK);
	g_assert_cmpuint(d->orient.n_suspects, ==, 2);
	g_assert_cmpint(d->six[0].cls[2], ==, UMB_FACET_BACK);
	g_assert_cmpfloat(d->mesh->normals[6], ==, -1.0);
	g_assert_cmpuint(d->redo->len, ==, 1);
	g_assert_cmpint(studio_doc_redo(d, &err), ==, UMB_OK);
	g_assert_cmpint(d->six[0].cls[2], ==, UMB_FACET_LIT);
	g_assert_cmpint(studio_doc_redo(d, &err), ==, UMB_ERR_INVALID); /* nothing left */
	/* a new edit clears the redo stack */
	g_assert_cmpint(studio_doc_undo(d, &err), ==, UMB_OK);
	size_t one = 2;
	g_assert_cmpint(studio_doc_apply(d, studio_edit_flip(&one, 1), &err), ==, UMB_OK);
	g_assert_cmpuint(d->redo->len, ==, 0);
	g_assert_cmpuint(d->orient.n_suspects, ==, 1);
	/* an out-of-range facet is refused and changes nothing */
	size_t bad = 36;
	g_assert_cmpint(studio_doc_apply(d, studio_edit_flip(&bad, 1), &err), ==, UMB_ERR_RANGE);
	g_assert_nonnull(strstr(err.msg, "facet 36"));
	g_assert_cmpuint(d->undo->len, ==, 1);
	studio_doc_free(d);
}

static void test_material_save(void)
{
	struct studio_doc *d = open_doc("meshes/generated/sat.obj");
	struct umb_err err = { 0 };
	size_t old = d->mesh->n_materials;
	uint32_t m = studio_doc_material_index(d, "gold_foil");
	g_assert_cmpuint(m, ==, old);
	g_assert_cmpuint(studio_doc_material_index(d, "gold_foil"), ==, m); /* not added twice */
	studio_doc_select(d, 0, 1);
	studio_doc_select(d, 1, 1);
	size_t n;
	size_t *sel = studio_doc_selection(d, &n);
	g_assert_cmpuint(n, ==, 2);
	uint32_t before = d->mesh->facet_material[0];
	g_assert_cmpint(studio_doc_apply(d, studio_edit_material(d, sel, n, m), &err), ==, UMB_OK);
	g_free(sel);
	g_assert_cmpuint(d->mesh->facet_material[1], ==, m);
	g_assert_cmpuint(d->unmatched, ==, 2); /* sat.materials.ini has no gold_foil group */
	g_assert_cmpint(studio_doc_undo(d, &err), ==, UMB_OK);
	g_assert_cmpuint(d->mesh->facet_material[0], ==, before);
	g_assert_cmpuint(d->unmatched, ==, 0);
	g_assert_cmpint(studio_doc_redo(d, &err), ==, UMB_OK);
	g_assert_cmpuint(d->mesh->facet_material[0], ==, m);

	GError *ge = NULL;
	char *dir = g_dir_make_tmp("umbra-studio-doc-XXXXXX", &ge);
	g_assert_nonnull(dir);
	char *obj = g_build_filename(dir, "out.obj", NULL), *ini = g_build_filename(dir, "out.materials.ini", NULL);
	g_assert_cmpint(studio_doc_save(d, obj, ini, &err), ==, UMB_OK);
	g_assert_false(d->dirty);
	struct umb_mesh *back = NULL;
	g_assert_cmpint(umb_mesh_load(obj, NULL, &back, NULL, &err), ==, UMB_OK);
	g_assert_cmpstr(back->material_names[back->facet_material[0]], ==, "gold_foil");
	g_assert_cmpstr(back->material_names[back->facet_material[2]], ==, "bus_mli");
	/* the written materials file is valid for the library and matches every facet */
	struct umb_materials *mats = NULL;
	g_assert_cmpint(umb_materials_load(ini, &mats, &err), ==, UMB_OK);
	struct umb_surface *surf = g_new(struct umb_surface, back->n_facets);
	uint8_t *matched = g_new(uint8_t, back->n_facets);
	g_assert_cmpuint(umb_materials_assign(mats, back, surf, matched), ==, 0);
	/* bus_mli keeps the properties of sat.materials.ini */
	long g = umb_materials_find(d->mats, "bus_mli");
	g_assert_cmpint(g, >=, 0);
	g_assert_cmpfloat(surf[2].specular, ==, d->mats->props[g].specular);
	g_assert_cmpfloat(surf[2].diffuse, ==, d->mats->props[g].diffuse);
	g_free(surf);
	g_free(matched);
	umb_materials_free(mats);
	umb_mesh_free(back);
	g_unlink(obj);
	g_unlink(ini);
	char *mtl = g_build_filename(dir, "out.mtl", NULL);
	g_unlink(mtl);
	g_free(mtl);
	g_rmdir(dir);
	g_free(obj);
	g_free(ini);
	g_free(dir);
	studio_doc_free(d);
}

static void test_open_error(void)
{
	char *p = umb_test_src_path("meshes/generated/nan_vertex.obj");
	struct studio_doc *d = (struct studio_doc *)0x1;
	struct umb_err err = { 0 };
	g_assert_cmpint(studio_doc_open(p, NULL, NULL, &d, &err), !=, UMB_OK);
	g_assert_true(d == (struct studio_doc *)0x1); /* untouched */
	g_assert_nonnull(strstr(err.msg, "nan_vertex.obj"));
	g_free(p);
}

/* The shadows mode of the masks (the Studio's "shadows" action): exact masks
 * equal umb_illum_compute_exact's bit for bit, six directions and the free
 * one, and HST's lit projected area from +x is the exact polygon area
 * (48.349380341 m^2 from an independent slab decomposition,
 * test-shadow-exact.c; 1e-9 relative as there); back to sampled gives the
 * sampled masks again. */
static void test_shadows_mode(void)
{
	struct studio_doc *d = open_doc("meshes/nasa42/HST.obj");
	struct umb_err err = { 0 };
	struct umb_illum x;
	const double dir[3] = { 0.3, -0.5, 0.8 };
	const struct umb_mesh *m = d->mesh;
	double sampled_x = d->six_sum[0].lit_area_m2;
	g_assert_cmpint(d->shadows, ==, UMB_SHADOWS_SAMPLED);
	d->shadows = UMB_SHADOWS_EXACT;
	g_assert_cmpint(studio_doc_update_masks(d, &err), ==, UMB_OK);
	g_assert_cmpint(studio_doc_set_dir(d, dir, &err), ==, UMB_OK);
	g_assert_cmpint(umb_illum_init(&x, m->n_facets, &err), ==, UMB_OK);
	for (int k = 0; k < 7; k++) {
		const struct umb_illum *il = k < 6 ? &d->six[k] : &d->one;
		g_assert_cmpint(umb_illum_compute_exact(d->scene, k < 6 ? umb_six_dirs[k] : dir, &x, &err),
				==, UMB_OK);
		g_assert_true(memcmp(il->cls, x.cls, m->n_facets) == 0);
		g_assert_true(memcmp(il->lit_fraction, x.lit_fraction, m->n_facets * sizeof(double)) == 0);
		g_assert_true(memcmp(il->lit_centroid, x.lit_centroid, 3 * m->n_facets * sizeof(double)) == 0);
	}
	double proj = 0;
	for (size_t f = 0; f < m->n_facets; f++)
		if (d->six[0].cls[f] == UMB_FACET_LIT)
			proj += d->six[0].lit_fraction[f] * m->areas[f] * m->normals[3 * f];
	double rel = fabs(proj - 48.349380341) / 48.349380341;
	g_test_message("HST from +x, exact masks: lit projected area %.9f m^2 (%.2g rel of the slab "
		       "decomposition)", proj, rel);
	g_test_message("VALIDATION|studio|exact shadows mode: HST lit projected area from +x vs "
		       "independent slab decomposition|3|%.2g|1e-9|rel", rel);
	g_assert_cmpfloat(rel, <, 1e-9);
	d->shadows = UMB_SHADOWS_SAMPLED;
	g_assert_cmpint(studio_doc_update_masks(d, &err), ==, UMB_OK);
	g_assert_cmpfloat(d->six_sum[0].lit_area_m2, ==, sampled_x);
	umb_illum_finish(&x);
	studio_doc_free(d);
}

/* What the Generate-table dialog reads from a spin button (gui/studio-jobs.c):
 * the typed text, not GTK's old value (a value typed before a click on
 * Generate was dropped: a 30-degree, 0.05 m table came out at 5 degrees and
 * the default spacing); refused with the reason when it is no number, not
 * whole, or out of range (GTK clamps or reverts without a word); the shown
 * text of the current value keeps it at full precision. */
static void test_spin_text(void)
{
	double v = -1;
	char *why = NULL;
	g_assert_true(studio_spin_text_value("30", "5.0", 5, 0.5, 45, 0, &v, &why));
	g_assert_cmpfloat(v, ==, 30);
	g_assert_true(studio_spin_text_value(" 0.05 ", "0.0138", 0.013759087455286929, 0, 10, 0, &v, &why));
	g_assert_cmpfloat(v, ==, 0.05);
	g_assert_true(studio_spin_text_value("0.0138", "0.0138", 0.013759087455286929, 0, 10, 0, &v, &why));
	g_assert_cmpfloat(v, ==, 0.013759087455286929); /* unchanged: not the shown rounding */
	g_assert_false(studio_spin_text_value("abc", "5.0", 5, 0.5, 45, 0, &v, &why));
	g_assert_cmpstr(why, ==, "'abc' is not a number");
	g_free(why);
	g_assert_false(studio_spin_text_value("0.25", "5.0", 5, 0.5, 45, 0, &v, &why));
	g_assert_cmpstr(why, ==, "0.25 is outside 0.5 … 45");
	g_free(why);
	g_assert_false(studio_spin_text_value("2.5", "0", 0, 0, 8, 1, &v, &why));
	g_assert_cmpstr(why, ==, "2.5 is not a whole number");
	g_free(why);
	g_assert_false(studio_spin_text_value("", "0", 0, 0, 8, 1, &v, &why));
	g_free(why);
	g_assert_false(studio_spin_text_value("5 deg", "5.0", 5, 0.5, 45, 0, &v, &why));
	g_free(why);
	/* a decimal comma in a comma-decimal locale, as GTK shows the value there */
	char *old = g_strdup(setlocale(LC_NUMERIC, NULL));
	if (setlocale(LC_NUMERIC, "de_DE.UTF-8")) {
		g_assert_true(studio_spin_text_value("0,05", "0,0138", 0.013759087455286929, 0, 10, 0, &v, &why));
		g_assert_cmpfloat(v, ==, 0.05);
		g_assert_true(studio_spin_text_value("2.5", "5,0", 5, 0.5, 45, 0, &v, &why)); /* a point too */
		g_assert_cmpfloat(v, ==, 2.5);
	} else {
		g_test_message("de_DE.UTF-8 not generated: decimal-comma input not tried");
	}
	setlocale(LC_NUMERIC, old);
	g_free(old);
}

/* The reference point of the Generate-table dialog: X, Y, Z, or X; Y; Z so
 * that a decimal comma can be typed (0,1, 0, 0 was only refused). */
static void test_point_text(void)
{
	double p[3] = { 9, 9, 9 };
	g_assert_true(studio_parse_point("0.1, -0.2, 3", p));
	g_assert_cmpfloat(p[0], ==, 0.1);
	g_assert_cmpfloat(p[1], ==, -0.2);
	g_assert_cmpfloat(p[2], ==, 3);
	g_assert_true(studio_parse_point(" 0.5; 0 ; -1e-3 ", p));
	g_assert_cmpfloat(p[0], ==, 0.5);
	g_assert_cmpfloat(p[2], ==, -1e-3);
	g_assert_false(studio_parse_point("0,1, 0, 0", p)); /* four numbers: refused, not misread */
	g_assert_false(studio_parse_point("1; 2", p));
	g_assert_false(studio_parse_point("1; x; 2", p));
	g_assert_cmpfloat(p[0], ==, 0.5); /* untouched */
	char *old = g_strdup(setlocale(LC_NUMERIC, NULL));
	if (setlocale(LC_NUMERIC, "de_DE.UTF-8")) {
		g_assert_true(studio_parse_point("0,1; -0,25; 2", p));
		g_assert_cmpfloat(p[0], ==, 0.1);
		g_assert_cmpfloat(p[1], ==, -0.25);
		g_assert_cmpfloat(p[2], ==, 2);
	}
	setlocale(LC_NUMERIC, old);
	g_free(old);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/studio-doc/flip-undo-redo", test_flip_undo_redo);
	g_test_add_func("/studio-doc/material-save", test_material_save);
	g_test_add_func("/studio-doc/open-error", test_open_error);
	g_test_add_func("/studio-doc/shadows-mode", test_shadows_mode);
	g_test_add_func("/studio-doc/spin-text-as-typed", test_spin_text);
	g_test_add_func("/studio-doc/point-text-decimal-comma", test_point_text);
	return g_test_run();
}
