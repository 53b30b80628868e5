/* The [ekf] component: star tracker + gyro multiplicative EKF (umbra/mekf.h),
 * initialised from the first valid star-tracker attitude (bias 0), propagated
 * every external step with the measured rate, updated every update_s with the
 * star tracker's attitude when it is valid. */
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

static void comp_step(void *state, struct umb_comp_io *io, struct umb_rng *rng)
{
	struct umb_ekf *e = state;
	struct umb_ctrl_input *m = io->meas;
	double w_meas[3], w_end[3];
	const int mean = io->w_meas_step_mean;
	(void)rng;
	umb_v3_copy(w_meas, m->w_b_meas_rad_s);
	if (e->started) {
		/* a point sample (the [sensors] gyro): the mean of the readings
		 * that bound the step; the IMU's reading is already the step's mean */
		double w_mid[3];
		for (int i = 0; i < 3; i++)
			w_mid[i] = mean ? w_meas[i] : 0.5 * (e->w_prev_b[i] + w_meas[i]);
		umb_mekf_propagate(&e->f, w_mid, io->dt_s);
	}
	/* the rate now: a step mean lags by half a step, so extrapolate the
	 * last two (the first one as it is) */
	for (int i = 0; i < 3; i++)
		w_end[i] = mean && e->prev_step_mean ? 1.5 * w_meas[i] - 0.5 * e->w_prev_b[i] : w_meas[i];
	umb_v3_copy(e->w_prev_b, w_meas);
	e->prev_step_mean = mean;
	if (m->q_valid && io->t_s >= e->next_t_s - 1e-9) {
		if (!e->started || e->rejected_in_row >= 3) {
			double bias[3] = { 0, 0, 0 };
			if (e->started)
				umb_v3_copy(bias, e->f.bias_b);
			umb_mekf_init(&e->f, m->q_bi_meas, bias, e->cfg.init_sigma_att, e->cfg.init_sigma_bias, e->cfg.sigma_v,
				      e->cfg.sigma_u);
			e->started = 1;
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
	e->valid = 1;
	memcpy(e->q_bi, e->f.q_bi, sizeof e->q_bi);
	umb_v3_copy(e->bias_b, e->f.bias_b);
	for (int i = 0; i < 3; i++)
		e->sigma_b[i] = sqrt(e->f.P[i][i]);
	e->nees = umb_mekf_nees(&e->f, io->q_bi, e->err_b);
	if (e->cfg.feed_controller) {
		memcpy(m->q_bi_meas, e->f.q_bi, sizeof e->f.q_bi);
		m->q_valid = 1;
		for (int i = 0; i < 3; i++)
			m->w_b_meas_rad_s[i] = w_end[i] - e->f.bias_b[i];
	}
}

const struct umb_comp_type umb_ekf_type = {
	"ekf", "attitude estimator: star tracker + gyro multiplicative EKF (Lefferts, Markley & Shuster 1982)",
	UMB_COMP_SENSOR, sizeof(struct umb_ekf_config), sizeof(struct umb_ekf),
	params, sizeof params / sizeof params[0], channels, sizeof channels / sizeof channels[0],
	comp_init, comp_finish, comp_step,
};
