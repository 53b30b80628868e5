/* umbra sim: CSV output of selectable channels, streamed to a temporary file
 * in the output folder and renamed into place at the end. */
#include "sim_tool.h"

#include <errno.h>
#include <math.h>
#include <string.h>

#include <glib/gstdio.h>

#include "umbra/cnum.h"
#include "tool.h"
#include "umbra-config.h"

enum { N_WHEELS = -1 };

struct channel {
	const char *name;
	int n;             /* values, or N_WHEELS */
	const char *unit;
	const char *doc;
};

static const struct channel channels[] = {
	{ "time", 1, "s", "time since the epoch" },
	{ "r_i", 3, "m", "position, GCRF" },
	{ "v_i", 3, "m_s", "velocity, GCRF" },
	{ "q_bi", 4, "", "attitude quaternion (w x y z)" },
	{ "q_target_bi", 4, "", "attitude the controller is commanded to (w x y z): the [slew] reference while one runs, else [controller] target_q_bi; umbra analyze's APE reference" },
	{ "rate_b", 3, "rad_s", "body rate relative to inertial, body axes (alias w_b)" },
	{ "h_w", N_WHEELS, "Nms", "wheel momenta (absolute, spin axis)" },
	{ "wheel_speed", N_WHEELS, "rad_s", "wheel speeds relative to the body" },
	{ "f_srp_b", 3, "N", "solar radiation pressure force, body" },
	{ "t_srp_b", 3, "Nm", "SRP torque about the CoM, body" },
	{ "f_drag_b", 3, "N", "drag force, body" },
	{ "t_drag_b", 3, "Nm", "drag torque about the CoM, body" },
	{ "f_albedo_b", 3, "N", "Earth albedo pressure force, body" },
	{ "t_albedo_b", 3, "Nm", "albedo torque about the CoM, body" },
	{ "albedo", 1, "W_m2", "summed irradiance of the albedo sources" },
	{ "f_ir_b", 3, "N", "Earth infrared pressure force, body" },
	{ "t_ir_b", 3, "Nm", "Earth infrared torque about the CoM, body" },
	{ "earth_ir", 1, "W_m2", "summed irradiance of the Earth's infrared" },
	{ "t_gg_b", 3, "Nm", "gravity-gradient torque, body" },
	{ "t_mag_b", 3, "Nm", "residual-dipole torque, body" },
	{ "t_ctrl_b", 3, "Nm", "actuator torque on the body (wheels, MTQ, ideal)" },
	{ "a_sun_i", 3, "m_s2", "third-body acceleration of the Sun, GCRF" },
	{ "a_moon_i", 3, "m_s2", "third-body acceleration of the Moon, GCRF" },
	{ "lit_fraction", 1, "", "visible fraction of the solar disc" },
	{ "srp_pressure", 1, "Pa", "solar radiation pressure at the spacecraft" },
	{ "density", 1, "kg_m3", "atmospheric density" },
	{ "dyn_pressure", 1, "Pa", "dynamic pressure 1/2 rho v_rel^2" },
	{ "gas_temp", 1, "K", "atmospheric temperature T (nrlmsise00; else the placeholder 1000 K)" },
	{ "gas_mean_mass", 1, "kg", "mean molecular mass m = rho / n (nrlmsise00; else atomic oxygen)" },
	{ "speed_ratio", 1, "", "molecular speed ratio |v_rel| / sqrt(2 k T / m), where a drag table over speed_ratio is looked up" },
	{ "alt", 1, "m", "geodetic altitude" },
	{ "b_b", 3, "T", "magnetic field, body" },
	{ "sun_b", 3, "", "unit Sun direction, body" },
	{ "flow_b", 3, "", "unit direction the flow comes from, body" },
	{ "wind_i", 3, "m_s", "neutral wind relative to the rotating Earth, GCRF axes ([environment] winds; zero with none)" },
	{ "area_sun", 1, "m2", "cross-section towards the Sun (area_lit of srp_table; NaN without)" },
	{ "area_flow", 1, "m2", "cross-section to the flow (area_lit of drag_table; NaN without)" },
};


