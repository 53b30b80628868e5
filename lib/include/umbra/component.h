/* Umbra: spacecraft components (sensors and actuators) for the simulator.
 *
 * A component is one file in lib/rt that describes itself by a struct
 * umb_comp_type: its parameters (the keys of its own scenario group, typed,
 * ranged and documented, with the offset of each in its configuration
 * struct), its output channels (arrays of doubles at offsets in its state
 * struct) and its functions.  The scenario schema and the output channels
 * of `umbra sim` are generated from these tables, so a new sensor is one new
 * file plus one line in the registry (umb_comp_types(), component.c).
 *
 * Order within one external step of a spacecraft (umb_sim_evaluate):
 *   1. environment and disturbances;
 *   2. the built-in placeholder sensors ([sensors] group);
 *   3. the sensor components, in registry order: each reads the truth and
 *      the environment and may overwrite its measurement in the controller
 *      input (io->meas);
 *   4. the controller;
 *   5. the built-in wheel and magnetorquer limits;
 *   6. the actuator components, in registry order: each reads the command
 *      (io->cmd) and adds torque and force on the body (io->torque_b,
 *      io->force_b) or changes the torque on the wheels.
 * Each instance draws its noise from its own generator, seeded from the
 * spacecraft seed, the component name and the instance number: adding a
 * component does not change the noise of another.  Components allocate in
 * init only; step neither allocates nor fails (invalid measurements are
 * flagged in the outputs).
 */
#ifndef UMBRA_COMPONENT_H
#define UMBRA_COMPONENT_H

#include <stddef.h>
#include <stdint.h>

#include "umbra/albedo.h"
#include "umbra/controller.h"
#include "umbra/rigidbody.h"
#include "umbra/sensors.h"
#include "umbra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Types of a parameter in the configuration struct. */
enum umb_param_type {
	UMB_PARAM_NUM,   /* double */
	UMB_PARAM_INT,   /* int */
	UMB_PARAM_BOOL,  /* int, 0 or 1 */
	UMB_PARAM_ENUM,  /* int, index into the choices "a|b|c" that open doc */
	UMB_PARAM_VEC,   /* double[n] */
	UMB_PARAM_PATH,  /* const char * (NULL when empty), valid during init only */
	UMB_PARAM_LIST,  /* double[n]: up to n numbers, the entries not given are NaN */
};

struct umb_param {
	const char *key;
	enum umb_param_type type;
	int n;                 /* UMB_PARAM_VEC: count (at most 16); UMB_PARAM_LIST: at most 64 */
	double min, max;       /* NUM, INT, VEC elements (inclusive) */
	const char *def;       /* default as text (every component key has one) */
	const char *unit;
	const char *doc;       /* ENUM: "a|b|c: meaning" */
	size_t offset;         /* into the configuration struct */
	const char *data_rel;  /* PATH: file under the data folder used when empty, or NULL */
};

/* An output channel: n doubles at offset in the state struct. */
struct umb_comp_channel {
	const char *name;      /* unique over all components ("st_q_bi") */
	int n;                 /* values, at most 16 */
	const char *unit;      /* column suffix ("rad_s"), "" for none */
	const char *doc;
	size_t offset;
	int numbered;          /* 1: CSV columns _1 .. _n (per head, per wheel), not _x/_y/_z */
};

/* Read-only context of the spacecraft given to init. */
struct umb_comp_setup {
	const struct umb_rb_body *body;
	double epoch_tt[2];    /* TT Julian date of the simulation start (two parts) */
	double dt_s;           /* external step (s) */
	int multibody;         /* 1: a multi-body spacecraft (body is its hub; umbra/multibody.h) */
	double com_sys_b[3];   /* the whole spacecraft's centre of mass at the start (m, body; multi-body:
				* hub frame, every body at its initial joint coordinates): the point the
				* surface and actuator forces act through (body->com_b when rigid) */
	/* A component that measures the motion within a step sets *step_increments
	 * = 1 (when not NULL): the simulator then integrates the true angle and
	 * velocity increments with the state and gives them in umb_comp_io. */
	int *step_increments;
};

/* A change of the spacecraft's mass properties asked by a component (fuel
 * use): applied by the simulator after the step is integrated, keeping the
 * body rate and the wheel momenta (the expelled mass carries its own
 * angular momentum away; jet damping is not modelled). */
struct umb_comp_mass {
	int set;                       /* 1: apply the values below after this step */
	double mass_kg;
	double inertia_total_b[3][3];  /* whole spacecraft about the new CoM, wheels included (kg m^2) */
	double com_b[3];               /* new centre of mass (body, m) */
	size_t body;                   /* multi-body: the body these are of (0: the hub, k: body k; its
	                                * frame and axes), applied by umb_mb_set_mass; rigid: 0 */
};

