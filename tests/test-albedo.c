/* Earth albedo irradiance (lib/rt/albedo*.c) against known answers:
 *  - a uniform Lambertian sphere at full, 60-degree and quarter phase from
 *    300 km to GEO on three grids: the summed and the nadir-plate
 *    irradiance against the exact integral (closed in azimuth, 1-D
 *    Gauss-Legendre in the central angle), itself checked against the
 *    far-field Lambert phase law;
 *  - far away, the phase law on the 5-degree grid;
 *  - night side: no source; the CERES grid's global mean; bad files. */
#include <glib.h>
#include <glib/gstdio.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "testutil.h"
#include "umbra/albedo.h"
#include "umbra/albedo_force.h"
#include "umbra/earth_ir.h"
#include "umbra/table.h"
#include "umbra/vecmath.h"

#define PHI 1361.0
#define RHO 0.3

/* The exact irradiance of a uniform Lambertian sphere (reflectivity RHO)
 * at distance r from its centre, the Sun at angle al from the zenith of
 * the sub-satellite point (the phase angle): in polar coordinates (g, psi)
 * about the sub-satellite point the lit factor is max(0, cos g cos al +
 * sin g sin al cos psi), whose psi integral is closed (2 pi a for a >= b,
 * 0 for a <= -b, else 2 (a psi0 + b sin psi0), psi0 = acos(-a/b)), leaving a
 * smooth 1-D integral in g, done by 8-point Gauss-Legendre on 400
 * sub-intervals between its kinks g = pi/2 -+ al (converged to 1e-12).
 * nadir = 1: on a plate facing the Earth's centre; 0: summed over the
 * sources (each on a surface facing it). */
static double sphere_integrand(double g, double r, double al, int nadir)
{
	const double R = UMB_ALBEDO_R_EARTH_M;
	double a = cos(g) * cos(al), b = sin(g) * sin(al), ps;
	if (a >= b)
		ps = 2.0 * M_PI * a;
	else if (a <= -b)
		ps = 0.0;
	else {
		double p0 = acos(-a / b);
		ps = 2.0 * (a * p0 + b * sin(p0));
	}
	double d2 = R * R + r * r - 2.0 * R * r * cos(g), d = sqrt(d2);
	double cos_sat = (r * cos(g) - R) / d, cos_plate = (r - R * cos(g)) / d;
	return RHO * PHI / M_PI * ps * cos_sat * (nadir ? cos_plate : 1.0) / d2 * R * R * sin(g);
}

static double gauss8(double a, double b, double r, double al, int nadir)
{
	static const double x[8] = { -0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
				     -0.1834346424956498, 0.1834346424956498, 0.5255324099163290,
				     0.7966664774136267, 0.9602898564975363 };
	static const double w[8] = { 0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
				     0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
				     0.2223810344533745, 0.1012285362903763 };
	const int n = 400;
	double h = (b - a) / n, s = 0.0;
	for (int i = 0; i < n; i++)
		for (int k = 0; k < 8; k++)
			s += w[k] * sphere_integrand(a + (i + 0.5 + 0.5 * x[k]) * h, r, al, nadir);
	return s * 0.5 * h;
}

static double sphere_exact(double r, double al, int nadir)
{
	double gh = acos(UMB_ALBEDO_R_EARTH_M / r), br[4] = { 0.0 }, s = 0.0;
	int n = 1;
	if (M_PI_2 - al > 0.0 && M_PI_2 - al < gh)
		br[n++] = M_PI_2 - al;
	if (M_PI_2 + al < gh)
		br[n++] = M_PI_2 + al;
	br[n++] = gh;
	for (int i = 0; i + 1 < n; i++)
		s += gauss8(br[i], br[i + 1], r, al, nadir);
	return s;
}

/* Far away, the Lambert-sphere phase law (Russell 1916): on a plate facing
 * the Earth, E = (2/3) rho phi (R/r)^2 (sin al + (pi - al) cos al) / pi. */
static double lambert_phase(double r, double al)
{
	const double R = UMB_ALBEDO_R_EARTH_M;
	return 2.0 / 3.0 * RHO * PHI * (R / r) * (R / r) * (sin(al) + (M_PI - al) * cos(al)) / M_PI;
}

