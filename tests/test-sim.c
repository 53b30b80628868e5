/* Closed-loop simulator against analytic answers (issue 5, "Done means"). */
#include "umbra/eclipse.h"
#include "umbra/ephem.h"
#include "umbra/frames.h"
#include "umbra/orbit.h"
#include "umbra/sim.h"
#include "umbra/vecmath.h"
#include "testutil.h"

#include <string.h>

static void epoch_j2000(struct umb_time *t)
{
	/* 2000-01-01T12:00:00 TT: the GCRF and the mean pole of date agree to
	 * ~0.02 arcsec, so a zonal field about ITRF z is about GCRF z too */
	g_assert_cmpint(umb_time_from_tt(UMB_JD_J2000, 0.0, 0.0, t, NULL), ==, UMB_OK);
}

static void plain_body(struct umb_rb_body *b)
{
	const double I[3][3] = { { 10, 0, 0 }, { 0, 12, 0 }, { 0, 0, 8 } };
	g_assert_cmpint(umb_rb_body_init(b, 50, I, NULL, NULL, 0, NULL), ==, UMB_OK);
}

/* Point-mass orbit after 10 revolutions against Kepler propagation
 * (umb_orbit_propagate, independent closed form): 1 mm with DOPRI5(4) at
 * rtol 1e-13 (the bound). */
static void test_two_body(void)
{
	struct umb_sim_env env = { 0 };
	struct umb_sim sim;
	struct umb_sim_sc sc = { 0 };
	struct umb_time ep;
	struct umb_kep k = { 7.0e6, 0.05, 0.9, 0.3, 1.0, 0.2 };
	double r0[3], v0[3], r1[3], v1[3], d[3];
	const double q[4] = { 1, 0, 0, 0 }, w[3] = { 0, 0, 0 };
	double period, n_steps;

	env.gm_m3_s2 = UMB_GM_EARTH;
	epoch_j2000(&ep);
	plain_body(&sc.body);
	sc.dist_mask = 0;
	g_assert_cmpint(umb_orbit_kep_to_rv(UMB_GM_EARTH, &k, r0, v0, NULL), ==, UMB_OK);
	period = 2 * M_PI * sqrt(k.a_m * k.a_m * k.a_m / UMB_GM_EARTH);
	n_steps = 100;
	g_assert_cmpint(umb_sim_init(&sim, &env, &ep, 10 * period / n_steps, UMB_ODE_DOPRI54, 10.0, 3e-14, 1e-12, 1, NULL), ==, UMB_OK);
	g_assert_cmpint(umb_sim_add_spacecraft(&sim, &sc, r0, v0, q, w, NULL, NULL, NULL), ==, UMB_OK);
	for (int i = 0; i < n_steps; i++)
		g_assert_cmpint(umb_sim_step(&sim, NULL), ==, UMB_OK);
	g_assert_cmpint(umb_orbit_propagate(UMB_GM_EARTH, r0, v0, sim.t_s, r1, v1, NULL), ==, UMB_OK);
	umb_v3_sub(d, sim.sc[0].y + UMB_RB_R, r1);
	g_test_message("VALIDATION|orbit, two-body|Kepler propagation, 10 revolutions|1|%.3e|1e-3|m", umb_v3_norm(d));
	umb_assert_abs(umb_v3_norm(d), 0, 1e-3, "position error after 10 revolutions (m)");
	umb_sim_finish(&sim);
}

/* Zonal J2 model built from text (GM, a, C20 of EGM2008). */
static struct umb_gravity_model *j2_model(void)
{
	static const char text[] = "2 0 -4.84165143790815e-04 0\n";
	struct umb_gravity_load_opts o = { 3.986004415e14, 6378136.3, 0 };
	struct umb_gravity_model *m = NULL;
	struct umb_err err = { 0 };
	g_assert_cmpint(umb_gravity_model_parse(text, sizeof text - 1, "J2", &o, &m, &err), ==, UMB_OK);
	return m;
}

