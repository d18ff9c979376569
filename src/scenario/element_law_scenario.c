/* Scenario: element laws (mlpv/element.h) in the stiffness and damping keys of the
 * vehicle models: a number is a linear law, an object {"law": ...} one of
 * bilinear {bump, rebound}, piecewise {points, interpolation}, bump_stop {base, gap,
 * stiffness}, coulomb {force, smoothing}. Every error names its key's path and line. */
#include "scenario_impl.h"

#include "mlpv/element.h"

#include <stdlib.h>
#include <string.h>

static const char *const LAW_NAMES[] = {"bilinear", "piecewise", "bump_stop", "coulomb", NULL};
static const char *const BILINEAR_KEYS[] = {"law", "bump", "rebound", NULL};
static const char *const PIECEWISE_KEYS[] = {"law", "points", "interpolation", NULL};
static const char *const BUMP_STOP_KEYS[] = {"law", "base", "gap", "stiffness", NULL};
static const char *const COULOMB_KEYS[] = {"law", "force", "smoothing", NULL};
static const char *const INTERPOLATIONS[] = {"pchip", "linear", NULL};

/* "points": [[arg, force], ...], checked here so each error names its point's path. */
static mlpv_status get_points(mlpv__scn_ctx *c, const cJSON *o, const char *P, int spring,
                              int linear, mlpv_law *out)
{
    const cJSON *a = cJSON_GetObjectItemCaseSensitive(o, "points");
    char p[160];
    mlpv__scn_path(p, sizeof p, P, "points");
    mlpv_status st;
    if (!a) return mlpv__scn_fail(c, o, p, "is required");
    if ((st = mlpv__scn_check_array(c, a, p))) return st;
    int n = cJSON_GetArraySize(a);
    if (n < 2 || n > 100000)
        return mlpv__scn_fail(c, a, p, "must have 2..100000 points (got %d)", n);
    double *x = malloc((size_t)n * sizeof *x), *f = malloc((size_t)n * sizeof *f);
    if (!x || !f) {
        st = MLPV_FAIL(c->err, MLPV_ENOMEM, "law table");
        goto done;
    }
    const char *arg = spring ? "deflection" : "velocity";
    int i = 0;
    for (const cJSON *e = a->child; e; e = e->next, i++) {
        char pe[160], px[160], pf[160];
        mlpv__scn_path_index(pe, sizeof pe, p, i);
        if ((st = mlpv__scn_check_array(c, e, pe))) goto done;
        if (cJSON_GetArraySize(e) != 2) {
            st = mlpv__scn_fail(c, e, pe, "must be [%s, force] (got %d numbers)", arg,
                               cJSON_GetArraySize(e));
            goto done;
        }
        mlpv__scn_path_index(px, sizeof px, pe, 0);
        mlpv__scn_path_index(pf, sizeof pf, pe, 1);
        if ((st = mlpv__scn_check_number(c, e->child, px, 0, &x[i])) ||
            (st = mlpv__scn_check_number(c, e->child->next, pf, 0, &f[i])))
            goto done;
        if (i > 0 && !(x[i] > x[i - 1])) {
            st = mlpv__scn_fail(c, e, pe, "%s must increase from point to point (got %g after %g)",
                               arg, x[i], x[i - 1]);
            goto done;
        }
        if (i > 0 && (spring ? !(f[i] > f[i - 1]) : !(f[i] >= f[i - 1]))) {
            st = mlpv__scn_fail(c, e, pe,
                               "not monotone: force %g after %g (a %s's force must %s with its "
                               "%s)",
                               f[i], f[i - 1], spring ? "spring" : "damper",
                               spring ? "increase" : "not decrease", arg);
            goto done;
        }
    }
    st = mlpv__scn_wrap(c, o, P, mlpv_law_piecewise(out, n, x, f, linear, spring, c->err));
done:
    free(x), free(f);
    return st;
}

/* Member `key`: a number (a linear law; `flags` check it as before) or a law object.
 * spring: a stiffness key (else damping). Absent: *given = 0 and a linear law `def`. */
