/* Scenario files: the document, top-level keys, simulate, analyze and tune sections. */
#include "scenario_control.h"
#include "scenario_impl.h"
#include "scenario_case.h"
#include "defaults.h"
#include "mlpv/lpv.h"
#include "input_file.h"

#include <errno.h>
#include "util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MLPV_RAIL_POINTS 21 /* the rail section's default output points, ends included */

static const char *const TOP_KEYS[] = {"name",    "gravity", "bridge",  "vehicles",
                                       "platoon", "road",    "contact", "simulate",
                                       "analyze", "tune",    "controller", "sweep",
                                       "rail",    "synthesize", NULL};

/* ---- simulate ---------------------------------------------------------------------- */

/* simulate.points as a grid {"from", "to", "count"}: count (2..MLPV_MAX_POINTS; 1 gives
 * `from` alone) equally spaced points from `from` to `to`, both within [0, L] (either order). */
static mlpv_status parse_point_grid(mlpv__scn_ctx *c, const cJSON *g, const char *P, double L,
                                    double *pts, int *n)
{
    static const char *const KEYS[] = {"from", "to", "count", NULL};
    mlpv_status st;
    double from, to;
    long count;
    if ((st = mlpv__scn_check_keys(c, g, P, KEYS, NULL, "simulate.points")) ||
        (st = mlpv__scn_get_number(c, g, P, "from", MLPV_SCN_REQUIRED, 0, &from, NULL)) ||
        (st = mlpv__scn_get_number(c, g, P, "to", MLPV_SCN_REQUIRED, 0, &to, NULL)) ||
        (st = mlpv__scn_get_int(c, g, P, "count", MLPV_SCN_REQUIRED, 1, MLPV_MAX_POINTS, 0, &count)))
        return st;
    const char *key[2] = {"from", "to"};
    double v[2] = {from, to};
    for (int k = 0; k < 2; k++)
        if (v[k] < 0 || v[k] > L) {
            char p[160];
            mlpv__scn_path(p, sizeof p, P, key[k]);
            return mlpv__scn_fail(c, cJSON_GetObjectItemCaseSensitive(g, key[k]), p,
                                  "must be within the span [0, %g] (got %g)", L, v[k]);
        }
    if (count > 1 && from == to) {
        char p[160];
        mlpv__scn_path(p, sizeof p, P, "to");
        return mlpv__scn_fail(c, cJSON_GetObjectItemCaseSensitive(g, "to"), p,
                              "must differ from from (%g) when count > 1", from);
    }
    for (long i = 0; i < count; i++)
        pts[i] = count == 1 ? from : from + (to - from) * (double)i / (double)(count - 1);
    if (count > 1) pts[count - 1] = to; /* the end exactly */
    *n = (int)count;
    return MLPV_OK;
}

/* simulate.points: an array of 1..MLPV_MAX_POINTS positions in [0, L], or a grid object. */
static mlpv_status parse_points(mlpv__scn_ctx *c, const cJSON *a, const char *P, double L,
                                double *pts, int *n)
{
    mlpv_status st;
    if (cJSON_IsObject(a)) return parse_point_grid(c, a, P, L, pts, n);
    if (!cJSON_IsArray(a))
        return mlpv__scn_fail(c, a, P, "must be an array of positions or a grid {\"from\", \"to\", "
                                       "\"count\"} (got %s)", mlpv__scn_type_name(a));
    if ((st = mlpv__scn_check_array(c, a, P))) return st;
    int k = cJSON_GetArraySize(a);
    if (k < 1) return mlpv__scn_fail(c, a, P, "must list at least one point");
    if (k > MLPV_MAX_POINTS)
        return mlpv__scn_fail(c, a, P, "too many points (%d, at most %d)", k, MLPV_MAX_POINTS);
    int i = 0;
    for (const cJSON *e = a->child; e; e = e->next, i++) {
        char p[160];
        mlpv__scn_path_index(p, sizeof p, P, i);
        if ((st = mlpv__scn_check_number(c, e, p, 0, &pts[i]))) return st;
        if (pts[i] < 0 || pts[i] > L)
            return mlpv__scn_fail(c, e, p, "must be within the span [0, %g] (got %g)", L, pts[i]);
    }
    *n = k;
    return MLPV_OK;
}

/* simulate: duration (<= 0 or absent: the library's default), output_step (default
 * MLPV_SIM_OUTPUT_STEP), points (default L/4, L/2, 3L/4), rtol, atol (absent: library defaults). */
