/* Thrusters: NNLS selection of the thrust levels for a commanded torque
 * (and force), PWM on-times with the minimum impulse bit, thrust noise and
 * mass flow (umbra/thrusters.h). */
#include "umbra/thrusters.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "umbra/vecmath.h"

#define ROWS 6 /* torque (3) and force (3) */

#define OFF(f) offsetof(struct umb_thr_config, f)
static const struct umb_param params[] = {
	{ "count", UMB_PARAM_INT, 0, 1, UMB_THR_MAX, "1", "", "number of thrusters", OFF(count), NULL },
	{ "positions_m", UMB_PARAM_LIST, 3 * UMB_THR_MAX, -100, 100, "0,0,0", "m", "thruster positions, 3 numbers per thruster, body", OFF(positions_m), NULL },
	{ "directions", UMB_PARAM_LIST, 3 * UMB_THR_MAX, -1, 1, "1,0,0", "", "directions of the force on the body (opposite the exhaust), 3 per thruster", OFF(directions), NULL },
	{ "thrust_N", UMB_PARAM_NUM, 0, 1e-9, 1e6, "1", "N", "thrust of a thruster when on", OFF(thrust_N), NULL },
	{ "thrust_noise", UMB_PARAM_NUM, 0, 0, 0.5, "0", "", "relative thrust noise per firing (1 sigma)", OFF(thrust_noise), NULL },
	{ "min_impulse_bit_Ns", UMB_PARAM_NUM, 0, 0, 1e6, "0", "N s", "minimum impulse bit: a shorter firing is not made", OFF(min_impulse_bit_Ns), NULL },
	{ "pwm_quantum_s", UMB_PARAM_NUM, 0, 0, 1e3, "0", "s", "on-time resolution of the valves (0: continuous)", OFF(pwm_quantum_s), NULL },
	{ "isp_s", UMB_PARAM_NUM, 0, 1, 1e5, "220", "s", "specific impulse (mass flow F / (isp g0))", OFF(isp_s), NULL },
	{ "control_force", UMB_PARAM_BOOL, 0, 0, 1, "false", "", "also meet force_cmd_b_N (else the force is what the torque selection gives)", OFF(control_force), NULL },
	{ "force_cmd_b_N", UMB_PARAM_VEC, 3, -1e6, 1e6, "0,0,0", "N", "commanded force, body (with control_force)", OFF(force_cmd_b_N), NULL },
	{ "propellant_kg", UMB_PARAM_NUM, 0, 0, 1e6, "0", "kg", "propellant in the tank at the start, part of [spacecraft] mass_kg and inertia (multi-body: of the [multibody] propellant_body's) (0: mass properties fixed)", OFF(propellant_kg), NULL },
	{ "tank_position_m", UMB_PARAM_VEC, 3, -100, 100, "0,0,0", "m", "centre of the propellant (a point mass), body (multi-body: the frame of the [multibody] propellant_body)", OFF(tank_position_m), NULL },
};
#undef OFF

#define OUT(f) offsetof(struct umb_thr, f)
static const struct umb_comp_channel channels[] = {
	{ "thr_on_time", UMB_THR_MAX, "s", "thrusters: on-time of each in the last step", OUT(on_time_s), 1 },
	{ "thr_force_b", 3, "N", "thrusters: mean force of the step, body", OUT(force_b) },
	{ "thr_torque_b", 3, "Nm", "thrusters: mean torque of the step about the centre of mass, body", OUT(torque_b) },
	{ "thr_residual_b", 3, "Nm", "thrusters: commanded minus selected torque (after the thrust limit), body", OUT(residual_b) },
	{ "thr_impulse", 1, "Ns", "thrusters: total impulse of the firings integrated up to the row's time", OUT(impulse_row_Ns) },
	{ "thr_propellant", 1, "kg", "thrusters: propellant used up to the row's time", OUT(propellant_row_kg) },
	{ "thr_mass", 1, "kg", "thrusters: spacecraft mass at the row's time (propellant_kg > 0; else the fixed mass)", OUT(mass_row_kg) },
};
#undef OUT

/* The columns of A: torque per newton about com_b (rows 0-2), direction (rows 3-5). */
static void columns(const struct umb_thr *t, const double com_b[3], double a[ROWS][UMB_THR_MAX])
{
	for (int k = 0; k < t->n; k++) {
		double r[3], c[3];
		umb_v3_sub(r, t->r_b[k], com_b);
		umb_v3_cross(c, r, t->d_b[k]);
		for (int i = 0; i < 3; i++) {
			a[i][k] = c[i];
			a[3 + i][k] = t->d_b[k][i];
		}
	}
}

