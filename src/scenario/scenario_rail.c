/* The rail section (docs/rail.md, "The EN 1991-2 check as one run"): the trains one train
 * vehicle takes in turn, the speeds, the limits. It is a sweep (mlpv/sweep.h) made here:
 * the zip of rail.train and vehicles[k].speed, so the cases run, resume and spread over
 * MPI ranks as any sweep's. Each case is the scenario with rail.train naming its train:
 * this file puts that train's axles into the vehicle before the plant is built, which
 * also lets `mlpv simulate --set rail.train=A7` run one train of the check. */
#include "scenario_impl.h"
#include "util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const HSLM[] = {"A1", "A2", "A3", "A4", "A5", "A6", "A7", "A8", "A9", "A10", NULL};

/* EN 1990 A2.4.4.2.1 (4)P: peak deck acceleration, ballasted track and direct fastening. */
#define RAIL_LIMIT_BALLASTED 3.5
#define RAIL_LIMIT_DIRECT 5.0
/* Speeds added near each resonance: every step / 5 within one step of it. */
#define RAIL_REFINE_DIVISIONS 5

static int hslm_index(const char *name)
{
    for (int i = 0; HSLM[i]; i++)
        if (!strcmp(HSLM[i], name)) return i + 1;
    return 0;
}

/* A name of a train from an axle list: it reaches CSV, JSON and plot titles, so letters,
 * digits, space and _ . + - only, starting with a letter or digit. */
static int train_name_valid(const char *n)
{
    if (!n[0] || !((n[0] >= 'A' && n[0] <= 'Z') || (n[0] >= 'a' && n[0] <= 'z') ||
                   (n[0] >= '0' && n[0] <= '9')))
        return 0;
    for (const char *q = n; *q; q++)
        if (!((*q >= 'A' && *q <= 'Z') || (*q >= 'a' && *q <= 'z') || (*q >= '0' && *q <= '9') ||
              *q == ' ' || *q == '_' || *q == '.' || *q == '+' || *q == '-'))
            return 0;
    return 1;
}

/* rail.trains[i]: "A1".."A10", or {"name", "axles", "coach_length"}. */
static mlpv_status parse_train(mlpv__scn_ctx *c, const cJSON *e, const char *P, mlpv_rail_train *t)
{
    static const char *const KEYS[] = {"name", "axles", "coach_length", NULL};
    mlpv_status st;
    memset(t, 0, sizeof *t);
    if (cJSON_IsString(e)) {
        if (!(t->hslm = hslm_index(e->valuestring)))
            return mlpv__scn_fail(c, e, P,
                                  "must be a built-in train \"A1\" .. \"A10\" or an object {\"name\", "
                                  "\"axles\", \"coach_length\"}");
        snprintf(t->name, sizeof t->name, "%s", e->valuestring);
        mlpv_hslm_a_params(t->hslm, NULL, &t->coach_length, NULL, NULL);
        return MLPV_OK;
    }
    const char *name;
    if ((st = mlpv__scn_check_object(c, e, P)) ||
        (st = mlpv__scn_check_keys(c, e, P, KEYS, NULL, "a train of the rail section")) ||
        (st = mlpv__scn_get_string(c, e, P, "name", MLPV_SCN_REQUIRED, NULL, NULL, NULL, &name)) ||
        (st = mlpv__scn_get_number(c, e, P, "coach_length", MLPV_SCN_POSITIVE, 0,
                                   &t->coach_length, NULL)))
        return st;
    char p[200];
    mlpv__scn_path(p, sizeof p, P, "name");
    const cJSON *nn = cJSON_GetObjectItemCaseSensitive(e, "name");
    if (strlen(name) >= sizeof t->name)
        return mlpv__scn_fail(c, nn, p, "is too long (at most %d characters)",
                              (int)sizeof t->name - 1);
    if (!train_name_valid(name))
        return mlpv__scn_fail(c, nn, p,
                              "must start with a letter or digit and hold only letters, digits, "
                              "space and _ . + -");
    if (hslm_index(name))
        return mlpv__scn_fail(c, nn, p, "\"%s\" is a built-in train's name: give it as the string "
                                        "\"%s\", or name this one otherwise", name, name);
    snprintf(t->name, sizeof t->name, "%s", name);
    double off[MLPV_MAX_CONTACTS], load[MLPV_MAX_CONTACTS];
    int n;
    if (!cJSON_GetObjectItemCaseSensitive(e, "axles"))
        return mlpv__scn_fail(c, e, P, "needs \"axles\": [[offset, load], ...] (m, N)");
    return mlpv__scn_get_train_axles(c, e, P, off, load, &n);
}

