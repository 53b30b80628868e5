/* Free-molecular panel laws against published closed-form answers. */
#include <math.h>

#include "umbra/drag.h"
#include "umbra/vecmath.h"
#include "testutil.h"

/* Drag coefficient of a sphere of radius 1 (reference area pi) from a panel
 * law, integrating over the exact sphere: by symmetry the drag of a ring of
 * normals at gamma = u.n depends on gamma only, so
 *   C_D = (1/pi) * 2 pi * int_{-1}^{1} d(gamma) drag_per_area(gamma).
 * Composite Simpson with 20000 intervals (quadrature error << 1e-9). */
typedef double (*panel_fn)(const double u[3], const double n[3], const double *par, double f[3]);

static double sentman_fn(const double u[3], const double n[3], const double *par, double f[3])
{
	return umb_drag_sentman(u, n, 1.0, par[0], par[1], par[2], f);
}

static double sc_fn(const double u[3], const double n[3], const double *par, double f[3])
{
	return umb_drag_schaaf_chambre(u, n, 1.0, par[0], par[1], par[2], par[3], f);
}

static double sphere_cd(panel_fn fn, const double *par)
{
	const int m = 20000;
	const double u[3] = { 0, 0, 1 };
	double sum = 0;
	for (int i = 0; i <= m; i++) {
		double g = -1.0 + 2.0 * i / m, f[3];
		double n[3] = { sqrt(fmax(0, 1 - g * g)), 0, g };
		fn(u, n, par, f);
		double w = (i == 0 || i == m) ? 1 : (i % 2 ? 4 : 2);
		sum += w * -f[2];
	}
	sum *= 2.0 / m / 3.0;
	return 2.0 * sum;
}

/* Sentman (1961) diffuse sphere, full accommodation (issue 3):
 * C_D = e^{-s^2}(2s^2+1)/(sqrt(pi) s^3) + erf(s)(4s^4+4s^2-1)/(2s^4) + 2 sqrt(pi)/(3s) sqrt(T_w/T) */
static double sphere_cd_exact(double s, double tr)
{
	return exp(-s * s) * (2 * s * s + 1) / (sqrt(M_PI) * s * s * s)
	       + erf(s) * (4 * pow(s, 4) + 4 * s * s - 1) / (2 * pow(s, 4))
	       + 2 * sqrt(M_PI) / (3 * s) * sqrt(tr);
}

/* Flat plate at normal incidence, s = 7.5, T_w/T = 0.3, alpha = 1:
 * C_D = 2.1472 (issue 3, Sentman 1961), given to 4 decimals: tolerance 1e-4. */
static void test_sentman_plate(void)
{
	const double u[3] = { 0, 0, 1 }, front[3] = { 0, 0, 1 }, back[3] = { 0, 0, -1 };
	double f1[3], f2[3];
	umb_drag_sentman(u, front, 1.0, 7.5, 0.3, 1.0, f1);
	umb_drag_sentman(u, back, 1.0, 7.5, 0.3, 1.0, f2);
	double cd = -(f1[2] + f2[2]);
	umb_assert_abs(cd, 2.1472, 1e-4, "Sentman plate C_D");
	umb_assert_abs(f1[0], 0, 1e-15, "no lift at normal incidence");
	g_test_message("VALIDATION|FMF drag Sentman|flat plate s=7.5 Tw/T=0.3 C_D=2.1472|1|%.2g|1e-4|C_D",
		       fabs(cd - 2.1472));
}

/* Diffuse sphere over the exact surface (leeward panels included) against
 * the closed form for several s and T_w/T.  Both Sentman (alpha = 1) and
 * Schaaf-Chambre (sigma_n = sigma_t = 1) give diffuse re-emission at T_w,
 * so both must match.  Tolerance 1e-9 rel: quadrature error is ~1e-13. */
static void test_sphere(void)
{
	const double cases[4][2] = { { 7.5, 0.3 }, { 2.0, 1.0 }, { 0.5, 0.1 }, { 12.0, 0.05 } };
	double worst = 0;
	for (int k = 0; k < 4; k++) {
		double s = cases[k][0], tr = cases[k][1];
		double p1[3] = { s, tr, 1.0 }, p2[4] = { s, tr, 1.0, 1.0 };
		double ok = sphere_cd_exact(s, tr);
		double a = sphere_cd(sentman_fn, p1), b = sphere_cd(sc_fn, p2);
		umb_assert_rel(a, ok, 1e-9, "Sentman sphere C_D");
		umb_assert_rel(b, ok, 1e-9, "Schaaf-Chambre sphere C_D");
		worst = fmax(worst, fmax(fabs(a - ok), fabs(b - ok)) / ok);
	}
	g_test_message("VALIDATION|FMF drag Sentman, Schaaf-Chambre|diffuse sphere closed form (Sentman 1961)|8|%.2g|1e-9|rel",
		       worst);
}

