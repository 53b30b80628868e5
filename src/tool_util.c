/* Shared helpers of the umbra tool: messages, parsing, atomic writes, progress. */
#include "tool.h"
#include "umbra/atomic_file.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <glib.h>
#include <glib/gstdio.h>

#include "umbra/cnum.h"

int tool_fail(const char *cmd, const char *fmt, ...)
{
	va_list ap;
	fprintf(stderr, "umbra %s: ", cmd);
	va_start(ap, fmt);
	vfprintf(stderr, fmt, ap);
	va_end(ap);
	fputc('\n', stderr);
	return TOOL_EXIT_USAGE;
}

int tool_fail_err(const char *cmd, const struct umb_err *err)
{
	return tool_fail(cmd, "%s", err && err->msg[0] ? err->msg : umb_status_str(err ? err->status : UMB_ERR_INVALID));
}

int tool_parse_doubles(const char *text, double *out, size_t n)
{
	double tmp[64];
	const char *p = text;
	if (!text || n == 0 || n > 64)
		return -1;
	for (size_t i = 0; i < n; i++) {
		char *end;
		errno = 0;
		tmp[i] = umb_strtod_c(p, &end);
		if (end == p || errno == ERANGE || !isfinite(tmp[i]))
			return -1;
		p = end;
		while (*p == ' ')
			p++;
		if (i + 1 < n) {
			if (*p != ',')
				return -1;
			p++;
		}
	}
	if (*p != '\0')
		return -1;
	memcpy(out, tmp, n * sizeof *out);
	return 0;
}

int tool_parse_index_list(const char *text, size_t **out, size_t *count)
{
	GArray *a = g_array_new(FALSE, FALSE, sizeof(size_t));
	const char *p = text;
	if (!text || !*text)
		goto fail;
	for (;;) {
		char *end;
		unsigned long long v;
		if (*p < '0' || *p > '9')
			goto fail;
		errno = 0;
		v = strtoull(p, &end, 10);
		if (errno)
			goto fail;
		size_t s = (size_t)v;
		g_array_append_val(a, s);
		p = end;
		if (*p == '\0')
			break;
		if (*p != ',')
			goto fail;
		p++;
	}
	*count = a->len;
	*out = (size_t *)(void *)g_array_free(a, FALSE);
	return 0;
fail:
	g_array_free(a, TRUE);
	return -1;
}

int tool_write_atomic(const char *path, const void *data, size_t len, struct umb_err *err)
{
	if (tool_make_parent(path, err))
		return -1;
	return umb_atomic_write(path, data, len, err) ? -1 : 0;
}

double tool_now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int tool_source_date(time_t *t)
{
	const char *e = getenv("SOURCE_DATE_EPOCH");
	if (e && *e) {
		char *end;
		errno = 0;
		long long v = strtoll(e, &end, 10);
		if (!*end && !errno && v >= 0) {
			*t = (time_t)v;
			return 1;
		}
	}
	return 0;
}

void tool_image_date(char *buf, size_t n)
{
	time_t t = time(NULL);
	struct tm tm;
	tool_source_date(&t);
	if (!gmtime_r(&t, &tm) || !strftime(buf, n, "%Y-%m-%d", &tm))
		snprintf(buf, n, "?");
}

void tool_progress_start(struct tool_progress *p, const char *label, double total, int quiet)
{
	p->label = label;
	p->total = total > 0 ? total : 1;
	p->start_s = tool_now_s();
	p->last_draw_s = 0;
	p->enabled = !quiet && isatty(fileno(stderr));
}

void tool_progress_update(struct tool_progress *p, double done)
{
	double now, frac, el, left;
	int width = 30, fill;
	if (!p->enabled)
		return;
	now = tool_now_s();
	if (now - p->last_draw_s < 0.1 && done < p->total)
		return;
	p->last_draw_s = now;
	frac = done / p->total;
	if (frac > 1)
		frac = 1;
	el = now - p->start_s;
	left = frac > 0 ? el * (1 - frac) / frac : 0;
	fill = (int)(frac * width + 0.5);
	fprintf(stderr, "\r%s [", p->label);
	for (int i = 0; i < width; i++)
		fputc(i < fill ? '#' : '.', stderr);
	fprintf(stderr, "] %5.1f%%  %.0f/%.0f  %.1f/s  %.0fs left ", 100 * frac, done, p->total,
		el > 0 ? done / el : 0, left);
	fflush(stderr);
}

void tool_progress_end(struct tool_progress *p)
{
	if (p->enabled) {
		tool_progress_update(p, p->total);
		fputc('\n', stderr);
	}
}

int tool_parse_mesh_command(const char *cmd, GOptionContext *ctx, int *argc, char ***argv)
{
	GError *gerr = NULL;
	if (!g_option_context_parse(ctx, argc, argv, &gerr)) {
		int rc = tool_fail(cmd, "%s", gerr->message);
		g_error_free(gerr);
		return rc;
	}
	if (*argc != 2)
		return tool_fail(cmd, "expected one MESH (see umbra %s --help)", cmd);
	return 0;
}

int tool_parse_direction(const char *cmd, const char *opt, const char *text, double dir[3])
{
	if (tool_parse_doubles(text, dir, 3) || !(fabs(dir[0]) + fabs(dir[1]) + fabs(dir[2]) > 0))
		return tool_fail(cmd, "%s '%s': expected three numbers X,Y,Z, not all zero", opt, text);
	return 0;
}

int tool_make_parent(const char *path, struct umb_err *err)
{
	char *dir = g_path_get_dirname(path);
	int rc = 0;
	if (!g_file_test(dir, G_FILE_TEST_IS_DIR) && g_mkdir_with_parents(dir, 0777)) {
		umb_err_set(err, UMB_ERR_IO, "%s: cannot create the folder %s: %s", path, dir, g_strerror(errno));
		rc = -1;
	}
	g_free(dir);
	return rc;
}

int tool_check_output_folder(const char *path, struct umb_err *err)
{
	char *dir;
	int rc;
	if (tool_make_parent(path, err))
		return -1;
	dir = g_path_get_dirname(path);
	rc = g_access(dir, W_OK | X_OK);
	if (rc)
		umb_err_set(err, UMB_ERR_IO, "%s: cannot write in the folder %s: %s", path, dir, g_strerror(errno));
	g_free(dir);
	return rc ? -1 : 0;
}

void tool_subs_print(FILE *f, const struct tool_sub *subs)
{
	for (const struct tool_sub *s = subs; s->name; s++)
		fprintf(f, "  %-8s %s\n", s->name, s->summary);
}

int tool_subs_dispatch(const char *cmd, const struct tool_sub *subs, void (*usage)(FILE *f), int argc,
		       char **argv)
{
	if (argc < 2) {
		usage(stderr);
		return TOOL_EXIT_USAGE;
	}
	if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
		usage(stdout);
		return TOOL_EXIT_OK;
	}
	for (const struct tool_sub *s = subs; s->name; s++)
		if (!strcmp(argv[1], s->name))
			return s->run(argc - 1, argv + 1);
	fprintf(stderr, "%s: unknown subcommand '%s'\n\n", cmd, argv[1]);
	usage(stderr);
	return TOOL_EXIT_USAGE;
}
