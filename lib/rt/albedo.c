/* Earth albedo sources (see umbra/albedo.h). */
#include "umbra/albedo.h"
#include "umbra/albedo_map.h"
#include "umbra/checked.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "umbra/cnum.h"
#include "umbra/vecmath.h"

#include "albedo_walk.h"

/* The arrays finish() derives from the reflectivities. */
static void free_derived(struct umb_albedo_map *m)
{
	free(m->cell_e);
	free(m->cell_area_m2);
	free(m->node);
	free(m->leaf);
	free(m->row_rad);
	free(m->row_cell);
	free(m->col_cs);
	free(m->cut_row);
	free(m->cut_col);
	free(m->patch_sat);
	free(m->patch_lat_cs);
	free(m->patch_lon_cs);
	free(m->patch_hw_cs);
	m->patch_sat = m->patch_lat_cs = m->patch_lon_cs = m->patch_hw_cs = NULL;
}

void umb_albedo_free(struct umb_albedo_map *m)
{
	if (!m)
		return;
	free(m->refl);
	free_derived(m);
	free(m);
}

/* Exact integral of the unit normal over the lat/lon rectangle on the
 * sphere of radius R (m^2): int e dA with dA = R^2 cos(lat) dlat dlon. */
static void rect_moment(double l0, double l1, double o0, double o1, double out[3])
{
	const double R2 = UMB_ALBEDO_R_EARTH_M * UMB_ALBEDO_R_EARTH_M;
	double cc = 0.5 * (l1 - l0) + 0.25 * (sin(2.0 * l1) - sin(2.0 * l0)); /* int cos^2 */
	double sc = 0.5 * (sin(l1) * sin(l1) - sin(l0) * sin(l0));              /* int sin cos */
	out[0] = R2 * cc * (sin(o1) - sin(o0));
	out[1] = R2 * cc * (cos(o0) - cos(o1));
	out[2] = R2 * sc * (o1 - o0);
}

/* rho int e e^T dA over the rectangle (xx yy zz xy xz yz, m^2): 4 x 4
 * Gauss-Legendre points in sin(lat) and lon, exact for the cos/sin
 * products to 1e-10 of a 10-degree cell. */
void umb_albedo_rect_m2(double l0, double l1, double o0, double o1, double rho, double m2[6])
{
	static const double x[4] = { -0.8611363115940526, -0.3399810435848563,
				     0.3399810435848563, 0.8611363115940526 };
	static const double wg[4] = { 0.3478548451374538, 0.6521451548625461,
				      0.6521451548625461, 0.3478548451374538 };
	const double R2 = UMB_ALBEDO_R_EARTH_M * UMB_ALBEDO_R_EARTH_M;
	double z0 = sin(l0), z1 = sin(l1), hz = 0.5 * (z1 - z0), ho = 0.5 * (o1 - o0);
	for (int q = 0; q < 6; q++)
		m2[q] = 0.0;
	for (int a = 0; a < 4; a++) {
		double z = 0.5 * (z0 + z1) + hz * x[a], c = sqrt(fmax(0.0, 1.0 - z * z));
		for (int b = 0; b < 4; b++) {
			double o = 0.5 * (o0 + o1) + ho * x[b], wt = rho * R2 * wg[a] * wg[b] * hz * ho;
			double e[3] = { c * cos(o), c * sin(o), z };
			m2[0] += wt * e[0] * e[0];
			m2[1] += wt * e[1] * e[1];
			m2[2] += wt * e[2] * e[2];
			m2[3] += wt * e[0] * e[1];
			m2[4] += wt * e[0] * e[2];
			m2[5] += wt * e[1] * e[2];
		}
	}
}

static void unit_latlon(double lat, double lon, double e[3])
{
	umb_v3_set(e, cos(lat) * cos(lon), cos(lat) * sin(lon), sin(lat));
}

/* The spread of a node about its light centroid (umbra/albedo.h s2_m2,
 * s3_m2): |n - c|^2 = 1 + |c|^2 - 2 n.c, n.c >= |c| cos(r + beta) over the
 * nested cap of radius r about c_e, beta the angle of c from c_e. */
