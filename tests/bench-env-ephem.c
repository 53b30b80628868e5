/* Benchmark: ns per call of the Sun and Moon series, the eclipse/SRP
 * evaluation, the GCRF -> ITRF transformation (full IAU 2006/2000A, and the
 * per-step part with a cached celestial-to-intermediate matrix), TEME -> GCRF,
 * time construction and Kepler propagation.
 * Prints one line per case: "BENCH|<case>|<ns per call>|ns". */
#include "umbra/eclipse.h"
#include "umbra/ephem.h"
#include "umbra/frames.h"
#include "umbra/orbit.h"
#include "umbra/time.h"
#include "umbra/vecmath.h"

#include <math.h>
#include <stdio.h>
#include <time.h>

static double now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static volatile double sink;

/* Run body(i) in blocks of 100 until 0.3 s have passed; print ns per call. */
#define BENCH(name, ...) do { \
	long n_ = 0; \
	double t0_ = now_s(), t_; \
	do { \
		for (int i = 0; i < 100; i++) { __VA_ARGS__; } \
		n_ += 100; \
		t_ = now_s() - t0_; \
	} while (t_ < 0.3); \
	printf("BENCH|%s|%.0f|ns\n", name, 1e9 * t_ / n_); \
} while (0)

int main(void)
{
	struct umb_time t;
	struct umb_utc_cal cal = { 2024, 3, 20, 12, 0, 0.0 };
	struct umb_eop eop = { -0.14 * UMB_ARCSEC_RAD, 0.33 * UMB_ARCSEC_RAD, 0.0 };
	double r[3], v[3], r2[3], v2[3], sun[3], moon[3], c2i[3][3], m[3][3];
	const double r_i[3] = { 5102508.9579, 6123011.4007, 6378136.9282 };
	const double v_i[3] = { -4743.220157, 790.536497, 5533.755727 };

	if (umb_time_from_utc(&cal, 0.1, &t, NULL))
		return 1;
	umb_sun_pos_gcrf(t.tt[0], t.tt[1], sun, NULL);
	umb_moon_pos_gcrf(t.tt[0], t.tt[1], moon, NULL);

	BENCH("sun position (Meeus 25, GCRF)", {
		umb_sun_pos_gcrf(t.tt[0], t.tt[1] + 1e-4 * i, r, NULL); sink += r[0]; });
	BENCH("moon position (Meeus 47, GCRF)", {
		umb_moon_pos_gcrf(t.tt[0], t.tt[1] + 1e-4 * i, r, NULL); sink += r[0]; });
	BENCH("eclipse + SRP (Earth and Moon)", {
		struct umb_eclipse e;
		double s[3] = { -7e6, 1e5 * i, 0 };
		umb_eclipse_eval(s, sun, moon, &e, NULL); sink += e.lit_fraction; });
	BENCH("eclipse + SRP + Sun + Moon series", {
		struct umb_eclipse e;
		double s[3] = { -7e6, 1e5 * i, 0 };
		umb_sun_pos_gcrf(t.tt[0], t.tt[1] + 1e-6 * i, sun, NULL);
		umb_moon_pos_gcrf(t.tt[0], t.tt[1] + 1e-6 * i, moon, NULL);
		umb_eclipse_eval(s, sun, moon, &e, NULL); sink += e.lit_fraction; });
	BENCH("frames gcrf->itrf r,v (full IAU 2006/2000A)", {
		struct umb_time tt = t;
		tt.tt[1] += 1e-6 * i; tt.ut1[1] += 1e-6 * i;
		umb_frames_gcrf_to_itrf(&tt, &eop, r_i, v_i, r2, v2); sink += r2[0] + v2[0]; });
	umb_frames_c2i(&t, c2i);
	BENCH("frames dcm_ei from cached c2i (ERA + polar motion)", {
		struct umb_time tt = t;
		tt.ut1[1] += 1e-6 * i;
		umb_frames_dcm_ei_from_c2i(c2i, &tt, &eop, m); sink += m[0][0]; });
	BENCH("frames teme->gcrf r,v", {
		struct umb_time tt = t;
		tt.tt[1] += 1e-6 * i; tt.ut1[1] += 1e-6 * i;
		umb_frames_teme_to_gcrf(&tt, &eop, r_i, v_i, r2, v2); sink += r2[0]; });
	BENCH("time from UTC calendar (all scales)", {
		struct umb_time tt;
		struct umb_utc_cal c = cal;
		c.second = 1e-3 * i;
		umb_time_from_utc(&c, 0.1, &tt, NULL); sink += tt.tdb[1]; });
	BENCH("time add seconds", {
		umb_time_add_seconds(&t, 0.1, NULL); sink += t.tt[1]; });
	BENCH("elements->state + kepler propagation (e = 0.1)", {
		struct umb_kep k = { 7.5e6, 0.1, 0.9, 1.0, 2.0, 0.5 };
		umb_orbit_kep_to_rv(UMB_GM_EARTH, &k, r, v, NULL);
		umb_orbit_propagate(UMB_GM_EARTH, r, v, 10.0 * i, r2, v2, NULL); sink += r2[0]; });
	return 0;
}