static mlpv_status parse_trains(mlpv__scn_ctx *c, const cJSON *sec, mlpv_scenario_rail *r)
{
    const char *P = "rail.trains";
    const cJSON *a = cJSON_GetObjectItemCaseSensitive(sec, "trains");
    if (!a) { /* the ten HSLM-A trains */
        for (int i = 0; HSLM[i]; i++) {
            mlpv_rail_train *t = &r->trains[r->ntrains++];
            snprintf(t->name, sizeof t->name, "%s", HSLM[i]);
            t->hslm = i + 1;
            mlpv_hslm_a_params(t->hslm, NULL, &t->coach_length, NULL, NULL);
        }
        return MLPV_OK;
    }
    mlpv_status st = mlpv__scn_check_array(c, a, P);
    if (st) return st;
    int n = cJSON_GetArraySize(a);
    if (n < 1 || n > MLPV_RAIL_MAX_TRAINS)
        return mlpv__scn_fail(c, a, P, "must list 1..%d trains (got %d)", MLPV_RAIL_MAX_TRAINS, n);
    int i = 0;
    for (const cJSON *e = a->child; e; e = e->next, i++) {
        char p[64];
        mlpv__scn_path_index(p, sizeof p, P, i);
        if ((st = parse_train(c, e, p, &r->trains[i]))) return st;
        for (int j = 0; j < i; j++)
            if (!strcmp(r->trains[j].name, r->trains[i].name))
                return mlpv__scn_fail(c, e, p, "\"%s\" is listed twice (also rail.trains[%d])",
                                      r->trains[i].name, j);
        r->ntrains = i + 1;
    }
    return MLPV_OK;
}

static mlpv_status parse_speeds(mlpv__scn_ctx *c, const cJSON *sec, mlpv_scenario_rail *r)
{
    static const char *const KEYS[] = {"from", "to", "step", NULL};
    const char *P = "rail.speeds_kmh";
    const cJSON *sp = cJSON_GetObjectItemCaseSensitive(sec, "speeds_kmh");
    mlpv_status st;
    if (!sp)
        return mlpv__scn_fail(c, sec, P, "is required: {\"from\", \"to\", \"step\"} in km/h (EN "
                                         "1991-2: every speed up to 1.2 x the line speed)");
    if ((st = mlpv__scn_check_object(c, sp, P)) ||
        (st = mlpv__scn_check_keys(c, sp, P, KEYS, NULL, "rail.speeds_kmh")) ||
        (st = mlpv__scn_get_number(c, sp, P, "from", MLPV_SCN_REQUIRED | MLPV_SCN_POSITIVE, 0,
                                   &r->from_kmh, NULL)) ||
        (st = mlpv__scn_get_number(c, sp, P, "to", MLPV_SCN_REQUIRED | MLPV_SCN_POSITIVE, 0,
                                   &r->to_kmh, NULL)) ||
        (st = mlpv__scn_get_number(c, sp, P, "step", MLPV_SCN_REQUIRED | MLPV_SCN_POSITIVE, 0,
                                   &r->step_kmh, NULL)))
        return st;
    if (r->to_kmh < r->from_kmh)
        return mlpv__scn_fail(c, cJSON_GetObjectItemCaseSensitive(sp, "to"), "rail.speeds_kmh.to",
                              "must be >= from (%g km/h; got %g)", r->from_kmh, r->to_kmh);
    if ((r->to_kmh - r->from_kmh) / r->step_kmh > 100000)
        return mlpv__scn_fail(c, cJSON_GetObjectItemCaseSensitive(sp, "step"),
                              "rail.speeds_kmh.step", "gives %.0f speeds per train, more than 100000",
                              (r->to_kmh - r->from_kmh) / r->step_kmh);
    return MLPV_OK;
}

