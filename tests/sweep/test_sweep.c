/* The sweep layer through its C API: the sweep section's checks, case counts and order for
 * product and zip, the Monte Carlo draws (the same for a seed on every run, their
 * distributions), rows identical for any number of threads, failed cases recorded and the
 * run going on, and a bad case found before anything runs. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "mlpv/road.h"
#include "mlpv/sweep.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A moving force on a 3-mode beam: a case takes a millisecond. */
#define BASE                                                                                     \
    "{ \"name\": \"t\", \"bridge\": { \"length\": 20, \"mass_per_length\": 1e4, "              \
    "\"first_frequency\": 2, \"damping_ratio\": 0.05, \"modes\": 3 },"                           \
    "\"vehicles\": [ { \"model\": \"force\", \"mass\": 1e4, \"position\": 0, \"speed\": 20 } ]," \
    "\"simulate\": { \"output_step\": 0.01 },"

static mlpv_sweep *make(const char *sweep_json)
{
    static char text[8192];
    snprintf(text, sizeof text, "%s \"sweep\": %s }", BASE, sweep_json);
    mlpv_sweep *sw = NULL;
    mlpv_error err;
    mlpv_status s = mlpv_sweep_create(text, "<test>", NULL, 0, &sw, &err);
    if (s) fprintf(stderr, "%s (%s)\n", err.message, err.path);
    assert_int_equal(s, MLPV_OK);
    return sw;
}

static mlpv_status make_err(const char *sweep_json, mlpv_error *err)
{
    char text[8192];
    snprintf(text, sizeof text, "%s \"sweep\": %s }", BASE, sweep_json);
    mlpv_sweep *sw = NULL;
    mlpv_status s = mlpv_sweep_create(text, "<test>", NULL, 0, &sw, err);
    mlpv_sweep_free(sw);
    return s;
}

static void test_product_and_zip(void **state)
{
    (void)state;
    mlpv_sweep *sw = make("{ \"axes\": [ { \"key\": \"vehicles[0].speed\", \"values\": [10, 20, 30] },"
                          "{ \"key\": \"vehicles[0].mass\", \"from\": 1e4, \"to\": 1e5, \"count\": 3,"
                          " \"spacing\": \"log\" } ] }");
    assert_int_equal(mlpv_sweep_ncases(sw), 9);
    assert_int_equal(mlpv_sweep_nvalues(sw), 2);
    assert_string_equal(mlpv_sweep_value_name(sw, 1), "vehicles[0].mass");
    /* grid order, the last axis fastest; log range with both ends exact */
    const double speed[9] = {10, 10, 10, 20, 20, 20, 30, 30, 30};
    const double force[3] = {1e4, sqrt(1e4 * 1e5), 1e5};
    for (long k = 0; k < 9; k++) {
        double v[2];
        char t[2][MLPV_SWEEP_VALUE_SIZE];
        assert_int_equal(mlpv_sweep_case_values(sw, k, t, v, NULL), MLPV_OK);
        assert_true(v[0] == speed[k]);
        assert_true(fabs(v[1] - force[k % 3]) <= 1e-15 * force[k % 3]);
        assert_true(strtod(t[1], NULL) == v[1]); /* the text is the exact number */
    }
    assert_int_not_equal(mlpv_sweep_case_values(sw, 9, NULL, NULL, NULL), MLPV_OK);
    mlpv_sweep_free(sw);

    sw = make("{ \"combine\": \"zip\", \"axes\": [ { \"key\": \"vehicles[0].speed\", \"values\": [10, 20, 30] },"
              "{ \"key\": \"vehicles[0].mass\", \"from\": 1e4, \"to\": 3e4, \"count\": 3 } ] }");
    assert_int_equal(mlpv_sweep_ncases(sw), 3);
    for (long k = 0; k < 3; k++) {
        double v[2];
        assert_int_equal(mlpv_sweep_case_values(sw, k, NULL, v, NULL), MLPV_OK);
        assert_true(v[0] == 10.0 * (k + 1) && v[1] == 1e4 * (k + 1));
    }
    mlpv_sweep_free(sw);

    /* Monte Carlo: each grid case repeated, the draw fastest */
    sw = make("{ \"axes\": [ { \"key\": \"vehicles[0].speed\", \"values\": [10, 20] } ],"
              "\"monte_carlo\": { \"count\": 4, \"seed\": 7, \"vary\": [ { \"key\": \"vehicles[0].mass\","
              " \"uniform\": [1e4, 2e4] } ] } }");
    assert_int_equal(mlpv_sweep_ncases(sw), 8);
    for (long k = 0; k < 8; k++) {
        double v[2];
        assert_int_equal(mlpv_sweep_case_values(sw, k, NULL, v, NULL), MLPV_OK);
        assert_true(v[0] == (k < 4 ? 10 : 20));
        assert_true(v[1] >= 1e4 && v[1] < 2e4);
    }
    mlpv_sweep_free(sw);
}

