/* umbra analyze: the analysis of one simulation CSV (see analyze.h).  The tool
 * only picks columns; the indices are umb_att_error_b / umb_pointing_rpe /
 * umb_stats_compute / umb_settling_time / umb_trapz of lib/rt. */
#include "analyze.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <glib.h>

#include "umbra/pointing.h"
#include "umbra/vecmath.h"
#include "tool.h"

static const char *const torque_names[ANALYZE_N_TORQUES] = {
	"t_ctrl_b", "t_srp_b", "t_drag_b", "t_gg_b", "t_mag_b", "t_albedo_b",
};

int analyze_column(const struct csv *c, const char *name)
{
	for (int i = 0; i < c->ncols; i++)
		if (!strcmp(c->cols[i], name))
			return i;
	return -1;
}

/* The four columns PREFIX_w, _x, _y, _z of a quaternion channel; 0 when all exist. */
static int quat_columns(const struct csv *c, const char *prefix, int col[4])
{
	static const char *const s[4] = { "w", "x", "y", "z" };
	for (int k = 0; k < 4; k++) {
		char name[96];
		snprintf(name, sizeof name, "%s_%s", prefix, s[k]);
		if ((col[k] = analyze_column(c, name)) < 0)
			return -1;
	}
	return 0;
}

static int vec_columns(const struct csv *c, const char *prefix, const char *unit, int col[3])
{
	static const char *const s[3] = { "x", "y", "z" };
	for (int k = 0; k < 3; k++) {
		char name[96];
		snprintf(name, sizeof name, "%s_%s_%s", prefix, s[k], unit);
		if ((col[k] = analyze_column(c, name)) < 0)
			return -1;
	}
	return 0;
}

static double cell(const struct csv *c, size_t row, int col)
{
	return g_array_index(c->v, double, row * (size_t)c->ncols + (size_t)col);
}

/* |x|, |y|, |z| and the norm of n 3-vectors v (n x 4 output, NaN stays NaN). */
static void abs_and_norm(const double *v, size_t n, double *out)
{
	for (size_t i = 0; i < n; i++) {
		const double *e = v + 4 * i;
		for (int k = 0; k < 3; k++)
			out[4 * i + k] = fabs(e[k]);
		out[4 * i + 3] = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
	}
}

static void index_stats(const double *v4, size_t n, double *work, struct analyze_index *ix)
{
	double *a = g_new(double, 4 * (n ? n : 1));
	abs_and_norm(v4, n, a);
	for (int k = 0; k < 4; k++)
		umb_stats_compute(a + k, n, 4, work, &ix->axis[k]);
	g_free(a);
}

/* Errors as n x 4 (x, y, z, unused) from 3-vectors n x 3 of the window routine. */
static void widen(const double *v3, size_t n, double *v4)
{
	for (size_t i = 0; i < n; i++) {
		for (int k = 0; k < 3; k++)
			v4[4 * i + k] = v3[3 * i + k];
		v4[4 * i + 3] = sqrt(v3[3 * i] * v3[3 * i] + v3[3 * i + 1] * v3[3 * i + 1] +
				     v3[3 * i + 2] * v3[3 * i + 2]);
	}
}

