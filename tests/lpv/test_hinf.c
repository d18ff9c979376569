/* H-infinity norm: SLICOT AB13DD example, closed forms, random systems against a frequency sweep
 * (lower bound) and an independently built Hamiltonian (upper bound), switching peaks. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "mlpv/norms.h"

#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

static double urand(uint64_t *st) /* splitmix64, uniform in [-1, 1) */
{
    uint64_t z = (*st += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return (double)(z >> 11) / 9007199254740992.0 * 2.0 - 1.0;
}

static double rel(double a, double b)
{
    return fabs(a - b) / fabs(b);
}

/* k w^2 / (s^2 + 2 z w s + w^2) as states (x, x'), placed at offset o of a block-diagonal sys. */
static void put_mode(mlpv_ss *sys, int o, double z, double w, double k)
{
    MLPV_AT(&sys->A, o, o + 1) = 1.0;
    MLPV_AT(&sys->A, o + 1, o) = -w * w;
    MLPV_AT(&sys->A, o + 1, o + 1) = -2 * z * w;
    MLPV_AT(&sys->B, o + 1, 0) = k * w * w;
    MLPV_AT(&sys->C, 0, o) = 1.0;
}

static void test_ab13dd_example(void **state)
{
    (void)state;
    /* SLICOT AB13DD documentation example (data file AB13DD.dat): A given by rows below,
     * B = C' = [1 0 1 0 1 0]', D = 0. Published result 0.5000000001D+06 at 0.1414213562D+01. */
    static const double A[6][6] = {
        {0.0, 1.0, 0.0, 0.0, 0.0, 0.0}, {-0.5, -0.0002, 0.0, 0.0, 0.0, 0.0},
        {0.0, 0.0, 0.0, 1.0, 0.0, 0.0}, {0.0, 0.0, -1.0, -0.00002, 0.0, 0.0},
        {0.0, 0.0, 0.0, 0.0, 0.0, 1.0}, {0.0, 0.0, 0.0, 0.0, -2.0, -0.000002}};
    mlpv_ss sys;
    mlpv_hinf_result r;
    assert_int_equal(mlpv_ss_alloc(&sys, 6, 1, 1, NULL), MLPV_OK);
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++)
            MLPV_AT(&sys.A, i, j) = A[i][j];
    for (int i = 0; i < 6; i += 2)
        MLPV_AT(&sys.B, i, 0) = MLPV_AT(&sys.C, 0, i) = 1.0;
    assert_int_equal(mlpv_hinf_compute(&sys, 1e-8, 0, &r, NULL), MLPV_OK);
    printf("# AB13DD: norm %.10e (ref 5.000000001e5, rel %.2g), peak %.10f (ref 1.414213562), "
           "%d iterations, %d evaluations\n",
           r.norm, rel(r.norm, 5.000000001e5), r.peak_freq, r.iterations, r.evaluations);
    assert_true(rel(r.norm, 5.000000001e5) < 1e-8);
    assert_true(fabs(r.peak_freq - 1.414213562) < 1e-9);
    assert_true(r.converged);
    mlpv_ss_clear(&sys);
}

static void test_second_order_closed_form(void **state)
{
    (void)state;
    const double zs[] = {0.01, 0.02, 0.05, 0.3};
    const double ws[] = {1.0, 12.6, 300.0};
    for (int a = 0; a < 4; a++)
        for (int b = 0; b < 3; b++) {
            double z = zs[a], w = ws[b], norm, wp;
            mlpv_ss sys;
            mlpv_hinf_result r;
            assert_int_equal(mlpv_ss_alloc(&sys, 2, 1, 1, NULL), MLPV_OK);
            put_mode(&sys, 0, z, w, 1.0);
            assert_int_equal(mlpv_hinf_compute(&sys, 1e-8, 0, &r, NULL), MLPV_OK);
            double ref = 1 / (2 * z * sqrt(1 - z * z)), wref = w * sqrt(1 - 2 * z * z);
            printf("# z %.2f w %6.1f: rel err norm %.2g, peak freq %.2g, %d iterations\n", z, w,
                   rel(r.norm, ref), rel(r.peak_freq, wref), r.iterations);
            assert_true(rel(r.norm, ref) < 2e-8);
            assert_true(rel(r.peak_freq, wref) < 1e-3); /* flat top: w is good to ~sqrt(tol) */
            assert_int_equal(mlpv_hinf_norm(&sys, 1e-8, wref, &norm, &wp, NULL), MLPV_OK);
            assert_true(rel(norm, ref) < 2e-8);
            mlpv_ss_clear(&sys);
        }
}

