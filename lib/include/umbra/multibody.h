/* Umbra: multi-body dynamics of a spacecraft: a rigid hub with reaction
 * wheels and a tree of bodies on joints (revolute, prismatic, spherical,
 * fixed) and flexible appendages in hybrid coordinates (modal joints).
 *
 * Method: Featherstone's articulated-body algorithm for a floating base
 * (R. Featherstone, Rigid Body Dynamics Algorithms, Springer 2008, Table 7.1
 * and sec. 9.3), O(n) in the number of bodies, in minimal coordinates, with
 * spatial vectors in body coordinates (motion [w; v], force [n; f]).  The
 * hub's spatial velocity is the base velocity; the wheels enter the hub's
 * bias force as in umbra/rigidbody.h.  A modal joint (flexible appendage
 * clamped to its parent) carries the hybrid-coordinate equations of
 * Likins (1970): kinetic energy 1/2 v'Mv + v'P'eta' + 1/2 eta''eta' with P the
 * modal participation matrix about the interface point (unit modal masses),
 * modal stiffness diag(Omega^2) and damping diag(2 zeta Omega).
 * docs/physics.md states the equations and their checks.
 *
 * State vector (doubles):
 *   r_i  [3]  position of the hub frame origin (m, GCRF)
 *   v_i  [3]  velocity of the hub frame origin (m/s, GCRF)
 *   q_bi [4]  hub attitude (Hamilton, scalar first)
 *   w_b  [3]  hub rate (rad/s, hub axes)
 *   h_w  [n]  wheel momenta (N m s), as umbra/rigidbody.h
 *   then for each body in definition order its joint positions (revolute:
 *   angle rad; prismatic: m; spherical: quaternion q_cj [4]; modal: eta),
 *   then for each body its joint rates (rad/s; m/s; relative rate in the
 *   body's axes [3]; eta').
 * The first 13 + n_wheels values have the layout of umbra/rigidbody.h (with
 * the hub frame origin in place of the centre of mass).  The derivative is
 * evaluated in the inertial frame moving with the hub origin (Galilean
 * invariance), so the orbital velocity does not cost the internal motion
 * its precision.
 *
 * The step neither allocates nor fails; umb_mb_new allocates everything.
 */
#ifndef UMBRA_MULTIBODY_H
#define UMBRA_MULTIBODY_H

#include <stddef.h>

#include "umbra/rigidbody.h"
#include "umbra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define UMB_MB_MAX_BODIES 64
#define UMB_MB_MAX_MODES 16   /* per modal joint */

enum umb_mb_joint_type {
	UMB_MB_FIXED = 0,   /* welded: no coordinate */
	UMB_MB_REVOLUTE,    /* one angle about axis_c */
	UMB_MB_PRISMATIC,   /* one displacement along axis_c */
	UMB_MB_SPHERICAL,   /* quaternion q_cj (child from joint-zero frame) */
	UMB_MB_MODAL,       /* flexible appendage clamped to the parent: n_modes coordinates */
};

/* One body and the joint that attaches it to its parent.  The body frame
 * has its origin at the joint point (for a prismatic joint: moved along the
 * axis by the displacement); at zero joint coordinate it is turned from the
 * parent frame by q_cp0 (child-from-parent, Hamilton; {1,0,0,0} = aligned). */
struct umb_mb_body_def {
	const char *name;           /* for messages (may be NULL) */
	int parent;                 /* 0 = hub, k = body_defs[k - 1] */
	double mass_kg;             /* >= 0 (0: massless link, e.g. a gimbal) */
	double com_c[3];            /* centre of mass (m, body frame) */
	double inertia_c[3][3];     /* about the centre of mass (kg m^2, body axes), symmetric PSD */
	enum umb_mb_joint_type type;
	double pos_p[3];            /* joint point in the parent frame (m) */
	double q_cp0[4];            /* child-from-parent rotation at zero coordinate */
	double axis_c[3];           /* unit axis (revolute, prismatic; body frame) */
	/* passive joint: tau = -k (x - rest) - c x' (spherical: per axis,
	 * potential 4 k (1 - |q_w|), i.e. k for small angles) */
	double stiffness;           /* N m/rad or N/m */
	double damping;             /* N m s/rad or N s/m */
	double rest;                /* rad or m */
	/* limits (revolute, prismatic; off unless lower < upper): a one-sided
	 * spring-damper stop beyond them */
	double lower, upper;        /* rad or m */
	double limit_stiffness, limit_damping;
	/* drive (revolute, prismatic): tau_m = clamp(kp (x_c - x) + kd (x_c' - x'), +-max) */
	int driven;
	double motor_kp, motor_kd;  /* N m/rad, N m s/rad (or N/m, N s/m) */
	double motor_max;           /* N m or N, > 0 */
	double initial_pos;         /* revolute/prismatic: coordinate of umb_mb_state_init (rad or m) */
	/* modal joint: constrained (cantilever) modes of the appendage */
	size_t n_modes;
	double freq_rad_s[UMB_MB_MAX_MODES];    /* Omega > 0 */
	double zeta[UMB_MB_MAX_MODES];          /* damping ratio >= 0 */
	double partic[UMB_MB_MAX_MODES][6];     /* P row: [rotation 3 (kg^0.5 m), translation 3 (kg^0.5)],
						   body frame about its origin */
};

