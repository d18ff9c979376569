/* State feedback on the bridge (examples/synthesize_paper_hard.json with synthesize.method=sf:
 * the seed paper's bridge, its hard vehicle, a midspan force actuator, 4 of 10 modes, 3
 * positions of vehicle 1), against two independent quantities on the same synthesis plant:
 *  - the output feedback's certified gamma: a state-feedback controller sees the whole state
 *    (the measurement is a function of it plus noise the state feedback does not face), so
 *    every closed loop proven by the output feedback's X, Y has a state-feedback counterpart
 *    with the same constant basis (X = Y^-1 block of its Lyapunov matrix): gamma_SF <=
 *    gamma_OF must hold. Asserted with 1e-5 relative: the SDPs' slack (eps = 1e-7 margins, the
 *    size terms, CSDP's 1e-8 tolerance; test_tune_vs_sf.c measured 2.3e-7 for the same bound);
 *  - the frozen closed loops A + B2 K_k, B1, C1 + D12 K_k, D11 formed here from the returned
 *    gains, their H-infinity norms by the library's level-set method (relative tolerance 1e-9):
 *    a Lyapunov certificate of level gamma bounds each frozen norm, so max_k ||T_k|| <= gamma
 *    (1e-7 relative allowed: the norm's tolerance and the rounding of K, which the check
 *    itself proves at gamma with margin min_margin); their largest spectral abscissa is the
 *    synthesis's max_abscissa (of its scaled loop: similar matrices), which checks that the
 *    gains are mapped back to the plant's coordinates; and the returned constant X with each
 *    returned K_k satisfies (A + B2 K_k) X + X (A + B2 K_k)' < 0 (the bounded-real LMI's first
 *    block, its other terms semidefinite), evaluated scale-free as D (..) D, D = diag(X_ii^-1/2):
 *    measured -0.52 .. -0.85 and -0.006 .. -0.30; with the gains and X of a wrong mapping back
 *    (the uniform scale overwritten, as once on this branch) it was +2e6.
 * Two actuators: the midspan force (before the Gramian pre-scale CSDP stopped with code 5, no
 * gains) and the vehicle's suspension force pair (before: code 7). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mlpv/norms.h"
#include "mlpv/synthesize.h"

/* The example with synthesize.method = method and, when suspension, the vehicle's
 * active-suspension force pair and its stroke as actuator and measurement. */
static void synthesize(const char *method, int suspension, mlpv_synthesize_run *r)
{
    const char *src = getenv("MLPV_SOURCE_DIR");
    char path[1024], set[64];
    snprintf(path, sizeof path, "%s/examples/synthesize_paper_hard.json", src ? src : "..");
    snprintf(set, sizeof set, "synthesize.method=%s", method);
    const char *sets[3] = {set, "synthesize.actuators=[\"fsusp.1\"]", "synthesize.measurements=[\"susp.1\"]"};
    mlpv_scenario *sc = NULL;
    mlpv_synthesize_spec s;
    mlpv_error err;
    assert_int_equal(mlpv_scenario_load(path, sets, suspension ? 3 : 1, &sc, &err), MLPV_OK);
    assert_int_equal(mlpv_scenario_synthesize_spec(sc, &s, &err), MLPV_OK);
    assert_int_equal(mlpv_synthesize_scenario(sc, &s, 0, r, &err), MLPV_OK);
    mlpv_scenario_free(sc);
}

/* The largest eigenvalue of D (Acl X + X Acl') D, D = diag(X_ii^-1/2) (symmetric: real). */
static double lyapunov_value(const mlpv_mat *Acl, const mlpv_mat *X)
{
    int n = Acl->rows;
    mlpv_mat L;
    mlpv_error err;
    assert_int_equal(mlpv_mat_alloc(&L, n, n, &err), MLPV_OK);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            double v = 0;
            for (int l = 0; l < n; l++) v += MLPV_AT(Acl, i, l) * MLPV_AT(X, l, j) + MLPV_AT(X, i, l) * MLPV_AT(Acl, j, l);
            MLPV_AT(&L, i, j) = v / sqrt(MLPV_AT(X, i, i) * MLPV_AT(X, j, j));
        }
    double *re = malloc((size_t)n * sizeof *re), *im = malloc((size_t)n * sizeof *im), mx = -INFINITY;
    assert_int_equal(mlpv_mat_eig(&L, re, im, &err), MLPV_OK);
    for (int i = 0; i < n; i++) mx = fmax(mx, re[i]);
    free(re), free(im);
    mlpv_mat_clear(&L);
    return mx;
}

/* ||T_k||_inf of the frozen state-feedback loop at point k of the synthesis plant; *absc its
 * spectral abscissa, *lyap lyapunov_value with the returned constant X. */
