/* What the benchmarks that drive the command share: the monotonic clock, the load, and
 * running one process with its wall and CPU time (bench_sweep, bench_rail). */
#ifndef MLPV_BENCH_PROCESS_H
#define MLPV_BENCH_PROCESS_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static inline double bench_clock(clockid_t id)
{
    struct timespec t;
    clock_gettime(id, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static inline double bench_now(void)
{
    return bench_clock(CLOCK_MONOTONIC);
}

/* The 1-minute load average (NAN if unknown). */
static inline double bench_load1(void)
{
    double l[1] = {NAN};
    return getloadavg(l, 1) == 1 ? l[0] : NAN;
}

/* Run argv, wait; the child's wall and CPU (user + system, its descendants included).
 * Nonzero (with a message) when it cannot start or exits other than 0. */
static inline int bench_run(char *const *argv, double *wall, double *cpu)
{
    double t0 = bench_now();
    pid_t pid = fork();
    if (pid < 0) return perror("fork"), 1;
    if (pid == 0) {
        execv(argv[0], argv);
        perror(argv[0]);
        _exit(127);
    }
    int st;
    struct rusage ru;
    if (wait4(pid, &st, 0, &ru) != pid) return perror("wait4"), 1;
    *wall = bench_now() - t0;
    *cpu = (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec +
           (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
    if (!WIFEXITED(st) || WEXITSTATUS(st)) {
        fprintf(stderr, "%s failed (status %d)\n", argv[0], st);
        return 1;
    }
    return 0;
}

#endif