static void node_spread(struct umb_albedo_node *nd)
{
	nd->s2_m2 = nd->s3_m2 = 0.0;
	if (!(nd->w_m2 > 0.0))
		return;
	double c[3], cn;
	umb_v3_scale(c, nd->m_e, 1.0 / nd->w_m2);
	cn = umb_v3_norm(c);
	double rn = nd->cos_rn <= -1.0 ? M_PI : acos(fmax(-1.0, fmin(1.0, nd->cos_rn)));
	double beta = cn > 0.0 ? acos(fmax(-1.0, fmin(1.0, umb_v3_dot(c, nd->c_e) / cn))) : M_PI;
	double far = cn * cos(fmin(M_PI, rn + beta + 1e-9));
	double rmax = sqrt(fmax(0.0, 1.0 + cn * cn - 2.0 * far)) * (1.0 + 1e-12);
	nd->s2_m2 = nd->w_m2 * fmax(0.0, 1.0 - cn * cn) + 1e-15 * nd->w_m2;
	nd->s3_m2 = rmax * nd->s2_m2;
}

/* Quadtree over the cells: each node halves the longer side (in angle) of
 * its rectangle of cells. */
static int32_t build(struct umb_albedo_map *m, size_t i0, size_t i1, size_t j0, size_t j1)
{
	const double dlat = M_PI / m->n_lat, dlon = 2.0 * M_PI / m->n_lon;
	int32_t id = (int32_t)m->n_nodes++;
	struct umb_albedo_node *nd = m->node + id;
	nd->lat0 = -M_PI_2 + dlat * (double)i0;
	nd->lat1 = -M_PI_2 + dlat * (double)i1;
	nd->lon0 = -M_PI + dlon * (double)j0;
	nd->lon1 = -M_PI + dlon * (double)j1;
	double lat_c = 0.5 * (nd->lat0 + nd->lat1), lon_c = 0.5 * (nd->lon0 + nd->lon1);
	unit_latlon(lat_c, lon_c, nd->c_e);
	if (0.5 * (nd->lon1 - nd->lon0) > M_PI_2) {
		nd->cos_r = -1.0; /* wider than a hemisphere: no useful bound */
		nd->sin_r = 0.0;
	} else {
		/* the farthest point of a rectangle at most pi wide is a corner */
		double cmin = 1.0, e[3];
		const double la[2] = { nd->lat0, nd->lat1 }, lo[2] = { nd->lon0, nd->lon1 };
		for (int a = 0; a < 2; a++)
			for (int b = 0; b < 2; b++) {
				unit_latlon(la[a], lo[b], e);
				cmin = fmin(cmin, umb_v3_dot(e, nd->c_e));
			}
		double r = acos(fmax(-1.0, fmin(1.0, cmin))) + 1e-12;
		nd->cos_r = cos(r);
		nd->sin_r = sin(r);
	}
	nd->cos_rn = nd->cos_r;
	nd->sin_rn = nd->sin_r;
	if (i1 - i0 == 1 && j1 - j0 == 1) {
		nd->child[0] = nd->child[1] = -1;
		nd->cell = (uint32_t)(i0 * m->n_lon + j0);
		m->leaf[nd->cell] = id;
		double mo[3], rho = m->refl[nd->cell];
		rect_moment(nd->lat0, nd->lat1, nd->lon0, nd->lon1, mo);
		umb_v3_scale(nd->m_e, mo, rho);
		nd->w_m2 = rho * m->cell_area_m2[i0];
		umb_albedo_rect_m2(nd->lat0, nd->lat1, nd->lon0, nd->lon1, rho, nd->m2_e);
		node_spread(nd);
		nd->s2_cells_m2 = nd->s2_m2;
		nd->s3_cells_m2 = nd->s3_m2;
		nd->sin_r_cells = nd->cos_r > 0.0 ? nd->sin_r : 1.0;
		return id;
	}
	int32_t a, b;
	double w_lat = (double)(i1 - i0) * dlat;
	double w_lon = (double)(j1 - j0) * dlon * cos(fmin(fabs(nd->lat0), fabs(nd->lat1)));
	if (nd->lat0 < 0.0 && nd->lat1 > 0.0)
		w_lon = (double)(j1 - j0) * dlon;
	if ((w_lat >= w_lon && i1 - i0 > 1) || j1 - j0 == 1) {
		size_t im = i0 + (i1 - i0) / 2;
		a = build(m, i0, im, j0, j1);
		b = build(m, im, i1, j0, j1);
	} else {
		size_t jm = j0 + (j1 - j0) / 2;
		a = build(m, i0, i1, j0, jm);
		b = build(m, i0, i1, jm, j1);
	}
	nd = m->node + id; /* m->node does not move: sized up front */
	nd->child[0] = a;
	nd->child[1] = b;
	umb_v3_add(nd->m_e, m->node[a].m_e, m->node[b].m_e);
	nd->w_m2 = m->node[a].w_m2 + m->node[b].w_m2;
	for (int q = 0; q < 6; q++)
		nd->m2_e[q] = m->node[a].m2_e[q] + m->node[b].m2_e[q];
	nd->cell = 0;
	/* nested radius: the children's caps about c_e (triangle inequality),
	 * 1e-9 rad more at each level so that rounding cannot let a cell's own
	 * cap reach past an ancestor's */
	double rn = nd->cos_r <= -1.0 ? M_PI : acos(fmax(-1.0, fmin(1.0, nd->cos_r)));
	for (int q = 0; q < 2; q++) {
		const struct umb_albedo_node *ch = m->node + nd->child[q];
		double rc = ch->cos_rn <= -1.0 ? M_PI : acos(fmax(-1.0, fmin(1.0, ch->cos_rn)));
		double d = acos(fmax(-1.0, fmin(1.0, umb_v3_dot(nd->c_e, ch->c_e))));
		rn = fmax(rn, d + rc + 1e-9);
	}
	if (rn >= M_PI) {
		nd->cos_rn = -1.0;
		nd->sin_rn = 0.0;
	} else {
		nd->cos_rn = cos(rn);
		nd->sin_rn = sin(rn);
	}
	node_spread(nd);
	nd->s2_cells_m2 = m->node[a].s2_cells_m2 + m->node[b].s2_cells_m2;
	nd->s3_cells_m2 = m->node[a].s3_cells_m2 + m->node[b].s3_cells_m2;
	nd->sin_r_cells = fmax(m->node[a].sin_r_cells, m->node[b].sin_r_cells);
	return id;
}

