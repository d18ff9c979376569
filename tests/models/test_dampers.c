/* The general (non-self-adjoint) continuum: a beam with discrete dampers in complex modes.
 * Checked against the real-mode plant when the damping is proportional, against first-
 * order perturbation theory for a weak damper, and against a large Galerkin model. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mlpv/dampers.h"
#include "mlpv/sim.h"

typedef struct {
    double zeta;
} beam_ctx;

static mlpv_status make_ss(void *ctx, int nmodes, mlpv_continuum **out, mlpv_error *err)
{
    const beam_ctx *b = ctx;
    return mlpv_continuum_simply_supported(20, 1e4, 0, 2, &b->zeta, 1, nmodes, out, err);
}

static mlpv_plant *plant_with(mlpv_continuum *c)
{
    mlpv_error e;
    mlpv_vehicle *v = calloc(2, sizeof *v);
    assert_int_equal(mlpv_vehicle_sprung_mass_freq(&v[0], 3e4, 15, 0.1, &e), 0);
    assert_int_equal(mlpv_vehicle_quarter_car(&v[1], 4000, 500, 3e5, 1.2e4, 2e6, 500, &e), 0);
    assert_int_equal(mlpv_vehicle_set_motion(&v[0], 0, 30, 0, &e), 0);
    assert_int_equal(mlpv_vehicle_set_motion(&v[1], -12, 30, 0, &e), 0);
    mlpv_plant *p = NULL;
    assert_int_equal(mlpv_plant_create(c, v, 2, NULL, 9.81, MLPV_CONTACT_BILATERAL, &p, &e), 0);
    return p;
}

static int cmp_c(const void *a, const void *b)
{
    const double *x = a, *y = b;
    if (x[1] != y[1]) return (x[1] > y[1]) - (x[1] < y[1]);
    return (x[0] > y[0]) - (x[0] < y[0]);
}

static void sorted_eig(const mlpv_plant *p, double zeta1, double *out)
{
    double zeta[2] = {zeta1, zeta1 - 12}, zd[2] = {30, 30};
    mlpv_mat A;
    mlpv_error e;
    assert_int_equal(mlpv_plant_frozen(p, zeta, zd, &A, NULL, NULL, &e), 0);
    int n = p->nx;
    double *re = malloc((size_t)n * sizeof *re), *im = malloc((size_t)n * sizeof *im);
    assert_int_equal(mlpv_mat_eig(&A, re, im, &e), 0);
    for (int i = 0; i < n; i++) out[2 * i] = re[i], out[2 * i + 1] = im[i];
    qsort(out, (size_t)n, 2 * sizeof(double), cmp_c);
    free(re), free(im);
    mlpv_mat_clear(&A);
}

/* Proportional damping (no dampers): the complex-mode form must reproduce the real-mode
 * plant. Frozen eigenvalues at four positions to 1e-10 relative (both are LAPACK results
 * on similar matrices of norm ~1e4: backward error ~1e-12); a crossing's midspan history
 * to 1e-6 of its peak (two integrations at rtol 1e-9 of the same dynamics). */
static void test_proportional_matches_real_modes(void **state)
{
    beam_ctx b = {0.05};
    mlpv_error e;
    mlpv_continuum *cr = NULL, *cc = NULL;
    assert_int_equal(make_ss(&b, 6, &cr, &e), 0);
    int used = 0;
    assert_int_equal(mlpv_continuum_with_dampers(make_ss, &b, 0, NULL, NULL, 6, 24, &cc, &used, &e), 0);
    mlpv_plant *pr = plant_with(cr), *pc = plant_with(cc);
    assert_int_equal(pr->nx, pc->nx);
    int n = pr->nx;
    double *er = malloc(2 * (size_t)n * sizeof *er), *ec = malloc(2 * (size_t)n * sizeof *ec);
    const double pos[] = {-3, 4, 11.5, 19};
    double worst = 0;
    for (int k = 0; k < 4; k++) {
        sorted_eig(pr, pos[k], er);
        sorted_eig(pc, pos[k], ec);
        for (int i = 0; i < n; i++)
            worst = fmax(worst, hypot(er[2 * i] - ec[2 * i], er[2 * i + 1] - ec[2 * i + 1]) /
                                    hypot(er[2 * i], er[2 * i + 1]));
    }
    print_message("proportional: frozen eigenvalues differ by %.2e relative (basis %d)\n", worst, used);
    assert_true(worst < 1e-10);
    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    double mid = 10;
    o.points = &mid, o.npoints = 1, o.rtol = 1e-9;
    mlpv_sim_result rr, rc;
    assert_int_equal(mlpv_simulate(pr, &o, &rr, &e), 0);
    assert_int_equal(mlpv_simulate(pc, &o, &rc, &e), 0);
    double peak = 0, dev = 0;
    for (int i = 0; i < rr.nt; i++) peak = fmax(peak, fabs(rr.w[i])), dev = fmax(dev, fabs(rr.w[i] - rc.w[i]));
    print_message("proportional: crossing histories differ by %.2e of the peak\n", dev / peak);
    assert_true(dev < 1e-6 * peak);
    mlpv_sim_result_clear(&rr), mlpv_sim_result_clear(&rc);
    free(er), free(ec);
    mlpv_plant_free(pr), mlpv_plant_free(pc);
}

