/* The exact modal solution of a plant without vehicle states: every vehicle is a moving
 * force (a train of forces: EN 1991-2's moving-load model), so the state is the bridge's
 * alone and each mode n is a 2x2 linear system driven by a known input,
 *     s_n' = M_n s_n + b_n(t),   b(t) = sum_j bw(zeta_j(t)) d_j  (the right-hand side at s = 0).
 * Over a step of length h from t0 it is solved exactly for an input that is a polynomial
 * of degree P - 1 = 5 in time,
 *     s_n(t0 + h) = E_n(h) s_n(t0) + sum_i G_ni(h) b_n(t0 + tau_i h),
 * E_n = exp(M_n h), G_ni = int_0^h E_n(h - tau) l_i(tau / h) dtau, l_i the Lagrange
 * polynomials of P Gauss-Legendre nodes tau_i. The oscillation of the modes is thus exact
 * at any step (the 500 Hz tenth mode of a 5 Hz deck costs nothing: CVODE's Adams steps are
 * held to ~1/|lambda_max| by it); only the input is interpolated, and it is slow: a
 * contact crosses a mode's half wave (about L / N) in many steps. The steps are the output
 * rows, cut where the input kinks (contacts entering or leaving the span, a vehicle coming
 * to rest) and shortened so that the fastest contact moves at most 1/16 of the shortest
 * half wave L / N in one. Interpolation error of the input per step: ~(pi/16)^6 / 6!, far
 * below CVODE's default tolerance (measured in tests/sim/test_sim_modal.c). */
#include "sim_modal.h"

#include "defaults.h"
#include "util.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define NODES 6            /* Gauss-Legendre nodes per step: the input exact to degree 5 */
#define WAVE_FRACTION 16.0 /* a step moves a contact at most (L / N) / 16 */

/* Gauss-Legendre nodes on [0, 1] (6 points). */
static const double GL_X[NODES] = {0.033765242898423986, 0.16939530676686774, 0.38069040695840156,
                                   0.61930959304159844, 0.83060469323313226, 0.96623475710157601};

/* No vehicle states, and no force that depends on the bridge's motion: no contact
 * feed-through D (a velocity-feedback actuator, a dashpot), no elements, no schedules.
 * Every contact then carries its static force d_j and the input is known in advance. */
int mlpv__sim_modal_applies(const mlpv_plant *p)
{
    if (!p || p->nx != p->ns) return 0;
    for (int v = 0; v < p->nveh; v++) {
        const mlpv_vehicle *veh = &p->veh[v];
        if (veh->ns || veh->nelem || veh->nknots) return 0;
        for (int k = 0; k < veh->nc * veh->nc; k++)
            if (veh->D && veh->D[k] != 0) return 0;
    }
    return 1;
}

/* A 2x2 matrix m = [m0 m2; m1 m3] (column-major). */
static void mul2(const double *a, const double *b, double *c)
{
    double c0 = a[0] * b[0] + a[2] * b[1], c1 = a[1] * b[0] + a[3] * b[1];
    double c2 = a[0] * b[2] + a[2] * b[3], c3 = a[1] * b[2] + a[3] * b[3];
    c[0] = c0, c[1] = c1, c[2] = c2, c[3] = c3;
}

/* E = exp(M h) and the moments F_k = int_0^h exp(M (h - tau)) (tau / h)^k dtau, k < NODES:
 * Taylor series on h / 2^s (|M| h / 2^s <= 1/2), then s doublings,
 *     F_k(2 g) = 2^-k (E(g) F_k(g) + sum_{j <= k} C(k, j) F_j(g)),  E(2 g) = E(g)^2. */
