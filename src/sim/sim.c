/* Time simulation with CVODE: Adams or BDF (chosen from the modal spread) with error control,
 * stop times where the right-hand side jumps (contacts entering or leaving the span, road
 * feature edges, a vehicle coming to rest), root finding for lift-off and touchdown and for
 * the kinks of nonlinear elements (so no step straddles one), outputs by CVODE's
 * interpolation. Or ARKODE's SDIRK methods (MLPV_SIM_SDIRK) behind the same stops, roots,
 * outputs and structured Newton solver: `ark` says which integrator `cv` is. */
#include "mlpv/sim.h"

#include <arkode/arkode_arkstep.h>
#include <cvode/cvode.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "defaults.h"
#include "mlpv/element.h"
#include "sim_abandon.h"
#include "sim_linsol.h"
#include "sim_modal.h"
#include "sim_nvector.h"
#include "sim_weights.h"
#include "util.h"

void mlpv_sim_options_default(mlpv_sim_options *o)
{
    if (!o) return;
    memset(o, 0, sizeof *o);
    o->output_step = MLPV_SIM_OUTPUT_STEP;
}

void mlpv_sim_result_clear(mlpv_sim_result *r)
{
    if (!r) return;
    free(r->t), free(r->points), free(r->w), free(r->v), free(r->a), free(r->W);
    free(r->zeta), free(r->contact), free(r->x);
    memset(r, 0, sizeof *r);
}

/* First time at which contact j is at x, or -1: contact j is at x when the front is at
 * x - shift, shift being the contact's position relative to the front. */
static double contact_time_at(const mlpv_plant *p, int j, double x)
{
    const mlpv_vehicle *v = &p->veh[p->contact_veh[j]];
    double shift = mlpv_vehicle_contact_position(v, p->contact_local[j], 0.0), t[2];
    return mlpv_vehicle_times_at(v, x - shift, t, 2) > 0 ? t[0] : -1;
}

double mlpv_sim_default_duration(const mlpv_plant *p)
{
    if (!p) return 0;
    double L = p->cont->length, tmax = 0;
    for (int j = 0; j < p->ncontacts; j++) {
        const mlpv_vehicle *v = &p->veh[p->contact_veh[j]];
        double dir = v->speed != 0 ? v->speed : v->acceleration;
        double te = contact_time_at(p, j, dir >= 0 ? L : 0);
        if (te < 0) { /* never leaves: it stops; simulate until it is at rest, plus the tail */
            te = (v->acceleration != 0) ? fabs(v->speed / v->acceleration) : 0;
        }
        if (te > tmax) tmax = te;
    }
    return tmax + MLPV_SIM_DURATION_TAIL;
}

typedef struct {
    const mlpv_plant *p;
    mlpv_plant_work *w;
    int *in_contact;
    int nroot, *root_contact, *rootdir; /* lift-off roots first, then the kinks */
    int nlift;
    int *kink_elem, *kink_rate;         /* element (over all vehicles); 1 on its rate */
    double *kink_at;                    /* the kink's total deflection or rate */
    double *delta0;                     /* each element's static compression */
    double window[2]; /* the segment between stop times being integrated */
    mlpv_error *err;
    char cvmsg[256];
} sim_ctx;

static int rhs_fn(realtype t, N_Vector y, N_Vector ydot, void *ud)
{
    sim_ctx *c = ud;
    mlpv_plant_rhs(c->p, c->w, mlpv__sim_inside(t, c->window), N_VGetArrayPointer(y), c->in_contact,
                   N_VGetArrayPointer(ydot), NULL);
    return 0;
}

/* In contact: the contact force (lift-off when it falls through 0). In flight: min of the
 * compression and the force the element would carry (touchdown when both are >= 0). */
static int root_fn(realtype t, N_Vector y, realtype *g, void *ud)
{
    sim_ctx *c = ud;
    t = mlpv__sim_inside(t, c->window);
    for (int r = 0; r < c->nlift; r++) {
        int j = c->root_contact[r];
        double delta, force;
        mlpv__plant_contact_gap(c->p, c->w, t, N_VGetArrayPointer(y), j, &delta, &force);
        g[r] = c->in_contact[j] ? force : fmin(delta, force);
    }
    if (c->nroot > c->nlift) {
        mlpv__plant_element_state(c->p, c->w, t, N_VGetArrayPointer(y));
        for (int r = c->nlift; r < c->nroot; r++) {
            int i = r - c->nlift, e = c->kink_elem[i];
            double arg = c->kink_rate[i] ? c->w->erate[e] : c->delta0[e] + c->w->edelta[e];
            g[r] = arg - c->kink_at[i];
        }
    }
    return 0;
}

static void err_fn(int code, const char *module, const char *function, char *msg, void *ud)
{
    sim_ctx *c = ud;
    if (code < 0) snprintf(c->cvmsg, sizeof c->cvmsg, "%s: %s", function, msg);
}