/* A weak damper c at x_d on an undamped beam shifts each eigenvalue by -c phi_n(x_d)^2 / 2
 * to first order (mass-normalised modes); the second-order term is smaller by ~c phi^2 /
 * omega_n ~ 1e-7 here, so the shift must match to 1e-6 of itself. */
static void test_weak_damper_perturbation(void **state)
{
    beam_ctx b = {0.0};
    double xd = 3.7, cd = 2e2; /* off every node of the first 4 modes */
    mlpv_error e;
    mlpv_continuum *c = NULL;
    assert_int_equal(mlpv_continuum_with_dampers(make_ss, &b, 1, &xd, &cd, 4, 400, &c, NULL, &e), 0);
    double re[8], im[8];
    assert_int_equal(mlpv_continuum_eigenvalues(c, re, im, &e), 0);
    double amp2 = 2.0 / (1e4 * 20);
    for (int n = 0; n < 4; n++) {
        double phi = sin((n + 1) * M_PI * xd / 20), shift = -cd * amp2 * phi * phi / 2;
        print_message("mode %d: Re lambda %.9e, first-order %.9e\n", n + 1, re[n], shift);
        assert_true(fabs(re[n] / shift - 1) < 1e-6); /* measured 3e-10 */
    }
    mlpv_continuum_free(c);
}

/* A strong damper: the kept eigenvalues against an independent Galerkin model on 600
 * modes built here (convergence of point dampers is ~Ng^-3: 600 modes leave < 1e-8), to
 * 2e-6 relative (the builder stops when a doubling changes them by < 1e-6). */
static void test_strong_damper_against_galerkin(void **state)
{
    beam_ctx b = {0.02};
    double xd = 5, cd = 2e5;
    mlpv_error e;
    mlpv_continuum *c = NULL;
    int used = 0;
    assert_int_equal(mlpv_continuum_with_dampers(make_ss, &b, 1, &xd, &cd, 5, 640, &c, &used, &e), 0);
    double re[10], im[10];
    assert_int_equal(mlpv_continuum_eigenvalues(c, re, im, &e), 0);
    int Ng = 600, n = 2 * Ng;
    mlpv_mat A;
    assert_int_equal(mlpv_mat_alloc(&A, n, n, &e), 0);
    double w1 = 2 * M_PI * 2, amp = sqrt(2.0 / (1e4 * 20));
    for (int i = 0; i < Ng; i++) {
        double wi = w1 * (i + 1) * (i + 1), pi_ = amp * sin((i + 1) * M_PI * xd / 20);
        MLPV_AT(&A, i, Ng + i) = 1;
        MLPV_AT(&A, Ng + i, i) = -wi * wi;
        MLPV_AT(&A, Ng + i, Ng + i) -= 2 * 0.02 * wi;
        for (int j = 0; j < Ng; j++)
            MLPV_AT(&A, Ng + i, Ng + j) -= cd * pi_ * amp * sin((j + 1) * M_PI * xd / 20);
    }
    double *gr = malloc((size_t)n * sizeof *gr), *gi = malloc((size_t)n * sizeof *gi);
    assert_int_equal(mlpv_mat_eig(&A, gr, gi, &e), 0);
    for (int k = 0; k < 5; k++) { /* nearest reference eigenvalue with Im > 0 */
        double best = INFINITY;
        for (int i = 0; i < n; i++)
            if (gi[i] > 0) best = fmin(best, hypot(gr[i] - re[k], gi[i] - im[k]) / hypot(re[k], im[k]));
        print_message("mode %d: lambda = %.9g %+.9gi, off the 600-mode model by %.2e (basis %d)\n",
                      k + 1, re[k], im[k], best, used);
        assert_true(best < 2e-6);
    }
    free(gr), free(gi);
    mlpv_mat_clear(&A);
    /* the plant builds and a crossing runs on it */
    mlpv_plant *p = plant_with(c);
    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    double mid = 10;
    o.points = &mid, o.npoints = 1;
    mlpv_sim_result r;
    assert_int_equal(mlpv_simulate(p, &o, &r, &e), 0);
    assert_true(r.nt > 100 && isfinite(r.w[r.nt / 2]));
    mlpv_sim_result_clear(&r);
    mlpv_plant_free(p);
}