/* Count eigenvalues with |Re| <= 1e-9 ||H||_1 of the Bruinsma-Steinbuch Hamiltonian
 * [A - B R^-1 D'C, -g B R^-1 B'; g C' S^-1 C, -A' + C'D R^-1 B'], R = D'D - g^2, S = DD' - g^2,
 * built here without the library's code (a second formulation of the level-set test). */
static int imaginary_eigs(const mlpv_ss *s, double g)
{
    int n = s->nx, m = s->nu, p = s->ny, N = 2 * n, count = 0;
    mlpv_mat R, S, RB, SC, H;
    assert_int_equal(mlpv_mat_alloc(&R, m, m, NULL), MLPV_OK);
    assert_int_equal(mlpv_mat_alloc(&S, p, p, NULL), MLPV_OK);
    assert_int_equal(mlpv_mat_gemm('T', 'N', 1.0, &s->D, &s->D, 0.0, &R, NULL), MLPV_OK);
    assert_int_equal(mlpv_mat_gemm('N', 'T', 1.0, &s->D, &s->D, 0.0, &S, NULL), MLPV_OK);
    for (int i = 0; i < m; i++)
        MLPV_AT(&R, i, i) -= g * g;
    for (int i = 0; i < p; i++)
        MLPV_AT(&S, i, i) -= g * g;
    /* RB = R^-1 [D'C, B'] (m x 2n), SC = S^-1 C. */
    assert_int_equal(mlpv_mat_alloc(&RB, m, N, NULL), MLPV_OK);
    mlpv_mat RB1 = {m, n, RB.ld, RB.data};
    assert_int_equal(mlpv_mat_gemm('T', 'N', 1.0, &s->D, &s->C, 0.0, &RB1, NULL), MLPV_OK);
    for (int i = 0; i < m; i++)
        for (int j = 0; j < n; j++)
            MLPV_AT(&RB, i, n + j) = MLPV_AT(&s->B, j, i);
    assert_int_equal(mlpv_mat_solve(&R, &RB, NULL), MLPV_OK);
    assert_int_equal(mlpv_mat_copy(&SC, &s->C, NULL), MLPV_OK);
    assert_int_equal(mlpv_mat_solve(&S, &SC, NULL), MLPV_OK);
    assert_int_equal(mlpv_mat_alloc(&H, N, N, NULL), MLPV_OK);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            double h11 = MLPV_AT(&s->A, i, j), h12 = 0, h21 = 0, h22 = -MLPV_AT(&s->A, j, i);
            for (int k = 0; k < m; k++) {
                h11 -= MLPV_AT(&s->B, i, k) * MLPV_AT(&RB, k, j);
                h12 -= g * MLPV_AT(&s->B, i, k) * MLPV_AT(&RB, k, n + j);
            }
            for (int k = 0; k < p; k++)
                h21 += g * MLPV_AT(&s->C, k, i) * MLPV_AT(&SC, k, j);
            for (int k = 0; k < p; k++)
                for (int l = 0; l < m; l++)
                    h22 += MLPV_AT(&s->C, k, i) * MLPV_AT(&s->D, k, l) * MLPV_AT(&RB, l, n + j);
            MLPV_AT(&H, i, j) = h11;
            MLPV_AT(&H, i, n + j) = h12;
            MLPV_AT(&H, n + i, j) = h21;
            MLPV_AT(&H, n + i, n + j) = h22;
        }
    double hn = 0, re[128], im[128];
    for (int j = 0; j < N; j++) {
        double c = 0;
        for (int i = 0; i < N; i++)
            c += fabs(MLPV_AT(&H, i, j));
        hn = fmax(hn, c);
    }
    assert_true(N <= 128);
    assert_int_equal(mlpv_mat_eig(&H, re, im, NULL), MLPV_OK);
    for (int k = 0; k < N; k++)
        count += fabs(re[k]) <= 1e-9 * hn;
    mlpv_mat_clear(&R);
    mlpv_mat_clear(&S);
    mlpv_mat_clear(&RB);
    mlpv_mat_clear(&SC);
    mlpv_mat_clear(&H);
    return count;
}

