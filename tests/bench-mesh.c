/* Benchmark: mesh import (assimp + pre-scan + welding + degenerate checks),
 * validation (edge map, components, volume) and export, on every model of
 * meshes/nasa42 and the generated satellite.  Prints wall time per call. */
#include <stdio.h>
#include <time.h>

#include <glib.h>
#include <glib/gstdio.h>

#include "umbra/mesh.h"
#include "umbra/mesh_export.h"
#include "umbra/validate.h"

static double now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(void)
{
	static const char *const files[] = {
		"meshes/generated/sat.obj", "meshes/nasa42/Cubesat_6U.obj", "meshes/nasa42/Kepler.obj",
		"meshes/nasa42/ISS_SimpleMainBody.obj", "meshes/nasa42/HST.obj",
	};
	const char *top = g_getenv("UMBRA_SOURCE_DIR");
	char *dir = g_dir_make_tmp("umbra-bench-mesh-XXXXXX", NULL);
	int reps = 5;

	printf("%-40s %8s %12s %12s %12s\n", "model", "facets", "load ms", "validate ms", "export ms");
	for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
		char *path = g_build_filename(top ? top : ".", files[i], NULL);
		char *out = g_build_filename(dir, "out.obj", NULL);
		double t_load = 1e30, t_val = 1e30, t_exp = 1e30;
		size_t nf = 0;
		for (int r = 0; r < reps; r++) {
			struct umb_mesh *m = NULL;
			struct umb_validation v;
			struct umb_err err = { 0 };
			double t0 = now_s(), t1, t2, t3;
			if (umb_mesh_load(path, NULL, &m, NULL, &err)) {
				fprintf(stderr, "%s\n", err.msg);
				return 1;
			}
			t1 = now_s();
			if (umb_mesh_validate(m, NULL, NULL, &v, &err))
				return 1;
			t2 = now_s();
			if (umb_mesh_export(m, out, NULL, &err)) {
				fprintf(stderr, "%s\n", err.msg);
				return 1;
			}
			t3 = now_s();
			t_load = t1 - t0 < t_load ? t1 - t0 : t_load;
			t_val = t2 - t1 < t_val ? t2 - t1 : t_val;
			t_exp = t3 - t2 < t_exp ? t3 - t2 : t_exp;
			nf = m->n_facets;
			umb_validation_finish(&v);
			umb_mesh_free(m);
		}
		printf("%-40s %8zu %12.2f %12.2f %12.2f\n", files[i], nf, 1e3 * t_load, 1e3 * t_val,
		       1e3 * t_exp);
		g_unlink(out);
		{
			char *mtl = g_build_filename(dir, "out.mtl", NULL);
			g_unlink(mtl);
			g_free(mtl);
		}
		g_free(out);
		g_free(path);
	}
	printf("(best of %d; wall time on a shared machine)\n", reps);
	g_rmdir(dir);
	g_free(dir);
	return 0;
}