static void test_bad_dampers(void **state)
{
    beam_ctx b = {0.02};
    double x = 25, cbad = -1, xok = 5;
    mlpv_error e;
    mlpv_continuum *c = NULL;
    assert_true(mlpv_continuum_with_dampers(make_ss, &b, 1, &x, &xok, 3, 24, &c, NULL, &e) < 0);
    assert_true(mlpv_continuum_with_dampers(make_ss, &b, 1, &xok, &cbad, 3, 24, &c, NULL, &e) < 0);
    assert_true(mlpv_continuum_with_dampers(NULL, &b, 1, &xok, &xok, 3, 24, &c, NULL, &e) < 0);
    assert_true(mlpv_continuum_with_dampers(make_ss, &b, 1, &xok, &xok, 0, 24, &c, NULL, &e) < 0);
    double huge = 2e5;
    assert_true(mlpv_continuum_with_dampers(make_ss, &b, 1, &xok, &huge, 5, 12, &c, NULL, &e) < 0);
    print_message("not converged: %s\n", e.message);
    assert_non_null(strstr(e.message, "did not converge"));
    assert_null(c);
}

/* Integral causality (seed paper Sec. 3): real modes have no velocity feed-through (loop
 * gain exactly 0); a truncated complex-mode model has a small one, and a plant whose
 * contact damping would close that loop with gain > 1e-2 is refused with an explanation. */
static void test_algebraic_loop_check(void **state)
{
    beam_ctx b = {0.02};
    double xd = 5, cd = 2e5;
    mlpv_error e;
    mlpv_continuum *cr = NULL, *cc = NULL;
    assert_int_equal(make_ss(&b, 4, &cr, &e), 0);
    mlpv_plant *pr = plant_with(cr);
    assert_true(pr->loop_gain == 0.0);
    mlpv_plant_free(pr);
    assert_int_equal(mlpv_continuum_with_dampers(make_ss, &b, 1, &xd, &cd, 2, 400, &cc, NULL, &e), 0);
    mlpv_vehicle *v = calloc(1, sizeof *v);
    assert_int_equal(mlpv_vehicle_sprung_mass(v, 3e4, 1e8, 1e9, &e), 0);
    assert_int_equal(mlpv_vehicle_set_motion(v, 0, 30, 0, &e), 0);
    mlpv_plant *p = NULL;
    mlpv_status s = mlpv_plant_create(cc, v, 1, NULL, 9.81, MLPV_CONTACT_BILATERAL, &p, &e);
    print_message("refused: %s\n", e.message);
    assert_int_equal(s, MLPV_EINVAL);
    assert_null(p);
    assert_non_null(strstr(e.message, "algebraic loop"));
    /* the caller still owns the parts; 5 kept modes and a paper vehicle are accepted */
    mlpv_continuum_free(cc);
    assert_int_equal(mlpv_continuum_with_dampers(make_ss, &b, 1, &xd, &cd, 5, 400, &cc, NULL, &e), 0);
    mlpv_vehicle_clear(v);
    assert_int_equal(mlpv_vehicle_sprung_mass_freq(v, 3e4, 15, 0.1, &e), 0);
    assert_int_equal(mlpv_vehicle_set_motion(v, 0, 30, 0, &e), 0);
    assert_int_equal(mlpv_plant_create(cc, v, 1, NULL, 9.81, MLPV_CONTACT_BILATERAL, &p, &e), 0);
    print_message("accepted: loop gain %.2e\n", p->loop_gain);
    assert_true(p->loop_gain > 0 && p->loop_gain < 1e-2);
    mlpv_plant_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_proportional_matches_real_modes),
        cmocka_unit_test(test_weak_damper_perturbation),
        cmocka_unit_test(test_strong_damper_against_galerkin),
        cmocka_unit_test(test_bad_dampers),
        cmocka_unit_test(test_algebraic_loop_check),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
