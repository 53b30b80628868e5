/* Benchmark of the illumination masks: projection culling (the default,
 * UMB_ILLUM_CULLED) against tracing every sample (UMB_ILLUM_REGULAR) on the
 * NASA 42 models at the default spacing, over a Fibonacci spiral of
 * directions plus the six axes.  Prints, per model, the largest difference in
 * lit fraction, lit centroid and total lit area between the two (expected:
 * exactly 0), the rays traced by each and the wall time of each (one
 * thread).
 *
 *   bench-illum [--dirs N] [--model NAME] [--method culled|regular|both]
 *
 * --method culled or regular runs only one of them (e.g. under
 * valgrind --tool=callgrind, for instruction counts that do not depend on the
 * load of the machine). */
#include <glib.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "testutil.h"
#include "umbra/illum.h"
#include "umbra/mesh.h"
#include "umbra/vecmath.h"

static double now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void dir_of(size_t i, size_t n, double u[3])
{
	if (i < 6) {
		umb_v3_copy(u, umb_six_dirs[i]);
		return;
	}
	i -= 6;
	double z = 1.0 - (2.0 * i + 1.0) / n, r = sqrt(fmax(0.0, 1.0 - z * z));
	double ph = 2.399963229728653 * i; /* golden angle */
	umb_v3_set(u, r * cos(ph), r * sin(ph), z);
}

int main(int argc, char **argv)
{
	static const char *const models[] = { "Cubesat_1U", "Cubesat_3U", "Cubesat_6U", "Kepler",
					      "ISS_SimpleMainBody", "HST" };
	size_t n_spiral = 48;
	const char *only = NULL, *method = "both";

	for (int i = 1; i < argc; i++) {
		if (!strcmp(argv[i], "--dirs") && i + 1 < argc)
			n_spiral = strtoul(argv[++i], NULL, 10);
		else if (!strcmp(argv[i], "--model") && i + 1 < argc)
			only = argv[++i];
		else if (!strcmp(argv[i], "--method") && i + 1 < argc)
			method = argv[++i];
		else {
			fprintf(stderr, "usage: bench-illum [--dirs N] [--model NAME] "
					"[--method culled|regular|both]\n");
			return 2;
		}
	}
	int run_reg = strcmp(method, "culled") != 0, run_cul = strcmp(method, "regular") != 0;
	size_t nd = 6 + n_spiral;
	double all_rays = 0, all_traced = 0, all_t_reg = 0, all_t_cul = 0;

	printf("bench-illum: %zu directions per model (6 axes + %zu spiral), default spacing, "
	       "1 thread, method %s\n", nd, n_spiral, method);
	for (size_t mi = 0; mi < G_N_ELEMENTS(models); mi++) {
		if (only && strcmp(only, models[mi]))
			continue;
		char rel[256];
		struct umb_mesh *m = NULL;
		struct umb_scene *s = NULL;
		struct umb_err err = { 0 };
		struct umb_illum a, b;
		snprintf(rel, sizeof rel, "meshes/nasa42/%s.obj", models[mi]);
		char *path = umb_test_src_path(rel);
		if (umb_mesh_load(path, NULL, &m, NULL, &err) || umb_scene_new(m, &s, &err) ||
		    umb_illum_init(&a, m->n_facets, &err) || umb_illum_init(&b, m->n_facets, &err)) {
			fprintf(stderr, "bench-illum: %s: %s\n", path, err.msg);
			return 1;
		}
		g_free(path);
		double t_reg = 0, t_cul = 0, d_frac = 0, d_cen = 0, d_area = 0, area = 0;
		size_t rays = 0, traced = 0, differ = 0, partial = 0;
		for (size_t d = 0; d < nd; d++) {
			double u[3], t0;
			struct umb_illum_summary sa, sb;
			dir_of(d, n_spiral, u);
			if (run_reg) {
				t0 = now_s();
				if (umb_illum_compute_method(s, u, 0, UMB_ILLUM_REGULAR, &a, &err))
					goto fail;
				t_reg += now_s() - t0;
			}
			if (run_cul) {
				t0 = now_s();
				if (umb_illum_compute_method(s, u, 0, UMB_ILLUM_CULLED, &b, &err))
					goto fail;
				t_cul += now_s() - t0;
				rays += b.rays;
				traced += b.rays_traced;
			} else {
				rays += a.rays;
			}
			if (!run_reg || !run_cul)
				continue;
			umb_illum_summarize(&a, m, &sa);
			umb_illum_summarize(&b, m, &sb);
			d_area = fmax(d_area, fabs(sa.lit_area_m2 - sb.lit_area_m2));
			area = fmax(area, sa.lit_area_m2);
			for (size_t f = 0; f < m->n_facets; f++) {
				d_frac = fmax(d_frac, fabs(a.lit_fraction[f] - b.lit_fraction[f]));
				for (int c = 0; c < 3; c++)
					d_cen = fmax(d_cen, fabs(a.lit_centroid[3 * f + c] -
								 b.lit_centroid[3 * f + c]));
				differ += a.cls[f] != b.cls[f] || a.lit_fraction[f] != b.lit_fraction[f];
				partial += a.cls[f] == UMB_FACET_LIT && a.lit_fraction[f] < 1.0;
			}
		}
		printf("%-19s %5zu facets: %.4g sample rays", models[mi], m->n_facets, (double)rays);
		if (run_cul)
			printf(", culled traces %.4g (%.2f %%)", (double)traced, 100.0 * traced / rays);
		printf("\n");
		if (run_reg && run_cul)
			printf("    max |d lit fraction| %.3g, max |d centroid| %.3g m, max |d lit area| "
			       "%.3g m^2 (of %.4g), %zu facet masks differ, %zu partly lit\n",
			       d_frac, d_cen, d_area, area, differ, partial);
		printf("    wall: regular %.3f s, culled %.3f s", t_reg, t_cul);
		if (run_reg && run_cul)
			printf(", speed-up %.1fx in time, %.1fx in traced rays", t_reg / t_cul,
			       (double)rays / (double)(traced ? traced : 1));
		printf("\n");
		all_rays += rays;
		all_traced += traced;
		all_t_reg += t_reg;
		all_t_cul += t_cul;
		umb_illum_finish(&a);
		umb_illum_finish(&b);
		umb_scene_free(s);
		umb_mesh_free(m);
		continue;
	fail:
		fprintf(stderr, "bench-illum: %s: %s\n", models[mi], err.msg);
		return 1;
	}
	printf("all: %.4g sample rays, %.4g traced; wall regular %.2f s, culled %.2f s\n", all_rays,
	       all_traced, all_t_reg, all_t_cul);
	return 0;
}
