/* umbra sim: the environment of a validated scenario (atmosphere, winds,
 * magnetic field, albedo and Earth infrared), as providers for lib/rt/sim.c. */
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

/* ---- environment providers ------------------------------------------------ */

/* JB2008 at the point: indices from the SET files (range checked before the run)
 * or the scenario's fixed values; above the model's top, vacuum for drag. */
static int jb2008_rho(const struct sim_atmos *a, const struct umb_sim_atmos_in *in, double *rho)
{
	double alt_km = in->alt_m / 1000.0, mjd = a->mjd_utc0 + in->t_s / 86400.0;
	if (alt_km > UMB_JB2008_ALT_MAX_KM) {
		*rho = 0;
		return 0;
	}
	struct umb_jb2008_indices ix = a->jb_fixed;
	struct umb_jb2008_point p;
	struct umb_jb2008_out o;
	if (a->jb_sol && umb_jb2008_indices_at(a->jb_sol, a->jb_dtc, mjd, &ix, NULL))
		return 1;
	if (umb_jb2008_point_from_vectors(mjd, in->r_sun_i, in->r_i, in->lat_rad, alt_km, &p, NULL)
	    || umb_jb2008_eval(&p, &ix, &o, NULL))
		return 1;
	*rho = o.rho_kg_m3;
	return 0;
}

/* NRLMSISE-00 at the point: the GTD7D effective density (anomalous O
 * included, as NRL recommends for drag), the temperature at the altitude and
 * the mean molecular mass rho / n of the same species (anomalous O counted
 * in n as in rho). */
static int msis_gas(const struct sim_atmos *a, const struct umb_sim_atmos_in *in, struct umb_sim_gas *g)
{
	struct umb_nrlmsise_input mi;
	struct umb_nrlmsise_output mo;
	double mjd = a->mjd_utc0 + in->t_s / 86400.0, fd, jan1;
	int y, mo_, d;
	memset(&mi, 0, sizeof mi);
	/* day of year and UT of the current UTC date (leap years included) */
	if (umb_mjd_to_cal(mjd, &y, &mo_, &d, &fd, NULL) || umb_mjd_from_cal(y, 1, 1, &jan1, NULL))
		return 1;
	mi.doy = (int)(floor(mjd) - jan1) + 1;
	mi.ut_s = fd * 86400.0;
	mi.alt_km = in->alt_m / 1000.0;
	mi.lat_deg = in->lat_rad / DEG;
	mi.lon_deg = in->lon_rad / DEG;
	mi.lst_h = umb_nrlmsise_lst_h(mi.ut_s, mi.lon_deg);
	if (a->sw) {
		struct umb_sw_msis sw;
		if (umb_sw_msis_inputs(a->sw, a->mjd_utc0 + in->t_s / 86400.0, &sw, NULL))
			return 1;
		mi.f107 = sw.f107;
		mi.f107a = sw.f107a;
		mi.ap = sw.ap;
		memcpy(mi.ap_array, sw.ap_array, sizeof mi.ap_array);
	} else {
		mi.f107 = a->f107;
		mi.f107a = a->f107a;
		mi.ap = a->ap;
	}
	if (mi.alt_km > UMB_NRLMSISE_ALT_EXTRAP_KM) {
		/* far above the model: vacuum for drag purposes (the placeholder gas
		 * keeps the speed ratio finite) */
		g->rho_kg_m3 = 0;
		g->temp_K = UMB_SIM_GAS_DEFAULT_TEMP_K;
		g->mean_mass_kg = UMB_SIM_GAS_DEFAULT_MASS_KG;
		return 0;
	}
	if (umb_nrlmsise_eval(&a->msis, &mi, &mo, NULL))
		return 1;
	double n = mo.n_he_m3 + mo.n_o_m3 + mo.n_n2_m3 + mo.n_o2_m3 + mo.n_ar_m3 + mo.n_h_m3 +
		   mo.n_n_m3 + mo.n_anom_o_m3;
	g->rho_kg_m3 = mo.rho_eff_kg_m3;
	g->temp_K = mo.t_K;
	g->mean_mass_kg = n > 0 ? mo.rho_eff_kg_m3 / n : UMB_SIM_GAS_DEFAULT_MASS_KG;
	return 0;
}

