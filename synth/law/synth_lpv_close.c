/* A gridded LPV controller as a parked, weightless vehicle scheduled by vehicle 1
 * (mlpv/synth_lpv.h): one contact per actuator and per sensor, the controller's states
 * then one integrator per deflection sensor; or inside a vehicle's suspension. */
#include "mlpv/synth_lpv.h"

#include "mlpv/continuum.h"
#include "synth_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define AT(M, ld, i, j) (M)[(i) + (j) * (ld)]

static mlpv_status check(const mlpv_plant *open, const mlpv_lpv_controller *K, mlpv_error *err)
{
    if (!open || !K || !K->knots || !K->A || !K->B || !K->C || !K->D)
        return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    if (K->npoints < 1 || K->nk < 0 || K->nk > 2000 || K->nu < 1 || K->ny < 1 ||
        K->nu > MLPV_LPV_CTRL_MAX_IO || K->ny > MLPV_LPV_CTRL_MAX_IO)
        return MLPV_FAIL(err, MLPV_EINVAL, "controller sizes: %d points, order %d, %d actuators, "
                         "%d sensors (1..%d each)", K->npoints, K->nk, K->nu, K->ny, MLPV_LPV_CTRL_MAX_IO);
    double L = open->cont->length;
    if (K->susp_vehicle) {
        int V = K->susp_vehicle, q;
        double G[8], h[MLPV_MAX_CONTACTS];
        if (V < 1 || V > open->nveh)
            return MLPV_FAIL(err, MLPV_EINVAL, "suspension controller: vehicle %d is not in 1..%d", V, open->nveh);
        if (!mlpv_lpv_susp_actuator(&open->veh[V - 1], G, h, &q))
            return MLPV_FAIL(err, MLPV_EINVAL, "suspension controller: vehicle %d (%s) has no single "
                             "suspension actuator (sprung_mass, quarter_car)", V, open->veh[V - 1].model);
        if (open->veh[V - 1].nelem || open->veh[V - 1].nknots)
            return MLPV_FAIL(err, MLPV_EINVAL, "suspension controller: vehicle %d has nonlinear elements "
                             "or a schedule", V);
        if (K->nu != 1 || K->ny != 1)
            return MLPV_FAIL(err, MLPV_EINVAL, "suspension controller: one actuator and one stroke sensor "
                             "(got %d, %d)", K->nu, K->ny);
    }
    for (int i = 0; !K->susp_vehicle && i < K->nu + K->ny; i++) {
        double x = i < K->nu ? K->actuator[i] : K->sensor[i - K->nu];
        if (!(x >= 0 && x <= L))
            return MLPV_FAIL(err, MLPV_EINVAL, "%s %d at %g m is not on the span [0, %g]",
                             i < K->nu ? "actuator" : "sensor", i < K->nu ? i + 1 : i - K->nu + 1, x, L);
    }
    for (int k = 0; k < K->npoints; k++)
        if (!isfinite(K->knots[k]) || (k && !(K->knots[k] > K->knots[k - 1])))
            return MLPV_FAIL(err, MLPV_EINVAL, "controller grid: position %d (%g) not finite or not "
                             "ascending", k + 1, K->knots[k]);
    size_t n = (size_t)K->npoints;
    size_t sz[4] = {n * K->nk * K->nk, n * K->nk * K->ny, n * K->nu * K->nk, n * K->nu * K->ny};
    const double *M[4] = {K->A, K->B, K->C, K->D};
    for (int m = 0; m < 4; m++)
        for (size_t i = 0; i < sz[m]; i++)
            if (!isfinite(M[m][i]))
                return MLPV_FAIL(err, MLPV_EINVAL, "controller %c: entry %zu is not finite", "ABCD"[m], i);
    return MLPV_OK;
}

/* Contact c of the vehicle is item order[c]: actuators 0..nu-1, sensors nu..nu+ny-1,
 * ordered by falling position (a parked vehicle's contacts trail its front towards -x). */
