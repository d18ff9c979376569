/* The gridded LPV system: allocation, the checks a file's content must pass, points. */
#include "mlpv/lpvsys.h"

#include "util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void mlpv_lpvsys_clear(mlpv_lpvsys *s)
{
    if (!s) return;
    for (int i = 0; s->param && i < s->nparams; i++) free(s->param[i].values);
    free(s->param), free(s->A), free(s->B), free(s->C), free(s->D);
    free(s->xname), free(s->uname), free(s->yname), free(s->bname), free(s->basis), free(s->grad);
    memset(s, 0, sizeof *s);
}

mlpv_status mlpv_lpvsys_alloc(mlpv_lpvsys *s, int nparams, const int *count, int nx, int nu,
                              int ny, int nbasis, mlpv_error *err)
{
    if (!s) return MLPV_FAIL(err, MLPV_EINVAL, "system is NULL");
    memset(s, 0, sizeof *s);
    if (nparams < 1 || nparams > MLPV_LPVSYS_MAX_PARAMS || !count)
        return MLPV_FAIL(err, MLPV_EINVAL, "%d parameters (1 to %d allowed)", nparams,
                         MLPV_LPVSYS_MAX_PARAMS);
    if (nx < 1 || nx > MLPV_LPVSYS_MAX_ORDER || nu < 0 || nu > MLPV_LPVSYS_MAX_ORDER || ny < 0 ||
        ny > MLPV_LPVSYS_MAX_ORDER || nbasis < 0 || nbasis > MLPV_LPVSYS_MAX_BASIS)
        return MLPV_FAIL(err, MLPV_EINVAL, "sizes nx %d, nu %d, ny %d, %d basis functions out of "
                         "range (nx 1..%d, nu, ny 0..%d, basis 0..%d)", nx, nu, ny, nbasis,
                         MLPV_LPVSYS_MAX_ORDER, MLPV_LPVSYS_MAX_ORDER, MLPV_LPVSYS_MAX_BASIS);
    long np = 1;
    for (int i = 0; i < nparams; i++) {
        if (count[i] < 1 || count[i] > MLPV_LPVSYS_MAX_POINTS)
            return MLPV_FAIL(err, MLPV_EINVAL, "parameter %d has %d values (1 to %d allowed)", i + 1,
                             count[i], MLPV_LPVSYS_MAX_POINTS);
        np *= count[i];
        if (np > MLPV_LPVSYS_MAX_POINTS)
            return MLPV_FAIL(err, MLPV_EINVAL, "the grid has more than %d points",
                             MLPV_LPVSYS_MAX_POINTS);
    }
    size_t n = (size_t)np, a = (size_t)nx * nx, b = (size_t)nx * nu, c = (size_t)ny * nx,
           d = (size_t)ny * nu;
    if ((double)n * (double)(a + b + c + d) * sizeof(double) > (double)((size_t)1 << 31))
        return MLPV_FAIL(err, MLPV_EINVAL, "the system (%ld points, nx %d, nu %d, ny %d) needs "
                         "more than 2 GiB", np, nx, nu, ny);
    s->nparams = nparams, s->npoints = (int)np, s->nx = nx, s->nu = nu, s->ny = ny;
    s->nbasis = nbasis;
    for (int i = 0; i < 4; i++) s->partition[i] = -1;
    s->param = calloc((size_t)nparams, sizeof *s->param);
    s->A = calloc(n * a, sizeof *s->A);
    s->B = calloc(n * b + 1, sizeof *s->B);
    s->C = calloc(n * c + 1, sizeof *s->C);
    s->D = calloc(n * d + 1, sizeof *s->D);
    s->xname = calloc((size_t)nx, sizeof *s->xname);
    s->uname = calloc((size_t)nu + 1, sizeof *s->uname);
    s->yname = calloc((size_t)ny + 1, sizeof *s->yname);
    if (nbasis) {
        s->bname = calloc((size_t)nbasis, sizeof *s->bname);
        s->basis = calloc(n * (size_t)nbasis, sizeof *s->basis);
        s->grad = calloc(n * (size_t)nbasis * (size_t)nparams, sizeof *s->grad);
    }
    int bad = !s->param || !s->A || !s->B || !s->C || !s->D || !s->xname || !s->uname ||
              !s->yname || (nbasis && (!s->bname || !s->basis || !s->grad));
    for (int i = 0; !bad && i < nparams; i++) {
        s->param[i].count = count[i];
        s->param[i].rate[0] = -INFINITY, s->param[i].rate[1] = INFINITY;
        snprintf(s->param[i].name, MLPV_NAME_LEN, "p%d", i + 1);
        bad = !(s->param[i].values = calloc((size_t)count[i], sizeof(double)));
    }
    if (bad) {
        mlpv_lpvsys_clear(s);
        return MLPV_FAIL(err, MLPV_ENOMEM, "LPV system of %ld points", np);
    }
    for (int i = 0; i < nx; i++) snprintf(s->xname[i], MLPV_NAME_LEN, "x%d", i + 1);
    for (int i = 0; i < nu; i++) snprintf(s->uname[i], MLPV_NAME_LEN, "u%d", i + 1);
    for (int i = 0; i < ny; i++) snprintf(s->yname[i], MLPV_NAME_LEN, "y%d", i + 1);
    for (int i = 0; i < nbasis; i++) snprintf(s->bname[i], MLPV_NAME_LEN, "f%d", i + 1);
    return MLPV_OK;
}

