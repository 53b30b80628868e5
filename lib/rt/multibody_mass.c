/* Multi-body dynamics: changing the mass properties of one body of a built
 * system (propellant burnt out of the body that carries it).  No
 * allocation: the articulated-body passes read the spatial inertias, first
 * moments and the total mass that this file rewrites, so the next
 * umb_mb_deriv flies the new values.  The state is not touched: every
 * remaining particle keeps its velocity (the expelled mass carries its own
 * momentum away; no jet damping). */
#include "umbra/multibody.h"

#include <math.h>
#include <string.h>

#include "umbra/vecmath.h"
#include "multibody_internal.h"

/* Symmetric and positive definite (Sylvester), relative to the trace. */
static int spd3(const double I[3][3])
{
	double tr = I[0][0] + I[1][1] + I[2][2], d2, d3;
	if (!(tr > 0) || !isfinite(tr))
		return 0;
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < i; j++)
			if (!(fabs(I[i][j] - I[j][i]) <= 1e-12 * tr))
				return 0;
	d2 = I[0][0] * I[1][1] - I[0][1] * I[1][0];
	d3 = I[0][0] * (I[1][1] * I[2][2] - I[1][2] * I[2][1]) - I[0][1] * (I[1][0] * I[2][2] - I[1][2] * I[2][0]) +
	     I[0][2] * (I[1][0] * I[2][1] - I[1][1] * I[2][0]);
	return I[0][0] > 0 && d2 > 0 && d3 > 0;
}

enum umb_status umb_mb_set_mass(struct umb_mb *mb, size_t k, double mass_kg, const double com_m[3],
				const double inertia_kgm2[3][3], struct umb_err *err)
{
	double total;
	if (k > mb->n)
		return umb_err_set(err, UMB_ERR_INVALID, "no body %zu (the system has %zu)", k, mb->n);
	if (!(mass_kg > 0) || !isfinite(mass_kg) || !isfinite(com_m[0] + com_m[1] + com_m[2]))
		return umb_err_set(err, UMB_ERR_INVALID, "body %zu: mass %g kg must be positive and finite", k, mass_kg);
	if (!spd3(inertia_kgm2))
		return umb_err_set(err, UMB_ERR_INVALID, "body %zu: inertia (diagonal %g, %g, %g kg m^2) is not symmetric "
				   "positive definite", k, inertia_kgm2[0][0], inertia_kgm2[1][1], inertia_kgm2[2][2]);
	if (k == 0) {
		struct umb_rb_body nb;
		enum umb_status st = umb_rb_body_init(&nb, mass_kg, inertia_kgm2, com_m, mb->hub.wheels,
						      mb->hub.n_wheels, err);
		if (st)
			return st;
		mb->hub = nb;
		umb_v3_scale(mb->mc0, nb.com_b, nb.mass_kg);
		umb_mb_spatial_inertia(mb->I0, nb.mass_kg, mb->mc0, nb.inertia_b);
	} else {
		struct mb_body *b = &mb->b[mb->by_def[k - 1]];
		if (b->type == UMB_MB_MODAL)
			return umb_err_set(err, UMB_ERR_UNSUPPORTED, "body %zu (%s) is flexible: its modal data are for "
					   "one mass", k, b->name ? b->name : "?");
		b->mass = mass_kg;
		umb_v3_scale(b->mc, com_m, mass_kg);
		umb_mb_spatial_inertia(b->I, b->mass, b->mc, inertia_kgm2);
	}
	total = mb->hub.mass_kg;
	for (size_t i = 1; i <= mb->n; i++)
		total += mb->b[i].mass;
	mb->mass_total = total;
	mb->J_valid = 0; /* the system inertia of umb_mb_inertia_b is computed anew */
	return UMB_OK;
}
