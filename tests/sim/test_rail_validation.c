/* Rail validation (issue 15, item 4): trains on a simply supported span against results
 * computed here, independently of the library.
 *   (a) HSLM-A1 as moving forces: the deck ACCELERATION (rail checks govern by it) at
 *       midspan and quarter span against the second derivative of the exact damped modal
 *       superposition (tests/models/test_train.c checks the midspan deflection only);
 *   (b) a regular train of 20 equal axles at spacing D: the single-force residual
 *       vibration |cos(pi n0 L / v)| derived below, resonance at v = n0 D / i growing
 *       axle by axle, and its cancellation at v = n0 D when L = 1.5 D;
 *   (c) sprung axles as the suspension and contact stiffen: they converge to a rigid
 *       moving MASS, whose difference to the moving force scales with the mass ratio, so
 *       stiff sprung axles on a heavy deck converge to the moving-force result;
 *   (d) HSLM-A1 as "hslm": "A1" and as the same axles listed: identical simulations. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bad_scenario.h"
#include "hslm_a1.h"
#include "mlpv/scenario.h"
#include "mlpv/sim.h"

static const double G = 9.81;

/* A simply supported span: length, mass per length, first frequency, one damping ratio
 * for every mode, number of modes (frequencies n^2 f1, mass-normalised shapes). */
typedef struct {
    double L, mu, f1, zeta;
    int modes;
} span;

/* A train (forces if ax is NULL, else sprung axles) with its front axle at x0 at t = 0. */
static mlpv_plant *train_plant(const span *s, int n, const double *off, const double *load,
                               const mlpv_axle *ax, double x0, double speed)
{
    mlpv_error e;
    mlpv_continuum *c = NULL;
    double z = s->zeta;
    assert_int_equal(
        mlpv_continuum_simply_supported(s->L, s->mu, 0, s->f1, &z, 1, s->modes, &c, &e), 0);
    mlpv_vehicle *v = calloc(1, sizeof *v);
    assert_non_null(v);
    assert_int_equal(mlpv_vehicle_train(v, n, off, load, G, ax, &e), 0);
    assert_int_equal(mlpv_vehicle_set_motion(v, x0, speed, 0, &e), 0);
    mlpv_plant *p = NULL;
    assert_int_equal(mlpv_plant_create(c, v, 1, NULL, G, MLPV_CONTACT_BILATERAL, &p, &e), 0);
    return p;
}

static void run_with(const mlpv_plant *p, double duration, double step, int np, const double *pts,
                     double rtol, mlpv_sim_method method, mlpv_sim_result *r)
{
    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    o.method = method;
    o.points = pts, o.npoints = np;
    o.duration = duration, o.output_step = step, o.rtol = rtol;
    mlpv_error e;
    mlpv_status st = mlpv_simulate(p, &o, r, &e);
    if (st) print_error("simulate: %s\n", e.message);
    assert_int_equal(st, MLPV_OK);
    assert_int_equal(r->stats.method, method == MLPV_SIM_AUTO ? r->stats.method : method);
}

/* CVODE (Adams), whatever the plant: the integrator these tests validate; the exact modal
 * solution of moving forces (sim_modal.c, AUTO's choice for them) is checked against the
 * same closed form in (a). */
static void run(const mlpv_plant *p, double duration, double step, int np, const double *pts,
                double rtol, mlpv_sim_result *r)
{
    run_with(p, duration, step, np, pts, rtol, MLPV_SIM_ADAMS, r);
}

/* ---- the closed form -------------------------------------------------------------- */

/* Mode of circular frequency w and damping zeta under f sin(Omega tau) for 0 <= tau <= T
 * (one constant force crossing the span in T = L / v, Omega = n pi v / L, f = A P with
 * phi = A sin(n pi x / L)), from rest at tau = 0, free after T:
 *   forced: q = X sin + Y cos (the particular solution) + e^(-zeta w tau) (C1 cos + C2 sin)
 *           (wd tau) with q(0) = q'(0) = 0;
 *   free:   q = e^(-zeta w s) (q_T cos wd s + (q'_T + zeta w q_T) / wd sin wd s),
 *           q' = e^(-zeta w s) (q'_T cos wd s - (w^2 q_T + zeta w q'_T) / wd sin wd s);
 * and the acceleration from the equation of motion, q'' = f sin(Omega tau) [forced only]
 * - 2 zeta w q' - w^2 q, exact since q and q' are. */
