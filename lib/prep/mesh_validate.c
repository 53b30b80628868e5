/* Mesh validation: edge adjacency, closed/open, components, area, centroid,
 * enclosed volume (divergence theorem), per-material statistics. */
#include "umbra/validate.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "umbra/vecmath.h"

/* One directed use of an undirected edge. */
struct edge_use {
	uint32_t lo, hi;   /* vertex pair, lo < hi */
	uint32_t facet;
	uint8_t corner;    /* edge index 0..2 in the facet */
	uint8_t forward;   /* 1 if the facet runs lo -> hi */
};

static int cmp_use(const void *pa, const void *pb)
{
	const struct edge_use *a = pa, *b = pb;
	if (a->lo != b->lo)
		return a->lo < b->lo ? -1 : 1;
	if (a->hi != b->hi)
		return a->hi < b->hi ? -1 : 1;
	if (a->facet != b->facet)
		return a->facet < b->facet ? -1 : 1;
	return a->corner < b->corner ? -1 : a->corner > b->corner;
}

/* Union-find with path halving. */
static uint32_t uf_find(uint32_t *p, uint32_t x)
{
	while (p[x] != x) {
		p[x] = p[p[x]];
		x = p[x];
	}
	return x;
}

static void uf_union(uint32_t *p, uint32_t a, uint32_t b)
{
	a = uf_find(p, a);
	b = uf_find(p, b);
	if (a != b) {
		if (a < b)
			p[b] = a;
		else
			p[a] = b;
	}
}

void umb_mesh_edges_free(struct umb_mesh_edges *e)
{
	if (!e)
		return;
	free(e->neighbour);
	free(e->opposite);
	free(e->uses);
	free(e->component);
	free(e);
}

/* Number the roots of p[0..n) 0, 1, ... in order of first appearance. */
static size_t label_components(uint32_t *p, size_t n, uint32_t *label)
{
	size_t count = 0;
	for (size_t i = 0; i < n; i++)
		label[i] = UINT32_MAX;
	for (size_t i = 0; i < n; i++) {
		uint32_t r = uf_find(p, (uint32_t)i);
		if (label[r] == UINT32_MAX)
			label[r] = (uint32_t)count++;
		label[i] = label[r];
	}
	return count;
}

enum umb_status umb_mesh_edges_build(const struct umb_mesh *m, struct umb_mesh_edges **out,
				     struct umb_err *err)
{
	size_t nf = m->n_facets, nu = 3 * nf;
	struct edge_use *u = malloc((nu ? nu : 1) * sizeof *u);
	uint32_t *parent = malloc((nf ? nf : 1) * sizeof *parent);
	struct umb_mesh_edges *e = calloc(1, sizeof *e);

	if (!u || !parent || !e ||
	    !(e->neighbour = malloc((nu ? nu : 1) * sizeof *e->neighbour)) ||
	    !(e->opposite = calloc(nu ? nu : 1, 1)) ||
	    !(e->uses = malloc((nu ? nu : 1) * sizeof *e->uses)) ||
	    !(e->component = malloc((nf ? nf : 1) * sizeof *e->component))) {
		free(u);
		free(parent);
		umb_mesh_edges_free(e);
		return umb_err_set(err, UMB_ERR_NOMEM, "out of memory building the edge map of %zu facets",
				   nf);
	}
	e->n_facets = nf;
	for (size_t k = 0; k < nf; k++) {
		parent[k] = (uint32_t)k;
		for (int c = 0; c < 3; c++) {
			uint32_t a = m->indices[3 * k + c], b = m->indices[3 * k + (c + 1) % 3];
			struct edge_use *x = &u[3 * k + c];
			x->lo = a < b ? a : b;
			x->hi = a < b ? b : a;
			x->facet = (uint32_t)k;
			x->corner = (uint8_t)c;
			x->forward = a < b;
		}
	}
	qsort(u, nu, sizeof *u, cmp_use);
	for (size_t i = 0; i < nu;) {
		size_t j = i;
		while (j < nu && u[j].lo == u[i].lo && u[j].hi == u[i].hi)
			j++;
		size_t n = j - i;
		e->n_edges++;
		if (n == 1)
			e->n_boundary++;
		else if (n > 2)
			e->n_nonmanifold++;
		for (size_t a = i; a < j; a++) {
			size_t slot = 3 * (size_t)u[a].facet + u[a].corner;
			e->uses[slot] = (uint32_t)n;
			e->neighbour[slot] = -1;
			if (a > i)
				uf_union(parent, u[i].facet, u[a].facet);
		}
		if (n == 2) {
			size_t s0 = 3 * (size_t)u[i].facet + u[i].corner;
			size_t s1 = 3 * (size_t)u[i + 1].facet + u[i + 1].corner;
			int opp = u[i].forward != u[i + 1].forward;
			e->neighbour[s0] = u[i + 1].facet;
			e->neighbour[s1] = u[i].facet;
			e->opposite[s0] = e->opposite[s1] = (uint8_t)opp;
			if (!opp)
				e->n_inconsistent++;
		}
		i = j;
	}
	e->n_components = label_components(parent, nf, e->component);
	free(u);
	free(parent);
	*out = e;
	return UMB_OK;
}

void umb_validation_finish(struct umb_validation *v)
{
	free(v->materials);
	v->materials = NULL;
	v->n_materials = 0;
}

int umb_validation_has_problems(const struct umb_validation *v)
{
	return v->open_edges || v->nonmanifold_edges || v->inconsistent_edges || v->degenerate ||
	       v->duplicate || v->nonfinite_vertices || v->unmatched_facets;
}

