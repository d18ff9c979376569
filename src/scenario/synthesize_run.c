/* `mlpv synthesize SCENARIO` as a library call (mlpv/synthesize.h): the synthesis on the
 * (reduced) generalized plant, the controller's frozen closed loop on the full plant, the
 * velocity feedback tuned on the same weighted channels, and the three crossings. */
#include "mlpv/synthesize.h"

#include "mlpv/synth.h"
#include "cert_impl.h"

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

/* The static law u_1 = -g y_iv (other gains zero) as a controller of order 0. */
static mlpv_status static_law(const mlpv_lpvsys *sys, int iv, double g, mlpv_lpvsyn_of_result *r, mlpv_error *err)
{
    memset(r, 0, sizeof *r);
    int n = sys->npoints, nu = sys->partition[1], ny = sys->partition[3];
    r->npoints = n, r->nu = nu, r->ny = ny, r->nx = 0, r->nparams = 1;
    r->AK = calloc((size_t)n, sizeof *r->AK), r->BK = calloc((size_t)n, sizeof *r->BK);
    r->CK = calloc((size_t)n, sizeof *r->CK), r->DK = calloc((size_t)n, sizeof *r->DK);
    if (!r->AK || !r->BK || !r->CK || !r->DK) return MLPV_FAIL(err, MLPV_ENOMEM, "static law");
    mlpv_status st = MLPV_OK;
    for (int k = 0; k < n && !st; k++)
        if (!(st = mlpv_mat_alloc(&r->AK[k], 0, 0, err)) && !(st = mlpv_mat_alloc(&r->BK[k], 0, ny, err)) &&
            !(st = mlpv_mat_alloc(&r->CK[k], nu, 0, err)) && !(st = mlpv_mat_alloc(&r->DK[k], nu, ny, err)))
            MLPV_AT(&r->DK[k], 0, iv) = -g;
    return st;
}

static double static_objective(const mlpv_lpvsys *sys, int iv, double g, mlpv_error *err)
{
    mlpv_lpvsyn_of_result r;
    mlpv_lpvsys cl;
    memset(&cl, 0, sizeof cl);
    double h = INFINITY, a;
    if (!static_law(sys, iv, g, &r, err) && !mlpv_synthesize_close_frozen(sys, &r, 0, &cl, err))
        if (frozen_worst(&cl, &h, &a, err)) h = INFINITY;
    mlpv_lpvsys_clear(&cl);
    mlpv_lpvsyn_of_result_clear(&r);
    return h;
}

/* Velocity feedback u_1 = -g v (g >= 0) minimising the worst frozen norm of the weighted
 * plant: a scan of log g over 1e-2 .. 1e9 (45 points), then golden-section search around
 * the best bracket (to 1e-4 in log10 g). One parameter: a direct search is exact enough. */
static double tune_gain(const mlpv_lpvsys *sys, int iv, double *best, mlpv_error *err)
{
    double lg[45], f[45];
    int ib = 0;
    for (int i = 0; i < 45; i++) {
        lg[i] = -2 + 11.0 * i / 44;
        f[i] = static_objective(sys, iv, pow(10, lg[i]), err);
        if (f[i] < f[ib]) ib = i;
    }
    double a = lg[ib > 0 ? ib - 1 : 0], b = lg[ib < 44 ? ib + 1 : 44];
    const double R = 0.6180339887498949;
    double c = b - R * (b - a), d = a + R * (b - a);
    double fc = static_objective(sys, iv, pow(10, c), err), fd = static_objective(sys, iv, pow(10, d), err);
    while (b - a > 1e-4) {
        if (fc < fd) b = d, d = c, fd = fc, c = b - R * (b - a), fc = static_objective(sys, iv, pow(10, c), err);
        else a = c, c = d, fc = fd, d = a + R * (b - a), fd = static_objective(sys, iv, pow(10, d), err);
    }
    double gx = fc < fd ? c : d, fx = fc < fd ? fc : fd;
    if (f[ib] < fx) gx = lg[ib], fx = f[ib];
    *best = fx;
    return pow(10, gx);
}

