/* Command-line options whose numbers read the same in every locale.
 *
 * GOption's G_OPTION_ARG_DOUBLE parses with g_strtod, the process locale's strtod first: it
 * accepts "2,5" under a comma-decimal LC_NUMERIC and so depends on a setlocale call far away
 * (the umbra CLI sets LC_NUMERIC back to "C" in main; a program that embeds a command, or
 * Studio, runs with the user's).  It also takes "nan" and "inf", which the commands then
 * reject with a message about something else ("azimuth axis: node 0 is not finite" for
 * --step-deg inf).  tool_options_add turns every G_OPTION_ARG_DOUBLE entry into a callback
 * that reads a finite C-locale number (umb_strtod_c) into the entry's own variable and
 * names the option in its error; every other entry is added as it is. */
#include "tool.h"

#include <errno.h>
#include <math.h>
#include <string.h>

#include "umbra/cnum.h"

/* The double entries of one option group: their names and variables. */
struct double_opts {
	size_t n;
	struct {
		const char *long_name; /* the entry's own string (static in the command) */
		char short_name;
		double *value;
	} e[];
};

int tool_parse_number(const char *text, double *v)
{
	char *end;
	int saved = errno;
	errno = 0;
	double x = text ? umb_strtod_c(text, &end) : NAN;
	int bad = !text || end == text || *end || errno == ERANGE || !isfinite(x);
	errno = saved;
	if (bad)
		return -1;
	*v = x;
	return 0;
}

/* GOptionArgFunc: name is "--long-name" or "-s", as GLib passes it. */
static gboolean parse_double(const gchar *name, const gchar *text, gpointer data, GError **error)
{
	const struct double_opts *d = data;
	double *value = NULL;
	for (size_t i = 0; i < d->n && !value; i++) {
		if ((name[0] == '-' && name[1] == '-' && !strcmp(name + 2, d->e[i].long_name)) ||
		    (name[0] == '-' && name[1] && !name[2] && name[1] == d->e[i].short_name))
			value = d->e[i].value;
	}
	if (!value) { /* cannot happen: GLib calls back only for the entries registered below */
		g_set_error(error, G_OPTION_ERROR, G_OPTION_ERROR_FAILED, "%s: unknown number option", name);
		return FALSE;
	}
	if (tool_parse_number(text, value)) {
		g_set_error(error, G_OPTION_ERROR, G_OPTION_ERROR_BAD_VALUE,
			    "%s '%s': expected a finite number written with a decimal point (2.5, 1e-3)%s", name,
			    text, strchr(text, ',') ? ", not a decimal comma" : "");
		return FALSE;
	}
	return TRUE;
}

void tool_options_add(GOptionContext *ctx, const GOptionEntry *entries)
{
	size_t n = 0, nd = 0;
	/* first: the main group is this one, with the table as its data (tool_mesh_add_options
	 * appends to it afterwards) */
	g_return_if_fail(!g_option_context_get_main_group(ctx));
	while (entries[n].long_name) {
		nd += entries[n].arg == G_OPTION_ARG_DOUBLE;
		n++;
	}
	struct double_opts *d = g_malloc0(sizeof *d + nd * sizeof d->e[0]);
	GOptionEntry *copy = g_new0(GOptionEntry, n + 1);
	for (size_t i = 0; i < n; i++) {
		copy[i] = entries[i];
		if (entries[i].arg != G_OPTION_ARG_DOUBLE)
			continue;
		d->e[d->n].long_name = entries[i].long_name;
		d->e[d->n].short_name = entries[i].short_name;
		d->e[d->n].value = entries[i].arg_data;
		d->n++;
		copy[i].arg = G_OPTION_ARG_CALLBACK;
		copy[i].arg_data = (gpointer)parse_double;
	}
	GOptionGroup *g = g_option_group_new(NULL, NULL, NULL, d, g_free);
	g_option_group_add_entries(g, copy); /* GLib copies the array */
	g_option_context_set_main_group(ctx, g);
	g_free(copy);
}
