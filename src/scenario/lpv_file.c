/* mlpv-lpv files in JSON (mlpv/lpv_file.h): detection, formats 1 and 2. */
#include "lpv_file_impl.h"

#include "input_file.h"

#include <cjson/cJSON.h>
#include <ctype.h>
#include "util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#define BAD(c, ...) mlpv__lpvf_fail((c), __VA_ARGS__)

mlpv_status mlpv__lpvf_fail(const mlpv__lpvf_ctx *c, const char *fmt, ...)
{
    char msg[400];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return MLPV_FAIL(c->err, MLPV_ESCENARIO, "%.300s: %s", c->name, msg);
}

int mlpv__lpvf_is_mat(const char *path)
{
    size_t n = path ? strlen(path) : 0;
    return n > 4 && strcasecmp(path + n - 4, ".mat") == 0;
}

int mlpv_lpv_file_detect(const char *path)
{
    if (!path) return 0;
    if (mlpv__lpvf_is_mat(path)) return 1;
    char *text = NULL;
    size_t len = 0;
    mlpv_error e;
    if (mlpv__input_read(path, "LPV file", &text, &len, &e) != MLPV_OK) return 0;
    cJSON *root = cJSON_ParseWithLengthOpts(text, len + 1, NULL, 1);
    const cJSON *f = cJSON_GetObjectItemCaseSensitive(root, "format");
    int yes = cJSON_IsString(f) && !strcmp(f->valuestring, MLPV_LPV_FORMAT_NAME);
    cJSON_Delete(root);
    free(text);
    return yes;
}

/* ---- JSON pieces ---- */

static const cJSON *item(const cJSON *o, const char *key)
{
    return cJSON_GetObjectItemCaseSensitive(o, key);
}

static mlpv_status get_int(const mlpv__lpvf_ctx *c, const cJSON *o, const char *key, int lo, int hi,
                           int *out)
{
    const cJSON *v = item(o, key);
    if (!cJSON_IsNumber(v) || v->valuedouble != floor(v->valuedouble) || v->valuedouble < lo ||
        v->valuedouble > hi)
        return BAD(c, "\"%s\" must be an integer from %d to %d", key, lo, hi);
    *out = (int)v->valuedouble;
    return MLPV_OK;
}

/* A JSON array of n numbers (n < 0: any length up to max, *n_out receives it). */
static mlpv_status get_vector(const mlpv__lpvf_ctx *c, const cJSON *a, const char *what, int n, int max,
                              double **out, int *n_out)
{
    *out = NULL;
    if (!cJSON_IsArray(a)) return BAD(c, "%s must be an array of numbers", what);
    int len = cJSON_GetArraySize(a);
    if (n >= 0 && len != n) return BAD(c, "%s has %d values, expected %d", what, len, n);
    if (len > max) return BAD(c, "%s has %d values (at most %d)", what, len, max);
    double *v = malloc(((size_t)len + 1) * sizeof *v);
    if (!v) return MLPV_FAIL(c->err, MLPV_ENOMEM, "%s", what);
    int i = 0;
    const cJSON *x;
    cJSON_ArrayForEach(x, a)
    {
        if (!cJSON_IsNumber(x) || !isfinite(x->valuedouble)) {
            free(v);
            return BAD(c, "%s[%d] is not a finite number", what, i);
        }
        v[i++] = x->valuedouble;
    }
    *out = v;
    if (n_out) *n_out = len;
    return MLPV_OK;
}

