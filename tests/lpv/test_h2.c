/* H2 norm against closed forms; infinite cases; argument checks. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "mlpv/norms.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static double rel(double a, double b)
{
    return fabs(a - b) / fabs(b);
}

static void test_first_order(void **state)
{
    (void)state;
    double worst = 0;
    const double as[] = {1e-3, 0.5, 1.0, 7.0, 1e4};
    for (int k = 0; k < 5; k++) {
        mlpv_ss sys;
        double h2;
        assert_int_equal(mlpv_ss_alloc(&sys, 1, 1, 1, NULL), MLPV_OK);
        MLPV_AT(&sys.A, 0, 0) = -as[k];
        MLPV_AT(&sys.B, 0, 0) = 1.0;
        MLPV_AT(&sys.C, 0, 0) = 1.0;
        assert_int_equal(mlpv_h2_norm(&sys, &h2, NULL), MLPV_OK);
        double r = rel(h2, 1.0 / sqrt(2.0 * as[k])); /* 1/(s+a) */
        assert_true(r < 1e-8);
        worst = fmax(worst, r);
        mlpv_ss_clear(&sys);
    }
    printf("# h2 first order: worst relative error %.3g\n", worst);
}

/* w^2 / (s^2 + 2 z w s + w^2): ||G||_2^2 = w / (4 z). */
static void test_second_order(void **state)
{
    (void)state;
    double worst = 0;
    const double zs[] = {0.001, 0.01, 0.02, 0.05, 0.3, 0.9, 2.0};
    const double ws[] = {0.1, 1.0, 12.6, 600.0};
    for (int a = 0; a < 7; a++)
        for (int b = 0; b < 4; b++) {
            double z = zs[a], w = ws[b], h2;
            mlpv_ss sys;
            assert_int_equal(mlpv_ss_alloc(&sys, 2, 1, 1, NULL), MLPV_OK);
            MLPV_AT(&sys.A, 0, 1) = 1.0;
            MLPV_AT(&sys.A, 1, 0) = -w * w;
            MLPV_AT(&sys.A, 1, 1) = -2 * z * w;
            MLPV_AT(&sys.B, 1, 0) = w * w;
            MLPV_AT(&sys.C, 0, 0) = 1.0;
            assert_int_equal(mlpv_h2_norm(&sys, &h2, NULL), MLPV_OK);
            double r = rel(h2 * h2, w / (4 * z));
            assert_true(r < 1e-8);
            worst = fmax(worst, r);
            mlpv_ss_clear(&sys);
        }
    printf("# h2 second order: worst relative error of H2^2 %.3g\n", worst);
}

/* Two decoupled channels: H2^2 adds up (MIMO trace). */
static void test_mimo_sum(void **state)
{
    (void)state;
    mlpv_ss sys;
    double h2;
    assert_int_equal(mlpv_ss_alloc(&sys, 2, 2, 2, NULL), MLPV_OK);
    MLPV_AT(&sys.A, 0, 0) = -1.0;
    MLPV_AT(&sys.A, 1, 1) = -4.0;
    MLPV_AT(&sys.B, 0, 0) = MLPV_AT(&sys.B, 1, 1) = 1.0;
    MLPV_AT(&sys.C, 0, 0) = MLPV_AT(&sys.C, 1, 1) = 1.0;
    assert_int_equal(mlpv_h2_norm(&sys, &h2, NULL), MLPV_OK);
    assert_true(rel(h2 * h2, 0.5 + 0.125) < 1e-12);
    mlpv_ss_clear(&sys);
}

/* 100 decoupled modes w_k^2/(s^2 + 2 z w_k s + w_k^2), one input and output each, w_k up to
 * 1.3e5 rad/s (a frozen bridge's spread): H2^2 = sum_k w_k / (4 z). */
