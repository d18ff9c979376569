/* The EN 1991-2 check of a rail section from its sweep's rows: rail.csv (a row per train
 * and speed) and rail.json (the governing train and speed, the limits with margins, each
 * train's worst case and resonance speeds, the envelope along the span at the governing
 * case). */
#include "rail_io.h"

#include "afile.h"
#include "util.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The metric column named prefix + the point's label ("max_abs_a@7.5"), -1 if none. */
static int metric_column(const mlpv_sweep *sw, const char *prefix, double x)
{
    char name[64];
    mlpv__report_point_label(name, sizeof name, prefix, x);
    for (int m = 0; m < mlpv_sweep_nmetrics(sw); m++)
        if (!strcmp(mlpv_sweep_metric_name(sw, m), name)) return m;
    return -1;
}

static int train_of(const mlpv_scenario_rail *rail, const char *json_name)
{
    size_t n = strlen(json_name);
    if (n < 2) return -1;
    for (int i = 0; i < rail->ntrains; i++) /* json_name is "\"NAME\"" */
        if (strlen(rail->trains[i].name) == n - 2 && !strncmp(rail->trains[i].name, json_name + 1, n - 2))
            return i;
    return -1;
}

/* On the grid from, from + step, ..., or `to`: not a speed the refinement added. */
static int on_grid(const mlpv_scenario_rail *rail, double v)
{
    double i = (v - rail->from_kmh) / rail->step_kmh;
    return fabs(i - nearbyint(i)) < 1e-6 || fabs(v - rail->to_kmh) < 1e-6 * rail->step_kmh;
}

void mlpv__rail_summary_clear(mlpv__rail_summary *r)
{
    if (!r) return;
    free(r->train), free(r->speed_kmh), free(r->refined), free(r->max_a), free(r->x_a);
    free(r->max_w), free(r->x_w), free(r->daf), free(r->col_a), free(r->col_max_w);
    free(r->col_min_w);
    memset(r, 0, sizeof *r);
}

mlpv_status mlpv__rail_summary_init(mlpv__rail_summary *r, const mlpv__sweep_table *t,
                                    mlpv_error *err)
{
    memset(r, 0, sizeof *r);
    const mlpv_sweep *sw = t->sw;
    r->t = t;
    r->sc = mlpv_sweep_scenario(sw);
    r->rail = &r->sc->rail;
    if (!r->rail->present || t->nvalues != 2)
        return MLPV_FAIL(err, MLPV_EINVAL, "not the sweep of a rail section");
    long n = r->ncases = t->ncases;
    int np = r->npoints = r->sc->npoints;
    size_t nd = (size_t)n * sizeof(double);
    r->train = malloc((size_t)n * sizeof *r->train);
    r->speed_kmh = malloc(nd), r->refined = malloc((size_t)n), r->max_a = malloc(nd);
    r->x_a = malloc(nd), r->max_w = malloc(nd), r->x_w = malloc(nd), r->daf = malloc(nd);
    r->col_a = malloc((size_t)np * sizeof(int)), r->col_max_w = malloc((size_t)np * sizeof(int));
    r->col_min_w = malloc((size_t)np * sizeof(int));
    if (!r->train || !r->speed_kmh || !r->refined || !r->max_a || !r->x_a || !r->max_w ||
        !r->x_w || !r->daf || !r->col_a || !r->col_max_w || !r->col_min_w) {
        mlpv__rail_summary_clear(r);
        return MLPV_FAIL(err, MLPV_ENOMEM, "rail summary of %ld cases", n);
    }
    for (int i = 0; i < np; i++) {
        double x = r->sc->points[i];
        r->col_a[i] = metric_column(sw, "max_abs_a", x);
        r->col_max_w[i] = metric_column(sw, "max_w", x);
        r->col_min_w[i] = metric_column(sw, "min_w", x);
        if (r->col_a[i] < 0 || r->col_max_w[i] < 0 || r->col_min_w[i] < 0) {
            mlpv__rail_summary_clear(r);
            return MLPV_FAIL(err, MLPV_EINVAL, "the sweep has no metrics at point %g", x);
        }
    }
    int col_daf = -1;
    for (int m = 0; m < t->nmetrics; m++)
        if (!strcmp(mlpv_sweep_metric_name(sw, m), "DAF")) col_daf = m;
    for (int i = 0; i < MLPV_RAIL_MAX_TRAINS; i++) r->worst[i] = -1;
    r->governing = r->worst_w = r->worst_daf = -1;
    for (long k = 0; k < n; k++) {
        char text[2][MLPV_SWEEP_VALUE_SIZE];
        mlpv_status s = mlpv_sweep_case_values(sw, k, text, NULL, err);
        if (s || (r->train[k] = train_of(r->rail, text[0])) < 0) {
            mlpv__rail_summary_clear(r);
            return s ? s : MLPV_FAIL(err, MLPV_EINVAL, "case %ld: no train %s", k, text[0]);
        }
        r->speed_kmh[k] = t->value[k * t->nvalues + 1] * 3.6;
        r->refined[k] = !on_grid(r->rail, r->speed_kmh[k]);
        const double *m = t->metric + k * t->nmetrics;
        r->max_a[k] = r->x_a[k] = r->max_w[k] = r->x_w[k] = r->daf[k] = NAN;
        if (!t->have[k] || !t->ok[k]) continue;
        for (int i = 0; i < np; i++) {
            double a = m[r->col_a[i]], w = m[r->col_max_w[i]];
            if (!(a <= r->max_a[k])) r->max_a[k] = a, r->x_a[k] = r->sc->points[i];
            if (!(w <= r->max_w[k])) r->max_w[k] = w, r->x_w[k] = r->sc->points[i];
        }
        r->daf[k] = col_daf >= 0 ? m[col_daf] : NAN;
        long *wt = &r->worst[r->train[k]];
        if (*wt < 0 || r->max_a[k] > r->max_a[*wt]) *wt = k;
        if (r->governing < 0 || r->max_a[k] > r->max_a[r->governing]) r->governing = k;
        if (r->worst_w < 0 || r->max_w[k] > r->max_w[r->worst_w]) r->worst_w = k;
        if (isfinite(r->daf[k]) && (r->worst_daf < 0 || r->daf[k] > r->daf[r->worst_daf]))
            r->worst_daf = k;
    }
    return MLPV_OK;
}