/* key: [npoints][rows][cols] into column-major stacks dst (rows x cols per point). */
static mlpv_status get_stack(const mlpv__lpvf_ctx *c, const mlpv_lpvsys *s, const cJSON *o,
                             const char *key, int rows, int cols, double *dst)
{
    const cJSON *a = item(o, key);
    if (!cJSON_IsArray(a) || cJSON_GetArraySize(a) != s->npoints)
        return BAD(c, "\"%s\" must be an array of %d matrices (one per grid point)", key, s->npoints);
    char where[200];
    int k = 0;
    const cJSON *m;
    cJSON_ArrayForEach(m, a)
    {
        mlpv_lpvsys_point_label(s, k, where, sizeof where);
        if (!cJSON_IsArray(m) || cJSON_GetArraySize(m) != rows)
            return BAD(c, "%s at point %d (%s) must have %d rows", key, k + 1, where, rows);
        int i = 0;
        const cJSON *row;
        cJSON_ArrayForEach(row, m)
        {
            if (!cJSON_IsArray(row) || cJSON_GetArraySize(row) != cols)
                return BAD(c, "%s at point %d (%s), row %d must have %d entries", key, k + 1, where,
                           i + 1, cols);
            int j = 0;
            const cJSON *x;
            cJSON_ArrayForEach(x, row)
            {
                if (!cJSON_IsNumber(x) || !isfinite(x->valuedouble))
                    return BAD(c, "%s at point %d (%s), entry (%d, %d) is not a finite number", key,
                               k + 1, where, i + 1, j + 1);
                dst[(size_t)k * rows * cols + i + (size_t)j * rows] = x->valuedouble;
                j++;
            }
            i++;
        }
        k++;
    }
    return MLPV_OK;
}

/* Optional names: an array of n strings (absent: defaults kept). */
static mlpv_status get_names(const mlpv__lpvf_ctx *c, const cJSON *o, const char *key, int n,
                             char (*dst)[MLPV_NAME_LEN])
{
    const cJSON *a = item(o, key);
    if (!a) return MLPV_OK;
    if (!cJSON_IsArray(a) || cJSON_GetArraySize(a) != n)
        return BAD(c, "\"%s\" must be an array of %d names", key, n);
    int i = 0;
    const cJSON *x;
    cJSON_ArrayForEach(x, a)
    {
        if (!cJSON_IsString(x) || !x->valuestring[0] || strlen(x->valuestring) >= MLPV_NAME_LEN)
            return BAD(c, "%s[%d] must be a name of 1 to %d characters", key, i, MLPV_NAME_LEN - 1);
        if (mlpv__has_control(x->valuestring)) return BAD(c, "%s[%d] has a control character", key, i);
        snprintf(dst[i++], MLPV_NAME_LEN, "%s", x->valuestring);
    }
    return MLPV_OK;
}

/* Sizes from the first matrices: A[0] is nx x nx, B[0] nx x nu, C[0] ny x nx. */
static mlpv_status shape_of(const mlpv__lpvf_ctx *c, const cJSON *o, const char *key, int *rows,
                            int *cols)
{
    const cJSON *a = item(o, key), *m = cJSON_IsArray(a) ? cJSON_GetArrayItem(a, 0) : NULL;
    const cJSON *row = cJSON_IsArray(m) ? cJSON_GetArrayItem(m, 0) : NULL;
    if (!cJSON_IsArray(m)) return BAD(c, "\"%s\" must be an array of matrices (rows of numbers)", key);
    *rows = cJSON_GetArraySize(m);
    *cols = cJSON_IsArray(row) ? cJSON_GetArraySize(row) : 0;
    return MLPV_OK;
}

