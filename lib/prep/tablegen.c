/* Surface force/torque/area tables: element laws summed over the lit facets
 * of every grid direction, in parallel over directions (docs/physics.md). */
#include "umbra/tablegen.h"

#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "umbra/checked.h"
#include "umbra/cnum.h"
#include "umbra/drag.h"
#include "umbra/srp.h"
#include "umbra/vecmath.h"
#include "tablegen_internal.h"

static const struct umb_table_channel force_channels[] = {
	{ UMB_TABLE_CH_FX, "m^2" }, { UMB_TABLE_CH_FY, "m^2" }, { UMB_TABLE_CH_FZ, "m^2" },
	{ UMB_TABLE_CH_TX, "m^3" }, { UMB_TABLE_CH_TY, "m^3" }, { UMB_TABLE_CH_TZ, "m^3" },
	{ UMB_TABLE_CH_AREA_LIT, "m^2" },
};
static const struct umb_table_channel area_channels[] = {
	{ UMB_TABLE_CH_AREA_TOTAL, "m^2" }, { UMB_TABLE_CH_AREA_LIT, "m^2" },
};

void umb_tablegen_options_default(struct umb_tablegen_options *o)
{
	memset(o, 0, sizeof *o);
	o->kind = UMB_TABLEGEN_SRP;
	o->speed_ratio = 7.5;
	o->temp_ratio = 0.3;
}

enum umb_status umb_tablegen_kind_parse(const char *text, enum umb_tablegen_kind *kind)
{
	static const char *const names[] = { "srp", "drag", "area" };
	for (int i = 0; text && i < 3; i++)
		if (!strcmp(text, names[i])) {
			*kind = (enum umb_tablegen_kind)i;
			return UMB_OK;
		}
	return UMB_ERR_INVALID;
}

const char *umb_tablegen_kind_str(enum umb_tablegen_kind kind)
{
	switch (kind) {
	case UMB_TABLEGEN_SRP: return UMB_TABLE_KIND_SRP;
	case UMB_TABLEGEN_DRAG: return UMB_TABLE_KIND_DRAG;
	case UMB_TABLEGEN_AREA: return UMB_TABLE_KIND_AREA;
	}
	return "?";
}

void umb_tablegen_channels(enum umb_tablegen_kind kind, const struct umb_table_channel **out,
			   size_t *n)
{
	if (kind == UMB_TABLEGEN_AREA) {
		*out = area_channels;
		*n = sizeof area_channels / sizeof area_channels[0];
	} else {
		*out = force_channels;
		*n = sizeof force_channels / sizeof force_channels[0];
	}
}

/* ---- reference point ------------------------------------------------------ */

static int cmp_u64(const void *a, const void *b)
{
	uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
	return x < y ? -1 : x > y;
}

/* Closed: every undirected edge appears exactly twice, once in each direction.
 * Key: (min << 33) | (max << 1) | (a > b). */
static int mesh_is_closed(const struct umb_mesh *m)
{
	size_t ne = 3 * m->n_facets;
	uint64_t *e = malloc(ne * sizeof *e);
	int closed = 1;
	if (!e || m->n_vertices >= (1ull << 31)) {
		free(e);
		return 0;
	}
	for (size_t k = 0; k < m->n_facets; k++)
		for (int j = 0; j < 3; j++) {
			uint64_t a = m->indices[3 * k + j], b = m->indices[3 * k + (j + 1) % 3];
			uint64_t lo = a < b ? a : b, hi = a < b ? b : a;
			e[3 * k + j] = (lo << 33) | (hi << 1) | (uint64_t)(a > b);
		}
	qsort(e, ne, sizeof *e, cmp_u64);
	for (size_t i = 0; i < ne && closed; i += 2) {
		if (i + 1 >= ne || (e[i] >> 1) != (e[i + 1] >> 1) || (e[i] & 1) == (e[i + 1] & 1))
			closed = 0;
		else if (i + 2 < ne && (e[i + 2] >> 1) == (e[i] >> 1))
			closed = 0; /* non-manifold edge */
	}
	free(e);
	return closed;
}

int umb_tablegen_default_ref(const struct umb_mesh *mesh, double r_ref_m[3])
{
	double vol = 0, c[3] = { 0, 0, 0 };
	if (!mesh_is_closed(mesh)) {
		umb_v3_set(r_ref_m, 0, 0, 0);
		return 0;
	}
	/* signed tetrahedra (origin, v0, v1, v2); taken relative to vertex 0 to
	 * keep rounding small for models far from the origin */
	const double *o = mesh->vertices;
	for (size_t k = 0; k < mesh->n_facets; k++) {
		double p[3][3], cr[3];
		for (int j = 0; j < 3; j++)
			umb_v3_sub(p[j], mesh->vertices + 3 * mesh->indices[3 * k + j], o);
		umb_v3_cross(cr, p[1], p[2]);
		double dv = umb_v3_dot(p[0], cr) / 6.0;
		vol += dv;
		for (int i = 0; i < 3; i++)
			c[i] += dv * (p[0][i] + p[1][i] + p[2][i]) / 4.0;
	}
	if (!(vol > 0)) {
		umb_v3_set(r_ref_m, 0, 0, 0);
		return 0;
	}
	for (int i = 0; i < 3; i++)
		r_ref_m[i] = o[i] + c[i] / vol;
	return 1;
}

