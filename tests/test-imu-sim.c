/* The IMU in the simulator: the true angle and velocity increments of each
 * external step are integrated with the state (umb_sim_sc.increments) and
 * the IMU outputs their back-differences at its sample times.
 *
 * Known answers (closed forms integrated here by hand):
 *   torque-free axisymmetric body I = diag(It, It, Iz), w(0) = (wt, 0, wz):
 *     w(t) = (wt cos kt, wt sin kt, wz), k = (Iz - It) wz / It (Euler), so
 *     int_t0^t1 w = (wt/k (sin kt1 - sin kt0), wt/k (cos kt0 - cos kt1), wz (t1 - t0)):
 *     the transverse rate turns in body axes, a coning motion (the classic
 *     coning rate of umbra/imu.h has the same form); the coning term of a
 *     sample of T is 1/2 (wt/k)^2 (kT - sin kT) about z to first order;
 *   constant torque about a principal axis with w along it: w = w0 + a t,
 *     int w = w0 dt + a dt^2 / 2 exactly;
 *   spin w about z, a force F along body x at each step start (held in GCRF
 *     over the step, as the simulator's loads are):
 *     int f_b = F/m (sin wh / w, (cos wh - 1) / w, 0). */
#include <math.h>
#include <string.h>

#include <glib.h>

#include "testutil.h"
#include "umbra/attitude_ekf.h"
#include "umbra/imu.h"
#include "umbra/orbit.h"
#include "umbra/sim.h"
#include "umbra/vecmath.h"

struct run {
	struct umb_sim_env env;
	struct umb_sim sim;
};

/* One spacecraft (mass m, principal inertia I, rate w0, identity attitude)
 * on a circular orbit, no disturbance, integrator method with (initial)
 * internal step h, DOPRI54 tolerances rtol 1e-10, atol 1e-9. */
static void run_start_method(struct run *r, double m, const double I[3], const double w0[3], double dt,
			     enum umb_ode_method method, double h, umb_ctrl_step_fn ctrl, void *ctrl_state)
{
	struct umb_sim_sc sc;
	struct umb_time ep;
	const double Im[3][3] = { { I[0], 0, 0 }, { 0, I[1], 0 }, { 0, 0, I[2] } };
	const double r0[3] = { 7e6, 0, 0 }, v0[3] = { 0, 7546, 0 }, q0[4] = { 1, 0, 0, 0 };
	memset(r, 0, sizeof *r);
	memset(&sc, 0, sizeof sc);
	g_assert_cmpint(umb_time_from_tt(2460310.5, 0.0, 0.0, &ep, NULL), ==, UMB_OK);
	g_assert_cmpint(umb_rb_body_init(&sc.body, m, Im, NULL, NULL, 0, NULL), ==, UMB_OK);
	sc.ctrl = ctrl;
	sc.ctrl_state = ctrl_state;
	sc.seed = 5;
	r->env.gm_m3_s2 = UMB_GM_EARTH;
	g_assert_cmpint(umb_sim_init(&r->sim, &r->env, &ep, dt, method, h, 1e-10, 1e-9, 1, NULL), ==, UMB_OK);
	g_assert_cmpint(umb_sim_add_spacecraft(&r->sim, &sc, r0, v0, q0, w0, NULL, NULL, NULL), ==, UMB_OK);
}

/* The same with RK4. */
static void run_start(struct run *r, double m, const double I[3], const double w0[3], double dt, double h,
		      umb_ctrl_step_fn ctrl, void *ctrl_state)
{
	run_start_method(r, m, I, w0, dt, UMB_ODE_RK4, h, ctrl, ctrl_state);
}

static void imu_config(struct umb_imu_config *c, int comp, double sample_s)
{
	memset(c, 0, sizeof *c);
	c->q_sb[0] = 1;
	c->sample_s = sample_s;
	c->gyro.bias_tau_min_s = c->accel.bias_tau_min_s = 10;
	c->gyro.bias_tau_max_s = c->accel.bias_tau_max_s = 1000;
	c->coning_sculling = comp;
}

/* An ideal IMU (no error) on the spacecraft: its state. */
static struct umb_imu *add_imu(struct run *r, int comp, double sample_s)
{
	struct umb_imu_config c;
	unsigned n = 0;
	while (umb_sim_component(&r->sim, 0, &umb_imu_type, n))
		n++;
	imu_config(&c, comp, sample_s);
	g_assert_cmpint(umb_sim_add_component(&r->sim, 0, &umb_imu_type, &c, NULL), ==, UMB_OK);
	return umb_sim_component(&r->sim, 0, &umb_imu_type, n);
}

static void evaluate(struct run *r)
{
	struct umb_err err = { 0 };
	if (umb_sim_evaluate(&r->sim, &err))
		g_error("evaluate: %s", err.msg);
}

static void integrate(struct run *r)
{
	struct umb_err err = { 0 };
	if (umb_sim_integrate(&r->sim, &err))
		g_error("integrate: %s", err.msg);
}

