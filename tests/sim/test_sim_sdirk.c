/* ARKODE's SDIRK methods behind mlpv's stops, roots, outputs and structured Newton solver
 * (MLPV_SIM_SDIRK), checked against CVODE's BDF 5 at rtol 1e-11 (an independent method of
 * another family, 16444 steps on the first case):
 *  - the paper's hard platoon, 10 modes (a linear plant: one exact Newton iteration per
 *    stage): the errors of the peaks and of the whole history fall as rtol is tightened
 *    and are within stated bounds at the default rtol 1e-6;
 *  - a quarter car with nonlinear elements (piecewise spring, bilinear damper, bump stop,
 *    Coulomb friction) and a unilateral tyre over a pothole (Newton iterations, kink roots,
 *    lift-off and touchdown): the same events and the same response as BDF. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <stdlib.h>

#include "mlpv/element.h"
#include "mlpv/sim.h"

static mlpv_plant *platoon(int modes)
{
    mlpv_error e;
    mlpv_continuum *c = NULL;
    double z = 0.05;
    assert_int_equal(mlpv_continuum_simply_supported(20, 1e4, 0, 2, &z, 1, modes, &c, &e), 0);
    mlpv_vehicle *v = calloc(5, sizeof *v);
    assert_non_null(v);
    for (int i = 0; i < 5; i++) {
        assert_int_equal(mlpv_vehicle_sprung_mass_freq(&v[i], 3e4, 15, 0.1, &e), 0);
        assert_int_equal(mlpv_vehicle_set_motion(&v[i], -15.0 * i, 30, 0, &e), 0);
    }
    mlpv_plant *p = NULL;
    assert_int_equal(mlpv_plant_create(c, v, 5, NULL, 9.81, MLPV_CONTACT_BILATERAL, &p, &e), 0);
    return p;
}

static void run(const mlpv_plant *p, mlpv_sim_method method, int order, double rtol,
                double duration, mlpv_sim_result *r)
{
    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    static const double pts[1] = {10};
    o.points = pts, o.npoints = 1, o.method = method, o.max_order = order, o.rtol = rtol;
    o.duration = duration;
    mlpv_error e;
    assert_int_equal(mlpv_simulate(p, &o, r, &e), 0);
    assert_int_equal(r->stats.method, method);
}

/* Peak and worst-row errors of midspan deflection and dynamic contact force, relative to
 * the reference's peaks. */
static void errors(const mlpv_plant *p, const mlpv_sim_result *a, const mlpv_sim_result *ref,
                   double e[4])
{
    int m = p->ncontacts;
    double wp = 0, fp = 0, wa = 0, fa = 0, hw = 0, hf = 0;
    assert_int_equal(a->nt, ref->nt);
    for (int k = 0; k < ref->nt; k++) {
        wp = fmax(wp, fabs(ref->w[k])), wa = fmax(wa, fabs(a->w[k]));
        hw = fmax(hw, fabs(a->w[k] - ref->w[k]));
        for (int j = 0; j < m; j++) {
            double f = a->W[(size_t)k * m + j] - p->d[j], fr = ref->W[(size_t)k * m + j] - p->d[j];
            fp = fmax(fp, fabs(fr)), fa = fmax(fa, fabs(f)), hf = fmax(hf, fabs(f - fr));
        }
    }
    e[0] = fabs(wa / wp - 1), e[1] = fabs(fa / fp - 1), e[2] = hw / wp, e[3] = hf / fp;
}

/* Measured at 10 modes, order 4 (peak w, peak force, worst row w, worst row force), the
 * test prints them: rtol 1e-5: 9.8e-8, 1.8e-6, 2.3e-6, 5.5e-5 (1099 steps); the default
 * 1e-6: 6.6e-9, 1.3e-7, 4.5e-7, 3.9e-6 (2049 steps; CVODE's Adams 5: 4.1e-9, 7.9e-8,
 * 1.4e-7, 1.8e-6 in 5190 steps); 1e-7: 4.4e-10, 3.1e-8, 5.2e-8, 2.9e-7. The bounds at
 * 1e-6 are about 10x the measured values (a change of method, order or solver that loses
 * an order of magnitude fails), and every error must fall from 1e-5 to 1e-7. */
static void test_platoon_against_bdf5(void **state)
{
    (void)state;
    mlpv_plant *p = platoon(10);
    mlpv_sim_result ref, a;
    run(p, MLPV_SIM_BDF, 5, 1e-11, 0, &ref);
    double e[3][4];
    const double rtols[3] = {1e-5, 1e-6, 1e-7};
    for (int i = 0; i < 3; i++) {
        run(p, MLPV_SIM_SDIRK, 0, rtols[i], 0, &a);
        errors(p, &a, &ref, e[i]);
        print_message("SDIRK 5-3-4 rtol %.0e: %ld steps, errors peak w %.2e, peak force %.2e, "
                      "worst row w %.2e, worst row force %.2e\n",
                      rtols[i], a.stats.steps, e[i][0], e[i][1], e[i][2], e[i][3]);
        assert_true(a.stats.steps > 0 && a.stats.rhs_evals > a.stats.steps);
        mlpv_sim_result_clear(&a);
    }
    for (int q = 0; q < 4; q++) assert_true(e[2][q] < e[0][q]); /* converges */
    assert_true(e[1][0] < 1e-7 && e[1][1] < 2e-6);              /* peaks */
    assert_true(e[1][2] < 5e-6 && e[1][3] < 5e-5);              /* history */
    mlpv_sim_result_clear(&ref);
    mlpv_plant_free(p);
}

