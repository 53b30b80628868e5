/* Tables: text exports, CSV and the SPAD tabulated area-vector file
 * (docs/table-format.md, "Exports"). */
#include "umbra/table.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "umbra/cnum.h"
#include "table_internal.h"

static enum umb_status need_whole(const struct umb_table *t, const char *path,
				  struct umb_err *err)
{
	if (!t || !path)
		return umb_err_set(err, UMB_ERR_INVALID, "export: missing argument");
	if (t->part_count != 1)
		return umb_err_set(err, UMB_ERR_INVALID,
				   "%s: cannot export part %u of %u; merge the parts first", path,
				   t->part_index + 1, t->part_count);
	return umb_table_validate(t, path, err);
}

enum umb_status umb_table_export_csv(const struct umb_table *t, const char *path,
				     struct umb_err *err)
{
	struct umb_atomic_file af = { 0 };
	enum umb_status st;

	if ((st = need_whole(t, path, err)) || (st = umb_atomic_open(&af, path, err)))
		return st;
	fputs("az_deg,el_deg", af.f);
	for (size_t j = 0; j < t->n_x; j++)
		fprintf(af.f, ",%s [%s]", t->x[j].name, t->x[j].unit[0] ? t->x[j].unit : "1");
	for (size_t c = 0; c < t->n_channels; c++)
		fprintf(af.f, ",%s [%s]", t->channels[c].name,
			t->channels[c].unit[0] ? t->channels[c].unit : "1");
	fputc('\n', af.f);
	const size_t ns = t->n_x ? t->n_slices : 1;
	for (size_t d = 0; d < umb_table_n_dirs(t); d++) {
		for (size_t k = 0; k < ns; k++) {
			size_t ix[UMB_TABLE_MAX_X];
			umb_table_slice_index(t, k, ix);
			double az, el;
			const double *v = umb_table_values_x_const(t, k, d);
			umb_table_dir(t, d, NULL, &az, &el);
			umb_fprintf_c(af.f, "%.17g,%.17g", umb_plus_zero(az * 180.0 / M_PI),
				      umb_plus_zero(el * 180.0 / M_PI));
			for (size_t j = 0; j < t->n_x; j++)
				umb_fprintf_c(af.f, ",%.17g", umb_plus_zero(t->x[j].nodes[ix[j]]));
			for (size_t c = 0; c < t->n_channels; c++)
				umb_fprintf_c(af.f, ",%.17g", umb_plus_zero(v[c]));
			fputc('\n', af.f);
		}
	}
	return umb_atomic_commit(&af, err);
}

/* Step (deg) of an axis that runs uniformly from lo_deg by an integer
 * number of steps to hi_deg, or 0. */
static double spad_step(const double *v, size_t n, double lo_deg, double hi_deg, int closes)
{
	if (n < 2)
		return 0.0;
	double step = (v[1] - v[0]) * 180.0 / M_PI;
	double steps = (hi_deg - lo_deg) / step;
	double ns = floor(steps + 0.5);
	if (fabs(steps - ns) > 1e-6 || fabs(v[0] * 180.0 / M_PI - lo_deg) > 1e-9)
		return 0.0;
	if ((size_t)ns + (closes ? 0 : 1) != n)
		return 0.0;
	for (size_t i = 1; i < n; i++)
		if (fabs((v[i] - v[i - 1]) * 180.0 / M_PI - step) > 1e-9 * step)
			return 0.0;
	/* a step like 2.0000000000000004 is written as the step the user gave */
	double r = floor(step * 1e9 + 0.5) / 1e9;
	return r;
}

/* Index of the node at -d for the node (a, e) of a full-sphere grid with an
 * even number of azimuth nodes: azimuth + 180 deg, elevation negated. */
static void mirror_node(const struct umb_table *t, size_t a, size_t e, size_t *ma, size_t *me)
{
	*ma = (a + t->n_az / 2) % t->n_az;
	*me = t->n_el - 1 - e;
}

/* Values of node (a, e) of slice k, pole rows replaced by their mean (what
 * the interpolation uses). */
static const double *node_values(const struct umb_table *t, size_t k, const double *pole,
				 size_t a, size_t e)
{
	if (e == 0 && t->el[0] == -M_PI_2)
		return pole;
	if (e == t->n_el - 1 && t->el[e] == M_PI_2)
		return pole + t->n_channels;
	return umb_table_values_x_const(t, k, e * t->n_az + a);
}

/* Pole-row means of slice k, [2][n_channels] (south, north), summed in
 * azimuth order as umb_table_prepare does (the same doubles). */
static void pole_means(const struct umb_table *t, size_t k, double *pole)
{
	for (int p = 0; p < 2; p++) {
		size_t iel = p == 0 ? 0 : t->n_el - 1;
		for (size_t ic = 0; ic < t->n_channels; ic++) {
			double s = 0.0;
			for (size_t ia = 0; ia < t->n_az; ia++)
				s += umb_table_values_x_const(t, k, iel * t->n_az + ia)[ic];
			pole[p * t->n_channels + ic] = s / (double)t->n_az;
		}
	}
}

static enum umb_status export_spad(const struct umb_table *t, size_t k, const char *path,
				   struct umb_err *err)
{
	struct umb_atomic_file af = { 0 };
	enum umb_status st;
	int ic[6], n_vec = 3;
	static const char *const cname[6] = { UMB_TABLE_CH_FX, UMB_TABLE_CH_FY, UMB_TABLE_CH_FZ,
					      UMB_TABLE_CH_TX, UMB_TABLE_CH_TY, UMB_TABLE_CH_TZ };

