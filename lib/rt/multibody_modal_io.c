/* Modal data files of flexible appendages (format: docs/modal-data.md):
 * text, C-locale numbers, '#' comments, one record per line:
 *   umbra-modal 1
 *   mass_kg M
 *   com_m X Y Z
 *   inertia_kgm2 IXX IYY IZZ IXY IXZ IYZ      (about the centre of mass)
 *   mode FREQ_HZ ZETA PRX PRY PRZ PTX PTY PTZ  (one per mode, 1..16)
 *   point NAME X Y Z                          (named output point, optional)
 *   shape NAME MODE RX RY RZ DX DY DZ         (its shape per unit modal coordinate)
 * body frame with its origin at the interface point; P about the origin,
 * unit modal masses (kg^0.5 m, kg^0.5), as a finite-element modal
 * analysis of the appendage clamped at its interface exports them. */
#include "umbra/multibody.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "umbra/cnum.h"

/* Read up to max numbers after the keyword; returns the count, -1 on a
 * token that is not a finite number. */
static int numbers(const char *s, double *out, int max)
{
	int n = 0;
	for (;;) {
		char *end;
		while (*s == ' ' || *s == '\t')
			s++;
		if (!*s || *s == '#' || *s == '\n' || *s == '\r')
			return n;
		double v = umb_strtod_c(s, &end);
		if (end == s || !isfinite(v) || (*end && *end != ' ' && *end != '\t' && *end != '\n' &&
						 *end != '\r' && *end != '#'))
			return -1;
		if (n < max)
			out[n] = v;
		n++;
		s = end;
	}
}

/* The name token after s's blanks (letters, digits, '_', '-') into name:
 * the characters consumed, 0 if there is none, -1 if too long or with
 * another character. */
static int name_token(const char *s, char name[UMB_MB_POINT_NAME_LEN])
{
	int k = 0, len = 0;
	while (s[k] == ' ' || s[k] == '\t')
		k++;
	for (; s[k] && s[k] != ' ' && s[k] != '\t' && s[k] != '\n' && s[k] != '\r' && s[k] != '#'; k++, len++) {
		char c = s[k];
		if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-') ||
		    len >= UMB_MB_POINT_NAME_LEN - 1)
			return -1;
		name[len] = c;
	}
	name[len] = 0;
	return len ? k : 0;
}

enum umb_status umb_mb_modal_read(const char *path, struct umb_mb_body_def *d, struct umb_err *err)
{
	return umb_mb_modal_read_points(path, d, NULL, err);
}

enum umb_status umb_mb_modal_read_points(const char *path, struct umb_mb_body_def *d, struct umb_mb_points *pts,
					 struct umb_err *err)
{
	struct umb_mb_body_def t = *d;
	struct umb_mb_points p;
	unsigned char have_shape[UMB_MB_MAX_POINTS][UMB_MB_MAX_MODES] = { { 0 } };
	char line[1024];
	int lineno = 0, have_mass = 0, have_magic = 0;
	enum umb_status st = UMB_OK;
	FILE *f = fopen(path, "r");

