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
 *    a frozen norm is only a lower bound of the tuned loop's own rate-bounded bound. */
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
        const double w[4] = {2, 12.6, 50, 200};
        for (int i = 0; i < 4; i++) {
            double s1, s2;
            assert_int_equal(mlpv_sigma_max(&f, w[i], &s1, &err), MLPV_OK);
            assert_int_equal(mlpv_sigma_max(&g, w[i], &s2, &err), MLPV_OK);
            s2 /= s.z_weight[0];
            assert_true(fabs(s1 - s2) <= 1e-8 * fmax(s1, 1e-300) || (s1 == 0 && s2 == 0));
        }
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

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_two_formulations),
                                       cmocka_unit_test(test_mimo_deflection_sensor),
                                       cmocka_unit_test(test_one_point_optimum)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
