/* Multi-body system: construction and checks of the body tree, state
 * layout, and the energy, momentum and pose queries (see umbra/multibody.h). */
#include "umbra/multibody.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "umbra/vecmath.h"
#include "multibody_internal.h"

static const char *body_name(const struct umb_mb_body_def *d, size_t i, char buf[32])
{
	if (d->name && d->name[0])
		return d->name;
	snprintf(buf, 32, "body %zu", i + 1);
	return buf;
}

/* Symmetric positive semi-definite (all principal minors >= -tol). */
static int sym_psd(const double a[3][3])
{
	double s = 0;
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) {
			if (!isfinite(a[i][j]))
				return 0;
			s = fmax(s, fabs(a[i][j]));
		}
	for (int i = 0; i < 3; i++)
		for (int j = i + 1; j < 3; j++)
			if (fabs(a[i][j] - a[j][i]) > 1e-12 * s)
				return 0;
	double tol = 1e-12 * s, m2[3], det;
	m2[0] = a[0][0] * a[1][1] - a[0][1] * a[1][0];
	m2[1] = a[0][0] * a[2][2] - a[0][2] * a[2][0];
	m2[2] = a[1][1] * a[2][2] - a[1][2] * a[2][1];
	det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
	      a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
	      a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
	for (int i = 0; i < 3; i++)
		if (a[i][i] < -tol || m2[i] < -tol * s)
			return 0;
	return det >= -tol * s * s;
}

/* Positive definite n x n (row stride 6) by Cholesky. */
static int spd6(size_t n, const double a[6][6])
{
	double l[6][6];
	for (size_t i = 0; i < n; i++)
		for (size_t j = 0; j <= i; j++) {
			double s = a[i][j];
			for (size_t k = 0; k < j; k++)
				s -= l[i][k] * l[j][k];
			if (i == j) {
				if (!(s > 0))
					return 0;
				l[i][i] = sqrt(s);
			} else {
				l[i][j] = s / l[j][j];
			}
		}
	return 1;
}

static enum umb_status check_def(const struct umb_mb_body_def *d, size_t i, size_t n, struct umb_err *err)
{
	char buf[32];
	const char *nm = body_name(d, i, buf);

	if (d->parent < 0 || (size_t)d->parent > n || (size_t)d->parent == i + 1)
		return umb_err_set(err, UMB_ERR_INVALID, "%s: parent %d is not the hub (0) or another body (1..%zu)",
				   nm, d->parent, n);
	if (!(d->mass_kg >= 0) || !isfinite(d->mass_kg))
		return umb_err_set(err, UMB_ERR_INVALID, "%s: mass must be >= 0 (got %g kg)", nm, d->mass_kg);
	if (!sym_psd(d->inertia_c))
		return umb_err_set(err, UMB_ERR_INVALID,
				   "%s: inertia is not symmetric positive semi-definite", nm);
	for (int k = 0; k < 3; k++)
		if (!isfinite(d->com_c[k]) || !isfinite(d->pos_p[k]))
			return umb_err_set(err, UMB_ERR_INVALID, "%s: centre of mass or joint point not finite", nm);
	if (fabs(umb_q_norm(d->q_cp0) - 1) > 1e-6)
		return umb_err_set(err, UMB_ERR_INVALID, "%s: joint orientation is not a unit quaternion (|q| = %.9g)",
				   nm, umb_q_norm(d->q_cp0));
	if ((d->type == UMB_MB_REVOLUTE || d->type == UMB_MB_PRISMATIC) &&
	    fabs(umb_v3_norm(d->axis_c) - 1) > 1e-9)
		return umb_err_set(err, UMB_ERR_INVALID, "%s: joint axis is not a unit vector (|a| = %.12g)",
				   nm, umb_v3_norm(d->axis_c));
	if (!(d->stiffness >= 0) || !(d->damping >= 0) || !(d->limit_stiffness >= 0) || !(d->limit_damping >= 0))
		return umb_err_set(err, UMB_ERR_INVALID, "%s: stiffness and damping must be >= 0", nm);
	if (d->driven && (d->type != UMB_MB_REVOLUTE && d->type != UMB_MB_PRISMATIC))
		return umb_err_set(err, UMB_ERR_INVALID, "%s: only revolute and prismatic joints can be driven", nm);
	if (d->driven && (!(d->motor_max > 0) || !(d->motor_kp >= 0) || !(d->motor_kd >= 0)))
		return umb_err_set(err, UMB_ERR_INVALID,
				   "%s: a driven joint needs motor gains >= 0 and a torque limit > 0 (got %g)",
				   nm, d->motor_max);
	if (d->type == UMB_MB_MODAL) {
		if (d->n_modes < 1 || d->n_modes > UMB_MB_MAX_MODES)
			return umb_err_set(err, UMB_ERR_INVALID, "%s: 1..%d modes (got %zu)", nm, UMB_MB_MAX_MODES,
					   d->n_modes);
		for (size_t j = 0; j < d->n_modes; j++) {
			if (!(d->freq_rad_s[j] > 0) || !isfinite(d->freq_rad_s[j]))
				return umb_err_set(err, UMB_ERR_INVALID, "%s: mode %zu: frequency must be positive (got %g rad/s)",
						   nm, j + 1, d->freq_rad_s[j]);
			if (!(d->zeta[j] >= 0) || !isfinite(d->zeta[j]))
				return umb_err_set(err, UMB_ERR_INVALID, "%s: mode %zu: damping ratio must be >= 0 (got %g)",
						   nm, j + 1, d->zeta[j]);
			for (int r = 0; r < 6; r++)
				if (!isfinite(d->partic[j][r]))
					return umb_err_set(err, UMB_ERR_INVALID, "%s: mode %zu: participation not finite",
							   nm, j + 1);
		}
	}
	return UMB_OK;
}