static void modal_one(double w, double zeta, double Omega, double f, double T, double tau,
                      double *q, double *qd, double *qdd)
{
    *q = *qd = *qdd = 0;
    if (tau <= 0) return;
    double wd = w * sqrt(1 - zeta * zeta), a = w * w - Omega * Omega, b = 2 * zeta * w * Omega;
    double den = a * a + b * b, X = f * a / den, Y = -f * b / den;
    double C1 = -Y, C2 = (zeta * w * C1 - X * Omega) / wd;
    double tf = fmin(tau, T), ex = exp(-zeta * w * tf), cs = cos(wd * tf), sn = sin(wd * tf);
    double x = X * sin(Omega * tf) + Y * cos(Omega * tf) + ex * (C1 * cs + C2 * sn);
    double v = X * Omega * cos(Omega * tf) - Y * Omega * sin(Omega * tf) +
               ex * ((-zeta * w * C1 + wd * C2) * cs + (-zeta * w * C2 - wd * C1) * sn);
    if (tau <= T) {
        *q = x, *qd = v, *qdd = f * sin(Omega * tau) - 2 * zeta * w * v - w * w * x;
        return;
    }
    double s = tau - T, e2 = exp(-zeta * w * s), c2 = cos(wd * s), s2 = sin(wd * s);
    *q = e2 * (x * c2 + (v + zeta * w * x) / wd * s2);
    *qd = e2 * (v * c2 - (w * w * x + zeta * w * v) / wd * s2);
    *qdd = -2 * zeta * w * *qd - w * w * *q;
}

/* Deflection and acceleration at x and time t: the sum over modes and axles (axle k at
 * x0 + V t - off[k]) of the exact modal responses. */
static void closed_form(const span *s, int n, const double *off, const double *load, double x0,
                        double V, double x, double t, double *w, double *a)
{
    double A = sqrt(2 / (s->mu * s->L)), w1 = 2 * M_PI * s->f1;
    *w = *a = 0;
    for (int m = 1; m <= s->modes; m++) {
        double wm = w1 * m * m, ph = A * sin(m * M_PI * x / s->L), Om = m * M_PI * V / s->L;
        for (int k = 0; k < n; k++) {
            double q, qd, qdd;
            modal_one(wm, s->zeta, Om, A * load[k], s->L / V, t - (off[k] - x0) / V, &q, &qd, &qdd);
            *w += ph * q, *a += ph * qdd;
        }
    }
}

/* ---- (a) HSLM-A1: the deck acceleration against the closed form ------------------- */

/* HSLM-A1 at 300 km/h over a 20 m span (10 t/m, 5 Hz, 2 %), 4 modes (5, 20, 45, 80 Hz:
 * more than EN 1991-2's max(30 Hz, 1.5 n0, 3rd mode)), at L/4 (where the even modes 2 and
 * 4, zero at midspan, count) and L/2, 3000 samples over the crossing and 0.5 s of free
 * vibration. The same modes on both sides, so the difference is the integrator's alone.
 * The acceleration is w_n^2 q_n summed, so its relative error is larger than the
 * deflection's (at rtol 1e-8 1.5e-6 against 1.2e-7; both fall 50-100x at rtol 1e-10,
 * so they are integration error, not a model difference):
 *   rtol 1e-8: w within 1e-6 of its peak (measured 1.2e-7), a within 2e-5 (1.5e-6);
 *   defaults (documented: peaks right to 4 digits): a pointwise within 1e-3 of its peak
 *   (measured 2.3e-4), its peak within 5e-4 (1.0e-5), w within 1e-4 (7e-6). */
