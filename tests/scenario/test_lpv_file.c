/* mlpv-lpv files as input (SPEC "Generic LPV systems"): format 2 JSON (the LPVTools example
 * in examples/lpv_grid_analysis.json) read entry for entry; the same system written here as a
 * MAT file with matio in the documented layout and read back identical; format 1 with and
 * without a speed axis (parameters, rates); malformed files rejected with a message naming
 * the variable and the grid point, never a crash (the fuzz harness tests/fuzz/fuzz_lpv_file.c
 * goes further). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <matio.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "mlpv/lpv_file.h"

static char *example_path(const char *name)
{
    const char *src = getenv("MLPV_SOURCE_DIR");
    static char buf[2048];
    snprintf(buf, sizeof buf, "%s/examples/%s", src ? src : "../..", name);
    return buf;
}

static void read_example(mlpv_lpvsys *s)
{
    mlpv_error err;
    mlpv_status st = mlpv_lpv_file_read(example_path("lpv_grid_analysis.json"), s, &err);
    if (st) printf("%s\n", err.message);
    assert_int_equal(st, MLPV_OK);
}

static void test_format2_json(void **state)
{
    (void)state;
    mlpv_lpvsys s;
    read_example(&s);
    assert_int_equal(s.format_version, 2);
    assert_int_equal(s.nparams, 1);
    assert_string_equal(s.param[0].name, "delta");
    assert_int_equal(s.npoints, 10);
    assert_int_equal(s.nx, 2);
    assert_int_equal(s.nu, 1);
    assert_int_equal(s.ny, 1);
    assert_true(s.param[0].rate[0] == -0.2 && s.param[0].rate[1] == 0.2);
    assert_int_equal(s.nbasis, 4);
    assert_string_equal(s.bname[3], "delta^3");
    for (int k = 0; k < 10; k++) {
        double d = s.param[0].values[k];
        assert_true(fabs(d - (-1 + 2.0 * k / 9)) < 1e-15);
        assert_true(s.B[2 * k + 1] == d && s.C[2 * k] == d && s.C[2 * k + 1] == -1);
        assert_true(s.A[4 * k] == -1 && s.A[4 * k + 1] == 0 && s.A[4 * k + 3] == -1);
        assert_true(fabs(s.basis[4 * k + 2] - d * d) < 1e-15);
        assert_true(fabs(s.grad[4 * k + 3] - 3 * d * d) < 1e-15);
    }
    assert_int_equal(s.partition[0], -1);
    mlpv_lpvsys_clear(&s);
}

static matvar_t *dbl(const char *name, size_t r, size_t c, size_t p, const double *d)
{
    size_t dims[3] = {r, c, p};
    return Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, p ? 3 : 2, dims, (void *)d, 0);
}

static matvar_t *str(const char *name, const char *text)
{
    size_t dims[2] = {1, strlen(text)};
    return Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UINT8, 2, dims, (void *)text, 0);
}

static matvar_t *cell(const char *name, matvar_t **items, size_t n)
{
    size_t dims[2] = {1, n};
    matvar_t *v = Mat_VarCreate(name, MAT_C_CELL, MAT_T_CELL, 2, dims, NULL, 0);
    for (size_t i = 0; i < n; i++) Mat_VarSetCell(v, (int)i, items[i]);
    return v;
}

static void put(mat_t *m, matvar_t *v)
{
    assert_non_null(v);
    assert_int_equal(Mat_VarWrite(m, v, MAT_COMPRESSION_NONE), 0);
    Mat_VarFree(v);
}

/* The layout of docs/guide.md, as a MATLAB user would save it. */
static void write_mat(const mlpv_lpvsys *s, const char *path)
{
    mat_t *m = Mat_CreateVer(path, NULL, MAT_FT_MAT5);
    assert_non_null(m);
    int N = s->npoints, nb = s->nbasis;
    double one = 2, rates[2] = {s->param[0].rate[0], s->param[0].rate[1]};
    put(m, dbl("format_version", 1, 1, 0, &one));
    put(m, str("format", "mlpv-lpv"));
    put(m, dbl("A", 2, 2, (size_t)N, s->A));
    put(m, dbl("B", 2, 1, (size_t)N, s->B));
    put(m, dbl("C", 1, 2, (size_t)N, s->C));
    put(m, dbl("D", 1, 1, (size_t)N, s->D));
    matvar_t *pv[1] = {dbl("", 1, (size_t)N, 0, s->param[0].values)};
    put(m, cell("parameter_values", pv, 1));
    matvar_t *pn[1] = {str("", "delta")};
    put(m, cell("parameter_names", pn, 1));
    put(m, dbl("parameter_rates", 1, 2, 0, rates));
    double *bv = malloc((size_t)N * nb * sizeof *bv), *bg = malloc((size_t)N * nb * sizeof *bg);
    for (int k = 0; k < N; k++)
        for (int b = 0; b < nb; b++) {
            bv[k + b * N] = s->basis[k * nb + b];
            bg[k + b * N] = s->grad[k * nb + b]; /* one parameter: npoints x nb x 1 */
        }
    put(m, dbl("basis_values", (size_t)N, (size_t)nb, 0, bv));
    put(m, dbl("basis_gradients", (size_t)N, (size_t)nb, 1, bg));
    matvar_t *bn[4];
    for (int b = 0; b < nb; b++) bn[b] = str("", s->bname[b]);
    put(m, cell("basis_names", bn, (size_t)nb));
    Mat_Close(m);
    free(bv), free(bg);
}

