/* umbra table check TABLE MESH: interpolation error of a table, measured
 * against directions computed directly between the grid nodes. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <glib.h>

#include "umbra/cnum.h"
#include "umbra/joint.h"
#include "umbra/tablegen.h"
#include "json.h"
#include "tables_tool.h"
#include "tool.h"
#include "tool_mesh.h"

static const char CMD[] = "table check";

static int prov_double(const struct umb_table *t, const char *key, double *out)
{
	const char *v = umb_table_get_prov(t, key);
	char *end;
	if (!v)
		return -1;
	*out = umb_strtod_c(v, &end);
	return end == v || *end ? -1 : 0;
}

/* Generator options from the table's own record. */
static int options_from_table(const struct umb_table *t, struct umb_tablegen_options *o,
			      const char *path)
{
	double b = 0;
	umb_tablegen_options_default(o);
	if (umb_tablegen_kind_parse(t->kind, &o->kind))
		return tool_fail(CMD, "%s: unknown table kind '%s'", path, t->kind);
	if (prov_double(t, "tablegen.spacing_m", &o->spacing_m))
		return tool_fail(CMD, "%s: no tablegen.spacing_m in the provenance (not made by umbra tables?)",
				 path);
	const char *sh = umb_table_get_prov(t, "tablegen.shadows");
	if (sh) {
		struct umb_err e = { 0 };
		if (umb_illum_shadows_parse(sh, &o->shadows, &e))
			return tool_fail(CMD, "%s: provenance tablegen.shadows: %s", path, e.msg);
	}
	if (o->kind == UMB_TABLEGEN_SRP && !prov_double(t, "tablegen.bounces", &b))
		o->bounces = (int)b;
	memcpy(o->r_ref_m, t->r_ref_m, sizeof o->r_ref_m);
	for (size_t j = 0; j < t->n_x; j++) {
		const struct umb_table_axis *a = &t->x[j];
		if (o->kind == UMB_TABLEGEN_DRAG && !strcmp(a->name, UMB_TABLE_AXIS_SPEED_RATIO)) {
			o->speed_ratios = a->nodes;
			o->n_speed_ratios = a->n;
		} else if (o->kind == UMB_TABLEGEN_DRAG && !strcmp(a->name, UMB_TABLE_AXIS_TEMP_RATIO)) {
			o->temp_ratios = a->nodes;
			o->n_temp_ratios = a->n;
		} else if (strcmp(a->name, UMB_JOINT_AXIS_NAME) || t->n_x != 1) {
			return tool_fail(CMD, "%s: cannot check the extra axis '%s' (umbra table check knows "
					 "speed_ratio and temp_ratio of drag tables and joint_angle)", path,
					 a->name);
		}
	}
	if (o->kind == UMB_TABLEGEN_DRAG) {
		if (!o->n_speed_ratios) /* with the axis the nodes are the speed ratios */
			o->speed_ratio = t->speed_ratio;
		if (prov_double(t, "tablegen.freestream_temp_K", &o->freestream_temp_K))
			o->freestream_temp_K = 0;
		if (!o->n_temp_ratios && prov_double(t, "tablegen.temp_ratio", &o->temp_ratio))
			o->temp_ratio = t->temp_ratio;
	}
	return 0;
}

/* The mesh's --unit/--scale: the table's record (mesh.factor, written by
 * umbra tables when the factor is not 1) unless given; given ones must agree
 * with the record (1e-12: the record is a round-tripping %.17g). */
static int mesh_units(const struct umb_table *t, const char *path, const char *unit, const char *scale,
		      struct umb_mesh_load_options *lo)
{
	double rec = 0;
	int has = !prov_double(t, TABLES_PROV_MESH_FACTOR, &rec);
	if (has && !(isfinite(rec) && rec > 0))
		return tool_fail(CMD, "%s: provenance %s is not a positive number", path, TABLES_PROV_MESH_FACTOR);
	if (tool_mesh_parse_units(CMD, unit, scale, lo))
		return -1;
	if (!unit && !scale) {
		if (has) {
			lo->unit = UMB_UNIT_M;
			lo->scale = rec;
		}
		return 0;
	}
	double f = umb_mesh_unit_factor(lo->unit) * lo->scale;
	if (has && fabs(f - rec) > 1e-12 * rec) {
		char a[UMB_FMT_G17_LEN], b[UMB_FMT_G17_LEN];
		return tool_fail(CMD, "--unit/--scale give the mesh a factor %s m per unit, but %s was made "
				 "at %s (%s)", umb_fmt_g17(a, f), path, umb_fmt_g17(b, rec), TABLES_PROV_MESH_FACTOR);
	}
	return 0;
}

