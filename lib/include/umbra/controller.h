/* Umbra: controller interface for software-in-the-loop (SiL).
 *
 * A controller is a C callback that reads a struct umb_ctrl_input (sensor
 * measurements) and writes a struct umb_ctrl_output (actuator commands) once
 * per external step.  The structs are versioned: `abi_version` and `size`
 * are set by the simulator; a controller built against an older header
 * reads only the fields it knows.  Fields are only ever appended.
 *
 * A controller in a shared object (umbra sim --controller PATH.so) exports:
 *
 *   uint32_t umbra_controller_abi = UMB_CTRL_ABI_VERSION;
 *   int  umbra_controller_init(const char *config, void **state);  // 0 = ok
 *   int  umbra_controller_step(void *state, const struct umb_ctrl_input *in,
 *                              struct umb_ctrl_output *out);          // 0 = ok
 *   void umbra_controller_finish(void *state);
 *
 * `config` is the text of the scenario's [controller] `config` key (may be
 * empty).  A non-zero return from step stops the simulation with an error.
 */
#ifndef UMBRA_CONTROLLER_H
#define UMBRA_CONTROLLER_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define UMB_CTRL_ABI_VERSION 1u
#define UMB_CTRL_MAX_WHEELS 8

struct umb_ctrl_input {
	uint32_t abi_version;     /* UMB_CTRL_ABI_VERSION of the simulator */
	uint32_t size;            /* sizeof(struct umb_ctrl_input) of the simulator */
	double t_s;               /* simulation time since the epoch (s) */
	double dt_s;              /* external step (s) */
	double q_bi_meas[4];      /* measured attitude (star tracker), Hamilton scalar first */
	int32_t q_valid;          /* 1 if the attitude measurement is valid */
	int32_t sun_valid;        /* 1 if the Sun is visible (not in eclipse) */
	double w_b_meas_rad_s[3]; /* measured body rate (gyro), body axes */
	double sun_b[3];          /* measured unit Sun vector (body), zero if not valid */
	double b_b_T[3];          /* measured magnetic field (body, tesla) */
	double r_i_m[3];          /* position (GCRF, m), e.g. from GNSS */
	double v_i_m_s[3];        /* velocity (GCRF, m/s) */
	uint32_t n_wheels;
	uint32_t pad0;
	double wheel_speed_rad_s[UMB_CTRL_MAX_WHEELS];   /* relative to the body */
	double wheel_momentum_Nms[UMB_CTRL_MAX_WHEELS];  /* absolute, about the spin axis */
	double wheel_axis_b[UMB_CTRL_MAX_WHEELS][3];
	double q_target_bi[4];    /* target attitude from the scenario */
	double inertia_b[3][3];   /* nominal inertia (kg m^2) */
	/* appended for guidance ([slew], umbra/guidance.h): rate and acceleration
	 * of the target frame (reference axes; zero for a fixed target) */
	double w_target_rad_s[3];
	double dw_target_rad_s2[3];
	/* appended: spin-axis inertia of each wheel (kg m^2; 0 where not known).  The
	 * total angular momentum is inertia_b w + sum J_k w_rel,k a_k (inertia_b holds
	 * the wheels' J a a' already) */
	double wheel_inertia_kgm2[UMB_CTRL_MAX_WHEELS];
};

struct umb_ctrl_output {
	double wheel_torque_Nm[UMB_CTRL_MAX_WHEELS]; /* motor torque commands (on the wheels) */
	double mtq_dipole_Am2[3];  /* magnetorquer dipole command (body) */
	double torque_b_Nm[3];     /* ideal body torque (thrusters / test actuator) */
};

typedef int (*umb_ctrl_step_fn)(void *state, const struct umb_ctrl_input *in,
				struct umb_ctrl_output *out);

