/* umbra analyze OUT.csv --psd CHANNEL[,CHANNEL...] --psd-out PSD.csv: power
 * spectral density of simulator columns by Welch's method (P. D. Welch,
 * IEEE Trans. Audio Electroacoust. 15 (1967) 70-73): segments of
 * --psd-segment-s with 50 % overlap, each with its least-squares line
 * removed and a Hann window, one-sided density (the column's unit squared
 * per Hz: the mean of the squared deviation is the integral over
 * frequency), FFTs by FFTW. */
#include "analyze_psd.h"

#include <math.h>
#include <string.h>

#include <fftw3.h>

#include "umbra/cnum.h"
#include "json.h"
#include "tool.h"
#include "umbra-config.h"

/* Column matches a channel name: equal, or the name followed by '_'. */
static int matches(const char *col, const char *name)
{
	size_t k = strlen(name);
	return !strcmp(col, name) || (!strncmp(col, name, k) && col[k] == '_');
}

/* Local maxima of p[1..n-2] by value, the largest max_peaks, with the
 * frequency refined by a parabola through log p (three bins). */
static size_t peaks(const double *p, size_t n, double df, double *f_out, double *p_out, size_t max_peaks)
{
	size_t m = 0;
	for (size_t k = 1; k + 1 < n; k++) {
		if (!(p[k] > p[k - 1] && p[k] >= p[k + 1]) || !(p[k - 1] > 0 && p[k + 1] > 0))
			continue;
		double a = log(p[k - 1]), b = log(p[k]), c = log(p[k + 1]), den = a - 2 * b + c;
		double d = den < 0 ? 0.5 * (a - c) / den : 0.0, f = ((double)k + d) * df;
		/* insert by value, keep the largest */
		size_t at = m;
		while (at > 0 && p_out[at - 1] < p[k])
			at--;
		if (at >= max_peaks)
			continue;
		if (m < max_peaks)
			m++;
		memmove(f_out + at + 1, f_out + at, (m - 1 - at) * sizeof *f_out);
		memmove(p_out + at + 1, p_out + at, (m - 1 - at) * sizeof *p_out);
		f_out[at] = f;
		p_out[at] = p[k];
	}
	return m;
}

