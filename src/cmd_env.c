/* umbra env MODEL ...: environment-model calculator (also the interface of the tests). */
#include <stdio.h>
#include <string.h>

#include "env.h"
#include "tool.h"

struct env_model {
	const char *name;
	const char *summary;
	int (*run)(int argc, char **argv);
};

/* Add a model here (and its prototype in env.h, its file in src/meson.build). */
static const struct env_model models[] = {
	{ "msis", "NRLMSISE-00 neutral atmosphere (densities, temperatures)", env_msis },
	{ "jb2008", "Jacchia-Bowman 2008 thermospheric density (SET index files or given indices)", env_jb2008 },
	{ "hwm", "horizontal neutral winds: HWM14 quiet + DWM07 disturbance (meridional, zonal)", env_hwm },
	{ "harris-priester", "modified Harris-Priester density (Montenbruck & Gill)", env_harris_priester },
	{ "time", "UTC/TAI/TT/UT1/TDB, MJD, day of year, decimal year, GMST (ERFA)", env_time },
	{ "frames", "GCRF <-> ITRF (IAU 2006/2000A, EOP) <-> TEME, geodetic", env_frames },
	{ "sun", "geocentric Sun position, GCRF (Meeus ch. 25)", env_sun },
	{ "moon", "geocentric Moon position, GCRF (Meeus ch. 47)", env_moon },
	{ "eclipse", "Earth/Moon shadow, lit fraction and solar radiation pressure", env_eclipse },
	{ "albedo", "Earth albedo: sunlight reflected onto the spacecraft (CERES/TOMS grid)", env_albedo },
	{ "gravity", "spherical-harmonic gravity: acceleration, potential, gradient (Legendre/Pines)", env_gravity },
	{ "igrf", "IGRF geomagnetic field (north/east/down, total, ECEF)", env_igrf },
	{ "tsyganenko", "Tsyganenko T89c magnetospheric field in GSM (+ IGRF)", env_tsyganenko },
	{ NULL, NULL, NULL },
};

static void usage(FILE *f)
{
	fprintf(f, "Usage: umbra env MODEL [OPTIONS...] [--json]\n\n"
		   "Evaluate one environment model and print one JSON object (SI units).\n\nModels:\n");
	for (const struct env_model *m = models; m->name; m++)
		fprintf(f, "  %-16s %s\n", m->name, m->summary);
	fprintf(f, "\nRun 'umbra env MODEL --help' for the options of a model.\n"
		   "Units: SI (m, s, kg/m^3, K, T), angles in deg unless a key says _rad.\n"
		   "Exit status: 0 ok, 2 bad input or usage.\n"
		   "Example: umbra env sun --utc 2024-03-20T03:06:00Z\n");
}

int cmd_env(int argc, char **argv)
{
	if (argc < 2) {
		usage(stderr);
		return TOOL_EXIT_USAGE;
	}
	if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
		usage(stdout);
		return TOOL_EXIT_OK;
	}
	for (const struct env_model *m = models; m->name; m++)
		if (!strcmp(argv[1], m->name))
			return m->run(argc - 1, argv + 1);
	fprintf(stderr, "umbra env: unknown model '%s'\n\n", argv[1]);
	usage(stderr);
	return TOOL_EXIT_USAGE;
}
