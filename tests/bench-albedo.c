/* Benchmark: the albedo force on the 1 x 1.25 degree grid (180 x 288
 * cells, a smooth synthetic reflectivity field 0.05..0.75) through the HST
 * SRP table (tables/hst-srp-10deg.utab), over one 700 km orbit (96 points,
 * Sun 30 deg off the orbit plane, body turning with the orbit), tolerance
 * 1e-3 of the mean |F|: bilinear lookups, the full cell sum (one source per
 * map cell, one table lookup each) against the exact bins (the same
 * sources by the flat pass, summed per table cell, lib/rt/albedo_bins.c);
 * bicubic, the full sum against the direction clusters; the irradiance
 * alone.  Issue 12's targets: under 20 us per evaluation and at least 10x
 * faster than the full sum.  Times are thread CPU time, best of 5 passes
 * over the orbit.  Instruction counts: valgrind --tool=callgrind
 * bench-albedo --count full (or bins), less --count none (the setup), over
 * the 96 points. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "umbra/albedo.h"
#include "umbra/albedo_force.h"
#include "umbra/table.h"
#include "umbra/vecmath.h"

static double now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

#define NPT 96

int main(int argc, char **argv)
{
	/* --count full|bins|none: the setup and one pass of one scheme only, for
	 * instruction counts (valgrind --tool=callgrind, per evaluation: the
	 * difference to "none" over NPT) */
	const char *count = argc > 2 && !strcmp(argv[1], "--count") ? argv[2] : NULL;
	struct umb_err err = { 0 };
	struct umb_table *t = NULL;
	const char *src = getenv("UMBRA_SOURCE_DIR");
	char path[4096];
	snprintf(path, sizeof path, "%s/tables/hst-srp-10deg.utab", src ? src : ".");
	if (umb_table_open(path, 0, &t, &err)) {
		fprintf(stderr, "%s\n", err.msg);
		return 1;
	}
	double *v = malloc(180 * 288 * sizeof *v);
	for (int i = 0; i < 180; i++)
		for (int j = 0; j < 288; j++)
			v[i * 288 + j] = 0.4 + 0.25 * sin(0.11 * i) * cos(0.07 * j) + 0.1 * cos(0.031 * i * j);
	struct umb_albedo_map *m = NULL;
	if (umb_albedo_from_values(180, 288, v, &m, &err)) {
		fprintf(stderr, "%s\n", err.msg);
		return 1;
	}
	const double R = UMB_ALBEDO_R_EARTH_M, r = R + 700e3, inc = 51.6 * M_PI / 180;
	double sun[3] = { cos(0.5), sin(0.5) * 0.5, 0.8 };
	umb_v3_normalize(sun, sun);
	double r_e[NPT][3], dcm[NPT][3][3];
	for (int k = 0; k < NPT; k++) {
		double u = 2 * M_PI * k / NPT;
		double p[3] = { cos(u), sin(u) * cos(inc), sin(u) * sin(inc) };
		umb_v3_scale(r_e[k], p, r);
		/* body z to nadir, x along track */
		double z[3], x[3] = { -sin(u), cos(u) * cos(inc), cos(u) * sin(inc) }, y[3];
		umb_v3_scale(z, p, -1.0);
		umb_v3_cross(y, z, x);
		for (int q = 0; q < 3; q++) {
			dcm[k][0][q] = x[q];
			dcm[k][1][q] = y[q];
			dcm[k][2][q] = z[q];
		}
	}
	struct umb_albedo_opts per_cell = { .per_cell = 1 };
	if (count) {
		struct umb_albedo_force *w = NULL;
		int full = !strcmp(count, "full"), none = !strcmp(count, "none");
		if (!full && !none && strcmp(count, "bins")) {
			fprintf(stderr, "bench-albedo: --count full|bins|none\n");
			return 2;
		}
		umb_albedo_force_new(t, full ? 0.0 : 4.5e-8, &w, &err);
		for (int k = 0; k < NPT && !none; k++) {
			double f[3];
			umb_albedo_force_eval(w, m, r_e[k], sun, 1361.0, dcm[k], full ? &per_cell : NULL,
					      UMB_INTERP_BILINEAR, f, NULL, NULL);
		}
		umb_albedo_force_free(w);
		umb_albedo_free(m);
		umb_table_free(t);
		free(v);
		return 0;
	}
	/* the full sums first: they set the tolerance (1e-3 of the mean |F|) */
	static const enum umb_interp how[2] = { UMB_INTERP_BILINEAR, UMB_INTERP_BICUBIC };
	static const char *const how_name[2] = { "bilinear", "bicubic" };
	double best_full[2] = { 1e30, 1e30 }, best_fast[2] = { 1e30, 1e30 }, fmean = 0.0;
	for (int h = 0; h < 2; h++) {
		struct umb_albedo_force *full = NULL, *fast = NULL;
		double F[NPT][3], worst = 0.0, worst_b = 0.0, fm = 0.0;
		size_t lk_full = 0, lk_fast = 0;
		umb_albedo_force_new(t, 0.0, &full, &err);
		for (int pass = 0; pass < 5; pass++) {
			double t0 = now_s();
			for (int k = 0; k < NPT; k++) {
				struct umb_albedo_force_report rep;
				umb_albedo_force_eval(full, m, r_e[k], sun, 1361.0, dcm[k], &per_cell, how[h],
						      F[k], NULL, &rep);
				lk_full += rep.n_lookups;
			}
			best_full[h] = fmin(best_full[h], (now_s() - t0) / NPT);
		}
		for (int k = 0; k < NPT; k++)
			fm += umb_v3_norm(F[k]) / NPT;
		if (h == 0)
			fmean = fm;
		umb_albedo_force_new(t, 1e-3 * fmean, &fast, &err);
		for (int pass = 0; pass < 5; pass++) {
			double t0 = now_s();
			for (int k = 0; k < NPT; k++) {
				double f[3], d[3];
				struct umb_albedo_force_report rep;
				umb_albedo_force_eval(fast, m, r_e[k], sun, 1361.0, dcm[k], NULL, how[h], f, NULL,
						      &rep);
				lk_fast += rep.n_lookups;
				umb_v3_sub(d, f, F[k]);
				worst = fmax(worst, umb_v3_norm(d));
				worst_b = fmax(worst_b, rep.bound_N);
			}
			best_fast[h] = fmin(best_fast[h], (now_s() - t0) / NPT);
		}
		printf("albedo force, 1 x 1.25 deg grid, HST SRP table, %s, 700 km orbit (%d points):\n",
		       how_name[h], NPT);
		printf("  full cell sum: %.1f us per evaluation, %.0f table lookups\n", best_full[h] * 1e6,
		       (double)lk_full / (5 * NPT));
		printf("  %s %.1f us per evaluation, %.0f %s (%.1fx faster)\n",
		       h ? "clusters:     " : "exact bins:   ", best_fast[h] * 1e6,
		       (double)lk_fast / (5 * NPT), h ? "table lookups" : "occupied table cells",
		       best_full[h] / best_fast[h]);
		printf("  mean |F| %.4g N; worst |F - F_full| %.3g N (%.2g of mean |F|), worst bound %.3g N "
		       "(tolerance %.3g N)\n", fm, worst, worst / fm, worst_b, 1e-3 * fmean);
		umb_albedo_force_free(full);
		umb_albedo_force_free(fast);
	}
	/* the irradiance alone: the per-cell walk, its flat pass, the blocks */
	double best_w[3] = { 1e30, 1e30, 1e30 };
	size_t nsrc[3] = { 0, 0, 0 };
	for (int mode = 0; mode < 3; mode++)
		for (int pass = 0; pass < 5; pass++) {
			double t0 = now_s();
			for (int k = 0; k < NPT; k++) {
				struct umb_albedo_result res;
				if (mode == 1)
					umb_albedo_irradiance_flat(m, r_e[k], sun, 1361.0, NULL, NULL, NULL, &res);
				else
					umb_albedo_irradiance(m, r_e[k], sun, 1361.0, mode ? NULL : &per_cell, NULL,
							      NULL, &res);
				nsrc[mode] += res.n_sources;
			}
			best_w[mode] = fmin(best_w[mode], (now_s() - t0) / NPT);
		}
	printf("irradiance alone: per-cell walk %.1f us (%.0f sources), its flat pass %.1f us, "
	       "blocks %.1f us (%.0f sources)\n", best_w[0] * 1e6, nsrc[0] / (5.0 * NPT),
	       best_w[1] * 1e6, best_w[2] * 1e6, nsrc[2] / (5.0 * NPT));
	printf("issue 12 targets (bilinear, under 20 us and >= 10x the full sum): %s\n",
	       best_fast[0] < 20e-6 && best_full[0] >= 10.0 * best_fast[0] ? "met" : "not met");
	umb_albedo_free(m);
	umb_table_free(t);
	free(v);
	return 0;
}