static size_t n_pos(enum umb_mb_joint_type t, size_t nm)
{
	switch (t) {
	case UMB_MB_REVOLUTE:
	case UMB_MB_PRISMATIC: return 1;
	case UMB_MB_SPHERICAL: return 4;
	case UMB_MB_MODAL: return nm;
	default: return 0;
	}
}

static size_t n_rate(enum umb_mb_joint_type t, size_t nm)
{
	return t == UMB_MB_SPHERICAL ? 3 : n_pos(t, nm);
}

enum umb_status umb_mb_new(const struct umb_rb_body *hub, const struct umb_mb_body_def *defs,
			   size_t n, struct umb_mb **out, struct umb_err *err)
{
	struct umb_mb *mb = NULL;
	size_t *depth = NULL, off;
	enum umb_status st;
	char buf[32];

	if (n > UMB_MB_MAX_BODIES)
		return umb_err_set(err, UMB_ERR_INVALID, "at most %d bodies (got %zu)", UMB_MB_MAX_BODIES, n);
	for (size_t i = 0; i < n; i++)
		if ((st = check_def(&defs[i], i, n, err)) != UMB_OK)
			return st;
	/* depth of each body; a chain longer than n is a cycle */
	depth = calloc(n + 1, sizeof *depth);
	mb = calloc(1, sizeof *mb);
	if (!depth || !mb)
		goto nomem;
	for (size_t i = 0; i < n; i++) {
		size_t d = 1;
		int p = defs[i].parent;
		while (p != 0) {
			if (d > n) {
				st = umb_err_set(err, UMB_ERR_INVALID,
						 "%s: its parent chain does not reach the hub (cycle in the joint tree)",
						 body_name(&defs[i], i, buf));
				goto fail;
			}
			p = defs[p - 1].parent;
			d++;
		}
		depth[i] = d;
		if (defs[i].parent > 0 && defs[defs[i].parent - 1].type == UMB_MB_MODAL) {
			st = umb_err_set(err, UMB_ERR_INVALID, "%s: a flexible (modal) body cannot carry other bodies",
					 body_name(&defs[defs[i].parent - 1], (size_t)defs[i].parent - 1, buf));
			goto fail;
		}
	}
	mb->b = calloc(n + 1, sizeof *mb->b);
	mb->by_def = calloc(n + 1, sizeof *mb->by_def);
	if (!mb->b || !mb->by_def)
		goto nomem;
	mb->hub = *hub;
	mb->n = n;
	mb->nw = hub->n_wheels;
	/* internal order: by depth, then by definition (parents first) */
	{
		size_t k = 1;
		for (size_t d = 1; d <= n; d++)
			for (size_t i = 0; i < n; i++)
				if (depth[i] == d)
					mb->by_def[i] = k++;
	}
	off = UMB_RB_HW + mb->nw;
	for (size_t i = 0; i < n; i++)
		off += n_pos(defs[i].type, defs[i].n_modes);
	{
		size_t po = UMB_RB_HW + mb->nw, ro = off;
		for (size_t i = 0; i < n; i++) {
			const struct umb_mb_body_def *d = &defs[i];
			struct mb_body *b = &mb->b[mb->by_def[i]];
			b->def = i;
			b->name = d->name;
			b->parent = d->parent ? (int)mb->by_def[d->parent - 1] : 0;
			b->type = d->type;
			b->nm = d->type == UMB_MB_MODAL ? d->n_modes : 0;
			b->npos = n_pos(d->type, b->nm);
			b->ndof = n_rate(d->type, b->nm);
			b->pos_off = po;
			b->rate_off = ro;
			po += b->npos;
			ro += b->ndof;
			b->mass = d->mass_kg;
			umb_v3_scale(b->mc, d->com_c, d->mass_kg);
			umb_mb_spatial_inertia(b->I, b->mass, b->mc, d->inertia_c);
			{
				double q[4];
				memcpy(q, d->q_cp0, sizeof q);
				umb_q_normalize(q);
				umb_q_to_dcm(b->E0, q);
				memcpy(b->E, b->E0, sizeof b->E);
				b->e_identity = d->type != UMB_MB_REVOLUTE && d->type != UMB_MB_SPHERICAL &&
						q[0] == 1 && q[1] == 0 && q[2] == 0 && q[3] == 0;
			}
			umb_v3_copy(b->pos_p, d->pos_p);
			umb_v3_copy(b->axis, d->axis_c);
			if (d->type == UMB_MB_REVOLUTE)
				b->S[0][0] = d->axis_c[0], b->S[1][0] = d->axis_c[1], b->S[2][0] = d->axis_c[2];
			else if (d->type == UMB_MB_PRISMATIC)
				b->S[3][0] = d->axis_c[0], b->S[4][0] = d->axis_c[1], b->S[5][0] = d->axis_c[2];
			else if (d->type == UMB_MB_SPHERICAL)
				b->S[0][0] = b->S[1][1] = b->S[2][2] = 1;
			b->k = d->stiffness;
			b->c = d->damping;
			b->rest = d->rest;
			b->x0 = d->type == UMB_MB_REVOLUTE || d->type == UMB_MB_PRISMATIC ? d->initial_pos : 0.0;
			b->limited = d->lower < d->upper && (d->type == UMB_MB_REVOLUTE || d->type == UMB_MB_PRISMATIC);
			b->lo = d->lower;
			b->hi = d->upper;
			b->kl = d->limit_stiffness;
			b->cl = d->limit_damping;
			b->driven = d->driven;
			b->kp = d->motor_kp;
			b->kd = d->motor_kd;
			b->tmax = d->motor_max;
			for (size_t j = 0; j < b->nm; j++) {
				b->om[j] = d->freq_rad_s[j];
				b->zeta[j] = d->zeta[j];
				memcpy(b->P[j], d->partic[j], sizeof b->P[j]);
			}
			if (b->nm) {
				/* the residual (rigid minus modal) mass must stay positive definite */
				double R[6][6], scale = 0;
				memcpy(R, b->I, sizeof R);
				for (size_t j = 0; j < b->nm; j++)
					for (int r = 0; r < 6; r++)
						for (int s = 0; s < 6; s++)
							R[r][s] -= b->P[j][r] * b->P[j][s];
				/* semi-definite is fine (a slender beam has no inertia about
				 * its axis): test R + 1e-9 max|M| 1 */
				for (int r = 0; r < 6; r++)
					scale = fmax(scale, fabs(b->I[r][r]));
				memcpy(b->R, R, sizeof b->R);
				for (int r = 0; r < 6; r++)
					R[r][r] += 1e-9 * scale;
				if (!spd6(6, R)) {
					st = umb_err_set(err, UMB_ERR_INVALID,
							 "%s: the modal participation exceeds the body's mass and inertia "
							 "(M - P'P not positive semi-definite)", body_name(d, i, buf));
					goto fail;
				}
			}
		}
		mb->n_state = ro;
	}
	mb->rigid_shape = 1;
	for (size_t i = 1; i <= mb->n; i++)
		if (mb->b[i].type != UMB_MB_FIXED && mb->b[i].type != UMB_MB_MODAL)
			mb->rigid_shape = 0;
	mb->mass_total = hub->mass_kg;
	umb_v3_scale(mb->mc0, hub->com_b, hub->mass_kg);
	umb_mb_spatial_inertia(mb->I0, hub->mass_kg, mb->mc0, hub->inertia_b);
	for (size_t i = 1; i <= n; i++)
		mb->mass_total += mb->b[i].mass;
	/* every free coordinate must carry inertia (checked at zero coordinates) */
	{
		double *y = calloc(mb->n_state, sizeof *y), *dy = calloc(mb->n_state, sizeof *dy);
		double yrb[UMB_RB_HW + UMB_RB_MAX_WHEELS] = { 0 };
		if (!y || !dy) {
			free(y);
			free(dy);
			goto nomem;
		}
		yrb[UMB_RB_Q] = 1;
		umb_mb_state_init(mb, yrb, y);
		umb_mb_deriv(mb, NULL, NULL, NULL, 0, y, dy);
		free(y);
		free(dy);
		for (size_t i = 1; i <= n; i++)
			if (mb->b[i].singular) {
				st = umb_err_set(err, UMB_ERR_INVALID,
						 "%s: no mass or inertia moves with its joint coordinate",
						 body_name(&defs[mb->b[i].def], mb->b[i].def, buf));
				goto fail;
			}
	}
	free(depth);
	*out = mb;
	return UMB_OK;
nomem:
	st = umb_err_set(err, UMB_ERR_NOMEM, "out of memory for %zu bodies", n);
fail:
	free(depth);
	umb_mb_free(mb);
	return st;
}

