/* umbra sim: HDF5 copy of a spacecraft's CSV output ([output] hdf5 = true).
 * One float64 dataset per column (named like the CSV column, with a "unit"
 * attribute), file attributes scenario, config_sha256, spacecraft.  Written
 * to a temporary file in the same folder and renamed. */
#include "sim_tool.h"

#include <string.h>

#include "csv_read.h"
#include "tool.h"
#include "umbra-config.h"

#if UMBRA_HAVE_HDF5
#include <hdf5.h>

static int attr_str(hid_t obj, const char *name, const char *value)
{
	hid_t ty = H5Tcopy(H5T_C_S1), sp = H5Screate(H5S_SCALAR), a;
	int ok;
	H5Tset_size(ty, strlen(value) + 1);
	a = H5Acreate2(obj, name, ty, sp, H5P_DEFAULT, H5P_DEFAULT);
	ok = a >= 0 && H5Awrite(a, ty, value) >= 0;
	if (a >= 0)
		H5Aclose(a);
	H5Sclose(sp);
	H5Tclose(ty);
	return ok ? 0 : -1;
}

enum umb_status sim_hdf5_from_csv(const char *csv_path, const char *h5_path, const struct scenario *sc,
				  size_t isc, struct umb_err *err)
{
	struct csv c;
	char *tmp = tool_temp_path(h5_path);
	hid_t f;
	int bad = 0;
	enum umb_status st = UMB_OK;

	if (csv_read(csv_path, &c, "sim")) {
		csv_free(&c);
		g_free(tmp);
		return umb_err_set(err, UMB_ERR_IO, "%s: cannot read back for HDF5", csv_path);
	}
	H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
	f = H5Fcreate(tmp, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
	if (f < 0) {
		st = umb_err_set(err, UMB_ERR_IO, "%s: cannot create HDF5 file", h5_path);
		goto out;
	}
	bad |= attr_str(f, "format", "umbra-sim");
	bad |= attr_str(f, "scenario", sc->path);
	bad |= attr_str(f, "config_sha256", sc->hash);
	bad |= attr_str(f, "spacecraft", *sc->names[isc] ? sc->names[isc] : "(unnamed)");
	{
		hsize_t n = c.rows;
		double *col = g_new(double, c.rows ? c.rows : 1);
		const double *v = (const double *)(void *)c.v->data;
		for (int k = 0; k < c.ncols && !bad; k++) {
			hid_t sp = H5Screate_simple(1, &n, NULL), dcpl = H5Pcreate(H5P_DATASET_CREATE), d;
			H5Pset_obj_track_times(dcpl, 0);
			for (size_t r = 0; r < c.rows; r++)
				col[r] = v[r * (size_t)c.ncols + (size_t)k];
			d = H5Dcreate2(f, c.cols[k], H5T_IEEE_F64LE, sp, H5P_DEFAULT, dcpl, H5P_DEFAULT);
			if (d < 0 || H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, col) < 0)
				bad = 1;
			else
				bad |= attr_str(d, "unit", *csv_column_unit(c.cols[k]) ? csv_column_unit(c.cols[k]) : "1");
			if (d >= 0)
				H5Dclose(d);
			H5Pclose(dcpl);
			H5Sclose(sp);
		}
		g_free(col);
	}
	if (H5Fclose(f) < 0)
		bad = 1;
	if (bad) {
		st = umb_err_set(err, UMB_ERR_IO, "%s: HDF5 write failed", h5_path);
		tool_discard_temp(tmp);
	} else if (tool_commit_temp(tmp, h5_path, err)) {
		st = UMB_ERR_IO;
	}
out:
	if (st && f < 0)
		tool_discard_temp(tmp);
	csv_free(&c);
	g_free(tmp);
	return st;
}
#else
enum umb_status sim_hdf5_from_csv(const char *csv_path, const char *h5_path, const struct scenario *sc,
				  size_t isc, struct umb_err *err)
{
	return umb_err_set(err, UMB_ERR_UNSUPPORTED, "%s: this umbra was built without HDF5 (meson -Dhdf5=enabled)", h5_path);
}
#endif
