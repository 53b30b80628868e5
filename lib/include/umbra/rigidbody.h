/* Umbra: rigid-body dynamics of a spacecraft with reaction wheels.
 *
 * State of one spacecraft (struct umb_rb_state, or the flat vector used by
 * the integrators, layout UMB_RB_*):
 *   r_i  [3]  position (m, GCRF)           v_i [3]  velocity (m/s, GCRF)
 *   q_bi [4]  attitude (Hamilton, scalar first, docs/conventions.md)
 *   w_b  [3]  body rate relative to inertial (rad/s, body axes)
 *   h_w  [n]  absolute angular momentum of each wheel about its spin axis (N m s)
 *
 * Rotational dynamics (HPS sec. 2.1; Markley & Crassidis 2014, Eq. 3.147):
 *   I w' = T - w x (I w + h_w) - h_w',  h_w = sum_k a_k h_k,  h_k' = tau_k
 * with I the spacecraft inertia about its centre of mass without the wheels'
 * spin-axis inertia (umb_rb_body_init subtracts J_k a_k a_k^T from the total
 * inertia the user gives), T the external torque (N m, body) and tau_k the
 * motor torque on wheel k (the body feels -tau_k a_k).  Wheel speed relative
 * to the body: Omega_k = h_k / J_k - a_k . w.
 */
#ifndef UMBRA_RIGIDBODY_H
#define UMBRA_RIGIDBODY_H

#include <stddef.h>

#include "umbra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define UMB_RB_MAX_WHEELS 8

/* Offsets in the flat state vector of one spacecraft. */
enum {
	UMB_RB_R = 0,
	UMB_RB_V = 3,
	UMB_RB_Q = 6,
	UMB_RB_W = 10,
	UMB_RB_HW = 13, /* first wheel momentum; state size 13 + n_wheels */
};

struct umb_wheel {
	double axis_b[3];      /* unit spin axis (body) */
	double inertia_kgm2;   /* spin-axis inertia J (kg m^2) */
	double max_torque_Nm;  /* motor torque limit (0: none) */
	double max_momentum_Nms; /* saturation |h| (0: none) */
};

struct umb_rb_body {
	double mass_kg;
	double inertia_total_b[3][3]; /* as given: whole spacecraft about the CoM (kg m^2, body) */
	double inertia_b[3][3];       /* without the wheels' spin-axis inertia */
	double inv_inertia_b[3][3];
	double com_b[3];              /* centre of mass in body/mesh coordinates (m) */
	size_t n_wheels;
	struct umb_wheel wheels[UMB_RB_MAX_WHEELS];
};

/* Loads held constant over one external step. */
struct umb_rb_loads {
	double force_i[3];      /* non-gravitational force (N, GCRF) */
	double accel_i[3];      /* extra acceleration (m/s^2, GCRF), e.g. third bodies */
	double torque_b[3];     /* external torque about the CoM (N m, body) */
	double wheel_torque_Nm[UMB_RB_MAX_WHEELS]; /* motor torque on each wheel */
};

/* Set mass, total inertia (symmetric positive definite), CoM and wheels.
 * Returns UMB_ERR_INVALID for mass <= 0, an inertia that is not symmetric
 * positive definite (also after removing the wheels' spin inertia), a
 * non-unit wheel axis or J <= 0; *body untouched then. */
enum umb_status umb_rb_body_init(struct umb_rb_body *body, double mass_kg,
				 const double inertia_total_b[3][3], const double com_b[3],
				 const struct umb_wheel *wheels, size_t n_wheels, struct umb_err *err);

/* State size of the body: 13 + n_wheels. */
size_t umb_rb_state_size(const struct umb_rb_body *body);

/* Gravity callback: acceleration (m/s^2, GCRF) at r_i (m, GCRF) and time t_s. */
typedef int (*umb_rb_gravity_fn)(double t_s, const double r_i[3], double a_i[3], void *ctx);

/* Derivative of the flat state y of one spacecraft.  gravity may be NULL
 * (no gravity).  Returns non-zero if gravity fails. */
int umb_rb_deriv(const struct umb_rb_body *body, const struct umb_rb_loads *loads,
		 umb_rb_gravity_fn gravity, void *gravity_ctx,
		 double t_s, const double *y, double *dydt);

/* Total angular momentum about the CoM in body axes: I w + sum a_k h_k (N m s). */
void umb_rb_momentum_b(const struct umb_rb_body *body, const double *y, double h_b[3]);

/* Rotational kinetic energy 1/2 w.I w + sum h_k^2 / (2 J_k) (J) (wheels absolute). */
double umb_rb_energy(const struct umb_rb_body *body, const double *y);

/* Wheel speed relative to the body (rad/s) of wheel k. */
double umb_rb_wheel_speed(const struct umb_rb_body *body, const double *y, size_t k);

/* Renormalise the quaternion of the state (after each integrator step). */
void umb_rb_normalize(double *y);

#ifdef __cplusplus
}
#endif

#endif