static void sat_at(double r, double lat_deg, double lon_deg, double r_e[3], double zen[3])
{
	double la = lat_deg * M_PI / 180, lo = lon_deg * M_PI / 180;
	umb_v3_set(zen, cos(la) * cos(lo), cos(la) * sin(lo), sin(la));
	umb_v3_scale(r_e, zen, r);
}

/* Sun at angle al from the zenith zen, tilted towards east */
static void sun_at(const double zen[3], double al, double sun[3])
{
	double east[3] = { -zen[1], zen[0], 0.0 };
	umb_v3_normalize(east, east);
	for (int q = 0; q < 3; q++)
		sun[q] = cos(al) * zen[q] + sin(al) * east[q];
}

static void test_reference(void)
{
	/* the reference integral against the closed far-field phase law: the
	 * finite-distance correction is of order R/r = 1e-3 at r = 1000 R */
	const double r = 1000.0 * UMB_ALBEDO_R_EARTH_M, al[3] = { 0.0, M_PI / 3.0, M_PI_2 };
	for (int k = 0; k < 3; k++) {
		double ex = sphere_exact(r, al[k], 1), lp = lambert_phase(r, al[k]);
		g_test_message("r = 1000 R, phase %.0f deg: integral %.9e, phase law %.9e (%.2e)",
			       al[k] * 180 / M_PI, ex, lp, ex / lp - 1);
		umb_assert_rel(ex, lp, 2e-3, "reference integral vs Lambert phase law");
	}
	/* dark beyond quarter phase + the horizon: nothing */
	g_assert_cmpfloat(sphere_exact(UMB_ALBEDO_R_EARTH_M + 700e3, M_PI_2 + 0.5, 0), ==, 0.0);
}

/* The uniform sphere at full, 60-degree and quarter phase, 300 km to GEO,
 * on three grids (10, 5 and 1 x 1.25 degrees) at four sub-satellite points
 * off the grid's symmetry; per grid the worst relative error of the summed
 * and of the nadir-plate irradiance, blocks (default) and one source per
 * cell.  Tolerance 5e-3 (the 0.5 %); measured worst 1.3e-3 (see
 * docs/physics.md for the per-grid figures). */
static void test_uniform_sphere(void)
{
	static const size_t grids[3][2] = { { 18, 36 }, { 36, 72 }, { 180, 288 } };
	static const double alt[] = { 300e3, 500e3, 700e3, 2000e3, 35786e3 };
	static const double phase_deg[3] = { 0.0, 60.0, 90.0 };
	static const double pos[4][2] = { { 23.37, -41.41 }, { 0.0, 0.0 }, { -61.2, 133.3 },
					  { 2.5, -177.5 } };
	const double R = UMB_ALBEDO_R_EARTH_M;
	for (int gi = 0; gi < 3; gi++) {
		struct umb_albedo_map *m = NULL;
		struct umb_err err = { 0 };
		double worst = 0.0, worst_cell = 0.0;
		size_t n = 0;
		g_assert_cmpint(umb_albedo_uniform(grids[gi][0], grids[gi][1], RHO, &m, &err), ==, UMB_OK);
		for (size_t ai = 0; ai < G_N_ELEMENTS(alt); ai++)
			for (int pk = 0; pk < 3; pk++) {
				double al = phase_deg[pk] * M_PI / 180, r = R + alt[ai];
				double ex_t = sphere_exact(r, al, 0), ex_n = sphere_exact(r, al, 1);
				for (int pi = 0; pi < 4; pi++) {
					double r_e[3], zen[3], sun[3];
					struct umb_albedo_result res, rc;
					struct umb_albedo_opts per_cell = { .per_cell = 1 };
					sat_at(r, pos[pi][0], pos[pi][1], r_e, zen);
					sun_at(zen, al, sun);
					umb_albedo_irradiance(m, r_e, sun, PHI, NULL, NULL, NULL, &res);
					umb_albedo_irradiance(m, r_e, sun, PHI, &per_cell, NULL, NULL, &rc);
					double e1 = fabs(res.e_total_W_m2 / ex_t - 1);
					double e2 = fabs(res.e_nadir_W_m2 / ex_n - 1);
					double e3 = fmax(fabs(rc.e_total_W_m2 / ex_t - 1),
							 fabs(rc.e_nadir_W_m2 / ex_n - 1));
					if (e1 > 5e-3 || e2 > 5e-3 || e3 > 5e-3)
						g_test_message("grid %zu x %zu, %.0f km, phase %.0f, point %d: "
							       "sum %.3e nadir %.3e per-cell %.3e",
							       grids[gi][0], grids[gi][1], alt[ai] / 1e3,
							       phase_deg[pk], pi, e1, e2, e3);
					umb_assert_rel(res.e_total_W_m2, ex_t, 5e-3, "summed irradiance");
					umb_assert_rel(res.e_nadir_W_m2, ex_n, 5e-3, "nadir irradiance");
					umb_assert_rel(rc.e_total_W_m2, ex_t, 5e-3, "per-cell summed");
					umb_assert_rel(rc.e_nadir_W_m2, ex_n, 5e-3, "per-cell nadir");
					worst = fmax(worst, fmax(e1, e2));
					worst_cell = fmax(worst_cell, e3);
					n += 2;
				}
			}
		g_test_message("grid %zu x %zu: worst %.2e (blocks), %.2e (one source per cell)",
			       grids[gi][0], grids[gi][1], worst, worst_cell);
		g_test_message("VALIDATION|albedo|uniform Lambertian sphere, %.3g x %.3g deg grid, full/60/90 deg "
			       "phase, 300 km..GEO, vs exact integral|%zu|%.2g|5e-3|rel",
			       180.0 / grids[gi][0], 360.0 / grids[gi][1], n, fmax(worst, worst_cell));
		umb_albedo_free(m);
	}
}

