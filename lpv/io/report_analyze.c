/* analyze.csv, eig.csv and analyze.json (SPEC "Output files"). */
#include "mlpv/report_analyze.h"

#include "mlpv/report.h"
#include "afile.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* %.10g, with inf / -inf / nan spelled the same on every C library. */
static void put(FILE *f, const char *sep, double x)
{
    if (isnan(x))
        fprintf(f, "%snan", sep);
    else if (isinf(x))
        fprintf(f, "%s%s", sep, x > 0 ? "inf" : "-inf");
    else
        fprintf(f, "%s%.10g", sep, x);
}

static void put_point(FILE *f, const mlpv_analysis *r, int k)
{
    put(f, "", r->position[k]);
    if (r->nspeeds > 0) put(f, ",", r->speed[k]);
}

mlpv_status mlpv_report_analyze_csv(const char *dir, const mlpv_analysis *r, mlpv_error *err)
{
    if (!dir || !r) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    mlpv__afile a;
    mlpv_status s = mlpv__afile_open(&a, dir, "analyze.csv", err);
    if (s) return s;
    FILE *f = a.f;
    fprintf(f, "position,%stime,abscissa,min_damping,h2,hinf,hinf_freq,lyap\n",
            r->nspeeds > 0 ? "speed," : "");
    for (int k = 0; k < r->npoints; k++) {
        put_point(f, r, k);
        put(f, ",", r->time[k]);
        put(f, ",", r->abscissa[k]);
        put(f, ",", r->min_damping[k]);
        put(f, ",", r->h2[k]);
        put(f, ",", r->hinf[k]);
        put(f, ",", r->hinf_freq[k]);
        put(f, ",", r->lyap[k] < 0 ? NAN : (double)r->lyap[k]);
        fputc('\n', f);
    }
    return mlpv__afile_commit(&a, err);
}

mlpv_status mlpv_report_eig_csv(const char *dir, const mlpv_analysis *r, mlpv_error *err)
{
    if (!dir || !r) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    mlpv__afile a;
    mlpv_status s = mlpv__afile_open(&a, dir, "eig.csv", err);
    if (s) return s;
    FILE *f = a.f;
    fprintf(f, "position,%sre,im,branch\n", r->nspeeds > 0 ? "speed," : "");
    for (int k = 0; k < r->npoints; k++)
        for (int b = 0; b < r->nx; b++) {
            put_point(f, r, k);
            put(f, ",", r->eig_re[(size_t)k * r->nx + b]);
            put(f, ",", r->eig_im[(size_t)k * r->nx + b]);
            fprintf(f, ",%d\n", b + 1);
        }
    return mlpv__afile_commit(&a, err);
}

/* cJSON writes non-finite numbers as null: keep them visible as strings ("inf"). */
static cJSON *num(double x)
{
    if (isfinite(x)) return cJSON_CreateNumber(x);
    return cJSON_CreateString(isnan(x) ? "nan" : (x > 0 ? "inf" : "-inf"));
}

static int add_num(cJSON *o, const char *key, double x)
{
    cJSON *n = num(x);
    if (n && cJSON_AddItemToObject(o, key, n)) return 1;
    cJSON_Delete(n);
    return 0;
}

static int add_item(cJSON *o, const char *key, cJSON *item)
{
    if (item && cJSON_AddItemToObject(o, key, item)) return 1;
    cJSON_Delete(item);
    return 0;
}

static cJSON *names(const char *const *v, int n)
{
    return v && n > 0 ? cJSON_CreateStringArray(v, n) : cJSON_CreateArray();
}

static cJSON *name_table(char (*v)[MLPV_NAME_LEN], int n)
{
    cJSON *a = cJSON_CreateArray();
    for (int i = 0; a && i < n; i++)
        if (!cJSON_AddItemToArray(a, cJSON_CreateString(v[i]))) return cJSON_Delete(a), NULL;
    return a;
}

/* {"value": v[k], "position": ..., "speed": ..., "time": ...} for point k (k < 0: null). */
static cJSON *where(const mlpv_analysis *r, const double *v, int k, const char *extra,
                    const double *ev)
{
    if (k < 0) return cJSON_CreateNull();
    cJSON *o = cJSON_CreateObject();
    int ok = o && add_num(o, "value", v[k]) && add_num(o, "position", r->position[k]) &&
             add_num(o, "time", r->time[k]);
    if (ok && r->nspeeds > 0) ok = add_num(o, "speed", r->speed[k]);
    if (ok && extra) ok = add_num(o, extra, ev[k]);
    if (!ok) cJSON_Delete(o), o = NULL;
    return o;
}

static int argmin(const mlpv_analysis *r, const double *v)
{
    int b = -1;
    for (int k = 0; k < r->npoints; k++)
        if (!isnan(v[k]) && (b < 0 || v[k] < v[b])) b = k;
    return b;
}

static int argmax(const mlpv_analysis *r, const double *v)
{
    int b = -1;
    for (int k = 0; k < r->npoints; k++)
        if (!isnan(v[k]) && (b < 0 || v[k] > v[b])) b = k;
    return b;
}

