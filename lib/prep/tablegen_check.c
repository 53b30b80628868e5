/* The interpolation error of a table: the table interpolated between its
 * nodes against direct evaluation at cell centres and edge midpoints
 * (umb_tablegen_check, umb_tablegen_check_slices). */
#include "umbra/tablegen.h"

#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "umbra/checked.h"
#include "umbra/cnum.h"
#include "umbra/vecmath.h"
#include "tablegen_internal.h"

/* ---- interpolation error ------------------------------------------------- */

struct check_job {
	const struct umb_scene *scene;
	const struct umb_surface *surf;
	const struct umb_tablegen_options *o;
	size_t n;                 /* samples */
	const double *azel;       /* [2 n] */
	size_t ns;                /* flow slices of o computed per direction */
	double *vals;             /* [n ns nch] direct values */
	atomic_size_t next, done, rays;
	atomic_int stop;
	pthread_mutex_t lock;
	struct umb_err err;
	size_t nch;
};

static void *check_worker(void *arg)
{
	struct check_job *j = arg;
	struct umb_tablegen_work *w = NULL;
	struct umb_err e = { 0 };
	if (umb_tablegen_work_new(j->scene, &w, &e))
		goto fail;
	for (;;) {
		size_t i = atomic_fetch_add(&j->next, 1), rays = 0;
		if (i >= j->n || atomic_load(&j->stop))
			break;
		double az = j->azel[2 * i], el = j->azel[2 * i + 1];
		double u[3] = { cos(el) * cos(az), cos(el) * sin(az), sin(el) };
		if (umb_tablegen_direction_x(j->scene, j->surf, j->o, u, w, j->vals + i * j->ns * j->nch,
					     &rays, NULL, &e))
			goto fail;
		atomic_fetch_add(&j->rays, rays);
		atomic_fetch_add(&j->done, 1);
	}
	umb_tablegen_work_free(w);
	return NULL;
fail:
	pthread_mutex_lock(&j->lock);
	if (!j->err.status)
		j->err = e;
	pthread_mutex_unlock(&j->lock);
	atomic_store(&j->stop, 1);
	umb_tablegen_work_free(w);
	return NULL;
}

/* Candidate c of the between-node points: cell (ia, ie), kind 0 centre,
 * 1 midpoint of the lower edge (constant el), 2 of the left edge (constant az). */
static void check_point(const struct umb_table *t, size_t n_az_cells, size_t c, double *az,
			double *el)
{
	size_t kind = c % 3, cell = c / 3, ia = cell % n_az_cells, ie = cell / n_az_cells;
	double a0 = t->az[ia], a1 = ia + 1 < t->n_az ? t->az[ia + 1] : t->az[0] + 2 * M_PI;
	double e0 = t->el[ie], e1 = t->el[ie + 1];
	*az = kind == 2 ? a0 : 0.5 * (a0 + a1);
	*el = kind == 1 ? e0 : 0.5 * (e0 + e1);
	if (*az > M_PI)
		*az -= 2 * M_PI;
}

static int is_force(const char *n) { return !strcmp(n, "Fx") || !strcmp(n, "Fy") || !strcmp(n, "Fz"); }
static int is_torque(const char *n) { return !strcmp(n, "Tx") || !strcmp(n, "Ty") || !strcmp(n, "Tz"); }

/* Interpolated values of slice k of t at (az, el): at the slice's own node
 * coordinates the linear weights over the extra axes are exactly 0 and 1,
 * so this is the slice's bilinear/bicubic value. */
static enum umb_status interp_slice(const struct umb_table *t, size_t k, double az, double el,
				    enum umb_interp method, double *out)
{
	if (!t->n_x)
		return umb_table_interp_azel(t, az, el, method, out);
	size_t ix[UMB_TABLE_MAX_X];
	double x[UMB_TABLE_MAX_X];
	umb_table_slice_index(t, k, ix);
	for (size_t j = 0; j < t->n_x; j++)
		x[j] = t->x[j].nodes[ix[j]];
	double u[3] = { cos(el) * cos(az), cos(el) * sin(az), sin(el) };
	return umb_table_interp_x(t, u, x, method | UMB_INTERP_STRICT, out);
}

/* Errors of slice k from the direct values vals (stride vstride doubles
 * per sample), scales over the slice's nodes. */
