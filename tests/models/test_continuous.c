/* Continuous beam over pinned supports: frequencies against closed forms and an
 * independent transfer-matrix scan, shapes orthonormal, zero at the supports, slope and
 * moment continuous across them, and one span equal to the simply supported beam. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <stdlib.h>

#include "mlpv/continuum.h"
#include "mlpv/report.h"
#include "mlpv/sim.h"

static const double EI0 = 2.5938e9, MU = 1e4, ZETA = 0.02;

static mlpv_continuum *make(int ns, const double *l, const double *EI, int nEI, const double *m,
                            int nm, int modes)
{
    mlpv_continuum *c = NULL;
    mlpv_error e;
    mlpv_status st = mlpv_continuum_continuous(ns, l, EI, nEI, m, nm, &ZETA, 1, modes, &c, &e);
    if (st) print_error("%s\n", e.message);
    assert_int_equal(st, MLPV_OK);
    return c;
}

static double omega(const mlpv_continuum *c, int n)
{
    return sqrt(-c->a21[n]);
}

static double phi_at(const mlpv_continuum *c, double x, int n, double *dphi)
{
    int N = c->nmodes;
    double *cw = malloc(sizeof(double) * 2 * N), *cx = malloc(sizeof(double) * 2 * N);
    assert_true(cw && cx);
    c->eval(c, x, NULL, cw, NULL, cx);
    double v = cw[n];
    if (dphi) *dphi = cx[n];
    free(cw);
    free(cx);
    return v;
}

/* Root of sin l - cos l tanh l (tan l = tanh l: clamped-pinned span) near (k + 1/4) pi, by
 * Newton: converges to machine precision in a few steps from there. */
static double clamped_pinned(int k)
{
    double x = (k + 0.25) * M_PI;
    for (int it = 0; it < 50; it++) {
        double t = tanh(x), f = sin(x) - cos(x) * t;
        double df = cos(x) + sin(x) * t - cos(x) * (1 - t * t);
        x -= f / df;
    }
    return x;
}

static int cmp(const void *a, const void *b)
{
    double d = *(const double *)a - *(const double *)b;
    return (d > 0) - (d < 0);
}

/* Two equal spans: antisymmetric modes are the simply supported span's (lambda l = n pi),
 * symmetric ones the clamped-pinned span's (tan = tanh). Both are known to machine
 * precision and the bisection stops at 1e-13: 1e-10 leaves room for the conditioning of
 * the count near a root (SPEC asks 1e-6). */
static void test_two_equal_spans(void **state)
{
    const double l = 20;
    const int N = 12;
    mlpv_continuum *c = make(2, (double[]){l, l}, &EI0, 1, &MU, 1, N);
    assert_string_equal(c->model, "continuous");
    assert_true(fabs(c->length - 2 * l) < 1e-12);
    double lam[2 * 12];
    for (int k = 0; k < N; k++)
        lam[2 * k] = (k + 1) * M_PI, lam[2 * k + 1] = clamped_pinned(k + 1);
    qsort(lam, 2 * N, sizeof *lam, cmp);
    double worst = 0;
    for (int n = 0; n < N; n++) {
        double exact = pow(lam[n] / l, 2) * sqrt(EI0 / MU);
        worst = fmax(worst, fabs(omega(c, n) / exact - 1));
        assert_true(fabs(c->a22[n] + 2 * ZETA * omega(c, n)) < 1e-12 * omega(c, n));
    }
    print_message("two equal spans, %d modes: max relative frequency error %.2e "
                  "(lambda l of mode 2 = %.10f)\n",
                  N, worst, lam[1]);
    assert_true(worst < 1e-10);
    mlpv_continuum_free(c);
}

/* One span is the simply supported beam: frequencies (n pi / L)^2 sqrt(EI/m) to 1e-10 and
 * shapes sqrt(2/(mL)) sin(n pi x/L) (same sign, phi'(0) > 0) to 1e-9 of their amplitude
 * (SVD null vector, accurate to ~1e-14 relative to the largest singular value). */
