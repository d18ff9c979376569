/* A `mlpv simulate` process against its integration (perf issue, item 5): for
 * examples/paper_hard.json and examples/train_hslm_a1.json, best of --reps runs each:
 *   - the integration in this process (mlpv_simulate, the result's rows filled),
 *   - the process without plots (`mlpv simulate EX -q --no-plots`: load, integrate,
 *     summarise, write simulate.csv and simulate.json through the staging folder),
 *   - the process with plots (gnuplot drawing simulate.png, positions.png from the
 *     plot-sized simulate_plot.bin while simulate.csv is written),
 *   - the old way's plotting, as the baseline of the plots: gnuplot on a script that draws
 *     the same curves of simulate.png from the full simulate.csv (one read per curve).
 * The train once more at a 0.25 ms output step (24006 rows, a 24 MB simulate.csv: the
 * case measured at 24 s with plots before). 
 * Wall times (CLOCK_MONOTONIC) and the processes' CPU (children included); ratios are to
 * the integration measured in the same run. The targets of the issue: a process at most
 * 2x its integration without plots, 5x with. */
#define _GNU_SOURCE
#include "bench_process.h"

#include "gnuplot_run.h"
#include "mlpv/scenario.h"
#include "mlpv/sim.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Best wall time of reps integrations of the scenario in this process. */
static double integrate(const char *file, const char *set, int reps, int *rows)
{
    mlpv_scenario *sc = NULL;
    mlpv_error err;
    mlpv_error_clear(&err);
    if (mlpv_scenario_load(file, &set, set ? 1 : 0, &sc, &err)) {
        fprintf(stderr, "%s: %s\n", file, err.message);
        exit(1);
    }
    double best = INFINITY;
    for (int r = 0; r < reps; r++) {
        mlpv_sim_result res;
        memset(&res, 0, sizeof res);
        double t0 = bench_now();
        if (mlpv_simulate(sc->plant, &sc->sim, &res, &err)) {
            fprintf(stderr, "%s: %s\n", file, err.message);
            exit(1);
        }
        best = fmin(best, bench_now() - t0);
        *rows = res.nt;
        mlpv_sim_result_clear(&res);
    }
    mlpv_scenario_free(sc);
    return best;
}

/* Best wall (and its CPU) of reps runs of argv. */
static void run_best(char *const *argv, int reps, double *wall, double *cpu)
{
    *wall = INFINITY, *cpu = NAN;
    for (int r = 0; r < reps; r++) {
        double w, c;
        if (bench_run(argv, &w, &c)) exit(1);
        if (w < *wall) *wall = w, *cpu = c;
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
    int reps = 5;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--reps") && i + 1 < argc) reps = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--mlpv") && i + 1 < argc) mlpv = argv[++i];
        else {
            fprintf(stderr, "usage: bench_plots [--reps N] [--mlpv PATH]\n");
            return 2;
        }
    }
    if (reps < 1) reps = 1;
    char dir[] = "/tmp/bench_plots.XXXXXX";
    if (!mkdtemp(dir)) return perror("mkdtemp"), 2;
    printf("bench_plots: best of %d; load %.1f, %ld cores\n", reps, bench_load1(),
           sysconf(_SC_NPROCESSORS_ONLN));
    printf("%-20s %6s %10s %20s %20s %22s\n", "example", "rows", "integrate",
           "process, no plots", "process, plots", "old plots (full CSV)");
    const char *ex[] = {"paper_hard.json", "train_hslm_a1.json", "train_hslm_a1.json"};
    const char *set[] = {NULL, NULL, "simulate.output_step=2.5e-4"};
    const char *label[] = {"paper_hard", "train_hslm_a1", "train, 0.25 ms step"};
    for (int e = 0; e < 3; e++) {
        char file[600], out[600], gp[700];
        snprintf(file, sizeof file, "%s/%s", MLPV_BENCH_EXAMPLES, ex[e]);
        snprintf(out, sizeof out, "%s/%d", dir, e);
        int rows = 0;
        double ti = integrate(file, set[e], reps, &rows), w0, c0, w1, c1, w2, c2;
        char *a0[] = {(char *)mlpv, "simulate", file, "-q", "--no-plots", "-o", out, "--set",
                      (char *)set[e], NULL};
        char *a1[] = {(char *)mlpv, "simulate", file, "-q", "-o", out, "--set", (char *)set[e], NULL};
        if (!set[e]) a0[7] = a1[6] = NULL;
        run_best(a0, reps, &w0, &c0);
        run_best(a1, reps, &w1, &c1);
        write_old_script(out, gp, sizeof gp);
        char gnuplot[1024];
        if (!mlpv__gnuplot_find(gnuplot, sizeof gnuplot)) {
            printf("(no gnuplot: the plots were not drawn)\n");
            w2 = c2 = NAN;
        } else {
            char cd[800];
            snprintf(cd, sizeof cd, "cd '%s'", out); /* out: our own mkdtemp name */
            char *a3[] = {gnuplot, "-e", cd, gp, NULL};
            run_best(a3, reps, &w2, &c2);
        }
        printf("%-20s %6d %8.1f ms %8.1f ms %5.1fx %8.1f ms %5.1fx %9.1f ms %5.1fx\n", label[e], rows,
               1e3 * ti, 1e3 * w0, w0 / ti, 1e3 * w1, w1 / ti, 1e3 * w2, w2 / ti);
        printf("%-20s %6s %11s %8.1f ms cpu %11.1f ms cpu %14.1f ms cpu\n", "", "", "", 1e3 * c0,
               1e3 * c1, 1e3 * c2);
    }
    char rm[64];
    snprintf(rm, sizeof rm, "rm -rf %s", dir); /* our own mkdtemp name */
    if (system(rm) != 0) fprintf(stderr, "could not remove %s\n", dir);
    return 0;
}
