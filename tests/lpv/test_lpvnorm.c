/* The rate-bounded induced-L2 analysis (mlpv_lpvnorm) against published and independently
 * computed numbers:
 *  - LPVTools' documented LPV Analysis example (Grid_Analysis; Peni & Seiler, ACC 2015):
 *    G = ss(-1, 1, 1, 0) = 1/(s+1), delta = pgrid('delta', linspace(-1, 1, 10)),
 *    H = delta*G - G*delta. Realisation used here: x1' = -x1 + u, x2' = -x2 + delta u,
 *    e = delta x1 - x2 (A = -I, B = [1; delta], C = [delta, -1], D = 0). Every frozen H has
 *    norm 0; lpvnorm(H) (arbitrarily fast delta, constant Lyapunov matrix) is published as
 *    1.0024. With rate bounds |delta'| <= beta and the basis Xb = [1; delta; delta^2;
 *    delta^3] the demo plots the bound against beta (logspace(-2, log10(4), 15)) and states
 *    it is "on the order of 1%" at beta = 0.01 and "on the order of 20%" at beta = 0.2.
 *  - A single grid point is an LTI system: the bound equals its H-infinity norm (computed
 *    by the level-set method of lpv/norms, an independent algorithm).
 * Every answer must pass our check, and must not be below what an actual parameter motion
 * achieves: for this H, z = delta x1 - x2 obeys z' = -z + delta' x1, so H u = G(delta' G u)
 * exactly: the true induced norm is at most beta ||G||^2 = beta, and a ramp delta = -1 +
 * beta t with u = 1 on [0, 2 / beta] gives a lower bound close to beta for small beta
 * (simulated below, exactly: both states are first-order with piecewise-constant input). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lpvnorm_impl.h"
#include "mlpv/lpvsys.h"
#include "mlpv/norms.h"

/* H = delta G - G delta on n grid values of delta in [-1, 1], rate |delta'| <= beta
 * (beta < 0: unbounded); with_basis: [1, d, d^2, d^3] with their gradients. */
static void commutator(mlpv_lpvsys *s, int n, double beta, int with_basis)
{
    int count[1] = {n};
    mlpv_error err;
    assert_int_equal(mlpv_lpvsys_alloc(s, 1, count, 2, 1, 1, with_basis ? 4 : 0, &err), MLPV_OK);
    snprintf(s->param[0].name, MLPV_NAME_LEN, "delta");
    if (beta >= 0) s->param[0].rate[0] = -beta, s->param[0].rate[1] = beta;
    for (int k = 0; k < n; k++) {
        double d = n == 1 ? 0 : -1 + 2.0 * k / (n - 1);
        s->param[0].values[k] = d;
        double *A = s->A + 4 * k, *B = s->B + 2 * k, *C = s->C + 2 * k;
        A[0] = -1, A[1] = 0, A[2] = 0, A[3] = -1;
        B[0] = 1, B[1] = d;
        C[0] = d, C[1] = -1;
        s->D[k] = 0;
        if (with_basis)
            for (int b = 0; b < 4; b++) {
                s->basis[k * 4 + b] = pow(d, b);
                s->grad[k * 4 + b] = b ? b * pow(d, b - 1) : 0;
            }
    }
}

static double bound(const mlpv_lpvsys *s, mlpv_lpvnorm_basis basis, mlpv_lpvnorm_result *r)
{
    mlpv_lpvnorm_options o;
    mlpv_lpvnorm_options_default(&o);
    o.basis = basis;
    mlpv_error err;
    assert_int_equal(mlpv_lpvnorm(s, MLPV_LPVNORM_L2, &o, r, &err), MLPV_OK);
    printf("  gamma %.6f (sdp %.6f), %s: %s; dense check %.3g over %d points\n", r->gamma,
           r->sdp_objective, mlpv_cert_status_name(r->status), r->message, r->dense_check,
           r->dense_points);
    assert_int_equal(r->status, MLPV_CERT_CERTIFIED);
    assert_true(r->check < -1e-10);
    return r->gamma;
}

/* Published: 1.0024 on the 10-point grid with a constant Lyapunov matrix (arbitrary rate).
 * The optimum of those LMIs is 1 exactly: P = I gives A'P + PA + PBB'P + C'C = (d^2 - 1) I
 * <= 0 at gamma = 1 for every |d| <= 1, with equality at d = +-1, where no P does better
 * (CSDP's optimum agrees to 1e-6). LPVTools solves with LMI Lab's mincx, whose default
 * relative accuracy is 1e-2: 1.0024 is that solver's stopping point, 0.24 % above the
 * optimum. So: ours is certified, within 1e-5 of 1, and not above the published 1.0024. */
