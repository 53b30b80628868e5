/* Closed-loop simulation: environment, table disturbances, controller and
 * integration over one external step (see umbra/sim.h). */
#include "umbra/sim.h"
#include "umbra/earth_ir.h"
#include "sim_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "umbra/cnum.h"
#include "umbra/eclipse.h"
#include "umbra/ephem.h"
#include "umbra/orbit.h"
#include "umbra/vecmath.h"

/* umb_sim_sc.drag_axis: what an extra axis of the drag table is looked up at */
enum { DRAG_AXIS_SPEED = 0, DRAG_AXIS_TEMP = 1, DRAG_AXIS_JOINT = 2 };
/* Fixed-step substeps per external step beyond which a run is refused: 1e6
 * RK4 steps of a 13-state body cost ~1 s of CPU per external step. */
#define UMB_SIM_MAX_SUBSTEPS 1e6
#define GM_SUN_M3_S2 1.32712440018e20   /* IAU 2015 / DE430 */
#define GM_MOON_M3_S2 4.9028e12         /* DE430: 4902.800066 km^3/s^2 */
/* Earth rotation rate along the ERA (rad/s): 2 pi 1.00273781191135448 / 86400 */
#define ERA_RATE_RAD_S (2.0 * M_PI * 1.00273781191135448 / 86400.0)

const char *umb_sim_model_name(enum umb_sim_model m)
{
	static const char *const names[UMB_SIMP_COUNT] = {
		"frames", "ephemerides", "eclipse", "atmosphere", "magnetic_field",
		"tables", "gravity_gradient", "sensors_control", "integration_gravity",
	};
	return (unsigned)m < UMB_SIMP_COUNT ? names[m] : "?";
}

enum umb_status umb_sim_init(struct umb_sim *sim, const struct umb_sim_env *env,
			     const struct umb_time *epoch, double dt_s, enum umb_ode_method method,
			     double h_s, double rtol, double atol, size_t cap_sc, struct umb_err *err)
{
	enum umb_status st;
	if (!(dt_s > 0) || !isfinite(dt_s))
		return umb_err_set(err, UMB_ERR_INVALID, "external step must be positive (got %g s)", dt_s);
	if (!(h_s > 0) || h_s > dt_s * (1 + 1e-12))
		return umb_err_set(err, UMB_ERR_INVALID,
				   "integrator step %g s must be positive and not larger than the external step %g s",
				   h_s, dt_s);
	if (method == UMB_ODE_RK4 && dt_s / h_s > UMB_SIM_MAX_SUBSTEPS)
		return umb_err_set(err, UMB_ERR_RANGE,
				   "integrator step %g s needs %.3g RK4 substeps per external step of %g s "
				   "(at most %.0f): the run would take days; use a larger internal step",
				   h_s, dt_s / h_s, dt_s, UMB_SIM_MAX_SUBSTEPS);
	if (cap_sc == 0)
		return umb_err_set(err, UMB_ERR_INVALID, "need room for at least one spacecraft");
	if (env->gravity && (env->gravity_degree < 0 || env->gravity_degree > env->gravity->nmax ||
			     env->gravity_order < 0 || env->gravity_order > env->gravity_degree))
		return umb_err_set(err, UMB_ERR_INVALID, "gravity degree %d / order %d outside the model (max %d)",
				   env->gravity_degree, env->gravity_order, env->gravity->nmax);
	memset(sim, 0, sizeof *sim);
	sim->sc = calloc(cap_sc, sizeof *sim->sc);
	if (!sim->sc)
		return umb_err_set(err, UMB_ERR_NOMEM, "out of memory");
	if (env->gravity) {
		st = umb_gravity_workspace_init(&sim->gws, env->gravity_degree > 0 ? env->gravity_degree : 1, err);
		if (st) {
			free(sim->sc);
			sim->sc = NULL;
			return st;
		}
	}
	sim->env = env;
	sim->epoch = *epoch;
	sim->dt_s = dt_s;
	sim->method = method;
	sim->h_s = h_s;
	sim->rtol = rtol;
	sim->atol = atol;
	sim->cap_sc = cap_sc;
	sim->rc2i_t_s = -INFINITY;
	sim->eph_t_s[0] = INFINITY; /* no interpolation interval yet */
	sim->eph_t_s[1] = -INFINITY;
	if (umb_time_decimal_year(epoch, &sim->decimal_year, err))
		sim->decimal_year = 2000.0 + (epoch->tt[0] - UMB_JD_J2000 + epoch->tt[1]) / 365.25;
	return UMB_OK;
}

void umb_sim_finish(struct umb_sim *sim)
{
	if (!sim)
		return;
	for (size_t i = 0; i < sim->n_sc; i++) {
		struct umb_sim_sc *sc = &sim->sc[i];
		umb_ode_finish(&sc->ode);
		free(sc->y);
		umb_mb_free(sc->mb);
		for (size_t k = 0; k < sc->n_comps; k++) {
			sc->comps[k].type->finish(sc->comps[k].state);
			free(sc->comps[k].state);
		}
		free(sc->comps);
	}
	free(sim->sc);
	sim->sc = NULL;
	umb_gravity_workspace_finish(&sim->gws);
}

/* Channel indices of the force and torque in a table (t may be NULL), or
 * of the area of an area table (*is_area set); *area_ch: area_lit or -1. */
static enum umb_status resolve_channels(const struct umb_table *t, const char *what, int idx[6],
					int *area_ch, int *is_area, struct umb_err *err)
{
	static const char *const names[6] = { "Fx", "Fy", "Fz", "Tx", "Ty", "Tz" };
	*area_ch = -1;
	*is_area = 0;
	if (!t)
		return UMB_OK;
	if (t->n_channels > UMB_SIM_MAX_CHANNELS || t->part_count != 1 || !t->prepared)
		return umb_err_set(err, UMB_ERR_INVALID, "%s table: not a prepared whole table of at most %d channels",
				   what, UMB_SIM_MAX_CHANNELS);
	*area_ch = umb_table_channel_index(t, UMB_TABLE_CH_AREA_LIT);
	if (!strcmp(t->kind, UMB_TABLE_KIND_AREA)) {
		*is_area = 1;
		if (*area_ch < 0)
			return umb_err_set(err, UMB_ERR_INVALID, "%s area table has no channel %s", what,
					   UMB_TABLE_CH_AREA_LIT);
		return UMB_OK;
	}
	for (int i = 0; i < 6; i++) {
		idx[i] = umb_table_channel_index(t, names[i]);
		if (idx[i] < 0)
			return umb_err_set(err, UMB_ERR_INVALID, "%s table has no channel %s", what, names[i]);
	}
	return UMB_OK;
}

/* What the extra axes of the tables are looked up at: the SRP table has
 * none (umb_table_interp_x with NULL coordinates); the drag table's
 * speed_ratio at the step's speed ratio, temp_ratio at wall_temp_K / T. */