/* Schaaf-Chambre with sigma_n = sigma_t = 0 is specular reflection: a
 * face-on plate gets p/q = 2/s^2 [s/sqrt(pi) e^{-s^2} + (s^2 + 1/2)(1 + erf s)]
 * and no shear; the specular sphere has the diffuse-sphere closed form
 * without its re-emission term (Schaaf & Chambre 1961; Bird 1994 Sect. 7.4),
 * i.e. sphere_cd_exact(s, 0).  Tolerances: 1e-12 rel for the plate (same
 * closed form), 1e-9 rel for the sphere (quadrature error ~1e-13). */
static void test_specular(void)
{
	const double u[3] = { 0, 0, 1 }, n[3] = { 0, 0, 1 };
	const double s = 3.0;
	double f[3];
	umb_drag_schaaf_chambre(u, n, 1.0, s, 0.3, 0.0, 0.0, f);
	double ok = 2 / (s * s) * (s / sqrt(M_PI) * exp(-s * s) + (s * s + 0.5) * (1 + erf(s)));
	umb_assert_rel(-f[2], ok, 1e-12, "specular plate pressure");
	double worst = 0;
	for (int k = 0; k < 3; k++) {
		const double ss[3] = { 0.8, 3.0, 50.0 };
		double par[4] = { ss[k], 0.3, 0.0, 0.0 };
		double cd = sphere_cd(sc_fn, par), cd_ok = sphere_cd_exact(ss[k], 0.0);
		umb_assert_rel(cd, cd_ok, 1e-9, "specular sphere C_D");
		worst = fmax(worst, fabs(cd - cd_ok) / cd_ok);
	}
	g_test_message("VALIDATION|FMF drag Schaaf-Chambre specular|specular sphere closed form|3|%.2g|1e-9|rel",
		       worst);
	/* oblique specular plate: the force is along the normal only */
	const double u2[3] = { 0.6, 0, 0.8 };
	umb_drag_schaaf_chambre(u2, n, 1.0, s, 0.3, 0.0, 0.0, f);
	umb_assert_abs(f[0], 0, 1e-15, "specular plate has no shear");
}

/* Leeward panels: kinetic models give a small, finite, non-NaN force
 * (thermal tail); the HPS form gives none.  At gamma = -1, s = 7.5 the
 * Sentman normal force is ~exp(-56), far below 1e-20. */
static void test_leeward(void)
{
	const double u[3] = { 0, 0, 1 }, n[3] = { 0, 0, -1 }, n2[3] = { 1, 0, 0 };
	double f[3];
	umb_drag_sentman(u, n, 1.0, 7.5, 0.3, 1.0, f);
	g_assert_true(isfinite(f[2]) && fabs(f[2]) < 1e-20);
	umb_drag_sentman(u, n2, 1.0, 0.1, 0.3, 0.7, f); /* low s, grazing: finite */
	g_assert_true(isfinite(f[0]) && isfinite(f[2]));
	g_assert_cmpfloat(f[0], <, 0); /* pressure pushes into the panel */
	umb_drag_hps(u, n, 1.0, 0.2, 0.3, f);
	g_assert_cmpfloat(f[0], ==, 0);
	g_assert_cmpfloat(f[2], ==, 0);
}

/* HPS form (Eq. 1 with drag coefficients, momentum flux 2q): an absorbing
 * plate face-on has C_D = 2; with c_s, c_d it is 2 (1 + c_s + 2 c_d/3).
 * 1e-12 rel: same closed form. */
static void test_hps(void)
{
	const double u[3] = { 0, 0, 1 }, n[3] = { 0, 0, 1 };
	double f[3];
	umb_drag_hps(u, n, 1.0, 0.0, 0.0, f);
	umb_assert_rel(-f[2], 2.0, 1e-12, "absorbing plate C_D");
	umb_drag_hps(u, n, 1.0, 0.3, 0.4, f);
	umb_assert_rel(-f[2], 2 * (1 + 0.3 + 2 * 0.4 / 3), 1e-12, "HPS plate C_D");
}

/* Energy accommodation in Sentman: alpha = 0 re-emits at the incident speed
 * (V_re/V = sqrt(1/2)), independent of T_w/T. */
static void test_sentman_alpha(void)
{
	const double u[3] = { 0, 0, 1 }, n[3] = { 0, 0, 1 };
	double f1[3], f2[3];
	umb_drag_sentman(u, n, 1.0, 7.5, 0.3, 0.0, f1);
	umb_drag_sentman(u, n, 1.0, 7.5, 3.0, 0.0, f2);
	umb_assert_rel(f1[2], f2[2], 1e-15, "alpha = 0 ignores T_w");
	double Z = erfc(-7.5), P = exp(-56.25) / 7.5;
	double ok = P / sqrt(M_PI) + Z + Z / (2 * 56.25) + sqrt(0.5) * 0.5 * (P + sqrt(M_PI) * Z);
	umb_assert_rel(-f1[2], ok, 1e-12, "alpha = 0 plate");
}

