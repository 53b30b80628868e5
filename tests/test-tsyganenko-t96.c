/* Tsyganenko T96_01: the embedded coefficients against the data file, the
 * published test values (Tsyganenko's Fortran and two double-precision
 * implementations), per-current-system reference values, div B = 0, the
 * magnetopause (position scaling with Pdyn, shielding, the outside field),
 * mirror symmetries and bad input. */
#include "umbra/tsyganenko.h"
#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "../lib/rt/tsyganenko_t96_internal.h"

static double norm3(const double v[3])
{
	return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

/* The embedded number named NAME (ROUTINE.VAR of the data file) at index i. */
static const double *lookup(const char *name, size_t *n)
{
	for (size_t e = 0; e < umb__t96_n_entries; e++) {
		const struct umb__t96_entry *en = &umb__t96_entries[e];
		if (!en->grouped && !strcmp(en->name, name)) {
			*n = en->n;
			return en->v;
		}
		size_t len = strlen(en->name);
		if (en->grouped && !strncmp(en->name, name, len) && name[len] >= '1' && name[len] <= '9') {
			char *end;
			long k = strtol(name + len, &end, 10);
			if (*end || k < 1 || (size_t)k > en->n)
				continue;
			*n = 1;
			return en->v + (k - 1);
		}
	}
	return NULL;
}

/* Every number of data/magnetic/tsyganenko/t96_01_coefficients.txt equals the
 * embedded one (exact: the generator copies the decimals), and every embedded
 * number comes from the file. */
static void test_t96_coefficients(void)
{
	char *path = umb_test_src_path("data/magnetic/tsyganenko/t96_01_coefficients.txt"), *text;
	gsize len;
	if (!g_file_get_contents(path, &text, &len, NULL))
		g_error("cannot read %s", path);
	char **lines = g_strsplit(text, "\n", -1);
	const double *cur = NULL;
	size_t want = 0, got = 0, total = 0, embedded = 0;
	for (char **l = lines; *l; l++) {
		char name[64];
		int n;
		if (**l == '#' || !**l)
			continue;
		if (umb_test_sscanf_c(*l, "DATA %63s dims=%*s n=%d", name, &n) == 2) {
			g_assert_cmpuint(got, ==, want);
			size_t ne;
			cur = lookup(name, &ne);
			if (!cur)
				g_error("%s not embedded", name);
			g_assert_cmpuint(ne, ==, (size_t)n);
			want = (size_t)n;
			got = 0;
			continue;
		}
		char **tok = g_strsplit_set(g_strstrip(*l), " \t", -1);
		for (char **t = tok; *t; t++) {
			double v;
			if (!**t)
				continue;
			g_assert_cmpint(umb_test_sscanf_c(*t, "%lf", &v), ==, 1);
			g_assert_nonnull(cur);
			g_assert_cmpuint(got, <, want);
			g_assert_cmpfloat(cur[got], ==, v);
			got++;
			total++;
		}
		g_strfreev(tok);
	}
	g_assert_cmpuint(got, ==, want);
	for (size_t e = 0; e < umb__t96_n_entries; e++)
		embedded += umb__t96_entries[e].n;
	g_assert_cmpuint(total, ==, embedded);
	g_assert_cmpuint(total, ==, 848);   /* the count of the file's header */
	g_strfreev(lines);
	g_free(text);
	g_free(path);
}

static const struct umb_t96_input geopack_in = { 2.0, -87.0, 2.0, -5.0 };
static const double geopack_ps = -0.533585131;

static double max_diff(const double a[3], const double b[3])
{
	return fmax(fabs(a[0] - b[0]), fmax(fabs(a[1] - b[1]), fabs(a[2] - b[2])));
}

/* Published test point (tsssss/geopack test_geopack1.md, "External magnetic
 * fields: Tsyganenko models"): PS = -0.533585131 rad, GSM (-5.1, 0.3, 2.8) Re,
 * PARMOD = (2 nPa, -87 nT, 2 nT, -5 nT).
 *  - Tsyganenko's Fortran T96_01: (61.1784935, -1.46160448, -40.4486618) nT.
 *    Its inputs and the outer routine are REAL*4 and the fields are sums of
 *    terms up to ~1e4 nT (ATAIL3, R2SHEET amplitudes) that cancel to ~60 nT,
 *    so its float32 rounding reaches ~1e-5 of |B| (the double-precision
 *    versions below agree with each other 50x better).  Tolerance 2e-5 |B|.
 *  - TsyganenkoModels.jl (double): (61.17831041891597, -1.4611958991749145,
 *    -40.44973158310239).  It differs from us by design in two places: it
 *    derives TAIL87's XN21, XNR, ADLN from their definitions (the Fortran
 *    DATA values, which we use, are rounded to ~1e-5) and uses exact Bessel
 *    J0, J1 (we use the A&S polynomials the model was fitted with).  With
 *    those two changes our code reproduces it to 2e-10 (measured); as shipped
 *    the difference is 2.4e-7 |B|.  Tolerance 5e-7 |B|.
 *  - geopack Python port (double): (61.178346985193215, -1.4611972499959456,
 *    -40.44976904223083), 6e-7 |B| from TsyganenkoModels.jl itself (its own
 *    constant choices).  Tolerance 1e-6 |B|. */
static void test_t96_published(void)
{
	const double r[3] = { -5.1, 0.3, 2.8 };
	const double fortran[3] = { 61.1784935, -1.46160448, -40.4486618 };
	const double julia[3] = { 61.17831041891597, -1.4611958991749145, -40.44973158310239 };
	const double python[3] = { 61.178346985193215, -1.4611972499959456, -40.44976904223083 };
	double b[3];
	struct umb_err err = { 0 };
	g_assert_cmpint(umb_t96_field(&geopack_in, geopack_ps, r, b, &err), ==, UMB_OK);
	double bn = norm3(fortran);
	double df = max_diff(b, fortran) / bn, dj = max_diff(b, julia) / bn, dp = max_diff(b, python) / bn;
	g_test_message("T96 published point: %.10g %.10g %.10g; rel. to |B|: Fortran %.2g, "
		       "TsyganenkoModels.jl %.2g, geopack-py %.2g", b[0], b[1], b[2], df, dj, dp);
	g_assert_cmpfloat(df, <=, 2e-5);
	g_assert_cmpfloat(dj, <=, 5e-7);
	g_assert_cmpfloat(dp, <=, 1e-6);
	g_test_message("VALIDATION|Tsyganenko T96_01 external field|geopack test_geopack1.md: Fortran T96_01 "
		       "(REAL*4), PS -0.533585131 rad, GSM (-5.1, 0.3, 2.8) Re, Pdyn 2, Dst -87, By 2, Bz -5|3|%.2g|"
		       "2e-05|rel. to B", df);
	g_test_message("VALIDATION|Tsyganenko T96_01 external field|TsyganenkoModels.jl test value (double) "
		       "at the geopack point|3|%.2g|5e-07|rel. to B", dj);
}

/* The boundary-layer blend (S0 - DSIG < sigma < S0 + DSIG): TsyganenkoModels.jl
 * test "near magnetopause", GSM (-6.5, 13, 13) Re, same inputs:
 * (10.64621818721388, -0.8896267128450983, 1.9983159012100993) nT.  Same two
 * design differences as above; tolerance 5e-7 |B| (measured 4.5e-7). */
static void test_t96_boundary_layer(void)
{
	const double r[3] = { -6.5, 13.0, 13.0 };
	const double julia[3] = { 10.64621818721388, -0.8896267128450983, 1.9983159012100993 };
	double b[3], s = umb_t96_sigma(2.0, r);
	g_assert_cmpfloat(s, >, umb__t96_k.t96_01_s0[0] - umb__t96_k.t96_01_dsig[0]);
	g_assert_cmpfloat(s, <, umb__t96_k.t96_01_s0[0] + umb__t96_k.t96_01_dsig[0]);
	g_assert_cmpint(umb_t96_field(&geopack_in, geopack_ps, r, b, NULL), ==, UMB_OK);
	double d = max_diff(b, julia) / norm3(julia);
	g_test_message("T96 boundary layer: sigma %.6f, rel. diff %.2g", s, d);
	g_assert_cmpfloat(d, <=, 5e-7);
	g_test_message("VALIDATION|Tsyganenko T96_01 magnetopause layer blend|TsyganenkoModels.jl test value "
		       "(double), GSM (-6.5, 13, 13) Re, sigma 1.0806|3|%.2g|5e-07|rel. to B", d);
}

/* Current systems separately, against TsyganenkoModels.jl's component tests
 * (their values, double precision; those routines have no constant that the
 * two codes choose differently, so the agreement is to rounding): R2INNER and
 * R2SHEET at (1, 2, 3); BIRK1SHLD at PS = 1, (2, 3, 4) (geopack-py call
 * birk1shld(1, 2, 3, 4)); BIRK1TOT_02 at PS = 1, (2, 3, -0.46).  Tolerance
 * 1e-11 relative to |B| (measured <= 1.5e-13). */
static void test_t96_parts(void)
{
	const struct {
		const char *what;
		int kind;
		double ps, r[3], ref[3];
	} c[] = {
		{ "R2INNER", 0, 0, { 1, 2, 3 }, { -10.166350217481673, 16.22849226559209, -4.448363653306496 } },
		{ "R2SHEET", 1, 0, { 1, 2, 3 }, { 9.453799383727832, 2.8367547754153284, 0.8914493552029839 } },
		{ "BIRK1SHLD", 2, 1, { 2, 3, 4 }, { 2.525027295079125, 0.05065465250867974, 0.12243989839075299 } },
		{ "BIRK1TOT_02", 3, 1, { 2, 3, -0.46 }, { -4.138521384351386, 1.7274528180037634, -1.957000062050696 } },
	};
	double worst = 0;
	for (size_t i = 0; i < G_N_ELEMENTS(c); i++) {
		double b[3];
		switch (c[i].kind) {
		case 0: umb__t96_r2_inner(c[i].r, b); break;
		case 1: umb__t96_r2_sheet(c[i].r, b); break;
		case 2: umb__t96_birk1_shield(c[i].ps, c[i].r, b); break;
		default: umb__t96_birk1(c[i].ps, c[i].r, b); break;
		}
		double d = max_diff(b, c[i].ref) / norm3(c[i].ref);
		g_test_message("%s: rel. diff %.2g", c[i].what, d);
		g_assert_cmpfloat(d, <=, 1e-11);
		worst = fmax(worst, d);
	}
	g_test_message("VALIDATION|Tsyganenko T96_01 current systems|TsyganenkoModels.jl component tests: "
		       "R2INNER, R2SHEET, BIRK1SHLD, BIRK1TOT_02|12|%.2g|1e-11|rel. to B", worst);
}

/* Central-difference divergence of f at p relative to sum |dB_i/dx_j|. */
typedef void (*field_fn)(const double r[3], double b[3], const void *ctx);

static double rel_div(field_fn f, const void *ctx, const double p[3], double h)
{
	double div = 0, g = 0;
	for (int i = 0; i < 3; i++) {
		double rp[3] = { p[0], p[1], p[2] }, rm[3] = { p[0], p[1], p[2] }, bp[3], bm[3];
		rp[i] += h;
		rm[i] -= h;
		f(rp, bp, ctx);
		f(rm, bm, ctx);
		div += (bp[i] - bm[i]) / (2 * h);
		for (int j = 0; j < 3; j++)
			g += fabs(bp[j] - bm[j]) / (2 * h);
	}
	return fabs(div) / g;
}

struct part_ctx {
	int part;
	double ps;
};

static void part_field(const double r[3], double b[3], const void *ctx)
{
	const struct part_ctx *c = ctx;
	double x[3], y[3];
	switch (c->part) {
	case 0: umb__t96_dipole_shield(c->ps, r, b); break;
	case 1: umb__t96_tail_ring(sin(c->ps), r, b, x, y); break;
	case 2: umb__t96_tail_ring(sin(c->ps), r, x, b, y); break;
	case 3: umb__t96_tail_ring(sin(c->ps), r, x, y, b); break;
	case 4: umb__t96_birk1_shield(c->ps, r, b); break;
	case 5: umb__t96_r2_inner(r, b); break;
	case 6: umb__t96_r2_outer(r, b); break;
	default: umb__t96_box_shield(umb__t96_k.birk2shl_a, 2, sin(c->ps), cos(c->ps), r, b);
	}
}

static void full_field(const double r[3], double b[3], const void *ctx)
{
	const struct part_ctx *c = ctx;
	g_assert_cmpint(umb_t96_field(&geopack_in, c->ps, r, b, NULL), ==, UMB_OK);
}

/* div B = 0.  Every source of T96 is a curl or a gradient in closed form
 * except two fitted interpolations of the published model: inside the Region 1
 * oval layers (|theta0 - theta_R1| < DTET0) the field is interpolated linearly
 * between the two sides, and inside the Region 2 current layer (|xi| < 0.045)
 * it is the fitted R2SHEET expansion; both have a genuine divergence (measured
 * 1e-2..4e-1 of |grad B| there, the same in TsyganenkoModels.jl's code).  So:
 * each divergence-free part at 9 points x 3 tilts, and the whole model at
 * points outside those layers.  h = 1e-4 Re: truncation O(h^2) ~ 1e-8, rounding
 * eps |B| / h ~ 1e-11 (relative to sum |dB_i/dx_j|); observed <= 7e-8;
 * tolerance 1e-6. */
static void test_t96_divergence(void)
{
	const double pts[][3] = { { -5.1, 0.3, 2.8 }, { -10, 3, 1 }, { -30, -8, 4 }, { 6, 2, -3 },
				  { 2, -1, 1.5 }, { -50, 10, -5 }, { 0.5, 4, 6 }, { -15, 0.1, 0.05 },
				  { 3, 3, 3 } };
	const double tilts[] = { -0.5, 0.0, 0.3 };
	double worst = 0;
	int n = 0;
	for (int part = 0; part < 8; part++)
		for (size_t p = 0; p < G_N_ELEMENTS(pts); p++)
			for (size_t t = 0; t < G_N_ELEMENTS(tilts); t++) {
				struct part_ctx c = { part, tilts[t] };
				double d = rel_div(part_field, &c, pts[p], 1e-4);
				if (d > 1e-6)
					g_error("part %d at (%g, %g, %g) tilt %g: div %.3g", part, pts[p][0],
						pts[p][1], pts[p][2], tilts[t], d);
				worst = fmax(worst, d);
				n++;
			}
	/* whole model (Pdyn 2, Dst -87, By 2, Bz -5) at points outside the two layers */
	const double clean[][3] = { { -10, 3, 1 }, { -30, -8, 4 }, { -50, 10, -5 }, { 0.5, 4, 6 },
				    { -15, 0.1, 0.05 }, { 3, 3, 3 }, { -20, 5, 8 }, { 1.5, 0.2, 0.3 } };
	for (size_t p = 0; p < G_N_ELEMENTS(clean); p++) {
		struct part_ctx c = { -1, 0.3 };
		double d = rel_div(full_field, &c, clean[p], 1e-4);
		if (d > 1e-6)
			g_error("T96 at (%g, %g, %g): div %.3g", clean[p][0], clean[p][1], clean[p][2], d);
		worst = fmax(worst, d);
		n++;
	}
	g_test_message("VALIDATION|Tsyganenko T96_01 external field|div B = 0 (central differences, h 1e-4 Re; "
		       "8 divergence-free parts x 9 points x 3 tilts + whole model at 8 points outside the "
		       "R1/R2 interpolation layers)|%d|%.2g|1e-06|rel. to grad B", n, worst);
}

/* Magnetopause position: on the Sun-Earth line sigma = (x - X00/k + AM0/k) /
 * (AM0/k), so the subsolar standoff is (X00 + AM0 (S0 - 1)) / k = 11.08 Re / k,
 * k = (Pdyn / 2 nPa)^0.14 (Tsyganenko 1995, eq. 3 and the pressure scaling):
 * found by bisection of sigma = S0 for Pdyn 0.5..10 nPa, to 1e-9 Re.  And the
 * whole boundary scales: sigma(P, r) = sigma(2, k r) (1e-12). */
static void test_t96_magnetopause_scaling(void)
{
	const double pd[] = { 0.5, 1.0, 2.0, 4.0, 10.0 };
	for (size_t i = 0; i < G_N_ELEMENTS(pd); i++) {
		double k = pow(pd[i] / 2.0, 0.14), lo = 1.0, hi = 40.0;
		for (int it = 0; it < 200; it++) {
			double m = 0.5 * (lo + hi), r[3] = { m, 0, 0 };
			if (umb_t96_sigma(pd[i], r) < 1.08)
				lo = m;
			else
				hi = m;
		}
		umb_assert_abs(lo, (5.48 + 70.0 * 0.08) / k, 1e-9, "T96 subsolar standoff (Re)");
		const double r[3] = { -12.0, 7.0, -9.0 };
		double rk[3] = { r[0] * k, r[1] * k, r[2] * k };
		umb_assert_rel(umb_t96_sigma(pd[i], r), umb_t96_sigma(2.0, rk), 1e-12, "sigma scaling");
	}
}

/* Compression: on the day side the external Bz (Chapman-Ferraro field of the
 * shrinking magnetopause) grows with Pdyn: at (7, 0, 0) Re, tilt 0, Dst 0, no
 * IMF, strictly increasing for Pdyn 0.5..10 nPa (measured 0.50 -> 50.0 nT;
 * 11.8 nT at 2 nPa). */
static void test_t96_compression(void)
{
	const double pd[] = { 0.5, 1.0, 2.0, 3.0, 5.0, 7.0, 10.0 }, r[3] = { 7.0, 0.0, 0.0 };
	double prev = -INFINITY;
	for (size_t i = 0; i < G_N_ELEMENTS(pd); i++) {
		const struct umb_t96_input in = { pd[i], 0.0, 0.0, 0.0 };
		double b[3];
		g_assert_cmpint(umb_t96_field(&in, 0.0, r, b, NULL), ==, UMB_OK);
		g_assert_cmpfloat(b[2], >, prev);
		g_assert_cmpfloat(b[2], >, 0.0);
		prev = b[2];
	}
}

/* Point on the boundary sigma = s along the direction of spherical angles
 * (a from +X, b about X), and the unit normal there. */
static void boundary_point(double pdyn, double s, double a, double b, double p[3], double n[3])
{
	double d[3] = { cos(a), sin(a) * cos(b), sin(a) * sin(b) }, lo = 0, hi = 300;
	for (int k = 0; k < 200; k++) {
		double m = 0.5 * (lo + hi), q[3] = { m * d[0], m * d[1], m * d[2] };
		if (umb_t96_sigma(pdyn, q) < s)
			lo = m;
		else
			hi = m;
	}
	double nn = 0;
	for (int i = 0; i < 3; i++)
		p[i] = lo * d[i];
	for (int i = 0; i < 3; i++) {
		double pp[3] = { p[0], p[1], p[2] }, pm[3] = { p[0], p[1], p[2] };
		pp[i] += 1e-5;
		pm[i] -= 1e-5;
		n[i] = umb_t96_sigma(pdyn, pp) - umb_t96_sigma(pdyn, pm);
		nn += n[i] * n[i];
	}
	for (int i = 0; i < 3; i++)
		n[i] /= sqrt(nn);
}

/* Magnetopause shielding: each source with its shield has a small normal
 * component on the model boundary sigma = S0 (Pdyn 2 nPa, 3 tilts, 435 points
 * sunward of X = -40 Re).  The fits are least-squares fits, so the residual is
 * the model's own: measured (rms |Bn| / max |B| on the surface) dipole +
 * shield 3.1e-5 (max 1.9e-4), ring current 3.1 %, tail modes 1.6 % and 0.6 %,
 * Region 1 1.6 %, Region 2 1.9 %; an unshielded source has |Bn| comparable to
 * |B|.  Tolerances: dipole max 5e-4, the others rms 5 %. */
static void test_t96_shielding(void)
{
	const double tilts[] = { 0.0, 0.3, -0.5 };
	const double tol[6] = { 5e-4, 0.05, 0.05, 0.05, 0.05, 0.05 };
	for (int part = 0; part < 6; part++) {
		double bmax = 0, worst = 0, sum2 = 0;
		int n = 0;
		for (size_t t = 0; t < G_N_ELEMENTS(tilts); t++)
			for (int ia = 0; ia <= 12; ia++)
				for (int ib = 0; ib < 12; ib++) {
					if (ia == 0 && ib > 0)
						continue;
					double p[3], nv[3], b[3], x[3], y[3], ps = tilts[t];
					boundary_point(2.0, 1.08, ia * M_PI / 16, ib * M_PI / 6, p, nv);
					if (p[0] < -40)
						continue;
					switch (part) {
					case 0: {
						double sps = sin(ps), cps = cos(ps), r2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
						double q = UMB__T96_DIPOLE_NT_RE3 / (r2 * r2 * sqrt(r2)), v = 3 * p[2] * p[0];
						umb__t96_dipole_shield(ps, p, b);
						b[0] += q * ((p[1] * p[1] + p[2] * p[2] - 2 * p[0] * p[0]) * sps - v * cps);
						b[1] += -3 * p[1] * q * (p[0] * sps + p[2] * cps);
						b[2] += q * ((p[0] * p[0] + p[1] * p[1] - 2 * p[2] * p[2]) * cps - v * sps);
						break;
					}
					case 1: umb__t96_tail_ring(sin(ps), p, b, x, y); break;
					case 2: umb__t96_tail_ring(sin(ps), p, x, b, y); break;
					case 3: umb__t96_tail_ring(sin(ps), p, x, y, b); break;
					case 4: umb__t96_birk1(ps, p, b); break;
					default: umb__t96_birk2(ps, p, b); break;
					}
					double bn = fabs(b[0] * nv[0] + b[1] * nv[1] + b[2] * nv[2]);
					bmax = fmax(bmax, norm3(b));
					worst = fmax(worst, bn);
					sum2 += bn * bn;
					n++;
				}
		double q = part == 0 ? worst / bmax : sqrt(sum2 / n) / bmax;
		g_test_message("shielding part %d: %d points, %s |Bn| / max |B| = %.3g", part, n,
			       part == 0 ? "max" : "rms", q);
		g_assert_cmpfloat(q, <=, tol[part]);
	}
}

/* Outside the magnetopause (sigma > S0 + DSIG) the total field (external +
 * the model's dipole) is the penetrated IMF A9 (0, By, Bz) exp(x/20 -
 * (ys/10)^2), ys = y cos(theta) - z sin(theta) (T96_01 release notes), to
 * rounding; and the field is continuous across the blend layer (steps of
 * 1e-4 Re across sigma = S0 +- DSIG change B by < 0.1 nT). */
static void test_t96_outside(void)
{
	const double r[3] = { 5.0, 14.0, -12.0 };
	double b[3], q[3] = { 0 };
	g_assert_cmpfloat(umb_t96_sigma(2.0, r), >, 1.085);
	g_assert_cmpint(umb_t96_field(&geopack_in, 0.2, r, b, NULL), ==, UMB_OK);
	double sps = sin(0.2), cps = cos(0.2), r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
	double k = UMB__T96_DIPOLE_NT_RE3 / (r2 * r2 * sqrt(r2)), v = 3 * r[2] * r[0];
	q[0] = k * ((r[1] * r[1] + r[2] * r[2] - 2 * r[0] * r[0]) * sps - v * cps);
	q[1] = -3 * r[1] * k * (r[0] * sps + r[2] * cps);
	q[2] = k * ((r[0] * r[0] + r[1] * r[1] - 2 * r[2] * r[2]) * cps - v * sps);
	double th = atan2(2.0, -5.0), ys = r[1] * cos(th) - r[2] * sin(th);
	double f = 0.7850 * exp(r[0] / 20.0 - (ys / 10.0) * (ys / 10.0));
	umb_assert_abs(b[0] + q[0], 0.0, 1e-12, "outside Bx");
	umb_assert_rel(b[1] + q[1], 2.0 * f, 1e-12, "outside By");
	umb_assert_rel(b[2] + q[2], -5.0 * f, 1e-12, "outside Bz");
	/* continuity along a ray through the layer on the flank */
	double p0[3], nv[3], prev[3];
	boundary_point(2.0, 1.08, 1.6, 0.7, p0, nv);
	double worst = 0;
	for (int i = -400; i <= 400; i++) {
		double p[3] = { p0[0] + 1e-4 * i * nv[0], p0[1] + 1e-4 * i * nv[1], p0[2] + 1e-4 * i * nv[2] };
		double bb[3];
		g_assert_cmpint(umb_t96_field(&geopack_in, 0.2, p, bb, NULL), ==, UMB_OK);
		if (i > -400)
			worst = fmax(worst, max_diff(bb, prev));
		memcpy(prev, bb, sizeof prev);
	}
	g_test_message("largest step across the layer: %.3g nT per 1e-4 Re", worst);
	g_assert_cmpfloat(worst, <, 0.1);
}

/* Mirror symmetries of the physical model (no IMF): for tilt 0 the field is
 * symmetric about the noon-midnight plane (Bx, Bz even in y, By odd) and
 * antisymmetric about the equator (Bx, By odd in z, Bz even); reversing the
 * tilt mirrors the north-south picture: B(-ps; x, y, -z) = (-Bx, -By, Bz)(ps;
 * x, y, z).  These exercise the sign conventions of every current system
 * (four-loop images, dipole image pairs, parallel shields); 1e-9 relative to
 * |B|.  The tilt mirror does not hold exactly inside the Region 1 oval
 * layers: the published interpolation there measures its fraction as a
 * straight-line distance from the high-latitude edge in the north and from
 * the low-latitude edge in the south (e.g. 3e-4 of |B_R1| at (-8, -5, -2) Re,
 * tilt 0.4), so the points are outside those layers. */
static void test_t96_symmetry(void)
{
	const struct umb_t96_input in = { 3.0, -40.0, 0.0, 0.0 };
	const double pts[][3] = { { -5.1, 0.3, 2.8 }, { -10, 3, 1 }, { 6, 2, -3 }, { 2, -1, 1.5 },
				  { -8, -5, -6 }, { -30, 8, 4 }, { 1.5, 0.7, 1.2 } };
	double worst = 0;
	for (size_t p = 0; p < G_N_ELEMENTS(pts); p++) {
		const double *r = pts[p];
		double ry[3] = { r[0], -r[1], r[2] }, rz[3] = { r[0], r[1], -r[2] };
		double b[3], by[3], bz[3], bt[3], btz[3];
		umb_t96_field(&in, 0.0, r, b, NULL);
		umb_t96_field(&in, 0.0, ry, by, NULL);
		umb_t96_field(&in, 0.0, rz, bz, NULL);
		double s = norm3(b);
		const double e1[3] = { by[0] - b[0], by[1] + b[1], by[2] - b[2] };
		const double e2[3] = { bz[0] + b[0], bz[1] + b[1], bz[2] - b[2] };
		umb_t96_field(&in, 0.4, r, bt, NULL);
		umb_t96_field(&in, -0.4, rz, btz, NULL);
		const double e3[3] = { btz[0] + bt[0], btz[1] + bt[1], btz[2] - bt[2] };
		double e = fmax(norm3(e1) / s, fmax(norm3(e2) / s, norm3(e3) / norm3(bt)));
		if (e > 1e-9)
			g_error("T96 symmetry broken at (%g, %g, %g): %.3g", r[0], r[1], r[2], e);
		worst = fmax(worst, e);
	}
	g_test_message("symmetry residual %.3g", worst);
}

/* Bad input: the validity ranges of the model's release notes are refused by
 * umb_t96_check_input (naming the quantity and the range), non-physical input
 * by umb_t96_field; the output is untouched on failure. */
static void test_t96_bad_input(void)
{
	const double r[3] = { -6, 1, 1 };
	double b[3] = { 7, 7, 7 };
	struct umb_err err = { 0 };
	struct umb_t96_input in = { 0.0, -10, 1, 1 };
	g_assert_cmpint(umb_t96_field(&in, 0.1, r, b, &err), ==, UMB_ERR_RANGE);
	g_assert_nonnull(strstr(err.msg, "Pdyn"));
	in.pdyn_nPa = -1;
	g_assert_cmpint(umb_t96_field(&in, 0.1, r, b, &err), ==, UMB_ERR_RANGE);
	in.pdyn_nPa = NAN;
	g_assert_cmpint(umb_t96_field(&in, 0.1, r, b, &err), ==, UMB_ERR_INVALID);
	in.pdyn_nPa = 2;
	const double inside[3] = { 0.5, 0.2, 0.1 };
	g_assert_cmpint(umb_t96_field(&in, 0.1, inside, b, &err), ==, UMB_ERR_RANGE);
	g_assert_cmpint(umb_t96_field(&in, 2.0, r, b, &err), ==, UMB_ERR_RANGE);
	g_assert_cmpint(umb_t96_field(NULL, 0.1, r, b, &err), ==, UMB_ERR_INVALID);
	g_assert_cmpfloat(b[0], ==, 7);
	g_assert_cmpint(umb_t96_check_input(&in, &err), ==, UMB_OK);
	const struct { struct umb_t96_input in; const char *name; } bad[] = {
		{ { 0.4, 0, 0, 0 }, "Pdyn" }, { { 10.5, 0, 0, 0 }, "Pdyn" }, { { 2, -101, 0, 0 }, "Dst" },
		{ { 2, 21, 0, 0 }, "Dst" }, { { 2, 0, 10.1, 0 }, "By" }, { { 2, 0, 0, -11 }, "Bz" },
	};
	for (size_t i = 0; i < G_N_ELEMENTS(bad); i++) {
		g_assert_cmpint(umb_t96_check_input(&bad[i].in, &err), ==, UMB_ERR_RANGE);
		g_assert_nonnull(strstr(err.msg, bad[i].name));
		g_assert_nonnull(strstr(err.msg, "validity range"));
	}
	in.dst_nT = INFINITY;
	g_assert_cmpint(umb_t96_check_input(&in, &err), ==, UMB_ERR_INVALID);
	/* the public boundary constants are the coefficient file's S0, DSIG */
	g_assert_cmpfloat(UMB_T96_SIGMA_MP, ==, umb__t96_k.t96_01_s0[0]);
	g_assert_cmpfloat(UMB_T96_SIGMA_LAYER, ==, umb__t96_k.t96_01_dsig[0]);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/tsyganenko/t96/coefficients", test_t96_coefficients);
	g_test_add_func("/tsyganenko/t96/published", test_t96_published);
	g_test_add_func("/tsyganenko/t96/boundary-layer", test_t96_boundary_layer);
	g_test_add_func("/tsyganenko/t96/parts", test_t96_parts);
	g_test_add_func("/tsyganenko/t96/divergence", test_t96_divergence);
	g_test_add_func("/tsyganenko/t96/magnetopause-scaling", test_t96_magnetopause_scaling);
	g_test_add_func("/tsyganenko/t96/compression", test_t96_compression);
	g_test_add_func("/tsyganenko/t96/shielding", test_t96_shielding);
	g_test_add_func("/tsyganenko/t96/outside", test_t96_outside);
	g_test_add_func("/tsyganenko/t96/symmetry", test_t96_symmetry);
	g_test_add_func("/tsyganenko/t96/bad-input", test_t96_bad_input);
	return g_test_run();
}