void umb_mb_free(struct umb_mb *mb)
{
	if (!mb)
		return;
	free(mb->b);
	free(mb->by_def);
	free(mb);
}

size_t umb_mb_state_size(const struct umb_mb *mb)
{
	return mb->n_state;
}

size_t umb_mb_body_count(const struct umb_mb *mb)
{
	return mb->n;
}

void umb_mb_coord(const struct umb_mb *mb, size_t k, size_t *pos_offset, size_t *npos,
		  size_t *rate_offset, size_t *nrate)
{
	const struct mb_body *b = &mb->b[mb->by_def[k - 1]];
	if (pos_offset)
		*pos_offset = b->pos_off;
	if (npos)
		*npos = b->npos;
	if (rate_offset)
		*rate_offset = b->rate_off;
	if (nrate)
		*nrate = b->ndof;
}

void umb_mb_state_init(const struct umb_mb *mb, const double *y_rb, double *y)
{
	memset(y, 0, mb->n_state * sizeof *y);
	memcpy(y, y_rb, (UMB_RB_HW + mb->nw) * sizeof *y);
	for (size_t i = 1; i <= mb->n; i++)
		if (mb->b[i].type == UMB_MB_SPHERICAL)
			y[mb->b[i].pos_off] = 1;
		else if (mb->b[i].type == UMB_MB_REVOLUTE || mb->b[i].type == UMB_MB_PRISMATIC)
			y[mb->b[i].pos_off] = mb->b[i].x0;
}

