/* Scenario: one vehicle object -> a vehicle model with its motion. */
#include "scenario_impl.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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
mlpv_status mlpv_scn_build_vehicle(mlpv_scn_ctx *c, const cJSON *v, const char *P, mlpv_vehicle *out)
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

