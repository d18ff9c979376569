/* Time-step convergence: the same sprung-mass crossing integrated at several tolerances
 * agrees with the tightest run, and the default tolerances give peaks to 4 digits and the
 * whole time history to the tolerance's promise; the SDIRK methods (MLPV_SIM_SDIRK) against
 * BDF 5 at rtol 1e-11. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <stdlib.h>

#include "mlpv/sim.h"

/* The paper's hard platoon (5 x 30 t at 15 Hz, 10 % damping, 30 m/s, 15 m apart) on the
 * 20 m, 2 Hz, 5 % damped span with 10 modes. */
static mlpv_plant *make_platoon(int modes)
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

static double g_amax, g_vmax; /* peak |a|, |v| at midspan of the last run */

static void peaks(const mlpv_plant *p, double rtol, mlpv_sim_method method, double *wmax,
                  double *fmax_, long *steps)
{
    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    double mid = 10;
    o.points = &mid;
    o.npoints = 1;
    o.rtol = rtol;
    o.method = method;
    mlpv_sim_result r;
    mlpv_error e;
    assert_int_equal(mlpv_simulate(p, &o, &r, &e), 0);
    *wmax = 0, *fmax_ = 0, g_amax = 0, g_vmax = 0;
    for (int i = 0; i < r.nt; i++) {
        *wmax = fmax(*wmax, r.w[i]);
        g_amax = fmax(g_amax, fabs(r.a[i])), g_vmax = fmax(g_vmax, fabs(r.v[i]));
        for (int j = 0; j < r.ncontacts; j++)
            *fmax_ = fmax(*fmax_, fabs(r.W[(size_t)i * r.ncontacts + j] - p->d[j]));
    }
    *steps = r.stats.steps;
    mlpv_sim_result_clear(&r);
}

/* Errors against rtol 1e-10 must shrink with rtol, and the default (rtol 1e-6) must give
 * the peak deflection and the peak dynamic force to 1e-4 relative (4 digits, SPEC). */
static void test_tolerance_convergence(void **state)
{
    mlpv_plant *p = make_platoon(10);
    double wref, fref, w, f;
    long steps;
    peaks(p, 1e-10, MLPV_SIM_AUTO, &wref, &fref, &steps);
    const double rtols[] = {1e-4, 1e-6, 1e-8};
    double prev = INFINITY;
    for (int i = 0; i < 3; i++) {
        peaks(p, rtols[i], MLPV_SIM_AUTO, &w, &f, &steps);
        double ew = fabs(w / wref - 1), ef = fabs(f / fref - 1), emax = fmax(ew, ef);
        print_message("rtol %.0e: peak w err %.2e, peak dyn. force err %.2e, %ld steps\n", rtols[i],
                      ew, ef, steps);
        assert_true(emax <= prev);
        prev = emax;
        if (rtols[i] == 1e-6) assert_true(emax < 1e-4);
    }
    double aref, vref;
    peaks(p, 1e-10, MLPV_SIM_AUTO, &wref, &fref, &steps);
    aref = g_amax, vref = g_vmax;
    peaks(p, 0, MLPV_SIM_AUTO, &w, &f, &steps); /* the defaults */
    print_message("defaults: peak a err %.2e, peak v err %.2e\n", fabs(g_amax / aref - 1),
                  fabs(g_vmax / vref - 1));
    assert_true(fabs(w / wref - 1) < 1e-4 && fabs(f / fref - 1) < 1e-4);
    assert_true(fabs(g_amax / aref - 1) < 1e-4 && fabs(g_vmax / vref - 1) < 1e-4);
    mlpv_plant_free(p);
}

/* With 30 modes the default method is BDF of order 2 (see sim.c): its defaults must still
 * give 4 digits against an independent integration, BDF to order 5 at rtol 1e-10. */
