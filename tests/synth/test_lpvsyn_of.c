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
#include "mlpv/norms.h"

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

/* The frozen closed loop at point k (rho' = 0), formed here from the returned controller:
 * its H-infinity norm by the level-set method (lpv/norms/hinf.c), an algorithm independent
 * of the SDP and of the check. */
static double frozen_cl_hinf(const mlpv_lpvsys *s, const mlpv_lpvsyn_of_result *r, int k)
{
    int n = s->nx, NU = s->nu, NY = s->ny, nw = s->partition[0], nu = s->partition[1];
    int nz = s->partition[2], ny = s->partition[3];
    const double *A = s->A + (size_t)k * n * n, *B = s->B + (size_t)k * n * NU;
    const double *C = s->C + (size_t)k * NY * n, *D = s->D + (size_t)k * NY * NU;
#define P_B(i, j) B[(i) + (size_t)(j) * n]
#define P_C(i, j) C[(i) + (size_t)(j) * NY]
#define P_D(i, j) D[(i) + (size_t)(j) * NY]
    const mlpv_mat *AK = &r->AK[k], *BK = &r->BK[k], *CK = &r->CK[k], *DK = &r->DK[k];
    mlpv_ss cl;
    mlpv_error err;
    assert_int_equal(mlpv_ss_alloc(&cl, 2 * n, nw, nz, &err), MLPV_OK);
    /* u = C_K xk + D_K y, y = C2 x + D21 w: u = D_K C2 x + C_K xk + D_K D21 w */
    double *Ux = calloc((size_t)nu * (2 * n + nw), sizeof *Ux); /* u as [x xk w] */
    for (int a = 0; a < nu; a++) {
        for (int j = 0; j < n; j++) {
            for (int b = 0; b < ny; b++) Ux[a + (size_t)j * nu] += MLPV_AT(DK, a, b) * P_C(nz + b, j);
            Ux[a + (size_t)(n + j) * nu] = MLPV_AT(CK, a, j);
        }
        for (int j = 0; j < nw; j++)
            for (int b = 0; b < ny; b++) Ux[a + (size_t)(2 * n + j) * nu] += MLPV_AT(DK, a, b) * P_D(nz + b, j);
    }
    for (int j = 0; j < 2 * n + nw; j++) {
        for (int i = 0; i < n; i++) { /* x' = A x + B1 w + B2 u */
            double v = j < n ? A[i + (size_t)j * n] : j >= 2 * n ? P_B(i, j - 2 * n) : 0;
            for (int a = 0; a < nu; a++) v += P_B(i, nw + a) * Ux[a + (size_t)j * nu];
            if (j < 2 * n) MLPV_AT(&cl.A, i, j) = v;
            else MLPV_AT(&cl.B, i, j - 2 * n) = v;
        }
        for (int i = 0; i < n; i++) { /* xk' = A_K xk + B_K (C2 x + D21 w) */
            double v = j >= n && j < 2 * n ? MLPV_AT(AK, i, j - n) : 0;
            for (int b = 0; b < ny; b++)
                v += MLPV_AT(BK, i, b) * (j < n ? P_C(nz + b, j) : j >= 2 * n ? P_D(nz + b, j - 2 * n) : 0);
            if (j < 2 * n) MLPV_AT(&cl.A, n + i, j) = v;
            else MLPV_AT(&cl.B, n + i, j - 2 * n) = v;
        }
        for (int i = 0; i < nz; i++) { /* z = C1 x + D11 w + D12 u */
            double v = j < n ? P_C(i, j) : j >= 2 * n ? P_D(i, j - 2 * n) : 0;
            for (int a = 0; a < nu; a++) v += P_D(i, nw + a) * Ux[a + (size_t)j * nu];
            if (j < 2 * n) MLPV_AT(&cl.C, i, j) = v;
            else MLPV_AT(&cl.D, i, j - 2 * n) = v;
        }
    }
    double norm = NAN;
    assert_int_equal(mlpv_hinf_norm(&cl, 1e-9, 0, &norm, NULL, &err), MLPV_OK);
    free(Ux);
    mlpv_ss_clear(&cl);
    return norm;
#undef P_B
#undef P_C
#undef P_D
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
    printf("one point: gamma_opt %.8g (DGKF %.8g, rel %.2e), certified %.8g, check %.3g (bound %.3g), cond(M') "
           "%.3g, %s\n", r.gamma_opt, hi, r.gamma_opt / hi - 1, r.gamma, r.check, r.check_bound, r.max_cond_m,
           r.message);
    /* the SDP optimum sits eps (1e-7) and CSDP's 1e-8 tolerance above the true optimum */
    assert_true(r.gamma_opt >= hi * (1 - 1e-6) && r.gamma_opt <= hi * (1 + 1e-4));
    assert_int_equal(r.status, MLPV_CERT_CERTIFIED);
    assert_true(fabs(r.gamma / (r.gamma_opt * 1.02) - 1) < 1e-12);
    assert_true(r.max_abscissa < 0);
    double hn = frozen_cl_hinf(&s, &r, 0);
    printf("closed-loop H-infinity norm %.8g <= certified gamma %.8g\n", hn, r.gamma);
    /* the controller is not optimal (backed off) but must achieve gamma, and cannot beat DGKF */
    assert_true(hn <= r.gamma * (1 + 1e-9) && hn >= hi * (1 - 1e-6));
    /* state feedback on the same plant is never worse; the stable open loop never better */
    mlpv_lpvsyn_sf_result sf;
    assert_int_equal(mlpv_lpvsyn_state_feedback(&s, &o, &sf, &err), MLPV_OK);
    assert_int_equal(sf.status, MLPV_CERT_CERTIFIED);
    printf("state feedback %.8g <= output feedback %.8g\n", sf.gamma, r.gamma_opt);
    assert_true(sf.gamma <= r.gamma_opt * (1 + 1e-6));
    assert_true(dgkf(hi * 1.0000001)); /* the bisection's bracket itself */
    /* the open loop (u = 0; A stable) is a stabilising controller: its norm bounds gamma_opt */
    mlpv_ss ol;
    assert_int_equal(mlpv_ss_alloc(&ol, 2, 2, 2, &err), MLPV_OK);
    memcpy(ol.A.data, A0, sizeof A0), memcpy(ol.B.data, B1_, sizeof B1_), memcpy(ol.C.data, C1_, sizeof C1_);
    double oln = NAN;
    assert_int_equal(mlpv_hinf_norm(&ol, 1e-9, 0, &oln, NULL, &err), MLPV_OK);
    printf("open loop %.8g >= output feedback %.8g\n", oln, r.gamma_opt);
    assert_true(oln >= r.gamma_opt);
    mlpv_ss_clear(&ol);
    mlpv_lpvsyn_sf_result_clear(&sf);
    mlpv_lpvsyn_of_result_clear(&r);
    mlpv_lpvsys_clear(&s);
}