static void test_one_span_is_simply_supported(void **state)
{
    const int N = 30;
    const double L = 20;
    mlpv_continuum *c = make(1, &L, &EI0, 1, &MU, 1, N), *s = NULL;
    mlpv_error e;
    assert_int_equal(mlpv_continuum_simply_supported(L, MU, EI0, 0, &ZETA, 1, N, &s, &e), 0);
    double ef = 0, ew = 0, ex = 0, amp = sqrt(2 / (MU * L));
    double cw[60], cx[60], sw[60], sx[60];
    for (int n = 0; n < N; n++)
        ef = fmax(ef, fabs(c->a21[n] / s->a21[n] - 1));
    for (int i = 0; i <= 400; i++) {
        double x = L * i / 400.0;
        c->eval(c, x, NULL, cw, NULL, cx);
        s->eval(s, x, NULL, sw, NULL, sx);
        for (int n = 0; n < N; n++) {
            ew = fmax(ew, fabs(cw[n] - sw[n]) / amp);
            ex = fmax(ex, fabs(cx[n] - sx[n]) / (amp * (n + 1) * M_PI / L));
        }
    }
    print_message("one span, %d modes: frequency %.2e, shape %.2e, slope %.2e\n", N, ef, ew, ex);
    assert_true(ef < 1e-10 && ew < 1e-9 && ex < 1e-9);
    /* outside [0, L] everything is zero */
    double bw[60];
    c->eval(c, -0.5, bw, cw, NULL, cx);
    for (int i = 0; i < 2 * N; i++)
        assert_true(bw[i] == 0 && cw[i] == 0 && cx[i] == 0);
    c->eval(c, L + 1e-9, bw, cw, NULL, cx);
    for (int i = 0; i < 2 * N; i++)
        assert_true(bw[i] == 0 && cw[i] == 0 && cx[i] == 0);
    mlpv_continuum_free(c);
    mlpv_continuum_free(s);
}

/* Three unequal spans with different EI and mass each. */
static const double L3[] = {15, 25, 18}, EI3[] = {2e9, 3.5e9, 2.5e9}, M3[] = {1e4, 1.3e4, 0.9e4};

/* int m phi_i phi_j = delta_ij by 5-point Gauss-Legendre on 200 panels per span (panels
 * end at the supports, where m and EI jump): exact for degree 9, and a panel is < 1/20
 * of the shortest half-wave here, so the quadrature error is far below 1e-12; 1e-8
 * leaves the rest for rounding over 12 x 12 products. */
static void test_orthonormal(void **state)
{
    const int N = 12;
    mlpv_continuum *c = make(3, L3, EI3, 3, M3, 3, N);
    static const double gx[5] = {0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640,
                                 0.9061798459386640};
    static const double gw[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665,
                                 0.2369268850561891, 0.2369268850561891};
    double G[12][12] = {{0}}, cw[24];
    double x0 = 0;
    for (int j = 0; j < 3; j++) {
        int P = 200;
        double h = L3[j] / P;
        for (int p = 0; p < P; p++)
            for (int q = 0; q < 5; q++) {
                double x = x0 + h * (p + 0.5 + 0.5 * gx[q]);
                c->eval(c, x, NULL, cw, NULL, NULL);
                for (int a = 0; a < N; a++)
                    for (int b = 0; b < N; b++)
                        G[a][b] += M3[j] * 0.5 * h * gw[q] * cw[a] * cw[b];
            }
        x0 += L3[j];
    }
    double worst = 0;
    for (int a = 0; a < N; a++)
        for (int b = 0; b < N; b++)
            worst = fmax(worst, fabs(G[a][b] - (a == b)));
    print_message("three spans, %d modes: max |int m phi_i phi_j - delta_ij| = %.2e\n", N, worst);
    assert_true(worst < 1e-8);
    mlpv_continuum_free(c);
}

/* At each inner support: phi = 0 (to 1e-10 of max |phi|), the slope from the left equals
 * that from the right and eval's phi' (second-order one-sided differences, h = 1e-3 m:
 * truncation ~ (b h)^2 <= 3e-7 of b max|phi| for these modes, b <= 0.55/m; tolerance
 * 1e-6), and the moment EI phi'' is continuous (one-sided second differences, h = 1e-2:
 * truncation ~ (b h)^2 <= 3e-5; tolerance 1e-4 of the largest moment). */
