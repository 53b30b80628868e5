/* Benchmark: table lookup through the C API (umb_table_interp), all channels,
 * on a 2-degree full-sphere table with the 8 channels of an SRP table
 * (Fx Fy Fz Tx Ty Tz area_total area_lit), at random directions.  Target
 * (issue 3): bilinear under 50 ns per call.  Also the bicubic lookup and the
 * time to open (read + check CRC) and memory-map the file.  Times are the
 * thread CPU time (best of several runs), so other load on a shared machine
 * inflates them less than wall time. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "bench_util.h"
#include "umbra/table.h"

#define NDIR 65536

/* ns per call: the best and the median of many short windows (1024 calls),
 * since on a shared machine the best window is the one least disturbed */
static void bench(const struct umb_table *t, const double (*u)[3], enum umb_interp m,
		  double *sink, double *best_ns, double *median_ns)
{
	enum { WIN = 1024, NWIN = 1024 };
	static double w[NWIN];
	double out[16] = { 0 }; /* out[7] stays 0 with 7 channels */
	for (int i = 0; i < NWIN; i++) {
		int base = (i * WIN) % NDIR;
		double t0 = umb_bench_cpu_s();
		for (int k = 0; k < WIN; k++) {
			umb_table_interp(t, u[base + k], m, out);
			*sink += out[0] + out[7];
		}
		w[i] = (umb_bench_cpu_s() - t0) / WIN * 1e9;
	}
	umb_bench_best_median(w, NWIN, best_ns, median_ns);
}

/* Same for umb_table_interp_x over a speed-ratio axis at x[k] */
static void bench_x(const struct umb_table *t, const double (*u)[3], const double *x, double *sink,
		    double *best_ns, double *median_ns)
{
	enum { WIN = 1024, NWIN = 1024 };
	static double w[NWIN];
	double out[16] = { 0 };
	for (int i = 0; i < NWIN; i++) {
		int base = (i * WIN) % NDIR;
		double t0 = umb_bench_cpu_s();
		for (int k = 0; k < WIN; k++) {
			umb_table_interp_x(t, u[base + k], x + base + k, UMB_INTERP_BILINEAR, out);
			*sink += out[0];
		}
		w[i] = (umb_bench_cpu_s() - t0) / WIN * 1e9;
	}
	umb_bench_best_median(w, NWIN, best_ns, median_ns);
}

