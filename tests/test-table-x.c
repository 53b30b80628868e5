/* Tables with extra axes (speed ratio, temperature ratio, ...): the
 * version-2 file layout, slices, parts and merge, interpolation over the
 * extra axes (known answers), range specs and bad files. */
#include <glib.h>
#include <glib/gstdio.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "umbra/table.h"
#include "testutil.h"

#define DEG (M_PI / 180.0)
#define NCH 3

static const struct umb_table_channel chans[NCH] = {
	{ "Fx", "m^2" }, { "Fy", "m^2" }, { "Fz", "m^2" },
};

/* Channel c at direction u, speed ratio s, temperature ratio r: linear in
 * s and r, so linear interpolation over those axes is exact up to rounding. */
static double fval(int c, const double u[3], double s, double r)
{
	double g = c == 0 ? 0.7 * u[0] - 0.2 * u[1] : c == 1 ? 1.0 + u[2] : -0.5 + 0.3 * u[1];
	return g * (1.0 + 0.25 * s) + (c + 1) * 0.125 * r;
}

static const double s_nodes[4] = { 2.0, 4.0, 7.5, 10.0 };
static const double r_nodes[2] = { 0.1, 0.5 };

/* 10-degree full-sphere table of fval over s_nodes (and r_nodes when two),
 * part i of n. */
static struct umb_table *make_x(int two, uint32_t i, uint32_t n)
{
	double *az, *el;
	size_t naz, nel;
	struct umb_table *t = NULL;
	struct umb_err err = { 0 };
	g_assert_cmpint(umb_table_grid_full(UMB_TABLE_AXIS_AZ, 10, &az, &naz, &err), ==, UMB_OK);
	g_assert_cmpint(umb_table_grid_full(UMB_TABLE_AXIS_EL, 10, &el, &nel, &err), ==, UMB_OK);
	g_assert_cmpint(umb_table_new_part("drag", az, naz, el, nel, chans, NCH, i, n, &t, &err), ==,
			UMB_OK);
	g_assert_cmpint(umb_table_add_axis(t, UMB_TABLE_AXIS_SPEED_RATIO, "1", s_nodes, 4, &err),
			==, UMB_OK);
	if (two)
		g_assert_cmpint(umb_table_add_axis(t, UMB_TABLE_AXIS_TEMP_RATIO, "1", r_nodes, 2, &err),
				==, UMB_OK);
	g_assert_cmpuint(t->n_slices, ==, two ? 8 : 4);
	for (size_t k = 0; k < t->n_slices; k++) {
		size_t ix[UMB_TABLE_MAX_X] = { 0, 0 };
		umb_table_slice_index(t, k, ix);
		double s = s_nodes[ix[0]], r = two ? r_nodes[ix[1]] : 0.3;
		for (size_t d = t->d0; d < t->d1; d++) {
			double u[3];
			umb_table_dir(t, d, u, NULL, NULL);
			double *v = umb_table_values_x(t, k, d);
			g_assert_nonnull(v);
			for (int c = 0; c < NCH; c++)
				v[c] = fval(c, u, s, r);
		}
	}
	umb_table_set_prov(t, "test", "x", &err);
	free(az);
	free(el);
	return t;
}

/* umb_table_values() of a table with extra axes is slice 0 of the
 * direction (the slices of a direction are adjacent in the payload; it
 * used to step by n_channels only, which read other directions' slices:
 * the Studio's force map of a speed-ratio table came out striped). */
static void test_values_slice0(void)
{
	for (int two = 0; two < 2; two++) {
		struct umb_table *t = make_x(two, 0, 1);
		for (size_t d = t->d0; d < t->d1; d++) {
			double u[3];
			umb_table_dir(t, d, u, NULL, NULL);
			const double *v = umb_table_values_const(t, d);
			g_assert_true(v == umb_table_values_x_const(t, 0, d));
			g_assert_true(umb_table_values(t, d) == v);
			for (int c = 0; c < NCH; c++)
				g_assert_cmpfloat(v[c], ==, fval(c, u, s_nodes[0], two ? r_nodes[0] : 0.3));
		}
		g_assert_null(umb_table_values_const(t, t->d1));
		umb_table_free(t);
	}
}