int analyze_csv(const struct csv *c, const char *path, const struct analyze_opts *o, struct analyze_result *r,
		const char *cmd)
{
	int tcol = analyze_column(c, "time_s"), qc[4], tc[4], ec[4], wc[3];
	size_t first = 0, n;
	double *work = NULL, *e3 = NULL;
	int rc = -1;

	memset(r, 0, sizeof *r);
	if (tcol < 0)
		return tool_fail(cmd, "%s: no time_s column (add 'time' to [output] channels)", path), -1;
	for (size_t i = 1; i < c->rows; i++)
		if (!(cell(c, i, tcol) >= cell(c, i - 1, tcol)))
			return tool_fail(cmd, "%s: row %zu: time_s %.17g goes backwards", path, i + 1,
					 cell(c, i, tcol)), -1;
	r->rows = c->rows;
	r->t0_s = cell(c, 0, tcol);
	while (first < c->rows && cell(c, first, tcol) < o->from_s)
		first++;
	if (first == c->rows)
		return tool_fail(cmd, "--from %g s: after the last sample (t = %.9g s)", o->from_s,
				 cell(c, c->rows - 1, tcol)), -1;
	n = r->used = c->rows - first;
	r->from_s = cell(c, first, tcol);
	r->to_s = cell(c, c->rows - 1, tcol);
	r->window_s = o->window_s;
	r->settle_bound_rad = o->settle_rad;
	r->settle_s = r->ape_final_rad = NAN;
	r->t_s = g_new(double, n);
	for (int k = 0; k < 4; k++) {
		double **s[] = { &r->ape_s, &r->mpe_s, &r->rpe_s, &r->ake_s };
		*s[k] = g_new(double, 4 * n);
		for (size_t i = 0; i < 4 * n; i++)
			(*s[k])[i] = NAN;
	}
	for (size_t i = 0; i < n; i++)
		r->t_s[i] = cell(c, first + i, tcol);
	work = g_new(double, c->rows);
	e3 = g_new(double, 3 * c->rows);

	/* APE over the whole file (settling), statistics over the span */
	if (quat_columns(c, "q_bi", qc) == 0) {
		int have_tc = quat_columns(c, "q_target_bi", tc) == 0, sc[4];
		/* a [slew] reference (slew_q_ref_bi, NaN before the start) is the target where it is set */
		int have_slew = !o->have_target && quat_columns(c, "slew_q_ref_bi", sc) == 0;
		if (!o->have_target && !have_tc && !have_slew && o->target_optional)
			goto budgets;
		if (!o->have_target && !have_tc && !have_slew) {
			tool_fail(cmd, "%s: no target attitude: add 'q_target_bi' to [output] channels or give --target W,X,Y,Z",
				  path);
			goto out;
		}
		r->has_att = 1;
		r->target_from = o->have_target ? "--target" :
				 !have_slew ? "q_target_bi columns" :
				 have_tc ? "slew_q_ref_bi columns (q_target_bi before the slew)" : "slew_q_ref_bi columns";
		double *all = g_new(double, 4 * c->rows);
		for (size_t i = 0; i < c->rows; i++) {
			double q[4], qt[4];
			int from_slew = have_slew && isfinite(cell(c, i, sc[0]));
			if (have_slew && !from_slew && !have_tc) {
				tool_fail(cmd, "%s: row %zu (t = %.9g s): no reference before the slew starts: add 'q_target_bi' to "
					  "[output] channels or give --target W,X,Y,Z", path, i + 1, cell(c, i, tcol));
				g_free(all);
				goto out;
			}
			for (int k = 0; k < 4; k++) {
				q[k] = cell(c, i, qc[k]);
				qt[k] = o->have_target ? o->target_bi[k] : from_slew ? cell(c, i, sc[k]) : cell(c, i, tc[k]);
			}
			umb_att_error_b(q, qt, e3 + 3 * i);
		}
		widen(e3, c->rows, all);
		{
			double *t_all = g_new(double, c->rows);
			for (size_t i = 0; i < c->rows; i++)
				t_all[i] = cell(c, i, tcol);
			double ts = umb_settling_time(t_all, all + 3, c->rows, 4, o->settle_rad);
			r->settle_s = isfinite(ts) ? ts - r->t0_s : NAN;
			g_free(t_all);
		}
		r->ape_final_rad = all[4 * (c->rows - 1) + 3];
		memcpy(r->ape_s, all + 4 * first, 4 * n * sizeof(double));
		g_free(all);
		index_stats(r->ape_s, n, work, &r->ape);
		/* MPE and RPE over windows from the span's first sample */
		double *m3 = g_new(double, 3 * n), *p3 = g_new(double, 3 * n);
		struct umb_err err = { 0 };
		if (umb_pointing_rpe(r->t_s, e3 + 3 * first, n, 3, o->window_s, m3, p3, &r->windows, &err)) {
			g_free(m3);
			g_free(p3);
			tool_fail(cmd, "%s: --window: %s", path, err.msg);
			goto out;
		}
		widen(m3, n, r->mpe_s);
		widen(p3, n, r->rpe_s);
		g_free(m3);
		g_free(p3);
		index_stats(r->mpe_s, n, work, &r->mpe);
		index_stats(r->rpe_s, n, work, &r->rpe);
		/* AKE: the estimate against the truth, where the estimate is valid */
		const char *est = o->estimate;
		if (!est)
			est = quat_columns(c, "ekf_q_bi", ec) == 0 ? "ekf_q_bi" : "st_q_bi";
		if (quat_columns(c, est, ec) == 0) {
			char vname[96];
			int vcol;
			snprintf(vname, sizeof vname, "%.*s_valid", (int)(strlen(est) > 5 ? strlen(est) - 5 : 0), est);
			vcol = analyze_column(c, vname);
			r->has_ake = 1;
			g_strlcpy(r->estimate, est, sizeof r->estimate);
			for (size_t i = 0; i < n; i++) {
				double q[4], qe[4], e[3];
				for (int k = 0; k < 4; k++) {
					q[k] = cell(c, first + i, qc[k]);
					qe[k] = cell(c, first + i, ec[k]);
				}
				if (vcol >= 0 && !(cell(c, first + i, vcol) > 0.5))
					continue;
				umb_att_error_b(qe, q, e);
				r->ake_s[4 * i] = e[0], r->ake_s[4 * i + 1] = e[1], r->ake_s[4 * i + 2] = e[2];
				r->ake_s[4 * i + 3] = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
				r->ake_samples += isfinite(r->ake_s[4 * i + 3]);
			}
			index_stats(r->ake_s, n, work, &r->ake);
		} else if (o->estimate) {
			tool_fail(cmd, "%s: --estimate %s: no columns %s_w, _x, _y, _z", path, est, est);
			goto out;
		}
	} else if (o->have_target) {
		tool_fail(cmd, "%s: --target given but no q_bi columns", path);
		goto out;
	}

budgets:
	/* momentum budget: the wheels' absolute momenta h_w_K_Nms */
	r->wheel_max_abs_all_Nms = NAN;
	for (int col = 0; col < c->ncols && r->n_wheels < ANALYZE_MAX_WHEELS; col++) {
		const char *name = c->cols[col];
		if (!g_str_has_prefix(name, "h_w_") || !g_str_has_suffix(name, "_Nms"))
			continue;
		int w = r->n_wheels++;
		struct umb_stats s;
		g_strlcpy(r->wheel_col[w], name, sizeof r->wheel_col[w]);
		for (size_t i = 0; i < n; i++)
			work[i] = fabs(cell(c, first + i, col));
		umb_stats_compute(work, n, 1, e3, &s);
		r->wheel_max_abs_Nms[w] = s.max;
		r->wheel_final_Nms[w] = cell(c, c->rows - 1, col);
		if (!(r->wheel_max_abs_all_Nms >= s.max))
			r->wheel_max_abs_all_Nms = s.max;
	}
	/* torque budget: peak, RMS and integral (the momentum it brings) per axis */
	for (int t = 0; t < ANALYZE_N_TORQUES; t++) {
		struct analyze_torque *q = &r->torque[t];
		q->name = torque_names[t];
		if (vec_columns(c, q->name, "Nm", tc))
			continue;
		q->present = 1;
		for (int k = 0; k < 3; k++) {
			struct umb_stats s;
			for (size_t i = 0; i < n; i++)
				e3[i] = cell(c, first + i, tc[k]);
			umb_stats_compute(e3, n, 1, work, &s);
			q->max_abs_Nm[k] = fmax(fabs(s.min), fabs(s.max));
			q->rms_Nm[k] = s.rms;
			q->integral_Nms[k] = umb_trapz(r->t_s, e3, n, 1);
		}
	}
	if (vec_columns(c, "rate_b", "rad_s", wc) == 0) {
		r->has_rate = 1;
		r->rate_max_rad_s = 0;
		for (size_t i = 0; i < n; i++) {
			double w[3] = { cell(c, first + i, wc[0]), cell(c, first + i, wc[1]), cell(c, first + i, wc[2]) };
			double a = umb_v3_norm(w);
			if (a > r->rate_max_rad_s || isnan(a))
				r->rate_max_rad_s = a;
			r->rate_final_rad_s = a;
		}
	}
	rc = 0;
out:
	g_free(work);
	g_free(e3);
	return rc;
}

void analyze_free(struct analyze_result *r)
{
	g_free(r->t_s);
	g_free(r->ape_s);
	g_free(r->mpe_s);
	g_free(r->rpe_s);
	g_free(r->ake_s);
	memset(r, 0, sizeof *r);
}
