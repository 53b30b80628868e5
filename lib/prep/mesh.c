/* Triangle mesh: construction from arrays, copy, derived geometry, edits.
 * Import through assimp is in mesh_load.c. */
#include "umbra/mesh.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "umbra/vecmath.h"

double umb_mesh_unit_factor(enum umb_mesh_unit unit)
{
	switch (unit) {
	case UMB_UNIT_M: return 1.0;
	case UMB_UNIT_MM: return 1e-3;
	case UMB_UNIT_CM: return 1e-2;
	case UMB_UNIT_IN: return 0.0254;
	}
	return 1.0;
}

enum umb_status umb_mesh_unit_parse(const char *text, enum umb_mesh_unit *unit)
{
	static const struct { const char *name; enum umb_mesh_unit unit; } names[] = {
		{ "m", UMB_UNIT_M }, { "mm", UMB_UNIT_MM }, { "cm", UMB_UNIT_CM }, { "in", UMB_UNIT_IN },
	};
	for (size_t i = 0; text && i < sizeof names / sizeof names[0]; i++)
		if (!strcmp(text, names[i].name)) {
			*unit = names[i].unit;
			return UMB_OK;
		}
	return UMB_ERR_INVALID;
}

void umb_mesh_free(struct umb_mesh *m)
{
	if (!m)
		return;
	for (size_t i = 0; i < m->n_materials; i++)
		free(m->material_names[i]);
	for (size_t i = 0; i < m->n_groups; i++)
		free(m->group_names[i]);
	free(m->material_names);
	free(m->group_names);
	free(m->vertices);
	free(m->indices);
	free(m->orig_index);
	free(m->facet_material);
	free(m->facet_group);
	free(m->normals);
	free(m->areas);
	free(m->centroids);
	free(m->source_path);
	free(m);
}

static char *dup_str(const char *s)
{
	size_t n = strlen(s) + 1;
	char *d = malloc(n);
	if (d)
		memcpy(d, s, n);
	return d;
}

static void *dup_mem(const void *p, size_t n)
{
	void *d = malloc(n ? n : 1);
	if (d && n)
		memcpy(d, p, n);
	return d;
}

/* Allocate the per-vertex and per-facet arrays of m (names not included). */
static int alloc_arrays(struct umb_mesh *m, size_t nv, size_t nf)
{
	m->n_vertices = nv;
	m->n_facets = nf;
	m->vertices = malloc(3 * (nv ? nv : 1) * sizeof(double));
	m->indices = malloc(3 * (nf ? nf : 1) * sizeof(uint32_t));
	m->orig_index = malloc((nf ? nf : 1) * sizeof(uint32_t));
	m->facet_material = malloc((nf ? nf : 1) * sizeof(uint32_t));
	m->facet_group = malloc((nf ? nf : 1) * sizeof(uint32_t));
	m->normals = malloc(3 * (nf ? nf : 1) * sizeof(double));
	m->areas = malloc((nf ? nf : 1) * sizeof(double));
	m->centroids = malloc(3 * (nf ? nf : 1) * sizeof(double));
	return m->vertices && m->indices && m->orig_index && m->facet_material && m->facet_group &&
	       m->normals && m->areas && m->centroids;
}

static int set_names(char ***dst, size_t *n_dst, const char *const *names, size_t n)
{
	*dst = calloc(n ? n : 1, sizeof(char *));
	if (!*dst)
		return 0;
	*n_dst = n;
	for (size_t i = 0; i < n; i++)
		if (!((*dst)[i] = dup_str(names[i])))
			return 0;
	return 1;
}

enum umb_status umb_mesh_new_from_arrays(const double *vertices, size_t nv,
					 const uint32_t *indices, size_t nf,
					 const uint32_t *facet_material,
					 const char *const *material_names, size_t n_materials,
					 struct umb_mesh **out, struct umb_err *err)
{
	static const char *const default_name[] = { "default" };
	struct umb_mesh *m;

	if (nf == 0 || nv == 0)
		return umb_err_set(err, UMB_ERR_INVALID, "mesh is empty (%zu vertices, %zu facets)", nv, nf);
	if (nf > UINT32_MAX || nv > UINT32_MAX)
		return umb_err_set(err, UMB_ERR_RANGE, "mesh too large");
	for (size_t i = 0; i < 3 * nv; i++)
		if (!isfinite(vertices[i]))
			return umb_err_set(err, UMB_ERR_INVALID, "vertex %zu has a non-finite coordinate",
					   i / 3);
	for (size_t i = 0; i < 3 * nf; i++)
		if (indices[i] >= nv)
			return umb_err_set(err, UMB_ERR_INVALID,
					   "facet %zu: vertex index %u out of range (%zu vertices)", i / 3,
					   indices[i], nv);
	if (!material_names) {
		material_names = default_name;
		n_materials = 1;
	}
	if (facet_material)
		for (size_t k = 0; k < nf; k++)
			if (facet_material[k] >= n_materials)
				return umb_err_set(err, UMB_ERR_INVALID,
						   "facet %zu: material index %u out of range", k,
						   facet_material[k]);

