/* Ray-casting scene of a mesh: one Embree triangle geometry, robust build. */
#include "embree_internal.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "umbra/vecmath.h"

/* Embree reports device errors through this callback (also from its build
 * threads); keep the first one so that the call that failed can name it. */
static void device_error(void *user, enum RTCError code, const char *str)
{
	struct umb_err *e = user;
	if (e->status != UMB_OK)
		return;
	umb_err_set(e, UMB_ERR_BACKEND, "Embree error %d: %s", (int)code, str ? str : "(no detail)");
}

/* Ray offset (m) for a model whose float coordinates (relative to the box
 * centre) are at most half_extent_m from 0 and whose box diagonal is size_m.
 *
 * Two error sources decide whether a ray leaving a surface hits it again:
 *  - float storage: a vertex is rounded to within FLT_EPSILON/2 * |x| of its
 *    double value, and Embree's robust watertight test computes the hit
 *    distance from those floats with a few more roundings, so a point on a
 *    facet can appear up to ~8 FLT_EPSILON * |x| on either side of it.  We
 *    allow 64 FLT_EPSILON |x| (8x margin): 3.8e-6 of the half extent.
 *  - the double -> float conversion of the ray origin itself, same order.
 * On top of that, a relative 2e-6 of the diagonal keeps the offset
 * meaningful for models whose coordinates are exact in float.
 * For a 14 m model (HST) this is ~9e-5 m, far below any thickness that
 * matters for shadows (a solar array is millimetres to centimetres thick),
 * and a geometric feature smaller than the offset is below what float
 * coordinates resolve anyway. */
static double ray_offset(double size_m, double half_extent_m)
{
	return 2e-6 * size_m + 64.0 * FLT_EPSILON * half_extent_m;
}

static int native_packet_width(RTCDevice dev)
{
	if (rtcGetDeviceProperty(dev, RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED))
		return 16;
	if (rtcGetDeviceProperty(dev, RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED))
		return 8;
	if (rtcGetDeviceProperty(dev, RTC_DEVICE_PROPERTY_NATIVE_RAY4_SUPPORTED))
		return 4;
	return 1;
}

/* Copy the mesh into Embree's float buffers, relative to s->centre_m. */
static enum umb_status add_geometry(struct umb_scene *s, struct umb_err *err)
{
	const struct umb_mesh *m = s->mesh;
	RTCGeometry g = rtcNewGeometry(s->device, RTC_GEOMETRY_TYPE_TRIANGLE);
	float *v;
	unsigned *t;

	if (!g)
		goto backend;
	v = rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
				    3 * sizeof(float), m->n_vertices);
	t = rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
				    3 * sizeof(unsigned), m->n_facets);
	if (!v || !t) {
		rtcReleaseGeometry(g);
		goto backend;
	}
	for (size_t i = 0; i < m->n_vertices; i++)
		umb_scene_to_local(s, m->vertices + 3 * i, v + 3 * i);
	for (size_t k = 0; k < 3 * m->n_facets; k++)
		t[k] = m->indices[k];
	rtcSetGeometryBuildQuality(g, RTC_BUILD_QUALITY_HIGH);
	rtcCommitGeometry(g);
	rtcAttachGeometryByID(s->rtc, g, 0);
	rtcReleaseGeometry(g); /* the scene holds the reference now */
	if (s->dev_err.status != UMB_OK)
		goto backend;
	return UMB_OK;
backend:
	return umb_err_set(err, UMB_ERR_BACKEND, "building the ray-casting scene of %zu facets: %s",
			   m->n_facets, s->dev_err.msg[0] ? s->dev_err.msg : "Embree failed");
}

enum umb_status umb_scene_new(const struct umb_mesh *mesh, struct umb_scene **out,
			      struct umb_err *err)
{
	struct umb_scene *s;
	double lo[3], hi[3], half = 0.0;
	enum umb_status st;

	if (!mesh || mesh->n_facets == 0 || mesh->n_vertices == 0)
		return umb_err_set(err, UMB_ERR_INVALID, "cannot build a scene of an empty mesh");
	s = calloc(1, sizeof *s);
	if (!s)
		return umb_err_set(err, UMB_ERR_NOMEM, "out of memory creating a scene");
	s->mesh = mesh;
	umb_mesh_bbox(mesh, lo, hi);
	for (int i = 0; i < 3; i++) {
		s->centre_m[i] = 0.5 * (lo[i] + hi[i]);
		half = fmax(half, 0.5 * (hi[i] - lo[i]));
	}
	s->size_m = umb_mesh_size(mesh);
	s->eps_m = ray_offset(s->size_m, half);
	if (!(s->eps_m > 0.0)) /* a single point: any positive scale will do */
		s->eps_m = 64.0 * FLT_EPSILON * fmax(1.0, fabs(s->centre_m[0]));

