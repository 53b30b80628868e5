/* Scenario files of `umbra sim`: the schema, strict parsing and accessors. */
#include "scenario.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "umbra/cnum.h"
#include "umbra/component.h"
#include "umbra/sha256.h"
#include "umbra/time.h"

enum ktype { K_NUM, K_INT, K_BOOL, K_STR, K_ENUM, K_VEC, K_LIST, K_PATH, K_UTC };

struct key {
	const char *group;   /* base group name */
	const char *key;
	enum ktype type;
	int n;               /* K_VEC: exact count; K_LIST: maximum count */
	double min, max;     /* K_NUM / K_INT / list elements */
	const char *def;     /* default text, NULL: required */
	const char *unit;
	const char *doc;     /* K_ENUM: the choices "a|b|c" come first, then ": doc" */
};

#define BIG 1e300
/* The schema.  Keep docs short; they are printed by --print-schema. */
static const struct key schema[] = {
	{ "simulation", "epoch", K_UTC, 0, 0, 0, NULL, "UTC", "start epoch, ISO 8601 (2024-03-20T12:00:00)" },
	{ "simulation", "duration_s", K_NUM, 0, 1e-9, 1e10, NULL, "s", "simulated time" },
	{ "simulation", "step_s", K_NUM, 0, 1e-6, 86400, "0.1", "s", "external step: disturbances, sensors, controller" },
	{ "simulation", "integrator", K_ENUM, 0, 0, 0, "rk4", "", "rk4|dopri54: fixed-step RK4 or adaptive Dormand-Prince 5(4)" },
	{ "simulation", "internal_step_s", K_NUM, 0, 0, 86400, "0", "s", "integrator (initial) step, 0 = step_s; must not exceed step_s" },
	{ "simulation", "rtol", K_NUM, 0, 1e-15, 1, "1e-10", "", "dopri54 relative tolerance" },
	{ "simulation", "atol", K_NUM, 0, 0, 1e6, "1e-9", "", "dopri54 absolute tolerance (state units)" },
	{ "simulation", "seed", K_INT, 0, 0, 2147483647, "1", "", "random seed of the sensor noise" },
	{ "simulation", "realtime", K_BOOL, 0, 0, 0, "false", "", "pace external steps to the wall clock (also --realtime)" },
	{ "simulation", "hil", K_ENUM, 0, 0, 0, "none", "", "none|udp: exchange sensor/actuator packets with an external computer" },
	{ "simulation", "hil_listen", K_STR, 0, 0, 0, "127.0.0.1:47100", "", "address:port the simulator receives actuator packets on" },
	{ "simulation", "hil_peer", K_STR, 0, 0, 0, "127.0.0.1:47101", "", "address:port sensor packets are sent to" },
	{ "simulation", "hil_wait_s", K_NUM, 0, 0, 10, "0.05", "s", "longest wait for the actuator packet of a step" },
	{ "simulation", "hil_version", K_INT, 0, 1, 2, "2", "", "sensor packet layout: 2 carries the controller's target (a [slew] reference, its rate and acceleration); 1 for peers built against the first layout (docs/hil-protocol.md)" },
	{ "simulation", "hil_timeout_s", K_NUM, 0, 0, 1e6, "0.5", "s", "time without a valid command before the safe zero command" },

	{ "environment", "gravity_model", K_PATH, 0, 0, 0, "", "", "gravity field file (.gfc or n m C S), or simple6 (zonal J2..J6 of EGM2008); empty: point mass" },
	{ "environment", "gravity_degree", K_INT, 0, 0, 2190, "18", "", "degree of the truncation" },
	{ "environment", "gravity_order", K_INT, 0, 0, 2190, "18", "", "order of the truncation (<= degree)" },
	{ "environment", "gravity_method", K_ENUM, 0, 0, 0, "pines", "", "pines|legendre" },
	{ "environment", "gravity_gm_m3_s2", K_NUM, 0, 0, 1e16, "0", "m^3/s^2", "GM for files without a header (0: from the file)" },
	{ "environment", "gravity_radius_m", K_NUM, 0, 0, 1e8, "0", "m", "reference radius for files without a header" },
	{ "environment", "atmosphere", K_ENUM, 0, 0, 0, "nrlmsise00", "", "none|harris-priester|nrlmsise00|jb2008|auto: auto = NRLMSISE-00 below 115 km, JB2008 above 125 km, blended in ln rho between (docs/physics.md, JB2008)" },
	{ "environment", "winds", K_ENUM, 0, 0, 0, "none", "", "none|hwm14|hwm93: neutral winds added to the co-rotating atmosphere for drag, v_rel = v - omega x r - wind; hwm14 = HWM14 quiet winds + DWM07 disturbance winds driven by the space_weather file's 3-hourly ap, else by ap (docs/physics.md, HWM14); hwm93 = HWM93 with the atmosphere's F10.7, F10.7 81-day mean and daily Ap (the space_weather file's with nrlmsise00/auto, else f107_sfu, f107a_sfu, ap; docs/physics.md, HWM93)" },
	{ "environment", "f107_sfu", K_NUM, 0, 0, 1000, "150", "sfu", "F10.7 of the previous day (when no space_weather file)" },
	{ "environment", "f107a_sfu", K_NUM, 0, 0, 1000, "150", "sfu", "81-day mean F10.7" },
	{ "environment", "ap", K_NUM, 0, 0, 400, "15", "", "daily Ap" },
	{ "environment", "space_weather", K_PATH, 0, 0, 0, "", "", "CelesTrak space-weather file: indices by epoch" },
	/* JB2008 (atmosphere = jb2008 | auto) */
	{ "environment", "jb2008_solfsmy", K_PATH, 0, 0, 0, "", "", "SET SOLFSMY.TXT (user's file, not shipped): F10, S10, M10, Y10 and 81-day means with the JB2008 lags; empty: jb2008_indices_sfu" },
	{ "environment", "jb2008_dtcfile", K_PATH, 0, 0, 0, "", "", "SET DTCFILE.TXT: hourly dTc (needs jb2008_solfsmy); empty: jb2008_dtc_K" },
	{ "environment", "jb2008_indices_sfu", K_VEC, 8, 40, 400, "150,150,150,150,150,150,150,150", "sfu", "fixed F10, F10B, S10, S10B, M10, M10B, Y10, Y10B when no jb2008_solfsmy" },
	{ "environment", "jb2008_dtc_K", K_NUM, 0, 0, 1000, "0", "K", "fixed dTc when no jb2008_dtcfile" },

	{ "environment", "harris_priester_n", K_INT, 0, 2, 6, "6", "", "cosine exponent of the Harris-Priester bulge" },
	{ "environment", "magnetic", K_ENUM, 0, 0, 0, "igrf", "", "none|igrf|dipole|igrf+t89|dipole+t89|igrf+t96|dipole+t96: internal field, + the Tsyganenko T89c (Kp) or T96_01 (Pdyn, Dst, IMF By, Bz) external field (GSM from the dipole and the Sun)" },
	{ "environment", "t89_kp", K_NUM, 0, 0, 9, "2", "", "Kp for T89c when no space_weather file (0..9, thirds as decimals; with a file: its 3-hourly ap)" },
	{ "environment", "t96_pdyn_nPa", K_NUM, 0, 0.5, 10, "2", "nPa", "solar-wind dynamic pressure for T96_01 (its author's validity range 0.5..10 nPa)" },
	{ "environment", "t96_dst_nT", K_NUM, 0, -100, 20, "0", "nT", "Dst index for T96_01 (validity range -100..20 nT)" },
	{ "environment", "t96_by_nT", K_NUM, 0, -10, 10, "0", "nT", "IMF By (GSM) for T96_01 (validity range -10..10 nT)" },
	{ "environment", "t96_bz_nT", K_NUM, 0, -10, 10, "0", "nT", "IMF Bz (GSM) for T96_01 (validity range -10..10 nT)" },
	{ "environment", "igrf_model", K_PATH, 0, 0, 0, "", "", "IGRF coefficient file (empty: data/magnetic/igrf14coeffs.txt)" },
	{ "environment", "earth_ir", K_ENUM, 0, 0, 0, "none", "", "none|knocke|dspose: Earth infrared emission, Knocke-Ries-Tapley zonal emissivity at the epoch, or the epoch month's emissivity grid of earth_ir_file (docs/physics.md \"Earth infrared\"); pushes through ir_table (else srp_table)" },
	{ "environment", "earth_ir_file", K_PATH, 0, 0, 0, "", "", "with earth_ir = dspose: a D-SPOSE monthly albedo/emissivity grid file (docs/albedo-format.md); the IR block of the epoch's UTC month" },
	{ "environment", "albedo", K_PATH, 0, 0, 0, "", "", "Earth reflectivity grid (CSV, e.g. data/albedo/Earth_ALB_2018_CERES_All_5x5.csv) or albedo map (.ualb, umbra albedo average/convert), or a D-SPOSE monthly grid file (its albedo block of the epoch's UTC month); empty: no albedo" },
	{ "environment", "moon_shadow", K_BOOL, 0, 0, 0, "true", "", "the Moon can eclipse the Sun too" },
	{ "environment", "eop", K_VEC, 3, -1e3, 1e3, "0,0,0", "s,arcsec,arcsec", "dUT1, xp, yp" },
	{ "environment", "c2i_interval_s", K_NUM, 0, 0.001, 86400, "60", "s", "update interval of precession-nutation" },
	{ "environment", "ephem_interval_s", K_NUM, 0, 0.001, 3600, "10", "s", "Sun/Moon node spacing (linear interpolation between)" },
	{ "environment", "table_interp", K_ENUM, 0, 0, 0, "bilinear", "", "bilinear|bicubic" },

	{ "output", "file", K_STR, 0, 0, 0, "sim.csv", "", "CSV file name in the output folder" },
	{ "output", "channels", K_STR, 0, 0, 0, "time,r_i,v_i,q_bi,rate_b,h_w,t_srp_b,t_drag_b,t_gg_b,t_mag_b,t_ctrl_b,f_srp_b,f_drag_b,lit_fraction,density,b_b,sun_b,area_sun,area_flow", "",
	  "comma-separated channels (see docs/scenario.md)" },
	{ "output", "hdf5", K_BOOL, 0, 0, 0, "false", "", "also write <file>.h5 (one dataset per column; needs the hdf5 feature)" },
	{ "output", "every", K_INT, 0, 1, 1e9, "10", "", "write one row every N external steps" },

	{ "spacecraft", "mass_kg", K_NUM, 0, 1e-9, 1e9, NULL, "kg", "mass" },
	{ "spacecraft", "inertia_kgm2", K_LIST, 6, -1e12, 1e12, NULL, "kg m^2", "Ixx,Iyy,Izz[,Ixy,Ixz,Iyz] about the CoM, body axes, wheels included" },
	{ "spacecraft", "com_m", K_VEC, 3, -1e4, 1e4, "0,0,0", "m", "centre of mass in mesh/body coordinates" },
	{ "spacecraft", "srp_table", K_PATH, 0, 0, 0, "", "", "SRP table (.utab), or an area table (reference-area model with cr); empty: no SRP" },
	{ "spacecraft", "ir_table", K_PATH, 0, 0, 0, "", "", "Earth infrared pressure table: an SRP table of the materials' infrared properties (umbra tables --kind srp --band ir: absorptivity = emissivity); empty: the infrared pushes through srp_table (solar properties, placeholder)" },
	{ "spacecraft", "drag_table", K_PATH, 0, 0, 0, "", "", "drag table (.utab), or an area table (reference-area model with cd); empty: no drag" },
	{ "spacecraft", "cd", K_NUM, 0, 0, 10, "2.2", "", "drag coefficient of an area table as drag_table: F = q cd A(flow)" },
	{ "spacecraft", "wall_temp_K", K_NUM, 0, 1, 5000, "300", "K", "surface temperature for a drag table over temp_ratio (umbra tables --temp-ratio START:STEP:END): looked up at wall_temp_K / T of the atmosphere" },
	{ "spacecraft", "albedo_tolerance_N", K_NUM, 0, 0, 1, "0", "N", "albedo force: tolerance on the error bound against the full cell sum (one SRP-table lookup per map cell): bilinear lookups sum the full sum's own sources exactly per table cell (the bound, from the bins' angles, is ~1e-5 of the force); bicubic ones take direction clusters refined towards it, whose bound (the directions hidden in merged blocks too) may stay above it (docs/physics.md, Albedo force); 0: one lookup per source" },
	{ "spacecraft", "albedo_scheme", K_ENUM, 0, 0, 0, "bins", "", "bins|patches: how albedo_tolerance_N is met with bilinear lookups: bins = the full sum's own sources summed exactly per table cell (certified, ~2x faster than the full sum); patches = rectangles of map cells as one source each, halved where an error estimate is largest until the estimates sum to within the tolerance (calibrated, not certified; the cost follows the tolerance, not the map's resolution: 4-13x faster than the full sum at 3e-2..1e-1 of the mean force on the 1 x 1.25 degree map, 1-3x at 1e-3..1e-2; no effect while albedo_tolerance_N is 0; docs/physics.md, Albedo force)" },
	{ "spacecraft", "cr", K_NUM, 0, 0, 2, "1", "", "reflectivity coefficient of an area table as srp_table: F = p cr A(sun)" },
	{ "spacecraft", "cp_offset_m", K_VEC, 3, -1e4, 1e4, "0,0,0", "m", "area tables: centre of pressure minus centre of mass, body axes (torque = offset x F)" },
	{ "spacecraft", "mesh", K_PATH, 0, 0, 0, "", "", "mesh the tables were made from (provenance check)" },
	{ "spacecraft", "dipole_Am2", K_VEC, 3, -1e6, 1e6, "0,0,0", "A m^2", "residual magnetic dipole, body axes" },
	{ "spacecraft", "mtq_max_Am2", K_NUM, 0, 0, 1e6, "0", "A m^2", "magnetorquer limit per axis (0: none)" },
	{ "spacecraft", "disturbances", K_STR, 0, 0, 0, "srp,drag,gg,mag,sun,moon,albedo", "", "subset of srp,drag,gg,mag,sun,moon,albedo,earth_ir, all or none; one listed without its data (srp: srp_table; drag: drag_table, atmosphere; albedo: [environment] albedo, srp_table; mag: magnetic, dipole_Am2) is an error; the default and all leave those out, saying so on stderr" },

	{ "orbit", "type", K_ENUM, 0, 0, 0, "elements", "", "elements|state|mean-elements" },
	{ "orbit", "a_m", K_NUM, 0, 6.4e6, 1e12, "7000000", "m", "semi-major axis (elements)" },
	{ "orbit", "e", K_NUM, 0, 0, 0.99, "0", "", "eccentricity" },
	{ "orbit", "i_deg", K_NUM, 0, 0, 180, "51.6", "deg", "inclination" },
	{ "orbit", "raan_deg", K_NUM, 0, -360, 360, "0", "deg", "right ascension of the ascending node" },
	{ "orbit", "argp_deg", K_NUM, 0, -360, 360, "0", "deg", "argument of perigee" },
	{ "orbit", "nu_deg", K_NUM, 0, -360, 360, "0", "deg", "true anomaly (elements)" },
	{ "orbit", "mean_motion_rev_day", K_NUM, 0, 0.01, 20, "15.5", "rev/day", "mean motion (mean-elements, TLE style)" },
	{ "orbit", "mean_anomaly_deg", K_NUM, 0, -360, 360, "0", "deg", "mean anomaly (mean-elements)" },
	{ "orbit", "r_m", K_VEC, 3, -1e12, 1e12, "7000000,0,0", "m", "position, GCRF (state)" },
	{ "orbit", "v_m_s", K_VEC, 3, -1e5, 1e5, "0,7546,0", "m/s", "velocity, GCRF (state)" },

	{ "attitude", "type", K_ENUM, 0, 0, 0, "lvlh", "", "lvlh|quaternion|euler: initial attitude" },
	{ "attitude", "q_bi", K_VEC, 4, -1, 1, "1,0,0,0", "", "q_bi, Hamilton scalar first (quaternion)" },
	{ "attitude", "euler_deg", K_VEC, 3, -360, 360, "0,0,0", "deg", "yaw, pitch, roll (3-2-1) of body w.r.t. GCRF (euler)" },
	{ "attitude", "w_b_rad_s", K_VEC, 3, -100, 100, "0,0,0", "rad/s", "initial body rate (relative to LVLH for type lvlh)" },

	{ "wheels", "count", K_INT, 0, 0, 8, "0", "", "number of reaction wheels" },
	{ "wheels", "axes", K_LIST, 24, -1, 1, "", "", "unit spin axes, 3 numbers per wheel, body" },
	{ "wheels", "inertia_kgm2", K_NUM, 0, 1e-9, 1e3, "0.01", "kg m^2", "spin-axis inertia of each wheel" },
	{ "wheels", "max_torque_Nm", K_NUM, 0, 0, 1e3, "0", "N m", "motor torque limit (0: none)" },
	{ "wheels", "max_momentum_Nms", K_NUM, 0, 0, 1e4, "0", "N m s", "momentum limit (0: none)" },
	{ "wheels", "h0_Nms", K_LIST, 8, -1e4, 1e4, "", "N m s", "initial wheel momenta" },

	{ "controller", "law", K_ENUM, 0, 0, 0, "none", "", "none|rate-damping|quaternion-pd|b-dot|magnetic-gg|shared-object" },
	{ "controller", "kp_Nm", K_NUM, 0, 0, 1e6, "0.1", "N m", "proportional gain" },
	{ "controller", "kd_Nms", K_NUM, 0, 0, 1e6, "1", "N m s", "derivative gain" },
	{ "controller", "max_torque_Nm", K_NUM, 0, 0, 1e6, "0", "N m", "torque demand limit (0: none)" },
	{ "controller", "kbdot_Am2_s_T", K_NUM, 0, 0, 1e12, "1e5", "A m^2 s/T", "B-dot gain: dipole m = -k dB/dt (law b-dot; needs [magnetorquer] or mtq_max_Am2)" },
	{ "controller", "unload_k_1_s", K_NUM, 0, 0, 10, "0", "1/s", "quaternion-pd: magnetic unloading of the wheel momentum, dipole m = k (h_w x B)/|B|^2 (0: off; needs [magnetorquer] or mtq_max_Am2)" },
	{ "controller", "wheel_null_gain_1_s", K_NUM, 0, 0, 10, "0", "1/s", "null-space momentum management of more than three wheels: their null-space momentum decays as e^(-k t) (0: off)" },
	{ "controller", "gg_axis_b", K_VEC, 3, -1, 1, "0,0,1", "", "magnetic-gg: the boom axis (body) held on the local vertical" },
	{ "controller", "gg_direction", K_ENUM, 0, 0, 0, "nearest", "", "nearest|zenith|nadir: magnetic-gg: boom to the zenith, the nadir, or whichever is nearer when the law switches from B-dot" },
	{ "controller", "gg_kp_1_s2", K_NUM, 0, 0, 1, "4e-6", "rad/s^2", "magnetic-gg: pointing gain per unit inertia, demand T = I (kp (a x d) - kd w_r)" },
	{ "controller", "gg_kd_1_s", K_NUM, 0, 0, 10, "2e-3", "1/s", "magnetic-gg: libration damping gain per unit inertia on the rate w_r relative to LVLH" },
	{ "controller", "gg_switch_rate_rad_s", K_NUM, 0, 0, 10, "2e-3", "rad/s", "magnetic-gg: B-dot until |w_r| falls below this, back to B-dot above twice this" },
	{ "controller", "gg_max_dipole_Am2", K_NUM, 0, 0, 1e6, "0", "A m^2", "magnetic-gg: the dipole is scaled as a whole so no axis exceeds this (0: no limit; the torquers still saturate per axis)" },
	{ "controller", "target_q_bi", K_VEC, 4, -1, 1, "1,0,0,0", "", "target attitude q_bi" },
	{ "controller", "path", K_PATH, 0, 0, 0, "", "", "shared object (law shared-object; also --controller)" },
	{ "controller", "config", K_STR, 0, 0, 0, "", "", "text handed to umbra_controller_init" },

	{ "sensors", "gyro_noise_rad_s", K_NUM, 0, 0, 1, "0", "rad/s", "gyro white noise per sample (1 sigma)" },
	{ "sensors", "gyro_bias_rad_s", K_VEC, 3, -1, 1, "0,0,0", "rad/s", "gyro constant bias" },
	{ "sensors", "gyro_bias_walk", K_NUM, 0, 0, 1, "0", "rad/s/sqrt(s)", "gyro bias random walk" },
	{ "sensors", "star_tracker_noise_rad", K_NUM, 0, 0, 1, "0", "rad", "star tracker noise per axis (1 sigma)" },
	{ "sensors", "sun_sensor_noise_rad", K_NUM, 0, 0, 1, "0", "rad", "Sun sensor noise per axis" },
	{ "sensors", "magnetometer_noise_T", K_NUM, 0, 0, 1, "0", "T", "magnetometer noise per axis" },
};
#define N_SCHEMA (sizeof schema / sizeof schema[0])
#define N_SCHEMA_MAX 256

