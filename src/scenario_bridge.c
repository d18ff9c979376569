/* Scenario: the bridge section -> a continuum model. */
#include "scenario_impl.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_MODES 1000

/* ---- bridge ------------------------------------------------------------------------ */

static const char *const BRIDGE_MODELS[] = {"simply_supported", NULL};
static const char *const BRIDGE_LATER[] = {"continuous", "modes_table", "complex_modes", NULL};
static const char *const SS_KEYS[] = {"model",           "length",        "mass_per_length", "EI",
                                      "first_frequency", "damping_ratio", "modes",           NULL};
static const char *const SS_LATER[] = {"dampers", NULL};

/* bridge: model (default simply_supported), length, mass_per_length, exactly one of EI and
 * first_frequency, modes (required), damping_ratio (default 0: undamped). */
mlpv_status mlpv_scn_build_bridge(mlpv_scn_ctx *c, const cJSON *root, mlpv_continuum **out)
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