static void test_random_systems(void **state)
{
    (void)state;
    uint64_t st = 2024;
    int maxit = 0, totit = 0, trials = 40;
    double worst_gap = 0;
    for (int t = 0; t < trials; t++) {
        int n = 2 + t % 11, m = 1 + t % 3, p = 1 + (t / 3) % 3;
        mlpv_ss sys;
        mlpv_hinf_result r;
        assert_int_equal(mlpv_ss_alloc(&sys, n, m, p, NULL), MLPV_OK);
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++)
                MLPV_AT(&sys.A, i, j) = urand(&st);
        for (int j = 0; j < m; j++)
            for (int i = 0; i < n; i++)
                MLPV_AT(&sys.B, i, j) = urand(&st);
        for (int j = 0; j < n; j++)
            for (int i = 0; i < p; i++)
                MLPV_AT(&sys.C, i, j) = urand(&st);
        if (t % 2)
            for (int j = 0; j < m; j++)
                for (int i = 0; i < p; i++)
                    MLPV_AT(&sys.D, i, j) = 0.2 * urand(&st);
        double re[16], im[16], ab = -INFINITY;
        assert_int_equal(mlpv_mat_eig(&sys.A, re, im, NULL), MLPV_OK);
        for (int i = 0; i < n; i++)
            ab = fmax(ab, re[i]);
        double shift = ab + 0.02 + 0.3 * fabs(urand(&st)); /* abscissa in [-0.32, -0.02] */
        for (int i = 0; i < n; i++)
            MLPV_AT(&sys.A, i, i) -= shift;
        assert_int_equal(mlpv_hinf_compute(&sys, 1e-8, 0, &r, NULL), MLPV_OK);
        assert_true(r.converged);
        /* Lower bound: a dense log sweep (and the poles) never exceeds the norm. */
        mlpv_freqresp *fr;
        double sweep = 0, v;
        assert_int_equal(mlpv_freqresp_create(&sys, &fr, NULL), MLPV_OK);
        for (int k = 0; k <= 20000; k++) {
            assert_int_equal(mlpv_freqresp_sigma_max(fr, pow(10.0, -3 + 6.0 * k / 20000), &v, NULL),
                             MLPV_OK);
            sweep = fmax(sweep, v);
        }
        assert_int_equal(mlpv_mat_eig(&sys.A, re, im, NULL), MLPV_OK);
        for (int i = 0; i < n; i++) {
            assert_int_equal(mlpv_freqresp_sigma_max(fr, fabs(im[i]), &v, NULL), MLPV_OK);
            sweep = fmax(sweep, v);
        }
        assert_int_equal(mlpv_freqresp_sigma_max(fr, r.peak_freq, &v, NULL), MLPV_OK);
        assert_true(fabs(v - r.norm) <= 1e-8 * r.norm);
        mlpv_freqresp_free(fr);
        assert_true(sweep <= r.norm * (1 + 1e-8));
        worst_gap = fmax(worst_gap, (r.norm - sweep) / r.norm);
        /* Upper bound: no level crossing just above the norm; some just below it. */
        assert_int_equal(imaginary_eigs(&sys, r.norm * (1 + 1e-6)), 0);
        if (isfinite(r.peak_freq)) assert_true(imaginary_eigs(&sys, r.norm * (1 - 1e-4)) > 0);
        maxit = r.iterations > maxit ? r.iterations : maxit;
        totit += r.iterations;
        mlpv_ss_clear(&sys);
    }
    printf("# random: %d systems, iterations mean %.1f max %d, norm above sweep by <= %.2g\n",
           trials, (double)totit / trials, maxit, worst_gap);
}