/* J2 secular RAAN rate dOmega/dt = -3/2 n J2 (R/p)^2 cos i (Vallado Eq. 9-41)
 * in MEAN elements: the RAAN at successive ascending nodes over one day
 * drifts at that rate within 0.5% (the bound).  The mean a, e, i are
 * the time averages of the osculating ones over the run (the short-period
 * J2 terms average out); using the osculating initial a instead would be
 * off by ~3.5 x the J2 short-period amplitude of a (~1e-3). */
static void test_j2_raan(void)
{
	struct umb_gravity_model *m = j2_model();
	struct umb_sim_env env = { 0 };
	struct umb_sim sim;
	struct umb_sim_sc sc = { 0 };
	struct umb_time ep;
	struct umb_kep k = { 7.0e6, 0.001, 50.0 * M_PI / 180, 0.0, 0.0, 0.0 };
	double r0[3], v0[3], prev_z = 0;
	const double q[4] = { 1, 0, 0, 0 }, w[3] = { 0, 0, 0 };
	double t_nodes[32], raan[32];
	int n_nodes = 0;
	const double j2 = 4.84165143790815e-04 * sqrt(5.0);

	env.gravity = m;
	env.gravity_degree = 2;
	env.gravity_order = 0;
	env.gravity_method = UMB_GRAVITY_PINES;
	epoch_j2000(&ep);
	plain_body(&sc.body);
	g_assert_cmpint(umb_orbit_kep_to_rv(m->gm_m3_s2, &k, r0, v0, NULL), ==, UMB_OK);
	g_assert_cmpint(umb_sim_init(&sim, &env, &ep, 10.0, UMB_ODE_RK4, 10.0, 0, 0, 1, NULL), ==, UMB_OK);
	g_assert_cmpint(umb_sim_add_spacecraft(&sim, &sc, r0, v0, q, w, NULL, NULL, NULL), ==, UMB_OK);
	prev_z = r0[2];
	double sum_a = 0, sum_e = 0, sum_i = 0;
	long n_avg = 0;
	while (sim.t_s < 86400.0 && n_nodes < 32) {
		struct umb_kep osc;
		g_assert_cmpint(umb_sim_step(&sim, NULL), ==, UMB_OK);
		const double *r = sim.sc[0].y + UMB_RB_R, *v = sim.sc[0].y + UMB_RB_V;
		g_assert_cmpint(umb_orbit_rv_to_kep(m->gm_m3_s2, r, v, &osc, NULL), ==, UMB_OK);
		sum_a += osc.a_m;
		sum_e += osc.e;
		sum_i += osc.i_rad;
		n_avg++;
		if (prev_z < 0 && r[2] >= 0) {
			double h[3];
			umb_v3_cross(h, r, v);
			t_nodes[n_nodes] = sim.t_s;
			raan[n_nodes] = atan2(h[0], -h[1]);
			n_nodes++;
		}
		prev_z = r[2];
	}
	g_assert_cmpint(n_nodes, >=, 10);
	/* least-squares slope */
	double st = 0, sr = 0, stt = 0, str = 0;
	for (int i = 0; i < n_nodes; i++) {
		st += t_nodes[i]; sr += raan[i]; stt += t_nodes[i] * t_nodes[i]; str += t_nodes[i] * raan[i];
	}
	double slope = (n_nodes * str - st * sr) / (n_nodes * stt - st * st);
	double am = sum_a / n_avg, em = sum_e / n_avg, im = sum_i / n_avg;
	double n = sqrt(m->gm_m3_s2 / (am * am * am)), p = am * (1 - em * em);
	double expect = -1.5 * n * j2 * (m->radius_m / p) * (m->radius_m / p) * cos(im);
	g_test_message("VALIDATION|orbit, J2 RAAN drift|secular rate -3/2 n J2 (a/p)^2 cos i|%d|%.2e|5e-3|rel",
		       n_nodes, fabs(slope / expect - 1));
	umb_assert_rel(slope, expect, 5e-3, "J2 RAAN rate (rad/s)");
	umb_sim_finish(&sim);
	umb_gravity_model_free(m);
}

/* Small-angle gravity-gradient pitch libration on a circular orbit: pitch
 * obeys theta'' + 3 n^2 (Ix - Iz)/Iy theta = 0 (Wie sec. 6.6; x along track,
 * y = -orbit normal, z nadir), period 2 pi / (n sqrt(3 (Ix - Iz)/Iy)); the
 * measured period (pitch zero crossings) within 0.5%. */
