/* Umbra: the GL drawing module shared by the off-screen renderer and the GUI.
 *
 * The module draws a mesh with OpenGL 3.3 core (shaders, VAOs) into whatever
 * framebuffer is bound in the CURRENT context.  It never creates a context,
 * never binds framebuffer 0 and never links libGL: every GL entry point is
 * resolved through the loader given to umb_gl_new(), so the same code runs
 * under OSMesa (OSMesaGetProcAddress, lib/render/osmesa.c) and in a
 * GtkGLArea (eglGetProcAddress, or a wrapper around epoxy).
 *
 * Typical use (context current):
 *
 *   struct umb_gl *gl;
 *   umb_gl_new(get_proc, &gl, &err);
 *   umb_gl_set_mesh(gl, mesh, &err);
 *   umb_gl_set_illum(gl, &il);                 // or umb_gl_set_facet_colors()
 *   struct umb_gl_camera cam;
 *   umb_gl_camera_fit(&cam, mesh, il.dir, NULL);
 *   struct umb_gl_style st;
 *   umb_gl_style_default(&st);
 *   umb_gl_clear(gl, st.background);
 *   umb_gl_draw(gl, &cam, &st, 0, 0, w, h, &err);
 *   umb_gl_read_rgba(gl, 0, 0, w, h, pixels, &err);
 *   umb_gl_free(gl);                           // context still current
 *
 * GL objects belong to the context that was current in umb_gl_new(); the
 * GUI creates the module in the GtkGLArea "realize" handler and frees it in
 * "unrealize".  Viewports are in framebuffer pixels with the GL origin
 * (bottom-left); umb_gl_read_rgba() returns rows top-down.
 *
 * Colours in UMB_GL_MODE_COLORS are drawn flat and unlit, so a pixel inside a
 * facet has exactly the facet's colour (tests rely on it).
 */
#ifndef UMBRA_GLDRAW_H
#define UMBRA_GLDRAW_H

#include <stddef.h>
#include <stdint.h>

#include "umbra/illum.h"
#include "umbra/mesh.h"
#include "umbra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

struct umb_gl;

/* GL entry point loader: returns the address of the named GL function for
 * the current context, or NULL. */
typedef void *(*umb_gl_get_proc_fn)(const char *name);

/* Colour code of the illumination classes (HPS paper, Fig. 4), sRGB bytes. */
#define UMB_GL_RGB_LIT      255, 212, 0    /* yellow */
#define UMB_GL_RGB_SHADOWED 214, 39, 40    /* red */
#define UMB_GL_RGB_BACK     31, 94, 196    /* blue: back-facing or not exposed */
#define UMB_GL_RGB_HIGHLIGHT 230, 0, 230   /* magenta: highlighted facets */

enum umb_gl_mode {
	UMB_GL_MODE_COLORS = 0, /* per-facet colours as set, flat and unlit (exact) */
	UMB_GL_MODE_SHADED,     /* per-facet colours times a headlight factor 0.35 + 0.65 |n.v| */
	UMB_GL_MODE_NDOTV,      /* false colour of n.v (umb_gl_ndotv_color) */
	UMB_GL_MODE_FACET_ID,   /* facet index + 1 as 24-bit RGB (R low byte), 0 = nothing: picking */
};

/* An orthographic (or perspective) view of the body frame. */
struct umb_gl_camera {
	double eye_dir[3];   /* unit vector from target towards the eye (body frame) */
	double up[3];        /* unit vector, perpendicular to eye_dir: screen up (body frame) */
	double target[3];    /* point at the centre of the view (m, body frame) */
	double radius_m;     /* radius of the sphere that must fit in the view (m) */
	double zoom;         /* magnification (1: the sphere touches the shorter side) */
	int perspective;     /* 0 orthographic, 1 perspective */
	double fov_rad;      /* perspective: full vertical field of view (rad) */
};

/* Line/overlay options of one draw call. */
struct umb_gl_style {
	enum umb_gl_mode mode;
	int edges;               /* 0 none; 1 feature edges (creases > 25 deg, open and
				  * non-manifold edges) plus silhouettes (orthographic views);
				  * 2 every triangle edge */
	uint8_t edge_rgb[3];
	int normals;             /* facet normals as arrows: 0 none, 1 one per cube of side
				  * 0.1 R (the largest facet in it), 2 every facet */
	uint8_t normal_rgb[3];
	double normal_length_m;  /* arrow length (m); <= 0: 8% of the bounding-sphere radius */
	int triad;               /* non-zero: body axes triad in the lower-left corner */
	int triad_px;            /* triad viewport size (pixels); <= 0: 1/5 of the shorter side */
	double line_width_px;    /* line width where the context allows wide lines (1 otherwise) */
	uint8_t background[4];   /* RGBA used by umb_gl_clear() callers */
};

/* Fill a style with the defaults: colours mode, feature edges in dark grey,
 * no normals, triad on, white background, lines 1 px. */
void umb_gl_style_default(struct umb_gl_style *style);

/* Fit a camera to the bounding sphere of mesh (centre: bbox centre, radius:
 * farthest vertex), looking from eye_dir (body frame, need not be unit, not
 * zero).  up: screen-up hint (body frame) or NULL for +Z (or +Y when eye_dir
 * is within ~8 deg of the Z axis); it is made perpendicular to eye_dir. */
