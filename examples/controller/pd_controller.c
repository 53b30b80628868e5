/* Example flight-software controller for `umbra sim --controller PATH.so`.
 *
 * Built as a shared object against umbra/controller.h only (no other Umbra
 * code): a quaternion PD law with gains from the scenario's [controller]
 * config text, e.g. config = kp=20 kd=400.  Counts its calls so a test can
 * see it ran.  Build by hand:
 *   cc -shared -fPIC -I lib/include -o pd_controller.so examples/controller/pd_controller.c
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "umbra/controller.h"

uint32_t umbra_controller_abi = UMB_CTRL_ABI_VERSION;

struct pd {
	double kp, kd;
	unsigned long calls;
};

int umbra_controller_init(const char *config, void **state);
int umbra_controller_step(void *state, const struct umb_ctrl_input *in, struct umb_ctrl_output *out);
void umbra_controller_finish(void *state);

int umbra_controller_init(const char *config, void **state)
{
	struct pd *p = calloc(1, sizeof *p);
	const char *s;
	if (!p)
		return -1;
	p->kp = 1.0;
	p->kd = 10.0;
	if ((s = strstr(config, "kp=")))
		p->kp = strtod(s + 3, NULL);
	if ((s = strstr(config, "kd=")))
		p->kd = strtod(s + 3, NULL);
	*state = p;
	return 0;
}

int umbra_controller_step(void *state, const struct umb_ctrl_input *in, struct umb_ctrl_output *out)
{
	struct pd *p = state;
	double qc[4], dq[4], t[3];
	const double *a = in->q_bi_meas, *b = in->q_target_bi;
	if (in->abi_version != UMB_CTRL_ABI_VERSION || in->size < sizeof *in)
		return -1;
	p->calls++;
	memset(out, 0, sizeof *out);
	/* dq = q_meas (x) conj(q_target) */
	qc[0] = b[0]; qc[1] = -b[1]; qc[2] = -b[2]; qc[3] = -b[3];
	dq[0] = a[0] * qc[0] - a[1] * qc[1] - a[2] * qc[2] - a[3] * qc[3];
	dq[1] = a[0] * qc[1] + a[1] * qc[0] + a[2] * qc[3] - a[3] * qc[2];
	dq[2] = a[0] * qc[2] - a[1] * qc[3] + a[2] * qc[0] + a[3] * qc[1];
	dq[3] = a[0] * qc[3] + a[1] * qc[2] - a[2] * qc[1] + a[3] * qc[0];
	double s = dq[0] < 0 ? -1.0 : 1.0;
	for (int i = 0; i < 3; i++)
		t[i] = p->kp * s * dq[1 + i] - p->kd * in->w_b_meas_rad_s[i];
	/* three orthogonal wheels along body x, y, z assumed: body torque -tau a */
	if (in->n_wheels >= 3)
		for (int i = 0; i < 3; i++)
			out->wheel_torque_Nm[i] = -t[i];
	else
		for (int i = 0; i < 3; i++)
			out->torque_b_Nm[i] = t[i];
	return 0;
}

void umbra_controller_finish(void *state)
{
	struct pd *p = state;
	if (p && getenv("UMBRA_EXAMPLE_CONTROLLER_REPORT"))
		fprintf(stderr, "pd_controller: %lu calls\n", p->calls);
	free(p);
}
