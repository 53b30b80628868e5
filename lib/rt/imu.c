/* Inertial measurement unit: gyro and accelerometer triads with bias,
 * bias instability, random walks, scale factor, misalignment, bandwidth,
 * saturation and resolution (umbra/imu.h). */
#include "umbra/imu.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "umbra/vecmath.h"

#define OFF(f) offsetof(struct umb_imu_config, f)
static const struct umb_param params[] = {
	{ "q_sb", UMB_PARAM_VEC, 4, -1, 1, "1,0,0,0", "", "mounting: sensor axes from body axes", OFF(q_sb), NULL },
	{ "sample_s", UMB_PARAM_NUM, 0, 0, 1e6, "0", "s", "output interval (0: every external step)", OFF(sample_s), NULL },
	{ "gyro_max_rad_s", UMB_PARAM_NUM, 0, 0, 1e3, "0", "rad/s", "gyro input saturation (0: none)", OFF(gyro.max), NULL },
	{ "gyro_bias_rad_s", UMB_PARAM_VEC, 3, -1, 1, "0,0,0", "rad/s", "gyro constant bias, sensor axes", OFF(gyro.bias), NULL },
	{ "gyro_arw_rad_sqrt_s", UMB_PARAM_NUM, 0, 0, 1, "0", "rad/sqrt(s)", "angle random walk N (Allan deviation N/sqrt(tau))", OFF(gyro.random_walk), NULL },
	{ "gyro_bias_instability_rad_s", UMB_PARAM_NUM, 0, 0, 1, "0", "rad/s", "bias instability: flat Allan deviation between the correlation times", OFF(gyro.bias_instability), NULL },
	{ "gyro_bias_tau_min_s", UMB_PARAM_NUM, 0, 1e-3, 1e7, "10", "s", "shortest correlation time of the bias instability", OFF(gyro.bias_tau_min_s), NULL },
	{ "gyro_bias_tau_max_s", UMB_PARAM_NUM, 0, 1e-3, 1e7, "10000", "s", "longest correlation time of the bias instability", OFF(gyro.bias_tau_max_s), NULL },
	{ "gyro_bias_walk_rad_s_sqrt_s", UMB_PARAM_NUM, 0, 0, 1, "0", "rad/s/sqrt(s)", "bias random walk (rate random walk)", OFF(gyro.bias_walk), NULL },
	{ "gyro_scale", UMB_PARAM_VEC, 3, -0.5, 0.5, "0,0,0", "", "scale-factor errors per axis (1e-6 = 1 ppm)", OFF(gyro.scale), NULL },
	{ "gyro_misalign_rad", UMB_PARAM_VEC, 6, -0.1, 0.1, "0,0,0,0,0,0", "rad", "input-axis misalignment xy,xz,yx,yz,zx,zy", OFF(gyro.misalign), NULL },
	{ "gyro_bandwidth_hz", UMB_PARAM_NUM, 0, 0, 1e5, "0", "Hz", "first-order low-pass (0: none)", OFF(gyro.bandwidth_hz), NULL },
	{ "gyro_resolution_rad", UMB_PARAM_NUM, 0, 0, 1, "0", "rad", "quantum of the angle increments (0: none)", OFF(gyro.resolution), NULL },
	{ "accel_max_m_s2", UMB_PARAM_NUM, 0, 0, 1e4, "0", "m/s^2", "accelerometer input saturation (0: none)", OFF(accel.max), NULL },
	{ "accel_bias_m_s2", UMB_PARAM_VEC, 3, -10, 10, "0,0,0", "m/s^2", "accelerometer constant bias, sensor axes", OFF(accel.bias), NULL },
	{ "accel_vrw_m_s_sqrt_s", UMB_PARAM_NUM, 0, 0, 10, "0", "m/s/sqrt(s)", "velocity random walk", OFF(accel.random_walk), NULL },
	{ "accel_bias_instability_m_s2", UMB_PARAM_NUM, 0, 0, 10, "0", "m/s^2", "bias instability: flat Allan deviation", OFF(accel.bias_instability), NULL },
	{ "accel_bias_tau_min_s", UMB_PARAM_NUM, 0, 1e-3, 1e7, "10", "s", "shortest correlation time of the bias instability", OFF(accel.bias_tau_min_s), NULL },
	{ "accel_bias_tau_max_s", UMB_PARAM_NUM, 0, 1e-3, 1e7, "10000", "s", "longest correlation time of the bias instability", OFF(accel.bias_tau_max_s), NULL },
	{ "accel_bias_walk_m_s2_sqrt_s", UMB_PARAM_NUM, 0, 0, 10, "0", "m/s^2/sqrt(s)", "accelerometer bias random walk", OFF(accel.bias_walk), NULL },
	{ "accel_scale", UMB_PARAM_VEC, 3, -0.5, 0.5, "0,0,0", "", "scale-factor errors per axis", OFF(accel.scale), NULL },
	{ "accel_misalign_rad", UMB_PARAM_VEC, 6, -0.1, 0.1, "0,0,0,0,0,0", "rad", "input-axis misalignment xy,xz,yx,yz,zx,zy", OFF(accel.misalign), NULL },
	{ "accel_bandwidth_hz", UMB_PARAM_NUM, 0, 0, 1e5, "0", "Hz", "first-order low-pass (0: none)", OFF(accel.bandwidth_hz), NULL },
	{ "accel_resolution_m_s", UMB_PARAM_NUM, 0, 0, 10, "0", "m/s", "quantum of the velocity increments (0: none)", OFF(accel.resolution), NULL },
	/* coning and sculling (issue 10, slews and IMU) */
	{ "coning_sculling", UMB_PARAM_ENUM, 0, 0, 0, "none", "", "none|two-sample|recursive: compensation of imu_dphi / imu_dv_comp over the external steps of a sample (two-sample: sample_s = 2 steps)", OFF(coning_sculling), NULL },
};
#undef OFF

