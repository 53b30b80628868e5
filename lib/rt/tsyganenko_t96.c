/* Tsyganenko T96_01 external field: the model assembly, its magnetopause and
 * the interconnection (penetrated IMF) field.
 *
 * References: Tsyganenko N.A. (1995) JGR 100, 5599 (magnetopause, shielding,
 * pressure scaling); Tsyganenko & Stern (1996) JGR 101, 27187 (Birkeland
 * currents); Tsyganenko (1996) ESA SP-389, 181 (the T96 parametrisation).
 *
 * Inputs: solar-wind dynamic pressure Pdyn (nPa), Dst (nT), IMF By, Bz (nT).
 * The whole inner magnetosphere is scaled self-similarly with
 * kappa = (Pdyn / 2 nPa)^0.14 (positions multiplied by kappa, the dipole's
 * shielding field by kappa^3).  Amplitudes are linear in the inputs:
 *   ring current   -A1 (0.8 Dst - 13 sqrt(Pdyn))   (the pressure-corrected Dst),
 *   tail mode 2    A2 + A3 (sqrt(Pdyn/2) - 1) + A4 (eps/eps10 - 1),
 *   tail mode 3    A5 + A6 (sqrt(Pdyn/2) - 1),
 *   Region 1       A7 + A8 (eps/eps10 - 1),   Region 2 = 20 x Region 1,
 *   interconnection A9 Bt,
 * with the IMF clock angle theta = atan2(By, Bz) in (0, 2 pi] and the
 * reconnection parameter eps = 718.5 sqrt(Pdyn) Bt sin(theta/2).
 * The magnetopause is the half-ellipsoid + cylinder of Tsyganenko (1995):
 * ellipsoidal coordinate sigma = S0 (1.08) on the boundary with
 * semi-axis AM0 = 70 Re / kappa and centre X00 = 5.48 Re / kappa; across
 * S0 +- DSIG the field blends linearly (in the total field, the dipole
 * included) into the outside field, which is the penetrated IMF
 * A9 (0, By, Bz) exp(x/20 - (ys/10)^2) minus the dipole: beyond the boundary
 * the model's TOTAL field (with its 1980 dipole) is that IMF.
 */
#include <math.h>

#include "umbra/tsyganenko.h"

#include "tsyganenko_t96_internal.h"

/* Interconnection field inside the magnetosphere for Bt = 1 nT, in axes
 * turned by the IMF clock angle (Z along the IMF's Y-Z projection): 3 x 3
 * perpendicular Cartesian harmonics. */
static void intercon(const double r[3], double b[3])
{
	const double *a = umb__t96_k.intercon_a;
	b[0] = b[1] = b[2] = 0.0;
	for (int i = 0; i < 3; i++)
		for (int k = 0; k < 3; k++) {
			double h[3];
			umb__t96_perp_harmonic(a[9 + i], a[12 + k], r, h);
			for (int c = 0; c < 3; c++)
				b[c] += a[3 * i + k] * h[c];
		}
}

/* The model's own point dipole (moment of 1980, tilt ps), GSM. */
static void model_dipole(double ps, const double r[3], double b[3])
{
	double sps = sin(ps), cps = cos(ps);
	double x2 = r[0] * r[0], y2 = r[1] * r[1], z2 = r[2] * r[2];
	double rr = sqrt(x2 + y2 + z2);
	double q = UMB__T96_DIPOLE_NT_RE3 / (rr * rr * rr * rr * rr);
	double v = 3.0 * r[2] * r[0];
	b[0] = q * ((y2 + z2 - 2.0 * x2) * sps - v * cps);
	b[1] = -3.0 * r[1] * q * (r[0] * sps + r[2] * cps);
	b[2] = q * ((x2 + y2 - 2.0 * z2) * cps - v * sps);
}

double umb_t96_sigma(double pdyn_nPa, const double r_gsm_re[3])
{
	const struct umb__t96_coeffs *k = &umb__t96_k;
	double kappa = pow(pdyn_nPa / k->t96_01_pdyn0[0], 0.14);
	double x0 = k->t96_01_x00[0] / kappa, am = k->t96_01_am0[0] / kappa;
	double rho2 = r_gsm_re[1] * r_gsm_re[1] + r_gsm_re[2] * r_gsm_re[2];
	double asq = am * am;
	double xm = am + r_gsm_re[0] - x0;
	if (xm < 0.0)
		xm = 0.0;       /* tailward of x0 - am the boundary is a cylinder */
	double axx0 = xm * xm, aro = asq + rho2;
	return sqrt((aro + axx0 + sqrt((aro + axx0) * (aro + axx0) - 4.0 * asq * axx0)) / (2.0 * asq));
}

enum umb_status umb_t96_check_input(const struct umb_t96_input *in, struct umb_err *err)
{
	if (!in)
		return umb_err_set(err, UMB_ERR_INVALID, "T96: NULL input");
	const struct { const char *name; double v, lo, hi; const char *unit; } q[4] = {
		{ "Pdyn", in->pdyn_nPa, UMB_T96_PDYN_MIN_NPA, UMB_T96_PDYN_MAX_NPA, "nPa" },
		{ "Dst", in->dst_nT, UMB_T96_DST_MIN_NT, UMB_T96_DST_MAX_NT, "nT" },
		{ "IMF By", in->by_imf_nT, -UMB_T96_IMF_MAX_NT, UMB_T96_IMF_MAX_NT, "nT" },
		{ "IMF Bz", in->bz_imf_nT, -UMB_T96_IMF_MAX_NT, UMB_T96_IMF_MAX_NT, "nT" },
	};
	for (int i = 0; i < 4; i++) {
		if (!isfinite(q[i].v))
			return umb_err_set(err, UMB_ERR_INVALID, "T96: %s is not a finite number", q[i].name);
		if (q[i].v < q[i].lo || q[i].v > q[i].hi)
			return umb_err_set(err, UMB_ERR_RANGE,
					   "T96: %s %g %s outside the model's validity range [%g, %g] %s",
					   q[i].name, q[i].v, q[i].unit, q[i].lo, q[i].hi, q[i].unit);
	}
	return UMB_OK;
}

