/* Built-in attitude control laws (rate damping, quaternion PD, B-dot) and wheel
 * torque distribution.  Control laws as in Wie, Space Vehicle Dynamics and
 * Control (2nd ed.), sec. 7.3 (quaternion feedback). */
#include "umbra/controller.h"

#include <math.h>
#include <string.h>

#include "umbra/vecmath.h"

/* Solve the symmetric 3x3 system a x = b by Cramer's rule; 0 if singular. */
static int solve3(const double a[3][3], const double b[3], double x[3])
{
	double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
		     a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
		     a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
	double scale = fabs(a[0][0]) + fabs(a[1][1]) + fabs(a[2][2]);
	if (!(fabs(det) > 1e-12 * scale * scale * scale))
		return 0;
	for (int c = 0; c < 3; c++) {
		double m[3][3];
		memcpy(m, a, sizeof m);
		for (int r = 0; r < 3; r++)
			m[r][c] = b[r];
		x[c] = (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
			m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
			m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])) / det;
	}
	return 1;
}

int umb_ctrl_wheel_distribute(const double axes_b[][3], uint32_t n, const double torque_b[3],
			      double wheel_torque_Nm[])
{
	/* body torque = -A tau with A = [a_1 ... a_n] (3 x n): least-norm
	 * tau = -A^T (A A^T)^-1 T */
	double aat[3][3] = { { 0 } }, x[3];
	for (uint32_t k = 0; k < n; k++)
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++)
				aat[i][j] += axes_b[k][i] * axes_b[k][j];
	if (n == 0 || !solve3(aat, torque_b, x)) {
		/* fewer than three independent axes: project on each axis alone */
		for (uint32_t k = 0; k < n; k++) {
			double nn = umb_v3_dot(axes_b[k], axes_b[k]);
			wheel_torque_Nm[k] = nn > 0 ? -umb_v3_dot(axes_b[k], torque_b) / nn : 0;
		}
		return -1;
	}
	for (uint32_t k = 0; k < n; k++)
		wheel_torque_Nm[k] = -umb_v3_dot(axes_b[k], x);
	return 0;
}

int umb_ctrl_wheel_rank(const double axes_b[][3], uint32_t n, double weak_b[3])
{
	double m[3][3] = { { 0 } }, tr, det, best = 0, c[3];
	int rank;
	for (uint32_t k = 0; k < n; k++)
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++)
				m[i][j] += axes_b[k][i] * axes_b[k][j];
	tr = m[0][0] + m[1][1] + m[2][2];
	det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
	      m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
	/* the eigenvalues of A A^T: rank 3 when their product is not negligible
	 * against (trace / 3)^3, rank 2 when a 2x2 principal minor survives */
	if (!(tr > 0))
		rank = 0;
	else if (det > 1e-9 * pow(tr / 3, 3))
		rank = 3;
	else {
		double minors = m[0][0] * m[1][1] - m[0][1] * m[1][0] + m[0][0] * m[2][2] - m[0][2] * m[2][0] +
				m[1][1] * m[2][2] - m[1][2] * m[2][1];
		rank = minors > 1e-9 * tr * tr ? 2 : 1;
	}
	if (!weak_b)
		return rank;
	umb_v3_set(weak_b, 0, 0, 0);
	if (rank == 3)
		return rank;
	/* rank 2: the normal of the rows' plane (largest cross product of two rows) */
	for (int i = 0; i < 3; i++)
		for (int j = i + 1; j < 3; j++) {
			umb_v3_cross(c, m[i], m[j]);
			if (umb_v3_norm(c) > best) {
				best = umb_v3_norm(c);
				umb_v3_copy(weak_b, c);
			}
		}
	if (rank == 2 && best > 0) {
		umb_v3_normalize(weak_b, weak_b);
		return rank;
	}
	/* rank 0 or 1: any direction normal to the (single) axis */
	{
		double a[3] = { 1, 0, 0 };
		for (uint32_t k = 0; k < n; k++)
			if (umb_v3_norm(axes_b[k]) > 0) {
				umb_v3_copy(a, axes_b[k]);
				break;
			}
		double e[3] = { fabs(a[0]) < 0.6 ? 1 : 0, fabs(a[0]) < 0.6 ? 0 : 1, 0 };
		umb_v3_cross(weak_b, a, e);
		umb_v3_normalize(weak_b, weak_b);
	}
	return rank;
}

