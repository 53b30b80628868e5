/* Umbra: aerodynamic force on a flat panel in free-molecular flow (lib/rt, libm only).
 *
 * Every function returns the force divided by the dynamic pressure
 * q = 1/2 rho V^2 (so in m^2) on one side of a flat panel of area A with
 * unit outward normal n, in a flow that comes *from* the unit direction u
 * (body frame: along the spacecraft velocity relative to the atmosphere;
 * molecules travel along e = -u).  gamma = u.n is the cosine of the angle
 * between the flow and the inward normal: gamma > 0 windward, < 0 leeward.
 *
 * Kinetic models (Sentman, Schaaf & Chambre) give a non-zero force on
 * leeward panels too (the thermal tail of the Maxwellian, ~ exp(-s^2
 * gamma^2)); a closed body must keep them in its sum.  The HPS form has no
 * leeward force.
 *
 * Notation, s = V / sqrt(2 k T / m) the molecular speed ratio,
 *   P = exp(-s^2 gamma^2) / s,   Z = 1 + erf(s gamma) (computed as erfc(-s gamma)).
 *
 * References:
 *   L. H. Sentman, "Free molecule flow theory and its application to the
 *   determination of aerodynamic forces", Lockheed LMSC-448514 (1961);
 *   the accommodation form of K. Moe & M. M. Moe, Planet. Space Sci. 53
 *   (2005) 793, and E. Doornbos, "Thermospheric density and wind
 *   determination from satellite dynamics", PhD thesis, TU Delft (2011), Sect. 5.
 *   S. A. Schaaf & P. L. Chambre, "Flow of rarefied gases", Princeton (1961);
 *   G. A. Bird, "Molecular gas dynamics and the direct simulation of gas
 *   flows", Oxford (1994), Sect. 7.3.
 */
#ifndef UMBRA_DRAG_H
#define UMBRA_DRAG_H

#ifdef __cplusplus
extern "C" {
#endif

/* Sentman panel: incident Maxwellian flux, diffuse re-emission whose speed
 * follows from the energy accommodation coefficient alpha:
 *   V_re / V = sqrt( (1 + alpha (4 R T_w / V^2 - 1)) / 2 ),  4 R T_w / V^2 = 2 (T_w/T) / s^2,
 *   f/q = A { (P/sqrt(pi) + gamma Z) e
 *             - [ Z / (2 s^2) + (V_re/V) (P + sqrt(pi) gamma Z) / 2 ] n }.
 * u_b, n_b: unit vectors (body frame, see above); area_m2: panel area (m^2);
 * s: speed ratio (> 0); temp_ratio: T_wall / T_freestream (>= 0);
 * alpha: energy accommodation (0..1); f_m2: force / q (m^2, body frame).
 * Returns gamma = u.n. */
double umb_drag_sentman(const double u_b[3], const double n_b[3], double area_m2,
			double s, double temp_ratio, double alpha, double f_m2[3]);

/* Schaaf & Chambre panel with normal and tangential momentum accommodation
 * sigma_n, sigma_t (0..1; diffuse re-emission at T_wall):
 *   p/q = 1/s^2 { [ (2 - sigma_n) s gamma / sqrt(pi) + sigma_n/2 sqrt(T_w/T) ] exp(-s^2 gamma^2)
 *               + [ (2 - sigma_n) (s^2 gamma^2 + 1/2)
 *                   + sigma_n/2 sqrt(pi) sqrt(T_w/T) s gamma ] Z }
 *   tau/q = sigma_t sin(a) (P/sqrt(pi) + gamma Z),
 * pressure along -n, shear along the tangential part of e.
 * Arguments as umb_drag_sentman.  Returns gamma = u.n. */
double umb_drag_schaaf_chambre(const double u_b[3], const double n_b[3], double area_m2,
			       double s, double temp_ratio, double sigma_n, double sigma_t,
			       double f_m2[3]);

/* Simple HPS form: Eq. 1 of the HPS paper (see srp.h) with drag coefficients
 * c_s, c_d and the momentum flux rho V^2 = 2 q, so
 *   f/q = -2 A gamma [ (1 - c_s) u + 2 (c_s gamma + c_d / 3) n ]  for gamma > 0, else 0.
 * (An absorbing plate face-on has C_D = 2.)  Returns gamma = u.n. */
double umb_drag_hps(const double u_b[3], const double n_b[3], double area_m2,
		    double c_s, double c_d, double f_m2[3]);

#ifdef __cplusplus
}
#endif

#endif
