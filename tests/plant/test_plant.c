/* Invariants of the plant: Jacobian against finite differences, frozen eigenvalues with the
 * vehicles off the span, a parked vehicle settling on its static deflection, and the
 * frozen matrices against the time-varying Jacobian. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mlpv/sim.h"
#include "sim_linsol.h"

/* Bridge with 6 modes, a quarter car, a sprung mass and a force; optional road bump. */
static mlpv_plant *make_mixed(double speed, int with_road)
{
    mlpv_error e;
    mlpv_continuum *c = NULL;
    double z = 0.03;
    assert_int_equal(mlpv_continuum_simply_supported(25, 8e3, 0, 3, &z, 1, 6, &c, &e), 0);
    mlpv_vehicle *v = calloc(3, sizeof *v);
    assert_non_null(v);
    assert_int_equal(mlpv_vehicle_quarter_car(&v[0], 4000, 500, 3e5, 1.2e4, 2e6, 500, &e), 0);
    assert_int_equal(mlpv_vehicle_sprung_mass_freq(&v[1], 2e4, 3, 0.1, &e), 0);
    assert_int_equal(mlpv_vehicle_force(&v[2], 1e4, &e), 0);
    for (int i = 0; i < 3; i++)
        assert_int_equal(mlpv_vehicle_set_motion(&v[i], 4.0 - 7.0 * i, speed, 0.3, &e), 0);
    mlpv_road *r = NULL;
    if (with_road) {
        assert_int_equal(mlpv_road_create(0.24, &r, &e), 0);
        assert_int_equal(mlpv_road_add_bump(r, 2, 1.0, 0.02, 1, MLPV_SHAPE_COSINE, &e), 0);
    }
    mlpv_plant *p = NULL;
    assert_int_equal(mlpv_plant_create(c, v, 3, r, 9.81, MLPV_CONTACT_UNILATERAL, &p, &e), 0);
    return p;
}

/* Central differences with step h_i = 1e-6 (1 + |x_i|): truncation O(h^2) and round-off
 * O(eps |f| / h); the right-hand side is linear in x, so both stay below 1e-6 of the
 * column's largest entry. Checked in contact and with contact 0 in flight. */
static void test_jacobian_fd(void **state)
{
    mlpv_plant *p = make_mixed(12, 1);
    mlpv_plant_work *w = NULL;
    mlpv_error e;
    assert_int_equal(mlpv_plant_work_create(p, &w, &e), 0);
    int n = p->nx;
    double *x = calloc((size_t)n, sizeof *x), *f1 = calloc((size_t)n, sizeof *x);
    double *f2 = calloc((size_t)n, sizeof *x), *J = calloc((size_t)n * n, sizeof *x);
    int flags[2][3] = {{1, 1, 1}, {0, 1, 1}};
    for (int i = 0; i < n; i++) x[i] = 1e-3 * sin(1.0 + i);
    for (int f = 0; f < 2; f++) {
        double t = 0.2;
        mlpv_plant_jacobian(p, w, t, flags[f], J, n);
        double worst = 0;
        for (int k = 0; k < n; k++) {
            double h = 1e-6 * (1 + fabs(x[k])), xk = x[k], colmax = 0;
            x[k] = xk + h;
            mlpv_plant_rhs(p, w, t, x, flags[f], f1, NULL);
            x[k] = xk - h;
            mlpv_plant_rhs(p, w, t, x, flags[f], f2, NULL);
            x[k] = xk;
            for (int i = 0; i < n; i++) colmax = fmax(colmax, fabs(J[i + (size_t)k * n]));
            for (int i = 0; i < n; i++) {
                double fd = (f1[i] - f2[i]) / (2 * h);
                worst = fmax(worst, fabs(fd - J[i + (size_t)k * n]) / fmax(colmax, 1e-300));
            }
        }
        print_message("flags %d: worst relative Jacobian error %.2e\n", f, worst);
        assert_true(worst < 1e-6);
    }
    free(x), free(f1), free(f2), free(J);
    mlpv_plant_work_free(w);
    mlpv_plant_free(p);
}

static int cmp_complex(const void *a, const void *b)
{
    const double *x = a, *y = b;
    if (x[1] != y[1]) return (x[1] > y[1]) - (x[1] < y[1]);
    return (x[0] > y[0]) - (x[0] < y[0]);
}

