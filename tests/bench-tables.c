/* Benchmark of table generation on the largest real mesh (meshes/nasa42/HST.obj):
 *  (a) raw Embree throughput for the very rays the generator stands for (the
 *      sample origins of lib/prep/illum.c, umb_illum_ray_origins), traced in 16-wide
 *      packets in a tight loop on 2 threads: closest hit (rtcIntersect16) and
 *      occlusion (rtcOccluded16, which illum.c uses);
 *  (b) table generation rays/s on the same directions: umb_tablegen_direction()
 *      timed round by round between the raw phases (the ratio (b)/(a)), and
 *      umb_tablegen_fill() as a whole (b');
 *  (c) wall time of a 5-degree and of a 1-degree full-sphere SRP table at the
 *      default spacing.
 *  (d) with --exact-only (benchmark 'tables-exact'): instead of (a)-(c), the
 *      exact shadows (--shadows exact) against the sampled default on the same
 *      directions: a 30-degree grid, then the 5-degree table in both modes;
 *      the 1-degree exact table with --exact-1deg (~20 min here); --no-full:
 *      the 30-degree grid only (for profiling; --grid DEG sets its step).
 *  (e) with --adaptive-only (benchmark 'tables-adaptive'): the adaptive mode
 *      (umb_tablegen_options.adaptive_tol) against the uniform default, both
 *      against exact shadows at 200 nodes; 5-degree table (both modes timed)
 *      then the 1-degree one (adaptive timed; --uniform-1deg times the uniform
 *      one too, ~200 s; --only-1deg: only the 1-degree table at TOL 0.5;
 *      --tol X and --coarse DEG set TOL and the coarse step of that table,
 *      default 0.5 and 4; --region: instead, the 1-degree region of
 *      docs/physics.md, azimuth -180..0 and elevation 0..40 degrees, against
 *      exact shadows at 300 nodes, for tuning).  The host's load average is printed with it.
 * Arguments: [--no-full] skips (c), [--no-1deg] the 1-degree table.  Figures
 * (wall and process CPU time) are printed; nothing is asserted except that
 * the generator ran. */
#include "embree_internal.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "umbra/illum.h"
#include "umbra/material.h"
#include "umbra/mesh.h"
#include "umbra/table.h"
#include "umbra/tablegen.h"
#include "umbra/vecmath.h"

#define NT 2

static double now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* CPU time of the whole process (all threads): the figure a loaded host
 * does not inflate */
