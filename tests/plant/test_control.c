/* Controllers closed around the plant stay a plant: a structural controller is a parked,
 * weightless vehicle sensing at one point and acting at another; suspension gain
 * schedules interpolate the vehicle's matrices along its path. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mlpv/sim.h"
#include "sim_linsol.h"

static mlpv_continuum *beam(int modes)
{
    mlpv_error e;
    mlpv_continuum *c = NULL;
    double z = 0.02;
    assert_int_equal(mlpv_continuum_simply_supported(20, 1e4, 0, 2, &z, 1, modes, &c, &e), 0);
    return c;
}

/* vehicles[0]: quarter car, optionally scheduled in cs; then optionally a controller */
static mlpv_plant *make(int scheduled, int with_ctrl, double gain, double xa, double xs)
{
    mlpv_error e;
    int n = with_ctrl ? 2 : 1;
    mlpv_vehicle *v = calloc((size_t)n, sizeof *v);
    assert_int_equal(mlpv_vehicle_quarter_car(&v[0], 4000, 500, 3e5, 1.0e4, 2e6, 0, &e), 0);
    if (scheduled) {
        mlpv_vehicle lo, hi;
        assert_int_equal(mlpv_vehicle_quarter_car(&lo, 4000, 500, 3e5, 0.5e4, 2e6, 0, &e), 0);
        assert_int_equal(mlpv_vehicle_quarter_car(&hi, 4000, 500, 3e5, 2.5e4, 2e6, 0, &e), 0);
        int sz = mlpv_vehicle_mats_size(&lo), ns = 4, nc = 1;
        double *m = malloc(2 * (size_t)sz * sizeof *m), knots[2] = {2, 18};
        for (int k = 0; k < 2; k++) {
            const mlpv_vehicle *q = k ? &hi : &lo;
            double *d = m + (size_t)k * sz;
            memcpy(d, q->A, sizeof(double) * ns * ns);
            memcpy(d + ns * ns, q->B, sizeof(double) * ns * nc);
            memcpy(d + ns * ns + ns * nc, q->C, sizeof(double) * nc * ns);
            memcpy(d + ns * ns + 2 * ns * nc, q->D, sizeof(double) * nc * nc);
        }
        assert_int_equal(mlpv_vehicle_set_schedule(&v[0], 2, knots, m, &e), 0);
        free(m);
        mlpv_vehicle_clear(&lo), mlpv_vehicle_clear(&hi);
    }
    assert_int_equal(mlpv_vehicle_set_motion(&v[0], 0, 20, 0, &e), 0);
    if (with_ctrl) assert_int_equal(mlpv_vehicle_controller(&v[1], 0, NULL, NULL, NULL, -gain, xa, xs, &e), 0);
    mlpv_plant *p = NULL;
    assert_int_equal(mlpv_plant_create(beam(6), v, n, NULL, 9.81, MLPV_CONTACT_BILATERAL, &p, &e), 0);
    return p;
}

static void frozen_at(const mlpv_plant *p, double front, mlpv_mat *A)
{
    double zeta[2] = {front, 0}, zd[2] = {20, 0};
    mlpv_error e;
    if (p->ncontacts == 2) mlpv_plant_contacts(p, 0, zeta, zd), zeta[0] = front, zd[0] = 20;
    assert_int_equal(mlpv_plant_frozen(p, zeta, zd, A, NULL, NULL, &e), 0);
}

/* Zero gain: the closed loop's frozen matrix is the open loop's, entry for entry. */
static void test_zero_gain_is_open_loop(void **state)
{
    mlpv_plant *po = make(0, 0, 0, 0, 0), *pc = make(0, 1, 0.0, 7, 12);
    mlpv_mat Ao, Ac;
    frozen_at(po, 9, &Ao);
    frozen_at(pc, 9, &Ac);
    assert_int_equal(Ao.rows, Ac.rows);
    for (int j = 0; j < Ao.cols; j++)
        for (int i = 0; i < Ao.rows; i++) assert_true(MLPV_AT(&Ao, i, j) == MLPV_AT(&Ac, i, j));
    mlpv_mat_clear(&Ao), mlpv_mat_clear(&Ac);
    mlpv_plant_free(po), mlpv_plant_free(pc);
}

/* Velocity feedback g from sensor x_s to actuator x_a adds -g bw(x_a) cv(x_s)^T to the
 * continuum block, built here from the continuum's own vectors (1e-12 relative: the same
 * products summed in another order). Collocated, it damps the first mode. */