static mlpv_status parse_limits(mlpv__scn_ctx *c, const cJSON *sec, mlpv_scenario_rail *r)
{
    static const char *const KEYS[] = {"deck_acceleration", "deflection", "dynamic_factor", NULL};
    static const char *const TRACKS[] = {"ballasted", "direct_fastening", NULL};
    const char *P = "rail.limits", *track;
    mlpv_status st;
    if ((st = mlpv__scn_get_string(c, sec, "rail", "track", 0, "ballasted", TRACKS, NULL, &track)))
        return st;
    r->direct_fastening = !strcmp(track, "direct_fastening");
    r->limit_acceleration = r->direct_fastening ? RAIL_LIMIT_DIRECT : RAIL_LIMIT_BALLASTED;
    const cJSON *lim = cJSON_GetObjectItemCaseSensitive(sec, "limits");
    if (!lim) return MLPV_OK;
    return (st = mlpv__scn_check_object(c, lim, P)) ||
                   (st = mlpv__scn_check_keys(c, lim, P, KEYS, NULL, "rail.limits")) ||
                   (st = mlpv__scn_get_number(c, lim, P, "deck_acceleration", MLPV_SCN_POSITIVE,
                                              r->limit_acceleration, &r->limit_acceleration, NULL)) ||
                   (st = mlpv__scn_get_number(c, lim, P, "deflection", MLPV_SCN_POSITIVE, 0,
                                              &r->limit_deflection, NULL)) ||
                   (st = mlpv__scn_get_number(c, lim, P, "dynamic_factor", MLPV_SCN_POSITIVE, 0,
                                              &r->limit_dynamic_factor, NULL))
               ? st
               : MLPV_OK;
}

/* The selected train's axles into vehicles[k] (a train), in place of its own. */
static mlpv_status put_train(mlpv__scn_ctx *c, cJSON *root, const cJSON *sec, mlpv_scenario_rail *r)
{
    const cJSON *vs = cJSON_GetObjectItemCaseSensitive(root, "vehicles");
    char P[64];
    snprintf(P, sizeof P, "vehicles[%d]", r->vehicle);
    cJSON *v = cJSON_IsArray(vs) ? cJSON_GetArrayItem(vs, r->vehicle) : NULL;
    if (!cJSON_IsObject(v))
        return mlpv__scn_fail(c, cJSON_GetObjectItemCaseSensitive(sec, "vehicle"), "rail.vehicle",
                              "names %s, which is not a vehicle of the scenario", P);
    const cJSON *model = cJSON_GetObjectItemCaseSensitive(v, "model");
    if (!cJSON_IsString(model) || strcmp(model->valuestring, "train")) {
        char p[80];
        mlpv__scn_path(p, sizeof p, P, "model");
        return mlpv__scn_fail(c, model ? model : v, p,
                              "must be \"train\": the rail section runs its trains as %s", P);
    }
    const mlpv_rail_train *t = &r->trains[r->selected];
    cJSON *add = NULL;
    if (t->hslm) {
        add = cJSON_CreateString(t->name);
    } else {
        const cJSON *a = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(sec, "trains"),
                                            r->selected);
        add = cJSON_Duplicate(cJSON_GetObjectItemCaseSensitive(a, "axles"), 1);
    }
    if (!add) return MLPV_FAIL(c->err, MLPV_ENOMEM, "rail train");
    const char *keys[2] = {"hslm", "axles"};
    for (int k = 0; k < 2; k++) {
        cJSON *old = cJSON_GetObjectItemCaseSensitive(v, keys[k]);
        if (!old) continue;
        mlpv__scn_forget(c, old);
        cJSON_DeleteItemFromObjectCaseSensitive(v, keys[k]);
    }
    cJSON_AddItemToObject(v, t->hslm ? "hslm" : "axles", add);
    return MLPV_OK;
}