/* Built-in laws (for examples and tests). */
enum umb_ctrl_law {
	UMB_CTRL_NONE = 0,   /* all commands zero */
	UMB_CTRL_RATE_DAMP,  /* T = -kd w, through the wheels */
	UMB_CTRL_QUAT_PD,    /* T = kp sgn(dq0) dq_v - kd w + w x H, dq = q_bi (x) conj(q_target), H the
			      * total angular momentum I w + sum J_k w_rel,k a_k (I includes the wheels' spin
			      * inertia, so the wheels add their momentum relative to the body; with
			      * wheel_inertia_kgm2 unknown (0) their absolute momentum h_w);
			      * with a moving target (w_target, dw_target in target axes, C = dcm(dq) from
			      * target to body, w_r = C w_target) it tracks: w_e = w - w_r replaces w in the
			      * damping term and the feed-forward I (C dw_target - w_e x w_r) is added
			      * (Wie, Space Vehicle Dynamics and Control, 2nd ed., sec. 7.3);
			      * with unload_k_1_s > 0 also the magnetorquer dipole m = k (h_w x B) / |B|^2,
			      * whose torque m x B = -k h_w,perp dumps the wheel momentum across the field
			      * (the cross-product law, Camillo & Markley 1980) */
	UMB_CTRL_BDOT,       /* magnetorquer dipole m = -k dB/dt (Stickler & Alfriend 1976), dB/dt by
			      * the difference of two measured fields one step apart */
	UMB_CTRL_MAG_GG,     /* magnetic pointing with gravity-gradient stabilisation: B-dot until the
			      * rate relative to the orbit frame (LVLH) |w_r| = |w - w_o| falls below
			      * gg_switch_rate_rad_s (|a x w_r|: a spin about the boom does not count;
			      * back to B-dot above twice that), then magnetic pointing on the demand
			      * T = I (kp (a x d) - kd w_r): a the boom axis (body), d the local zenith
			      * or nadir (body, from r_i and the measured attitude), w_o = (r x v) / |r|^2
			      * the orbit frame's rate.  The dipole m (normal to B) is the least-squares
			      * fit of the angular acceleration I^-1 (m x B) to I^-1 T: for an isotropic
			      * inertia the cross-product law m = (B x T) / |B|^2 (Wisniewski 1996;
			      * Camillo & Markley 1980).  It is scaled as a whole so no axis exceeds
			      * gg_max_dipole_Am2 */
};

/* gg_direction of UMB_CTRL_MAG_GG: where the boom axis is pointed */
enum umb_ctrl_gg_dir {
	UMB_CTRL_GG_NEAREST = 0, /* zenith or nadir, whichever is nearer at the switch */
	UMB_CTRL_GG_ZENITH,
	UMB_CTRL_GG_NADIR,
};

struct umb_ctrl_builtin {
	enum umb_ctrl_law law;
	double kp_Nm;         /* proportional gain (N m per unit quaternion error) */
	double kd_Nms;        /* derivative gain (N m s / rad) */
	double max_torque_Nm; /* 0: no limit (wheel limits still apply in the actuators) */
	double kbdot_Am2_s_T; /* B-dot gain k (A m^2 per T/s) */
	/* B-dot state (zero-initialised): the field of the previous step */
	double b_prev_T[3];
	int have_prev;
	double unload_k_1_s;  /* quaternion-pd: magnetic momentum unloading gain k (1/s), 0: off */
	/* null-space momentum management of more than three wheels (1/s, 0: off) */
	double wheel_null_gain_1_s;
	/* magnetic-gg (UMB_CTRL_MAG_GG) parameters */
	double gg_axis_b[3];          /* boom axis (body; normalised; zero: +z) */
	enum umb_ctrl_gg_dir gg_dir;
	double gg_kp_1_s2;            /* pointing gain per unit inertia (rad/s^2 per unit sin) */
	double gg_kd_1_s;             /* libration damping gain per unit inertia (1/s) */
	double gg_switch_rate_rad_s;  /* B-dot -> pointing below this |w - w_o| */
	double gg_max_dipole_Am2;     /* largest dipole per axis (0: no limit) */
	/* magnetic-gg state (zero-initialised): 1 while pointing, the sign of d (+1 zenith) */
	int gg_pointing;
	double gg_sign;
};

/* umb_ctrl_step_fn for a struct umb_ctrl_builtin passed as state.  Body
 * torque demands are distributed to the wheels by the pseudo-inverse of the
 * axis matrix (torque on the body = -sum tau_k a_k); with no wheels they go
 * to torque_b_Nm. */
int umb_ctrl_builtin_step(void *state, const struct umb_ctrl_input *in,
			  struct umb_ctrl_output *out);

/* Distribute a body torque demand to n wheels (least-norm): returns 0, or -1
 * if the axes do not span the demand's space (the residual is then dropped). */
int umb_ctrl_wheel_distribute(const double axes_b[][3], uint32_t n, const double torque_b[3],
			      double wheel_torque_Nm[]);

/* Rank of the wheel arrangement: the dimension (0..3) of the span of the n
 * spin axes (body) and, when below 3, a unit body direction weak_b about
 * which the wheels give no torque (may be NULL). */
int umb_ctrl_wheel_rank(const double axes_b[][3], uint32_t n, double weak_b[3]);

/* Null-space momentum management: add -k (I - A^T (A A^T)^-1 A) h to the
 * wheel torques (N m, on the wheels), A = [a_1 .. a_n] the spin axes (body),
 * h the wheel momenta (N m s), k = gain_1_s (1/s).  The body torque -A tau is
 * unchanged and the wheels' null-space momentum decays as e^(-k t).  Needs
 * rank 3; returns 0, or -1 (nothing added) when the axes span less. */
int umb_ctrl_wheel_null(const double axes_b[][3], uint32_t n, const double h_Nms[], double gain_1_s,
			double wheel_torque_Nm[]);

#ifdef __cplusplus
}
#endif

#endif
