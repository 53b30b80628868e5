/* Tsyganenko T96_01: the Region 1 Birkeland current field (Tsyganenko &
 * Stern 1996, JGR 101, 27187; second version "BIRK1TOT_02").
 *
 * The field-aligned currents flow along a shell whose ionospheric foot is the
 * Region 1 oval (colatitude 90 - 78 deg at noon to 90 - 70 deg at midnight,
 * half-width DTET0).  The field is potential on both sides of the shell and
 * is represented separately:
 *   - poleward (high latitude): 12 point-dipole pairs inside the shell (Z and
 *     X moments, the X ones scaled by sin ps) plus a pair of crossed loops
 *     and one circular loop (26 amplitudes C1);
 *   - equatorward (plasma sheet side): 5 conical harmonics plus 9 x 4 and
 *     5 x 2 image dipoles in solar-magnetic axes (79 amplitudes C2);
 *   - across the shell: linear interpolation along the line between the two
 *     boundary points at the same distance and longitude.
 * The oval side of a point is found from the colatitude theta0 of the foot of
 * its sphero-dipolar shell, sin theta0 = sin theta / (sin^6 theta (1 - r^3) +
 * r^3)^(1/6) (theta, r in axes turned by the hinged, "space-warped" tilt of
 * the tail models; a dipole line for r >> 1, the sphere r = 1 at r = 1).  A 4 x 4
 * box-harmonic field shields it inside the magnetopause.
 */
#include <math.h>

#include "tsyganenko_t96_internal.h"

/* High-latitude representation: sum of C1_i D1_i (26 basis fields). */
static void high_latitude(const double r[3], double ps, double b[3])
{
	const struct umb__t96_coeffs *k = &umb__t96_k;
	const double *c1 = k->birk1tot_02_c1;
	double rh = k->birk1tot_02_rh[0], dr = k->birk1tot_02_dr[0], sps = sin(ps);
	b[0] = b[1] = b[2] = 0.0;
	for (int i = 0; i < 12; i++) {
		double xd0 = k->birk1tot_02_xx1[i] * k->birk1tot_02_dipx[0];
		double yd = k->birk1tot_02_yy1[i] * k->birk1tot_02_dipy[0];
		double spsas = umb__t96_hinge_sin(sps, sqrt(xd0 * xd0 + yd * yd), rh, dr);
		double cpsas = sqrt(1.0 - spsas * spsas);
		double xd = xd0 * cpsas, zd = -xd0 * spsas;
		double d1[3][3], d2[3][3] = { { 0 } };
		umb__t96_dipole_triplet(r[0] - xd, r[1] - yd, r[2] - zd, d1);
		if (fabs(yd) > 1e-10)   /* pairs symmetric in y */
			umb__t96_dipole_triplet(r[0] - xd, r[1] + yd, r[2] - zd, d2);
		for (int c = 0; c < 3; c++)
			b[c] += c1[i] * (d1[2][c] + d2[2][c]) + c1[i + 12] * (d1[0][c] + d2[0][c]) * sps;
	}
	/* crossed loops, in axes rotated by the hinged tilt at their distance */
	double xc = k->birk1tot_02_xcentre[0], rl = k->birk1tot_02_radius[0];
	double spsas = umb__t96_hinge_sin(sps, fabs(xc + rl), rh, dr);
	double cpsas = sqrt(1.0 - spsas * spsas), bl[3];
	umb__t96_crossed_loops(r[0] * cpsas - r[2] * spsas, r[1], r[0] * spsas + r[2] * cpsas, xc, rl,
			       k->birk1tot_02_tilt[0], bl);
	b[0] += c1[24] * (bl[0] * cpsas + bl[2] * spsas);
	b[1] += c1[24] * bl[1];
	b[2] += c1[24] * (-bl[0] * spsas + bl[2] * cpsas);
	/* the single loop on the night side */
	xc = k->birk1tot_02_xcentre[1];
	rl = k->birk1tot_02_radius[1];
	spsas = umb__t96_hinge_sin(sps, fabs(rl - xc), rh, dr);
	cpsas = sqrt(1.0 - spsas * spsas);
	umb__t96_circle(r[0] * cpsas - r[2] * spsas - xc, r[1], r[0] * spsas + r[2] * cpsas, rl, bl);
	b[0] += c1[25] * (bl[0] * cpsas + bl[2] * spsas);
	b[1] += c1[25] * bl[1];
	b[2] += c1[25] * (-bl[0] * spsas + bl[2] * cpsas);
}