static enum umb_status check_result(const struct umb_scene *scene, const struct umb_table *t,
				    size_t k, size_t n, const double *az_el, const double *vals,
				    size_t vstride, enum umb_interp method, double *interp,
				    struct umb_tablegen_check *r, struct umb_err *err)
{
	const size_t nch = t->n_channels;
	for (size_t i = 0; i < n; i++) {
		enum umb_status st = interp_slice(t, k, az_el[2 * i], az_el[2 * i + 1], method, interp);
		if (st)
			return umb_err_set(err, st, "table check: interpolation failed at az %g el %g deg",
					   az_el[2 * i] * 180 / M_PI, az_el[2 * i + 1] * 180 / M_PI);
		for (size_t c = 0; c < nch; c++) {
			double d = fabs(interp[c] - vals[i * vstride + c]);
			if (d > r->max_abs[c] || i == 0) {
				r->max_abs[c] = d;
				r->worst_az_rad[c] = az_el[2 * i];
				r->worst_el_rad[c] = az_el[2 * i + 1];
			}
			r->rms[c] += d * d;
		}
	}
	for (size_t c = 0; c < nch; c++)
		r->rms[c] = sqrt(r->rms[c] / (double)n);
	/* scales over the nodes of the slice */
	for (size_t d = 0; d < umb_table_n_dirs(t); d++) {
		const double *v = umb_table_values_x_const(t, k, d);
		double f2 = 0, t2 = 0;
		for (size_t c = 0; c < nch; c++) {
			if (is_force(t->channels[c].name))
				f2 += v[c] * v[c];
			else if (is_torque(t->channels[c].name))
				t2 += v[c] * v[c];
		}
		for (size_t c = 0; c < nch; c++) {
			double s = is_force(t->channels[c].name) ? sqrt(f2)
				   : is_torque(t->channels[c].name) ? sqrt(t2) : fabs(v[c]);
			r->scale[c] = fmax(r->scale[c], s);
		}
	}
	/* torques: at least max |F| times half the model size, so that the
	 * rounding-level torques of a symmetric body do not read as 100 % errors */
	double fmax_all = 0;
	for (size_t c = 0; c < nch; c++)
		if (is_force(t->channels[c].name))
			fmax_all = fmax(fmax_all, r->scale[c]);
	for (size_t c = 0; c < nch; c++)
		if (is_torque(t->channels[c].name))
			r->scale[c] = fmax(r->scale[c], 0.5 * fmax_all * umb_mesh_size(umb_scene_mesh(scene)));
	return UMB_OK;
}

enum umb_status umb_tablegen_check_slices(const struct umb_scene *scene,
					  const struct umb_surface *surf,
					  const struct umb_tablegen_options *o,
					  const struct umb_table *t, size_t k0, size_t nk,
					  size_t max_samples, enum umb_interp method,
					  struct umb_tablegen_check *res, struct umb_err *err)
{
	const struct umb_table_channel *ch;
	size_t nch, n_az_cells, n_cand, n, ns, nv;
	struct check_job j;
	enum umb_status st = umb_tablegen_check_opts(o, err);
	pthread_t *tid = NULL;
	unsigned nt, started;
	double *interp = NULL, *az_el = NULL;
	struct umb_tablegen_check *r = NULL;
	if (st)
		return st;
	umb_tablegen_channels(o->kind, &ch, &nch);
	if (t->part_count != 1 || !t->prepared)
		return umb_err_set(err, UMB_ERR_INVALID, "table check: need a whole, prepared table");
	if (t->n_channels != nch || nch > UMB_TABLEGEN_CHECK_MAX_CHANNELS)
		return umb_err_set(err, UMB_ERR_INVALID,
				   "table check: the table has %zu channels, kind %s has %zu",
				   t->n_channels, umb_tablegen_kind_str(o->kind), nch);
	if (t->n_el < 2 || t->n_az < 2)
		return umb_err_set(err, UMB_ERR_INVALID,
				   "table check: the grid has no cells (%zu x %zu nodes)", t->n_az, t->n_el);
	ns = umb_tablegen_n_slices(o);
	if (ns > 1 && !umb_tablegen_axes_match(o, t))
		return umb_err_set(err, UMB_ERR_INVALID,
				   "table check: the options' speed-ratio/temperature-ratio nodes are not "
				   "the table's extra axes");
	if (!nk || k0 >= t->n_slices || nk > t->n_slices - k0 || (ns > 1 ? k0 + nk > ns : nk != 1))
		return umb_err_set(err, UMB_ERR_INVALID,
				   "table check: slices %zu..%zu of %zu do not fit the options' %zu flow slices",
				   k0, k0 + nk, t->n_slices, ns);
	n_az_cells = t->az_wrap ? t->n_az : t->n_az - 1;
	n_cand = 3 * n_az_cells * (t->n_el - 1);
	n = max_samples && max_samples < n_cand ? max_samples : n_cand;
	if (!umb_mul3_size(n, ns, nch, &nv) || !umb_mul_size(nv, sizeof(double), &nv))
		return umb_err_set(err, UMB_ERR_NOMEM, "table check: %zu samples x %zu slices is too large",
				   n, ns);