/* The small plant on rho in [0, 1] (A21 = -(1 + rho)), 5 points, |rho'| <= 0.5, X and Y on the
 * file's basis [1, rho]: the controller depends on rho'. Certified, and at every point the
 * frozen closed loop (rho' = 0, formed in the test) has H-infinity norm <= gamma and >= the
 * single-point optimum there (DGKF at rho = 0.5 for that point's own check). */
static void test_gridded_rate_dependent(void **state)
{
    (void)state;
    mlpv_lpvsys one, s;
    small_plant(&one);
    int c[1] = {5};
    mlpv_error err;
    assert_int_equal(mlpv_lpvsys_alloc(&s, 1, c, 2, 3, 3, 2, &err), MLPV_OK);
    s.param[0].rate[0] = -0.5, s.param[0].rate[1] = 0.5;
    for (int k = 0; k < 5; k++) {
        double rho = k / 4.0;
        s.param[0].values[k] = rho;
        memcpy(s.A + 4 * k, one.A, 4 * sizeof *s.A), memcpy(s.B + 6 * k, one.B, 6 * sizeof *s.B);
        memcpy(s.C + 6 * k, one.C, 6 * sizeof *s.C), memcpy(s.D + 9 * k, one.D, 9 * sizeof *s.D);
        s.A[4 * k + 1] = -(1 + rho);
        s.basis[2 * k] = 1, s.basis[2 * k + 1] = rho, s.grad[2 * k] = 0, s.grad[2 * k + 1] = 1;
    }
    memcpy(s.partition, one.partition, sizeof s.partition);
    mlpv_lpvsyn_options o;
    mlpv_lpvsyn_options_default(&o);
    o.basis = o.ybasis = MLPV_LPVNORM_FILE_BASIS;
    mlpv_lpvsyn_of_result r;
    assert_int_equal(mlpv_lpvsyn_output_feedback(&s, &o, &r, &err), MLPV_OK);
    printf("5 points, |rho'| <= 0.5, basis [1, rho]: gamma_opt %.8g, certified %.8g; %s\n", r.gamma_opt, r.gamma,
           r.message);
    assert_int_equal(r.status, MLPV_CERT_CERTIFIED);
    assert_true(r.rate_dependent && r.AK_rate != NULL);
    double worst = 0;
    for (int k = 0; k < 5; k++) {
        double hn = frozen_cl_hinf(&s, &r, k);
        worst = fmax(worst, hn);
        assert_true(hn <= r.gamma * (1 + 1e-9));
    }
    /* the single point rho = 0.5 (point 3) is one of the grid's: the grid cannot do better there */
    mlpv_lpvsyn_options_default(&o); /* one point: constant X, Y */
    mlpv_lpvsyn_of_result r1;
    assert_int_equal(mlpv_lpvsyn_output_feedback(&one, &o, &r1, &err), MLPV_OK);
    printf("frozen closed-loop max %.8g <= gamma %.8g; single point gamma_opt %.8g <= grid gamma_opt\n", worst,
           r.gamma, r1.gamma_opt);
    assert_true(r1.gamma_opt <= r.gamma_opt * (1 + 1e-5));
    mlpv_lpvsyn_of_result_clear(&r1);
    mlpv_lpvsyn_of_result_clear(&r);
    mlpv_lpvsys_clear(&s);
    mlpv_lpvsys_clear(&one);
}

