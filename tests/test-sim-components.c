/* umbra sim with components (umbra/component.h) through the executable:
 * a [star_tracker] group adds the camera to the example scenario, its
 * channels appear in the CSV (NaN columns without the group), the run is
 * reproducible bit for bit, its error channel agrees with the measured and
 * true quaternions, and bad component keys or catalogues are errors naming
 * the group and key, exit 2, nothing written. */
#include <math.h>
#include <string.h>

#include <glib.h>
#include <glib/gstdio.h>

#include "testutil.h"
#include "umbra/vecmath.h"

#define SCEN "data/scenarios/kepler-leo-pd.ini"
#define CHANNELS "output.channels=time,q_bi,st_q_bi,st_dq,st_err_b,st_n_stars,st_valid"

static char *tmpdir;

/* Run SCEN for 20 s with extra --set arguments into out/; returns the CSV text. */
static char *run(const char *out_name, const char *const *sets)
{
	char *out = g_build_filename(tmpdir, out_name, NULL), *csv = g_build_filename(out, "kepler.csv", NULL), *text;
	const char *args[40] = { "sim", SCEN, "-o", out, "--duration", "20", "--set", CHANNELS, "--set", "output.every=1" };
	int n = 10;
	for (int i = 0; sets && sets[i]; i++)
		args[n++] = sets[i];
	args[n] = NULL;
	g_assert_cmpint(umb_test_run_argv(NULL, NULL, args), ==, 0);
	g_assert_true(g_file_get_contents(csv, &text, NULL, NULL));
	g_free(csv);
	g_free(out);
	return text;
}

/* Data rows of a CSV (comment lines and the header dropped). */
static char **rows(const char *text, char **header)
{
	char **lines = g_strsplit(text, "\n", -1);
	GPtrArray *r = g_ptr_array_new();
	int seen_header = 0;
	for (int i = 0; lines[i]; i++) {
		if (!*lines[i] || lines[i][0] == '#')
			continue;
		if (!seen_header) {
			*header = g_strdup(lines[i]);
			seen_header = 1;
			continue;
		}
		g_ptr_array_add(r, g_strdup(lines[i]));
	}
	g_strfreev(lines);
	g_ptr_array_add(r, NULL);
	return (char **)g_ptr_array_free(r, FALSE);
}

