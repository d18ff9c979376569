/* Vehicles with nonlinear elements in the plant and the simulation: laws that are really
 * linear reproduce the linear model, the Jacobian and the structured solver are right
 * where the laws bend, a bilinear damper's energy balance closes, a bump stop engages at
 * its gap, and the paper's platoon on a piecewise-linear spring equals the linear run. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mlpv/element.h"
#include "mlpv/sim.h"
#include "plant_impl.h"
#include "sim_linsol.h"

static const double MB = 400, MA = 60, KS = 4e5, CS = 2e3, KT = 2e6, G = 9.81;

/* laws: suspension stiffness, damping, tyre stiffness, damping (copied). Pothole `depth`
 * at `at` (cosine, 1 m); the paper's 20 m span, 2 Hz, 4 modes. */
static mlpv_plant *qc_plant(const mlpv_law laws[4], double depth, double at, int unilateral)
{
    mlpv_error e;
    mlpv_continuum *c = NULL;
    double z = 0.05;
    assert_int_equal(mlpv_continuum_simply_supported(20, 1e4, 0, 2, &z, 1, 4, &c, &e), 0);
    mlpv_vehicle *v = calloc(1, sizeof *v);
    assert_non_null(v);
    assert_int_equal(mlpv_vehicle_quarter_car_laws(v, MB, MA, laws, G, &e), 0);
    assert_int_equal(mlpv_vehicle_set_motion(v, -25, 20, 0, &e), 0);
    mlpv_road *r = NULL;
    assert_int_equal(mlpv_road_create(0.24, &r, &e), 0);
    if (depth != 0)
        assert_int_equal(mlpv_road_add_bump(r, at, 1.0, depth, -1, MLPV_SHAPE_COSINE, &e), 0);
    mlpv_plant *p = NULL;
    assert_int_equal(
        mlpv_plant_create(c, v, 1, r, G,
                          unilateral ? MLPV_CONTACT_UNILATERAL : MLPV_CONTACT_BILATERAL, &p, &e),
        0);
    return p;
}

static void linear_laws(mlpv_law laws[4])
{
    mlpv_law_linear(&laws[0], KS), mlpv_law_linear(&laws[1], CS);
    mlpv_law_linear(&laws[2], KT), mlpv_law_linear(&laws[3], 0);
}

static void run(const mlpv_plant *p, double rtol, mlpv_sim_result *r)
{
    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    o.duration = 2.0;
    o.rtol = rtol;
    double pts[1] = {10};
    o.points = pts, o.npoints = 1;
    mlpv_error e;
    assert_int_equal(mlpv_simulate(p, &o, r, &e), 0);
}

/* Largest difference of two runs' midspan deflections and contact forces, relative to
 * the larger run's peak of each. */
static double run_difference(const mlpv_sim_result *a, const mlpv_sim_result *b)
{
    assert_int_equal(a->nt, b->nt);
    double wmax = 0, Wmax = 0, dw = 0, dW = 0;
    for (int i = 0; i < a->nt; i++) {
        wmax = fmax(wmax, fabs(a->w[i])), Wmax = fmax(Wmax, fabs(a->W[i]));
        dw = fmax(dw, fabs(a->w[i] - b->w[i])), dW = fmax(dW, fabs(a->W[i] - b->W[i]));
    }
    return fmax(dw / wmax, dW / Wmax);
}

/* Largest difference of the contact forces and state derivatives of two plants at the
 * states of run r (every 7th row), relative to the largest of each. */
static double rhs_difference(const mlpv_plant *p0, const mlpv_plant *p1, const mlpv_sim_result *r)
{
    mlpv_plant_work *w0 = NULL, *w1 = NULL;
    mlpv_error e;
    assert_int_equal(mlpv_plant_work_create(p0, &w0, &e), 0);
    assert_int_equal(mlpv_plant_work_create(p1, &w1, &e), 0);
    int n = p0->nx, m = p0->ncontacts;
    double *f0 = calloc((size_t)n, sizeof *f0), *f1 = calloc((size_t)n, sizeof *f1);
    double *W0 = calloc((size_t)m, sizeof *W0), *W1 = calloc((size_t)m, sizeof *W1);
    double dW = 0, sW = 0, df = 0, sf = 0;
    for (int i = 0; i < r->nt; i += 7) {
        const double *x = r->x + (size_t)i * n;
        mlpv_plant_rhs(p0, w0, r->t[i], x, NULL, f0, W0);
        mlpv_plant_rhs(p1, w1, r->t[i], x, NULL, f1, W1);
        for (int j = 0; j < m; j++)
            dW = fmax(dW, fabs(W0[j] - W1[j])), sW = fmax(sW, fabs(W0[j]));
        for (int k = 0; k < n; k++)
            df = fmax(df, fabs(f0[k] - f1[k])), sf = fmax(sf, fabs(f0[k]));
    }
    free(f0), free(f1), free(W0), free(W1);
    mlpv_plant_work_free(w0), mlpv_plant_work_free(w1);
    return fmax(dW / sW, df / sf);
}

