/* umbra env sun / umbra env moon: geocentric Sun (Meeus ch. 25) and Moon
 * (Meeus ch. 47) positions in GCRF.  One calculator, two bodies. */
#include <math.h>
#include <stdio.h>

#include <glib.h>

#include "umbra/ephem.h"
#include "umbra/time.h"
#include "umbra/vecmath.h"

#include "env.h"
#include "env_epoch.h"
#include "json.h"
#include "tool.h"

/* What differs between the two bodies. */
struct env_body {
	const char *cmd;	/* "env sun" */
	const char *title;	/* option-context parameter string */
	const char *summary;	/* --help summary */
	const char *example;	/* --help description */
	const char *model;	/* "model" key of the output */
	int has_lat;		/* print the ecliptic latitude of date */
	enum umb_status (*pos)(double tt1, double tt2, double r_gcrf_m[3], struct umb_err *err);
	enum umb_status (*ecl)(double tt1, double tt2, double *lon_rad, double *lat_rad,
			       double *dist_m, struct umb_err *err);
};

static const struct env_body env_sun_body = {
	"env sun", "- geocentric position of the Sun",
	"Prints r_gcrf_m (geometric geocentric position, GCRF, m), the distance (m), right\n"
	"ascension and declination (deg) and the ecliptic longitude of date (deg).\n"
	"Meeus, Astronomical Algorithms ch. 25 (0.01 deg), valid 1800-2200.",
	"Units: position and distance m (GCRF), angles deg.\n"
	"Exit status: 0 ok, 2 bad input.\n"
	"Example: umbra env sun --utc 2024-03-20T03:06:00Z",
	"Meeus ch. 25 (geometric, GCRF)", 0, umb_sun_pos_gcrf, umb_sun_ecliptic,
};

static const struct env_body env_moon_body = {
	"env moon", "- geocentric position of the Moon",
	"Prints r_gcrf_m (geometric geocentric position, GCRF, m), the distance (m), right\n"
	"ascension and declination (deg) and the ecliptic longitude and latitude of date (deg).\n"
	"Meeus, Astronomical Algorithms ch. 47 (full tables 47.A/B, about 10 arcsec), valid 1800-2200.",
	"Units: position and distance m (GCRF), angles deg.\n"
	"Exit status: 0 ok, 2 bad input.\n"
	"Example: umbra env moon --mjd-tt 48724.0",
	"Meeus ch. 47 (geometric, GCRF)", 1, umb_moon_pos_gcrf, umb_moon_ecliptic,
};

static int env_body_run(const struct env_body *b, int argc, char **argv)
{
	char *o_utc = NULL, *o_mjd = NULL;
	gboolean o_json = FALSE;
	GOptionEntry entries[] = {
		{ "utc", 0, 0, G_OPTION_ARG_STRING, &o_utc, "UTC epoch, ISO-8601",
		  "YYYY-MM-DDTHH:MM:SS[.fff][Z]" },
		{ "mjd-tt", 0, 0, G_OPTION_ARG_STRING, &o_mjd, "Epoch as a TT modified Julian date (days)",
		  "MJD" },
		{ "json", 0, 0, G_OPTION_ARG_NONE, &o_json, "JSON output (the default and only format)",
		  NULL },
		{ NULL },
	};
	GOptionContext *ctx = g_option_context_new(b->title);
	g_option_context_set_summary(ctx, b->summary);
	g_option_context_set_description(ctx, b->example);
	tool_options_add(ctx, entries);
	int rc = TOOL_EXIT_USAGE;
	struct umb_time t;
	struct umb_err err = { 0 };
	double r[3], lon, lat, dist;

	if (env_parse_options(b->cmd, ctx, &argc, &argv))
		goto out;
	if (!o_utc && !o_mjd) {
		tool_fail(b->cmd, "--utc or --mjd-tt is required (see --help)");
		goto out;
	}
	if (env_epoch_make(b->cmd, o_utc, o_mjd, 0.0, &t))
		goto out;
	if (b->pos(t.tt[0], t.tt[1], r, &err) || b->ecl(t.tt[0], t.tt[1], &lon, &lat, &dist, &err)) {
		tool_fail(b->cmd, "%s: %s", o_utc ? "--utc" : "--mjd-tt", err.msg);
		goto out;
	}
	double n = umb_v3_norm(r), ra = atan2(r[1], r[0]);
	struct json j;
	json_init(&j, stdout, 1);
	json_begin_object(&j);
	json_kv_string(&j, "model", b->model);
	json_kv_double(&j, "mjd_tt", umb_time_mjd(t.tt));
	json_kv_doubles(&j, "r_gcrf_m", r, 3);
	json_kv_double(&j, "distance_m", n);
	json_kv_double(&j, "ra_deg", (ra < 0 ? ra + 2 * M_PI : ra) * 180.0 / M_PI);
	json_kv_double(&j, "dec_deg", asin(r[2] / n) * 180.0 / M_PI);
	json_kv_double(&j, "ecliptic_lon_of_date_deg", lon * 180.0 / M_PI);
	if (b->has_lat)
		json_kv_double(&j, "ecliptic_lat_of_date_deg", lat * 180.0 / M_PI);
	json_end_object(&j);
	json_finish(&j);
	rc = TOOL_EXIT_OK;
out:
	g_option_context_free(ctx);
	g_free(o_utc);
	g_free(o_mjd);
	return rc;
}

int env_sun(int argc, char **argv)
{
	return env_body_run(&env_sun_body, argc, argv);
}

int env_moon(int argc, char **argv)
{
	return env_body_run(&env_moon_body, argc, argv);
}
