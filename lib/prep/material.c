/* Materials file (GLib key-file INI, docs/materials.md): surface properties
 * per material name or glob, and their assignment to the facets of a mesh.
 *
 * GLib's key-file parser silently keeps the last of duplicate keys and merges
 * duplicate groups, so the text is scanned first for both (with line
 * numbers); then GLib reads the values.  Comments after a group header or a
 * value ("[default]   # base", "diffuse = 0.3  # white paint"), which GLib
 * would read as part of the name or value, are removed first, keeping the
 * line numbers.  Every step is linear in the size of the file, and the
 * lookup of a material's group is a hash lookup plus the globs. */
#include "umbra/material.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <glib.h>

void umb_surface_default(struct umb_surface *s)
{
	s->specular = 0.0;
	s->diffuse = 0.0;
	s->absorptivity = 1.0;
	s->accommodation = 1.0;
	s->normal_accommodation = 1.0;
	s->tangential_accommodation = 1.0;
	s->drag_specular = 0.0;
	s->drag_diffuse = 1.0;
	s->wall_temperature_K = 300.0;
	s->emissivity = 0.8;
	s->drag_model = UMB_DRAG_SENTMAN;
}

void umb_surface_ir(const struct umb_surface *solar, struct umb_surface *ir)
{
	double cs = solar->specular, cd = solar->diffuse, refl = 1.0 - solar->emissivity;
	double fs = cs + cd > 0.0 ? cs / (cs + cd) : 0.0;
	if (ir != solar)
		*ir = *solar;
	ir->specular = refl * fs;
	ir->diffuse = refl - ir->specular;
	ir->absorptivity = solar->emissivity;
}

/* Keys of a group and their valid range (inclusive). */
enum key_id {
	K_SPECULAR, K_DIFFUSE, K_ACCOM, K_ACCOM_N, K_ACCOM_T, K_DRAG_S, K_DRAG_D, K_TWALL,
	K_MODEL, K_EMISSIVITY, K_COUNT
};

static const struct {
	const char *name;
	double lo, hi;
} keys[K_COUNT] = {
	[K_SPECULAR] = { "specular", 0.0, 1.0 },
	[K_DIFFUSE] = { "diffuse", 0.0, 1.0 },
	[K_ACCOM] = { "accommodation", 0.0, 1.0 },
	[K_ACCOM_N] = { "normal_accommodation", 0.0, 1.0 },
	[K_ACCOM_T] = { "tangential_accommodation", 0.0, 1.0 },
	[K_DRAG_S] = { "drag_specular", 0.0, 1.0 },
	[K_DRAG_D] = { "drag_diffuse", 0.0, 1.0 },
	/* a wall hotter than 2000 K is not a spacecraft surface: a typo (°C, x10) */
	[K_TWALL] = { "wall_temperature_K", 1e-3, 2000.0 },
	[K_MODEL] = { "drag_model", 0, 0 },
	[K_EMISSIVITY] = { "emissivity", 0.0, 1.0 },
};

/* Rounding slack for the sums c_s + c_d <= 1 written with decimals. */
#define SUM_SLACK 1e-9

static int key_lookup(const char *name)
{
	for (int i = 0; i < K_COUNT; i++)
		if (!strcmp(name, keys[i].name))
			return i;
	return -1;
}

/* Name lookup of a parsed file: exact names in a hash table, globs in file
 * order, the index of [*]. */
struct mat_index {
	GHashTable *exact; /* name -> index + 1 */
	size_t *globs;
	size_t n_globs;
	long star;
};

static int is_glob(const char *name);

static void index_free(struct mat_index *x)
{
	if (!x)
		return;
	if (x->exact)
		g_hash_table_destroy(x->exact);
	g_free(x->globs);
	g_free(x);
}

