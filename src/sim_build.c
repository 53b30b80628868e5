/* umbra sim: build the simulation objects from a validated scenario. */
#include "sim_tool.h"

#include <dlfcn.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "tool.h"
#include "umbra-config.h"
#include "umbra/cnum.h"
#include "umbra/albedo_dspose.h"
#include "umbra/earth_ir.h"
#include "umbra/ephem.h"
#include "umbra/harris_priester.h"
#include "umbra/hwm14.h"
#include "umbra/hwm93.h"
#include "umbra/orbit.h"
#include "umbra/sha256.h"
#include "umbra/tsyganenko.h"
#include "umbra/vecmath.h"

#define DEG (M_PI / 180.0)

/* ---- spacecraft ------------------------------------------------------------- */

static enum umb_status load_table(const struct scenario *sc, const char *name, const char *key,
				  const char *mesh_sha, struct sim_run *run, const struct umb_table **out,
				  struct umb_err *err)
{
	char *path = scenario_path(sc, "spacecraft", name, key);
	struct umb_table *t;
	enum umb_status st;
	*out = NULL;
	if (!path)
		return UMB_OK;
	st = umb_table_open(path, 0, &t, err);
	if (st) {
		umb_err_prefix(err, "[spacecraft%s%s] %s: ", *name ? " " : "", name, key);
		g_free(path);
		return st;
	}
	if (t->part_count != 1) {
		umb_table_free(t);
		st = umb_err_set(err, UMB_ERR_INVALID, "%s: a part of a sharded table (merge it first)", path);
		g_free(path);
		return st;
	}
	if (mesh_sha) {
		const char *p = umb_table_get_prov(t, "mesh.sha256");
		if (!p || strcmp(p, mesh_sha))
			fprintf(stderr, "umbra sim: warning: %s was not made from this mesh (table mesh.sha256 %s, mesh %s)\n",
				path, p ? p : "(none)", mesh_sha);
	}
	run->tables[run->n_tables++] = t;
	*out = t;
	g_free(path);
	return UMB_OK;
}

/* The disturbance list: *mask gets every one switched on, *named the ones
 * listed by name ("all" and the default list name none). */
static enum umb_status parse_disturbances(const char *text, const char *path, const char *grp, unsigned *mask,
					  unsigned *named, struct umb_err *err)
{
	static const struct { const char *name; unsigned bit; } d[] = {
		{ "srp", UMB_DIST_SRP }, { "drag", UMB_DIST_DRAG }, { "gg", UMB_DIST_GG },
		{ "mag", UMB_DIST_MAG }, { "sun", UMB_DIST_SUN }, { "moon", UMB_DIST_MOON },
		{ "albedo", UMB_DIST_ALBEDO }, { "earth_ir", UMB_DIST_EARTH_IR },
	};
	char **parts = g_strsplit(text ? text : "", ",", -1);
	enum umb_status st = UMB_OK;
	*mask = *named = 0;
	for (int i = 0; parts[i] && !st; i++) {
		char *p = g_strstrip(parts[i]);
		int found = !*p || !strcmp(p, "none");
		if (!strcmp(p, "all")) {
			*mask |= UMB_DIST_ALL;
			found = 1;
		}
		for (size_t k = 0; k < G_N_ELEMENTS(d); k++)
			if (!strcmp(p, d[k].name)) {
				*mask |= d[k].bit;
				*named |= d[k].bit;
				found = 1;
			}
		if (!found)
			st = umb_err_set(err, UMB_ERR_INVALID,
					 "%s: [%s] disturbances: unknown '%s' (srp, drag, gg, mag, sun, moon, albedo, earth_ir, all, none)",
					 path, grp, p);
	}
	g_strfreev(parts);
	return st;
}

/* No silent zeros: a disturbance named in the list without the data it
 * needs is an error naming the key; from the default list (or "all") it is
 * switched off and said so on stderr. */
static enum umb_status check_disturbances(const struct scenario *sc, const char *grp, const char *name,
					  const struct sim_run *run, struct umb_sim_sc *cfg, unsigned named,
					  struct umb_err *err)
{
	/* a multi-body spacecraft's bodies may carry their own tables */
	int body_srp = sim_mb_body_gives(sc, name, "srp_table"), body_drag = sim_mb_body_gives(sc, name, "drag_table");
	const struct { unsigned bit; const char *name; int ok; const char *need; } d[] = {
		{ UMB_DIST_SRP, "srp", cfg->srp != NULL || body_srp,
		  "srp_table (an SRP or area table, umbra tables --kind srp|area)" },
		{ UMB_DIST_DRAG, "drag", cfg->drag != NULL || body_drag,
		  "drag_table (a drag or area table, umbra tables --kind drag|area)" },
		{ UMB_DIST_DRAG, "drag", run->env.density != NULL, "[environment] atmosphere other than none" },
		{ UMB_DIST_ALBEDO, "albedo", run->env.albedo != NULL, "[environment] albedo (a reflectivity grid)" },
		{ UMB_DIST_ALBEDO, "albedo", cfg->srp != NULL, "srp_table (albedo pushes through the SRP table)" },
		{ UMB_DIST_EARTH_IR, "earth_ir", run->env.earth_ir != NULL, "[environment] earth_ir = knocke or dspose" },
		{ UMB_DIST_EARTH_IR, "earth_ir", cfg->srp != NULL || cfg->ir != NULL,
		  "ir_table (umbra tables --band ir) or srp_table (the infrared pushes through a pressure table)" },
		{ UMB_DIST_MAG, "mag", run->env.field != NULL, "[environment] magnetic other than none" },
		{ UMB_DIST_MAG, "mag", umb_v3_norm(cfg->dipole_Am2) > 0, "a non-zero dipole_Am2" },
	};
	GString *off = g_string_new("");
	for (size_t k = 0; k < G_N_ELEMENTS(d); k++) {
		if (!(cfg->dist_mask & d[k].bit) || d[k].ok)
			continue;
		if (named & d[k].bit) {
			g_string_free(off, TRUE);
			return umb_err_set(err, UMB_ERR_INVALID, "%s: [%s] disturbances: '%s' needs %s; without it the %s "
					   "force and torque would be zero (give it, or drop '%s' from the list)",
					   sc->path, grp, d[k].name, d[k].need, d[k].name, d[k].name);
		}
		g_string_append_printf(off, "%s%s (needs %s)", off->len ? ", " : "", d[k].name, d[k].need);
		cfg->dist_mask &= ~d[k].bit;
	}
	if (off->len)
		fprintf(stderr, "umbra sim: [%s] disturbances off for lack of data: %s\n", grp, off->str);
	g_string_free(off, TRUE);
	return UMB_OK;
}

