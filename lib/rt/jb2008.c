/* Umbra: Jacchia-Bowman 2008 thermospheric density (umbra/jb2008.h).
 *
 * The model, from its published description:
 *  - Tc, the global nighttime minimum exospheric temperature, from the solar
 *    indices F10, S10, M10, Y10 and their 81-day means (Bowman et al. 2008,
 *    AIAA 2008-6438, the Tc equation with the F10B/S10B blend);
 *  - the diurnal/latitude structure of Jacchia (1970): Tl = Tc (1 + R D(eta,
 *    theta, tau)), plus the geomagnetic dTc (Dst-driven) and the local-time /
 *    latitude / height correction of Bowman et al. (2006, JB2006, "dTc" of
 *    its section on the temperature corrections), which JB2008 keeps;
 *  - the Jacchia (1971) / CIRA-72 temperature profile: Tx(T_inf) at 125 km,
 *    the 90-125 km polynomial from 183 K at 90 km, the arctangent profile
 *    above 125 km;
 *  - the CIRA-72 "integration form": mixed barometric integration from
 *    rho = 3.46e-6 kg/m^3 at 90 km to 105 km with the CIRA-72 mean molecular
 *    mass, dissociation of O2 at 105 km, then diffusive equilibrium of N2, O2,
 *    O, Ar, He (thermal diffusion factor -0.38) and H (Jacchia 1971: number
 *    density at 500 km from T_inf); the integrals of g/T by Gauss-Legendre
 *    panels equally spaced in ln z (see GL_STEP);
 *  - the JB2008 semiannual density term log10 rho += F(z) G(t) with the
 *    81-day-mean solar blends of the paper, the Jacchia (1970)
 *    seasonal-latitudinal term of the lower thermosphere (up to +-45 % near
 *    112 km) and the high-altitude (> 1000 km) density correction of JB2008.
 * No code of the distributed model was used; the checks against the model's
 * published outputs are in tests/test-jb2008.c and docs/validation.md.
 */
#include <math.h>
#include <stddef.h>

#include <erfa.h>

#include "umbra/jb2008.h"

#define PI 3.14159265358979323846

enum { N2, O2, O1, AR, HE, H1, NSPEC };

/* Molecular masses (kg/kmol) and thermal diffusion factors (CIRA-72). */
static const double mol_mass[NSPEC] = { 28.0134, 31.9988, 15.9994, 39.9480, 4.0026, 1.00797 };
static const double thermal_diff[NSPEC] = { 0, 0, 0, 0, -0.38, 0 };
/* Volume fractions at 90 km of N2, O2, Ar, He (CIRA-72, argon as the
 * JB2008 reference code: 9.340e-3, not Jacchia's 9.343e-3, which made the
 * density 4.4e-6 high at 91 km, where argon carries 1.3 % of the mass). */
static const double frac90_n2 = 0.78110, frac90_o2 = 0.20955, frac90_ar = 9.3400e-3, frac90_he = 1.289e-5;
#define M_SEA_LEVEL 28.960          /* kg/kmol */
#define R_GAS 8314.32               /* J/(kmol K) */
#define AVOGADRO 6.02257e26         /* 1/kmol */
#define RHO_90_KG_M3 3.46e-6        /* CIRA-72 boundary at 90 km */
#define T_90_K 183.0
/* Largest ln(z1/z0) of one 8-point Gauss-Legendre panel.  SET's code uses
 * five-point Newton-Cotes panels of 0.01 (90-105 km), 0.025 (to 500 km) and
 * 0.075 in ln z (~280 evaluations at 400 km); 0.3 with the split at 125 km
 * gives the same densities within 2.6e-8 over 90-2500 km (the Newton-Cotes
 * panels' own error at the 125 km seam of the profile), 5x faster. */
#define GL_STEP 0.3

