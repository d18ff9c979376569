/* Validation against closed-form moving-load results nobody here computed:
 * Frýba's moving constant force (DAF at four speed parameters), the modal convergence
 * rate of a point load, and the static influence line traced by a crawling vehicle. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <stdlib.h>

#include "fryba.h"
#include "mlpv/sim.h"

static const double L = 20, MU = 1e4, F1 = 2, MASS = 1e4, G = 9.81;

/* One vehicle (force or sprung mass) on the paper's 20 m span. */
static mlpv_plant *make_plant(int modes, double damping, int sprung, double speed)
{
    mlpv_error e;
    mlpv_continuum *c = NULL;
    assert_int_equal(mlpv_continuum_simply_supported(L, MU, 0, F1, &damping, 1, modes, &c, &e), 0);
    mlpv_vehicle *v = calloc(1, sizeof *v);
    assert_non_null(v);
    if (sprung) assert_int_equal(mlpv_vehicle_sprung_mass_freq(v, MASS, 15.0, 0.1, &e), 0);
    else assert_int_equal(mlpv_vehicle_force(v, MASS, &e), 0);
    assert_int_equal(mlpv_vehicle_set_motion(v, 0, speed, 0, &e), 0);
    mlpv_plant *p = NULL;
    assert_int_equal(mlpv_plant_create(c, v, 1, NULL, G, MLPV_CONTACT_BILATERAL, &p, &e), 0);
    return p;
}

static double w1(void)
{
    return 2 * M_PI * F1;
}

static double EI(void)
{
    return w1() * w1() * MU * pow(L / M_PI, 4);
}

/* Peak midspan deflection of a moving force with speed parameter alpha = v pi / (L w1),
 * simulated over 1.5 crossing times; optionally the reference peak on the same samples,
 * and the deflection when the force is at midspan (sample 20000 / 3). */
static double sim_peak_mid(double alpha, int modes, double rtol, int ref_terms, double *ref_peak,
                           double *at_mid)
{
    double v = alpha * L * w1() / M_PI;
    mlpv_plant *p = make_plant(modes, 0.0, 0, v);
    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    double mid = L / 2;
    o.points = &mid;
    o.npoints = 1;
    o.duration = 1.5 * L / v;
    o.output_step = o.duration / 20000;
    o.rtol = rtol;
    mlpv_sim_result r;
    mlpv_error e;
    assert_int_equal(mlpv_simulate(p, &o, &r, &e), 0);
    double peak = 0, ref = 0;
    for (int i = 0; i < r.nt; i++) {
        peak = fmax(peak, r.w[i]);
        if (ref_terms > 0)
            ref = fmax(ref, fryba_deflection(L, MU, w1(), MASS * G, v, mid, r.t[i], ref_terms));
    }
    if (ref_peak) *ref_peak = ref;
    if (at_mid) {
        int i = 0;
        while (i + 1 < r.nt && r.zeta[i + 1] <= L / 2) i++;
        *at_mid = r.w[i] + (r.w[i + 1] - r.w[i]) * (L / 2 - r.zeta[i]) / (r.zeta[i + 1] - r.zeta[i]);
    }
    mlpv_sim_result_clear(&r);
    mlpv_plant_free(p);
    return peak;
}

static double sim_peak(double alpha, int modes, double rtol, int ref_terms, double *ref_peak)
{
    return sim_peak_mid(alpha, modes, rtol, ref_terms, ref_peak, NULL);
}

/* DAF to 0.2 % against the converged series (400 terms: tail < 1e-9 of the static value).
 * With 10 modes the truncation error of the midspan deflection is below 1.3e-4 of the
 * static value (tail of 96/pi^4 sum 1/n^4 over odd n > 10), so 0.2 % is met with margin;
 * the integration alone is checked tighter, against the 10-term series: 2e-5 (rtol 1e-6). */
static void test_fryba_daf(void **state)
{
    const double alphas[] = {0.1, 0.25, 0.5, 0.8};
    double w0 = MASS * G * L * L * L / (48 * EI());
    for (int i = 0; i < 4; i++) {
        double ref400, ref10;
        double peak = sim_peak(alphas[i], 10, 1e-6, 400, &ref400);
        sim_peak(alphas[i], 10, 1e-6, 10, &ref10);
        double daf = peak / w0, daf_ref = ref400 / w0;
        print_message("alpha %.2f: DAF %.6f, Fryba %.6f, rel %.2e; vs 10-term series %.2e\n",
                      alphas[i], daf, daf_ref, daf / daf_ref - 1, peak / ref10 - 1);
        assert_true(fabs(daf / daf_ref - 1) < 2e-3);
        assert_true(fabs(peak / ref10 - 1) < 2e-5);
    }
}