static void test_hslm_acceleration_closed_form(void **state)
{
    (void)state;
    const span s = {20, 1e4, 5, 0.02, 4};
    const double V = 300 / 3.6, X0 = 0;
    double off[MLPV_HSLM_MAX_AXLES], load[MLPV_HSLM_MAX_AXLES];
    int n = mlpv_hslm_a(1, off, load);
    mlpv_plant *p = train_plant(&s, n, off, load, NULL, X0, V);
    const double pts[2] = {s.L / 4, s.L / 2}, dur = (off[n - 1] + s.L) / V + 0.5;
    /* and the modal solution, AUTO's for moving forces: exact but for the input's
     * interpolation (sines here, a quintic's error per step ~(pi / 16)^6 / 6!), w and
     * a within 1e-11 of their peaks (measured 6.9e-14 and 1.6e-13: rounding) */
    const double rtol[3] = {1e-8, 0, 0}, tol_w[3] = {1e-6, 1e-4, 1e-11}, tol_a[3] = {2e-5, 1e-3, 1e-11};
    const mlpv_sim_method method[3] = {MLPV_SIM_ADAMS, MLPV_SIM_ADAMS, MLPV_SIM_AUTO};
    for (int j = 0; j < 3; j++) {
        mlpv_sim_result r;
        run_with(p, dur, dur / 3000, 2, pts, rtol[j], method[j], &r);
        if (j == 2) assert_int_equal(r.stats.method, MLPV_SIM_MODAL);
        for (int ip = 0; ip < 2; ip++) {
            double pw = 0, pa = 0, sa = 0, ew = 0, ea = 0;
            for (int i = 0; i < r.nt; i++) {
                double w, a, sw = r.w[2 * i + ip], sacc = r.a[2 * i + ip];
                closed_form(&s, n, off, load, X0, V, pts[ip], r.t[i], &w, &a);
                pw = fmax(pw, fabs(w)), pa = fmax(pa, fabs(a)), sa = fmax(sa, fabs(sacc));
                ew = fmax(ew, fabs(sw - w)), ea = fmax(ea, fabs(sacc - a));
            }
            print_message("%s rtol %-5g x = %4.1f m: peak w %.4g m, error %.2e of it; peak a %.5g "
                          "m/s^2, error %.2e of it, peak off by %.2e\n",
                          j == 2 ? "modal" : "adams", rtol[j], pts[ip], pw, ew / pw, pa, ea / pa,
                          fabs(sa - pa) / pa);
            assert_true(pa > 5); /* a train that matters: above the 3.5 m/s^2 limit */
            assert_true(ew <= tol_w[j] * pw);
            assert_true(ea <= tol_a[j] * pa);
            assert_true(fabs(sa - pa) <= 5e-4 * pa);
        }
        mlpv_sim_result_clear(&r);
    }
    mlpv_plant_free(p);
}

/* ---- (b) resonance and cancellation of a regular train ----------------------------- */

/* The derivation. One constant force P crosses a simply supported span of length L at
 * speed v; mode 1 (phi = A sin(pi x / L), A^2 = 2 / (mu L), w = 2 pi n0), undamped:
 *   q'' + w^2 q = f sin(Omega t), f = A P, Omega = pi v / L, 0 <= t <= T = L / v,
 *   q = f / (w^2 - Omega^2) (sin Omega t - (Omega / w) sin w t).
 * At the exit Omega T = pi, so
 *   q(T)  = -f Omega / (w (w^2 - Omega^2)) sin wT,
 *   q'(T) = -f Omega / (w^2 - Omega^2) (1 + cos wT),
 * and the free vibration left behind has the amplitude
 *   sqrt(q(T)^2 + (q'(T) / w)^2) = f Omega / (w |w^2 - Omega^2|) sqrt(2 + 2 cos wT)
 *                               = 2 f K / (w^2 |1 - K^2|) |cos(w T / 2)|,
 * K = Omega / w = v / (2 n0 L), w T / 2 = pi n0 L / v. At midspan, in acceleration (w^2 q
 * times phi(L/2) = A):
 *   a_res = 4 P / (mu L) K / |1 - K^2| |cos(pi n0 L / v)|.
 * (Mode n: Omega_n T = n pi, the same steps give |cos(w_n T / 2)| for odd n, |sin| for
 * even n.) So the residual vanishes when n0 L / v = (2 j + 1) / 2. A regular train of
 * axles D apart leaves one such residual per axle, each D / v later: at v = n0 D / i they
 * arrive every i periods and add up (resonance), and at the resonance speed
 * n0 L / v = i L / D, so the residual of each axle, hence the build-up, cancels for
 * L / D = (2 j + 1) / (2 i): L = 1.5 D at v = n0 D (i = 1, j = 1). At v = n0 D / 2 the same
 * span has n0 L / v = 3, |cos 3 pi| = 1: the residual is largest there. With frequencies
 * n^2 n0 every mode cancels at v = n0 D when L = 1.5 D (n^2 1.5 pi is an odd multiple of
 * pi / 2 for odd n, a multiple of 2 pi for even n).
 *
 * First the derivation against the simulation: one force, mode 1, no damping, 30 m span
 * (10 t/m, 4 Hz), 200 kN: the largest |a| at midspan over two periods after the force has
 * left against a_res, at v = 80 m/s (n0 L / v = 1.5: cancels), 40 (3: |cos| = 1), 60 (2)
 * and 70 m/s (1.714: 0.623). Within 1e-3 (rtol 1e-8; sampling 200 per period: peak
 * error < 1.3e-4; measured 9e-5 at most), and at 80 m/s below 1e-4 of the 40 m/s residual
 * (measured 3.1e-7). */