static void test_support_conditions(void **state)
{
    const int N = 8;
    mlpv_continuum *c = make(3, L3, EI3, 3, M3, 3, N);
    double worst0 = 0, worst1 = 0, worst2 = 0;
    for (int n = 0; n < N; n++) {
        double pmax = 0, beta = 0;
        for (int i = 0; i <= 2000; i++)
            pmax = fmax(pmax, fabs(phi_at(c, c->length * i / 2000, n, NULL)));
        for (int j = 0; j < 3; j++)
            beta = fmax(beta, pow(M3[j] * -c->a21[n] / EI3[j], 0.25));
        double xk = 0;
        for (int k = 0; k <= 3; k++) {
            worst0 = fmax(worst0, fabs(phi_at(c, xk, n, NULL)) / pmax);
            if (k > 0 && k < 3) {
                double h = 1e-3, d;
                double p0 = phi_at(c, xk, n, &d);
                double sl =
                    (3 * p0 - 4 * phi_at(c, xk - h, n, NULL) + phi_at(c, xk - 2 * h, n, NULL)) /
                    (2 * h);
                double sr =
                    (-3 * p0 + 4 * phi_at(c, xk + h, n, NULL) - phi_at(c, xk + 2 * h, n, NULL)) /
                    (2 * h);
                worst1 = fmax(worst1, fmax(fabs(sl - sr), fabs(sl - d)) / (beta * pmax));
                h = 1e-2;
                double cl = (2 * p0 - 5 * phi_at(c, xk - h, n, NULL) +
                             4 * phi_at(c, xk - 2 * h, n, NULL) - phi_at(c, xk - 3 * h, n, NULL)) /
                            (h * h);
                double cr = (2 * p0 - 5 * phi_at(c, xk + h, n, NULL) +
                             4 * phi_at(c, xk + 2 * h, n, NULL) - phi_at(c, xk + 3 * h, n, NULL)) /
                            (h * h);
                double mmax = fmax(EI3[k - 1], EI3[k]) * beta * beta * pmax;
                worst2 = fmax(worst2, fabs(EI3[k - 1] * cl - EI3[k] * cr) / mmax);
            }
            if (k < 3) xk += L3[k];
        }
    }
    print_message("supports: |phi| %.2e, slope jump %.2e, moment jump %.2e\n", worst0, worst1,
                  worst2);
    assert_true(worst0 < 1e-10 && worst1 < 1e-6 && worst2 < 1e-4);
    mlpv_continuum_free(c);
}

/* Independent frequency function: transfer across spans with sin/cos/sinh/cosh (fine
 * while b l < ~30), starting from the pinned left end (phi' = 1, phi'' = 0) and carrying
 * slope and EI phi'' over each inner support; the right end's phi'' vanishes exactly at
 * the natural frequencies and has no poles (sinh u > sin u for u > 0), so its sign
 * changes count the roots. */
static double transfer(int ns, const double *l, const double *EI, const double *m, double w)
{
    double th = 1, kap = 0; /* phi', phi'' at the left end of the current span */
    for (int j = 0; j < ns; j++) {
        double b = sqrt(w) * pow(m[j] / EI[j], 0.25), u = b * l[j];
        /* phi = A sin + B cos + C sinh + D cosh (b xi) */
        double D = kap / (2 * b * b), B = -D;
        double s = th / b; /* A + C */
        double A = (-D * (cosh(u) - cos(u)) - s * sinh(u)) / (sin(u) - sinh(u)), C = s - A;
        double thb = b * (A * cos(u) - B * sin(u) + C * cosh(u) + D * sinh(u));
        double kb = b * b * (-A * sin(u) - B * cos(u) + C * sinh(u) + D * cosh(u));
        th = thb;
        kap = j + 1 < ns ? kb * EI[j] / EI[j + 1] : kb;
        /* rescale: only the sign of the final phi'' matters */
        double sc = fabs(th) + fabs(kap) / b;
        th /= sc, kap /= sc;
    }
    return kap;
}

