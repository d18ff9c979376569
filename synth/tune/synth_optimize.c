/* Tuning with NLopt: the free parameters scaled to [0, 1] inside their bounds; by default a
 * bounded global stage (GN_DIRECT_L) then a local polish (hinf_max: LD_MMA in minimax form
 * with analytic gradients; h2_mean: LD_LBFGS with them; else LN_BOBYQA, or LN_COBYLA under
 * constraints). NLopt 2.7.1 pitfalls guarded against: COBYLA returns its last point, not
 * its best; SLSQP and COBYLA can report success from an infeasible point; ROUNDOFF_LIMITED
 * near nonsmooth optima. So every evaluation passes through one callback that keeps the
 * best feasible point, and that point is re-evaluated from scratch at the end. */
#include "synth_impl.h"
#include "util.h"

#include "defaults.h"

#include <math.h>
#include <nlopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define NMAX (MLPV_SYNTH_MAX_PARAMS + 1)

typedef struct {
    const mlpv_plant *open;
    const mlpv_tune_spec *spec;
    const mlpv_tune_opts *o;
    int n, idx[NMAX]; /* free parameters */
    double scale;     /* objective normaliser: the passive objective when finite */
    int evals, max_evals, ncons;
    double t0, max_time;
    double best, best_merit, best_x[MLPV_SYNTH_MAX_PARAMS], t_best;
    int have_feasible;
    double *fk;       /* npos per-point norms of the last evaluation (minimax) */
    double *wk;       /* npos their peak frequencies (hinf_max) */
    double *gk;       /* npos x n analytic gradient rows (hinf_max) */
    int ngrad;        /* analytic gradients computed */
    double *rows;     /* npos + 3: the minimax rows' values at the point (differences) */
    double *tol;      /* npos + 3: their tolerances */
    double last_z[NMAX];
    int have_last;
    mlpv_tune_value last;
    mlpv_status status;
    mlpv_error *err;
    nlopt_opt cur;
    int penalty;      /* constraints folded into the objective */
    int stabilise;    /* phase 1: minimise the worst frozen abscissa, stop below stop_at */
    double stop_at;
    mlpv_tune_value best_v; /* the value at best_x */
} tctx;

static void to_params(const tctx *c, const double *z, double *x)
{
    const mlpv_tune_spec *s = c->spec;
    for (int i = 0; i < s->k.np; i++) x[i] = s->lo[i];
    for (int j = 0; j < c->n; j++) {
        int i = c->idx[j];
        double zj = fmin(1, fmax(0, z[j]));
        x[i] = s->lo[i] + zj * (s->hi[i] - s->lo[i]);
    }
}

/* Constraint values, <= 0 when satisfied, scaled to be O(1). */
static int constraints(const tctx *c, const mlpv_tune_value *v, double *g)
{
    const mlpv_tune_spec *s = c->spec;
    int m = 0;
    if (s->has_abscissa) g[m++] = isfinite(v->abscissa) ? v->abscissa - s->abscissa_max : MLPV_TUNE_UNSTABLE;
    if (s->has_force) g[m++] = v->force / s->force_max - 1;
    if (s->has_stroke) g[m++] = v->stroke / s->stroke_max - 1;
    return m;
}

static double merit(const tctx *c, const mlpv_tune_value *v)
{
    double g[3], pen = 0;
    int m = constraints(c, v, g);
    for (int i = 0; i < m; i++) pen += fmax(0, g[i]);
    if (!isfinite(v->objective)) /* unstable: large, but ordered by how unstable */
        return MLPV_TUNE_UNSTABLE + 10 * pen +
               (isfinite(v->abscissa) ? 10 * fmax(0, v->abscissa) : MLPV_TUNE_UNSTABLE);
    return v->objective / c->scale + 10 * pen;
}

