/* The gridded LPV plant as a MAT 5 file through matio (layout: mlpv/lpv_export.h).
 *
 * matio writes to a named file, so the temporary file of mlpv__afile_open is closed and
 * handed to matio by name, then renamed by mlpv__afile_commit. matio does not check its
 * fwrite calls, so a full disk would go unnoticed: the file is opened again and read back
 * (every variable counted, the last one's value checked) before the rename. */
#include "mlpv/lpv_export.h"

#include "mlpv/report.h"
#include "afile.h"

#include <matio.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The last variable written: reading it back shows the file is complete. */
#define LAST_VAR "format_version"

typedef struct {
    mat_t *mat;
    int nvars;
} mat_writer;

static mlpv_status put_var(mat_writer *w, matvar_t *v, const char *what, mlpv_error *err)
{
    if (!v) return MLPV_FAIL(err, MLPV_ENOMEM, "MAT variable %s", what);
    int rc = Mat_VarWrite(w->mat, v, MAT_COMPRESSION_NONE);
    Mat_VarFree(v);
    if (rc) return MLPV_FAIL(err, MLPV_EIO, "cannot write MAT variable %s (matio %d)", what, rc);
    w->nvars++;
    return MLPV_OK;
}

/* A rows x cols (x pages) double array; data is column-major and not copied. */
static mlpv_status put_double(mat_writer *w, const char *name, const double *data, size_t rows,
                              size_t cols, size_t pages, mlpv_error *err)
{
    size_t dims[3] = {rows, cols, pages};
    matvar_t *v = Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, pages ? 3 : 2, dims, (void *)data,
                                MAT_F_DONT_COPY_DATA);
    return put_var(w, v, name, err);
}

static mlpv_status put_scalar(mat_writer *w, const char *name, double x, mlpv_error *err)
{
    return put_double(w, name, &x, 1, 1, 0, err);
}

/* A row vector of point-major values v[k * n + j] for one j, or a point-major table as
 * npoints x n: transposed into column-major. */
static mlpv_status put_points(mat_writer *w, const char *name, const double *v, int npoints, int n,
                              mlpv_error *err)
{
    size_t cnt = (size_t)npoints * (size_t)n;
    double *buf = malloc(cnt ? cnt * sizeof *buf : 1);
    if (!buf) return MLPV_FAIL(err, MLPV_ENOMEM, "MAT variable %s", name);
    for (int k = 0; k < npoints; k++)
        for (int j = 0; j < n; j++)
            buf[k + (size_t)j * npoints] = v[(size_t)k * n + j];
    mlpv_status s = put_double(w, name, buf, (size_t)npoints, (size_t)n, 0, err);
    free(buf);
    return s;
}

/* A 1 x n char array. MATLAB's characters are UTF-16 code units (matio passes uint16 through
 * as is), so UTF-8 is decoded; code points beyond the BMP and bad bytes become '?'. */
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

static mlpv_status put_string(mat_writer *w, const char *name, const char *str, mlpv_error *err)
{
    return put_var(w, char_var(name, str), name, err);
}

/* An n x 1 cell array of strings. */
static mlpv_status put_names(mat_writer *w, const char *name, const char (*names)[MLPV_NAME_LEN],
                             int n, mlpv_error *err)
{
    size_t dims[2] = {(size_t)n, 1};
    matvar_t *cell = Mat_VarCreate(name, MAT_C_CELL, MAT_T_CELL, 2, dims, NULL, 0);
    if (!cell) return MLPV_FAIL(err, MLPV_ENOMEM, "MAT variable %s", name);
    for (int i = 0; i < n; i++) {
        matvar_t *e = char_var(NULL, names[i]);
        if (!e) {
            Mat_VarFree(cell);
            return MLPV_FAIL(err, MLPV_ENOMEM, "MAT variable %s", name);
        }
        Mat_VarSetCell(cell, i, e); /* returns the previous cell (none): i is in range */
    }
    return put_var(w, cell, name, err);
}