static void euler321_to_q(const double ypr_deg[3], double q[4])
{
	/* dcm_bi = R1(roll) R2(pitch) R3(yaw), passive rotations */
	double m[3][3], r3[3][3] = { { 0 } }, r2[3][3] = { { 0 } }, r1[3][3] = { { 0 } }, t[3][3];
	double y = ypr_deg[0] * DEG, p = ypr_deg[1] * DEG, r = ypr_deg[2] * DEG;
	r3[0][0] = cos(y); r3[0][1] = sin(y); r3[1][0] = -sin(y); r3[1][1] = cos(y); r3[2][2] = 1;
	r2[0][0] = cos(p); r2[0][2] = -sin(p); r2[1][1] = 1; r2[2][0] = sin(p); r2[2][2] = cos(p);
	r1[0][0] = 1; r1[1][1] = cos(r); r1[1][2] = sin(r); r1[2][1] = -sin(r); r1[2][2] = cos(r);
	umb_m3_mul(t, r2, r3);
	umb_m3_mul(m, r1, t);
	umb_dcm_to_q(q, m);
}

static enum umb_status initial_state(const struct scenario *sc, const char *name, double r[3], double v[3],
				     double q[4], double w[3], struct umb_err *err)
{
	char *type = scenario_string(sc, "orbit", name, "type"), *att;
	double wrel[3];
	enum umb_status st = UMB_OK;

	if (!strcmp(type, "state")) {
		scenario_doubles(sc, "orbit", name, "r_m", r, 3);
		scenario_doubles(sc, "orbit", name, "v_m_s", v, 3);
	} else {
		struct umb_kep k;
		k.e = scenario_double(sc, "orbit", name, "e");
		k.i_rad = scenario_double(sc, "orbit", name, "i_deg") * DEG;
		k.raan_rad = fmod(scenario_double(sc, "orbit", name, "raan_deg") * DEG + 4 * M_PI, 2 * M_PI);
		k.argp_rad = fmod(scenario_double(sc, "orbit", name, "argp_deg") * DEG + 4 * M_PI, 2 * M_PI);
		if (!strcmp(type, "mean-elements")) {
			/* TLE-like mean elements taken as osculating two-body elements
			 * (no SGP4 mean-to-osculating conversion; docs/scenario.md) */
			double n = scenario_double(sc, "orbit", name, "mean_motion_rev_day") * 2 * M_PI / 86400.0, ea;
			k.a_m = cbrt(UMB_GM_EARTH / (n * n));
			st = umb_kepler_solve(scenario_double(sc, "orbit", name, "mean_anomaly_deg") * DEG, k.e, &ea, err);
			k.nu_rad = st ? 0 : fmod(umb_orbit_ecc_to_true(ea, k.e) + 4 * M_PI, 2 * M_PI);
		} else {
			k.a_m = scenario_double(sc, "orbit", name, "a_m");
			k.nu_rad = fmod(scenario_double(sc, "orbit", name, "nu_deg") * DEG + 4 * M_PI, 2 * M_PI);
		}
		if (!st)
			st = umb_orbit_kep_to_rv(UMB_GM_EARTH, &k, r, v, err);
		if (!st && k.a_m * (1 - k.e) < 6.4e6)
			st = umb_err_set(err, UMB_ERR_INVALID, "%s: [orbit] perigee %.0f m is inside the Earth", sc->path,
					 k.a_m * (1 - k.e));
	}
	g_free(type);
	if (st)
		return st;
	att = scenario_string(sc, "attitude", name, "type");
	scenario_doubles(sc, "attitude", name, "w_b_rad_s", wrel, 3);
	if (!strcmp(att, "quaternion")) {
		scenario_doubles(sc, "attitude", name, "q_bi", q, 4);
		umb_v3_copy(w, wrel);
	} else if (!strcmp(att, "euler")) {
		double e[3];
		scenario_doubles(sc, "attitude", name, "euler_deg", e, 3);
		euler321_to_q(e, q);
		umb_v3_copy(w, wrel);
	} else {
		double dcm_oi[3][3], h[3], w_i[3], w_o[3];
		st = umb_frames_dcm_lvlh_i(r, v, dcm_oi, err);
		if (!st) {
			umb_dcm_to_q(q, dcm_oi);
			/* LVLH turns at h / r^2 (orbit normal) relative to inertial */
			umb_v3_cross(h, r, v);
			umb_v3_scale(w_i, h, 1.0 / umb_v3_dot(r, r));
			umb_m3_mul_v3(w_o, dcm_oi, w_i);
			umb_v3_add(w, w_o, wrel);
		}
	}
	g_free(att);
	return st;
}

