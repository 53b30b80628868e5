/* Tests of the illumination masks: exact 1 without shadow, plate behind
 * plate (1 - b^2/a^2), convergence, lit centroid of a partial shadow,
 * grazing light on coplanar neighbours, six-direction summary, bad input. */
#include <glib.h>
#include <math.h>
#include <string.h>

#include "testmesh.h"
#include "testutil.h"
#include "umbra/illum.h"
#include "umbra/mesh.h"
#include "umbra/vecmath.h"

struct fixture {
	struct umb_mesh *mesh;
	struct umb_scene *scene;
};

static void fixture_make(struct fixture *fx, const struct tm_build *b)
{
	struct umb_err err = { 0 };
	fx->mesh = tm_mesh(b, NULL, 0);
	if (umb_scene_new(fx->mesh, &fx->scene, &err) != UMB_OK)
		g_error("scene: %s", err.msg);
}

static void fixture_free(struct fixture *fx)
{
	umb_scene_free(fx->scene);
	umb_mesh_free(fx->mesh);
}

static void compute(const struct fixture *fx, const double dir[3], double spacing_m,
		    struct umb_illum *il)
{
	struct umb_err err = { 0 };
	g_assert_cmpint(umb_illum_init(il, fx->mesh->n_facets, &err), ==, UMB_OK);
	if (umb_illum_compute(fx->scene, dir, spacing_m, il, &err) != UMB_OK)
		g_error("illum: %s", err.msg);
}

/* A convex body casts no shadow on itself: every front face must get
 * exactly 1 and exactly its centroid, whatever the direction and spacing. */
static void test_cube_unshadowed(void)
{
	struct tm_build b;
	struct fixture fx;
	double lo[3] = { -0.5, -0.2, 0.1 }, hi[3] = { 0.7, 0.4, 1.3 };
	const double dirs[][3] = { { 1, 0, 0 }, { 0, -1, 0 }, { 1, 2, 3 }, { -0.3, 0.9, -0.1 },
				   { 1, 1e-9, 0 } /* grazing on 4 faces */ };
	const double spacings[] = { 0, 0.05, 0.011 };

	tm_init(&b);
	tm_box(&b, lo, hi, 0);
	fixture_make(&fx, &b);
	tm_clear(&b);
	for (size_t d = 0; d < G_N_ELEMENTS(dirs); d++)
		for (size_t s = 0; s < G_N_ELEMENTS(spacings); s++) {
			struct umb_illum il;
			double u[3] = { 0, 0, 0 };
			compute(&fx, dirs[d], spacings[s], &il);
			umb_v3_normalize(u, dirs[d]);
			for (size_t f = 0; f < fx.mesh->n_facets; f++) {
				double nu = umb_v3_dot(fx.mesh->normals + 3 * f, u);
				if (nu > 0) {
					g_assert_cmpint(il.cls[f], ==, UMB_FACET_LIT);
					g_assert_true(il.lit_fraction[f] == 1.0);
					g_assert_true(memcmp(il.lit_centroid + 3 * f,
							     fx.mesh->centroids + 3 * f,
							     3 * sizeof(double)) == 0);
				} else {
					g_assert_cmpint(il.cls[f], ==, UMB_FACET_BACK);
					g_assert_true(il.lit_fraction[f] == 0.0);
				}
			}
			umb_illum_finish(&il);
		}
	fixture_free(&fx);
}

/* Grazing light over a plate of 32 coplanar triangles sharing edges, along a
 * diagonal (the rays run along shared edges) and along an edge direction:
 * no ray may be stopped by a neighbour, every facet gets exactly 1. */