/* Evaluate at scaled point z (cached: NLopt asks for objective and constraints apart). */
static const mlpv_tune_value *eval_z(tctx *c, const double *z)
{
    if (c->have_last && !memcmp(z, c->last_z, (size_t)c->n * sizeof *z)) return &c->last;
    if (c->status) return NULL;
    double x[MLPV_SYNTH_MAX_PARAMS];
    to_params(c, z, x);
    mlpv_status s = mlpv__synth_evaluate_points(c->open, c->spec, x, &c->last, c->fk, c->wk, c->err);
    if (s) {
        c->status = s;
        if (c->cur) nlopt_force_stop(c->cur);
        return NULL;
    }
    memcpy(c->last_z, z, (size_t)c->n * sizeof *z);
    c->have_last = 1;
    c->evals++;
    double mr = merit(c, &c->last);
    if (c->last.feasible ? (!c->have_feasible || c->last.objective < c->best)
                         : (!c->have_feasible && mr < c->best_merit)) {
        if (c->last.feasible) c->best = c->last.objective, c->have_feasible = 1;
        c->best_merit = mr, c->best_v = c->last;
        memcpy(c->best_x, x, (size_t)c->spec->k.np * sizeof *x);
        c->t_best = mlpv__now() - c->t0;
    }
    if (c->o && c->o->progress)
        c->o->progress(c->o->progress_ctx, c->evals, c->max_evals, c->have_feasible ? c->best : NAN);
    if (c->cur && (c->evals >= c->max_evals || (c->max_time > 0 && mlpv__now() - c->t0 > c->max_time)))
        nlopt_force_stop(c->cur);
    return &c->last;
}

/* A grid point's value in the minimax form: its norm over the scale; an unstable point
 * (+INFINITY) counts as MLPV_TUNE_UNSTABLE, 1000 times the passive worst case. */
static double point_value(const tctx *c, const double *fk, int k)
{
    return fk && isfinite(fk[k]) ? fk[k] / c->scale : MLPV_TUNE_UNSTABLE;
}

/* Forward differences in the scaled variables (step MLPV_TUNE_FD_STEP of the box) of fn(z). */
typedef double (*zfun)(tctx *c, const double *z, int which);

#define WHICH_ABSCISSA (-2) /* f_merit: the worst frozen abscissa (phase 1) */

static double f_merit(tctx *c, const double *z, int which)
{
    const mlpv_tune_value *v = eval_z(c, z);
    if (!v) return HUGE_VAL;
    if (which == WHICH_ABSCISSA) return isfinite(v->abscissa) ? v->abscissa : MLPV_TUNE_UNSTABLE;
    if (which < 0)
        return c->penalty                ? merit(c, v)
               : isfinite(v->objective) ? v->objective / c->scale
                                        : MLPV_TUNE_UNSTABLE;
    if (which < c->spec->npos) return c->fk[which] / c->scale;
    double g[3];
    constraints(c, v, g);
    return g[which - c->spec->npos];
}

static void fd_grad(tctx *c, const double *z, double f0, double *grad, int which)
{
    double zz[NMAX];
    memcpy(zz, z, (size_t)c->n * sizeof *z);
    for (int j = 0; j < c->n; j++) {
        double h = zz[j] > 0.5 ? -MLPV_TUNE_FD_STEP : MLPV_TUNE_FD_STEP;
        zz[j] = z[j] + h;
        grad[j] = (f_merit(c, zz, which) - f0) / h;
        zz[j] = z[j];
    }
    eval_z(c, z); /* restore the cache at z */
}

/* Analytic d(fk / scale) / dz of the hinf_max or h2_mean points at z into c->gk
 * (synth_gradient.c); 0 when the objective is another or the computation fails (then
 * finite differences). */