/* Least squares on the passive columns P: z_P = (A_P^T A_P)^-1 A_P^T b by
 * Gaussian elimination with partial pivoting; 0, or -1 when singular. */
static int passive_ls(const double a[ROWS][UMB_THR_MAX], int m, int n, const int *pas, const double *b, double *z)
{
	double g[UMB_THR_MAX][UMB_THR_MAX + 1], big = 0;
	int idx[UMB_THR_MAX], k = 0;
	for (int j = 0; j < n; j++) {
		z[j] = 0;
		if (pas[j])
			idx[k++] = j;
	}
	for (int r = 0; r < k; r++) {
		for (int c = 0; c < k; c++) {
			double s = 0;
			for (int i = 0; i < m; i++)
				s += a[i][idx[r]] * a[i][idx[c]];
			g[r][c] = s;
		}
		double s = 0;
		for (int i = 0; i < m; i++)
			s += a[i][idx[r]] * b[i];
		g[r][k] = s;
		big = fmax(big, g[r][r]);
	}
	for (int c = 0; c < k; c++) {
		int p = c;
		for (int r = c + 1; r < k; r++)
			if (fabs(g[r][c]) > fabs(g[p][c]))
				p = r;
		if (!(fabs(g[p][c]) > 1e-12 * big))
			return -1;
		for (int j = 0; j <= k; j++) {
			double tmp = g[c][j];
			g[c][j] = g[p][j];
			g[p][j] = tmp;
		}
		for (int r = c + 1; r < k; r++) {
			double f = g[r][c] / g[c][c];
			for (int j = c; j <= k; j++)
				g[r][j] -= f * g[c][j];
		}
	}
	for (int r = k - 1; r >= 0; r--) {
		double s = g[r][k];
		for (int j = r + 1; j < k; j++)
			s -= g[r][j] * z[idx[j]];
		z[idx[r]] = s / g[r][r];
	}
	return 0;
}

/* Non-negative least squares, Lawson & Hanson (1974) Alg. 23.10: x >= 0
 * minimising |A x - b|; returns the residual norm. */
static double nnls(const double a[ROWS][UMB_THR_MAX], int m, int n, const double *b, double *x)
{
	int pas[UMB_THR_MAX] = { 0 }, banned[UMB_THR_MAX] = { 0 };
	double z[UMB_THR_MAX], r[ROWS], bn = 0, an = 0;
	for (int i = 0; i < m; i++)
		bn += b[i] * b[i];
	for (int i = 0; i < m; i++)
		for (int j = 0; j < n; j++)
			an = fmax(an, fabs(a[i][j]));
	double tol = 1e-13 * sqrt(bn) * an + 1e-300;
	for (int j = 0; j < n; j++)
		x[j] = 0;
	for (int outer = 0; outer < 4 * n + 8; outer++) {
		int jmax = -1;
		double wmax = tol;
		for (int i = 0; i < m; i++) {
			r[i] = b[i];
			for (int j = 0; j < n; j++)
				r[i] -= a[i][j] * x[j];
		}
		for (int j = 0; j < n; j++) {
			double w = 0;
			if (pas[j] || banned[j])
				continue;
			for (int i = 0; i < m; i++)
				w += a[i][j] * r[i];
			if (w > wmax) {
				wmax = w;
				jmax = j;
			}
		}
		if (jmax < 0)
			break;
		pas[jmax] = 1;
		for (int inner = 0; inner < 4 * n + 8; inner++) {
			if (passive_ls(a, m, n, pas, b, z)) {
				/* the new column is dependent on the passive ones */
				pas[jmax] = 0;
				banned[jmax] = 1;
				break;
			}
			int feasible = 1;
			for (int j = 0; j < n; j++)
				if (pas[j] && z[j] <= 0)
					feasible = 0;
			if (feasible) {
				memcpy(x, z, (size_t)n * sizeof *x);
				memset(banned, 0, sizeof banned);
				break;
			}
			double alpha = 1;
			for (int j = 0; j < n; j++)
				if (pas[j] && z[j] <= 0)
					alpha = fmin(alpha, x[j] / (x[j] - z[j]));
			for (int j = 0; j < n; j++)
				if (pas[j]) {
					x[j] += alpha * (z[j] - x[j]);
					if (x[j] <= 0) {
						x[j] = 0;
						pas[j] = 0;
					}
				}
		}
	}
	double res = 0;
	for (int i = 0; i < m; i++) {
		double e = b[i];
		for (int j = 0; j < n; j++)
			e -= a[i][j] * x[j];
		res += e * e;
	}
	return sqrt(res);
}

