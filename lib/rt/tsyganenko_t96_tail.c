/* Tsyganenko T96_01: ring current and tail current sheet, with their shielding.
 *
 * Both currents are disk-shaped sheets of the Tsyganenko & Peredo (1994, JGR
 * 99, 199) type: the vector potential of a sheet of half-thickness D at
 * height z is a sum of terms beta f(beta) A(s1, s2), with
 *   s1,2 = sqrt((zeta + beta)^2 + (rho +- beta)^2),  zeta = sqrt(z^2 + D^2),
 *   A = sqrt((s1 + s2)^2 - 4 beta^2) / (s1 s2 (s1 + s2)^2),
 * and B = curl(A phi_hat) in closed form (hence divergence-free).  The dipole
 * tilt bends the sheets by "space warping" (Tsyganenko & Stern 1996):
 * the coordinates are rotated by an angle that grows from 0 near the Earth to
 * the tilt beyond the hinging distance RH (transition width DR), and the tail
 * sheet is further bent in Y (amplitude G sin ps y^4 / (y^4 + 10^4)) and
 * thickened towards the flanks (D = D0 + DELTADY (y/20)^2).  The field in the
 * warped coordinates is mapped back with the Jacobian of the warping, which
 * keeps it divergence-free.
 *   - ring current: 2 terms (F, BETA of the coefficient file), centred on the
 *     Earth, unwarped in Y;
 *   - tail mode 2 (near tail): 4 terms centred at XSHIFT = 4.5 Re;
 *   - tail mode 3 (far tail): the 1987 long tail model (Tsyganenko 1987,
 *     Planet. Space Sci. 35, 1347): a semi-infinite sheet from XN with two
 *     image sheets at z = +-RT, shifted by the hinge RPS and the Y warp.
 * Each is normalised to unit amplitude (ring current: Bz = -1 nT at the
 * origin; tail: Bx = 1 nT just above the sheet) and has its own 3 x 3 box
 * harmonic shield (ARC, ATAIL2, ATAIL3).
 */
#include <math.h>

#include "tsyganenko_t96_internal.h"

/* The warped geometry at one point, shared by the three sources. */
struct warp {
	double cpss, spss;      /* cos, sin of the local (hinged) tilt */
	double dpsrr;           /* d(spss)/dr / (r cpss) term of the Jacobian */
	double rps;             /* far-tail sheet shift (Re) */
	double warp;            /* Y warping of the tail sheet (Re) */
	double xs, zs, zsww;    /* warped x, z (with / without the Y warp) */
	double dxs[3], dzs[3];  /* gradients of xs and zs (zs with the Y warp) */
	double dzetas, ddzetas[3]; /* tail sheet: sqrt(zs^2 + D^2) and its gradient */
};

static void warp_geometry(double sps, const double r[3], struct warp *w)
{
	const struct umb__t96_coeffs *k = &umb__t96_k;
	double rh = k->tailrc96_rh[0], dr = k->tailrc96_dr[0], g = k->tailrc96_g[0];
	double dr2 = dr * dr;
	double c11 = sqrt((1.0 + rh) * (1.0 + rh) + dr2), c12 = sqrt((1.0 - rh) * (1.0 - rh) + dr2);
	double c1 = c11 - c12;
	double x = r[0], y = r[1], z = r[2];
	double rr = sqrt(x * x + y * y + z * z);
	double sq1 = sqrt((rr + rh) * (rr + rh) + dr2), sq2 = sqrt((rr - rh) * (rr - rh) + dr2);
	double c = sq1 - sq2;
	double cs = (rr + rh) / sq1 - (rr - rh) / sq2;   /* dc/dr */
	w->rps = 0.5 * (c11 + c12) * sps;
	w->spss = sps / c1 / rr * c;
	w->cpss = sqrt(1.0 - w->spss * w->spss);
	w->dpsrr = sps / (rr * rr) * (cs * rr - c) / sqrt((rr * c1) * (rr * c1) - (c * sps) * (c * sps));

	double y4 = y * y * y * y;
	double wfac = y / (y4 + 1e4);
	w->warp = g * sps * wfac * y * y * y;
	double dwarp_dy = g * sps * 4e4 * y * wfac * wfac;
	w->xs = x * w->cpss - z * w->spss;
	w->zsww = z * w->cpss + x * w->spss;
	w->zs = w->zsww + w->warp;
	w->dxs[0] = w->cpss - x * w->zsww * w->dpsrr;
	w->dxs[1] = -y * w->zsww * w->dpsrr;
	w->dxs[2] = -w->spss - z * w->zsww * w->dpsrr;
	w->dzs[0] = w->spss + x * w->xs * w->dpsrr;
	w->dzs[1] = w->xs * y * w->dpsrr + dwarp_dy;
	w->dzs[2] = w->cpss + w->xs * z * w->dpsrr;

	double d = k->tailrc96_d0[0] + k->tailrc96_deltady[0] * (y / 20.0) * (y / 20.0);
	double dd_dy = k->tailrc96_deltady[0] * y * 0.005;
	w->dzetas = sqrt(w->zs * w->zs + d * d);
	w->ddzetas[0] = w->zs * w->dzs[0] / w->dzetas;
	w->ddzetas[1] = (w->zs * w->dzs[1] + d * dd_dy) / w->dzetas;
	w->ddzetas[2] = w->zs * w->dzs[2] / w->dzetas;
}