/* A 2-axis table still writes version 1.0; one with extra axes 2.0; the
 * round trip keeps the bytes and the axes; mmap reads it in place. */
static void test_roundtrip(void)
{
	struct umb_err err = { 0 };
	struct umb_table *t = make_x(1, 0, 1), *r = NULL;
	g_assert_cmpint(umb_table_prepare(t, &err), ==, UMB_OK);
	void *b1, *b2;
	size_t l1, l2;
	g_assert_cmpint(umb_table_encode(t, &b1, &l1, &err), ==, UMB_OK);
	const unsigned char *p = b1;
	g_assert_cmpint(p[8] | p[9] << 8, ==, 2);
	g_assert_cmpint(p[10] | p[11] << 8, ==, 0);
	g_assert_cmpint(umb_table_read_mem(b1, l1, "x.utab", &r, &err), ==, UMB_OK);
	g_assert_cmpuint(r->n_x, ==, 2);
	g_assert_cmpstr(r->x[0].name, ==, "speed_ratio");
	g_assert_cmpstr(r->x[1].name, ==, "temp_ratio");
	g_assert_cmpstr(r->x[0].unit, ==, "1");
	g_assert_cmpuint(r->x[0].n, ==, 4);
	g_assert_cmpuint(r->n_slices, ==, 8);
	g_assert_cmpmem(r->x[0].nodes, 4 * sizeof(double), s_nodes, sizeof s_nodes);
	g_assert_cmpint(umb_table_axis_index(r, "temp_ratio"), ==, 1);
	g_assert_cmpint(umb_table_encode(r, &b2, &l2, &err), ==, UMB_OK);
	g_assert_cmpmem(b1, l1, b2, l2);
	free(b2);

	char *dir = g_dir_make_tmp("umbra-tx-XXXXXX", NULL), *path = g_build_filename(dir, "x.utab", NULL);
	g_assert_cmpint(umb_table_write(t, path, &err), ==, UMB_OK);
	struct umb_table *m = NULL;
	g_assert_cmpint(umb_table_open(path, UMB_TABLE_OPEN_MMAP, &m, &err), ==, UMB_OK);
	const double u[3] = { 0.3, -0.5, 0.2 }, x[2] = { 5.0, 0.2 };
	double a[NCH], c[NCH];
	g_assert_cmpint(umb_table_interp_x(r, u, x, UMB_INTERP_BILINEAR, a), ==, UMB_OK);
	g_assert_cmpint(umb_table_interp_x(m, u, x, UMB_INTERP_BILINEAR, c), ==, UMB_OK);
	g_assert_cmpmem(a, sizeof a, c, sizeof c);
	/* the plain lookup refuses a table with extra axes */
	g_assert_cmpint(umb_table_interp(m, u, UMB_INTERP_BILINEAR, a), ==, UMB_ERR_INVALID);
	/* CSV: one row per direction and slice, axis columns after az, el */
	char *csv = g_build_filename(dir, "x.csv", NULL), *text = NULL;
	g_assert_cmpint(umb_table_export_csv(m, csv, &err), ==, UMB_OK);
	g_assert_true(g_file_get_contents(csv, &text, NULL, NULL));
	g_assert_true(g_str_has_prefix(text, "az_deg,el_deg,speed_ratio [1],temp_ratio [1],Fx [m^2]"));
	size_t lines = 0;
	for (const char *q = text; *q; q++)
		lines += *q == '\n';
	g_assert_cmpuint(lines, ==, 1 + 8 * umb_table_n_dirs(m));
	g_free(text);
	/* SPAD holds one grid: refused, nothing written */
	char *spad = g_build_filename(dir, "x.spad", NULL);
	g_assert_cmpint(umb_table_export_spad(m, spad, &err), ==, UMB_ERR_UNSUPPORTED);
	g_assert_nonnull(strstr(err.msg, "speed_ratio"));
	g_assert_false(g_file_test(spad, G_FILE_TEST_EXISTS));
	g_remove(spad);
	g_remove(csv);
	g_remove(path);
	g_rmdir(dir);
	g_free(spad);
	g_free(csv);
	g_free(path);
	g_free(dir);
	umb_table_free(m);
	free(b1);
	umb_table_free(r);
	umb_table_free(t);
}