/* Multi-body groups (issue 11; src/sim_multibody.c builds them), per
 * spacecraft and present only where the scenario gives them: [body:NAME]
 * (one body and the joint to its parent, in file order), [tank:NAME] (a
 * slosh model) and [multibody] (system-wide keys).  A NAME is letters,
 * digits, '_' and '-'; [body:NAME sat2] belongs to spacecraft sat2. */
static const struct key mb_schema[] = {
	{ "multibody", "los_b", K_VEC, 3, -1, 1, "0,0,1", "", "telescope line of sight, unit vector in hub axes (channel los_i)" },
	{ "multibody", "propellant_body", K_STR, 0, 0, 0, "hub", "", "hub, or the NAME of the rigid [body:NAME] carrying [thrusters] propellant_kg (a point mass at [thrusters] tank_position_m in that body's frame): its mass, centre of mass and inertia follow the propellant burnt" },
	{ "multibody", "joint_table_body", K_STR, 0, 0, 0, "", "", "the [body:NAME] whose joint angle the joint_angle axis of [spacecraft] srp_table / drag_table follows (tables of the rest of the mesh: umbra tables --part NAME --joint ... --joint-loads rest)" },

	{ "body", "parent", K_STR, 0, 0, 0, "hub", "", "hub, or the NAME of another [body:NAME]" },
	{ "body", "joint", K_ENUM, 0, 0, 0, "fixed", "", "fixed|revolute|prismatic|spherical|flexible: joint to the parent (flexible: an appendage clamped to it, in hybrid coordinates)" },
	{ "body", "mass_kg", K_NUM, 0, 0, 1e9, "0", "kg", "mass (0: a massless link); flexible: rigid mass of the appendage with modal_freq_hz" },
	{ "body", "com_m", K_VEC, 3, -1e4, 1e4, "0,0,0", "m", "centre of mass in the body frame (origin at the joint point)" },
	{ "body", "inertia_kgm2", K_LIST, 6, -1e12, 1e12, "0,0,0", "kg m^2", "Ixx,Iyy,Izz[,Ixy,Ixz,Iyz] about the body's centre of mass, body axes; positive definite when mass_kg > 0" },
	{ "body", "position_m", K_VEC, 3, -1e4, 1e4, "0,0,0", "m", "joint point in the parent frame (hub: hub body axes and origin)" },
	{ "body", "q_cp", K_VEC, 4, -1, 1, "1,0,0,0", "", "body-from-parent rotation at zero joint coordinate (Hamilton, scalar first)" },
	{ "body", "axis", K_VEC, 3, -1, 1, "0,0,1", "", "unit joint axis in the body frame (revolute, prismatic); flexible beam: its length axis" },
	{ "body", "stiffness", K_NUM, 0, 0, 1e12, "0", "N m/rad or N/m", "joint spring (spherical: per axis)" },
	{ "body", "damping", K_NUM, 0, 0, 1e12, "0", "N m s/rad or N s/m", "joint damper" },
	{ "body", "rest", K_NUM, 0, -1e6, 1e6, "0", "rad or m", "spring rest coordinate" },
	{ "body", "lower", K_NUM, 0, -1e6, 1e6, "0", "rad or m", "lower stop (stops off unless lower < upper)" },
	{ "body", "upper", K_NUM, 0, -1e6, 1e6, "0", "rad or m", "upper stop" },
	{ "body", "limit_stiffness", K_NUM, 0, 0, 1e12, "0", "N m/rad or N/m", "one-sided spring beyond a stop" },
	{ "body", "limit_damping", K_NUM, 0, 0, 1e12, "0", "N m s/rad or N s/m", "one-sided damper beyond a stop" },
	{ "body", "drive", K_ENUM, 0, 0, 0, "none", "", "none|angle|rate: revolute/prismatic joint driven by a motor following drive_values (angle: coordinate rad or m; rate: rad/s or m/s from 0 at t = 0) at drive_times_s, linear in between, held after the last" },
	{ "body", "drive_times_s", K_LIST, 64, 0, 1e10, "0", "s", "profile times, increasing" },
	{ "body", "drive_values", K_LIST, 64, -1e6, 1e6, "0", "rad, m, rad/s or m/s", "profile values, one per time" },
	{ "body", "motor_kp", K_NUM, 0, 0, 1e12, "0", "N m/rad or N/m", "motor position gain: tau = clamp(kp (x_c - x) + kd (x_c' - x'), +-motor_max)" },
	{ "body", "motor_kd", K_NUM, 0, 0, 1e12, "0", "N m s/rad or N s/m", "motor rate gain" },
	{ "body", "motor_max", K_NUM, 0, 0, 1e9, "0", "N m or N", "motor torque (force) limit, > 0 for a driven joint" },
	{ "body", "initial_pos", K_NUM, 0, -1e6, 1e6, "0", "rad or m", "revolute/prismatic: joint coordinate at the start" },
	{ "body", "srp_table", K_PATH, 0, 0, 0, "", "", "SRP table of the body's own facets (umbra tables --part NAME, optionally --joint over its joint angle): part frame = the mesh frame with every joint at zero; applied to the body" },
	{ "body", "drag_table", K_PATH, 0, 0, 0, "", "", "drag table of the body's own facets (as srp_table)" },
	{ "body", "modal_file", K_PATH, 0, 0, 0, "", "", "flexible: rigid mass properties and constrained modes from a modal data file (docs/modal-data.md)" },
	{ "body", "modal_freq_hz", K_LIST, 16, -1e9, 1e9, "", "Hz", "flexible: constrained (cantilever) mode frequencies, > 0, with mass_kg, com_m, inertia_kgm2" },
	{ "body", "modal_zeta", K_LIST, 16, 0, 10, "", "", "flexible: damping ratio of each mode (one per frequency)" },
	{ "body", "modal_partic", K_LIST, 96, -1e9, 1e9, "", "kg^0.5 m, kg^0.5", "flexible: participation rows, 6 per mode [rotation 3, translation 3] about the body origin, body axes (unit modal masses)" },
	{ "body", "beam_length_m", K_NUM, 0, 0, 1e4, "0", "m", "flexible: uniform cantilever beam generator: length along axis (0: not used)" },
	{ "body", "beam_mass_kg", K_NUM, 0, 0, 1e9, "0", "kg", "beam total mass" },
	{ "body", "beam_ei_Nm2", K_NUM, 0, 0, 1e15, "0", "N m^2", "beam bending stiffness EI" },
	{ "body", "beam_modes", K_INT, 0, 1, 10, "2", "", "beam bending modes kept" },
	{ "body", "beam_zeta", K_NUM, 0, 0, 10, "0.005", "", "beam modal damping ratio" },
	{ "body", "bend_axis", K_VEC, 3, -1, 1, "1,0,0", "", "beam deflection direction, unit, orthogonal to axis (body frame)" },

	{ "tank", "parent", K_STR, 0, 0, 0, "hub", "", "hub, or the NAME of a [body:NAME] carrying the tank" },
	{ "tank", "model", K_ENUM, 0, 0, 0, "pendulum", "", "pendulum|spring: equivalent slosh model (two-axis pendulum, or a mass on two lateral springs)" },
	{ "tank", "position_m", K_VEC, 3, -1e4, 1e4, "0,0,0", "m", "pendulum hinge point or spring rest point in the parent frame" },
	{ "tank", "direction", K_VEC, 3, -1, 1, "0,0,1", "", "unit rest direction in the parent frame: the acceleration felt by the liquid (from hinge to mass)" },
	{ "tank", "fill_fraction", K_NUM, 0, 0, 1, "0.5", "", "fill fraction at which the slosh parameters are interpolated" },
	{ "tank", "fill_points", K_LIST, 32, 0, 1, "", "", "fill fractions of the parameter lists, increasing (empty: one value each)" },
	{ "tank", "slosh_mass_kg", K_LIST, 32, 0, 1e9, "", "kg", "moving slosh mass at each fill point (> 0; the fixed liquid belongs to the hub's mass)" },
	{ "tank", "length_m", K_LIST, 32, 0, 1e4, "", "m", "pendulum length at each fill point (pendulum)" },
	{ "tank", "stiffness_N_m", K_LIST, 32, 0, 1e12, "", "N/m", "lateral spring stiffness at each fill point (spring)" },
	{ "tank", "damping", K_NUM, 0, 0, 1e12, "0", "N m s/rad or N s/m", "slosh damping of each axis (pendulum: N m s/rad; spring: N s/m)" },
};