static enum umb_status resolve_drag_axes(struct umb_sim_sc *sc, struct umb_err *err)
{
	if (sc->srp && sc->srp->n_x &&
	    !(sc->joint_table_pos_off && sc->srp->n_x == 1 && !strcmp(sc->srp->x[0].name, "joint_angle")))
		return umb_err_set(err, UMB_ERR_INVALID,
				   "SRP table has the extra axis '%s': the simulator looks up SRP tables "
				   "over directions only, or over the joint_angle of a multi-body joint",
				   sc->srp->x[0].name);
	if (sc->srp && sc->srp->n_x && sc->albedo_force)
		return umb_err_set(err, UMB_ERR_INVALID, "the clustered albedo force does not take an SRP table "
				   "over the joint angle");
	if (!sc->drag)
		return UMB_OK;
	for (size_t j = 0; j < sc->drag->n_x; j++) {
		const char *name = sc->drag->x[j].name;
		if (sc->joint_table_pos_off && !strcmp(name, "joint_angle")) {
			sc->drag_axis[j] = DRAG_AXIS_JOINT;
		} else if (!strcmp(name, UMB_TABLE_AXIS_SPEED_RATIO)) {
			sc->drag_axis[j] = DRAG_AXIS_SPEED;
		} else if (!strcmp(name, UMB_TABLE_AXIS_TEMP_RATIO)) {
			if (!(sc->wall_temp_K > 0) || !isfinite(sc->wall_temp_K))
				return umb_err_set(err, UMB_ERR_INVALID,
						   "drag table has the extra axis temp_ratio (T_wall / T): "
						   "give the wall temperature (wall_temp_K > 0)");
			sc->drag_axis[j] = DRAG_AXIS_TEMP;
		} else {
			return umb_err_set(err, UMB_ERR_INVALID,
					   "drag table has the extra axis '%s': the simulator knows speed_ratio "
					   "and temp_ratio (and joint_angle of a multi-body joint)", name);
		}
	}
	return UMB_OK;
}

/* The bodies' own tables: force/torque channels in the standard order
 * (Fx..Tz first, as every srp/drag table writes them), no extra axis or
 * joint_angle alone. */
static enum umb_status check_body_tables(const struct umb_sim_sc *sc, struct umb_err *err)
{
	static const char *const names[6] = { UMB_TABLE_CH_FX, UMB_TABLE_CH_FY, UMB_TABLE_CH_FZ,
					       UMB_TABLE_CH_TX, UMB_TABLE_CH_TY, UMB_TABLE_CH_TZ };
	if (sc->n_body_tables && !sc->mb)
		return umb_err_set(err, UMB_ERR_INVALID, "body tables without a multi-body system");
	for (size_t i = 0; i < sc->n_body_tables; i++) {
		const struct umb_sim_body_table *bt = &sc->body_tables[i];
		if (bt->body < 1 || bt->body > umb_mb_body_count(sc->mb))
			return umb_err_set(err, UMB_ERR_INVALID, "body table %zu: no body %zu", i + 1, bt->body);
		const struct umb_table *t[2] = { bt->srp, bt->drag };
		for (int k = 0; k < 2; k++) {
			if (!t[k])
				continue;
			if (!t[k]->prepared || t[k]->n_channels < 6 || t[k]->n_channels > UMB_SIM_MAX_CHANNELS)
				return umb_err_set(err, UMB_ERR_INVALID, "body %zu: %s table is not a force table", bt->body,
						   k ? "drag" : "SRP");
			for (int c = 0; c < 6; c++)
				if (strcmp(t[k]->channels[c].name, names[c]))
					return umb_err_set(err, UMB_ERR_INVALID, "body %zu: %s table has no channel %s "
							   "in place %d (a force table, not an area table)", bt->body,
							   k ? "drag" : "SRP", names[c], c + 1);
			if (t[k]->n_x > 1 || (t[k]->n_x == 1 && (strcmp(t[k]->x[0].name, "joint_angle") ||
								 !bt->joint_pos_off)))
				return umb_err_set(err, UMB_ERR_INVALID, "body %zu: %s table has the extra axis '%s' "
						   "(a body's table is over directions, or over its joint_angle)",
						   bt->body, k ? "drag" : "SRP", t[k]->x[0].name);
		}
	}
	return UMB_OK;
}

enum umb_status umb_sim_add_spacecraft(struct umb_sim *sim, const struct umb_sim_sc *config,
				       const double r_i[3], const double v_i[3], const double q_bi[4],
				       const double w_b[3], const double *h_w, size_t *index,
				       struct umb_err *err)
{
	struct umb_sim_sc *sc;
	double qn = umb_q_norm(q_bi);
	enum umb_status st;

	if (sim->n_sc >= sim->cap_sc)
		return umb_err_set(err, UMB_ERR_INVALID, "more spacecraft than the capacity %zu", sim->cap_sc);
	if (!(fabs(qn - 1.0) <= 1e-6))
		return umb_err_set(err, UMB_ERR_INVALID, "initial quaternion is not a unit quaternion (|q| = %.9g)", qn);
	for (int i = 0; i < 3; i++)
		if (!isfinite(r_i[i]) || !isfinite(v_i[i]) || !isfinite(w_b[i]))
			return umb_err_set(err, UMB_ERR_INVALID, "initial state is not finite");
	if (umb_v3_norm(r_i) < 1e5)
		return umb_err_set(err, UMB_ERR_INVALID, "initial position %.3g m is inside the Earth", umb_v3_norm(r_i));
	sc = &sim->sc[sim->n_sc];
	*sc = *config;
	sc->comps = NULL;
	sc->n_comps = 0;
	memset(&sc->mass_req, 0, sizeof sc->mass_req);
	st = resolve_channels(sc->srp, "SRP", sc->srp_ch, &sc->srp_area_ch, &sc->srp_is_area, err);
	if (!st)
		st = resolve_channels(sc->drag, "drag", sc->drag_ch, &sc->drag_area_ch, &sc->drag_is_area, err);
	if (!st)
		st = resolve_drag_axes(sc, err);
	if (!st && sc->ir) {
		int ir_area_ch, ir_is_area;
		st = resolve_channels(sc->ir, "infrared", sc->ir_ch, &ir_area_ch, &ir_is_area, err);
		if (!st && ir_is_area)
			st = umb_err_set(err, UMB_ERR_INVALID, "infrared table: an area table; give an SRP "
					 "table of the infrared optical properties (umbra tables --band ir)");
	}
	if (!st)
		st = check_body_tables(sc, err);
	if (st)
		return st;
	if ((sc->srp_is_area && !(isfinite(sc->cr) && sc->cr >= 0)) ||
	    (sc->drag_is_area && !(isfinite(sc->cd) && sc->cd >= 0)) ||
	    !(isfinite(sc->cp_offset_b_m[0]) && isfinite(sc->cp_offset_b_m[1]) && isfinite(sc->cp_offset_b_m[2])))
		return umb_err_set(err, UMB_ERR_INVALID, "area tables: cd %g / cr %g must be finite and >= 0, "
				   "the centre-of-pressure offset finite", sc->cd, sc->cr);
	sc->n = sc->mb ? umb_mb_state_size(sc->mb) : umb_rb_state_size(&sc->body);
	sc->n_dyn = sc->n;
	sc->increments = 0;
	sc->inc_dt_s = 0;
	sc->y = calloc(sc->n, sizeof(double));
	if (!sc->y)
		return umb_err_set(err, UMB_ERR_NOMEM, "out of memory");
	st = umb_ode_init(&sc->ode, sim->method, sc->n, sim->h_s, sim->rtol, sim->atol, err);
	if (st) {
		free(sc->y);
		return st;
	}
	umb_v3_copy(sc->y + UMB_RB_R, r_i);
	umb_v3_copy(sc->y + UMB_RB_V, v_i);
	memcpy(sc->y + UMB_RB_Q, q_bi, 4 * sizeof(double));
	umb_q_normalize(sc->y + UMB_RB_Q);
	umb_v3_copy(sc->y + UMB_RB_W, w_b);
	for (size_t k = 0; k < sc->body.n_wheels; k++)
		sc->y[UMB_RB_HW + k] = h_w ? h_w[k] : 0.0;
	if (sc->mb) {
		/* joints at zero, at rest relative to their parents */
		double y_rb[UMB_RB_HW + UMB_RB_MAX_WHEELS];
		memcpy(y_rb, sc->y, (UMB_RB_HW + sc->body.n_wheels) * sizeof(double));
		umb_mb_state_init(sc->mb, y_rb, sc->y);
	}
	memset(&sc->loads, 0, sizeof sc->loads);
	memset(&sc->mb_loads, 0, sizeof sc->mb_loads);
	memset(&sc->out, 0, sizeof sc->out);
	umb_rng_seed(&sc->rng, sc->seed);
	umb_gyro_init(&sc->gyro);
	if (umb_q_norm(sc->q_target_bi) == 0)
		umb_q_identity(sc->q_target_bi);
	if (index)
		*index = sim->n_sc;
	sim->n_sc++;
	return UMB_OK;
}

