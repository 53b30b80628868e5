/* Umbra: 3-vectors, 3x3 matrices and quaternions (header-only, inline).
 *
 * Conventions (docs/conventions.md):
 *  - vectors are double[3], matrices double[3][3] row-major;
 *  - dcm_bi maps inertial coordinates to body coordinates: v_b = dcm_bi v_i;
 *  - quaternions are Hamilton, scalar first q = [w x y z]; q_bi is the same
 *    rotation as dcm_bi, v_b = q_bi (x) v_i (x) conj(q_bi), and composition
 *    is q_ci = q_cb (x) q_bi (like dcm_ci = dcm_cb dcm_bi);
 *  - kinematics with w_b the body rate relative to inertial, in body axes:
 *    dq_bi/dt = -1/2 [0, w_b] (x) q_bi.
 */
#ifndef UMBRA_VECMATH_H
#define UMBRA_VECMATH_H

#include <math.h>

#ifdef __cplusplus
extern "C" {
#endif

static inline void umb_v3_set(double r[3], double x, double y, double z)
{ r[0] = x; r[1] = y; r[2] = z; }
static inline void umb_v3_copy(double r[3], const double a[3])
{ r[0] = a[0]; r[1] = a[1]; r[2] = a[2]; }
static inline void umb_v3_add(double r[3], const double a[3], const double b[3])
{ r[0] = a[0] + b[0]; r[1] = a[1] + b[1]; r[2] = a[2] + b[2]; }
static inline void umb_v3_sub(double r[3], const double a[3], const double b[3])
{ r[0] = a[0] - b[0]; r[1] = a[1] - b[1]; r[2] = a[2] - b[2]; }
static inline void umb_v3_scale(double r[3], const double a[3], double s)
{ r[0] = a[0] * s; r[1] = a[1] * s; r[2] = a[2] * s; }
/* r = a + s b */
static inline void umb_v3_axpy(double r[3], const double a[3], double s, const double b[3])
{ r[0] = a[0] + s * b[0]; r[1] = a[1] + s * b[1]; r[2] = a[2] + s * b[2]; }
static inline double umb_v3_dot(const double a[3], const double b[3])
{ return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static inline double umb_v3_norm(const double a[3])
{ return sqrt(umb_v3_dot(a, a)); }
/* r = a x b (r may alias a or b) */
static inline void umb_v3_cross(double r[3], const double a[3], const double b[3])
{
	double x = a[1] * b[2] - a[2] * b[1];
	double y = a[2] * b[0] - a[0] * b[2];
	double z = a[0] * b[1] - a[1] * b[0];
	r[0] = x; r[1] = y; r[2] = z;
}
/* r = a / |a|; returns |a| (r untouched and 0 returned when |a| == 0) */
static inline double umb_v3_normalize(double r[3], const double a[3])
{
	double n = umb_v3_norm(a);
	if (n > 0.0)
		umb_v3_scale(r, a, 1.0 / n);
	return n;
}

/* r = m a */
static inline void umb_m3_mul_v3(double r[3], const double m[3][3], const double a[3])
{
	double x = m[0][0] * a[0] + m[0][1] * a[1] + m[0][2] * a[2];
	double y = m[1][0] * a[0] + m[1][1] * a[1] + m[1][2] * a[2];
	double z = m[2][0] * a[0] + m[2][1] * a[1] + m[2][2] * a[2];
	r[0] = x; r[1] = y; r[2] = z;
}
/* r = m^T a */
static inline void umb_m3t_mul_v3(double r[3], const double m[3][3], const double a[3])
{
	double x = m[0][0] * a[0] + m[1][0] * a[1] + m[2][0] * a[2];
	double y = m[0][1] * a[0] + m[1][1] * a[1] + m[2][1] * a[2];
	double z = m[0][2] * a[0] + m[1][2] * a[1] + m[2][2] * a[2];
	r[0] = x; r[1] = y; r[2] = z;
}
/* r = a b (r must not alias a or b) */
static inline void umb_m3_mul(double r[3][3], const double a[3][3], const double b[3][3])
{
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
}
static inline void umb_m3_transpose(double r[3][3], const double a[3][3])
{
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			r[i][j] = a[j][i];
}
static inline void umb_m3_identity(double r[3][3])
{
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			r[i][j] = (i == j) ? 1.0 : 0.0;
}

/* Hamilton product r = a (x) b (r may alias a or b). */
static inline void umb_q_mul(double r[4], const double a[4], const double b[4])
{
	double w = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
	double x = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
	double y = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
	double z = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
	r[0] = w; r[1] = x; r[2] = y; r[3] = z;
}
static inline void umb_q_conj(double r[4], const double q[4])
{ r[0] = q[0]; r[1] = -q[1]; r[2] = -q[2]; r[3] = -q[3]; }
static inline double umb_q_norm(const double q[4])
{ return sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]); }
/* Normalise q in place and make the scalar part non-negative; returns the old norm. */
static inline double umb_q_normalize(double q[4])
{
	double n = umb_q_norm(q);
	if (n > 0.0) {
		double s = (q[0] < 0.0 ? -1.0 : 1.0) / n;
		q[0] *= s; q[1] *= s; q[2] *= s; q[3] *= s;
	}
	return n;
}
static inline void umb_q_identity(double q[4])
{ q[0] = 1.0; q[1] = q[2] = q[3] = 0.0; }