static void test_far_field(void)
{
	struct umb_albedo_map *m = NULL;
	struct umb_err err = { 0 };
	const double R = UMB_ALBEDO_R_EARTH_M, r = 200.0 * R;
	double r_e[3], zen[3], sun[3], worst = 0.0;
	g_assert_cmpint(umb_albedo_uniform(36, 72, RHO, &m, &err), ==, UMB_OK);
	sat_at(r, -12.3, 101.7, r_e, zen);
	for (int k = 0; k < 3; k++) {
		double al = k * M_PI / 6.0 * (k == 2 ? 1.5 : 2.0), nad;
		sun_at(zen, al, sun);
		umb_albedo_sources(m, r_e, sun, PHI, NULL, NULL, NULL, &nad);
		double lambert = lambert_phase(r, al);
		g_test_message("r = 200 R, phase %.0f deg: nadir %.6e W/m^2, phase law %.6e", al * 180 / M_PI,
			       nad, lambert);
		/* finite distance: corrections of order R/r = 5e-3; tolerance 2 R/r */
		umb_assert_rel(nad, lambert, 1e-2, "5-deg grid vs Lambert phase law");
		worst = fmax(worst, fabs(nad / lambert - 1));
	}
	g_test_message("VALIDATION|albedo|Lambert-sphere phase law (2/3) rho phi (R/r)^2 Phi(al) at r = 200 R, 0/60/90 deg|3|%.2g|1e-2|rel",
		       worst);
	umb_albedo_free(m);
}

/* The albedo force with a tolerance over one 700 km orbit (51.6 deg, Sun
 * 30 deg off the orbit plane, body z to nadir and x along the track, or
 * tumbling: a new attitude at every point, so that the sources fall in
 * every part of the table, its poles and the azimuth seam) of a real
 * mesh's shipped SRP table on the 1 x 1.25 degree grid (a smooth synthetic
 * field 0.05..0.75) against the full cell sum (one source per map cell,
 * one table lookup each): bilinear lookups take the exact bins (the same
 * sources by the flat pass, summed per table cell), bicubic the direction
 * clusters; either way the reported bound holds at every lit point, |F -
 * F_full| <= bound_N, and the torque follows the force; the night side
 * gives nothing. */
struct orbit_stats {
	size_t n, n_cert, lk_full, lk_cl, n_blocks;
	double fmax_n, worst, worst_b, worst_ratio, worst_t;
};