/* ---- one direction --------------------------------------------------------- */

struct umb_tablegen_work {
	struct umb_illum il;
	size_t rays_traced;   /* Embree rays actually traced (masks + bounces) */
	size_t decided;       /* facets taken whole by adaptive decisions */
};

enum umb_status umb_tablegen_work_new(const struct umb_scene *scene,
				      struct umb_tablegen_work **out, struct umb_err *err)
{
	struct umb_tablegen_work *w = calloc(1, sizeof *w);
	enum umb_status st;
	if (!w)
		return umb_err_set(err, UMB_ERR_NOMEM, "tablegen: out of memory");
	st = umb_illum_init(&w->il, umb_scene_mesh(scene)->n_facets, err);
	if (st) {
		free(w);
		return st;
	}
	*out = w;
	return UMB_OK;
}

void umb_tablegen_work_free(struct umb_tablegen_work *w)
{
	if (!w)
		return;
	umb_illum_finish(&w->il);
	free(w);
}

enum umb_status umb_tablegen_check_opts(const struct umb_tablegen_options *o, struct umb_err *err)
{
	if (o->kind != UMB_TABLEGEN_SRP && o->kind != UMB_TABLEGEN_DRAG && o->kind != UMB_TABLEGEN_AREA)
		return umb_err_set(err, UMB_ERR_INVALID, "tablegen: unknown kind %d", (int)o->kind);
	if (o->bounces < 0 || o->bounces > UMB_TABLEGEN_MAX_BOUNCES)
		return umb_err_set(err, UMB_ERR_INVALID, "tablegen: bounces %d outside 0..%d",
				   o->bounces, UMB_TABLEGEN_MAX_BOUNCES);
	if (o->bounces > 0 && o->kind != UMB_TABLEGEN_SRP)
		return umb_err_set(err, UMB_ERR_INVALID,
				   "tablegen: multiple reflections (bounces) apply to srp tables only");
	if (o->shadows != UMB_SHADOWS_SAMPLED && o->shadows != UMB_SHADOWS_EXACT)
		return umb_err_set(err, UMB_ERR_INVALID, "tablegen: unknown shadows mode %d",
				   (int)o->shadows);
	if (!isfinite(o->spacing_m))
		return umb_err_set(err, UMB_ERR_INVALID, "tablegen: spacing is not finite");
	if (!(o->adaptive_tol >= 0.0 && o->adaptive_tol <= 1.0))
		return umb_err_set(err, UMB_ERR_INVALID,
				   "tablegen: adaptive tolerance %g must be in (0, 1] (0: off)", o->adaptive_tol);
	if (!(o->adaptive_coarse_deg >= 0.0 && o->adaptive_coarse_deg <= 90.0))
		return umb_err_set(err, UMB_ERR_INVALID,
				   "tablegen: adaptive coarse step %g deg must be in (0, 90]",
				   o->adaptive_coarse_deg);
	if (o->adaptive_tol > 0 && o->shadows != UMB_SHADOWS_SAMPLED)
		return umb_err_set(err, UMB_ERR_INVALID,
				   "tablegen: adaptive sampling applies to sampled shadows, not exact ones");
	for (int i = 0; i < 3; i++)
		if (!isfinite(o->r_ref_m[i]))
			return umb_err_set(err, UMB_ERR_INVALID, "tablegen: reference point is not finite");
	if (o->kind == UMB_TABLEGEN_DRAG) {
		if (!(o->speed_ratio > 0) || !isfinite(o->speed_ratio))
			return umb_err_set(err, UMB_ERR_INVALID,
					   "tablegen: speed ratio %g must be positive", o->speed_ratio);
		if (!(o->temp_ratio >= 0) || !isfinite(o->temp_ratio))
			return umb_err_set(err, UMB_ERR_INVALID,
					   "tablegen: temperature ratio %g must be >= 0", o->temp_ratio);
		if (!(o->freestream_temp_K >= 0) || !isfinite(o->freestream_temp_K))
			return umb_err_set(err, UMB_ERR_INVALID,
					   "tablegen: free-stream temperature %g K must be >= 0",
					   o->freestream_temp_K);
		for (int ax = 0; ax < 2; ax++) {
			const double *v = ax ? o->temp_ratios : o->speed_ratios;
			size_t n = ax ? o->n_temp_ratios : o->n_speed_ratios;
			const char *what = ax ? "temperature ratio" : "speed ratio";
			if (n && !v)
				return umb_err_set(err, UMB_ERR_INVALID, "tablegen: %s nodes missing", what);
			if (n > UMB_TABLE_X_MAX_NODES)
				return umb_err_set(err, UMB_ERR_INVALID, "tablegen: more than %u %s nodes",
						   UMB_TABLE_X_MAX_NODES, what);
			for (size_t i = 0; i < n; i++) {
				if (!isfinite(v[i]) || (ax ? !(v[i] >= 0) : !(v[i] > 0)))
					return umb_err_set(err, UMB_ERR_INVALID,
							   "tablegen: %s node %zu (%g) must be %s", what, i,
							   v[i], ax ? ">= 0" : "positive");
				if (i > 0 && !(v[i] > v[i - 1]))
					return umb_err_set(err, UMB_ERR_INVALID,
							   "tablegen: %s nodes not strictly increasing at %zu",
							   what, i);
			}
		}
		if (o->n_temp_ratios && o->freestream_temp_K > 0)
			return umb_err_set(err, UMB_ERR_INVALID,
					   "tablegen: a temperature-ratio axis and a free-stream temperature "
					   "exclude each other");
	} else if (o->n_speed_ratios || o->n_temp_ratios) {
		return umb_err_set(err, UMB_ERR_INVALID,
				   "tablegen: speed-ratio and temperature-ratio axes apply to drag tables only");
	}
	return UMB_OK;
}

