/* Pines' singularity-free formulation of the spherical-harmonic gravity
 * field, with fully normalised derived Legendre functions.
 *
 * With s = x/r, t = y/r, u = z/r and (s + i t)^m = r_m + i i_m,
 *   U = GM/r sum_n (a/r)^n sum_m Abar_nm(u) (C_nm r_m + S_nm i_m),
 * Abar_nm = Pbar_nm / cos^m(lat) (polynomials in u, no singularity).
 * Each term is g_n(r) H(s) with H a polynomial in (s, t, u); treating s, t, u
 * as independent, with G = dH/ds and K = d2H/ds2, P = 1 - s s^T:
 *   a  = (1/r) (-(n+1) g H s + g P G)
 *   grad a = (g/r^2) [ (n+1)(n+2) H s s^T - (n+2) (s (PG)^T + (PG) s^T)
 *                      - ((n+1) H + s.G) P + P K P ]
 * (differentiating g(r) H(x/r) twice; the Pines a1..a4 form for the
 * acceleration).  The m-dependence sits in r_m, i_m; the u-dependence in
 * Abar and its derivatives dAbar_nm/du = k_nm Abar_n,m+1. */
#include "gravity_internal.h"

#include <math.h>
#include <string.h>

/* Potential and acceleration only (the simulator's case, four calls per
 * RK4 step): its own function so that the few sums stay in registers and
 * the loop carries no branch (GCC at -O2 does not unswitch loops); the
 * result is the same to round-off as that of the full evaluation. */
static void pines_accel(const struct umb_gravity_model *model, struct umb_gravity_workspace *ws,
			int degree, int order, const double r_e[3], struct umb_gravity_result *out)
{
	const double r = sqrt(r_e[0] * r_e[0] + r_e[1] * r_e[1] + r_e[2] * r_e[2]);
	const double s = r_e[0] / r, t = r_e[1] / r, u = r_e[2] / r;
	const double *p = ws->p, *kd = ws->kd, *rho = ws->rho;
	double S0 = 0, S1 = 0, G0[3] = { 0, 0, 0 };
	double rm = 1.0, im = 0.0, rm1 = 0.0, im1 = 0.0; /* (s + i t)^m and ^(m-1) */

	umb_gravity_alf_columns(ws, degree, order + 1, u, 1.0);
	umb_gravity_powers(ws, degree, model->radius_m / r);
	for (int m = 0; m <= order; m++) {
		const size_t c0 = umb_gravity_model_index(model, m, m);
		const double *C = model->c + c0, *S = model->s + c0;
		const double *A = p + ws->col[m], *kA = kd + ws->col[m], *A1 = p + ws->col[m + 1] - 1;
		const double *R = rho + m;
		const int nn = degree - m + 1;
		/* two interleaved partial sums (even and odd i) that the compiler
		 * can keep in the two lanes of a vector register */
		double x0c[2] = { 0, 0 }, x0s[2] = { 0, 0 }, x1c[2] = { 0, 0 }, x1s[2] = { 0, 0 };
		double y0c[2] = { 0, 0 }, y0s[2] = { 0, 0 };
		double w1[2] = { m + 1.0, m + 2.0 }; /* n + 1 */
		int i = 0;
		for (; i + 1 < nn; i += 2) {
			for (int l = 0; l < 2; l++) {
				const double ar = R[i + l] * A[i + l], br = R[i + l] * (kA[i + l] * A1[i + l]);
				const double tc = ar * C[i + l], ts = ar * S[i + l];
				x0c[l] += tc; x0s[l] += ts;
				x1c[l] += w1[l] * tc; x1s[l] += w1[l] * ts;
				y0c[l] += br * C[i + l]; y0s[l] += br * S[i + l];
				w1[l] += 2.0;
			}
		}
		if (i < nn) {
			const double ar = R[i] * A[i], br = R[i] * (kA[i] * A1[i]);
			const double tc = ar * C[i], ts = ar * S[i];
			x0c[0] += tc; x0s[0] += ts;
			x1c[0] += w1[0] * tc; x1s[0] += w1[0] * ts;
			y0c[0] += br * C[i]; y0s[0] += br * S[i];
		}
		const double a0c = x0c[0] + x0c[1], a0s = x0s[0] + x0s[1];
		const double a1c = x1c[0] + x1c[1], a1s = x1s[0] + x1s[1];
		const double b0c = y0c[0] + y0c[1], b0s = y0s[0] + y0s[1];
		const double dm = m;
		S0 += a0c * rm + a0s * im;
		S1 += a1c * rm + a1s * im;
		G0[0] += dm * (a0c * rm1 + a0s * im1);
		G0[1] += dm * (a0s * rm1 - a0c * im1);
		G0[2] += b0c * rm + b0s * im;
		const double rn = s * rm - t * im, in = s * im + t * rm;
		rm1 = rm; im1 = im;
		rm = rn; im = in;
	}
	const double sv[3] = { s, t, u };
	const double f0 = model->gm_m3_s2 / r, f1 = f0 / r;
	const double sG0 = s * G0[0] + t * G0[1] + u * G0[2];
	out->potential_m2_s2 = f0 * S0;
	for (int i = 0; i < 3; i++)
		out->accel_m_s2[i] = f1 * (-S1 * sv[i] + (G0[i] - sv[i] * sG0));
	memset(out->gradient_s2, 0, sizeof out->gradient_s2);
}

