/* Multi-body dynamics: floating-base articulated-body algorithm
 * (Featherstone 2008, Table 7.1 with the floating base of sec. 9.3) over a
 * tree of bodies on revolute, prismatic, spherical, fixed and modal joints.
 * See umbra/multibody.h for the state and docs/physics.md for the
 * equations.  Spatial vectors in body coordinates: motion [w; v] with v the
 * velocity of the body point at the frame origin, force [n; f] with n the
 * moment about the origin.  In body coordinates the spatial acceleration is
 * the component-wise derivative of the spatial velocity (Featherstone 2008,
 * sec. 2.12, the frame moving with the body), so the hub's a_0 is w_b' and
 * the derivative of the origin velocity in hub axes. */
#include "umbra/multibody.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "umbra/vecmath.h"
#include "multibody_internal.h"

/* ---- small spatial algebra ---- */

static void skew(double m[3][3], const double a[3])
{
	m[0][0] = 0; m[0][1] = -a[2]; m[0][2] = a[1];
	m[1][0] = a[2]; m[1][1] = 0; m[1][2] = -a[0];
	m[2][0] = -a[1]; m[2][1] = a[0]; m[2][2] = 0;
}

/* Spatial inertia about the frame origin of mass m, first moment mc = m c and
 * rotational inertia Ic about the centre of mass (Featherstone Eq. 2.63). */
void umb_mb_spatial_inertia(double I[6][6], double m, const double mc[3], const double Ic[3][3])
{
	double cx[3][3], c[3] = { 0, 0, 0 };
	if (m > 0)
		umb_v3_scale(c, mc, 1.0 / m);
	skew(cx, c);
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) {
			double ccT = 0;
			for (int k = 0; k < 3; k++)
				ccT += cx[i][k] * cx[k][j];
			I[i][j] = Ic[i][j] - m * ccT;
			I[i][j + 3] = m * cx[i][j];
			I[i + 3][j] = -m * cx[i][j];
			I[i + 3][j + 3] = i == j ? m : 0;
		}
}

static void m6v(double r[6], const double M[6][6], const double v[6])
{
	for (int i = 0; i < 6; i++) {
		double s = 0;
		for (int j = 0; j < 6; j++)
			s += M[i][j] * v[j];
		r[i] = s;
	}
}

/* r = v x m (motion cross product) */
static void crossm(double r[6], const double v[6], const double m[6])
{
	double a[3], b[3];
	umb_v3_cross(r, v, m);
	umb_v3_cross(a, v, m + 3);
	umb_v3_cross(b, v + 3, m);
	umb_v3_add(r + 3, a, b);
}

/* r = v x* f (force cross product) */
static void crossf(double r[6], const double v[6], const double f[6])
{
	double a[3], b[3];
	umb_v3_cross(a, v, f);
	umb_v3_cross(b, v + 3, f + 3);
	umb_v3_add(r, a, b);
	umb_v3_cross(r + 3, v, f + 3);
}

/* Motion vector from the parent to the child: w_c = E w_p, v_c = E (v_p + w_p x r). */
void umb_mb_x_motion(double r6[6], const double E[3][3], const double r[3], const double m[6])
{
	double t[3], v[3];
	umb_v3_cross(t, m, r);
	umb_v3_add(v, m + 3, t);
	umb_m3_mul_v3(r6, E, m);
	umb_m3_mul_v3(r6 + 3, E, v);
}

/* Force vector from the child to the parent (X^T): f_p = E' f_c, n_p = E' n_c + r x f_p. */
void umb_mb_xt_force(double r6[6], const double E[3][3], const double r[3], const double f[6])
{
	double n[3], t[3];
	umb_m3t_mul_v3(n, E, f);
	umb_m3t_mul_v3(r6 + 3, E, f + 3);
	umb_v3_cross(t, r, r6 + 3);
	umb_v3_add(r6, n, t);
}

/* P += X' A X with X = [E 0; -E r~ E] (articulated inertia to the parent),
 * by blocks: rotate A = [Aa Ab; Ab' Am] by E, then shift by r:
 * [Aa + r~Ab' - (Ab + r~Am) r~, Ab + r~Am; Ab' - Am r~, Am]. */