void umb_mb_poses_b(struct umb_mb *mb, const double *y, double C_kb[][3][3], double r_kb_m[][3])
{
	umb_mb_pose(mb, y);
	for (size_t i = 1; i <= mb->n; i++) {
		const struct mb_body *b = &mb->b[i];
		memcpy(C_kb[b->def], b->Ckb, sizeof b->Ckb);
		umb_v3_copy(r_kb_m[b->def], b->rkb);
	}
}

enum umb_status umb_mb_zero_pose_b(struct umb_mb *mb, size_t k, double C_kb[3][3], double r_kb_m[3])
{
	double *y = calloc(mb->n_state, sizeof *y);
	if (!y)
		return UMB_ERR_NOMEM;
	y[UMB_RB_Q] = 1;
	for (size_t i = 1; i <= mb->n; i++)
		if (mb->b[i].type == UMB_MB_SPHERICAL)
			y[mb->b[i].pos_off] = 1;
	umb_mb_pose(mb, y);
	const struct mb_body *b = &mb->b[mb->by_def[k - 1]];
	memcpy(C_kb, b->Ckb, sizeof b->Ckb);
	umb_v3_copy(r_kb_m, b->rkb);
	free(y);
	return UMB_OK;
}

static double quad(const double I[6][6], const double v[6])
{
	double s = 0;
	for (int i = 0; i < 6; i++)
		for (int j = 0; j < 6; j++)
			s += v[i] * I[i][j] * v[j];
	return s;
}

static double stop_energy(const struct mb_body *b, double x)
{
	if (!b->limited)
		return 0;
	if (x < b->lo)
		return 0.5 * b->kl * (x - b->lo) * (x - b->lo);
	if (x > b->hi)
		return 0.5 * b->kl * (x - b->hi) * (x - b->hi);
	return 0;
}