static int gas_cb(void *ctx, const struct umb_sim_atmos_in *in, struct umb_sim_gas *g)
{
	return msis_gas(ctx, in, g);
}

static int density_cb(void *ctx, const struct umb_sim_atmos_in *in, double *rho)
{
	struct sim_atmos *a = ctx;
	if (a->model == 1) {
		int flags = 0;
		/* M&G use true-of-date axes; GCRF differs by precession (< 0.5 deg
		 * for this century), negligible for the bulge's right ascension */
		return umb_harris_priester_density(in->r_sun_i, in->r_i, a->hp_n, rho, &flags, NULL) != UMB_OK;
	}
	/* auto: NRLMSISE-00 below 115 km, JB2008 above 125 km, blended in ln rho
	 * between (umb_jb2008_auto_blend) */
	double w = a->model == 4 ? umb_jb2008_auto_weight(in->alt_m / 1000.0) : 0.0;
	if (a->model == 3 || (a->model == 4 && w >= 1.0))
		return jb2008_rho(a, in, rho);
	if (a->model == 2 || a->model == 4) {
		struct umb_sim_gas g;
		double rho_jb;
		if (msis_gas(a, in, &g))
			return 1;
		*rho = g.rho_kg_m3;
		if (w > 0.0) {
			if (jb2008_rho(a, in, &rho_jb))
				return 1;
			*rho = umb_jb2008_auto_blend(in->alt_m / 1000.0, g.rho_kg_m3, rho_jb);
		}
		return 0;
	}
	*rho = 0;
	return 0;
}

/* [environment] jb2008_* keys: the SET index files, or the fixed indices. */
static enum umb_status build_jb2008(const struct scenario *sc, struct sim_atmos *a, struct umb_err *err)
{
	double v[8];
	enum umb_status st = UMB_OK;
	scenario_doubles(sc, "environment", "", "jb2008_indices_sfu", v, 8);
	a->jb_fixed = (struct umb_jb2008_indices){ v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7],
						   scenario_double(sc, "environment", "", "jb2008_dtc_K") };
	char *sol = scenario_path(sc, "environment", "", "jb2008_solfsmy");
	char *dtc = scenario_path(sc, "environment", "", "jb2008_dtcfile");
	if (dtc && !sol) {
		st = umb_err_set(err, UMB_ERR_INVALID, "%s: [environment] jb2008_dtcfile needs jb2008_solfsmy",
				 sc->path);
	} else if (sol) {
		if ((st = umb_jb2008_sol_load(sol, &a->jb_sol, err)))
			umb_err_prefix(err, "%s: [environment] jb2008_solfsmy: ", sc->path);
		else if (dtc && (st = umb_jb2008_dtc_load(dtc, &a->jb_dtc, err)))
			umb_err_prefix(err, "%s: [environment] jb2008_dtcfile: ", sc->path);
	}
	g_free(sol);
	g_free(dtc);
	return st;
}

/* T89c or T96_01 field (nT, Earth-fixed) added to b_e.  The simulator passes
 * the decimal year sim->decimal_year + t / (365.25 d): the inverse gives the
 * elapsed time (to ~1e-5 s).  T89: Kp from the space-weather file's 3-hourly
 * ap of that time, else the scenario's t89_kp; T96: the scenario's t96_*
 * inputs. */
