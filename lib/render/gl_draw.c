/* The GL 3.3 core drawing module: one program, a few VAOs, flat facet colours.
 *
 * Facets are drawn as non-indexed triangles (three vertices per facet) so
 * that every facet carries its own colour; the colour is a `flat` varying,
 * hence a pixel inside a facet has exactly the facet's colour.  Positions are
 * stored relative to the mesh's bounding-box centre (float precision), and
 * that offset is folded into the matrix. */
#include "gl_draw.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { ATTR_POS = 0, ATTR_NORMAL = 1, ATTR_COLOR = 2, ATTR_FLAG = 3 };

/* Feature edge threshold: dihedral angle above which an edge is drawn. */
#define CREASE_COS 0.9063077870366499 /* cos 25 deg */

/* A manifold edge between two facets, kept for view-dependent silhouettes. */
struct gl_edge2 {
	float a[3], b[3];
	float n1[3], n2[3];
};

struct umb_gl {
	struct umb_gl_fns f;
	int wide_lines;          /* context accepts glLineWidth > 1 */
	float max_line_width;
	GLuint prog;
	GLint u_mvp, u_view, u_mode, u_override, u_highlight, u_arrow_len;

	GLuint vao_tri, vbo_tri, vbo_color, vbo_flag;
	GLuint vao_edge, vbo_edge;   /* feature edges (creases, boundaries, non-manifold) */
	GLuint vao_arrow, vbo_arrow; /* normal arrows: base + len * offset */
	GLuint vao_sil, vbo_sil;     /* silhouettes, rebuilt per draw */
	GLuint vao_triad, vbo_triad;

	size_t n_facets;
	size_t n_edge_verts, n_arrow_verts, n_arrow_thin_verts;
	double origin[3];            /* bbox centre: GPU positions are relative to it */
	double radius_m;             /* bounding-sphere radius about origin */
	struct gl_edge2 *edges2;     /* manifold smooth edges (silhouette candidates) */
	size_t n_edges2;
	float *sil_buf;              /* [6 n_edges2] scratch */
	size_t sil_cap;
	uint8_t highlight_rgb[3];
};

/* ---- small maths ------------------------------------------------------- */

static void normalize3(double v[3])
{
	double n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
	if (n > 0)
		for (int i = 0; i < 3; i++)
			v[i] /= n;
}

