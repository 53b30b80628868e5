/* The nano-satellite's gravity-gradient capture (data/scenarios/nanosat-gg-capture.ini:
 * the 4 m boom deployed, B-dot on the torquers) against known answers:
 *  - free librations (law off, gravity gradient only, circular orbit, a small rate
 *    relative to the orbit frame): the linearised attitude equations of a rigid body
 *    on a circular orbit (Hughes, Spacecraft Attitude Dynamics, 1986, Ch. 9.3; Wertz
 *    1978, Sec. 17.2) give the pitch frequency w_p = n sqrt(3 (I_x - I_z) / I_y) and,
 *    for I_x = I_y (the yaw neutral, k_3 = 0), the roll frequency
 *    w_r = n sqrt(1 + 3 (I_y - I_z) / I_x), n = sqrt(mu / a^3).  Measured from the
 *    zero crossings over five orbits; tolerance 0.2 %: the amplitude's nonlinear shift
 *    (pitch is a pendulum in 2 theta: (2 theta_0)^2 / 16 = 7e-4 at 3.1 deg) and the
 *    crossings' timing from 5 s samples; with that shift taken into account the pitch
 *    frequency agrees to 1e-4;
 *  - capture: from 0.27 deg/s relative to the orbit frame (more energy than the gravity
 *    gradient holds: it tumbles through the vertical) the magnetic-gg law (B-dot, then
 *    magnetic pointing with libration damping) captures and settles (see test_capture
 *    for the bounds and their reasons);
 *  - settling: with the gravity gradient as the only torque it settles on the vertical. */
#include <glib.h>
#include <math.h>
#include <string.h>

#include "testutil.h"
#include "umbra/frames.h"
#include "umbra/vecmath.h"

#define MU 3.986004418e14
#define A_M 6978137.0
#define IXX 17.49849
#define IZZ 0.058427

struct series {
	int n;
	double *t, (*q)[4], (*r)[3], (*v)[3], (*w)[3];
	double *dist; /* |disturbance torque across the boom| (drag + SRP + dipole; NaN if not written) */
};

static int find(char **head, const char *name)
{
	for (int k = 0; head[k]; k++)
		if (!strcmp(head[k], name))
			return k;
	g_error("no column %s", name);
	return -1;
}

