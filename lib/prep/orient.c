/* Normal-orientation check and fix (method: docs/orientation.md, summary in
 * umbra/orient.h).
 *
 * Steps: edge map (umb_mesh_edges_build, lib/prep/mesh_validate.c);
 * patches = facets connected through manifold edges, with a relative flip
 * bit per facet from a breadth-first walk; per patch, the outward class by
 * signed volume (closed) or by a visibility vote from far away (open); the
 * other class's facets are the suspects.
 */
#include "embree_internal.h"
#include "umbra/orient.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "umbra/validate.h"
#include "umbra/vecmath.h"

#define DEFAULT_DIRECTIONS 96
#define DEFAULT_MIN_CONFIDENCE 0.5
/* |vote| below this: the two sides of the patch are seen alike (a sheet) */
#define VOTE_CLEAR 0.5
/* A closed patch's volume is clear when it exceeds this fraction of the sum
 * of the |tetrahedron volumes| it is made of: rounding makes the volume of a
 * zero-thickness closed sheet ~1e-16 of that sum, a real body is >= ~1e-3. */
#define VOLUME_CLEAR 1e-6
/* Directions closer than this to a facet's plane do not vote (grazing). */
#define MIN_COS 1e-3

const char *umb_orient_reason_str(enum umb_orient_reason r)
{
	switch (r) {
	case UMB_ORIENT_CLOSED_WINDING:
		return "winding disagrees with its closed shell (outward side from the enclosed volume)";
	case UMB_ORIENT_CLOSED_INSIDE_OUT:
		return "closed shell is inside out (negative enclosed volume)";
	case UMB_ORIENT_OPEN_WINDING:
		return "winding disagrees with its open patch (outward side seen from far away)";
	case UMB_ORIENT_OPEN_BACK_SEEN:
		return "open patch is seen from its back side from far away";
	case UMB_ORIENT_SHEET_MINORITY:
		return "winding disagrees with the larger part of its sheet (both sides exposed)";
	}
	return "?";
}

/* ---- the edge map (umbra/validate.h) -------------------------------------- */

/* Manifold neighbours of each facet: nb[3f + i] (UINT32_MAX: none) and
 * same[3f + i] (1: both facets traverse the shared edge the same way, so
 * their windings disagree).  open_f[f]: facet has a boundary or non-manifold
 * edge. */
struct adjacency {
	uint32_t *nb;
	uint8_t *same;
	uint8_t *open_f;
	size_t open_edges, nonmanifold_edges;
};

static void adjacency_free(struct adjacency *a)
{
	free(a->nb);
	free(a->same);
	free(a->open_f);
}

/* From the validation module's edge map, which works on vertex indices:
 * meshes from umb_mesh_load have equal positions welded already. */
static enum umb_status build_adjacency(const struct umb_mesh *m, struct adjacency *a,
				       struct umb_err *err)
{
	size_t nf = m->n_facets;
	struct umb_mesh_edges *e = NULL;
	enum umb_status st = umb_mesh_edges_build(m, &e, err);

	memset(a, 0, sizeof *a);
	if (st != UMB_OK)
		return st;
	a->nb = malloc(3 * nf * sizeof *a->nb);
	a->same = malloc(3 * nf);
	a->open_f = calloc(nf, 1);
	if (!a->nb || !a->same || !a->open_f) {
		umb_mesh_edges_free(e);
		adjacency_free(a);
		return umb_err_set(err, UMB_ERR_NOMEM, "out of memory for the edges of %zu facets", nf);
	}
	for (size_t i = 0; i < 3 * nf; i++) {
		int manifold = e->uses[i] == 2 && e->neighbour[i] >= 0 &&
			       (size_t)e->neighbour[i] != i / 3;
		a->nb[i] = manifold ? (uint32_t)e->neighbour[i] : UINT32_MAX;
		a->same[i] = manifold && !e->opposite[i];
		if (!manifold)
			a->open_f[i / 3] = 1;
	}
	a->open_edges = e->n_boundary;
	a->nonmanifold_edges = e->n_nonmanifold;
	umb_mesh_edges_free(e);
	return UMB_OK;
}

/* ---- patches ------------------------------------------------------------ */

/* Breadth-first walk: patch[f], rel[f] (flip relative to the patch's first
 * facet); returns the number of patches, counts conflicting edges. */
