/* mlpv-lpv files as MAT 5 (matio): the variables of mlpv/lpv_export.h (format 1) and the
 * format 2 variables of docs/guide.md. Each variable's header is read (Mat_VarReadInfo) and
 * its class, rank and size checked before its data is. */
#include "lpv_file_impl.h"

#include "input_file.h"

#include "matio_lazy.h"
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define BAD(c, ...) mlpv__lpvf_fail((c), __VA_ARGS__)
#define MAX_ENTRIES ((size_t)1 << 27) /* 1 GiB of doubles: far above any grid */

typedef struct {
    mlpv__lpvf_ctx c;
    mat_t *mat;
} mat_ctx;

/* A real double array of rank <= 3: data (malloc'd copy), dims[3] (missing ones 1). Absent
 * and not required: *data = NULL, MLPV_OK. */
static mlpv_status get_double(mat_ctx *m, const char *name, int required, size_t dims[3], double **data)
{
    *data = NULL;
    dims[0] = dims[1] = dims[2] = 1;
    matvar_t *info = Mat_VarReadInfo(m->mat, name);
    if (!info) return required ? BAD(&m->c, "variable %s is missing", name) : MLPV_OK;
    size_t n = 1;
    int ok = info->class_type == MAT_C_DOUBLE && !info->isComplex && info->rank >= 2 && info->rank <= 3;
    for (int i = 0; ok && i < info->rank; i++) {
        dims[i] = info->dims[i];
        if (dims[i] && n > MAX_ENTRIES / dims[i]) ok = 0;
        n *= dims[i];
    }
    Mat_VarFree(info);
    if (!ok) return BAD(&m->c, "variable %s must be a real double array of at most 3 dimensions "
                        "and %zu entries", name, MAX_ENTRIES);
    matvar_t *v = Mat_VarRead(m->mat, name);
    if (!v || (n && !v->data) || v->class_type != MAT_C_DOUBLE || v->isComplex) {
        Mat_VarFree(v);
        return BAD(&m->c, "variable %s cannot be read", name);
    }
    size_t got = 1;
    for (int i = 0; i < v->rank; i++) got *= v->dims[i];
    double *d = malloc((n ? n : 1) * sizeof *d);
    if (!d || got != n) {
        Mat_VarFree(v), free(d);
        return d ? BAD(&m->c, "variable %s changed size while read", name)
                 : MLPV_FAIL(m->c.err, MLPV_ENOMEM, "%s", name);
    }
    if (n) memcpy(d, v->data, n * sizeof *d);
    Mat_VarFree(v);
    *data = d;
    return MLPV_OK;
}

static mlpv_status get_scalar(mat_ctx *m, const char *name, double *x)
{
    size_t dims[3];
    double *d;
    mlpv_status st = get_double(m, name, 1, dims, &d);
    if (st) return st;
    if (dims[0] * dims[1] * dims[2] != 1) st = BAD(&m->c, "variable %s must be a scalar", name);
    else *x = d[0];
    free(d);
    return st;
}

/* A char array as text (ASCII kept, anything else '?'). */
static int char_text(const matvar_t *v, char *out, size_t size)
{
    if (!v || v->class_type != MAT_C_CHAR || v->rank != 2 || (v->dims[0] > 1 && v->dims[1] > 1)) return 0;
    size_t n = v->dims[0] * v->dims[1];
    if (!n || n >= size || !v->data) return 0;
    for (size_t i = 0; i < n; i++) {
        unsigned c = v->data_type == MAT_T_UINT16 || v->data_type == MAT_T_UTF16
                         ? ((const uint16_t *)v->data)[i]
                         : ((const unsigned char *)v->data)[i];
        out[i] = c >= 0x20 && c < 0x7f ? (char)c : '?';
    }
    out[n] = 0;
    return 1;
}

