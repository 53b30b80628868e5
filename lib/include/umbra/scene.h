/* Umbra: ray-casting scene of a mesh (Embree 3, hidden behind lib/prep/embree_internal.h).
 *
 * The scene is built once (RTC_SCENE_FLAG_ROBUST) and is then read-only and
 * thread-safe: any number of threads may cast rays into it at once.
 */
#ifndef UMBRA_SCENE_H
#define UMBRA_SCENE_H

#include <stddef.h>
#include <stdint.h>

#include "umbra/mesh.h"
#include "umbra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

struct umb_scene;

/* Build the scene of mesh (which must outlive the scene).  The ray offset
 * used to leave a surface is derived from the model size (umb_mesh_size). */
enum umb_status umb_scene_new(const struct umb_mesh *mesh, struct umb_scene **out,
			      struct umb_err *err);
void umb_scene_free(struct umb_scene *scene);

const struct umb_mesh *umb_scene_mesh(const struct umb_scene *scene);

/* Distance (m) by which ray origins are moved off a surface: a few 1e-6 of
 * the bounding-box diagonal plus the float precision of the coordinates
 * (see lib/prep/scene.c). */
double umb_scene_epsilon(const struct umb_scene *scene);

/* Bounding-box diagonal of the scene's mesh (m). */
double umb_scene_size(const struct umb_scene *scene);

/* org: ray origin (m, body frame); dir: direction (body frame, need not be
 * unit: t counts lengths of dir); tnear >= 0, tfar > tnear (INFINITY allowed).
 * Both functions are thread-safe and return "no hit" for unusable arguments.
 *
 * Closest hit along org + t dir, t in (tnear, tfar).  Returns the facet index
 * or -1 if nothing is hit; *t_hit gets the distance (may be NULL). */
long umb_scene_intersect(const struct umb_scene *scene, const double org[3],
			 const double dir[3], double tnear, double tfar, double *t_hit);

/* Non-zero if anything lies along org + t dir, t in (tnear, tfar). */
int umb_scene_occluded(const struct umb_scene *scene, const double org[3],
		       const double dir[3], double tnear, double tfar);

#ifdef __cplusplus
}
#endif

#endif
