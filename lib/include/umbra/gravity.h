/* Umbra: Earth gravity field models.
 *
 * Point mass, a zonal model to degree 6 (J2..J6), and full spherical
 * harmonics (fully normalised, "4-pi" geodesy normalisation) read from
 * ICGEM .gfc files or plain "n m C S" tables, evaluated by two independent
 * formulations:
 *
 *  - UMB_GRAVITY_LEGENDRE: the conventional geocentric formulation in
 *    spherical coordinates (r, geocentric latitude, longitude) with fully
 *    normalised associated Legendre functions from the stable forward-column
 *    recursion.  Near the z axis (distance from the axis below
 *    UMB_GRAVITY_SING_RADIUS_REL * r) the value is replaced by linear
 *    interpolation between two points on the singularity circle on either
 *    side of the axis (the HPS treatment), so the result is finite and
 *    continuous at x = y = 0.
 *  - UMB_GRAVITY_PINES: the singularity-free Cartesian formulation of Pines
 *    with normalised derived Legendre functions (Lundberg & Schutz style).
 *
 * Both return the potential U (m^2/s^2, positive: U = GM/r + ...), the
 * acceleration a = grad U (m/s^2) and the gravity-gradient tensor
 * grad grad U (1/s^2), all in the Earth-fixed frame of the model (ITRF,
 * suffix _e) at an Earth-fixed position r_e (m).
 *
 * Thread safety: a model is read-only after loading and may be shared by
 * threads; each thread needs its own workspace (allocated once by
 * umb_gravity_workspace_init, never in the evaluation calls).
 */
#ifndef UMBRA_GRAVITY_H
#define UMBRA_GRAVITY_H

#include <stddef.h>

#include "umbra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Half-width of the interpolation zone of the Legendre formulation around
 * the z axis, relative to r.  The interpolation error is of the order of
 * this value squared (1e-16 of the field). */
#define UMB_GRAVITY_SING_RADIUS_REL 1e-8

/* Highest degree the readers accept (memory guard; EGM2008 goes to 2190). */
#define UMB_GRAVITY_NMAX_LIMIT 2190

enum umb_gravity_method {
	UMB_GRAVITY_LEGENDRE = 0,
	UMB_GRAVITY_PINES = 1,
};

/* Potential, acceleration and gradient at one point (Earth-fixed frame). */
struct umb_gravity_result {
	double potential_m2_s2;   /* U, positive (GM/r for a point mass) */
	double accel_m_s2[3];     /* grad U */
	double gradient_s2[3][3]; /* grad grad U, symmetric, trace 0 (Laplace) */
};

/* A spherical-harmonic model (read-only after loading).  Coefficients are
 * fully normalised and stored by column (order m), degree n = m..nmax:
 * c[umb_gravity_model_index(model, n, m)]. */
struct umb_gravity_model {
	char name[64];         /* model name from the file header, or file name */
	char tide_system[32];  /* "tide_free", "zero_tide", ... or "unknown" */
	double gm_m3_s2;       /* GM of the model (m^3/s^2) */
	double radius_m;       /* reference radius a (m) */
	int nmax;              /* highest degree held */
	double *c, *s;         /* normalised C_nm, S_nm */
};

/* Index of (n, m), 0 <= m <= n <= model->nmax, in model->c and model->s. */
static inline size_t umb_gravity_model_index(const struct umb_gravity_model *model, int n, int m)
{
	return (size_t)m * (size_t)(model->nmax + 1) - (size_t)m * (size_t)(m - 1) / 2 + (size_t)(n - m);
}

/* Options of the readers (zero-initialise; every field optional). */
struct umb_gravity_load_opts {
	double gm_m3_s2;  /* > 0: use this GM (required when the file has none) */
	double radius_m;  /* > 0: use this radius (required when the file has none) */
	int max_degree;   /* > 0: keep only degrees <= max_degree */
};

/* Load a gravity model.  The format is recognised from the content: ICGEM
 * .gfc (a header ending in "end_of_head", with earth_gravity_constant,
 * radius, max_degree, norm, tide_system, then "gfc n m C S [sigmas]" rows,
 * Fortran "d" exponents accepted) or a plain table of "n m C S [...]" rows
 * separated by blanks or commas ('#' starts a comment), optionally preceded
 * by one header row "radius_m, gm_m3_s2, ..." (the GGM03S layout).
 * Coefficients absent from the file are zero, except C00 = 1.
 * path: file to read.  opts: may be NULL.  out: the new model (free with
 * umb_gravity_model_free).  Returns UMB_ERR_IO (cannot read),
 * UMB_ERR_PARSE (with file and line: truncated row, non-numeric or NaN
 * value, m > n, degree beyond max_degree, duplicate (n, m), ...),
 * UMB_ERR_UNSUPPORTED (unnormalised or time-variable coefficients),
 * UMB_ERR_INVALID (no GM or radius in the file or opts); *out untouched. */
enum umb_status umb_gravity_model_load(const char *path, const struct umb_gravity_load_opts *opts,
				       struct umb_gravity_model **out, struct umb_err *err);

/* The same from text in memory (len bytes; name is used in messages). */
enum umb_status umb_gravity_model_parse(const char *text, size_t len, const char *name,
					const struct umb_gravity_load_opts *opts,
					struct umb_gravity_model **out, struct umb_err *err);

/* Free a model (NULL accepted). */
void umb_gravity_model_free(struct umb_gravity_model *model);

