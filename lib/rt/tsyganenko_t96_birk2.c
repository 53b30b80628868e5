/* Tsyganenko T96_01: the Region 2 Birkeland current and partial ring current
 * field (Tsyganenko & Stern 1996, JGR 101, 27187; the T96_01
 * version with a smooth field inside the current layer).
 *
 * In solar-magnetic axes the Region 2 current sheet is the surface
 * xi(x, y, z) = 0 of a stretched dipolar coordinate xi = alpha - sin^2 theta_R2
 * (alpha = (f^2 + g^2)/(f^2 + g^2 + h^2)^(3/2) of the stretched position
 * (f, g, h), the oval colatitude theta_R2 from 69 deg at noon to 63.5 deg at
 * midnight).  The field is represented by
 *   - outside the sheet (xi < 0, "outer"): three crossed-loop pairs, one
 *     equatorial loop and a four-loop system (5 amplitudes PL);
 *   - inside (xi > 0, "inner"): 5 conical harmonics, a four-loop system and
 *     two line distributions of dipoles on the z axis (8 amplitudes);
 *   - in the sheet (|xi| < DELARG): a fitted expansion in xi (Legendre-like
 *     functions of cos theta times cos/sin m phi, 3 x 80 amplitudes),
 * blended with the smooth step TKSI over DELARG1.  All pieces are scaled by
 * -0.02 (Bz = -1 nT at X = -5.3 Re) and shielded by 2 x 2 box harmonics.
 */
#include <math.h>

#include "tsyganenko_t96_internal.h"

/* The stretched dipolar coordinate of the Region 2 sheet (SM axes). */
static double r2_xi(const double r[3])
{
	const struct umb__t96_coeffs *k = &umb__t96_k;
	double x = r[0], y = r[1], z = r[2];
	double rr = sqrt(x * x + y * y + z * z);
	double xr = x / rr, yr = y / rr, zr = z / rr;
	double r0 = k->xksi_r0[0], dr = k->xksi_dr[0];
	double pr = rr < r0 ? 0.0 : sqrt((rr - r0) * (rr - r0) + dr * dr) - dr;
	double f = x + pr * (k->xksi_a11a12[0] + k->xksi_a21a22[0] * xr + k->xksi_a41a42[0] * xr * xr +
			     k->xksi_a51a52[0] * yr * yr + k->xksi_a61a62[0] * zr * zr);
	double g = y + pr * (k->xksi_b11b12[0] * yr + k->xksi_b21b22[0] * xr * yr);
	double h = z + pr * (k->xksi_c61c62[0] * zr + k->xksi_c71c72[0] * xr * zr);
	double fg2 = f * f + g * g;
	if (fg2 < 1e-5)
		return -1.0;    /* on the z axis: well outside the sheet */
	double fgh = sqrt(fg2 + h * h);
	double alpha = fg2 / (fgh * fgh * fgh);
	double theta = k->xksi_tnoon[0] + 0.5 * k->xksi_dteta[0] * (1.0 - f / sqrt(fg2));
	double st = sin(theta);
	return alpha - st * st;
}

/* Smooth step from 0 (xi <= x0 - dx) to 1 (xi >= x0 + dx), C1 at the ends. */
static double r2_step(double xi, double x0, double dx)
{
	double tdz3 = 2.0 * dx * dx * dx;
	if (xi - x0 < -dx)
		return 0.0;
	if (xi - x0 >= dx)
		return 1.0;
	if (xi < x0) {
		double br3 = (xi - x0 + dx) * (xi - x0 + dx) * (xi - x0 + dx);
		return 1.5 * br3 / (tdz3 + br3);
	}
	double br3 = (xi - x0 - dx) * (xi - x0 - dx) * (xi - x0 - dx);
	return 1.0 + 1.5 * br3 / (tdz3 - br3);
}

/* Line distribution of dipoles on the z axis: mode 0 a step in z of the
 * moment density, mode 1 a linear variation. */