/* Local-time / latitude correction of the exospheric temperature (JB2006
 * dTc): two fitted polynomial sets in x = local solar time / 24 h,
 * c = cos(latitude), f = (F10 - 100) / 100 and a height variable; the lower
 * set (120-240 km) c_lo, the upper set (240-800 km) c_hi, joined by cubics. */
static const double c_hi[19] = {
	-0.457512297e+01, -0.512114909e+01, -0.693003609e+02, 0.203716701e+03, 0.703316291e+03,
	-0.194349234e+04, 0.110651308e+04, -0.174378996e+03, 0.188594601e+04, -0.709371517e+04,
	0.922454523e+04, -0.384508073e+04, -0.645841789e+01, 0.409703319e+02, -0.482006560e+03,
	0.181870931e+04, -0.237389204e+04, 0.996703815e+03, 0.361416936e+02,
};
static const double c_lo[23] = {
	-0.155986211e+02, -0.512114909e+01, -0.693003609e+02, 0.203716701e+03, 0.703316291e+03,
	-0.194349234e+04, 0.110651308e+04, -0.220835117e+03, 0.143256989e+04, -0.318481844e+04,
	0.328981513e+04, -0.135332119e+04, 0.199956489e+02, -0.127093998e+02, 0.212825156e+02,
	-0.275555432e+01, 0.110234982e+02, 0.148881951e+03, -0.751640284e+03, 0.637876542e+03,
	0.127093998e+02, -0.212825156e+02, 0.275555432e+01,
};

/* Terms of the upper set without the height: p0 (constant in h) and the
 * slope dp/dh, where the set is p0 + h * slope with h = z / 100 km. */
static void hi_terms(double x, double c, double f, double *p0, double *slope)
{
	const double *b = c_hi;
	double fx = b[1] + x * (b[2] + x * (b[3] + x * (b[4] + x * (b[5] + x * b[6]))));
	double cx = x * (b[7] + x * (b[8] + x * (b[9] + x * (b[10] + x * b[11]))));
	*p0 = b[0] + f * fx + c * cx + b[18] * c;
	*slope = c * (b[12] + x * (b[13] + x * (b[14] + x * (b[15] + x * (b[16] + x * b[17])))));
}

/* Lower set: value at 200 km (v200) and slope per h = (z - 200) / 50 km. */
static void lo_terms(double x, double c, double f, double *v200, double *slope)
{
	const double *a = c_lo;
	double fx = a[1] + x * (a[2] + x * (a[3] + x * (a[4] + x * (a[5] + x * a[6]))));
	double cx = x * (a[7] + x * (a[8] + x * (a[9] + x * (a[10] + x * a[11]))));
	*slope = a[0] + f * fx + c * cx + a[12] * c + f * c * (a[13] + x * (a[14] + x * a[15]));
	*v200 = a[16] + c * x * (a[17] + x * (a[18] + x * a[19])) + f * c * (a[20] + x * (a[21] + x * a[22]));
}

static double local_dtc_K(double f10, double lst_h, double lat_rad, double z_km)
{
	if (z_km < 120.0 || z_km > 800.0)
		return 0.0;
	double x = lst_h / 24.0, c = cos(lat_rad), f = (f10 - 100.0) / 100.0;
	if (z_km <= 240.0) {
		double v200, s;
		lo_terms(x, c, f, &v200, &s);
		if (z_km <= 200.0) {
			/* rises from 0 (and zero slope) at 120 km to v200 */
			double zp = (z_km - 120.0) / 80.0;
			double cc = 3.0 * v200 - s, dd = v200 - cc;
			return zp * zp * (cc + dd * zp);
		}
		return v200 + s * (z_km - 200.0) / 50.0;
	}
	double p0, s;
	hi_terms(x, c, f, &p0, &s);
	if (z_km <= 300.0) {
		double v200, sl;
		lo_terms(x, c, f, &v200, &sl);
		double aa = v200 + sl * 0.8;    /* lower set at 240 km */
		double bb = sl;
		double v300 = p0 + 3.0 * s;     /* upper set at 300 km */
		double cc = 3.0 * v300 - s - 3.0 * aa - 2.0 * bb;
		double dd = v300 - aa - bb - cc;
		double zp = (z_km - 240.0) / 60.0;
		return aa + zp * (bb + zp * (cc + zp * dd));
	}
	if (z_km <= 600.0)
		return p0 + s * z_km / 100.0;
	/* falls from the upper set at 600 km to 0 with zero slope at 800 km */
	double aa = p0 + 6.0 * s, bb = s;
	double cc = -(3.0 * aa + 4.0 * bb) / 4.0, dd = (aa + bb) / 4.0;
	double zp = (z_km - 600.0) / 100.0;
	return aa + zp * (bb + zp * (cc + zp * dd));
}

