/* umbra env moon: geocentric Moon position (Meeus ch. 47) in GCRF. */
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

#define CMD "env moon"

int env_moon(int argc, char **argv)
{
	char *o_utc = NULL, *o_mjd = NULL;
	gboolean o_json = FALSE;
	GOptionEntry entries[] = {
		{ "utc", 0, 0, G_OPTION_ARG_STRING, &o_utc, "UTC epoch, ISO-8601",
		  "YYYY-MM-DDTHH:MM:SS[.fff][Z]" },
		{ "mjd-tt", 0, 0, G_OPTION_ARG_STRING, &o_mjd, "Epoch as a TT modified Julian date",
		  "MJD" },
		{ "json", 0, 0, G_OPTION_ARG_NONE, &o_json, "JSON output (the default and only format)",
		  NULL },
		{ NULL },
	};
	GOptionContext *ctx = g_option_context_new("- geocentric position of the Moon");
	g_option_context_set_summary(ctx,
		"Prints r_gcrf_m (geometric geocentric position, GCRF, m), the distance, right\n"
		"ascension and declination (deg) and the ecliptic longitude and latitude of date (deg).\n"
		"Meeus, Astronomical Algorithms ch. 47 (full tables 47.A/B, about 10 arcsec), valid 1800-2200.");
	g_option_context_add_main_entries(ctx, entries, NULL);
	GError *gerr = NULL;
	int rc = TOOL_EXIT_USAGE;
	struct umb_time t;
	struct umb_err err = { 0 };
	double r[3], lon, lat, dist;

	if (!g_option_context_parse(ctx, &argc, &argv, &gerr)) {
		tool_fail(CMD, "%s", gerr->message);
		g_error_free(gerr);
		goto out;
	}
	if (argc > 1) {
		tool_fail(CMD, "unexpected argument '%s'", argv[1]);
		goto out;
	}
	if (!o_utc && !o_mjd) {
		tool_fail(CMD, "--utc or --mjd-tt is required (see --help)");
		goto out;
	}
	if (env_epoch_make(CMD, o_utc, o_mjd, 0.0, &t))
		goto out;
	if (umb_moon_pos_gcrf(t.tt[0], t.tt[1], r, &err) ||
	    umb_moon_ecliptic(t.tt[0], t.tt[1], &lon, &lat, &dist, &err)) {
		tool_fail(CMD, "%s: %s", o_utc ? "--utc" : "--mjd-tt", err.msg);
		goto out;
	}
	double n = umb_v3_norm(r), ra = atan2(r[1], r[0]);
	struct json j;
	json_init(&j, stdout, 1);
	json_begin_object(&j);
	json_kv_string(&j, "model", "Meeus ch. 47 (geometric, GCRF)");
	json_kv_double(&j, "mjd_tt", umb_time_mjd(t.tt));
	json_kv_doubles(&j, "r_gcrf_m", r, 3);
	json_kv_double(&j, "distance_m", n);
	json_kv_double(&j, "ra_deg", (ra < 0 ? ra + 2 * M_PI : ra) * 180.0 / M_PI);
	json_kv_double(&j, "dec_deg", asin(r[2] / n) * 180.0 / M_PI);
	json_kv_double(&j, "ecliptic_lon_of_date_deg", lon * 180.0 / M_PI);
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
