/* The scenario synthesize section (mlpv/synthesize.h) on examples/synthesize_paper_hard.json
 * (the seed paper's bridge, its hard vehicle, a midspan force actuator and velocity sensor,
 * 4 of 10 modes, 3 positions of vehicle 1), checked against a second formulation:
 *  - the controller closed as a parked vehicle in the plant's own equations
 *    (mlpv_synth_close_lpv, mlpv_plant_frozen / mlpv_lpv_frozen of the closed plant) gives the
 *    same frozen closed loop at every grid point as the block formula on the generalized
 *    plant (mlpv_synthesize_close_frozen): same spectral abscissa and the same H-infinity
 *    norm from d to w@10 (two computations of one system: 1e-6 relative, the norms' own
 *    tolerance is 1e-7, so only rounding may differ);
 *  - the certified gamma bounds every frozen closed loop of the synthesis plant (a Lyapunov
 *    certificate of level gamma over the grid bounds each frozen norm): max hinf <= gamma;
 *  - the simulated crossing's peak midspan deflection is lower with the controller than
 *    open loop (a controller that did not work would not pass);
 *  - two actuators and a deflection sensor (w@6: the velocity integrated in one more state of
 *    the controller vehicle): the frequency responses d -> w@10 of both formulations agree
 *    (1e-8 relative) and the vehicle's loop has the block formula's eigenvalues plus one at
 *    0 (the integrator's offset from the true deflection, constant; zero from rest);
 *  - at one grid point (vehicle 1 at midspan: an LTI problem) the full-order optimum is the
 *    infimum over every controller, the tuned velocity feedback among them, so gamma_opt <=
 *    the tuned gain's H-infinity norm on the same weighted channels. The SDP's margins
 *    (LMIs <= -1e-7 I) can only raise gamma_opt above the infimum, by ~1e-7 relative: 1e-5
 *    is allowed. Over a grid the two are not ordered: gamma bounds every scheduled motion,
 *    a frozen norm is only a lower bound of the tuned loop's own rate-bounded bound;
 *  - the suspension channels (fsusp.1, susp.1: the vehicle's active-suspension force pair and
 *    its stroke; the paper's sprung mass, and a quarter car): the controller closed inside the vehicle (mlpv_synth_close_lpv) against the
 *    block formula, abscissae and frequency responses d -> w@10 and d -> a@10 (1e-8, as
 *    above); a static gain closed that way is the tune law state_feedback k_e closed by
 *    mlpv_synth_close (the same actuator: frozen matrices equal to 1e-12 relative, rounding
 *    of one product); at one point gamma_opt <= the tuned k_e's norm (1e-5, as above);
 *  - the comparison is what `mlpv tune` finds: with effort 0 and no noise on every mode, the
 *    synthesis objective is the weight times tune's hinf_max from d to w@10, so
 *    mlpv_synthesize_tune (the objective on the generalized plant) and mlpv_tune on the
 *    equivalent tune section (the objective on the plant's own closed loop, gradient
 *    finite_differences: the
 *    same NLopt stages) find the same gain: both stop on NLopt's ftol_rel 1e-8, which on a
 *    smooth minimum leaves the gain uncertain by ~sqrt(1e-8) = 1e-4 relative, so 1e-3 is
 *    asserted, and the same worst norm to 1e-6 (the norms' own tolerance 1e-7). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mlpv/analyze.h"
#include "mlpv/lpv.h"
#include "mlpv/norms.h"
#include "mlpv/synthesize.h"

static mlpv_scenario *load_with(const char *const *sets, int nsets)
{
    const char *src = getenv("MLPV_SOURCE_DIR");
    char path[1024];
    snprintf(path, sizeof path, "%s/examples/synthesize_paper_hard.json", src ? src : "..");
    mlpv_scenario *sc = NULL;
    mlpv_error err;
    assert_int_equal(mlpv_scenario_load(path, sets, nsets, &sc, &err), MLPV_OK);
    return sc;
}

static mlpv_scenario *load(void)
{
    return load_with(NULL, 0);
}

/* Eigenvalues of A: the largest real part among those with |lambda| > tiny, and how many
 * are at most tiny. */