#define OUT(f) offsetof(struct umb_imu, f)
static const struct umb_comp_channel channels[] = {
	{ "imu_dtheta", 3, "rad", "IMU: angle increments of the last sample interval, sensor axes", OUT(dtheta) },
	{ "imu_dv", 3, "m_s", "IMU: velocity increments of the last sample interval, sensor axes", OUT(dv) },
	{ "imu_w_b", 3, "rad_s", "IMU: measured rate (increments / interval), body", OUT(w_b) },
	{ "imu_a_b", 3, "m_s2", "IMU: measured specific force (increments / interval), body", OUT(a_b) },
	{ "imu_dphi", 3, "rad", "IMU: coning-compensated rotation vector of the last sample interval, sensor axes", OUT(dphi) },
	{ "imu_dv_comp", 3, "m_s", "IMU: sculling- and rotation-compensated velocity increment, sensor axes at the interval start", OUT(dv_comp) },
};
#undef OUT

/* Allan variance of a first-order Gauss-Markov process of unit variance
 * and correlation time T at averaging time tau (IEEE Std 952-1997, C.6). */
static double avar_gm(double tau, double T)
{
	double x = tau / T;
	return 2.0 * T / tau * (1.0 - (3.0 - 4.0 * exp(-x) + exp(-2.0 * x)) / (2.0 * x));
}

static enum umb_status triad_init(struct umb_imu_triad *t, const struct umb_imu_triad_config *c, const char *pfx,
				  struct umb_err *err)
{
	const double *m = c->misalign;
	memset(t, 0, sizeof *t);
	if (c->bias_instability > 0 && !(c->bias_tau_min_s <= c->bias_tau_max_s))
		return umb_err_set(err, UMB_ERR_INVALID, "%s_bias_tau_min_s = %g exceeds %s_bias_tau_max_s = %g", pfx,
				   c->bias_tau_min_s, pfx, c->bias_tau_max_s);
	/* x_m = (I + diag(s) + M) x; row i: axis i picks up the others */
	t->m[0][0] = 1 + c->scale[0];
	t->m[1][1] = 1 + c->scale[1];
	t->m[2][2] = 1 + c->scale[2];
	t->m[0][1] = m[0];
	t->m[0][2] = m[1];
	t->m[1][0] = m[2];
	t->m[1][2] = m[3];
	t->m[2][0] = m[4];
	t->m[2][1] = m[5];
	if (c->bias_instability > 0) {
		double ratio = c->bias_tau_max_s / c->bias_tau_min_s, tau_mid, av = 0;
		int n = (int)lround(log10(ratio)) + 1;
		if (n > UMB_IMU_MAX_GM)
			return umb_err_set(err, UMB_ERR_INVALID,
					   "%s_bias_tau_max_s / %s_bias_tau_min_s = %g: at most %d decades", pfx, pfx,
					   ratio, UMB_IMU_MAX_GM - 1);
		t->n_gm = n;
		/* one process per decade: flat to +-4 % inside [2 T_min, T_max / 2] */
		for (int k = 0; k < n; k++)
			t->sig[k] = n > 1 ? c->bias_tau_max_s * pow(ratio, -(double)k / (n - 1)) : c->bias_tau_max_s;
		tau_mid = sqrt(c->bias_tau_min_s * c->bias_tau_max_s);
		for (int k = 0; k < n; k++)
			av += avar_gm(tau_mid, t->sig[k]);
		/* sig[] held the correlation times; now phi and the sigma per process */
		for (int k = 0; k < n; k++) {
			t->phi[k] = t->sig[k];
			t->sig[k] = c->bias_instability / sqrt(av);
		}
		/* start in the stationary state: drawn at the first step */
	}
	return UMB_OK;
}

