/* Benchmark: ns per HWM14 call (quiet winds; quiet + DWM07 with ap; process
 * CPU time, as the host is shared and wall time says little), and the
 * HST benchmark scenario (data/scenarios/hst-benchmark.ini, its shipped
 * 10-degree tables) with atmosphere = jb2008 and winds = hwm14: simulated
 * seconds per second: per wall second as summary.json's speed, and per CPU
 * second of the umbra process (the check: issue 15 asks for at least 5,000;
 * exit status 1 below that, counted in CPU time because the host is shared).
 * Prints "BENCH|<case>|<value>|<unit>". */
#include "umbra/hwm14.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include <glib.h>

#include "testutil.h"

static double now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
	return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static volatile double sink;

/* CPU seconds of the finished child processes. */
static double children_cpu_s(void)
{
	struct rusage u;
	getrusage(RUSAGE_CHILDREN, &u);
	return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

int main(void)
{
	char *q = umb_test_src_path("data/atmosphere/hwm/hwm123114.bin");
	char *w = umb_test_src_path("data/atmosphere/hwm/dwm07b104i.dat");
	char *g = umb_test_src_path("data/atmosphere/hwm/gd2qd.dat");
	struct umb_hwm14 *m = NULL;
	struct umb_err err = { 0 };
	if (umb_hwm14_new(q, w, g, &m, &err)) {
		fprintf(stderr, "%s\n", err.msg);
		return 1;
	}
	const char *names[2] = { "hwm14-quiet", "hwm14-quiet+dwm07" };
	for (int kind = 0; kind < 2; kind++) {
		long n = 0;
		double t0 = now_s(), t1;
		do {
			for (int i = 0; i < 1000; i++) {
				struct umb_hwm14_wind o;
				/* a moving point, as along an orbit: no two calls alike */
				umb_hwm14_eval(m, 173, 5.0 * i, 540 + 0.01 * i, -28.5 + 0.057 * i, -180 + 0.36 * i,
					       kind ? 15 : -1, &o, NULL);
				sink += o.zonal_m_s;
			}
			n += 1000;
			t1 = now_s();
		} while (t1 - t0 < 1.0);
		printf("BENCH|%s|%.1f|ns CPU\n", names[kind], 1e9 * (t1 - t0) / n);
	}
	umb_hwm14_free(m);
	g_free(q);
	g_free(w);
	g_free(g);

	char *out = g_dir_make_tmp("umbra-bench-hwm14-XXXXXX", NULL);
	char *sum = g_build_filename(out, "summary.json", NULL), *text = NULL, *e = NULL;
	int rc = 0;
	const char *cases[2][2] = { { "hst-jb2008", "environment.winds=none" },
				    { "hst-jb2008-hwm14", "environment.winds=hwm14" } };
	for (int k = 0; k < 2; k++) {
		const char *args[] = { "sim", "data/scenarios/hst-benchmark.ini", "-o", out, "--quiet", "--set",
				       "environment.atmosphere=jb2008", "--set", cases[k][1], NULL };
		double c0 = children_cpu_s();
		if (umb_test_run_argv(NULL, &e, args))
			g_error("umbra sim failed: %s", e);
		double cpu = children_cpu_s() - c0;
		g_free(e);
		e = NULL;
		if (!g_file_get_contents(sum, &text, NULL, NULL))
			g_error("no summary");
		const char *p = strstr(text, "\"speed\":"), *ps = strstr(text, "\"simulated_s\":");
		if (!p || !ps)
			g_error("summary.json has no speed or simulated_s: %s", text);
		double v = g_ascii_strtod(p + strlen("\"speed\":"), NULL);
		double sim_s = g_ascii_strtod(ps + strlen("\"simulated_s\":"), NULL);
		printf("BENCH|%s|%.0f|sim s per wall s\n", cases[k][0], v);
		printf("BENCH|%s-cpu|%.0f|sim s per CPU s\n", cases[k][0], sim_s / cpu);
		if (k == 1 && sim_s / cpu < 5000) {
			printf("bench-hwm14: %s below 5,000 simulated s per CPU s\n", cases[k][0]);
			rc = 1;
		}
		g_free(text);
	}
	char *cmd = g_strdup_printf("rm -rf '%s'", out);
	if (system(cmd)) {}
	g_free(cmd);
	g_free(sum);
	g_free(out);
	return rc;
}