static void spectrum(const mlpv_mat *A, double tiny, double *absc, int *nzero)
{
    int n = A->rows;
    double *re = malloc((size_t)n * sizeof *re), *im = malloc((size_t)n * sizeof *im);
    mlpv_error err;
    assert_int_equal(mlpv_mat_eig(A, re, im, &err), MLPV_OK);
    *absc = -INFINITY, *nzero = 0;
    for (int i = 0; i < n; i++) {
        if (hypot(re[i], im[i]) <= tiny) (*nzero)++;
        else *absc = fmax(*absc, re[i]);
    }
    free(re), free(im);
}

/* |f(jw)| = |g(jw)| / weight at 2, 12.6, 50, 200 rad/s to 1e-8 relative (printed if label). */
static void same_response(const mlpv_ss *f, const mlpv_ss *g, double weight, const char *label)
{
    const double w[4] = {2, 12.6, 50, 200};
    mlpv_error err;
    for (int i = 0; i < 4; i++) {
        double s1, s2;
        assert_int_equal(mlpv_sigma_max(f, w[i], &s1, &err), MLPV_OK);
        assert_int_equal(mlpv_sigma_max(g, w[i], &s2, &err), MLPV_OK);
        s2 /= weight;
        if (label) printf("  |%s/d| at %g rad/s: %.12g (plant) %.12g (block formula)\n", label, w[i], s1, s2);
        assert_true(fabs(s1 - s2) <= 1e-8 * fmax(s1, 1e-300) || (s1 == 0 && s2 == 0));
    }
}

static void test_two_formulations(void **state)
{
    (void)state;
    mlpv_scenario *sc = load();
    mlpv_synthesize_spec s;
    mlpv_error err;
    assert_int_equal(mlpv_scenario_synthesize_spec(sc, &s, &err), MLPV_OK);
    mlpv_synthesize_run r;
    assert_int_equal(mlpv_synthesize_scenario(sc, &s, 1, &r, &err), MLPV_OK);
    assert_int_equal(r.of.status, MLPV_CERT_CERTIFIED);
    /* the block formula on the full-order generalized plant */
    mlpv_lpvsys cl;
    assert_int_equal(mlpv_synthesize_close_frozen(&r.full, &r.of, r.rate, &cl, &err), MLPV_OK);
    mlpv_lpvsys_frozen_result fr;
    assert_int_equal(mlpv_lpvsys_frozen_analysis(&cl, 0, 1, 0, 1, &fr, &err), MLPV_OK);
    /* the plant's own equations with the controller vehicle */
    const mlpv_plant *open = sc->plant;
    mlpv_plant *closed = NULL;
    assert_int_equal(mlpv_synth_close_lpv(open, &r.K, &closed, &err), MLPV_OK);
    int m0 = open->ncontacts, m = closed->ncontacts;
    const mlpv_vehicle *kv = &closed->veh[closed->nveh - 1];
    double zeta[64], zd[64];
    const char *in[1] = {"d"}, *out[1] = {s.z[0]};
    mlpv_lpv_channels ch;
    assert_int_equal(mlpv_lpv_channels_parse(closed, in, 1, out, 1, &ch, &err), MLPV_OK);
    assert_int_equal(ch.nu, 1); /* the vehicle's contact only: the controller's are actuators */
    for (int k = 0; k < r.sys.npoints; k++) {
        assert_int_equal(mlpv_analyze_contacts(open, r.sys.param[0].values[k], 0, zeta, zd, NULL, &err), MLPV_OK);
        for (int c = 0; c < m - m0; c++) {
            zeta[m0 + c] = mlpv_vehicle_contact_position(kv, c, kv->position);
            zd[m0 + c] = 0;
        }
        mlpv_mat A = {0};
        assert_int_equal(mlpv_plant_frozen(closed, zeta, zd, &A, NULL, NULL, &err), MLPV_OK);
        double a;
        int nz0;
        spectrum(&A, 0, &a, &nz0);
        printf("X1 = %g: abscissa %.9g (plant) %.9g (block formula)\n", r.sys.param[0].values[k], a, fr.abscissa[k]);
        assert_true(fabs(a - fr.abscissa[k]) <= 1e-6 * fmax(1, fabs(a)));
        mlpv_mat_clear(&A);
        mlpv_ss f;
        assert_int_equal(mlpv_lpv_frozen(closed, &ch, zeta, zd, &f, &err), MLPV_OK);
        double h;
        assert_int_equal(mlpv_hinf_norm(&f, 1e-7, 0, &h, NULL, &err), MLPV_OK);
        double h2 = fr.hinf[k] / s.z_weight[0];
        printf("  hinf d -> %s: %.9g (plant) %.9g (block formula)\n", s.z[0], h, h2);
        assert_true(fabs(h - h2) <= 1e-6 * h);
        mlpv_ss_clear(&f);
    }
    /* the certificate bounds every frozen point of the synthesis plant */
    mlpv_lpvsys clr;
    mlpv_lpvsys_frozen_result frr;
    assert_int_equal(mlpv_synthesize_close_frozen(&r.sys, &r.of, r.rate, &clr, &err), MLPV_OK);
    assert_int_equal(mlpv_lpvsys_frozen_analysis(&clr, 0, clr.nu, 0, clr.ny, &frr, &err), MLPV_OK);
    for (int k = 0; k < frr.npoints; k++) {
        printf("  reduced frozen hinf %.9g <= gamma %.9g\n", frr.hinf[k], r.of.gamma);
        assert_true(frr.hinf[k] <= r.of.gamma);
    }
    /* the crossing */
    double po = mlpv_lpv_verification_peak(&r.verify, 0, 0), pl = mlpv_lpv_verification_peak(&r.verify, 1, 0);
    printf("peak %s: open %.6g, LPV %.6g\n", s.z[0], po, pl);
    assert_true(pl < po);
    mlpv_lpvsys_frozen_result_clear(&frr);
    mlpv_lpvsys_clear(&clr);
    mlpv_lpv_channels_clear(&ch);
    mlpv_synth_closed_free(closed);
    mlpv_lpvsys_frozen_result_clear(&fr);
    mlpv_lpvsys_clear(&cl);
    mlpv_synthesize_run_clear(&r);
    mlpv_scenario_free(sc);
}