static void read_series(const char *path, struct series *s)
{
	char *text = NULL, **lines, **head = NULL;
	int ct = -1, cq[4], cr[3], cv[3], cw[3], cd[9], cap = 0;
	static const char *const qs[4] = { "q_bi_w", "q_bi_x", "q_bi_y", "q_bi_z" };
	static const char *const rs[3] = { "r_i_x_m", "r_i_y_m", "r_i_z_m" };
	static const char *const vs[3] = { "v_i_x_m_s", "v_i_y_m_s", "v_i_z_m_s" };
	static const char *const ws[3] = { "rate_b_x_rad_s", "rate_b_y_rad_s", "rate_b_z_rad_s" };
	static const char *const ds[9] = { "t_drag_b_x_Nm", "t_drag_b_y_Nm", "t_drag_b_z_Nm", "t_srp_b_x_Nm", "t_srp_b_y_Nm",
					   "t_srp_b_z_Nm", "t_mag_b_x_Nm", "t_mag_b_y_Nm", "t_mag_b_z_Nm" };
	g_assert_true(g_file_get_contents(path, &text, NULL, NULL));
	lines = g_strsplit(text, "\n", -1);
	memset(s, 0, sizeof *s);
	for (int l = 0; lines[l]; l++) {
		if (!*lines[l] || lines[l][0] == '#')
			continue;
		char **f = g_strsplit(lines[l], ",", -1);
		if (!head) {
			head = f;
			ct = find(head, "time_s");
			for (int k = 0; k < 4; k++)
				cq[k] = find(head, qs[k]);
			for (int k = 0; k < 3; k++) {
				cr[k] = find(head, rs[k]);
				cv[k] = find(head, vs[k]);
				cw[k] = find(head, ws[k]);
			}
			for (int k = 0; k < 9; k++) {
				cd[k] = -1;
				for (int j = 0; head[j]; j++)
					if (!strcmp(head[j], ds[k]))
						cd[k] = j;
			}
			continue;
		}
		if (s->n == cap) {
			cap = cap ? 2 * cap : 1024;
			s->t = g_realloc_n(s->t, (gsize)cap, sizeof *s->t);
			s->q = g_realloc_n(s->q, (gsize)cap, sizeof *s->q);
			s->r = g_realloc_n(s->r, (gsize)cap, sizeof *s->r);
			s->v = g_realloc_n(s->v, (gsize)cap, sizeof *s->v);
			s->w = g_realloc_n(s->w, (gsize)cap, sizeof *s->w);
			s->dist = g_realloc_n(s->dist, (gsize)cap, sizeof *s->dist);
		}
		s->t[s->n] = g_ascii_strtod(f[ct], NULL);
		for (int k = 0; k < 4; k++)
			s->q[s->n][k] = g_ascii_strtod(f[cq[k]], NULL);
		for (int k = 0; k < 3; k++) {
			s->r[s->n][k] = g_ascii_strtod(f[cr[k]], NULL);
			s->v[s->n][k] = g_ascii_strtod(f[cv[k]], NULL);
			s->w[s->n][k] = g_ascii_strtod(f[cw[k]], NULL);
		}
		/* the boom is body z: the torques across it are the x, y components */
		double tx = 0, ty = 0;
		int have = 1;
		for (int k = 0; k < 3; k++) {
			if (cd[3 * k] < 0 || cd[3 * k + 1] < 0) {
				have = 0;
				continue;
			}
			tx += g_ascii_strtod(f[cd[3 * k]], NULL);
			ty += g_ascii_strtod(f[cd[3 * k + 1]], NULL);
		}
		s->dist[s->n] = have ? hypot(tx, ty) : NAN;
		s->n++;
		g_strfreev(f);
	}
	g_strfreev(head);
	g_strfreev(lines);
	g_free(text);
}

static void series_free(struct series *s)
{
	g_free(s->t);
	g_free(s->q);
	g_free(s->r);
	g_free(s->v);
	g_free(s->w);
	g_free(s->dist);
}

/* Body-from-LVLH direction cosines at sample i. */
static void dcm_bo(const struct series *s, int i, double c[3][3])
{
	double bi[3][3], oi[3][3];
	umb_q_to_dcm(bi, s->q[i]);
	g_assert_cmpint(umb_frames_dcm_lvlh_i(s->r[i], s->v[i], oi, NULL), ==, UMB_OK);
	for (int a = 0; a < 3; a++)
		for (int b = 0; b < 3; b++)
			c[a][b] = bi[a][0] * oi[b][0] + bi[a][1] * oi[b][1] + bi[a][2] * oi[b][2];
}

/* Small-angle pitch (about y) or roll (about x) of the body from LVLH. */
static double angle(const struct series *s, int i, int axis)
{
	double c[3][3];
	dcm_bo(s, i, c);
	return axis == 1 ? 0.5 * (c[2][0] - c[0][2]) : 0.5 * (c[1][2] - c[2][1]);
}

/* Angular frequency from the zero crossings of the angle about axis; *amp its largest |value|. */
static double frequency(const struct series *s, int axis, double *amp)
{
	double first = NAN, last = NAN, prev = angle(s, 0, axis);
	int k = 0;
	*amp = fabs(prev);
	for (int i = 1; i < s->n; i++) {
		double a = angle(s, i, axis);
		*amp = fmax(*amp, fabs(a));
		if ((prev < 0) != (a < 0) && i > 1) {
			double tc = s->t[i - 1] + (s->t[i] - s->t[i - 1]) * prev / (prev - a);
			if (k == 0)
				first = tc;
			last = tc;
			k++;
		}
		prev = a;
	}
	g_assert_cmpint(k, >=, 6);
	return M_PI * (k - 1) / (last - first);
}

