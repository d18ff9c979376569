/* Scenario bridge section: continuous, modes_table, complex_modes and dampers, good and bad
 * inputs (every error with its JSON path and line). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "bad_scenario.h"
#include "complex_modes_file.h"
#include "mlpv/dampers.h"
#include "mlpv/scenario.h"

static char dir[64], origin[128];

/* The simply supported 20 m, 1e4 kg/m beam's first 3 modes at 101 points: modes.csv;
 * unit.csv has the same columns at unit amplitude (not mass-normalised); sorted.csv
 * has a row out of order. */
static void write_csv(const char *name, double scale, int swap)
{
    char p[160];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    FILE *f = fopen(p, "w");
    assert_non_null(f);
    fprintf(f, "x,phi1,phi2,phi3\n");
    double amp = scale * sqrt(2 / (1e4 * 20));
    for (int i = 0; i <= 100; i++) {
        int k = (swap && i == 50) ? 51 : (swap && i == 51) ? 50 : i;
        double x = 0.2 * k;
        fprintf(f, "%.17g,%.17g,%.17g,%.17g\n", x, amp * sin(M_PI * x / 20),
                amp * sin(2 * M_PI * x / 20), amp * sin(3 * M_PI * x / 20));
    }
    fclose(f);
}

/* complex_modes files: cmodes.csv is the simply supported beam's first 3 modes (2 %
 * damping) written as complex modes at 101 rows; the one-mode files (5 rows) have a
 * growing eigenvalue (cmbad.csv), a shape that does not vanish at x = L (cmends.csv), and
 * psi = phi (cmself.csv: biorthogonality broken, a velocity feed-through of
 * 1e-4 * 0.5 / 144.25 = 3.5e-7 m/s per N at midspan). */
static void write_complex_files(void)
{
    char p[160];
    snprintf(p, sizeof p, "%s/cmodes.csv", dir);
    double z = 0.02, x[101];
    mlpv_continuum *c = NULL;
    mlpv_error e;
    assert_int_equal(mlpv_continuum_simply_supported(20, 1e4, 2.5938e9, 0, &z, 1, 3, &c, &e), 0);
    for (int i = 0; i <= 100; i++)
        x[i] = 0.2 * i;
    assert_int_equal(write_complex_modes(c, 101, x, p, NULL, 17), 0);
    mlpv_continuum_free(c);
    const char *names[3] = {"cmbad.csv", "cmends.csv", "cmself.csv"};
    const char *eig[3] = {"1,0.5,12", "1,-0.5,12", "1,-0.5,12"};
    const char *last[3] = {"20,0,0,0,0", "20,0.005,0,0.005,0", "20,0,0,0,0"};
    const char *psi[3] = {"0.005,-0.001", "0.005,-0.001", "0.01,0"};
    for (int k = 0; k < 3; k++) {
        snprintf(p, sizeof p, "%s/%s", dir, names[k]);
        FILE *f = fopen(p, "w");
        assert_non_null(f);
        fprintf(f, "mode,lambda_re,lambda_im\n%s\nx,phi1_re,phi1_im,psi1_re,psi1_im\n", eig[k]);
        fprintf(f, "0,0,0,0,0\n5,0.007,0,0.007,0\n10,0.01,0,%s\n15,0.007,0,0.007,0\n%s\n", psi[k],
                last[k]);
        fclose(f);
    }
}

static int setup(void **state)
{
    snprintf(dir, sizeof dir, "/tmp/mlpv_scnbr_XXXXXX");
    if (!mkdtemp(dir)) return -1;
    snprintf(origin, sizeof origin, "%s/scenario.json", dir);
    write_csv("modes.csv", 1, 0);
    write_csv("unit.csv", 1 / sqrt(2 / (1e4 * 20)), 0);
    write_csv("sorted.csv", 1, 1);
    write_complex_files();
    return 0;
}