static void test_format2_mat_same_as_json(void **state)
{
    (void)state;
    mlpv_lpvsys s, t;
    read_example(&s);
    char path[] = "lpv_file_test.mat";
    write_mat(&s, path);
    mlpv_error err;
    mlpv_status st = mlpv_lpv_file_read(path, &t, &err);
    if (st) printf("%s\n", err.message);
    assert_int_equal(st, MLPV_OK);
    assert_int_equal(mlpv_lpv_file_detect(path), 1);
    assert_int_equal(t.npoints, s.npoints);
    assert_int_equal(t.nbasis, s.nbasis);
    assert_string_equal(t.param[0].name, "delta");
    assert_true(t.param[0].rate[1] == 0.2);
    assert_memory_equal(t.A, s.A, 4 * 10 * sizeof(double));
    assert_memory_equal(t.B, s.B, 2 * 10 * sizeof(double));
    assert_memory_equal(t.C, s.C, 2 * 10 * sizeof(double));
    assert_memory_equal(t.basis, s.basis, 40 * sizeof(double));
    assert_memory_equal(t.grad, s.grad, 40 * sizeof(double));
    assert_memory_equal(t.param[0].values, s.param[0].values, 10 * sizeof(double));
    assert_string_equal(t.bname[2], "delta^2");
    mlpv_lpvsys_clear(&t);
    /* a truncated MAT file: a clear error, no crash */
    FILE *f = fopen(path, "r+b");
    assert_non_null(f);
    assert_int_equal(ftruncate(fileno(f), 300), 0);
    fclose(f);
    assert_int_not_equal(mlpv_lpv_file_read(path, &t, &err), MLPV_OK);
    printf("truncated MAT: %s\n", err.message);
    mlpv_lpvsys_clear(&t);
    unlink(path);
    mlpv_lpvsys_clear(&s);
}

static const char *V1 =
    "{\"format\": \"mlpv-lpv\", \"format_version\": 1, \"npoints\": 4, \"nx\": 1, \"nu\": 1,"
    " \"ny\": 1, \"grid\": {\"positions\": [0, 5], \"speeds\": [10, 20]},"
    " \"A\": [[[-1]], [[-2]], [[-3]], [[-4]]], \"B\": [[[1]], [[1]], [[1]], [[1]]],"
    " \"C\": [[[1]], [[1]], [[1]], [[1]]], \"D\": [[[0]], [[0]], [[0]], [[0]]],"
    " \"states\": [\"q1\"], \"inputs\": [\"d1\"], \"outputs\": [\"w@10\"]}";

static void test_format1(void **state)
{
    (void)state;
    mlpv_lpvsys s;
    mlpv_error err;
    assert_int_equal(mlpv_lpv_file_parse_json(V1, strlen(V1), "v1", &s, &err), MLPV_OK);
    assert_int_equal(s.nparams, 2);
    assert_string_equal(s.param[0].name, "position");
    assert_string_equal(s.param[1].name, "speed");
    /* the position moves at one of the speeds; the speed is constant */
    assert_true(s.param[0].rate[0] == 10 && s.param[0].rate[1] == 20);
    assert_true(s.param[1].rate[0] == 0 && s.param[1].rate[1] == 0);
    assert_true(s.A[3] == -4); /* point 3 = position 5, speed 20 (position-major) */
    double rho[2];
    mlpv_lpvsys_point(&s, 3, rho);
    assert_true(rho[0] == 5 && rho[1] == 20);
    assert_string_equal(s.yname[0], "w@10");
    mlpv_lpvsys_clear(&s);
}

