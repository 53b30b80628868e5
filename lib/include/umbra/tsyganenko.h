/* Umbra: Tsyganenko external magnetospheric field models in GSM.
 *
 * T89c (Tsyganenko 1989, Planet. Space Sci. 37, 5-20, "A magnetospheric
 * magnetic field model with a warped tail current sheet", with the 1992 "c"
 * parameter set: ISEE-1/2 data added and the two tilt-dependent tail modes
 * A16, A17).  Seven parameter sets for the Kp bins 0,0+ | 1-,1,1+ | ... |
 * 5-,5,5+ | >= 6-; the coefficients are embedded from
 * data/magnetic/tsyganenko/t89c_coefficients.txt (a test compares every
 * number).  The field is the sum of
 *   - a ring current (axisymmetric, in the solar-magnetic frame, following
 *     the warped sheet),
 *   - a tail current sheet (two modes plus two modes scaled by tilt^2),
 *     warped in Y and hinged at the distance RC along the Sun-Earth line,
 *     thickening with |Y| and towards the Earth,
 *   - the closure currents of the tail on the magnetopause (two images at
 *     z = +-RT, symmetric and antisymmetric in the tilt),
 *   - a Chapman-Ferraro + Birkeland term: ten exponentials exp(x/DX) times
 *     low polynomials, each a divergence-free vector field.
 * The model is the EXTERNAL field only: add the internal field (IGRF) for
 * the total.  Valid to about 70 Re on the night side, inside the
 * magnetopause; the model has no magnetopause of its own (values outside
 * are the analytic continuation, not the solar wind).
 *
 * Frame: geocentric solar magnetospheric (GSM): X towards the Sun, Z the
 * projection of the northern dipole axis on the plane normal to X, Y = Z x X.
 * The dipole tilt PS is the angle of the northern dipole axis from GSM Z,
 * positive when the northern magnetic pole leans towards the Sun
 * (sin PS = m_north . X).  umb_gsm_dcm_ge builds the GEO -> GSM rotation from
 * the IGRF degree-1 dipole axis and the Sun direction.  Positions in Earth
 * radii of 6371.2 km (the IGRF reference radius, as in Tsyganenko's codes).
 *
 * Pure functions: no allocation, no state, thread-safe.  The original codes
 * are single precision; this one is double throughout (the published
 * single-precision test values agree to about 1e-6 relative).
 */
#ifndef UMBRA_TSYGANENKO_H
#define UMBRA_TSYGANENKO_H

#include "umbra/frames.h"
#include "umbra/igrf.h"
#include "umbra/status.h"
#include "umbra/time.h"