static int teardown(void **state)
{
    const char *names[] = {"modes.csv", "unit.csv",   "sorted.csv", "cmodes.csv",
                           "cmbad.csv", "cmends.csv", "cmself.csv"};
    for (int i = 0; i < 7; i++) {
        char p[160];
        snprintf(p, sizeof p, "%s/%s", dir, names[i]);
        unlink(p);
    }
    return rmdir(dir);
}

#define VH "\"vehicles\": [{\"model\": \"force\", \"mass\": 1e4, \"position\": 0, \"speed\": 20}]"
/* "{" on line 1, the bridge's first keys on line 2, X from line 3 */
#define BRIDGE(X) "{\n\"bridge\": {\n" X "},\n" VH "\n}\n"
#define TWO_SPAN "\"model\": \"continuous\", \"spans\": [20, 20], \"EI\": 2.5938e9,\n"
#define TABLE "\"model\": \"modes_table\", \"mass_per_length\": 1e4,\n"
#define SS "\"length\": 20, \"mass_per_length\": 1e4, \"EI\": 2.5938e9,\n"

static mlpv_scenario *parse_ok(const char *text, const char *const *sets, int nsets)
{
    mlpv_scenario *s = NULL;
    mlpv_error err;
    mlpv_status st = mlpv_scenario_parse(text, origin, sets, nsets, &s, &err);
    if (st) {
        char buf[800];
        mlpv_error_format(&err, buf, sizeof buf);
        print_error("unexpected error: %s\n", buf);
    }
    assert_int_equal(st, MLPV_OK);
    return s;
}

static double omega(const mlpv_continuum *c, int n)
{
    return sqrt(-c->a21[n]);
}

/* The scenario builds what the constructor builds from the same values (bit for bit). */
static void test_continuous(void **state)
{
    mlpv_scenario *s = parse_ok(BRIDGE(TWO_SPAN "\"mass_per_length\": 1e4, \"modes\": 4,\n"
                                                "\"damping_ratio\": [0.01, 0.02, 0.03, 0.04]"),
                                NULL, 0);
    const mlpv_continuum *c = s->plant->cont;
    assert_string_equal(c->model, "continuous");
    assert_int_equal(c->nmodes, 4);
    assert_true(c->length == 40);
    mlpv_continuum *d = NULL;
    mlpv_error e;
    double l[2] = {20, 20}, EI = 2.5938e9, mu = 1e4, z[4] = {0.01, 0.02, 0.03, 0.04};
    assert_int_equal(mlpv_continuum_continuous(2, l, &EI, 1, &mu, 1, z, 4, 4, &d, &e), 0);
    for (int n = 0; n < 4; n++)
        assert_true(c->a21[n] == d->a21[n] && c->a22[n] == d->a22[n]);
    mlpv_continuum_free(d);
    mlpv_scenario_free(s);

    /* per-span EI and mass, and --set on the spans */
    const char *sets[] = {"bridge.spans=[15, 25, 15]"};
    s = parse_ok(BRIDGE("\"model\": \"continuous\", \"spans\": [20, 20],\n"
                        "\"EI\": [2e9, 3e9, 2e9], \"mass_per_length\": [1e4, 1.2e4, 1e4], "
                        "\"modes\": 3"),
                 sets, 1);
    c = s->plant->cont;
    assert_true(c->length == 55);
    double l3[3] = {15, 25, 15}, E3[3] = {2e9, 3e9, 2e9}, m3[3] = {1e4, 1.2e4, 1e4}, z0 = 0;
    assert_int_equal(mlpv_continuum_continuous(3, l3, E3, 3, m3, 3, &z0, 1, 3, &d, &e), 0);
    for (int n = 0; n < 3; n++)
        assert_true(c->a21[n] == d->a21[n] && c->a22[n] == 0);
    mlpv_continuum_free(d);
    mlpv_scenario_free(s);
}