static size_t find_patches(const struct umb_mesh *m, const struct adjacency *a, uint32_t *patch,
			   uint8_t *rel, uint32_t *queue, uint8_t *conflict_f, size_t *conflicts)
{
	size_t nf = m->n_facets, np = 0;
	*conflicts = 0;
	memset(conflict_f, 0, nf);
	for (size_t f = 0; f < nf; f++)
		patch[f] = UINT32_MAX;
	for (size_t s = 0; s < nf; s++) {
		size_t head = 0, tail = 0;
		if (patch[s] != UINT32_MAX)
			continue;
		patch[s] = (uint32_t)np;
		rel[s] = 0;
		queue[tail++] = (uint32_t)s;
		while (head < tail) {
			uint32_t f = queue[head++];
			for (int i = 0; i < 3; i++) {
				uint32_t g = a->nb[3 * (size_t)f + i];
				if (g == UINT32_MAX)
					continue;
				uint8_t want = rel[f] ^ a->same[3 * (size_t)f + i];
				if (patch[g] == UINT32_MAX) {
					patch[g] = (uint32_t)np;
					rel[g] = want;
					queue[tail++] = g;
				} else if (rel[g] != want) {
					conflict_f[f] = conflict_f[g] = 1;
					if (g > f)
						(*conflicts)++; /* each edge is seen from both sides */
				}
			}
		}
		np++;
	}
	return np;
}

/* Points on a sphere, nearly uniform (Fibonacci lattice). */
static void fibonacci_dir(size_t i, size_t n, double d[3])
{
	const double golden = 2.39996322972865332; /* pi (3 - sqrt 5) */
	double z = 1.0 - (2.0 * i + 1.0) / n, r = sqrt(fmax(0.0, 1.0 - z * z));
	d[0] = r * cos(golden * i);
	d[1] = r * sin(golden * i);
	d[2] = z;
}

/* Visibility of each facet of the marked patches: front[f] and back[f] sum
 * area |n.d| over the directions d from which the front (back) is seen. */
static size_t visibility(const struct umb_scene *s, const uint8_t *need, size_t n_dirs,
			 double *front, double *back)
{
	const struct umb_mesh *m = s->mesh;
	struct RTCIntersectContext ctx;
	struct umb_occ_packet *pk = aligned_alloc(64, (sizeof *pk + 63) / 64 * 64);
	uint32_t lane_f[UMB_PACKET];
	double lane_w[UMB_PACKET];
	size_t rays = 0;
	unsigned fp;

	if (!pk)
		return SIZE_MAX;
	rtcInitIntersectContext(&ctx);
	fp = umb_fp_enter();
	for (size_t di = 0; di < n_dirs; di++) {
		double d[3];
		float d_f[3];
		fibonacci_dir(di, n_dirs, d);
		for (int c = 0; c < 3; c++)
			d_f[c] = (float)d[c];
		umb_occ_packet_reset(pk, d_f, INFINITY);
		for (size_t f = 0; f <= m->n_facets; f++) {
			if (f < m->n_facets && need[f]) {
				const double *n = m->normals + 3 * f;
				double nd = umb_v3_dot(n, d), o[3];
				float o_l[3];
				if (fabs(nd) >= MIN_COS && m->areas[f] > 0.0) {
					umb_v3_axpy(o, m->centroids + 3 * f, nd > 0 ? s->eps_m : -s->eps_m, n);
					umb_scene_to_local(s, o, o_l);
					int lane = umb_occ_packet_add(pk, o_l, INFINITY);
					lane_f[lane] = (uint32_t)f;
					lane_w[lane] = m->areas[f] * nd;
				}
			}
			if (pk->n == UMB_PACKET || (f == m->n_facets && pk->n > 0)) {
				umb_occ_packet_trace(s, pk, &ctx);
				for (int i = 0; i < pk->n; i++) {
					if (umb_occ_packet_hit(pk, i))
						continue;
					if (lane_w[i] > 0)
						front[lane_f[i]] += lane_w[i];
					else
						back[lane_f[i]] -= lane_w[i];
				}
				rays += (size_t)pk->n;
				umb_occ_packet_clear(pk);
			}
		}
	}
	umb_fp_leave(fp);
	free(pk);
	return rays;
}

/* Per-patch decision.  wrong_class: the class (value of rel) judged inward,
 * or -1 for none; conf and reason for its facets. */
struct decision {
	int wrong_class;
	double conf;
	enum umb_orient_reason reason_minority, reason_all;
};

static int cmp_suspect(const void *a, const void *b)
{
	const struct umb_orient_suspect *p = a, *q = b;
	return p->facet < q->facet ? -1 : p->facet > q->facet;
}

