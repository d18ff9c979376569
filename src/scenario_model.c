/* Scenario sections that make the model: bridge, vehicles, platoon, contact (+ road) -> plant. */
#include "scenario_impl.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_MODES 1000
#define MAX_VEHICLES 10000

/* ---- bridge ------------------------------------------------------------------------ */

static const char *const BRIDGE_MODELS[] = {"simply_supported", NULL};
static const char *const BRIDGE_LATER[] = {"continuous", "modes_table", "complex_modes", NULL};
static const char *const SS_KEYS[] = {"model",           "length",        "mass_per_length", "EI",
                                      "first_frequency", "damping_ratio", "modes",           NULL};
static const char *const SS_LATER[] = {"dampers", NULL};

/* bridge: model (default simply_supported), length, mass_per_length, exactly one of EI and
 * first_frequency, modes (required), damping_ratio (default 0: undamped). */
static mlpv_status build_bridge(mlpv_scn_ctx *c, const cJSON *root, mlpv_continuum **out)
{
    const char *P = "bridge";
    mlpv_status st;
    double *damp = NULL;
    const cJSON *b = cJSON_GetObjectItemCaseSensitive(root, P);
    if (!b) return mlpv_scn_fail(c, root, P, "is required");
    if ((st = mlpv_scn_check_object(c, b, P))) return st;
    const char *model;
    double L, mu, EI, f1;
    int has_ei, has_f1;
    long modes;
    if ((st = mlpv_scn_get_string(c, b, P, "model", 0, "simply_supported", BRIDGE_MODELS,
                                  BRIDGE_LATER, &model)) ||
        (st = mlpv_scn_check_keys(c, b, P, SS_KEYS, SS_LATER, "a simply_supported bridge")) ||
        (st = mlpv_scn_get_number(c, b, P, "length", MLPV_SCN_REQUIRED | MLPV_SCN_POSITIVE, 0, &L,
                                  NULL)) ||
        (st = mlpv_scn_get_number(c, b, P, "mass_per_length", MLPV_SCN_REQUIRED | MLPV_SCN_POSITIVE,
                                  0, &mu, NULL)) ||
        (st = mlpv_scn_get_number(c, b, P, "EI", MLPV_SCN_POSITIVE, 0, &EI, &has_ei)) ||
        (st =
             mlpv_scn_get_number(c, b, P, "first_frequency", MLPV_SCN_POSITIVE, 0, &f1, &has_f1)) ||
        (st = mlpv_scn_get_int(c, b, P, "modes", MLPV_SCN_REQUIRED, 1, MAX_MODES, 0, &modes)))
        return st;
    if (has_ei && has_f1)
        return mlpv_scn_fail(c, cJSON_GetObjectItemCaseSensitive(b, "first_frequency"),
                             "bridge.first_frequency", "give EI or first_frequency, not both");
    if (!has_ei && !has_f1)
        return mlpv_scn_fail(c, b, P, "needs EI or first_frequency (exactly one)");

    const cJSON *dr = cJSON_GetObjectItemCaseSensitive(b, "damping_ratio");
    int nd = 1;
    damp = calloc((size_t)modes, sizeof *damp);
    if (!damp) return MLPV_FAIL(c->err, MLPV_ENOMEM, "damping ratios");
    if (dr && cJSON_IsArray(dr)) {
        nd = cJSON_GetArraySize(dr);
        if (nd != modes) {
            st = mlpv_scn_fail(c, dr, "bridge.damping_ratio",
                               "must have one entry per mode (%ld), got %d", modes, nd);
            goto done;
        }
        int i = 0;
        for (const cJSON *e = dr->child; e; e = e->next, i++) {
            char p[160];
            mlpv_scn_path_index(p, sizeof p, "bridge.damping_ratio", i);
            if ((st = mlpv_scn_check_number(c, e, p, MLPV_SCN_RATIO, &damp[i]))) goto done;
        }
    } else if (dr && !cJSON_IsNumber(dr)) {
        st = mlpv_scn_fail(c, dr, "bridge.damping_ratio",
                           "must be a number or an array of numbers (got %s)",
                           mlpv_scn_type_name(dr));
        goto done;
    } else if (dr) {
        if ((st = mlpv_scn_check_number(c, dr, "bridge.damping_ratio", MLPV_SCN_RATIO, &damp[0])))
            goto done;
    }
    st = mlpv_continuum_simply_supported(L, mu, has_ei ? EI : 0, has_f1 ? f1 : 0, damp, nd,
                                         (int)modes, out, c->err);
    st = mlpv_scn_wrap(c, b, P, st);
done:
    free(damp);
    return st;
}