/* Independent check of the Sentman and Schaaf-Chambre panel laws at any
 * incidence, lift included: the momentum a drifting Maxwellian delivers to one side of a
 * plate, integrated numerically over the normal velocity component, plus the
 * recoil of diffuse re-emission at T_w (full accommodation).  Units: thermal
 * speed sqrt(2kT/m) = 1, number density x mass = 1, so V = s, q = s^2/2.
 * With w = c.n (< 0 for molecules arriving) distributed as
 * pi^{-1/2} exp(-(w + s gamma)^2):
 *   N   = int_{-inf}^0 (-w) f(w) dw            (arriving flux)
 *   M_n = int_{-inf}^0 w (-w) f(w) dw          (normal momentum, along n)
 *   F/q = [ M_n n + s N (e + gamma n) - N (sqrt(pi)/2) sqrt(T_w/T) n ] / q.
 * Simpson with 40000 intervals over 14 thermal widths: error < 1e-12; 1e-9 rel. */
static void test_sentman_quadrature(void)
{
	const double gammas[5] = { 0.95, 0.6, 0.2, 0.0, -0.4 }, ss[3] = { 0.6, 2.0, 7.5 }, R = 0.3;
	const double n[3] = { 0, 0, 1 };
	double worst = 0;
	for (int i = 0; i < 5; i++)
		for (int k = 0; k < 3; k++) {
			double g = gammas[i], s = ss[k], l = sqrt(1 - g * g);
			double u[3] = { l, 0, g }, e[3] = { -l, 0, -g }, f[3];
			double lo = fmin(-s * g - 7.0, -1e-3), N = 0, Mn = 0;
			const int m = 40000;
			for (int j = 0; j <= m; j++) {
				double w = lo * (1.0 - (double)j / m); /* lo .. 0 */
				double fw = exp(-(w + s * g) * (w + s * g)) / sqrt(M_PI);
				double c = (j == 0 || j == m) ? 1 : (j % 2 ? 4 : 2);
				N += c * -w * fw;
				Mn += c * w * -w * fw;
			}
			N *= -lo / m / 3;
			Mn *= -lo / m / 3;
			double q = 0.5 * s * s, ok[3];
			for (int c = 0; c < 3; c++)
				ok[c] = (Mn * n[c] + s * N * (e[c] + g * n[c]) - N * sqrt(M_PI) / 2 * sqrt(R) * n[c]) / q;
			umb_drag_sentman(u, n, 1.0, s, R, 1.0, f);
			double scale = sqrt(ok[0] * ok[0] + ok[2] * ok[2]);
			for (int c = 0; c < 3; c++) {
				umb_assert_abs(f[c], ok[c], 1e-9 * scale, "Sentman vs Maxwellian quadrature");
				worst = fmax(worst, fabs(f[c] - ok[c]) / scale);
			}
			/* Schaaf-Chambre, sigma_n = 0.4, sigma_t = 0.7: a fraction 1 - sigma_n
			 * of the normal momentum comes back specularly (adds M_n again), sigma_n
			 * re-emitted diffusely at T_w; a fraction sigma_t of the tangential
			 * momentum is kept by the plate */
			const double sn = 0.4, st = 0.7;
			for (int c = 0; c < 3; c++)
				ok[c] = ((2 - sn) * Mn * n[c] - sn * N * sqrt(M_PI) / 2 * sqrt(R) * n[c]
					 + st * s * N * (e[c] + g * n[c])) / q;
			umb_drag_schaaf_chambre(u, n, 1.0, s, R, sn, st, f);
			scale = sqrt(ok[0] * ok[0] + ok[2] * ok[2]);
			for (int c = 0; c < 3; c++) {
				umb_assert_abs(f[c], ok[c], 1e-9 * scale, "Schaaf-Chambre vs Maxwellian quadrature");
				worst = fmax(worst, fabs(f[c] - ok[c]) / scale);
			}
		}
	g_test_message("VALIDATION|FMF drag Sentman, Schaaf-Chambre|drifting-Maxwellian momentum quadrature, 5 incidences x 3 s x 2 models|30|%.2g|1e-9|rel",
		       worst);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/drag/sentman/flat-plate", test_sentman_plate);
	g_test_add_func("/drag/sentman/alpha", test_sentman_alpha);
	g_test_add_func("/drag/sentman/maxwellian-quadrature", test_sentman_quadrature);
	g_test_add_func("/drag/fmf/sphere", test_sphere);
	g_test_add_func("/drag/schaaf-chambre/specular", test_specular);
	g_test_add_func("/drag/fmf/leeward", test_leeward);
	g_test_add_func("/drag/hps/plate", test_hps);
	return g_test_run();
}