int analyze_psd(const struct csv *c, const char *path, const char *channels, double segment_s,
		const char *out_path, int as_json, const char *cmd)
{
	const double *v = (const double *)(void *)c->v->data;
	char **names = g_strsplit(channels, ",", -1);
	int cols[64], nc = 0, tcol = -1, rc = -1;
	size_t N, hop, nseg, nf;
	double dt, fs, U = 0;
	double *win = NULL, *seg = NULL, *psd = NULL;
	fftw_complex *spec = NULL;
	fftw_plan plan = NULL;
	GString *s = NULL;
	struct umb_err err = { 0 };

	for (int i = 0; i < c->ncols; i++)
		if (!strcmp(c->cols[i], "time_s"))
			tcol = i;
	if (tcol < 0) {
		tool_fail(cmd, "%s: no time_s column", path);
		goto out;
	}
	for (int k = 0; names[k]; k++) {
		int found = 0;
		g_strstrip(names[k]);
		for (int i = 0; i < c->ncols; i++)
			if (i != tcol && matches(c->cols[i], names[k])) {
				if (nc == 64) {
					tool_fail(cmd, "--psd: more than 64 columns");
					goto out;
				}
				cols[nc++] = i;
				found = 1;
			}
		if (!found) {
			tool_fail(cmd, "--psd: %s has no column %s or %s_*", path, names[k], names[k]);
			goto out;
		}
	}
	if (c->rows < 16) {
		tool_fail(cmd, "--psd: %s has %zu rows (at least 16)", path, c->rows);
		goto out;
	}
	dt = (v[(c->rows - 1) * (size_t)c->ncols + tcol] - v[tcol]) / (double)(c->rows - 1);
	for (size_t r = 1; r < c->rows; r++) {
		double d = v[r * (size_t)c->ncols + tcol] - v[(r - 1) * (size_t)c->ncols + tcol];
		if (!(fabs(d - dt) <= 1e-6 * dt)) {
			tool_fail(cmd, "--psd: %s: time_s is not evenly spaced at row %zu (%.9g s after %.9g s): "
				  "write every step ([output] every) without gaps", path, r + 1, d, dt);
			goto out;
		}
	}
	fs = 1.0 / dt;
	N = (size_t)llround(segment_s / dt);
	if (N < 16 || N > c->rows) {
		tool_fail(cmd, "--psd-segment-s %g: %zu samples per segment, the file has %zu (need 16 .. rows)",
			  segment_s, N, c->rows);
		goto out;
	}
	hop = N / 2;
	nseg = (c->rows - N) / hop + 1;
	nf = N / 2 + 1;
	win = fftw_alloc_real(N);
	seg = fftw_alloc_real(N);
	spec = fftw_alloc_complex(nf);
	psd = g_new0(double, nf * (size_t)nc);
	plan = fftw_plan_dft_r2c_1d((int)N, seg, spec, FFTW_ESTIMATE);
	for (size_t i = 0; i < N; i++) {
		win[i] = 0.5 - 0.5 * cos(2 * M_PI * (double)i / (double)N); /* periodic Hann */
		U += win[i] * win[i];
	}
	for (int j = 0; j < nc; j++)
		for (size_t g = 0; g < nseg; g++) {
			/* least-squares line over the segment, removed */
			double sx = 0, sy = 0, sxx = 0, sxy = 0, a, b, den;
			for (size_t i = 0; i < N; i++) {
				double x = (double)i, y = v[(g * hop + i) * (size_t)c->ncols + cols[j]];
				sx += x, sy += y, sxx += x * x, sxy += x * y;
			}
			den = (double)N * sxx - sx * sx;
			b = ((double)N * sxy - sx * sy) / den;
			a = (sy - b * sx) / (double)N;
			for (size_t i = 0; i < N; i++)
				seg[i] = win[i] * (v[(g * hop + i) * (size_t)c->ncols + cols[j]] - a - b * (double)i);
			fftw_execute(plan);
			for (size_t k = 0; k < nf; k++) {
				double p = (spec[k][0] * spec[k][0] + spec[k][1] * spec[k][1]) / (fs * U * (double)nseg);
				psd[(size_t)j * nf + k] += (k == 0 || 2 * k == N) ? p : 2 * p;
			}
		}
	/* the CSV: frequency_Hz, psd_COLUMN... */
	s = g_string_new("");
	g_string_append_printf(s, "# umbra analyze %s\n# PSD (Welch: %zu segments of %zu samples, 50 %% overlap, Hann, "
			       "linear trend removed) of %s; unit: the column's squared per Hz\nfrequency_Hz", UMBRA_VERSION,
			       nseg, N, path);
	for (int j = 0; j < nc; j++)
		g_string_append_printf(s, ",psd_%s", c->cols[cols[j]]);
	g_string_append_c(s, '\n');
	for (size_t k = 0; k < nf; k++) {
		char buf[40];
		umb_snprintf_c(buf, sizeof buf, "%.17g", (double)k * fs / (double)N);
		g_string_append(s, buf);
		for (int j = 0; j < nc; j++) {
			umb_snprintf_c(buf, sizeof buf, ",%.9g", umb_plus_zero(psd[(size_t)j * nf + k]));
			g_string_append(s, buf);
		}
		g_string_append_c(s, '\n');
	}
	if (tool_make_parent(out_path, &err) || tool_write_atomic(out_path, s->str, s->len, &err)) {
		tool_fail_err(cmd, &err);
		goto out;
	}
	/* the largest peaks of each column */
	if (as_json) {
		struct json j;
		json_init(&j, stdout, 1);
		json_begin_object(&j);
		json_kv_string(&j, "file", path);
		json_kv_string(&j, "psd_file", out_path);
		json_kv_int(&j, "segments", (long long)nseg);
		json_kv_int(&j, "segment_samples", (long long)N);
		json_kv_double(&j, "resolution_Hz", fs / (double)N);
		json_key(&j, "columns");
		json_begin_array(&j);
		for (int jc = 0; jc < nc; jc++) {
			double pf[8], pp[8];
			size_t m = peaks(psd + (size_t)jc * nf, nf, fs / (double)N, pf, pp, 8);
			json_begin_object(&j);
			json_kv_string(&j, "column", c->cols[cols[jc]]);
			json_kv_doubles(&j, "peak_frequency_Hz", pf, m);
			json_kv_doubles(&j, "peak_psd", pp, m);
			json_end_object(&j);
		}
		json_end_array(&j);
		json_end_object(&j);
		json_finish(&j);
	} else {
		for (int jc = 0; jc < nc; jc++) {
			double pf[8], pp[8];
			size_t m = peaks(psd + (size_t)jc * nf, nf, fs / (double)N, pf, pp, 8);
			printf("%s: largest peaks", c->cols[cols[jc]]);
			for (size_t k = 0; k < m; k++)
				umb_fprintf_c(stdout, "%s %.4f Hz (%.3g)", k ? "," : "", pf[k], pp[k]);
			printf("\n");
		}
	}
	rc = 0;
out:
	if (plan)
		fftw_destroy_plan(plan);
	fftw_free(win);
	fftw_free(seg);
	fftw_free(spec);
	g_free(psd);
	if (s)
		g_string_free(s, TRUE);
	g_strfreev(names);
	return rc;
}