static void xt_inertia_x_add(double P[6][6], const double E[3][3], const double r[3], const double A[6][6],
			     int e_identity)
{
	double Aa[3][3], Ab[3][3], Am[3][3], t[3][3], B[3][3], rx[3][3];
	/* rotation: E' M E for the three blocks (skipped for a body aligned
	 * with its parent on a fixed, modal or prismatic joint) */
	for (int blk = 0; blk < 3; blk++) {
		int ro = blk == 2 ? 3 : 0, co = blk == 0 ? 0 : 3;
		double (*out)[3] = blk == 0 ? Aa : blk == 1 ? Ab : Am;
		if (!e_identity)
			break;
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++)
				out[i][j] = A[ro + i][co + j];
	}
	for (int blk = 0; blk < 3 && !e_identity; blk++) {
		int ro = blk == 2 ? 3 : 0, co = blk == 0 ? 0 : 3;
		double (*out)[3] = blk == 0 ? Aa : blk == 1 ? Ab : Am;
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++)
				t[i][j] = A[ro + i][co] * E[0][j] + A[ro + i][co + 1] * E[1][j] + A[ro + i][co + 2] * E[2][j];
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++)
				out[i][j] = E[0][i] * t[0][j] + E[1][i] * t[1][j] + E[2][i] * t[2][j];
	}
	skew(rx, r);
	/* B = Ab + r~ Am */
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			B[i][j] = Ab[i][j] + rx[i][0] * Am[0][j] + rx[i][1] * Am[1][j] + rx[i][2] * Am[2][j];
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) {
			/* Aa + r~ Ab' - B r~ */
			double s = Aa[i][j];
			for (int k = 0; k < 3; k++)
				s += rx[i][k] * Ab[j][k] - B[i][k] * rx[k][j];
			P[i][j] += s;
			P[i][j + 3] += B[i][j];
			/* Ab' - Am r~ */
			s = Ab[j][i];
			for (int k = 0; k < 3; k++)
				s -= Am[i][k] * rx[k][j];
			P[i + 3][j] += s;
			P[i + 3][j + 3] += Am[i][j];
		}
}

/* Cholesky factor of the n x n matrix a (row stride 6) into l, with the
 * reciprocal of each diagonal element stored on the diagonal (one division
 * per row instead of one per element: the divisions were most of the
 * hub's 6 x 6 solve); 0 if not positive definite. */
static int chol(size_t n, const double *a, size_t lda, double l[6][6])
{
	for (size_t i = 0; i < n; i++)
		for (size_t j = 0; j <= i; j++) {
			double s = a[i * lda + j];
			for (size_t k = 0; k < j; k++)
				s -= l[i][k] * l[j][k];
			if (i == j) {
				if (!(s > 0))
					return 0;
				l[i][i] = 1.0 / sqrt(s);
			} else {
				l[i][j] = s * l[j][j];
			}
		}
	return 1;
}

static void chol_solve(size_t n, const double l[6][6], const double *b, double *x)
{
	double y[6];
	for (size_t i = 0; i < n; i++) {
		double s = b[i];
		for (size_t k = 0; k < i; k++)
			s -= l[i][k] * y[k];
		y[i] = s * l[i][i];
	}
	for (size_t i = n; i-- > 0;) {
		double s = y[i];
		for (size_t k = i + 1; k < n; k++)
			s -= l[k][i] * x[k];
		x[i] = s * l[i][i];
	}
}

/* ---- joints ---- */

/* Rotation of a frame turned by +angle about the unit axis: child-from-joint DCM. */
static void axis_dcm(double C[3][3], const double a[3], double angle)
{
	double s = sin(angle), c1 = 1 - cos(angle), ax[3][3];
	skew(ax, a);
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) {
			double a2 = 0;
			for (int k = 0; k < 3; k++)
				a2 += ax[i][k] * ax[k][j];
			C[i][j] = (i == j ? 1.0 : 0.0) - s * ax[i][j] + c1 * a2;
		}
}