int mlpv__rail_limits(const mlpv__rail_summary *r, mlpv__rail_limit *out)
{
    int n = 0;
    long g = r->governing;
    out[n++] = (mlpv__rail_limit){"deck_acceleration", "m/s^2", r->rail->limit_acceleration,
                                  g >= 0 ? r->max_a[g] : NAN, g};
    if (r->rail->limit_deflection > 0)
        out[n++] = (mlpv__rail_limit){"deflection", "m", r->rail->limit_deflection,
                                      r->worst_w >= 0 ? r->max_w[r->worst_w] : NAN, r->worst_w};
    if (r->rail->limit_dynamic_factor > 0)
        out[n++] = (mlpv__rail_limit){"dynamic_factor", "", r->rail->limit_dynamic_factor,
                                      r->worst_daf >= 0 ? r->daf[r->worst_daf] : NAN, r->worst_daf};
    return n;
}

static const char *fmt(char *buf, double x)
{
    if (isfinite(x)) return mlpv__fmt_double(buf, 40, x);
    return isnan(x) ? "nan" : x > 0 ? "inf" : "-inf";
}

mlpv_status mlpv__rail_write_csv(const char *dir, const mlpv__rail_summary *r, mlpv_error *err)
{
    mlpv__afile a;
    mlpv_status s = mlpv__afile_open(&a, dir, "rail.csv", err);
    if (s) return s;
    fprintf(a.f, "train,speed_kmh,speed,refined,max_abs_a,x_max_abs_a,max_w,x_max_w,DAF,status\n");
    for (long k = 0; k < r->ncases; k++) {
        char b[7][40];
        const mlpv__sweep_table *t = r->t;
        /* the name holds no comma or quote (scenario_rail.c) */
        fprintf(a.f, "%s,%s,%s,%d,%s,%s,%s,%s,%s,%s\n", r->rail->trains[r->train[k]].name,
                fmt(b[0], r->speed_kmh[k]), fmt(b[1], t->value[k * t->nvalues + 1]),
                r->refined[k], fmt(b[2], r->max_a[k]), fmt(b[3], r->x_a[k]), fmt(b[4], r->max_w[k]),
                fmt(b[5], r->x_w[k]), fmt(b[6], r->daf[k]),
                !t->have[k] ? "missing" : t->ok[k] ? "ok" : "failed");
    }
    return mlpv__afile_commit(&a, err);
}

/* cJSON writes non-finite numbers as null: keep them visible ("nan"), finite ones exact. */
static cJSON *num(double x)
{
    char buf[40];
    if (isfinite(x)) return cJSON_CreateRaw(mlpv__fmt_double(buf, sizeof buf, x));
    return cJSON_CreateString(isnan(x) ? "nan" : (x > 0 ? "inf" : "-inf"));
}

static int add(cJSON *o, const char *key, cJSON *item)
{
    if (!item) return 0;
    if (!cJSON_AddItemToObject(o, key, item)) return cJSON_Delete(item), 0;
    return 1;
}