static const double MB = 400, MA = 60, KT = 2e6, G = 9.81;

/* A quarter car with four nonlinear elements and a unilateral tyre over a 3 cm pothole on
 * the 20 m span (4 modes): Newton iterations on a nonlinear plant, kinks and lift-off as
 * roots. The two methods must see the same number of lift-offs and touchdowns and agree
 * to 1e-4 of the peaks (the SPEC's promise for peaks) at rtol 1e-8 each. */
static void test_nonlinear_liftoff_against_bdf(void **state)
{
    (void)state;
    mlpv_law nl[4];
    mlpv_error e;
    double xs[4] = {0, 0.005, 0.015, 0.04}, fs[4] = {0, 1.5e3, 6e3, 2.5e4};
    assert_int_equal(mlpv_law_piecewise(&nl[0], 4, xs, fs, 0, 1, &e), 0);
    assert_int_equal(mlpv_law_bilinear(&nl[1], 1e3, 3e3, &e), 0);
    assert_int_equal(mlpv_law_bump_stop(&nl[2], KT, 0.002, 5 * KT, &e), 0);
    assert_int_equal(mlpv_law_coulomb(&nl[3], 200, 0.05, &e), 0);
    mlpv_continuum *c = NULL;
    double z = 0.05;
    assert_int_equal(mlpv_continuum_simply_supported(20, 1e4, 0, 2, &z, 1, 4, &c, &e), 0);
    mlpv_vehicle *v = calloc(1, sizeof *v);
    assert_non_null(v);
    assert_int_equal(mlpv_vehicle_quarter_car_laws(v, MB, MA, nl, G, &e), 0);
    assert_int_equal(mlpv_vehicle_set_motion(v, -25, 20, 0, &e), 0);
    mlpv_law_clear(&nl[0]);
    mlpv_road *rd = NULL;
    assert_int_equal(mlpv_road_create(0.24, &rd, &e), 0);
    assert_int_equal(mlpv_road_add_bump(rd, 5, 1.0, 0.03, -1, MLPV_SHAPE_COSINE, &e), 0);
    mlpv_plant *p = NULL;
    assert_int_equal(mlpv_plant_create(c, v, 1, rd, G, MLPV_CONTACT_UNILATERAL, &p, &e), 0);
    mlpv_sim_result b, s;
    run(p, MLPV_SIM_BDF, 5, 1e-8, 2.0, &b);
    run(p, MLPV_SIM_SDIRK, 0, 1e-8, 2.0, &s);
    double wp = 0, fp = 0, dw = 0, df = 0;
    for (int k = 0; k < b.nt; k++) {
        wp = fmax(wp, fabs(b.w[k])), dw = fmax(dw, fabs(s.w[k] - b.w[k]));
        fp = fmax(fp, fabs(b.W[k])), df = fmax(df, fabs(s.W[k] - b.W[k]));
    }
    double pw = 0, ps = 0, fw = 0, fs2 = 0;
    for (int k = 0; k < b.nt; k++)
        pw = fmax(pw, b.w[k]), ps = fmax(ps, s.w[k]), fw = fmax(fw, b.W[k]), fs2 = fmax(fs2, s.W[k]);
    print_message("nonlinear quarter car: BDF %ld lift-offs, %ld touchdowns, %ld events; SDIRK "
                  "%ld, %ld, %ld; peaks differ by %.2e (w), %.2e (W); worst rows %.2e, %.2e\n",
                  b.stats.liftoffs, b.stats.touchdowns, b.stats.events, s.stats.liftoffs,
                  s.stats.touchdowns, s.stats.events, fabs(ps / pw - 1), fabs(fs2 / fw - 1),
                  dw / wp, df / fp);
    assert_true(b.stats.liftoffs > 0);
    assert_int_equal(s.stats.liftoffs, b.stats.liftoffs);
    assert_int_equal(s.stats.touchdowns, b.stats.touchdowns);
    assert_true(fabs(ps / pw - 1) < 1e-4 && fabs(fs2 / fw - 1) < 1e-4);
    mlpv_sim_result_clear(&b), mlpv_sim_result_clear(&s);
    mlpv_plant_free(p);
}

static void test_bad_order(void **state)
{
    (void)state;
    mlpv_plant *p = platoon(2);
    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    o.method = MLPV_SIM_SDIRK, o.max_order = 1;
    mlpv_sim_result r;
    mlpv_error e;
    assert_int_equal(mlpv_simulate(p, &o, &r, &e), MLPV_EINVAL);
    o.max_order = 6;
    assert_int_equal(mlpv_simulate(p, &o, &r, &e), MLPV_EINVAL);
    mlpv_plant_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_platoon_against_bdf5),
        cmocka_unit_test(test_nonlinear_liftoff_against_bdf),
        cmocka_unit_test(test_bad_order),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
