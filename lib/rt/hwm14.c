/* HWM14 quiet-time horizontal winds (Drob et al. 2015; the basis of HWM07,
 * Drob et al. 2008, section 3) and the model's entry points.
 *
 * At each level of the vertical profile the wind is a sum over
 *  - the zonal mean: sin(n theta) in colatitude, n = 1..amaxn, with annual
 *    and semiannual harmonics s = 1..amaxs of the day of year;
 *  - stationary planetary waves: vector spherical harmonics of order
 *    m = 1..pmaxm in geographic longitude, degree n = m..pmaxn, each with the
 *    day-of-year harmonics s = 0..pmaxs;
 *  - migrating tides: the same with order l = 1..tmaxl in solar local time.
 * A vector harmonic of order m carries four coefficients (A, B: the
 * "toroidal" pair, C, D: the "poloidal" pair, Drob et al. 2008 eq. 3); a
 * coefficient with a day-of-year harmonic s >= 1 is A cos(s d) + E sin(s d).
 * The coefficients of a level are stored in the order: zonal mean (s = 0
 * pairs, then s >= 1 quadruples), waves by m (s = 0 block over n, then each
 * s >= 1 block over n of eight), tides by l likewise.
 * The levels are combined with cubic B-splines over vnode (Cox-de Boor);
 * the top two levels above vnode[nlev-2] (200 km) follow e1/e2 with an
 * exponential of scale 60 km, so the wind tends to the top level's value. */
#include <math.h>
#include <stdlib.h>

#include "hwm14_internal.h"

#define TWO_PI 6.283185307179586476925286766559
#define DEG (TWO_PI / 360.0)
#define TOP_SCALE_KM 60.0 /* scale height of the relaxation above the transition node */
#define N_ORDER 8         /* spectral orders used per level (the file has ncomp >= 8) */

/* ------------------------------------------------------------------ */
/* Normalised associated Legendre functions and vector harmonics       */

void hwm_alf_const_init(struct hwm_alf_const *c)
{
	for (int n = 0; n < HWM_L; n++) {
		c->rnn1[n] = n > 0 ? 1.0 / sqrt((double)n * (n + 1)) : 0.0;
		for (int m = 0; m < HWM_L; m++) {
			c->a[n][m] = c->b[n][m] = c->f[n][m] = 0.0;
			if (m > n || n == 0)
				continue;
			double n2m2 = (double)n * n - (double)m * m;
			c->f[n][m] = sqrt(n2m2 * (2.0 * n + 1) / (2.0 * n - 1));
			if (n == m)
				continue;
			c->a[n][m] = sqrt((4.0 * n * n - 1) / n2m2);
			c->b[n][m] = n >= 2 ? sqrt(((double)(n - 1) * (n - 1) - (double)m * m) *
						   (2.0 * n + 1) / (n2m2 * (2.0 * n - 3)))
					    : 0.0;
		}
	}
	c->mm[0] = 0.0;
	for (int m = 1; m < HWM_L; m++)
		c->mm[m] = sqrt((2.0 * m + 1) / (2.0 * m));
}

/* For m >= 1 the recursion runs on q = p / sin(theta), a polynomial in
 * cos(theta) times sin^(m-1)(theta): w and v then need no division by
 * sin(theta) and hold at the poles. */