mlpv_status mlpv__scn_get_law(mlpv__scn_ctx *c, const cJSON *obj, const char *P, const char *key,
                             int flags, int spring, double def, mlpv_law *out, int *given)
{
    const cJSON *o = cJSON_GetObjectItemCaseSensitive(obj, key);
    mlpv_law_linear(out, def);
    if (given) *given = o != NULL;
    if (!o || !cJSON_IsObject(o)) {
        double v = def;
        mlpv_status st = mlpv__scn_get_number(c, obj, P, key, flags, def, &v, NULL);
        if (st && o && !cJSON_IsNumber(o)) {
            char p[160];
            mlpv__scn_path(p, sizeof p, P, key);
            return mlpv__scn_fail(c, o, p, "must be a number or a law object (got %s)",
                                 mlpv__scn_type_name(o));
        }
        mlpv_law_linear(out, v);
        return st;
    }
    char p[160], pk[160];
    mlpv__scn_path(p, sizeof p, P, key);
    const char *law;
    mlpv_status st;
    if ((st = mlpv__scn_get_string(c, o, p, "law", MLPV_SCN_REQUIRED, NULL, LAW_NAMES, NULL, &law)))
        return st;
    const int RP = MLPV_SCN_REQUIRED | MLPV_SCN_POSITIVE, RN = MLPV_SCN_REQUIRED | MLPV_SCN_NONNEG;
    int is_spring_law = !strcmp(law, "bump_stop"),
        is_damper_law = !strcmp(law, "bilinear") || !strcmp(law, "coulomb");
    if ((spring && is_damper_law) || (!spring && is_spring_law)) {
        mlpv__scn_path(pk, sizeof pk, p, "law");
        return mlpv__scn_fail(c, cJSON_GetObjectItemCaseSensitive(o, "law"), pk,
                             "\"%s\" is a %s law, and %s is a %s", law,
                             spring ? "damper" : "spring", key, spring ? "spring" : "damper");
    }
    double a1 = 0, a2 = 0, a3 = 0;
    if (!strcmp(law, "bilinear")) {
        if ((st = mlpv__scn_check_keys(c, o, p, BILINEAR_KEYS, NULL, "a bilinear law")) ||
            (st = mlpv__scn_get_number(c, o, p, "bump", RN, 0, &a1, NULL)) ||
            (st = mlpv__scn_get_number(c, o, p, "rebound", RN, 0, &a2, NULL)))
            return st;
        return mlpv__scn_wrap(c, o, p, mlpv_law_bilinear(out, a1, a2, c->err));
    }
    if (!strcmp(law, "bump_stop")) {
        if ((st = mlpv__scn_check_keys(c, o, p, BUMP_STOP_KEYS, NULL, "a bump_stop law")) ||
            (st = mlpv__scn_get_number(c, o, p, "base", RP, 0, &a1, NULL)) ||
            (st = mlpv__scn_get_number(c, o, p, "gap", RP, 0, &a2, NULL)) ||
            (st = mlpv__scn_get_number(c, o, p, "stiffness", RN, 0, &a3, NULL)))
            return st;
        return mlpv__scn_wrap(c, o, p, mlpv_law_bump_stop(out, a1, a2, a3, c->err));
    }
    if (!strcmp(law, "coulomb")) {
        if ((st = mlpv__scn_check_keys(c, o, p, COULOMB_KEYS, NULL, "a coulomb law")) ||
            (st = mlpv__scn_get_number(c, o, p, "force", RN, 0, &a1, NULL)) ||
            (st = mlpv__scn_get_number(c, o, p, "smoothing", RP, 0, &a2, NULL)))
            return st;
        return mlpv__scn_wrap(c, o, p, mlpv_law_coulomb(out, a1, a2, c->err));
    }
    const char *interp;
    if ((st = mlpv__scn_check_keys(c, o, p, PIECEWISE_KEYS, NULL, "a piecewise law")) ||
        (st = mlpv__scn_get_string(c, o, p, "interpolation", 0, "pchip", INTERPOLATIONS, NULL,
                                  &interp)))
        return st;
    return get_points(c, o, p, spring, !strcmp(interp, "linear"), out);
}