static double mat_difference(const mlpv_mat *A, const mlpv_mat *B)
{
    double d = 0, s = 0;
    for (int j = 0; j < A->cols; j++)
        for (int i = 0; i < A->rows; i++) {
            d = fmax(d, fabs(MLPV_AT(A, i, j) - MLPV_AT(B, i, j)));
            s = fmax(s, fabs(MLPV_AT(A, i, j)));
        }
    return d / s;
}

/* Straight-line tables (a PCHIP spring through k x, a damper table through c v) and a
 * bilinear damper with equal rates are the linear model: the frozen matrices agree to
 * 1e-13 relative (the tangent k0 from the table is k to rounding), and so do the
 * right-hand sides and contact forces at every state of a run over a pothole, to 1e-12
 * relative (the corrections are rounding-sized, ~1e-16 of the forces). The runs
 * themselves agree only to the integrator's tolerance: a rounding-sized change moves
 * the Newton iterates within their convergence test and can flip a step-size decision
 * (measured: 5e-13..9e-13 at rtol 1e-6..1e-8 with identical steps; 4e-10 at rtol 1e-9
 * after the step sequences part by 7 steps), so the runs (rtol 1e-8) are asserted to
 * 10 rtol = 1e-7, the size of a parted step sequence's difference. */
static void test_straight_laws_are_linear(void **state)
{
    mlpv_law lin[4], nl[4];
    linear_laws(lin);
    mlpv_error e;
    double xs[4] = {-0.05, 0.0, 0.01, 0.1}, fs[4], xd[3] = {-2, 0, 2}, fd[3];
    for (int i = 0; i < 4; i++)
        fs[i] = KS * xs[i];
    for (int i = 0; i < 3; i++)
        fd[i] = CS * xd[i];
    assert_int_equal(mlpv_law_piecewise(&nl[0], 4, xs, fs, 0, 1, &e), 0);
    assert_int_equal(mlpv_law_piecewise(&nl[1], 3, xd, fd, 0, 0, &e), 0);
    mlpv_law_linear(&nl[2], KT);
    assert_int_equal(mlpv_law_bilinear(&nl[3], 0, 0, &e), 0);
    mlpv_plant *pl = qc_plant(lin, 0.03, 5, 0), *pn = qc_plant(nl, 0.03, 5, 0);
    assert_int_equal(pl->veh[0].nelem, 0);
    assert_int_equal(pn->veh[0].nelem, 2);
    double zeta = 7, zd = 20;
    mlpv_mat Al, An, Bl, Bn;
    assert_int_equal(mlpv_plant_frozen(pl, &zeta, &zd, &Al, NULL, &Bl, &e), 0);
    assert_int_equal(mlpv_plant_frozen(pn, &zeta, &zd, &An, NULL, &Bn, &e), 0);
    double dA = mat_difference(&Al, &An), dB = mat_difference(&Bl, &Bn);
    assert_string_equal(mlpv_plant_linearization(pn), "static_equilibrium");
    /* linearised anywhere along a straight line: the same matrices */
    pn->veh[0].elem[0].lin_set = 1, pn->veh[0].elem[0].lin_delta = 0.02;
    pn->veh[0].elem[0].lin_rate = 0.3;
    mlpv_mat A2;
    assert_int_equal(mlpv_plant_frozen(pn, &zeta, &zd, &A2, NULL, NULL, &e), 0);
    assert_string_equal(mlpv_plant_linearization(pn), "linearize_at");
    double dA2 = mat_difference(&Al, &A2);
    pn->veh[0].elem[0].lin_set = 0;
    mlpv_sim_result rl, rn;
    run(pl, 1e-8, &rl);
    run(pn, 1e-8, &rn);
    double dr = run_difference(&rl, &rn), df = rhs_difference(pl, pn, &rl);
    print_message("straight laws: frozen A %.1e, Br %.1e, at (0.02, 0.3) %.1e; right-hand sides "
                  "%.1e; runs %.1e (%ld vs %ld steps)\n",
                  dA, dB, dA2, df, dr, rl.stats.steps, rn.stats.steps);
    assert_true(dA < 1e-13 && dB < 1e-13 && dA2 < 1e-13);
    assert_true(df < 1e-12);
    assert_true(dr < 1e-7);
    mlpv_sim_result_clear(&rl), mlpv_sim_result_clear(&rn);
    mlpv_mat_clear(&Al), mlpv_mat_clear(&An), mlpv_mat_clear(&Bl), mlpv_mat_clear(&Bn);
    mlpv_mat_clear(&A2);
    mlpv_plant_free(pl), mlpv_plant_free(pn);
    for (int i = 0; i < 2; i++)
        mlpv_law_clear(&nl[i]);
}