static const char REALIZATION[] =
    "Frozen-parameter results at fixed contact positions zeta, with the speeds zetadot kept in "
    "the contact-velocity term u' = Gamma' q' + diag(zetadot) Gamma'' q + r' (Eqs. 19-20). State "
    "x = [q; q'; vehicle states] with mass-normalised modes and the vehicles' spring deflections "
    "and mass velocities (SPEC 'The realization'). A time-varying change of coordinates changes "
    "frozen eigenvalues and norms, so these results hold for this realization; frozen stability "
    "at every point does not by itself prove stability of the time-varying system.";

mlpv_status mlpv_report_analyze_json(const char *dir, const mlpv_analysis *r,
                                     const mlpv_analyze_info *in, mlpv_error *err)
{
    if (!dir || !r || !in || !in->ch) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    cJSON *root = cJSON_CreateObject(), *grid = cJSON_CreateObject();
    cJSON *chn = cJSON_CreateObject(), *cnt = cJSON_CreateObject();
    char *text = NULL;
    mlpv_status s = MLPV_OK;
    int ok = root && grid && chn && cnt;
    int nsp = r->nspeeds > 0 ? r->nspeeds : 1, stable = 0, marginal = 0, certified = 0;
    for (int k = 0; k < r->npoints; k++)
        stable += r->stable[k] == MLPV_STABLE, marginal += r->stable[k] == MLPV_MARGINAL,
            certified += r->lyap[k] == 1;
    ok = ok && cJSON_AddStringToObject(root, "name", in->name ? in->name : "");
    ok = ok && add_num(grid, "from", r->position[0]) &&
         add_num(grid, "to", r->position[(size_t)(r->npos - 1) * nsp]) &&
         cJSON_AddNumberToObject(grid, "count", r->npos);
    if (ok && r->nspeeds > 0) {
        cJSON *sp = cJSON_CreateArray();
        for (int i = 0; sp && i < r->nspeeds; i++)
            cJSON_AddItemToArray(sp, num(r->speed[i]));
        ok = add_item(grid, "speeds", sp);
    } else if (ok) {
        ok = add_item(grid, "speeds", cJSON_CreateNull());
    }
    if (ok && (ok = cJSON_AddItemToObject(root, "grid", grid))) grid = NULL;
    ok = ok && add_item(chn, "inputs", names(in->inputs, in->ninputs)) &&
         add_item(chn, "outputs", names(in->outputs, in->noutputs)) &&
         add_item(chn, "input_columns", name_table(in->ch->uname, in->ch->nu)) &&
         add_item(chn, "output_rows", name_table(in->ch->yname, in->ch->ny));
    if (ok && (ok = cJSON_AddItemToObject(root, "channels", chn))) chn = NULL;
    ok = ok && cJSON_AddNumberToObject(root, "states", r->nx) &&
         cJSON_AddNumberToObject(root, "points", r->npoints);
    ok = ok && add_item(root, "worst_abscissa",
                        where(r, r->abscissa, mlpv_analysis_worst_abscissa(r), NULL, NULL));
    ok = ok && add_item(root, "min_damping",
                        where(r, r->min_damping, argmin(r, r->min_damping), NULL, NULL));
    ok = ok && add_item(root, "max_h2", where(r, r->h2, argmax(r, r->h2), NULL, NULL));
    ok = ok && add_item(root, "max_hinf",
                        where(r, r->hinf, mlpv_analysis_max_hinf(r), "frequency", r->hinf_freq));
    ok = ok && cJSON_AddNumberToObject(cnt, "stable", stable) &&
         cJSON_AddNumberToObject(cnt, "unstable", r->npoints - stable) &&
         cJSON_AddNumberToObject(cnt, "marginal", marginal) && /* counted in unstable */
         add_num(cnt, "stability_rtol", MLPV_STABILITY_RTOL) &&
         cJSON_AddNumberToObject(cnt, "lyapunov", certified) &&
         cJSON_AddNumberToObject(cnt, "failed", r->nfailed);
    if (ok && (ok = cJSON_AddItemToObject(root, "counts", cnt))) cnt = NULL;
    if (ok && r->nfailed)
        ok = cJSON_AddStringToObject(root, "first_failure", r->first_failure) != 0;
    ok = ok && add_num(root, "hinf_tol", in->hinf_tol) &&
         cJSON_AddNumberToObject(root, "threads", in->threads) &&
         add_num(root, "seconds", r->seconds);
    ok = ok && cJSON_AddStringToObject(root, "realization", REALIZATION);
    if (ok && in->linearization)
        ok = cJSON_AddStringToObject(root, "linearization", in->linearization) != 0;
    text = ok ? cJSON_Print(root) : NULL;
    if (!text) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "analyze.json");
        goto done;
    }
    mlpv__afile a;
    if ((s = mlpv__afile_open(&a, dir, "analyze.json", err))) goto done;
    fputs(text, a.f);
    fputc('\n', a.f);
    s = mlpv__afile_commit(&a, err);
done:
    cJSON_Delete(root), cJSON_Delete(grid), cJSON_Delete(chn), cJSON_Delete(cnt);
    if (text) cJSON_free(text);
    return s;
}
