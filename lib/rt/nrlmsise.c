/* NRLMSISE-00 neutral atmosphere (see umbra/nrlmsise.h).
 *
 * Structure follows the NRL release (Picone et al. 2002; NRLMSISE-00.DIST17):
 *   eval        = GTD7/GTD7D: thermosphere above 72.5 km, mixed lower atmosphere below
 *   thermo      = GTS7: temperature profile (Bates above za, spline below) and the
 *                 diffusive/mixed densities of each species with their corrections
 *   globe       = GLOBE7: the G(L) expansion of the upper-atmosphere parameters
 *   globe_low   = GLOB7S: the reduced expansion of the lower-atmosphere nodes
 *   dens_upper  = DENSU, dens_lower = DENSM: hydrostatic integration
 * The model's own units are kept inside (km, cm^-3, g/cm^3, CGS gravity) so the
 * coefficients are used as published; eval() converts to SI at the end.
 *
 * The NRL code shares state between its routines through COMMON blocks: the
 * Legendre functions and local-time harmonics (LPOLY), the magnetic activity
 * functions of the last GLOBE7 call (APDF, APT), the temperature nodes (MESO7)
 * and the mixed N2 density (DMIX).  Here they live in struct msis_ws, one per
 * evaluation on the caller's stack, so evaluations are independent and
 * thread-safe; the order in which the NRL code updates them is kept, because
 * GLOB7S uses the activity functions of the preceding GLOBE7 call.
 */
#include "umbra/nrlmsise.h"

#include <math.h>
#include <string.h>

#include "atmos_tables.h"

/* Model constants of the NRL code (kept at their printed precision so the
 * published test output is reproduced). */
static const double DGTR = 1.74533E-2;  /* deg -> rad */
static const double DR = 1.72142E-2;    /* day -> rad of the annual cycle (2 pi / 365) */
static const double HR = 0.2618;        /* hour -> rad of the diurnal cycle */
static const double SR = 7.2722E-5;     /* s -> rad of the diurnal cycle */
static const double RGAS = 831.4;       /* gas constant (CGS, per amu) */
static const double ZMIX = 62.5;        /* full mixing below this altitude (km) */
static const double AMU_G = 1.66E-24;   /* atomic mass unit used for the mass density (g) */

/* Species order of the NRL output array d[]: */
enum { D_HE, D_O, D_N2, D_O2, D_AR, D_RHO, D_H, D_N, D_ANOM_O, D_N_ALL };

enum { SPL_MAX = 10 };  /* most spline nodes of the model */

/* The expansions (coefficient sets) of the model, index into
 * umb_nrlmsise.phase_cs. */
enum { SET_PT, SET_PS, SET_PD, SET_PTL = SET_PD + 9, SET_PMA = SET_PTL + 4, SET_N = SET_PMA + 10 };
_Static_assert(SET_N == UMB_NRLMSISE_NSET, "expansion count");

/* Phase constants of an expansion: coefficient index and angular scale.
 * GLOBE7 (PT, PS, PD) and GLOB7S (PTL, PMA) use different ones; the
 * first four (the annual and semiannual phases) are common. */
enum { PH_D31, PH_D17, PH_D13, PH_D38, PH_N_COMMON = 4 };
enum { PH_T124 = 4, PH_T131, PH_U71, PH_U79, PH_U75, PH_U58, PH_L63, PH_L97, PH_L118, PH_L136,
       PH_N_GLOBE };
enum { PH_D81 = 4, PH_D86, PH_D84, PH_D88, PH_N_LOW };
_Static_assert(PH_N_GLOBE == UMB_NRLMSISE_NPHASE, "phase count");

/* Inverse-temperature spline over the nodes zn[0] (top) .. zn[n-1] (bottom)
 * with temperatures tn and end gradients tgn, in the normalised geopotential
 * coordinate x = zeta(z, zn[0]) / zeta(zn[n-1], zn[0]) (0 at the top, 1 at
 * the bottom). */
struct tprofile {
	int n;
	double xs[SPL_MAX], ys[SPL_MAX], y2[SPL_MAX];
	double zgdif;      /* zeta(zn[n-1], zn[0]) */
};

/* Per-evaluation workspace (the COMMON blocks of the NRL code). */
struct msis_ws {
	const struct umb_nrlmsise *m;
	const struct umb_nrlmsise_input *in;
	double gsurf;          /* surface gravity at the latitude (cm/s^2) */
	double re;             /* effective Earth radius at the latitude (km) */
	double plg[4][9];      /* associated Legendre functions P_n^m(sin lat), [m][n] */
	double ctloc, stloc, c2tloc, s2tloc, c3tloc, s3tloc; /* local-time harmonics */
	/* cos, sin of the arguments whose phase-shifted cosines the expansions
	 * use: DR doy, 2 DR doy, SR ut, DGTR lon, 2 DGTR lon (see struct
	 * umb_nrlmsise: cos(k (x - p)) = cos kx cos kp + sin kx sin kp) */
	double cd1, sd1, cd2, sd2, cut, sut, clon, slon, c2lon, s2lon;
	double dfa;            /* f107a - 150 */
	double apdf;           /* daily-Ap activity function of the last globe() call */
	double apt;            /* Ap-history activity function of the last globe() call */
	/* temperature spline nodes and end gradients: thermosphere/mesosphere (1),
	 * mesosphere/stratosphere (2), stratosphere/troposphere (3) */
	double tn1[5], tgn1[2], tn2[4], tgn2[2], tn3[5], tgn3[2];
	double dm28;           /* fully mixed N2 density at the altitude (cm^-3) */
	/* spline profiles below za for the (tinf, tlb, s) pairs met in this
	 * evaluation (the main one and the isothermal anomalous-oxygen one):
	 * dens_upper() would otherwise set up the same spline ~20 times */
	struct tprofile prof[2];
	double prof_key[2][3];
	int nprof;
};

/* Gravity and effective radius vs latitude (GLATF). */
static void lat_gravity(double lat_deg, double *g_cm_s2, double *re_km)
{
	double c2 = cos(2.0 * DGTR * lat_deg);
	*g_cm_s2 = 980.616 * (1.0 - 0.0026373 * c2);
	*re_km = 2.0 * *g_cm_s2 / (3.085462E-6 + 2.27E-9 * c2) * 1.0E-5;
}

/* Geopotential height difference of z above zl (km). */
static double zeta(const struct msis_ws *w, double z, double zl)
{
	return (z - zl) * (w->re + zl) / (w->re + z);
}

/* Chemistry/dissociation correction: exp(r / (1 + exp((alt - zh) / h1))). */
static double ccor(double alt, double r, double h1, double zh)
{
	double e = (alt - zh) / h1;
	if (e > 70.0)
		return 1.0;
	if (e < -70.0)
		return exp(r);
	return exp(r / (1.0 + exp(e)));
}

/* The same with two transition scale lengths. */
static double ccor2(double alt, double r, double h1, double zh, double h2)
{
	double e1 = (alt - zh) / h1, e2 = (alt - zh) / h2;
	if (e1 > 70.0 || e2 > 70.0)
		return 1.0;
	if (e1 < -70.0 && e2 < -70.0)
		return exp(r);
	return exp(r / (1.0 + 0.5 * (exp(e1) + exp(e2))));
}

/* Scale height (km) of mass xm (amu) at temperature temp_K and altitude alt. */
static double scale_height(const struct msis_ws *w, double alt, double xm, double temp_K)
{
	double g = w->gsurf / ((1.0 + alt / w->re) * (1.0 + alt / w->re));
	return RGAS * temp_K / (g * xm);
}

/* Turbopause correction: blend of diffusive density dd and fully mixed dm
 * (zhm transition scale length, xmm mixed and xm species molecular weight). */