/* Progress over the joint angle nodes: offset = samples of the nodes done. */
struct check_progress {
	struct tool_progress *bar;
	double offset;
};

static int on_progress(void *user, size_t done, size_t total)
{
	struct check_progress *cp = user;
	(void)total;
	tool_progress_update(cp->bar, cp->offset + (double)done);
	return 0;
}

/* A part's table (provenance joint.part, umbra tables --part): the loaded
 * facets, and with the joint_angle axis the joint to pose the mesh by. */
struct part_joint {
	uint8_t *mask;   /* [n_facets] part facets, NULL for a whole-mesh table */
	uint8_t *loaded; /* [n_facets] facets that carry the loads */
	int joint;       /* the table has the joint_angle axis */
	struct umb_joint j;
	enum umb_joint_loads loads;
};

static int part_setup(const struct umb_table *t, const char *path, const struct tables_model *m,
		      struct part_joint *pj)
{
	const char *part = umb_table_get_prov(t, "joint.part");
	const char *loads = umb_table_get_prov(t, "joint.loads");
	const size_t nf = m->mesh->n_facets;
	struct umb_err e = { 0 };
	pj->joint = t->n_x == 1 && !strcmp(t->x[0].name, UMB_JOINT_AXIS_NAME);
	if (!part) {
		if (pj->joint)
			return tool_fail(CMD, "%s: a joint_angle table without joint.part in its provenance",
					 path);
		return 0;
	}
	pj->loads = UMB_JOINT_LOADS_PART;
	if (loads && umb_joint_loads_parse(loads, &pj->loads))
		return tool_fail(CMD, "%s: provenance joint.loads '%s' is not part or rest", path, loads);
	pj->mask = g_malloc(nf ? nf : 1);
	pj->loaded = g_malloc(nf ? nf : 1);
	if (umb_joint_part_select(m->mesh, part, pj->mask, NULL, &e)) {
		umb_err_prefix(&e, "provenance joint.part: ");
		return tool_fail_err(CMD, &e);
	}
	for (size_t k = 0; k < nf; k++)
		pj->loaded[k] = (pj->mask[k] != 0) == (pj->loads == UMB_JOINT_LOADS_PART);
	if (pj->joint) {
		const char *ax = umb_table_get_prov(t, "joint.axis");
		const char *pv = umb_table_get_prov(t, "joint.pivot_m");
		if (!ax || tool_parse_doubles(ax, pj->j.axis, 3) || !pv ||
		    tool_parse_doubles(pv, pj->j.pivot_m, 3))
			return tool_fail(CMD, "%s: provenance joint.axis / joint.pivot_m missing or not X,Y,Z",
					 path);
	}
	return 0;
}

static void part_finish(struct part_joint *pj)
{
	g_free(pj->mask);
	g_free(pj->loaded);
}

static double max_rel_of(const struct umb_tablegen_check *r, size_t nk, size_t c)
{
	double w = 0;
	for (size_t k = 0; k < nk; k++)
		w = fmax(w, r[k].scale[c] > 0 ? r[k].max_abs[c] / r[k].scale[c] : 0);
	return w;
}

/* Over all slices: the largest max |err| (and where), the RMS over every
 * sample of every slice, the largest scale. */
static void combine(const struct umb_tablegen_check *r, size_t nk, struct umb_tablegen_check *all)
{
	*all = r[0];
	for (size_t c = 0; c < r[0].n_channels; c++) {
		double s2 = 0;
		for (size_t k = 0; k < nk; k++) {
			s2 += r[k].rms[c] * r[k].rms[c];
			all->scale[c] = fmax(all->scale[c], r[k].scale[c]);
			if (r[k].max_abs[c] > all->max_abs[c]) {
				all->max_abs[c] = r[k].max_abs[c];
				all->worst_az_rad[c] = r[k].worst_az_rad[c];
				all->worst_el_rad[c] = r[k].worst_el_rad[c];
			}
		}
		all->rms[c] = sqrt(s2 / (double)nk);
	}
}

