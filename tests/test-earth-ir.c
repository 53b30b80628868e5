/* Earth infrared with the materials' infrared optical properties (issue 12):
 * umb_surface_ir (Kirchhoff: absorptivity = emissivity, the rest reflected
 * in the solar specular:diffuse ratio), umbra tables --band ir against the
 * closed-form flat plate (HPS Eq. 1 with the infrared c_s, c_d), and
 * umbra sim pushing the infrared through ir_table. */
#include <glib.h>
#include <glib/gstdio.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "umbra/material.h"
#include "umbra/table.h"
#include "testutil.h"

static char *tmpdir;

static char *tmp(const char *name)
{
	return g_build_filename(tmpdir, name, NULL);
}

static void write_file(const char *path, const char *text)
{
	g_assert_true(g_file_set_contents(path, text, -1, NULL));
}

/* Kirchhoff's law and the ratio rule, by hand. */
static void test_surface_ir(void)
{
	struct umb_surface s, ir;
	umb_surface_default(&s);
	s.specular = 0.3;
	s.diffuse = 0.5;
	s.absorptivity = 0.2;
	s.emissivity = 0.6;
	umb_surface_ir(&s, &ir);
	umb_assert_abs(ir.absorptivity, 0.6, 1e-15, "IR absorptivity = emissivity");
	umb_assert_abs(ir.specular, 0.4 * 0.3 / 0.8, 1e-15, "IR specular");
	umb_assert_abs(ir.diffuse, 0.4 * 0.5 / 0.8, 1e-15, "IR diffuse");
	umb_assert_abs(ir.emissivity, 0.6, 0, "emissivity kept");
	/* a black solar absorber reflects its 1 - e diffusely */
	s.specular = s.diffuse = 0.0;
	s.emissivity = 0.85;
	umb_surface_ir(&s, &s);
	umb_assert_abs(s.specular, 0.0, 0, "black: no IR specular");
	umb_assert_abs(s.diffuse, 0.15, 1e-15, "black: IR diffuse 1 - e");
	umb_assert_abs(s.absorptivity, 0.85, 0, "black: IR absorptivity");
}

/* a 2 m x 0.5 m plate in z = 0, normal +z */
static const char *PLATE = "v 0 0 0\nv 2 0 0\nv 2 0.5 0\nv 0 0.5 0\nf 1 2 3\nf 1 3 4\n";

/* The plate's IR table at every node equals the closed form of HPS Eq. 1,
 * F = -A cos t [(1 - c_s) u + 2 (c_s cos t + c_d / 3) n] with the infrared
 * c_s = (1 - e) c_s0 / (c_s0 + c_d0), c_d = (1 - e) c_d0 / (c_s0 + c_d0);
 * exact shadows, so only rounding separates them (tolerance 1e-12 m^2). */
static void test_plate_ir_table(void)
{
	char *mesh = tmp("plate.obj"), *mats = tmp("plate.ini"), *out = tmp("plate-ir.utab"),
	     *sol = tmp("plate-solar.utab");
	write_file(mesh, PLATE);
	write_file(mats, "[*]\nspecular = 0.3\ndiffuse = 0.5\nemissivity = 0.6\n");
	g_assert_cmpint(umb_test_run(NULL, NULL, "tables", mesh, "--materials", mats, "--band", "ir",
				     "--shadows", "exact", "--step-deg", "10", "-q", "-o", out, NULL), ==, 0);
	g_assert_cmpint(umb_test_run(NULL, NULL, "tables", mesh, "--materials", mats, "--band", "solar",
				     "--shadows", "exact", "--step-deg", "10", "-q", "-o", sol, NULL), ==, 0);
	struct umb_table *t = NULL, *ts = NULL;
	struct umb_err err = { 0 };
	g_assert_cmpint(umb_table_open(out, 0, &t, &err), ==, 0);
	g_assert_cmpint(umb_table_open(sol, 0, &ts, &err), ==, 0);
	g_assert_cmpstr(umb_table_get_prov(t, "tables.band"), ==, "ir");
	g_assert_null(umb_table_get_prov(ts, "tables.band"));
	const double A = 1.0, e = 0.6, cs_ir = (1 - e) * 0.3 / 0.8, cd_ir = (1 - e) * 0.5 / 0.8;
	int fx = umb_table_channel_index(t, "Fx");
	g_assert_cmpint(fx, >=, 0);
	double worst = 0.0, worst_solar = 0.0;
	size_t n_lit = 0;
	for (size_t i = 0; i < t->n_el; i++)
		for (size_t j = 0; j < t->n_az; j++) {
			double u[3] = { cos(t->el[i]) * cos(t->az[j]), cos(t->el[i]) * sin(t->az[j]), sin(t->el[i]) };
			double c = u[2], f[3] = { 0, 0, 0 }, fs[3] = { 0, 0, 0 };
			if (c > 0) {
				n_lit++;
				for (int q = 0; q < 3; q++) {
					double n = q == 2 ? 1.0 : 0.0;
					f[q] = -A * c * ((1 - cs_ir) * u[q] + 2 * (cs_ir * c + cd_ir / 3) * n);
					fs[q] = -A * c * ((1 - 0.3) * u[q] + 2 * (0.3 * c + 0.5 / 3) * n);
				}
			}
			const double *v = t->data + (i * t->n_az + j) * t->n_channels;
			const double *vs = ts->data + (i * ts->n_az + j) * ts->n_channels;
			for (int q = 0; q < 3; q++) {
				worst = fmax(worst, fabs(v[fx + q] - f[q]));
				worst_solar = fmax(worst_solar, fabs(vs[fx + q] - fs[q]));
			}
		}
	g_test_message("plate IR table vs closed form over %zu lit nodes: worst %.3g m^2 (solar table "
		       "vs its closed form %.3g m^2)", n_lit, worst, worst_solar);
	g_test_message("VALIDATION|earth infrared, materials|flat plate, umbra tables --band ir vs HPS Eq. 1 with the "
		       "Kirchhoff IR c_s, c_d (e = 0.6), every lit node|%zu|%.2g|1e-12|m^2", 3 * n_lit, worst);
	g_assert_cmpuint(n_lit, >, 100);
	g_assert_cmpfloat(worst, <=, 1e-12);
	g_assert_cmpfloat(worst_solar, <=, 1e-12);
	umb_table_free(t);
	umb_table_free(ts);
	g_free(mesh);
	g_free(mats);
	g_free(out);
	g_free(sol);
}

