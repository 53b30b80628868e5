/* umbra mc SCENARIO.ini --runs N --seed S -o DIR [--resume] [--jobs J]: a Monte Carlo
 * campaign.  Case i runs `umbra sim` with the scenario seed umb_mc_case_seed(S, i) and
 * the [dispersion] draws of that seed (umbra/montecarlo.h), in its own process (a
 * crash or divergence marks the case failed, with its seed and reason, and the
 * campaign goes on).  Cases are shared among --jobs local workers and, under mpirun,
 * among the ranks (case i on rank i mod size); every case writes its record
 * DIR/cases/NNNNNN.case atomically, the summary is computed from the records in case
 * order, so it is the same for any number of workers or ranks and after --resume. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <glib.h>
#include <glib/gstdio.h>

#include "umbra/cnum.h"
#include "umbra/montecarlo.h"
#include "umbra/stats.h"
#include "analyze.h"
#include "csv_read.h"
#include "json.h"
#include "scenario.h"
#include "tool.h"
#include "umbra-config.h"

#if UMBRA_HAVE_MPI
#include <mpi.h>
#endif

#define CMD "mc"
#define MAX_RUNS 1000000
#define MAX_JOBS 256

/* Per-case metrics from umbra analyze (analyze.h); NaN when a case has no such data. */
enum { M_APE_MAX, M_APE_P95, M_RPE_MAX, M_AKE_MAX, M_SETTLE, M_APE_FINAL, M_RATE_MAX, M_RATE_FINAL, M_WHEEL, N_METRICS };
static const struct {
	const char *name, *unit;
} metrics[N_METRICS] = {
	{ "ape_max_rad", "rad" }, { "ape_p95_rad", "rad" }, { "rpe_max_rad", "rad" }, { "ake_max_rad", "rad" },
	{ "settling_s", "s" }, { "ape_final_rad", "rad" }, { "rate_max_rad_s", "rad/s" },
	{ "rate_final_rad_s", "rad/s" }, { "wheel_max_abs_Nms", "N m s" },
};

/* One dispersed element: dispersion k of the scenario, element e of its key. */
struct element {
	size_t k;
	uint32_t e;
	double centre;
};

struct campaign {
	const char *scenario;
	struct scenario sc;
	struct scenario_dispersion *disp;
	size_t n_disp;
	struct element *el;   /* all dispersed elements in order */
	size_t n_el;
	size_t *el_of;        /* first element of dispersion k; n_el_of[k] elements */
	size_t *n_el_of;
	char **sets;          /* --set of the campaign, passed on to every case */
	char *duration;
	char *dir, *cases_dir;
	char *csv_name;       /* the CSV umbra sim writes for the (first) spacecraft */
	uint64_t seed;
	long runs;
	int ranks;            /* MPI ranks (1 without mpirun) */
	long jobs;
	struct analyze_opts ao;
};

/* The result of one case, as its record file holds it. */
struct record {
	long index;
	uint32_t seed;
	int ok;
	char reason[256];
	double *values;       /* n_el dispersed values */
	double m[N_METRICS];
};

static char *case_path(const struct campaign *c, long i, const char *ext)
{
	char name[64];
	snprintf(name, sizeof name, "%06ld%s", i, ext);
	return g_build_filename(c->cases_dir, name, NULL);
}

/* The dispersed value of element j of case seed s. */
static double dispersed(const struct campaign *c, size_t j, uint32_t s)
{
	const struct element *el = &c->el[j];
	const struct scenario_dispersion *d = &c->disp[el->k];
	return el->centre + d->spread * umb_mc_draw(s, (uint32_t)el->k, el->e, d->uniform);
}

/* The argv of `umbra sim` for case i (g_strfreev). */
static char **case_argv(const struct campaign *c, long i, uint32_t s, const char *exe)
{
	GPtrArray *a = g_ptr_array_new();
	char num[UMB_FMT_G17_LEN], *out = case_path(c, i, "");
	g_ptr_array_add(a, g_strdup(exe));
	g_ptr_array_add(a, g_strdup("sim"));
	g_ptr_array_add(a, g_strdup(c->scenario));
	g_ptr_array_add(a, g_strdup("--quiet"));
	g_ptr_array_add(a, g_strdup("-o"));
	g_ptr_array_add(a, out);
	if (c->duration) {
		g_ptr_array_add(a, g_strdup("--duration"));
		g_ptr_array_add(a, g_strdup(c->duration));
	}
	for (int k = 0; c->sets && c->sets[k]; k++) {
		g_ptr_array_add(a, g_strdup("--set"));
		g_ptr_array_add(a, g_strdup(c->sets[k]));
	}
	g_ptr_array_add(a, g_strdup("--set"));
	g_ptr_array_add(a, g_strdup_printf("simulation.seed=%u", s));
	for (size_t k = 0; k < c->n_disp; k++) {
		GString *v = g_string_new("");
		for (size_t j = c->el_of[k]; j < c->el_of[k] + c->n_el_of[k]; j++)
			g_string_append_printf(v, "%s%s", j > c->el_of[k] ? "," : "", umb_fmt_g17(num, dispersed(c, j, s)));
		g_ptr_array_add(a, g_strdup("--set"));
		g_ptr_array_add(a, g_strdup_printf("%s.%s=%s", c->disp[k].group, c->disp[k].key, v->str));
		g_string_free(v, TRUE);
	}
	g_ptr_array_add(a, NULL);
	return (char **)g_ptr_array_free(a, FALSE);
}