/* ---- coning: torque-free axisymmetric body -------------------------------- */

static const double CONE_I[3] = { 10, 10, 20 }, CONE_W0[3] = { 0.2, 0, 1.0 };
#define CONE_K ((CONE_I[2] - CONE_I[0]) / CONE_I[0] * CONE_W0[2]) /* 1 rad/s */

static void cone_dtheta(double t0, double t1, double d[3])
{
	const double wt = CONE_W0[0], k = CONE_K;
	d[0] = wt / k * (sin(k * t1) - sin(k * t0));
	d[1] = wt / k * (cos(k * t0) - cos(k * t1));
	d[2] = CONE_W0[2] * (t1 - t0);
}

/* Over 20 s at step dt (= the RK4 step): the largest error of one step's
 * angle increment, the error of their sum (the integral of the rate over
 * the run) and the largest error of the held-rate increment w(t0) dt. */
static void cone_errors(double dt, double *step_max, double *sum_err, double *held_max)
{
	struct run r;
	struct umb_imu *imu;
	double w_prev[3], sum[3] = { 0, 0, 0 }, ex_sum[3], ex[3];
	const int n = (int)lround(20 / dt);
	run_start(&r, 100, CONE_I, CONE_W0, dt, dt, NULL, NULL);
	imu = add_imu(&r, UMB_IMU_COMP_NONE, 0);
	g_assert_cmpint(r.sim.sc[0].n, ==, r.sim.sc[0].n_dyn + 6);
	*step_max = *held_max = 0;
	for (int k = 0; k <= n; k++) {
		evaluate(&r);
		if (k == 0) {
			for (int i = 0; i < 3; i++)
				g_assert_cmpfloat(imu->dtheta[i], ==, 0); /* no interval before the first step */
		} else {
			cone_dtheta((k - 1) * dt, k * dt, ex);
			for (int i = 0; i < 3; i++) {
				*step_max = fmax(*step_max, fabs(imu->dtheta[i] - ex[i]));
				*held_max = fmax(*held_max, fabs(w_prev[i] * dt - ex[i]));
				sum[i] += imu->dtheta[i];
				/* no force: no velocity increment (gravity is not sensed) */
				g_assert_cmpfloat(imu->dv[i], ==, 0);
				/* the rate the controller sees is the step's mean */
				umb_assert_rel(imu->w_b[i], imu->dtheta[i] / dt, 1e-12, "imu_w_b = dtheta / dt");
			}
		}
		umb_v3_copy(w_prev, r.sim.sc[0].y + UMB_RB_W);
		if (k < n)
			integrate(&r);
	}
	cone_dtheta(0, n * dt, ex_sum);
	umb_v3_sub(ex, sum, ex_sum);
	*sum_err = umb_v3_norm(ex);
	umb_sim_finish(&r.sim);
}

static void test_coning_increments(void)
{
	double s1, e1, h1, s2, e2, h2, order;
	cone_errors(0.1, &s1, &e1, &h1);
	cone_errors(0.05, &s2, &e2, &h2);
	order = log2(e1 / e2);
	g_test_message("coning increments: dt 0.1 s: step %.3e, sum %.3e, held %.3e; dt 0.05 s: step %.3e, "
		       "sum %.3e, held %.3e; order of the sum %.3f, of one step %.3f, held %.3f",
		       s1, e1, h1, s2, e2, h2, order, log2(s1 / s2), log2(h1 / h2));
	/* RK4: the sum over a fixed time has the integrator's global order 4,
	 * one step's increment its local order 5 */
	g_assert_cmpfloat(fabs(order - 4), <, 0.3);
	g_assert_cmpfloat(fabs(log2(s1 / s2) - 5), <, 0.5);
	/* measured 3.2e-7 at k dt = 0.1 (RK4's local error of the turning
	 * transverse rate, ~ wt (k dt)^5 / k); a held or first-order
	 * integration is off by 1e-3 */
	g_assert_cmpfloat(s1, <, 1e-6);
	/* the held rate is off by w' dt^2 / 2 (first order in the mean rate) */
	umb_assert_rel(h1, 0.5 * CONE_K * CONE_W0[0] * 0.1 * 0.1, 0.05, "held-rate increment error");
	g_assert_cmpfloat(h1, >, 1000 * s1);
	g_test_message("VALIDATION|IMU in the simulator, angle increments (coning)|exact integral of the "
		       "torque-free axisymmetric rate, RK4 dt 0.1/0.05 s, measured order %.2f (4)|%d|%.2e|1e-6|rad",
		       order, 600, s1);
}

/* Attitude from the compensated rotation vectors of the samples:
 * q <- exp(-1/2 [0 phi]) (x) q. */
