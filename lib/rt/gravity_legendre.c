/* Geocentric Legendre formulation of the spherical-harmonic gravity field
 * (spherical coordinates r, geocentric latitude phi, longitude lambda), with
 * the HPS treatment of the pole: inside the singularity radius the result is
 * interpolated across the z axis.
 *
 * U = GM/r sum_n (a/r)^n sum_m Pbar_nm(sin phi) (C_nm cos m lambda + S_nm sin m lambda).
 * The latitude derivatives use dPbar_nm/dphi = k_nm Pbar_n,m+1 - m tan(phi) Pbar_nm
 * and the Legendre equation for the second derivative; the terms that are
 * singular one by one at the pole are combined analytically (see the
 * comments in sum_columns) so that nothing cancels near the axis. */
#include "gravity_internal.h"

#include <math.h>
#include <string.h>

/* Spherical-frame results (local orthonormal frame e_r, e_phi, e_lambda). */
struct sph {
	double u;      /* potential */
	double a[3];   /* acceleration: r, phi, lambda */
	double t[3][3];/* gradient tensor */
};

static void sum_columns(const struct umb_gravity_model *model, struct umb_gravity_workspace *ws,
			int degree, int order, double r, double sphi, double cphi,
			double clam, double slam, int grad, struct sph *o)
{
	const double mu = model->gm_m3_s2;
	const double tphi = sphi / cphi, ic = 1.0 / cphi, ic2 = ic * ic;
	double U = 0, ar = 0, aphi = 0, alam = 0;
	double Trr = 0, Trp = 0, Trl = 0, Tpp = 0, Tpl = 0, Tll = 0;
	double cm = 1.0, sm = 0.0; /* cos m lambda, sin m lambda */

	umb_gravity_alf_columns(ws, degree, order + 1, sphi, cphi);
	umb_gravity_powers(ws, degree, model->radius_m / r);
	const double *p = ws->p, *kd = ws->kd, *rho = ws->rho;

	for (int m = 0; m <= order; m++) {
		const size_t k0 = ws->col[m], k1 = ws->col[m + 1];
		const size_t c0 = umb_gravity_model_index(model, m, m);
		const double *C = model->c + c0, *S = model->s + c0;
		/* Column sums over n (weights: 1, n+1, (n+1)(n+2); and the
		 * k_nm Pbar_n,m+1 part of dPbar/dphi with 1 and n+2). */
		double p0c = 0, p0s = 0, p1c = 0, p1s = 0, p2c = 0, p2s = 0;
		double q0c = 0, q0s = 0, q2c = 0, q2s = 0;
		/* index k1 + i - 1 is Pbar_n,m+1; k_mm = 0 covers n = m */
		if (grad) {
			for (int n = m; n <= degree; n++) {
				const int i = n - m;
				const double cc = rho[n] * C[i], ss = rho[n] * S[i];
				const double P = p[k0 + i], Q = kd[k0 + i] * p[k1 + i - 1];
				const double w1 = n + 1.0, w2 = w1 * (n + 2.0);
				p0c += P * cc; p0s += P * ss;
				p1c += w1 * P * cc; p1s += w1 * P * ss;
				q0c += Q * cc; q0s += Q * ss;
				p2c += w2 * P * cc; p2s += w2 * P * ss;
				q2c += (w1 + 1.0) * Q * cc; q2s += (w1 + 1.0) * Q * ss;
			}
		} else {
			for (int n = m; n <= degree; n++) {
				const int i = n - m;
				const double cc = rho[n] * C[i], ss = rho[n] * S[i];
				const double P = p[k0 + i], Q = kd[k0 + i] * p[k1 + i - 1];
				const double w1 = n + 1.0;
				p0c += P * cc; p0s += P * ss;
				p1c += w1 * P * cc; p1s += w1 * P * ss;
				q0c += Q * cc; q0s += Q * ss;
			}
		}
		const double dm = m;
		/* D_c(X) = Xc cos + Xs sin; D_s(X) = Xs cos - Xc sin */
		const double P0 = p0c * cm + p0s * sm, P0s = p0s * cm - p0c * sm;
		const double P1 = p1c * cm + p1s * sm, P1s = p1s * cm - p1c * sm;
		const double Q0 = q0c * cm + q0s * sm, Q0s = q0s * cm - q0c * sm;
		U += P0;
		ar -= P1;
		aphi += Q0 - dm * tphi * P0;   /* dPbar/dphi */
		alam += dm * ic * P0s;         /* (1/cos phi) dU/dlambda, Pbar/cos is regular */
		if (grad) {
			const double P2 = p2c * cm + p2s * sm;
			const double Q2 = q2c * cm + q2s * sm;
			Trr += P2;
			Trp -= Q2 - dm * tphi * (P1 + P0);            /* -(n+2) dPbar */
			Trl -= dm * ic * (P1s + P0s);                  /* -(n+2) m Pbar / cos */
			/* d2P + r dU/dr part, with m^2/cos^2 - m tan^2 = m(m-1)/cos^2 + m */
			Tpp += tphi * Q0 + (dm * (dm - 1) * ic2 + dm) * P0 - P2 + P1;
			/* U_ll/cos^2 - tan U_phi + r U_r, the same identity */
			Tll += -(dm * (dm - 1) * ic2 + dm) * P0 - tphi * Q0 - P1;
			/* m [k Pbar_n,m+1 / cos - (m-1) sin Pbar / cos^2] */
			Tpl += dm * (Q0s * ic - (dm - 1) * sphi * ic2 * P0s);
		}
		/* next cos/sin of (m+1) lambda */
		const double cn = cm * clam - sm * slam;
		sm = sm * clam + cm * slam;
		cm = cn;
	}
	const double f0 = mu / r, f1 = f0 / r, f2 = f1 / r;
	o->u = f0 * U;
	o->a[0] = f1 * ar;
	o->a[1] = f1 * aphi;
	o->a[2] = f1 * alam;
	if (grad) {
		o->t[0][0] = f2 * Trr;
		o->t[0][1] = o->t[1][0] = f2 * Trp;
		o->t[0][2] = o->t[2][0] = f2 * Trl;
		o->t[1][1] = f2 * Tpp;
		o->t[1][2] = o->t[2][1] = f2 * Tpl;
		o->t[2][2] = f2 * Tll;
	} else {
		memset(o->t, 0, sizeof o->t);
	}
}

