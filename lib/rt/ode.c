/* ODE integrators: RK4 and Dormand-Prince 5(4).
 * Dormand, J. R. & Prince, P. J. (1980), "A family of embedded Runge-Kutta
 * formulae", J. Comp. Appl. Math. 6(1), 19-26 (coefficients, FSAL); step-size
 * control as in Hairer, Norsett & Wanner, Solving ODE I, sec. II.4. */
#include "umbra/ode.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum umb_status umb_ode_init(struct umb_ode *ode, enum umb_ode_method method, size_t n,
			     double h_s, double rtol, double atol, struct umb_err *err)
{
	if (n == 0 || !(h_s > 0) || !isfinite(h_s))
		return umb_err_set(err, UMB_ERR_INVALID, "ode: need n > 0 and a positive step (n %zu, h %g s)", n, h_s);
	if (method == UMB_ODE_DOPRI54 && !(rtol > 0 && atol >= 0))
		return umb_err_set(err, UMB_ERR_INVALID, "ode: need rtol > 0 and atol >= 0 (rtol %g, atol %g)", rtol, atol);
	memset(ode, 0, sizeof *ode);
	ode->work = calloc(9 * n, sizeof(double));
	if (!ode->work)
		return umb_err_set(err, UMB_ERR_NOMEM, "ode: out of memory for %zu states", n);
	ode->method = method;
	ode->n = n;
	ode->h_s = h_s;
	ode->rtol = rtol;
	ode->atol = atol;
	ode->h_min_s = 1e-12 * h_s;
	ode->max_steps = 1000000;
	return UMB_OK;
}

void umb_ode_finish(struct umb_ode *ode)
{
	if (ode) {
		free(ode->work);
		ode->work = NULL;
	}
}

