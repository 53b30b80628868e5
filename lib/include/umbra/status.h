/* Umbra: status codes and error detail shared by every module.
 *
 * Fallible functions return enum umb_status and, when given a non-NULL
 * struct umb_err, fill it with a human-readable detail that names the file,
 * line or element at fault.  Outputs are left untouched on failure.
 */
#ifndef UMBRA_STATUS_H
#define UMBRA_STATUS_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

enum umb_status {
	UMB_OK = 0,
	UMB_ERR_INVALID,     /* invalid argument or value (programmer or user) */
	UMB_ERR_IO,          /* cannot open, read or write a file */
	UMB_ERR_PARSE,       /* malformed input text or file */
	UMB_ERR_FORMAT,      /* unsupported or damaged binary format */
	UMB_ERR_RANGE,       /* value outside the model's validity range */
	UMB_ERR_NOMEM,       /* allocation failed */
	UMB_ERR_UNSUPPORTED, /* feature not built in or not supported */
	UMB_ERR_BACKEND,     /* error reported by Embree, GL, assimp, MPI ... */
	UMB_ERR_CANCELLED,   /* a long operation was cancelled by its caller */
};

/* Error detail.  Zero-initialise it; umb_err_set() fills it. */
struct umb_err {
	enum umb_status status;
	char msg[512];
};

/* Short English name of a status code ("ok", "invalid argument", ...). */
const char *umb_status_str(enum umb_status status);

/* Record status and a printf-style message in err (err may be NULL).
 * Returns status so callers can write `return umb_err_set(err, ...)`. */
enum umb_status umb_err_set(struct umb_err *err, enum umb_status status,
			    const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));

/* Prefix an existing message with more context ("file.obj: " + msg). */
void umb_err_prefix(struct umb_err *err, const char *fmt, ...)
	__attribute__((format(printf, 2, 3)));

/* Clear err (status UMB_OK, empty message).  err may be NULL. */
void umb_err_clear(struct umb_err *err);

#ifdef __cplusplus
}
#endif

#endif