static enum umb_status build_controller(const struct scenario *sc, const char *name, size_t i,
					const char *controller_path, struct sim_run *run, struct umb_sim_sc *cfg,
					struct umb_err *err)
{
	char *law = scenario_string(sc, "controller", name, "law");
	char *path = controller_path ? g_strdup(controller_path) : scenario_path(sc, "controller", name, "path");
	enum umb_status st = UMB_OK;

	scenario_doubles(sc, "controller", name, "target_q_bi", cfg->q_target_bi, 4);
	if (path || !strcmp(law, "shared-object")) {
		struct sim_so_controller *so = &run->so[i];
		const uint32_t *abi;
		int (*init)(const char *, void **);
		char *config = scenario_string(sc, "controller", name, "config");
		if (!path) {
			st = umb_err_set(err, UMB_ERR_INVALID, "%s: [controller] law = shared-object needs path (or --controller)",
					 sc->path);
			goto out;
		}
		so->handle = dlopen(path, RTLD_NOW | RTLD_LOCAL);
		if (!so->handle) {
			st = umb_err_set(err, UMB_ERR_IO, "%s: cannot load controller: %s", path, dlerror());
			g_free(config);
			goto out;
		}
		abi = dlsym(so->handle, "umbra_controller_abi");
		*(void **)&init = dlsym(so->handle, "umbra_controller_init");
		*(void **)&so->step = dlsym(so->handle, "umbra_controller_step");
		*(void **)&so->finish = dlsym(so->handle, "umbra_controller_finish");
		if (!abi || !init || !so->step)
			st = umb_err_set(err, UMB_ERR_INVALID,
					 "%s: not an umbra controller (needs umbra_controller_abi, _init, _step)", path);
		else if (*abi != UMB_CTRL_ABI_VERSION)
			st = umb_err_set(err, UMB_ERR_INVALID, "%s: controller ABI %u, this simulator speaks %u", path, *abi,
					 UMB_CTRL_ABI_VERSION);
		else if (init(config ? config : "", &so->state))
			st = umb_err_set(err, UMB_ERR_INVALID, "%s: umbra_controller_init failed", path);
		g_free(config);
		if (st) {
			dlclose(so->handle);
			memset(so, 0, sizeof *so);
			goto out;
		}
		cfg->ctrl = so->step;
		cfg->ctrl_state = so->state;
	} else if (strcmp(law, "none")) {
		struct umb_ctrl_builtin *b = &run->builtin[i];
		b->law = !strcmp(law, "rate-damping") ? UMB_CTRL_RATE_DAMP :
			 !strcmp(law, "b-dot") ? UMB_CTRL_BDOT :
			 !strcmp(law, "magnetic-gg") ? UMB_CTRL_MAG_GG : UMB_CTRL_QUAT_PD;
		b->kbdot_Am2_s_T = scenario_double(sc, "controller", name, "kbdot_Am2_s_T");
		b->kp_Nm = scenario_double(sc, "controller", name, "kp_Nm");
		b->kd_Nms = scenario_double(sc, "controller", name, "kd_Nms");
		b->max_torque_Nm = scenario_double(sc, "controller", name, "max_torque_Nm");
		b->unload_k_1_s = scenario_double(sc, "controller", name, "unload_k_1_s");
		if (b->unload_k_1_s > 0 && !scenario_has_group(sc, "magnetorquer", name) &&
		    !(scenario_double(sc, "spacecraft", name, "mtq_max_Am2") > 0)) {
			char *g = *name ? g_strdup_printf("controller %s", name) : g_strdup("controller");
			st = umb_err_set(err, UMB_ERR_INVALID, "%s: [%s] unload_k_1_s: needs magnetorquers ([magnetorquer] or "
					 "[spacecraft] mtq_max_Am2)", sc->path, g);
			g_free(g);
			goto out;
		}
		b->wheel_null_gain_1_s = scenario_double(sc, "controller", name, "wheel_null_gain_1_s");
		if (b->law == UMB_CTRL_MAG_GG) {
			char *dir = scenario_string(sc, "controller", name, "gg_direction");
			scenario_doubles(sc, "controller", name, "gg_axis_b", b->gg_axis_b, 3);
			b->gg_dir = !strcmp(dir, "zenith") ? UMB_CTRL_GG_ZENITH :
				    !strcmp(dir, "nadir") ? UMB_CTRL_GG_NADIR : UMB_CTRL_GG_NEAREST;
			g_free(dir);
			b->gg_kp_1_s2 = scenario_double(sc, "controller", name, "gg_kp_1_s2");
			b->gg_kd_1_s = scenario_double(sc, "controller", name, "gg_kd_1_s");
			b->gg_switch_rate_rad_s = scenario_double(sc, "controller", name, "gg_switch_rate_rad_s");
			b->gg_max_dipole_Am2 = scenario_double(sc, "controller", name, "gg_max_dipole_Am2");
			if (!(umb_v3_norm(b->gg_axis_b) > 0)) {
				char *g = *name ? g_strdup_printf("controller %s", name) : g_strdup("controller");
				st = umb_err_set(err, UMB_ERR_INVALID, "%s: [%s] gg_axis_b: must not be zero", sc->path, g);
				g_free(g);
				goto out;
			}
			if (!scenario_has_group(sc, "magnetorquer", name) &&
			    !(scenario_double(sc, "spacecraft", name, "mtq_max_Am2") > 0)) {
				char *g = *name ? g_strdup_printf("controller %s", name) : g_strdup("controller");
				st = umb_err_set(err, UMB_ERR_INVALID, "%s: [%s] law = magnetic-gg: needs magnetorquers "
						 "([magnetorquer] or [spacecraft] mtq_max_Am2)", sc->path, g);
				g_free(g);
				goto out;
			}
		}
		cfg->ctrl = umb_ctrl_builtin_step;
		cfg->ctrl_state = b;
	}
out:
	g_free(law);
	g_free(path);
	return st;
}