static void test_modal_spread(void **state)
{
    (void)state;
    enum { M = 100 };
    mlpv_ss sys;
    double h2, ref = 0, z = 0.02;
    assert_int_equal(mlpv_ss_alloc(&sys, 2 * M, M, M, NULL), MLPV_OK);
    for (int k = 0; k < M; k++) {
        double w = 4 * 3.14159265358979 * (k + 1) * (k + 1);
        MLPV_AT(&sys.A, k, M + k) = 1.0;
        MLPV_AT(&sys.A, M + k, k) = -w * w;
        MLPV_AT(&sys.A, M + k, M + k) = -2 * z * w;
        MLPV_AT(&sys.B, M + k, k) = w * w;
        MLPV_AT(&sys.C, k, k) = 1.0;
        ref += w / (4 * z);
    }
    assert_int_equal(mlpv_h2_norm(&sys, &h2, NULL), MLPV_OK);
    printf("# h2 modal spread: relative error of H2^2 %.3g\n", rel(h2 * h2, ref));
    assert_true(rel(h2 * h2, ref) < 1e-8);
    mlpv_ss_clear(&sys);
}

static void test_infinite(void **state)
{
    (void)state;
    mlpv_ss sys;
    double h2 = 0;
    assert_int_equal(mlpv_ss_alloc(&sys, 1, 1, 1, NULL), MLPV_OK);
    MLPV_AT(&sys.A, 0, 0) = -1.0;
    MLPV_AT(&sys.B, 0, 0) = MLPV_AT(&sys.C, 0, 0) = 1.0;
    MLPV_AT(&sys.D, 0, 0) = 1e-3; /* direct feedthrough */
    assert_int_equal(mlpv_h2_norm(&sys, &h2, NULL), MLPV_OK);
    assert_true(isinf(h2) && h2 > 0);
    MLPV_AT(&sys.D, 0, 0) = 0;
    MLPV_AT(&sys.A, 0, 0) = 0.5; /* unstable */
    assert_int_equal(mlpv_h2_norm(&sys, &h2, NULL), MLPV_OK);
    assert_true(isinf(h2) && h2 > 0);
    MLPV_AT(&sys.A, 0, 0) = 0.0; /* integrator */
    assert_int_equal(mlpv_h2_norm(&sys, &h2, NULL), MLPV_OK);
    assert_true(isinf(h2) && h2 > 0);
    mlpv_ss_clear(&sys);
    /* No states, D = 0: zero. */
    assert_int_equal(mlpv_ss_alloc(&sys, 0, 1, 1, NULL), MLPV_OK);
    assert_int_equal(mlpv_h2_norm(&sys, &h2, NULL), MLPV_OK);
    assert_true(h2 == 0);
    mlpv_ss_clear(&sys);
}

static void test_bad_args(void **state)
{
    (void)state;
    mlpv_ss sys;
    mlpv_error e;
    double h2;
    assert_int_equal(mlpv_h2_norm(NULL, &h2, &e), MLPV_EINVAL);
    assert_true(strlen(e.message) > 0);
    assert_int_equal(mlpv_ss_alloc(&sys, 2, 1, 1, NULL), MLPV_OK);
    assert_int_equal(mlpv_h2_norm(&sys, NULL, &e), MLPV_EINVAL);
    MLPV_AT(&sys.B, 1, 0) = NAN;
    assert_int_equal(mlpv_h2_norm(&sys, &h2, &e), MLPV_EINVAL);
    assert_non_null(strstr(e.message, "finite"));
    MLPV_AT(&sys.B, 1, 0) = 0;
    sys.A.cols = 1; /* non-square A */
    assert_int_equal(mlpv_h2_norm(&sys, &h2, &e), MLPV_EINVAL);
    assert_non_null(strstr(e.message, "square"));
    sys.A.cols = 2;
    sys.nu = 2; /* B does not match nu */
    assert_int_equal(mlpv_h2_norm(&sys, &h2, &e), MLPV_EINVAL);
    sys.nu = 1;
    mlpv_ss_clear(&sys);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_first_order), cmocka_unit_test(test_second_order),
        cmocka_unit_test(test_mimo_sum),    cmocka_unit_test(test_modal_spread),
        cmocka_unit_test(test_infinite),    cmocka_unit_test(test_bad_args),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