static void chain(double q[4], const double phi[3])
{
	double a = umb_v3_norm(phi), dq[4], s = a > 0 ? sin(a / 2) / a : 0.5, qn[4];
	dq[0] = cos(a / 2);
	for (int i = 0; i < 3; i++)
		dq[1 + i] = -s * phi[i];
	umb_q_mul(qn, dq, q);
	memcpy(q, qn, sizeof qn);
	umb_q_normalize(q);
}

static double q_angle(const double a[4], const double b[4])
{
	double bc[4], d[4];
	umb_q_conj(bc, b);
	umb_q_mul(d, a, bc);
	return 2 * atan2(sqrt(d[1] * d[1] + d[2] * d[2] + d[3] * d[3]), fabs(d[0]));
}

/* A coning run of 100 s (external step dt, RK4 at 0.01 s so the truth is
 * exact to ~1e-9): the largest angle between the attitude chained from
 * imu_dphi of the samples of T and the simulated attitude, with the
 * compensation none [0] and recursive [1], for the simulator's IMU (sim),
 * for the same IMU fed the closed-form increments (exact) and for one fed
 * the rate held over each step (held, the former model, umb_imu_step). */
static void coning_attitude(double dt, double T, double err_sim[2], double err_exact[2], double err_held[2])
{
	struct run r;
	struct umb_imu *sim_imu[2], exact[2], held[2];
	struct umb_imu_config c;
	struct umb_rng rng;
	const int n = (int)lround(100 / dt), m = (int)lround(T / dt);
	const int comp[2] = { UMB_IMU_COMP_NONE, UMB_IMU_COMP_RECURSIVE };
	double q_sim[2][4], q_exact[2][4], q_held[2][4];
	int held_done[2] = { 0, 0 };
	const double zero[3] = { 0, 0, 0 };
	run_start(&r, 100, CONE_I, CONE_W0, dt, 0.01, NULL, NULL);
	umb_rng_seed(&rng, 3);
	for (int j = 0; j < 2; j++) {
		sim_imu[j] = add_imu(&r, comp[j], T);
		imu_config(&c, comp[j], T);
		g_assert_cmpint(umb_imu_init(&exact[j], &c, NULL), ==, UMB_OK);
		g_assert_cmpint(umb_imu_init(&held[j], &c, NULL), ==, UMB_OK);
		umb_q_identity(q_sim[j]);
		umb_q_identity(q_exact[j]);
		umb_q_identity(q_held[j]);
		err_sim[j] = err_exact[j] = err_held[j] = 0;
	}
	for (int k = 0; k <= n; k++) {
		const double *q = r.sim.sc[0].y + UMB_RB_Q;
		double d[3];
		evaluate(&r);
		if (k > 0)
			cone_dtheta((k - 1) * dt, k * dt, d);
		for (int j = 0; j < 2; j++) {
			if (k > 0 && umb_imu_step_increments(&exact[j], &rng, d, zero, dt)) {
				chain(q_exact[j], exact[j].dphi);
				err_exact[j] = fmax(err_exact[j], q_angle(q_exact[j], q));
			}
			if (k > 0 && k % m == 0) {
				/* the simulator's sample of [t - T, t] */
				chain(q_sim[j], sim_imu[j]->dphi);
				err_sim[j] = fmax(err_sim[j], q_angle(q_sim[j], q));
			}
			if (held_done[j]) {
				/* the held sample ended here */
				chain(q_held[j], held[j].dphi);
				err_held[j] = fmax(err_held[j], q_angle(q_held[j], q));
			}
			held_done[j] = k < n && umb_imu_step(&held[j], &rng, r.sim.sc[0].y + UMB_RB_W, zero, dt);
		}
		if (k < n)
			integrate(&r);
	}
	umb_sim_finish(&r.sim);
}