/* Evaluation workspace for degrees up to nmax (caller-owned struct). */
struct umb_gravity_workspace {
	int nmax;
	size_t ncol;        /* stride helper: columns hold n = m .. nmax + 2 */
	size_t *col;        /* offset of column m in the triangles */
	double *p;          /* Legendre functions / derived functions, by column */
	double *alpha, *beta; /* column recursion coefficients */
	double *kd;         /* derivative factors k_nm (d/du A_nm = k_nm A_n,m+1) */
	double *diag;       /* sectorial recursion factors, m = 0 .. nmax */
	double *rho;        /* (a/r)^n scratch, n = 0 .. nmax */
};

/* Allocate a workspace for evaluations up to degree nmax (1 .. UMB_GRAVITY_NMAX_LIMIT).
 * Returns UMB_ERR_INVALID or UMB_ERR_NOMEM; ws is then zeroed (finish is safe). */
enum umb_status umb_gravity_workspace_init(struct umb_gravity_workspace *ws, int nmax,
					   struct umb_err *err);
/* Release a workspace (safe on a zeroed or finished one). */
void umb_gravity_workspace_finish(struct umb_gravity_workspace *ws);

/* Evaluate a spherical-harmonic model truncated at degree `degree` and order
 * `order` (0 <= order <= degree <= min(model->nmax, ws->nmax)).
 * method: UMB_GRAVITY_LEGENDRE or UMB_GRAVITY_PINES.
 * r_e: Earth-fixed position (m), |r_e| > 0 (any radius: the series is the
 *      exterior one and is only physical outside the Brillouin sphere).
 * with_gradient: 0 to skip the gradient tensor (then left zero), which saves
 *      about a third of the work.
 * out: result.  Returns UMB_ERR_INVALID (NULL, NaN position, r = 0,
 * degree/order out of range, workspace too small), UMB_ERR_RANGE when the
 * result is not finite (Pines beyond degree ~1450 near the poles: its
 * derived functions exceed the double range); out untouched on failure.
 * Accuracy: verified to degree 360 (tests/test-gravity.c); there is no
 * extended-range arithmetic, so far beyond degree ~1000 terms that
 * underflow are dropped and the result is not guaranteed. */
enum umb_status umb_gravity_sh(const struct umb_gravity_model *model,
			       struct umb_gravity_workspace *ws, enum umb_gravity_method method,
			       int degree, int order, const double r_e[3], int with_gradient,
			       struct umb_gravity_result *out, struct umb_err *err);

/* Point mass GM (m^3/s^2) at the origin, evaluated at r (m, any frame):
 * U = GM/r, a = -GM r/|r|^3, grad a = GM/r^3 (3 r^ r^T - 1).
 * Returns UMB_ERR_INVALID for r = 0 or NaN; out untouched. */
enum umb_status umb_gravity_point_mass(double gm_m3_s2, const double r[3],
				       struct umb_gravity_result *out, struct umb_err *err);

/* Zonal model U = GM/r (1 - sum_{n=2..6} J_n (a/r)^n P_n(z/r)). */
struct umb_gravity_zonal {
	double gm_m3_s2;
	double radius_m;
	double j[7];   /* j[2] .. j[6] (unnormalised J_n = -sqrt(2n+1) Cbar_n0); j[0], j[1] unused */
};

/* Zonal coefficients of EGM2008 (GM 3.986004415e14, a 6378136.3 m, tide free). */
void umb_gravity_zonal_egm2008(struct umb_gravity_zonal *z);

/* Zonal coefficients J2..J6 taken from a loaded model (degrees beyond its
 * nmax are zero). */
void umb_gravity_zonal_from_model(struct umb_gravity_zonal *z, const struct umb_gravity_model *model);

/* Evaluate the zonal model at r_e (m, Earth-fixed).  Returns
 * UMB_ERR_INVALID for r = 0 or NaN; out untouched. */
enum umb_status umb_gravity_zonal_eval(const struct umb_gravity_zonal *z, const double r_e[3],
				       struct umb_gravity_result *out, struct umb_err *err);

/* Gravity-gradient torque on a rigid body, point-Earth form:
 * T_b = 3 GM/r^3 (r^_b x I_b r^_b).
 * gm_m3_s2: GM.  r_b: position of the body's centre of mass relative to the
 * Earth's centre, in body axes (m).  inertia_b: inertia tensor about the
 * centre of mass, body axes (kg m^2).  torque_b: output (N m, body axes).
 * Returns UMB_ERR_INVALID for r = 0 or NaN; torque_b untouched. */
enum umb_status umb_gravity_gradient_torque(double gm_m3_s2, const double r_b[3],
					    const double inertia_b[3][3], double torque_b[3],
					    struct umb_err *err);

/* Gravity-gradient torque from a general gradient tensor (any field model):
 * T_b = integral rho x (G_b rho) dm, i.e. T_i = -eps_ijk (G_b I_b)_kj for a
 * symmetric traceless G_b.
 * gradient_b: grad grad U in body axes (1/s^2; rotate with
 * G_b = dcm_be G_e dcm_be^T).  inertia_b: kg m^2, body axes.  torque_b: N m. */
void umb_gravity_gradient_torque_tensor(const double gradient_b[3][3],
					const double inertia_b[3][3], double torque_b[3]);

#ifdef __cplusplus
}
#endif

#endif
