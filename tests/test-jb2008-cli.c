/* umbra env jb2008 and atmosphere = jb2008 | auto in umbra sim:
 *  - env with all indices given equals the library's umb_jb2008_eval at the
 *    same point (Sun of umbra/ephem.h, GCRF right ascension), and the
 *    secondary published value (SatelliteToolbox's JB2008 port at 500 km);
 *  - env with the test's own SOLFSMY/DTCFILE files: the lagged indices and
 *    the interpolated dTc in the JSON;
 *  - umbra sim: the density channel at t = 0 equals umbra env jb2008 at that
 *    point; auto equals jb2008 above 125 km, NRLMSISE-00 below 115 km and
 *    their ln-rho blend between;
 *  - bad input: exit 2 naming the option/file:line/key, nothing on stdout or
 *    no output file. */
#include "testutil.h"
#include "test_csv.h"

#include <string.h>
#include <glib/gstdio.h>

#include "umbra/ephem.h"
#include "umbra/frames.h"
#include "umbra/jb2008.h"
#include "umbra/time.h"

static char *tmpdir;

#define IDX100 "--f107", "100", "--f107b", "100", "--s10", "100", "--s10b", "100", "--m10", "100", \
	"--m10b", "100", "--y10", "100", "--y10b", "100"

/* The library at the geodetic point (deg, deg, km) at a UTC epoch. */
static double lib_rho(const char *utc, double lat, double lon, double h_km, const struct umb_jb2008_indices *ix)
{
	struct umb_utc_cal cal;
	struct umb_time t;
	double r_e[3], r_i[3], r_s[3];
	struct umb_jb2008_point p;
	struct umb_jb2008_out o;
	g_assert_cmpint(umb_time_parse_utc(utc, &cal, NULL), ==, UMB_OK);
	g_assert_cmpint(umb_time_from_utc(&cal, 0, &t, NULL), ==, UMB_OK);
	g_assert_cmpint(umb_geodetic_to_ecef(lat * G_PI / 180, lon * G_PI / 180, h_km * 1e3, r_e, NULL), ==, UMB_OK);
	umb_frames_itrf_to_gcrf(&t, NULL, r_e, NULL, r_i, NULL);
	g_assert_cmpint(umb_sun_pos_gcrf(t.tt[0], t.tt[1], r_s, NULL), ==, UMB_OK);
	g_assert_cmpint(umb_jb2008_point_from_vectors(umb_time_mjd(t.utc), r_s, r_i, lat * G_PI / 180, h_km, &p, NULL),
			==, UMB_OK);
	g_assert_cmpint(umb_jb2008_eval(&p, ix, &o, NULL), ==, UMB_OK);
	return o.rho_kg_m3;
}

static void test_explicit(void)
{
	char *out = NULL, *err = NULL;
	int rc = umb_test_run(&out, &err, "env", "jb2008", "--utc", "2023-01-01T10:00:00", "--geodetic", "0,0,500",
			      IDX100, "--dtc", "85", "--json", NULL);
	g_assert_cmpint(rc, ==, 0);
	struct umb_jb2008_indices ix = { 100, 100, 100, 100, 100, 100, 100, 100, 85 };
	umb_assert_rel(umb_test_json_num(out, "rho_kg_m3"), lib_rho("2023-01-01T10:00:00", 0, 0, 500, &ix), 1e-14,
		       "env jb2008 = library");
	/* SatelliteToolboxAtmosphericModels.jl's port (it agrees with SET's Fortran to
	 * 0.5 % in rho and 0.6 K in T, its authors say; its own Sun and frames):
	 * 3.52089e-13 kg/m^3, T 923.19 K, T_inf 924.79 K.  Measured 1.4e-4, 0.02 K, 0.11 K
	 * (6.1e-4, 0.10 K, 0.23 K with GCRF's angles instead of those of date). */
	double rho = umb_test_json_num(out, "rho_kg_m3");
	umb_assert_rel(rho, 3.52089e-13, 5e-3, "JB2008 500 km vs SatelliteToolbox port");
	umb_assert_abs(umb_test_json_num(out, "t_K"), 923.19, 0.6, "JB2008 T vs SatelliteToolbox port");
	umb_assert_abs(umb_test_json_num(out, "t_exo_K"), 924.79, 0.6, "JB2008 T_inf vs SatelliteToolbox port");
	g_test_message("VALIDATION|JB2008 (umbra env jb2008), end to end|SatelliteToolbox.jl port, 500 km, indices 100, dTc 85 (port: 0.5 %% of SET's code)|1|%.2e|5e-03|rel",
		       fabs(rho / 3.52089e-13 - 1));
	g_free(out);
	g_free(err);
}