static int add_num(cJSON *o, const char *key, double x)
{
    return add(o, key, num(x));
}

/* {"train", "speed_kmh", "value", "x"} of case k, or null. */
static cJSON *case_at(const mlpv__rail_summary *r, long k, double value, double x)
{
    if (k < 0) return cJSON_CreateNull();
    cJSON *o = cJSON_CreateObject();
    if (o && add(o, "train", cJSON_CreateString(r->rail->trains[r->train[k]].name)) &&
        add_num(o, "speed_kmh", r->speed_kmh[k]) &&
        add_num(o, "speed", r->t->value[k * r->t->nvalues + 1]) && add_num(o, "value", value) &&
        (isnan(x) || add_num(o, "x", x)))
        return o;
    cJSON_Delete(o);
    return NULL;
}

static cJSON *num_array(const double *v, int n)
{
    cJSON *a = cJSON_CreateArray();
    for (int i = 0; a && i < n; i++) {
        cJSON *e = num(v[i]);
        if (!e || !cJSON_AddItemToArray(a, e)) return cJSON_Delete(e), cJSON_Delete(a), NULL;
    }
    return a;
}

static cJSON *limits_json(const mlpv__rail_summary *r, int complete, int *pass)
{
    mlpv__rail_limit lim[3];
    int n = mlpv__rail_limits(r, lim);
    cJSON *a = cJSON_CreateArray();
    *pass = complete;
    for (int i = 0; a && i < n; i++) {
        cJSON *o = cJSON_CreateObject();
        int ok = lim[i].at >= 0 && lim[i].value <= lim[i].limit;
        if (!ok) *pass = 0;
        double x = lim[i].at < 0                        ? NAN
                   : !strcmp(lim[i].quantity, "deck_acceleration") ? r->x_a[lim[i].at]
                   : !strcmp(lim[i].quantity, "deflection")        ? r->x_w[lim[i].at]
                                                                   : NAN;
        if (!o || !add(o, "quantity", cJSON_CreateString(lim[i].quantity)) ||
            !add(o, "unit", cJSON_CreateString(lim[i].unit)) || !add_num(o, "limit", lim[i].limit) ||
            !add_num(o, "value", lim[i].value) || !add_num(o, "margin", lim[i].limit - lim[i].value) ||
            !add_num(o, "utilisation", lim[i].value / lim[i].limit) ||
            !add(o, "pass", cJSON_CreateBool(ok && complete)) ||
            !add(o, "at", case_at(r, lim[i].at, lim[i].value, x)) || !cJSON_AddItemToArray(a, o)) {
            cJSON_Delete(o), cJSON_Delete(a);
            return NULL;
        }
    }
    return a;
}

/* v = n0 D / i within the speeds: [{"order", "speed_kmh"}]. */
static cJSON *resonances_json(const mlpv_rail_train *tr)
{
    cJSON *a = cJSON_CreateArray();
    for (int j = 0; a && j < tr->nresonances; j++) {
        cJSON *e = cJSON_CreateObject();
        if (!e || !add(e, "order", cJSON_CreateNumber(tr->resonance_order[j])) ||
            !add_num(e, "speed_kmh", tr->resonance_kmh[j]) || !cJSON_AddItemToArray(a, e)) {
            cJSON_Delete(e), cJSON_Delete(a);
            return NULL;
        }
    }
    return a;
}

static cJSON *trains_json(const mlpv__rail_summary *r)
{
    cJSON *a = cJSON_CreateArray();
    for (int i = 0; a && i < r->rail->ntrains; i++) {
        const mlpv_rail_train *tr = &r->rail->trains[i];
        long k = r->worst[i], cases = 0;
        for (long c = 0; c < r->ncases; c++) cases += r->train[c] == i;
        cJSON *o = cJSON_CreateObject();
        if (!o || !add(o, "name", cJSON_CreateString(tr->name)) ||
            !add(o, "hslm", cJSON_CreateBool(tr->hslm > 0)) ||
            !add(o, "coach_length", tr->coach_length > 0 ? num(tr->coach_length) : cJSON_CreateNull()) ||
            !add(o, "resonances", resonances_json(tr)) ||
            !add(o, "cases", cJSON_CreateNumber((double)cases)) ||
            !add(o, "max_abs_a", case_at(r, k, k >= 0 ? r->max_a[k] : NAN, k >= 0 ? r->x_a[k] : NAN)) ||
            !cJSON_AddItemToArray(a, o)) {
            cJSON_Delete(o), cJSON_Delete(a);
            return NULL;
        }
    }
    return a;
}