/* The cell of column 0 of band i at reflectivity 1 in the frame of its
 * centroid (a cell is symmetric about its central meridian, so every
 * cell of the band is this one turned about the polar axis): area, |M1| /
 * area, cos and sin of the centroid's latitude, and the spread C = M2 - W
 * c c^T as cc, cn, nn, ee (c-e and n-e vanish by the symmetry). */
static void row_cell(const struct umb_albedo_map *m, size_t i, double out[UMB_ALBEDO_ROW_CELL])
{
	const double dlat = M_PI / m->n_lat, dlon = 2.0 * M_PI / m->n_lon;
	double l0 = -M_PI_2 + dlat * (double)i, l1 = -M_PI_2 + dlat * (double)(i + 1);
	double o0 = -M_PI, o1 = -M_PI + dlon, mo[3], m2[6], A = m->cell_area_m2[i];
	rect_moment(l0, l1, o0, o1, mo);
	umb_albedo_rect_m2(l0, l1, o0, o1, 1.0, m2);
	double c[3] = { mo[0] / A, mo[1] / A, mo[2] / A }, al = umb_v3_norm(c);
	double cxy = hypot(c[0], c[1]) / al, cz = c[2] / al, lon = atan2(c[1], c[0]);
	double e1[3] = { cxy * cos(lon), cxy * sin(lon), cz };
	double e2[3] = { -cz * cos(lon), -cz * sin(lon), cxy };
	double e3[3] = { -sin(lon), cos(lon), 0.0 };
	double C[3][3] = { { m2[0] - A * c[0] * c[0], m2[3] - A * c[0] * c[1], m2[4] - A * c[0] * c[2] },
			   { 0, m2[1] - A * c[1] * c[1], m2[5] - A * c[1] * c[2] },
			   { 0, 0, m2[2] - A * c[2] * c[2] } };
	C[1][0] = C[0][1];
	C[2][0] = C[0][2];
	C[2][1] = C[1][2];
	double Ce1[3], Ce2[3], Ce3[3];
	umb_m3_mul_v3(Ce1, (const double (*)[3])C, e1);
	umb_m3_mul_v3(Ce2, (const double (*)[3])C, e2);
	umb_m3_mul_v3(Ce3, (const double (*)[3])C, e3);
	out[0] = A;
	out[1] = al;
	out[2] = cxy;
	out[3] = cz;
	out[4] = umb_v3_dot(e1, Ce1);
	out[5] = umb_v3_dot(e2, Ce1);
	out[6] = umb_v3_dot(e2, Ce2);
	out[7] = umb_v3_dot(e3, Ce3);
	/* the half-sizes of the soft piece of a cell crossed by an edge */
	out[8] = 0.5 * (l1 - l0);
	out[9] = 0.5 * dlon * cos(0.5 * (l0 + l1));
}

