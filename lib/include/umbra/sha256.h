/* Umbra: SHA-256 message digest (FIPS 180-4), for file provenance
 * (mesh source files, table headers). */
#ifndef UMBRA_SHA256_H
#define UMBRA_SHA256_H

#include <stddef.h>
#include <stdint.h>

#include "umbra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Incremental hashing state; caller-owned (umb_sha256_init / _update / _final). */
struct umb_sha256 {
	uint32_t h[8];      /* intermediate hash value H(i) */
	uint64_t n_bytes;   /* message length so far (bytes) */
	uint8_t block[64];  /* pending partial block */
	size_t fill;        /* bytes in block */
};

/* Start a new digest. */
void umb_sha256_init(struct umb_sha256 *s);

/* Append len bytes of data (data may be NULL when len is 0). */
void umb_sha256_update(struct umb_sha256 *s, const void *data, size_t len);

/* Finish: write the 32-byte digest to out.  s must be re-initialised before reuse. */
void umb_sha256_final(struct umb_sha256 *s, uint8_t out[32]);

/* One-shot digest of a buffer. */
void umb_sha256(const void *data, size_t len, uint8_t out[32]);

/* Digest of a whole file's bytes.  path: file to read.
 * Returns UMB_OK and out, or UMB_ERR_IO naming the file (out untouched). */
enum umb_status umb_sha256_file(const char *path, uint8_t out[32], struct umb_err *err);

/* Lower-case hexadecimal form of a digest: hex gets 64 characters and a NUL. */
void umb_sha256_hex(const uint8_t digest[32], char hex[65]);

#ifdef __cplusplus
}
#endif

#endif