static void test_mimo_deflection_sensor(void **state)
{
    (void)state;
    const char *sets[2] = {"synthesize.measurements=[\"v@10\", \"w@6\"]", "synthesize.actuators=[\"f@10\", \"f@6\"]"};
    mlpv_scenario *sc = load_with(sets, 2);
    mlpv_synthesize_spec s;
    mlpv_error err;
    assert_int_equal(mlpv_scenario_synthesize_spec(sc, &s, &err), MLPV_OK);
    s.compare = 0;
    mlpv_synthesize_run r;
    assert_int_equal(mlpv_synthesize_scenario(sc, &s, 0, &r, &err), MLPV_OK);
    assert_non_null(r.kbuf); /* a controller */
    mlpv_lpvsys cl;
    assert_int_equal(mlpv_synthesize_close_frozen(&r.full, &r.of, r.rate, &cl, &err), MLPV_OK);
    const mlpv_plant *open = sc->plant;
    mlpv_plant *closed = NULL;
    assert_int_equal(mlpv_synth_close_lpv(open, &r.K, &closed, &err), MLPV_OK);
    assert_int_equal(closed->nx, cl.nx + 1); /* the integrator of w@6 */
    const mlpv_vehicle *kv = &closed->veh[closed->nveh - 1];
    int m0 = open->ncontacts, m = closed->ncontacts;
    assert_int_equal(m - m0, 4); /* two actuators, two sensors */
    const char *in[1] = {"d"}, *out[1] = {"w@10"};
    mlpv_lpv_channels ch;
    assert_int_equal(mlpv_lpv_channels_parse(closed, in, 1, out, 1, &ch, &err), MLPV_OK);
    double zeta[64], zd[64];
    for (int k = 0; k < r.sys.npoints; k++) {
        assert_int_equal(mlpv_analyze_contacts(open, r.sys.param[0].values[k], 0, zeta, zd, NULL, &err), MLPV_OK);
        for (int c = 0; c < m - m0; c++) zeta[m0 + c] = mlpv_vehicle_contact_position(kv, c, kv->position), zd[m0 + c] = 0;
        mlpv_ss f, g;
        memset(&g, 0, sizeof g);
        assert_int_equal(mlpv_lpv_frozen(closed, &ch, zeta, zd, &f, &err), MLPV_OK);
        assert_int_equal(mlpv_lpvsys_frozen(&cl, k, 0, 1, 0, 1, &g, &err), MLPV_OK);
        double a1, a2;
        int z1, z2;
        spectrum(&f.A, 1e-7, &a1, &z1);
        spectrum(&g.A, 1e-7, &a2, &z2);
        printf("X1 = %g: abscissa %.9g (plant, %d at 0) %.9g (block formula, %d at 0)\n", r.sys.param[0].values[k],
               a1, z1, a2, z2);
        assert_int_equal(z1, z2 + 1);
        assert_true(fabs(a1 - a2) <= 1e-6 * fmax(1, fabs(a2)));
        same_response(&f, &g, s.z_weight[0], NULL);
        mlpv_ss_clear(&f), mlpv_ss_clear(&g);
    }
    mlpv_lpv_channels_clear(&ch);
    mlpv_synth_closed_free(closed);
    mlpv_lpvsys_clear(&cl);
    mlpv_synthesize_run_clear(&r);
    mlpv_scenario_free(sc);
}