	memset(&j, 0, sizeof j);
	az_el = malloc(2 * n * sizeof *az_el);
	j.vals = malloc(nv);
	interp = malloc(nch * sizeof *interp);
	r = calloc(nk, sizeof *r);
	nt = umb_tablegen_n_threads(o->threads, n);
	tid = calloc(nt, sizeof *tid);
	if (!az_el || !j.vals || !interp || !tid || !r) {
		st = umb_err_set(err, UMB_ERR_NOMEM, "table check: out of memory");
		goto done;
	}
	for (size_t i = 0; i < n; i++) /* evenly spread subset, deterministic */
		check_point(t, n_az_cells, (size_t)((double)i * n_cand / n), &az_el[2 * i],
			    &az_el[2 * i + 1]);
	j.scene = scene;
	j.surf = surf;
	j.o = o;
	j.n = n;
	j.azel = az_el;
	j.ns = ns;
	j.nch = nch;
	atomic_init(&j.next, 0);
	atomic_init(&j.done, 0);
	atomic_init(&j.rays, 0);
	atomic_init(&j.stop, 0);
	pthread_mutex_init(&j.lock, NULL);
	for (started = 0; started < nt; started++)
		if (pthread_create(&tid[started], NULL, check_worker, &j))
			break;
	int cancelled = 0;
	for (;;) {
		size_t dn = atomic_load(&j.done);
		if (dn >= n || atomic_load(&j.stop) || !started)
			break;
		if (o->progress && o->progress(o->progress_user, dn, n)) {
			cancelled = 1;
			atomic_store(&j.stop, 1);
			break;
		}
		struct timespec ts = { 0, 50000000L };
		nanosleep(&ts, NULL);
	}
	for (unsigned i = 0; i < started; i++)
		pthread_join(tid[i], NULL);
	pthread_mutex_destroy(&j.lock);
	if (!started) {
		st = umb_err_set(err, UMB_ERR_BACKEND, "table check: cannot start threads");
		goto done;
	}
	if (j.err.status) {
		st = j.err.status;
		if (err)
			*err = j.err;
		goto done;
	}
	if (cancelled || atomic_load(&j.done) != n) {
		st = umb_err_set(err, UMB_ERR_CANCELLED, "table check: cancelled");
		goto done;
	}
	if (o->progress)
		o->progress(o->progress_user, n, n);

	for (size_t i = 0; i < nk; i++) {
		size_t ko = ns > 1 ? k0 + i : 0; /* the options' slice of table slice k0 + i */
		r[i].n_candidates = n_cand;
		r[i].n_samples = n;
		r[i].n_channels = nch;
		r[i].rays = atomic_load(&j.rays);
		if ((st = check_result(scene, t, k0 + i, n, az_el, j.vals + ko * nch, ns * nch, method,
				       interp, &r[i], err)))
			goto done;
	}
	memcpy(res, r, nk * sizeof *r);
	st = UMB_OK;
done:
	free(tid);
	free(az_el);
	free(j.vals);
	free(interp);
	free(r);
	return st;
}

enum umb_status umb_tablegen_check(const struct umb_scene *scene, const struct umb_surface *surf,
				   const struct umb_tablegen_options *o, const struct umb_table *t,
				   size_t max_samples, enum umb_interp method,
				   struct umb_tablegen_check *res, struct umb_err *err)
{
	if (t->n_x)
		return umb_err_set(err, UMB_ERR_INVALID,
				   "table check: the table has the extra axis '%s' (use "
				   "umb_tablegen_check_slices)", t->x[0].name);
	return umb_tablegen_check_slices(scene, surf, o, t, 0, 1, max_samples, method, res, err);
}
