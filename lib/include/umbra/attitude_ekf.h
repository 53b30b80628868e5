/* Umbra: the attitude estimator component [ekf]: the multiplicative EKF of
 * umbra/mekf.h on the measured rate (IMU or [sensors] gyro) and the star tracker's
 * attitude, run after the sensor components; with feed_controller (default) the
 * controller gets the estimated attitude and the bias-corrected rate instead of the
 * raw measurements.  A rate that is a point sample (the [sensors] gyro) propagates a
 * step with the mean of the readings that bound it.  The IMU's readings are the means
 * of its sample intervals (umb_comp_io.w_meas_means, w_meas_interval_s): the filter
 * propagates each interval with its mean when the reading arrives, so it lives at the
 * IMU's sample times (a star-tracker update waits for the next one), and between them
 * it gives the estimate extrapolated to the step: the rate linear through the last two
 * means (at a sample, 3/2 w_k - 1/2 w_k-1 for equal intervals; exact for a rate linear
 * in time) and the attitude propagated with its mean since the sample.  Three
 * refused updates in a row (residual above 5 sigma: the estimate lost) restart the
 * filter from the star tracker's attitude, keeping the bias estimate. */
#ifndef UMBRA_ATTITUDE_EKF_H
#define UMBRA_ATTITUDE_EKF_H

#include "umbra/component.h"
#include "umbra/mekf.h"

#ifdef __cplusplus
extern "C" {
#endif

struct umb_ekf_config {
	double sigma_v;          /* gyro angle random walk assumed (rad/sqrt(s)) */
	double sigma_u;          /* gyro rate random walk assumed (rad/s/sqrt(s)) */
	double st_sigma_b[3];    /* star tracker error assumed, per body axis (rad) */
	double init_sigma_att;   /* initial attitude sigma (rad) */
	double init_sigma_bias;  /* initial bias sigma (rad/s) */
	double update_s;         /* interval between updates (s; 0: every external step) */
	int feed_controller;
};

struct umb_ekf {
	/* output channels */
	double q_bi[4];          /* estimate */
	double err_b[3];         /* estimate against the truth (rad, body) */
	double bias_b[3];        /* estimated gyro bias (rad/s) */
	double sigma_b[3];       /* sqrt of the attitude covariance diagonal (rad) */
	double nees;             /* err^T P_att^-1 err */
	double valid;            /* 1 once initialised */
	double rejected;         /* updates refused so far (outliers, singular) */
	/* state */
	struct umb_ekf_config cfg;
	struct umb_mekf f;
	int started;
	int rejected_in_row;     /* consecutive refused updates: 3 restart the filter */
	double w_prev_b[3];      /* the rate reading of the previous step (point samples), the
				  * mean of the interval before the last one (interval means) */
	double next_t_s;
	/* interval means (umb_comp_io.w_meas_means): */
	double w_last_b[3];      /* the last reading, the mean over its interval */
	int n_means;             /* readings so far (2 and more: extrapolate) */
	long n_last, n_prev;     /* external steps in the last and the previous interval */
	long since;              /* external steps since the last reading */
	long lag;                /* external steps the filter is behind the current one */
	struct umb_mekf now;     /* the filter extrapolated to the current step */
};

extern const struct umb_comp_type umb_ekf_type;

#ifdef __cplusplus
}
#endif

#endif
