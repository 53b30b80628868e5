/* umbra sim: the multi-body spacecraft of a scenario (issue 11): [body:NAME]
 * and [tank:NAME] groups -> umbra/multibody.h definitions, the joint-drive
 * profiles fed to the simulator before each step, and the per-body output
 * channels.  Errors name the scenario group and key. */
#include "sim_multibody.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "umbra/cnum.h"
#include "umbra/table.h"
#include "umbra/vecmath.h"

#define MAX_PROFILE 64

struct sim_mb {
	size_t n;                                /* definitions (bodies + 2 per tank) */
	char *names[UMB_MB_MAX_BODIES];          /* output names */
	struct umb_mb_body_def defs[UMB_MB_MAX_BODIES];
	int drive[UMB_MB_MAX_BODIES];            /* 0 none, 1 angle, 2 rate profile */
	size_t np[UMB_MB_MAX_BODIES];
	double pt[UMB_MB_MAX_BODIES][MAX_PROFILE], pv[UMB_MB_MAX_BODIES][MAX_PROFILE];
	double pint[UMB_MB_MAX_BODIES][MAX_PROFILE]; /* rate profile: its integral at each node */
	struct umb_mb_points *points[UMB_MB_MAX_BODIES]; /* modal file: its named points (NULL: none) */
	int has_tip[UMB_MB_MAX_BODIES];          /* beam generator: tip shapes known */
	double tip[UMB_MB_MAX_BODIES][10][6];
	double los_b[3];
	size_t nb;                               /* [body:NAME] groups (the first nb definitions) */
	struct umb_table *tables[2 * UMB_MB_MAX_BODIES];
	size_t n_tables;
	struct umb_sim_body_table bt[UMB_MB_MAX_BODIES];
	size_t n_bt;
};

void sim_mb_free(struct sim_mb *m)
{
	if (!m)
		return;
	for (size_t i = 0; i < m->n; i++)
		g_free(m->names[i]);
	for (size_t i = 0; i < m->n_tables; i++)
		umb_table_free(m->tables[i]);
	for (size_t i = 0; i < UMB_MB_MAX_BODIES; i++)
		g_free(m->points[i]);
	free(m);
}

/* 3 or 6 inertia numbers -> symmetric matrix; 0 on a bad count. */
static int inertia_matrix(const double *iv, size_t n, double I[3][3])
{
	if (n != 3 && n != 6)
		return 0;
	memset(I, 0, 9 * sizeof(double));
	I[0][0] = iv[0]; I[1][1] = iv[1]; I[2][2] = iv[2];
	if (n == 6) {
		I[0][1] = I[1][0] = iv[3];
		I[0][2] = I[2][0] = iv[4];
		I[1][2] = I[2][1] = iv[5];
	}
	return 1;
}

/* Positive definite (Cholesky pivots > 0, relative to the trace). */
static int pos_def(const double I[3][3])
{
	double l[3][3] = { { 0 } }, tr = I[0][0] + I[1][1] + I[2][2];
	if (!(tr > 0))
		return 0;
	for (int i = 0; i < 3; i++)
		for (int j = 0; j <= i; j++) {
			double s = I[i][j];
			for (int k = 0; k < j; k++)
				s -= l[i][k] * l[j][k];
			if (i == j) {
				if (!(s > 1e-12 * tr))
					return 0;
				l[i][i] = sqrt(s);
			} else {
				l[i][j] = s / l[j][j];
			}
		}
	return 1;
}

/* Unit vector of key, or an error. */
static enum umb_status unit_vec(const struct scenario *sc, const char *grp, const char *name, const char *key,
				double u[3], struct umb_err *err)
{
	double a[3];
	scenario_doubles(sc, grp, name, key, a, 3);
	if (!(fabs(umb_v3_norm(a) - 1.0) <= 1e-6))
		return umb_err_set(err, UMB_ERR_INVALID, "%s: [%s%s%s] %s: (%g, %g, %g) is not a unit vector", sc->path,
				   grp, *name ? " " : "", name, key, a[0], a[1], a[2]);
	umb_v3_normalize(u, a);
	return UMB_OK;
}

#define GERR(st, ...) umb_err_set(err, st, __VA_ARGS__)
#define GRP_FMT "%s: [%s%s%s] "
#define GRP_ARGS sc->path, grp, *name ? " " : "", name

/* The drive profile of a body. */
static enum umb_status drive_profile(const struct scenario *sc, const char *grp, const char *name, struct sim_mb *m,
				     size_t i, struct umb_err *err)
{
	struct umb_mb_body_def *d = &m->defs[i];
	char *drv = scenario_string(sc, grp, name, "drive");
	size_t nt, nv;
	m->drive[i] = !strcmp(drv, "angle") ? 1 : !strcmp(drv, "rate") ? 2 : 0;
	g_free(drv);
	if (!m->drive[i])
		return UMB_OK;
	if (d->type != UMB_MB_REVOLUTE && d->type != UMB_MB_PRISMATIC)
		return GERR(UMB_ERR_INVALID, GRP_FMT "drive: only a revolute or prismatic joint is driven", GRP_ARGS);
	nt = scenario_doubles(sc, grp, name, "drive_times_s", m->pt[i], MAX_PROFILE);
	nv = scenario_doubles(sc, grp, name, "drive_values", m->pv[i], MAX_PROFILE);
	if (nt == 0 || nt != nv)
		return GERR(UMB_ERR_INVALID, GRP_FMT "drive_values: %zu values for %zu drive_times_s (one per time)",
			    GRP_ARGS, nv, nt);
	for (size_t k = 1; k < nt; k++)
		if (!(m->pt[i][k] > m->pt[i][k - 1]))
			return GERR(UMB_ERR_INVALID, GRP_FMT "drive_times_s: time %zu (%g s) is not after time %zu (%g s)",
				    GRP_ARGS, k + 1, m->pt[i][k], k, m->pt[i][k - 1]);
	m->np[i] = nt;
	d->driven = 1;
	d->motor_kp = scenario_double(sc, grp, name, "motor_kp");
	d->motor_kd = scenario_double(sc, grp, name, "motor_kd");
	d->motor_max = scenario_double(sc, grp, name, "motor_max");
	if (!(d->motor_max > 0))
		return GERR(UMB_ERR_INVALID, GRP_FMT "motor_max: a driven joint needs a motor limit > 0", GRP_ARGS);
	/* rate profile: coordinate = integral of the rate from 0 at t = 0 (the
	 * rate is the first value before the first time) */
	m->pint[i][0] = m->pv[i][0] * m->pt[i][0];
	for (size_t k = 1; k < nt; k++)
		m->pint[i][k] = m->pint[i][k - 1] +
				0.5 * (m->pv[i][k] + m->pv[i][k - 1]) * (m->pt[i][k] - m->pt[i][k - 1]);
	return UMB_OK;
}