/* Malformed: (text, what the message must name). */
static void test_malformed(void **state)
{
    (void)state;
    struct {
        const char *text, *needle;
    } cases[] = {
        {"{\"format\": \"mlpv-lpv\", \"format_version\": 3}", "format_version"},
        {"{\"format\": \"other\"}", "not an mlpv-lpv file"},
        {"{\"format\": \"mlpv-lpv\", \"format_version\": 2, \"parameters\": [{\"name\": \"a\","
         " \"values\": [0, 1]}], \"A\": [[[-1]], [[-1, 2]]], \"B\": [[[1]], [[1]]], \"C\": [[[1]],"
         " [[1]]], \"D\": [[[0]], [[0]]]}",
         "A at point 2 (a = 1), row 1 must have 1 entries"},
        {"{\"format\": \"mlpv-lpv\", \"format_version\": 2, \"parameters\": [{\"name\": \"a\","
         " \"values\": [0, 1]}], \"A\": [[[-1]], [[-1]]], \"B\": [[[1]], [[1]]], \"C\": [[[1]],"
         " [[null]]], \"D\": [[[0]], [[0]]]}",
         "C at point 2 (a = 1), entry (1, 1) is not a finite number"},
        {"{\"format\": \"mlpv-lpv\", \"format_version\": 2, \"parameters\": [{\"name\": \"a\","
         " \"values\": [1, 0]}], \"A\": [[[-1]], [[-1]]], \"B\": [[[1]], [[1]]], \"C\": [[[1]],"
         " [[1]]], \"D\": [[[0]], [[0]]]}",
         "values[1] = 0 is not above the one before"},
        {"{\"format\": \"mlpv-lpv\", \"format_version\": 2, \"parameters\": [{\"name\": \"a\","
         " \"values\": [0, 1], \"rate\": [1, -1]}], \"A\": [[[-1]], [[-1]]], \"B\": [[[1]], [[1]]],"
         " \"C\": [[[1]], [[1]]], \"D\": [[[0]], [[0]]]}",
         "parameters[0].rate [1, -1] is not ordered"},
        {"{\"format\": \"mlpv-lpv\", \"format_version\": 2, \"parameters\": [{\"name\": \"a\","
         " \"values\": [0, 1]}], \"A\": [[[-1]]], \"B\": [[[1]], [[1]]], \"C\": [[[1]], [[1]]],"
         " \"D\": [[[0]], [[0]]]}",
         "\"A\" must be an array of 2 matrices"},
        {"{\"format\": \"mlpv-lpv\", \"format_version\": 2, \"parameters\": [{\"name\": \"a\","
         " \"values\": [0, 1]}], \"A\": [[[-1]], [[-1]]], \"B\": [[[1]], [[1]]], \"C\": [[[1]],"
         " [[1]]], \"D\": [[[0]], [[0]]], \"basis\": {\"names\": [\"f\"], \"values\": [[1], [\"x\"]],"
         " \"gradients\": [[[0]], [[0]]]}}",
         "at point 2 (a = 1): basis.values[1][0] is not a finite number"},
        {"{\"format\": \"mlpv-lpv\", \"format_version\": 2, \"parameters\": [{\"name\": \"a\","
         " \"values\": [0]}], \"A\": [[[-1]]], \"B\": [[[1]]], \"C\": [[[1]]], \"D\": [[[0]]],"
         " \"partition\": {\"disturbances\": 1, \"controls\": 1, \"performance\": 1,"
         " \"measurements\": 0}}",
         "partition"},
        {"{\"format\": \"mlpv-lpv\", \"format_version\": 1, \"npoints\": 3, \"nx\": 1, \"nu\": 1,"
         " \"ny\": 1, \"grid\": {\"positions\": [0, 5]}}",
         "do not make npoints = 3"},
        {"{\"format\": \"mlpv-lpv\", \"format_version\": 2, \"parameters\": [{\"name\": \"a\","
         " \"values\": [0, 1", "not valid JSON"},
        /* C1 controls (U+009B is a CSI on some terminals) in names, as C0 ones */
        {"{\"format\": \"mlpv-lpv\", \"format_version\": 2, \"parameters\": [{\"name\": \"a\","
         " \"values\": [0]}], \"A\": [[[-1]]], \"B\": [[[1]]], \"C\": [[[1]]], \"D\": [[[0]]],"
         " \"states\": [\"x\\u009b2J\"]}",
         "states[0] has a control character"},
        {"{\"format\": \"mlpv-lpv\", \"format_version\": 2, \"parameters\": [{\"name\": \"a\\u009b2J\","
         " \"values\": [0]}], \"A\": [[[-1]]], \"B\": [[[1]]], \"C\": [[[1]]], \"D\": [[[0]]]}",
         "name"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        mlpv_lpvsys s;
        mlpv_error err;
        mlpv_error_clear(&err);
        mlpv_status st = mlpv_lpv_file_parse_json(cases[i].text, strlen(cases[i].text), "bad.json",
                                                  &s, &err);
        printf("case %zu: %s\n", i, err.message);
        assert_int_equal(st, MLPV_ESCENARIO);
        assert_non_null(strstr(err.message, "bad.json"));
        assert_non_null(strstr(err.message, cases[i].needle));
        assert_null(s.A); /* nothing left allocated */
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_format2_json),
        cmocka_unit_test(test_format2_mat_same_as_json),
        cmocka_unit_test(test_format1),
        cmocka_unit_test(test_malformed),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