/* The mb_schema group of a base ("body:panel1" -> "body"), or NULL. */
static const char *mb_group(const char *base)
{
	if (!strcmp(base, "multibody"))
		return "multibody";
	if (g_str_has_prefix(base, "body:"))
		return "body";
	if (g_str_has_prefix(base, "tank:"))
		return "tank";
	return NULL;
}

/* Whether the NAME of a [body:NAME] / [tank:NAME] base is valid. */
static int mb_name_ok(const char *base)
{
	const char *c = strchr(base, ':');
	if (!c)
		return 1;
	if (!c[1])
		return 0;
	for (c++; *c; c++)
		if (!g_ascii_isalnum(*c) && *c != '_' && *c != '-')
			return 0;
	return 1;
}

static const char *const per_sc_groups[] = { "spacecraft", "orbit", "attitude", "wheels", "controller", "sensors" };
static const char *const global_groups[] = { "simulation", "environment", "output" };

/* Component groups ([star_tracker], ...) are per spacecraft and optional:
 * a component exists on a spacecraft when its group is present. */
static int is_component(const char *base)
{
	return umb_comp_type_find(base) != NULL;
}

static int is_per_sc(const char *base)
{
	for (size_t i = 0; i < G_N_ELEMENTS(per_sc_groups); i++)
		if (!strcmp(base, per_sc_groups[i]))
			return 1;
	return is_component(base) || mb_group(base);
}

