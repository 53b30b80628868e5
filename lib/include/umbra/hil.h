/* Umbra: hardware-in-the-loop (HiL) packet layout and link bookkeeping.
 *
 * The simulator sends a SENSOR packet every external step and expects an
 * ACTUATOR packet back from the external computer.  Both are little-endian,
 * fixed size, with a sequence number and a CRC-32 (IEEE, as umb_crc32) over
 * every byte before the CRC.  Layout (docs/hil-protocol.md):
 *
 *   sensor packet (version 2: UMB_HIL_SENSOR_SIZE bytes; version 1:
 *   UMB_HIL_SENSOR_V1_SIZE, bytes 0..243 the same, the CRC at 244)
 *     0  char[4]  magic "UMBS"
 *     4  u16      version (UMB_HIL_SENSOR_VERSION, or 1)
 *     6  u16      n_wheels
 *     8  u32      seq          (increments by 1 per step, from 1)
 *    12  u32      reserved (0)
 *    16  f64      t_s
 *    24  f64[4]   q_bi_meas
 *    56  f64[3]   w_b_meas_rad_s
 *    80  f64[3]   sun_b        (zeros when not valid)
 *   104  f64[3]   b_b_T
 *   128  f64[3]   r_i_m
 *   152  f64[3]   v_i_m_s
 *   176  f64[8]   wheel_speed_rad_s
 *   240  u32      flags        (bit 0 q_valid, bit 1 sun_valid)
 *   244  u32      reserved (0)   (version 1: crc32, end)
 *   248  f64[4]   q_target_bi      the controller's target ([slew] reference)
 *   280  f64[3]   w_target_rad_s   its rate (reference axes; 0 for a fixed target)
 *   304  f64[3]   dw_target_rad_s2 its acceleration
 *   328  u32      crc32
 *
 *   actuator packet (UMB_HIL_ACTUATOR_SIZE bytes)
 *     0  char[4]  magic "UMBA"
 *     4  u16      version (UMB_HIL_ACTUATOR_VERSION, 1)
 *     6  u16      reserved (0)
 *     8  u32      seq          (peer's own counter, increasing)
 *    12  u32      ack_seq      (sensor seq this command answers)
 *    16  f64[8]   wheel_torque_Nm
 *    80  f64[3]   mtq_dipole_Am2
 *   104  f64[3]   torque_b_Nm
 *   128  u32      crc32
 *
 * Link rules (struct umb_hil_link): a packet with wrong size, magic,
 * version, CRC or a non-finite value is MALFORMED and dropped; a value
 * beyond +-UMB_HIL_MAX_ABS is OUT_OF_RANGE and the packet dropped; a seq not
 * newer than the last accepted one (serial-number arithmetic, RFC 1982, so
 * the 32-bit wrap is seamless) is a DUPLICATE and dropped; an ack_seq other
 * than the sensor packet of the current step is LATE and dropped, and moves
 * nothing (a stale packet, near the wrap or not, cannot make later valid
 * commands look like duplicates); a body torque above the configured limit
 * is scaled down to it and counted CLAMPED; a step without a fresh valid
 * command is LOST and holds the last command; after `timeout_s` without a
 * valid command the command falls to safe zero.
 */
#ifndef UMBRA_HIL_H
#define UMBRA_HIL_H

#include <stddef.h>
#include <stdint.h>

#include "umbra/controller.h"
#include "umbra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Packet versions: the sensor packet is at version 2 (the controller's target
 * appended); the simulator still writes version 1 on request
 * (umb_hil_link_set_sensor_version, [simulation] hil_version = 1) and the
 * decoder reads both.  The actuator packet is unchanged at version 1. */