static double dnet(double dd, double dm, double zhm, double xmm, double xm)
{
	double a = zhm / (xmm - xm);
	if (!(dm > 0.0 && dd > 0.0)) {
		/* as the NRL code: fall back to whichever density is non-zero */
		if (dd == 0.0 && dm == 0.0)
			dd = 1.0;
		if (dm == 0.0)
			return dd;
		if (dd == 0.0)
			return dm;
	}
	double ylog = a * log(dm / dd);
	if (ylog < -10.0)
		return dd;
	if (ylog > 10.0)
		return dm;
	return dd * pow(1.0 + exp(ylog), 1.0 / a);
}

/* Cubic spline of (x[i], y[i]), n <= 10 nodes, x ascending: second
 * derivatives y2 for end slopes yp1, ypn (>= 1e30: natural end).
 * Numerical Recipes' algorithm, as used by the NRL code. */
static void spline(const double *x, const double *y, int n, double yp1, double ypn, double *y2)
{
	double u[SPL_MAX];
	if (yp1 > 0.99E30) {
		y2[0] = 0.0;
		u[0] = 0.0;
	} else {
		y2[0] = -0.5;
		u[0] = (3.0 / (x[1] - x[0])) * ((y[1] - y[0]) / (x[1] - x[0]) - yp1);
	}
	for (int i = 1; i < n - 1; i++) {
		double sig = (x[i] - x[i - 1]) / (x[i + 1] - x[i - 1]);
		double p = sig * y2[i - 1] + 2.0;
		y2[i] = (sig - 1.0) / p;
		u[i] = (6.0 * ((y[i + 1] - y[i]) / (x[i + 1] - x[i])
			       - (y[i] - y[i - 1]) / (x[i] - x[i - 1])) / (x[i + 1] - x[i - 1])
			- sig * u[i - 1]) / p;
	}
	double qn = 0.0, un = 0.0;
	if (!(ypn > 0.99E30)) {
		qn = 0.5;
		un = (3.0 / (x[n - 1] - x[n - 2]))
		     * (ypn - (y[n - 1] - y[n - 2]) / (x[n - 1] - x[n - 2]));
	}
	y2[n - 1] = (un - qn * u[n - 2]) / (qn * y2[n - 2] + 1.0);
	for (int k = n - 2; k >= 0; k--)
		y2[k] = y2[k] * y2[k + 1] + u[k];
}

/* Spline value at xv. */
static double splint(const double *xa, const double *ya, const double *y2a, int n, double xv)
{
	int lo = 0, hi = n - 1;
	while (hi - lo > 1) {
		int k = (hi + lo) / 2;
		if (xa[k] > xv)
			hi = k;
		else
			lo = k;
	}
	double h = xa[hi] - xa[lo];
	double a = (xa[hi] - xv) / h, b = (xv - xa[lo]) / h;
	return a * ya[lo] + b * ya[hi]
	       + ((a * a * a - a) * y2a[lo] + (b * b * b - b) * y2a[hi]) * h * h / 6.0;
}

/* Integral of the spline from xa[0] to xv. */
static double splini(const double *xa, const double *ya, const double *y2a, int n, double xv)
{
	double yi = 0.0;
	for (int lo = 0, hi = 1; xv > xa[lo] && hi < n; lo++, hi++) {
		double xx = (hi < n - 1 && xv >= xa[hi]) ? xa[hi] : xv;
		double h = xa[hi] - xa[lo];
		double a = (xa[hi] - xx) / h, b = (xx - xa[lo]) / h;
		double a2 = a * a, b2 = b * b;
		yi += ((1.0 - a2) * ya[lo] / 2.0 + b2 * ya[hi] / 2.0
		       + ((-(1.0 + a2 * a2) / 4.0 + a2 / 2.0) * y2a[lo]
			  + (b2 * b2 / 4.0 - b2 / 2.0) * y2a[hi]) * h * h / 6.0) * h;
	}
	return yi;
}

static void tprofile_setup(const struct msis_ws *w, struct tprofile *p, int n,
			   const double *zn, const double *tn, const double *tgn)
{
	double z1 = zn[0], z2 = zn[n - 1], t1 = tn[0], t2 = tn[n - 1];
	double rr = (w->re + z2) / (w->re + z1);
	p->n = n;
	p->zgdif = zeta(w, z2, z1);
	for (int k = 0; k < n; k++) {
		p->xs[k] = zeta(w, zn[k], z1) / p->zgdif;
		p->ys[k] = 1.0 / tn[k];
	}
	double yd1 = -tgn[0] / (t1 * t1) * p->zgdif;
	double yd2 = -tgn[1] / (t2 * t2) * p->zgdif * rr * rr;
	spline(p->xs, p->ys, n, yd1, yd2, p->y2);
}

/* Temperature and density below 72.5 km (DENSM): integrates the
 * mesosphere/stratosphere spline (nodes 2), then the stratosphere/troposphere
 * spline (nodes 3).  d0: density at zn2[0]; xm: molecular weight (0 for the
 * temperature only).  Returns the density; *tz the temperature (K). */
static double dens_lower(const struct msis_ws *w, double alt, double d0, double xm, double *tz)
{
	const double *zn2 = umb__msis_zn2, *zn3 = umb__msis_zn3;
	double dens = d0;
	struct tprofile p;

	/* stratosphere/mesosphere */
	double z = alt > zn2[3] ? alt : zn2[3];
	tprofile_setup(w, &p, 4, zn2, w->tn2, w->tgn2);
	double x = zeta(w, z, zn2[0]) / p.zgdif;
	*tz = 1.0 / splint(p.xs, p.ys, p.y2, 4, x);
	if (xm != 0.0) {
		double glb = w->gsurf / ((1.0 + zn2[0] / w->re) * (1.0 + zn2[0] / w->re));
		double gamm = xm * glb * p.zgdif / RGAS;
		double expl = gamm * splini(p.xs, p.ys, p.y2, 4, x);
		if (expl > 50.0)
			expl = 50.0;
		dens = dens * (w->tn2[0] / *tz) * exp(-expl);
	}
	if (alt > zn3[0])
		return dens;

	/* troposphere/stratosphere */
	tprofile_setup(w, &p, 5, zn3, w->tn3, w->tgn3);
	x = zeta(w, alt, zn3[0]) / p.zgdif;
	*tz = 1.0 / splint(p.xs, p.ys, p.y2, 5, x);
	if (xm != 0.0) {
		double glb = w->gsurf / ((1.0 + zn3[0] / w->re) * (1.0 + zn3[0] / w->re));
		double gamm = xm * glb * p.zgdif / RGAS;
		double expl = gamm * splini(p.xs, p.ys, p.y2, 5, x);
		if (expl > 50.0)
			expl = 50.0;
		dens = dens * (w->tn3[0] / *tz) * exp(-expl);
	}
	return dens;
}

/* Temperature and density above 72.5 km (DENSU): Bates profile above
 * za = zn1[0], spline over the nodes 1 below, hydrostatic density with
 * thermal diffusion coefficient alpha.  dlb: density at zlb; tinf, tlb:
 * exospheric and lower-boundary temperatures; s2: Bates shape; xm: molecular
 * weight (0: temperature only).  Returns the density; *tz the temperature. */
