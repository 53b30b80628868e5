/* Benchmark: the albedo force on the 1 x 1.25 degree grid (180 x 288
 * cells, a smooth synthetic reflectivity field 0.05..0.75) through the HST
 * SRP table (tables/hst-srp-10deg.utab), over one 700 km orbit (96 points,
 * Sun 30 deg off the orbit plane, body turning with the orbit), tolerance
 * 1e-3 of the mean |F|: bilinear lookups, the full cell sum (one source per
 * map cell, one table lookup each) against the exact bins (the same
 * sources by the flat pass, summed per table cell, lib/rt/albedo_bins.c);
 * bicubic, the full sum against the direction clusters; bilinear, the
 * blocks (lib/rt/albedo_blocks.c: nodes of cells as one source where
 * their certified bound fits) at tolerances of 1e-3 to 3 x the mean |F|;
 * the patches (lib/rt/albedo_patches.c: rectangles of cells as one source,
 * halved where their error estimate is largest until the sum is within
 * the tolerance) at 1e-3 .. 0.1 of the mean |F|, against the full sum and
 * against the converged integral; the irradiance alone.  Issue 12's
 * targets: under 20 us per evaluation and at least 10x faster than the
 * full sum.  Times are thread CPU time, best of 15 passes over the orbit
 * (blocks and the irradiance alone: 5).  Instruction counts: valgrind --tool=callgrind
 * bench-albedo --count full (or bins, or blocks: at 3 x the mean |F|, or
 * patches: at 1e-2),
 * less --count none (the setup), over the 96 points. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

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
/* passes over the orbit of the full sums, the exact bins and the patches
 * (the best is kept: this shared host's speed varies by 1.5x) */
