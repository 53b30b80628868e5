/* Two-body elliptic orbits (see umbra/orbit.h).  Equations: Vallado,
 * "Fundamentals of Astrodynamics and Applications" (4th ed.) alg. 9-10
 * (RV2COE/COE2RV), Battin (1999) sec. 4.3 (f and g in the eccentric anomaly). */
#include "umbra/orbit.h"
#include "umbra/vecmath.h"

#include <float.h>
#include <math.h>

static double wrap_2pi(double a)
{
	a = fmod(a, 2.0 * M_PI);
	if (a < 0.0)
		a += 2.0 * M_PI;
	return a;
}

enum umb_status umb_kepler_solve(double mean_anom_rad, double e, double *ecc_anom_rad,
				 struct umb_err *err)
{
	double k, m, x, lo = -M_PI, hi = M_PI;

	if (!isfinite(mean_anom_rad) || !isfinite(e))
		return umb_err_set(err, UMB_ERR_INVALID, "kepler: non-finite mean anomaly or e");
	if (e < 0.0 || e >= 1.0)
		return umb_err_set(err, UMB_ERR_RANGE, "kepler: eccentricity %g outside [0, 1)", e);
	k = nearbyint(mean_anom_rad / (2.0 * M_PI));
	m = mean_anom_rad - 2.0 * M_PI * k; /* in [-pi, pi] */
	/* start: E = M + e sin M (small e), or pi sign(M) side for high e
	 * (Danby's choice E0 = M + 0.85 e sign(sin M)) */
	x = (e < 0.8) ? m + e * sin(m) : m + 0.85 * e * (m >= 0.0 ? 1.0 : -1.0);
	if (x < lo) x = lo;
	if (x > hi) x = hi;
	for (int it = 0; it < 100; it++) {
		double f = x - e * sin(x) - m;
		double fp = 1.0 - e * cos(x);
		if (f > 0.0)
			hi = x;
		else
			lo = x;
		double nx = x - f / fp;
		if (!(nx > lo && nx < hi))
			nx = 0.5 * (lo + hi); /* Newton left the bracket: bisect */
		double dx = fabs(nx - x);
		x = nx;
		if (dx <= 4.0 * DBL_EPSILON * (fabs(x) + 1.0) || hi - lo <= 4.0 * DBL_EPSILON)
			break;
	}
	*ecc_anom_rad = x + 2.0 * M_PI * k;
	return UMB_OK;
}

double umb_orbit_ecc_to_true(double ecc_anom_rad, double e)
{
	double b = sqrt((1.0 + e) * (1.0 - e));
	return atan2(b * sin(ecc_anom_rad), cos(ecc_anom_rad) - e);
}

double umb_orbit_true_to_ecc(double nu_rad, double e)
{
	double b = sqrt((1.0 + e) * (1.0 - e));
	return atan2(b * sin(nu_rad), e + cos(nu_rad));
}

enum umb_status umb_orbit_kep_to_rv(double mu, const struct umb_kep *kep,
				    double r[3], double v[3], struct umb_err *err)
{
	const struct umb_kep *k = kep;

	if (!(mu > 0.0) || !isfinite(mu) || !isfinite(k->a_m) || !isfinite(k->e) ||
	    !isfinite(k->i_rad) || !isfinite(k->raan_rad) || !isfinite(k->argp_rad) ||
	    !isfinite(k->nu_rad))
		return umb_err_set(err, UMB_ERR_INVALID, "orbit: non-finite element or mu <= 0");
	if (!(k->a_m > 0.0) || k->e < 0.0 || k->e >= 1.0)
		return umb_err_set(err, UMB_ERR_RANGE, "orbit: a = %g m, e = %g is not an ellipse",
				   k->a_m, k->e);
	double p = k->a_m * (1.0 - k->e * k->e);
	double cn = cos(k->nu_rad), sn = sin(k->nu_rad);
	double rad = p / (1.0 + k->e * cn), sq = sqrt(mu / p);
	double xp = rad * cn, yp = rad * sn, vxp = -sq * sn, vyp = sq * (k->e + cn);
	double cO = cos(k->raan_rad), sO = sin(k->raan_rad);
	double cw = cos(k->argp_rad), sw = sin(k->argp_rad);
	double ci = cos(k->i_rad), si = sin(k->i_rad);
	/* columns P, Q of R3(-raan) R1(-i) R3(-argp) */
	double P[3] = { cO * cw - sO * sw * ci, sO * cw + cO * sw * ci, sw * si };
	double Q[3] = { -cO * sw - sO * cw * ci, -sO * sw + cO * cw * ci, cw * si };
	for (int j = 0; j < 3; j++) {
		r[j] = xp * P[j] + yp * Q[j];
		v[j] = vxp * P[j] + vyp * Q[j];
	}
	return UMB_OK;
}

enum umb_status umb_orbit_rv_to_kep(double mu, const double r[3], const double v[3],
				    struct umb_kep *kep, struct umb_err *err)
{
	double h[3], hh[3], ev[3], nhat[3], phat[3], c[3], rn, vn2, rv, hn, en, xi;

