/* The output-feedback check (mlpv__of_check, synth/lpvsyn/lpvsyn_of_check.c) against a second
 * formulation written here: for a one-state plant and a fixed one-state controller, any
 * symmetric P > 0 of the 2-state closed loop is the completion of X = (P^-1)_11, Y = P_11,
 * N = P_12, so the check's congruence form must agree with the bounded-real LMI
 *     [Acl'P + P Acl + P', P Bcl, Ccl'; Bcl'P, -g I, Dcl'; Ccl, Dcl, -g I] < 0
 * formed directly with that P (here, in long double, judged by a Cholesky factorisation of
 * its negative). P solves Acl'P + P Acl = -I (closed form of the 2 x 2 Lyapunov equation);
 * g_P, the least g this P certifies, is found by bisection on the direct form to 1e-12
 * relative; the check must hold at g_P (1 + 1e-6) and fail at g_P (1 - 1e-6): the two forms
 * agree to far better than 1e-6 (their roundings are ~1e-15 here: cond(P) ~ 3), and the
 * check's bound must not hide a sign. With a rate term: X' and Y' given, the direct form's
 * P' = [Y', 0; 0, d/dt N^2 / (Y - 1/X)] (N constant) by the chain rule. Also: the frozen
 * closed loop's H-infinity norm, from a dense frequency sweep here (2 x 2 singular values in
 * closed form), is below g_P (the bounded-real lemma), and the check does not depend on the
 * caller's M' beyond rounding (M' perturbed by 1e-6 relative: the same value to 1e-12, since
 * the check refines M' = N^-1 (1 - Y X) itself). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "lpvsyn_of_impl.h"

/* x' = -x + w1 + u, z = [x; u], y = x + w2 (n = 1, nw = 2, nz = 2, nu = ny = 1), in the layout
 * of the synthesis: B = [B1 B2] (ld 1), C = [C1; C2] and D = [D11 D12; D21 D22] (ld 3). */
static const double A[1] = {-1}, B[3] = {1, 0, 1}, C[3] = {1, 0, 1};
static const double D[9] = {0, 0, 0, 0, 0, 1, 0, 1, 0};
static const double AK = -2, BK = 1, CK = -0.5, DK = -0.3;

static mlpv__of_plant plant(const double *N, const double *Mt)
{
    mlpv__of_plant p = {1, 2, 1, 2, 1, 3, A, B, B + 2, C, C + 2, D, D + 6, D + 2, D + 8, N, Mt};
    return p;
}

/* The closed loop: Acl 2 x 2, Bcl 2 x 2, Ccl 2 x 2, Dcl 2 x 2 (column-major). */
static void closed_loop(double *Acl, double *Bcl, double *Ccl, double *Dcl)
{
    const double Acl_[4] = {A[0] + DK, BK, CK, AK};                 /* B2 = C2 = 1 */
    const double Bcl_[4] = {1, 0, DK, BK};                          /* [B1 + B2 DK D21; BK D21] */
    const double Ccl_[4] = {1, DK, 0, CK};                          /* [C1 + D12 DK C2, D12 CK] */
    const double Dcl_[4] = {0, 0, 0, DK};                           /* D11 + D12 DK D21 */
    memcpy(Acl, Acl_, sizeof Acl_), memcpy(Bcl, Bcl_, sizeof Bcl_);
    memcpy(Ccl, Ccl_, sizeof Ccl_), memcpy(Dcl, Dcl_, sizeof Dcl_);
}

/* P = [p0 p1; p1 p2] with Acl'P + P Acl = -I: three linear equations, by Cramer's rule. */
static void lyapunov(const double *a, double *P)
{
    double a11 = a[0], a21 = a[1], a12 = a[2], a22 = a[3];
    double M[3][3] = {{2 * a11, 2 * a21, 0}, {a12, a11 + a22, a21}, {0, 2 * a12, 2 * a22}}, r[3] = {-1, 0, -1};
    double det = M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
                 M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
    for (int c = 0; c < 3; c++) {
        double T[3][3];
        memcpy(T, M, sizeof T);
        for (int i = 0; i < 3; i++) T[i][c] = r[i];
        P[c] = (T[0][0] * (T[1][1] * T[2][2] - T[1][2] * T[2][1]) - T[0][1] * (T[1][0] * T[2][2] - T[1][2] * T[2][0]) +
                T[0][2] * (T[1][0] * T[2][1] - T[1][1] * T[2][0])) / det;
    }
}