enum umb_status umb_orient_check(const struct umb_scene *scene,
				 const struct umb_orient_options *opts,
				 struct umb_orient_report *out, struct umb_err *err)
{
	const struct umb_mesh *m;
	struct adjacency adj;
	struct umb_orient_report r;
	size_t nf, n_dirs = DEFAULT_DIRECTIONS, conflicts;
	double min_conf = DEFAULT_MIN_CONFIDENCE;
	uint32_t *queue = NULL;
	uint8_t *rel = NULL, *need = NULL, *conflict_f = NULL, *patch_conflict = NULL;
	double *front = NULL, *back = NULL, *vol = NULL, *volabs = NULL, *area = NULL;
	double *area1 = NULL, *score = NULL, *total = NULL;
	uint8_t *patch_open = NULL;
	enum umb_status st;

	if (!scene || !out)
		return umb_err_set(err, UMB_ERR_INVALID, "orientation check: NULL argument");
	m = scene->mesh;
	nf = m->n_facets;
	if (opts && opts->n_directions > 0)
		n_dirs = opts->n_directions;
	if (opts && opts->min_confidence > 0)
		min_conf = opts->min_confidence;
	memset(&r, 0, sizeof r);
	st = build_adjacency(m, &adj, err);
	if (st != UMB_OK)
		return st;
	r.n_facets = nf;
	r.facet_patch = malloc(nf * sizeof *r.facet_patch);
	rel = malloc(nf);
	queue = malloc(nf * sizeof *queue);
	need = calloc(nf, 1);
	conflict_f = malloc(nf);
	front = calloc(nf, sizeof *front);
	back = calloc(nf, sizeof *back);
	if (!r.facet_patch || !rel || !queue || !need || !conflict_f || !front || !back)
		goto nomem;
	r.n_patches = find_patches(m, &adj, r.facet_patch, rel, queue, conflict_f, &conflicts);
	r.conflict_edges = conflicts;
	r.open_edges = adj.open_edges;
	r.nonmanifold_edges = adj.nonmanifold_edges;
	r.patches = calloc(r.n_patches, sizeof *r.patches);
	vol = calloc(r.n_patches, sizeof *vol);
	volabs = calloc(r.n_patches, sizeof *volabs);
	area = calloc(r.n_patches, sizeof *area);
	area1 = calloc(r.n_patches, sizeof *area1);
	score = calloc(r.n_patches, sizeof *score);
	total = calloc(r.n_patches, sizeof *total);
	patch_open = calloc(r.n_patches, 1);
	patch_conflict = calloc(r.n_patches, 1);
	if (!r.patches || !vol || !volabs || !area || !area1 || !score || !total || !patch_open ||
	    !patch_conflict)
		goto nomem;

	/* volume (about the box centre, for precision), areas, closedness */
	for (size_t f = 0; f < nf; f++) {
		uint32_t p = r.facet_patch[f];
		const uint32_t *t = m->indices + 3 * f;
		double a[3], b[3], c[3], bc[3];
		umb_v3_sub(a, m->vertices + 3 * t[0], scene->centre_m);
		umb_v3_sub(b, m->vertices + 3 * t[1], scene->centre_m);
		umb_v3_sub(c, m->vertices + 3 * t[2], scene->centre_m);
		umb_v3_cross(bc, b, c);
		double v = umb_v3_dot(a, bc) / 6.0;
		vol[p] += rel[f] ? -v : v;
		volabs[p] += fabs(v);
		area[p] += m->areas[f];
		if (rel[f])
			area1[p] += m->areas[f];
		patch_open[p] |= adj.open_f[f];
		patch_conflict[p] |= conflict_f[f];
		if (r.patches[p].n_facets++ == 0)
			r.patches[p].first_facet = f;
	}
	/* visibility only where the volume cannot decide */
	for (size_t f = 0; f < nf; f++) {
		uint32_t p = r.facet_patch[f];
		int clear = !patch_open[p] && fabs(vol[p]) > VOLUME_CLEAR * volabs[p];
		need[f] = !clear;
	}
	for (size_t f = 0; f < nf && r.rays == 0; f++)
		if (need[f]) {
			r.rays = visibility(scene, need, n_dirs, front, back);
			if (r.rays == SIZE_MAX)
				goto nomem;
		}
	for (size_t f = 0; f < nf; f++) {
		uint32_t p = r.facet_patch[f];
		score[p] += (rel[f] ? -1 : 1) * (front[f] - back[f]);
		total[p] += front[f] + back[f];
	}