/* Start case i: `umbra sim` with stdout and stderr into DIR/cases/NNNNNN.log.
 * Returns the pid, or -1 with err filled. */
static pid_t start_case(const struct campaign *c, long i, const char *exe, struct umb_err *err)
{
	uint32_t s = umb_mc_case_seed(c->seed, (uint64_t)i);
	char **argv = case_argv(c, i, s, exe), *log = case_path(c, i, ".log");
	int fd = open(log, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
	pid_t pid = -1;
	if (fd < 0) {
		umb_err_set(err, UMB_ERR_IO, "%s: cannot write: %s", log, g_strerror(errno));
		goto out;
	}
	pid = fork();
	if (pid == 0) {
		dup2(fd, 1);
		dup2(fd, 2);
		signal(SIGINT, SIG_DFL);
		signal(SIGTERM, SIG_DFL);
		execv(exe, argv);
		_exit(127);
	}
	if (pid < 0)
		umb_err_set(err, UMB_ERR_IO, "case %ld: fork: %s", i, g_strerror(errno));
	close(fd);
out:
	g_strfreev(argv);
	g_free(log);
	return pid;
}

/* The last non-empty line of the case's log, without "umbra sim: ", as the reason. */
static void failure_reason(const struct campaign *c, long i, int status, char *buf, size_t n)
{
	char *log = case_path(c, i, ".log"), *text = NULL, **lines, *last = NULL;
	if (WIFSIGNALED(status))
		snprintf(buf, n, "umbra sim ended on signal %d", WTERMSIG(status));
	else
		snprintf(buf, n, "umbra sim exit %d", WEXITSTATUS(status));
	if (g_file_get_contents(log, &text, NULL, NULL)) {
		lines = g_strsplit(text, "\n", -1);
		for (int k = 0; lines[k]; k++)
			if (*g_strstrip(lines[k]))
				last = lines[k];
		if (last && !WIFSIGNALED(status)) {
			const char *p = g_str_has_prefix(last, "umbra sim: ") ? last + 11 : last;
			snprintf(buf, n, "%s", p);
			for (char *q = buf; *q; q++)
				if (*q == '\t' || *q == '\r')
					*q = ' ';
		}
		g_strfreev(lines);
		g_free(text);
	}
	g_free(log);
}

/* Metrics of a finished case from its CSV (umbra analyze); 0, or -1 with reason. */
static int case_metrics(const struct campaign *c, long i, struct record *r)
{
	char *dir = case_path(c, i, ""), *csvp = g_build_filename(dir, c->csv_name, NULL);
	struct csv csv;
	struct analyze_result a;
	int rc = -1;
	for (int m = 0; m < N_METRICS; m++)
		r->m[m] = NAN;
	memset(&a, 0, sizeof a);
	/* csv_read/analyze_csv print their error; the record keeps a short reason */
	if (csv_read(csvp, &csv, CMD)) {
		snprintf(r->reason, sizeof r->reason, "cannot read %s", c->csv_name);
		goto out;
	}
	if (analyze_csv(&csv, csvp, &c->ao, &a, CMD)) {
		snprintf(r->reason, sizeof r->reason, "cannot analyse %s", c->csv_name);
		csv_free(&csv);
		goto out;
	}
	if (a.has_att) {
		r->m[M_APE_MAX] = a.ape.axis[3].max;
		r->m[M_APE_P95] = a.ape.axis[3].p95;
		r->m[M_RPE_MAX] = a.rpe.axis[3].max;
		r->m[M_SETTLE] = a.settle_s;
		r->m[M_APE_FINAL] = a.ape_final_rad;
	}
	if (a.has_ake)
		r->m[M_AKE_MAX] = a.ake.axis[3].max;
	if (a.has_rate) {
		r->m[M_RATE_MAX] = a.rate_max_rad_s;
		r->m[M_RATE_FINAL] = a.rate_final_rad_s;
	}
	if (a.n_wheels)
		r->m[M_WHEEL] = a.wheel_max_abs_all_Nms;
	rc = 0;
	analyze_free(&a);
	csv_free(&csv);
out:
	g_free(csvp);
	g_free(dir);
	return rc;
}

/* The record file: one "name value" per line, C-locale numbers (%.17g). */
static int write_record(const struct campaign *c, const struct record *r, struct umb_err *err)
{
	GString *s = g_string_new("");
	char num[UMB_FMT_G17_LEN], *path = case_path(c, r->index, ".case");
	int rc;
	g_string_append_printf(s, "case %ld\nseed %u\nstatus %s\nreason %s\n", r->index, r->seed, r->ok ? "ok" : "failed",
			       r->reason);
	for (size_t j = 0; j < c->n_el; j++)
		g_string_append_printf(s, "value %zu %s\n", j, umb_fmt_g17(num, umb_plus_zero(r->values[j])));
	for (int m = 0; m < N_METRICS; m++)
		g_string_append_printf(s, "metric %s %s\n", metrics[m].name, umb_fmt_g17(num, umb_plus_zero(r->m[m])));
	rc = tool_write_atomic(path, s->str, s->len, err);
	g_string_free(s, TRUE);
	g_free(path);
	return rc;
}

/* Read the record of case i: 1 read, 0 absent, -1 damaged (err filled). */
static int read_record(const struct campaign *c, long i, struct record *r, struct umb_err *err)
{
	char *path = case_path(c, i, ".case"), *text = NULL, **lines;
	int rc = 1, have = 0;
	if (!g_file_get_contents(path, &text, NULL, NULL)) {
		g_free(path);
		return 0;
	}
	memset(r->reason, 0, sizeof r->reason);
	for (int m = 0; m < N_METRICS; m++)
		r->m[m] = NAN;
	lines = g_strsplit(text, "\n", -1);
	for (int l = 0; lines[l] && rc > 0; l++) {
		char *ln = lines[l], *sp = strchr(ln, ' '), *end;
		if (!*ln)
			continue;
		if (!sp) {
			rc = -1;
			break;
		}
		*sp++ = '\0';
		if (!strcmp(ln, "case"))
			have |= (strtol(sp, &end, 10) == i) ? 1 : 0;
		else if (!strcmp(ln, "seed"))
			r->seed = (uint32_t)strtoul(sp, &end, 10), have |= 2;
		else if (!strcmp(ln, "status"))
			r->ok = !strcmp(sp, "ok"), have |= 4;
		else if (!strcmp(ln, "reason"))
			g_strlcpy(r->reason, sp, sizeof r->reason);
		else if (!strcmp(ln, "value")) {
			unsigned long j = strtoul(sp, &end, 10);
			if (j >= c->n_el || *end != ' ')
				rc = -1;
			else
				r->values[j] = umb_strtod_c(end + 1, NULL);
		} else if (!strcmp(ln, "metric")) {
			char *sp2 = strchr(sp, ' ');
			if (!sp2) {
				rc = -1;
				continue;
			}
			*sp2++ = '\0';
			for (int m = 0; m < N_METRICS; m++)
				if (!strcmp(sp, metrics[m].name))
					r->m[m] = umb_strtod_c(sp2, NULL);
		}
	}
	if (rc > 0 && have != 7)
		rc = -1;
	if (rc < 0)
		umb_err_set(err, UMB_ERR_PARSE, "%s: damaged case record (remove it to run the case again)", path);
	r->index = i;
	g_strfreev(lines);
	g_free(text);
	g_free(path);
	return rc;
}

/* Finish case i (its process ended with status): metrics, record. */
static int finish_case(const struct campaign *c, long i, int status, struct umb_err *err)
{
	struct record r;
	int rc;
	memset(&r, 0, sizeof r);
	r.index = i;
	r.seed = umb_mc_case_seed(c->seed, (uint64_t)i);
	r.values = g_new(double, c->n_el ? c->n_el : 1);
	for (size_t j = 0; j < c->n_el; j++)
		r.values[j] = dispersed(c, j, r.seed);
	for (int m = 0; m < N_METRICS; m++)
		r.m[m] = NAN;
	if (WIFEXITED(status) && WEXITSTATUS(status) == 0)
		r.ok = case_metrics(c, i, &r) == 0;
	else
		failure_reason(c, i, status, r.reason, sizeof r.reason);
	rc = write_record(c, &r, err);
	g_free(r.values);
	return rc;
}

/* The campaign's identity (DIR/campaign.json); --resume refuses a folder of another. */
static char *campaign_text(const struct campaign *c)
{
	char *buf = NULL;
	size_t len = 0;
	FILE *f = open_memstream(&buf, &len);
	struct json j;
	json_init(&j, f, 1);
	json_begin_object(&j);
	json_kv_string(&j, "scenario", c->scenario);
	json_kv_string(&j, "config_sha256", c->sc.hash);
	json_kv_int(&j, "runs", c->runs);
	json_kv_int(&j, "seed", (long long)c->seed);
	json_kv_double(&j, "window_s", c->ao.window_s);
	json_kv_double(&j, "settle_bound_rad", c->ao.settle_rad);
	json_key(&j, "set");
	json_begin_array(&j);
	for (int k = 0; c->sets && c->sets[k]; k++)
		json_string(&j, c->sets[k]);
	json_end_array(&j);
	json_kv_string(&j, "duration", c->duration ? c->duration : "");
	json_end_object(&j);
	json_finish(&j);
	fclose(f);
	return buf;
}

/* Column name of dispersed element j: "group.key", "group.key.E" (1-based) for lists. */
static char *element_name(const struct campaign *c, size_t j)
{
	const struct scenario_dispersion *d = &c->disp[c->el[j].k];
	if (c->n_el_of[c->el[j].k] == 1)
		return g_strdup_printf("%s.%s", d->group, d->key);
	return g_strdup_printf("%s.%s.%u", d->group, d->key, c->el[j].e + 1);
}

static void summary_json_stats(struct json *j, const struct umb_stats *st, const struct record *recs,
			       const long *idx)
{
	json_kv_int(j, "cases", (long long)st->n);
	json_kv_double(j, "mean", st->mean);
	json_kv_double(j, "std", st->std);
	json_kv_double(j, "min", st->min);
	json_kv_double(j, "p50", st->p50);
	json_kv_double(j, "p95", st->p95);
	json_kv_double(j, "p99_73", st->p99_73);
	json_kv_double(j, "max", st->max);
	if (st->n) {
		json_kv_int(j, "worst_case", idx[st->i_max]);
		json_kv_int(j, "worst_seed", recs[idx[st->i_max]].seed);
	}
}

/* cases.csv, summary.csv, summary.json and the histograms from all records (case order). */
static int write_summary(const struct campaign *c, struct record *recs, int quiet, struct umb_err *err)
{
	GString *cs = g_string_new("# umbra mc " UMBRA_VERSION "\ncase,seed,status");
	GString *ss = g_string_new("# umbra mc " UMBRA_VERSION ": ensemble statistics of the per-case metrics\n"
				   "metric,unit,cases,mean,std,min,p50,p95,p99_73,max,worst_case,worst_seed\n");
	char num[UMB_FMT_G17_LEN], *path;
	double *v = g_new(double, (size_t)c->runs), *work = g_new(double, (size_t)c->runs);
	long *idx = g_new(long, (size_t)c->runs), n_ok = 0, n_failed = 0;
	struct umb_stats st[N_METRICS];
	long worst[N_METRICS];
	int rc = -1;
	char *buf = NULL;
	size_t len = 0;
	FILE *f;
	struct json j;

	for (size_t e = 0; e < c->n_el; e++) {
		char *name = element_name(c, e);
		g_string_append_printf(cs, ",%s", name);
		g_free(name);
	}
	for (int m = 0; m < N_METRICS; m++)
		g_string_append_printf(cs, ",%s", metrics[m].name);
	g_string_append_c(cs, '\n');
	for (long i = 0; i < c->runs; i++) {
		const struct record *r = &recs[i];
		n_ok += r->ok;
		n_failed += !r->ok;
		g_string_append_printf(cs, "%ld,%u,%s", i, r->seed, r->ok ? "ok" : "failed");
		for (size_t e = 0; e < c->n_el; e++)
			g_string_append_printf(cs, ",%s", umb_fmt_g17(num, umb_plus_zero(r->values[e])));
		for (int m = 0; m < N_METRICS; m++)
			g_string_append_printf(cs, ",%s", umb_fmt_g17(num, umb_plus_zero(r->m[m])));
		g_string_append_c(cs, '\n');
	}
	for (int m = 0; m < N_METRICS; m++) {
		size_t n = 0;
		for (long i = 0; i < c->runs; i++)
			if (recs[i].ok && isfinite(recs[i].m[m])) {
				idx[n] = i;
				v[n++] = recs[i].m[m];
			}
		umb_stats_compute(v, n, 1, work, &st[m]);
		if (!st[m].n)
			continue;
		worst[m] = idx[st[m].i_max];
		g_string_append_printf(ss, "%s,%s,%zu", metrics[m].name, metrics[m].unit, st[m].n);
		const double q[] = { st[m].mean, st[m].std, st[m].min, st[m].p50, st[m].p95, st[m].p99_73, st[m].max };
		for (size_t k = 0; k < G_N_ELEMENTS(q); k++)
			g_string_append_printf(ss, ",%s", umb_fmt_g17(num, umb_plus_zero(q[k])));
		g_string_append_printf(ss, ",%ld,%u\n", idx[st[m].i_max], recs[idx[st[m].i_max]].seed);
	}

	f = open_memstream(&buf, &len);
	json_init(&j, f, 1);
	json_begin_object(&j);
	json_kv_string(&j, "scenario", c->scenario);
	json_kv_string(&j, "config_sha256", c->sc.hash);
	json_kv_int(&j, "runs", c->runs);
	json_kv_int(&j, "seed", (long long)c->seed);
	json_kv_int(&j, "ok", n_ok);
	json_kv_int(&j, "failed", n_failed);
	json_kv_string(&j, "statistics",
		       "ensemble (ECSS-E-ST-60-10C 4.2.3): statistics of each case's metric over the cases that finished; "
		       "p95 and p99_73 are the levels 95 % and 99.73 % of the cases stay below; std is the sample one");
	json_key(&j, "failed_cases");
	json_begin_array(&j);
	for (long i = 0; i < c->runs; i++)
		if (!recs[i].ok) {
			json_begin_object(&j);
			json_kv_int(&j, "case", i);
			json_kv_int(&j, "seed", recs[i].seed);
			json_kv_string(&j, "reason", recs[i].reason);
			json_end_object(&j);
		}
	json_end_array(&j);
	json_key(&j, "dispersions");
	json_begin_array(&j);
	for (size_t k = 0; k < c->n_disp; k++) {
		const struct scenario_dispersion *d = &c->disp[k];
		char *key = g_strdup_printf("%s.%s", d->group, d->key);
		json_begin_object(&j);
		json_kv_string(&j, "key", key);
		json_kv_string(&j, "distribution", d->uniform ? "uniform" : "normal");
		json_key(&j, "centre");
		json_begin_array(&j);
		for (size_t e = c->el_of[k]; e < c->el_of[k] + c->n_el_of[k]; e++)
			json_double(&j, c->el[e].centre);
		json_end_array(&j);
		json_kv_double(&j, "spread", d->spread);
		json_end_object(&j);
		g_free(key);
	}
	json_end_array(&j);
	json_key(&j, "metrics");
	json_begin_array(&j);
	for (int m = 0; m < N_METRICS; m++) {
		if (!st[m].n)
			continue;
		size_t n = 0;
		for (long i = 0; i < c->runs; i++)
			if (recs[i].ok && isfinite(recs[i].m[m]))
				idx[n++] = i;
		json_begin_object(&j);
		json_kv_string(&j, "metric", metrics[m].name);
		json_kv_string(&j, "unit", metrics[m].unit);
		summary_json_stats(&j, &st[m], recs, idx);
		json_end_object(&j);
	}
	json_end_array(&j);
	json_end_object(&j);
	json_finish(&j);
	fclose(f);

	path = g_build_filename(c->dir, "cases.csv", NULL);
	if (tool_write_atomic(path, cs->str, cs->len, err))
		goto out;
	g_free(path);
	path = g_build_filename(c->dir, "summary.csv", NULL);
	if (tool_write_atomic(path, ss->str, ss->len, err))
		goto out;
	g_free(path);
	path = g_build_filename(c->dir, "summary.json", NULL);
	if (tool_write_atomic(path, buf, len, err))
		goto out;
	g_free(path);
	path = NULL;

	/* histograms of the metrics (the plot module; none without cairo) */
	{
		struct umb_err e2 = { 0 };
		typedef int (*hist_fn)(const char *const *, const char *const *, const char *const *,
				       const double *const *, const size_t *, size_t, struct umb_err *);
		hist_fn hist = (hist_fn)tool_module_symbol("umbra-plot", "plot_histograms", &e2);
		char *paths[N_METRICS], *titles[N_METRICS], *xls[N_METRICS];
		double *vals[N_METRICS];
		size_t counts[N_METRICS], nh = 0;
		for (int m = 0; hist && m < N_METRICS; m++) {
			size_t n = 0;
			if (!st[m].n)
				continue;
			vals[nh] = g_new(double, (size_t)c->runs);
			for (long i = 0; i < c->runs; i++)
				if (recs[i].ok && isfinite(recs[i].m[m]))
					vals[nh][n++] = recs[i].m[m];
			char *name = g_strdup_printf("histogram-%s.png", metrics[m].name);
			paths[nh] = g_build_filename(c->dir, name, NULL);
			g_free(name);
			titles[nh] = g_strdup_printf("%s: %zu cases", metrics[m].name, n);
			xls[nh] = g_strdup_printf("%s [%s]", metrics[m].name, metrics[m].unit);
			counts[nh++] = n;
		}
		int hr = hist ? hist((const char *const *)paths, (const char *const *)titles, (const char *const *)xls,
				     (const double *const *)vals, counts, nh, err) : 1;
		for (size_t k = 0; k < nh; k++) {
			g_free(paths[k]);
			g_free(titles[k]);
			g_free(xls[k]);
			g_free(vals[k]);
		}
		if (hr == -1)
			goto out;
		if (hr == 1 && !quiet)
			fprintf(stderr, "umbra mc: no histograms (%s)\n", hist ? "built without cairo" : e2.msg);
	}
	rc = 0;
	if (!quiet) {
		fprintf(stderr, "umbra mc: %ld cases on %d MPI rank%s x %ld job%s, %ld ok, %ld failed; %s/summary.json\n",
			c->runs, c->ranks, c->ranks > 1 ? "s" : "", c->jobs, c->jobs > 1 ? "s" : "", n_ok, n_failed, c->dir);
		for (int m = 0; m < N_METRICS; m++)
			if (st[m].n)
				fprintf(stderr, "  %-18s mean %.6g  std %.6g  p95 %.6g  max %.6g %s (case %ld, seed %u)\n",
					metrics[m].name, st[m].mean, st[m].std, st[m].p95, st[m].max, metrics[m].unit,
					worst[m], recs[worst[m]].seed);
	}
out:
	g_free(path);
	free(buf);
	g_string_free(cs, TRUE);
	g_string_free(ss, TRUE);
	g_free(v);
	g_free(work);
	g_free(idx);
	return rc;
}

/* The centres of the dispersed elements: MEAN, else the scenario's own values. */
static int build_elements(struct campaign *c)
{
	size_t cap = 0;
	c->el_of = g_new0(size_t, c->n_disp + 1);
	c->n_el_of = g_new0(size_t, c->n_disp + 1);
	for (size_t k = 0; k < c->n_disp; k++) {
		const struct scenario_dispersion *d = &c->disp[k];
		const char *sp = strchr(d->group, ' ');
		char *base = sp ? g_strndup(d->group, (gsize)(sp - d->group)) : g_strdup(d->group);
		double nominal[64];
		size_t n = scenario_doubles(&c->sc, base, sp ? sp + 1 : "", d->key, nominal, 64);
		g_free(base);
		if (n == 0 && !d->has_mean) {
			tool_fail(CMD, "%s: [dispersion] %s.%s: the key has no value to disperse about: give MEAN", c->scenario,
				  d->group, d->key);
			return -1;
		}
		if (n == 0)
			n = 1;
		c->el_of[k] = c->n_el;
		c->n_el_of[k] = n;
		for (size_t e = 0; e < n; e++) {
			if (c->n_el == cap) {
				cap = cap ? 2 * cap : 16;
				c->el = g_renew(struct element, c->el, cap);
			}
			c->el[c->n_el].k = k;
			c->el[c->n_el].e = (uint32_t)e;
			c->el[c->n_el].centre = d->has_mean ? d->mean : nominal[e];
			c->n_el++;
		}
	}
	return 0;
}

static int parse_long(const char *opt, const char *text, long lo, long hi, long *out)
{
	char *end;
	errno = 0;
	long long v = strtoll(text, &end, 10);
	if (end == text || *end || errno || v < lo || v > hi)
		return tool_fail(CMD, "%s '%s': expected a whole number %ld .. %ld", opt, text, lo, hi);
	*out = (long)v;
	return 0;
}

/* Run the cases of this rank (i mod size == rank) not yet recorded, at most jobs at a
 * time.  Returns 0, TOOL_EXIT_INTERRUPTED, or TOOL_EXIT_USAGE after an I/O error. */
static int run_cases(const struct campaign *c, int rank, int size, long jobs, int quiet, int catch_signals)
{
	char *exe_dir = tool_exe_dir(), *exe = g_build_filename(exe_dir, "umbra", NULL);
	pid_t *pid = g_new0(pid_t, (size_t)jobs);
	long *which = g_new0(long, (size_t)jobs), running = 0, next = rank, done = 0, todo = 0;
	struct umb_err err = { 0 };
	struct tool_progress prog;
	int rc = 0, stop = 0;

	for (long i = rank; i < c->runs; i += size) {
		char *p = case_path(c, i, ".case");
		todo += !g_file_test(p, G_FILE_TEST_EXISTS);
		g_free(p);
	}
	tool_progress_start(&prog, "mc", (double)todo, quiet || size > 1);
	while (running > 0 || (!stop && next < c->runs)) {
		/* fill the free workers */
		while (!stop && running < jobs && next < c->runs) {
			long i = next;
			char *p = case_path(c, i, ".case");
			int have = g_file_test(p, G_FILE_TEST_EXISTS);
			g_free(p);
			next += size;
			if (have)
				continue; /* --resume: finished before */
			long w = 0;
			while (pid[w] > 0)
				w++;
			if ((pid[w] = start_case(c, i, exe, &err)) < 0) {
				pid[w] = 0;
				tool_fail_err(CMD, &err);
				rc = TOOL_EXIT_USAGE;
				stop = 1;
				break;
			}
			which[w] = i;
			running++;
		}
		if (running == 0)
			break;
		int status;
		pid_t got = waitpid(-1, &status, 0);
		if (got < 0) {
			if (errno == EINTR) {
				if (catch_signals && tool_interrupted() && !stop) {
					stop = 1;
					for (long w = 0; w < jobs; w++)
						if (pid[w] > 0)
							kill(pid[w], SIGTERM);
				}
				continue;
			}
			break;
		}
		for (long w = 0; w < jobs; w++)
			if (pid[w] == got) {
				pid[w] = 0;
				running--;
				/* an interrupted case is not finished: --resume runs it again */
				int interrupted = stop && ((WIFEXITED(status) && WEXITSTATUS(status) == TOOL_EXIT_INTERRUPTED) ||
							   (WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM));
				if (!interrupted && finish_case(c, which[w], status, &err)) {
					tool_fail_err(CMD, &err);
					rc = TOOL_EXIT_USAGE;
					stop = 1;
				}
				done++;
				tool_progress_update(&prog, (double)done);
			}
		if (catch_signals && tool_interrupted() && !stop) {
			stop = 1;
			for (long w = 0; w < jobs; w++)
				if (pid[w] > 0)
					kill(pid[w], SIGTERM);
		}
	}
	tool_progress_end(&prog);
	if (!rc && stop)
		rc = TOOL_EXIT_INTERRUPTED;
	g_free(pid);
	g_free(which);
	g_free(exe);
	g_free(exe_dir);
	return rc;
}

static int mc_main(int argc, char **argv, int rank, int size)
{
	char *runs = NULL, *seed = NULL, *outdir = NULL, *jobs_text = NULL, *window = NULL, *settle = NULL, **sets = NULL;
	char *duration = NULL;
	gboolean resume = FALSE, quiet = FALSE;
	GOptionEntry entries[] = {
		{ "runs", 'n', 0, G_OPTION_ARG_STRING, &runs, "Number of cases (1 .. 1000000)", "N" },
		{ "seed", 0, 0, G_OPTION_ARG_STRING, &seed, "Master seed (0 .. 2^53-1, default 1): case i runs with seed f(S, i)", "S" },
		{ "output", 'o', 0, G_OPTION_ARG_FILENAME, &outdir, "Campaign folder (created; shared by all MPI ranks)", "DIR" },
		{ "resume", 0, 0, G_OPTION_ARG_NONE, &resume, "Continue the campaign in DIR: skip the cases already recorded", NULL },
		{ "jobs", 'j', 0, G_OPTION_ARG_STRING, &jobs_text, "Cases run at the same time by this process (1 .. 256, default 1)", "J" },
		{ "duration", 0, 0, G_OPTION_ARG_STRING, &duration, "Override [simulation] duration_s of every case (s)", "S" },
		{ "set", 0, 0, G_OPTION_ARG_STRING_ARRAY, &sets, "Override a key of every case: group.key=value (repeatable)", "G.K=V" },
		{ "window", 0, 0, G_OPTION_ARG_STRING, &window, "RPE window of the per-case analysis (s, default 10)", "S" },
		{ "settle-deg", 0, 0, G_OPTION_ARG_STRING, &settle, "Settling bound of the per-case analysis (deg, default 0.1)", "DEG" },
		{ "quiet", 'q', 0, G_OPTION_ARG_NONE, &quiet, "No progress bar or summary on stderr", NULL },
		{ NULL },
	};
	GOptionContext *ctx = g_option_context_new("SCENARIO.ini --runs N -o DIR - Monte Carlo campaign of umbra sim");
	GError *gerr = NULL;
	struct campaign c;
	struct umb_err err = { 0 };
	struct record *recs = NULL;
	long n_runs = 0, jobs = 1, made_dir = 0;
	int rc = TOOL_EXIT_USAGE;

	memset(&c, 0, sizeof c);
	c.ao.window_s = 10;
	c.ao.settle_rad = 0.1 * G_PI / 180;
	c.ao.from_s = -INFINITY;
	c.ao.target_optional = 1;
	c.seed = 1;
	tool_options_add(ctx, entries);
	g_option_context_set_description(ctx,
		"Dispersions come from the scenario's [dispersion] group: GROUP.KEY = normal|uniform,\n"
		"[MEAN,] SPREAD (docs/scenario.md). Case i (0-based) runs umbra sim with [simulation] seed\n"
		"umb_mc_case_seed(S, i) and its own draws, in its own process (DIR/cases/NNNNNN/, log\n"
		"NNNNNN.log, record NNNNNN.case); a case that fails or diverges is recorded with its seed and\n"
		"reason and the campaign goes on. Under mpirun the ranks share the cases (i mod ranks); the\n"
		"results do not depend on --jobs or the number of ranks. Each case is analysed as umbra\n"
		"analyze does (APE/RPE/AKE angle, settling, rate, wheel momentum); DIR/cases.csv lists the\n"
		"cases, DIR/summary.csv and DIR/summary.json the ensemble statistics of each metric (mean,\n"
		"sample std, min, p50, p95, p99.73, max, worst case and its seed), DIR/histogram-METRIC.png\n"
		"their histograms (with cairo). SIGINT/SIGTERM: the running cases stop, the recorded ones\n"
		"are kept, no summary; --resume continues.\n"
		"Units: as the metric names say (_rad, _s, _rad_s, _Nms); --seed a whole number.\n"
		"Exit status: 0 all cases ok, 1 some cases failed (listed in summary.json), 2 bad input\n"
		"(scenario, [dispersion] naming group and key, options; nothing written), 130 interrupted.\n"
		"Example: umbra mc data/scenarios/nanosat-detumble.ini --runs 100 --seed 7 --duration 60 -j 2 -o out/mc");
	if (!g_option_context_parse(ctx, &argc, &argv, &gerr)) {
		tool_fail(CMD, "%s", gerr->message);
		g_error_free(gerr);
		goto out;
	}
	if (argc != 2 || !runs || !outdir) {
		tool_fail(CMD, "expected SCENARIO.ini, --runs N and -o DIR (see --help)");
		goto out;
	}
	if (parse_long("--runs", runs, 1, MAX_RUNS, &n_runs) || (jobs_text && parse_long("--jobs", jobs_text, 1, MAX_JOBS, &jobs)))
		goto out;
	if (seed) {
		char *end;
		errno = 0;
		unsigned long long v = strtoull(seed, &end, 10);
		if (end == seed || *end || errno || *seed == '-' || v > 9007199254740991ull) {
			tool_fail(CMD, "--seed '%s': expected a whole number 0 .. 2^53-1", seed);
			goto out;
		}
		c.seed = v;
	}
	if (window) {
		double d;
		if (tool_parse_number(window, &d) || !(d > 0)) {
			tool_fail(CMD, "--window '%s': expected a finite positive number of seconds", window);
			goto out;
		}
		c.ao.window_s = d;
	}
	if (settle) {
		double d;
		if (tool_parse_number(settle, &d) || !(d > 0)) {
			tool_fail(CMD, "--settle-deg '%s': expected a finite positive number", settle);
			goto out;
		}
		c.ao.settle_rad = d * G_PI / 180;
	}
	c.runs = n_runs;
	c.ranks = size;
	c.jobs = jobs;
	c.scenario = argv[1];
	c.sets = sets;
	c.duration = duration;
	{
		GPtrArray *ov = g_ptr_array_new_with_free_func(g_free);
		for (int k = 0; sets && sets[k]; k++)
			g_ptr_array_add(ov, g_strdup(sets[k]));
		if (duration) {
			double d;
			if (tool_parse_number(duration, &d) || !(d > 0)) {
				g_ptr_array_free(ov, TRUE);
				tool_fail(CMD, "--duration '%s': must be a finite positive number of seconds", duration);
				goto out;
			}
			g_ptr_array_add(ov, g_strconcat("simulation.duration_s=", duration, NULL));
		}
		g_ptr_array_add(ov, NULL);
		enum umb_status st = scenario_load(argv[1], (char *const *)ov->pdata, &c.sc, &err);
		g_ptr_array_free(ov, TRUE);
		if (st) {
			tool_fail_err(CMD, &err);
			goto out;
		}
	}
	c.disp = scenario_dispersions(&c.sc, &c.n_disp);
	if (build_elements(&c))
		goto out;
	{
		char *file = scenario_string(&c.sc, "output", "", "file");
		if (c.sc.names[0] && c.sc.names[1]) {
			char *dot = strrchr(file, '.');
			c.csv_name = dot ? g_strdup_printf("%.*s-%s%s", (int)(dot - file), file, c.sc.names[0], dot)
					 : g_strdup_printf("%s-%s", file, c.sc.names[0]);
			g_free(file);
		} else {
			c.csv_name = file;
		}
	}
	c.dir = g_strdup(outdir);
	c.cases_dir = g_build_filename(outdir, "cases", NULL);

	/* the campaign folder: new, or the same campaign with --resume (rank 0 decides) */
	int bad = 0;
	if (rank == 0) {
		char *cj = g_build_filename(outdir, "campaign.json", NULL), *text = campaign_text(&c), *old = NULL;
		int exists = g_file_get_contents(cj, &old, NULL, NULL);
		if (exists && !resume)
			bad = tool_fail(CMD, "%s holds a campaign already: --resume continues it, or choose another folder", outdir);
		else if (exists && strcmp(old, text))
			bad = tool_fail(CMD, "%s: --resume: the campaign there differs (scenario, runs, seed, --set, --duration, "
				       "--window or --settle-deg; see %s)", outdir, cj);
		else if (!exists && resume)
			bad = tool_fail(CMD, "%s: --resume: no campaign there (no campaign.json)", outdir);
		if (!bad) {
			made_dir = !g_file_test(outdir, G_FILE_TEST_EXISTS);
			if (g_mkdir_with_parents(c.cases_dir, 0777))
				bad = tool_fail(CMD, "%s: cannot create the folder: %s", c.cases_dir, g_strerror(errno));
			else if (!exists && tool_write_atomic(cj, text, strlen(text), &err))
				bad = tool_fail_err(CMD, &err);
		}
		g_free(cj);
		g_free(old);
		free(text);
	}
#if UMBRA_HAVE_MPI
	if (size > 1)
		MPI_Bcast(&bad, 1, MPI_INT, 0, MPI_COMM_WORLD); /* rank 0 made the folder, or refused */
#endif
	if (bad)
		goto out;
	int catch_signals = size == 1;
	if (catch_signals)
		tool_interrupt_catch();
	rc = run_cases(&c, rank, size, jobs, quiet, catch_signals);
	if (catch_signals)
		tool_interrupt_release();
#if UMBRA_HAVE_MPI
	if (size > 1) {
		int mine = rc, all = 0;
		MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
		rc = all;
	}
#endif
	made_dir = 0; /* it holds case records now */
	if (rc) {
		if (rc == TOOL_EXIT_INTERRUPTED && rank == 0)
			fprintf(stderr, "umbra mc: interrupted: the recorded cases are kept in %s; --resume continues\n",
				c.cases_dir);
		goto out;
	}
	if (rank == 0) {
		long failed = 0;
		recs = g_new0(struct record, (size_t)c.runs);
		for (long i = 0; i < c.runs; i++) {
			recs[i].values = g_new0(double, c.n_el ? c.n_el : 1);
			if (read_record(&c, i, &recs[i], &err) != 1) {
				if (!err.msg[0])
					umb_err_set(&err, UMB_ERR_IO, "case %ld: no record after the run", i);
				tool_fail_err(CMD, &err);
				rc = TOOL_EXIT_USAGE;
				goto out;
			}
			failed += !recs[i].ok;
		}
		if (write_summary(&c, recs, quiet, &err)) {
			tool_fail_err(CMD, &err);
			rc = TOOL_EXIT_USAGE;
			goto out;
		}
		for (long i = 0; i < c.runs && !quiet; i++)
			if (!recs[i].ok)
				fprintf(stderr, "umbra mc: case %ld (seed %u) failed: %s\n", i, recs[i].seed, recs[i].reason);
		rc = failed ? TOOL_EXIT_PROBLEMS : TOOL_EXIT_OK;
	}
#if UMBRA_HAVE_MPI
	if (size > 1)
		MPI_Bcast(&rc, 1, MPI_INT, 0, MPI_COMM_WORLD);
#endif
out:
	if (made_dir && rc != TOOL_EXIT_OK && c.dir) {
		g_rmdir(c.cases_dir);
		g_rmdir(c.dir);
	}
	for (long i = 0; recs && i < c.runs; i++)
		g_free(recs[i].values);
	g_free(recs);
	scenario_dispersions_free(c.disp, c.n_disp);
	scenario_finish(&c.sc);
	g_free(c.el);
	g_free(c.el_of);
	g_free(c.n_el_of);
	g_free(c.csv_name);
	g_free(c.dir);
	g_free(c.cases_dir);
	g_free(runs);
	g_free(seed);
	g_free(outdir);
	g_free(jobs_text);
	g_free(window);
	g_free(settle);
	g_free(duration);
	g_strfreev(sets);
	g_option_context_free(ctx);
	return rc;
}

int cmd_mc(int argc, char **argv)
{
	int rank = 0, size = 1, rc;
#if UMBRA_HAVE_MPI
	/* initialise MPI only when started by an MPI launcher (as umbra tables does) */
	int mpi_on = getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMI_SIZE") || getenv("PMIX_RANK");
	if (mpi_on) {
		if (MPI_Init(NULL, NULL) != MPI_SUCCESS)
			return tool_fail(CMD, "MPI_Init failed");
		MPI_Comm_rank(MPI_COMM_WORLD, &rank);
		MPI_Comm_size(MPI_COMM_WORLD, &size);
	}
#endif
	rc = mc_main(argc, argv, rank, size);
#if UMBRA_HAVE_MPI
	if (mpi_on)
		MPI_Finalize();
#endif
	return rc;
}