	if ((st = need_whole(t, path, err)))
		return st;
	if (k >= (t->n_x ? t->n_slices : 1))
		return umb_err_set(err, UMB_ERR_INVALID, "%s: no slice %zu (the table has %zu)", path, k,
				   t->n_x ? t->n_slices : 1);
	for (int c = 0; c < 3; c++) {
		ic[c] = umb_table_channel_index(t, cname[c]);
		if (ic[c] < 0)
			return umb_err_set(err, UMB_ERR_UNSUPPORTED,
					   "%s: a SPAD area-vector file needs the force channels Fx, Fy, Fz "
					   "(this %s table has no %s)", path, t->kind, cname[c]);
		if (strcmp(t->channels[ic[c]].unit, "m^2"))
			return umb_err_set(err, UMB_ERR_UNSUPPORTED,
					   "%s: channel %s is in '%s', SPAD export needs m^2", path,
					   cname[c], t->channels[ic[c]].unit);
	}
	/* torque columns when the table has all three in m^3 */
	int nt = 0;
	for (int c = 3; c < 6; c++) {
		ic[c] = umb_table_channel_index(t, cname[c]);
		nt += ic[c] >= 0 && !strcmp(t->channels[ic[c]].unit, "m^3");
	}
	if (nt == 3)
		n_vec = 6;
	/* GMAT and STK read only the full sphere: azimuth -180..180 and
	 * elevation -90..90 in constant steps, both ends written. */
	double az_step = spad_step(t->az, t->n_az, -180.0, 180.0, 1);
	double el_step = spad_step(t->el, t->n_el, -90.0, 90.0, 0);
	if (az_step <= 0.0 || el_step <= 0.0)
		return umb_err_set(err, UMB_ERR_UNSUPPORTED,
				   "%s: SPAD export needs a full-sphere grid, azimuth -180:STEP:180-STEP "
				   "and elevation -90:STEP:90 with 360/STEP and 180/STEP integers", path);
	/* GMAT looks a drag file up at -v_rel and negates what it reads
	 * (docs/table-format.md): record d holds -F_n(-d), which needs -d on
	 * the grid. */
	const int drag = !strcmp(t->kind, UMB_TABLE_KIND_DRAG);
	if (drag && t->n_az % 2)
		return umb_err_set(err, UMB_ERR_UNSUPPORTED,
				   "%s: SPAD drag export needs an even number of azimuth nodes (%zu here) "
				   "so that the opposite direction of every node is a node", path,
				   t->n_az);
	double *pole = malloc(2 * t->n_channels * sizeof *pole);
	if (!pole)
		return umb_err_set(err, UMB_ERR_NOMEM, "%s: out of memory", path);
	pole_means(t, k, pole);
	if ((st = umb_atomic_open(&af, path, err))) {
		free(pole);
		return st;
	}
	FILE *f = af.f;
	const size_t n_rec = (t->n_az + 1) * t->n_el;
	/* GMAT builds both of its SPAD readers (SRP and drag) for "Area" */
	fprintf(f, "Version: 1\n");
	fprintf(f, "System: Umbra table export\n");
	fprintf(f, "Analysis Type: Area\n");
	umb_fprintf_c(f, "Motion: 1\nName: Azimuth\nMethod: Step\nMinimum: -180\nMaximum: 180\n"
		   "Step: %.10g\n", az_step);
	umb_fprintf_c(f, "Motion: 2\nName: Elevation\nMethod: Step\nMinimum: -90\nMaximum: 90\n"
		   "Step: %.10g\n", el_step);
	fprintf(f, "END\nRecord count: %zu\n", n_rec);
	fprintf(f, "Azimuth Elevation Force(X) Force(Y) Force(Z)%s\n",
		n_vec == 6 ? " Torque(X) Torque(Y) Torque(Z)" : "");
	fprintf(f, "degrees degrees m^2 m^2 m^2%s\n", n_vec == 6 ? " m^3 m^3 m^3" : "");
	fprintf(f, "------- --------- -------- -------- --------%s\n",
		n_vec == 6 ? " --------- --------- ---------" : "");
	/* records azimuth-major, elevation inner (the order GMAT indexes) */
	for (size_t ia = 0; ia <= t->n_az; ia++) {
		size_t a = ia % t->n_az;
		double az_deg = ia == t->n_az ? 180.0 : -180.0 + (double)ia * az_step;
		for (size_t ie = 0; ie < t->n_el; ie++) {
			double el_deg = -90.0 + (double)ie * el_step;
			size_t sa = a, se = ie;
			if (drag)
				mirror_node(t, a, ie, &sa, &se);
			const double *v = node_values(t, k, pole, sa, se);
			umb_fprintf_c(f, "%.10g %.10g", az_deg, el_deg);
			/* %.17g: the value read back is the table's double */
			for (int c = 0; c < n_vec; c++)
				umb_fprintf_c(f, " %.17g", drag ? -v[ic[c]] + 0.0 : v[ic[c]]);
			fputc('\n', f);
		}
	}
	free(pole);
	return umb_atomic_commit(&af, err);
}

enum umb_status umb_table_export_spad(const struct umb_table *t, const char *path,
				      struct umb_err *err)
{
	if (t && t->n_x)
		return umb_err_set(err, UMB_ERR_UNSUPPORTED,
				   "%s: a SPAD file holds one (azimuth, elevation) grid; this table has "
				   "the extra axis '%s' (umb_table_export_spad_slice writes one node)",
				   path ? path : "SPAD", t->x[0].name);
	return export_spad(t, 0, path, err);
}

enum umb_status umb_table_export_spad_slice(const struct umb_table *t, size_t k, const char *path,
					    struct umb_err *err)
{
	return export_spad(t, k, path, err);
}