/* A component's configuration struct from its scenario group. */
static enum umb_status component_config(const struct scenario *sc, const char *name, const struct umb_comp_type *t,
					void *cfg, GPtrArray *strings, struct umb_err *err)
{
	for (size_t i = 0; i < t->n_params; i++) {
		const struct umb_param *p = &t->params[i];
		char *base = (char *)cfg + p->offset, *s, *path;
		switch (p->type) {
		case UMB_PARAM_NUM:
			*(double *)base = scenario_double(sc, t->name, name, p->key);
			break;
		case UMB_PARAM_INT:
			*(int *)base = scenario_int(sc, t->name, name, p->key);
			break;
		case UMB_PARAM_BOOL:
			*(int *)base = scenario_bool(sc, t->name, name, p->key);
			break;
		case UMB_PARAM_VEC:
			scenario_doubles(sc, t->name, name, p->key, (double *)base, (size_t)p->n);
			break;
		case UMB_PARAM_LIST:
			for (int k = 0; k < p->n; k++)
				((double *)base)[k] = NAN;
			scenario_doubles(sc, t->name, name, p->key, (double *)base, (size_t)p->n);
			break;
		case UMB_PARAM_ENUM: {
			char **c = g_strsplit_set(p->doc, "|:", -1);
			s = scenario_string(sc, t->name, name, p->key);
			*(int *)base = -1;
			for (int k = 0; c[k] && s; k++)
				if (!strcmp(c[k], s))
					*(int *)base = k;
			g_strfreev(c);
			g_free(s);
			if (*(int *)base < 0)
				return umb_err_set(err, UMB_ERR_INVALID, "%s: bad choice", p->key);
			break;
		}
		case UMB_PARAM_PATH:
			path = scenario_path(sc, t->name, name, p->key);
			if (!path && p->data_rel)
				path = sim_default_data_path(p->data_rel);
			if (path)
				g_ptr_array_add(strings, path);
			*(const char **)base = path;
			break;
		}
	}
	return UMB_OK;
}

/* The components whose groups the spacecraft has, in registry order. */
static enum umb_status build_components(const struct scenario *sc, const char *name, size_t i,
					struct sim_run *run, struct umb_err *err)
{
	size_t n_types;
	const struct umb_comp_type *const *types = umb_comp_types(&n_types);
	enum umb_status st = UMB_OK;
	if (scenario_has_group(sc, "magnetorquer", name) && scenario_double(sc, "spacecraft", name, "mtq_max_Am2") > 0)
		return umb_err_set(err, UMB_ERR_INVALID,
				   "%s: [spacecraft%s%s] mtq_max_Am2 and [magnetorquer%s%s]: the ideal torquers and the "
				   "model would both act; give one", sc->path, *name ? " " : "", name, *name ? " " : "", name);
	for (size_t t = 0; t < n_types && !st; t++) {
		GPtrArray *strings;
		void *cfg;
		if (!scenario_has_group(sc, types[t]->name, name))
			continue;
		strings = g_ptr_array_new_with_free_func(g_free);
		cfg = g_malloc0(types[t]->config_size);
		st = component_config(sc, name, types[t], cfg, strings, err);
		if (!st)
			st = umb_sim_add_component(&run->sim, i, types[t], cfg, err);
		if (st)
			umb_err_prefix(err, "%s: [%s%s%s] ", sc->path, types[t]->name, *name ? " " : "", name);
		g_free(cfg);
		g_ptr_array_free(strings, TRUE);
	}
	return st;
}