static char *write_file(const char *name, const char *text)
{
	char *path = g_build_filename(tmpdir, name, NULL);
	g_assert_true(g_file_set_contents(path, text, -1, NULL));
	return path;
}

/* 2024 days 60..69: index k (F10, F81c, S10, ... Y81c) of day d is 70 + 10 k + (d - 60);
 * dTc of day d, hour h = 30 d + h - 1800. */
static void own_files(char **sol, char **dtc, int bad_line)
{
	GString *s = g_string_new("# test file in the SOLFSMY.TXT layout\n# YYYY DDD JulianDay F10 F81c S10 S81c M10 M81c Y10 Y81c Ssrc\n");
	GString *d = g_string_new("");
	for (int day = 60; day < 70; day++) {
		char jd[32];
		g_ascii_formatd(jd, sizeof jd, "%.1f", 60310.0 + day - 1 + 2400001.0);
		g_string_append_printf(s, "  2024 %3d %s", day, jd);
		for (int k = 0; k < 8; k++)
			g_string_append_printf(s, " %d.0", 70 + 10 * k + day - 60);
		g_string_append(s, day == bad_line ? "\n" : " 1B11\n");
		g_string_append_printf(d, "DTC 2024 %3d", day);
		for (int h = 0; h < 24; h++)
			g_string_append_printf(d, " %d", 30 * day + h - 1800);
		g_string_append(d, "\n");
	}
	if (bad_line) { /* a row cut short */
		g_string_truncate(s, s->len - 1);
		g_string_truncate(s, s->len - 12);
		g_string_append(s, "\n");
	}
	*sol = write_file(bad_line ? "bad-SOLFSMY.TXT" : "SOLFSMY.TXT", s->str);
	*dtc = write_file("DTCFILE.TXT", d->str);
	g_string_free(s, TRUE);
	g_string_free(d, TRUE);
}

