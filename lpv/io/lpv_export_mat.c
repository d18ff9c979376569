/* The gridded LPV plant as a MAT 5 file through matio (layout: mlpv/lpv_export.h), written
 * and read back by the MAT helpers of mat_out.h. */
#include "mlpv/lpv_export.h"

#include "mlpv/report.h"
#include "mat_out.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The last variable written: reading it back shows the file is complete. */
#define LAST_VAR "format_version"

/* A point-major table (n values per point) as npoints x n: transposed into column-major. */
static mlpv_status put_points(mlpv__mat_file *w, const char *name, const double *v, int npoints, int n,
                              mlpv_error *err)
{
    size_t cnt = (size_t)npoints * (size_t)n;
    double *buf = malloc(cnt ? cnt * sizeof *buf : 1);
    if (!buf) return MLPV_FAIL(err, MLPV_ENOMEM, "MAT variable %s", name);
    for (int k = 0; k < npoints; k++)
        for (int j = 0; j < n; j++)
            buf[k + (size_t)j * npoints] = v[(size_t)k * n + j];
    mlpv_status s = mlpv__mat_put_double(w, name, buf, (size_t)npoints, (size_t)n, 0, 0, err);
    free(buf);
    return s;
}

static mlpv_status write_vars(mlpv__mat_file *w, const mlpv_lpv_table *t, const char *name,
                              mlpv_error *err)
{
    size_t np = (size_t)t->npoints, nx = (size_t)t->nx, nu = (size_t)t->nu, ny = (size_t)t->ny;
    mlpv_status s;
    if ((s = mlpv__mat_put_string(w, "format", MLPV_LPV_FORMAT, err)) ||
        (s = mlpv__mat_put_string(w, "name", name ? name : "", err)) ||
        (s = mlpv__mat_put_string(w, "realization", MLPV_LPV_REALIZATION, err)) ||
        (s = mlpv__mat_put_scalar(w, "npoints", t->npoints, err)) || (s = mlpv__mat_put_scalar(w, "nx", t->nx, err)) ||
        (s = mlpv__mat_put_scalar(w, "nu", t->nu, err)) || (s = mlpv__mat_put_scalar(w, "ny", t->ny, err)) ||
        (s = mlpv__mat_put_scalar(w, "ncontacts", t->ncontacts, err)) ||
        (s = mlpv__mat_put_names(w, "states", (const char(*)[MLPV_NAME_LEN])t->xname, t->nx, err)) ||
        (s = mlpv__mat_put_names(w, "inputs", (const char(*)[MLPV_NAME_LEN])t->uname, t->nu, err)) ||
        (s = mlpv__mat_put_names(w, "outputs", (const char(*)[MLPV_NAME_LEN])t->yname, t->ny, err)) ||
        (s = mlpv__mat_put_double(w, "positions", t->positions, (size_t)t->npos, 1, 0, 0, err)) ||
        (s = mlpv__mat_put_double(w, "speeds", t->speeds, (size_t)t->nspeeds, 1, 0, 0, err)) ||
        (s = mlpv__mat_put_double(w, "position", t->position, np, 1, 0, 0, err)) ||
        (t->nspeeds && (s = mlpv__mat_put_double(w, "speed", t->speed, np, 1, 0, 0, err))) ||
        (s = mlpv__mat_put_double(w, "time", t->time, np, 1, 0, 0, err)) ||
        (s = put_points(w, "zeta", t->zeta, t->npoints, t->ncontacts, err)) ||
        (s = put_points(w, "zetadot", t->zetadot, t->npoints, t->ncontacts, err)) ||
        (s = mlpv__mat_put_double(w, "A", t->A, nx, nx, np, 0, err)) ||
        (s = mlpv__mat_put_double(w, "B", t->B, nx, nu, np, 0, err)) ||
        (s = mlpv__mat_put_double(w, "C", t->C, ny, nx, np, 0, err)) ||
        (s = mlpv__mat_put_double(w, "D", t->D, ny, nu, np, 0, err)) ||
        (s = mlpv__mat_put_scalar(w, LAST_VAR, MLPV_LPV_FORMAT_VERSION, err)))
        return s;
    return MLPV_OK;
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
    mlpv__mat_file w;
    mlpv_status s = mlpv__mat_begin(&w, dir, base, err);
    if (s) return s;
    s = write_vars(&w, t, name, err);
    return mlpv__mat_end(&w, s, LAST_VAR, MLPV_LPV_FORMAT_VERSION, err);
}
