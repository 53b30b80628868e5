/* Internals of the multi-body module shared by its files (multibody.c:
 * the articulated-body passes; multibody_build.c: construction, checks and
 * the energy and momentum queries). */
#ifndef UMBRA_MULTIBODY_INTERNAL_H
#define UMBRA_MULTIBODY_INTERNAL_H

#include "umbra/multibody.h"

struct mb_body {
	int parent;                  /* internal index, 0 = hub */
	size_t def;                  /* index in the definitions */
	const char *name;
	enum umb_mb_joint_type type;
	size_t ndof, npos;           /* rates, positions */
	size_t pos_off, rate_off;    /* in the state vector */
	double S[6][3];              /* motion subspace (body frame), ndof columns */
	double I[6][6];              /* spatial inertia about the body origin (undeformed) */
	double Ie[6][6];             /* work: I with the modal first moment P_t eta */
	double R[6][6];              /* modal: residual I - P'P */
	int e_identity;              /* E is the identity at every coordinate */
	double mass, mc[3];          /* mass and first moment m c (body frame) */
	double E0[3][3], pos_p[3], axis[3];
	double k, c, rest, lo, hi, kl, cl, x0;
	int limited, driven;
	double kp, kd, tmax;
	/* modal */
	size_t nm;
	double om[UMB_MB_MAX_MODES], zeta[UMB_MB_MAX_MODES], P[UMB_MB_MAX_MODES][6];
	/* work of one evaluation */
	double E[3][3], r[3];        /* child-from-parent rotation, child origin in the parent (m) */
	double Ckb[3][3], rkb[3];    /* body-from-hub rotation, body origin in the hub frame */
	double v[6], vJ[6], cb[6], a[6], f[6];
	double IA[6][6], pA[6];
	double U[6][3], Dinv[3][3], u[UMB_MB_MAX_MODES];
	double pb[6], qdd[UMB_MB_MAX_MODES];
	double s_mod[3];             /* modal: first moment of the deformation P_t eta (body frame) */
	int xrx_ok;                  /* modal: XRX holds X' R X (constant: R, E and r are) */
	double XRX[6][6];
	double tau, tau_m;
	int singular;
};

struct umb_mb {
	struct umb_rb_body hub;
	double I0[6][6];             /* hub spatial inertia about the hub origin (no wheel spin) */
	double mass_total, mc0[3];
	size_t n, n_state, nw;
	struct mb_body *b;           /* [n + 1], b[0] unused (the hub) */
	size_t *by_def;              /* definition index -> internal index */
	double t_s;                  /* time of the current umb_mb_deriv (command ramps) */
	int rigid_shape;             /* only fixed and modal joints: the undeformed shape is constant */
	int J_valid;                 /* J_sys, com_sys computed (rigid_shape) */
	double J_sys[3][3], com_sys[3];
	/* hub work */
	double v0[6], a0[6], IA0[6][6], pA0[6];
};

/* Pass 1 of the articulated-body algorithm (multibody.c): joint
 * transforms, body velocities, bias accelerations and hub-relative poses;
 * loads may be NULL (no drive). */
void umb_mb_kinematics(struct umb_mb *mb, const struct umb_mb_loads *loads, const double *y);
/* Pass 1 for the queries (energy, momentum, poses): the joint loads of the
 * last umb_mb_deriv (umb_mb_joint_load) are kept. */
void umb_mb_pose(struct umb_mb *mb, const double *y);
/* Spatial inertia about the frame origin (Featherstone 2008, Eq. 2.63). */
void umb_mb_spatial_inertia(double I[6][6], double m, const double mc[3], const double Ic[3][3]);
/* First moment of the system about the hub origin (kg m, hub axes) after umb_mb_kinematics. */
void umb_mb_first_moment_b(const struct umb_mb *mb, const double *y, double mc_b[3]);
/* Spatial motion from the parent to the child, force from the child to the parent. */
void umb_mb_x_motion(double r6[6], const double E[3][3], const double r[3], const double m[6]);
void umb_mb_xt_force(double r6[6], const double E[3][3], const double r[3], const double f[6]);

/* Hub DCM of the state's (normalised) quaternion. */
void umb_mb_dcm_bi(double C_bi[3][3], const double *y);

#endif