static int add_external(struct sim_field *f, double year, const double r_e[3], double b_e[3])
{
	double t_s = (year - f->year0) * 365.25 * UMB_DAY_S, kp = f->kp, dcm_ge[3][3], tilt;
	struct umb_time t = f->epoch;
	int iopt = 0;
	if (umb_time_add_seconds(&t, t_s, NULL))
		return 1;
	if (f->external == 1 && f->sw) {
		double mjd = t.utc[0] - UMB_MJD_OFFSET + t.utc[1];
		struct umb_sw_day d;
		int day = (int)floor(mjd), slot = (int)floor((mjd - day) * 8.0);
		if (umb_sw_get_day(f->sw, day, &d, NULL) ||
		    umb_tsy_kp_from_ap(d.ap3[slot < 0 ? 0 : slot > 7 ? 7 : slot], &kp, NULL))
			return 1;
	}
	if (fabs(t_s - f->rc2i_t_s) >= f->c2i_interval_s) {
		umb_frames_c2i(&t, f->rc2i);
		f->rc2i_t_s = t_s;
	}
	if ((f->external == 1 && umb_t89_iopt_from_kp(kp, &iopt, NULL)) ||
	    umb_gsm_dcm_at(f->igrf, year, &t, f->rc2i, &f->eop, dcm_ge, &tilt, NULL))
		return 1;
	double r_gsm[3], b_gsm[3];
	for (int i = 0; i < 3; i++)
		r_gsm[i] = (dcm_ge[i][0] * r_e[0] + dcm_ge[i][1] * r_e[1] + dcm_ge[i][2] * r_e[2]) /
			   (UMB_TSY_RE_KM * 1e3);
	if (f->external == 2 ? umb_t96_field(&f->t96, tilt, r_gsm, b_gsm, NULL)
			     : umb_t89_field(iopt, tilt, r_gsm, b_gsm, NULL))
		return 1;
	for (int i = 0; i < 3; i++) /* b_e += dcm_ge^T b_gsm */
		b_e[i] += dcm_ge[0][i] * b_gsm[0] + dcm_ge[1][i] * b_gsm[1] + dcm_ge[2][i] * b_gsm[2];
	return 0;
}

static int field_cb(void *ctx, double year, const double r_e[3], double b_e_T[3])
{
	struct sim_field *f = ctx;
	double b[3], axis[3];
	int extrap = 0;
	enum umb_status st = f->model == 1 ? umb_igrf_ecef(f->igrf, year, r_e, f->igrf->nmax, b, &extrap, NULL)
					   : umb_igrf_dipole(f->igrf, year, r_e, b, axis, NULL);
	if (st)
		return 1;
	if (f->external && add_external(f, year, r_e, b))
		return 1;
	umb_v3_scale(b_e_T, b, 1e-9);
	return 0;
}

/* data/<rel> of the installed data (tool_data_dir: share/umbra or UMBRA_DATA_DIR). */
char *sim_default_data_path(const char *rel)
{
	char *r = g_build_filename("data", rel, NULL);
	char *p = tool_data_path(r);
	g_free(r);
	return p;
}

/* winds = hwm14: HWM14 at the step's UTC day of year and time of day; DWM07's
 * 3-hour ap from the space-weather file (coverage checked before the run),
 * else the scenario's ap. */
/* The step's UTC day of year, time of day and MJD day from the epoch's (the
 * calendar only when the run has left the epoch's year). */
static int wind_step_day(const struct sim_wind *w, const struct umb_sim_atmos_in *in, int *doy_out,
			 double *sec_out, int *mjd_day_out)
{
	double s = w->sec0 + in->t_s, days = floor(s / UMB_DAY_S), sec = s - days * UMB_DAY_S;
	int doy = w->doy0 + (int)days, mjd_day = w->mjd_day0 + (int)days;
	if (doy < 1 || doy > w->year_days) { /* another year: the calendar */
		struct umb_time t = *in->epoch;
		double mjd;
		if (umb_time_add_seconds(&t, in->t_s, NULL) || umb_time_doy(&t, &doy, &sec, NULL))
			return 1;
		mjd = t.utc[0] - UMB_MJD_OFFSET + t.utc[1];
		mjd_day = (int)floor(mjd);
	}
	*doy_out = doy;
	*sec_out = sec;
	*mjd_day_out = mjd_day;
	return 0;
}

