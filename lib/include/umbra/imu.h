/* Umbra: inertial measurement unit, three gyros and three accelerometers
 * (HPS 2.4.2), a simulator component.
 *
 * Each channel (sensor axes from body axes by q_sb) measures
 *
 *   x_m = sat( (I + diag(s) + M) x + b0 + b_inst(t) + b_rw(t) ) + white noise
 *
 * with x the true body rate (gyros) or the specific force, the
 * non-gravitational acceleration of the spacecraft (accelerometers, proof
 * mass at the centre of mass); s the scale-factor errors, M the input-axis
 * misalignment (off-diagonal small angles), b0 the constant bias, b_inst
 * the bias instability (flicker noise: a sum of first-order Gauss-Markov
 * processes, one per decade of correlation time between the given bounds,
 * scaled so the Allan deviation is flat at the given level there; Allan
 * deviation of the sum within +-4 % of it from twice the shortest to half
 * the longest correlation time), b_rw a bias random walk (rate random walk,
 * Allan slope +1/2), and the white noise given as angle / velocity random
 *  walk N (Allan deviation N / sqrt(tau), slope -1/2).  The corrupted value
 * (white noise excepted, so its integral stays exact) passes a first-order
 * low-pass of the given bandwidth, is integrated over
 * each external step (the error model acts on the step's mean of the true
 * rate and force; the white noise enters as N sqrt(dt) per step, the exact
 * integral of white noise) and the increments accumulated over the sample
 * interval are quantised to the resolution, the remainder carried to the
 * next sample (no drift from the quantisation).  Outputs the angle and
 * velocity increments of the last sample interval (sensor axes) and the
 * rate they imply in body axes, which replaces the controller's measured
 * rate.  Not modelled: scale-factor stability (drift), g-sensitivity of
 * the gyros, lever arm of the accelerometers, temperature.
 *
 * Coning and sculling compensation (coning_sculling; Savage, "Strapdown
 * inertial navigation integration algorithm design", J. Guid. Control
 * Dyn. 21, 1998, parts 1 and 2): each external step is a minor
 * interval with corrupted increments da_m, dv_m (unquantised, as the IMU's
 * own high-rate processor sees them); over the sample interval the
 * rotation vector phi = alpha + beta (alpha = sum da_m, beta the coning
 * term) and the velocity increment dv = ups + 1/2 alpha x ups + s (ups =
 * sum dv_m, 1/2 alpha x ups the rotation compensation, s the sculling
 * term), both in the sensor axes of the interval's start:
 *   two-sample (Miller 1983; Ignagni 1990; its sculling dual, Ignagni 1998):
 *     two minor intervals per sample,
 *     beta = 2/3 da_1 x da_2, s = 2/3 (da_1 x dv_2 + dv_1 x da_2);
 *   recursive (Savage 1998): any number of minor
 *     intervals, beta_m = beta_m-1 + 1/2 (alpha_m-1 + 1/6 da_m-1) x da_m,
 *     s_m = s_m-1 + 1/2 ((alpha_m-1 + 1/6 da_m-1) x dv_m
 *                        + (ups_m-1 + 1/6 dv_m-1) x da_m)
 *     (da_m-1 of the previous minor interval, also across samples);
 *   none: phi = alpha, dv = ups.
 * Under classic coning at frequency W with half-angle b the coning error of
 * the two-sample algorithm is -sin^2 b (W T)^5 / 960 per sample of T
 * against the uncompensated -1/2 sin^2 b (W T - sin W T).
 *
 * In the simulator (umbra sim) the truth is integrated continuously: the
 * true angle increment int w_b dt and velocity increment int f_b dt of
 * each external step are integrated with the state (every RK4 stage) and
 * given to umb_imu_step_increments at the step's end, so the outputs at a
 * sample time are the back-differences of [t - sample_s, t] with the
 * coning and sculling inside each step; umb_imu_step (rate and force held
 * over the step) is for callers that do not integrate the truth.
 *
 * Scenario group [imu]; outputs imu_dtheta, imu_dv, imu_w_b, imu_a_b,
 * imu_dphi, imu_dv_comp. */
#ifndef UMBRA_IMU_H
#define UMBRA_IMU_H

#include "umbra/component.h"