static void scan(int ns, const double *l, const double *EI, const double *m, int N)
{
    mlpv_continuum *c = make(ns, l, EI, ns, m, ns, N);
    double wmax = omega(c, N - 1) * 1.02, prev = transfer(ns, l, EI, m, wmax * 1e-6);
    int steps = 200000, found = 0;
    double lo = wmax * 1e-6;
    for (int i = 1; i <= steps; i++) {
        double w = wmax * i / steps, f = transfer(ns, l, EI, m, w);
        if ((f > 0) != (prev > 0)) { /* a root in (lo, w]: it must be mode `found` */
            assert_true(found < N);
            double wn = omega(c, found);
            if (!(wn >= lo * (1 - 1e-12) && wn <= w * (1 + 1e-12)))
                print_error("root %d in (%g, %g] but mode %d at %g\n", found + 1, lo, w, found + 1,
                            wn);
            assert_true(wn >= lo * (1 - 1e-12) && wn <= w * (1 + 1e-12));
            found++;
        }
        prev = f, lo = w;
    }
    print_message("%d spans: transfer-matrix scan (step %.2e of w_N) found %d roots, mode 1 %.6f "
                  "rad/s, mode %d %.6f rad/s\n",
                  ns, 1.02 / steps, found, omega(c, 0), N, omega(c, N - 1));
    assert_int_equal(found, N);
    mlpv_continuum_free(c);
}

/* No root skipped: the sign changes of the independent frequency function on a scan finer
 * than the closest pair of roots (checked: each bracket holds exactly the next computed
 * mode) match the computed modes one to one. Five equal spans put 5 roots in each band
 * between n pi and the clamped-pinned root (the tightest clusters a continuous beam
 * has); the unequal three-span beam has no symmetry to help. Each computed frequency must
 * lie in its bracket (to 1e-12 of rounding). */
static void test_no_root_skipped(void **state)
{
    double l5[5] = {20, 20, 20, 20, 20}, e5[5], m5[5];
    for (int j = 0; j < 5; j++)
        e5[j] = EI0, m5[j] = MU;
    scan(5, l5, e5, m5, 20);
    scan(3, L3, EI3, M3, 15);
    /* a 2 m span next to a 30 m one: b l < 1 on the short span for the first modes, where
     * the stiffness comes from its power series */
    double l2[2] = {2, 30}, e2[2] = {EI0, 2 * EI0}, m2[2] = {MU, MU};
    scan(2, l2, e2, m2, 8);
}

/* High modes neither overflow nor lose accuracy (b l up to ~150 on the 40 m span): with
 * spans 20 and 40 every (k pi / 20)^2 sqrt(EI/m) is an exact natural frequency (a sine
 * with k half-waves on the short span and 2k on the long one, slopes matched by the
 * amplitudes), so each must be among the computed ones to 1e-10, and the last shape is
 * still mass-normalised (trapezoidal rule, 60000 points: ~40 per half-wave, exact to
 * ~1e-9 for this trigonometric integrand; tolerance 1e-6). */
static void test_high_modes(void **state)
{
    const int N = 150;
    mlpv_continuum *c = make(2, (double[]){20, 40}, &EI0, 1, &MU, 1, N);
    for (int n = 0; n < N; n++) {
        assert_true(isfinite(c->a21[n]));
        if (n) assert_true(omega(c, n) > omega(c, n - 1));
    }
    double worst = 0;
    int checked = 0;
    for (int k = 1;; k++) {
        double wk = pow(k * M_PI / 20, 2) * sqrt(EI0 / MU), best = INFINITY;
        if (wk > omega(c, N - 1)) break;
        for (int n = 0; n < N; n++)
            best = fmin(best, fabs(omega(c, n) / wk - 1));
        worst = fmax(worst, best), checked++;
    }
    double s = 0, h = 60.0 / 60000;
    for (int i = 0; i <= 60000; i++) {
        double p = phi_at(c, i * h, N - 1, NULL);
        s += (i == 0 || i == 60000 ? 0.5 : 1) * MU * p * p * h;
    }
    print_message("spans 20 + 40, %d modes: %d exact sine frequencies matched to %.2e; mode %d "
                  "(%.1f rad/s) int m phi^2 = %.10f\n",
                  N, checked, worst, N, omega(c, N - 1), s);
    assert_true(checked > 40 && worst < 1e-10);
    assert_true(fabs(s - 1) < 1e-6);
    mlpv_continuum_free(c);
}

