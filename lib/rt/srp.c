/* Solar radiation pressure element law (HPS Eq. 1; Montenbruck & Gill 2000, Eq. 3.76). */
#include "umbra/srp.h"

double umb_srp_element(const double u_b[3], const double n_b[3], double area_m2,
		       double c_s, double c_d, double f_m2[3])
{
	double cos_a = u_b[0] * n_b[0] + u_b[1] * n_b[1] + u_b[2] * n_b[2];
	if (!(cos_a > 0.0)) {
		f_m2[0] = f_m2[1] = f_m2[2] = 0.0;
		return cos_a;
	}
	/* f = -A cos a [(1 - c_s) u + 2 (c_s cos a + c_d/3) n] */
	double ku = -area_m2 * cos_a * (1.0 - c_s);
	double kn = -area_m2 * cos_a * 2.0 * (c_s * cos_a + c_d / 3.0);
	for (int i = 0; i < 3; i++)
		f_m2[i] = ku * u_b[i] + kn * n_b[i];
	return cos_a;
}
