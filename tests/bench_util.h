/* Benchmark helpers: the thread's CPU time, a reproducible uniform generator
 * and the best and median of timing windows.  Times are thread CPU time, so
 * other load on a shared machine inflates them less than wall time; the
 * best window is the one least disturbed, the median says how typical it is. */
#ifndef UMBRA_BENCH_UTIL_H
#define UMBRA_BENCH_UTIL_H

#include <time.h>

/* The calling thread's CPU time in seconds. */
static inline double umb_bench_cpu_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* xorshift64* in [0, 1): reproducible numbers without libc rand; *s is the
 * state (not 0). */
static inline double umb_bench_uniform(unsigned long long *s)
{
	*s ^= *s >> 12;
	*s ^= *s << 25;
	*s ^= *s >> 27;
	return (double)((*s * 2685821657736338717ull) >> 11) * (1.0 / 9007199254740992.0);
}

/* Sort the n window times w (ascending; insertion sort is fine for the ~1024
 * windows a benchmark takes) and return the best (w[0]) and the median
 * (w[n / 2]). */
static inline void umb_bench_best_median(double *w, int n, double *best, double *median)
{
	for (int i = 1; i < n; i++)
		for (int j = i; j > 0 && w[j] < w[j - 1]; j--) {
			double x = w[j];
			w[j] = w[j - 1];
			w[j - 1] = x;
		}
	*best = w[0];
	*median = w[n / 2];
}

#endif
