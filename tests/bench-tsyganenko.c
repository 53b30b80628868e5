/* Benchmark: ns per call of T89c and T96_01 (external field at a GSM point;
 * T96 at night-side points inside the magnetopause, where all its current
 * systems are evaluated), of the GSM
 * frame at an epoch (IGRF dipole + Sun, cached precession-nutation) and of
 * the Kp bin.  Prints "BENCH|<case>|<ns per call>|ns". */
#include "umbra/tsyganenko.h"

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
	struct umb_utc_cal cal;
	struct umb_time t;
	double rc2i[3][3];
	if (umb_igrf_load(path, &m, &err) || umb_time_parse_utc("2024-03-20T12:00:00", &cal, &err) ||
	    umb_time_from_utc(&cal, 0, &t, &err)) {
		fprintf(stderr, "%s\n", err.msg);
		return 1;
	}
	umb_frames_c2i(&t, rc2i);
	const char *names[4] = { "t89c-field", "gsm-frame-at-epoch", "t89-kp-bin", "t96-field" };
	const struct umb_t96_input in96 = { 2.0, -20.0, 2.0, -5.0 };
	for (int kind = 0; kind < 4; kind++) {
		long n = 0;
		double t0 = now_s(), t1;
		do {
			for (int i = 0; i < 1000; i++) {
				double b[3], d[3][3], ps;
				const double r[3] = { -6.6 + 1e-4 * i, 1.0, 0.5 };
				int io;
				switch (kind) {
				case 0:
					umb_t89_field(1 + i % 7, 0.2, r, b, NULL);
					sink += b[0];
					break;
				case 1:
					umb_gsm_dcm_at(m, 2024.2, &t, rc2i, NULL, d, &ps, NULL);
					sink += ps;
					break;
				case 2:
					umb_t89_iopt_from_kp(0.009 * i, &io, NULL);
					sink += io;
					break;
				default:
					umb_t96_field(&in96, 0.2, r, b, NULL);
					sink += b[0];
				}
			}
			n += 1000;
			t1 = now_s();
		} while (t1 - t0 < 0.5);
		printf("BENCH|%s|%.1f|ns\n", names[kind], 1e9 * (t1 - t0) / n);
	}
	umb_igrf_free(m);
	return 0;
}