double umb_thr_select(const struct umb_thr *t, const double tau_b[3], const double f_b[3], const double com_b[3],
		      double *u_N)
{
	double a[ROWS][UMB_THR_MAX], b[ROWS];
	columns(t, com_b, a);
	for (int i = 0; i < 3; i++) {
		b[i] = tau_b[i];
		b[3 + i] = f_b ? f_b[i] : 0;
	}
	return nnls(a, f_b ? 6 : 3, t->n, b, u_N);
}

double umb_thr_limit(const struct umb_thr *t, double *u_N)
{
	double big = 0, f;
	for (int k = 0; k < t->n; k++)
		if (isfinite(u_N[k]))
			big = fmax(big, u_N[k]);
	if (!(big > t->cfg.thrust_N))
		return 1;
	f = t->cfg.thrust_N / big;
	for (int k = 0; k < t->n; k++)
		u_N[k] *= f;
	return f;
}

static const char *const axis_name[6] = { "+x", "-x", "+y", "-y", "+z", "-z" };

enum umb_status umb_thr_init(struct umb_thr *t, const struct umb_thr_config *cfg, const double com_b[3],
			     struct umb_err *err)
{
	int n = cfg->count, given_r = 0, given_d = 0;
	if (n < 1 || n > UMB_THR_MAX)
		return umb_err_set(err, UMB_ERR_INVALID, "count = %d: must be in [1, %d]", n, UMB_THR_MAX);
	while (given_r < 3 * UMB_THR_MAX && isfinite(cfg->positions_m[given_r]))
		given_r++;
	while (given_d < 3 * UMB_THR_MAX && isfinite(cfg->directions[given_d]))
		given_d++;
	if (given_r != 3 * n)
		return umb_err_set(err, UMB_ERR_INVALID, "positions_m: %d numbers for %d thrusters (3 per thruster)", given_r, n);
	if (given_d != 3 * n)
		return umb_err_set(err, UMB_ERR_INVALID, "directions: %d numbers for %d thrusters (3 per thruster)", given_d, n);
	if (!(cfg->thrust_N > 0) || !(cfg->isp_s > 0))
		return umb_err_set(err, UMB_ERR_INVALID, "thrust_N and isp_s must be positive");
	if (!(cfg->thrust_noise >= 0) || !(cfg->min_impulse_bit_Ns >= 0) || !(cfg->pwm_quantum_s >= 0))
		return umb_err_set(err, UMB_ERR_INVALID, "thrust_noise, min_impulse_bit_Ns and pwm_quantum_s must not be negative");
	if (!(cfg->propellant_kg >= 0) || !isfinite(cfg->propellant_kg))
		return umb_err_set(err, UMB_ERR_INVALID, "propellant_kg = %g: must not be negative", cfg->propellant_kg);
	memset(t, 0, sizeof *t);
	t->cfg = *cfg;
	t->n = n;
	for (int k = 0; k < n; k++) {
		memcpy(t->r_b[k], cfg->positions_m + 3 * k, sizeof t->r_b[k]);
		if (umb_v3_normalize(t->d_b[k], cfg->directions + 3 * k) == 0)
			return umb_err_set(err, UMB_ERR_INVALID, "directions: thruster %d has a zero direction", k + 1);
	}
	/* controllability: a unit torque (and force) along every axis, both signs */
	for (int kind = 0; kind < (cfg->control_force ? 2 : 1); kind++)
		for (int ax = 0; ax < 6; ax++) {
			double want[6] = { 0 }, u[UMB_THR_MAX], a[ROWS][UMB_THR_MAX];
			want[3 * kind + ax / 2] = ax % 2 ? -1 : 1;
			columns(t, com_b, a);
			if (nnls(a, cfg->control_force ? 6 : 3, n, want, u) > 1e-9)
				return umb_err_set(err, UMB_ERR_INVALID, "positions_m, directions: the %d thrusters cannot produce "
						   "a %s along %s (body)%s, about the centre of mass at (%g, %g, %g) m",
						   n, kind ? "pure force" : "torque", axis_name[ax],
						   cfg->control_force && !kind ? " without a net force" : "",
						   com_b[0], com_b[1], com_b[2]);
		}
	return UMB_OK;
}

/* I -= m (|d|^2 E - d d^T): the inertia of a point mass m at offset d taken out */
static void sub_point(double I[3][3], double m, const double d[3])
{
	double dd = umb_v3_dot(d, d);
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			I[i][j] -= m * ((i == j ? dd : 0) - d[i] * d[j]);
}

