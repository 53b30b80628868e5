/* Spherical-harmonic gravity: workspace, normalised Legendre recursion and
 * the entry point shared by the Legendre and Pines formulations. */
#include "gravity_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum umb_status umb_gravity_workspace_init(struct umb_gravity_workspace *ws, int nmax,
					   struct umb_err *err)
{
	if (!ws)
		return umb_err_set(err, UMB_ERR_INVALID, "gravity workspace: NULL");
	memset(ws, 0, sizeof *ws);
	if (nmax < 1 || nmax > UMB_GRAVITY_NMAX_LIMIT)
		return umb_err_set(err, UMB_ERR_INVALID, "gravity workspace: degree %d outside 1..%d",
				   nmax, UMB_GRAVITY_NMAX_LIMIT);
	/* Columns m = 0 .. nmax + 3 (the last ones empty) so that F_n,m+1 and
	 * F_n,m+2 can be addressed without branches: their factors k vanish
	 * where the index falls outside the column. */
	size_t ncols = (size_t)nmax + 4;
	size_t total = (size_t)(nmax + 1) * (size_t)(nmax + 2) / 2;
	ws->nmax = nmax;
	ws->ncol = ncols;
	ws->col = calloc(ncols, sizeof *ws->col);
	ws->p = calloc(total, sizeof *ws->p);
	ws->alpha = calloc(total, sizeof *ws->alpha);
	ws->beta = calloc(total, sizeof *ws->beta);
	ws->kd = calloc(total, sizeof *ws->kd);
	ws->diag = calloc((size_t)nmax + 1, sizeof *ws->diag);
	ws->rho = calloc((size_t)nmax + 1, sizeof *ws->rho);
	if (!ws->col || !ws->p || !ws->alpha || !ws->beta || !ws->kd || !ws->diag || !ws->rho) {
		umb_gravity_workspace_finish(ws);
		return umb_err_set(err, UMB_ERR_NOMEM, "gravity workspace: out of memory (degree %d)", nmax);
	}
	size_t off = 0;
	for (size_t m = 0; m < ncols; m++) {
		ws->col[m] = off;
		if ((int)m <= nmax)
			off += (size_t)nmax - m + 1;
	}
	for (int m = 0; m <= nmax; m++) {
		ws->diag[m] = m == 0 ? 1.0 : m == 1 ? sqrt(3.0) : sqrt((2.0 * m + 1.0) / (2.0 * m));
		for (int n = m; n <= nmax; n++) {
			size_t k = ws->col[m] + (size_t)(n - m);
			double dn = n, dm = m;
			if (n >= m + 2) {
				ws->alpha[k] = sqrt((2 * dn - 1) * (2 * dn + 1) / ((dn - dm) * (dn + dm)));
				ws->beta[k] = sqrt((2 * dn + 1) * (dn + dm - 1) * (dn - dm - 1) /
						   ((dn - dm) * (dn + dm) * (2 * dn - 3)));
			} else if (n == m + 1) {
				ws->alpha[k] = sqrt(2 * dm + 3);
			}
			/* d/du of the unnormalised A_nm is A_n,m+1; normalised:
			 * k_nm = N_nm / N_n,m+1 (eq. for fully normalised functions). */
			ws->kd[k] = m == 0 ? sqrt(dn * (dn + 1) / 2) : sqrt((dn - dm) * (dn + dm + 1));
		}
	}
	return UMB_OK;
}

void umb_gravity_workspace_finish(struct umb_gravity_workspace *ws)
{
	if (!ws)
		return;
	free(ws->col);
	free(ws->p);
	free(ws->alpha);
	free(ws->beta);
	free(ws->kd);
	free(ws->diag);
	free(ws->rho);
	memset(ws, 0, sizeof *ws);
}

void umb_gravity_alf_columns(struct umb_gravity_workspace *ws, int degree, int mcols,
			     double t, double c)
{
	double *p = ws->p;
	double fmm = 1.0;
	if (mcols > degree)
		mcols = degree;
	for (int m = 0; m <= mcols; m++) {
		if (m > 0)
			fmm *= ws->diag[m] * c;
		size_t k0 = ws->col[m];
		p[k0] = fmm;
		if (m + 1 > degree)
			continue;
		p[k0 + 1] = ws->alpha[k0 + 1] * t * fmm;
		const double *al = ws->alpha + k0, *be = ws->beta + k0;
		double *pc = p + k0;
		for (int i = 2; i <= degree - m; i++)
			pc[i] = al[i] * t * pc[i - 1] - be[i] * pc[i - 2];
	}
}

void umb_gravity_powers(struct umb_gravity_workspace *ws, int degree, double q)
{
	double v = 1.0;
	for (int n = 0; n <= degree; n++) {
		ws->rho[n] = v;
		v *= q;
	}
}

enum umb_status umb_gravity_sh(const struct umb_gravity_model *model,
			       struct umb_gravity_workspace *ws, enum umb_gravity_method method,
			       int degree, int order, const double r_e[3], int with_gradient,
			       struct umb_gravity_result *out, struct umb_err *err)
{
	if (!model || !ws || !r_e || !out || !ws->p)
		return umb_err_set(err, UMB_ERR_INVALID, "gravity: NULL argument or uninitialised workspace");
	if (!isfinite(r_e[0]) || !isfinite(r_e[1]) || !isfinite(r_e[2]))
		return umb_err_set(err, UMB_ERR_INVALID, "gravity: position is not finite");
	double r2 = r_e[0] * r_e[0] + r_e[1] * r_e[1] + r_e[2] * r_e[2];
	if (!(r2 > 0))
		return umb_err_set(err, UMB_ERR_INVALID, "gravity: position at the origin");
	if (degree < 0 || degree > model->nmax)
		return umb_err_set(err, UMB_ERR_INVALID, "gravity: degree %d outside 0..%d of model %s",
				   degree, model->nmax, model->name);
	if (degree > ws->nmax)
		return umb_err_set(err, UMB_ERR_INVALID, "gravity: degree %d exceeds the workspace (%d)",
				   degree, ws->nmax);
	if (order < 0 || order > degree)
		return umb_err_set(err, UMB_ERR_INVALID, "gravity: order %d outside 0..%d", order, degree);
	struct umb_gravity_result res;
	memset(&res, 0, sizeof res);
	switch (method) {
	case UMB_GRAVITY_LEGENDRE:
		umb_gravity_legendre_eval(model, ws, degree, order, r_e, with_gradient, &res);
		break;
	case UMB_GRAVITY_PINES:
		umb_gravity_pines_eval(model, ws, degree, order, r_e, with_gradient, &res);
		break;
	default:
		return umb_err_set(err, UMB_ERR_INVALID, "gravity: unknown method %d", (int)method);
	}
	/* Without extended-range arithmetic Pines' derived functions overflow
	 * near the poles beyond degree ~1450 (|Abar_nm(1)| ~ 1e308): refuse a
	 * non-finite result rather than hand back NaN. */
	int finite = isfinite(res.potential_m2_s2);
	for (int i = 0; i < 3; i++) {
		finite &= isfinite(res.accel_m_s2[i]);
		for (int j = 0; j < 3; j++)
			finite &= isfinite(res.gradient_s2[i][j]);
	}
	if (!finite)
		return umb_err_set(err, UMB_ERR_RANGE,
				   "gravity: %s evaluation of %s at degree %d overflowed (not finite)%s",
				   method == UMB_GRAVITY_PINES ? "Pines" : "Legendre", model->name, degree,
				   method == UMB_GRAVITY_PINES ? "; use the Legendre method at this degree" : "");
	*out = res;
	return UMB_OK;
}
