/* What `mlpv analyze` would save by not matching the eigenvalues when analyze.compute has
 * no "eig" (perf issue, item 5). analyze.csv always has the abscissa and min_damping, so
 * the eigenvalues are always computed; mlpv_mat_eig already asks LAPACK for eigenvalues
 * only (dgeev "N", "N": no eigenvectors), so what only eig.csv and the root loci need is
 * the matching of the curves (mlpv_eig_track, Hungarian, O(nx^3) a point, serial). For the
 * seed paper's hard platoon (30 states) over analyze's default 201 positions, best of
 * --reps, one thread, in one run: the frozen sweep with every default computation (eig,
 * h2, hinf, lyap), with eigenvalues only, and the matching alone over the same points.
 * Usage: bench_analyze_eig [SCENARIO] [--reps N] */
#include "mlpv/analyze.h"
#include "mlpv/eigtrack.h"
#include "mlpv/scenario.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#if defined(__GNUC__)
extern void openblas_set_num_threads(int n) __attribute__((weak));
#endif

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void die(const mlpv_error *e)
{
    fprintf(stderr, "bench_analyze_eig: %s\n", e->message);
    exit(1);
}

/* Best time of reps sweeps with the given computations; the last result kept in r. */
static double sweep(const mlpv_scenario *sc, const mlpv_lpv_channels *ch, const double *pos,
                    int n, int all, int reps, mlpv_analysis *r)
{
    double best = INFINITY;
    for (int k = 0; k < reps; k++) {
        mlpv_analyze_opts o;
        mlpv_analyze_opts_default(&o);
        o.npos = n, o.position = pos, o.threads = 1, o.eig = 1;
        o.h2 = o.hinf = o.lyap = all;
        mlpv_error e;
        mlpv_error_clear(&e);
        mlpv_analysis_clear(r);
        double t0 = now();
        if (mlpv_analyze(sc->plant, ch, &o, r, &e)) die(&e);
        best = fmin(best, now() - t0);
    }
    return best;
}

int main(int argc, char **argv)
{
    const char *file = "examples/paper_hard.json";
    int reps = 5;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--reps") && i + 1 < argc) reps = atoi(argv[++i]);
        else file = argv[i];
    }
#if defined(__GNUC__)
    if (openblas_set_num_threads) openblas_set_num_threads(1);
#endif
    mlpv_error e;
    mlpv_error_clear(&e);
    mlpv_scenario *sc = NULL;
    if (mlpv_scenario_load(file, NULL, 0, &sc, &e)) die(&e);
    const mlpv_scenario_analyze *a = &sc->analyze;
    const char *in[MLPV_MAX_CHANNELS], *out[MLPV_MAX_CHANNELS];
    for (int i = 0; i < a->ninputs; i++) in[i] = a->inputs[i];
    for (int i = 0; i < a->noutputs; i++) out[i] = a->outputs[i];
    mlpv_lpv_channels ch;
    memset(&ch, 0, sizeof ch);
    if (mlpv_lpv_channels_parse(sc->plant, in, a->ninputs, out, a->noutputs, &ch, &e)) die(&e);
    int n = a->count;
    double *pos = malloc((size_t)n * sizeof *pos);
    for (int i = 0; i < n; i++) pos[i] = n == 1 ? a->from : a->from + (a->to - a->from) * i / (n - 1.0);
    mlpv_analysis r;
    memset(&r, 0, sizeof r);
    double t_all = sweep(sc, &ch, pos, n, 1, reps, &r);
    double t_eig = sweep(sc, &ch, pos, n, 0, reps, &r);
    /* the matching alone: the same calls the sweep makes, on its (matched) eigenvalues */
    int nx = r.nx;
    double *re = malloc((size_t)n * nx * sizeof *re), *im = malloc((size_t)n * nx * sizeof *im);
    double t_track = INFINITY;
    for (int k = 0; k < reps; k++) {
        memcpy(re, r.eig_re, (size_t)n * nx * sizeof *re);
        memcpy(im, r.eig_im, (size_t)n * nx * sizeof *im);
        double t0 = now();
        for (int i = 1; i < n; i++)
            if (mlpv_eig_track(nx, re + (size_t)(i - 1) * nx, im + (size_t)(i - 1) * nx,
                               i >= 2 ? re + (size_t)(i - 2) * nx : NULL,
                               i >= 2 ? im + (size_t)(i - 2) * nx : NULL, re + (size_t)i * nx,
                               im + (size_t)i * nx, &e))
                die(&e);
        t_track = fmin(t_track, now() - t0);
    }
    printf("bench_analyze_eig: %s, %d positions, %d states, best of %d, 1 thread\n", sc->name, n,
           nx, reps);
    printf("  frozen sweep, eig+h2+hinf+lyap  %9.3f ms\n", 1e3 * t_all);
    printf("  frozen sweep, eigenvalues only  %9.3f ms  (%.1f %% of the full sweep)\n", 1e3 * t_eig,
           100 * t_eig / t_all);
    printf("  matching alone (mlpv_eig_track) %9.3f ms  (%.2f %% of the full sweep, %.1f %% of "
           "eigenvalues only)\n",
           1e3 * t_track, 100 * t_track / t_all, 100 * t_track / t_eig);
    free(re), free(im), free(pos);
    mlpv_analysis_clear(&r);
    mlpv_lpv_channels_clear(&ch);
    mlpv_scenario_free(sc);
    return 0;
}
