/* Conical shadow by apparent-disc overlap, and solar radiation pressure
 * (see umbra/eclipse.h). */
#include "umbra/eclipse.h"
#include "umbra/ephem.h"
#include "umbra/vecmath.h"

#include <math.h>

const char *umb_eclipse_type_name(enum umb_eclipse_type type)
{
	switch (type) {
	case UMB_ECLIPSE_NONE: return "none";
	case UMB_ECLIPSE_PARTIAL: return "partial";
	case UMB_ECLIPSE_ANNULAR: return "annular";
	case UMB_ECLIPSE_TOTAL: return "total";
	}
	return "unknown";
}

static int finite3(const double v[3])
{
	return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]);
}

/* Area of the intersection of two circles of radii a, b whose centres are c
 * apart, for |a - b| < c < a + b (Montenbruck & Gill eq. 3.94). */
static double lens_area(double a, double b, double c)
{
	double x = (c * c + a * a - b * b) / (2.0 * c);
	double y2 = a * a - x * x;
	double y = y2 > 0.0 ? sqrt(y2) : 0.0;
	double ca = fmax(-1.0, fmin(1.0, x / a));
	double cb = fmax(-1.0, fmin(1.0, (c - x) / b));
	return a * a * acos(ca) + b * b * acos(cb) - c * y;
}

enum umb_status umb_eclipse_occultation(const double r_sat[3], const double r_sun[3],
					const double r_body[3], double body_radius_m,
					double *visible_fraction, enum umb_eclipse_type *type,
					struct umb_err *err)
{
	double s[3], b[3], x[3], ds, db, a, ab, c, f;
	enum umb_eclipse_type ty;

	if (!finite3(r_sat) || !finite3(r_sun) || !finite3(r_body) || !isfinite(body_radius_m) ||
	    !(body_radius_m > 0.0))
		return umb_err_set(err, UMB_ERR_INVALID, "eclipse: non-finite position or body "
				   "radius <= 0");
	umb_v3_sub(s, r_sun, r_sat);
	umb_v3_sub(b, r_body, r_sat);
	ds = umb_v3_norm(s);
	db = umb_v3_norm(b);
	if (!(ds > UMB_SUN_RADIUS_M))
		return umb_err_set(err, UMB_ERR_RANGE, "eclipse: spacecraft inside the Sun");
	if (!(db > body_radius_m))
		return umb_err_set(err, UMB_ERR_RANGE, "eclipse: spacecraft %.3f km inside the "
				   "occulting body (distance %.3f km < radius %.3f km)",
				   (body_radius_m - db) / 1e3, db / 1e3, body_radius_m / 1e3);
	a = asin(UMB_SUN_RADIUS_M / ds);
	ab = asin(body_radius_m / db);
	umb_v3_cross(x, s, b);
	c = atan2(umb_v3_norm(x), umb_v3_dot(s, b));
	if (db >= ds || c >= a + ab) {
		/* body behind the Sun, or discs apart */
		f = 1.0;
		ty = UMB_ECLIPSE_NONE;
	} else if (c <= ab - a) {
		f = 0.0;
		ty = UMB_ECLIPSE_TOTAL;
	} else if (c <= a - ab) {
		f = 1.0 - (ab * ab) / (a * a);
		ty = UMB_ECLIPSE_ANNULAR;
	} else {
		f = 1.0 - lens_area(a, ab, c) / (M_PI * a * a);
		f = fmax(0.0, fmin(1.0, f));
		ty = UMB_ECLIPSE_PARTIAL;
	}
	if (visible_fraction)
		*visible_fraction = f;
	if (type)
		*type = ty;
	return UMB_OK;
}

double umb_srp_pressure(double sun_dist_m, double lit_fraction)
{
	double q = UMB_AU_M / sun_dist_m;
	return UMB_SOLAR_IRRADIANCE_W_M2 / UMB_SPEED_OF_LIGHT_M_S * q * q * lit_fraction;
}

/* Order of severity for combining two bodies. */
static int severity(enum umb_eclipse_type t)
{
	switch (t) {
	case UMB_ECLIPSE_NONE: return 0;
	case UMB_ECLIPSE_ANNULAR: return 1;
	case UMB_ECLIPSE_PARTIAL: return 2;
	case UMB_ECLIPSE_TOTAL: return 3;
	}
	return 0;
}

enum umb_status umb_eclipse_eval(const double r_sat_i[3], const double r_sun_i[3],
				 const double r_moon_i[3], struct umb_eclipse *out,
				 struct umb_err *err)
{
	static const double origin[3] = { 0.0, 0.0, 0.0 };
	struct umb_eclipse o;
	enum umb_eclipse_type te, tm = UMB_ECLIPSE_NONE;
	enum umb_status s;
	double d[3];

	s = umb_eclipse_occultation(r_sat_i, r_sun_i, origin, UMB_EARTH_RADIUS_M,
				    &o.earth_fraction, &te, err);
	if (s)
		return s;
	o.moon_fraction = 1.0;
	if (r_moon_i) {
		s = umb_eclipse_occultation(r_sat_i, r_sun_i, r_moon_i, UMB_MOON_RADIUS_M,
					    &o.moon_fraction, &tm, err);
		if (s)
			return s;
	}
	o.lit_fraction = 1.0 - (1.0 - o.earth_fraction) - (1.0 - o.moon_fraction);
	if (o.lit_fraction < 0.0)
		o.lit_fraction = 0.0;
	o.type = severity(te) >= severity(tm) ? te : tm;
	if (o.lit_fraction == 0.0)
		o.type = UMB_ECLIPSE_TOTAL;
	else if (te != UMB_ECLIPSE_NONE && tm != UMB_ECLIPSE_NONE)
		o.type = UMB_ECLIPSE_PARTIAL; /* both bodies cut into the disc */
	umb_v3_sub(d, r_sun_i, r_sat_i);
	o.sun_dist_m = umb_v3_normalize(o.u_sun_i, d);
	o.srp_pressure_Pa = umb_srp_pressure(o.sun_dist_m, o.lit_fraction);
	*out = o;
	return UMB_OK;
}
