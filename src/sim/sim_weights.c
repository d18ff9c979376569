/* The default absolute tolerances of a simulation: the error weights each integrator step
 * is tested against. */
#include "sim_weights.h"

#include <math.h>
#include <stdlib.h>

#include "defaults.h"
#include "mlpv/continuum.h"

/* the shares of the bridge's and the vehicles' weights in the Adams case (history_weights) */
#define MLPV_SIM_ATOL_BRIDGE_HISTORY 0.1
#define MLPV_SIM_ATOL_VEHICLE_HISTORY 0.3

/* The Adams case, tightened for the time history of the contact forces (issue "perf",
 * item 4; bench/README.md, "Accuracy after entries and exits"). Measured on the paper's
 * platoon at rtol 1e-6: a state's global error is 10-100x its step's local error for the
 * bridge modes (a lightly damped mode keeps what each step leaves it: mode 10 for ~23
 * steps, mode 1 for ~2000) and 5-12x for the vehicles, and the contact forces read the
 * bridge velocity at the contacts (mode 10 and the contact compressions carried the worst
 * rows, 1.78e-6 of the peak force, 8x the force's RMS error). Weights tightened in that
 * proportion: worst force row 3.7e-7, RMS 4.1e-8, 17 % more steps. Tighter vehicle weights
 * (0.1, or the contact spring's compression to rtol * d / k) spoil the stiff-axle limit of
 * tests/sim/test_rail_validation.c (the acceleration's change from k = 1e11 to 1e12). */
static void history_weights(const mlpv_plant *p, double *atol)
{
    for (int i = 0; i < p->ns; i++) atol[i] *= MLPV_SIM_ATOL_BRIDGE_HISTORY;
    for (int i = p->ns; i < p->nx; i++) atol[i] *= MLPV_SIM_ATOL_VEHICLE_HISTORY;
}

/* Absolute tolerances: rtol times the size of each kind of state: the static response of
 * the modes to the total weight at midspan (velocities frequency-scaled), the static
 * compression of the contact elements. Mode n's share is scaled by (w_1/w_n)^2 for its
 * displacement and w_1/w_n for its velocity, so every mode's error in the bridge
 * acceleration is alike (accel = 1: the Adams case, measured on the paper platoon with
 * 10 modes against rtol 1e-10: peak a within 1.2e-5, v 2.5e-8, w 2.1e-7, for 23 % more
 * steps); with many modes (BDF 2) that would triple the steps, so there the scaling is
 * w_1/w_n on displacements only (30 modes: peak a within 1.0e-4, w 5.6e-6). */
void mlpv__sim_atol(const mlpv_plant *p, double rtol, double atol_user, int accel, double *atol)
{
    int N = p->cont->nmodes, ns = p->ns;
    if (atol_user > 0) {
        for (int i = 0; i < p->nx; i++) atol[i] = atol_user;
        return;
    }
    double Wtot = 0, s0max = 0;
    for (int j = 0; j < p->ncontacts; j++) {
        Wtot += p->d[j];
        const mlpv_vehicle *v = &p->veh[p->contact_veh[j]];
        int k = p->contact_local[j];
        if (v->contact_k[k] > 0) s0max = fmax(s0max, p->d[j] / v->contact_k[k]);
    }
    if (Wtot <= 0) Wtot = 1e3;
    double *bw = calloc((size_t)ns, sizeof *bw);
    double S1 = 0, S2 = 0, w1 = sqrt(fabs(p->cont->a11[0] * p->cont->a22[0] - p->cont->a12[0] * p->cont->a21[0]));
    if (bw) {
        p->cont->eval(p->cont, mlpv_continuum_midspan(p->cont), bw, NULL, NULL, NULL);
        for (int n = 0; n < N; n++) {
            const mlpv_continuum *c = p->cont;
            double det = c->a11[n] * c->a22[n] - c->a12[n] * c->a21[n];
            if (det == 0) continue;
            double u = -(c->a22[n] * bw[n] - c->a12[n] * bw[N + n]) / det * Wtot;
            double v = -(-c->a21[n] * bw[n] + c->a11[n] * bw[N + n]) / det * Wtot;
            S1 = fmax(S1, fabs(u));
            S2 = fmax(S2, fabs(v));
        }
        free(bw);
    }
    if (S1 <= 0) S1 = 1e-3;
    S2 = fmax(S2, w1 * S1);
    double Sv = fmax(fmax(s0max, MLPV_SIM_ATOL_VEHICLE_MIN), MLPV_SIM_ATOL_VEHICLE_SHARE * S1);
    for (int i = 0; i < N; i++) { /* mode n's share of an acceleration error ~ w_n^2 q_n */
        const mlpv_continuum *c = p->cont;
        double wn = sqrt(fabs(c->a11[i] * c->a22[i] - c->a12[i] * c->a21[i]));
        double r = wn > w1 ? w1 / wn : 1;
        atol[i] = rtol * S1 * (accel ? r * r : r);
        atol[N + i] = rtol * S2 * (accel ? r : 1);
    }
    for (int i = ns; i < p->nx; i++) atol[i] = rtol * Sv;
    if (accel) history_weights(p, atol);
}
