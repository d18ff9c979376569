/* Result files written atomically (temporary file, then rename) and simulate.json (its
 * summary: sim_summary.c; simulate.csv: simulate_csv.c). */
#include "mlpv/report.h"
#include "afile.h"
#include "util.h"

#include "mlpv/continuum.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

mlpv_status mlpv_report_mkdir(const char *dir, mlpv_error *err)
{
    if (!dir || !dir[0]) return MLPV_FAIL(err, MLPV_EINVAL, "directory name is empty");
    char buf[1024];
    if (strlen(dir) >= sizeof buf) return MLPV_FAIL(err, MLPV_EINVAL, "directory name is too long");
    strcpy(buf, dir);
    for (char *p = buf + 1;; p++) {
        if (*p != '/' && *p != '\0') continue;
        char save = *p;
        *p = '\0';
        struct stat st;
        if (stat(buf, &st) == 0) {
            if (!S_ISDIR(st.st_mode))
                return MLPV_FAIL(err, MLPV_EIO, "%s: exists and is not a directory", buf);
        } else if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
            return MLPV_FAIL(err, MLPV_EIO, "cannot create directory %s: %s", buf, strerror(errno));
        }
        *p = save;
        if (save == '\0') break;
        while (p[1] == '/')
            p++;
        if (p[1] == '\0') break;
    }
    return MLPV_OK;
}

mlpv_status mlpv__afile_open(mlpv__afile *a, const char *dir, const char *name, mlpv_error *err)
{
    if (!a || !dir || !name || !name[0] || strchr(name, '/'))
        return MLPV_FAIL(err, MLPV_EINVAL, "bad output file name");
    memset(a, 0, sizeof *a);
    a->slot = -1;
    int n1 = snprintf(a->final, sizeof a->final, "%s/%s", dir, name);
    int n2 = snprintf(a->tmp, sizeof a->tmp, "%s/.%s.tmp.XXXXXX", dir, name);
    if (n1 < 0 || n2 < 0 || (size_t)n1 >= sizeof a->final || (size_t)n2 >= sizeof a->tmp)
        return MLPV_FAIL(err, MLPV_EINVAL, "output path is too long");
    a->slot = -1;
    int fd = mkstemp(a->tmp);
    if (fd < 0) {
        mlpv_status s = MLPV_FAIL(err, MLPV_EIO, "cannot create %s: %s", a->final, strerror(errno));
        a->tmp[0] = '\0';
        return s;
    }
    a->slot = mlpv__tmp_register(a->tmp);
    (void)fchmod(fd, 0644); /* mkstemp makes 0600; results are meant to be shared */
    a->f = fdopen(fd, "w");
    if (!a->f) {
        mlpv_status s = MLPV_FAIL(err, MLPV_EIO, "cannot open %s: %s", a->tmp, strerror(errno));
        close(fd);
        unlink(a->tmp);
        mlpv__tmp_release(a->slot);
        a->tmp[0] = '\0', a->slot = -1;
        return s;
    }
    return MLPV_OK;
}

void mlpv__afile_abort(mlpv__afile *a)
{
    if (!a) return;
    if (a->f) fclose(a->f);
    a->f = NULL;
    if (a->tmp[0]) unlink(a->tmp);
    if (a->tmp[0]) mlpv__tmp_release(a->slot);
    a->tmp[0] = '\0', a->slot = -1;
}

mlpv_status mlpv__afile_commit(mlpv__afile *a, mlpv_error *err)
{
    if (!a || !a->f) return MLPV_FAIL(err, MLPV_EINVAL, "file is not open");
    int bad = ferror(a->f) || fflush(a->f) != 0;
    int e = errno;
    if (fclose(a->f) != 0 && !bad) bad = 1, e = errno;
    a->f = NULL;
    if (bad) {
        mlpv_status s = MLPV_FAIL(err, MLPV_EIO, "cannot write %s: %s", a->final, strerror(e));
        mlpv__afile_abort(a);
        return s;
    }
    mlpv__tmp_stage_note(a->final); /* before the rename: a signal in between finds it */
    if (rename(a->tmp, a->final) != 0) {
        mlpv_status s =
            MLPV_FAIL(err, MLPV_EIO, "cannot rename onto %s: %s", a->final, strerror(errno));
        mlpv__afile_abort(a);
        return s;
    }
    mlpv__tmp_release(a->slot);
    a->tmp[0] = '\0', a->slot = -1;
    return MLPV_OK;
}

mlpv_status mlpv_report_write_text(const char *dir, const char *name, const char *text,
                                   mlpv_error *err)
{
    mlpv__afile a;
    mlpv_status s = mlpv__afile_open(&a, dir, name, err);
    if (s) return s;
    fputs(text ? text : "", a.f);
    return mlpv__afile_commit(&a, err);
}