/* A built-in channel, or one of a component's (umbra/component.h). */
struct chref {
	const struct channel *builtin;
	const struct umb_comp_type *type;
	const struct umb_comp_channel *cc;
	const struct sim_mb_channel *mb;   /* multi-body (src/sim_multibody.c) */
};

static int find(const char *name, struct chref *r)
{
	size_t n_types;
	const struct umb_comp_type *const *types = umb_comp_types(&n_types);
	memset(r, 0, sizeof *r);
	if (!strcmp(name, "w_b"))
		name = "rate_b";
	for (size_t i = 0; i < G_N_ELEMENTS(channels); i++)
		if (!strcmp(channels[i].name, name)) {
			r->builtin = &channels[i];
			return 1;
		}
	for (size_t t = 0; t < n_types; t++)
		for (size_t i = 0; i < types[t]->n_channels; i++)
			if (!strcmp(types[t]->channels[i].name, name)) {
				r->type = types[t];
				r->cc = &types[t]->channels[i];
				return 1;
			}
	r->mb = sim_mb_channel_find(name);
	return r->mb != NULL;
}

static const char *ch_name(const struct chref *c)
{
	return c->builtin ? c->builtin->name : c->cc->name;
}

static const char *ch_unit(const struct chref *c)
{
	return c->builtin ? c->builtin->unit : c->cc->unit;
}

/* Declared count (N_WHEELS for per-wheel channels). */
static int ch_n(const struct chref *c)
{
	return c->builtin ? c->builtin->n : c->cc->n;
}

void sim_output_print_channels(FILE *f)
{
	size_t n_types, n_mb;
	const struct umb_comp_type *const *types = umb_comp_types(&n_types);
	const struct sim_mb_channel *mbc = sim_mb_channels(&n_mb);
	fprintf(f, "\n### Multi-body output channels\n\n"
		   "Columns per body of the spacecraft's [body:NAME] and [tank:NAME] groups (none on a rigid "
		   "spacecraft; h_total_i, energy and los_i on every spacecraft).\n\n"
		   "| channel | meaning |\n|---|---|\n");
	for (size_t i = 0; i < n_mb; i++)
		fprintf(f, "| `%s` | %s |\n", mbc[i].name, mbc[i].doc);
	fprintf(f, "\n### Component output channels\n\n"
		   "Available when the spacecraft has the component's group (NaN otherwise).\n\n"
		   "| component | channel | values | unit | meaning |\n|---|---|---|---|---|\n");
	for (size_t t = 0; t < n_types; t++)
		for (size_t i = 0; i < types[t]->n_channels; i++) {
			const struct umb_comp_channel *c = &types[t]->channels[i];
			fprintf(f, "| %s | `%s` | %d | %s | %s |\n", i ? "" : types[t]->name, c->name, c->n, c->unit,
				c->doc);
		}
}

/* Length of name when col is name or name followed by '_', else 0. */
static size_t column_of(const char *col, const char *name)
{
	size_t k = strlen(name);
	return !strncmp(col, name, k) && (col[k] == '\0' || col[k] == '_') ? k : 0;
}

const char *sim_output_column_doc(const char *col, const char **component)
{
	size_t n_types, best_len = 0;
	const struct umb_comp_type *const *types = umb_comp_types(&n_types);
	const char *doc = NULL;
	int n = 1;
	/* the longest channel name (built-in or a component's) the column starts with */
	for (size_t i = 0; i < G_N_ELEMENTS(channels); i++) {
		size_t k = column_of(col, channels[i].name);
		if (k > best_len) {
			best_len = k;
			doc = channels[i].doc;
			n = channels[i].n;
		}
	}
	for (size_t t = 0; t < n_types; t++)
		for (size_t i = 0; i < types[t]->n_channels; i++) {
			const struct umb_comp_channel *c = &types[t]->channels[i];
			size_t k = column_of(col, c->name);
			if (k > best_len) {
				best_len = k;
				doc = c->doc;
				n = c->n;
			}
		}
	{
		size_t n_mb;
		const struct sim_mb_channel *mbc = sim_mb_channels(&n_mb);
		for (size_t i = 0; i < n_mb; i++) {
			size_t k = column_of(col, mbc[i].name);
			if (k > best_len) {
				best_len = k;
				doc = mbc[i].doc;
				n = 1;
			}
		}
	}
	if (component)
		*component = "";
	if (!doc)
		return NULL;
	/* the component letter (x, y, z, w) after the name */
	static const char *const comp[] = { "w", "x", "y", "z" };
	const char *rest = col + best_len;
	if (component && *rest == '_' && n != 1) {
		for (size_t i = 0; i < G_N_ELEMENTS(comp); i++)
			if (rest[1] == comp[i][0] && (rest[2] == '_' || !rest[2]))
				*component = comp[i];
	}
	return doc;
}