static void test_single_force_residual(void **state)
{
    (void)state;
    const span s = {30, 1e4, 4, 0, 1};
    const double P = 2e5, off = 0, mid = s.L / 2, speeds[4] = {80, 40, 60, 70};
    double res40 = 0, res80 = 0;
    for (int i = 0; i < 4; i++) {
        double v = speeds[i], K = v / (2 * s.f1 * s.L), T = s.L / v;
        double ref = 4 * P / (s.mu * s.L) * K / fabs(1 - K * K) * fabs(cos(M_PI * s.f1 * s.L / v));
        mlpv_plant *p = train_plant(&s, 1, &off, &P, NULL, 0, v);
        mlpv_sim_result r;
        run(p, T + 2 / s.f1, 1 / (200 * s.f1), 1, &mid, 1e-8, &r);
        double amp = 0;
        for (int k = 0; k < r.nt; k++)
            if (r.t[k] > T) amp = fmax(amp, fabs(r.a[k]));
        print_message("v %2.0f m/s: residual a %.6f m/s^2, 4P/(mu L) K/|1-K^2| |cos(pi n0 L/v)| "
                      "= %.6f\n",
                      v, amp, ref);
        if (v == 40) res40 = amp;
        if (v == 80) res80 = amp;
        else assert_true(fabs(amp - ref) <= 1e-3 * ref);
        mlpv_sim_result_clear(&r);
        mlpv_plant_free(p);
    }
    print_message("cancelling speed: %.2e of the largest residual\n", res80 / res40);
    assert_true(res80 <= 1e-4 * res40);
}

enum { NAX = 20 };

typedef struct {
    double peak, peak_cf, free; /* max |a| at midspan: all, the closed form's, after exit */
    double win[NAX];            /* max |a| while the front axle is in [k D, (k + 1) D) */
} train_run;

/* 20 axles of 200 kN at spacing D over span s at speed V: midspan acceleration sampled 64
 * times per period of mode 1 (peaks low by < 0.13 %), to 3 s after the last axle left. */
static train_run regular_train(const span *s, double D, double V)
{
    double off[NAX], load[NAX];
    for (int k = 0; k < NAX; k++) off[k] = k * D, load[k] = 2e5;
    mlpv_plant *p = train_plant(s, NAX, off, load, NULL, 0, V);
    double mid = s->L / 2, t_exit = (off[NAX - 1] + s->L) / V;
    mlpv_sim_result r;
    run(p, t_exit + 3, 1 / (64 * s->f1), 1, &mid, 0, &r);
    train_run out;
    memset(&out, 0, sizeof out);
    for (int i = 0; i < r.nt; i++) {
        double a = fabs(r.a[i]), w, acf;
        out.peak = fmax(out.peak, a);
        closed_form(s, NAX, off, load, 0, V, mid, r.t[i], &w, &acf);
        out.peak_cf = fmax(out.peak_cf, fabs(acf));
        int k = (int)floor(r.t[i] * V / D);
        if (k >= 0 && k < NAX) out.win[k] = fmax(out.win[k], a);
        if (r.t[i] > t_exit) out.free = fmax(out.free, a);
    }
    mlpv_sim_result_clear(&r);
    mlpv_plant_free(p);
    /* the same run as the closed form, to the defaults' accuracy (a's check) */
    assert_true(fabs(out.peak - out.peak_cf) <= 2e-3 * out.peak_cf);
    return out;
}

/* Resonance: D = 20 m, L = D (20 m span, 10 t/m, 4 Hz, 1 % damping, 3 modes), so
 * n0 L / v = 1 at v = n0 D = 80 m/s (288 km/h) and 2 at n0 D / 2: |cos| = 1 for both, the
 * largest residual. At either speed the acceleration must grow with every axle that
 * passes (the largest |a| while the front axle is in [k D, (k + 1) D), k = 0..19,
 * increasing; measured at v = n0 D 1.95, 4.63, ..., 30.0 m/s^2, at n0 D / 2 0.72 .. 8.15),
 * by 10x and 5x from the first axle to the last (measured 15.4x, 11.4x; with 1 %
 * damping 20 in-phase residuals sum to (1 - e^(-2 pi 0.01 i 20)) / (1 - e^(-2 pi 0.01 i))
 * of one: 11.7 for i = 1, 7.8 for i = 2), and the peak must stand 4x above speeds off the
 * resonance on either side (i = 1: 0.75 and 1.25 n0 D give 2.30 and 5.68 m/s^2 against
 * 30.0, 5.3x; i = 2: 0.4 and 0.6 n0 D give 0.64 and 1.61 against 8.15, 5.1x). */
