/* The EN 1991-2 check as one run (rail issue, item 5): HSLM-A1..A10 as moving forces over
 * a 20 m simply supported deck (15 t/m, 5 Hz, 1 % damping: EN 1991-2 Table 6.6 for
 * prestressed concrete from 20 m; 10 modes, up to 500 Hz), 150..420 km/h in 5 km/h steps,
 * 55 speeds x 10 trains = 550 crossings (the refinement near resonances off, so the
 * count is the grid's; with --refine on, the check adds its speeds near v = n0 D / i).
 * Measured in one run:
 *   (a) the command: `mlpv sweep FILE -q -o DIR` (threads: the cores), wall clock of the
 *       whole process and its CPU time, best of --reps;
 *   (b) the baseline: separate `mlpv simulate FILE -q -o DIR --set rail.train=T
 *       --set vehicles[0].speed=V` processes (plots on, as a user would run them), on a
 *       subset of the same crossings (one per train, every 55th: 10), per crossing.
 * Targets: (a) under 60 s on this 2-core machine, and (a) at least 10x faster than (b) for
 * the same 550 crossings. Wall clock (CLOCK_MONOTONIC); CPU times beside (the gap is the
 * machine's load).
 * Usage: bench_rail [--reps N] [--refine] [--mlpv PATH] [--keep]                       */
#define _GNU_SOURCE
#include "bench_process.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#ifndef MLPV_BENCH_CLI
#define MLPV_BENCH_CLI "build/mlpv"
#endif

#define TARGET_SECONDS 60.0
#define TARGET_RATIO 10.0
#define NSPEEDS 55 /* 150, 155, ..., 420 km/h */

static const char *const TRAINS[10] = {"A1", "A2", "A3", "A4", "A5", "A6", "A7", "A8", "A9", "A10"};

static void write_scenario(const char *file, int refine)
{
    FILE *f = fopen(file, "w");
    if (!f) perror(file), exit(2);
    fprintf(f,
            "{ \"name\": \"bench-rail-20m\",\n"
            "  \"bridge\": { \"model\": \"simply_supported\", \"length\": 20.0,\n"
            "              \"mass_per_length\": 1.5e4, \"first_frequency\": 5.0,\n"
            "              \"damping_ratio\": 0.01, \"modes\": 10 },\n"
            "  \"vehicles\": [ { \"model\": \"train\", \"hslm\": \"A1\", \"position\": 0,\n"
            "                  \"speed\": 83.33 } ],\n"
            "  \"rail\": { \"speeds_kmh\": { \"from\": 150, \"to\": 420, \"step\": 5 },\n"
            "            \"refine\": %s } }\n",
            refine ? "true" : "false");
    fclose(f);
}

int main(int argc, char **argv)
{
    const char *mlpv = MLPV_BENCH_CLI;
    int reps = 1, refine = 0, keep = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--reps") && i + 1 < argc) reps = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--refine")) refine = 1;
        else if (!strcmp(argv[i], "--mlpv") && i + 1 < argc) mlpv = argv[++i];
        else if (!strcmp(argv[i], "--keep")) keep = 1;
        else {
            fprintf(stderr, "usage: bench_rail [--reps N] [--refine] [--mlpv PATH] [--keep]\n");
            return 2;
        }
    }
    if (reps < 1) reps = 1;
    char dir[] = "/tmp/bench_rail.XXXXXX";
    if (!mkdtemp(dir)) return perror("mkdtemp"), 2;
    char file[64], out[80], one[80];
    snprintf(file, sizeof file, "%s/rail.json", dir);
    snprintf(out, sizeof out, "%s/check", dir);
    snprintf(one, sizeof one, "%s/one", dir);
    write_scenario(file, refine);
    printf("bench_rail: HSLM-A1..A10 as forces over 20 m, 10 modes, 150..420 km/h every 5 "
           "km/h%s; load %.1f, %ld cores\n",
           refine ? " (refined near resonances)" : "", bench_load1(), sysconf(_SC_NPROCESSORS_ONLN));

    /* (a) the check in one process */
    double best = INFINITY, best_cpu = NAN;
    for (int r = 0; r < reps; r++) {
        char *a[] = {(char *)mlpv, "sweep", file, "-q", "-o", out, NULL};
        double w, c;
        if (bench_run(a, &w, &c)) return 2;
        if (w < best) best = w, best_cpu = c;
    }
    /* the crossings it ran: rail.csv's rows */
    char csv[100];
    snprintf(csv, sizeof csv, "%s/rail.csv", out);
    FILE *f = fopen(csv, "r");
    long rows = -1;
    for (int ch; f && (ch = fgetc(f)) != EOF;) rows += ch == '\n';
    if (f) fclose(f);
    if (rows < 1) return fprintf(stderr, "bench_rail: no rows in %s\n", csv), 2;
    printf("  (a) mlpv sweep (rail section): %ld crossings in %.2f s wall, %.2f s CPU (best of "
           "%d): %.1f ms per crossing\n",
           rows, best, best_cpu, reps, 1e3 * best / rows);

    /* (b) one mlpv simulate process per crossing, one speed per train */
    double loop = 0, loop_cpu = 0;
    int n = 0;
    for (int t = 0; t < 10; t++) {
        int s = (t * 17) % NSPEEDS; /* spread over the range */
        double v = (150.0 + 5.0 * s) / 3.6;
        char train[40], speed[60];
        snprintf(train, sizeof train, "rail.train=%s", TRAINS[t]);
        snprintf(speed, sizeof speed, "vehicles[0].speed=%.17g", v);
        char *a[] = {(char *)mlpv, "simulate", file, "-q", "-o", one, "--set", train, "--set",
                     speed, NULL};
        double w, c;
        if (bench_run(a, &w, &c)) return 2;
        loop += w, loop_cpu += c, n++;
    }
    double per = loop / n, ratio = per * rows / best;
    printf("  (b) mlpv simulate processes: %.3f s wall, %.3f s CPU per crossing (mean of %d): "
           "%.0f s for the %ld crossings\n",
           per, loop_cpu / n, n, per * rows, rows);
    printf("  ratio (b) / (a) for the same crossings: %.1fx (target >= %.0fx)  %s\n", ratio,
           TARGET_RATIO, ratio >= TARGET_RATIO ? "met" : "NOT met");
    printf("  the whole check: %.2f s (target < %.0f s on 2 cores)  %s\n", best, TARGET_SECONDS,
           best < TARGET_SECONDS ? "met" : "NOT met");
    if (!keep) {
        char *rm[] = {"/bin/rm", "-rf", dir, NULL};
        double w, c;
        bench_run(rm, &w, &c);
    } else {
        printf("  kept %s\n", dir);
    }
    return 0;
}