enum umb_status sim_output_check_channels(char **names, struct umb_err *err)
{
	size_t n_types;
	const struct umb_comp_type *const *types = umb_comp_types(&n_types);
	for (int i = 0; names[i]; i++) {
		struct chref r;
		if (!find(names[i], &r)) {
			GString *s = g_string_new("");
			for (size_t k = 0; k < G_N_ELEMENTS(channels); k++)
				g_string_append_printf(s, "%s%s", k ? ", " : "", channels[k].name);
			for (size_t t = 0; t < n_types; t++)
				for (size_t k = 0; k < types[t]->n_channels; k++)
					g_string_append_printf(s, ", %s", types[t]->channels[k].name);
			size_t n_mb;
			const struct sim_mb_channel *mbc = sim_mb_channels(&n_mb);
			for (size_t k = 0; k < n_mb; k++)
				g_string_append_printf(s, ", %s", mbc[k].name);
			umb_err_set(err, UMB_ERR_INVALID, "[output] channels: unknown channel '%s' (known: %s)", names[i], s->str);
			g_string_free(s, TRUE);
			return UMB_ERR_INVALID;
		}
	}
	return UMB_OK;
}

/* Values of a channel; returns the count. */
static int values(const struct chref *r, const struct sim_run *run, size_t isc, double *v)
{
	const struct umb_sim_sc *sc = &run->sim.sc[isc];
	const struct umb_sim_out *o = &sc->out;
	const double *y = sc->y;
	const struct channel *c = r->builtin;
	if (!c) { /* a component's: NaN on a spacecraft without it */
		const char *st = umb_sim_component(&run->sim, isc, r->type, 0);
		for (int k = 0; k < r->cc->n; k++)
			v[k] = st ? ((const double *)(st + r->cc->offset))[k] : NAN;
		return r->cc->n;
	}
	int n = c->n == N_WHEELS ? (int)sc->body.n_wheels : c->n;
	const char *name = c->name;
#define CP(src) memcpy(v, (src), (size_t)n * sizeof(double))
	if (!strcmp(name, "time")) v[0] = run->sim.t_s;
	else if (!strcmp(name, "r_i")) CP(y + UMB_RB_R);
	else if (!strcmp(name, "v_i")) CP(y + UMB_RB_V);
	else if (!strcmp(name, "q_bi")) CP(y + UMB_RB_Q);
	/* the controller's input (a [slew] replaces the scenario's target there) */
	else if (!strcmp(name, "q_target_bi")) CP(sc->ctrl_in.q_target_bi);
	else if (!strcmp(name, "rate_b")) CP(y + UMB_RB_W);
	else if (!strcmp(name, "h_w")) CP(y + UMB_RB_HW);
	else if (!strcmp(name, "wheel_speed"))
		for (int k = 0; k < n; k++) v[k] = umb_rb_wheel_speed(&sc->body, y, (size_t)k);
	else if (!strcmp(name, "f_srp_b")) CP(o->f_srp_b);
	else if (!strcmp(name, "t_srp_b")) CP(o->t_srp_b);
	else if (!strcmp(name, "f_drag_b")) CP(o->f_drag_b);
	else if (!strcmp(name, "t_drag_b")) CP(o->t_drag_b);
	else if (!strcmp(name, "f_albedo_b")) CP(o->f_albedo_b);
	else if (!strcmp(name, "t_albedo_b")) CP(o->t_albedo_b);
	else if (!strcmp(name, "albedo")) v[0] = o->albedo_W_m2;
	else if (!strcmp(name, "f_ir_b")) CP(o->f_ir_b);
	else if (!strcmp(name, "t_ir_b")) CP(o->t_ir_b);
	else if (!strcmp(name, "earth_ir")) v[0] = o->ir_W_m2;
	else if (!strcmp(name, "t_gg_b")) CP(o->t_gg_b);
	else if (!strcmp(name, "t_mag_b")) CP(o->t_mag_b);
	else if (!strcmp(name, "t_ctrl_b")) CP(o->t_ctrl_b);
	else if (!strcmp(name, "a_sun_i")) CP(o->a_sun_i);
	else if (!strcmp(name, "a_moon_i")) CP(o->a_moon_i);
	else if (!strcmp(name, "lit_fraction")) v[0] = o->lit_fraction;
	else if (!strcmp(name, "srp_pressure")) v[0] = o->srp_pressure_Pa;
	else if (!strcmp(name, "density")) v[0] = o->density_kg_m3;
	else if (!strcmp(name, "dyn_pressure")) v[0] = o->dyn_pressure_Pa;
	else if (!strcmp(name, "gas_temp")) v[0] = o->gas_temp_K;
	else if (!strcmp(name, "gas_mean_mass")) v[0] = o->gas_mean_mass_kg;
	else if (!strcmp(name, "speed_ratio")) v[0] = o->speed_ratio;
	else if (!strcmp(name, "alt")) v[0] = o->alt_m;
	else if (!strcmp(name, "b_b")) CP(o->b_b_T);
	else if (!strcmp(name, "sun_b")) CP(o->sun_b);
	else if (!strcmp(name, "flow_b")) CP(o->flow_b);
	else if (!strcmp(name, "wind_i")) CP(o->wind_i_m_s);
	else if (!strcmp(name, "area_sun")) v[0] = o->area_sun_m2;
	else if (!strcmp(name, "area_flow")) v[0] = o->area_flow_m2;
#undef CP
	return n;
}