static void test_one_point_optimum(void **state)
{
    (void)state;
    mlpv_scenario *sc = load();
    mlpv_synthesize_spec s;
    mlpv_error err;
    assert_int_equal(mlpv_scenario_synthesize_spec(sc, &s, &err), MLPV_OK);
    s.count = 1, s.from = s.to = 10;
    mlpv_synthesize_run r;
    assert_int_equal(mlpv_synthesize_scenario(sc, &s, 0, &r, &err), MLPV_OK);
    assert_int_equal(r.of.status, MLPV_CERT_CERTIFIED);
    printf("one point: gamma_opt %.9g, tuned gain %.6g with H-infinity %.9g\n", r.of.gamma_opt,
           r.verify.tuned_gain, r.verify.tuned_hinf_max);
    assert_true(r.of.gamma_opt <= r.verify.tuned_hinf_max * (1 + 1e-5));
    assert_true(r.verify.tuned_gain > 0 && isfinite(r.verify.tuned_hinf_max));
    mlpv_synthesize_run_clear(&r);
    mlpv_scenario_free(sc);
}

static const char *const SUSP[3] = {"synthesize.actuators=[\"fsusp.1\"]", "synthesize.measurements=[\"susp.1\"]",
                                    "synthesize.compare_bounds=[-2.65e8, 0]"};

/* Frozen closed loop of the plant q at vehicle 1's position X (every contact from it). */
static void frozen_at(const mlpv_plant *open, const mlpv_plant *q, const mlpv_lpv_channels *ch, double X,
                      mlpv_ss *f)
{
    double zeta[64], zd[64];
    mlpv_error err;
    assert_int_equal(q->ncontacts, open->ncontacts); /* the controller sits in the vehicle */
    assert_int_equal(mlpv_analyze_contacts(open, X, 0, zeta, zd, NULL, &err), MLPV_OK);
    assert_int_equal(mlpv_lpv_frozen(q, ch, zeta, zd, f, &err), MLPV_OK);
}