static enum umb_status build_spacecraft(const struct scenario *sc, const char *name, size_t i,
					const char *controller_path, struct sim_run *run, struct umb_err *err)
{
	struct umb_sim_sc cfg;
	double iv[6] = { 0 }, inertia[3][3], com[3], r[3], v[3], q[4], w[3], h0[8] = { 0 };
	struct umb_wheel wheels[UMB_RB_MAX_WHEELS];
	int nw = scenario_int(sc, "wheels", name, "count");
	unsigned named = 0;
	char grp[160], *dist, *mesh, mesh_sha[65] = "";
	size_t ni, na;
	double axes[24];
	enum umb_status st;

	memset(&cfg, 0, sizeof cfg);
	snprintf(grp, sizeof grp, "spacecraft%s%s", *name ? " " : "", name);
	ni = scenario_doubles(sc, "spacecraft", name, "inertia_kgm2", iv, 6);
	if (ni != 3 && ni != 6)
		return umb_err_set(err, UMB_ERR_INVALID, "%s: [%s] inertia_kgm2: give Ixx,Iyy,Izz or Ixx,Iyy,Izz,Ixy,Ixz,Iyz",
				   sc->path, grp);
	inertia[0][0] = iv[0]; inertia[1][1] = iv[1]; inertia[2][2] = iv[2];
	inertia[0][1] = inertia[1][0] = iv[3];
	inertia[0][2] = inertia[2][0] = iv[4];
	inertia[1][2] = inertia[2][1] = iv[5];
	scenario_doubles(sc, "spacecraft", name, "com_m", com, 3);
	na = scenario_doubles(sc, "wheels", name, "axes", axes, 24);
	if (na != (size_t)(3 * nw))
		return umb_err_set(err, UMB_ERR_INVALID, "%s: [wheels%s%s] axes: %zu numbers for %d wheels (need 3 per wheel)",
				   sc->path, *name ? " " : "", name, na, nw);
	scenario_doubles(sc, "wheels", name, "h0_Nms", h0, 8);
	for (int k = 0; k < nw; k++) {
		double a[3] = { axes[3 * k], axes[3 * k + 1], axes[3 * k + 2] };
		if (umb_v3_normalize(wheels[k].axis_b, a) == 0)
			return umb_err_set(err, UMB_ERR_INVALID, "%s: [wheels] axes: wheel %d has a zero axis", sc->path, k + 1);
		wheels[k].inertia_kgm2 = scenario_double(sc, "wheels", name, "inertia_kgm2");
		wheels[k].max_torque_Nm = scenario_double(sc, "wheels", name, "max_torque_Nm");
		wheels[k].max_momentum_Nms = scenario_double(sc, "wheels", name, "max_momentum_Nms");
	}
	if (nw > 0) {
		/* a built-in three-axis law puts its body torque on the wheels: they must span 3-D */
		char *law = scenario_string(sc, "controller", name, "law");
		double ax[UMB_RB_MAX_WHEELS][3], weak[3];
		int rank;
		for (int k = 0; k < nw; k++)
			umb_v3_copy(ax[k], wheels[k].axis_b);
		rank = umb_ctrl_wheel_rank((const double(*)[3])ax, (uint32_t)nw, weak);
		if (law && (!strcmp(law, "rate-damping") || !strcmp(law, "quaternion-pd")) && rank < 3) {
			st = umb_err_set(err, UMB_ERR_INVALID, "%s: [wheels%s%s] axes: the %d wheel axes span %d dimension%s: "
					 "no torque about (%.4f, %.4f, %.4f) body for [controller] law = %s; give three "
					 "independent axes", sc->path, *name ? " " : "", name, nw, rank, rank == 1 ? "" : "s",
					 weak[0], weak[1], weak[2], law);
			g_free(law);
			return st;
		}
		g_free(law);
	}
	st = umb_rb_body_init(&cfg.body, scenario_double(sc, "spacecraft", name, "mass_kg"), inertia, com, wheels,
			      (size_t)nw, err);
	if (st) {
		umb_err_prefix(err, "%s: [%s] ", sc->path, grp);
		return st;
	}
	mesh = scenario_path(sc, "spacecraft", name, "mesh");
	if (mesh) {
		uint8_t dig[32];
		st = umb_sha256_file(mesh, dig, err);
		g_free(mesh);
		if (st)
			return st;
		umb_sha256_hex(dig, mesh_sha);
	}
	if ((st = load_table(sc, name, "srp_table", *mesh_sha ? mesh_sha : NULL, run, &cfg.srp, err)) ||
	    (st = load_table(sc, name, "drag_table", *mesh_sha ? mesh_sha : NULL, run, &cfg.drag, err)) ||
	    (st = load_table(sc, name, "ir_table", *mesh_sha ? mesh_sha : NULL, run, &cfg.ir, err)))
		return st;
	{
		/* the infrared table holds the infrared optical properties, the SRP table the solar ones */
		const char *b_ir = cfg.ir ? umb_table_get_prov(cfg.ir, "tables.band") : NULL;
		const char *b_srp = cfg.srp ? umb_table_get_prov(cfg.srp, "tables.band") : NULL;
		if (cfg.ir && (strcmp(cfg.ir->kind, UMB_TABLE_KIND_SRP) || !b_ir || strcmp(b_ir, "ir")))
			return umb_err_set(err, UMB_ERR_INVALID, "%s: [%s] ir_table: not an infrared SRP table (kind "
					   "%s, tables.band %s): make it with umbra tables --kind srp --band ir",
					   sc->path, grp, cfg.ir->kind, b_ir ? b_ir : "(none: solar)");
		if (b_srp && !strcmp(b_srp, "ir"))
			return umb_err_set(err, UMB_ERR_INVALID, "%s: [%s] srp_table: an infrared table (tables.band "
					   "ir); give it as ir_table and a solar table as srp_table", sc->path, grp);
	}
	cfg.cd = scenario_double(sc, "spacecraft", name, "cd");
	cfg.wall_temp_K = scenario_double(sc, "spacecraft", name, "wall_temp_K");
	cfg.cr = scenario_double(sc, "spacecraft", name, "cr");
	scenario_doubles(sc, "spacecraft", name, "cp_offset_m", cfg.cp_offset_b_m, 3);
	/* cd, cr and cp_offset_m scale area tables only: given with force
	 * tables they would be ignored without a word */
	{
		int srp_force = cfg.srp && umb_table_channel_index(cfg.srp, UMB_TABLE_CH_FX) >= 0;
		int drag_force = cfg.drag && umb_table_channel_index(cfg.drag, UMB_TABLE_CH_FX) >= 0;
		int area_table = (cfg.srp && !srp_force) || (cfg.drag && !drag_force);
		const char *bad = NULL, *tab = NULL;
		if (drag_force && scenario_given(sc, "spacecraft", name, "cd"))
			bad = "cd", tab = "drag_table";
		else if (srp_force && scenario_given(sc, "spacecraft", name, "cr"))
			bad = "cr", tab = "srp_table";
		else if ((srp_force || drag_force) && !area_table && scenario_given(sc, "spacecraft", name, "cp_offset_m"))
			bad = "cp_offset_m", tab = srp_force && drag_force ? "srp_table and drag_table" :
						   srp_force ? "srp_table" : "drag_table";
		if (bad)
			return umb_err_set(err, UMB_ERR_INVALID, "%s: [%s] %s applies to area tables only, but %s %s "
					   "force and torque (the coefficients are in the table): remove %s",
					   sc->path, grp, bad, tab, strchr(tab, ' ') ? "hold" : "holds", bad);
	}
	scenario_doubles(sc, "spacecraft", name, "dipole_Am2", cfg.dipole_Am2, 3);
	cfg.mtq_max_Am2 = scenario_double(sc, "spacecraft", name, "mtq_max_Am2");
	dist = scenario_string(sc, "spacecraft", name, "disturbances");
	st = parse_disturbances(dist, sc->path, grp, &cfg.dist_mask, &named, err);
	g_free(dist);
	if (!scenario_given(sc, "spacecraft", name, "disturbances"))
		named = 0;
	if (st || (st = check_disturbances(sc, grp, name, run, &cfg, named, err)))
		return st;
	double alb_tol = scenario_double(sc, "spacecraft", name, "albedo_tolerance_N");
	if (alb_tol > 0.0 && (cfg.dist_mask & UMB_DIST_ALBEDO) && cfg.srp && i < 16 &&
	    umb_table_channel_index(cfg.srp, UMB_TABLE_CH_FX) >= 0) {
		if ((st = umb_albedo_force_new(cfg.srp, alb_tol, &run->albedo_force[i], err))) {
			umb_err_prefix(err, "%s: [%s] albedo_tolerance_N: ", sc->path, grp);
			return st;
		}
		char *scheme = scenario_string(sc, "spacecraft", name, "albedo_scheme");
		if (scheme && !strcmp(scheme, "patches"))
			st = umb_albedo_force_set_scheme(run->albedo_force[i], UMB_ALBEDO_SCHEME_PATCHES);
		g_free(scheme);
		if (st)
			return umb_err_set(err, st, "%s: [%s] albedo_scheme: out of memory", sc->path, grp);
		cfg.albedo_force = run->albedo_force[i];
	}
	cfg.gyro.noise_rad_s = scenario_double(sc, "sensors", name, "gyro_noise_rad_s");
	scenario_doubles(sc, "sensors", name, "gyro_bias_rad_s", cfg.gyro.bias_rad_s, 3);
	cfg.gyro.bias_walk_rad_s2 = scenario_double(sc, "sensors", name, "gyro_bias_walk");
	cfg.star_tracker.noise_rad = scenario_double(sc, "sensors", name, "star_tracker_noise_rad");
	cfg.sun_sensor.noise_rad = scenario_double(sc, "sensors", name, "sun_sensor_noise_rad");
	cfg.sun_sensor.min_lit_fraction = 0.5;
	cfg.magnetometer.noise_T = scenario_double(sc, "sensors", name, "magnetometer_noise_T");
	cfg.seed = (uint64_t)scenario_int(sc, "simulation", "", "seed") * 1000003u + i;
	if ((st = build_controller(sc, name, i, controller_path, run, &cfg, err)))
		return st;
	if (i == 0 && run->use_hil) {
		cfg.ctrl = sim_hil_step;
		cfg.ctrl_state = &run->hil;
		/* the peer's body torque obeys [controller] max_torque_Nm too */
		umb_hil_link_set_limits(&run->hil.link,
					scenario_double(sc, "controller", name, "max_torque_Nm"));
	}
	if ((st = initial_state(sc, name, r, v, q, w, err)))
		return st;
	/* multi-body: [spacecraft] mass_kg, inertia_kgm2, com_m are the hub's */
	if ((st = sim_mb_build(sc, name, &cfg.body, &run->mbs[i], &cfg.mb, err)))
		return st;
	if (cfg.mb) {
		cfg.mb_command = sim_mb_command;
		cfg.mb_command_ctx = run->mbs[i];
		if ((st = sim_mb_tables(sc, name, run->mbs[i], &cfg, err))) {
			umb_mb_free(cfg.mb); /* the simulation owns it only once added */
			return st;
		}
	}
	st = umb_sim_add_spacecraft(&run->sim, &cfg, r, v, q, w, h0, NULL, err);
	if (st) {
		umb_mb_free(cfg.mb); /* the simulation owns it only once added */
		umb_err_prefix(err, "%s: [%s] ", sc->path, grp);
		return st;
	}
	if ((st = build_components(sc, name, i, run, err)))
		return st;
	/* multi-body: the body carrying the propellant ([multibody] propellant_body) */
	if (run->sim.sc[i].mb)
		st = sim_mb_propellant(sc, name, run->mbs[i], run->sim.sc[i].mb, &cfg.body,
				       umb_sim_component(&run->sim, i, &umb_thrusters_type, 0), err);
	return st;
}