/* Sum of nterm disk terms f_i A(beta_i) mapped through the warping.
 * xc: the warped x of the sheet centre (xs - shift); dzetas, ddz: the spread
 * height and its gradient; zdp: the warped z entering the Jacobian terms. */
static void disk_sheet(const struct warp *w, const double r[3], double xc, double dzetas,
		       const double ddz[3], double zdp, int nterm, const double *f,
		       const double *beta, double b[3])
{
	double x = r[0], y = r[1], z = r[2];
	double rhos = sqrt(xc * xc + y * y), drho[3];
	if (rhos < 1e-5) {
		drho[0] = 0.0;
		drho[1] = y >= 0 ? 1.0 : -1.0;
		drho[2] = 0.0;
	} else {
		drho[0] = xc * w->dxs[0] / rhos;
		drho[1] = (xc * w->dxs[1] + y) / rhos;
		drho[2] = xc * w->dxs[2] / rhos;
	}
	b[0] = b[1] = b[2] = 0.0;
	for (int i = 0; i < nterm; i++) {
		double bi = beta[i];
		double zb = dzetas + bi;
		double s1 = sqrt(zb * zb + (rhos + bi) * (rhos + bi));
		double s2 = sqrt(zb * zb + (rhos - bi) * (rhos - bi));
		double ds1[3], ds2[3];
		for (int c = 0; c < 3; c++) {
			ds1[c] = zb / s1 * ddz[c] + (rhos + bi) / s1 * drho[c];
			ds2[c] = zb / s2 * ddz[c] + (rhos - bi) / s2 * drho[c];
		}
		double prod = s1 * s2, sum = s1 + s2, sum2 = sum * sum;
		double fac1 = sqrt(sum2 - 4.0 * bi * bi);
		double as = fac1 / (prod * sum2);
		double term1 = 1.0 / (prod * sum * fac1);
		double fac2 = as / sum2;
		double das_ds1 = term1 - fac2 / s1 * (s2 * s2 + s1 * (3.0 * s1 + 4.0 * s2));
		double das_ds2 = term1 - fac2 / s2 * (s1 * s1 + s2 * (3.0 * s2 + 4.0 * s1));
		double das[3];
		for (int c = 0; c < 3; c++)
			das[c] = das_ds1 * ds1[c] + das_ds2 * ds2[c];
		double q = 2.0 * as + y * das[1];
		b[0] += f[i] * (q * w->spss - xc * das[2] + as * w->dpsrr * (y * y * w->cpss + z * zdp));
		b[1] -= f[i] * y * (as * w->dpsrr * w->xs + das[2] * w->cpss + das[0] * w->spss);
		b[2] += f[i] * (q * w->cpss + xc * das[0] - as * w->dpsrr * (x * zdp + y * y * w->spss));
	}
}

/* Ring current: unwarped in Y, thickness D0 + DELTADX fdx(x) (DELTADX = 0 in
 * T96_01: symmetric). */
static void ring_current(const struct warp *w, const double r[3], double b[3])
{
	const struct umb__t96_coeffs *k = &umb__t96_k;
	double zs = w->zsww;
	double dzsy = w->xs * r[1] * w->dpsrr;   /* no Y warp for the ring current */
	double xxd = r[0] - k->ringcurr96_xd[0], xl = k->ringcurr96_xldx[0];
	double sq = sqrt(xxd * xxd + xl * xl);
	double fdx = 0.5 * (1.0 + xxd / sq);
	double dddx = k->ringcurr96_deltadx[0] * 0.5 * xl * xl / (sq * sq * sq);
	double d = k->ringcurr96_d0[0] + k->ringcurr96_deltadx[0] * fdx;
	double dzetas = sqrt(zs * zs + d * d), ddz[3];
	ddz[0] = (zs * w->dzs[0] + d * dddx) / dzetas;
	ddz[1] = zs * dzsy / dzetas;
	ddz[2] = zs * w->dzs[2] / dzetas;
	disk_sheet(w, r, w->xs, dzetas, ddz, zs, 2, k->ringcurr96_f, k->ringcurr96_beta, b);
}