/* A bilinear damper with bump = rebound is the linear damper exactly: its correction
 * c v - c v is 0 in floating point, so the runs are bitwise equal. */
static void test_bilinear_equal_rates(void **state)
{
    mlpv_law lin[4], nl[4];
    linear_laws(lin), linear_laws(nl);
    mlpv_error e;
    assert_int_equal(mlpv_law_bilinear(&nl[1], CS, CS, &e), 0);
    mlpv_plant *pl = qc_plant(lin, 0.03, 5, 0), *pn = qc_plant(nl, 0.03, 5, 0);
    mlpv_sim_result rl, rn;
    run(pl, 0, &rl);
    run(pn, 0, &rn);
    double dr = run_difference(&rl, &rn);
    print_message("bilinear, equal rates: runs differ by %.1e\n", dr);
    assert_true(dr == 0);
    mlpv_sim_result_clear(&rl), mlpv_sim_result_clear(&rn);
    mlpv_plant_free(pl), mlpv_plant_free(pn);
}

/* A quarter car whose laws all bend, at a state where they are off their tangents. */
static mlpv_plant *bent_plant(void)
{
    mlpv_law nl[4];
    mlpv_error e;
    double xs[4] = {0, 0.005, 0.015, 0.04}, fs[4] = {0, 1.5e3, 6e3, 2.5e4};
    assert_int_equal(mlpv_law_piecewise(&nl[0], 4, xs, fs, 0, 1, &e), 0);
    assert_int_equal(mlpv_law_bilinear(&nl[1], 1e3, 3e3, &e), 0);
    assert_int_equal(mlpv_law_bump_stop(&nl[2], KT, 0.002, 5 * KT, &e), 0);
    assert_int_equal(mlpv_law_coulomb(&nl[3], 200, 0.05, &e), 0);
    mlpv_plant *p = qc_plant(nl, 0.03, 5, 1);
    mlpv_law_clear(&nl[0]);
    return p;
}

/* The Jacobian at a bent state against central differences of the right-hand side (step
 * 1e-6 (1 + |x|): the laws are smooth away from their kinks, which the state avoids;
 * truncation ~h^2 f''' and round-off ~eps f / h stay below 1e-5 of each column, or of
 * 1e-6 of the largest entry for a column that is zero but for rounding: in flight the
 * tyre's force cancels between two terms), in contact and in flight; and the structured
 * solver against a dense solve of (I - gamma J) x = b at that state, to 1e-9 relative
 * (Woodbury's rounding on a system of condition ~1e4). */