/* Joint transform, joint velocity and passive/motor load of body b. */
static void joint_eval(struct mb_body *b, const struct umb_mb_loads *loads, const double *y, int keep_load,
		       double dt_cmd)
{
	const double *qp = y + b->pos_off, *qv = y + b->rate_off;
	double J[3][3];

	memset(b->vJ, 0, sizeof b->vJ);
	umb_v3_copy(b->r, b->pos_p);
	switch (b->type) {
	case UMB_MB_REVOLUTE:
		axis_dcm(J, b->axis, qp[0]);
		umb_m3_mul(b->E, J, b->E0);
		umb_v3_scale(b->vJ, b->axis, qv[0]);
		break;
	case UMB_MB_PRISMATIC: {
		double a_p[3];  /* b->E = E0, set once by umb_mb_new */
		umb_m3t_mul_v3(a_p, b->E0, b->axis);
		umb_v3_axpy(b->r, b->pos_p, qp[0], a_p);
		umb_v3_scale(b->vJ + 3, b->axis, qv[0]);
		break;
	}
	case UMB_MB_SPHERICAL: {
		double q[4] = { qp[0], qp[1], qp[2], qp[3] };
		umb_q_normalize(q);
		umb_q_to_dcm(J, q);
		umb_m3_mul(b->E, J, b->E0);
		umb_v3_copy(b->vJ, qv);
		break;
	}
	case UMB_MB_FIXED:
	case UMB_MB_MODAL:
		break;          /* b->E = E0, set once by umb_mb_new */
	}
	if (keep_load)
		return;         /* a query: the loads of the last derivative stay */
	b->tau = b->tau_m = 0;
	if (b->type == UMB_MB_REVOLUTE || b->type == UMB_MB_PRISMATIC) {
		double x = qp[0], xd = qv[0], t = -b->k * (x - b->rest) - b->c * xd;
		if (b->limited && x < b->lo)
			t += -b->kl * (x - b->lo) - b->cl * xd;
		else if (b->limited && x > b->hi)
			t += -b->kl * (x - b->hi) - b->cl * xd;
		if (b->driven && loads) {
			double xc = loads->joint_cmd[b->def] + loads->joint_cmd_rate[b->def] * dt_cmd;
			double m = b->kp * (xc - x) + b->kd * (loads->joint_cmd_rate[b->def] - xd);
			b->tau_m = fmin(fmax(m, -b->tmax), b->tmax);
		}
		b->tau = t + b->tau_m + (loads ? loads->joint_torque[b->def] : 0);
	}
}

/* Spherical spring: potential 4 k (1 - |q_w|), torque 2 k sgn(q_w) q_v (exact
 * gradient along w_rel, since q_w' = 1/2 w_rel . q_v). */
static void spherical_load(const struct mb_body *b, const double *y, double t[3])
{
	const double *q = y + b->pos_off, *w = y + b->rate_off;
	double s = q[0] < 0 ? -2.0 * b->k : 2.0 * b->k;
	for (int i = 0; i < 3; i++)
		t[i] = s * q[i + 1] - b->c * w[i];
}

/* Spatial inertia of a flexible body with the first moment of its
 * deformation: the off-diagonal blocks carry m c + P_t eta (P_t the
 * translational participation), which keeps the linear hybrid model
 * Galilean invariant (the linear momentum is the rate of the first
 * moment); the rotational block stays that of the undeformed body. */
static void modal_inertia(struct mb_body *b, const double *y)
{
	double s[3] = { 0, 0, 0 };
	memcpy(b->Ie, b->I, sizeof b->Ie);
	if (!b->nm)
		return;
	for (size_t j = 0; j < b->nm; j++)
		umb_v3_axpy(s, s, y[b->pos_off + j], b->P[j] + 3);
	umb_v3_copy(b->s_mod, s);
	/* + [0 s~; -s~ 0] */
	b->Ie[0][4] += -s[2]; b->Ie[0][5] += s[1];
	b->Ie[1][3] += s[2];  b->Ie[1][5] += -s[0];
	b->Ie[2][3] += -s[1]; b->Ie[2][4] += s[0];
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			b->Ie[i + 3][j] = b->Ie[j][i + 3];
}

/* ---- passes ---- */

void umb_mb_dcm_bi(double C_bi[3][3], const double *y)
{
	double q[4] = { y[UMB_RB_Q], y[UMB_RB_Q + 1], y[UMB_RB_Q + 2], y[UMB_RB_Q + 3] };
	umb_q_normalize(q);
	umb_q_to_dcm(C_bi, q);
}

/* Pass 1: transforms, velocities, bias accelerations, hub-relative poses. */
static void kinematics(struct umb_mb *mb, const struct umb_mb_loads *loads, const double *y, int keep_load);

void umb_mb_kinematics(struct umb_mb *mb, const struct umb_mb_loads *loads, const double *y)
{
	kinematics(mb, loads, y, 0);
}

void umb_mb_pose(struct umb_mb *mb, const double *y)
{
	kinematics(mb, NULL, y, 1);
}