static int wind_cb(void *ctx, const struct umb_sim_atmos_in *in, double ne[2])
{
	const struct sim_wind *w = ctx;
	double sec, ap = w->ap;
	int doy, mjd_day;
	if (wind_step_day(w, in, &doy, &sec, &mjd_day))
		return 1;
	if (w->sw) {
		struct umb_sw_day d;
		int slot = (int)floor(sec / (UMB_DAY_S / 8));
		if (umb_sw_get_day(w->sw, mjd_day, &d, NULL))
			return 1;
		ap = d.ap3[slot < 0 ? 0 : slot > 7 ? 7 : slot];
	}
	struct umb_hwm14_wind o;
	if (umb_hwm14_eval(w->hwm14, doy, sec, in->alt_m / 1000.0, in->lat_rad / DEG, in->lon_rad / DEG, ap,
			   &o, NULL))
		return 1;
	ne[0] = o.meridional_m_s;
	ne[1] = o.zonal_m_s;
	return 0;
}

/* winds = hwm93: HWM93 at the step's UTC day of year, time of day and
 * geodetic point, local solar time = UT + lon/15; F10.7 (previous day),
 * its 81-day mean and the daily Ap as the atmosphere's: the space-weather
 * file's at the step, else the scenario's f107_sfu, f107a_sfu, ap.  Above
 * the model's altitude limit the wind is the limit's (the exospheric wind). */
static int wind93_cb(void *ctx, const struct umb_sim_atmos_in *in, double ne[2])
{
	const struct sim_wind *w = ctx;
	const struct sim_atmos *a = w->atmos;
	int doy, mjd_day;
	double sec;
	if (wind_step_day(w, in, &doy, &sec, &mjd_day))
		return 1;
	double f107 = a->f107, f107a = a->f107a, ap = a->ap;
	if (a->sw) {
		struct umb_sw_msis sw;
		if (umb_sw_msis_inputs(a->sw, a->mjd_utc0 + in->t_s / 86400.0, &sw, NULL))
			return 1;
		f107 = sw.f107;
		f107a = sw.f107a;
		ap = sw.ap;
	}
	double alt = fmin(fmax(in->alt_m / 1000.0, 0.0), UMB_HWM93_ALT_MAX_KM), lon = in->lon_rad / DEG;
	struct umb_hwm93_in hi = { doy, sec, alt, in->lat_rad / DEG, lon, sec / 3600.0 + lon / 15.0, f107a, f107, ap };
	if (umb_hwm93_check(&hi, NULL))
		return 1;
	struct umb_hwm93_out o;
	umb_hwm93_wind(w->hwm93, &hi, &o);
	ne[0] = o.meridional_m_s;
	ne[1] = o.zonal_m_s;
	return 0;
}

/* The epoch's day of year, time of day, year length and MJD day for wind_step_day. */
static enum umb_status wind_epoch_day(struct sim_run *run, struct umb_err *err)
{
	struct umb_utc_cal cal;
	double jan1, next;
	enum umb_status st;
	if ((st = umb_time_doy(&run->field.epoch, &run->wind.doy0, &run->wind.sec0, err)) ||
	    (st = umb_time_to_utc(&run->field.epoch, &cal, err)) ||
	    (st = umb_mjd_from_cal(cal.year, 1, 1, &jan1, err)) ||
	    (st = umb_mjd_from_cal(cal.year + 1, 1, 1, &next, err)))
		return st;
	run->wind.year_days = (int)lround(next - jan1);
	run->wind.mjd_day0 = (int)lround(jan1) + run->wind.doy0 - 1;
	return UMB_OK;
}

