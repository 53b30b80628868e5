/* Point-mass and zonal (J2..J6) gravity, and gravity-gradient torque. */
#include "umbra/gravity.h"

#include <math.h>
#include <string.h>

static int bad_vec(const double r[3])
{
	return !r || !isfinite(r[0]) || !isfinite(r[1]) || !isfinite(r[2]) ||
	       !(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] > 0);
}

enum umb_status umb_gravity_point_mass(double gm_m3_s2, const double r[3],
				       struct umb_gravity_result *out, struct umb_err *err)
{
	if (bad_vec(r) || !out || !isfinite(gm_m3_s2))
		return umb_err_set(err, UMB_ERR_INVALID, "point-mass gravity: position zero, NaN or NULL");
	const double rn = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
	const double f = gm_m3_s2 / (rn * rn * rn);
	out->potential_m2_s2 = gm_m3_s2 / rn;
	for (int i = 0; i < 3; i++) {
		out->accel_m_s2[i] = -f * r[i];
		for (int j = 0; j < 3; j++)
			out->gradient_s2[i][j] = f * (3.0 * r[i] * r[j] / (rn * rn) - (i == j ? 1.0 : 0.0));
	}
	return UMB_OK;
}

void umb_gravity_zonal_egm2008(struct umb_gravity_zonal *z)
{
	/* Cbar_n0 of EGM2008 (tide free), data/gravity/EGM2008_120.gfc */
	static const double cbar[7] = { 0, 0, -0.484165143790815e-03, 0.957161207093473e-06,
					0.539965866638991e-06, 0.686702913736681e-07,
					-0.149953927978527e-06 };
	memset(z, 0, sizeof *z);
	z->gm_m3_s2 = 3.986004415e14;
	z->radius_m = 6378136.3;
	for (int n = 2; n <= 6; n++)
		z->j[n] = -sqrt(2.0 * n + 1.0) * cbar[n];
}

void umb_gravity_zonal_from_model(struct umb_gravity_zonal *z, const struct umb_gravity_model *model)
{
	memset(z, 0, sizeof *z);
	z->gm_m3_s2 = model->gm_m3_s2;
	z->radius_m = model->radius_m;
	for (int n = 2; n <= 6 && n <= model->nmax; n++)
		z->j[n] = -sqrt(2.0 * n + 1.0) * model->c[umb_gravity_model_index(model, n, 0)];
}

/* Each term g_n(r) H_n(u), u = z/r, with g_n = -GM J_n a^n / r^(n+1) and
 * H_n = P_n(u) (plus the central term g_0 = GM/r, H_0 = 1).  With s = r/|r|,
 * G = (0, 0, P_n'), K = P_n'' e_z e_z^T and P = 1 - s s^T:
 *   a = (g/r) (-(n+1) H s + P G)
 *   grad a = (g/r^2) [(n+1)(n+2) H s s^T - (n+2)(s (PG)^T + (PG) s^T)
 *                     - ((n+1) H + s.G) P + P K P]. */
enum umb_status umb_gravity_zonal_eval(const struct umb_gravity_zonal *z, const double r_e[3],
				       struct umb_gravity_result *out, struct umb_err *err)
{
	if (!z || bad_vec(r_e) || !out)
		return umb_err_set(err, UMB_ERR_INVALID, "zonal gravity: position zero, NaN or NULL");
	const double r = sqrt(r_e[0] * r_e[0] + r_e[1] * r_e[1] + r_e[2] * r_e[2]);
	const double sv[3] = { r_e[0] / r, r_e[1] / r, r_e[2] / r };
	const double u = sv[2], q = z->radius_m / r;
	/* Legendre polynomials and derivatives by recursion (regular at u = +-1):
	 * P_n' = P_n-2' + (2n-1) P_n-1, P_n'' = P_n-2'' + (2n-1) P_n-1'. */
	double P[7], D1[7], D2[7];
	P[0] = 1; P[1] = u; D1[0] = 0; D1[1] = 1; D2[0] = 0; D2[1] = 0;
	for (int n = 2; n <= 6; n++) {
		P[n] = ((2 * n - 1) * u * P[n - 1] - (n - 1) * P[n - 2]) / n;
		D1[n] = D1[n - 2] + (2 * n - 1) * P[n - 1];
		D2[n] = D2[n - 2] + (2 * n - 1) * D1[n - 1];
	}
	double S0 = 0, S1 = 0, S2 = 0, G0 = 0, Gt = 0, Kuu = 0;
	double qn = 1.0;
	for (int n = 0; n <= 6; n++, qn *= q) {
		double c = n == 0 ? 1.0 : -z->j[n];
		if (n == 1 || c == 0.0)
			continue;
		c *= qn;
		S0 += c * P[n];
		S1 += c * (n + 1) * P[n];
		S2 += c * (n + 1) * (n + 2) * P[n];
		G0 += c * D1[n];
		Gt += c * (n + 2) * D1[n];
		Kuu += c * D2[n];
	}
	const double f0 = z->gm_m3_s2 / r, f1 = f0 / r, f2 = f1 / r;
	double Pm[3][3], PG0[3], PGt[3];
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			Pm[i][j] = (i == j ? 1.0 : 0.0) - sv[i] * sv[j];
	for (int i = 0; i < 3; i++) {
		PG0[i] = Pm[i][2] * G0;
		PGt[i] = Pm[i][2] * Gt;
	}
	const double cP = S1 + u * G0;
	out->potential_m2_s2 = f0 * S0;
	for (int i = 0; i < 3; i++)
		out->accel_m_s2[i] = f1 * (-S1 * sv[i] + PG0[i]);
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			out->gradient_s2[i][j] = f2 * (S2 * sv[i] * sv[j] - sv[i] * PGt[j] - PGt[i] * sv[j]
						       - cP * Pm[i][j] + Pm[i][2] * Kuu * Pm[2][j]);
	return UMB_OK;
}

enum umb_status umb_gravity_gradient_torque(double gm_m3_s2, const double r_b[3],
					    const double inertia_b[3][3], double torque_b[3],
					    struct umb_err *err)
{
	if (bad_vec(r_b) || !inertia_b || !torque_b)
		return umb_err_set(err, UMB_ERR_INVALID, "gravity-gradient torque: position zero, NaN or NULL");
	const double r = sqrt(r_b[0] * r_b[0] + r_b[1] * r_b[1] + r_b[2] * r_b[2]);
	const double e[3] = { r_b[0] / r, r_b[1] / r, r_b[2] / r };
	double ie[3];
	for (int i = 0; i < 3; i++)
		ie[i] = inertia_b[i][0] * e[0] + inertia_b[i][1] * e[1] + inertia_b[i][2] * e[2];
	const double f = 3.0 * gm_m3_s2 / (r * r * r);
	torque_b[0] = f * (e[1] * ie[2] - e[2] * ie[1]);
	torque_b[1] = f * (e[2] * ie[0] - e[0] * ie[2]);
	torque_b[2] = f * (e[0] * ie[1] - e[1] * ie[0]);
	return UMB_OK;
}

void umb_gravity_gradient_torque_tensor(const double gradient_b[3][3],
					const double inertia_b[3][3], double torque_b[3])
{
	double M[3][3];
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			M[i][j] = gradient_b[i][0] * inertia_b[0][j] + gradient_b[i][1] * inertia_b[1][j] +
				  gradient_b[i][2] * inertia_b[2][j];
	/* T_i = -eps_ijk M_kj */
	torque_b[0] = M[1][2] - M[2][1];
	torque_b[1] = M[2][0] - M[0][2];
	torque_b[2] = M[0][1] - M[1][0];
}
