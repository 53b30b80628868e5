/* HiL packet codec and link bookkeeping (see umbra/hil.h). */
#include "umbra/hil.h"

#include <math.h>
#include <string.h>

#include "umbra/table.h" /* umb_crc32 */
#include "le_bytes.h"

static void put_vec(uint8_t *p, const double *v, int n)
{
	for (int i = 0; i < n; i++)
		put_f64(p + 8 * i, v[i]);
}
/* Reads n doubles; returns 0 if any is not finite. */
static int get_vec(const uint8_t *p, double *v, int n)
{
	int ok = 1;
	for (int i = 0; i < n; i++) {
		v[i] = get_f64(p + 8 * i);
		ok &= isfinite(v[i]) != 0;
	}
	return ok;
}

size_t umb_hil_encode_sensor_version(const struct umb_ctrl_input *in, uint32_t seq, unsigned version, uint8_t *buf)
{
	size_t size = version == 1 ? UMB_HIL_SENSOR_V1_SIZE : UMB_HIL_SENSOR_SIZE;
	memset(buf, 0, size);
	memcpy(buf, "UMBS", 4);
	put_u16(buf + 4, version == 1 ? 1 : UMB_HIL_SENSOR_VERSION);
	put_u16(buf + 6, (uint16_t)(in->n_wheels > UMB_CTRL_MAX_WHEELS ? UMB_CTRL_MAX_WHEELS : in->n_wheels));
	put_u32(buf + 8, seq);
	put_f64(buf + 16, in->t_s);
	put_vec(buf + 24, in->q_bi_meas, 4);
	put_vec(buf + 56, in->w_b_meas_rad_s, 3);
	put_vec(buf + 80, in->sun_b, 3);
	put_vec(buf + 104, in->b_b_T, 3);
	put_vec(buf + 128, in->r_i_m, 3);
	put_vec(buf + 152, in->v_i_m_s, 3);
	put_vec(buf + 176, in->wheel_speed_rad_s, 8);
	put_u32(buf + 240, (in->q_valid ? 1u : 0u) | (in->sun_valid ? 2u : 0u));
	if (version != 1) {
		/* version 2: the controller's target (a [slew] reference while it turns) */
		put_vec(buf + 248, in->q_target_bi, 4);
		put_vec(buf + 280, in->w_target_rad_s, 3);
		put_vec(buf + 304, in->dw_target_rad_s2, 3);
	}
	put_u32(buf + size - 4, umb_crc32(0, buf, size - 4));
	return size;
}

void umb_hil_encode_sensor(const struct umb_ctrl_input *in, uint32_t seq, uint8_t *buf)
{
	umb_hil_encode_sensor_version(in, seq, UMB_HIL_SENSOR_VERSION, buf);
}

int umb_hil_decode_sensor(const uint8_t *buf, size_t len, struct umb_ctrl_input *in, uint32_t *seq)
{
	struct umb_ctrl_input t;
	uint32_t flags;
	unsigned version;
	if (len < UMB_HIL_SENSOR_V1_SIZE || memcmp(buf, "UMBS", 4))
		return -1;
	version = get_u16(buf + 4);
	if (!((version == 1 && len == UMB_HIL_SENSOR_V1_SIZE) || (version == UMB_HIL_SENSOR_VERSION && len == UMB_HIL_SENSOR_SIZE)) ||
	    get_u32(buf + len - 4) != umb_crc32(0, buf, len - 4) || get_u16(buf + 6) > UMB_CTRL_MAX_WHEELS)
		return -1;
	memset(&t, 0, sizeof t);
	t.abi_version = UMB_CTRL_ABI_VERSION;
	t.size = sizeof t;
	t.n_wheels = get_u16(buf + 6);
	t.t_s = get_f64(buf + 16);
	if (!isfinite(t.t_s) || !get_vec(buf + 24, t.q_bi_meas, 4) || !get_vec(buf + 56, t.w_b_meas_rad_s, 3) ||
	    !get_vec(buf + 80, t.sun_b, 3) || !get_vec(buf + 104, t.b_b_T, 3) || !get_vec(buf + 128, t.r_i_m, 3) ||
	    !get_vec(buf + 152, t.v_i_m_s, 3) || !get_vec(buf + 176, t.wheel_speed_rad_s, 8))
		return -1;
	if (version != 1 && (!get_vec(buf + 248, t.q_target_bi, 4) || !get_vec(buf + 280, t.w_target_rad_s, 3) ||
			     !get_vec(buf + 304, t.dw_target_rad_s2, 3)))
		return -1;
	flags = get_u32(buf + 240);
	t.q_valid = (flags & 1u) != 0;
	t.sun_valid = (flags & 2u) != 0;
	*seq = get_u32(buf + 8);
	*in = t;
	return 0;
}

