/* Surface loads of the simulator's step from the tables: force and torque
 * of a table lookup, the albedo and infrared sources, the bodies' own
 * tables (umbra/sim.h; moved from sim.c). */
#include "sim_internal.h"

#include <math.h>
#include <string.h>

#include "umbra/eclipse.h"
#include "umbra/vecmath.h"

struct umb_sim_table_use umb_sim_srp_use(const struct umb_sim_sc *sc)
{
	return (struct umb_sim_table_use){ sc->srp, sc->srp_ch, sc->srp_area_ch, sc->srp_is_area, sc->cr,
					   sc->cp_offset_b_m };
}

struct umb_sim_table_use umb_sim_ir_use(const struct umb_sim_sc *sc)
{
	return (struct umb_sim_table_use){ sc->ir, sc->ir_ch, -1, 0, 0.0, sc->cp_offset_b_m };
}

struct umb_sim_table_use umb_sim_drag_use(const struct umb_sim_sc *sc)
{
	return (struct umb_sim_table_use){ sc->drag, sc->drag_ch, sc->drag_area_ch, sc->drag_is_area, sc->cd,
					   sc->cp_offset_b_m };
}

/* Table force and torque about the CoM for pressure p along direction u_b
 * (towards the source); *area_m2 (may be NULL): the interpolated area_lit
 * or NaN.  p = 0 only looks the area up (f_b, tq_b untouched). */
enum umb_status umb_sim_table_load(const struct umb_sim *sim, const struct umb_sim_table_use *use,
				   const struct umb_rb_body *body, const double u_b[3], const double *x,
				   double p, double f_b[3], double tq_b[3], double *area_m2, struct umb_err *err)
{
	const struct umb_table *t = use->t;
	const int *ch_idx = use->ch_idx;
	double ch[UMB_SIM_MAX_CHANNELS], arm[3], extra[3];
	enum umb_status st = umb_table_interp_x(t, u_b, x, sim->env->table_interp, ch);
	if (st)
		return umb_err_set(err, st, "table lookup failed for direction (%g, %g, %g)%s", u_b[0], u_b[1],
				   u_b[2], t->n_x ? " and its extra axes" : "");
	if (area_m2)
		*area_m2 = use->area_ch >= 0 ? ch[use->area_ch] : NAN;
	if (p == 0)
		return UMB_OK;
	if (use->is_area) {
		/* reference-area law: along -u with magnitude p coef A(u) */
		umb_v3_scale(f_b, u_b, -p * use->coef * ch[use->area_ch]);
		umb_v3_cross(tq_b, use->cp_offset_b_m, f_b);
		for (int i = 0; i < 3; i++)
			tq_b[i] += 0.0; /* a zero offset gives +0, not -0 */
		return UMB_OK;
	}
	for (int i = 0; i < 3; i++) {
		f_b[i] = p * ch[ch_idx[i]];
		tq_b[i] = p * ch[ch_idx[3 + i]];
	}
	/* shift from the table's reference point to the centre of mass */
	umb_v3_sub(arm, t->r_ref_m, body->com_b);
	umb_v3_cross(extra, arm, f_b);
	umb_v3_add(tq_b, tq_b, extra);
	return UMB_OK;
}


void umb_sim_albedo_source(void *ctx, const double u_e[3], double e_W_m2)
{
	struct umb_sim_albedo_acc *a = ctx;
	double u_b[3], f[3], t[3];
	if (a->st)
		return;
	umb_m3_mul_v3(u_b, a->dcm_be, u_e);
	double x = a->sc->joint_table_pos_off ? a->sc->y[a->sc->joint_table_pos_off] : 0.0;
	a->st = umb_sim_table_load(a->sim, &a->use, &a->sc->body, u_b, a->use.t->n_x ? &x : NULL,
			   e_W_m2 / UMB_SPEED_OF_LIGHT_M_S, f, t, NULL, a->err);
	umb_v3_add(a->f_b, a->f_b, f);
	umb_v3_add(a->t_b, a->t_b, t);
}

/* Loads per unit pressure of a body's table for the direction u_k (body
 * axes): force F_k (m^2) and torque T_k about the body origin (m^3), body
 * axes.  The part frame is the body's zero pose: x_k = C0 (x_p - r0). */
