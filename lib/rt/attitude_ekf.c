/* The [ekf] component: star tracker + gyro multiplicative EKF (umbra/mekf.h),
 * initialised from the first valid star-tracker attitude (bias 0), propagated
 * with the measured rate (point samples: every external step with the mean of
 * the two readings that bound it; the IMU's interval means: each sample
 * interval with its mean when it arrives, extrapolated to the steps between),
 * updated every update_s with the star tracker's attitude when it is valid. */
#include "umbra/attitude_ekf.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "umbra/vecmath.h"

#define OFF(f) offsetof(struct umb_ekf_config, f)
static const struct umb_param params[] = {
	{ "gyro_arw_rad_sqrt_s", UMB_PARAM_NUM, 0, 0, 1, "1e-5", "rad/sqrt(s)", "gyro angle random walk the filter assumes", OFF(sigma_v), NULL },
	{ "gyro_rrw_rad_s_sqrt_s", UMB_PARAM_NUM, 0, 0, 1, "1e-8", "rad/s/sqrt(s)", "gyro bias (rate) random walk the filter assumes", OFF(sigma_u), NULL },
	{ "st_sigma_rad", UMB_PARAM_VEC, 3, 1e-9, 1, "5e-5,5e-5,5e-5", "rad", "star tracker error the filter assumes, per body axis (1 sigma)", OFF(st_sigma_b), NULL },
	{ "init_sigma_att_rad", UMB_PARAM_NUM, 0, 1e-9, 3, "0.01", "rad", "initial attitude uncertainty (1 sigma per axis)", OFF(init_sigma_att), NULL },
	{ "init_sigma_bias_rad_s", UMB_PARAM_NUM, 0, 0, 1, "1e-3", "rad/s", "initial gyro bias uncertainty (1 sigma per axis)", OFF(init_sigma_bias), NULL },
	{ "update_s", UMB_PARAM_NUM, 0, 0, 1e6, "0", "s", "interval between star-tracker updates (0: every external step; use the tracker's sample_s)", OFF(update_s), NULL },
	{ "feed_controller", UMB_PARAM_BOOL, 0, 0, 0, "true", "", "the controller gets the estimate (attitude, bias-corrected rate) instead of the raw measurements", OFF(feed_controller), NULL },
};
#undef OFF

#define OUT(f) offsetof(struct umb_ekf, f)
static const struct umb_comp_channel channels[] = {
	{ "ekf_q_bi", 4, "", "EKF: estimated attitude q_bi", OUT(q_bi) },
	{ "ekf_err_b", 3, "rad", "EKF: estimate against the truth, rotation vector (q_true = dq (x) q_est), body", OUT(err_b) },
	{ "ekf_bias_b", 3, "rad_s", "EKF: estimated gyro bias, body", OUT(bias_b) },
	{ "ekf_sigma_b", 3, "rad", "EKF: attitude standard deviations (sqrt of the covariance diagonal), body", OUT(sigma_b) },
	{ "ekf_nees", 1, "", "EKF: normalised estimation error squared of the attitude (chi-square, 3 dof)", OUT(nees) },
	{ "ekf_valid", 1, "", "EKF: 1 once initialised from the star tracker, 0 before", OUT(valid) },
	{ "ekf_rejected", 1, "", "EKF: updates refused so far (residual above 5 sigma; 3 in a row restart the filter)", OUT(rejected) },
};
#undef OUT

static enum umb_status comp_init(void *state, const void *config, const struct umb_comp_setup *setup,
				 struct umb_err *err)
{
	struct umb_ekf *e = state;
	(void)setup;
	(void)err;
	e->cfg = *(const struct umb_ekf_config *)config;
	e->next_t_s = -INFINITY;
	for (int i = 0; i < 4; i++)
		e->q_bi[i] = NAN;
	for (int i = 0; i < 3; i++)
		e->err_b[i] = e->bias_b[i] = e->sigma_b[i] = NAN;
	e->nees = NAN;
	return UMB_OK;
}

static void comp_finish(void *state)
{
	(void)state;
}

/* Point samples (the [sensors] gyro): propagate the step with the mean of
 * the two readings that bound it; the controller gets the reading. */
static void point_samples(struct umb_ekf *e, const struct umb_comp_io *io, const double w_meas[3], double w_end[3])
{
	if (e->started) {
		double w_mid[3];
		for (int i = 0; i < 3; i++)
			w_mid[i] = 0.5 * (e->w_prev_b[i] + w_meas[i]);
		umb_mekf_propagate(&e->f, w_mid, io->dt_s);
	}
	umb_v3_copy(w_end, w_meas);
	umb_v3_copy(e->w_prev_b, w_meas);
}