/* Flow of one slice: speed ratio s and T_wall/T (NAN: each facet's
 * wall_temperature_K / freestream_temp_K). */
struct flow {
	double s, tr;
};

/* Flow of slice k of o (k < umb_tablegen_n_slices(o)). */
static struct flow slice_flow(const struct umb_tablegen_options *o, size_t k)
{
	struct flow f;
	size_t nt = o->n_temp_ratios ? o->n_temp_ratios : 1;
	size_t is = k / nt, it = k % nt;
	f.s = o->n_speed_ratios ? o->speed_ratios[is] : o->speed_ratio;
	f.tr = o->n_temp_ratios ? o->temp_ratios[it]
				: o->freestream_temp_K > 0 ? NAN : o->temp_ratio;
	return f;
}

size_t umb_tablegen_n_slices(const struct umb_tablegen_options *o)
{
	if (o->kind != UMB_TABLEGEN_DRAG)
		return 1;
	return (o->n_speed_ratios ? o->n_speed_ratios : 1) * (o->n_temp_ratios ? o->n_temp_ratios : 1);
}

enum umb_status umb_tablegen_add_axes(const struct umb_tablegen_options *o, struct umb_table *t,
				      struct umb_err *err)
{
	enum umb_status st = umb_tablegen_check_opts(o, err);
	if (st)
		return st;
	if (o->kind != UMB_TABLEGEN_DRAG)
		return UMB_OK;
	if (o->n_speed_ratios &&
	    (st = umb_table_add_axis(t, UMB_TABLE_AXIS_SPEED_RATIO, "1", o->speed_ratios,
				     o->n_speed_ratios, err)))
		return st;
	if (o->n_temp_ratios &&
	    (st = umb_table_add_axis(t, UMB_TABLE_AXIS_TEMP_RATIO, "1", o->temp_ratios,
				     o->n_temp_ratios, err)))
		return st;
	return UMB_OK;
}

/* Non-zero when the extra axes of t are those of o. */
int umb_tablegen_axes_match(const struct umb_tablegen_options *o, const struct umb_table *t)
{
	size_t j = 0;
	if (o->kind == UMB_TABLEGEN_DRAG) {
		for (int ax = 0; ax < 2; ax++) {
			const double *v = ax ? o->temp_ratios : o->speed_ratios;
			size_t n = ax ? o->n_temp_ratios : o->n_speed_ratios;
			const char *name = ax ? UMB_TABLE_AXIS_TEMP_RATIO : UMB_TABLE_AXIS_SPEED_RATIO;
			if (!n)
				continue;
			if (j >= t->n_x || strcmp(t->x[j].name, name) || t->x[j].n != n ||
			    memcmp(t->x[j].nodes, v, n * sizeof *v))
				return 0;
			j++;
		}
	}
	return j == t->n_x;
}

/* Force / q of facet k (drag) on area_m2 in the flow fl. */
static void drag_facet(const struct umb_surface *sf, const struct umb_tablegen_options *o,
		       struct flow fl, const double u[3], const double n[3], double area_m2,
		       double f[3])
{
	double tr = fl.tr;
	if (isnan(tr))
		tr = sf->wall_temperature_K / o->freestream_temp_K;
	switch (sf->drag_model) {
	case UMB_DRAG_SENTMAN:
		umb_drag_sentman(u, n, area_m2, fl.s, tr, sf->accommodation, f);
		break;
	case UMB_DRAG_SCHAAF_CHAMBRE:
		umb_drag_schaaf_chambre(u, n, area_m2, fl.s, tr, sf->normal_accommodation,
					sf->tangential_accommodation, f);
		break;
	case UMB_DRAG_HPS:
	default:
		umb_drag_hps(u, n, area_m2, sf->drag_specular, sf->drag_diffuse, f);
		break;
	}
}

/* F += f, T += (p - r) x f */
static void add_load(double F[3], double T[3], const double r[3], const double p[3],
		     const double f[3])
{
	double arm[3], t[3];
	umb_v3_sub(arm, p, r);
	umb_v3_cross(t, arm, f);
	umb_v3_add(F, F, f);
	umb_v3_add(T, T, t);
}

/* Specular multiple reflections from the lit part of facet k (SRP).  The
 * facet is cut into the cells of the masks (umb_illum_facet_cells, about one
 * spacing across); from the centroid of each lit one a reflected ray of
 * cross-section sigma = A cos a w (w the cell's share of the area) and
 * relative intensity c_s is traced; where it hits the front of a facet j at
 * incidence cos b the element law acts on sigma / cos b with intensity
 * scaled by the reflectivities so far, then the ray reflects on.  Rays that
 * leave the model or hit the back of a facet end there. */
struct bounce {
	const struct umb_scene *scene;
	const struct umb_surface *surf;
	const struct umb_tablegen_options *o;
	const double *u, *n;
	size_t k;
	double lit_fraction, sigma_m2, eps, d0[3];
	double *F, *T;
	size_t rays;
};

