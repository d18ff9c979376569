/* The whole time history, not only the peaks, to the default tolerance's promise (issue
 * "perf", item 4): the paper's hard platoon (10 modes, Adams at rtol 1e-6 by default;
 * five vehicles enter at x = 0 and leave at x = L, their contact dampers feeling the
 * bridge's slope from the moment they enter) against a tight reference (BDF 5 at rtol
 * 1e-11, 16e3 steps: its own error is below 1e-9 of the peaks, as rtol 1e-10 and 1e-11
 * agree), compared row by row at the 1 ms outputs.
 *
 * Before the fix, the step that landed on an entry time evaluated the right-hand side at
 * the stop with the contact already on the span (x = 0 counts as on), so its dashpot was
 * driven by the slope during the whole step before the entry: a force error of 1.94e-4 of
 * the peak right at each entry, decaying over ~20 ms (the peaks: force 8.0e-6, deflection
 * 2.1e-7; the deflection history 2.5e-6). The integrator now sees the plant from inside
 * each segment (one-sided at the stops): the worst row is 1.8e-6 of the peak force and
 * 1.4e-7 of the peak deflection (measured; the peaks 7.9e-8 and 4.1e-9). The bounds below
 * are about 10x the measured errors (other compilers and libm round differently) and
 * below the old errors, so the test fails without the fix (checked: 2.45e-6 > 1.5e-6). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <stdlib.h>

#include "mlpv/sim.h"

static const double points[3] = {5, 10, 15};

static mlpv_plant *paper_platoon(void)
{
    mlpv_error e;
    mlpv_continuum *c = NULL;
    double z = 0.05;
    assert_int_equal(mlpv_continuum_simply_supported(20, 1e4, 0, 2, &z, 1, 10, &c, &e), 0);
    mlpv_vehicle *v = calloc(5, sizeof *v);
    assert_non_null(v);
    for (int i = 0; i < 5; i++) {
        assert_int_equal(mlpv_vehicle_sprung_mass_freq(&v[i], 3e4, 15.0, 0.10, &e), 0);
        assert_int_equal(mlpv_vehicle_set_motion(&v[i], -15.0 * i, 30.0, 0, &e), 0);
    }
    mlpv_plant *p = NULL;
    assert_int_equal(mlpv_plant_create(c, v, 5, NULL, 9.81, MLPV_CONTACT_BILATERAL, &p, &e), 0);
    return p;
}

static void simulate(const mlpv_plant *p, int tight, mlpv_sim_result *r)
{
    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    o.points = points, o.npoints = 3;
    if (tight) o.method = MLPV_SIM_BDF, o.max_order = 5, o.rtol = 1e-11;
    mlpv_error e;
    assert_int_equal(mlpv_simulate(p, &o, r, &e), 0);
}

static void test_history_to_the_tolerance(void **state)
{
    (void)state;
    mlpv_plant *p = paper_platoon();
    mlpv_sim_result a, ref;
    simulate(p, 0, &a);
    simulate(p, 1, &ref);
    assert_int_equal(a.nt, ref.nt);
    int m = a.ncontacts;
    double wpk = 0, fpk = 0, wa = 0, fa = 0, ew = 0, ef = 0, t_ef = 0;
    for (int k = 0; k < a.nt; k++) {
        double w = a.w[(size_t)k * 3 + 1], wr = ref.w[(size_t)k * 3 + 1];
        wpk = fmax(wpk, fabs(wr)), wa = fmax(wa, fabs(w));
        ew = fmax(ew, fabs(w - wr));
        for (int j = 0; j < m; j++) {
            double f = a.W[(size_t)k * m + j] - p->d[j], fr = ref.W[(size_t)k * m + j] - p->d[j];
            fpk = fmax(fpk, fabs(fr)), fa = fmax(fa, fabs(f));
            if (fabs(f - fr) > ef) ef = fabs(f - fr), t_ef = a.t[k];
        }
    }
    print_message("peaks: deflection %.2e, dynamic force %.2e off the reference; worst row: "
                  "deflection %.2e, force %.2e of the peak (at t = %.3f s)\n",
                  fabs(wa / wpk - 1), fabs(fa / fpk - 1), ew / wpk, ef / fpk, t_ef);
    assert_true(ew <= 1.5e-6 * wpk);
    assert_true(ef <= 2e-5 * fpk);
    mlpv_sim_result_clear(&a), mlpv_sim_result_clear(&ref);
    mlpv_plant_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_history_to_the_tolerance),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
