/* GCRF / ITRF / TEME / geodetic / orbital frames (see umbra/frames.h). */
#include "umbra/frames.h"
#include "umbra/vecmath.h"

#include <math.h>
#include <string.h>

#include <erfa.h>
#include <erfam.h>

static double eop_xp(const struct umb_eop *eop) { return eop ? eop->xp_rad : 0.0; }
static double eop_yp(const struct umb_eop *eop) { return eop ? eop->yp_rad : 0.0; }

/* Earth angular velocity (rad/s) in TIRS/PEF, scaled by the length of day. */
static double earth_omega(const struct umb_eop *eop)
{
	return UMB_EARTH_OMEGA_RAD_S * (1.0 - (eop ? eop->lod_s : 0.0) / UMB_DAY_S);
}

void umb_frames_c2i(const struct umb_time *t, double rc2i[3][3])
{
	eraC2i06a(t->tt[0], t->tt[1], rc2i);
}

/* Polar-motion matrix W (TIRS -> ITRS), IAU 2000 with s'. */
static void polar_motion(const struct umb_time *t, const struct umb_eop *eop, double w[3][3])
{
	eraPom00(eop_xp(eop), eop_yp(eop), eraSp00(t->tt[0], t->tt[1]), w);
}

void umb_frames_dcm_ei_from_c2i(const double rc2i[3][3], const struct umb_time *t,
				const struct umb_eop *eop, double dcm_ei[3][3])
{
	double w[3][3], c[3][3];
	memcpy(c, rc2i, sizeof c);
	polar_motion(t, eop, w);
	eraC2tcio(c, umb_time_era(t), w, dcm_ei);
}

void umb_frames_dcm_ei(const struct umb_time *t, const struct umb_eop *eop,
		       double dcm_ei[3][3])
{
	double c[3][3];
	umb_frames_c2i(t, c);
	umb_frames_dcm_ei_from_c2i(c, t, eop, dcm_ei);
}

void umb_frames_gcrf_to_itrf(const struct umb_time *t, const struct umb_eop *eop,
			     const double r_i[3], const double v_i[3],
			     double r_e[3], double v_e[3])
{
	double c[3][3], w[3][3], m[3][3], r_t[3];

	umb_frames_c2i(t, c);
	polar_motion(t, eop, w);
	eraC2tcio(c, umb_time_era(t), w, m);
	if (v_i && v_e) {
		/* v_TIRS = R C v_i - w x r_TIRS; v_e = W v_TIRS */
		double om = earth_omega(eop), re[3], vt[3], ve[3];
		umb_m3_mul_v3(re, m, r_i);
		umb_m3t_mul_v3(r_t, w, re);
		umb_m3_mul_v3(ve, m, v_i);
		umb_m3t_mul_v3(vt, w, ve);
		vt[0] += om * r_t[1];
		vt[1] -= om * r_t[0];
		umb_m3_mul_v3(v_e, w, vt);
		umb_v3_copy(r_e, re);
		return;
	}
	umb_m3_mul_v3(r_e, m, r_i);
}

void umb_frames_itrf_to_gcrf(const struct umb_time *t, const struct umb_eop *eop,
			     const double r_e[3], const double v_e[3],
			     double r_i[3], double v_i[3])
{
	double c[3][3], w[3][3], m[3][3];

	umb_frames_c2i(t, c);
	polar_motion(t, eop, w);
	eraC2tcio(c, umb_time_era(t), w, m);
	if (v_e && v_i) {
		/* v_TIRS = W^T v_e; R C v_i = v_TIRS + w x r_TIRS */
		double om = earth_omega(eop), r_t[3], vt[3], a[3], b[3], ri[3];
		umb_m3t_mul_v3(r_t, w, r_e);
		umb_m3t_mul_v3(vt, w, v_e);
		vt[0] -= om * r_t[1];
		vt[1] += om * r_t[0];
		umb_m3_mul_v3(a, w, vt); /* back to "ITRF-like" so one m^T does the rest */
		umb_m3t_mul_v3(b, m, a);
		umb_m3t_mul_v3(ri, m, r_e);
		umb_v3_copy(v_i, b);
		umb_v3_copy(r_i, ri);
		return;
	}
	umb_m3t_mul_v3(r_i, m, r_e);
}

/* R3(gmst82) (TEME -> PEF) and W (PEF -> ITRF, no s' as in Vallado 2006). */
static void teme_mats(const struct umb_time *t, const struct umb_eop *eop,
		      double r3[3][3], double w[3][3])
{
	double g = umb_time_gmst82(t), cg = cos(g), sg = sin(g);
	r3[0][0] = cg;  r3[0][1] = sg; r3[0][2] = 0.0;
	r3[1][0] = -sg; r3[1][1] = cg; r3[1][2] = 0.0;
	r3[2][0] = 0.0; r3[2][1] = 0.0; r3[2][2] = 1.0;
	eraPom00(eop_xp(eop), eop_yp(eop), 0.0, w);
}

void umb_frames_teme_to_itrf(const struct umb_time *t, const struct umb_eop *eop,
			     const double r_teme[3], const double v_teme[3],
			     double r_e[3], double v_e[3])
{
	double r3[3][3], w[3][3], rp[3], vp[3];

	teme_mats(t, eop, r3, w);
	umb_m3_mul_v3(rp, r3, r_teme);
	if (v_teme && v_e) {
		double om = earth_omega(eop);
		umb_m3_mul_v3(vp, r3, v_teme);
		vp[0] += om * rp[1];
		vp[1] -= om * rp[0];
		umb_m3_mul_v3(v_e, w, vp);
	}
	umb_m3_mul_v3(r_e, w, rp);
}