static void test_own_files(void)
{
	char *sol, *dtc, *out = NULL, *err = NULL;
	own_files(&sol, &dtc, 0);
	/* 2024-03-05 (day 65) 06:30 UTC */
	int rc = umb_test_run(&out, &err, "env", "jb2008", "--utc", "2024-03-05T06:30:00", "--geodetic", "10,20,400",
			      "--solfsmy", sol, "--dtcfile", dtc, NULL);
	g_assert_cmpint(rc, ==, 0);
	umb_assert_abs(umb_test_json_num(out, "f107_sfu"), 74, 0, "F10 of day - 1");
	umb_assert_abs(umb_test_json_num(out, "f107b_sfu"), 84, 0, "F81c of day - 1");
	umb_assert_abs(umb_test_json_num(out, "s10_sfu"), 94, 0, "S10 of day - 1");
	umb_assert_abs(umb_test_json_num(out, "s10b_sfu"), 104, 0, "S81c of day - 1");
	umb_assert_abs(umb_test_json_num(out, "m10_sfu"), 113, 0, "M10 of day - 2");
	umb_assert_abs(umb_test_json_num(out, "m10b_sfu"), 123, 0, "M81c of day - 2");
	umb_assert_abs(umb_test_json_num(out, "y10_sfu"), 130, 0, "Y10 of day - 5");
	umb_assert_abs(umb_test_json_num(out, "y10b_sfu"), 140, 0, "Y81c of day - 5");
	umb_assert_abs(umb_test_json_num(out, "dtc_K"), 30 * 65 + 6.5 - 1800, 1e-9, "dTc at 06:30");
	struct umb_jb2008_indices ix = { 74, 84, 94, 104, 113, 123, 130, 140, 156.5 };
	/* 1e-12: the reader's interpolated dTc may differ from 156.5 in the last bits */
	umb_assert_rel(umb_test_json_num(out, "rho_kg_m3"), lib_rho("2024-03-05T06:30:00", 10, 20, 400, &ix), 1e-12,
		       "env jb2008 with files = library");
	g_free(out);
	g_free(err);
	/* a given index overrides the file's */
	rc = umb_test_run(&out, &err, "env", "jb2008", "--utc", "2024-03-05T06:30:00", "--geodetic", "10,20,400",
			  "--solfsmy", sol, "--dtcfile", dtc, "--dtc", "0", "--s10", "100", NULL);
	g_assert_cmpint(rc, ==, 0);
	umb_assert_abs(umb_test_json_num(out, "dtc_K"), 0, 0, "--dtc overrides");
	umb_assert_abs(umb_test_json_num(out, "s10_sfu"), 100, 0, "--s10 overrides");
	g_free(out);
	g_free(err);
	/* outside the span: day 61 needs day 60 - 5 for Y10 */
	rc = umb_test_run(&out, &err, "env", "jb2008", "--utc", "2024-03-01T00:00:00", "--geodetic", "10,20,400",
			  "--solfsmy", sol, "--dtcfile", dtc, NULL);
	g_assert_cmpint(rc, ==, 2);
	g_assert_cmpstr(out, ==, "");
	g_assert_nonnull(strstr(err, "SOLFSMY.TXT"));
	g_free(out);
	g_free(err);
	g_free(sol);
	g_free(dtc);
	/* a short line: file:line */
	own_files(&sol, &dtc, 63);
	rc = umb_test_run(&out, &err, "env", "jb2008", "--utc", "2024-03-05T06:30:00", "--geodetic", "10,20,400",
			  "--solfsmy", sol, "--dtcfile", dtc, NULL);
	g_assert_cmpint(rc, ==, 2);
	g_assert_cmpstr(out, ==, "");
	g_assert_nonnull(strstr(err, "bad-SOLFSMY.TXT:6:"));
	g_free(out);
	g_free(err);
	g_free(sol);
	g_free(dtc);
}

static void test_bad_options(void)
{
	struct { const char *want; const char *geo; const char *extra; } c[] = {
		{ "outside the model's 90 .. 2500 km", "10,20,80", "--dtc" },
		{ "--geodetic", "10,20", "--dtc" },
		{ "--dtc is required", "10,20,400", NULL },
		{ "--y10: not a number", "10,20,400", "--y10" },
	};
	for (size_t i = 0; i < G_N_ELEMENTS(c); i++) {
		char *out = NULL, *err = NULL;
		int rc;
		if (c[i].extra && !strcmp(c[i].extra, "--y10"))
			rc = umb_test_run(&out, &err, "env", "jb2008", "--utc", "2024-03-05T06:30:00", "--geodetic", c[i].geo,
					  IDX100, "--y10", "x1", "--dtc", "0", NULL);
		else if (c[i].extra)
			rc = umb_test_run(&out, &err, "env", "jb2008", "--utc", "2024-03-05T06:30:00", "--geodetic", c[i].geo,
					  IDX100, "--dtc", "0", NULL);
		else
			rc = umb_test_run(&out, &err, "env", "jb2008", "--utc", "2024-03-05T06:30:00", "--geodetic", c[i].geo,
					  IDX100, NULL);
		if (rc != 2 || !strstr(err, c[i].want) || *out)
			g_error("case %zu: expected exit 2 and '%s', got %d: %s", i, c[i].want, rc, err);
		g_free(out);
		g_free(err);
	}
}

