/* The D-SPOSE monthly grids of ../shared/data/earth-ir (internal reference
 * data, not committed: UMBRA_EARTH_IR_DIR, default /work/shared/data/earth-ir;
 * skipped with exit 77 where absent).  All 24 blocks of the three files
 * read; the area-weighted annual global means equal the ones stated in
 * that folder's PROVENANCE (AL / IR: CERES 0.321 / 0.705, ECMWF 0.369 /
 * 0.713, Stephens 0.308 / 0.699; tolerance 1e-3, their three digits), and
 * the CERES emissivity gives the known global outgoing longwave e phi / 4
 * = 240 W/m^2 (CERES EBAF, Loeb et al. 2018, J. Climate 31: 239.9 W/m^2;
 * tolerance 1 %). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "umbra/albedo.h"
#include "umbra/albedo_dspose.h"

int main(void)
{
	static const struct { const char *file; double al, ir; } f[3] = {
		{ "albedo_emissivite_CERES_9x9.txt", 0.321, 0.705 },
		{ "albedo_emissivity_ECMWF_9x9.txt", 0.369, 0.713 },
		{ "albedo_emissivity_stephens_9x9.txt", 0.308, 0.699 },
	};
	const char *dir = getenv("UMBRA_EARTH_IR_DIR");
	char path[4096];
	int fails = 0;
	double worst = 0.0, olr_err = 0.0;
	if (!dir)
		dir = "/work/shared/data/earth-ir";
	for (int k = 0; k < 3; k++) {
		snprintf(path, sizeof path, "%s/%s", dir, f[k].file);
		if (!umb_dspose_file_is(path)) {
			printf("SKIP: %s absent (internal reference data, not committed)\n", path);
			return 77;
		}
		double mean[2] = { 0, 0 };
		for (int band = 0; band < 2; band++)
			for (int month = 1; month <= 12; month++) {
				struct umb_err err = { 0 };
				struct umb_albedo_map *m = NULL;
				if (umb_dspose_load(path, (enum umb_dspose_band)band, month, &m, &err)) {
					printf("FAIL: %s\n", err.msg);
					return 1;
				}
				mean[band] += m->global_mean / 12.0;
				umb_albedo_free(m);
			}
		int ok = fabs(mean[0] - f[k].al) <= 1e-3 && fabs(mean[1] - f[k].ir) <= 1e-3;
		printf("%s %s: annual global mean albedo %.4f (stated %.3f), emissivity %.4f (stated %.3f)\n",
		       ok ? "ok" : "FAIL", f[k].file, mean[0], f[k].al, mean[1], f[k].ir);
		fails += !ok;
		worst = fmax(worst, fmax(fabs(mean[0] - f[k].al), fabs(mean[1] - f[k].ir)));
		if (k == 0) {
			double olr = mean[1] * 1361.0 / 4.0;
			ok = fabs(olr / 239.9 - 1.0) <= 0.01;
			printf("%s CERES outgoing longwave e phi/4 = %.1f W/m^2 (CERES EBAF 239.9)\n", ok ? "ok" : "FAIL",
			       olr);
			fails += !ok;
			olr_err = fabs(olr / 239.9 - 1.0);
		}
	}
	printf("# VALIDATION|earth infrared, D-SPOSE files|annual global means of the CERES/ECMWF/Stephens albedo and "
	       "emissivity grids vs their PROVENANCE values|6|%.2g|1e-3|abs\n", worst);
	printf("# VALIDATION|earth infrared, D-SPOSE files|CERES grid outgoing longwave e phi/4 vs CERES EBAF 239.9 "
	       "W/m^2 (Loeb et al. 2018)|1|%.2g|1e-2|rel\n", olr_err);
	return fails ? 1 : 0;
}