static void bounce_cell(void *ctx, const double x0[3], double w_area)
{
	struct bounce *bc = ctx;
	const struct umb_mesh *m = umb_scene_mesh(bc->scene);
	const struct umb_surface *surf = bc->surf;
	double x[3], d[3], org[3], w = surf[bc->k].specular, sigma = bc->sigma_m2 * w_area;
	umb_v3_copy(x, x0);
	if (bc->lit_fraction < 1.0) {
		umb_v3_axpy(org, x, bc->eps, bc->n);
		bc->rays++;
		if (umb_scene_occluded(bc->scene, org, bc->u, 0.0, INFINITY))
			return;
	}
	umb_v3_copy(d, bc->d0);
	const double *nprev = bc->n;
	for (int bo = 0; bo < bc->o->bounces && w > 0; bo++) {
		double t;
		umb_v3_axpy(org, x, bc->eps, nprev);
		bc->rays++;
		long hit = umb_scene_intersect(bc->scene, org, d, 0.0, INFINITY, &t);
		if (hit < 0)
			break;
		const double *nj = m->normals + 3 * (size_t)hit;
		double cos_b = -umb_v3_dot(d, nj);
		if (!(cos_b > 0))
			break;
		double uj[3], f[3], p[3];
		umb_v3_scale(uj, d, -1.0);
		umb_v3_axpy(p, org, t, d);
		umb_srp_element(uj, nj, sigma / cos_b, surf[hit].specular, surf[hit].diffuse, f);
		umb_v3_scale(f, f, w);
		if (!bc->o->facet_mask || bc->o->facet_mask[hit])
			add_load(bc->F, bc->T, bc->o->r_ref_m, p, f);
		w *= surf[hit].specular;
		umb_v3_axpy(d, d, 2.0 * cos_b, nj);
		umb_v3_copy(x, p);
		nprev = nj;
	}
}

static size_t bounce_facet(const struct umb_scene *scene, const struct umb_surface *surf,
			   const struct umb_tablegen_options *o, double spacing, const double u[3],
			   size_t k, double lit_fraction, double F[3], double T[3])
{
	const struct umb_mesh *m = umb_scene_mesh(scene);
	struct bounce bc = { scene, surf, o, u, m->normals + 3 * k, k, lit_fraction, 0.0,
			     umb_scene_epsilon(scene), { 0, 0, 0 }, F, T, 0 };
	double cos_a = umb_v3_dot(u, bc.n);
	bc.sigma_m2 = m->areas[k] * cos_a;
	/* reflected direction of the photons: e - 2 (e.n) n with e = -u */
	umb_v3_axpy(bc.d0, u, -2.0 * cos_a, bc.n);
	umb_v3_scale(bc.d0, bc.d0, -1.0);
	umb_illum_facet_cells(m, k, spacing, bounce_cell, &bc);
	return bc.rays;
}

/* The channel values of direction u (unit) for the flows fl[n_fl] (drag;
 * one entry otherwise) into values[n_fl][nch], the illumination il already
 * computed. */
static void sum_facets(const struct umb_scene *scene, const struct umb_surface *surf,
		       const struct umb_tablegen_options *o, const double u[3],
		       const struct umb_illum *il, const struct flow *fl, size_t n_fl,
		       size_t nch, double *values, double *a_lit_out)
{
	const struct umb_mesh *m = umb_scene_mesh(scene);
	for (size_t q = 0; q < n_fl; q++) {
		double F[3] = { 0, 0, 0 }, T[3] = { 0, 0, 0 }, a_tot = 0, a_lit = 0;
		double *val = values + q * nch;
		for (size_t k = 0; k < m->n_facets; k++) {
			if (o->facet_mask && !o->facet_mask[k])
				continue; /* shadows only (its photons' bounces still count below) */
			const double *n = m->normals + 3 * k;
			double area = m->areas[k], cos_a = umb_v3_dot(u, n), f[3];
			double lit = il->cls[k] == UMB_FACET_LIT ? il->lit_fraction[k] : 0.0;
			int front = il->cls[k] != UMB_FACET_BACK;
			if (front && cos_a > 0) {
				a_tot += area * cos_a;
				a_lit += lit * area * cos_a;
			}
			if (o->kind == UMB_TABLEGEN_SRP && lit > 0) {
				umb_srp_element(u, n, lit * area, surf[k].specular, surf[k].diffuse, f);
				add_load(F, T, o->r_ref_m, il->lit_centroid + 3 * k, f);
			} else if (o->kind == UMB_TABLEGEN_DRAG) {
				/* windward: only the part the flow reaches (flow shadowing);
				 * leeward: the whole facet feels the thermal tail */
				if (front && lit > 0) {
					drag_facet(surf + k, o, fl[q], u, n, lit * area, f);
					add_load(F, T, o->r_ref_m, il->lit_centroid + 3 * k, f);
				} else if (!front) {
					drag_facet(surf + k, o, fl[q], u, n, area, f);
					add_load(F, T, o->r_ref_m, m->centroids + 3 * k, f);
				}
			}
		}
		if (o->kind == UMB_TABLEGEN_AREA) {
			val[0] = a_tot;
			val[1] = a_lit;
		} else {
			for (int i = 0; i < 3; i++) {
				val[i] = F[i];
				val[3 + i] = T[i];
			}
			val[6] = a_lit;
		}
		*a_lit_out = a_lit;
	}
}

