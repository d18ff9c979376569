/* Full-order LPV output feedback on the seed paper's bridge over a grid of positions
 * (examples/synthesize_paper_hard_grid.json: its hard vehicle, a midspan force actuator and
 * velocity sensor, 4 of 10 modes) on the smallest grid that failed before: 5 positions
 * (0, 5, .., 20 m). There a constant X, Y does not exist (CSDP code 2), X on hats with a
 * constant Y stopped CSDP (codes 5, 7), Y on hats was refused, and X, Y on hats without the
 * synthesis's uniform pre-scaling stop it too (code 7). With X and Y on 2 hats and the rate
 * box [0, 30] m/s (the example's controller_knots 5: on 5 points its hats are the per-point
 * variables) the controller must be certified, and gamma is held to bounds computed here:
 *  - rho' = 0 is in the rate box, so every frozen position is an admissible motion: gamma_opt
 *    is at least the LTI H-infinity optimum at each grid point (the infimum over every
 *    controller of that LTI plant; a one-point synthesis, 234 SDP variables). Tolerance 1e-5
 *    relative: both SDPs stop at CSDP's 1e-8 and their margins (LMIs <= -1e-7 I) raise both
 *    minima by ~1e-7;
 *  - the certificate's rho' = 0 vertex is the frozen bounded-real lemma: every frozen closed
 *    loop with the controller at rho' = 0 is stable with an H-infinity norm (level-set method,
 *    lpv/norms) <= gamma at the grid points, exactly (no tolerance: gamma is the backed-off
 *    level, 2 % above gamma_opt). Between the points (a grid 4 times denser, the controller
 *    interpolated linearly as mlpv_lpvctrl_eval does) the LMIs say nothing; the test holds the
 *    frozen norms to gamma there too and prints them;
 *  - the controller the crossing uses (A_K at rho' = 30 m/s) is stable frozen on the full
 *    10-mode plant at all 17 points (what `mlpv synthesize` reports), printed with its norm. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mlpv/lpvsys.h"
#include "mlpv/synthesize.h"

static mlpv_scenario *load_grid(int count)
{
    const char *src = getenv("MLPV_SOURCE_DIR");
    char path[1024], grid[128];
    snprintf(path, sizeof path, "%s/examples/synthesize_paper_hard_grid.json", src ? src : "..");
    snprintf(grid, sizeof grid, "synthesize.grid={\"from\": 0, \"to\": 20, \"count\": %d}", count);
    const char *sets[5] = {grid, "synthesize.rate=[0, 30]", "synthesize.basis=\"pwl\"", "synthesize.knots=2",
                           "synthesize.ybasis=\"pwl\""};
    mlpv_scenario *sc = NULL;
    mlpv_error err;
    assert_int_equal(mlpv_scenario_load(path, sets, 5, &sc, &err), MLPV_OK);
    return sc;
}

/* The LTI optimum with vehicle 1 frozen at X: the same synthesis on one grid point (an
 * H-infinity problem; its SDP minimum is checked against a DGKF bisection in
 * tests/synth/test_lpvsyn_of.c and against the tuned velocity feedback in
 * test_synthesize_scenario.c). */
/* The synthesis without the crossings, certified. */
static void certified(const mlpv_scenario *sc, const mlpv_synthesize_spec *s, mlpv_synthesize_run *r)
{
    mlpv_error err;
    assert_int_equal(mlpv_synthesize_scenario(sc, s, 0, r, &err), MLPV_OK);
    printf("%d positions: %s; gamma_opt %.9g, gamma %.9g; SDP %d variables, CSDP codes %d/%d, iterations "
           "%d/%d/%d, %.2f s\n", r->of.npoints, r->of.message, r->of.gamma_opt, r->of.gamma, r->of.sdp_vars,
           r->of.csdp_code, r->of.csdp_code2, r->of.sdp_iterations[0], r->of.sdp_iterations[1],
           r->of.sdp_iterations[2], r->of.seconds);
    assert_int_equal(r->of.status, MLPV_CERT_CERTIFIED);
}

static double lti_optimum(const mlpv_scenario *sc, const mlpv_synthesize_spec *s, double X)
{
    mlpv_synthesize_spec one = *s;
    one.count = 1, one.from = one.to = X;
    one.basis = one.ybasis = MLPV_LPVNORM_CONSTANT;
    one.ctrl_knots = 0;
    mlpv_synthesize_run r;
    certified(sc, &one, &r);
    double g = r.of.gamma_opt;
    mlpv_synthesize_run_clear(&r);
    return g;
}

/* The controller of r interpolated linearly (as mlpv_lpvctrl_eval) at the points of dense, at
 * rho' = rate, as a result on dense's grid (only AK .. DK filled). */