void hwm_vsh_eval(const struct hwm_alf_const *c, int nmax, int mmax, double theta_rad,
		  struct hwm_vsh *out)
{
	double x = cos(theta_rad), y = sin(theta_rad);
	for (int n = 0; n <= nmax; n++)
		for (int m = 0; m <= mmax; m++)
			out->p[n][m] = out->v[n][m] = out->w[n][m] = 0.0;
	/* m = 0 */
	out->p[0][0] = sqrt(0.5);
	for (int n = 1; n <= nmax; n++)
		out->p[n][0] = c->a[n][0] * x * out->p[n - 1][0] -
			       (n >= 2 ? c->b[n][0] * out->p[n - 2][0] : 0.0);
	/* m >= 1 */
	double pmm_prev = out->p[0][0]; /* p[m-1][m-1] */
	for (int m = 1; m <= mmax && m <= nmax; m++) {
		double q[HWM_L] = { 0 };
		q[m] = c->mm[m] * pmm_prev;
		for (int n = m + 1; n <= nmax; n++)
			q[n] = c->a[n][m] * x * q[n - 1] - (n >= m + 2 ? c->b[n][m] * q[n - 2] : 0.0);
		for (int n = m; n <= nmax; n++) {
			out->p[n][m] = y * q[n];
			out->w[n][m] = m * q[n] * c->rnn1[n];
			out->v[n][m] = (n * x * q[n] - (n > m ? c->f[n][m] * q[n - 1] : 0.0)) * c->rnn1[n];
		}
		pmm_prev = out->p[m][m];
	}
	/* dp[n][0]/dtheta = -sqrt(n(n+1)) p[n][1] */
	for (int n = 1; n <= nmax; n++)
		out->v[n][0] = mmax >= 1 ? -out->p[n][1] : 0.0;
}

/* ------------------------------------------------------------------ */
/* Coefficient layout of a level                                       */

struct level_order {
	int amaxs, amaxn, pmaxm, pmaxs, pmaxn, tmaxl, tmaxs, tmaxn;
};

static struct level_order level_order(const struct umb_hwm14_data *d, int lev)
{
	const int *o = d->order + (size_t)lev * d->ncomp;
	return (struct level_order){ o[0], o[1], o[2], o[3], o[4], o[5], o[6], o[7] };
}

/* Coefficients of a wave or tide family of orders 1..mmax, degrees m..nmax,
 * day-of-year harmonics 0..smax: per (m, n) 4 for s = 0 and 8 for each s. */
static long family_count(int mmax, int nmax, int smax)
{
	long c = 0;
	for (int m = 1; m <= mmax; m++)
		c += (long)(nmax - m + 1) * (4 + 8 * smax);
	return c;
}

static long level_count(struct level_order o)
{
	return 2L * o.amaxn + 4L * o.amaxs * o.amaxn + family_count(o.pmaxm, o.pmaxn, o.pmaxs) +
	       family_count(o.tmaxl, o.tmaxn, o.tmaxs);
}

static enum umb_status check_levels(const struct umb_hwm14_data *d, struct umb_err *err)
{
	if (d->ncomp < N_ORDER)
		return umb_err_set(err, UMB_ERR_FORMAT, "HWM14: ncomp = %d, at least %d orders needed",
				   d->ncomp, N_ORDER);
	for (int lev = 0; lev < d->nlev - d->p; lev++) {
		struct level_order o = level_order(d, lev);
		int ok = o.amaxs >= 0 && o.amaxs <= d->maxs && o.pmaxs >= 0 && o.pmaxs <= d->maxs &&
			 o.tmaxs >= 0 && o.tmaxs <= d->maxs && o.amaxn >= 0 && o.amaxn <= d->maxn &&
			 o.pmaxn >= 0 && o.pmaxn <= d->maxn && o.tmaxn >= 0 && o.tmaxn <= d->maxn &&
			 o.pmaxm >= 0 && o.pmaxm <= d->maxm && o.pmaxm <= o.pmaxn && o.tmaxl >= 0 &&
			 o.tmaxl <= d->maxl && o.tmaxl <= o.tmaxn && o.tmaxl <= d->maxm;
		if (!ok)
			return umb_err_set(err, UMB_ERR_FORMAT,
					   "HWM14: level %d: spectral orders outside maxs/maxm/maxl/maxn", lev);
		long c = level_count(o);
		if (c != d->nb[lev] || c > d->nbf)
			return umb_err_set(err, UMB_ERR_FORMAT,
					   "HWM14: level %d: the orders give %ld coefficients, nb = %d (nbf %d)",
					   lev, c, d->nb[lev], d->nbf);
	}
	if (d->maxn >= HWM_L || d->maxm >= HWM_L || d->maxl >= HWM_L)
		return umb_err_set(err, UMB_ERR_FORMAT, "HWM14: degree or order above %d",
				   UMB_HWM14_MAX_DEGREE);
	/* the cubic profile (e1/e2 hold p + 2 weights) uses nodes up to vnode[nlev]
	 * and levels up to nlev - p - 1 */
	if (d->p != 3 || d->nlev < 2 * d->p + 2 || d->vnode_km[d->p] != 0.0)
		return umb_err_set(err, UMB_ERR_FORMAT, "HWM14: vertical profile: degree %d (3 expected), %d levels, node %d at %g km (0 expected)",
				   d->p, d->nlev, d->p, d->vnode_km[d->p]);
	return UMB_OK;
}

