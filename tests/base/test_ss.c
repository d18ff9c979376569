/* The state-space object's poles: the eigenvalues of A, against the closed form of a
 * damped oscillator (-zeta w +- i w sqrt(1 - zeta^2)) and a triangular A (its diagonal). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdlib.h>

#include "mlpv/ss.h"

static void test_poles(void **state)
{
    (void)state;
    mlpv_ss s;
    mlpv_error e;
    double w = 2.0, z = 0.1, re[3], im[3];
    assert_int_equal(mlpv_ss_alloc(&s, 2, 1, 1, &e), 0);
    MLPV_AT(&s.A, 0, 1) = 1, MLPV_AT(&s.A, 1, 0) = -w * w, MLPV_AT(&s.A, 1, 1) = -2 * z * w;
    assert_int_equal(mlpv_ss_poles(&s, re, im, &e), 0);
    double wd = w * sqrt(1 - z * z); /* LAPACK's eigenvalues: 1e-14 of |lambda| = w */
    assert_true(fabs(re[0] + z * w) < 1e-14 * w && fabs(re[1] + z * w) < 1e-14 * w);
    assert_true(fabs(fabs(im[0]) - wd) < 1e-14 * w && fabs(im[0] + im[1]) < 1e-14 * w);
    mlpv_ss_clear(&s);
    assert_int_equal(mlpv_ss_alloc(&s, 3, 1, 1, &e), 0);
    double d[3] = {-1, -2.5, 4};
    for (int i = 0; i < 3; i++) {
        MLPV_AT(&s.A, i, i) = d[i];
        for (int j = i + 1; j < 3; j++) MLPV_AT(&s.A, i, j) = 7.0 * (i + j);
    }
    assert_int_equal(mlpv_ss_poles(&s, re, im, &e), 0);
    for (int i = 0; i < 3; i++) {
        int found = 0;
        for (int k = 0; k < 3; k++) found |= fabs(re[k] - d[i]) < 1e-13 && im[k] == 0;
        assert_true(found);
    }
    mlpv_ss_clear(&s);
    assert_int_not_equal(mlpv_ss_poles(NULL, re, im, &e), 0); /* bad input: an error */
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_poles)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