/* Jacchia (1971) temperature profile for one exospheric temperature. */
struct profile {
	double tx, gx;      /* temperature (K) and gradient (K/km) at 125 km */
	double a, b;        /* arctangent amplitude (2/pi)(T_inf - Tx), gx / a */
};

static void profile_init(struct profile *pr, double t_inf)
{
	pr->tx = 444.3807 + 0.02385 * t_inf - 392.8292 * exp(-0.0021357 * t_inf);
	pr->gx = 0.054285714 * (pr->tx - T_90_K);
	pr->a = (t_inf - pr->tx) / (PI / 2.0);
	pr->b = pr->gx / pr->a;
}

static double profile_T(const struct profile *pr, double z_km)
{
	double dz = z_km - 125.0;
	if (dz > 0.0)
		return pr->tx + pr->a * atan(pr->b * dz * (1.0 + 4.5e-6 * dz * dz * sqrt(dz)));
	return pr->tx + pr->gx * dz * (1.0 + dz * dz * (-7.3039742e-4 - 9.8204695e-6 * dz));
}

/* Mean molecular mass 90-105 km (CIRA-72 polynomial in z - 100 km). */
static double mean_mass(double z_km)
{
	static const double m[7] = { 28.15204, -8.5586e-2, 1.2840e-4, -1.0056e-5, -1.0210e-5, 1.5044e-6, 9.9826e-8 };
	double dz = z_km - 100.0, s = m[6];
	for (int i = 5; i >= 0; i--)
		s = s * dz + m[i];
	return s;
}

static double gravity_m_s2(double z_km)
{
	double q = 1.0 + z_km / 6356.766;
	return 9.80665 / (q * q);
}

/* Gauss-Legendre, 8 nodes on [-1, 1] (half of the symmetric set). */
static const double gl_x[4] = { 0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363 };
static const double gl_w[4] = { 0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763 };

static double f_int(const struct profile *pr, double z, int with_mass)
{
	return gravity_m_s2(z) * (with_mass ? mean_mass(z) : 1.0) / profile_T(pr, z);
}

/* Integral over [z0, z1] of g M / T or g / T by 8-point Gauss-Legendre on
 * panels equally spaced in ln z (ratio <= exp(step)), split at 125 km where
 * the profile changes form. */
static double integrate_gl(const struct profile *pr, double z0, double z1, double step, int with_mass)
{
	if (z0 < 125.0 && z1 > 125.0)
		return integrate_gl(pr, z0, 125.0, step, with_mass) + integrate_gl(pr, 125.0, z1, step, with_mass);
	double al = log(z1 / z0);
	int n = (int)ceil(fabs(al) / step);
	if (n < 1)
		n = 1;
	double ratio = exp(al / n), a = z0, sum = 0.0;
	for (int i = 0; i < n; i++) {
		double b = i == n - 1 ? z1 : a * ratio;
		double c = 0.5 * (a + b), h = 0.5 * (b - a), s = 0.0;
		for (int k = 0; k < 4; k++)
			s += gl_w[k] * (f_int(pr, c - h * gl_x[k], with_mass) + f_int(pr, c + h * gl_x[k], with_mass));
		sum += h * s;
		a = b;
	}
	return sum;
}

