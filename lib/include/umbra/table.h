/* Umbra: force/torque/area lookup tables over body-frame directions (lib/rt).
 *
 * A table holds, for every node of an azimuth x elevation grid of body-frame
 * directions u *towards* the source (docs/conventions.md: az = atan2(u_y, u_x),
 * el = asin(u_z)), n_channels float64 values ("Fx" in m^2, "Tx" in m^3,
 * "area_lit" in m^2, ...).  The file format is docs/table-format.md.
 *
 * Payload order: data[((iel * n_az + iaz) - d0) * n_channels + ic], i.e.
 * elevation-major, then azimuth, then channel.  The flattened direction
 * index is d = iel * n_az + iaz.
 *
 * Axes are in radians and strictly increasing.  Default full-sphere grid:
 * azimuth -180:STEP:180-STEP deg (the range of atan2), elevation
 * -90:STEP:90 deg (poles included when 90/STEP is an integer).  Other
 * increasing axes (partial ranges, non-uniform spacing) are allowed.
 *
 * Parts (sharding, --shard I/N): a part holds only the contiguous direction
 * range [d0, d1) given by umb_table_part_range(); a whole table has d0 = 0,
 * d1 = n_az * n_el, part_index 0, part_count 1.  Thread count and shard
 * layout are not stored in what makes two tables differ: the same grid,
 * channels, values and provenance give byte-identical files.
 *
 * Life cycle for a generator:
 *   umb_table_new() or umb_table_new_part()  -> zero-filled payload
 *   umb_table_set_prov() for every input and option (never thread count)
 *   fill umb_table_values(t, d) for d in [t->d0, t->d1)
 *   umb_table_write()  (validates, atomic)   or umb_table_prepare() to
 *   interpolate in memory.
 * Life cycle for a simulator:
 *   umb_table_open() -> umb_table_interp() every step -> umb_table_free().
 *
 * Thread safety: a prepared table is read-only; umb_table_interp() may be
 * called from any number of threads at once.
 */
#ifndef UMBRA_TABLE_H
#define UMBRA_TABLE_H

#include <stddef.h>
#include <stdint.h>

#include "umbra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* File format identification (docs/table-format.md). */
#define UMB_TABLE_MAGIC "\x89UTB\r\n\x1a\n" /* 8 bytes */
#define UMB_TABLE_MAGIC_LEN 8
#define UMB_TABLE_VERSION_MAJOR 1
#define UMB_TABLE_VERSION_MINOR 0
/* A table with extra axes (umb_table_add_axis) is written as version 2.0:
 * the 1.0 layout plus an axes section after the provenance and a payload
 * over the extra-axis slices.  A table without extra axes is written as 1.0
 * (the same bytes as before extra axes existed); readers accept both. */
#define UMB_TABLE_VERSION_MAJOR_X 2
#define UMB_TABLE_VERSION_MINOR_X 0

/* Fixed string field sizes in the file, terminating NUL included. */
#define UMB_TABLE_KIND_LEN 16
#define UMB_TABLE_NAME_LEN 32
#define UMB_TABLE_UNIT_LEN 16

/* Kinds. */
#define UMB_TABLE_KIND_SRP "srp"
#define UMB_TABLE_KIND_DRAG "drag"
#define UMB_TABLE_KIND_AREA "area"

/* Standard channel names (use these so that `umbra table get` and the
 * simulator find them): force per unit pressure (m^2, body frame), torque
 * per unit pressure about r_ref_m (m^3, body frame), projected area (m^2). */
#define UMB_TABLE_CH_FX "Fx"
#define UMB_TABLE_CH_FY "Fy"
#define UMB_TABLE_CH_FZ "Fz"
#define UMB_TABLE_CH_TX "Tx"
#define UMB_TABLE_CH_TY "Ty"
#define UMB_TABLE_CH_TZ "Tz"
#define UMB_TABLE_CH_AREA_TOTAL "area_total"
#define UMB_TABLE_CH_AREA_LIT "area_lit"

/* Extra axes beyond (az, el) (docs/table-format.md, "Extra axes"): at most
 * UMB_TABLE_MAX_X of them, a table with extra axes has at most
 * UMB_TABLE_X_MAX_CHANNELS channels.  Standard names: */
#define UMB_TABLE_MAX_X 2
#define UMB_TABLE_X_MAX_CHANNELS 64
#define UMB_TABLE_X_MAX_NODES 100000u
#define UMB_TABLE_AXIS_SPEED_RATIO "speed_ratio" /* molecular speed ratio s, unit "1" */
#define UMB_TABLE_AXIS_TEMP_RATIO "temp_ratio"   /* T_wall / T_freestream, unit "1" */

