/* Umbra: ODE integrators for the simulator (fixed-step RK4, adaptive
 * Dormand-Prince 5(4)).  All work arrays are allocated once by
 * umb_ode_init(); stepping never allocates. */
#ifndef UMBRA_ODE_H
#define UMBRA_ODE_H

#include <stddef.h>

#include "umbra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Right-hand side dy/dt = f(t, y); returns 0, or non-zero to abort the step. */
typedef int (*umb_ode_rhs)(double t_s, const double *y, double *dydt, void *ctx);

enum umb_ode_method {
	UMB_ODE_RK4 = 0,  /* classical fourth order, fixed step */
	UMB_ODE_DOPRI54,  /* Dormand & Prince (1980) 5(4), adaptive, FSAL */
};

struct umb_ode {
	enum umb_ode_method method;
	size_t n;           /* state dimension */
	size_t n_err;       /* DOPRI54: only the first n_err states enter the error norm
			     * (0, as umb_ode_init sets it: all n); the others are
			     * outputs integrated along (they follow the steps the
			     * first n_err choose and never change them) */
	double rtol, atol;  /* DOPRI54 tolerances (per component: atol + rtol |y|) */
	double h_s;         /* RK4: internal step; DOPRI54: step size carried between calls */
	double h_min_s;     /* DOPRI54: smallest step before giving up */
	size_t max_steps;   /* DOPRI54: internal steps per umb_ode_advance() call */
	double *work;       /* [9 n] */
	/* statistics */
	size_t steps, rejected, rhs_calls;
};

/* Prepare an integrator for n states.  h_s is the (initial) internal step (s). */
enum umb_status umb_ode_init(struct umb_ode *ode, enum umb_ode_method method, size_t n,
			     double h_s, double rtol, double atol, struct umb_err *err);
void umb_ode_finish(struct umb_ode *ode);

/* Integrate y from t0_s to t1_s (t1 > t0), landing exactly on t1.  RK4 takes
 * ceil((t1-t0)/h) equal steps; DOPRI54 adapts.  y is updated in place only
 * on success.  Returns UMB_ERR_RANGE if the step size underflows or
 * max_steps is exceeded, UMB_ERR_INVALID if f aborts. */
enum umb_status umb_ode_advance(struct umb_ode *ode, umb_ode_rhs f, void *ctx,
				double t0_s, double t1_s, double *y, struct umb_err *err);

#ifdef __cplusplus
}
#endif

#endif
