/* Analytic gradients of the frozen H-infinity norms (synth/tune/synth_gradient.c) against
 * central differences of the norms themselves, and a gradient-based minimax tuning that
 * reaches Den Hartog's closed-form optimum. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "synth_impl.h"
#include "synth_plants.h"

/* The check: at x, analytic rows against Richardson-extrapolated central differences of
 * every point's norm, (4 D(h/2) - D(h)) / 3 with h = 1e-3 of the box (O(h^4): plain central
 * differences at this h are off by 1e-3 for the frequency key, and converge to the analytic
 * value as h^2 when h is cut). The norms are computed to 1e-7 relative, which puts up to
 * ~3e-4 of noise in the differences; measured agreement 2.5e-6 (active laws) and 1.3e-5
 * (passive keys). Asserted to 1e-4 of the point's norm (per unit of z) plus the derivative. */
#define TOL 1e-4
static void check_gradient(const mlpv_plant *p, const mlpv_tune_spec *s, const double *x, const char *what)
{
    int np = s->npos, n = s->k.np, idx[MLPV_SYNTH_MAX_PARAMS];
    for (int j = 0; j < n; j++) idx[j] = j;
    double *fk = calloc((size_t)np, sizeof *fk), *wk = calloc((size_t)np, sizeof *wk);
    double *fp = calloc((size_t)np, sizeof *fp), *fm = calloc((size_t)np, sizeof *fm);
    double *g = calloc((size_t)np * n, sizeof *g), xx[MLPV_SYNTH_MAX_PARAMS];
    mlpv_tune_value v;
    mlpv_error e;
    assert_int_equal(mlpv__synth_evaluate_points(p, s, x, &v, fk, wk, &e), 0);
    assert_int_equal(mlpv__synth_norm_gradient(p, s, x, fk, wk, n, idx, g, &e), 0);
    double worst = 0, big = 0, fmax = 0;
    for (int k = 0; k < np; k++) fmax = fmax > fk[k] ? fmax : fk[k];
    for (int j = 0; j < n; j++) {
        double D[2][64];
        assert_true(np <= 64);
        for (int r = 0; r < 2; r++) { /* steps h and h / 2 */
            double hz = r ? 5e-4 : 1e-3, h = hz * (s->hi[j] - s->lo[j]);
            memcpy(xx, x, (size_t)n * sizeof *x);
            xx[j] = x[j] + h;
            assert_int_equal(mlpv__synth_evaluate_points(p, s, xx, &v, fp, NULL, &e), 0);
            xx[j] = x[j] - h;
            assert_int_equal(mlpv__synth_evaluate_points(p, s, xx, &v, fm, NULL, &e), 0);
            for (int k = 0; k < np; k++) D[r][k] = (fp[k] - fm[k]) / (2 * hz);
        }
        for (int k = 0; k < np; k++) {
            double fd = (4 * D[1][k] - D[0][k]) / 3, an = g[(size_t)k * n + j]; /* Richardson */
            double err = fabs(an - fd) / (fk[k] + fabs(fd) + 1e-6 * fmax);
            worst = worst > err ? worst : err;
            if (fk[k] > 1e-6 * fmax && fabs(an) / fk[k] > big) big = fabs(an) / fk[k];
            if (getenv("MLPV_GRAD_VERBOSE") || err > TOL)
                print_error("%s: point %d, %s: analytic %.8g, differences %.8g\n", what, k, s->k.name[j], an, fd);
            assert_true(err <= TOL);
        }
    }
    print_message("%s: %d points x %d parameters, largest |d ln f / dz| %.3g, worst mismatch %.2e\n", what, np,
                  n, big, worst);
    assert_true(big > 1e-2); /* the check is not of zeros */
    free(fk), free(wk), free(fp), free(fm), free(g);
}

/* Skyhook per vehicle and a velocity feedback at 7 m on the two quarter cars, 5 positions
 * from 0 to 24 m, objective ob (default channels: d -> w@10); checked at x_active. */
static const double x_active[3] = {1.2e4, 2.5e4, 3e5};
static void active_spec(mlpv_tune_spec *s, const mlpv_plant *p, mlpv_objective ob)
{
    mlpv_error e;
    mlpv_tune_spec_default(s, p);
    s->objective = ob;
    const char *g[] = {"c_sky"};
    assert_int_equal(mlpv_controller_set_suspension(&s->k, p, MLPV_SUSP_SKYHOOK, 0, 1, g, 0, NULL, &e), 0);
    assert_int_equal(mlpv_controller_set_structure(&s->k, p, MLPV_STRUCT_VELOCITY_FEEDBACK, 0, 7, 7, &e), 0);
    s->npos = 5, s->from = 0, s->to = 24;
    s->lo[0] = s->lo[1] = s->lo[2] = 0, s->hi[0] = s->hi[1] = 4e4, s->hi[2] = 1e6;
}

