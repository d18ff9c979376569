/* Independent crossings in one process on 1 and on 2 threads (issue "perf", item 2): does
 * a second thread double the crossings per second? Each thread builds its own plant of the
 * paper's hard platoon (10 modes; --modes N for another count) and takes crossings from a
 * shared counter, reusing its result arrays (mlpv_simulate_into, as a sweep's worker).
 * Measured in the same run, best of the repetitions: wall clock (CLOCK_MONOTONIC) and the
 * process's CPU time (CLOCK_PROCESS_CPUTIME_ID, every thread, OpenBLAS's included). The
 * wall ratio t1 / t2 is the speed-up; the CPU ratio (CPU at 2 threads / CPU at 1) tells
 * whether the threads added work (locks, spinning, cache fights: > 1) or the machine's
 * other load took the second core (wall ratio low, CPU ratio ~1). The machine is shared:
 * read the two together, and the load average printed with them. The hardware's own
 * ceiling is measured beside them: the same thread structure with a kernel of pure
 * arithmetic on L1-resident vectors of the crossings' size (axpys and dots of 30 doubles,
 * no memory traffic, no library), whose 2-thread speed-up is what these 2 cores give to
 * perfectly independent work (virtual CPUs may share a physical core or its frequency).
 * Usage: bench_threads [--crossings K] [--reps R] [--modes N] [--threads T] */
#define _GNU_SOURCE /* getloadavg, wait4 (bench_process.h) */
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_process.h"
#include "mlpv/sim.h"
#include "paper_platoon.h"

static const double points[3] = {5.0, 10.0, 15.0};

static void die(const char *what, const mlpv_error *e)
{
    fprintf(stderr, "bench_threads: %s: %s\n", what, e ? e->message : "failed");
    exit(2);
}

typedef struct {
    int modes, crossings;
    atomic_int next;
    double wmax[2]; /* the peak midspan deflection of every crossing: min and max */
    pthread_mutex_t lock;
} job;

static void *worker(void *arg)
{
    job *jb = arg;
    mlpv_error e;
    mlpv_plant *p = paper_platoon(jb->modes, &e);
    if (!p) die("the platoon", &e);
    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    o.points = points, o.npoints = 3;
    mlpv_sim_result r;
    memset(&r, 0, sizeof r);
    double lo = INFINITY, hi = -INFINITY;
    while (atomic_fetch_add(&jb->next, 1) < jb->crossings) {
        if (mlpv_simulate_into(p, &o, &r, &e)) die("mlpv_simulate_into", &e);
        double w = -INFINITY;
        for (int i = 0; i < r.nt; i++) w = fmax(w, r.w[(size_t)i * 3 + 1]);
        lo = fmin(lo, w), hi = fmax(hi, w);
    }
    mlpv_sim_result_clear(&r);
    mlpv_plant_free(p);
    pthread_mutex_lock(&jb->lock);
    jb->wmax[0] = fmin(jb->wmax[0], lo), jb->wmax[1] = fmax(jb->wmax[1], hi);
    pthread_mutex_unlock(&jb->lock);
    return NULL;
}

/* The baseline: units of arithmetic from the same kind of shared counter. */
typedef struct {
    int units;
    atomic_int next;
    _Atomic double sink;
} kjob;

static void *kernel_worker(void *arg)
{
    kjob *jb = arg;
    double x[30], y[30], acc = 0;
    for (int i = 0; i < 30; i++) x[i] = 1e-3 * i, y[i] = 1 - 1e-3 * i;
    while (atomic_fetch_add(&jb->next, 1) < jb->units)
        for (int it = 0; it < 400000; it++) { /* ~ a crossing's CPU time */
            double a = 1e-9 * (it & 7), d = 0;
            for (int i = 0; i < 30; i++) y[i] += a * x[i];
            for (int i = 0; i < 30; i++) d += x[i] * y[i];
            acc += d;
            x[it % 30] = 0.5 * x[it % 30] + 1e-3;
        }
    atomic_store(&jb->sink, acc);
    return NULL;
}