/* The mask call of an adaptive table's direction (umb_illum_compute_prior):
 * a coarse node records its cell bits, another direction uses its prior. */
struct adapt_call {
	const struct umb_illum_plan *plan;
	const struct umb_illum_prior *prior;
	uint64_t *bits_lit;
};

/* ac: NULL, or the adaptive mask call. */
static enum umb_status direction_flows(const struct umb_scene *scene,
				       const struct umb_surface *surf,
				       const struct umb_tablegen_options *o, const double u_b[3],
				       struct umb_tablegen_work *w, const struct flow *fl,
				       size_t n_fl, const struct adapt_call *ac, double *values, size_t *rays,
				       double *lit_area_m2, struct umb_err *err)
{
	const struct umb_mesh *m = umb_scene_mesh(scene);
	struct umb_illum *il = &w->il;
	double u[3], a_lit = 0;
	size_t nr, nch;
	const struct umb_table_channel *ch;
	enum umb_status st = umb_tablegen_check_opts(o, err);
	if (st)
		return st;
	if (!surf && o->kind != UMB_TABLEGEN_AREA)
		return umb_err_set(err, UMB_ERR_INVALID, "tablegen: no surface properties given");
	if (!(umb_v3_normalize(u, u_b) > 0) || !isfinite(u[0] + u[1] + u[2]))
		return umb_err_set(err, UMB_ERR_INVALID, "tablegen: zero or non-finite direction");
	if (ac)
		st = umb_illum_compute_prior(scene, u, ac->plan, ac->prior, ac->bits_lit, il, err);
	else
		st = umb_illum_compute_shadows(scene, u, o->spacing_m, o->shadows, il, err);
	if (st)
		return st;
	nr = il->rays;
	w->decided += il->decided;
	w->rays_traced += il->rays_traced;
	umb_tablegen_channels(o->kind, &ch, &nch);
	sum_facets(scene, surf, o, u, il, fl, n_fl, nch, values, &a_lit);
	if (o->kind == UMB_TABLEGEN_SRP && o->bounces > 0) {
		double spacing = il->spacing_m > 0 ? il->spacing_m : umb_illum_default_spacing(scene);
		double F[3], T[3];
		for (int i = 0; i < 3; i++) {
			F[i] = values[i];
			T[i] = values[3 + i];
		}
		for (size_t k = 0; k < m->n_facets; k++)
			if (il->cls[k] == UMB_FACET_LIT && il->lit_fraction[k] > 0 && surf[k].specular > 0)
				{
					size_t nb = bounce_facet(scene, surf, o, spacing, u, k, il->lit_fraction[k], F, T);
					nr += nb;
					w->rays_traced += nb;
				}
		for (int i = 0; i < 3; i++) {
			values[i] = F[i];
			values[3 + i] = T[i];
		}
	}
	if (rays)
		*rays = nr;
	if (lit_area_m2)
		*lit_area_m2 = a_lit;
	return UMB_OK;
}

enum umb_status umb_tablegen_direction(const struct umb_scene *scene,
				       const struct umb_surface *surf,
				       const struct umb_tablegen_options *o, const double u_b[3],
				       struct umb_tablegen_work *w, double *values, size_t *rays,
				       double *lit_area_m2, struct umb_err *err)
{
	struct flow fl = { o->speed_ratio, o->freestream_temp_K > 0 ? NAN : o->temp_ratio };
	return direction_flows(scene, surf, o, u_b, w, &fl, 1, NULL, values, rays, lit_area_m2, err);
}

enum umb_status umb_tablegen_direction_x(const struct umb_scene *scene,
					 const struct umb_surface *surf,
					 const struct umb_tablegen_options *o, const double u_b[3],
					 struct umb_tablegen_work *w, double *values, size_t *rays,
					 double *lit_area_m2, struct umb_err *err)
{
	enum umb_status st = umb_tablegen_check_opts(o, err);
	if (st)
		return st;
	const size_t ns = umb_tablegen_n_slices(o);
	if (ns == 1)
		return umb_tablegen_direction(scene, surf, o, u_b, w, values, rays, lit_area_m2, err);
	struct flow *fl = malloc(ns * sizeof *fl);
	if (!fl)
		return umb_err_set(err, UMB_ERR_NOMEM, "tablegen: out of memory");
	for (size_t k = 0; k < ns; k++)
		fl[k] = slice_flow(o, k);
	st = direction_flows(scene, surf, o, u_b, w, fl, ns, NULL, values, rays, lit_area_m2, err);
	free(fl);
	return st;
}

/* ---- the whole table, in parallel over directions ------------------------ */

struct fill_job {
	const struct umb_scene *scene;
	const struct umb_surface *surf;
	const struct umb_tablegen_options *o;
	const struct umb_table *t;
	size_t nch;
	const struct flow *fl;     /* [ns] flows of the slices */
	size_t ns;
	double *vals;              /* [(d1 - d0) ns nch], direction-major */
	double *lit;               /* [d1 - d0] lit projected area */
	atomic_size_t next;        /* next direction to take */
	atomic_size_t done;
	atomic_size_t rays, rays_traced;
	atomic_int stop;           /* error or cancel */
	pthread_mutex_t lock;
	pthread_cond_t cond;
	size_t err_d;              /* direction of the first error (lowest d) */
	struct umb_err err;
	int running;               /* workers still running */
	/* adaptive tables: the coarse and mid codes, and the directions of the
	 * phase being run (NULL: d0 + i): the coarse nodes, the mid nodes,
	 * then the others; a coarse or mid node outside [d0, d1) is a mask
	 * only */
	struct umb_adapt *ad;
	const size_t *items;
	size_t n_items;
	atomic_size_t decided;
};