static void test_regular_train_resonance(void **state)
{
    (void)state;
    const double D = 20;
    const span s = {D, 1e4, 4, 0.01, 3};
    const double vr = s.f1 * D;
    const double f_res[2] = {1.0, 0.5}, f_off[2][2] = {{0.75, 1.25}, {0.4, 0.6}},
                 growth[2] = {10, 5};
    for (int i = 0; i < 2; i++) {
        train_run r = regular_train(&s, D, f_res[i] * vr);
        print_message("v = n0 D / %d = %.0f m/s: peak a %.3f m/s^2 (closed form %.3f); axle by "
                      "axle %.3f %.3f %.3f .. %.3f\n",
                      i + 1, f_res[i] * vr, r.peak, r.peak_cf, r.win[0], r.win[1], r.win[2],
                      r.win[NAX - 1]);
        for (int k = 1; k < NAX; k++) {
            if (!(r.win[k] > r.win[k - 1]))
                print_error("i = %d: axle %d %.4f not above axle %d %.4f\n", i + 1, k + 1,
                            r.win[k], k, r.win[k - 1]);
            assert_true(r.win[k] > r.win[k - 1]);
        }
        assert_true(r.win[NAX - 1] >= growth[i] * r.win[0]);
        for (int j = 0; j < 2; j++) {
            train_run o = regular_train(&s, D, f_off[i][j] * vr);
            print_message("  off resonance, v = %.2f n0 D: peak a %.3f m/s^2 (%.1fx below)\n",
                          f_off[i][j], o.peak, r.peak / o.peak);
            assert_true(r.peak >= 4 * o.peak);
        }
    }
}

/* Cancellation: the same train over L = 1.5 D = 30 m (10 t/m, 4 Hz, 1 %, 3 modes). At
 * v = n0 D, K = D / (2 L) = 1/3 and cos(1.5 pi) = 0: no axle leaves a free vibration, so
 * nothing builds up; at v = n0 D / 2, K = 1/6, |cos 3 pi| = 1: one axle leaves
 * a_res = 4 P / (mu L) K / (1 - K^2) = 0.457 m/s^2 (test_single_force_residual) and 20 of
 * them, two periods apart, 7.8 times that with the damping (3.55; measured peak 3.33
 * m/s^2). What is left at n0 D is the forced response under the one or two axles on the
 * span, which no spacing cancels: 0.73 m/s^2 under the first axle alone, 0.97 the peak.
 *   a(n0 D) / a(n0 D / 2) < 0.35 (measured 0.290). The forced part sets the ratio, and
 *   the damping caps the build-up at n0 D / 2, so the ratio rises with the damping
 *   (measured 0.20 at 0.5 %, 0.48 at 2 %): a bound like 0.2 holds only for light damping.
 *   No build-up at n0 D: the largest |a| over the last ten axles stays below that over
 *   the first two (measured 0.557 against 0.967), where at n0 D / 2 it grows 10x (12.1x).
 * The cancellation itself is exact only without damping: with damping zeta each axle's
 * residual is of first order in zeta (the decay over the crossing, ~ zeta w T / 2, breaks
 * the symmetry that cancels it), and 20 of them add up in phase at v = n0 D. So, with
 * mode 1 alone, the free vibration left behind the train at n0 D, against that at
 * n0 D / 2: below 0.25 at 1 % (measured 0.163), below 0.02 at 0.1 % (0.011); and from
 * 1 % to 0.1 % it falls as zeta times the in-phase sum (11.7 terms' worth at 1 %, 18.9
 * at 0.1 %): 0.1 x 18.9 / 11.7 = 0.160 predicted, within [0.12, 0.22] (measured 0.172). */
static void test_cancellation(void **state)
{
    (void)state;
    const double D = 20;
    span s = {1.5 * D, 1e4, 4, 0.01, 3};
    const double vr = s.f1 * D;
    train_run c = regular_train(&s, D, vr), h = regular_train(&s, D, vr / 2);
    double last = 0, first = fmax(c.win[0], c.win[1]);
    for (int k = NAX / 2; k < NAX; k++) last = fmax(last, c.win[k]);
    print_message("L = 1.5 D, 3 modes, 1 %%: peak a at n0 D %.3f m/s^2, at n0 D / 2 %.3f: ratio "
                  "%.3f; at n0 D first two axles %.3f, last ten %.3f; at n0 D / 2 %.3f -> %.3f "
                  "(%.1fx)\n",
                  c.peak, h.peak, c.peak / h.peak, first, last, h.win[0], h.win[NAX - 1],
                  h.win[NAX - 1] / h.win[0]);
    assert_true(c.peak < 0.35 * h.peak);
    assert_true(last < first);
    assert_true(h.win[NAX - 1] >= 10 * h.win[0]);

    s.modes = 1;
    const double zeta[2] = {0.01, 0.001}, bound[2] = {0.25, 0.02};
    double left[2];
    for (int i = 0; i < 2; i++) {
        s.zeta = zeta[i];
        c = regular_train(&s, D, vr), h = regular_train(&s, D, vr / 2);
        left[i] = c.free;
        print_message("mode 1, %.1f %%: free vibration after the train at n0 D %.4f m/s^2, at "
                      "n0 D / 2 %.4f (%.3f)\n",
                      100 * zeta[i], c.free, h.free, c.free / h.free);
        assert_true(c.free < bound[i] * h.free);
    }
    print_message("from 1 %% to 0.1 %% damping the residual at n0 D falls to %.3f (first order "
                  "in zeta: 0.160)\n",
                  left[1] / left[0]);
    assert_true(left[1] / left[0] > 0.12 && left[1] / left[0] < 0.22);
}

