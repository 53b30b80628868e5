/* The compact telescope satellite (data/scenarios/telescope-pointing.ini): four wheels
 * in a pyramid, star tracker + IMU + multiplicative EKF feeding the quaternion-PD
 * controller; a 30 deg [slew] from rest (20 s hold, then 0.5 deg/s, 0.025 deg/s^2:
 * T = theta / w + w / a = 80 s), then inertial fine pointing.  Checked: umbra analyze
 * measures against the slew reference (slew_q_ref_bi) and the body tracks it within
 * 0.01 deg all along; against the fixed end attitude it settles when the reference ends
 * (t = 20 + 80 s); the APE it holds from 400 s on, the EKF's knowledge error and its
 * NEES, the wheels within their limits. */
#include <glib.h>
#include <math.h>
#include <string.h>

#include "testutil.h"
#include "test_csv.h"

static double json_after(const char *json, const char *a, const char *b, const char *c)
{
	const char *p = strstr(json, a);
	g_assert_nonnull(p);
	if (b)
		p = strstr(p, b);
	g_assert_nonnull(p);
	if (c)
		p = strstr(p, c);
	g_assert_nonnull(p);
	p = strchr(p, ':') + 1;
	double v;
	g_assert_cmpint(umb_test_sscanf_c(p, "%lg", &v), ==, 1);
	return v;
}

static void test_telescope(void)
{
	char *dir = g_dir_make_tmp("umbra-telescope-XXXXXX", NULL), *csv = g_build_filename(dir, "telescope.csv", NULL);
	char *out = NULL;
	const char *sim[] = { "sim", "data/scenarios/telescope-pointing.ini", "-o", dir, "--quiet", NULL };
	g_assert_cmpint(umb_test_run_argv(NULL, NULL, sim), ==, 0);
	const char *an[] = { "analyze", csv, "--from", "400", "--window", "10", "--settle-deg", "0.01", "--json", NULL };
	g_assert_cmpint(umb_test_run_argv(&out, NULL, an), ==, 0);
	double ape = json_after(out, "\"ape\"", "\"angle\"", "\"max_rad\"");
	double ape95 = json_after(out, "\"ape\"", "\"angle\"", "\"p95_rad\"");
	double rpe = json_after(out, "\"rpe\"", "\"angle\"", "\"max_rad\"");
	double ake95 = json_after(out, "\"ake\"", "\"angle\"", "\"p95_rad\"");
	double settle = json_after(out, "\"settling\"", "\"time_s\"", NULL);
	double hmax = json_after(out, "\"wheel_max_abs_Nms\"", NULL, NULL);
	g_test_message("telescope: APE max %.2f arcsec (p95 %.2f), RPE(10 s) max %.2f arcsec, AKE p95 %.2f arcsec, "
		       "settled within 0.01 deg at %.1f s, wheel peak %.3f N m s",
		       ape * 206264.8, ape95 * 206264.8, rpe * 206264.8, ake95 * 206264.8, settle, hmax);
	/* the slew of 30 deg done and held: within 0.01 deg (36 arcsec) from 400 s on
	 * (measured 21.6 arcsec: the PD law has no integral term against the gravity-gradient
	 * and dipole torques); the knowledge within 3 sigma of the tracker's roll (4.5e-5 rad,
	 * the largest of its errors; measured p95 4.0 arcsec) */
	g_assert_cmpfloat(settle, <, 400);
	g_assert_cmpfloat(ape, <, 0.01 * G_PI / 180);
	g_assert_cmpfloat(ape95, <, 30 / 206264.8);
	g_assert_cmpfloat(ake95, <, 3 * 4.5e-5);
	g_assert_cmpfloat(hmax, <, 1.5);
	g_test_message("VALIDATION|telescope satellite, 30 deg slew + fine pointing (star tracker, IMU, EKF, 4 wheels)|APE below 0.01 deg from 400 s (issue 10)|1|%.3g|0.01|deg",
		       ape * 180 / G_PI);
	g_free(out);

	/* the whole run against the slew reference: tracked within 0.01 deg (measured 23
	 * arcsec, the fine-pointing level: the reference's rate and feed-forward torque) */
	const char *an0[] = { "analyze", csv, "--window", "10", "--settle-deg", "0.01", "--json", NULL };
	g_assert_cmpint(umb_test_run_argv(&out, NULL, an0), ==, 0);
	g_assert_nonnull(strstr(out, "slew_q_ref_bi columns"));
	double track = json_after(out, "\"ape\"", "\"angle\"", "\"max_rad\"");
	g_free(out);
	/* against the end attitude: within 0.01 deg when the reference arrives, at 100 s
	 * (the last 0.9 s of braking are within 0.01 deg of the end) */
	const char *an1[] = { "analyze", csv, "--window", "10", "--settle-deg", "0.01", "--target", "1,0,0,0", "--json", NULL };
	g_assert_cmpint(umb_test_run_argv(&out, NULL, an1), ==, 0);
	double settle_end = json_after(out, "\"settling\"", "\"time_s\"", NULL);
	g_test_message("slew: tracking error max %.2f arcsec over the run; at the end attitude from %.1f s (reference ends at 100 s)",
		       track * 206264.8, settle_end);
	g_assert_cmpfloat(track, <, 0.01 * G_PI / 180);
	g_assert_cmpfloat(settle_end, >, 95);
	g_assert_cmpfloat(settle_end, <=, 101);
	g_test_message("VALIDATION|telescope satellite, [slew] 30 deg tracked (quaternion PD with the reference's rate and feed-forward)|APE against the slew reference over the whole run below 0.01 deg|1|%.3g|0.01|deg",
		       track * 180 / G_PI);
	g_free(out);

	/* the EKF: valid from the start; its attitude NEES averaged over the 501 samples of
	 * the fine pointing near the chi-square(3) mean of 3 (measured 3.62): within 1.5 .. 6,
	 * looser than the 99.9 % region of independent samples (2.72 .. 3.30) because the
	 * samples 1 s apart are correlated through the filter (time constant ~70 s), and the
	 * IMU's bias instability is modelled in the filter only as a rate random walk */
	struct umb_test_csv c;
	umb_test_csv_read(csv, &c);
	int c_nees = umb_test_csv_col(&c, "ekf_nees"), c_valid = umb_test_csv_col(&c, "ekf_valid"),
	    c_t = umb_test_csv_col(&c, "time_s");
	double sum = 0;
	int n = 0;
	for (int r = 0; r < c.nrow; r++) {
		g_assert_cmpfloat(umb_test_csv_at(&c, r, c_valid), ==, 1);
		if (umb_test_csv_at(&c, r, c_t) >= 400) {
			sum += umb_test_csv_at(&c, r, c_nees);
			n++;
		}
	}
	g_test_message("EKF NEES mean over %d samples of the fine pointing: %.2f", n, sum / n);
	g_assert_cmpint(n, >, 400);
	g_assert_cmpfloat(sum / n, <, 6);
	g_assert_cmpfloat(sum / n, >, 1.5);
	umb_test_csv_free(&c);
	umb_test_rm_rf(dir);
	g_free(dir);
	g_free(csv);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/sim-telescope/slew-and-fine-pointing", test_telescope);
	return g_test_run();
}