	m = calloc(1, sizeof *m);
	if (!m || !alloc_arrays(m, nv, nf) ||
	    !set_names(&m->material_names, &m->n_materials, material_names, n_materials) ||
	    !set_names(&m->group_names, &m->n_groups, default_name, 1)) {
		umb_mesh_free(m);
		return umb_err_set(err, UMB_ERR_NOMEM, "out of memory building a mesh of %zu facets", nf);
	}
	memcpy(m->vertices, vertices, 3 * nv * sizeof(double));
	memcpy(m->indices, indices, 3 * nf * sizeof(uint32_t));
	for (size_t k = 0; k < nf; k++) {
		m->orig_index[k] = (uint32_t)k;
		m->facet_material[k] = facet_material ? facet_material[k] : 0;
		m->facet_group[k] = 0;
	}
	umb_mesh_update_geometry(m);
	*out = m;
	return UMB_OK;
}

enum umb_status umb_mesh_clone(const struct umb_mesh *s, struct umb_mesh **out, struct umb_err *err)
{
	struct umb_mesh *m = calloc(1, sizeof *m);
	size_t nv = s->n_vertices, nf = s->n_facets;

	if (!m)
		goto nomem;
	m->n_vertices = nv;
	m->n_facets = nf;
	m->vertices = dup_mem(s->vertices, 3 * nv * sizeof(double));
	m->indices = dup_mem(s->indices, 3 * nf * sizeof(uint32_t));
	m->orig_index = dup_mem(s->orig_index, nf * sizeof(uint32_t));
	m->facet_material = dup_mem(s->facet_material, nf * sizeof(uint32_t));
	m->facet_group = dup_mem(s->facet_group, nf * sizeof(uint32_t));
	m->normals = dup_mem(s->normals, 3 * nf * sizeof(double));
	m->areas = dup_mem(s->areas, nf * sizeof(double));
	m->centroids = dup_mem(s->centroids, 3 * nf * sizeof(double));
	if (!m->vertices || !m->indices || !m->orig_index || !m->facet_material || !m->facet_group ||
	    !m->normals || !m->areas || !m->centroids ||
	    !set_names(&m->material_names, &m->n_materials, (const char *const *)s->material_names,
		       s->n_materials) ||
	    !set_names(&m->group_names, &m->n_groups, (const char *const *)s->group_names, s->n_groups))
		goto nomem;
	if (s->source_path && !(m->source_path = dup_str(s->source_path)))
		goto nomem;
	memcpy(m->sha256, s->sha256, sizeof m->sha256);
	*out = m;
	return UMB_OK;
nomem:
	umb_mesh_free(m);
	return umb_err_set(err, UMB_ERR_NOMEM, "out of memory copying a mesh of %zu facets", nf);
}

/* Normal, area and centroid of facet k. */
static void facet_geometry(struct umb_mesh *m, size_t k)
{
	const uint32_t *t = m->indices + 3 * k;
	const double *a = m->vertices + 3 * t[0], *b = m->vertices + 3 * t[1], *c = m->vertices + 3 * t[2];
	double ab[3], ac[3], n[3];
	double len;

	umb_v3_sub(ab, b, a);
	umb_v3_sub(ac, c, a);
	umb_v3_cross(n, ab, ac);
	len = umb_v3_norm(n);
	m->areas[k] = 0.5 * len;
	if (len > 0.0)
		umb_v3_scale(m->normals + 3 * k, n, 1.0 / len);
	else
		umb_v3_set(m->normals + 3 * k, 0.0, 0.0, 0.0);
	for (int i = 0; i < 3; i++)
		m->centroids[3 * k + i] = (a[i] + b[i] + c[i]) / 3.0;
}

void umb_mesh_update_geometry(struct umb_mesh *m)
{
	for (size_t k = 0; k < m->n_facets; k++)
		facet_geometry(m, k);
}

void umb_mesh_flip_facet(struct umb_mesh *m, size_t k)
{
	uint32_t *t = m->indices + 3 * k;
	uint32_t tmp = t[1];
	t[1] = t[2];
	t[2] = tmp;
	facet_geometry(m, k);
}

size_t umb_mesh_find_orig(const struct umb_mesh *m, uint32_t orig)
{
	/* orig_index is increasing (file order, gaps where facets were dropped) */
	size_t lo = 0, hi = m->n_facets;
	while (lo < hi) {
		size_t mid = lo + (hi - lo) / 2;
		if (m->orig_index[mid] < orig)
			lo = mid + 1;
		else
			hi = mid;
	}
	if (lo < m->n_facets && m->orig_index[lo] == orig)
		return lo;
	for (size_t k = 0; k < m->n_facets; k++) /* not sorted: fall back to a scan */
		if (m->orig_index[k] == orig)
			return k;
	return SIZE_MAX;
}

void umb_mesh_bbox(const struct umb_mesh *m, double lo[3], double hi[3])
{
	for (int i = 0; i < 3; i++) {
		lo[i] = INFINITY;
		hi[i] = -INFINITY;
	}
	for (size_t v = 0; v < m->n_vertices; v++)
		for (int i = 0; i < 3; i++) {
			double x = m->vertices[3 * v + i];
			if (x < lo[i])
				lo[i] = x;
			if (x > hi[i])
				hi[i] = x;
		}
}

double umb_mesh_size(const struct umb_mesh *m)
{
	double lo[3], hi[3], d[3];
	if (m->n_vertices == 0)
		return 0.0;
	umb_mesh_bbox(m, lo, hi);
	umb_v3_sub(d, hi, lo);
	return umb_v3_norm(d);
}
