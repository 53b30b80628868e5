/* DWM07 disturbance winds (Emmert et al. 2008, JGR 113, A11319) as used by
 * HWM14, and the quasi-dipole coordinates they are expressed in.
 *
 * Quasi-dipole (QD) coordinates (Richmond 1995): gd2qd.dat holds a real
 * spherical-harmonic expansion (degree nmax, order mmax; terms: m = 0 for
 * n = 0..nmax, then for each m >= 1 the (cos, sin) pairs of n = m..nmax) of
 * the three Cartesian components of the QD position on the unit sphere at
 * 250 km, epoch 1994.  QD latitude/longitude come from that vector; the QD
 * base vectors f1, f2 (Richmond 1995 eq. 6.6) from its horizontal gradients.
 * Magnetic local time is the QD longitude from the anti-sunward direction
 * (low-precision Sun: declination asin(sin(eps) sin(d - 80 deg/day)), with
 * the anti-sunward longitude -15 ut_h), divided by 15 deg/h.
 *
 * DWM07 (Emmert et al. 2008 sections 2-3): the winds in QD north/east are a
 * sum of coefficient x (vector spherical harmonic of degree n <= nmax,
 * order m <= mmax in QD latitude and MLT) x (quadratic B-spline in Kp,
 * nodes -10 -8 0 2 5 8 18 20, three combined terms) x (optionally the
 * high-latitude mask 1 / (1 + exp(-(|qdlat| - tlat) / twidth)), tlat a
 * first harmonic in MLT growing with Kp); each term names its three factors
 * by index (999 = factor absent).  The geographic wind is f2 * mer + f1 *
 * zon, times the height factor 1 / (1 + exp(-(h - 125 km) / twidth)). */
#include <math.h>

#include "hwm14_internal.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define SIN_OBLIQUITY 0.39781868 /* sin(23.44 deg), as the model's low-precision Sun */
#define TERM_NONE 999
#define DWM_TRANSITION_KM 125.0
#define MAX_VSH (HWM_L * (2 + 4 * HWM_L))

/* Latitude of the high-latitude mask (Emmert et al. 2008): mean, first MLT
 * harmonic, and the same per unit Kp (deg). */
static const double mask_lat_deg[6] = { 65.7633, -4.60256, -3.53915, -1.99971, -0.752193, 0.972388 };

static int qd_nterm(int nmax, int mmax)
{
	int c = nmax + 1;
	for (int m = 1; m <= mmax; m++)
		c += 2 * (nmax - m + 1);
	return c;
}

static int dwm_nvsh(int nmax, int mmax)
{
	int c = 0;
	for (int n = 1; n <= nmax; n++)
		c += 2 + 4 * (n < mmax ? n : mmax);
	return c;
}

enum umb_status hwm_dwm_check(struct umb_hwm14 *m, struct umb_err *err)
{
	const struct umb_hwm14_data *d = m->d;
	if (d->qd_nmax >= HWM_L || d->qd_mmax > d->qd_nmax || d->dwm_nmax >= HWM_L ||
	    d->dwm_mmax > d->dwm_nmax || d->dwm_nmax < 1)
		return umb_err_set(err, UMB_ERR_FORMAT,
				   "HWM14: DWM07 degree %d order %d, QD degree %d order %d: outside 0..%d",
				   d->dwm_nmax, d->dwm_mmax, d->qd_nmax, d->qd_mmax, UMB_HWM14_MAX_DEGREE);
	if (qd_nterm(d->qd_nmax, d->qd_mmax) != d->qd_nterm)
		return umb_err_set(err, UMB_ERR_FORMAT, "HWM14: gd2qd.dat: %d terms, degree %d order %d give %d",
				   d->qd_nterm, d->qd_nmax, d->qd_mmax, qd_nterm(d->qd_nmax, d->qd_mmax));
	if (!(d->dwm_twidth > 0))
		return umb_err_set(err, UMB_ERR_FORMAT, "HWM14: DWM07 transition width %g not positive",
				   d->dwm_twidth);
	m->dwm_nvsh = dwm_nvsh(d->dwm_nmax, d->dwm_mmax);
	for (int i = 0; i < d->dwm_nterm; i++) {
		const int *t = d->dwm_termarr + 3 * i;
		if ((t[0] != TERM_NONE && (t[0] < 0 || t[0] >= m->dwm_nvsh)) ||
		    (t[1] != TERM_NONE && (t[1] < 0 || t[1] > 2)))
			return umb_err_set(err, UMB_ERR_FORMAT,
					   "HWM14: DWM07 term %d: harmonic %d (of %d) or Kp term %d (of 3) out of range",
					   i, t[0], m->dwm_nvsh, t[1]);
	}
	return UMB_OK;
}

