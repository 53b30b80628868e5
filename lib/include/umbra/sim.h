/* Umbra: closed-loop simulation of one or more spacecraft (HPS sec. 2.1, 3).
 *
 * Each external step of dt_s (HPS two-rate scheme):
 *  1. the environment at the step start: Sun and Moon (GCRF), Earth
 *     orientation, eclipse and solar pressure, density and co-rotating flow,
 *     magnetic field;
 *  2. the surface forces and torques from the tables: the Sun direction and
 *     the flow direction in body axes are looked up (umb_table_interp),
 *     scaled by the solar pressure (with the visible Sun fraction) and by the
 *     dynamic pressure, and the torques shifted from the table's reference
 *     point to the current centre of mass: T = p T_n + (r_ref - r_com) x F;
 *     plus gravity-gradient torque, residual-dipole torque, third-body
 *     accelerations; each disturbance can be switched off and is output
 *     separately;
 *  3. sensors, the controller (SiL callback) and the actuators (wheel torque
 *     and momentum limits, magnetorquers), with the spacecraft's components
 *     (umbra/component.h: sensors before the controller, actuators after
 *     the built-in limits, each in registry order);
 *  4. the state is integrated over the step with those loads held constant
 *     while gravity (spherical harmonics) is evaluated at every internal
 *     integrator stage.
 *
 * No allocation, no I/O and no globals in umb_sim_step(): everything is
 * allocated by umb_sim_init() / umb_sim_add_spacecraft().
 */
#ifndef UMBRA_SIM_H
#define UMBRA_SIM_H

#include <stddef.h>
#include <stdint.h>

#include "umbra/component.h"
#include "umbra/controller.h"
#include "umbra/frames.h"
#include "umbra/gravity.h"
#include "umbra/multibody.h"
#include "umbra/ode.h"
#include "umbra/rigidbody.h"
#include "umbra/sensors.h"
#include "umbra/status.h"
#include "umbra/albedo.h"
#include "umbra/albedo_force.h"
#include "umbra/table.h"
#include "umbra/time.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Disturbances (bits of umb_sim_sc.dist_mask). */
enum {
	UMB_DIST_SRP = 1u << 0,        /* solar radiation pressure (table) */
	UMB_DIST_DRAG = 1u << 1,       /* aerodynamic drag (table) */
	UMB_DIST_GG = 1u << 2,         /* gravity-gradient torque */
	UMB_DIST_MAG = 1u << 3,        /* residual magnetic dipole torque */
	UMB_DIST_SUN = 1u << 4,        /* third-body Sun gravity on the orbit */
	UMB_DIST_MOON = 1u << 5,       /* third-body Moon gravity on the orbit */
	UMB_DIST_ALBEDO = 1u << 6,     /* Earth albedo pressure (SRP table, env albedo map) */
	UMB_DIST_EARTH_IR = 1u << 7,   /* Earth infrared pressure (SRP table, env earth_ir map) */
	UMB_DIST_ALL = 0xffu,
};

/* Models timed by the profiler (umb_sim.profile_ns). */
enum umb_sim_model {
	UMB_SIMP_FRAMES = 0, UMB_SIMP_EPHEM, UMB_SIMP_ECLIPSE, UMB_SIMP_ATMOS, UMB_SIMP_FIELD,
	UMB_SIMP_TABLES, UMB_SIMP_GG, UMB_SIMP_CONTROL, UMB_SIMP_INTEGRATE, UMB_SIMP_COUNT,
};
const char *umb_sim_model_name(enum umb_sim_model m);

/* Inputs of a density model at one point. */
struct umb_sim_atmos_in {
	const struct umb_time *epoch;  /* epoch of the simulation start */
	double t_s;                    /* seconds since the epoch */
	double lat_rad, lon_rad, alt_m;/* geodetic (WGS84) */
	const double *r_e;             /* ITRF position (m) */
	const double *r_sun_i;         /* Sun (GCRF, m) */
	const double *r_i;             /* spacecraft (GCRF, m) */
};
/* Density provider: *rho_kg_m3 at the point; returns 0 or non-zero on error. */
typedef int (*umb_sim_density_fn)(void *ctx, const struct umb_sim_atmos_in *in, double *rho_kg_m3);
/* Gas state at a point: what a drag table over the speed ratio needs. */
struct umb_sim_gas {
	double rho_kg_m3;              /* mass density */
	double temp_K;                 /* kinetic temperature T */
	double mean_mass_kg;           /* mean molecular mass m = rho / n */
};
/* Gas provider (optional, replaces the density provider when set): density,
 * temperature and mean molecular mass at the point at once; returns 0 or
 * non-zero on error.  The molecular speed ratio of the step is
 * s = |v_rel| / sqrt(2 k T / m). */
