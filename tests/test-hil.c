/* HiL packet codec and link rules (docs/hil-protocol.md). */
#include "umbra/hil.h"
#include "testutil.h"

#include <string.h>

static void fill_input(struct umb_ctrl_input *in)
{
	memset(in, 0, sizeof *in);
	in->t_s = 12.5;
	in->q_bi_meas[0] = 0.5; in->q_bi_meas[1] = -0.5; in->q_bi_meas[2] = 0.5; in->q_bi_meas[3] = 0.5;
	in->w_b_meas_rad_s[2] = 1e-3;
	in->sun_b[0] = 1;
	in->b_b_T[1] = 2.5e-5;
	in->r_i_m[0] = 7e6;
	in->v_i_m_s[1] = 7.5e3;
	in->n_wheels = 3;
	in->wheel_speed_rad_s[1] = 150;
	in->q_valid = 1;
	in->sun_valid = 1;
}

static void test_roundtrip(void)
{
	struct umb_ctrl_input in, back;
	struct umb_ctrl_output out = { { 0.01, -0.02, 0.03 }, { 1, 2, 3 }, { 0, 0, 1e-3 } }, out2;
	uint8_t s[UMB_HIL_SENSOR_SIZE], a[UMB_HIL_ACTUATOR_SIZE];
	uint32_t seq, ack;

	fill_input(&in);
	umb_hil_encode_sensor(&in, 42, s);
	g_assert_cmpint(umb_hil_decode_sensor(s, sizeof s, &back, &seq), ==, 0);
	g_assert_cmpuint(seq, ==, 42);
	g_assert_cmpfloat(back.t_s, ==, 12.5);
	g_assert_cmpfloat(back.q_bi_meas[1], ==, -0.5);
	g_assert_cmpfloat(back.wheel_speed_rad_s[1], ==, 150);
	g_assert_cmpint(back.sun_valid, ==, 1);
	g_assert_cmpuint(back.n_wheels, ==, 3);
	/* little-endian layout: seq at offset 8 */
	g_assert_cmpuint(s[8], ==, 42);
	g_assert_cmpint(memcmp(s, "UMBS", 4), ==, 0);

	umb_hil_encode_actuator(&out, 7, 42, a);
	g_assert_cmpint(umb_hil_decode_actuator(a, sizeof a, &out2, &seq, &ack), ==, 0);
	g_assert_cmpuint(seq, ==, 7);
	g_assert_cmpuint(ack, ==, 42);
	g_assert_cmpfloat(out2.wheel_torque_Nm[1], ==, -0.02);
	g_assert_cmpfloat(out2.torque_b_Nm[2], ==, 1e-3);
	/* every single flipped byte is caught (CRC-32 detects all 1-byte errors) */
	for (size_t i = 0; i < sizeof a; i++) {
		a[i] ^= 0x10;
		g_assert_cmpint(umb_hil_decode_actuator(a, sizeof a, &out2, &seq, &ack), ==, -1);
		a[i] ^= 0x10;
	}
	g_assert_cmpint(umb_hil_decode_actuator(a, sizeof a - 1, &out2, &seq, &ack), ==, -1);
}

static void send_cmd(struct umb_hil_link *l, double tq, uint32_t seq, uint32_t ack, double t)
{
	struct umb_ctrl_output out;
	uint8_t a[UMB_HIL_ACTUATOR_SIZE];
	memset(&out, 0, sizeof out);
	out.wheel_torque_Nm[0] = tq;
	umb_hil_encode_actuator(&out, seq, ack, a);
	umb_hil_link_receive(l, a, sizeof a, t);
}

static void test_link_rules(void)
{
	struct umb_hil_link l;
	struct umb_ctrl_input in;
	uint8_t s[UMB_HIL_SENSOR_SIZE], junk[20] = { 1, 2, 3 };
	const struct umb_ctrl_output *c;

	fill_input(&in);
	umb_hil_link_init(&l, 0.35);
	/* step 1 at t=0: valid answer */
	umb_hil_link_sensor(&l, &in, s);
	send_cmd(&l, 0.5, 1, 1, 0.0);
	c = umb_hil_link_command(&l, 0.0);
	g_assert_cmpfloat(c->wheel_torque_Nm[0], ==, 0.5);
	/* step 2: duplicate of the old packet, a malformed one, a late one */
	umb_hil_link_sensor(&l, &in, s);
	send_cmd(&l, 0.9, 1, 1, 0.1);     /* duplicate seq */
	umb_hil_link_receive(&l, junk, sizeof junk, 0.1); /* malformed */
	send_cmd(&l, 0.8, 2, 1, 0.1);     /* answers step 1: late */
	c = umb_hil_link_command(&l, 0.1);
	g_assert_cmpfloat(c->wheel_torque_Nm[0], ==, 0.5); /* held */
	g_assert_cmpuint(l.duplicate, ==, 1);
	g_assert_cmpuint(l.malformed, ==, 1);
	g_assert_cmpuint(l.late, ==, 1);
	g_assert_cmpuint(l.lost, ==, 1);
	/* steps 3..5 lost: after 0.35 s without a command it falls to zero */
	for (int k = 3; k <= 5; k++) {
		umb_hil_link_sensor(&l, &in, s);
		c = umb_hil_link_command(&l, 0.1 * (k - 1));
	}
	g_assert_cmpfloat(c->wheel_torque_Nm[0], ==, 0.0);
	g_assert_cmpuint(l.timeouts, ==, 1);
	g_assert_cmpint(l.safe, ==, 1);
	/* recovery */
	umb_hil_link_sensor(&l, &in, s);
	send_cmd(&l, 0.25, 3, l.sensor_seq, 0.5);
	c = umb_hil_link_command(&l, 0.5);
	g_assert_cmpfloat(c->wheel_torque_Nm[0], ==, 0.25);
	g_assert_cmpuint(l.accepted, ==, 2);
}