/* Six more integrated states after the dynamics' n_dyn: the true angle
 * and velocity increments of each step (umb_sim_sc.increments). */
static enum umb_status add_increments(struct umb_sim *sim, struct umb_sim_sc *sc, struct umb_err *err)
{
	struct umb_ode ode;
	double *y = realloc(sc->y, (sc->n_dyn + 6) * sizeof *y);
	enum umb_status st;
	if (!y)
		return umb_err_set(err, UMB_ERR_NOMEM, "out of memory");
	sc->y = y;
	st = umb_ode_init(&ode, sim->method, sc->n_dyn + 6, sim->h_s, sim->rtol, sim->atol, err);
	if (st)
		return st;
	/* the increments are outputs: DOPRI54 controls the dynamics' error
	 * only, so fitting an IMU does not change the steps (the truth) */
	ode.n_err = sc->n_dyn;
	umb_ode_finish(&sc->ode);
	sc->ode = ode;
	memset(y + sc->n_dyn, 0, 6 * sizeof *y);
	sc->n = sc->n_dyn + 6;
	sc->increments = 1;
	return UMB_OK;
}

/* Position of a new component in registry order: after every
 * component of a type registered before or equal to t. */
static size_t comp_slot(const struct umb_sim_sc *sc, const struct umb_comp_type *t)
{
	size_t n_types, rank_t = 0, pos = 0;
	const struct umb_comp_type *const *types = umb_comp_types(&n_types);
	for (size_t r = 0; r < n_types; r++)
		if (types[r] == t)
			rank_t = r;
	for (pos = 0; pos < sc->n_comps; pos++) {
		size_t r = 0;
		while (r < n_types && types[r] != sc->comps[pos].type)
			r++;
		if (r > rank_t)
			break;
	}
	return pos;
}

enum umb_status umb_sim_add_component(struct umb_sim *sim, size_t index, const struct umb_comp_type *t,
				      const void *config, struct umb_err *err)
{
	struct umb_sim_sc *sc;
	struct umb_comp *nc, c;
	struct umb_comp_setup setup;
	enum umb_status st;
	size_t pos;
	int want_increments = 0;
	if (index >= sim->n_sc)
		return umb_err_set(err, UMB_ERR_INVALID, "no spacecraft %zu", index);
	if (!umb_comp_type_find(t->name))
		return umb_err_set(err, UMB_ERR_INVALID, "component '%s' is not registered", t->name);
	sc = &sim->sc[index];
	memset(&c, 0, sizeof c);
	c.type = t;
	for (size_t k = 0; k < sc->n_comps; k++)
		c.instance += sc->comps[k].type == t;
	c.state = calloc(1, t->state_size);
	if (!c.state)
		return umb_err_set(err, UMB_ERR_NOMEM, "out of memory");
	setup.body = &sc->body;
	setup.epoch_tt[0] = sim->epoch.tt[0];
	setup.epoch_tt[1] = sim->epoch.tt[1];
	setup.dt_s = sim->dt_s;
	setup.multibody = sc->mb != NULL;
	if (sc->mb) {
		double J_b[3][3];
		umb_mb_inertia_b(sc->mb, sc->y, J_b, setup.com_sys_b);
	} else {
		umb_v3_copy(setup.com_sys_b, sc->body.com_b);
	}
	setup.step_increments = &want_increments;
	st = t->init(c.state, config, &setup, err);
	if (!st && want_increments && !sc->increments)
		st = add_increments(sim, sc, err);
	if (st) {
		t->finish(c.state);
		free(c.state);
		return st;
	}
	nc = realloc(sc->comps, (sc->n_comps + 1) * sizeof *nc);
	if (!nc) {
		t->finish(c.state);
		free(c.state);
		return umb_err_set(err, UMB_ERR_NOMEM, "out of memory");
	}
	sc->comps = nc;
	umb_rng_seed(&c.rng, umb_comp_seed(sc->seed, t->name, c.instance));
	pos = comp_slot(sc, t);
	memmove(sc->comps + pos + 1, sc->comps + pos, (sc->n_comps - pos) * sizeof *nc);
	sc->comps[pos] = c;
	sc->n_comps++;
	return UMB_OK;
}

void *umb_sim_component(const struct umb_sim *sim, size_t index, const struct umb_comp_type *t,
			unsigned instance)
{
	if (index >= sim->n_sc)
		return NULL;
	for (size_t k = 0; k < sim->sc[index].n_comps; k++)
		if (sim->sc[index].comps[k].type == t && sim->sc[index].comps[k].instance == instance)
			return sim->sc[index].comps[k].state;
	return NULL;
}

/* Run the components of phase ph in order. */
static void run_components(struct umb_sim_sc *sc, enum umb_comp_phase ph, struct umb_comp_io *io)
{
	for (size_t k = 0; k < sc->n_comps; k++)
		if (sc->comps[k].type->phase == ph)
			sc->comps[k].type->step(sc->comps[k].state, io, &sc->comps[k].rng);
}

enum umb_status umb_sim_set_mass_properties(struct umb_sim *sim, size_t index, double mass_kg,
					    const double inertia_total_b[3][3], const double com_b[3],
					    struct umb_err *err)
{
	struct umb_rb_body nb;
	struct umb_sim_sc *sc;
	double h[3], hw[3] = { 0, 0, 0 }, hb[3];
	enum umb_status st;
	if (index >= sim->n_sc)
		return umb_err_set(err, UMB_ERR_INVALID, "no spacecraft %zu", index);
	sc = &sim->sc[index];
	if (sc->mb)
		return umb_err_set(err, UMB_ERR_UNSUPPORTED, "spacecraft %zu is a multi-body system: its mass "
				   "properties are its bodies'", index);
	st = umb_rb_body_init(&nb, mass_kg, inertia_total_b, com_b, sc->body.wheels, sc->body.n_wheels, err);
	if (st)
		return st;
	/* keep the body's share of the angular momentum: w_new = I_new^-1 (I_old w) */
	umb_rb_momentum_b(&sc->body, sc->y, h);
	for (size_t k = 0; k < sc->body.n_wheels; k++)
		umb_v3_axpy(hw, hw, sc->y[UMB_RB_HW + k], sc->body.wheels[k].axis_b);
	umb_v3_sub(hb, h, hw);
	umb_m3_mul_v3(sc->y + UMB_RB_W, nb.inv_inertia_b, hb);
	sc->body = nb;
	return UMB_OK;
}

