/* Tsyganenko T96_01: the magnetopause shielding fields.
 *
 * Inside the model magnetopause every internal source (the Earth's dipole, the
 * ring current, the tail modes, the Birkeland currents) is accompanied by a
 * potential field from currents on the boundary that cancels its normal
 * component there (Tsyganenko 1995, JGR 100, 5599):
 *   - for the dipole: 6 cylindrical harmonics J_n(rho/a) exp(x/a) for each of
 *     the perpendicular (cos ps) and parallel (sin ps) dipole components;
 *   - for the other sources: "box" harmonics, products
 *     exp(x sqrt(1/p^2 + 1/r^2)) sin/cos(y/p) sin/cos(z/r), in a
 *     "perpendicular" sum (amplitudes a + b cos ps) and a "parallel" sum
 *     (sin ps times a + b sin(3 ps)/sin ps).
 * Each harmonic is the gradient of a harmonic function, so every term is
 * curl- and divergence-free.  The amplitudes and scales are the fitted
 * numbers of the coefficient file.
 */
#include <math.h>

#include "tsyganenko_t96_internal.h"

/* J0 (A&S 9.4.1 for |x| < 3, 9.4.3 beyond). */
double umb__t96_j0(double x)
{
	if (fabs(x) < 3.0) {
		double t = (x / 3.0) * (x / 3.0);
		return 1.0 - t * (2.2499997 - t * (1.2656208 - t * (0.3163866 - t * (0.0444479 -
			     t * (0.0039444 - t * 0.00021)))));
	}
	double u = 3.0 / x;
	double f = 0.79788456 - u * (0.00000077 + u * (0.00552740 + u * (0.00009512 - u *
		   (0.00137237 - u * (0.00072805 - u * 0.00014476)))));
	double th = x - 0.78539816 - u * (0.04166397 + u * (0.00003954 - u * (0.00262573 - u *
		    (0.00054125 + u * (0.00029333 - u * 0.00013558)))));
	return f / sqrt(x) * cos(th);
}

/* J1 (A&S 9.4.4 for |x| < 3, 9.4.6 beyond). */
double umb__t96_j1(double x)
{
	if (fabs(x) < 3.0) {
		double t = (x / 3.0) * (x / 3.0);
		return x * (0.5 - t * (0.56249985 - t * (0.21093573 - t * (0.03954289 - t *
			    (0.00443319 - t * (0.00031761 - t * 0.00001109))))));
	}
	double u = 3.0 / x;
	double f = 0.79788456 + u * (0.00000156 + u * (0.01659667 + u * (0.00017105 - u *
		   (0.00249511 - u * (0.00113653 - u * 0.00020033)))));
	double th = x - 2.35619449 + u * (0.12499612 + u * (0.0000565 - u * (0.00637879 - u *
		    (0.00074348 + u * (0.00079824 - u * 0.00029166)))));
	return f / sqrt(x) * cos(th);
}

/* Shielding of the dipole component perpendicular to the Sun line (the part
 * scaled by cos ps): harmonics symmetric like Bz of a dipole along Z. */
static void shield_perp_dipole(const double *a, const double r[3], double b[3])
{
	double rho = sqrt(r[1] * r[1] + r[2] * r[2]), sf, cf;
	if (rho < 1e-8) {
		sf = 1.0;
		cf = 0.0;
		rho = 1e-8;
	} else {
		sf = r[2] / rho;
		cf = r[1] / rho;
	}
	double sf2 = sf * sf, s2c2 = sf2 - cf * cf;
	b[0] = b[1] = b[2] = 0.0;
	for (int i = 0; i < 6; i++) {
		double scale = a[i + 6];
		double zeta = rho / scale, xi = r[0] / scale;
		double j0 = umb__t96_j0(zeta), j1 = umb__t96_j1(zeta), e = exp(xi);
		if (i < 3) {
			b[0] -= a[i] * j1 * e * sf;
			b[1] += a[i] * (2.0 * j1 / zeta - j0) * e * sf * cf;
			b[2] += a[i] * (j1 / zeta * s2c2 - j0 * sf2) * e;
		} else {
			double brho = (xi * j0 - (zeta * zeta + xi - 1.0) * j1 / zeta) * e * sf;
			double bphi = (j0 + j1 / zeta * (xi - 1.0)) * e * cf;
			b[0] += a[i] * (zeta * j0 + xi * j1) * e * sf;
			b[1] += a[i] * (brho * cf - bphi * sf);
			b[2] += a[i] * (brho * sf + bphi * cf);
		}
	}
}