/* ------------------------------------------------------------------ */
/* Horizontal structure                                                */

/* Wind of one vector harmonic with coefficients k[0..3] = A, B, C, D at
 * phase angle (cos, sin) = (c, s) of its order. */
static void vsh_wind(const double k[4], double v, double w, double c, double s, double *mer,
		     double *zon)
{
	*zon += -v * (k[0] * c - k[1] * s) - w * (k[2] * s + k[3] * c);
	*mer += -v * (k[2] * c - k[3] * s) + w * (k[0] * s + k[1] * c);
}

/* One wave/tide family; returns the coefficients consumed. */
static long family_wind(const double *k, int mmax, int nmax, int smax, const double cs[],
			const double ss[], const double cm[], const double sm[],
			const struct hwm_vsh *h, double *mer, double *zon)
{
	long c = 0;
	for (int m = 1; m <= mmax; m++) {
		double eff[HWM_L][4];
		for (int n = m; n <= nmax; n++, c += 4)
			for (int j = 0; j < 4; j++)
				eff[n][j] = k[c + j];
		for (int s = 1; s <= smax; s++)
			for (int n = m; n <= nmax; n++, c += 8)
				for (int j = 0; j < 4; j++)
					eff[n][j] += cs[s] * k[c + j] + ss[s] * k[c + 4 + j];
		for (int n = m; n <= nmax; n++)
			vsh_wind(eff[n], h->v[n][m], h->w[n][m], cm[m], sm[m], mer, zon);
	}
	return c;
}

struct horiz {
	double cs[HWM_L], ss[HWM_L];  /* day-of-year harmonics */
	double cm[HWM_L], sm[HWM_L];  /* longitude */
	double cl[HWM_L], sl[HWM_L];  /* solar local time */
	double sin_ntheta[HWM_L];
	struct hwm_vsh h;
};

static void level_wind(const struct umb_hwm14_data *d, int lev, const struct horiz *z,
		       double *mer, double *zon)
{
	struct level_order o = level_order(d, lev);
	const double *k = d->mparm + (size_t)lev * d->nbf;
	long c = 0;
	/* zonal mean, Drob et al. 2008: sin(n theta) keeps the wind zero at the poles */
	for (int n = 1; n <= o.amaxn; n++, c += 2) {
		*zon -= k[c] * z->sin_ntheta[n];
		*mer -= k[c + 1] * z->sin_ntheta[n];
	}
	for (int s = 1; s <= o.amaxs; s++)
		for (int n = 1; n <= o.amaxn; n++, c += 4) {
			double sc = z->sin_ntheta[n];
			*zon -= sc * (k[c] * z->cs[s] - k[c + 1] * z->ss[s]);
			*mer -= sc * (k[c + 2] * z->cs[s] - k[c + 3] * z->ss[s]);
		}
	c += family_wind(k + c, o.pmaxm, o.pmaxn, o.pmaxs, z->cs, z->ss, z->cm, z->sm, &z->h, mer, zon);
	family_wind(k + c, o.tmaxl, o.tmaxn, o.tmaxs, z->cs, z->ss, z->cl, z->sl, &z->h, mer, zon);
}