/* One extra axis: name, unit, strictly increasing finite nodes (in its unit). */
struct umb_table_axis {
	char name[UMB_TABLE_NAME_LEN];
	char unit[UMB_TABLE_UNIT_LEN];
	size_t n;
	double *nodes; /* [n], owned by the table */
};

struct umb_table_channel {
	char name[UMB_TABLE_NAME_LEN]; /* "Fx", ..., NUL-terminated */
	char unit[UMB_TABLE_UNIT_LEN]; /* "m^2", "m^3", NUL-terminated */
};

/* One provenance entry (strings owned by the table). */
struct umb_table_prov {
	char *key;
	char *value;
};

/* Interpolation method, OR-ed with at most one out-of-range policy.
 * Out of range means outside a partial grid: azimuth outside [az_0, az_last]
 * when the azimuth axis does not close the circle, elevation below el_0 or
 * above el_last. */
enum umb_interp {
	UMB_INTERP_BILINEAR = 0x0,     /* bilinear in (az, el) */
	UMB_INTERP_BICUBIC = 0x1,      /* Catmull-Rom in az and el (C1, third order, across the poles) */
	UMB_INTERP_METHOD_MASK = 0x0f,

	UMB_INTERP_CLAMP = 0x00,       /* default: use the nearest edge node value(s) */
	UMB_INTERP_EXTRAPOLATE = 0x10, /* extend the edge cell linearly */
	UMB_INTERP_STRICT = 0x20,      /* return UMB_ERR_RANGE, out untouched */
	UMB_INTERP_POLICY_MASK = 0xf0,
};

struct umb_table {
	char kind[UMB_TABLE_KIND_LEN];     /* "srp" | "drag" | "area" */

	size_t n_az;
	double *az;                        /* [n_az] azimuth (rad), strictly increasing, span < 2 pi */
	size_t n_el;
	double *el;                        /* [n_el] elevation (rad), strictly increasing, in [-pi/2, pi/2] */

	size_t n_channels;
	struct umb_table_channel *channels; /* [n_channels] */

	/* Payload of the directions [d0, d1), d = iel * n_az + iaz:
	 * data[(d - d0) * n_channels + ic].  float64, finite. */
	double *data;
	size_t d0, d1;
	uint32_t part_index;               /* 0 .. part_count-1 */
	uint32_t part_count;               /* 1 for a whole table */

	double r_ref_m[3];                 /* torque reference point (m, body frame) */
	double speed_ratio;                /* drag: molecular speed ratio s; 0 if not relevant */
	double temp_ratio;                 /* drag: T_wall / T_freestream; 0 if not relevant */

	size_t n_prov;
	struct umb_table_prov *prov;       /* [n_prov], sorted by key (strcmp) */

	/* Derived by umb_table_prepare() (also done by the readers); do not set. */
	int prepared;
	int az_wrap;                       /* azimuth axis closes the circle */
	int az_uniform, el_uniform;        /* constant step (within 1e-9 rel) */
	double az_step, el_step;           /* rad, when uniform */
	int pole_lo, pole_hi;              /* el[0] == -pi/2, el[n_el-1] == +pi/2 */
	double *pole_avg;                  /* [2][n_channels] south, north pole-row means */
	double az_inv_step, el_inv_step;   /* 1/step (1/rad), when uniform (added in 1.0: faster lookup) */
	int direct_bilinear;               /* whole table, uniform axes, azimuth closing the circle
					    * from az[0] in [-pi, pi), n_el >= 2: bilinear lookups
					    * take the direct path (same results, fewer steps) */

	/* Extra axes (n_x = 0 for a plain azimuth x elevation table).  The
	 * payload then holds, for every direction, the n_channels values of
	 * each of the n_slices = prod(x[j].n) slices (so the neighbours of a
	 * lookup in the extra axes share cache lines):
	 * data[((d - d0) * n_slices + k) * n_channels + ic], slice k =
	 * i_0 * x[1].n + i_1 (first extra axis slowest). */
	size_t n_x;
	struct umb_table_axis x[UMB_TABLE_MAX_X];
	size_t n_slices;                   /* 1 without extra axes */
	struct umb_table *slice_;          /* [n_slices] prepared views (private) */
	struct umb_table *pair_;           /* [n_slices] views of slices k and k + 1 along the last
					    * extra axis as 2 n_channels channels (private; the
					    * last node of that axis has none) */
	size_t node_stride;                /* doubles from one direction's values to the next:
					    * n_channels, n_slices n_channels in a slice view
					    * (set by umb_table_prepare) */

