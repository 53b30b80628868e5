/* Umbra: sensor models (gyro, star tracker, Sun sensor, magnetometer) with
 * a deterministic random-number generator, so a run with the same seed gives
 * the same measurements. */
#ifndef UMBRA_SENSORS_H
#define UMBRA_SENSORS_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* xoshiro256** (Blackman & Vigna 2018) seeded through splitmix64. */
struct umb_rng {
	uint64_t s[4];
	int has_spare;
	double spare;
};

void umb_rng_seed(struct umb_rng *rng, uint64_t seed);
uint64_t umb_rng_next(struct umb_rng *rng);
/* Uniform in [0, 1). */
double umb_rng_uniform(struct umb_rng *rng);
/* Standard normal (Marsaglia polar method). */
double umb_rng_normal(struct umb_rng *rng);

struct umb_gyro {
	double noise_rad_s;        /* white rate noise, 1 sigma per sample (rad/s) */
	double bias_rad_s[3];      /* initial bias (rad/s) */
	double bias_walk_rad_s2;   /* bias random walk sigma per sqrt(s) (rad/s/sqrt(s)) */
	double state_bias_rad_s[3];/* current bias (filled by umb_gyro_init) */
};
void umb_gyro_init(struct umb_gyro *g);
/* Measured rate = true + bias + noise; the bias walks over dt_s. */
void umb_gyro_measure(struct umb_gyro *g, struct umb_rng *rng, const double w_b[3], double dt_s,
		      double w_meas_b[3]);

struct umb_star_tracker {
	double noise_rad;  /* 1 sigma per axis, small-angle (rad) */
};
/* q_meas = dq(noise) (x) q_bi, normalised. */
void umb_star_tracker_measure(const struct umb_star_tracker *st, struct umb_rng *rng,
			      const double q_bi[4], double q_meas[4]);

struct umb_sun_sensor {
	double noise_rad;  /* 1 sigma angle noise per axis (rad) */
	double min_lit_fraction; /* below this visible Sun fraction the output is invalid */
};
/* Returns 1 and a unit measured Sun vector, or 0 (eclipse) and zeros. */
int umb_sun_sensor_measure(const struct umb_sun_sensor *ss, struct umb_rng *rng,
			   const double sun_b[3], double lit_fraction, double sun_meas_b[3]);

struct umb_magnetometer {
	double noise_T;    /* 1 sigma per axis (T) */
	double bias_T[3];
};
void umb_magnetometer_measure(const struct umb_magnetometer *m, struct umb_rng *rng,
			      const double b_b_T[3], double b_meas_T[3]);

#ifdef __cplusplus
}
#endif

#endif