static void test_jacobian_and_solver_at_state(void **state)
{
    mlpv_plant *p = bent_plant();
    mlpv_plant_work *w = NULL;
    mlpv_error e;
    assert_int_equal(mlpv_plant_work_create(p, &w, &e), 0);
    int n = p->nx, ns = p->ns;
    double *x = calloc((size_t)n, sizeof *x), *f1 = calloc((size_t)n, sizeof *x);
    double *f2 = calloc((size_t)n, sizeof *x), *J = calloc((size_t)n * n, sizeof *x);
    for (int i = 0; i < ns; i++)
        x[i] = 1e-4 * sin(1.0 + i);
    x[ns + 0] = 0.003, x[ns + 1] = 0.011, x[ns + 2] = 0.2,
           x[ns + 3] = -0.1; /* e_t, e_s, v_b, v_a */
    int flags[2][1] = {{1}, {0}};
    double t = 0.31;
    for (int f = 0; f < 2; f++) {
        mlpv__plant_jacobian_at(p, w, t, x, flags[f], J, n);
        double worst = 0, jmax = 0;
        for (size_t i = 0; i < (size_t)n * n; i++)
            jmax = fmax(jmax, fabs(J[i]));
        for (int k = 0; k < n; k++) {
            double h = 1e-6 * (1 + fabs(x[k])), xk = x[k], colmax = 0;
            x[k] = xk + h;
            mlpv_plant_rhs(p, w, t, x, flags[f], f1, NULL);
            x[k] = xk - h;
            mlpv_plant_rhs(p, w, t, x, flags[f], f2, NULL);
            x[k] = xk;
            for (int i = 0; i < n; i++)
                colmax = fmax(colmax, fabs(J[i + (size_t)k * n]));
            for (int i = 0; i < n; i++) {
                double fd = (f1[i] - f2[i]) / (2 * h);
                worst = fmax(worst, fabs(fd - J[i + (size_t)k * n]) / fmax(colmax, 1e-6 * jmax));
            }
        }
        print_message("flags %d: worst relative Jacobian error at a bent state %.2e\n", f, worst);
        assert_true(worst < 1e-5);
        /* dense reference for the structured solver */
        double gamma = 2e-3, *M = calloc((size_t)n * n, sizeof *M),
               *b = calloc((size_t)n, sizeof *b);
        double *xs = calloc((size_t)n, sizeof *xs);
        int *piv = calloc((size_t)n, sizeof *piv);
        for (size_t i = 0; i < (size_t)n * n; i++)
            M[i] = -gamma * J[i];
        for (int i = 0; i < n; i++)
            M[i + (size_t)i * n] += 1, b[i] = cos(0.3 * i);
        mlpv_mat Mm = {n, n, n, M};
        mlpv_woodbury *wb = NULL;
        assert_int_equal(mlpv__woodbury_create(p, &wb, &e), 0);
        assert_int_equal(mlpv__woodbury_setup_at(wb, t, x, gamma, flags[f]), 0);
        mlpv__woodbury_solve(wb, b, xs);
        double res = 0, sc = 0;
        for (int i = 0; i < n; i++) {
            double s = 0;
            for (int k = 0; k < n; k++)
                s += MLPV_AT(&Mm, i, k) * xs[k];
            res = fmax(res, fabs(s - b[i])), sc = fmax(sc, fabs(b[i]));
        }
        print_message("flags %d: structured solve residual %.2e\n", f, res / sc);
        assert_true(res < 1e-9 * sc);
        mlpv__woodbury_free(wb);
        free(M), free(b), free(xs), free(piv);
    }
    free(x), free(f1), free(f2), free(J);
    mlpv_plant_work_free(w);
    mlpv_plant_free(p);
}

typedef struct {
    int n, elem;
    double t[64], delta[64];
    const mlpv_plant *p;
} events;

static void on_event(void *ctx, double t, const double *x, int kind, int index)
{
    events *ev = ctx;
    if (kind != 2 || index != ev->elem || ev->n >= 64) return;
    ev->t[ev->n] = t;
    ev->delta[ev->n] = x[ev->p->ns + 1]; /* e_s: the suspension's dynamic compression */
    ev->n++;
}

/* A bump stop 8 mm above static equilibrium, a 4 cm pothole on the span: the stop
 * engages and lets go at root events where the suspension's dynamic compression equals
 * the gap to 1e-9 m (CVODE locates roots to ~1e-14 s; at ~0.5 m/s that is far below).
 * Its force is continuous there, so the stop changes the run but not its smoothness. */
static void test_bump_stop_engages_at_gap(void **state)
{
    mlpv_law laws[4];
    linear_laws(laws);
    mlpv_error e;
    const double gap = 0.008;
    assert_int_equal(mlpv_law_bump_stop(&laws[0], KS, gap, 10 * KS, &e), 0);
    mlpv_plant *p = qc_plant(laws, 0.04, 5, 0);
    events ev = {.elem = 0, .p = p};
    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    o.duration = 2.0;
    mlpv_sim_result r;
    assert_int_equal(mlpv_simulate_events(p, &o, on_event, &ev, &r, &e), 0);
    double emax = 0, worst = 0;
    for (int i = 0; i < r.nt; i++)
        emax = fmax(emax, r.x[(size_t)i * r.nx + p->ns + 1]);
    for (int i = 0; i < ev.n; i++)
        worst = fmax(worst, fabs(ev.delta[i] - gap));
    print_message("bump stop: %d events (first at t = %.6f s), worst |e_s - gap| %.2e m, max "
                  "e_s %.4f m (gap %.3f m)\n",
                  ev.n, ev.n ? ev.t[0] : NAN, worst, emax, gap);
    assert_true(ev.n >= 2); /* in and out at least once */
    assert_true(worst < 1e-9);
    assert_true(emax > gap);
    mlpv_sim_result_clear(&r);
    mlpv_plant_free(p);
}

/* Energy balance of a quarter car with a bilinear damper (bump 1000, rebound 3000 N s/m)
 * over a 3 cm pothole on the rigid approach road (so the bridge is out of the account):
 * E = kinetic + gravity (z down) + the springs' energy; dE/dt = -f_d(v) v - W u', and
 * the energy the damper dissipated, the integral of its force times its velocity, must
 * equal -(E change) - (road work). Trapezoidal sums over 2e-5 s output steps: O(dt^2)
 * (the damper's force is continuous at its kink, only its slope jumps); measured 1e-8
 * of the work exchanged, asserted at 1e-4 (a missing or doubled force term is O(1)). */
