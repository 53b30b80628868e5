/* Umbra: reader for the D-SPOSE monthly albedo / infrared emissivity grids
 * (lib/rt/albedo_dspose.c, docs/albedo-format.md "D-SPOSE grids").
 *
 * The text layout of Sagnieres' D-SPOSE (McGill, 2018) data files: for each
 * month m = 1..12 two blocks, the albedo then the infrared emissivity, each
 * a header line "FLUX AL 9.0 9.0 m" / "FLUX IR 9.0 9.0 m" (band, latitude
 * and longitude step in degrees, month) followed by n_lat = 180 / step rows
 * of n_lon = 360 / step values separated by white space, row 0 the
 * northernmost band (centre 90 - step/2 deg), column 0 the band east of the
 * Greenwich meridian (centre step/2 deg east), values x 1000 (albedo
 * fraction, emissivity = emitted flux / (phi / 4) as in umbra/earth_ir.h).
 * The reader turns a block into an umb_albedo_map (row 0 south, column 0
 * from -180 deg east, fractions).  Errors name the file and line; the whole
 * file is checked (24 blocks, months in order, equal grids).
 */
#ifndef UMBRA_ALBEDO_DSPOSE_H
#define UMBRA_ALBEDO_DSPOSE_H

#include "umbra/albedo.h"
#include "umbra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

enum umb_dspose_band {
	UMB_DSPOSE_ALBEDO = 0, /* "AL": albedo fraction */
	UMB_DSPOSE_IR = 1,     /* "IR": emissivity (umbra/earth_ir.h) */
};

/* 1 if the file starts like a D-SPOSE grid file ("FLUX AL "), else 0. */
int umb_dspose_file_is(const char *path);

/* Read the block of band and month (1..12) of a D-SPOSE file as a map.
 * UMB_ERR_IO, UMB_ERR_PARSE (naming path:line), UMB_ERR_INVALID (month);
 * *out untouched on failure. */
enum umb_status umb_dspose_load(const char *path, enum umb_dspose_band band, int month,
				struct umb_albedo_map **out, struct umb_err *err);

/* Month 1..12 (UTC calendar) of a modified Julian date (UTC). */
int umb_dspose_month_of_mjd(double mjd_utc);

#ifdef __cplusplus
}
#endif

#endif