enum umb_status umb_imu_init(struct umb_imu *imu, const struct umb_imu_config *cfg, struct umb_err *err)
{
	double q[4], dcm[3][3];
	struct umb_imu_triad g, a;
	enum umb_status st;
	if ((st = umb_comp_mounting(cfg->q_sb, q, dcm, err)) || (st = triad_init(&g, &cfg->gyro, "gyro", err)) ||
	    (st = triad_init(&a, &cfg->accel, "accel", err)))
		return st;
	if (cfg->coning_sculling < UMB_IMU_COMP_NONE || cfg->coning_sculling > UMB_IMU_COMP_RECURSIVE)
		return umb_err_set(err, UMB_ERR_INVALID, "coning_sculling = %d: none, two-sample or recursive",
				   cfg->coning_sculling);
	memset(imu, 0, sizeof *imu);
	imu->g = g;
	imu->a = a;
	memcpy(imu->dcm_sb, dcm, sizeof dcm);
	imu->cfg = *cfg;
	/* the correlation times are kept in phi until the step size is known */
	return UMB_OK;
}

/* Corrupt, filter and integrate one triad over dt; x_s in sensor axes. */
static void triad_step(struct umb_imu_triad *t, const struct umb_imu_triad_config *c, struct umb_rng *rng,
		       const double x_s[3], double dt)
{
	double y[3];
	umb_m3_mul_v3(y, t->m, x_s);
	for (int i = 0; i < 3; i++) {
		double b = c->bias[i] + t->b_rw[i];
		for (int k = 0; k < t->n_gm; k++)
			b += t->b_gm[i][k];
		y[i] += b;
		if (c->max > 0)
			y[i] = fmax(-c->max, fmin(c->max, y[i]));
	}
	if (c->bandwidth_hz > 0) {
		/* exact step response of the PT1 with the input held over dt */
		double a = 1.0 - exp(-2.0 * M_PI * c->bandwidth_hz * dt);
		if (!t->filt_init) {
			umb_v3_copy(t->filt, y);
			t->filt_init = 1;
		}
		for (int i = 0; i < 3; i++)
			t->filt[i] += a * (y[i] - t->filt[i]);
		umb_v3_copy(y, t->filt);
	}
	for (int i = 0; i < 3; i++) {
		t->acc[i] += y[i] * dt;
		if (c->random_walk > 0)
			t->acc[i] += c->random_walk * sqrt(dt) * umb_rng_normal(rng);
	}
	/* bias processes advance to the end of the step */
	for (int i = 0; i < 3; i++) {
		if (c->bias_walk > 0)
			t->b_rw[i] += c->bias_walk * sqrt(dt) * umb_rng_normal(rng);
		for (int k = 0; k < t->n_gm; k++)
			t->b_gm[i][k] = t->sig[k] ? t->phi[k] * t->b_gm[i][k] +
					t->sig[k] * sqrt(1.0 - t->phi[k] * t->phi[k]) * umb_rng_normal(rng) : 0.0;
	}
}

/* Quantised increments of the interval; the remainder is carried. */
static void triad_sample(struct umb_imu_triad *t, double res, double out[3])
{
	for (int i = 0; i < 3; i++) {
		double v = t->acc[i] + t->carry[i];
		out[i] = res > 0 ? res * floor(v / res + 0.5) : v;
		t->carry[i] = v - out[i];
		t->acc[i] = 0;
	}
}

/* Turn correlation times into per-step factors and draw the stationary
 * start of the bias processes (first step, when dt is known). */
static void triad_start(struct umb_imu_triad *t, struct umb_rng *rng, double dt)
{
	for (int k = 0; k < t->n_gm; k++) {
		double T = t->phi[k];
		t->phi[k] = exp(-dt / T);
		for (int i = 0; i < 3; i++)
			t->b_gm[i][k] = t->sig[k] * umb_rng_normal(rng);
	}
}