	for (int j = 0; j < 3; j++)
		if (!isfinite(r[j]) || !isfinite(v[j]))
			return umb_err_set(err, UMB_ERR_INVALID, "orbit: state is not finite");
	if (!(mu > 0.0) || !isfinite(mu))
		return umb_err_set(err, UMB_ERR_INVALID, "orbit: mu must be > 0");
	rn = umb_v3_norm(r);
	vn2 = umb_v3_dot(v, v);
	rv = umb_v3_dot(r, v);
	umb_v3_cross(h, r, v);
	hn = umb_v3_norm(h);
	if (!(rn > 0.0) || !(hn > 1e-14 * rn * sqrt(vn2)))
		return umb_err_set(err, UMB_ERR_INVALID, "orbit: r = 0 or r parallel to v "
				   "(rectilinear orbit)");
	xi = 0.5 * vn2 - mu / rn;
	for (int j = 0; j < 3; j++)
		ev[j] = ((vn2 - mu / rn) * r[j] - rv * v[j]) / mu;
	en = umb_v3_norm(ev);
	if (!(xi < 0.0) || !(en < 1.0))
		return umb_err_set(err, UMB_ERR_RANGE, "orbit: not elliptic (e = %g, energy %g "
				   "J/kg)", en, xi);
	umb_v3_scale(hh, h, 1.0 / hn);
	double sini = hypot(h[0], h[1]) / hn;
	struct umb_kep k;
	k.a_m = -mu / (2.0 * xi);
	k.e = en;
	k.i_rad = atan2(hypot(h[0], h[1]), h[2]);
	if (sini < UMB_ORBIT_I_TINY) {
		umb_v3_set(nhat, 1.0, 0.0, 0.0); /* equatorial: node line taken along +x */
		k.raan_rad = 0.0;
	} else {
		umb_v3_set(nhat, -h[1], h[0], 0.0);
		umb_v3_normalize(nhat, nhat);
		k.raan_rad = wrap_2pi(atan2(nhat[1], nhat[0]));
	}
	if (en < UMB_ORBIT_E_TINY)
		umb_v3_copy(phat, nhat); /* circular: periapsis taken at the node */
	else
		umb_v3_scale(phat, ev, 1.0 / en);
	umb_v3_cross(c, nhat, phat);
	k.argp_rad = wrap_2pi(atan2(umb_v3_dot(c, hh), umb_v3_dot(nhat, phat)));
	umb_v3_cross(c, phat, r);
	k.nu_rad = wrap_2pi(atan2(umb_v3_dot(c, hh), umb_v3_dot(phat, r)));
	*kep = k;
	return UMB_OK;
}

enum umb_status umb_orbit_propagate(double mu, const double r0[3], const double v0[3],
				    double dt_s, double r[3], double v[3], struct umb_err *err)
{
	double rn, vn2, a, sig, sa, ecE, esE, e, E0, M1, E1, dE, c, s, rr, f, g, fd, gd;
	enum umb_status st;

	for (int j = 0; j < 3; j++)
		if (!isfinite(r0[j]) || !isfinite(v0[j]))
			return umb_err_set(err, UMB_ERR_INVALID, "orbit: state is not finite");
	if (!isfinite(dt_s) || !(mu > 0.0))
		return umb_err_set(err, UMB_ERR_INVALID, "orbit: dt not finite or mu <= 0");
	rn = umb_v3_norm(r0);
	vn2 = umb_v3_dot(v0, v0);
	if (!(rn > 0.0))
		return umb_err_set(err, UMB_ERR_INVALID, "orbit: r = 0");
	a = 1.0 / (2.0 / rn - vn2 / mu);
	if (!(a > 0.0) || !isfinite(a))
		return umb_err_set(err, UMB_ERR_RANGE, "orbit: state is not elliptic (a = %g m)", a);
	sig = umb_v3_dot(r0, v0) / sqrt(mu);
	sa = sqrt(a);
	ecE = 1.0 - rn / a;   /* e cos E0 */
	esE = sig / sa;       /* e sin E0 */
	e = hypot(ecE, esE);
	if (!(e < 1.0))
		return umb_err_set(err, UMB_ERR_RANGE, "orbit: state is not elliptic (e = %g)", e);
	E0 = atan2(esE, ecE);
	M1 = (E0 - esE) + sqrt(mu / (a * a * a)) * dt_s;
	st = umb_kepler_solve(M1, e, &E1, err);
	if (st)
		return st;
	dE = remainder(E1 - E0, 2.0 * M_PI);
	c = cos(dE);
	s = sin(dE);
	rr = a + (rn - a) * c + sig * sa * s;
	f = 1.0 - a / rn * (1.0 - c);
	g = a * sig / sqrt(mu) * (1.0 - c) + rn * sqrt(a / mu) * s;
	fd = -sqrt(mu * a) / (rr * rn) * s;
	gd = 1.0 - a / rr * (1.0 - c);
	double rt[3], vt[3];
	for (int j = 0; j < 3; j++) {
		rt[j] = f * r0[j] + g * v0[j];
		vt[j] = fd * r0[j] + gd * v0[j];
	}
	umb_v3_copy(r, rt);
	umb_v3_copy(v, vt);
	return UMB_OK;
}