/* Interpolation: at every node of the extra axes the slice's value exactly;
 * between nodes linear in s and r (fval is linear in both: the blend of the
 * direction interpolations equals the direction interpolation of fval at
 * (s, r) within rounding, 1e-14 of the value scale); policies outside. */
static void test_interp(void)
{
	struct umb_err err = { 0 };
	struct umb_table *t = make_x(1, 0, 1);
	g_assert_cmpint(umb_table_prepare(t, &err), ==, UMB_OK);
	GRand *rng = g_rand_new_with_seed(16);
	double worst = 0;
	for (int n = 0; n < 2000; n++) {
		double u[3] = { g_rand_double_range(rng, -1, 1), g_rand_double_range(rng, -1, 1),
				g_rand_double_range(rng, -1, 1) };
		double x[2] = { g_rand_double_range(rng, 2, 10), g_rand_double_range(rng, 0.1, 0.5) };
		double got[NCH], lo[NCH];
		if (n % 4 == 0) /* on a node of both axes */
			x[0] = s_nodes[n % 16 / 4], x[1] = r_nodes[n % 8 / 4];
		g_assert_cmpint(umb_table_interp_x(t, u, x, UMB_INTERP_BILINEAR, got), ==, UMB_OK);
		/* reference: direction interpolation of each bracketing slice by
		 * umb_table_interp on the slice views, blended by hand */
		size_t i = 0, j = x[1] > r_nodes[0] ? 0 : 0;
		while (i + 2 < 4 && x[0] >= s_nodes[i + 1])
			i++;
		double fs = (x[0] - s_nodes[i]) / (s_nodes[i + 1] - s_nodes[i]);
		double fr = (x[1] - r_nodes[0]) / (r_nodes[1] - r_nodes[0]);
		double ref[NCH] = { 0 };
		for (int a = 0; a < 2; a++)
			for (int b = 0; b < 2; b++) {
				size_t k = (i + a) * 2 + j + b;
				double w = (a ? fs : 1 - fs) * (b ? fr : 1 - fr);
				g_assert_cmpint(umb_table_interp(&t->slice_[k], u, UMB_INTERP_BILINEAR, lo),
						==, UMB_OK);
				for (int c = 0; c < NCH; c++)
					ref[c] += w * lo[c];
			}
		for (int c = 0; c < NCH; c++) {
			worst = fmax(worst, fabs(got[c] - ref[c]));
			umb_assert_abs(got[c], ref[c], 1e-14, "blend of slices");
		}
		if (n % 4 == 0) { /* node: exactly the slice */
			size_t k = (size_t)(n % 16 / 4) * 2 + (size_t)(n % 8 / 4);
			g_assert_cmpint(umb_table_interp(&t->slice_[k], u, UMB_INTERP_BILINEAR, lo), ==,
					UMB_OK);
			g_assert_cmpmem(got, sizeof got, lo, sizeof lo);
		}
	}
	/* at a grid direction (a node: no direction error) the linear function
	 * of s and r comes back within rounding anywhere between the nodes */
	for (int n = 0; n < 200; n++) {
		size_t d = (size_t)g_rand_int_range(rng, 0, (int)umb_table_n_dirs(t));
		double u[3], got[NCH];
		umb_table_dir(t, d, u, NULL, NULL);
		if (fabs(u[2]) == 1.0)
			continue; /* poles: the pole-row mean */
		double x[2] = { g_rand_double_range(rng, 2, 10), g_rand_double_range(rng, 0.1, 0.5) };
		g_assert_cmpint(umb_table_interp_x(t, u, x, UMB_INTERP_BILINEAR, got), ==, UMB_OK);
		double un[3];
		umb_table_dir(t, d, un, NULL, NULL);
		for (int c = 0; c < NCH; c++)
			umb_assert_abs(got[c], fval(c, un, x[0], x[1]), 1e-13, "linear in s, r");
	}
	g_test_message("VALIDATION|Table extra axes|blend of slice lookups, 2000 random points|2000|%.2g|1e-14|abs",
		       worst);
	/* outside the speed-ratio axis: clamp (default), extrapolate, strict */
	const double u[3] = { 1, 0, 0 };
	double a[NCH], e[NCH], lo[NCH];
	double xo[2] = { 12.0, 0.1 }, xe[2] = { 10.0, 0.1 };
	g_assert_cmpint(umb_table_interp_x(t, u, xo, UMB_INTERP_BILINEAR, a), ==, UMB_OK);
	g_assert_cmpint(umb_table_interp_x(t, u, xe, UMB_INTERP_BILINEAR, lo), ==, UMB_OK);
	g_assert_cmpmem(a, sizeof a, lo, sizeof lo);
	g_assert_cmpint(umb_table_interp_x(t, u, xo, UMB_INTERP_BILINEAR | UMB_INTERP_EXTRAPOLATE, e),
			==, UMB_OK);
	for (int c = 0; c < NCH; c++)
		umb_assert_abs(e[c], fval(c, u, 12.0, 0.1), 1e-13, "extrapolated linearly");
	double keep[NCH] = { 42, 42, 42 };
	g_assert_cmpint(umb_table_interp_x(t, u, xo, UMB_INTERP_BILINEAR | UMB_INTERP_STRICT, keep),
			==, UMB_ERR_RANGE);
	g_assert_cmpfloat(keep[0], ==, 42);
	double xn[2] = { NAN, 0.1 };
	g_assert_cmpint(umb_table_interp_x(t, u, xn, UMB_INTERP_BILINEAR, keep), ==, UMB_ERR_INVALID);
	g_assert_cmpint(umb_table_interp_x(t, u, NULL, UMB_INTERP_BILINEAR, keep), ==, UMB_ERR_INVALID);
	g_assert_cmpfloat(keep[0], ==, 42);
	g_rand_free(rng);
	umb_table_free(t);
}