	s->device = rtcNewDevice("verbose=0");
	if (!s->device) {
		st = umb_err_set(err, UMB_ERR_BACKEND, "cannot create an Embree device (error %d)",
				 (int)rtcGetDeviceError(NULL));
		free(s);
		return st;
	}
	rtcSetDeviceErrorFunction(s->device, device_error, &s->dev_err);
	s->packet_width = native_packet_width(s->device);
	s->rtc = rtcNewScene(s->device);
	if (!s->rtc) {
		st = umb_err_set(err, UMB_ERR_BACKEND, "cannot create an Embree scene: %s",
				 s->dev_err.msg);
		goto fail;
	}
	rtcSetSceneFlags(s->rtc, RTC_SCENE_FLAG_ROBUST);
	rtcSetSceneBuildQuality(s->rtc, RTC_BUILD_QUALITY_HIGH);
	st = add_geometry(s, err);
	if (st != UMB_OK)
		goto fail;
	rtcCommitScene(s->rtc);
	if (s->dev_err.status != UMB_OK) {
		st = umb_err_set(err, UMB_ERR_BACKEND, "building the ray-casting scene: %s",
				 s->dev_err.msg);
		goto fail;
	}
	*out = s;
	return UMB_OK;
fail:
	umb_scene_free(s);
	return st;
}

void umb_scene_free(struct umb_scene *s)
{
	if (!s)
		return;
	if (s->rtc)
		rtcReleaseScene(s->rtc);
	if (s->device)
		rtcReleaseDevice(s->device);
	free(s);
}

const struct umb_mesh *umb_scene_mesh(const struct umb_scene *s)
{
	return s->mesh;
}

double umb_scene_epsilon(const struct umb_scene *s)
{
	return s->eps_m;
}

double umb_scene_size(const struct umb_scene *s)
{
	return s->size_m;
}

/* Fill an Embree ray from double arguments; 0 if they are unusable. */
static int make_ray(const struct umb_scene *s, const double org[3], const double dir[3],
		    double tnear, double tfar, struct RTCRay *r)
{
	float o[3];
	if (!(tnear >= 0.0) || !(tfar > tnear) || !(umb_v3_dot(dir, dir) > 0.0))
		return 0;
	umb_scene_to_local(s, org, o);
	r->org_x = o[0];
	r->org_y = o[1];
	r->org_z = o[2];
	r->dir_x = (float)dir[0];
	r->dir_y = (float)dir[1];
	r->dir_z = (float)dir[2];
	r->tnear = (float)tnear;
	r->tfar = tfar > FLT_MAX ? INFINITY : (float)tfar;
	r->time = 0.0f;
	r->mask = 0xFFFFFFFFu;
	r->id = 0;
	r->flags = 0;
	return 1;
}

long umb_scene_intersect(const struct umb_scene *s, const double org[3], const double dir[3],
			 double tnear, double tfar, double *t_hit)
{
	struct RTCIntersectContext ctx;
	struct RTCRayHit rh;
	unsigned fp;

	if (!make_ray(s, org, dir, tnear, tfar, &rh.ray))
		return -1;
	rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
	rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
	rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
	rtcInitIntersectContext(&ctx);
	fp = umb_fp_enter();
	rtcIntersect1(s->rtc, &ctx, &rh);
	umb_fp_leave(fp);
	if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID)
		return -1;
	if (t_hit)
		*t_hit = rh.ray.tfar;
	return (long)rh.hit.primID;
}

int umb_scene_occluded(const struct umb_scene *s, const double org[3], const double dir[3],
		       double tnear, double tfar)
{
	struct RTCIntersectContext ctx;
	struct RTCRay r;
	unsigned fp;

	if (!make_ray(s, org, dir, tnear, tfar, &r))
		return 0;
	rtcInitIntersectContext(&ctx);
	fp = umb_fp_enter();
	rtcOccluded1(s->rtc, &ctx, &r);
	umb_fp_leave(fp);
	return r.tfar < 0.0f;
}