static mlpv_status parse_simulate(mlpv__scn_ctx *c, const cJSON *root, mlpv_scenario *s)
{
    static const char *const KEYS[] = {"duration", "output_step", "points", "rtol", "atol",
                                       "max_steps", "plots", NULL};
    const char *P = "simulate";
    mlpv_status st;
    double L = s->plant->cont->length;
    mlpv_sim_options_default(&s->sim);
    s->sim.duration = 0;
    s->sim.output_step = MLPV_SIM_OUTPUT_STEP;
    s->plots = 1;
    s->npoints = 3;
    s->points[0] = L / 4;
    s->points[1] = L / 2;
    s->points[2] = 3 * L / 4;
    if (s->rail.present) { /* the check's envelope: every L / 20 (docs/rail.md) */
        s->npoints = MLPV_RAIL_POINTS;
        for (int i = 0; i < s->npoints; i++) s->points[i] = L * i / (s->npoints - 1);
        s->points[s->npoints - 1] = L;
    }
    const cJSON *sec = cJSON_GetObjectItemCaseSensitive(root, P);
    if (sec) {
        double dur, rtol, atol;
        int has_rtol, has_atol;
        if ((st = mlpv__scn_check_object(c, sec, P)) ||
            (st = mlpv__scn_check_keys(c, sec, P, KEYS, NULL, "simulate")) ||
            (st = mlpv__scn_get_number(c, sec, P, "duration", 0, 0, &dur, NULL)) ||
            (st = mlpv__scn_get_number(c, sec, P, "output_step", MLPV_SCN_POSITIVE,
                                      MLPV_SIM_OUTPUT_STEP, &s->sim.output_step, NULL)) ||
            (st = mlpv__scn_get_number(c, sec, P, "rtol", MLPV_SCN_POSITIVE, 0, &rtol, &has_rtol)) ||
            (st = mlpv__scn_get_number(c, sec, P, "atol", MLPV_SCN_POSITIVE, 0, &atol, &has_atol)) ||
            (st = mlpv__scn_get_int(c, sec, P, "max_steps", 0, 1000, 2000000000L, 0, &s->sim.max_steps)) ||
            (st = mlpv__scn_get_bool(c, sec, P, "plots", 1, &s->plots)))
            return st;
        if (dur > 0) {
            s->sim.duration = dur;
            s->duration_given = 1;
        }
        if (has_rtol) s->sim.rtol = rtol;
        if (has_atol) s->sim.atol = atol;
        const cJSON *pts = cJSON_GetObjectItemCaseSensitive(sec, "points");
        if (pts && (st = parse_points(c, pts, "simulate.points", L, s->points, &s->npoints)))
            return st;
    }
    s->sim.npoints = s->npoints;
    s->sim.points = s->points;
    return MLPV_OK;
}

/* ---- analyze ----------------------------------------------------------------------- */

/* Default grid: from the span entry (0, or L for a vehicle 1 travelling towards -x) to
 * vehicle 1's front position when the last contact of the last vehicle to leave has left
 * the span. If no vehicle ever leaves (one that brakes to rest on it), up to the point
 * where vehicle 1's last contact would have left. */
static void default_grid(const mlpv_plant *p, double *from, double *to)
{
    double L = p->cont->length, tmax = -1;
    const mlpv_vehicle *v0 = &p->veh[0];
    double off0 = 0;
    for (int i = 0; i < p->nveh; i++) {
        const mlpv_vehicle *v = &p->veh[i];
        double offmax = 0;
        for (int k = 0; k < v->nc; k++)
            if (v->offset[k] > offmax) offmax = v->offset[k];
        if (i == 0) off0 = offmax;
        int fwd = v->speed > 0 || (v->speed == 0 && v->acceleration > 0);
        double t[4];
        int n = mlpv_vehicle_times_at(v, fwd ? L + offmax : -offmax, t, 4);
        if (n > 0 && t[0] > tmax) tmax = t[0];
    }
    int fwd0 = v0->speed > 0 || (v0->speed == 0 && v0->acceleration > 0);
    *from = fwd0 ? 0 : L;
    if (tmax >= 0) {
        double vel;
        mlpv_vehicle_motion(v0, tmax, to, &vel);
    } else {
        *to = fwd0 ? L + off0 : -off0;
    }
}

