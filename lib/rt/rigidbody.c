/* Rigid-body dynamics with reaction wheels (see umbra/rigidbody.h). */
#include "umbra/rigidbody.h"

#include <math.h>
#include <string.h>

#include "umbra/vecmath.h"

/* Inverse of a symmetric positive-definite 3x3 matrix by cofactors;
 * returns 0 if it is not positive definite (Sylvester's criterion). */
static int spd_inverse(const double a[3][3], double inv[3][3])
{
	double m1 = a[0][0];
	double m2 = a[0][0] * a[1][1] - a[0][1] * a[1][0];
	double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
		     a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
		     a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
	if (!(m1 > 0 && m2 > 0 && det > 0))
		return 0;
	inv[0][0] = (a[1][1] * a[2][2] - a[1][2] * a[2][1]) / det;
	inv[0][1] = (a[0][2] * a[2][1] - a[0][1] * a[2][2]) / det;
	inv[0][2] = (a[0][1] * a[1][2] - a[0][2] * a[1][1]) / det;
	inv[1][0] = (a[1][2] * a[2][0] - a[1][0] * a[2][2]) / det;
	inv[1][1] = (a[0][0] * a[2][2] - a[0][2] * a[2][0]) / det;
	inv[1][2] = (a[0][2] * a[1][0] - a[0][0] * a[1][2]) / det;
	inv[2][0] = (a[1][0] * a[2][1] - a[1][1] * a[2][0]) / det;
	inv[2][1] = (a[0][1] * a[2][0] - a[0][0] * a[2][1]) / det;
	inv[2][2] = (a[0][0] * a[1][1] - a[0][1] * a[1][0]) / det;
	return 1;
}

enum umb_status umb_rb_body_init(struct umb_rb_body *body, double mass_kg,
				 const double inertia_total_b[3][3], const double com_b[3],
				 const struct umb_wheel *wheels, size_t n_wheels, struct umb_err *err)
{
	struct umb_rb_body b;
	double scale = 0;

	memset(&b, 0, sizeof b);
	if (!(mass_kg > 0) || !isfinite(mass_kg))
		return umb_err_set(err, UMB_ERR_INVALID, "mass must be positive (got %g kg)", mass_kg);
	if (n_wheels > UMB_RB_MAX_WHEELS)
		return umb_err_set(err, UMB_ERR_INVALID, "at most %d wheels (got %zu)", UMB_RB_MAX_WHEELS, n_wheels);
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) {
			if (!isfinite(inertia_total_b[i][j]))
				return umb_err_set(err, UMB_ERR_INVALID, "inertia[%d][%d] is not finite", i, j);
			scale = fmax(scale, fabs(inertia_total_b[i][j]));
		}
	for (int i = 0; i < 3; i++)
		for (int j = i + 1; j < 3; j++)
			if (fabs(inertia_total_b[i][j] - inertia_total_b[j][i]) > 1e-12 * scale)
				return umb_err_set(err, UMB_ERR_INVALID, "inertia is not symmetric ([%d][%d] %g vs [%d][%d] %g)",
						   i, j, inertia_total_b[i][j], j, i, inertia_total_b[j][i]);
	memcpy(b.inertia_total_b, inertia_total_b, sizeof b.inertia_total_b);
	memcpy(b.inertia_b, inertia_total_b, sizeof b.inertia_b);
	for (size_t k = 0; k < n_wheels; k++) {
		const struct umb_wheel *w = &wheels[k];
		double n = umb_v3_norm(w->axis_b);
		if (fabs(n - 1.0) > 1e-9)
			return umb_err_set(err, UMB_ERR_INVALID, "wheel %zu: axis is not a unit vector (|a| = %.12g)", k, n);
		if (!(w->inertia_kgm2 > 0))
			return umb_err_set(err, UMB_ERR_INVALID, "wheel %zu: spin inertia must be positive (got %g kg m^2)",
					   k, w->inertia_kgm2);
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++)
				b.inertia_b[i][j] -= w->inertia_kgm2 * w->axis_b[i] * w->axis_b[j];
		b.wheels[k] = *w;
	}
	if (!spd_inverse(inertia_total_b, b.inv_inertia_b))
		return umb_err_set(err, UMB_ERR_INVALID, "inertia is not positive definite");
	if (!spd_inverse(b.inertia_b, b.inv_inertia_b))
		return umb_err_set(err, UMB_ERR_INVALID,
				   "inertia minus the wheels' spin inertia is not positive definite");
	b.mass_kg = mass_kg;
	b.n_wheels = n_wheels;
	if (com_b)
		umb_v3_copy(b.com_b, com_b);
	*body = b;
	return UMB_OK;
}