static mlpv_status parse_v1(const mlpv__lpvf_ctx *c, const cJSON *root, mlpv_lpvsys *s)
{
    int npoints = 0, nx = 0, nu = 0, ny = 0, npos = 0, nsp = 0;
    double *pos = NULL, *sp = NULL;
    mlpv_status st;
    const cJSON *grid = item(root, "grid");
    if ((st = get_int(c, root, "npoints", 1, MLPV_LPVSYS_MAX_POINTS, &npoints)) ||
        (st = get_int(c, root, "nx", 1, MLPV_LPVSYS_MAX_ORDER, &nx)) ||
        (st = get_int(c, root, "nu", 0, MLPV_LPVSYS_MAX_ORDER, &nu)) ||
        (st = get_int(c, root, "ny", 0, MLPV_LPVSYS_MAX_ORDER, &ny)))
        return st;
    if (!cJSON_IsObject(grid)) return BAD(c, "\"grid\" must be an object with positions and speeds");
    if ((st = get_vector(c, item(grid, "positions"), "grid.positions", -1, MLPV_LPVSYS_MAX_POINTS,
                         &pos, &npos)))
        return st;
    if (item(grid, "speeds") &&
        (st = get_vector(c, item(grid, "speeds"), "grid.speeds", -1, MLPV_LPVSYS_MAX_POINTS, &sp, &nsp)))
        goto done;
    if (npos < 1 || (long)npos * (nsp ? nsp : 1) != npoints) {
        st = BAD(c, "%d positions x %d speeds do not make npoints = %d", npos, nsp, npoints);
        goto done;
    }
    int count[2] = {npos, nsp};
    mlpv_error e2;
    if ((st = mlpv_lpvsys_alloc(s, nsp ? 2 : 1, count, nx, nu, ny, 0, &e2))) {
        st = BAD(c, "%s", e2.message);
        goto done;
    }
    snprintf(s->param[0].name, MLPV_NAME_LEN, "position");
    memcpy(s->param[0].values, pos, (size_t)npos * sizeof *pos);
    if (nsp) {
        snprintf(s->param[1].name, MLPV_NAME_LEN, "speed");
        memcpy(s->param[1].values, sp, (size_t)nsp * sizeof *sp);
        s->param[1].rate[0] = s->param[1].rate[1] = 0;
        double lo = INFINITY, hi = -INFINITY;
        for (int i = 0; i < nsp; i++) lo = fmin(lo, sp[i]), hi = fmax(hi, sp[i]);
        s->param[0].rate[0] = lo, s->param[0].rate[1] = hi;
    } else {
        const cJSON *zd = item(root, "zetadot");
        if (zd) { /* the rate of the position is vehicle 1's front contact speed */
            if (!cJSON_IsArray(zd) || cJSON_GetArraySize(zd) != npoints) {
                st = BAD(c, "\"zetadot\" must have one row per point (%d)", npoints);
                goto done;
            }
            double lo = INFINITY, hi = -INFINITY;
            int k = 0;
            const cJSON *row;
            cJSON_ArrayForEach(row, zd)
            {
                const cJSON *v = cJSON_IsArray(row) ? cJSON_GetArrayItem(row, 0) : NULL;
                if (!cJSON_IsNumber(v) || !isfinite(v->valuedouble)) {
                    st = BAD(c, "zetadot[%d][0] is not a finite number", k);
                    goto done;
                }
                lo = fmin(lo, v->valuedouble), hi = fmax(hi, v->valuedouble);
                k++;
            }
            s->param[0].rate[0] = lo, s->param[0].rate[1] = hi;
        }
    }
    if ((st = get_stack(c, s, root, "A", nx, nx, s->A)) || (st = get_stack(c, s, root, "B", nx, nu, s->B)) ||
        (st = get_stack(c, s, root, "C", ny, nx, s->C)) || (st = get_stack(c, s, root, "D", ny, nu, s->D)) ||
        (st = get_names(c, root, "states", nx, s->xname)) ||
        (st = get_names(c, root, "inputs", nu, s->uname)) ||
        (st = get_names(c, root, "outputs", ny, s->yname)))
        goto done;
done:
    free(pos), free(sp);
    return st;
}