static double dot3(const double a[3], const double b[3])
{
	return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross3(const double a[3], const double b[3], double c[3])
{
	c[0] = a[1] * b[2] - a[2] * b[1];
	c[1] = a[2] * b[0] - a[0] * b[2];
	c[2] = a[0] * b[1] - a[1] * b[0];
}

/* Camera basis: right, up, back (towards the eye). */
static void camera_basis(const struct umb_gl_camera *cam, double r[3], double u[3], double z[3])
{
	for (int i = 0; i < 3; i++) {
		z[i] = cam->eye_dir[i];
		u[i] = cam->up[i];
	}
	normalize3(z);
	double d = dot3(u, z);
	for (int i = 0; i < 3; i++)
		u[i] -= d * z[i];
	normalize3(u);
	cross3(u, z, r);
}

void umb_gl_camera_matrix(const struct umb_gl_camera *cam, double aspect, double m[16])
{
	double r[3], u[3], z[3];
	double zoom = cam->zoom > 0 ? cam->zoom : 1.0;
	double R = cam->radius_m > 0 ? cam->radius_m : 1.0;
	camera_basis(cam, r, u, z);
	if (!(aspect > 0))
		aspect = 1.0;
	memset(m, 0, 16 * sizeof *m);
	if (!cam->perspective) {
		double hh = R / zoom, hw = hh * aspect;
		if (aspect < 1) {
			hw = R / zoom;
			hh = hw / aspect;
		}
		double dz = 1.05 * R;
		/* rows: clip = (r.(p-t)/hw, u.(p-t)/hh, -z.(p-t)/dz, 1); column-major storage */
		for (int i = 0; i < 3; i++) {
			m[4 * i + 0] = r[i] / hw;
			m[4 * i + 1] = u[i] / hh;
			m[4 * i + 2] = -z[i] / dz;
		}
		m[12] = -dot3(r, cam->target) / hw;
		m[13] = -dot3(u, cam->target) / hh;
		m[14] = dot3(z, cam->target) / dz;
		m[15] = 1.0;
		return;
	}
	double fov = cam->fov_rad > 0.01 && cam->fov_rad < 3.0 ? cam->fov_rad : 0.6;
	double half = fov / 2, dist = R / sin(half) / zoom;
	if (aspect < 1)
		dist /= aspect;
	double eye[3];
	for (int i = 0; i < 3; i++)
		eye[i] = cam->target[i] + dist * z[i];
	double n = dist - 1.05 * R, fa = dist + 1.05 * R;
	if (n < 1e-3 * R)
		n = 1e-3 * R;
	double fy = 1.0 / tan(half), fx = fy / aspect;
	/* view: (r.(p-e), u.(p-e), z.(p-e)); projection standard GL */
	double a = (fa + n) / (n - fa), b = 2 * fa * n / (n - fa);
	for (int i = 0; i < 3; i++) {
		m[4 * i + 0] = fx * r[i];
		m[4 * i + 1] = fy * u[i];
		m[4 * i + 2] = a * z[i];
		m[4 * i + 3] = -z[i];
	}
	m[12] = -fx * dot3(r, eye);
	m[13] = -fy * dot3(u, eye);
	m[14] = -a * dot3(z, eye) + b;
	m[15] = dot3(z, eye);
}

int umb_gl_project(const struct umb_gl_camera *cam, int w, int h, const double p[3], double px[2])
{
	double m[16], c[4];
	umb_gl_camera_matrix(cam, h > 0 ? (double)w / h : 1.0, m);
	for (int i = 0; i < 4; i++)
		c[i] = m[i] * p[0] + m[4 + i] * p[1] + m[8 + i] * p[2] + m[12 + i];
	if (!(c[3] > 0))
		return 0;
	px[0] = (c[0] / c[3] + 1) * 0.5 * w;
	px[1] = (1 - c[1] / c[3]) * 0.5 * h;
	return 1;
}

static double mesh_radius(const struct umb_mesh *mesh, const double c[3])
{
	double r2 = 0;
	for (size_t i = 0; i < mesh->n_vertices; i++) {
		const double *v = mesh->vertices + 3 * i;
		double d[3] = { v[0] - c[0], v[1] - c[1], v[2] - c[2] };
		double s = dot3(d, d);
		if (s > r2)
			r2 = s;
	}
	return r2 > 0 ? sqrt(r2) : 1.0;
}

void umb_gl_camera_fit(struct umb_gl_camera *cam, const struct umb_mesh *mesh,
		       const double eye_dir[3], const double up[3])
{
	double lo[3], hi[3];
	memset(cam, 0, sizeof *cam);
	umb_mesh_bbox(mesh, lo, hi);
	for (int i = 0; i < 3; i++) {
		cam->target[i] = 0.5 * (lo[i] + hi[i]);
		cam->eye_dir[i] = eye_dir[i];
	}
	normalize3(cam->eye_dir);
	cam->radius_m = mesh_radius(mesh, cam->target);
	cam->zoom = 1.0;
	cam->fov_rad = 0.6;
	double hint[3] = { 0, 0, 1 };
	if (up)
		memcpy(hint, up, sizeof hint);
	else if (fabs(cam->eye_dir[2]) > 0.99)
		hint[1] = 1, hint[2] = 0;
	double d = dot3(hint, cam->eye_dir);
	if (fabs(d) > 0.999 * sqrt(dot3(hint, hint))) {
		/* hint parallel to the view: any perpendicular will do */
		hint[0] = fabs(cam->eye_dir[0]) < 0.9 ? 1 : 0;
		hint[1] = fabs(cam->eye_dir[0]) < 0.9 ? 0 : 1;
		hint[2] = 0;
		d = dot3(hint, cam->eye_dir);
	}
	for (int i = 0; i < 3; i++)
		cam->up[i] = hint[i] - d * cam->eye_dir[i];
	normalize3(cam->up);
}

/* ---- colours ----------------------------------------------------------- */

void umb_gl_illum_color(enum umb_facet_class cls, double f, uint8_t rgb[3])
{
	static const uint8_t lit[3] = { UMB_GL_RGB_LIT };
	static const uint8_t sh[3] = { UMB_GL_RGB_SHADOWED };
	static const uint8_t back[3] = { UMB_GL_RGB_BACK };
	if (cls == UMB_FACET_BACK) {
		memcpy(rgb, back, 3);
		return;
	}
	if (cls == UMB_FACET_SHADOWED || !(f > 0))
		f = 0;
	if (f > 1)
		f = 1;
	for (int i = 0; i < 3; i++)
		rgb[i] = (uint8_t)lround(sh[i] + f * (lit[i] - sh[i]));
}

/* -1 red, 0 grey, +1 blue; the shader repeats this formula. */
void umb_gl_ndotv_color(double t, uint8_t rgb[3])
{
	static const double neg[3] = { 0.84, 0.15, 0.16 }, mid[3] = { 0.86, 0.86, 0.86 },
			    pos[3] = { 0.13, 0.40, 0.75 };
	if (!(t >= -1))
		t = -1;
	if (t > 1)
		t = 1;
	const double *e = t < 0 ? neg : pos;
	double s = fabs(t);
	for (int i = 0; i < 3; i++)
		rgb[i] = (uint8_t)lround(255.0 * (mid[i] + s * (e[i] - mid[i])));
}

void umb_gl_style_default(struct umb_gl_style *s)
{
	memset(s, 0, sizeof *s);
	s->mode = UMB_GL_MODE_COLORS;
	s->edges = 1;
	s->edge_rgb[0] = s->edge_rgb[1] = s->edge_rgb[2] = 40;
	s->normal_rgb[0] = 20, s->normal_rgb[1] = 20, s->normal_rgb[2] = 20;
	s->triad = 1;
	s->line_width_px = 1;
	s->background[0] = s->background[1] = s->background[2] = s->background[3] = 255;
}

void umb_gl_grid_cell(int width, int height, int cols, int rows, int k, int vp[4])
{
	int c = k % cols, r = k / cols;
	int x0 = width * c / cols, x1 = width * (c + 1) / cols;
	int y0 = height * r / rows, y1 = height * (r + 1) / rows; /* from the top */
	vp[0] = x0;
	vp[1] = height - y1;
	vp[2] = x1 - x0;
	vp[3] = y1 - y0;
}

/* ---- shaders ----------------------------------------------------------- */

static const char *const vs_src =
	"#version 330 core\n"
	"layout(location = 0) in vec3 a_pos;\n"
	"layout(location = 1) in vec3 a_normal;\n"
	"layout(location = 2) in vec4 a_color;\n"
	"layout(location = 3) in float a_flag;\n"
	"uniform mat4 u_mvp;\n"
	"uniform vec3 u_view;\n"
	"uniform int u_mode;\n"
	"uniform vec4 u_override;\n"
	"uniform vec4 u_highlight;\n"
	"uniform float u_arrow_len;\n"
	"flat out vec4 v_color;\n"
	"vec3 ndotv_map(float t) {\n"
	"  vec3 mid = vec3(0.86, 0.86, 0.86);\n"
	"  vec3 e = t < 0.0 ? vec3(0.84, 0.15, 0.16) : vec3(0.13, 0.40, 0.75);\n"
	"  return mid + clamp(abs(t), 0.0, 1.0) * (e - mid);\n"
	"}\n"
	"void main() {\n"
	"  gl_Position = u_mvp * vec4(a_pos + u_arrow_len * a_normal, 1.0);\n"
	"  vec4 c = a_color;\n"
	"  float nv = dot(a_normal, u_view);\n"
	"  if (u_mode == 1) c = vec4(c.rgb * (0.35 + 0.65 * abs(nv)), c.a);\n"
	"  else if (u_mode == 2) c = vec4(ndotv_map(nv), 1.0);\n"
	"  if (u_mode != 3 && a_flag > 0.5) c = u_highlight;\n"
	"  if (u_mode == 3) {\n"
	"    int id = gl_VertexID / 3 + 1;\n"
	"    c = vec4(float(id & 255), float((id >> 8) & 255), float((id >> 16) & 255), 255.0) / 255.0;\n"
	"  }\n"
	"  if (u_override.a >= 0.0) c = u_override;\n"
	"  v_color = c;\n"
	"}\n";

static const char *const fs_src =
	"#version 330 core\n"
	"flat in vec4 v_color;\n"
	"out vec4 o_color;\n"
	"void main() { o_color = v_color; }\n";

static enum umb_status compile(struct umb_gl *gl, GLenum type, const char *src, GLuint *out,
			       struct umb_err *err)
{
	GLuint s = gl->f.CreateShader(type);
	GLint ok = 0;
	gl->f.ShaderSource(s, 1, &src, NULL);
	gl->f.CompileShader(s);
	gl->f.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
	if (!ok) {
		char log[400] = "";
		gl->f.GetShaderInfoLog(s, sizeof log, NULL, log);
		gl->f.DeleteShader(s);
		return umb_err_set(err, UMB_ERR_BACKEND, "GL: %s shader does not compile: %s",
				   type == GL_VERTEX_SHADER ? "vertex" : "fragment", log);
	}
	*out = s;
	return UMB_OK;
}

static enum umb_status build_program(struct umb_gl *gl, struct umb_err *err)
{
	GLuint vs = 0, fs = 0;
	GLint ok = 0;
	enum umb_status st = compile(gl, GL_VERTEX_SHADER, vs_src, &vs, err);
	if (st)
		return st;
	st = compile(gl, GL_FRAGMENT_SHADER, fs_src, &fs, err);
	if (st) {
		gl->f.DeleteShader(vs);
		return st;
	}
	gl->prog = gl->f.CreateProgram();
	gl->f.AttachShader(gl->prog, vs);
	gl->f.AttachShader(gl->prog, fs);
	gl->f.LinkProgram(gl->prog);
	gl->f.DeleteShader(vs);
	gl->f.DeleteShader(fs);
	gl->f.GetProgramiv(gl->prog, GL_LINK_STATUS, &ok);
	if (!ok) {
		char log[400] = "";
		gl->f.GetProgramInfoLog(gl->prog, sizeof log, NULL, log);
		return umb_err_set(err, UMB_ERR_BACKEND, "GL: program does not link: %s", log);
	}
	gl->u_mvp = gl->f.GetUniformLocation(gl->prog, "u_mvp");
	gl->u_view = gl->f.GetUniformLocation(gl->prog, "u_view");
	gl->u_mode = gl->f.GetUniformLocation(gl->prog, "u_mode");
	gl->u_override = gl->f.GetUniformLocation(gl->prog, "u_override");
	gl->u_highlight = gl->f.GetUniformLocation(gl->prog, "u_highlight");
	gl->u_arrow_len = gl->f.GetUniformLocation(gl->prog, "u_arrow_len");
	return UMB_OK;
}

/* ---- object lifetime --------------------------------------------------- */

static enum umb_status gl_check(struct umb_gl *gl, const char *what, struct umb_err *err)
{
	GLenum e = gl->f.GetError(), first = e;
	int guard = 0;
	while (e != GL_NO_ERROR && guard++ < 16)
		e = gl->f.GetError();
	if (first != GL_NO_ERROR)
		return umb_err_set(err, UMB_ERR_BACKEND, "GL error 0x%04x in %s", (unsigned)first, what);
	return UMB_OK;
}

enum umb_status umb_gl_new(umb_gl_get_proc_fn get_proc, struct umb_gl **out, struct umb_err *err)
{
	struct umb_gl *gl;
	enum umb_status st;
	if (!get_proc || !out)
		return umb_err_set(err, UMB_ERR_INVALID, "umb_gl_new: NULL loader or output");
	gl = calloc(1, sizeof *gl);
	if (!gl)
		return umb_err_set(err, UMB_ERR_NOMEM, "umb_gl_new: out of memory");
#define UMB_GL_LOAD(type, name) \
	gl->f.name = (type)get_proc("gl" #name); \
	if (!gl->f.name) { \
		free(gl); \
		return umb_err_set(err, UMB_ERR_BACKEND, "GL: function gl%s not found " \
				   "(is a GL 3.3 core context current?)", #name); \
	}
	UMB_GL_FUNCS(UMB_GL_LOAD)
#undef UMB_GL_LOAD
	const GLubyte *ver = gl->f.GetString(GL_VERSION);
	if (!ver) {
		free(gl);
		return umb_err_set(err, UMB_ERR_BACKEND, "GL: no current context (glGetString failed)");
	}
	GLint major = 0, flags = 0;
	gl->f.GetIntegerv(GL_MAJOR_VERSION, &major);
	if (major < 3) {
		free(gl);
		return umb_err_set(err, UMB_ERR_BACKEND, "GL: version %s, need 3.3 core", (const char *)ver);
	}
	gl->f.GetIntegerv(GL_CONTEXT_FLAGS, &flags);
	float range[2] = { 1, 1 };
	gl->f.GetFloatv(GL_ALIASED_LINE_WIDTH_RANGE, range);
	gl->wide_lines = !(flags & GL_CONTEXT_FLAG_FORWARD_COMPATIBLE_BIT) && range[1] > 1;
	gl->max_line_width = range[1];
	gl->f.GetError(); /* a core context may not know a query above */
	gl->highlight_rgb[0] = 230, gl->highlight_rgb[1] = 0, gl->highlight_rgb[2] = 230;
	st = build_program(gl, err);
	if (st)
		goto fail;
	gl->f.GenVertexArrays(1, &gl->vao_tri);
	gl->f.GenVertexArrays(1, &gl->vao_edge);
	gl->f.GenVertexArrays(1, &gl->vao_arrow);
	gl->f.GenVertexArrays(1, &gl->vao_sil);
	gl->f.GenVertexArrays(1, &gl->vao_triad);
	GLuint bufs[7];
	gl->f.GenBuffers(7, bufs);
	gl->vbo_tri = bufs[0], gl->vbo_color = bufs[1], gl->vbo_flag = bufs[2];
	gl->vbo_edge = bufs[3], gl->vbo_arrow = bufs[4], gl->vbo_sil = bufs[5];
	gl->vbo_triad = bufs[6];

	/* Triad: three unit axes with their colours (X red, Y green, Z blue, darkened). */
	static const float triad[6][7] = {
		{ 0, 0, 0, 0.75f, 0.08f, 0.08f, 1 }, { 1, 0, 0, 0.75f, 0.08f, 0.08f, 1 },
		{ 0, 0, 0, 0.05f, 0.55f, 0.10f, 1 }, { 0, 1, 0, 0.05f, 0.55f, 0.10f, 1 },
		{ 0, 0, 0, 0.10f, 0.25f, 0.80f, 1 }, { 0, 0, 1, 0.10f, 0.25f, 0.80f, 1 },
	};
	gl->f.BindVertexArray(gl->vao_triad);
	gl->f.BindBuffer(GL_ARRAY_BUFFER, gl->vbo_triad);
	gl->f.BufferData(GL_ARRAY_BUFFER, sizeof triad, triad, GL_STATIC_DRAW);
	gl->f.VertexAttribPointer(ATTR_POS, 3, GL_FLOAT, GL_FALSE, 7 * sizeof(float), (void *)0);
	gl->f.EnableVertexAttribArray(ATTR_POS);
	gl->f.VertexAttribPointer(ATTR_COLOR, 4, GL_FLOAT, GL_FALSE, 7 * sizeof(float),
				  (void *)(3 * sizeof(float)));
	gl->f.EnableVertexAttribArray(ATTR_COLOR);
	gl->f.BindVertexArray(0);
	st = gl_check(gl, "umb_gl_new", err);
	if (st)
		goto fail;
	*out = gl;
	return UMB_OK;
fail:
	umb_gl_free(gl);
	return st;
}

void umb_gl_free(struct umb_gl *gl)
{
	if (!gl)
		return;
	if (gl->prog)
		gl->f.DeleteProgram(gl->prog);
	GLuint vaos[5] = { gl->vao_tri, gl->vao_edge, gl->vao_arrow, gl->vao_sil, gl->vao_triad };
	GLuint bufs[7] = { gl->vbo_tri, gl->vbo_color, gl->vbo_flag, gl->vbo_edge,
			   gl->vbo_arrow, gl->vbo_sil, gl->vbo_triad };
	if (gl->f.DeleteVertexArrays)
		gl->f.DeleteVertexArrays(5, vaos);
	if (gl->f.DeleteBuffers)
		gl->f.DeleteBuffers(7, bufs);
	free(gl->edges2);
	free(gl->sil_buf);
	free(gl);
}

const char *umb_gl_renderer(const struct umb_gl *gl)
{
	return (const char *)gl->f.GetString(GL_RENDERER);
}

const char *umb_gl_version(const struct umb_gl *gl)
{
	return (const char *)gl->f.GetString(GL_VERSION);
}

/* ---- mesh upload ------------------------------------------------------- */

struct edge_rec {
	uint32_t a, b;  /* welded vertex ids, a < b */
	uint32_t facet;
	uint32_t va, vb; /* original vertex indices */
};

static int cmp_edge(const void *pa, const void *pb)
{
	const struct edge_rec *x = pa, *y = pb;
	if (x->a != y->a)
		return x->a < y->a ? -1 : 1;
	if (x->b != y->b)
		return x->b < y->b ? -1 : 1;
	return x->facet < y->facet ? -1 : x->facet > y->facet;
}

/* qsort context-free comparison of vertex indices by position needs the
 * array; carry it in the records instead. */
struct vert_rec {
	double p[3];
	uint32_t idx;
};

static int cmp_vert(const void *pa, const void *pb)
{
	const struct vert_rec *x = pa, *y = pb;
	for (int i = 0; i < 3; i++)
		if (x->p[i] != y->p[i])
			return x->p[i] < y->p[i] ? -1 : 1;
	return x->idx < y->idx ? -1 : x->idx > y->idx;
}

static void put3f(float *dst, const double *p, const double *o)
{
	for (int i = 0; i < 3; i++)
		dst[i] = (float)(p[i] - o[i]);
}

/* Welds coincident vertices, then classifies edges: boundary, non-manifold
 * and creases go to the static edge buffer, smooth manifold edges become
 * silhouette candidates. */
static enum umb_status build_edges(struct umb_gl *gl, const struct umb_mesh *mesh,
				   float **edge_out, size_t *n_edge_verts, struct umb_err *err)
{
	size_t nv = mesh->n_vertices, nf = mesh->n_facets;
	struct vert_rec *vr = malloc(nv * sizeof *vr);
	uint32_t *weld = malloc(nv * sizeof *weld);
	struct edge_rec *er = malloc(3 * nf * sizeof *er);
	float *ev = NULL;
	struct gl_edge2 *e2 = NULL;
	size_t ne = 0, n2 = 0;
	if (!vr || !weld || !er)
		goto nomem;
	for (size_t i = 0; i < nv; i++) {
		memcpy(vr[i].p, mesh->vertices + 3 * i, sizeof vr[i].p);
		vr[i].idx = (uint32_t)i;
	}
	qsort(vr, nv, sizeof *vr, cmp_vert);
	for (size_t i = 0, id = 0; i < nv; i++) {
		if (i > 0 && memcmp(vr[i].p, vr[i - 1].p, sizeof vr[i].p) != 0)
			id = i;
		weld[vr[i].idx] = (uint32_t)id;
	}
	for (size_t k = 0; k < nf; k++)
		for (int j = 0; j < 3; j++) {
			uint32_t va = mesh->indices[3 * k + j], vb = mesh->indices[3 * k + (j + 1) % 3];
			uint32_t a = weld[va], b = weld[vb];
			struct edge_rec *r = &er[3 * k + j];
			r->a = a < b ? a : b;
			r->b = a < b ? b : a;
			r->facet = (uint32_t)k;
			r->va = va, r->vb = vb;
		}
	qsort(er, 3 * nf, sizeof *er, cmp_edge);
	ev = malloc(3 * nf * 6 * sizeof *ev);
	e2 = malloc((3 * nf / 2 + 1) * sizeof *e2);
	if (!ev || !e2)
		goto nomem;
	for (size_t i = 0; i < 3 * nf;) {
		size_t j = i + 1;
		while (j < 3 * nf && er[j].a == er[i].a && er[j].b == er[i].b)
			j++;
		const double *pa = mesh->vertices + 3 * er[i].va, *pb = mesh->vertices + 3 * er[i].vb;
		int feature = 1;
		if (er[i].a == er[i].b) {
			feature = 0; /* collapsed edge of a degenerate facet */
		} else if (j - i == 2) {
			const double *n1 = mesh->normals + 3 * er[i].facet;
			const double *n2v = mesh->normals + 3 * er[i + 1].facet;
			if (dot3(n1, n2v) >= CREASE_COS) {
				feature = 0;
				struct gl_edge2 *g = &e2[n2++];
				put3f(g->a, pa, gl->origin);
				put3f(g->b, pb, gl->origin);
				for (int c = 0; c < 3; c++) {
					g->n1[c] = (float)n1[c];
					g->n2[c] = (float)n2v[c];
				}
			}
		}
		if (feature) {
			put3f(ev + 6 * ne, pa, gl->origin);
			put3f(ev + 6 * ne + 3, pb, gl->origin);
			ne++;
		}
		i = j;
	}
	free(vr);
	free(weld);
	free(er);
	free(gl->edges2);
	free(gl->sil_buf);
	gl->edges2 = e2;
	gl->n_edges2 = n2;
	gl->sil_buf = NULL;
	gl->sil_cap = 0;
	*edge_out = ev;
	*n_edge_verts = 2 * ne;
	return UMB_OK;
nomem:
	free(vr);
	free(weld);
	free(er);
	free(ev);
	free(e2);
	return umb_err_set(err, UMB_ERR_NOMEM, "umb_gl_set_mesh: out of memory (%zu facets)", nf);
}

struct arrow_rec {
	uint64_t cell;
	double area;
	uint32_t facet;
};

static int cmp_arrow(const void *pa, const void *pb)
{
	const struct arrow_rec *x = pa, *y = pb;
	if (x->cell != y->cell)
		return x->cell < y->cell ? -1 : 1;
	if (x->area != y->area)
		return x->area > y->area ? -1 : 1;
	return x->facet < y->facet ? -1 : x->facet > y->facet;
}

/* Order of the arrows in the buffer: first one facet per cube of side
 * 0.1 R (the largest; a readable subset), then all the others.  slot[k] is
 * the position of facet k's arrow; returns the size of the subset, or 0 when
 * out of memory (then slot is the identity). */
static size_t arrow_order(const struct umb_mesh *mesh, const double origin[3], double R,
			  size_t *slot)
{
	size_t nf = mesh->n_facets, n_thin = 0, a = 0, b;
	struct arrow_rec *r = malloc(nf * sizeof *r);
	uint8_t *keep = calloc(nf, 1);
	for (size_t k = 0; k < nf; k++)
		slot[k] = k;
	if (!r || !keep) {
		free(r);
		free(keep);
		return 0;
	}
	double cell = 0.1 * R;
	for (size_t k = 0; k < nf; k++) {
		uint64_t key = 0;
		for (int c = 0; c < 3; c++) {
			double q = floor((mesh->centroids[3 * k + c] - origin[c]) / cell) + 1024;
			key = key << 16 | (uint64_t)(q < 0 ? 0 : q > 65535 ? 65535 : q);
		}
		r[k].cell = key;
		r[k].area = mesh->areas[k];
		r[k].facet = (uint32_t)k;
	}
	qsort(r, nf, sizeof *r, cmp_arrow);
	for (size_t i = 0; i < nf; i++)
		if (i == 0 || r[i].cell != r[i - 1].cell) {
			keep[r[i].facet] = 1;
			n_thin++;
		}
	b = n_thin;
	for (size_t k = 0; k < nf; k++)
		slot[k] = keep[k] ? a++ : b++;
	free(r);
	free(keep);
	return n_thin;
}

enum umb_status umb_gl_set_mesh(struct umb_gl *gl, const struct umb_mesh *mesh,
				struct umb_err *err)
{
	size_t nf;
	float *tri = NULL, *arrow = NULL, *edges = NULL;
	uint8_t *col = NULL, *flag = NULL;
	size_t n_edge_verts = 0, n_thin = 0, *slot = NULL;
	double lo[3], hi[3];
	enum umb_status st;
	if (!gl || !mesh || mesh->n_facets == 0 || !mesh->normals)
		return umb_err_set(err, UMB_ERR_INVALID, "umb_gl_set_mesh: empty mesh");
	nf = mesh->n_facets;
	if (nf > (size_t)INT32_MAX / 10)
		return umb_err_set(err, UMB_ERR_RANGE, "umb_gl_set_mesh: %zu facets is too many", nf);
	umb_mesh_bbox(mesh, lo, hi);
	for (int i = 0; i < 3; i++)
		gl->origin[i] = 0.5 * (lo[i] + hi[i]);
	gl->radius_m = mesh_radius(mesh, gl->origin);
	tri = malloc(nf * 18 * sizeof *tri);
	arrow = malloc(nf * 10 * 6 * sizeof *arrow);
	slot = malloc(nf * sizeof *slot);
	col = malloc(nf * 12);
	flag = calloc(nf * 3, 1);
	if (!tri || !arrow || !col || !flag || !slot) {
		st = umb_err_set(err, UMB_ERR_NOMEM, "umb_gl_set_mesh: out of memory (%zu facets)", nf);
		goto done;
	}
	n_thin = arrow_order(mesh, gl->origin, gl->radius_m, slot);
	for (size_t k = 0; k < nf; k++) {
		const double *n = mesh->normals + 3 * k;
		for (int j = 0; j < 3; j++) {
			float *v = tri + 18 * k + 6 * j;
			put3f(v, mesh->vertices + 3 * mesh->indices[3 * k + j], gl->origin);
			for (int c = 0; c < 3; c++)
				v[3 + c] = (float)n[c];
		}
		memset(col + 12 * k, 200, 12);
		col[12 * k + 3] = col[12 * k + 7] = col[12 * k + 11] = 255;
		/* Arrow of unit length: shaft and two barbs in perpendicular planes;
		 * vertex = base + len * offset (the shader scales the offset). */
		double p1[3], p2[3], ax[3] = { 1, 0, 0 };
		if (fabs(n[0]) > 0.9)
			ax[0] = 0, ax[1] = 1;
		cross3(n, ax, p1);
		normalize3(p1);
		cross3(n, p1, p2);
		const double *c0 = mesh->centroids + 3 * k;
		double off[10][3];
		for (int c = 0; c < 3; c++) {
			double back = 0.72 * n[c];
			off[0][c] = 0;
			off[1][c] = n[c];
			off[2][c] = n[c], off[3][c] = back + 0.14 * p1[c];
			off[4][c] = n[c], off[5][c] = back - 0.14 * p1[c];
			off[6][c] = n[c], off[7][c] = back + 0.14 * p2[c];
			off[8][c] = n[c], off[9][c] = back - 0.14 * p2[c];
		}
		for (int j = 0; j < 10; j++) {
			float *v = arrow + 60 * slot[k] + 6 * j;
			put3f(v, c0, gl->origin);
			for (int c = 0; c < 3; c++)
				v[3 + c] = (float)off[j][c];
		}
	}
	st = build_edges(gl, mesh, &edges, &n_edge_verts, err);
	if (st)
		goto done;

	struct umb_gl_fns *f = &gl->f;
	f->BindVertexArray(gl->vao_tri);
	f->BindBuffer(GL_ARRAY_BUFFER, gl->vbo_tri);
	f->BufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(nf * 18 * sizeof *tri), tri, GL_STATIC_DRAW);
	f->VertexAttribPointer(ATTR_POS, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), (void *)0);
	f->EnableVertexAttribArray(ATTR_POS);
	f->VertexAttribPointer(ATTR_NORMAL, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
			       (void *)(3 * sizeof(float)));
	f->EnableVertexAttribArray(ATTR_NORMAL);
	f->BindBuffer(GL_ARRAY_BUFFER, gl->vbo_color);
	f->BufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(nf * 12), col, GL_DYNAMIC_DRAW);
	f->VertexAttribPointer(ATTR_COLOR, 4, GL_UNSIGNED_BYTE, GL_TRUE, 4, (void *)0);
	f->EnableVertexAttribArray(ATTR_COLOR);
	f->BindBuffer(GL_ARRAY_BUFFER, gl->vbo_flag);
	f->BufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(nf * 3), flag, GL_DYNAMIC_DRAW);
	f->VertexAttribPointer(ATTR_FLAG, 1, GL_UNSIGNED_BYTE, GL_FALSE, 1, (void *)0);
	f->EnableVertexAttribArray(ATTR_FLAG);

	f->BindVertexArray(gl->vao_edge);
	f->BindBuffer(GL_ARRAY_BUFFER, gl->vbo_edge);
	f->BufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(n_edge_verts * 3 * sizeof(float)),
		      n_edge_verts ? (const void *)edges : NULL, GL_STATIC_DRAW);
	f->VertexAttribPointer(ATTR_POS, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), (void *)0);
	f->EnableVertexAttribArray(ATTR_POS);

	f->BindVertexArray(gl->vao_arrow);
	f->BindBuffer(GL_ARRAY_BUFFER, gl->vbo_arrow);
	f->BufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(nf * 60 * sizeof(float)), arrow, GL_STATIC_DRAW);
	f->VertexAttribPointer(ATTR_POS, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), (void *)0);
	f->EnableVertexAttribArray(ATTR_POS);
	f->VertexAttribPointer(ATTR_NORMAL, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
			       (void *)(3 * sizeof(float)));
	f->EnableVertexAttribArray(ATTR_NORMAL);

	f->BindVertexArray(gl->vao_sil);
	f->BindBuffer(GL_ARRAY_BUFFER, gl->vbo_sil);
	f->VertexAttribPointer(ATTR_POS, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), (void *)0);
	f->EnableVertexAttribArray(ATTR_POS);
	f->BindVertexArray(0);
	f->BindBuffer(GL_ARRAY_BUFFER, 0);

	gl->n_facets = nf;
	gl->n_edge_verts = n_edge_verts;
	gl->n_arrow_verts = nf * 10;
	gl->n_arrow_thin_verts = (n_thin ? n_thin : nf) * 10;
	st = gl_check(gl, "umb_gl_set_mesh", err);