/* Day of year with fraction (1.0 = 1 January 0 h UTC) of an MJD. */
static double day_of_year(double mjd)
{
	/* civil date of the MJD's day (proleptic Gregorian, days since 1970) */
	double dday = floor(mjd);
	long z = (long)dday - 40587 + 719468;
	long era = (z >= 0 ? z : z - 146096) / 146097;
	long doe = z - era * 146097;
	long yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
	long y = yoe + era * 400;
	long doy_mar = doe - (365 * yoe + yoe / 4 - yoe / 100);  /* from 1 March */
	long mp = (5 * doy_mar + 2) / 153;
	long month = mp < 10 ? mp + 3 : mp - 9;
	if (month <= 2)
		y += 1;
	/* MJD of 1 January of year y */
	long yy = y - 1;
	long jan1 = 365 * yy + yy / 4 - yy / 100 + yy / 400 - 678576 + 1;
	return (dday - (double)jan1) + 1.0 + (mjd - dday);
}

/* Semiannual term F(z) G(t) (log10 of the density factor), JB2008. */
static double semiannual(double doy, double z_km, double f10b, double s10b, double m10b)
{
	double fs = f10b - 0.70 * s10b - 0.04 * m10b;
	double h = z_km / 1000.0;
	double fz = 0.2689 + fs * (-0.01176 + h * (0.02782 - 0.02782 * h) + 0.3470e-3 * fs * h);
	if (fz < 1e-6)
		fz = 1e-6;
	double gs = f10b - 0.75 * s10b - 0.37 * m10b;
	double tau = 2.0 * PI * (doy - 1.0) / 365.0;
	double s1 = sin(tau), c1 = cos(tau), s2 = sin(2.0 * tau), c2 = cos(2.0 * tau);
	double gt = -0.3633 + 0.08506 * s1 + 0.2401 * c1 - 0.1897 * s2 - 0.2554 * c2 +
		    gs * (-0.01790 + 0.5650e-3 * s1 - 0.6407e-3 * c1 - 0.3418e-2 * s2 - 0.1252e-2 * c2);
	return fz * gt;
}

/* Seasonal-latitudinal variation of the lower thermosphere (Jacchia 1970,
 * SAO Special Report 313; JB2006/JB2008 keep it, "convert to a CIRA70
 * model"): log10 rho += S(z) P(phi, t), S = 0.02 (z - 90) exp(-0.045 (z - 90))
 * (largest 0.163 at 112 km, 1e-5 at 400 km), P = sgn(phi) sin^2(phi)
 * sin(2 pi Phi + 1.72), Phi the fraction of the tropical year (365.2422 d)
 * since MJD 36204 (1958 January 1). */
static double seasonal_latitudinal(double mjd, double z_km, double lat_rad)
{
	double dz = z_km - 90.0;
	double phase = fmod((mjd - 36204.0) / 365.2422, 1.0);
	double s = sin(lat_rad);
	return 0.02 * dz * exp(-0.045 * dz) * (lat_rad < 0.0 ? -1.0 : 1.0) * s * s * sin(2.0 * PI * phase + 1.72);
}

/* High-altitude density factor of JB2008 (1 below 1000 km, cubic blend to the
 * linear law in z and F10B at 1500 km). */
static double high_alt_factor(double z_km, double f10b)
{
	static const double ch[4] = { 0.22, -0.20e-2, 0.115e-2, -0.211e-5 };
	if (z_km < 1000.0)
		return 1.0;
	if (z_km >= 1500.0)
		return ch[0] + ch[1] * f10b + (ch[2] + ch[3] * f10b) * z_km;
	double zeta = (z_km - 1000.0) * 0.002;
	double f1500 = ch[0] + ch[1] * f10b + (ch[2] + ch[3] * f10b) * 1500.0;
	double slope = (ch[2] + ch[3] * f10b) * 500.0;
	double c2 = 3.0 * f1500 - slope - 3.0, c3 = slope - 2.0 * f1500 + 2.0;
	return 1.0 + zeta * zeta * (c2 + c3 * zeta);
}