static void test_star_tracker_channels(void)
{
	const char *st[] = { "--set", "star_tracker.q_sb=0.7071067811865476,0.7071067811865476,0,0", "--set",
			     "star_tracker.centroid_sigma_px=0.2", NULL };
	char *a = run("st-a", st), *b = run("st-b", st), *header = NULL;
	char **r = rows(a, &header);
	int n = 0;
	/* reproducible bit for bit (same scenario, same seed) */
	g_assert_cmpstr(a, ==, b);
	g_assert_cmpstr(header, ==, "time_s,q_bi_w,q_bi_x,q_bi_y,q_bi_z,st_q_bi_w,st_q_bi_x,st_q_bi_y,st_q_bi_z,"
				    "st_dq_w,st_dq_x,st_dq_y,st_dq_z,st_err_b_x_rad,st_err_b_y_rad,st_err_b_z_rad,st_n_stars,st_valid");
	for (; r[n]; n++) {
		double v[18], qt[4], qc[4], dq[4];
		char **f = g_strsplit(r[n], ",", -1);
		g_assert_cmpuint(g_strv_length(f), ==, 18);
		for (int i = 0; i < 18; i++)
			v[i] = g_ascii_strtod(f[i], NULL);
		g_strfreev(f);
		g_assert_cmpfloat(v[17], ==, 1);   /* valid: the camera looks away from Sun and Earth */
		g_assert_cmpfloat(v[16], >=, 3);
		/* st_dq = st_q_bi (x) conj(q_bi) of the same instant; st_err_b = 2 dq_v */
		memcpy(qt, v + 1, sizeof qt);
		umb_q_conj(qc, qt);
		umb_q_mul(dq, v + 5, qc);
		if (dq[0] < 0)
			for (int i = 0; i < 4; i++)
				dq[i] = -dq[i];
		for (int i = 0; i < 4; i++)
			umb_assert_abs(v[9 + i], dq[i], 1e-12, "st_dq from the CSV quaternions");
		for (int i = 0; i < 3; i++)
			umb_assert_abs(v[13 + i], 2 * dq[1 + i], 1e-12, "st_err_b = 2 dq_v");
		/* 0.2 px in a 20-degree field of 1024 px: ~3.4 urad per star, tens of
		 * stars: well below 1e-3 rad on every axis */
		g_assert_cmpfloat(sqrt(v[13] * v[13] + v[14] * v[14] + v[15] * v[15]), <, 1e-3);
		g_assert_cmpfloat(sqrt(v[13] * v[13] + v[14] * v[14] + v[15] * v[15]), >, 0);
	}
	g_assert_cmpint(n, ==, 201);
	g_strfreev(r);
	g_free(header);
	g_free(a);
	g_free(b);

	/* two heads (the second looking along body -y): both see stars, the
	 * fused count is their sum */
	{
		const char *st2[] = { "--set", "star_tracker.q_sb=0.7071067811865476,0.7071067811865476,0,0", "--set",
				      "star_tracker.heads=2", "--set", "star_tracker.q_sb_2=0.7071067811865476,-0.7071067811865476,0,0",
				      "--set", "output.channels=time,st_n_stars,st_valid,st_head_stars,st_head_ok", NULL };
		char *t = run("st-two", st2);
		char **rr = rows(t, &header);
		g_assert_cmpstr(header, ==, "time_s,st_n_stars,st_valid,st_head_stars_1,st_head_stars_2,st_head_stars_3,"
					    "st_head_ok_1,st_head_ok_2,st_head_ok_3");
		for (int k = 0; rr[k]; k++) {
			double v[9];
			char **f = g_strsplit(rr[k], ",", -1);
			for (int i = 0; i < 9; i++)
				v[i] = g_ascii_strtod(f[i], NULL);
			g_strfreev(f);
			g_assert_cmpfloat(v[2], ==, 1);
			g_assert_cmpfloat(v[1], ==, v[3] + v[4] + v[5]);
			g_assert_cmpfloat(v[5], ==, 0);
			g_assert_cmpfloat(v[8], ==, 0);
			g_assert_cmpfloat(v[3] * v[6] + v[4] * v[7], >, 0);
		}
		g_strfreev(rr);
		g_free(header);
		g_free(t);
	}

	/* the Sun sensor, magnetometer and Earth sensor in a run: their channels,
	 * valid flags 0 or 1, a unit Sun vector when valid */
	{
		const char *sens[] = { "--set", "sun_sensor.noise_A=1e-6", "--set", "magnetometer.noise_T=1e-8", "--set",
				       "earth_sensor.fov_deg=90", "--set",
				       "output.channels=time,ss_sun_b,ss_valid,ss_current,mgm_b_b,es_valid,es_nadir_b", NULL };
		char *t = run("sensors", sens);
		char **rr = rows(t, &header);
		g_assert_cmpstr(header, ==, "time_s,ss_sun_b_x,ss_sun_b_y,ss_sun_b_z,ss_valid,ss_current_1_A,ss_current_2_A,"
					    "ss_current_3_A,ss_current_4_A,ss_current_5_A,ss_current_6_A,mgm_b_b_x_T,mgm_b_b_y_T,"
					    "mgm_b_b_z_T,es_valid,es_nadir_b_x,es_nadir_b_y,es_nadir_b_z");
		int n_ss = 0;
		for (int k = 0; rr[k]; k++) {
			double v[18];
			char **f = g_strsplit(rr[k], ",", -1);
			g_assert_cmpuint(g_strv_length(f), ==, 18);
			for (int i = 0; i < 18; i++)
				v[i] = g_ascii_strtod(f[i], NULL);
			g_strfreev(f);
			g_assert_true(v[4] == 0 || v[4] == 1);
			g_assert_true(v[14] == 0 || v[14] == 1);
			if (v[4] == 1) {
				umb_assert_abs(sqrt(v[1] * v[1] + v[2] * v[2] + v[3] * v[3]), 1, 1e-12, "unit Sun estimate");
				n_ss++;
			}
			/* LEO field: 20 to 60 uT */
			double bm = sqrt(v[11] * v[11] + v[12] * v[12] + v[13] * v[13]);
			g_assert_cmpfloat(bm, >, 1.5e-5);
			g_assert_cmpfloat(bm, <, 7e-5);
		}
		g_assert_cmpint(n_ss, >, 0);
		g_strfreev(rr);
		g_free(header);
		g_free(t);
	}

	/* thrusters instead of wheels: the body torque is the thrusters' (the
	 * ideal torque command replaced), the selection meets the command,
	 * the impulse grows */
	{
		const char *thr[] = { "--set", "wheels.count=0", "--set", "wheels.axes=", "--set", "wheels.h0_Nms=",
				      "--set", "thrusters.count=6", "--set",
				      "thrusters.positions_m=0,0.5,0,0,-0.5,0,0,0,0.5,0,0,-0.5,0.5,0,0,-0.5,0,0", "--set",
				      "thrusters.directions=1,0,0,1,0,0,0,1,0,0,1,0,0,0,1,0,0,1", "--set", "thrusters.thrust_N=5",
				      "--set", "output.channels=time,t_ctrl_b,thr_torque_b,thr_residual_b,thr_impulse", NULL };
		char *t = run("thrusters", thr);
		char **rr = rows(t, &header);
		double last = 0;
		for (int k = 0; rr[k]; k++) {
			double v[11];
			char **f = g_strsplit(rr[k], ",", -1);
			g_assert_cmpuint(g_strv_length(f), ==, 11);
			for (int i = 0; i < 11; i++)
				v[i] = g_ascii_strtod(f[i], NULL);
			g_strfreev(f);
			for (int i = 0; i < 3; i++)
				umb_assert_abs(v[1 + i], v[4 + i], 1e-15, "body torque = thrusters' torque");
			/* the selection meets the command (residual 0), or beyond the 5 N it is scaled
			 * as a whole (umb_thr_limit): the residual (1 - f) tau is along the torque f tau */
			{
				const double *tq = v + 4, *res = v + 7;
				double cx = tq[1] * res[2] - tq[2] * res[1], cy = tq[2] * res[0] - tq[0] * res[2],
				       cz = tq[0] * res[1] - tq[1] * res[0];
				double nt = sqrt(tq[0] * tq[0] + tq[1] * tq[1] + tq[2] * tq[2]);
				double nr = sqrt(res[0] * res[0] + res[1] * res[1] + res[2] * res[2]);
				if (nr > 1e-12) {
					umb_assert_abs(sqrt(cx * cx + cy * cy + cz * cz) / (nt * nr), 0, 1e-12,
						       "saturated: the residual along the torque");
					g_assert_cmpfloat(tq[0] * res[0] + tq[1] * res[1] + tq[2] * res[2], >, 0);
				}
			}
			g_assert_cmpfloat(v[10], >=, last);
			last = v[10];
		}
		g_assert_cmpfloat(last, >, 0);
		g_strfreev(rr);
		g_free(header);
		g_free(t);
	}

	/* without the group the channels are NaN */
	a = run("st-none", NULL);
	r = rows(a, &header);
	g_assert_nonnull(strstr(r[0], ",nan,nan,nan,nan,"));
	g_strfreev(r);
	g_free(header);
	g_free(a);
}

