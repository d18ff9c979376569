/* Private: the mlpv-lpv readers' shared pieces (lpv_file.c JSON, lpv_file_mat.c MAT). */
#ifndef MLPV_LPV_FILE_IMPL_H
#define MLPV_LPV_FILE_IMPL_H

#include "mlpv/lpv_file.h"

#include <stdarg.h>

#define MLPV_LPV_FORMAT_NAME "mlpv-lpv"

typedef struct {
    const char *name; /* the file, for messages */
    mlpv_error *err;
} mlpv__lpvf_ctx;

/* MLPV_ESCENARIO "NAME: message". */
mlpv_status mlpv__lpvf_fail(const mlpv__lpvf_ctx *c, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
int mlpv__lpvf_is_mat(const char *path);
mlpv_status mlpv__lpvf_read_mat(const char *path, mlpv_lpvsys *s, mlpv_error *err);

#endif