/* Epoch advanced by t_s in TT, TAI and UT1 (the scales the models use). */
static void epoch_at(const struct umb_time *e, double t_s, struct umb_time *t)
{
	double d = t_s / UMB_DAY_S;
	*t = *e;
	t->tt[1] += d;
	t->tai[1] += d;
	t->ut1[1] += d;
	t->tdb[1] += d;
	t->utc[1] += d;
}

/* Whether the current step is timed (see umb_sim.profile_every). */
static int timed(const struct umb_sim *sim)
{
	return sim->clock && (sim->profile_every <= 1 || sim->steps % sim->profile_every == 0);
}

static double tic(const struct umb_sim *sim)
{
	return timed(sim) ? sim->clock() : 0.0;
}

static void toc(struct umb_sim *sim, enum umb_sim_model m, double *t0)
{
	if (timed(sim)) {
		double t1 = sim->clock();
		sim->profile_ns[m] += 1e9 * (t1 - *t0);
		*t0 = t1;
	}
}

/* Gravity at an integrator stage: Earth orientation rotated on by the ERA
 * rate from the step start (polar motion commutes to ~1e-12 rad). */
struct grav_ctx {
	struct umb_sim *sim;
	double t0_s;
	int failed;
	double th, c, s;   /* last rotation angle and its cosine and sine: RK4's two
			    * midpoint stages share it, the first one has th = 0 */
};

static int gravity_stage(double t_s, const double r_i[3], double a_i[3], void *p)
{
	struct grav_ctx *g = p;
	struct umb_sim *sim = g->sim;
	const struct umb_sim_env *env = sim->env;
	struct umb_gravity_result res;
	double th = ERA_RATE_RAD_S * (t_s - g->t0_s), c, s;
	double r0[3], r_e[3], a0[3], a_e[3];

	if (!env->gravity && !env->gravity_zonal) {
		double r = umb_v3_norm(r_i), k = -(env->gm_m3_s2 > 0 ? env->gm_m3_s2 : UMB_GM_EARTH) / (r * r * r);
		umb_v3_scale(a_i, r_i, k);
		return r > 0 ? 0 : -1;
	}
	if (th != g->th) {
		g->th = th;
		g->c = cos(th);
		g->s = sin(th);
	}
	c = g->c;
	s = g->s;
	umb_m3_mul_v3(r0, sim->dcm_ei, r_i);
	/* R3(th): x' = c x + s y, y' = -s x + c y */
	r_e[0] = c * r0[0] + s * r0[1];
	r_e[1] = -s * r0[0] + c * r0[1];
	r_e[2] = r0[2];
	if (env->gravity ? umb_gravity_sh(env->gravity, &sim->gws, env->gravity_method, env->gravity_degree,
					  env->gravity_order, r_e, 0, &res, NULL)
			 : umb_gravity_zonal_eval(env->gravity_zonal, r_e, &res, NULL)) {
		g->failed = 1;
		return -1;
	}
	a0[0] = c * res.accel_m_s2[0] - s * res.accel_m_s2[1];
	a0[1] = s * res.accel_m_s2[0] + c * res.accel_m_s2[1];
	a0[2] = res.accel_m_s2[2];
	umb_v3_copy(a_e, a0);
	umb_m3t_mul_v3(a_i, sim->dcm_ei, a_e);
	return 0;
}

struct rhs_ctx {
	const struct umb_sim_sc *sc;
	struct grav_ctx g;
};

static int rhs(double t_s, const double *y, double *dydt, void *p)
{
	struct rhs_ctx *c = p;
	const struct umb_sim_sc *sc = c->sc;
	int bad = sc->mb ? umb_mb_deriv(sc->mb, &sc->mb_loads, gravity_stage, &c->g, t_s, y, dydt)
			 : umb_rb_deriv(&sc->body, &sc->loads, gravity_stage, &c->g, t_s, y, dydt);
	if (!bad && sc->increments) {
		/* alpha' = w_b, upsilon' = f_b, the specific force at this stage
		 * (gravity and third bodies act on the proof mass too: not sensed).
		 * Rigid: C_bi(q) force_i / m at the centre of mass (the surface and
		 * actuator force is held in GCRF over the step, as the dynamics
		 * take it).  Multi-body: the acceleration of the hub's point at the
		 * system's centre of mass of the step start, from the dynamics of
		 * this stage (every body's loads, the joint reactions and the
		 * hub's rotation about that point; a welded system gives the rigid
		 * body's C_bi force_i / m_sys). */
		umb_v3_copy(dydt + sc->n_dyn, y + UMB_RB_W);
		if (sc->mb) {
			umb_mb_hub_specific_force_b(sc->mb, y, sc->com_sys_b, dydt + sc->n_dyn + 3);
		} else {
			double q[4], dcm_bi[3][3], f_i[3];
			memcpy(q, y + UMB_RB_Q, sizeof q);
			umb_q_normalize(q);
			umb_q_to_dcm(dcm_bi, q);
			umb_v3_scale(f_i, sc->loads.force_i, 1.0 / sc->body.mass_kg);
			umb_m3_mul_v3(dydt + sc->n_dyn + 3, dcm_bi, f_i);
		}
	}
	return bad;
}

/* Third-body acceleration of a point mass gm at r_b on a spacecraft at r
 * (geocentric, Montenbruck & Gill Eq. 3.37). */
static void third_body(double gm, const double r[3], const double r_b[3], double a[3])
{
	double d[3], dn, bn;
	umb_v3_sub(d, r_b, r);
	dn = umb_v3_norm(d);
	bn = umb_v3_norm(r_b);
	for (int i = 0; i < 3; i++)
		a[i] = gm * (d[i] / (dn * dn * dn) - r_b[i] / (bn * bn * bn));
}

/* Wheel and magnetorquer limits applied to the controller's commands. */
static void actuators(struct umb_sim_sc *sc, const struct umb_ctrl_output *cmd, double t_ctrl_b[3])
{
	double m[3], tm[3];
	umb_v3_set(t_ctrl_b, 0, 0, 0);
	for (size_t k = 0; k < sc->body.n_wheels; k++) {
		const struct umb_wheel *w = &sc->body.wheels[k];
		double tau = cmd->wheel_torque_Nm[k], h = sc->y[UMB_RB_HW + k];
		if (!isfinite(tau))
			tau = 0;
		if (w->max_torque_Nm > 0)
			tau = fmax(-w->max_torque_Nm, fmin(w->max_torque_Nm, tau));
		if (w->max_momentum_Nms > 0 && ((h >= w->max_momentum_Nms && tau > 0) ||
						(h <= -w->max_momentum_Nms && tau < 0)))
			tau = 0; /* saturated */
		sc->loads.wheel_torque_Nm[k] = tau;
		umb_v3_axpy(t_ctrl_b, t_ctrl_b, -tau, w->axis_b);
	}
	for (int i = 0; i < 3; i++) {
		double v = isfinite(cmd->mtq_dipole_Am2[i]) ? cmd->mtq_dipole_Am2[i] : 0;
		m[i] = sc->mtq_max_Am2 > 0 ? fmax(-sc->mtq_max_Am2, fmin(sc->mtq_max_Am2, v)) : 0;
	}
	umb_v3_cross(tm, m, sc->out.b_b_T);
	umb_v3_add(t_ctrl_b, t_ctrl_b, tm);
	umb_v3_copy(sc->mtq_dipole_b_Am2, m);
	for (int i = 0; i < 3; i++)
		t_ctrl_b[i] += isfinite(cmd->torque_b_Nm[i]) ? cmd->torque_b_Nm[i] : 0;
}