static double dens_upper(struct msis_ws *w, double alt, double dlb, double tinf,
			 double tlb, double xm, double alpha, double *tz, double zlb,
			 double s2, const double *zn1)
{
	double za = zn1[0];
	double z = alt > za ? alt : za;
	double zg2 = zeta(w, z, zlb);
	double tt = tinf - (tinf - tlb) * exp(-s2 * zg2);   /* Bates temperature */
	struct tprofile local;
	const struct tprofile *p = NULL;
	double x = 0.0;

	*tz = tt;
	if (alt < za) {
		/* spline below za, its top node and gradient from the Bates profile
		 * (tt is the Bates temperature at za here) */
		for (int k = 0; k < w->nprof && !p; k++)
			if (w->prof_key[k][0] == tinf && w->prof_key[k][1] == tlb && w->prof_key[k][2] == s2)
				p = &w->prof[k];
		if (!p) {
			double rr = (w->re + zlb) / (w->re + za);
			double tn[5] = { tt, w->tn1[1], w->tn1[2], w->tn1[3], w->tn1[4] };
			double tgn[2] = { (tinf - tt) * s2 * rr * rr, w->tgn1[1] };
			struct tprofile *np = w->nprof < 2 ? &w->prof[w->nprof] : &local;
			tprofile_setup(w, np, 5, zn1, tn, tgn);
			if (w->nprof < 2) {
				w->prof_key[w->nprof][0] = tinf;
				w->prof_key[w->nprof][1] = tlb;
				w->prof_key[w->nprof][2] = s2;
				w->nprof++;
			}
			p = np;
		}
		double zb = alt > zn1[4] ? alt : zn1[4];
		x = zeta(w, zb, za) / p->zgdif;
		*tz = 1.0 / splint(p->xs, p->ys, p->y2, 5, x);
	}
	if (xm == 0.0)
		return *tz;

	/* density above za */
	double glb = w->gsurf / ((1.0 + zlb / w->re) * (1.0 + zlb / w->re));
	double gamma = xm * glb / (s2 * RGAS * tinf);
	double expl = exp(-s2 * gamma * zg2);
	if (expl > 50.0 || tt <= 0.0)
		expl = 50.0;
	double dens = dlb * pow(tlb / tt, 1.0 + alpha + gamma) * expl;
	if (alt >= za)
		return dens;

	/* density below za */
	glb = w->gsurf / ((1.0 + za / w->re) * (1.0 + za / w->re));
	double gamm = xm * glb * p->zgdif / RGAS;
	expl = gamm * splini(p->xs, p->ys, p->y2, 5, x);
	if (expl > 50.0 || *tz <= 0.0)
		expl = 50.0;
	return dens * pow(tt / *tz, 1.0 + alpha) * exp(-expl);
}

/* Legendre functions of sin(lat) and local-time harmonics (the LPOLY block). */
static void ws_setup_harmonics(struct msis_ws *w)
{
	double c = sin(w->in->lat_deg * DGTR), s = cos(w->in->lat_deg * DGTR);
	double c2 = c * c, c4 = c2 * c2, s2 = s * s;
	double (*plg)[9] = w->plg;
	double tloc = w->in->lst_h;

	memset(w->plg, 0, sizeof w->plg);
	plg[0][0] = 1.0;
	plg[0][1] = c;
	plg[0][2] = 0.5 * (3.0 * c2 - 1.0);
	plg[0][3] = 0.5 * (5.0 * c * c2 - 3.0 * c);
	plg[0][4] = (35.0 * c4 - 30.0 * c2 + 3.0) / 8.0;
	plg[0][5] = (63.0 * c2 * c2 * c - 70.0 * c2 * c + 15.0 * c) / 8.0;
	plg[0][6] = (11.0 * c * plg[0][5] - 5.0 * plg[0][4]) / 6.0;
	plg[1][1] = s;
	plg[1][2] = 3.0 * c * s;
	plg[1][3] = 1.5 * (5.0 * c2 - 1.0) * s;
	plg[1][4] = 2.5 * (7.0 * c2 * c - 3.0 * c) * s;
	plg[1][5] = 1.875 * (21.0 * c4 - 14.0 * c2 + 1.0) * s;
	plg[1][6] = (11.0 * c * plg[1][5] - 6.0 * plg[1][4]) / 5.0;
	plg[2][2] = 3.0 * s2;
	plg[2][3] = 15.0 * s2 * c;
	plg[2][4] = 7.5 * (7.0 * c2 - 1.0) * s2;
	plg[2][5] = 3.0 * c * plg[2][4] - 2.0 * plg[2][3];
	plg[2][6] = (11.0 * c * plg[2][5] - 7.0 * plg[2][4]) / 4.0;
	plg[2][7] = (13.0 * c * plg[2][6] - 8.0 * plg[2][5]) / 5.0;
	plg[3][3] = 15.0 * s2 * s;
	plg[3][4] = 105.0 * s2 * s * c;
	plg[3][5] = (9.0 * c * plg[3][4] - 7.0 * plg[3][3]) / 2.0;
	plg[3][6] = (11.0 * c * plg[3][5] - 8.0 * plg[3][4]) / 3.0;

	w->stloc = sin(HR * tloc);
	w->ctloc = cos(HR * tloc);
	w->s2tloc = sin(2.0 * HR * tloc);
	w->c2tloc = cos(2.0 * HR * tloc);
	w->s3tloc = sin(3.0 * HR * tloc);
	w->c3tloc = cos(3.0 * HR * tloc);
	w->dfa = w->in->f107a - 150.0;

	w->cd1 = cos(DR * w->in->doy);
	w->sd1 = sin(DR * w->in->doy);
	w->cd2 = cos(2.0 * DR * w->in->doy);
	w->sd2 = sin(2.0 * DR * w->in->doy);
	w->cut = cos(SR * w->in->ut_s);
	w->sut = sin(SR * w->in->ut_s);
	w->clon = cos(DGTR * w->in->lon_deg);
	w->slon = sin(DGTR * w->in->lon_deg);
	w->c2lon = cos(2.0 * DGTR * w->in->lon_deg);
	w->s2lon = sin(2.0 * DGTR * w->in->lon_deg);
}

/* cos(k (x - p)) from cos kx, sin kx and the tabulated cos kp, sin kp. */
static inline double cos_diff(double ckx, double skx, const double cs[2])
{
	return ckx * cs[0] + skx * cs[1];
}

/* sin(k (x - p)), likewise. */
static inline double sin_diff(double ckx, double skx, const double cs[2])
{
	return skx * cs[0] - ckx * cs[1];
}

/* Coefficients of an expansion. */
static const double *set_coeffs(int set)
{
	if (set == SET_PT)
		return umb__msis_pt;
	if (set == SET_PS)
		return umb__msis_ps;
	if (set < SET_PTL)
		return umb__msis_pd[set - SET_PD];
	if (set < SET_PMA)
		return umb__msis_ptl[set - SET_PTL];
	return umb__msis_pma[set - SET_PMA];
}

/* 3-hour magnetic activity function g0(a) (Picone et al. eq. A24d). */
static double ap_g0(double a, const double *p, double p24)
{
	return a - 4.0 + (p[25] - 1.0) * (a - 4.0 + (exp(-p24 * (a - 4.0)) - 1.0) / p24);
}

/* Weighted sum of the Ap history with decay ex per 3 hours (eq. A24a-c). */
static double ap_history_sum(double ex, const double *p, double p24, const double *ap)
{
	double sumex = 1.0 + (1.0 - pow(ex, 19.0)) / (1.0 - ex) * sqrt(ex);
	return (ap_g0(ap[1], p, p24)
		+ (ap_g0(ap[2], p, p24) * ex + ap_g0(ap[3], p, p24) * ex * ex
		   + ap_g0(ap[4], p, p24) * pow(ex, 3.0)
		   + (ap_g0(ap[5], p, p24) * pow(ex, 4.0) + ap_g0(ap[6], p, p24) * pow(ex, 12.0))
		     * (1.0 - pow(ex, 8.0)) / (1.0 - ex)))
	       / sumex;
}

/* G(L): the spherical-harmonic/temporal expansion of an upper-atmosphere
 * parameter with coefficients p[150] (GLOBE7).  Updates w->apdf / w->apt. */