/* Every time in (0, T) at which the right-hand side may jump. */
int mlpv__sim_stops(const mlpv_plant *p, double T, double **out)
{
    int nb = p->road ? mlpv_road_breakpoints(p->road, NULL, 0) : 0;
    double *bp = NULL;
    if (nb > 0) {
        bp = malloc((size_t)nb * sizeof *bp);
        if (!bp) return -1;
        mlpv_road_breakpoints(p->road, bp, nb);
    }
    int cap = p->ncontacts * (2 + nb) * 2 + p->nveh + 1, n = 0;
    double *s = malloc((size_t)cap * sizeof *s);
    if (!s) {
        free(bp);
        return -1;
    }
    for (int j = 0; j < p->ncontacts; j++) {
        const mlpv_vehicle *v = &p->veh[p->contact_veh[j]];
        double shift = mlpv_vehicle_contact_position(v, p->contact_local[j], 0.0);
        double xs[2] = {0, p->cont->length}, t[2]; /* entry to and exit from the span */
        for (int e = 0; e < 2 + nb; e++) {
            double x = e < 2 ? xs[e] : bp[e - 2];
            int k = mlpv_vehicle_times_at(v, x - shift, t, 2);
            for (int i = 0; i < k; i++)
                if (t[i] > 0 && t[i] < T) s[n++] = t[i];
        }
    }
    for (int v = 0; v < p->nveh; v++) {
        const mlpv_vehicle *veh = &p->veh[v];
        if (veh->speed != 0 && veh->acceleration != 0 && (veh->speed > 0) != (veh->acceleration > 0)) {
            double ts = -veh->speed / veh->acceleration;
            if (ts > 0 && ts < T) s[n++] = ts;
        }
    }
    free(bp);
    qsort(s, (size_t)n, sizeof *s, mlpv__cmp_double);
    int m = 0;
    for (int i = 0; i < n; i++)
        if (m == 0 || s[i] - s[m - 1] > 1e-12 * (1 + T)) s[m++] = s[i];
    *out = s;
    return m;
}

/* The method, from the spread of the continuum's frequencies, measured on the paper's
 * platoon. Lightly damped modes (5 %: eigenvalues 3 degrees off the imaginary axis) lie
 * outside the stability wedges of BDF orders 3-5 and the stability regions of high-order
 * Adams, so those orders are held to steps of ~1/|lambda_max|. With a narrow spread
 * (|lambda_max| <= 200 |lambda_min|: 10 modes of a beam) that costs little and Adams
 * capped at order 5 is fastest (4.3e3 steps at rtol 1e-6, 8.4e3 at 1e-10; BDF 5: 6.3e3;
 * Adams to order 12 collapses at tight tolerances: 8.8e5 steps at 1e-10). With a wide
 * spread the A-stable BDF 2 wins (100 modes: 7e3 steps against 2.8e4 for BDF 5) but its
 * error falls only as rtol^1/2, so its default rtol is 1e-7 (peaks within 1e-5 of a
 * 1e-10 run, against 3e-5 at 1e-6). The spread, orders and tolerances: defaults.h. */
static int choose_method(const mlpv_plant *p, int *maxord, double *rtol)
{
    const mlpv_continuum *c = p->cont;
    double lo = INFINITY, hi = 0;
    for (int n = 0; n < c->nmodes; n++) {
        double r = sqrt(fabs(c->a11[n] * c->a22[n] - c->a12[n] * c->a21[n])); /* |lambda_n| */
        lo = fmin(lo, r), hi = fmax(hi, r);
    }
    if (hi <= MLPV_SIM_ADAMS_SPREAD * lo) {
        *maxord = MLPV_SIM_ADAMS_ORDER, *rtol = MLPV_SIM_ADAMS_RTOL;
        return CV_ADAMS;
    }
    *maxord = MLPV_SIM_BDF_ORDER, *rtol = MLPV_SIM_BDF_RTOL;
    return CV_BDF;
}

/* Output row k at t from the state x: the right-hand side gives the contact forces (and
 * the contact positions in c->w) and xdot the accelerations; the mode shapes at the fixed
 * output points are the run's (shapes: cw then cv per point, computed once). */
static void record(const mlpv_plant *p, sim_ctx *c, const double *shapes, mlpv_sim_result *r,
                   int k, double t, const double *x, double *xdot)
{
    int m = p->ncontacts, np = r->npoints, ns = p->ns;
    r->t[k] = t;
    mlpv_plant_rhs(p, c->w, t, x, c->in_contact, xdot, r->W + (size_t)k * m);
    memcpy(r->zeta + (size_t)k * m, c->w->zeta, (size_t)m * sizeof(double));
    for (int j = 0; j < m; j++) r->contact[(size_t)k * m + j] = c->in_contact[j];
    for (int i = 0; i < np; i++) {
        const double *cw = shapes + (size_t)2 * i * ns, *cv = cw + ns;
        size_t at = (size_t)k * np + i;
        r->w[at] = mlpv__dot(ns, cw, x);
        r->v[at] = mlpv__dot(ns, cv, x);
        r->a[at] = mlpv__dot(ns, cv, xdot);
    }
    memcpy(r->x + (size_t)k * p->nx, x, (size_t)p->nx * sizeof(double));
}