static enum umb_status evaluate_sc(struct umb_sim *sim, struct umb_sim_sc *sc, const struct umb_time *now,
				   const double r_sun_i[3], const double r_moon_i[3], struct umb_err *err)
{
	const struct umb_sim_env *env = sim->env;
	struct umb_sim_out *o = &sc->out;
	const double *r_i = sc->y + UMB_RB_R, *v_i = sc->y + UMB_RB_V, *q = sc->y + UMB_RB_Q, *w = sc->y + UMB_RB_W;
	double dcm_bi[3][3], r_e[3], f_b[3], t_b[3], f_i[3], f_act_b[3] = { 0, 0, 0 }, t0 = tic(sim);
	struct umb_comp_io io;
	enum umb_status st;

	memset(o, 0, sizeof *o);
	o->t_s = sim->t_s;
	umb_v3_copy(o->r_sun_i, r_sun_i);
	umb_v3_copy(o->r_moon_i, r_moon_i);
	umb_q_to_dcm(dcm_bi, q);
	umb_m3_mul_v3(r_e, sim->dcm_ei, r_i);
	if (umb_ecef_to_geodetic(r_e, &o->lat_rad, &o->lon_rad, &o->alt_m, err))
		return UMB_ERR_INVALID;
	if (o->alt_m < 0)
		return umb_err_set(err, UMB_ERR_RANGE, "spacecraft below the surface (altitude %.0f m) at t = %.3f s",
				   o->alt_m, sim->t_s);
	toc(sim, UMB_SIMP_FRAMES, &t0);

	/* eclipse and solar pressure */
	{
		struct umb_eclipse ecl;
		double d[3];
		st = umb_eclipse_eval(r_i, r_sun_i, env->moon_shadow ? r_moon_i : NULL, &ecl, err);
		if (st)
			return st;
		o->lit_fraction = ecl.lit_fraction;
		o->srp_pressure_Pa = ecl.srp_pressure_Pa;
		umb_v3_sub(d, r_sun_i, r_i);
		umb_m3_mul_v3(o->sun_b, dcm_bi, d);
		umb_v3_normalize(o->sun_b, o->sun_b);
	}
	toc(sim, UMB_SIMP_ECLIPSE, &t0);

	/* atmosphere and the co-rotating flow */
	{
		double we_i[3], vatm[3], vrel[3], speed;
		const double we_e[3] = { 0, 0, UMB_EARTH_OMEGA_RAD_S };
		struct umb_sim_atmos_in in = { &sim->epoch, sim->t_s, o->lat_rad, o->lon_rad, o->alt_m,
					       r_e, r_sun_i, r_i };
		o->gas_temp_K = UMB_SIM_GAS_DEFAULT_TEMP_K;
		o->gas_mean_mass_kg = UMB_SIM_GAS_DEFAULT_MASS_KG;
		if (env->density) {
			int bad;
			if (env->gas) {
				struct umb_sim_gas g;
				bad = env->gas(env->gas_ctx, &in, &g);
				if (!bad && !(g.temp_K > 0 && g.mean_mass_kg > 0 && isfinite(g.temp_K) &&
					      isfinite(g.mean_mass_kg)))
					bad = 1;
				if (!bad) {
					o->density_kg_m3 = g.rho_kg_m3;
					o->gas_temp_K = g.temp_K;
					o->gas_mean_mass_kg = g.mean_mass_kg;
				}
			} else {
				bad = env->density(env->density_ctx, &in, &o->density_kg_m3);
			}
			if (bad)
				return umb_err_set(err, UMB_ERR_RANGE, "density model failed at altitude %.0f m, t = %.3f s",
						   o->alt_m, sim->t_s);
		}
		umb_m3t_mul_v3(we_i, sim->dcm_ei, we_e);
		umb_v3_cross(vatm, we_i, r_i);
		if (env->wind) {
			/* local north and east of the geodetic point, ITRF */
			double ne[2], w_e[3], sl = sin(o->lat_rad), cl = cos(o->lat_rad);
			double so = sin(o->lon_rad), co = cos(o->lon_rad);
			if (env->wind(env->wind_ctx, &in, ne))
				return umb_err_set(err, UMB_ERR_RANGE, "wind model failed at altitude %.0f m, t = %.3f s",
						   o->alt_m, sim->t_s);
			w_e[0] = -sl * co * ne[0] - so * ne[1];
			w_e[1] = -sl * so * ne[0] + co * ne[1];
			w_e[2] = cl * ne[0];
			umb_m3t_mul_v3(o->wind_i_m_s, sim->dcm_ei, w_e);
			umb_v3_add(vatm, vatm, o->wind_i_m_s);
		}
		umb_v3_sub(vrel, v_i, vatm);
		speed = umb_v3_norm(vrel);
		o->dyn_pressure_Pa = 0.5 * o->density_kg_m3 * speed * speed;
		/* molecular speed ratio: relative speed over the most probable
		 * molecular speed sqrt(2 k T / m) */
		o->speed_ratio = speed / sqrt(2.0 * UMB_BOLTZMANN_J_K * o->gas_temp_K / o->gas_mean_mass_kg);
		umb_m3_mul_v3(o->flow_b, dcm_bi, vrel);
		umb_v3_normalize(o->flow_b, o->flow_b);
	}
	toc(sim, UMB_SIMP_ATMOS, &t0);

	if (env->field) {
		double b_e[3], b_i[3];
		if (env->field(env->field_ctx, sim->decimal_year + sim->t_s / (365.25 * UMB_DAY_S), r_e, b_e))
			return umb_err_set(err, UMB_ERR_RANGE, "magnetic field model failed at t = %.3f s", sim->t_s);
		umb_m3t_mul_v3(b_i, sim->dcm_ei, b_e);
		umb_m3_mul_v3(o->b_b_T, dcm_bi, b_i);
	}
	toc(sim, UMB_SIMP_FIELD, &t0);

	/* surface forces from the tables */
	umb_v3_set(sc->loads.force_i, 0, 0, 0);
	umb_v3_set(sc->loads.torque_b, 0, 0, 0);
	umb_v3_set(sc->loads.accel_i, 0, 0, 0);
	o->area_sun_m2 = o->area_flow_m2 = NAN;
	if (sc->srp) { /* the cross-section is output whether or not the force acts */
		struct umb_sim_table_use use = umb_sim_srp_use(sc);
		int on = (sc->dist_mask & UMB_DIST_SRP) && o->srp_pressure_Pa > 0;
		double x = sc->joint_table_pos_off ? sc->y[sc->joint_table_pos_off] : 0.0;
		st = umb_sim_table_load(sim, &use, &sc->body, o->sun_b, sc->srp->n_x ? &x : NULL,
					on ? o->srp_pressure_Pa : 0, o->f_srp_b, o->t_srp_b, &o->area_sun_m2, err);
		if (st)
			return st;
	}
	if (sc->drag) {
		struct umb_sim_table_use use = umb_sim_drag_use(sc);
		int on = (sc->dist_mask & UMB_DIST_DRAG) && o->dyn_pressure_Pa > 0;
		double x[UMB_TABLE_MAX_X] = { 0 };
		for (size_t j = 0; j < sc->drag->n_x; j++) /* axes checked by umb_sim_add_spacecraft */
			x[j] = sc->drag_axis[j] == DRAG_AXIS_SPEED ? o->speed_ratio :
			       sc->drag_axis[j] == DRAG_AXIS_JOINT ? sc->y[sc->joint_table_pos_off] :
			       sc->wall_temp_K / o->gas_temp_K;
		st = umb_sim_table_load(sim, &use, &sc->body, o->flow_b, x, on ? o->dyn_pressure_Pa : 0,
					o->f_drag_b, o->t_drag_b, &o->area_flow_m2, err);
		if (st)
			return st;
	}
	if ((sc->dist_mask & UMB_DIST_ALBEDO) && sc->srp && env->albedo) {
		struct umb_sim_albedo_acc a = { sim, sc, { { 0 } }, { 0, 0, 0 }, { 0, 0, 0 }, UMB_OK, err,
						umb_sim_srp_use(sc) };
		double sun_e[3], d_sun = umb_v3_norm(r_sun_i);
		umb_m3_mul_v3(sun_e, sim->dcm_ei, r_sun_i);
		umb_v3_scale(sun_e, sun_e, 1.0 / d_sun);
		/* body from ECEF = (body from GCRF) (ECEF from GCRF)^T */
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++)
				a.dcm_be[i][j] = dcm_bi[i][0] * sim->dcm_ei[j][0] +
						 dcm_bi[i][1] * sim->dcm_ei[j][1] +
						 dcm_bi[i][2] * sim->dcm_ei[j][2];
		double phi = UMB_SOLAR_IRRADIANCE_W_M2 * (UMB_AU_M / d_sun) * (UMB_AU_M / d_sun);
		if (sc->albedo_force && !sc->srp_is_area) {
			/* clustered sources: torque about r_ref, shifted to the CoM */
			struct umb_albedo_force_report rep;
			double arm[3], extra[3];
			st = umb_albedo_force_eval(sc->albedo_force, env->albedo, r_e, sun_e, phi,
						   (const double (*)[3])a.dcm_be, NULL, env->table_interp,
						   a.f_b, a.t_b, &rep);
			if (st)
				return umb_err_set(err, st, "albedo force: table lookup failed");
			umb_v3_sub(arm, sc->srp->r_ref_m, sc->body.com_b);
			umb_v3_cross(extra, arm, a.f_b);
			umb_v3_add(a.t_b, a.t_b, extra);
			o->albedo_W_m2 = rep.e_total_W_m2;
		} else {
			umb_albedo_sources(env->albedo, r_e, sun_e, phi, umb_sim_albedo_source, &a,
					   &o->albedo_W_m2, NULL);
		}
		if (a.st)
			return a.st;
		umb_v3_copy(o->f_albedo_b, a.f_b);
		umb_v3_copy(o->t_albedo_b, a.t_b);
	}
	if ((sc->dist_mask & UMB_DIST_EARTH_IR) && (sc->srp || sc->ir) && env->earth_ir) {
		/* Earth infrared: the albedo sources' path without the Sun factor */
		struct umb_sim_albedo_acc a = { sim, sc, { { 0 } }, { 0, 0, 0 }, { 0, 0, 0 }, UMB_OK, err,
						sc->ir ? umb_sim_ir_use(sc) : umb_sim_srp_use(sc) };
		struct umb_albedo_result res;
		double d_sun = umb_v3_norm(r_sun_i);
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++)
				a.dcm_be[i][j] = dcm_bi[i][0] * sim->dcm_ei[j][0] +
						 dcm_bi[i][1] * sim->dcm_ei[j][1] +
						 dcm_bi[i][2] * sim->dcm_ei[j][2];
		double phi = UMB_SOLAR_IRRADIANCE_W_M2 * (UMB_AU_M / d_sun) * (UMB_AU_M / d_sun);
		umb_earth_ir_irradiance(env->earth_ir, r_e, phi, umb_sim_albedo_source, &a, &res);
		if (a.st)
			return a.st;
		o->ir_W_m2 = res.e_total_W_m2;
		umb_v3_copy(o->f_ir_b, a.f_b);
		umb_v3_copy(o->t_ir_b, a.t_b);
	}
	umb_v3_add(f_b, o->f_srp_b, o->f_drag_b);
	umb_v3_add(f_b, f_b, o->f_albedo_b);
	umb_v3_add(f_b, f_b, o->f_ir_b);
	umb_m3t_mul_v3(f_i, dcm_bi, f_b);
	umb_v3_copy(sc->loads.force_i, f_i);
	umb_v3_add(t_b, o->t_srp_b, o->t_drag_b);
	umb_v3_add(t_b, t_b, o->t_albedo_b);
	umb_v3_add(t_b, t_b, o->t_ir_b);
	if (sc->n_body_tables && (st = umb_sim_body_surface_loads(sim, sc, err)))
		return st;
	toc(sim, UMB_SIMP_TABLES, &t0);

	/* the gravity-gradient torque and the controller see the whole
	 * system's inertia about its centre of mass (multi-body: of this
	 * instant's joint angles) */
	if (sc->mb)
		umb_mb_inertia_b(sc->mb, sc->y, sc->inertia_sys_b, sc->com_sys_b);
	else
		memcpy(sc->inertia_sys_b, sc->body.inertia_total_b, sizeof sc->inertia_sys_b);
	if (!sc->mb)
		umb_v3_copy(sc->com_sys_b, sc->body.com_b);
	if (sc->dist_mask & UMB_DIST_GG) {
		double r_b[3];
		umb_m3_mul_v3(r_b, dcm_bi, r_i);
		if (umb_gravity_gradient_torque(env->gravity ? env->gravity->gm_m3_s2 :
						env->gravity_zonal ? env->gravity_zonal->gm_m3_s2 :
						(env->gm_m3_s2 > 0 ? env->gm_m3_s2 : UMB_GM_EARTH),
						r_b, (const double (*)[3])sc->inertia_sys_b, o->t_gg_b, err))
			return UMB_ERR_INVALID;
	}
	if (sc->dist_mask & UMB_DIST_MAG)
		umb_v3_cross(o->t_mag_b, sc->dipole_Am2, o->b_b_T);
	umb_v3_add(t_b, t_b, o->t_gg_b);
	umb_v3_add(t_b, t_b, o->t_mag_b);
	if (sc->dist_mask & UMB_DIST_SUN)
		third_body(GM_SUN_M3_S2, r_i, r_sun_i, o->a_sun_i);
	if (sc->dist_mask & UMB_DIST_MOON)
		third_body(GM_MOON_M3_S2, r_i, r_moon_i, o->a_moon_i);
	umb_v3_add(sc->loads.accel_i, o->a_sun_i, o->a_moon_i);
	toc(sim, UMB_SIMP_GG, &t0);

	/* sensors -> controller -> actuators */
	{
		struct umb_ctrl_input *in = &sc->ctrl_in;
		memset(in, 0, sizeof *in);
		in->abi_version = UMB_CTRL_ABI_VERSION;
		in->size = sizeof *in;
		in->t_s = sim->t_s;
		in->dt_s = sim->dt_s;
		umb_star_tracker_measure(&sc->star_tracker, &sc->rng, q, in->q_bi_meas);
		in->q_valid = 1;
		umb_gyro_measure(&sc->gyro, &sc->rng, w, sim->dt_s, in->w_b_meas_rad_s);
		in->sun_valid = umb_sun_sensor_measure(&sc->sun_sensor, &sc->rng, o->sun_b, o->lit_fraction, in->sun_b);
		umb_magnetometer_measure(&sc->magnetometer, &sc->rng, o->b_b_T, in->b_b_T);
		umb_v3_copy(in->r_i_m, r_i);
		umb_v3_copy(in->v_i_m_s, v_i);
		in->n_wheels = (uint32_t)sc->body.n_wheels;
		for (size_t k = 0; k < sc->body.n_wheels; k++) {
			in->wheel_speed_rad_s[k] = umb_rb_wheel_speed(&sc->body, sc->y, k);
			in->wheel_momentum_Nms[k] = sc->y[UMB_RB_HW + k];
			in->wheel_inertia_kgm2[k] = sc->body.wheels[k].inertia_kgm2;
			umb_v3_copy(in->wheel_axis_b[k], sc->body.wheels[k].axis_b);
		}
		memcpy(in->q_target_bi, sc->q_target_bi, sizeof in->q_target_bi);
		memcpy(in->inertia_b, sc->inertia_sys_b, sizeof in->inertia_b);
		if (sc->n_comps) {
			io.t_s = sim->t_s;
			io.dt_s = sim->dt_s;
			io.tt[0] = now->tt[0];
			io.tt[1] = now->tt[1];
			io.body = &sc->body;
			io.y = sc->y;
			io.r_i = r_i;
			io.v_i = v_i;
			io.q_bi = q;
			io.w_b = w;
			io.h_w = sc->y + UMB_RB_HW;
			io.r_sun_i = r_sun_i;
			io.r_moon_i = r_moon_i;
			io.sun_b = o->sun_b;
			io.b_b_T = o->b_b_T;
			io.f_surface_b = f_b;
			io.lit_fraction = o->lit_fraction;
			io.albedo = env->albedo;
			io.dcm_ei = (const double (*)[3])sim->dcm_ei;
			io.mtq_dipole_b_Am2 = sc->mtq_dipole_b_Am2;
			io.meas = in;
			io.cmd = &o->cmd;
			io.torque_b = o->t_ctrl_b;
			io.force_b = f_act_b;
			io.wheel_torque_Nm = sc->loads.wheel_torque_Nm;
			io.mass = &sc->mass_req;
			io.com_sys_b = sc->com_sys_b;
			io.dtheta_step_b = sc->increments ? sc->inc_dtheta_b : NULL;
			io.dv_step_b = sc->increments ? sc->inc_dv_b : NULL;
			io.dt_step_s = sc->inc_dt_s;
			io.w_meas_means = 0;
			io.w_meas_interval_s = 0;
			run_components(sc, UMB_COMP_SENSOR, &io);
		}
		if (sc->ctrl) {
			if (sc->ctrl(sc->ctrl_state, in, &o->cmd))
				return umb_err_set(err, UMB_ERR_INVALID, "controller failed at t = %.3f s", sim->t_s);
		}
		actuators(sc, &o->cmd, o->t_ctrl_b);
		if (sc->n_comps) {
			double tw[UMB_RB_MAX_WHEELS], fa_i[3];
			memcpy(tw, sc->loads.wheel_torque_Nm, sc->body.n_wheels * sizeof *tw);
			run_components(sc, UMB_COMP_ACTUATOR, &io);
			/* the body reacts to what the components left on the wheels */
			for (size_t k = 0; k < sc->body.n_wheels; k++)
				umb_v3_axpy(o->t_ctrl_b, o->t_ctrl_b, -(sc->loads.wheel_torque_Nm[k] - tw[k]),
					    sc->body.wheels[k].axis_b);
			umb_m3t_mul_v3(fa_i, dcm_bi, f_act_b);
			umb_v3_add(sc->loads.force_i, sc->loads.force_i, fa_i);
		}
		umb_v3_add(t_b, t_b, o->t_ctrl_b);
		/* wheel reaction is inside the dynamics (h_w'): only the external part here */
		for (size_t k = 0; k < sc->body.n_wheels; k++)
			umb_v3_axpy(t_b, t_b, sc->loads.wheel_torque_Nm[k], sc->body.wheels[k].axis_b);
	}
	umb_v3_copy(sc->loads.torque_b, t_b);
	toc(sim, UMB_SIMP_CONTROL, &t0);
	return UMB_OK;
}