static void test_tolerance_many_modes(void **state)
{
    mlpv_plant *p = make_platoon(30);
    double wref, fref, w, f;
    long sref, steps;
    peaks(p, 1e-10, MLPV_SIM_BDF, &wref, &fref, &sref);
    double aref = g_amax;
    peaks(p, 0, MLPV_SIM_AUTO, &w, &f, &steps);
    print_message("30 modes: defaults: peak a err %.2e (BDF 2: 4 digits for w and W; a to ~1e-4, "
                  "see sim.c)\n", fabs(g_amax / aref - 1));
    assert_true(fabs(g_amax / aref - 1) < 3e-4);
    print_message("30 modes: defaults %ld steps, peak w err %.2e, peak dyn. force err %.2e "
                  "(reference %ld steps)\n", steps, fabs(w / wref - 1), fabs(f / fref - 1), sref);
    assert_true(fabs(w / wref - 1) < 1e-4 && fabs(f / fref - 1) < 1e-4);
    mlpv_plant_free(p);
}

/* The whole time history, not only the peaks, to the default tolerance's promise (issue
 * "perf", item 4): the paper's hard platoon (10 modes, Adams at rtol 1e-6 by default;
 * five vehicles enter at x = 0 and leave at x = L, their contact dampers feeling the
 * bridge's slope from the moment they enter) against a tight reference (BDF 5 at rtol
 * 1e-11, 16e3 steps; measured against rtol 1e-12, its rows are within 1.6e-10 of the peak
 * deflection and 5.8e-9 of the peak force), compared row by row at the 1 ms outputs.
 *
 * First fix: the step that landed on an entry time evaluated the right-hand side at the
 * stop with the contact already on the span, its dashpot driven by the slope during the
 * whole step before the entry (worst force row 1.94e-4 of the peak, right at an entry).
 * With the plant seen from inside each segment the worst row was 1.78e-6 of the peak force
 * (t = 2.422 s, mid-passage, no entry or exit near), RMS over all rows and contacts 1.87e-7: a global error of the
 * lightly damped bridge modes (mode 10's velocity through the dampers) and the contact
 * compressions, 10-100x the steps' local errors. Second fix: Adams' error weights tightened
 * for it (src/sim/sim_weights.c): worst row 3.71e-7, RMS 4.08e-8 (measured). The bounds: the
 * worst force row within rtol of the peak force and the RMS within rtol / 10: 2.7x and
 * 2.5x the values measured here, 1.45x the largest worst row measured at rtols from 5e-7
 * to 2e-6 around the default (it moves by 2x between neighbouring tolerances as the step
 * sequence changes); the code before the second fix fails both (1.78e-6 > 1e-6, 1.87e-7 >
 * 1e-7).
 *
 * Not asserted: "the worst row at most 3x the peak error". The peak error is the global
 * error at one instant, of an error that changes sign every few ms: at the five contacts'
 * peaks it was 1e-9 to 2.9e-7 of the peak force while each contact's worst row was 1.0e-6
 * to 1.8e-6; the ratio moves between 9x and 120x for rtols from 1e-5 to 1e-7 with no trend
 * (the test prints the errors at each contact's peak). */
static const double history_points[3] = {5, 10, 15};

static void simulate_history(const mlpv_plant *p, int tight, mlpv_sim_result *r)
{
    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    o.points = history_points, o.npoints = 3;
    if (tight) o.method = MLPV_SIM_BDF, o.max_order = 5, o.rtol = 1e-11;
    mlpv_error e;
    assert_int_equal(mlpv_simulate(p, &o, r, &e), 0);
}