typedef int (*umb_sim_gas_fn)(void *ctx, const struct umb_sim_atmos_in *in, struct umb_sim_gas *out);
/* Without a gas provider (a density-only model such as Harris-Priester) the
 * speed ratio uses this placeholder gas: atomic oxygen (15.999 u) at 1000 K,
 * the conditions the default single speed ratio 7.5 stands for. */
#define UMB_SIM_GAS_DEFAULT_TEMP_K 1000.0
#define UMB_SIM_GAS_DEFAULT_MASS_KG (15.999 * 1.66053906660e-27)
/* Boltzmann constant (J/K, exact in the 2019 SI). */
#define UMB_BOLTZMANN_J_K 1.380649e-23

/* Wind provider (optional): the neutral wind relative to the rotating Earth
 * at the point, geographic north and east (m/s, horizontal); returns 0 or
 * non-zero on error.  The flow that drag sees is then
 * v_rel = v - omega x r - wind (wind rotated from north/east to GCRF). */
typedef int (*umb_sim_wind_fn)(void *ctx, const struct umb_sim_atmos_in *in, double wind_ne_m_s[2]);
/* Magnetic field provider: ITRF field vector (T) at r_e (m) at decimal year. */
typedef int (*umb_sim_field_fn)(void *ctx, double decimal_year, const double r_e[3], double b_e_T[3]);
/* Optional clock for the profiler (seconds, monotonic); NULL: no profiling. */
typedef double (*umb_sim_clock_fn)(void);

/* Environment shared by all spacecraft (read-only during the run). */
struct umb_sim_env {
	const struct umb_gravity_model *gravity; /* NULL: point mass with gm_m3_s2 */
	const struct umb_gravity_zonal *gravity_zonal; /* non-NULL (and gravity NULL): the
					  * simple zonal J2..J6 model (gravity_model = simple6) */
	int gravity_degree, gravity_order;
	enum umb_gravity_method gravity_method;
	double gm_m3_s2;                 /* used when gravity is NULL (default UMB_GM_EARTH) */
	umb_sim_density_fn density;      /* NULL: no atmosphere */
	void *density_ctx;
	umb_sim_gas_fn gas;              /* NULL: density only (placeholder gas for the speed
					  * ratio, UMB_SIM_GAS_DEFAULT_*); set: used instead of
					  * density (density must then be set too, it says "an
					  * atmosphere is there") */
	void *gas_ctx;
	umb_sim_wind_fn wind;            /* NULL: the atmosphere co-rotates with the Earth */
	void *wind_ctx;
	umb_sim_field_fn field;          /* NULL: no magnetic field */
	void *field_ctx;
	struct umb_eop eop;              /* polar motion (dUT1 is in the epoch) */
	double c2i_interval_s;           /* precession-nutation update interval (default 60 s) */
	double ephem_interval_s;         /* Sun/Moon evaluated at this spacing and interpolated
					  * linearly in between (default 10 s: error below 0.1 m,
					  * a T^2/8 with the Moon's a = 2.7e-3 m/s^2) */
	int moon_shadow;                 /* include the Moon in the eclipse */
	enum umb_interp table_interp;    /* interpolation of the tables (default bilinear, clamp) */
	const struct umb_albedo_map *albedo; /* Earth reflectivity grid; NULL: no albedo */
	const struct umb_albedo_map *earth_ir; /* Earth emissivity map (umbra/earth_ir.h); NULL: none */
};