static void force_orbit_as(const char *table, double tol, int npt, enum umb_interp interp, int tumble,
			   int emit, enum umb_albedo_scheme scheme, struct orbit_stats *o)
{
	struct umb_err err = { 0 };
	struct umb_table *t = NULL;
	char *path = umb_test_src_path(table);
	g_assert_cmpint(umb_table_open(path, 0, &t, &err), ==, UMB_OK);
	double *v = g_new(double, 180 * 288);
	for (int i = 0; i < 180; i++)
		for (int j = 0; j < 288; j++)
			v[i * 288 + j] = 0.4 + 0.25 * sin(0.11 * i) * cos(0.07 * j) + 0.1 * cos(0.031 * i * j);
	struct umb_albedo_map *m = NULL;
	g_assert_cmpint(umb_albedo_from_values(180, 288, v, &m, &err), ==, UMB_OK);
	const double R = UMB_ALBEDO_R_EARTH_M, r = R + 700e3, inc = 51.6 * M_PI / 180;
	double sun[3] = { cos(0.5), sin(0.5) * 0.5, 0.8 };
	umb_v3_normalize(sun, sun);
	struct umb_albedo_force *full = NULL, *cl = NULL;
	struct umb_albedo_opts per_cell = { .per_cell = 1, .emit = emit }, fast = { .emit = emit };
	memset(o, 0, sizeof *o);
	g_assert_cmpint(umb_albedo_force_new(t, 0.0, &full, &err), ==, UMB_OK);
	g_assert_cmpint(umb_albedo_force_new(t, tol, &cl, &err), ==, UMB_OK);
	umb_albedo_force_set_scheme(cl, scheme);
	for (int k = 0; k < npt; k++) {
		double u = 2 * M_PI * k / npt, r_e[3], dcm[3][3], ff[3], fc[3], tf[3], tc[3], d[3];
		double p[3] = { cos(u), sin(u) * cos(inc), sin(u) * sin(inc) };
		double x[3] = { -sin(u), cos(u) * cos(inc), cos(u) * sin(inc) }, z[3], y[3];
		umb_v3_scale(r_e, p, r);
		umb_v3_scale(z, p, -1.0);
		umb_v3_cross(y, z, x);
		for (int q = 0; q < 3; q++) {
			dcm[0][q] = x[q];
			dcm[1][q] = y[q];
			dcm[2][q] = z[q];
		}
		if (tumble) {
			/* a rotation by 2.4 k rad about an axis turning with k */
			double ax[3] = { cos(0.7 * k), sin(0.7 * k) * cos(1.3 * k), sin(0.7 * k) * sin(1.3 * k) };
			double an = 2.4 * k, c = cos(an), sn = sin(an);
			for (int i = 0; i < 3; i++)
				for (int j = 0; j < 3; j++)
					dcm[i][j] = (i == j ? c : 0.0) + (1.0 - c) * ax[i] * ax[j] +
						    sn * (i == j ? 0.0 : ((j - i + 3) % 3 == 1 ? -1.0 : 1.0) *
							  ax[3 - i - j]);
		}
		struct umb_albedo_force_report rf, rc;
		g_assert_cmpint(umb_albedo_force_eval(full, m, r_e, sun, PHI, (const double (*)[3])dcm,
						      &per_cell, interp, ff, tf, &rf), ==, UMB_OK);
		g_assert_cmpint(umb_albedo_force_eval(cl, m, r_e, sun, PHI, (const double (*)[3])dcm,
						      &fast, interp, fc, tc, &rc), ==, UMB_OK);
		umb_v3_sub(d, fc, ff);
		double fn = umb_v3_norm(ff), e = umb_v3_norm(d);
		umb_v3_sub(d, tc, tf);
		o->worst_t = fmax(o->worst_t, umb_v3_norm(d) / fmax(umb_v3_norm(tf), 1e-300));
		if (fn == 0.0) {
			g_assert_cmpfloat(umb_v3_norm(fc), ==, 0.0); /* night: nothing either way */
			continue;
		}
		/* the reported bound holds at every point */
		g_assert_cmpfloat(e, <=, rc.bound_N);
		o->worst_b = fmax(o->worst_b, rc.bound_N);
		o->worst_ratio = fmax(o->worst_ratio, e / rc.bound_N);
		o->n_cert += rc.bound_N <= tol;
		o->worst = fmax(o->worst, e);
		o->fmax_n = fmax(o->fmax_n, fn);
		o->lk_full += rf.n_lookups;
		o->lk_cl += rc.n_lookups;
		o->n_blocks += rc.n_blocks;
		o->n++;
	}
	g_assert_cmpuint(o->n, >, (size_t)npt / 4);
	g_assert_cmpuint(o->lk_cl, <, o->lk_full);
	umb_albedo_force_free(full);
	umb_albedo_force_free(cl);
	umb_albedo_free(m);
	umb_table_free(t);
	g_free(v);
	g_free(path);
}