enum umb_status umb_t96_field(const struct umb_t96_input *in, double tilt_rad,
			      const double r_gsm_re[3], double b_gsm_nT[3], struct umb_err *err)
{
	if (!in || !r_gsm_re || !b_gsm_nT)
		return umb_err_set(err, UMB_ERR_INVALID, "T96: NULL argument");
	if (!isfinite(tilt_rad) || !isfinite(r_gsm_re[0]) || !isfinite(r_gsm_re[1]) ||
	    !isfinite(r_gsm_re[2]) || !isfinite(in->pdyn_nPa) || !isfinite(in->dst_nT) ||
	    !isfinite(in->by_imf_nT) || !isfinite(in->bz_imf_nT))
		return umb_err_set(err, UMB_ERR_INVALID, "T96: non-finite input");
	if (!(in->pdyn_nPa > 0.0))
		return umb_err_set(err, UMB_ERR_RANGE, "T96: Pdyn %g nPa must be > 0", in->pdyn_nPa);
	if (fabs(tilt_rad) > 0.5 * M_PI)
		return umb_err_set(err, UMB_ERR_RANGE, "T96: dipole tilt %g rad outside [-pi/2, pi/2]",
				   tilt_rad);
	const double *r = r_gsm_re;
	double rr = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
	if (rr < UMB_TSY_R_MIN_RE)
		return umb_err_set(err, UMB_ERR_RANGE, "T96: position %g Re inside the Earth (< %g Re)",
				   rr, UMB_TSY_R_MIN_RE);

	const struct umb__t96_coeffs *k = &umb__t96_k;
	const double *a = k->t96_01_a;
	double pdyn = in->pdyn_nPa, by = in->by_imf_nT, bz = in->bz_imf_nT;
	double sps = sin(tilt_rad);
	double depr = 0.8 * in->dst_nT - 13.0 * sqrt(pdyn);
	double bt = sqrt(by * by + bz * bz), theta = 0.0;
	if (by != 0.0 || bz != 0.0) {
		theta = atan2(by, bz);
		if (theta <= 0.0)
			theta += 2.0 * M_PI;
	}
	double ct = cos(theta), st = sin(theta);
	double eps = 718.5 * sqrt(pdyn) * bt * sin(0.5 * theta);
	double facteps = eps / k->t96_01_eps10[0] - 1.0;
	double factpd = sqrt(pdyn / k->t96_01_pdyn0[0]) - 1.0;
	double rcampl = -a[0] * depr;
	double tampl2 = a[1] + a[2] * factpd + a[3] * facteps;
	double tampl3 = a[4] + a[5] * factpd;
	double b1ampl = a[6] + a[7] * facteps;
	double b2ampl = 20.0 * b1ampl;  /* Region 2 total current = 40 % of Region 1 */
	double reconn = a[8];
	double kappa = pow(pdyn / k->t96_01_pdyn0[0], 0.14), kappa3 = kappa * kappa * kappa;
	double ys = r[1] * ct - r[2] * st, zs = r[2] * ct + r[1] * st;
	double fimf = exp(r[0] / k->t96_01_delimfx[0] - (ys / k->t96_01_delimfy[0]) *
			  (ys / k->t96_01_delimfy[0]));
	double outside[3] = { 0.0, reconn * by * fimf, reconn * bz * fimf };

	double sigma = umb_t96_sigma(pdyn, r);
	double s0 = k->t96_01_s0[0], dsig = k->t96_01_dsig[0];
	double q[3];
	if (sigma >= s0 + dsig) {
		model_dipole(tilt_rad, r, q);
		for (int i = 0; i < 3; i++)
			b_gsm_nT[i] = outside[i] - q[i];
		return UMB_OK;
	}
	double rs[3] = { r[0] * kappa, r[1] * kappa, r[2] * kappa };
	double rimf_pos[3] = { rs[0], ys * kappa, zs * kappa };
	double cf[3], brc[3], bt2[3], bt3[3], r1[3], r2[3], ri[3];
	umb__t96_dipole_shield(tilt_rad, rs, cf);
	umb__t96_tail_ring(sps, rs, brc, bt2, bt3);
	umb__t96_birk1(tilt_rad, rs, r1);
	umb__t96_birk2(tilt_rad, rs, r2);
	intercon(rimf_pos, ri);
	double rimf[3] = { ri[0], ri[1] * ct + ri[2] * st, ri[2] * ct - ri[1] * st };
	double f[3];
	for (int i = 0; i < 3; i++)
		f[i] = cf[i] * kappa3 + rcampl * brc[i] + tampl2 * bt2[i] + tampl3 * bt3[i] +
		       b1ampl * r1[i] + b2ampl * r2[i] + reconn * bt * rimf[i];
	if (sigma < s0 - dsig) {
		for (int i = 0; i < 3; i++)
			b_gsm_nT[i] = f[i];
		return UMB_OK;
	}
	/* boundary layer: blend the total fields linearly in sigma */
	double fint = 0.5 * (1.0 - (sigma - s0) / dsig), fext = 0.5 * (1.0 + (sigma - s0) / dsig);
	model_dipole(tilt_rad, r, q);
	for (int i = 0; i < 3; i++)
		b_gsm_nT[i] = (f[i] + q[i]) * fint + outside[i] * fext - q[i];
	return UMB_OK;
}
