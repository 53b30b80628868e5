/* umbra sim: scenario -> simulation objects, outputs, HiL transport. */
#ifndef UMBRA_TOOL_SIM_H
#define UMBRA_TOOL_SIM_H

#include <stdio.h>

#include "umbra/atomic_file.h"
#include "umbra/hil.h"
#include "umbra/igrf.h"
#include "umbra/jb2008.h"
#include "umbra/nrlmsise.h"
#include "umbra/sim.h"
#include "umbra/spaceweather.h"
#include "umbra/tsyganenko.h"
#include "scenario.h"
#include "sim_multibody.h"

/* Density provider state (NRLMSISE-00, Harris-Priester, JB2008). */
struct sim_atmos {
	int model;                 /* 0 none, 1 Harris-Priester, 2 NRLMSISE-00, 3 JB2008, 4 auto */
	struct umb_nrlmsise msis;
	struct umb_sw *sw;         /* space-weather file, or NULL: fixed indices */
	double f107, f107a, ap;
	int hp_n;
	double mjd_utc0;           /* epoch (MJD UTC) */
	/* JB2008 (model 3 = jb2008, 4 = auto: NRLMSISE-00 below 120 km) */
	struct umb_jb2008_sol *jb_sol; /* SOLFSMY.TXT, or NULL: jb_fixed */
	struct umb_jb2008_dtc *jb_dtc; /* DTCFILE.TXT, or NULL: jb_fixed.dtc_K */
	struct umb_jb2008_indices jb_fixed;
};

/* Wind provider state ([environment] winds). */
struct sim_wind {
	struct umb_hwm14 *hwm14;   /* winds = hwm14, else NULL */
	struct umb_hwm93 *hwm93;   /* winds = hwm93, else NULL */
	const struct sim_atmos *atmos; /* hwm93: F10.7, F10.7a and daily Ap as the atmosphere's */
	const struct umb_sw *sw;   /* 3-hourly ap for DWM07, or NULL: ap */
	struct umb_sw *sw_own;     /* loaded here when the atmosphere and field did not */
	double ap;                 /* fixed 3-hour ap when no space-weather file */
	/* the epoch's UTC day of year, second of the day, MJD of its 0 h and the
	 * length of its year (days): the step's day and time without a calendar
	 * conversion (leap seconds, at most 1 s, left out) */
	int doy0, mjd_day0, year_days;
	double sec0;
};

/* Field provider state. */
struct sim_field {
	int model;                 /* 0 none, 1 IGRF, 2 dipole */
	struct umb_igrf *igrf;
	int external;              /* 0 none, 1 T89c, 2 T96_01 (GSM from the IGRF dipole and the Sun) */
	double kp;                 /* T89 Kp when no space-weather file */
	struct umb_t96_input t96;  /* T96 inputs (scenario keys t96_*) */
	const struct umb_sw *sw;   /* 3-hourly ap -> Kp, or NULL */
	struct umb_sw *sw_own;     /* loaded here when the atmosphere did not */
	struct umb_time epoch;     /* scenario epoch; year0 its decimal year */
	double year0;
	struct umb_eop eop;
	double rc2i[3][3], rc2i_t_s, c2i_interval_s; /* cached as the simulator does */
};

/* A controller loaded from a shared object. */
struct sim_so_controller {
	void *handle;
	void *state;
	umb_ctrl_step_fn step;
	void (*finish)(void *state);
};

/* HiL over UDP: the controller callback sends the sensor packet, waits for
 * the actuator packet and applies the link rules of umbra/hil.h. */
struct sim_hil {
	int fd;
	struct umb_hil_link link;
	double wait_s;
	unsigned char peer[128];   /* struct sockaddr_storage */
	unsigned int peer_len;
};

/* Everything built from a scenario. */
struct sim_run {
	struct umb_sim_env env;
	struct umb_sim sim;
	struct umb_gravity_model *gravity;
	struct umb_gravity_zonal gravity_zonal; /* gravity_model = simple6 */
	struct sim_atmos atmos;
	struct sim_field field;
	struct sim_wind wind;
	struct umb_albedo_map *albedo;
	struct umb_albedo_map *earth_ir;           /* [environment] earth_ir = knocke */
	struct umb_albedo_force *albedo_force[16]; /* per spacecraft, albedo_tolerance_N > 0 */
	struct umb_table *tables[3 * 16]; /* srp, drag, ir per spacecraft */
	size_t n_tables;
	struct umb_ctrl_builtin builtin[16];
	struct sim_so_controller so[16];
	struct sim_hil hil;
	int use_hil;
	double duration_s;
	int realtime;
	int every;
	char **channels;           /* output channel names */
	struct sim_mb *mbs[16];    /* per spacecraft: its bodies (src/sim_multibody.c), NULL: rigid */
};

/* sim_build_env.c: the scenario's environment providers into run (part of
 * sim_build); sim_default_data_path: data/<rel> of the installed data. */
enum umb_status sim_build_env(const struct scenario *sc, struct sim_run *run, struct umb_err *err);
char *sim_default_data_path(const char *rel);

/* Build the simulation from a validated scenario; controller_path (may be
 * NULL) overrides [controller] path.  Warnings (provenance mismatch) go to
 * stderr.  Returns UMB_OK or an error naming the scenario group and key. */
enum umb_status sim_build(const struct scenario *sc, const char *controller_path, struct sim_run *run,
			  struct umb_err *err);
void sim_run_finish(struct sim_run *run);

/* Output: CSV of the selected channels of one spacecraft. */
struct sim_csv {
	FILE *f;                   /* af.f while open */
	char *path;
	struct umb_atomic_file af; /* written through umb_atomic_* (temporary file, rename) */
	long status_at;            /* offset of the "# status:" header line */
	void *refs;                /* each output channel resolved once at open (sim_output.c) */
};
/* Width of the status text in the CSV header ("complete", "interrupted ..."). */
#define SIM_CSV_STATUS_WIDTH 100
/* Description of the channel a CSV column belongs to ("body rate relative
 * to inertial, body axes" for rate_b_x_rad_s), or NULL; *component (when
 * not NULL) is set to the component letter "x", "y", "z", "w" or "". */
const char *sim_output_column_doc(const char *col, const char **component);
/* Check the channel list (error names the unknown channel). */
enum umb_status sim_output_check_channels(char **channels, struct umb_err *err);
/* Print the components' output channels as Markdown (after the schema). */
void sim_output_print_channels(FILE *f);
enum umb_status sim_csv_open(struct sim_csv *c, const char *path, const struct scenario *sc,
			     const struct sim_run *run, size_t isc, struct umb_err *err);
void sim_csv_row(struct sim_csv *c, const struct sim_run *run, size_t isc);
/* Close and rename into place (commit != 0; status, when not NULL, replaces
 * "running" in the "# status:" header line, at most SIM_CSV_STATUS_WIDTH
 * characters) or remove the temporary file. */
enum umb_status sim_csv_close(struct sim_csv *c, int commit, const char *status, struct umb_err *err);

/* HDF5 copy of a finished CSV (one dataset per column); UMB_ERR_UNSUPPORTED
 * without the hdf5 feature. */
enum umb_status sim_hdf5_from_csv(const char *csv_path, const char *h5_path, const struct scenario *sc,
				  size_t isc, struct umb_err *err);

/* HiL transport. */
enum umb_status sim_hil_open(struct sim_hil *h, const char *listen, const char *peer, double wait_s,
			     double timeout_s, struct umb_err *err);
void sim_hil_close(struct sim_hil *h);
int sim_hil_step(void *state, const struct umb_ctrl_input *in, struct umb_ctrl_output *out);

#endif
