/* `mlpv synthesize SCENARIO` as a library call (mlpv/synthesize.h): the synthesis on the
 * (reduced) generalized plant, the controller's frozen closed loop on the full plant, the
 * fixed-structure law tuned on the same weighted channels (synthesize_compare.c), and the
 * three crossings. */
#include "mlpv/synthesize.h"

#include "mlpv/synth.h"
#include "cert_impl.h"
#include "synthesize_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void mlpv_synthesize_run_clear(mlpv_synthesize_run *r)
{
    if (!r) return;
    mlpv_lpvsys_clear(&r->sys);
    mlpv_lpvsys_clear(&r->full);
    mlpv_lpvsyn_of_result_clear(&r->of);
    mlpv_lpvsyn_sf_result_clear(&r->sf);
    free(r->kbuf);
    mlpv_lpv_verification_clear(&r->verify);
    memset(r, 0, sizeof *r);
}

/* The synthesis plant's states scaled, x = T x~ with T from the frozen Lyapunov solutions
 * (the certificates' balancing): a bridge's modal and vehicle states differ by orders of
 * magnitude and CSDP loses its way on them. The controller from y to u is the same. */
static mlpv_status balance_states(mlpv_lpvsys *s, mlpv_error *err)
{
    int n = s->nx, N = s->npoints;
    mlpv_mat *views = malloc((size_t)N * sizeof *views);
    double *t = malloc((size_t)n * sizeof *t);
    mlpv_status st = views && t ? MLPV_OK : MLPV_FAIL(err, MLPV_ENOMEM, "balancing");
    for (int k = 0; !st && k < N; k++) views[k] = (mlpv_mat){n, n, n, s->A + (size_t)k * n * n};
    mlpv_cert_grid g;
    memset(&g, 0, sizeof g);
    g.nx = n, g.ngrid = N, g.nrate = 1, g.A = views;
    if (!st) st = mlpv__cert_balance(&g, t, err);
    for (int k = 0; !st && k < N; k++) {
        double *A = s->A + (size_t)k * n * n, *B = s->B + (size_t)k * n * s->nu, *C = s->C + (size_t)k * s->ny * n;
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++) A[i + (size_t)j * n] *= t[j] / t[i];
        for (int j = 0; j < s->nu; j++)
            for (int i = 0; i < n; i++) B[i + (size_t)j * n] /= t[i];
        for (int j = 0; j < n; j++)
            for (int i = 0; i < s->ny; i++) C[i + (size_t)j * s->ny] *= t[j];
    }
    free(views), free(t);
    return st;
}

/* Worst frozen H-infinity norm and abscissa of a closed loop over its grid (inf: unstable). */
static mlpv_status frozen_worst(const mlpv_lpvsys *cl, double *hinf, double *absc, mlpv_error *err)
{
    mlpv_lpvsys_frozen_result fr;
    memset(&fr, 0, sizeof fr);
    mlpv_status st = mlpv_lpvsys_frozen_analysis(cl, 0, cl->nu, 0, cl->ny, &fr, err);
    if (st) return st;
    *hinf = 0, *absc = -INFINITY;
    for (int k = 0; k < fr.npoints; k++) {
        double h = fr.abscissa[k] < 0 ? fr.hinf[k] : INFINITY;
        if (!(h <= *hinf)) *hinf = isnan(h) ? INFINITY : h;
        if (fr.abscissa[k] > *absc) *absc = fr.abscissa[k];
    }
    mlpv_lpvsys_frozen_result_clear(&fr);
    return MLPV_OK;
}

/* The comparison: the law tune finds (mlpv_synthesize_tune), its worst frozen norm and its
 * rate-independent bound with one constant P (not below gamma_opt, synthesis.md). */
