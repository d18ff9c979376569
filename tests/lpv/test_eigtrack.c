/* Eigenvalue tracking across a grid, spectral abscissa and minimum damping. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "mlpv/eigtrack.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static double urand(uint64_t *st) /* splitmix64, uniform in [-1, 1) */
{
    uint64_t z = (*st += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return (double)(z >> 11) / 9007199254740992.0 * 2.0 - 1.0;
}

/* Two branches a(t) = t + j(1 + t), b(t) = t + j(1 - t) and their conjugates cross at t = 0
 * (also exactly on a grid point). The new eigenvalues arrive in a scrambled order. */
static void branch(int which, double t, double *re, double *im)
{
    *re = -0.2 + 0.1 * t;
    *im = which == 0 ? 1 + t : which == 1 ? 1 - t : which == 2 ? -(1 + t) : -(1 - t);
}

static void test_crossing_branches(void **state)
{
    (void)state;
    for (int offset = 0; offset < 2; offset++) { /* grid through the crossing, or straddling it */
        double pr[4], pi[4], p2r[4], p2i[4], re[4], im[4];
        double h = 0.1, t0 = -1.0 + (offset ? 0.05 : 0.0);
        for (int i = 0; i < 4; i++)
            branch(i, t0 - h, &p2r[i], &p2i[i]), branch(i, t0, &pr[i], &pi[i]);
        for (int k = 1; k <= 20; k++) {
            double t = t0 + k * h;
            static const int perm[4] = {3, 1, 0, 2};
            for (int i = 0; i < 4; i++)
                branch(perm[(i + k) % 4], t, &re[i], &im[i]);
            assert_int_equal(mlpv_eig_track(4, pr, pi, p2r, p2i, re, im, NULL), MLPV_OK);
            for (int i = 0; i < 4; i++) {
                double er, ei;
                branch(i, t, &er, &ei);
                assert_true(fabs(re[i] - er) < 1e-12 && fabs(im[i] - ei) < 1e-12);
            }
            memcpy(p2r, pr, sizeof pr), memcpy(p2i, pi, sizeof pi);
            memcpy(pr, re, sizeof pr), memcpy(pi, im, sizeof pi);
        }
    }
}

/* Well separated eigenvalues, shifted a little: any permutation is undone (n = 200). */
static void test_permutation_recovered(void **state)
{
    (void)state;
    enum { N = 200 };
    uint64_t st = 7;
    double *pr = malloc(N * sizeof *pr), *pi = malloc(N * sizeof *pi);
    double *re = malloc(N * sizeof *re), *im = malloc(N * sizeof *im);
    int *perm = malloc(N * sizeof *perm);
    assert_non_null(pr && pi && re && im && perm);
    for (int i = 0; i < N; i++) {
        pr[i] = -0.01 * (i + 1) + 1e-3 * urand(&st);
        pi[i] = 10.0 * (i + 1);
        perm[i] = i;
    }
    for (int i = N - 1; i > 0; i--) { /* Fisher-Yates shuffle */
        int j = (int)((urand(&st) + 1) / 2 * (i + 1)) % (i + 1), tmp = perm[i];
        perm[i] = perm[j], perm[j] = tmp;
    }
    for (int i = 0; i < N; i++)
        re[i] = pr[perm[i]] + 0.01, im[i] = pi[perm[i]] + 0.5;
    assert_int_equal(mlpv_eig_track(N, pr, pi, NULL, NULL, re, im, NULL), MLPV_OK);
    for (int i = 0; i < N; i++) {
        assert_true(fabs(re[i] - (pr[i] + 0.01)) < 1e-12);
        assert_true(fabs(im[i] - (pi[i] + 0.5)) < 1e-12);
    }
    free(pr), free(pi), free(re), free(im), free(perm);
}

static void test_abscissa_damping(void **state)
{
    (void)state;
    const double re[] = {-0.1, -0.1, -2.0, 0.0, -1e-3}, im[] = {1.0, -1.0, 0.0, 0.0, 10.0};
    assert_true(mlpv_eig_abscissa(5, re) == 0.0);
    assert_true(isinf(mlpv_eig_abscissa(0, re)));
    /* The zero eigenvalue is skipped; the real one has ratio 1; 1e-3/|(-1e-3, 10)| is smallest. */
    double z = mlpv_eig_min_damping(5, re, im);
    assert_true(fabs(z - 1e-3 / hypot(1e-3, 10.0)) < 1e-15);
    assert_true(fabs(mlpv_eig_min_damping(3, re, im) - 0.1 / hypot(0.1, 1.0)) < 1e-15);
    const double ur[] = {0.5}, ui[] = {0.0};
    assert_true(mlpv_eig_min_damping(1, ur, ui) == -1.0); /* unstable real pole */
    const double zr[] = {0.0, 0.0}, zi[] = {0.0, 0.0};
    assert_true(isnan(mlpv_eig_min_damping(2, zr, zi)));
    assert_true(isnan(mlpv_eig_min_damping(2, NULL, zi)));
}

static void test_bad_args(void **state)
{
    (void)state;
    double a[2] = {1, 2}, b[2] = {0, 0}, c[2] = {2, 1}, d[2] = {0, NAN};
    mlpv_error e;
    assert_int_equal(mlpv_eig_track(-1, a, b, NULL, NULL, c, b, &e), MLPV_EINVAL);
    assert_true(strlen(e.message) > 0);
    assert_int_equal(mlpv_eig_track(2, NULL, b, NULL, NULL, c, b, &e), MLPV_EINVAL);
    assert_int_equal(mlpv_eig_track(2, a, b, a, NULL, c, b, &e), MLPV_EINVAL);
    assert_int_equal(mlpv_eig_track(2, a, b, NULL, NULL, c, d, &e), MLPV_EINVAL);
    assert_int_equal(mlpv_eig_track(2, a, b, NULL, NULL, c, b, &e), MLPV_OK);
    assert_true(c[0] == 1 && c[1] == 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_crossing_branches),
        cmocka_unit_test(test_permutation_recovered),
        cmocka_unit_test(test_abscissa_damping),
        cmocka_unit_test(test_bad_args),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