	/* decide each patch, then list the suspects */
	struct decision *dec = calloc(r.n_patches, sizeof *dec);
	if (!dec)
		goto nomem;
	for (size_t p = 0; p < r.n_patches; p++) {
		struct umb_orient_patch *pp = &r.patches[p];
		struct decision *d = &dec[p];
		/* class 0 = the first facet's winding; outward0 > 0: class 0 is outward */
		double outward0;
		pp->closed = !patch_open[p];
		pp->area_m2 = area[p];
		d->wrong_class = -1;
		if (!need[pp->first_facet]) {
			outward0 = vol[p];
			/* conflicting edges make the walk's classes unreliable */
			d->conf = patch_conflict[p] ? 0.75 : 1.0;
			d->reason_minority = UMB_ORIENT_CLOSED_WINDING;
			d->reason_all = UMB_ORIENT_CLOSED_INSIDE_OUT;
			pp->signed_volume_m3 = fabs(vol[p]);
		} else {
			double vote = total[p] > 0 ? score[p] / total[p] : 0.0;
			pp->signed_volume_m3 = pp->closed ? fabs(vol[p]) : 0.0;
			if (fabs(vote) >= VOTE_CLEAR) {
				outward0 = vote;
				d->conf = 0.5 + 0.5 * fabs(vote);
				d->reason_minority = UMB_ORIENT_OPEN_WINDING;
				d->reason_all = UMB_ORIENT_OPEN_BACK_SEEN;
			} else {
				/* both sides seen alike: only the winding can be judged */
				double a0 = area[p] - area1[p], a1 = area1[p];
				outward0 = a0 - a1;
				d->conf = area[p] > 0 ? 0.5 + 0.5 * fabs(a0 - a1) / area[p] : 0.5;
				d->reason_minority = d->reason_all = UMB_ORIENT_SHEET_MINORITY;
				if (a1 == 0.0)
					outward0 = 1.0; /* consistent sheet: nothing to say */
			}
			pp->vote = fabs(vote);
		}
		if (outward0 != 0.0)
			d->wrong_class = outward0 > 0 ? 1 : 0;
	}
	r.suspects = malloc((nf ? nf : 1) * sizeof *r.suspects);
	if (!r.suspects) {
		free(dec);
		goto nomem;
	}
	for (size_t f = 0; f < nf; f++) {
		uint32_t p = r.facet_patch[f];
		const struct decision *d = &dec[p];
		if (d->wrong_class < 0 || rel[f] != d->wrong_class || d->conf < min_conf)
			continue;
		int all = (d->wrong_class == 0 && area1[p] == 0.0) ||
			  (d->wrong_class == 1 && area1[p] == area[p]);
		struct umb_orient_suspect *s = &r.suspects[r.n_suspects++];
		s->facet = f;
		s->patch = p;
		s->confidence = d->conf;
		s->reason = all ? d->reason_all : d->reason_minority;
		r.patches[p].n_suspects++;
	}
	free(dec);
	qsort(r.suspects, r.n_suspects, sizeof *r.suspects, cmp_suspect);
	*out = r;
	st = UMB_OK;
	goto done;
nomem:
	umb_orient_report_finish(&r);
	st = umb_err_set(err, UMB_ERR_NOMEM, "out of memory checking the orientation of %zu facets",
			 nf);
done:
	adjacency_free(&adj);
	free(queue);
	free(rel);
	free(need);
	free(front);
	free(back);
	free(vol);
	free(volabs);
	free(area);
	free(area1);
	free(score);
	free(total);
	free(patch_open);
	free(patch_conflict);
	free(conflict_f);
	return st;
}

void umb_orient_report_finish(struct umb_orient_report *r)
{
	if (!r)
		return;
	free(r->patches);
	free(r->facet_patch);
	free(r->suspects);
	memset(r, 0, sizeof *r);
}

size_t umb_orient_fix_all(struct umb_mesh *mesh, const struct umb_orient_report *r)
{
	size_t n = 0;
	for (size_t i = 0; i < r->n_suspects; i++)
		if (r->suspects[i].facet < mesh->n_facets) {
			umb_mesh_flip_facet(mesh, r->suspects[i].facet);
			n++;
		}
	return n;
}

enum umb_status umb_orient_flip_list(struct umb_mesh *mesh, const size_t *list, size_t n,
				     struct umb_err *err)
{
	for (size_t i = 0; i < n; i++)
		if (list[i] >= mesh->n_facets)
			return umb_err_set(err, UMB_ERR_RANGE, "facet %zu does not exist (%zu facets)",
					   list[i], mesh->n_facets);
	uint8_t *done = calloc(mesh->n_facets ? mesh->n_facets : 1, 1);
	if (!done)
		return umb_err_set(err, UMB_ERR_NOMEM, "out of memory");
	for (size_t i = 0; i < n; i++)
		if (!done[list[i]]) { /* a facet listed twice is flipped once */
			done[list[i]] = 1;
			umb_mesh_flip_facet(mesh, list[i]);
		}
	free(done);
	return UMB_OK;
}
