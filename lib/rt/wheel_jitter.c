/* Reaction-wheel static and dynamic imbalance and speed-dependent
 * disturbance harmonics as step means (umbra/wheel_jitter.h). */
#include "umbra/wheel_jitter.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "umbra/rigidbody.h"
#include "umbra/vecmath.h"

#define OFF(f) offsetof(struct umb_rwj_config, f)
static const struct umb_param params[] = {
	{ "static_kgm", UMB_PARAM_NUM, 0, 0, 1, "0", "kg m", "static imbalance U_s of each wheel (radial force U_s w^2)", OFF(static_kgm), NULL },
	{ "dynamic_kgm2", UMB_PARAM_NUM, 0, 0, 1, "0", "kg m^2", "dynamic imbalance U_d of each wheel (radial torque U_d w^2)", OFF(dynamic_kgm2), NULL },
	{ "positions_m", UMB_PARAM_LIST, 3 * UMB_RB_MAX_WHEELS, -100, 100, "", "m", "wheel positions, 3 per wheel, body (empty: at the centre of mass)", OFF(positions_m), NULL },
	{ "harmonics", UMB_PARAM_LIST, UMB_RWJ_MAX_HARM, 0.01, 100, "", "", "disturbance harmonics h_i, multiples of the wheel speed", OFF(harmonics), NULL },
	{ "harmonic_Nms2", UMB_PARAM_LIST, UMB_RWJ_MAX_HARM, 0, 1, "", "N m s^2", "radial torque amplitude C_i of each harmonic (C_i w^2)", OFF(harmonic_Nms2), NULL },
};
#undef OFF

#define OUT(f) offsetof(struct umb_rwj, f)
static const struct umb_comp_channel channels[] = {
	{ "rw_jitter_force_b", 3, "N", "wheel imbalance: mean force of the step, body", OUT(force_b) },
	{ "rw_jitter_torque_b", 3, "Nm", "wheel imbalance and harmonics: mean torque of the step about the CoM, body", OUT(torque_b) },
};
#undef OUT

void umb_rwj_mean_rotation(double p0, double dp, double *c, double *s)
{
	if (fabs(dp) < 1e-6) { /* series: the mean of cos(p0 + t) over [0, dp] */
		double m = p0 + 0.5 * dp, k = 1 - dp * dp / 24;
		*c = cos(m) * k;
		*s = sin(m) * k;
		return;
	}
	*c = (sin(p0 + dp) - sin(p0)) / dp;
	*s = (cos(p0) - cos(p0 + dp)) / dp;
}

static enum umb_status comp_init(void *state, const void *config, const struct umb_comp_setup *setup,
				 struct umb_err *err)
{
	struct umb_rwj *j = state;
	const struct umb_rwj_config *c = config;
	size_t n = setup->body->n_wheels;
	int np = 0, nh = 0, nc = 0;
	if (n == 0)
		return umb_err_set(err, UMB_ERR_INVALID, "the spacecraft has no wheels ([wheels] count = 0)");
	while (np < 3 * UMB_RB_MAX_WHEELS && isfinite(c->positions_m[np]))
		np++;
	while (nh < UMB_RWJ_MAX_HARM && isfinite(c->harmonics[nh]))
		nh++;
	while (nc < UMB_RWJ_MAX_HARM && isfinite(c->harmonic_Nms2[nc]))
		nc++;
	if (np != 0 && np != (int)(3 * n))
		return umb_err_set(err, UMB_ERR_INVALID, "positions_m: %d numbers for %zu wheels (3 per wheel, or none)", np, n);
	if (nh != nc)
		return umb_err_set(err, UMB_ERR_INVALID, "harmonics and harmonic_Nms2: %d and %d numbers (one amplitude per harmonic)",
				   nh, nc);
	if (!(c->static_kgm >= 0 && c->dynamic_kgm2 >= 0))
		return umb_err_set(err, UMB_ERR_INVALID, "static_kgm and dynamic_kgm2 must not be negative");
	memset(j, 0, sizeof *j);
	for (size_t k = 0; k < UMB_RB_MAX_WHEELS; k++)
		for (int i = 0; i < UMB_RWJ_MAX_HARM + 2; i++)
			j->end_rad[k][i] = NAN;
	j->cfg = *c;
	j->n_wheels = n;
	j->n_harm = nh;
	for (size_t k = 0; k < n; k++) {
		const double *a = setup->body->wheels[k].axis_b;
		double t[3] = { fabs(a[0]) < 0.9 ? 1 : 0, fabs(a[0]) < 0.9 ? 0 : 1, 0 };
		umb_v3_cross(j->e1[k], a, t);
		umb_v3_normalize(j->e1[k], j->e1[k]);
		umb_v3_cross(j->e2[k], a, j->e1[k]);
		if (np)
			memcpy(j->r_b[k], c->positions_m + 3 * k, sizeof j->r_b[k]);
		else
			umb_v3_copy(j->r_b[k], setup->body->com_b);
	}
	return UMB_OK;
}

