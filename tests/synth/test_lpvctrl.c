/* The gridded controller (mlpv/lpvctrl.h) and mlpv synthesize on a file, against independent
 * references:
 *  - mlpv_lpvctrl_eval reproduces a multilinear function exactly: a 2-parameter controller
 *    whose matrices at the grid points are M0 + a M1 + b M2 + a b M3 gives that function
 *    inside the grid and its value at the clamped point outside (to round-off, 1e-14
 *    relative: a handful of additions of O(1) terms);
 *  - controller.json read back by the mlpv-lpv reader (what mlpv analyze does) holds the
 *    library's A_K bit for bit, and its frozen eigenvalues (mlpv_lpvsys_frozen_analysis) are
 *    those of the library's A_K (mlpv_mat_eig) to round-off;
 *  - mlpv synthesize on tests/cli/data/lpv_small_plant.json (the small plant of
 *    test_lpvsyn_of.c, read back and compared entry for entry) finds the library call's
 *    gamma and gamma_opt to 1e-9 relative (the same computation: only the JSON digits
 *    could differ, and they are 17). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "mlpv/lpv_file.h"
#include "mlpv/lpvctrl.h"

/* q'' = -1.5 q - 0.2 q' + w1 + u, z = [q; u], y = q + w2 (test_lpvsyn_of.c small_plant). */
static void small_plant(mlpv_lpvsys *s)
{
    int c[1] = {1};
    mlpv_error err;
    assert_int_equal(mlpv_lpvsys_alloc(s, 1, c, 2, 3, 3, 0, &err), MLPV_OK);
    s->param[0].values[0] = 0.5;
    const double A[4] = {0, -1.5, 1, -0.2};
    memcpy(s->A, A, sizeof A);
    s->B[1] = 1, s->B[5] = 1;       /* B1 = [0 0; 1 0], B2 = [0; 1] */
    s->C[0] = 1, s->C[2] = 1;       /* C1 = [1 0; 0 0], C2 = [1 0] */
    s->D[1 + 3 * 2] = 1;            /* D12 = [0; 1] */
    s->D[2 + 3 * 1] = 1;            /* D21 = [0 1] */
    s->partition[0] = 2, s->partition[1] = 1, s->partition[2] = 2, s->partition[3] = 1;
}

/* The small plant on rho in [0, 1] (A21 = -(1 + rho)), 5 points, |rho'| <= 0.5, basis [1, rho]
 * (test_lpvsyn_of.c): a certified controller that depends on rho'. */
static void gridded_plant(mlpv_lpvsys *s)
{
    mlpv_lpvsys one;
    small_plant(&one);
    int c[1] = {5};
    mlpv_error err;
    assert_int_equal(mlpv_lpvsys_alloc(s, 1, c, 2, 3, 3, 2, &err), MLPV_OK);
    s->param[0].rate[0] = -0.5, s->param[0].rate[1] = 0.5;
    for (int k = 0; k < 5; k++) {
        double rho = k / 4.0;
        s->param[0].values[k] = rho;
        memcpy(s->A + 4 * k, one.A, 4 * sizeof *s->A), memcpy(s->B + 6 * k, one.B, 6 * sizeof *s->B);
        memcpy(s->C + 6 * k, one.C, 6 * sizeof *s->C), memcpy(s->D + 9 * k, one.D, 9 * sizeof *s->D);
        s->A[4 * k + 1] = -(1 + rho);
        s->basis[2 * k] = 1, s->basis[2 * k + 1] = rho, s->grad[2 * k] = 0, s->grad[2 * k + 1] = 1;
    }
    memcpy(s->partition, one.partition, sizeof s->partition);
    mlpv_lpvsys_clear(&one);
}

/* Entry e of the multilinear test function at (a, b): M0 + a M1 + b M2 + a b M3 with
 * entries from e (any fixed numbers will do). */
static double bilinear(int which, int e, double a, double b)
{
    double m0 = 1 + which + 0.5 * e, m1 = 0.25 * (e + 1), m2 = -0.75 + 0.1 * e, m3 = 0.3 - 0.05 * which;
    return m0 + a * m1 + b * m2 + a * b * m3;
}