/* Column index of name in a CSV header (-1: absent). */
static int column(const char *header, const char *name)
{
	char **h = g_strsplit(header, ",", -1);
	int c = -1;
	for (int i = 0; h[i]; i++)
		if (!strcmp(h[i], name))
			c = i;
	g_strfreev(h);
	return c;
}

static double field(const char *row, int col)
{
	char **f = g_strsplit(row, ",", -1);
	double v = g_ascii_strtod(f[col], NULL);
	g_strfreev(f);
	return v;
}

/* The IMU measures the body rate; adding it leaves the star tracker's
 * noise alone (own generator per component), with the controller off so
 * the truth does not depend on the measurements. */
static void test_imu_and_noise_streams(void)
{
	const char *st[] = { "--set", "controller.law=none", "--set", "attitude.w_b_rad_s=0.01,-0.02,0.005", "--set",
			     "star_tracker.q_sb=0.7071067811865476,0.7071067811865476,0,0", "--set",
			     "output.channels=time,rate_b,st_err_b,imu_w_b,imu_dtheta", NULL };
	const char *both[] = { "--set", "controller.law=none", "--set", "attitude.w_b_rad_s=0.01,-0.02,0.005", "--set",
			       "star_tracker.q_sb=0.7071067811865476,0.7071067811865476,0,0", "--set",
			       "output.channels=time,rate_b,st_err_b,imu_w_b,imu_dtheta", "--set",
			       "imu.gyro_arw_rad_sqrt_s=1e-5", "--set", "imu.gyro_bias_rad_s=1e-4,0,0", NULL };
	char *a = run("imu-a", st), *b = run("imu-b", both), *ha = NULL, *hb = NULL;
	char **ra = rows(a, &ha), **rb = rows(b, &hb);
	int ce = column(ha, "st_err_b_x_rad"), cw = column(hb, "imu_w_b_x_rad_s"), cr = column(hb, "rate_b_x_rad_s");
	int cy = column(hb, "imu_w_b_y_rad_s"), cry = column(hb, "rate_b_y_rad_s");
	double sx = 0, sy = 0;
	int n = 0;
	g_assert_cmpint(ce, >, 0);
	g_assert_cmpint(cw, >, 0);
	for (; ra[n] && rb[n]; n++) {
		for (int k = 0; k < 3; k++)
			g_assert_cmpfloat(field(ra[n], ce + k), ==, field(rb[n], ce + k));
		/* without the IMU group its channels are NaN */
		g_assert_true(isnan(field(ra[n], cw)));
		if (n > 0) { /* row 0 is before the first sample */
			sx += field(rb[n], cw) - field(rb[n], cr);
			sy += field(rb[n], cy) - field(rb[n], cry);
		}
	}
	g_assert_cmpint(n, ==, 201);
	/* x: bias 1e-4 rad/s; ARW 1e-5 rad/sqrt(s) at 0.1 s is 3.2e-5 rad/s per
	 * sample, 2.2e-6 over the 200-sample mean (5 sigma: 1.1e-5).  The rate
	 * changes over a step by less than 1e-7 rad/s (torque-free, slow). */
	umb_assert_abs(sx / (n - 1), 1e-4, 1.2e-5, "IMU x rate error mean = bias");
	umb_assert_abs(sy / (n - 1), 0, 1.2e-5, "IMU y rate error mean");
	g_strfreev(ra);
	g_strfreev(rb);
	g_free(ha);
	g_free(hb);
	g_free(a);
	g_free(b);
}

