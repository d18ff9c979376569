/* LTI state space with named channels. */
#include "mlpv/ss.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

mlpv_status mlpv_ss_alloc(mlpv_ss *sys, int nx, int nu, int ny, mlpv_error *err)
{
    if (!sys) return MLPV_FAIL(err, MLPV_EINVAL, "system is NULL");
    memset(sys, 0, sizeof *sys);
    if (nx < 0 || nu < 0 || ny < 0)
        return MLPV_FAIL(err, MLPV_EINVAL, "negative dimension (%d, %d, %d)", nx, nu, ny);
    mlpv_status s;
    if ((s = mlpv_mat_alloc(&sys->A, nx, nx, err)) || (s = mlpv_mat_alloc(&sys->B, nx, nu, err)) ||
        (s = mlpv_mat_alloc(&sys->C, ny, nx, err)) || (s = mlpv_mat_alloc(&sys->D, ny, nu, err)))
        goto fail;
    sys->xname = calloc((size_t)(nx ? nx : 1), MLPV_NAME_LEN);
    sys->uname = calloc((size_t)(nu ? nu : 1), MLPV_NAME_LEN);
    sys->yname = calloc((size_t)(ny ? ny : 1), MLPV_NAME_LEN);
    if (!sys->xname || !sys->uname || !sys->yname) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "channel names");
        goto fail;
    }
    sys->nx = nx;
    sys->nu = nu;
    sys->ny = ny;
    for (int i = 0; i < nx; i++) snprintf(sys->xname[i], MLPV_NAME_LEN, "x%d", i + 1);
    for (int i = 0; i < nu; i++) snprintf(sys->uname[i], MLPV_NAME_LEN, "u%d", i + 1);
    for (int i = 0; i < ny; i++) snprintf(sys->yname[i], MLPV_NAME_LEN, "y%d", i + 1);
    return MLPV_OK;
fail:
    mlpv_ss_clear(sys);
    return s;
}

void mlpv_ss_clear(mlpv_ss *sys)
{
    if (!sys) return;
    mlpv_mat_clear(&sys->A);
    mlpv_mat_clear(&sys->B);
    mlpv_mat_clear(&sys->C);
    mlpv_mat_clear(&sys->D);
    free(sys->xname);
    free(sys->uname);
    free(sys->yname);
    memset(sys, 0, sizeof *sys);
}

static void copy_mat(mlpv_mat *d, const mlpv_mat *s)
{
    for (int j = 0; j < s->cols; j++)
        for (int i = 0; i < s->rows; i++) MLPV_AT(d, i, j) = MLPV_AT(s, i, j);
}

mlpv_status mlpv_ss_copy(mlpv_ss *dst, const mlpv_ss *src, mlpv_error *err)
{
    if (!src) return MLPV_FAIL(err, MLPV_EINVAL, "system is NULL");
    mlpv_status s = mlpv_ss_alloc(dst, src->nx, src->nu, src->ny, err);
    if (s) return s;
    copy_mat(&dst->A, &src->A);
    copy_mat(&dst->B, &src->B);
    copy_mat(&dst->C, &src->C);
    copy_mat(&dst->D, &src->D);
    memcpy(dst->xname, src->xname, (size_t)src->nx * MLPV_NAME_LEN);
    memcpy(dst->uname, src->uname, (size_t)src->nu * MLPV_NAME_LEN);
    memcpy(dst->yname, src->yname, (size_t)src->ny * MLPV_NAME_LEN);
    return MLPV_OK;
}

static char (*names_of(const mlpv_ss *sys, char kind, int *n))[MLPV_NAME_LEN]
{
    switch (kind) {
    case 'x': *n = sys->nx; return sys->xname;
    case 'u': *n = sys->nu; return sys->uname;
    case 'y': *n = sys->ny; return sys->yname;
    default: *n = 0; return NULL;
    }
}

mlpv_status mlpv_ss_set_name(mlpv_ss *sys, char kind, int index, const char *name, mlpv_error *err)
{
    if (!sys || !name) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    int n;
    char(*names)[MLPV_NAME_LEN] = names_of(sys, kind, &n);
    if (!names) return MLPV_FAIL(err, MLPV_EINVAL, "channel kind '%c' is not x, u or y", kind);
    if (index < 0 || index >= n)
        return MLPV_FAIL(err, MLPV_EINVAL, "channel %c%d out of range (0..%d)", kind, index, n - 1);
    snprintf(names[index], MLPV_NAME_LEN, "%s", name);
    return MLPV_OK;
}

int mlpv_ss_find(const mlpv_ss *sys, char kind, const char *name)
{
    if (!sys || !name) return -1;
    int n;
    char(*names)[MLPV_NAME_LEN] = names_of(sys, kind, &n);
    for (int i = 0; names && i < n; i++)
        if (strcmp(names[i], name) == 0) return i;
    return -1;
}

mlpv_status mlpv_ss_poles(const mlpv_ss *sys, double *re, double *im, mlpv_error *err)
{
    if (!sys) return MLPV_FAIL(err, MLPV_EINVAL, "system is NULL");
    return mlpv_mat_eig(&sys->A, re, im, err);
}