/* Flexible appendage: exactly one of modal_file, modal_freq_hz, beam_length_m. */
static enum umb_status flexible(const struct scenario *sc, const char *grp, const char *name, struct sim_mb *m,
				size_t i, struct umb_err *err)
{
	struct umb_mb_body_def *d = &m->defs[i];
	char *file = scenario_path(sc, grp, name, "modal_file");
	double f[UMB_MB_MAX_MODES + 1], z[UMB_MB_MAX_MODES + 1], P[6 * UMB_MB_MAX_MODES];
	size_t nf = scenario_doubles(sc, grp, name, "modal_freq_hz", f, UMB_MB_MAX_MODES + 1);
	double L = scenario_double(sc, grp, name, "beam_length_m");
	int sources = (file != NULL) + (nf > 0 || scenario_given(sc, grp, name, "modal_freq_hz")) + (L > 0);
	enum umb_status st = UMB_OK;

	if (sources != 1) {
		g_free(file);
		return GERR(UMB_ERR_INVALID, GRP_FMT "joint = flexible: give exactly one of modal_file, modal_freq_hz "
			    "(with mass_kg, com_m, inertia_kgm2) or beam_length_m (got %d)", GRP_ARGS, sources);
	}
	if (file) {
		struct umb_mb_points *pts = g_new0(struct umb_mb_points, 1);
		st = umb_mb_modal_read_points(file, d, pts, err);
		g_free(file);
		if (st || pts->n == 0) {
			g_free(pts);
			pts = NULL;
		}
		m->points[i] = pts;
		if (st)
			umb_err_prefix(err, GRP_FMT "modal_file: ", GRP_ARGS);
		return st;
	}
	if (L > 0) {
		double axis[3], bend[3];
		if ((st = unit_vec(sc, grp, name, "axis", axis, err)) ||
		    (st = unit_vec(sc, grp, name, "bend_axis", bend, err)))
			return st;
		st = umb_mb_cantilever(d, L, scenario_double(sc, grp, name, "beam_mass_kg"),
				       scenario_double(sc, grp, name, "beam_ei_Nm2"),
				       (size_t)scenario_int(sc, grp, name, "beam_modes"),
				       scenario_double(sc, grp, name, "beam_zeta"), axis, bend, m->tip[i], err);
		if (st)
			umb_err_prefix(err, GRP_FMT "beam_length_m, beam_mass_kg, beam_ei_Nm2, axis, bend_axis: ", GRP_ARGS);
		m->has_tip[i] = !st;
		return st;
	}
	/* inline modal data */
	if (nf > UMB_MB_MAX_MODES)
		return GERR(UMB_ERR_INVALID, GRP_FMT "modal_freq_hz: more than %d modes", GRP_ARGS, UMB_MB_MAX_MODES);
	if (nf == 0)
		return GERR(UMB_ERR_INVALID, GRP_FMT "modal_freq_hz: no frequency given", GRP_ARGS);
	for (size_t k = 0; k < nf; k++)
		if (!(f[k] > 0))
			return GERR(UMB_ERR_INVALID, GRP_FMT "modal_freq_hz: mode %zu frequency %g Hz is not positive",
				    GRP_ARGS, k + 1, f[k]);
	size_t nz = scenario_doubles(sc, grp, name, "modal_zeta", z, UMB_MB_MAX_MODES + 1);
	if (nz != nf)
		return GERR(UMB_ERR_INVALID, GRP_FMT "modal_zeta: %zu damping ratios for %zu modes (one per mode)",
			    GRP_ARGS, nz, nf);
	size_t np = scenario_doubles(sc, grp, name, "modal_partic", P, 6 * UMB_MB_MAX_MODES);
	if (np != 6 * nf)
		return GERR(UMB_ERR_INVALID, GRP_FMT "modal_partic: %zu numbers for %zu modes: the participation "
			    "matrix is %zu x 6 (6 per mode)", GRP_ARGS, np, nf, nf);
	d->type = UMB_MB_MODAL;
	d->n_modes = nf;
	for (size_t k = 0; k < nf; k++) {
		d->freq_rad_s[k] = 2 * M_PI * f[k];
		d->zeta[k] = z[k];
		memcpy(d->partic[k], P + 6 * k, 6 * sizeof(double));
	}
	return UMB_OK;
}

/* Rigid mass properties of a body group. */
static enum umb_status mass_props(const struct scenario *sc, const char *grp, const char *name,
				  struct umb_mb_body_def *d, struct umb_err *err)
{
	double iv[6];
	size_t ni = scenario_doubles(sc, grp, name, "inertia_kgm2", iv, 6);
	d->mass_kg = scenario_double(sc, grp, name, "mass_kg");
	scenario_doubles(sc, grp, name, "com_m", d->com_c, 3);
	if (!inertia_matrix(iv, ni, d->inertia_c))
		return GERR(UMB_ERR_INVALID, GRP_FMT "inertia_kgm2: give Ixx,Iyy,Izz or Ixx,Iyy,Izz,Ixy,Ixz,Iyz", GRP_ARGS);
	if (d->mass_kg > 0 && !pos_def((const double(*)[3])d->inertia_c))
		return GERR(UMB_ERR_INVALID, GRP_FMT "inertia_kgm2: the inertia of a body with mass is not positive "
			    "definite (%g,%g,%g,%g,%g,%g kg m^2)", GRP_ARGS, d->inertia_c[0][0], d->inertia_c[1][1],
			    d->inertia_c[2][2], d->inertia_c[0][1], d->inertia_c[0][2], d->inertia_c[1][2]);
	if (d->mass_kg == 0 && (d->inertia_c[0][0] != 0 || d->inertia_c[1][1] != 0 || d->inertia_c[2][2] != 0 ||
				d->inertia_c[0][1] != 0 || d->inertia_c[0][2] != 0 || d->inertia_c[1][2] != 0))
		return GERR(UMB_ERR_INVALID, GRP_FMT "inertia_kgm2: a massless body (mass_kg = 0) has no inertia",
			    GRP_ARGS);
	return UMB_OK;
}