static void moments(const double *M, double h, double *E, double F[NODES][4])
{
    double norm = fmax(fabs(M[0]) + fabs(M[1]), fabs(M[2]) + fabs(M[3])) * h;
    int s = 0;
    while (norm > 0.5 && s < 60) norm *= 0.5, s++;
    double g = ldexp(h, -s);
    /* E(g) = sum M^m g^m / m!, F_k(g) = sum_m M^m g^(m+1) k! / (m + k + 1)! */
    double Mp[4] = {1, 0, 0, 1}; /* M^m g^m */
    double e[4] = {0, 0, 0, 0}, f[NODES][4];
    memset(f, 0, sizeof f);
    double fact_m = 1; /* m! */
    for (int m = 0; m < 30; m++) {
        for (int q = 0; q < 4; q++) e[q] += Mp[q] / fact_m;
        for (int k = 0; k < NODES; k++) {
            double c = 1; /* k! / (m + k + 1)! */
            for (int j = 1; j <= k; j++) c *= j;
            for (int j = 1; j <= m + k + 1; j++) c /= j;
            for (int q = 0; q < 4; q++) f[k][q] += Mp[q] * g * c;
        }
        double mag = fabs(Mp[0]) + fabs(Mp[1]) + fabs(Mp[2]) + fabs(Mp[3]);
        if (m > 2 && mag / fact_m < 1e-18) break;
        double gM[4] = {M[0] * g, M[1] * g, M[2] * g, M[3] * g};
        mul2(gM, Mp, Mp);
        fact_m *= m + 1;
    }
    for (int l = 0; l < s; l++) {
        double nf[NODES][4];
        for (int k = 0; k < NODES; k++) {
            mul2(e, f[k], nf[k]);
            double binom = 1; /* C(k, j) */
            for (int j = 0; j <= k; j++) {
                for (int q = 0; q < 4; q++) nf[k][q] += binom * f[j][q];
                binom = binom * (k - j) / (j + 1);
            }
            double sc = ldexp(1.0, -k);
            for (int q = 0; q < 4; q++) nf[k][q] *= sc;
        }
        memcpy(f, nf, sizeof f);
        mul2(e, e, e);
    }
    memcpy(E, e, sizeof e);
    memcpy(F, f, sizeof f);
}

/* Lagrange coefficients of the nodes: l_i(u) = sum_k L[i][k] u^k. */
static void lagrange(double L[NODES][NODES])
{
    for (int i = 0; i < NODES; i++) {
        double c[NODES] = {1}; /* the product over j != i of (u - x_j) / (x_i - x_j) */
        int deg = 0;
        for (int j = 0; j < NODES; j++) {
            if (j == i) continue;
            double den = GL_X[i] - GL_X[j];
            for (int k = deg + 1; k > 0; k--) c[k] = (c[k - 1] - GL_X[j] * c[k]) / den;
            c[0] = -GL_X[j] * c[0] / den;
            deg++;
        }
        memcpy(L[i], c, sizeof c);
    }
}

/* One step's matrices for every mode: E_n and G_ni (4 each, column-major). */
typedef struct {
    double h;
    double *E, *G; /* N x 4; N x NODES x 4 */
} step_mats;

static void step_build(const mlpv_continuum *c, const double L[NODES][NODES], double h, step_mats *sm)
{
    sm->h = h;
    for (int n = 0; n < c->nmodes; n++) {
        double M[4] = {c->a11[n], c->a21[n], c->a12[n], c->a22[n]}, F[NODES][4];
        moments(M, h, sm->E + 4 * n, F);
        for (int i = 0; i < NODES; i++) {
            double *G = sm->G + 4 * ((size_t)n * NODES + i);
            for (int q = 0; q < 4; q++) {
                double sum = 0;
                for (int k = 0; k < NODES; k++) sum += L[i][k] * F[k][q];
                G[q] = sum;
            }
        }
    }
}

typedef struct {
    const mlpv_plant *p;
    double *b;      /* NODES x ns: the input at the step's nodes */
    double *bw;     /* ns: scratch */
    double *cw, *cv; /* npoints x ns: the output points' vectors, evaluated once */
    double L[NODES][NODES];
    long evals;
} modal_run;

/* The input at t: b = sum_j d_j bw(zeta_j(t)) over the contacts on the span. */
static void input(modal_run *r, double t, double *b)
{
    const mlpv_plant *p = r->p;
    const mlpv_continuum *c = p->cont;
    int ns = p->ns, j = 0;
    memset(b, 0, (size_t)ns * sizeof *b);
    for (int v = 0; v < p->nveh; v++) {
        const mlpv_vehicle *veh = &p->veh[v];
        double front, vel;
        mlpv_vehicle_motion(veh, t, &front, &vel);
        for (int k = 0; k < veh->nc; k++, j++) {
            double x = mlpv_vehicle_contact_position(veh, k, front), d = p->d[j];
            if (x < 0 || x > c->length || d == 0) continue; /* the modes are 0 off the span */
            c->eval(c, x, r->bw, NULL, NULL, NULL);
            for (int i = 0; i < ns; i++) b[i] += d * r->bw[i];
        }
    }
    r->evals++;
}