static void contact_order(const mlpv_lpv_controller *K, int *order, double *pos)
{
    int n = K->nu + K->ny;
    for (int i = 0; i < n; i++) {
        order[i] = i;
        pos[i] = i < K->nu ? K->actuator[i] : K->sensor[i - K->nu];
    }
    for (int i = 1; i < n; i++) /* insertion sort, stable: few items */
        for (int j = i; j > 0 && pos[order[j]] > pos[order[j - 1]]; j--) {
            int t = order[j];
            order[j] = order[j - 1], order[j - 1] = t;
        }
}

/* The vehicle's A, B, C, D at grid point k (zeroed buffers, ns states, nc contacts). */
static void point_mats(const mlpv_lpv_controller *K, int k, const int *contact_of, int ns, int nc,
                       double *A, double *B, double *C, double *D)
{
    int nk = K->nk, nu = K->nu, ny = K->ny;
    const double *Ak = K->A + (size_t)k * nk * nk, *Bk = K->B + (size_t)k * nk * ny;
    const double *Ck = K->C + (size_t)k * nu * nk, *Dk = K->D + (size_t)k * nu * ny;
    for (int i = 0; i < nk; i++)
        for (int j = 0; j < nk; j++) AT(A, ns, i, j) = AT(Ak, nk, i, j);
    for (int a = 0; a < nu; a++)
        for (int j = 0; j < nk; j++) AT(C, nc, contact_of[a], j) = AT(Ck, nu, a, j);
    int iw = nk; /* the next integrator state */
    for (int s = 0; s < ny; s++) {
        int cs = contact_of[nu + s];
        if (K->sensor_w[s]) { /* y_s = x_w, x_w' = sensed velocity */
            AT(B, ns, iw, cs) = 1;
            for (int i = 0; i < nk; i++) AT(A, ns, i, iw) = AT(Bk, nk, i, s);
            for (int a = 0; a < nu; a++) AT(C, nc, contact_of[a], iw) = AT(Dk, nu, a, s);
            iw++;
        } else {
            for (int i = 0; i < nk; i++) AT(B, ns, i, cs) = AT(Bk, nk, i, s);
            for (int a = 0; a < nu; a++) AT(D, nc, contact_of[a], cs) = AT(Dk, nu, a, s);
        }
    }
    (void)ns;
}

mlpv_status mlpv_lpv_controller_vehicle(const mlpv_plant *open, const mlpv_lpv_controller *K,
                                        mlpv_vehicle *out, mlpv_error *err)
{
    if (!out) return MLPV_FAIL(err, MLPV_EINVAL, "vehicle is NULL");
    memset(out, 0, sizeof *out);
    mlpv_status s = check(open, K, err);
    if (s) return s;
    if (K->susp_vehicle)
        return MLPV_FAIL(err, MLPV_EINVAL, "a suspension controller is not a vehicle of its own "
                         "(mlpv_synth_close_lpv puts it into vehicle %d)", K->susp_vehicle);
    int nc = K->nu + K->ny, nw = 0, order[2 * MLPV_LPV_CTRL_MAX_IO], contact_of[2 * MLPV_LPV_CTRL_MAX_IO];
    double pos[2 * MLPV_LPV_CTRL_MAX_IO], off[2 * MLPV_LPV_CTRL_MAX_IO], share[2 * MLPV_LPV_CTRL_MAX_IO];
    for (int i = 0; i < K->ny; i++) nw += K->sensor_w[i] != 0;
    int ns = K->nk + nw;
    contact_order(K, order, pos);
    for (int c = 0; c < nc; c++) {
        contact_of[order[c]] = c;
        off[c] = pos[order[0]] - pos[order[c]];
        share[c] = c == 0; /* the state_space constructor wants shares summing to 1 */
    }
    size_t msz = (size_t)ns * ns + 2 * (size_t)ns * nc + (size_t)nc * nc;
    double *mats = calloc((size_t)K->npoints * msz + 1, sizeof *mats);
    if (!mats) return MLPV_FAIL(err, MLPV_ENOMEM, "controller vehicle");
    for (int k = 0; k < K->npoints; k++) {
        double *m = mats + (size_t)k * msz;
        point_mats(K, k, contact_of, ns, nc, m, m + (size_t)ns * ns, m + (size_t)ns * ns + (size_t)ns * nc,
                   m + (size_t)ns * ns + 2 * (size_t)ns * nc);
    }
    double *A = mats, *B = A + (size_t)ns * ns, *C = B + (size_t)ns * nc, *D = C + (size_t)ns * nc;
    if (!(s = mlpv_vehicle_state_space(out, ns, nc, A, B, C, D, off, 1.0, share, err))) {
        /* parked and weightless: a controller, never a road contact (mlpv_plant_road_contacts) */
        strcpy(out->model, "controller");
        out->mass = 0;
        for (int c = 0; c < nc; c++) out->static_share[c] = 0;
        for (int i = 0; i < K->nk; i++) snprintf(out->state_name[i], sizeof out->state_name[i], "k%d", i + 1);
        for (int i = K->nk; i < ns; i++)
            snprintf(out->state_name[i], sizeof out->state_name[i], "kw%d", i - K->nk + 1);
        out->position = pos[order[0]];
        out->speed = out->acceleration = 0;
        out->schedule_vehicle = 1;
        if (K->npoints > 1) s = mlpv_vehicle_set_schedule(out, K->npoints, K->knots, mats, err);
        if (s) mlpv_vehicle_clear(out);
    }
    free(mats);
    return s;
}