void umb_hil_encode_actuator(const struct umb_ctrl_output *out, uint32_t seq, uint32_t ack_seq,
			     uint8_t *buf)
{
	memset(buf, 0, UMB_HIL_ACTUATOR_SIZE);
	memcpy(buf, "UMBA", 4);
	put_u16(buf + 4, UMB_HIL_ACTUATOR_VERSION);
	put_u32(buf + 8, seq);
	put_u32(buf + 12, ack_seq);
	put_vec(buf + 16, out->wheel_torque_Nm, 8);
	put_vec(buf + 80, out->mtq_dipole_Am2, 3);
	put_vec(buf + 104, out->torque_b_Nm, 3);
	put_u32(buf + 128, umb_crc32(0, buf, 128));
}

int umb_hil_decode_actuator(const uint8_t *buf, size_t len, struct umb_ctrl_output *out,
			    uint32_t *seq, uint32_t *ack_seq)
{
	struct umb_ctrl_output t;
	if (len != UMB_HIL_ACTUATOR_SIZE || memcmp(buf, "UMBA", 4) || get_u16(buf + 4) != UMB_HIL_ACTUATOR_VERSION ||
	    get_u32(buf + 128) != umb_crc32(0, buf, 128))
		return -1;
	if (!get_vec(buf + 16, t.wheel_torque_Nm, 8) || !get_vec(buf + 80, t.mtq_dipole_Am2, 3) ||
	    !get_vec(buf + 104, t.torque_b_Nm, 3))
		return -1;
	*seq = get_u32(buf + 8);
	*ack_seq = get_u32(buf + 12);
	*out = t;
	return 0;
}

void umb_hil_link_init(struct umb_hil_link *l, double timeout_s)
{
	memset(l, 0, sizeof *l);
	l->timeout_s = timeout_s;
	l->safe = 1; /* nothing received yet: zero command */
	l->sensor_version = UMB_HIL_SENSOR_VERSION;
}

enum umb_status umb_hil_link_set_sensor_version(struct umb_hil_link *l, unsigned version, struct umb_err *err)
{
	if (version != 1 && version != UMB_HIL_SENSOR_VERSION)
		return umb_err_set(err, UMB_ERR_INVALID, "HiL sensor packet version %u: this simulator writes 1 or %u",
				   version, UMB_HIL_SENSOR_VERSION);
	l->sensor_version = version;
	return UMB_OK;
}

size_t umb_hil_link_sensor(struct umb_hil_link *l, const struct umb_ctrl_input *in, uint8_t *buf)
{
	size_t n;
	l->sensor_seq++;
	l->fresh = 0;
	n = umb_hil_encode_sensor_version(in, l->sensor_seq, l->sensor_version ? l->sensor_version : UMB_HIL_SENSOR_VERSION,
					  buf);
	l->sent++;
	return n;
}

void umb_hil_link_set_limits(struct umb_hil_link *l, double max_torque_Nm)
{
	l->max_torque_Nm = max_torque_Nm > 0 && isfinite(max_torque_Nm) ? max_torque_Nm : 0;
}

static int in_range(const struct umb_ctrl_output *c)
{
	for (int i = 0; i < UMB_CTRL_MAX_WHEELS; i++)
		if (fabs(c->wheel_torque_Nm[i]) > UMB_HIL_MAX_ABS)
			return 0;
	for (int i = 0; i < 3; i++)
		if (fabs(c->mtq_dipole_Am2[i]) > UMB_HIL_MAX_ABS || fabs(c->torque_b_Nm[i]) > UMB_HIL_MAX_ABS)
			return 0;
	return 1;
}

void umb_hil_link_receive(struct umb_hil_link *l, const uint8_t *buf, size_t len, double t_s)
{
	struct umb_ctrl_output cmd;
	uint32_t seq, ack;
	if (umb_hil_decode_actuator(buf, len, &cmd, &seq, &ack)) {
		l->malformed++;
		return;
	}
	if (!in_range(&cmd)) {
		l->out_of_range++;
		return;
	}
	/* newer in serial-number arithmetic: seq - last in (0, 2^31) mod 2^32 */
	if (l->accepted > 0 && (int32_t)(seq - l->last_peer_seq) <= 0) {
		l->duplicate++;
		return;
	}
	if (ack != l->sensor_seq) {
		/* answers an older sensor packet (or one not sent yet): dropped,
		 * and the window stays where the last accepted command put it */
		l->late++;
		return;
	}
	if (l->max_torque_Nm > 0) {
		double *t = cmd.torque_b_Nm, n = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
		if (n > l->max_torque_Nm) {
			for (int i = 0; i < 3; i++)
				t[i] *= l->max_torque_Nm / n;
			l->clamped++;
		}
	}
	l->last_peer_seq = seq;
	l->cmd = cmd;
	l->accepted++;
	l->fresh = 1;
	l->safe = 0;
	l->last_valid_t_s = t_s;
}

const struct umb_ctrl_output *umb_hil_link_command(struct umb_hil_link *l, double t_s)
{
	if (!l->fresh) {
		l->lost++;
		if (!l->safe && t_s - l->last_valid_t_s > l->timeout_s) {
			memset(&l->cmd, 0, sizeof l->cmd);
			l->safe = 1;
			l->timeouts++;
		}
	}
	return &l->cmd;
}