/* The controller inside vehicle 1's suspension (vehicle: a --set of vehicles[0], or NULL). */
static void suspension_two_formulations(const char *vehicle)
{
    const char *sets[5] = {SUSP[0], SUSP[1], SUSP[2],
                           "synthesize.performance=[{\"output\": \"w@10\", \"weight\": 1e6}, \"a@10\"]", vehicle};
    mlpv_scenario *sc = load_with(sets, vehicle ? 5 : 4);
    mlpv_synthesize_spec s;
    mlpv_error err;
    assert_int_equal(mlpv_scenario_synthesize_spec(sc, &s, &err), MLPV_OK);
    assert_int_equal(s.susp_vehicle, 1);
    s.compare = 0;
    mlpv_synthesize_run r;
    assert_int_equal(mlpv_synthesize_scenario(sc, &s, 1, &r, &err), MLPV_OK);
    assert_int_equal(r.of.status, MLPV_CERT_CERTIFIED);
    assert_int_equal(r.K.susp_vehicle, 1);
    mlpv_lpvsys cl;
    assert_int_equal(mlpv_synthesize_close_frozen(&r.full, &r.of, r.rate, &cl, &err), MLPV_OK);
    const mlpv_plant *open = sc->plant;
    mlpv_plant *closed = NULL;
    assert_int_equal(mlpv_synth_close_lpv(open, &r.K, &closed, &err), MLPV_OK);
    assert_int_equal(closed->nveh, open->nveh);
    assert_int_equal(closed->nx, cl.nx); /* the vehicle holds the controller's states */
    const char *in[1] = {"d"};
    for (int z = 0; z < 2; z++) {
        const char *out[1] = {s.z[z]};
        mlpv_lpv_channels ch;
        assert_int_equal(mlpv_lpv_channels_parse(closed, in, 1, out, 1, &ch, &err), MLPV_OK);
        for (int k = 0; k < r.sys.npoints; k++) {
            mlpv_ss f, g;
            memset(&g, 0, sizeof g);
            frozen_at(open, closed, &ch, r.sys.param[0].values[k], &f);
            assert_int_equal(mlpv_lpvsys_frozen(&cl, k, 0, 1, z, 1, &g, &err), MLPV_OK);
            double a1, a2;
            int z1, z2;
            spectrum(&f.A, 0, &a1, &z1);
            spectrum(&g.A, 0, &a2, &z2);
            printf("susp X1 = %g, %s: abscissa %.9g (plant) %.9g (block formula)\n", r.sys.param[0].values[k],
                   s.z[z], a1, a2);
            assert_true(fabs(a1 - a2) <= 1e-8 * fmax(1, fabs(a2)));
            same_response(&f, &g, s.z_weight[z], k == 1 ? s.z[z] : NULL);
            mlpv_ss_clear(&f), mlpv_ss_clear(&g);
        }
        mlpv_lpv_channels_clear(&ch);
    }
    /* the crossing ran with the controller in the vehicle, its force from its states */
    double pu = 0;
    for (int t = 0; t < r.verify.nt; t++) pu = fmax(pu, fabs(r.verify.u[1][t]));
    printf("susp crossing: peak w@10 open %.6g, LPV %.6g; peak force %.6g N\n",
           mlpv_lpv_verification_peak(&r.verify, 0, 0), mlpv_lpv_verification_peak(&r.verify, 1, 0), pu);
    assert_true(pu > 0 && isfinite(pu));
    mlpv_synth_closed_free(closed);
    mlpv_lpvsys_clear(&cl);
    mlpv_synthesize_run_clear(&r);
    mlpv_scenario_free(sc);
}

static void test_suspension_two_formulations(void **state)
{
    (void)state;
    suspension_two_formulations(NULL); /* sprung_mass: the reaction on the contact */
}

static void test_suspension_quarter_car(void **state)
{
    (void)state; /* the reaction on the axle, stroke e_s */
    suspension_two_formulations("vehicles[0]={\"model\": \"quarter_car\", \"body_mass\": 2.7e4, \"axle_mass\": 3e3, "
                                "\"suspension_stiffness\": 1e7, \"suspension_damping\": 2e5, \"tyre_stiffness\": 1e9, "
                                "\"tyre_damping\": 1e5, \"position\": 0, \"speed\": 30}");
}

