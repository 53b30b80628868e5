/* Umbra: solar radiation pressure on a flat surface element (lib/rt, libm only).
 *
 * Element law of the DLR/ZARM HPS paper (Eq. 1), after Montenbruck & Gill,
 * "Satellite Orbits" (2000), Sect. 3.4: a flat element of area A with unit
 * outward normal n, lit from the unit direction u towards the Sun (body
 * frame) with cos a = u.n > 0, feels per unit solar pressure p
 *
 *     f / p = -A cos a [ (1 - c_s) u + 2 (c_s cos a + c_d / 3) n ]     (m^2)
 *
 * c_s: specular reflectivity, c_d: diffuse (Lambertian) reflectivity, the
 * rest (1 - c_s - c_d) is absorbed.  HPS writes the first term with e, the
 * unit vector of the Sun direction; with the photon travel direction
 * e_ph = -u the same law reads f/p = A cos a [(1 - c_s) e_ph - 2 (...) n].
 * The force points away from the Sun and into the surface, as it must.
 */
#ifndef UMBRA_SRP_H
#define UMBRA_SRP_H

#ifdef __cplusplus
extern "C" {
#endif

/* SRP force of one element per unit solar pressure (HPS Eq. 1).
 * u_b: unit direction towards the Sun (body frame); n_b: unit outward
 * normal (body frame); area_m2: lit area (m^2, >= 0); c_s, c_d:
 * specular and diffuse reflectivities (0..1, c_s + c_d <= 1);
 * f_m2: force divided by the pressure (m^2, body frame), set to zero when
 * the element faces away from the Sun (u.n <= 0).
 * Returns cos a = u.n (<= 0 means back-facing, no force). */
double umb_srp_element(const double u_b[3], const double n_b[3], double area_m2,
		       double c_s, double c_d, double f_m2[3]);

#ifdef __cplusplus
}
#endif

#endif