static mlpv_status write_vars(mat_writer *w, const mlpv_lpv_table *t, const char *name,
                              mlpv_error *err)
{
    size_t np = (size_t)t->npoints, nx = (size_t)t->nx, nu = (size_t)t->nu, ny = (size_t)t->ny;
    mlpv_status s;
    if ((s = put_string(w, "format", MLPV_LPV_FORMAT, err)) ||
        (s = put_string(w, "name", name ? name : "", err)) ||
        (s = put_string(w, "realization", MLPV_LPV_REALIZATION, err)) ||
        (s = put_scalar(w, "npoints", t->npoints, err)) || (s = put_scalar(w, "nx", t->nx, err)) ||
        (s = put_scalar(w, "nu", t->nu, err)) || (s = put_scalar(w, "ny", t->ny, err)) ||
        (s = put_scalar(w, "ncontacts", t->ncontacts, err)) ||
        (s = put_names(w, "states", (const char(*)[MLPV_NAME_LEN])t->xname, t->nx, err)) ||
        (s = put_names(w, "inputs", (const char(*)[MLPV_NAME_LEN])t->uname, t->nu, err)) ||
        (s = put_names(w, "outputs", (const char(*)[MLPV_NAME_LEN])t->yname, t->ny, err)) ||
        (s = put_double(w, "positions", t->positions, (size_t)t->npos, 1, 0, err)) ||
        (s = put_double(w, "speeds", t->speeds, (size_t)t->nspeeds, 1, 0, err)) ||
        (s = put_double(w, "position", t->position, np, 1, 0, err)) ||
        (t->nspeeds && (s = put_double(w, "speed", t->speed, np, 1, 0, err))) ||
        (s = put_double(w, "time", t->time, np, 1, 0, err)) ||
        (s = put_points(w, "zeta", t->zeta, t->npoints, t->ncontacts, err)) ||
        (s = put_points(w, "zetadot", t->zetadot, t->npoints, t->ncontacts, err)) ||
        (s = put_double(w, "A", t->A, nx, nx, np, err)) ||
        (s = put_double(w, "B", t->B, nx, nu, np, err)) ||
        (s = put_double(w, "C", t->C, ny, nx, np, err)) ||
        (s = put_double(w, "D", t->D, ny, nu, np, err)) ||
        (s = put_scalar(w, LAST_VAR, MLPV_LPV_FORMAT_VERSION, err)))
        return s;
    return MLPV_OK;
}

/* Read the file back: as many variables as written, the last one intact. */
static int read_back_ok(const char *file, int nvars)
{
    mat_t *mat = Mat_Open(file, MAT_ACC_RDONLY);
    if (!mat) return 0;
    int n = 0, ok = 0;
    matvar_t *v;
    while ((v = Mat_VarReadNextInfo(mat)) != NULL)
        n++, Mat_VarFree(v);
    if (n == nvars && (v = Mat_VarRead(mat, LAST_VAR)) != NULL) {
        ok = v->class_type == MAT_C_DOUBLE && v->data && v->nbytes == sizeof(double) &&
             *(const double *)v->data == MLPV_LPV_FORMAT_VERSION;
        Mat_VarFree(v);
    }
    Mat_Close(mat);
    return ok;
}

mlpv_status mlpv_lpv_write_mat(const mlpv_lpv_table *t, const char *name, const char *path,
                               mlpv_error *err)
{
    if (!t || !path || !path[0]) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL or empty");
    if (!t->A || t->npoints < 1) return MLPV_FAIL(err, MLPV_EINVAL, "the table is empty");
    const char *slash = strrchr(path, '/'), *base = slash ? slash + 1 : path;
    char dir[1024];
    size_t n = slash ? (size_t)(slash - path) : 1;
    if (!*base) return MLPV_FAIL(err, MLPV_EINVAL, "%s: names a folder, not a file", path);
    if (n >= sizeof dir) return MLPV_FAIL(err, MLPV_EINVAL, "%s: path is too long", path);
    if (!slash)
        memcpy(dir, ".", 2);
    else if (n == 0)
        memcpy(dir, "/", 2);
    else
        memcpy(dir, path, n), dir[n] = '\0';
    mlpv__afile a;
    mlpv_status s = mlpv__afile_open(&a, dir, base, err);
    if (s) return s;
    fclose(a.f); /* matio opens the file by name */
    a.f = NULL;
    mat_writer w = {NULL, 0};
    w.mat = Mat_CreateVer(a.tmp, NULL, MAT_FT_MAT5);
    if (!w.mat) {
        s = MLPV_FAIL(err, MLPV_EIO, "cannot create %s (matio)", a.final);
        goto done;
    }
    s = write_vars(&w, t, name, err);
    int rc = Mat_Close(w.mat);
    if (!s && rc) s = MLPV_FAIL(err, MLPV_EIO, "cannot write %s (matio %d)", a.final, rc);
    if (!s && !read_back_ok(a.tmp, w.nvars))
        s = MLPV_FAIL(err, MLPV_EIO, "cannot write %s: the file does not read back (disk full?)",
                      a.final);
    /* reopened only for mlpv__afile_commit, which closes it and renames */
    if (!s && !(a.f = fopen(a.tmp, "ab"))) s = MLPV_FAIL(err, MLPV_EIO, "cannot reopen %s", a.tmp);
    if (!s) return mlpv__afile_commit(&a, err);
done:
    mlpv__afile_abort(&a);
    return s;
}