void mlpv_lpvsys_point(const mlpv_lpvsys *s, int k, double *rho)
{
    for (int i = s->nparams - 1; i >= 0; i--) {
        int c = s->param[i].count;
        rho[i] = s->param[i].values[k % c];
        k /= c;
    }
}

void mlpv_lpvsys_point_label(const mlpv_lpvsys *s, int k, char *buf, size_t size)
{
    double rho[MLPV_LPVSYS_MAX_PARAMS];
    mlpv_lpvsys_point(s, k, rho);
    size_t used = 0;
    buf[0] = 0;
    for (int i = 0; i < s->nparams && used < size; i++) {
        int w = snprintf(buf + used, size - used, "%s%.31s = %g", i ? ", " : "", s->param[i].name,
                         rho[i]);
        if (w < 0) break;
        used += (size_t)w;
    }
}

/* The first entry of v (n values per point, npoints points) that is not finite. */
static int first_bad(const double *v, size_t n, int npoints, int *point)
{
    for (size_t e = 0; e < n * (size_t)npoints; e++)
        if (!isfinite(v[e])) {
            *point = (int)(e / n);
            return 1;
        }
    return 0;
}

static int bad_name(const char *name)
{
    return !name[0] || mlpv__has_control(name);
}

mlpv_status mlpv_lpvsys_check(const mlpv_lpvsys *s, mlpv_error *err)
{
    if (!s || !s->param || !s->A || s->nparams < 1 || s->npoints < 1 || s->nx < 1)
        return MLPV_FAIL(err, MLPV_EINVAL, "empty LPV system");
    long np = 1;
    for (int i = 0; i < s->nparams; i++) {
        const mlpv_lpvsys_param *p = &s->param[i];
        if (bad_name(p->name))
            return MLPV_FAIL(err, MLPV_EINVAL, "parameter %d: the name is empty or has control "
                             "characters", i + 1);
        for (int j = 0; j < i; j++)
            if (!strcmp(s->param[j].name, p->name))
                return MLPV_FAIL(err, MLPV_EINVAL, "parameter %d: the name '%s' is used twice",
                                 i + 1, p->name);
        for (int v = 0; v < p->count; v++)
            if (!isfinite(p->values[v]) || (v && p->values[v] <= p->values[v - 1]))
                return MLPV_FAIL(err, MLPV_EINVAL, "parameter '%s': values[%d] = %g is %s", p->name,
                                 v, p->values[v], isfinite(p->values[v]) ? "not above the one before"
                                                                         : "not finite");
        if (isnan(p->rate[0]) || isnan(p->rate[1]) || p->rate[0] > p->rate[1] ||
            p->rate[0] == INFINITY || p->rate[1] == -INFINITY)
            return MLPV_FAIL(err, MLPV_EINVAL, "parameter '%s': rate [%g, %g] is not an ordered "
                             "interval", p->name, p->rate[0], p->rate[1]);
        if (isfinite(p->rate[0]) != isfinite(p->rate[1]))
            return MLPV_FAIL(err, MLPV_EINVAL, "parameter '%s': rate [%g, %g] is bounded on one "
                             "side only", p->name, p->rate[0], p->rate[1]);
        np *= p->count;
    }
    if (np != s->npoints)
        return MLPV_FAIL(err, MLPV_EINVAL, "%d points, but the parameters make a grid of %ld",
                         s->npoints, np);
    int nx = s->nx, nu = s->nu, ny = s->ny, k;
    const char *name[4] = {"A", "B", "C", "D"};
    const double *data[4] = {s->A, s->B, s->C, s->D};
    size_t size[4] = {(size_t)nx * nx, (size_t)nx * nu, (size_t)ny * nx, (size_t)ny * nu};
    char where[200];
    for (int m = 0; m < 4; m++)
        if (size[m] && first_bad(data[m], size[m], s->npoints, &k)) {
            mlpv_lpvsys_point_label(s, k, where, sizeof where);
            return MLPV_FAIL(err, MLPV_EINVAL, "%s at point %d (%s) has an entry that is not finite",
                             name[m], k + 1, where);
        }
    if (s->nbasis) {
        if (!s->basis || !s->grad || !s->bname)
            return MLPV_FAIL(err, MLPV_EINVAL, "basis without values or gradients");
        if (first_bad(s->basis, (size_t)s->nbasis, s->npoints, &k) ||
            first_bad(s->grad, (size_t)s->nbasis * s->nparams, s->npoints, &k)) {
            mlpv_lpvsys_point_label(s, k, where, sizeof where);
            return MLPV_FAIL(err, MLPV_EINVAL, "basis at point %d (%s): a value or gradient is not "
                             "finite", k + 1, where);
        }
    }
    if (s->partition[0] >= 0) {
        const int *p = s->partition;
        if (p[0] < 0 || p[1] < 0 || p[2] < 0 || p[3] < 0 || p[0] + p[1] != nu || p[2] + p[3] != ny)
            return MLPV_FAIL(err, MLPV_EINVAL, "partition (disturbances %d, controls %d, "
                             "performance %d, measurements %d) does not add up to %d inputs and "
                             "%d outputs", p[0], p[1], p[2], p[3], nu, ny);
    }
    return MLPV_OK;
}

