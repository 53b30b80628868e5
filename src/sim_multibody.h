/* umbra sim: multi-body spacecraft from [body:NAME] / [tank:NAME] groups
 * (src/sim_multibody.c), their joint drives and output channels. */
#ifndef UMBRA_TOOL_SIM_MULTIBODY_H
#define UMBRA_TOOL_SIM_MULTIBODY_H

#include <glib.h>

#include "umbra/multibody.h"
#include "umbra/sim.h"
#include "umbra/thrusters.h"
#include "scenario.h"

struct sim_mb;

/* Build spacecraft name's multi-body system on the hub (its [spacecraft]
 * mass properties and wheels).  Without body or tank groups *out and
 * *mb_out are NULL (a rigid spacecraft).  Errors name the scenario group
 * and key; nothing is kept then. */
enum umb_status sim_mb_build(const struct scenario *sc, const char *name, const struct umb_rb_body *hub,
			     struct sim_mb **out, struct umb_mb **mb_out, struct umb_err *err);
void sim_mb_free(struct sim_mb *m);

/* Some [body:NAME] of spacecraft name gives key (e.g. srp_table). */
int sim_mb_body_gives(const struct scenario *sc, const char *name, const char *key);

/* The surface tables of the bodies ([body:NAME] srp_table / drag_table, part
 * tables of umbra tables --part) and the hub's joint table ([multibody]
 * joint_table_body): loaded, checked against the joints and put into
 * cfg->body_tables / joint_table_pos_off (m keeps the tables).  cfg->mb
 * must be m's system; cfg->srp / cfg->drag the hub's tables.  Errors name
 * the scenario group and key. */
enum umb_status sim_mb_tables(const struct scenario *sc, const char *name, struct sim_mb *m,
			      struct umb_sim_sc *cfg, struct umb_err *err);

/* The propellant of [thrusters] (state t, NULL: no thrusters) on the
 * multi-body spacecraft mb: carried by the body [multibody] propellant_body
 * names (hub, the default, or a [body:NAME]), a point mass at [thrusters]
 * tank_position_m in that body's frame (umb_thr_set_carrier).  Errors name
 * the group and key: an unknown body, a tank's or a flexible body, a load
 * not less than the body's mass or one whose burning leaves the body
 * without a positive definite inertia. */
enum umb_status sim_mb_propellant(const struct scenario *sc, const char *name, const struct sim_mb *m,
				  struct umb_mb *mb, const struct umb_rb_body *hub, struct umb_thr *t,
				  struct umb_err *err);

/* umb_sim_sc.mb_command: the drive profiles at t_s (ctx: the struct sim_mb). */
void sim_mb_command(void *ctx, double t_s, struct umb_mb_loads *loads);

/* Output channels whose columns depend on the bodies. */
struct sim_mb_channel {
	const char *name, *unit, *doc;
};
const struct sim_mb_channel *sim_mb_channels(size_t *n);
const struct sim_mb_channel *sim_mb_channel_find(const char *name);
/* Column names of channel ch (m may be NULL: a rigid spacecraft) appended to cols. */
void sim_mb_columns(const struct sim_mb *m, const char *ch, GPtrArray *cols);
/* Values of channel ch in column order (at most max); returns the count. */
size_t sim_mb_values(const struct sim_mb *m, struct umb_sim_sc *s, const char *ch, double *v, size_t max);

#endif
