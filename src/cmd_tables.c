/* umbra tables MESH: generate a force/torque/area table (lib/prep/tablegen.c). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <glib.h>

#include "umbra-config.h"
#include "umbra/cnum.h"
#include "umbra/joint.h"
#include "umbra/sha256.h"
#include "umbra/tablegen.h"
#include "tables_tool.h"
#include "tool.h"
#include "tool_mesh.h"

#if UMBRA_HAVE_MPI
#include <mpi.h>
#endif

static const char CMD[] = "tables";

/* ---- model ---------------------------------------------------------------- */

int tables_model_load(const char *cmd, const char *mesh_path,
		      const struct umb_mesh_load_options *lo, const char *materials_path,
		      struct tables_model *m)
{
	struct umb_err err = { 0 };
	memset(m, 0, sizeof *m);
	if (umb_mesh_load(mesh_path, lo, &m->mesh, NULL, &err))
		return tool_fail_err(cmd, &err);
	umb_sha256_hex(m->mesh->sha256, m->mesh_sha256);
	if (materials_path) {
		gsize len = 0;
		GError *ge = NULL;
		uint8_t dig[32];
		if (umb_materials_load(materials_path, &m->mats, &err)) {
			tables_model_free(m);
			return tool_fail_err(cmd, &err);
		}
		if (!g_file_get_contents(materials_path, &m->mats_text, &len, &ge)) {
			tool_fail(cmd, "%s: %s", materials_path, ge->message);
			g_error_free(ge);
			tables_model_free(m);
			return TOOL_EXIT_USAGE;
		}
		umb_sha256(m->mats_text, len, dig);
		umb_sha256_hex(dig, m->mats_sha256);
	}
	m->surf = g_new0(struct umb_surface, m->mesh->n_facets ? m->mesh->n_facets : 1);
	m->unmatched = umb_materials_assign(m->mats, m->mesh, m->surf, NULL);
	if (umb_scene_new(m->mesh, &m->scene, &err)) {
		umb_err_prefix(&err, "%s: ", mesh_path);
		tables_model_free(m);
		return tool_fail_err(cmd, &err);
	}
	return 0;
}

void tables_model_free(struct tables_model *m)
{
	umb_scene_free(m->scene);
	umb_mesh_free(m->mesh);
	umb_materials_free(m->mats);
	g_free(m->surf);
	g_free(m->mats_text);
	memset(m, 0, sizeof *m);
}

/* ---- options -------------------------------------------------------------- */

struct opts {
	char *kind, *materials, *az, *el, *ref, *shard, *out, *unit, *scale, *shadows, *band;
	char *part, *joint, *joint_axis, *joint_pivot, *joint_loads;
	char *speed_ratio, *temp_ratio;
	double spacing, freestream_K, step_deg, adaptive, adaptive_coarse;
	int rays_across, bounces, threads, quiet;
	char **args;
};

static int parse_shard(const char *text, uint32_t *i, uint32_t *n)
{
	char *end;
	errno = 0;
	unsigned long a = strtoul(text, &end, 10);
	if (end == text || *end != '/')
		return -1;
	const char *p = end + 1;
	unsigned long b = strtoul(p, &end, 10);
	if (end == p || *end || errno || b == 0 || b > 1000000 || a >= b)
		return -1;
	*i = (uint32_t)a;
	*n = (uint32_t)b;
	return 0;
}

struct progress_ctx {
	struct tool_progress bar;
	int catch_signals;         /* SIGINT/SIGTERM cancel (one process only) */
	size_t done;               /* directions finished so far */
};

static int on_progress(void *user, size_t done, size_t total)
{
	struct progress_ctx *p = user;
	(void)total;
	tool_progress_update(&p->bar, (double)done);
	p->done = done;
	return p->catch_signals && tool_interrupted(); /* non-zero cancels */
}

static char *base_name(const char *path)
{
	return g_path_get_basename(path);
}

