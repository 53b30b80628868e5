/* Umbra: NRLMSISE-00 empirical model of the neutral atmosphere, 0 to 1000 km.
 *
 * Picone, Hedin, Drob & Aikin (2002), "NRLMSISE-00 empirical model of the
 * atmosphere: statistical comparisons and scientific issues", JGR 107(A12),
 * 1468, doi:10.1029/2002JA009430; algorithm as in the NRL FORTRAN release
 * NRLMSISE-00.DIST17 (routines GTD7, GTD7D, GTS7, GLOBE7, GLOB7S, DENSU,
 * DENSM), coefficients embedded from data/atmosphere/nrlmsise00_coefficients.txt.
 *
 * Outputs are SI: number densities in m^-3, mass density in kg/m^3,
 * temperatures in K.  The model itself works in CGS and km; the conversion
 * is exact (x 1e6, x 1e3).
 *
 * Thread-safe: the model object holds only the switches; every evaluation
 * keeps its scratch on the stack.  No allocation.
 */
#ifndef UMBRA_NRLMSISE_H
#define UMBRA_NRLMSISE_H

#include "umbra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Switches are numbered 1..23 as in the NRL documentation (index 0 unused):
 *   1 F10.7 effect on mean       2 time independent      3 symmetrical annual
 *   4 symmetrical semiannual     5 asymmetrical annual   6 asymmetrical semiannual
 *   7 diurnal                    8 semidiurnal           9 daily Ap
 *  10 all UT/longitude effects  11 longitudinal         12 UT and mixed UT/longitude
 *  13 mixed Ap/UT/longitude     14 terdiurnal           15 departures from
 *     diffusive equilibrium     16 all TINF variations  17 all TLB variations
 *  18 all TN1 variations        19 all S variations     20 all TN2 variations
 *  21 all NLB variations        22 all TN3 variations   23 turbo scale height
 * Values: 0 off, 1 on (main effect and cross terms), 2 main effect off but
 * cross terms on.  Switch 9 is special (as in the NRL code, its value is used
 * directly as weight): 1 daily Ap (input ap), -1 the 7-element Ap history
 * (input ap_array), 0 no geomagnetic activity term; 2 is accepted and, as in
 * the NRL code, weights the daily-Ap term of the thermospheric expansions by
 * 2 and removes it from the lower-atmosphere ones (kept only for fidelity). */
#define UMB_NRLMSISE_NSWITCH 24

/* Altitude range (km): [0, 1000] valid; (1000, 2000] evaluated and flagged as
 * extrapolation; outside rejected. */
#define UMB_NRLMSISE_ALT_MAX_KM 1000.0
#define UMB_NRLMSISE_ALT_EXTRAP_KM 2000.0

/* Number of expansions of the model (GLOBE7: PT, PS, PD(1..9); GLOB7S:
 * PTL(1..4), PMA(1..10)) and most phase constants in one of them. */
#define UMB_NRLMSISE_NSET 25
#define UMB_NRLMSISE_NPHASE 14

/* Model configuration: the switches, and the cosines and sines of the phase
 * constants of the expansions (day-of-year, local-time, UT and longitude
 * phases), computed once by umb_nrlmsise_init so that an evaluation forms
 * cos(k (x - p)) by the angle-difference identity from a few sines and
 * cosines of x instead of ~110 cosines (same value to round-off, ~1e-16)
 * (caller-owned; umb_nrlmsise_init). */
struct umb_nrlmsise {
	int switches[UMB_NRLMSISE_NSWITCH]; /* as set, [0] unused */
	double sw[UMB_NRLMSISE_NSWITCH];    /* main-effect weights (TSELEC) */
	double swc[UMB_NRLMSISE_NSWITCH];   /* cross-term weights (TSELEC) */
	double phase_cs[UMB_NRLMSISE_NSET][UMB_NRLMSISE_NPHASE][2]; /* cos, sin */
};

/* One evaluation point.  Conventions of the NRL code: */
struct umb_nrlmsise_input {
	int doy;          /* day of year, 1..366 (the year is not used by the model) */
	double ut_s;      /* universal time, seconds of the day, 0..86400 */
	double alt_km;    /* geodetic altitude (km), 0..1000 (see above) */
	double lat_deg;   /* geodetic latitude (deg, north +), -90..90 */
	double lon_deg;   /* geodetic longitude (deg, east +), -360..360 */
	double lst_h;     /* local apparent solar time (h), -48..48; the NRL convention
			   * is ut_s/3600 + lon_deg/15 (umb_nrlmsise_lst_h) */
	double f107a;     /* 81-day average of F10.7 centred on the day (sfu), >= 0 */
	double f107;      /* observed F10.7 of the previous day (sfu), >= 0 */
	double ap;        /* daily magnetic index Ap, >= 0 (used when switch 9 != -1) */
	/* Ap history, used when switch 9 = -1 (each >= 0):
	 * [0] daily Ap, [1] 3-hour ap of the current time, [2] 3 h before,
	 * [3] 6 h before, [4] 9 h before, [5] mean of the eight 3-hour ap from
	 * 12 to 33 h before, [6] mean of the eight from 36 to 57 h before. */
	double ap_array[7];
};

/* Result (SI). */
struct umb_nrlmsise_output {
	double n_he_m3, n_o_m3, n_n2_m3, n_o2_m3, n_ar_m3, n_h_m3, n_n_m3;
	double n_anom_o_m3; /* anomalous (hot) oxygen, m^-3 */
	double rho_kg_m3;   /* total mass density without anomalous O (GTD7 d(6)) */
	double rho_eff_kg_m3; /* "effective" mass density including anomalous O
			       * (GTD7D d(6)), recommended for drag above ~500 km */
	double t_exo_K;     /* exospheric temperature (K) */
	double t_K;         /* temperature at the altitude (K) */
	int extrapolated;   /* 1 when 1000 < alt_km <= 2000 (outside the model's range) */
};

/* Set all 23 switches to 1 (the standard setting) and compute the phase
 * table (required before the first evaluation). */
void umb_nrlmsise_init(struct umb_nrlmsise *m);

/* Set switch k (1..23) to value (0, 1, 2; switch 9 also -1).
 * Returns UMB_ERR_INVALID (m untouched) for another k or value. */
enum umb_status umb_nrlmsise_set_switch(struct umb_nrlmsise *m, int k, int value,
					struct umb_err *err);

/* Local solar time of the NRL convention: ut_s / 3600 + lon_deg / 15 (h). */
double umb_nrlmsise_lst_h(double ut_s, double lon_deg);

/* Evaluate the model (GTD7 with the GTD7D effective density as well).
 * m: switches; in: point (see struct); out: result, untouched on failure.
 * Returns UMB_ERR_INVALID for non-finite inputs or a NULL pointer,
 * UMB_ERR_RANGE for doy, ut_s, latitude, longitude, local time, altitude
 * (< 0 or > 2000 km), F10.7 or Ap (< 0 or > 1000) out of range, naming the
 * input at fault, and for a non-finite result (none is known; checked so that
 * no NaN reaches the caller). */
enum umb_status umb_nrlmsise_eval(const struct umb_nrlmsise *m,
				  const struct umb_nrlmsise_input *in,
				  struct umb_nrlmsise_output *out, struct umb_err *err);

#ifdef __cplusplus
}
#endif

#endif
