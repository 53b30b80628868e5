/* HDF5 export of a table (docs/table-format.md, "HDF5"), CF conventions as
 * far as they apply: azimuth and elevation as coordinate variables
 * (dimension scales), one 2-D variable per channel with units and
 * long_name, frame and direction convention as attributes.  A table with
 * extra axes (speed ratio, joint angle) gives each channel those leading
 * dimensions, each with its own coordinate variable.  Lives in src/
 * because the runtime library may not depend on HDF5. */
#include "umbra-config.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <glib.h>

#include "table_tool.h"
#include "tool.h"

#if UMBRA_HAVE_HDF5
#include "h5_util.h"

/* CF long_name of a channel (standard names; others are named as they are). */
static void long_name(const char *ch, char *buf, size_t n)
{
	static const char *const axis[3] = { "x", "y", "z" };
	if ((ch[0] == 'F' || ch[0] == 'T') && ch[1] >= 'x' && ch[1] <= 'z' && !ch[2])
		snprintf(buf, n, ch[0] == 'F' ? "force per unit pressure F/p, body %s axis" :
			 "torque per unit pressure T/p about r_ref_m, body %s axis", axis[ch[1] - 'x']);
	else if (!strcmp(ch, UMB_TABLE_CH_AREA_TOTAL))
		snprintf(buf, n, "projected area seen from the direction");
	else if (!strcmp(ch, UMB_TABLE_CH_AREA_LIT))
		snprintf(buf, n, "lit projected area seen from the direction (self-shadowing included)");
	else
		snprintf(buf, n, "%s", ch);
}

static const char *const direction_note =
	"unit vector d in body axes towards the source: towards the Sun (srp), where the flow "
	"comes from, along the velocity relative to the atmosphere (drag), the viewer (area); "
	"azimuth = atan2(d_y, d_x), elevation = asin(d_z)";

/* One axis as a coordinate variable (dimension scale); the open dataset or -1. */
static hid_t axis(hid_t f, const char *name, const double *rad, size_t n, const char *lname)
{
	double *deg = g_new(double, n);
	hsize_t dim = n;
	for (size_t i = 0; i < n; i++)
		deg[i] = rad[i] * 180.0 / M_PI;
	hid_t d = h5u_dataset(f, name, 1, &dim, deg);
	g_free(deg);
	if (d < 0)
		return -1;
	if (h5u_attr_str(d, "units", "degree") || h5u_attr_str(d, "long_name", lname) ||
	    h5u_scale(d, name)) {
		H5Dclose(d);
		return -1;
	}
	return d;
}

/* Name of the coordinate variable of extra axis a: its name with the unit
 * as a suffix when it has one (joint_angle_rad), as the JSON keys. */
static void x_name(const struct umb_table_axis *a, char *buf, size_t n)
{
	if (a->unit[0] && strcmp(a->unit, "1"))
		snprintf(buf, n, "%s_%s", a->name, a->unit);
	else
		snprintf(buf, n, "%s", a->name);
}

static const char *x_long_name(const char *name)
{
	if (!strcmp(name, UMB_TABLE_AXIS_SPEED_RATIO))
		return "molecular speed ratio s = V / sqrt(2 k T / m) of the free stream";
	if (!strcmp(name, UMB_TABLE_AXIS_TEMP_RATIO))
		return "wall to free-stream temperature ratio T_w / T";
	if (!strcmp(name, "joint_angle"))
		return "joint angle of the moving part (right hand about provenance joint.axis)";
	return name;
}

/* An extra axis as a coordinate variable in its own unit; dataset or -1. */
static hid_t x_axis(hid_t f, const struct umb_table_axis *a)
{
	char name[UMB_TABLE_NAME_LEN + UMB_TABLE_UNIT_LEN + 2];
	hsize_t dim = a->n;
	x_name(a, name, sizeof name);
	hid_t d = h5u_dataset(f, name, 1, &dim, a->nodes);
	if (d < 0)
		return -1;
	if (h5u_attr_str(d, "units", a->unit[0] ? a->unit : "1") ||
	    h5u_attr_str(d, "long_name", x_long_name(a->name)) || h5u_scale(d, name)) {
		H5Dclose(d);
		return -1;
	}
	return d;
}