/* The direct form (6 x 6) with P = [p0 p1; p1 p2] and P' = [d0 0; 0 d2]: 1 if < 0 (Cholesky of
 * its negative in long double succeeds with every pivot above 1e-13 of the diagonal). */
static int direct_holds(const double *P, const double *dP, double g)
{
    double Acl[4], Bcl[4], Ccl[4], Dcl[4];
    closed_loop(Acl, Bcl, Ccl, Dcl);
    long double M[6][6] = {{0}}, Pm[2][2] = {{P[0], P[1]}, {P[1], P[2]}};
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            long double s = 0, t = 0;
            for (int l = 0; l < 2; l++) s += (long double)Acl[l + 2 * i] * Pm[l][j] + Pm[i][l] * Acl[l + 2 * j];
            for (int l = 0; l < 2; l++) t += Pm[i][l] * Bcl[l + 2 * j];
            M[i][j] = s + (i == j ? dP[i] : 0);
            M[i][2 + j] = M[2 + j][i] = t;               /* P Bcl */
            M[4 + j][i] = M[i][4 + j] = Ccl[j + 2 * i];  /* Ccl' */
            M[4 + i][2 + j] = M[2 + j][4 + i] = Dcl[i + 2 * j];
        }
    for (int i = 2; i < 6; i++) M[i][i] = -g;
    for (int k = 0; k < 6; k++) { /* -M = L L' */
        long double d = -M[k][k];
        for (int l = 0; l < k; l++) d -= M[k][l] * M[k][l];
        if (!(d > 1e-13L * fabsl(M[k][k]))) return 0;
        d = sqrtl(d);
        M[k][k] = d;
        for (int i = k + 1; i < 6; i++) {
            long double s = -M[i][k];
            for (int l = 0; l < k; l++) s -= M[i][l] * M[k][l];
            M[i][k] = s / d;
        }
    }
    return 1;
}

/* The least g the direct form holds at, by bisection to 1e-12 relative. */
static double least_gamma(const double *P, const double *dP)
{
    double lo = 0, hi = 1;
    while (!direct_holds(P, dP, hi)) {
        hi *= 2;
        assert_true(hi < 1e6); /* the rate term leaves Acl'P + P Acl + P' < 0 */
    }
    while (hi - lo > 1e-12 * hi) {
        double mid = 0.5 * (lo + hi);
        if (direct_holds(P, dP, mid)) hi = mid;
        else lo = mid;
    }
    return hi;
}

/* The check's value with X, Y, N from P and X', Y' (M' = N^-1 (1 - Y X), times mt_scale). */
static double check_value(const double *P, double Xd, double Yd, double g, double mt_scale, double *bound)
{
    double X = P[2] / (P[0] * P[2] - P[1] * P[1]), Y = P[0], N = P[1], Mt = (1 - Y * X) / N * mt_scale;
    mlpv__of_plant p = plant(&N, &Mt);
    double cp, ab;
    int fail = 0;
    double v = mlpv__of_check(&p, &X, &Y, &Xd, &Yd, &AK, &BK, &CK, &DK, g, &cp, &ab, bound, &fail);
    assert_int_equal(fail, 0);
    assert_true(cp < 0); /* P > 0 */
    return v;
}