double umb_hwm14_ap_to_kp(double ap)
{
	static const double ap_grid[28] = { 0,  2,  3,  4,  5,  6,  7,   9,   12,  15,  18,  22,  27,  32,
					    39, 48, 56, 67, 80, 94, 111, 132, 154, 179, 207, 236, 300, 400 };
	if (!(ap > 0))
		return 0.0;
	if (ap >= 400)
		return 9.0;
	int i = 1;
	while (ap > ap_grid[i])
		i++;
	/* Kp steps by 1/3 between grid entries */
	return (i - 1 + (ap - ap_grid[i - 1]) / (ap_grid[i] - ap_grid[i - 1])) / 3.0;
}

/* The three Kp terms: quadratic B-splines over the nodes, the outer pairs summed. */
static void kp_terms(double kp, double out[3])
{
	static const double t[8] = { -10, -8, 0, 2, 5, 8, 18, 20 };
	double x = kp < 0 ? 0 : kp > 8 ? 8 : kp;
	double n[7];
	for (int i = 0; i < 7; i++)
		n[i] = (x >= t[i] && x < t[i + 1]) ? 1.0 : 0.0;
	for (int k = 1; k <= 2; k++)
		for (int i = 0; i < 7 - k; i++)
			n[i] = n[i] * (x - t[i]) / (t[i + k] - t[i]) +
			       n[i + 1] * (t[i + k + 1] - x) / (t[i + k + 1] - t[i + 1]);
	out[0] = n[0] + n[1];
	out[1] = n[2];
	out[2] = n[3] + n[4];
}

static double mask(double qdlat_deg, double mlt_h, double kp, double width_deg)
{
	double a = mlt_h * 15.0 * DEG, c = cos(a), s = sin(a);
	double k = kp < 0 ? 0 : kp > 8 ? 8 : kp;
	const double *q = mask_lat_deg;
	double tlat = q[0] + q[1] * c + q[2] * s + k * (q[3] + q[4] * c + q[5] * s);
	return 1.0 / (1.0 + exp(-(fabs(qdlat_deg) - tlat) / width_deg));
}

void umb_hwm14_dwm_magnetic(const struct umb_hwm14 *m, double mlt_h, double qdlat_deg, double kp,
			    double *mer_m_s, double *zon_m_s)
{
	const struct umb_hwm14_data *d = m->d;
	struct hwm_vsh h;
	hwm_vsh_eval(&m->alf, d->dwm_nmax, d->dwm_mmax, (90.0 - qdlat_deg) * DEG, &h);
	double phi = mlt_h * 15.0 * DEG;
	double cm[HWM_L], sm[HWM_L];
	for (int j = 0; j <= d->dwm_mmax; j++) {
		cm[j] = cos(j * phi);
		sm[j] = sin(j * phi);
	}
	/* vector harmonics, (north, east) per term */
	double vn[MAX_VSH], ve[MAX_VSH];
	int t = 0;
	for (int n = 1; n <= d->dwm_nmax; n++) {
		vn[t] = -h.v[n][0];
		ve[t++] = 0.0;
		vn[t] = 0.0;
		ve[t++] = -h.v[n][0];
		for (int j = 1; j <= d->dwm_mmax && j <= n; j++) {
			double v = h.v[n][j], w = h.w[n][j];
			vn[t] = -v * cm[j];
			ve[t++] = -w * sm[j];
			vn[t] = v * sm[j];
			ve[t++] = -w * cm[j];
			vn[t] = w * sm[j];
			ve[t++] = -v * cm[j];
			vn[t] = w * cm[j];
			ve[t++] = v * sm[j];
		}
	}
	double kt[3];
	kp_terms(kp, kt);
	double lw = mask(qdlat_deg, mlt_h, kp, d->dwm_twidth);
	double mer = 0.0, zon = 0.0;
	for (int i = 0; i < d->dwm_nterm; i++) {
		const int *ti = d->dwm_termarr + 3 * i;
		double f = d->dwm_coeff[i], fn = 1.0, fe = 1.0;
		if (ti[0] != TERM_NONE) {
			fn = vn[ti[0]];
			fe = ve[ti[0]];
		}
		if (ti[1] != TERM_NONE)
			f *= kt[ti[1]];
		if (ti[2] != TERM_NONE)
			f *= lw;
		mer += f * fn;
		zon += f * fe;
	}
	*mer_m_s = mer;
	*zon_m_s = zon;
}

/* The expansion's x, y, z at a point, and optionally their gradients
 * (d/dtheta and (1/sin theta) d/dphi, unit sphere). */
struct qd_vec {
	double r[3], g_theta[3], g_phi[3];
};

