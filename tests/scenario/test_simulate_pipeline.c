/* The summary's per-row part and simulate.csv made while the crossing is integrated
 * (src/io/simulate_pipeline.h) against the same made after it (simulate_threads.h on one
 * thread, the second formulation): the summary bit for bit (every array and maximum),
 * simulate.csv byte for byte, on 2 and 3 threads, paper_hard and the 24k-row train. A
 * failed integration (its step budget) after rows were handed over: the thread joined
 * (the process's threads as before), no file left, the result cleared. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "io/simulate_pipeline.h"
#include "io/simulate_threads.h"
#include "mlpv/scenario.h"
#include "mlpv/sim.h"
#include "sim/sim_abandon.h"
#include "sim_compare.h"

typedef struct {
    mlpv__pipeline *pl;
    const mlpv_sim_result *res;
    int handovers, abandoned;
} watch_t;

static void progress(void *ctx, double fraction)
{
    watch_t *w = ctx;
    w->handovers++;
    mlpv__pipeline_progress(w->pl, w->res, fraction);
}

static void abandon(void *ctx)
{
    watch_t *w = ctx;
    mlpv__pipeline_abandon(w->pl);
    w->pl = NULL, w->abandoned = 1;
}

static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *s = malloc((size_t)n + 1);
    assert_non_null(s);
    assert_int_equal(fread(s, 1, (size_t)n, f), (size_t)n);
    fclose(f);
    *len = (size_t)n;
    return s;
}

/* The process's threads (/proc/self/status). */
static int threads_now(void)
{
    FILE *f = fopen("/proc/self/status", "r");
    assert_non_null(f);
    char line[256];
    int n = -1;
    while (fgets(line, sizeof line, f))
        if (sscanf(line, "Threads: %d", &n) == 1) break;
    fclose(f);
    return n;
}

static int files_in(const char *dir)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)))
        n += strcmp(e->d_name, ".") && strcmp(e->d_name, "..");
    closedir(d);
    return n;
}

/* Pipelined on `threads` against after the integration on 1. */
static void compare(const char *example, const char *set, int threads)
{
    mlpv_scenario *sc = test_load_example(example, set);
    const mlpv_plant *p = sc->plant;
    char dir[] = "/tmp/test_simulate_pipeline.XXXXXX";
    assert_non_null(mkdtemp(dir));
    mlpv_error e;
    mlpv_error_clear(&e);
    mlpv_sim_result res;
    memset(&res, 0, sizeof res);
    watch_t w = {.res = &res};
    assert_int_equal(mlpv__pipeline_start(&w.pl, dir, p, threads, &e), 0);
    mlpv_sim_options o = sc->sim;
    o.progress = progress, o.progress_ctx = &w;
    mlpv_status s = mlpv__simulate_abandoned(p, &o, abandon, &w, &res, &e);
    if (s) print_error("%s: %s\n", example, e.message);
    assert_int_equal(s, 0);
    assert_true(w.handovers >= 50); /* rows handed over during the run, not only at its end */
    mlpv__pipeline_rows(w.pl, &res, res.nt);
    mlpv_sim_summary piped, after;
    s = mlpv__pipeline_finish(w.pl, &piped, &e);
    if (s) print_error("%s: %s\n", example, e.message);
    assert_int_equal(s, 0);
    char path[1200];
    snprintf(path, sizeof path, "%s/simulate.csv", dir);
    size_t n1, n2;
    char *csv1 = slurp(path, &n1);
    unlink(path);
    assert_int_equal(mlpv__sim_summarize(p, &res, &after, 1, &e), 0);
    assert_int_equal(mlpv__report_simulate_csv(dir, p, &res, &after, 1, 0, &e), 0);
    char *csv2 = slurp(path, &n2);
    unlink(path);
    print_message("%s on %d threads: %d rows, %zu bytes, %d hand-overs\n", example, threads,
                  res.nt, n1, w.handovers);
    test_same_summary(&piped, &after);
    assert_int_equal(n1, n2);
    assert_memory_equal(csv1, csv2, n1);
    assert_int_equal(files_in(dir), 0);
    rmdir(dir);
    free(csv1), free(csv2);
    mlpv_sim_summary_clear(&piped), mlpv_sim_summary_clear(&after);
    mlpv_sim_result_clear(&res);
    mlpv_scenario_free(sc);
}

static void test_paper_hard(void **state)
{
    (void)state;
    compare("paper_hard.json", NULL, 2);
    compare("paper_hard.json", NULL, 3);
}

static void test_long_train(void **state)
{
    (void)state;
    compare("train_hslm_a1.json", "simulate.output_step=0.00025", 2);
    compare("train_hslm_a1.json", "simulate.output_step=0.00025", 3);
}

/* 1000 steps of the ~5300 paper_hard needs: the run fails a fifth of the way. */
static void test_failed_integration(void **state)
{
    (void)state;
    mlpv_scenario *sc = test_load_example("paper_hard.json", "simulate.max_steps=1000");
    char dir[] = "/tmp/test_simulate_pipeline.XXXXXX";
    assert_non_null(mkdtemp(dir));
    for (int threads = 2; threads <= 3; threads++) {
        int before = threads_now();
        mlpv_error e;
        mlpv_error_clear(&e);
        mlpv_sim_result res;
        memset(&res, 0, sizeof res);
        watch_t w = {.res = &res};
        assert_int_equal(mlpv__pipeline_start(&w.pl, dir, sc->plant, threads, &e), 0);
        assert_int_equal(threads_now(), before + 1);
        mlpv_sim_options o = sc->sim;
        o.progress = progress, o.progress_ctx = &w;
        mlpv_status s = mlpv__simulate_abandoned(sc->plant, &o, abandon, &w, &res, &e);
        assert_int_equal(s, MLPV_ESOLVER);
        assert_non_null(strstr(e.message, "1000 CVODE steps"));
        assert_true(w.handovers >= 5); /* it had rows, and a temporary simulate.csv */
        assert_int_equal(w.abandoned, 1);
        assert_null(w.pl);
        assert_null(res.t); /* cleared after the hook */
        assert_int_equal(threads_now(), before);
        assert_int_equal(files_in(dir), 0);
    }
    rmdir(dir);
    mlpv_scenario_free(sc);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_paper_hard),
        cmocka_unit_test(test_long_train),
        cmocka_unit_test(test_failed_integration),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