/* Interval means (the IMU): a new reading, the mean rate of its interval,
 * propagates the filter from its time to now with it (the rotation of the
 * interval is that of its mean rate: exact for a fixed axis, and the whole
 * interval since the filter's time); between readings the filter waits.
 * w_end: the rate now, linear through the last two means (centred on their
 * intervals), the last mean alone when there is one, the reading before. */
static void interval_means(struct umb_ekf *e, const struct umb_comp_io *io, const double w_meas[3], double w_end[3])
{
	double c = 0;
	if (e->started)
		e->lag++;
	if (e->n_means)
		e->since++;
	if (io->w_meas_interval_s > 0) {
		long n = lround(io->w_meas_interval_s / io->dt_s);
		if (e->started)
			umb_mekf_propagate(&e->f, w_meas, (double)e->lag * io->dt_s);
		e->lag = 0;
		umb_v3_copy(e->w_prev_b, e->w_last_b);
		umb_v3_copy(e->w_last_b, w_meas);
		e->n_prev = e->n_last;
		e->n_last = n > 0 ? n : 1;
		e->since = 0;
		e->n_means++;
	}
	if (e->n_means >= 2) /* centres n_last/2 + since and -(n_last + n_prev)/2 steps apart */
		c = (double)(e->n_last + 2 * e->since) / (double)(e->n_last + e->n_prev);
	for (int i = 0; i < 3; i++)
		w_end[i] = e->n_means ? (1 + c) * e->w_last_b[i] - c * e->w_prev_b[i] : w_meas[i];
}

/* The filter extrapolated over its lag to now (interval means between
 * readings): the attitude by the mean of the linear rate over the lag. */
static void extrapolate(struct umb_ekf *e, double dt_s)
{
	double w[3], c = 0;
	if (e->n_means >= 2)
		c = (double)(e->n_last + 2 * e->since - e->lag) / (double)(e->n_last + e->n_prev);
	for (int i = 0; i < 3; i++)
		w[i] = (1 + c) * e->w_last_b[i] - c * e->w_prev_b[i];
	e->now = e->f;
	umb_mekf_propagate(&e->now, w, (double)e->lag * dt_s);
}

static void comp_step(void *state, struct umb_comp_io *io, struct umb_rng *rng)
{
	struct umb_ekf *e = state;
	struct umb_ctrl_input *m = io->meas;
	const struct umb_mekf *est = &e->f;
	double w_meas[3], w_end[3];
	(void)rng;
	umb_v3_copy(w_meas, m->w_b_meas_rad_s);
	if (io->w_meas_means)
		interval_means(e, io, w_meas, w_end);
	else
		point_samples(e, io, w_meas, w_end);
	/* updates at the filter's time: with interval means at the readings */
	if (m->q_valid && io->t_s >= e->next_t_s - 1e-9 && (!e->started || e->lag == 0)) {
		if (!e->started || e->rejected_in_row >= 3) {
			double bias[3] = { 0, 0, 0 };
			if (e->started)
				umb_v3_copy(bias, e->f.bias_b);
			umb_mekf_init(&e->f, m->q_bi_meas, bias, e->cfg.init_sigma_att, e->cfg.init_sigma_bias, e->cfg.sigma_v,
				      e->cfg.sigma_u);
			e->started = 1;
			e->lag = 0;
			e->rejected_in_row = 0;
		} else if (umb_mekf_update(&e->f, m->q_bi_meas, e->cfg.st_sigma_b)) {
			e->rejected++;
			e->rejected_in_row++;
		} else {
			e->rejected_in_row = 0;
		}
		e->next_t_s = e->cfg.update_s > 0 ? (e->next_t_s == -INFINITY ? io->t_s : e->next_t_s) + e->cfg.update_s
						  : io->t_s;
	}
	if (!e->started)
		return;
	if (e->lag > 0) {
		extrapolate(e, io->dt_s);
		est = &e->now;
	}
	e->valid = 1;
	memcpy(e->q_bi, est->q_bi, sizeof e->q_bi);
	umb_v3_copy(e->bias_b, est->bias_b);
	for (int i = 0; i < 3; i++)
		e->sigma_b[i] = sqrt(est->P[i][i]);
	e->nees = umb_mekf_nees(est, io->q_bi, e->err_b);
	if (e->cfg.feed_controller) {
		memcpy(m->q_bi_meas, est->q_bi, sizeof est->q_bi);
		m->q_valid = 1;
		for (int i = 0; i < 3; i++)
			m->w_b_meas_rad_s[i] = w_end[i] - est->bias_b[i];
	}
}

const struct umb_comp_type umb_ekf_type = {
	"ekf", "attitude estimator: star tracker + gyro multiplicative EKF (Lefferts, Markley & Shuster 1982)",
	UMB_COMP_SENSOR, sizeof(struct umb_ekf_config), sizeof(struct umb_ekf),
	params, sizeof params / sizeof params[0], channels, sizeof channels / sizeof channels[0],
	comp_init, comp_finish, comp_step,
};
