/* The conventions of the JB2008 reference code's test runs, shared by
 * tests/test-jb2008.c and tests/test-jb2008-files.c: the Sun of SET's
 * driver (the Astronomical Almanac's low-precision formula) and the
 * driver's Greenwich angle.  Test helpers only: Umbra's own Sun and frames
 * (umbra/ephem.h, umbra/frames.h) are the better ones. */
#ifndef UMBRA_TEST_JB2008_REF_H
#define UMBRA_TEST_JB2008_REF_H

#include <math.h>

#include <glib.h>

/* Astronomical Almanac low-precision Sun: apparent right ascension and
 * declination of date (rad) at mjd (UT).  n days from J2000.0; mean
 * longitude L, mean anomaly g, ecliptic longitude lambda (deg); obliquity
 * eps; alpha = lambda - t sin 2 lambda + (t^2 / 2) sin 4 lambda with
 * t = tan^2(eps / 2) (the Almanac's series, not atan2). */
static inline void almanac_sun(double mjd, double *ra_rad, double *dec_rad)
{
	const double deg = G_PI / 180.0;
	double n = mjd - 51544.5;
	double g = (357.528 + 0.9856003 * n) * deg;
	double l = fmod(280.460 + 0.9856474 * n, 360.0);
	if (l < 0)
		l += 360.0;
	double lambda = (l + 1.915 * sin(g) + 0.020 * sin(2 * g)) * deg;
	double eps = (23.439 - 0.0000004 * n) * deg;
	double t = tan(0.5 * eps) * tan(0.5 * eps);
	double ra = lambda - t * sin(2 * lambda) + 0.5 * t * t * sin(4 * lambda);
	if (ra < 0)
		ra += 2 * G_PI;
	else if (ra > 2 * G_PI)
		ra -= 2 * G_PI;
	*ra_rad = ra;
	*dec_rad = asin(sin(eps) * sin(lambda));
}

/* Greenwich angle (rad) of SET's test driver at d1950 (days since 1950
 * January 0.0, MJD - 33281), for d1950 >= 7305 (1970). */
static inline double driver_theta(double d1950)
{
	double ts70 = d1950 - 7305.0, ids70 = floor(ts70), tfrac = ts70 - ids70;
	double theta = 1.73213438565 + 1.720279169407e-2 * ids70 + (1.720279169407e-2 + 2 * G_PI) * tfrac +
		       5.0755141943e-15 * ts70 * ts70;
	return fmod(theta, 2 * G_PI);
}

#endif