static void test_grazing_coplanar(void)
{
	struct tm_build b;
	struct fixture fx;
	const double elev[] = { 1e-2, 1e-4, 1e-6 };

	tm_init(&b);
	tm_plate_z(&b, 3.0, -2.0, 1.0, 2.0, 0.0, 1, 4, 0);
	fixture_make(&fx, &b);
	tm_clear(&b);
	for (size_t e = 0; e < G_N_ELEMENTS(elev); e++)
		for (int az = 0; az < 2; az++) {
			double dir[3] = { 1, az ? 1 : 0, sin(elev[e]) }, spacing = 0.02;
			struct umb_illum il;
			compute(&fx, dir, spacing, &il);
			for (size_t f = 0; f < fx.mesh->n_facets; f++)
				g_assert_true(il.lit_fraction[f] == 1.0);
			umb_illum_finish(&il);
		}
	fixture_free(&fx);
}

/* Plate of side b at height h above a parallel plate of side a, source along
 * the normal (or slightly tilted, shadow still inside the back plate). */
struct pp_case {
	double a, b, rot_rad, cx, cy, h, dir[3];
	unsigned n_back; /* back plate cut into n x n quads */
};

static const struct pp_case pp_cases[] = {
	{ 2.0, 1.0, 0.0, 0.0, 0.0, 0.5, { 0, 0, 1 }, 1 },           /* edges aligned with the grid */
	{ 2.0, 1.0, 0.5236, 0.13, -0.21, 0.5, { 0, 0, 1 }, 1 },     /* rotated 30 deg, off centre */
	{ 3.0, 1.5, 0.1745, 0.2, 0.1, 0.5, { 0.1, 0.05, 1 }, 1 },   /* tilted source */
	{ 2.0, 1.0, 0.0, 0.0, 0.0, 0.5, { 0, 0, 1 }, 4 },           /* back plate of 32 facets */
	{ 2.0, 1.4, 0.3, 0.01, 0.02, 0.3, { 0, 0, 1 }, 2 },         /* b^2/a^2 ~ 1/2 */
};

/* Area-weighted lit fraction of the back plate; *front_exact set if every
 * front-plate facet got exactly 1. */
static double pp_fraction(const struct pp_case *c, double spacing_per_size, size_t *rays,
			  int *front_exact)
{
	struct tm_build b;
	struct fixture fx;
	struct umb_illum il;
	size_t n_back;
	double num = 0, den = 0;

	tm_init(&b);
	tm_plate_z(&b, 0, 0, 0, c->a, 0, 1, c->n_back, 0);
	n_back = b.ix->len / 3;
	tm_plate_z(&b, c->cx, c->cy, c->h, c->b, c->rot_rad, 1, 1, 0);
	fixture_make(&fx, &b);
	tm_clear(&b);
	compute(&fx, c->dir, spacing_per_size > 0 ? umb_scene_size(fx.scene) / spacing_per_size : 0,
		&il);
	for (size_t f = 0; f < n_back; f++) {
		num += fx.mesh->areas[f] * il.lit_fraction[f];
		den += fx.mesh->areas[f];
	}
	*front_exact = 1;
	for (size_t f = n_back; f < fx.mesh->n_facets; f++)
		*front_exact &= il.lit_fraction[f] == 1.0;
	*rays = il.rays;
	umb_illum_finish(&il);
	fixture_free(&fx);
	return num / den;
}

/* Known answer (geometry): the back plate's lit fraction is 1 - b^2/a^2.
 * Tolerance 0.5 % (relative) at the default spacing: the accuracy the issue
 * asks of the masks; the sampling error bound is in lib/prep/illum.c. */
static void test_plate_behind_plate(void)
{
	double worst = 0;
	for (size_t i = 0; i < G_N_ELEMENTS(pp_cases); i++) {
		const struct pp_case *c = &pp_cases[i];
		double ok = 1 - c->b * c->b / (c->a * c->a);
		size_t rays;
		int front_exact;
		double f = pp_fraction(c, 0, &rays, &front_exact);
		g_test_message("plate-behind-plate case %zu: lit fraction %.6f, expected %.6f, "
			       "rel err %.2e, %zu rays", i, f, ok, (f - ok) / ok, rays);
		umb_assert_rel(f, ok, 5e-3, "back plate lit fraction 1 - b^2/a^2");
		g_assert_true(front_exact);
		worst = fmax(worst, fabs(f - ok) / ok);
	}
	g_test_message("VALIDATION|illumination mask|plate behind plate 1-b^2/a^2|%zu|%.2g|5e-3|rel",
		       G_N_ELEMENTS(pp_cases), worst);
}