static void test_bad_input(void **state)
{
    mlpv_continuum *c = NULL;
    mlpv_error e;
    double l[2] = {20, 20}, bad[2] = {20, -1}, two[2] = {EI0, EI0};
    assert_int_equal(mlpv_continuum_continuous(2, bad, &EI0, 1, &MU, 1, &ZETA, 1, 3, &c, &e),
                     MLPV_EINVAL);
    assert_null(c);
    assert_int_equal(mlpv_continuum_continuous(0, l, &EI0, 1, &MU, 1, &ZETA, 1, 3, &c, &e),
                     MLPV_EINVAL);
    assert_int_equal(mlpv_continuum_continuous(1, l, two, 2, &MU, 1, &ZETA, 1, 3, &c, &e),
                     MLPV_EINVAL);
    assert_int_equal(mlpv_continuum_continuous(2, l, &EI0, 1, &MU, 1, &ZETA, 1, 0, &c, &e),
                     MLPV_EINVAL);
    double z1 = 1.0;
    assert_int_equal(mlpv_continuum_continuous(2, l, &EI0, 1, &MU, 1, &z1, 1, 3, &c, &e),
                     MLPV_EINVAL);
    assert_null(c);
}

/* The DAF is measured in the middle of the longest span (the first on ties), not at L/2,
 * which on two equal spans is the pier. A 10 t force crawling at 0.5 m/s over spans of 15
 * and 25 m: the peak deflection at 27.5 m is the static one to the crawl's dynamic
 * excess, DAF within 1 % of 1 (measured below); the free vibration after the crossing
 * (1 s) stays below it. */
static void test_daf_point(void **state)
{
    const double two[] = {20, 20}, uneq[] = {15, 25};
    mlpv_continuum *c = make(2, two, &EI0, 1, &MU, 1, 4);
    assert_true(mlpv_continuum_midspan(c) == 10);
    mlpv_continuum_free(c);
    c = make(3, L3, EI3, 3, M3, 3, 4);
    assert_true(mlpv_continuum_midspan(c) == 15 + 12.5);
    mlpv_continuum_free(c);
    c = make(2, uneq, &EI0, 1, &MU, 1, 6);
    mlpv_error e;
    mlpv_vehicle *v = calloc(1, sizeof *v);
    assert_int_equal(mlpv_vehicle_force(v, 1e4, &e), 0);
    assert_int_equal(mlpv_vehicle_set_motion(v, 0, 0.5, 0, &e), 0);
    mlpv_plant *p = NULL;
    assert_int_equal(mlpv_plant_create(c, v, 1, NULL, 9.81, 0, &p, &e), 0);
    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    double pts[1] = {27.5};
    o.points = pts, o.npoints = 1, o.output_step = 0.05;
    mlpv_sim_result r;
    mlpv_sim_summary sum;
    assert_int_equal(mlpv_simulate(p, &o, &r, &e), 0);
    assert_int_equal(mlpv_sim_summarize(p, &r, &sum, &e), 0);
    print_message("spans 15 + 25 m: DAF at %.2f m = %.5f (peak %.4g mm, static %.4g mm)\n", sum.mid, sum.DAF,
                  1e3 * sum.max_w_mid, 1e3 * sum.max_w_static_mid);
    assert_true(sum.mid == 27.5);
    assert_true(sum.max_w_static_mid > 0 && fabs(sum.DAF - 1) < 0.01);
    mlpv_sim_summary_clear(&sum);
    mlpv_sim_result_clear(&r);
    mlpv_plant_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_two_equal_spans), cmocka_unit_test(test_one_span_is_simply_supported),
        cmocka_unit_test(test_orthonormal),     cmocka_unit_test(test_support_conditions),
        cmocka_unit_test(test_no_root_skipped), cmocka_unit_test(test_high_modes),
        cmocka_unit_test(test_bad_input),       cmocka_unit_test(test_daf_point),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