static void test_bilinear_energy(void **state)
{
    mlpv_law laws[4];
    linear_laws(laws);
    mlpv_error e;
    const double c1 = 1e3, c2 = 3e3;
    assert_int_equal(mlpv_law_bilinear(&laws[1], c1, c2, &e), 0);
    mlpv_plant *p = qc_plant(laws, 0.03, -20, 0);
    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    o.duration = 1.0, o.output_step = 2e-5, o.rtol = 1e-9;
    mlpv_sim_result r;
    assert_int_equal(mlpv_simulate(p, &o, &r, &e), 0);
    double s0t = (MB + MA) * G / KT, s0s = MB * G / KS;
    double E0 = 0, E = 0, diss = 0, work = 0, scale = 0, ppw = 0, ppd = 0;
    int ns = p->ns;
    for (int i = 0; i < r.nt; i++) {
        const double *x = r.x + (size_t)i * r.nx;
        double et = x[ns], es = x[ns + 1], vb = x[ns + 2], va = x[ns + 3], h, dh;
        mlpv_road_eval(p->road, r.zeta[i], &h, &dh);
        double za = -h + et, zb = za + es, v = vb - va;
        E = 0.5 * MB * vb * vb + 0.5 * MA * va * va - MB * G * zb - MA * G * za +
            0.5 * KS * (s0s + es) * (s0s + es) + 0.5 * KT * (s0t + et) * (s0t + et);
        double pw = r.W[i] * (-20 * dh), pd = (v > 0 ? c1 : c2) * v * v;
        double dt = i ? r.t[i] - r.t[i - 1] : 0;
        if (i == 0)
            E0 = E;
        else
            work += 0.5 * dt * (pw + ppw), diss += 0.5 * dt * (pd + ppd);
        scale += fabs(pw) * dt;
        ppw = pw, ppd = pd;
    }
    double imbalance = (E - E0) + diss + work;
    print_message("bilinear damper: dissipated %.6g J, energy change %.6g J, road work %.6g J, "
                  "imbalance %.2e of the work exchanged; %ld events\n",
                  diss, E - E0, -work, imbalance / scale, r.stats.events);
    assert_true(r.stats.events > 2); /* bump and rebound alternate: kinks found as roots */
    assert_true(fabs(imbalance) < 1e-4 * scale);
    mlpv_sim_result_clear(&r);
    mlpv_plant_free(p);
}

/* The paper's hard platoon (5 x 30 t at 15 Hz, 10 %, 30 m/s, 15 m apart) on the 20 m,
 * 2 Hz span, each spring a linearly interpolated table that is the linear spring up to 3
 * times the static compression and stiffer beyond (a kink, a root function that never
 * fires: the dynamic compression stays below 1.3 times the static one). Within its first
 * segment (and its linear extension below 0) the table is k x to rounding: the two
 * models' right-hand sides and contact forces at the same states agree to 1e-12
 * relative (measured ~1e-15). The runs then agree to the Newton iterations' convergence
 * tolerance, a fraction of the local error test (rounding-sized differences move the
 * iterates there, by chance more or less: 7e-8 of the peak dynamic force at the default
 * rtol 1e-6 with one dense LU of all the vehicle states in the Newton solver, 1.6e-6 with
 * one LU per vehicle, while either run is 1.9e-4 from an rtol 1e-10 one), asserted at
 * 1e-5 (the SPEC's peaks are right to 1e-4). */