static int norm_rows(tctx *c, const double *z)
{
    mlpv_objective ob = c->spec->objective;
    if ((ob != MLPV_OBJ_HINF_MAX && ob != MLPV_OBJ_H2_MEAN) || c->spec->gradient != MLPV_GRADIENT_ANALYTIC ||
        c->spec->frozen)
        return 0;
    if (!eval_z(c, z)) return 0;
    double x[MLPV_SYNTH_MAX_PARAMS];
    to_params(c, z, x);
    mlpv_error e;
    if (mlpv__synth_norm_gradient(c->open, c->spec, x, c->fk, c->wk, c->n, c->idx, c->gk, &e)) return 0;
    for (int k = 0; k < c->spec->npos; k++)
        for (int j = 0; j < c->n; j++) /* unstable points (a constant) are flat */
            c->gk[(size_t)k * c->n + j] = isfinite(c->fk[k]) ? c->gk[(size_t)k * c->n + j] / c->scale : 0;
    c->ngrad++;
    if (c->cur && c->max_time > 0 && mlpv__now() - c->t0 > c->max_time) nlopt_force_stop(c->cur); /* max_time counts gradients too */
    return 1;
}

static double obj_cb(unsigned n, const double *z, double *grad, void *data)
{
    tctx *c = data;
    double f = f_merit(c, z, c->stabilise ? WHICH_ABSCISSA : -1);
    if (!grad) return f;
    if (c->stabilise) {
        fd_grad(c, z, f, grad, WHICH_ABSCISSA);
        return f;
    }
    if (!c->penalty && isfinite(c->last.objective) && norm_rows(c, z)) {
        int np = c->spec->npos;
        if (c->spec->objective == MLPV_OBJ_HINF_MAX) { /* the max: its largest point's */
            int kmax = 0;
            for (int k = 1; k < np; k++)
                if (c->fk[k] > c->fk[kmax]) kmax = k;
            memcpy(grad, c->gk + (size_t)kmax * c->n, n * sizeof *grad);
        } else { /* sqrt(mean fk^2): sum fk dfk / (np F) */
            double F = c->last.objective;
            for (unsigned j = 0; j < n; j++) {
                double acc = 0;
                for (int k = 0; k < np; k++) acc += c->fk[k] * c->gk[(size_t)k * c->n + j];
                grad[j] = F > 0 ? acc / (np * F) : 0;
            }
        }
        return f;
    }
    fd_grad(c, z, f, grad, -1);
    return f;
}

static void cons_cb(unsigned m, double *res, unsigned n, const double *z, double *grad, void *data)
{
    tctx *c = data;
    const mlpv_tune_value *v = eval_z(c, z);
    double g[3] = {MLPV_TUNE_UNSTABLE, MLPV_TUNE_UNSTABLE, MLPV_TUNE_UNSTABLE};
    if (v) constraints(c, v, g);
    for (unsigned i = 0; i < m; i++) res[i] = g[i];
    if (grad)
        for (unsigned i = 0; i < m; i++) fd_grad(c, z, res[i], grad + (size_t)i * n, c->spec->npos + (int)i);
}

/* Minimax form: variables [z; t], minimise t subject to f_k(z) / scale <= t and the
 * constraints. */
static double t_cb(unsigned n, const double *zt, double *grad, void *data)
{
    if (grad) memset(grad, 0, n * sizeof *grad), grad[n - 1] = 1;
    return zt[n - 1];
}

