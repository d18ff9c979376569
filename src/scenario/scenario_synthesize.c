/* The synthesize section (mlpv/synthesize.h, docs/guide.md "The synthesize section"): kept
 * raw in the document like tune, every key checked when the scenario is loaded, read into
 * a spec on demand. */
#include "mlpv/synthesize.h"

#include "mlpv/lpv.h"
#include "scenario_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A list of channel names at sec.key: strings, 1..MLPV_SYN_MAX_CH, each passing check(). */
typedef mlpv_status (*name_check)(mlpv__scn_ctx *c, const mlpv_plant *p, const cJSON *e, const char *path,
                                  const char *s);

static mlpv_status name_list(mlpv__scn_ctx *c, const cJSON *sec, const char *key, int required,
                             const mlpv_plant *p, name_check check, char (*out)[32], int *n)
{
    char P[64];
    snprintf(P, sizeof P, "synthesize.%s", key);
    const cJSON *a = cJSON_GetObjectItemCaseSensitive(sec, key);
    if (!a) return required ? mlpv__scn_fail_key(c, sec, P, "is required") : MLPV_OK;
    mlpv_status st;
    if ((st = mlpv__scn_check_array(c, a, P))) return st;
    int k = cJSON_GetArraySize(a), i = 0;
    if (k < 1) return mlpv__scn_fail(c, a, P, "must list at least one channel");
    if (k > MLPV_SYN_MAX_CH)
        return mlpv__scn_fail(c, a, P, "too many channels (%d, at most %d)", k, MLPV_SYN_MAX_CH);
    for (const cJSON *e = a->child; e; e = e->next, i++) {
        char pi[160];
        mlpv__scn_path_index(pi, sizeof pi, P, i);
        const cJSON *name = cJSON_IsObject(e) ? cJSON_GetObjectItemCaseSensitive(e, "output") : e;
        if (cJSON_IsObject(e)) mlpv__scn_path(pi, sizeof pi, pi, "output");
        if (!name) return mlpv__scn_fail_key(c, e, pi, "is required");
        if (!cJSON_IsString(name) || !name->valuestring)
            return mlpv__scn_fail(c, name, pi, "must be a string (got %s)", mlpv__scn_type_name(name));
        if (strlen(name->valuestring) >= 32) return mlpv__scn_fail(c, name, pi, "is too long (at most 31 characters)");
        if ((st = check(c, p, name, pi, name->valuestring))) return st;
        snprintf(out[i], 32, "%s", name->valuestring);
    }
    *n = k;
    return MLPV_OK;
}

static mlpv_status channel(mlpv__scn_ctx *c, const mlpv_plant *p, const cJSON *e, const char *path,
                           const char *s, int input)
{
    mlpv_error ce;
    mlpv_error_clear(&ce);
    if (mlpv_lpv_channel_check(p, s, input, &ce)) return mlpv__scn_fail(c, e, path, "%s", ce.message);
    return MLPV_OK;
}

static mlpv_status check_disturbance(mlpv__scn_ctx *c, const mlpv_plant *p, const cJSON *e, const char *path,
                                     const char *s)
{
    return channel(c, p, e, path, s, 1);
}

/* a bridge point channel with one of the prefixes in `kinds` ("wa": w@X or a@X) */
static mlpv_status check_point(mlpv__scn_ctx *c, const mlpv_plant *p, const cJSON *e, const char *path,
                               const char *s, const char *kinds, const char *what)
{
    if (!(s[0] && strchr(kinds, s[0]) && s[1] == '@'))
        return mlpv__scn_fail(c, e, path, "a %s is %s (got \"%s\")", what,
                              kinds[1] == 'a' ? "w@X or a@X" : "v@X or w@X", s);
    return channel(c, p, e, path, s, 0);
}

static mlpv_status check_performance(mlpv__scn_ctx *c, const mlpv_plant *p, const cJSON *e, const char *path,
                                     const char *s)
{
    return check_point(c, p, e, path, s, "wa", "performance output");
}

/* The vehicle V of a suspension channel PREFIX.V ("fsusp.2", "susp.1"), checked against the
 * plant: 0 when s is not of that form. */