int mlpv_lpv_susp_actuator(const mlpv_vehicle *v, double G[8], double h[MLPV_MAX_CONTACTS], int *stroke)
{
    double arm[2], G2[2][8], h2[2][MLPV_MAX_CONTACTS];
    int kind = mlpv__synth_vehicle_kind(v);
    if (!(kind == MLPV_SYNTH_SPRUNG || kind == MLPV_SYNTH_QUARTER) || mlpv__synth_actuators(v, G2, h2, arm) != 1)
        return 0;
    const char *name = kind == MLPV_SYNTH_SPRUNG ? "e" : "e_s";
    *stroke = -1;
    for (int i = 0; i < v->ns; i++)
        if (!strcmp(v->state_name[i], name)) *stroke = i;
    memcpy(G, G2[0], sizeof G2[0]);
    memcpy(h, h2[0], sizeof h2[0]);
    return *stroke >= 0;
}

/* Vehicle b with the controller appended at point k, y = e_q (the stroke), u = f:
 *   A' = [A + G D_K e_q', G C_K; B_K e_q', A_K]   B' = [B; 0]
 *   C' = [C + h D_K e_q', h C_K]                  D' = D */
static void susp_point_mats(const mlpv_vehicle *b, const mlpv_lpv_controller *K, int k, const double *G,
                            const double *h, int q, double *A, double *B, double *C, double *D)
{
    int ns = b->ns, nc = b->nc, nk = K->nk, n = ns + nk;
    const double *Ak = K->A + (size_t)k * nk * nk, *Bk = K->B + (size_t)k * nk;
    const double *Ck = K->C + (size_t)k * nk, Dk = K->D[k];
    for (int j = 0; j < ns; j++) {
        for (int i = 0; i < ns; i++) AT(A, n, i, j) = AT(b->A, ns, i, j);
        for (int c = 0; c < nc; c++) AT(C, nc, c, j) = AT(b->C, nc, c, j);
    }
    for (int i = 0; i < ns; i++) AT(A, n, i, q) += G[i] * Dk;
    for (int c = 0; c < nc; c++) AT(C, nc, c, q) += h[c] * Dk;
    for (int j = 0; j < nk; j++) {
        for (int i = 0; i < ns; i++) AT(A, n, i, ns + j) = G[i] * Ck[j];
        for (int i = 0; i < nk; i++) AT(A, n, ns + i, ns + j) = AT(Ak, nk, i, j);
        for (int c = 0; c < nc; c++) AT(C, nc, c, ns + j) = h[c] * Ck[j];
        AT(A, n, ns + j, q) = Bk[j];
    }
    for (int c = 0; c < nc; c++) {
        for (int i = 0; i < ns; i++) AT(B, n, i, c) = AT(b->B, ns, i, c);
        for (int d = 0; d < nc; d++) AT(D, nc, d, c) = AT(b->D, nc, d, c);
    }
}