static void job_error(struct fill_job *j, size_t d, const struct umb_err *e)
{
	pthread_mutex_lock(&j->lock);
	if (!j->err.status || d < j->err_d) {
		j->err = *e;
		j->err_d = d;
	}
	pthread_mutex_unlock(&j->lock);
	atomic_store(&j->stop, 1);
}

/* Coarse or mid node d of an adaptive table outside the table's range:
 * only its mask, for its codes. */
static enum umb_status coarse_mask(const struct fill_job *j, size_t d, struct umb_tablegen_work *w,
				   struct umb_err *e)
{
	double u[3];
	struct umb_illum_prior pr;
	umb_table_dir(j->t, d, u, NULL, NULL);
	uint64_t *b = umb_adapt_slot(j->ad, d);
	umb_adapt_prior(j->ad, d, &pr);
	enum umb_status st =
		umb_illum_compute_prior(j->scene, u, j->ad->plan, pr.n ? &pr : NULL, b, &w->il, e);
	if (!st)
		w->rays_traced += w->il.rays_traced;
	return st;
}

static void *fill_worker(void *arg)
{
	struct fill_job *j = arg;
	struct umb_tablegen_work *w = NULL;
	struct umb_err e = { 0 };
	const size_t nd = j->items ? j->n_items : j->t->d1 - j->t->d0;
	if (umb_tablegen_work_new(j->scene, &w, &e)) {
		job_error(j, 0, &e);
		goto out;
	}
	for (;;) {
		size_t i = atomic_fetch_add(&j->next, 1), rays = 0;
		if (i >= nd || atomic_load(&j->stop))
			break;
		size_t d = j->items ? j->items[i] : j->t->d0 + i;
		double u[3];
		if (d < j->t->d0 || d >= j->t->d1) {
			if (coarse_mask(j, d, w, &e)) {
				umb_err_prefix(&e, "direction %zu: ", d);
				job_error(j, d, &e);
				break;
			}
			continue;
		}
		umb_table_dir(j->t, d, u, NULL, NULL);
		size_t r = d - j->t->d0;
		struct umb_illum_prior pr;
		struct adapt_call ac = { j->ad ? j->ad->plan : NULL, NULL, NULL }, *acp = NULL;
		if (j->ad) {
			/* a coarse node: its bits; a mid node: prior and bits; others: prior */
			ac.bits_lit = umb_adapt_slot(j->ad, d);
			umb_adapt_prior(j->ad, d, &pr);
			ac.prior = pr.n ? &pr : NULL;
			acp = &ac;
		}
		if (direction_flows(j->scene, j->surf, j->o, u, w, j->fl, j->ns, acp,
				    j->vals + r * j->ns * j->nch, &rays, j->lit + r, &e)) {
			umb_err_prefix(&e, "direction %zu: ", d);
			job_error(j, d, &e);
			break;
		}
		atomic_fetch_add(&j->rays, rays);
		atomic_fetch_add(&j->done, 1);
	}
out:
	if (w) {
		atomic_fetch_add(&j->rays_traced, w->rays_traced);
		atomic_fetch_add(&j->decided, w->decided);
	}
	umb_tablegen_work_free(w);
	pthread_mutex_lock(&j->lock);
	j->running--;
	pthread_cond_signal(&j->cond);
	pthread_mutex_unlock(&j->lock);
	return NULL;
}

/* Run nt workers over the current phase of j; progress over nd directions.
 * Returns the number of threads started (0: none could be) and sets
 * *cancelled. */
static unsigned run_pool(struct fill_job *j, pthread_t *tid, unsigned nt, size_t nd,
			 int *cancelled)
{
	const struct umb_tablegen_options *o = j->o;
	unsigned started;
	atomic_store(&j->next, 0);
	j->running = (int)nt;
	for (started = 0; started < nt; started++)
		if (pthread_create(&tid[started], NULL, fill_worker, j))
			break;
	pthread_mutex_lock(&j->lock);
	j->running -= (int)(nt - started);
	while (j->running > 0) {
		struct timespec ts;
		clock_gettime(CLOCK_REALTIME, &ts);
		ts.tv_nsec += 100000000L;
		if (ts.tv_nsec >= 1000000000L) {
			ts.tv_sec++;
			ts.tv_nsec -= 1000000000L;
		}
		pthread_cond_timedwait(&j->cond, &j->lock, &ts);
		if (o->progress && !*cancelled) {
			size_t dn = atomic_load(&j->done);
			pthread_mutex_unlock(&j->lock);
			if (o->progress(o->progress_user, dn, nd)) {
				*cancelled = 1;
				atomic_store(&j->stop, 1);
			}
			pthread_mutex_lock(&j->lock);
		}
	}
	pthread_mutex_unlock(&j->lock);
	for (unsigned i = 0; i < started; i++)
		pthread_join(tid[i], NULL);
	return started;
}

