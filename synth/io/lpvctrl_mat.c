/* controller.mat (mlpv/lpvctrl.h): the gridded controller as MAT 5 variables in the format 2
 * layout the mlpv-lpv reader takes (docs/guide.md "LPV files as input"), through the MAT
 * helpers of lpv/io (written, read back, renamed). */
#include "mlpv/lpvctrl.h"

#include "mat_out.h"

#include <stdlib.h>

#define LAST_VAR "format_version" /* written last: reading it back shows the file complete */

static mlpv_status write_vars(mlpv__mat_file *w, const char *source, const mlpv_lpvctrl *c, mlpv_error *err)
{
    size_t N = (size_t)c->npoints, nk = (size_t)c->nk, ny = (size_t)c->ny, nu = (size_t)c->nu;
    int np = c->nparams;
    const double *values[MLPV_LPVSYS_MAX_PARAMS];
    int count[MLPV_LPVSYS_MAX_PARAMS];
    char names[MLPV_LPVSYS_MAX_PARAMS][MLPV_NAME_LEN];
    double rates[2 * MLPV_LPVSYS_MAX_PARAMS]; /* np x 2, column-major; -Inf Inf: unbounded */
    for (int i = 0; i < np; i++) {
        values[i] = c->param[i].values, count[i] = c->param[i].count;
        for (int j = 0; j < MLPV_NAME_LEN; j++) names[i][j] = c->param[i].name[j];
        rates[i] = c->param[i].rate[0], rates[i + np] = c->param[i].rate[1];
    }
    mlpv_status s;
    if ((s = mlpv__mat_put_string(w, "format", "mlpv-lpv", err)) ||
        (s = mlpv__mat_put_string(w, "kind", "controller", err)) ||
        (s = mlpv__mat_put_string(w, "source", source ? source : "", err)) ||
        (s = mlpv__mat_put_names(w, "parameter_names", (const char(*)[MLPV_NAME_LEN])names, np, err)) ||
        (s = mlpv__mat_put_vectors(w, "parameter_values", values, count, np, err)) ||
        (s = mlpv__mat_put_double(w, "parameter_rates", rates, (size_t)np, 2, 0, 0, err)) ||
        (s = mlpv__mat_put_names(w, "states", (const char(*)[MLPV_NAME_LEN])c->xname, c->nk, err)) ||
        (s = mlpv__mat_put_names(w, "inputs", (const char(*)[MLPV_NAME_LEN])c->yname, c->ny, err)) ||
        (s = mlpv__mat_put_names(w, "outputs", (const char(*)[MLPV_NAME_LEN])c->uname, c->nu, err)) ||
        (s = mlpv__mat_put_double(w, "A", c->A, nk, nk, N, 0, err)) ||
        (s = mlpv__mat_put_double(w, "B", c->B, nk, ny, N, 0, err)) ||
        (s = mlpv__mat_put_double(w, "C", c->C, nu, nk, N, 0, err)) ||
        (s = mlpv__mat_put_double(w, "D", c->D, nu, ny, N, 0, err)))
        return s;
    if (c->A_rate) { /* nk x nk x npoints x nparams: A_rate(:,:,k,i) */
        size_t nb = nk * nk, total = nb * N * (size_t)np;
        double *r = malloc((total ? total : 1) * sizeof *r);
        if (!r) return MLPV_FAIL(err, MLPV_ENOMEM, "MAT variable A_rate");
        for (size_t k = 0; k < N; k++)
            for (int i = 0; i < np; i++)
                for (size_t e = 0; e < nb; e++)
                    r[e + nb * (k + N * i)] = c->A_rate[e + nb * (k * np + i)];
        s = mlpv__mat_put_double(w, "A_rate", r, nk, nk, N, (size_t)np, err);
        free(r);
        if (s) return s;
    }
    return mlpv__mat_put_scalar(w, LAST_VAR, 2, err);
}

mlpv_status mlpv_lpvctrl_write_mat(const char *dir, const char *source, const mlpv_lpvctrl *c,
                                   mlpv_error *err)
{
    if (!dir || !c || !c->param || c->nparams < 1 || c->nparams > MLPV_LPVSYS_MAX_PARAMS)
        return MLPV_FAIL(err, MLPV_EINVAL, "controller.mat: bad arguments");
    mlpv__mat_file w;
    mlpv_status s = mlpv__mat_begin(&w, dir, "controller.mat", err);
    if (s) return s;
    return mlpv__mat_end(&w, write_vars(&w, source, c, err), LAST_VAR, 2, err);
}
