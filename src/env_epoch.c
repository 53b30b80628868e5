/* Options shared by the umbra env calculators (the epoch: time/frames/sun/moon/eclipse). */
#include "env_epoch.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>

#include "umbra/cnum.h"
#include "umbra/frames.h"

#include "tool.h"

int env_parse_options(const char *cmd, GOptionContext *ctx, int *argc, char ***argv)
{
	GError *gerr = NULL;

	if (!g_option_context_parse(ctx, argc, argv, &gerr)) {
		tool_fail(cmd, "%s", gerr->message);
		g_error_free(gerr);
		return TOOL_EXIT_USAGE;
	}
	if (*argc > 1)
		return tool_fail(cmd, "unexpected argument '%s'", (*argv)[1]);
	return 0;
}

int env_epoch_parse(const char *cmd, const char *utc, const char *mjd_tt, const char *dut1,
		    struct umb_time *t)
{
	double d = 0.0;

	if (dut1 && tool_parse_doubles(dut1, &d, 1))
		return tool_fail(cmd, "--dut1: expected seconds (a finite number), got '%s'", dut1);
	if (dut1 && fabs(d) >= 1.0)
		return tool_fail(cmd, "--dut1: |dUT1| = %g s must be below 1 s", fabs(d));
	return env_epoch_make(cmd, utc, mjd_tt, d, t);
}

int env_epoch_make(const char *cmd, const char *utc, const char *mjd_tt, double d,
		   struct umb_time *t)
{
	struct umb_err err = { 0 };

	if (utc && mjd_tt)
		return tool_fail(cmd, "give either --utc or --mjd-tt, not both");
	if (utc) {
		struct umb_utc_cal cal;
		if (umb_time_parse_utc(utc, &cal, &err) || umb_time_from_utc(&cal, d, t, &err))
			return tool_fail(cmd, "--utc: %s", err.msg);
		return 0;
	}
	if (mjd_tt) {
		double mjd;
		if (tool_parse_doubles(mjd_tt, &mjd, 1))
			return tool_fail(cmd, "--mjd-tt: expected a finite MJD, got '%s'", mjd_tt);
		if (umb_time_from_tt(UMB_MJD_OFFSET, mjd, d, t, &err))
			return tool_fail(cmd, "--mjd-tt: %s", err.msg);
		return 0;
	}
	return tool_fail(cmd, "an epoch is required: --utc YYYY-MM-DDTHH:MM:SS[.fff][Z] "
			 "(see --help)");
}

int env_eop_parse(const char *cmd, const char *text, double *dut1_s, struct umb_eop *eop)
{
	double v[3];
	if (tool_parse_doubles(text, v, 3))
		return tool_fail(cmd, "--eop: expected DUT1_S,XP_ARCSEC,YP_ARCSEC (3 finite numbers), "
				 "got '%s'", text);
	if (fabs(v[0]) >= 1.0)
		return tool_fail(cmd, "--eop: |dUT1| = %g s must be below 1 s", fabs(v[0]));
	if (fabs(v[1]) > 10.0 || fabs(v[2]) > 10.0)
		return tool_fail(cmd, "--eop: polar motion %g\", %g\" is not plausible (|xp|, |yp| "
				 "<= 10 arcsec)", v[1], v[2]);
	*dut1_s = v[0];
	eop->xp_rad = v[1] * UMB_ARCSEC_RAD;
	eop->yp_rad = v[2] * UMB_ARCSEC_RAD;
	eop->lod_s = 0.0;
	return 0;
}

void env_epoch_iso(const struct umb_time *t, char *buf, size_t len)
{
	struct umb_utc_cal c;
	if (umb_time_to_utc(t, &c, NULL)) {
		snprintf(buf, len, "?");
		return;
	}
	umb_snprintf_c(buf, len, "%04d-%02d-%02dT%02d:%02d:%09.6fZ", c.year, c.month, c.day, c.hour,
		 c.minute, floor(c.second * 1e6) / 1e6);
}

int env_epoch_position(const char *cmd, const char *utc, const char *mjd_tt, const char *r_text,
		       struct umb_time *t, double r_gcrf_m[3])
{
	if (!r_text) {
		tool_fail(cmd, "--r-gcrf is required (see --help)");
		return TOOL_EXIT_USAGE;
	}
	if (tool_parse_doubles(r_text, r_gcrf_m, 3)) {
		tool_fail(cmd, "--r-gcrf: expected X,Y,Z in metres (3 finite numbers), got '%s'", r_text);
		return TOOL_EXIT_USAGE;
	}
	if (!utc && !mjd_tt) {
		tool_fail(cmd, "--utc or --mjd-tt is required (see --help)");
		return TOOL_EXIT_USAGE;
	}
	return env_epoch_make(cmd, utc, mjd_tt, 0.0, t);
}

int env_parse_num(const char *cmd, const char *opt, const char *text, double *v)
{
	if (tool_parse_number(text, v)) {
		tool_fail(cmd, "%s: not a number: '%s'", opt, text);
		return -1;
	}
	return 0;
}
