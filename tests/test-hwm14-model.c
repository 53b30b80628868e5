/* HWM14 wind model against NRL's published checkhwm14 output (gfortran,
 * tests/data/hwm14/checkhwm14_gfortran.txt): the height, latitude, local-time,
 * longitude, day-of-year and ap profiles (quiet, disturbed and total winds)
 * and the three DWM07 profiles in magnetic coordinates.  Tolerance 1e-3 m/s:
 * the file prints 3 decimals (rounding 5e-4) and NRL states that compilers
 * differ by about 1e-4 m/s.  A second case moves single coefficients of each
 * part of the model and checks the reference then fails, so the comparison
 * would catch a misplaced coefficient. */
#include "umbra/hwm14.h"
#include "../lib/rt/hwm14_internal.h"
#include "testutil.h"

#include <string.h>

#define TOL_M_S 1e-3

static struct umb_hwm14 *load(void)
{
	char *q = umb_test_src_path("data/atmosphere/hwm/hwm123114.bin");
	char *w = umb_test_src_path("data/atmosphere/hwm/dwm07b104i.dat");
	char *g = umb_test_src_path("data/atmosphere/hwm/gd2qd.dat");
	struct umb_hwm14 *m = NULL;
	struct umb_err err = { 0 };
	if (umb_hwm14_new(q, w, g, &m, &err))
		g_error("umb_hwm14_new: %s", err.msg);
	g_free(q);
	g_free(w);
	g_free(g);
	return m;
}

/* One profile of the reference file: fixed inputs from its header line,
 * the varied one named by the column header, rows of 7 (or 3) numbers. */
struct profile {
	char title[64];
	char var[16];
	double day, ut_h, alt_km, glat, glon, ap, mlt, mlat, kp;
	int dwm; /* magnetic-coordinate profile: rows of var, mer, zon */
	int nrow;
	double row[32][7];
};

static double header_value(const char *line, const char *key, double dflt)
{
	char pat[32];
	snprintf(pat, sizeof pat, "%s=", key);
	const char *p = line;
	while ((p = strstr(p, pat))) {
		if (p == line || p[-1] == ' ' || p[-1] == ',') {
			char *end;
			double v = g_ascii_strtod(p + strlen(pat), &end);
			g_assert_true(end != p + strlen(pat));
			return v;
		}
		p++;
	}
	return dflt;
}

static int read_profiles(struct profile *out, int max)
{
	char *path = umb_test_src_path("tests/data/hwm14/checkhwm14_gfortran.txt"), *text;
	g_assert_true(g_file_get_contents(path, &text, NULL, NULL));
	char **lines = g_strsplit(text, "\n", -1);
	int np = 0;
	for (int i = 0; lines[i]; i++) {
		char *t = g_strstrip(g_strdup(lines[i]));
		int is_title = g_str_has_suffix(t, "profile");
		if (is_title) {
			g_assert_cmpint(np, <, max);
			struct profile *pr = &out[np++];
			memset(pr, 0, sizeof *pr);
			g_strlcpy(pr->title, t, sizeof pr->title);
			pr->dwm = g_str_has_prefix(t, "dwm:");
			const char *h = lines[++i];
			g_assert_nonnull(h);
			pr->day = header_value(h, "day", NAN);
			pr->ut_h = header_value(h, "ut", NAN);
			pr->alt_km = header_value(h, "alt", NAN);
			pr->glat = header_value(h, "glat", NAN);
			pr->glon = header_value(h, "glon", NAN);
			pr->ap = header_value(h, "ap", NAN);
			pr->mlt = header_value(h, "mlt", NAN);
			pr->mlat = header_value(h, "mlat", NAN);
			pr->kp = header_value(h, "kp", NAN);
			/* column header(s) up to the one naming the varied input */
			for (;;) {
				char *c = g_strstrip(g_strdup(lines[++i]));
				int got = umb_test_sscanf_c(c, "%15s", pr->var) == 1 && strcmp(pr->var, "quiet") != 0;
				g_free(c);
				if (got)
					break;
			}
			for (;;) {
				const char *r = lines[i + 1];
				double v[7];
				int n = r ? umb_test_sscanf_c(r, "%lf %lf %lf %lf %lf %lf %lf", &v[0], &v[1], &v[2],
							      &v[3], &v[4], &v[5], &v[6])
					  : 0;
				if (n != (pr->dwm ? 3 : 7))
					break;
				g_assert_cmpint(pr->nrow, <, 32);
				memcpy(pr->row[pr->nrow++], v, sizeof v);
				i++;
			}
		}
		g_free(t);
	}
	g_strfreev(lines);
	g_free(text);
	g_free(path);
	return np;
}