/* "speed_ratio = 7, temp_ratio = 0.3" or "joint_angle = 30 deg" */
static void slice_label(const struct umb_table *t, size_t k, char *buf, size_t n)
{
	size_t ix[UMB_TABLE_MAX_X], len = 0;
	umb_table_slice_index(t, k, ix);
	buf[0] = 0;
	for (size_t j = 0; j < t->n_x && len < n; j++) {
		double v = t->x[j].nodes[ix[j]];
		int rad = !strcmp(t->x[j].unit, "rad");
		len += (size_t)umb_snprintf_c(buf + len, n - len, "%s%s = %.10g%s", j ? ", " : "",
					      t->x[j].name, rad ? v * 180.0 / M_PI : v,
					      rad ? " deg" : strcmp(t->x[j].unit, "1") && t->x[j].unit[0] ?
					      t->x[j].unit : "");
	}
}

/* The extra-axis coordinates of slice k as JSON keys: name, with the unit
 * as a suffix when it has one (joint_angle_rad). */
static void json_slice_coords(struct json *j, const struct umb_table *t, size_t k)
{
	size_t ix[UMB_TABLE_MAX_X];
	umb_table_slice_index(t, k, ix);
	for (size_t a = 0; a < t->n_x; a++) {
		char key[UMB_TABLE_NAME_LEN + UMB_TABLE_UNIT_LEN + 2];
		const char *u = t->x[a].unit;
		if (u[0] && strcmp(u, "1"))
			snprintf(key, sizeof key, "%s_%s", t->x[a].name, u);
		else
			snprintf(key, sizeof key, "%s", t->x[a].name);
		json_kv_double(j, key, t->x[a].nodes[ix[a]]);
	}
}

/* "channels": per channel of r; max_rel over the slices rs[nk]. */
static void json_channels(struct json *j, const struct umb_table *t, const struct umb_tablegen_check *r,
			  const struct umb_tablegen_check *rs, size_t nk)
{
	json_key(j, "channels");
	json_begin_array(j);
	for (size_t c = 0; c < r->n_channels; c++) {
		json_begin_object(j);
		json_kv_string(j, "name", t->channels[c].name);
		json_kv_string(j, "unit", t->channels[c].unit);
		json_kv_double(j, "max_abs", r->max_abs[c]);
		json_kv_double(j, "rms", r->rms[c]);
		json_kv_double(j, "scale", r->scale[c]);
		json_kv_double(j, "max_rel", max_rel_of(rs, nk, c));
		json_kv_double(j, "worst_az_deg", r->worst_az_rad[c] * 180 / M_PI);
		json_kv_double(j, "worst_el_deg", r->worst_el_rad[c] * 180 / M_PI);
		json_end_object(j);
	}
	json_end_array(j);
}

