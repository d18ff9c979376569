/* Controller laws: names, the gains each law offers on a vehicle, and the controller's
 * parameter layout (suspension sets x knots x gains, then the structure's entries). */
#include "synth_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const char *const SUSP_NAMES[] = {"none",           "passive",        "skyhook", "groundhook",
                                         "state_feedback", "bridge_feedback", NULL};
static const char *const STRUCT_NAMES[] = {"none", "velocity_feedback", "dynamic", NULL};

const char *mlpv_susp_law_name(mlpv_susp_law l)
{
    return l >= MLPV_SUSP_NONE && l <= MLPV_SUSP_BRIDGE_FEEDBACK ? SUSP_NAMES[l] : "?";
}

int mlpv_susp_law_parse(const char *name)
{
    for (int i = 1; name && SUSP_NAMES[i]; i++)
        if (!strcmp(name, SUSP_NAMES[i])) return i;
    return -1;
}

const char *mlpv_struct_law_name(mlpv_struct_law l)
{
    return l >= MLPV_STRUCT_NONE && l <= MLPV_STRUCT_DYNAMIC ? STRUCT_NAMES[l] : "?";
}

int mlpv_struct_law_parse(const char *name)
{
    for (int i = 1; name && STRUCT_NAMES[i]; i++)
        if (!strcmp(name, STRUCT_NAMES[i])) return i;
    return -1;
}

static int is_suspended(const mlpv_vehicle *v)
{
    return mlpv__synth_vehicle_kind(v) != 0;
}

static int add_name(char (*names)[MLPV_SYNTH_NAME], int n, int max, const char *s)
{
    if (n < max) snprintf(names[n], MLPV_SYNTH_NAME, "%s", s);
    return n + 1;
}

int mlpv_susp_law_gains(mlpv_susp_law law, const mlpv_vehicle *v, char (*names)[MLPV_SYNTH_NAME],
                        int max, mlpv_error *err)
{
    int kind = mlpv__synth_vehicle_kind(v), n = 0;
    if (!kind) {
        MLPV_FAIL(err, MLPV_EINVAL, "suspension laws apply to sprung_mass, quarter_car and half_car "
                                    "vehicles (got %s)", v->model);
        return 0;
    }
    switch (law) {
    case MLPV_SUSP_PASSIVE: n = mlpv__synth_passive_keys(v, names, max); break;
    case MLPV_SUSP_SKYHOOK: n = add_name(names, n, max, "c_sky"); break;
    case MLPV_SUSP_GROUNDHOOK:
        if (kind == MLPV_SYNTH_SPRUNG) {
            MLPV_FAIL(err, MLPV_EINVAL, "groundhook needs an axle: quarter_car or half_car (got %s)",
                      v->model);
            return 0;
        }
        n = add_name(names, n, max, "c_gnd");
        break;
    case MLPV_SUSP_STATE_FEEDBACK:
        for (int a = 0; a < (kind == MLPV_SYNTH_HALF ? 2 : 1); a++)
            for (int i = 0; i < v->ns; i++) {
                char s[MLPV_SYNTH_NAME];
                snprintf(s, sizeof s, "%sk_%.31s", kind != MLPV_SYNTH_HALF ? "" : a ? "rear." : "front.",
                         v->state_name[i]);
                n = add_name(names, n, max, s);
            }
        break;
    case MLPV_SUSP_BRIDGE_FEEDBACK: n = add_name(names, n, max, "c_u"); break;
    default: MLPV_FAIL(err, MLPV_EINVAL, "unknown suspension law %d", (int)law); return 0;
    }
    if (n == 0) MLPV_FAIL(err, MLPV_EINVAL, "%s offers no gain on a %s", mlpv_susp_law_name(law), v->model);
    return n < max ? n : max;
}

void mlpv_controller_init(mlpv_controller *k)
{
    memset(k, 0, sizeof *k);
    k->shared = 1;
}

int mlpv_controller_find(const mlpv_controller *k, const char *name)
{
    for (int i = 0; i < k->np; i++)
        if (!strcmp(k->name[i], name)) return i;
    return -1;
}

int mlpv_controller_vehicle_set(const mlpv_controller *k, const mlpv_plant *open, int v, int *set)
{
    if (k->susp == MLPV_SUSP_NONE || v < 0 || v >= open->nveh || !is_suspended(&open->veh[v]))
        return 0;
    int rank = 0;
    for (int i = 0; i < v; i++) rank += is_suspended(&open->veh[i]);
    if (set) *set = k->shared ? 0 : rank;
    return 1;
}