/* The model at one row; returns the 6 (or 2) values in the file's order. */
static void model_row(const struct umb_hwm14 *m, const struct profile *pr, double x, double out[6])
{
	if (pr->dwm) {
		double mlt = pr->mlt, mlat = pr->mlat, kp = pr->kp;
		if (!strcmp(pr->var, "mlat"))
			mlat = x;
		else if (!strcmp(pr->var, "mlt"))
			mlt = x;
		else if (!strcmp(pr->var, "kp"))
			kp = x;
		else
			g_error("unknown DWM column %s", pr->var);
		umb_hwm14_dwm_magnetic(m, mlt, mlat, kp, &out[0], &out[1]);
		return;
	}
	double day = pr->day, alt = pr->alt_km, glat = pr->glat, glon = pr->glon, ap = pr->ap;
	double ut_h = pr->ut_h;
	if (!strcmp(pr->var, "alt"))
		alt = x;
	else if (!strcmp(pr->var, "glat"))
		glat = x;
	else if (!strcmp(pr->var, "glon"))
		glon = x;
	else if (!strcmp(pr->var, "day"))
		day = x;
	else if (!strcmp(pr->var, "ap"))
		ap = x;
	else if (!strcmp(pr->var, "stl"))
		ut_h = x - glon / 15.0; /* checkhwm14: UT from the local time, not wrapped */
	else
		g_error("unknown column %s", pr->var);
	struct umb_hwm14_wind w;
	struct umb_err err = { 0 };
	if (umb_hwm14_eval(m, day, ut_h * 3600.0, alt, glat, glon, ap, &w, &err))
		g_error("%s", err.msg);
	double v[6] = { w.quiet_meridional_m_s,	    w.quiet_zonal_m_s, w.disturbed_meridional_m_s,
			w.disturbed_zonal_m_s, w.meridional_m_s,  w.zonal_m_s };
	memcpy(out, v, sizeof v);
}

/* Largest |model - reference| over all rows (m/s); *rows counts them. */
static double max_diff(const struct umb_hwm14 *m, const struct profile *pr, int np, int verbose,
		       int *rows)
{
	double worst = 0;
	int nr = 0;
	for (int k = 0; k < np; k++)
		for (int r = 0; r < pr[k].nrow; r++, nr++) {
			double got[6];
			model_row(m, &pr[k], pr[k].row[r][0], got);
			int nv = pr[k].dwm ? 2 : 6;
			for (int j = 0; j < nv; j++) {
				double d = fabs(got[j] - pr[k].row[r][1 + j]);
				if (verbose && d > TOL_M_S)
					g_printerr("%s: %s = %g: value %d: got %.4f, NRL %.3f\n", pr[k].title,
						   pr[k].var, pr[k].row[r][0], j, got[j], pr[k].row[r][1 + j]);
				if (d > worst)
					worst = d;
			}
		}
	if (rows)
		*rows = nr;
	return worst;
}