static void send_out(struct umb_hil_link *l, const struct umb_ctrl_output *out, uint32_t seq,
		     uint32_t ack, double t)
{
	uint8_t a[UMB_HIL_ACTUATOR_SIZE];
	umb_hil_encode_actuator(out, seq, ack, a);
	umb_hil_link_receive(l, a, sizeof a, t);
}

/* Regression (issue 17): one stale packet with a sequence number near the
 * 32-bit wrap made every later valid command a duplicate for the rest of
 * the run.  Late packets now move nothing, and "newer" is serial-number
 * arithmetic, so a peer whose counter wraps keeps being accepted. */
static void test_seq_wrap(void)
{
	struct umb_hil_link l;
	struct umb_ctrl_input in;
	uint8_t s[UMB_HIL_SENSOR_SIZE];

	fill_input(&in);
	umb_hil_link_init(&l, 1.0);
	umb_hil_link_sensor(&l, &in, s);
	send_cmd(&l, 0.5, 10, l.sensor_seq, 0.0);
	g_assert_cmpuint(l.accepted, ==, 1);
	/* stale packets: near the wrap (older in serial arithmetic), and
	 * far ahead but answering an old sensor packet */
	umb_hil_link_sensor(&l, &in, s);
	send_cmd(&l, 9.0, 0xFFFFFFF0u, 1, 0.1);
	send_cmd(&l, 9.0, 10u + 0x7FFFFFF0u, 1, 0.1);
	g_assert_cmpuint(l.duplicate + l.late, ==, 2);
	/* every later valid command is taken */
	for (uint32_t k = 0; k < 20; k++) {
		if (k)
			umb_hil_link_sensor(&l, &in, s);
		send_cmd(&l, 0.1 * k, 11 + k, l.sensor_seq, 0.1 * (k + 1));
		const struct umb_ctrl_output *c = umb_hil_link_command(&l, 0.1 * (k + 1));
		g_assert_cmpfloat(c->wheel_torque_Nm[0], ==, 0.1 * k);
	}
	g_assert_cmpuint(l.accepted, ==, 21);
	/* a peer counter crossing the wrap: 2^32 - 2, 2^32 - 1, 0, 1 all accepted */
	umb_hil_link_init(&l, 1.0);
	for (uint32_t k = 0; k < 4; k++) {
		umb_hil_link_sensor(&l, &in, s);
		send_cmd(&l, 1.0, 0xFFFFFFFEu + k, l.sensor_seq, 0.1 * k);
	}
	g_assert_cmpuint(l.accepted, ==, 4);
	g_assert_cmpuint(l.duplicate, ==, 0);
	/* and a real duplicate of the last one is still one */
	send_cmd(&l, 1.0, 1, l.sensor_seq, 0.4);
	g_assert_cmpuint(l.duplicate, ==, 1);
}

/* Regression (issue 17): one well-formed packet with a huge actuator value
 * aborted the run.  Values beyond UMB_HIL_MAX_ABS are refused and counted;
 * a body torque above the configured limit is scaled to it (direction kept)
 * and counted. */
static void test_actuator_range(void)
{
	struct umb_hil_link l;
	struct umb_ctrl_input in;
	struct umb_ctrl_output out;
	uint8_t s[UMB_HIL_SENSOR_SIZE];
	const struct umb_ctrl_output *c;

	fill_input(&in);
	umb_hil_link_init(&l, 1.0);
	umb_hil_link_set_limits(&l, 0.01);
	memset(&out, 0, sizeof out);
	out.torque_b_Nm[0] = 3.0;
	out.torque_b_Nm[1] = 4.0;
	umb_hil_link_sensor(&l, &in, s);
	send_out(&l, &out, 1, l.sensor_seq, 0.0);
	c = umb_hil_link_command(&l, 0.0);
	umb_assert_rel(c->torque_b_Nm[0], 0.006, 1e-15, "clamped x (0.01 * 3/5)");
	umb_assert_rel(c->torque_b_Nm[1], 0.008, 1e-15, "clamped y (0.01 * 4/5)");
	g_assert_cmpuint(l.clamped, ==, 1);
	/* huge values: refused, the last command is held */
	umb_hil_link_sensor(&l, &in, s);
	memset(&out, 0, sizeof out);
	out.wheel_torque_Nm[2] = 1e300;
	send_out(&l, &out, 2, l.sensor_seq, 0.1);
	memset(&out, 0, sizeof out);
	out.mtq_dipole_Am2[1] = -2e9;
	send_out(&l, &out, 3, l.sensor_seq, 0.1);
	c = umb_hil_link_command(&l, 0.1);
	g_assert_cmpuint(l.out_of_range, ==, 2);
	g_assert_cmpuint(l.accepted, ==, 1);
	umb_assert_rel(c->torque_b_Nm[1], 0.008, 1e-15, "held command");
	/* within range and within the limit: taken as is */
	memset(&out, 0, sizeof out);
	out.torque_b_Nm[2] = -0.005;
	out.wheel_torque_Nm[0] = 1e9;
	send_out(&l, &out, 4, l.sensor_seq, 0.1);
	g_assert_cmpuint(l.accepted, ==, 2);
	g_assert_cmpfloat(l.cmd.torque_b_Nm[2], ==, -0.005);
	g_assert_cmpuint(l.clamped, ==, 1);
}