/* Sun and Moon (GCRF) at the current time, interpolated linearly between
 * nodes ephem_interval_s apart (the series cost microseconds; both bodies
 * move on smooth arcs, so the chord error is a T^2 / 8). */
static enum umb_status ephemerides(struct umb_sim *sim, double r_sun_i[3], double r_moon_i[3],
				   struct umb_err *err)
{
	double T = sim->env->ephem_interval_s > 0 ? sim->env->ephem_interval_s : 10.0, f;
	if (!(sim->t_s >= sim->eph_t_s[0] && sim->t_s <= sim->eph_t_s[1])) {
		for (int k = 0; k < 2; k++) {
			struct umb_time tk;
			double t_k = sim->t_s + k * T;
			epoch_at(&sim->epoch, t_k, &tk);
			if (umb_sun_pos_gcrf(tk.tt[0], tk.tt[1], sim->eph_sun_i[k], NULL) ||
			    umb_moon_pos_gcrf(tk.tt[0], tk.tt[1], sim->eph_moon_i[k], NULL)) {
				sim->eph_t_s[0] = INFINITY;
				sim->eph_t_s[1] = -INFINITY;
				return umb_err_set(err, UMB_ERR_RANGE,
						   "t = %.9g s (JD %.1f TT) is outside the range of the Sun and Moon "
						   "ephemerides (Meeus, valid 1800-2200: J2000 +- %g centuries)",
						   t_k, tk.tt[0] + tk.tt[1], UMB_EPHEM_MAX_CENTURIES);
			}
			sim->eph_t_s[k] = t_k;
		}
	}
	f = (sim->t_s - sim->eph_t_s[0]) / (sim->eph_t_s[1] - sim->eph_t_s[0]);
	for (int i = 0; i < 3; i++) {
		r_sun_i[i] = sim->eph_sun_i[0][i] + f * (sim->eph_sun_i[1][i] - sim->eph_sun_i[0][i]);
		r_moon_i[i] = sim->eph_moon_i[0][i] + f * (sim->eph_moon_i[1][i] - sim->eph_moon_i[0][i]);
	}
	return UMB_OK;
}