static void minimax_cb(unsigned m, double *res, unsigned n, const double *zt, double *grad, void *data)
{
    tctx *c = data;
    int np = c->spec->npos;
    const mlpv_tune_value *v = eval_z(c, zt);
    double g[3] = {MLPV_TUNE_UNSTABLE, MLPV_TUNE_UNSTABLE, MLPV_TUNE_UNSTABLE};
    if (v) constraints(c, v, g);
    for (int k = 0; k < np; k++) res[k] = point_value(c, v ? c->fk : NULL, k) - zt[n - 1];
    for (unsigned i = (unsigned)np; i < m; i++) res[i] = g[i - np];
    if (!grad) return;
    double *f0 = c->rows; /* npos + 3 */
    memcpy(f0, res, m * sizeof *res);
    memset(grad, 0, (size_t)m * n * sizeof *grad);
    double zz[NMAX + 1];
    memcpy(zz, zt, n * sizeof *zt);
    int analytic = norm_rows(c, zt);
    if (analytic)
        for (int k = 0; k < np; k++) memcpy(grad + (size_t)k * n, c->gk + (size_t)k * c->n, (size_t)c->n * sizeof *grad);
    for (int j = 0; j < c->n && (!analytic || m > (unsigned)np); j++) {
        /* one evaluation per direction gives every row (only the constraints' if analytic) */
        double h = zz[j] > 0.5 ? -MLPV_TUNE_FD_STEP : MLPV_TUNE_FD_STEP;
        zz[j] = zt[j] + h;
        const double *fk = eval_z(c, zz) ? c->fk : NULL;
        double gg[3] = {MLPV_TUNE_UNSTABLE, MLPV_TUNE_UNSTABLE, MLPV_TUNE_UNSTABLE};
        if (fk) constraints(c, &c->last, gg);
        for (int k = 0; k < np && !analytic; k++)
            grad[(size_t)k * n + j] = (point_value(c, fk, k) - (f0[k] + zt[n - 1])) / h;
        for (unsigned i = (unsigned)np; i < m; i++) grad[(size_t)i * n + j] = (gg[i - np] - f0[i]) / h;
        zz[j] = zt[j];
    }
    for (int k = 0; k < np; k++) grad[(size_t)k * n + n - 1] = -1;
    eval_z(c, zt);
}

int mlpv_tune_algorithm_known(const char *name)
{
    return name && (int)nlopt_algorithm_from_string(name) >= 0;
}

static int takes_constraints(const char *a)
{
    static const char *const L[] = {"LN_COBYLA", "LD_MMA", "LD_CCSAQ", "LD_SLSQP", "GN_ISRES",
                                    "GN_ORIG_DIRECT", "GN_ORIG_DIRECT_L", "GN_AGS", NULL};
    for (int i = 0; L[i]; i++)
        if (!strcmp(a, L[i])) return 1;
    return !strncmp(a, "AUGLAG", 6);
}