/* The kinks of every element's laws, as root functions after the nlift lift-off ones. */
static mlpv_status collect_kinks(const mlpv_plant *p, sim_ctx *c, mlpv_error *err)
{
    int nk = 0, ne = 0;
    for (int v = 0; v < p->nveh; v++)
        for (int e = 0; e < p->veh[v].nelem; e++, ne++)
            nk += mlpv_law_kinks(&p->veh[v].elem[e].spring, NULL, 0) +
                  mlpv_law_kinks(&p->veh[v].elem[e].damper, NULL, 0);
    size_t n = (size_t)(c->nlift + nk);
    int *rc = realloc(c->root_contact, (n ? n : 1) * sizeof(int));
    if (rc) c->root_contact = rc;
    int *rd = realloc(c->rootdir, (n ? n : 1) * sizeof(int));
    if (rd) c->rootdir = rd;
    c->kink_elem = malloc((size_t)(nk ? nk : 1) * sizeof(int));
    c->kink_rate = malloc((size_t)(nk ? nk : 1) * sizeof(int));
    c->kink_at = malloc((size_t)(nk ? nk : 1) * sizeof(double));
    c->delta0 = malloc((size_t)(ne ? ne : 1) * sizeof(double));
    if (!rc || !rd || !c->kink_elem || !c->kink_rate || !c->kink_at || !c->delta0)
        return MLPV_FAIL(err, MLPV_ENOMEM, "element kinks");
    int k = 0, i = 0;
    for (int v = 0; v < p->nveh; v++)
        for (int e = 0; e < p->veh[v].nelem; e++, i++) {
            const mlpv_element *el = &p->veh[v].elem[e];
            c->delta0[i] = el->delta0;
            for (int which = 0; which < 2; which++) {
                const mlpv_law *l = which ? &el->damper : &el->spring;
                int m = mlpv_law_kinks(l, c->kink_at + k, nk - k);
                for (int q = 0; q < m; q++) c->kink_elem[k + q] = i, c->kink_rate[k + q] = which;
                k += m;
            }
        }
    c->nroot = c->nlift + nk;
    return MLPV_OK;
}

/* One run of mlpv_simulate_events: its options, the outputs, CVODE and its vectors. Every
 * step below fills its part or fails; mlpv_simulate_events frees it all in one place. */
typedef struct {
    const mlpv_plant *p;
    const mlpv_sim_options *o;
    mlpv_sim_event_fn event;
    void *event_ctx;
    mlpv_sim_result *res;
    mlpv_error *err;
    double T, dt, rtol;  /* duration, output step, relative tolerance */
    int nt, lmm, maxord; /* output rows; CVODE's method and its highest order */
    int ark;             /* SDIRK: cv is ARKStep's memory, maxord the method's order */
    long prev[7];        /* ARKStep's counters at the last add_stats (its resets keep them) */
    sim_ctx c;
    SUNContext sun;
    void *cv;
    N_Vector y, av, yk; /* the state, the absolute tolerances, the state at an output row */
    mlpv_woodbury *wb;
    SUNLinearSolver LS;
    double *stops, *xdot;
    double *shapes; /* per output point: its cw and cv (ns each), fixed for the run */
    int nstops;
    int *found;         /* nroot: the roots of an event */
    long steps, budget; /* CVODE steps taken, and the most the run may take */
} sim_run;

/* A CVODE call's flag: nonzero fails the run, naming the function and CVODE's message. */
static mlpv_status cv_check(sim_run *r, int flag, const char *fn)
{
    if (flag == 0) return MLPV_OK;
    return MLPV_FAIL(r->err, MLPV_ESOLVER, "%s failed (flag %d)%s%s", fn, flag,
                     r->c.cvmsg[0] ? ": " : "", r->c.cvmsg);
}
#define CV_CHECK(r, fn, ...) cv_check((r), fn(__VA_ARGS__), #fn)

/* The options, and the duration and output step they give. */
static mlpv_status check_options(const mlpv_plant *p, const mlpv_sim_options *o, double *T_out,
                                 double *dt_out, mlpv_error *err)
{
    if (!isfinite(o->duration)) return MLPV_FAIL(err, MLPV_EINVAL, "duration must be finite");
    double T = o->duration > 0 ? o->duration : mlpv_sim_default_duration(p);
    double dt = o->output_step;
    if (!(isfinite(T) && T > 0))
        return MLPV_FAIL(err, MLPV_EINVAL, "duration must be > 0 (got %g)", T);
    if (!(isfinite(dt) && dt > 0))
        return MLPV_FAIL(err, MLPV_EINVAL, "output_step must be > 0 (got %g)", dt);
    if (T / dt > MLPV_SIM_MAX_ROWS)
        return MLPV_FAIL(err, MLPV_EINVAL, "duration / output_step = %g rows is too many", T / dt);
    if (o->npoints < 0 || (o->npoints > 0 && !o->points))
        return MLPV_FAIL(err, MLPV_EINVAL, "output points are missing");
    for (int i = 0; i < o->npoints; i++)
        if (!isfinite(o->points[i]))
            return MLPV_FAIL(err, MLPV_EINVAL, "output point %d is not finite", i + 1);
    int top = o->method == MLPV_SIM_ADAMS ? MLPV_SIM_ADAMS_MAX_ORDER : MLPV_SIM_BDF_MAX_ORDER;
    if (o->method < MLPV_SIM_AUTO || o->method > MLPV_SIM_SDIRK || o->max_order < 0 ||
        o->max_order > top || (o->method == MLPV_SIM_SDIRK && o->max_order == 1))
        return MLPV_FAIL(err, MLPV_EINVAL, "unknown method %d or max_order %d", (int)o->method,
                         o->max_order);
    if (!(o->rtol >= 0 && o->rtol < 1) || !(o->atol >= 0) || !isfinite(o->atol))
        return MLPV_FAIL(err, MLPV_EINVAL, "tolerances must be rtol in [0, 1) and atol >= 0");
    *T_out = T, *dt_out = dt;
    return MLPV_OK;
}