mlpv_status mlpv_controller_set_suspension(mlpv_controller *k, const mlpv_plant *open,
                                           mlpv_susp_law law, int shared, int ngain,
                                           const char *const *gains, int nknots,
                                           const double *knots, mlpv_error *err)
{
    if (!k || !open || (ngain > 0 && !gains)) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    if (k->np > 0) return MLPV_FAIL(err, MLPV_EINVAL, "set the suspension law before the structure's");
    if (ngain < 1 || ngain > MLPV_SYNTH_MAX_GAINS)
        return MLPV_FAIL(err, MLPV_EINVAL, "a suspension law needs 1..%d tuned gains (got %d)",
                         MLPV_SYNTH_MAX_GAINS, ngain);
    if (nknots < 0 || nknots > MLPV_SYNTH_MAX_KNOTS || (nknots > 0 && !knots))
        return MLPV_FAIL(err, MLPV_EINVAL, "schedule: 0..%d knots (got %d)", MLPV_SYNTH_MAX_KNOTS, nknots);
    for (int i = 0; i < nknots; i++)
        if (!isfinite(knots[i]) || (i > 0 && !(knots[i] > knots[i - 1])))
            return MLPV_FAIL(err, MLPV_EINVAL, "schedule knots must be finite and ascending (knot %d)", i + 1);
    char avail[MLPV_SYNTH_MAX_GAINS][MLPV_SYNTH_NAME];
    int nsusp = 0, first = -1;
    for (int v = 0; v < open->nveh; v++) {
        if (!is_suspended(&open->veh[v])) continue;
        if (open->veh[v].nknots > 0)
            return MLPV_FAIL(err, MLPV_EINVAL, "vehicle %d already has a gain schedule", v + 1);
        int na = mlpv_susp_law_gains(law, &open->veh[v], avail, MLPV_SYNTH_MAX_GAINS, err);
        if (na == 0) return MLPV_EINVAL;
        for (int g = 0; g < ngain; g++) {
            int ok = 0;
            for (int a = 0; a < na && !ok; a++) ok = !strcmp(avail[a], gains[g]);
            if (!ok)
                return MLPV_FAIL(err, MLPV_EINVAL, "%s on a %s (vehicle %d) has no gain \"%.40s\"",
                                 mlpv_susp_law_name(law), open->veh[v].model, v + 1, gains[g]);
        }
        if (first < 0) first = v;
        nsusp++;
    }
    if (nsusp == 0)
        return MLPV_FAIL(err, MLPV_EINVAL, "no vehicle has a suspension (sprung_mass, quarter_car or half_car)");
    /* law order, so that parameter names do not depend on the order of the bounds */
    int na = mlpv_susp_law_gains(law, &open->veh[first], avail, MLPV_SYNTH_MAX_GAINS, err), n = 0;
    for (int a = 0; a < na; a++)
        for (int g = 0; g < ngain; g++)
            if (!strcmp(avail[a], gains[g])) {
                memcpy(k->gain[n++], avail[a], MLPV_SYNTH_NAME);
                break;
            }
    if (n != ngain) return MLPV_FAIL(err, MLPV_EINVAL, "a tuned gain is listed twice");
    if (law == MLPV_SUSP_PASSIVE) {
        int fz = 0, kc = 0;
        for (int g = 0; g < n; g++) {
            fz |= !strcmp(k->gain[g], "frequency") || !strcmp(k->gain[g], "damping_ratio");
            kc |= !strcmp(k->gain[g], "stiffness") || !strcmp(k->gain[g], "damping");
        }
        if (fz && kc)
            return MLPV_FAIL(err, MLPV_EINVAL, "passive: tune frequency and damping_ratio, or "
                                               "stiffness and damping, not both pairs");
        for (int g = 0; g < n; g++) {
            const char *own = k->gain[g];
            if (!strncmp(own, "front.", 6)) own += 6;
            else if (!strncmp(own, "rear.", 5)) own += 5;
            for (int h = 0; h < n && own != k->gain[g]; h++)
                if (!strcmp(k->gain[h], own))
                    return MLPV_FAIL(err, MLPV_EINVAL, "passive: \"%s\" (both axles) and \"%s\" set the "
                                                       "same element", own, k->gain[g]);
            if (nknots > 0 && strchr(own, '.'))
                return MLPV_FAIL(err, MLPV_EINVAL, "passive: \"%s\" is a nonlinear law's parameter, "
                                                   "which cannot be scheduled", k->gain[g]);
        }
    }
    int nsets = shared ? 1 : nsusp, nk = nknots ? nknots : 1;
    if ((long)nsets * nk * n > MLPV_SYNTH_MAX_PARAMS)
        return MLPV_FAIL(err, MLPV_EINVAL, "too many parameters (%ld, at most %d)", (long)nsets * nk * n,
                         MLPV_SYNTH_MAX_PARAMS);
    k->susp = law, k->shared = shared ? 1 : 0, k->ngain = n, k->nsets = nsets, k->nknots = nknots;
    for (int i = 0; i < nknots; i++) k->knots[i] = knots[i];
    int s = 0;
    for (int v = 0; v < open->nveh; v++) {
        if (!is_suspended(&open->veh[v]) || s >= nsets) continue;
        for (int j = 0; j < nk; j++)
            for (int g = 0; g < n; g++) {
                int i = (s * nk + j) * n + g;
                char vs[16] = "", ks[24] = "";
                if (!shared) snprintf(vs, sizeof vs, ".%d", v + 1);
                if (nknots) snprintf(ks, sizeof ks, "@%g", knots[j]);
                snprintf(k->name[i], MLPV_SYNTH_NAME, "%.40s%.8s%.15s", k->gain[g], vs, ks);
                k->value[i] = law == MLPV_SUSP_PASSIVE ? mlpv__synth_passive_value(&open->veh[v], k->gain[g]) : 0;
            }
        s++;
    }
    k->nsusp = k->np = nsets * nk * n;
    return MLPV_OK;
}