/* Total spatial momentum about the hub origin (hub axes) in the frame moving
 * with the hub origin (umb_mb_kinematics sets its velocity to 0). */
static void momentum_hub(struct umb_mb *mb, const double *y, double H0[6])
{
	double H[UMB_MB_MAX_BODIES + 1][6];

	umb_mb_pose(mb, y);
	for (size_t i = 1; i <= mb->n; i++) {
		const struct mb_body *b = &mb->b[i];
		for (int r = 0; r < 6; r++) {
			double s = 0;
			for (int c = 0; c < 6; c++)
				s += b->Ie[r][c] * b->v[c];
			for (size_t j = 0; j < b->nm; j++)
				s += b->P[j][r] * y[b->rate_off + j];
			H[i][r] = s;
		}
	}
	for (int r = 0; r < 6; r++) {
		double s = 0;
		for (int c = 0; c < 6; c++)
			s += mb->I0[r][c] * mb->v0[c];
		H[0][r] = s;
	}
	for (size_t k = 0; k < mb->nw; k++)
		umb_v3_axpy(H[0], H[0], y[UMB_RB_HW + k], mb->hub.wheels[k].axis_b);
	for (size_t i = mb->n; i >= 1; i--) {
		const struct mb_body *b = &mb->b[i];
		double f[6];
		umb_mb_xt_force(f, b->E, b->r, H[i]);
		for (int r = 0; r < 6; r++)
			H[b->parent][r] += f[r];
	}
	memcpy(H0, H[0], sizeof H[0]);
}

double umb_mb_energy(struct umb_mb *mb, const double *y)
{
	double e, H0[6];
	/* kinetic energy relative to the hub origin's motion, less that of the
	 * centre of mass in this frame: the energy in the centre-of-mass frame */
	momentum_hub(mb, y, H0);
	e = 0.5 * quad(mb->I0, mb->v0) - 0.5 * umb_v3_dot(H0 + 3, H0 + 3) / mb->mass_total;
	for (size_t k = 0; k < mb->nw; k++) {
		double h = y[UMB_RB_HW + k];
		e += 0.5 * h * h / mb->hub.wheels[k].inertia_kgm2;
	}
	for (size_t i = 1; i <= mb->n; i++) {
		const struct mb_body *b = &mb->b[i];
		const double *x = y + b->pos_off, *xd = y + b->rate_off;
		e += 0.5 * quad(b->Ie, b->v);
		switch (b->type) {
		case UMB_MB_REVOLUTE:
		case UMB_MB_PRISMATIC:
			e += 0.5 * b->k * (x[0] - b->rest) * (x[0] - b->rest) + stop_energy(b, x[0]);
			break;
		case UMB_MB_SPHERICAL:
			e += 4 * b->k * (1 - fabs(x[0]) / umb_q_norm(x));
			break;
		case UMB_MB_MODAL:
			for (size_t j = 0; j < b->nm; j++) {
				double pv = 0;
				for (int r = 0; r < 6; r++)
					pv += b->P[j][r] * b->v[r];
				e += xd[j] * pv + 0.5 * xd[j] * xd[j] + 0.5 * b->om[j] * b->om[j] * x[j] * x[j];
			}
			break;
		default:
			break;
		}
	}
	return e;
}

void umb_mb_momentum(struct umb_mb *mb, const double *y, double h_i[3], double p_i[3])
{
	double H0[6], C_bi[3][3], L[3], p[3], t[3], com[3];

	momentum_hub(mb, y, H0);
	umb_mb_dcm_bi(C_bi, y);
	umb_m3t_mul_v3(L, C_bi, H0);
	umb_m3t_mul_v3(p, C_bi, H0 + 3);
	umb_mb_first_moment_b(mb, y, t);
	umb_m3t_mul_v3(com, C_bi, t);
	umb_v3_scale(com, com, 1.0 / mb->mass_total);
	/* about the centre of mass (Galilean invariant): L - (com - r_hub) x p */
	umb_v3_cross(t, com, p);
	umb_v3_sub(L, L, t);
	if (h_i)
		umb_v3_copy(h_i, L);
	/* total linear momentum: relative part plus M v_hub */
	if (p_i)
		umb_v3_axpy(p_i, p, mb->mass_total, y + UMB_RB_V);
}

double umb_mb_mass(const struct umb_mb *mb)
{
	return mb->mass_total;
}