/* ------------------------------------------------------------------ */
/* Vertical profile                                                    */

/* B-spline N_{i,p}(u) over the knots t (Cox-de Boor, half-open spans; a
 * 0/0 term is 0).  At u = t[0] the first function is 1. */
static double bspline(const double *t, int p, int i, double u)
{
	if (i == 0 && u == t[0])
		return 1.0;
	if (u < t[i] || u >= t[i + p + 1])
		return 0.0;
	double n[16];
	for (int j = 0; j <= p; j++)
		n[j] = (u >= t[i + j] && u < t[i + j + 1]) ? 1.0 : 0.0;
	for (int k = 1; k <= p; k++)
		for (int j = 0; j <= p - k; j++) {
			double l = t[i + j + k] - t[i + j], r = t[i + j + k + 1] - t[i + j + 1];
			double a = l > 0 ? (u - t[i + j]) / l * n[j] : 0.0;
			double b = r > 0 ? (t[i + j + k + 1] - u) / r * n[j + 1] : 0.0;
			n[j] = a + b;
		}
	return n[0];
}

/* Weights of the levels first .. first+p at altitude alt_km. */
static void vertical_weights(const struct umb_hwm14_data *d, double alt_km, int *first, double wt[])
{
	const double *t = d->vnode_km;
	int p = d->p, nlev = d->nlev, last_span = nlev - 1; /* spans p .. nlev - 1 */
	int span = p;
	if (alt_km >= t[last_span + 1])
		span = last_span;
	else
		while (span < last_span && alt_km >= t[span + 1])
			span++;
	/* the last p + 1 levels stored: the top two follow e1/e2 */
	int top = nlev - 2 * p - 1; /* first level of the top group (26 in HWM14) */
	int iz = span - p < top ? span - p : top;
	*first = iz;
	for (int b = 0; b <= p; b++)
		wt[b] = 0.0;
	if (iz < top) {
		for (int b = 0; b <= p; b++)
			wt[b] = bspline(t, p, iz + b, alt_km);
		return;
	}
	wt[0] = bspline(t, p, iz, alt_km);
	wt[1] = bspline(t, p, iz + 1, alt_km);
	double we[5] = { 0 };
	double trans_km = t[nlev - 2];
	if (alt_km > trans_km) {
		we[3] = exp(-(alt_km - trans_km) / TOP_SCALE_KM);
		we[4] = 1.0;
	} else {
		for (int j = 0; j < 3; j++)
			we[j] = bspline(t, p, iz + 2 + j, alt_km);
	}
	for (int j = 0; j < 5; j++) {
		wt[2] += we[j] * d->e1[j];
		wt[3] += we[j] * d->e2[j];
	}
}

static void quiet(const struct umb_hwm14 *m, double doy, double ut_s, double alt_km,
		  double glat_deg, double glon_deg, double *mer, double *zon)
{
	const struct umb_hwm14_data *d = m->d;
	struct horiz z;
	double a_doy = doy * TWO_PI / 365.25;
	double lst_h = fmod(ut_s / 3600.0 + glon_deg / 15.0 + 48.0, 24.0);
	double a_lst = lst_h * TWO_PI / 24.0, a_lon = glon_deg * DEG;
	double theta = (90.0 - glat_deg) * DEG;
	for (int s = 0; s <= d->maxs; s++) {
		z.cs[s] = cos(s * a_doy);
		z.ss[s] = sin(s * a_doy);
	}
	for (int j = 0; j <= d->maxm; j++) {
		z.cm[j] = cos(j * a_lon);
		z.sm[j] = sin(j * a_lon);
	}
	for (int j = 0; j <= d->maxl; j++) {
		z.cl[j] = cos(j * a_lst);
		z.sl[j] = sin(j * a_lst);
	}
	for (int n = 0; n <= d->maxn; n++)
		z.sin_ntheta[n] = sin(n * theta);
	int mmax = d->maxm > d->maxl ? d->maxm : d->maxl;
	hwm_vsh_eval(&m->alf, d->maxn, mmax, theta, &z.h);

	int first;
	double wt[8];
	vertical_weights(d, alt_km, &first, wt);
	double u = 0.0, v = 0.0;
	for (int b = 0; b <= d->p; b++) {
		if (wt[b] == 0.0)
			continue;
		double lm = 0.0, lz = 0.0;
		level_wind(d, first + b, &z, &lm, &lz);
		v += wt[b] * lm;
		u += wt[b] * lz;
	}
	*mer = v;
	*zon = u;
}

