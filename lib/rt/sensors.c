/* Sensor models and the deterministic random-number generator. */
#include "umbra/sensors.h"

#include <math.h>
#include <string.h>

#include "umbra/vecmath.h"

static uint64_t splitmix64(uint64_t *x)
{
	uint64_t z = (*x += 0x9e3779b97f4a7c15ull);
	z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
	z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
	return z ^ (z >> 31);
}

void umb_rng_seed(struct umb_rng *rng, uint64_t seed)
{
	for (int i = 0; i < 4; i++)
		rng->s[i] = splitmix64(&seed);
	rng->has_spare = 0;
	rng->spare = 0;
}

static uint64_t rotl(uint64_t x, int k)
{
	return (x << k) | (x >> (64 - k));
}

uint64_t umb_rng_next(struct umb_rng *rng)
{
	uint64_t *s = rng->s;
	uint64_t result = rotl(s[1] * 5, 7) * 9;
	uint64_t t = s[1] << 17;
	s[2] ^= s[0];
	s[3] ^= s[1];
	s[1] ^= s[2];
	s[0] ^= s[3];
	s[2] ^= t;
	s[3] = rotl(s[3], 45);
	return result;
}

double umb_rng_uniform(struct umb_rng *rng)
{
	return (double)(umb_rng_next(rng) >> 11) * 0x1.0p-53;
}

double umb_rng_normal(struct umb_rng *rng)
{
	double u, v, s;
	if (rng->has_spare) {
		rng->has_spare = 0;
		return rng->spare;
	}
	do {
		u = 2.0 * umb_rng_uniform(rng) - 1.0;
		v = 2.0 * umb_rng_uniform(rng) - 1.0;
		s = u * u + v * v;
	} while (s >= 1.0 || s == 0.0);
	s = sqrt(-2.0 * log(s) / s);
	rng->spare = v * s;
	rng->has_spare = 1;
	return u * s;
}

void umb_gyro_init(struct umb_gyro *g)
{
	umb_v3_copy(g->state_bias_rad_s, g->bias_rad_s);
}

void umb_gyro_measure(struct umb_gyro *g, struct umb_rng *rng, const double w_b[3], double dt_s,
		      double w_meas_b[3])
{
	double sq = sqrt(dt_s > 0 ? dt_s : 0);
	for (int i = 0; i < 3; i++) {
		if (g->bias_walk_rad_s2 > 0)
			g->state_bias_rad_s[i] += g->bias_walk_rad_s2 * sq * umb_rng_normal(rng);
		w_meas_b[i] = w_b[i] + g->state_bias_rad_s[i] +
			      (g->noise_rad_s > 0 ? g->noise_rad_s * umb_rng_normal(rng) : 0);
	}
}

void umb_star_tracker_measure(const struct umb_star_tracker *st, struct umb_rng *rng,
			      const double q_bi[4], double q_meas[4])
{
	double dq[4] = { 1, 0, 0, 0 };
	if (st->noise_rad > 0)
		for (int i = 0; i < 3; i++)
			dq[1 + i] = 0.5 * st->noise_rad * umb_rng_normal(rng);
	umb_q_normalize(dq);
	umb_q_mul(q_meas, dq, q_bi);
	umb_q_normalize(q_meas);
}

int umb_sun_sensor_measure(const struct umb_sun_sensor *ss, struct umb_rng *rng,
			   const double sun_b[3], double lit_fraction, double sun_meas_b[3])
{
	double v[3];
	if (lit_fraction < ss->min_lit_fraction || umb_v3_norm(sun_b) == 0) {
		umb_v3_set(sun_meas_b, 0, 0, 0);
		return 0;
	}
	umb_v3_normalize(v, sun_b);
	if (ss->noise_rad > 0)
		for (int i = 0; i < 3; i++)
			v[i] += ss->noise_rad * umb_rng_normal(rng);
	umb_v3_normalize(sun_meas_b, v);
	return 1;
}

void umb_magnetometer_measure(const struct umb_magnetometer *m, struct umb_rng *rng,
			      const double b_b_T[3], double b_meas_T[3])
{
	for (int i = 0; i < 3; i++)
		b_meas_T[i] = b_b_T[i] + m->bias_T[i] + (m->noise_T > 0 ? m->noise_T * umb_rng_normal(rng) : 0);
}