static void run(const char *dir, const char *tag, const char *const *sets, struct series *s)
{
	char *out = g_build_filename(dir, tag, NULL), *csv = g_build_filename(out, "nanosat-gg.csv", NULL);
	GPtrArray *a = g_ptr_array_new();
	g_ptr_array_add(a, (gpointer) "sim");
	g_ptr_array_add(a, (gpointer) "data/scenarios/nanosat-gg-capture.ini");
	g_ptr_array_add(a, (gpointer) "-o");
	g_ptr_array_add(a, out);
	g_ptr_array_add(a, (gpointer) "--quiet");
	for (int i = 0; sets && sets[i]; i++) {
		g_ptr_array_add(a, (gpointer) "--set");
		g_ptr_array_add(a, (gpointer)sets[i]);
	}
	g_ptr_array_add(a, NULL);
	g_assert_cmpint(umb_test_run_argv(NULL, NULL, (const char *const *)a->pdata), ==, 0);
	read_series(csv, s);
	g_ptr_array_free(a, TRUE);
	g_free(out);
	g_free(csv);
}

static void test_librations(void)
{
	char *dir = g_dir_make_tmp("umbra-nanosat-XXXXXX", NULL);
	const double n = sqrt(MU / (A_M * A_M * A_M));
	const double wp = n * sqrt(3 * (IXX - IZZ) / IXX), wr = n * sqrt(1 + 3 * (IXX - IZZ) / IXX);
	struct series p, r;
	double amp_p, amp_r;
	const char *common[] = { "controller.law=none", "spacecraft.disturbances=gg", "orbit.e=0",
				 "environment.atmosphere=none", "simulation.duration_s=29005", "output.every=10",
				 NULL, NULL };
	common[6] = "attitude.w_b_rad_s=0,1e-4,0";
	run(dir, "pitch", common, &p);
	common[6] = "attitude.w_b_rad_s=1e-4,0,0";
	run(dir, "roll", common, &r);
	double fp = frequency(&p, 1, &amp_p), fr = frequency(&r, 0, &amp_r);
	g_test_message("pitch: %.6g rad/s = %.5f n (theory %.5f n), amplitude %.2f deg; roll: %.6g rad/s = %.5f n "
		       "(theory %.5f n), amplitude %.2f deg", fp, fp / n, wp / n, amp_p * 180 / M_PI, fr, fr / n, wr / n,
		       amp_r * 180 / M_PI);
	umb_assert_rel(fp, wp, 2e-3, "pitch libration n sqrt(3 (Ix - Iz) / Iy)");
	/* pitch is a pendulum in 2 theta (theta" = -(w_p^2 / 2) sin 2 theta): its
	 * finite-amplitude frequency w_p (1 - (2 theta_0)^2 / 16) (Landau & Lifshitz,
	 * Mechanics, Sec. 28) takes out the 7e-4 the amplitude costs; 1e-4 left for the
	 * crossings' timing and the roll-yaw coupling */
	double wp_amp = wp * (1 - 4 * amp_p * amp_p / 16);
	umb_assert_rel(fp, wp_amp, 1e-4, "pitch libration with its amplitude correction");
	umb_assert_rel(fr, wr, 2e-3, "roll libration n sqrt(1 + 3 (Iy - Iz) / Ix)");
	/* the amplitude is the rate over the frequency (linear theory) */
	umb_assert_rel(amp_p, 1e-4 / wp, 0.02, "pitch amplitude");
	g_test_message("VALIDATION|nano-satellite gravity-gradient pitch libration|n sqrt(3 (I_x - I_z)/I_y) (Hughes 1986 Ch. 9)|1|%.2g|2e-3|rel",
		       fabs(fp / wp - 1));
	g_test_message("VALIDATION|nano-satellite gravity-gradient pitch libration, 3.1 deg|n sqrt(3 (I_x - I_z)/I_y) (1 - (2 theta_0)^2/16) (finite amplitude)|1|%.2g|1e-4|rel",
		       fabs(fp / wp_amp - 1));
	g_test_message("VALIDATION|nano-satellite gravity-gradient roll libration (I_x = I_y)|n sqrt(1 + 3 (I_y - I_z)/I_x) (Hughes 1986 Ch. 9)|1|%.2g|2e-3|rel",
		       fabs(fr / wr - 1));
	series_free(&p);
	series_free(&r);
	umb_test_rm_rf(dir);
	g_free(dir);
}