int table_check(int argc, char **argv)
{
	char *materials = NULL, **args = NULL, *unit = NULL, *scale = NULL, *shadows = NULL;
	int samples = 300, threads = 0, json = 0, quiet = 0, bicubic = 0;
	double max_rel = 0;
	GOptionEntry entries[] = {
		{ "materials", 'm', 0, G_OPTION_ARG_FILENAME, &materials,
		  "the materials file the table was made with", "FILE" },
		{ "unit", 0, 0, G_OPTION_ARG_STRING, &unit,
		  "unit of the mesh file's coordinates, as given to umbra tables: mm, cm, m or in "
		  "(default: the table's record)", "U" },
		{ "scale", 0, 0, G_OPTION_ARG_STRING, &scale,
		  "extra scale factor after --unit, as given to umbra tables (default: the table's record)",
		  "S" },
		{ "samples", 'n', 0, G_OPTION_ARG_INT, &samples,
		  "between-node directions to compute (default 300; 0: all cell centres and edge midpoints)", "N" },
		{ "bicubic", 0, 0, G_OPTION_ARG_NONE, &bicubic, "check bicubic instead of bilinear interpolation", NULL },
		{ "max-rel-error", 0, 0, G_OPTION_ARG_DOUBLE, &max_rel,
		  "exit 1 when a channel's max error relative to its scale exceeds this", "X" },
		{ "shadows", 0, 0, G_OPTION_ARG_STRING, &shadows,
		  "shadows of the direct values: sampled or exact (default: the table's own; exact on a "
		  "sampled table measures its whole error, sampling and interpolation)", "MODE" },
		{ "threads", 'j', 0, G_OPTION_ARG_INT, &threads, "worker threads (default: all)", "N" },
		{ "json", 0, 0, G_OPTION_ARG_NONE, &json, "print the result as JSON", NULL },
		{ "quiet", 'q', 0, G_OPTION_ARG_NONE, &quiet, "no progress bar", NULL },
		{ G_OPTION_REMAINING, 0, 0, G_OPTION_ARG_FILENAME_ARRAY, &args, NULL, "TABLE MESH" },
		{ NULL, 0, 0, 0, NULL, NULL, NULL },
	};
	GOptionContext *ctx = g_option_context_new(": interpolation error of a table");
	GError *ge = NULL;
	struct umb_table *t = NULL;
	struct umb_err err = { 0 };
	struct tables_model model = { 0 };
	struct umb_tablegen_options o;
	struct umb_mesh_load_options lo = { UMB_UNIT_M, 1.0, 0, 0, 0.0 };
	struct umb_tablegen_check *res = NULL;
	struct part_joint pj = { 0 };
	struct tool_progress bar;
	int rc = TOOL_EXIT_USAGE, model_ok = 0;

	tool_options_add(ctx, entries);
	g_option_context_set_summary(ctx,
		"Computes the table's channels directly (same mesh, materials and options, read from the\n"
		"table's provenance) at directions between the grid nodes - cell centres and edge\n"
		"midpoints, an evenly spread sample of them - and compares them with the interpolated\n"
		"values: max and RMS error per channel, absolute and relative to the largest |F|, |T|\n"
		"or value over the nodes.  Use it to choose the grid step.");
	g_option_context_set_description(ctx,
		"Scales of the relative errors, over the table's nodes: force channels Fx Fy Fz: the\n"
		"largest |F|; torque channels Tx Ty Tz: the larger of the largest |T| and the largest\n"
		"|F| times half the model size (bounding-box diagonal / 2), so a torque that is ~0 by\n"
		"symmetry is judged against the torque a force at the model's edge would make; other\n"
		"channels: the largest |value|.  The shadows mode (sampled or exact) and spacing are\n"
		"the table's own (provenance tablegen.shadows, tablegen.spacing_m) unless --shadows is\n"
		"given: --shadows exact compares a sampled table with exact (polygon-clipped) shadows, so\n"
		"the error reported is the table's whole error, its sampling's and its interpolation's.\n"
		"A table made with --adaptive is compared with uniform sampling at its spacing (or exact\n"
		"shadows): the adaptive decisions need the table's coarse grid, so the error includes\n"
		"how far the adaptive sampling is from the uniform one.\n"
		"Extra axes: every node of a speed_ratio / temp_ratio axis (drag) or of the joint_angle\n"
		"axis (a --part table, the mesh posed at each angle) is checked as a table of its own\n"
		"(scales over that node's directions); the report lists each node, then the largest\n"
		"error over them (JSON: \"slices\", each with its axis coordinates).\n"
		"Units: errors in the channel's unit (force m^2, torque m^3, area m^2 per unit pressure)\n"
		"and relative (1 = 100 %); directions in deg.\n"
		"Exit status: 0 ok, 1 an error above --max-rel-error, 2 bad input.\n"
		"Example: umbra table check tables/cubesat-1u-area-10deg.utab meshes/nasa42/Cubesat_1U.obj -n 40");
	if (!g_option_context_parse(ctx, &argc, &argv, &ge)) {
		tool_fail(CMD, "%s", ge->message);
		g_error_free(ge);
		goto out;
	}
	if (!args || !args[0] || !args[1] || args[2]) {
		tool_fail(CMD, "give TABLE and MESH (see --help)");
		goto out;
	}
	if (samples < 0 || threads < 0 || max_rel < 0) {
		tool_fail(CMD, "--samples, --threads and --max-rel-error must be >= 0");
		goto out;
	}
	if (umb_table_open(args[0], 0, &t, &err)) {
		rc = tool_fail_err(CMD, &err);
		goto out;
	}
	if (t->part_count != 1) {
		tool_fail(CMD, "%s is part %u of %u: merge the parts first (umbra table merge)", args[0],
			  t->part_index, t->part_count);
		goto out;
	}
	if (options_from_table(t, &o, args[0]))
		goto out;
	const enum umb_illum_shadows table_shadows = o.shadows;
	const int table_adaptive = umb_table_get_prov(t, "tablegen.adaptive_tol") != NULL;
	if (shadows) {
		struct umb_err e = { 0 };
		if (umb_illum_shadows_parse(shadows, &o.shadows, &e)) {
			tool_fail(CMD, "--shadows: %s", e.msg);
			goto out;
		}
	}
	if (mesh_units(t, args[0], unit, scale, &lo) || tables_model_load(CMD, args[1], &lo, materials, &model))
		goto out;
	model_ok = 1;
	const char *msha = umb_table_get_prov(t, TABLES_PROV_MESH_SHA);
	if (msha && strcmp(msha, model.mesh_sha256)) {
		tool_fail(CMD, "%s is not the mesh %s was made from (SHA-256 %s, table says %s)", args[1],
			  args[0], model.mesh_sha256, msha);
		goto out;
	}
	const char *tsha = umb_table_get_prov(t, TABLES_PROV_MATS_SHA);
	if (tsha && !materials) {
		tool_fail(CMD, "%s was made with a materials file (%s): give it with --materials", args[0],
			  umb_table_get_prov(t, TABLES_PROV_MATS_FILE) ? umb_table_get_prov(t, TABLES_PROV_MATS_FILE) : "?");
		goto out;
	}
	if (materials && (!tsha || strcmp(tsha, model.mats_sha256))) {
		tool_fail(CMD, "%s: not the materials file %s was made with", materials, args[0]);
		goto out;
	}
	o.threads = (unsigned)threads;
	const size_t nk = t->n_slices ? t->n_slices : 1;
	res = g_new0(struct umb_tablegen_check, nk);
	if (part_setup(t, args[0], &model, &pj))
		goto out;
	o.facet_mask = pj.loaded;
	tool_progress_start(&bar, "check", (double)(samples ? samples : 1) * (pj.joint ? nk : 1),
			    quiet || json);
	struct check_progress cp = { &bar, 0 };
	o.progress = on_progress;
	o.progress_user = &cp;
	enum umb_interp method = bicubic ? UMB_INTERP_BICUBIC : UMB_INTERP_BILINEAR;
	if (!pj.joint) {
		if (umb_tablegen_check_slices(model.scene, model.surf, &o, t, 0, nk, (size_t)samples, method,
					      res, &err)) {
			tool_progress_end(&bar);
			rc = tool_fail_err(CMD, &err);
			goto out;
		}
	} else {
		/* one posed mesh per joint angle node, as umbra tables made them */
		size_t rays = 0;
		for (size_t k = 0; k < nk; k++) {
			struct umb_mesh *pm = NULL;
			struct umb_scene *sc = NULL;
			enum umb_status st;
			cp.offset = (double)k * res[0].n_samples;
			st = umb_joint_pose_mesh(model.mesh, pj.mask, &pj.j, t->x[0].nodes[k], pj.loads, &pm,
						 &err);
			if (!st)
				st = umb_scene_new(pm, &sc, &err);
			if (!st)
				st = umb_tablegen_check_slices(sc, model.surf, &o, t, k, 1, (size_t)samples,
							       method, &res[k], &err);
			umb_scene_free(sc);
			umb_mesh_free(pm);
			if (st) {
				char g[UMB_FMT_G17_LEN];
				tool_progress_end(&bar);
				umb_err_prefix(&err, "joint angle %s deg: ",
					       umb_fmt_g17(g, t->x[0].nodes[k] * 180.0 / M_PI));
				rc = tool_fail_err(CMD, &err);
				goto out;
			}
			rays += res[k].rays;
		}
		for (size_t k = 0; k < nk; k++)
			res[k].rays = rays;
	}
	bar.total = (double)res[0].n_samples * (pj.joint ? nk : 1);
	tool_progress_end(&bar);

	struct umb_tablegen_check all;
	double worst_rel = 0;
	combine(res, nk, &all);
	int over = 0;
	for (size_t c = 0; c < all.n_channels; c++) {
		double rel = max_rel_of(res, nk, c);
		worst_rel = fmax(worst_rel, rel);
		if (max_rel > 0 && rel > max_rel)
			over = 1;
	}
	if (json) {
		struct json j;
		json_init(&j, stdout, 1);
		json_begin_object(&j);
		json_kv_string(&j, "table", args[0]);
		json_kv_string(&j, "mesh", args[1]);
		json_kv_string(&j, "interpolation", bicubic ? "bicubic" : "bilinear");
		json_kv_string(&j, "table_shadows", umb_illum_shadows_str(table_shadows));
		json_kv_bool(&j, "table_adaptive", table_adaptive);
		json_kv_string(&j, "reference_shadows", umb_illum_shadows_str(o.shadows));
		json_kv_int(&j, "candidates", (long long)all.n_candidates);
		json_kv_int(&j, "samples", (long long)all.n_samples);
		json_kv_int(&j, "rays", (long long)all.rays);
		json_kv_double(&j, "max_rel_error", worst_rel);
		json_channels(&j, t, &all, res, nk);
		if (t->n_x) {
			json_key(&j, "slices");
			json_begin_array(&j);
			for (size_t k = 0; k < nk; k++) {
				double wr = 0;
				for (size_t c = 0; c < all.n_channels; c++)
					wr = fmax(wr, max_rel_of(&res[k], 1, c));
				json_begin_object(&j);
				json_slice_coords(&j, t, k);
				json_kv_double(&j, "max_rel_error", wr);
				json_channels(&j, t, &res[k], &res[k], 1);
				json_end_object(&j);
			}
			json_end_array(&j);
		}
		json_end_object(&j);
		json_finish(&j);
	} else {
		printf("%s: %s interpolation error at %zu of %zu between-node directions (%zu rays)\n",
		       args[0], bicubic ? "bicubic" : "bilinear", all.n_samples, all.n_candidates, all.rays);
		printf("direct values: %s shadows%s (the table: %s%s)\n", umb_illum_shadows_str(o.shadows),
		       o.shadows == UMB_SHADOWS_SAMPLED ? ", uniform sampling" : "",
		       umb_illum_shadows_str(table_shadows), table_adaptive ? ", adaptive sampling" : "");
		if (t->n_x)
			printf("at each of the %zu extra-axis nodes, then the largest over them:\n", nk);
		for (size_t k = 0; k < (t->n_x ? nk + 1 : 1); k++) {
			const struct umb_tablegen_check *r = k < nk && t->n_x ? &res[k] : &all;
			if (t->n_x && k < nk) {
				char at[160];
				slice_label(t, k, at, sizeof at);
				printf("at %s\n", at);
			} else if (t->n_x) {
				printf("over all %zu nodes\n", nk);
			}
			printf("%-10s %-5s %12s %12s %12s %10s  %s\n", "channel", "unit", "max |err|", "rms",
			       "scale", "max/scale", "worst at az, el (deg)");
			for (size_t c = 0; c < r->n_channels; c++)
				printf("%-10s %-5s %12.4g %12.4g %12.4g %10.3g  %.2f, %.2f\n",
				       t->channels[c].name, t->channels[c].unit, r->max_abs[c], r->rms[c],
				       r->scale[c], r == &all ? max_rel_of(res, nk, c) : max_rel_of(r, 1, c),
				       r->worst_az_rad[c] * 180 / M_PI, r->worst_el_rad[c] * 180 / M_PI);
		}
		printf("largest relative error %.3g%s\n", worst_rel,
		       over ? " (above --max-rel-error)" : "");
	}
	rc = over ? TOOL_EXIT_PROBLEMS : TOOL_EXIT_OK;
out:
	g_free(res);
	part_finish(&pj);
	if (model_ok)
		tables_model_free(&model);
	umb_table_free(t);
	g_option_context_free(ctx);
	g_free(materials);
	g_free(unit);
	g_free(scale);
	g_free(shadows);
	g_strfreev(args);
	return rc;
}