/* T threads of fn on arg, joined: wall and process CPU seconds. */
static void timed_threads(int T, void *(*fn)(void *), void *arg, double *wall, double *cpu)
{
    pthread_t th[16];
    double w0 = bench_now(), c0 = bench_clock(CLOCK_PROCESS_CPUTIME_ID);
    for (int i = 0; i < T; i++)
        if (pthread_create(&th[i], NULL, fn, arg)) die("pthread_create", NULL);
    for (int i = 0; i < T; i++) pthread_join(th[i], NULL);
    *wall = bench_now() - w0, *cpu = bench_clock(CLOCK_PROCESS_CPUTIME_ID) - c0;
}

static void run_kernel(int units, int T, double *wall, double *cpu)
{
    kjob jb = {.units = units};
    atomic_init(&jb.next, 0);
    timed_threads(T, kernel_worker, &jb, wall, cpu);
}

/* K crossings on T threads: wall and process CPU seconds. */
static void run(int modes, int K, int T, double *wall, double *cpu, double wmax[2])
{
    job jb = {.modes = modes, .crossings = K, .wmax = {INFINITY, -INFINITY}};
    atomic_init(&jb.next, 0);
    pthread_mutex_init(&jb.lock, NULL);
    timed_threads(T, worker, &jb, wall, cpu);
    wmax[0] = jb.wmax[0], wmax[1] = jb.wmax[1];
    pthread_mutex_destroy(&jb.lock);
}

int main(int argc, char **argv)
{
    int K = 100, reps = 5, modes = 10, tmax = 2;
    for (int i = 1; i < argc; i++) {
        int *dst = !strcmp(argv[i], "--crossings") ? &K
                   : !strcmp(argv[i], "--reps")    ? &reps
                   : !strcmp(argv[i], "--modes")   ? &modes
                   : !strcmp(argv[i], "--threads") ? &tmax
                                                   : NULL;
        if (!dst || i + 1 >= argc || (*dst = atoi(argv[++i])) < 1 || tmax > 16) {
            fprintf(stderr, "usage: %s [--crossings K] [--reps R] [--modes N] [--threads T<=16]\n",
                    argv[0]);
            return 2;
        }
    }
    printf("bench_threads: %d crossings of the paper's hard platoon (%d modes) per run, best of "
           "%d, threads 1..%d, load average %.2f at the start\n",
           K, modes, reps, tmax, bench_load1());
    double base_wall = 0, base_cpu = 0, ref = NAN, kbase = 0;
    int fails = 0;
    for (int T = 1; T <= tmax; T++) { /* the hardware's ceiling first */
        double bw = INFINITY, bc = INFINITY;
        for (int r = 0; r < reps; r++) {
            double w, c;
            run_kernel(K, T, &w, &c);
            bw = fmin(bw, w), bc = fmin(bc, c);
        }
        if (T == 1) kbase = bw;
        printf("kernel  %2d: wall %8.3f s, CPU %8.3f s  speed-up %5.2fx (the hardware's), load %.2f\n",
               T, bw, bc, kbase / bw, bench_load1());
    }
    for (int T = 1; T <= tmax; T++) {
        double bw = INFINITY, bc = INFINITY, wm[2];
        for (int r = 0; r < reps; r++) {
            double w, c;
            run(modes, K, T, &w, &c, wm);
            bw = fmin(bw, w), bc = fmin(bc, c);
            if (isnan(ref)) ref = wm[0];
            if (wm[0] != ref || wm[1] != ref) fails++; /* every crossing the same, bit for bit */
        }
        if (T == 1) base_wall = bw, base_cpu = bc;
        printf("threads %2d: wall %8.3f s (%7.1f crossings/s), CPU %8.3f s (%6.3f ms/crossing)"
               "  speed-up %5.2fx, CPU ratio %5.2f, load %.2f\n",
               T, bw, K / bw, bc, 1e3 * bc / K, base_wall / bw, bc / base_cpu, bench_load1());
    }
    printf("peak midspan deflection %.9g m in every crossing: %s\n", ref,
           fails ? "NO (threads changed a result)" : "yes");
    return fails ? 1 : 0;
}