static struct mat_index *index_new(const struct umb_materials *m)
{
	struct mat_index *x = g_new0(struct mat_index, 1);
	x->exact = g_hash_table_new(g_str_hash, g_str_equal);
	x->globs = g_new(size_t, m->n ? m->n : 1);
	x->star = -1;
	for (size_t i = 0; i < m->n; i++) {
		if (!strcmp(m->names[i], "*")) {
			if (x->star < 0)
				x->star = (long)i;
		} else if (is_glob(m->names[i])) {
			x->globs[x->n_globs++] = i;
		} else if (!g_hash_table_contains(x->exact, m->names[i])) {
			g_hash_table_insert(x->exact, m->names[i], GSIZE_TO_POINTER(i + 1));
		}
	}
	return x;
}

/* A copy of text without trailing comments on group and key lines (a '#'
 * after the ']' of a group, or a '#' after white space in a value), with
 * the same lines. */
static char *strip_trailing_comments(const char *text)
{
	size_t n = strlen(text);
	char *out = g_malloc(n + 1), *o = out;
	const char *p = text;
	while (*p) {
		const char *eol = strchr(p, '\n'), *e = eol ? eol : p + strlen(p), *s = p, *cut = e;
		while (s < e && (*s == ' ' || *s == '\t'))
			s++;
		if (s < e && *s == '[') {
			const char *rb = memchr(s, ']', (size_t)(e - s));
			if (rb) {
				const char *q = rb + 1;
				while (q < e && (*q == ' ' || *q == '\t'))
					q++;
				if (q < e && (*q == '#' || *q == ';'))
					cut = rb + 1;
			}
		} else if (s < e && *s != '#' && *s != ';') {
			const char *eq = memchr(s, '=', (size_t)(e - s));
			for (const char *q = eq ? eq + 1 : e; q < e; q++)
				if (*q == '#' && (q[-1] == ' ' || q[-1] == '\t')) {
					cut = q;
					break;
				}
		}
		while (cut > p && (cut[-1] == ' ' || cut[-1] == '\t') && cut != e)
			cut--;
		memcpy(o, p, (size_t)(cut - p));
		o += cut - p;
		if (!eol)
			break;
		*o++ = '\n';
		p = eol + 1;
	}
	*o = '\0';
	return out;
}

/* Line numbers of groups and keys: "group" and "group\nkey" -> line. */
struct lines {
	GHashTable *at;
};

static size_t line_of(const struct lines *l, const char *group, const char *key)
{
	char *k = key ? g_strdup_printf("%s\n%s", group, key) : g_strdup(group);
	size_t line = GPOINTER_TO_SIZE(g_hash_table_lookup(l->at, k));
	g_free(k);
	return line;
}

/* Scan for duplicate groups and keys (which GLib would merge or overwrite). */
static enum umb_status scan_duplicates(const char *text, const char *path, struct lines *l,
				       struct umb_err *err)
{
	char **rows = g_strsplit(text, "\n", -1);
	char *group = NULL;
	enum umb_status st = UMB_OK;

	for (size_t i = 0; rows[i] && st == UMB_OK; i++) {
		char *s = g_strstrip(rows[i]);
		size_t line = i + 1;
		if (!*s || *s == '#' || *s == ';')
			continue;
		if (*s == '[') {
			char *end = strchr(s, ']');
			if (!end)
				continue; /* GLib reports the syntax error */
			g_free(group);
			group = g_strndup(s + 1, (size_t)(end - s - 1));
			if (g_hash_table_contains(l->at, group))
				st = umb_err_set(err, UMB_ERR_PARSE,
						 "%s:%zu: duplicate group [%s] (first at line %zu)", path,
						 line, group, line_of(l, group, NULL));
			else
				g_hash_table_insert(l->at, g_strdup(group), GSIZE_TO_POINTER(line));
		} else if (group) {
			char *eq = strchr(s, '=');
			char *key, *k;
			if (!eq)
				continue;
			key = g_strstrip(g_strndup(s, (size_t)(eq - s)));
			k = g_strdup_printf("%s\n%s", group, key);
			if (g_hash_table_contains(l->at, k)) {
				st = umb_err_set(err, UMB_ERR_PARSE,
						 "%s:%zu: group [%s]: duplicate key '%s' (first at line %zu)",
						 path, line, group, key, line_of(l, group, key));
				g_free(k);
			} else {
				g_hash_table_insert(l->at, k, GSIZE_TO_POINTER(line));
			}
			g_free(key);
		}
	}
	g_free(group);
	g_strfreev(rows);
	return st;
}