static mlpv_status compare_tuned(const mlpv_plant *p, const mlpv_synthesize_spec *s, mlpv_synthesize_run *r,
                                 int *iy, mlpv_error *err)
{
    mlpv_lpv_verification *v = &r->verify;
    mlpv_tune_spec *ts = malloc(sizeof *ts);
    if (!ts) return MLPV_FAIL(err, MLPV_ENOMEM, "comparison");
    mlpv_error why;
    mlpv_error_clear(&why);
    mlpv_status e = mlpv_synthesize_tune(p, s, &r->sys, ts, &r->tuned, iy, &why);
    if (e == MLPV_EINVAL && *iy < 0) { /* no law fits: said in the report, not an error */
        snprintf(v->tuned_what, sizeof v->tuned_what, "%.255s", why.message);
        free(ts);
        return MLPV_OK;
    }
    if (e) {
        *err = why;
        free(ts);
        return e;
    }
    const mlpv_controller *k = &r->tuned.k;
    int ix = 0; /* the one free parameter (others are fixed at 0) */
    while (ix < k->np - 1 && !(ts->hi[ix] > ts->lo[ix])) ix++;
    v->tuned_gain = k->value[ix], v->tuned_hinf_max = r->tuned.tuned.objective;
    v->tuned_open_hinf_max = r->tuned.passive.objective;
    v->tuned_bounds[0] = ts->lo[ix], v->tuned_bounds[1] = ts->hi[ix];
    v->tuned_evals = r->tuned.evals;
    snprintf(v->tuned_param, sizeof v->tuned_param, "%s", k->name[ix]);
    snprintf(v->tuned_algorithm, sizeof v->tuned_algorithm, "%s", r->tuned.algorithm);
    snprintf(v->tuned_law, sizeof v->tuned_law, "%s",
             s->susp_vehicle ? mlpv_susp_law_name(k->susp) : mlpv_struct_law_name(k->structure));
    if (s->susp_vehicle)
        snprintf(v->tuned_what, sizeof v->tuned_what,
                 "suspension state_feedback fsusp.%d = -%s %s, tuned by mlpv_tune on the worst frozen "
                 "H-infinity norm of the same weighted channels (%d grid points)",
                 s->susp_vehicle, k->name[ix], s->y[*iy], r->sys.npoints);
    else
        snprintf(v->tuned_what, sizeof v->tuned_what,
                 "velocity_feedback f@%g = -gain %s, tuned by mlpv_tune on the worst frozen H-infinity "
                 "norm of the same weighted channels (%d grid points)",
                 s->actuator[0], s->y[*iy], r->sys.npoints);
    free(ts);
    mlpv_lpvsys cl;
    memset(&cl, 0, sizeof cl);
    e = mlpv__synthesize_static_close(&r->sys, 0, *iy, v->tuned_gain, &cl, err);
    if (!e) {
        mlpv_lpvnorm_options o;
        mlpv_lpvnorm_options_default(&o);
        o.basis = MLPV_LPVNORM_CONSTANT;
        o.dense = 0;
        mlpv_lpvnorm_result nr;
        memset(&nr, 0, sizeof nr);
        if (!(e = mlpv_lpvnorm(&cl, MLPV_LPVNORM_L2, &o, &nr, err))) v->tuned_bound = nr.gamma;
        mlpv_lpvnorm_result_clear(&nr);
    }
    mlpv_lpvsys_clear(&cl);
    return e;
}

/* Column of z_i in a simulation with output points pts: w or a at X. */
static void take_z(const mlpv_synthesize_spec *s, const mlpv_sim_result *res, double *z)
{
    for (int i = 0; i < s->nz; i++) {
        double X = strtod(s->z[i] + 2, NULL);
        int c = 0;
        while (c < res->npoints - 1 && res->points[c] != X) c++;
        const double *src = s->z[i][0] == 'a' ? res->a : res->w;
        for (int t = 0; t < res->nt; t++) z[(size_t)t * s->nz + i] = src[(size_t)t * res->npoints + c];
    }
}

/* The LPV controller's force along a crossing of the closed plant q: the actuators' contact
 * forces (the controller vehicle's contacts after the road's), or in vehicle V's suspension
 * f = C_K x_K + D_K e, C_K, D_K interpolated at vehicle 1's front contact as the schedule is. */