/* Near-tail mode: 4 disk terms centred at XSHIFT, warped in Y. */
static void tail_disk(const struct warp *w, const double r[3], double b[3])
{
	const struct umb__t96_coeffs *k = &umb__t96_k;
	disk_sheet(w, r, w->xs - k->taildisk_xshift[0], w->dzetas, w->ddzetas, w->zsww, 4,
		   k->taildisk_f, k->taildisk_beta, b);
}

/* One sheet of the 1987 long tail model at height zeta above it: the three
 * radial modes' contributions to Bx / zeta (s[0..2]) and to Bz (g[0..2]). */
static void tail87_sheet(double zeta, double x, double s[3], double g[3])
{
	const struct umb__t96_coeffs *k = &umb__t96_k;
	double dd = k->tail87_dd[0], xn = k->tail87_xn[0];
	double xnx = xn - x, xc1 = x - k->tail87_x1[0], xc2 = x - k->tail87_x2[0];
	double xnr = k->tail87_xnr[0];
	double b2 = zeta * zeta + dd * dd, bb = sqrt(b2);
	double xa1 = xc1 * xc1 + b2, xa2 = 1.0 / (xc2 * xc2 + b2);
	double f = b2 - xc2 * xc2;
	double ln1 = log(k->tail87_xn21[0] / (xnx * xnx + b2));
	double ln2 = ln1 + k->tail87_adln[0];
	double s0 = (atan(xnx / bb) + k->tail87_hpi[0]) / bb;
	s[0] = s0;
	s[1] = (0.5 * ln1 + xc1 * s0) / xa1;
	s[2] = (xc2 * xa2 * ln2 - xnr - f * xa2 * s0) * xa2;
	g[0] = -0.5 * ln1;
	g[1] = (b2 * s0 - 0.5 * xc1 * ln1) / xa1;
	g[2] = ((0.5 * f * ln2 + 2.0 * s0 * b2 * xc2) * xa2 + xc2 * xnr) * xa2;
}

/* Far-tail mode: main sheet at z = RPS - WARP and image sheets at z = +-RT
 * with weight -1/2 (the closure currents); By = 0. */
static void tail87(const struct warp *w, const double r[3], double b[3])
{
	const struct umb__t96_coeffs *k = &umb__t96_k;
	double z = r[2], rt = k->tail87_rt[0];
	double zeta[3] = { z - w->rps + w->warp, z - rt, z + rt };
	double wt[3] = { 1.0, -0.5, -0.5 };
	double amp[3] = { k->tail87_b0[0], k->tail87_b1[0], k->tail87_b2[0] };
	b[0] = b[1] = b[2] = 0.0;
	for (int j = 0; j < 3; j++) {
		double s[3], g[3];
		tail87_sheet(zeta[j], r[0], s, g);
		for (int m = 0; m < 3; m++) {
			b[0] += wt[j] * amp[m] * zeta[j] * s[m];
			b[2] += wt[j] * amp[m] * g[m];
		}
	}
}

void umb__t96_tail_ring(double sps, const double r[3], double b_rc[3], double b_t2[3],
			double b_t3[3])
{
	const struct umb__t96_coeffs *k = &umb__t96_k;
	struct warp w;
	warp_geometry(sps, r, &w);
	double cps = sqrt(1.0 - sps * sps), sh[3], h[3];

	umb__t96_box_shield(k->tailrc96_arc, 3, sps, cps, r, sh);
	ring_current(&w, r, h);
	for (int i = 0; i < 3; i++)
		b_rc[i] = sh[i] + h[i];

	umb__t96_box_shield(k->tailrc96_atail2, 3, sps, cps, r, sh);
	tail_disk(&w, r, h);
	for (int i = 0; i < 3; i++)
		b_t2[i] = sh[i] + h[i];

	umb__t96_box_shield(k->tailrc96_atail3, 3, sps, cps, r, sh);
	tail87(&w, r, h);
	for (int i = 0; i < 3; i++)
		b_t3[i] = sh[i] + h[i];
}