static mlpv_status parse_channels(mlpv__scn_ctx *c, const cJSON *sec, const char *key, int input,
                                  const mlpv_plant *p, char (*out)[32], int *n)
{
    char P[64];
    snprintf(P, sizeof P, "analyze.%s", key);
    const cJSON *a = cJSON_GetObjectItemCaseSensitive(sec, key);
    if (!a) return MLPV_OK;
    mlpv_status st;
    if ((st = mlpv__scn_check_array(c, a, P))) return st;
    int k = cJSON_GetArraySize(a);
    if (k < 1) return mlpv__scn_fail(c, a, P, "must list at least one channel");
    if (k > MLPV_MAX_CHANNELS)
        return mlpv__scn_fail(c, a, P, "too many channels (%d, at most %d)", k, MLPV_MAX_CHANNELS);
    int i = 0;
    for (const cJSON *e = a->child; e; e = e->next, i++) {
        char pi[160];
        mlpv__scn_path_index(pi, sizeof pi, P, i);
        if (!cJSON_IsString(e) || !e->valuestring)
            return mlpv__scn_fail(c, e, pi, "must be a string (got %s)", mlpv__scn_type_name(e));
        const char *s = e->valuestring;
        if (strlen(s) >= 32) return mlpv__scn_fail(c, e, pi, "is too long (at most 31 characters)");
        mlpv_error ce;
        mlpv_error_clear(&ce);
        if (mlpv_lpv_channel_check(p, s, input, &ce)) return mlpv__scn_fail(c, e, pi, "%s", ce.message);
        snprintf(out[i], 32, "%s", s);
    }
    *n = k;
    return MLPV_OK;
}

static mlpv_status parse_compute(mlpv__scn_ctx *c, const cJSON *sec, mlpv_scenario_analyze *a)
{
    static const char *const NAMES[] = {"eig",  "h2",   "hinf",   "lyap",
                                        "cqlf", "pdlf", "l2gain", NULL};
    const char *P = "analyze.compute";
    const cJSON *arr = cJSON_GetObjectItemCaseSensitive(sec, "compute");
    if (!arr) return MLPV_OK;
    mlpv_status st;
    if ((st = mlpv__scn_check_array(c, arr, P))) return st;
    if (cJSON_GetArraySize(arr) < 1)
        return mlpv__scn_fail(c, arr, P,
                             "must list at least one of eig, h2, hinf, lyap, cqlf, pdlf, l2gain");
    int *flag[] = {&a->eig, &a->h2, &a->hinf, &a->lyap, &a->cqlf, &a->pdlf, &a->l2gain};
    for (int k = 0; k < 7; k++)
        *flag[k] = 0;
    int i = 0;
    for (const cJSON *e = arr->child; e; e = e->next, i++) {
        char pi[160];
        mlpv__scn_path_index(pi, sizeof pi, P, i);
        if (!cJSON_IsString(e) || !e->valuestring)
            return mlpv__scn_fail(c, e, pi, "must be a string (got %s)", mlpv__scn_type_name(e));
        int k = 0;
        while (NAMES[k] && strcmp(NAMES[k], e->valuestring))
            k++;
        if (!NAMES[k])
            return mlpv__scn_fail(c, e, pi,
                                 "must be one of eig, h2, hinf, lyap, cqlf, pdlf, l2gain (got "
                                 "\"%.40s\")",
                                 e->valuestring);
        *flag[k] = 1;
    }
    return MLPV_OK;
}

mlpv_status mlpv__scn_pair(mlpv__scn_ctx *c, const cJSON *a, const char *P, int flags, double v[2])
{
    mlpv_status st;
    if ((st = mlpv__scn_check_array(c, a, P))) return st;
    if (cJSON_GetArraySize(a) != 2) return mlpv__scn_fail(c, a, P, "must be [lo, hi]");
    for (int i = 0; i < 2; i++) {
        char pi[160];
        mlpv__scn_path_index(pi, sizeof pi, P, i);
        if ((st = mlpv__scn_check_number(c, cJSON_GetArrayItem(a, i), pi, flags, &v[i]))) return st;
    }
    if (v[0] > v[1])
        return mlpv__scn_fail(c, a, P, "must be [lo, hi] with lo <= hi (got [%g, %g])", v[0], v[1]);
    return MLPV_OK;
}