done:
	free(tri);
	free(arrow);
	free(col);
	free(flag);
	free(edges);
	free(slot);
	return st;
}

enum umb_status umb_gl_set_facet_colors(struct umb_gl *gl, const uint8_t *rgb, struct umb_err *err)
{
	size_t nf = gl->n_facets;
	uint8_t *col;
	if (!nf || !rgb)
		return umb_err_set(err, UMB_ERR_INVALID, "umb_gl_set_facet_colors: no mesh or colours");
	col = malloc(nf * 12);
	if (!col)
		return umb_err_set(err, UMB_ERR_NOMEM, "umb_gl_set_facet_colors: out of memory");
	for (size_t k = 0; k < nf; k++)
		for (int j = 0; j < 3; j++) {
			memcpy(col + 12 * k + 4 * j, rgb + 3 * k, 3);
			col[12 * k + 4 * j + 3] = 255;
		}
	gl->f.BindBuffer(GL_ARRAY_BUFFER, gl->vbo_color);
	gl->f.BufferSubData(GL_ARRAY_BUFFER, 0, (GLsizeiptr)(nf * 12), col);
	gl->f.BindBuffer(GL_ARRAY_BUFFER, 0);
	free(col);
	return gl_check(gl, "umb_gl_set_facet_colors", err);
}