static void force_orbit(const char *table, double tol, int npt, enum umb_interp interp, int tumble,
			int emit, struct orbit_stats *o)
{
	force_orbit_as(table, tol, npt, interp, tumble, emit, UMB_ALBEDO_SCHEME_AUTO, o);
}

/* The blocks (lib/rt/albedo_blocks.c): nodes of several cells as one
 * source where their certified bound against their cells (third-order
 * Taylor remainders, the directions through the table's slopes) fits
 * their share of the tolerance.  That bound is some 650 times the error:
 * no block fits below ~1 x the mean |F| on this orbit (docs/physics.md),
 * so the tolerances here are loose ones, 1 and 3 x the mean |F| of HST
 * (4.5e-5 N) and 1.5 x the peak for Kepler tumbling, reflected light and
 * emission: blocks are taken, and the bound, compared with the full sum,
 * holds at every lit point (it fails if the bound is wrong) and is within
 * the tolerance. */
static void test_blocks_force(void)
{
	struct orbit_stats o;
	static const double tol_hst[2] = { 4.5e-5, 1.35e-4 };
	for (int q = 0; q < 2; q++) {
		force_orbit_as("tables/hst-srp-10deg.utab", tol_hst[q], 96, UMB_INTERP_BILINEAR, 0, 0,
			       UMB_ALBEDO_SCHEME_BLOCKS, &o);
		g_test_message("blocks, HST, tolerance %.3g N: %zu lit points, %.1f blocks per point, worst "
			       "|F - F_full| %.3g N, worst bound %.3g N, largest error/bound %.3g, within the "
			       "tolerance at %zu", tol_hst[q], o.n, (double)o.n_blocks / (double)o.n, o.worst,
			       o.worst_b, o.worst_ratio, o.n_cert);
		g_assert_cmpuint(o.n_blocks, >, 0);
		g_assert_cmpuint(o.n_cert, ==, o.n);
		if (q == 1)
			g_test_message("VALIDATION|albedo force|blocks (certified bound) vs full cell sum, HST SRP table, bilinear, 1x1.25 deg grid, 700 km orbit, tolerance 3 x the mean force|%zu|%.2g|1.35e-4 N (bound_N, met at every point)|N",
				       o.n, o.worst);
	}
	for (int emit = 0; emit < 2; emit++) {
		force_orbit_as("tables/kepler-srp-10deg.utab", 2.4e-5, 40, UMB_INTERP_BILINEAR, 1, emit,
			       UMB_ALBEDO_SCHEME_BLOCKS, &o);
		g_test_message("blocks, Kepler tumbling, %s: %zu points, %.1f blocks per point, worst |F - "
			       "F_full| %.3g N, worst bound %.3g N, largest error/bound %.3g", emit ? "emission" :
			       "reflection", o.n, (double)o.n_blocks / (double)o.n, o.worst, o.worst_b,
			       o.worst_ratio);
		g_assert_cmpuint(o.n_blocks, >, 0);
		g_assert_cmpuint(o.n_cert, ==, o.n);
	}
}

/* Kepler, bilinear: the tolerance 2e-8 N (~1e-3 of the peak force) is met,
 * the bound within it at every lit point. */
static void test_clustered_force(void)
{
	struct orbit_stats o;
	const double tol = 2e-8;
	force_orbit("tables/kepler-srp-10deg.utab", tol, 72, UMB_INTERP_BILINEAR, 0, 0, &o);
	g_test_message("Kepler, 700 km orbit, %zu lit points: peak |F| %.3g N, worst |F - F_full| %.3g N "
		       "(%.2g of the peak), tolerance %.3g N; worst bound %.3g N (largest error/bound %.2f), "
		       "bound within the tolerance at %zu points; lookups %.0f (full) vs %.0f (clustered) "
		       "per point", o.n, o.fmax_n, o.worst, o.worst / o.fmax_n, tol, o.worst_b,
		       o.worst_ratio, o.n_cert,
		       (double)o.lk_full / o.n, (double)o.lk_cl / o.n);
	g_test_message("VALIDATION|albedo force|exact table-cell bins vs full cell sum, Kepler SRP table, bilinear, 1x1.25 deg grid, 700 km orbit|%zu|%.2g|2e-8 N (bound_N, met at every point)|N",
		       o.n, o.worst);
	g_assert_cmpuint(o.n_cert, ==, o.n);
	g_assert_cmpfloat(o.worst, <=, tol);
	/* the bins are exact but for their angles: far below the tolerance */
	g_assert_cmpfloat(o.worst_b, <=, 1e-2 * tol);
	g_assert_cmpfloat(o.worst_t, <=, 1e-5);
}