mlpv_status mlpv__scn_rail_select(mlpv__scn_ctx *c, cJSON *root, mlpv_scenario *s)
{
    static const char *const KEYS[] = {"vehicle", "trains", "train", "speeds_kmh", "refine",
                                       "track", "limits", "line_speed_kmh", NULL};
    const char *P = "rail";
    mlpv_scenario_rail *r = &s->rail;
    const cJSON *sec = cJSON_GetObjectItemCaseSensitive(root, P);
    if (!sec) return MLPV_OK;
    mlpv_status st;
    long veh;
    const char *sel;
    if ((st = mlpv__scn_check_object(c, sec, P)) ||
        (st = mlpv__scn_check_keys(c, sec, P, KEYS, NULL, "the rail section")))
        return st;
    if (cJSON_GetObjectItemCaseSensitive(root, "sweep"))
        return mlpv__scn_fail(c, cJSON_GetObjectItemCaseSensitive(root, "sweep"), "sweep",
                              "cannot be given with a rail section: the rail section makes the "
                              "sweep (its trains and speeds)");
    r->present = 1;
    if ((st = mlpv__scn_get_int(c, sec, P, "vehicle", 0, 0, 1000000, 0, &veh)) ||
        (st = parse_trains(c, sec, r)) || (st = parse_speeds(c, sec, r)) ||
        (st = mlpv__scn_get_bool(c, sec, P, "refine", 1, &r->refine)) ||
        (st = parse_limits(c, sec, r)) ||
        (st = mlpv__scn_get_number(c, sec, P, "line_speed_kmh", MLPV_SCN_POSITIVE, 0,
                                   &r->line_speed_kmh, NULL)) ||
        (st = mlpv__scn_get_string(c, sec, P, "train", 0, r->trains[0].name, NULL, NULL, &sel)))
        return st;
    r->vehicle = (int)veh;
    r->selected = -1;
    for (int i = 0; i < r->ntrains; i++)
        if (!strcmp(r->trains[i].name, sel)) r->selected = i;
    if (r->selected < 0)
        return mlpv__scn_fail(c, cJSON_GetObjectItemCaseSensitive(sec, "train"), "rail.train",
                              "must name one of rail.trains (\"%s\" is not one)", sel);
    return put_train(c, root, sec, r);
}

/* A speed list: sorted, a value within a millionth of a step of the one before dropped. */
static int speeds_unique(double *v, int n, double step)
{
    qsort(v, (size_t)n, sizeof *v, mlpv__cmp_double);
    int k = 0;
    for (int i = 0; i < n; i++)
        if (!k || v[i] - v[k - 1] > 1e-6 * step) v[k++] = v[i];
    return k;
}

/* Train t's speeds (km/h) into v (NULL: count only): from, from + step, ... and to, plus
 * with refine the speeds within one step of each resonance, every step / 5. */
static int train_speeds(mlpv_scenario_rail *r, mlpv_rail_train *t, double *v)
{
    double from = r->from_kmh, to = r->to_kmh, step = r->step_kmh;
    int nbase = (int)floor((to - from) / step + 1e-9) + 1, n = 0;
    for (int i = 0; i < nbase; i++)
        if (v) v[n++] = from + step * i;
        else n++;
    if (from + step * (nbase - 1) < to - 1e-9 * step) { /* "to" itself: 1.2 x the line speed */
        if (v) v[n] = to;
        n++;
    }
    t->nresonances = 0;
    if (!(t->coach_length > 0) || !(r->first_frequency > 0)) return v ? speeds_unique(v, n, step) : n;
    for (int i = 1; t->nresonances < MLPV_RAIL_MAX_RESONANCES; i++) {
        double vr = 3.6 * r->first_frequency * t->coach_length / i;
        if (vr < from - step) break;
        if (vr > to + step) continue;
        if (vr >= from && vr <= to) {
            t->resonance_kmh[t->nresonances] = vr;
            t->resonance_order[t->nresonances++] = i;
        }
        for (int j = -RAIL_REFINE_DIVISIONS + 1; r->refine && j < RAIL_REFINE_DIVISIONS; j++) {
            double x = vr + j * step / RAIL_REFINE_DIVISIONS;
            if (x < from || x > to) continue;
            if (v) v[n] = x;
            n++;
        }
    }
    return v ? speeds_unique(v, n, step) : n;
}

