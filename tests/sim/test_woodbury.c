/* The structured Newton solver (sim_linsol.c) against a dense LU of I - gamma J for a
 * mixed platoon on a continuous beam: vehicles on the span, off it on either side, one
 * straddling the entry (its rear axle off), a force vehicle with no states, contacts in
 * flight. Off-span contacts give the solver no columns and each vehicle has its own
 * block, so this checks that nothing they carry is lost. Then trains of sprung axles,
 * whose vehicle block splits into one block per axle (factored block by block): fixed
 * matrices (blocks found once) and a schedule (blocks found at each set-up). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "lapack.h"
#include "mlpv/sim.h"
#include "plant_impl.h"
#include "sim_linsol.h"

#define NVEH 6

static mlpv_plant *mixed_platoon(void)
{
    mlpv_error e;
    mlpv_continuum *c = NULL;
    double spans[3] = {40, 40, 40}, EI = 2e10, mu = 1e4, z = 0.02;
    assert_int_equal(mlpv_continuum_continuous(3, spans, &EI, 1, &mu, 1, &z, 1, 8, &c, &e), 0);
    mlpv_vehicle *v = calloc(NVEH, sizeof *v);
    assert_non_null(v);
    mlpv_axle ax = {700, 4e5, 1e4, 1.75e6, 500};
    assert_int_equal(mlpv_vehicle_quarter_car(&v[0], 4500, 600, 4e5, 2e4, 1.75e6, 1e3, &e), 0);
    assert_int_equal(mlpv_vehicle_half_car(&v[1], 1.2e4, 5e4, 4.5, 2.7, &ax, &ax, &e), 0);
    assert_int_equal(mlpv_vehicle_sprung_mass_freq(&v[2], 3e4, 15, 0.1, &e), 0);
    assert_int_equal(mlpv_vehicle_force(&v[3], 2e4, &e), 0);
    assert_int_equal(mlpv_vehicle_quarter_car(&v[4], 4500, 600, 4e5, 2e4, 1.75e6, 1e3, &e), 0);
    assert_int_equal(mlpv_vehicle_quarter_car(&v[5], 3000, 500, 3e5, 1e4, 1.5e6, 0, &e), 0);
    /* fronts at t = 0: on, straddling the entry, before, on, past the end, on */
    const double front[NVEH] = {10, 2, -30, 61.5, 130, 100};
    for (int i = 0; i < NVEH; i++)
        assert_int_equal(mlpv_vehicle_set_motion(&v[i], front[i], 20, 0, &e), 0);
    mlpv_plant *p = NULL;
    assert_int_equal(mlpv_plant_create(c, v, NVEH, NULL, 9.81, MLPV_CONTACT_UNILATERAL, &p, &e), 0);
    return p;
}

/* Two trains of sprung axles (6 axles, 24 states each, 4 on the span at t = 0.05) on the
 * same beam: the first with its fixed matrices, the second scheduled on two knots (A
 * 10 % stiffer at the second), so its blocks are found in each assembled block. */
