/* Umbra: thrusters (HPS 2.4.8), a simulator actuator component.
 *
 * count thrusters (at most UMB_THR_MAX) at positions_m (body, m) pushing
 * the spacecraft along directions (unit vectors of the force on the body,
 * opposite the exhaust), each of thrust thrust_N when on.
 *
 * Selection law: the controller's body torque command tau (and, with
 * control_force, the constant force command force_cmd_b_N) is met by the
 * non-negative thrust levels u that minimise |A u - [tau; F]| (non-negative
 * least squares, Lawson & Hanson, Solving Least Squares Problems, 1974,
 * Ch. 23), A the columns (r_k - r_com) x d_k and d_k, about the current
 * centre of mass.  At set-up the set must produce a torque about +-x, +-y
 * and +-z (and a force along them with control_force): otherwise it is
 * refused naming the keys.
 *
 * On/off with pulse-width modulation: the PWM period is the external step;
 * thruster k is on for t_k = u_k / thrust_N of the step (at most all of
 * it), rounded down to pwm_quantum_s (valve timing), and not at all when
 * its impulse thrust_N t_k is below the minimum impulse bit
 * min_impulse_bit_Ns.  A firing thruster gives thrust_N (1 + thrust_noise
 * n), n standard normal, for t_k; the force and torque enter the dynamics
 * as their mean over the step (the step's impulse exact).  Mass flow
 * F t_k / (isp_s g0) is summed as propellant used.
 *
 * Propellant: with propellant_kg > 0 the spacecraft's [spacecraft] mass,
 * inertia and centre of mass are the wet values at the start, the
 * propellant a point mass at tank_position_m (body).  After every step the
 * used propellant m_u is taken out (Thomson 1961, variable-mass rigid body
 * without jet damping):  m = m0 - m_u,  c = c0 + m_u (c0 - r_t) / m,
 *   I_c = I_0 - m_u (|d|^2 E - d d^T) - m (|e|^2 E - e e^T),
 * d = r_t - c0, e = c - c0 (parallel axes, Steiner); the body rate and the
 * wheel momenta stay.  The tank empties: a firing that needs more than is
 * left gets what is left (its on-time shortened), then nothing fires.  The
 * orbit then follows the rocket equation dv = isp g0 ln(m0 / m) with the
 * mass held over each step.  With propellant_kg = 0 (the default) the mass
 * properties stay and the propellant used is only counted.
 *
 * Scenario group [thrusters]; the controller's ideal body torque is replaced
 * by the thrusters' torque; outputs thr_on_time (s per thruster), thr_force_b,
 * thr_torque_b, thr_residual_b (commanded minus selected torque),
 * thr_impulse (N s, of the firings integrated up to the row's time: the
 * last row's firing is never integrated and not counted), thr_propellant
 * (kg used up to it), thr_mass (kg, the spacecraft's mass at the row's time).
 * The selection and thr_torque_b are about the centre of mass of the whole
 * spacecraft (umb_comp_io.com_sys_b: of all bodies of a multi-body one);
 * the torque handed to the dynamics is about the body's com_b, so that it
 * and the force through com_b make the thrusters' exact wrench.
 * Levels above thrust_N scale the whole selection down (umb_thr_limit). */
#ifndef UMBRA_THRUSTERS_H
#define UMBRA_THRUSTERS_H

#include "umbra/component.h"

