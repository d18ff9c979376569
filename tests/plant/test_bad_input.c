/* Bad input to the core's public functions: an error status and a message, never a crash
 * (the suite also runs under AddressSanitizer and UBSan). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mlpv/sim.h"
#include "mlpv/ss.h"

#define EXPECT_FAIL(call)                                                                          \
    do {                                                                                           \
        mlpv_error e_;                                                                             \
        mlpv_error_clear(&e_);                                                                     \
        mlpv_error *err = &e_;                                                                     \
        mlpv_status s_ = (call);                                                                   \
        assert_true(s_ < 0);                                                                       \
        assert_true(strlen(e_.message) > 0);                                                       \
        (void)err;                                                                                 \
    } while (0)

static void test_continuum_bad(void **state)
{
    mlpv_continuum *c = NULL;
    double z = 0.05, zz[3] = {0.01, 0.02, 1.5};
    EXPECT_FAIL(mlpv_continuum_simply_supported(-1, 1e4, 0, 2, &z, 1, 5, &c, err));
    EXPECT_FAIL(mlpv_continuum_simply_supported(NAN, 1e4, 0, 2, &z, 1, 5, &c, err));
    EXPECT_FAIL(mlpv_continuum_simply_supported(20, 0, 0, 2, &z, 1, 5, &c, err));
    EXPECT_FAIL(mlpv_continuum_simply_supported(20, 1e4, 0, 0, &z, 1, 5, &c, err));
    EXPECT_FAIL(mlpv_continuum_simply_supported(20, 1e4, 1e9, 2, &z, 1, 5, &c, err));
    EXPECT_FAIL(mlpv_continuum_simply_supported(20, 1e4, INFINITY, 0, &z, 1, 5, &c, err));
    EXPECT_FAIL(mlpv_continuum_simply_supported(20, 1e4, 0, 2, &z, 1, 0, &c, err));
    EXPECT_FAIL(mlpv_continuum_simply_supported(20, 1e4, 0, 2, NULL, 1, 5, &c, err));
    EXPECT_FAIL(mlpv_continuum_simply_supported(20, 1e4, 0, 2, zz, 3, 5, &c, err));
    EXPECT_FAIL(mlpv_continuum_simply_supported(20, 1e4, 0, 2, zz, 3, 3, &c, err));
    EXPECT_FAIL(mlpv_continuum_simply_supported(20, 1e4, 0, 2, &z, 1, 5, NULL, err));
    assert_null(c);
    EXPECT_FAIL(mlpv_continuum_eigenvalues(NULL, zz, zz, err));
    EXPECT_FAIL(mlpv_continuum_static(NULL, 0, NULL, NULL, 0, zz, err));
    mlpv_continuum_free(NULL);
}

static void test_vehicle_bad(void **state)
{
    mlpv_vehicle v;
    EXPECT_FAIL(mlpv_vehicle_force(NULL, 1, err));
    EXPECT_FAIL(mlpv_vehicle_force(&v, -3, err));
    EXPECT_FAIL(mlpv_vehicle_force(&v, NAN, err));
    EXPECT_FAIL(mlpv_vehicle_sprung_mass(&v, 1e3, 0, 1, err));
    EXPECT_FAIL(mlpv_vehicle_sprung_mass(&v, 1e3, 1e5, -1, err));
    EXPECT_FAIL(mlpv_vehicle_sprung_mass_freq(&v, 1e3, -2, 0.1, err));
    EXPECT_FAIL(mlpv_vehicle_sprung_mass_freq(&v, 1e3, 2, 1.0, err));
    EXPECT_FAIL(mlpv_vehicle_sprung_mass_freq(&v, 1e3, 2, NAN, err));
    EXPECT_FAIL(mlpv_vehicle_quarter_car(&v, 0, 1, 1, 1, 1, 0, err));
    EXPECT_FAIL(mlpv_vehicle_quarter_car(&v, 1, 1, 1, 1, -1, 0, err));
    EXPECT_FAIL(mlpv_vehicle_quarter_car(&v, 1, 1, 1, 1, 1, -1, err));
    assert_int_equal(mlpv_vehicle_force(&v, 1e3, NULL), 0);
    EXPECT_FAIL(mlpv_vehicle_set_motion(&v, NAN, 1, 0, err));
    EXPECT_FAIL(mlpv_vehicle_set_motion(&v, 0, INFINITY, 0, err));
    EXPECT_FAIL(mlpv_vehicle_copy(NULL, &v, err));
    mlpv_vehicle_clear(&v);
    mlpv_vehicle_clear(NULL);
}

static void test_plant_and_sim_bad(void **state)
{
    mlpv_error e;
    mlpv_continuum *c = NULL;
    double z = 0.05;
    assert_int_equal(mlpv_continuum_simply_supported(20, 1e4, 0, 2, &z, 1, 3, &c, &e), 0);
    mlpv_plant *p = NULL;
    EXPECT_FAIL(mlpv_plant_create(NULL, NULL, 0, NULL, 9.81, 0, &p, err));
    EXPECT_FAIL(mlpv_plant_create(c, NULL, 1, NULL, 9.81, 0, &p, err));
    EXPECT_FAIL(mlpv_plant_create(c, NULL, 0, NULL, -1, 0, &p, err));
    EXPECT_FAIL(mlpv_plant_create(c, NULL, 0, NULL, 9.81, 7, &p, err));
    mlpv_vehicle *v = calloc(1, sizeof *v);
    assert_int_equal(mlpv_vehicle_force(v, 1e3, &e), 0);
    assert_int_equal(mlpv_vehicle_set_motion(v, 0, 10, 0, &e), 0);
    assert_int_equal(mlpv_plant_create(c, v, 1, NULL, 9.81, 0, &p, &e), 0);
    double zeta = NAN, zd = 1;
    mlpv_mat A;
    EXPECT_FAIL(mlpv_plant_frozen(p, &zeta, &zd, &A, NULL, NULL, err));
    EXPECT_FAIL(mlpv_plant_frozen(NULL, &zeta, &zd, &A, NULL, NULL, err));
    EXPECT_FAIL(mlpv_plant_work_create(NULL, NULL, err));
    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    mlpv_sim_result r;
    o.output_step = -1;
    EXPECT_FAIL(mlpv_simulate(p, &o, &r, err));
    o.output_step = 0.01, o.duration = NAN;
    EXPECT_FAIL(mlpv_simulate(p, &o, &r, err));
    o.duration = 1, o.rtol = 2;
    EXPECT_FAIL(mlpv_simulate(p, &o, &r, err));
    o.rtol = 0, o.npoints = 2, o.points = NULL;
    EXPECT_FAIL(mlpv_simulate(p, &o, &r, err));
    double bad = INFINITY;
    o.npoints = 1, o.points = &bad;
    EXPECT_FAIL(mlpv_simulate(p, &o, &r, err));
    o.duration = 1e9, o.output_step = 1e-3, o.points = NULL, o.npoints = 0;
    EXPECT_FAIL(mlpv_simulate(p, &o, &r, err));
    EXPECT_FAIL(mlpv_simulate(NULL, &o, &r, err));
    mlpv_sim_result_clear(NULL);
    mlpv_plant_free(p);
    mlpv_plant_free(NULL);
}

static void test_matrix_bad(void **state)
{
    mlpv_mat a, b;
    EXPECT_FAIL(mlpv_mat_alloc(&a, -1, 2, err));
    EXPECT_FAIL(mlpv_mat_alloc(NULL, 1, 2, err));
    assert_int_equal(mlpv_mat_alloc(&a, 2, 3, NULL), 0);
    assert_int_equal(mlpv_mat_alloc(&b, 2, 2, NULL), 0);
    double re[3], im[3];
    EXPECT_FAIL(mlpv_mat_eig(&a, re, im, err));
    EXPECT_FAIL(mlpv_mat_solve(&b, &a, err)); /* singular zero matrix */
    MLPV_AT(&b, 0, 0) = NAN;
    EXPECT_FAIL(mlpv_mat_eig(&b, re, im, err));
    EXPECT_FAIL(mlpv_mat_gemm('N', 'N', 1, &a, &a, 0, &b, err));
    mlpv_ss sys;
    EXPECT_FAIL(mlpv_ss_alloc(&sys, -1, 0, 0, err));
    assert_int_equal(mlpv_ss_alloc(&sys, 2, 1, 1, NULL), 0);
    EXPECT_FAIL(mlpv_ss_set_name(&sys, 'q', 0, "a", err));
    EXPECT_FAIL(mlpv_ss_set_name(&sys, 'x', 5, "a", err));
    assert_int_equal(mlpv_ss_find(&sys, 'x', "x2"), 1);
    mlpv_ss_clear(&sys);
    mlpv_mat_clear(&a);
    mlpv_mat_clear(&b);
    mlpv_mat_clear(NULL);
    char buf[64];
    mlpv_error_format(NULL, buf, sizeof buf);
    assert_true(strlen(buf) > 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_continuum_bad),
        cmocka_unit_test(test_vehicle_bad),
        cmocka_unit_test(test_plant_and_sim_bad),
        cmocka_unit_test(test_matrix_bad),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