/* With every contact off the span the frozen system decouples: its eigenvalues are the
 * bridge's (from the continuum, closed form) and each vehicle's own on a rigid road (from
 * its own matrices), to 1e-9 relative (LAPACK's backward error on a matrix of norm ~1e5). */
static void test_frozen_off_span(void **state)
{
    mlpv_plant *p = make_mixed(12, 0);
    int m = p->ncontacts, n = p->nx;
    double zeta[3] = {-5, -6, 40}, zd[3] = {12, 12, 12};
    mlpv_mat A;
    mlpv_error e;
    assert_int_equal(mlpv_plant_frozen(p, zeta, zd, &A, NULL, NULL, &e), 0);
    double *re = calloc((size_t)n, sizeof *re), *im = calloc((size_t)n, sizeof *im);
    double *got = calloc(2 * (size_t)n, sizeof *got), *want = calloc(2 * (size_t)n, sizeof *got);
    assert_int_equal(mlpv_mat_eig(&A, re, im, &e), 0);
    for (int i = 0; i < n; i++) got[2 * i] = re[i], got[2 * i + 1] = im[i];
    assert_int_equal(mlpv_continuum_eigenvalues(p->cont, re, im, &e), 0);
    int k = 0;
    for (int i = 0; i < p->ns; i++, k++) want[2 * k] = re[i], want[2 * k + 1] = im[i];
    for (int v = 0; v < p->nveh; v++) {
        int nv = p->veh[v].ns;
        if (!nv) continue;
        mlpv_mat Av = {nv, nv, nv, p->veh[v].A};
        assert_int_equal(mlpv_mat_eig(&Av, re, im, &e), 0);
        for (int i = 0; i < nv; i++, k++) want[2 * k] = re[i], want[2 * k + 1] = im[i];
    }
    assert_int_equal(k, n);
    qsort(got, (size_t)n, 2 * sizeof(double), cmp_complex);
    qsort(want, (size_t)n, 2 * sizeof(double), cmp_complex);
    double worst = 0;
    for (int i = 0; i < n; i++) {
        double d = hypot(got[2 * i] - want[2 * i], got[2 * i + 1] - want[2 * i + 1]);
        worst = fmax(worst, d / hypot(want[2 * i], want[2 * i + 1]));
    }
    print_message("off-span eigenvalues: worst relative difference %.2e (%d contacts)\n", worst, m);
    assert_true(worst < 1e-9);
    free(re), free(im), free(got), free(want);
    mlpv_mat_clear(&A);
    mlpv_plant_free(p);
}

/* The frozen A at the contact positions of time t equals the simulation's Jacobian then. */
static void test_frozen_equals_jacobian(void **state)
{
    mlpv_plant *p = make_mixed(12, 0);
    mlpv_plant_work *w = NULL;
    mlpv_error e;
    assert_int_equal(mlpv_plant_work_create(p, &w, &e), 0);
    int n = p->nx;
    double t = 0.7, zeta[3], zd[3];
    mlpv_plant_contacts(p, t, zeta, zd);
    mlpv_mat A;
    assert_int_equal(mlpv_plant_frozen(p, zeta, zd, &A, NULL, NULL, &e), 0);
    double *J = calloc((size_t)n * n, sizeof *J);
    mlpv_plant_jacobian(p, w, t, NULL, J, n);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) assert_true(MLPV_AT(&A, i, j) == J[i + (size_t)j * n]);
    free(J);
    mlpv_mat_clear(&A);
    mlpv_plant_work_free(w);
    mlpv_plant_free(p);
}

/* A sprung mass parked at 0.3 L (speed 0) settles on the static deflection of its weight
 * computed from the same modes (mlpv_continuum_static): after 30 s at 5 % damping the
 * transient has decayed by exp(-0.05 * 2 pi 2 * 30) ~ 1e-8. What remains is the
 * integrator's steady-state bias, of the order of its tolerance: at rtol 1e-8 the match
 * must be 1e-6; at the default rtol (1e-6) within SPEC's 4 digits (measured 2e-5). */