/* What a component sees and changes in one external step. */
struct umb_comp_io {
	double t_s, dt_s;              /* time since the epoch, external step (s) */
	double tt[2];                  /* TT Julian date now (two parts) */
	const struct umb_rb_body *body;
	const double *y;               /* the spacecraft's state (umbra/rigidbody.h layout) */
	const double *r_i, *v_i;       /* position (m), velocity (m/s), GCRF */
	const double *q_bi, *w_b;      /* true attitude, true rate (rad/s, body) */
	const double *h_w;             /* wheel momenta (N m s), body->n_wheels */
	const double *r_sun_i, *r_moon_i; /* Sun and Moon (GCRF, m) */
	const double *sun_b;           /* unit Sun direction (body) */
	const double *b_b_T;           /* true magnetic field (body, T) */
	const double *f_surface_b;     /* surface forces of the step: SRP, drag, albedo (N, body) */
	double lit_fraction;           /* visible fraction of the solar disc */
	const struct umb_albedo_map *albedo; /* Earth reflectivity grid of the scenario, or NULL */
	const double (*dcm_ei)[3];     /* ECEF from GCRF at the step start */
	double *mtq_dipole_b_Am2;      /* torquers' dipole (A m^2, body): the actuators leave the
	                                * end-of-step value, the sensors of the next step see it */
	struct umb_ctrl_input *meas;   /* sensors: measurements handed to the controller */
	const struct umb_ctrl_output *cmd; /* actuators: the controller's commands */
	double *torque_b;              /* actuators add torque on the body (N m) */
	double *force_b;               /* actuators add force (N, body) */
	double *wheel_torque_Nm;       /* torque on each wheel (N m, spin axis), may be changed */
	struct umb_comp_mass *mass;    /* actuators: new mass properties after the step (NULL: none
	                                * may be asked) */
	const double *com_sys_b;       /* centre of mass of the whole spacecraft at the step start (m,
	                                * body; multi-body: hub frame, of all bodies); NULL: body->com_b */
	/* The truth integrated over the last external step [t - dt_step_s, t]
	 * with the state, for a component that asked (umb_comp_setup), else NULL:
	 * angle increment int w_b dt (rad) and velocity increment int f_b dt of
	 * the specific force f = a - g (m/s), both body axes; dt_step_s = 0 at
	 * the first step (no interval yet). */
	const double *dtheta_step_b, *dv_step_b;
	double dt_step_s;
	/* 0 at the start of the step.  A sensor whose rate readings are interval
	 * means (the IMU: the increments of its sample interval over its length)
	 * sets w_meas_means = 1 at every step, and w_meas_interval_s to the length
	 * of that interval (s) at a step where meas->w_b_meas_rad_s is a new
	 * reading, the mean over [t - w_meas_interval_s, t] (between its samples
	 * the reading is the last one, held).  Both stay 0 for a point sample
	 * (the [sensors] gyro).  An estimator then propagates each interval with
	 * its mean (umbra/attitude_ekf.h). */
	int w_meas_means;
	double w_meas_interval_s;
};

enum umb_comp_phase { UMB_COMP_SENSOR, UMB_COMP_ACTUATOR };

struct umb_comp_type {
	const char *name;              /* scenario group and component name ("star_tracker") */
	const char *doc;               /* one line for the schema */
	enum umb_comp_phase phase;
	size_t config_size, state_size;
	const struct umb_param *params;
	size_t n_params;
	const struct umb_comp_channel *channels;
	size_t n_channels;
	/* Check the configuration (errors name the key) and fill the zeroed
	 * state; may allocate (freed by finish, which must accept a state whose
	 * init failed). */
	enum umb_status (*init)(void *state, const void *config, const struct umb_comp_setup *setup,
				struct umb_err *err);
	void (*finish)(void *state);
	/* One external step (no allocation). */
	void (*step)(void *state, struct umb_comp_io *io, struct umb_rng *rng);
};

/* An instance on a spacecraft (owned by the simulation). */
struct umb_comp {
	const struct umb_comp_type *type;
	void *state;
	unsigned instance;
	struct umb_rng rng;
};

/* The registry: every component type in call order; *n the count. */
const struct umb_comp_type *const *umb_comp_types(size_t *n);
/* The type named name, or NULL. */
const struct umb_comp_type *umb_comp_type_find(const char *name);
/* Mounting of a sensor or actuator: the sensor-from-body quaternion q_sb
 * of key q_sb checked (|1 - |q|| <= 1e-6, else UMB_ERR_INVALID naming the
 * key), normalised into q_out (may alias q_sb) and as dcm_sb. */
enum umb_status umb_comp_mounting(const double q_sb[4], double q_out[4], double dcm_sb[3][3], struct umb_err *err);
/* Seed of the generator of an instance: from the spacecraft seed, the
 * component name and the instance number (splitmix64 of an FNV-1a mix). */
uint64_t umb_comp_seed(uint64_t sc_seed, const char *name, unsigned instance);

#ifdef __cplusplus
}
#endif

#endif