/* Refining the spacing converges to 1 - b^2/a^2.  The error of one
 * configuration depends on where the shadow edges cross the cells and can
 * cancel by luck at one spacing, so the measure is the RMS relative error
 * over 48 placements of case 1's front plate (rotations and offsets in
 * general position).  It must shrink at each halving and by at least 4x over
 * two halvings (order >= 1; the midpoint rule of a discontinuous indicator
 * gives ~1 to 2, the measured order is printed). */
static void test_plate_convergence(void)
{
	const double per[] = { 100, 200, 400 };
	double e[3];
	for (int i = 0; i < 3; i++) {
		size_t rays = 0, n = 0;
		double se = 0.0;
		for (int q = 0; q < 48; q++) {
			struct pp_case c = pp_cases[1];
			int front_exact;
			c.rot_rad = 0.0123 + 0.0327 * q;
			c.cx = 0.2 * sin(1.7 * q + 0.3);
			c.cy = 0.2 * cos(2.3 * q + 0.1); /* inside the back plate: 0.2 + b / sqrt(2) < a / 2 */
			double ok = 1 - c.b * c.b / (c.a * c.a);
			double r = (pp_fraction(&c, per[i], &rays, &front_exact) - ok) / ok;
			se += r * r;
			n++;
		}
		e[i] = sqrt(se / n);
		g_test_message("spacing diag/%.0f: RMS rel err %.3e over %zu placements (%zu rays each)",
			       per[i], e[i], n, rays);
	}
	g_test_message("observed order: %.2f, %.2f (overall %.2f)", log2(e[0] / e[1]),
		       log2(e[1] / e[2]), 0.5 * log2(e[0] / e[2]));
	g_assert_cmpfloat(e[1], <, e[0]);
	g_assert_cmpfloat(e[2], <, e[1]);
	g_assert_cmpfloat(e[2], <, e[0] / 4);
	g_test_message("VALIDATION|illumination mask|plate behind plate, RMS over 48 placements at diag/400|48|%.2g|5e-3|rel",
		       e[2]);
}

/* Partial shadow: a long plate covering x < c (c = 0.3, not on a row of
 * sample points) at height 0.5 over a 2 x 2 plate made of the triangles
 * T1 = (-1,-1) (1,-1) (1,1) and T2 = (-1,-1) (1,1) (-1,1), source +z.
 * Analytic lit parts (x > c), by integrating over x in [c, 1]:
 *   T1 (y < x): area int (x+1) dx, moments int x(x+1) dx, int (x^2-1)/2 dx;
 *   T2 (y > x): area int (1-x) dx, moments int x(1-x) dx, int (1-x^2)/2 dx;
 * whole plate: fraction (1-c)/2, lit centroid ((1+c)/2, 0).
 * Tolerances: first-order sampling error, one spacing (diag/400 = 0.0075 m)
 * on the centroid and 1 % on the fraction. */