static void lpv_force(const mlpv_plant *q, const mlpv_lpv_controller *K, const mlpv_sim_result *res, double *u)
{
    int m = q->ncontacts, nu = K->nu;
    if (!K->susp_vehicle) {
        int m0 = mlpv_plant_road_contacts(q);
        for (int t = 0; t < res->nt; t++)
            for (int a = 0; a < nu; a++)
                for (int j = m0; j < m; j++) /* sensor contacts carry no force */
                    if (res->zeta[(size_t)t * m + j] == K->actuator[a]) u[(size_t)t * nu + a] += res->W[(size_t)t * m + j];
        return;
    }
    int v = K->susp_vehicle - 1, nk = K->nk, n = K->npoints, ns = q->veh[v].ns - nk, qs = -1;
    for (int i = 0; i < ns; i++) /* the stroke keeps its name and index in the closed vehicle */
        if (!strcmp(q->veh[v].state_name[i], "e") || !strcmp(q->veh[v].state_name[i], "e_s")) qs = i;
    for (int t = 0; t < res->nt && qs >= 0; t++) {
        double X = mlpv_plant_schedule_front(q, v, res->zeta + (size_t)t * m), w = 0;
        int k = 0;
        if (n > 1 && X >= K->knots[n - 1]) k = n - 2, w = 1;
        else if (n > 1 && X > K->knots[0]) {
            while (X >= K->knots[k + 1]) k++;
            w = (X - K->knots[k]) / (K->knots[k + 1] - K->knots[k]);
        }
        const double *x = res->x + (size_t)t * res->nx + q->veh_offset[v];
        for (int p = 0; p < (n > 1 ? 2 : 1); p++) {
            const double *Ck = K->C + (size_t)(k + p) * nk;
            double fk = K->D[k + p] * x[qs];
            for (int j = 0; j < nk; j++) fk += Ck[j] * x[ns + j];
            u[t] += (p ? w : 1 - w) * fk;
        }
    }
}

/* The tuned law's force along its crossing: its actuator's column of
 * mlpv_synth_actuator_forces (the structure's, or vehicle V's among the suspended ones). */
static mlpv_status tuned_force(const mlpv_plant *open, const mlpv_controller *k, const mlpv_plant *closed,
                               const mlpv_sim_result *res, int V, double *u, mlpv_error *err)
{
    double *f = NULL;
    int na = 0, col = 0;
    mlpv_status st = mlpv_synth_actuator_forces(open, k, closed, res, &f, &na, err);
    for (int w = 0; w < V - 1; w++) col += mlpv_controller_vehicle_set(k, open, w, NULL) != 0;
    if (!st && col >= na) st = MLPV_FAIL(err, MLPV_EINVAL, "the tuned law has no actuator %d", col + 1);
    for (int t = 0; !st && t < res->nt; t++) u[t] = f[(size_t)t * na + col];
    free(f);
    return st;
}

static mlpv_status crossings(const mlpv_scenario *sc, const mlpv_synthesize_spec *s, mlpv_synthesize_run *r,
                             int iy, mlpv_error *err)
{
    mlpv_lpv_verification *v = &r->verify;
    mlpv_sim_options o = sc->sim;
    double pts[MLPV_SYN_MAX_CH];
    int np = 0;
    for (int i = 0; i < s->nz; i++) {
        double X = strtod(s->z[i] + 2, NULL);
        int seen = 0;
        for (int j = 0; j < np; j++) seen |= pts[j] == X;
        if (!seen) pts[np++] = X;
    }
    o.points = pts, o.npoints = np;
    const mlpv_plant *open = sc->plant;
    mlpv_plant *cl[3] = {NULL, NULL, NULL};
    mlpv_status st = mlpv_synth_close_lpv(open, &r->K, &cl[1], err);
    const mlpv_controller *k = iy >= 0 ? &r->tuned.k : NULL;
    if (!st && k) st = mlpv_synth_close(open, k, &cl[2], err);
    mlpv_sim_result res[3];
    memset(res, 0, sizeof res);
    for (int run = 0; run < 3 && !st; run++) {
        const mlpv_plant *p = run == 0 ? open : cl[run];
        if (!p) continue;
        if ((st = mlpv_simulate(p, &o, &res[run], err))) break;
        if (run == 0) {
            v->nt = res[0].nt;
            v->t = malloc((size_t)v->nt * sizeof *v->t);
            if (!v->t) st = MLPV_FAIL(err, MLPV_ENOMEM, "verification");
            else memcpy(v->t, res[0].t, (size_t)v->nt * sizeof *v->t);
        }
        if (st || res[run].nt != v->nt) {
            if (!st) st = MLPV_FAIL(err, MLPV_ENUMERIC, "the crossings have different rows (%d, %d)", res[run].nt, v->nt);
            break;
        }
        int nu = run == 1 ? s->nu : 1;
        v->z[run] = malloc((size_t)v->nt * s->nz * sizeof(double));
        if (run) v->u[run] = calloc((size_t)v->nt * nu, sizeof(double));
        if (!v->z[run] || (run && !v->u[run])) {
            st = MLPV_FAIL(err, MLPV_ENOMEM, "verification");
            break;
        }
        take_z(s, &res[run], v->z[run]);
        if (run == 1) lpv_force(cl[1], &r->K, &res[1], v->u[1]);
        if (run == 2) st = tuned_force(open, k, cl[2], &res[2], s->susp_vehicle, v->u[2], err);
    }
    for (int run = 0; run < 3; run++) mlpv_sim_result_clear(&res[run]);
    mlpv_synth_closed_free(cl[1]);
    mlpv_synth_closed_free(cl[2]);
    return st;
}