#ifdef __cplusplus
extern "C" {
#endif

#define UMB_THR_MAX 12
#define UMB_G0_M_S2 9.80665 /* standard gravity (m/s^2), for the specific impulse */

struct umb_thr_config {
	int count;                       /* thrusters, 1..UMB_THR_MAX */
	double positions_m[3 * UMB_THR_MAX];  /* 3 per thruster (body, m); NaN: not given */
	double directions[3 * UMB_THR_MAX];   /* unit force directions, 3 per thruster (body) */
	double thrust_N;                 /* thrust when on (N) */
	double thrust_noise;             /* relative thrust noise per firing (1 sigma) */
	double min_impulse_bit_Ns;       /* smallest impulse a valve gives (N s) */
	double pwm_quantum_s;            /* on-time resolution (s), 0: continuous */
	double isp_s;                    /* specific impulse (s) */
	int control_force;               /* 1: also meet force_cmd_b_N */
	double force_cmd_b_N[3];         /* commanded force (body, N) with control_force */
	double propellant_kg;            /* propellant load at the start (kg), 0: mass properties fixed */
	double tank_position_m[3];       /* centre of the propellant (body, m) */
};

struct umb_thr {
	/* output channels */
	double on_time_s[UMB_THR_MAX];
	double force_b[3], torque_b[3], residual_b[3];
	double impulse_Ns, propellant_kg;
	double mass_kg;
	/* the channels thr_impulse, thr_propellant, thr_mass: the firings integrated up to
	 * the row's time (the step that starts there is in impulse_Ns, propellant_kg) */
	double impulse_row_Ns, propellant_row_kg, mass_row_kg;
	/* model */
	struct umb_thr_config cfg;
	int n;
	double r_b[UMB_THR_MAX][3], d_b[UMB_THR_MAX][3];
	double mass0_kg, inertia0_b[3][3], com0_b[3]; /* wet mass properties at the start (of the
						       * carrying body on a multi-body spacecraft) */
	int multibody;                   /* umb_thr_set_carrier was called */
	size_t carrier;                  /* multi-body: the body carrying the propellant (0: the hub) */
	double mass_rest_kg;             /* multi-body: the mass of every other body (thr_mass) */
};

extern const struct umb_comp_type umb_thrusters_type;

/* Check cfg and set up; the centre of mass com_b (body, m) is used for the
 * controllability check.  Errors name the key.  The propellant model takes
 * its wet mass properties from umb_thr_set_wet (else none: propellant_kg
 * must then be 0). */
enum umb_status umb_thr_init(struct umb_thr *t, const struct umb_thr_config *cfg, const double com_b[3],
			     struct umb_err *err);

/* The wet spacecraft of the propellant model: mass (kg), inertia about the
 * centre of mass (kg m^2, body, wheels included) and centre of mass (body,
 * m).  UMB_ERR_INVALID naming propellant_kg / tank_position_m when the
 * propellant is not less than the mass or the dry inertia (all of it
 * burnt) is not positive definite. */
enum umb_status umb_thr_set_wet(struct umb_thr *t, double mass_kg, const double inertia_b[3][3],
				const double com_b[3], struct umb_err *err);

/* Multi-body spacecraft (umb_comp_setup.multibody): the propellant is a
 * point mass at tank_position_m in body number body (0: the hub; its
 * frame), whose wet mass properties are mass (kg), inertia about its centre
 * of mass (kg m^2, its axes; the hub's with the wheels) and centre of mass
 * (m, its frame); rest_kg is the mass of all the other bodies.  The
 * formulas above then apply to that body alone, and its new mass
 * properties go to umb_comp_mass (body = body) after every step.  Errors as
 * umb_thr_set_wet. */
enum umb_status umb_thr_set_carrier(struct umb_thr *t, size_t body, double mass_kg, const double inertia_b[3][3],
				    const double com_b[3], double rest_kg, struct umb_err *err);

/* Selection: the thrust levels u_N[count] (N, >= 0, not limited) for torque
 * tau_b (N m, body) and force f_b (N, body; NULL: free) about com_b.
 * Returns the residual |A u - b| (N m and N together). */
double umb_thr_select(const struct umb_thr *t, const double tau_b[3], const double f_b[3], const double com_b[3],
		      double *u_N);

/* Levels above thrust_N: all of u_N[count] scaled by thrust_N / max u_k, so the
 * torque and force keep their direction (a thruster clipped alone would turn
 * them); returns the factor (1 when none is above). */
double umb_thr_limit(const struct umb_thr *t, double *u_N);

/* Mass properties with used_kg (kg, 0 <= used_kg < mass0) of the
 * propellant taken out of the wet spacecraft of umb_thr_init: mass (kg),
 * inertia about the new centre of mass (kg m^2, body) and centre of mass
 * (body, m), by the formulas above. */
void umb_thr_mass_properties(const struct umb_thr *t, double used_kg, double *mass_kg, double inertia_b[3][3],
			     double com_b[3]);

/* Fire the levels u_N over one PWM period dt_s about com_b: fills
 * on_time_s, force_b, torque_b (step means) and adds to impulse_Ns and
 * propellant_kg. */
void umb_thr_fire(struct umb_thr *t, struct umb_rng *rng, const double *u_N, double dt_s, const double com_b[3]);

#ifdef __cplusplus
}
#endif

#endif