/* LPVTools' Grid_Synthesis example (Documentation/GettingStarted/MiniTutorials/Grid_Synthesis;
 * Wu, Yang, Packard, Becker, IJRNC 6 (1996) 983-998): G with states x1..x4,
 *   x' = [0.75 2 cos p sin p; 0 0.5 -sin p cos p; 0 0 -10 0; 0 0 0 -10] x
 *        + [0; 3; 0; 0] f + [0 0; 0 0; 10 0; 0 10] u,   v = [x1; x2],
 * p on linspace(-pi, pi, 7), |p'| <= 5; weights Wp = I2, Wn = 10(s+10)/(s+1000) I2, Wf = 1,
 * Wu = I2/280, Wr = 20/(s+0.2) I2; inputs [df; dr(2); dn(2); u(2)], outputs
 * [Wu u; Wp (v - Wr dr); v - Wr dr + Wn dn] (its sysic). Realisations here: Wr: xr' = -0.2 xr
 * + 4 dr, r = 5 xr; Wn: xn' = -1000 xn + 99 dn, n = -100 xn + 10 dn (the same transfer
 * functions; gamma does not depend on the realisation). X and Y on the basis [1, cos p, sin p].
 * Published: lpvsyn with BackOffFactor 1.02 returns 0.9250, the gamma fixed in its second
 * (back-off) stage, i.e. 1.02 times the first stage's minimum found by LMI Lab. */
