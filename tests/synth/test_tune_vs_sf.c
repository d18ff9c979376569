/* A constant-gain state feedback tuned by NLopt is never better than the LPV state-feedback
 * optimum on the same problem (issue lpv-synthesis, item 6).
 *
 * Why the inequality holds, and which one: for a constant gain K, let P > 0 be a constant
 * Lyapunov matrix proving the closed loop's bounded-real LMI at g (mlpv_lpvnorm with the
 * constant basis, run on the closed loop A + B2 K, C1 + D12 K). Then X = P^-1 and W_k = K X
 * satisfy the state-feedback LMIs of mlpv_lpvsyn_state_feedback with the constant basis at the
 * same g at every grid point and rate vertex (the same LMI after the congruence diag(X, I, I);
 * the rate term vanishes for a constant X). So
 *     gamma_SF(constant X) <= lpvnorm bound of K  (both as LMI optima),
 * and the rate-dependent (hat) basis only lowers gamma_SF further. What can be computed for the
 * tuned K brackets its true worst-case induced gain: the worst frozen H-infinity norm (frozen
 * parameters are admissible motions, rho' = 0 in the rate box) from below, its lpvnorm bound
 * from above. The frozen norm itself need NOT exceed gamma_SF (gamma_SF covers moving
 * parameters, the frozen norm does not), so it is reported, not compared. Tolerance of the
 * comparison: 1e-5 relative, the SDPs' own slack (each LMI <= -1e-7 I and a size term of
 * weight 1e-6; measured 2.3e-7 relative at one point, test_lpvsyn_sf.c).
 *
 * The tuning: K = [k1 k2] minimising the worst frozen closed-loop H-infinity norm over the 11
 * grid points (the library's level-set H-infinity norm, lpv/norms/hinf.c), NLopt's Subplex from
 * K = 0, unstable closed loops penalised. Also: the certified state-feedback gamma bounds its
 * own closed loops' frozen norms. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <nlopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lpvsyn_plants.h"
#include "mlpv/lpvsyn.h"
#include "mlpv/norms.h"

/* The closed loop with K at every point (sf NULL) or sf's K_k at point k. */
static void closed_loop(const mlpv_lpvsys *s, const double *K, const mlpv_lpvsyn_sf_result *sf, mlpv_lpvsys *cl)
{
    const double *Kk[16] = {0};
    assert_true(s->npoints <= 16);
    for (int k = 0; k < s->npoints; k++) Kk[k] = K;
    assert_int_equal(sf ? lpvsyn_test_oscillator_sf_loop(s, sf, cl) : lpvsyn_test_oscillator_loop(s, Kk, cl), 0);
}

/* The worst frozen H-infinity norm of a closed loop, +INFINITY if a point is unstable. */
static double worst_frozen(const mlpv_lpvsys *cl)
{
    double worst = 0;
    for (int k = 0; k < cl->npoints; k++) {
        mlpv_ss sys = {0};
        mlpv_error err;
        double h = INFINITY, re[2], im[2];
        assert_int_equal(mlpv_lpvsys_frozen(cl, k, 0, 1, 0, 2, &sys, &err), MLPV_OK);
        assert_int_equal(mlpv_mat_eig(&sys.A, re, im, &err), MLPV_OK);
        if (re[0] < 0 && re[1] < 0 && mlpv_hinf_norm(&sys, 1e-9, 0, &h, NULL, &err) != MLPV_OK) h = INFINITY;
        if (!(re[0] < 0 && re[1] < 0)) h = INFINITY;
        worst = fmax(worst, h);
        mlpv_ss_clear(&sys);
    }
    return worst;
}

typedef struct {
    const mlpv_lpvsys *s;
    int evals;
} tune_data;

static double objective(unsigned n, const double *K, double *grad, void *data)
{
    (void)n, (void)grad;
    tune_data *d = data;
    mlpv_lpvsys cl;
    closed_loop(d->s, K, NULL, &cl);
    double w = worst_frozen(&cl);
    mlpv_lpvsys_clear(&cl);
    d->evals++;
    return isfinite(w) ? w : 1e6; /* unstable somewhere */
}