#define UMB_HIL_SENSOR_VERSION 2u
#define UMB_HIL_ACTUATOR_VERSION 1u
#define UMB_HIL_VERSION UMB_HIL_ACTUATOR_VERSION /* the version-1 name, kept for old peers */
#define UMB_HIL_SENSOR_SIZE 332u
#define UMB_HIL_SENSOR_V1_SIZE 248u
#define UMB_HIL_ACTUATOR_SIZE 132u
/* Largest magnitude of any actuator value (N m, A m^2) a packet may carry. */
#define UMB_HIL_MAX_ABS 1e9

/* Serialise the sensor packet of one step into buf[UMB_HIL_SENSOR_SIZE] (version 2). */
void umb_hil_encode_sensor(const struct umb_ctrl_input *in, uint32_t seq, uint8_t *buf);

/* The same in the given layout version (1 or 2; anything else writes 2) into
 * buf[UMB_HIL_SENSOR_SIZE]; returns the packet's size. */
size_t umb_hil_encode_sensor_version(const struct umb_ctrl_input *in, uint32_t seq, unsigned version, uint8_t *buf);

/* Parse a sensor packet of version 1 or 2 (for test peers and external computers
 * written in C); a version-1 packet leaves the target fields zero.
 * Returns 0, or -1 if malformed. */
int umb_hil_decode_sensor(const uint8_t *buf, size_t len, struct umb_ctrl_input *in, uint32_t *seq);

/* Serialise an actuator packet into buf[UMB_HIL_ACTUATOR_SIZE]. */
void umb_hil_encode_actuator(const struct umb_ctrl_output *out, uint32_t seq, uint32_t ack_seq,
			     uint8_t *buf);

/* Parse an actuator packet.  Returns 0, or -1 if malformed (out untouched). */
int umb_hil_decode_actuator(const uint8_t *buf, size_t len, struct umb_ctrl_output *out,
			    uint32_t *seq, uint32_t *ack_seq);

struct umb_hil_link {
	double timeout_s;            /* time without a valid command before safe zero */
	double max_torque_Nm;        /* limit of |torque_b_Nm| (0: none) */
	struct umb_ctrl_output cmd;  /* command in force */
	double last_valid_t_s;       /* time of the last valid command */
	uint32_t last_peer_seq;      /* highest accepted peer seq */
	uint32_t sensor_seq;         /* seq of the last sensor packet sent */
	int fresh;                   /* a valid command arrived for the current step */
	int safe;                    /* the command is the safe zero after a time-out */
	unsigned sensor_version;     /* layout of the sensor packets sent (2; 1 for old peers) */
	/* counters */
	uint64_t sent, accepted, malformed, duplicate, late, lost, timeouts, out_of_range, clamped;
};

void umb_hil_link_init(struct umb_hil_link *l, double timeout_s);

/* Limit of the commanded body torque magnitude (N m, 0: none); a larger
 * command is scaled down to it and counted in `clamped`.  Wheel torques and
 * dipoles are limited by the simulator's actuators. */
void umb_hil_link_set_limits(struct umb_hil_link *l, double max_torque_Nm);

/* Layout version of the sensor packets to send (1 or UMB_HIL_SENSOR_VERSION, the
 * default); UMB_ERR_INVALID for another. */
enum umb_status umb_hil_link_set_sensor_version(struct umb_hil_link *l, unsigned version, struct umb_err *err);

/* Before the step at t_s: encode the sensor packet with the next seq into
 * buf[UMB_HIL_SENSOR_SIZE]; returns its size. */
size_t umb_hil_link_sensor(struct umb_hil_link *l, const struct umb_ctrl_input *in, uint8_t *buf);

/* A datagram arrived: classify and, if valid, take it as the command. */
void umb_hil_link_receive(struct umb_hil_link *l, const uint8_t *buf, size_t len, double t_s);

/* End of the wait for the step at t_s: count a lost command if none was
 * fresh, apply the time-out; returns the command to apply. */
const struct umb_ctrl_output *umb_hil_link_command(struct umb_hil_link *l, double t_s);

#ifdef __cplusplus
}
#endif

#endif
