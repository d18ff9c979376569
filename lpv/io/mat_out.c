/* MAT 5 files through matio (mat_out.h), shared by lpv_export_mat.c and the controller's
 * writer in synth/io. */
#include "mat_out.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static mlpv_status put_var(mlpv__mat_file *w, matvar_t *v, const char *what, mlpv_error *err)
{
    if (!v) return MLPV_FAIL(err, MLPV_ENOMEM, "MAT variable %s", what);
    int rc = Mat_VarWrite(w->mat, v, MAT_COMPRESSION_NONE);
    Mat_VarFree(v);
    if (rc) return MLPV_FAIL(err, MLPV_EIO, "cannot write MAT variable %s (matio %d)", what, rc);
    w->nvars++;
    return MLPV_OK;
}

static matvar_t *double_var(const char *name, const double *data, size_t rows, size_t cols, size_t pages,
                            size_t pages2, int copy)
{
    size_t dims[4] = {rows, cols, pages, pages2};
    int rank = pages2 ? 4 : pages ? 3 : 2;
    return Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, rank, dims, (void *)data,
                         copy ? 0 : MAT_F_DONT_COPY_DATA);
}

mlpv_status mlpv__mat_put_double(mlpv__mat_file *w, const char *name, const double *data, size_t rows,
                                 size_t cols, size_t pages, size_t pages2, mlpv_error *err)
{
    return put_var(w, double_var(name, data, rows, cols, pages, pages2, 0), name, err);
}

mlpv_status mlpv__mat_put_scalar(mlpv__mat_file *w, const char *name, double x, mlpv_error *err)
{
    return mlpv__mat_put_double(w, name, &x, 1, 1, 0, 0, err);
}

/* MATLAB's characters are UTF-16 code units (matio passes uint16 through as is), so UTF-8 is
 * decoded; code points beyond the BMP and bad bytes become '?'. */
static matvar_t *char_var(const char *name, const char *str)
{
    size_t len = strlen(str), n = 0;
    uint16_t *u = malloc((len ? len : 1) * sizeof *u);
    if (!u) return NULL;
    for (const unsigned char *c = (const unsigned char *)str; *c;) {
        unsigned cp = *c, extra = cp < 0x80 ? 0 : (cp >> 5) == 6 ? 1 : (cp >> 4) == 14 ? 2 : 9;
        if (extra == 9) { /* a continuation or a 4-byte lead byte */
            u[n++] = '?', c++;
            while ((*c & 0xC0) == 0x80)
                c++;
            continue;
        }
        cp = extra ? cp & (0x3F >> extra) : cp;
        c++;
        unsigned k = 0;
        for (; k < extra && (*c & 0xC0) == 0x80; k++, c++)
            cp = (cp << 6) | (*c & 0x3F);
        u[n++] = k == extra ? (uint16_t)cp : '?';
    }
    size_t dims[2] = {1, n};
    matvar_t *v = Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UINT16, 2, dims, u, 0); /* copies */
    free(u);
    return v;
}

mlpv_status mlpv__mat_put_string(mlpv__mat_file *w, const char *name, const char *str, mlpv_error *err)
{
    return put_var(w, char_var(name, str), name, err);
}

/* An n x 1 cell array whose cell i is make(i). */
static mlpv_status put_cell(mlpv__mat_file *w, const char *name, int n,
                            matvar_t *(*make)(const void *ctx, int i), const void *ctx, mlpv_error *err)
{
    size_t dims[2] = {(size_t)n, 1};
    matvar_t *cell = Mat_VarCreate(name, MAT_C_CELL, MAT_T_CELL, 2, dims, NULL, 0);
    if (!cell) return MLPV_FAIL(err, MLPV_ENOMEM, "MAT variable %s", name);
    for (int i = 0; i < n; i++) {
        matvar_t *e = make(ctx, i);
        if (!e) {
            Mat_VarFree(cell);
            return MLPV_FAIL(err, MLPV_ENOMEM, "MAT variable %s", name);
        }
        Mat_VarSetCell(cell, i, e); /* returns the previous cell (none): i is in range */
    }
    return put_var(w, cell, name, err);
}

static matvar_t *name_cell(const void *ctx, int i)
{
    return char_var(NULL, ((const char(*)[MLPV_NAME_LEN])ctx)[i]);
}

mlpv_status mlpv__mat_put_names(mlpv__mat_file *w, const char *name, const char (*names)[MLPV_NAME_LEN],
                                int n, mlpv_error *err)
{
    return put_cell(w, name, n, name_cell, names, err);
}

typedef struct {
    const double *const *v;
    const int *count;
} vectors;

static matvar_t *vector_cell(const void *ctx, int i)
{
    const vectors *p = ctx;
    return double_var(NULL, p->v[i], (size_t)p->count[i], 1, 0, 0, 1); /* the cell owns a copy */
}

mlpv_status mlpv__mat_put_vectors(mlpv__mat_file *w, const char *name, const double *const *v,
                                  const int *count, int n, mlpv_error *err)
{
    vectors p = {v, count};
    return put_cell(w, name, n, vector_cell, &p, err);
}

mlpv_status mlpv__mat_begin(mlpv__mat_file *w, const char *dir, const char *name, mlpv_error *err)
{
    memset(w, 0, sizeof *w);
    mlpv_status s = mlpv__afile_open(&w->a, dir, name, err);
    if (s) return s;
    fclose(w->a.f); /* matio opens the file by name */
    w->a.f = NULL;
    if ((w->mat = Mat_CreateVer(w->a.tmp, NULL, MAT_FT_MAT5))) return MLPV_OK;
    s = mlpv__matio_error() ? MLPV_FAIL(err, MLPV_EIO, "cannot create %s: %s", w->a.final, mlpv__matio_error())
                            : MLPV_FAIL(err, MLPV_EIO, "cannot create %s (matio)", w->a.final);
    mlpv__afile_abort(&w->a);
    return s;
}

/* Read the file back: as many variables as written, the last one intact. */
static int read_back_ok(const char *file, int nvars, const char *last_var, double last_value)
{
    mat_t *mat = Mat_Open(file, MAT_ACC_RDONLY);
    if (!mat) return 0;
    int n = 0, ok = 0;
    matvar_t *v;
    while ((v = Mat_VarReadNextInfo(mat)) != NULL)
        n++, Mat_VarFree(v);
    if (n == nvars && (v = Mat_VarRead(mat, last_var)) != NULL) {
        ok = v->class_type == MAT_C_DOUBLE && v->data && v->nbytes == sizeof(double) &&
             *(const double *)v->data == last_value;
        Mat_VarFree(v);
    }
    Mat_Close(mat);
    return ok;
}

mlpv_status mlpv__mat_end(mlpv__mat_file *w, mlpv_status s, const char *last_var, double last_value,
                          mlpv_error *err)
{
    int rc = Mat_Close(w->mat);
    w->mat = NULL;
    if (!s && rc) s = MLPV_FAIL(err, MLPV_EIO, "cannot write %s (matio %d)", w->a.final, rc);
    if (!s && !read_back_ok(w->a.tmp, w->nvars, last_var, last_value))
        s = MLPV_FAIL(err, MLPV_EIO, "cannot write %s: the file does not read back (disk full?)",
                      w->a.final);
    /* reopened only for mlpv__afile_commit, which closes it and renames */
    if (!s && !(w->a.f = fopen(w->a.tmp, "ab"))) s = MLPV_FAIL(err, MLPV_EIO, "cannot reopen %s", w->a.tmp);
    if (!s) return mlpv__afile_commit(&w->a, err);
    mlpv__afile_abort(&w->a);
    return s;
}