/* ---- vehicles ---------------------------------------------------------------------- */

static const char *const VEH_MODELS[] = {"force", "sprung_mass", "quarter_car", NULL};
static const char *const VEH_LATER[] = {"half_car", "state_space", NULL};
static const char *const FORCE_KEYS[] = {"model",        "position", "speed",
                                         "acceleration", "mass",     NULL};
static const char *const SPRUNG_KEYS[] = {"model",         "position",  "speed",   "acceleration",
                                          "mass",          "stiffness", "damping", "frequency",
                                          "damping_ratio", NULL};
static const char *const QC_KEYS[] = {"model",
                                      "position",
                                      "speed",
                                      "acceleration",
                                      "body_mass",
                                      "axle_mass",
                                      "suspension_stiffness",
                                      "suspension_damping",
                                      "tyre_stiffness",
                                      "tyre_damping",
                                      NULL};

static mlpv_status build_sprung(mlpv_scn_ctx *c, const cJSON *v, const char *P, mlpv_vehicle *out)
{
    const int R = MLPV_SCN_REQUIRED;
    mlpv_status st;
    double m, k, cc, f, z;
    int has_k, has_c, has_f, has_z;
    if ((st = mlpv_scn_get_number(c, v, P, "mass", R | MLPV_SCN_POSITIVE, 0, &m, NULL)) ||
        (st = mlpv_scn_get_number(c, v, P, "stiffness", MLPV_SCN_POSITIVE, 0, &k, &has_k)) ||
        (st = mlpv_scn_get_number(c, v, P, "damping", MLPV_SCN_NONNEG, 0, &cc, &has_c)) ||
        (st = mlpv_scn_get_number(c, v, P, "frequency", MLPV_SCN_POSITIVE, 0, &f, &has_f)) ||
        (st = mlpv_scn_get_number(c, v, P, "damping_ratio", MLPV_SCN_RATIO, 0, &z, &has_z)))
        return st;
    int physical = has_k || has_c, modal = has_f || has_z;
    char p[160];
    if (physical && modal) {
        const char *key = has_f ? "frequency" : "damping_ratio";
        mlpv_scn_path(p, sizeof p, P, key);
        return mlpv_scn_fail(c, cJSON_GetObjectItemCaseSensitive(v, key), p,
                             "give stiffness and damping, or frequency and damping_ratio, not a "
                             "mix");
    }
    if (!physical && !modal)
        return mlpv_scn_fail(c, v, P,
                             "a sprung_mass needs stiffness and damping, or frequency and "
                             "damping_ratio");
    if (physical && (!has_k || !has_c)) {
        mlpv_scn_path(p, sizeof p, P, has_k ? "damping" : "stiffness");
        return mlpv_scn_fail(c, v, p, "is required with %s", has_k ? "stiffness" : "damping");
    }
    if (modal && (!has_f || !has_z)) {
        mlpv_scn_path(p, sizeof p, P, has_f ? "damping_ratio" : "frequency");
        return mlpv_scn_fail(c, v, p, "is required with %s", has_f ? "frequency" : "damping_ratio");
    }
    st = physical ? mlpv_vehicle_sprung_mass(out, m, k, cc, c->err)
                  : mlpv_vehicle_sprung_mass_freq(out, m, f, z, c->err);
    return mlpv_scn_wrap(c, v, P, st);
}