static enum umb_status body_table_load(const struct umb_sim *sim, const struct umb_sim_sc *sc,
				       const struct umb_sim_body_table *bt, const struct umb_table *t,
				       const double u_k[3], double F_k[3], double T_k[3], struct umb_err *err)
{
	double u_p[3], ch[UMB_SIM_MAX_CHANNELS], r[3], arm[3], Tp[3], x = 0;
	umb_m3t_mul_v3(u_p, bt->C0_kb, u_k);
	if (t->n_x)
		x = sc->y[bt->joint_pos_off];
	enum umb_status st = umb_table_interp_x(t, u_p, t->n_x ? &x : NULL, sim->env->table_interp, ch);
	if (st)
		return umb_err_set(err, st, "body %zu: table lookup failed for direction (%g, %g, %g)%s", bt->body,
				   u_p[0], u_p[1], u_p[2], t->n_x ? " and joint angle" : "");
	umb_m3_mul_v3(F_k, bt->C0_kb, ch);
	umb_m3_mul_v3(Tp, bt->C0_kb, ch + 3);
	umb_v3_sub(r, t->r_ref_m, bt->r0_kb_m);
	umb_m3_mul_v3(arm, bt->C0_kb, r);
	umb_v3_cross(T_k, arm, F_k);
	umb_v3_add(T_k, T_k, Tp);
	return UMB_OK;
}

/* Surface loads of the bodies with their own tables (Sun and flow only:
 * albedo and infrared push through the hub's table): applied to each body
 * through umb_mb_loads.body_wrench; the totals join the SRP and drag
 * outputs (hub axes, torques about the hub's centre of mass). */
enum umb_status umb_sim_body_surface_loads(const struct umb_sim *sim, struct umb_sim_sc *sc, struct umb_err *err)
{
	struct umb_sim_out *o = &sc->out;
	struct umb_mb_loads *l = &sc->mb_loads;
	double C_kb[UMB_MB_MAX_BODIES][3][3], r_kb[UMB_MB_MAX_BODIES][3];
	double p_srp = (sc->dist_mask & UMB_DIST_SRP) ? o->srp_pressure_Pa : 0.0;
	double p_drag = (sc->dist_mask & UMB_DIST_DRAG) ? o->dyn_pressure_Pa : 0.0;
	umb_mb_poses_b(sc->mb, sc->y, C_kb, r_kb);
	memset(l->body_wrench, 0, sizeof l->body_wrench);
	l->body_wrench_on = 1;
	for (size_t i = 0; i < sc->n_body_tables; i++) {
		const struct umb_sim_body_table *bt = &sc->body_tables[i];
		const size_t k = bt->body - 1;
		const struct umb_table *t[2] = { bt->srp, bt->drag };
		const double *dir_b[2] = { o->sun_b, o->flow_b }, p[2] = { p_srp, p_drag };
		double *f_out[2] = { o->f_srp_b, o->f_drag_b }, *t_out[2] = { o->t_srp_b, o->t_drag_b };
		for (int s = 0; s < 2; s++) {
			double u_k[3], F[3], T[3], F_b[3], T_b[3], arm[3], m[3];
			if (!t[s] || !(p[s] > 0))
				continue;
			umb_m3_mul_v3(u_k, (const double(*)[3])C_kb[k], dir_b[s]);
			enum umb_status st = body_table_load(sim, sc, bt, t[s], u_k, F, T, err);
			if (st)
				return st;
			for (int r = 0; r < 3; r++) {
				F[r] *= p[s];
				T[r] *= p[s];
				l->body_wrench[k][r] += T[r];
				l->body_wrench[k][3 + r] += F[r];
			}
			/* outputs: hub axes, about the hub's centre of mass */
			umb_m3t_mul_v3(F_b, (const double(*)[3])C_kb[k], F);
			umb_m3t_mul_v3(T_b, (const double(*)[3])C_kb[k], T);
			umb_v3_sub(arm, r_kb[k], sc->body.com_b);
			umb_v3_cross(m, arm, F_b);
			umb_v3_add(T_b, T_b, m);
			umb_v3_add(f_out[s], f_out[s], F_b);
			umb_v3_add(t_out[s], t_out[s], T_b);
		}
	}
	return UMB_OK;
}