static mlpv_status susp_channel(mlpv__scn_ctx *c, const mlpv_plant *p, const cJSON *e, const char *path,
                                const char *s, const char *prefix, int *V)
{
    size_t n = strlen(prefix);
    *V = 0;
    if (strncmp(s, prefix, n) || s[n] != '.') return MLPV_OK;
    char *end = NULL;
    long v = s[n + 1] >= '0' && s[n + 1] <= '9' ? strtol(s + n + 1, &end, 10) : -1;
    if (!end || *end || v < 1 || v > 1000)
        return mlpv__scn_fail(c, e, path, "%s.V needs a vehicle number V (got \"%s\")", prefix, s);
    if (v > p->nveh || !strcmp(p->veh[v - 1].model, "controller"))
        return mlpv__scn_fail(c, e, path, "\"%s\": vehicle %ld is not one of the scenario's 1..%d", s, v,
                              p->nveh - (p->nveh && !strcmp(p->veh[p->nveh - 1].model, "controller")));
    double G[8], h[MLPV_MAX_CONTACTS];
    int q;
    if (!mlpv_lpv_susp_actuator(&p->veh[v - 1], G, h, &q))
        return mlpv__scn_fail(c, e, path, "\"%s\": vehicle %ld (%s) has no suspension with one actuator "
                              "(sprung_mass, quarter_car)", s, v, p->veh[v - 1].model);
    if (p->veh[v - 1].nelem)
        return mlpv__scn_fail(c, e, path, "\"%s\": vehicle %ld has a nonlinear element: the synthesis "
                              "needs a linear suspension", s, v);
    *V = (int)v;
    return MLPV_OK;
}

static mlpv_status check_measurement(mlpv__scn_ctx *c, const mlpv_plant *p, const cJSON *e, const char *path,
                                     const char *s)
{
    int V;
    mlpv_status st = susp_channel(c, p, e, path, s, "susp", &V);
    if (st || V) return st;
    return check_point(c, p, e, path, s, "vw", "measurement (an acceleration would feed the force "
                                               "straight through: D22 != 0), or susp.V");
}

static mlpv_status check_actuator(mlpv__scn_ctx *c, const mlpv_plant *p, const cJSON *e, const char *path,
                                  const char *s)
{
    int V;
    mlpv_status st = susp_channel(c, p, e, path, s, "fsusp", &V);
    if (st || V) return st;
    char *end = NULL;
    double x = s[0] == 'f' && s[1] == '@' ? strtod(s + 2, &end) : NAN;
    if (!end || end == s + 2 || *end || !isfinite(x))
        return mlpv__scn_fail(c, e, path, "an actuator is f@X, a force on the structure at X m, or fsusp.V, "
                              "vehicle V's suspension actuator (got \"%s\")", s);
    if (x < 0 || x > p->cont->length)
        return mlpv__scn_fail(c, e, path, "actuator at %g m is not on the span [0, %g]", x, p->cont->length);
    return MLPV_OK;
}

/* Suspension channels come alone (the controller sits in that vehicle): the actuator
 * fsusp.V and, for output feedback, the one measurement susp.V of the same V. */
static mlpv_status susp_alone(mlpv__scn_ctx *c, const cJSON *sec, char (*act)[32], mlpv_synthesize_spec *s)
{
    int va = 0, vy = 0, nsa = 0, nsy = 0;
    for (int i = 0; i < s->nu; i++)
        if (act[i][0] == 'f' && act[i][1] == 's') va = atoi(act[i] + 6), nsa++;
    for (int i = 0; i < s->ny; i++)
        if (!strncmp(s->y[i], "susp.", 5)) vy = atoi(s->y[i] + 5), nsy++;
    s->susp_vehicle = va;
    if (!nsa && !nsy) return MLPV_OK;
    const char *key = nsa ? "synthesize.measurements" : "synthesize.actuators";
    const cJSON *at = cJSON_GetObjectItemCaseSensitive(sec, nsa ? "measurements" : "actuators");
    if (nsa && (s->nu > 1))
        return mlpv__scn_fail(c, cJSON_GetObjectItemCaseSensitive(sec, "actuators"), "synthesize.actuators",
                              "a suspension actuator comes alone (the controller sits in that vehicle): "
                              "got %d actuators", s->nu);
    if (!nsa) return mlpv__scn_fail(c, at ? at : sec, key, "a susp.V measurement needs the actuator fsusp.V "
                                    "alone (the controller sits in that vehicle)");
    if (s->method == MLPV_SYN_STATE_FEEDBACK && !s->ny) return MLPV_OK;
    if (s->ny != 1 || nsy != 1 || vy != va)
        return mlpv__scn_fail(c, at ? at : sec, key, "the suspension actuator fsusp.%d needs the one "
                              "measurement susp.%d (its stroke) and no other", va, va);
    return MLPV_OK;
}