mlpv_status mlpv_synthesize_scenario(const mlpv_scenario *sc, const mlpv_synthesize_spec *s, int simulate,
                                     mlpv_synthesize_run *r, mlpv_error *err)
{
    if (!r) return MLPV_FAIL(err, MLPV_EINVAL, "result is NULL");
    memset(r, 0, sizeof *r);
    mlpv_lpv_verification *v = &r->verify;
    v->gamma = v->gamma_opt = v->full_hinf_max = v->full_abscissa_max = NAN;
    v->tuned_gain = v->tuned_hinf_max = v->tuned_bound = NAN;
    if (!sc || !s) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    r->spec = *s;
    r->rate = sc->plant->veh[0].speed;
    mlpv_status st;
    if ((st = mlpv_synthesize_plant(sc->plant, s, s->modes, &r->sys, err)) ||
        (st = mlpv_synthesize_plant(sc->plant, s, 0, &r->full, err)) || (st = balance_states(&r->sys, err)))
        return st;
    mlpv_lpvsyn_options o;
    mlpv_lpvsyn_options_default(&o);
    o.basis = s->basis, o.knots = s->knots, o.backoff = s->backoff;
    o.ybasis = s->ybasis, o.ctrl_knots = s->ctrl_knots;
    if (s->method == MLPV_SYN_STATE_FEEDBACK) {
        st = mlpv_lpvsyn_state_feedback(&r->sys, &o, &r->sf, err);
        r->seconds_synthesis = r->sf.seconds;
        v->gamma = r->sf.gamma, v->gamma_opt = r->sf.sdp_objective;
        return st;
    }
    if ((st = mlpv_lpvsyn_output_feedback(&r->sys, &o, &r->of, err))) return st;
    r->seconds_synthesis = r->of.seconds;
    v->gamma = r->of.gamma, v->gamma_opt = r->of.gamma_opt;
    for (int k = 0; k < r->of.npoints; k++)
        if (!r->of.AK || !r->of.AK[k].data || !r->of.DK[k].data) return MLPV_OK; /* no controller */
    mlpv_lpvsys cl;
    memset(&cl, 0, sizeof cl);
    if (!(st = mlpv_synthesize_close_frozen(&r->full, &r->of, r->rate, &cl, err)))
        st = frozen_worst(&cl, &v->full_hinf_max, &v->full_abscissa_max, err);
    mlpv_lpvsys_clear(&cl);
    v->full_stable = isfinite(v->full_hinf_max);
    int iy = -1;
    if (!st) st = mlpv_synthesize_controller(s, &r->sys, &r->of, r->rate, &r->K, &r->kbuf, err);
    if (!st && s->compare) st = compare_tuned(sc->plant, s, r, &iy, err);
    v->nz = s->nz, v->nu = s->nu;
    for (int i = 0; i < s->nz; i++) snprintf(v->zname[i], sizeof v->zname[i], "%s", s->z[i]);
    if (!st && simulate) st = crossings(sc, s, r, iy, err);
    return st;
}