/* Bad options: exit 2 naming the option, nothing written. */
static void test_bad_band(void)
{
	char *mesh = tmp("plate.obj"), *out = tmp("bad.utab"), *e = NULL;
	write_file(mesh, PLATE);
	g_assert_cmpint(umb_test_run(NULL, &e, "tables", mesh, "--band", "uv", "-o", out, NULL), ==, 2);
	g_assert_nonnull(strstr(e, "--band 'uv'"));
	g_free(e);
	g_assert_cmpint(umb_test_run(NULL, &e, "tables", mesh, "--kind", "drag", "--band", "ir", "-o", out, NULL),
			==, 2);
	g_assert_nonnull(strstr(e, "--band ir applies to --kind srp"));
	g_free(e);
	g_assert_false(g_file_test(out, G_FILE_TEST_EXISTS));
	g_free(mesh);
	g_free(out);
}

static int last_row(const char *csv, double *v, int n)
{
	gchar *text = NULL;
	g_assert_true(g_file_get_contents(csv, &text, NULL, NULL));
	gchar **lines = g_strsplit(text, "\n", -1);
	int k = 0, last = -1;
	for (int i = 0; lines[i]; i++)
		if (lines[i][0] && lines[i][0] != '#' && g_ascii_isdigit(lines[i][0]))
			last = i;
	g_assert_cmpint(last, >=, 0);
	gchar **f = g_strsplit(lines[last], ",", -1);
	for (; f[k] && k < n; k++)
		g_assert_cmpint(umb_test_sscanf_c(f[k], "%lf", &v[k]), ==, 1);
	g_strfreev(f);
	g_strfreev(lines);
	g_free(text);
	return k;
}

/* umbra sim pushes the infrared through ir_table: a run with ir_table = the
 * infrared table of materials M gives the same f_ir_b (to rounding) as a run
 * whose srp_table is the solar table of materials M' whose specular and
 * diffuse are M's infrared ones (the same physics, the same table data),
 * and differs from the run pushing through M's solar table. */