static void comp_finish(void *state)
{
	(void)state;
}

/* Add amp times the step mean of the vector turning from angle *p0 by dp in
 * (e1, e2), then advance *p0 by dp (wrapped to [0, 2 pi)).  The same numbers
 * as umb_rwj_mean_rotation(*p0, dp) bit for bit, with the sine and cosine of
 * the step's end kept for the next step's start: fmod leaves an end below
 * 2 pi unchanged, so the start's sincos is only computed after a wrap (one
 * step in four at 1,500 rpm and 0.01 s instead of every step). */
static void add_rotating(double out[3], double amp, double *p0, double dp, const double e1[3], const double e2[3],
			 double *end_rad, double *end_sin, double *end_cos)
{
	double c, s, p = *p0;
	if (fabs(dp) < 1e-6) {
		umb_rwj_mean_rotation(p, dp, &c, &s);
		*end_rad = NAN;
	} else {
		double s0, c0, p1 = p + dp, s1 = sin(p1), c1 = cos(p1);
		if (p == *end_rad) {
			s0 = *end_sin;
			c0 = *end_cos;
		} else {
			s0 = sin(p);
			c0 = cos(p);
		}
		c = (s1 - s0) / dp;
		s = (c0 - c1) / dp;
		*end_rad = p1;
		*end_sin = s1;
		*end_cos = c1;
	}
	umb_v3_axpy(out, out, amp * c, e1);
	umb_v3_axpy(out, out, amp * s, e2);
	*p0 = fmod(p + dp, 2 * M_PI);
}

static void comp_step(void *state, struct umb_comp_io *io, struct umb_rng *rng)
{
	struct umb_rwj *j = state;
	const struct umb_rwj_config *c = &j->cfg;
	if (!j->phases_drawn) { /* once, from the instance's own generator */
		for (size_t k = 0; k < j->n_wheels; k++)
			for (int i = 0; i < j->n_harm + 2; i++)
				j->phase[k][i] = 2 * M_PI * umb_rng_uniform(rng);
		j->phases_drawn = 1;
	}
	umb_v3_set(j->force_b, 0, 0, 0);
	umb_v3_set(j->torque_b, 0, 0, 0);
	for (size_t k = 0; k < j->n_wheels; k++) {
		double w = umb_rb_wheel_speed(io->body, io->y, k), w2 = w * w, dp = w * io->dt_s, f[3] = { 0, 0, 0 }, r[3], m[3];
		double *a = j->phase[k]; /* the angle of each turning vector: static, dynamic, harmonics */
		double *er = j->end_rad[k], *es = j->end_sin[k], *ec = j->end_cos[k];
		add_rotating(f, c->static_kgm * w2, &a[0], dp, j->e1[k], j->e2[k], &er[0], &es[0], &ec[0]);
		add_rotating(j->torque_b, c->dynamic_kgm2 * w2, &a[1], dp, j->e1[k], j->e2[k], &er[1], &es[1], &ec[1]);
		for (int i = 0; i < j->n_harm; i++)
			add_rotating(j->torque_b, c->harmonic_Nms2[i] * w2, &a[2 + i], c->harmonics[i] * dp, j->e1[k],
				     j->e2[k], &er[2 + i], &es[2 + i], &ec[2 + i]);
		umb_v3_add(j->force_b, j->force_b, f);
		umb_v3_sub(r, j->r_b[k], io->body->com_b);
		umb_v3_cross(m, r, f);
		umb_v3_add(j->torque_b, j->torque_b, m);
	}
	umb_v3_add(io->torque_b, io->torque_b, j->torque_b);
	umb_v3_add(io->force_b, io->force_b, j->force_b);
}

const struct umb_comp_type umb_wheel_jitter_type = {
	"wheel_jitter", "reaction-wheel static/dynamic imbalance and speed-dependent harmonics (HPS 2.4.7)",
	UMB_COMP_ACTUATOR, sizeof(struct umb_rwj_config), sizeof(struct umb_rwj),
	params, sizeof params / sizeof params[0], channels, sizeof channels / sizeof channels[0],
	comp_init, comp_finish, comp_step,
};