void umb_mb_com_i(struct umb_mb *mb, const double *y, double com_i[3])
{
	double C_bi[3][3], mc_b[3], t[3];
	umb_mb_pose(mb, y);
	umb_mb_first_moment_b(mb, y, mc_b);
	umb_mb_dcm_bi(C_bi, y);
	umb_m3t_mul_v3(t, C_bi, mc_b);
	umb_v3_axpy(com_i, y + UMB_RB_R, 1.0 / mb->mass_total, t);
}

void umb_mb_body_attitude(struct umb_mb *mb, const double *y, size_t k, double q_ki[4], double w_k[3])
{
	const struct mb_body *b = &mb->b[mb->by_def[k - 1]];
	double q_kb[4];
	umb_mb_pose(mb, y);
	umb_dcm_to_q(q_kb, b->Ckb);
	umb_q_mul(q_ki, q_kb, y + UMB_RB_Q);
	umb_q_normalize(q_ki);
	if (w_k)
		umb_v3_copy(w_k, b->v);
}

void umb_mb_joint_load(const struct umb_mb *mb, size_t k, double *total, double *motor)
{
	const struct mb_body *b = &mb->b[mb->by_def[k - 1]];
	if (total)
		*total = b->tau;
	if (motor)
		*motor = b->tau_m;
}

void umb_mb_normalize(const struct umb_mb *mb, double *y)
{
	umb_q_normalize(y + UMB_RB_Q);
	for (size_t i = 1; i <= mb->n; i++)
		if (mb->b[i].type == UMB_MB_SPHERICAL)
			umb_q_normalize(y + mb->b[i].pos_off);
}

/* S(x) = |x|^2 1 - x x' added with weight w: the parallel-axis term. */
static void add_shift(double J[3][3], double w, const double x[3])
{
	double xx = umb_v3_dot(x, x);
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			J[i][j] += w * ((i == j ? xx : 0.0) - x[i] * x[j]);
}

void umb_mb_inertia_b(struct umb_mb *mb, const double *y, double J_b[3][3], double com_b[3])
{
	double mc[3], g[3];
	/* fixed and modal joints only: the (undeformed) system never changes */
	if (mb->J_valid) {
		memcpy(J_b, mb->J_sys, sizeof mb->J_sys);
		if (com_b)
			umb_v3_copy(com_b, mb->com_sys);
		return;
	}
	umb_mb_pose(mb, y);
	memcpy(J_b, mb->hub.inertia_total_b, 9 * sizeof(double));
	umb_v3_scale(g, mb->mc0, mb->hub.mass_kg > 0 ? 1.0 / mb->hub.mass_kg : 0.0);
	add_shift(J_b, mb->hub.mass_kg, g);
	for (size_t i = 1; i <= mb->n; i++) {
		const struct mb_body *b = &mb->b[i];
		double c[3] = { 0, 0, 0 }, ch[3], p[3], A[3][3];
		if (b->mass > 0)
			umb_v3_scale(c, b->mc, 1.0 / b->mass);
		/* A = C' Io C: about the body origin in hub axes */
		for (int r = 0; r < 3; r++)
			for (int s = 0; s < 3; s++) {
				double t = 0;
				for (int u = 0; u < 3; u++)
					for (int v = 0; v < 3; v++)
						t += b->Ckb[u][r] * b->I[u][v] * b->Ckb[v][s];
				A[r][s] = t;
			}
		umb_m3t_mul_v3(ch, b->Ckb, c);
		umb_v3_add(p, b->rkb, ch);
		add_shift(A, -b->mass, ch);
		add_shift(A, b->mass, p);
		for (int r = 0; r < 3; r++)
			for (int s = 0; s < 3; s++)
				J_b[r][s] += A[r][s];
	}
	/* first moment of the undeformed system */
	umb_v3_copy(mc, mb->mc0);
	for (size_t i = 1; i <= mb->n; i++) {
		const struct mb_body *b = &mb->b[i];
		double t[3];
		umb_m3t_mul_v3(t, b->Ckb, b->mc);
		umb_v3_add(mc, mc, t);
		umb_v3_axpy(mc, mc, b->mass, b->rkb);
	}
	umb_v3_scale(g, mc, 1.0 / mb->mass_total);
	add_shift(J_b, -mb->mass_total, g);
	if (com_b)
		umb_v3_copy(com_b, g);
	if (mb->rigid_shape) {
		memcpy(mb->J_sys, J_b, sizeof mb->J_sys);
		umb_v3_copy(mb->com_sys, g);
		mb->J_valid = 1;
	}
}
