/* Tuning the seed paper's platoon (examples/tune_platoon.json): one passive suspension
 * shared by five 30 t vehicles, frequency and damping ratio, worst-case frozen H-infinity
 * norm d -> w@10 over 33 positions. Prints evaluations per second, the time to the
 * optimum (within 1 % of the final objective: the accuracy asked of both), and the ratio
 * against a plain uniform grid search measured in the same run: one 33x33 grid, whose
 * nested 5x5, 9x9 and 17x17 subgrids are read off it (cost of a grid: its evaluations at
 * the measured time per evaluation). Usage: bench_tune [max_evals] [threads] */
#include "mlpv/synth.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

extern void openblas_set_num_threads(int n) __attribute__((weak));

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static mlpv_plant *platoon(void)
{
    mlpv_error e;
    mlpv_continuum *c = NULL;
    double z = 0.05;
    if (mlpv_continuum_simply_supported(20, 1e4, 0, 2, &z, 1, 10, &c, &e)) return NULL;
    mlpv_vehicle *v = calloc(5, sizeof *v);
    for (int i = 0; i < 5; i++)
        if (mlpv_vehicle_sprung_mass_freq(&v[i], 3e4, 15, 0.1, &e) || mlpv_vehicle_set_motion(&v[i], -15.0 * i, 30, 0, &e))
            return NULL;
    mlpv_plant *p = NULL;
    if (mlpv_plant_create(c, v, 5, NULL, 9.81, MLPV_CONTACT_BILATERAL, &p, &e)) return NULL;
    return p;
}

typedef struct {
    double t0, t[4096], best[4096];
    int n;
} trace;

static void progress(void *ctx, int evals, int max_evals, double best)
{
    trace *tr = ctx;
    if (tr->n < 4096) tr->t[tr->n] = now() - tr->t0, tr->best[tr->n++] = best;
}