/* performance[i].weight (entries that are objects) */
static mlpv_status weights(mlpv__scn_ctx *c, const cJSON *sec, mlpv_synthesize_spec *s)
{
    static const char *const KEYS[] = {"output", "weight", NULL};
    const cJSON *a = cJSON_GetObjectItemCaseSensitive(sec, "performance");
    int i = 0;
    mlpv_status st;
    for (const cJSON *e = a ? a->child : NULL; e; e = e->next, i++) {
        s->z_weight[i] = 1;
        if (!cJSON_IsObject(e)) continue;
        char pi[160];
        mlpv__scn_path_index(pi, sizeof pi, "synthesize.performance", i);
        if ((st = mlpv__scn_check_keys(c, e, pi, KEYS, NULL, "a performance output")) ||
            (st = mlpv__scn_get_number(c, e, pi, "weight", MLPV_SCN_POSITIVE, 1, &s->z_weight[i], NULL)))
            return st;
    }
    return MLPV_OK;
}

/* Every vehicle at vehicle 1's constant speed: then X1 fixes every contact. */
static mlpv_status same_motion(mlpv__scn_ctx *c, const cJSON *sec, const mlpv_plant *p)
{
    const mlpv_vehicle *v0 = &p->veh[0];
    for (int v = 0; v < p->nveh; v++) {
        const mlpv_vehicle *v1 = &p->veh[v];
        if (!strcmp(v1->model, "controller")) continue; /* a tuned structure law, parked */
        if (v1->acceleration != 0 || v1->speed != v0->speed)
            return mlpv__scn_fail_key(c, sec, "synthesize",
                                      "needs every vehicle at one constant speed (vehicle 1's grid "
                                      "position then fixes every contact): vehicle %d has speed %g "
                                      "and acceleration %g, vehicle 1 speed %g",
                                      v + 1, v1->speed, v1->acceleration, v0->speed);
    }
    return MLPV_OK;
}

/* sec.key as [lo, hi]: two numbers, lo <= hi (absent: out unchanged, *given 0) */
static mlpv_status pair(mlpv__scn_ctx *c, const cJSON *sec, const char *key, double out[2], int *given)
{
    char P[64];
    snprintf(P, sizeof P, "synthesize.%s", key);
    const cJSON *b = cJSON_GetObjectItemCaseSensitive(sec, key);
    *given = b != NULL;
    return b ? mlpv__scn_pair(c, b, P, 0, out) : MLPV_OK;
}

/* ybasis: "pwl" puts Y(rho) on X's hats, which needs X on hats and no grid point on an interior
 * knot (Y would have two slopes there, the controller no single rate term). */