/* Diagnostics of the last external step of one spacecraft (SI, frames in names). */
struct umb_sim_out {
	double t_s;
	double f_srp_b[3], t_srp_b[3];   /* N, N m about the CoM (body) */
	double f_drag_b[3], t_drag_b[3];
	double f_albedo_b[3], t_albedo_b[3]; /* Earth albedo pressure through the SRP table */
	double albedo_W_m2;              /* summed irradiance of the albedo sources */
	double f_ir_b[3], t_ir_b[3];     /* Earth infrared pressure through the SRP table */
	double ir_W_m2;                  /* summed irradiance of the Earth's infrared */
	double t_gg_b[3], t_mag_b[3];
	double a_sun_i[3], a_moon_i[3];  /* third-body accelerations (m/s^2, GCRF) */
	double t_ctrl_b[3];              /* torque of the actuators on the body (N m) */
	double lit_fraction, srp_pressure_Pa;
	double density_kg_m3, dyn_pressure_Pa;
	double gas_temp_K, gas_mean_mass_kg; /* of the gas provider, or the placeholder gas */
	double speed_ratio;              /* |v_rel| / sqrt(2 k T / m) */
	double alt_m, lat_rad, lon_rad;
	double area_sun_m2, area_flow_m2;/* table cross-section (area_lit) towards the Sun / the flow;
					  * NaN without a table or an area_lit channel */
	double sun_b[3];                 /* unit Sun direction (body) */
	double flow_b[3];                /* unit direction the flow comes from (body) */
	double wind_i_m_s[3];            /* neutral wind relative to the rotating Earth (GCRF axes;
					  * zero without a wind provider) */
	double b_b_T[3];                 /* magnetic field (body, T) */
	double r_sun_i[3], r_moon_i[3];  /* m, GCRF */
	struct umb_ctrl_output cmd;      /* actuator commands in force */
};

/* Surface tables of one body of a multi-body spacecraft (a part table of
 * umbra tables --part, docs/table-format.md): force and torque per unit
 * pressure of the body's facets in the PART frame, the frame the whole
 * mesh is drawn in with every joint coordinate at zero.  At each external
 * step the Sun and flow directions are turned into that frame from the
 * body's pose, the loads turned back into the body's axes and applied to
 * the body (umb_mb_loads.body_wrench).  A table with the extra axis
 * joint_angle (one axis only) is looked up at the body's joint coordinate
 * y[joint_pos_off]. */
struct umb_sim_body_table {
	size_t body;                        /* body number 1..n (definition order) */
	const struct umb_table *srp, *drag; /* force/torque tables, NULL: none */
	double C0_kb[3][3], r0_kb_m[3];     /* the body's pose at zero joint coordinates
					     * (umb_mb_zero_pose_b): part frame -> body frame */
	size_t joint_pos_off;               /* state offset of its joint angle (tables with joint_angle) */
};