static mlpv_status compare_tuned(const mlpv_synthesize_spec *s, mlpv_synthesize_run *r, int *iv, mlpv_error *err)
{
    mlpv_lpv_verification *v = &r->verify;
    *iv = -1;
    for (int i = 0; i < s->ny; i++)
        if (s->y[i][0] == 'v') {
            *iv = i;
            break;
        }
    if (*iv < 0) {
        snprintf(v->tuned_what, sizeof v->tuned_what, "no velocity measurement: no velocity feedback to compare");
        return MLPV_OK;
    }
    v->tuned_gain = tune_gain(&r->sys, *iv, &v->tuned_hinf_max, err);
    snprintf(v->tuned_what, sizeof v->tuned_what,
             "velocity_feedback f@%g = -gain %s, gain minimising the worst frozen H-infinity norm of the "
             "same weighted channels on the synthesis plant (%d grid points)",
             s->actuator[0], s->y[*iv], r->sys.npoints);
    /* its rate-independent bound with one constant P: not below gamma_opt (synthesis.md) */
    mlpv_lpvsyn_of_result st;
    mlpv_lpvsys cl;
    memset(&cl, 0, sizeof cl);
    mlpv_status e = static_law(&r->sys, *iv, v->tuned_gain, &st, err);
    if (!e) e = mlpv_synthesize_close_frozen(&r->sys, &st, 0, &cl, err);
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
    mlpv_lpvsyn_of_result_clear(&st);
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

static mlpv_status crossings(const mlpv_scenario *sc, const mlpv_synthesize_spec *s, mlpv_synthesize_run *r,
                             int iv, mlpv_error *err)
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
    mlpv_controller *k = NULL;
    if (!st && iv >= 0) {
        if (!(k = malloc(sizeof *k))) st = MLPV_FAIL(err, MLPV_ENOMEM, "tuned controller");
        if (!st) {
            mlpv_controller_init(k);
            st = mlpv_controller_set_structure(k, open, MLPV_STRUCT_VELOCITY_FEEDBACK, 0,
                                               strtod(s->y[iv] + 2, NULL), s->actuator[0], err);
        }
        if (!st) k->value[k->nsusp] = v->tuned_gain;
        if (!st) st = mlpv_synth_close(open, k, &cl[2], err);
    }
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
        /* the controller contacts are the last ones; weightless, so W is the force; sensor
         * contacts carry none, so the force at an actuator's point is that actuator's */
        const mlpv_plant *q = cl[run];
        int m = q ? q->ncontacts : 0, m0 = q ? mlpv_plant_road_contacts(q) : 0;
        for (int t = 0; q && t < v->nt; t++)
            for (int a = 0; a < nu; a++)
                for (int j = m0; j < m; j++)
                    if (run == 2 || res[run].zeta[(size_t)t * m + j] == s->actuator[a])
                        v->u[run][(size_t)t * nu + a] += res[run].W[(size_t)t * m + j];
    }
    for (int run = 0; run < 3; run++) mlpv_sim_result_clear(&res[run]);
    mlpv_synth_closed_free(cl[1]);
    mlpv_synth_closed_free(cl[2]);
    free(k);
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
    int iv = -1;
    if (!st) st = mlpv_synthesize_controller(s, &r->sys, &r->of, r->rate, &r->K, &r->kbuf, err);
    if (!st && s->compare) st = compare_tuned(s, r, &iv, err);
    v->nz = s->nz, v->nu = s->nu;
    for (int i = 0; i < s->nz; i++) snprintf(v->zname[i], sizeof v->zname[i], "%s", s->z[i]);
    if (!st && simulate) st = crossings(sc, s, r, iv, err);
    return st;
}