static int is_global(const char *base)
{
	for (size_t i = 0; i < G_N_ELEMENTS(global_groups); i++)
		if (!strcmp(base, global_groups[i]))
			return 1;
	return 0;
}

/* A component parameter as a schema entry. */
static void param_key(const char *group, const struct umb_param *p, struct key *k)
{
	static const enum ktype map[] = { [UMB_PARAM_NUM] = K_NUM, [UMB_PARAM_INT] = K_INT,
					  [UMB_PARAM_BOOL] = K_BOOL, [UMB_PARAM_ENUM] = K_ENUM,
					  [UMB_PARAM_VEC] = K_VEC, [UMB_PARAM_PATH] = K_PATH,
					  [UMB_PARAM_LIST] = K_LIST };
	k->group = group;
	k->key = p->key;
	k->type = map[p->type];
	k->n = p->n;
	k->min = p->min;
	k->max = p->max;
	k->def = p->def;
	k->unit = p->unit;
	k->doc = p->doc;
}

/* The schema entry of base/key (static schema or a component's table;
 * component entries are built in *buf), or NULL. */
static const struct key *find_key(const char *base, const char *key, struct key *buf)
{
	const struct umb_comp_type *t;
	for (size_t i = 0; i < N_SCHEMA; i++)
		if (!strcmp(schema[i].group, base) && !strcmp(schema[i].key, key))
			return &schema[i];
	if (mb_group(base))
		for (size_t i = 0; i < G_N_ELEMENTS(mb_schema); i++)
			if (!strcmp(mb_schema[i].group, mb_group(base)) && !strcmp(mb_schema[i].key, key))
				return &mb_schema[i];
	t = umb_comp_type_find(base);
	for (size_t i = 0; t && i < t->n_params; i++)
		if (!strcmp(t->params[i].key, key)) {
			param_key(t->name, &t->params[i], buf);
			return buf;
		}
	return NULL;
}

/* Split "orbit sat2" into base "orbit" and name "sat2" (g_free both); the
 * name is trimmed, so "[orbit  sat2 ]" is the group of spacecraft "sat2". */
static void split_group(const char *group, char **base, char **name)
{
	const char *sp = strpbrk(group, " \t");
	if (sp) {
		*base = g_strndup(group, (gsize)(sp - group));
		*name = g_strstrip(g_strdup(sp + 1));
	} else {
		*base = g_strdup(group);
		*name = g_strdup("");
	}
}

static char *group_name(const char *base, const char *name)
{
	return name && *name ? g_strdup_printf("%s %s", base, name) : g_strdup(base);
}

/* The normalised form of a group header's text ("spacecraft  a " -> "spacecraft a"). */
static char *norm_group(const char *group)
{
	char *t = g_strstrip(g_strdup(group)), *base, *name, *n;
	split_group(t, &base, &name);
	n = group_name(base, name);
	g_free(t);
	g_free(base);
	g_free(name);
	return n;
}

/* Where each group and key of a scenario came from: line numbers of the
 * file, or the --set option that made it. */
struct srcmap {
	const char *path;
	GHashTable *lines;  /* "group" or "group\nkey" -> line (GINT_TO_POINTER), 0: --set */
	GHashTable *sets;   /* "group\nkey" -> the --set text */
	char buf[1024];
};