/* A point load's modal coefficients fall like n^-4, so the midspan deflection under the
 * load with N modes misses the tail 2P/(mu L w1^2) sum_{odd n > N} n^-4 ~ N^-3 / 6.
 * Measured at the instant the force passes midspan (alpha = 0.1; linear interpolation
 * between samples 9e-4 s apart, error < 1e-8 relative) against the 400-term series:
 * each error must equal that tail to 1 % (measured 0.05 %; the dynamic part of the high modes is smaller
 * by alpha^2 / n^4), and the log-log slope over N = 3..17 must match the tail's own
 * (-2.55, pre-asymptotic; -3 as N grows) to 0.05. The peak (which occurs off midspan,
 * where odd-mode tails partly cancel) is only required to improve monotonically. */
static void test_modal_convergence_rate(void **state)
{
    const int Ns[] = {3, 5, 9, 17};
    double v = 0.1 * L * w1() / M_PI, T = L / v;
    double ref = fryba_deflection(L, MU, w1(), MASS * G, v, L / 2, T / 2, 400), ref_peak;
    sim_peak(0.1, 3, 1e-9, 400, &ref_peak);
    double sx = 0, sy = 0, sxx = 0, sxy = 0, ty = 0, txy = 0, err[4], perr[4];
    for (int i = 0; i < 4; i++) {
        double mid, tail = 0;
        double peak = sim_peak_mid(0.1, Ns[i], 1e-9, 0, NULL, &mid);
        for (int n = Ns[i] + 2; n < 100000; n += 2) tail += pow(n, -4.0);
        tail *= 2 * MASS * G / (MU * L * w1() * w1()) / ref;
        err[i] = (ref - mid) / ref;
        perr[i] = fabs(peak - ref_peak) / ref_peak;
        double lx = log(Ns[i]), ly = log(err[i]), lt = log(tail);
        sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly, ty += lt, txy += lx * lt;
        print_message("N %2d: error under the load %.4e (tail predicts %.4e), of the peak %.3e\n",
                      Ns[i], err[i], tail, perr[i]);
        assert_true(fabs(err[i] / tail - 1) < 0.01);
    }
    double slope = (4 * sxy - sx * sy) / (4 * sxx - sx * sx);
    double tslope = (4 * txy - sx * ty) / (4 * sxx - sx * sx);
    print_message("convergence slope %.3f, of the tail %.3f\n", slope, tslope);
    assert_true(fabs(slope - tslope) < 0.05);
    for (int i = 1; i < 4; i++) assert_true(err[i] < err[i - 1] && perr[i] < perr[i - 1]);
}

/* A sprung mass crawling at 0.1 m/s traces the static influence line of the midspan
 * deflection, P a (3 L^2 - 4 a^2) / (48 EI). Dynamic effects scale with the speed
 * parameter squared (~1e-6 here) and 20 modes truncate the static deflection by < 2e-5,
 * so 0.1 % of the peak static deflection is a strict but safe bound. */
static void test_crawling_influence_line(void **state)
{
    mlpv_plant *p = make_plant(20, 0.05, 1, 0.1);
    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    double mid = L / 2;
    o.points = &mid;
    o.npoints = 1;
    o.duration = L / 0.1;
    o.output_step = 0.5;
    mlpv_sim_result r;
    mlpv_error e;
    assert_int_equal(mlpv_simulate(p, &o, &r, &e), 0);
    double w0 = static_midspan(L, EI(), MASS * G, L / 2), worst = 0;
    for (int i = 0; i < r.nt; i++) {
        double a = r.zeta[i];
        double ref = static_midspan(L, EI(), MASS * G, a);
        worst = fmax(worst, fabs(r.w[i] - ref) / w0);
    }
    print_message("crawl: worst deviation from the influence line %.2e of the peak; %ld steps\n",
                  worst, r.stats.steps);
    assert_true(worst < 1e-3);
    mlpv_sim_result_clear(&r);
    mlpv_plant_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fryba_daf),
        cmocka_unit_test(test_modal_convergence_rate),
        cmocka_unit_test(test_crawling_influence_line),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