/* One NLopt stage from z (updated to the returned point). */
static mlpv_status stage(tctx *c, const char *name, int budget, double step, double *z,
                         int *result, mlpv_error *err)
{
    nlopt_algorithm alg = nlopt_algorithm_from_string(name);
    if ((int)alg < 0)
        return MLPV_FAIL(err, MLPV_EINVAL, "unknown NLopt algorithm \"%.60s\" (e.g. GN_DIRECT_L, "
                                           "LN_BOBYQA, LN_COBYLA, LD_SLSQP)", name);
    const mlpv_tune_spec *s = c->spec;
    int grad = name[1] == 'D',
        minimax = !c->stabilise && grad && takes_constraints(name) && s->objective == MLPV_OBJ_HINF_MAX;
    unsigned n = (unsigned)c->n + (minimax ? 1 : 0);
    nlopt_opt opt = nlopt_create(alg, n), loc = NULL;
    mlpv_status st = MLPV_OK;
    if (!opt) return MLPV_FAIL(err, MLPV_ESOLVER, "NLopt cannot create %s for %u variables", name, n);
    double lo[NMAX + 1], hi[NMAX + 1], zt[NMAX + 1], *tol = c->tol; /* npos + 3 */
    for (int j = 0; j < c->n; j++) lo[j] = 0, hi[j] = 1, zt[j] = z[j];
    for (int i = 0; i < s->npos + 3; i++) tol[i] = MLPV_TUNE_CONSTRAINT_TOL;
    c->penalty = !c->stabilise && !takes_constraints(name) && c->ncons > 0;
    if (minimax) {
        const mlpv_tune_value *v = eval_z(c, z);
        double t0 = 0;
        for (int k = 0; v && k < s->npos; k++) t0 = fmax(t0, point_value(c, c->fk, k));
        lo[n - 1] = 0, hi[n - 1] = HUGE_VAL, zt[n - 1] = t0;
    }
    nlopt_set_lower_bounds(opt, lo);
    nlopt_set_upper_bounds(opt, hi);
    if (!strncmp(name, "AUGLAG", 6) || strstr(name, "MLSL")) {
        loc = nlopt_create(grad ? NLOPT_LD_LBFGS : NLOPT_LN_BOBYQA, n);
        if (loc) nlopt_set_ftol_rel(loc, MLPV_TUNE_FTOL_REL), nlopt_set_local_optimizer(opt, loc);
    }
    nlopt_result r;
    if (minimax) {
        r = nlopt_set_min_objective(opt, t_cb, c);
        if (r > 0) r = nlopt_add_inequality_mconstraint(opt, (unsigned)(s->npos + c->ncons), minimax_cb, c, tol);
    } else {
        r = nlopt_set_min_objective(opt, obj_cb, c);
        if (c->stabilise) nlopt_set_stopval(opt, c->stop_at);
        else if (r > 0 && !c->penalty && c->ncons > 0)
            r = nlopt_add_inequality_mconstraint(opt, (unsigned)c->ncons, cons_cb, c, tol);
    }
    if (r < 0) {
        st = MLPV_FAIL(err, MLPV_ESOLVER, "NLopt refused the %s problem: %s", name,
                       nlopt_get_errmsg(opt) ? nlopt_get_errmsg(opt) : nlopt_result_to_string(r));
        goto done;
    }
    nlopt_set_maxeval(opt, budget > 1 ? budget : 1);
    nlopt_set_ftol_rel(opt, MLPV_TUNE_FTOL_REL);
    nlopt_set_xtol_rel(opt, MLPV_TUNE_XTOL_REL);
    if (c->max_time > 0) nlopt_set_maxtime(opt, fmax(1e-3, c->max_time - (mlpv__now() - c->t0)));
    if (step > 0 && !grad) nlopt_set_initial_step1(opt, step);
    if (step > 0 && minimax) { /* the t step must not be scaled like z */
        double dx[NMAX + 1];
        for (unsigned j = 0; j < n; j++) dx[j] = step;
        dx[n - 1] = fmax(1e-3, 0.1 * zt[n - 1]);
        nlopt_set_initial_step(opt, dx);
    }
    nlopt_srand(s->seed);
    double f;
    c->cur = opt;
    r = nlopt_optimize(opt, zt, &f);
    c->cur = NULL;
    *result = (int)r;
    if (c->status) st = c->status;
    else if (r < 0 && r != NLOPT_FORCED_STOP && r != NLOPT_ROUNDOFF_LIMITED && !c->have_last)
        st = MLPV_FAIL(err, MLPV_ESOLVER, "%s failed: %s", name, nlopt_result_to_string(r));
    for (int j = 0; j < c->n; j++) z[j] = fmin(1, fmax(0, zt[j]));
done:
    nlopt_destroy(loc);
    nlopt_destroy(opt);
    return st;
}

/* z: the scaled box point of parameters x. */
static void to_z(const tctx *c, const double *x, double *z)
{
    const mlpv_tune_spec *s = c->spec;
    for (int j = 0; j < c->n; j++) {
        int i = c->idx[j];
        z[j] = (x[i] - s->lo[i]) / (s->hi[i] - s->lo[i]);
    }
}

/* Phase 1, when the start is frozen-unstable (a frozen norm is then infinite and orders
 * nothing): minimise the worst frozen abscissa, which is finite, until it is below
 * -MLPV_TUNE_STABLE_MARGIN: a global stage with half the budget, then, if no point is
 * stable yet, a local one from the best point with the rest.
 * Then phase 2 tunes the norm from there, normalised by the norm found. 1 if stabilised.
 * The global stage is a controlled random search (seeded by tune.seed): the abscissa has
 * local minima on the box's faces, and DIRECT_L, locally biased, sat in one (a moving
 * sprung mass at 60 m/s, stable only below about 2.3 Hz of [1, 20] Hz: DIRECT_L ended at 20 Hz
 * after 69 evaluations, CRS2 found 1.48 Hz within 30). */