static mlpv_status build_quarter(mlpv_scn_ctx *c, const cJSON *v, const char *P, mlpv_vehicle *out)
{
    const int R = MLPV_SCN_REQUIRED, POS = MLPV_SCN_POSITIVE, NN = MLPV_SCN_NONNEG;
    mlpv_status st;
    double mb, ma, ks, cs, kt, ct;
    if ((st = mlpv_scn_get_number(c, v, P, "body_mass", R | POS, 0, &mb, NULL)) ||
        (st = mlpv_scn_get_number(c, v, P, "axle_mass", R | POS, 0, &ma, NULL)) ||
        (st = mlpv_scn_get_number(c, v, P, "suspension_stiffness", R | POS, 0, &ks, NULL)) ||
        (st = mlpv_scn_get_number(c, v, P, "suspension_damping", R | NN, 0, &cs, NULL)) ||
        (st = mlpv_scn_get_number(c, v, P, "tyre_stiffness", R | POS, 0, &kt, NULL)) ||
        (st = mlpv_scn_get_number(c, v, P, "tyre_damping", NN, 0, &ct, NULL)))
        return st;
    return mlpv_scn_wrap(c, v, P, mlpv_vehicle_quarter_car(out, mb, ma, ks, cs, kt, ct, c->err));
}

/* One vehicle: its model's keys, then the motion. A vehicle must move: speed or
 * acceleration must be non-zero (a parked load has no crossing to simulate or analyse). */
static mlpv_status build_vehicle(mlpv_scn_ctx *c, const cJSON *v, const char *P, mlpv_vehicle *out)
{
    mlpv_status st;
    const char *model;
    if ((st = mlpv_scn_check_object(c, v, P)) ||
        (st = mlpv_scn_get_string(c, v, P, "model", MLPV_SCN_REQUIRED, NULL, VEH_MODELS, VEH_LATER,
                                  &model)))
        return st;
    const char *const *keys = !strcmp(model, "force")         ? FORCE_KEYS
                              : !strcmp(model, "sprung_mass") ? SPRUNG_KEYS
                                                              : QC_KEYS;
    char what[48];
    snprintf(what, sizeof what, "a %s", model);
    double x0, speed, acc;
    if ((st = mlpv_scn_check_keys(c, v, P, keys, NULL, what)) ||
        (st = mlpv_scn_get_number(c, v, P, "position", MLPV_SCN_REQUIRED, 0, &x0, NULL)) ||
        (st = mlpv_scn_get_number(c, v, P, "speed", MLPV_SCN_REQUIRED, 0, &speed, NULL)) ||
        (st = mlpv_scn_get_number(c, v, P, "acceleration", 0, 0, &acc, NULL)))
        return st;
    if (speed == 0 && acc == 0) {
        char p[160];
        mlpv_scn_path(p, sizeof p, P, "speed");
        return mlpv_scn_fail(c, cJSON_GetObjectItemCaseSensitive(v, "speed"), p,
                             "must not be 0 without an acceleration (the vehicle never moves)");
    }
    if (!strcmp(model, "force")) {
        double m;
        if ((st = mlpv_scn_get_number(c, v, P, "mass", MLPV_SCN_REQUIRED | MLPV_SCN_POSITIVE, 0, &m,
                                      NULL)))
            return st;
        st = mlpv_scn_wrap(c, v, P, mlpv_vehicle_force(out, m, c->err));
    } else if (!strcmp(model, "sprung_mass")) {
        st = build_sprung(c, v, P, out);
    } else {
        st = build_quarter(c, v, P, out);
    }
    if (st) return st;
    return mlpv_scn_wrap(c, v, P, mlpv_vehicle_set_motion(out, x0, speed, acc, c->err));
}

static double direction(const mlpv_vehicle *v)
{
    if (v->speed != 0) return v->speed > 0 ? 1 : -1;
    return v->acceleration >= 0 ? 1 : -1;
}

static void free_vehicles(mlpv_vehicle *veh, int n)
{
    if (!veh) return;
    for (int i = 0; i < n; i++)
        mlpv_vehicle_clear(&veh[i]);
    free(veh);
}

/* vehicles[] and platoon {count, spacing}: vehicles[0] repeated `count` times in all, each
 * `spacing` behind the previous one (behind = against its direction of travel). */