/* analyze: every key is checked now; absent keys get the defaults of the header. */
static mlpv_status parse_analyze(mlpv__scn_ctx *c, const cJSON *root, mlpv_scenario *s)
{
    static const char *const KEYS[] = {"grid",  "speeds", "inputs", "outputs",      "compute",
                                       "modes", "stream", "knots",  "rate", "linearize_at", NULL};
    static const char *const GRID_KEYS[] = {"from", "to", "count", NULL};
    static const char *const STREAM_KEYS[] = {"spacing", NULL};
    const char *P = "analyze";
    mlpv_scenario_analyze *a = &s->analyze;
    const mlpv_plant *p = s->plant;
    mlpv_status st;
    memset(a, 0, sizeof *a);
    default_grid(p, &a->from, &a->to);
    a->count = 201;
    a->eig = a->h2 = a->hinf = a->lyap = 1;
    a->knots = 5;
    a->ninputs = 1;
    snprintf(a->inputs[0], sizeof a->inputs[0], "d");
    a->noutputs = 1;
    snprintf(a->outputs[0], sizeof a->outputs[0], "w@%g", mlpv_continuum_midspan(p->cont));
    const cJSON *sec = cJSON_GetObjectItemCaseSensitive(root, P);
    if (!sec) return MLPV_OK;
    a->present = 1;
    long v;
    if ((st = mlpv__scn_check_object(c, sec, P)) ||
        (st = mlpv__scn_check_keys(c, sec, P, KEYS, NULL, "analyze")))
        return st;

    const cJSON *g = cJSON_GetObjectItemCaseSensitive(sec, "grid");
    if (g) {
        const char *GP = "analyze.grid";
        a->grid_given = 1;
        if ((st = mlpv__scn_check_object(c, g, GP)) ||
            (st = mlpv__scn_check_keys(c, g, GP, GRID_KEYS, NULL, "analyze.grid")) ||
            (st = mlpv__scn_get_number(c, g, GP, "from", 0, a->from, &a->from, NULL)) ||
            (st = mlpv__scn_get_number(c, g, GP, "to", 0, a->to, &a->to, NULL)) ||
            (st = mlpv__scn_get_int(c, g, GP, "count", 0, 1, 1000000, 201, &v)))
            return st;
        a->count = (int)v;
    }
    const cJSON *sp = cJSON_GetObjectItemCaseSensitive(sec, "speeds");
    if (sp) {
        const char *SP = "analyze.speeds";
        if ((st = mlpv__scn_check_array(c, sp, SP))) return st;
        int k = cJSON_GetArraySize(sp);
        if (k < 1) return mlpv__scn_fail(c, sp, SP, "must list at least one speed");
        if (k > MLPV_MAX_SPEEDS)
            return mlpv__scn_fail(c, sp, SP, "too many speeds (%d, at most %d)", k, MLPV_MAX_SPEEDS);
        int i = 0;
        for (const cJSON *e = sp->child; e; e = e->next, i++) {
            char pi[160];
            mlpv__scn_path_index(pi, sizeof pi, SP, i);
            if ((st = mlpv__scn_check_number(c, e, pi, MLPV_SCN_POSITIVE, &a->speeds[i]))) return st;
        }
        a->nspeeds = k;
    }
    if ((st = parse_channels(c, sec, "inputs", 1, p, a->inputs, &a->ninputs)) ||
        (st = parse_channels(c, sec, "outputs", 0, p, a->outputs, &a->noutputs)) ||
        (st = parse_compute(c, sec, a)) ||
        (st = mlpv__scn_get_int(c, sec, P, "modes", 0, 1, p->cont->nmodes, 0, &v)))
        return st;
    a->modes = (int)v;
    if ((st = mlpv__scn_get_int(c, sec, P, "knots", 0, 2, 1000, 5, &v))) return st;
    a->knots = (int)v;
    const cJSON *sm = cJSON_GetObjectItemCaseSensitive(sec, "stream");
    if (sm) {
        const char *SP = "analyze.stream";
        if ((st = mlpv__scn_check_object(c, sm, SP)) ||
            (st = mlpv__scn_check_keys(c, sm, SP, STREAM_KEYS, NULL, "analyze.stream")) ||
            (st = mlpv__scn_get_number(c, sm, SP, "spacing", MLPV_SCN_REQUIRED | MLPV_SCN_POSITIVE,
                                      0, &a->stream_spacing, NULL)))
            return st;
    }
    const cJSON *rt = cJSON_GetObjectItemCaseSensitive(sec, "rate");
    if (rt) {
        if ((st = mlpv__scn_pair(c, rt, "analyze.rate", 0, a->rate))) return st;
        a->rate_given = 1;
    }
    /* nonlinear elements: where the frozen analysis linearises them (default: at rest) */
    const cJSON *la = cJSON_GetObjectItemCaseSensitive(sec, "linearize_at");
    if (la && (st = mlpv__scn_linearize_at(c, la, "analyze.linearize_at", s->plant))) return st;
    return MLPV_OK;
}

