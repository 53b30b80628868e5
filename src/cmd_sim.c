/* umbra sim SCENARIO.ini: run a closed-loop simulation and write time series. */
#include <errno.h>
#include <math.h>
#include <string.h>
#include <time.h>

#include <glib.h>
#include <glib/gstdio.h>

#include "umbra/cnum.h"
#include "json.h"
#include "scenario.h"
#include "sim_tool.h"
#include "tool.h"
#include "umbra-config.h"

static int write_summary(const char *path, const struct scenario *sc, const struct sim_run *run, double wall_s,
			 long overruns, double worst_late_s, long steps_asked, int interrupted, struct umb_err *err)
{
	char *buf = NULL;
	size_t len = 0;
	FILE *f = open_memstream(&buf, &len);
	struct json j;
	int rc;

	json_init(&j, f, 1);
	json_begin_object(&j);
	json_kv_string(&j, "scenario", sc->path);
	json_kv_string(&j, "config_sha256", sc->hash);
	json_kv_bool(&j, "interrupted", interrupted);
	json_kv_double(&j, "simulated_s", run->sim.t_s);
	json_kv_double(&j, "duration_s", run->duration_s);
	json_kv_double(&j, "step_s", run->sim.dt_s);
	json_kv_int(&j, "steps", (long long)run->sim.steps);
	json_kv_int(&j, "steps_planned", steps_asked);
	json_kv_double(&j, "wall_s", wall_s);
	json_kv_double(&j, "speed", wall_s > 0 ? run->sim.t_s / wall_s : 0);
	json_kv_bool(&j, "realtime", run->realtime);
	json_kv_int(&j, "overruns", overruns);
	json_kv_double(&j, "worst_overrun_s", worst_late_s);
	json_key(&j, "profile_ns_per_step");
	json_begin_object(&j);
	for (int m = 0; m < UMB_SIMP_COUNT; m++)
		json_kv_double(&j, umb_sim_model_name((enum umb_sim_model)m),
			       run->sim.profiled_steps ? run->sim.profile_ns[m] / (double)run->sim.profiled_steps : 0);
	json_end_object(&j);
	if (run->use_hil) {
		const struct umb_hil_link *l = &run->hil.link;
		json_key(&j, "hil");
		json_begin_object(&j);
		json_kv_int(&j, "sent", (long long)l->sent);
		json_kv_int(&j, "accepted", (long long)l->accepted);
		json_kv_int(&j, "malformed", (long long)l->malformed);
		json_kv_int(&j, "duplicate", (long long)l->duplicate);
		json_kv_int(&j, "late", (long long)l->late);
		json_kv_int(&j, "lost", (long long)l->lost);
		json_kv_int(&j, "timeouts", (long long)l->timeouts);
		json_kv_int(&j, "out_of_range", (long long)l->out_of_range);
		json_kv_int(&j, "clamped", (long long)l->clamped);
		json_end_object(&j);
	}
	json_end_object(&j);
	json_finish(&j);
	fclose(f);
	rc = tool_write_atomic(path, buf, len, err);
	free(buf);
	return rc;
}

static void sleep_until(double t)
{
	double now = tool_now_s();
	if (t > now) {
		struct timespec ts;
		double d = t - now;
		ts.tv_sec = (time_t)d;
		ts.tv_nsec = (long)((d - (double)ts.tv_sec) * 1e9);
		nanosleep(&ts, NULL);
	}
}

/* The failing spacecraft's name in front of a simulation error. */
static int fail_step(const struct scenario *sc, const struct sim_run *run, const struct umb_err *err)
{
	const char *name = run->sim.failed_sc < run->sim.n_sc ? sc->names[run->sim.failed_sc] : "";
	if (*name)
		return tool_fail("sim", "%s: [spacecraft %s] %s", sc->path, name, err->msg);
	return tool_fail("sim", "%s: %s", sc->path, err->msg);
}