static void srcmap_init(struct srcmap *m, const char *path)
{
	m->path = path;
	m->lines = g_hash_table_new_full(g_str_hash, g_str_equal, g_free, NULL);
	m->sets = g_hash_table_new_full(g_str_hash, g_str_equal, g_free, g_free);
}

static void srcmap_finish(struct srcmap *m)
{
	g_hash_table_destroy(m->lines);
	g_hash_table_destroy(m->sets);
}

/* "file:LINE", "--set 'g.k=v'" or "file": the place to name in an error. */
static const char *where(struct srcmap *m, const char *group, const char *key)
{
	char *k = key ? g_strdup_printf("%s\n%s", group, key) : g_strdup(group);
	const char *set = g_hash_table_lookup(m->sets, k);
	gpointer line;
	if (set)
		snprintf(m->buf, sizeof m->buf, "--set '%s'", set);
	else if (g_hash_table_lookup_extended(m->lines, k, NULL, &line) && GPOINTER_TO_INT(line) > 0)
		snprintf(m->buf, sizeof m->buf, "%s:%d", m->path, GPOINTER_TO_INT(line));
	else
		snprintf(m->buf, sizeof m->buf, "%s", m->path);
	g_free(k);
	return m->buf;
}

/* Edit distance of two short names (Levenshtein, for "did you mean"). */
static size_t edit_distance(const char *a, const char *b)
{
	size_t la = strlen(a), lb = strlen(b), row[64], prev, t;
	if (la >= 63 || lb >= 63)
		return 99;
	for (size_t j = 0; j <= lb; j++)
		row[j] = j;
	for (size_t i = 1; i <= la; i++) {
		prev = row[0];
		row[0] = i;
		for (size_t j = 1; j <= lb; j++) {
			t = row[j];
			row[j] = MIN(MIN(row[j] + 1, row[j - 1] + 1), prev + (a[i - 1] != b[j - 1]));
			prev = t;
		}
	}
	return row[lb];
}

/* " (did you mean 'x'?)" for the closest of the candidates within a third of
 * the name's length (at least 2 edits), or "". */
static const char *close_match(const char *name, const char *const *cand, size_t n, char *buf, size_t len)
{
	size_t best = 99, limit = MAX(2, strlen(name) / 3);
	const char *hit = NULL;
	for (size_t i = 0; i < n; i++) {
		size_t d = edit_distance(name, cand[i]);
		if (d < best && d <= limit) {
			best = d;
			hit = cand[i];
		}
	}
	if (hit)
		snprintf(buf, len, " (did you mean '%s'?)", hit);
	else
		*buf = '\0';
	return buf;
}

static const char *key_hint(const char *base, const char *key, char *buf, size_t len)
{
	const char *cand[N_SCHEMA_MAX];
	size_t n = 0;
	const struct umb_comp_type *t = umb_comp_type_find(base);
	for (size_t i = 0; i < N_SCHEMA; i++)
		if (!strcmp(schema[i].group, base) && n < N_SCHEMA_MAX)
			cand[n++] = schema[i].key;
	for (size_t i = 0; t && i < t->n_params && n < N_SCHEMA_MAX; i++)
		cand[n++] = t->params[i].key;
	for (size_t i = 0; mb_group(base) && i < G_N_ELEMENTS(mb_schema) && n < N_SCHEMA_MAX; i++)
		if (!strcmp(mb_schema[i].group, mb_group(base)))
			cand[n++] = mb_schema[i].key;
	return close_match(key, cand, n, buf, len);
}

static const char *group_hint(const char *base, char *buf, size_t len)
{
	const char *cand[N_SCHEMA_MAX];
	size_t n = 0, n_types;
	const struct umb_comp_type *const *types = umb_comp_types(&n_types);
	for (size_t i = 0; i < G_N_ELEMENTS(per_sc_groups); i++)
		cand[n++] = per_sc_groups[i];
	for (size_t i = 0; i < G_N_ELEMENTS(global_groups); i++)
		cand[n++] = global_groups[i];
	for (size_t i = 0; i < n_types && n < N_SCHEMA_MAX; i++)
		cand[n++] = types[i]->name;
	return close_match(base, cand, n, buf, len);
}

/* Read the text's layout: the line of every group and key (under the
 * normalised group name), refusing duplicates, which GLib would merge or
 * keep the last of silently; two headers of one spacecraft that differ only
 * by spaces ("[spacecraft a]", "[spacecraft  a]") are duplicates too. */
static enum umb_status scan_text(const char *text, struct srcmap *m, struct umb_err *err)
{
	char **lines = g_strsplit(text, "\n", -1);
	char *cur = g_strdup("");
	enum umb_status st = UMB_OK;

	for (int i = 0; lines[i] && !st; i++) {
		char *l = g_strstrip(g_strdup(lines[i]));
		if (*l == '[') {
			char *end = strchr(l, ']');
			char *raw = end ? g_strndup(l + 1, (gsize)(end - l - 1)) : g_strdup(l + 1);
			gpointer prev;
			g_free(cur);
			cur = norm_group(raw);
			if (!*cur)
				st = umb_err_set(err, UMB_ERR_PARSE, "%s:%d: group header [%s] has no name", m->path, i + 1,
						 raw);
			else if (g_hash_table_lookup_extended(m->lines, cur, NULL, &prev))
				st = umb_err_set(err, UMB_ERR_PARSE, "%s:%d: duplicate group [%s] (first at line %d)", m->path,
						 i + 1, raw, GPOINTER_TO_INT(prev));
			else
				g_hash_table_insert(m->lines, g_strdup(cur), GINT_TO_POINTER(i + 1));
			g_free(raw);
		} else if (*l && *l != '#' && *l != ';') {
			char *eq = strchr(l, '=');
			if (eq) {
				char *k = g_strstrip(g_strndup(l, (gsize)(eq - l)));
				char *full = g_strdup_printf("%s\n%s", cur, k);
				gpointer prev;
				if (g_hash_table_lookup_extended(m->lines, full, NULL, &prev))
					st = umb_err_set(err, UMB_ERR_PARSE, "%s:%d: [%s] duplicate key '%s' (first at line %d)",
							 m->path, i + 1, cur, k, GPOINTER_TO_INT(prev));
				else
					g_hash_table_insert(m->lines, full, GINT_TO_POINTER(i + 1)), full = NULL;
				g_free(full);
				g_free(k);
			} else {
				st = umb_err_set(err, UMB_ERR_PARSE, "%s:%d: '%s' is neither a [group], a key = value "
						 "nor a # comment", m->path, i + 1, l);
			}
		}
		g_free(l);
	}
	g_free(cur);
	g_strfreev(lines);
	return st;
}

/* A copy of kf with every group under its normalised name. */
static GKeyFile *normalised(GKeyFile *kf)
{
	GKeyFile *out = g_key_file_new();
	gsize ng;
	char **groups = g_key_file_get_groups(kf, &ng);
	for (gsize g = 0; g < ng; g++) {
		char *ng_name = norm_group(groups[g]), **keys = g_key_file_get_keys(kf, groups[g], NULL, NULL);
		for (int k = 0; keys && keys[k]; k++) {
			char *v = g_key_file_get_value(kf, groups[g], keys[k], NULL);
			g_key_file_set_value(out, ng_name, keys[k], v ? v : "");
			g_free(v);
		}
		if (!keys || !keys[0]) /* keep empty groups: they must still be known */
			g_key_file_set_value(out, ng_name, "x", ""), g_key_file_remove_key(out, ng_name, "x", NULL);
		g_strfreev(keys);
		g_free(ng_name);
	}
	g_strfreev(groups);
	return out;
}

static int parse_num(const char *s, double *v)
{
	char *end;
	errno = 0;
	*v = g_ascii_strtod(s, &end);
	while (*end == ' ' || *end == '\t')
		end++;
	return end != s && *end == '\0' && errno == 0 && isfinite(*v);
}

/* Number list "a,b,c" -> count, or -1 on a bad element. */
static int parse_list(const char *s, double *out, int max)
{
	char **parts;
	int n = 0;
	if (!*s)
		return 0;
	parts = g_strsplit(s, ",", -1);
	for (int i = 0; parts[i]; i++) {
		double v;
		if (n >= max || !parse_num(g_strstrip(parts[i]), &v)) {
			g_strfreev(parts);
			return -1;
		}
		out[n++] = v;
	}
	g_strfreev(parts);
	return n;
}

