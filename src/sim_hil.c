/* umbra sim: HiL over UDP.  The "controller" of spacecraft 0 sends the
 * sensor packet to the peer, waits up to hil_wait_s for the actuator packet
 * answering it, and applies the link rules of umbra/hil.h (docs/hil-protocol.md). */
#include "sim_tool.h"

#include <arpa/inet.h>
#include <errno.h>
#include <netdb.h>
#include <poll.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include "tool.h"

/* "host:port" -> address. */
static int resolve(const char *text, struct sockaddr_storage *ss, socklen_t *len)
{
	const char *colon = text ? strrchr(text, ':') : NULL;
	struct addrinfo hints, *res = NULL;
	char host[96];
	if (!colon || colon == text || (size_t)(colon - text) >= sizeof host)
		return -1;
	memcpy(host, text, (size_t)(colon - text));
	host[colon - text] = '\0';
	memset(&hints, 0, sizeof hints);
	hints.ai_family = AF_UNSPEC;
	hints.ai_socktype = SOCK_DGRAM;
	hints.ai_flags = AI_NUMERICHOST | AI_NUMERICSERV;
	if (getaddrinfo(host, colon + 1, &hints, &res) || !res)
		return -1;
	memcpy(ss, res->ai_addr, res->ai_addrlen);
	*len = (socklen_t)res->ai_addrlen;
	freeaddrinfo(res);
	return 0;
}

enum umb_status sim_hil_open(struct sim_hil *h, const char *listen, const char *peer, double wait_s,
			     double timeout_s, struct umb_err *err)
{
	struct sockaddr_storage la;
	socklen_t ll;
	socklen_t pl;
	memset(h, 0, sizeof *h);
	h->fd = -1;
	if (resolve(listen, &la, &ll))
		return umb_err_set(err, UMB_ERR_INVALID, "[simulation] hil_listen = '%s': expected a numeric address:port",
				   listen ? listen : "");
	if (resolve(peer, (struct sockaddr_storage *)(void *)h->peer, &pl))
		return umb_err_set(err, UMB_ERR_INVALID, "[simulation] hil_peer = '%s': expected a numeric address:port",
				   peer ? peer : "");
	h->peer_len = (unsigned)pl;
	h->fd = socket(la.ss_family, SOCK_DGRAM | SOCK_CLOEXEC, 0);
	if (h->fd < 0 || bind(h->fd, (struct sockaddr *)&la, ll)) {
		int e = errno;
		if (h->fd >= 0)
			close(h->fd);
		h->fd = -1;
		return umb_err_set(err, UMB_ERR_IO, "HiL: cannot bind %s: %s", listen, strerror(e));
	}
	h->wait_s = wait_s;
	umb_hil_link_init(&h->link, timeout_s);
	return UMB_OK;
}

void sim_hil_close(struct sim_hil *h)
{
	if (h->fd >= 0)
		close(h->fd);
	h->fd = -1;
}

int sim_hil_step(void *state, const struct umb_ctrl_input *in, struct umb_ctrl_output *out)
{
	struct sim_hil *h = state;
	uint8_t pkt[UMB_HIL_SENSOR_SIZE], buf[512];
	double deadline = tool_now_s() + h->wait_s;

	size_t len = umb_hil_link_sensor(&h->link, in, pkt);
	/* a sensor packet that cannot be sent shows up as a lost command */
	(void)sendto(h->fd, pkt, len, 0, (struct sockaddr *)(void *)h->peer, h->peer_len);
	for (;;) {
		double left = deadline - tool_now_s();
		struct pollfd p = { h->fd, POLLIN, 0 };
		ssize_t n;
		if (h->link.fresh || left <= 0)
			break;
		if (poll(&p, 1, (int)(left * 1000.0) + 1) <= 0)
			break;
		while ((n = recv(h->fd, buf, sizeof buf, MSG_DONTWAIT)) >= 0)
			umb_hil_link_receive(&h->link, buf, (size_t)n, in->t_s);
	}
	*out = *umb_hil_link_command(&h->link, in->t_s);
	return 0;
}