/* s <- E s + sum_i G_i b(t0 + x_i h) over one step. */
static void advance(modal_run *r, const step_mats *sm, double t0, double *s)
{
    const mlpv_plant *p = r->p;
    int N = p->cont->nmodes, ns = p->ns;
    for (int i = 0; i < NODES; i++) input(r, t0 + GL_X[i] * sm->h, r->b + (size_t)i * ns);
    for (int n = 0; n < N; n++) {
        const double *E = sm->E + 4 * n;
        double q = s[n], u = s[N + n];
        double q1 = E[0] * q + E[2] * u, u1 = E[1] * q + E[3] * u;
        for (int i = 0; i < NODES; i++) {
            const double *G = sm->G + 4 * ((size_t)n * NODES + i), *b = r->b + (size_t)i * ns;
            q1 += G[0] * b[n] + G[2] * b[N + n];
            u1 += G[1] * b[n] + G[3] * b[N + n];
        }
        s[n] = q1, s[N + n] = u1;
    }
}

/* The fastest contact's speed over [0, T] (vehicles accelerate or brake at a constant rate). */
static double top_speed(const mlpv_plant *p, double T)
{
    double vmax = 0;
    for (int v = 0; v < p->nveh; v++) {
        const mlpv_vehicle *veh = &p->veh[v];
        double pos, vel0, velT;
        mlpv_vehicle_motion(veh, 0, &pos, &vel0);
        mlpv_vehicle_motion(veh, T, &pos, &velT);
        vmax = fmax(vmax, fmax(fabs(vel0), fabs(velT)));
    }
    return vmax;
}

/* Row k at t: the state s, its derivative M s + b(t), the deck at the output points (from
 * their vectors), every contact's static force, position and contact flag (forces never
 * lift off). */
static void record(modal_run *r, mlpv_sim_result *res, int k, double t, const double *s, double *sdot,
                   double *zetadot)
{
    const mlpv_plant *p = r->p;
    const mlpv_continuum *c = p->cont;
    int m = p->ncontacts, np = res->npoints, N = c->nmodes, ns = p->ns;
    res->t[k] = t;
    input(r, t, sdot);
    for (int n = 0; n < N; n++) {
        double q = s[n], u = s[N + n];
        sdot[n] += c->a11[n] * q + c->a12[n] * u;
        sdot[N + n] += c->a21[n] * q + c->a22[n] * u;
    }
    for (int j = 0; j < m; j++) res->W[(size_t)k * m + j] = p->d[j], res->contact[(size_t)k * m + j] = 1;
    mlpv_plant_contacts(p, t, res->zeta + (size_t)k * m, zetadot);
    for (int i = 0; i < np; i++) {
        const double *cw = r->cw + (size_t)i * ns, *cv = r->cv + (size_t)i * ns;
        double w = 0, v = 0, a = 0;
        for (int q = 0; q < ns; q++) w += cw[q] * s[q], v += cv[q] * s[q], a += cv[q] * sdot[q];
        res->w[(size_t)k * np + i] = w, res->v[(size_t)k * np + i] = v, res->a[(size_t)k * np + i] = a;
    }
    memcpy(res->x + (size_t)k * p->nx, s, (size_t)p->nx * sizeof(double));
}

/* Steps from t0 to t1 (no kink inside): n equal ones of at most hmax, with the matrices
 * of the regular step when their length is its. */
static void span(modal_run *r, const step_mats *reg, step_mats *tmp, double t0, double t1,
                 double hmax, double *s, long *steps)
{
    double len = t1 - t0;
    if (!(len > 0)) return;
    long n = (long)ceil(len / hmax * (1 - 1e-12));
    if (n < 1) n = 1;
    double h = len / (double)n;
    const step_mats *sm = reg;
    if (fabs(h - reg->h) > 1e-12 * reg->h) {
        step_build(r->p->cont, (const double(*)[NODES])r->L, h, tmp);
        sm = tmp;
    }
    for (long i = 0; i < n; i++) advance(r, sm, t0 + (double)i * h, s);
    *steps += n;
}

