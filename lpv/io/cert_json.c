/* certificate.json: the three certificates with the grid and the state names they refer to.
 * P matrices are in the original coordinates of the (reduced) plant, rows as nested arrays;
 * they are written only for a certified result (a failed candidate is no certificate). */
#include "mlpv/cert.h"
#include "mlpv/report.h"
#include "json_out.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* %.17g, as raw text: cJSON's own printing may drop the last bit, and a P read back must be
 * the P that was checked. */
cJSON *mlpv__json_num(double v)
{
    char buf[40];
    if (!isfinite(v)) return cJSON_CreateNull();
    snprintf(buf, sizeof buf, "%.17g", v);
    return cJSON_CreateRaw(buf);
}

cJSON *mlpv__json_matrix(const mlpv_mat *M)
{
    cJSON *rows = cJSON_CreateArray();
    for (int i = 0; rows && i < M->rows; i++) {
        cJSON *row = cJSON_CreateArray();
        if (!row || !cJSON_AddItemToArray(rows, row)) {
            cJSON_Delete(row), cJSON_Delete(rows);
            return NULL;
        }
        for (int j = 0; j < M->cols; j++)
            if (!cJSON_AddItemToArray(row, mlpv__json_num(MLPV_AT(M, i, j)))) {
                cJSON_Delete(rows);
                return NULL;
            }
    }
    return rows;
}

cJSON *mlpv__json_vector(const double *v, int n)
{
    cJSON *a = cJSON_CreateArray();
    for (int i = 0; a && i < n; i++)
        if (!cJSON_AddItemToArray(a, mlpv__json_num(v[i]))) {
            cJSON_Delete(a);
            return NULL;
        }
    return a;
}

int mlpv__json_add(cJSON *obj, const char *key, cJSON *item)
{
    if (item && cJSON_AddItemToObject(obj, key, item)) return 1;
    cJSON_Delete(item);
    return 0;
}

cJSON *mlpv__json_matrices(const mlpv_mat *P, int n)
{
    cJSON *a = cJSON_CreateArray();
    for (int j = 0; a && j < n; j++) {
        cJSON *m = mlpv__json_matrix(&P[j]);
        if (!m || !cJSON_AddItemToArray(a, m)) {
            cJSON_Delete(m), cJSON_Delete(a);
            return NULL;
        }
    }
    return a;
}

cJSON *mlpv__json_sdp(int vars, int blocks, int size, int code, double seconds)
{
    cJSON *o = cJSON_CreateObject();
    int ok = o && mlpv__json_add(o, "variables", cJSON_CreateNumber(vars)) &&
             mlpv__json_add(o, "blocks", cJSON_CreateNumber(blocks)) &&
             mlpv__json_add(o, "size", cJSON_CreateNumber(size)) &&
             mlpv__json_add(o, "csdp_code", cJSON_CreateNumber(code)) &&
             mlpv__json_add(o, "seconds", mlpv__json_num(seconds));
    if (!ok) cJSON_Delete(o);
    return ok ? o : NULL;
}

mlpv_status mlpv__json_write(const char *dir, const char *name, cJSON *o, mlpv_error *err)
{
    char *t = o ? cJSON_Print(o) : NULL;
    cJSON_Delete(o);
    size_t n = t ? strlen(t) : 0;
    char *text = t ? malloc(n + 2) : NULL;
    if (text) memcpy(text, t, n), text[n] = '\n', text[n + 1] = '\0';
    cJSON_free(t);
    if (!text) return MLPV_FAIL(err, MLPV_ENOMEM, "%s", name);
    mlpv_status st = mlpv_report_write_text(dir, name, text, err);
    free(text);
    return st;
}