static void test_coning_attitude(void)
{
	double s1[2], e1[2], h1[2], s2[2], e2[2], h2[2], s3[2], e3[2], h3[2];
	coning_attitude(0.1, 0.4, s1, e1, h1);
	coning_attitude(0.05, 0.4, s2, e2, h2);
	coning_attitude(0.05, 0.2, s3, e3, h3);
	g_test_message("coning attitude over 100 s (none / recursive, rad): samples of 0.4 s, dt 0.1 s (4 minor "
		       "intervals): %.3e / %.3e (%.0fx less), from exact increments %.3e / %.3e, held rate %.3e / %.3e; "
		       "dt 0.05 s (8): %.3e / %.3e, exact %.3e / %.3e, held %.3e / %.3e; samples of 0.2 s, dt 0.05 s: "
		       "%.3e / %.3e, exact %.3e / %.3e, held %.3e / %.3e",
		       s1[0], s1[1], s1[0] / s1[1], e1[0], e1[1], h1[0], h1[1], s2[0], s2[1], e2[0], e2[1], h2[0],
		       h2[1], s3[0], s3[1], e3[0], e3[1], h3[0], h3[1]);
	for (int j = 0; j < 2; j++) {
		/* the simulator's IMU gives what the closed-form increments give */
		umb_assert_rel(s1[j], e1[j], 1e-3, "attitude error from the simulator's increments, dt 0.1 s");
		umb_assert_rel(s2[j], e2[j], 1e-3, "attitude error from the simulator's increments, dt 0.05 s");
		umb_assert_rel(s3[j], e3[j], 1e-3, "attitude error from the simulator's increments, T 0.2 s");
	}
	/* none: the whole coning of each sample (order 3 per sample, 2 over
	 * the run), whatever the minor interval */
	umb_assert_rel(s2[0], s1[0], 1e-3, "uncompensated error independent of the step");
	g_assert_cmpfloat(fabs(log2(s2[0] / s3[0]) - 2), <, 0.2);
	/* recursive: a residue of order 5 per sample (4 over the run) */
	g_assert_cmpfloat(s1[1], <, s1[0] / 30);
	g_assert_cmpfloat(fabs(log2(s2[1] / s3[1]) - 4), <, 0.3);
	/* the held rate has no coning within a step, which no compensation
	 * recovers: the error falls only with the step (order 1 over the run) */
	g_assert_cmpfloat(h1[1], >, 10 * s1[1]);
	g_assert_cmpfloat(fabs(log2(h1[1] / h2[1]) - 1), <, 0.2);
	g_test_message("VALIDATION|IMU coning compensation in the simulator|torque-free coning 100 s, 0.4 s samples "
		       "of 4 steps: attitude from imu_dphi, recursive %.2e vs none %.2e rad (held rate: %.2e); "
		       "= the closed-form increments' (1e-3 rel)|6|%.2e|%.2e|rad",
		       s1[1], s1[0], h1[1], s1[1], s1[0] / 30);
}

/* ---- constant angular acceleration ----------------------------------------- */

static int torque_z(void *state, const struct umb_ctrl_input *in, struct umb_ctrl_output *out)
{
	(void)in;
	memset(out, 0, sizeof *out);
	out->torque_b_Nm[2] = *(const double *)state;
	return 0;
}

static void test_constant_acceleration(void)
{
	struct run r;
	struct umb_imu *imu;
	const double I[3] = { 10, 12, 8 }, w0[3] = { 0, 0, 0.3 }, dt = 0.1;
	double tz = 0.08, a = tz / I[2], worst = 0;
	run_start(&r, 100, I, w0, dt, dt, torque_z, &tz);
	imu = add_imu(&r, UMB_IMU_COMP_NONE, 0);
	for (int k = 0; k <= 200; k++) {
		evaluate(&r);
		if (k > 0) {
			double t0 = (k - 1) * dt, ex = (w0[2] + a * t0) * dt + 0.5 * a * dt * dt;
			umb_assert_abs(imu->dtheta[2], ex, 1e-12, "w0 dt + a dt^2 / 2");
			umb_assert_abs(imu->dtheta[0], 0, 1e-15, "no x increment");
			umb_assert_abs(imu->dtheta[1], 0, 1e-15, "no y increment");
			worst = fmax(worst, fabs(imu->dtheta[2] - ex));
		}
		if (k < 200)
			integrate(&r);
	}
	g_test_message("constant angular acceleration: worst %.3e rad over 200 steps", worst);
	g_test_message("VALIDATION|IMU in the simulator, constant angular acceleration|w0 dt + a dt^2/2 "
		       "(RK4 exact for it)|200|%.2e|1e-12|rad", worst);
	umb_sim_finish(&r.sim);
}

/* ---- specific force on a spinning body ----------------------------------- */

/* Spin w about z, thrust F along body x at every step start (GCRF held over
 * the step); IMUs with every step a sample (none) and with samples of 4
 * steps (none, recursive).  Returns the largest error of one step's
 * velocity increment against the closed form, of the held f dt, and of
 * the 4-step samples' dv_comp against the velocity change in the sample's
 * start axes for none and recursive. */