static void kinematics(struct umb_mb *mb, const struct umb_mb_loads *loads, const double *y, int keep_load)
{
	double dt_cmd = loads && loads->joint_cmd_ramp ? mb->t_s - loads->joint_cmd_t0_s : 0.0;
	/* Galilean invariance: evaluated in the inertial frame that moves with
	 * the hub origin's velocity of this instant (its v is 0), so orbital
	 * speed (7.5 km/s) never meets the internal motions (mm/s) in one sum */
	umb_v3_copy(mb->v0, y + UMB_RB_W);
	umb_v3_set(mb->v0 + 3, 0, 0, 0);
	for (size_t i = 1; i <= mb->n; i++) {
		struct mb_body *b = &mb->b[i];
		const double *vp = b->parent ? mb->b[b->parent].v : mb->v0;
		double t[3];
		joint_eval(b, loads, y, keep_load, dt_cmd);
		modal_inertia(b, y);
		umb_mb_x_motion(b->v, b->E, b->r, vp);
		for (int j = 0; j < 6; j++)
			b->v[j] += b->vJ[j];
		crossm(b->cb, b->v, b->vJ);
		if (b->parent) {
			const struct mb_body *p = &mb->b[b->parent];
			if (b->e_identity)
				memcpy(b->Ckb, p->Ckb, sizeof b->Ckb);
			else
				umb_m3_mul(b->Ckb, b->E, p->Ckb);
			umb_m3t_mul_v3(t, p->Ckb, b->r);
			umb_v3_add(b->rkb, p->rkb, t);
		} else {
			memcpy(b->Ckb, b->E, sizeof b->Ckb);
			umb_v3_copy(b->rkb, b->r);
		}
	}
}

/* First moment of the system about the hub origin (kg m, hub axes), with
 * the modal deformation's share P_t eta. */
void umb_mb_first_moment_b(const struct umb_mb *mb, const double *y, double mc_b[3])
{
	umb_v3_copy(mc_b, mb->mc0);
	for (size_t i = 1; i <= mb->n; i++) {
		const struct mb_body *b = &mb->b[i];
		double mc[3], t[3];
		umb_v3_copy(mc, b->mc);
		for (size_t j = 0; j < b->nm; j++)
			umb_v3_axpy(mc, mc, y[b->pos_off + j], b->P[j] + 3);
		umb_m3t_mul_v3(t, b->Ckb, mc);
		umb_v3_axpy(mc_b, mc_b, 1.0, t);
		umb_v3_axpy(mc_b, mc_b, b->mass, b->rkb);
	}
}

