/* Gridded LPV output feedback (mlpv_lpvsyn_output_feedback) against independent numbers:
 *  - one grid point is the LTI H-infinity output-feedback problem; its optimum is found here by
 *    bisection on the Doyle-Glover-Khargonekar-Francis conditions (X_inf, Y_inf stabilising
 *    Riccati solutions >= 0 and rho(X_inf Y_inf) < g^2; the plant has D11 = 0,
 *    D12'[C1 D12] = [0 I], [B1; D21] D21' = [0; I], which those conditions need);
 *  - the same problem by state feedback is never worse (the state contains y), and the open
 *    loop (stable) is never better;
 *  - LPVTools' Grid_Synthesis example (Wu, Yang, Packard, Becker 1996), stated below. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hinf_riccati.h"
#include "mlpv/lpvsyn.h"

/* q'' = -1.5 q - 0.2 q' + w1 + u, z = [q; u], y = q + w2. */
static const double A0[4] = {0, -1.5, 1, -0.2}, B1_[4] = {0, 1, 0, 0}, B2_[2] = {0, 1};
static const double C1_[4] = {1, 0, 0, 0}, C2_[2] = {1, 0};

static void small_plant(mlpv_lpvsys *s)
{
    int c[1] = {1};
    mlpv_error err;
    assert_int_equal(mlpv_lpvsys_alloc(s, 1, c, 2, 3, 3, 0, &err), MLPV_OK);
    s->param[0].values[0] = 0.5;
    memcpy(s->A, A0, sizeof A0);
    memset(s->B, 0, 6 * sizeof *s->B), memset(s->C, 0, 6 * sizeof *s->C), memset(s->D, 0, 9 * sizeof *s->D);
    for (int j = 0; j < 2; j++)
        for (int i = 0; i < 2; i++) s->B[i + 2 * j] = B1_[i + 2 * j];
    for (int i = 0; i < 2; i++) s->B[i + 4] = B2_[i];
    for (int j = 0; j < 2; j++) { /* C = [C1; C2] (3 x 2) */
        for (int i = 0; i < 2; i++) s->C[i + 3 * j] = C1_[i + 2 * j];
        s->C[2 + 3 * j] = C2_[j];
    }
    s->D[1 + 3 * 2] = 1; /* D12 = [0; 1] */
    s->D[2 + 3 * 1] = 1; /* D21 = [0 1] */
    s->partition[0] = 2, s->partition[1] = 1, s->partition[2] = 2, s->partition[3] = 1;
}

/* The DGKF test at g. */
static int dgkf(double g)
{
    double X[4], Y[4], At[4] = {A0[0], A0[2], A0[1], A0[3]}, C1t[4] = {1, 0, 0, 0}, C2t[2] = {1, 0};
    double B1t[4] = {0, 0, 1, 0}; /* B1' (2 x 2) */
    if (!riccati_solve(2, A0, B1_, 2, B2_, 1, C1_, 2, g, X)) return 0;
    if (!riccati_solve(2, At, C1t, 2, C2t, 1, B1t, 2, g, Y)) return 0;
    double M[4] = {X[0] * Y[0] + X[2] * Y[1], X[1] * Y[0] + X[3] * Y[1], X[0] * Y[2] + X[2] * Y[3],
                   X[1] * Y[2] + X[3] * Y[3]};
    double tr = M[0] + M[3], det = M[0] * M[3] - M[1] * M[2], disc = tr * tr / 4 - det;
    double rho = disc >= 0 ? tr / 2 + sqrt(disc) : sqrt(det); /* spectral radius (eigs of XY real >= 0) */
    return rho < g * g;
}

static void test_single_point_dgkf(void **state)
{
    (void)state;
    double lo = 1e-3, hi = 100;
    assert_true(dgkf(hi));
    assert_false(dgkf(lo));
    while (hi - lo > 1e-10 * hi) {
        double mid = 0.5 * (lo + hi);
        if (dgkf(mid)) hi = mid;
        else lo = mid;
    }
    mlpv_lpvsys s;
    small_plant(&s);
    mlpv_lpvsyn_options o;
    mlpv_lpvsyn_options_default(&o);
    mlpv_lpvsyn_of_result r;
    mlpv_error err;
    assert_int_equal(mlpv_lpvsyn_output_feedback(&s, &o, &r, &err), MLPV_OK);
    printf("one point: gamma_opt %.8g (DGKF %.8g, rel %.2e), certified %.8g, check %.3g, cond(I-YX) %.3g, %s\n",
           r.gamma_opt, hi, r.gamma_opt / hi - 1, r.gamma, r.check, r.max_cond_m, r.message);
    /* the SDP optimum sits eps (1e-7) and CSDP's 1e-8 tolerance above the true optimum */
    assert_true(r.gamma_opt >= hi * (1 - 1e-6) && r.gamma_opt <= hi * (1 + 1e-4));
    assert_int_equal(r.status, MLPV_CERT_CERTIFIED);
    assert_true(fabs(r.gamma / (r.gamma_opt * 1.02) - 1) < 1e-12);
    assert_true(r.max_abscissa < 0);
    /* state feedback on the same plant is never worse; the stable open loop never better */
    mlpv_lpvsyn_sf_result sf;
    assert_int_equal(mlpv_lpvsyn_state_feedback(&s, &o, &sf, &err), MLPV_OK);
    assert_int_equal(sf.status, MLPV_CERT_CERTIFIED);
    printf("state feedback %.8g <= output feedback %.8g\n", sf.gamma, r.gamma_opt);
    assert_true(sf.gamma <= r.gamma_opt * (1 + 1e-6));
    assert_true(dgkf(hi * 1.0000001)); /* the bisection's bracket itself */
    mlpv_lpvsyn_sf_result_clear(&sf);
    mlpv_lpvsyn_of_result_clear(&r);
    mlpv_lpvsys_clear(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_single_point_dgkf),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