/* ptr if it holds need bytes already (a result reused by mlpv_simulate_into), else a new
 * block; *held is what it holds (0 when the allocation failed). */
static void *hold(void *ptr, size_t need, size_t *held)
{
    if (ptr && *held >= need) return ptr;
    free(ptr);
    void *q = mlpv__malloc_rows(need);
    *held = q ? need : 0;
    return q;
}

mlpv_status mlpv__sim_result_alloc(const mlpv_plant *p, const mlpv_sim_options *o, int nt,
                                   mlpv_sim_result *res, mlpv_error *err)
{
    int nx = p->nx, m = p->ncontacts, np = o->npoints;
    res->nt = nt, res->npoints = np, res->ncontacts = m, res->nx = nx;
    size_t rows = (size_t)nt, pn = (size_t)(np ? np : 1), mn = (size_t)(m ? m : 1);
    res->t = hold(res->t, rows * sizeof(double), &res->held[0]);
    res->points = hold(res->points, pn * sizeof(double), &res->held[1]);
    res->w = hold(res->w, rows * pn * sizeof(double), &res->held[2]);
    res->v = hold(res->v, rows * pn * sizeof(double), &res->held[3]);
    res->a = hold(res->a, rows * pn * sizeof(double), &res->held[4]);
    res->W = hold(res->W, rows * mn * sizeof(double), &res->held[5]);
    res->zeta = hold(res->zeta, rows * mn * sizeof(double), &res->held[6]);
    res->contact = hold(res->contact, rows * mn * sizeof(int), &res->held[7]);
    res->x = hold(res->x, rows * (size_t)nx * sizeof(double), &res->held[8]);
    if (!res->t || !res->points || !res->w || !res->v || !res->a || !res->W || !res->zeta ||
        !res->contact || !res->x)
        return MLPV_FAIL(err, MLPV_ENOMEM, "cannot allocate %d output rows", nt);
    if (np) memcpy(res->points, o->points, (size_t)np * sizeof(double));
    return MLPV_OK;
}

/* The output rows, the run's scratch and the plant's work space. */
static mlpv_status alloc_run(sim_run *r)
{
    const mlpv_plant *p = r->p;
    mlpv_sim_result *res = r->res;
    sim_ctx *c = &r->c;
    int nx = p->nx, m = p->ncontacts, np = r->o->npoints, nt = r->nt;
    mlpv_status s = mlpv__sim_result_alloc(p, r->o, nt, res, r->err);
    if (s) return s;
    c->in_contact = malloc((size_t)(m ? m : 1) * sizeof(int));
    c->root_contact = malloc((size_t)(m ? m : 1) * sizeof(int));
    c->rootdir = malloc((size_t)(m ? m : 1) * sizeof(int));
    r->xdot = malloc((size_t)nx * sizeof(double));
    r->shapes = malloc((size_t)2 * (np ? np : 1) * (size_t)p->ns * sizeof(double));
    if (!r->shapes || !c->in_contact || !c->root_contact || !c->rootdir || !r->xdot)
        return MLPV_FAIL(r->err, MLPV_ENOMEM, "simulation scratch for %d output rows", nt);
    for (int i = 0; i < np; i++) {
        double *cw = r->shapes + (size_t)2 * i * p->ns;
        p->cont->eval(p->cont, res->points[i], NULL, cw, cw + p->ns, NULL);
    }
    return mlpv_plant_work_create(p, &c->w, r->err);
}

/* Where the run must stop or look for roots: every contact starts in contact, those with
 * an element can lift off; the kinks of the elements' laws; the stop times. */
static mlpv_status find_events(sim_run *r)
{
    const mlpv_plant *p = r->p;
    sim_ctx *c = &r->c;
    for (int j = 0; j < p->ncontacts; j++) {
        c->in_contact[j] = 1;
        const mlpv_vehicle *v = &p->veh[p->contact_veh[j]];
        int kk = p->contact_local[j];
        /* only contacts with an element can lift off */
        if (p->contact == MLPV_CONTACT_UNILATERAL && v->contact_state[kk] >= 0 &&
            v->contact_k[kk] > 0)
            c->root_contact[c->nroot++] = j;
    }
    c->nlift = c->nroot;
    mlpv_status s = collect_kinks(p, c, r->err);
    if (s) return s;
    r->nstops = mlpv__sim_stops(p, r->T, &r->stops);
    return r->nstops < 0 ? MLPV_FAIL(r->err, MLPV_ENOMEM, "stop times") : MLPV_OK;
}

/* The structured Newton solver given to CVODE (sim_linsol.c). */
static mlpv_status attach_solver(sim_run *r)
{
    const char *fn = "mlpv__woodbury_attach";
    int flag = mlpv__woodbury_attach(r->cv, r->LS, &fn);
    return cv_check(r, flag, fn);
}

/* ARKODE's tables by order: L-stable SDIRK (2, 4) and ESDIRK (3, 5) methods, all with an
 * embedded error estimate. */