static void test_gg_libration(void)
{
	const double Ix = 100, Iy = 80, Iz = 40;
	const double I[3][3] = { { Ix, 0, 0 }, { 0, Iy, 0 }, { 0, 0, Iz } };
	struct umb_sim_env env = { 0 };
	struct umb_sim sim;
	struct umb_sim_sc sc = { 0 };
	struct umb_time ep;
	const double a = 7.0e6, n = sqrt(UMB_GM_EARTH / (a * a * a));
	double r0[3] = { a, 0, 0 }, v0[3] = { 0, a * n, 0 }, dcm_oi[3][3], q_oi[4], q0[4], w0[3];
	double dq[4], prev = 0, crossings[8];
	int nc = 0;
	const double theta0 = 0.02; /* rad */

	env.gm_m3_s2 = UMB_GM_EARTH;
	epoch_j2000(&ep);
	g_assert_cmpint(umb_rb_body_init(&sc.body, 100, I, NULL, NULL, 0, NULL), ==, UMB_OK);
	sc.dist_mask = UMB_DIST_GG;
	g_assert_cmpint(umb_frames_dcm_lvlh_i(r0, v0, dcm_oi, NULL), ==, UMB_OK);
	umb_dcm_to_q(q_oi, dcm_oi);
	/* body = LVLH turned by theta0 about LVLH y (pitch) */
	const double yax[3] = { 0, 1, 0 };
	umb_q_from_axis_angle(dq, yax, -theta0);
	umb_q_mul(q0, dq, q_oi);
	/* LVLH rotates at -n about its y axis (y = -orbit normal) */
	umb_v3_set(w0, 0, -n, 0);
	{
		double m[3][3];
		umb_q_to_dcm(m, dq);
		umb_m3_mul_v3(w0, m, w0);
	}
	g_assert_cmpint(umb_sim_init(&sim, &env, &ep, 1.0, UMB_ODE_RK4, 1.0, 0, 0, 1, NULL), ==, UMB_OK);
	g_assert_cmpint(umb_sim_add_spacecraft(&sim, &sc, r0, v0, q0, w0, NULL, NULL, NULL), ==, UMB_OK);
	while (sim.t_s < 40000 && nc < 5) {
		double dcm[3][3], qo[4], qc[4], e[4], pitch;
		g_assert_cmpint(umb_sim_step(&sim, NULL), ==, UMB_OK);
		g_assert_cmpint(umb_frames_dcm_lvlh_i(sim.sc[0].y + UMB_RB_R, sim.sc[0].y + UMB_RB_V, dcm, NULL), ==, UMB_OK);
		umb_dcm_to_q(qo, dcm);
		umb_q_conj(qc, qo);
		umb_q_mul(e, sim.sc[0].y + UMB_RB_Q, qc); /* q_bo */
		if (e[0] < 0)
			for (int i = 0; i < 4; i++) e[i] = -e[i];
		pitch = -2.0 * e[2];
		if (sim.t_s > 1 && ((prev < 0 && pitch >= 0) || (prev > 0 && pitch <= 0)))
			crossings[nc++] = sim.t_s - pitch / (pitch - prev); /* linear interpolation, dt = 1 s */
		prev = pitch;
	}
	g_assert_cmpint(nc, ==, 5);
	double period = (crossings[4] - crossings[0]) / 2.0;
	double expect = 2 * M_PI / (n * sqrt(3 * (Ix - Iz) / Iy));
	g_test_message("VALIDATION|attitude, gravity-gradient libration|small-angle pitch period|1|%.2e|5e-3|rel",
		       fabs(period / expect - 1));
	umb_assert_rel(period, expect, 5e-3, "pitch libration period (s)");
	umb_sim_finish(&sim);
}