unsigned umb_tablegen_n_threads(unsigned want, size_t n_dirs)
{
	long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
	unsigned n = want ? want : (ncpu > 0 ? (unsigned)ncpu : 1);
	if (n > 256)
		n = 256;
	if (n > n_dirs)
		n = (unsigned)n_dirs;
	return n ? n : 1;
}

static enum umb_status set_provenance(const struct umb_tablegen_options *o, double spacing,
				      struct umb_table *t, struct umb_err *err)
{
	char buf[256];
	enum umb_status st;
#define PROV(key, ...) do { \
		umb_snprintf_c(buf, sizeof buf, __VA_ARGS__); \
		if ((st = umb_table_set_prov(t, key, buf, err))) \
			return st; \
	} while (0)
	PROV("tablegen.kind", "%s", umb_tablegen_kind_str(o->kind));
	PROV("tablegen.spacing_m", "%.17g", spacing);
	/* only when exact: sampled tables keep the bytes they had before the mode existed */
	if (o->shadows == UMB_SHADOWS_EXACT)
		PROV("tablegen.shadows", "%s", umb_illum_shadows_str(o->shadows));
	/* only when adaptive: other tables keep their bytes */
	if (o->adaptive_tol > 0) {
		PROV("tablegen.adaptive_tol", "%.17g", o->adaptive_tol);
		PROV("tablegen.adaptive_coarse_deg", "%.17g",
		     o->adaptive_coarse_deg > 0 ? o->adaptive_coarse_deg : UMB_TABLEGEN_ADAPTIVE_COARSE_DEG);
	}
	PROV("tablegen.ref_point_m", "%.17g,%.17g,%.17g", o->r_ref_m[0], o->r_ref_m[1], o->r_ref_m[2]);
	if (o->kind == UMB_TABLEGEN_SRP)
		PROV("tablegen.bounces", "%d", o->bounces);
	if (o->kind == UMB_TABLEGEN_DRAG) {
		/* an axis: its nodes are in the file's axes section */
		if (o->n_speed_ratios)
			PROV("tablegen.speed_ratio", "axis speed_ratio (%zu nodes)", o->n_speed_ratios);
		else
			PROV("tablegen.speed_ratio", "%.17g", o->speed_ratio);
		if (o->freestream_temp_K > 0)
			PROV("tablegen.freestream_temp_K", "%.17g", o->freestream_temp_K);
		else if (o->n_temp_ratios)
			PROV("tablegen.temp_ratio", "axis temp_ratio (%zu nodes)", o->n_temp_ratios);
		else
			PROV("tablegen.temp_ratio", "%.17g", o->temp_ratio);
		PROV("tablegen.normalisation", "%s", "dynamic pressure q = rho V^2 / 2");
	} else if (o->kind == UMB_TABLEGEN_SRP) {
		PROV("tablegen.normalisation", "%s", "solar radiation pressure p");
	}
#undef PROV
	return UMB_OK;
}

enum umb_status umb_tablegen_fill(const struct umb_scene *scene, const struct umb_surface *surf,
				  const struct umb_tablegen_options *o, struct umb_table *t,
				  struct umb_tablegen_stats *stats, struct umb_err *err)
{
	const struct umb_table_channel *ch;
	size_t nch, nd;
	enum umb_status st = umb_tablegen_check_opts(o, err);
	struct fill_job j;
	pthread_t *tid = NULL;
	unsigned nt, started = 0;
	double spacing;
	if (st)
		return st;
	umb_tablegen_channels(o->kind, &ch, &nch);
	if (t->n_channels != nch)
		return umb_err_set(err, UMB_ERR_INVALID, "tablegen: table has %zu channels, kind %s needs %zu",
				   t->n_channels, umb_tablegen_kind_str(o->kind), nch);
	for (size_t i = 0; i < nch; i++)
		if (strcmp(t->channels[i].name, ch[i].name))
			return umb_err_set(err, UMB_ERR_INVALID, "tablegen: table channel %zu is '%s', expected '%s'",
					   i, t->channels[i].name, ch[i].name);
	if (!surf && o->kind != UMB_TABLEGEN_AREA)
		return umb_err_set(err, UMB_ERR_INVALID, "tablegen: no surface properties given");
	if (!umb_tablegen_axes_match(o, t))
		return umb_err_set(err, UMB_ERR_INVALID,
				   "tablegen: the table's extra axes are not those of the options "
				   "(umb_tablegen_add_axes)");
	nd = t->d1 - t->d0;
	spacing = o->spacing_m > 0 ? o->spacing_m : umb_illum_default_spacing(scene);

