/* SHA-256 known answers: FIPS 180-2 Appendix B / NIST CSRC "SHA256.pdf"
 * example vectors, plus split-update consistency. */
#include <string.h>

#include <glib.h>
#include <glib/gstdio.h>
#include <unistd.h>

#include "umbra/sha256.h"
#include "testutil.h"

static void check_hex(const void *data, size_t len, const char *expect)
{
	uint8_t d[32];
	char hex[65];
	umb_sha256(data, len, d);
	umb_sha256_hex(d, hex);
	g_assert_cmpstr(hex, ==, expect);
}

/* NIST examples: "abc" (one block), the 448-bit two-block message, the empty
 * message, and one million 'a' (FIPS 180-2 B.3).  A digest is exact: any
 * error is a wrong bit, so the tolerance is zero. */
static void test_vectors(void)
{
	char *million = g_malloc(1000000);

	check_hex("abc", 3, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
	check_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq", 56,
		  "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
	check_hex("", 0, "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
	memset(million, 'a', 1000000);
	check_hex(million, 1000000, "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
	g_free(million);
	g_test_message("VALIDATION|SHA-256|FIPS 180-2 App. B / NIST examples|4|0|0|bits");
}

/* Feeding the same bytes in uneven pieces gives the same digest (block-boundary handling). */
static void test_split(void)
{
	uint8_t msg[300], whole[32], parts[32];
	struct umb_sha256 s;

	for (size_t i = 0; i < sizeof msg; i++)
		msg[i] = (uint8_t)(i * 7 + 3);
	umb_sha256(msg, sizeof msg, whole);
	for (size_t cut = 0; cut <= sizeof msg; cut += 13) {
		umb_sha256_init(&s);
		umb_sha256_update(&s, msg, cut / 2);
		umb_sha256_update(&s, msg + cut / 2, cut - cut / 2);
		umb_sha256_update(&s, msg + cut, sizeof msg - cut);
		umb_sha256_final(&s, parts);
		g_assert_cmpmem(whole, 32, parts, 32);
	}
}

static void test_file(void)
{
	GError *gerr = NULL;
	char *path = NULL;
	int fd = g_file_open_tmp("umbra-sha-XXXXXX", &path, &gerr);
	uint8_t d[32], keep[32];
	char hex[65];
	struct umb_err err = { 0 };

	g_assert_no_error(gerr);
	g_assert_cmpint(write(fd, "abc", 3), ==, 3);
	close(fd);
	g_assert_cmpint(umb_sha256_file(path, d, &err), ==, UMB_OK);
	umb_sha256_hex(d, hex);
	g_assert_cmpstr(hex, ==, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
	g_unlink(path);
	memset(keep, 0x5a, 32);
	memcpy(d, keep, 32);
	g_assert_cmpint(umb_sha256_file(path, d, &err), ==, UMB_ERR_IO);
	g_assert_nonnull(strstr(err.msg, path));
	g_assert_cmpmem(d, 32, keep, 32); /* untouched on failure */
	g_free(path);
}

int main(int argc, char **argv)
{
	g_test_init(&argc, &argv, NULL);
	g_test_add_func("/sha256/nist-vectors", test_vectors);
	g_test_add_func("/sha256/split-updates", test_split);
	g_test_add_func("/sha256/file", test_file);
	return g_test_run();
}