/* One spacecraft.  Fill the configuration fields, then umb_sim_add_spacecraft(). */
struct umb_sim_sc {
	/* configuration */
	struct umb_rb_body body;
	const struct umb_table *srp;     /* NULL: no SRP */
	const struct umb_table *drag;    /* NULL: no drag */
	/* the Earth infrared pressure table: an SRP table of the materials'
	 * infrared optical properties (umbra tables --band ir, docs/physics.md
	 * "Earth infrared"); NULL: the infrared pushes through srp */
	const struct umb_table *ir;
	/* An area table (kind "area", umbra tables --kind area) as srp or drag
	 * table is the reference-area model: F = -p cr A(u) u (SRP, u towards the
	 * Sun) and F = -q cd A(u) u (drag, u the direction the flow comes from),
	 * A the interpolated area_lit; torque cp_offset_b_m x F. */
	double cd, cr;                   /* drag and reflectivity coefficients (area tables) */
	double cp_offset_b_m[3];         /* centre of pressure minus centre of mass (body, m; area tables) */
	/* Drag table with extra axes (docs/table-format.md): "speed_ratio" is
	 * looked up at the step's speed ratio (umb_sim_out.speed_ratio);
	 * "temp_ratio" at wall_temp_K / T, which needs wall_temp_K > 0.  Other
	 * axes are refused by umb_sim_add_spacecraft. */
	double wall_temp_K;
	double dipole_Am2[3];            /* residual dipole (body) */
	double mtq_max_Am2;              /* magnetorquer dipole limit per axis (0: no MTQ) */
	unsigned dist_mask;              /* UMB_DIST_* enabled */
	umb_ctrl_step_fn ctrl;           /* NULL: no controller */
	void *ctrl_state;
	double q_target_bi[4];
	struct umb_gyro gyro;
	struct umb_star_tracker star_tracker;
	struct umb_sun_sensor sun_sensor;
	struct umb_magnetometer magnetometer;
	uint64_t seed;
	/* albedo force: NULL, one table lookup per albedo source; else the
	 * clustered scheme of umbra/albedo_force.h (owned by the caller) */
	struct umb_albedo_force *albedo_force;
	/* multi-body system (umbra/multibody.h; its hub is `body`), or NULL for
	 * the rigid body: the simulation owns it once added (umb_sim_finish
	 * frees it).  The state's r_i, v_i are then the hub frame origin's; the
	 * surface forces act at the hub's centre of mass with their torques
	 * about it, gravity acts at the system's centre of mass. */
	struct umb_mb *mb;
	/* multi-body joint commands: called before each step's integration
	 * with the step start time to fill joint_cmd / joint_cmd_rate /
	 * joint_torque of the loads (held over the step); NULL: none */
	void (*mb_command)(void *ctx, double t_s, struct umb_mb_loads *loads);
	void *mb_command_ctx;
	/* multi-body surface loads per body (owned by the caller; n_body_tables
	 * 0: none); the srp and drag tables above then hold the hub's facets.
	 * joint_table_pos_off > 0: srp/drag tables with the extra axis
	 * joint_angle (umbra tables --joint-loads rest) are looked up at the
	 * joint coordinate y[joint_table_pos_off]. */
	const struct umb_sim_body_table *body_tables;
	size_t n_body_tables;
	size_t joint_table_pos_off;
	/* state (set by umb_sim_set_state), owned by the simulation */
	double *y;                       /* [13 + n_wheels] see umbra/rigidbody.h (multi-body: umbra/multibody.h) */
	size_t n;
	struct umb_ode ode;
	struct umb_rb_loads loads;
	struct umb_mb_loads mb_loads;    /* loads of the multi-body system (from loads) */
	struct umb_rng rng;
	struct umb_sim_out out;
	struct umb_ctrl_input ctrl_in;
	int ir_ch[6];                    /* channel indices of Fx..Tz of ir */
	int srp_ch[6], drag_ch[6];       /* channel indices of Fx..Fz, Tx..Tz (area tables: unused) */
	int srp_area_ch, drag_area_ch;   /* channel index of area_lit, -1: none */
	int srp_is_area, drag_is_area;   /* the table is an area table */
	int drag_axis[UMB_TABLE_MAX_X];  /* what each extra axis of the drag table is (private) */
	struct umb_comp *comps;          /* components (umb_sim_add_component), registry order */
	size_t n_comps;
	double inertia_sys_b[3][3];      /* system inertia about its CoM at the last evaluate (kg m^2, hub axes):
					  * the gravity-gradient torque's and the controller's */
	double com_sys_b[3];             /* system centre of mass at the last evaluate (m, hub frame) */
	double mtq_dipole_b_Am2[3];      /* torquers' dipole at the end of the last step (body; sensors see its field) */
	struct umb_comp_mass mass_req;   /* mass properties a component asked for (applied after the step) */
	/* True increments over each step (a component asked, umb_comp_setup):
	 * y[n_dyn .. n_dyn + 5] integrate alpha = int w_b dt and upsilon = int f_b
	 * dt (f_b = C_bi force_i / mass, the specific force) with the dynamics'
	 * n_dyn states, from 0 at every step start; inc_*: those of the last
	 * step, inc_dt_s the interval (0 before the first). */
	size_t n_dyn;
	int increments;
	double inc_dtheta_b[3], inc_dv_b[3], inc_dt_s;
};