static mlpv_status axis_text(mlpv__scn_ctx *c, mlpv_sweep_axis *ax, int i, const char *text,
                             double num)
{
    size_t len = strlen(text) + 1;
    if (!(ax->text[i] = malloc(len))) return MLPV_FAIL(c->err, MLPV_ENOMEM, "rail cases");
    memcpy(ax->text[i], text, len);
    ax->num[i] = num;
    return MLPV_OK;
}

mlpv_status mlpv__scn_rail_cases(mlpv__scn_ctx *c, mlpv_scenario *s)
{
    mlpv_scenario_rail *r = &s->rail;
    if (!r->present) return MLPV_OK;
    mlpv_en1991_modes md;
    mlpv_en1991_mode_cutoff(s->plant->cont, &md);
    r->first_frequency = md.n0;
    if (c->skip_sweep) return MLPV_OK; /* a case: the base made the cases */
    double *v = NULL;
    long total = 0;
    int most = 0;
    for (int t = 0; t < r->ntrains; t++) {
        int n = train_speeds(r, &r->trains[t], NULL);
        total += n;
        if (n > most) most = n;
    }
    if (total > MLPV_SWEEP_MAX_CASES)
        return mlpv__scn_fail(c, NULL, "rail", "has %ld cases, more than %ld: split the check",
                              total, MLPV_SWEEP_MAX_CASES);
    mlpv_scenario_sweep *sw = &s->sweep;
    memset(sw, 0, sizeof *sw);
    sw->present = 1;
    sw->task = MLPV_SWEEP_SIMULATE;
    sw->zip = 1;
    sw->naxes = 2;
    snprintf(sw->axes[0].key, sizeof sw->axes[0].key, "rail.train");
    snprintf(sw->axes[1].key, sizeof sw->axes[1].key, "vehicles[%d].speed", r->vehicle);
    for (int a = 0; a < 2; a++) {
        sw->axes[a].text = calloc((size_t)total, sizeof *sw->axes[a].text);
        sw->axes[a].num = malloc((size_t)total * sizeof *sw->axes[a].num);
        sw->axes[a].count = (int)total;
        if (!sw->axes[a].text || !sw->axes[a].num)
            return MLPV_FAIL(c->err, MLPV_ENOMEM, "rail cases (%ld)", total);
    }
    if (!(v = malloc((size_t)most * sizeof *v))) return MLPV_FAIL(c->err, MLPV_ENOMEM, "rail speeds");
    mlpv_status st = MLPV_OK;
    int k = 0;
    for (int t = 0; t < r->ntrains && !st; t++) {
        int n = train_speeds(r, &r->trains[t], v);
        char name[MLPV_RAIL_NAME_SIZE + 2];
        snprintf(name, sizeof name, "\"%s\"", r->trains[t].name); /* JSON: the name is plain */
        for (int i = 0; i < n && !st; i++, k++) {
            char num[40];
            double ms = v[i] / 3.6;
            mlpv__fmt_double(num, sizeof num, ms);
            if (!(st = axis_text(c, &sw->axes[0], k, name, NAN)))
                st = axis_text(c, &sw->axes[1], k, num, ms);
        }
    }
    free(v);
    for (int a = 0; a < 2; a++) sw->axes[a].count = k; /* duplicates dropped */
    sw->ngrid = sw->ncases = k;
    return st;
}
