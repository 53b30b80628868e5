/* Benchmark: ns per call of IGRF-14 at degree 13 (geodetic and geocentric
 * input, ECEF vector) and of the tilted dipole.  Prints
 * "BENCH|<case>|<ns per call>|ns". */
#include "umbra/igrf.h"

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

int main(void)
{
	const char *top = getenv("UMBRA_SOURCE_DIR");
	char path[4096];
	snprintf(path, sizeof path, "%s/data/magnetic/igrf14coeffs.txt", top ? top : ".");
	struct umb_igrf *m = NULL;
	struct umb_err err = { 0 };
	if (umb_igrf_load(path, &m, &err)) {
		fprintf(stderr, "%s\n", err.msg);
		return 1;
	}
	for (int kind = 0; kind < 4; kind++) {
		long n = 0;
		double t0 = now_s(), t;
		do {
			for (int i = 0; i < 1000; i++) {
				struct umb_igrf_field f;
				double lat = 0.8 - 1e-4 * i, b[3];
				const double r[3] = { 4.1e6 + i, -3.3e6, 4.4e6 };
				switch (kind) {
				case 0:
					umb_igrf_geodetic(m, 2024.5, lat, 0.3, 500e3, 0, &f, NULL);
					sink += f.total_nT;
					break;
				case 1:
					umb_igrf_geocentric(m, 2024.5, lat, 0.3, 6871e3, 0, &f, NULL);
					sink += f.total_nT;
					break;
				case 2:
					umb_igrf_ecef(m, 2024.5, r, 0, b, NULL, NULL);
					sink += b[0];
					break;
				default:
					umb_igrf_dipole(m, 2024.5, r, b, NULL, NULL);
					sink += b[0];
				}
			}
			n += 1000;
			t = now_s() - t0;
		} while (t < 0.3);
		static const char *names[] = { "igrf degree 13 geodetic", "igrf degree 13 geocentric",
					       "igrf degree 13 ecef", "igrf tilted dipole" };
		printf("BENCH|%s|%.0f|ns\n", names[kind], 1e9 * t / n);
	}
	umb_igrf_free(m);
	return 0;
}