/* Which keys a group sets, and their values. */
struct group_vals {
	int set[K_COUNT];
	double v[K_COUNT];
	enum umb_drag_model model;
};

static enum umb_status read_group(GKeyFile *kf, const char *group, const char *path,
				  const struct lines *l, struct group_vals *g, struct umb_err *err)
{
	gsize n = 0;
	char **names = g_key_file_get_keys(kf, group, &n, NULL);
	enum umb_status st = UMB_OK;

	memset(g, 0, sizeof *g);
	for (gsize i = 0; names && i < n && st == UMB_OK; i++) {
		const char *key = names[i];
		size_t line = line_of(l, group, key);
		int id = key_lookup(key);
		GError *gerr = NULL;
		if (id < 0) {
			st = umb_err_set(err, UMB_ERR_PARSE,
					 "%s:%zu: group [%s]: unknown key '%s' (keys: specular, diffuse, "
					 "accommodation, normal_accommodation, tangential_accommodation, "
					 "drag_specular, drag_diffuse, wall_temperature_K, drag_model, "
					 "emissivity; absorptivity is derived)", path, line, group, key);
			break;
		}
		g->set[id] = 1;
		if (id == K_MODEL) {
			char *v = g_key_file_get_string(kf, group, key, NULL);
			if (v && !strcmp(v, "sentman"))
				g->model = UMB_DRAG_SENTMAN;
			else if (v && !strcmp(v, "schaaf-chambre"))
				g->model = UMB_DRAG_SCHAAF_CHAMBRE;
			else if (v && !strcmp(v, "hps"))
				g->model = UMB_DRAG_HPS;
			else
				st = umb_err_set(err, UMB_ERR_RANGE,
						 "%s:%zu: group [%s]: drag_model '%s' is not one of sentman, "
						 "schaaf-chambre, hps", path, line, group, v ? v : "");
			g_free(v);
			continue;
		}
		g->v[id] = g_key_file_get_double(kf, group, key, &gerr);
		if (gerr) {
			char *raw = g_key_file_get_value(kf, group, key, NULL);
			st = umb_err_set(err, UMB_ERR_PARSE, "%s:%zu: group [%s]: key '%s': '%s' is not a number",
					 path, line, group, key, raw ? raw : "");
			g_free(raw);
			g_error_free(gerr);
		} else if (!isfinite(g->v[id]) || g->v[id] < keys[id].lo || g->v[id] > keys[id].hi) {
			st = umb_err_set(err, UMB_ERR_RANGE,
					 "%s:%zu: group [%s]: key '%s' = %g is outside [%g, %g]", path,
					 line, group, key, g->v[id], keys[id].lo, keys[id].hi);
		}
	}
	g_strfreev(names);
	return st;
}

/* Surface = built-in defaults, then [default]'s keys, then the group's. */
static void apply(struct umb_surface *s, const struct group_vals *g)
{
	double *dst[K_COUNT] = {
		[K_SPECULAR] = &s->specular, [K_DIFFUSE] = &s->diffuse,
		[K_ACCOM] = &s->accommodation, [K_ACCOM_N] = &s->normal_accommodation,
		[K_ACCOM_T] = &s->tangential_accommodation, [K_DRAG_S] = &s->drag_specular,
		[K_DRAG_D] = &s->drag_diffuse, [K_TWALL] = &s->wall_temperature_K,
		[K_EMISSIVITY] = &s->emissivity,
	};
	for (int i = 0; i < K_COUNT; i++)
		if (g->set[i] && dst[i])
			*dst[i] = g->v[i];
	if (g->set[K_MODEL])
		s->drag_model = g->model;
}