int umb_ctrl_wheel_null(const double axes_b[][3], uint32_t n, const double h_Nms[], double gain_1_s,
			double wheel_torque_Nm[])
{
	/* N h = h - A^T (A A^T)^-1 A h */
	double aat[3][3] = { { 0 } }, ah[3] = { 0, 0, 0 }, x[3];
	for (uint32_t k = 0; k < n; k++)
		for (int i = 0; i < 3; i++) {
			ah[i] += axes_b[k][i] * h_Nms[k];
			for (int j = 0; j < 3; j++)
				aat[i][j] += axes_b[k][i] * axes_b[k][j];
		}
	if (n < 4 || umb_ctrl_wheel_rank(axes_b, n, NULL) < 3 || !solve3(aat, ah, x))
		return -1;
	for (uint32_t k = 0; k < n; k++)
		wheel_torque_Nm[k] -= gain_1_s * (h_Nms[k] - umb_v3_dot(axes_b[k], x));
	return 0;
}

/* A target frame that turns (a [slew] reference): its rate or acceleration is set. */
static int moving_target(const struct umb_ctrl_input *in)
{
	for (int i = 0; i < 3; i++)
		if (in->w_target_rad_s[i] != 0 || in->dw_target_rad_s2[i] != 0)
			return 1;
	return 0;
}

/* Tracking terms of a turning target (Wie sec. 7.3): the target rate in body
 * axes w_r = C w_t (C = dcm(dq), dq = q_bi (x) conj(q_target) maps target to
 * body axes) and the feed-forward torque I d(w_r)/dt = I (C dw_t - w_e x w_r),
 * w_e = w - w_r, since C' = -[w_e x] C. */
static void track_target(const struct umb_ctrl_input *in, const double dq[4], double w_r[3], double ff[3])
{
	double dw_r[3], w_e[3], wxw[3];
	umb_q_rotate(w_r, dq, in->w_target_rad_s);
	umb_q_rotate(dw_r, dq, in->dw_target_rad_s2);
	umb_v3_sub(w_e, in->w_b_meas_rad_s, w_r);
	umb_v3_cross(wxw, w_e, w_r);
	umb_v3_sub(dw_r, dw_r, wxw);
	umb_m3_mul_v3(ff, in->inertia_b, dw_r);
}

/* B-dot: m = -k dB/dt from the field of the previous step (kept in the caller's struct). */
static void bdot_step(struct umb_ctrl_builtin *m, const struct umb_ctrl_input *in, double dipole_Am2[3], int command)
{
	if (command && m->have_prev && in->dt_s > 0)
		for (int i = 0; i < 3; i++)
			dipole_Am2[i] = -m->kbdot_Am2_s_T * (in->b_b_T[i] - m->b_prev_T[i]) / in->dt_s;
	umb_v3_copy(m->b_prev_T, in->b_b_T);
	m->have_prev = 1;
}

/* The dipole m (normal to B) whose torque m x B gives the angular acceleration
 * closest to alpha: least squares of |I^-1 (m x B) - alpha| over m.  With
 * S = [B x] the torque is -S m, so (W S)' (W S) m = -(W S)' alpha, W = I^-1; the
 * normal matrix is singular along B and lam B B' / |B|^2 fixes m . B = 0.  For
 * I = 1 this is the cross-product law m = (B x I alpha) / |B|^2; for a boom
 * (I_z << I_x) it keeps the torque the projection leaves about the boom (which
 * would spin the small inertia up) out.  Returns 0 if I or the system is singular. */
static int inertia_weighted_dipole(const double inertia_b[3][3], const double b[3], const double alpha[3],
				   double m[3])
{
	double s[3][3] = { { 0, -b[2], b[1] }, { b[2], 0, -b[0] }, { -b[1], b[0], 0 } };
	double ws[3][3], col[3], x[3], a[3][3], rhs[3], b2 = umb_v3_dot(b, b), tr = 0;
	for (int j = 0; j < 3; j++) {
		for (int i = 0; i < 3; i++)
			col[i] = s[i][j];
		if (!solve3(inertia_b, col, x))
			return 0;
		for (int i = 0; i < 3; i++)
			ws[i][j] = x[i];
	}
	for (int i = 0; i < 3; i++) {
		rhs[i] = 0;
		for (int j = 0; j < 3; j++) {
			a[i][j] = 0;
			for (int k = 0; k < 3; k++)
				a[i][j] += ws[k][i] * ws[k][j];
		}
		for (int k = 0; k < 3; k++)
			rhs[i] -= ws[k][i] * alpha[k];
		tr += a[i][i];
	}
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			a[i][j] += 0.5 * tr * b[i] * b[j] / b2;
	return solve3(a, rhs, m);
}