int main(void)
{
	static const struct umb_table_channel ch[8] = {
		{ "Fx", "m^2" }, { "Fy", "m^2" }, { "Fz", "m^2" },
		{ "Tx", "m^3" }, { "Ty", "m^3" }, { "Tz", "m^3" },
		{ "area_total", "m^2" }, { "area_lit", "m^2" },
	};
	static const struct umb_table_channel ch7[7] = {
		{ "Fx", "m^2" }, { "Fy", "m^2" }, { "Fz", "m^2" },
		{ "Tx", "m^3" }, { "Ty", "m^3" }, { "Tz", "m^3" }, { "area_lit", "m^2" },
	};
	struct umb_err err = { 0 };
	double *az, *el;
	size_t naz, nel;
	struct umb_table *t;
	if (umb_table_grid_full(UMB_TABLE_AXIS_AZ, 2.0, &az, &naz, &err) ||
	    umb_table_grid_full(UMB_TABLE_AXIS_EL, 2.0, &el, &nel, &err) ||
	    umb_table_new("srp", az, naz, el, nel, ch, 8, &t, &err)) {
		fprintf(stderr, "bench-table: %s\n", err.msg);
		return 1;
	}
	free(az);
	free(el);
	for (size_t d = 0; d < umb_table_n_dirs(t); d++) {
		double v[3];
		umb_table_dir(t, d, v, NULL, NULL);
		for (int c = 0; c < 8; c++)
			umb_table_values(t, d)[c] = v[c % 3] * (1.0 + 0.1 * c);
	}
	umb_table_prepare(t, &err);

	static double u[NDIR][3];
	unsigned long long s = 0x9E3779B97F4A7C15ull;
	for (int k = 0; k < NDIR; k++) {
		double z = 2.0 * umb_bench_uniform(&s) - 1.0, ph = 2.0 * M_PI * umb_bench_uniform(&s);
		double r = sqrt(1.0 - z * z);
		u[k][0] = r * cos(ph);
		u[k][1] = r * sin(ph);
		u[k][2] = z;
	}
	double sink = 0.0, bl[2], bc[2], b7[2];
	bench(t, (const double (*)[3])u, UMB_INTERP_BILINEAR, &sink, &bl[0], &bl[1]);
	bench(t, (const double (*)[3])u, UMB_INTERP_BICUBIC, &sink, &bc[0], &bc[1]);
	/* the 7 channels of an SRP table without area_total */
	{
		struct umb_table *t7;
		if (umb_table_grid_full(UMB_TABLE_AXIS_AZ, 2.0, &az, &naz, &err) ||
		    umb_table_grid_full(UMB_TABLE_AXIS_EL, 2.0, &el, &nel, &err) ||
		    umb_table_new("srp", az, naz, el, nel, ch7, 7, &t7, &err)) {
			fprintf(stderr, "bench-table: %s\n", err.msg);
			return 1;
		}
		free(az);
		free(el);
		for (size_t d = 0; d < umb_table_n_dirs(t7); d++)
			memcpy(umb_table_values(t7, d), umb_table_values(t, d), 7 * sizeof(double));
		umb_table_prepare(t7, &err);
		bench(t7, (const double (*)[3])u, UMB_INTERP_BILINEAR, &sink, &b7[0], &b7[1]);
		umb_table_free(t7);
	}
	/* drag tables over the speed ratio: 7 channels, 2 deg; s = 4:0.5:12 (17
	 * slices, 15.6 MB: random lookups miss the caches) and 4:8:12 (2 slices,
	 * 1.8 MB); and the 17-slice table along an orbit-like path (direction and
	 * s changing slowly from call to call, as in the simulator) */
	double bx[3][2];
	{
		static double xs[NDIR], path_u[NDIR][3], path_s[NDIR];
		for (int k = 0; k < NDIR; k++) {
			xs[k] = 4.0 + 8.0 * umb_bench_uniform(&s);
			double ph = 2.0 * M_PI * k / 4096.0, tilt = 0.3 * sin(2.0 * M_PI * k / 16384.0);
			path_u[k][0] = cos(ph);
			path_u[k][1] = sin(ph) * cos(tilt);
			path_u[k][2] = sin(ph) * sin(tilt);
			path_s[k] = 8.0 + 3.0 * sin(2.0 * M_PI * k / 8192.0);
		}
		for (int v = 0; v < 2; v++) {
			struct umb_table *tx;
			int n = v ? 2 : 17;
			double sn[17];
			for (int k = 0; k < n; k++)
				sn[k] = 4.0 + (v ? 8.0 : 0.5) * k;
			if (umb_table_grid_full(UMB_TABLE_AXIS_AZ, 2.0, &az, &naz, &err) ||
			    umb_table_grid_full(UMB_TABLE_AXIS_EL, 2.0, &el, &nel, &err) ||
			    umb_table_new("drag", az, naz, el, nel, ch7, 7, &tx, &err) ||
			    umb_table_add_axis(tx, "speed_ratio", "1", sn, (size_t)n, &err)) {
				fprintf(stderr, "bench-table: %s\n", err.msg);
				return 1;
			}
			free(az);
			free(el);
			for (size_t k = 0; k < (size_t)n; k++)
				for (size_t d = 0; d < umb_table_n_dirs(tx); d++)
					for (int c = 0; c < 7; c++)
						umb_table_values_x(tx, k, d)[c] =
							umb_table_values(t, d)[c] * (1.0 + 0.01 * (double)k);
			umb_table_prepare(tx, &err);
			bench_x(tx, (const double (*)[3])u, xs, &sink, &bx[v][0], &bx[v][1]);
			if (!v)
				bench_x(tx, (const double (*)[3])path_u, path_s, &sink, &bx[2][0], &bx[2][1]);
			umb_table_free(tx);
		}
	}
	printf("table 2 deg full sphere, %zu x %zu nodes, 8 channels, random directions,\n"
	       "1024 windows of 1024 calls, thread CPU time\n", naz, nel);
	printf("bilinear all channels: best %.1f ns, median %.1f ns per call (target < 50 ns)\n",
	       bl[0], bl[1]);
	printf("bilinear 7 channels (no area_total): best %.1f ns, median %.1f ns per call\n",
	       b7[0], b7[1]);
	printf("bicubic  all channels: best %.1f ns, median %.1f ns per call\n", bc[0], bc[1]);
	printf("speed_ratio axis, bilinear 7 channels: 17 nodes (15.6 MB), random directions and s: "
	       "best %.1f ns, median %.1f ns per call\n", bx[0][0], bx[0][1]);
	printf("speed_ratio axis, bilinear 7 channels: 2 nodes (1.8 MB), random directions and s: "
	       "best %.1f ns, median %.1f ns per call\n", bx[1][0], bx[1][1]);
	printf("speed_ratio axis, bilinear 7 channels: 17 nodes, orbit-like path: "
	       "best %.1f ns, median %.1f ns per call\n", bx[2][0], bx[2][1]);
	/* calibration on a shared machine: one libm atan2 (about 15-20 ns on an idle
	 * x86-64 core) measured the same way; the lookup makes the equivalent of two */
	{
		double best = INFINITY;
		for (int i = 0; i < 1024; i++) {
			int base = (i * 1024) % NDIR;
			double t0 = umb_bench_cpu_s();
			for (int k = 0; k < 1024; k++)
				sink += atan2(u[base + k][1], u[base + k][0]);
			best = fmin(best, (umb_bench_cpu_s() - t0) / 1024 * 1e9);
		}
		printf("calibration: libm atan2 best %.1f ns per call on this machine now\n", best);
	}

	/* open: read + CRC + checks, and memory map */
	char path[] = "/tmp/umbra-bench-table-XXXXXX";
	int fd = mkstemp(path);
	if (fd < 0)
		return 1;
	close(fd);
	if (umb_table_write(t, path, &err)) {
		fprintf(stderr, "bench-table: %s\n", err.msg);
		return 1;
	}
	for (int mode = 0; mode < 2; mode++) {
		double best = INFINITY;
		for (int rep = 0; rep < 5; rep++) {
			struct umb_table *r;
			double t0 = umb_bench_cpu_s();
			if (umb_table_open(path, mode ? UMB_TABLE_OPEN_MMAP : 0, &r, &err)) {
				fprintf(stderr, "bench-table: %s\n", err.msg);
				return 1;
			}
			best = fmin(best, umb_bench_cpu_s() - t0);
			umb_table_free(r);
		}
		printf("open %s (%zu directions, CRC and NaN checks): %.3f ms\n",
		       mode ? "mmap" : "read", umb_table_n_dirs(t), best * 1e3);
	}
	unlink(path);
	umb_table_free(t);
	fprintf(stderr, "(checksum %g)\n", sink);
	return 0;
}