static void test_section_errors(void **state)
{
    (void)state;
    struct {
        const char *sweep, *path, *msg;
    } bad[] = {
        {"{ \"axes\": [ { \"key\": \"vehicles[0].speed\", \"values\": [1], \"count\": 3 } ] }",
         "sweep.axes[0]", "either values or from/to/count"},
        {"{ \"axes\": [ { \"key\": \"a;rm -rf\", \"values\": [1] } ] }", "sweep.axes[0].key",
         "as --set spells it"},
        {"{ \"axes\": [ { \"key\": \"sweep.task\", \"values\": [1] } ] }", "sweep.axes[0].key",
         "its own section"},
        {"{ \"combine\": \"zip\", \"axes\": [ { \"key\": \"gravity\", \"values\": [1, 2] },"
         " { \"key\": \"vehicles[0].speed\", \"values\": [1, 2, 3] } ] }",
         "sweep.combine", "same number of values"},
        {"{ \"axes\": [ { \"key\": \"gravity\", \"values\": [1] }, { \"key\": \"gravity\", \"values\": [2] } ] }",
         "sweep.axes[1].key", "already"},
        {"{ \"monte_carlo\": { \"count\": 3, \"vary\": [ { \"key\": \"gravity\", \"normal\": [9.8, -1] } ] } }",
         "sweep.monte_carlo.vary[0].normal", "deviation must be > 0"},
        {"{ \"axes\": [ { \"key\": \"gravity\", \"from\": 1, \"to\": 2, \"count\": 3, \"spacing\": \"log\" } ],"
         " \"tsk\": 1 }", "sweep.tsk", "unknown key"},
        {"{ \"axes\": [ { \"key\": \"gravity\", \"from\": -1, \"to\": 2, \"count\": 3, \"spacing\": \"log\" } ] }",
         "sweep.axes[0].spacing", "same sign"},
        {"{ }", "sweep", "nothing to vary"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        mlpv_error err;
        mlpv_status s = make_err(bad[i].sweep, &err);
        if (s != MLPV_ESCENARIO || strcmp(err.path, bad[i].path) || !strstr(err.message, bad[i].msg))
            fprintf(stderr, "case %zu: status %d path '%s' message '%s'\n", i, s, err.path,
                    err.message);
        assert_int_equal(s, MLPV_ESCENARIO);
        assert_string_equal(err.path, bad[i].path);
        assert_non_null(strstr(err.message, bad[i].msg));
    }
}

/* The draws: the same on every run for a seed, another seed other draws, and distributions
 * as documented. 4000 draws: the sample mean of a uniform on [0, 1) is within 4 standard
 * errors (4 * 0.2887 / sqrt(4000) = 0.018) of 1/2 with probability 1 - 6e-5; the test is
 * deterministic for the seed, so it either always passes or always fails. */
static void test_draws(void **state)
{
    (void)state;
    const char *mc = "{ \"monte_carlo\": { \"count\": 4000, \"seed\": %d, \"vary\": ["
                     "{ \"key\": \"vehicles[0].speed\", \"uniform\": [0, 1] },"
                     "{ \"key\": \"bridge.damping_ratio\", \"normal\": [5, 2] },"
                     "{ \"key\": \"gravity\", \"integers\": [1, 6] } ] } }";
    char buf[512];
    snprintf(buf, sizeof buf, mc, 42);
    mlpv_sweep *a = make(buf), *b = make(buf);
    snprintf(buf, sizeof buf, mc, 43);
    mlpv_sweep *c = make(buf);
    double su = 0, su2 = 0, sn = 0, sn2 = 0;
    int hist[7] = {0}, same_other = 0;
    long n = mlpv_sweep_ncases(a);
    for (long k = 0; k < n; k++) {
        double va[3], vb[3], vc[3];
        char ta[3][MLPV_SWEEP_VALUE_SIZE];
        assert_int_equal(mlpv_sweep_case_values(a, k, ta, va, NULL), MLPV_OK);
        assert_int_equal(mlpv_sweep_case_values(b, k, NULL, vb, NULL), MLPV_OK);
        assert_int_equal(mlpv_sweep_case_values(c, k, NULL, vc, NULL), MLPV_OK);
        assert_memory_equal(va, vb, sizeof va); /* same seed, same draws, bit for bit */
        same_other += va[0] == vc[0];
        su += va[0], su2 += va[0] * va[0], sn += va[1], sn2 += va[1] * va[1];
        assert_true(va[2] == floor(va[2]) && va[2] >= 1 && va[2] <= 6);
        assert_true(strchr(ta[2], '.') == NULL); /* an integer is written as one */
        hist[(int)va[2]]++;
    }
    /* case k's draws depend on k alone: computing them out of order changes nothing */
    double v1[3], v2[3];
    mlpv_sweep_case_values(a, 1234, NULL, v1, NULL);
    mlpv_sweep_case_values(a, 3, NULL, v2, NULL);
    mlpv_sweep_case_values(a, 1234, NULL, v2, NULL);
    assert_memory_equal(v1, v2, sizeof v1);
    assert_int_equal(same_other, 0);
    double mu = su / n, vu = su2 / n - mu * mu, mn = sn / n, sd = sqrt(sn2 / n - mn * mn);
    assert_true(fabs(mu - 0.5) < 4 * sqrt(1.0 / 12 / n));
    assert_true(fabs(vu - 1.0 / 12) < 0.1 / 12);          /* the variance to 10 % */
    assert_true(fabs(mn - 5) < 4 * 2 / sqrt((double)n)); /* mean within 4 standard errors */
    assert_true(fabs(sd - 2) < 0.1);                     /* sd to 5 % (its s.e. is 1.1 %) */
    for (int f = 1; f <= 6; f++) /* each face ~ 667 +- 4 sqrt(667 * 5/6) = 94 */
        assert_true(abs(hist[f] - (int)(n / 6)) < 100);
    mlpv_sweep_free(a), mlpv_sweep_free(b), mlpv_sweep_free(c);
}

/* Rows gathered by index. */
typedef struct {
    long n, calls, order_breaks, last;
    double *metrics;
    int nm;
    unsigned char *ok;
    char msg[8][256];
    int stop_after;
} rows;

static int on_row(void *ctx, const mlpv_sweep_row *r)
{
    rows *g = ctx;
    assert_true(r->index >= 0 && r->index < g->n);
    memcpy(g->metrics + (size_t)r->index * g->nm, r->metrics, (size_t)g->nm * sizeof(double));
    g->ok[r->index] = (unsigned char)r->ok;
    if (!r->ok && r->index < 8) snprintf(g->msg[r->index], sizeof g->msg[0], "%s", r->message);
    g->calls++;
    return g->stop_after && g->calls >= g->stop_after;
}

static rows run(const mlpv_sweep *sw, int threads, int stop_after, mlpv_status *st)
{
    rows g = {.n = mlpv_sweep_ncases(sw), .nm = mlpv_sweep_nmetrics(sw), .stop_after = stop_after};
    g.metrics = calloc((size_t)(g.n * g.nm), sizeof(double));
    g.ok = calloc((size_t)g.n, 1);
    mlpv_sweep_run_opts o = {.threads = threads, .row = on_row, .row_ctx = &g};
    mlpv_error err;
    *st = mlpv_sweep_run(sw, &o, &err);
    return g;
}

static void test_threads_identical(void **state)
{
    (void)state;
    mlpv_sweep *sw = make("{ \"axes\": [ { \"key\": \"vehicles[0].speed\", \"from\": 5, \"to\": 40, \"count\": 12 } ],"
                          "\"monte_carlo\": { \"count\": 2, \"seed\": 3, \"vary\": [ { \"key\": \"bridge.damping_ratio\","
                          " \"uniform\": [0.01, 0.05] } ] } }");
    assert_int_equal(mlpv_sweep_check(sw, 2, NULL), MLPV_OK);
    mlpv_status s1, s3;
    rows a = run(sw, 1, 0, &s1), b = run(sw, 3, 0, &s3);
    assert_int_equal(s1, MLPV_OK);
    assert_int_equal(s3, MLPV_OK);
    assert_int_equal(a.calls, 24);
    assert_int_equal(b.calls, 24);
    assert_memory_equal(a.metrics, b.metrics, (size_t)(a.n * a.nm) * sizeof(double));
    /* the physics: a moving force's DAF is > 1 and the deflection positive */
    for (long k = 0; k < a.n; k++) {
        assert_true(a.ok[k]);
        double daf = a.metrics[k * a.nm + 9];
        assert_string_equal(mlpv_sweep_metric_name(sw, 9), "DAF");
        assert_true(daf > 0.99 && daf < 2.0);
    }
    free(a.metrics), free(a.ok), free(b.metrics), free(b.ok);
    mlpv_sweep_free(sw);
    /* a callback that stops the run: the run says so, and only the rows already queued or
     * in flight still come (at most the ring's 16 threads + 64 slots and one per thread):
     * of 1000 cases (a moving force's modal solution: about a millisecond each, so the
     * workers are always ahead of the callback) */
    sw = make("{ \"axes\": [ { \"key\": \"vehicles[0].speed\", \"from\": 5, \"to\": 40, \"count\": 1000 } ] }");
    mlpv_status st;
    rows c = run(sw, 2, 5, &st);
    assert_int_equal(st, MLPV_EINVAL);
    assert_true(c.calls >= 5 && c.calls <= 5 + 16 * 2 + 64 + 2);
    free(c.metrics), free(c.ok);
    mlpv_sweep_free(sw);
}

/* A case whose integrator gives up (a step budget of 1000 where the moving force's modal
 * solution takes 1e4, a step per 0.2 ms row) is a failed row with the reason; the other
 * cases complete. */
static void test_failed_case(void **state)
{
    (void)state;
    mlpv_sweep *sw = make("{ \"axes\": [ { \"key\": \"simulate.max_steps\", \"values\": [1000000, 1000, 1000000] },"
                          "{ \"key\": \"simulate.output_step\", \"values\": [0.0002] } ] }");
    mlpv_status st;
    rows g = run(sw, 2, 0, &st);
    assert_int_equal(st, MLPV_OK);
    assert_int_equal(g.calls, 3);
    assert_true(g.ok[0] && !g.ok[1] && g.ok[2]);
    assert_non_null(strstr(g.msg[1], "budget"));
    assert_true(isnan(g.metrics[1 * g.nm + 0]));
    assert_true(isfinite(g.metrics[0]) && g.metrics[0] == g.metrics[2 * g.nm]);
    free(g.metrics), free(g.ok);
    mlpv_sweep_free(sw);
}

/* A bad case is found before any runs: the lowest one, named with its values. */
static void test_check_names_case(void **state)
{
    (void)state;
    mlpv_sweep *sw = make("{ \"axes\": [ { \"key\": \"vehicles[0].mass\", \"values\": [1e4, 2e4, 3e4] },"
                          "{ \"key\": \"bridge.mass_per_length\", \"values\": [1e4, -5, 2e4, -6] } ] }");
    mlpv_error err;
    for (int threads = 1; threads <= 3; threads += 2) {
        assert_int_equal(mlpv_sweep_check(sw, threads, &err), MLPV_ESCENARIO);
        assert_non_null(strstr(err.message, "case 1 (vehicles[0].mass=10000, bridge.mass_per_length=-5)"));
        assert_non_null(strstr(err.message, "bridge.mass_per_length"));
        assert_non_null(strstr(err.message, "(the sweep)"));
    }
    mlpv_sweep_free(sw);
    sw = make("{ \"axes\": [ { \"key\": \"vehicles[0].sped\", \"values\": [1, 2] } ] }");
    assert_int_equal(mlpv_sweep_check(sw, 2, &err), MLPV_ESCENARIO);
    assert_non_null(strstr(err.message, "case 0"));
    assert_non_null(strstr(err.message, "vehicles[0].sped"));
    mlpv_sweep_free(sw);
}

#ifdef MLPV_HAVE_MPI
/* The library does not link MPI (src/sweep/lazy_mpi.h): this program neither, so the call
 * must load it (dlopen) to find that MPI is not initialized; a load that failed would say
 * "cannot be loaded" instead. */
static void test_mpi_loaded_on_call(void **state)
{
    (void)state;
    mlpv_sweep *sw = make("{ \"axes\": [ { \"key\": \"vehicles[0].speed\", \"values\": [10, 20] } ] }");
    assert_non_null(sw);
    mlpv_sweep_run_opts o = {0};
    mlpv_error err;
    assert_int_equal(mlpv_sweep_run_mpi(sw, &o, &err), MLPV_EINVAL);
    assert_non_null(strstr(err.message, "MPI is not initialized"));
    mlpv_sweep_free(sw);
}
#endif

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_product_and_zip),  cmocka_unit_test(test_section_errors),
        cmocka_unit_test(test_draws),            cmocka_unit_test(test_threads_identical),
        cmocka_unit_test(test_failed_case),      cmocka_unit_test(test_check_names_case),
#ifdef MLPV_HAVE_MPI
        cmocka_unit_test(test_mpi_loaded_on_call),
#endif
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