static mlpv_status parse_basis(const mlpv__lpvf_ctx *c, const cJSON *b, mlpv_lpvsys *s, int nb)
{
    mlpv_status st = get_names(c, b, "names", nb, s->bname);
    if (st) return st;
    const cJSON *v = item(b, "values"), *g = item(b, "gradients");
    if (!cJSON_IsArray(v) || cJSON_GetArraySize(v) != s->npoints || !cJSON_IsArray(g) ||
        cJSON_GetArraySize(g) != s->npoints)
        return BAD(c, "basis.values and basis.gradients must have one entry per point (%d)",
                   s->npoints);
    char where[200], what[120];
    for (int k = 0; k < s->npoints; k++) {
        double *row = NULL;
        mlpv_lpvsys_point_label(s, k, where, sizeof where);
        snprintf(what, sizeof what, "at point %d (%.40s): basis.values[%d]", k + 1, where, k);
        if ((st = get_vector(c, cJSON_GetArrayItem(v, k), what, nb, nb, &row, NULL))) return st;
        memcpy(s->basis + (size_t)k * nb, row, (size_t)nb * sizeof *row);
        free(row);
        const cJSON *gk = cJSON_GetArrayItem(g, k);
        if (!cJSON_IsArray(gk) || cJSON_GetArraySize(gk) != s->nparams)
            return BAD(c, "basis.gradients[%d] (point %s) must have one row per parameter (%d)", k,
                       where, s->nparams);
        for (int i = 0; i < s->nparams; i++) {
            snprintf(what, sizeof what, "at point %d (%.40s): basis.gradients[%d][%d]", k + 1, where, k, i);
            if ((st = get_vector(c, cJSON_GetArrayItem(gk, i), what, nb, nb, &row, NULL))) return st;
            memcpy(s->grad + ((size_t)k * s->nparams + i) * nb, row, (size_t)nb * sizeof *row);
            free(row);
        }
    }
    return MLPV_OK;
}

static mlpv_status parse_v2(const mlpv__lpvf_ctx *c, const cJSON *root, mlpv_lpvsys *s)
{
    const cJSON *ps = item(root, "parameters");
    if (!cJSON_IsArray(ps) || cJSON_GetArraySize(ps) < 1 ||
        cJSON_GetArraySize(ps) > MLPV_LPVSYS_MAX_PARAMS)
        return BAD(c, "\"parameters\" must be an array of 1 to %d objects", MLPV_LPVSYS_MAX_PARAMS);
    int np = cJSON_GetArraySize(ps), count[MLPV_LPVSYS_MAX_PARAMS];
    double *vals[MLPV_LPVSYS_MAX_PARAMS] = {0};
    mlpv_status st = MLPV_OK;
    char what[80];
    for (int i = 0; i < np && !st; i++) {
        const cJSON *p = cJSON_GetArrayItem(ps, i);
        snprintf(what, sizeof what, "parameters[%d].values", i);
        if (!cJSON_IsObject(p)) st = BAD(c, "parameters[%d] must be an object", i);
        else st = get_vector(c, item(p, "values"), what, -1, MLPV_LPVSYS_MAX_POINTS, &vals[i], &count[i]);
        if (!st && count[i] < 1) st = BAD(c, "%s is empty", what);
    }
    int nb = 0, rows = 0, cols = 0, nx = 0, nu = 0, ny = 0;
    const cJSON *basis = item(root, "basis");
    if (!st && basis) {
        const cJSON *names = cJSON_IsObject(basis) ? item(basis, "names") : NULL;
        if (!cJSON_IsArray(names) || cJSON_GetArraySize(names) < 1 ||
            cJSON_GetArraySize(names) > MLPV_LPVSYS_MAX_BASIS)
            st = BAD(c, "basis.names must name 1 to %d functions", MLPV_LPVSYS_MAX_BASIS);
        else nb = cJSON_GetArraySize(names);
    }
    if (!st) st = shape_of(c, root, "A", &nx, &cols);
    if (!st) st = shape_of(c, root, "B", &rows, &nu);
    if (!st) st = shape_of(c, root, "C", &ny, &cols);
    if (!st && (nx < 1 || nx > MLPV_LPVSYS_MAX_ORDER || nu > MLPV_LPVSYS_MAX_ORDER ||
                ny > MLPV_LPVSYS_MAX_ORDER))
        st = BAD(c, "A[0] must be a square matrix of 1 to %d rows", MLPV_LPVSYS_MAX_ORDER);
    mlpv_error e2;
    if (!st && (st = mlpv_lpvsys_alloc(s, np, count, nx, nu, ny, nb, &e2))) st = BAD(c, "%s", e2.message);
    for (int i = 0; i < np && !st; i++) {
        const cJSON *p = cJSON_GetArrayItem(ps, i), *nm = item(p, "name"), *r = item(p, "rate");
        memcpy(s->param[i].values, vals[i], (size_t)count[i] * sizeof(double));
        if (!cJSON_IsString(nm) || !nm->valuestring[0] || strlen(nm->valuestring) >= MLPV_NAME_LEN)
            st = BAD(c, "parameters[%d].name must be a name of 1 to %d characters", i, MLPV_NAME_LEN - 1);
        else snprintf(s->param[i].name, MLPV_NAME_LEN, "%s", nm->valuestring);
        if (!st && r) {
            double *rv = NULL;
            snprintf(what, sizeof what, "parameters[%d].rate", i);
            if (!(st = get_vector(c, r, what, 2, 2, &rv, NULL))) {
                s->param[i].rate[0] = rv[0], s->param[i].rate[1] = rv[1];
                if (!(rv[0] <= rv[1])) st = BAD(c, "%s [%g, %g] is not ordered", what, rv[0], rv[1]);
            }
            free(rv);
        }
    }
    if (!st && nb) st = parse_basis(c, basis, s, nb);
    if (!st) st = get_stack(c, s, root, "A", nx, nx, s->A);
    if (!st) st = get_stack(c, s, root, "B", nx, nu, s->B);
    if (!st) st = get_stack(c, s, root, "C", ny, nx, s->C);
    if (!st) st = get_stack(c, s, root, "D", ny, nu, s->D);
    if (!st) st = get_names(c, root, "states", nx, s->xname);
    if (!st) st = get_names(c, root, "inputs", nu, s->uname);
    if (!st) st = get_names(c, root, "outputs", ny, s->yname);
    const cJSON *part = item(root, "partition");
    if (!st && part) {
        const char *keys[4] = {"disturbances", "controls", "performance", "measurements"};
        if (!cJSON_IsObject(part)) st = BAD(c, "\"partition\" must be an object");
        for (int i = 0; i < 4 && !st; i++) st = get_int(c, part, keys[i], 0, MLPV_LPVSYS_MAX_ORDER, &s->partition[i]);
    }
    for (int i = 0; i < np; i++) free(vals[i]);
    return st;
}

