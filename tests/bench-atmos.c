/* Benchmark: ns per call of NRLMSISE-00 (thermosphere 400 km, lower
 * thermosphere 100 km, troposphere 10 km, Ap-history mode) and Harris-Priester.
 * Prints one line per case: "BENCH|<case>|<ns per call>|ns".  Time is the
 * process CPU time, so a loaded machine (shared cores) inflates it less than
 * wall-clock time would. */
#include "umbra/harris_priester.h"
#include "umbra/nrlmsise.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

static double now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
	return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static volatile double sink;

static void bench_msis(const char *name, double alt_km, int ap_history)
{
	struct umb_nrlmsise m;
	struct umb_nrlmsise_input in;
	struct umb_nrlmsise_output o;
	umb_nrlmsise_init(&m);
	if (ap_history)
		umb_nrlmsise_set_switch(&m, 9, -1, NULL);
	memset(&in, 0, sizeof in);
	in.doy = 172; in.ut_s = 29000; in.alt_km = alt_km; in.lat_deg = 60; in.lon_deg = -70;
	in.lst_h = 16; in.f107a = 150; in.f107 = 150; in.ap = 4;
	for (int k = 0; k < 7; k++)
		in.ap_array[k] = 100;
	long n = 0;
	double t0 = now_s(), t;
	do {
		for (int i = 0; i < 1000; i++) {
			in.lat_deg = 60.0 - 1e-3 * i;   /* vary the input so nothing is hoisted */
			umb_nrlmsise_eval(&m, &in, &o, NULL);
			sink += o.rho_kg_m3;
		}
		n += 1000;
		t = now_s() - t0;
	} while (t < 0.5);
	printf("BENCH|%s|%.0f|ns\n", name, 1e9 * t / n);
}

static void bench_hp(int nexp)
{
	const double sun[3] = { 1.2955e11, -7.479e10, 0 };
	double sat[3] = { 6778137.0, 0, 0 }, rho;
	long n = 0;
	double t0 = now_s(), t;
	do {
		for (int i = 0; i < 1000; i++) {
			double a = 1e-3 * i;
			sat[0] = 6778137.0 * cos(a);
			sat[1] = 6778137.0 * sin(a);
			umb_harris_priester_density(sun, sat, nexp, &rho, NULL, NULL);
			sink += rho;
		}
		n += 1000;
		t = now_s() - t0;
	} while (t < 0.5);
	printf("BENCH|harris-priester n=%d|%.0f|ns\n", nexp, 1e9 * t / n);
}

int main(void)
{
	bench_msis("nrlmsise-00 400 km", 400, 0);
	bench_msis("nrlmsise-00 100 km", 100, 0);
	bench_msis("nrlmsise-00 10 km", 10, 0);
	bench_msis("nrlmsise-00 400 km ap-history", 400, 1);
	bench_hp(2);
	bench_hp(6);
	return 0;
}