/* A synthetic SRP table whose values are linear in the direction. */
static struct umb_table *linear_table(const double ref[3])
{
	struct umb_table *t = NULL;
	double *az, *el;
	size_t naz, nel;
	struct umb_table_channel ch[6] = { { "Fx", "m^2" }, { "Fy", "m^2" }, { "Fz", "m^2" },
					   { "Tx", "m^3" }, { "Ty", "m^3" }, { "Tz", "m^3" } };
	g_assert_cmpint(umb_table_grid_full(UMB_TABLE_AXIS_AZ, 10, &az, &naz, NULL), ==, UMB_OK);
	g_assert_cmpint(umb_table_grid_full(UMB_TABLE_AXIS_EL, 10, &el, &nel, NULL), ==, UMB_OK);
	g_assert_cmpint(umb_table_new("srp", az, naz, el, nel, ch, 6, &t, NULL), ==, UMB_OK);
	for (size_t d = 0; d < naz * nel; d++) {
		double u[3], *v = umb_table_values(t, d);
		umb_table_dir(t, d, u, NULL, NULL);
		for (int i = 0; i < 3; i++) {
			v[i] = -2.0 * u[i] + 0.1 * i;
			v[3 + i] = 0.3 * u[(i + 1) % 3];
		}
	}
	umb_v3_copy(t->r_ref_m, ref);
	g_assert_cmpint(umb_table_prepare(t, NULL), ==, UMB_OK);
	free(az);
	free(el);
	return t;
}

/* The SRP torque the simulator applies equals the table lookup at the
 * body-frame Sun direction times the pressure, shifted to the CoM (exact up
 * to round-off: same lookup, same arithmetic). */
static void test_srp_torque_from_table(void)
{
	const double ref[3] = { 0.1, -0.2, 0.3 }, com[3] = { 0.05, 0.02, -0.1 };
	const double I[3][3] = { { 10, 0, 0 }, { 0, 12, 0 }, { 0, 0, 8 } };
	struct umb_table *t = linear_table(ref);
	struct umb_sim_env env = { 0 };
	struct umb_sim sim;
	struct umb_sim_sc sc = { 0 };
	struct umb_time ep;
	const double r0[3] = { 0, 4.2e7, 1e6 }, v0[3] = { -3070, 0, 0 }, w[3] = { 0, 0, 0 };
	double q[4], ch[6], f[3], tq[3], arm[3], extra[3];
	const double ax[3] = { 0.6, 0, 0.8 };

	env.gm_m3_s2 = UMB_GM_EARTH;
	epoch_j2000(&ep);
	g_assert_cmpint(umb_rb_body_init(&sc.body, 500, I, com, NULL, 0, NULL), ==, UMB_OK);
	sc.srp = t;
	sc.dist_mask = UMB_DIST_SRP;
	umb_q_from_axis_angle(q, ax, 0.7);
	g_assert_cmpint(umb_sim_init(&sim, &env, &ep, 1.0, UMB_ODE_RK4, 1.0, 0, 0, 1, NULL), ==, UMB_OK);
	g_assert_cmpint(umb_sim_add_spacecraft(&sim, &sc, r0, v0, q, w, NULL, NULL, NULL), ==, UMB_OK);
	g_assert_cmpint(umb_sim_evaluate(&sim, NULL), ==, UMB_OK);
	const struct umb_sim_out *o = &sim.sc[0].out;
	g_assert_cmpfloat(o->srp_pressure_Pa, >, 4e-6);
	g_assert_cmpint(umb_table_interp(t, o->sun_b, UMB_INTERP_BILINEAR, ch), ==, UMB_OK);
	for (int i = 0; i < 3; i++) {
		f[i] = o->srp_pressure_Pa * ch[i];
		tq[i] = o->srp_pressure_Pa * ch[3 + i];
	}
	umb_v3_sub(arm, ref, com);
	umb_v3_cross(extra, arm, f);
	umb_v3_add(tq, tq, extra);
	for (int i = 0; i < 3; i++) {
		umb_assert_rel(o->f_srp_b[i], f[i], 1e-15, "SRP force");
		umb_assert_rel(o->t_srp_b[i], tq[i], 1e-15, "SRP torque about the CoM");
		umb_assert_rel(sim.sc[0].loads.torque_b[i], tq[i], 1e-15, "torque applied");
	}
	umb_sim_finish(&sim);
	umb_table_free(t);
}

