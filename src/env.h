/* umbra env: one calculator per environment model, one file each (src/env_<model>.c). */
#ifndef UMBRA_TOOL_ENV_H
#define UMBRA_TOOL_ENV_H

/* Each prints one JSON object on stdout and returns a tool exit status.
 * argv[0] is the model name ("time", "igrf", ...). */
int env_time(int argc, char **argv);
int env_frames(int argc, char **argv);
int env_igrf(int argc, char **argv);
int env_tsyganenko(int argc, char **argv);
int env_msis(int argc, char **argv);
int env_jb2008(int argc, char **argv);
int env_harris_priester(int argc, char **argv);
int env_gravity(int argc, char **argv);
int env_sun(int argc, char **argv);
int env_moon(int argc, char **argv);
int env_eclipse(int argc, char **argv);
int env_albedo(int argc, char **argv);
int env_hwm(int argc, char **argv);

#endif