/* ---- the document ------------------------------------------------------------------ */

/* Default name: the origin's file name without its extension; "scenario" for text. */
static void default_name(const char *origin, char *name, size_t size)
{
    if (!origin || !origin[0] || origin[0] == '<') {
        snprintf(name, size, "scenario");
        return;
    }
    const char *b = strrchr(origin, '/');
    b = b ? b + 1 : origin;
    const char *dot = strrchr(b, '.');
    size_t n = dot && dot != b ? (size_t)(dot - b) : strlen(b);
    if (!n) {
        snprintf(name, size, "scenario");
        return;
    }
    while (n > 0 && *b == '.') /* ".hidden.json": no hidden folder */
        b++, n--;
    if (n >= size) n = size - 1;
    memcpy(name, b, n);
    name[n] = '\0';
    /* the rules of an explicit name: no control character, no '\\' */
    for (unsigned char *q = (unsigned char *)name; *q;) {
        int k = *q == '\\' ? 1 : mlpv__control_bytes(q);
        if (!k) q++;
        while (k-- > 0) *q++ = '_';
    }
    if (!name[0]) snprintf(name, size, "scenario");
}

static void origin_dir(const char *origin, char *dir, size_t size)
{
    dir[0] = '\0';
    if (!origin || origin[0] == '<') return;
    const char *sl = strrchr(origin, '/');
    if (!sl) return;
    size_t n = sl == origin ? 1 : (size_t)(sl - origin);
    if (n >= size) n = size - 1;
    memcpy(dir, origin, n);
    dir[n] = '\0';
}

static mlpv_status parse_top(mlpv__scn_ctx *c, cJSON *root, const char *origin, mlpv_scenario *s)
{
    mlpv_status st;
    if ((st = mlpv__scn_check_keys(c, root, "", TOP_KEYS, NULL, "a scenario"))) return st;
    const char *name;
    if ((st = mlpv__scn_get_string(c, root, "", "name", 0, NULL, NULL, NULL, &name))) return st;
    if (name) {
        const cJSON *nn = cJSON_GetObjectItemCaseSensitive(root, "name");
        if (!name[0]) return mlpv__scn_fail(c, nn, "name", "must not be empty");
        if (strlen(name) >= sizeof s->name)
            return mlpv__scn_fail(c, nn, "name", "is too long (at most %d characters)",
                                 (int)sizeof s->name - 1);
        /* it names the default output folder out/<name> and titles every plot */
        if (strchr(name, '/') || strchr(name, '\\'))
            return mlpv__scn_fail(c, nn, "name", "must not contain '/' or '\\'");
        if (name[0] == '.')
            return mlpv__scn_fail(c, nn, "name", "must not start with '.' (a hidden or odd folder)");
        for (const unsigned char *q = (const unsigned char *)name; *q; q++)
            if (mlpv__control_bytes(q))
                return mlpv__scn_fail(c, nn, "name",
                                      "must not contain control characters (byte %d is 0x%02x)",
                                      (int)(q - (const unsigned char *)name) + 1, *q);
        snprintf(s->name, sizeof s->name, "%s", name);
    } else {
        default_name(origin, s->name, sizeof s->name);
    }
    if ((st = mlpv__scn_get_number(c, root, "", "gravity", MLPV_SCN_NONNEG, 9.81, &s->gravity,
                                  NULL)) ||
        (st = mlpv__scn_rail_select(c, root, s)) || /* scenario_rail.c: the train it runs */
        (st = mlpv__scn_build_plant(c, root, s->gravity, &s->plant)) ||
        (st = mlpv__scn_apply_controller(c, root, &s->plant)) || /* synthesis: the closed loop */
        (st = parse_simulate(c, root, s)) || (st = parse_analyze(c, root, s)))
        return st;
    s->additional_damping = c->added_damping;
    s->additional_damping_span = c->added_damping_span;
    s->additional_damping_given = c->added_damping_given;
    /* tune: kept raw in the document, its contents checked by scenario_control.c */
    const cJSON *tu = cJSON_GetObjectItemCaseSensitive(root, "tune");
    if (tu && (st = mlpv__scn_check_object(c, tu, "tune"))) return st;
    s->has_tune = tu != NULL;
    if (!c->skip_sweep && (st = mlpv__scn_parse_sweep(c, root, s))) return st; /* scenario_sweep.c */
    if ((st = mlpv__scn_rail_cases(c, s))) return st;
    if ((st = mlpv__scn_check_synthesize(c, root, s))) return st; /* scenario_synthesize.c */
    return mlpv__scn_check_tune(c, root, s); /* scenario_control.c */
}