/* Quaternion that turns a vector by +angle_rad (right hand) about the unit
 * axis: umb_q_rotate(q, v) is v turned.  As q_bi it describes body axes that
 * are the inertial axes turned by -angle_rad; for body axes turned by +angle
 * relative to inertial use -angle_rad. */
static inline void umb_q_from_axis_angle(double q[4], const double axis[3], double angle_rad)
{
	double s = sin(0.5 * angle_rad);
	q[0] = cos(0.5 * angle_rad);
	q[1] = axis[0] * s; q[2] = axis[1] * s; q[3] = axis[2] * s;
}

/* Direction cosine matrix of q: v_b = dcm v_i  <=>  v_b = q (x) v_i (x) conj(q). */
static inline void umb_q_to_dcm(double m[3][3], const double q[4])
{
	double w = q[0], x = q[1], y = q[2], z = q[3];
	m[0][0] = w * w + x * x - y * y - z * z;
	m[0][1] = 2.0 * (x * y - w * z);
	m[0][2] = 2.0 * (x * z + w * y);
	m[1][0] = 2.0 * (x * y + w * z);
	m[1][1] = w * w - x * x + y * y - z * z;
	m[1][2] = 2.0 * (y * z - w * x);
	m[2][0] = 2.0 * (x * z - w * y);
	m[2][1] = 2.0 * (y * z + w * x);
	m[2][2] = w * w - x * x - y * y + z * z;
}

/* Quaternion (scalar >= 0) of an orthonormal dcm (Shepperd's method). */
static inline void umb_dcm_to_q(double q[4], const double m[3][3])
{
	double tr = m[0][0] + m[1][1] + m[2][2];
	double w, x, y, z;
	if (tr >= m[0][0] && tr >= m[1][1] && tr >= m[2][2]) {
		double s = 2.0 * sqrt(1.0 + tr);
		w = 0.25 * s;
		x = (m[2][1] - m[1][2]) / s;
		y = (m[0][2] - m[2][0]) / s;
		z = (m[1][0] - m[0][1]) / s;
	} else if (m[0][0] >= m[1][1] && m[0][0] >= m[2][2]) {
		double s = 2.0 * sqrt(1.0 + m[0][0] - m[1][1] - m[2][2]);
		w = (m[2][1] - m[1][2]) / s;
		x = 0.25 * s;
		y = (m[0][1] + m[1][0]) / s;
		z = (m[0][2] + m[2][0]) / s;
	} else if (m[1][1] >= m[2][2]) {
		double s = 2.0 * sqrt(1.0 + m[1][1] - m[0][0] - m[2][2]);
		w = (m[0][2] - m[2][0]) / s;
		x = (m[0][1] + m[1][0]) / s;
		y = 0.25 * s;
		z = (m[1][2] + m[2][1]) / s;
	} else {
		double s = 2.0 * sqrt(1.0 + m[2][2] - m[0][0] - m[1][1]);
		w = (m[1][0] - m[0][1]) / s;
		x = (m[0][2] + m[2][0]) / s;
		y = (m[1][2] + m[2][1]) / s;
		z = 0.25 * s;
	}
	q[0] = w; q[1] = x; q[2] = y; q[3] = z;
	umb_q_normalize(q);
}

/* r = q (x) [0 v] (x) conj(q): v expressed in the target frame of q
 * (v_b = umb_q_rotate(q_bi, v_i)). r may alias v. */
static inline void umb_q_rotate(double r[3], const double q[4], const double v[3])
{
	/* t = 2 (u x v); r = v + w t + u x t, with u = vector part */
	const double u[3] = { q[1], q[2], q[3] };
	double t[3], ut[3];
	umb_v3_cross(t, u, v);
	umb_v3_scale(t, t, 2.0);
	umb_v3_cross(ut, u, t);
	r[0] = v[0] + q[0] * t[0] + ut[0];
	r[1] = v[1] + q[0] * t[1] + ut[1];
	r[2] = v[2] + q[0] * t[2] + ut[2];
}

/* dq/dt of q_bi for body rate w_b (rad/s, body axes): -1/2 [0 w_b] (x) q_bi. */
static inline void umb_q_deriv(double dq[4], const double q_bi[4], const double w_b[3])
{
	const double wq[4] = { 0.0, w_b[0], w_b[1], w_b[2] };
	umb_q_mul(dq, wq, q_bi);
	dq[0] *= -0.5; dq[1] *= -0.5; dq[2] *= -0.5; dq[3] *= -0.5;
}

#ifdef __cplusplus
}
#endif

#endif