static void dipole_line(double x, double y, double z, int mode, double b[3])
{
	double x2 = x * x, rho2 = x2 + y * y, r2 = rho2 + z * z;
	double r3 = r2 * sqrt(r2), rho4 = rho2 * rho2;
	if (mode == 0) {
		b[0] = z / rho4 * (r2 * (y * y - x2) - rho2 * x2) / r3;
		b[1] = -x * y * z / rho4 * (2.0 * r2 + rho2) / r3;
		b[2] = x / r3;
	} else {
		b[0] = z / rho4 * (y * y - x2);
		b[1] = -2.0 * x * y * z / rho4;
		b[2] = x / rho2;
	}
}

void umb__t96_r2_inner(const double r[3], double b[3])
{
	const struct umb__t96_coeffs *k = &umb__t96_k;
	const double *pl = k->r2inner_pl, *pn = k->r2inner_pn;
	double cb[5][3], d6[3], d7[3], d8[3];
	umb__t96_conical(r, 5, cb);
	umb__t96_four_loops(r, pn[0], pn[1], pn[2], pn[3], pn[4], pn[5], d8);
	dipole_line(r[0] - pn[6], r[1], r[2], 0, d6);
	dipole_line(r[0] - pn[7], r[1], r[2], 1, d7);
	for (int c = 0; c < 3; c++) {
		b[c] = pl[5] * d6[c] + pl[6] * d7[c] + pl[7] * d8[c];
		for (int m = 0; m < 5; m++)
			b[c] += pl[m] * cb[m][c];
	}
}

void umb__t96_r2_outer(const double r[3], double b[3])
{
	const struct umb__t96_coeffs *k = &umb__t96_k;
	const double *pl = k->r2outer_pl, *pn = k->r2outer_pn;
	double d[5][3];
	umb__t96_crossed_loops(r[0], r[1], r[2], pn[0], pn[1], pn[2], d[0]);
	umb__t96_crossed_loops(r[0], r[1], r[2], pn[3], pn[4], pn[5], d[1]);
	umb__t96_crossed_loops(r[0], r[1], r[2], pn[6], pn[7], pn[8], d[2]);
	umb__t96_circle(r[0] - pn[9], r[1], r[2], pn[10], d[3]);
	umb__t96_four_loops(r, pn[11], pn[12], pn[13], pn[14], pn[15], pn[16], d[4]);
	for (int c = 0; c < 3; c++) {
		b[c] = 0.0;
		for (int m = 0; m < 5; m++)
			b[c] += pl[m] * d[m][c];
	}
}

/* Latitude functions of the sheet expansion (odd / even in cos theta). */
static double fexp_odd(double s, double a)
{
	if (a < 0.0)
		return sqrt(-2.0 * a * umb__t96_k.fexp_e[0]) * s * exp(a * s * s);
	return s * exp(a * (s * s - 1.0));
}

static double fexp_even(double s, double a)
{
	return a <= 0.0 ? exp(a * s * s) : exp(a * (s * s - 1.0));
}

/* One component of the sheet expansion: sum over 5 latitude functions lat[j]
 * and 4 azimuthal functions az[m] of (c0 + c1 t1 + c2 t2 + c3 t3), the t's the
 * three profiles across the sheet. */
static double sheet_sum(const double *c, const double lat[5], const double az[4],
			const double t[3])
{
	double s = 0.0;
	for (int j = 0; j < 5; j++) {
		double sj = 0.0;
		for (int m = 0; m < 4; m++) {
			const double *q = c + 16 * j + 4 * m;
			sj += az[m] * (q[0] + q[1] * t[0] + q[2] * t[1] + q[3] * t[2]);
		}
		s += lat[j] * sj;
	}
	return s;
}

/* Profiles across the sheet: tanh-like, bell-shaped and a dipole-like odd
 * function of xi with the widths pn[5..7]; 3.493856 normalises the third
 * to a unit maximum (the model's constant). */
static void sheet_profiles(double xi, const double *pn, double t[3])
{
	double a = pn[5], b = pn[6], c = pn[7];
	double sb = sqrt(xi * xi + b * b), sc = sqrt(xi * xi + c * c);
	t[0] = xi / sqrt(xi * xi + a * a);
	t[1] = b * b * b / (sb * sb * sb);
	t[2] = xi / (sc * sc * sc * sc * sc) * 3.493856 * c * c * c * c;
}