size_t umb_rb_state_size(const struct umb_rb_body *body)
{
	return UMB_RB_HW + body->n_wheels;
}

static void wheel_momentum_b(const struct umb_rb_body *body, const double *y, double h_b[3])
{
	umb_v3_set(h_b, 0, 0, 0);
	for (size_t k = 0; k < body->n_wheels; k++)
		umb_v3_axpy(h_b, h_b, y[UMB_RB_HW + k], body->wheels[k].axis_b);
}

int umb_rb_deriv(const struct umb_rb_body *body, const struct umb_rb_loads *loads,
		 umb_rb_gravity_fn gravity, void *gravity_ctx,
		 double t_s, const double *y, double *dydt)
{
	const double *r = y + UMB_RB_R, *v = y + UMB_RB_V, *q = y + UMB_RB_Q, *w = y + UMB_RB_W;
	double a[3] = { 0, 0, 0 }, iw[3], h[3], hw[3], hwdot[3] = { 0, 0, 0 }, rhs[3], wxh[3];

	/* translation: r' = v, v' = g(r) + F/m + a_extra */
	if (gravity && gravity(t_s, r, a, gravity_ctx))
		return -1;
	for (int i = 0; i < 3; i++) {
		dydt[UMB_RB_R + i] = v[i];
		dydt[UMB_RB_V + i] = a[i] + loads->force_i[i] / body->mass_kg + loads->accel_i[i];
	}
	/* attitude kinematics */
	umb_q_deriv(dydt + UMB_RB_Q, q, w);
	/* I w' = T - w x (I w + h_w) - h_w' */
	umb_m3_mul_v3(iw, body->inertia_b, w);
	wheel_momentum_b(body, y, hw);
	umb_v3_add(h, iw, hw);
	umb_v3_cross(wxh, w, h);
	for (size_t k = 0; k < body->n_wheels; k++) {
		dydt[UMB_RB_HW + k] = loads->wheel_torque_Nm[k];
		umb_v3_axpy(hwdot, hwdot, loads->wheel_torque_Nm[k], body->wheels[k].axis_b);
	}
	for (int i = 0; i < 3; i++)
		rhs[i] = loads->torque_b[i] - wxh[i] - hwdot[i];
	umb_m3_mul_v3(dydt + UMB_RB_W, body->inv_inertia_b, rhs);
	return 0;
}

void umb_rb_momentum_b(const struct umb_rb_body *body, const double *y, double h_b[3])
{
	double iw[3], hw[3];
	umb_m3_mul_v3(iw, body->inertia_b, y + UMB_RB_W);
	wheel_momentum_b(body, y, hw);
	umb_v3_add(h_b, iw, hw);
}

double umb_rb_energy(const struct umb_rb_body *body, const double *y)
{
	/* body part about the CoM + each wheel's spin energy with absolute momentum;
	 * conserved without external and motor torques */
	const double *w = y + UMB_RB_W;
	double iw[3], e;
	umb_m3_mul_v3(iw, body->inertia_b, w);
	e = 0.5 * umb_v3_dot(w, iw);
	for (size_t k = 0; k < body->n_wheels; k++) {
		double hk = y[UMB_RB_HW + k];
		e += 0.5 * hk * hk / body->wheels[k].inertia_kgm2;
	}
	return e;
}

double umb_rb_wheel_speed(const struct umb_rb_body *body, const double *y, size_t k)
{
	const struct umb_wheel *wh = &body->wheels[k];
	return y[UMB_RB_HW + k] / wh->inertia_kgm2 - umb_v3_dot(wh->axis_b, y + UMB_RB_W);
}

void umb_rb_normalize(double *y)
{
	umb_q_normalize(y + UMB_RB_Q);
}