/* Magnetic pointing with gravity-gradient stabilisation (UMB_CTRL_MAG_GG, see
 * umbra/controller.h): B-dot while the rate relative to the orbit frame is high,
 * then the cross-product projection of an inertia-scaled PD demand that holds the
 * boom on the local vertical and damps the librations. */
static void mag_gg_step(struct umb_ctrl_builtin *c, const struct umb_ctrl_input *in, struct umb_ctrl_output *out)
{
	double dcm_bi[3][3], up_b[3], h_i[3], w_o_b[3], w_r[3], a_b[3], d_b[3], e[3], tau[3], t[3];
	const double *r = in->r_i_m, *b = in->b_b_T;
	double r2 = umb_v3_dot(r, r), b2 = umb_v3_dot(b, b), rate;

	if (!(r2 > 0) || !in->q_valid) {
		c->gg_pointing = 0;
		bdot_step(c, in, out->mtq_dipole_Am2, 1);
		return;
	}
	umb_q_to_dcm(dcm_bi, in->q_bi_meas);
	umb_m3_mul_v3(up_b, dcm_bi, r);
	umb_v3_scale(up_b, up_b, 1 / sqrt(r2));
	/* the orbit frame turns at (r x v) / |r|^2 */
	umb_v3_cross(h_i, r, in->v_i_m_s);
	umb_v3_scale(h_i, h_i, 1 / r2);
	umb_m3_mul_v3(w_o_b, dcm_bi, h_i);
	umb_v3_sub(w_r, in->w_b_meas_rad_s, w_o_b);
	if (umb_v3_norm(c->gg_axis_b) > 0)
		umb_v3_normalize(a_b, c->gg_axis_b);
	else
		umb_v3_set(a_b, 0, 0, 1);
	/* the switch looks at the boom axis' turn relative to the orbit frame, |a x w_r|: a
	 * spin about the boom (small inertia, no gravity-gradient stiffness) does not keep
	 * the law in B-dot */
	umb_v3_cross(e, a_b, w_r);
	rate = umb_v3_norm(e);
	if (!c->gg_pointing && rate < c->gg_switch_rate_rad_s) {
		c->gg_pointing = 1;
		c->gg_sign = c->gg_dir == UMB_CTRL_GG_ZENITH ? 1.0 :
			     c->gg_dir == UMB_CTRL_GG_NADIR ? -1.0 :
			     (umb_v3_dot(a_b, up_b) >= 0 ? 1.0 : -1.0);
	} else if (c->gg_pointing && rate > 2 * c->gg_switch_rate_rad_s)
		c->gg_pointing = 0;
	/* the field's history is kept while pointing, so B-dot resumes with a fresh difference */
	bdot_step(c, in, out->mtq_dipole_Am2, !c->gg_pointing);
	if (!c->gg_pointing || !(b2 > 0))
		return;
	umb_v3_scale(d_b, up_b, c->gg_sign);
	/* a x d: the axis of the rotation that turns a onto d, its length the sine of the angle */
	umb_v3_cross(e, a_b, d_b);
	for (int i = 0; i < 3; i++)
		tau[i] = c->gg_kp_1_s2 * e[i] - c->gg_kd_1_s * w_r[i];
	if (!inertia_weighted_dipole(in->inertia_b, b, tau, out->mtq_dipole_Am2)) {
		/* no usable inertia: the plain cross-product law m = (B x T) / |B|^2 */
		umb_m3_mul_v3(t, in->inertia_b, tau);
		umb_v3_cross(out->mtq_dipole_Am2, b, t);
		umb_v3_scale(out->mtq_dipole_Am2, out->mtq_dipole_Am2, 1 / b2);
	}
	if (c->gg_max_dipole_Am2 > 0) {
		double big = fmax(fabs(out->mtq_dipole_Am2[0]), fmax(fabs(out->mtq_dipole_Am2[1]),
								      fabs(out->mtq_dipole_Am2[2])));
		if (big > c->gg_max_dipole_Am2)
			umb_v3_scale(out->mtq_dipole_Am2, out->mtq_dipole_Am2, c->gg_max_dipole_Am2 / big);
	}
}