/* Definition index + 1 of the body named p (0: hub), -1: none. */
static int parent_index(const struct sim_mb *m, size_t n_named, const char *p)
{
	if (!strcmp(p, "hub"))
		return 0;
	for (size_t k = 0; k < n_named; k++)
		if (!strcmp(m->names[k], p))
			return (int)k + 1;
	return -1;
}

/* Linear interpolation of a tank parameter list at fill fraction x. */
static double at_fill(const double *fp, size_t nfp, const double *v, double x)
{
	if (nfp <= 1)
		return v[0];
	for (size_t k = 1; k < nfp; k++)
		if (x <= fp[k])
			return v[k - 1] + (v[k] - v[k - 1]) * (x - fp[k - 1]) / (fp[k] - fp[k - 1]);
	return v[nfp - 1];
}

static enum umb_status tank(const struct scenario *sc, const char *grp, const char *name, struct sim_mb *m,
			    size_t n_named, struct umb_err *err)
{
	double fp[32], ms[32], len[32], ks[32], pos[3], dir[3];
	size_t nfp = scenario_doubles(sc, grp, name, "fill_points", fp, 32);
	size_t n_need = nfp ? nfp : 1, nm, nl, nk;
	double x = scenario_double(sc, grp, name, "fill_fraction"), mass, damping;
	char *model = scenario_string(sc, grp, name, "model"), *par = scenario_string(sc, grp, name, "parent");
	int pendulum = !strcmp(model, "pendulum"), parent = parent_index(m, n_named, par ? par : "hub");
	enum umb_status st;
	size_t i = m->n;
	g_free(model);
	if (parent < 0) {
		st = GERR(UMB_ERR_INVALID, GRP_FMT "parent: no [body:%s] (hub or a body of this spacecraft)", GRP_ARGS, par);
		g_free(par);
		return st;
	}
	g_free(par);
	if (m->n + 2 > UMB_MB_MAX_BODIES)
		return GERR(UMB_ERR_INVALID, GRP_FMT "more than %d bodies (a tank takes two)", GRP_ARGS, UMB_MB_MAX_BODIES);
	for (size_t k = 1; k < nfp; k++)
		if (!(fp[k] > fp[k - 1]))
			return GERR(UMB_ERR_INVALID, GRP_FMT "fill_points: not increasing at point %zu", GRP_ARGS, k + 1);
	if (nfp && (x < fp[0] || x > fp[nfp - 1]))
		return GERR(UMB_ERR_RANGE, GRP_FMT "fill_fraction = %g: outside the fill_points %g .. %g", GRP_ARGS, x,
			    fp[0], fp[nfp - 1]);
	nm = scenario_doubles(sc, grp, name, "slosh_mass_kg", ms, 32);
	if (nm != n_need)
		return GERR(UMB_ERR_INVALID, GRP_FMT "slosh_mass_kg: %zu values for %zu fill points", GRP_ARGS, nm, n_need);
	mass = at_fill(fp, nfp, ms, x);
	damping = scenario_double(sc, grp, name, "damping");
	scenario_doubles(sc, grp, name, "position_m", pos, 3);
	if ((st = unit_vec(sc, grp, name, "direction", dir, err)))
		return st;
	if (pendulum) {
		nl = scenario_doubles(sc, grp, name, "length_m", len, 32);
		if (nl != n_need)
			return GERR(UMB_ERR_INVALID, GRP_FMT "length_m: %zu values for %zu fill points", GRP_ARGS, nl, n_need);
		st = umb_mb_slosh_pendulum(m->defs + i, parent, (int)i + 1, pos, dir, mass, at_fill(fp, nfp, len, x),
					   damping, err);
	} else {
		nk = scenario_doubles(sc, grp, name, "stiffness_N_m", ks, 32);
		if (nk != n_need)
			return GERR(UMB_ERR_INVALID, GRP_FMT "stiffness_N_m: %zu values for %zu fill points", GRP_ARGS, nk,
				    n_need);
		st = umb_mb_slosh_spring(m->defs + i, parent, (int)i + 1, pos, dir, mass, at_fill(fp, nfp, ks, x),
					 damping, err);
	}
	if (st) {
		umb_err_prefix(err, GRP_FMT, GRP_ARGS);
		return st;
	}
	const char *tn = strchr(grp, ':') + 1;
	m->names[i] = g_strdup_printf("%s_%s", tn, pendulum ? "gimbal" : "slide");
	m->names[i + 1] = g_strdup(tn);
	m->defs[i].name = m->names[i];
	m->defs[i + 1].name = m->names[i + 1];
	m->n += 2;
	return UMB_OK;
}

enum umb_status sim_mb_build(const struct scenario *sc, const char *name, const struct umb_rb_body *hub,
			     struct sim_mb **out, struct umb_mb **mb_out, struct umb_err *err)
{
	char **bodies = scenario_mb_groups(sc, "body:", name), **tanks = scenario_mb_groups(sc, "tank:", name);
	char *parents[UMB_MB_MAX_BODIES] = { 0 };
	struct sim_mb *m = NULL;
	enum umb_status st = UMB_OK;
	size_t nb = g_strv_length(bodies), nt = g_strv_length(tanks);