/* Kepler, bilinear, tumbling (sources over the whole table, its pole rows
 * and the azimuth seam), reflected light and emission: the bound holds
 * and is met. */
static void test_bins_tumbling(void)
{
	struct orbit_stats o;
	const double tol = 2e-8;
	for (int emit = 0; emit < 2; emit++) {
		force_orbit("tables/kepler-srp-10deg.utab", tol, 40, UMB_INTERP_BILINEAR, 1, emit, &o);
		g_test_message("Kepler, tumbling, %s: %zu points, worst |F - F_full| %.3g N, worst bound "
			       "%.3g N, largest error/bound %.2f, worst torque deviation %.2g (relative)",
			       emit ? "emission" : "albedo", o.n, o.worst, o.worst_b, o.worst_ratio,
			       o.worst_t);
		g_assert_cmpuint(o.n_cert, ==, o.n);
		g_assert_cmpfloat(o.worst_t, <=, 1e-5);
	}
}

/* HST (the benchmark's table and orbit, tests/bench-albedo.c), bilinear:
 * the tolerance 4.5e-8 N (1e-3 of the mean |F|) is met and certified at
 * every lit point.  Bicubic (the direction clusters): the bound holds at
 * every lit point but is not within the tolerance everywhere (the merged
 * blocks' directions alone bound above it), and says so. */
static void test_clustered_force_hst(void)
{
	struct orbit_stats o;
	const double tol = 4.5e-8;
	force_orbit("tables/hst-srp-10deg.utab", tol, 96, UMB_INTERP_BICUBIC, 0, 0, &o);
	g_test_message("HST, bicubic (clusters), 700 km orbit, %zu lit points: worst |F - F_full| %.3g N; "
		       "worst bound %.3g N (largest error/bound %.2f), within the tolerance %.3g N at %zu "
		       "points; lookups %.0f (full) vs %.0f (clustered) per point",
		       o.n, o.worst, o.worst_b, o.worst_ratio, tol, o.n_cert,
		       (double)o.lk_full / o.n, (double)o.lk_cl / o.n);
	g_test_message("VALIDATION|albedo force|direction clusters vs full cell sum, HST SRP table, bicubic, 1x1.25 deg grid, 700 km orbit|%zu|%.2g|bound_N at every point|N",
		       o.n, o.worst);
	force_orbit("tables/hst-srp-10deg.utab", tol, 96, UMB_INTERP_BILINEAR, 0, 0, &o);
	g_test_message("HST, bilinear (exact bins), 700 km orbit, %zu lit points: peak |F| %.3g N, worst |F - F_full| %.3g N; "
		       "worst bound %.3g N (largest error/bound %.2f), within the tolerance %.3g N at %zu "
		       "points; lookups %.0f (full) vs %.0f (clustered) per point",
		       o.n, o.fmax_n, o.worst, o.worst_b, o.worst_ratio, tol, o.n_cert,
		       (double)o.lk_full / o.n, (double)o.lk_cl / o.n);
	g_test_message("VALIDATION|albedo force|exact table-cell bins vs full cell sum, HST SRP table, bilinear, 1x1.25 deg grid, 700 km orbit|%zu|%.2g|4.5e-8 N (bound_N, met at every point)|N",
		       o.n, o.worst);
	g_assert_cmpuint(o.n_cert, ==, o.n);
	g_assert_cmpfloat(o.worst, <=, tol);
	g_assert_cmpfloat(o.worst_t, <=, 1e-5);
}