mlpv_status mlpv_lpvsys_frozen(const mlpv_lpvsys *s, int k, int u0, int nu, int y0, int ny,
                               mlpv_ss *out, mlpv_error *err)
{
    if (!s || !out || k < 0 || k >= s->npoints || u0 < 0 || nu < 0 || u0 + nu > s->nu || y0 < 0 ||
        ny < 0 || y0 + ny > s->ny)
        return MLPV_FAIL(err, MLPV_EINVAL, "bad point or channels");
    int n = s->nx;
    mlpv_status st = mlpv_ss_alloc(out, n, nu, ny, err);
    if (st) return st;
    const double *A = s->A + (size_t)k * n * n, *B = s->B + (size_t)k * n * s->nu;
    const double *C = s->C + (size_t)k * s->ny * n, *D = s->D + (size_t)k * s->ny * s->nu;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) MLPV_AT(&out->A, i, j) = A[i + (size_t)j * n];
    for (int j = 0; j < nu; j++)
        for (int i = 0; i < n; i++) MLPV_AT(&out->B, i, j) = B[i + (size_t)(u0 + j) * n];
    for (int j = 0; j < n; j++)
        for (int i = 0; i < ny; i++) MLPV_AT(&out->C, i, j) = C[(y0 + i) + (size_t)j * s->ny];
    for (int j = 0; j < nu; j++)
        for (int i = 0; i < ny; i++) MLPV_AT(&out->D, i, j) = D[(y0 + i) + (size_t)(u0 + j) * s->ny];
    for (int i = 0; i < n; i++) memcpy(out->xname[i], s->xname[i], MLPV_NAME_LEN);
    for (int i = 0; i < nu; i++) memcpy(out->uname[i], s->uname[u0 + i], MLPV_NAME_LEN);
    for (int i = 0; i < ny; i++) memcpy(out->yname[i], s->yname[y0 + i], MLPV_NAME_LEN);
    return MLPV_OK;
}