/* ---- epoch ranges ------------------------------------------------------------ */

/* "YYYY-MM-DD" of an MJD (UTC), or the MJD itself outside the calendar. */
static void mjd_date(double mjd, char *buf, size_t len)
{
	int y, m, d;
	double fd;
	if (umb_mjd_to_cal(mjd, &y, &m, &d, &fd, NULL))
		umb_snprintf_c(buf, len, "MJD %.1f", mjd);
	else
		umb_snprintf_c(buf, len, "%04d-%02d-%02d", y, m, d);
}

/* The whole run [epoch, epoch + duration] must lie inside the range of every
 * time-dependent model it uses; checked before the first step, so that an
 * epoch far outside says which model's range it left and what that range is
 * (instead of a failure deep in the run, e.g. an eclipse test that finds the
 * spacecraft "inside the Sun" from a diverged ephemeris). */
static enum umb_status check_epoch_ranges(const struct scenario *sc, const struct umb_time *epoch,
					  const struct sim_run *run, struct umb_err *err)
{
	double span_d = run->duration_s / UMB_DAY_S;
	double mjd0 = run->atmos.mjd_utc0, mjd1 = mjd0 + span_d;
	/* Sun and Moon (always used): |T_TT| <= UMB_EPHEM_MAX_CENTURIES from J2000;
	 * the last node is one ephemeris interval past the end */
	double T = run->env.ephem_interval_s > 0 ? run->env.ephem_interval_s : 10.0;
	double c0 = (epoch->tt[0] - UMB_JD_J2000 + epoch->tt[1]) / 36525.0;
	double c1 = c0 + (run->duration_s + T) / (36525.0 * UMB_DAY_S);
	char a[32], b[32], lo[32], hi[32];
	mjd_date(mjd0, a, sizeof a);
	mjd_date(mjd1, b, sizeof b);
	if (!(fabs(c0) <= UMB_EPHEM_MAX_CENTURIES && fabs(c1) <= UMB_EPHEM_MAX_CENTURIES)) {
		/* J2000 (MJD 51544.5 TT) +- 2 Julian centuries: 1799-12-30 .. 2200-01-02, 12h TT */
		double d = UMB_EPHEM_MAX_CENTURIES * 36525.0;
		mjd_date(UMB_JD_J2000 - UMB_MJD_OFFSET - d, lo, sizeof lo);
		mjd_date(UMB_JD_J2000 - UMB_MJD_OFFSET + d, hi, sizeof hi);
		return umb_err_set(err, UMB_ERR_RANGE,
				   "%s: [simulation] epoch + duration_s (%s .. %s UTC) leaves the range of the "
				   "Sun and Moon ephemerides (Meeus): %sT12 .. %sT12 TT (J2000 +- %g Julian "
				   "centuries)", sc->path, a, b, lo, hi, UMB_EPHEM_MAX_CENTURIES);
	}
	if (run->field.model) {
		const struct umb_igrf *m = run->field.igrf;
		double y0 = run->sim.decimal_year, y1 = y0 + run->duration_s / (365.25 * UMB_DAY_S);
		double last = m->valid_end + UMB_IGRF_EXTRAPOLATION_YEARS;
		if (!(y0 >= m->epoch[0] && y1 <= last))
			return umb_err_set(err, UMB_ERR_RANGE,
					   "%s: [simulation] epoch + duration_s (%s .. %s UTC, years %.3f .. "
					   "%.3f) leaves the range of the magnetic field model %s ([environment] "
					   "magnetic): %.1f .. %.1f (model end %.1f + %.0f years of "
					   "extrapolation)", sc->path, a, b, y0, y1, m->name, m->epoch[0], last,
					   m->valid_end, UMB_IGRF_EXTRAPOLATION_YEARS);
	}
	if (run->atmos.jb_sol) {
		/* JB2008's lagged indices and dTc over the whole run, every hour (the
		 * files' resolution) and at the last epoch: a day outside the files,
		 * or a missing value (SET's 0.0) inside the run, is found here, not
		 * at the step that needs it (~9,000 lookups a simulated year) */
		struct umb_jb2008_indices ix = run->atmos.jb_fixed;
		struct umb_err e = { 0 };
		enum umb_status s1 = umb_jb2008_indices_at(run->atmos.jb_sol, run->atmos.jb_dtc, mjd1, &ix, &e);
		for (double k = 0; !s1 && mjd0 + k / 24.0 < mjd1; k++)
			s1 = umb_jb2008_indices_at(run->atmos.jb_sol, run->atmos.jb_dtc, mjd0 + k / 24.0, &ix, &e);
		if (s1)
			return umb_err_set(err, s1 == UMB_ERR_RANGE ? UMB_ERR_RANGE : UMB_ERR_INVALID,
					   "%s: [simulation] epoch + duration_s (%s .. %s UTC) needs JB2008 indices "
					   "the files do not give ([environment] jb2008_solfsmy, jb2008_dtcfile): %s",
					   sc->path, a, b, e.msg);
	}
	if ((run->atmos.model == 2 || run->atmos.model == 4) && run->atmos.sw) {
		double first, end;
		umb_sw_coverage(run->atmos.sw, &first, NULL, &end);
		/* the Ap history of NRLMSISE-00 needs the three days before */
		if (!(mjd0 >= first + 3.0 && mjd1 < end)) {
			mjd_date(first + 3.0, lo, sizeof lo);
			mjd_date(end, hi, sizeof hi);
			char *path = scenario_path(sc, "environment", "", "space_weather");
			umb_err_set(err, UMB_ERR_RANGE,
				    "%s: [simulation] epoch + duration_s (%s .. %s UTC) leaves the range of the "
				    "space-weather file %s ([environment] space_weather): %s .. %s (end exclusive; "
				    "the first 3 days of the file feed the Ap history)", sc->path, a, b, path, lo, hi);
			g_free(path);
			return UMB_ERR_RANGE;
		}
	}
	return UMB_OK;
}