static enum umb_status build_winds(const struct scenario *sc, struct sim_run *run, struct umb_err *err)
{
	char *s = scenario_string(sc, "environment", "", "winds");
	int hwm14 = !strcmp(s, "hwm14"), hwm93 = !strcmp(s, "hwm93");
	g_free(s);
	if (hwm93) {
		char *p = sim_default_data_path("atmosphere/hwm/hwm93_coefficients.txt");
		enum umb_status st = umb_hwm93_load(p, &run->wind.hwm93, err);
		g_free(p);
		if (st) {
			umb_err_prefix(err, "%s: [environment] winds = hwm93: ", sc->path);
			return st;
		}
		run->wind.atmos = &run->atmos;
		if ((st = wind_epoch_day(run, err)))
			return st;
		run->env.wind = wind93_cb;
		run->env.wind_ctx = &run->wind;
		return UMB_OK;
	}
	if (!hwm14)
		return UMB_OK;
	char *q = sim_default_data_path("atmosphere/hwm/hwm123114.bin");
	char *w = sim_default_data_path("atmosphere/hwm/dwm07b104i.dat");
	char *g = sim_default_data_path("atmosphere/hwm/gd2qd.dat");
	enum umb_status st = umb_hwm14_new(q, w, g, &run->wind.hwm14, err);
	g_free(q);
	g_free(w);
	g_free(g);
	if (st) {
		umb_err_prefix(err, "%s: [environment] winds = hwm14: ", sc->path);
		return st;
	}
	run->wind.ap = scenario_double(sc, "environment", "", "ap");
	if ((st = wind_epoch_day(run, err)))
		return st;
	run->wind.sw = run->atmos.sw ? run->atmos.sw : run->field.sw;
	char *path = scenario_path(sc, "environment", "", "space_weather");
	if (path && !run->wind.sw) {
		st = umb_sw_load(path, &run->wind.sw_own, err);
		run->wind.sw = run->wind.sw_own;
	}
	g_free(path);
	if (st)
		return st;
	if (run->wind.sw) { /* DWM07's ap from the 3-hourly values: the whole run inside the daily data */
		double first, daily_end, end, mjd0 = run->atmos.mjd_utc0;
		double mjd1 = mjd0 + scenario_double(sc, "simulation", "", "duration_s") / UMB_DAY_S;
		umb_sw_coverage(run->wind.sw, &first, &daily_end, &end);
		if (mjd0 < first || mjd1 >= daily_end)
			return umb_err_set(err, UMB_ERR_RANGE,
					   "%s: [environment] space_weather: winds = hwm14 takes ap from the file's 3-hourly "
					   "values, which cover MJD %.0f to %.0f; the run spans MJD %.3f to %.3f (set ap and "
					   "no file, or a newer file)", sc->path, first, daily_end, mjd0, mjd1);
	}
	run->env.wind = wind_cb;
	run->env.wind_ctx = &run->wind;
	return UMB_OK;
}

/* A data file: the scenario's value, or the default data file. */
static char *data_path(const struct scenario *sc, const char *group, const char *key, const char *rel)
{
	char *p = scenario_path(sc, group, "", key);
	return p ? p : sim_default_data_path(rel);
}

enum umb_status sim_build_env(const struct scenario *sc, struct sim_run *run, struct umb_err *err)
{
	struct umb_sim_env *env = &run->env;
	char *s, *path;
	double eop[3];
	enum umb_status st = UMB_OK;

	env->gm_m3_s2 = UMB_GM_EARTH;
	s = scenario_string(sc, "environment", "", "gravity_model");
	path = s && !strcmp(s, "simple6") ? NULL : scenario_path(sc, "environment", "", "gravity_model");
	if (s && !strcmp(s, "simple6")) {
		umb_gravity_zonal_egm2008(&run->gravity_zonal);
		env->gravity_zonal = &run->gravity_zonal;
		env->gm_m3_s2 = run->gravity_zonal.gm_m3_s2;
	}
	g_free(s);
	if (path) {
		struct umb_gravity_load_opts o = { scenario_double(sc, "environment", "", "gravity_gm_m3_s2"),
						   scenario_double(sc, "environment", "", "gravity_radius_m"), 0 };
		st = umb_gravity_model_load(path, &o, &run->gravity, err);
		g_free(path);
		if (st)
			return st;
		env->gravity = run->gravity;
		env->gravity_degree = scenario_int(sc, "environment", "", "gravity_degree");
		env->gravity_order = scenario_int(sc, "environment", "", "gravity_order");
		if (env->gravity_degree > run->gravity->nmax)
			return umb_err_set(err, UMB_ERR_INVALID, "%s: [environment] gravity_degree = %d: the model has degree %d",
					   sc->path, env->gravity_degree, run->gravity->nmax);
		if (env->gravity_order > env->gravity_degree)
			return umb_err_set(err, UMB_ERR_INVALID, "%s: [environment] gravity_order = %d exceeds gravity_degree %d",
					   sc->path, env->gravity_order, env->gravity_degree);
		s = scenario_string(sc, "environment", "", "gravity_method");
		env->gravity_method = !strcmp(s, "legendre") ? UMB_GRAVITY_LEGENDRE : UMB_GRAVITY_PINES;
		g_free(s);
	}