static double globe(struct msis_ws *w, int set)
{
	const double *sw = w->m->sw, *swc = w->m->swc, *p = set_coeffs(set);
	const double (*ph)[2] = (const double (*)[2])w->m->phase_cs[set];
	const struct umb_nrlmsise_input *in = w->in;
	const double (*plg)[9] = (const double (*)[9])w->plg;
	double t[14] = { 0 };
	double dfa = w->dfa;

	double cd32 = cos_diff(w->cd1, w->sd1, ph[PH_D31]);
	double cd18 = cos_diff(w->cd2, w->sd2, ph[PH_D17]);
	double cd14 = cos_diff(w->cd1, w->sd1, ph[PH_D13]);
	double cd39 = cos_diff(w->cd2, w->sd2, ph[PH_D38]);

	/* F10.7 */
	double df = in->f107 - in->f107a;
	t[0] = p[19] * df * (1.0 + p[59] * dfa) + p[20] * df * df + p[21] * dfa
	       + p[29] * dfa * dfa;
	double f1 = 1.0 + (p[47] * dfa + p[19] * df + p[20] * df * df) * swc[1];
	double f2 = 1.0 + (p[49] * dfa + p[19] * df + p[20] * df * df) * swc[1];

	/* time independent */
	t[1] = (p[1] * plg[0][2] + p[2] * plg[0][4] + p[22] * plg[0][6])
	       + (p[14] * plg[0][2]) * dfa * swc[1] + p[26] * plg[0][1];
	/* symmetrical annual, semiannual; asymmetrical annual, semiannual */
	t[2] = p[18] * cd32;
	t[3] = (p[15] + p[16] * plg[0][2]) * cd18;
	t[4] = f1 * (p[9] * plg[0][1] + p[10] * plg[0][3]) * cd14;
	t[5] = p[37] * plg[0][1] * cd39;

	/* diurnal, semidiurnal, terdiurnal */
	if (sw[7] != 0.0) {
		double t71 = (p[11] * plg[1][2]) * cd14 * swc[5];
		double t72 = (p[12] * plg[1][2]) * cd14 * swc[5];
		t[6] = f2 * ((p[3] * plg[1][1] + p[4] * plg[1][3] + p[27] * plg[1][5] + t71) * w->ctloc
			     + (p[6] * plg[1][1] + p[7] * plg[1][3] + p[28] * plg[1][5] + t72) * w->stloc);
	}
	if (sw[8] != 0.0) {
		double t81 = (p[23] * plg[2][3] + p[35] * plg[2][5]) * cd14 * swc[5];
		double t82 = (p[33] * plg[2][3] + p[36] * plg[2][5]) * cd14 * swc[5];
		t[7] = f2 * ((p[5] * plg[2][2] + p[41] * plg[2][4] + t81) * w->c2tloc
			     + (p[8] * plg[2][2] + p[42] * plg[2][4] + t82) * w->s2tloc);
	}
	if (sw[14] != 0.0) {
		t[13] = f2 * ((p[39] * plg[3][3] + (p[93] * plg[3][4] + p[46] * plg[3][6]) * cd14 * swc[5]) * w->s3tloc
			      + (p[40] * plg[3][3] + (p[94] * plg[3][4] + p[48] * plg[3][6]) * cd14 * swc[5]) * w->c3tloc);
	}

	/* magnetic activity: Ap history (switch 9 = -1) or daily Ap */
	if (sw[9] == -1.0) {
		if (p[51] != 0.0) {
			double ex = exp(-10800.0 * fabs(p[51])
					/ (1.0 + p[138] * (45.0 - fabs(in->lat_deg))));
			if (ex > 0.99999)
				ex = 0.99999;
			double p24 = fabs(p[24] < 1.0E-4 ? 1.0E-4 : p[24]);
			w->apt = ap_history_sum(ex, p, p24, in->ap_array);
			t[8] = w->apt * (p[50] + p[96] * plg[0][2] + p[54] * plg[0][4]
					 + (p[125] * plg[0][1] + p[126] * plg[0][3] + p[127] * plg[0][5]) * cd14 * swc[5]
					 + (p[128] * plg[1][1] + p[129] * plg[1][3] + p[130] * plg[1][5]) * swc[7]
					   * cos_diff(w->ctloc, w->stloc, ph[PH_T131]));
		}
	} else {
		double apd = in->ap - 4.0;
		double p44 = p[43] < 0.0 ? 1.0E-5 : p[43];
		double p45 = p[44];
		w->apdf = apd + (p45 - 1.0) * (apd + (exp(-p44 * apd) - 1.0) / p44);
		if (sw[9] != 0.0)
			t[8] = w->apdf * (p[32] + p[45] * plg[0][2] + p[34] * plg[0][4]
					  + (p[100] * plg[0][1] + p[101] * plg[0][3] + p[102] * plg[0][5]) * cd14 * swc[5]
					  + (p[121] * plg[1][1] + p[122] * plg[1][3] + p[123] * plg[1][5]) * swc[7]
					    * cos_diff(w->ctloc, w->stloc, ph[PH_T124]));
	}

	if (sw[10] != 0.0) {
		double clon = w->clon, slon = w->slon;
		/* longitudinal */
		if (sw[11] != 0.0)
			t[10] = (1.0 + p[80] * dfa * swc[1])
				* ((p[64] * plg[1][2] + p[65] * plg[1][4] + p[66] * plg[1][6]
				    + p[103] * plg[1][1] + p[104] * plg[1][3] + p[105] * plg[1][5]
				    + swc[5] * (p[109] * plg[1][1] + p[110] * plg[1][3] + p[111] * plg[1][5]) * cd14) * clon
				   + (p[90] * plg[1][2] + p[91] * plg[1][4] + p[92] * plg[1][6]
				      + p[106] * plg[1][1] + p[107] * plg[1][3] + p[108] * plg[1][5]
				      + swc[5] * (p[112] * plg[1][1] + p[113] * plg[1][3] + p[114] * plg[1][5]) * cd14) * slon);
		/* UT and mixed UT/longitude */
		if (sw[12] != 0.0) {
			t[11] = (1.0 + p[95] * plg[0][1]) * (1.0 + p[81] * dfa * swc[1])
				* (1.0 + p[119] * plg[0][1] * swc[5] * cd14)
				* ((p[68] * plg[0][1] + p[69] * plg[0][3] + p[70] * plg[0][5])
				   * cos_diff(w->cut, w->sut, ph[PH_U71]));
			t[11] += swc[11] * (p[76] * plg[2][3] + p[77] * plg[2][5] + p[78] * plg[2][7])
				 * (cos_diff(w->cut, w->sut, ph[PH_U79]) * w->c2lon
				    - sin_diff(w->cut, w->sut, ph[PH_U79]) * w->s2lon)
				 * (1.0 + p[137] * dfa * swc[1]);
		}
		/* UT/longitude magnetic activity */
		if (sw[13] != 0.0) {
			if (sw[9] == -1.0) {
				if (p[51] != 0.0)
					t[12] = w->apt * swc[11] * (1.0 + p[132] * plg[0][1])
						* ((p[52] * plg[1][2] + p[98] * plg[1][4] + p[67] * plg[1][6])
						   * cos_diff(clon, slon, ph[PH_L97]))
						+ w->apt * swc[11] * swc[5]
						  * (p[133] * plg[1][1] + p[134] * plg[1][3] + p[135] * plg[1][5])
						  * cd14 * cos_diff(clon, slon, ph[PH_L136])
						+ w->apt * swc[12]
						  * (p[55] * plg[0][1] + p[56] * plg[0][3] + p[57] * plg[0][5])
						  * cos_diff(w->cut, w->sut, ph[PH_U58]);
			} else {
				t[12] = w->apdf * swc[11] * (1.0 + p[120] * plg[0][1])
					* ((p[60] * plg[1][2] + p[61] * plg[1][4] + p[62] * plg[1][6])
					   * cos_diff(clon, slon, ph[PH_L63]))
					+ w->apdf * swc[11] * swc[5]
					  * (p[115] * plg[1][1] + p[116] * plg[1][3] + p[117] * plg[1][5])
					  * cd14 * cos_diff(clon, slon, ph[PH_L118])
					+ w->apdf * swc[12]
					  * (p[83] * plg[0][1] + p[84] * plg[0][3] + p[85] * plg[0][5])
					  * cos_diff(w->cut, w->sut, ph[PH_U75]);
			}
		}
	}

	double g = p[30];
	for (int i = 0; i < 14; i++)
		g += fabs(sw[i + 1]) * t[i];
	return g;
}