enum umb_status sim_build(const struct scenario *sc, const char *controller_path, struct sim_run *run,
			  struct umb_err *err)
{
	struct umb_utc_cal cal;
	struct umb_time epoch;
	char *s, *integ, *hil;
	double eop[3], dt, h;
	size_t n_sc = 0;
	enum umb_status st;

	memset(run, 0, sizeof *run);
	run->hil.fd = -1;
	while (sc->names[n_sc])
		n_sc++;
	if (n_sc > 16)
		return umb_err_set(err, UMB_ERR_INVALID, "%s: at most 16 spacecraft", sc->path);
	s = scenario_string(sc, "simulation", "", "epoch");
	scenario_doubles(sc, "environment", "", "eop", eop, 3);
	st = umb_time_parse_utc(s, &cal, err);
	if (!st)
		st = umb_time_from_utc(&cal, eop[0], &epoch, err);
	g_free(s);
	if (st) {
		umb_err_prefix(err, "%s: [simulation] epoch: ", sc->path);
		return st;
	}
	run->atmos.mjd_utc0 = epoch.utc[0] - UMB_MJD_OFFSET + epoch.utc[1];
	run->field.epoch = epoch;
	if ((st = sim_build_env(sc, run, err)))
		return st;
	dt = scenario_double(sc, "simulation", "", "step_s");
	h = scenario_double(sc, "simulation", "", "internal_step_s");
	integ = scenario_string(sc, "simulation", "", "integrator");
	st = umb_sim_init(&run->sim, &run->env, &epoch, dt, !strcmp(integ, "dopri54") ? UMB_ODE_DOPRI54 : UMB_ODE_RK4,
			  h > 0 ? h : dt, scenario_double(sc, "simulation", "", "rtol"),
			  scenario_double(sc, "simulation", "", "atol"), n_sc, err);
	g_free(integ);
	if (st) {
		umb_err_prefix(err, "%s: [simulation] ", sc->path);
		return st;
	}
	hil = scenario_string(sc, "simulation", "", "hil");
	run->use_hil = !strcmp(hil, "udp");
	g_free(hil);
	if (run->use_hil) {
		char *listen = scenario_string(sc, "simulation", "", "hil_listen");
		char *peer = scenario_string(sc, "simulation", "", "hil_peer");
		st = sim_hil_open(&run->hil, listen, peer, scenario_double(sc, "simulation", "", "hil_wait_s"),
				  scenario_double(sc, "simulation", "", "hil_timeout_s"), err);
		g_free(listen);
		g_free(peer);
		if (st)
			return st;
		/* the schema ranges hil_version to 1..2 */
		if ((st = umb_hil_link_set_sensor_version(&run->hil.link,
							  (unsigned)scenario_int(sc, "simulation", "", "hil_version"), err)))
			return st;
	}
	for (size_t i = 0; i < n_sc; i++)
		if ((st = build_spacecraft(sc, sc->names[i], i, controller_path, run, err)))
			return st;
	run->duration_s = scenario_double(sc, "simulation", "", "duration_s");
	if ((st = check_epoch_ranges(sc, &epoch, run, err)))
		return st;
	run->realtime = scenario_bool(sc, "simulation", "", "realtime");
	run->every = scenario_int(sc, "output", "", "every");
	s = scenario_string(sc, "output", "", "channels");
	run->channels = g_strsplit(s ? s : "time", ",", -1);
	for (int i = 0; run->channels[i]; i++)
		g_strstrip(run->channels[i]);
	g_free(s);
	return sim_output_check_channels(run->channels, err);
}

