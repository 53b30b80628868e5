/* HWM14 internals shared by the quiet-time model (hwm14.c) and the
 * disturbance winds with their magnetic coordinates (hwm14_dwm.c). */
#ifndef UMBRA_HWM14_INTERNAL_H
#define UMBRA_HWM14_INTERNAL_H

#include "umbra/hwm14.h"

#define HWM_L (UMB_HWM14_MAX_DEGREE + 1)

/* Latitude parts of the spherical and vector spherical harmonics at one
 * colatitude, degree n and order m < HWM_L:
 *   p[n][m]  fully normalised associated Legendre function, integral of its
 *            square over cos(theta) in -1..1 equal to 1, no Condon-Shortley
 *            phase (p[0][0] = 1/sqrt 2);
 *   v[n][m]  dp/dtheta / sqrt(n(n+1));
 *   w[n][m]  m p / (sin(theta) sqrt(n(n+1)))   (w[n][0] = 0).
 * Entries with m > n are zero; those beyond the degree/order asked for are
 * not written. */
struct hwm_vsh {
	double p[HWM_L][HWM_L], v[HWM_L][HWM_L], w[HWM_L][HWM_L];
};

/* Recursion constants of the normalised functions, by degree and order. */
struct hwm_alf_const {
	double a[HWM_L][HWM_L], b[HWM_L][HWM_L]; /* three-term recursion in n */
	double f[HWM_L][HWM_L];                  /* derivative: (n^2-m^2)(2n+1)/(2n-1), rooted */
	double mm[HWM_L];                        /* p[m][m] from p[m-1][m-1] (over sin theta) */
	double rnn1[HWM_L];                      /* 1 / sqrt(n(n+1)), 0 for n = 0 */
};

struct umb_hwm14 {
	struct umb_hwm14_data *d;
	struct hwm_alf_const alf;
	int dwm_nvsh; /* DWM07 vector-spherical-harmonic terms */
};

void hwm_alf_const_init(struct hwm_alf_const *c);
/* Fill *out at colatitude theta (rad) up to degree nmax and order mmax. */
void hwm_vsh_eval(const struct hwm_alf_const *c, int nmax, int mmax, double theta_rad,
		  struct hwm_vsh *out);

/* DWM07 load-time check (term indices within the VSH, Kp and mask tables). */
enum umb_status hwm_dwm_check(struct umb_hwm14 *m, struct umb_err *err);
/* Disturbance winds at a geodetic point, geographic north/east (m/s),
 * including the height factor. */
void hwm_dwm_geo(const struct umb_hwm14 *m, double doy, double ut_s, double alt_km,
		 double glat_deg, double glon_deg, double ap, double *mer_m_s, double *zon_m_s);

#endif