	*out = NULL;
	*mb_out = NULL;
	if (nb + nt == 0) {
		if (scenario_has_group(sc, "multibody", name))
			st = umb_err_set(err, UMB_ERR_INVALID, "%s: [multibody%s%s] without any [body:NAME] or [tank:NAME]",
					 sc->path, *name ? " " : "", name);
		goto done;
	}
	if (nb + 2 * nt > UMB_MB_MAX_BODIES) {
		st = umb_err_set(err, UMB_ERR_INVALID, "%s: [%s%s%s]: %zu bodies and %zu tanks make more than %d bodies",
				 sc->path, bodies[0] ? bodies[0] : tanks[0], *name ? " " : "", name, nb, nt,
				 UMB_MB_MAX_BODIES);
		goto done;
	}
	m = calloc(1, sizeof *m);
	if (!m) {
		st = umb_err_set(err, UMB_ERR_NOMEM, "out of memory");
		goto done;
	}
	m->los_b[2] = 1;
	if (scenario_has_group(sc, "multibody", name) &&
	    (st = unit_vec(sc, "multibody", name, "los_b", m->los_b, err)))
		goto done;
	for (size_t i = 0; i < nb; i++) {
		m->names[i] = g_strdup(bodies[i] + strlen("body:"));
		m->n = i + 1;
	}
	m->nb = nb;
	/* names unique over bodies and tanks' bodies */
	for (size_t i = 0; i < nb; i++) {
		const char *grp = bodies[i];
		struct umb_mb_body_def *d = &m->defs[i];
		char *joint = scenario_string(sc, grp, name, "joint");
		double q[4];
		int p;
		parents[i] = scenario_string(sc, grp, name, "parent");
		p = parent_index(m, nb, parents[i] ? parents[i] : "hub");
		if (p < 0) {
			st = GERR(UMB_ERR_INVALID, GRP_FMT "parent: no [body:%s] (hub or a body of this spacecraft)", GRP_ARGS,
				  parents[i]);
			g_free(joint);
			goto done;
		}
		if (p == (int)i + 1) {
			st = GERR(UMB_ERR_INVALID, GRP_FMT "parent: a body cannot be its own parent (a cycle)", GRP_ARGS);
			g_free(joint);
			goto done;
		}
		d->name = m->names[i];
		d->parent = p;
		scenario_doubles(sc, grp, name, "position_m", d->pos_p, 3);
		scenario_doubles(sc, grp, name, "q_cp", q, 4);
		if (!(fabs(umb_q_norm(q) - 1.0) <= 1e-6)) {
			st = GERR(UMB_ERR_INVALID, GRP_FMT "q_cp: not a unit quaternion (|q| = %.9g)", GRP_ARGS, umb_q_norm(q));
			g_free(joint);
			goto done;
		}
		umb_q_normalize(q);
		memcpy(d->q_cp0, q, sizeof q);
		d->type = !strcmp(joint, "revolute") ? UMB_MB_REVOLUTE : !strcmp(joint, "prismatic") ? UMB_MB_PRISMATIC :
			  !strcmp(joint, "spherical") ? UMB_MB_SPHERICAL : !strcmp(joint, "flexible") ? UMB_MB_MODAL :
			  UMB_MB_FIXED;
		g_free(joint);
		if (d->type == UMB_MB_REVOLUTE || d->type == UMB_MB_PRISMATIC) {
			if ((st = unit_vec(sc, grp, name, "axis", d->axis_c, err)))
				goto done;
		}
		d->stiffness = scenario_double(sc, grp, name, "stiffness");
		d->damping = scenario_double(sc, grp, name, "damping");
		d->rest = scenario_double(sc, grp, name, "rest");
		d->initial_pos = scenario_double(sc, grp, name, "initial_pos");
		if (scenario_given(sc, grp, name, "initial_pos") && d->type != UMB_MB_REVOLUTE &&
		    d->type != UMB_MB_PRISMATIC) {
			st = GERR(UMB_ERR_INVALID, GRP_FMT "initial_pos: only a revolute or prismatic joint has one "
				  "coordinate to start from", GRP_ARGS);
			goto done;
		}
		d->lower = scenario_double(sc, grp, name, "lower");
		d->upper = scenario_double(sc, grp, name, "upper");
		d->limit_stiffness = scenario_double(sc, grp, name, "limit_stiffness");
		d->limit_damping = scenario_double(sc, grp, name, "limit_damping");
		if (d->type == UMB_MB_MODAL) {
			if (scenario_given(sc, grp, name, "mass_kg") || scenario_given(sc, grp, name, "inertia_kgm2") ||
			    scenario_given(sc, grp, name, "modal_freq_hz"))
				if ((st = mass_props(sc, grp, name, d, err)))
					goto done;
			if ((st = flexible(sc, grp, name, m, i, err)))
				goto done;
		} else if ((st = mass_props(sc, grp, name, d, err))) {
			goto done;
		}
		if ((st = drive_profile(sc, grp, name, m, i, err)))
			goto done;
	}
	/* every parent chain reaches the hub: a chain longer than nb is a cycle */
	for (size_t i = 0; i < nb; i++) {
		int k = (int)i + 1;
		size_t steps = 0;
		GString *chain = g_string_new(m->names[i]);
		while (k != 0 && steps <= nb) {
			k = m->defs[k - 1].parent;
			if (k)
				g_string_append_printf(chain, " -> %s", m->names[k - 1]);
			steps++;
		}
		if (k != 0) {
			const char *grp = bodies[i];
			st = GERR(UMB_ERR_INVALID, GRP_FMT "parent: the chain %s ... never reaches the hub (a cycle in the "
				  "joint tree)", GRP_ARGS, chain->str);
			g_string_free(chain, TRUE);
			goto done;
		}
		g_string_free(chain, TRUE);
	}
	for (size_t t = 0; t < nt; t++) {
		const char *grp = tanks[t];
		if ((st = tank(sc, grp, name, m, nb, err)))
			goto done;
	}
	for (size_t i = 0; i < m->n; i++)
		for (size_t k = 0; k < i; k++)
			if (!strcmp(m->names[i], m->names[k])) {
				st = umb_err_set(err, UMB_ERR_INVALID, "%s: spacecraft%s%s: two bodies are named '%s' "
						 "(a tank's pendulum gimbal or slide is NAME_gimbal / NAME_slide)",
						 sc->path, *name ? " " : "", name, m->names[i]);
				goto done;
			}
	st = umb_mb_new(hub, m->defs, m->n, mb_out, err);
	if (st)
		umb_err_prefix(err, "%s: [spacecraft%s%s] multi-body system: ", sc->path, *name ? " " : "", name);
done:
	for (size_t i = 0; i < UMB_MB_MAX_BODIES; i++)
		g_free(parents[i]);
	g_strfreev(bodies);
	g_strfreev(tanks);
	if (st) {
		sim_mb_free(m);
		m = NULL;
	}
	*out = m;
	return st;
}

/* ---- surface tables of the bodies ---- */

int sim_mb_body_gives(const struct scenario *sc, const char *name, const char *key)
{
	char **bodies = scenario_mb_groups(sc, "body:", name);
	int given = 0;
	for (size_t i = 0; bodies[i] && !given; i++)
		given = scenario_given(sc, bodies[i], name, key);
	g_strfreev(bodies);
	return given;
}