/* ---- (c) sprung axles with a stiff suspension -------------------------------------- */

typedef struct {
    double dw, da; /* max |difference| over the run, w and a at midspan */
} diff;

static diff sim_diff(const mlpv_sim_result *x, const mlpv_sim_result *y)
{
    diff d = {0, 0};
    assert_int_equal(x->nt, y->nt);
    for (int i = 0; i < x->nt; i++)
        d.dw = fmax(d.dw, fabs(x->w[i] - y->w[i])), d.da = fmax(d.da, fabs(x->a[i] - y->a[i]));
    return d;
}

/* What "sprung axles with a very stiff suspension converge to the moving-force result"
 * can mean. As the suspension and the wheel-rail contact stiffen, a quarter car becomes
 * a rigid mass riding on the deck: a moving MASS, whose inertia loads the deck with
 * -M d2/dt2 w(vt, t) on top of its weight. That is not a moving force; it differs from
 * one by about the mass ratio M / (mu L / 2) times the dynamic amplification (the
 * contact force's relative variation is ~ the deck acceleration under the wheel over g,
 * and that acceleration is itself ~ P / (mu L)). So the claim holds in the double limit:
 * stiff (the vehicle's frequencies far above the highest mode kept, here 45 Hz) AND
 * light against the deck. The test shows both limits separately:
 *   stiffness: k = suspension = contact stiffness = 1e10, 1e11, 1e12 N/m (the body on the
 *     two springs in series at 91, 287, 909 Hz; 1e9, at 29 Hz, is not stiff against mode 3
 *     and does not converge), on the mu = 1e5 deck: each tenfold k must shrink the change
 *     of the result, of w to below 0.2 of the previous change (measured 0.092: the error of
 *     the rigid limit falls as (w_n / w_vehicle)^2 ~ 1/k), of a to below 0.4 (0.197; 0.23
 *     and 0.23 on the other two decks);
 *   mass ratio: the stiff limit's (k = 1e11: 4e-6 of the peak w from k = 1e12) difference
 *     to the moving force, with one axle of 170 kN
 *     (2 t unsprung, 15.3 t sprung) on a 20 m, 5 Hz, 2 % span of mu = 1e4, 1e5, 1e6 kg/m
 *     (EI follows from the frequency; mass ratio 0.17, 0.017, 0.0017): ten times the deck
 *     mass, a tenth of the difference, ratio within [9, 11] for w (measured 9.95), [8, 12]
 *     for a (9.8): first order in the mass ratio, as a perturbation must be;
 *   so on the heavy deck (mass ratio 0.0017) stiff sprung axles are the moving force to
 *     2e-3 of the peak deflection (measured 9.9e-4) and 1e-2 of the peak acceleration
 *     (3.9e-3). On the 1e4 kg/m deck they are not: the deflection differs by 9.4 % (more
 *     than 5 % required, so a moving-mass effect this size cannot go unnoticed).
 * One axle, because a train's later axles break the acceleration's convergence: each
 * enters a deck already sloped at its end (rotation theta from the axles ahead), so the
 * rigid wheel's vertical velocity jumps by v theta and the contact force rings at
 * ~ sqrt(k_contact m_axle) v theta, growing with k. (HSLM-like power car [0, 3, 14, 17],
 * same span, mu = 1e4: the acceleration's difference to the forces is 2.4, 6.9, 18.5 times
 * the peak for k = 1e10, 1e11, 1e12 while w converges; with a realistic axle, 1.5e9 N/m
 * contact, 1.2e6 N/m suspension, the fourth axle's force jumps by 23 % of its load on
 * entering, theta = 4.5e-4 rad as the statics give.) */
