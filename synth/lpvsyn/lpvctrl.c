/* The gridded controller of a synthesis (mlpv/lpvctrl.h): its matrices gathered from the
 * result into stacks on the plant's grid, with the plant's names. */
#include "mlpv/lpvctrl.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void mlpv_lpvctrl_clear(mlpv_lpvctrl *c)
{
    if (!c) return;
    for (int i = 0; c->param && i < c->nparams; i++) free(c->param[i].values);
    free(c->param), free(c->A), free(c->B), free(c->C), free(c->D), free(c->A_rate);
    free(c->xname), free(c->yname), free(c->uname);
    memset(c, 0, sizeof *c);
}

/* Sizes, the grid and the names; the stacks zeroed. */
static mlpv_status alloc_ctrl(const mlpv_lpvsys *s, int nk, int ny, int nu, int rate, mlpv_lpvctrl *c,
                              mlpv_error *err)
{
    memset(c, 0, sizeof *c);
    size_t N = (size_t)s->npoints;
    c->nparams = s->nparams, c->npoints = s->npoints, c->nk = nk, c->ny = ny, c->nu = nu;
    c->param = calloc((size_t)s->nparams, sizeof *c->param);
    c->A = calloc(N * nk * nk + 1, sizeof *c->A), c->B = calloc(N * nk * ny + 1, sizeof *c->B);
    c->C = calloc(N * nu * nk + 1, sizeof *c->C), c->D = calloc(N * nu * ny + 1, sizeof *c->D);
    if (rate) c->A_rate = calloc(N * s->nparams * nk * nk + 1, sizeof *c->A_rate);
    c->xname = calloc((size_t)nk + 1, sizeof *c->xname);
    c->yname = calloc((size_t)ny + 1, sizeof *c->yname);
    c->uname = calloc((size_t)nu + 1, sizeof *c->uname);
    int bad = !c->param || !c->A || !c->B || !c->C || !c->D || (rate && !c->A_rate) || !c->xname ||
              !c->yname || !c->uname;
    for (int i = 0; !bad && i < s->nparams; i++) {
        c->param[i] = s->param[i];
        c->param[i].values = malloc((size_t)s->param[i].count * sizeof(double));
        if (!(bad = !c->param[i].values))
            memcpy(c->param[i].values, s->param[i].values, (size_t)s->param[i].count * sizeof(double));
    }
    if (bad) {
        mlpv_lpvctrl_clear(c);
        return MLPV_FAIL(err, MLPV_ENOMEM, "controller of %d states on %d points", nk, s->npoints);
    }
    for (int i = 0; i < nk; i++) snprintf(c->xname[i], MLPV_NAME_LEN, "xK%d", i + 1);
    for (int j = 0; j < nu; j++) memcpy(c->uname[j], s->uname[s->partition[0] + j], MLPV_NAME_LEN);
    return MLPV_OK;
}

/* M (rows x cols, any leading dimension) into the column-major block dst. */
static int put(double *dst, const mlpv_mat *M, int rows, int cols)
{
    if (!M->data || M->rows != rows || M->cols != cols) return 0;
    for (int j = 0; j < cols; j++)
        for (int i = 0; i < rows; i++) dst[i + (size_t)j * rows] = MLPV_AT(M, i, j);
    return 1;
}

static int has_partition(const mlpv_lpvsys *s)
{
    const int *p = s->partition;
    return p[0] >= 0 && p[1] >= 1 && p[0] + p[1] == s->nu && p[2] >= 0 && p[2] + p[3] == s->ny;
}

mlpv_status mlpv_lpvctrl_from_of(const mlpv_lpvsys *s, const mlpv_lpvsyn_of_result *r,
                                 mlpv_lpvctrl *c, mlpv_error *err)
{
    if (c) memset(c, 0, sizeof *c);
    if (!s || !r || !c || !has_partition(s)) return MLPV_FAIL(err, MLPV_EINVAL, "controller: bad arguments");
    int nk = s->nx, ny = s->partition[3], nu = s->partition[1], np = s->nparams, N = s->npoints;
    if (!r->AK || !r->BK || !r->CK || !r->DK || r->npoints != N || r->nx != nk || r->ny != ny || r->nu != nu ||
        (r->rate_dependent && (!r->AK_rate || r->nparams != np)))
        return MLPV_FAIL(err, MLPV_EINVAL, "controller: the result holds no controller for this plant");
    mlpv_status st = alloc_ctrl(s, nk, ny, nu, r->rate_dependent, c, err);
    if (st) return st;
    for (int j = 0; j < ny; j++) memcpy(c->yname[j], s->yname[s->partition[2] + j], MLPV_NAME_LEN);
    int ok = 1;
    for (int k = 0; ok && k < N; k++) {
        ok = put(c->A + (size_t)k * nk * nk, &r->AK[k], nk, nk) && put(c->B + (size_t)k * nk * ny, &r->BK[k], nk, ny) &&
             put(c->C + (size_t)k * nu * nk, &r->CK[k], nu, nk) && put(c->D + (size_t)k * nu * ny, &r->DK[k], nu, ny);
        for (int i = 0; ok && c->A_rate && i < np; i++)
            ok = put(c->A_rate + ((size_t)k * np + i) * nk * nk, &r->AK_rate[(size_t)k * np + i], nk, nk);
    }
    if (ok) return MLPV_OK;
    mlpv_lpvctrl_clear(c);
    return MLPV_FAIL(err, MLPV_EINVAL, "controller: a matrix of the result is missing or has the wrong size");
}

mlpv_status mlpv_lpvctrl_from_sf(const mlpv_lpvsys *s, const mlpv_lpvsyn_sf_result *r,
                                 mlpv_lpvctrl *c, mlpv_error *err)
{
    if (c) memset(c, 0, sizeof *c);
    if (!s || !r || !c || !has_partition(s)) return MLPV_FAIL(err, MLPV_EINVAL, "controller: bad arguments");
    int nx = s->nx, nu = s->partition[1], N = s->npoints;
    if (!r->K || r->npoints != N || r->nx != nx || r->nu != nu)
        return MLPV_FAIL(err, MLPV_EINVAL, "controller: the result holds no gain for this plant");
    mlpv_status st = alloc_ctrl(s, 0, nx, nu, 0, c, err);
    if (st) return st;
    for (int j = 0; j < nx; j++) memcpy(c->yname[j], s->xname[j], MLPV_NAME_LEN);
    for (int k = 0; k < N; k++)
        if (!put(c->D + (size_t)k * nu * nx, &r->K[k], nu, nx)) {
            mlpv_lpvctrl_clear(c);
            return MLPV_FAIL(err, MLPV_EINVAL, "controller: gain %d is missing or has the wrong size", k + 1);
        }
    return MLPV_OK;
}
