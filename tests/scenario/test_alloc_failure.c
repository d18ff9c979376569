/* Allocation failure: every malloc, calloc and realloc the library makes is failed in turn
 * (the test is linked with --wrap for them, see tests/CMakeLists.txt) while a scenario is
 * parsed, simulated, summarised, analysed, its reports written and a controller evaluated (the summary
 * and simulate.csv on one thread, then again on 3 threads as `mlpv simulate --threads 3`). Each run must return
 * an error status with a message, or succeed where the failed allocation has a fallback;
 * it must not crash, leave no temporary report file, and under AddressSanitizer it must
 * not leak or touch freed memory.
 * (Allocations inside the shared libraries, cJSON, SUNDIALS, LAPACK, are not wrapped.) */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <dirent.h>
#include <string.h>

#include "mlpv/analyze.h"
#include "mlpv/report.h"
#include "mlpv/report_analyze.h"
#include "mlpv/scenario.h"
#include "mlpv/synth.h"

#include "io/simulate_threads.h"

void *__real_malloc(size_t n);
void *__real_calloc(size_t n, size_t m);
void *__real_realloc(void *p, size_t n);

static long count, fail_at; /* fail the fail_at-th allocation (0: never) */
static char dir[64];        /* where the reports go */

static int fail_now(void)
{
    return ++count == fail_at;
}
void *__wrap_malloc(size_t n)
{
    return fail_now() ? NULL : __real_malloc(n);
}
void *__wrap_calloc(size_t n, size_t m)
{
    return fail_now() ? NULL : __real_calloc(n, m);
}
void *__wrap_realloc(void *p, size_t n)
{
    return fail_now() ? NULL : __real_realloc(p, n);
}

static const char *SCENARIO =
    "{\"bridge\": {\"model\": \"simply_supported\", \"length\": 20, \"mass_per_length\": 1e4,\n"
    "  \"first_frequency\": 2, \"damping_ratio\": 0.05, \"modes\": 3,\n"
    "  \"dampers\": [{\"x\": 5, \"c\": 2e5}]},\n"
    " \"vehicles\": [{\"model\": \"quarter_car\", \"body_mass\": 4000, \"axle_mass\": 500,\n"
    "   \"suspension_stiffness\": 3e5, \"tyre_stiffness\": 2e6,\n"
    "   \"suspension_damping\": {\"law\": \"bilinear\", \"bump\": 1e4, \"rebound\": 3e4},\n"
    "   \"position\": 0, \"speed\": 30}],\n"
    " \"platoon\": {\"count\": 2, \"spacing\": 12},\n"
    " \"road\": {\"profile\": \"bump\", \"at\": 10, \"length\": 0.5, \"height\": 0.01},\n"
    " \"contact\": \"unilateral\",\n"
    " \"simulate\": {\"duration\": 0.2, \"output_step\": 0.02, \"points\": [5, 10]},\n"
    " \"analyze\": {\"grid\": {\"from\": 0, \"to\": 20, \"count\": 3}},\n"
    " \"tune\": {\"suspension\": {\"law\": \"skyhook\", \"bounds\": {\"c_sky\": [0, 2e4]}},\n"
    "   \"grid\": {\"from\": 0, \"to\": 20, \"count\": 2}}}\n";