/* Earth infrared from a uniform Lambertian emitter of exitance M: closed
 * forms (view factors of a sphere): on a plate facing the centre E = M
 * (R/r)^2; summed over the sources (each on a surface facing it) E = (M/pi)
 * Omega, Omega = 2 pi (1 - sqrt(1 - (R/r)^2)) the Earth's solid angle.
 * Three grids, 300 km..GEO, tolerance 5e-3 as for the albedo; and the
 * Knocke zonal model's values and global mean e0. */
static void test_earth_ir(void)
{
	const double R = UMB_ALBEDO_R_EARTH_M, alt[] = { 300e3, 700e3, 2000e3, 35786e3 };
	static const size_t grids[3][2] = { { 18, 36 }, { 36, 72 }, { 180, 288 } };
	double worst = 0.0;
	size_t n = 0;
	for (int gi = 0; gi < 3; gi++) {
		struct umb_albedo_map *m = NULL;
		struct umb_err err = { 0 };
		g_assert_cmpint(umb_albedo_uniform(grids[gi][0], grids[gi][1], 0.7, &m, &err), ==, UMB_OK);
		for (size_t ai = 0; ai < G_N_ELEMENTS(alt); ai++) {
			double r = R + alt[ai], r_e[3], zen[3], M = 0.7 * PHI / 4.0, q = R / r;
			struct umb_albedo_result res;
			sat_at(r, 33.3, -71.9, r_e, zen);
			umb_earth_ir_irradiance(m, r_e, PHI, NULL, NULL, &res);
			double nad = M * q * q, tot = M / M_PI * 2.0 * M_PI * (1.0 - sqrt(1.0 - q * q));
			umb_assert_rel(res.e_nadir_W_m2, nad, 5e-3, "IR on a nadir plate vs M (R/r)^2");
			umb_assert_rel(res.e_total_W_m2, tot, 5e-3, "IR summed vs (M/pi) Omega");
			worst = fmax(worst, fmax(fabs(res.e_nadir_W_m2 / nad - 1), fabs(res.e_total_W_m2 / tot - 1)));
			n += 2;
		}
		umb_albedo_free(m);
	}
	g_test_message("VALIDATION|earth infrared|uniform Lambertian emitter: M (R/r)^2 and (M/pi) Omega, 3 grids, 300 km..GEO|%zu|%.2g|5e-3|rel",
		       n, worst);
	/* Knocke: equator e0 - e2/2 (any season), poles at the solstice t0 */
	umb_assert_abs(umb_earth_ir_knocke(0.0, 2451545.0), 0.68 + 0.09, 1e-15, "Knocke equator");
	umb_assert_abs(umb_earth_ir_knocke(M_PI_2, UMB_EARTH_IR_T0_JD), 0.68 - 0.07 - 0.18, 1e-15, "Knocke north pole");
	umb_assert_abs(umb_earth_ir_knocke(-M_PI_2, UMB_EARTH_IR_T0_JD), 0.68 + 0.07 - 0.18, 1e-15, "Knocke south pole");
	struct umb_albedo_map *k = NULL;
	struct umb_err err = { 0 };
	g_assert_cmpint(umb_earth_ir_knocke_map(36, 72, 2451545.0, &k, &err), ==, UMB_OK);
	/* band means of sin and P2 integrate exactly: the global mean is e0 */
	umb_assert_abs(k->global_mean, UMB_EARTH_IR_E0, 1e-12, "Knocke map global mean");
	umb_albedo_free(k);
}

typedef struct {
	size_t n;
	double e;
	double away;
} src_acc;

static void acc(void *ctx, const double u_e[3], double e_W_m2)
{
	src_acc *a = ctx;
	a->n++;
	a->e += e_W_m2;
	a->away = fmax(a->away, fabs(umb_v3_norm(u_e) - 1.0));
}