enum umb_status umb_jb2008_indices_check(const struct umb_jb2008_indices *ix, int *which, struct umb_err *err)
{
	if (!ix)
		return umb_err_set(err, UMB_ERR_INVALID, "jb2008: NULL indices");
	const double v[9] = { ix->f10, ix->f10b, ix->s10, ix->s10b, ix->m10, ix->m10b, ix->y10, ix->y10b, ix->dtc_K };
	static const char *const name[9] = { "F10", "F10B (81-day mean)", "S10", "S10B", "M10", "M10B",
					     "Y10", "Y10B", "dTc" };
	for (int i = 0; i < 9; i++) {
		double lo = i < 8 ? UMB_JB2008_INDEX_MIN_SFU : UMB_JB2008_DTC_MIN_K;
		double hi = i < 8 ? UMB_JB2008_INDEX_MAX_SFU : UMB_JB2008_DTC_MAX_K;
		if (!(v[i] >= lo && v[i] <= hi)) {
			if (which)
				*which = i;
			return umb_err_set(err, UMB_ERR_INVALID, "jb2008: %s = %g %s is outside JB2008's %g .. %g %s",
					   name[i], v[i], i < 8 ? "sfu" : "K", lo, hi, i < 8 ? "sfu" : "K");
		}
	}
	return UMB_OK;
}

enum umb_status umb_jb2008_eval(const struct umb_jb2008_point *p, const struct umb_jb2008_indices *ix,
				struct umb_jb2008_out *out, struct umb_err *err)
{
	if (!p || !ix || !out)
		return umb_err_set(err, UMB_ERR_INVALID, "jb2008: NULL argument");
	const double in[] = { p->mjd_utc, p->sun_ra_rad, p->sun_dec_rad, p->ra_rad, p->lat_rad, p->alt_km,
			      ix->dtc_K };
	static const char *const in_name[] = { "epoch", "Sun right ascension", "Sun declination",
					       "right ascension", "latitude", "height", "dTc" };
	for (size_t i = 0; i < sizeof in / sizeof in[0]; i++)
		if (!isfinite(in[i]))
			return umb_err_set(err, UMB_ERR_INVALID, "jb2008: %s is not finite", in_name[i]);
	enum umb_status st = umb_jb2008_indices_check(ix, NULL, err);
	if (st)
		return st;
	if (!(p->alt_km >= UMB_JB2008_ALT_MIN_KM && p->alt_km <= UMB_JB2008_ALT_MAX_KM))
		return umb_err_set(err, UMB_ERR_RANGE, "jb2008: height %g km is outside the model's %g .. %g km",
				   p->alt_km, UMB_JB2008_ALT_MIN_KM, UMB_JB2008_ALT_MAX_KM);
	if (fabs(p->lat_rad) > PI / 2.0 + 1e-12 || fabs(p->sun_dec_rad) > PI / 2.0 + 1e-12)
		return umb_err_set(err, UMB_ERR_INVALID, "jb2008: latitude or Sun declination beyond +-90 deg");

	/* Tc from the solar indices */
	double fn = pow(ix->f10b / 240.0, 0.25);
	if (fn > 1.0)
		fn = 1.0;
	double fsb = ix->f10b * fn + ix->s10b * (1.0 - fn);
	double tc = 392.4 + 3.227 * fsb + 0.298 * (ix->f10 - ix->f10b) + 2.259 * (ix->s10 - ix->s10b) +
		    0.312 * (ix->m10 - ix->m10b) + 0.178 * (ix->y10 - ix->y10b);

