/* Lyapunov solver: residuals on random systems, singular equations, the frozen P > 0 test. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "mlpv/lyap.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* Tiny reproducible RNG (splitmix64), uniform in [-1, 1). */
static double urand(uint64_t *st)
{
    uint64_t z = (*st += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return (double)(z >> 11) / 9007199254740992.0 * 2.0 - 1.0;
}

static double frob(const mlpv_mat *a)
{
    double s = 0;
    for (int j = 0; j < a->cols; j++)
        for (int i = 0; i < a->rows; i++)
            s += MLPV_AT(a, i, j) * MLPV_AT(a, i, j);
    return sqrt(s);
}

/* Random A made stable by a shift of its spectral abscissa. */
static void random_stable(mlpv_mat *A, int n, uint64_t *st)
{
    assert_int_equal(mlpv_mat_alloc(A, n, n, NULL), MLPV_OK);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            MLPV_AT(A, i, j) = urand(st);
    double re[64], im[64], a = -INFINITY;
    assert_int_equal(mlpv_mat_eig(A, re, im, NULL), MLPV_OK);
    for (int i = 0; i < n; i++)
        a = fmax(a, re[i]);
    for (int i = 0; i < n; i++)
        MLPV_AT(A, i, i) -= a + 0.1 + 0.5 * fabs(urand(st));
}

/* ||op(A) X + X op(A)' + Q||_F / (2 ||A||_F ||X||_F + ||Q||_F). */
static double rel_residual(char trans, const mlpv_mat *A, const mlpv_mat *X, const mlpv_mat *Q)
{
    int n = A->rows;
    mlpv_mat R;
    assert_int_equal(mlpv_mat_copy(&R, Q, NULL), MLPV_OK);
    char t1 = trans == 'N' ? 'N' : 'T', t2 = trans == 'N' ? 'T' : 'N';
    assert_int_equal(mlpv_mat_gemm(t1, 'N', 1.0, A, X, 1.0, &R, NULL), MLPV_OK);
    assert_int_equal(mlpv_mat_gemm('N', t2, 1.0, X, A, 1.0, &R, NULL), MLPV_OK);
    double r = frob(&R) / (2 * frob(A) * frob(X) + frob(Q));
    (void)n;
    mlpv_mat_clear(&R);
    return r;
}

static void test_residual_random(void **state)
{
    (void)state;
    uint64_t st = 42;
    double worst = 0;
    for (int trial = 0; trial < 20; trial++) {
        int n = 1 + trial * 3 % 40;
        mlpv_mat A, Q, X, G;
        random_stable(&A, n, &st);
        /* Q = G G' + I: symmetric positive definite. */
        assert_int_equal(mlpv_mat_alloc(&G, n, n, NULL), MLPV_OK);
        assert_int_equal(mlpv_mat_alloc(&Q, n, n, NULL), MLPV_OK);
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++)
                MLPV_AT(&G, i, j) = urand(&st);
        assert_int_equal(mlpv_mat_gemm('N', 'T', 1.0, &G, &G, 0.0, &Q, NULL), MLPV_OK);
        for (int i = 0; i < n; i++)
            MLPV_AT(&Q, i, i) += 1.0;
        for (int t = 0; t < 2; t++) {
            char trans = t ? 'T' : 'N';
            assert_int_equal(mlpv_lyap_solve(trans, &A, &Q, &X, NULL), MLPV_OK);
            double r = rel_residual(trans, &A, &X, &Q);
            /* Bartels-Stewart is backward stable: residual <= c n eps (2||A|| ||X|| + ||Q||). */
            assert_true(r <= 10.0 * n * DBL_EPSILON);
            if (r > worst) worst = r;
            for (int j = 0; j < n; j++)
                for (int i = 0; i < n; i++)
                    assert_true(MLPV_AT(&X, i, j) == MLPV_AT(&X, j, i));
            mlpv_mat_clear(&X);
        }
        mlpv_mat_clear(&A);
        mlpv_mat_clear(&Q);
        mlpv_mat_clear(&G);
    }
    printf("# lyap: worst relative residual %.3g (bound 10 n eps)\n", worst);
}

static void test_scalar_closed_form(void **state)
{
    (void)state;
    /* a x + x a + q = 0  ->  x = -q / (2a). */
    mlpv_mat A, Q, X;
    assert_int_equal(mlpv_mat_alloc(&A, 1, 1, NULL), MLPV_OK);
    assert_int_equal(mlpv_mat_alloc(&Q, 1, 1, NULL), MLPV_OK);
    A.data[0] = -3.0;
    Q.data[0] = 2.0;
    assert_int_equal(mlpv_lyap_solve('N', &A, &Q, &X, NULL), MLPV_OK);
    assert_true(fabs(X.data[0] - 1.0 / 3.0) < 1e-15);
    mlpv_mat_clear(&A);
    mlpv_mat_clear(&Q);
    mlpv_mat_clear(&X);
}

static void test_singular(void **state)
{
    (void)state;
    /* Eigenvalues +-1: lambda_1 + lambda_2 = 0, the equation has no unique solution. */
    mlpv_mat A, Q, X;
    mlpv_error e;
    assert_int_equal(mlpv_mat_alloc(&A, 2, 2, NULL), MLPV_OK);
    assert_int_equal(mlpv_mat_alloc(&Q, 2, 2, NULL), MLPV_OK);
    MLPV_AT(&A, 0, 0) = 1.0;
    MLPV_AT(&A, 1, 1) = -1.0;
    MLPV_AT(&Q, 0, 0) = MLPV_AT(&Q, 1, 1) = 1.0;
    mlpv_error_clear(&e);
    assert_int_equal(mlpv_lyap_solve('N', &A, &Q, &X, &e), MLPV_ENUMERIC);
    assert_non_null(strstr(e.message, "singular"));
    mlpv_mat_clear(&X);
    mlpv_mat_clear(&A);
    mlpv_mat_clear(&Q);
}

