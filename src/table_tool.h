/* umbra table: sub-subcommands (src/table_*.c) and helpers they share. */
#ifndef UMBRA_TOOL_TABLE_H
#define UMBRA_TOOL_TABLE_H

#include "umbra/table.h"

/* umbra table info | get | export | merge; argv[0] is the sub-subcommand. */
int table_info(int argc, char **argv);
int table_get(int argc, char **argv);
int table_export(int argc, char **argv);
int table_merge(int argc, char **argv);

/* HDF5 export (src/table_hdf5.c).  Without the hdf5 feature it returns
 * UMB_ERR_UNSUPPORTED.  Written atomically. */
enum umb_status table_export_hdf5(const struct umb_table *t, const char *path,
				  struct umb_err *err);

/* Values of a table at a direction, grouped the way `table get` prints them.
 * Missing groups have has_* = 0.  area_m2 is the lit projected area
 * (area_lit) when present, else area_total. */
struct table_sample {
	double force_m2[3];
	double torque_m3[3];
	double area_m2;
	double area_total_m2;
	int has_force, has_torque, has_area, has_area_total;
};
void table_sample_group(const struct umb_table *t, const double *values, struct table_sample *s);

/* --at NAME=VALUE (NULL-terminated at[], may be NULL) for every extra axis
 * of t into x[n_x] (umbra table get, umbra plot); TOOL_EXIT_USAGE with a
 * message of cmd naming the axis, its nodes or the option otherwise. */
int table_parse_at(const char *cmd, const struct umb_table *t, const char *path, char **at, double *x);

#endif