/* The nano-satellite detumbling scenario as shipped: B-dot through the
 * magnetorquer model brings 10 deg/s below 0.5 deg/s within three orbits
 * (the criterion) and stays there through the third orbit; the dipole stays within the
 * torquers' 0.2 A m^2. */
static void test_nanosat_detumble(void)
{
	char *out = g_build_filename(tmpdir, "nanosat", NULL), *csv = g_build_filename(out, "nanosat.csv", NULL);
	char *text = NULL, *header = NULL, **r;
	const char *args[] = { "sim", "data/scenarios/nanosat-detumble.ini", "-o", out, NULL };
	const double orbit_s = 5801, limit = 0.5 * M_PI / 180;
	double first_below = -1, worst_after = 0, w0 = 0, m_max = 0;
	int cw, cm, n;
	g_assert_cmpint(umb_test_run_argv(NULL, NULL, args), ==, 0);
	g_assert_true(g_file_get_contents(csv, &text, NULL, NULL));
	r = rows(text, &header);
	cw = column(header, "rate_b_x_rad_s");
	cm = column(header, "mtq_m_b_x_Am2");
	g_assert_cmpint(cw, >, 0);
	g_assert_cmpint(cm, >, 0);
	for (n = 0; r[n]; n++) {
		double t = field(r[n], 0), w[3], rate;
		for (int i = 0; i < 3; i++) {
			w[i] = field(r[n], cw + i);
			m_max = fmax(m_max, fabs(field(r[n], cm + i)));
		}
		rate = umb_v3_norm(w);
		if (n == 0)
			w0 = rate;
		if (first_below < 0 && rate < limit)
			first_below = t;
		if (t >= 2 * orbit_s)
			worst_after = fmax(worst_after, rate);
	}
	g_test_message("VALIDATION|nano-satellite detumbling, B-dot|rate below 0.5 deg/s within 3 orbits (issue 10): "
		       "reached after %.0f s = %.2f orbits, worst in the third orbit %.3f deg/s|1|%.3f|0.5|deg/s",
		       first_below, first_below / orbit_s, worst_after * 180 / M_PI, worst_after * 180 / M_PI);
	umb_assert_rel(w0, 10 * M_PI / 180, 1e-4, "initial tumble 10 deg/s");
	g_assert_cmpfloat(first_below, >, 0);
	g_assert_cmpfloat(first_below, <, 3 * orbit_s);
	g_assert_cmpfloat(worst_after, <, limit);
	g_assert_cmpfloat(m_max, <=, 0.2 + 1e-12);
	g_assert_cmpfloat(m_max, >, 0.19); /* it saturates while tumbling */
	g_strfreev(r);
	g_free(header);
	g_free(text);
	g_free(csv);
	g_free(out);
}