/* The trigonometry of the 2 x 2 pieces of a cut cell (albedo_integrate.c
 * cell), from the leaves' own bounds by cell's own expressions, so that
 * the pieces are the same to the bit as computed there. */
static void cut_tables(struct umb_albedo_map *m)
{
	for (size_t i = 0; i < m->n_lat; i++) {
		const struct umb_albedo_node *nd = m->node + m->leaf[i * m->n_lon];
		double lh = 0.5 * (nd->lat0 + nd->lat1), b[3] = { nd->lat0, lh, nd->lat1 };
		for (int h = 0; h < 2; h++) {
			double l0 = b[h], l1 = b[h + 1], lm = 0.5 * (l0 + l1), *o = m->cut_row + 10 * i + 5 * h;
			o[0] = cos(lm);
			o[1] = sin(lm);
			o[2] = (l0 < 0.0 && l1 > 0.0) ? 1.0 : cos(fmin(fabs(l0), fabs(l1)));
			o[3] = sin(l0);
			o[4] = sin(l1);
		}
	}
	for (size_t j = 0; j < m->n_lon; j++) {
		const struct umb_albedo_node *nd = m->node + m->leaf[j];
		double oh = 0.5 * (nd->lon0 + nd->lon1), b[3] = { nd->lon0, oh, nd->lon1 };
		for (int h = 0; h < 2; h++) {
			double om = 0.5 * (b[h] + b[h + 1]);
			m->cut_col[4 * j + 2 * h] = cos(om);
			m->cut_col[4 * j + 2 * h + 1] = sin(om);
		}
	}
}

/* Cell centres, band areas, the global mean and the quadtree of a map
 * whose refl is set. */
