/* Off-screen GL back end: an OSMesa core-profile context drawing into a
 * buffer we own.  OSMesa exports its own gl* symbols; the drawing module
 * never links them, it gets them through umb_osmesa_get_proc(). */
#include "osmesa.h"

#include <stdlib.h>

#include <GL/osmesa.h>

/* Mesa's largest framebuffer side (MAX_WIDTH / MAX_HEIGHT in Mesa). */
#define OSM_MAX_SIDE 16384

struct umb_osmesa {
	OSMesaContext ctx;
	unsigned char *buf;
	int width, height;
};

enum umb_status umb_osmesa_new(int width, int height, struct umb_osmesa **out,
			       struct umb_err *err)
{
	static const int attribs[] = {
		OSMESA_FORMAT, OSMESA_RGBA,
		OSMESA_DEPTH_BITS, 24,
		OSMESA_STENCIL_BITS, 0,
		OSMESA_ACCUM_BITS, 0,
		OSMESA_PROFILE, OSMESA_CORE_PROFILE,
		OSMESA_CONTEXT_MAJOR_VERSION, 3,
		OSMESA_CONTEXT_MINOR_VERSION, 3,
		0,
	};
	struct umb_osmesa *o;
	if (width < 1 || height < 1 || width > OSM_MAX_SIDE || height > OSM_MAX_SIDE)
		return umb_err_set(err, UMB_ERR_INVALID,
				   "off-screen framebuffer %dx%d outside 1..%d per side", width,
				   height, OSM_MAX_SIDE);
	o = calloc(1, sizeof *o);
	if (!o)
		return umb_err_set(err, UMB_ERR_NOMEM, "OSMesa: out of memory");
	o->buf = malloc((size_t)width * (size_t)height * 4);
	if (!o->buf) {
		free(o);
		return umb_err_set(err, UMB_ERR_NOMEM, "OSMesa: no memory for a %dx%d framebuffer",
				   width, height);
	}
	o->width = width;
	o->height = height;
	o->ctx = OSMesaCreateContextAttribs(attribs, NULL);
	if (!o->ctx) {
		umb_osmesa_free(o);
		return umb_err_set(err, UMB_ERR_BACKEND,
				   "OSMesa: cannot create a GL 3.3 core-profile context");
	}
	if (!OSMesaMakeCurrent(o->ctx, o->buf, GL_UNSIGNED_BYTE, width, height)) {
		umb_osmesa_free(o);
		return umb_err_set(err, UMB_ERR_BACKEND, "OSMesa: cannot make the context current");
	}
	*out = o;
	return UMB_OK;
}

void umb_osmesa_free(struct umb_osmesa *o)
{
	if (!o)
		return;
	if (o->ctx) {
		if (OSMesaGetCurrentContext() == o->ctx)
			OSMesaMakeCurrent(NULL, NULL, GL_UNSIGNED_BYTE, 0, 0);
		OSMesaDestroyContext(o->ctx);
	}
	free(o->buf);
	free(o);
}

void *umb_osmesa_get_proc(const char *name)
{
	/* OSMESAproc is a function pointer; POSIX guarantees the round trip via void *. */
	OSMESAproc p = OSMesaGetProcAddress(name);
	void *v;
	_Static_assert(sizeof p == sizeof v, "function and object pointers differ in size");
	__builtin_memcpy(&v, &p, sizeof v);
	return v;
}
