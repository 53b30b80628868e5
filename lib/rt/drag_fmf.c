/* Free-molecular panel laws: Sentman (1961), Schaaf & Chambre (1961), HPS Eq. 1. */
#include "umbra/drag.h"

#include <math.h>

static const double SQRT_PI = 1.7724538509055160273;

static double dot3(const double a[3], const double b[3])
{
	return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* f = A (ke e + kn n), e = -u */
static void combine(const double u[3], const double n[3], double area, double ke, double kn,
		    double f[3])
{
	for (int i = 0; i < 3; i++)
		f[i] = area * (-ke * u[i] + kn * n[i]);
}

double umb_drag_sentman(const double u_b[3], const double n_b[3], double area_m2,
			double s, double temp_ratio, double alpha, double f_m2[3])
{
	double g = dot3(u_b, n_b);
	double sg = s * g;
	double P = exp(-sg * sg) / s;
	double Z = erfc(-sg); /* 1 + erf(s gamma) without cancellation on leeward panels */
	/* Moe & Moe (2005), Doornbos (2011) Sect. 5: re-emission speed ratio */
	double vr2 = 0.5 * (1.0 + alpha * (2.0 * temp_ratio / (s * s) - 1.0));
	double vr = vr2 > 0.0 ? sqrt(vr2) : 0.0;
	/* incident momentum: (P/sqrt(pi) + gamma Z) e - Z/(2 s^2) n; re-emitted along -n */
	double ke = P / SQRT_PI + g * Z;
	double kn = -(Z / (2.0 * s * s) + 0.5 * vr * (P + SQRT_PI * g * Z));
	combine(u_b, n_b, area_m2, ke, kn, f_m2);
	return g;
}

double umb_drag_schaaf_chambre(const double u_b[3], const double n_b[3], double area_m2,
			       double s, double temp_ratio, double sigma_n, double sigma_t,
			       double f_m2[3])
{
	double g = dot3(u_b, n_b);
	double sg = s * g;
	double E = exp(-sg * sg);
	double P = E / s;
	double Z = erfc(-sg);
	double rt = sqrt(temp_ratio);
	/* Schaaf & Chambre (1961); Bird (1994) Sect. 7.3 */
	double p = ((2.0 - sigma_n) * sg / SQRT_PI + 0.5 * sigma_n * rt) * E
		   + ((2.0 - sigma_n) * (sg * sg + 0.5) + 0.5 * sigma_n * SQRT_PI * rt * sg) * Z;
	p /= s * s;
	/* shear / sin(a): finite at normal incidence */
	double t = sigma_t * (P / SQRT_PI + g * Z);
	/* -p n + tau t_hat with t_hat = (e + gamma n) / sin a */
	combine(u_b, n_b, area_m2, t, g * t - p, f_m2);
	return g;
}

double umb_drag_hps(const double u_b[3], const double n_b[3], double area_m2,
		    double c_s, double c_d, double f_m2[3])
{
	double g = dot3(u_b, n_b);
	if (!(g > 0.0)) {
		f_m2[0] = f_m2[1] = f_m2[2] = 0.0;
		return g;
	}
	double ku = -2.0 * area_m2 * g * (1.0 - c_s);
	double kn = -2.0 * area_m2 * g * 2.0 * (c_s * g + c_d / 3.0);
	for (int i = 0; i < 3; i++)
		f_m2[i] = ku * u_b[i] + kn * n_b[i];
	return g;
}