/* The envelope along the span at the governing case: its per-point metrics. */
static cJSON *envelope_json(const mlpv__rail_summary *r)
{
    long g = r->governing;
    if (g < 0) return cJSON_CreateNull();
    const double *m = r->t->metric + g * r->t->nmetrics;
    int np = r->npoints;
    double *v = malloc((size_t)np * 3 * sizeof *v);
    cJSON *o = cJSON_CreateObject();
    if (!v || !o) return free(v), cJSON_Delete(o), NULL;
    for (int i = 0; i < np; i++)
        v[i] = m[r->col_a[i]], v[np + i] = m[r->col_max_w[i]], v[2 * np + i] = m[r->col_min_w[i]];
    int ok = add(o, "train", cJSON_CreateString(r->rail->trains[r->train[g]].name)) &&
             add_num(o, "speed_kmh", r->speed_kmh[g]) &&
             add(o, "x", num_array(r->sc->points, np)) &&
             add(o, "max_abs_a", num_array(v, np)) &&
             add(o, "max_w", num_array(v + np, np)) &&
             add(o, "min_w", num_array(v + 2 * np, np));
    free(v);
    if (!ok) return cJSON_Delete(o), NULL;
    return o;
}

static cJSON *modes_json(const mlpv__rail_summary *r)
{
    mlpv_en1991_modes md;
    mlpv_en1991_mode_cutoff(r->sc->plant->cont, &md);
    cJSON *o = cJSON_CreateObject();
    if (o && add_num(o, "kept", md.kept) && add_num(o, "first_frequency", md.n0) &&
        add_num(o, "highest_frequency", md.highest) && add_num(o, "code_cutoff", md.cutoff) &&
        add(o, "enough", cJSON_CreateBool(md.enough)))
        return o;
    cJSON_Delete(o);
    return NULL;
}

static cJSON *speeds_json(const mlpv_scenario_rail *rl)
{
    cJSON *o = cJSON_CreateObject();
    int ok = o && add_num(o, "from", rl->from_kmh) && add_num(o, "to", rl->to_kmh) &&
             add_num(o, "step", rl->step_kmh) && add(o, "refine", cJSON_CreateBool(rl->refine));
    if (ok && rl->line_speed_kmh > 0) /* EN 1991-2 6.4.6.2 (1): up to 1.2 x the line speed */
        ok = add_num(o, "line_speed", rl->line_speed_kmh) &&
             add(o, "covers_1.2_line_speed",
                 cJSON_CreateBool(rl->to_kmh >= 1.2 * rl->line_speed_kmh * (1 - 1e-12)));
    if (ok) return o;
    cJSON_Delete(o);
    return NULL;
}

mlpv_status mlpv__rail_write_json(const char *dir, const mlpv__rail_summary *r,
                                  const mlpv__sweep_run_info *info, mlpv_error *err)
{
    const mlpv_scenario_rail *rl = r->rail;
    int complete = r->t->nok == r->ncases, pass;
    long g = r->governing;
    cJSON *root = cJSON_CreateObject();
    cJSON *lim = limits_json(r, complete, &pass);
    int ok = root && lim && add(root, "name", cJSON_CreateString(r->sc->name)) &&
             add(root, "pass", cJSON_CreateBool(pass)) &&
             add(root, "complete", cJSON_CreateBool(complete)) && add(root, "limits", lim);
    if (!ok && !(root && cJSON_GetObjectItem(root, "limits"))) cJSON_Delete(lim);
    ok = ok &&
         add(root, "governing", case_at(r, g, g >= 0 ? r->max_a[g] : NAN, g >= 0 ? r->x_a[g] : NAN)) &&
         add(root, "track", cJSON_CreateString(rl->direct_fastening ? "direct_fastening" : "ballasted")) &&
         add(root, "modes", modes_json(r)) && add(root, "speeds_kmh", speeds_json(rl)) &&
         add(root, "trains", trains_json(r)) && add(root, "envelope", envelope_json(r)) &&
         add(root, "cases", cJSON_CreateNumber((double)r->ncases)) &&
         add(root, "ok", cJSON_CreateNumber((double)r->t->nok)) &&
         add(root, "failed", cJSON_CreateNumber((double)r->t->nfailed)) &&
         add_num(root, "seconds", info->seconds) &&
         add(root, "threads", cJSON_CreateNumber(info->threads)) &&
         add(root, "ranks", cJSON_CreateNumber(info->ranks));
    char *text = ok ? cJSON_Print(root) : NULL;
    cJSON_Delete(root);
    if (!text) return MLPV_FAIL(err, MLPV_ENOMEM, "rail.json");
    mlpv__afile a;
    mlpv_status s = mlpv__afile_open(&a, dir, "rail.json", err);
    if (!s) {
        fprintf(a.f, "%s\n", text);
        s = mlpv__afile_commit(&a, err);
    }
    cJSON_free(text);
    return s;
}