static cJSON *result(const mlpv_cert_result *r)
{
    cJSON *o = cJSON_CreateObject();
    int certified = r->status == MLPV_CERT_CERTIFIED, ok = o != NULL;
    ok = ok && mlpv__json_add(o, "status", cJSON_CreateString(mlpv_cert_status_name(r->status)));
    ok = ok && mlpv__json_add(o, "message", cJSON_CreateString(r->message));
    ok = ok && mlpv__json_add(o, "margin", mlpv__json_num(r->margin)) && mlpv__json_add(o, "check", mlpv__json_num(r->check));
    ok = ok && mlpv__json_add(o, "rate", mlpv__json_vector(r->rate, 2));
    if (r->kind == MLPV_CERT_L2GAIN) ok = ok && mlpv__json_add(o, "gamma", mlpv__json_num(certified ? r->gamma : NAN));
    if (r->kind != MLPV_CERT_CQLF && r->knots) ok = ok && mlpv__json_add(o, "knots", mlpv__json_vector(r->knots, r->nknots));
    if (!certified || !r->P) {
        ok = ok && mlpv__json_add(o, "P", cJSON_CreateNull());
    } else if (r->kind == MLPV_CERT_CQLF) {
        ok = ok && mlpv__json_add(o, "P", mlpv__json_matrix(&r->P[0]));
    } else {
        ok = ok && mlpv__json_add(o, "P", mlpv__json_matrices(r->P, r->nknots));
    }
    ok = ok && mlpv__json_add(o, "sdp", mlpv__json_sdp(r->sdp_vars, r->sdp_blocks, r->sdp_size,
                                                       r->csdp_code, r->sdp_seconds));
    ok = ok && mlpv__json_add(o, "seconds", mlpv__json_num(r->seconds));
    if (!ok) cJSON_Delete(o);
    return ok ? o : NULL;
}

static mlpv_status to_json(const mlpv_cert_grid *g, const mlpv_cert_result *cqlf,
                              const mlpv_cert_result *pdlf, const mlpv_cert_result *l2gain,
                              cJSON **json, mlpv_error *err)
{
    if (json) *json = NULL;
    if (!g || !json || !g->theta || !g->xname) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    const mlpv_cert_result *res[3] = {cqlf, pdlf, l2gain};
    for (int i = 0; i < 3; i++)
        if (res[i] && res[i]->nx && res[i]->nx != g->nx)
            return MLPV_FAIL(err, MLPV_EINVAL, "%s has %d states, the grid %d",
                             mlpv_cert_kind_name(res[i]->kind), res[i]->nx, g->nx);
    cJSON *o = cJSON_CreateObject(), *names = cJSON_CreateArray();
    int ok = o && names;
    for (int i = 0; i < 3 && ok; i++)
        if (res[i]) ok = mlpv__json_add(o, mlpv_cert_kind_name((mlpv_cert_kind)i), result(res[i]));
    ok = ok && mlpv__json_add(o, "modes", cJSON_CreateNumber(g->modes));
    for (int i = 0; ok && i < g->nx; i++) {
        cJSON *s = cJSON_CreateString(g->xname[i]);
        ok = s && cJSON_AddItemToArray(names, s);
        if (!ok) cJSON_Delete(s);
    }
    if (ok) {
        ok = mlpv__json_add(o, "states", names);
        names = NULL;
    }
    ok = ok && mlpv__json_add(o, "grid", mlpv__json_vector(g->theta, g->ngrid));
    cJSON_Delete(names);
    if (!ok) {
        cJSON_Delete(o);
        return MLPV_FAIL(err, MLPV_ENOMEM, "certificate JSON");
    }
    *json = o;
    return MLPV_OK;
}

mlpv_status mlpv_cert_json_text(const mlpv_cert_grid *g, const mlpv_cert_result *cqlf,
                                const mlpv_cert_result *pdlf, const mlpv_cert_result *l2gain,
                                char **text, mlpv_error *err)
{
    if (!text) return MLPV_FAIL(err, MLPV_EINVAL, "text is NULL");
    *text = NULL;
    cJSON *o = NULL;
    mlpv_status s = to_json(g, cqlf, pdlf, l2gain, &o, err);
    if (s) return s;
    char *t = cJSON_Print(o);
    cJSON_Delete(o);
    size_t n = t ? strlen(t) : 0;
    *text = t ? malloc(n + 2) : NULL; /* ours, not cJSON's allocator: the caller frees it */
    if (*text) memcpy(*text, t, n), (*text)[n] = '\n', (*text)[n + 1] = '\0';
    cJSON_free(t);
    return *text ? MLPV_OK : MLPV_FAIL(err, MLPV_ENOMEM, "certificate JSON text");
}

mlpv_status mlpv_cert_write_json(const char *dir, const char *name, const mlpv_cert_grid *g,
                                 const mlpv_cert_result *cqlf, const mlpv_cert_result *pdlf,
                                 const mlpv_cert_result *l2gain, mlpv_error *err)
{
    char *text = NULL;
    mlpv_status s = mlpv_cert_json_text(g, cqlf, pdlf, l2gain, &text, err);
    if (!s) s = mlpv_report_write_text(dir, name, text, err);
    free(text);
    return s;
}