void umb_thr_mass_properties(const struct umb_thr *t, double used_kg, double *mass_kg, double inertia_b[3][3],
			     double com_b[3])
{
	double m = t->mass0_kg - used_kg, d[3], e[3], I[3][3];
	umb_v3_sub(d, t->cfg.tank_position_m, t->com0_b);
	/* c = (m0 c0 - m_u r_t) / m = c0 - m_u d / m */
	umb_v3_scale(e, d, -used_kg / m);
	memcpy(I, t->inertia0_b, sizeof I);
	sub_point(I, used_kg, d);   /* the remainder about c0 */
	sub_point(I, m, e);         /* Steiner: about c, e = c - c0 */
	/* symmetric by construction; keep it exactly so */
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < i; j++)
			I[j][i] = I[i][j];
	*mass_kg = m;
	memcpy(inertia_b, I, sizeof I);
	umb_v3_add(com_b, t->com0_b, e);
}

enum umb_status umb_thr_set_wet(struct umb_thr *t, double mass_kg, const double inertia_b[3][3],
				const double com_b[3], struct umb_err *err)
{
	double m, I[3][3], c[3], det;
	t->mass0_kg = mass_kg;
	memcpy(t->inertia0_b, inertia_b, sizeof t->inertia0_b);
	memcpy(t->com0_b, com_b, sizeof t->com0_b);
	t->mass_kg = mass_kg;
	if (!(t->cfg.propellant_kg > 0))
		return UMB_OK;
	if (!(t->cfg.propellant_kg < mass_kg))
		return umb_err_set(err, UMB_ERR_INVALID, "propellant_kg = %g: must be less than the spacecraft mass "
				   "%g kg (the wet mass, [spacecraft] mass_kg)", t->cfg.propellant_kg, mass_kg);
	/* the dry spacecraft (all burnt) must still be a rigid body: Sylvester */
	umb_thr_mass_properties(t, t->cfg.propellant_kg, &m, I, c);
	det = I[0][0] * (I[1][1] * I[2][2] - I[1][2] * I[2][1]) - I[0][1] * (I[1][0] * I[2][2] - I[1][2] * I[2][0]) +
	      I[0][2] * (I[1][0] * I[2][1] - I[1][1] * I[2][0]);
	if (!(I[0][0] > 0 && I[0][0] * I[1][1] - I[0][1] * I[1][0] > 0 && det > 0))
		return umb_err_set(err, UMB_ERR_INVALID, "propellant_kg, tank_position_m: %g kg at (%g, %g, %g) m "
				   "leave a dry inertia that is not positive definite (diagonal %g, %g, %g kg m^2): "
				   "the wet inertia ([spacecraft] inertia_kgm2, or the carrying body's) must hold the propellant's share",
				   t->cfg.propellant_kg, t->cfg.tank_position_m[0], t->cfg.tank_position_m[1],
				   t->cfg.tank_position_m[2], I[0][0], I[1][1], I[2][2]);
	return UMB_OK;
}

void umb_thr_fire(struct umb_thr *t, struct umb_rng *rng, const double *u_N, double dt_s, const double com_b[3])
{
	const struct umb_thr_config *c = &t->cfg;
	umb_v3_set(t->force_b, 0, 0, 0);
	umb_v3_set(t->torque_b, 0, 0, 0);
	for (int k = 0; k < t->n; k++) {
		double on = isfinite(u_N[k]) && u_N[k] > 0 ? fmin(u_N[k] / c->thrust_N, 1.0) * dt_s : 0, imp, r[3], m[3];
		if (c->pwm_quantum_s > 0)
			on = c->pwm_quantum_s * floor(on / c->pwm_quantum_s + 1e-9);
		if (c->thrust_N * on < c->min_impulse_bit_Ns * (1 - 1e-12))
			on = 0;
		t->on_time_s[k] = on;
		if (!(on > 0))
			continue;
		imp = c->thrust_N * on;
		if (c->thrust_noise > 0)
			imp *= 1 + c->thrust_noise * umb_rng_normal(rng);
		if (c->propellant_kg > 0) {
			/* the tank empties: what is left, then nothing */
			double left_Ns = (c->propellant_kg - t->propellant_kg) * c->isp_s * UMB_G0_M_S2;
			if (imp > left_Ns) {
				t->on_time_s[k] = left_Ns > 0 ? on * left_Ns / imp : 0;
				imp = fmax(left_Ns, 0);
			}
			if (!(imp > 0))
				continue;
		}
		t->impulse_Ns += imp;
		t->propellant_kg += imp / (c->isp_s * UMB_G0_M_S2);
		umb_v3_axpy(t->force_b, t->force_b, imp / dt_s, t->d_b[k]);
		umb_v3_sub(r, t->r_b[k], com_b);
		umb_v3_cross(m, r, t->d_b[k]);
		umb_v3_axpy(t->torque_b, t->torque_b, imp / dt_s, m);
	}
}