/* "x,y,z" of a table's provenance entry; 0 if missing or malformed. */
static int prov_vec(const struct umb_table *t, const char *key, double v[3])
{
	const char *p = umb_table_get_prov(t, key);
	char *end;
	if (!p)
		return 0;
	for (int i = 0; i < 3; i++) {
		v[i] = umb_strtod_c(p, &end);
		if (end == p || !isfinite(v[i]) || (i < 2 && *end != ','))
			return 0;
		p = end + (i < 2);
	}
	return *end == 0;
}

/* Open the table of key in group grp (NULL if the key is not given). */
static enum umb_status open_table(const struct scenario *sc, const char *grp, const char *name, const char *key,
				  struct sim_mb *m, struct umb_table **out, struct umb_err *err)
{
	char *path = scenario_path(sc, grp, name, key);
	enum umb_status st;
	*out = NULL;
	if (!path)
		return UMB_OK;
	st = umb_table_open(path, 0, out, err);
	if (st) {
		umb_err_prefix(err, GRP_FMT "%s: ", GRP_ARGS, key);
		g_free(path);
		return st;
	}
	m->tables[m->n_tables++] = *out;
	if ((*out)->part_count != 1)
		st = GERR(UMB_ERR_INVALID, GRP_FMT "%s: %s is a part of a sharded table (merge it first)", GRP_ARGS, key,
			  path);
	g_free(path);
	return st;
}

/* Body k (definition index i) turns about a revolute joint whose parent
 * chain to the hub is welded: the only relative motion of the body and
 * the hub is its joint angle (what a joint table is over). */
static const char *joint_table_misfit(const struct sim_mb *m, size_t i)
{
	if (m->defs[i].type != UMB_MB_REVOLUTE)
		return "is not on a revolute joint";
	for (int p = m->defs[i].parent; p; p = m->defs[p - 1].parent)
		if (m->defs[p - 1].type != UMB_MB_FIXED)
			return "hangs from a moving joint (the parent chain to the hub must be fixed)";
	return NULL;
}

/* A joint-angle table t (extra axis joint_angle) for body i: a revolute
 * joint with its axis and pivot (hub frame at zero pose) those of the
 * table's joint.axis / joint.pivot_m, and its loads (joint.loads) the
 * expected side. */
static enum umb_status check_joint_table(const struct scenario *sc, const char *grp, const char *name,
					 const char *key, const struct sim_mb *m, size_t i, const struct umb_table *t,
					 const char *loads, const double C0[3][3], const double r0[3],
					 struct umb_err *err)
{
	const char *why = joint_table_misfit(m, i), *side = umb_table_get_prov(t, "joint.loads");
	double ax[3], pv[3], a_h[3], d[3], c[3];
	if (why)
		return GERR(UMB_ERR_INVALID, GRP_FMT "%s: a table over joint_angle, but [body:%s] %s", GRP_ARGS, key,
			    m->names[i], why);
	if (!side || strcmp(side, loads) || !prov_vec(t, "joint.axis", ax) || !prov_vec(t, "joint.pivot_m", pv))
		return GERR(UMB_ERR_INVALID, GRP_FMT "%s: not a joint table of %s loads (umbra tables --part NAME "
			    "--joint ... --joint-loads %s: joint.loads %s)", GRP_ARGS, key, loads, loads,
			    side ? side : "missing");
	umb_m3t_mul_v3(a_h, C0, m->defs[i].axis_c);
	umb_v3_normalize(ax, ax);
	umb_v3_sub(d, r0, pv);
	umb_v3_cross(c, d, ax);
	if (!(umb_v3_dot(ax, a_h) > 1 - 1e-9) || !(umb_v3_norm(c) <= 1e-6))
		return GERR(UMB_ERR_INVALID, GRP_FMT "%s: the table's joint (axis %.6g,%.6g,%.6g through %.6g,%.6g,%.6g m) "
			    "is not [body:%s]'s (axis %.6g,%.6g,%.6g through %.6g,%.6g,%.6g m, hub frame at zero angle)",
			    GRP_ARGS, key, ax[0], ax[1], ax[2], pv[0], pv[1], pv[2], m->names[i], a_h[0], a_h[1], a_h[2],
			    r0[0], r0[1], r0[2]);
	return UMB_OK;
}

enum umb_status sim_mb_tables(const struct scenario *sc, const char *scname, struct sim_mb *m,
			      struct umb_sim_sc *cfg, struct umb_err *err)
{
	static const char *const keys[2] = { "srp_table", "drag_table" };
	const char *name = scname;
	enum umb_status st = UMB_OK;
	char grp[256];
	for (size_t i = 0; i < m->nb; i++) {
		struct umb_table *t[2];
		g_snprintf(grp, sizeof grp, "body:%s", m->names[i]);
		if ((st = open_table(sc, grp, name, keys[0], m, &t[0], err)) ||
		    (st = open_table(sc, grp, name, keys[1], m, &t[1], err)))
			return st;
		if (!t[0] && !t[1])
			continue;
		struct umb_sim_body_table *bt = &m->bt[m->n_bt];
		memset(bt, 0, sizeof *bt);
		bt->body = (i + 1);
		bt->srp = t[0];
		bt->drag = t[1];
		if ((st = umb_mb_zero_pose_b(cfg->mb, (i + 1), bt->C0_kb, bt->r0_kb_m)))
			return GERR(st, "out of memory");
		for (int k = 0; k < 2; k++) {
			const char *part;
			if (!t[k])
				continue;
			if (strcmp(t[k]->kind, k ? "drag" : "srp"))
				return GERR(UMB_ERR_INVALID, GRP_FMT "%s: a %s table, not %s", GRP_ARGS, keys[k], t[k]->kind,
					    k ? "drag" : "srp");
			part = umb_table_get_prov(t[k], "joint.part");
			if (!part || strcmp(umb_table_get_prov(t[k], "joint.loads") ?
					    umb_table_get_prov(t[k], "joint.loads") : "", "part"))
				return GERR(UMB_ERR_INVALID, GRP_FMT "%s: not a table of the body's part (make it with "
					    "umbra tables --part NAME [--joint-loads part]; joint.part %s)", GRP_ARGS,
					    keys[k], part ? part : "missing");
			if (t[k]->n_x > 1 || (t[k]->n_x == 1 && strcmp(t[k]->x[0].name, "joint_angle")))
				return GERR(UMB_ERR_INVALID, GRP_FMT "%s: extra axis '%s': a body's table is over directions, "
					    "or over its joint angle (--joint)", GRP_ARGS, keys[k], t[k]->x[0].name);
			if (t[k]->n_x == 1) {
				size_t po, np, ro, nr;
				if ((st = check_joint_table(sc, grp, name, keys[k], m, i, t[k], "part",
							    (const double(*)[3])bt->C0_kb, bt->r0_kb_m, err)))
					return st;
				umb_mb_coord(cfg->mb, (i + 1), &po, &np, &ro, &nr);
				bt->joint_pos_off = po;
			}
		}
		m->n_bt++;
	}
	cfg->body_tables = m->n_bt ? m->bt : NULL;
	cfg->n_body_tables = m->n_bt;