	/* Storage (private). */
	void *map_;
	size_t map_len_;
	unsigned owns_;
};

/* ---- grid specs ---------------------------------------------------------- */

enum umb_table_axis_id {
	UMB_TABLE_AXIS_AZ = 0,
	UMB_TABLE_AXIS_EL = 1,
};

/* Parse a grid spec "START:STEP:END" (degrees) into radians.
 * END is included when it lies on the grid within 1e-9 steps.  A single
 * number "A" gives one node.  Errors (UMB_ERR_PARSE / UMB_ERR_RANGE, with a
 * message quoting text): malformed numbers, zero or negative step, END <
 * START (empty range), azimuth span > 360 deg, elevation outside [-90, 90].
 * An azimuth span of exactly 360 deg drops END (it repeats START).
 * text: the spec; axis: which axis (for the range rules);
 * out_rad: set to a malloc'ed array (free()) of *n_out values.
 * Outputs untouched on failure. */
enum umb_status umb_table_grid_parse(const char *text, enum umb_table_axis_id axis,
				     double **out_rad, size_t *n_out, struct umb_err *err);

/* Parse the nodes of an extra axis "START:STEP:END" (or one number "V",
 * one node) in the axis' own unit: END is included when it lies on the grid
 * within 1e-9 steps (and is then exactly END).  what: name for messages
 * (e.g. "--speed-ratio"); every node must be > min (>= min when
 * min_inclusive).  Errors (UMB_ERR_PARSE / UMB_ERR_RANGE, message quoting
 * what and text): malformed numbers, zero or negative step, END < START
 * (empty range), a node below the minimum (non-positive speed ratio), more
 * than UMB_TABLE_X_MAX_NODES nodes.  out: malloc'ed (free()), *n_out nodes;
 * *is_range (may be NULL): 1 for START:STEP:END, 0 for one number.
 * Outputs untouched on failure. */
enum umb_status umb_table_range_parse(const char *text, const char *what, double min,
				      int min_inclusive, double **out, size_t *n_out, int *is_range,
				      struct umb_err *err);

/* Default full-sphere axis for a step (degrees): azimuth -180:step:<180,
 * elevation -90:step:90.  Same outputs and errors as umb_table_grid_parse. */
enum umb_status umb_table_grid_full(enum umb_table_axis_id axis, double step_deg,
				    double **out_rad, size_t *n_out, struct umb_err *err);

/* ---- construction --------------------------------------------------------- */

/* Create a whole table with a zero-filled payload.
 * kind: "srp" | "drag" | "area" (any string shorter than UMB_TABLE_KIND_LEN
 * is accepted); az, el: axes (rad), copied, must be strictly increasing
 * with az span < 2 pi and el in [-pi/2, pi/2]; channels: [n_channels], copied.
 * r_ref_m, speed_ratio, temp_ratio are zero; set them directly.
 * Returns UMB_ERR_INVALID (message names the bad element) or UMB_ERR_NOMEM. */
enum umb_status umb_table_new(const char *kind, const double *az, size_t n_az,
			      const double *el, size_t n_el,
			      const struct umb_table_channel *channels, size_t n_channels,
			      struct umb_table **out, struct umb_err *err);

/* Same, for part part_index of part_count: holds directions [d0, d1) from
 * umb_table_part_range(n_az * n_el, part_index, part_count). */
enum umb_status umb_table_new_part(const char *kind, const double *az, size_t n_az,
				   const double *el, size_t n_el,
				   const struct umb_table_channel *channels, size_t n_channels,
				   uint32_t part_index, uint32_t part_count,
				   struct umb_table **out, struct umb_err *err);

/* Direction range of part i of n over n_dirs directions:
 * d0 = floor(i n_dirs / n), d1 = floor((i+1) n_dirs / n). */
void umb_table_part_range(size_t n_dirs, uint32_t i, uint32_t n, size_t *d0, size_t *d1);

/* Free a table (unmaps a mapped file); accepts NULL. */
void umb_table_free(struct umb_table *t);