static int write_all(hid_t f, const struct umb_table *t)
{
	const size_t naz = t->n_az, nel = t->n_el, nc = t->n_channels;
	char title[96], lname[128];
	hid_t d;
	int bad = 0;

	snprintf(title, sizeof title, "Umbra %s table", t->kind);
	bad |= h5u_attr_str(f, "Conventions", "CF-1.8");
	bad |= h5u_attr_str(f, "title", title);
	bad |= h5u_attr_str(f, "source", "umbra " UMBRA_VERSION " (umbra table export --hdf5)");
	bad |= h5u_attr_str(f, "format", "umbra-table");
	bad |= h5u_attr_str(f, "kind", t->kind);
	bad |= h5u_attr_str(f, "frame", "body");
	bad |= h5u_attr_str(f, "direction_convention", direction_note);
	bad |= h5u_attr_str(f, "pole_rule", "a pole row (elevation +-90 deg) is interpolated as "
			    "one node, the mean of its values over azimuth");
	char order[160] = "<channel>";
	for (size_t j = 0; j < t->n_x; j++) {
		char xn[UMB_TABLE_NAME_LEN + UMB_TABLE_UNIT_LEN + 2];
		x_name(&t->x[j], xn, sizeof xn);
		snprintf(order + strlen(order), sizeof order - strlen(order), "[%s]", xn);
	}
	snprintf(order + strlen(order), sizeof order - strlen(order), "[elevation_deg][azimuth_deg]");
	bad |= h5u_attr_str(f, "payload_order", order);
	bad |= h5u_attr_doubles(f, "r_ref_m", t->r_ref_m, 3);
	bad |= h5u_attr_str(f, "r_ref_m_long_name", "torque reference point, body frame (m)");
	bad |= h5u_attr_double(f, "speed_ratio", t->speed_ratio);
	bad |= h5u_attr_double(f, "temp_ratio", t->temp_ratio);

	hid_t az = axis(f, "azimuth_deg", t->az, naz, "azimuth of the direction, body frame");
	hid_t el = axis(f, "elevation_deg", t->el, nel, "elevation of the direction, body frame");
	hid_t xs[UMB_TABLE_MAX_X];
	const size_t nx = t->n_x, ns = nx ? t->n_slices : 1, nd = naz * nel;
	if (az < 0 || el < 0)
		bad = 1;
	for (size_t j = 0; j < nx; j++)
		if ((xs[j] = x_axis(f, &t->x[j])) < 0)
			bad = 1;
	/* [x_0][x_1][el][az]: the payload is direction-major over the slices */
	double *tmp = g_new(double, nd * ns);
	hsize_t dims[2 + UMB_TABLE_MAX_X];
	for (size_t j = 0; j < nx; j++)
		dims[j] = t->x[j].n;
	dims[nx] = nel;
	dims[nx + 1] = naz;
	for (size_t c = 0; !bad && c < nc; c++) {
		const struct umb_table_channel *ch = &t->channels[c];
		for (size_t k = 0; k < ns; k++)
			for (size_t i = 0; i < nd; i++)
				tmp[k * nd + i] = t->data[(i * ns + k) * nc + c];
		if ((d = h5u_dataset(f, ch->name, (int)(2 + nx), dims, tmp)) < 0) {
			bad = 1;
			break;
		}
		long_name(ch->name, lname, sizeof lname);
		bad |= h5u_attr_str(d, "units", ch->unit[0] ? ch->unit : "1");
		bad |= h5u_attr_str(d, "long_name", lname);
		if (ch->name[0] == 'F' || ch->name[0] == 'T')
			bad |= h5u_attr_str(d, "frame", "body");
		for (size_t j = 0; j < nx; j++)
			bad |= h5u_attach(d, xs[j], (unsigned)j);
		bad |= h5u_attach(d, el, (unsigned)nx) || h5u_attach(d, az, (unsigned)nx + 1);
		H5Dclose(d);
	}
	g_free(tmp);
	for (size_t j = 0; j < nx; j++)
		if (xs[j] >= 0)
			H5Dclose(xs[j]);
	if (az >= 0)
		H5Dclose(az);
	if (el >= 0)
		H5Dclose(el);
	hid_t p = h5u_group(f, "provenance");
	for (size_t i = 0; p >= 0 && i < t->n_prov; i++)
		bad |= h5u_attr_str(p, t->prov[i].key, t->prov[i].value);
	if (p >= 0)
		H5Gclose(p);
	else
		bad = 1;
	return bad ? -1 : 0;
}

enum umb_status table_export_hdf5(const struct umb_table *t, const char *path,
				  struct umb_err *err)
{
	if (t->part_count != 1)
		return umb_err_set(err, UMB_ERR_INVALID,
				   "%s: cannot export part %u of %u; merge the parts first", path,
				   t->part_index + 1, t->part_count);
	hid_t f = h5u_create(path, err);
	if (f < 0)
		return UMB_ERR_BACKEND;
	enum umb_status st = h5u_finish(f, write_all(f, t), path, err);
	return st;
}

#else

enum umb_status table_export_hdf5(const struct umb_table *t, const char *path,
				  struct umb_err *err)
{
	(void)t;
	return umb_err_set(err, UMB_ERR_UNSUPPORTED,
			   "%s: this umbra was built without HDF5 (meson setup -Dhdf5=enabled, "
			   "needs libhdf5-dev)", path);
}

#endif