	/* the hub's tables over one body's joint angle */
	char *jb = scenario_string(sc, "multibody", name, "joint_table_body");
	int hub_joint = (cfg->srp && cfg->srp->n_x == 1 && !strcmp(cfg->srp->x[0].name, "joint_angle")) ||
			(cfg->drag && cfg->drag->n_x >= 1 && !strcmp(cfg->drag->x[0].name, "joint_angle"));
	if (!jb || !*jb) {
		g_free(jb);
		if (hub_joint)
			return umb_err_set(err, UMB_ERR_INVALID, "%s: [spacecraft%s%s] srp_table/drag_table: a table over "
					   "joint_angle: name its body in [multibody] joint_table_body", sc->path,
					   *name ? " " : "", name);
		return UMB_OK;
	}
	const char *g0 = "multibody";
#undef GRP_ARGS
#define GRP_ARGS sc->path, g0, *name ? " " : "", name
	int k = parent_index(m, m->nb, jb);
	if (k <= 0) {
		st = GERR(UMB_ERR_INVALID, GRP_FMT "joint_table_body: no [body:%s]", GRP_ARGS, jb);
		g_free(jb);
		return st;
	}
	g_free(jb);
	if (!hub_joint)
		return GERR(UMB_ERR_INVALID, GRP_FMT "joint_table_body: [spacecraft] srp_table / drag_table have no "
			    "joint_angle axis (umbra tables --part NAME --joint ... --joint-loads rest)", GRP_ARGS);
	{
		double C0[3][3], r0[3];
		size_t po, np, ro, nr;
		const struct umb_table *ht[2] = { cfg->srp, cfg->drag };
		if ((st = umb_mb_zero_pose_b(cfg->mb, (size_t)k, C0, r0)))
			return GERR(st, "out of memory");
		for (int s = 0; s < 2; s++)
			if (ht[s] && ht[s]->n_x && !strcmp(ht[s]->x[0].name, "joint_angle") &&
			    (st = check_joint_table(sc, g0, name, "joint_table_body", m, (size_t)k - 1, ht[s], "rest",
						    (const double(*)[3])C0, r0, err)))
				return st;
		umb_mb_coord(cfg->mb, (size_t)k, &po, &np, &ro, &nr);
		cfg->joint_table_pos_off = po;
	}
	return UMB_OK;
}
#undef GRP_ARGS
#define GRP_ARGS sc->path, grp, *name ? " " : "", name

enum umb_status sim_mb_propellant(const struct scenario *sc, const char *name, const struct sim_mb *m,
				  struct umb_mb *mb, const struct umb_rb_body *hub, struct umb_thr *t,
				  struct umb_err *err)
{
	const char *grp = "multibody";
	char *pb = scenario_string(sc, "multibody", name, "propellant_body"), who[160];
	double prop = t ? t->cfg.propellant_kg : 0, mass;
	const double *com, (*inertia)[3];
	enum umb_status st;
	int k;
	k = parent_index(m, m->nb, pb && *pb ? pb : "hub");
	if (k < 0) {
		int tank = 0;
		for (size_t i = m->nb; i < m->n; i++)
			tank |= !strcmp(m->names[i], pb);
		st = GERR(UMB_ERR_INVALID, GRP_FMT "propellant_body: '%s' is %s (hub or a [body:NAME] of this spacecraft)",
			  GRP_ARGS, pb, tank ? "a tank's slosh body: the tank's liquid is not drained (its slosh mass "
			  "stays; docs/physics.md), name the body the tank is on" : "no [body:NAME]");
		g_free(pb);
		return st;
	}
	if (!t) {
		st = scenario_given(sc, "multibody", name, "propellant_body") ?
			     GERR(UMB_ERR_INVALID, GRP_FMT "propellant_body: no [thrusters] to burn it", GRP_ARGS) : UMB_OK;
		g_free(pb);
		return st;
	}
	g_free(pb);
	if (k == 0)
		g_snprintf(who, sizeof who, "the hub, [spacecraft] mass_kg");
	else
		g_snprintf(who, sizeof who, "[body:%s]", m->names[k - 1]);
	if (k == 0) {
		mass = hub->mass_kg;
		com = hub->com_b;
		inertia = (const double(*)[3])hub->inertia_total_b;
	} else {
		const struct umb_mb_body_def *d = &m->defs[k - 1];
		if (prop > 0 && d->type == UMB_MB_MODAL)
			return GERR(UMB_ERR_INVALID, GRP_FMT "propellant_body: [body:%s] is flexible (its modes are for "
				    "one mass): carry the propellant in a rigid body", GRP_ARGS, m->names[k - 1]);
		mass = d->mass_kg;
		com = d->com_c;
		inertia = (const double(*)[3])d->inertia_c;
	}
	grp = "thrusters";
	if (prop > 0 && !(prop < mass))
		return GERR(UMB_ERR_INVALID, GRP_FMT "propellant_kg = %g: must be less than the mass %g kg of the body "
			    "carrying it (%s; [multibody] propellant_body)", GRP_ARGS, prop, mass, who);
	st = umb_thr_set_carrier(t, (size_t)k, mass, inertia, com, umb_mb_mass(mb) - mass, err);
	if (st)
		umb_err_prefix(err, GRP_FMT "(carried by %s) ", GRP_ARGS, who);
	return st;
}