void umb_gl_camera_fit(struct umb_gl_camera *cam, const struct umb_mesh *mesh,
		       const double eye_dir[3], const double up[3]);

/* Column-major 4x4 matrix mapping body coordinates (m) to clip space for a
 * viewport of the given aspect ratio (width / height). */
void umb_gl_camera_matrix(const struct umb_gl_camera *cam, double aspect, double mvp[16]);

/* Project a body-frame point (m) into a w x h viewport: px[0] from the left,
 * px[1] from the TOP (image rows), in pixels.  Returns 0 if the point is
 * behind the eye (perspective) and px is then untouched. */
int umb_gl_project(const struct umb_gl_camera *cam, int w, int h, const double p_b[3],
		   double px[2]);

/* Colour of a facet in the illumination code: back -> blue, shadowed -> red,
 * lit -> red..yellow by lit_fraction (1: exactly yellow). */
void umb_gl_illum_color(enum umb_facet_class cls, double lit_fraction, uint8_t rgb[3]);

/* False colour of n.v in [-1, 1]: -1 red, 0 light grey, +1 blue. */
void umb_gl_ndotv_color(double ndotv, uint8_t rgb[3]);

/* Create the module in the current context: resolve the GL functions,
 * compile the shaders.  Returns UMB_ERR_BACKEND (naming the missing function
 * or the shader log) if the context is not GL 3.3 core capable. */
enum umb_status umb_gl_new(umb_gl_get_proc_fn get_proc, struct umb_gl **out,
			   struct umb_err *err);

/* Delete the GL objects (the same context must be current) and free; accepts NULL. */
void umb_gl_free(struct umb_gl *gl);

/* GL_RENDERER and GL_VERSION of the context (for logs). */
const char *umb_gl_renderer(const struct umb_gl *gl);
const char *umb_gl_version(const struct umb_gl *gl);

/* Upload a mesh (positions, facet normals, edges, normal arrows).  Facet
 * colours start light grey, highlights cleared.  The mesh is not kept. */
enum umb_status umb_gl_set_mesh(struct umb_gl *gl, const struct umb_mesh *mesh,
				struct umb_err *err);

/* Set the colour of every facet: rgb[3 n_facets] bytes. */
enum umb_status umb_gl_set_facet_colors(struct umb_gl *gl, const uint8_t *rgb,
					struct umb_err *err);

/* Colour every facet by its class and lit fraction (umb_gl_illum_color).
 * Returns UMB_ERR_INVALID if il has a different facet count. */
enum umb_status umb_gl_set_illum(struct umb_gl *gl, const struct umb_illum *il,
				 struct umb_err *err);

/* Highlight facets: flags[n_facets] non-zero to draw in rgb (NULL: default
 * magenta); flags NULL clears every highlight. */
enum umb_status umb_gl_set_highlight(struct umb_gl *gl, const uint8_t *flags,
				     const uint8_t rgb[3], struct umb_err *err);

/* Clear colour and depth of the bound framebuffer (whole surface) to rgba. */
void umb_gl_clear(struct umb_gl *gl, const uint8_t rgba[4]);

/* Draw the mesh into viewport (x, y, w, h) of the bound framebuffer (pixels,
 * GL origin bottom-left), clearing only that viewport's depth.  Returns
 * UMB_ERR_INVALID without a mesh or for an empty viewport, UMB_ERR_BACKEND
 * on a GL error. */
enum umb_status umb_gl_draw(struct umb_gl *gl, const struct umb_gl_camera *cam,
			    const struct umb_gl_style *style, int x, int y, int w, int h,
			    struct umb_err *err);

/* Read back a rectangle of the bound read framebuffer as RGBA bytes,
 * rows top-down: rgba[4 w h]. */
enum umb_status umb_gl_read_rgba(struct umb_gl *gl, int x, int y, int w, int h,
				 uint8_t *rgba, struct umb_err *err);

/* Facet under pixel (px, py) of viewport (x, y, w, h): px from the left,
 * py from the TOP of the viewport.  Draws an id pass into the bound
 * framebuffer (the caller redraws afterwards).  Returns the facet index or
 * -1 for background. */
long umb_gl_pick(struct umb_gl *gl, const struct umb_gl_camera *cam, int x, int y, int w,
		 int h, int px, int py);

/* Where umb_gl_draw() puts the axes triad of viewport (x, y, w, h): its
 * viewport vp {x, y, w, h} (GL origin) and the camera it uses (unit axes at
 * the origin), so a caller can label the axis tips with umb_gl_project(). */
void umb_gl_triad_layout(const struct umb_gl_camera *cam, const struct umb_gl_style *style,
			 int x, int y, int w, int h, int vp[4], struct umb_gl_camera *tcam);

/* Cell k (row-major from the top-left) of a cols x rows grid over a
 * width x height surface, as a GL viewport {x, y, w, h} (bottom-left origin). */
void umb_gl_grid_cell(int width, int height, int cols, int rows, int k, int vp[4]);

#ifdef __cplusplus
}
#endif

#endif