/* Sensor packet version 2 carries the controller's target (a [slew] reference, its
 * rate and acceleration); version 1 is still written on request, byte for byte the
 * first layout (bytes 0..243 of version 2 but the version field, the CRC at 244), and
 * both are read; a packet whose size does not match its version is refused. */
static void test_sensor_versions(void)
{
	struct umb_ctrl_input in, back;
	struct umb_hil_link l;
	struct umb_err err = { 0 };
	uint8_t v2[UMB_HIL_SENSOR_SIZE], v1[UMB_HIL_SENSOR_SIZE];
	uint32_t seq;

	fill_input(&in);
	in.q_target_bi[0] = 0.9659258262890683;
	in.q_target_bi[1] = 0.25881904510252074;
	in.w_target_rad_s[0] = -8.7e-3;
	in.dw_target_rad_s2[0] = -4.4e-4;
	g_assert_cmpuint(umb_hil_encode_sensor_version(&in, 9, 2, v2), ==, 332);
	g_assert_cmpuint(umb_hil_encode_sensor_version(&in, 9, 1, v1), ==, 248);
	g_assert_cmpuint(v2[4], ==, 2);
	g_assert_cmpuint(v1[4], ==, 1);
	g_assert_cmpint(memcmp(v1 + 6, v2 + 6, 244 - 6), ==, 0);
	g_assert_cmpint(memcmp(v1, "UMBS", 4), ==, 0);

	g_assert_cmpint(umb_hil_decode_sensor(v2, 332, &back, &seq), ==, 0);
	g_assert_cmpuint(seq, ==, 9);
	for (int k = 0; k < 4; k++)
		g_assert_cmpfloat(back.q_target_bi[k], ==, in.q_target_bi[k]);
	g_assert_cmpfloat(back.w_target_rad_s[0], ==, -8.7e-3);
	g_assert_cmpfloat(back.dw_target_rad_s2[0], ==, -4.4e-4);
	g_assert_cmpfloat(back.wheel_speed_rad_s[1], ==, 150);

	g_assert_cmpint(umb_hil_decode_sensor(v1, 248, &back, &seq), ==, 0);
	g_assert_cmpfloat(back.q_bi_meas[1], ==, -0.5);
	g_assert_cmpfloat(back.q_target_bi[0], ==, 0);
	g_assert_cmpfloat(back.w_target_rad_s[0], ==, 0);

	/* sizes that do not match the version */
	g_assert_cmpint(umb_hil_decode_sensor(v2, 248, &back, &seq), ==, -1);
	g_assert_cmpint(umb_hil_decode_sensor(v1, 332, &back, &seq), ==, -1);
	/* every flipped byte of a version-2 packet is caught */
	for (size_t i = 0; i < sizeof v2; i++) {
		v2[i] ^= 0x04;
		g_assert_cmpint(umb_hil_decode_sensor(v2, sizeof v2, &back, &seq), ==, -1);
		v2[i] ^= 0x04;
	}

	/* the link writes version 2 unless told otherwise */
	umb_hil_link_init(&l, 0.5);
	g_assert_cmpuint(umb_hil_link_sensor(&l, &in, v2), ==, 332);
	g_assert_cmpint(umb_hil_link_set_sensor_version(&l, 1, &err), ==, UMB_OK);
	g_assert_cmpuint(umb_hil_link_sensor(&l, &in, v1), ==, 248);
	g_assert_cmpint(umb_hil_decode_sensor(v1, 248, &back, &seq), ==, 0);
	g_assert_cmpuint(seq, ==, 2);
	g_assert_cmpint(umb_hil_link_set_sensor_version(&l, 3, &err), ==, UMB_ERR_INVALID);
	g_assert_nonnull(strstr(err.msg, "version 3"));
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/hil/roundtrip", test_roundtrip);
	g_test_add_func("/hil/sensor-versions", test_sensor_versions);
	g_test_add_func("/hil/link-rules", test_link_rules);
	g_test_add_func("/hil/seq-wrap", test_seq_wrap);
	g_test_add_func("/hil/actuator-range", test_actuator_range);
	return g_test_run();
}