enum umb_status umb_gl_set_illum(struct umb_gl *gl, const struct umb_illum *il, struct umb_err *err)
{
	uint8_t *rgb;
	enum umb_status st;
	if (!il || il->n_facets != gl->n_facets || !il->cls)
		return umb_err_set(err, UMB_ERR_INVALID,
				   "umb_gl_set_illum: mask has %zu facets, mesh has %zu",
				   il ? il->n_facets : 0, gl->n_facets);
	rgb = malloc(3 * il->n_facets);
	if (!rgb)
		return umb_err_set(err, UMB_ERR_NOMEM, "umb_gl_set_illum: out of memory");
	for (size_t k = 0; k < il->n_facets; k++)
		umb_gl_illum_color((enum umb_facet_class)il->cls[k],
				   il->lit_fraction ? il->lit_fraction[k] : 1.0, rgb + 3 * k);
	st = umb_gl_set_facet_colors(gl, rgb, err);
	free(rgb);
	return st;
}

enum umb_status umb_gl_set_highlight(struct umb_gl *gl, const uint8_t *flags, const uint8_t rgb[3],
				     struct umb_err *err)
{
	size_t nf = gl->n_facets;
	uint8_t *fl;
	if (!nf)
		return umb_err_set(err, UMB_ERR_INVALID, "umb_gl_set_highlight: no mesh");
	fl = calloc(3 * nf, 1);
	if (!fl)
		return umb_err_set(err, UMB_ERR_NOMEM, "umb_gl_set_highlight: out of memory");
	for (size_t k = 0; flags && k < nf; k++)
		fl[3 * k] = fl[3 * k + 1] = fl[3 * k + 2] = flags[k] ? 1 : 0;
	if (rgb)
		memcpy(gl->highlight_rgb, rgb, 3);
	gl->f.BindBuffer(GL_ARRAY_BUFFER, gl->vbo_flag);
	gl->f.BufferSubData(GL_ARRAY_BUFFER, 0, (GLsizeiptr)(3 * nf), fl);
	gl->f.BindBuffer(GL_ARRAY_BUFFER, 0);
	free(fl);
	return gl_check(gl, "umb_gl_set_highlight", err);
}