/* Coning and sculling terms of one minor interval with the corrupted
 * increments da, dv (sensor axes), before they join the sums. */
static void compensate_minor(struct umb_imu *imu, const double da[3], const double dv[3])
{
	double a[3], u[3], c[3];
	switch (imu->cfg.coning_sculling) {
	case UMB_IMU_COMP_TWO_SAMPLE:
		if (imu->n_minor == 0) {
			umb_v3_copy(imu->da_1, da);
			umb_v3_copy(imu->dv_1, dv);
		}
		break;
	case UMB_IMU_COMP_RECURSIVE:
		/* beta += 1/2 (alpha + da_prev / 6) x da;
		 * s += 1/2 ((alpha + da_prev / 6) x dv + (ups + dv_prev / 6) x da) */
		umb_v3_axpy(a, imu->alpha, 1.0 / 6.0, imu->da_prev);
		umb_v3_axpy(u, imu->ups, 1.0 / 6.0, imu->dv_prev);
		umb_v3_cross(c, a, da);
		umb_v3_axpy(imu->beta, imu->beta, 0.5, c);
		umb_v3_cross(c, a, dv);
		umb_v3_axpy(imu->scul, imu->scul, 0.5, c);
		umb_v3_cross(c, u, da);
		umb_v3_axpy(imu->scul, imu->scul, 0.5, c);
		break;
	default:
		break;
	}
	umb_v3_add(imu->alpha, imu->alpha, da);
	umb_v3_add(imu->ups, imu->ups, dv);
	umb_v3_copy(imu->da_prev, da);
	umb_v3_copy(imu->dv_prev, dv);
	imu->n_minor++;
}

/* The compensated outputs of the sample; the sums start again. */
static void compensate_sample(struct umb_imu *imu)
{
	double c[3];
	if (imu->cfg.coning_sculling == UMB_IMU_COMP_TWO_SAMPLE) {
		/* the second "sample" is the rest of the interval (exactly one
		 * minor interval when sample_s is two steps, as init checks) */
		double da2[3], dv2[3];
		umb_v3_sub(da2, imu->alpha, imu->da_1);
		umb_v3_sub(dv2, imu->ups, imu->dv_1);
		umb_v3_cross(c, imu->da_1, da2);
		umb_v3_scale(imu->beta, c, 2.0 / 3.0);
		umb_v3_cross(c, imu->da_1, dv2);
		umb_v3_scale(imu->scul, c, 2.0 / 3.0);
		umb_v3_cross(c, imu->dv_1, da2);
		umb_v3_axpy(imu->scul, imu->scul, 2.0 / 3.0, c);
	}
	umb_v3_add(imu->dphi, imu->alpha, imu->beta);
	umb_v3_copy(imu->dv_comp, imu->ups);
	if (imu->cfg.coning_sculling != UMB_IMU_COMP_NONE) {
		/* rotation compensation 1/2 alpha x ups (Savage part 2) and sculling */
		umb_v3_cross(c, imu->alpha, imu->ups);
		umb_v3_axpy(imu->dv_comp, imu->dv_comp, 0.5, c);
		umb_v3_add(imu->dv_comp, imu->dv_comp, imu->scul);
	}
	umb_v3_set(imu->alpha, 0, 0, 0);
	umb_v3_set(imu->ups, 0, 0, 0);
	umb_v3_set(imu->beta, 0, 0, 0);
	umb_v3_set(imu->scul, 0, 0, 0);
	imu->n_minor = 0;
}