/* Albedo: the force and torque the simulator applies equal the sum over
 * the albedo sources (lib/rt/albedo.c, checked in test-albedo.c) of the SRP
 * table looked up at each source's body-frame direction times E / c,
 * shifted to the CoM: the wiring of frames, pressure and torque arm (same
 * lookups, summed in the same order: round-off only). */
struct alb_ref {
	const struct umb_table *t;
	double dcm_be[3][3], f[3], tq[3];
	size_t n;
};

static void alb_ref_source(void *ctx, const double u_e[3], double e_W_m2)
{
	struct alb_ref *a = ctx;
	double u_b[3], ch[6], p = e_W_m2 / UMB_SPEED_OF_LIGHT_M_S;
	umb_m3_mul_v3(u_b, a->dcm_be, u_e);
	g_assert_cmpint(umb_table_interp(a->t, u_b, UMB_INTERP_BILINEAR, ch), ==, UMB_OK);
	for (int i = 0; i < 3; i++) {
		a->f[i] += p * ch[i];
		a->tq[i] += p * ch[3 + i];
	}
	a->n++;
}

static void test_albedo_from_table(void)
{
	const double ref[3] = { 0.1, -0.2, 0.3 }, com[3] = { 0.05, 0.02, -0.1 };
	const double I[3][3] = { { 10, 0, 0 }, { 0, 12, 0 }, { 0, 0, 8 } };
	struct umb_table *t = linear_table(ref);
	struct umb_albedo_map *map = NULL;
	struct umb_sim_env env = { 0 };
	struct umb_sim sim;
	struct umb_sim_sc sc = { 0 };
	struct umb_time ep;
	struct umb_err err = { 0 };
	double r0[3] = { 7e6, 0, 0 }, v0[3] = { 0, 7.5e3, 0 }, w[3] = { 0, 0, 0 }, q[4];
	const double ax[3] = { 0.6, 0, 0.8 };

	g_assert_cmpint(umb_albedo_uniform(36, 72, 0.3, &map, &err), ==, UMB_OK);
	env.gm_m3_s2 = UMB_GM_EARTH;
	env.albedo = map;
	epoch_j2000(&ep);
	g_assert_cmpint(umb_rb_body_init(&sc.body, 500, I, com, NULL, 0, NULL), ==, UMB_OK);
	sc.srp = t;
	sc.dist_mask = UMB_DIST_ALBEDO;
	umb_q_from_axis_angle(q, ax, 0.7);
	/* first the Sun's direction, then the spacecraft on the day side under it */
	for (int pass = 0; pass < 2; pass++) {
		g_assert_cmpint(umb_sim_init(&sim, &env, &ep, 1.0, UMB_ODE_RK4, 1.0, 0, 0, 1, NULL), ==, UMB_OK);
		g_assert_cmpint(umb_sim_add_spacecraft(&sim, &sc, r0, v0, q, w, NULL, NULL, NULL), ==, UMB_OK);
		g_assert_cmpint(umb_sim_evaluate(&sim, NULL), ==, UMB_OK);
		if (pass == 0) {
			double s[3] = { 0, 0, 0 };
			umb_v3_normalize(s, sim.sc[0].out.r_sun_i);
			umb_v3_scale(r0, s, 7e6);
			umb_sim_finish(&sim);
		}
	}
	const struct umb_sim_out *o = &sim.sc[0].out;
	struct alb_ref a = { t, { { 0 } }, { 0, 0, 0 }, { 0, 0, 0 }, 0 };
	double dcm_bi[3][3], r_e[3], sun_e[3], e_tot, arm[3], extra[3];
	umb_q_to_dcm(dcm_bi, sim.sc[0].y + UMB_RB_Q);
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			a.dcm_be[i][j] = dcm_bi[i][0] * sim.dcm_ei[j][0] + dcm_bi[i][1] * sim.dcm_ei[j][1] +
					 dcm_bi[i][2] * sim.dcm_ei[j][2];
	umb_m3_mul_v3(r_e, sim.dcm_ei, sim.sc[0].y + UMB_RB_R);
	umb_m3_mul_v3(sun_e, sim.dcm_ei, o->r_sun_i);
	double d_sun = umb_v3_norm(sun_e);
	umb_v3_scale(sun_e, sun_e, 1.0 / d_sun);
	double phi = UMB_SOLAR_IRRADIANCE_W_M2 * (UMB_AU_M / d_sun) * (UMB_AU_M / d_sun);
	umb_albedo_sources(map, r_e, sun_e, phi, alb_ref_source, &a, &e_tot, NULL);
	umb_v3_sub(arm, ref, com);
	umb_v3_cross(extra, arm, a.f);
	umb_v3_add(a.tq, a.tq, extra);
	g_test_message("albedo at 629 km under the Sun: %zu sources, %.1f W/m^2, force (%.3e, %.3e, %.3e) N",
		       a.n, e_tot, o->f_albedo_b[0], o->f_albedo_b[1], o->f_albedo_b[2]);
	g_assert_cmpuint(a.n, >, 20);
	umb_assert_rel(o->albedo_W_m2, e_tot, 1e-15, "albedo irradiance");
	for (int i = 0; i < 3; i++) {
		umb_assert_rel(o->f_albedo_b[i], a.f[i], 1e-12, "albedo force");
		umb_assert_rel(o->t_albedo_b[i], a.tq[i], 1e-12, "albedo torque about the CoM");
		umb_assert_rel(sim.sc[0].loads.torque_b[i], a.tq[i], 1e-12, "torque applied");
	}
	/* the force pushes away from the Earth: -2 u, u towards the cells */
	double f_i[3];
	umb_m3t_mul_v3(f_i, dcm_bi, o->f_albedo_b);
	g_assert_cmpfloat(umb_v3_dot(f_i, r0), >, 0.0);
	umb_sim_finish(&sim);
	umb_albedo_free(map);
	umb_table_free(t);
}