/* Earth orientation, Sun and Moon at the current time. */
static enum umb_status environment(struct umb_sim *sim, struct umb_time *now, double r_sun_i[3],
				   double r_moon_i[3], struct umb_err *err)
{
	enum umb_status st;
	double t0 = tic(sim);
	epoch_at(&sim->epoch, sim->t_s, now);
	if (fabs(sim->t_s - sim->rc2i_t_s) >= (sim->env->c2i_interval_s > 0 ? sim->env->c2i_interval_s : 60.0)) {
		umb_frames_c2i(now, sim->rc2i);
		sim->rc2i_t_s = sim->t_s;
	}
	umb_frames_dcm_ei_from_c2i(sim->rc2i, now, &sim->env->eop, sim->dcm_ei);
	toc(sim, UMB_SIMP_FRAMES, &t0);
	st = ephemerides(sim, r_sun_i, r_moon_i, err);
	toc(sim, UMB_SIMP_EPHEM, &t0);
	return st;
}

/* Body rates above this are a diverged integration, not a spacecraft
 * (1e4 rad/s is ~95,000 rpm; wheel speeds are relative and not bounded here). */
#define UMB_SIM_MAX_RATE_RAD_S 1e4

/* What is wrong with a state vector (a quantity not finite, a body rate past
 * any spacecraft, a quaternion that lost its unit norm), or NULL. */