static void test_tuned_constant_gain_vs_sf(void **state)
{
    (void)state;
    mlpv_lpvsys s;
    assert_int_equal(lpvsyn_test_oscillator(&s, 11, 0.5), 0);
    mlpv_error err;
    mlpv_lpvsyn_options o;
    mlpv_lpvsyn_options_default(&o);
    mlpv_lpvsyn_sf_result sfc, sfp;
    assert_int_equal(mlpv_lpvsyn_state_feedback(&s, &o, &sfc, &err), MLPV_OK);
    o.basis = MLPV_LPVNORM_PWL;
    assert_int_equal(mlpv_lpvsyn_state_feedback(&s, &o, &sfp, &err), MLPV_OK);
    assert_int_equal(sfc.status, MLPV_CERT_CERTIFIED);
    assert_int_equal(sfp.status, MLPV_CERT_CERTIFIED);

    /* tune */
    tune_data d = {&s, 0};
    nlopt_opt opt = nlopt_create(NLOPT_LN_SBPLX, 2);
    double lb[2] = {-30, -30}, ub[2] = {30, 30}, K[2] = {0, 0}, fK = NAN;
    nlopt_set_lower_bounds(opt, lb), nlopt_set_upper_bounds(opt, ub);
    nlopt_set_min_objective(opt, objective, &d);
    nlopt_set_xtol_rel(opt, 1e-7), nlopt_set_maxeval(opt, 3000);
    int code = nlopt_optimize(opt, K, &fK);
    nlopt_destroy(opt);
    assert_true(code > 0 && isfinite(fK) && fK < 1e6);

    /* the tuned gain's closed loop: frozen (lower) and lpvnorm (upper) bounds of its induced gain */
    mlpv_lpvsys cl;
    closed_loop(&s, K, NULL, &cl);
    double frozen = worst_frozen(&cl);
    mlpv_lpvnorm_options no;
    mlpv_lpvnorm_options_default(&no);
    mlpv_lpvnorm_result nr;
    assert_int_equal(mlpv_lpvnorm(&cl, MLPV_LPVNORM_L2, &no, &nr, &err), MLPV_OK);
    printf("tuned K = [%.6g %.6g] (NLopt code %d, %d evaluations): worst frozen norm %.7g, lpvnorm bound %.7g "
           "(%s)\n", K[0], K[1], code, d.evals, frozen, nr.gamma, mlpv_cert_status_name(nr.status));
    printf("state feedback: constant X: SDP minimum %.7g, certified %.7g; hats: SDP minimum %.7g, certified %.7g\n",
           sfc.sdp_objective, sfc.gamma, sfp.sdp_objective, sfp.gamma);
    assert_int_equal(nr.status, MLPV_CERT_CERTIFIED);
    assert_true(frozen <= nr.gamma * (1 + 1e-9)); /* the two bounds bracket the induced gain */
    /* the inequality that must hold (the header says why), to the SDPs' slack */
    assert_true(sfc.sdp_objective <= nr.gamma * (1 + 1e-5));
    assert_true(sfp.sdp_objective <= sfc.sdp_objective * (1 + 1e-5));
    /* the certified gammas: the SDP minimum, backed off only as far as our check needed */
    assert_true(sfc.gamma >= sfc.sdp_objective && sfc.gamma <= sfc.sdp_objective * (1 + o.backoff));
    mlpv_lpvnorm_result_clear(&nr);
    mlpv_lpvsys_clear(&cl);

    /* each certified gamma bounds its own closed loops' frozen norms */
    const mlpv_lpvsyn_sf_result *r[2] = {&sfc, &sfp};
    for (int i = 0; i < 2; i++) {
        closed_loop(&s, NULL, r[i], &cl);
        double f = worst_frozen(&cl);
        printf("state feedback (%s): frozen closed-loop max %.7g <= certified %.7g\n", i ? "hats" : "constant X", f,
               r[i]->gamma);
        assert_true(f <= r[i]->gamma * (1 + 1e-9));
        mlpv_lpvsys_clear(&cl);
    }
    mlpv_lpvsyn_sf_result_clear(&sfc);
    mlpv_lpvsyn_sf_result_clear(&sfp);
    mlpv_lpvsys_clear(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tuned_constant_gain_vs_sf),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