/* ---- the component -------------------------------------------------------- */

static enum umb_status comp_init(void *state, const void *config, const struct umb_comp_setup *setup,
				 struct umb_err *err)
{
	struct umb_thr *t = state;
	const struct umb_rb_body *b = setup->body;
	/* the set-up check about the point the forces act through: the whole
	 * spacecraft's centre of mass (multi-body: the system's at t0) */
	enum umb_status st = umb_thr_init(t, config, setup->com_sys_b, err);
	/* multi-body: the builder names the carrying body (umb_thr_set_carrier) */
	if (st || setup->multibody)
		return st;
	return umb_thr_set_wet(t, b->mass_kg, b->inertia_total_b, b->com_b, err);
}

enum umb_status umb_thr_set_carrier(struct umb_thr *t, size_t body, double mass_kg, const double inertia_b[3][3],
				    const double com_b[3], double rest_kg, struct umb_err *err)
{
	enum umb_status st = umb_thr_set_wet(t, mass_kg, inertia_b, com_b, err);
	t->carrier = body;
	t->multibody = 1;
	t->mass_rest_kg = rest_kg;
	t->mass_kg = rest_kg + mass_kg;
	return st;
}

static void comp_finish(void *state)
{
	(void)state;
}

static void comp_step(void *state, struct umb_comp_io *io, struct umb_rng *rng)
{
	struct umb_thr *t = state;
	double tau[3], u[UMB_THR_MAX], a[ROWS][UMB_THR_MAX], arm[3], shift[3];
	const double *com = io->com_sys_b ? io->com_sys_b : io->body->com_b;
	int carried = t->cfg.propellant_kg > 0 && t->mass0_kg > 0; /* the propellant model is set up */
	for (int i = 0; i < 3; i++)
		tau[i] = isfinite(io->cmd->torque_b_Nm[i]) ? io->cmd->torque_b_Nm[i] : 0;
	umb_thr_select(t, tau, t->cfg.control_force ? t->cfg.force_cmd_b_N : NULL, com, u);
	umb_thr_limit(t, u);
	columns(t, com, a);
	/* the rows show what has been integrated up to their time */
	t->impulse_row_Ns = t->impulse_Ns;
	t->propellant_row_kg = t->propellant_kg;
	t->mass_row_kg = carried ? t->mass_rest_kg + t->mass0_kg - fmin(t->propellant_kg, t->cfg.propellant_kg)
			   : t->multibody ? t->mass_rest_kg + t->mass0_kg : io->body->mass_kg;
	for (int i = 0; i < 3; i++) {
		t->residual_b[i] = tau[i];
		for (int k = 0; k < t->n; k++)
			t->residual_b[i] -= a[i][k] * u[k];
	}
	umb_thr_fire(t, rng, u, io->dt_s, com);
	/* the thrusters replace the ideal body torque of the command; into the
	 * dynamics about the body's com_b (where the force acts): + (c - c_b) x F */
	umb_v3_sub(arm, com, io->body->com_b);
	umb_v3_cross(shift, arm, t->force_b);
	for (int i = 0; i < 3; i++)
		io->torque_b[i] += t->torque_b[i] + shift[i] - tau[i];
	umb_v3_add(io->force_b, io->force_b, t->force_b);
	if (carried && io->mass) {
		double used = fmin(t->propellant_kg, t->cfg.propellant_kg);
		if (used > 0) {
			umb_thr_mass_properties(t, used, &io->mass->mass_kg, io->mass->inertia_total_b, io->mass->com_b);
			io->mass->body = t->carrier;
			io->mass->set = 1;
			t->mass_kg = t->mass_rest_kg + io->mass->mass_kg;
		}
	} else {
		t->mass_kg = t->mass_row_kg;
	}
}

const struct umb_comp_type umb_thrusters_type = {
	"thrusters", "thrusters: NNLS selection for the commanded torque (and force), PWM, minimum impulse bit, noise, mass flow (HPS 2.4.8)",
	UMB_COMP_ACTUATOR, sizeof(struct umb_thr_config), sizeof(struct umb_thr),
	params, sizeof params / sizeof params[0], channels, sizeof channels / sizeof channels[0],
	comp_init, comp_finish, comp_step,
};