/* Direct evaluation at a point off the axis (rho_xy > 0). */
static void eval_direct(const struct umb_gravity_model *model, struct umb_gravity_workspace *ws,
			int degree, int order, const double x[3], int grad,
			struct umb_gravity_result *out)
{
	const double rxy = hypot(x[0], x[1]);
	const double r = hypot(rxy, x[2]);
	const double sphi = x[2] / r, cphi = rxy / r;
	const double clam = x[0] / rxy, slam = x[1] / rxy;
	struct sph o;
	sum_columns(model, ws, degree, order, r, sphi, cphi, clam, slam, grad, &o);
	/* columns of R: e_r, e_phi, e_lambda in Earth-fixed axes */
	const double R[3][3] = {
		{ cphi * clam, -sphi * clam, -slam },
		{ cphi * slam, -sphi * slam, clam },
		{ sphi, cphi, 0.0 },
	};
	out->potential_m2_s2 = o.u;
	for (int i = 0; i < 3; i++)
		out->accel_m_s2[i] = R[i][0] * o.a[0] + R[i][1] * o.a[1] + R[i][2] * o.a[2];
	if (grad) {
		double tmp[3][3];
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++)
				tmp[i][j] = R[i][0] * o.t[0][j] + R[i][1] * o.t[1][j] + R[i][2] * o.t[2][j];
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++)
				out->gradient_s2[i][j] = tmp[i][0] * R[j][0] + tmp[i][1] * R[j][1] +
							 tmp[i][2] * R[j][2];
	} else {
		memset(out->gradient_s2, 0, sizeof out->gradient_s2);
	}
}

void umb_gravity_legendre_eval(const struct umb_gravity_model *model,
			       struct umb_gravity_workspace *ws, int degree, int order,
			       const double r_e[3], int with_gradient, struct umb_gravity_result *out)
{
	const double rxy = hypot(r_e[0], r_e[1]);
	const double r = hypot(rxy, r_e[2]);
	const double rs = UMB_GRAVITY_SING_RADIUS_REL * r;
	if (rxy >= rs) {
		eval_direct(model, ws, degree, order, r_e, with_gradient, out);
		return;
	}
	/* HPS pole treatment: interpolate linearly along the line through the
	 * point and the axis, between the two points of the singularity circle
	 * (distance rs from the axis, same z).  At rxy = rs this is the direct
	 * value, so the field is continuous across the circle. */
	double e[2] = { 1.0, 0.0 };
	if (rxy > 0) {
		e[0] = r_e[0] / rxy;
		e[1] = r_e[1] / rxy;
	}
	const double xp[3] = { rs * e[0], rs * e[1], r_e[2] };
	const double xm[3] = { -rs * e[0], -rs * e[1], r_e[2] };
	struct umb_gravity_result fp, fm;
	eval_direct(model, ws, degree, order, xp, with_gradient, &fp);
	eval_direct(model, ws, degree, order, xm, with_gradient, &fm);
	const double w = (rxy + rs) / (2.0 * rs); /* 0 at xm, 1 at xp */
	out->potential_m2_s2 = fm.potential_m2_s2 + w * (fp.potential_m2_s2 - fm.potential_m2_s2);
	for (int i = 0; i < 3; i++) {
		out->accel_m_s2[i] = fm.accel_m_s2[i] + w * (fp.accel_m_s2[i] - fm.accel_m_s2[i]);
		for (int j = 0; j < 3; j++)
			out->gradient_s2[i][j] = fm.gradient_s2[i][j] +
						 w * (fp.gradient_s2[i][j] - fm.gradient_s2[i][j]);
	}
}