void mlpv__report_point_label(char *buf, size_t size, const char *prefix, double x)
{
    snprintf(buf, size, "%s@%g", prefix, x);
}

/* cJSON writes non-finite numbers as null: keep them visible as strings ("inf"). Finite
 * ones in their shortest exact form: cJSON's own %.15g passes a number that reads back one
 * unit in the last place off. */
static cJSON *num(double x)
{
    char buf[40];
    if (isfinite(x)) return cJSON_CreateRaw(mlpv__fmt_double(buf, sizeof buf, x));
    return cJSON_CreateString(isnan(x) ? "nan" : (x > 0 ? "inf" : "-inf"));
}

static int add_num(cJSON *obj, const char *key, double x)
{
    cJSON *n = num(x);
    return n && cJSON_AddItemToObject(obj, key, n);
}

static cJSON *per_point(const char *prefix, const double *pts, const double *v, int n)
{
    cJSON *o = cJSON_CreateObject();
    char lab[64];
    for (int i = 0; o && i < n; i++) {
        mlpv__report_point_label(lab, sizeof lab, prefix, pts[i]);
        if (!add_num(o, lab, v[i])) return cJSON_Delete(o), NULL;
    }
    return o;
}

static cJSON *per_contact(const char *prefix, const double *v, int n)
{
    cJSON *o = cJSON_CreateObject();
    char lab[32];
    for (int j = 0; o && j < n; j++) {
        snprintf(lab, sizeof lab, "%s%d", prefix, j + 1);
        if (!add_num(o, lab, v[j])) return cJSON_Delete(o), NULL;
    }
    return o;
}

static int add_obj(cJSON *root, const char *key, cJSON *o)
{
    return o && cJSON_AddItemToObject(root, key, o);
}

static cJSON *num_array(const double *v, int n)
{
    cJSON *a = cJSON_CreateArray();
    for (int i = 0; a && i < n; i++) {
        cJSON *x = num(v[i]);
        if (!x || !cJSON_AddItemToArray(a, x)) {
            cJSON_Delete(x);
            return cJSON_Delete(a), NULL;
        }
    }
    return a;
}

/* The railway outputs of simulate.json (report.h, docs/rail.md): the deck acceleration
 * per point and its largest, the envelope along the span, the modes against the
 * EN 1991-2 cut-off, the body accelerations. 1 on success. */
static int add_rail(cJSON *root, const mlpv_plant *p, const mlpv_sim_result *res,
                    const mlpv_sim_summary *sum)
{
    int np = res->npoints, N = p->cont->nmodes;
    int ok = add_obj(root, "max_abs_a", per_point("a", res->points, sum->max_abs_a, np));
    cJSON *deck = ok ? cJSON_CreateObject() : NULL;
    ok = ok && add_obj(root, "max_abs_a_deck", deck) && add_num(deck, "x", sum->x_max_a_deck) &&
         add_num(deck, "t", sum->t_max_a_deck) &&
         add_num(deck, "value", np ? sum->max_a_deck : NAN);
    cJSON *env = ok ? cJSON_CreateObject() : NULL;
    ok = ok && add_obj(root, "envelope", env) && add_obj(env, "x", num_array(res->points, np)) &&
         add_obj(env, "max_w", num_array(sum->max_w, np)) &&
         add_obj(env, "min_w", num_array(sum->min_w, np)) &&
         add_obj(env, "max_abs_a", num_array(sum->max_abs_a, np));
    const mlpv_en1991_modes *md = &sum->modes;
    cJSON *mo = ok ? cJSON_CreateObject() : NULL;
    ok = ok && add_obj(root, "modes", mo) && cJSON_AddNumberToObject(mo, "kept", md->kept) &&
         add_num(mo, "first_frequency", md->n0) && add_num(mo, "third_frequency", md->n3) &&
         add_num(mo, "highest_frequency", md->highest) && add_num(mo, "code_cutoff", md->cutoff) &&
         cJSON_AddBoolToObject(mo, "enough", md->enough);
    double *f = ok ? malloc(2 * sizeof(double) * (size_t)(N ? N : 1)) : NULL;
    ok = ok && f;
    if (ok) {
        for (int n = 0; n < N; n++) mlpv_continuum_mode(p->cont, n, &f[n], &f[N + n]);
        ok = add_obj(mo, "frequencies", num_array(f, N)) &&
             add_obj(mo, "damping_ratios", num_array(f + N, N));
    }
    free(f);
    cJSON *ba = ok ? cJSON_CreateObject() : NULL, *bd = NULL;
    ok = ok && add_obj(root, "max_body_acceleration", ba);
    bd = ok ? cJSON_CreateObject() : NULL;
    ok = ok && add_obj(root, "max_body_acceleration_detail", bd);
    for (int v = 0; ok && v < sum->nveh; v++) {
        if (sum->body_state[v] < 0) continue;
        char key[32];
        snprintf(key, sizeof key, "vehicle%d", v + 1);
        cJSON *d = cJSON_CreateObject();
        ok = add_num(ba, key, sum->max_body_acc[v]) && add_obj(bd, key, d) &&
             add_num(d, "t", sum->t_max_body_acc[v]) &&
             cJSON_AddStringToObject(d, "state", p->veh[v].state_name[sum->body_state[v]]);
    }
    return ok;
}