/* A table file relative to the scenario's folder; modes keeps the first columns. */
static void test_modes_table(void **state)
{
    mlpv_scenario *s =
        parse_ok(BRIDGE(TABLE "\"file\": \"modes.csv\", \"frequencies\": [2, 8, 18],\n"
                              "\"damping_ratio\": [0.01, 0.02, 0.03], \"modes\": 2"),
                 NULL, 0);
    const mlpv_continuum *c = s->plant->cont;
    assert_string_equal(c->model, "modes_table");
    assert_int_equal(c->nmodes, 2);
    assert_true(c->length == 20);
    assert_true(fabs(omega(c, 1) - 2 * M_PI * 8) < 1e-12);
    assert_true(fabs(c->a22[1] + 2 * 0.02 * 2 * M_PI * 8) < 1e-12);
    double cw[4];
    c->eval(c, 5, NULL, cw, NULL, NULL);
    assert_true(fabs(cw[0] - sqrt(2 / 2e5) * sin(M_PI / 4)) < 1e-6 * sqrt(2 / 2e5));
    mlpv_scenario_free(s);
    /* absolute path, one damping ratio, all columns */
    char text[600];
    snprintf(text, sizeof text,
             BRIDGE(TABLE "\"file\": \"%s/modes.csv\", \"frequencies\": [2, 8, 18],\n"
                          "\"damping_ratio\": 0.02"),
             dir);
    mlpv_scenario *s2 = NULL;
    mlpv_error e;
    assert_int_equal(mlpv_scenario_parse(text, "<text>", NULL, 0, &s2, &e), 0);
    assert_int_equal(s2->plant->cont->nmodes, 3);
    mlpv_scenario_free(s2);
}

/* complex_modes: the file relative to the scenario's folder, every mode by default, modes
 * keeps the first ones. The eigenvalues are the beam's own (17 digits round-trip, so
 * equal to 1e-14 relative: the 2x2 block's eigenvalues are recomputed from its entries). */
static void test_complex_modes(void **state)
{
    mlpv_scenario *s =
        parse_ok(BRIDGE("\"model\": \"complex_modes\", \"file\": \"cmodes.csv\""), NULL, 0);
    const mlpv_continuum *c = s->plant->cont;
    assert_string_equal(c->model, "complex_modes");
    assert_int_equal(c->nmodes, 3);
    assert_true(c->length == 20);
    double re[6], im[6], z = 0.02;
    mlpv_error e;
    assert_int_equal(mlpv_continuum_eigenvalues(c, re, im, &e), 0);
    mlpv_continuum *r = NULL;
    assert_int_equal(mlpv_continuum_simply_supported(20, 1e4, 2.5938e9, 0, &z, 1, 3, &r, &e), 0);
    for (int n = 0; n < 3; n++) {
        double w = omega(r, n);
        assert_true(fabs(re[n] + z * w) < 1e-14 * w);
        assert_true(fabs(im[n] - w * sqrt(1 - z * z)) < 1e-14 * w);
    }
    mlpv_continuum_free(r);
    mlpv_scenario_free(s);
    s = parse_ok(BRIDGE("\"model\": \"complex_modes\", \"file\": \"cmodes.csv\", \"modes\": 2"),
                 NULL, 0);
    assert_int_equal(s->plant->cont->nmodes, 2);
    mlpv_scenario_free(s);
}

/* Dampers: the complex-mode model from the same base beam the library builds; an empty
 * list leaves the real-mode beam. */
static void test_dampers(void **state)
{
    mlpv_scenario *s = parse_ok(BRIDGE(SS "\"modes\": 3, \"damping_ratio\": 0.01,\n"
                                          "\"dampers\": [{\"x\": 5, \"c\": 2e5}]"),
                                NULL, 0);
    const mlpv_continuum *c = s->plant->cont;
    assert_string_equal(c->model, "simply_supported+dampers");
    assert_int_equal(c->nmodes, 3);
    double re[6], im[6];
    mlpv_error e;
    assert_int_equal(mlpv_continuum_eigenvalues(c, re, im, &e), 0);
    /* more damped than the 1 % of the bare beam in its first mode */
    double zeta1 = -re[0] / hypot(re[0], im[0]);
    print_message("damper at 5 m, c = 2e5: first mode %.4f rad/s, damping %.4f\n",
                  hypot(re[0], im[0]), zeta1);
    assert_true(zeta1 > 0.011);
    mlpv_scenario_free(s);

    s = parse_ok(BRIDGE(TWO_SPAN "\"mass_per_length\": 1e4, \"modes\": 2,\n"
                                 "\"dampers\": [{\"x\": 10, \"c\": 1e5}, {\"x\": 30, \"c\": 0}]"),
                 NULL, 0);
    assert_string_equal(s->plant->cont->model, "continuous+dampers");
    mlpv_scenario_free(s);

    s = parse_ok(BRIDGE(SS "\"modes\": 3, \"damping_ratio\": [0.01, 0.02, 0.03],\n"
                           "\"dampers\": []"),
                 NULL, 0);
    assert_string_equal(s->plant->cont->model, "simply_supported");
    mlpv_scenario_free(s);
}

