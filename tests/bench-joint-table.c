/* Benchmark: a moving part's load lookup (umb_table_joint_loads: direction
 * into the part frame, umb_table_interp_x over (az, el, joint angle), force
 * and torque back into the hub frame) on a 2-degree full-sphere table with a
 * 19-node joint-angle axis (0..90 deg) and the 7 channels of an SRP table,
 * at random directions and joint angles and along a smooth sequence; also umb_table_interp_x alone and
 * the two-axis umb_table_interp of one slice for comparison.  Thread CPU
 * time, best and median of 1024 windows of 1024 calls (a shared machine
 * disturbs some windows). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_util.h"
#include "umbra/table.h"
#include "umbra/table_joint.h"

#define NDIR 65536
enum { WIN = 1024, NWIN = 1024, KIND_JOINT = 0, KIND_X = 1, KIND_2D = 2 };

/* random (cache-cold: any slice of a 17 MB table) and smooth (a slow turn
 * of the direction and the angle from call to call, as in a simulation) */
static double ur[NDIR][3], qr[NDIR], Rr[NDIR][9], trr[NDIR][3];
static double us[NDIR][3], qs[NDIR], Rs[NDIR][9], trs[NDIR][3];
static double (*u)[3] = ur, *q = qr, (*R)[9] = Rr, (*tr)[3] = trr;

static void bench(const struct umb_table *t, int kind, double *sink, double *best, double *median)
{
	static double w[NWIN];
	const double c[3] = { 0.1, 0.2, 0.3 };
	double out[16] = { 0 }, F[3], T[3];
	for (int i = 0; i < NWIN; i++) {
		int base = (i * WIN) % NDIR;
		double t0 = umb_bench_cpu_s();
		for (int k = 0; k < WIN; k++) {
			int j = base + k;
			if (kind == KIND_JOINT) {
				umb_table_joint_loads(t, q[j], R[j], tr[j], u[j], c, UMB_INTERP_BILINEAR, F, T);
				*sink += F[0] + T[2];
			} else if (kind == KIND_X) {
				umb_table_interp_x(t, u[j], &q[j], UMB_INTERP_BILINEAR, out);
				*sink += out[0];
			} else {
				umb_table_interp(t, u[j], UMB_INTERP_BILINEAR, out);
				*sink += out[0];
			}
		}
		w[i] = (umb_bench_cpu_s() - t0) / WIN * 1e9;
	}
	umb_bench_best_median(w, NWIN, best, median);
}

int main(void)
{
	static const struct umb_table_channel ch[7] = {
		{ "Fx", "m^2" }, { "Fy", "m^2" }, { "Fz", "m^2" },
		{ "Tx", "m^3" }, { "Ty", "m^3" }, { "Tz", "m^3" }, { "area_lit", "m^2" },
	};
	struct umb_err err = { 0 };
	double *az, *el, nodes[19];
	size_t naz, nel;
	struct umb_table *t, *t2;
	for (int i = 0; i < 19; i++)
		nodes[i] = i * 5 * M_PI / 180;
	if (umb_table_grid_full(UMB_TABLE_AXIS_AZ, 2.0, &az, &naz, &err) ||
	    umb_table_grid_full(UMB_TABLE_AXIS_EL, 2.0, &el, &nel, &err) ||
	    umb_table_new("srp", az, naz, el, nel, ch, 7, &t, &err) ||
	    umb_table_new("srp", az, naz, el, nel, ch, 7, &t2, &err) ||
	    umb_table_add_axis(t, "joint_angle", "rad", nodes, 19, &err)) {
		fprintf(stderr, "bench-joint-table: %s\n", err.msg);
		return 1;
	}
	size_t nd = umb_table_n_dirs(t);
	for (size_t k = 0; k < t->n_slices; k++)
		for (size_t d = 0; d < nd; d++) {
			double v[3];
			umb_table_dir(t, d, v, NULL, NULL);
			for (int c = 0; c < 7; c++) {
				umb_table_values_x(t, k, d)[c] = v[c % 3] * (1.0 + 0.1 * c) + 0.01 * (double)k;
				if (k == 0)
					umb_table_values(t2, d)[c] = v[c % 3] * (1.0 + 0.1 * c);
			}
		}
	if (umb_table_prepare(t, &err) || umb_table_prepare(t2, &err)) {
		fprintf(stderr, "bench-joint-table: %s\n", err.msg);
		return 1;
	}
	unsigned long long s = 0x9E3779B97F4A7C15ull;
	const double axis[3] = { 0, 1, 0 }, pivot[3] = { 0, 0.6, 0 };
	for (int k = 0; k < NDIR; k++) {
		double z = 2.0 * umb_bench_uniform(&s) - 1.0, ph = 2.0 * M_PI * umb_bench_uniform(&s), r = sqrt(1.0 - z * z);
		ur[k][0] = r * cos(ph);
		ur[k][1] = r * sin(ph);
		ur[k][2] = z;
		qr[k] = umb_bench_uniform(&s) * M_PI / 2;
		umb_table_joint_pose(axis, pivot, qr[k], Rr[k], trr[k]);
		/* smooth: 1e-3 rad of direction and 2e-5 rad of joint angle per call */
		double a = 1e-3 * k, e = 0.4 * sin(3e-4 * k);
		us[k][0] = cos(e) * cos(a);
		us[k][1] = cos(e) * sin(a);
		us[k][2] = sin(e);
		qs[k] = 0.2 + 2e-5 * k;
		umb_table_joint_pose(axis, pivot, qs[k], Rs[k], trs[k]);
	}
	double sink = 0, j[2], x[2], d2[2], js[2], xs[2];
	bench(t, KIND_JOINT, &sink, &j[0], &j[1]);
	bench(t, KIND_X, &sink, &x[0], &x[1]);
	bench(t2, KIND_2D, &sink, &d2[0], &d2[1]);
	u = us;
	q = qs;
	R = Rs;
	tr = trs;
	bench(t, KIND_JOINT, &sink, &js[0], &js[1]);
	bench(t, KIND_X, &sink, &xs[0], &xs[1]);
	printf("2 deg full sphere (%zu x %zu) x 19 joint angles, 7 channels, random directions and angles,\n"
	       "1024 windows of 1024 calls, thread CPU time\n", naz, nel);
	printf("umb_table_joint_loads (hub frame F, T): best %.1f ns, median %.1f ns per call\n", j[0], j[1]);
	printf("umb_table_interp_x (az, el, angle):     best %.1f ns, median %.1f ns per call\n", x[0], x[1]);
	printf("umb_table_interp one slice (az, el):    best %.1f ns, median %.1f ns per call\n", d2[0], d2[1]);
	printf("smooth sequence (a simulation's slow turn):\n");
	printf("umb_table_joint_loads (hub frame F, T): best %.1f ns, median %.1f ns per call\n", js[0], js[1]);
	printf("umb_table_interp_x (az, el, angle):     best %.1f ns, median %.1f ns per call\n", xs[0], xs[1]);
	printf("(sink %g)\n", sink);
	umb_table_free(t);
	umb_table_free(t2);
	free(az);
	free(el);
	return 0;
}