int umb_mb_deriv(struct umb_mb *mb, const struct umb_mb_loads *loads,
		 umb_rb_gravity_fn gravity, void *gravity_ctx,
		 double t_s, const double *y, double *dydt)
{
	static const struct umb_mb_loads none;
	double C_bi[3][3], g_i[3] = { 0, 0, 0 }, g_b[3], hw[3] = { 0, 0, 0 }, hwdot[3] = { 0, 0, 0 };
	double t[6], L[6][6];

	if (!loads)
		loads = &none;
	mb->t_s = t_s;
	umb_mb_kinematics(mb, loads, y);
	umb_mb_dcm_bi(C_bi, y);

	/* bias forces: p = v x* I v - f_ext */
	for (size_t i = 1; i <= mb->n; i++) {
		struct mb_body *b = &mb->b[i];
		double h[6];
		m6v(h, b->Ie, b->v);
		for (size_t j = 0; j < b->nm; j++)
			for (int r = 0; r < 6; r++)
				h[r] += b->P[j][r] * y[b->rate_off + j];
		crossf(b->pb, b->v, h);
		if (b->nm) {
			/* + (dM/dt) v with M's first moment moving at P_t eta' */
			double sd[3] = { 0, 0, 0 }, t1[3], t2[3];
			for (size_t j = 0; j < b->nm; j++)
				umb_v3_axpy(sd, sd, y[b->rate_off + j], b->P[j] + 3);
			umb_v3_cross(t1, sd, b->v + 3);
			umb_v3_cross(t2, sd, b->v);
			for (int r = 0; r < 3; r++) {
				b->pb[r] += t1[r];
				b->pb[r + 3] -= t2[r];
			}
		}
		if (loads->body_wrench_on) /* external load on the body: p -= f_ext */
			for (int r = 0; r < 6; r++)
				b->pb[r] -= loads->body_wrench[b->def][r];
		memcpy(b->pA, b->pb, sizeof b->pA);
		if (b->type != UMB_MB_MODAL) /* a modal body (a leaf) goes to its parent by XRX */
			memcpy(b->IA, b->Ie, sizeof b->IA);
	}
	{
		double h[6], f_b[3], m[3];
		m6v(h, mb->I0, mb->v0);
		for (size_t k = 0; k < mb->nw; k++) {
			umb_v3_axpy(hw, hw, y[UMB_RB_HW + k], mb->hub.wheels[k].axis_b);
			umb_v3_axpy(hwdot, hwdot, loads->wheel_torque_Nm[k], mb->hub.wheels[k].axis_b);
		}
		umb_v3_add(h, h, hw);
		crossf(mb->pA0, mb->v0, h);
		umb_m3_mul_v3(f_b, C_bi, loads->force_i);
		umb_v3_cross(m, loads->force_point_b, f_b);
		for (int r = 0; r < 3; r++) {
			mb->pA0[r] += hwdot[r] - loads->torque_b[r] - m[r];
			mb->pA0[r + 3] -= f_b[r];
		}
		memcpy(mb->IA0, mb->I0, sizeof mb->IA0);
	}

	/* pass 2: articulated inertias and bias forces, leaves to the hub */
	for (size_t i = mb->n; i >= 1; i--) {
		struct mb_body *b = &mb->b[i];
		double Ia[6][6], pa[6];
		if (b->type != UMB_MB_MODAL)  /* the modal branch writes all of Ia */
			memcpy(Ia, b->IA, sizeof Ia);
		memcpy(pa, b->pA, sizeof pa);
		b->singular = 0;
		if (b->type == UMB_MB_MODAL) {
			/* eta'' = u - P a, u = -Omega^2 eta - 2 zeta Omega eta' + 1/2 v' N_j v
			 * (dT/d eta with the first moment's share: P_t . (v x w)) */
			double vxw[3];
			umb_v3_cross(vxw, b->v + 3, b->v);
			for (size_t j = 0; j < b->nm; j++) {
				b->u[j] = -b->om[j] * b->om[j] * y[b->pos_off + j] -
					  2 * b->zeta[j] * b->om[j] * y[b->rate_off + j] +
					  umb_v3_dot(b->P[j] + 3, vxw);
				for (int r = 0; r < 6; r++)
					pa[r] += b->P[j][r] * b->u[j];
			}
			/* Ia = Ie - P'P = (I - P'P) + the deformation's first moment
			 * [0 s~; -s~ 0]; to the parent: X'(I - P'P)X is constant (a
			 * modal joint is clamped, R, E and r never change) and the
			 * first moment turns into [-(r~h~ + h~r~) h~; -h~ 0], h = E's */
			double (*PI)[6] = b->parent ? mb->b[b->parent].IA : mb->IA0, h[3], rh;
			double *pp = b->parent ? mb->b[b->parent].pA : mb->pA0;
			if (!b->xrx_ok) {
				memset(b->XRX, 0, sizeof b->XRX);
				xt_inertia_x_add(b->XRX, b->E, b->r, (const double(*)[6])b->R, b->e_identity);
				b->xrx_ok = 1;
			}
			umb_m3t_mul_v3(h, b->E, b->s_mod);
			rh = umb_v3_dot(b->r, h);
			for (int r = 0; r < 6; r++)
				for (int c = 0; c < 6; c++)
					PI[r][c] += b->XRX[r][c];
			for (int r = 0; r < 3; r++)
				for (int c = 0; c < 3; c++)
					PI[r][c] -= h[r] * b->r[c] + b->r[r] * h[c];
			for (int r = 0; r < 3; r++)
				PI[r][r] += 2 * rh;
			PI[0][4] += -h[2]; PI[0][5] += h[1];
			PI[1][3] += h[2];  PI[1][5] += -h[0];
			PI[2][3] += -h[1]; PI[2][4] += h[0];
			PI[4][0] += -h[2]; PI[5][0] += h[1];  /* the transpose */
			PI[3][1] += h[2];  PI[5][1] += -h[0];
			PI[3][2] += -h[1]; PI[4][2] += h[0];
			umb_mb_xt_force(t, b->E, b->r, pa);
			for (int r = 0; r < 6; r++)
				pp[r] += t[r];
			continue;
		} else if (b->ndof > 0) {
			double D[3][6] = { { 0 } }, tq[3] = { b->tau, 0, 0 };
			size_t nd = b->ndof;
			if (b->type == UMB_MB_SPHERICAL)
				spherical_load(b, y, tq);
			for (int r = 0; r < 6; r++)
				for (size_t j = 0; j < nd; j++) {
					double s = 0;
					for (int k = 0; k < 6; k++)
						s += b->IA[r][k] * b->S[k][j];
					b->U[r][j] = s;
				}
			for (size_t j = 0; j < nd; j++) {
				double sp = 0;
				for (size_t l = 0; l < nd; l++) {
					double s = 0;
					for (int k = 0; k < 6; k++)
						s += b->S[k][j] * b->U[k][l];
					D[j][l] = s;
				}
				for (int k = 0; k < 6; k++)
					sp += b->S[k][j] * b->pA[k];
				b->u[j] = tq[j] - sp;
			}
			if (!chol(nd, &D[0][0], 6, L)) {
				b->singular = 1;
				memset(b->Dinv, 0, sizeof b->Dinv);
			} else {
				for (size_t j = 0; j < nd; j++) {
					double e[3] = { 0, 0, 0 }, x[3];
					e[j] = 1;
					chol_solve(nd, L, e, x);
					for (size_t l = 0; l < nd; l++)
						b->Dinv[l][j] = x[l];
				}
			}
			/* Ia = IA - U D^-1 U', pa = pA + Ia c + U D^-1 u */
			{
				double UD[6][3], du[3];
				for (int r = 0; r < 6; r++)
					for (size_t j = 0; j < nd; j++) {
						double s = 0;
						for (size_t l = 0; l < nd; l++)
							s += b->U[r][l] * b->Dinv[l][j];
						UD[r][j] = s;
					}
				for (int r = 0; r < 6; r++)
					for (int s = 0; s < 6; s++)
						for (size_t j = 0; j < nd; j++)
							Ia[r][s] -= UD[r][j] * b->U[s][j];
				for (size_t j = 0; j < nd; j++)
					du[j] = b->u[j];
				for (int r = 0; r < 6; r++)
					for (size_t j = 0; j < nd; j++)
						pa[r] += UD[r][j] * du[j];
			}
		}
		if (b->ndof > 0 && b->type != UMB_MB_MODAL) {
			/* c = v x vJ is zero for fixed and modal joints */
			m6v(t, Ia, b->cb);
			for (int r = 0; r < 6; r++)
				pa[r] += t[r];
		}
		if (b->parent) {
			struct mb_body *p = &mb->b[b->parent];
			xt_inertia_x_add(p->IA, b->E, b->r, Ia, b->e_identity);
			umb_mb_xt_force(t, b->E, b->r, pa);
			for (int r = 0; r < 6; r++)
				p->pA[r] += t[r];
		} else {
			xt_inertia_x_add(mb->IA0, b->E, b->r, Ia, b->e_identity);
			umb_mb_xt_force(t, b->E, b->r, pa);
			for (int r = 0; r < 6; r++)
				mb->pA0[r] += t[r];
		}
	}

	/* floating base: IA0 a0 = -pA0 */
	{
		double rhs[6];
		for (int r = 0; r < 6; r++)
			rhs[r] = -mb->pA0[r];
		if (chol(6, &mb->IA0[0][0], 6, L))
			chol_solve(6, L, rhs, mb->a0);
		else
			memset(mb->a0, 0, sizeof mb->a0);
	}

	/* pass 3: accelerations, hub to leaves */
	for (size_t i = 1; i <= mb->n; i++) {
		struct mb_body *b = &mb->b[i];
		const double *ap = b->parent ? mb->b[b->parent].a : mb->a0;
		double *qdd = dydt + b->rate_off;
		umb_mb_x_motion(b->a, b->E, b->r, ap);
		for (int r = 0; r < 6; r++)
			b->a[r] += b->cb[r];
		if (b->type == UMB_MB_MODAL) {
			for (size_t j = 0; j < b->nm; j++) {
				double s = 0;
				for (int r = 0; r < 6; r++)
					s += b->P[j][r] * b->a[r];
				qdd[j] = b->qdd[j] = b->u[j] - s;
			}
		} else if (b->ndof > 0) {
			double e[3];
			for (size_t j = 0; j < b->ndof; j++) {
				double s = 0;
				for (int r = 0; r < 6; r++)
					s += b->U[r][j] * b->a[r];
				e[j] = b->u[j] - s;
			}
			for (size_t j = 0; j < b->ndof; j++) {
				double s = 0;
				for (size_t l = 0; l < b->ndof; l++)
					s += b->Dinv[j][l] * e[l];
				qdd[j] = b->qdd[j] = s;
			}
			for (int r = 0; r < 6; r++)
				for (size_t j = 0; j < b->ndof; j++)
					b->a[r] += b->S[r][j] * qdd[j];
		}
	}

	/* joint position rates */
	for (size_t i = 1; i <= mb->n; i++) {
		const struct mb_body *b = &mb->b[i];
		if (b->type == UMB_MB_SPHERICAL)
			umb_q_deriv(dydt + b->pos_off, y + b->pos_off, y + b->rate_off);
		else
			for (size_t j = 0; j < b->npos; j++)
				dydt[b->pos_off + j] = y[b->rate_off + j];
	}

	/* uniform field (gravity at the centre of mass, extra acceleration):
	 * moves every body alike, so it adds to the hub's linear acceleration
	 * only and changes no joint coordinate (free-fall frame) */
	if (gravity) {
		double mc_b[3], com_i[3];
		umb_mb_first_moment_b(mb, y, mc_b);
		umb_m3t_mul_v3(com_i, C_bi, mc_b);
		umb_v3_axpy(com_i, y + UMB_RB_R, 1.0 / mb->mass_total, com_i);
		if (gravity(t_s, com_i, g_i, gravity_ctx))
			return -1;
	}
	umb_v3_add(g_i, g_i, loads->accel_i);
	umb_m3_mul_v3(g_b, C_bi, g_i);
	{
		/* classical acceleration of the hub origin (its velocity is 0 in the
		 * frame of the evaluation: no w x v term) */
		double acc_b[3];
		for (int r = 0; r < 3; r++)
			acc_b[r] = mb->a0[r + 3] + g_b[r];
		for (int r = 0; r < 3; r++)
			dydt[UMB_RB_R + r] = y[UMB_RB_V + r];
		umb_m3t_mul_v3(dydt + UMB_RB_V, C_bi, acc_b);
	}
	umb_q_deriv(dydt + UMB_RB_Q, y + UMB_RB_Q, y + UMB_RB_W);
	umb_v3_copy(dydt + UMB_RB_W, mb->a0);
	for (size_t k = 0; k < mb->nw; k++)
		dydt[UMB_RB_HW + k] = loads->wheel_torque_Nm[k];
	return 0;
}