/* Reduced expansion for the lower-atmosphere temperature nodes (GLOB7S),
 * coefficients p[100].  Uses the activity functions of the last globe(). */
static double globe_low(const struct msis_ws *w, int set)
{
	const double *sw = w->m->sw, *swc = w->m->swc, *p = set_coeffs(set);
	const double (*ph)[2] = (const double (*)[2])w->m->phase_cs[set];
	const double (*plg)[9] = (const double (*)[9])w->plg;
	double t[14] = { 0 };
	double dfa = w->dfa;

	double cd32 = cos_diff(w->cd1, w->sd1, ph[PH_D31]);
	double cd18 = cos_diff(w->cd2, w->sd2, ph[PH_D17]);
	double cd14 = cos_diff(w->cd1, w->sd1, ph[PH_D13]);
	double cd39 = cos_diff(w->cd2, w->sd2, ph[PH_D38]);

	t[0] = p[21] * dfa;
	t[1] = p[1] * plg[0][2] + p[2] * plg[0][4] + p[22] * plg[0][6] + p[26] * plg[0][1]
	       + p[14] * plg[0][3] + p[59] * plg[0][5];
	t[2] = (p[18] + p[47] * plg[0][2] + p[29] * plg[0][4]) * cd32;
	t[3] = (p[15] + p[16] * plg[0][2] + p[30] * plg[0][4]) * cd18;
	t[4] = (p[9] * plg[0][1] + p[10] * plg[0][3] + p[20] * plg[0][5]) * cd14;
	t[5] = (p[37] * plg[0][1]) * cd39;
	if (sw[7] != 0.0) {
		double t71 = p[11] * plg[1][2] * cd14 * swc[5];
		double t72 = p[12] * plg[1][2] * cd14 * swc[5];
		t[6] = (p[3] * plg[1][1] + p[4] * plg[1][3] + t71) * w->ctloc
		       + (p[6] * plg[1][1] + p[7] * plg[1][3] + t72) * w->stloc;
	}
	if (sw[8] != 0.0) {
		double t81 = (p[23] * plg[2][3] + p[35] * plg[2][5]) * cd14 * swc[5];
		double t82 = (p[33] * plg[2][3] + p[36] * plg[2][5]) * cd14 * swc[5];
		t[7] = (p[5] * plg[2][2] + p[41] * plg[2][4] + t81) * w->c2tloc
		       + (p[8] * plg[2][2] + p[42] * plg[2][4] + t82) * w->s2tloc;
	}
	if (sw[14] != 0.0)
		t[13] = p[39] * plg[3][3] * w->s3tloc + p[40] * plg[3][3] * w->c3tloc;
	if (sw[9] == 1.0)
		t[8] = w->apdf * (p[32] + p[45] * plg[0][2] * swc[2]);
	else if (sw[9] == -1.0)
		t[8] = p[50] * w->apt + p[96] * plg[0][2] * w->apt * swc[2];
	if (sw[10] != 0.0 && sw[11] != 0.0) {
		t[10] = (1.0 + plg[0][1] * (p[80] * swc[5] * cos_diff(w->cd1, w->sd1, ph[PH_D81])
					    + p[85] * swc[6] * cos_diff(w->cd2, w->sd2, ph[PH_D86]))
			 + p[83] * swc[3] * cos_diff(w->cd1, w->sd1, ph[PH_D84])
			 + p[87] * swc[4] * cos_diff(w->cd2, w->sd2, ph[PH_D88]))
			* ((p[64] * plg[1][2] + p[65] * plg[1][4] + p[66] * plg[1][6]
			    + p[74] * plg[1][1] + p[75] * plg[1][3] + p[76] * plg[1][5]) * w->clon
			   + (p[90] * plg[1][2] + p[91] * plg[1][4] + p[92] * plg[1][6]
			      + p[77] * plg[1][1] + p[78] * plg[1][3] + p[79] * plg[1][5]) * w->slon);
	}
	double tt = 0.0;
	for (int i = 0; i < 14; i++)
		tt += fabs(sw[i + 1]) * t[i];
	return tt;
}

/* Thermospheric part (GTS7), valid for alt >= 72.5 km: densities d[] in
 * cm^-3 (d[D_RHO] in g/cm^3), exospheric temperature and temperature at alt. */