int umb_ctrl_builtin_step(void *state, const struct umb_ctrl_input *in,
			  struct umb_ctrl_output *out)
{
	const struct umb_ctrl_builtin *c = state;
	const double *w = in->w_b_meas_rad_s;
	double t[3] = { 0, 0, 0 };

	memset(out, 0, sizeof *out);
	switch (c->law) {
	case UMB_CTRL_NONE:
		return 0;
	case UMB_CTRL_RATE_DAMP:
		umb_v3_scale(t, w, -c->kd_Nms);
		break;
	case UMB_CTRL_BDOT:
		/* the builtin's state is the caller's struct: it keeps the last field */
		bdot_step(state, in, out->mtq_dipole_Am2, 1);
		return 0;
	case UMB_CTRL_MAG_GG:
		mag_gg_step(state, in, out);
		return 0;
	case UMB_CTRL_QUAT_PD: {
		/* error quaternion dq = q_meas (x) conj(q_target) maps target axes
		 * to body axes; its vector part is half the rotation vector */
		double qc[4], dq[4], iw[3], h[3] = { 0, 0, 0 }, gyro[3];
		if (!in->q_valid)
			umb_v3_scale(t, w, -c->kd_Nms);
		else {
			umb_q_conj(qc, in->q_target_bi);
			umb_q_mul(dq, in->q_bi_meas, qc);
			double s = dq[0] < 0 ? -1.0 : 1.0;
			if (moving_target(in)) {
				double w_r[3], ff[3];
				track_target(in, dq, w_r, ff);
				for (int i = 0; i < 3; i++)
					t[i] = c->kp_Nm * s * dq[1 + i] - c->kd_Nms * (w[i] - w_r[i]) + ff[i];
			} else
				for (int i = 0; i < 3; i++)
					t[i] = c->kp_Nm * s * dq[1 + i] - c->kd_Nms * w[i];
		}
		/* gyroscopic compensation w x H: H = I w + sum J_k w_rel,k a_k, I holding the
		 * wheels' spin inertia already (their absolute momentum h_k = J_k (w_rel,k + a_k . w)
		 * on top of I w would count J_k (a_k . w) twice) */
		double hrel[3] = { 0, 0, 0 };
		umb_m3_mul_v3(iw, in->inertia_b, w);
		for (uint32_t k = 0; k < in->n_wheels && k < UMB_CTRL_MAX_WHEELS; k++) {
			umb_v3_axpy(h, h, in->wheel_momentum_Nms[k], in->wheel_axis_b[k]);
			umb_v3_axpy(hrel, hrel, in->wheel_inertia_kgm2[k] > 0 ?
					  in->wheel_inertia_kgm2[k] * in->wheel_speed_rad_s[k] : in->wheel_momentum_Nms[k],
				    in->wheel_axis_b[k]);
		}
		/* magnetic unloading of the wheels' (absolute) momentum */
		double b2 = umb_v3_dot(in->b_b_T, in->b_b_T);
		if (c->unload_k_1_s > 0 && b2 > 0) {
			double hxb[3];
			umb_v3_cross(hxb, h, in->b_b_T);
			umb_v3_scale(out->mtq_dipole_Am2, hxb, c->unload_k_1_s / b2);
		}
		umb_v3_add(h, hrel, iw);
		umb_v3_cross(gyro, w, h);
		umb_v3_add(t, t, gyro);
		break;
	}
	}
	if (c->max_torque_Nm > 0) {
		double n = umb_v3_norm(t);
		if (n > c->max_torque_Nm)
			umb_v3_scale(t, t, c->max_torque_Nm / n);
	}
	if (in->n_wheels > 0) {
		umb_ctrl_wheel_distribute((const double(*)[3])in->wheel_axis_b, in->n_wheels, t,
					  out->wheel_torque_Nm);
		if (c->wheel_null_gain_1_s > 0)
			umb_ctrl_wheel_null((const double(*)[3])in->wheel_axis_b, in->n_wheels, in->wheel_momentum_Nms,
					    c->wheel_null_gain_1_s, out->wheel_torque_Nm);
	} else
		umb_v3_copy(out->torque_b_Nm, t);
	return 0;
}