/* indices outside JB2008's ranges given as options: exit 2 naming the option */
static void test_option_ranges(void)
{
	static const char *const c[][3] = {
		{ "--f107", "500", "--f107: jb2008: F10 = 500 sfu is outside JB2008's 40 .. 400 sfu" },
		{ "--s10b", "39", "--s10b: jb2008: S10B = 39 sfu is outside" },
		{ "--y10", "0", "--y10: jb2008: Y10 = 0 sfu is outside" },
		{ "--dtc", "-3", "--dtc: jb2008: dTc = -3 K is outside JB2008's 0 .. 1000 K" },
		{ "--dtc", "1000.5", "--dtc: jb2008: dTc = 1000.5 K is outside" },
	};
	for (size_t i = 0; i < G_N_ELEMENTS(c); i++) {
		char *out = NULL, *err = NULL;
		/* the later option wins (GLib): the bad value after the good ones */
		int rc = umb_test_run(&out, &err, "env", "jb2008", "--utc", "2024-03-05T06:30:00", "--geodetic",
				      "10,20,400", IDX100, "--dtc", "0", c[i][0], c[i][1], NULL);
		if (rc != 2 || !strstr(err, c[i][2]) || *out)
			g_error("%s %s: expected exit 2 and '%s', got %d: %s", c[i][0], c[i][1], c[i][2], rc, err);
		g_free(out);
		g_free(err);
	}
}

static const char *scen_text =
	"[simulation]\nepoch = 2024-03-05T06:30:00\nduration_s = 120\nstep_s = 10\n"
	"[environment]\natmosphere = %s\nmagnetic = none\njb2008_indices_sfu = 150,140,145,138,150,141,160,139\njb2008_dtc_K = 40\n%s"
	"[output]\nfile = out.csv\nevery = 1\nchannels = time,r_i,density\n"
	"[spacecraft]\nmass_kg = 10\ninertia_kgm2 = 1,1,1\ndisturbances = gg\n"
	"[orbit]\ntype = elements\na_m = %s\ne = 0.001\ni_deg = 51.6\nraan_deg = 30\nargp_deg = 0\nnu_deg = 0\n"
	"[attitude]\ntype = lvlh\nw_b_rad_s = 0, 0, 0\n";