static enum umb_status resolve(const struct group_vals *def, const struct group_vals *g,
			       const char *group, const char *path, const struct lines *l,
			       struct umb_surface *s, struct umb_err *err)
{
	umb_surface_default(s);
	if (def)
		apply(s, def);
	apply(s, g);
	/* sigma_n, sigma_t follow the energy accommodation unless given */
	if (!g->set[K_ACCOM_N] && !(def && def->set[K_ACCOM_N]))
		s->normal_accommodation = s->accommodation;
	if (!g->set[K_ACCOM_T] && !(def && def->set[K_ACCOM_T]))
		s->tangential_accommodation = s->accommodation;
	if (s->specular + s->diffuse > 1.0 + SUM_SLACK) {
		const char *key = g->set[K_DIFFUSE] ? "diffuse" : "specular";
		return umb_err_set(err, UMB_ERR_RANGE,
				   "%s:%zu: group [%s]: key '%s': specular + diffuse = %g + %g > 1",
				   path, line_of(l, group, key), group, key, s->specular, s->diffuse);
	}
	if (s->drag_specular + s->drag_diffuse > 1.0 + SUM_SLACK) {
		const char *key = g->set[K_DRAG_D] ? "drag_diffuse" : "drag_specular";
		return umb_err_set(err, UMB_ERR_RANGE,
				   "%s:%zu: group [%s]: key '%s': drag_specular + drag_diffuse = %g + %g > 1",
				   path, line_of(l, group, key), group, key, s->drag_specular,
				   s->drag_diffuse);
	}
	s->absorptivity = fmax(0.0, 1.0 - s->specular - s->diffuse);
	return UMB_OK;
}

void umb_materials_free(struct umb_materials *m)
{
	if (!m)
		return;
	for (size_t i = 0; i < m->n; i++)
		free(m->names[i]);
	free(m->names);
	free(m->props);
	free(m->source_path);
	index_free(m->index_);
	free(m);
}

enum umb_status umb_materials_parse(const char *text, const char *path, struct umb_materials **out,
				    struct umb_err *err)
{
	struct lines l = { g_hash_table_new_full(g_str_hash, g_str_equal, g_free, NULL) };
	GKeyFile *kf = g_key_file_new();
	GError *gerr = NULL;
	struct umb_materials *m = NULL;
	struct group_vals def, g;
	int have_def = 0;
	char **groups = NULL, *clean = NULL;
	gsize n_groups = 0, n = 0;
	enum umb_status st;

	if (!path)
		path = "(materials)";
	clean = strip_trailing_comments(text);
	text = clean;
	if ((st = scan_duplicates(text, path, &l, err)))
		goto done;
	if (!g_key_file_load_from_data(kf, text, (gsize)-1, G_KEY_FILE_NONE, &gerr)) {
		st = umb_err_set(err, UMB_ERR_PARSE, "%s: %s", path, gerr->message);
		g_error_free(gerr);
		goto done;
	}
	groups = g_key_file_get_groups(kf, &n_groups);
	if (g_key_file_has_group(kf, "default")) {
		if ((st = read_group(kf, "default", path, &l, &def, err)))
			goto done;
		have_def = 1;
	}
	m = calloc(1, sizeof *m);
	if (!m || !(m->names = calloc(n_groups ? n_groups : 1, sizeof(char *))) ||
	    !(m->props = calloc(n_groups ? n_groups : 1, sizeof(struct umb_surface)))) {
		st = umb_err_set(err, UMB_ERR_NOMEM, "%s: out of memory", path);
		goto done;
	}
	umb_surface_default(&m->fallback);
	if (have_def && (st = resolve(NULL, &def, "default", path, &l, &m->fallback, err)))
		goto done;
	m->has_default = have_def;
	for (gsize i = 0; i < n_groups; i++) {
		if (!strcmp(groups[i], "default"))
			continue;
		if (!groups[i][0]) {
			st = umb_err_set(err, UMB_ERR_PARSE, "%s:%zu: empty group name []", path,
					 line_of(&l, groups[i], NULL));
			goto done;
		}
		if ((st = read_group(kf, groups[i], path, &l, &g, err)) ||
		    (st = resolve(have_def ? &def : NULL, &g, groups[i], path, &l, &m->props[n], err)))
			goto done;
		if (!(m->names[n] = strdup(groups[i]))) {
			st = umb_err_set(err, UMB_ERR_NOMEM, "%s: out of memory", path);
			goto done;
		}
		if (!strcmp(groups[i], "*"))
			m->has_default = 1;
		m->n = ++n;
	}
	if (strcmp(path, "(materials)") && !(m->source_path = strdup(path))) {
		st = umb_err_set(err, UMB_ERR_NOMEM, "%s: out of memory", path);
		goto done;
	}
	m->index_ = index_new(m);
	*out = m;
	m = NULL;
	st = UMB_OK;
done:
	umb_materials_free(m);
	g_free(clean);
	g_strfreev(groups);
	g_key_file_free(kf);
	g_hash_table_destroy(l.at);
	return st;
}