static void test_partial_centroid(void)
{
	struct tm_build b;
	struct fixture fx;
	struct umb_illum il;
	const double c = 0.3;
	double p0[3] = { -1, -1, 0 }, p1[3] = { 1, -1, 0 }, p2[3] = { 1, 1, 0 }, p3[3] = { -1, 1, 0 };
	double q0[3] = { -1.5, -1.5, 0.5 }, q1[3] = { c, -1.5, 0.5 }, q2[3] = { c, 1.5, 0.5 };
	double q3[3] = { -1.5, 1.5, 0.5 }, up[3] = { 0, 0, 1 };
	double a1 = 1.5 - (c * c / 2 + c), a2 = 0.5 - c + c * c / 2;
	const double frac_ok[2] = { a1 / 2, a2 / 2 };
	const double cen_ok[2][2] = {
		{ (5.0 / 6 - c * c * c / 3 - c * c / 2) / a1, (-2.0 / 3 - (c * c * c / 3 - c)) / 2 / a1 },
		{ (1.0 / 6 - c * c / 2 + c * c * c / 3) / a2, (2.0 / 3 - c + c * c * c / 3) / 2 / a2 },
	};
	double worst = 0, worst_f = 0, tol_c;

	tm_init(&b);
	tm_quad(&b, p0, p1, p2, p3, 0);
	tm_quad(&b, q0, q1, q2, q3, 0);
	fixture_make(&fx, &b);
	tm_clear(&b);
	compute(&fx, up, 0, &il);
	tol_c = il.spacing_m;
	double num = 0, cx = 0, cy = 0;
	for (int f = 0; f < 2; f++) {
		g_assert_cmpint(il.cls[f], ==, UMB_FACET_LIT);
		umb_assert_rel(il.lit_fraction[f], frac_ok[f], 1e-2, "partial lit fraction");
		umb_assert_abs(il.lit_centroid[3 * f + 0], cen_ok[f][0], tol_c, "lit centroid x");
		umb_assert_abs(il.lit_centroid[3 * f + 1], cen_ok[f][1], tol_c, "lit centroid y");
		umb_assert_abs(il.lit_centroid[3 * f + 2], 0.0, 1e-12, "lit centroid z");
		worst = fmax(worst, fmax(fabs(il.lit_centroid[3 * f] - cen_ok[f][0]),
					 fabs(il.lit_centroid[3 * f + 1] - cen_ok[f][1])));
		worst_f = fmax(worst_f, fabs(il.lit_fraction[f] - frac_ok[f]) / frac_ok[f]);
		double w = fx.mesh->areas[f] * il.lit_fraction[f];
		num += w;
		cx += w * il.lit_centroid[3 * f];
		cy += w * il.lit_centroid[3 * f + 1];
	}
	g_test_message("lit fractions %.6f %.6f (expected %.6f %.6f), centroid error %.2e m",
		       il.lit_fraction[0], il.lit_fraction[1], frac_ok[0], frac_ok[1], worst);
	umb_assert_rel(num / 4.0, (1 - c) / 2, 1e-2, "plate lit fraction");
	umb_assert_abs(cx / num, (1 + c) / 2, tol_c, "plate lit centroid x");
	umb_assert_abs(cy / num, 0.0, tol_c, "plate lit centroid y");
	g_test_message("VALIDATION|illumination mask|analytic lit centroid of a partly shadowed plate|2|%.2g|%.2g|m",
		       worst, tol_c);
	g_test_message("VALIDATION|illumination mask|analytic lit fraction of a partly shadowed plate|2|%.2g|1e-2|rel",
		       worst_f);
	umb_illum_finish(&il);
	fixture_free(&fx);
}

/* Fully shadowed facets are "shadowed"; ray count is the sum of the cells
 * of the strip layout (illum.c). */