static void spin_force(double dt, double *step_max, double *held_max, double *comp_none, double *comp_rec)
{
	struct run r;
	struct umb_imu *imu, *s4[2];
	const double I[3] = { 10, 12, 8 }, w = 0.5, w0[3] = { 0, 0, w }, m = 100, F = 2;
	const int n = (int)lround(20 / dt);
	double ex[3];
	run_start(&r, m, I, w0, dt, dt, NULL, NULL);
	imu = add_imu(&r, UMB_IMU_COMP_NONE, 0);
	s4[0] = add_imu(&r, UMB_IMU_COMP_NONE, 4 * dt);
	s4[1] = add_imu(&r, UMB_IMU_COMP_RECURSIVE, 4 * dt);
	ex[0] = F / m * sin(w * dt) / w;
	ex[1] = F / m * (cos(w * dt) - 1) / w;
	ex[2] = 0;
	*step_max = *held_max = *comp_none = *comp_rec = 0;
	for (int k = 0; k <= n; k++) {
		double dcm_bi[3][3], fb[3] = { F, 0, 0 };
		evaluate(&r);
		if (k > 0) {
			for (int i = 0; i < 3; i++) {
				*step_max = fmax(*step_max, fabs(imu->dv[i] - ex[i]));
				*held_max = fmax(*held_max, fabs((i == 0 ? F / m * dt : 0) - ex[i]));
			}
			umb_assert_abs(imu->dtheta[2], w * dt, 1e-14, "constant spin increment");
		}
		if (k >= 8 && k % 4 == 0) {
			/* (the recursive sample needs a previous minor interval)
			 * in the sample's start axes, step j's force is body x
			 * turned by w j dt */
			double exs[3] = { 0, 0, 0 };
			for (int j = 0; j < 4; j++) {
				exs[0] += F / m * dt * cos(w * j * dt);
				exs[1] += F / m * dt * sin(w * j * dt);
			}
			for (int i = 0; i < 3; i++) {
				*comp_none = fmax(*comp_none, fabs(s4[0]->dv_comp[i] - exs[i]));
				*comp_rec = fmax(*comp_rec, fabs(s4[1]->dv_comp[i] - exs[i]));
			}
		}
		/* the thruster: F along body x at the step start, held in GCRF */
		umb_q_to_dcm(dcm_bi, r.sim.sc[0].y + UMB_RB_Q);
		umb_m3t_mul_v3(r.sim.sc[0].loads.force_i, dcm_bi, fb);
		if (k < n)
			integrate(&r);
	}
	umb_sim_finish(&r.sim);
}

static void test_spin_force(void)
{
	double s1, h1, n1, c1, s2, h2, n2, c2;
	spin_force(0.1, &s1, &h1, &n1, &c1);
	spin_force(0.05, &s2, &h2, &n2, &c2);
	g_test_message("spin + thrust: dt 0.1 s: step %.3e, held %.3e, 4-step dv_comp none %.3e, recursive "
		       "%.3e; dt 0.05 s: %.3e, %.3e, %.3e, %.3e; orders %.2f, held %.2f, recursive %.2f",
		       s1, h1, n1, c1, s2, h2, n2, c2, log2(s1 / s2), log2(h1 / h2), log2(c1 / c2));
	/* the increment to the integrator's local order (5) */
	g_assert_cmpfloat(s1, <, 1e-10); /* measured 2.6e-11 */
	g_assert_cmpfloat(fabs(log2(s1 / s2) - 5), <, 0.5);
	/* held: off by F/m w dt^2 / 2 across the force */
	umb_assert_rel(h1, 2.0 / 100 * 0.5 * 0.1 * 0.1 / 2, 0.02, "held specific force increment error");
	/* rotation compensation + sculling recover the velocity change in the
	 * start axes: none is off by F/m w T^2 / 2 (T = 0.4 s) */
	umb_assert_rel(n1, 2.0 / 100 * 0.5 * 0.4 * 0.4 / 2, 0.05, "uncompensated velocity increment");
	/* recursive: 15x less; its residue is of order 3, not 5, because the
	 * thrust, held in GCRF over each step as the simulator's loads are,
	 * turns by w dt at every step start (not the smooth motion the
	 * sculling algorithm assumes) */
	g_assert_cmpfloat(c1, <, n1 / 10);
	g_assert_cmpfloat(fabs(log2(c1 / c2) - 3), <, 0.3);
	g_test_message("VALIDATION|IMU in the simulator, velocity increments (spin + thrust)|F/m (sin wh/w, "
		       "(cos wh - 1)/w) per step, RK4 order %.2f (5 per step)|400|%.2e|1e-10|m/s",
		       log2(s1 / s2), s1);
}

/* ---- the EKF on the IMU's step means ------------------------------------- */

struct rate_log {
	double tz;                 /* torque about z (N m) */
	double w_z[256], q[256][4];
	int n;
};

static int torque_z_log(void *state, const struct umb_ctrl_input *in, struct umb_ctrl_output *out)
{
	struct rate_log *l = state;
	memset(out, 0, sizeof *out);
	out->torque_b_Nm[2] = l->tz;
	if (l->n < 256) {
		l->w_z[l->n] = in->w_b_meas_rad_s[2];
		memcpy(l->q[l->n], in->q_bi_meas, sizeof l->q[0]);
		l->n++;
	}
	return 0;
}

/* Constant angular acceleration about z, the ideal IMU sampling every step
 * and the EKF initialised from the (noise-free) tracker at t = 0 and then
 * only propagating: it propagates each step with the step's mean rate, so
 * its attitude stays the truth (a fixed axis: the rotation over a step is
 * the step's angle increment), and the controller gets the rate at the
 * step's end, 3/2 w_k - 1/2 w_k-1, exact for a linear rate.  The former
 * midpoint of two step means would lag by a t dt / 2 (0.01 rad after 20 s),
 * the mean alone by a dt / 2 (5e-4 rad/s). */