static void qd_expand(const struct umb_hwm14 *m, double glat_deg, double glon_deg, int grad,
		      struct qd_vec *out)
{
	const struct umb_hwm14_data *d = m->d;
	struct hwm_vsh h;
	hwm_vsh_eval(&m->alf, d->qd_nmax, d->qd_mmax, (90.0 - glat_deg) * DEG, &h);
	double phi = glon_deg * DEG;
	for (int k = 0; k < 3; k++)
		out->r[k] = out->g_theta[k] = out->g_phi[k] = 0.0;
	const double *cx = d->qd_coeff, *cy = cx + d->qd_nterm, *cz = cy + d->qd_nterm;
	const double *c[3] = { cx, cy, cz };
	int i = 0;
	for (int n = 0; n <= d->qd_nmax; n++, i++) {
		double sq = n > 0 ? 1.0 / m->alf.rnn1[n] : 0.0; /* sqrt(n(n+1)) */
		for (int k = 0; k < 3; k++) {
			out->r[k] += c[k][i] * h.p[n][0];
			out->g_theta[k] += c[k][i] * h.v[n][0] * sq;
		}
	}
	for (int j = 1; j <= d->qd_mmax; j++) {
		double cj = cos(j * phi), sj = sin(j * phi);
		for (int n = j; n <= d->qd_nmax; n++, i += 2) {
			double sq = 1.0 / m->alf.rnn1[n];
			double p = h.p[n][j], dv = h.v[n][j] * sq, dw = h.w[n][j] * sq;
			for (int k = 0; k < 3; k++) {
				double a = c[k][i], b = c[k][i + 1];
				out->r[k] += p * (a * cj + b * sj);
				if (grad) {
					out->g_theta[k] += dv * (a * cj + b * sj);
					out->g_phi[k] += dw * (b * cj - a * sj);
				}
			}
		}
	}
}

/* QD latitude/longitude (deg) and the QD base vectors' geographic east/north
 * components. */
static void qd_coords(const struct umb_hwm14 *m, double glat_deg, double glon_deg, double *qlat,
		      double *qlon, double f1[2], double f2[2])
{
	struct qd_vec q;
	qd_expand(m, glat_deg, glon_deg, 1, &q);
	double lon = atan2(q.r[1], q.r[0]), cl = cos(lon), sl = sin(lon);
	double cos_qlat = q.r[0] * cl + q.r[1] * sl;
	*qlat = atan2(q.r[2], cos_qlat) / DEG;
	*qlon = lon / DEG;
	const double *gt = q.g_theta, *gp = q.g_phi;
	double z = q.r[2];
	f1[0] = -gt[2] * cos_qlat + (gt[0] * cl + gt[1] * sl) * z;
	f1[1] = -gp[2] * cos_qlat + (gp[0] * cl + gp[1] * sl) * z;
	f2[0] = gt[1] * cl - gt[0] * sl;
	f2[1] = gp[1] * cl - gp[0] * sl;
}

static double mlt_of(const struct umb_hwm14 *m, double qlon_deg, double doy, double ut_s)
{
	double ut_h = ut_s / 3600.0;
	double asun_lat = -asin(sin((doy + ut_h / 24.0 - 80.0) * DEG) * SIN_OBLIQUITY) / DEG;
	double asun_lon = -ut_h * 15.0;
	struct qd_vec q;
	qd_expand(m, asun_lat, asun_lon, 0, &q);
	double asun_qlon = atan2(q.r[1], q.r[0]) / DEG;
	return (qlon_deg - asun_qlon) / 15.0;
}

void umb_hwm14_qd(const struct umb_hwm14 *m, double glat_deg, double glon_deg, double doy,
		  double ut_s, double *qdlat_deg, double *qdlon_deg, double *mlt_h)
{
	double f1[2], f2[2], qlat, qlon;
	qd_coords(m, glat_deg, glon_deg, &qlat, &qlon, f1, f2);
	*qdlat_deg = qlat;
	*qdlon_deg = qlon;
	*mlt_h = mlt_of(m, qlon, doy, ut_s);
}

void hwm_dwm_geo(const struct umb_hwm14 *m, double doy, double ut_s, double alt_km,
		 double glat_deg, double glon_deg, double ap, double *mer_m_s, double *zon_m_s)
{
	double f1[2], f2[2], qlat, qlon;
	qd_coords(m, glat_deg, glon_deg, &qlat, &qlon, f1, f2);
	double mlt = mlt_of(m, qlon, doy, ut_s);
	double mm, mz;
	umb_hwm14_dwm_magnetic(m, mlt, qlat, umb_hwm14_ap_to_kp(ap), &mm, &mz);
	double hf = 1.0 / (1.0 + exp(-(alt_km - DWM_TRANSITION_KM) / m->d->dwm_twidth));
	*mer_m_s = (f2[1] * mm + f1[1] * mz) * hf;
	*zon_m_s = (f2[0] * mm + f1[0] * mz) * hf;
}