enum umb_status sim_csv_open(struct sim_csv *c, const char *path, const struct scenario *sc,
			     const struct sim_run *run, size_t isc, struct umb_err *err)
{
	static const char *const xyz[4] = { "x", "y", "z", "?" }, *const wxyz[4] = { "w", "x", "y", "z" };
	const struct umb_sim_sc *s = &run->sim.sc[isc];
	memset(c, 0, sizeof *c);
	if (umb_atomic_open(&c->af, path, err)) {
		memset(c, 0, sizeof *c);
		return UMB_ERR_IO;
	}
	c->path = g_strdup(path);
	c->f = c->af.f;
	fprintf(c->f, "# umbra sim %s\n# scenario: %s\n# config_sha256: %s\n# spacecraft: %s\n",
		UMBRA_VERSION, sc->path, sc->hash, *sc->names[isc] ? sc->names[isc] : "(unnamed)");
	/* rewritten in place by sim_csv_close (fixed width) */
	c->status_at = ftell(c->f);
	fprintf(c->f, "# status: %-*s\n", SIM_CSV_STATUS_WIDTH, "running");
	int first = 1, n_ch = 0;
	while (run->channels[n_ch])
		n_ch++;
	struct chref *refs = g_new0(struct chref, (size_t)n_ch + 1);
	c->refs = refs;
	for (int i = 0; run->channels[i]; i++) {
		struct chref ch;
		find(run->channels[i], &ch);
		refs[i] = ch;
		if (ch.mb) {
			GPtrArray *cols = g_ptr_array_new_with_free_func(g_free);
			sim_mb_columns(isc < 16 ? run->mbs[isc] : NULL, ch.mb->name, cols);
			for (guint k = 0; k < cols->len; k++) {
				fprintf(c->f, "%s%s", first ? "" : ",", (const char *)cols->pdata[k]);
				first = 0;
			}
			g_ptr_array_free(cols, TRUE);
			continue;
		}
		int cn = ch_n(&ch), n = cn == N_WHEELS ? (int)s->body.n_wheels : cn;
		for (int k = 0; k < n; k++) {
			char col[96];
			int numbered = cn == N_WHEELS || cn > 4 || (!ch.builtin && ch.cc->numbered);
			const char *sfx = cn == 1 ? "" : numbered ? NULL : cn == 4 ? wxyz[k] : xyz[k];
			if (sfx)
				snprintf(col, sizeof col, "%s%s%s", ch_name(&ch), *sfx ? "_" : "", sfx);
			else
				snprintf(col, sizeof col, "%s_%d", ch_name(&ch), k + 1);
			if (*ch_unit(&ch))
				snprintf(col + strlen(col), sizeof col - strlen(col), "_%s", ch_unit(&ch));
			fprintf(c->f, "%s%s", first ? "" : ",", col);
			first = 0;
		}
	}
	fputc('\n', c->f);
	return UMB_OK;
}

