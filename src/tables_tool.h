/* umbra tables / umbra table check: loading a model with its surfaces, and
 * provenance keys (src/cmd_tables.c). */
#ifndef UMBRA_TOOL_TABLES_H
#define UMBRA_TOOL_TABLES_H

#include "umbra/material.h"
#include "umbra/mesh.h"
#include "umbra/scene.h"
#include "umbra/table.h"

/* A mesh, its Embree scene and the surface of every facet. */
struct tables_model {
	struct umb_mesh *mesh;
	struct umb_scene *scene;
	struct umb_surface *surf;       /* [n_facets] */
	struct umb_materials *mats;     /* or NULL (built-in default surface) */
	char mesh_sha256[65];
	char mats_sha256[65];           /* "" without a materials file */
	char *mats_text;                /* file contents or NULL */
	size_t unmatched;               /* facets that got the fallback surface */
};

/* Load mesh_path (and materials_path, may be NULL).  Returns 0 or prints
 * the error as "umbra <cmd>: ..." and returns TOOL_EXIT_USAGE. */
int tables_model_load(const char *cmd, const char *mesh_path,
		      const struct umb_mesh_load_options *lo, const char *materials_path,
		      struct tables_model *m);
void tables_model_free(struct tables_model *m);

/* Provenance keys written by umbra tables. */
#define TABLES_PROV_MESH_SHA "mesh.sha256"
#define TABLES_PROV_MESH_FILE "mesh.file"
#define TABLES_PROV_MATS_SHA "materials.sha256"
#define TABLES_PROV_MATS_FILE "materials.file"
#define TABLES_PROV_MATS_TEXT "materials.text"
#define TABLES_PROV_VERSION "umbra.version"
/* "ir": an SRP table of the infrared optical properties (umbra tables --band ir) */
#define TABLES_PROV_BAND "tables.band"
/* the mesh's length factor to metres (--unit times --scale), recorded only
 * when it is not 1 (tables made at 1 keep their bytes) */
#define TABLES_PROV_MESH_FACTOR "mesh.factor"

#endif