/* Validate one value against its schema entry. */
static enum umb_status check_value(const struct key *k, const char *group, const char *value,
				   const char *path, struct umb_err *err)
{
	double v, list[128];
	int n;
	switch (k->type) {
	case K_NUM:
		if (!parse_num(value, &v))
			return umb_err_set(err, UMB_ERR_INVALID, "%s: [%s] %s = '%s': not a number", path, group, k->key, value);
		if (v < k->min || v > k->max)
			return umb_err_set(err, UMB_ERR_RANGE, "%s: [%s] %s = %g: outside [%g, %g] %s", path, group, k->key,
					   v, k->min, k->max, k->unit);
		break;
	case K_INT:
		if (!parse_num(value, &v) || v != floor(v))
			return umb_err_set(err, UMB_ERR_INVALID, "%s: [%s] %s = '%s': not an integer", path, group, k->key, value);
		if (v < k->min || v > k->max)
			return umb_err_set(err, UMB_ERR_RANGE, "%s: [%s] %s = %g: outside [%g, %g]", path, group, k->key, v,
					   k->min, k->max);
		break;
	case K_BOOL:
		if (strcmp(value, "true") && strcmp(value, "false"))
			return umb_err_set(err, UMB_ERR_INVALID, "%s: [%s] %s = '%s': must be true or false", path, group,
					   k->key, value);
		break;
	case K_ENUM: {
		const char *colon = strchr(k->doc, ':');
		char *choices = g_strndup(k->doc, colon ? (gsize)(colon - k->doc) : strlen(k->doc));
		char **c = g_strsplit(choices, "|", -1);
		int ok = 0;
		for (int i = 0; c[i]; i++)
			ok |= !strcmp(c[i], value);
		g_strfreev(c);
		if (!ok) {
			enum umb_status st = umb_err_set(err, UMB_ERR_INVALID, "%s: [%s] %s = '%s': must be one of %s", path,
							 group, k->key, value, choices);
			g_free(choices);
			return st;
		}
		g_free(choices);
		break;
	}
	case K_VEC:
	case K_LIST:
		n = parse_list(value, list, k->type == K_VEC ? k->n : k->n);
		if (n < 0 || (k->type == K_VEC && n != k->n))
			return umb_err_set(err, UMB_ERR_INVALID, "%s: [%s] %s = '%s': expected %s%d comma-separated numbers",
					   path, group, k->key, value, k->type == K_VEC ? "" : "at most ", k->n);
		for (int i = 0; i < n; i++)
			if (list[i] < k->min || list[i] > k->max)
				return umb_err_set(err, UMB_ERR_RANGE, "%s: [%s] %s: element %d = %g outside [%g, %g] %s", path,
						   group, k->key, i + 1, list[i], k->min, k->max, k->unit);
		break;
	case K_UTC: {
		struct umb_utc_cal cal;
		struct umb_err e2 = { 0 };
		if (umb_time_parse_utc(value, &cal, &e2))
			return umb_err_set(err, UMB_ERR_INVALID, "%s: [%s] %s = '%s': %s", path, group, k->key, value, e2.msg);
		break;
	}
	case K_STR:
	case K_PATH:
		break;
	}
	return UMB_OK;
}

/* A key name as GLib accepts it and as the schema spells keys. */
static int valid_key_name(const char *k)
{
	if (!*k)
		return 0;
	for (; *k; k++)
		if (!g_ascii_isalnum(*k) && *k != '_')
			return 0;
	return 1;
}

/* A group's text as a scenario header may hold it: no brackets, no control
 * characters (GLib refuses such a group name). */
static int valid_group_text(const char *g)
{
	for (; *g; g++)
		if (*g == '[' || *g == ']' || g_ascii_iscntrl(*g))
			return 0;
	return 1;
}

/* --set "group.key=value" (group may name a spacecraft: "orbit sat2.a_m=7e6");
 * anything else is refused rather than left to GLib, which drops a key with
 * spaces or odd characters with a warning. */
static enum umb_status apply_override(GKeyFile *kf, const char *ov, struct srcmap *m, struct umb_err *err)
{
	const char *eq = strchr(ov, '='), *dot;
	char *lhs, *group, *key, *full;
	enum umb_status st = UMB_OK;
	if (!eq)
		return umb_err_set(err, UMB_ERR_INVALID, "--set '%s': expected group.key=value", ov);
	lhs = g_strndup(ov, (gsize)(eq - ov));
	dot = strrchr(lhs, '.');
	if (!dot || dot == lhs || !dot[1]) {
		g_free(lhs);
		return umb_err_set(err, UMB_ERR_INVALID, "--set '%s': expected group.key=value", ov);
	}
	group = g_strndup(lhs, (gsize)(dot - lhs));
	key = g_strdup(dot + 1);
	if (!valid_key_name(key))
		st = umb_err_set(err, UMB_ERR_INVALID, "--set '%s': key '%s' is not a key name (letters, digits and _ "
				 "only, no spaces around it)", ov, key);
	else if (g_ascii_isspace(*group) || g_ascii_isspace(group[strlen(group) - 1]))
		st = umb_err_set(err, UMB_ERR_INVALID, "--set '%s': group '%s' has spaces around it", ov, group);
	else if (!valid_group_text(group))
		st = umb_err_set(err, UMB_ERR_INVALID, "--set '%s': group '%s' holds '[', ']' or a control character",
				 ov, group);
	if (!st) {
		char *ng = norm_group(group);
		g_key_file_set_value(kf, ng, key, eq + 1);
		full = g_strdup_printf("%s\n%s", ng, key);
		g_hash_table_replace(m->sets, full, g_strdup(ov));
		if (!g_hash_table_contains(m->lines, ng))
			g_hash_table_insert(m->lines, g_strdup(ng), GINT_TO_POINTER(0));
		if (!g_hash_table_lookup(m->sets, ng))
			g_hash_table_insert(m->sets, g_strdup(ng), g_strdup(ov));
		g_free(ng);
	}
	g_free(group);
	g_free(key);
	g_free(lhs);
	return st;
}

/* Collect spacecraft names from the per-spacecraft groups (already
 * normalised); a name must be usable in a file name. */
static enum umb_status spacecraft_names(GKeyFile *kf, struct srcmap *m, char ***out, struct umb_err *err)
{
	gsize ng;
	char **groups = g_key_file_get_groups(kf, &ng);
	GPtrArray *names = g_ptr_array_new();
	enum umb_status st = UMB_OK;
	for (gsize i = 0; i < ng && !st; i++) {
		char *base, *name;
		split_group(groups[i], &base, &name);
		if (!strcmp(base, "spacecraft")) {
			for (const char *c = name; *c && !st; c++)
				if (*c == '/' || *c == '\\' || g_ascii_iscntrl(*c))
					st = umb_err_set(err, UMB_ERR_INVALID, "%s: [%s]: a spacecraft name names its output file: "
							 "no '/', '\\' or control characters", where(m, groups[i], NULL), groups[i]);
			if (!st && (!strcmp(name, ".") || !strcmp(name, "..")))
				st = umb_err_set(err, UMB_ERR_INVALID, "%s: [%s]: '%s' is not a spacecraft name",
						 where(m, groups[i], NULL), groups[i], name);
			g_ptr_array_add(names, name);
			name = NULL;
		}
		g_free(base);
		g_free(name);
	}
	g_strfreev(groups);
	g_ptr_array_add(names, NULL);
	*out = (char **)g_ptr_array_free(names, FALSE);
	return st;
}

/* [dispersion] of umbra mc: key "GROUP.KEY" names a number key of the schema
 * (number, numbers or number list), value "normal|uniform, [MEAN,] SPREAD" with
 * SPREAD >= 0 (normal: 1 sigma; uniform: half-width) and MEAN the centre (default:
 * the key's own value).  Parsed into d when not NULL (g_free d->group, d->key). */
static enum umb_status parse_dispersion(const char *target, const char *value, const char *at,
					struct scenario_dispersion *d, struct umb_err *err)
{
	const char *dot = strrchr(target, '.');
	char *grp = NULL, *base = NULL, *name = NULL, **f = NULL;
	struct key kb;
	const struct key *k = NULL;
	enum umb_status st = UMB_OK;
	double v[2];
	int nf = 0;