void umb_gravity_pines_eval(const struct umb_gravity_model *model,
			    struct umb_gravity_workspace *ws, int degree, int order,
			    const double r_e[3], int grad, struct umb_gravity_result *out)
{
	if (!grad) {
		pines_accel(model, ws, degree, order, r_e, out);
		return;
	}
	const double r = sqrt(r_e[0] * r_e[0] + r_e[1] * r_e[1] + r_e[2] * r_e[2]);
	const double s = r_e[0] / r, t = r_e[1] / r, u = r_e[2] / r;
	const double mu = model->gm_m3_s2;

	umb_gravity_alf_columns(ws, degree, order + 2, u, 1.0);
	umb_gravity_powers(ws, degree, model->radius_m / r);
	const double *p = ws->p, *kd = ws->kd, *rho = ws->rho;

	double S0 = 0, S1 = 0, S2 = 0;
	double G0[3] = { 0, 0, 0 }, Gt[3] = { 0, 0, 0 };
	double Kss = 0, Kst = 0, Ksu = 0, Ktu = 0, Kuu = 0;
	/* r_m, i_m and the two previous powers */
	double rm = 1.0, im = 0.0, rm1 = 0.0, im1 = 0.0, rm2 = 0.0, im2 = 0.0;

	for (int m = 0; m <= order; m++) {
		const size_t k0 = ws->col[m], k1 = ws->col[m + 1], k2 = ws->col[m + 2];
		const size_t c0 = umb_gravity_model_index(model, m, m);
		const double *C = model->c + c0, *S = model->s + c0;
		const double *A = p + k0, *kA = kd + k0, *A1 = p + k1 - 1, *R = rho + m;
		const int nn = degree - m + 1;
		double a0c = 0, a0s = 0, a1c = 0, a1s = 0, a2c = 0, a2s = 0;
		double b0c = 0, b0s = 0, b1c = 0, b1s = 0, e0c = 0, e0s = 0;
		/* dA/du = k_nm A_n,m+1 (k_mm = 0 covers the index below the column);
		 * d2A/du2 = k_nm k_n,m+1 A_n,m+2, zero for n < m + 2 */
		for (int i = 0; i < nn; i++) {
			const int n = m + i;
			const double cc = R[i] * C[i], ss = R[i] * S[i];
			const double a = A[i], a1 = kA[i] * A1[i];
			const double w1 = n + 1.0, w2 = w1 * (n + 2.0);
			a0c += a * cc; a0s += a * ss;
			a1c += w1 * a * cc; a1s += w1 * a * ss;
			b0c += a1 * cc; b0s += a1 * ss;
			a2c += w2 * a * cc; a2s += w2 * a * ss;
			b1c += (w1 + 1.0) * a1 * cc; b1s += (w1 + 1.0) * a1 * ss;
			if (i >= 2) {
				const double a2 = kA[i] * kd[k1 + i - 1] * p[k2 + i - 2];
				e0c += a2 * cc; e0s += a2 * ss;
			}
		}
		const double dm = m, mm1 = dm * (dm - 1.0);
		S0 += a0c * rm + a0s * im;
		S1 += a1c * rm + a1s * im;
		G0[0] += dm * (a0c * rm1 + a0s * im1);
		G0[1] += dm * (a0s * rm1 - a0c * im1);
		G0[2] += b0c * rm + b0s * im;
		{
			const double tc = a0c + a1c, ts = a0s + a1s; /* weight n + 2 */
			S2 += a2c * rm + a2s * im;
			Gt[0] += dm * (tc * rm1 + ts * im1);
			Gt[1] += dm * (ts * rm1 - tc * im1);
			Gt[2] += b1c * rm + b1s * im;
			Kss += mm1 * (a0c * rm2 + a0s * im2);
			Kst += mm1 * (a0s * rm2 - a0c * im2);
			Ksu += dm * (b0c * rm1 + b0s * im1);
			Ktu += dm * (b0s * rm1 - b0c * im1);
			Kuu += e0c * rm + e0s * im;
		}
		/* (s + i t)^(m+1) */
		rm2 = rm1; im2 = im1;
		rm1 = rm; im1 = im;
		rm = s * rm1 - t * im1;
		im = s * im1 + t * rm1;
	}
	const double sv[3] = { s, t, u };
	const double f0 = mu / r, f1 = f0 / r, f2 = f1 / r;
	const double sG0 = s * G0[0] + t * G0[1] + u * G0[2];
	double PG0[3];
	for (int i = 0; i < 3; i++)
		PG0[i] = G0[i] - sv[i] * sG0;
	out->potential_m2_s2 = f0 * S0;
	for (int i = 0; i < 3; i++)
		out->accel_m_s2[i] = f1 * (-S1 * sv[i] + PG0[i]);
	const double K[3][3] = {
		{ Kss, Kst, Ksu },
		{ Kst, -Kss, Ktu },   /* H is harmonic in (s, t): H_tt = -H_ss */
		{ Ksu, Ktu, Kuu },
	};
	double P[3][3], PK[3][3], PKP[3][3], PGt[3];
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			P[i][j] = (i == j ? 1.0 : 0.0) - sv[i] * sv[j];
	const double sGt = s * Gt[0] + t * Gt[1] + u * Gt[2];
	for (int i = 0; i < 3; i++)
		PGt[i] = Gt[i] - sv[i] * sGt;
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			PK[i][j] = P[i][0] * K[0][j] + P[i][1] * K[1][j] + P[i][2] * K[2][j];
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			PKP[i][j] = PK[i][0] * P[0][j] + PK[i][1] * P[1][j] + PK[i][2] * P[2][j];
	const double cP = S1 + sG0;
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			out->gradient_s2[i][j] = f2 * (S2 * sv[i] * sv[j] - sv[i] * PGt[j] - PGt[i] * sv[j]
						       - cP * P[i][j] + PKP[i][j]);
}