static void test_grid_analysis_unbounded(void **state)
{
    (void)state;
    mlpv_lpvsys s;
    mlpv_lpvnorm_result r;
    commutator(&s, 10, -1, 0);
    double g = bound(&s, MLPV_LPVNORM_CONSTANT, &r);
    printf("LPVTools Grid_Analysis, unbounded rate: mlpv %.6f, published 1.0024, optimum 1\n", g);
    assert_true(fabs(g - 1.0) < 1e-5);
    assert_true(g <= 1.0024);
    /* arbitrarily fast: the file's basis varies with delta, so it is left out (constant P) */
    mlpv_lpvnorm_result_clear(&r);
    mlpv_lpvsys_clear(&s);
    commutator(&s, 10, -1, 1);
    mlpv_lpvnorm_options o;
    mlpv_lpvnorm_options_default(&o);
    o.basis = MLPV_LPVNORM_FILE_BASIS;
    mlpv_error err;
    assert_int_equal(mlpv_lpvnorm(&s, MLPV_LPVNORM_L2, &o, &r, &err), MLPV_OK);
    assert_int_equal(r.nbasis, 1);
    assert_true(fabs(r.gamma - 1.0) < 1e-5);
    assert_non_null(strstr(r.message, "left out"));
    mlpv_lpvnorm_result_clear(&r);
    mlpv_lpvsys_clear(&s);
}

/* ||z|| / ||u|| for delta = -1 + beta t, u = 1 on [0, T = 2 / beta], 0 after (then delta
 * stays at 1), simulated exactly with step h: a lower bound on the induced norm. */
static double ramp_lower_bound(double beta)
{
    double T = 2 / beta, h = 1e-3, e = exp(-h), x1 = 0, z = 0, zz = 0;
    for (double t = 0; t < T + 40; t += h) {
        double u = t < T ? 1 : 0, dd = t < T ? beta : 0;
        double z_in = dd * x1; /* delta' x1, held over the step (x1 moves by O(h)) */
        x1 = x1 * e + u * (1 - e);
        z = z * e + z_in * (1 - e);
        zz += z * z * h;
    }
    return sqrt(zz / T);
}

/* With rate bounds and the demo's basis [1, d, d^2, d^3]: LPVTools' plot and text give
 * about 1 % of ||G|| = 1 at beta = 0.01 and about 20 % at beta = 0.2. Exact facts for this
 * H: the true norm is at most beta and at least the ramp's lower bound. The bound grows with
 * beta and stays below the arbitrary-rate bound 1. */
static void test_grid_analysis_rates(void **state)
{
    (void)state;
    double betas[] = {0.01, 0.2, 1, 4}, prev = 0;
    for (int i = 0; i < 4; i++) {
        mlpv_lpvsys s;
        mlpv_lpvnorm_result r;
        commutator(&s, 10, betas[i], 1);
        double g = bound(&s, MLPV_LPVNORM_FILE_BASIS, &r), lb = ramp_lower_bound(betas[i]);
        printf("beta %.3g: gamma %.5f, ramp lower bound %.5f, true norm <= %.3g\n", betas[i], g,
               lb, betas[i]);
        assert_true(g >= lb * (1 - 1e-3)); /* 1e-3: the held delta' x1 over a 1 ms step */
        assert_true(g > prev && g < 1.0);
        prev = g;
        if (i == 0) assert_true(fabs(g - 0.01) < 0.0005); /* "on the order of 1 %" */
        if (i == 1) assert_true(fabs(g - 0.2) < 0.02);    /* "on the order of 20 %" */
        mlpv_lpvnorm_result_clear(&r);
        mlpv_lpvsys_clear(&s);
    }
}

/* The look between the grid points evaluates the true P(delta) of the cubic basis: the same
 * check, done here with the exact polynomials on the 4x denser grid (37 points), agrees with
 * dense_check (which interpolates the file's values and gradients by cubic Hermite). And it
 * says what gridding hides: at beta = 0.2 the LMI fails slightly between the points (the
 * bound is certified at the 10 points only), at beta = 0.01 it holds. */