int main(int argc, char **argv)
{
    int max_evals = argc > 1 ? atoi(argv[1]) : 150, threads = argc > 2 ? atoi(argv[2]) : 2;
    if (openblas_set_num_threads) openblas_set_num_threads(1);
    mlpv_plant *p = platoon();
    mlpv_tune_spec *s = malloc(sizeof *s);
    mlpv_tune_result *r = malloc(sizeof *r);
    mlpv_error e;
    if (!p || !s || !r) return 1;
    mlpv_tune_spec_default(s, p);
    snprintf(s->outputs[0], 32, "w@10");
    s->npos = 33, s->from = 0, s->to = 80, s->threads = threads, s->max_evals = max_evals;
    const char *g[] = {"frequency", "damping_ratio"};
    if (mlpv_controller_set_suspension(&s->k, p, MLPV_SUSP_PASSIVE, 1, 2, g, 0, NULL, &e)) return 1;
    s->lo[0] = 1, s->hi[0] = 20, s->lo[1] = 0.05, s->hi[1] = 0.6;
    static trace tr;
    mlpv_tune_opts o = {progress, &tr};
    tr.t0 = now();
    if (mlpv_tune(p, s, &o, r, &e)) {
        fprintf(stderr, "tune failed: %s\n", e.message);
        return 1;
    }
    double eps = r->evals / r->seconds, target = 1.01 * r->tuned.objective, t1 = NAN;
    int e1 = 0;
    for (int i = 0; i < tr.n && isnan(t1); i++)
        if (tr.best[i] <= target) t1 = tr.t[i], e1 = i + 1;
    printf("bench_tune: paper platoon, shared passive suspension (2 parameters), hinf_max over 33 "
           "positions, %d threads\n", threads);
    printf("  %s: %d evaluations in %.2f s (%.1f evaluations/s); within 1%% of the optimum after %d "
           "evaluations, %.2f s (best after %.2f s)\n",
           r->algorithm, r->evals, r->seconds, eps, e1, t1, r->seconds_to_best);
    printf("  objective %.6g -> %.6g at f = %.5g Hz, zeta = %.5g\n", r->passive.objective, r->tuned.objective,
           r->k.value[0], r->k.value[1]);
    enum { NG = 33 };
    static double grid[NG][NG];
    double t0 = now();
    for (int i = 0; i < NG; i++)
        for (int j = 0; j < NG; j++) {
            double x[2] = {1 + 19.0 * i / (NG - 1), 0.05 + 0.55 * j / (NG - 1)};
            mlpv_tune_value v;
            if (mlpv_tune_evaluate(p, s, x, &v, &e)) return 1;
            grid[i][j] = v.objective;
        }
    double per = (now() - t0) / (NG * NG);
    int reached = 0;
    for (int N = 5; N <= NG && !reached; N = 2 * N - 1) {
        int step = (NG - 1) / (N - 1);
        double best = INFINITY;
        for (int i = 0; i < NG; i += step)
            for (int j = 0; j < NG; j += step) best = fmin(best, grid[i][j]);
        reached = best <= target;
        printf("  grid %2dx%-2d: best %.6g (%+.2f%% from the tuned optimum), %4d evaluations, %.1f s%s\n", N, N,
               best, 100 * (best / r->tuned.objective - 1), N * N, N * N * per,
               reached ? "  <- within 1%" : "");
        if (reached)
            printf("  ratio grid / tune to 1%%: %.1fx in evaluations, %.1fx in time\n", (double)N * N / e1,
                   N * N * per / t1);
    }
    if (!reached)
        printf("  no grid up to 33x33 gets within 1%%: ratio grid / tune > %.1fx in evaluations, > %.1fx in time "
               "(lower bounds)\n", (double)NG * NG / e1, NG * NG * per / t1);
    /* Gradient-based minimax (LD_MMA on t with f_k <= t): analytic gradients (the singular
     * vectors at each point's peak) against forward differences of full evaluations, from
     * 2.5 Hz / 0.25, the same budget; time to within 1 % of the optimum above. */
    double tg[2] = {NAN, NAN}, fg[2];
    int eg[2] = {0, 0}, ng[2] = {0, 0}, evg[2] = {0, 0};
    for (int fd = 0; fd < 2; fd++) {
        mlpv_tune_spec_default(s, p);
        snprintf(s->outputs[0], 32, "w@10");
        s->npos = 33, s->from = 0, s->to = 80, s->threads = threads, s->max_evals = max_evals;
        if (mlpv_controller_set_suspension(&s->k, p, MLPV_SUSP_PASSIVE, 1, 2, g, 0, NULL, &e)) return 1;
        s->lo[0] = 1, s->hi[0] = 20, s->lo[1] = 0.05, s->hi[1] = 0.6;
        s->k.value[0] = 2.5, s->k.value[1] = 0.25; /* a local method needs the basin: 15 Hz is flat */
        snprintf(s->algorithm, sizeof s->algorithm, "LD_MMA");
        s->gradient = fd ? MLPV_GRADIENT_FD : MLPV_GRADIENT_ANALYTIC;
        tr.n = 0, tr.t0 = now();
        if (mlpv_tune(p, s, &o, r, &e)) {
            fprintf(stderr, "tune LD_MMA failed: %s\n", e.message);
            return 1;
        }
        fg[fd] = r->tuned.objective, ng[fd] = r->gradients, evg[fd] = r->evals;
        for (int i = 0; i < tr.n && isnan(tg[fd]); i++)
            if (tr.best[i] <= target) tg[fd] = tr.t[i], eg[fd] = i + 1;
        printf("  LD_MMA minimax, %s gradients: %d evaluations (%d analytic gradients), objective %.6g "
               "(%+.2f%% against the default's); within 1%% of the default's after %d evaluations, %.2f s\n",
               fd ? "finite-difference" : "analytic", evg[fd], ng[fd], fg[fd], 100 * (fg[fd] / target * 1.01 - 1),
               eg[fd], tg[fd]);
    }
    if (!isnan(tg[0]) && !isnan(tg[1]))
        printf("  ratio finite differences / analytic to 1%%: %.1fx in evaluations, %.1fx in time\n",
               (double)eg[1] / eg[0], tg[1] / tg[0]);
    free(s), free(r);
    mlpv_plant_free(p);
    return 0;
}