/* Run a scenario; returns the rows of the CSV (time, r_i x3, density). */
static GArray *run_sim(const char *name, const char *atm, const char *extra, const char *a_m, int want_rc,
		       const char *want_err)
{
	char *text = g_strdup_printf(scen_text, atm, extra, a_m);
	char *scen = write_file(name, text);
	char *outdir = g_strdup_printf("%s/%s.out", tmpdir, name);
	char *e = NULL;
	int rc = umb_test_run(NULL, &e, "sim", scen, "-o", outdir, "--quiet", NULL);
	char *csv = g_build_filename(outdir, "out.csv", NULL);
	GArray *rows = g_array_new(FALSE, FALSE, sizeof(double));
	if (rc != want_rc || (want_err && !strstr(e, want_err)))
		g_error("%s: expected exit %d '%s', got %d: %s", name, want_rc, want_err ? want_err : "", rc, e);
	if (rc == 0) {
		char *data = NULL;
		g_assert_true(g_file_get_contents(csv, &data, NULL, NULL));
		char **lines = g_strsplit(data, "\n", -1);
		for (int i = 0; lines[i]; i++) {
			double v[5];
			if (lines[i][0] == '#' || lines[i][0] == 't' || !lines[i][0])
				continue;
			if (umb_test_sscanf_c(lines[i], "%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3], &v[4]) == 5)
				g_array_append_vals(rows, v, 5);
		}
		g_strfreev(lines);
		g_free(data);
	} else {
		g_assert_false(g_file_test(csv, G_FILE_TEST_EXISTS));
	}
	g_free(csv);
	g_free(e);
	g_free(outdir);
	g_free(scen);
	g_free(text);
	return rows;
}

static void test_sim(void)
{
	GArray *jb = run_sim("jb.ini", "jb2008", "", "6778137", 0, NULL);
	GArray *au = run_sim("auto.ini", "auto", "", "6778137", 0, NULL);
	g_assert_cmpuint(jb->len, >=, 5 * 10);
	g_assert_cmpuint(jb->len, ==, au->len);
	for (guint i = 0; i < jb->len; i++)
		g_assert_true(g_array_index(jb, double, i) == g_array_index(au, double, i));
	/* t = 0: the density channel equals umbra env jb2008 at that point */
	const double *r0 = &g_array_index(jb, double, 1);
	struct umb_utc_cal cal;
	struct umb_time t;
	double r_e[3], lat, lon, h;
	g_assert_cmpint(umb_time_parse_utc("2024-03-05T06:30:00", &cal, NULL), ==, UMB_OK);
	g_assert_cmpint(umb_time_from_utc(&cal, 0, &t, NULL), ==, UMB_OK);
	umb_frames_gcrf_to_itrf(&t, NULL, r0, NULL, r_e, NULL);
	g_assert_cmpint(umb_ecef_to_geodetic(r_e, &lat, &lon, &h, NULL), ==, UMB_OK);
	char *geo = umb_test_strdup_printf_c("%.17g,%.17g,%.17g", lat * 180 / G_PI, lon * 180 / G_PI, h / 1e3);
	char *out = NULL, *err = NULL;
	int rc = umb_test_run(&out, &err, "env", "jb2008", "--utc", "2024-03-05T06:30:00", "--geodetic", geo,
			      "--f107", "150", "--f107b", "140", "--s10", "145", "--s10b", "138", "--m10", "150",
			      "--m10b", "141", "--y10", "160", "--y10b", "139", "--dtc", "40", NULL);
	g_assert_cmpint(rc, ==, 0);
	umb_assert_rel(g_array_index(jb, double, 4), umb_test_json_num(out, "rho_kg_m3"), 1e-9, "sim density = env jb2008 at t = 0");
	g_free(out);
	g_free(err);
	g_free(geo);
	g_array_free(jb, TRUE);
	g_array_free(au, TRUE);
	/* auto below 115 km is NRLMSISE-00: a 110 km circular orbit (decays, 120 s only) */
	GArray *lo = run_sim("low-auto.ini", "auto", "", "6488137", 0, NULL);
	GArray *ms = run_sim("low-msis.ini", "nrlmsise00", "", "6488137", 0, NULL);
	g_assert_cmpuint(lo->len, ==, ms->len);
	for (guint i = 0; i < lo->len; i++)
		g_assert_true(g_array_index(lo, double, i) == g_array_index(ms, double, i));
	g_array_free(lo, TRUE);
	g_array_free(ms, TRUE);
	/* inside the blend (115..125 km): auto = exp((1 - w) ln rho_msis + w ln rho_jb2008)
	 * of the two models' own runs at t = 0 (same state), 1e-12 */
	GArray *bm = run_sim("blend-msis.ini", "nrlmsise00", "", "6505000", 0, NULL);
	GArray *bj = run_sim("blend-jb.ini", "jb2008", "", "6505000", 0, NULL);
	GArray *ba = run_sim("blend-auto.ini", "auto", "", "6505000", 0, NULL);
	{
		const double *rb = &g_array_index(ba, double, 1);
		umb_frames_gcrf_to_itrf(&t, NULL, rb, NULL, r_e, NULL);
		g_assert_cmpint(umb_ecef_to_geodetic(r_e, &lat, &lon, &h, NULL), ==, UMB_OK);
		double w = umb_jb2008_auto_weight(h / 1e3);
		g_test_message("blend run: %.3f km at t = 0, weight of JB2008 %.4f", h / 1e3, w);
		g_assert_true(w > 0.05 && w < 0.95);
		double want = umb_jb2008_auto_blend(h / 1e3, g_array_index(bm, double, 4), g_array_index(bj, double, 4));
		umb_assert_rel(g_array_index(ba, double, 4), want, 1e-12, "auto in the blend = the blend of the two runs");
		g_assert_true(g_array_index(ba, double, 4) != g_array_index(bm, double, 4));
	}
	g_array_free(bm, TRUE);
	g_array_free(bj, TRUE);
	g_array_free(ba, TRUE);
	/* bad input */
	char *sol, *dtc;
	own_files(&sol, &dtc, 0);
	char *x = g_strdup_printf("jb2008_dtcfile = %s\n", dtc);
	g_array_free(run_sim("dtc-only.ini", "jb2008", x, "6778137", 2, "jb2008_dtcfile needs jb2008_solfsmy"), TRUE);
	g_free(x);
	x = g_strdup_printf("jb2008_solfsmy = %s\njb2008_dtcfile = %s\n", sol, dtc);
	/* the files end with day 69: a run on day 75 is refused up front */
	char *text = g_strdup_printf(scen_text, "jb2008", x, "6778137");
	char *late = g_strdup(text);
	char *p = strstr(late, "2024-03-05");
	memcpy(p, "2024-03-15", 10);
	char *scen = write_file("late.ini", late);
	char *e = NULL;
	char *od = g_build_filename(tmpdir, "late.out", NULL);
	rc = umb_test_run(NULL, &e, "sim", scen, "-o", od, "--quiet", NULL);
	if (rc != 2 || !strstr(e, "jb2008_solfsmy"))
		g_error("late run: expected exit 2 naming jb2008_solfsmy, got %d: %s", rc, e);
	g_free(e);
	g_free(od);
	g_free(scen);
	g_free(late);
	g_free(text);
	/* inside the files: runs */
	g_array_free(run_sim("files.ini", "jb2008", x, "6778137", 0, NULL), TRUE);
	/* a missing value (SET's 0.0) strictly inside the run (F10 of day 66,
	 * needed from day 67 on): refused before the first step with its
	 * file:line:column, nothing written (it used to stop the run there) */
	{
		char *sol_text = NULL;
		g_assert_true(g_file_get_contents(sol, &sol_text, NULL, NULL));
		char *row = strstr(sol_text, "  2024  66 ");
		g_assert_nonnull(row);
		char *f10 = strstr(row, " 76.0 ");
		g_assert_nonnull(f10);
		memcpy(f10, "  0.0 ", 6);
		char *gap = write_file("gap-SOLFSMY.TXT", sol_text);
		char *xg = g_strdup_printf("jb2008_solfsmy = %s\njb2008_dtcfile = %s\n", gap, dtc);
		char *tg = g_strdup_printf(scen_text, "jb2008", xg, "6778137");
		char *p2 = strstr(tg, "duration_s = 120");
		g_assert_nonnull(p2);
		memcpy(p2, "duration_s = 3e5", 16); /* to day 68, 17:50: day 66 is needed only inside */
		char *sg = write_file("gap.ini", tg), *og = g_build_filename(tmpdir, "gap.out", NULL);
		char *eg = NULL;
		rc = umb_test_run(NULL, &eg, "sim", sg, "-o", og, "--quiet", NULL);
		if (rc != 2 || !strstr(eg, "gap-SOLFSMY.TXT:9:") || !strstr(eg, "missing"))
			g_error("gap run: expected exit 2 naming gap-SOLFSMY.TXT:9:, got %d: %s", rc, eg);
		char *csv = g_build_filename(og, "out.csv", NULL);
		g_assert_false(g_file_test(csv, G_FILE_TEST_EXISTS));
		for (char **q = (char *[]){ sol_text, gap, xg, tg, sg, og, eg, csv, NULL }; *q; q++)
			g_free(*q);
	}
	g_free(x);
	g_free(sol);
	g_free(dtc);
	/* a short row in the scenario's file: its file:line and the key */
	own_files(&sol, &dtc, 63);
	x = g_strdup_printf("jb2008_solfsmy = %s\n", sol);
	g_array_free(run_sim("bad-file.ini", "auto", x, "6778137", 2, "bad-SOLFSMY.TXT:6:"), TRUE);
	g_array_free(run_sim("bad-file2.ini", "auto", x, "6778137", 2, "[environment] jb2008_solfsmy"), TRUE);
	g_free(x);
	g_free(sol);
	g_free(dtc);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	tmpdir = g_dir_make_tmp("umbra-jb2008-cli-XXXXXX", NULL);
	g_test_add_func("/jb2008-cli/explicit", test_explicit);
	g_test_add_func("/jb2008-cli/own-files", test_own_files);
	g_test_add_func("/jb2008-cli/bad-options", test_bad_options);
	g_test_add_func("/jb2008-cli/option-ranges", test_option_ranges);
	g_test_add_func("/jb2008-cli/sim", test_sim);
	int rc = g_test_run();
	char *cmd = g_strdup_printf("rm -rf '%s'", tmpdir);
	if (system(cmd)) {}
	g_free(cmd);
	return rc;
}
