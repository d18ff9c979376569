/* Crossings per second of a parametric study: 1000 crossings of the seed paper's hard
 * vehicle (examples/paper_hard.json: 30 t sprung mass, 15 Hz, 10 % damping, on the 20 m,
 * 2 Hz, 5 % damped span, 10 modes) over speeds 10..40 m/s, measured in one run:
 *   (a) the command: `mlpv sweep FILE -q --threads 1` and `--threads 2` (FILE: the example
 *       with a sweep section {"axes":[{"key":"vehicles[0].speed","from":10,"to":40,
 *       "count":1000}]}), best of several repetitions, wall clock of the whole process;
 *   (b) the baseline: a POSIX sh loop of `mlpv simulate -q -o DIR --set
 *       vehicles[0].speed=V` (plots on, as a user would), on a deterministic subset of the
 *       same cases (every STRIDE-th, default 20: 50 cases), per crossing;
 *   (c) the library: mlpv_sweep_load, mlpv_sweep_check and mlpv_sweep_run with a counting
 *       callback, 1 and 2 threads, to separate the command's own overhead (journal fdatasync,
 *       files) and the check phase (every case parsed before any runs) from the cases;
 *   (d) one case taken apart with the public API on the subset, thread CPU time: scenario
 *       parse (the plant built; with and without the sweep section), mlpv_simulate,
 *       mlpv_sim_summarize and the metrics, the frees.
 * Targets (sweep issue, item 5): (a) at 2 threads >= 30x the crossings per second of (b),
 * and >= 1.8x its own --threads 1. Wall clock (CLOCK_MONOTONIC); CPU times are printed
 * beside (the gap is the machine's load). `--platoon` runs the paper's five-vehicle platoon
 * as well (the same sweep without platoon.count=1).
 * Usage: bench_sweep [--quick] [--platoon] [--reps N] [--stride K] [--mlpv PATH]
 *                    [--scenario FILE] [--keep]                                         */
#define _GNU_SOURCE
#include "mlpv/report.h"
#include "mlpv/scenario.h"
#include "mlpv/sim.h"
#include "mlpv/sweep.h"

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
#ifndef MLPV_BENCH_EXAMPLE
#define MLPV_BENCH_EXAMPLE "examples/paper_hard.json"
#endif

#define NCASES 1000
#define TARGET_LOOP 30.0
#define TARGET_THREADS 1.8

static double cpu_now(void)
{
    return bench_clock(CLOCK_PROCESS_CPUTIME_ID);
}

static double thread_cpu(void)
{
    return bench_clock(CLOCK_THREAD_CPUTIME_ID);
}

static void die(const char *what, const mlpv_error *e)
{
    fprintf(stderr, "bench_sweep: %s: %s\n", what, e ? e->message : "failed");
    exit(2);
}

static char *read_text(const char *file)
{
    FILE *f = fopen(file, "rb");
    if (!f) return perror(file), exit(2), NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *t = malloc((size_t)n + 1);
    if (!t || fread(t, 1, (size_t)n, f) != (size_t)n) die(file, NULL);
    t[n] = '\0';
    fclose(f);
    return t;
}

/* The example with a sweep section before its last '}'. */
static void write_sweep_file(const char *example, const char *file)
{
    char *t = read_text(example);
    char *end = strrchr(t, '}');
    if (!end) die(example, NULL);
    *end = '\0';
    FILE *f = fopen(file, "w");
    if (!f) die(file, NULL);
    fprintf(f, "%s,\n  \"sweep\": {\"axes\": [{\"key\": \"vehicles[0].speed\", \"from\": 10, "
               "\"to\": 40, \"count\": %d}]}\n}\n",
            t, NCASES);
    fclose(f);
    free(t);
}

typedef struct {
    long rows, ok;
    double case_seconds; /* sum of the rows' own wall times */
} counter;

static int count_row(void *ctx, const mlpv_sweep_row *row)
{
    counter *c = ctx;
    c->rows++, c->ok += row->ok;
    c->case_seconds += row->seconds;
    return 0;
}

typedef struct {
    double wall, cpu;
} timing;

static void keep_best(timing *best, double wall, double cpu)
{
    if (wall < best->wall) best->wall = wall;
    if (cpu < best->cpu) best->cpu = cpu;
}

static const char *met(int yes)
{
    return yes ? "met" : "NOT met";
}

typedef struct {
    const char *label;
    const char *sets[1]; /* before the case's own */
    int nsets;
} variant;

