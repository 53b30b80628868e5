/* The albedo force through a bilinear SRP table by exact binning of the
 * sources on the table's cells (lib/rt/albedo_bins.h, docs/physics.md
 * "Albedo force").
 *
 * Inside one cell of the table, bilinear interpolation is
 *     F(u) = w00 F00 + w01 F01 + w10 F10 + w11 F11,
 *     w00 = (1 - fe)(1 - fa), w01 = (1 - fe) fa, w10 = fe (1 - fa), w11 = fe fa
 * with (fa, fe) the direction's place in the cell, so the sources falling
 * in that cell give sum_k E_k F(u_k) = (sum E w00) F00 + ... + (sum E w11)
 * F11 exactly: four sums per occupied cell and one blend, whatever the
 * number of sources, and no direction-cluster error.  The cell and (fa,
 * fe) are found as umb_table_interp's bilinear path finds them, from an
 * azimuth and elevation by a polynomial atan2 (umb_alb_bin_atan2, within
 * UMB_ALB_BIN_ANGLE_RAD); F is continuous and piecewise bilinear in (az,
 * el), so an angle off by d moves a source's F by at most slope d, the
 * largest node difference per unit angle along that axis, wherever the
 * source lands (its own cell or a neighbour).  The bound adds that and a
 * rounding term.
 */
#include "albedo_bins.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define C_LIGHT 299792458.0

/* the row of node values of elevation index ie (the pole rows: their mean,
 * stride 0), as umb_table_interp takes them */
static const double *row_of(const struct umb_table *t, size_t ie, size_t *stride)
{
	if (ie == 0 && t->pole_lo) {
		*stride = 0;
		return t->pole_avg;
	}
	if (ie == t->n_el - 1 && t->pole_hi) {
		*stride = 0;
		return t->pole_avg + t->n_channels;
	}
	*stride = t->node_stride;
	return t->data + ie * t->n_az * t->node_stride;
}

static double fdiff(const double *a, const double *b, const int ch[6])
{
	double x = a[ch[0]] - b[ch[0]], y = a[ch[1]] - b[ch[1]], z = a[ch[2]] - b[ch[2]];
	return sqrt(x * x + y * y + z * z);
}

int umb_alb_bins_init(struct umb_alb_bins *b, const struct umb_table *t, const int ch[6])
{
	memset(b, 0, sizeof *b);
	if (!t->direct_bilinear || !t->pole_lo || !t->pole_hi || t->n_x || t->n_el < 3 ||
	    t->d0 != 0 || t->d1 != t->n_az * t->n_el)
		return 1;
	b->t = t;
	memcpy(b->ch, ch, sizeof b->ch);
	const size_t na = t->n_az, ne = t->n_el, n = (ne - 1) * na;
	b->acc = calloc(n, sizeof *b->acc);
	b->used = malloc(n * sizeof *b->used);
	b->stamp = calloc(n, sizeof *b->stamp);
	b->n_cells = n;
	b->naz = (long)na;
	b->nel = (long)ne;
	b->el0 = t->el[0];
	b->el_inv_step = t->el_inv_step;
	b->az0 = t->az[0];
	b->az_inv_step = t->az_inv_step;
	b->az_last = t->az[na - 1] - t->az[0];
	if (!b->acc || !b->used || !b->stamp) {
		umb_alb_bins_free(b);
		return -1;
	}
	for (size_t i = 0; i < ne; i++) {
		size_t s0, s1;
		const double *r0 = row_of(t, i, &s0);
		for (size_t j = 0; j < na; j++) {
			const double *v = r0 + j * s0;
			b->f_max = fmax(b->f_max, sqrt(v[ch[0]] * v[ch[0]] + v[ch[1]] * v[ch[1]] +
						       v[ch[2]] * v[ch[2]]));
			/* along azimuth, the closing cell with its own width */
			size_t j1 = j + 1 < na ? j + 1 : 0;
			double wa = j + 1 < na ? t->az[j + 1] - t->az[j] : 2.0 * M_PI - (t->az[na - 1] - t->az[0]);
			b->slope_az = fmax(b->slope_az, fdiff(r0 + j1 * s0, v, ch) / wa);
			if (i + 1 < ne) {
				const double *r1 = row_of(t, i + 1, &s1);
				b->slope_el = fmax(b->slope_el, fdiff(r1 + j * s1, v, ch) / (t->el[i + 1] - t->el[i]));
			}
		}
	}
	return 0;
}

void umb_alb_bins_free(struct umb_alb_bins *b)
{
	free(b->acc);
	free(b->used);
	free(b->stamp);
	b->acc = NULL;
	b->used = NULL;
	b->stamp = NULL;
}

void umb_alb_bins_begin(struct umb_alb_bins *b, const double dcm_be[3][3])
{
	if (++b->gen == 0) { /* the stamps wrapped: none is current */
		memset(b->stamp, 0, b->n_cells * sizeof *b->stamp);
		b->gen = 1;
	}
	b->n_used = 0;
	b->e_sum = 0.0;
	memcpy(b->dcm_be, dcm_be, sizeof b->dcm_be);
}

#if defined(__GNUC__) && !defined(UMB_ALB_NO_VEC)
typedef double bin_v2d __attribute__((vector_size(16)));
typedef long long bin_v2i __attribute__((vector_size(16)));

static inline bin_v2d sel(bin_v2i m, bin_v2d a, bin_v2d b)
{
	return (bin_v2d)(((bin_v2i)a & m) | ((bin_v2i)b & ~m));
}