static void thermo(struct msis_ws *w, double alt, double d[D_N_ALL], double *tinf_out,
		   double *t_out)
{
	const double *sw = w->m->sw;
	const struct umb_nrlmsise_input *in = w->in;
	const double *ptm = umb__msis_ptm, *alpha = umb__msis_alpha, *altl = umb__msis_altl;
	const double (*pd)[150] = umb__msis_pd, (*pdm)[10] = umb__msis_pdm;
	const double (*pdl)[25] = umb__msis_pdl, (*ptl)[100] = umb__msis_ptl;
	const double (*pma)[100] = umb__msis_pma;
	double zn1[5];
	double tz, z = alt;

	memcpy(zn1, umb__msis_zn1, sizeof zn1);
	zn1[0] = pdl[1][15];     /* za: joins the Bates profile and the spline */
	double za = zn1[0];

	/* exospheric temperature; its variations do not matter below za */
	double tinf = ptm[0] * umb__msis_pt[0];
	if (alt > za)
		tinf *= 1.0 + sw[16] * globe(w, SET_PT);
	/* temperature gradient at the lower boundary; variations unimportant below zn1[4] */
	double g0 = ptm[3] * umb__msis_ps[0];
	if (alt > zn1[4])
		g0 *= 1.0 + sw[19] * globe(w, SET_PS);
	double tlb = ptm[1] * (1.0 + sw[17] * globe(w, SET_PD + 3)) * pd[3][0];
	double s = g0 / (tinf - tlb);

	/* lower thermosphere temperature nodes; variations insignificant above 300 km */
	double v[5] = { 0 };
	if (alt < 300.0) {
		v[1] = sw[18] * globe_low(w, SET_PTL + 0);
		v[2] = sw[18] * globe_low(w, SET_PTL + 1);
		v[3] = sw[18] * globe_low(w, SET_PTL + 2);
		v[4] = sw[18] * sw[20] * globe_low(w, SET_PTL + 3);
		v[0] = sw[18] * sw[20] * globe_low(w, SET_PMA + 8);
	}
	w->tn1[1] = ptm[6] * ptl[0][0] / (1.0 - v[1]);
	w->tn1[2] = ptm[2] * ptl[1][0] / (1.0 - v[2]);
	w->tn1[3] = ptm[7] * ptl[2][0] / (1.0 - v[3]);
	w->tn1[4] = ptm[4] * ptl[3][0] / (1.0 - v[4]);
	w->tgn1[1] = ptm[8] * pma[8][0] * (1.0 + v[0]) * w->tn1[4] * w->tn1[4]
		     / ((ptm[4] * ptl[3][0]) * (ptm[4] * ptl[3][0]));
	w->nprof = 0;   /* the cached profiles depend on these nodes */

	double zlb = ptm[5];
	double xmm = pdm[2][4];  /* mean molecular weight of the mixed atmosphere */

	/* turbopause height variation */
	double zhf = pdl[1][24] * (1.0 + sw[5] * pdl[0][24] * sin(DGTR * in->lat_deg)
					 * cos_diff(w->cd1, w->sd1, w->m->phase_cs[SET_PT][PH_D13]));

	/* N2: diffusive density at zlb and alt, mixed density, net */
	double db28 = pdm[2][0] * exp(sw[21] * globe(w, SET_PD + 2)) * pd[2][0];
	d[D_N2] = dens_upper(w, z, db28, tinf, tlb, 28.0, alpha[2], &tz, zlb, s, zn1);
	double zh28 = pdm[2][2] * zhf;
	double zhm28 = pdm[2][3] * pdl[1][5];
	double b28 = dens_upper(w, zh28, db28, tinf, tlb, 28.0 - xmm, alpha[2] - 1.0, &tz, zlb, s, zn1);
	w->dm28 = 0.0;
	if (z <= altl[2]) {
		/* needed below 72.5 km even with switch 15 off (the NRL code then
		 * reuses a stale value) */
		w->dm28 = dens_upper(w, z, b28, tinf, tlb, xmm, alpha[2], &tz, zlb, s, zn1);
		if (sw[15] != 0.0)
			d[D_N2] = dnet(d[D_N2], w->dm28, zhm28, xmm, 28.0);
	}

	/* He */
	double db04 = pdm[0][0] * exp(sw[21] * globe(w, SET_PD + 0)) * pd[0][0];
	d[D_HE] = dens_upper(w, z, db04, tinf, tlb, 4.0, alpha[0], &tz, zlb, s, zn1);
	if (sw[15] != 0.0 && z < altl[0]) {
		double b04 = dens_upper(w, pdm[0][2], db04, tinf, tlb, 4.0 - xmm, alpha[0] - 1.0, &tz, zlb, s, zn1);
		double dm04 = dens_upper(w, z, b04, tinf, tlb, xmm, 0.0, &tz, zlb, s, zn1);
		d[D_HE] = dnet(d[D_HE], dm04, zhm28, xmm, 4.0);
		/* correction to the specified mixing ratio at the ground */
		double rl = log(b28 * pdm[0][1] / b04);
		d[D_HE] *= ccor(z, rl, pdm[0][5] * pdl[1][1], pdm[0][4] * pdl[1][0]);
	}

	/* O */
	double db16 = pdm[1][0] * exp(sw[21] * globe(w, SET_PD + 1)) * pd[1][0];
	d[D_O] = dens_upper(w, z, db16, tinf, tlb, 16.0, alpha[1], &tz, zlb, s, zn1);
	if (sw[15] != 0.0 && z <= altl[1]) {
		double b16 = dens_upper(w, pdm[1][2], db16, tinf, tlb, 16.0 - xmm, alpha[1] - 1.0, &tz, zlb, s, zn1);
		double dm16 = dens_upper(w, z, b16, tinf, tlb, xmm, 0.0, &tz, zlb, s, zn1);
		d[D_O] = dnet(d[D_O], dm16, zhm28, xmm, 16.0);
		double rl = pdm[1][1] * pdl[1][16] * (1.0 + sw[1] * pdl[0][23] * (in->f107a - 150.0));
		d[D_O] *= ccor2(z, rl, pdm[1][5] * pdl[1][3], pdm[1][4] * pdl[1][2], pdm[1][5] * pdl[1][4]);
		/* chemistry correction */
		d[D_O] *= ccor(z, pdm[1][3] * pdl[1][14], pdm[1][7] * pdl[1][13], pdm[1][6] * pdl[1][12]);
	}

	/* O2 */
	double db32 = pdm[3][0] * exp(sw[21] * globe(w, SET_PD + 4)) * pd[4][0];
	d[D_O2] = dens_upper(w, z, db32, tinf, tlb, 32.0, alpha[3], &tz, zlb, s, zn1);
	if (sw[15] != 0.0) {
		if (z <= altl[3]) {
			double b32 = dens_upper(w, pdm[3][2], db32, tinf, tlb, 32.0 - xmm, alpha[3] - 1.0, &tz, zlb, s, zn1);
			double dm32 = dens_upper(w, z, b32, tinf, tlb, xmm, 0.0, &tz, zlb, s, zn1);
			d[D_O2] = dnet(d[D_O2], dm32, zhm28, xmm, 32.0);
			double rl = log(b28 * pdm[3][1] / b32);
			d[D_O2] *= ccor(z, rl, pdm[3][5] * pdl[1][7], pdm[3][4] * pdl[1][6]);
		}
		/* general departure from diffusive equilibrium above zlb */
		double rc32 = pdm[3][3] * pdl[1][23] * (1.0 + sw[1] * pdl[0][23] * (in->f107a - 150.0));
		d[D_O2] *= ccor2(z, rc32, pdm[3][7] * pdl[1][22], pdm[3][6] * pdl[1][21], pdm[3][7] * pdl[0][22]);
	}

	/* Ar */
	double db40 = pdm[4][0] * exp(sw[21] * globe(w, SET_PD + 5)) * pd[5][0];
	d[D_AR] = dens_upper(w, z, db40, tinf, tlb, 40.0, alpha[4], &tz, zlb, s, zn1);
	if (sw[15] != 0.0 && z <= altl[4]) {
		double b40 = dens_upper(w, pdm[4][2], db40, tinf, tlb, 40.0 - xmm, alpha[4] - 1.0, &tz, zlb, s, zn1);
		double dm40 = dens_upper(w, z, b40, tinf, tlb, xmm, 0.0, &tz, zlb, s, zn1);
		d[D_AR] = dnet(d[D_AR], dm40, zhm28, xmm, 40.0);
		double rl = log(b28 * pdm[4][1] / b40);
		d[D_AR] *= ccor(z, rl, pdm[4][5] * pdl[1][9], pdm[4][4] * pdl[1][8]);
	}

	/* H */
	double db01 = pdm[5][0] * exp(sw[21] * globe(w, SET_PD + 6)) * pd[6][0];
	d[D_H] = dens_upper(w, z, db01, tinf, tlb, 1.0, alpha[6], &tz, zlb, s, zn1);
	if (sw[15] != 0.0 && z <= altl[6]) {
		double b01 = dens_upper(w, pdm[5][2], db01, tinf, tlb, 1.0 - xmm, alpha[6] - 1.0, &tz, zlb, s, zn1);
		double dm01 = dens_upper(w, z, b01, tinf, tlb, xmm, 0.0, &tz, zlb, s, zn1);
		d[D_H] = dnet(d[D_H], dm01, zhm28, xmm, 1.0);
		double rl = log(b28 * pdm[5][1] * fabs(pdl[1][17]) / b01);
		d[D_H] *= ccor(z, rl, pdm[5][5] * pdl[1][11], pdm[5][4] * pdl[1][10]);
		d[D_H] *= ccor(z, pdm[5][3] * pdl[1][20], pdm[5][7] * pdl[1][19], pdm[5][6] * pdl[1][18]);
	}

	/* N */
	double db14 = pdm[6][0] * exp(sw[21] * globe(w, SET_PD + 7)) * pd[7][0];
	d[D_N] = dens_upper(w, z, db14, tinf, tlb, 14.0, alpha[7], &tz, zlb, s, zn1);
	if (sw[15] != 0.0 && z <= altl[7]) {
		double b14 = dens_upper(w, pdm[6][2], db14, tinf, tlb, 14.0 - xmm, alpha[7] - 1.0, &tz, zlb, s, zn1);
		double dm14 = dens_upper(w, z, b14, tinf, tlb, xmm, 0.0, &tz, zlb, s, zn1);
		d[D_N] = dnet(d[D_N], dm14, zhm28, xmm, 14.0);
		double rl = log(b28 * pdm[6][1] * fabs(pdl[0][2]) / b14);
		d[D_N] *= ccor(z, rl, pdm[6][5] * pdl[0][1], pdm[6][4] * pdl[0][0]);
		d[D_N] *= ccor(z, pdm[6][3] * pdl[0][5], pdm[6][7] * pdl[0][4], pdm[6][6] * pdl[0][3]);
	}

	/* anomalous (hot) oxygen: isothermal at tho, then an exponential departure */
	double db16h = pdm[7][0] * exp(sw[21] * globe(w, SET_PD + 8)) * pd[8][0];
	double tho = pdm[7][9] * pdl[0][6];
	double dd = dens_upper(w, z, db16h, tho, tho, 16.0, alpha[8], &tz, zlb, s, zn1);
	double zsht = pdm[7][5], zmho = pdm[7][4];
	double zsho = scale_height(w, zmho, 16.0, tho);
	d[D_ANOM_O] = dd * exp(-zsht / zsho * (exp(-(z - zmho) / zsht) - 1.0));

	d[D_RHO] = AMU_G * (4.0 * d[D_HE] + 16.0 * d[D_O] + 28.0 * d[D_N2] + 32.0 * d[D_O2]
			    + 40.0 * d[D_AR] + d[D_H] + 14.0 * d[D_N]);

	*tinf_out = tinf;
	dens_upper(w, fabs(alt), 1.0, tinf, tlb, 0.0, 0.0, t_out, zlb, s, zn1);
}

