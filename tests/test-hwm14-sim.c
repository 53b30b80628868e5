/* HWM14 winds in the simulator ([environment] winds = hwm14, channel wind_i).
 * Closed check on the HST benchmark orbit with a reference-area drag table:
 * at every written step the drag force is the table force at the relative
 * velocity v_rel = v - omega x r - wind (dynamic pressure 1/2 rho |v_rel|^2,
 * flow direction v_rel in body axes), the wind being the logged wind_i; and
 * wind_i is `umbra env hwm` at the step's day, time and geodetic point,
 * rotated from north/east to GCRF.  winds = none writes the same numbers as
 * a scenario without the key, with wind_i zero; unknown values are refused
 * naming the key (winds = hwm93: tests/test-hwm93-sim.c). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <glib.h>
#include <glib/gstdio.h>

#include "umbra/frames.h"
#include "umbra/vecmath.h"
#include "testutil.h"
#include "test_csv.h"

#define SCEN "data/scenarios/hst-benchmark.ini"
#define AREA "../../tables/cubesat-1u-area-10deg.utab"
#define EPOCH_DOY 173 /* 2024-06-21, the scenario's epoch at 00:00:00 UTC */
#define AP "80"

static char *tmpdir;

static char *run(const char *tag, const char *const *extra)
{
	char *out = g_build_filename(tmpdir, tag, NULL);
	const char *args[48] = { "sim", SCEN, "-o", out, "--duration", "300", "--set", "output.every=50", NULL };
	int n = 8;
	for (int i = 0; extra[i]; i++)
		args[n++] = extra[i];
	args[n] = NULL;
	char *err = NULL;
	int rc = umb_test_run_argv(NULL, &err, args);
	if (rc)
		g_error("umbra sim failed (%d): %s", rc, err);
	g_free(err);
	char *csv = g_build_filename(out, "hst.csv", NULL);
	g_free(out);
	return csv;
}

static char *utc_at(double t_s)
{
	int s = (int)lround(t_s);
	g_assert_cmpfloat(fabs(t_s - s), <, 1e-9);
	return g_strdup_printf("2024-06-21T%02d:%02d:%02d", s / 3600, s / 60 % 60, s % 60);
}

/* The Earth's rotation axis in GCRF at the epoch (ITRF z through umbra env frames). */
static void pole_gcrf(double p[3])
{
	char *out = NULL;
	g_assert_cmpint(umb_test_run(&out, NULL, "env", "frames", "--utc", "2024-06-21T00:00:00", "--itrf",
				     "0,0,6378137", NULL), ==, 0);
	umb_test_json_nums(out, "r_gcrf_m", p, 3);
	umb_v3_normalize(p, p);
	g_free(out);
}