/* Per orbit (0..n_orbits-1) of s: the boom's largest angle from the local vertical
 * (either sign), the largest rate relative to the orbit frame |w - w_o| and the largest
 * disturbance torque across the boom. */
struct per_orbit {
	double off_rad, rate_rad_s, dist_Nm;
};

static void orbits(const struct series *s, int n_orbits, struct per_orbit *po)
{
	memset(po, 0, (size_t)n_orbits * sizeof *po);
	for (int i = 0; i < s->n; i++) {
		double c[3][3], bi[3][3], h[3], w_o[3], w_r[3];
		int o = (int)(s->t[i] / 5801);
		if (o >= n_orbits)
			continue;
		dcm_bo(s, i, c);
		/* angle of the boom (body z) from the local vertical (LVLH z, either sign) */
		po[o].off_rad = fmax(po[o].off_rad, acos(fmin(1, fabs(c[2][2]))));
		umb_q_to_dcm(bi, s->q[i]);
		umb_v3_cross(h, s->r[i], s->v[i]);
		umb_v3_scale(h, h, 1 / umb_v3_dot(s->r[i], s->r[i]));
		umb_m3_mul_v3(w_o, bi, h);
		umb_v3_sub(w_r, s->w[i], w_o);
		po[o].rate_rad_s = fmax(po[o].rate_rad_s, umb_v3_norm(w_r));
		if (isfinite(s->dist[i]))
			po[o].dist_Nm = fmax(po[o].dist_Nm, s->dist[i]);
	}
}

/* Capture and settling with the magnetic-gg law (the scenario as written): it starts
 * tumbling through the vertical (B-dot phase), the rate relative to the orbit frame is
 * below 0.5 deg/s from orbit 3 on (the figure; measured 0.14 deg/s), and in
 * orbit 8 the boom stays within the quasi-static bound theta = T_d / (3 n^2 (I_x - I_z)):
 * the offset where the gravity-gradient restoring torque alone balances the largest
 * disturbance torque across the boom of that orbit (drag, SRP, residual dipole; the law
 * adds stiffness kp I and damping, so a settled libration stays below it: measured
 * 2.5 deg against 5.0 deg).  The same start with B-dot alone (law = b-dot) keeps
 * pushing as the field turns in the orbit frame: about 11 deg in orbit 8; the law must
 * at least halve it. */
static void test_capture(void)
{
	char *dir = g_dir_make_tmp("umbra-nanosat-XXXXXX", NULL);
	const double n = sqrt(MU / (A_M * A_M * A_M)), k_gg = 3 * n * n * (IXX - IZZ);
	struct series s, sb;
	struct per_orbit po[8], pb[8];
	const char *bdot[] = { "controller.law=b-dot", NULL };
	run(dir, "capture", NULL, &s);
	run(dir, "bdot", bdot, &sb);
	g_assert_cmpfloat(s.t[s.n - 1], >=, 8 * 5801);
	orbits(&s, 8, po);
	orbits(&sb, 8, pb);
	for (int o = 0; o < 8; o++)
		g_test_message("orbit %d: boom up to %.2f deg from the vertical (B-dot alone %.2f), rate relative to the "
			       "orbit frame up to %.3f deg/s, disturbance across the boom %.3g N m (static offset %.2f deg)",
			       o + 1, po[o].off_rad * 180 / M_PI, pb[o].off_rad * 180 / M_PI, po[o].rate_rad_s * 180 / M_PI,
			       po[o].dist_Nm, po[o].dist_Nm / k_gg * 180 / M_PI);
	g_assert_cmpfloat(po[0].off_rad, >, 80 * M_PI / 180); /* it starts tumbling through it */
	for (int o = 2; o < 8; o++)
		g_assert_cmpfloat(po[o].rate_rad_s, <, 0.5 * M_PI / 180);
	double bound = asin(fmin(1, po[7].dist_Nm / k_gg));
	g_assert_cmpfloat(po[7].dist_Nm, >, 0);
	g_assert_cmpfloat(po[7].off_rad, <, bound);
	g_assert_cmpfloat(po[7].off_rad, <, 0.5 * pb[7].off_rad);
	g_test_message("VALIDATION|nano-satellite magnetic pointing with gravity-gradient stabilisation (4 m boom), orbit 8|boom from the vertical below the quasi-static disturbance offset T_d/(3 n^2 (I_x - I_z))|2|%.3g|%.3g|deg",
		       po[7].off_rad * 180 / M_PI, bound * 180 / M_PI);
	g_test_message("VALIDATION|nano-satellite rate relative to the orbit frame, orbits 3-8 (magnetic-gg)|issue: below 0.5 deg/s within three orbits|2|%.3g|0.5|deg/s",
		       fmax(fmax(po[2].rate_rad_s, po[3].rate_rad_s), po[4].rate_rad_s) * 180 / M_PI);
	series_free(&s);
	series_free(&sb);
	umb_test_rm_rf(dir);
	g_free(dir);
}