	/* Jacchia 1970 diurnal and latitude structure */
	double eta = 0.5 * fabs(p->lat_rad - p->sun_dec_rad);
	double theta = 0.5 * fabs(p->lat_rad + p->sun_dec_rad);
	double hour_angle = p->ra_rad - p->sun_ra_rad;
	double tau = hour_angle - 0.64577182 + 0.10471976 * sin(hour_angle + 0.75049158);
	double cm = pow(cos(eta), 2.5), sn = pow(sin(theta), 2.5);
	double dfac = sn + (cm - sn) * pow(fabs(cos(0.5 * tau)), 3.0);
	double tl = tc * (1.0 + 0.31 * dfac);
	double lst_h = fmod((hour_angle + PI) * 12.0 / PI, 24.0);
	if (lst_h < 0.0)
		lst_h += 24.0;
	double dtc_local = local_dtc_K(ix->f10, lst_h, p->lat_rad, p->alt_km);
	double t_inf = tl + ix->dtc_K + dtc_local;

	struct profile pr;
	profile_init(&pr, t_inf);
	double z = p->alt_km;

	/* barometric 90 km -> min(z, 105 km) */
	double z2 = z < 105.0 ? z : 105.0;
	double t2;
	double baro = integrate_gl(&pr, 90.0, z2, GL_STEP, 1);
	t2 = profile_T(&pr, z2);
	double m2 = mean_mass(z2);
	double rho = RHO_90_KG_M3 * m2 * T_90_K * exp(-baro * 1000.0 / R_GAS) / mean_mass(90.0) / t2;
	double nm = AVOGADRO * rho;           /* mass-weighted number, kg/kmol / m^3 */
	double ntot = nm / m2;
	double nsea = nm / M_SEA_LEVEL;
	double ln_n[NSPEC];
	ln_n[N2] = log(frac90_n2 * nsea);
	ln_n[AR] = log(frac90_ar * nsea);
	ln_n[HE] = log(frac90_he * nsea);
	ln_n[O2] = log(nsea * (1.0 + frac90_o2) - ntot);
	ln_n[O1] = log(2.0 * (ntot - nsea));
	double t_here = t2;

	if (z <= 105.0) {
		ln_n[H1] = ln_n[HE] - 25.0;
	} else {
		/* diffusion 105 km -> z; the hydrogen from 500 km */
		double z3 = z < 500.0 ? z : 500.0;
		double t3, t4;
		double i3 = integrate_gl(&pr, 105.0, z3, GL_STEP, 0);
		double z4 = z > 500.0 ? z : 500.0;
		double i4 = integrate_gl(&pr, z3, z4, GL_STEP, 0);
		t3 = profile_T(&pr, z3);
		t4 = profile_T(&pr, z4);
		double k = 1000.0 / R_GAS;
		double t500, ln_h500, i_h, t_sat;
		if (z <= 500.0) {
			t_sat = t3;
			t500 = t4;
			i_h = -i4;          /* integral 500 km -> z */
			for (int s = 0; s < H1; s++)
				ln_n[s] += -(1.0 + thermal_diff[s]) * log(t3 / t2) - k * mol_mass[s] * i3;
		} else {
			t_sat = t4;
			t500 = t3;
			i_h = i4;
			for (int s = 0; s < H1; s++)
				ln_n[s] += -(1.0 + thermal_diff[s]) * log(t4 / t2) - k * mol_mass[s] * (i3 + i4);
		}
		/* Jacchia (1971): log10 n_H(500 km) in cm^-3 as a function of the
		 * exospheric temperature (not T(500 km): with T(500) the model was
		 * 2.6e-4 .. 1e-3 high at 900-2300 km against the reference code);
		 * + 6 for m^-3 */
		double lt = log10(t_inf);
		ln_h500 = log(10.0) * (73.13 - (39.4 - 5.5 * lt) * lt + 6.0);
		ln_n[H1] = ln_h500 - (1.0 + thermal_diff[H1]) * log(t_sat / t500) - k * mol_mass[H1] * i_h;
		t_here = t_sat;
	}