	s = scenario_string(sc, "environment", "", "atmosphere");
	run->atmos.model = !strcmp(s, "harris-priester") ? 1 : !strcmp(s, "nrlmsise00") ? 2 :
			   !strcmp(s, "jb2008") ? 3 : !strcmp(s, "auto") ? 4 : 0;
	g_free(s);
	umb_nrlmsise_init(&run->atmos.msis);
	run->atmos.f107 = scenario_double(sc, "environment", "", "f107_sfu");
	run->atmos.f107a = scenario_double(sc, "environment", "", "f107a_sfu");
	run->atmos.ap = scenario_double(sc, "environment", "", "ap");
	run->atmos.hp_n = scenario_int(sc, "environment", "", "harris_priester_n");
	path = scenario_path(sc, "environment", "", "space_weather");
	if (path && (run->atmos.model == 2 || run->atmos.model == 4)) {
		st = umb_sw_load(path, &run->atmos.sw, err);
		if (!st) /* switch 9 = -1: use the 7-element Ap history */
			st = umb_nrlmsise_set_switch(&run->atmos.msis, 9, -1, err);
	}
	g_free(path);
	if (st)
		return st;
	if (run->atmos.model >= 3 && (st = build_jb2008(sc, &run->atmos, err)))
		return st;
	if (run->atmos.model) {
		env->density = density_cb;
		env->density_ctx = &run->atmos;
		/* temperature and mean molecular mass for the speed ratio: from
		 * NRLMSISE-00; Harris-Priester, JB2008 and auto use the placeholder
		 * gas (sim.h) */
		if (run->atmos.model == 2) {
			env->gas = gas_cb;
			env->gas_ctx = &run->atmos;
		}
	}