	if (!dot || dot == target || !dot[1] || !valid_key_name(dot + 1)) {
		st = umb_err_set(err, UMB_ERR_INVALID, "%s: [dispersion] %s: expected GROUP.KEY (e.g. spacecraft.mass_kg)",
				 at, target);
		goto out;
	}
	grp = g_strndup(target, (gsize)(dot - target));
	split_group(grp, &base, &name);
	if (!(is_global(base) || is_per_sc(base)) || !strcmp(base, "dispersion") || !(k = find_key(base, dot + 1, &kb))) {
		st = umb_err_set(err, UMB_ERR_INVALID, "%s: [dispersion] %s: unknown key '%s' of group [%s]", at, target,
				 dot + 1, grp);
		goto out;
	}
	if (k->type != K_NUM && k->type != K_VEC && k->type != K_LIST) {
		st = umb_err_set(err, UMB_ERR_INVALID, "%s: [dispersion] %s: [%s] %s is not a number key", at, target, grp,
				 dot + 1);
		goto out;
	}
	f = g_strsplit(value, ",", -1);
	nf = (int)g_strv_length(f);
	for (int i = 0; i < nf; i++)
		g_strstrip(f[i]);
	if (nf < 2 || nf > 3 || (strcmp(f[0], "normal") && strcmp(f[0], "uniform"))) {
		st = umb_err_set(err, UMB_ERR_INVALID, "%s: [dispersion] %s = '%s': expected normal|uniform, [MEAN,] SPREAD",
				 at, target, value);
		goto out;
	}
	for (int i = 1; i < nf; i++)
		if (!parse_num(f[i], &v[i - 1])) {
			st = umb_err_set(err, UMB_ERR_INVALID, "%s: [dispersion] %s: '%s' is not a number", at, target, f[i]);
			goto out;
		}
	if (!(v[nf - 2] >= 0)) {
		st = umb_err_set(err, UMB_ERR_RANGE, "%s: [dispersion] %s: spread %g is negative", at, target, v[nf - 2]);
		goto out;
	}
	if (d) {
		d->group = norm_group(grp);
		d->key = g_strdup(dot + 1);
		d->uniform = !strcmp(f[0], "uniform");
		d->has_mean = nf == 3;
		d->mean = nf == 3 ? v[0] : 0;
		d->spread = v[nf - 2];
	}
out:
	g_strfreev(f);
	g_free(grp);
	g_free(base);
	g_free(name);
	return st;
}

struct scenario_dispersion *scenario_dispersions(const struct scenario *sc, size_t *n)
{
	gsize nk = 0;
	char **keys = g_key_file_get_keys(sc->kf, "dispersion", &nk, NULL);
	struct scenario_dispersion *d = g_new0(struct scenario_dispersion, nk + 1);
	*n = 0;
	for (gsize k = 0; k < nk; k++) {
		char *v = g_key_file_get_value(sc->kf, "dispersion", keys[k], NULL);
		if (parse_dispersion(keys[k], v, sc->path, &d[*n], NULL) == UMB_OK)
			(*n)++; /* validated by scenario_load */
		g_free(v);
	}
	g_strfreev(keys);
	return d;
}

void scenario_dispersions_free(struct scenario_dispersion *d, size_t n)
{
	for (size_t i = 0; d && i < n; i++) {
		g_free(d[i].group);
		g_free(d[i].key);
	}
	g_free(d);
}

enum umb_status scenario_load(const char *path, char *const *overrides, struct scenario *sc,
			      struct umb_err *err)
{
	GKeyFile *raw = g_key_file_new(), *in = NULL, *eff = NULL;
	GError *gerr = NULL;
	char *text = NULL, **groups = NULL, hint[128];
	gsize len, ng;
	enum umb_status st = UMB_OK;
	struct srcmap m;

	memset(sc, 0, sizeof *sc);
	srcmap_init(&m, path);
	if (!g_file_get_contents(path, &text, &len, &gerr)) {
		st = umb_err_set(err, UMB_ERR_IO, "%s: %s", path, gerr->message);
		goto out;
	}
	if ((st = scan_text(text, &m, err)))
		goto out;
	if (!g_key_file_load_from_data(raw, text, len, G_KEY_FILE_NONE, &gerr)) {
		st = umb_err_set(err, UMB_ERR_PARSE, "%s: %s", path, gerr->message);
		goto out;
	}
	in = normalised(raw);
	for (int i = 0; overrides && overrides[i]; i++)
		if ((st = apply_override(in, overrides[i], &m, err)))
			goto out;

	/* every group and key must be known and valid */
	groups = g_key_file_get_groups(in, &ng);
	for (gsize g = 0; g < ng; g++) {
		char *base, *name, **keys;
		gsize nk;
		split_group(groups[g], &base, &name);
		if (!strcmp(base, "dispersion") && !*name) {
			/* umbra mc's dispersions: keys name other groups' keys */
			keys = g_key_file_get_keys(in, groups[g], &nk, NULL);
			for (gsize k = 0; keys && k < nk && !st; k++) {
				char *v = g_key_file_get_value(in, groups[g], keys[k], NULL);
				st = parse_dispersion(keys[k], g_strstrip(v), where(&m, groups[g], keys[k]), NULL, err);
				g_free(v);
			}
			g_strfreev(keys);
			g_free(base);
			g_free(name);
			if (st)
				goto out;
			continue;
		}
		if (mb_group(base) && !mb_name_ok(base)) {
			st = umb_err_set(err, UMB_ERR_INVALID, "%s: [%s]: a body or tank name is letters, digits, '_' and "
					 "'-' ([body:panel1])", where(&m, groups[g], NULL), groups[g]);
		} else if (!is_global(base) && !is_per_sc(base)) {
			st = umb_err_set(err, UMB_ERR_INVALID, "%s: unknown group [%s]%s", where(&m, groups[g], NULL),
					 groups[g], group_hint(base, hint, sizeof hint));
		} else if (is_global(base) && *name) {
			st = umb_err_set(err, UMB_ERR_INVALID, "%s: group [%s] takes no name", where(&m, groups[g], NULL),
					 groups[g]);
		} else if (is_per_sc(base) && strcmp(base, "spacecraft")) {
			char *scg = group_name("spacecraft", name);
			if (!g_key_file_has_group(in, scg))
				st = umb_err_set(err, UMB_ERR_INVALID, "%s: group [%s] has no [%s]", where(&m, groups[g], NULL),
						 groups[g], scg);
			g_free(scg);
		}
		keys = st ? NULL : g_key_file_get_keys(in, groups[g], &nk, NULL);
		for (gsize k = 0; keys && k < nk && !st; k++) {
			struct key kb;
			const struct key *s = find_key(base, keys[k], &kb);
			char *v = g_key_file_get_value(in, groups[g], keys[k], NULL);
			if (!s)
				st = umb_err_set(err, UMB_ERR_INVALID, "%s: [%s] unknown key '%s'%s", where(&m, groups[g], keys[k]),
						 groups[g], keys[k], key_hint(base, keys[k], hint, sizeof hint));
			else
				st = check_value(s, groups[g], g_strstrip(v), where(&m, groups[g], keys[k]), err);
			g_free(v);
		}
		g_strfreev(keys);
		g_free(base);
		g_free(name);
		if (st)
			goto out;
	}

