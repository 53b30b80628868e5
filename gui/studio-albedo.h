/* Umbra Studio: albedo data view.
 *
 * An Earth albedo grid (CSV: rows = latitude bands from the South Pole
 * northwards, columns = longitude bands from -180 deg eastwards, values are
 * fractions, as the CERES grids in data/albedo/) drawn as an
 * equirectangular colour map, and an animation of what a satellite on a
 * circular orbit sees: its sub-satellite point, the cap of the Earth
 * visible from it (central angle acos(R / (R + h))) and the mean albedo
 * over that cap (area-weighted over the grid cells whose centres are in the
 * cap), plotted against time.
 */
#ifndef STUDIO_ALBEDO_H
#define STUDIO_ALBEDO_H

#include <cairo.h>
#include <stddef.h>

#include "umbra/status.h"

struct studio_albedo {
	size_t rows, cols;      /* latitude x longitude bands */
	double *v;              /* [rows * cols], row-major, row 0 = south */
	char *path;
	double global_mean;     /* area-weighted mean over the sphere */
	/* animation: circular orbit, Earth rotating underneath */
	double alt_km, inc_deg; /* orbit altitude (km) and inclination (deg) */
	double t_s;             /* time since the ascending node at longitude 0 (s) */
	size_t n_hist;
	double hist_t[512], hist_mean[512];
};

/* Read a grid; errors name the file, line and column.  *out untouched on failure. */
enum umb_status studio_albedo_load(const char *path, struct studio_albedo **out,
				   struct umb_err *err);
void studio_albedo_free(struct studio_albedo *a);

/* Sub-satellite latitude/longitude (deg) at a.t_s, and the visible cap's
 * area-weighted mean albedo. */
void studio_albedo_subpoint(const struct studio_albedo *a, double *lat_deg, double *lon_deg);
double studio_albedo_cap_mean(const struct studio_albedo *a, double lat_deg, double lon_deg);

/* Advance the animation by dt_s and record the cap mean. */
void studio_albedo_step(struct studio_albedo *a, double dt_s);

void studio_albedo_draw(const struct studio_albedo *a, cairo_t *cr, double w, double h);

#endif