static void test_eval_multilinear(void **state)
{
    (void)state;
    /* a on 3 uneven values, b on 4; nk = 2, ny = 1, nu = 3; the rate term also bilinear */
    mlpv_lpvsys g;
    int cnt[2] = {3, 4};
    mlpv_error err;
    assert_int_equal(mlpv_lpvsys_alloc(&g, 2, cnt, 2, 4, 1, 0, &err), MLPV_OK);
    const double av[3] = {-1, 0.5, 2}, bv[4] = {0, 1, 1.5, 4};
    memcpy(g.param[0].values, av, sizeof av), memcpy(g.param[1].values, bv, sizeof bv);
    g.partition[0] = 1, g.partition[1] = 3, g.partition[2] = 0, g.partition[3] = 1;
    mlpv_lpvsyn_of_result r;
    memset(&r, 0, sizeof r);
    r.npoints = 12, r.nx = 2, r.ny = 1, r.nu = 3, r.nparams = 2, r.rate_dependent = 1;
    r.AK = calloc(12, sizeof *r.AK), r.BK = calloc(12, sizeof *r.BK), r.CK = calloc(12, sizeof *r.CK);
    r.DK = calloc(12, sizeof *r.DK), r.AK_rate = calloc(24, sizeof *r.AK_rate);
    for (int k = 0; k < 12; k++) {
        double a = av[k / 4], b = bv[k % 4];
        mlpv_mat *M[4] = {&r.AK[k], &r.BK[k], &r.CK[k], &r.DK[k]};
        int rows[4] = {2, 2, 3, 3}, cols[4] = {2, 1, 2, 1};
        for (int m = 0; m < 4; m++) {
            assert_int_equal(mlpv_mat_alloc(M[m], rows[m], cols[m], &err), MLPV_OK);
            for (int e = 0; e < rows[m] * cols[m]; e++) MLPV_AT(M[m], e % rows[m], e / rows[m]) = bilinear(m, e, a, b);
        }
        for (int i = 0; i < 2; i++) {
            mlpv_mat *R = &r.AK_rate[k * 2 + i];
            assert_int_equal(mlpv_mat_alloc(R, 2, 2, &err), MLPV_OK);
            for (int e = 0; e < 4; e++) MLPV_AT(R, e % 2, e / 2) = bilinear(4 + i, e, a, b);
        }
    }
    mlpv_lpvctrl c;
    assert_int_equal(mlpv_lpvctrl_from_of(&g, &r, &c, &err), MLPV_OK);
    double worst = 0;
    const double ta[7] = {-3, -1, -0.2, 0.5, 1.7, 2, 9}, tb[7] = {-1, 0, 0.3, 1, 1.25, 3.9, 6};
    const double rate[2] = {0.7, -1.3};
    for (int i = 0; i < 7; i++)
        for (int j = 0; j < 7; j++) {
            double rho[2] = {ta[i], tb[j]}, A[4], B[2], C[6], D[3];
            mlpv_lpvctrl_eval(&c, rho, rate, A, B, C, D);
            double a = fmin(fmax(ta[i], -1), 2), b = fmin(fmax(tb[j], 0), 4); /* clamped */
            double *out[4] = {A, B, C, D};
            int n[4] = {4, 2, 6, 3};
            for (int m = 0; m < 4; m++)
                for (int e = 0; e < n[m]; e++) {
                    double want = bilinear(m, e, a, b);
                    if (m == 0) want += rate[0] * bilinear(4, e, a, b) + rate[1] * bilinear(5, e, a, b);
                    worst = fmax(worst, fabs(out[m][e] - want) / fmax(1, fabs(want)));
                }
        }
    printf("multilinear eval: worst relative error %.3g over 49 points (inside, on and outside the grid)\n", worst);
    assert_true(worst < 1e-14);
    mlpv_lpvctrl_clear(&c);
    mlpv_lpvsyn_of_result_clear(&r);
    mlpv_lpvsys_clear(&g);
}

/* controller.json of the rate-dependent 5-point controller, read back by the reader. */
static void test_json_reads_back(void **state)
{
    (void)state;
    mlpv_lpvsys s;
    gridded_plant(&s);
    mlpv_lpvsyn_options o;
    mlpv_lpvsyn_options_default(&o);
    o.basis = o.ybasis = MLPV_LPVNORM_FILE_BASIS;
    mlpv_lpvsyn_of_result r;
    mlpv_error err;
    assert_int_equal(mlpv_lpvsyn_output_feedback(&s, &o, &r, &err), MLPV_OK);
    assert_int_equal(r.status, MLPV_CERT_CERTIFIED);
    mlpv_lpvctrl c;
    assert_int_equal(mlpv_lpvctrl_from_of(&s, &r, &c, &err), MLPV_OK);
    assert_non_null(c.A_rate);
    char dir[] = "/tmp/test_lpvctrl.XXXXXX", path[200];
    assert_non_null(mkdtemp(dir));
    assert_int_equal(mlpv_lpvctrl_write_json(dir, "gridded plant", &c, &err), MLPV_OK);
    assert_int_equal(mlpv_lpvctrl_write_mat(dir, "gridded plant", &c, &err), MLPV_OK);
    const char *files[2] = {"controller.json", "controller.mat"};
    for (int f = 0; f < 2; f++) {
        snprintf(path, sizeof path, "%s/%s", dir, files[f]);
        mlpv_lpvsys back;
        assert_int_equal(mlpv_lpv_file_read(path, &back, &err), MLPV_OK);
        assert_int_equal(back.npoints, 5), assert_int_equal(back.nx, 2);
        assert_int_equal(back.nu, 1), assert_int_equal(back.ny, 1);
        assert_true(back.param[0].rate[0] == -0.5 && back.param[0].rate[1] == 0.5);
        mlpv_lpvsys_frozen_result fr;
        assert_int_equal(mlpv_lpvsys_frozen_analysis(&back, 0, 1, 0, 1, &fr, &err), MLPV_OK);
        double worst = 0;
        for (int k = 0; k < 5; k++) {
            for (int e = 0; e < 4; e++) assert_true(back.A[4 * k + e] == MLPV_AT(&r.AK[k], e % 2, e / 2));
            assert_true(back.B[2 * k] == MLPV_AT(&r.BK[k], 0, 0) && back.D[k] == MLPV_AT(&r.DK[k], 0, 0));
            double re[2], im[2];
            assert_int_equal(mlpv_mat_eig(&r.AK[k], re, im, &err), MLPV_OK);
            for (int a = 0; a < 2; a++) { /* each library eigenvalue among the read-back ones */
                double best = INFINITY;
                for (int b = 0; b < 2; b++)
                    best = fmin(best, hypot(re[a] - fr.re[2 * k + b], im[a] - fr.im[2 * k + b]));
                worst = fmax(worst, best / hypot(re[a], im[a]));
            }
        }
        printf("%s: A_K read back bit for bit; eigenvalues agree to %.3g relative\n", files[f], worst);
        assert_true(worst <= 1e-13);
        mlpv_lpvsys_frozen_result_clear(&fr);
        mlpv_lpvsys_clear(&back);
        unlink(path);
    }
    rmdir(dir);
    mlpv_lpvctrl_clear(&c);
    mlpv_lpvsyn_of_result_clear(&r);
    mlpv_lpvsys_clear(&s);
}