static void wu_plant(mlpv_lpvsys *s)
{
    int c[1] = {7}, n = 8, NU = 7, NY = 6;
    mlpv_error err;
    assert_int_equal(mlpv_lpvsys_alloc(s, 1, c, n, NU, NY, 3, &err), MLPV_OK);
    s->param[0].rate[0] = -5, s->param[0].rate[1] = 5;
    for (int k = 0; k < 7; k++) {
        double p = -M_PI + 2 * M_PI * k / 6, cs = cos(p), sn = sin(p);
        s->param[0].values[k] = p;
        double *A = s->A + (size_t)k * n * n, *B = s->B + (size_t)k * n * NU;
        double *C = s->C + (size_t)k * NY * n, *D = s->D + (size_t)k * NY * NU;
#define AA(i, j) A[(i) + (j) * n]
#define BB(i, j) B[(i) + (j) * n]
#define CC(i, j) C[(i) + (j) * NY]
#define DD(i, j) D[(i) + (j) * NY]
        memset(A, 0, sizeof *A * n * n), memset(B, 0, sizeof *B * n * NU);
        memset(C, 0, sizeof *C * NY * n), memset(D, 0, sizeof *D * NY * NU);
        AA(0, 0) = 0.75, AA(0, 1) = 2, AA(0, 2) = cs, AA(0, 3) = sn;
        AA(1, 1) = 0.5, AA(1, 2) = -sn, AA(1, 3) = cs, AA(2, 2) = AA(3, 3) = -10;
        AA(4, 4) = AA(5, 5) = -0.2, AA(6, 6) = AA(7, 7) = -1000;
        BB(1, 0) = 3;                                   /* df */
        BB(4, 1) = BB(5, 2) = 4;                        /* dr */
        BB(6, 3) = BB(7, 4) = 99;                       /* dn */
        BB(2, 5) = BB(3, 6) = 10;                       /* u */
        DD(0, 5) = DD(1, 6) = 1.0 / 280;                /* Wu u */
        for (int i = 0; i < 2; i++) {
            CC(2 + i, i) = 1, CC(2 + i, 4 + i) = -5;    /* e = v - r */
            CC(4 + i, i) = 1, CC(4 + i, 4 + i) = -5, CC(4 + i, 6 + i) = -100; /* y = e + n */
            DD(4 + i, 3 + i) = 10;
        }
        s->basis[k * 3 + 0] = 1, s->basis[k * 3 + 1] = cs, s->basis[k * 3 + 2] = sn;
        s->grad[k * 3 + 0] = 0, s->grad[k * 3 + 1] = -sn, s->grad[k * 3 + 2] = cs;
#undef AA
#undef BB
#undef CC
#undef DD
    }
    s->partition[0] = 5, s->partition[1] = 2, s->partition[2] = 4, s->partition[3] = 2;
}