mlpv_status mlpv_report_simulate_json(const char *dir, const char *name, const mlpv_plant *p,
                                      const mlpv_sim_result *res, const mlpv_sim_summary *sum,
                                      mlpv_error *err)
{
    if (!dir || !p || !res || !sum) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    mlpv_status s = MLPV_OK;
    char *text = NULL;
    cJSON *root = cJSON_CreateObject(), *daf = cJSON_CreateObject(), *st = cJSON_CreateObject();
    int np = res->npoints, m = sum->ncontacts, ok = root && daf && st;
    const mlpv_sim_stats *ss = &res->stats;
    ok = ok && cJSON_AddStringToObject(root, "name", name ? name : "");
    cJSON *wa = ok ? cJSON_AddArrayToObject(root, "warnings") : NULL;
    ok = ok && wa;
    for (int k = 0; ok && k < sum->nwarnings; k++) {
        cJSON *w = cJSON_CreateString(sum->warnings[k]);
        ok = w && cJSON_AddItemToArray(wa, w);
    }
    ok = ok && add_num(root, "duration", res->t[res->nt - 1]) &&
         cJSON_AddNumberToObject(root, "rows", res->nt);
    ok = ok && add_obj(root, "max_w", per_point("w", res->points, sum->max_w, np));
    ok = ok && add_obj(root, "min_w", per_point("w", res->points, sum->min_w, np));
    ok = ok && add_obj(root, "max_W", per_contact("W", sum->max_W, m));
    ok = ok && add_obj(root, "min_W", per_contact("W", sum->min_W, m));
    ok = ok && add_obj(root, "max_dynamic_force", per_contact("W", sum->max_dynamic_force, m));
    ok = ok && add_obj(root, "static_force", per_contact("W", sum->static_force, m));
    if (sum->nactuators)
        ok = ok && add_obj(root, "max_actuator_force",
                           per_contact("actuator", sum->max_actuator_force, sum->nactuators));
    ok = ok && add_num(root, "DAF", sum->DAF);
    ok = ok && add_num(daf, "midspan", sum->mid) && add_num(daf, "max_w", sum->max_w_mid) &&
         add_num(daf, "t_max_w", sum->t_max_w_mid) &&
         add_num(daf, "max_w_static", sum->max_w_static_mid) &&
         add_num(daf, "t_max_w_static", sum->t_max_static);
    if (ok && (ok = cJSON_AddItemToObject(root, "DAF_detail", daf))) daf = NULL;
    ok = ok && add_rail(root, p, res, sum);
    static const char *const METHOD[] = {"auto", "adams", "bdf", "modal", "sdirk"};
    ok = ok && cJSON_AddStringToObject(st, "method",
                                       METHOD[ss->method >= 0 && ss->method <= 4 ? ss->method : 0]) &&
         cJSON_AddNumberToObject(st, "steps", (double)ss->steps) &&
         cJSON_AddNumberToObject(st, "rhs_evals", (double)ss->rhs_evals) &&
         cJSON_AddNumberToObject(st, "jac_evals", (double)ss->jac_evals) &&
         cJSON_AddNumberToObject(st, "lin_setups", (double)ss->lin_setups) &&
         cJSON_AddNumberToObject(st, "err_test_fails", (double)ss->err_test_fails) &&
         cJSON_AddNumberToObject(st, "conv_fails", (double)ss->conv_fails) &&
         cJSON_AddNumberToObject(st, "events", (double)ss->events) &&
         cJSON_AddNumberToObject(st, "liftoffs", (double)ss->liftoffs) &&
         cJSON_AddNumberToObject(st, "touchdowns", (double)ss->touchdowns) &&
         add_num(st, "cpu_seconds", ss->cpu_seconds);
    if (ok && (ok = cJSON_AddItemToObject(root, "solver", st))) st = NULL;
    text = ok ? cJSON_Print(root) : NULL;
    if (!text) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "simulate.json");
        goto done;
    }
    mlpv__afile a;
    if ((s = mlpv__afile_open(&a, dir, "simulate.json", err))) goto done;
    fputs(text, a.f);
    fputc('\n', a.f);
    s = mlpv__afile_commit(&a, err);
done:
    cJSON_Delete(root), cJSON_Delete(daf), cJSON_Delete(st);
    if (text) cJSON_free(text);
    return s;
}