/* GTD7: the whole model at in->alt_km (d[] in cm^-3, g/cm^3). */
static void gtd7(struct msis_ws *w, double d[D_N_ALL], double *tinf, double *tz)
{
	const double *sw = w->m->sw;
	const double (*pma)[100] = umb__msis_pma, *pavgm = umb__msis_pavgm;
	const double (*pdm)[10] = umb__msis_pdm;
	const double *zn2 = umb__msis_zn2, *zn3 = umb__msis_zn3;
	double alt = w->in->alt_km;
	double ds[D_N_ALL];

	/* latitude variation of gravity (none with switch 2 off) */
	lat_gravity(sw[2] == 0.0 ? 45.0 : w->in->lat_deg, &w->gsurf, &w->re);
	ws_setup_harmonics(w);

	/* thermosphere/mesosphere above zn2[0] */
	thermo(w, alt > zn2[0] ? alt : zn2[0], ds, tinf, tz);
	if (alt >= zn2[0]) {
		memcpy(d, ds, sizeof ds);
		return;
	}

	/* lower mesosphere/upper stratosphere: inverse temperature at the nodes
	 * is a linear function of the spherical harmonics */
	w->tgn2[0] = w->tgn1[1];
	w->tn2[0] = w->tn1[4];
	w->tn2[1] = pma[0][0] * pavgm[0] / (1.0 - sw[20] * globe_low(w, SET_PMA + 0));
	w->tn2[2] = pma[1][0] * pavgm[1] / (1.0 - sw[20] * globe_low(w, SET_PMA + 1));
	w->tn2[3] = pma[2][0] * pavgm[2] / (1.0 - sw[20] * sw[22] * globe_low(w, SET_PMA + 2));
	w->tgn2[1] = pavgm[8] * pma[9][0] * (1.0 + sw[20] * sw[22] * globe_low(w, SET_PMA + 9))
		     * w->tn2[3] * w->tn2[3] / ((pma[2][0] * pavgm[2]) * (pma[2][0] * pavgm[2]));
	w->tn3[0] = w->tn2[3];

	if (alt <= zn3[0]) {
		/* lower stratosphere and troposphere (the NRL code tests alt < zn3[0]
		 * here but integrates these nodes for alt <= zn3[0], reading stale
		 * nodes at exactly 32.5 km; both sides give the same value there) */
		w->tgn3[0] = w->tgn2[1];
		w->tn3[1] = pma[3][0] * pavgm[3] / (1.0 - sw[22] * globe_low(w, SET_PMA + 3));
		w->tn3[2] = pma[4][0] * pavgm[4] / (1.0 - sw[22] * globe_low(w, SET_PMA + 4));
		w->tn3[3] = pma[5][0] * pavgm[5] / (1.0 - sw[22] * globe_low(w, SET_PMA + 5));
		w->tn3[4] = pma[6][0] * pavgm[6] / (1.0 - sw[22] * globe_low(w, SET_PMA + 6));
		w->tgn3[1] = pma[7][0] * pavgm[7] * (1.0 + sw[22] * globe_low(w, SET_PMA + 7))
			     * w->tn3[4] * w->tn3[4] / ((pma[6][0] * pavgm[6]) * (pma[6][0] * pavgm[6]));
	}

	/* linear transition to full mixing below zn2[0] */
	double dmc = alt > ZMIX ? 1.0 - (zn2[0] - alt) / (zn2[0] - ZMIX) : 0.0;
	double dz28 = ds[D_N2];
	double xmm = pdm[2][4];
	double t;

	double dmr = ds[D_N2] / w->dm28 - 1.0;
	d[D_N2] = dens_lower(w, alt, w->dm28, xmm, &t) * (1.0 + dmr * dmc);
	dmr = ds[D_HE] / (dz28 * pdm[0][1]) - 1.0;
	d[D_HE] = d[D_N2] * pdm[0][1] * (1.0 + dmr * dmc);
	dmr = ds[D_O2] / (dz28 * pdm[3][1]) - 1.0;
	d[D_O2] = d[D_N2] * pdm[3][1] * (1.0 + dmr * dmc);
	dmr = ds[D_AR] / (dz28 * pdm[4][1]) - 1.0;
	d[D_AR] = d[D_N2] * pdm[4][1] * (1.0 + dmr * dmc);
	d[D_O] = d[D_H] = d[D_N] = d[D_ANOM_O] = 0.0;
	d[D_RHO] = AMU_G * (4.0 * d[D_HE] + 28.0 * d[D_N2] + 32.0 * d[D_O2] + 40.0 * d[D_AR]);

	dens_lower(w, alt, 1.0, 0.0, tz);
}

/* cos kp, sin kp of the phase constants of every expansion. */
static void phase_table(struct umb_nrlmsise *m)
{
	/* coefficient index and angular scale of each phase */
	enum { K_DR, K_2DR, K_HR, K_SR, K_DGTR };
	const double scale[] = { DR, 2.0 * DR, HR, SR, DGTR };
	static const struct { int idx, k; } globe_ph[PH_N_GLOBE] = {
		[PH_D31] = { 31, K_DR }, [PH_D17] = { 17, K_2DR }, [PH_D13] = { 13, K_DR },
		[PH_D38] = { 38, K_2DR }, [PH_T124] = { 124, K_HR }, [PH_T131] = { 131, K_HR },
		[PH_U71] = { 71, K_SR }, [PH_U79] = { 79, K_SR }, [PH_U75] = { 75, K_SR },
		[PH_U58] = { 58, K_SR }, [PH_L63] = { 63, K_DGTR }, [PH_L97] = { 97, K_DGTR },
		[PH_L118] = { 118, K_DGTR }, [PH_L136] = { 136, K_DGTR },
	};
	static const struct { int idx, k; } low_ph[PH_N_LOW] = {
		[PH_D31] = { 31, K_DR }, [PH_D17] = { 17, K_2DR }, [PH_D13] = { 13, K_DR },
		[PH_D38] = { 38, K_2DR }, [PH_D81] = { 81, K_DR }, [PH_D86] = { 86, K_2DR },
		[PH_D84] = { 84, K_DR }, [PH_D88] = { 88, K_2DR },
	};
	memset(m->phase_cs, 0, sizeof m->phase_cs);
	for (int set = 0; set < SET_N; set++) {
		const double *p = set_coeffs(set);
		int low = set >= SET_PTL, n = low ? PH_N_LOW : PH_N_GLOBE;
		for (int j = 0; j < n; j++) {
			double a = low ? scale[low_ph[j].k] * p[low_ph[j].idx]
				       : scale[globe_ph[j].k] * p[globe_ph[j].idx];
			m->phase_cs[set][j][0] = cos(a);
			m->phase_cs[set][j][1] = sin(a);
		}
	}
}

