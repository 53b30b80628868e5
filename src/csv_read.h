/* Reading the simulator's CSV output: '#' comment lines, one header row of
 * column names, then numeric rows. */
#ifndef UMBRA_TOOL_CSV_READ_H
#define UMBRA_TOOL_CSV_READ_H

#include <stddef.h>

#include <glib.h>

struct csv {
	char **cols;   /* column names, NULL-terminated */
	int ncols;
	GArray *v;     /* rows x ncols doubles, row major */
	size_t rows;
};

/* Read path into c; errors (named with file and line) go to stderr as
 * "umbra <cmd>: ..."; returns 0 or -1 (c is then still safe to csv_free). */
int csv_read(const char *path, struct csv *c, const char *cmd);
void csv_free(struct csv *c);

/* Unit of a column from its name suffix, the convention of umbra sim's CSV
 * (rate_b_x_rad_s -> "rad/s"); "" when there is none. */
const char *csv_column_unit(const char *col);

#endif