static void bench_variant(const variant *va, const char *mlpv, const char *example,
                          const char *dir, int reps, int stride)
{
    char file[1200], out[1200];
    snprintf(file, sizeof file, "%s/sweep_%s.json", dir, va->label);
    write_sweep_file(example, file);
    printf("\n== %s: %d crossings, speeds 10..40 m/s (%s%s) ==\n", va->label, NCASES, file,
           va->nsets ? ", --set platoon.count=1" : "");
    printf("load average at the start: %.1f\n", bench_load1());

    /* (c) the library */
    mlpv_error e;
    mlpv_sweep *sw = NULL;
    double t0 = bench_now();
    if (mlpv_sweep_load(file, va->sets, va->nsets, &sw, &e)) die("mlpv_sweep_load", &e);
    double t_load = bench_now() - t0;
    if (mlpv_sweep_ncases(sw) != NCASES) die("case count", NULL);
    timing chk[3], run[3], cmd[3];
    double case_mean[3] = {0, 0, 0};
    for (int n = 1; n <= 2; n++)
        chk[n] = run[n] = cmd[n] = (timing){INFINITY, INFINITY};
    for (int r = 0; r < reps; r++)
        for (int n = 1; n <= 2; n++) { /* alternate, so that a change of load hits both */
            double c0 = cpu_now();
            t0 = bench_now();
            if (mlpv_sweep_check(sw, n, &e)) die("mlpv_sweep_check", &e);
            keep_best(&chk[n], bench_now() - t0, cpu_now() - c0);
            counter cnt = {0, 0, 0};
            mlpv_sweep_run_opts o = {.threads = n, .row = count_row, .row_ctx = &cnt};
            c0 = cpu_now();
            t0 = bench_now();
            if (mlpv_sweep_run(sw, &o, &e)) die("mlpv_sweep_run", &e);
            double w = bench_now() - t0;
            keep_best(&run[n], w, cpu_now() - c0);
            if (cnt.rows != NCASES || cnt.ok != NCASES) die("rows (not all ok)", NULL);
            if (r == 0 || cnt.case_seconds / NCASES < case_mean[n])
                case_mean[n] = cnt.case_seconds / NCASES;

            /* (a) the command, right after */
            char threads[8];
            snprintf(threads, sizeof threads, "%d", n);
            snprintf(out, sizeof out, "%s/out_%s_%d", dir, va->label, n);
            char *argv[16];
            int a = 0;
            argv[a++] = (char *)mlpv, argv[a++] = "sweep", argv[a++] = file;
            argv[a++] = "-q", argv[a++] = "-o", argv[a++] = out;
            argv[a++] = "--threads", argv[a++] = threads;
            for (int i = 0; i < va->nsets; i++) argv[a++] = "--set", argv[a++] = (char *)va->sets[i];
            argv[a] = NULL;
            double cw, cc;
            if (bench_run(argv, &cw, &cc)) exit(2);
            keep_best(&cmd[n], cw, cc);
        }
    printf("library, best of %d (wall / CPU):\n", reps);
    printf("  mlpv_sweep_load       %8.2f ms (the base scenario, its %d-value axis)\n",
           1e3 * t_load, NCASES);
    for (int n = 1; n <= 2; n++)
        printf("  %d thread%s: check %7.3f s / %7.3f s, run %7.3f s / %7.3f s, "
               "%6.1f crossings/s; check = %4.1f %% of check + run; mean case %.2f ms\n",
               n, n == 1 ? " " : "s", chk[n].wall, chk[n].cpu, run[n].wall, run[n].cpu,
               NCASES / run[n].wall, 100 * chk[n].wall / (chk[n].wall + run[n].wall),
               1e3 * case_mean[n]);
    printf("command `mlpv sweep -q`, best of %d (wall / CPU of the process):\n", reps);
    for (int n = 1; n <= 2; n++) {
        double lib = t_load + chk[n].wall + run[n].wall;
        printf("  --threads %d: %7.3f s / %7.3f s, %6.1f crossings/s; over load + check + run "
               "of the library: %+.3f s (%+.1f %%)\n",
               n, cmd[n].wall, cmd[n].cpu, NCASES / cmd[n].wall, cmd[n].wall - lib,
               100 * (cmd[n].wall - lib) / lib);
    }

    /* (d) one case taken apart, on the subset, serially */
    int nsub = (NCASES + stride - 1) / stride;
    char *text = read_text(file);
    double tp = 0, ts = 0, tsum = 0, tf = 0;
    long steps = 0, rhs = 0, nt = 0;
    for (int r = 0; r < 2; r++) { /* the second pass counts: caches and the heap warm */
        tp = ts = tsum = tf = 0, steps = rhs = nt = 0;
        for (long k = 0; k < NCASES; k += stride) {
            char val[1][MLPV_SWEEP_VALUE_SIZE], set[128];
            if (mlpv_sweep_case_values(sw, k, val, NULL, &e)) die("case values", &e);
            snprintf(set, sizeof set, "vehicles[0].speed=%s", val[0]);
            const char *sets[2];
            int ns = 0;
            for (int i = 0; i < va->nsets; i++) sets[ns++] = va->sets[i];
            sets[ns++] = set;
            mlpv_scenario *sc = NULL;
            mlpv_sim_result res;
            mlpv_sim_summary sum;
            memset(&res, 0, sizeof res);
            memset(&sum, 0, sizeof sum);
            double a = thread_cpu();
            if (mlpv_scenario_parse(text, file, sets, ns, &sc, &e)) die("parse", &e);
            double b = thread_cpu();
            mlpv_sim_options opt = sc->sim;
            opt.progress = NULL;
            if (mlpv_simulate(sc->plant, &opt, &res, &e)) die("simulate", &e);
            double c = thread_cpu();
            if (mlpv_sim_summarize(sc->plant, &res, &sum, &e)) die("summarize", &e);
            double amax = 0; /* what the sweep's metrics add: max |a| per point */
            for (int i = 0; i < res.nt * res.npoints; i++) amax = fmax(amax, fabs(res.a[i]));
            double d = thread_cpu();
            steps += res.stats.steps, rhs += res.stats.rhs_evals, nt += res.nt;
            mlpv_sim_result_clear(&res);
            mlpv_sim_summary_clear(&sum);
            mlpv_scenario_free(sc);
            double f = thread_cpu();
            tp += b - a, ts += c - b, tsum += d - c, tf += f - d;
            if (!(amax >= 0)) die("metrics", NULL);
        }
    }
    /* the same parse from the example itself: what the sweep section costs each case */
    char *plain = read_text(example);
    double tq = 0;
    for (int r = 0; r < 2; r++) {
        tq = 0;
        for (long k = 0; k < NCASES; k += stride) {
            char val[1][MLPV_SWEEP_VALUE_SIZE], set[128];
            if (mlpv_sweep_case_values(sw, k, val, NULL, &e)) die("case values", &e);
            snprintf(set, sizeof set, "vehicles[0].speed=%s", val[0]);
            const char *sets[2];
            int ns = 0;
            for (int i = 0; i < va->nsets; i++) sets[ns++] = va->sets[i];
            sets[ns++] = set;
            mlpv_scenario *sc = NULL;
            double a = thread_cpu();
            if (mlpv_scenario_parse(plain, example, sets, ns, &sc, &e)) die("parse", &e);
            tq += thread_cpu() - a;
            mlpv_scenario_free(sc);
        }
    }
    free(plain);
    double tot = tp + ts + tsum + tf;
    printf("one case taken apart (%d cases, every %d-th, serial, mean CPU per case):\n", nsub,
           stride);
    printf("  scenario parse + plant  %7.3f ms  %5.1f %%\n", 1e3 * tp / nsub, 100 * tp / tot);
    printf("    (of which the sweep section, its %d-value axis rebuilt: %.3f ms; the parse "
           "without it %.3f ms)\n", NCASES, 1e3 * (tp - tq) / nsub, 1e3 * tq / nsub);
    printf("  mlpv_simulate           %7.3f ms  %5.1f %%  (%ld steps, %ld rhs, %ld output rows)\n",
           1e3 * ts / nsub, 100 * ts / tot, steps / nsub, rhs / nsub, nt / nsub);
    printf("  summarize + metrics     %7.3f ms  %5.1f %%\n", 1e3 * tsum / nsub,
           100 * tsum / tot);
    printf("  frees                   %7.3f ms  %5.1f %%\n", 1e3 * tf / nsub, 100 * tf / tot);
    free(text);

    /* (b) the shell loop on the subset */
    char script[1200];
    snprintf(script, sizeof script, "%s/loop_%s.sh", dir, va->label);
    FILE *f = fopen(script, "w");
    if (!f) die(script, NULL);
    fprintf(f, "#!/bin/sh\n# %d of the sweep's cases, each by its own mlpv simulate\nset -e\n",
            nsub);
    fprintf(f, "M='%s'\nS='%s'\nD='%s/loop_%s'\ni=0\nfor v in", mlpv, example, dir, va->label);
    for (long k = 0; k < NCASES; k += stride) {
        char val[1][MLPV_SWEEP_VALUE_SIZE];
        if (mlpv_sweep_case_values(sw, k, val, NULL, &e)) die("case values", &e);
        fprintf(f, " %s", val[0]);
    }
    fprintf(f, "; do\n  \"$M\" simulate -q -o \"$D/case_$i\"%s --set \"vehicles[0].speed=$v\" "
               "\"$S\"\n  i=$((i + 1))\ndone\n",
            va->nsets ? " --set platoon.count=1" : "");
    fclose(f);
    char *argv[] = {"/bin/sh", script, NULL};
    timing loop = {INFINITY, INFINITY};
    int loop_reps = reps > 1 ? 2 : 1;
    for (int r = 0; r < loop_reps; r++) {
        double w, c;
        if (bench_run(argv, &w, &c)) exit(2);
        keep_best(&loop, w, c);
    }
    double loop_rate = nsub / loop.wall;
    printf("shell loop of `mlpv simulate -q` with plots, %d cases (every %d-th), best of %d: "
           "%.2f s / %.2f s CPU (with gnuplot), %.3f s per crossing, %.2f crossings/s\n",
           nsub, stride, loop_reps, loop.wall, loop.cpu, loop.wall / nsub, loop_rate);

    double r_loop = NCASES / cmd[2].wall / loop_rate, r_thr = cmd[1].wall / cmd[2].wall;
    printf("ratios (wall clock):\n");
    printf("  mlpv sweep --threads 2 / shell loop: %6.1fx  (target >= %.0fx: %s)\n", r_loop,
           TARGET_LOOP, met(r_loop >= TARGET_LOOP));
    printf("  mlpv sweep --threads 2 / --threads 1: %5.2fx  (target >= %.1fx: %s)\n", r_thr,
           TARGET_THREADS, met(r_thr >= TARGET_THREADS));
    printf("  library run, 2 threads / 1 thread:    %5.2fx\n", run[1].wall / run[2].wall);
    printf("  per crossing in CPU: shell loop / sweep --threads 2 %.1fx; sweep CPU 2 threads / "
           "1 thread %.2f\n",
           (loop.cpu / nsub) / (cmd[2].cpu / NCASES), cmd[2].cpu / cmd[1].cpu);
    printf("load average at the end: %.1f (with other sessions busy the kernel's autogroup gives "
           "this one a fixed share: the threads ratio is meaningful only on an idle machine)\n",
           bench_load1());
    mlpv_sweep_free(sw);
}