/* Components through shared vertices (facets touching at a corner join). */
static size_t vertex_components(const struct umb_mesh *m, size_t *used_vertices)
{
	size_t nv = m->n_vertices, count = 0, used = 0;
	uint32_t *p = malloc((nv ? nv : 1) * sizeof *p);
	uint8_t *seen = calloc(nv ? nv : 1, 1);
	if (!p || !seen) {
		free(p);
		free(seen);
		return SIZE_MAX;
	}
	for (size_t i = 0; i < nv; i++)
		p[i] = (uint32_t)i;
	for (size_t k = 0; k < m->n_facets; k++) {
		const uint32_t *t = m->indices + 3 * k;
		uf_union(p, t[0], t[1]);
		uf_union(p, t[0], t[2]);
		seen[t[0]] = seen[t[1]] = seen[t[2]] = 1;
	}
	for (size_t i = 0; i < nv; i++) {
		if (!seen[i])
			continue;
		used++;
		if (uf_find(p, (uint32_t)i) == i)
			count++;
	}
	free(p);
	free(seen);
	*used_vertices = used;
	return count;
}

enum umb_status umb_mesh_validate(const struct umb_mesh *m,
				  const struct umb_mesh_load_stats *stats, const uint8_t *matched,
				  struct umb_validation *out, struct umb_err *err)
{
	struct umb_validation v;
	struct umb_mesh_edges *e = NULL;
	double area = 0.0, c[3] = { 0, 0, 0 }, o[3], vol = 0.0, cv[3] = { 0, 0, 0 };
	enum umb_status st;

	memset(&v, 0, sizeof v);
	v.first_degenerate = v.first_duplicate = SIZE_MAX;
	if ((st = umb_mesh_edges_build(m, &e, err)))
		return st;
	v.materials = calloc(m->n_materials ? m->n_materials : 1, sizeof *v.materials);
	if (!v.materials) {
		umb_mesh_edges_free(e);
		return umb_err_set(err, UMB_ERR_NOMEM, "out of memory validating a mesh");
	}
	v.facets = m->n_facets;
	v.components_by_vertex = vertex_components(m, &v.vertices);
	if (v.components_by_vertex == SIZE_MAX) {
		umb_mesh_edges_free(e);
		free(v.materials);
		return umb_err_set(err, UMB_ERR_NOMEM, "out of memory validating a mesh");
	}
	for (size_t i = 0; i < 3 * m->n_vertices; i++)
		if (!isfinite(m->vertices[i])) {
			v.nonfinite_vertices++;
			i += 2 - i % 3; /* count each vertex once */
		}
	umb_mesh_bbox(m, v.bbox_min_m, v.bbox_max_m);
	v.size_m = umb_mesh_size(m);
	/* volume about the box centre: smaller terms, less cancellation */
	for (int i = 0; i < 3; i++)
		o[i] = 0.5 * (v.bbox_min_m[i] + v.bbox_max_m[i]);
	for (size_t k = 0; k < m->n_facets; k++) {
		const uint32_t *t = m->indices + 3 * k;
		double a[3], b[3], d[3], bxd[3], dv;
		umb_v3_sub(a, m->vertices + 3 * t[0], o);
		umb_v3_sub(b, m->vertices + 3 * t[1], o);
		umb_v3_sub(d, m->vertices + 3 * t[2], o);
		area += m->areas[k];
		for (int i = 0; i < 3; i++)
			c[i] += m->areas[k] * m->centroids[3 * k + i];
		/* signed volume of the tetrahedron (o, a, b, d): a . (b x d) / 6
		 * (divergence theorem over the closed surface); its centroid is
		 * (a + b + d) / 4 from o */
		umb_v3_cross(bxd, b, d);
		dv = umb_v3_dot(a, bxd) / 6.0;
		vol += dv;
		for (int i = 0; i < 3; i++)
			cv[i] += dv * (a[i] + b[i] + d[i]) / 4.0;
		if (m->facet_material[k] < m->n_materials) {
			struct umb_material_stat *s = &v.materials[m->facet_material[k]];
			s->facets++;
			s->area_m2 += m->areas[k];
		}
	}
	v.area_m2 = area;
	for (int i = 0; i < 3; i++)
		v.centroid_m[i] = area > 0 ? c[i] / area : NAN;
	v.open_edges = e->n_boundary;
	v.nonmanifold_edges = e->n_nonmanifold;
	v.inconsistent_edges = e->n_inconsistent;
	v.closed = e->n_boundary == 0 && e->n_nonmanifold == 0;
	v.components = e->n_components;
	v.has_volume = v.closed && e->n_inconsistent == 0;
	v.volume_m3 = v.has_volume ? vol : NAN;
	for (int i = 0; i < 3; i++)
		v.center_of_volume_m[i] = v.has_volume && vol != 0.0 ? o[i] + cv[i] / vol : NAN;
	if (stats) {
		v.degenerate = stats->degenerate_dropped;
		v.duplicate = stats->duplicate_dropped;
		v.first_degenerate = stats->first_degenerate;
		v.first_duplicate = stats->first_duplicate;
	}
	v.n_materials = m->n_materials;
	for (size_t i = 0; i < m->n_materials; i++)
		v.materials[i].name = m->material_names[i];
	if (matched) {
		v.materials_checked = 1;
		for (size_t k = 0; k < m->n_facets; k++) {
			if (!matched[k])
				v.unmatched_facets++;
			else if (m->facet_material[k] < m->n_materials)
				v.materials[m->facet_material[k]].matched = 1;
		}
	}
	umb_mesh_edges_free(e);
	*out = v;
	return UMB_OK;
}