	/* effective configuration: schema order, defaults filled in */
	if ((st = spacecraft_names(in, &m, &sc->names, err)))
		goto out;
	if (!sc->names[0]) {
		st = umb_err_set(err, UMB_ERR_INVALID, "%s: missing group [spacecraft]", path);
		goto out;
	}
	eff = g_key_file_new();
	for (size_t i = 0; i < N_SCHEMA && !st; i++) {
		const struct key *k = &schema[i];
		int per = is_per_sc(k->group);
		for (int j = 0; (per ? sc->names[j] != NULL : j == 0) && !st; j++) {
			char *grp = group_name(k->group, per ? sc->names[j] : "");
			char *v = g_key_file_get_value(in, grp, k->key, NULL);
			if (v)
				g_strstrip(v);
			if (!v && !k->def) {
				int need = !per || !strcmp(k->group, "spacecraft");
				if (need)
					st = umb_err_set(err, UMB_ERR_INVALID, "%s: [%s] missing required key '%s' (%s%s%s)",
							 where(&m, grp, NULL), grp, k->key, k->doc, *k->unit ? ", " : "", k->unit);
			}
			if (!st)
				g_key_file_set_value(eff, grp, k->key, v ? v : (k->def ? k->def : ""));
			g_free(v);
			g_free(grp);
		}
	}
	if (st)
		goto out;
	/* component groups: only where present, every key filled in */
	{
		size_t n_types;
		const struct umb_comp_type *const *types = umb_comp_types(&n_types);
		for (size_t t = 0; t < n_types; t++)
			for (int j = 0; sc->names[j]; j++) {
				char *grp = group_name(types[t]->name, sc->names[j]);
				for (size_t i = 0; g_key_file_has_group(in, grp) && i < types[t]->n_params; i++) {
					const struct umb_param *p = &types[t]->params[i];
					char *v = g_key_file_get_value(in, grp, p->key, NULL);
					g_key_file_set_value(eff, grp, p->key, v ? g_strstrip(v) : p->def);
					g_free(v);
				}
				g_free(grp);
			}
	}
	/* multi-body groups: only where present (file order), every key filled in */
	{
		char **gl = g_key_file_get_groups(in, NULL);
		for (int g = 0; gl && gl[g]; g++) {
			char *base, *name;
			split_group(gl[g], &base, &name);
			for (size_t i = 0; mb_group(base) && i < G_N_ELEMENTS(mb_schema); i++) {
				const struct key *k = &mb_schema[i];
				char *v;
				if (strcmp(k->group, mb_group(base)))
					continue;
				v = g_key_file_get_value(in, gl[g], k->key, NULL);
				g_key_file_set_value(eff, gl[g], k->key, v ? g_strstrip(v) : k->def);
				g_free(v);
			}
			g_free(base);
			g_free(name);
		}
		g_strfreev(gl);
	}
	/* [dispersion] as given (umbra sim ignores it, umbra mc draws from it) */
	{
		char **keys = g_key_file_get_keys(in, "dispersion", NULL, NULL);
		for (int k = 0; keys && keys[k]; k++) {
			char *v = g_key_file_get_value(in, "dispersion", keys[k], NULL);
			g_key_file_set_value(eff, "dispersion", keys[k], g_strstrip(v));
			g_free(v);
		}
		g_strfreev(keys);
	}
	if (st)
		goto out; /* a missing required key: nothing of eff is handed out */
	sc->kf = eff;
	eff = NULL;
	sc->given = in;
	in = NULL;
	sc->path = g_strdup(path);
	sc->dir = g_path_get_dirname(path);
	{
		char *canon = scenario_to_text(sc);
		uint8_t dig[32];
		umb_sha256(canon, strlen(canon), dig);
		umb_sha256_hex(dig, sc->hash);
		g_free(canon);
	}
out:
	if (st) {
		g_strfreev(sc->names);
		sc->names = NULL;
	}
	if (gerr)
		g_error_free(gerr);
	if (eff)
		g_key_file_free(eff);
	if (in)
		g_key_file_free(in);
	g_strfreev(groups);
	g_key_file_free(raw);
	g_free(text);
	srcmap_finish(&m);
	return st;
}

void scenario_finish(struct scenario *sc)
{
	if (sc->kf)
		g_key_file_free(sc->kf);
	if (sc->given)
		g_key_file_free(sc->given);
	g_free(sc->path);
	g_free(sc->dir);
	g_strfreev(sc->names);
	memset(sc, 0, sizeof *sc);
}

char *scenario_to_text(const struct scenario *sc)
{
	GString *s = g_string_new("");
	gsize ng;
	char **groups = g_key_file_get_groups(sc->kf, &ng);
	for (gsize g = 0; g < ng; g++) {
		char *base, *name;
		gsize nk;
		char **keys = g_key_file_get_keys(sc->kf, groups[g], &nk, NULL);
		split_group(groups[g], &base, &name);
		g_string_append_printf(s, "%s[%s]\n", g ? "\n" : "", groups[g]);
		for (gsize k = 0; k < nk; k++) {
			struct key kb;
			const struct key *d = find_key(base, keys[k], &kb);
			char *v = g_key_file_get_value(sc->kf, groups[g], keys[k], NULL);
			g_string_append_printf(s, "%s = %s", keys[k], v);
			if (d && *d->unit)
				g_string_append_printf(s, "   # %s", d->unit);
			g_string_append_c(s, '\n');
			g_free(v);
		}
		g_strfreev(keys);
		g_free(base);
		g_free(name);
	}
	g_strfreev(groups);
	return g_string_free(s, FALSE);
}

static void print_key(FILE *f, const struct key *k, const char *last)
{
	static const char *const tname[] = { "number", "integer", "true/false", "text", "choice", "numbers",
					     "number list", "path", "UTC time" };
	char range[64] = "", count[16] = "";
	if (k->type == K_NUM || k->type == K_INT || k->type == K_VEC || k->type == K_LIST)
		umb_snprintf_c(range, sizeof range, "%g .. %g", k->min, k->max);
	if (k->type == K_VEC)
		snprintf(count, sizeof count, " (%d)", k->n);
	fprintf(f, "| %s | `%s` | %s%s | %s | %s | %s | %s |\n", strcmp(last, k->group) ? k->group : "", k->key,
		tname[k->type], count, range,
		k->def ? (*k->def ? k->def : "(empty)") : "**required**", k->unit, k->doc);
}

void scenario_print_schema(FILE *f)
{
	const char *last = "";
	size_t n_types;
	const struct umb_comp_type *const *types = umb_comp_types(&n_types);
	fprintf(f, "| group | key | type | range | default | unit | meaning |\n|---|---|---|---|---|---|---|\n");
	for (size_t i = 0; i < N_SCHEMA; i++) {
		print_key(f, &schema[i], last);
		last = schema[i].group;
	}
	for (size_t i = 0; i < G_N_ELEMENTS(mb_schema); i++) {
		struct key k = mb_schema[i];
		k.group = !strcmp(k.group, "body") ? "body:NAME" : !strcmp(k.group, "tank") ? "tank:NAME" : k.group;
		print_key(f, &k, last);
		last = k.group;
	}
	for (size_t t = 0; t < n_types; t++)
		for (size_t i = 0; i < types[t]->n_params; i++) {
			struct key k;
			param_key(types[t]->name, &types[t]->params[i], &k);
			print_key(f, &k, last);
			last = types[t]->name;
		}	fprintf(f, "| dispersion | `GROUP.KEY` | text |  |  |  | umbra mc only: normal|uniform, [MEAN,] SPREAD (SPREAD >= 0: "
		   "1 sigma, or the half-width; MEAN default: the key's value, each element of a list drawn apart) "
		   "for a number key of the groups above, e.g. `spacecraft.mass_kg = normal, 0.5` |\n");
}

static char *value(const struct scenario *sc, const char *group, const char *name, const char *key)
{
	char *grp = group_name(group, is_per_sc(group) ? name : "");
	char *v = g_key_file_get_value(sc->kf, grp, key, NULL);
	g_free(grp);
	return v ? v : g_strdup("");
}

double scenario_double(const struct scenario *sc, const char *group, const char *name, const char *key)
{
	char *v = value(sc, group, name, key);
	double d = g_ascii_strtod(v, NULL);
	g_free(v);
	return d;
}

int scenario_int(const struct scenario *sc, const char *group, const char *name, const char *key)
{
	return (int)scenario_double(sc, group, name, key);
}

int scenario_bool(const struct scenario *sc, const char *group, const char *name, const char *key)
{
	char *v = value(sc, group, name, key);
	int b = !strcmp(v, "true");
	g_free(v);
	return b;
}

char *scenario_string(const struct scenario *sc, const char *group, const char *name, const char *key)
{
	char *v = value(sc, group, name, key);
	if (!*v) {
		g_free(v);
		return NULL;
	}
	return v;
}

char *scenario_path(const struct scenario *sc, const char *group, const char *name, const char *key)
{
	char *v = scenario_string(sc, group, name, key), *p;
	if (!v || g_path_is_absolute(v))
		return v;
	p = g_build_filename(sc->dir, v, NULL);
	g_free(v);
	return p;
}

int scenario_has_group(const struct scenario *sc, const char *group, const char *name)
{
	char *grp = group_name(group, is_per_sc(group) ? name : "");
	int has = g_key_file_has_group(sc->kf, grp);
	g_free(grp);
	return has;
}

size_t scenario_doubles(const struct scenario *sc, const char *group, const char *name, const char *key,
			double *out, size_t max)
{
	char *v = value(sc, group, name, key);
	int n = parse_list(v, out, (int)max);
	g_free(v);
	return n < 0 ? 0 : (size_t)n;
}

int scenario_given(const struct scenario *sc, const char *group, const char *name, const char *key)
{
	char *grp = group_name(group, is_per_sc(group) ? name : "");
	int has = sc->given && g_key_file_has_key(sc->given, grp, key, NULL);
	g_free(grp);
	return has;
}

char **scenario_mb_groups(const struct scenario *sc, const char *prefix, const char *name)
{
	GPtrArray *a = g_ptr_array_new();
	char **gl = g_key_file_get_groups(sc->kf, NULL);
	for (int g = 0; gl && gl[g]; g++) {
		char *base, *nm;
		split_group(gl[g], &base, &nm);
		if (g_str_has_prefix(base, prefix) && !strcmp(nm, name ? name : ""))
			g_ptr_array_add(a, g_strdup(base));
		g_free(base);
		g_free(nm);
	}
	g_strfreev(gl);
	g_ptr_array_add(a, NULL);
	return (char **)g_ptr_array_free(a, FALSE);
}