/* One step with the true rate and specific force (sensor axes) held. */
static int imu_step_s(struct umb_imu *imu, struct umb_rng *rng, const double w_s[3], const double f_s[3],
		      double dt_s)
{
	double ws[3], g0[3], a0[3], da[3], dv[3];
	const double T = imu->cfg.sample_s > 0 ? imu->cfg.sample_s : dt_s;
	if (!(dt_s > 0))
		return 0;
	if (!imu->started) {
		triad_start(&imu->g, rng, dt_s);
		triad_start(&imu->a, rng, dt_s);
		imu->started = 1;
	}
	umb_v3_copy(g0, imu->g.acc);
	umb_v3_copy(a0, imu->a.acc);
	triad_step(&imu->g, &imu->cfg.gyro, rng, w_s, dt_s);
	triad_step(&imu->a, &imu->cfg.accel, rng, f_s, dt_s);
	umb_v3_sub(da, imu->g.acc, g0);
	umb_v3_sub(dv, imu->a.acc, a0);
	compensate_minor(imu, da, dv);
	imu->t_acc_s += dt_s;
	if (imu->t_acc_s < T * (1 - 1e-9))
		return 0;
	compensate_sample(imu);
	triad_sample(&imu->g, imu->cfg.gyro.resolution, imu->dtheta);
	triad_sample(&imu->a, imu->cfg.accel.resolution, imu->dv);
	umb_m3t_mul_v3(ws, imu->dcm_sb, imu->dtheta);
	umb_v3_scale(imu->w_b, ws, 1.0 / imu->t_acc_s);
	umb_m3t_mul_v3(ws, imu->dcm_sb, imu->dv);
	umb_v3_scale(imu->a_b, ws, 1.0 / imu->t_acc_s);
	imu->t_acc_s = 0;
	return 1;
}

int umb_imu_step(struct umb_imu *imu, struct umb_rng *rng, const double w_b[3], const double f_b[3], double dt_s)
{
	double w_s[3], f_s[3];
	umb_m3_mul_v3(w_s, imu->dcm_sb, w_b);
	umb_m3_mul_v3(f_s, imu->dcm_sb, f_b);
	return imu_step_s(imu, rng, w_s, f_s, dt_s);
}

int umb_imu_step_increments(struct umb_imu *imu, struct umb_rng *rng, const double dtheta_b[3],
			    const double dv_b[3], double dt_s)
{
	double w_s[3], f_s[3];
	if (!(dt_s > 0))
		return 0;
	umb_m3_mul_v3(w_s, imu->dcm_sb, dtheta_b);
	umb_m3_mul_v3(f_s, imu->dcm_sb, dv_b);
	umb_v3_scale(w_s, w_s, 1.0 / dt_s);
	umb_v3_scale(f_s, f_s, 1.0 / dt_s);
	return imu_step_s(imu, rng, w_s, f_s, dt_s);
}

/* ---- the component -------------------------------------------------------- */

static enum umb_status comp_init(void *state, const void *config, const struct umb_comp_setup *setup,
				 struct umb_err *err)
{
	const struct umb_imu_config *c = config;
	if (c->coning_sculling == UMB_IMU_COMP_TWO_SAMPLE && !(fabs(c->sample_s - 2 * setup->dt_s) <= 1e-9 * setup->dt_s))
		return umb_err_set(err, UMB_ERR_INVALID,
				   "coning_sculling = two-sample needs sample_s = 2 external steps (%g s), not %g s",
				   2 * setup->dt_s, c->sample_s);
	/* the simulator integrates the true increments of every step for us */
	if (setup->step_increments)
		*setup->step_increments = 1;
	return umb_imu_init(state, config, err);
}

static void comp_finish(void *state)
{
	(void)state;
}

static void comp_step(void *state, struct umb_comp_io *io, struct umb_rng *rng)
{
	struct umb_imu *imu = state;
	if (io->dtheta_step_b) {
		/* the truth integrated with the state over the step that ends now
		 * (none yet at the first step): the outputs are back-differences */
		io->w_meas_means = 1;
		if (io->dt_step_s > 0) {
			/* a new reading: the mean rate of the sample interval that ends now */
			double interval_s = imu->t_acc_s + io->dt_step_s;
			if (umb_imu_step_increments(imu, rng, io->dtheta_step_b, io->dv_step_b, io->dt_step_s))
				io->w_meas_interval_s = interval_s;
		}
	} else {
		/* a caller without increments: rate and specific force (the
		 * surface forces of the step over the mass) held over the step */
		double f_b[3];
		umb_v3_scale(f_b, io->f_surface_b, 1.0 / io->body->mass_kg);
		umb_imu_step(imu, rng, io->w_b, f_b, io->dt_s);
	}
	umb_v3_copy(io->meas->w_b_meas_rad_s, imu->w_b);
}

const struct umb_comp_type umb_imu_type = {
	"imu", "gyro and accelerometer triads: bias, instability, random walks, scale, misalignment, bandwidth, resolution (HPS 2.4.2)",
	UMB_COMP_SENSOR, sizeof(struct umb_imu_config), sizeof(struct umb_imu),
	params, sizeof params / sizeof params[0], channels, sizeof channels / sizeof channels[0],
	comp_init, comp_finish, comp_step,
};