/* The number after "key": in synthesize.json (cJSON prints "key":<TAB>value). */
static double json_number(const char *text, const char *key)
{
    char pat[64];
    snprintf(pat, sizeof pat, "\"%s\":", key);
    const char *p = strstr(text, pat);
    return p ? strtod(p + strlen(pat), NULL) : NAN;
}

static void test_cli_equals_library(void **state)
{
    (void)state;
    const char *src = getenv("MLPV_SOURCE_DIR"), *bin = getenv("MLPV_BINARY_DIR");
    if (!src || !bin) skip();
    char file[1024], cmd[3000], out[200];
    snprintf(file, sizeof file, "%s/tests/cli/data/lpv_small_plant.json", src);
    mlpv_lpvsys s, ref;
    mlpv_error err;
    assert_int_equal(mlpv_lpv_file_read(file, &s, &err), MLPV_OK);
    small_plant(&ref); /* the file holds exactly the test's plant */
    assert_int_equal(s.nx, ref.nx), assert_int_equal(s.nu, ref.nu), assert_int_equal(s.ny, ref.ny);
    assert_memory_equal(s.partition, ref.partition, sizeof s.partition);
    assert_memory_equal(s.A, ref.A, 4 * sizeof *s.A), assert_memory_equal(s.B, ref.B, 6 * sizeof *s.B);
    assert_memory_equal(s.C, ref.C, 6 * sizeof *s.C), assert_memory_equal(s.D, ref.D, 9 * sizeof *s.D);
    mlpv_lpvsyn_options o;
    mlpv_lpvsyn_options_default(&o);
    mlpv_lpvsyn_of_result r;
    assert_int_equal(mlpv_lpvsyn_output_feedback(&ref, &o, &r, &err), MLPV_OK);
    assert_int_equal(r.status, MLPV_CERT_CERTIFIED);
    char dir[] = "/tmp/test_lpvctrl_cli.XXXXXX";
    assert_non_null(mkdtemp(dir));
    snprintf(out, sizeof out, "%s/run", dir);
    snprintf(cmd, sizeof cmd, "'%s/mlpv' synthesize '%s' -o '%s' -q", bin, file, out);
    assert_int_equal(system(cmd), 0);
    snprintf(cmd, sizeof cmd, "%s/synthesize.json", out);
    FILE *f = fopen(cmd, "r");
    assert_non_null(f);
    static char text[1 << 16];
    size_t n = fread(text, 1, sizeof text - 1, f);
    text[n] = 0;
    fclose(f);
    double g = json_number(text, "gamma"), gopt = json_number(text, "gamma_opt");
    printf("mlpv synthesize: gamma %.10g gamma_opt %.10g; library: %.10g %.10g\n", g, gopt, r.gamma, r.gamma_opt);
    assert_true(fabs(g / r.gamma - 1) <= 1e-9 && fabs(gopt / r.gamma_opt - 1) <= 1e-9);
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
    mlpv_lpvsyn_of_result_clear(&r);
    mlpv_lpvsys_clear(&ref);
    mlpv_lpvsys_clear(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_eval_multilinear),
        cmocka_unit_test(test_json_reads_back),
        cmocka_unit_test(test_cli_equals_library),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