	if (!f)
		return umb_err_set(err, UMB_ERR_IO, "%s: cannot open (%s)", path, strerror(errno));
	memset(&p, 0, sizeof p);
	t.type = UMB_MB_MODAL;
	t.n_modes = 0;
	memset(t.com_c, 0, sizeof t.com_c);
	memset(t.inertia_c, 0, sizeof t.inertia_c);
	while (fgets(line, sizeof line, f)) {
		char key[32];
		double v[16];
		int n, k = 0;
		lineno++;
		if (!strchr(line, '\n') && !feof(f)) {
			st = umb_err_set(err, UMB_ERR_PARSE, "%s:%d: line longer than %zu characters", path, lineno,
					 sizeof line - 2);
			goto out;
		}
		while (line[k] == ' ' || line[k] == '\t')
			k++;
		if (!line[k] || line[k] == '#' || line[k] == '\n' || line[k] == '\r')
			continue;
		n = 0;
		while (line[k + n] && line[k + n] != ' ' && line[k + n] != '\t' && line[k + n] != '\n' &&
		       line[k + n] != '\r' && n < (int)sizeof key - 1) {
			key[n] = line[k + n];
			n++;
		}
		key[n] = 0;
		char pname[UMB_MB_POINT_NAME_LEN] = "";
		if (have_magic && (!strcmp(key, "point") || !strcmp(key, "shape"))) {
			int len = name_token(line + k + n, pname);
			if (len <= 0) {
				st = umb_err_set(err, UMB_ERR_PARSE, "%s:%d: %s needs a point name (letters, digits, '_', '-'; "
						 "at most %d characters)", path, lineno, key, UMB_MB_POINT_NAME_LEN - 1);
				goto out;
			}
			n += len;
		}
		n = numbers(line + k + n, v, 16);
		if (n < 0) {
			st = umb_err_set(err, UMB_ERR_PARSE, "%s:%d: %s: a value is not a number", path, lineno, key);
			goto out;
		}
		if (!have_magic) {
			if (strcmp(key, "umbra-modal") || n != 1 || v[0] != 1) {
				st = umb_err_set(err, UMB_ERR_PARSE, "%s:%d: not an umbra modal data file "
						 "(first record must be 'umbra-modal 1')", path, lineno);
				goto out;
			}
			have_magic = 1;
			continue;
		}
#define NEED(cnt) do { if (n != (cnt)) { \
	st = umb_err_set(err, UMB_ERR_PARSE, "%s:%d: %s needs %d numbers (got %d)", path, lineno, key, (cnt), n); \
	goto out; } } while (0)
		if (!strcmp(key, "mass_kg")) {
			NEED(1);
			if (!(v[0] > 0)) {
				st = umb_err_set(err, UMB_ERR_PARSE, "%s:%d: mass_kg must be positive (got %g)", path, lineno, v[0]);
				goto out;
			}
			t.mass_kg = v[0];
			have_mass = 1;
		} else if (!strcmp(key, "com_m")) {
			NEED(3);
			memcpy(t.com_c, v, sizeof t.com_c);
		} else if (!strcmp(key, "inertia_kgm2")) {
			NEED(6);
			t.inertia_c[0][0] = v[0];
			t.inertia_c[1][1] = v[1];
			t.inertia_c[2][2] = v[2];
			t.inertia_c[0][1] = t.inertia_c[1][0] = v[3];
			t.inertia_c[0][2] = t.inertia_c[2][0] = v[4];
			t.inertia_c[1][2] = t.inertia_c[2][1] = v[5];
		} else if (!strcmp(key, "mode")) {
			NEED(8);
			if (t.n_modes >= UMB_MB_MAX_MODES) {
				st = umb_err_set(err, UMB_ERR_PARSE, "%s:%d: more than %d modes", path, lineno, UMB_MB_MAX_MODES);
				goto out;
			}
			if (!(v[0] > 0)) {
				st = umb_err_set(err, UMB_ERR_PARSE, "%s:%d: mode %zu: frequency must be positive (got %g Hz)",
						 path, lineno, t.n_modes + 1, v[0]);
				goto out;
			}
			if (!(v[1] >= 0)) {
				st = umb_err_set(err, UMB_ERR_PARSE, "%s:%d: mode %zu: damping ratio must be >= 0 (got %g)",
						 path, lineno, t.n_modes + 1, v[1]);
				goto out;
			}
			t.freq_rad_s[t.n_modes] = 2 * M_PI * v[0];
			t.zeta[t.n_modes] = v[1];
			memcpy(t.partic[t.n_modes], v + 2, sizeof t.partic[0]);
			t.n_modes++;
		} else if (!strcmp(key, "point")) {
			NEED(3);
			for (size_t i = 0; i < p.n; i++)
				if (!strcmp(p.name[i], pname)) {
					st = umb_err_set(err, UMB_ERR_PARSE, "%s:%d: point %s given twice", path, lineno, pname);
					goto out;
				}
			if (p.n >= UMB_MB_MAX_POINTS) {
				st = umb_err_set(err, UMB_ERR_PARSE, "%s:%d: more than %d points", path, lineno,
						 UMB_MB_MAX_POINTS);
				goto out;
			}
			memcpy(p.name[p.n], pname, sizeof p.name[0]);
			memcpy(p.pos_m[p.n], v, sizeof p.pos_m[0]);
			p.n++;
		} else if (!strcmp(key, "shape")) {
			size_t ip = 0;
			NEED(7);
			while (ip < p.n && strcmp(p.name[ip], pname))
				ip++;
			if (ip == p.n) {
				st = umb_err_set(err, UMB_ERR_PARSE, "%s:%d: shape of point %s before its 'point' record", path,
						 lineno, pname);
				goto out;
			}
			if (!(v[0] >= 1 && v[0] <= UMB_MB_MAX_MODES && v[0] == floor(v[0]))) {
				st = umb_err_set(err, UMB_ERR_PARSE, "%s:%d: shape %s: mode number %g is not 1..%d", path, lineno,
						 pname, v[0], UMB_MB_MAX_MODES);
				goto out;
			}
			size_t km = (size_t)v[0] - 1;
			if (have_shape[ip][km]) {
				st = umb_err_set(err, UMB_ERR_PARSE, "%s:%d: shape %s of mode %zu given twice", path, lineno, pname,
						 km + 1);
				goto out;
			}
			memcpy(p.shape[ip][km], v + 1, sizeof p.shape[0][0]);
			have_shape[ip][km] = 1;
		} else {
			st = umb_err_set(err, UMB_ERR_PARSE, "%s:%d: unknown record '%s' (mass_kg, com_m, inertia_kgm2, mode, "
					 "point, shape)", path, lineno, key);
			goto out;
		}
#undef NEED
	}
	if (ferror(f)) {
		st = umb_err_set(err, UMB_ERR_IO, "%s: read error", path);
		goto out;
	}
	if (!have_magic || !have_mass || t.n_modes == 0) {
		st = umb_err_set(err, UMB_ERR_PARSE, "%s: needs 'umbra-modal 1', mass_kg and at least one mode", path);
		goto out;
	}
	for (size_t i = 0; i < p.n; i++)
		for (size_t km = 0; km < UMB_MB_MAX_MODES; km++)
			if (have_shape[i][km] != (km < t.n_modes)) {
				if (km < t.n_modes)
					st = umb_err_set(err, UMB_ERR_PARSE, "%s: point %s has no shape for mode %zu", path,
							 p.name[i], km + 1);
				else
					st = umb_err_set(err, UMB_ERR_PARSE, "%s: point %s has a shape for mode %zu, the file "
							 "has %zu modes", path, p.name[i], km + 1, t.n_modes);
				goto out;
			}
	*d = t;
	if (pts)
		*pts = p;
out:
	fclose(f);
	return st;
}
