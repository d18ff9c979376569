/* A `mlpv simulate` process against its integration (perf issue, item 5): for
 * examples/paper_hard.json and examples/train_hslm_a1.json, best of --reps runs each:
 *   - the integration in this process (mlpv_simulate, the result's rows filled),
 *   - the process without plots (`mlpv simulate EX -q --no-plots`: load, integrate,
 *     summarise, write simulate.csv and simulate.json through the staging folder), with
 *     --threads 1 and --threads 2 (the summary and simulate.csv on threads after the
 *     integration),
 *   - with --before PATH, the same without and with plots by another build of mlpv (one
 *     without --threads: main before it), interleaved with this build's runs rep by rep,
 *     as the baseline of the change,
 *   - the process with plots (one gnuplot started before the integration, fed
 *     simulate.gp, positions.gp as they are written, drawing while simulate.csv is),
 *   - with --old, the old way's plotting as the baseline of the plots: gnuplot on a script
 *     that draws the same curves of simulate.png from the full simulate.csv.
 * The train once more at a 0.25 ms output step (24006 rows, a 24 MB simulate.csv: the
 * case measured at 24 s with plots before). And the floor of any process: process_floor
 * (links the command's libraries, does nothing) and `mlpv --version`.
 * Wall times (CLOCK_MONOTONIC) and CPU (the processes' with their children, gnuplot
 * included; the integration's CLOCK_PROCESS_CPUTIME_ID), the best of each; ratios are to
 * the integration measured in the same run, wall to wall and CPU to CPU (on a loaded
 * machine the CPU ratios are the steadier). The targets of the issue: a process at most
 * 2x its integration without plots, 5x with. */
#define _GNU_SOURCE
#include "bench_process.h"

#include "gnuplot_run.h"
#include "mlpv/scenario.h"
#include "mlpv/sim.h"

#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Best wall and CPU time of reps integrations of the scenario in this process. */
static void integrate(const char *file, const char *set, int reps, int *rows, double *wall,
                      double *cpu)
{
    mlpv_scenario *sc = NULL;
    mlpv_error err;
    mlpv_error_clear(&err);
    if (mlpv_scenario_load(file, &set, set ? 1 : 0, &sc, &err)) {
        fprintf(stderr, "%s: %s\n", file, err.message);
        exit(1);
    }
    *wall = *cpu = INFINITY;
    for (int r = 0; r < reps; r++) {
        mlpv_sim_result res;
        memset(&res, 0, sizeof res);
        double t0 = bench_now(), c0 = bench_clock(CLOCK_PROCESS_CPUTIME_ID);
        if (mlpv_simulate(sc->plant, &sc->sim, &res, &err)) {
            fprintf(stderr, "%s: %s\n", file, err.message);
            exit(1);
        }
        *wall = fmin(*wall, bench_now() - t0);
        *cpu = fmin(*cpu, bench_clock(CLOCK_PROCESS_CPUTIME_ID) - c0);
        *rows = res.nt;
        mlpv_sim_result_clear(&res);
    }
    mlpv_scenario_free(sc);
}

/* Best wall and best CPU of reps runs of argv. */
static void run_best(char *const *argv, int reps, double *wall, double *cpu)
{
    *wall = *cpu = INFINITY;
    for (int r = 0; r < reps; r++) {
        double w, c;
        if (bench_run(argv, &w, &c)) exit(1);
        *wall = fmin(*wall, w), *cpu = fmin(*cpu, c);
    }
}

/* The old simulate.gp: the same three panels, every curve read from simulate.csv. */
static void write_old_script(const char *dir, char *path, size_t size)
{
    char csv[600], line[1 << 16];
    snprintf(csv, sizeof csv, "%s/simulate.csv", dir);
    FILE *f = fopen(csv, "r");
    if (!f || !fgets(line, sizeof line, f)) {
        fprintf(stderr, "cannot read %s\n", csv);
        exit(1);
    }
    fclose(f);
    int np = 0, m = 0, col = 0;
    for (char *t = strtok(line, ",\n"); t; t = strtok(NULL, ",\n")) {
        col++;
        np += !strncmp(t, "w@", 2), m += t[0] == 'W' && t[1] >= '0' && t[1] <= '9';
    }
    snprintf(path, size, "%s/old_simulate.gp", dir);
    f = fopen(path, "w");
    if (!f) exit(1);
    fprintf(f, "set terminal pngcairo size 1000,800 noenhanced font \",10\"\n"
               "set output 'old_simulate.png'\nset datafile separator \",\"\n"
               "set multiplot layout 3,1\nset key outside right top\nset lmargin 12\n"
               "set rmargin 30\nset grid\n"
               "plot for [i=2:%d] 'simulate.csv' using 1:(1000*column(i)) with lines lw 1.5 "
               "title columnhead(i)\n"
               "plot for [i=%d:%d] 'simulate.csv' using 1:(column(i)) with lines lw 1.2 "
               "title columnhead(i)\n"
               "plot for [i=%d:%d] 'simulate.csv' using 1:(column(i)/1000) with lines lw 1.2 "
               "title columnhead(i)\nunset multiplot\n",
            1 + np, 2 + 2 * np + m, 1 + 3 * np + m, 2 + np, 1 + np + m);
    fclose(f);
}

