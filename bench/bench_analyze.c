/* Benchmark: a 401-point H-infinity sweep of the seed paper's hard platoon (inputs d, output
 * w@10, 30 states), warm-started against cold-started, serial and with 2 threads, all in one
 * run. Target: the whole sweep in < 0.2 s. Optional: `bench_analyze --octave FILE` writes the
 * frozen systems of every 20th point as an Octave script that times norm(sys, inf) and prints
 * the ratio (run it with octave-cli if GNU Octave and its control package are installed).
 * Usage: bench_analyze [SCENARIO] [--octave FILE]   (default: examples/paper_hard.json) */
#include "mlpv/analyze.h"
#include "mlpv/norms.h"
#include "mlpv/scenario.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#if defined(__GNUC__)
extern void openblas_set_num_threads(int n) __attribute__((weak));
#endif

#define NPOS 401

static double clock_s(clockid_t id)
{
    struct timespec t;
    clock_gettime(id, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double now(void)
{
    return clock_s(CLOCK_MONOTONIC);
}

static int run(const mlpv_plant *p, const mlpv_lpv_channels *ch, const double *pos, int warm,
               int threads, int block, int reps, mlpv_analysis *r, double *best, double *cpu)
{
    mlpv_analyze_opts o;
    mlpv_error e;
    mlpv_analyze_opts_default(&o);
    o.npos = NPOS, o.position = pos, o.eig = 0, o.h2 = 0, o.lyap = 0,
    o.hinf = 1; /* H-infinity only */
    o.warm = warm, o.threads = threads, o.block = block;
    *best = *cpu = INFINITY;
    for (int k = 0; k < reps; k++) {
        mlpv_analysis_clear(r);
        double c0 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
        if (mlpv_analyze(p, ch, &o, r, &e)) {
            fprintf(stderr, "bench_analyze: %s\n", e.message);
            return 1;
        }
        double c = clock_s(CLOCK_PROCESS_CPUTIME_ID) - c0;
        if (r->seconds < *best) *best = r->seconds;
        if (c < *cpu) *cpu = c;
    }
    return 0;
}

static long iterations(const mlpv_analysis *r)
{
    long n = 0;
    for (int k = 0; k < r->npoints; k++)
        n += r->hinf_iterations[k];
    return n;
}

/* Frozen systems of every 20th point as Octave ss objects, timed with norm(sys, inf). */
static int write_octave(const char *file, const mlpv_plant *p, const mlpv_lpv_channels *ch,
                        const double *pos, const mlpv_analysis *r, double our_per_point)
{
    FILE *f = fopen(file, "w");
    if (!f) return perror(file), 1;
    fprintf(f, "pkg load control\nour = %.10g; n = []; t = 0; k = 0;\n", our_per_point);
    double z[64], zd[64];
    for (int i = 0; i < NPOS; i += 20) {
        mlpv_ss sys;
        mlpv_error e;
        if (mlpv_analyze_contacts(p, pos[i], 0, z, zd, NULL, &e) ||
            mlpv_lpv_frozen(p, ch, z, zd, &sys, &e))
            return fclose(f), 1;
        const mlpv_mat *M[4] = {&sys.A, &sys.B, &sys.C, &sys.D};
        const char *nm[4] = {"A", "B", "C", "D"};
        for (int q = 0; q < 4; q++) {
            fprintf(f, "%s = [", nm[q]);
            for (int a = 0; a < M[q]->rows; a++) {
                for (int b = 0; b < M[q]->cols; b++)
                    fprintf(f, " %.17g", MLPV_AT(M[q], a, b));
                fprintf(f, ";");
            }
            fprintf(f, "];\n");
        }
        fprintf(f,
                "s = ss(A, B, C, D); tic; g = norm(s, inf, 1e-7); t = t + toc; k = k + 1;\n"
                "n(end+1, :) = [g, %.17g];\n",
                r->hinf[i]);
        mlpv_ss_clear(&sys);
    }
    fprintf(f, "printf('octave norm(sys, inf): %%.3g ms per point, mlpv %%.3g ms: ratio %%.1f; "
               "max relative difference %%.2e\\n', 1e3 * t / k, 1e3 * our, t / k / our, "
               "max(abs(n(:,1) - n(:,2)) ./ max(n(:,1), realmin)));\n");
    fclose(f);
    return 0;
}

int main(int argc, char **argv)
{
    const char *file = "examples/paper_hard.json", *octave = NULL;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--octave") && i + 1 < argc)
            octave = argv[++i];
        else
            file = argv[i];
    }
    mlpv_error e;
    mlpv_scenario *sc = NULL;
    if (mlpv_scenario_load(file, NULL, 0, &sc, &e)) {
        fprintf(stderr, "bench_analyze: %s: %s\n", file, e.message);
        return 1;
    }
    const mlpv_plant *p = sc->plant;
    const char *in[] = {"d"}, *out[] = {"w@10"};
    mlpv_lpv_channels ch;
    if (mlpv_lpv_channels_parse(p, in, 1, out, 1, &ch, &e)) {
        fprintf(stderr, "bench_analyze: %s\n", e.message);
        return 1;
    }
    double pos[NPOS], from = sc->analyze.from, to = sc->analyze.to;
    for (int i = 0; i < NPOS; i++)
        pos[i] = from + (to - from) * i / (NPOS - 1.0);
#if defined(__GNUC__)
    if (openblas_set_num_threads) openblas_set_num_threads(1); /* see cli_analyze.c */
#endif
    mlpv_analysis cold = {0}, raw = {0}, warm = {0}, par = {0}, serial = {0};
    int reps = 7;
    double t0 = now();
    /* Interleaved repetitions (every configuration once per round, best of the rounds): a
     * load change on a shared machine then hits all configurations alike. */
    double tc = INFINITY, tr = INFINITY, tw = INFINITY, tp = INFINITY, ts = INFINITY;
    double cc = INFINITY, cr = INFINITY, cw = INFINITY, cp = INFINITY, cs = INFINITY;
    for (int k = 0; k < reps; k++) {
        double a[5], c[5];
        if (run(p, &ch, pos, 0, 1, NPOS, 1, &cold, &a[0], &c[0]) ||
            run(p, &ch, pos, 1, 1, NPOS, 1, &raw, &a[1], &c[1]) ||
            run(p, &ch, pos, 2, 1, NPOS, 1, &warm, &a[2], &c[2]) ||
            run(p, &ch, pos, 2, 1, 16, 1, &serial, &a[3], &c[3]) ||
            run(p, &ch, pos, 2, 2, 16, 1, &par, &a[4], &c[4]))
            return 1;
        tc = fmin(tc, a[0]), tr = fmin(tr, a[1]), tw = fmin(tw, a[2]), ts = fmin(ts, a[3]);
        tp = fmin(tp, a[4]), cc = fmin(cc, c[0]), cr = fmin(cr, c[1]), cw = fmin(cw, c[2]);
        cs = fmin(cs, c[3]), cp = fmin(cp, c[4]);
    }
    printf("bench_analyze: %s, %d positions, %d states, %d inputs -> %d output, H-infinity tol 1e-7"
           " (best of %d)\n",
           sc->name, NPOS, p->nx, ch.nu, ch.ny, reps);
    printf("  (wall = elapsed, cpu = process CPU time: robust when other jobs share the cores)\n");
    printf("  cold starts, 1 thread:            wall %.4f s  cpu %.4f s  %.3f ms/point  "
           "%ld Hamiltonians\n",
           tc, cc, 1e3 * cc / NPOS, iterations(&cold));
    printf("  warm, neighbour's peak as is:     wall %.4f s  cpu %.4f s  %.3f ms/point  "
           "%ld Hamiltonians  cpu speed-up over cold %.2fx\n",
           tr, cr, 1e3 * cr / NPOS, iterations(&raw), cc / cr);
    printf("  warm, peak refined (the default): wall %.4f s  cpu %.4f s  %.3f ms/point  "
           "%ld Hamiltonians  cpu speed-up over cold %.2fx\n",
           tw, cw, 1e3 * cw / NPOS, iterations(&warm), cc / cw);
    printf("  the default (refined, blocks of 16): 1 thread wall %.4f s cpu %.4f s; 2 threads "
           "wall %.4f s cpu %.4f s (wall speed-up %.2fx)\n",
           ts, cs, tp, cp, ts / tp);
    double worst = 0;
    for (int k = 0; k < NPOS; k++)
        if (cold.hinf[k] > 0) worst = fmax(worst, fabs(warm.hinf[k] / cold.hinf[k] - 1));
    printf("  warm vs cold norms: max relative difference %.2e (certified to 2e-7 each)\n", worst);
    printf("  target: whole sweep < 0.2 s: %s (2 threads: wall %.4f s; serial cpu %.4f s)\n",
           tp < 0.2 ? "met" : "MISSED", tp, cs);
    printf("  total bench time %.1f s\n", now() - t0);
    int rc = 0;
    if (octave) {
        rc = write_octave(octave, p, &ch, pos, &cold, tc / NPOS);
        if (!rc)
            printf("  wrote %s: run `octave-cli %s` for the ratio against norm(sys, inf)\n", octave,
                   octave);
    }
    mlpv_analysis_clear(&cold), mlpv_analysis_clear(&warm), mlpv_analysis_clear(&par);
    mlpv_analysis_clear(&serial), mlpv_analysis_clear(&raw);
    mlpv_lpv_channels_clear(&ch);
    mlpv_scenario_free(sc);
    return rc;
}
