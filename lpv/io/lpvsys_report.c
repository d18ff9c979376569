/* Result files of a gridded LPV system (mlpv/lpvsys.h): analyze.csv, eig.csv and
 * certificate.json. Parameter names come from a file: in CSV they are quoted (RFC 4180) so a
 * comma or quote in a name cannot shift the columns. */
#include "mlpv/lpvsys.h"
#include "mlpv/report.h"

#include "afile.h"
#include "json_out.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void csv_name(FILE *f, const char *name)
{
    fputc('"', f);
    for (const char *c = name; *c; c++) {
        if (*c == '"') fputc('"', f);
        fputc(*c, f);
    }
    fputc('"', f);
}

static void csv_num(FILE *f, double v)
{
    if (isnan(v)) fputs("nan", f);
    else if (isinf(v)) fputs(v > 0 ? "inf" : "-inf", f);
    else fprintf(f, "%.10g", v);
}

static void params(FILE *f, const mlpv_lpvsys *s, int k)
{
    double rho[MLPV_LPVSYS_MAX_PARAMS];
    mlpv_lpvsys_point(s, k, rho);
    for (int i = 0; i < s->nparams; i++) {
        csv_num(f, rho[i]);
        fputc(',', f);
    }
}

mlpv_status mlpv_lpvsys_write_frozen(const char *dir, const mlpv_lpvsys *s,
                                     const mlpv_lpvsys_frozen_result *r, mlpv_error *err)
{
    if (!dir || !s || !r || r->npoints != s->npoints) return MLPV_FAIL(err, MLPV_EINVAL, "bad arguments");
    mlpv__afile a;
    mlpv_status st = mlpv__afile_open(&a, dir, "analyze.csv", err);
    if (st) return st;
    for (int i = 0; i < s->nparams; i++) csv_name(a.f, s->param[i].name), fputc(',', a.f);
    fputs("abscissa,min_damping,h2,hinf,hinf_freq,lyap\n", a.f);
    for (int k = 0; k < s->npoints; k++) {
        params(a.f, s, k);
        double v[5] = {r->abscissa[k], r->min_damping[k], r->h2[k], r->hinf[k], r->hinf_freq[k]};
        for (int j = 0; j < 5; j++) csv_num(a.f, v[j]), fputc(',', a.f);
        fprintf(a.f, "%d\n", r->lyap[k]);
    }
    if ((st = mlpv__afile_commit(&a, err))) return st;
    if ((st = mlpv__afile_open(&a, dir, "eig.csv", err))) return st;
    for (int i = 0; i < s->nparams; i++) csv_name(a.f, s->param[i].name), fputc(',', a.f);
    fputs("re,im\n", a.f);
    for (int k = 0; k < s->npoints; k++)
        for (int j = 0; j < r->nx; j++) {
            params(a.f, s, k);
            csv_num(a.f, r->re[(size_t)k * r->nx + j]), fputc(',', a.f);
            csv_num(a.f, r->im[(size_t)k * r->nx + j]), fputc('\n', a.f);
        }
    return mlpv__afile_commit(&a, err);
}

cJSON *mlpv__json_strings(char (*names)[MLPV_NAME_LEN], int n)
{
    cJSON *a = cJSON_CreateArray();
    for (int i = 0; a && i < n; i++)
        if (!cJSON_AddItemToArray(a, cJSON_CreateString(names[i]))) {
            cJSON_Delete(a);
            return NULL;
        }
    return a;
}

cJSON *mlpv__json_lpvsys_parameters(const mlpv_lpvsys *s)
{
    cJSON *ps = cJSON_CreateArray();
    for (int i = 0; ps && i < s->nparams; i++) {
        cJSON *p = cJSON_CreateObject();
        if (!p || !cJSON_AddItemToArray(ps, p)) {
            cJSON_Delete(p), cJSON_Delete(ps);
            return NULL;
        }
        if (!mlpv__json_add(p, "name", cJSON_CreateString(s->param[i].name)) ||
            !mlpv__json_add(p, "values", mlpv__json_vector(s->param[i].values, s->param[i].count)) ||
            !mlpv__json_add(p, "rate", mlpv__json_vector(s->param[i].rate, 2))) {
            cJSON_Delete(ps);
            return NULL;
        }
    }
    return ps;
}

static cJSON *result(const mlpv_lpvsys *s, const mlpv_lpvnorm_result *r)
{
    cJSON *o = cJSON_CreateObject();
    int certified = r->status == MLPV_CERT_CERTIFIED, ok = o != NULL;
    ok = ok && mlpv__json_add(o, "status", cJSON_CreateString(mlpv_cert_status_name(r->status)));
    ok = ok && mlpv__json_add(o, "message", cJSON_CreateString(r->message));
    if (r->kind == MLPV_LPVNORM_L2) ok = ok && mlpv__json_add(o, "gamma", mlpv__json_num(certified ? r->gamma : NAN));
    ok = ok && mlpv__json_add(o, "sdp_objective", mlpv__json_num(r->sdp_objective));
    ok = ok && mlpv__json_add(o, "check", mlpv__json_num(r->check));
    ok = ok && mlpv__json_add(o, "dense_check", mlpv__json_num(r->dense_check));
    ok = ok && mlpv__json_add(o, "dense_points", cJSON_CreateNumber(r->dense_points));
    if (ok && isfinite(r->dense_check))
        ok = mlpv__json_add(o, "dense_worst_at", mlpv__json_vector(r->dense_worst_rho, s->nparams));
    ok = ok && mlpv__json_add(o, "lmis", cJSON_CreateNumber(r->nlmis));
    if (ok && r->bname) ok = mlpv__json_add(o, "basis", mlpv__json_strings(r->bname, r->nbasis));
    ok = ok && mlpv__json_add(o, "P", !certified || !r->P ? cJSON_CreateNull()
                                                           : mlpv__json_matrices(r->P, r->nbasis));
    ok = ok && mlpv__json_add(o, "sdp", mlpv__json_sdp(r->sdp_vars, r->sdp_blocks, r->sdp_size,
                                                       r->csdp_code, r->sdp_seconds));
    ok = ok && mlpv__json_add(o, "seconds", mlpv__json_num(r->seconds));
    if (!ok) cJSON_Delete(o);
    return ok ? o : NULL;
}

mlpv_status mlpv_lpvnorm_write_json(const char *dir, const char *name, const mlpv_lpvsys *s,
                                    const mlpv_lpvnorm_result *cqlf, const mlpv_lpvnorm_result *pdlf,
                                    const mlpv_lpvnorm_result *l2gain, mlpv_error *err)
{
    if (!dir || !s) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    cJSON *o = cJSON_CreateObject();
    int ok = o && mlpv__json_add(o, "source", cJSON_CreateString(name ? name : ""));
    ok = ok && mlpv__json_add(o, "parameters", mlpv__json_lpvsys_parameters(s));
    ok = ok && mlpv__json_add(o, "states", mlpv__json_strings(s->xname, s->nx));
    const mlpv_lpvnorm_result *res[3] = {cqlf, pdlf, l2gain};
    const char *key[3] = {"cqlf", "pdlf", "l2gain"};
    for (int i = 0; i < 3 && ok; i++)
        if (res[i]) ok = mlpv__json_add(o, key[i], result(s, res[i]));
    if (!ok) cJSON_Delete(o), o = NULL;
    return mlpv__json_write(dir, "certificate.json", o, err);
}