/* A cell array of n strings into dst (absent: kept). */
static mlpv_status get_names(mat_ctx *m, const char *name, int n, char (*dst)[MLPV_NAME_LEN])
{
    matvar_t *info = Mat_VarReadInfo(m->mat, name);
    if (!info) return MLPV_OK;
    int ok = info->class_type == MAT_C_CELL && info->rank == 2 &&
             info->dims[0] * info->dims[1] == (size_t)n;
    Mat_VarFree(info);
    if (!ok) return BAD(&m->c, "variable %s must be a cell array of %d strings", name, n);
    matvar_t *v = Mat_VarRead(m->mat, name);
    mlpv_status st = v ? MLPV_OK : BAD(&m->c, "variable %s cannot be read", name);
    for (int i = 0; i < n && !st; i++)
        if (!char_text(Mat_VarGetCell(v, i), dst[i], MLPV_NAME_LEN))
            st = BAD(&m->c, "%s{%d} must be a string of 1 to %d characters", name, i + 1,
                     MLPV_NAME_LEN - 1);
    Mat_VarFree(v);
    return st;
}

/* A stack rows x cols x npoints into dst. */
static mlpv_status get_stack(mat_ctx *m, const char *name, int rows, int cols, int npoints, double *dst)
{
    size_t dims[3];
    double *d;
    mlpv_status st = get_double(m, name, 1, dims, &d);
    if (st) return st;
    if (dims[0] != (size_t)rows || dims[1] != (size_t)cols || dims[2] != (size_t)npoints)
        st = BAD(&m->c, "variable %s is %zu x %zu x %zu, expected %d x %d x %d", name, dims[0],
                 dims[1], dims[2], rows, cols, npoints);
    else memcpy(dst, d, (size_t)rows * cols * npoints * sizeof *d);
    free(d);
    return st;
}

static mlpv_status read_v1(mat_ctx *m, mlpv_lpvsys *s, int *count, int *np, double **axes)
{
    size_t dp[3], ds[3];
    mlpv_status st = get_double(m, "positions", 1, dp, &axes[0]);
    if (!st) st = get_double(m, "speeds", 0, ds, &axes[1]);
    if (st) return st;
    count[0] = (int)(dp[0] * dp[1]);
    count[1] = axes[1] ? (int)(ds[0] * ds[1]) : 0;
    *np = count[1] ? 2 : 1;
    (void)s;
    return MLPV_OK;
}

static mlpv_status read_v2_params(mat_ctx *m, int *count, int *np, double **axes)
{
    matvar_t *info = Mat_VarReadInfo(m->mat, "parameter_values");
    int ok = info && info->class_type == MAT_C_CELL && info->rank == 2 &&
             info->dims[0] * info->dims[1] >= 1 && info->dims[0] * info->dims[1] <= MLPV_LPVSYS_MAX_PARAMS;
    if (ok) *np = (int)(info->dims[0] * info->dims[1]);
    Mat_VarFree(info);
    if (!ok) return BAD(&m->c, "variable parameter_values must be a cell array of 1 to %d vectors",
                        MLPV_LPVSYS_MAX_PARAMS);
    matvar_t *v = Mat_VarRead(m->mat, "parameter_values");
    mlpv_status st = v ? MLPV_OK : BAD(&m->c, "variable parameter_values cannot be read");
    for (int i = 0; i < *np && !st; i++) {
        matvar_t *e = Mat_VarGetCell(v, i);
        size_t n = e && e->rank == 2 ? e->dims[0] * e->dims[1] : 0;
        if (!e || e->class_type != MAT_C_DOUBLE || e->isComplex || (e->dims[0] > 1 && e->dims[1] > 1) ||
            n < 1 || n > MLPV_LPVSYS_MAX_POINTS || !e->data) {
            st = BAD(&m->c, "parameter_values{%d} must be a real vector of 1 to %d values", i + 1,
                     MLPV_LPVSYS_MAX_POINTS);
            break;
        }
        count[i] = (int)n;
        if (!(axes[i] = malloc(n * sizeof(double)))) st = MLPV_FAIL(m->c.err, MLPV_ENOMEM, "parameters");
        else memcpy(axes[i], e->data, n * sizeof(double));
    }
    Mat_VarFree(v);
    return st;
}

