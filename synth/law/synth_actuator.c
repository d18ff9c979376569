/* Actuator forces along a simulated crossing of a closed loop, recomputed from the states:
 * the plant's own right-hand side gives the contact velocities u' the laws feed back. */
#include "synth_impl.h"

#include "plant_impl.h"

#include <stdlib.h>
#include <string.h>

mlpv_status mlpv_synth_actuator_forces(const mlpv_plant *open, const mlpv_controller *k,
                                       const mlpv_plant *closed, const mlpv_sim_result *res,
                                       double **force, int *nact, mlpv_error *err)
{
    if (!open || !k || !closed || !res || !force || !nact)
        return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    *force = NULL, *nact = 0;
    if (res->nx != closed->nx || res->ncontacts != closed->ncontacts)
        return MLPV_FAIL(err, MLPV_EINVAL, "the simulation is not of this closed loop");
    int na = 0, active = mlpv__synth_is_active(k);
    double G[2][8], h[2][MLPV_MAX_CONTACTS], (*arm)[2] = calloc((size_t)open->nveh + 1, sizeof *arm);
    if (!arm) return MLPV_FAIL(err, MLPV_ENOMEM, "actuator forces");
    for (int v = 0; v < open->nveh; v++) /* the geometry once per vehicle, not per sample */
        if (active && mlpv_controller_vehicle_set(k, open, v, NULL))
            na += mlpv__synth_actuators(&open->veh[v], G, h, arm[v]);
    int jc = k->structure != MLPV_STRUCT_NONE ? closed->ncontacts - 1 : -1;
    na += jc >= 0;
    if (na == 0) {
        free(arm);
        return MLPV_OK;
    }
    int m = closed->ncontacts, nx = closed->nx;
    double *f = calloc((size_t)res->nt * na, sizeof *f), *xdot = malloc((size_t)nx * sizeof *xdot);
    mlpv_plant_work *w = NULL;
    mlpv_status s = MLPV_OK;
    if (!f || !xdot) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "actuator forces");
        goto done;
    }
    if (active && (s = mlpv_plant_work_create(closed, &w, err))) goto done;
    for (int i = 0; i < res->nt; i++) {
        const double *x = res->x + (size_t)i * nx;
        double t = res->t[i];
        int a = 0;
        if (active) mlpv_plant_rhs(closed, w, t, x, res->contact + (size_t)i * m, xdot, NULL);
        for (int v = 0, j = 0; v < open->nveh; j += open->veh[v].nc, v++) {
            int set;
            if (!active || !mlpv_controller_vehicle_set(k, open, v, &set)) continue;
            const mlpv_vehicle *veh = &open->veh[v];
            double pos, g[MLPV_SYNTH_MAX_GAINS], K[2][8], cu[2][MLPV_MAX_CONTACTS];
            mlpv_vehicle_motion(veh, t, &pos, NULL);
            mlpv_controller_gains_at(k, set, pos, g);
            int nva = mlpv__synth_active_terms(k, veh, arm[v], g, K, cu);
            const double *xv = x + closed->veh_offset[v];
            for (int b = 0; b < nva; b++) {
                double y = 0;
                for (int q = 0; q < veh->ns; q++) y += K[b][q] * xv[q];
                for (int c = 0; c < veh->nc; c++) y += cu[b][c] * w->u[j + c];
                f[(size_t)i * na + a++] = -y;
            }
        }
        if (jc >= 0) f[(size_t)i * na + a] = res->W[(size_t)i * m + jc]; /* weightless: W = y */
    }
    *force = f, *nact = na;
    f = NULL;
done:
    free(f), free(xdot), free(arm);
    mlpv_plant_work_free(w);
    return s;
}