typedef struct {
    const char *what, *text;
    const char *path;
    int line;
    const char *msg; /* substring of the message */
} bad_case;

static const bad_case BAD[] = {
    {"spans missing",
     BRIDGE("\"model\": \"continuous\", \"EI\": 2.5938e9,\n\"mass_per_length\": "
            "1e4, \"modes\": 3"),
     "bridge.spans", 2, "is required"},
    {"spans a number",
     BRIDGE("\"model\": \"continuous\", \"EI\": 1, \"mass_per_length\": 1,\n"
            "\"spans\": 20, \"modes\": 3"),
     "bridge.spans", 4, "must be an array"},
    {"spans empty",
     BRIDGE("\"model\": \"continuous\", \"EI\": 1, \"mass_per_length\": 1,\n"
            "\"spans\": [], \"modes\": 3"),
     "bridge.spans", 4, "1 to 200 spans"},
    {"span negative",
     BRIDGE("\"model\": \"continuous\", \"EI\": 1, \"mass_per_length\": 1,\n"
            "\"spans\": [20,\n-5], \"modes\": 3"),
     "bridge.spans[1]", 5, "must be > 0"},
    {"EI given twice", BRIDGE(TWO_SPAN "\"EI\": [1, 2, 3]"), "bridge.EI", 4, "duplicate"},
    {"EI array wrong length",
     BRIDGE("\"model\": \"continuous\", \"spans\": [20, 20],\n"
            "\"EI\": [1, 2, 3], \"mass_per_length\": 1, \"modes\": 3"),
     "bridge.EI", 4, "one entry per span (2), got 3"},
    {"mass per span zero", BRIDGE(TWO_SPAN "\"mass_per_length\": [1e4,\n0], \"modes\": 3"),
     "bridge.mass_per_length[1]", 5, "must be > 0"},
    {"EI missing (continuous)",
     BRIDGE("\"model\": \"continuous\", \"spans\": [20],\n"
            "\"mass_per_length\": 1, \"modes\": 3"),
     "bridge.EI", 2, "is required"},
    {"length on a continuous bridge", BRIDGE(TWO_SPAN "\"length\": 40"), "bridge.length", 4,
     "unknown key (allowed in a continuous bridge"},
    {"first_frequency on a continuous bridge", BRIDGE(TWO_SPAN "\"first_frequency\": 2"),
     "bridge.first_frequency", 4, "unknown key"},
    {"damping per mode wrong length (continuous)",
     BRIDGE(TWO_SPAN "\"mass_per_length\": 1e4, \"modes\": 3, \"damping_ratio\": [0.1, 0.1]"),
     "bridge.damping_ratio", 4, "one entry per mode (3), got 2"},
    /* complex_modes */
    {"complex_modes file missing", BRIDGE("\"model\": \"complex_modes\""), "bridge.file", 2,
     "is required"},
    {"complex_modes file empty", BRIDGE("\"model\": \"complex_modes\", \"file\": \"\""),
     "bridge.file", 3, "must not be empty"},
    {"complex_modes file not found",
     BRIDGE("\"model\": \"complex_modes\",\n\"file\": \"nope.csv\""), "bridge.file", 4,
     "nope.csv': No such file"},
    {"complex_modes damping_ratio",
     BRIDGE("\"model\": \"complex_modes\", \"file\": \"cmodes.csv\",\n\"damping_ratio\": 0.02"),
     "bridge.damping_ratio", 4,
     "unknown key (allowed in a complex_modes bridge: model, file, modes)"},
    {"complex_modes frequencies",
     BRIDGE("\"model\": \"complex_modes\", \"file\": \"cmodes.csv\",\n\"frequencies\": [2]"),
     "bridge.frequencies", 4, "unknown key (allowed in a complex_modes bridge"},
    {"complex_modes eigenvalues key",
     BRIDGE("\"model\": \"complex_modes\", \"file\": \"cmodes.csv\",\n\"eigenvalues\": []"),
     "bridge.eigenvalues", 4, "unknown key (allowed in a complex_modes bridge"},
    {"complex_modes with dampers",
     BRIDGE("\"model\": \"complex_modes\", \"file\": \"cmodes.csv\",\n\"dampers\": []"),
     "bridge.dampers", 4, "has its damping in its eigenvalues"},
    {"complex_modes modes more than the file",
     BRIDGE("\"model\": \"complex_modes\", \"file\": \"cmodes.csv\",\n\"modes\": 4"),
     "bridge.modes", 4, "must be <= 3"},
    {"complex_modes growing mode", BRIDGE("\"model\": \"complex_modes\",\n\"file\": \"cmbad.csv\""),
     "bridge.file", 4, "cmbad.csv:2:3: mode 1: lambda_re must be < 0 (got 0.5)"},
    {"complex_modes not vanishing at the support",
     BRIDGE("\"model\": \"complex_modes\",\n\"file\": \"cmends.csv\""), "bridge.file", 4,
     "cmends.csv: mode 1: phi does not vanish at the supports"},
    {"complex_modes wrong file type",
     BRIDGE("\"model\": \"complex_modes\", \"file\": \"modes.csv\""), "bridge.file", 3,
     "modes.csv:1:1: column 1 is 'x', expected 'mode'"},
    {"complex_modes feed-through",
     "{\n\"bridge\": {\"model\": \"complex_modes\", \"file\": \"cmself.csv\"},\n"
     "\"vehicles\": [{\"model\": \"sprung_mass\", \"mass\": 3e4, \"frequency\": 15,\n"
     "\"damping_ratio\": 0.1, \"position\": 0, \"speed\": 30}]\n}\n",
     "", 0, "algebraic loop: the complex_modes continuum's velocity has a feed-through"},
    /* modes_table */
    {"file missing", BRIDGE(TABLE "\"frequencies\": [1]"), "bridge.file", 2, "is required"},
    {"file not found", BRIDGE(TABLE "\"file\": \"nope.csv\", \"frequencies\": [1]"), "bridge.file",
     4, "nope.csv': No such file"},
    {"file unsorted", BRIDGE(TABLE "\"file\": \"sorted.csv\", \"frequencies\": [2, 8, 18]"),
     "bridge.file", 4, "sorted.csv:53:1: x must increase (got 10 after 10.2)"},
    {"file not mass-normalised",
     BRIDGE(TABLE "\"file\": \"unit.csv\", \"frequencies\": [2, 8, 18]"), "bridge.file", 4,
     "unit.csv: mode 1 is not mass-normalised: integral m phi^2 = 1e+05"},
    {"mass_per_length wrong for the table",
     BRIDGE("\"model\": \"modes_table\", \"mass_per_length\": 1.2e4,\n"
            "\"file\": \"modes.csv\", \"frequencies\": [2, 8, 18]"),
     "bridge.file", 4, "modes.csv: mode 1 is not mass-normalised: integral m phi^2 = 1.2"},
    {"frequencies missing", BRIDGE(TABLE "\"file\": \"modes.csv\""), "bridge.frequencies", 2,
     "is required (Hz, one per mode column"},
    {"frequencies wrong count", BRIDGE(TABLE "\"file\": \"modes.csv\",\n\"frequencies\": [2, 8]"),
     "bridge.frequencies", 5, "one entry per mode column"},
    {"frequency zero", BRIDGE(TABLE "\"file\": \"modes.csv\", \"frequencies\": [2,\n0, 18]"),
     "bridge.frequencies[1]", 5, "must be > 0"},
    {"mass_per_length missing (table)",
     BRIDGE("\"model\": \"modes_table\", \"file\": \"modes.csv\", \"frequencies\": [2, 8, 18]"),
     "bridge.mass_per_length", 2, "is required"},
    {"modes more than columns",
     BRIDGE(TABLE "\"file\": \"modes.csv\", \"frequencies\": [2, 8, 18],\n\"modes\": 4"),
     "bridge.modes", 5, "must be <= 3"},
    {"damping per column wrong length",
     BRIDGE(TABLE "\"file\": \"modes.csv\", \"frequencies\": [2, 8, 18],\n"
                  "\"damping_ratio\": [0.1, 0.1]"),
     "bridge.damping_ratio", 5, "one entry per mode column (3), got 2"},
    {"EI on a table",
     BRIDGE(TABLE "\"file\": \"modes.csv\", \"frequencies\": [2, 8, 18],\n"
                  "\"EI\": 1"),
     "bridge.EI", 5, "unknown key (allowed in a modes_table bridge"},
    {"dampers on a table",
     BRIDGE(TABLE "\"file\": \"modes.csv\", \"frequencies\": [2, 8, 18],\n\"dampers\": []"),
     "bridge.dampers", 5, "simply_supported or continuous"},
    /* dampers */
    {"dampers not an array", BRIDGE(SS "\"modes\": 3,\n\"dampers\": {\"x\": 1, \"c\": 1}"),
     "bridge.dampers", 5, "must be an array"},
    {"damper not an object", BRIDGE(SS "\"modes\": 3,\n\"dampers\": [5]"), "bridge.dampers[0]", 5,
     "must be an object"},
    {"damper outside",
     BRIDGE(SS "\"modes\": 3, \"dampers\": [{\"x\": 5, \"c\": 1},\n"
               "{\"x\": 25, \"c\": 1}]"),
     "bridge.dampers[1].x", 5, "must be on the bridge, in [0, 20] (got 25)"},
    {"damper outside (continuous)",
     BRIDGE(TWO_SPAN "\"mass_per_length\": 1e4, \"modes\": 3,\n\"dampers\": [{\"x\": -1, "
                     "\"c\": 1}]"),
     "bridge.dampers[0].x", 5, "in [0, 40]"},
    {"damper c negative", BRIDGE(SS "\"modes\": 3,\n\"dampers\": [{\"x\": 5, \"c\": -1}]"),
     "bridge.dampers[0].c", 5, "must be >= 0"},
    {"damper c missing", BRIDGE(SS "\"modes\": 3,\n\"dampers\": [{\"x\": 5}]"),
     "bridge.dampers[0].c", 5, "is required"},
    {"damper unknown key",
     BRIDGE(SS "\"modes\": 3,\n\"dampers\": [{\"x\": 5, \"c\": 1, "
               "\"k\": 1}]"),
     "bridge.dampers[0].k", 5, "unknown key (allowed in a damper: x, c)"},
    {"damping per mode with dampers",
     BRIDGE(SS "\"modes\": 2, \"damping_ratio\": [0.01,\n0.02], \"dampers\": [{\"x\": 5, \"c\": "
               "1}]"),
     "bridge.damping_ratio", 4, "with dampers must be one number"},
};

/* Each bad scenario fails with ESCENARIO, its path, its line and a message containing the
 * expected words; again without an error record (same status, nothing built). */
static void test_bad(void **state)
{
    int failures = 0;
    for (size_t i = 0; i < sizeof BAD / sizeof BAD[0]; i++) {
        const bad_case *b = &BAD[i];
        failures += expect_bad_scenario(i, b->what, b->text, origin, NULL, b->path, b->line, b->msg);
    }
    assert_int_equal(failures, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_continuous),    cmocka_unit_test(test_modes_table),
        cmocka_unit_test(test_complex_modes), cmocka_unit_test(test_dampers),
        cmocka_unit_test(test_bad),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