static const char *diverged_part(const double *y, size_t n, char *buf, size_t len)
{
	static const struct { size_t at, n; const char *name; } parts[] = {
		{ UMB_RB_R, 3, "position r_i" }, { UMB_RB_V, 3, "velocity v_i" },
		{ UMB_RB_Q, 4, "attitude q_bi" }, { UMB_RB_W, 3, "body rate rate_b" },
	};
	double w, qn;
	for (size_t p = 0; p < sizeof parts / sizeof parts[0]; p++)
		for (size_t i = 0; i < parts[p].n; i++)
			if (!isfinite(y[parts[p].at + i])) {
				snprintf(buf, len, "%s is not finite", parts[p].name);
				return buf;
			}
	for (size_t i = UMB_RB_HW; i < n; i++)
		if (!isfinite(y[i])) {
			snprintf(buf, len, "wheel momentum h_w_%zu is not finite", i - UMB_RB_HW + 1);
			return buf;
		}
	w = umb_v3_norm(y + UMB_RB_W);
	if (w > UMB_SIM_MAX_RATE_RAD_S) {
		umb_snprintf_c(buf, len, "body rate |rate_b| = %.3g rad/s exceeds %g rad/s", w, UMB_SIM_MAX_RATE_RAD_S);
		return buf;
	}
	qn = umb_q_norm(y + UMB_RB_Q);
	if (!(fabs(qn - 1) < 1e-3)) {
		umb_snprintf_c(buf, len, "attitude |q_bi| = %.9g is no longer a unit quaternion", qn);
		return buf;
	}
	return NULL;
}

enum umb_status umb_sim_evaluate(struct umb_sim *sim, struct umb_err *err)
{
	struct umb_time now;
	double r_sun_i[3], r_moon_i[3];
	enum umb_status st = environment(sim, &now, r_sun_i, r_moon_i, err);
	if (st)
		return st;
	for (size_t i = 0; i < sim->n_sc; i++) {
		char why[128];
		const char *bad = diverged_part(sim->sc[i].y, sim->sc[i].n_dyn, why, sizeof why);
		sim->failed_sc = i;
		if (bad)
			return umb_err_set(err, UMB_ERR_RANGE, "spacecraft %zu diverged: %s at step %llu, t = %.9g s",
					   i, bad, (unsigned long long)sim->steps, sim->t_s);
		st = evaluate_sc(sim, &sim->sc[i], &now, r_sun_i, r_moon_i, err);
		if (st) {
			umb_err_prefix(err, "spacecraft %zu at step %llu, t = %.9g s: ", i,
				       (unsigned long long)sim->steps, sim->t_s);
			return st;
		}
	}
	return UMB_OK;
}

/* The multi-body system's loads of the step: the surface and actuator
 * forces at the hub's centre of mass (their torques are about it), the
 * wheel torques, the third-body accelerations (joint commands are the
 * caller's, in sc->mb_loads). */
static void multibody_loads(struct umb_sim_sc *sc)
{
	struct umb_mb_loads *l = &sc->mb_loads;
	double C[3][3], f_b[3], arm[3], t[3];
	umb_v3_copy(l->force_i, sc->loads.force_i);
	umb_v3_copy(l->accel_i, sc->loads.accel_i);
	/* the force through the system's centre of mass (as the rigid body's
	 * through its own: held in GCRF over the step, it then makes no torque
	 * as the body turns), its torque moved there from the hub's */
	umb_q_to_dcm(C, sc->y + UMB_RB_Q);
	umb_m3_mul_v3(f_b, C, l->force_i);
	umb_v3_sub(arm, sc->body.com_b, sc->com_sys_b);
	umb_v3_cross(t, arm, f_b);
	umb_v3_add(l->torque_b, sc->loads.torque_b, t);
	umb_v3_copy(l->force_point_b, sc->com_sys_b);
	memcpy(l->wheel_torque_Nm, sc->loads.wheel_torque_Nm, sizeof l->wheel_torque_Nm);
}

enum umb_status umb_sim_step(struct umb_sim *sim, struct umb_err *err)
{
	enum umb_status st = umb_sim_evaluate(sim, err);
	return st ? st : umb_sim_integrate(sim, err);
}

/* Time is t0 + i dt (t0 = 0 at the epoch), never a running sum, so that
 * every output row carries the exact multiple of the step. */
enum umb_status umb_sim_integrate(struct umb_sim *sim, struct umb_err *err)
{
	enum umb_status st;
	double t0 = tic(sim), t1_s = (double)(sim->steps + 1) * sim->dt_s;
	for (size_t i = 0; i < sim->n_sc; i++) {
		struct umb_sim_sc *sc = &sim->sc[i];
		struct rhs_ctx c = { sc, { sim, sim->t_s, 0, 0.0, 1.0, 0.0 } };
		const char *bad;
		char why[128];
		sim->failed_sc = i;
		if (sc->mb) {
			multibody_loads(sc);
			if (sc->mb_command)
				sc->mb_command(sc->mb_command_ctx, sim->t_s, &sc->mb_loads);
		}
		if (sc->increments)
			memset(sc->y + sc->n_dyn, 0, 6 * sizeof *sc->y);
		st = umb_ode_advance(&sc->ode, rhs, &c, sim->t_s, t1_s, sc->y, err);
		if (st) {
			/* a failing right-hand side is almost always a state gone non-finite */
			umb_err_prefix(err, "spacecraft %zu diverged in step %llu (t = %.9g s to %.9g s; %s): ", i,
				       (unsigned long long)sim->steps, sim->t_s, t1_s,
				       c.g.failed ? "gravity field failed" : "integrator failed");
			return st;
		}
		if (sc->mb)
			umb_mb_normalize(sc->mb, sc->y);
		else
			umb_rb_normalize(sc->y);
		if (sc->increments) {
			umb_v3_copy(sc->inc_dtheta_b, sc->y + sc->n_dyn);
			umb_v3_copy(sc->inc_dv_b, sc->y + sc->n_dyn + 3);
			sc->inc_dt_s = t1_s - sim->t_s;
		}
		if (sc->mass_req.set) {
			/* a component's fuel use: the rate and wheel momenta stay */
			struct umb_rb_body nb;
			sc->mass_req.set = 0;
			int hub = !sc->mb || sc->mass_req.body == 0; /* multi-body: sc->body is the hub */
			st = sc->mb ? umb_mb_set_mass(sc->mb, sc->mass_req.body, sc->mass_req.mass_kg,
						      sc->mass_req.com_b, sc->mass_req.inertia_total_b, err) : UMB_OK;
			if (!st && hub)
				st = umb_rb_body_init(&nb, sc->mass_req.mass_kg, sc->mass_req.inertia_total_b,
						      sc->mass_req.com_b, sc->body.wheels, sc->body.n_wheels, err);
			if (st) {
				umb_err_prefix(err, "spacecraft %zu after step %llu: mass properties asked by a "
					       "component: ", i, (unsigned long long)sim->steps);
				return st;
			}
			if (hub)
				sc->body = nb;
		}
		bad = diverged_part(sc->y, sc->n_dyn, why, sizeof why);
		if (bad)
			return umb_err_set(err, UMB_ERR_RANGE,
					   "spacecraft %zu diverged in step %llu (t = %.9g s to %.9g s): %s "
					   "(a step too large for the rates, or unstable gains)",
					   i, (unsigned long long)sim->steps, sim->t_s, t1_s, bad);
	}
	toc(sim, UMB_SIMP_INTEGRATE, &t0);
	if (timed(sim))
		sim->profiled_steps++;
	sim->steps++;
	sim->t_s = t1_s;
	return UMB_OK;
}