static void expect_error(const char *want, const char *const *sets)
{
	char *out = g_build_filename(tmpdir, "bad", NULL), *e = NULL, *csv = g_build_filename(out, "kepler.csv", NULL);
	const char *args[32] = { "sim", SCEN, "-o", out, "--duration", "1" };
	int n = 6;
	for (int i = 0; sets[i]; i++)
		args[n++] = sets[i];
	args[n] = NULL;
	int rc = umb_test_run_argv(NULL, &e, args);
	if (rc != 2 || !strstr(e, want))
		g_error("expected exit 2 and '%s', got %d: %s", want, rc, e);
	g_assert_false(g_file_test(csv, G_FILE_TEST_EXISTS));
	g_free(csv);
	g_free(e);
	g_free(out);
}

static void test_bad_input(void)
{
	char *cat = g_build_filename(tmpdir, "bad-stars.csv", NULL), *set_cat = g_strdup_printf("star_tracker.catalog=%s", cat);
	const char *fov[] = { "--set", "star_tracker.fov_deg=0", NULL };
	const char *key[] = { "--set", "star_tracker.fov=20", NULL };
	const char *fmt[] = { "--set", "star_tracker.catalog_format=tycho", NULL };
	const char *q[] = { "--set", "star_tracker.q_sb=0.5,0,0,0", NULL };
	const char *badcat[] = { "--set", set_cat, NULL };
	const char *chan[] = { "--set", "output.channels=time,st_q_bj", NULL };
	const char *mtq_both[] = { "--set", "spacecraft.mtq_max_Am2=1", "--set", "magnetorquer.max_dipole_Am2=1", NULL };
	const char *mtq_zero[] = { "--set", "magnetorquer.max_dipole_Am2=0", NULL };
	const char *friction[] = { "--set", "wheels.count=0", "--set", "wheels.axes=", "--set", "wheels.h0_Nms=", "--set",
				   "wheel_friction.coulomb_Nm=1e-3", NULL };
	const char *imu[] = { "--set", "imu.gyro_bias_tau_min_s=100", "--set", "imu.gyro_bias_tau_max_s=10", "--set",
			      "imu.gyro_bias_instability_rad_s=1e-6", NULL };
	const char *imu_range[] = { "--set", "imu.gyro_misalign_rad=0,0,0,0,0", NULL };
	const char *head2[] = { "--set", "star_tracker.heads=2", "--set", "star_tracker.q_sb_2=0.5,0,0,0", NULL };
	const char *heads4[] = { "--set", "star_tracker.heads=4", NULL };
	const char *planar[] = { "--set", "wheels.axes=1,0,0,0,1,0,0.7071067811865476,0.7071067811865476,0", NULL };
	const char *jit[] = { "--set", "wheel_jitter.positions_m=1,2,3", NULL };
	const char *thr1[] = { "--set", "thrusters.count=1", NULL };
	const char *thr_n[] = { "--set", "thrusters.count=2", NULL };
	const char *ss_fov[] = { "--set", "sun_sensor.fov_deg=0", NULL };
	const char *ss_type[] = { "--set", "sun_sensor.type=medium", NULL };
	const char *es_fov[] = { "--set", "earth_sensor.fov_deg=0", NULL };
	const char *mgm_dip[] = { "--set", "magnetometer.residual_dipole_Am2=0.1,0,0", NULL };
	const char *mgm_mtq[] = { "--set", "magnetometer.mtq_field=true", NULL };
	g_assert_true(g_file_set_contents(cat, "HR,ra_deg,dec_deg,vmag,pm_ra_arcsec_yr,pm_dec_arcsec_yr\n"
					       "1,10.5,20,3.1,0,0\n2,11.5,20,2.x,0,0\n", -1, NULL));
	expect_error("[star_tracker] fov_deg = 0: outside [0.1, 120] deg", fov);
	expect_error("[star_tracker] unknown key 'fov'", key);
	expect_error("[star_tracker] catalog_format = 'tycho': must be one of bsc5|hip2", fmt);
	expect_error("[star_tracker] q_sb: not a unit quaternion", q);
	expect_error("[star_tracker] catalog: ", badcat);
	expect_error("bad-stars.csv:3: column 4 'vmag': '2.x' is not a number", badcat);
	expect_error("unknown channel 'st_q_bj'", chan);
	expect_error("[spacecraft] mtq_max_Am2 and [magnetorquer]: the ideal torquers and the model would both act", mtq_both);
	expect_error("[wheel_friction] the spacecraft has no wheels", friction);
	expect_error("[magnetorquer] max_dipole_Am2 = 0: outside", mtq_zero);
	expect_error("[imu] gyro_bias_tau_min_s = 100 exceeds gyro_bias_tau_max_s = 10", imu);
	expect_error("[imu] gyro_misalign_rad = '0,0,0,0,0': expected 6 comma-separated numbers", imu_range);
	expect_error("[star_tracker] q_sb_2: mounting of head 2: not a unit quaternion", head2);
	expect_error("[star_tracker] heads = 4: outside [1, 3]", heads4);
	expect_error("[wheels] axes: the 3 wheel axes span 2 dimensions: no torque about (0.0000, 0.0000, 1.0000) body "
		     "for [controller] law = quaternion-pd", planar);
	expect_error("[wheel_jitter] positions_m: 3 numbers for 3 wheels", jit);
	expect_error("[thrusters] positions_m, directions: the 1 thrusters cannot produce a torque along", thr1);
	expect_error("[thrusters] positions_m: 3 numbers for 2 thrusters", thr_n);
	expect_error("[sun_sensor] fov_deg = 0: outside [0.1, 90] deg", ss_fov);
	expect_error("[sun_sensor] type = 'medium': must be one of coarse|fine", ss_type);
	expect_error("[earth_sensor] fov_deg = 0: outside [0.1, 90] deg", es_fov);
	expect_error("[magnetometer] residual_position_m: the residual dipole sits on the sensor", mgm_dip);
	expect_error("[magnetometer] mtq_position_m: the torquers' dipole sits on the sensor", mgm_mtq);
	g_remove(cat);
	g_free(set_cat);
	g_free(cat);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	tmpdir = g_dir_make_tmp("umbra-sim-comp-XXXXXX", NULL);
	g_test_add_func("/sim-components/star-tracker/channels", test_star_tracker_channels);
	g_test_add_func("/sim-components/imu-and-noise-streams", test_imu_and_noise_streams);
	g_test_add_func("/sim-components/nanosat-detumble", test_nanosat_detumble);
	g_test_add_func("/sim-components/bad-input", test_bad_input);
	int rc = g_test_run();
	char *rm[] = { "rm", "-rf", tmpdir, NULL };
	g_spawn_sync(NULL, rm, NULL, G_SPAWN_SEARCH_PATH, NULL, NULL, NULL, NULL, NULL, NULL);
	g_free(tmpdir);
	return rc;
}