/* --duration: a finite positive number of seconds (no "nan", "0", "-1", "5s"). */
static int parse_duration(const char *text, char **override)
{
	double d;
	if (tool_parse_number(text, &d) || !(d > 0))
		return tool_fail("sim", "--duration '%s': must be a finite positive number of seconds", text);
	char num[UMB_FMT_G17_LEN];
	*override = g_strconcat("simulation.duration_s=", umb_fmt_g17(num, d), NULL);
	return 0;
}

int cmd_sim(int argc, char **argv)
{
	char *outdir = NULL, *controller = NULL, **sets = NULL, *duration = NULL;
	gboolean print_config = FALSE, print_schema = FALSE, realtime = FALSE, quiet = FALSE;
	GOptionEntry entries[] = {
		{ "output", 'o', 0, G_OPTION_ARG_FILENAME, &outdir, "Output folder, created if missing (default: the current folder)", "OUTDIR" },
		{ "duration", 0, 0, G_OPTION_ARG_STRING, &duration, "Override [simulation] duration_s (simulated seconds, finite, > 0)", "S" },
		{ "set", 0, 0, G_OPTION_ARG_STRING_ARRAY, &sets, "Override a key: group.key=value, no spaces around the key (repeatable)", "G.K=V" },
		{ "print-config", 0, 0, G_OPTION_ARG_NONE, &print_config, "Print the effective configuration and exit", NULL },
		{ "print-schema", 0, 0, G_OPTION_ARG_NONE, &print_schema, "Print the scenario schema (Markdown) and exit", NULL },
		{ "controller", 0, 0, G_OPTION_ARG_FILENAME, &controller, "Controller shared object for spacecraft (overrides [controller] path)", "PATH.so" },
		{ "realtime", 0, 0, G_OPTION_ARG_NONE, &realtime, "Pace external steps to the wall clock", NULL },
		{ "quiet", 'q', 0, G_OPTION_ARG_NONE, &quiet, "No progress bar or summary", NULL },
		{ NULL },
	};
	GOptionContext *ctx = g_option_context_new("SCENARIO.ini - closed-loop orbit and attitude simulation");
	GError *gerr = NULL;
	struct scenario sc = { 0 };
	struct sim_run run;
	struct umb_err err = { 0 };
	struct sim_csv csv[16];
	struct tool_progress prog;
	size_t n_sc = 0;
	int rc = TOOL_EXIT_USAGE, made_outdir = 0, caught = 0;
	long steps = 0, overruns = 0;
	double t_start, worst_late = 0;
	GPtrArray *ov = g_ptr_array_new_with_free_func(g_free);

	memset(&run, 0, sizeof run);
	run.hil.fd = -1;
	memset(csv, 0, sizeof csv);
	tool_options_add(ctx, entries);
	g_option_context_set_description(ctx,
		"The scenario is a key file with a strict schema (docs/scenario.md, or --print-schema);\n"
		"Units: SI, as the key and column names say (duration_s, mass_kg, rate_b_x_rad_s).\n"
		"Writes OUTDIR/<[output] file> (one per spacecraft: name-<spacecraft>.csv when several)\n"
		"and OUTDIR/summary.json (speed, profile per model, HiL counters). Time in the CSV is\n"
		"exactly step * step_s. On SIGINT/SIGTERM the step in progress is finished, the CSV is\n"
		"kept with '# status: interrupted ...' in its header, summary.json says \"interrupted\": true.\n"
		"Exit status: 0 ok, 2 bad input (bad scenario, unwritable output, diverged run; nothing\n"
		"is left behind), 130 interrupted (the outputs hold what was simulated).\n"
		"Example: umbra sim data/scenarios/kepler-leo-pd.ini -o out/kepler --duration 60");
	if (!g_option_context_parse(ctx, &argc, &argv, &gerr)) {
		tool_fail("sim", "%s", gerr->message);
		g_error_free(gerr);
		goto out;
	}
	if (print_schema) {
		scenario_print_schema(stdout);
		sim_output_print_channels(stdout);
		rc = TOOL_EXIT_OK;
		goto out;
	}
	if (argc != 2) {
		tool_fail("sim", "expected one scenario file (see --help)");
		goto out;
	}
	for (int i = 0; sets && sets[i]; i++)
		g_ptr_array_add(ov, g_strdup(sets[i]));
	if (duration) {
		char *o = NULL;
		if (parse_duration(duration, &o))
			goto out;
		g_ptr_array_add(ov, o);
	}
	if (realtime)
		g_ptr_array_add(ov, g_strdup("simulation.realtime=true"));
	g_ptr_array_add(ov, NULL);
	if (scenario_load(argv[1], (char *const *)ov->pdata, &sc, &err)) {
		tool_fail_err("sim", &err);
		goto out;
	}
	if (print_config) {
		char *t = scenario_to_text(&sc);
		printf("# effective configuration of %s\n# config_sha256 = %s\n\n%s", sc.path, sc.hash, t);
		g_free(t);
		rc = TOOL_EXIT_OK;
		goto out;
	}
	if (sim_build(&sc, controller, &run, &err)) {
		tool_fail_err("sim", &err);
		goto out;
	}
	if (run.sim.dt_s > run.duration_s) {
		tool_fail("sim", "%s: [simulation] step_s = %g s is larger than duration_s = %g s", sc.path,
			  run.sim.dt_s, run.duration_s);
		goto out;
	}
	run.sim.clock = tool_now_s;
	run.sim.profile_every = 4; /* ten clock reads per timed step, ~3% of a step (umbra/sim.h) */
	while (sc.names[n_sc])
		n_sc++;
	if (!outdir)
		outdir = g_strdup(".");
	made_outdir = !g_file_test(outdir, G_FILE_TEST_EXISTS);
	if (g_mkdir_with_parents(outdir, 0777)) {
		tool_fail("sim", "%s: cannot create the output folder: %s", outdir, g_strerror(errno));
		goto out;
	}
	for (size_t i = 0; i < n_sc; i++) {
		char *file = scenario_string(&sc, "output", "", "file"), *path;
		if (n_sc > 1) {
			char *dot = strrchr(file, '.'), *named;
			named = dot ? g_strdup_printf("%.*s-%s%s", (int)(dot - file), file, sc.names[i], dot)
				    : g_strdup_printf("%s-%s", file, sc.names[i]);
			g_free(file);
			file = named;
		}
		path = g_build_filename(outdir, file, NULL);
		g_free(file);
		for (size_t k = 0; k < i; k++)
			if (!strcmp(csv[k].path, path)) {
				tool_fail("sim", "%s: spacecraft '%s' and '%s' would both write %s", sc.path, sc.names[k],
					  sc.names[i], path);
				g_free(path);
				goto out;
			}
		if (sim_csv_open(&csv[i], path, &sc, &run, i, &err)) {
			g_free(path);
			tool_fail_err("sim", &err);
			goto out;
		}
		g_free(path);
	}

	steps = (long)ceil(run.duration_s / run.sim.dt_s - 1e-9);
	tool_interrupt_catch();
	tool_progress_start(&prog, "sim", (double)steps, quiet || run.realtime);
	t_start = tool_now_s();
	for (long k = 0; k < steps && !caught; k++) {
		if (umb_sim_evaluate(&run.sim, &err)) {
			fail_step(&sc, &run, &err);
			goto out;
		}
		if (k % run.every == 0)
			for (size_t i = 0; i < n_sc; i++)
				sim_csv_row(&csv[i], &run, i);
		if (umb_sim_integrate(&run.sim, &err)) {
			fail_step(&sc, &run, &err);
			goto out;
		}
		if (run.realtime) {
			double due = t_start + (double)(k + 1) * run.sim.dt_s, late = tool_now_s() - due;
			if (late > 0) {
				overruns++;
				if (late > worst_late)
					worst_late = late;
			} else {
				sleep_until(due);
			}
		}
		tool_progress_update(&prog, (double)(k + 1));
		caught = tool_interrupted();
	}
	/* the final state (the last one reached when interrupted) */
	if (umb_sim_evaluate(&run.sim, &err)) {
		fail_step(&sc, &run, &err);
		goto out;
	}
	for (size_t i = 0; i < n_sc; i++)
		sim_csv_row(&csv[i], &run, i);
	tool_progress_end(&prog);
	{
		double wall = tool_now_s() - t_start;
		char *sp = g_build_filename(outdir, "summary.json", NULL), status[SIM_CSV_STATUS_WIDTH + 1];
		if (caught)
			snprintf(status, sizeof status, "interrupted (incomplete: %llu of %ld steps, t = %.6g of %.6g s)",
				 (unsigned long long)run.sim.steps, steps, run.sim.t_s, run.duration_s);
		else
			snprintf(status, sizeof status, "complete");
		for (size_t i = 0; i < n_sc; i++) {
			char *csv_path = g_strdup(csv[i].path);
			int rc_csv = sim_csv_close(&csv[i], 1, status, &err);
			if (!rc_csv && scenario_bool(&sc, "output", "", "hdf5")) {
				char *h5 = g_strdup_printf("%.*s.h5", (int)(strlen(csv_path) - (g_str_has_suffix(csv_path, ".csv") ? 4 : 0)), csv_path);
				rc_csv = sim_hdf5_from_csv(csv_path, h5, &sc, i, &err);
				g_free(h5);
			}
			g_free(csv_path);
			if (rc_csv) {
				g_free(sp);
				tool_fail_err("sim", &err);
				goto out;
			}
		}
		made_outdir = 0; /* it holds results now */
		if (write_summary(sp, &sc, &run, wall, overruns, worst_late, steps, caught != 0, &err)) {
			g_free(sp);
			tool_fail_err("sim", &err);
			goto out;
		}
		g_free(sp);
		if (caught)
			fprintf(stderr, "umbra sim: interrupted by signal %d after %llu of %ld steps (t = %.9g s): "
				"outputs kept, marked incomplete\n", caught, (unsigned long long)run.sim.steps, steps, run.sim.t_s);
		if (!quiet) {
			fprintf(stderr, "umbra sim: %llu steps, %.1f s simulated in %.3f s wall (%.0f x real time)%s\n",
				(unsigned long long)run.sim.steps, run.sim.t_s, wall, wall > 0 ? run.sim.t_s / wall : 0,
				run.realtime ? ", real-time" : "");
			if (run.realtime)
				fprintf(stderr, "umbra sim: %ld overruns (worst %.3f ms)\n", overruns, 1e3 * worst_late);
			if (run.use_hil) {
				const struct umb_hil_link *l = &run.hil.link;
				fprintf(stderr, "umbra sim: HiL sent %llu, accepted %llu, malformed %llu, duplicate %llu, late %llu, lost %llu, time-outs %llu, out of range %llu, clamped %llu\n",
					(unsigned long long)l->sent, (unsigned long long)l->accepted,
					(unsigned long long)l->malformed, (unsigned long long)l->duplicate,
					(unsigned long long)l->late, (unsigned long long)l->lost,
					(unsigned long long)l->timeouts, (unsigned long long)l->out_of_range,
					(unsigned long long)l->clamped);
			}
		}
	}
	rc = caught ? TOOL_EXIT_INTERRUPTED : TOOL_EXIT_OK;
out:
	for (size_t i = 0; i < G_N_ELEMENTS(csv); i++)
		if (csv[i].f)
			sim_csv_close(&csv[i], 0, NULL, NULL);
	if (made_outdir && rc != TOOL_EXIT_OK)
		g_rmdir(outdir); /* only if still empty */
	tool_interrupt_release();
	sim_run_finish(&run);
	scenario_finish(&sc);
	g_ptr_array_free(ov, TRUE);
	g_strfreev(sets);
	g_free(outdir);
	g_free(duration);
	g_free(controller);
	g_option_context_free(ctx);
	return rc;
}