static void test_velocity_feedback_structure(void **state)
{
    double g = 3e5, xa = 7, xs = 12;
    mlpv_plant *po = make(0, 0, 0, 0, 0), *pc = make(0, 1, g, xa, xs);
    mlpv_mat Ao, Ac;
    frozen_at(po, 9, &Ao);
    frozen_at(pc, 9, &Ac);
    int ns = po->ns;
    double *bw = calloc((size_t)ns, sizeof *bw), *cv = calloc((size_t)ns, sizeof *cv);
    po->cont->eval(po->cont, xa, bw, NULL, NULL, NULL);
    po->cont->eval(po->cont, xs, NULL, NULL, cv, NULL);
    double worst = 0, scale = mlpv_mat_maxabs(&Ao);
    for (int j = 0; j < Ao.cols; j++)
        for (int i = 0; i < Ao.rows; i++) {
            double want = MLPV_AT(&Ao, i, j) + (i < ns && j < ns ? -g * bw[i] * cv[j] : 0);
            worst = fmax(worst, fabs(MLPV_AT(&Ac, i, j) - want) / scale);
        }
    print_message("velocity feedback: frozen A off the rank-1 construction by %.2e\n", worst);
    assert_true(worst < 1e-12);
    free(bw), free(cv);
    mlpv_mat_clear(&Ao), mlpv_mat_clear(&Ac);
    mlpv_plant_free(po), mlpv_plant_free(pc);
    /* collocated at midspan: mode 1's decay rate grows (the vehicle is off the span) */
    mlpv_plant *p0 = make(0, 1, 0, 10, 10), *p1 = make(0, 1, g, 10, 10);
    mlpv_error e;
    double re0[1] = {0}, im0[1] = {0};
    mlpv_mat A0, A1;
    frozen_at(p0, -30, &A0);
    frozen_at(p1, -30, &A1);
    int n = A0.rows;
    double *r0 = malloc((size_t)n * sizeof *r0), *i0 = malloc((size_t)n * sizeof *i0);
    double *r1 = malloc((size_t)n * sizeof *r1), *i1 = malloc((size_t)n * sizeof *i1);
    assert_int_equal(mlpv_mat_eig(&A0, r0, i0, &e), 0);
    assert_int_equal(mlpv_mat_eig(&A1, r1, i1, &e), 0);
    double w1 = 2 * M_PI * 2;
    for (int i = 0; i < n; i++) /* mode 1: the eigenvalue nearest i w1 */
        if (fabs(i0[i] - w1) < fabs(im0[0] - w1)) re0[0] = r0[i], im0[0] = i0[i];
    double best = INFINITY, re1 = 0;
    for (int i = 0; i < n; i++)
        if (i1[i] > 0 && fabs(i1[i] - w1) < best) best = fabs(i1[i] - w1), re1 = r1[i];
    /* first order: extra decay g phi1(L/2)^2 / 2 = g / (m L) / 2 */
    double extra = g * 2.0 / (1e4 * 20) / 2;
    print_message("mode 1 decay %.6f -> %.6f 1/s (first-order extra %.6f)\n", -re0[0], -re1, extra);
    assert_true(-re1 > -re0[0] + 0.9 * extra && -re1 < -re0[0] + 1.1 * extra);
    free(r0), free(i0), free(r1), free(i1);
    mlpv_mat_clear(&A0), mlpv_mat_clear(&A1);
    mlpv_plant_free(p0), mlpv_plant_free(p1);
}

/* A schedule linear in c_s between knots 2 m (0.5e4) and 18 m (2.5e4): at 10 m the frozen
 * matrix equals an unscheduled quarter car with c_s = 1.5e4 (the matrices are affine in
 * c_s: 1e-13 relative), and outside the knots it is clamped. */
static void test_schedule_interpolates(void **state)
{
    mlpv_plant *ps = make(1, 0, 0, 0, 0);
    mlpv_error e;
    mlpv_vehicle *v = calloc(1, sizeof *v);
    assert_int_equal(mlpv_vehicle_quarter_car(v, 4000, 500, 3e5, 1.5e4, 2e6, 0, &e), 0);
    assert_int_equal(mlpv_vehicle_set_motion(v, 0, 20, 0, &e), 0);
    mlpv_plant *pm = NULL;
    assert_int_equal(mlpv_plant_create(beam(6), v, 1, NULL, 9.81, 0, &pm, &e), 0);
    mlpv_mat As, Am;
    frozen_at(ps, 10, &As);
    frozen_at(pm, 10, &Am);
    double worst = 0, scale = mlpv_mat_maxabs(&Am);
    for (int j = 0; j < As.cols; j++)
        for (int i = 0; i < As.rows; i++)
            worst = fmax(worst, fabs(MLPV_AT(&As, i, j) - MLPV_AT(&Am, i, j)) / scale);
    print_message("schedule at midpoint: off the interpolated vehicle by %.2e\n", worst);
    assert_true(worst < 1e-13);
    mlpv_mat_clear(&As);
    frozen_at(ps, -50, &As); /* clamped to the first knot: c_s = 0.5e4 */
    int off = ps->veh_offset[0];
    assert_true(fabs(MLPV_AT(&As, off + 2, off + 2) - (-0.5e4 / 4000)) < 1e-15);
    mlpv_mat_clear(&As), mlpv_mat_clear(&Am);
    mlpv_plant_free(ps), mlpv_plant_free(pm);
}