/* Loads held over one external step. */
struct umb_mb_loads {
	double accel_i[3];        /* uniform acceleration of every body besides gravity (m/s^2, GCRF) */
	double force_i[3];        /* external force on the hub (N, GCRF) ... */
	double force_point_b[3];  /* ... acting through this point (m, hub frame) */
	double torque_b[3];       /* external couple on the hub (N m, hub axes) */
	double wheel_torque_Nm[UMB_RB_MAX_WHEELS];
	double joint_cmd[UMB_MB_MAX_BODIES];      /* driven joints: commanded coordinate (rad or m) */
	double joint_cmd_rate[UMB_MB_MAX_BODIES]; /* ... and rate (rad/s or m/s) */
	/* 0: the commanded coordinate is held over the step; 1: it ramps with
	 * its rate, x_c + x_c' (t - joint_cmd_t0_s) (no half-step lag) */
	int joint_cmd_ramp;
	double joint_cmd_t0_s;
	double joint_torque[UMB_MB_MAX_BODIES];   /* extra torque/force on 1-dof joints (N m or N) */
	/* external loads on the bodies (surface forces from their own tables):
	 * body_wrench[k - 1] = [torque about the body origin (N m); force (N)],
	 * body k's axes, held over the step; read only when body_wrench_on.  A
	 * flexible body takes it on its undeformed (clamped) frame: no modal
	 * forcing. */
	int body_wrench_on;
	double body_wrench[UMB_MB_MAX_BODIES][6];
};

struct umb_mb;

/* Build a multi-body system from the hub (umb_rb_body_init: mass, inertia
 * about the hub's centre of mass, wheels) and n bodies.  Bodies may be
 * given in any order; a parent chain that does not reach the hub (a cycle)
 * is an error.  Returns UMB_ERR_INVALID naming the body and the field
 * (negative mass, inertia not symmetric positive semi-definite, non-unit
 * axis, a zero-inertia free coordinate, a modal joint with a frequency <= 0
 * or a residual mass M - P'P that is not positive semi-definite, a child of a
 * modal joint), UMB_ERR_NOMEM; *out untouched then. */
enum umb_status umb_mb_new(const struct umb_rb_body *hub, const struct umb_mb_body_def *defs,
			   size_t n, struct umb_mb **out, struct umb_err *err);
void umb_mb_free(struct umb_mb *mb);

/* State size; offsets of body k's (1..n) positions and rates and their counts. */
size_t umb_mb_state_size(const struct umb_mb *mb);
size_t umb_mb_body_count(const struct umb_mb *mb);
void umb_mb_coord(const struct umb_mb *mb, size_t k, size_t *pos_offset, size_t *n_pos,
		  size_t *rate_offset, size_t *n_rate);

/* Initial state: hub from the rigid-body state y_rb (13 + n_wheels values,
 * umbra/rigidbody.h), every revolute/prismatic joint at its initial_pos,
 * the others at zero (spherical: identity), at rest relative to the
 * parent; y has umb_mb_state_size() values. */
void umb_mb_state_init(const struct umb_mb *mb, const double *y_rb, double *y);

/* Derivative of the state.  gravity (may be NULL) is evaluated at the
 * system's centre of mass and applied to every body (uniform field).
 * Returns non-zero if gravity fails.  Not thread-safe on one object (it
 * uses the object's work arrays). */
int umb_mb_deriv(struct umb_mb *mb, const struct umb_mb_loads *loads,
		 umb_rb_gravity_fn gravity, void *gravity_ctx,
		 double t_s, const double *y, double *dydt);