static enum umb_status finish(struct umb_albedo_map *m, struct umb_err *err)
{
	const double R = UMB_ALBEDO_R_EARTH_M, dlon = 2.0 * M_PI / m->n_lon;
	double sum = 0.0, wsum = 0.0, rmax = 0.0;
	size_t bytes, nodes;
	if (!umb_mul3_size(m->n_lat, m->n_lon, 3 * sizeof *m->cell_e, &bytes) ||
	    !umb_mul3_size(m->n_lat, m->n_lon, 2 * sizeof *m->node, &nodes) ||
	    m->n_lat * m->n_lon > INT32_MAX / 2)
		return umb_err_set(err, UMB_ERR_NOMEM, "albedo: %zu x %zu cells is too large",
				   m->n_lat, m->n_lon);
	free_derived(m);
	m->cell_e = malloc(bytes);
	m->cell_area_m2 = malloc(m->n_lat * sizeof *m->cell_area_m2);
	m->node = malloc(nodes);
	m->leaf = malloc(m->n_lat * m->n_lon * sizeof *m->leaf);
	m->row_rad = malloc(2 * m->n_lat * sizeof *m->row_rad);
	m->row_cell = malloc(UMB_ALBEDO_ROW_CELL * m->n_lat * sizeof *m->row_cell);
	m->col_cs = malloc(2 * m->n_lon * sizeof *m->col_cs);
	m->cut_row = malloc(10 * m->n_lat * sizeof *m->cut_row);
	m->cut_col = malloc(4 * m->n_lon * sizeof *m->cut_col);
	m->n_nodes = 0;
	if (!m->cell_e || !m->cell_area_m2 || !m->node || !m->leaf || !m->row_rad || !m->row_cell ||
	    !m->col_cs || !m->cut_row || !m->cut_col)
		return umb_err_set(err, UMB_ERR_NOMEM, "albedo: out of memory for %zu x %zu cells",
				   m->n_lat, m->n_lon);
	for (size_t i = 0; i < m->n_lat; i++) {
		double l0 = -M_PI_2 + M_PI * (double)i / m->n_lat;
		double l1 = -M_PI_2 + M_PI * (double)(i + 1) / m->n_lat;
		/* band area on the sphere: 2 pi R^2 (sin l1 - sin l0), per cell / n_lon */
		m->cell_area_m2[i] = R * R * dlon * (sin(l1) - sin(l0));
		double lat = 0.5 * (l0 + l1);
		for (size_t j = 0; j < m->n_lon; j++) {
			double lon = -M_PI + dlon * ((double)j + 0.5);
			unit_latlon(lat, lon, m->cell_e + 3 * (i * m->n_lon + j));
			sum += m->cell_area_m2[i] * m->refl[i * m->n_lon + j];
			rmax = fmax(rmax, m->refl[i * m->n_lon + j]);
			wsum += m->cell_area_m2[i];
		}
	}
	m->global_mean = sum / wsum;
	m->refl_max = rmax;
	build(m, 0, m->n_lat, 0, m->n_lon);
	for (size_t i = 0; i < m->n_lat; i++) {
		double lo = M_PI, hi = 0.0;
		for (size_t j = 0; j < m->n_lon; j++) {
			const struct umb_albedo_node *nd = m->node + m->leaf[i * m->n_lon + j];
			double r = nd->cos_r <= -1.0 ? M_PI : acos(fmax(-1.0, fmin(1.0, nd->cos_r)));
			lo = fmin(lo, r);
			hi = fmax(hi, r);
		}
		m->row_rad[2 * i] = lo;
		m->row_rad[2 * i + 1] = hi;
		row_cell(m, i, m->row_cell + UMB_ALBEDO_ROW_CELL * i);
	}
	for (size_t j = 0; j < m->n_lon; j++) {
		double lon = -M_PI + dlon * ((double)j + 0.5);
		m->col_cs[2 * j] = cos(lon);
		m->col_cs[2 * j + 1] = sin(lon);
	}
	cut_tables(m);
	if (umb_alb_patches_build(m))
		return umb_err_set(err, UMB_ERR_NOMEM, "albedo: out of memory for %zu x %zu cells",
				   m->n_lat, m->n_lon);
	return UMB_OK;
}

enum umb_status umb_albedo_uniform(size_t n_lat, size_t n_lon, double refl,
				   struct umb_albedo_map **out, struct umb_err *err)
{
	size_t n_cells;
	/* checked: 3 doubles per cell must fit in a size_t */
	if (n_lat < 1 || n_lon < 1 || !(refl >= 0.0 && refl <= 1.5) ||
	    !umb_mul3_size(n_lat, n_lon, 3 * sizeof(double), &n_cells))
		return umb_err_set(err, UMB_ERR_INVALID,
				   "albedo: uniform map of %zu x %zu cells of reflectivity %g: need cells "
				   "and a reflectivity in [0, 1.5]", n_lat, n_lon, refl);
	struct umb_albedo_map *m = calloc(1, sizeof *m);
	if (!m)
		return umb_err_set(err, UMB_ERR_NOMEM, "albedo: out of memory");
	m->n_lat = n_lat;
	m->n_lon = n_lon;
	m->refl = malloc(n_lat * n_lon * sizeof *m->refl);
	if (!m->refl) {
		umb_albedo_free(m);
		return umb_err_set(err, UMB_ERR_NOMEM, "albedo: out of memory");
	}
	for (size_t k = 0; k < n_lat * n_lon; k++)
		m->refl[k] = refl;
	enum umb_status st = finish(m, err);
	if (st) {
		umb_albedo_free(m);
		return st;
	}
	*out = m;
	return UMB_OK;
}