static void test_platoon_piecewise_spring(void **state)
{
    mlpv_error e;
    mlpv_plant *pp[2];
    double m = 3e4, k = m * pow(2 * M_PI * 15, 2), c = 2 * 0.1 * sqrt(k * m), s0 = m * G / k;
    for (int variant = 0; variant < 2; variant++) {
        mlpv_continuum *cont = NULL;
        double z = 0.05;
        assert_int_equal(mlpv_continuum_simply_supported(20, 1e4, 0, 2, &z, 1, 10, &cont, &e), 0);
        mlpv_vehicle *v = calloc(5, sizeof *v);
        assert_non_null(v);
        mlpv_law spring, damper;
        double x[3] = {0, 3 * s0, 10 * s0}, f[3] = {0, 3 * k * s0, 3 * k * s0 + 2 * k * 7 * s0};
        if (variant)
            assert_int_equal(mlpv_law_piecewise(&spring, 3, x, f, 1, 1, &e), 0);
        else
            mlpv_law_linear(&spring, k);
        mlpv_law_linear(&damper, c);
        for (int i = 0; i < 5; i++) {
            assert_int_equal(mlpv_vehicle_sprung_mass_laws(&v[i], m, &spring, &damper, G, &e), 0);
            assert_int_equal(mlpv_vehicle_set_motion(&v[i], -15.0 * i, 30, 0, &e), 0);
        }
        mlpv_law_clear(&spring);
        assert_int_equal(
            mlpv_plant_create(cont, v, 5, NULL, G, MLPV_CONTACT_BILATERAL, &pp[variant], &e), 0);
    }
    assert_int_equal(pp[1]->veh[0].nelem, 1);
    mlpv_sim_result r[2];
    for (int i = 0; i < 2; i++) {
        mlpv_sim_options o;
        mlpv_sim_options_default(&o);
        double mid = 10;
        o.points = &mid, o.npoints = 1;
        mlpv_error e2;
        assert_int_equal(mlpv_simulate(pp[i], &o, &r[i], &e2), 0);
    }
    double rhs_worst = rhs_difference(pp[0], pp[1], &r[0]);
    double emax = 0;
    for (int i = 0; i < r[1].nt; i++)
        for (int v = 0; v < 5; v++)
            emax = fmax(emax, fabs(r[1].x[(size_t)i * r[1].nx + pp[1]->veh_offset[v]]));
    double d = 0, wmax = 0, Wmax = 0, dw = 0, dW = 0;
    for (int i = 0; i < r[0].nt; i++) {
        wmax = fmax(wmax, fabs(r[0].w[i])), dw = fmax(dw, fabs(r[0].w[i] - r[1].w[i]));
        for (int j = 0; j < 5; j++) {
            size_t q = (size_t)i * 5 + j;
            Wmax = fmax(Wmax, fabs(r[0].W[q] - pp[0]->d[j]));
            dW = fmax(dW, fabs(r[0].W[q] - r[1].W[q]));
        }
    }
    d = fmax(dw / wmax, dW / Wmax);
    print_message(
        "platoon, piecewise spring: max dynamic compression %.3f of static, runs "
        "differ by %.1e (w) / %.1e (dyn. force), %ld events; right-hand sides at the same "
        "states differ by %.1e\n",
        emax / s0, dw / wmax, dW / Wmax, r[1].stats.events, rhs_worst);
    assert_true(emax < 2 * s0);
    assert_int_equal(r[1].stats.events, 0);
    assert_true(rhs_worst < 1e-12);
    assert_true(d < 1e-5);
    for (int i = 0; i < 2; i++)
        mlpv_sim_result_clear(&r[i]), mlpv_plant_free(pp[i]);
}

/* The element rows (a, r, q, F, h) of every model: with laws that are two straight lines
 * meeting at the static point (a spring table kinked at delta0, a bilinear damper), the
 * model at any state is exactly a LINEAR model, the one with each element's rates on its
 * side of the kink. So the right-hand side and contact forces at random states must equal
 * those of the linear constructors with those rates, to 1e-12 relative (rounding); a
 * wrong row would put an O(1) force in the wrong place. */
enum { SPRUNG, QUARTER, HALF };
static const double HB = 1.2e4, HI = 5e4, HL = 4.5, HA = 1.8, HMA[2] = {700, 900};
static const double HK[2][4] = {{3e5, 1e4, 1.6e6, 500}, {3.5e5, 1.2e4, 1.8e6, 600}};

/* Static forces of the elements in the order the constructor attaches them. */
static int element_loads(int model, double *F)
{
    if (model == SPRUNG) return F[0] = 2e4 * G, 1;
    if (model == QUARTER) return F[0] = MB * G, F[1] = (MB + MA) * G, 2;
    double b = HL - HA, body[2] = {HB * b / HL, HB * HA / HL};
    for (int i = 0; i < 2; i++)
        F[2 * i] = body[i] * G, F[2 * i + 1] = (body[i] + HMA[i]) * G;
    return 4;
}