/* Without disturbances (gravity gradient only) the law settles on the vertical, the
 * equilibrium of the gravity gradient: over orbit 12 the boom stays within 1 deg (two
 * sigmas of the 0.5 deg attitude sensor, the only error left; measured 0.26 deg and
 * still falling). */
static void test_settle(void)
{
	char *dir = g_dir_make_tmp("umbra-nanosat-XXXXXX", NULL);
	struct series s;
	struct per_orbit po[12];
	const char *sets[] = { "spacecraft.disturbances=gg", "simulation.duration_s=69612", NULL };
	run(dir, "settle", sets, &s);
	orbits(&s, 12, po);
	g_test_message("gravity gradient only: boom up to %.3f / %.3f deg from the vertical in orbits 11 / 12",
		       po[10].off_rad * 180 / M_PI, po[11].off_rad * 180 / M_PI);
	g_assert_cmpfloat(po[11].off_rad, <, 1 * M_PI / 180);
	g_assert_cmpfloat(po[11].off_rad, <=, po[10].off_rad);
	g_test_message("VALIDATION|nano-satellite magnetic-gg law, gravity gradient only, orbit 12|settles on the vertical (the gravity-gradient equilibrium), 2 sigma of the attitude sensor|2|%.3g|1|deg",
		       po[11].off_rad * 180 / M_PI);
	series_free(&s);
	umb_test_rm_rf(dir);
	g_free(dir);
}

/* Bad controller keys: exit 2 naming [controller] and the key, nothing written. */
static void test_bad_keys(void)
{
	static const char *const sets[][2] = { { "controller.gg_axis_b=0,0,0", "gg_axis_b" },
					       { "controller.gg_direction=up", "gg_direction" },
					       { "controller.gg_kd_1_s=-1", "gg_kd_1_s" } };
	for (size_t i = 0; i < G_N_ELEMENTS(sets); i++) {
		char *dir = g_dir_make_tmp("umbra-nanosat-XXXXXX", NULL), *csv = g_build_filename(dir, "nanosat-gg.csv", NULL);
		char *err = NULL;
		const char *a[] = { "sim", "data/scenarios/nanosat-gg-capture.ini", "-o", dir, "--quiet", "--set", sets[i][0], NULL };
		g_assert_cmpint(umb_test_run_argv(NULL, &err, a), ==, 2);
		g_assert_nonnull(strstr(err, "controller"));
		g_assert_nonnull(strstr(err, sets[i][1]));
		g_assert_false(g_file_test(csv, G_FILE_TEST_EXISTS));
		g_free(err);
		g_free(csv);
		umb_test_rm_rf(dir);
		g_free(dir);
	}
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/mission/nanosat/librations", test_librations);
	g_test_add_func("/mission/nanosat/capture", test_capture);
	g_test_add_func("/mission/nanosat/settle", test_settle);
	g_test_add_func("/mission/nanosat/bad-keys", test_bad_keys);
	return g_test_run();
}