/* Add an extra axis (after umb_table_new*, before filling; the payload is
 * re-made zero-filled over the slices).  name: 1 to 31 bytes, not a name
 * already used; unit: below 16 bytes; nodes: [n] finite, strictly
 * increasing, 1 <= n <= UMB_TABLE_X_MAX_NODES, copied.  At most
 * UMB_TABLE_MAX_X axes and UMB_TABLE_X_MAX_CHANNELS channels.
 * Returns UMB_ERR_INVALID naming what is wrong, or UMB_ERR_NOMEM. */
enum umb_status umb_table_add_axis(struct umb_table *t, const char *name, const char *unit,
				   const double *nodes, size_t n, struct umb_err *err);

/* Index of the extra axis called name, or -1. */
int umb_table_axis_index(const struct umb_table *t, const char *name);

/* Values of direction d (d0 <= d < d1) in slice k (k < n_slices), or NULL.
 * umb_table_values() is slice 0. */
double *umb_table_values_x(struct umb_table *t, size_t k, size_t d);
const double *umb_table_values_x_const(const struct umb_table *t, size_t k, size_t d);

/* Node indices i_j of slice k (i[n_x]). */
void umb_table_slice_index(const struct umb_table *t, size_t k, size_t *i);

/* Number of grid directions n_az * n_el. */
size_t umb_table_n_dirs(const struct umb_table *t);

/* Pointer to the n_channels values of direction d (d0 <= d < d1), or NULL. */
double *umb_table_values(struct umb_table *t, size_t d);
const double *umb_table_values_const(const struct umb_table *t, size_t d);

/* Unit direction u_b (body frame, towards the source) and its az, el (rad)
 * of grid direction d (any d < n_dirs).  Any output may be NULL.  At the
 * poles u_b is exactly (0, 0, +-1). */
void umb_table_dir(const struct umb_table *t, size_t d, double u_b[3],
		   double *az_rad, double *el_rad);

/* Index of the channel called name, or -1. */
int umb_table_channel_index(const struct umb_table *t, const char *name);

/* Set (insert or replace) a provenance entry; kept sorted by key.  key:
 * non-empty, no NUL; value: any text.  Returns UMB_ERR_INVALID / NOMEM. */
enum umb_status umb_table_set_prov(struct umb_table *t, const char *key, const char *value,
				   struct umb_err *err);

/* Value of a provenance entry, or NULL. */
const char *umb_table_get_prov(const struct umb_table *t, const char *key);

/* Validate (finite payload, monotonic axes) and compute the derived fields
 * (wrap, uniform steps, pole means) needed by umb_table_interp().  Call again
 * after changing the payload.  Returns UMB_ERR_INVALID naming the element. */
enum umb_status umb_table_prepare(struct umb_table *t, struct umb_err *err);

/* ---- interpolation -------------------------------------------------------- */

/* Interpolate every channel at a body-frame direction.
 * u_b: direction towards the source (body frame, need not be unit, not zero);
 * method: UMB_INTERP_BILINEAR or UMB_INTERP_BICUBIC, OR-ed with a policy
 * (UMB_INTERP_CLAMP default, UMB_INTERP_EXTRAPOLATE, UMB_INTERP_STRICT);
 * out_channels: [n_channels] values in the channels' units.
 * Poles: every node of a pole row (el = +-90 deg) is the same physical
 * direction, so the row is replaced by its mean (pole_avg): the result is
 * continuous at and around the pole, whatever the azimuth.  The azimuth
 * wraps across the seam when the axis closes the circle.
 * No allocation, no I/O; thread-safe.  Returns UMB_ERR_INVALID (zero or
 * non-finite u_b, table not prepared or a part), UMB_ERR_RANGE (outside a
 * partial grid with UMB_INTERP_STRICT); out_channels untouched on failure. */
enum umb_status umb_table_interp(const struct umb_table *t, const double u_b[3],
				 enum umb_interp method, double *out_channels);

/* Interpolate a table with extra axes at a direction and the coordinates
 * x[j] on extra axis j (x[n_x], in the axes' units): the direction as
 * umb_table_interp() in every bracketing slice, then linear in each extra
 * axis.  Outside an extra axis the policy applies as for a partial grid
 * (CLAMP: the end node, EXTRAPOLATE: the end cell extended linearly,
 * STRICT: UMB_ERR_RANGE).  A single-node axis is constant.  A table without
 * extra axes ignores x (may be NULL).  umb_table_interp() on a table with
 * extra axes returns UMB_ERR_INVALID.  No allocation; thread-safe;
 * out_channels untouched on failure. */
enum umb_status umb_table_interp_x(const struct umb_table *t, const double u_b[3],
				   const double *x, enum umb_interp method, double *out_channels);