static mlpv_status read_all(mat_ctx *m, mlpv_lpvsys *s)
{
    double version = 0, *axes[MLPV_LPVSYS_MAX_PARAMS] = {0}, *d = NULL;
    int count[MLPV_LPVSYS_MAX_PARAMS], np = 0;
    size_t da[3], db[3], dc[3];
    mlpv_status st = get_scalar(m, "format_version", &version);
    if (!st && version != 1 && version != 2) st = BAD(&m->c, "format_version %g (1 or 2 expected)", version);
    if (st) return st;
    /* sizes from the headers of A, B, C */
    const char *mats[3] = {"A", "B", "C"};
    size_t *dims[3] = {da, db, dc};
    for (int i = 0; i < 3 && !st; i++) {
        matvar_t *info = Mat_VarReadInfo(m->mat, mats[i]);
        if (!info || info->rank < 2 || info->rank > 3) st = BAD(&m->c, "variable %s is missing or not "
                                                                "a 2- or 3-dimensional array", mats[i]);
        for (int j = 0; !st && j < 3; j++) dims[i][j] = j < info->rank ? info->dims[j] : 1;
        Mat_VarFree(info);
    }
    if (st) return st;
    if (da[0] != da[1] || da[0] < 1 || da[0] > MLPV_LPVSYS_MAX_ORDER || db[1] > MLPV_LPVSYS_MAX_ORDER ||
        dc[0] > MLPV_LPVSYS_MAX_ORDER)
        return BAD(&m->c, "A must be nx x nx x npoints with 1 <= nx <= %d", MLPV_LPVSYS_MAX_ORDER);
    int nx = (int)da[0], nu = (int)db[1], ny = (int)dc[0], npts = (int)(da[2] < MLPV_LPVSYS_MAX_POINTS ? da[2] : 0);
    if (version == 1) st = read_v1(m, s, count, &np, axes);
    else st = read_v2_params(m, count, &np, axes);
    size_t dbv[3] = {1, 1, 1};
    double *bv = NULL;
    int nb = 0;
    if (!st && version == 2 && !(st = get_double(m, "basis_values", 0, dbv, &bv)) && bv) nb = (int)dbv[1];
    mlpv_error e2;
    if (!st && nb > MLPV_LPVSYS_MAX_BASIS) st = BAD(&m->c, "basis_values has %d columns (at most %d)", nb, MLPV_LPVSYS_MAX_BASIS);
    if (!st && (st = mlpv_lpvsys_alloc(s, np, count, nx, nu, ny, nb, &e2))) st = BAD(&m->c, "%s", e2.message);
    if (!st && s->npoints != npts)
        st = BAD(&m->c, "A has %zu points, the parameters make a grid of %d", da[2], s->npoints);
    for (int i = 0; i < np && !st; i++) memcpy(s->param[i].values, axes[i], (size_t)count[i] * sizeof(double));
    if (!st && version == 1) {
        snprintf(s->param[0].name, MLPV_NAME_LEN, "position");
        size_t dz[3];
        if (np == 2) {
            snprintf(s->param[1].name, MLPV_NAME_LEN, "speed");
            s->param[1].rate[0] = s->param[1].rate[1] = 0;
            double lo = INFINITY, hi = -INFINITY;
            for (int i = 0; i < count[1]; i++) lo = fmin(lo, axes[1][i]), hi = fmax(hi, axes[1][i]);
            s->param[0].rate[0] = lo, s->param[0].rate[1] = hi;
        } else if (!(st = get_double(m, "zetadot", 0, dz, &d)) && d) {
            if (dz[0] != (size_t)s->npoints || dz[1] < 1) st = BAD(&m->c, "zetadot must be npoints x m");
            double lo = INFINITY, hi = -INFINITY;
            for (int k = 0; k < s->npoints && !st; k++) lo = fmin(lo, d[k]), hi = fmax(hi, d[k]);
            if (!st && !(isfinite(lo) && isfinite(hi))) st = BAD(&m->c, "zetadot has a value that is not finite");
            if (!st) s->param[0].rate[0] = lo, s->param[0].rate[1] = hi;
        }
    }
    if (!st && version == 2) {
        size_t dr[3], dg[3], dpart[3];
        double *rates = NULL, *g = NULL, *part = NULL;
        {
            char names[MLPV_LPVSYS_MAX_PARAMS][MLPV_NAME_LEN];
            for (int i = 0; i < np; i++) memcpy(names[i], s->param[i].name, MLPV_NAME_LEN);
            st = get_names(m, "parameter_names", np, names);
            for (int i = 0; i < np; i++) memcpy(s->param[i].name, names[i], MLPV_NAME_LEN);
        }
        if (!st && !(st = get_double(m, "parameter_rates", 0, dr, &rates)) && rates) {
            if (dr[0] != (size_t)np || dr[1] != 2) st = BAD(&m->c, "parameter_rates must be %d x 2", np);
            for (int i = 0; i < np && !st; i++) s->param[i].rate[0] = rates[i], s->param[i].rate[1] = rates[i + np];
        }
        if (!st && nb) {
            if (dbv[0] != (size_t)s->npoints) st = BAD(&m->c, "basis_values must be npoints x nbasis");
            if (!st && !(st = get_double(m, "basis_gradients", 1, dg, &g)) &&
                (dg[0] != (size_t)s->npoints || dg[1] != (size_t)nb || dg[2] != (size_t)np))
                st = BAD(&m->c, "basis_gradients must be npoints x nbasis x nparams (%d x %d x %d)",
                         s->npoints, nb, np);
            for (int k = 0; k < s->npoints && !st; k++)
                for (int b = 0; b < nb; b++) {
                    s->basis[(size_t)k * nb + b] = bv[k + (size_t)b * s->npoints];
                    for (int i = 0; i < np; i++)
                        s->grad[((size_t)k * np + i) * nb + b] =
                            g[k + (size_t)b * s->npoints + (size_t)i * s->npoints * nb];
                }
            if (!st) st = get_names(m, "basis_names", nb, s->bname);
        }
        if (!st && !(st = get_double(m, "partition", 0, dpart, &part)) && part) {
            if (dpart[0] * dpart[1] != 4) st = BAD(&m->c, "partition must have 4 entries");
            for (int i = 0; i < 4 && !st; i++) {
                if (!(part[i] >= 0 && part[i] <= MLPV_LPVSYS_MAX_ORDER && part[i] == floor(part[i])))
                    st = BAD(&m->c, "partition(%d) = %g is not a count", i + 1, part[i]);
                else s->partition[i] = (int)part[i];
            }
        }
        free(rates), free(g), free(part);
    }
    if (!st) st = get_stack(m, "A", nx, nx, s->npoints, s->A);
    if (!st) st = get_stack(m, "B", nx, nu, s->npoints, s->B);
    if (!st) st = get_stack(m, "C", ny, nx, s->npoints, s->C);
    if (!st) st = get_stack(m, "D", ny, nu, s->npoints, s->D);
    if (!st) st = get_names(m, "states", nx, s->xname);
    if (!st) st = get_names(m, "inputs", nu, s->uname);
    if (!st) st = get_names(m, "outputs", ny, s->yname);
    if (!st) {
        s->format_version = (int)version;
        if ((st = mlpv_lpvsys_check(s, &e2))) st = BAD(&m->c, "%s", e2.message);
    }
    for (int i = 0; i < MLPV_LPVSYS_MAX_PARAMS; i++) free(axes[i]);
    free(bv), free(d);
    return st;
}

mlpv_status mlpv__lpvf_read_mat(const char *path, mlpv_lpvsys *s, mlpv_error *err)
{
    FILE *f = NULL;
    mlpv_status st = mlpv__input_open(path, "LPV file", &f, err); /* regular file, bounded size */
    if (st) return st;
    fclose(f);
    mat_ctx m = {{path, err}, Mat_Open(path, MAT_ACC_RDONLY)};
    if (!m.mat && mlpv__matio_error())
        return MLPV_FAIL(err, MLPV_EIO, "%.300s: %s", path, mlpv__matio_error());
    if (!m.mat) return MLPV_FAIL(err, MLPV_ESCENARIO, "%.300s: not a MAT file matio can read", path);
    st = read_all(&m, s);
    Mat_Close(m.mat);
    if (st) mlpv_lpvsys_clear(s);
    return st;
}
