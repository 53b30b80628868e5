/* Umbra: the only file that includes Embree.  Private to lib/prep.
 *
 * struct umb_scene is defined here so that the modules that cast many rays
 * (illum.c, orient.c, the table generator) can fill Embree ray packets
 * directly instead of paying a function call and a conversion per ray.
 *
 * Coordinates: Embree stores float vertices.  They are stored relative to
 * the centre of the mesh's bounding box (scene->centre_m) so that float
 * precision is relative to the model's size, not to its distance from the
 * body origin.  umb_scene_to_local() converts a body-frame point.
 */
#ifndef UMBRA_EMBREE_INTERNAL_H
#define UMBRA_EMBREE_INTERNAL_H

#include <embree3/rtcore.h>

#if defined(__SSE__) || defined(__x86_64__)
#include <xmmintrin.h>
#define UMB_HAVE_MXCSR 1
#endif

#include "umbra/scene.h"

struct umb_scene {
	const struct umb_mesh *mesh; /* not owned */
	RTCDevice device;
	RTCScene rtc;
	double centre_m[3];          /* body-frame origin of Embree's float coordinates */
	double size_m;               /* bounding-box diagonal */
	double eps_m;                /* ray offset, see scene.c */
	int packet_width;            /* widest native packet (1, 4, 8 or 16) */
	struct umb_err dev_err;      /* last error reported by the device callback */
};

/* Width of the packets illum.c and orient.c trace.  Parallel rays from
 * neighbouring sample points are coherent: rtcOccluded16 packets measured ~8x
 * the throughput of rtcOccluded1 one by one on the same rays (AVX-512 host,
 * tests/bench-check.c).  Embree splits a 16-packet itself where its native
 * width is smaller. */
#define UMB_PACKET 16

/* Body-frame point to Embree's local float frame. */
static inline void umb_scene_to_local(const struct umb_scene *s, const double p_b[3], float out[3])
{
	for (int i = 0; i < 3; i++)
		out[i] = (float)(p_b[i] - s->centre_m[i]);
}

/* Embree recommends flush-to-zero and denormals-are-zero in every thread that
 * traces rays (denormal arithmetic is slow in its traversal kernels).  The
 * library must not change its caller's floating-point state for good, so a
 * ray-casting function saves MXCSR on entry and restores it on exit. */
static inline unsigned umb_fp_enter(void)
{
#ifdef UMB_HAVE_MXCSR
	unsigned saved = _mm_getcsr();
	_mm_setcsr(saved | 0x8040u); /* FTZ (bit 15) | DAZ (bit 6) */
	return saved;
#else
	return 0;
#endif
}

static inline void umb_fp_leave(unsigned saved)
{
#ifdef UMB_HAVE_MXCSR
	_mm_setcsr(saved);
#else
	(void)saved;
#endif
}

/* A packet of UMB_PACKET occlusion rays sharing one direction. */
struct umb_occ_packet {
	struct RTCRay16 ray;
	int valid[16];
	int n;
};

static inline void umb_occ_packet_reset(struct umb_occ_packet *p, const float dir[3], float tfar)
{
	for (int i = 0; i < 16; i++) {
		p->ray.dir_x[i] = dir[0];
		p->ray.dir_y[i] = dir[1];
		p->ray.dir_z[i] = dir[2];
		p->ray.tnear[i] = 0.0f;
		p->ray.tfar[i] = tfar;
		p->ray.time[i] = 0.0f;
		p->ray.mask[i] = 0xFFFFFFFFu;
		p->ray.id[i] = (unsigned)i;
		p->ray.flags[i] = 0;
		p->valid[i] = 0;
	}
	p->n = 0;
}

/* Add a ray from org (local frame); returns its lane. */
static inline int umb_occ_packet_add(struct umb_occ_packet *p, const float org[3], float tfar)
{
	int i = p->n++;
	p->ray.org_x[i] = org[0];
	p->ray.org_y[i] = org[1];
	p->ray.org_z[i] = org[2];
	p->ray.tfar[i] = tfar;
	p->valid[i] = -1;
	return i;
}

/* Trace the packet; afterwards lane i is occluded iff umb_occ_packet_hit(p, i). */
static inline void umb_occ_packet_trace(const struct umb_scene *s, struct umb_occ_packet *p,
					struct RTCIntersectContext *ctx)
{
	rtcOccluded16(p->valid, s->rtc, ctx, &p->ray);
}

static inline int umb_occ_packet_hit(const struct umb_occ_packet *p, int i)
{
	/* Embree sets tfar to -inf for an occluded ray */
	return p->ray.tfar[i] < 0.0f;
}

/* Clear the lanes after a trace (direction and constant fields stay). */
static inline void umb_occ_packet_clear(struct umb_occ_packet *p)
{
	for (int i = 0; i < 16; i++)
		p->valid[i] = 0;
	p->n = 0;
}

/* The ray origins (Embree's frame) of every sample of the mask for unit
 * direction u at spacing_m (<= 0: the default), in the order
 * UMB_ILLUM_REGULAR traces them; add (if not NULL) gets each one.  Returns
 * their number (il->rays).  For benchmarks that trace the same rays raw. */
size_t umb_illum_ray_origins(const struct umb_scene *scene, const double u[3], double spacing_m,
			     void (*add)(void *ctx, const float org_l[3]), void *ctx);

#endif
