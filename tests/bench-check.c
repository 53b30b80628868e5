/* Benchmark of `umbra check` on the largest model (meshes/nasa42/HST.obj):
 * load + scene build + six-direction masks + orientation check, and raw
 * Embree throughput on the same rays as the masks (closest hit one by one,
 * occlusion one by one, occlusion in packets of 16) against umb_illum_compute.
 * Single thread throughout, so the figures compare like with like. */
#include <glib.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../lib/prep/embree_internal.h"
#include "testutil.h"
#include "umbra/illum.h"
#include "umbra/mesh.h"
#include "umbra/orient.h"
#include "umbra/vecmath.h"

static double now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The ray origins umb_illum_compute casts for direction u (same sampling,
 * see lib/prep/illum.c), in Embree's local frame. */
static void add_origin(void *ctx, const float o[3])
{
	g_array_append_vals(ctx, o, 3);
}

/* The +X mask's rays: the origins illum.c stands for (umb_illum_ray_origins). */
static float *mask_rays(const struct umb_scene *s, const double u[3], double spacing, size_t *n)
{
	GArray *o = g_array_new(FALSE, FALSE, sizeof(float));
	umb_illum_ray_origins(s, u, spacing, add_origin, o);
	*n = o->len / 3;
	return (float *)(void *)g_array_free(o, FALSE);
}

int main(void)
{
	char *path = umb_test_src_path("meshes/nasa42/HST.obj");
	struct umb_mesh *m = NULL;
	struct umb_scene *s = NULL;
	struct umb_err err = { 0 };
	struct umb_illum il[6];
	struct umb_orient_report r;
	double t0, t_load, t_scene, t_masks, t_orient;
	size_t rays = 0;

	t0 = now_s();
	if (umb_mesh_load(path, NULL, &m, NULL, &err) != UMB_OK)
		g_error("%s: %s", path, err.msg);
	t_load = now_s() - t0;
	t0 = now_s();
	if (umb_scene_new(m, &s, &err) != UMB_OK)
		g_error("scene: %s", err.msg);
	t_scene = now_s() - t0;
	t0 = now_s();
	for (int d = 0; d < 6; d++) {
		if (umb_illum_init(&il[d], m->n_facets, &err) ||
		    umb_illum_compute(s, umb_six_dirs[d], 0, &il[d], &err))
			g_error("illum: %s", err.msg);
		rays += il[d].rays;
	}
	t_masks = now_s() - t0;
	t0 = now_s();
	if (umb_orient_check(s, NULL, &r, &err))
		g_error("orient: %s", err.msg);
	t_orient = now_s() - t0;
	printf("HST.obj: %zu facets, size %.3f m, default spacing %.4g m\n", m->n_facets,
	       umb_scene_size(s), il[0].spacing_m);
	printf("load              %8.3f s\n", t_load);
	printf("scene build       %8.3f s\n", t_scene);
	printf("six-direction masks %6.3f s  (%zu rays, %.2f Mrays/s, one thread)\n", t_masks, rays,
	       1e-6 * rays / t_masks);
	printf("orientation check %8.3f s  (%zu rays, %zu suspects)\n", t_orient, r.rays, r.n_suspects);
	printf("total             %8.3f s\n", t_load + t_scene + t_masks + t_orient);

	/* raw Embree on the +X mask's rays, best of 3 */
	size_t n;
	float *org = mask_rays(s, umb_six_dirs[0], il[0].spacing_m, &n);
	struct RTCIntersectContext ctx;
	rtcInitIntersectContext(&ctx);
	double best[4] = { INFINITY, INFINITY, INFINITY, INFINITY };
	size_t hits[4] = { 0 };
	unsigned fp = umb_fp_enter();
	for (int rep = 0; rep < 3; rep++) {
		/* closest hit, one ray at a time */
		t0 = now_s();
		hits[0] = 0;
		for (size_t i = 0; i < n; i++) {
			struct RTCRayHit rh = { 0 };
			rh.ray.org_x = org[3 * i];
			rh.ray.org_y = org[3 * i + 1];
			rh.ray.org_z = org[3 * i + 2];
			rh.ray.dir_x = 1;
			rh.ray.tfar = INFINITY;
			rh.ray.mask = 0xFFFFFFFFu;
			rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
			rtcIntersect1(s->rtc, &ctx, &rh);
			hits[0] += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
		}
		best[0] = fmin(best[0], now_s() - t0);
		/* occlusion, one ray at a time */
		t0 = now_s();
		hits[1] = 0;
		for (size_t i = 0; i < n; i++) {
			struct RTCRay ray = { 0 };
			ray.org_x = org[3 * i];
			ray.org_y = org[3 * i + 1];
			ray.org_z = org[3 * i + 2];
			ray.dir_x = 1;
			ray.tfar = INFINITY;
			ray.mask = 0xFFFFFFFFu;
			rtcOccluded1(s->rtc, &ctx, &ray);
			hits[1] += ray.tfar < 0;
		}
		best[1] = fmin(best[1], now_s() - t0);
		/* occlusion, packets of 16 (what illum.c does) */
		struct umb_occ_packet *pk = aligned_alloc(64, (sizeof *pk + 63) / 64 * 64);
		float dir[3] = { 1, 0, 0 };
		t0 = now_s();
		hits[2] = 0;
		umb_occ_packet_reset(pk, dir, INFINITY);
		for (size_t i = 0; i < n; i++) {
			umb_occ_packet_add(pk, org + 3 * i, INFINITY);
			if (pk->n == UMB_PACKET || i + 1 == n) {
				umb_occ_packet_trace(s, pk, &ctx);
				for (int l = 0; l < pk->n; l++)
					hits[2] += umb_occ_packet_hit(pk, l);
				umb_occ_packet_clear(pk);
			}
		}
		best[2] = fmin(best[2], now_s() - t0);
		free(pk);
		/* the whole mask computation for +X */
		t0 = now_s();
		if (umb_illum_compute(s, umb_six_dirs[0], 0, &il[0], &err))
			g_error("illum: %s", err.msg);
		best[3] = fmin(best[3], now_s() - t0);
	}
	umb_fp_leave(fp);
	g_assert_cmpuint(il[0].rays, ==, n); /* the same rays */
	g_assert_cmpuint(hits[1], ==, hits[2]);
	printf("+X mask rays: %zu (%zu blocked); Embree native packet width %d\n", n, hits[1],
	       s->packet_width);
	printf("raw rtcIntersect1 (closest hit)  %7.2f Mrays/s\n", 1e-6 * n / best[0]);
	printf("raw rtcOccluded1                 %7.2f Mrays/s\n", 1e-6 * n / best[1]);
	printf("raw rtcOccluded16 packets        %7.2f Mrays/s\n", 1e-6 * n / best[2]);
	printf("umb_illum_compute (all included) %7.2f Mrays/s = %.2f x raw closest hit\n",
	       1e-6 * n / best[3], best[0] / best[3]);

	free(org);
	umb_orient_report_finish(&r);
	for (int d = 0; d < 6; d++)
		umb_illum_finish(&il[d]);
	umb_scene_free(s);
	umb_mesh_free(m);
	g_free(path);
	return 0;
}