#define PHASE1_GLOBAL "GN_CRS2_LM"
static int stabilise(tctx *c, double *z, int *rc, mlpv_status *st, mlpv_error *err)
{
    c->stabilise = 1;
    c->stop_at = -MLPV_TUNE_STABLE_MARGIN;
    *st = stage(c, PHASE1_GLOBAL, c->max_evals / 2 - c->evals, 0, z, rc, err);
    if (!*st && !isfinite(c->best_v.objective) && c->evals < c->max_evals) {
        to_z(c, c->best_x, z);
        *st = stage(c, c->n >= 2 ? "LN_BOBYQA" : "LN_COBYLA", c->max_evals - c->evals, MLPV_TUNE_POLISH_STEP, z, rc, err);
    }
    c->stabilise = 0;
    int stable = isfinite(c->best_v.objective);
    if (stable) { /* phase 2's scale: the norm at the stabilised point */
        c->scale = c->best_v.objective > 0 ? c->best_v.objective : 1;
        c->best_merit = merit(c, &c->best_v);
        to_z(c, c->best_x, z);
    }
    return stable;
}

mlpv_status mlpv_tune(const mlpv_plant *open, const mlpv_tune_spec *spec, const mlpv_tune_opts *o,
                      mlpv_tune_result *res, mlpv_error *err)
{
    if (!open || !spec || !res) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    memset(res, 0, sizeof *res);
    const mlpv_controller *k = &spec->k;
    if (k->np < 1) return MLPV_FAIL(err, MLPV_EINVAL, "nothing to tune: give a suspension or structure law");
    tctx *c = calloc(1, sizeof *c);
    if (!c) return MLPV_FAIL(err, MLPV_ENOMEM, "tuning");
    mlpv_status s = MLPV_OK;
    c->open = open, c->spec = spec, c->o = o, c->err = err;
    c->max_evals = spec->max_evals > 0 ? spec->max_evals : MLPV_TUNE_MAX_EVALS;
    c->max_time = spec->max_time;
    c->ncons = spec->has_abscissa + spec->has_force + spec->has_stroke;
    c->best = c->best_merit = HUGE_VAL;
    size_t npos = (size_t)(spec->npos > 0 ? spec->npos : 1);
    c->fk = calloc(npos, sizeof *c->fk), c->wk = calloc(npos, sizeof *c->wk);
    c->gk = calloc(npos * (size_t)(k->np > 0 ? k->np : 1), sizeof *c->gk);
    c->rows = calloc(npos + 3, sizeof *c->rows), c->tol = calloc(npos + 3, sizeof *c->tol);
    if (!c->fk || !c->wk || !c->gk || !c->rows || !c->tol) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "tuning");
        goto done;
    }
    for (int i = 0; i < k->np; i++) {
        if (!(isfinite(spec->lo[i]) && isfinite(spec->hi[i]) && spec->lo[i] <= spec->hi[i])) {
            s = MLPV_FAIL(err, MLPV_EINVAL, "%s: bounds must be finite [lo, hi] (got [%g, %g])",
                          k->name[i], spec->lo[i], spec->hi[i]);
            goto done;
        }
        if (spec->hi[i] > spec->lo[i]) c->idx[c->n++] = i;
    }
    c->t0 = mlpv__now();
    if ((s = mlpv_tune_evaluate(open, spec, NULL, &res->passive, err))) goto done;
    c->scale = isfinite(res->passive.objective) && res->passive.objective > 0 ? res->passive.objective : 1;
    double z[NMAX];
    for (int j = 0; j < c->n; j++) { /* start: the spec's values, clamped into the box */
        int i = c->idx[j];
        z[j] = fmin(1, fmax(0, (k->value[i] - spec->lo[i]) / (spec->hi[i] - spec->lo[i])));
    }
    int rc = 0, frozen = spec->objective == MLPV_OBJ_HINF_MAX || spec->objective == MLPV_OBJ_H2_MEAN;
    const mlpv_tune_value *v0 = eval_z(c, z);
    if (!v0) {
        s = c->status;
        goto done;
    }
    res->start_unstable = frozen && !isfinite(v0->objective);
    const char *phase1 = res->start_unstable ? "abscissa " PHASE1_GLOBAL ", then " : "";
    if (res->start_unstable && c->n > 0 && !stabilise(c, z, &rc, &s, err)) {
        if (s) goto done;
        snprintf(res->algorithm, sizeof res->algorithm, "abscissa " PHASE1_GLOBAL " (no stable point)");
        snprintf(res->note, sizeof res->note, "no stabilising point found in %d evaluations: the least "
                 "unstable has a worst frozen abscissa of %.4g 1/s", c->evals, c->best_v.abscissa);
    } else if (s) {
        goto done;
    } else if (c->n == 0) {
        snprintf(res->algorithm, sizeof res->algorithm, "none (every bound is a point)");
    } else if (spec->algorithm[0]) {
        s = stage(c, spec->algorithm, c->max_evals - c->evals, 0, z, &rc, err);
        snprintf(res->algorithm, sizeof res->algorithm, "%s%s", phase1, spec->algorithm);
    } else {
        /* the frozen norms have analytic gradients: polish with them (hinf_max in the
         * minimax form, h2_mean, which is smooth, by L-BFGS) */
        int an = spec->gradient == MLPV_GRADIENT_ANALYTIC && !c->ncons && !spec->frozen;
        const char *local = an && spec->objective == MLPV_OBJ_HINF_MAX  ? "LD_MMA"
                            : an && spec->objective == MLPV_OBJ_H2_MEAN ? "LD_LBFGS"
                            : c->ncons                                  ? "LN_COBYLA"
                            : c->n >= 2                                 ? "LN_BOBYQA"
                                                                        : "LN_COBYLA";
        int global = res->start_unstable ? c->evals + (int)(MLPV_TUNE_GLOBAL_SHARE * (c->max_evals - c->evals))
                                         : (int)(MLPV_TUNE_GLOBAL_SHARE * c->max_evals);
        s = stage(c, "GN_DIRECT_L", global - c->evals, 0, z, &rc, err);
        if (!s && c->evals < c->max_evals && !(c->max_time > 0 && mlpv__now() - c->t0 > c->max_time)) {
            /* polish from the best point seen (DIRECT's returned point is its best, but keep
             * the constraint-aware choice) */
            for (int j = 0; j < c->n; j++) {
                int i = c->idx[j];
                z[j] = (c->best_x[i] - spec->lo[i]) / (spec->hi[i] - spec->lo[i]);
            }
            s = stage(c, local, c->max_evals - c->evals, MLPV_TUNE_POLISH_STEP, z, &rc, err);
        }
        snprintf(res->algorithm, sizeof res->algorithm, "%sGN_DIRECT_L+%s", phase1, local);
    }
    if (s) goto done;
    res->nlopt_result = rc;
    res->evals = c->evals;
    res->seconds_to_best = c->t_best;
    /* the returned point vs the best seen: NLopt's own answer is not trusted */
    double xr[MLPV_SYNTH_MAX_PARAMS];
    to_params(c, z, xr);
    if (res->note[0])
        ; /* phase 1 said why */
    else if (memcmp(xr, c->best_x, (size_t)k->np * sizeof *xr))
        snprintf(res->note, sizeof res->note, "kept the best %s point seen (the optimiser returned "
                 "another point, result %s)", c->have_feasible ? "feasible" : "(least infeasible)",
                 nlopt_result_to_string((nlopt_result)rc));
    else if (!c->have_feasible)
        snprintf(res->note, sizeof res->note, "no feasible point found: the least infeasible one");
    res->k = *k;
    memcpy(res->k.value, c->best_x, (size_t)k->np * sizeof *xr);
    if ((s = mlpv_tune_evaluate(open, spec, res->k.value, &res->tuned, err))) goto done;
    res->stable = !frozen || isfinite(res->tuned.objective);
    res->seconds = mlpv__now() - c->t0;
    res->gradients = c->ngrad;
done:
    free(c->fk), free(c->wk), free(c->gk), free(c->rows), free(c->tol);
    free(c);
    return s;
}
