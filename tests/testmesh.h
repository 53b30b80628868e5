/* Test helpers: build small meshes (boxes, plates, subdivided quads) in code.
 * Every face is wound counter-clockwise seen from the side its normal points to. */
#ifndef UMBRA_TESTMESH_H
#define UMBRA_TESTMESH_H

#include <glib.h>
#include <math.h>
#include <stdint.h>

#include "umbra/mesh.h"

struct tm_build {
	GArray *v;   /* double */
	GArray *ix;  /* uint32_t */
	GArray *mat; /* uint32_t, per facet */
};

static inline void tm_init(struct tm_build *b)
{
	b->v = g_array_new(FALSE, FALSE, sizeof(double));
	b->ix = g_array_new(FALSE, FALSE, sizeof(uint32_t));
	b->mat = g_array_new(FALSE, FALSE, sizeof(uint32_t));
}

static inline void tm_clear(struct tm_build *b)
{
	g_array_free(b->v, TRUE);
	g_array_free(b->ix, TRUE);
	g_array_free(b->mat, TRUE);
}

static inline uint32_t tm_vertex(struct tm_build *b, const double p[3])
{
	uint32_t i = b->v->len / 3;
	g_array_append_vals(b->v, p, 3);
	return i;
}

static inline void tm_tri(struct tm_build *b, uint32_t i0, uint32_t i1, uint32_t i2, uint32_t mat)
{
	uint32_t t[3] = { i0, i1, i2 };
	g_array_append_vals(b->ix, t, 3);
	g_array_append_val(b->mat, mat);
}

/* Quad p0 p1 p2 p3 (counter-clockwise seen from the normal side) cut into
 * n x n sub-quads of two triangles each, sharing vertices. */
static inline void tm_quad_grid(struct tm_build *b, const double p0[3], const double p1[3],
				const double p2[3], const double p3[3], unsigned n, uint32_t mat)
{
	uint32_t base = b->v->len / 3;
	for (unsigned j = 0; j <= n; j++)
		for (unsigned i = 0; i <= n; i++) {
			double s = (double)i / n, t = (double)j / n, p[3];
			for (int c = 0; c < 3; c++)
				p[c] = (1 - s) * (1 - t) * p0[c] + s * (1 - t) * p1[c] + s * t * p2[c] +
				       (1 - s) * t * p3[c];
			tm_vertex(b, p);
		}
	for (unsigned j = 0; j < n; j++)
		for (unsigned i = 0; i < n; i++) {
			uint32_t a = base + j * (n + 1) + i, c = a + n + 2;
			tm_tri(b, a, a + 1, c, mat);
			tm_tri(b, a, c, c - 1, mat);
		}
}

static inline void tm_quad(struct tm_build *b, const double p0[3], const double p1[3],
			   const double p2[3], const double p3[3], uint32_t mat)
{
	tm_quad_grid(b, p0, p1, p2, p3, 1, mat);
}

/* Axis-aligned closed box lo..hi, outward normals, 12 triangles sharing its
 * 8 corners (a closed manifold shell).  Faces in the order +X -X +Y -Y +Z -Z,
 * two triangles each. */
static inline void tm_box(struct tm_build *b, const double lo[3], const double hi[3], uint32_t mat)
{
	uint32_t base = b->v->len / 3;
	for (int k = 0; k < 8; k++) {
		double p[3] = { k & 1 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1], k & 4 ? hi[2] : lo[2] };
		tm_vertex(b, p);
	}
	for (int a = 0; a < 3; a++)
		for (int side = 1; side >= 0; side--) {
			int bb = (a + 1) % 3, cc = (a + 2) % 3;
			/* corners (u, v) in the (bb, cc) plane, counter-clockwise about +a */
			static const int uv[4][2] = { { 0, 0 }, { 1, 0 }, { 1, 1 }, { 0, 1 } };
			uint32_t q[4];
			for (int i = 0; i < 4; i++)
				q[i] = base + (uint32_t)((side << a) | (uv[i][0] << bb) | (uv[i][1] << cc));
			if (side) {
				tm_tri(b, q[0], q[1], q[2], mat);
				tm_tri(b, q[0], q[2], q[3], mat);
			} else {
				tm_tri(b, q[0], q[2], q[1], mat);
				tm_tri(b, q[0], q[3], q[2], mat);
			}
		}
}

/* Square plate of side `side` centred at (cx, cy, z), rotated by rot_rad
 * about z, normal +z (up != 0) or -z, cut into n x n quads. */
static inline void tm_plate_z(struct tm_build *b, double cx, double cy, double z, double side,
			      double rot_rad, int up, unsigned n, uint32_t mat)
{
	double p[4][3];
	static const double sq[4][2] = { { -1, -1 }, { 1, -1 }, { 1, 1 }, { -1, 1 } };
	double c = cos(rot_rad), s = sin(rot_rad);
	for (int i = 0; i < 4; i++) {
		double x = 0.5 * side * sq[i][0], y = 0.5 * side * sq[i][1];
		p[i][0] = cx + c * x - s * y;
		p[i][1] = cy + s * x + c * y;
		p[i][2] = z;
	}
	if (up)
		tm_quad_grid(b, p[0], p[1], p[2], p[3], n, mat);
	else
		tm_quad_grid(b, p[0], p[3], p[2], p[1], n, mat);
}

/* The mesh of the builder (names: material names or NULL). */
static inline struct umb_mesh *tm_mesh(const struct tm_build *b, const char *const *names,
				       size_t n_names)
{
	struct umb_mesh *m = NULL;
	struct umb_err err = { 0 };
	if (umb_mesh_new_from_arrays((const double *)(void *)b->v->data, b->v->len / 3,
				     (const uint32_t *)(void *)b->ix->data, b->ix->len / 3,
				     names ? (const uint32_t *)(void *)b->mat->data : NULL, names,
				     n_names, &m, &err) != UMB_OK)
		g_error("test mesh: %s", err.msg);
	return m;
}

#endif