/* Profile value and slope at t (held after the last node). */
static void profile_at(const struct sim_mb *m, size_t i, double t, double *x, double *xd)
{
	const double *pt = m->pt[i], *pv = m->pv[i];
	size_t n = m->np[i], k = 0;
	while (k < n && pt[k] <= t)
		k++;
	if (m->drive[i] == 1) { /* angle */
		if (k == 0) {
			*x = pv[0], *xd = 0;
		} else if (k == n) {
			*x = pv[n - 1], *xd = 0;
		} else {
			double s = (pv[k] - pv[k - 1]) / (pt[k] - pt[k - 1]);
			*x = pv[k - 1] + s * (t - pt[k - 1]);
			*xd = s;
		}
	} else { /* rate: coordinate is its integral */
		if (k == 0) {
			*xd = pv[0];
			*x = pv[0] * t;
		} else if (k == n) {
			*xd = pv[n - 1];
			*x = m->pint[i][n - 1] + pv[n - 1] * (t - pt[n - 1]);
		} else {
			double s = (pv[k] - pv[k - 1]) / (pt[k] - pt[k - 1]), dt = t - pt[k - 1];
			*xd = pv[k - 1] + s * dt;
			*x = m->pint[i][k - 1] + pv[k - 1] * dt + 0.5 * s * dt * dt;
		}
	}
}

void sim_mb_command(void *ctx, double t_s, struct umb_mb_loads *l)
{
	const struct sim_mb *m = ctx;
	l->joint_cmd_ramp = 1;
	l->joint_cmd_t0_s = t_s;
	for (size_t i = 0; i < m->n; i++)
		if (m->drive[i])
			profile_at(m, i, t_s, &l->joint_cmd[i], &l->joint_cmd_rate[i]);
}

/* ---- output channels ---- */

static const struct sim_mb_channel mb_channels[] = {
	{ "body_q", "", "attitude of each body (body from GCRF, w x y z): body_q_NAME_w .." },
	{ "body_rate", "rad_s", "rate of each body relative to inertial, its own axes: body_rate_NAME_x_rad_s .." },
	{ "joint_pos", "", "joint coordinates of each revolute (rad), prismatic (m) and spherical (q w x y z) joint: joint_pos_NAME_rad .." },
	{ "joint_rate", "", "joint rates (rad/s, m/s; spherical: relative rate in the body's axes)" },
	{ "joint_load", "", "load on each revolute/prismatic joint: passive + motor (N m or N), then the motor's share" },
	{ "modal", "", "modal coordinates eta of each flexible body (kg^0.5 m): modal_NAME_1 .." },
	{ "modal_rate", "", "modal rates eta' (kg^0.5 m/s)" },
	{ "tip", "", "beam-generator bodies: tip rotation (rad) and deflection (m), body axes: tip_NAME_rx_rad .. tip_NAME_dz_m" },
	{ "point", "", "named points of modal-file bodies (docs/modal-data.md): rotation (rad) and deflection (m), body axes: point_NAME_POINT_rx_rad .. point_NAME_POINT_dz_m" },
	{ "joint_force", "", "interface load of the parent on each body through its joint at the last integrator stage: torque about the joint point (N m), force (N), body axes" },
	{ "h_total_i", "Nms", "total angular momentum about the centre of mass, GCRF (bodies, wheels, modes)" },
	{ "energy", "J", "total energy in the centre-of-mass frame (kinetic, springs, modal strain)" },
	{ "p_total_i", "kg_m_s", "total linear momentum, GCRF (all bodies: the mass times the centre of mass's velocity)" },
	{ "mass_sys", "kg", "mass of the whole spacecraft as the dynamics fly it (all bodies; falls with burnt propellant)" },
	{ "com_sys_b", "m", "centre of mass of the whole spacecraft, hub frame (multi-body; rigid: [spacecraft] com_m)" },
	{ "los_i", "", "telescope line of sight ([multibody] los_b on the hub), unit vector, GCRF" },
};

const struct sim_mb_channel *sim_mb_channels(size_t *n)
{
	*n = G_N_ELEMENTS(mb_channels);
	return mb_channels;
}

const struct sim_mb_channel *sim_mb_channel_find(const char *name)
{
	for (size_t i = 0; i < G_N_ELEMENTS(mb_channels); i++)
		if (!strcmp(mb_channels[i].name, name))
			return &mb_channels[i];
	return NULL;
}

static void add_col(GPtrArray *cols, const char *fmt, ...) G_GNUC_PRINTF(2, 3);
static void add_col(GPtrArray *cols, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	g_ptr_array_add(cols, g_strdup_vprintf(fmt, ap));
	va_end(ap);
}

/* Body number (1..n) per definition index i. */
#define K(i) ((i) + 1)

void sim_mb_columns(const struct sim_mb *m, const char *ch, GPtrArray *cols)
{
	static const char *const xyz[3] = { "x", "y", "z" }, *const wxyz[4] = { "w", "x", "y", "z" };
	static const char *const tipn[6] = { "rx_rad", "ry_rad", "rz_rad", "dx_m", "dy_m", "dz_m" };
	static const char *const ifn[6] = { "tx_Nm", "ty_Nm", "tz_Nm", "fx_N", "fy_N", "fz_N" };
	if (!strcmp(ch, "h_total_i")) {
		for (int k = 0; k < 3; k++)
			add_col(cols, "h_total_i_%s_Nms", xyz[k]);
		return;
	}
	if (!strcmp(ch, "energy")) {
		add_col(cols, "energy_J");
		return;
	}
	if (!strcmp(ch, "mass_sys")) {
		add_col(cols, "mass_sys_kg");
		return;
	}
	if (!strcmp(ch, "p_total_i") || !strcmp(ch, "com_sys_b")) {
		for (int k = 0; k < 3; k++)
			add_col(cols, "%s_%s_%s", ch, xyz[k], ch[0] == 'p' ? "kg_m_s" : "m");
		return;
	}
	if (!strcmp(ch, "los_i")) {
		for (int k = 0; k < 3; k++)
			add_col(cols, "los_i_%s", xyz[k]);
		return;
	}
	for (size_t i = 0; m && i < m->n; i++) {
		const struct umb_mb_body_def *d = &m->defs[i];
		const char *nm = m->names[i];
		int lin = d->type == UMB_MB_PRISMATIC;
		if (!strcmp(ch, "body_q"))
			for (int k = 0; k < 4; k++)
				add_col(cols, "body_q_%s_%s", nm, wxyz[k]);
		else if (!strcmp(ch, "body_rate"))
			for (int k = 0; k < 3; k++)
				add_col(cols, "body_rate_%s_%s_rad_s", nm, xyz[k]);
		else if (!strcmp(ch, "joint_pos") && (d->type == UMB_MB_REVOLUTE || lin))
			add_col(cols, "joint_pos_%s_%s", nm, lin ? "m" : "rad");
		else if (!strcmp(ch, "joint_pos") && d->type == UMB_MB_SPHERICAL)
			for (int k = 0; k < 4; k++)
				add_col(cols, "joint_pos_%s_%s", nm, wxyz[k]);
		else if (!strcmp(ch, "joint_rate") && (d->type == UMB_MB_REVOLUTE || lin))
			add_col(cols, "joint_rate_%s_%s", nm, lin ? "m_s" : "rad_s");
		else if (!strcmp(ch, "joint_rate") && d->type == UMB_MB_SPHERICAL)
			for (int k = 0; k < 3; k++)
				add_col(cols, "joint_rate_%s_%s_rad_s", nm, xyz[k]);
		else if (!strcmp(ch, "joint_load") && (d->type == UMB_MB_REVOLUTE || lin)) {
			add_col(cols, "joint_load_%s_%s", nm, lin ? "N" : "Nm");
			add_col(cols, "joint_load_%s_motor_%s", nm, lin ? "N" : "Nm");
		} else if (!strcmp(ch, "modal") && d->type == UMB_MB_MODAL)
			for (size_t k = 0; k < d->n_modes; k++)
				add_col(cols, "modal_%s_%zu", nm, k + 1);
		else if (!strcmp(ch, "modal_rate") && d->type == UMB_MB_MODAL)
			for (size_t k = 0; k < d->n_modes; k++)
				add_col(cols, "modal_rate_%s_%zu", nm, k + 1);
		else if (!strcmp(ch, "tip") && m->has_tip[i])
			for (int k = 0; k < 6; k++)
				add_col(cols, "tip_%s_%s", nm, tipn[k]);
		else if (!strcmp(ch, "point") && m->points[i])
			for (size_t p = 0; p < m->points[i]->n; p++)
				for (int k = 0; k < 6; k++)
					add_col(cols, "point_%s_%s_%s", nm, m->points[i]->name[p], tipn[k]);
		else if (!strcmp(ch, "joint_force"))
			for (int k = 0; k < 6; k++)
				add_col(cols, "joint_force_%s_%s", nm, ifn[k]);
	}
}