	s = scenario_string(sc, "environment", "", "magnetic");
	run->field.model = !strncmp(s, "igrf", 4) ? 1 : !strncmp(s, "dipole", 6) ? 2 : 0;
	run->field.external = strstr(s, "+t89") ? 1 : strstr(s, "+t96") ? 2 : 0;
	g_free(s);
	if (run->field.model) {
		path = data_path(sc, "environment", "igrf_model", "magnetic/igrf14coeffs.txt");
		st = umb_igrf_load(path, &run->field.igrf, err);
		g_free(path);
		if (st)
			return st;
		env->field = field_cb;
		env->field_ctx = &run->field;
	}
	if (run->field.external) {
		run->field.kp = scenario_double(sc, "environment", "", "t89_kp");
		run->field.t96.pdyn_nPa = scenario_double(sc, "environment", "", "t96_pdyn_nPa");
		run->field.t96.dst_nT = scenario_double(sc, "environment", "", "t96_dst_nT");
		run->field.t96.by_imf_nT = scenario_double(sc, "environment", "", "t96_by_nT");
		run->field.t96.bz_imf_nT = scenario_double(sc, "environment", "", "t96_bz_nT");
		run->field.c2i_interval_s = scenario_double(sc, "environment", "", "c2i_interval_s");
		run->field.rc2i_t_s = -INFINITY;
		scenario_doubles(sc, "environment", "", "eop", eop, 3);
		run->field.eop.xp_rad = eop[1] * UMB_ARCSEC_RAD;
		run->field.eop.yp_rad = eop[2] * UMB_ARCSEC_RAD;
		if ((st = umb_time_decimal_year(&run->field.epoch, &run->field.year0, err)))
			return st;
		path = scenario_path(sc, "environment", "", "space_weather");
		if (path && !run->atmos.sw && run->field.external == 1)
			st = umb_sw_load(path, &run->field.sw_own, err);
		g_free(path);
		if (st)
			return st;
		run->field.sw = run->atmos.sw ? run->atmos.sw : run->field.sw_own;
		if (run->field.external == 1 && run->field.sw) {
			/* Kp from the 3-hourly ap: the whole run inside the daily data */
			double first, daily_end, end, mjd0 = run->atmos.mjd_utc0;
			double mjd1 = mjd0 + scenario_double(sc, "simulation", "", "duration_s") / UMB_DAY_S;
			umb_sw_coverage(run->field.sw, &first, &daily_end, &end);
			if (mjd0 < first || mjd1 >= daily_end)
				return umb_err_set(err, UMB_ERR_RANGE,
						   "%s: [environment] space_weather: T89 takes Kp from the file's 3-hourly ap, "
						   "which cover MJD %.0f to %.0f; the run spans MJD %.3f to %.3f (set t89_kp "
						   "and no file, or a newer file)", sc->path, first, daily_end, mjd0, mjd1);
		}
	}
	if ((st = build_winds(sc, run, err)))
		return st;
	path = scenario_path(sc, "environment", "", "albedo");
	if (path) {
		/* a D-SPOSE monthly file: the albedo block of the epoch's month */
		st = umb_dspose_file_is(path)
			     ? umb_dspose_load(path, UMB_DSPOSE_ALBEDO, umb_dspose_month_of_mjd(run->atmos.mjd_utc0),
					       &run->albedo, err)
			     : umb_albedo_load(path, &run->albedo, err);
		g_free(path);
		if (st) {
			umb_err_prefix(err, "%s: [environment] albedo: ", sc->path);
			return st;
		}
		env->albedo = run->albedo;
	}
	s = scenario_string(sc, "environment", "", "earth_ir");
	path = scenario_path(sc, "environment", "", "earth_ir_file");
	if ((strcmp(s, "dspose") == 0) != (path != NULL)) {
		st = umb_err_set(err, UMB_ERR_INVALID, "%s: [environment] %s", sc->path,
				 path ? "earth_ir_file needs earth_ir = dspose" : "earth_ir = dspose needs earth_ir_file "
				 "(a D-SPOSE monthly albedo/emissivity grid file)");
		g_free(s);
		g_free(path);
		return st;
	}
	if (path) {
		/* the D-SPOSE infrared emissivity block of the epoch's month */
		st = umb_dspose_load(path, UMB_DSPOSE_IR, umb_dspose_month_of_mjd(run->atmos.mjd_utc0),
				     &run->earth_ir, err);
		g_free(path);
		if (st) {
			umb_err_prefix(err, "%s: [environment] earth_ir_file: ", sc->path);
			g_free(s);
			return st;
		}
		env->earth_ir = run->earth_ir;
	} else if (!strcmp(s, "knocke")) {
		/* Knocke's zonal emissivity at the epoch (the seasonal term moves by
		 * 1.7e-4 a day: a run of days may keep it) on a 5-degree map */
		st = umb_earth_ir_knocke_map(36, 72, run->atmos.mjd_utc0 + 2400000.5, &run->earth_ir, err);
		if (st) {
			g_free(s);
			return st;
		}
		env->earth_ir = run->earth_ir;
	}
	g_free(s);
	env->moon_shadow = scenario_bool(sc, "environment", "", "moon_shadow");
	scenario_doubles(sc, "environment", "", "eop", eop, 3);
	env->eop.xp_rad = eop[1] * UMB_ARCSEC_RAD;
	env->eop.yp_rad = eop[2] * UMB_ARCSEC_RAD;
	env->c2i_interval_s = scenario_double(sc, "environment", "", "c2i_interval_s");
	env->ephem_interval_s = scenario_double(sc, "environment", "", "ephem_interval_s");
	s = scenario_string(sc, "environment", "", "table_interp");
	env->table_interp = !strcmp(s, "bicubic") ? UMB_INTERP_BICUBIC : UMB_INTERP_BILINEAR;
	g_free(s);
	return UMB_OK;
}