/* k[e], c[e]: the rates per element (spring, damper); laws: NULL for the linear model. */
static mlpv_plant *rows_plant(int model, const double *k, const double *c, int with_laws)
{
    mlpv_error e;
    mlpv_continuum *cont = NULL;
    double z = 0.03;
    assert_int_equal(mlpv_continuum_simply_supported(20, 1e4, 0, 2, &z, 1, 4, &cont, &e), 0);
    mlpv_vehicle *v = calloc(1, sizeof *v);
    assert_non_null(v);
    double F[4];
    int ne = element_loads(model, F);
    mlpv_law l[8]; /* spring, damper per element */
    for (int i = 0; i < ne && with_laws; i++) {
        double d0 = F[i] / k[2 * i], x[3] = {0, d0, 2 * d0};
        double f[3] = {0, F[i], F[i] + k[2 * i + 1] * d0};
        assert_int_equal(mlpv_law_piecewise(&l[2 * i], 3, x, f, 1, 1, &e), 0);
        assert_int_equal(mlpv_law_bilinear(&l[2 * i + 1], c[2 * i + 1], c[2 * i], &e), 0);
    }
    if (model == SPRUNG) {
        if (with_laws)
            assert_int_equal(mlpv_vehicle_sprung_mass_laws(v, 2e4, &l[0], &l[1], G, &e), 0);
        else
            assert_int_equal(mlpv_vehicle_sprung_mass(v, 2e4, k[0], c[0], &e), 0);
    } else if (model == QUARTER) {
        mlpv_law q[4] = {l[0], l[1], l[2], l[3]};
        if (with_laws)
            assert_int_equal(mlpv_vehicle_quarter_car_laws(v, MB, MA, q, G, &e), 0);
        else
            assert_int_equal(mlpv_vehicle_quarter_car(v, MB, MA, k[0], c[0], k[2], c[2], &e), 0);
    } else {
        mlpv_law fl[4] = {l[0], l[1], l[2], l[3]}, rl[4] = {l[4], l[5], l[6], l[7]};
        mlpv_axle ax[2];
        for (int i = 0; i < 2; i++) {
            ax[i].axle_mass = HMA[i];
            ax[i].suspension_stiffness = k[4 * i], ax[i].suspension_damping = c[4 * i];
            ax[i].tyre_stiffness = k[4 * i + 2], ax[i].tyre_damping = c[4 * i + 2];
        }
        if (with_laws)
            assert_int_equal(
                mlpv_vehicle_half_car_laws(v, HB, HI, HL, HA, HMA[0], HMA[1], fl, rl, G, &e), 0);
        else
            assert_int_equal(mlpv_vehicle_half_car(v, HB, HI, HL, HA, &ax[0], &ax[1], &e), 0);
    }
    for (int i = 0; i < 2 * ne && with_laws; i++)
        mlpv_law_clear(&l[i]);
    assert_int_equal(mlpv_vehicle_set_motion(v, 12, 15, 0, &e), 0);
    mlpv_plant *p = NULL;
    assert_int_equal(mlpv_plant_create(cont, v, 1, NULL, G, MLPV_CONTACT_BILATERAL, &p, &e), 0);
    return p;
}

static void test_rows_match_linear_models(void **state)
{
    for (int model = SPRUNG; model <= HALF; model++) {
        double F[4], kk[8], cc[8], k[8], c[8];
        int ne = element_loads(model, F);
        for (int i = 0; i < ne; i++) { /* [2i]: below the kink (rebound), [2i+1]: above */
            double k0 = model == HALF      ? HK[i / 2][2 * (i % 2)]
                        : model == QUARTER ? (i ? KT : KS)
                                           : 3e6;
            double c0 = model == HALF      ? HK[i / 2][2 * (i % 2) + 1]
                        : model == QUARTER ? (i ? 300 : CS)
                                           : 5e4;
            kk[2 * i] = k0, kk[2 * i + 1] = 1.7 * k0, cc[2 * i] = 2.5 * c0, cc[2 * i + 1] = c0;
        }
        mlpv_plant *pn = rows_plant(model, kk, cc, 1);
        mlpv_plant_work *w = NULL;
        mlpv_error e;
        assert_int_equal(mlpv_plant_work_create(pn, &w, &e), 0);
        int n = pn->nx, m = pn->ncontacts;
        double *x = calloc((size_t)n, sizeof *x), *f0 = calloc((size_t)n, sizeof *x);
        double *f1 = calloc((size_t)n, sizeof *x), W0[2], W1[2], worst = 0;
        for (int trial = 0; trial < 8; trial++) {
            for (int i = 0; i < n; i++)
                x[i] = (i < pn->ns ? 1e-4 : 3e-3) * sin(1.3 * i + 2.1 * trial);
            for (int i = pn->ns; i < n; i++)
                if (!strncmp(pn->veh[0].state_name[i - pn->ns], "v", 1) ||
                    !strcmp(pn->veh[0].state_name[i - pn->ns], "omega"))
                    x[i] *= 100; /* velocities ~0.3 m/s */
            double t = 0.1 + 0.05 * trial;
            mlpv__plant_element_state(pn, w, t, x);
            for (int i = 0; i < ne; i++) { /* the linear model on each element's side */
                k[2 * i] = w->edelta[i] > 0 ? kk[2 * i + 1] : kk[2 * i];
                c[2 * i] = w->erate[i] > 0 ? cc[2 * i + 1] : cc[2 * i];
            }
            mlpv_plant *pl = rows_plant(model, k, c, 0);
            mlpv_plant_work *wl = NULL;
            assert_int_equal(mlpv_plant_work_create(pl, &wl, &e), 0);
            mlpv_plant_rhs(pn, w, t, x, NULL, f0, W0);
            mlpv_plant_rhs(pl, wl, t, x, NULL, f1, W1);
            double sf = 0, df = 0;
            for (int i = 0; i < n; i++)
                sf = fmax(sf, fabs(f1[i])), df = fmax(df, fabs(f0[i] - f1[i]));
            for (int j = 0; j < m; j++)
                df = fmax(df, fabs(W0[j] - W1[j]) / fabs(W1[j]) * sf);
            worst = fmax(worst, df / sf);
            mlpv_plant_work_free(wl);
            mlpv_plant_free(pl);
        }
        print_message("model %d (%d elements): worst relative difference from the linear model "
                      "on each side %.1e\n",
                      model, ne, worst);
        assert_true(worst < 1e-12);
        free(x), free(f0), free(f1);
        mlpv_plant_work_free(w);
        mlpv_plant_free(pn);
    }
}

