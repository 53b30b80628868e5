/* Umbra: surface properties per facet, from a materials file (GLib key-file INI).
 *
 * File format (docs/materials.md):
 *
 *   [default]            # optional; properties of facets no other group matches
 *   specular = 0.1       # c_s, SRP specular reflectivity (0..1)
 *   diffuse = 0.2        # c_d, SRP diffuse reflectivity (0..1); absorptivity = 1 - c_s - c_d
 *   accommodation = 1.0  # drag energy accommodation coefficient (0..1)
 *   wall_temperature_K = 300
 *   drag_model = sentman # sentman | schaaf-chambre | hps
 *   emissivity = 0.8     # infrared
 *
 *   [solar_panel]        # a material name from the mesh file, or a glob ("SA_*", "*")
 *   ...
 *
 * A group named exactly like a material wins over a glob; among globs the
 * first in the file wins; "[*]" matches every facet no other group matches.
 * A key a group does not set takes its value from [default] (if present),
 * else the built-in default (umb_surface_default); normal_ and
 * tangential_accommodation default to the group's accommodation.
 * Facets that no group (exact, glob or "[*]") matches get the [default]
 * properties (or the built-in ones) and are reported as unmatched: [default]
 * is the base of the other groups, "[*]" is an explicit catch-all.
 */
#ifndef UMBRA_MATERIAL_H
#define UMBRA_MATERIAL_H

#include <stddef.h>
#include <stdint.h>

#include "umbra/mesh.h"
#include "umbra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

enum umb_drag_model {
	UMB_DRAG_SENTMAN = 0,
	UMB_DRAG_SCHAAF_CHAMBRE,
	UMB_DRAG_HPS, /* HPS Eq. 1 with c_s, c_d as drag coefficients */
};

struct umb_surface {
	double specular;            /* c_s (SRP) */
	double diffuse;             /* c_d (SRP) */
	double absorptivity;        /* 1 - c_s - c_d */
	double accommodation;       /* energy accommodation alpha (drag) */
	double normal_accommodation;     /* sigma_n (Schaaf-Chambre), default = accommodation */
	double tangential_accommodation; /* sigma_t (Schaaf-Chambre), default = accommodation */
	double drag_specular;       /* HPS drag form c_s */
	double drag_diffuse;        /* HPS drag form c_d */
	double wall_temperature_K;
	double emissivity;          /* infrared */
	enum umb_drag_model drag_model;
};

struct umb_materials {
	size_t n;                   /* groups in the file */
	char **names;               /* [n] group names (material names or globs) */
	struct umb_surface *props;  /* [n] */
	struct umb_surface fallback;/* used by facets nothing matches */
	int has_default;            /* file had [default] or [*] */
	char *source_path;          /* or NULL */
	void *index_;               /* private: name lookup built by the reader (NULL: linear) */
};

/* Built-in default surface (c_s 0, c_d 0, absorptivity 1; alpha = sigma_n =
 * sigma_t = 1; drag c_s 0, c_d 1; 300 K; sentman; eps 0.8). */
void umb_surface_default(struct umb_surface *s);

/* The infrared optical properties of a surface (docs/materials.md
 * "Infrared"): by Kirchhoff's law the infrared absorptivity is the
 * emissivity e, the rest 1 - e is reflected, split between specular and
 * diffuse in the ratio of the solar c_s : c_d (all diffuse when both are
 * 0).  Only specular, diffuse and absorptivity change; ir may be solar. */
void umb_surface_ir(const struct umb_surface *solar, struct umb_surface *ir);

/* Parse a materials file.  Unknown, duplicate or out-of-range keys and
 * c_s + c_d > 1 are errors naming the file, group and key. */
enum umb_status umb_materials_load(const char *path, struct umb_materials **out,
				   struct umb_err *err);

/* Same from a string (path is used only in messages). */
enum umb_status umb_materials_parse(const char *text, const char *path,
				    struct umb_materials **out, struct umb_err *err);

void umb_materials_free(struct umb_materials *m);

/* Index of the group that applies to a material name (exact name, else the
 * first matching glob other than "*", else "*"), or -1 if none matches
 * (mats may be NULL). */
long umb_materials_find(const struct umb_materials *mats, const char *material);

/* Resolve the surface of every facet.  surf_out: [mesh->n_facets];
 * matched_out: [mesh->n_facets] or NULL, 1 where a group matched the facet's
 * material (0: the fallback was used, the facet is "unmatched").
 * mats may be NULL (every facet gets umb_surface_default, matched = 0).
 * Returns the number of unmatched facets. */
size_t umb_materials_assign(const struct umb_materials *mats, const struct umb_mesh *mesh,
			    struct umb_surface *surf_out, uint8_t *matched_out);

#ifdef __cplusplus
}
#endif

#endif