static void test_check(void **state)
{
    (void)state;
    mlpv_mat A;
    int pd = -1;
    double mn = 0;
    /* Damped oscillator: Hurwitz -> P > 0. */
    assert_int_equal(mlpv_mat_alloc(&A, 2, 2, NULL), MLPV_OK);
    MLPV_AT(&A, 0, 1) = 1.0;
    MLPV_AT(&A, 1, 0) = -4.0;
    MLPV_AT(&A, 1, 1) = -0.04; /* 1% damping */
    assert_int_equal(mlpv_lyap_check(&A, &pd, &mn, NULL), MLPV_OK);
    assert_int_equal(pd, 1);
    assert_true(mn > 0);
    /* Undamped: singular equation -> no certificate, not an error. */
    MLPV_AT(&A, 1, 1) = 0.0;
    assert_int_equal(mlpv_lyap_check(&A, &pd, &mn, NULL), MLPV_OK);
    assert_int_equal(pd, 0);
    /* Negative damping: P indefinite. */
    MLPV_AT(&A, 1, 1) = 0.1;
    assert_int_equal(mlpv_lyap_check(&A, &pd, &mn, NULL), MLPV_OK);
    assert_int_equal(pd, 0);
    assert_true(mn < 0);
    mlpv_mat_clear(&A);
}

/* A frozen bridge: 100 modes w_k = 4 pi k^2 (up to 1.3e5 rad/s), 2% damping, states (q, q').
 * Entries 1 and w^2 side by side: without balancing dtrsyl saw a false near-singularity. */
static void test_modal_badly_scaled(void **state)
{
    (void)state;
    enum { M = 100, N = 2 * M };
    mlpv_mat A, Q, X;
    int pd = 0;
    double mn = 0;
    assert_int_equal(mlpv_mat_alloc(&A, N, N, NULL), MLPV_OK);
    assert_int_equal(mlpv_mat_alloc(&Q, N, N, NULL), MLPV_OK);
    for (int k = 0; k < M; k++) {
        double w = 4 * 3.14159265358979 * (k + 1) * (k + 1);
        MLPV_AT(&A, k, M + k) = 1.0;
        MLPV_AT(&A, M + k, k) = -w * w;
        MLPV_AT(&A, M + k, M + k) = -0.04 * w;
    }
    for (int i = 0; i < N; i++)
        MLPV_AT(&Q, i, i) = 1.0;
    assert_int_equal(mlpv_lyap_check(&A, &pd, &mn, NULL), MLPV_OK);
    assert_int_equal(pd, 1);
    assert_true(mn > 0);
    assert_int_equal(mlpv_lyap_solve('T', &A, &Q, &X, NULL), MLPV_OK);
    double r = rel_residual('T', &A, &X, &Q);
    printf("# lyap: modal n = %d, relative residual %.3g\n", N, r);
    assert_true(r <= 10.0 * N * DBL_EPSILON);
    mlpv_mat_clear(&A);
    mlpv_mat_clear(&Q);
    mlpv_mat_clear(&X);
}

static void test_bad_args(void **state)
{
    (void)state;
    mlpv_mat A, Q, X, R;
    mlpv_error e;
    int pd;
    assert_int_equal(mlpv_mat_alloc(&A, 2, 2, NULL), MLPV_OK);
    assert_int_equal(mlpv_mat_alloc(&Q, 2, 2, NULL), MLPV_OK);
    assert_int_equal(mlpv_mat_alloc(&R, 2, 3, NULL), MLPV_OK);
    MLPV_AT(&A, 0, 0) = MLPV_AT(&A, 1, 1) = -1.0;
    assert_int_equal(mlpv_lyap_solve('N', NULL, &Q, &X, &e), MLPV_EINVAL);
    assert_true(strlen(e.message) > 0);
    assert_int_equal(mlpv_lyap_solve('N', &A, &Q, NULL, &e), MLPV_EINVAL);
    assert_int_equal(mlpv_lyap_solve('X', &A, &Q, &X, &e), MLPV_EINVAL);
    assert_int_equal(mlpv_lyap_solve('N', &R, &Q, &X, &e), MLPV_EINVAL);
    assert_non_null(strstr(e.message, "square"));
    assert_int_equal(mlpv_lyap_solve('N', &A, &R, &X, &e), MLPV_EINVAL);
    MLPV_AT(&Q, 0, 1) = 1.0; /* not symmetric */
    assert_int_equal(mlpv_lyap_solve('N', &A, &Q, &X, &e), MLPV_EINVAL);
    assert_non_null(strstr(e.message, "symmetric"));
    MLPV_AT(&Q, 0, 1) = 0.0;
    MLPV_AT(&A, 1, 0) = NAN;
    assert_int_equal(mlpv_lyap_solve('N', &A, &Q, &X, &e), MLPV_EINVAL);
    assert_non_null(strstr(e.message, "finite"));
    assert_int_equal(mlpv_lyap_check(&A, &pd, NULL, &e), MLPV_EINVAL);
    assert_int_equal(mlpv_lyap_check(&A, NULL, NULL, &e), MLPV_EINVAL);
    mlpv_mat_clear(&X);
    mlpv_mat_clear(&A);
    mlpv_mat_clear(&Q);
    mlpv_mat_clear(&R);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_residual_random),    cmocka_unit_test(test_scalar_closed_form),
        cmocka_unit_test(test_singular),           cmocka_unit_test(test_check),
        cmocka_unit_test(test_modal_badly_scaled), cmocka_unit_test(test_bad_args),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