/* Closed-form |G(jw)| of k1 mode(w1) + k2 mode(w2), maximised near w0 by golden section. */
static double two_modes(double w, double z, const double *wk, const double *k)
{
    double _Complex g = 0;
    for (int i = 0; i < 2; i++)
        g += k[i] * wk[i] * wk[i] / (wk[i] * wk[i] - w * w + 2 * I * z * wk[i] * w);
    return cabs(g);
}

static double golden_peak(double z, const double *wk, const double *k, double w0, double *wpk)
{
    double a = 0.9 * w0, b = 1.1 * w0, g = (sqrt(5.0) - 1) / 2;
    for (int it = 0; it < 200; it++) {
        double c = b - g * (b - a), d = a + g * (b - a);
        if (two_modes(c, z, wk, k) > two_modes(d, z, wk, k))
            b = d;
        else
            a = c;
    }
    *wpk = 0.5 * (a + b);
    return two_modes(*wpk, z, wk, k);
}

static void test_switching_peaks(void **state)
{
    (void)state;
    const double wk[2] = {1.0, 3.0}, z = 0.02;
    double k[2] = {1.0, 1.0}, w1, w2, p1, p2;
    for (int it = 0; it < 30; it++) { /* gain of mode 2 that makes both peaks equal */
        p1 = golden_peak(z, wk, k, wk[0], &w1);
        p2 = golden_peak(z, wk, k, wk[1], &w2);
        k[1] *= p1 / p2;
    }
    const double keq = k[1];
    for (int c = 0; c < 2; c++) {
        k[1] = keq * (c ? 1 - 1e-4 : 1 + 1e-4); /* the larger peak switches between the cases */
        p1 = golden_peak(z, wk, k, wk[0], &w1);
        p2 = golden_peak(z, wk, k, wk[1], &w2);
        assert_true(c ? p1 > p2 : p2 > p1);
        double ref = fmax(p1, p2), wref = p1 > p2 ? w1 : w2, wrong = p1 > p2 ? w2 : w1;
        mlpv_ss sys;
        mlpv_hinf_result r;
        assert_int_equal(mlpv_ss_alloc(&sys, 4, 1, 1, NULL), MLPV_OK);
        put_mode(&sys, 0, z, wk[0], k[0]);
        put_mode(&sys, 2, z, wk[1], k[1]);
        /* Warm start at the smaller peak: the method must still find the larger one. */
        assert_int_equal(mlpv_hinf_compute(&sys, 1e-8, wrong, &r, NULL), MLPV_OK);
        printf("# switching peaks %.6f vs %.6f: rel err %.2g at w %.6f (ref %.6f), %d iterations\n",
               p1, p2, rel(r.norm, ref), r.peak_freq, wref, r.iterations);
        assert_true(rel(r.norm, ref) < 2e-8);
        assert_true(fabs(r.peak_freq - wref) < 1e-2);
        mlpv_ss_clear(&sys);
    }
}

static void test_feedthrough(void **state)
{
    (void)state;
    mlpv_ss sys;
    mlpv_hinf_result r;
    assert_int_equal(mlpv_ss_alloc(&sys, 1, 1, 1, NULL), MLPV_OK);
    MLPV_AT(&sys.A, 0, 0) = -1.0;
    MLPV_AT(&sys.B, 0, 0) = MLPV_AT(&sys.C, 0, 0) = 1.0;
    MLPV_AT(&sys.D, 0, 0) = 0.5; /* 1/(s+1) + 0.5: peak 1.5 at w = 0 */
    assert_int_equal(mlpv_hinf_compute(&sys, 1e-8, 0, &r, NULL), MLPV_OK);
    assert_true(rel(r.norm, 1.5) < 1e-12 && r.peak_freq == 0);
    MLPV_AT(&sys.D, 0, 0) = -2.0; /* 1/(s+1) - 2: sup 2 at infinite frequency */
    assert_int_equal(mlpv_hinf_compute(&sys, 1e-8, 0, &r, NULL), MLPV_OK);
    assert_true(rel(r.norm, 2.0) < 1e-12 && isinf(r.peak_freq));
    mlpv_ss_clear(&sys);
}

