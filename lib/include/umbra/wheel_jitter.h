/* Umbra: reaction-wheel imbalance and speed-dependent disturbance harmonics
 * (HPS 2.4.7), a simulator actuator component acting on every wheel of the
 * [wheels] group.
 *
 * A wheel spinning at w (rad/s, relative to the body) pushes the body through its static imbalance U_s
 * (kg m) with the radial force U_s w^2 and twists it through its dynamic
 * imbalance U_d (kg m^2) with the radial torque U_d w^2, both turning with
 * the rotor in the plane normal to the spin axis (Masterson, Miller &
 * Grogan, J. Sound Vib. 249, 2002: the fundamental harmonic), plus the
 * radial torque harmonics C_i w^2 at h_i times the wheel speed (bearing and
 * motor harmonics: the speed-dependent disturbance spectrum, amplitude
 * growing with w^2 at frequencies proportional to w), each with a random
 * phase drawn once from the instance's generator.  The static force acts at
 * the wheel's position (positions_m, body): its torque about the current
 * centre of mass is added.  Within an external step dt the rotating vectors
 * enter as their exact mean over the step (phase advance h w dt: the mean
 * of cos over [p0, p1] is (sin p1 - sin p0) / (p1 - p0)), so the impulse of
 * the step is right; jitter above the step's Nyquist frequency shows only
 * through this mean (use a smaller step to resolve it).
 *
 * Scenario group [wheel_jitter]; outputs rw_jitter_force_b, rw_jitter_torque_b. */
#ifndef UMBRA_WHEEL_JITTER_H
#define UMBRA_WHEEL_JITTER_H

#include "umbra/component.h"

#ifdef __cplusplus
extern "C" {
#endif

#define UMB_RWJ_MAX_HARM 8

struct umb_rwj_config {
	double static_kgm;                 /* U_s per wheel (kg m) */
	double dynamic_kgm2;               /* U_d per wheel (kg m^2) */
	double positions_m[3 * UMB_RB_MAX_WHEELS]; /* wheel positions (body, m), 3 per wheel; NaN: at the CoM */
	double harmonics[UMB_RWJ_MAX_HARM];        /* h_i (multiples of the wheel speed); NaN: none */
	double harmonic_Nms2[UMB_RWJ_MAX_HARM];    /* C_i (N m per (rad/s)^2) */
};

struct umb_rwj {
	double force_b[3], torque_b[3];    /* step means (N, N m about the CoM, body) */
	struct umb_rwj_config cfg;
	size_t n_wheels;
	int n_harm;
	double e1[UMB_RB_MAX_WHEELS][3], e2[UMB_RB_MAX_WHEELS][3]; /* radial axes of each wheel */
	double r_b[UMB_RB_MAX_WHEELS][3];
	/* angle of each turning vector (rad): static, dynamic, harmonics; random at the start */
	double phase[UMB_RB_MAX_WHEELS][UMB_RWJ_MAX_HARM + 2];
	/* the end angle of the last step (before the wrap to [0, 2 pi)) with its
	 * sine and cosine: the next step's start when no wrap happened (NaN: none) */
	double end_rad[UMB_RB_MAX_WHEELS][UMB_RWJ_MAX_HARM + 2];
	double end_sin[UMB_RB_MAX_WHEELS][UMB_RWJ_MAX_HARM + 2], end_cos[UMB_RB_MAX_WHEELS][UMB_RWJ_MAX_HARM + 2];
	int phases_drawn;
};

extern const struct umb_comp_type umb_wheel_jitter_type;

/* Mean over a step of the unit vector turning from angle p0 by dp in the
 * plane (e1, e2): (cos, sin) means into c, s. */
void umb_rwj_mean_rotation(double p0, double dp, double *c, double *s);

#ifdef __cplusplus
}
#endif

#endif