/* Provenance of the inputs (the library records its own options). */
static int set_tool_prov(struct umb_table *t, const struct tables_model *m, const char *mesh_path,
			 const char *mats_path, const struct opts *op, double factor, struct umb_err *err)
{
	char *b = base_name(mesh_path), buf[64];
	int bad = umb_table_set_prov(t, TABLES_PROV_MESH_FILE, b, err) ||
		  umb_table_set_prov(t, TABLES_PROV_MESH_SHA, m->mesh_sha256, err) ||
		  umb_table_set_prov(t, TABLES_PROV_VERSION, UMBRA_VERSION, err);
	g_free(b);
	if (!bad && mats_path) {
		b = base_name(mats_path);
		bad = umb_table_set_prov(t, TABLES_PROV_MATS_FILE, b, err) ||
		      umb_table_set_prov(t, TABLES_PROV_MATS_SHA, m->mats_sha256, err) ||
		      umb_table_set_prov(t, TABLES_PROV_MATS_TEXT, m->mats_text, err);
		g_free(b);
	} else if (!bad) {
		bad = umb_table_set_prov(t, TABLES_PROV_MATS_FILE, "(none: built-in default surface)", err);
	}
	if (!bad && factor != 1.0) {
		char g[UMB_FMT_G17_LEN];
		bad = umb_table_set_prov(t, TABLES_PROV_MESH_FACTOR, umb_fmt_g17(g, factor), err);
	}
	if (!bad && op->band && strcmp(op->band, "ir") == 0)
		bad = umb_table_set_prov(t, TABLES_PROV_BAND, "ir", err);
	if (!bad && op->rays_across > 0) {
		snprintf(buf, sizeof buf, "%d", op->rays_across);
		bad = umb_table_set_prov(t, "tables.rays_across", buf, err);
	}
	return bad;
}

/* Axes from --az / --el (or the full sphere at --step-deg). */
static int make_axes(const struct opts *op, double **az, size_t *naz, double **el, size_t *nel)
{
	struct umb_err err = { 0 };
	enum umb_status st;
	st = op->az ? umb_table_grid_parse(op->az, UMB_TABLE_AXIS_AZ, az, naz, &err)
		    : umb_table_grid_full(UMB_TABLE_AXIS_AZ, op->step_deg, az, naz, &err);
	if (st) {
		umb_err_prefix(&err, "--az: ");
		return tool_fail_err(CMD, &err);
	}
	st = op->el ? umb_table_grid_parse(op->el, UMB_TABLE_AXIS_EL, el, nel, &err)
		    : umb_table_grid_full(UMB_TABLE_AXIS_EL, op->step_deg, el, nel, &err);
	if (st) {
		free(*az);
		*az = NULL;
		umb_err_prefix(&err, "--el: ");
		return tool_fail_err(CMD, &err);
	}
	return 0;
}

#if UMBRA_HAVE_MPI
/* Under mpirun with more than one rank every rank computes part rank/size;
 * rank 0 receives the encoded parts, merges and writes.  Number of ranks
 * (1 when MPI was not initialised). */
static int mpi_size(int *rank)
{
	int size = 1, inited = 0;
	MPI_Initialized(&inited);
	if (!inited)
		return 1;
	MPI_Comm_rank(MPI_COMM_WORLD, rank);
	MPI_Comm_size(MPI_COMM_WORLD, &size);
	return size;
}
#endif