mlpv_status mlpv_controller_set_structure(mlpv_controller *k, const mlpv_plant *open,
                                          mlpv_struct_law law, int order, double sensor,
                                          double actuator, mlpv_error *err)
{
    if (!k || !open) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    if (k->structure != MLPV_STRUCT_NONE) return MLPV_FAIL(err, MLPV_EINVAL, "structure law set twice");
    double L = open->cont->length;
    if (!(sensor >= 0 && sensor <= L) || !(actuator >= 0 && actuator <= L))
        return MLPV_FAIL(err, MLPV_EINVAL, "sensor and actuator must be on the span [0, %g] (got %g, %g)",
                         L, sensor, actuator);
    int n = 0;
    if (law == MLPV_STRUCT_VELOCITY_FEEDBACK) {
        order = 0, n = 1;
    } else if (law == MLPV_STRUCT_DYNAMIC) {
        if (order < 1 || order > 4)
            return MLPV_FAIL(err, MLPV_EINVAL, "dynamic controller order must be 1..4 (got %d)", order);
        n = order * order + 2 * order + 1;
    } else {
        return MLPV_FAIL(err, MLPV_EINVAL, "unknown structure law %d", (int)law);
    }
    if (k->np + n > MLPV_SYNTH_MAX_PARAMS)
        return MLPV_FAIL(err, MLPV_EINVAL, "too many parameters (at most %d)", MLPV_SYNTH_MAX_PARAMS);
    k->structure = law, k->order = order, k->sensor = sensor, k->actuator = actuator;
    int i = k->np;
    if (law == MLPV_STRUCT_VELOCITY_FEEDBACK) {
        snprintf(k->name[i], MLPV_SYNTH_NAME, "gain");
        k->value[i++] = 0;
    } else {
        /* start as decoupled first-order lags at the first bridge frequency: an A of zeros
         * would put closed-loop poles at the origin */
        double w1 = sqrt(fabs(open->cont->a21[0]));
        for (int r = 0; r < order; r++)
            for (int c = 0; c < order; c++) {
                snprintf(k->name[i], MLPV_SYNTH_NAME, "A%d%d", r + 1, c + 1);
                k->value[i++] = r == c ? -w1 : 0;
            }
        for (int r = 0; r < order; r++) snprintf(k->name[i], MLPV_SYNTH_NAME, "B%d", r + 1), k->value[i++] = 0;
        for (int r = 0; r < order; r++) snprintf(k->name[i], MLPV_SYNTH_NAME, "C%d", r + 1), k->value[i++] = 0;
        snprintf(k->name[i], MLPV_SYNTH_NAME, "D");
        k->value[i++] = 0;
    }
    k->np = i;
    return MLPV_OK;
}

void mlpv_controller_gains_at(const mlpv_controller *k, int set, double x, double *gains)
{
    int n = k->ngain, nk = k->nknots;
    if (nk == 0) {
        for (int g = 0; g < n; g++) gains[g] = k->value[set * n + g];
        return;
    }
    const double *v = k->value + (size_t)set * nk * n;
    int j = 0;
    double f = 0;
    if (!(x > k->knots[0])) j = 0, f = 0; /* clamped (NaN too) */
    else if (x >= k->knots[nk - 1]) j = nk - 1, f = 0;
    else {
        while (x >= k->knots[j + 1]) j++;
        f = (x - k->knots[j]) / (k->knots[j + 1] - k->knots[j]);
    }
    for (int g = 0; g < n; g++) {
        double a = v[j * n + g], b = f > 0 ? v[(j + 1) * n + g] : a;
        gains[g] = a + f * (b - a);
    }
}