/* Affine laws (skyhook per vehicle, velocity feedback): matrices' derivatives are exact. */
static void test_active_laws(void **state)
{
    mlpv_plant *p = synth_test_quarter_cars();
    mlpv_tune_spec *s = malloc(sizeof *s);
    active_spec(s, p, MLPV_OBJ_HINF_MAX);
    snprintf(s->inputs[0], 32, "road");
    check_gradient(p, s, x_active, "skyhook + velocity feedback");
    free(s);
    mlpv_plant_free(p);
}

/* Passive keys (frequency, damping_ratio of the paper's vehicle): nonlinear in the
 * parameters, matrices differentiated by central differences. */
static void test_passive_keys(void **state)
{
    mlpv_error e;
    mlpv_vehicle *v = calloc(2, sizeof *v);
    for (int i = 0; i < 2; i++) {
        assert_int_equal(mlpv_vehicle_sprung_mass_freq(&v[i], 3e4, 15, 0.1, &e), 0);
        assert_int_equal(mlpv_vehicle_set_motion(&v[i], -15.0 * i, 30, 0, &e), 0);
    }
    mlpv_plant *p = NULL;
    assert_int_equal(mlpv_plant_create(synth_test_beam(6, 0.05), v, 2, NULL, 9.81, 0, &p, &e), 0);
    mlpv_tune_spec *s = malloc(sizeof *s);
    mlpv_tune_spec_default(s, p);
    const char *g[] = {"frequency", "damping_ratio"};
    assert_int_equal(mlpv_controller_set_suspension(&s->k, p, MLPV_SUSP_PASSIVE, 1, 2, g, 0, NULL, &e), 0);
    s->npos = 4, s->from = 2, s->to = 30;
    s->lo[0] = 1, s->hi[0] = 20, s->lo[1] = 0.05, s->hi[1] = 0.6;
    double x[2] = {2.3, 0.21};
    check_gradient(p, s, x, "passive frequency + damping_ratio");
    free(s);
    mlpv_plant_free(p);
}

/* Den Hartog through the minimax form with analytic gradients (LD_MMA: t and the
 * constraints f_k <= t): the fixed-point bound sqrt(1 + 2/mu) x static is reached to 1 %
 * (as the derivative-free default in test_synth.c) and never undercut. */
static void test_minimax_den_hartog(void **state)
{
    mlpv_error e;
    mlpv_plant *p = synth_test_den_hartog_plant();
    mlpv_tune_spec *s = malloc(sizeof *s);
    mlpv_tune_result *r = malloc(sizeof *r);
    const char *g[] = {"frequency", "damping_ratio"};
    synth_test_den_hartog_spec(s, p, 2, g);
    s->k.value[0] = 1.8, s->k.value[1] = 0.3;
    snprintf(s->algorithm, sizeof s->algorithm, "LD_MMA");
    s->max_evals = 80;
    assert_int_equal(mlpv_tune(p, s, NULL, r, &e), 0);
    double bound = synth_test_den_hartog_bound();
    print_message("LD_MMA minimax: Hinf %.6f x fixed-point height after %d evaluations, %d analytic "
                  "gradients (f %.5f Hz, zeta %.5f)\n",
                  r->tuned.objective / bound, r->evals, r->gradients, r->k.value[0], r->k.value[1]);
    assert_true(r->gradients > 0);
    assert_true(r->tuned.objective >= bound * (1 - 1e-6));
    assert_true(r->tuned.objective <= bound * 1.01);
    free(s), free(r);
    mlpv_plant_free(p);
}

/* H2 (h2_mean): the adjoint form with both Gramians, same check, both law kinds. For
 * h2 the input "d" (contact forces: no feed-through to w). */
