/* Benchmark: wall-clock time of one check image (off-screen llvmpipe,
 * supersampled, labelled, PNG-encoded) for the real models, masks computed
 * beforehand.  Prints "BENCH|<case>|<ms>|ms" with the wall time and
 * "BENCH|<case>-cpu|<ms>|ms" with the process CPU time (all llvmpipe threads),
 * best of 3 each: on a shared, loaded machine the CPU time is the steadier
 * figure, the wall time the one a user waits for. */
#include <stdio.h>
#include <time.h>
#include <unistd.h>

#include <glib.h>
#include <glib/gstdio.h>

#include "testutil.h"
#include "umbra-config.h"
#include "umbra/illum.h"
#include "umbra/mesh.h"
#include "umbra/render.h"
#include "umbra/scene.h"

static double wall_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static double cpu_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
	return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int bench_model(const char *rel, const char *name)
{
	struct umb_err err = { 0 };
	struct umb_mesh *m = NULL;
	struct umb_scene *sc = NULL;
	struct umb_illum il[6];
	char *path = umb_test_src_path(rel);
	char *out = g_strdup_printf("%s/umbra-bench-render-%ld.png", g_get_tmp_dir(), (long)getpid());
	int rc = 1;
	if (umb_mesh_load(path, NULL, &m, NULL, &err) || umb_scene_new(m, &sc, &err))
		goto done;
	for (int k = 0; k < 6; k++)
		if (umb_illum_init(&il[k], m->n_facets, &err))
			goto done;
	if (umb_illum_compute_many(sc, 6, umb_six_dirs, 0, il, &err))
		goto done;
	static const int sizes[2][2] = { { 1200, 800 }, { 2400, 1600 } };
	for (int s = 0; s < 2; s++) {
		double best = 1e30, best_cpu = 1e30;
		for (int rep = 0; rep < 3; rep++) {
			double t0 = wall_s(), c0 = cpu_s();
			if (umb_render_six_png(m, il, sizes[s][0], sizes[s][1], out, &err))
				goto done;
			double t = wall_s() - t0, c = cpu_s() - c0;
			best = t < best ? t : best;
			best_cpu = c < best_cpu ? c : best_cpu;
		}
		printf("BENCH|render-six-%s-%dx%d|%.0f|ms\n", name, sizes[s][0], sizes[s][1],
		       1e3 * best);
		printf("BENCH|render-six-%s-%dx%d-cpu|%.0f|ms\n", name, sizes[s][0], sizes[s][1],
		       1e3 * best_cpu);
	}
	double best = 1e30, best_cpu = 1e30;
	static const double view[3] = { 1, 1, 1 };
	for (int rep = 0; rep < 3; rep++) {
		double t0 = wall_s(), c0 = cpu_s();
		if (umb_render_normals_png(m, view, 0, 0, out, &err))
			goto done;
		double t = wall_s() - t0, c = cpu_s() - c0;
		best = t < best ? t : best;
		best_cpu = c < best_cpu ? c : best_cpu;
	}
	printf("BENCH|render-normals-%s-800x800|%.0f|ms\n", name, 1e3 * best);
	printf("BENCH|render-normals-%s-800x800-cpu|%.0f|ms\n", name, 1e3 * best_cpu);
	for (int k = 0; k < 6; k++)
		umb_illum_finish(&il[k]);
	rc = 0;
done:
	if (rc)
		fprintf(stderr, "bench-render: %s: %s\n", name, err.msg);
	g_unlink(out);
	g_free(out);
	g_free(path);
	umb_scene_free(sc);
	umb_mesh_free(m);
	return rc;
}

int main(void)
{
#if UMBRA_HAVE_OSMESA
	int rc = bench_model("meshes/nasa42/Kepler.obj", "Kepler");
	rc |= bench_model("meshes/nasa42/HST.obj", "HST");
	return rc;
#else
	printf("BENCH|render|skipped (no OSMesa)|\n");
	return 0;
#endif
}
