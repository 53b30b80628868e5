/* Real-time HiL over loopback UDP: this test is the external computer.  It
 * answers every sensor packet of `umbra sim --realtime` with an actuator
 * packet (a rate-damping law), and also sends malformed and duplicated
 * packets; the run of 10 s must count every bad packet and report its
 * overruns (a wall-clock figure, so only logged here: bench-sim measures it),
 * and the closed loop must damp the rate. */
#include <arpa/inet.h>
#include <math.h>
#include <netinet/in.h>
#include <poll.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include <glib.h>
#include <glib/gstdio.h>

#include "umbra/hil.h"
#include "testutil.h"

static int bind_udp(int port)
{
	struct sockaddr_in a;
	int fd = socket(AF_INET, SOCK_DGRAM, 0);
	memset(&a, 0, sizeof a);
	a.sin_family = AF_INET;
	a.sin_port = htons((uint16_t)port);
	a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
	if (fd < 0 || bind(fd, (struct sockaddr *)&a, sizeof a))
		return -1;
	return fd;
}

static void test_loopback(void)
{
	char *dir = g_dir_make_tmp("umbra-hil-XXXXXX", NULL);
	int peer_fd = -1, sim_port = 0, peer_port = 0;
	/* find two free ports on loopback */
	for (int p = 47200 + (int)(getpid() % 500) * 2; p < 49000 && peer_fd < 0; p += 2) {
		int probe = bind_udp(p);
		if (probe < 0)
			continue;
		close(probe);
		peer_fd = bind_udp(p + 1);
		if (peer_fd >= 0) {
			sim_port = p;
			peer_port = p + 1;
		}
	}
	g_assert_cmpint(peer_fd, >=, 0);
	char *listen = g_strdup_printf("simulation.hil_listen=127.0.0.1:%d", sim_port);
	char *peer = g_strdup_printf("simulation.hil_peer=127.0.0.1:%d", peer_port);
	char *scen = umb_test_src_path("data/scenarios/kepler-leo-pd.ini"), *top = umb_test_src_path(".");
	const char *argv[] = { umb_test_exe(), "sim", scen, "-o", dir, "--duration", "10", "--realtime",
			       "--set", "simulation.hil=udp", "--set", listen, "--set", peer,
			       "--set", "simulation.hil_wait_s=0.05", "--set", "attitude.w_b_rad_s=0.01,-0.02,0.015",
			       "--set", "controller.law=none", NULL };
	GPid pid;
	GError *ge = NULL;
	int err_fd;
	g_assert_true(g_spawn_async_with_pipes(top, (char **)argv, NULL, G_SPAWN_DO_NOT_REAP_CHILD, NULL, NULL,
					       &pid, NULL, NULL, &err_fd, &ge));
	struct sockaddr_in sim_addr;
	memset(&sim_addr, 0, sizeof sim_addr);
	sim_addr.sin_family = AF_INET;
	sim_addr.sin_port = htons((uint16_t)sim_port);
	sim_addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);

	uint32_t seq = 0;
	int answered = 0, malformed_sent = 0, dup_sent = 0, no_target = 0;
	double w_first = -1, w_last = -1;
	uint8_t last_pkt[UMB_HIL_ACTUATOR_SIZE];
	/* the simulation's stderr is read as it comes: its end (the process has
	 * exited) ends the loop at once instead of after a silent timeout */
	char errtext[4096] = "";
	size_t elen = 0;
	for (;;) {
		struct pollfd p[2] = { { peer_fd, POLLIN, 0 }, { err_fd, POLLIN, 0 } };
		uint8_t buf[512];
		if (poll(p, 2, 3000) <= 0)
			break; /* silent for 3 s: the simulation hangs or is over */
		if (p[1].revents) {
			char scratch[512];
			int full = elen + 1 >= sizeof errtext; /* keep the first 4 kB */
			ssize_t en = full ? read(err_fd, scratch, sizeof scratch)
					  : read(err_fd, errtext + elen, sizeof errtext - 1 - elen);
			if (en <= 0)
				break; /* stderr closed: the simulation is over */
			if (!full) {
				elen += (size_t)en;
				errtext[elen] = '\0';
			}
		}
		if (!(p[0].revents & POLLIN))
			continue;
		ssize_t n = recv(peer_fd, buf, sizeof buf, 0);
		struct umb_ctrl_input in;
		uint32_t sseq;
		if (n <= 0 || umb_hil_decode_sensor(buf, (size_t)n, &in, &sseq))
			continue;
		double w = sqrt(in.w_b_meas_rad_s[0] * in.w_b_meas_rad_s[0] + in.w_b_meas_rad_s[1] * in.w_b_meas_rad_s[1] +
				in.w_b_meas_rad_s[2] * in.w_b_meas_rad_s[2]);
		/* version 2: the controller's target (the scenario's target_q_bi, a unit quaternion) */
		double qt = sqrt(in.q_target_bi[0] * in.q_target_bi[0] + in.q_target_bi[1] * in.q_target_bi[1] +
				 in.q_target_bi[2] * in.q_target_bi[2] + in.q_target_bi[3] * in.q_target_bi[3]);
		if (n != UMB_HIL_SENSOR_SIZE || !(fabs(qt - 1) < 1e-12))
			no_target++;
		if (w_first < 0)
			w_first = w;
		w_last = w;
		/* every 10th step: a malformed packet first */
		if (sseq % 10 == 5) {
			uint8_t junk[40] = { 'U', 'M', 'B', 'A' };
			sendto(peer_fd, junk, sizeof junk, 0, (struct sockaddr *)&sim_addr, sizeof sim_addr);
			malformed_sent++;
		}
		struct umb_ctrl_output out;
		memset(&out, 0, sizeof out);
		for (int i = 0; i < 3; i++) /* rate damping through the three wheels: body torque -kd w */
			out.wheel_torque_Nm[i] = 100.0 * in.w_b_meas_rad_s[i];
		umb_hil_encode_actuator(&out, ++seq, sseq, last_pkt);
		sendto(peer_fd, last_pkt, sizeof last_pkt, 0, (struct sockaddr *)&sim_addr, sizeof sim_addr);
		answered++;
		/* every 10th step: the same packet again */
		if (sseq % 10 == 7) {
			sendto(peer_fd, last_pkt, sizeof last_pkt, 0, (struct sockaddr *)&sim_addr, sizeof sim_addr);
			dup_sent++;
		}
	}
	int status;
	g_assert_cmpint(waitpid(pid, &status, 0), ==, pid);
	close(err_fd);
	if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
		g_error("umbra sim failed: %s", errtext);
	g_spawn_close_pid(pid);
	close(peer_fd);

	char *sum = g_build_filename(dir, "summary.json", NULL), *text;
	g_assert_true(g_file_get_contents(sum, &text, NULL, NULL));
	g_test_message("peer answered %d, malformed %d, duplicates %d; summary: %s", answered, malformed_sent, dup_sent, text);
	g_assert_cmpint(answered, >=, 100);
	g_assert_cmpint(no_target, ==, 0);
	/* overruns depend on the machine's load: reported, never asserted */
	g_assert_nonnull(strstr(text, "\"overruns\": "));
	char want[64];
	snprintf(want, sizeof want, "\"malformed\": %d,", malformed_sent);
	g_assert_nonnull(strstr(text, want));
	/* a duplicate arrives while the simulator still waits or at the next
	 * step: counted as duplicate either way */
	snprintf(want, sizeof want, "\"duplicate\": %d,", dup_sent);
	g_assert_nonnull(strstr(text, want));
	/* rate damping closed through the peer: the wheels' 0.2 N m limit on
	 * ~1200 kg m^2 takes ~10% off the rate in 10 s (the built-in law gives
	 * the same trajectory: |w| 0.0278 -> 0.0250 rad/s) */
	g_assert_cmpfloat(w_last, <, 0.95 * w_first);
	g_free(text);
	g_free(sum);
	char *cmd = g_strdup_printf("rm -rf '%s'", dir);
	if (system(cmd)) {}
	g_free(cmd);
	g_free(dir);
	g_free(listen);
	g_free(peer);
	g_free(scen);
	g_free(top);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/sim-hil/loopback-10s", test_loopback);
	return g_test_run();
}