/* A static stroke gain closed in the vehicle is tune's state_feedback k_e: the same actuator. */
static void test_suspension_is_the_tune_actuator(void **state)
{
    (void)state;
    mlpv_scenario *sc = load();
    const mlpv_plant *open = sc->plant;
    mlpv_error err;
    const double kgain = 3.7e7, knot = 0, D = -kgain;
    mlpv_lpv_controller K;
    memset(&K, 0, sizeof K);
    K.npoints = 1, K.nk = 0, K.nu = 1, K.ny = 1, K.susp_vehicle = 1;
    K.knots = &knot, K.A = &D, K.B = &D, K.C = &D, K.D = &D; /* nk = 0: only D is read */
    mlpv_plant *p1 = NULL, *p2 = NULL;
    assert_int_equal(mlpv_synth_close_lpv(open, &K, &p1, &err), MLPV_OK);
    mlpv_controller k;
    mlpv_controller_init(&k);
    const char *g[1] = {"k_e"};
    assert_int_equal(mlpv_controller_set_suspension(&k, open, MLPV_SUSP_STATE_FEEDBACK, 1, 1, g, 0, NULL, &err),
                     MLPV_OK);
    k.value[0] = kgain;
    assert_int_equal(mlpv_synth_close(open, &k, &p2, &err), MLPV_OK);
    const char *in[1] = {"d"}, *out[2] = {"w@10", "W"};
    mlpv_lpv_channels c1, c2;
    assert_int_equal(mlpv_lpv_channels_parse(p1, in, 1, out, 2, &c1, &err), MLPV_OK);
    assert_int_equal(mlpv_lpv_channels_parse(p2, in, 1, out, 2, &c2, &err), MLPV_OK);
    mlpv_ss f1, f2;
    frozen_at(open, p1, &c1, 7.5, &f1);
    frozen_at(open, p2, &c2, 7.5, &f2);
    const mlpv_mat *M1[4] = {&f1.A, &f1.B, &f1.C, &f1.D}, *M2[4] = {&f2.A, &f2.B, &f2.C, &f2.D};
    double worst = 0;
    for (int m = 0; m < 4; m++) {
        assert_int_equal(M1[m]->rows, M2[m]->rows);
        assert_int_equal(M1[m]->cols, M2[m]->cols);
        double scale = 0;
        for (int j = 0; j < M1[m]->cols; j++)
            for (int i = 0; i < M1[m]->rows; i++) scale = fmax(scale, fabs(MLPV_AT(M2[m], i, j)));
        for (int j = 0; j < M1[m]->cols; j++)
            for (int i = 0; i < M1[m]->rows; i++)
                worst = fmax(worst, fabs(MLPV_AT(M1[m], i, j) - MLPV_AT(M2[m], i, j)) / fmax(scale, 1e-300));
    }
    printf("static stroke gain in the vehicle vs tune's state_feedback k_e: largest difference %.3g (relative)\n",
           worst);
    assert_true(worst <= 1e-12);
    mlpv_ss_clear(&f1), mlpv_ss_clear(&f2);
    mlpv_lpv_channels_clear(&c1), mlpv_lpv_channels_clear(&c2);
    mlpv_synth_closed_free(p1), mlpv_synth_closed_free(p2);
    mlpv_scenario_free(sc);
}

static void test_suspension_one_point(void **state)
{
    (void)state;
    mlpv_scenario *sc = load_with(SUSP, 3);
    mlpv_synthesize_spec s;
    mlpv_error err;
    assert_int_equal(mlpv_scenario_synthesize_spec(sc, &s, &err), MLPV_OK);
    s.count = 1, s.from = s.to = 10;
    mlpv_synthesize_run r;
    assert_int_equal(mlpv_synthesize_scenario(sc, &s, 0, &r, &err), MLPV_OK);
    assert_int_equal(r.of.status, MLPV_CERT_CERTIFIED);
    printf("suspension, one point: gamma_opt %.9g, tuned %s %.6g with H-infinity %.9g (open %.9g)\n",
           r.of.gamma_opt, r.verify.tuned_param, r.verify.tuned_gain, r.verify.tuned_hinf_max,
           r.verify.tuned_open_hinf_max);
    assert_string_equal(r.verify.tuned_law, "state_feedback");
    assert_true(r.of.gamma_opt <= r.verify.tuned_hinf_max * (1 + 1e-5));
    mlpv_synthesize_run_clear(&r);
    mlpv_scenario_free(sc);
}

