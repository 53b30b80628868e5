/* Benchmark: ns per call of HWM93 (umb_hwm93_wind) in its three altitude
 * regimes (exosphere formula above 200 km, thermospheric spline 100..200 km,
 * lower-atmosphere spline below 100 km), in process CPU time (the host is
 * shared).  Prints "BENCH|<case>|<ns per call>|ns". */
#include "umbra/hwm93.h"

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
	return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static volatile double sink;

int main(void)
{
	const char *top = getenv("UMBRA_SOURCE_DIR");
	char path[4096];
	snprintf(path, sizeof path, "%s/data/atmosphere/hwm/hwm93_coefficients.txt", top ? top : ".");
	struct umb_hwm93 *m = NULL;
	struct umb_err err = { 0 };
	if (umb_hwm93_load(path, &m, &err)) {
		fprintf(stderr, "%s\n", err.msg);
		return 1;
	}
	const char *names[3] = { "hwm93-400km", "hwm93-150km", "hwm93-50km" };
	const double alts[3] = { 400, 150, 50 };
	for (int kind = 0; kind < 3; kind++) {
		long n = 0;
		double t0 = now_s(), t1;
		do {
			for (int i = 0; i < 1000; i++) {
				struct umb_hwm93_in in = { 172, 29000 + i, alts[kind] + 1e-3 * i, 60 - 0.01 * i,
							   -70 + 0.02 * i, 16 + 1e-3 * i, 150, 150, 4 + 0.01 * i };
				struct umb_hwm93_out o;
				umb_hwm93_wind(m, &in, &o);
				sink += o.zonal_m_s;
			}
			n += 1000;
			t1 = now_s();
		} while (t1 - t0 < 0.5);
		printf("BENCH|%s|%.1f|ns\n", names[kind], 1e9 * (t1 - t0) / n);
	}
	umb_hwm93_free(m);
	return 0;
}