static void parked_run(double rtol, double tol)
{
    mlpv_error e;
    mlpv_continuum *c = NULL;
    double z = 0.05;
    assert_int_equal(mlpv_continuum_simply_supported(20, 1e4, 0, 2, &z, 1, 10, &c, &e), 0);
    mlpv_vehicle *v = calloc(1, sizeof *v);
    assert_int_equal(mlpv_vehicle_sprung_mass_freq(v, 3e4, 1.5, 0.1, &e), 0);
    assert_int_equal(mlpv_vehicle_set_motion(v, 6, 0, 0, &e), 0);
    mlpv_plant *p = NULL;
    assert_int_equal(mlpv_plant_create(c, v, 1, NULL, 9.81, MLPV_CONTACT_BILATERAL, &p, &e), 0);
    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    double pts[2] = {6, 10};
    o.points = pts, o.npoints = 2, o.duration = 30, o.output_step = 0.5, o.rtol = rtol;
    mlpv_sim_result r;
    assert_int_equal(mlpv_simulate(p, &o, &r, &e), 0);
    double pos = 6, F = 3e4 * 9.81;
    for (int i = 0; i < 2; i++) {
        double ws;
        assert_int_equal(mlpv_continuum_static(p->cont, 1, &pos, &F, pts[i], &ws, &e), 0);
        double got = r.w[(size_t)(r.nt - 1) * 2 + i];
        print_message("parked, rtol %.0e: w(%g) = %.9g, static %.9g, rel %.1e\n", rtol, pts[i],
                      got, ws, got / ws - 1);
        assert_true(fabs(got / ws - 1) < tol);
    }
    assert_true(fabs(r.W[r.nt - 1] / (3e4 * 9.81) - 1) < tol);
    mlpv_sim_result_clear(&r);
    mlpv_plant_free(p);
}

static void test_parked_vehicle_static(void **state)
{
    parked_run(1e-8, 1e-6);
    parked_run(0, 1e-4);
}

/* The structured (Woodbury) Newton solve equals a dense LU solve of I - gamma J, in
 * contact and with a contact in flight, for gamma from 1e-5 to 1e-1 s: to 1e-10 relative
 * (the condition number of I - gamma J stays below ~1e4 here, so a backward-stable dense
 * solve is good to ~1e-12). */
static void test_woodbury_solve(void **state)
{
    mlpv_plant *p = make_mixed(12, 1);
    mlpv_plant_work *w = NULL;
    mlpv_woodbury *wb = NULL;
    mlpv_error e;
    assert_int_equal(mlpv_plant_work_create(p, &w, &e), 0);
    assert_int_equal(mlpv__woodbury_create(p, &wb, &e), 0);
    int n = p->nx;
    mlpv_mat M, X;
    assert_int_equal(mlpv_mat_alloc(&M, n, n, &e), 0);
    assert_int_equal(mlpv_mat_alloc(&X, n, 1, &e), 0);
    double *b = calloc((size_t)n, sizeof *b), *x = calloc((size_t)n, sizeof *x);
    int flags[2][3] = {{1, 1, 1}, {1, 0, 1}};
    const double gammas[] = {1e-5, 1e-3, 1e-1};
    double worst = 0;
    for (int f = 0; f < 2; f++)
        for (int gi = 0; gi < 3; gi++) {
            double t = 0.4, g = gammas[gi];
            mlpv_plant_jacobian(p, w, t, flags[f], M.data, M.ld);
            for (int j = 0; j < n; j++)
                for (int i = 0; i < n; i++) MLPV_AT(&M, i, j) = (i == j) - g * MLPV_AT(&M, i, j);
            for (int i = 0; i < n; i++) b[i] = X.data[i] = cos(0.3 * i) + 0.1 * i;
            assert_int_equal(mlpv_mat_solve(&M, &X, &e), 0);
            assert_int_equal(mlpv__woodbury_setup(wb, t, g, flags[f]), 0);
            mlpv__woodbury_solve(wb, b, x);
            double num = 0, den = 0;
            for (int i = 0; i < n; i++) num = fmax(num, fabs(x[i] - X.data[i])), den = fmax(den, fabs(X.data[i]));
            worst = fmax(worst, num / den);
        }
    print_message("Woodbury against dense LU: worst relative difference %.2e\n", worst);
    assert_true(worst < 1e-10);
    free(b), free(x);
    mlpv_mat_clear(&M), mlpv_mat_clear(&X);
    mlpv__woodbury_free(wb);
    mlpv_plant_work_free(w);
    mlpv_plant_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_jacobian_fd),
        cmocka_unit_test(test_frozen_off_span),
        cmocka_unit_test(test_frozen_equals_jacobian),
        cmocka_unit_test(test_parked_vehicle_static),
        cmocka_unit_test(test_woodbury_solve),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
