/* Umbra: internals of the Tsyganenko T96_01 model, shared between its files
 * and with the tests (per-part reference values).  All fields are in nT for
 * positions in Re, in GSM axes unless stated; every function is pure. */
#ifndef UMBRA_TSYGANENKO_T96_INTERNAL_H
#define UMBRA_TSYGANENKO_T96_INTERNAL_H

#include "tsyganenko_t96_coeffs.h"

/* Earth's dipole moment of the model's internal point dipoles (nT Re^3, the
 * 1980 value the model was fitted with; Tsyganenko 1995). */
#define UMB__T96_DIPOLE_NT_RE3 30574.0

/* --- shielding (tsyganenko_t96_shield.c) --------------------------------- */
/* Chapman-Ferraro field of the Earth's dipole inside the T96 magnetopause:
 * 2 x 6 cylindrical harmonics (Tsyganenko 1995), tilt ps (rad). */
void umb__t96_dipole_shield(double ps, const double r[3], double b[3]);
/* Shielding of an inner source by 2 n^2 pairs of "box" (Cartesian) harmonics
 * exp(x sqrt(1/p^2 + 1/r^2)) x sin/cos(y/p) x sin/cos(z/r) (Tsyganenko 1995): a[0 .. 4n^2 - 1] amplitudes (perpendicular pair, then parallel
 * pair), then the scales P[n], R[n], Q[n], S[n]; n <= 4.  sps, cps: sin, cos
 * of the tilt. */
void umb__t96_box_shield(const double *a, int n, double sps, double cps, const double r[3],
			 double b[3]);
/* One "perpendicular" Cartesian harmonic of unit amplitude, scales p and q:
 * the gradient of exp(x sqrt(1/p^2 + 1/q^2)) cos(y/p) sin(z/q), negated. */
void umb__t96_perp_harmonic(double p, double q, const double r[3], double h[3]);
/* Bessel J0, J1 by the polynomial approximations of Abramowitz & Stegun
 * 9.4.1-9.4.6 (|error| < 5e-8, 4e-8), as the model was fitted with. */
double umb__t96_j0(double x);
double umb__t96_j1(double x);

/* --- ring current and tail (tsyganenko_t96_tail.c) ------------------------ */
/* Ring current (Bz = -1 nT at the origin) and the two tail modes (unit
 * amplitude), each with its shielding field; sps = sin(tilt). */
void umb__t96_tail_ring(double sps, const double r[3], double b_rc[3], double b_t2[3],
			double b_t3[3]);

/* --- Region 1 and Region 2 Birkeland currents (tsyganenko_t96_birk*.c) ---- */
/* Region 1 field with its shielding (Tsyganenko & Stern 1996), tilt ps. */
void umb__t96_birk1(double ps, const double r[3], double b[3]);
/* Its shielding field alone (4 x 4 box harmonics). */
void umb__t96_birk1_shield(double ps, const double r[3], double b[3]);
/* Region 2 field with its shielding, tilt ps (amplitude: Bz = -1 nT at
 * X = -5.3 Re on the Sun-Earth line, before the model's factor 20). */
void umb__t96_birk2(double ps, const double r[3], double b[3]);
/* The three Region 2 pieces in SM-like coordinates (inner space, current
 * sheet, outer space), before the -0.02 normalisation. */
void umb__t96_r2_inner(const double r[3], double b[3]);
void umb__t96_r2_sheet(const double r[3], double b[3]);
void umb__t96_r2_outer(const double r[3], double b[3]);

/* --- current loops and dipoles (tsyganenko_t96_loops.c) -------------------- */
/* Circular loop of radius rl in the z = 0 plane centred at the origin, unit
 * current in model units (complete elliptic integrals by A&S 17.3.34/36). */
void umb__t96_circle(double x, double y, double z, double rl, double b[3]);
/* Two loops of radius rl through the X axis, tilted by +-al about it, centred
 * at x = xc. */
void umb__t96_crossed_loops(double x, double y, double z, double xc, double rl, double al,
			    double b[3]);
/* Four loops symmetric about the y = 0 and z = 0 planes: the first centred at
 * (xc, yc, zc), radius rl, normal given by theta, phi. */
void umb__t96_four_loops(const double r[3], double xc, double yc, double zc, double rl,
			 double theta, double phi, double b[3]);
/* Fields of three dipoles of moment UMB__T96_DIPOLE_NT_RE3 along X, Y, Z at
 * displacement d: bd[j][i] = component i of the dipole along axis j. */
void umb__t96_dipole_triplet(double dx, double dy, double dz, double bd[3][3]);
/* Conical harmonics m = 1..nmax (Tsyganenko & Stern 1996): the gradients (sign
 * as fitted)
 * of the r-independent harmonic potentials (tan^m(theta/2) + cot^m(theta/2))
 * sin(m phi) (no radial component, |B| ~ 1/r, singular on the z axis);
 * cb[m-1] in the axes of r. */
void umb__t96_conical(const double r[3], int nmax, double cb[][3]);
/* Sine of the effective tilt of the hinged ("space-warped") geometry at
 * distance r: sps * c(r) / (r c(1)), c(r) = sqrt((r+rh)^2+dr^2) - sqrt((r-rh)^2+dr^2). */
double umb__t96_hinge_sin(double sps, double r, double rh, double dr);

#endif