/* ------------------------------------------------------------------ */
/* Context and entry point                                             */

enum umb_status umb_hwm14_new(const char *quiet_bin, const char *dwm_dat, const char *qd_dat,
			      struct umb_hwm14 **out, struct umb_err *err)
{
	if (!out)
		return umb_err_set(err, UMB_ERR_INVALID, "HWM14: NULL argument");
	struct umb_hwm14 *m = calloc(1, sizeof *m);
	if (!m)
		return umb_err_set(err, UMB_ERR_NOMEM, "HWM14: out of memory");
	enum umb_status st = umb_hwm14_data_load(quiet_bin, dwm_dat, qd_dat, &m->d, err);
	if (st)
		goto fail;
	hwm_alf_const_init(&m->alf);
	st = check_levels(m->d, err);
	if (st)
		goto fail;
	st = hwm_dwm_check(m, err);
	if (st)
		goto fail;
	*out = m;
	return UMB_OK;
fail:
	umb_hwm14_free(m);
	return st;
}

void umb_hwm14_free(struct umb_hwm14 *m)
{
	if (!m)
		return;
	umb_hwm14_data_free(m->d);
	free(m);
}

enum umb_status umb_hwm14_eval(const struct umb_hwm14 *m, double doy, double ut_s, double alt_km,
			       double glat_deg, double glon_deg, double ap_3h,
			       struct umb_hwm14_wind *out, struct umb_err *err)
{
	const char *bad = !isfinite(doy)	? "day of year"
			  : !isfinite(ut_s)	? "universal time"
			  : !isfinite(alt_km)	? "altitude"
			  : !isfinite(glat_deg) ? "latitude"
			  : !isfinite(glon_deg) ? "longitude"
			  : isnan(ap_3h)	? "ap"
						: NULL;
	if (bad)
		return umb_err_set(err, UMB_ERR_RANGE, "HWM14: the %s is not finite", bad);
	if (alt_km < 0.0)
		return umb_err_set(err, UMB_ERR_RANGE, "HWM14: altitude %.6g km below the model's range (>= 0 km)",
				   alt_km);
	if (fabs(glat_deg) > 90.0)
		return umb_err_set(err, UMB_ERR_RANGE, "HWM14: latitude %.6g deg outside -90..90", glat_deg);
	struct umb_hwm14_wind w = { 0 };
	quiet(m, doy, ut_s, alt_km, glat_deg, glon_deg, &w.quiet_meridional_m_s, &w.quiet_zonal_m_s);
	if (ap_3h >= 0.0)
		hwm_dwm_geo(m, doy, ut_s, alt_km, glat_deg, glon_deg, ap_3h, &w.disturbed_meridional_m_s,
			    &w.disturbed_zonal_m_s);
	w.meridional_m_s = w.quiet_meridional_m_s + w.disturbed_meridional_m_s;
	w.zonal_m_s = w.quiet_zonal_m_s + w.disturbed_zonal_m_s;
	*out = w;
	return UMB_OK;
}