int main(int argc, char **argv)
{
    const char *mlpv = MLPV_BENCH_CLI;
    const char *before = NULL;
    int reps = 5, old = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--reps") && i + 1 < argc) reps = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--mlpv") && i + 1 < argc) mlpv = argv[++i];
        else if (!strcmp(argv[i], "--before") && i + 1 < argc) before = argv[++i];
        else if (!strcmp(argv[i], "--old")) old = 1;
        else {
            fprintf(stderr, "usage: bench_plots [--reps N] [--mlpv PATH] [--before PATH] [--old]\n");
            return 2;
        }
    }
    if (reps < 1) reps = 1;
    char dir[] = "/tmp/bench_plots.XXXXXX";
    if (!mkdtemp(dir)) return perror("mkdtemp"), 2;
    printf("bench_plots: best of %d; load %.1f, %ld cores\n", reps, bench_load1(),
           sysconf(_SC_NPROCESSORS_ONLN));
    double fw, fc, vw, vc;
    char *floor_argv[] = {MLPV_BENCH_FLOOR, NULL}, *version_argv[] = {(char *)mlpv, "--version", NULL};
    run_best(floor_argv, 4 * reps, &fw, &fc);
    int out = dup(1), nul = open("/dev/null", O_WRONLY); /* --version prints */
    fflush(stdout), dup2(nul, 1);
    run_best(version_argv, 4 * reps, &vw, &vc);
    dup2(out, 1), close(out), close(nul);
    printf("floor (links the command's libraries, does nothing): %.1f ms wall, %.1f ms cpu; "
           "mlpv --version: %.1f ms wall, %.1f ms cpu\n",
           1e3 * fw, 1e3 * fc, 1e3 * vw, 1e3 * vc);
    /* the processes timed, interleaved rep by rep so that each sees the same load: no plots
     * on 1 and 2 threads, with plots (2 threads, the default), and by the --before build
     * (without --threads) no plots and plots */
    enum { NOPLOT_1, NOPLOT_2, PLOTS, NOPLOT_BEFORE, PLOTS_BEFORE, NRUN };
    const char *head[NRUN] = {"no plots, 1 thread", "no plots, 2 threads", "plots",
                              "no plots, --before", "plots, --before"};
    int nrun = before ? NRUN : PLOTS + 1;
    printf("%-20s %6s %19s", "example", "rows", "integrate wall/cpu");
    for (int k = 0; k < nrun; k++) printf(" %21s wall/cpu (x)", head[k]);
    printf("%s\n", old ? "   old plots (full CSV)" : "");
    const char *ex[] = {"paper_hard.json", "train_hslm_a1.json", "train_hslm_a1.json"};
    const char *set[] = {NULL, NULL, "simulate.output_step=2.5e-4"};
    const char *label[] = {"paper_hard", "train_hslm_a1", "train, 0.25 ms step"};
    for (int e = 0; e < 3; e++) {
        char file[600], outdir[600], gp[700];
        snprintf(file, sizeof file, "%s/%s", MLPV_BENCH_EXAMPLES, ex[e]);
        snprintf(outdir, sizeof outdir, "%s/%d", dir, e);
        int rows = 0;
        double tw, tc, w0[NRUN], c0[NRUN], w2 = NAN, c2 = NAN;
        integrate(file, set[e], reps, &rows, &tw, &tc);
        char *av[NRUN][12];
        for (int k = 0; k < NRUN; k++) {
            int n = 0, mine = k < NOPLOT_BEFORE;
            av[k][n++] = (char *)(mine ? mlpv : before);
            av[k][n++] = "simulate", av[k][n++] = file, av[k][n++] = "-q";
            av[k][n++] = "-o", av[k][n++] = outdir;
            if (k == NOPLOT_1 || k == NOPLOT_2 || k == NOPLOT_BEFORE) av[k][n++] = "--no-plots";
            if (k == NOPLOT_1 || k == NOPLOT_2) av[k][n++] = "--threads", av[k][n++] = k == NOPLOT_2 ? "2" : "1";
            if (set[e]) av[k][n++] = "--set", av[k][n++] = (char *)set[e];
            av[k][n] = NULL;
        }
        for (int r = 0; r < reps; r++)
            for (int k = 0; k < nrun; k++) {
                double w, c;
                run_best(av[k], 1, &w, &c);
                w0[k] = r ? fmin(w0[k], w) : w, c0[k] = r ? fmin(c0[k], c) : c;
            }
        char gnuplot[1024];
        if (old && mlpv__gnuplot_find(gnuplot, sizeof gnuplot)) {
            write_old_script(outdir, gp, sizeof gp);
            char cd[800];
            snprintf(cd, sizeof cd, "cd '%s'", outdir); /* outdir: our own mkdtemp name */
            char *a3[] = {gnuplot, "-e", cd, gp, NULL};
            run_best(a3, reps, &w2, &c2);
        }
        printf("%-20s %6d %8.1f/%5.1f ms", label[e], rows, 1e3 * tw, 1e3 * tc);
        for (int k = 0; k < nrun; k++)
            printf(" %13.1f/%6.1f ms %4.1f/%3.1fx", 1e3 * w0[k], 1e3 * c0[k], w0[k] / tw, c0[k] / tc);
        if (old) printf(" %8.1f/%6.1f ms %4.0fx", 1e3 * w2, 1e3 * c2, w2 / tw);
        printf("\n");
    }
    printf("(x: process over integration, wall over wall / cpu over cpu)\n");
    char rm[64];
    snprintf(rm, sizeof rm, "rm -rf %s", dir); /* our own mkdtemp name */
    if (system(rm) != 0) fprintf(stderr, "could not remove %s\n", dir);
    return 0;
}