enum umb_status umb_materials_load(const char *path, struct umb_materials **out,
				   struct umb_err *err)
{
	GError *gerr = NULL;
	char *text = NULL;
	enum umb_status st;

	if (!g_file_get_contents(path, &text, NULL, &gerr)) {
		st = umb_err_set(err, UMB_ERR_IO, "%s: cannot read: %s", path, gerr->message);
		g_error_free(gerr);
		return st;
	}
	st = umb_materials_parse(text, path, out, err);
	g_free(text);
	return st;
}

static int is_glob(const char *name)
{
	return strpbrk(name, "*?") != NULL;
}

long umb_materials_find(const struct umb_materials *mats, const char *material)
{
	long star = -1;
	if (!mats || !material)
		return -1;
	if (mats->index_) {
		const struct mat_index *x = mats->index_;
		gpointer v = g_hash_table_lookup(x->exact, material);
		if (v)
			return (long)GPOINTER_TO_SIZE(v) - 1;
		for (size_t k = 0; k < x->n_globs; k++)
			if (g_pattern_match_simple(mats->names[x->globs[k]], material))
				return (long)x->globs[k];
		return x->star;
	}
	for (size_t i = 0; i < mats->n; i++)
		if (!is_glob(mats->names[i]) && !strcmp(mats->names[i], material))
			return (long)i;
	for (size_t i = 0; i < mats->n; i++) {
		if (!strcmp(mats->names[i], "*")) {
			if (star < 0)
				star = (long)i;
			continue;
		}
		if (is_glob(mats->names[i]) && g_pattern_match_simple(mats->names[i], material))
			return (long)i;
	}
	return star;
}

size_t umb_materials_assign(const struct umb_materials *mats, const struct umb_mesh *mesh,
			    struct umb_surface *surf_out, uint8_t *matched_out)
{
	size_t unmatched = 0;
	long *per_mat = malloc((mesh->n_materials ? mesh->n_materials : 1) * sizeof(long));
	struct umb_surface def;

	umb_surface_default(&def);
	for (size_t i = 0; per_mat && i < mesh->n_materials; i++)
		per_mat[i] = umb_materials_find(mats, mesh->material_names[i]);
	for (size_t k = 0; k < mesh->n_facets; k++) {
		uint32_t mi = mesh->facet_material[k];
		long gi = per_mat && mi < mesh->n_materials ? per_mat[mi] : -1;
		if (gi >= 0) {
			surf_out[k] = mats->props[gi];
		} else {
			surf_out[k] = mats ? mats->fallback : def;
			unmatched++;
		}
		if (matched_out)
			matched_out[k] = gi >= 0;
	}
	free(per_mat);
	return unmatched;
}