/* Specific force at the point p_b fixed on the hub (m, hub frame), after
 * umb_mb_deriv at the state y: that point's acceleration without the
 * uniform field (gravity and the loads' accel_i, which act on a proof mass
 * alike and are not sensed), a_0 + w' x p + w x (w x p) with a_0 the hub
 * origin's, so every external force (the hub's and the bodies' own loads)
 * and every joint reaction (springs, drives, flexible modes, slosh) shows
 * in it.  f_b: m/s^2, hub axes.  Uses the work arrays of that call. */
void umb_mb_hub_specific_force_b(const struct umb_mb *mb, const double *y, const double p_b[3], double f_b[3]);

/* Total energy in the centre-of-mass frame: kinetic (every body, wheels as
 * umb_rb_energy, modal) plus joint springs, stops and modal strain (J);
 * the orbital kinetic energy of the centre of mass is left out. */
double umb_mb_energy(struct umb_mb *mb, const double *y);

/* Total angular momentum about the system's centre of mass (N m s, GCRF)
 * and total linear momentum (kg m/s, GCRF); either may be NULL. */
void umb_mb_momentum(struct umb_mb *mb, const double *y, double h_i[3], double p_i[3]);

/* System mass (kg) and centre of mass (m, GCRF) of the state. */
double umb_mb_mass(const struct umb_mb *mb);
void umb_mb_com_i(struct umb_mb *mb, const double *y, double com_i[3]);

/* Inertia of the whole system about its centre of mass (kg m^2, hub axes;
 * the wheels' as in the hub's inertia_total_b, flexible bodies in their
 * undeformed shape) and that centre of mass (m, hub frame, undeformed; may
 * be NULL): what the gravity-gradient torque and a controller see.  With
 * fixed and modal joints only it is computed once and kept. */
void umb_mb_inertia_b(struct umb_mb *mb, const double *y, double J_b[3][3], double com_b[3]);

/* Replace the mass properties of body k (0: the hub, 1..n: body_defs[k - 1])
 * with mass (kg, > 0), centre of mass (m, the body's frame; the hub's:
 * hub frame) and inertia about that centre of mass (kg m^2, its axes; the
 * hub's: with the wheels, as umb_rb_body_init's inertia_total_b), e.g. the
 * propellant burnt out of the body that carries it.  The state stays (the
 * remaining mass keeps its velocity; no jet damping); the next umb_mb_deriv
 * and every query use the new values.  No allocation.  Returns
 * UMB_ERR_INVALID for an unknown body, a mass <= 0 or an inertia that is
 * not symmetric positive definite, UMB_ERR_UNSUPPORTED for a flexible
 * (modal) body; the system is untouched then. */
enum umb_status umb_mb_set_mass(struct umb_mb *mb, size_t k, double mass_kg, const double com_m[3],
				const double inertia_kgm2[3][3], struct umb_err *err);

/* Body k (1..n): attitude q_ki (body from GCRF) and rate w_k (rad/s, its axes). */
void umb_mb_body_attitude(struct umb_mb *mb, const double *y, size_t k, double q_ki[4], double w_k[3]);

/* Poses of all bodies relative to the hub for the state y: C_kb[k - 1]
 * (body k from hub axes) and r_kb_m[k - 1] (body k's origin in the hub
 * frame, m), k = 1..n.  No allocation. */
void umb_mb_poses_b(struct umb_mb *mb, const double *y, double C_kb[][3][3], double r_kb_m[][3]);

/* Pose of body k (1..n) with every joint coordinate at zero (spherical:
 * identity; modal: undeformed): the frame in which a mesh of the whole
 * spacecraft is drawn.  Allocates a state (setup only); UMB_ERR_NOMEM. */
enum umb_status umb_mb_zero_pose_b(struct umb_mb *mb, size_t k, double C_kb[3][3], double r_kb_m[3]);

/* Joint load of the last umb_mb_deriv call for body k (1..n): passive +
 * motor + extra torque on a 1-dof joint (N m or N), and the motor part. */
void umb_mb_joint_load(const struct umb_mb *mb, size_t k, double *total, double *motor);

/* Interface forces of the last umb_mb_deriv call: the spatial force that
 * body k's parent exerts on it through the joint, [torque about the joint
 * point (N m); force (N)] in body k's axes, k = 1..n (f[k - 1]). */
void umb_mb_interface_forces(const struct umb_mb *mb, double f[][6]);