/* SM -> GSM for a field given in SM-like axes (x, z rotated by ps). */
static void add_sm(double w, const double bsm[3], double cps, double sps, double b[3])
{
	b[0] += w * (bsm[0] * cps + bsm[2] * sps);
	b[1] += w * bsm[1];
	b[2] += w * (bsm[2] * cps - bsm[0] * sps);
}

/* Plasma-sheet-side representation: sum of C2_i D2_i (79 basis fields). */
static void low_latitude(const double r[3], double ps, double b[3])
{
	const struct umb__t96_coeffs *k = &umb__t96_k;
	const double *c2 = k->birk1tot_02_c2;
	double sps = sin(ps), cps = cos(ps);
	b[0] = b[1] = b[2] = 0.0;
	/* conical harmonics about an axis shifted by DX along SM x */
	double rc[3] = { r[0] * cps - r[2] * sps - k->birk1tot_02_dx[0], r[1],
			 r[2] * cps + r[0] * sps };
	double cb[5][3];
	umb__t96_conical(rc, 5, cb);
	for (int m = 0; m < 5; m++)
		add_sm(c2[m], cb[m], cps, sps, b);

	double xsm = r[0] * cps - r[2] * sps, zsm = r[2] * cps + r[0] * sps;
	for (int i = 0; i < 9; i++) {
		double sc = (i == 2 || i == 4 || i == 5) ? k->birk1tot_02_scalein[0]
							   : k->birk1tot_02_scaleout[0];
		double xd = k->birk1tot_02_xx2[i] * sc, yd = k->birk1tot_02_yy2[i] * sc;
		double zd = k->birk1tot_02_zz2[i];
		double d1[3][3], d2[3][3], d3[3][3], d4[3][3];
		umb__t96_dipole_triplet(xsm - xd, r[1] - yd, zsm - zd, d1);
		umb__t96_dipole_triplet(xsm - xd, r[1] + yd, zsm - zd, d2);
		umb__t96_dipole_triplet(xsm - xd, r[1] - yd, zsm + zd, d3);
		umb__t96_dipole_triplet(xsm - xd, r[1] + yd, zsm + zd, d4);
		/* symmetric combinations of the four images, for the X, Y, Z moments:
		 * untilted part (cos-like) and the part scaled by sin ps */
		static const double sym[2][3][4] = {
			{ { 1, 1, -1, -1 }, { 1, -1, -1, 1 }, { 1, 1, 1, 1 } },
			{ { 1, 1, 1, 1 }, { 1, -1, 1, -1 }, { 1, 1, -1, -1 } },
		};
		int ix = 3 * i + 5;
		for (int t = 0; t < 2; t++)
			for (int j = 0; j < 3; j++) {
				const double *g = sym[t][j];
				double v[3];
				for (int c = 0; c < 3; c++)
					v[c] = g[0] * d1[j][c] + g[1] * d2[j][c] + g[2] * d3[j][c] +
					       g[3] * d4[j][c];
				add_sm(c2[ix + j + 27 * t] * (t ? sps : 1.0), v, cps, sps, b);
			}
	}
	for (int i = 0; i < 5; i++) {
		double zd = k->birk1tot_02_zz2[i + 9];
		double d1[3][3], d2[3][3], v[3];
		umb__t96_dipole_triplet(xsm, r[1], zsm - zd, d1);
		umb__t96_dipole_triplet(xsm, r[1], zsm + zd, d2);
		int ix = 59 + 2 * i, iz = ix + 1;
		for (int c = 0; c < 3; c++)
			v[c] = d1[0][c] - d2[0][c];
		add_sm(c2[ix], v, cps, sps, b);
		for (int c = 0; c < 3; c++)
			v[c] = d1[2][c] + d2[2][c];
		add_sm(c2[iz], v, cps, sps, b);
		for (int c = 0; c < 3; c++)
			v[c] = d1[0][c] + d2[0][c];
		add_sm(c2[ix + 10] * sps, v, cps, sps, b);
		for (int c = 0; c < 3; c++)
			v[c] = d1[2][c] - d2[2][c];
		add_sm(c2[iz + 10] * sps, v, cps, sps, b);
	}
}