int main(int argc, char **argv)
{
    setvbuf(stdout, NULL, _IOLBF, 0); /* progress shows in a log */
    const char *mlpv = MLPV_BENCH_CLI, *example = MLPV_BENCH_EXAMPLE;
    int reps = 3, stride = 20, platoon = 0, keep = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--quick")) reps = 1;
        else if (!strcmp(argv[i], "--platoon")) platoon = 1;
        else if (!strcmp(argv[i], "--keep")) keep = 1;
        else if (!strcmp(argv[i], "--reps") && i + 1 < argc) reps = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--stride") && i + 1 < argc) stride = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--mlpv") && i + 1 < argc) mlpv = argv[++i];
        else if (!strcmp(argv[i], "--scenario") && i + 1 < argc) example = argv[++i];
        else {
            fprintf(stderr, "usage: %s [--quick] [--platoon] [--reps N] [--stride K] "
                            "[--mlpv PATH] [--scenario FILE] [--keep]\n",
                    argv[0]);
            return 2;
        }
    }
    if (reps < 1 || stride < 1 || stride > NCASES) return fprintf(stderr, "bad --reps/--stride\n"), 2;
    if (access(mlpv, X_OK)) return perror(mlpv), 2;
    char abs_example[4096];
    if (!realpath(example, abs_example)) return perror(example), 2;
    const char *tmp = getenv("TMPDIR");
    char dir[1024];
    snprintf(dir, sizeof dir, "%s/bench_sweep.XXXXXX", tmp && *tmp ? tmp : "/tmp");
    if (!mkdtemp(dir)) return perror(dir), 2;
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    printf("bench_sweep: mlpv %s, %ld cores, scratch %s\n", mlpv, cores, dir);
    variant v1 = {"vehicle", {"platoon.count=1"}, 1}, v5 = {"platoon", {NULL}, 0};
    bench_variant(&v1, mlpv, abs_example, dir, reps, stride);
    if (platoon) bench_variant(&v5, mlpv, abs_example, dir, reps, stride);
    if (!keep) {
        char *rm[] = {"/bin/rm", "-rf", dir, NULL};
        double w, c;
        bench_run(rm, &w, &c);
    } else {
        printf("kept %s\n", dir);
    }
    return 0;
}