/* Fill the body's mass properties and modal data (type UMB_MB_MODAL) as a
 * uniform Euler-Bernoulli beam clamped at the body origin: length (m) along
 * the unit axis_c, total mass (kg), bending stiffness EI (N m^2) for
 * deflection along the unit bend_c (orthogonal to axis_c), n_modes (1..10)
 * bending modes with damping ratio zeta.  tip_shape (may be NULL) receives
 * per mode the tip's rotation [3] (rad) and deflection [3] (m) per unit
 * modal coordinate, body axes.  The joint fields of *d are kept.  Returns
 * UMB_ERR_INVALID for a non-positive length, mass or EI, a bad axis pair or
 * mode count; *d untouched then. */
enum umb_status umb_mb_cantilever(struct umb_mb_body_def *d, double length_m, double mass_kg,
				  double ei_Nm2, size_t n_modes, double zeta,
				  const double axis_c[3], const double bend_c[3],
				  double tip_shape[][6], struct umb_err *err);

/* Slosh pendulum as two bodies (out[0] a massless gimbal on a revolute
 * joint about a lateral axis, out[1] the point mass on a revolute joint
 * about the other lateral axis): hinge point (m, parent frame) on body
 * number parent (0 = hub), the rest direction dir_p (unit, parent frame,
 * e.g. along the thrust acceleration felt by the liquid, i.e. away from the
 * thruster side), slosh mass (kg), pendulum length (m) and the damping of
 * each gimbal axis (N m s/rad).  first_index is the body number out[0] will
 * have (out[1] is its child).  Small-angle frequency under an acceleration
 * a along dir: sqrt(a / L).  Returns UMB_ERR_INVALID for a mass or length
 * <= 0, a negative damping or a non-unit direction. */
enum umb_status umb_mb_slosh_pendulum(struct umb_mb_body_def out[2], int parent, int first_index,
				      const double hinge_p[3], const double dir_p[3], double mass_kg,
				      double length_m, double damping_Nms, struct umb_err *err);

/* Slosh spring-mass as two bodies on prismatic joints along the two axes
 * lateral to dir_p (out[0] a massless slide, out[1] the mass), rest point
 * (m, parent frame), slosh mass (kg), lateral stiffness (N/m) and damping
 * (N s/m) per axis.  Frequency sqrt(k / m).  Errors as the pendulum. */
enum umb_status umb_mb_slosh_spring(struct umb_mb_body_def out[2], int parent, int first_index,
				    const double rest_p[3], const double dir_p[3], double mass_kg,
				    double stiffness_N_m, double damping_Ns_m, struct umb_err *err);

/* Read an appendage's rigid mass properties and constrained modes from a
 * modal data file (docs/modal-data.md) into *d (type UMB_MB_MODAL; the
 * joint fields are kept).  Returns UMB_ERR_IO, or UMB_ERR_PARSE naming
 * file:line (unknown record, wrong count of numbers, frequency <= 0,
 * negative damping, more than UMB_MB_MAX_MODES modes); *d untouched then.
 * Named points of the file are checked and left out. */
enum umb_status umb_mb_modal_read(const char *path, struct umb_mb_body_def *d, struct umb_err *err);

/* Named points of a flexible appendage (modal file records point / shape):
 * position (m, body frame) and, per mode, the rotation (rad) and
 * deflection (m) of the point per unit modal coordinate, body axes.  The
 * point's deformation is then shape' eta (linear model). */
#define UMB_MB_MAX_POINTS 8
#define UMB_MB_POINT_NAME_LEN 32
struct umb_mb_points {
	size_t n;
	char name[UMB_MB_MAX_POINTS][UMB_MB_POINT_NAME_LEN];
	double pos_m[UMB_MB_MAX_POINTS][3];
	double shape[UMB_MB_MAX_POINTS][UMB_MB_MAX_MODES][6]; /* [rx ry rz (rad), dx dy dz (m)] */
};

/* umb_mb_modal_read with the named points into *pts (may be NULL).  Extra
 * errors (UMB_ERR_PARSE, file:line): a point name that is not letters,
 * digits, '_' or '-', a point given twice, more than UMB_MB_MAX_POINTS, a
 * shape of an undeclared point or of a mode the file does not have, a
 * point without a shape for every mode. */
enum umb_status umb_mb_modal_read_points(const char *path, struct umb_mb_body_def *d, struct umb_mb_points *pts,
					 struct umb_err *err);

/* Renormalise the hub and spherical-joint quaternions (after each step). */
void umb_mb_normalize(const struct umb_mb *mb, double *y);

#ifdef __cplusplus
}
#endif

#endif