void umb_frames_itrf_to_teme(const struct umb_time *t, const struct umb_eop *eop,
			     const double r_e[3], const double v_e[3],
			     double r_teme[3], double v_teme[3])
{
	double r3[3][3], w[3][3], rp[3], vp[3];

	teme_mats(t, eop, r3, w);
	umb_m3t_mul_v3(rp, w, r_e);
	if (v_e && v_teme) {
		double om = earth_omega(eop);
		umb_m3t_mul_v3(vp, w, v_e);
		vp[0] -= om * rp[1];
		vp[1] += om * rp[0];
		umb_m3t_mul_v3(v_teme, r3, vp);
	}
	umb_m3t_mul_v3(r_teme, r3, rp);
}

void umb_frames_teme_to_gcrf(const struct umb_time *t, const struct umb_eop *eop,
			     const double r_teme[3], const double v_teme[3],
			     double r_i[3], double v_i[3])
{
	double re[3], ve[3];
	int vel = v_teme && v_i;
	umb_frames_teme_to_itrf(t, eop, r_teme, vel ? v_teme : NULL, re, vel ? ve : NULL);
	umb_frames_itrf_to_gcrf(t, eop, re, vel ? ve : NULL, r_i, vel ? v_i : NULL);
}

void umb_frames_gcrf_to_teme(const struct umb_time *t, const struct umb_eop *eop,
			     const double r_i[3], const double v_i[3],
			     double r_teme[3], double v_teme[3])
{
	double re[3], ve[3];
	int vel = v_i && v_teme;
	umb_frames_gcrf_to_itrf(t, eop, r_i, vel ? v_i : NULL, re, vel ? ve : NULL);
	umb_frames_itrf_to_teme(t, eop, re, vel ? ve : NULL, r_teme, vel ? v_teme : NULL);
}

enum umb_status umb_geodetic_to_ecef(double lat_rad, double lon_rad, double h_m,
				     double r_e[3], struct umb_err *err)
{
	double xyz[3];

	if (!isfinite(lat_rad) || !isfinite(lon_rad) || !isfinite(h_m))
		return umb_err_set(err, UMB_ERR_INVALID, "geodetic: latitude, longitude or "
				   "height is not finite");
	if (fabs(lat_rad) > M_PI / 2)
		return umb_err_set(err, UMB_ERR_RANGE, "geodetic: latitude %g deg outside "
				   "[-90, 90]", lat_rad * 180.0 / M_PI);
	if (eraGd2gc(ERFA_WGS84, lon_rad, lat_rad, h_m, xyz))
		return umb_err_set(err, UMB_ERR_RANGE, "geodetic: ERFA rejected the point");
	umb_v3_copy(r_e, xyz);
	return UMB_OK;
}

enum umb_status umb_ecef_to_geodetic(const double r_e[3], double *lat_rad, double *lon_rad,
				     double *h_m, struct umb_err *err)
{
	double xyz[3], lon, lat, h;

	if (!isfinite(r_e[0]) || !isfinite(r_e[1]) || !isfinite(r_e[2]))
		return umb_err_set(err, UMB_ERR_INVALID, "geodetic: position is not finite");
	umb_v3_copy(xyz, r_e);
	if (eraGc2gd(ERFA_WGS84, xyz, &lon, &lat, &h))
		return umb_err_set(err, UMB_ERR_RANGE, "geodetic: ERFA could not convert the point");
	if (lat_rad) *lat_rad = lat;
	if (lon_rad) *lon_rad = lon;
	if (h_m) *h_m = h;
	return UMB_OK;
}

enum umb_status umb_frames_dcm_rtn_i(const double r_i[3], const double v_i[3],
				     double dcm_oi[3][3], struct umb_err *err)
{
	double rr[3], nn[3] = { 0 }, tt[3], h[3];

	umb_v3_cross(h, r_i, v_i);
	if (!(umb_v3_normalize(rr, r_i) > 0.0) || !(umb_v3_norm(h) > 1e-12 * umb_v3_norm(r_i) *
						     umb_v3_norm(v_i)) || !isfinite(umb_v3_norm(h)))
		return umb_err_set(err, UMB_ERR_INVALID, "orbital frame: position is zero or "
				   "parallel to velocity");
	umb_v3_normalize(nn, h);
	umb_v3_cross(tt, nn, rr);
	umb_v3_copy(dcm_oi[0], rr);
	umb_v3_copy(dcm_oi[1], tt);
	umb_v3_copy(dcm_oi[2], nn);
	return UMB_OK;
}

enum umb_status umb_frames_dcm_lvlh_i(const double r_i[3], const double v_i[3],
				      double dcm_oi[3][3], struct umb_err *err)
{
	double rtn[3][3];
	enum umb_status s = umb_frames_dcm_rtn_i(r_i, v_i, rtn, err);

	if (s)
		return s;
	/* x = T, y = -N, z = -R (and x = y x z holds: (-N) x (-R) = N x R = T) */
	umb_v3_copy(dcm_oi[0], rtn[1]);
	umb_v3_scale(dcm_oi[1], rtn[2], -1.0);
	umb_v3_scale(dcm_oi[2], rtn[0], -1.0);
	return UMB_OK;
}
