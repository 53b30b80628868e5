/* Internal to lib/rt/sim*.c: the surface loads from the tables
 * (sim_loads.c), shared with the step of sim.c. */
#ifndef UMBRA_SIM_INTERNAL_H
#define UMBRA_SIM_INTERNAL_H

#include "umbra/sim.h"

#define UMB_SIM_MAX_CHANNELS 64

/* How a table makes a force: its force/torque channels, or (area table) the
 * reference-area law with coefficient coef and centre-of-pressure offset. */
struct umb_sim_table_use {
	const struct umb_table *t;
	const int *ch_idx;   /* Fx..Tz */
	int area_ch;         /* area_lit or -1 */
	int is_area;
	double coef;         /* cd or cr */
	const double *cp_offset_b_m;
};

struct umb_sim_table_use umb_sim_srp_use(const struct umb_sim_sc *sc);
struct umb_sim_table_use umb_sim_ir_use(const struct umb_sim_sc *sc);
struct umb_sim_table_use umb_sim_drag_use(const struct umb_sim_sc *sc);

/* Table force and torque about the CoM for pressure p along direction u_b
 * (towards the source); *area_m2 (may be NULL): the interpolated area_lit
 * or NaN.  p = 0 only looks the area up (f_b, tq_b untouched). */
enum umb_status umb_sim_table_load(const struct umb_sim *sim, const struct umb_sim_table_use *use,
				   const struct umb_rb_body *body, const double u_b[3], const double *x,
				   double p, double f_b[3], double tq_b[3], double *area_m2, struct umb_err *err);

/* Albedo sources into the SRP table: each source u_e (ECEF) of irradiance E
 * pushes with E / c from its direction (umbra/albedo.h). */
struct umb_sim_albedo_acc {
	const struct umb_sim *sim;
	const struct umb_sim_sc *sc;
	double dcm_be[3][3]; /* body from ECEF */
	double f_b[3], t_b[3];
	enum umb_status st;
	struct umb_err *err;
	struct umb_sim_table_use use; /* the SRP table, or the infrared one for Earth infrared */
};

/* Callback of umb_albedo_sources / umb_earth_ir_irradiance: one source
 * into the accumulator ctx (struct umb_sim_albedo_acc). */
void umb_sim_albedo_source(void *ctx, const double u_e[3], double e_W_m2);

/* Surface loads of the bodies with their own tables (umb_sim_sc.body_tables). */
enum umb_status umb_sim_body_surface_loads(const struct umb_sim *sim, struct umb_sim_sc *sc, struct umb_err *err);

#endif