static void test_between_points(void **state)
{
    (void)state;
    double betas[2] = {0.01, 0.2};
    for (int q = 0; q < 2; q++) {
        mlpv_lpvsys s, dz;
        mlpv_lpvnorm_result r;
        commutator(&s, 10, betas[q], 1);
        commutator(&dz, 37, betas[q], 1);
        bound(&s, MLPV_LPVNORM_FILE_BASIS, &r);
        mlpv_lpvnorm_options o;
        mlpv_lpvnorm_options_default(&o);
        o.basis = MLPV_LPVNORM_FILE_BASIS;
        mlpv__lpvn_basis b;
        char note[100];
        mlpv_error err;
        assert_int_equal(mlpv__lpvn_basis_make(&dz, &o, &b, note, sizeof note, &err), MLPV_OK);
        double worst = -INFINITY, coef[4 * 4];
        int fail = 0;
        for (int k = 0; k < 37; k++) { /* the exact basis of dz at its own grid points */
            double val[4], grad[8];
            int ns[1];
            mlpv__lpvn_basis_eval(&b, &dz.param[0].values[k], val, grad, ns);
            int nc = mlpv__lpvn_rate_terms(&b, grad, ns, coef);
            double v = mlpv__lpvn_check_point(&b, MLPV_LPVNORM_L2, r.P, r.gamma, dz.A + 4 * k,
                                              dz.B + 2 * k, dz.C + 2 * k, dz.D + k, val, coef,
                                              nc, &fail);
            if (v > worst) worst = v;
        }
        assert_false(fail);
        printf("beta %g: between the points, exact %.6g, dense_check %.6g\n", betas[q], worst,
               r.dense_check);
        assert_true(fabs(worst - r.dense_check) <= 1e-9 + 1e-6 * fabs(worst));
        if (q == 0) assert_true(r.dense_check < 0);
        if (q == 1) assert_true(r.dense_check > 0 && r.dense_check < 1e-3);
        mlpv__lpvn_basis_clear(&b);
        mlpv_lpvnorm_result_clear(&r);
        mlpv_lpvsys_clear(&s);
        mlpv_lpvsys_clear(&dz);
    }
}

/* One grid point: the LPV bound is the LTI H-infinity norm (level-set method, lpv/norms). */
static void test_single_point_is_hinf(void **state)
{
    (void)state;
    int count[1] = {1};
    mlpv_lpvsys s;
    mlpv_error err;
    assert_int_equal(mlpv_lpvsys_alloc(&s, 1, count, 3, 2, 2, 0, &err), MLPV_OK);
    /* a lightly damped mode and a real pole, two inputs and outputs, D != 0 */
    double A[9] = {0, -25, 0, 1, -0.4, 0.3, 0, 0, -2};
    double B[6] = {0, 1, 0.5, 0, 0.2, 1};
    double C[6] = {1, 0, 0, 0.3, 0.4, 1};
    double D[4] = {0.1, 0, 0, 0.05};
    memcpy(s.A, A, sizeof A), memcpy(s.B, B, sizeof B), memcpy(s.C, C, sizeof C);
    memcpy(s.D, D, sizeof D);
    s.param[0].rate[0] = -1, s.param[0].rate[1] = 1;
    mlpv_lpvnorm_result r;
    double g = bound(&s, MLPV_LPVNORM_PWL, &r);
    mlpv_ss sys = {0};
    double hinf;
    assert_int_equal(mlpv_lpvsys_frozen(&s, 0, 0, 2, 0, 2, &sys, &err), MLPV_OK);
    assert_int_equal(mlpv_hinf_norm(&sys, 1e-9, 0, &hinf, NULL, &err), MLPV_OK);
    printf("single point: lpvnorm %.8g, H-infinity %.8g\n", g, hinf);
    /* gamma >= the norm always (a certified bound); above it by the SDP's eps margin and the
     * back-off (gamma_backoff 1e-5 at most 1e-3 after three passes): 1e-4 relative here */
    assert_true(g >= hinf * (1 - 1e-9));
    assert_true(g <= hinf * (1 + 1e-4));
    mlpv_ss_clear(&sys);
    mlpv_lpvnorm_result_clear(&r);
    mlpv_lpvsys_clear(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_grid_analysis_unbounded),
        cmocka_unit_test(test_grid_analysis_rates),
        cmocka_unit_test(test_between_points),
        cmocka_unit_test(test_single_point_is_hinf),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