/* max over a dense log sweep of sigma_max(Ccl (jw - Acl)^-1 Bcl + Dcl). */
static double hinf_sweep(void)
{
    double Acl[4], Bcl[4], Ccl[4], Dcl[4], worst = 0;
    closed_loop(Acl, Bcl, Ccl, Dcl);
    for (int k = 0; k <= 200000; k++) {
        double w = k ? pow(10, -4 + 8.0 * k / 200000) : 0;
        double complex a = I * w - Acl[0], b = -Acl[2], c = -Acl[1], d = I * w - Acl[3], det = a * d - b * c;
        double complex R[4] = {d / det, -c / det, -b / det, a / det}, T[4], G[4]; /* (jw - Acl)^-1 */
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 2; j++) T[i + 2 * j] = R[i] * Bcl[2 * j] + R[i + 2] * Bcl[1 + 2 * j];
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 2; j++) G[i + 2 * j] = Ccl[i] * T[2 * j] + Ccl[i + 2] * T[1 + 2 * j] + Dcl[i + 2 * j];
        double p = creal(conj(G[0]) * G[0] + conj(G[1]) * G[1]), q = creal(conj(G[2]) * G[2] + conj(G[3]) * G[3]);
        double complex r = conj(G[0]) * G[2] + conj(G[1]) * G[3];
        double s2 = 0.5 * (p + q) + sqrt(0.25 * (p - q) * (p - q) + creal(r * conj(r)));
        worst = fmax(worst, sqrt(s2));
    }
    return worst;
}

static void test_agrees_with_direct_form(void **state)
{
    (void)state;
    double Acl[4], Bcl[4], Ccl[4], Dcl[4], P[3], bound;
    closed_loop(Acl, Bcl, Ccl, Dcl);
    lyapunov(Acl, P);
    const double zero[2] = {0, 0};
    double g = least_gamma(P, zero), h = hinf_sweep();
    double above = check_value(P, 0, 0, g * (1 + 1e-6), 1, &bound), below = check_value(P, 0, 0, g * (1 - 1e-6), 1, &bound);
    printf("P = [%.6g %.6g; . %.6g]: direct form holds from g_P = %.12g; check at g_P (1 +- 1e-6): %.3g, %.3g "
           "(bound %.3g); H-infinity (sweep) %.9g\n", P[0], P[1], P[2], g, above, below, bound, h);
    assert_true(above < 0 && below > 0);
    assert_true(bound > 0 && bound < 1e-12);
    assert_true(h <= g);
    double moved = check_value(P, 0, 0, g * (1 + 1e-6), 1 + 1e-6, &bound);
    printf("M' given 1e-6 off: check %.6g (exact M': %.6g)\n", moved, above);
    assert_true(fabs(moved - above) <= 1e-12);
}

static void test_rate_term(void **state)
{
    (void)state;
    double Acl[4], Bcl[4], Ccl[4], Dcl[4], P[3], bound;
    closed_loop(Acl, Bcl, Ccl, Dcl);
    lyapunov(Acl, P);
    double X = P[2] / (P[0] * P[2] - P[1] * P[1]), Y = P[0], N = P[1];
    /* X', Y': P22' = -N^2 (Y' + X'/X^2) / (Y - 1/X)^2 is about -283 (Y' + 0.16 X') here, so
     * these move P22' between -0.4 and +0.4 (the Lyapunov block is -I without them) */
    const double rates[3][2] = {{0.002, 0.001}, {-0.002, 0.001}, {0.003, -0.002}};
    for (int r = 0; r < 3; r++) {
        double Xd = rates[r][0], Yd = rates[r][1], e = Y - 1 / X;
        double dP[2] = {Yd, -N * N * (Yd + Xd / (X * X)) / (e * e)}; /* P22 = N^2 / (Y - 1/X) */
        double g = least_gamma(P, dP);
        double above = check_value(P, Xd, Yd, g * (1 + 1e-6), 1, &bound);
        double below = check_value(P, Xd, Yd, g * (1 - 1e-6), 1, &bound);
        printf("X' %g, Y' %g (P22' %.3g): direct form from g_P = %.12g; check at g_P (1 +- 1e-6): %.3g, %.3g\n", Xd, Yd, dP[1], g, above,
               below);
        assert_true(above < 0 && below > 0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_agrees_with_direct_form),
        cmocka_unit_test(test_rate_term),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
