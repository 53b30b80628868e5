/* Shared internals of the spherical-harmonic gravity evaluators. */
#ifndef UMBRA_GRAVITY_INTERNAL_H
#define UMBRA_GRAVITY_INTERNAL_H

#include "umbra/gravity.h"

/* Fill columns m = 0 .. mcols (each n = m .. degree) of ws->p with the
 * fully normalised functions F_nm obeying the forward-column recursion
 *   F_mm = d_m c F_m-1,m-1,  F_m+1,m = sqrt(2m+3) t F_mm,
 *   F_nm = alpha_nm t F_n-1,m - beta_nm F_n-2,m.
 * With t = sin(lat), c = cos(lat) these are the Legendre functions
 * Pbar_nm(sin lat); with t = z/r, c = 1 they are Pines' derived functions
 * Abar_nm(u) = Pbar_nm / cos^m(lat). */
void umb_gravity_alf_columns(struct umb_gravity_workspace *ws, int degree, int mcols,
			     double t, double c);

/* Fill ws->rho[n] = q^n, n = 0 .. degree. */
void umb_gravity_powers(struct umb_gravity_workspace *ws, int degree, double q);

/* The two formulations (arguments checked by umb_gravity_sh). */
void umb_gravity_legendre_eval(const struct umb_gravity_model *model,
			       struct umb_gravity_workspace *ws, int degree, int order,
			       const double r_e[3], int with_gradient, struct umb_gravity_result *out);
void umb_gravity_pines_eval(const struct umb_gravity_model *model,
			    struct umb_gravity_workspace *ws, int degree, int order,
			    const double r_e[3], int with_gradient, struct umb_gravity_result *out);

#endif