/* ---- drawing ----------------------------------------------------------- */

void umb_gl_clear(struct umb_gl *gl, const uint8_t rgba[4])
{
	gl->f.Disable(GL_SCISSOR_TEST);
	gl->f.ClearColor(rgba[0] / 255.0f, rgba[1] / 255.0f, rgba[2] / 255.0f, rgba[3] / 255.0f);
	gl->f.ClearDepth(1.0);
	gl->f.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

static void set_mvp(struct umb_gl *gl, const struct umb_gl_camera *cam, double aspect,
		    const double origin[3])
{
	double m[16];
	float mf[16];
	umb_gl_camera_matrix(cam, aspect, m);
	/* fold the translation by origin: M * T(origin) */
	for (int i = 0; i < 4; i++)
		m[12 + i] += m[i] * origin[0] + m[4 + i] * origin[1] + m[8 + i] * origin[2];
	for (int i = 0; i < 16; i++)
		mf[i] = (float)m[i];
	gl->f.UniformMatrix4fv(gl->u_mvp, 1, GL_FALSE, mf);
}

static void set_color(struct umb_gl *gl, GLint loc, const uint8_t rgb[3])
{
	gl->f.Uniform4f(loc, rgb[0] / 255.0f, rgb[1] / 255.0f, rgb[2] / 255.0f, 1.0f);
}

static void line_width(struct umb_gl *gl, double w)
{
	if (!gl->wide_lines)
		return;
	if (w > gl->max_line_width)
		w = gl->max_line_width;
	gl->f.LineWidth(w >= 1 ? (float)w : 1.0f);
}

/* Smooth edges where one side faces the eye and the other does not
 * (orthographic: the sign of n.v changes). */
static size_t build_silhouettes(struct umb_gl *gl, const double view[3])
{
	size_t n = 0;
	if (gl->sil_cap < gl->n_edges2) {
		float *b = realloc(gl->sil_buf, gl->n_edges2 * 6 * sizeof *b);
		if (!b)
			return 0;
		gl->sil_buf = b;
		gl->sil_cap = gl->n_edges2;
	}
	for (size_t i = 0; i < gl->n_edges2; i++) {
		const struct gl_edge2 *e = &gl->edges2[i];
		double d1 = e->n1[0] * view[0] + e->n1[1] * view[1] + e->n1[2] * view[2];
		double d2 = e->n2[0] * view[0] + e->n2[1] * view[1] + e->n2[2] * view[2];
		if ((d1 > 0) != (d2 > 0)) {
			memcpy(gl->sil_buf + 6 * n, e->a, 3 * sizeof(float));
			memcpy(gl->sil_buf + 6 * n + 3, e->b, 3 * sizeof(float));
			n++;
		}
	}
	return n;
}

enum umb_status umb_gl_draw(struct umb_gl *gl, const struct umb_gl_camera *cam,
			    const struct umb_gl_style *style, int x, int y, int w, int h,
			    struct umb_err *err)
{
	struct umb_gl_fns *f = &gl->f;
	double r[3], u[3], view[3];
	if (!gl->n_facets)
		return umb_err_set(err, UMB_ERR_INVALID, "umb_gl_draw: no mesh uploaded");
	if (w <= 0 || h <= 0)
		return umb_err_set(err, UMB_ERR_INVALID, "umb_gl_draw: empty viewport %dx%d", w, h);
	camera_basis(cam, r, u, view);
	double aspect = (double)w / h;

	f->Viewport(x, y, w, h);
	f->Scissor(x, y, w, h);
	f->Enable(GL_SCISSOR_TEST);
	f->Clear(GL_DEPTH_BUFFER_BIT);
	f->Enable(GL_DEPTH_TEST);
	f->DepthFunc(GL_LEQUAL);
	f->DepthMask(GL_TRUE);
	f->Disable(GL_CULL_FACE);
	f->Disable(GL_BLEND);
	f->Disable(GL_MULTISAMPLE);
	f->PolygonMode(GL_FRONT_AND_BACK, GL_FILL);
	f->UseProgram(gl->prog);
	set_mvp(gl, cam, aspect, gl->origin);
	f->Uniform3f(gl->u_view, (float)view[0], (float)view[1], (float)view[2]);
	f->Uniform1i(gl->u_mode, (int)style->mode);
	f->Uniform4f(gl->u_override, 0, 0, 0, -1);
	set_color(gl, gl->u_highlight, gl->highlight_rgb);
	f->Uniform1f(gl->u_arrow_len, 0.0f);

	/* facets, pushed back a little so that lines on them win the depth test */
	f->Enable(GL_POLYGON_OFFSET_FILL);
	f->PolygonOffset(1.0f, 1.0f);
	f->BindVertexArray(gl->vao_tri);
	f->DrawArrays(GL_TRIANGLES, 0, (GLsizei)(3 * gl->n_facets));
	f->Disable(GL_POLYGON_OFFSET_FILL);

	if (style->mode != UMB_GL_MODE_FACET_ID) {
		line_width(gl, style->line_width_px);
		set_color(gl, gl->u_override, style->edge_rgb);
		f->VertexAttrib1f(ATTR_FLAG, 0);
		f->VertexAttrib3f(ATTR_NORMAL, 0, 0, 0);
		if (style->edges == 2) {
			f->PolygonMode(GL_FRONT_AND_BACK, GL_LINE);
			f->DrawArrays(GL_TRIANGLES, 0, (GLsizei)(3 * gl->n_facets));
			f->PolygonMode(GL_FRONT_AND_BACK, GL_FILL);
		} else if (style->edges == 1) {
			f->BindVertexArray(gl->vao_edge);
			f->DrawArrays(GL_LINES, 0, (GLsizei)gl->n_edge_verts);
			size_t ns = cam->perspective ? 0 : build_silhouettes(gl, view);
			if (ns) {
				f->BindVertexArray(gl->vao_sil);
				f->BindBuffer(GL_ARRAY_BUFFER, gl->vbo_sil);
				f->BufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(ns * 6 * sizeof(float)),
					      gl->sil_buf, GL_STREAM_DRAW);
				f->DrawArrays(GL_LINES, 0, (GLsizei)(2 * ns));
				f->BindBuffer(GL_ARRAY_BUFFER, 0);
			}
		}
		if (style->normals) {
			double len = style->normal_length_m > 0 ? style->normal_length_m
								: 0.08 * gl->radius_m;
			set_color(gl, gl->u_override, style->normal_rgb);
			f->Uniform1f(gl->u_arrow_len, (float)len);
			f->BindVertexArray(gl->vao_arrow);
			f->DrawArrays(GL_LINES, 0, (GLsizei)(style->normals == 2 ? gl->n_arrow_verts
									 : gl->n_arrow_thin_verts));
			f->Uniform1f(gl->u_arrow_len, 0.0f);
		}
		if (style->triad) {
			int vp[4];
			struct umb_gl_camera tc;
			umb_gl_triad_layout(cam, style, x, y, w, h, vp, &tc);
			f->Viewport(vp[0], vp[1], vp[2], vp[3]);
			f->Disable(GL_DEPTH_TEST);
			line_width(gl, 2 * style->line_width_px);
			static const double zero[3] = { 0, 0, 0 };
			set_mvp(gl, &tc, 1.0, zero);
			f->Uniform1i(gl->u_mode, 0);
			f->Uniform4f(gl->u_override, 0, 0, 0, -1);
			f->BindVertexArray(gl->vao_triad);
			f->DrawArrays(GL_LINES, 0, 6);
			f->Enable(GL_DEPTH_TEST);
		}
		line_width(gl, 1);
	}
	f->BindVertexArray(0);
	f->UseProgram(0);
	f->Disable(GL_SCISSOR_TEST);
	f->Viewport(x, y, w, h);
	return gl_check(gl, "umb_gl_draw", err);
}