/* Sun and Moon interpolated between 10 s nodes agree with the series at
 * mid-interval within a T^2/8 (0.034 m Moon, 0.074 m Sun: the accelerations
 * 2.7e-3 and 5.9e-3 m/s^2 of their geocentric arcs) - bound 0.2 m. */
static void test_ephemeris_interpolation(void)
{
	struct umb_sim_env env = { 0 };
	struct umb_sim sim;
	struct umb_sim_sc sc = { 0 };
	struct umb_time ep, now;
	const double r0[3] = { 7e6, 0, 0 }, v0[3] = { 0, 7.5e3, 0 }, q[4] = { 1, 0, 0, 0 }, w[3] = { 0 };
	double worst = 0;
	epoch_j2000(&ep);
	plain_body(&sc.body);
	env.gm_m3_s2 = UMB_GM_EARTH;
	g_assert_cmpint(umb_sim_init(&sim, &env, &ep, 0.5, UMB_ODE_RK4, 0.5, 0, 0, 1, NULL), ==, UMB_OK);
	g_assert_cmpint(umb_sim_add_spacecraft(&sim, &sc, r0, v0, q, w, NULL, NULL, NULL), ==, UMB_OK);
	for (int k = 0; k < 60; k++) {
		double sun[3], moon[3], d[3];
		g_assert_cmpint(umb_sim_evaluate(&sim, NULL), ==, UMB_OK);
		now = ep;
		now.tt[1] += sim.t_s / 86400.0;
		g_assert_cmpint(umb_sun_pos_gcrf(now.tt[0], now.tt[1], sun, NULL), ==, UMB_OK);
		g_assert_cmpint(umb_moon_pos_gcrf(now.tt[0], now.tt[1], moon, NULL), ==, UMB_OK);
		umb_v3_sub(d, sim.sc[0].out.r_sun_i, sun);
		worst = fmax(worst, umb_v3_norm(d));
		umb_v3_sub(d, sim.sc[0].out.r_moon_i, moon);
		worst = fmax(worst, umb_v3_norm(d));
		g_assert_cmpint(umb_sim_integrate(&sim, NULL), ==, UMB_OK);
	}
	umb_assert_abs(worst, 0, 0.2, "interpolated Sun/Moon position (m)");
	umb_sim_finish(&sim);
}

/* Mass properties changed between steps: the angular momentum is kept and
 * the rate follows the new inertia; a bad inertia is refused untouched. */