mlpv_status mlpv_lpv_file_parse_json(const char *text, size_t len, const char *name,
                                     mlpv_lpvsys *s, mlpv_error *err)
{
    mlpv__lpvf_ctx c = {name ? name : "LPV file", err};
    if (!s) return MLPV_FAIL(err, MLPV_EINVAL, "system is NULL");
    memset(s, 0, sizeof *s);
    if (!text) return MLPV_FAIL(err, MLPV_EINVAL, "no text");
    cJSON *root = cJSON_ParseWithLengthOpts(text, len + 1, NULL, 1);
    if (!root) return BAD(&c, "not valid JSON");
    mlpv_status st;
    const cJSON *f = item(root, "format");
    int version = 0;
    if (!cJSON_IsObject(root) || !cJSON_IsString(f) || strcmp(f->valuestring, MLPV_LPV_FORMAT_NAME))
        st = BAD(&c, "not an mlpv-lpv file (\"format\": \"mlpv-lpv\" missing)");
    else if (!(st = get_int(&c, root, "format_version", 1, 2, &version)))
        st = version == 1 ? parse_v1(&c, root, s) : parse_v2(&c, root, s);
    if (!st) {
        s->format_version = version;
        mlpv_error e2;
        if ((st = mlpv_lpvsys_check(s, &e2))) st = BAD(&c, "%s", e2.message);
    }
    cJSON_Delete(root);
    if (st) mlpv_lpvsys_clear(s);
    return st;
}

mlpv_status mlpv_lpv_file_read(const char *path, mlpv_lpvsys *s, mlpv_error *err)
{
    if (!s) return MLPV_FAIL(err, MLPV_EINVAL, "system is NULL");
    memset(s, 0, sizeof *s);
    if (mlpv__lpvf_is_mat(path)) return mlpv__lpvf_read_mat(path, s, err);
    char *text = NULL;
    size_t len = 0;
    mlpv_status st = mlpv__input_read(path, "LPV file", &text, &len, err);
    if (!st) st = mlpv_lpv_file_parse_json(text, len, path, s, err);
    free(text);
    return st;
}