static ARKODE_DIRKTableID sdirk_table(int order)
{
    switch (order) {
    case 2: return ARKODE_SDIRK_2_1_2;
    case 3: return ARKODE_ARK324L2SA_DIRK_4_2_3;
    case 5: return ARKODE_ARK548L2SA_DIRK_8_4_5;
    default: return ARKODE_SDIRK_5_3_4;
    }
}

/* ARKStep, fully implicit, with the same tolerances, solver and roots as CVODE below. */
static mlpv_status setup_arkode(sim_run *r)
{
    const mlpv_sim_options *o = r->o;
    sim_ctx *c = &r->c;
    r->cv = ARKStepCreate(NULL, rhs_fn, 0.0, r->y, r->sun);
    if (!r->cv) return MLPV_FAIL(r->err, MLPV_ENOMEM, "ARKODE memory");
    mlpv__nvector_fast_ops(r->y), mlpv__nvector_fast_ops(r->av), mlpv__nvector_fast_ops(r->yk);
    mlpv__sim_atol(r->p, r->rtol, o->atol, 0, N_VGetArrayPointer(r->av));
    mlpv_status s = mlpv__woodbury_create(r->p, &r->wb, r->err);
    if (s) return s;
    r->LS = mlpv__woodbury_sunlinsol(r->wb, r->cv, 1, c->in_contact, r->sun);
    mlpv__woodbury_window(r->wb, c->window);
    if (!r->LS) return MLPV_FAIL(r->err, MLPV_ESOLVER, "ARKODE set-up failed: no linear solver");
    const char *fn = "mlpv__woodbury_attach_ark";
    if ((s = CV_CHECK(r, ARKStepSetErrHandlerFn, r->cv, err_fn, c)) ||
        (s = CV_CHECK(r, ARKStepSetTableNum, r->cv, sdirk_table(r->maxord), ARKODE_ERK_NONE)) ||
        (s = CV_CHECK(r, ARKStepSVtolerances, r->cv, r->rtol, r->av)) ||
        (s = CV_CHECK(r, ARKStepSetUserData, r->cv, c)) ||
        (s = cv_check(r, mlpv__woodbury_attach_ark(r->cv, r->LS, &fn), fn)) ||
        (s = CV_CHECK(r, ARKStepSetMaxNumSteps, r->cv, MLPV_SIM_MAX_STEPS)))
        return s;
    /* A linear plant (no element with a force law): one exact Newton iteration per stage with
     * the Jacobian of the stage's time, not a lagged Jacobian iterated to a tolerance whose
     * inexact stages spoil the embedded error estimate. */
    int linear = 1;
    for (int v = 0; v < r->p->nveh; v++) linear &= r->p->veh[v].nelem == 0;
    if (linear && (s = CV_CHECK(r, ARKStepSetLinear, r->cv, 1))) return s;
    if (o->max_step > 0 && (s = CV_CHECK(r, ARKStepSetMaxStep, r->cv, o->max_step))) return s;
    if (!c->nroot) return MLPV_OK;
    for (int q = 0; q < c->nroot; q++) c->rootdir[q] = q < c->nlift ? -1 : 0;
    if ((s = CV_CHECK(r, ARKStepRootInit, r->cv, c->nroot, root_fn)) ||
        (s = CV_CHECK(r, ARKStepSetNoInactiveRootWarn, r->cv)))
        return s;
    return CV_CHECK(r, ARKStepSetRootDirection, r->cv, c->rootdir);
}

/* CVODE with the method, the tolerances, the structured linear solver and the root
 * functions, from x = 0 at t = 0. */