static void test_sprung_stiff_limit(void **state)
{
    (void)state;
    const double off = 0, load = 1.7e5, V = 50;
    const double mus[3] = {1e4, 1e5, 1e6}, ks[3] = {1e10, 1e11, 1e12};
    double lw[3], la[3]; /* the stiff limit (k = 1e11) against the force, over the peaks */
    for (int im = 0; im < 3; im++) {
        const span s = {20, mus[im], 5, 0.02, 3};
        const double mid = s.L / 2, dur = s.L / V + 0.5;
        mlpv_plant *p = train_plant(&s, 1, &off, &load, NULL, 0, V);
        mlpv_sim_result f, r[3];
        run(p, dur, 1e-3, 1, &mid, 0, &f);
        mlpv_plant_free(p);
        double pw = 0, pa = 0;
        for (int i = 0; i < f.nt; i++) pw = fmax(pw, fabs(f.w[i])), pa = fmax(pa, fabs(f.a[i]));
        /* the whole sequence on the middle deck, the limit alone on the others */
        int j0 = im == 1 ? 0 : 1, j1 = im == 1 ? 2 : 1;
        for (int j = j0; j <= j1; j++) {
            const mlpv_axle ax = {2000, ks[j], 3e4, ks[j], 0};
            p = train_plant(&s, 1, &off, &load, &ax, 0, V);
            run(p, dur, 1e-3, 1, &mid, 0, &r[j]);
            mlpv_plant_free(p);
            diff d = sim_diff(&r[j], &f);
            print_message("mu %.0e kg/m, k %.0e N/m: to the moving force w %.3e, a %.3e of the "
                          "peak (%ld steps)\n",
                          mus[im], ks[j], d.dw / pw, d.da / pa, r[j].stats.steps);
            if (j == 1) lw[im] = d.dw / pw, la[im] = d.da / pa;
        }
        if (im == 1) {
            diff d1 = sim_diff(&r[1], &r[0]), d2 = sim_diff(&r[2], &r[1]);
            print_message("  change per tenfold k: w %.3e then %.3e (%.3f), a %.3e then %.3e "
                          "(%.3f)\n",
                          d1.dw / pw, d2.dw / pw, d2.dw / d1.dw, d1.da / pa, d2.da / pa,
                          d2.da / d1.da);
            assert_true(d2.dw < 0.2 * d1.dw);
            assert_true(d2.da < 0.4 * d1.da);
        }
        for (int j = j0; j <= j1; j++) mlpv_sim_result_clear(&r[j]);
        mlpv_sim_result_clear(&f);
    }
    double rw = lw[1] / lw[2], ra = la[1] / la[2];
    print_message("stiff limit against the force, deck 1e5 over 1e6 kg/m: w %.2f, a %.2f (10 "
                  "for first order in the mass ratio)\n",
                  rw, ra);
    assert_true(rw > 9 && rw < 11);
    assert_true(ra > 8 && ra < 12);
    assert_true(lw[2] < 2e-3 && la[2] < 1e-2);
    assert_true(lw[0] > 0.05);
}

/* ---- (d) an axle list equals the built-in train ------------------------------------ */

/* HSLM-A1 as "hslm": "A1" and as "axles": the 50 axles listed, through the scenario
 * parser, as moving forces over the whole crossing (20 m, 5 Hz, 4 modes, 300 km/h) and as
 * sprung axles over the first 0.08 s (two axles on the span, the second entering a
 * deflected deck; 200 states cost ~7 ms a step under the sanitizers, docs/rail.md "Cost
 * of a train in the plant"): the simulations must be the same bit for bit (times, w, v,
 * a at two points, contact forces and positions, contact flags, the state, the step and
 * right-hand-side counts) when the list is mlpv_hslm_a's offsets printed to 17 digits.
 * The list typed from the drawing (the table in docs/rail.md, the decimal numbers as an
 * engineer would enter them) could differ from the library's sums in the last bit of an
 * offset (today none does, and the results are identical too); as forces it must give
 * the same results to 1e-12 of the peaks. */
static char *scenario_text(const char *train, int sprung)
{
    static const char *axm = ", \"representation\": \"sprung_axles\", \"axle_model\": "
                             "{\"axle_mass\": 2000, \"suspension_stiffness\": 1.2e6, "
                             "\"suspension_damping\": 3e4, \"tyre_stiffness\": 1.5e9}";
    size_t n = strlen(train) + 1024;
    char *t = malloc(n);
    assert_non_null(t);
    snprintf(t, n,
             "{\"bridge\": {\"length\": 20, \"mass_per_length\": 1e4, \"first_frequency\": 5, "
             "\"damping_ratio\": 0.02, \"modes\": 4},\n"
             " \"vehicles\": [{\"model\": \"train\", \"position\": 0, "
             "\"speed\": 83.333333333333333, %s%s}]}\n",
             train, sprung ? axm : "");
    return t;
}