static void test_classes_and_rays(void)
{
	struct tm_build b;
	struct fixture fx;
	struct umb_illum il;
	double up[3] = { 0, 0, 1 }, spacing = 0.25;

	tm_init(&b);
	tm_plate_z(&b, 0, 0, 0, 1.0, 0, 1, 1, 0);   /* small plate under ... */
	tm_plate_z(&b, 0, 0, 1.0, 2.0, 0, 1, 1, 0); /* ... a larger one */
	tm_plate_z(&b, 5, 0, 2.0, 2.0, 0, 0, 1, 0); /* facing away: back */
	fixture_make(&fx, &b);
	tm_clear(&b);
	compute(&fx, up, spacing, &il);
	for (int f = 0; f < 2; f++) {
		g_assert_cmpint(il.cls[f], ==, UMB_FACET_SHADOWED);
		g_assert_true(il.lit_fraction[f] == 0.0);
	}
	for (int f = 2; f < 4; f++)
		g_assert_cmpint(il.cls[f], ==, UMB_FACET_LIT);
	for (int f = 4; f < 6; f++)
		g_assert_cmpint(il.cls[f], ==, UMB_FACET_BACK);
	/* right triangles, hypotenuse h = sqrt(2) and 2 sqrt(2), height h/2:
	 * m = ceil(h / 2 / 0.25) = 3 and 6 strips of ceil((i+1)/m h / 0.25) =
	 * 2, 4, 6 and 2, 4, ..., 12 cells */
	g_assert_cmpuint(il.rays, ==, 2 * (2 + 4 + 6) + 2 * (2 + 4 + 6 + 8 + 10 + 12));
	g_assert_cmpfloat(il.spacing_m, ==, spacing);

	struct umb_illum_summary sum;
	umb_illum_summarize(&il, fx.mesh, &sum);
	g_assert_cmpuint(sum.lit, ==, 2);
	g_assert_cmpuint(sum.shadowed, ==, 2);
	g_assert_cmpuint(sum.back, ==, 2);
	umb_assert_rel(sum.lit_area_m2, 4.0, 1e-15, "lit area");
	umb_assert_rel(sum.shadowed_area_m2, 1.0, 1e-15, "shadowed area");
	umb_assert_rel(sum.back_area_m2, 4.0, 1e-15, "back area");
	umb_illum_finish(&il);
	fixture_free(&fx);
}

/* Six-direction check of a unit cube: 2 lit and 10 back facets per direction,
 * lit area 1 m^2; compute_many gives the same bytes as one by one. */
static void test_six_directions(void)
{
	struct tm_build b;
	struct fixture fx;
	struct umb_illum il[6];
	double lo[3] = { 0, 0, 0 }, hi[3] = { 1, 1, 1 };

	tm_init(&b);
	tm_box(&b, lo, hi, 0);
	fixture_make(&fx, &b);
	tm_clear(&b);
	for (int d = 0; d < 6; d++)
		g_assert_cmpint(umb_illum_init(&il[d], fx.mesh->n_facets, NULL), ==, UMB_OK);
	g_assert_cmpint(umb_illum_compute_many(fx.scene, 6, umb_six_dirs, 0.1, il, NULL), ==, UMB_OK);
	for (int d = 0; d < 6; d++) {
		struct umb_illum_summary s;
		struct umb_illum one;
		umb_illum_summarize(&il[d], fx.mesh, &s);
		g_assert_cmpuint(s.lit, ==, 2);
		g_assert_cmpuint(s.shadowed, ==, 0);
		g_assert_cmpuint(s.back, ==, 10);
		g_assert_true(s.lit_area_m2 == 1.0);
		g_assert_true(memcmp(s.dir, umb_six_dirs[d], sizeof s.dir) == 0);
		/* the lit faces are the two triangles of the face along dir */
		g_assert_cmpint(il[d].cls[2 * d], ==, UMB_FACET_LIT);
		g_assert_cmpint(il[d].cls[2 * d + 1], ==, UMB_FACET_LIT);
		compute(&fx, umb_six_dirs[d], 0.1, &one);
		g_assert_true(memcmp(one.lit_fraction, il[d].lit_fraction, 12 * sizeof(double)) == 0);
		g_assert_true(memcmp(one.cls, il[d].cls, 12) == 0);
		umb_illum_finish(&one);
		umb_illum_finish(&il[d]);
	}
	g_assert_cmpstr(umb_facet_class_str(UMB_FACET_LIT), ==, "lit");
	g_assert_cmpstr(umb_facet_class_str(UMB_FACET_SHADOWED), ==, "shadowed");
	g_assert_cmpstr(umb_facet_class_str(UMB_FACET_BACK), ==, "back");
	fixture_free(&fx);
}

/* Several threads casting into one scene at once (as the table generator
 * does) get the same bytes as one thread. */
struct thread_job {
	const struct fixture *fx;
	double dir[3];
	struct umb_illum il;
};

static gpointer thread_run(gpointer data)
{
	struct thread_job *j = data;
	compute(j->fx, j->dir, 0.02, &j->il);
	return NULL;
}