struct umb_sim {
	const struct umb_sim_env *env;
	struct umb_time epoch;
	double t_s;                      /* seconds (TT) since the epoch */
	double dt_s;                     /* external step */
	enum umb_ode_method method;
	double h_s, rtol, atol;          /* integrator settings */
	size_t n_sc, cap_sc;
	struct umb_sim_sc *sc;
	struct umb_gravity_workspace gws;
	/* cached Earth orientation */
	double rc2i[3][3], rc2i_t_s;
	double dcm_ei[3][3];             /* at the current step start */
	double eph_t_s[2];               /* Sun/Moon interpolation nodes (s since the epoch) */
	double eph_sun_i[2][3], eph_moon_i[2][3];
	double decimal_year;
	umb_sim_clock_fn clock;
	/* Time one external step in profile_every (0 or 1: every step; set
	 * after umb_sim_init).  The profiler reads the clock ten times per
	 * timed step; a CLOCK_MONOTONIC read costs ~33 ns of CPU on this
	 * KVM guest (kvm-clock), ~0.3 us or ~3% of a ~12 us step, and is
	 * charged to the models timed.  Sampling trades that for noise: a
	 * preemption inside a timed step weighs profile_every times more. */
	unsigned profile_every;
	double profile_ns[UMB_SIMP_COUNT]; /* accumulated time per model over the timed steps (ns) */
	uint64_t profiled_steps;         /* steps timed (divide profile_ns by this) */
	uint64_t steps;                  /* external steps done: t_s = steps * dt_s exactly */
	size_t failed_sc;                /* the spacecraft of the last failed evaluate/integrate */
	struct umb_err step_err;
};

/* Prepare a simulation.  dt_s: external step (s); method/h_s/rtol/atol:
 * integrator (h_s <= dt_s); cap_sc: spacecraft capacity.  Returns
 * UMB_ERR_INVALID for a step larger than the external step or non-positive,
 * UMB_ERR_RANGE for an RK4 step needing more than 1e6 substeps per external
 * step. */
enum umb_status umb_sim_init(struct umb_sim *sim, const struct umb_sim_env *env,
			     const struct umb_time *epoch, double dt_s, enum umb_ode_method method,
			     double h_s, double rtol, double atol, size_t cap_sc, struct umb_err *err);
void umb_sim_finish(struct umb_sim *sim);

/* Copy a configured spacecraft into the simulation and give it the initial
 * state r_i (m), v_i (m/s), q_bi, w_b (rad/s), wheel momenta h_w (N m s,
 * NULL = 0).  A non-unit quaternion (|1 - |q|| > 1e-6) is refused; smaller
 * deviations are normalised.  Returns the spacecraft index in *index. */
enum umb_status umb_sim_add_spacecraft(struct umb_sim *sim, const struct umb_sim_sc *config,
				       const double r_i[3], const double v_i[3], const double q_bi[4],
				       const double w_b[3], const double *h_w, size_t *index,
				       struct umb_err *err);

/* Add a component of type t, configured by config (its type's
 * configuration struct), to spacecraft index.  Instances of one type are
 * numbered in the order added; each draws noise from a generator seeded by
 * umb_comp_seed(seed, t->name, instance).  The component's init checks the
 * configuration (errors name the key) and allocates; nothing is added on
 * failure.  Call before the first step. */
enum umb_status umb_sim_add_component(struct umb_sim *sim, size_t index, const struct umb_comp_type *t,
				      const void *config, struct umb_err *err);

/* The state of instance `instance` of type t on spacecraft index, or NULL. */
void *umb_sim_component(const struct umb_sim *sim, size_t index, const struct umb_comp_type *t,
			unsigned instance);

/* Change the mass, inertia (whole spacecraft about the CoM, wheels included)
 * and centre of mass of spacecraft index between steps (fuel use,
 * deployments); the wheels stay.  The angular momentum is kept: the body
 * rate is recomputed from H = I_old w (+ wheels) with the new inertia.
 * Same checks as umb_rb_body_init; nothing changes on failure. */
enum umb_status umb_sim_set_mass_properties(struct umb_sim *sim, size_t index, double mass_kg,
					    const double inertia_total_b[3][3], const double com_b[3],
					    struct umb_err *err);

/* One external step of every spacecraft.  No allocation.  On failure the
 * state of the failing step is not applied. */
enum umb_status umb_sim_step(struct umb_sim *sim, struct umb_err *err);

/* Compute the environment, disturbances, sensors and controller outputs at
 * the current time without integrating (fills sc->out and sc->loads). */
enum umb_status umb_sim_evaluate(struct umb_sim *sim, struct umb_err *err);

/* Integrate every spacecraft over one external step with the loads of the
 * last umb_sim_evaluate() and advance the time (umb_sim_step = evaluate +
 * integrate; the split lets a caller record the state and the diagnostics
 * of the same instant in between). */
enum umb_status umb_sim_integrate(struct umb_sim *sim, struct umb_err *err);

#ifdef __cplusplus
}
#endif

#endif