/* One row: the numbers go into a line buffer (umb_fmt_g17_n: the "%.17g"
 * bytes of printf in the C locale, from exact integer arithmetic) and out
 * with one fwrite; a umb_fprintf_c per number was ~70 % of a
 * flexible-telescope run at every = 1 (47 numbers a row). */
void sim_csv_row(struct sim_csv *c, const struct sim_run *run, size_t isc)
{
	char line[4096];
	size_t len = 0;
	int first = 1;
	for (int i = 0; run->channels[i]; i++) {
		double v[UMB_MB_MAX_POINTS * 6 * UMB_MB_MAX_BODIES + 16]; /* the widest per-body channel: point */
		struct chref ch;
		int n;
		if (c->refs) /* resolved by sim_csv_open: no name search per row */
			ch = ((const struct chref *)c->refs)[i];
		else
			find(run->channels[i], &ch);
		if (ch.mb)
			n = (int)sim_mb_values(isc < 16 ? run->mbs[isc] : NULL, (struct umb_sim_sc *)&run->sim.sc[isc],
					       ch.mb->name, v, G_N_ELEMENTS(v));
		else
			n = values(&ch, run, isc, v);
		for (int k = 0; k < n; k++) {
			if (len + UMB_FMT_G17_LEN + 2 > sizeof line) {
				fwrite(line, 1, len, c->f);
				len = 0;
			}
			if (!first)
				line[len++] = ',';
			len += (size_t)umb_fmt_g17_n(line + len, umb_plus_zero(v[k]));
			first = 0;
		}
	}
	line[len++] = '\n';
	fwrite(line, 1, len, c->f);
}

enum umb_status sim_csv_close(struct sim_csv *c, int commit, const char *status, struct umb_err *err)
{
	enum umb_status st = UMB_OK;
	if (!c->f)
		return UMB_OK;
	int bad = 0;
	errno = 0;
	if (commit && status) {
		char line[SIM_CSV_STATUS_WIDTH + 1];
		snprintf(line, sizeof line, "%-*s", SIM_CSV_STATUS_WIDTH, status);
		bad = fseek(c->f, c->status_at + (long)strlen("# status: "), SEEK_SET) || fputs(line, c->f) < 0;
	}
	bad = bad || fflush(c->f) || ferror(c->f);
	if (commit && bad) {
		int e = errno;
		st = umb_err_set(err, UMB_ERR_IO, "%s: write failed: %s%s; the old file is kept", c->path,
				 e ? g_strerror(e) : "write error", e == ENOSPC || e == EFBIG || e == EDQUOT ?
				 " (disk full or file size limit)" : "");
	}
	if (!commit || bad)
		umb_atomic_discard(&c->af);
	else if (umb_atomic_commit(&c->af, err))
		st = UMB_ERR_IO;
	g_free(c->path);
	g_free(c->refs);
	memset(c, 0, sizeof *c);
	return st;
}
