/* The telescope satellite's own mesh and tables (meshes/missions/telescope.obj,
 * tables/telescope-srp-10deg.utab, telescope-drag-10deg.utab) against known answers:
 *  - SRP with the Sun along -z (a grid node: no interpolation): only the bus's -z face
 *    (0.72 m^2 of bus_mli, c_s 0.2, c_d 0.35) and the wing's cells (1.08 m^2 of
 *    solar_cell, c_s 0.05, c_d 0.15) are lit, both at normal incidence, nothing shadows
 *    them: the flat-plate law F = P A (1 + c_s + 2 c_d / 3) along +z (Montenbruck & Gill
 *    2000, Eq. 3.76) gives F_z = 2.274 m^2 per unit pressure and about the table's
 *    reference point T_x = sum (r_face - r_ref)_y F_face (1e-6: the table stores
 *    float32; the ray-cast areas are exact for faces aligned with the pixel grid);
 *  - the scenario runs with its mesh (umbra sim checks the tables' provenance against
 *    it) and with SRP and drag torques of the size the tables give (non-zero, below
 *    1e-5 N m). */
#include <glib.h>
#include <math.h>
#include <string.h>

#include "testutil.h"
#include "test_csv.h"

static double json_vec(const char *json, const char *key, int i)
{
	const char *p = strstr(json, key);
	g_assert_nonnull(p);
	p = strchr(p, '[');
	g_assert_nonnull(p);
	p++;
	for (int k = 0; k < i; k++)
		p = strchr(p, ',') + 1;
	double v;
	g_assert_cmpint(umb_test_sscanf_c(p, "%lg", &v), ==, 1);
	return v;
}

static void test_srp_table(void)
{
	char *out = NULL;
	const char *get[] = { "table", "get", "tables/telescope-srp-10deg.utab", "--dir", "0,0,-1", "--json", NULL };
	g_assert_cmpint(umb_test_run_argv(&out, NULL, get), ==, 0);
	/* the reference point of the table (the mesh's centroid) */
	double ref[3];
	for (int i = 0; i < 3; i++)
		ref[i] = json_vec(out, "\"r_ref_m\"", i);
	const double p_bus = 0.72 * (1 + 0.2 + 2 * 0.35 / 3), p_wing = 1.08 * (1 + 0.05 + 2 * 0.15 / 3);
	double fz = p_bus + p_wing;
	double tx = (0 - ref[1]) * p_bus + (1.05 - ref[1]) * p_wing;
	g_test_message("Sun along -z: F_z %.9g (flat plates %.9g) m^2, T_x %.9g (%.9g) m^3",
		       json_vec(out, "\"force_m2\"", 2), fz, json_vec(out, "\"torque_m3\"", 0), tx);
	umb_assert_rel(json_vec(out, "\"force_m2\"", 2), fz, 1e-6, "F_z = sum A (1 + c_s + 2 c_d / 3)");
	umb_assert_abs(json_vec(out, "\"force_m2\"", 0), 0, 1e-9, "F_x");
	umb_assert_abs(json_vec(out, "\"force_m2\"", 1), 0, 1e-9, "F_y");
	umb_assert_rel(json_vec(out, "\"torque_m3\"", 0), tx, 1e-6, "T_x about the reference point");
	g_test_message("VALIDATION|telescope mesh SRP table, Sun along -z|flat plates A (1 + c_s + 2 c_d/3), bus face + wing cells (M&G Eq. 3.76)|2|%.2g|1e-6|rel",
		       fmax(fabs(json_vec(out, "\"force_m2\"", 2) / fz - 1), fabs(json_vec(out, "\"torque_m3\"", 0) / tx - 1)));
	g_free(out);
}

static void test_scenario_torques(void)
{
	char *dir = g_dir_make_tmp("umbra-telescope-XXXXXX", NULL), *csv = g_build_filename(dir, "telescope.csv", NULL);
	const char *sim[] = { "sim", "data/scenarios/telescope-pointing.ini", "-o", dir, "--quiet", "--duration", "200", NULL };
	double srp = 0, drag = 0;
	struct umb_test_csv c;
	g_assert_cmpint(umb_test_run_argv(NULL, NULL, sim), ==, 0);
	umb_test_csv_read(csv, &c);
	int cs = umb_test_csv_col(&c, "t_srp_b_x_Nm"), cd = umb_test_csv_col(&c, "t_drag_b_x_Nm");
	for (int r = 0; r < c.nrow; r++) {
		double s2 = 0, d2 = 0;
		for (int i = 0; i < 3; i++) {
			s2 += pow(umb_test_csv_at(&c, r, cs + i), 2);
			d2 += pow(umb_test_csv_at(&c, r, cd + i), 2);
		}
		srp = fmax(srp, sqrt(s2));
		drag = fmax(drag, sqrt(d2));
	}
	g_test_message("telescope: max |t_srp_b| %.3g N m, max |t_drag_b| %.3g N m", srp, drag);
	/* 4.6e-6 Pa x ~2 m^2 x ~0.5 m arm; drag at 600 km of the same order */
	g_assert_cmpfloat(srp, >, 1e-7);
	g_assert_cmpfloat(srp, <, 1e-5);
	g_assert_cmpfloat(drag, >, 1e-8);
	g_assert_cmpfloat(drag, <, 1e-5);
	umb_test_csv_free(&c);
	umb_test_rm_rf(dir);
	g_free(dir);
	g_free(csv);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/mission/telescope/srp-table", test_srp_table);
	g_test_add_func("/mission/telescope/scenario-torques", test_scenario_torques);
	return g_test_run();
}