static mlpv_status setup_cvode(sim_run *r)
{
    const mlpv_sim_options *o = r->o;
    sim_ctx *c = &r->c;
    int nx = r->p->nx;
    if (SUNContext_Create(NULL, &r->sun) != 0)
        return MLPV_FAIL(r->err, MLPV_ESOLVER, "cannot create the SUNDIALS context");
    r->y = N_VNew_Serial(nx, r->sun);
    r->av = N_VNew_Serial(nx, r->sun);
    r->yk = N_VNew_Serial(nx, r->sun);
    if (o->method == MLPV_SIM_SDIRK) {
        r->ark = 1, r->lmm = CV_BDF, r->maxord = MLPV_SIM_SDIRK_ORDER;
    } else if (o->method != MLPV_SIM_AUTO) {
        r->lmm = o->method == MLPV_SIM_ADAMS ? CV_ADAMS : CV_BDF;
        r->maxord = r->lmm == CV_ADAMS ? MLPV_SIM_ADAMS_MAX_ORDER : MLPV_SIM_BDF_MAX_ORDER;
    }
    if (o->max_order > 0) r->maxord = o->max_order;
    if (!r->y || !r->av || !r->yk) return MLPV_FAIL(r->err, MLPV_ENOMEM, "CVODE memory");
    N_VConst(0.0, r->y);
    if (r->ark) return setup_arkode(r);
    r->cv = CVodeCreate(r->lmm, r->sun);
    if (!r->cv) return MLPV_FAIL(r->err, MLPV_ENOMEM, "CVODE memory");
    /* the fast vector kernels, for the vectors and their clones */
    mlpv__nvector_fast_ops(r->y), mlpv__nvector_fast_ops(r->av), mlpv__nvector_fast_ops(r->yk);
    mlpv__sim_atol(r->p, r->rtol, o->atol, r->lmm == CV_ADAMS, N_VGetArrayPointer(r->av));
    mlpv_status s = mlpv__woodbury_create(r->p, &r->wb, r->err);
    if (s) return s;
    r->LS = mlpv__woodbury_sunlinsol(r->wb, r->cv, 0, c->in_contact, r->sun);
    mlpv__woodbury_window(r->wb, c->window);
    if (!r->LS) return MLPV_FAIL(r->err, MLPV_ESOLVER, "CVODE set-up failed: no linear solver");
    if ((s = CV_CHECK(r, CVodeSetErrHandlerFn, r->cv, err_fn, c)) ||
        (s = CV_CHECK(r, CVodeInit, r->cv, rhs_fn, 0.0, r->y)) ||
        (s = CV_CHECK(r, CVodeSVtolerances, r->cv, r->rtol, r->av)) ||
        (s = CV_CHECK(r, CVodeSetUserData, r->cv, c)) ||
        (s = attach_solver(r)) ||
        (s = CV_CHECK(r, CVodeSetMaxNumSteps, r->cv, MLPV_SIM_MAX_STEPS)) ||
        (s = CV_CHECK(r, CVodeSetMaxOrd, r->cv, r->maxord)))
        return s;
    if (o->max_step > 0 && (s = CV_CHECK(r, CVodeSetMaxStep, r->cv, o->max_step))) return s;
    if (!c->nroot) return MLPV_OK;
    for (int q = 0; q < c->nroot; q++) c->rootdir[q] = q < c->nlift ? -1 : 0;
    if ((s = CV_CHECK(r, CVodeRootInit, r->cv, c->nroot, root_fn)) ||
        (s = CV_CHECK(r, CVodeSetNoInactiveRootWarn, r->cv)))
        return s;
    return CV_CHECK(r, CVodeSetRootDirection, r->cv, c->rootdir);
}

/* CVODE's counters restart with each re-initialisation: add them up. */
static mlpv_status add_stats(sim_run *r)
{
    mlpv_sim_stats *st = &r->res->stats;
    long n[7] = {0};
    mlpv_status s;
    if (r->ark) {
        long nfe = 0;
        if ((s = CV_CHECK(r, ARKStepGetNumSteps, r->cv, &n[0])) ||
            (s = CV_CHECK(r, ARKStepGetNumRhsEvals, r->cv, &nfe, &n[1])) ||
            (s = CV_CHECK(r, ARKStepGetNumLinSolvSetups, r->cv, &n[3])) ||
            (s = CV_CHECK(r, ARKStepGetNumNonlinSolvIters, r->cv, &n[4])) ||
            (s = CV_CHECK(r, ARKStepGetNumErrTestFails, r->cv, &n[5])) ||
            (s = CV_CHECK(r, ARKStepGetNumNonlinSolvConvFails, r->cv, &n[6])))
            return s;
        for (int i = 0; i < 7; i++) { /* cumulative over resets: add what is new */
            long d = n[i] >= r->prev[i] ? n[i] - r->prev[i] : n[i];
            r->prev[i] = n[i], n[i] = d;
        }
    } else if ((s = CV_CHECK(r, CVodeGetNumSteps, r->cv, &n[0])) ||
        (s = CV_CHECK(r, CVodeGetNumRhsEvals, r->cv, &n[1])) ||
        (s = CV_CHECK(r, CVodeGetNumJacEvals, r->cv, &n[2])) ||
        (s = CV_CHECK(r, CVodeGetNumLinSolvSetups, r->cv, &n[3])) ||
        (s = CV_CHECK(r, CVodeGetNumNonlinSolvIters, r->cv, &n[4])) ||
        (s = CV_CHECK(r, CVodeGetNumErrTestFails, r->cv, &n[5])) ||
        (s = CV_CHECK(r, CVodeGetNumNonlinSolvConvFails, r->cv, &n[6])))
        return s;
    st->steps += n[0], st->rhs_evals += n[1], st->jac_evals += n[2], st->lin_setups += n[3];
    st->nonlin_iters += n[4], st->err_test_fails += n[5], st->conv_fails += n[6];
    st->method = r->ark ? MLPV_SIM_SDIRK : r->lmm == CV_ADAMS ? MLPV_SIM_ADAMS : MLPV_SIM_BDF;
    return MLPV_OK;
}

/* One CVODE step towards tstop, never past it: *tret where it ended, *flag CVode's flag. */
static mlpv_status one_step(sim_run *r, double tstop, double *tret, int *flag)
{
    mlpv_status s = r->ark ? CV_CHECK(r, ARKStepSetStopTime, r->cv, tstop)
                           : CV_CHECK(r, CVodeSetStopTime, r->cv, tstop);
    if (s) return s;
    *flag = r->ark ? ARKStepEvolve(r->cv, tstop, r->y, tret, ARK_ONE_STEP)
                   : CVode(r->cv, tstop, r->y, tret, CV_ONE_STEP);
    if (*flag < 0)
        return MLPV_FAIL(r->err, MLPV_ESOLVER, "CVODE failed at t = %.6g s (flag %d)%s%s", *tret,
                         *flag, r->c.cvmsg[0] ? ": " : "", r->c.cvmsg);
    return MLPV_OK;
}

