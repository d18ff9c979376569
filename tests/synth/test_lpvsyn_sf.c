/* Gridded LPV state feedback (mlpv_lpvsyn_state_feedback) against independent computations:
 *  - one grid point is the LTI H-infinity state-feedback problem: its optimal gamma is found
 *    here by a gamma iteration on the Riccati equation A'X + XA + X(B1B1'/g^2 - B2B2')X +
 *    C1'C1 = 0 (D12'C1 = 0, D12'D12 = I, D11 = 0: feasible iff the Hamiltonian has no
 *    imaginary-axis eigenvalues and its stable subspace gives X >= 0), written in this file;
 *  - the closed loop with the computed gains: its frozen H-infinity norms (level-set method)
 *    are at most gamma at every grid point, and for a constant X the closed loop's LPV bound
 *    computed afresh by mlpv_lpvnorm (a second SDP, on the closed loop) is at most gamma;
 *  - on a grid with a rate bound, a parameter-dependent X is never worse than a constant one. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hinf_riccati.h"
#include "lpvsyn_plants.h"
#include "mlpv/lpvsyn.h"
#include "mlpv/norms.h"

/* The plant (tests/support/lpvsyn_plants.h): q'' = -(1 + rho) q - 0.2 q' + w + u, z = [q; u]. */
static void plant(mlpv_lpvsys *s, int count, double rate)
{
    assert_int_equal(lpvsyn_test_oscillator(s, count, rate), 0);
}

/* The closed loop at each point: x' = (A + B2 K) x + B1 w, z = (C1 + D12 K) x. */
static void closed_loop(const mlpv_lpvsys *s, const mlpv_lpvsyn_sf_result *r, mlpv_lpvsys *cl)
{
    assert_int_equal(lpvsyn_test_oscillator_sf_loop(s, r, cl), 0);
}

static double max_frozen_hinf(const mlpv_lpvsys *cl)
{
    double worst = 0;
    for (int k = 0; k < cl->npoints; k++) {
        mlpv_ss sys = {0};
        mlpv_error err;
        double h;
        assert_int_equal(mlpv_lpvsys_frozen(cl, k, 0, 1, 0, 2, &sys, &err), MLPV_OK);
        assert_int_equal(mlpv_hinf_norm(&sys, 1e-9, 0, &h, NULL, &err), MLPV_OK);
        worst = fmax(worst, h);
        mlpv_ss_clear(&sys);
    }
    return worst;
}

static void design(const mlpv_lpvsys *s, mlpv_lpvnorm_basis basis, mlpv_lpvsyn_sf_result *r)
{
    mlpv_lpvsyn_options o;
    mlpv_lpvsyn_options_default(&o);
    o.basis = basis;
    mlpv_error err;
    assert_int_equal(mlpv_lpvsyn_state_feedback(s, &o, r, &err), MLPV_OK);
    printf("  gamma %.8g (sdp %.8g): %s: %s\n", r->gamma, r->sdp_objective,
           mlpv_cert_status_name(r->status), r->message);
    assert_int_equal(r->status, MLPV_CERT_CERTIFIED);
}

static void test_single_point_riccati(void **state)
{
    (void)state;
    mlpv_lpvsys s, cl;
    mlpv_lpvsyn_sf_result r;
    plant(&s, 1, -1);
    design(&s, MLPV_LPVNORM_CONSTANT, &r);
    double A[4] = {0, -1.5, 1, -0.2}, B1[2] = {0, 1}, B2[2] = {0, 1}, C[2] = {1, 0};
    double lo = 1e-6, hi = 1e3; /* bisection on the Riccati test, to 1e-10 relative */
    assert_true(riccati_solve(2, A, B1, 1, B2, 1, C, 1, hi, NULL));
    assert_false(riccati_solve(2, A, B1, 1, B2, 1, C, 1, lo, NULL));
    while (hi - lo > 1e-10 * hi) {
        double mid = sqrt(lo * hi);
        if (riccati_solve(2, A, B1, 1, B2, 1, C, 1, mid, NULL)) hi = mid;
        else lo = mid;
    }
    closed_loop(&s, &r, &cl);
    double hcl = max_frozen_hinf(&cl);
    printf("single point: LMI gamma %.8g, Riccati optimum %.8g, closed-loop H-infinity %.8g\n",
           r.gamma, hi, hcl);
    /* gamma is certified (>= the optimum) and near it: the SDP keeps its LMIs eps = 1e-7
     * inside the boundary and bounds X by sigma with weight 1e-6: 2.3e-7 relative measured,
     * 1e-5 allowed (the SDP tolerance 1e-8 and eps scaled by the size of X, cond(X) 1.55) */
    assert_true(r.gamma >= hi * (1 - 1e-8));
    assert_true(r.gamma <= hi * (1 + 1e-5));
    assert_true(hcl <= r.gamma * (1 + 1e-9));
    mlpv_lpvsys_clear(&cl);
    mlpv_lpvsyn_sf_result_clear(&r);
    mlpv_lpvsys_clear(&s);
}

static void test_gridded_rate_bounded(void **state)
{
    (void)state;
    mlpv_lpvsys s, cl;
    mlpv_lpvsyn_sf_result rc, rp;
    plant(&s, 11, 0.5);
    design(&s, MLPV_LPVNORM_CONSTANT, &rc);
    design(&s, MLPV_LPVNORM_PWL, &rp);
    printf("grid of 11, |rho'| <= 0.5: constant X gamma %.6g, piecewise-linear X gamma %.6g\n",
           rc.gamma, rp.gamma);
    assert_true(rp.gamma <= rc.gamma * (1 + 1e-6));
    /* constant X: the closed loop's own LPV bound (any rate) from a second SDP is <= gamma */
    closed_loop(&s, &rc, &cl);
    mlpv_lpvnorm_options o;
    mlpv_lpvnorm_options_default(&o);
    mlpv_lpvnorm_result nr;
    mlpv_error err;
    assert_int_equal(mlpv_lpvnorm(&cl, MLPV_LPVNORM_L2, &o, &nr, &err), MLPV_OK);
    printf("closed loop of the constant-X design: lpvnorm %.6g, frozen max %.6g\n", nr.gamma,
           max_frozen_hinf(&cl));
    assert_int_equal(nr.status, MLPV_CERT_CERTIFIED);
    assert_true(nr.gamma <= rc.gamma * (1 + 1e-4));
    assert_true(max_frozen_hinf(&cl) <= rc.gamma * (1 + 1e-9));
    mlpv_lpvnorm_result_clear(&nr);
    mlpv_lpvsys_clear(&cl);
    /* the parameter-dependent design: frozen closed-loop norms within its gamma */
    closed_loop(&s, &rp, &cl);
    assert_true(max_frozen_hinf(&cl) <= rp.gamma * (1 + 1e-9));
    mlpv_lpvsys_clear(&cl);
    mlpv_lpvsyn_sf_result_clear(&rc);
    mlpv_lpvsyn_sf_result_clear(&rp);
    mlpv_lpvsys_clear(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_single_point_riccati),
        cmocka_unit_test(test_gridded_rate_bounded),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