static void test_drag_with_wind(void)
{
	const char *extra[] = { "--set", "spacecraft.drag_table=" AREA, "--set", "spacecraft.srp_table=" AREA,
				"--set", "spacecraft.mesh=", "--set", "spacecraft.cd=2.4", "--set", "spacecraft.cr=1.3",
				"--set", "environment.winds=hwm14", "--set", "environment.ap=" AP,
				"--set", "output.channels=time,r_i,v_i,q_bi,wind_i,density,dyn_pressure,flow_b,f_drag_b,"
					 "area_flow",
				NULL };
	const double cd = 2.4;
	char *path = run("wind", extra);
	struct umb_test_csv c;
	umb_test_csv_read(path, &c);
	g_assert_cmpint(c.nrow, ==, 61);
	double pole[3], w_i[3];
	pole_gcrf(pole);
	umb_v3_scale(w_i, pole, UMB_EARTH_OMEGA_RAD_S);
	int kt = umb_test_csv_col(&c, "time_s"), kr = umb_test_csv_col(&c, "r_i_x_m"), kv = umb_test_csv_col(&c, "v_i_x_m_s"), kq = umb_test_csv_col(&c, "q_bi_w"),
	    kw = umb_test_csv_col(&c, "wind_i_x_m_s"), kd = umb_test_csv_col(&c, "density_kg_m3"), kp = umb_test_csv_col(&c, "dyn_pressure_Pa"),
	    kf = umb_test_csv_col(&c, "flow_b_x"), kF = umb_test_csv_col(&c, "f_drag_b_x_N"), ka = umb_test_csv_col(&c, "area_flow_m2");
	double worst = 0, wmin = INFINITY, shift = INFINITY;
	for (int r = 0; r < c.nrow; r++) {
		double ri[3], vi[3], q[4], wind[3], rot[3], vrel[3], vrel0[3], dcm[3][3], u[3];
		for (int i = 0; i < 3; i++) {
			ri[i] = umb_test_csv_at(&c, r, kr + i);
			vi[i] = umb_test_csv_at(&c, r, kv + i);
			wind[i] = umb_test_csv_at(&c, r, kw + i);
		}
		for (int i = 0; i < 4; i++)
			q[i] = umb_test_csv_at(&c, r, kq + i);
		umb_v3_cross(rot, w_i, ri);
		umb_v3_sub(vrel0, vi, rot);
		umb_v3_sub(vrel, vrel0, wind);
		double s = umb_v3_norm(vrel), rho = umb_test_csv_at(&c, r, kd), qdyn = 0.5 * rho * s * s;
		/* the wind is horizontal (geodetic up is within 0.2 deg of radial) */
		g_assert_cmpfloat(fabs(umb_v3_dot(wind, ri)) / umb_v3_norm(ri), <, 4e-3 * umb_v3_norm(wind));
		wmin = fmin(wmin, umb_v3_norm(wind));
		/* how much the wind moves the dynamic pressure: far above the tolerance */
		shift = fmin(shift, fabs(0.5 * rho * umb_v3_dot(vrel0, vrel0) - qdyn) / qdyn);
		umb_q_to_dcm(dcm, q);
		umb_m3_mul_v3(u, dcm, vrel);
		umb_v3_scale(u, u, 1.0 / s);
		double e = fabs(umb_test_csv_at(&c, r, kp) - qdyn) / qdyn;
		double fn = qdyn * cd * umb_test_csv_at(&c, r, ka);
		for (int i = 0; i < 3; i++) {
			e = fmax(e, fabs(umb_test_csv_at(&c, r, kf + i) - u[i]));
			e = fmax(e, fabs(umb_test_csv_at(&c, r, kF + i) + fn * u[i]) / fn);
		}
		if (!(e < 1e-9))
			g_error("t = %g s: drag at v - omega x r - wind off by %.3g (rel)", umb_test_csv_at(&c, r, kt), e);
		worst = fmax(worst, e);
	}
	g_assert_cmpfloat(wmin, >, 1.0);
	g_assert_cmpfloat(shift, >, 1e-4);
	g_test_message("VALIDATION|HWM14 winds in the simulator's drag|q = rho norm(v - omega x r - wind)^2 / 2, "
		       "F = -q cd A u at the logged wind_i (HST orbit, area table)|%d|%.2g|1e-9|rel",
		       c.nrow, worst);
	g_test_message("wind 540 km: |wind| >= %.1f m/s, dynamic pressure moved by >= %.2g", wmin, shift);

	/* wind_i = umbra env hwm at the step, north/east rotated to GCRF */
	const int rows[] = { 0, 30, 60 };
	for (size_t k = 0; k < G_N_ELEMENTS(rows); k++) {
		int r = rows[k];
		double t = umb_test_csv_at(&c, r, kt), geo[3], n_e[2], itrf_w[3];
		char *utc = utc_at(t), *out = NULL;
		char *rt = umb_test_strdup_printf_c("%.17g,%.17g,%.17g", umb_test_csv_at(&c, r, kr), umb_test_csv_at(&c, r, kr + 1),
						    umb_test_csv_at(&c, r, kr + 2));
		char *wt = umb_test_strdup_printf_c("%.17g,%.17g,%.17g", umb_test_csv_at(&c, r, kw), umb_test_csv_at(&c, r, kw + 1),
						    umb_test_csv_at(&c, r, kw + 2));
		g_assert_cmpint(umb_test_run(&out, NULL, "env", "frames", "--utc", utc, "--gcrf", rt, NULL), ==, 0);
		umb_test_json_nums(out, "lat_deg", &geo[0], 1);
		umb_test_json_nums(out, "lon_deg", &geo[1], 1);
		umb_test_json_nums(out, "h_m", &geo[2], 1);
		g_free(out);
		g_assert_cmpint(umb_test_run(&out, NULL, "env", "frames", "--utc", utc, "--gcrf", wt, NULL), ==, 0);
		umb_test_json_nums(out, "r_itrf_m", itrf_w, 3);
		g_free(out);
		char *doy = g_strdup_printf("%d", EPOCH_DOY);
		char *sec = umb_test_strdup_printf_c("%.17g", t);
		char *alt = umb_test_strdup_printf_c("%.17g", geo[2] / 1000.0);
		char *lat = umb_test_strdup_printf_c("%.17g", geo[0]);
		char *lon = umb_test_strdup_printf_c("%.17g", geo[1]);
		g_assert_cmpint(umb_test_run(&out, NULL, "env", "hwm", "--doy", doy, "--sec", sec, "--alt-km", alt,
					     "--lat", lat, "--lon", lon, "--ap", AP, "--json", NULL), ==, 0);
		umb_test_json_nums(out, "meridional_m_s", &n_e[0], 1);
		umb_test_json_nums(out, "zonal_m_s", &n_e[1], 1);
		g_free(out);
		double la = geo[0] * G_PI / 180, lo = geo[1] * G_PI / 180;
		double north = -sin(la) * cos(lo) * itrf_w[0] - sin(la) * sin(lo) * itrf_w[1] + cos(la) * itrf_w[2];
		double east = -sin(lo) * itrf_w[0] + cos(lo) * itrf_w[1];
		umb_assert_abs(north, n_e[0], 1e-6, "wind_i north = umbra env hwm meridional (m/s)");
		umb_assert_abs(east, n_e[1], 1e-6, "wind_i east = umbra env hwm zonal (m/s)");
		g_free(utc); g_free(rt); g_free(wt); g_free(doy); g_free(sec); g_free(alt); g_free(lat); g_free(lon);
	}
	umb_test_csv_free(&c);
	g_free(path);
}