/* Parts over directions hold every slice; merged they give the bytes of
 * the one-process table. */
static void test_parts(void)
{
	struct umb_err err = { 0 };
	struct umb_table *whole = make_x(1, 0, 1), *parts[3], *merged = NULL;
	for (uint32_t i = 0; i < 3; i++)
		parts[i] = make_x(1, i, 3);
	const struct umb_table *pp[3] = { parts[2], parts[0], parts[1] };
	g_assert_cmpint(umb_table_merge(pp, 3, &merged, &err), ==, UMB_OK);
	void *b1, *b2, *b3;
	size_t l1, l2, l3;
	g_assert_cmpint(umb_table_encode(whole, &b1, &l1, &err), ==, UMB_OK);
	g_assert_cmpint(umb_table_encode(merged, &b2, &l2, &err), ==, UMB_OK);
	g_assert_cmpmem(b1, l1, b2, l2);
	/* a part round-trips */
	struct umb_table *r = NULL;
	g_assert_cmpint(umb_table_encode(parts[1], &b3, &l3, &err), ==, UMB_OK);
	g_assert_cmpint(umb_table_read_mem(b3, l3, "p.utab", &r, &err), ==, UMB_OK);
	g_assert_cmpuint(r->d0, ==, parts[1]->d0);
	g_assert_cmpmem(r->data, r->n_slices * (r->d1 - r->d0) * NCH * sizeof(double), parts[1]->data,
			parts[1]->n_slices * (r->d1 - r->d0) * NCH * sizeof(double));
	umb_table_free(r);
	/* a part with other speed-ratio nodes does not merge */
	struct umb_table *odd = make_x(0, 1, 3);
	const struct umb_table *pq[3] = { parts[0], odd, parts[2] };
	struct umb_table *bad = NULL;
	g_assert_cmpint(umb_table_merge(pq, 3, &bad, &err), ==, UMB_ERR_INVALID);
	g_assert_nonnull(strstr(err.msg, "extra axes"));
	umb_table_free(odd);
	free(b1);
	free(b2);
	free(b3);
	for (int i = 0; i < 3; i++)
		umb_table_free(parts[i]);
	umb_table_free(merged);
	umb_table_free(whole);
}