static double frozen_norm(const mlpv_lpvsys *p, const mlpv_mat *K, const mlpv_mat *X, int k, double *absc,
                          double *lyap)
{
    int n = p->nx, NU = p->nu, NY = p->ny, nw = p->partition[0], nu = p->partition[1], nz = p->partition[2];
    const double *A = p->A + (size_t)k * n * n, *B = p->B + (size_t)k * n * NU;
    const double *C = p->C + (size_t)k * NY * n, *D = p->D + (size_t)k * NY * NU;
    mlpv_ss cl;
    mlpv_error err;
    assert_int_equal(mlpv_ss_alloc(&cl, n, nw, nz, &err), MLPV_OK);
    for (int j = 0; j < n; j++) {
        for (int i = 0; i < n; i++) {
            double a = A[i + (size_t)j * n];
            for (int l = 0; l < nu; l++) a += B[i + (size_t)(nw + l) * n] * MLPV_AT(K, l, j);
            MLPV_AT(&cl.A, i, j) = a;
        }
        for (int i = 0; i < nz; i++) {
            double c = C[i + (size_t)j * NY];
            for (int l = 0; l < nu; l++) c += D[i + (size_t)(nw + l) * NY] * MLPV_AT(K, l, j);
            MLPV_AT(&cl.C, i, j) = c;
        }
    }
    for (int j = 0; j < nw; j++) {
        for (int i = 0; i < n; i++) MLPV_AT(&cl.B, i, j) = B[i + (size_t)j * n];
        for (int i = 0; i < nz; i++) MLPV_AT(&cl.D, i, j) = D[i + (size_t)j * NY];
    }
    *lyap = lyapunov_value(&cl.A, X);
    double h, *re = malloc((size_t)n * sizeof *re), *im = malloc((size_t)n * sizeof *im);
    assert_int_equal(mlpv_mat_eig(&cl.A, re, im, &err), MLPV_OK);
    *absc = -INFINITY;
    for (int i = 0; i < n; i++) *absc = fmax(*absc, re[i]);
    free(re), free(im);
    assert_int_equal(mlpv_hinf_norm(&cl, 1e-9, 0, &h, NULL, &err), MLPV_OK);
    mlpv_ss_clear(&cl);
    return h;
}

static void sf_below_of_above_frozen(int suspension)
{
    mlpv_synthesize_run sf, of;
    synthesize("sf", suspension, &sf);
    printf("state feedback: %s (CSDP %d): gamma %.8g, SDP %.8g, %s\n", mlpv_cert_status_name(sf.sf.status),
           sf.sf.csdp_code, sf.sf.gamma, sf.sf.sdp_objective, sf.sf.message);
    assert_int_equal(sf.sf.status, MLPV_CERT_CERTIFIED);
    assert_int_equal(sf.sf.nbasis, 1); /* the example's constant basis: X is X[0] */
    synthesize("of", suspension, &of);
    printf("output feedback: %s: gamma %.8g, gamma_opt %.8g\n", mlpv_cert_status_name(of.of.status), of.of.gamma,
           of.of.gamma_opt);
    assert_int_equal(of.of.status, MLPV_CERT_CERTIFIED);
    assert_true(sf.sf.gamma <= of.of.gamma * (1 + 1e-5));
    assert_true(sf.sf.sdp_objective <= of.of.gamma_opt * (1 + 1e-5));
    double worst = 0, absc = -INFINITY;
    for (int k = 0; k < sf.sys.npoints; k++) {
        double a, l, h = frozen_norm(&sf.sys, &sf.sf.K[k], &sf.sf.X[0], k, &a, &l);
        printf("  point %d: frozen closed-loop H-infinity norm %.12g, abscissa %.12g, Lyapunov %.3g\n", k + 1,
               h, a, l);
        worst = fmax(worst, h), absc = fmax(absc, a);
        assert_true(l < 0);
    }
    /* the library's abscissa is of its scaled loop T^-1 (A + B2 K) T: the same spectrum, so a
     * gain mapped back wrongly shows here (1e-6 relative: eigenvalues of a 10 x 10 matrix) */
    printf("  abscissa %.12g, the synthesis's %.12g\n", absc, sf.sf.max_abscissa);
    assert_true(fabs(absc - sf.sf.max_abscissa) <= 1e-6 * fabs(sf.sf.max_abscissa));
    assert_true(worst <= sf.sf.gamma * (1 + 1e-7));
    assert_true(worst > 0);
    mlpv_synthesize_run_clear(&sf);
    mlpv_synthesize_run_clear(&of);
}

/* The midspan force actuator: as given CSDP stopped with code 5 (the Gramian pre-scale). */
static void test_midspan_actuator(void **state)
{
    (void)state;
    sf_below_of_above_frozen(0);
}

/* The suspension force pair: as given code 7; pre-scaled the first SDP's gains pass the check,
 * the second's (after the diagonal scaling) do not (the first is kept). */
static void test_suspension_actuator(void **state)
{
    (void)state;
    sf_below_of_above_frozen(1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_midspan_actuator),
        cmocka_unit_test(test_suspension_actuator),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