#define PASSES 15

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
		int full = !strcmp(count, "full"), none = !strcmp(count, "none"), blk = !strcmp(count, "blocks");
		int pat = !strcmp(count, "patches");
		if (!full && !none && !blk && !pat && strcmp(count, "bins")) {
			fprintf(stderr, "bench-albedo: --count full|bins|blocks|patches|none\n");
			return 2;
		}
		/* patches: at 1e-2 of the mean |F| */
		umb_albedo_force_new(t, full ? 0.0 : blk ? 1.35e-4 : pat ? 4.5e-7 : 4.5e-8, &w, &err);
		if (blk)
			umb_albedo_force_set_scheme(w, UMB_ALBEDO_SCHEME_BLOCKS);
		if (pat)
			umb_albedo_force_set_scheme(w, UMB_ALBEDO_SCHEME_PATCHES);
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
		for (int pass = 0; pass < PASSES; pass++) {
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
		for (int pass = 0; pass < PASSES; pass++) {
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
		       (double)lk_full / (PASSES * NPT));
		printf("  %s %.1f us per evaluation, %.0f %s (%.1fx faster)\n",
		       h ? "clusters:     " : "exact bins:   ", best_fast[h] * 1e6,
		       (double)lk_fast / (PASSES * NPT), h ? "table lookups" : "occupied table cells",
		       best_full[h] / best_fast[h]);
		printf("  mean |F| %.4g N; worst |F - F_full| %.3g N (%.2g of mean |F|), worst bound %.3g N "
		       "(tolerance %.3g N)\n", fm, worst, worst / fm, worst_b, 1e-3 * fmean);
		umb_albedo_force_free(full);
		umb_albedo_force_free(fast);
	}
	/* the blocks (certified bound against the full sum) at tolerances of
	 * the mean |F| */
	static const double rel_tol[] = { 1e-3, 3e-3, 1e-2, 3e-2, 1e-1, 3e-1, 1.0, 3.0 };
	enum { N_TOL = sizeof rel_tol / sizeof rel_tol[0] };
	double best_blk[N_TOL];
	{
		struct umb_albedo_force *full = NULL;
		double F[NPT][3];
		umb_albedo_force_new(t, 0.0, &full, &err);
		for (int k = 0; k < NPT; k++)
			umb_albedo_force_eval(full, m, r_e[k], sun, 1361.0, dcm[k], &per_cell,
					      UMB_INTERP_BILINEAR, F[k], NULL, NULL);
		umb_albedo_force_free(full);
		printf("blocks (bilinear, certified bound against the full sum):\n");
		for (int q = 0; q < N_TOL; q++) {
			struct umb_albedo_force *blk = NULL;
			double tol = rel_tol[q] * fmean, worst = 0.0, worst_b = 0.0, ratio = 0.0;
			size_t n_src = 0, n_blk = 0, n_held = 0, n_in = 0, n_lit = 0;
			umb_albedo_force_new(t, tol, &blk, &err);
			umb_albedo_force_set_scheme(blk, UMB_ALBEDO_SCHEME_BLOCKS);
			best_blk[q] = 1e30;
			for (int pass = 0; pass < 5; pass++) {
				double t0 = now_s();
				for (int k = 0; k < NPT; k++) {
					double f[3], d[3];
					struct umb_albedo_force_report rep;
					umb_albedo_force_eval(blk, m, r_e[k], sun, 1361.0, dcm[k], NULL,
							      UMB_INTERP_BILINEAR, f, NULL, &rep);
					if (pass)
						continue;
					umb_v3_sub(d, f, F[k]);
					double e = umb_v3_norm(d);
					worst = fmax(worst, e);
					worst_b = fmax(worst_b, rep.bound_N);
					n_src += rep.n_sources;
					n_blk += rep.n_blocks;
					if (rep.n_sources) {
						n_lit++;
						n_held += e <= rep.bound_N;
						n_in += rep.bound_N <= tol;
						ratio = fmax(ratio, e / rep.bound_N);
					}
				}
				best_blk[q] = fmin(best_blk[q], (now_s() - t0) / NPT);
			}
			printf("  tolerance %.0e of mean |F| (%.3g N): %.1f us per evaluation (%.1fx the full sum, "
			       "%.1fx the exact bins), %.0f sources of which %.0f blocks per lit point; worst |F - "
			       "F_full| %.3g N (%.2g of mean |F|), worst bound %.3g N, largest error/bound %.2f; "
			       "bound held at %zu of %zu lit points, within the tolerance at %zu\n",
			       rel_tol[q], tol, best_blk[q] * 1e6, best_full[0] / best_blk[q],
			       best_fast[0] / best_blk[q], (double)n_src / (double)n_lit,
			       (double)n_blk / (double)n_lit, worst, worst / fmean, worst_b, ratio, n_held, n_lit,
			       n_in);
			umb_albedo_force_free(blk);
		}
	}
	/* the patches (an estimate against the full sum, calibrated) at
	 * tolerances of the mean |F|; and the converged integral (the per-cell
	 * walk with its pieces cut 8 x finer), against which the full sum is
	 * itself an approximation */
	static const double pat_tol[] = { 1e-3, 1e-2, 3e-2, 1e-1 };
	enum { N_PAT = sizeof pat_tol / sizeof pat_tol[0] };
	double best_pat[N_PAT], pat_worst[N_PAT];
	{
		struct umb_albedo_force *full = NULL;
		struct umb_albedo_opts conv = { .per_cell = 1, .block_rad = UMB_ALBEDO_BLOCK_RAD / 8,
						.edge_fraction = UMB_ALBEDO_EDGE_FRACTION / 8 };
		double F[NPT][3], FC[NPT][3], w_full = 0.0;
		umb_albedo_force_new(t, 0.0, &full, &err);
		for (int k = 0; k < NPT; k++) {
			double d[3];
			umb_albedo_force_eval(full, m, r_e[k], sun, 1361.0, dcm[k], &per_cell,
					      UMB_INTERP_BILINEAR, F[k], NULL, NULL);
			umb_albedo_force_eval(full, m, r_e[k], sun, 1361.0, dcm[k], &conv, UMB_INTERP_BILINEAR,
					      FC[k], NULL, NULL);
			umb_v3_sub(d, F[k], FC[k]);
			w_full = fmax(w_full, umb_v3_norm(d));
		}
		umb_albedo_force_free(full);
		printf("patches (bilinear, estimate against the full sum; the full sum itself is %.2g of mean "
		       "|F| from the converged integral):\n", w_full / fmean);
		for (int q = 0; q < N_PAT; q++) {
			struct umb_albedo_force *pt = NULL;
			double tol = pat_tol[q] * fmean, worst = 0.0, worst_c = 0.0, worst_e = 0.0, ratio = 0.0;
			size_t n_src = 0, n_pt = 0, n_lit = 0, n_in = 0, n_held = 0;
			umb_albedo_force_new(t, tol, &pt, &err);
			umb_albedo_force_set_scheme(pt, UMB_ALBEDO_SCHEME_PATCHES);
			best_pat[q] = 1e30;
			for (int pass = 0; pass < PASSES; pass++) {
				double t0 = now_s();
				for (int k = 0; k < NPT; k++) {
					double f[3], d[3];
					struct umb_albedo_force_report rep;
					umb_albedo_force_eval(pt, m, r_e[k], sun, 1361.0, dcm[k], NULL,
							      UMB_INTERP_BILINEAR, f, NULL, &rep);
					if (pass)
						continue;
					umb_v3_sub(d, f, F[k]);
					double e = umb_v3_norm(d);
					umb_v3_sub(d, f, FC[k]);
					worst_c = fmax(worst_c, umb_v3_norm(d));
					worst = fmax(worst, e);
					if (rep.n_sources) {
						n_lit++;
						n_src += rep.n_sources;
						n_pt += rep.n_blocks;
						n_in += e <= tol;
						n_held += e <= rep.bound_N;
						worst_e = fmax(worst_e, rep.bound_N);
						ratio = fmax(ratio, e / rep.bound_N);
					}
				}
				best_pat[q] = fmin(best_pat[q], (now_s() - t0) / NPT);
			}
			pat_worst[q] = worst;
			printf("  tolerance %.0e of mean |F| (%.3g N): %.1f us per evaluation (%.1fx the full sum), "
			       "%.0f sources of which %.0f patches per lit point; worst |F - F_full| %.3g N (%.2g of "
			       "mean |F|), within the tolerance at %zu of %zu lit points; worst estimate %.3g N, "
			       "error within it at %zu, largest error/estimate %.2f; worst |F - F_converged| %.2g "
			       "of mean |F|\n", pat_tol[q], tol, best_pat[q] * 1e6, best_full[0] / best_pat[q],
			       (double)n_src / (double)n_lit, (double)n_pt / (double)n_lit, worst, worst / fmean,
			       n_in, n_lit, worst_e, n_held, ratio, worst_c / fmean);
			umb_albedo_force_free(pt);
		}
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
	double load[3] = { NAN, NAN, NAN };
	if (getloadavg(load, 3) < 1)
		load[0] = NAN;
	printf("host load average %.1f (1 min) at the end, on %ld processors\n", load[0],
	       sysconf(_SC_NPROCESSORS_ONLN));
	printf("issue 12 targets (bilinear, under 20 us and >= 10x the full sum) at 1e-3 of mean |F|: "
	       "exact bins %s, patches %s\n",
	       best_fast[0] < 20e-6 && best_full[0] >= 10.0 * best_fast[0] ? "met" : "not met",
	       best_pat[0] < 20e-6 && best_full[0] >= 10.0 * best_pat[0] ? "met" : "not met");
	for (int q = 0; q < N_PAT; q++)
		printf("  patches at %.0e of mean |F|: %.1f us, %.1fx (%s)\n", pat_tol[q], best_pat[q] * 1e6,
		       best_full[0] / best_pat[q],
		       best_pat[q] < 20e-6 && best_full[0] >= 10.0 * best_pat[q] ? "both met" : "not both");
	(void)pat_worst;
	umb_albedo_free(m);
	umb_table_free(t);
	free(v);
	return 0;
}
