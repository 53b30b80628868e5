/* umbra env hwm: the JSON keys and NRL's checkhwm14 values at one point
 * (height profile, 400 km: day 150, 12 h UT, 45 S 85 W, ap 80; 3 decimals,
 * tolerance 1e-3 m/s), quiet winds only without --ap, and bad options
 * refused with exit 2 naming the option. */
#include <string.h>

#include <glib.h>

#include "testutil.h"
#include "test_csv.h"

static void test_nrl_point(void)
{
	char *out = NULL;
	g_assert_cmpint(umb_test_run(&out, NULL, "env", "hwm", "--model", "14", "--doy", "150", "--sec", "43200",
				     "--alt-km", "400", "--lat", "-45", "--lon", "-85", "--ap", "80", "--json", NULL),
			==, 0);
	umb_assert_abs(umb_test_json_num(out, "quiet_meridional_m_s"), 6.702, 1e-3, "quiet meridional (m/s)");
	umb_assert_abs(umb_test_json_num(out, "quiet_zonal_m_s"), -81.981, 1e-3, "quiet zonal (m/s)");
	umb_assert_abs(umb_test_json_num(out, "disturbed_meridional_m_s"), 44.558, 1e-3, "disturbed meridional (m/s)");
	umb_assert_abs(umb_test_json_num(out, "disturbed_zonal_m_s"), -18.965, 1e-3, "disturbed zonal (m/s)");
	umb_assert_abs(umb_test_json_num(out, "meridional_m_s"), 51.259, 1e-3, "meridional (m/s)");
	umb_assert_abs(umb_test_json_num(out, "zonal_m_s"), -100.946, 1e-3, "zonal (m/s)");
	umb_assert_abs(umb_test_json_num(out, "kp"), 6.0, 1e-12, "Kp of ap 80");
	g_assert_true(umb_test_json_num(out, "mlt_h") >= 0 && umb_test_json_num(out, "mlt_h") < 24);
	g_free(out);
	/* no --ap: quiet winds only */
	g_assert_cmpint(umb_test_run(&out, NULL, "env", "hwm", "--doy", "150", "--sec", "43200", "--alt-km", "400",
				     "--lat", "-45", "--lon", "-85", NULL), ==, 0);
	umb_assert_abs(umb_test_json_num(out, "meridional_m_s"), 6.702, 1e-3, "quiet-only meridional (m/s)");
	g_assert_cmpfloat(umb_test_json_num(out, "disturbed_zonal_m_s"), ==, 0.0);
	g_assert_null(strstr(out, "\"kp\""));
	g_free(out);
}

static void test_bad(void)
{
	const char *base[] = { "--doy", "150", "--sec", "43200", "--alt-km", "400", "--lat", "-45", "--lon", "-85" };
	struct {
		const char *opt, *val, *msg;
	} bad[] = {
		{ "--alt-km", "-1", "--alt-km -1: below the model's range" },
		{ "--lat", "91", "--lat 91: outside -90..90" },
		{ "--ap", "500", "--ap 500: outside 0..400" },
		{ "--doy", "0", "--doy 0: outside 1..366" },
		{ "--sec", "1e6", "--sec 1e6: outside" },
		{ "--lon", "1x", "--lon: not a number" },
		{ "--f107", "150", "options of --model 93" },
		{ "--model", "07", "--model: unknown model '07'" },
	};
	for (size_t i = 0; i < G_N_ELEMENTS(bad); i++) {
		const char *args[32] = { "env", "hwm" };
		int n = 2;
		for (size_t k = 0; k < G_N_ELEMENTS(base); k += 2)
			if (strcmp(base[k], bad[i].opt)) {
				args[n++] = base[k];
				args[n++] = base[k + 1];
			}
		args[n++] = bad[i].opt;
		args[n++] = bad[i].val;
		args[n] = NULL;
		char *out = NULL, *err = NULL;
		int rc = umb_test_run_argv(&out, &err, args);
		if (rc != 2 || !strstr(err, bad[i].msg) || *out)
			g_error("%s %s: expected exit 2, '%s' and no output; got %d: %s%s", bad[i].opt, bad[i].val,
				bad[i].msg, rc, err, out);
		g_free(out);
		g_free(err);
	}
	char *err = NULL;
	g_assert_cmpint(umb_test_run(NULL, &err, "env", "hwm", "--doy", "150", NULL), ==, 2);
	g_assert_nonnull(strstr(err, "are required"));
	g_free(err);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/hwm14-cli/nrl-point", test_nrl_point);
	g_test_add_func("/hwm14-cli/bad", test_bad);
	return g_test_run();
}
