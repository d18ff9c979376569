/* controller.json (mlpv/lpvctrl.h): the gridded controller as an mlpv-lpv format 2 file, which
 * mlpv_lpv_file_read reads back (a controller with states) with every number exact. */
#include "mlpv/lpvctrl.h"

#include "json_out.h"

#include <math.h>
#include <string.h>

/* A column-major block rows x cols as [[row], ..]. */
static cJSON *block(const double *v, int rows, int cols)
{
    cJSON *m = cJSON_CreateArray();
    for (int i = 0; m && i < rows; i++) {
        cJSON *row = cJSON_CreateArray();
        if (!row || !cJSON_AddItemToArray(m, row)) {
            cJSON_Delete(row), cJSON_Delete(m);
            return NULL;
        }
        for (int j = 0; j < cols; j++)
            if (!cJSON_AddItemToArray(row, mlpv__json_num(v[i + (size_t)j * rows]))) {
                cJSON_Delete(m);
                return NULL;
            }
    }
    return m;
}

/* n consecutive blocks (a stack: one per point, or per point and parameter). */
static cJSON *stack(const double *v, int n, int rows, int cols)
{
    cJSON *a = cJSON_CreateArray();
    for (int k = 0; a && k < n; k++) {
        cJSON *m = block(v + (size_t)k * rows * cols, rows, cols);
        if (!m || !cJSON_AddItemToArray(a, m)) {
            cJSON_Delete(m), cJSON_Delete(a);
            return NULL;
        }
    }
    return a;
}

/* A_rate as [npoints][nparams][nk][nk]. */
static cJSON *rate_stack(const mlpv_lpvctrl *c)
{
    cJSON *a = cJSON_CreateArray();
    size_t per = (size_t)c->nparams * c->nk * c->nk;
    for (int k = 0; a && k < c->npoints; k++) {
        cJSON *p = stack(c->A_rate + k * per, c->nparams, c->nk, c->nk);
        if (!p || !cJSON_AddItemToArray(a, p)) {
            cJSON_Delete(p), cJSON_Delete(a);
            return NULL;
        }
    }
    return a;
}

/* The parameters as the plant's file has them; an arbitrarily fast one without "rate" (the
 * reader takes no null there). */
static cJSON *parameters(const mlpv_lpvctrl *c)
{
    mlpv_lpvsys grid; /* only the parameters, for the shared writer */
    memset(&grid, 0, sizeof grid);
    grid.nparams = c->nparams, grid.param = c->param;
    cJSON *ps = mlpv__json_lpvsys_parameters(&grid);
    for (int i = 0; ps && i < c->nparams; i++)
        if (!isfinite(c->param[i].rate[0]))
            cJSON_DeleteItemFromObjectCaseSensitive(cJSON_GetArrayItem(ps, i), "rate");
    return ps;
}

mlpv_status mlpv_lpvctrl_write_json(const char *dir, const char *source, const mlpv_lpvctrl *c,
                                    mlpv_error *err)
{
    if (!dir || !c || !c->param) return MLPV_FAIL(err, MLPV_EINVAL, "controller.json: bad arguments");
    int N = c->npoints, nk = c->nk;
    cJSON *o = cJSON_CreateObject();
    int ok = o != NULL;
    ok = ok && mlpv__json_add(o, "format", cJSON_CreateString("mlpv-lpv"));
    ok = ok && mlpv__json_add(o, "format_version", cJSON_CreateNumber(2));
    ok = ok && mlpv__json_add(o, "kind", cJSON_CreateString("controller"));
    ok = ok && mlpv__json_add(o, "source", cJSON_CreateString(source ? source : ""));
    ok = ok && mlpv__json_add(o, "parameters", parameters(c));
    ok = ok && mlpv__json_add(o, "states", mlpv__json_strings(c->xname, nk));
    ok = ok && mlpv__json_add(o, "inputs", mlpv__json_strings(c->yname, c->ny));
    ok = ok && mlpv__json_add(o, "outputs", mlpv__json_strings(c->uname, c->nu));
    ok = ok && mlpv__json_add(o, "A", stack(c->A, N, nk, nk));
    ok = ok && mlpv__json_add(o, "B", stack(c->B, N, nk, c->ny));
    ok = ok && mlpv__json_add(o, "C", stack(c->C, N, c->nu, nk));
    ok = ok && mlpv__json_add(o, "D", stack(c->D, N, c->nu, c->ny));
    if (c->A_rate) ok = ok && mlpv__json_add(o, "A_rate", rate_stack(c));
    if (!ok) cJSON_Delete(o), o = NULL;
    return mlpv__json_write(dir, "controller.json", o, err);
}