/* The output rows from *k up to tret, from CVODE's interpolant; *k is the next row. */
static mlpv_status output_rows(sim_run *r, double tret, int *k)
{
    int nt = r->nt;
    double dt = r->dt, T = r->T;
    for (; *k < nt; (*k)++) {
        int i = *k;
        double tk = i == nt - 1 && fabs(i * dt - T) < 1e-9 * T ? T : i * dt;
        if (tk > tret + 1e-12 * (1 + tret)) break;
        double ti = fmin(tk, tret);
        if ((r->ark ? ARKStepGetDky(r->cv, ti, 0, r->yk) : CVodeGetDky(r->cv, ti, 0, r->yk)) != 0)
            return MLPV_FAIL(r->err, MLPV_ESOLVER, "CVODE interpolation failed at t = %.6g s", tk);
        record(r->p, &r->c, r->shapes, r->res, i, tk, N_VGetArrayPointer(r->yk), r->xdot);
        if (r->o->progress && (i * 100) / nt != ((i - 1) * 100) / nt)
            r->o->progress(r->o->progress_ctx, (double)i / nt);
    }
    return MLPV_OK;
}

/* A root event at t: a lift-off or a touchdown switches its contact and the direction of
 * its root; at a kink nothing switches. The hook hears of each. */
static mlpv_status handle_roots(sim_run *r, double t)
{
    sim_ctx *c = &r->c;
    mlpv_sim_stats *st = &r->res->stats;
    const double *x = N_VGetArrayPointer(r->y);
    mlpv_status s = r->ark ? CV_CHECK(r, ARKStepGetRootInfo, r->cv, r->found)
                           : CV_CHECK(r, CVodeGetRootInfo, r->cv, r->found);
    if (s) return s;
    for (int q = 0; q < c->nroot; q++) {
        if (!r->found[q]) continue;
        if (q >= c->nlift) { /* a kink: nothing switches, CVODE only restarts */
            if (r->event) r->event(r->event_ctx, t, x, 2, c->kink_elem[q - c->nlift]);
            continue;
        }
        int j = c->root_contact[q];
        c->in_contact[j] = !c->in_contact[j];
        c->rootdir[q] = c->in_contact[j] ? -1 : 1;
        if (c->in_contact[j]) st->touchdowns++;
        else st->liftoffs++;
        if (r->event) r->event(r->event_ctx, t, x, c->in_contact[j] ? 1 : 0, j);
    }
    st->events++;
    return MLPV_OK;
}

/* Restart CVODE at t, where the right-hand side jumps (its counters added up first). */
static mlpv_status restart(sim_run *r, double t)
{
    mlpv_status s = add_stats(r);
    if (s) return s;
    if ((r->ark ? ARKStepReset(r->cv, t, r->y) : CVodeReInit(r->cv, t, r->y)) != 0)
        return MLPV_FAIL(r->err, MLPV_ESOLVER, "%s restart failed at t = %.6g s",
                         r->ark ? "ARKODE" : "CVODE", t);
    if (!r->c.nroot) return MLPV_OK;
    return r->ark ? CV_CHECK(r, ARKStepSetRootDirection, r->cv, r->c.rootdir)
                  : CV_CHECK(r, CVodeSetRootDirection, r->cv, r->c.rootdir);
}

/* From t = 0 to T, one CVODE step at a time, segment by segment between the stop times;
 * CVODE restarts at each stop time and root event. */
static mlpv_status integrate(sim_run *r)
{
    mlpv_status s;
    record(r->p, &r->c, r->shapes, r->res, 0, 0.0, N_VGetArrayPointer(r->y), r->xdot);
    r->found = malloc((size_t)(r->c.nroot ? r->c.nroot : 1) * sizeof(int));
    if (!r->found) return MLPV_FAIL(r->err, MLPV_ENOMEM, "root flags");
    double t = 0;
    int k = 1, ev = 0, flag = 0;
    r->budget = r->o->max_steps > 0 ? r->o->max_steps : MLPV_SIM_TOTAL_STEPS;
    while (k < r->nt) {
        while (ev < r->nstops && r->stops[ev] <= t + 1e-12 * (1 + t)) ev++;
        double tstop = ev < r->nstops ? r->stops[ev] : r->T, tret = t;
        /* the plant seen from inside the segment: one-sided at the stops (mlpv__sim_inside) */
        r->c.window[0] = ev > 0 ? r->stops[ev - 1] : 0;
        r->c.window[1] = ev < r->nstops ? r->stops[ev] : INFINITY;
        if (++r->steps > r->budget)
            return MLPV_FAIL(r->err, MLPV_ESOLVER,
                             "the run took %ld CVODE steps by t = %.6g s of %g s, its budget "
                             "(simulate.max_steps): an extreme mass, stiffness or damping makes "
                             "the steps tiny; check the scenario, or raise the budget",
                             r->budget, t, r->T);
        if ((s = one_step(r, tstop, &tret, &flag)) || (s = output_rows(r, tret, &k))) return s;
        t = tret;
        int reinit = t >= tstop - 1e-12 * (1 + tstop);
        if (flag == CV_ROOT_RETURN) { /* lift-off, touchdown or a kink */
            if ((s = handle_roots(r, t))) return s;
            reinit = 1;
        }
        if (reinit && k < r->nt && (s = restart(r, t))) return s;
    }
    return MLPV_OK;
}

