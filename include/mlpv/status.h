/* Status codes and the error record every fallible function fills. */
#ifndef MLPV_STATUS_H
#define MLPV_STATUS_H

#include "mlpv/api.h"
#ifdef __cplusplus
extern "C" {
#endif

/* 0 = ok, negative = error. One table (status.c) gives each a name and a text. */
typedef enum {
    MLPV_OK = 0,
    MLPV_EINVAL = -1,   /* an argument is out of range or inconsistent */
    MLPV_ENOMEM = -2,   /* allocation failed */
    MLPV_ENUMERIC = -3, /* a numerical routine failed (LAPACK, non-finite result) */
    MLPV_ESOLVER = -4,  /* an external solver (CVODE, NLopt, CSDP) failed */
    MLPV_EIO = -5,      /* a file could not be read or written */
    MLPV_ESCENARIO = -6 /* a scenario file is malformed or has a bad value */
} mlpv_status;

/* What went wrong: filled by the function that fails, never printed by the library.
 * `path` and `line` are set for scenario errors (JSON path, 1-based line, 0 if unknown). */
typedef struct {
    mlpv_status status;
    char func[48];
    char path[160];
    int line;
    char message[512];
} mlpv_error;

MLPV_API const char *mlpv_status_name(mlpv_status s);   /* "MLPV_EINVAL" */
MLPV_API const char *mlpv_status_string(mlpv_status s); /* "invalid argument" */

/* Clear an error record (NULL is accepted). */
MLPV_API void mlpv_error_clear(mlpv_error *err);

/* Record an error and return its status, so callers can `return mlpv_error_set(...)`.
 * NULL err is accepted: the status is still returned. */
MLPV_API mlpv_status mlpv_error_set(mlpv_error *err, mlpv_status s, const char *func, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* Format an error for people: "path: message, line N" (or "func: message"). */
MLPV_API void mlpv_error_format(const mlpv_error *err, char *buf, int size);

#define MLPV_FAIL(err, s, ...) mlpv_error_set((err), (s), __func__, __VA_ARGS__)

#ifdef __cplusplus
}
#endif
#endif