/* Vehicle V of open holding the controller (a linear state-space vehicle: bilateral). */
static mlpv_status susp_vehicle(const mlpv_plant *open, const mlpv_lpv_controller *K, mlpv_vehicle *out,
                                mlpv_error *err)
{
    const mlpv_vehicle *b = &open->veh[K->susp_vehicle - 1];
    double G[8], h[MLPV_MAX_CONTACTS];
    int q;
    mlpv_lpv_susp_actuator(b, G, h, &q);
    int ns = b->ns + K->nk, nc = b->nc;
    size_t msz = (size_t)ns * ns + 2 * (size_t)ns * nc + (size_t)nc * nc;
    double *mats = calloc((size_t)K->npoints * msz, sizeof *mats);
    if (!mats) return MLPV_FAIL(err, MLPV_ENOMEM, "suspension controller");
    for (int k = 0; k < K->npoints; k++) {
        double *m = mats + (size_t)k * msz;
        susp_point_mats(b, K, k, G, h, q, m, m + (size_t)ns * ns, m + (size_t)ns * ns + (size_t)ns * nc,
                        m + (size_t)ns * ns + 2 * (size_t)ns * nc);
    }
    double *A = mats, *B = A + (size_t)ns * ns, *C = B + (size_t)ns * nc, *D = C + (size_t)ns * nc;
    mlpv_status s = mlpv_vehicle_state_space(out, ns, nc, A, B, C, D, b->offset, b->mass, b->static_share, err);
    if (!s) {
        for (int i = 0; i < b->ns; i++) memcpy(out->state_name[i], b->state_name[i], sizeof out->state_name[i]);
        for (int i = 0; i < K->nk; i++) snprintf(out->state_name[b->ns + i], sizeof out->state_name[0], "k%d", i + 1);
        out->position = b->position, out->speed = b->speed, out->acceleration = b->acceleration;
        memcpy(out->sense_offset, b->sense_offset, sizeof out->sense_offset);
        out->schedule_vehicle = 1;
        if (K->npoints > 1) s = mlpv_vehicle_set_schedule(out, K->npoints, K->knots, mats, err);
        if (s) mlpv_vehicle_clear(out);
    }
    free(mats);
    return s;
}

mlpv_status mlpv_synth_close_lpv(const mlpv_plant *open, const mlpv_lpv_controller *K,
                                 mlpv_plant **closed, mlpv_error *err)
{
    if (!closed) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    *closed = NULL;
    if (!open) return MLPV_FAIL(err, MLPV_EINVAL, "plant is NULL");
    mlpv_status s = K ? check(open, K, err) : MLPV_FAIL(err, MLPV_EINVAL, "controller is NULL");
    if (s) return s;
    int V = K->susp_vehicle, n = open->nveh + !V, made = 0;
    mlpv_vehicle *veh = calloc((size_t)n, sizeof *veh);
    if (!veh) return MLPV_FAIL(err, MLPV_ENOMEM, "closed loop");
    for (int v = 0; v < open->nveh && !s; v++)
        if (!(s = v == V - 1 ? susp_vehicle(open, K, &veh[v], err) : mlpv_vehicle_copy(&veh[v], &open->veh[v], err)))
            made++;
    if (!s && !V && !(s = mlpv_lpv_controller_vehicle(open, K, &veh[n - 1], err))) made++;
    if (!s) s = mlpv_plant_create(open->cont, veh, n, open->road, open->gravity, open->contact, closed, err);
    if (s) {
        for (int v = 0; v < made; v++) mlpv_vehicle_clear(&veh[v]);
        free(veh);
    }
    return s;
}