size_t sim_mb_values(const struct sim_mb *m, struct umb_sim_sc *s, const char *ch, double *v, size_t max)
{
	struct umb_mb *mb = s->mb;
	const double *y = s->y;
	size_t n = 0;
	double f[UMB_MB_MAX_BODIES][6];
	if (!strcmp(ch, "mass_sys")) {
		v[0] = mb ? umb_mb_mass(mb) : s->body.mass_kg;
		return 1;
	}
	if (!strcmp(ch, "p_total_i")) {
		if (mb)
			umb_mb_momentum(mb, y, NULL, v);
		else
			umb_v3_scale(v, y + UMB_RB_V, s->body.mass_kg);
		return 3;
	}
	if (!strcmp(ch, "com_sys_b")) {
		double J[3][3];
		if (mb)
			umb_mb_inertia_b(mb, y, J, v);
		else
			umb_v3_copy(v, s->body.com_b);
		return 3;
	}
	if (!strcmp(ch, "h_total_i") || !strcmp(ch, "energy") || !strcmp(ch, "los_i")) {
		double C[3][3], h_b[3], l_b[3] = { 0, 0, 1 };
		umb_q_to_dcm(C, y + UMB_RB_Q);
		if (!strcmp(ch, "los_i")) {
			if (m)
				umb_v3_copy(l_b, m->los_b);
			umb_m3t_mul_v3(v, C, l_b);
		} else if (!strcmp(ch, "energy")) {
			v[0] = mb ? umb_mb_energy(mb, y) : umb_rb_energy(&s->body, y);
			return 1;
		} else if (mb) {
			umb_mb_momentum(mb, y, v, NULL);
		} else {
			umb_rb_momentum_b(&s->body, y, h_b);
			umb_m3t_mul_v3(v, C, h_b);
		}
		return 3;
	}
	if (!m || !mb)
		return 0;
	if (!strcmp(ch, "joint_force"))
		umb_mb_interface_forces(mb, f);
	for (size_t i = 0; i < m->n && n + UMB_MB_MAX_MODES <= max; i++) {
		const struct umb_mb_body_def *d = &m->defs[i];
		size_t po, npos, ro, nr;
		int one = d->type == UMB_MB_REVOLUTE || d->type == UMB_MB_PRISMATIC;
		umb_mb_coord(mb, K(i), &po, &npos, &ro, &nr);
		if (!strcmp(ch, "body_q")) {
			double w[3];
			umb_mb_body_attitude(mb, y, K(i), v + n, w);
			n += 4;
		} else if (!strcmp(ch, "body_rate")) {
			double q[4];
			umb_mb_body_attitude(mb, y, K(i), q, v + n);
			n += 3;
		} else if (!strcmp(ch, "joint_pos") && (one || d->type == UMB_MB_SPHERICAL)) {
			memcpy(v + n, y + po, npos * sizeof *v);
			n += npos;
		} else if (!strcmp(ch, "joint_rate") && (one || d->type == UMB_MB_SPHERICAL)) {
			memcpy(v + n, y + ro, nr * sizeof *v);
			n += nr;
		} else if (!strcmp(ch, "joint_load") && one) {
			umb_mb_joint_load(mb, K(i), v + n, v + n + 1);
			n += 2;
		} else if (!strcmp(ch, "modal") && d->type == UMB_MB_MODAL) {
			memcpy(v + n, y + po, npos * sizeof *v);
			n += npos;
		} else if (!strcmp(ch, "modal_rate") && d->type == UMB_MB_MODAL) {
			memcpy(v + n, y + ro, nr * sizeof *v);
			n += nr;
		} else if (!strcmp(ch, "tip") && m->has_tip[i]) {
			for (int r = 0; r < 6; r++) {
				double t = 0;
				for (size_t k = 0; k < npos; k++)
					t += m->tip[i][k][r] * y[po + k];
				v[n + r] = t;
			}
			n += 6;
		} else if (!strcmp(ch, "point") && m->points[i]) {
			const struct umb_mb_points *pt = m->points[i];
			for (size_t p = 0; p < pt->n && n + 6 <= max; p++) {
				for (int r = 0; r < 6; r++) {
					double t = 0;
					for (size_t k = 0; k < npos; k++)
						t += pt->shape[p][k][r] * y[po + k];
					v[n + r] = t;
				}
				n += 6;
			}
		} else if (!strcmp(ch, "joint_force")) {
			memcpy(v + n, f[i], 6 * sizeof *v);
			n += 6;
		}
	}
	return n;
}