/* mlpv_synthesize_tune against mlpv_tune on the equivalent tune section (what mlpv tune runs). */
static void agree_with_tune(const char *const *sets, int nsets, const char *tune_section, int inside)
{
    const char *all[12];
    for (int i = 0; i < nsets; i++) all[i] = sets[i];
    all[nsets] = "synthesize.effort=0", all[nsets + 1] = "synthesize.noise=0";
    all[nsets + 2] = "synthesize.modes=10", all[nsets + 3] = tune_section;
    all[nsets + 4] = "synthesize.performance=[\"a@10\"]"; /* w@10's peak is static: no gain moves it */
    mlpv_scenario *sc = load_with(all, nsets + 5);
    mlpv_synthesize_spec s;
    mlpv_error err;
    assert_int_equal(mlpv_scenario_synthesize_spec(sc, &s, &err), MLPV_OK);
    mlpv_lpvsys sys;
    assert_int_equal(mlpv_synthesize_plant(sc->plant, &s, 0, &sys, &err), MLPV_OK);
    mlpv_tune_spec *ts = malloc(sizeof *ts), *te = malloc(sizeof *te);
    mlpv_tune_result *r1 = malloc(sizeof *r1), *r2 = malloc(sizeof *r2);
    int iy;
    assert_int_equal(mlpv_synthesize_tune(sc->plant, &s, &sys, ts, r1, &iy, &err), MLPV_OK);
    assert_int_equal(mlpv_scenario_tune_spec(sc, te, &err), MLPV_OK);
    assert_int_equal(mlpv_tune(sc->plant, te, NULL, r2, &err), MLPV_OK);
    int i1 = 0, i2 = 0;
    while (!(ts->hi[i1] > ts->lo[i1])) i1++;
    while (!(te->hi[i2] > te->lo[i2])) i2++;
    double g1 = r1->k.value[i1], g2 = r2->k.value[i2];
    double h1 = r1->tuned.objective / s.z_weight[0], h2 = r2->tuned.objective;
    printf("%s: synthesize's comparison %.9g (%s, %d evaluations, worst %.9g), mlpv tune %.9g (%s, %d, %.9g)\n",
           ts->k.name[i1], g1, r1->algorithm, r1->evals, h1, g2, r2->algorithm, r2->evals, h2);
    assert_string_equal(ts->k.name[i1], te->k.name[i2]);
    assert_true(fabs(g1 - g2) <= 1e-3 * fmax(fabs(g2), 1e-3 * (ts->hi[i1] - ts->lo[i1])));
    assert_true(fabs(h1 - h2) <= 1e-6 * h2);
    if (inside) assert_true(g1 > ts->lo[i1] && g1 < ts->hi[i1]); /* an optimum, not a bound */
    free(ts), free(te), free(r1), free(r2);
    mlpv_lpvsys_clear(&sys);
    mlpv_scenario_free(sc);
}

static void test_comparison_is_mlpv_tune(void **state)
{
    (void)state;
    const char *vf[3] = {"synthesize.actuators=[\"f@6\"]", "synthesize.measurements=[\"v@6\"]",
                         "synthesize.compare_bounds=[0, 1e9]"};
    agree_with_tune(vf, 3, "tune={\"structure\": {\"law\": \"velocity_feedback\", \"sensor\": 6, \"actuator\": 6, "
                           "\"bounds\": {\"gain\": [0, 1e9]}}, \"objective\": {\"type\": \"hinf_max\", "
                           "\"inputs\": [\"d\"], \"outputs\": [\"a@10\"]}, \"grid\": {\"from\": 0, \"to\": 20, "
                           "\"count\": 3}, \"gradient\": \"finite_differences\"}", 1);
    /* the vehicle as a damper on the bridge: the softest suspension in the box is best, a
     * bound; agreement there is still two formulations of one objective */
    agree_with_tune(SUSP, 3, "tune={\"suspension\": {\"law\": \"state_feedback\", \"bounds\": {\"k_e\": [-2.65e8, 0]}}, "
                             "\"objective\": {\"type\": \"hinf_max\", \"inputs\": [\"d\"], \"outputs\": [\"a@10\"]}, "
                             "\"grid\": {\"from\": 0, \"to\": 20, \"count\": 3}, \"gradient\": \"finite_differences\"}", 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_two_formulations),
                                       cmocka_unit_test(test_mimo_deflection_sensor),
                                       cmocka_unit_test(test_one_point_optimum),
                                       cmocka_unit_test(test_suspension_two_formulations),
                                       cmocka_unit_test(test_suspension_quarter_car),
                                       cmocka_unit_test(test_suspension_is_the_tune_actuator),
                                       cmocka_unit_test(test_suspension_one_point),
                                       cmocka_unit_test(test_comparison_is_mlpv_tune)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