/* Same at azimuth/elevation (rad) of the direction towards the source. */
enum umb_status umb_table_interp_azel(const struct umb_table *t, double az_rad, double el_rad,
				      enum umb_interp method, double *out_channels);

/* ---- files ---------------------------------------------------------------- */

/* CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320), table driven.
 * Start with crc = 0; chain by passing the previous result.  umb_crc32(0,
 * "123456789", 9) == 0xCBF43926. */
uint32_t umb_crc32(uint32_t crc, const void *buf, size_t len);

/* Encode a table (whole or part) into a malloc'ed buffer (free()).  The
 * same table gives the same bytes.  Validates like umb_table_prepare. */
enum umb_status umb_table_encode(const struct umb_table *t, void **buf, size_t *len,
				 struct umb_err *err);

/* Write a table (whole or part) to path atomically: temporary file in the
 * same folder, fsync, rename.  Returns UMB_ERR_IO naming the file. */
enum umb_status umb_table_write(const struct umb_table *t, const char *path,
				struct umb_err *err);

/* Open flags. */
enum {
	UMB_TABLE_OPEN_MMAP = 0x1, /* memory-map the file (payload used in place) */
};

/* Read a table file.  Refuses (UMB_ERR_FORMAT, message naming the file and
 * the byte offset) a truncated file, wrong magic, an unknown newer major
 * version, a bad CRC, NaN/Inf in the payload, non-monotonic axes; UMB_ERR_IO
 * if it cannot be read.  The table is prepared.  flags: 0 or
 * UMB_TABLE_OPEN_MMAP.  Parts open too (part_count > 1). */
enum umb_status umb_table_open(const char *path, unsigned flags, struct umb_table **out,
			       struct umb_err *err);

/* Same from memory (copied).  name: used in messages (e.g. the file name). */
enum umb_status umb_table_read_mem(const void *buf, size_t len, const char *name,
				   struct umb_table **out, struct umb_err *err);

/* Merge parts into the whole table.  Every part must have the same axes,
 * channels, kind, reference point, flow parameters and provenance, the same
 * part_count, and together cover [0, n_dirs) exactly once (any order).
 * The result is byte-identical (umb_table_encode) to the one-process table.
 * Returns UMB_ERR_INVALID naming the part and what differs. */
enum umb_status umb_table_merge(const struct umb_table *const *parts, size_t n_parts,
				struct umb_table **out, struct umb_err *err);

/* Read the part files (CRC checked), merge, write out_path atomically. */
enum umb_status umb_table_merge_files(const char *const *paths, size_t n_paths,
				      const char *out_path, struct umb_err *err);

/* ---- exports (docs/table-format.md) --------------------------------------- */

/* CSV: header "az_deg,el_deg,<name> [<unit>],...", one row per direction in
 * d order, %.17g.  Atomic.  Whole tables only. */
enum umb_status umb_table_export_csv(const struct umb_table *t, const char *path,
				     struct umb_err *err);

/* SPAD tabulated area-vector file (GMAT SPADSRPFile / SPADDragFile, STK
 * SPAD), analysis type "Area": header, then one "az el Ax Ay Az [Tx Ty Tz]"
 * row (deg, m^2, m^3) per direction, torque columns when the table has
 * Tx Ty Tz.  SRP and area tables: the record at d holds F_n(d), T_n(d).
 * Drag tables: the record at d holds -F_n(-d), -T_n(-d), because GMAT
 * looks the drag file up at -v_rel and negates the vector; needs an even
 * number of azimuth nodes.  Full-sphere uniform grids only, whole tables
 * only; UMB_ERR_UNSUPPORTED otherwise (also for a table with extra axes:
 * see umb_table_export_spad_slice).  Atomic. */
enum umb_status umb_table_export_spad(const struct umb_table *t, const char *path,
				      struct umb_err *err);

/* The same for slice k of a table with extra axes (k < n_slices; the
 * slice's own pole means), one SPAD file per extra-axis node: SPAD (GMAT,
 * STK's area-vector file) has no axis beyond azimuth and elevation.  A
 * table without extra axes has only k = 0 (then the same as
 * umb_table_export_spad).  Errors as umb_table_export_spad, UMB_ERR_INVALID
 * for k out of range. */
enum umb_status umb_table_export_spad_slice(const struct umb_table *t, size_t k, const char *path,
					    struct umb_err *err);

#ifdef __cplusplus
}
#endif

#endif