static mlpv_status y_basis(mlpv__scn_ctx *c, const cJSON *sec, mlpv_synthesize_spec *s)
{
    static const char *const BASES[] = {"constant", "pwl", NULL};
    const char *yb;
    mlpv_status st = mlpv__scn_get_string(c, sec, "synthesize", "ybasis", 0, "constant", BASES, NULL, &yb);
    if (st) return st;
    s->ybasis = !strcmp(yb, "pwl") ? MLPV_LPVNORM_PWL : MLPV_LPVNORM_CONSTANT;
    if (s->ybasis == MLPV_LPVNORM_CONSTANT) return MLPV_OK;
    const cJSON *at = cJSON_GetObjectItemCaseSensitive(sec, "ybasis");
    if (s->method != MLPV_SYN_OUTPUT_FEEDBACK || s->basis != MLPV_LPVNORM_PWL)
        return mlpv__scn_fail(c, at, "synthesize.ybasis", "\"pwl\" needs method \"of\" and basis \"pwl\"");
    for (int j = 1; j < s->knots - 1; j++)
        if ((long)(s->count - 1) * j % (s->knots - 1) == 0)
            return mlpv__scn_fail(c, at, "synthesize.ybasis",
                                  "\"pwl\": grid point %g is knot %d of %d, where Y would have two slopes "
                                  "(choose knots so that no grid point is an interior knot)",
                                  s->from + (s->to - s->from) * j / (s->knots - 1), j + 1, s->knots);
    return MLPV_OK;
}

static mlpv_status section(mlpv__scn_ctx *c, const cJSON *sec, const mlpv_scenario *sc,
                           mlpv_synthesize_spec *s)
{
    static const char *const KEYS[] = {"disturbances", "actuators", "performance", "effort", "noise",
                                       "measurements", "grid", "rate", "modes", "method",
                                       "basis", "knots", "ybasis", "controller_knots", "backoff", "compare",
                                       "compare_bounds", NULL};
    static const char *const GRID_KEYS[] = {"from", "to", "count", NULL};
    static const char *const METHODS[] = {"of", "sf", NULL};
    static const char *const BASES[] = {"constant", "pwl", NULL};
    const char *P = "synthesize";
    const mlpv_plant *p = sc->plant;
    mlpv_status st;
    memset(s, 0, sizeof *s);
    s->from = sc->analyze.from, s->to = sc->analyze.to, s->count = 21;
    s->rate[0] = s->rate[1] = p->veh[0].speed;
    s->effort = 1e-6, s->noise = 1e-6, s->knots = 5, s->backoff = 0.02, s->compare = 1;
    s->compare_bounds[0] = 0, s->compare_bounds[1] = 1e7;
    s->basis = MLPV_LPVNORM_CONSTANT;
    if ((st = mlpv__scn_check_object(c, sec, P)) || (st = mlpv__scn_check_keys(c, sec, P, KEYS, NULL, P)) ||
        (st = same_motion(c, sec, p)))
        return st;
    char act[MLPV_SYN_MAX_CH][32];
    if ((st = name_list(c, sec, "disturbances", 1, p, check_disturbance, s->w, &s->nw)) ||
        (st = name_list(c, sec, "actuators", 1, p, check_actuator, act, &s->nu)) ||
        (st = name_list(c, sec, "performance", 1, p, check_performance, s->z, &s->nz)) ||
        (st = weights(c, sec, s)) ||
        (st = mlpv__scn_get_number(c, sec, P, "effort", MLPV_SCN_NONNEG, 1e-6, &s->effort, NULL)) ||
        (st = mlpv__scn_get_number(c, sec, P, "noise", MLPV_SCN_NONNEG, 1e-6, &s->noise, NULL)))
        return st;
    for (int i = 0; i < s->nu; i++) s->actuator[i] = act[i][1] == '@' ? strtod(act[i] + 2, NULL) : NAN;
    const char *method;
    if ((st = mlpv__scn_get_string(c, sec, P, "method", 0, "of", METHODS, NULL, &method))) return st;
    s->method = !strcmp(method, "sf") ? MLPV_SYN_STATE_FEEDBACK : MLPV_SYN_OUTPUT_FEEDBACK;
    if ((st = name_list(c, sec, "measurements", s->method == MLPV_SYN_OUTPUT_FEEDBACK, p,
                        check_measurement, s->y, &s->ny)) ||
        (st = susp_alone(c, sec, act, s)))
        return st;
    const cJSON *g = cJSON_GetObjectItemCaseSensitive(sec, "grid");
    long v;
    if (g) {
        const char *GP = "synthesize.grid";
        if ((st = mlpv__scn_check_object(c, g, GP)) ||
            (st = mlpv__scn_check_keys(c, g, GP, GRID_KEYS, NULL, GP)) ||
            (st = mlpv__scn_get_number(c, g, GP, "from", 0, s->from, &s->from, NULL)) ||
            (st = mlpv__scn_get_number(c, g, GP, "to", 0, s->to, &s->to, NULL)) ||
            (st = mlpv__scn_get_int(c, g, GP, "count", 0, 1, 1000, 21, &v)))
            return st;
        s->count = (int)v;
        if (s->count > 1 && !(s->to > s->from))
            return mlpv__scn_fail(c, g, GP, "needs from < to for %d points (got %g, %g)", s->count,
                                  s->from, s->to);
    }
    int given;
    if ((st = pair(c, sec, "rate", s->rate, &given))) return st;
    if (given && !(s->rate[0] <= p->veh[0].speed && p->veh[0].speed <= s->rate[1]))
        return mlpv__scn_fail(c, cJSON_GetObjectItemCaseSensitive(sec, "rate"), "synthesize.rate",
                              "must contain vehicle 1's speed %g (got [%g, %g])", p->veh[0].speed, s->rate[0],
                              s->rate[1]);
    const char *basis;
    if ((st = mlpv__scn_get_int(c, sec, P, "modes", 0, 1, p->cont->nmodes, 0, &v))) return st;
    s->modes = (int)v;
    if ((st = mlpv__scn_get_string(c, sec, P, "basis", 0, "constant", BASES, NULL, &basis)) ||
        (st = mlpv__scn_get_int(c, sec, P, "knots", 0, 2, 1000, 5, &v)))
        return st;
    s->basis = !strcmp(basis, "pwl") ? MLPV_LPVNORM_PWL : MLPV_LPVNORM_CONSTANT;
    s->knots = (int)v;
    if ((st = y_basis(c, sec, s)) || (st = mlpv__scn_get_int(c, sec, P, "controller_knots", 0, 2, 1000, 0, &v)))
        return st;
    s->ctrl_knots = (int)v;
    if ((st = mlpv__scn_get_number(c, sec, P, "backoff", MLPV_SCN_NONNEG, 0.02, &s->backoff, NULL)) ||
        (st = mlpv__scn_get_bool(c, sec, P, "compare", 1, &s->compare)) ||
        (st = pair(c, sec, "compare_bounds", s->compare_bounds, &given)))
        return st;
    if (s->backoff > 1) return mlpv__scn_fail(c, cJSON_GetObjectItemCaseSensitive(sec, "backoff"),
                                              "synthesize.backoff", "must be in [0, 1] (got %g)", s->backoff);
    return MLPV_OK;
}

