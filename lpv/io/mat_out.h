/* Private: MAT 5 files through matio for the writers of lpv/io and synth/io (the gridded
 * plant, the controller). matio writes to a named file, so the temporary file of
 * mlpv__afile_open is closed and handed to matio by name, then renamed by mlpv__afile_commit.
 * matio does not check its fwrite calls, so a full disk would go unnoticed: the file is
 * opened again and read back (every variable counted, the last one's value checked) before
 * the rename. */
#ifndef MLPV_MAT_OUT_H
#define MLPV_MAT_OUT_H

#include "afile.h"
#include "mlpv/ss.h"
#include "mlpv/status.h"

#include "matio_lazy.h"
#include <stddef.h>

typedef struct {
    mat_t *mat;
    int nvars;
    mlpv__afile a;
} mlpv__mat_file;

/* DIR/.NAME.tmp.XXXXXX opened by matio. */
mlpv_status mlpv__mat_begin(mlpv__mat_file *w, const char *dir, const char *name, mlpv_error *err);
/* s: how the writing went. MLPV_OK: close, read back (nvars variables, the scalar last_var
 * equal to last_value: write it last) and rename onto DIR/NAME; else (or if that fails)
 * remove the temporary file. Returns the status. */
mlpv_status mlpv__mat_end(mlpv__mat_file *w, mlpv_status s, const char *last_var, double last_value,
                          mlpv_error *err);

/* A rows x cols (x pages x pages2 when those are > 0) double array; data column-major, not
 * copied. */
mlpv_status mlpv__mat_put_double(mlpv__mat_file *w, const char *name, const double *data, size_t rows,
                                 size_t cols, size_t pages, size_t pages2, mlpv_error *err);
mlpv_status mlpv__mat_put_scalar(mlpv__mat_file *w, const char *name, double x, mlpv_error *err);
/* A 1 x n char array (UTF-8 decoded to MATLAB's UTF-16; beyond the BMP and bad bytes '?'). */
mlpv_status mlpv__mat_put_string(mlpv__mat_file *w, const char *name, const char *str, mlpv_error *err);
/* An n x 1 cell array of strings. */
mlpv_status mlpv__mat_put_names(mlpv__mat_file *w, const char *name, const char (*names)[MLPV_NAME_LEN],
                                int n, mlpv_error *err);
/* An n x 1 cell array of column vectors v[i] (count[i] values). */
mlpv_status mlpv__mat_put_vectors(mlpv__mat_file *w, const char *name, const double *const *v,
                                  const int *count, int n, mlpv_error *err);

#endif