static void test_threads(void)
{
	struct tm_build b;
	struct fixture fx;
	struct thread_job jobs[4];
	GThread *th[4];

	tm_init(&b);
	tm_plate_z(&b, 0, 0, 0, 2.0, 0, 1, 3, 0);
	tm_plate_z(&b, 0.2, 0.1, 0.5, 1.0, 0.4, 1, 1, 0);
	fixture_make(&fx, &b);
	tm_clear(&b);
	for (int i = 0; i < 4; i++) {
		jobs[i].fx = &fx;
		umb_v3_set(jobs[i].dir, 0.1 * (i % 2), 0.05, 1.0);
		th[i] = g_thread_new("illum", thread_run, &jobs[i]);
	}
	for (int i = 0; i < 4; i++)
		g_thread_join(th[i]);
	for (int i = 0; i < 4; i++) {
		struct umb_illum one;
		compute(&fx, jobs[i].dir, 0.02, &one);
		g_assert_true(memcmp(one.lit_fraction, jobs[i].il.lit_fraction,
				     fx.mesh->n_facets * sizeof(double)) == 0);
		g_assert_true(memcmp(one.lit_centroid, jobs[i].il.lit_centroid,
				     3 * fx.mesh->n_facets * sizeof(double)) == 0);
		g_assert_cmpuint(one.rays, ==, jobs[i].il.rays);
		umb_illum_finish(&one);
		umb_illum_finish(&jobs[i].il);
	}
	fixture_free(&fx);
}

/* Zero, NaN and infinite directions are errors; the mask is untouched. */
static void test_bad_direction(void)
{
	struct tm_build b;
	struct fixture fx;
	struct umb_illum il;
	struct umb_err err = { 0 };
	double lo[3] = { 0, 0, 0 }, hi[3] = { 1, 1, 1 };
	const double bad[][3] = { { 0, 0, 0 }, { NAN, 0, 1 }, { 0, INFINITY, 0 } };

	tm_init(&b);
	tm_box(&b, lo, hi, 0);
	fixture_make(&fx, &b);
	tm_clear(&b);
	g_assert_cmpint(umb_illum_init(&il, fx.mesh->n_facets, NULL), ==, UMB_OK);
	for (size_t f = 0; f < il.n_facets; f++) {
		il.lit_fraction[f] = 0.123;
		il.cls[f] = 7;
	}
	for (size_t i = 0; i < G_N_ELEMENTS(bad); i++) {
		umb_err_clear(&err);
		g_assert_cmpint(umb_illum_compute(fx.scene, bad[i], 0, &il, &err), ==, UMB_ERR_INVALID);
		g_assert_nonnull(strstr(err.msg, "direction"));
		for (size_t f = 0; f < il.n_facets; f++) {
			g_assert_true(il.lit_fraction[f] == 0.123);
			g_assert_cmpint(il.cls[f], ==, 7);
		}
	}
	g_assert_cmpint(umb_illum_compute_many(fx.scene, 3, bad, 0, &il, &err), ==, UMB_ERR_INVALID);
	g_assert_nonnull(strstr(err.msg, "direction 0"));
	/* an unknown sampling method */
	umb_err_clear(&err);
	g_assert_cmpint(umb_illum_compute_method(fx.scene, umb_six_dirs[0], 0, (enum umb_illum_method)7,
						 &il, &err), ==, UMB_ERR_INVALID);
	g_assert_nonnull(strstr(err.msg, "method"));
	g_assert_true(il.lit_fraction[0] == 0.123);
	umb_illum_finish(&il);
	/* a spacing that would need more than 1e10 rays (3200 facets at the
	 * 4096^2 per-facet cap: 5.4e10) is refused before any work */
	{
		struct tm_build pb;
		struct fixture px;
		struct umb_illum pil;
		tm_init(&pb);
		tm_plate_z(&pb, 0, 0, 0, 1.0, 0, 1, 40, 0);
		fixture_make(&px, &pb);
		tm_clear(&pb);
		g_assert_cmpint(umb_illum_init(&pil, px.mesh->n_facets, NULL), ==, UMB_OK);
		pil.lit_fraction[0] = 0.123;
		umb_err_clear(&err);
		g_assert_cmpint(umb_illum_compute(px.scene, umb_six_dirs[4], 1e-9, &pil, &err), ==,
				UMB_ERR_RANGE);
		g_assert_nonnull(strstr(err.msg, "spacing"));
		g_assert_true(pil.lit_fraction[0] == 0.123);
		umb_illum_finish(&pil);
		fixture_free(&px);
	}
	/* a mask sized for another mesh */
	g_assert_cmpint(umb_illum_init(&il, 5, NULL), ==, UMB_OK);
	g_assert_cmpint(umb_illum_compute(fx.scene, umb_six_dirs[0], 0, &il, &err), ==, UMB_ERR_INVALID);
	umb_illum_finish(&il);
	umb_illum_finish(NULL);
	fixture_free(&fx);
}