static void test_history_to_the_tolerance(void **state)
{
    (void)state;
    mlpv_plant *p = make_platoon(10);
    mlpv_sim_result a, ref;
    simulate_history(p, 0, &a);
    simulate_history(p, 1, &ref);
    assert_int_equal(a.nt, ref.nt);
    int m = a.ncontacts;
    double wpk = 0, fpk = 0, wa = 0, fa = 0, ew = 0, ef = 0, t_ef = 0, ss = 0;
    for (int k = 0; k < a.nt; k++) {
        double w = a.w[(size_t)k * 3 + 1], wr = ref.w[(size_t)k * 3 + 1];
        wpk = fmax(wpk, fabs(wr)), wa = fmax(wa, fabs(w));
        ew = fmax(ew, fabs(w - wr));
        for (int j = 0; j < m; j++) {
            double f = a.W[(size_t)k * m + j] - p->d[j], fr = ref.W[(size_t)k * m + j] - p->d[j];
            fpk = fmax(fpk, fabs(fr)), fa = fmax(fa, fabs(f));
            ss += (f - fr) * (f - fr);
            if (fabs(f - fr) > ef) ef = fabs(f - fr), t_ef = a.t[k];
        }
    }
    double rms = sqrt(ss / ((double)a.nt * m));
    print_message("peaks: deflection %.2e, dynamic force %.2e off the reference; worst row: "
                  "deflection %.2e, force %.2e of the peak (at t = %.3f s); RMS force %.2e\n",
                  fabs(wa / wpk - 1), fabs(fa / fpk - 1), ew / wpk, ef / fpk, t_ef, rms / fpk);
    for (int j = 0; j < m; j++) { /* the error at each contact's own peak, and its worst */
        int kp = 0;
        double best = 0, worst = 0;
        for (int k = 0; k < a.nt; k++) {
            size_t at = (size_t)k * m + j;
            if (fabs(ref.W[at] - p->d[j]) > best) best = fabs(ref.W[at] - p->d[j]), kp = k;
            worst = fmax(worst, fabs(a.W[at] - ref.W[at]));
        }
        print_message("  contact %d: at its peak (t = %.3f s) %.2e, worst row %.2e of the peak\n",
                      j, a.t[kp], fabs(a.W[(size_t)kp * m + j] - ref.W[(size_t)kp * m + j]) / fpk,
                      worst / fpk);
    }
    assert_true(ew <= 1.5e-6 * wpk);
    assert_true(ef <= 1e-6 * fpk);
    assert_true(rms <= 1e-7 * fpk);
    mlpv_sim_result_clear(&a), mlpv_sim_result_clear(&ref);
    mlpv_plant_free(p);
}

static void run_method(const mlpv_plant *p, mlpv_sim_method method, int order, double rtol,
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
 * 1e-6: 6.6e-9, 1.3e-7, 4.5e-7, 3.9e-6 (2049 steps; CVODE's Adams 5: 2.8e-9, 3.3e-8,
 * 9.1e-8, 3.7e-7 in 6084 steps); 1e-7: 4.4e-10, 3.1e-8, 5.2e-8, 2.9e-7. The bounds at
 * 1e-6 are about 10x the measured values (a change of method, order or solver that loses
 * an order of magnitude fails), and every error must fall from 1e-5 to 1e-7. */
/* ARKODE's SDIRK 5-3-4 (MLPV_SIM_SDIRK, one exact Newton iteration per stage on this linear
 * plant) against CVODE's BDF 5 at rtol 1e-11, another method of another family. */
static void test_sdirk_against_bdf5(void **state)
{
    (void)state;
    mlpv_plant *p = make_platoon(10);
    mlpv_sim_result ref, a;
    run_method(p, MLPV_SIM_BDF, 5, 1e-11, 0, &ref);
    double e[3][4];
    const double rtols[3] = {1e-5, 1e-6, 1e-7};
    for (int i = 0; i < 3; i++) {
        run_method(p, MLPV_SIM_SDIRK, 0, rtols[i], 0, &a);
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

static void test_sdirk_bad_order(void **state)
{
    (void)state;
    mlpv_plant *p = make_platoon(2);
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
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_tolerance_convergence),
                                       cmocka_unit_test(test_tolerance_many_modes),
                                       cmocka_unit_test(test_history_to_the_tolerance),
                                       cmocka_unit_test(test_sdirk_against_bdf5),
                                       cmocka_unit_test(test_sdirk_bad_order)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