static enum umb_status rk4(struct umb_ode *o, umb_ode_rhs f, void *ctx, double t0, double t1,
			   double *y, struct umb_err *err)
{
	size_t n = o->n;
	double *k1 = o->work, *k2 = k1 + n, *k3 = k2 + n, *k4 = k3 + n, *yt = k4 + n, *ys = yt + n;
	double span = t1 - t0;
	size_t steps = (size_t)ceil(span / o->h_s - 1e-9);
	double h;

	if (steps == 0)
		steps = 1;
	h = span / (double)steps;
	memcpy(ys, y, n * sizeof *y);
	for (size_t s = 0; s < steps; s++) {
		double t = t0 + (double)s * h;
		if (f(t, ys, k1, ctx))
			goto abort;
		for (size_t i = 0; i < n; i++) yt[i] = ys[i] + 0.5 * h * k1[i];
		if (f(t + 0.5 * h, yt, k2, ctx))
			goto abort;
		for (size_t i = 0; i < n; i++) yt[i] = ys[i] + 0.5 * h * k2[i];
		if (f(t + 0.5 * h, yt, k3, ctx))
			goto abort;
		for (size_t i = 0; i < n; i++) yt[i] = ys[i] + h * k3[i];
		if (f(t + h, yt, k4, ctx))
			goto abort;
		for (size_t i = 0; i < n; i++)
			ys[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
		o->rhs_calls += 4;
		o->steps++;
	}
	memcpy(y, ys, n * sizeof *y);
	return UMB_OK;
abort:
	return umb_err_set(err, UMB_ERR_INVALID, "ode: right-hand side failed");
}

/* Dormand-Prince 5(4) tableau. */
static const double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
static const double a21 = 1.0 / 5;
static const double a31 = 3.0 / 40, a32 = 9.0 / 40;
static const double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
static const double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
static const double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
		    a65 = -5103.0 / 18656;
static const double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784,
		    b6 = 11.0 / 84;
/* error coefficients b - b* (fifth minus fourth order) */
static const double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
		    e6 = 22.0 / 525, e7 = -1.0 / 40;

static enum umb_status dopri(struct umb_ode *o, umb_ode_rhs f, void *ctx, double t0, double t1,
			     double *y, struct umb_err *err)
{
	size_t n = o->n, n_err = o->n_err > 0 && o->n_err < n ? o->n_err : n;
	double *k1 = o->work, *k2 = k1 + n, *k3 = k2 + n, *k4 = k3 + n, *k5 = k4 + n, *k6 = k5 + n,
	       *k7 = k6 + n, *yt = k7 + n, *ys = yt + n;
	double t = t0, h = o->h_s;
	size_t count = 0;
	int last = 0;

	memcpy(ys, y, n * sizeof *y);
	if (f(t, ys, k1, ctx))
		goto abort;
	o->rhs_calls++;
	while (!last) {
		double errn = 0.0;
		if (++count > o->max_steps)
			return umb_err_set(err, UMB_ERR_RANGE, "ode: more than %zu steps between t = %.9g s and %.9g s",
					   o->max_steps, t0, t1);
		if (t + h >= t1 - 1e-12 * fabs(t1)) {
			h = t1 - t;
			last = 1;
		}
		for (size_t i = 0; i < n; i++) yt[i] = ys[i] + h * a21 * k1[i];
		if (f(t + c2 * h, yt, k2, ctx)) goto abort;
		for (size_t i = 0; i < n; i++) yt[i] = ys[i] + h * (a31 * k1[i] + a32 * k2[i]);
		if (f(t + c3 * h, yt, k3, ctx)) goto abort;
		for (size_t i = 0; i < n; i++) yt[i] = ys[i] + h * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i]);
		if (f(t + c4 * h, yt, k4, ctx)) goto abort;
		for (size_t i = 0; i < n; i++)
			yt[i] = ys[i] + h * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] + a54 * k4[i]);
		if (f(t + c5 * h, yt, k5, ctx)) goto abort;
		for (size_t i = 0; i < n; i++)
			yt[i] = ys[i] + h * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] + a65 * k5[i]);
		if (f(t + h, yt, k6, ctx)) goto abort;
		for (size_t i = 0; i < n; i++)
			yt[i] = ys[i] + h * (b1 * k1[i] + b3 * k3[i] + b4 * k4[i] + b5 * k5[i] + b6 * k6[i]);
		if (f(t + h, yt, k7, ctx)) goto abort;
		o->rhs_calls += 6;
		for (size_t i = 0; i < n_err; i++) {
			double e = h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k7[i]);
			double sc = o->atol + o->rtol * fmax(fabs(ys[i]), fabs(yt[i]));
			errn += (e / sc) * (e / sc);
		}
		errn = sqrt(errn / (double)n_err);
		if (!isfinite(errn))
			errn = 1e10;
		/* new step: safety 0.9, growth limited to [0.2, 5] */
		double fac = errn > 0 ? 0.9 * pow(errn, -0.2) : 5.0;
		fac = fmin(5.0, fmax(0.2, fac));
		if (errn <= 1.0) {
			t += h;
			memcpy(ys, yt, n * sizeof *y);
			memcpy(k1, k7, n * sizeof *y); /* FSAL */
			o->steps++;
			if (!last)
				o->h_s = h * fac; /* keep the last full step for the next call */
			h = h * fac;
		} else {
			o->rejected++;
			last = 0;
			h *= fmin(1.0, fac);
			if (h < o->h_min_s)
				return umb_err_set(err, UMB_ERR_RANGE, "ode: step size underflow (%.3g s) at t = %.9g s", h, t);
		}
	}
	memcpy(y, ys, n * sizeof *y);
	return UMB_OK;
abort:
	return umb_err_set(err, UMB_ERR_INVALID, "ode: right-hand side failed at t = %.9g s", t);
}

enum umb_status umb_ode_advance(struct umb_ode *ode, umb_ode_rhs f, void *ctx,
				double t0_s, double t1_s, double *y, struct umb_err *err)
{
	if (!(t1_s > t0_s))
		return umb_err_set(err, UMB_ERR_INVALID, "ode: end time %.9g s is not after start %.9g s", t1_s, t0_s);
	if (ode->method == UMB_ODE_RK4)
		return rk4(ode, f, ctx, t0_s, t1_s, y, err);
	return dopri(ode, f, ctx, t0_s, t1_s, y, err);
}