void umb_nrlmsise_init(struct umb_nrlmsise *m)
{
	m->switches[0] = 0;
	m->sw[0] = m->swc[0] = 0.0;
	for (int k = 1; k < UMB_NRLMSISE_NSWITCH; k++) {
		m->switches[k] = 1;
		m->sw[k] = m->swc[k] = 1.0;
	}
	phase_table(m);
}

enum umb_status umb_nrlmsise_set_switch(struct umb_nrlmsise *m, int k, int value,
					struct umb_err *err)
{
	if (!m)
		return umb_err_set(err, UMB_ERR_INVALID, "nrlmsise: NULL model");
	if (k < 1 || k >= UMB_NRLMSISE_NSWITCH)
		return umb_err_set(err, UMB_ERR_INVALID,
				   "nrlmsise: switch %d does not exist (1..23)", k);
	if (!(value == 0 || value == 1 || value == 2 || (k == 9 && value == -1)))
		return umb_err_set(err, UMB_ERR_INVALID,
				   "nrlmsise: switch %d = %d: value must be 0, 1 or 2%s", k, value,
				   k == 9 ? " (or -1 for the Ap history)" : "");
	m->switches[k] = value;
	if (k == 9) {
		m->sw[k] = m->swc[k] = value;  /* used directly as weight (TSELEC) */
	} else {
		m->sw[k] = value == 1 ? 1.0 : 0.0;
		m->swc[k] = value > 0 ? 1.0 : 0.0;
	}
	return UMB_OK;
}

double umb_nrlmsise_lst_h(double ut_s, double lon_deg)
{
	return ut_s / 3600.0 + lon_deg / 15.0;
}

static enum umb_status check_input(const struct umb_nrlmsise *m,
				   const struct umb_nrlmsise_input *in, struct umb_err *err)
{
	const struct { const char *name; double v; } f[] = {
		{ "ut_s", in->ut_s }, { "alt_km", in->alt_km }, { "lat_deg", in->lat_deg },
		{ "lon_deg", in->lon_deg }, { "lst_h", in->lst_h }, { "f107a", in->f107a },
		{ "f107", in->f107 }, { "ap", in->ap },
	};
	for (size_t i = 0; i < sizeof f / sizeof f[0]; i++)
		if (!isfinite(f[i].v))
			return umb_err_set(err, UMB_ERR_INVALID, "nrlmsise: %s is not finite", f[i].name);
	if (in->doy < 1 || in->doy > 366)
		return umb_err_set(err, UMB_ERR_RANGE, "nrlmsise: doy %d outside 1..366", in->doy);
	if (in->ut_s < 0.0 || in->ut_s > 86400.0)
		return umb_err_set(err, UMB_ERR_RANGE, "nrlmsise: ut_s %g outside 0..86400 s", in->ut_s);
	if (in->alt_km < 0.0)
		return umb_err_set(err, UMB_ERR_RANGE,
				   "nrlmsise: altitude %g km is below the surface (model range 0..%g km)",
				   in->alt_km, UMB_NRLMSISE_ALT_MAX_KM);
	if (in->alt_km > UMB_NRLMSISE_ALT_EXTRAP_KM)
		return umb_err_set(err, UMB_ERR_RANGE,
				   "nrlmsise: altitude %g km beyond the model range (0..%g km, "
				   "extrapolated to %g km)", in->alt_km, UMB_NRLMSISE_ALT_MAX_KM,
				   UMB_NRLMSISE_ALT_EXTRAP_KM);
	if (in->lat_deg < -90.0 || in->lat_deg > 90.0)
		return umb_err_set(err, UMB_ERR_RANGE, "nrlmsise: latitude %g deg outside -90..90",
				   in->lat_deg);
	if (fabs(in->lon_deg) > 360.0)
		return umb_err_set(err, UMB_ERR_RANGE, "nrlmsise: longitude %g deg outside -360..360",
				   in->lon_deg);
	if (in->lst_h < -48.0 || in->lst_h > 48.0)
		return umb_err_set(err, UMB_ERR_RANGE, "nrlmsise: local solar time %g h outside -48..48",
				   in->lst_h);
	if (in->f107a < 0.0 || in->f107 < 0.0 || in->f107a > 1000.0 || in->f107 > 1000.0)
		return umb_err_set(err, UMB_ERR_RANGE,
				   "nrlmsise: F10.7 %g / 81-day mean %g sfu outside 0..1000", in->f107,
				   in->f107a);
	if (m->sw[9] == -1.0) {
		for (int i = 0; i < 7; i++)
			if (!isfinite(in->ap_array[i]) || in->ap_array[i] < 0.0 || in->ap_array[i] > 1000.0)
				return umb_err_set(err, UMB_ERR_RANGE,
						   "nrlmsise: ap_array[%d] = %g outside 0..1000 "
						   "(switch 9 = -1 uses the Ap history)", i, in->ap_array[i]);
	} else if (in->ap < 0.0 || in->ap > 1000.0) {
		return umb_err_set(err, UMB_ERR_RANGE, "nrlmsise: ap %g outside 0..1000", in->ap);
	}
	return UMB_OK;
}

enum umb_status umb_nrlmsise_eval(const struct umb_nrlmsise *m,
				  const struct umb_nrlmsise_input *in,
				  struct umb_nrlmsise_output *out, struct umb_err *err)
{
	if (!m || !in || !out)
		return umb_err_set(err, UMB_ERR_INVALID, "nrlmsise: NULL argument");
	enum umb_status st = check_input(m, in, err);
	if (st != UMB_OK)
		return st;

	struct msis_ws w;
	memset(&w, 0, sizeof w);
	w.m = m;
	w.in = in;
	double d[D_N_ALL], tinf, tz;
	gtd7(&w, d, &tinf, &tz);

	struct umb_nrlmsise_output o;
	const double cm3 = 1.0e6, gcm3 = 1.0e3;  /* cm^-3 -> m^-3, g/cm^3 -> kg/m^3 */
	o.n_he_m3 = d[D_HE] * cm3;
	o.n_o_m3 = d[D_O] * cm3;
	o.n_n2_m3 = d[D_N2] * cm3;
	o.n_o2_m3 = d[D_O2] * cm3;
	o.n_ar_m3 = d[D_AR] * cm3;
	o.n_h_m3 = d[D_H] * cm3;
	o.n_n_m3 = d[D_N] * cm3;
	o.n_anom_o_m3 = d[D_ANOM_O] * cm3;
	o.rho_kg_m3 = d[D_RHO] * gcm3;
	/* GTD7D: mass density including anomalous oxygen */
	o.rho_eff_kg_m3 = AMU_G * (4.0 * d[D_HE] + 16.0 * d[D_O] + 28.0 * d[D_N2]
				   + 32.0 * d[D_O2] + 40.0 * d[D_AR] + d[D_H] + 14.0 * d[D_N]
				   + 16.0 * d[D_ANOM_O]) * gcm3;
	o.t_exo_K = tinf;
	o.t_K = tz;
	o.extrapolated = in->alt_km > UMB_NRLMSISE_ALT_MAX_KM;

	const double all[] = { o.n_he_m3, o.n_o_m3, o.n_n2_m3, o.n_o2_m3, o.n_ar_m3, o.n_h_m3,
			       o.n_n_m3, o.n_anom_o_m3, o.rho_kg_m3, o.rho_eff_kg_m3, o.t_exo_K, o.t_K };
	for (size_t i = 0; i < sizeof all / sizeof all[0]; i++)
		if (!isfinite(all[i]) || all[i] < 0.0)
			return umb_err_set(err, UMB_ERR_RANGE,
					   "nrlmsise: no valid result at alt %g km, lat %g deg "
					   "(output %zu = %g)", in->alt_km, in->lat_deg, i, all[i]);
	*out = o;
	return UMB_OK;
}