void umb_mb_hub_specific_force_b(const struct umb_mb *mb, const double *y, const double p_b[3], double f_b[3])
{
	/* a0 is [w'; the hub origin's acceleration] in the free-fall frame (the
	 * uniform field is added only to dydt): the classical acceleration of
	 * a point of a rigid body, a_o + w' x p + w x (w x p) */
	const double *w = y + UMB_RB_W;
	double t[3], wp[3];
	umb_v3_cross(t, mb->a0, p_b);
	umb_v3_add(f_b, mb->a0 + 3, t);
	umb_v3_cross(wp, w, p_b);
	umb_v3_cross(t, w, wp);
	umb_v3_add(f_b, f_b, t);
}

void umb_mb_interface_forces(const struct umb_mb *mb, double f[][6])
{
	/* f_k = I_k a_k + P' eta'' + v_k x* (I_k v_k + P' eta') + sum over the
	 * children of X' f_child (Featherstone 2008, Eq. 5.20); accelerations
	 * without the uniform field (free-fall frame) */
	double acc[UMB_MB_MAX_BODIES + 1][6];
	for (size_t i = 1; i <= mb->n; i++) {
		const struct mb_body *b = &mb->b[i];
		m6v(acc[i], b->Ie, b->a);
		for (size_t j = 0; j < b->nm; j++)
			for (int r = 0; r < 6; r++)
				acc[i][r] += b->P[j][r] * b->qdd[j];
		for (int r = 0; r < 6; r++)
			acc[i][r] += b->pb[r];
	}
	for (size_t i = mb->n; i >= 1; i--) {
		const struct mb_body *b = &mb->b[i];
		if (b->parent) {
			double t[6];
			umb_mb_xt_force(t, b->E, b->r, acc[i]);
			for (int r = 0; r < 6; r++)
				acc[b->parent][r] += t[r];
		}
		memcpy(f[b->def], acc[i], sizeof acc[i]);
	}
}
