/* Internal: the off-screen GL back end (OSMesa, GL 3.3+ core profile).
 * All OSMesa-specific code lives in osmesa.c. */
#ifndef UMBRA_RENDER_OSMESA_H
#define UMBRA_RENDER_OSMESA_H

#include "umbra/status.h"

struct umb_osmesa;

/* Create a core-profile context with an RGBA8 + 24-bit depth framebuffer of
 * width x height pixels and make it current in the calling thread.
 * Returns UMB_ERR_BACKEND if OSMesa cannot give a 3.3 core context,
 * UMB_ERR_INVALID for a side outside 1..16384. */
enum umb_status umb_osmesa_new(int width, int height, struct umb_osmesa **out,
			       struct umb_err *err);

/* Destroy the context and its framebuffer; accepts NULL. */
void umb_osmesa_free(struct umb_osmesa *ctx);

/* GL entry point loader for umb_gl_new() (OSMesaGetProcAddress). */
void *umb_osmesa_get_proc(const char *name);

#endif
