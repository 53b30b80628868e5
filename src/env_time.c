/* umbra env time: one UTC epoch in every time scale (ERFA), sidereal time. */
#include <stdio.h>

#include <glib.h>

#include "umbra/time.h"

#include "env.h"
#include "env_epoch.h"
#include "json.h"
#include "tool.h"

#define CMD "env time"

int env_time(int argc, char **argv)
{
	char *o_utc = NULL, *o_dut1 = NULL;
	gboolean o_json = FALSE;
	GOptionEntry entries[] = {
		{ "utc", 0, 0, G_OPTION_ARG_STRING, &o_utc,
		  "UTC epoch, ISO-8601 (required)", "YYYY-MM-DDTHH:MM:SS[.fff][Z]" },
		{ "dut1", 0, 0, G_OPTION_ARG_STRING, &o_dut1, "UT1 - UTC in seconds (default 0)", "S" },
		{ "json", 0, 0, G_OPTION_ARG_NONE, &o_json, "JSON output (the default and only format)",
		  NULL },
		{ NULL },
	};
	GOptionContext *ctx = g_option_context_new("- time scales of a UTC epoch");
	g_option_context_set_description(ctx, "Units: MJD and Julian dates in days, TAI-UTC and seconds of day in s, angles rad.\n"
						 "Exit status: 0 ok, 2 bad input.\n"
						 "Example: umbra env time --utc 2020-01-01T12:00:00 --dut1 -0.177");
	g_option_context_set_summary(ctx,
		"Prints the epoch as MJD in UTC, TAI, TT, UT1 (UTC + dUT1) and TDB, two-part Julian\n"
		"dates (ERFA style), TAI-UTC (leap seconds from ERFA), day of year, seconds of day,\n"
		"decimal year, GMST (IAU 2006 and IAU 1982) and the Earth rotation angle in radians.");
	tool_options_add(ctx, entries);
	int rc = TOOL_EXIT_USAGE, doy;
	struct umb_time t;
	double sod, dy;
	char iso[64];

	if (env_parse_options(CMD, ctx, &argc, &argv))
		goto out;
	if (!o_utc) {
		tool_fail(CMD, "--utc is required (see --help)");
		goto out;
	}
	if (env_epoch_parse(CMD, o_utc, NULL, o_dut1, &t))
		goto out;
	struct umb_err err = { 0 };
	if (umb_time_doy(&t, &doy, &sod, &err) || umb_time_decimal_year(&t, &dy, &err)) {
		tool_fail_err(CMD, &err);
		goto out;
	}
	env_epoch_iso(&t, iso, sizeof iso);
	struct json j;
	json_init(&j, stdout, 1);
	json_begin_object(&j);
	json_kv_string(&j, "utc", iso);
	json_kv_double(&j, "mjd_utc", umb_time_mjd(t.utc));
	json_kv_double(&j, "mjd_tai", umb_time_mjd(t.tai));
	json_kv_double(&j, "mjd_tt", umb_time_mjd(t.tt));
	json_kv_double(&j, "mjd_ut1", umb_time_mjd(t.ut1));
	json_kv_double(&j, "mjd_tdb", umb_time_mjd(t.tdb));
	json_kv_doubles(&j, "jd_utc", t.utc, 2);
	json_kv_doubles(&j, "jd_tt", t.tt, 2);
	json_kv_doubles(&j, "jd_ut1", t.ut1, 2);
	json_kv_double(&j, "tai_utc_s", ((t.tai[0] - t.utc[0]) + (t.tai[1] - t.utc[1])) * UMB_DAY_S);
	json_kv_double(&j, "dut1_s", t.dut1_s);
	json_kv_bool(&j, "leap_seconds_extrapolated", t.utc_dubious);
	json_kv_int(&j, "day_of_year", doy);
	json_kv_double(&j, "time_of_day_s", sod);
	json_kv_double(&j, "decimal_year", dy);
	json_kv_double(&j, "tt_centuries_j2000", umb_time_tt_centuries(&t));
	json_kv_double(&j, "gmst_rad", umb_time_gmst06(&t));
	json_kv_double(&j, "gmst82_rad", umb_time_gmst82(&t));
	json_kv_double(&j, "era_rad", umb_time_era(&t));
	json_end_object(&j);
	json_finish(&j);
	rc = TOOL_EXIT_OK;
out:
	g_option_context_free(ctx);
	g_free(o_utc);
	g_free(o_dut1);
	return rc;
}