static void test_h2(void **state)
{
    mlpv_plant *p = synth_test_quarter_cars();
    mlpv_error e;
    mlpv_tune_spec *s = malloc(sizeof *s);
    active_spec(s, p, MLPV_OBJ_H2_MEAN);
    check_gradient(p, s, x_active, "h2: skyhook + velocity feedback");
    mlpv_tune_spec_default(s, p);
    s->objective = MLPV_OBJ_H2_MEAN;
    const char *q[] = {"suspension_stiffness", "suspension_damping"};
    assert_int_equal(mlpv_controller_set_suspension(&s->k, p, MLPV_SUSP_PASSIVE, 1, 2, q, 0, NULL, &e), 0);
    s->npos = 4, s->from = 2, s->to = 30;
    s->lo[0] = 1e5, s->hi[0] = 1e6, s->lo[1] = 2e3, s->hi[1] = 4e4;
    double y[2] = {3e5, 1e4};
    check_gradient(p, s, y, "h2: passive stiffness + damping");
    free(s);
    mlpv_plant_free(p);
}

/* h2_mean tuned by LD_LBFGS alone on the analytic gradient (sqrt of the mean of J_k^2,
 * chained through the points' gradients) against the derivative-free DIRECT + LN_BOBYQA
 * with 120 evaluations: no worse than it by more than 1e-4, with gradients. */
static void test_h2_lbfgs(void **state)
{
    mlpv_plant *p = synth_test_quarter_cars();
    mlpv_error e;
    mlpv_tune_spec *s = malloc(sizeof *s);
    mlpv_tune_result *r = malloc(sizeof *r);
    double best[2];
    int ng[2], ev[2];
    for (int run = 0; run < 2; run++) {
        mlpv_tune_spec_default(s, p);
        s->objective = MLPV_OBJ_H2_MEAN;
        const char *g[] = {"c_sky"};
        assert_int_equal(mlpv_controller_set_suspension(&s->k, p, MLPV_SUSP_SKYHOOK, 0, 1, g, 0, NULL, &e), 0);
        s->npos = 5, s->from = 0, s->to = 24;
        s->lo[0] = s->lo[1] = 0, s->hi[0] = s->hi[1] = 2e5;
        s->max_evals = run ? 40 : 120;
        if (run) snprintf(s->algorithm, sizeof s->algorithm, "LD_LBFGS");
        else s->gradient = MLPV_GRADIENT_FD; /* the reference: DIRECT + LN_BOBYQA, no gradient */
        assert_int_equal(mlpv_tune(p, s, NULL, r, &e), 0);
        best[run] = r->tuned.objective, ng[run] = r->gradients, ev[run] = r->evals;
    }
    print_message("h2_mean: DIRECT + BOBYQA %.8g (%d evaluations), LD_LBFGS %.8g (%d evaluations, %d analytic "
                  "gradients)\n", best[0], ev[0], best[1], ev[1], ng[1]);
    assert_true(ng[1] > 0 && ng[0] == 0);
    assert_true(best[1] <= best[0] * (1 + 1e-4));
    free(s), free(r);
    mlpv_plant_free(p);
}

/* A fine grid (300 positions: more minimax rows than parameters) through the default
 * DIRECT + LD_MMA: it runs (the rows once overflowed fixed-size buffers) and improves. */
static void test_fine_grid(void **state)
{
    mlpv_plant *p = synth_test_quarter_cars();
    mlpv_error e;
    mlpv_tune_spec *s = malloc(sizeof *s);
    mlpv_tune_result *r = malloc(sizeof *r);
    mlpv_tune_spec_default(s, p);
    const char *g[] = {"c_sky"};
    assert_int_equal(mlpv_controller_set_suspension(&s->k, p, MLPV_SUSP_SKYHOOK, 1, 1, g, 0, NULL, &e), 0);
    snprintf(s->inputs[0], 32, "road");
    s->npos = 300, s->from = 0, s->to = 30, s->max_evals = 8;
    s->lo[0] = 0, s->hi[0] = 4e4;
    assert_int_equal(mlpv_tune(p, s, NULL, r, &e), 0);
    print_message("300 positions: %s, %d evaluations, %d analytic gradients, %.6g -> %.6g\n", r->algorithm,
                  r->evals, r->gradients, r->passive.objective, r->tuned.objective);
    assert_true(r->tuned.objective < r->passive.objective);
    free(s), free(r);
    mlpv_plant_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_active_laws),
        cmocka_unit_test(test_passive_keys),
        cmocka_unit_test(test_minimax_den_hartog),
        cmocka_unit_test(test_fine_grid),
        cmocka_unit_test(test_h2),
        cmocka_unit_test(test_h2_lbfgs),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