void umb__t96_r2_sheet(const double r[3], double b[3])
{
	const struct umb__t96_coeffs *k = &umb__t96_k;
	double xi = r2_xi(r);
	double tx[3], ty[3], tz[3];
	sheet_profiles(xi, k->r2sheet_pnonx, tx);
	sheet_profiles(xi, k->r2sheet_pnony, ty);
	sheet_profiles(xi, k->r2sheet_pnonz, tz);
	double rho = sqrt(r[0] * r[0] + r[1] * r[1]);
	double rr = sqrt(rho * rho + r[2] * r[2]);
	double c1 = r[0] / rho, s1 = r[1] / rho;
	double s2 = 2.0 * s1 * c1, c2 = c1 * c1 - s1 * s1;
	double s3 = s2 * c1 + c2 * s1, c3 = c2 * c1 - s2 * s1;
	double s4 = s3 * c1 + c3 * s1;
	double ct = r[2] / rr;
	double cosm[4] = { 1.0, c1, c2, c3 }, sinm[4] = { s1, s2, s3, s4 };
	double lat[5];
	for (int j = 0; j < 5; j++)
		lat[j] = fexp_odd(ct, k->r2sheet_pnonx[j]);
	b[0] = sheet_sum(k->r2sheet_a, lat, cosm, tx);
	for (int j = 0; j < 5; j++)
		lat[j] = fexp_odd(ct, k->r2sheet_pnony[j]);
	b[1] = sheet_sum(k->r2sheet_b, lat, sinm, ty);
	for (int j = 0; j < 5; j++)
		lat[j] = fexp_even(ct, k->r2sheet_pnonz[j]);
	b[2] = sheet_sum(k->r2sheet_c, lat, cosm, tz);
}

/* Region 2 field without its shield, GSM in and out. */
static void r2_unshielded(double ps, const double r[3], double b[3])
{
	const struct umb__t96_coeffs *k = &umb__t96_k;
	double cps = cos(ps), sps = sin(ps);
	double rsm[3] = { r[0] * cps - r[2] * sps, r[1], r[2] * cps + r[0] * sps };
	double da = k->r2_birk_delarg[0], da1 = k->r2_birk_delarg1[0];
	double xi = r2_xi(rsm), bsm[3], b1[3], b2[3];
	double w1, w2;
	if (xi < -(da + da1)) {
		umb__t96_r2_outer(rsm, b1);
		w1 = -0.02;
		w2 = 0.0;
		b2[0] = b2[1] = b2[2] = 0.0;
	} else if (xi < -da + da1) {
		umb__t96_r2_outer(rsm, b1);
		umb__t96_r2_sheet(rsm, b2);
		w2 = -0.02 * r2_step(xi, -da, da1);
		w1 = -0.02 - w2;
	} else if (xi < da - da1) {
		umb__t96_r2_sheet(rsm, b1);
		w1 = -0.02;
		w2 = 0.0;
		b2[0] = b2[1] = b2[2] = 0.0;
	} else if (xi < da + da1) {
		umb__t96_r2_inner(rsm, b1);
		umb__t96_r2_sheet(rsm, b2);
		w1 = -0.02 * r2_step(xi, da, da1);
		w2 = -0.02 - w1;
	} else {
		umb__t96_r2_inner(rsm, b1);
		w1 = -0.02;
		w2 = 0.0;
		b2[0] = b2[1] = b2[2] = 0.0;
	}
	for (int c = 0; c < 3; c++)
		bsm[c] = b1[c] * w1 + b2[c] * w2;
	b[0] = bsm[0] * cps + bsm[2] * sps;
	b[1] = bsm[1];
	b[2] = bsm[2] * cps - bsm[0] * sps;
}

void umb__t96_birk2(double ps, const double r[3], double b[3])
{
	double sh[3];
	umb__t96_box_shield(umb__t96_k.birk2shl_a, 2, sin(ps), cos(ps), r, sh);
	r2_unshielded(ps, r, b);
	for (int c = 0; c < 3; c++)
		b[c] += sh[c];
}