static void test_ekf_step_mean(void)
{
	struct run r;
	struct umb_ekf_config ec;
	struct rate_log log;
	const double I[3] = { 10, 12, 8 }, w0[3] = { 0, 0, 0.3 }, dt = 0.1;
	const double a = 0.08 / I[2];
	double worst_w = 0, worst_q = 0;
	memset(&log, 0, sizeof log);
	log.tz = 0.08;
	/* RK4 at dt / 10: the simulated attitude (a quadratic angle) exact to ~1e-12 */
	run_start(&r, 100, I, w0, dt, dt / 10, torque_z_log, &log);
	add_imu(&r, UMB_IMU_COMP_NONE, 0);
	memset(&ec, 0, sizeof ec);
	ec.sigma_v = 1e-6;
	ec.sigma_u = 1e-9;
	ec.st_sigma_b[0] = ec.st_sigma_b[1] = ec.st_sigma_b[2] = 1e-5;
	ec.init_sigma_att = 1e-4;
	ec.init_sigma_bias = 1e-6;
	ec.update_s = 1e6; /* initialised at t = 0, no update after */
	ec.feed_controller = 1;
	g_assert_cmpint(umb_sim_add_component(&r.sim, 0, &umb_ekf_type, &ec, NULL), ==, UMB_OK);
	for (int k = 0; k <= 200; k++) {
		evaluate(&r);
		if (k >= 2) {
			umb_assert_abs(log.w_z[k], w0[2] + a * k * dt, 1e-12, "controller rate = w(t)");
			worst_w = fmax(worst_w, fabs(log.w_z[k] - (w0[2] + a * k * dt)));
		}
		worst_q = fmax(worst_q, q_angle(log.q[k], r.sim.sc[0].y + UMB_RB_Q));
		if (k < 200)
			integrate(&r);
	}
	g_assert_cmpint(log.n, ==, 201);
	g_assert_cmpfloat(worst_q, <, 1e-10);
	g_test_message("EKF on the IMU's step means: controller rate within %.2e rad/s of w(t), attitude within "
		       "%.2e rad of the truth over 20 s", worst_w, worst_q);
	g_test_message("VALIDATION|EKF propagation on the IMU's step means|constant angular acceleration, "
		       "attitude = truth, controller rate = w0 + a t (3/2 w_k - 1/2 w_k-1)|199|%.2e|1e-12|rad/s", worst_w);
	umb_sim_finish(&r.sim);
}

/* ---- DOPRI54: the increments are outputs, not dynamics ----------------- */

/* The coning body of above with a force of 2 N along body x at every step
 * start (held in GCRF over the step) under DOPRI54, with or without an
 * ideal IMU: the truth (the n_dyn dynamics states) after every step into
 * truth[k], the IMU's angle and velocity increments into inc[k] (with),
 * the integrator's accepted and rejected steps into steps[2]. */
#define DP_STEPS 100
#define DP_DT 1.0 /* s: several adaptive steps per external step */
static void dopri_run(int with_imu, double truth[][13], double inc[][6], size_t steps[2])
{
	struct run r;
	struct umb_imu *imu = NULL;
	const double dt = DP_DT, F = 2;
	run_start_method(&r, 100, CONE_I, CONE_W0, dt, UMB_ODE_DOPRI54, dt, NULL, NULL);
	if (with_imu)
		imu = add_imu(&r, UMB_IMU_COMP_NONE, 0);
	g_assert_cmpint(r.sim.sc[0].n_dyn, ==, 13);
	for (int k = 0; k <= DP_STEPS; k++) {
		double dcm_bi[3][3], fb[3] = { F, 0, 0 };
		evaluate(&r);
		if (imu) {
			memcpy(inc[k], imu->dtheta, 3 * sizeof(double));
			memcpy(inc[k] + 3, imu->dv, 3 * sizeof(double));
		}
		memcpy(truth[k], r.sim.sc[0].y, 13 * sizeof(double));
		umb_q_to_dcm(dcm_bi, r.sim.sc[0].y + UMB_RB_Q);
		umb_m3t_mul_v3(r.sim.sc[0].loads.force_i, dcm_bi, fb);
		if (k < DP_STEPS)
			integrate(&r);
	}
	steps[0] = r.sim.sc[0].ode.steps;
	steps[1] = r.sim.sc[0].ode.rejected;
	umb_sim_finish(&r.sim);
}

/* The increments of a step of DP_DT from the state y0 with the force held
 * in GCRF (int w_b and int_0^dt C_bi(t0 + s) C_bi(t0)^T f_b ds), by RK4 at
 * DP_DT / 1000 on the same body: a reference integration from the same
 * start (its error, ~1e-16, is far below the tolerances). */