mlpv_status mlpv__scn_check_synthesize(mlpv__scn_ctx *c, const cJSON *root, const mlpv_scenario *sc)
{
    const cJSON *sec = cJSON_GetObjectItemCaseSensitive(root, "synthesize");
    if (!sec) return MLPV_OK;
    mlpv_synthesize_spec *s = malloc(sizeof *s);
    if (!s) return MLPV_FAIL(c->err, MLPV_ENOMEM, "synthesize section");
    mlpv_status st = section(c, sec, sc, s);
    free(s);
    return st;
}

int mlpv_scenario_has_synthesize(const mlpv_scenario *sc)
{
    return sc && sc->doc && cJSON_GetObjectItemCaseSensitive(mlpv__scn_doc_json(sc), "synthesize");
}

mlpv_status mlpv_scenario_synthesize_spec(const mlpv_scenario *sc, mlpv_synthesize_spec *s, mlpv_error *err)
{
    if (!sc || !s) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    if (!mlpv_scenario_has_synthesize(sc)) return MLPV_FAIL(err, MLPV_EINVAL, "the scenario has no synthesize section");
    mlpv__scn_ctx c;
    memset(&c, 0, sizeof c);
    c.err = err;
    mlpv_status st = section(&c, cJSON_GetObjectItemCaseSensitive(mlpv__scn_doc_json(sc), "synthesize"), sc, s);
    mlpv__scn_ctx_free(&c);
    return st;
}