/* winds = none: the numbers of a scenario without the key, wind_i zero. */
static void test_none_unchanged(void)
{
	const char *ch = "output.channels=time,r_i,v_i,q_bi,f_drag_b,dyn_pressure,flow_b";
	const char *a[] = { "--set", ch, NULL };
	const char *b[] = { "--set", ch, "--set", "environment.winds=none", NULL };
	const char *z[] = { "--set", "output.channels=time,wind_i", "--set", "environment.winds=none", NULL };
	char *pa = run("default", a), *pb = run("none", b), *pz = run("zero", z);
	struct umb_test_csv ca, cb, cz;
	umb_test_csv_read(pa, &ca);
	umb_test_csv_read(pb, &cb);
	umb_test_csv_read(pz, &cz);
	g_assert_cmpstr(ca.data, ==, cb.data);
	for (int r = 0; r < cz.nrow; r++)
		for (int i = 1; i < 4; i++)
			g_assert_cmpfloat(umb_test_csv_at(&cz, r, i), ==, 0.0);
	umb_test_csv_free(&ca);
	umb_test_csv_free(&cb);
	umb_test_csv_free(&cz);
	g_free(pa);
	g_free(pb);
	g_free(pz);
}

/* A run across the end of 2024 (the day of year goes 366 -> 1 on the
 * calendar path): the wind stays finite, non-zero and smooth. */
static void test_new_year(void)
{
	const char *extra[] = { "--set", "simulation.epoch=2024-12-31T23:58:00", "--set", "environment.winds=hwm14",
				"--set", "output.channels=time,wind_i", NULL };
	char *path = run("newyear", extra);
	struct umb_test_csv c;
	umb_test_csv_read(path, &c);
	g_assert_cmpint(c.nrow, ==, 61);
	double prev[3] = { 0 };
	for (int r = 0; r < c.nrow; r++) {
		double w[3] = { umb_test_csv_at(&c, r, 1), umb_test_csv_at(&c, r, 2), umb_test_csv_at(&c, r, 3) }, d[3];
		g_assert_cmpfloat(umb_v3_norm(w), >, 1.0);
		umb_v3_sub(d, w, prev);
		if (r > 0 && !(umb_v3_norm(d) < 5.0))
			g_error("t = %g s: wind_i jumps by %.2f m/s in 5 s", umb_test_csv_at(&c, r, 0), umb_v3_norm(d));
		umb_v3_copy(prev, w);
	}
	umb_test_csv_free(&c);
	g_free(path);
}

static void test_refused(void)
{
	const char *bad[][2] = { { "environment.winds=hwm07", "winds" } };
	for (size_t i = 0; i < G_N_ELEMENTS(bad); i++) {
		char *out = g_build_filename(tmpdir, "bad", NULL), *e = NULL;
		const char *args[] = { "sim", SCEN, "-o", out, "--duration", "1", "--set", bad[i][0], NULL };
		int rc = umb_test_run_argv(NULL, &e, args);
		if (rc != 2 || !strstr(e, bad[i][1]))
			g_error("%s: expected exit 2 and '%s', got %d: %s", bad[i][0], bad[i][1], rc, e);
		g_assert_false(g_file_test(out, G_FILE_TEST_EXISTS));
		g_free(e);
		g_free(out);
	}
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	tmpdir = g_dir_make_tmp("umbra-hwm14-sim-XXXXXX", NULL);
	g_test_add_func("/hwm14-sim/drag-with-wind", test_drag_with_wind);
	g_test_add_func("/hwm14-sim/none-unchanged", test_none_unchanged);
	g_test_add_func("/hwm14-sim/new-year", test_new_year);
	g_test_add_func("/hwm14-sim/refused", test_refused);
	int rc = g_test_run();
	char *cmd = g_strdup_printf("rm -rf '%s'", tmpdir);
	if (system(cmd)) {}
	g_free(cmd);
	return rc;
}
