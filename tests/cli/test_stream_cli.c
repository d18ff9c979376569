/* cli_write_stream, the piece `mlpv analyze` calls for analyze.stream: on the shipped
 * example (fewer modes and speeds so it runs in a second), on a scenario without a stream
 * and with an output folder that cannot be made. The command's sources are compiled in. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli/cli_stream.c"
#include "cli/cli_util.c"

static char dir[64];

static int setup(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/mlpv_stream_cli_XXXXXX");
    return mkdtemp(dir) ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    const char *names[] = {"stream.csv", "stream.gp", "stream.png"};
    for (int i = 0; i < 3; i++) {
        char p[128];
        snprintf(p, sizeof p, "%s/%s", dir, names[i]);
        remove(p);
    }
    return rmdir(dir);
}

static mlpv_scenario *load_example(const char *const *sets, int nsets)
{
    const char *src = getenv("MLPV_SOURCE_DIR");
    char path[1024];
    snprintf(path, sizeof path, "%s/examples/stream_resonance.json", src ? src : "..");
    mlpv_scenario *sc = NULL;
    mlpv_error e;
    assert_int_equal(mlpv_scenario_load(path, sets, nsets, &sc, &e), 0);
    return sc;
}

/* The example's columns and its resonance: at 26..28 m/s the midspan peak is largest at
 * 27 m/s (stream_resonance.json's comment; 10 modes there, 4 here change it by < 1 %). */
static void test_example(void **state)
{
    (void)state;
    const char *sets[] = {"bridge.modes=4", "analyze.speeds=[26,27,28]"};
    mlpv_scenario *sc = load_example(sets, 2);
    mlpv__stage st; /* as mlpv analyze: into a staging folder, then moved into dir */
    static const char *const files[] = {"stream.csv", "stream.gp", "stream.png", NULL};
    assert_int_equal(cli_stage_open(&st, dir), 0);
    assert_int_equal(cli_write_stream(sc, &st, 1), 0);
    assert_int_equal(cli_stage_commit(&st, files), 0);
    char p[128], line[512];
    snprintf(p, sizeof p, "%s/stream.csv", dir);
    FILE *f = fopen(p, "r");
    assert_non_null(f);
    assert_non_null(fgets(line, sizeof line, f));
    assert_string_equal(line, "speed,period,max_multiplier,peak_w@5,peak_w@10,vehicles,steps,"
                              "halving_change\n");
    double v[3], mid[3], mu, T, q;
    int k = 0;
    while (k < 3 && fgets(line, sizeof line, f)) {
        assert_int_equal(sscanf(line, "%lf,%lf,%lf,%lf,%lf", &v[k], &T, &mu, &q, &mid[k]), 5);
        assert_true(mu > 0 && mu < 1);
        k++;
    }
    assert_null(fgets(line, sizeof line, f));
    fclose(f);
    assert_int_equal(k, 3);
    assert_true(v[1] == 27 && mid[1] > mid[0] && mid[1] > mid[2]);
    snprintf(p, sizeof p, "%s/stream.gp", dir);
    assert_int_equal(access(p, R_OK), 0);
    mlpv_scenario_free(sc);
}

static void test_failures(void **state)
{
    (void)state;
    const char *none[] = {"analyze={}"};
    mlpv_scenario *sc = load_example(none, 1);
    mlpv__stage st = {.open = 1};
    snprintf(st.dir, sizeof st.dir, "%s", dir), snprintf(st.path, sizeof st.path, "%s", dir);
    assert_int_equal(cli_write_stream(sc, &st, 1), CLI_FAILED); /* no stream: says so */
    mlpv_scenario_free(sc);
    const char *sets[] = {"bridge.modes=2", "analyze.speeds=[30]"};
    sc = load_example(sets, 2);
    mlpv__stage bad = {.open = 1};
    snprintf(bad.dir, sizeof bad.dir, "/proc/no/such/dir");
    snprintf(bad.path, sizeof bad.path, "/proc/no/such/dir/.mlpv-run.x");
    assert_int_equal(cli_write_stream(sc, &bad, 1), CLI_FAILED);
    assert_int_equal(cli_write_stream(NULL, &st, 1), CLI_FAILED);
    mlpv_scenario_free(sc);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_example),
        cmocka_unit_test(test_failures),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