static void dopri_reference(const double *y0, double inc[6])
{
	struct run r;
	struct umb_imu *imu;
	const double dt = DP_DT, F = 2;
	double dcm_bi[3][3], fb[3] = { F, 0, 0 };
	run_start(&r, 100, CONE_I, y0 + UMB_RB_W, dt, dt / 1000, NULL, NULL);
	imu = add_imu(&r, UMB_IMU_COMP_NONE, 0);
	memcpy(r.sim.sc[0].y, y0, 13 * sizeof(double));
	evaluate(&r);
	umb_q_to_dcm(dcm_bi, r.sim.sc[0].y + UMB_RB_Q);
	umb_m3t_mul_v3(r.sim.sc[0].loads.force_i, dcm_bi, fb);
	integrate(&r);
	evaluate(&r);
	umb_v3_copy(inc, imu->dtheta);
	umb_v3_copy(inc + 3, imu->dv);
	umb_sim_finish(&r.sim);
}

/* With DOPRI54 a spacecraft with an [imu] takes the same steps, so it
 * flies the same truth to the bit, as one without: the increments do not
 * enter the error norm (they did before: the truth was apart by 2.0e-8
 * here, measured); the increments stay right. */
static void test_dopri_truth(void)
{
	static double t0[DP_STEPS + 1][13], t1[DP_STEPS + 1][13], inc[DP_STEPS + 1][6], dummy[DP_STEPS + 1][6];
	size_t s0[2], s1[2];
	double worst_cf = 0, worst_th = 0, worst_dv = 0, diff = 0, werr;
	dopri_run(0, t0, dummy, s0);
	dopri_run(1, t1, inc, s1);
	for (int k = 0; k <= DP_STEPS; k++)
		for (int i = 0; i < 13; i++)
			diff = fmax(diff, fabs(t1[k][i] - t0[k][i]));
	g_test_message("DOPRI54 with / without an IMU: %zu / %zu accepted steps, %zu / %zu rejected; truth apart "
		       "by %.3e at most", s1[0], s0[0], s1[1], s0[1], diff);
	g_assert_cmpuint(s1[0], ==, s0[0]);
	g_assert_cmpuint(s1[1], ==, s0[1]);
	g_assert_true(memcmp(t0, t1, sizeof t0) == 0);
	for (int k = 1; k <= DP_STEPS; k++) {
		double ex[3], ref[6];
		cone_dtheta((k - 1) * DP_DT, k * DP_DT, ex); /* torque-free: the force is through the CoM */
		for (int i = 0; i < 3; i++)
			worst_cf = fmax(worst_cf, fabs(inc[k][i] - ex[i]));
		if (k % 10 == 1) {
			dopri_reference(t1[k - 1], ref);
			for (int i = 0; i < 3; i++) {
				worst_th = fmax(worst_th, fabs(inc[k][i] - ref[i]));
				worst_dv = fmax(worst_dv, fabs(inc[k][3 + i] - ref[3 + i]));
			}
		}
	}
	{
		/* the truth's own error: its rate against the closed form at the end */
		const double t = DP_STEPS * DP_DT, k = CONE_K;
		const double w_ex[3] = { CONE_W0[0] * cos(k * t), CONE_W0[0] * sin(k * t), CONE_W0[2] };
		double d[3];
		umb_v3_sub(d, t1[DP_STEPS] + UMB_RB_W, w_ex);
		werr = umb_v3_norm(d);
	}
	g_test_message("DOPRI54 increments: against the reference from the same state: angle %.3e rad, velocity "
		       "%.3e m/s; angle against the closed form %.3e rad (the truth's rate is off it by %.3e rad/s "
		       "at %g s)", worst_th, worst_dv, worst_cf, werr, DP_STEPS * DP_DT);
	/* the steps are the dynamics' (rtol 1e-10, atol 1e-9): the increments
	 * ride on them with the dynamics' local error (the truth's rate drifts
	 * by ~7e-10 rad/s per step; measured 6.7e-10 rad of 1 rad, 1.3e-11 m/s
	 * of F/m dt = 2e-2 m/s), tolerances 3x that */
	g_assert_cmpfloat(worst_th, <, 2e-9);
	g_assert_cmpfloat(worst_dv, <, 4e-11);
	/* against the closed form: the truth's own drift (werr) dominates */
	g_assert_cmpfloat(worst_cf, <, 2 * werr + 1e-9);
	g_test_message("VALIDATION|IMU in the simulator, DOPRI54 truth independent of the IMU|same steps and "
		       "bytes with and without [imu]; increments vs RK4 reference from the same state|%d|%.2e|"
		       "2e-9|rad", DP_STEPS, worst_th);
}

/* The same with the IMU sampling every 4 steps (sample_s = 0.4 s): each
 * reading is the mean rate of its 0.4 s, which propagates the filter over
 * its interval when it arrives (the attitude stays the truth at the
 * samples); between them the estimate is extrapolated with the rate linear
 * through the last two means, exact here at every step: the controller's
 * rate is w0 + a t and the attitude the truth.  The former propagation,
 * each step with the midpoint of the two readings that bound it (held
 * sample means), lagged: measured 1.0e-3 rad/s and 2.3e-3 rad after 20 s. */
