/* umbra command-line tool: subcommand entry points and shared helpers.
 * The tool holds no physics: every subcommand parses options, calls the
 * libraries and prints.  Exit status: 0 ok, 1 the check found problems,
 * 2 bad input or usage. */
#ifndef UMBRA_TOOL_H
#define UMBRA_TOOL_H

#include <stdio.h>
#include <time.h>
#include <stddef.h>

#include <glib.h>

#include "umbra/status.h"

enum {
	TOOL_EXIT_OK = 0,
	TOOL_EXIT_PROBLEMS = 1,
	TOOL_EXIT_USAGE = 2,
	TOOL_EXIT_INTERRUPTED = 130, /* SIGINT or SIGTERM: what was done is kept and reported */
};

/* One subcommand.  argv[0] is the subcommand name.  A command that needs
 * the mesh, drawing or plotting libraries lives in a module (run NULL): its
 * entry point is cmd_<name> in <module>.so, loaded only when it runs, so
 * that a query (umbra table get, umbra env) starts in milliseconds. */
struct tool_command {
	const char *name;
	const char *summary;
	int (*run)(int argc, char **argv);
	const char *module;
};

/* Subcommands (one file each: src/cmd_<name>.c).  Add new ones here and in
 * the table in src/umbra.c. */
int cmd_info(int argc, char **argv);
int cmd_check(int argc, char **argv);
int cmd_fix(int argc, char **argv);
int cmd_render(int argc, char **argv);
int cmd_tables(int argc, char **argv);
int cmd_table(int argc, char **argv);
/* umbra table check TABLE MESH (src/table_check.c); dispatched by src/cmd_table.c. */
int table_check(int argc, char **argv);
int cmd_env(int argc, char **argv);
int cmd_sim(int argc, char **argv);
int cmd_plot(int argc, char **argv);
int cmd_star_image(int argc, char **argv);
int cmd_analyze(int argc, char **argv);
int cmd_mc(int argc, char **argv);

/* Where things are (src/tool_paths.c); every result is g_free'd.
 * tool_exe_dir: the folder of the running executable.
 * tool_data_dir: UMBRA_DATA_DIR, or share/umbra of the install prefix (the
 * folder holding data/, meshes/, tables/).  tool_data_path: rel below it.
 * tool_module_path: NAME.so next to the executable (build tree) or in the
 * install's module folder. */
char *tool_exe_dir(void);
char *tool_data_dir(void);
char *tool_data_path(const char *rel);
char *tool_module_path(const char *name);

/* Address of symbol in module NAME (loaded on first use, kept until exit),
 * or NULL with err filled. */
void *tool_module_symbol(const char *module, const char *symbol, struct umb_err *err);

/* Load module NAME and run its entry point symbol(argc, argv); prints and
 * returns TOOL_EXIT_USAGE when the module or symbol cannot be loaded. */
int tool_module_run(const char *module, const char *symbol, int argc, char **argv);

/* Print "umbra <cmd>: <message>" to stderr; returns TOOL_EXIT_USAGE. */
int tool_fail(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Print an umb_err as "umbra <cmd>: <msg>"; returns TOOL_EXIT_USAGE. */
int tool_fail_err(const char *cmd, const struct umb_err *err);

/* Parse the options of ctx and require exactly one positional MESH
 * (argv[1] afterwards).  On error prints "umbra <cmd>: ..." and returns
 * TOOL_EXIT_USAGE; 0 on success. */
int tool_parse_mesh_command(const char *cmd, GOptionContext *ctx, int *argc, char ***argv);

/* Add entries (ended by a NULL long_name) as the main options of ctx, as
 * g_option_context_add_main_entries, but with every G_OPTION_ARG_DOUBLE entry
 * read by tool_parse_number into its variable whatever the locale: "2.5", never
 * "2,5"; a bad value is a parse error naming the option (the caller prints it
 * and exits TOOL_EXIT_USAGE).  Every command adds its options through this
 * (src/tool_options.c). */
void tool_options_add(GOptionContext *ctx, const GOptionEntry *entries);

/* text as one finite C-locale number (decimal point, leading blanks allowed,
 * nothing after it, no nan/inf/overflow) into *v; 0, or -1 with *v untouched. */
int tool_parse_number(const char *text, double *v);

/* Parse option opt ("--dir") text "X,Y,Z" into dir, three finite numbers not
 * all zero (not normalised).  On error prints and returns TOOL_EXIT_USAGE. */
int tool_parse_direction(const char *cmd, const char *opt, const char *text, double dir[3]);

/* Parse "X,Y,Z" (n comma-separated doubles) into out; 0 on success. */
int tool_parse_doubles(const char *text, double *out, size_t n);

/* Parse a comma-separated list of unsigned integers ("3,7,12"); allocates
 * *out (g_free); returns 0 on success. */
int tool_parse_index_list(const char *text, size_t **out, size_t *count);

/* Create the folder path will be written in, with its parents, when it is
 * missing (so "-o out/x.png" works with out/ absent).  Returns 0 or -1 and
 * fills err naming the folder. */
int tool_make_parent(const char *path, struct umb_err *err);
/* Before long work: tool_make_parent, then check that the folder can be
 * written in, so a typo in -o fails at once and not after the work. */
int tool_check_output_folder(const char *path, struct umb_err *err);

/* Write data to path atomically (temporary file in the same folder, then
 * rename).  Returns 0 or fills err. */
int tool_write_atomic(const char *path, const void *data, size_t len, struct umb_err *err);

/* SIGINT/SIGTERM only set a flag (src/tool_signal.c): catch them, poll
 * tool_interrupted() (the signal number, 0 if none) between steps, release. */
void tool_interrupt_catch(void);
void tool_interrupt_release(void);
int tool_interrupted(void);

/* Progress bar on stderr when it is a terminal and not quiet. */
struct tool_progress {
	const char *label;
	double total;
	double start_s;
	double last_draw_s;
	int enabled;
};
void tool_progress_start(struct tool_progress *p, const char *label, double total, int quiet);
void tool_progress_update(struct tool_progress *p, double done);
void tool_progress_end(struct tool_progress *p);
double tool_now_s(void);

/* The date printed in image captions, "YYYY-MM-DD" (UTC): the day of
 * SOURCE_DATE_EPOCH (seconds since 1970, the reproducible-builds variable)
 * when it is set to a number, else today.  buf: at least 16 bytes. */
void tool_image_date(char *buf, size_t n);

/* A subcommand of a command with subcommands (umbra table, umbra albedo). */
struct tool_sub {
	const char *name, *summary;
	int (*run)(int argc, char **argv);
};

/* The subcommands' list for a usage text ("  NAME  SUMMARY" lines). */
void tool_subs_print(FILE *f, const struct tool_sub *subs);

/* Run the subcommand argv[1] of cmd (e.g. "umbra table") from subs (ended by
 * a NULL name); no subcommand, --help/-h/help print usage (to stderr with
 * exit 2, or to stdout with exit 0); an unknown one is an error naming it. */
int tool_subs_dispatch(const char *cmd, const struct tool_sub *subs, void (*usage)(FILE *f), int argc,
		       char **argv);

/* SOURCE_DATE_EPOCH as a time when it is set to a number (returns 1), else
 * 0 and *t untouched. */
int tool_source_date(time_t *t);

#endif