static mlpv_status parse_text(const char *text, const char *origin, const char *const *sets,
                              int nsets, int skip_sweep, mlpv_scenario **out, mlpv_error *err)
{
    mlpv_status st;
    mlpv__scn_ctx c;
    memset(&c, 0, sizeof c);
    c.err = err;
    c.skip_sweep = skip_sweep;
    char *buf = NULL;
    cJSON *root = NULL;
    mlpv_scenario *s = NULL;
    mlpv_error_clear(err);
    if (!out) return MLPV_FAIL(err, MLPV_EINVAL, "out is NULL");
    *out = NULL;
    if (!text) return MLPV_FAIL(err, MLPV_EINVAL, "text is NULL");
    if (nsets < 0 || (nsets > 0 && !sets))
        return MLPV_FAIL(err, MLPV_EINVAL, "bad --set list (%d entries)", nsets);
    if (origin && origin[0] != '<' && strlen(origin) >= sizeof c.dir)
        return MLPV_FAIL(err, MLPV_EINVAL, "the scenario's file name is too long (%zu bytes, at most %zu)",
                         strlen(origin), sizeof c.dir - 1);
    origin_dir(origin, c.dir, sizeof c.dir);
    size_t len = strlen(text);
    buf = malloc(len + 1);
    if (!buf) return MLPV_FAIL(err, MLPV_ENOMEM, "scenario text");
    memcpy(buf, text, len + 1);
    if ((st = mlpv_json_strip_comments(buf, err)) || (st = mlpv__scn_parse_tree(&c, buf, &root)))
        goto done;
    if (!cJSON_IsObject(root)) {
        st = mlpv__scn_fail(&c, root, "", "a scenario must be a JSON object (got %s)",
                           mlpv__scn_type_name(root));
        goto done;
    }
    if ((st = mlpv__scn_check_duplicates(&c, root, ""))) goto done;
    for (int i = 0; i < nsets; i++)
        if ((st = mlpv__scn_apply_set(&c, root, sets[i]))) goto done;
    s = calloc(1, sizeof *s);
    if (!s) {
        st = MLPV_FAIL(err, MLPV_ENOMEM, "scenario");
        goto done;
    }
    if (origin && origin[0] != '<') snprintf(s->path, sizeof s->path, "%s", origin);
    if ((st = parse_top(&c, root, origin, s))) goto done;
    s->doc = (mlpv_scenario_doc *)root;
    root = NULL;
    *out = s;
    s = NULL;
    if (err) mlpv_error_clear(err);
done:
    mlpv_scenario_free(s);
    cJSON_Delete(root);
    mlpv__scn_ctx_free(&c);
    free(buf);
    return st;
}

mlpv_status mlpv_scenario_parse(const char *text, const char *origin, const char *const *sets,
                                int nsets, mlpv_scenario **out, mlpv_error *err)
{
    return parse_text(text, origin, sets, nsets, 0, out, err);
}

mlpv_status mlpv__scenario_parse_case(const char *text, const char *origin,
                                      const char *const *sets, int nsets, mlpv_scenario **out,
                                      mlpv_error *err)
{
    return parse_text(text, origin, sets, nsets, 1, out, err);
}

mlpv_status mlpv_scenario_load(const char *file, const char *const *sets, int nsets,
                               mlpv_scenario **out, mlpv_error *err)
{
    char *buf = NULL;
    if (out) *out = NULL;
    if (!file) return MLPV_FAIL(err, MLPV_EINVAL, "file is NULL");
    mlpv_status st = mlpv__input_read(file, "scenario", &buf, NULL, err);
    if (!st) st = mlpv_scenario_parse(buf, file, sets, nsets, out, err);
    free(buf);
    return st;
}

void mlpv_scenario_free(mlpv_scenario *s)
{
    if (!s) return;
    mlpv_plant_free(s->plant);
    mlpv__scn_sweep_clear(&s->sweep);
    cJSON_Delete((cJSON *)s->doc);
    free(s);
}
