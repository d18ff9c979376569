/* Closing a controller around a plant: suspension laws modify copies of the vehicles,
 * a structural controller is one more (parked, weightless) vehicle; the result is a plant. */
#include "synth_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define AT(M, ld, i, j) (M)[(i) + (j) * (ld)]

int mlpv__synth_is_active(const mlpv_controller *k)
{
    return k->susp != MLPV_SUSP_NONE && k->susp != MLPV_SUSP_PASSIVE;
}

/* Actuator feedback f_a = -(K[a] x + cu[a] u') of a law's gains (see synth.h). */
int mlpv__synth_active_terms(const mlpv_controller *k, const mlpv_vehicle *v, const double arm[2],
                            const double *g, double K[2][8], double cu[2][MLPV_MAX_CONTACTS])
{
    int kind = mlpv__synth_vehicle_kind(v), half = kind == MLPV_SYNTH_HALF, na = half ? 2 : kind ? 1 : 0;
    int body = kind == MLPV_SYNTH_SPRUNG ? 1 : half ? 4 : 2; /* vz; v_b */
    memset(K, 0, 2 * sizeof K[0]);
    memset(cu, 0, 2 * sizeof cu[0]);
    for (int i = 0; i < k->ngain; i++) {
        const char *n = k->gain[i];
        for (int a = 0; a < na; a++) {
            int axle = half ? 6 + a : 3; /* v_f, v_r; v_a */
            if (!strcmp(n, "c_sky")) {
                K[a][body] += g[i];
                if (half) K[a][5] += g[i] * arm[a]; /* body velocity above the axle */
            } else if (!strcmp(n, "c_gnd")) {
                K[a][axle] -= g[i]; /* the axle feels -c_gnd v_a */
            } else if (!strcmp(n, "c_u")) {
                cu[a][half ? a : 0] += g[i];
            } else {
                const char *s = n;
                if (half && !strncmp(s, a ? "rear." : "front.", a ? 5 : 6)) s += a ? 5 : 6;
                else if (half) continue;
                if (strncmp(s, "k_", 2)) continue;
                for (int q = 0; q < v->ns; q++)
                    if (!strcmp(s + 2, v->state_name[q])) K[a][q] += g[i];
            }
        }
    }
    return na;
}

/* The vehicle under the suspension law at gains g (one set, one knot): passive rebuilds
 * it, an active law closes f_a = -(K_a x + cu_a u') through the actuators' G_a and h_a. */
static mlpv_status law_vehicle(const mlpv_controller *k, const mlpv_vehicle *base, const double *g,
                               mlpv_vehicle *out, mlpv_error *err)
{
    if (k->susp == MLPV_SUSP_PASSIVE)
        return mlpv__synth_passive_vehicle(base, k, g, out, err);
    mlpv_status s = mlpv_vehicle_copy(out, base, err);
    if (s) return s;
    int ns = base->ns, nc = base->nc;
    double K[2][8], cu[2][MLPV_MAX_CONTACTS], G[2][8], h[2][MLPV_MAX_CONTACTS], arm[2];
    mlpv__synth_actuators(base, G, h, arm);
    int na = mlpv__synth_active_terms(k, base, arm, g, K, cu);
    for (int a = 0; a < na; a++) {
        for (int i = 0; i < ns; i++) {
            for (int j = 0; j < ns; j++) AT(out->A, ns, i, j) -= G[a][i] * K[a][j];
            for (int c = 0; c < nc; c++) AT(out->B, ns, i, c) -= G[a][i] * cu[a][c];
        }
        for (int c = 0; c < nc; c++) {
            for (int j = 0; j < ns; j++) AT(out->C, nc, c, j) -= h[a][c] * K[a][j];
            for (int d = 0; d < nc; d++) AT(out->D, nc, c, d) -= h[a][c] * cu[a][d];
        }
    }
    return MLPV_OK;
}

static void pack(const mlpv_vehicle *v, double *m)
{
    int ns = v->ns, nc = v->nc;
    memcpy(m, v->A, sizeof(double) * (size_t)(ns * ns));
    memcpy(m + ns * ns, v->B, sizeof(double) * (size_t)(ns * nc));
    memcpy(m + ns * ns + ns * nc, v->C, sizeof(double) * (size_t)(nc * ns));
    memcpy(m + ns * ns + 2 * ns * nc, v->D, sizeof(double) * (size_t)(nc * nc));
}

