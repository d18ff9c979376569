/* Force laws of nonlinear elements: values, derivatives, kinks, the static inverse, and
 * the laws that must be refused. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "mlpv/element.h"

/* Central differences with h = 1e-6 on laws of force scale ~1e3..1e5: truncation
 * O(h^2 f''') and round-off O(eps f / h) ~ 1e-10 f, so 1e-6 of the scale away from
 * kinks (which the points below avoid). */
static void check_derivative(const mlpv_law *l, double a, double scale)
{
    double h = 1e-6 * fmax(1e-3, fabs(a)), fp, fm, d;
    mlpv_law_eval(l, a + h, &fp, NULL);
    mlpv_law_eval(l, a - h, &fm, NULL);
    mlpv_law_eval(l, a, NULL, &d);
    assert_true(fabs((fp - fm) / (2 * h) - d) <= 1e-6 * scale);
}

/* A table on a straight line is that line, to rounding (PCHIP slopes of collinear points
 * are the common secant; cubic Hermite reproduces linear functions): 1e-12 relative. */
static void test_pchip_line_and_c1(void **state)
{
    mlpv_error e;
    mlpv_law l;
    double x[4] = {-0.02, 0.0, 0.01, 0.05}, f[4];
    for (int i = 0; i < 4; i++)
        f[i] = 3e5 * x[i] + 100;
    assert_int_equal(mlpv_law_piecewise(&l, 4, x, f, 0, 1, &e), 0);
    for (double a = -0.05; a < 0.08; a += 0.0031) {
        double v, d;
        mlpv_law_eval(&l, a, &v, &d);
        assert_true(fabs(v - (3e5 * a + 100)) <= 1e-12 * 3e4);
        assert_true(fabs(d - 3e5) <= 1e-12 * 3e5);
    }
    mlpv_law_clear(&l);
    /* a progressive spring: monotone, and its tangent continuous at the breakpoints
     * (left and right limits within 1e-6 of the slope: PCHIP is C1) */
    double xs[5] = {0, 0.01, 0.02, 0.04, 0.08}, fs[5] = {0, 1e3, 2.5e3, 8e3, 3e4};
    assert_int_equal(mlpv_law_piecewise(&l, 5, xs, fs, 0, 1, &e), 0);
    double prev = -INFINITY;
    for (double a = -0.01; a < 0.1; a += 1e-4) {
        double v;
        mlpv_law_eval(&l, a, &v, NULL);
        assert_true(v >= prev);
        prev = v;
        check_derivative(&l, a + 3.3e-5, 3e5);
    }
    for (int k = 1; k < 4; k++) {
        double dl, dr;
        mlpv_law_eval(&l, xs[k] - 1e-12, NULL, &dl);
        mlpv_law_eval(&l, xs[k] + 1e-12, NULL, &dr);
        assert_true(fabs(dl - dr) <= 1e-6 * fabs(dr));
    }
    double a0;
    assert_int_equal(mlpv_law_solve(&l, 5e3, &a0, &e), 0);
    double v0;
    mlpv_law_eval(&l, a0, &v0, NULL);
    assert_true(fabs(v0 - 5e3) <= 1e-9 * 5e3);
    assert_int_equal(mlpv_law_kinks(&l, NULL, 0), 0); /* PCHIP is C1: no events */
    mlpv_law_clear(&l);
    /* the same table linearly interpolated has a kink at each interior point */
    assert_int_equal(mlpv_law_piecewise(&l, 5, xs, fs, 1, 1, &e), 0);
    double kinks[8];
    assert_int_equal(mlpv_law_kinks(&l, kinks, 8), 3);
    assert_true(kinks[0] == 0.01 && kinks[2] == 0.04);
    mlpv_law_clear(&l);
}

static void test_other_laws(void **state)
{
    mlpv_error e;
    mlpv_law l;
    double f, d, k[2];
    assert_int_equal(mlpv_law_bilinear(&l, 1e3, 3e3, &e), 0);
    mlpv_law_eval(&l, 0.2, &f, &d);
    assert_true(f == 200 && d == 1e3);
    mlpv_law_eval(&l, -0.2, &f, &d);
    assert_true(f == -600 && d == 3e3);
    mlpv_law_eval(&l, 0, &f, &d);
    assert_true(f == 0 && d == 2e3); /* the mean at the kink */
    assert_int_equal(mlpv_law_kinks(&l, k, 2), 1);
    assert_true(k[0] == 0);
    assert_int_equal(mlpv_law_bilinear(&l, 2e3, 2e3, &e), 0);
    assert_int_equal(mlpv_law_kinks(&l, k, 2), 0); /* equal rates: linear, no event */
    assert_int_equal(mlpv_law_bump_stop(&l, 4e5, 0.01, 4e6, &e), 0);
    l.origin = 0.005;
    mlpv_law_eval(&l, 0.014, &f, &d);
    assert_true(fabs(f - 4e5 * 0.014) < 1e-9 && d == 4e5);
    mlpv_law_eval(&l, 0.02, &f, &d);
    assert_true(fabs(f - (4e5 * 0.02 + 4e6 * 0.005)) < 1e-9 && d == 4.4e6);
    assert_int_equal(mlpv_law_kinks(&l, k, 2), 1);
    assert_true(fabs(k[0] - 0.015) < 1e-15);
    assert_int_equal(mlpv_law_coulomb(&l, 500, 0.01, &e), 0);
    for (double v = -0.05; v < 0.05; v += 0.0037)
        check_derivative(&l, v, 5e4);
    mlpv_law_eval(&l, 1.0, &f, NULL);
    assert_true(fabs(f - 500) < 1e-9);
}

/* Each bad law is refused with a message that names what is wrong. */
static void test_bad_laws(void **state)
{
    mlpv_error e;
    mlpv_law l;
    double x[3] = {0, 0.01, 0.02}, f[3] = {0, 2e3, 1e3};
    assert_int_equal(mlpv_law_piecewise(&l, 3, x, f, 0, 1, &e), MLPV_EINVAL);
    assert_non_null(strstr(e.message, "not monotone"));
    double xb[3] = {0, 0.02, 0.01}, fb[3] = {0, 1e3, 2e3};
    assert_int_equal(mlpv_law_piecewise(&l, 3, xb, fb, 0, 1, &e), MLPV_EINVAL);
    assert_non_null(strstr(e.message, "must increase"));
    double xd[2] = {-1, 1}, fd[2] = {-1e3, 3e3}; /* 1000 N at rest */
    assert_int_equal(mlpv_law_piecewise(&l, 2, xd, fd, 0, 0, &e), MLPV_EINVAL);
    assert_non_null(strstr(e.message, "velocity 0"));
    assert_int_equal(mlpv_law_bilinear(&l, -1e3, 1e3, &e), MLPV_EINVAL);
    assert_non_null(strstr(e.message, "bump"));
    assert_int_equal(mlpv_law_bump_stop(&l, 4e5, -0.01, 4e6, &e), MLPV_EINVAL);
    assert_int_equal(mlpv_law_coulomb(&l, 100, 0, &e), MLPV_EINVAL);
    /* a damper law as a spring cannot carry the weight */
    mlpv_element el;
    memset(&el, 0, sizeof el);
    assert_int_equal(mlpv_law_bilinear(&el.spring, 1e3, 2e3, &e), 0);
    mlpv_law_linear(&el.damper, 0);
    el.static_force = 1e3;
    assert_int_equal(mlpv_element_prepare(&el, &e), MLPV_EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pchip_line_and_c1),
        cmocka_unit_test(test_other_laws),
        cmocka_unit_test(test_bad_laws),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