/* Directions for the comparisons: the six axes (coplanar faces of the
 * CubeSats at grazing incidence), near-axis grazing ones, and a Fibonacci
 * spiral of n over the sphere. */
static size_t compare_dirs(double (*d)[3], size_t n)
{
	size_t c = 0;
	for (int i = 0; i < 6; i++, c++)
		umb_v3_copy(d[c], umb_six_dirs[i]);
	umb_v3_set(d[c++], 1, 1e-9, 0);
	umb_v3_set(d[c++], 1e-7, 1, 1e-7);
	umb_v3_set(d[c++], 0.3, -0.2, 1e-6);
	for (size_t i = 0; i < n; i++, c++) {
		double z = 1.0 - (2.0 * i + 1.0) / n, r = sqrt(1.0 - z * z);
		double ph = 2.399963229728653 * i;
		umb_v3_set(d[c], r * cos(ph), r * sin(ph), z);
	}
	return c;
}

struct cmp_job {
	const struct umb_scene *scene;
	const double (*dirs)[3];
	size_t n_dirs, n_facets;
	double spacing;
	struct umb_illum *il;
	enum umb_illum_method method;
};

static gpointer cmp_run(gpointer data)
{
	struct cmp_job *j = data;
	for (size_t d = 0; d < j->n_dirs; d++) {
		struct umb_err err = { 0 };
		g_assert_cmpint(umb_illum_init(&j->il[d], j->n_facets, &err), ==, UMB_OK);
		if (umb_illum_compute_method(j->scene, j->dirs[d], j->spacing, j->method, &j->il[d],
					     &err) != UMB_OK)
			g_error("illum: %s", err.msg);
	}
	return NULL;
}

/* Projection culling against tracing every sample on the real NASA 42
 * models at the default spacing: the masks must be bit-identical (classes,
 * lit fractions, lit centroids, ray counts), both with the culling on every
 * facet (UMB_ILLUM_CULLED_ALL, computed by two threads at once) and with the
 * default mix (culling on facets of many cells only). */