void umb_gl_triad_layout(const struct umb_gl_camera *cam, const struct umb_gl_style *style,
			 int x, int y, int w, int h, int vp[4], struct umb_gl_camera *tcam)
{
	int s = style->triad_px > 0 ? style->triad_px : (w < h ? w : h) / 5;
	if (s < 24)
		s = 24;
	int pad = s / 8;
	vp[0] = x + pad;
	vp[1] = y + pad;
	vp[2] = s;
	vp[3] = s;
	memset(tcam, 0, sizeof *tcam);
	memcpy(tcam->eye_dir, cam->eye_dir, sizeof tcam->eye_dir);
	memcpy(tcam->up, cam->up, sizeof tcam->up);
	tcam->radius_m = 1.45; /* room for the letters beyond the unit axes */
	tcam->zoom = 1.0;
}

enum umb_status umb_gl_read_rgba(struct umb_gl *gl, int x, int y, int w, int h, uint8_t *rgba,
				 struct umb_err *err)
{
	size_t row = (size_t)w * 4;
	uint8_t *tmp;
	if (w <= 0 || h <= 0 || !rgba)
		return umb_err_set(err, UMB_ERR_INVALID, "umb_gl_read_rgba: empty rectangle %dx%d", w, h);
	tmp = malloc(row * (size_t)h);
	if (!tmp)
		return umb_err_set(err, UMB_ERR_NOMEM, "umb_gl_read_rgba: out of memory");
	gl->f.Finish();
	gl->f.PixelStorei(GL_PACK_ALIGNMENT, 1);
	gl->f.ReadPixels(x, y, w, h, GL_RGBA, GL_UNSIGNED_BYTE, tmp);
	enum umb_status st = gl_check(gl, "glReadPixels", err);
	if (!st)
		for (int j = 0; j < h; j++)
			memcpy(rgba + (size_t)j * row, tmp + (size_t)(h - 1 - j) * row, row);
	free(tmp);
	return st;
}

long umb_gl_pick(struct umb_gl *gl, const struct umb_gl_camera *cam, int x, int y, int w, int h,
		 int px, int py)
{
	struct umb_gl_style st;
	uint8_t rgba[4];
	if (px < 0 || py < 0 || px >= w || py >= h)
		return -1;
	umb_gl_style_default(&st);
	st.mode = UMB_GL_MODE_FACET_ID;
	st.triad = 0;
	gl->f.ClearColor(0, 0, 0, 0);
	gl->f.Scissor(x, y, w, h);
	gl->f.Enable(GL_SCISSOR_TEST);
	gl->f.Clear(GL_COLOR_BUFFER_BIT);
	gl->f.Disable(GL_SCISSOR_TEST);
	if (umb_gl_draw(gl, cam, &st, x, y, w, h, NULL))
		return -1;
	if (umb_gl_read_rgba(gl, x + px, y + (h - 1 - py), 1, 1, rgba, NULL))
		return -1;
	long id = (long)rgba[0] | (long)rgba[1] << 8 | (long)rgba[2] << 16;
	return id == 0 || (size_t)id > gl->n_facets ? -1 : id - 1;
}