static void test_checkhwm14(void)
{
	struct umb_hwm14 *m = load();
	static struct profile pr[12];
	int np = read_profiles(pr, 12);
	g_assert_cmpint(np, ==, 9);
	/* the file's six geographic profiles come first, then the three DWM07 ones */
	for (int k = 0; k < np; k++)
		g_assert_cmpint(pr[k].dwm, ==, k >= 6);
	int rows_geo = 0, rows_dwm = 0;
	double worst_geo = max_diff(m, pr, 6, 1, &rows_geo);
	double worst_dwm = max_diff(m, pr + 6, np - 6, 1, &rows_dwm);
	g_assert_cmpint(rows_geo, ==, 17 + 19 + 17 + 19 + 19 + 14);
	g_assert_cmpint(rows_dwm, ==, 19 + 17 + 19);
	g_test_message("VALIDATION|HWM14 winds (quiet, DWM07 disturbed, total)|NRL checkhwm14 gfortran output: "
		       "height, latitude, local-time, longitude, day, ap profiles (x 6 values)|%d|%.2e|1e-3|m/s",
		       rows_geo * 6, worst_geo);
	g_test_message("VALIDATION|DWM07 in magnetic coordinates|NRL checkhwm14 gfortran output: QD latitude, "
		       "MLT, Kp profiles (x 2 values)|%d|%.2e|1e-3|m/s",
		       rows_dwm * 2, worst_dwm);
	umb_assert_abs(worst_geo, 0.0, TOL_M_S, "HWM14 vs NRL checkhwm14 (m/s)");
	umb_assert_abs(worst_dwm, 0.0, TOL_M_S, "DWM07 vs NRL checkhwm14 (m/s)");
	umb_hwm14_free(m);
}

/* Move one coefficient by 1 m/s and require the reference comparison to fail:
 * the first and last coefficient of the zonal mean, the waves and the tides
 * at a level the profiles reach, and DWM07 terms of each kind. */
static void test_sensitivity(void)
{
	struct umb_hwm14 *m = load();
	static struct profile pr[12];
	int np = read_profiles(pr, 12);
	struct umb_hwm14_data *d = m->d;
	/* level 28 (weight > 0 above 155 km: the 200-400 km rows): 80 zonal-mean
	 * coefficients, 300 of waves, 420 of tides */
	const int lev = 28, probes[] = { 0, 1, 79, 80, 83, 379, 380, 383, 799 };
	for (size_t i = 0; i < G_N_ELEMENTS(probes); i++) {
		double *c = &d->mparm[(size_t)lev * d->nbf + probes[i]];
		double keep = *c;
		*c += 1.0;
		double worst = max_diff(m, pr, np, 0, NULL);
		*c = keep;
		if (!(worst > 10 * TOL_M_S))
			g_error("coefficient %d of level %d moved by 1: reference still met (%.2e)", probes[i],
				lev, worst);
	}
	const int dprobes[] = { 0, 1, 150, 299 };
	for (size_t i = 0; i < G_N_ELEMENTS(dprobes); i++) {
		double *c = &d->dwm_coeff[dprobes[i]];
		double keep = *c;
		*c += 1.0;
		double worst = max_diff(m, pr, np, 0, NULL);
		*c = keep;
		if (!(worst > 10 * TOL_M_S))
			g_error("DWM07 coefficient %d moved by 1: reference still met (%.2e)", dprobes[i], worst);
	}
	g_assert_cmpfloat(max_diff(m, pr, np, 0, NULL), <=, TOL_M_S);
	umb_hwm14_free(m);
}

/* Swap each pair of neighbouring coefficients (those differing by 0.5 m/s or
 * more) of the two levels that carry the winds above 200 km, and of the
 * DWM07 terms: every swap must break the agreement with the reference (the
 * basis ordering is pinned down there; the lower levels are sampled by fewer
 * reference points). */
static void test_swaps(void)
{
	struct umb_hwm14 *m = load();
	static struct profile pr[12];
	int np = read_profiles(pr, 12);
	struct umb_hwm14_data *d = m->d;
	int tried = 0;
	for (int lev = d->nlev - d->p - 2; lev < d->nlev - d->p; lev++)
		for (int i = 0; i + 1 < d->nb[lev]; i++) {
			double *c = &d->mparm[(size_t)lev * d->nbf + i], a = c[0], b = c[1];
			if (fabs(a - b) < 0.5)
				continue;
			c[0] = b;
			c[1] = a;
			double worst = max_diff(m, pr, np, 0, NULL);
			c[0] = a;
			c[1] = b;
			tried++;
			if (!(worst > TOL_M_S))
				g_error("level %d: coefficients %d and %d swapped, reference still met", lev, i, i + 1);
		}
	for (int i = 0; i + 1 < d->dwm_nterm; i++) {
		double *c = &d->dwm_coeff[i], a = c[0], b = c[1];
		if (fabs(a - b) < 0.5)
			continue;
		c[0] = b;
		c[1] = a;
		double worst = max_diff(m, pr, np, 0, NULL);
		c[0] = a;
		c[1] = b;
		tried++;
		if (!(worst > TOL_M_S))
			g_error("DWM07 terms %d and %d swapped, reference still met", i, i + 1);
	}
	g_test_message("%d neighbour swaps, all detected", tried);
	umb_hwm14_free(m);
}