static mlpv_status build_vehicles(mlpv_scn_ctx *c, const cJSON *root, mlpv_vehicle **out, int *nout)
{
    mlpv_status st;
    const cJSON *va = cJSON_GetObjectItemCaseSensitive(root, "vehicles");
    if (!va) return mlpv_scn_fail(c, root, "vehicles", "is required");
    if ((st = mlpv_scn_check_array(c, va, "vehicles"))) return st;
    int ngiven = cJSON_GetArraySize(va);
    if (ngiven < 1) return mlpv_scn_fail(c, va, "vehicles", "must list at least one vehicle");
    if (ngiven > MAX_VEHICLES)
        return mlpv_scn_fail(c, va, "vehicles", "too many vehicles (%d, at most %d)", ngiven,
                             MAX_VEHICLES);
    static const char *const PL_KEYS[] = {"count", "spacing", NULL};
    const cJSON *pl = cJSON_GetObjectItemCaseSensitive(root, "platoon");
    long count = 1;
    double spacing = 0;
    if (pl) {
        if ((st = mlpv_scn_check_object(c, pl, "platoon")) ||
            (st = mlpv_scn_check_keys(c, pl, "platoon", PL_KEYS, NULL, "platoon")) ||
            (st = mlpv_scn_get_int(c, pl, "platoon", "count", MLPV_SCN_REQUIRED, 1, MAX_VEHICLES, 1,
                                   &count)) ||
            (st = mlpv_scn_get_number(c, pl, "platoon", "spacing",
                                      MLPV_SCN_REQUIRED | MLPV_SCN_POSITIVE, 0, &spacing, NULL)))
            return st;
        if (ngiven != 1)
            return mlpv_scn_fail(c, pl, "platoon",
                                 "repeats vehicles[0]: vehicles must then have exactly one "
                                 "entry (got %d)",
                                 ngiven);
    }
    int n = pl ? (int)count : ngiven;
    mlpv_vehicle *veh = calloc((size_t)n, sizeof *veh);
    if (!veh) return MLPV_FAIL(c->err, MLPV_ENOMEM, "vehicles");
    int i = 0;
    for (const cJSON *v = va->child; v; v = v->next, i++) {
        char p[160];
        mlpv_scn_path_index(p, sizeof p, "vehicles", i);
        if ((st = build_vehicle(c, v, p, &veh[i]))) goto fail;
    }
    for (int k = 1; pl && k < n; k++) {
        const mlpv_vehicle *v0 = &veh[0];
        if ((st = mlpv_vehicle_copy(&veh[k], v0, c->err)) ||
            (st = mlpv_vehicle_set_motion(&veh[k], v0->position - direction(v0) * k * spacing,
                                          v0->speed, v0->acceleration, c->err))) {
            st = mlpv_scn_wrap(c, pl, "platoon", st);
            goto fail;
        }
    }
    *out = veh;
    *nout = n;
    return MLPV_OK;
fail:
    free_vehicles(veh, n);
    return st;
}

/* ---- the plant --------------------------------------------------------------------- */

mlpv_status mlpv_scn_build_plant(mlpv_scn_ctx *c, const cJSON *root, double gravity,
                                 mlpv_plant **out)
{
    static const char *const LAWS[] = {"bilateral", "unilateral", NULL};
    mlpv_status st;
    mlpv_continuum *cont = NULL;
    mlpv_vehicle *veh = NULL;
    int nveh = 0;
    mlpv_road *road = NULL;
    const char *law;
    if ((st = build_bridge(c, root, &cont)) || (st = build_vehicles(c, root, &veh, &nveh)) ||
        (st = mlpv_scn_build_road(c, root, veh, nveh, cont->length, &road)) ||
        (st = mlpv_scn_get_string(c, root, "", "contact", 0, "bilateral", LAWS, NULL, &law)))
        goto fail;
    mlpv_contact_law cl =
        !strcmp(law, "unilateral") ? MLPV_CONTACT_UNILATERAL : MLPV_CONTACT_BILATERAL;
    st = mlpv_plant_create(cont, veh, nveh, road, gravity, cl, out, c->err);
    if (st) {
        st = mlpv_scn_wrap(c, NULL, "", st);
        goto fail;
    }
    return MLPV_OK;
fail:
    mlpv_continuum_free(cont);
    free_vehicles(veh, nveh);
    mlpv_road_free(road);
    return st;
}