/* The last counters, and the response checked finite. */
static mlpv_status finish(sim_run *r)
{
    mlpv_status s = add_stats(r);
    if (s) return s;
    const mlpv_sim_result *res = r->res;
    for (size_t i = 0; i < (size_t)res->nt * (size_t)res->npoints; i++)
        if (!isfinite(res->w[i]))
            return MLPV_FAIL(r->err, MLPV_ENUMERIC, "the response became non-finite");
    return MLPV_OK;
}

/* Everything a run holds (its result is the caller's); a run stopped anywhere is accepted. */
static void free_run(sim_run *r)
{
    sim_ctx *c = &r->c;
    if (r->cv && r->ark) ARKStepFree(&r->cv);
    else if (r->cv) CVodeFree(&r->cv);
    if (r->LS) SUNLinSolFree(r->LS);
    mlpv__woodbury_free(r->wb);
    if (r->y) N_VDestroy(r->y);
    if (r->av) N_VDestroy(r->av);
    if (r->yk) N_VDestroy(r->yk);
    if (r->sun) SUNContext_Free(&r->sun);
    mlpv_plant_work_free(c->w);
    free(c->in_contact), free(c->root_contact), free(c->rootdir), free(r->stops);
    free(c->kink_elem), free(c->kink_rate), free(c->kink_at), free(c->delta0);
    free(r->xdot), free(r->found), free(r->shapes);
}

mlpv_status mlpv_simulate(const mlpv_plant *p, const mlpv_sim_options *o, mlpv_sim_result *res,
                          mlpv_error *err)
{
    return mlpv_simulate_events(p, o, NULL, NULL, res, err);
}

static mlpv_status run(const mlpv_plant *p, const mlpv_sim_options *o, mlpv_sim_event_fn event,
                       void *event_ctx, void (*abandon)(void *), void *abandon_ctx,
                       mlpv_sim_result *res, mlpv_error *err);

mlpv_status mlpv_simulate_events(const mlpv_plant *p, const mlpv_sim_options *o,
                                 mlpv_sim_event_fn event, void *event_ctx, mlpv_sim_result *res,
                                 mlpv_error *err)
{
    if (!p || !o || !res) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    memset(res, 0, sizeof *res);
    return run(p, o, event, event_ctx, NULL, NULL, res, err);
}

mlpv_status mlpv_simulate_into(const mlpv_plant *p, const mlpv_sim_options *o,
                               mlpv_sim_result *res, mlpv_error *err)
{
    if (!p || !o || !res) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    memset(&res->stats, 0, sizeof res->stats);
    return run(p, o, NULL, NULL, NULL, NULL, res, err);
}

mlpv_status mlpv__simulate_abandoned(const mlpv_plant *p, const mlpv_sim_options *o,
                                     void (*abandon)(void *), void *ctx, mlpv_sim_result *res,
                                     mlpv_error *err)
{
    if (!p || !o || !res) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    memset(res, 0, sizeof *res);
    return run(p, o, NULL, NULL, abandon, ctx, res, err);
}

static mlpv_status run(const mlpv_plant *p, const mlpv_sim_options *o, mlpv_sim_event_fn event,
                       void *event_ctx, void (*abandon)(void *), void *abandon_ctx,
                       mlpv_sim_result *res, mlpv_error *err)
{
    sim_run r = {.p = p, .o = o, .event = event, .event_ctx = event_ctx, .res = res, .err = err,
                 .c = {.p = p, .err = err}};
    mlpv_status s = check_options(p, o, &r.T, &r.dt, err);
    if (s) return s;
    if (o->method == MLPV_SIM_MODAL && !mlpv__sim_modal_applies(p))
        return MLPV_FAIL(err, MLPV_EINVAL, "the modal solution needs vehicles without states "
                                           "(moving forces)");
    if (o->method == MLPV_SIM_MODAL || (o->method == MLPV_SIM_AUTO && mlpv__sim_modal_applies(p))) {
        s = mlpv__sim_modal(p, o, r.T, r.dt, res, err); /* sim_modal.c */
        if (s && abandon) abandon(abandon_ctx);
        if (s) mlpv_sim_result_clear(res);
        return s;
    }
    r.lmm = choose_method(p, &r.maxord, &r.rtol);
    if (o->method == MLPV_SIM_SDIRK) r.rtol = MLPV_SIM_SDIRK_RTOL;
    if (o->rtol > 0) r.rtol = o->rtol;
    r.nt = (int)floor(r.T / r.dt + 1e-9) + 1;

    struct timespec c0, c1;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
    if (!(s = alloc_run(&r)) && !(s = find_events(&r)) && !(s = setup_cvode(&r)) &&
        !(s = integrate(&r)))
        s = finish(&r);
    /* one clean-up, whichever step failed */
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);
    res->stats.cpu_seconds =
        (double)(c1.tv_sec - c0.tv_sec) + 1e-9 * (double)(c1.tv_nsec - c0.tv_nsec);
    free_run(&r);
    if (s && abandon) abandon(abandon_ctx);
    if (s) mlpv_sim_result_clear(res);
    return s;
}