static double cpu_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
	return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* Rays of one direction, as illum.c builds them (origins in Embree's frame). */
struct rays {
	size_t n, cap;
	float *org; /* [3 n] */
	float dir[3];
};

static void rays_add(struct rays *r, const float o[3])
{
	if (r->n == r->cap) {
		r->cap = r->cap ? 2 * r->cap : 1 << 16;
		r->org = realloc(r->org, 3 * r->cap * sizeof *r->org);
	}
	memcpy(r->org + 3 * r->n++, o, 3 * sizeof *o);
}

static void add_ray(void *ctx, const float o[3])
{
	rays_add(ctx, o);
}

static void make_rays(const struct umb_scene *s, const double u[3], double spacing, struct rays *r)
{
	r->n = 0;
	for (int c = 0; c < 3; c++)
		r->dir[c] = (float)u[c];
	umb_illum_ray_origins(s, u, spacing, add_ray, r);
}

/* Trace every ray; returns the number of hits (so nothing is optimised away). */
static size_t trace_closest(const struct umb_scene *s, const struct rays *r)
{
	struct RTCRayHit16 rh __attribute__((aligned(64)));
	int valid[16] __attribute__((aligned(64)));
	struct RTCIntersectContext ctx;
	size_t hits = 0;
	rtcInitIntersectContext(&ctx);
	ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
	for (size_t base = 0; base < r->n; base += 16) {
		int n = r->n - base < 16 ? (int)(r->n - base) : 16;
		for (int i = 0; i < 16; i++) {
			const float *o = r->org + 3 * (base + (i < n ? i : 0));
			valid[i] = i < n ? -1 : 0;
			rh.ray.org_x[i] = o[0];
			rh.ray.org_y[i] = o[1];
			rh.ray.org_z[i] = o[2];
			rh.ray.dir_x[i] = r->dir[0];
			rh.ray.dir_y[i] = r->dir[1];
			rh.ray.dir_z[i] = r->dir[2];
			rh.ray.tnear[i] = 0;
			rh.ray.tfar[i] = INFINITY;
			rh.ray.mask[i] = 0xFFFFFFFFu;
			rh.ray.time[i] = 0;
			rh.ray.flags[i] = 0;
			rh.ray.id[i] = i;
			rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
		}
		rtcIntersect16(valid, s->rtc, &ctx, &rh);
		for (int i = 0; i < n; i++)
			hits += rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
	}
	return hits;
}

static size_t trace_occluded(const struct umb_scene *s, const struct rays *r)
{
	struct umb_occ_packet pk __attribute__((aligned(64)));
	struct RTCIntersectContext ctx;
	size_t hits = 0;
	rtcInitIntersectContext(&ctx);
	ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
	umb_occ_packet_reset(&pk, r->dir, INFINITY);
	for (size_t i = 0; i < r->n; i++) {
		umb_occ_packet_add(&pk, r->org + 3 * i, INFINITY);
		if (pk.n == 16 || i + 1 == r->n) {
			umb_occ_packet_trace(s, &pk, &ctx);
			for (int l = 0; l < pk.n; l++)
				hits += umb_occ_packet_hit(&pk, l);
			umb_occ_packet_clear(&pk);
			for (int l = 0; l < 16; l++)
				pk.ray.tfar[l] = INFINITY;
		}
	}
	return hits;
}

struct raw_job {
	const struct umb_scene *s;
	const struct umb_surface *surf;
	const struct umb_tablegen_options *o;
	const struct umb_table *t;
	double spacing;
	pthread_barrier_t bar;
	double t_closest, t_occ, t_gen; /* wall seconds of the three phases */
	size_t rays, hits, gen_rays;
	int failed;
};

struct raw_arg {
	struct raw_job *j;
	int id;
};

/* Directions in rounds of NT threads, one direction per thread and round:
 * build the rays (untimed), then three timed phases separated by barriers:
 * closest hit, occlusion, and the generator's own umb_tablegen_direction()
 * for the same direction.  Interleaving the phases round by round keeps
 * their ratio meaningful on a machine whose load changes during the run. */
static void *raw_worker(void *arg)
{
	struct raw_arg *a = arg;
	struct raw_job *j = a->j;
	struct rays r = { 0 };
	size_t nd = umb_table_n_dirs(j->t), rounds = (nd + NT - 1) / NT;
	struct umb_tablegen_work *w = NULL;
	struct umb_err err = { 0 };
	double vals[16];
	if (umb_tablegen_work_new(j->s, &w, &err))
		j->failed = 1;
	unsigned fp = umb_fp_enter();
	for (size_t k = 0; k < rounds; k++) {
		size_t d = k * NT + (size_t)a->id;
		double u[3], t0 = 0;
		r.n = 0;
		if (d < nd) {
			umb_table_dir(j->t, d, u, NULL, NULL);
			make_rays(j->s, u, j->spacing, &r);
		}
		for (int mode = 0; mode < 2; mode++) {
			pthread_barrier_wait(&j->bar);
			if (a->id == 0)
				t0 = now_s();
			size_t h = mode == 0 ? trace_closest(j->s, &r) : trace_occluded(j->s, &r);
			pthread_barrier_wait(&j->bar);
			if (a->id == 0) {
				if (mode == 0)
					j->t_closest += now_s() - t0;
				else
					j->t_occ += now_s() - t0;
			}
			__atomic_add_fetch(&j->hits, h, __ATOMIC_RELAXED);
		}
		umb_fp_leave(fp);
		pthread_barrier_wait(&j->bar);
		if (a->id == 0)
			t0 = now_s();
		size_t gr = 0;
		if (d < nd && w && umb_tablegen_direction(j->s, j->surf, j->o, u, w, vals, &gr, NULL, &err))
			j->failed = 1;
		pthread_barrier_wait(&j->bar);
		if (a->id == 0)
			j->t_gen += now_s() - t0;
		fp = umb_fp_enter();
		__atomic_add_fetch(&j->gen_rays, gr, __ATOMIC_RELAXED);
		__atomic_add_fetch(&j->rays, r.n, __ATOMIC_RELAXED);
	}
	umb_fp_leave(fp);
	umb_tablegen_work_free(w);
	free(r.org);
	return NULL;
}

static struct umb_table *new_table(double az_step, double el_step, size_t stride_unused)
{
	double *az, *el;
	size_t naz, nel, nch;
	const struct umb_table_channel *ch;
	struct umb_table *t = NULL;
	struct umb_err err = { 0 };
	(void)stride_unused;
	if (umb_table_grid_full(UMB_TABLE_AXIS_AZ, az_step, &az, &naz, &err) ||
	    umb_table_grid_full(UMB_TABLE_AXIS_EL, el_step, &el, &nel, &err))
		return NULL;
	umb_tablegen_channels(UMB_TABLEGEN_SRP, &ch, &nch);
	if (umb_table_new("srp", az, naz, el, nel, ch, nch, &t, &err))
		t = NULL;
	free(az);
	free(el);
	return t;
}

/* The 1-degree region of docs/physics.md: azimuth -180..0, elevation 0..40
 * degrees (7,421 directions). */
static struct umb_table *new_region_table(void)
{
	double az[181], el[41];
	const struct umb_table_channel *ch;
	size_t nch;
	struct umb_table *t = NULL;
	struct umb_err err = { 0 };
	for (int i = 0; i <= 180; i++)
		az[i] = (-180.0 + i) * M_PI / 180.0;
	for (int i = 0; i <= 40; i++)
		el[i] = i * M_PI / 180.0;
	umb_tablegen_channels(UMB_TABLEGEN_SRP, &ch, &nch);
	if (umb_table_new("srp", az, 181, el, 41, ch, nch, &t, &err))
		t = NULL;
	return t;
}

/* (c): a full-sphere SRP table of step_deg, timed; nonzero on failure. */
static int full_table(const struct umb_scene *s, const struct umb_surface *surf,
		      const struct umb_tablegen_options *o, double step_deg)
{
	struct umb_tablegen_stats st;
	struct umb_err err = { 0 };
	struct umb_table *t = new_table(step_deg, step_deg, 0);
	double t0 = now_s(), c0 = cpu_s();
	if (!t || umb_tablegen_fill(s, surf, o, t, &st, &err)) {
		fprintf(stderr, "bench-tables: %s\n", t ? err.msg : "no table");
		umb_table_free(t);
		return 1;
	}
	double w = now_s() - t0, c = cpu_s() - c0;
	printf("(%c) %g-degree full-sphere SRP table, %s, %d threads: %zu directions, "
	       "%zu rays, %.1f s wall (%.1f min, %.4g rays/s), %.1f s CPU\n",
	       o->shadows == UMB_SHADOWS_EXACT ? 'd' : 'c', step_deg,
	       o->shadows == UMB_SHADOWS_EXACT ? "exact shadows" : "sampled, default spacing", NT,
	       st.directions, st.rays, w, w / 60, w > 0 ? st.rays / w : 0.0, c);
	umb_table_free(t);
	return 0;
}

/* (e): adaptive sampling against the uniform default and both against a
 * fine reference (exact shadows) at n_ref table nodes spread evenly over
 * the nodes that are not coarse (the ones the adaptive mode decides).
 * Errors of the force channels relative to the largest |F| of the
 * reference: max and RMS over the reference nodes and the three components.
 * uniform_table: also time the uniform table of the same step. */
struct ferr {
	double max, rms;
};

static struct ferr force_err(const double *a, const double *ref, size_t n, size_t nch)
{
	double fm = 0, m = 0, s2 = 0;
	for (size_t i = 0; i < n; i++)
		fm = fmax(fm, sqrt(ref[i * nch] * ref[i * nch] + ref[i * nch + 1] * ref[i * nch + 1] +
				   ref[i * nch + 2] * ref[i * nch + 2]));
	for (size_t i = 0; i < n; i++)
		for (int c = 0; c < 3; c++) {
			double e = fabs(a[i * nch + c] - ref[i * nch + c]) / fm;
			m = fmax(m, e);
			s2 += e * e;
		}
	struct ferr r = { m, sqrt(s2 / (3.0 * (double)n)) };
	return r;
}

static int adaptive_case(const struct umb_scene *s, const struct umb_surface *surf,
			 const struct umb_tablegen_options *o, double step_deg, double coarse_deg,
			 const double *tols, size_t n_tol, size_t n_ref, int uniform_table, int region)
{
	struct umb_err err = { 0 };
	struct umb_tablegen_stats st;
	struct umb_tablegen_work *w = NULL;
	const size_t nch = 7;
	struct umb_table *t = region ? new_region_table() : new_table(step_deg, step_deg, 0);
	if (!t || umb_tablegen_work_new(s, &w, &err))
		return 1;
	size_t nd = umb_table_n_dirs(t), *nodes = malloc(n_ref * sizeof *nodes);
	double *ref = malloc(n_ref * nch * sizeof *ref), *uni = malloc(n_ref * nch * sizeof *uni);
	double *ada = malloc(n_ref * nch * sizeof *ada);
	/* reference nodes: every (nd / n_ref)-th node off the coarse grid */
	size_t k = (size_t)floor(coarse_deg / step_deg + 0.5), m = 0;
	for (size_t i = 0; m < n_ref && i < nd; i++) {
		size_t d = (size_t)((double)i * (double)nd / (double)n_ref) % nd;
		while (k > 1 && (d / t->n_az) % k == 0 && (d % t->n_az) % k == 0)
			d = (d + 1) % nd;
		nodes[m++] = d;
	}
	n_ref = m;
	struct umb_tablegen_options x = *o, u1 = *o;
	x.shadows = UMB_SHADOWS_EXACT;
	u1.adaptive_tol = 0;
	double c0 = cpu_s();
	for (size_t i = 0; i < n_ref; i++) {
		double u[3];
		umb_table_dir(t, nodes[i], u, NULL, NULL);
		if (umb_tablegen_direction(s, surf, &x, u, w, ref + i * nch, NULL, NULL, &err) ||
		    umb_tablegen_direction(s, surf, &u1, u, w, uni + i * nch, NULL, NULL, &err)) {
			fprintf(stderr, "bench-tables: %s\n", err.msg);
			return 1;
		}
	}
	printf("(e) %g-degree %s table, reference: exact shadows at %zu nodes off the coarse grid "
	       "(%.1f s CPU with the uniform values there)\n", step_deg,
	       region ? "region (az -180..0, el 0..40)" : "full-sphere", n_ref, cpu_s() - c0);
	struct ferr eu = force_err(uni, ref, n_ref, nch);
	printf("    uniform (default spacing) vs exact: force max %.3g, RMS %.3g of max|F|\n", eu.max,
	       eu.rms);
	if (uniform_table) {
		double load[3] = { NAN, NAN, NAN };
		if (full_table(s, surf, &u1, step_deg))
			return 1;
		if (getloadavg(load, 3) < 1)
			load[0] = NAN;
		printf("    (uniform table above: load average %.1f at its end)\n", load[0]);
	}
	for (size_t q = 0; q < n_tol; q++) {
		struct umb_tablegen_options a = *o;
		a.adaptive_tol = tols[q];
		a.adaptive_coarse_deg = coarse_deg;
		double t0 = now_s(), ca = cpu_s();
		if (umb_tablegen_fill(s, surf, &a, t, &st, &err)) {
			fprintf(stderr, "bench-tables: %s\n", err.msg);
			return 1;
		}
		double wall = now_s() - t0, cpu = cpu_s() - ca, load[3] = { 0, 0, 0 };
		if (getloadavg(load, 3) < 1)
			load[0] = NAN;
		for (size_t i = 0; i < n_ref; i++)
			memcpy(ada + i * nch, umb_table_values_const(t, nodes[i]), nch * sizeof *ada);
		struct ferr ea = force_err(ada, ref, n_ref, nch), eau = force_err(ada, uni, n_ref, nch);
		printf("    adaptive TOL %g (coarse %g deg), %d threads: %.1f s wall, %.1f s CPU (load average "
		       "%.1f at the end), %zu coarse directions, %.0f cells/direction decided from them, %zu rays "
		       "traced (%.0f per direction)\n",
		       tols[q], coarse_deg, NT, wall, cpu, load[0], st.coarse,
		       (double)st.facets_decided / (double)nd, st.rays_traced,
		       (double)st.rays_traced / (double)nd);
		printf("      vs exact: force max %.3g, RMS %.3g; vs uniform: max %.3g, RMS %.3g (of max|F|)\n",
		       ea.max, ea.rms, eau.max, eau.rms);
	}
	free(nodes);
	free(ref);
	free(uni);
	free(ada);
	umb_tablegen_work_free(w);
	umb_table_free(t);
	return 0;
}

int main(int argc, char **argv)
{
	const char *top = getenv("UMBRA_SOURCE_DIR");
	char mesh_path[4096], mats_path[4096];
	struct umb_mesh *m = NULL;
	struct umb_materials *mats = NULL;
	struct umb_scene *s = NULL;
	struct umb_err err = { 0 };
	int full = 1, one_deg = 1, exact_only = 0, exact_1deg = 0, adaptive_only = 0, uniform_1deg = 0;
	int only_1deg = 0, region = 0;
	double tol_1deg = 0.5, coarse_1deg = 4, grid_deg = 30;
	for (int i = 1; i < argc; i++) {
		if (i + 1 < argc && strcmp(argv[i], "--grid") == 0)
			grid_deg = atof(argv[i + 1]);
		if (i + 1 < argc && strcmp(argv[i], "--tol") == 0)
			tol_1deg = atof(argv[i + 1]);
		if (i + 1 < argc && strcmp(argv[i], "--coarse") == 0)
			coarse_1deg = atof(argv[i + 1]);
		adaptive_only |= strcmp(argv[i], "--adaptive-only") == 0;
		only_1deg |= strcmp(argv[i], "--only-1deg") == 0;
		region |= strcmp(argv[i], "--region") == 0;
		uniform_1deg |= strcmp(argv[i], "--uniform-1deg") == 0;
		full &= strcmp(argv[i], "--no-full") != 0;
		one_deg &= strcmp(argv[i], "--no-1deg") != 0;
		exact_only |= strcmp(argv[i], "--exact-only") == 0;
		exact_1deg |= strcmp(argv[i], "--exact-1deg") == 0;
	}
	snprintf(mesh_path, sizeof mesh_path, "%s/meshes/nasa42/HST.obj", top ? top : ".");
	snprintf(mats_path, sizeof mats_path, "%s/meshes/nasa42/HST.materials.ini", top ? top : ".");
	if (umb_mesh_load(mesh_path, NULL, &m, NULL, &err) || umb_materials_load(mats_path, &mats, &err) ||
	    umb_scene_new(m, &s, &err)) {
		fprintf(stderr, "bench-tables: %s\n", err.msg);
		return 1;
	}
	struct umb_surface *surf = calloc(m->n_facets, sizeof *surf);
	umb_materials_assign(mats, m, surf, NULL);
	double spacing = umb_illum_default_spacing(s);
	printf("mesh %s: %zu facets, size %.3f m, default spacing %.4g m\n", mesh_path, m->n_facets,
	       umb_mesh_size(m), spacing);

	struct umb_tablegen_options o;
	struct umb_tablegen_stats st;
	umb_tablegen_options_default(&o);
	umb_tablegen_default_ref(m, o.r_ref_m);
	o.threads = NT;

	if (adaptive_only) {
		/* (e): adaptive against uniform and exact, 5- then 1-degree table */
		static const double tols[] = { 0.5, 0.25 };
		const double tols_1deg[] = { tol_1deg, 0.25 };
		int bad = region ? adaptive_case(s, surf, &o, 1, coarse_1deg, tols_1deg, 1, 300, 0, 1)
			     : (!only_1deg && adaptive_case(s, surf, &o, 5, 20, tols, 2, 200, 1, 0)) ||
				       (one_deg && adaptive_case(s, surf, &o, 1, coarse_1deg, tols_1deg,
								 only_1deg ? 1 : 2, 200, uniform_1deg, 0));
		free(surf);
		umb_scene_free(s);
		umb_materials_free(mats);
		umb_mesh_free(m);
		return bad;
	}
	if (exact_only) {
		/* (d): exact against sampled, same directions, same run */
		struct umb_tablegen_options x = o;
		x.shadows = UMB_SHADOWS_EXACT;
		int bad = full_table(s, surf, &o, grid_deg) || full_table(s, surf, &x, grid_deg) ||
			  (full && (full_table(s, surf, &o, 5) || full_table(s, surf, &x, 5))) ||
			  (exact_1deg && full_table(s, surf, &x, 1));
		free(surf);
		umb_scene_free(s);
		umb_materials_free(mats);
		umb_mesh_free(m);
		return bad;
	}

	/* (a) and (b) on a 30-degree full-sphere grid (84 directions) */
	struct umb_table *t = new_table(30, 30, 0);
	struct raw_job j;
	memset(&j, 0, sizeof j);
	j.s = s;
	j.surf = surf;
	j.o = &o;
	j.t = t;
	j.spacing = spacing;
	pthread_barrier_init(&j.bar, NULL, NT);
	pthread_t tid[NT];
	struct raw_arg args[NT];
	for (int i = 0; i < NT; i++) {
		args[i].j = &j;
		args[i].id = i;
		pthread_create(&tid[i], NULL, raw_worker, &args[i]);
	}
	for (int i = 0; i < NT; i++)
		pthread_join(tid[i], NULL);
	pthread_barrier_destroy(&j.bar);
	double raw_closest = j.rays / j.t_closest, raw_occ = j.rays / j.t_occ;
	if (j.failed) {
		fprintf(stderr, "bench-tables: generation failed: %s\n", err.msg);
		return 1;
	}
	double gen_i = j.gen_rays / j.t_gen;
	printf("(a) raw Embree, %d threads, %zu directions, %zu rays: closest hit %.4g rays/s, "
	       "occlusion %.4g rays/s\n", NT, umb_table_n_dirs(t), j.rays, raw_closest, raw_occ);
	printf("(b) generator per direction, interleaved with (a): %zu rays, %.4g rays/s "
	       "(rays %s the raw set)\n", j.gen_rays, gen_i, j.gen_rays == j.rays ? "equal to" : "DIFFER from");
	printf("    ratio (b)/(a): %.3f against closest hit, %.3f against occlusion (target >= 0.7)\n",
	       gen_i / raw_closest, gen_i / raw_occ);

	double t0 = now_s();
	if (umb_tablegen_fill(s, surf, &o, t, &st, &err)) {
		fprintf(stderr, "bench-tables: %s\n", err.msg);
		return 1;
	}
	double tg = now_s() - t0, gen = st.rays / tg;
	printf("(b') umb_tablegen_fill, %d threads, same directions: %zu rays in %.3f s, %.4g rays/s "
	       "(%.3f of raw occlusion, not interleaved)\n", NT, st.rays, tg, gen, gen / raw_occ);
	umb_table_free(t);

	if (full && full_table(s, surf, &o, 5))
		return 1;
	if (full && one_deg && full_table(s, surf, &o, 1))
		return 1;
	free(surf);
	umb_scene_free(s);
	umb_materials_free(mats);
	umb_mesh_free(m);
	return 0;
}
