/* Reading a controller file (mlpv/lpv_file.h, mlpv_lpvctrl_read): controller.json as
 * mlpv synthesize writes it (synth/io/lpvctrl_json.c), so that its C header can be written
 * again without the synthesis. The file is hostile: the sizes come from its name lists
 * ("states", "inputs", "outputs") and every stack is checked against them and the grid
 * before a number is kept; each entry must be a finite number. */
#include "lpv_file_impl.h"

#include "input_file.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define BAD(c, ...) mlpv__lpvf_fail((c), __VA_ARGS__)

static const cJSON *item(const cJSON *o, const char *key)
{
    return cJSON_GetObjectItemCaseSensitive(o, key);
}

/* A finite number (what names it for the message). */
static mlpv_status number(const mlpv__lpvf_ctx *c, const cJSON *x, const char *what, double *out)
{
    if (!cJSON_IsNumber(x) || !isfinite(x->valuedouble)) return BAD(c, "%s is not a finite number", what);
    *out = x->valuedouble;
    return MLPV_OK;
}

/* "parameters": 1 to MLPV_LPVSYS_MAX_PARAMS objects {name, values ascending, rate [lo, hi]
 * optional (absent: arbitrarily fast)}; the grid is their product. */
static mlpv_status parameters(const mlpv__lpvf_ctx *c, const cJSON *ps, mlpv_lpvctrl *k)
{
    if (!cJSON_IsArray(ps) || cJSON_GetArraySize(ps) < 1 || cJSON_GetArraySize(ps) > MLPV_LPVSYS_MAX_PARAMS)
        return BAD(c, "\"parameters\" must be an array of 1 to %d objects", MLPV_LPVSYS_MAX_PARAMS);
    k->nparams = cJSON_GetArraySize(ps);
    if (!(k->param = calloc((size_t)k->nparams, sizeof *k->param))) return MLPV_FAIL(c->err, MLPV_ENOMEM, "parameters");
    long npoints = 1;
    char what[120];
    for (int i = 0; i < k->nparams; i++) {
        mlpv_lpvsys_param *p = &k->param[i];
        const cJSON *o = cJSON_GetArrayItem(ps, i), *nm = item(o, "name"), *v = item(o, "values"), *r = item(o, "rate");
        if (!cJSON_IsString(nm) || !nm->valuestring[0] || strlen(nm->valuestring) >= MLPV_NAME_LEN)
            return BAD(c, "parameters[%d].name must be a name of 1 to %d characters", i, MLPV_NAME_LEN - 1);
        snprintf(p->name, MLPV_NAME_LEN, "%s", nm->valuestring);
        if (!cJSON_IsArray(v) || cJSON_GetArraySize(v) < 1 || cJSON_GetArraySize(v) > MLPV_LPVSYS_MAX_POINTS)
            return BAD(c, "parameters[%d].values must be an array of 1 to %d numbers", i, MLPV_LPVSYS_MAX_POINTS);
        p->count = cJSON_GetArraySize(v);
        if ((npoints *= p->count) > MLPV_LPVSYS_MAX_POINTS)
            return BAD(c, "the grid has more than %d points", MLPV_LPVSYS_MAX_POINTS);
        if (!(p->values = malloc((size_t)p->count * sizeof *p->values))) return MLPV_FAIL(c->err, MLPV_ENOMEM, "values");
        for (int j = 0; j < p->count; j++) {
            snprintf(what, sizeof what, "parameters[%d].values[%d]", i, j);
            mlpv_status st = number(c, cJSON_GetArrayItem(v, j), what, &p->values[j]);
            if (st) return st;
            if (j && !(p->values[j] > p->values[j - 1])) return BAD(c, "%s is not above the value before it", what);
        }
        p->rate[0] = -INFINITY, p->rate[1] = INFINITY;
        if (r) {
            snprintf(what, sizeof what, "parameters[%d].rate", i);
            if (!cJSON_IsArray(r) || cJSON_GetArraySize(r) != 2) return BAD(c, "%s must be [lo, hi]", what);
            for (int j = 0; j < 2; j++) {
                mlpv_status st = number(c, cJSON_GetArrayItem(r, j), what, &p->rate[j]);
                if (st) return st;
            }
            if (!(p->rate[0] <= p->rate[1])) return BAD(c, "%s [%g, %g] is not ordered", what, p->rate[0], p->rate[1]);
        }
    }
    k->npoints = (int)npoints;
    return MLPV_OK;
}