/* With a schedule and a controller the Jacobian still matches central differences of the
 * right-hand side (1e-6 of the column, as in test_plant.c), and the structured Newton
 * solve still matches a dense LU (1e-10). */
static void test_jacobian_and_solver_with_control(void **state)
{
    mlpv_plant *p = make(1, 1, 2e5, 6, 13);
    mlpv_plant_work *w = NULL;
    mlpv_woodbury *wb = NULL;
    mlpv_error e;
    assert_int_equal(mlpv_plant_work_create(p, &w, &e), 0);
    assert_int_equal(mlpv__woodbury_create(p, &wb, &e), 0);
    int n = p->nx;
    double *x = calloc((size_t)n, sizeof *x), *f1 = calloc((size_t)n, sizeof *x);
    double *f2 = calloc((size_t)n, sizeof *x), *J = calloc((size_t)n * n, sizeof *x);
    for (int i = 0; i < n; i++) x[i] = 1e-3 * cos(0.7 + i);
    double t = 0.45, worst = 0;
    mlpv_plant_jacobian(p, w, t, NULL, J, n);
    for (int k = 0; k < n; k++) {
        double h = 1e-6 * (1 + fabs(x[k])), xk = x[k], colmax = 0;
        x[k] = xk + h, mlpv_plant_rhs(p, w, t, x, NULL, f1, NULL);
        x[k] = xk - h, mlpv_plant_rhs(p, w, t, x, NULL, f2, NULL);
        x[k] = xk;
        for (int i = 0; i < n; i++) colmax = fmax(colmax, fabs(J[i + (size_t)k * n]));
        for (int i = 0; i < n; i++)
            worst = fmax(worst, fabs((f1[i] - f2[i]) / (2 * h) - J[i + (size_t)k * n]) / fmax(colmax, 1e-300));
    }
    print_message("with control: Jacobian vs differences %.2e\n", worst);
    assert_true(worst < 1e-6);
    mlpv_mat M, X;
    assert_int_equal(mlpv_mat_alloc(&M, n, n, &e), 0);
    assert_int_equal(mlpv_mat_alloc(&X, n, 1, &e), 0);
    double g = 1e-3;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) MLPV_AT(&M, i, j) = (i == j) - g * J[i + (size_t)j * n];
    for (int i = 0; i < n; i++) f1[i] = X.data[i] = sin(0.2 * i + 1);
    assert_int_equal(mlpv_mat_solve(&M, &X, &e), 0);
    assert_int_equal(mlpv__woodbury_setup(wb, t, g, NULL), 0);
    mlpv__woodbury_solve(wb, f1, f2);
    double dn = 0, dd = 0;
    for (int i = 0; i < n; i++) dn = fmax(dn, fabs(f2[i] - X.data[i])), dd = fmax(dd, fabs(X.data[i]));
    print_message("with control: Woodbury vs dense %.2e\n", dn / dd);
    assert_true(dn < 1e-10 * dd);
    free(x), free(f1), free(f2), free(J);
    mlpv_mat_clear(&M), mlpv_mat_clear(&X);
    mlpv__woodbury_free(wb);
    mlpv_plant_work_free(w);
    mlpv_plant_free(p);
}

static void test_bad_control(void **state)
{
    mlpv_vehicle v;
    mlpv_error e;
    double knots[2] = {3, 1}, m[2 * 32] = {0};
    assert_true(mlpv_vehicle_controller(&v, 0, NULL, NULL, NULL, NAN, 1, 2, &e) < 0);
    assert_true(mlpv_vehicle_controller(&v, 2, NULL, NULL, NULL, 1, 1, 2, &e) < 0);
    assert_int_equal(mlpv_vehicle_quarter_car(&v, 4000, 500, 3e5, 1e4, 2e6, 0, &e), 0);
    assert_true(mlpv_vehicle_set_schedule(&v, 2, knots, m, &e) < 0);
    knots[1] = 5, m[3] = INFINITY;
    assert_true(mlpv_vehicle_set_schedule(&v, 2, knots, m, &e) < 0);
    assert_true(mlpv_vehicle_set_schedule(&v, -1, knots, m, &e) < 0);
    mlpv_vehicle_clear(&v);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_zero_gain_is_open_loop),
        cmocka_unit_test(test_velocity_feedback_structure),
        cmocka_unit_test(test_schedule_interpolates),
        cmocka_unit_test(test_jacobian_and_solver_with_control),
        cmocka_unit_test(test_bad_control),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
