/* Scenario sections that make the model: bridge, vehicles, platoon, contact (+ road) -> plant. */
#include "scenario_impl.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_VEHICLES 10000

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
static mlpv_status build_vehicles(mlpv__scn_ctx *c, const cJSON *root, mlpv_vehicle **out, int *nout)
{
    mlpv_status st;
    const cJSON *va = cJSON_GetObjectItemCaseSensitive(root, "vehicles");
    if (!va) return mlpv__scn_fail(c, root, "vehicles", "is required");
    if ((st = mlpv__scn_check_array(c, va, "vehicles"))) return st;
    int ngiven = cJSON_GetArraySize(va);
    if (ngiven < 1) return mlpv__scn_fail(c, va, "vehicles", "must list at least one vehicle");
    if (ngiven > MAX_VEHICLES)
        return mlpv__scn_fail(c, va, "vehicles", "too many vehicles (%d, at most %d)", ngiven,
                             MAX_VEHICLES);
    static const char *const PL_KEYS[] = {"count", "spacing", NULL};
    const cJSON *pl = cJSON_GetObjectItemCaseSensitive(root, "platoon");
    long count = 1;
    double spacing = 0;
    if (pl) {
        if ((st = mlpv__scn_check_object(c, pl, "platoon")) ||
            (st = mlpv__scn_check_keys(c, pl, "platoon", PL_KEYS, NULL, "platoon")) ||
            (st = mlpv__scn_get_int(c, pl, "platoon", "count", MLPV_SCN_REQUIRED, 1, MAX_VEHICLES, 1,
                                   &count)) ||
            (st = mlpv__scn_get_number(c, pl, "platoon", "spacing",
                                      MLPV_SCN_REQUIRED | MLPV_SCN_POSITIVE, 0, &spacing, NULL)))
            return st;
        if (ngiven != 1)
            return mlpv__scn_fail(c, pl, "platoon",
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
        mlpv__scn_path_index(p, sizeof p, "vehicles", i);
        if ((st = mlpv__scn_build_vehicle(c, v, p, &veh[i]))) goto fail;
    }
    for (int k = 1; pl && k < n; k++) {
        const mlpv_vehicle *v0 = &veh[0];
        if ((st = mlpv_vehicle_copy(&veh[k], v0, c->err)) ||
            (st = mlpv_vehicle_set_motion(&veh[k], v0->position - direction(v0) * k * spacing,
                                          v0->speed, v0->acceleration, c->err))) {
            st = mlpv__scn_wrap(c, pl, "platoon", st);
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

mlpv_status mlpv__scn_build_plant(mlpv__scn_ctx *c, const cJSON *root, double gravity,
                                 mlpv_plant **out)
{
    static const char *const LAWS[] = {"bilateral", "unilateral", NULL};
    mlpv_status st;
    mlpv_continuum *cont = NULL;
    mlpv_vehicle *veh = NULL;
    int nveh = 0;
    mlpv_road *road = NULL;
    const char *law;
    c->gravity = gravity;
    if ((st = mlpv__scn_build_bridge(c, root, &cont)) || (st = build_vehicles(c, root, &veh, &nveh)) ||
        (st = mlpv__scn_build_road(c, root, veh, nveh, cont->length, &road)) ||
        (st = mlpv__scn_get_string(c, root, "", "contact", 0, "bilateral", LAWS, NULL, &law)))
        goto fail;
    mlpv_contact_law cl =
        !strcmp(law, "unilateral") ? MLPV_CONTACT_UNILATERAL : MLPV_CONTACT_BILATERAL;
    st = mlpv_plant_create(cont, veh, nveh, road, gravity, cl, out, c->err);
    if (st) {
        st = mlpv__scn_wrap(c, NULL, "", st);
        goto fail;
    }
    return MLPV_OK;
fail:
    mlpv_continuum_free(cont);
    free_vehicles(veh, nveh);
    mlpv_road_free(road);
    return st;
}
