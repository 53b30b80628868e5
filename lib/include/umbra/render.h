/* Umbra: check images of a mesh (lib/render).
 *
 * The drawing module (GL 3.3 core, shaders and VAOs) assumes a current
 * context and resolves its GL entry points through a caller-supplied
 * loader, so the same code draws off-screen (OSMesa, this header) and in
 * the GUI (GtkGLArea + epoxy).  Images are deterministic: the same mesh and
 * options give the same PNG bytes.
 *
 * Colour code (HPS paper, Fig. 4): yellow lit, red shadowed, blue
 * back-facing; a partial lit fraction is shaded between red and yellow.
 */
#ifndef UMBRA_RENDER_H
#define UMBRA_RENDER_H

#include <stddef.h>
#include <stdint.h>

#include "umbra/illum.h"
#include "umbra/mesh.h"
#include "umbra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Six-direction check image: a 3x2 panel (+X -X +Y / -Y +Z -Z), each panel
 * viewed from its illumination direction il[k].dir, with axis labels and a
 * legend, written as PNG to path (atomically).  width/height of the whole
 * image in pixels (0: default). */
enum umb_status umb_render_six_png(const struct umb_mesh *mesh, const struct umb_illum il[6],
				   int width, int height, const char *path, struct umb_err *err);

/* Single-direction view of one mask, seen from il->dir. */
enum umb_status umb_render_dir_png(const struct umb_mesh *mesh, const struct umb_illum *il,
				   int width, int height, const char *path, struct umb_err *err);

/* Normals view: facets in false colour of n.view, seen from view_dir (body frame),
 * with normal arrows. */
enum umb_status umb_render_normals_png(const struct umb_mesh *mesh, const double view_dir[3],
				       int width, int height, const char *path, struct umb_err *err);

/* View rectangle {x, y, w, h} (image pixels, origin top-left, y down) of
 * panel k of an image: panels 6 (six-direction layout, k 0..5 in the order
 * +X -X +Y / -Y +Z -Z) or 1 (single direction or normals view).  width and
 * height as given to the functions above (0: default).  The camera target
 * (bounding-box centre) projects to the centre of the rectangle.  Returns 0,
 * or -1 for a bad panels/k. */
int umb_render_panel_rect(int width, int height, int panels, int k, int rect[4]);

#ifdef __cplusplus
}
#endif

#endif