	memset(&j, 0, sizeof j);
	j.scene = scene;
	j.surf = surf;
	j.o = o;
	j.t = t;
	j.nch = nch;
	j.ns = umb_tablegen_n_slices(o);
	struct flow *fl = calloc(j.ns, sizeof *fl);
	for (size_t k = 0; fl && k < j.ns; k++)
		fl[k] = slice_flow(o, k);
	j.fl = fl;
	size_t nv = 0;
	if (!umb_mul_size(nd ? nd : 1, j.ns * nch, &nv))
		nv = 0;
	j.vals = nv ? calloc(nv, sizeof *j.vals) : NULL;
	j.lit = calloc(nd ? nd : 1, sizeof *j.lit);
	nt = umb_tablegen_n_threads(o->threads, nd);
	tid = calloc(umb_tablegen_n_threads(o->threads, (size_t)-1), sizeof *tid); /* any phase's threads */
	if (!j.vals || !j.lit || !tid || !fl) {
		st = umb_err_set(err, UMB_ERR_NOMEM, "tablegen: out of memory for %zu directions", nd);
		goto done;
	}
	atomic_init(&j.next, 0);
	atomic_init(&j.done, 0);
	atomic_init(&j.rays, 0);
	atomic_init(&j.rays_traced, 0);
	atomic_init(&j.decided, 0);
	atomic_init(&j.stop, 0);
	pthread_mutex_init(&j.lock, NULL);
	pthread_cond_init(&j.cond, NULL);
	int cancelled = 0;
	size_t *fine = NULL;
	if (o->adaptive_tol > 0) {
		/* the coarse nodes first (every one the range needs), then the rest */
		double cdeg = o->adaptive_coarse_deg > 0 ? o->adaptive_coarse_deg
							 : UMB_TABLEGEN_ADAPTIVE_COARSE_DEG;
		if ((st = umb_adapt_new(t, scene, spacing, cdeg, o->adaptive_tol, &j.ad, err)) ||
		    !(fine = malloc((nd ? nd : 1) * sizeof *fine))) {
			if (!st)
				st = umb_err_set(err, UMB_ERR_NOMEM, "tablegen: out of memory");
			pthread_mutex_destroy(&j.lock);
			pthread_cond_destroy(&j.cond);
			goto done;
		}
		started = 1;
		for (int l = 0; l < j.ad->levels && started && !atomic_load(&j.stop); l++) {
			j.items = j.ad->items[l];
			j.n_items = j.ad->n_items[l];
			if (j.n_items)
				started = run_pool(&j, tid, umb_tablegen_n_threads(o->threads, j.n_items), nd,
						   &cancelled);
		}
		size_t nfine = 0;
		for (size_t d = t->d0; d < t->d1; d++)
			if (umb_adapt_level(j.ad, d) == j.ad->levels)
				fine[nfine++] = d;
		j.items = fine;
		j.n_items = nfine;
		if (started && !atomic_load(&j.stop) && nfine)
			started = run_pool(&j, tid, umb_tablegen_n_threads(o->threads, nfine), nd, &cancelled);
	} else {
		started = run_pool(&j, tid, nt, nd, &cancelled);
	}
	free(fine);
	pthread_mutex_destroy(&j.lock);
	pthread_cond_destroy(&j.cond);

	if (started == 0) {
		st = umb_err_set(err, UMB_ERR_BACKEND, "tablegen: cannot start worker threads");
		goto done;
	}
	if (j.err.status) {
		st = j.err.status;
		if (err)
			*err = j.err;
		goto done;
	}
	if (cancelled || atomic_load(&j.done) != nd) {
		st = umb_err_set(err, UMB_ERR_CANCELLED, "tablegen: cancelled after %zu of %zu directions",
				 atomic_load(&j.done), nd);
		goto done;
	}
	if (o->progress)
		o->progress(o->progress_user, nd, nd);
	if (t->part_count == 1 && !o->no_lit_check) {
		/* a mesh lit from no direction at all is a broken input, not a table;
		 * a part may legitimately see only unlit directions (checked after
		 * the merge by the MPI path of umbra tables) */
		double max_lit = 0;
		for (size_t i = 0; i < nd; i++)
			max_lit = fmax(max_lit, j.lit[i]);
		if (nd > 0 && !(max_lit > 0)) {
			const struct umb_mesh *m = umb_scene_mesh(scene);
			st = umb_err_set(err, UMB_ERR_INVALID,
					 "%s: no lit facets in any of the %zu directions (facet normals "
					 "pointing inwards? see umbra check)",
					 m->source_path ? m->source_path : "mesh", nd);
			goto done;
		}
	}
	st = set_provenance(o, spacing, t, err);
	if (st)
		goto done;
	umb_v3_copy(t->r_ref_m, o->r_ref_m);
	if (o->kind == UMB_TABLEGEN_DRAG) {
		/* 0 for a quantity that varies along an extra axis or per facet */
		t->speed_ratio = o->n_speed_ratios ? 0.0 : o->speed_ratio;
		t->temp_ratio = o->freestream_temp_K > 0 || o->n_temp_ratios ? 0.0 : o->temp_ratio;
	}
	/* the work buffer is in payload order: [direction][slice][channel] */
	if (nd)
		memcpy(t->data, j.vals, nd * j.ns * nch * sizeof *j.vals);
	if (stats) {
		stats->directions = nd;
		stats->rays = atomic_load(&j.rays);
		stats->rays_traced = atomic_load(&j.rays_traced);
		stats->coarse = j.ad ? j.ad->n_items[0] : 0;
		stats->facets_decided = atomic_load(&j.decided);
	}
done:
	umb_adapt_free(j.ad);
	free(tid);
	free(fl);
	free(j.vals);
	free(j.lit);
	return st;
}

int umb_tablegen_any_lit(const struct umb_table *t)
{
	int c = umb_table_channel_index(t, UMB_TABLE_CH_AREA_LIT);
	if (c < 0)
		return 0;
	for (size_t d = t->d0; d < t->d1; d++)
		if (umb_table_values_const(t, d)[c] > 0)
			return 1;
	return 0;
}