/* Names: an array of at most MLPV_LPVSYS_MAX_ORDER strings; their count is the size. */
static mlpv_status names(const mlpv__lpvf_ctx *c, const cJSON *a, const char *key, int *n,
                         char (**dst)[MLPV_NAME_LEN])
{
    if (!cJSON_IsArray(a) || cJSON_GetArraySize(a) > MLPV_LPVSYS_MAX_ORDER)
        return BAD(c, "\"%s\" must be an array of at most %d names", key, MLPV_LPVSYS_MAX_ORDER);
    *n = cJSON_GetArraySize(a);
    if (!(*dst = calloc((size_t)*n + 1, sizeof **dst))) return MLPV_FAIL(c->err, MLPV_ENOMEM, "%s", key);
    for (int i = 0; i < *n; i++) {
        const cJSON *s = cJSON_GetArrayItem(a, i);
        if (!cJSON_IsString(s) || strlen(s->valuestring) >= MLPV_NAME_LEN)
            return BAD(c, "%s[%d] must be a name of at most %d characters", key, i, MLPV_NAME_LEN - 1);
        snprintf((*dst)[i], MLPV_NAME_LEN, "%s", s->valuestring);
    }
    return MLPV_OK;
}

/* One rows x cols matrix [[row], ..] into the column-major dst; where names it. */
static mlpv_status matrix(const mlpv__lpvf_ctx *c, const cJSON *m, const char *where, int rows, int cols,
                          double *dst)
{
    if (!cJSON_IsArray(m) || cJSON_GetArraySize(m) != rows) return BAD(c, "%s must have %d rows", where, rows);
    char what[320];
    for (int i = 0; i < rows; i++) {
        const cJSON *row = cJSON_GetArrayItem(m, i);
        if (!cJSON_IsArray(row) || cJSON_GetArraySize(row) != cols)
            return BAD(c, "%s, row %d must have %d entries", where, i + 1, cols);
        for (int j = 0; j < cols; j++) {
            snprintf(what, sizeof what, "%.260s, entry (%d, %d)", where, i + 1, j + 1);
            mlpv_status st = number(c, cJSON_GetArrayItem(row, j), what, &dst[i + (size_t)j * rows]);
            if (st) return st;
        }
    }
    return MLPV_OK;
}

/* key: one matrix per grid point (per: 0), or per point an array of nparams (A_rate). */
static mlpv_status stack(const mlpv__lpvf_ctx *c, const mlpv_lpvctrl *k, const cJSON *root, const char *key,
                         int per, int rows, int cols, double *dst)
{
    const cJSON *a = item(root, key);
    if (!cJSON_IsArray(a) || cJSON_GetArraySize(a) != k->npoints)
        return BAD(c, "\"%s\" must be an array of %d entries (one per grid point)", key, k->npoints);
    mlpv_lpvsys grid; /* the parameters only, for the point's label */
    memset(&grid, 0, sizeof grid);
    grid.nparams = k->nparams, grid.param = k->param, grid.npoints = k->npoints;
    char label[200], where[300];
    size_t size = (size_t)rows * cols;
    for (int p = 0; p < k->npoints; p++) {
        const cJSON *m = cJSON_GetArrayItem(a, p);
        mlpv_lpvsys_point_label(&grid, p, label, sizeof label);
        if (per && (!cJSON_IsArray(m) || cJSON_GetArraySize(m) != per))
            return BAD(c, "%s at point %d (%s) must hold %d matrices (one per parameter)", key, p + 1, label, per);
        for (int i = 0; i < (per ? per : 1); i++) {
            if (per) snprintf(where, sizeof where, "%s at point %d (%.200s), parameter %d", key, p + 1, label, i + 1);
            else snprintf(where, sizeof where, "%s at point %d (%.200s)", key, p + 1, label);
            mlpv_status st = matrix(c, per ? cJSON_GetArrayItem(m, i) : m, where, rows, cols,
                                    dst + ((size_t)p * (per ? per : 1) + i) * size);
            if (st) return st;
        }
    }
    return MLPV_OK;
}