#ifdef __cplusplus
extern "C" {
#endif

#define UMB_IMU_MAX_GM 8   /* Gauss-Markov terms of the bias instability */

/* Error model of one triad. */
struct umb_imu_triad_config {
	double max;                /* saturation of the input (rad/s or m/s^2), 0: none */
	double bias[3];            /* constant bias (rad/s or m/s^2) */
	double random_walk;        /* ARW (rad/sqrt(s)) or VRW (m/s/sqrt(s)) */
	double bias_instability;   /* flat Allan deviation of the bias (rad/s or m/s^2) */
	double bias_tau_min_s, bias_tau_max_s; /* correlation-time bounds of the instability */
	double bias_walk;          /* bias random walk (rad/s/sqrt(s) or m/s^2/sqrt(s)) */
	double scale[3];           /* scale-factor errors (fraction, 1e-6 = 1 ppm) */
	double misalign[6];        /* input-axis misalignment xy, xz, yx, yz, zx, zy (rad) */
	double bandwidth_hz;       /* first-order low-pass, 0: none */
	double resolution;         /* quantum of the increments (rad or m/s), 0: none */
};

struct umb_imu_config {
	double q_sb[4];            /* sensor axes from body axes */
	double sample_s;           /* output interval (s), 0: every external step */
	struct umb_imu_triad_config gyro, accel;
	int coning_sculling;       /* enum umb_imu_compensation */
};

enum umb_imu_compensation { UMB_IMU_COMP_NONE, UMB_IMU_COMP_TWO_SAMPLE, UMB_IMU_COMP_RECURSIVE };

struct umb_imu_triad {
	double m[3][3];            /* I + diag(s) + M */
	double b_gm[3][UMB_IMU_MAX_GM], phi[UMB_IMU_MAX_GM], sig[UMB_IMU_MAX_GM];
	int n_gm;
	double b_rw[3];
	double filt[3];            /* low-pass state */
	int filt_init;
	double acc[3];             /* integral since the last sample (unquantised) */
	double carry[3];           /* quantisation remainder */
};

struct umb_imu {
	/* output channels */
	double dtheta[3];          /* angle increments of the last sample (rad, sensor) */
	double dv[3];              /* velocity increments (m/s, sensor) */
	double w_b[3];             /* dtheta / interval in body axes (rad/s) */
	double a_b[3];             /* dv / interval in body axes (m/s^2) */
	double dphi[3];            /* coning-compensated rotation vector of the last sample (rad, sensor) */
	double dv_comp[3];         /* sculling- and rotation-compensated velocity increment (m/s, sensor) */
	/* model */
	struct umb_imu_config cfg;
	double dcm_sb[3][3];
	struct umb_imu_triad g, a;
	double t_acc_s;            /* time accumulated since the last sample */
	int started;               /* bias processes drawn (first step) */
	/* coning and sculling over the minor intervals of the sample (sensor axes) */
	double alpha[3], ups[3];   /* sums of the angle and velocity increments */
	double beta[3], scul[3];   /* coning and sculling terms */
	double da_prev[3], dv_prev[3]; /* increments of the previous minor interval */
	double da_1[3], dv_1[3];   /* two-sample: the first minor interval */
	int n_minor;               /* minor intervals in the current sample */
};

extern const struct umb_comp_type umb_imu_type;

/* Set up from cfg (errors name the key). */
enum umb_status umb_imu_init(struct umb_imu *imu, const struct umb_imu_config *cfg, struct umb_err *err);

/* Integrate over dt_s (the same at every call: the bias processes are
 * discretised with the first one) with true body rate w_b (rad/s) and
 * specific force f_b (m/s^2, body) held; when the sample interval is
 * complete the outputs are updated and 1 returned. */
int umb_imu_step(struct umb_imu *imu, struct umb_rng *rng, const double w_b[3], const double f_b[3], double dt_s);

/* The same with the true increments of the step given instead of held
 * values: the angle increment dtheta_b (rad, integral of the body rate) and
 * the velocity increment dv_b (m/s, integral of the specific force), both
 * body axes; the error model acts on their means over the step. */
int umb_imu_step_increments(struct umb_imu *imu, struct umb_rng *rng, const double dtheta_b[3],
			    const double dv_b[3], double dt_s);

#ifdef __cplusplus
}
#endif

#endif