static void test_mass_change(void)
{
	struct umb_sim_env env = { 0 };
	struct umb_sim sim;
	struct umb_sim_sc sc = { 0 };
	struct umb_time ep;
	const double r0[3] = { 7e6, 0, 0 }, v0[3] = { 0, 7.5e3, 0 }, q[4] = { 1, 0, 0, 0 }, w[3] = { 0.01, 0, 0.02 };
	const double I2[3][3] = { { 20, 0, 0 }, { 0, 24, 0 }, { 0, 0, 16 } }, bad[3][3] = { { -1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
	struct umb_err err = { 0 };
	epoch_j2000(&ep);
	plain_body(&sc.body);
	env.gm_m3_s2 = UMB_GM_EARTH;
	g_assert_cmpint(umb_sim_init(&sim, &env, &ep, 1, UMB_ODE_RK4, 1, 0, 0, 1, NULL), ==, UMB_OK);
	g_assert_cmpint(umb_sim_add_spacecraft(&sim, &sc, r0, v0, q, w, NULL, NULL, NULL), ==, UMB_OK);
	g_assert_cmpint(umb_sim_set_mass_properties(&sim, 0, 80, I2, NULL, NULL), ==, UMB_OK);
	/* H = diag(10,12,8) w = (0.1, 0, 0.16) -> w = (0.005, 0, 0.01) */
	umb_assert_abs(sim.sc[0].y[UMB_RB_W], 0.005, 1e-15, "w_x after the change");
	umb_assert_abs(sim.sc[0].y[UMB_RB_W + 2], 0.01, 1e-15, "w_z after the change");
	g_assert_cmpfloat(sim.sc[0].body.mass_kg, ==, 80);
	double before = sim.sc[0].y[UMB_RB_W];
	g_assert_cmpint(umb_sim_set_mass_properties(&sim, 0, 80, bad, NULL, &err), ==, UMB_ERR_INVALID);
	g_assert_cmpfloat(sim.sc[0].y[UMB_RB_W], ==, before);
	g_assert_cmpint(umb_sim_step(&sim, NULL), ==, UMB_OK);
	umb_sim_finish(&sim);
}

static void test_bad_input(void)
{
	struct umb_sim_env env = { 0 };
	struct umb_sim sim;
	struct umb_sim_sc sc = { 0 };
	struct umb_time ep;
	struct umb_err err = { 0 };
	const double r0[3] = { 7e6, 0, 0 }, v0[3] = { 0, 7.5e3, 0 }, w[3] = { 0 };
	const double qbad[4] = { 1.1, 0, 0, 0 };
	epoch_j2000(&ep);
	plain_body(&sc.body);
	g_assert_cmpint(umb_sim_init(&sim, &env, &ep, 0.1, UMB_ODE_RK4, 0.5, 0, 0, 1, &err), ==, UMB_ERR_INVALID);
	g_assert_nonnull(strstr(err.msg, "not larger than the external step"));
	g_assert_cmpint(umb_sim_init(&sim, &env, &ep, 1, UMB_ODE_RK4, 0.5, 0, 0, 1, &err), ==, UMB_OK);
	g_assert_cmpint(umb_sim_add_spacecraft(&sim, &sc, r0, v0, qbad, w, NULL, NULL, &err), ==, UMB_ERR_INVALID);
	g_assert_nonnull(strstr(err.msg, "unit quaternion"));
	g_assert_cmpuint(sim.n_sc, ==, 0);
	umb_sim_finish(&sim);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/sim/two-body", test_two_body);
	g_test_add_func("/sim/j2-raan-drift", test_j2_raan);
	g_test_add_func("/sim/gg-libration", test_gg_libration);
	g_test_add_func("/sim/srp-torque-from-table", test_srp_torque_from_table);
	g_test_add_func("/sim/albedo-from-table", test_albedo_from_table);
	g_test_add_func("/sim/ephemeris-interpolation", test_ephemeris_interpolation);
	g_test_add_func("/sim/mass-change", test_mass_change);
	g_test_add_func("/sim/bad-input", test_bad_input);
	return g_test_run();
}