mlpv_status mlpv__sim_modal(const mlpv_plant *p, const mlpv_sim_options *o, double T, double dt,
                            mlpv_sim_result *res, mlpv_error *err)
{
    struct timespec c0, c1;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
    int nt = (int)floor(T / dt + 1e-9) + 1, N = p->cont->nmodes, ns = p->ns;
    modal_run r = {.p = p};
    double *stops = NULL, *s = NULL, *sdot = NULL, *zetadot = NULL;
    step_mats reg = {0}, tmp = {0};
    mlpv_status st = mlpv__sim_result_alloc(p, o, nt, res, err);
    int nstops = st ? 0 : mlpv__sim_stops(p, T, &stops);
    if (!st && nstops < 0) st = MLPV_FAIL(err, MLPV_ENOMEM, "stop times");
    if (!st) {
        size_t pn = (size_t)(o->npoints ? o->npoints : 1) * (size_t)ns;
        r.b = malloc((size_t)NODES * ns * sizeof(double));
        r.bw = malloc((size_t)ns * sizeof(double));
        r.cw = malloc(pn * sizeof(double)), r.cv = malloc(pn * sizeof(double));
        s = calloc((size_t)ns, sizeof(double));
        sdot = malloc((size_t)ns * sizeof(double));
        zetadot = malloc((size_t)(p->ncontacts ? p->ncontacts : 1) * sizeof(double));
        reg.E = malloc((size_t)N * 4 * sizeof(double));
        reg.G = malloc((size_t)N * NODES * 4 * sizeof(double));
        tmp.E = malloc((size_t)N * 4 * sizeof(double));
        tmp.G = malloc((size_t)N * NODES * 4 * sizeof(double));
        if (!r.b || !r.bw || !r.cw || !r.cv || !s || !sdot || !zetadot || !reg.E || !reg.G || !tmp.E || !tmp.G)
            st = MLPV_FAIL(err, MLPV_ENOMEM, "modal solution of %d modes", N);
    }
    long steps = 0, budget = o->max_steps > 0 ? o->max_steps : MLPV_SIM_TOTAL_STEPS;
    if (!st) {
        for (int i = 0; i < o->npoints; i++)
            p->cont->eval(p->cont, o->points[i], NULL, r.cw + (size_t)i * ns, r.cv + (size_t)i * ns,
                          NULL);
        lagrange(r.L);
        /* the step: the output step, cut so the fastest contact moves (L / N) / 16 at most */
        double v = top_speed(p, T), hmax = dt;
        if (v > 0 && N > 0) hmax = fmin(hmax, p->cont->length / N / WAVE_FRACTION / v);
        long per_row = (long)ceil(dt / hmax * (1 - 1e-12));
        if (per_row < 1) per_row = 1;
        hmax = dt / (double)per_row;
        step_build(p->cont, (const double(*)[NODES])r.L, hmax, &reg);
        record(&r, res, 0, 0.0, s, sdot, zetadot);
        int ev = 0;
        double t = 0;
        for (int k = 1; k < nt; k++) {
            double tk = k == nt - 1 && fabs(k * dt - T) < 1e-9 * T ? T : k * dt;
            while (ev < nstops && stops[ev] <= t + 1e-12 * (1 + t)) ev++;
            while (ev < nstops && stops[ev] < tk - 1e-12 * (1 + tk)) { /* a kink inside */
                span(&r, &reg, &tmp, t, stops[ev], hmax, s, &steps);
                t = stops[ev++];
            }
            span(&r, &reg, &tmp, t, tk, hmax, s, &steps);
            t = tk;
            if (steps > budget) {
                st = MLPV_FAIL(err, MLPV_ESOLVER,
                               "the run took %ld modal steps by t = %.6g s of %g s, more than its "
                               "budget (simulate.max_steps, %ld): raise the budget or the output "
                               "step",
                               steps, t, T, budget);
                break;
            }
            record(&r, res, k, tk, s, sdot, zetadot);
            if (o->progress && (k * 100) / nt != ((k - 1) * 100) / nt)
                o->progress(o->progress_ctx, (double)k / nt);
        }
        for (size_t i = 0; !st && i < (size_t)nt * (size_t)res->npoints; i++)
            if (!isfinite(res->w[i]))
                st = MLPV_FAIL(err, MLPV_ENUMERIC, "the response became non-finite");
    }
    free(stops), free(s), free(sdot), free(zetadot), free(r.b), free(r.bw), free(r.cw), free(r.cv);
    free(reg.E), free(reg.G), free(tmp.E), free(tmp.G);
    memset(&res->stats, 0, sizeof res->stats);
    res->stats.steps = steps;
    res->stats.rhs_evals = r.evals;
    res->stats.method = MLPV_SIM_MODAL;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);
    res->stats.cpu_seconds =
        (double)(c1.tv_sec - c0.tv_sec) + 1e-9 * (double)(c1.tv_nsec - c0.tv_nsec);
    return st;
}