#ifdef __cplusplus
extern "C" {
#endif

#define UMB_TSY_RE_KM 6371.2        /* Earth radius of the model's positions (km) */
#define UMB_T89_NPARAM 30
#define UMB_T89_NLEVEL 7            /* IOPT 1..7 */
#define UMB_TSY_KP_MAX 9.0
/* Closer than this to the Earth's centre (Re) the model is refused (its
 * terms are regular there, but the field is meaningless inside the Earth). */
#define UMB_TSY_R_MIN_RE 1.0

/* T89c parameter table: a[iopt - 1][i - 1] = A(i) of the paper's notation. */
extern const double umb_t89_param[UMB_T89_NLEVEL][UMB_T89_NPARAM];

/* The Kp bin of T89c: 1 for Kp in [0, 0.5) (0, 0+), 2 for [0.5, 1.5)
 * (1-, 1, 1+), ..., 6 for [4.5, 5.5), 7 from 5.5 (6- and above) up to 9.
 * kp: the planetary index as a real number (thirds: 1- = 0.667, 1+ = 1.333).
 * Returns UMB_ERR_RANGE for Kp outside [0, 9] or NaN; *iopt untouched then. */
enum umb_status umb_t89_iopt_from_kp(double kp, int *iopt, struct umb_err *err);

/* Kp (in thirds, 0 .. 9) of a 3-hourly ap: the entry of the standard
 * Kp -> ap table (Bartels 1957; 0o=0, 0+=2, 1-=3, 1o=4, ... 9-=300, 9o=400)
 * whose ap is nearest (ap values of the space-weather files are those
 * entries exactly).  Returns UMB_ERR_RANGE for ap < 0, > 400 or NaN. */
enum umb_status umb_tsy_kp_from_ap(double ap, double *kp, struct umb_err *err);

/* T89c external field.
 * iopt: Kp bin 1..7 (umb_t89_iopt_from_kp).
 * tilt_rad: dipole tilt PS (rad), |PS| <= pi/2.
 * r_gsm_re: position in GSM (Earth radii of UMB_TSY_RE_KM).
 * b_gsm_nT: external field in GSM (nT).
 * Returns UMB_ERR_RANGE (iopt outside 1..7, |tilt| > pi/2, r < UMB_TSY_R_MIN_RE),
 * UMB_ERR_INVALID (NaN/inf input); b_gsm_nT untouched on failure. */
enum umb_status umb_t89_field(int iopt, double tilt_rad, const double r_gsm_re[3],
			      double b_gsm_nT[3], struct umb_err *err);

/* ---- T96_01 (Tsyganenko 1995, JGR 100, 5599; Tsyganenko & Stern 1996, JGR
 * 101, 27187; Tsyganenko 1996, ESA SP-389): data-based model with a
 * realistic magnetopause (pressure-scaled), ring current, two tail modes,
 * Region 1 and 2 Birkeland currents and the penetrated IMF.  Coefficients
 * embedded from data/magnetic/tsyganenko/t96_01_coefficients.txt (a test
 * compares every number).  External field only; outside the magnetopause
 * the returned field is the model's IMF minus the model's 1980 dipole (so
 * that the total there is the IMF). */

/* Validity ranges stated by the model's author (T96_01 release notes: "the
 * parameter values should remain within"): the model is linear in these and
 * unreliable beyond; umb_t96_check_input refuses values outside. */
#define UMB_T96_PDYN_MIN_NPA 0.5
#define UMB_T96_PDYN_MAX_NPA 10.0
#define UMB_T96_DST_MIN_NT (-100.0)
#define UMB_T96_DST_MAX_NT 20.0
#define UMB_T96_IMF_MAX_NT 10.0     /* |By|, |Bz| */

struct umb_t96_input {
	double pdyn_nPa;        /* solar-wind dynamic pressure (nPa) */
	double dst_nT;          /* Dst index (nT) */
	double by_imf_nT;       /* IMF By, GSM (nT) */
	double bz_imf_nT;       /* IMF Bz, GSM (nT) */
};

/* UMB_ERR_RANGE naming the quantity and the range when an input is outside
 * the validity ranges above, UMB_ERR_INVALID for NaN/inf. */
enum umb_status umb_t96_check_input(const struct umb_t96_input *in, struct umb_err *err);

/* T96_01 external field in GSM (nT) at r_gsm_re (Re of UMB_TSY_RE_KM) for the
 * dipole tilt tilt_rad (|PS| <= pi/2).  Accepts any Pdyn > 0 (the validity
 * check is umb_t96_check_input's).  Returns UMB_ERR_RANGE (Pdyn <= 0, tilt,
 * r < UMB_TSY_R_MIN_RE), UMB_ERR_INVALID (NaN/inf, NULL); b_gsm_nT untouched
 * on failure.  No allocation, thread-safe. */
enum umb_status umb_t96_field(const struct umb_t96_input *in, double tilt_rad,
			      const double r_gsm_re[3], double b_gsm_nT[3], struct umb_err *err);

/* The magnetopause coordinate sigma of T96 at r_gsm_re for Pdyn (nPa):
 * UMB_T96_SIGMA_MP on the model boundary; below UMB_T96_SIGMA_MP -
 * UMB_T96_SIGMA_LAYER the full model, above + LAYER the outside (IMF) field,
 * blended linearly in between. */
#define UMB_T96_SIGMA_MP 1.08
#define UMB_T96_SIGMA_LAYER 0.005
double umb_t96_sigma(double pdyn_nPa, const double r_gsm_re[3]);

/* GEO (Earth-fixed) -> GSM rotation: v_gsm = dcm_ge v_geo.
 * north_axis_e: unit-free vector along the NORTHERN dipole axis in Earth-fixed
 *   axes (minus the IGRF dipole moment direction, e.g. -axis_e of
 *   umb_igrf_dipole).
 * sun_e: Earth-fixed vector from the Earth's centre towards the Sun (any length).
 * dcm_ge: the rotation; tilt_rad (may be NULL): the dipole tilt PS (rad).
 * Returns UMB_ERR_INVALID for a zero or non-finite vector or the dipole axis
 * parallel to the Sun line; outputs untouched on failure. */
enum umb_status umb_gsm_dcm_ge(const double north_axis_e[3], const double sun_e[3],
			       double dcm_ge[3][3], double *tilt_rad, struct umb_err *err);

/* GEO -> GSE rotation: v_gse = dcm_se v_geo.  GSE: X towards the Sun, Z the
 * ecliptic north pole (projected normal to X), Y = Z x X.
 * ecl_pole_e: Earth-fixed vector along the ecliptic north pole; sun_e as above.
 * Errors as umb_gsm_dcm_ge. */
enum umb_status umb_gse_dcm_ge(const double ecl_pole_e[3], const double sun_e[3],
			       double dcm_se[3][3], struct umb_err *err);

/* GEO -> GSM rotation at an epoch: the northern dipole axis of the IGRF
 * degree-1 coefficients of `year`, the Sun of umb_sun_pos_gcrf (Meeus ch. 25,
 * ~0.01 deg) and the Earth's rotation dcm_ei = W R3(ERA) rc2i (frames module).
 * igrf: loaded IGRF model.  year: decimal year for the dipole (as umb_igrf_*).
 * t: the epoch.  rc2i: celestial-to-intermediate matrix of t (umb_frames_c2i,
 *   or a recent cached one: it changes by ~1e-9 rad per minute).
 * eop: may be NULL.  dcm_ge, tilt_rad (may be NULL): as umb_gsm_dcm_ge.
 * Returns the IGRF's UMB_ERR_RANGE for a year outside the model; outputs
 * untouched on failure. */
enum umb_status umb_gsm_dcm_at(const struct umb_igrf *igrf, double year, const struct umb_time *t,
			       const double rc2i[3][3], const struct umb_eop *eop,
			       double dcm_ge[3][3], double *tilt_rad, struct umb_err *err);

#ifdef __cplusplus
}
#endif

#endif