static void test_sim_ir_table(void)
{
	const char *mesh = "meshes/generated/cube.obj";
	char *m1 = tmp("m1.ini"), *m2 = tmp("m2.ini"), *ir = tmp("cube-ir.utab"), *s1 = tmp("cube-s1.utab"),
	     *s2 = tmp("cube-s2.utab");
	/* M: c_s 0.2, c_d 0.6, e 0.7 -> infrared c_s 0.075, c_d 0.225 */
	write_file(m1, "[*]\nspecular = 0.2\ndiffuse = 0.6\nemissivity = 0.7\n");
	write_file(m2, "[*]\nspecular = 0.075\ndiffuse = 0.225\nemissivity = 0.7\n");
	const char *common[] = { "--shadows", "exact", "--step-deg", "15", "-q", NULL };
	g_assert_cmpint(umb_test_run(NULL, NULL, "tables", mesh, "--materials", m1, "--band", "ir", common[0],
				     common[1], common[2], common[3], common[4], "-o", ir, NULL), ==, 0);
	g_assert_cmpint(umb_test_run(NULL, NULL, "tables", mesh, "--materials", m1, common[0], common[1],
				     common[2], common[3], common[4], "-o", s1, NULL), ==, 0);
	g_assert_cmpint(umb_test_run(NULL, NULL, "tables", mesh, "--materials", m2, common[0], common[1],
				     common[2], common[3], common[4], "-o", s2, NULL), ==, 0);
	char *o[3], *set_srp[3], *set_ir = g_strdup_printf("spacecraft.ir_table=%s", ir);
	const char *srp_of[3] = { s1, s2, s1 };
	double v[3][8];
	for (int k = 0; k < 3; k++) {
		char name[16];
		snprintf(name, sizeof name, "run%d", k);
		o[k] = tmp(name);
		set_srp[k] = g_strdup_printf("spacecraft.srp_table=%s", srp_of[k]);
		const char *args[] = { "sim", "data/scenarios/kepler-leo-pd.ini", "-o", o[k], "--duration", "10",
				       "--set", "environment.earth_ir=knocke", "--set", set_srp[k],
				       "--set", "spacecraft.disturbances=earth_ir",
				       "--set", "output.channels=time,earth_ir,f_ir_b,t_ir_b",
				       k == 0 ? "--set" : NULL, set_ir, NULL };
		g_assert_cmpint(umb_test_run_argv(NULL, NULL, args), ==, 0);
		char *csv = g_build_filename(o[k], "kepler.csv", NULL);
		g_assert_cmpint(last_row(csv, v[k], 8), ==, 8);
		g_free(csv);
	}
	double d01 = 0.0, d02 = 0.0, f = 0.0;
	for (int q = 2; q < 5; q++) {
		d01 = fmax(d01, fabs(v[0][q] - v[1][q]));
		d02 = fmax(d02, fabs(v[0][q] - v[2][q]));
		f = fmax(f, fabs(v[0][q]));
	}
	g_test_message("f_ir_b through ir_table %.6g %.6g %.6g N; vs the equivalent solar table %.3g N, "
		       "vs the solar properties %.3g N (%.1f %%)", v[0][2], v[0][3], v[0][4], d01, d02,
		       100.0 * d02 / f);
	g_assert_cmpfloat(f, >, 0.0);
	g_assert_cmpfloat(d01, <=, 1e-12 * f);
	g_assert_cmpfloat(d02, >, 1e-3 * f);
	/* ir_table given a solar table, srp_table an infrared one: refused, exit 2 */
	char *e = NULL, *bad_ir = g_strdup_printf("spacecraft.ir_table=%s", s1),
	     *bad_srp = g_strdup_printf("spacecraft.srp_table=%s", ir), *ob = tmp("bad");
	const char *a1[] = { "sim", "data/scenarios/kepler-leo-pd.ini", "-o", ob, "--duration", "1", "--set",
			     "environment.earth_ir=knocke", "--set", bad_ir, NULL };
	g_assert_cmpint(umb_test_run_argv(NULL, &e, a1), ==, 2);
	g_assert_nonnull(strstr(e, "ir_table: not an infrared SRP table"));
	g_free(e);
	const char *a2[] = { "sim", "data/scenarios/kepler-leo-pd.ini", "-o", ob, "--duration", "1", "--set",
			     bad_srp, NULL };
	g_assert_cmpint(umb_test_run_argv(NULL, &e, a2), ==, 2);
	g_assert_nonnull(strstr(e, "srp_table: an infrared table"));
	g_free(e);
	for (int k = 0; k < 3; k++) {
		g_free(o[k]);
		g_free(set_srp[k]);
	}
	g_free(set_ir);
	g_free(bad_ir);
	g_free(bad_srp);
	g_free(ob);
	g_free(m1);
	g_free(m2);
	g_free(ir);
	g_free(s1);
	g_free(s2);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	tmpdir = g_dir_make_tmp("umbra-earth-ir-XXXXXX", NULL);
	g_test_add_func("/earth-ir/surface-ir", test_surface_ir);
	g_test_add_func("/earth-ir/plate-ir-table", test_plate_ir_table);
	g_test_add_func("/earth-ir/bad-band", test_bad_band);
	g_test_add_func("/earth-ir/sim-ir-table", test_sim_ir_table);
	int rc = g_test_run();
	char *cmd = g_strdup_printf("rm -rf '%s'", tmpdir);
	if (system(cmd)) {}
	g_free(cmd);
	return rc;
}