/* ARKODE's SDIRK (MLPV_SIM_SDIRK) on the bent quarter car over a 3 cm pothole with a
 * unilateral tyre: Newton iterations on a nonlinear plant, kinks and lift-off as roots. It
 * must see the same lift-offs and touchdowns as CVODE's BDF 5 and agree to 1e-4 of the
 * peaks (the SPEC's promise for peaks) at rtol 1e-8 each (measured: 3.2e-7 in w, 2.5e-6
 * in W; worst rows 9.2e-7, 4.8e-6). */
static void test_sdirk_nonlinear_liftoff(void **state)
{
    (void)state;
    mlpv_plant *p = bent_plant();
    mlpv_sim_result b, s;
    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    double pts[1] = {10};
    o.points = pts, o.npoints = 1, o.duration = 2.0, o.rtol = 1e-8;
    mlpv_error e;
    o.method = MLPV_SIM_BDF, o.max_order = 5;
    assert_int_equal(mlpv_simulate(p, &o, &b, &e), 0);
    o.method = MLPV_SIM_SDIRK, o.max_order = 0;
    assert_int_equal(mlpv_simulate(p, &o, &s, &e), 0);
    assert_int_equal(s.stats.method, MLPV_SIM_SDIRK);
    double wp = 0, fp = 0, dw = 0, df = 0, pw = 0, ps = 0, fw = 0, fs = 0;
    for (int k = 0; k < b.nt; k++) {
        wp = fmax(wp, fabs(b.w[k])), dw = fmax(dw, fabs(s.w[k] - b.w[k]));
        fp = fmax(fp, fabs(b.W[k])), df = fmax(df, fabs(s.W[k] - b.W[k]));
        pw = fmax(pw, b.w[k]), ps = fmax(ps, s.w[k]), fw = fmax(fw, b.W[k]), fs = fmax(fs, s.W[k]);
    }
    print_message("SDIRK on the bent quarter car: BDF %ld lift-offs, %ld touchdowns, %ld events; "
                  "SDIRK %ld, %ld, %ld; peaks differ by %.2e (w), %.2e (W); worst rows %.2e, %.2e\n",
                  b.stats.liftoffs, b.stats.touchdowns, b.stats.events, s.stats.liftoffs,
                  s.stats.touchdowns, s.stats.events, fabs(ps / pw - 1), fabs(fs / fw - 1), dw / wp,
                  df / fp);
    assert_true(b.stats.liftoffs > 0);
    assert_int_equal(s.stats.liftoffs, b.stats.liftoffs);
    assert_int_equal(s.stats.touchdowns, b.stats.touchdowns);
    assert_true(fabs(ps / pw - 1) < 1e-4 && fabs(fs / fw - 1) < 1e-4);
    mlpv_sim_result_clear(&b), mlpv_sim_result_clear(&s);
    mlpv_plant_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_straight_laws_are_linear),
        cmocka_unit_test(test_bilinear_equal_rates),
        cmocka_unit_test(test_jacobian_and_solver_at_state),
        cmocka_unit_test(test_bump_stop_engages_at_gap),
        cmocka_unit_test(test_bilinear_energy),
        cmocka_unit_test(test_platoon_piecewise_spring),
        cmocka_unit_test(test_rows_match_linear_models),
        cmocka_unit_test(test_sdirk_nonlinear_liftoff),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