/* Shielding of the dipole component along the Sun line (scaled by sin ps):
 * axisymmetric about X. */
static void shield_par_dipole(const double *a, const double r[3], double b[3])
{
	double rho = sqrt(r[1] * r[1] + r[2] * r[2]), sf, cf;
	if (rho < 1e-10) {
		sf = 1.0;
		cf = 0.0;
	} else {
		sf = r[2] / rho;
		cf = r[1] / rho;
	}
	b[0] = b[1] = b[2] = 0.0;
	for (int i = 0; i < 6; i++) {
		double scale = a[i + 6];
		double zeta = rho / scale, xi = r[0] / scale;
		double j0 = umb__t96_j0(zeta), j1 = umb__t96_j1(zeta), e = exp(xi), brho;
		if (i < 3) {
			brho = j1 * e;
			b[0] -= a[i] * j0 * e;
		} else {
			brho = (zeta * j0 + xi * j1) * e;
			b[0] += a[i] * (zeta * j1 - j0 * (xi + 1.0)) * e;
		}
		b[1] += a[i] * brho * cf;
		b[2] += a[i] * brho * sf;
	}
}

void umb__t96_dipole_shield(double ps, const double r[3], double b[3])
{
	double h[3], f[3], cps = cos(ps), sps = sin(ps);
	shield_perp_dipole(umb__t96_k.dipshld_a1, r, h);
	shield_par_dipole(umb__t96_k.dipshld_a2, r, f);
	for (int i = 0; i < 3; i++)
		b[i] = h[i] * cps + f[i] * sps;
}

void umb__t96_perp_harmonic(double p, double q, const double r[3], double h[3])
{
	double k = sqrt(1.0 / (p * p) + 1.0 / (q * q));
	double e = exp(r[0] * k);
	double cy = cos(r[1] / p), sy = sin(r[1] / p), cz = cos(r[2] / q), sz = sin(r[2] / q);
	h[0] = -k * e * cy * sz;
	h[1] = e / p * sy * sz;
	h[2] = -e / q * cy * cz;
}

void umb__t96_box_shield(const double *a, int n, double sps, double cps, const double r[3],
			 double b[3])
{
	const int nn = n * n;
	const double *p = a + 4 * nn, *rs = p + n, *q = rs + n, *s = q + n;
	double s3ps = 4.0 * cps * cps - 1.0;   /* sin(3 ps) / sin(ps) */
	/* the y factors of each P_i, Q_i and the z factors of each R_k, S_k
	 * (n <= 4 in T96) */
	double cyp[4], syp[4], cyq[4], syq[4], czr[4], szr[4], czs[4], szs[4];
	for (int i = 0; i < n; i++) {
		cyp[i] = cos(r[1] / p[i]);
		syp[i] = sin(r[1] / p[i]);
		cyq[i] = cos(r[1] / q[i]);
		syq[i] = sin(r[1] / q[i]);
		czr[i] = cos(r[2] / rs[i]);
		szr[i] = sin(r[2] / rs[i]);
		czs[i] = cos(r[2] / s[i]);
		szs[i] = sin(r[2] / s[i]);
	}
	b[0] = b[1] = b[2] = 0.0;
	for (int i = 0; i < n; i++)
		for (int k = 0; k < n; k++) {
			const double *ap = a + 2 * (i * n + k), *aq = ap + 2 * nn;
			/* "perpendicular" harmonic, as umb__t96_perp_harmonic */
			double kp = sqrt(1.0 / (p[i] * p[i]) + 1.0 / (rs[k] * rs[k]));
			double ep = exp(r[0] * kp) * (ap[0] + ap[1] * cps);
			/* "parallel" harmonic: built on exp(x kq) cos(y/Q) cos(z/S) */
			double kq = sqrt(1.0 / (q[i] * q[i]) + 1.0 / (s[k] * s[k]));
			double eq = exp(r[0] * kq) * sps * (aq[0] + aq[1] * s3ps);
			b[0] += -kp * ep * cyp[i] * szr[k] - kq * eq * cyq[i] * czs[k];
			b[1] += ep / p[i] * syp[i] * szr[k] + eq / q[i] * syq[i] * czs[k];
			b[2] += -ep / rs[k] * cyp[i] * czr[k] + eq / s[k] * cyq[i] * szs[k];
		}
}