static mlpv_status parse(const mlpv__lpvf_ctx *c, const cJSON *root, mlpv_lpvctrl *k, char **source)
{
    const cJSON *f = item(root, "format"), *v = item(root, "format_version"), *kind = item(root, "kind");
    const cJSON *src = item(root, "source");
    if (!cJSON_IsObject(root) || !cJSON_IsString(f) || strcmp(f->valuestring, MLPV_LPV_FORMAT_NAME))
        return BAD(c, "not an mlpv-lpv file (\"format\": \"mlpv-lpv\" missing)");
    if (!cJSON_IsNumber(v) || v->valuedouble != 2) return BAD(c, "\"format_version\" must be 2 for a controller");
    if (!cJSON_IsString(kind) || strcmp(kind->valuestring, "controller"))
        return BAD(c, "not a controller (\"kind\": \"controller\" missing: a plant is synthesised with mlpv "
                      "synthesize, not exported)");
    if (src && !cJSON_IsString(src)) return BAD(c, "\"source\" must be a string");
    if (!(*source = malloc(src ? strlen(src->valuestring) + 1 : 1))) return MLPV_FAIL(c->err, MLPV_ENOMEM, "source");
    strcpy(*source, src ? src->valuestring : "");
    mlpv_status st = parameters(c, item(root, "parameters"), k);
    if (!st) st = names(c, item(root, "states"), "states", &k->nk, &k->xname);
    if (!st) st = names(c, item(root, "inputs"), "inputs", &k->ny, &k->yname);
    if (!st) st = names(c, item(root, "outputs"), "outputs", &k->nu, &k->uname);
    if (st) return st;
    if (k->nu < 1) return BAD(c, "\"outputs\" is empty: the controller drives no control");
    size_t N = (size_t)k->npoints, nk = (size_t)k->nk, ny = (size_t)k->ny, nu = (size_t)k->nu;
    int rate = item(root, "A_rate") != NULL;
    /* every number takes at least two bytes ("0,"): more than the file can hold is refused
     * before anything is allocated */
    double need = (double)N * (double)(nk * nk * (rate ? 1 + k->nparams : 1) + nk * ny + nu * nk + nu * ny);
    if (need > (double)(MLPV_MAX_INPUT_BYTES / 2))
        return BAD(c, "%zu states, %zu inputs and %zu outputs on %zu points: more numbers than the file can hold",
                   nk, ny, nu, N);
    k->A = calloc(N * nk * nk + 1, sizeof *k->A), k->B = calloc(N * nk * ny + 1, sizeof *k->B);
    k->C = calloc(N * nu * nk + 1, sizeof *k->C), k->D = calloc(N * nu * ny + 1, sizeof *k->D);
    if (rate) k->A_rate = calloc(N * k->nparams * nk * nk + 1, sizeof *k->A_rate);
    if (!k->A || !k->B || !k->C || !k->D || (rate && !k->A_rate))
        return MLPV_FAIL(c->err, MLPV_ENOMEM, "controller of %zu states on %zu points", nk, N);
    if (!st) st = stack(c, k, root, "A", 0, k->nk, k->nk, k->A);
    if (!st) st = stack(c, k, root, "B", 0, k->nk, k->ny, k->B);
    if (!st) st = stack(c, k, root, "C", 0, k->nu, k->nk, k->C);
    if (!st) st = stack(c, k, root, "D", 0, k->nu, k->ny, k->D);
    if (!st && rate) st = stack(c, k, root, "A_rate", k->nparams, k->nk, k->nk, k->A_rate);
    return st;
}

mlpv_status mlpv_lpvctrl_read(const char *path, mlpv_lpvctrl *c, char **source, mlpv_error *err)
{
    if (!c || !source) return MLPV_FAIL(err, MLPV_EINVAL, "controller: bad arguments");
    memset(c, 0, sizeof *c);
    *source = NULL;
    mlpv__lpvf_ctx ctx = {path ? path : "controller file", err};
    if (mlpv__lpvf_is_mat(path))
        return BAD(&ctx, "a controller is read from its .json (controller.json beside controller.mat holds the "
                         "same numbers)");
    char *text = NULL;
    size_t len = 0;
    mlpv_status st = mlpv__input_read(path, "controller file", &text, &len, err);
    if (st) return st;
    cJSON *root = cJSON_ParseWithLengthOpts(text, len + 1, NULL, 1);
    st = root ? parse(&ctx, root, c, source) : BAD(&ctx, "not valid JSON");
    cJSON_Delete(root);
    free(text);
    if (st) mlpv_lpvctrl_clear(c), free(*source), *source = NULL;
    return st;
}
