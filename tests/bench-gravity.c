/* Benchmark: ns per call of the spherical-harmonic gravity field (EGM2008 to
 * degree 360) at degree/order 8, 20, 70, 120 and 360, Legendre and Pines,
 * acceleration + potential only and with the gradient tensor; plus the
 * point-mass and zonal J2..J6 models.  Prints "BENCH|<case>|<ns per call>|ns". */
#include "umbra/gravity.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static volatile double sink;

static void bench_sh(const struct umb_gravity_model *m, struct umb_gravity_workspace *ws,
		     enum umb_gravity_method me, int deg, int grad)
{
	long n = 0;
	double t0 = now_s(), t;
	struct umb_gravity_result o;
	do {
		for (int i = 0; i < 50; i++) {
			/* move the point so nothing is hoisted */
			double x[3] = { 4.1e6 + 10.0 * i, -3.3e6, 4.4e6 + 7.0 * i };
			umb_gravity_sh(m, ws, me, deg, deg, x, grad, &o, NULL);
			sink += o.accel_m_s2[0];
		}
		n += 50;
		t = now_s() - t0;
	} while (t < 0.3);
	printf("BENCH|gravity %s degree %d%s|%.0f|ns\n", me == UMB_GRAVITY_PINES ? "pines" : "legendre", deg,
	       grad ? " +gradient" : "", 1e9 * t / n);
}

int main(void)
{
	const char *top = getenv("UMBRA_SOURCE_DIR");
	char path[4096];
	snprintf(path, sizeof path, "%s/data/gravity/EGM2008_to360_TideFree.txt", top ? top : ".");
	struct umb_gravity_load_opts lo = { .gm_m3_s2 = 3.986004415e14, .radius_m = 6378136.3 };
	struct umb_gravity_model *m = NULL;
	struct umb_err err = { 0 };
	if (umb_gravity_model_load(path, &lo, &m, &err)) {
		fprintf(stderr, "%s\n", err.msg);
		return 1;
	}
	struct umb_gravity_workspace ws;
	umb_gravity_workspace_init(&ws, 360, NULL);
	const int degs[] = { 8, 20, 70, 120, 360 };
	for (int g = 0; g < 2; g++)
		for (int me = 0; me < 2; me++)
			for (size_t d = 0; d < sizeof degs / sizeof degs[0]; d++)
				bench_sh(m, &ws, me ? UMB_GRAVITY_PINES : UMB_GRAVITY_LEGENDRE, degs[d], g);
	struct umb_gravity_zonal z;
	umb_gravity_zonal_egm2008(&z);
	struct umb_gravity_result o;
	long n = 0;
	double t0 = now_s(), t;
	do {
		for (int i = 0; i < 1000; i++) {
			double x[3] = { 4.1e6 + i, -3.3e6, 4.4e6 };
			umb_gravity_zonal_eval(&z, x, &o, NULL);
			sink += o.accel_m_s2[0];
		}
		n += 1000;
		t = now_s() - t0;
	} while (t < 0.3);
	printf("BENCH|gravity zonal J2..J6 +gradient|%.0f|ns\n", 1e9 * t / n);
	n = 0;
	t0 = now_s();
	do {
		for (int i = 0; i < 1000; i++) {
			double x[3] = { 4.1e6 + i, -3.3e6, 4.4e6 };
			umb_gravity_point_mass(3.986004415e14, x, &o, NULL);
			sink += o.accel_m_s2[0];
		}
		n += 1000;
		t = now_s() - t0;
	} while (t < 0.3);
	printf("BENCH|gravity point mass +gradient|%.0f|ns\n", 1e9 * t / n);
	umb_gravity_workspace_finish(&ws);
	umb_gravity_model_free(m);
	return 0;
}