/* Properties the reference does not print: quiet winds independent of ap,
 * ap < 0 gives quiet winds only, bad inputs refused with the output untouched. */
static void test_properties(void)
{
	struct umb_hwm14 *m = load();
	struct umb_hwm14_wind a, b, c;
	struct umb_err err = { 0 };
	g_assert_cmpint(umb_hwm14_eval(m, 100, 3600, 300, 10, 20, 5, &a, &err), ==, UMB_OK);
	g_assert_cmpint(umb_hwm14_eval(m, 100, 3600, 300, 10, 20, 200, &b, &err), ==, UMB_OK);
	g_assert_cmpint(umb_hwm14_eval(m, 100, 3600, 300, 10, 20, -1, &c, &err), ==, UMB_OK);
	g_assert_cmpfloat(a.quiet_zonal_m_s, ==, b.quiet_zonal_m_s);
	g_assert_cmpfloat(a.quiet_meridional_m_s, ==, c.quiet_meridional_m_s);
	g_assert_cmpfloat(c.disturbed_zonal_m_s, ==, 0.0);
	g_assert_cmpfloat(c.zonal_m_s, ==, c.quiet_zonal_m_s);
	g_assert_cmpfloat(a.zonal_m_s, ==, a.quiet_zonal_m_s + a.disturbed_zonal_m_s);
	struct umb_hwm14_wind keep = c;
	g_assert_cmpint(umb_hwm14_eval(m, 100, 3600, -1, 10, 20, 5, &c, &err), ==, UMB_ERR_RANGE);
	g_assert_nonnull(strstr(err.msg, "altitude"));
	g_assert_cmpint(umb_hwm14_eval(m, 100, 3600, 100, 91, 20, 5, &c, &err), ==, UMB_ERR_RANGE);
	g_assert_nonnull(strstr(err.msg, "latitude"));
	g_assert_cmpint(umb_hwm14_eval(m, NAN, 3600, 100, 0, 20, 5, &c, &err), ==, UMB_ERR_RANGE);
	g_assert_true(memcmp(&keep, &c, sizeof c) == 0);
	/* NRL's ap -> Kp table */
	umb_assert_abs(umb_hwm14_ap_to_kp(80), 6.0, 1e-15, "Kp(ap 80)");
	umb_assert_abs(umb_hwm14_ap_to_kp(400), 9.0, 1e-15, "Kp(ap 400)");
	umb_assert_abs(umb_hwm14_ap_to_kp(3.5), (2 + 0.5) / 3.0, 1e-15, "Kp(ap 3.5)");
	/* continuity across the 200 km transition of the vertical profile */
	g_assert_cmpint(umb_hwm14_eval(m, 100, 3600, 200 - 1e-9, 10, 20, -1, &a, &err), ==, UMB_OK);
	g_assert_cmpint(umb_hwm14_eval(m, 100, 3600, 200 + 1e-9, 10, 20, -1, &b, &err), ==, UMB_OK);
	umb_assert_abs(a.zonal_m_s, b.zonal_m_s, 1e-6, "zonal wind across 200 km");
	umb_assert_abs(a.meridional_m_s, b.meridional_m_s, 1e-6, "meridional wind across 200 km");
	umb_hwm14_free(m);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/hwm14/model/checkhwm14", test_checkhwm14);
	g_test_add_func("/hwm14/model/sensitivity", test_sensitivity);
	g_test_add_func("/hwm14/model/swaps", test_swaps);
	g_test_add_func("/hwm14/model/properties", test_properties);
	return g_test_run();
}