static void interpolate(const mlpv_lpvsys *sys, const mlpv_lpvsyn_of_result *r, const mlpv_lpvsys *dense,
                        double rate, mlpv_lpvsyn_of_result *q)
{
    memset(q, 0, sizeof *q);
    int N = dense->npoints, n = r->nx, nu = r->nu, ny = r->ny, K = sys->npoints;
    q->npoints = N, q->nx = n, q->nu = nu, q->ny = ny, q->nparams = 1;
    q->AK = calloc((size_t)N, sizeof *q->AK), q->BK = calloc((size_t)N, sizeof *q->BK);
    q->CK = calloc((size_t)N, sizeof *q->CK), q->DK = calloc((size_t)N, sizeof *q->DK);
    const double *v = sys->param[0].values;
    for (int k = 0; k < N; k++) {
        double x = dense->param[0].values[k];
        int j = 0;
        while (j < K - 2 && x >= v[j + 1]) j++;
        double f = (x - v[j]) / (v[j + 1] - v[j]);
        assert_int_equal(mlpv_mat_alloc(&q->AK[k], n, n, NULL), MLPV_OK);
        assert_int_equal(mlpv_mat_alloc(&q->BK[k], n, ny, NULL), MLPV_OK);
        assert_int_equal(mlpv_mat_alloc(&q->CK[k], nu, n, NULL), MLPV_OK);
        assert_int_equal(mlpv_mat_alloc(&q->DK[k], nu, ny, NULL), MLPV_OK);
        for (int s = 0; s < 2; s++) {
            int p = j + s;
            double w = s ? f : 1 - f;
            for (int e = 0; e < n * n; e++)
                q->AK[k].data[e] += w * (r->AK[p].data[e] + (r->AK_rate ? rate * r->AK_rate[p].data[e] : 0));
            for (int e = 0; e < n * ny; e++) q->BK[k].data[e] += w * r->BK[p].data[e];
            for (int e = 0; e < nu * n; e++) q->CK[k].data[e] += w * r->CK[p].data[e];
            for (int e = 0; e < nu * ny; e++) q->DK[k].data[e] += w * r->DK[p].data[e];
        }
    }
}

/* Worst frozen H-infinity norm (INFINITY when unstable) of plant s closed by the controller q. */
static double frozen_worst(const mlpv_lpvsys *s, const mlpv_lpvsyn_of_result *q, double rate, double *absc)
{
    mlpv_lpvsys cl;
    mlpv_lpvsys_frozen_result fr;
    mlpv_error err;
    memset(&fr, 0, sizeof fr);
    assert_int_equal(mlpv_synthesize_close_frozen(s, q, rate, &cl, &err), MLPV_OK);
    assert_int_equal(mlpv_lpvsys_frozen_analysis(&cl, 0, cl.nu, 0, cl.ny, &fr, &err), MLPV_OK);
    double h = 0;
    *absc = -INFINITY;
    for (int k = 0; k < fr.npoints; k++) {
        *absc = fmax(*absc, fr.abscissa[k]);
        h = fr.abscissa[k] < 0 ? fmax(h, fr.hinf[k]) : INFINITY;
    }
    mlpv_lpvsys_frozen_result_clear(&fr);
    mlpv_lpvsys_clear(&cl);
    return h;
}

static void test_five_positions(void **state)
{
    (void)state;
    mlpv_scenario *sc = load_grid(5);
    mlpv_synthesize_spec s;
    mlpv_error err;
    assert_int_equal(mlpv_scenario_synthesize_spec(sc, &s, &err), MLPV_OK);
    s.compare = 0;
    mlpv_synthesize_run r;
    certified(sc, &s, &r);
    assert_true(r.of.sdp_iterations[0] > 0 && r.of.sdp_iterations[1] > 0 && r.of.sdp_iterations[2] > 0);
    /* the LTI optimum at each grid point: a lower bound of gamma_opt */
    double lti_max = 0;
    for (int k = 0; k < r.sys.npoints; k++) {
        double g = lti_optimum(sc, &s, r.sys.param[0].values[k]);
        printf("  X1 = %g: LTI optimum %.9g\n", r.sys.param[0].values[k], g);
        lti_max = fmax(lti_max, g);
    }
    assert_true(r.of.gamma_opt >= lti_max * (1 - 1e-5));
    /* frozen closed loops at rho' = 0 on the grid and 4 times denser */
    mlpv_synthesize_spec d = s;
    d.count = 4 * (s.count - 1) + 1;
    mlpv_lpvsys dense, dense_full;
    assert_int_equal(mlpv_synthesize_plant(sc->plant, &d, s.modes, &dense, &err), MLPV_OK);
    assert_int_equal(mlpv_synthesize_plant(sc->plant, &d, 0, &dense_full, &err), MLPV_OK);
    double a0, a1, a2, a3;
    double h_grid = frozen_worst(&r.sys, &r.of, 0, &a0);
    mlpv_lpvsyn_of_result q0, q30;
    interpolate(&r.sys, &r.of, &dense, 0, &q0);
    interpolate(&r.sys, &r.of, &dense, r.rate, &q30);
    double h_dense = frozen_worst(&dense, &q0, 0, &a1);
    double h_full30 = frozen_worst(&dense_full, &q30, 0, &a2);
    double h_full0 = frozen_worst(&dense_full, &q0, 0, &a3);
    printf("frozen closed loops, rho' = 0: grid %.9g (abscissa %.4g), %d points %.9g (%.4g); full 10 modes %.9g "
           "(%.4g); the crossing's controller (rho' = %g) on the full plant: %.9g (%.4g); gamma %.9g\n",
           h_grid, a0, d.count, h_dense, a1, h_full0, a3, r.rate, h_full30, a2, r.of.gamma);
    assert_true(h_grid <= r.of.gamma);
    assert_true(h_dense <= r.of.gamma);
    assert_true(a2 < 0);
    mlpv_lpvsyn_of_result_clear(&q0), mlpv_lpvsyn_of_result_clear(&q30);
    mlpv_lpvsys_clear(&dense), mlpv_lpvsys_clear(&dense_full);
    mlpv_synthesize_run_clear(&r);
    mlpv_scenario_free(sc);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_five_positions)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