/* The whole chain; returns 0 on success, else the first failing status (err filled). */
static mlpv_status pipeline(mlpv_error *err)
{
    mlpv_scenario *sc = NULL;
    mlpv_tune_spec *spec = NULL;
    mlpv_sim_result res;
    mlpv_sim_summary sum;
    mlpv_analysis an;
    mlpv_lpv_channels ch;
    memset(&res, 0, sizeof res), memset(&sum, 0, sizeof sum), memset(&an, 0, sizeof an);
    memset(&ch, 0, sizeof ch);
    int have_res = 0, have_sum = 0, have_ver = 0;
    mlpv_tune_result *tr = NULL;
    mlpv_tune_verification ver;
    memset(&ver, 0, sizeof ver);
    mlpv_status s = mlpv_scenario_parse(SCENARIO, "<test>", NULL, 0, &sc, err);
    if (s) goto done;
    if ((s = mlpv_simulate(sc->plant, &sc->sim, &res, err))) goto done;
    have_res = 1;
    if ((s = mlpv_sim_summarize(sc->plant, &res, &sum, err))) goto done;
    have_sum = 1;
    if ((s = mlpv_report_simulate_csv(dir, sc->plant, &res, &sum, err)) ||
        (s = mlpv_report_simulate_json(dir, sc->name, sc->plant, &res, &sum, err)))
        goto done;
    mlpv_sim_summary_clear(&sum), have_sum = 0; /* on threads: blocks of 2 rows, 11 rows */
    if ((s = mlpv__sim_summarize(sc->plant, &res, &sum, 3, err))) goto done;
    have_sum = 1;
    if ((s = mlpv__report_simulate_csv(dir, sc->plant, &res, &sum, 3, 2, err))) goto done;
    const char *in[] = {"road"}, *out[] = {"w@10", "W"};
    if ((s = mlpv_lpv_channels_parse(sc->plant, in, 1, out, 2, &ch, err))) goto done;
    mlpv_analyze_opts o;
    mlpv_analyze_opts_default(&o);
    double pos[3] = {0, 10, 20};
    o.npos = 3, o.position = pos, o.threads = 1;
    if ((s = mlpv_analyze(sc->plant, &ch, &o, &an, err))) goto done;
    mlpv_analyze_info info = {sc->name, &ch, in, 1, out, 2, 1, 1e-7, NULL};
    if ((s = mlpv_report_analyze_csv(dir, &an, err)) || (s = mlpv_report_eig_csv(dir, &an, err)) ||
        (s = mlpv_report_analyze_json(dir, &an, &info, err)))
        goto done;
    if (!(spec = malloc(sizeof *spec))) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "spec");
        goto done;
    }
    if ((s = mlpv_scenario_tune_spec(sc, spec, err))) goto done;
    spec->threads = 1;
    spec->max_evals = 3;
    if (!(tr = malloc(sizeof *tr))) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "result");
        goto done;
    }
    if ((s = mlpv_tune(sc->plant, spec, NULL, tr, err))) goto done;
    if ((s = mlpv_tune_verify(sc->plant, &tr->k, &sc->sim, &ver, err))) goto done;
    have_ver = 1;
    if ((s = mlpv_tune_write_json(dir, sc->name, spec, tr, err)) ||
        (s = mlpv_tune_write_scenario(dir, sc, spec, &tr->k, err)))
        goto done;
done:
    if (have_ver) mlpv_tune_verification_clear(&ver);
    free(spec), free(tr);
    mlpv_analysis_clear(&an);
    mlpv_lpv_channels_clear(&ch);
    if (have_sum) mlpv_sim_summary_clear(&sum);
    if (have_res) mlpv_sim_result_clear(&res);
    mlpv_scenario_free(sc);
    return s;
}

/* Only the finished reports are in dir: a failed run leaves no temporary file behind. */
static int only_reports(void)
{
    static const char *const OK[] = {".", "..", "simulate.csv", "simulate.json", "analyze.csv",
                                     "eig.csv", "analyze.json", "tune.json", "tuned.json", NULL};
    DIR *d = opendir(dir);
    int ok = d != NULL;
    for (struct dirent *e; d && (e = readdir(d));) {
        int known = 0;
        for (int i = 0; OK[i]; i++) known |= !strcmp(e->d_name, OK[i]);
        if (!known) print_error("left behind: %s/%s\n", dir, e->d_name);
        ok &= known;
    }
    if (d) closedir(d);
    return ok;
}

static void test_every_allocation(void **state)
{
    mlpv_error err;
    snprintf(dir, sizeof dir, "alloc_failure_XXXXXX");
    assert_non_null(mkdtemp(dir));
    count = 0, fail_at = 0;
    assert_int_equal(pipeline(&err), MLPV_OK);
    long total = count;
    int failed = 0, survived = 0;
    for (long k = 1; k <= total; k++) {
        count = 0, fail_at = k;
        memset(&err, 0, sizeof err);
        mlpv_status s = pipeline(&err);
        fail_at = 0;
        if (s == MLPV_OK) {
            survived++;
            continue;
        }
        failed++;
        if (!err.message[0]) print_error("allocation %ld: status %d without a message\n", k, (int)s);
        assert_true(err.message[0] != '\0');
        assert_true(only_reports());
    }
    print_message("%ld allocations in the chain; failing each in turn: %d runs reported an error, "
                  "%d recovered (a fallback)\n", total, failed, survived);
    static const char *const FILES[] = {"simulate.csv", "simulate.json", "analyze.csv", "eig.csv",
                                        "analyze.json", "tune.json", "tuned.json"};
    for (size_t i = 0; i < sizeof FILES / sizeof FILES[0]; i++) {
        char f[128];
        snprintf(f, sizeof f, "%s/%s", dir, FILES[i]);
        remove(f);
    }
    remove(dir);
    assert_true(total > 100);
    assert_true(failed > 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_every_allocation)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