static void test_culled_identical(void)
{
	static const char *const models[] = { "Cubesat_1U", "Cubesat_3U", "Cubesat_6U", "Kepler",
					      "ISS_SimpleMainBody", "HST" };
	size_t cases = 0, traced = 0, total = 0;

	for (size_t mi = 0; mi < G_N_ELEMENTS(models); mi++) {
		char rel[256];
		struct umb_mesh *m = NULL;
		struct umb_scene *s = NULL;
		struct umb_err err = { 0 };
		double dirs[64][3];
		snprintf(rel, sizeof rel, "meshes/nasa42/%s.obj", models[mi]);
		char *path = umb_test_src_path(rel);
		if (umb_mesh_load(path, NULL, &m, NULL, &err) || umb_scene_new(m, &s, &err))
			g_error("%s: %s", path, err.msg);
		g_free(path);
		size_t nd = compare_dirs(dirs, 16);
		double spacing = umb_illum_default_spacing(s);
		struct umb_illum *reg = g_new0(struct umb_illum, nd), *cul = g_new0(struct umb_illum, nd);
		struct umb_illum *mix = g_new0(struct umb_illum, nd);
		struct cmp_job jm = { s, (const double (*)[3])dirs, nd, m->n_facets, spacing, mix,
				      UMB_ILLUM_CULLED };
		struct cmp_job jr = { s, (const double (*)[3])dirs, nd, m->n_facets, spacing, reg,
				      UMB_ILLUM_REGULAR };
		struct cmp_job jc[2];
		GThread *th[2];
		cmp_run(&jr);
		cmp_run(&jm);
		/* culled: two threads, each half of the directions, at the same time */
		for (int t = 0; t < 2; t++) {
			size_t d0 = t ? nd / 2 : 0, d1 = t ? nd : nd / 2;
			jc[t] = (struct cmp_job){ s, (const double (*)[3])(dirs + d0), d1 - d0, m->n_facets,
						  spacing, cul + d0, UMB_ILLUM_CULLED_ALL };
			th[t] = g_thread_new("culled", cmp_run, &jc[t]);
		}
		for (int t = 0; t < 2; t++)
			g_thread_join(th[t]);
		for (size_t d = 0; d < nd; d++) {
			g_assert_true(memcmp(reg[d].cls, cul[d].cls, m->n_facets) == 0);
			g_assert_true(memcmp(reg[d].lit_fraction, cul[d].lit_fraction,
					     m->n_facets * sizeof(double)) == 0);
			g_assert_true(memcmp(reg[d].lit_centroid, cul[d].lit_centroid,
					     3 * m->n_facets * sizeof(double)) == 0);
			g_assert_cmpuint(reg[d].rays, ==, cul[d].rays);
			g_assert_true(memcmp(reg[d].cls, mix[d].cls, m->n_facets) == 0);
			g_assert_true(memcmp(reg[d].lit_fraction, mix[d].lit_fraction,
					     m->n_facets * sizeof(double)) == 0);
			g_assert_true(memcmp(reg[d].lit_centroid, mix[d].lit_centroid,
					     3 * m->n_facets * sizeof(double)) == 0);
			g_assert_cmpuint(reg[d].rays, ==, mix[d].rays);
			g_assert_cmpuint(reg[d].rays_traced, ==, reg[d].rays);
			g_assert_cmpuint(cul[d].rays_traced, <=, cul[d].rays);
			traced += cul[d].rays_traced;
			total += cul[d].rays;
			cases++;
			umb_illum_finish(&reg[d]);
			umb_illum_finish(&cul[d]);
			umb_illum_finish(&mix[d]);
		}
		g_free(reg);
		g_free(cul);
		g_free(mix);
		umb_scene_free(s);
		umb_mesh_free(m);
	}
	/* the culling must actually save rays (else it is not doing its job):
	 * it still traces every sample of the facets behind many occluders
	 * (cheaper than deciding them) and the ones near shadow edges */
	g_assert_cmpuint(traced * 4, <, total);
	g_test_message("culled vs regular: %zu masks bit-identical; %zu of %zu sample rays traced (%.2f %%)",
		       cases, traced, total, 100.0 * traced / total);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/illum/cube/unshadowed-exact", test_cube_unshadowed);
	g_test_add_func("/illum/grazing/coplanar", test_grazing_coplanar);
	g_test_add_func("/illum/plate-behind-plate/default", test_plate_behind_plate);
	g_test_add_func("/illum/plate-behind-plate/convergence", test_plate_convergence);
	g_test_add_func("/illum/partial/centroid", test_partial_centroid);
	g_test_add_func("/illum/classes-and-rays", test_classes_and_rays);
	g_test_add_func("/illum/six-directions", test_six_directions);
	g_test_add_func("/illum/threads", test_threads);
	g_test_add_func("/illum/bad-direction", test_bad_direction);
	g_test_add_func("/illum/culled/nasa42-identical", test_culled_identical);
	return g_test_run();
}
