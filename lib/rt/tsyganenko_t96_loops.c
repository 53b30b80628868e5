/* Tsyganenko T96_01: elementary sources of the Birkeland current models
 * (Tsyganenko & Stern 1996, JGR 101, 27187): circular current
 * loops (alone, crossed pairs, four-loop systems), point dipoles and conical
 * harmonics.  All are exact vacuum fields (divergence-free) of their sources.
 */
#include <math.h>

#include "tsyganenko_t96_internal.h"

void umb__t96_circle(double x, double y, double z, double rl, double b[3])
{
	double rho2 = x * x + y * y, rho = sqrt(rho2);
	double r22 = z * z + (rho + rl) * (rho + rl), r2 = sqrt(r22);
	double r12 = r22 - 4.0 * rho * rl;
	double r32 = 0.5 * (r12 + r22);
	double m1 = r12 / r22;          /* complementary parameter 1 - k^2 */
	double dl = log(1.0 / m1);
	/* complete elliptic integrals K(k), E(k): A&S 17.3.34 and 17.3.36 */
	double ek = 1.38629436112 + m1 * (0.09666344259 + m1 * (0.03590092383 + m1 *
		    (0.03742563713 + m1 * 0.01451196212))) + dl * (0.5 + m1 * (0.12498593597 +
		    m1 * (0.06880248576 + m1 * (0.03328355346 + m1 * 0.00441787012))));
	double ee = 1.0 + m1 * (0.44325141463 + m1 * (0.0626060122 + m1 * (0.04757383546 + m1 *
		    0.01736506451))) + dl * m1 * (0.2499836831 + m1 * (0.09200180037 + m1 *
		    (0.04069697526 + m1 * 0.00526449639)));
	double brho_over_rho;
	if (rho > 1e-6)
		brho_over_rho = z / (rho2 * r2) * (r32 / r12 * ee - ek);
	else            /* the limit on the axis */
		brho_over_rho = umb__t96_k.circle_pi[0] * rl / r2 * (rl - rho) / r12 * z / (r32 - rho2);
	b[0] = brho_over_rho * x;
	b[1] = brho_over_rho * y;
	b[2] = (ek - ee * (r32 - 2.0 * rl * rl) / r12) / r2;
}

void umb__t96_crossed_loops(double x, double y, double z, double xc, double rl, double al,
			    double b[3])
{
	double ca = cos(al), sa = sin(al), b1[3], b2[3];
	umb__t96_circle(x - xc, y * ca - z * sa, y * sa + z * ca, rl, b1);
	umb__t96_circle(x - xc, y * ca + z * sa, -y * sa + z * ca, rl, b2);
	b[0] = b1[0] + b2[0];
	b[1] = (b1[1] + b2[1]) * ca + (b1[2] - b2[2]) * sa;
	b[2] = -(b1[1] - b2[1]) * sa + (b1[2] + b2[2]) * ca;
}

void umb__t96_four_loops(const double r[3], double xc, double yc, double zc, double rl,
			 double theta, double phi, double b[3])
{
	double ct = cos(theta), st = sin(theta), cp = cos(phi), sp = sin(phi);
	/* Quadrant signs: sx = +1 for the two loops above the equator (z > 0),
	 * sy = +1 for the two at y > 0; each loop is the first one seen from
	 * the mirrored position, its local frame turned by pi when below the
	 * equator (so the four currents close as in Tsyganenko & Stern 1996). */
	static const double sgn[4][2] = { { 1, 1 }, { 1, -1 }, { -1, -1 }, { -1, 1 } };
	b[0] = b[1] = b[2] = 0.0;
	for (int q = 0; q < 4; q++) {
		double sx = sgn[q][0], sy = sgn[q][1];
		double u = r[0] - xc, v = r[1] - sy * yc, zs = r[2] - sx * zc;
		double xs = sx * (u * cp + sy * v * sp);
		double ys = sx * (v * cp - sy * u * sp);
		double bl[3];
		umb__t96_circle(xs * ct - zs * st, ys, zs * ct + xs * st, rl, bl);
		double bxs = bl[0] * ct + bl[2] * st;
		b[2] += bl[2] * ct - bl[0] * st;
		b[0] += sx * (bxs * cp - sy * bl[1] * sp);
		b[1] += sx * (sy * bxs * sp + bl[1] * cp);
	}
}

void umb__t96_dipole_triplet(double dx, double dy, double dz, double bd[3][3])
{
	double d[3] = { dx, dy, dz };
	double r2 = dx * dx + dy * dy + dz * dz;
	double k = UMB__T96_DIPOLE_NT_RE3 / (r2 * r2 * sqrt(r2));
	for (int j = 0; j < 3; j++)
		for (int i = 0; i < 3; i++)
			bd[j][i] = k * (3.0 * d[i] * d[j] - (i == j ? r2 : 0.0));
}

void umb__t96_conical(const double r[3], int nmax, double cb[][3])
{
	double ro = sqrt(r[0] * r[0] + r[1] * r[1]);
	double cf = r[0] / ro, sf = r[1] / ro;
	double rr = sqrt(ro * ro + r[2] * r[2]);
	double c = r[2] / rr, s = ro / rr;
	double ch = sqrt(0.5 * (1.0 + c)), sh = sqrt(0.5 * (1.0 - c));
	double tnh = sh / ch, cnh = 1.0 / tnh;
	double cfm = 1.0, sfm = 0.0, tnh_m1 = 1.0, cnh_m1 = 1.0;
	for (int m = 1; m <= nmax; m++) {
		double cn = cfm * cf - sfm * sf;
		sfm = cfm * sf + sfm * cf;
		cfm = cn;
		double tnh_m = tnh_m1 * tnh, cnh_m = cnh_m1 * cnh;
		double bt = m * cfm / (rr * s) * (tnh_m + cnh_m);
		double bf = -0.5 * m * sfm / rr * (tnh_m1 / (ch * ch) - cnh_m1 / (sh * sh));
		tnh_m1 = tnh_m;
		cnh_m1 = cnh_m;
		cb[m - 1][0] = bt * c * cf - bf * sf;
		cb[m - 1][1] = bt * c * sf + bf * cf;
		cb[m - 1][2] = -bt * s;
	}
}

double umb__t96_hinge_sin(double sps, double r, double rh, double dr)
{
	double dr2 = dr * dr;
	double c = sqrt((r + rh) * (r + rh) + dr2) - sqrt((r - rh) * (r - rh) + dr2);
	double q = sqrt((rh + 1.0) * (rh + 1.0) + dr2) - sqrt((rh - 1.0) * (rh - 1.0) + dr2);
	return sps / r * c / q;
}