void sim_run_finish(struct sim_run *run)
{
	umb_sim_finish(&run->sim);
	for (size_t i = 0; i < G_N_ELEMENTS(run->so); i++)
		if (run->so[i].handle) {
			if (run->so[i].finish)
				run->so[i].finish(run->so[i].state);
			dlclose(run->so[i].handle);
		}
	for (size_t i = 0; i < run->n_tables; i++)
		umb_table_free(run->tables[i]);
	umb_gravity_model_free(run->gravity);
	umb_sw_free(run->atmos.sw);
	umb_jb2008_sol_free(run->atmos.jb_sol);
	umb_jb2008_dtc_free(run->atmos.jb_dtc);
	umb_igrf_free(run->field.igrf);
	umb_sw_free(run->field.sw_own);
	umb_hwm14_free(run->wind.hwm14);
	umb_hwm93_free(run->wind.hwm93);
	umb_sw_free(run->wind.sw_own);
	umb_albedo_free(run->albedo);
	umb_albedo_free(run->earth_ir);
	for (int k = 0; k < 16; k++) {
		umb_albedo_force_free(run->albedo_force[k]);
		sim_mb_free(run->mbs[k]);
	}
	sim_hil_close(&run->hil);
	g_strfreev(run->channels);
	memset(run, 0, sizeof *run);
}