	double sa = semiannual(day_of_year(p->mjd_utc), z, ix->f10b, ix->s10b, ix->m10b);
	double sl = seasonal_latitudinal(p->mjd_utc, z, p->lat_rad);
	double fex = high_alt_factor(z, ix->f10b);
	double dl = (sa + sl) * log(10.0);
	double sum = 0.0;
	for (int s = 0; s < NSPEC; s++) {
		out->n_m3[s] = exp(ln_n[s]);
		sum += exp(ln_n[s] + dl) * mol_mass[s];
	}
	out->rho_kg_m3 = sum / AVOGADRO * fex;
	out->t_exo_K = t_inf;
	out->t_K = t_here;
	out->tc_K = tc;
	out->dtc_local_K = dtc_local + 0.0; /* no -0 in the output */
	out->semiannual_log10 = sa;
	out->seasonal_lat_log10 = sl;
	out->high_alt_factor = fex;
	return UMB_OK;
}

enum umb_status umb_jb2008_point_from_vectors(double mjd_utc, const double r_sun[3], const double r[3],
					      double lat_rad, double alt_km, struct umb_jb2008_point *p,
					      struct umb_err *err)
{
	if (!r_sun || !r || !p)
		return umb_err_set(err, UMB_ERR_INVALID, "jb2008: NULL argument");
	double ns = sqrt(r_sun[0] * r_sun[0] + r_sun[1] * r_sun[1] + r_sun[2] * r_sun[2]);
	double nr = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
	if (!(ns > 0.0 && isfinite(ns) && nr > 0.0 && isfinite(nr)))
		return umb_err_set(err, UMB_ERR_INVALID, "jb2008: zero or non-finite Sun or point vector");
	if (!isfinite(mjd_utc))
		return umb_err_set(err, UMB_ERR_INVALID, "jb2008: epoch is not finite");
	/* GCRF -> mean equator and equinox of date (IAU 2006 bias-precession).
	 * The UTC MJD stands for TT: the 69 s between them move the precession
	 * by 1e-9 rad. */
	double pm[3][3], s[3], q[3];
	eraPmat06(2400000.5, mjd_utc, pm);
	for (int i = 0; i < 3; i++) {
		s[i] = pm[i][0] * r_sun[0] + pm[i][1] * r_sun[1] + pm[i][2] * r_sun[2];
		q[i] = pm[i][0] * r[0] + pm[i][1] * r[1] + pm[i][2] * r[2];
	}
	p->mjd_utc = mjd_utc;
	p->sun_ra_rad = atan2(s[1], s[0]);
	p->sun_dec_rad = asin(fmax(-1.0, fmin(1.0, s[2] / ns)));
	p->ra_rad = atan2(q[1], q[0]);
	p->lat_rad = lat_rad;
	p->alt_km = alt_km;
	return UMB_OK;
}

double umb_jb2008_auto_weight(double alt_km)
{
	double t = (alt_km - (UMB_JB2008_AUTO_SWITCH_KM - UMB_JB2008_AUTO_HALF_WIDTH_KM)) /
		   (2.0 * UMB_JB2008_AUTO_HALF_WIDTH_KM);
	if (!(t > 0.0))
		return 0.0;
	if (t >= 1.0)
		return 1.0;
	return t * t * (3.0 - 2.0 * t);
}

double umb_jb2008_auto_blend(double alt_km, double rho_msis_kg_m3, double rho_jb2008_kg_m3)
{
	double w = umb_jb2008_auto_weight(alt_km);
	if (w <= 0.0)
		return rho_msis_kg_m3;
	if (w >= 1.0)
		return rho_jb2008_kg_m3;
	if (!(rho_msis_kg_m3 > 0.0 && rho_jb2008_kg_m3 > 0.0))
		return (1.0 - w) * rho_msis_kg_m3 + w * rho_jb2008_kg_m3;
	return exp((1.0 - w) * log(rho_msis_kg_m3) + w * log(rho_jb2008_kg_m3));
}