static void crc_fix(unsigned char *b, size_t len)
{
	uint32_t c = umb_crc32(0, b, len - 4);
	for (int i = 0; i < 4; i++)
		b[len - 4 + i] = (unsigned char)(c >> (8 * i));
}

/* Bad files: each refused with UMB_ERR_FORMAT naming the file and offset. */
static void test_bad_files(void)
{
	struct umb_err err = { 0 };
	struct umb_table *t = make_x(0, 0, 1), *r = NULL;
	void *b0;
	size_t len;
	g_assert_cmpint(umb_table_encode(t, &b0, &len, &err), ==, UMB_OK);
	unsigned char *b = g_malloc(len);
	const unsigned char *src = b0;
	uint32_t hlen = (uint32_t)src[12] | (uint32_t)src[13] << 8 | (uint32_t)src[14] << 16 |
			(uint32_t)src[15] << 24;
	/* find the axes section: the name "speed_ratio" */
	size_t xo = 0;
	for (size_t i = 120; i + 11 < hlen; i++)
		if (!memcmp(src + i, "speed_ratio", 11)) {
			xo = i - 8;
			break;
		}
	g_assert_cmpuint(xo, >, 0);
	struct {
		size_t off;
		unsigned char val;
		const char *what;
	} cases[] = {
		{ xo, 0, "0 extra axes in version 2" },
		{ xo, 3, "3 extra axes" },
		{ xo + 8, 0, "empty axis name" },
		{ xo + 8 + 48, 0, "0 nodes" },
		{ xo + 8 + 48, 200, "too many nodes for the header" },
		{ xo + 8 + 56 + 8 + 7, 0x3f, "nodes not increasing (2nd node 4.0 -> 6e-5)" },
		{ xo + 8 + 56 + 7, 0x7f, "node not finite" },
		{ 8, 3, "version 3" },
	};
	for (size_t c = 0; c < G_N_ELEMENTS(cases); c++) {
		memcpy(b, b0, len);
		b[cases[c].off] = cases[c].val;
		if (cases[c].off == xo + 8 + 56 + 7)
			b[cases[c].off - 1] = 0xf0; /* 0x7ff0...: +Inf */
		crc_fix(b, len);
		r = NULL;
		enum umb_status st = umb_table_read_mem(b, len, "bad.utab", &r, &err);
		if (st != UMB_ERR_FORMAT)
			g_error("%s: status %d (%s)", cases[c].what, (int)st, err.msg);
		g_assert_null(r);
		g_assert_true(g_str_has_prefix(err.msg, "bad.utab: offset "));
	}
	/* the payload length must cover every slice */
	memcpy(b, b0, len);
	b[16] = (unsigned char)(b[16] - 8);
	crc_fix(b, len);
	g_assert_cmpint(umb_table_read_mem(b, len, "bad.utab", &r, &err), ==, UMB_ERR_FORMAT);
	g_free(b);
	free(b0);
	umb_table_free(t);
}