static int tables_run(int argc, char **argv)
{
	struct opts op = { 0 };
	op.spacing = 0;
	op.step_deg = 5;
	op.bounces = 0;
	op.adaptive_coarse = NAN; /* not given */
	GOptionEntry entries[] = {
		{ "kind", 'k', 0, G_OPTION_ARG_STRING, &op.kind, "srp | drag | area (default srp)", "KIND" },
		{ "band", 0, 0, G_OPTION_ARG_STRING, &op.band,
		  "srp: solar (default: the materials' specular/diffuse) or ir (Earth infrared: "
		  "absorptivity = emissivity, the rest reflected in the solar specular:diffuse ratio)", "BAND" },
		{ "materials", 'm', 0, G_OPTION_ARG_FILENAME, &op.materials,
		  "materials file (docs/materials.md); default: absorbing surfaces", "FILE" },
		{ "unit", 0, 0, G_OPTION_ARG_STRING, &op.unit,
		  "unit of the mesh file's coordinates: mm, cm, m (default) or in", "U" },
		{ "scale", 0, 0, G_OPTION_ARG_STRING, &op.scale,
		  "extra scale factor applied after --unit (positive, default 1)", "S" },
		{ "az", 0, 0, G_OPTION_ARG_STRING, &op.az, "azimuth grid START:STEP:END (degrees)", "A0:STEP:A1" },
		{ "el", 0, 0, G_OPTION_ARG_STRING, &op.el, "elevation grid START:STEP:END (degrees)", "E0:STEP:E1" },
		{ "step-deg", 0, 0, G_OPTION_ARG_DOUBLE, &op.step_deg,
		  "step of the full-sphere default grid (degrees, default 5)", "DEG" },
		{ "spacing", 0, 0, G_OPTION_ARG_DOUBLE, &op.spacing,
		  "ray spacing on the facets (m); default: model size / 400", "M" },
		{ "shadows", 0, 0, G_OPTION_ARG_STRING, &op.shadows,
		  "sampled (default: one ray per cell of --spacing) or exact (lit polygons by clipping, "
		  "no spacing)", "MODE" },
		{ "adaptive", 0, 0, G_OPTION_ARG_DOUBLE, &op.adaptive,
		  "sampled shadows, adaptive across directions: a coarse grid (--adaptive-coarse) sampled in "
		  "full; between its nodes a sample cell on which every corner agrees is decided without a "
		  "ray, except guard cells TOL x the facet's longest edge apart (at most 7 sample cells apart "
		  "where shadow edges cross the facet; none on a facet of fewer than 64 cells seen wholly lit "
		  "or wholly shadowed), which must agree (else the facet is sampled whole) (0 < TOL <= 1; "
		  "default: off)", "TOL" },
		{ "adaptive-coarse", 0, 0, G_OPTION_ARG_DOUBLE, &op.adaptive_coarse,
		  "with --adaptive: step of the coarse direction grid (degrees, default 4)", "DEG" },
		{ "rays-across", 0, 0, G_OPTION_ARG_INT, &op.rays_across,
		  "ray spacing = model size (bounding-box diagonal) / N", "N" },
		{ "bounces", 0, 0, G_OPTION_ARG_INT, &op.bounces,
		  "srp: specular reflections traced (default 0)", "N" },
		{ "ref-point", 0, 0, G_OPTION_ARG_STRING, &op.ref,
		  "torque reference point (m, body frame); default: centre of volume of a closed mesh, else the origin",
		  "X,Y,Z" },
		{ "speed-ratio", 0, 0, G_OPTION_ARG_STRING, &op.speed_ratio,
		  "drag: molecular speed ratio s = V / sqrt(2kT/m) (default 7.5); START:STEP:END gives "
		  "the table a speed_ratio axis over those nodes (> 0), interpolated by umbra sim", "S" },
		{ "temp-ratio", 0, 0, G_OPTION_ARG_STRING, &op.temp_ratio,
		  "drag: wall / free-stream temperature for every facet (default 0.3); START:STEP:END "
		  "gives the table a temp_ratio axis (>= 0)", "R" },
		{ "freestream-temp-K", 0, 0, G_OPTION_ARG_DOUBLE, &op.freestream_K,
		  "drag: free-stream temperature (K); uses each material's wall_temperature_K instead of --temp-ratio",
		  "T" },
		{ "part", 0, 0, G_OPTION_ARG_STRING, &op.part,
		  "loads of one part of the mesh only (a group: assimp node/mesh name, or a material; "
		  "group:NAME / material:NAME choose), the rest still casting shadows", "NAME" },
		{ "joint", 0, 0, G_OPTION_ARG_STRING, &op.joint,
		  "with --part: joint-angle nodes START:STEP:END (degrees), a third table axis; the mesh is "
		  "posed and ray cast at every node", "Q0:STEP:Q1" },
		{ "joint-axis", 0, 0, G_OPTION_ARG_STRING, &op.joint_axis,
		  "joint rotation axis (mesh frame, any length; needed by --joint)", "X,Y,Z" },
		{ "joint-pivot", 0, 0, G_OPTION_ARG_STRING, &op.joint_pivot,
		  "a point on the joint axis (m, mesh frame; default the origin)", "X,Y,Z" },
		{ "joint-loads", 0, 0, G_OPTION_ARG_STRING, &op.joint_loads,
		  "with --part: part (default: the part's loads, part frame) or rest (the rest's loads, "
		  "hub frame)", "WHICH" },
		{ "threads", 'j', 0, G_OPTION_ARG_INT, &op.threads, "worker threads (default: all processors)", "N" },
		{ "shard", 0, 0, G_OPTION_ARG_STRING, &op.shard,
		  "compute part I of N only (merge with umbra table merge)", "I/N" },
		{ "quiet", 'q', 0, G_OPTION_ARG_NONE, &op.quiet, "no progress bar or summary", NULL },
		{ "output", 'o', 0, G_OPTION_ARG_FILENAME, &op.out, "output table file (.utab)", "OUT" },
		{ G_OPTION_REMAINING, 0, 0, G_OPTION_ARG_FILENAME_ARRAY, &op.args, NULL, "MESH" },
		{ NULL, 0, 0, 0, NULL, NULL, NULL },
	};
	GOptionContext *ctx = g_option_context_new("-o OUT.utab : force/torque/area lookup table of a mesh");
	GError *ge = NULL;
	struct tables_model model = { 0 };
	struct umb_tablegen_options o;
	struct umb_table *t = NULL;
	struct umb_err err = { 0 };
	double *az = NULL, *el = NULL, *x_speed = NULL, *x_temp = NULL;
	size_t naz = 0, nel = 0, nch;
	const struct umb_table_channel *ch;
	uint32_t part = 0, nparts = 1;
	int rc = TOOL_EXIT_USAGE, rank = 0, size = 1, model_ok = 0;
	struct progress_ctx prog = { 0 };
	struct umb_tablegen_stats stats = { 0 };
	uint8_t *part_mask = NULL, *part_mask0 = NULL;
	double *angles = NULL;
	size_t n_angles = 0;
	struct umb_joint joint = { { 0, 0, 0 }, { 0, 0, 0 } };

	tool_options_add(ctx, entries);
	g_option_context_set_summary(ctx,
		"For every direction of an azimuth/elevation grid (body frame, towards the Sun for srp,\n"
		"where the flow comes from for drag), casts rays to find the lit part of every facet and\n"
		"sums the element law: force per unit pressure (m^2), torque about the reference point\n"
		"(m^3) and projected area.  Output is identical for any --threads and --shard layout.");
	g_option_context_set_description(ctx,
		"Format: docs/table-format.md.  The output is written atomically, its folder created\n"
		"if missing.\n"
		"Units: angles deg, lengths m; per unit pressure: force m^2, torque m^3, area m^2;\n"
		"speed and temperature ratios dimensionless.\n"
		"Exit status: 0 written, 2 bad input (nothing written), 130 interrupted by SIGINT or\n"
		"SIGTERM (reports the directions done; nothing written, no temporary file).\n"
		"Example: umbra tables meshes/nasa42/Cubesat_1U.obj --kind area --step-deg 10 -o area.utab\n"
		"Example: umbra tables meshes/nasa42/Cubesat_1U.obj --kind drag --speed-ratio 4:0.5:10 -o drag.utab\n"
		"Example: umbra tables meshes/nasa42/Cubesat_1U.obj --materials meshes/nasa42/Cubesat.materials.ini "
		"--band ir -o ir.utab");
	if (!g_option_context_parse(ctx, &argc, &argv, &ge)) {
		tool_fail(CMD, "%s", ge->message);
		g_error_free(ge);
		goto out;
	}
	if (!op.args || !op.args[0] || op.args[1]) {
		tool_fail(CMD, "give exactly one MESH (see --help)");
		goto out;
	}
	if (!op.out) {
		tool_fail(CMD, "missing -o OUT.utab");
		goto out;
	}
	if (tool_check_output_folder(op.out, &err)) {
		rc = tool_fail_err(CMD, &err);
		goto out;
	}
	umb_tablegen_options_default(&o);
	if (op.kind && umb_tablegen_kind_parse(op.kind, &o.kind)) {
		tool_fail(CMD, "--kind '%s': expected srp, drag or area", op.kind);
		goto out;
	}
	if (op.shadows) {
		if (umb_illum_shadows_parse(op.shadows, &o.shadows, &err)) {
			tool_fail(CMD, "--shadows: %s", err.msg);
			goto out;
		}
	}
	if (op.adaptive != 0 || !isnan(op.adaptive_coarse)) {
		if (!(op.adaptive > 0 && op.adaptive <= 1)) {
			tool_fail(CMD, "--adaptive TOL must be in (0, 1] (a fraction of a facet's longest edge)%s",
				  op.adaptive == 0 ? "; --adaptive-coarse needs it" : "");
			goto out;
		}
		if (!isnan(op.adaptive_coarse) && !(op.adaptive_coarse > 0 && op.adaptive_coarse <= 90)) {
			tool_fail(CMD, "--adaptive-coarse DEG must be in (0, 90]");
			goto out;
		}
		if (o.shadows != UMB_SHADOWS_SAMPLED) {
			tool_fail(CMD, "--adaptive applies to --shadows sampled, not exact");
			goto out;
		}
		o.adaptive_tol = op.adaptive;
		o.adaptive_coarse_deg = isnan(op.adaptive_coarse) ? 0 : op.adaptive_coarse;
	}
	if (op.spacing != 0 && op.rays_across != 0) {
		tool_fail(CMD, "give --spacing or --rays-across, not both");
		goto out;
	}
	if (op.spacing < 0 || !isfinite(op.spacing) || op.rays_across < 0) {
		tool_fail(CMD, "--spacing and --rays-across must be positive");
		goto out;
	}
	if (op.threads < 0) {
		tool_fail(CMD, "--threads must be >= 0");
		goto out;
	}
	if (!(op.step_deg > 0)) {
		tool_fail(CMD, "--step-deg must be positive");
		goto out;
	}
	if (op.bounces < 0 || op.bounces > UMB_TABLEGEN_MAX_BOUNCES) {
		tool_fail(CMD, "--bounces must be in 0..%d", UMB_TABLEGEN_MAX_BOUNCES);
		goto out;
	}
	if (o.kind != UMB_TABLEGEN_DRAG &&
	    (op.speed_ratio || op.temp_ratio || op.freestream_K != 0)) {
		tool_fail(CMD, "--speed-ratio, --temp-ratio and --freestream-temp-K apply to --kind drag");
		goto out;
	}
	if (o.kind != UMB_TABLEGEN_SRP && op.bounces) {
		tool_fail(CMD, "--bounces applies to --kind srp");
		goto out;
	}
	if (op.band && strcmp(op.band, "solar") != 0 && strcmp(op.band, "ir") != 0) {
		tool_fail(CMD, "--band '%s': expected solar or ir", op.band);
		goto out;
	}
	if (op.band && strcmp(op.band, "ir") == 0 && o.kind != UMB_TABLEGEN_SRP) {
		tool_fail(CMD, "--band ir applies to --kind srp (the infrared pressure table)");
		goto out;
	}
	if (op.freestream_K != 0 && op.temp_ratio) {
		tool_fail(CMD, "give --temp-ratio or --freestream-temp-K, not both");
		goto out;
	}
	for (int ax = 0; ax < 2; ax++) {
		const char *text = ax ? op.temp_ratio : op.speed_ratio;
		const char *name = ax ? "--temp-ratio" : "--speed-ratio";
		int is_range = 0;
		size_t n = 0;
		double *v = NULL;
		if (!text)
			continue;
		if (umb_table_range_parse(text, name, 0.0, ax, &v, &n, &is_range, &err)) {
			rc = tool_fail_err(CMD, &err);
			goto out;
		}
		if (!is_range) {
			*(ax ? &o.temp_ratio : &o.speed_ratio) = v[0];
			free(v);
		} else if (ax) {
			x_temp = v;
			o.temp_ratios = v;
			o.n_temp_ratios = n;
		} else {
			x_speed = v;
			o.speed_ratios = v;
			o.n_speed_ratios = n;
		}
	}
	o.freestream_temp_K = op.freestream_K;
	if (o.kind == UMB_TABLEGEN_DRAG && (!(o.freestream_temp_K >= 0) || !isfinite(o.freestream_temp_K))) {
		tool_fail(CMD, "--freestream-temp-K must be >= 0");
		goto out;
	}
	o.bounces = op.bounces;
	o.threads = (unsigned)op.threads;
	if (op.shard && parse_shard(op.shard, &part, &nparts)) {
		tool_fail(CMD, "--shard '%s': expected I/N with 0 <= I < N", op.shard);
		goto out;
	}
	if (make_axes(&op, &az, &naz, &el, &nel))
		goto out;
	if (!op.joint && (op.joint_axis || op.joint_pivot)) {
		tool_fail(CMD, "--joint-axis and --joint-pivot need --joint");
		goto out;
	}
	if (op.joint) {
		if (!op.part) {
			tool_fail(CMD, "--joint needs --part NAME (the facets that turn)");
			goto out;
		}
		if (x_speed || x_temp) {
			tool_fail(CMD, "--joint cannot be combined with a --speed-ratio or --temp-ratio range "
				  "(a joint table has one extra axis)");
			goto out;
		}
		if (umb_joint_range_parse(op.joint, &angles, &n_angles, &err)) {
			umb_err_prefix(&err, "--joint: ");
			rc = tool_fail_err(CMD, &err);
			goto out;
		}
		double len2 = 0;
		if (!op.joint_axis || tool_parse_doubles(op.joint_axis, joint.axis, 3)) {
			tool_fail(CMD, "--joint-axis '%s': expected X,Y,Z (the rotation axis, mesh frame)",
				  op.joint_axis ? op.joint_axis : "");
			goto out;
		}
		for (int i = 0; i < 3; i++)
			len2 += joint.axis[i] * joint.axis[i];
		if (!(len2 > 0) || !isfinite(len2)) {
			tool_fail(CMD, "--joint-axis '%s': the axis must be finite and not zero", op.joint_axis);
			goto out;
		}
		if (op.joint_pivot && tool_parse_doubles(op.joint_pivot, joint.pivot_m, 3)) {
			tool_fail(CMD, "--joint-pivot '%s': expected X,Y,Z in metres", op.joint_pivot);
			goto out;
		}
	}

#if UMBRA_HAVE_MPI
	size = mpi_size(&rank);
	if (size > 1 && op.shard) {
		tool_fail(CMD, "--shard cannot be combined with mpirun (the ranks are the shards)");
		goto out;
	}
	if (size > 1) {
		part = (uint32_t)rank;
		nparts = (uint32_t)size;
	}
#endif
	/* under mpirun a signal is the launcher's business: one rank stopping
	 * alone would leave the others waiting in the gather */
	prog.catch_signals = size <= 1;
	prog.done = 0;
	if (prog.catch_signals)
		tool_interrupt_catch();
	struct umb_mesh_load_options lo = { UMB_UNIT_M, 1.0, 0, 0, 0.0 };
	if (tool_mesh_parse_units(CMD, op.unit, op.scale, &lo) ||
	    tables_model_load(CMD, op.args[0], &lo, op.materials, &model))
		goto out;
	model_ok = 1;
	if (op.band && strcmp(op.band, "ir") == 0) /* Kirchhoff: the infrared optical properties */
		for (size_t k = 0; k < model.mesh->n_facets; k++)
			umb_surface_ir(&model.surf[k], &model.surf[k]);
	if (model.unmatched && op.materials && !op.quiet && rank == 0)
		fprintf(stderr, "umbra tables: %zu facets match no group of %s: they get its default surface\n",
			model.unmatched, op.materials);
	if (op.rays_across > 0)
		o.spacing_m = umb_mesh_size(model.mesh) / op.rays_across;
	else
		o.spacing_m = op.spacing; /* 0: library default */
	if (op.ref) {
		if (tool_parse_doubles(op.ref, o.r_ref_m, 3)) {
			tool_fail(CMD, "--ref-point '%s': expected X,Y,Z in metres", op.ref);
			goto out;
		}
	} else {
		umb_tablegen_default_ref(model.mesh, o.r_ref_m);
	}
	enum umb_joint_loads loads = UMB_JOINT_LOADS_PART;
	if (op.joint_loads && !op.part) {
		tool_fail(CMD, "--joint-loads needs --part");
		goto out;
	}
	if (op.joint_loads && umb_joint_loads_parse(op.joint_loads, &loads)) {
		tool_fail(CMD, "--joint-loads '%s': expected part or rest", op.joint_loads);
		goto out;
	}
	if (op.part) {
		part_mask = g_malloc(model.mesh->n_facets ? model.mesh->n_facets : 1);
		if (umb_joint_part_select(model.mesh, op.part, part_mask, NULL, &err)) {
			umb_err_prefix(&err, "--part: %s: ", op.args[0]);
			rc = tool_fail_err(CMD, &err);
			goto out;
		}
		if (op.joint) {
			part_mask0 = part_mask; /* the joint fill picks the loaded side itself */
		} else {
			if (loads == UMB_JOINT_LOADS_REST)
				for (size_t k = 0; k < model.mesh->n_facets; k++)
					part_mask[k] = !part_mask[k];
			o.facet_mask = part_mask;
		}
	}
	umb_tablegen_channels(o.kind, &ch, &nch);
	if (umb_table_new_part(umb_tablegen_kind_str(o.kind), az, naz, el, nel, ch, nch, part, nparts,
			       &t, &err) ||
	    umb_tablegen_add_axes(&o, t, &err) ||
	    set_tool_prov(t, &model, op.args[0], op.materials, &op,
			  umb_mesh_unit_factor(lo.unit) * lo.scale, &err) ||
	    (op.joint && (umb_table_add_axis(t, UMB_JOINT_AXIS_NAME, UMB_JOINT_AXIS_UNIT, angles, n_angles,
					     &err) ||
			  umb_joint_set_prov(t, op.part, &joint, loads, &err))) ||
	    (op.part && !op.joint && (umb_table_set_prov(t, "joint.part", op.part, &err) ||
				      umb_table_set_prov(t, "joint.loads", umb_joint_loads_str(loads), &err)))) {
		rc = tool_fail_err(CMD, &err);
		goto out;
	}
	tool_progress_start(&prog.bar, "directions", (double)(t->d1 - t->d0) * (double)(n_angles ? n_angles : 1),
			    op.quiet || rank != 0);
	o.progress = on_progress;
	o.progress_user = &prog;
	double t0 = tool_now_s();
	/* a signal while the mesh loaded: stop before the first direction */
	enum umb_status st = prog.catch_signals && tool_interrupted()
				     ? UMB_ERR_CANCELLED
				     : op.joint ? umb_joint_table_fill_x(model.mesh, model.surf, part_mask0, &joint, loads,
								 &o, t, &stats, &err)
				     : umb_tablegen_fill(model.scene, model.surf, &o, t, &stats, &err);
	double secs = tool_now_s() - t0;
	tool_progress_end(&prog.bar);
	if (st == UMB_ERR_CANCELLED && prog.catch_signals && tool_interrupted()) {
		fprintf(stderr, "umbra tables: interrupted by signal %d after %zu of %zu directions (%.2f s); "
			"nothing written, %s unchanged\n", tool_interrupted(), prog.done, t->d1 - t->d0, secs, op.out);
		rc = TOOL_EXIT_INTERRUPTED;
		goto out;
	}
	if (st) {
		umb_err_prefix(&err, "%s: ", op.args[0]);
		rc = tool_fail_err(CMD, &err);
#if UMBRA_HAVE_MPI
		if (size > 1)
			MPI_Abort(MPI_COMM_WORLD, TOOL_EXIT_USAGE);
#endif
		goto out;
	}

#if UMBRA_HAVE_MPI
	if (size > 1) {
		/* gather the encoded parts on rank 0 */
		void *buf = NULL;
		size_t len = 0;
		unsigned long long rays_all = 0, rays = stats.rays, traced_all = 0, traced = stats.rays_traced;
		if (umb_table_encode(t, &buf, &len, &err)) {
			rc = tool_fail_err(CMD, &err);
			MPI_Abort(MPI_COMM_WORLD, TOOL_EXIT_USAGE);
		}
		MPI_Reduce(&rays, &rays_all, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, 0, MPI_COMM_WORLD);
		MPI_Reduce(&traced, &traced_all, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, 0, MPI_COMM_WORLD);
		unsigned long long dec = stats.facets_decided, dec_all = 0, co = stats.coarse, co_all = 0;
		MPI_Reduce(&dec, &dec_all, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, 0, MPI_COMM_WORLD);
		MPI_Reduce(&co, &co_all, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, 0, MPI_COMM_WORLD);
		if (rank != 0) {
			unsigned long long l = len;
			MPI_Send(&l, 1, MPI_UNSIGNED_LONG_LONG, 0, 1, MPI_COMM_WORLD);
			MPI_Send(buf, (int)len, MPI_BYTE, 0, 2, MPI_COMM_WORLD);
			free(buf);
			rc = TOOL_EXIT_OK;
			goto out;
		}
		struct umb_table **parts = g_new0(struct umb_table *, size);
		struct umb_table *merged = NULL;
		parts[0] = t;
		t = NULL;
		free(buf);
		int bad = 0;
		for (int r = 1; r < size; r++) {
			unsigned long long l;
			MPI_Recv(&l, 1, MPI_UNSIGNED_LONG_LONG, r, 1, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
			void *rb = g_malloc(l ? l : 1);
			MPI_Recv(rb, (int)l, MPI_BYTE, r, 2, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
			char name[32];
			snprintf(name, sizeof name, "rank %d", r);
			if (!bad && umb_table_read_mem(rb, l, name, &parts[r], &err))
				bad = 1;
			g_free(rb);
		}
		if (!bad && umb_table_merge((const struct umb_table *const *)parts, (size_t)size, &merged,
					    &err))
			bad = 1;
		for (int r = 0; r < size; r++)
			umb_table_free(parts[r]);
		g_free(parts);
		if (bad) {
			rc = tool_fail_err(CMD, &err);
			goto out;
		}
		t = merged;
		if (!umb_tablegen_any_lit(t)) {
			tool_fail(CMD, "%s: no lit facets in any of the %zu directions (facet normals "
				  "pointing inwards? see umbra check)", op.args[0], umb_table_n_dirs(t));
			goto out;
		}
		stats.rays = rays_all;
		stats.rays_traced = traced_all;
		stats.facets_decided = (size_t)dec_all;
		stats.coarse = (size_t)co_all; /* summed over the ranks: a coarse node may count twice */
		stats.directions = umb_table_n_dirs(t);
	}
#endif
	if (tool_make_parent(op.out, &err) || umb_table_write(t, op.out, &err)) {
		rc = tool_fail_err(CMD, &err);
		goto out;
	}
	if (!op.quiet) {
		char where[48] = "";
		if (size > 1)
			snprintf(where, sizeof where, " on %d MPI ranks", size);
		else if (nparts > 1)
			snprintf(where, sizeof where, " (shard %u/%u)", part, nparts);
		/* most samples are decided by the culled masks without a ray: the
		 * throughput is that of the rays Embree traced */
		if (o.shadows == UMB_SHADOWS_EXACT && o.bounces == 0)
			printf("umbra tables: %zu direction%s%s, exact shadows (lit polygons, no rays), "
			       "%.2f s -> %s\n", stats.directions, stats.directions == 1 ? "" : "s", where,
			       secs, op.out);
		else
		printf("umbra tables: %zu direction%s%s, %zu sample rays, %zu traced (the rest decided without "
		       "a ray), %.2f s, %.3g traced rays/s -> %s\n",
		       stats.directions, stats.directions == 1 ? "" : "s", where, stats.rays, stats.rays_traced, secs,
		       secs > 0 ? (double)stats.rays_traced / secs : 0.0, op.out);
		if (o.adaptive_tol > 0 && stats.directions)
			printf("umbra tables: adaptive: %zu coarse directions sampled in full, %.0f sample cells "
			       "per direction decided from them\n", stats.coarse,
			       (double)stats.facets_decided / (double)stats.directions);
	}
	rc = TOOL_EXIT_OK;
out:
	if (prog.catch_signals)
		tool_interrupt_release();
	umb_table_free(t);
	if (model_ok)
		tables_model_free(&model);
	free(az);
	free(el);
	g_free(part_mask);
	free(x_speed);
	free(x_temp);
	free(angles);
	g_option_context_free(ctx);
	g_free(op.speed_ratio);
	g_free(op.temp_ratio);
	g_free(op.kind);
	g_free(op.shadows);
	g_free(op.band);
	g_free(op.materials);
	g_free(op.unit);
	g_free(op.scale);
	g_free(op.az);
	g_free(op.el);
	g_free(op.ref);
	g_free(op.shard);
	g_free(op.part);
	g_free(op.joint);
	g_free(op.joint_axis);
	g_free(op.joint_pivot);
	g_free(op.joint_loads);
	g_free(op.out);
	g_strfreev(op.args);
	return rc;
}

int cmd_tables(int argc, char **argv)
{
#if UMBRA_HAVE_MPI
	/* initialise MPI only when started by an MPI launcher (Open MPI, MPICH/PMI) */
	int mpi_on = getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMI_SIZE") || getenv("PMIX_RANK");
	if (mpi_on && MPI_Init(NULL, NULL) != MPI_SUCCESS)
		return tool_fail(CMD, "MPI_Init failed");
	int rc = tables_run(argc, argv);
	if (mpi_on)
		MPI_Finalize();
	return rc;
#else
	return tables_run(argc, argv);
#endif
}