/* the azimuth atan2(y, x) and the elevation atan2(z, rho) at once, lane
 * by lane the scalar polynomial's operations (one SIMD register for the
 * pair where the target has one; -DUMB_ALB_NO_VEC: the scalar one) */
static inline void bin_azel(double x, double y, double z, double rho, double *az, double *el)
{
	const bin_v2i sign = { (long long)0x8000000000000000ULL, (long long)0x8000000000000000ULL };
	bin_v2d Y = { y, z }, X = { x, rho };
	bin_v2d ax = (bin_v2d)((bin_v2i)X & ~sign), ay = (bin_v2d)((bin_v2i)Y & ~sign);
	bin_v2i swap = ay > ax;
	bin_v2d mx = sel(swap, ay, ax), mn = sel(swap, ax, ay);
	bin_v2i zero = mx == (bin_v2d){ 0.0, 0.0 };
	bin_v2d t = mn / sel(zero, (bin_v2d){ 1.0, 1.0 }, mx), t2 = t * t;
	bin_v2d a = UMB_ALB_BIN_ATAN_POLY(t, t2);
	a = sel(swap, M_PI_2 - a, a);
	a = sel(X < (bin_v2d){ 0.0, 0.0 }, M_PI - a, a);
	a = (bin_v2d)((bin_v2i)a ^ ((bin_v2i)Y & sign));
	*az = a[0];
	*el = a[1];
}
#else
static inline void bin_azel(double x, double y, double z, double rho, double *az, double *el)
{
	*az = umb_alb_bin_atan2(y, x);
	*el = umb_alb_bin_atan2(z, rho);
}
#endif

void umb_alb_bins_add(struct umb_alb_bins *b, const double u_e[3], double e)
{
	const double (*d)[3] = b->dcm_be;
	double x = d[0][0] * u_e[0] + d[0][1] * u_e[1] + d[0][2] * u_e[2];
	double y = d[1][0] * u_e[0] + d[1][1] * u_e[1] + d[1][2] * u_e[2];
	double z = d[2][0] * u_e[0] + d[2][1] * u_e[1] + d[2][2] * u_e[2];
	double az, el;
	bin_azel(x, y, z, sqrt(x * x + y * y), &az, &el);
	/* the cell and the place in it, as umb_table_interp's bilinear path */
	const long naz = b->naz, nel = b->nel;
	double qe = (el - b->el0) * b->el_inv_step;
	long j = qe >= (double)(nel - 2) ? nel - 2 : qe < 0.0 ? 0 : (long)qe;
	double fe = qe - (double)j;
	fe = fe < 0.0 ? 0.0 : fe > 1.0 ? 1.0 : fe;
	double xa = az - b->az0;
	if (xa < 0.0)
		xa += 2.0 * M_PI;
	if (xa >= 2.0 * M_PI)
		xa -= 2.0 * M_PI;
	double qa = xa * b->az_inv_step, fa;
	long i = qa >= (double)(naz - 1) ? naz - 1 : qa < 0.0 ? 0 : (long)qa;
	if (i + 1 < naz)
		fa = qa - (double)i;
	else
		fa = (xa - b->az_last) / (2.0 * M_PI - b->az_last);
	fa = fa < 0.0 ? 0.0 : fa > 1.0 ? 1.0 : fa;
	size_t c = (size_t)j * (size_t)naz + (size_t)i;
	double *a = b->acc[c];
	if (b->stamp[c] != b->gen) {
		b->stamp[c] = b->gen;
		b->used[b->n_used++] = (uint32_t)c;
		a[0] = a[1] = a[2] = a[3] = 0.0;
	}
	double e0 = e * (1.0 - fe), e1 = e * fe;
	a[0] += e0 * (1.0 - fa);
	a[1] += e0 * fa;
	a[2] += e1 * (1.0 - fa);
	a[3] += e1 * fa;
	b->e_sum += e;
}

size_t umb_alb_bins_end(struct umb_alb_bins *b, double f[3], double tq[3], double *bound_N)
{
	const struct umb_table *t = b->t;
	const size_t na = t->n_az;
	const int *ch = b->ch;
	double F[6] = { 0, 0, 0, 0, 0, 0 };
	for (size_t k = 0; k < b->n_used; k++) {
		size_t c = b->used[k], j = c / na, i = c % na, i1 = i + 1 < na ? i + 1 : 0, s0, s1;
		const double *r0 = row_of(t, j, &s0), *r1 = row_of(t, j + 1, &s1), *a = b->acc[c];
		const double *v00 = r0 + i * s0, *v01 = r0 + i1 * s0, *v10 = r1 + i * s1, *v11 = r1 + i1 * s1;
		for (int q = 0; q < 6; q++)
			F[q] += (a[0] * v00[ch[q]] + a[1] * v01[ch[q]]) + (a[2] * v10[ch[q]] + a[3] * v11[ch[q]]);
	}
	for (int q = 0; q < 3; q++) {
		f[q] = F[q] / C_LIGHT;
		tq[q] = F[3 + q] / C_LIGHT;
	}
	/* the angles within UMB_ALB_BIN_ANGLE_RAD, and rounding (1e-10 of the
	 * largest sum, far above the ~1e-13 of a few thousand terms) */
	*bound_N = ((b->slope_az + b->slope_el) * UMB_ALB_BIN_ANGLE_RAD + 1e-10 * b->f_max) * b->e_sum /
		   C_LIGHT;
	return b->n_used;
}