static void test_night_and_callback(void)
{
	struct umb_albedo_map *m = NULL;
	struct umb_err err = { 0 };
	double r_e[3], zen[3], anti[3], tot;
	src_acc a = { 0 };
	g_assert_cmpint(umb_albedo_uniform(90, 180, RHO, &m, &err), ==, UMB_OK);
	sat_at(UMB_ALBEDO_R_EARTH_M + 700e3, 5, 5, r_e, zen);
	umb_v3_scale(anti, zen, -1.0);
	g_assert_cmpuint(umb_albedo_sources(m, r_e, anti, PHI, acc, &a, &tot, NULL), ==, 0);
	g_assert_cmpfloat(tot, ==, 0.0);
	size_t n = umb_albedo_sources(m, r_e, zen, PHI, acc, &a, &tot, NULL);
	g_assert_cmpuint(n, ==, a.n);
	g_assert_cmpuint(n, >, 10);
	umb_assert_rel(a.e, tot, 1e-12, "callback irradiances sum to the total");
	g_assert_cmpfloat(a.away, <, 1e-12);
	/* inside the Earth: nothing */
	umb_v3_scale(r_e, zen, 0.5 * UMB_ALBEDO_R_EARTH_M);
	g_assert_cmpuint(umb_albedo_sources(m, r_e, zen, PHI, NULL, NULL, &tot, NULL), ==, 0);
	umb_albedo_free(m);
}

static void test_ceres(void)
{
	struct umb_albedo_map *m = NULL;
	struct umb_err err = { 0 };
	char *path = umb_test_src_path("data/albedo/Earth_ALB_2018_CERES_All_5x5.csv");
	g_assert_cmpint(umb_albedo_load(path, &m, &err), ==, UMB_OK);
	g_assert_cmpuint(m->n_lat, ==, 36);
	g_assert_cmpuint(m->n_lon, ==, 72);
	g_test_message("CERES 2018 all-sky 5x5: global mean albedo %.4f", m->global_mean);
	/* CERES EBAF global mean all-sky albedo is ~0.29 */
	g_assert_cmpfloat(m->global_mean, >, 0.26);
	g_assert_cmpfloat(m->global_mean, <, 0.33);
	umb_albedo_free(m);
	g_free(path);
}

static void expect_error(const char *text, const char *what)
{
	char *dir = g_dir_make_tmp("umbra-albedo-XXXXXX", NULL);
	char *path = g_build_filename(dir, "bad.csv", NULL);
	struct umb_albedo_map *m = (struct umb_albedo_map *)0x1;
	struct umb_err err = { 0 };
	g_assert_true(g_file_set_contents(path, text, -1, NULL));
	g_assert_cmpint(umb_albedo_load(path, &m, &err), !=, UMB_OK);
	g_assert_true(m == (struct umb_albedo_map *)0x1);
	g_assert_nonnull(strstr(err.msg, "bad.csv"));
	g_assert_nonnull(strstr(err.msg, what));
	g_test_message("%s", err.msg);
	g_unlink(path);
	g_rmdir(dir);
	g_free(path);
	g_free(dir);
}

static void test_bad(void)
{
	struct umb_albedo_map *m = NULL;
	struct umb_err err = { 0 };
	g_assert_cmpint(umb_albedo_load("/nonexistent/alb.csv", &m, &err), ==, UMB_ERR_IO);
	g_assert_null(m);
	expect_error("0.1,0.2\n0.3,x\n", ":2: column 2");
	expect_error("0.1,0.2\n0.3,0.4,0.5\n", ":2: 3 values, the first row has 2");
	expect_error("0.1,0.2\n0.3,2.5\n", ":2: column 2");
	expect_error("0.1,0.2\n", "at least 2 x 2");
	expect_error("0.1;0.2\n0.3;0.4\n", ":1: column 1: unexpected ';'");
	g_assert_cmpint(umb_albedo_uniform(0, 4, 0.3, &m, &err), ==, UMB_ERR_INVALID);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/albedo/reference-integral", test_reference);
	g_test_add_func("/albedo/uniform-sphere", test_uniform_sphere);
	g_test_add_func("/albedo/lambert-phase-law", test_far_field);
	g_test_add_func("/albedo/night-and-callback", test_night_and_callback);
	g_test_add_func("/albedo/clustered-force", test_clustered_force);
	g_test_add_func("/albedo/clustered-force/hst", test_clustered_force_hst);
	g_test_add_func("/albedo/clustered-force/tumbling", test_bins_tumbling);
	g_test_add_func("/albedo/blocks-force", test_blocks_force);
	g_test_add_func("/albedo/earth-ir", test_earth_ir);
	g_test_add_func("/albedo/ceres", test_ceres);
	g_test_add_func("/albedo/bad-input", test_bad);
	return g_test_run();
}
