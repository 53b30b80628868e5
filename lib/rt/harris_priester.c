/* Modified Harris-Priester atmosphere (see umbra/harris_priester.h). */
#include "umbra/harris_priester.h"

#include <math.h>

#include <erfa.h>
#include <erfam.h>

#include "atmos_tables.h"

/* Exponential interpolation of column col of the table in interval i. */
static double hp_interp(int i, int col, double h_km)
{
	const double *lo = umb__hp_table[i], *hi = umb__hp_table[i + 1];
	double scale_km = (lo[0] - hi[0]) / log(hi[col] / lo[col]);   /* M&G eq. 3.101 */
	return lo[col] * exp((lo[0] - h_km) / scale_km);
}

enum umb_status umb_harris_priester_density(const double r_sun_m[3], const double r_sat_m[3],
					    int n, double *rho_kg_m3, int *flags,
					    struct umb_err *err)
{
	if (!r_sun_m || !r_sat_m || !rho_kg_m3)
		return umb_err_set(err, UMB_ERR_INVALID, "harris-priester: NULL argument");
	for (int k = 0; k < 3; k++)
		if (!isfinite(r_sun_m[k]) || !isfinite(r_sat_m[k]))
			return umb_err_set(err, UMB_ERR_INVALID,
					   "harris-priester: non-finite %s position component %d",
					   isfinite(r_sun_m[k]) ? "satellite" : "Sun", k);
	if (n < 2 || n > 6)
		return umb_err_set(err, UMB_ERR_INVALID,
				   "harris-priester: exponent n = %d outside 2..6", n);
	double rs_xy = hypot(r_sun_m[0], r_sun_m[1]);
	if (rs_xy == 0.0 && r_sun_m[2] == 0.0)
		return umb_err_set(err, UMB_ERR_INVALID, "harris-priester: zero Sun vector");

	double r = sqrt(r_sat_m[0] * r_sat_m[0] + r_sat_m[1] * r_sat_m[1] + r_sat_m[2] * r_sat_m[2]);
	double elong, phi, h_m = -6378137.0;
	double xyz[3] = { r_sat_m[0], r_sat_m[1], r_sat_m[2] };
	if (r > 0.0 && eraGc2gd(ERFA_WGS84, xyz, &elong, &phi, &h_m) != 0)
		return umb_err_set(err, UMB_ERR_INVALID, "harris-priester: geodetic height failed");
	double h_km = h_m / 1000.0;
	if (!(h_km >= UMB_HP_H_MIN_KM - 1e-6))   /* same 1 mm slack at the bottom node */
		return umb_err_set(err, UMB_ERR_RANGE,
				   "harris-priester: height %.3f km below the table (%g..%g km)",
				   h_km, UMB_HP_H_MIN_KM, UMB_HP_H_MAX_KM);
	if (h_km > UMB_HP_H_MAX_KM + 1e-6) {   /* 1 mm slack for eraGc2gd rounding at the top node */
		*rho_kg_m3 = 0.0;
		if (flags)
			*flags = UMB_HP_ABOVE_TABLE;
		return UMB_OK;
	}

	/* apex of the diurnal bulge: Sun direction lagged in right ascension */
	double ra = atan2(r_sun_m[1], r_sun_m[0]) + UMB_HP_LAG_RAD;
	double dec = atan2(r_sun_m[2], rs_xy);
	double eb[3] = { cos(dec) * cos(ra), cos(dec) * sin(ra), sin(dec) };
	double c_psi2 = 0.5 + 0.5 * (r_sat_m[0] * eb[0] + r_sat_m[1] * eb[1] + r_sat_m[2] * eb[2]) / r;
	if (c_psi2 < 0.0)
		c_psi2 = 0.0;   /* rounding at the antapex */

	int i = 0;
	while (i < UMB__HP_ROWS - 2 && h_km >= umb__hp_table[i + 1][0])
		i++;
	double d_min = hp_interp(i, 1, h_km), d_max = hp_interp(i, 2, h_km);
	*rho_kg_m3 = d_min + (d_max - d_min) * pow(c_psi2, 0.5 * n);
	if (flags)
		*flags = 0;
	return UMB_OK;
}