static char *axle_list(int n, const double *off, const double *load)
{
    size_t cap = (size_t)n * 64 + 32, len = 0;
    char *t = malloc(cap);
    assert_non_null(t);
    len += (size_t)snprintf(t + len, cap - len, "\"axles\": [");
    for (int k = 0; k < n; k++)
        len += (size_t)snprintf(t + len, cap - len, "%s[%.17g, %.17g]", k ? ", " : "", off[k],
                                load[k]);
    snprintf(t + len, cap - len, "]");
    return t;
}

static void simulate_scenario(const char *train, int sprung, mlpv_sim_result *r)
{
    char *text = scenario_text(train, sprung);
    mlpv_scenario *s = expect_scenario(text);
    free(text);
    const double pts[2] = {5, 10};
    double dur = sprung ? 0.08 : mlpv_sim_default_duration(s->plant);
    run(s->plant, dur, 2e-3, 2, pts, 0, r);
    mlpv_scenario_free(s);
}

#define SAME(f, cnt) (memcmp(a->f, b->f, (size_t)(cnt) * sizeof *a->f) == 0)
static int identical(const mlpv_sim_result *a, const mlpv_sim_result *b)
{
    if (a->nt != b->nt || a->nx != b->nx || a->ncontacts != b->ncontacts ||
        a->stats.steps != b->stats.steps || a->stats.rhs_evals != b->stats.rhs_evals)
        return 0;
    size_t nt = (size_t)a->nt, np = (size_t)a->npoints, m = (size_t)a->ncontacts;
    return SAME(t, nt) && SAME(w, nt * np) && SAME(v, nt * np) && SAME(a, nt * np) &&
           SAME(W, nt * m) && SAME(zeta, nt * m) && SAME(contact, nt * m) &&
           SAME(x, nt * (size_t)a->nx);
}

static double rel_diff(const double *x, const double *y, size_t n)
{
    double d = 0, pk = 0;
    for (size_t i = 0; i < n; i++) d = fmax(d, fabs(x[i] - y[i])), pk = fmax(pk, fabs(x[i]));
    return d / pk;
}


static void test_axle_list_equals_hslm(void **state)
{
    (void)state;
    double off[MLPV_HSLM_MAX_AXLES], load[MLPV_HSLM_MAX_AXLES], l170[50];
    int n = mlpv_hslm_a(1, off, load);
    assert_int_equal(n, 50);
    for (int k = 0; k < 50; k++) l170[k] = 170e3;
    char *lib = axle_list(n, off, load), *drawn = axle_list(50, TEST_HSLM_A1, l170);
    int bits = 0;
    for (int k = 0; k < 50; k++) bits += off[k] != TEST_HSLM_A1[k];
    print_message("A1: %d of 50 offsets differ in their last bits from the drawing's decimals\n",
                  bits);
    for (int sprung = 0; sprung < 2; sprung++) {
        mlpv_sim_result h, l;
        simulate_scenario("\"hslm\": \"A1\"", sprung, &h);
        simulate_scenario(lib, sprung, &l);
        int same = identical(&h, &l);
        print_message("%s: \"hslm\" and its axle list %s (%d samples, %ld steps)\n",
                      sprung ? "sprung axles, 0.08 s" : "forces, the crossing",
                      same ? "bit for bit the same" : "DIFFER", h.nt, h.stats.steps);
        assert_true(same);
        if (!sprung) {
            mlpv_sim_result d;
            simulate_scenario(drawn, 0, &d);
            assert_int_equal(d.nt, h.nt);
            size_t nt = (size_t)h.nt;
            double ew = rel_diff(h.w, d.w, nt * 2), ea = rel_diff(h.a, d.a, nt * 2);
            double eW = rel_diff(h.W, d.W, nt * 50);
            print_message("  the drawn list: %s, w %.1e, a %.1e, W %.1e of the peaks\n",
                          identical(&h, &d) ? "identical" : "differs", ew, ea, eW);
            assert_true(ew <= 1e-12 && ea <= 1e-12 && eW <= 1e-12);
            mlpv_sim_result_clear(&d);
        }
        mlpv_sim_result_clear(&h), mlpv_sim_result_clear(&l);
    }
    free(lib), free(drawn);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hslm_acceleration_closed_form),
        cmocka_unit_test(test_single_force_residual),
        cmocka_unit_test(test_regular_train_resonance),
        cmocka_unit_test(test_cancellation),
        cmocka_unit_test(test_sprung_stiff_limit),
        cmocka_unit_test(test_axle_list_equals_hslm),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