/* add_axis refuses bad axes naming them. */
static void test_add_axis_errors(void)
{
	struct umb_err err = { 0 };
	struct umb_table *t = make_x(1, 0, 1);
	const double bad[3] = { 1.0, 1.0, 2.0 };
	g_assert_cmpint(umb_table_add_axis(t, "joint_angle", "rad", bad, 3, &err), ==, UMB_ERR_INVALID);
	g_assert_nonnull(strstr(err.msg, "joint_angle"));
	g_assert_cmpint(umb_table_add_axis(t, "joint_angle", "rad", s_nodes, 0, &err), ==,
			UMB_ERR_INVALID);
	/* a third axis: at most UMB_TABLE_MAX_X */
	g_assert_cmpint(umb_table_add_axis(t, "joint_angle", "rad", s_nodes, 2, &err), ==,
			UMB_ERR_INVALID);
	umb_table_free(t);
	t = make_x(0, 0, 1);
	g_assert_cmpint(umb_table_add_axis(t, "speed_ratio", "1", s_nodes, 2, &err), ==,
			UMB_ERR_INVALID);
	g_assert_nonnull(strstr(err.msg, "duplicate"));
	umb_table_free(t);
}

/* Range specs of an extra axis. */
static void test_range_parse(void)
{
	struct umb_err err = { 0 };
	double *v = NULL;
	size_t n = 0;
	int is_range = -1;
	g_assert_cmpint(umb_table_range_parse("4:0.5:10", "--speed-ratio", 0, 0, &v, &n, &is_range,
					      &err), ==, UMB_OK);
	g_assert_cmpuint(n, ==, 13);
	g_assert_cmpint(is_range, ==, 1);
	g_assert_cmpfloat(v[0], ==, 4.0);
	g_assert_cmpfloat(v[12], ==, 10.0);
	free(v);
	/* END within 1e-9 steps is END exactly */
	g_assert_cmpint(umb_table_range_parse("0.1:0.1:0.7", "r", 0, 1, &v, &n, NULL, &err), ==, UMB_OK);
	g_assert_cmpuint(n, ==, 7);
	g_assert_cmpfloat(v[6], ==, 0.7);
	free(v);
	g_assert_cmpint(umb_table_range_parse("7.5", "--speed-ratio", 0, 0, &v, &n, &is_range, &err),
			==, UMB_OK);
	g_assert_cmpuint(n, ==, 1);
	g_assert_cmpint(is_range, ==, 0);
	free(v);
	static const char *const bad[] = { "10:1:4", "0:1:5", "-2:1:3", "4:0:10", "4:-1:10", "4:1",
					   "", "x", "4:1:10:2", "1:1e-12:10" };
	for (size_t i = 0; i < G_N_ELEMENTS(bad); i++) {
		v = NULL;
		enum umb_status st = umb_table_range_parse(bad[i], "--speed-ratio", 0, 0, &v, &n, NULL,
							   &err);
		if (st == UMB_OK)
			g_error("'%s' accepted", bad[i]);
		g_assert_null(v);
		g_assert_true(g_str_has_prefix(err.msg, "--speed-ratio '"));
	}
	g_assert_cmpint(umb_table_range_parse("10:1:4", "--speed-ratio", 0, 0, &v, &n, NULL, &err),
			==, UMB_ERR_RANGE);
	g_assert_nonnull(strstr(err.msg, "empty"));
	g_assert_cmpint(umb_table_range_parse("0:1:4", "--speed-ratio", 0, 0, &v, &n, NULL, &err),
			==, UMB_ERR_RANGE);
	g_assert_nonnull(strstr(err.msg, "> 0"));
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/table-x/roundtrip", test_roundtrip);
	g_test_add_func("/table-x/values-slice-0", test_values_slice0);
	g_test_add_func("/table-x/interp", test_interp);
	g_test_add_func("/table-x/parts", test_parts);
	g_test_add_func("/table-x/bad-files", test_bad_files);
	g_test_add_func("/table-x/add-axis-errors", test_add_axis_errors);
	g_test_add_func("/table-x/range-parse", test_range_parse);
	return g_test_run();
}