/* The suspended vehicle of set `set`, scheduled when the controller has knots. */
static mlpv_status suspended_vehicle(const mlpv_controller *k, const mlpv_vehicle *base, int set,
                                     mlpv_vehicle *out, mlpv_error *err)
{
    int n = k->ngain, nk = k->nknots;
    const double *v = k->value + (size_t)set * (nk ? nk : 1) * n;
    mlpv_status s = law_vehicle(k, base, v, out, err);
    if (s || nk == 0) return s;
    int sz = mlpv_vehicle_mats_size(out);
    double *mats = malloc((size_t)nk * sz * sizeof *mats);
    if (!mats) {
        mlpv_vehicle_clear(out);
        return MLPV_FAIL(err, MLPV_ENOMEM, "schedule");
    }
    for (int j = 0; j < nk && !s; j++) {
        mlpv_vehicle at = {0};
        mlpv_error why;
        if (!(s = law_vehicle(k, base, v + (size_t)j * n, &at, &why))) pack(&at, mats + (size_t)j * sz);
        else MLPV_FAIL(err, s, "at the schedule's knot %g: %s", k->knots[j], why.message);
        mlpv_vehicle_clear(&at);
    }
    if (!s) s = mlpv_vehicle_set_schedule(out, nk, k->knots, mats, err);
    free(mats);
    if (s) mlpv_vehicle_clear(out);
    return s;
}

static mlpv_status structure_vehicle(const mlpv_controller *k, mlpv_vehicle *out, mlpv_error *err)
{
    const double *p = k->value + k->nsusp;
    if (k->structure == MLPV_STRUCT_VELOCITY_FEEDBACK)
        return mlpv_vehicle_controller(out, 0, NULL, NULL, NULL, -p[0], k->actuator, k->sensor, err);
    /* One sign for both laws: positive = damping. The force on the bridge is
     * -(C x_k + D v_s), as velocity feedback's is -gain v_s: D = gain is that damper. */
    int n = k->order;
    double A[16], B[4], C[4];
    for (int r = 0; r < n; r++)
        for (int c = 0; c < n; c++) A[r + c * n] = p[r * n + c]; /* named row-major */
    for (int r = 0; r < n; r++) B[r] = p[n * n + r], C[r] = -p[n * n + n + r];
    return mlpv_vehicle_controller(out, n, A, B, C, -p[n * n + 2 * n], k->actuator, k->sensor, err);
}

static mlpv_status close_parts(const mlpv_plant *open, const mlpv_controller *k, mlpv_continuum *cont,
                               mlpv_road *road, mlpv_plant **closed, mlpv_error *err)
{
    if (!open || !k || !closed) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    *closed = NULL;
    int n = open->nveh + (k->structure != MLPV_STRUCT_NONE);
    mlpv_vehicle *veh = calloc((size_t)(n ? n : 1), sizeof *veh);
    if (!veh) return MLPV_FAIL(err, MLPV_ENOMEM, "closed loop");
    mlpv_status s = MLPV_OK;
    int made = 0;
    for (int v = 0; v < open->nveh && !s; v++, made++) {
        int set;
        if (mlpv_controller_vehicle_set(k, open, v, &set))
            s = suspended_vehicle(k, &open->veh[v], set, &veh[v], err);
        else
            s = mlpv_vehicle_copy(&veh[v], &open->veh[v], err);
        if (s) made--;
    }
    if (!s && k->structure != MLPV_STRUCT_NONE) {
        if (!(s = structure_vehicle(k, &veh[n - 1], err))) made++;
    }
    if (!s) s = mlpv_plant_create(cont, veh, n, road, open->gravity, open->contact, closed, err);
    if (s) {
        for (int v = 0; v < made; v++) mlpv_vehicle_clear(&veh[v]);
        free(veh);
    }
    return s;
}

mlpv_status mlpv_synth_close(const mlpv_plant *open, const mlpv_controller *k, mlpv_plant **closed,
                             mlpv_error *err)
{
    if (!open) return MLPV_FAIL(err, MLPV_EINVAL, "plant is NULL");
    return close_parts(open, k, open->cont, open->road, closed, err);
}

void mlpv_synth_closed_free(mlpv_plant *closed)
{
    if (!closed) return;
    closed->cont = NULL, closed->road = NULL; /* borrowed from the open plant */
    mlpv_plant_free(closed);
}

mlpv_status mlpv_synth_close_owned(mlpv_plant **plant, const mlpv_controller *k, mlpv_error *err)
{
    if (!plant || !*plant) return MLPV_FAIL(err, MLPV_EINVAL, "plant is NULL");
    mlpv_plant *open = *plant, *closed = NULL;
    mlpv_status s = close_parts(open, k, open->cont, open->road, &closed, err);
    if (s) return s;
    open->cont = NULL, open->road = NULL; /* handed over to the closed loop */
    mlpv_plant_free(open);
    *plant = closed;
    return MLPV_OK;
}