static void test_lpvtools_grid_synthesis(void **state)
{
    (void)state;
    mlpv_lpvsys s;
    wu_plant(&s);
    mlpv_lpvsyn_options o;
    mlpv_lpvsyn_options_default(&o);
    o.basis = o.ybasis = MLPV_LPVNORM_FILE_BASIS;
    mlpv_lpvsyn_of_result r;
    mlpv_error err;
    assert_int_equal(mlpv_lpvsyn_output_feedback(&s, &o, &r, &err), MLPV_OK);
    printf("Grid_Synthesis: gamma_opt %.6g, x 1.02 = %.6g (published 0.9250 = 1.02 x %.6g), check %.3g "
           "(rounding bound in it %.3g), cond(M') %.3g, SDP %d vars %d blocks size %d, %.2f s, CSDP %d/%d; %s\n",
           r.gamma_opt, r.gamma_opt * 1.02, 0.9250 / 1.02, r.check, r.check_bound, r.max_cond_m, r.sdp_vars, r.sdp_blocks, r.sdp_size,
           r.sdp_seconds, r.csdp_code, r.csdp_code2, r.message);
    /* LPVTools reports the gamma fixed in its back-off stage, 1.02 times LMI Lab's minimum; mincx
     * stops within its relative accuracy 1e-2 ABOVE the optimum (Grid_Analysis: 1.0024 for the
     * exact 1), so ours may be lower by up to 1 % and higher only by our own tolerance (1e-4) */
    double pub_min = 0.9250 / 1.02;
    assert_true(r.gamma_opt <= pub_min * (1 + 1e-4) + 0.00005 / 1.02 && r.gamma_opt >= pub_min * (1 - 1e-2));
    /* the controller itself is certified by our check, at the published back-off: gamma is
     * 1.02 g_opt, so within 0.9250 (1 + 1e-3) (LPVTools' own value rounded to 4 digits) */
    assert_int_equal(r.status, MLPV_CERT_CERTIFIED);
    assert_true(fabs(r.gamma / (1.02 * r.gamma_opt) - 1) < 1e-12 && r.gamma <= 0.9250 * (1 + 1e-3));
    assert_true(r.max_abscissa < 0);
    /* independently of the LMIs: the frozen closed loops formed here from the returned
     * controller (rho' = 0, the controller's rate term off) have H-infinity norms within gamma */
    double worst = 0;
    for (int k = 0; k < s.npoints; k++) worst = fmax(worst, frozen_cl_hinf(&s, &r, k));
    printf("Grid_Synthesis: frozen closed-loop H-infinity max %.6g <= certified gamma %.6g\n", worst, r.gamma);
    assert_true(worst <= r.gamma * (1 + 1e-9));
    double g_rate = r.gamma_opt;
    int rate_dep = r.rate_dependent;
    mlpv_lpvsyn_of_result_clear(&r);
    /* a constant Y is a special case of the basis (it contains 1): never better */
    o.ybasis = MLPV_LPVNORM_CONSTANT;
    assert_int_equal(mlpv_lpvsyn_output_feedback(&s, &o, &r, &err), MLPV_OK);
    printf("Y constant: gamma_opt %.6g (rate-dependent Y %.6g); %s\n", r.gamma_opt, g_rate, r.message);
    assert_true(rate_dep && !r.rate_dependent);
    assert_true(r.gamma_opt >= g_rate * (1 - 1e-5));
    assert_int_equal(r.status, MLPV_CERT_CERTIFIED);
    double g_const = r.gamma_opt;
    mlpv_lpvsyn_of_result_clear(&r);
    /* state feedback (the state contains y) on the same grid and basis: never worse, and its
     * gamma certified by our check of the closed loop A + B2 K (the state scaling makes that
     * possible: without it X was not positive definite in floating point at point 1); the
     * certified value, backed off from the SDP minimum until the check passes, still lies below
     * the output-feedback minimum */
    mlpv_lpvsyn_sf_result sf;
    assert_int_equal(mlpv_lpvsyn_state_feedback(&s, &o, &sf, &err), MLPV_OK);
    printf("state feedback: SDP minimum %.6g, certified %.6g (%s) <= output feedback %.6g\n", sf.sdp_objective,
           sf.gamma, sf.message, g_rate);
    assert_int_equal(sf.status, MLPV_CERT_CERTIFIED);
    assert_true(sf.max_abscissa < 0);
    assert_true(sf.sdp_objective <= g_rate * (1 + 1e-5) && sf.sdp_objective <= g_const);
    assert_true(sf.gamma >= sf.sdp_objective && sf.gamma <= g_rate && sf.gamma <= g_const);
    mlpv_lpvsyn_sf_result_clear(&sf);
    mlpv_lpvsys_clear(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_single_point_dgkf),
        cmocka_unit_test(test_gridded_rate_dependent),
        cmocka_unit_test(test_lpvtools_grid_synthesis),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