static mlpv_plant *trains(void)
{
    mlpv_error e;
    mlpv_continuum *c = NULL;
    double spans[3] = {40, 40, 40}, EI = 2e10, mu = 1e4, z = 0.02;
    assert_int_equal(mlpv_continuum_continuous(3, spans, &EI, 1, &mu, 1, &z, 1, 8, &c, &e), 0);
    mlpv_vehicle *v = calloc(2, sizeof *v);
    assert_non_null(v);
    mlpv_axle ax = {2000, 1.2e6, 3e4, 1.5e9, 0};
    double off[6] = {0, 2.5, 11, 13.5, 22, 24.5}, load[6] = {1.7e5, 1.7e5, 1.5e5, 1.5e5, 1.7e5, 1.7e5};
    for (int i = 0; i < 2; i++) {
        assert_int_equal(mlpv_vehicle_train(&v[i], 6, off, load, 9.81, &ax, &e), 0);
        assert_int_equal(mlpv_vehicle_set_motion(&v[i], i ? 60 : 15, 20, 0, &e), 0);
    }
    int ns = v[1].ns, nc = v[1].nc, sz = mlpv_vehicle_mats_size(&v[1]);
    double *mats = malloc(2 * (size_t)sz * sizeof *mats), knots[2] = {0, 100};
    assert_non_null(mats);
    for (int k = 0; k < 2; k++) {
        double *m = mats + (size_t)k * sz;
        memcpy(m, v[1].A, (size_t)ns * ns * sizeof *m);
        memcpy(m + ns * ns, v[1].B, (size_t)ns * nc * sizeof *m);
        memcpy(m + ns * ns + ns * nc, v[1].C, (size_t)nc * ns * sizeof *m);
        memcpy(m + ns * ns + 2 * ns * nc, v[1].D, (size_t)nc * nc * sizeof *m);
        for (int i = 0; k && i < ns * ns; i++) m[i] *= 1.1;
    }
    assert_int_equal(mlpv_vehicle_set_schedule(&v[1], 2, knots, mats, &e), 0);
    free(mats);
    mlpv_plant *p = NULL;
    assert_int_equal(mlpv_plant_create(c, v, 2, NULL, 9.81, MLPV_CONTACT_UNILATERAL, &p, &e), 0);
    return p;
}

static void check_against_dense(mlpv_plant *p)
{
    mlpv_error e;
    int n = p->nx, m = p->ncontacts;
    mlpv_plant_work *w = NULL;
    assert_int_equal(mlpv_plant_work_create(p, &w, &e), 0);
    double *x = calloc((size_t)n, sizeof *x), *b = calloc((size_t)n, sizeof *b);
    double *xs = calloc((size_t)n, sizeof *xs), *xd = calloc((size_t)n, sizeof *xd);
    double *J = calloc((size_t)n * n, sizeof *J), *M = calloc((size_t)n * n, sizeof *M);
    int *piv = calloc((size_t)n, sizeof *piv), *flags = calloc((size_t)m, sizeof *flags);
    assert_true(x && b && xs && xd && J && M && piv && flags);
    for (int i = 0; i < n; i++)
        x[i] = 1e-4 * sin(1.0 + i), b[i] = cos(0.3 * i);
    for (int f = 0; f < 3; f++) {
        /* all touching; every other contact flying; all flying */
        for (int j = 0; j < m; j++)
            flags[j] = f == 0 ? 1 : f == 1 ? j % 2 : 0;
        for (int gi = 0; gi < 2; gi++) {
            double gamma = gi ? 2e-2 : 1e-4, t = 0.05;
            mlpv__plant_jacobian_at(p, w, t, x, flags, J, n);
            for (size_t i = 0; i < (size_t)n * n; i++)
                M[i] = -gamma * J[i];
            for (int i = 0; i < n; i++)
                M[i + (size_t)i * n] += 1, xd[i] = b[i];
            int one = 1, info = 0;
            dgesv_(&n, &one, M, &n, piv, xd, &n, &info);
            assert_int_equal(info, 0);
            mlpv_woodbury *wb = NULL;
            assert_int_equal(mlpv__woodbury_create(p, &wb, &e), 0);
            assert_int_equal(mlpv__woodbury_setup_at(wb, t, x, gamma, flags), 0);
            mlpv__woodbury_solve(wb, b, xs);
            double err = 0, sc = 0;
            for (int i = 0; i < n; i++)
                err = fmax(err, fabs(xs[i] - xd[i])), sc = fmax(sc, fabs(xd[i]));
            print_message("flags %d, gamma %g: structured vs dense %.2e\n", f, gamma, err / sc);
            assert_true(err <= 1e-10 * sc);
            mlpv__woodbury_free(wb);
        }
    }
    free(x), free(b), free(xs), free(xd), free(J), free(M), free(piv), free(flags);
    mlpv_plant_work_free(w);
    mlpv_plant_free(p);
}

static void test_solver_matches_dense(void **state)
{
    (void)state;
    check_against_dense(mixed_platoon());
}

static void test_trains_match_dense(void **state)
{
    (void)state;
    check_against_dense(trains());
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_solver_matches_dense),
        cmocka_unit_test(test_trains_match_dense),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