enum umb_status umb_albedo_from_values(size_t n_lat, size_t n_lon, const double *refl,
				       struct umb_albedo_map **out, struct umb_err *err)
{
	struct umb_albedo_map *m = NULL;
	enum umb_status st = umb_albedo_uniform(n_lat, n_lon, 0.0, &m, err);
	if (st)
		return st;
	for (size_t k = 0; k < n_lat * n_lon; k++) {
		if (!(refl[k] >= 0.0 && refl[k] <= 1.5)) {
			umb_albedo_free(m);
			return umb_err_set(err, UMB_ERR_INVALID,
					   "albedo: cell %zu (row %zu, column %zu): reflectivity %g "
					   "outside [0, 1.5]", k, k / n_lon, k % n_lon, refl[k]);
		}
		m->refl[k] = refl[k];
	}
	st = finish(m, err);
	if (st) {
		umb_albedo_free(m);
		return st;
	}
	*out = m;
	return UMB_OK;
}

/* A .ualb map file (umbra/albedo_map.h): its mean values. */
static enum umb_status load_map_file(const char *path, struct umb_albedo_map **out,
				     struct umb_err *err)
{
	struct umb_albedo_grid *g = NULL;
	enum umb_status st = umb_albedo_grid_read(path, &g, err);
	if (!st)
		st = umb_albedo_map_from_grid(g, out, err);
	umb_albedo_grid_free(g);
	return st;
}

enum umb_status umb_albedo_load(const char *path, struct umb_albedo_map **out,
				struct umb_err *err)
{
	if (umb_albedo_file_is_map(path))
		return load_map_file(path, out, err);
	FILE *fp = fopen(path, "r");
	if (!fp)
		return umb_err_set(err, UMB_ERR_IO, "%s: %s", path, strerror(errno));
	struct umb_albedo_map *m = calloc(1, sizeof *m);
	size_t cap = 0, n = 0, line_no = 0, cols = 0;
	enum umb_status st = UMB_OK;
	char line[65536];
	if (!m) {
		fclose(fp);
		return umb_err_set(err, UMB_ERR_NOMEM, "%s: out of memory", path);
	}
	while (!st && fgets(line, sizeof line, fp)) {
		size_t len = strlen(line), c = 0;
		line_no++;
		if (len == sizeof line - 1 && line[len - 1] != '\n') {
			st = umb_err_set(err, UMB_ERR_PARSE, "%s:%zu: line longer than %zu bytes", path,
					 line_no, sizeof line - 2);
			break;
		}
		char *p = line;
		while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n')
			p++;
		if (!*p)
			continue; /* blank line */
		for (;;) {
			char *end;
			double v = umb_strtod_c(p, &end);
			if (end == p || !isfinite(v) || v < 0.0 || v > 1.5) {
				st = umb_err_set(err, UMB_ERR_PARSE,
						 "%s:%zu: column %zu: not a reflectivity fraction in [0, 1.5]",
						 path, line_no, c + 1);
				break;
			}
			if (n == cap) {
				size_t nc = cap ? 2 * cap : 4096;
				double *r = realloc(m->refl, nc * sizeof *r);
				if (!r) {
					st = umb_err_set(err, UMB_ERR_NOMEM, "%s: out of memory", path);
					break;
				}
				m->refl = r;
				cap = nc;
			}
			m->refl[n++] = v;
			c++;
			p = end;
			while (*p == ' ' || *p == '\t')
				p++;
			if (*p == ',') {
				p++;
				continue;
			}
			if (*p == '\r' || *p == '\n' || !*p)
				break;
			st = umb_err_set(err, UMB_ERR_PARSE, "%s:%zu: column %zu: unexpected '%c'", path,
					 line_no, c, *p);
			break;
		}
		if (st)
			break;
		if (m->n_lat == 0)
			cols = c;
		else if (c != cols)
			st = umb_err_set(err, UMB_ERR_PARSE, "%s:%zu: %zu values, the first row has %zu",
					 path, line_no, c, cols);
		m->n_lat++;
	}
	if (!st && ferror(fp))
		st = umb_err_set(err, UMB_ERR_IO, "%s: read error", path);
	fclose(fp);
	if (!st && (m->n_lat < 2 || cols < 2))
		st = umb_err_set(err, UMB_ERR_PARSE, "%s: need at least 2 x 2 values, got %zu x %zu",
				 path, m->n_lat, cols);
	m->n_lon = cols;
	if (!st)
		st = finish(m, err);
	if (st) {
		umb_albedo_free(m);
		return st;
	}
	*out = m;
	return UMB_OK;
}