int mlpv__scn_any_law(const cJSON *obj, const char *const *keys)
{
    for (; *keys; keys++)
        if (cJSON_IsObject(cJSON_GetObjectItemCaseSensitive(obj, *keys))) return 1;
    return 0;
}

void mlpv__scn_clear_laws(mlpv_law *l, int n)
{
    for (int i = 0; i < n; i++)
        mlpv_law_clear(&l[i]);
}

const char *const MLPV__SCN_AXLE_LAW_KEYS[] = {"suspension_stiffness", "suspension_damping",
                                              "tyre_stiffness", "tyre_damping", NULL};

/* The quarter-car keys of obj as laws (tyre_damping optional, 0). */
mlpv_status mlpv__scn_get_axle_laws(mlpv__scn_ctx *c, const cJSON *obj, const char *P, mlpv_law l[4])
{
    const int R = MLPV_SCN_REQUIRED, POS = MLPV_SCN_POSITIVE, NN = MLPV_SCN_NONNEG;
    for (int i = 0; i < 4; i++)
        mlpv_law_linear(&l[i], 0);
    mlpv_status st;
    if ((st = mlpv__scn_get_law(c, obj, P, "suspension_stiffness", R | POS, 1, 0, &l[0], NULL)) ||
        (st = mlpv__scn_get_law(c, obj, P, "suspension_damping", R | NN, 0, 0, &l[1], NULL)) ||
        (st = mlpv__scn_get_law(c, obj, P, "tyre_stiffness", R | POS, 1, 0, &l[2], NULL)) ||
        (st = mlpv__scn_get_law(c, obj, P, "tyre_damping", NN, 0, 0, &l[3], NULL)))
        mlpv__scn_clear_laws(l, 4);
    return st;
}

/* analyze.linearize_at: [{"vehicle": i, "element": name, "deflection": d, "rate": v}, ...];
 * "vehicle" (0-based, counted after a platoon is expanded) may be left out: every vehicle
 * with that element. */
mlpv_status mlpv__scn_linearize_at(mlpv__scn_ctx *c, const cJSON *node, const char *path,
                                  mlpv_plant *p)
{
    static const char *const KEYS[] = {"vehicle", "element", "deflection", "rate", NULL};
    mlpv_status st;
    if ((st = mlpv__scn_check_array(c, node, path))) return st;
    int i = 0;
    for (const cJSON *e = node->child; e; e = e->next, i++) {
        char pe[160];
        mlpv__scn_path_index(pe, sizeof pe, path, i);
        const char *name;
        long veh = -1;
        double d, v;
        if ((st = mlpv__scn_check_object(c, e, pe)) ||
            (st = mlpv__scn_check_keys(c, e, pe, KEYS, NULL, "a linearisation point")) ||
            (st = mlpv__scn_get_int(c, e, pe, "vehicle", 0, 0, p->nveh - 1, -1, &veh)) ||
            (st = mlpv__scn_get_string(c, e, pe, "element", MLPV_SCN_REQUIRED, NULL, NULL, NULL,
                                      &name)) ||
            (st = mlpv__scn_get_number(c, e, pe, "deflection", MLPV_SCN_REQUIRED, 0, &d, NULL)) ||
            (st = mlpv__scn_get_number(c, e, pe, "rate", MLPV_SCN_REQUIRED, 0, &v, NULL)))
            return st;
        int found = 0;
        for (int k = 0; k < p->nveh; k++) {
            if (veh >= 0 && k != veh) continue;
            mlpv_element *el = mlpv_vehicle_element(&p->veh[k], name);
            if (!el) continue;
            el->lin_set = 1, el->lin_delta = d, el->lin_rate = v;
            found++;
        }
        if (!found) {
            char pk[160];
            mlpv__scn_path(pk, sizeof pk, pe, "element");
            return mlpv__scn_fail(c, cJSON_GetObjectItemCaseSensitive(e, "element"), pk,
                                 "no vehicle%s has a nonlinear element \"%s\" (only elements "
                                 "with a law object can be linearised elsewhere)",
                                 veh >= 0 ? " of that index" : "", name);
        }
    }
    return MLPV_OK;
}