static void ekf_sample_mean(double update_s, double *worst_w, double *worst_q, double *rejected)
{
	struct run r;
	struct umb_ekf_config ec;
	struct umb_ekf *ekf;
	struct rate_log log;
	const double I[3] = { 10, 12, 8 }, w0[3] = { 0, 0, 0.3 }, dt = 0.1;
	const double a = 0.08 / I[2];
	memset(&log, 0, sizeof log);
	log.tz = 0.08;
	run_start(&r, 100, I, w0, dt, dt / 10, torque_z_log, &log);
	add_imu(&r, UMB_IMU_COMP_NONE, 4 * dt);
	memset(&ec, 0, sizeof ec);
	ec.sigma_v = 1e-6;
	ec.sigma_u = 1e-9;
	ec.st_sigma_b[0] = ec.st_sigma_b[1] = ec.st_sigma_b[2] = 1e-5;
	ec.init_sigma_att = 1e-4;
	ec.init_sigma_bias = 1e-6;
	ec.update_s = update_s;
	ec.feed_controller = 1;
	g_assert_cmpint(umb_sim_add_component(&r.sim, 0, &umb_ekf_type, &ec, NULL), ==, UMB_OK);
	ekf = umb_sim_component(&r.sim, 0, &umb_ekf_type, 0);
	*worst_w = *worst_q = 0;
	for (int k = 0; k <= 200; k++) {
		evaluate(&r);
		if (k >= 8) { /* two readings: the rate's slope is known */
			*worst_w = fmax(*worst_w, fabs(log.w_z[k] - (w0[2] + a * k * dt)));
			*worst_q = fmax(*worst_q, q_angle(log.q[k], r.sim.sc[0].y + UMB_RB_Q));
		}
		if (k < 200)
			integrate(&r);
	}
	g_assert_cmpint(log.n, ==, 201);
	*rejected = ekf->rejected;
	umb_sim_finish(&r.sim);
}

static void test_ekf_sample_mean(void)
{
	double ww, wq, rej, uw, uq, urej;
	ekf_sample_mean(1e6, &ww, &wq, &rej); /* initialised at t = 0, no update after */
	g_test_message("EKF on the IMU's 4-step sample means: controller rate within %.2e rad/s of w(t), attitude "
		       "within %.2e rad of the truth over 20 s", ww, wq);
	g_assert_cmpfloat(ww, <, 1e-12);
	g_assert_cmpfloat(wq, <, 1e-10);
	/* the (exact) tracker every step: its updates wait for the samples,
	 * where the filter is at the tracker's time, so they agree with it
	 * (applied to the filter still at the last sample, 0.1..0.3 s and
	 * 0.03..0.1 rad behind, they would be outliers) */
	ekf_sample_mean(0.1, &uw, &uq, &urej);
	g_test_message("... with a tracker update due every step: rate %.2e rad/s, attitude %.2e rad, %g refused",
		       uw, uq, urej);
	g_assert_cmpfloat(urej, ==, 0);
	g_assert_cmpfloat(uq, <, 1e-10);
	g_assert_cmpfloat(uw, <, 1e-9);
	g_test_message("VALIDATION|EKF propagation on the IMU's sample means (sample_s = 4 steps)|constant angular "
		       "acceleration, attitude = truth, controller rate = w0 + a t at every step|193|%.2e|1e-12|rad/s",
		       ww);
}

/* A spacecraft without an IMU integrates no extra state. */
static void test_no_imu_no_state(void)
{
	struct run r;
	const double I[3] = { 10, 12, 8 }, w0[3] = { 0.01, 0, 0 };
	run_start(&r, 100, I, w0, 0.1, 0.1, NULL, NULL);
	g_assert_cmpint(r.sim.sc[0].increments, ==, 0);
	g_assert_cmpint(r.sim.sc[0].n, ==, 13);
	add_imu(&r, UMB_IMU_COMP_NONE, 0);
	add_imu(&r, UMB_IMU_COMP_NONE, 0);
	g_assert_cmpint(r.sim.sc[0].n, ==, 19); /* once, however many IMUs */
	umb_sim_finish(&r.sim);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/imu-sim/coning-increments", test_coning_increments);
	g_test_add_func("/imu-sim/coning-attitude", test_coning_attitude);
	g_test_add_func("/imu-sim/constant-acceleration", test_constant_acceleration);
	g_test_add_func("/imu-sim/spin-force", test_spin_force);
	g_test_add_func("/imu-sim/ekf-step-mean", test_ekf_step_mean);
	g_test_add_func("/imu-sim/ekf-sample-mean", test_ekf_sample_mean);
	g_test_add_func("/imu-sim/no-imu-no-state", test_no_imu_no_state);
	g_test_add_func("/imu-sim/dopri-truth", test_dopri_truth);
	return g_test_run();
}