/* The point at distance r, longitude pas (hinged frame) on the sphero-dipolar
 * shell of footprint colatitude t0; north: the northern hemisphere's. */
static void shell_point(double r, double t0, double pas, double spsas, double cpsas, int north,
			double p[3])
{
	double r3 = r * r * r, s6 = pow(sin(t0), 6.0);
	double st = sqrt(r) / pow(r3 + 1.0 / s6 - 1.0, 1.0 / 6.0);
	double ct = sqrt(1.0 - st * st) * (north ? 1.0 : -1.0);
	double xas = r * st * cos(pas), zas = r * ct;
	p[0] = xas * cpsas + zas * spsas;
	p[1] = r * st * sin(pas);
	p[2] = -xas * spsas + zas * cpsas;
}

void umb__t96_birk1(double ps, const double r[3], double b[3])
{
	const struct umb__t96_coeffs *k = &umb__t96_k;
	const double deg = M_PI / 180.0;
	double tnoonn = (90.0 - k->birk1tot_02_xltday[0]) * deg, tnoons = M_PI - tnoonn;
	double dtetdn = (k->birk1tot_02_xltday[0] - k->birk1tot_02_xltnght[0]) * deg;
	double dtet0 = k->birk1tot_02_dtet0[0];
	double sps = sin(ps);
	double rr = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]), r3 = rr * rr * rr;
	double spsas = umb__t96_hinge_sin(sps, rr, k->birk1tot_02_rh[0], k->birk1tot_02_dr[0]);
	double cpsas = sqrt(1.0 - spsas * spsas);
	double xas = r[0] * cpsas - r[2] * spsas, zas = r[0] * spsas + r[2] * cpsas;
	double pas = (xas != 0.0 || r[1] != 0.0) ? atan2(r[1], xas) : 0.0;
	double tas = atan2(sqrt(xas * xas + r[1] * r[1]), zas), stas = sin(tas);
	double s6 = pow(stas, 6.0);
	/* colatitude of the shell's foot through this point (dipolar mapping) */
	double tet0 = asin(stas / pow(s6 * (1.0 - r3) + r3, 1.0 / 6.0));
	if (tas > 0.5 * M_PI)
		tet0 = M_PI - tet0;
	double dtet = dtetdn * sin(0.5 * pas) * sin(0.5 * pas);
	double tn = tnoonn + dtet, ts = tnoons - dtet;

	if (tet0 < tn - dtet0 || tet0 > ts + dtet0) {
		high_latitude(r, ps, b);
	} else if (tet0 > tn + dtet0 && tet0 < ts - dtet0) {
		low_latitude(r, ps, b);
	} else {
		/* inside one of the ovals: interpolate between its two edges */
		int north = tet0 <= tn + dtet0;
		double tc = north ? tn : ts, p1[3], p2[3], b1[3], b2[3];
		shell_point(rr, tc - dtet0, pas, spsas, cpsas, north, p1);
		shell_point(rr, tc + dtet0, pas, spsas, cpsas, north, p2);
		if (north) {
			high_latitude(p1, ps, b1);
			low_latitude(p2, ps, b2);
		} else {
			low_latitude(p1, ps, b1);
			high_latitude(p2, ps, b2);
		}
		double ss = 0.0, ds = 0.0;
		for (int c = 0; c < 3; c++) {
			ss += (p2[c] - p1[c]) * (p2[c] - p1[c]);
			ds += (r[c] - p1[c]) * (r[c] - p1[c]);
		}
		double frac = sqrt(ds) / sqrt(ss);
		for (int c = 0; c < 3; c++)
			b[c] = b1[c] * (1.0 - frac) + b2[c] * frac;
	}
	double sh[3];
	umb__t96_birk1_shield(ps, r, sh);
	for (int c = 0; c < 3; c++)
		b[c] += sh[c];
}

void umb__t96_birk1_shield(double ps, const double r[3], double b[3])
{
	umb__t96_box_shield(umb__t96_k.birk1shld_a, 4, sin(ps), cos(ps), r, b);
}