static void test_unstable(void **state)
{
    (void)state;
    mlpv_ss sys;
    double norm, wp;
    assert_int_equal(mlpv_ss_alloc(&sys, 2, 1, 1, NULL), MLPV_OK);
    put_mode(&sys, 0, -0.01, 2.0, 1.0); /* negative damping */
    assert_int_equal(mlpv_hinf_norm(&sys, 1e-8, 0, &norm, &wp, NULL), MLPV_OK);
    assert_true(isinf(norm) && norm > 0);
    put_mode(&sys, 0, 0.0, 2.0, 1.0); /* undamped: poles on the axis */
    assert_int_equal(mlpv_hinf_norm(&sys, 1e-8, 0, &norm, &wp, NULL), MLPV_OK);
    assert_true(isinf(norm) && norm > 0);
    mlpv_ss_clear(&sys);
}

static void test_bad_args(void **state)
{
    (void)state;
    mlpv_ss sys;
    mlpv_error e;
    double norm, wp, v;
    assert_int_equal(mlpv_hinf_norm(NULL, 1e-8, 0, &norm, &wp, &e), MLPV_EINVAL);
    assert_true(strlen(e.message) > 0);
    assert_int_equal(mlpv_ss_alloc(&sys, 2, 1, 1, NULL), MLPV_OK);
    put_mode(&sys, 0, 0.05, 2.0, 1.0);
    assert_int_equal(mlpv_hinf_compute(&sys, 1e-8, 0, NULL, &e), MLPV_EINVAL);
    assert_int_equal(mlpv_hinf_norm(&sys, -1e-8, 0, &norm, &wp, &e), MLPV_EINVAL);
    assert_non_null(strstr(e.message, "tolerance"));
    assert_int_equal(mlpv_hinf_norm(&sys, NAN, 0, &norm, &wp, &e), MLPV_EINVAL);
    assert_int_equal(mlpv_hinf_norm(&sys, 0.5, 0, &norm, &wp, &e), MLPV_EINVAL);
    assert_int_equal(mlpv_hinf_norm(&sys, 1e-8, NAN, &norm, &wp, &e), MLPV_EINVAL);
    assert_int_equal(mlpv_sigma_max(&sys, NAN, &v, &e), MLPV_EINVAL);
    MLPV_AT(&sys.C, 0, 1) = NAN;
    assert_int_equal(mlpv_hinf_norm(&sys, 1e-8, 0, &norm, &wp, &e), MLPV_EINVAL);
    assert_non_null(strstr(e.message, "finite"));
    MLPV_AT(&sys.C, 0, 1) = 0;
    sys.A.rows = 1; /* non-square A */
    assert_int_equal(mlpv_hinf_norm(&sys, 1e-8, 0, &norm, &wp, &e), MLPV_EINVAL);
    assert_non_null(strstr(e.message, "square"));
    sys.A.rows = 2;
    assert_int_equal(mlpv_freqresp_create(&sys, NULL, &e), MLPV_EINVAL);
    mlpv_freqresp_free(NULL);
    mlpv_ss_clear(&sys);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ab13dd_example), cmocka_unit_test(test_second_order_closed_form),
        cmocka_unit_test(test_random_systems), cmocka_unit_test(test_switching_peaks),
        cmocka_unit_test(test_feedthrough),    cmocka_unit_test(test_unstable),
        cmocka_unit_test(test_bad_args),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
