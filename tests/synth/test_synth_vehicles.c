/* Suspension laws on half cars, and the passive law on nonlinear element laws: each
 * closed vehicle is compared with one built independently by the vehicle constructors. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mlpv/element.h"
#include "mlpv/lpv.h"
#include "mlpv/scenario.h"
#include "mlpv/synth.h"

enum { TF, TR, SF, SR, VB, OM, VF, VR };
#define MB 1.2e4
#define PITCH 5.0e4
#define SPACING 4.5
#define CG 2.7 /* m behind the front axle: arms a = 2.7 (front), -b = -1.8 (rear) */

static mlpv_continuum *beam(void)
{
    mlpv_error e;
    mlpv_continuum *c = NULL;
    double zeta = 0.02;
    assert_int_equal(mlpv_continuum_simply_supported(20, 1e4, 0, 2, &zeta, 1, 6, &c, &e), 0);
    return c;
}

static void half_car(mlpv_vehicle *v, double csf, double csr)
{
    mlpv_error e;
    mlpv_axle f = {700, 4.0e5, csf, 1.75e6, 500}, r = {650, 4.5e5, csr, 1.8e6, 400};
    assert_int_equal(mlpv_vehicle_half_car(v, MB, PITCH, SPACING, CG, &f, &r, &e), 0);
    assert_int_equal(mlpv_vehicle_set_motion(v, -3, 20, 0, &e), 0);
}

static mlpv_plant *plant_of(mlpv_vehicle *v, int n)
{
    mlpv_error e;
    mlpv_plant *p = NULL;
    assert_int_equal(mlpv_plant_create(beam(), v, n, NULL, 9.81, 0, &p, &e), 0);
    return p;
}

static mlpv_plant *half_car_plant(void)
{
    mlpv_vehicle *v = calloc(1, sizeof *v);
    half_car(v, 1.0e4, 1.2e4);
    return plant_of(v, 1);
}

/* Largest difference of the vehicle matrices A, B, C, D, relative to the largest |entry|. */
static double vehicle_diff(const mlpv_vehicle *a, const mlpv_vehicle *b)
{
    assert_int_equal(a->ns, b->ns);
    assert_int_equal(a->nc, b->nc);
    const double *m[4][2] = {{a->A, b->A}, {a->B, b->B}, {a->C, b->C}, {a->D, b->D}};
    int n[4] = {a->ns * a->ns, a->ns * a->nc, a->nc * a->ns, a->nc * a->nc};
    double d = 0, big = 0;
    for (int k = 0; k < 4; k++)
        for (int i = 0; i < n[k]; i++)
            d = fmax(d, fabs(m[k][0][i] - m[k][1][i])), big = fmax(big, fabs(m[k][0][i]));
    return d / big;
}

static mlpv_plant *closed_with(const mlpv_plant *open, mlpv_susp_law law, int n, const char *const *g,
                               const double *val)
{
    mlpv_error e;
    mlpv_controller k;
    mlpv_controller_init(&k);
    assert_int_equal(mlpv_controller_set_suspension(&k, open, law, 1, n, g, 0, NULL, &e), 0);
    for (int i = 0; i < n; i++) {
        int j = mlpv_controller_find(&k, g[i]);
        assert_true(j >= 0);
        if (val) k.value[j] = val[i];
    }
    mlpv_plant *closed = NULL;
    assert_int_equal(mlpv_synth_close(open, &k, &closed, &e), 0);
    return closed;
}

/* Zero active gains leave a half car exactly as it is (every law: tolerance 0); the
 * passive law at the vehicle's own values rebuilds it from parameters read back from its
 * matrices: equal to 1e-14 relative (the read-back divides, so a few ulps). */
static void test_half_car_zero_gains(void **state)
{
    mlpv_plant *open = half_car_plant();
    const mlpv_vehicle *v0 = &open->veh[0];
    const char *sky[] = {"c_sky"}, *gnd[] = {"c_gnd"}, *cu[] = {"c_u"};
    const char *sf[] = {"front.k_e_tf", "front.k_omega", "rear.k_v_r", "rear.k_e_sf"};
    struct {
        mlpv_susp_law law;
        int n;
        const char *const *g;
    } cases[] = {{MLPV_SUSP_SKYHOOK, 1, sky},
                 {MLPV_SUSP_GROUNDHOOK, 1, gnd},
                 {MLPV_SUSP_BRIDGE_FEEDBACK, 1, cu},
                 {MLPV_SUSP_STATE_FEEDBACK, 4, sf}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        mlpv_plant *cl = closed_with(open, cases[c].law, cases[c].n, cases[c].g, NULL);
        assert_true(vehicle_diff(v0, &cl->veh[0]) == 0);
        mlpv_synth_closed_free(cl);
    }
    const char *pas[] = {"front.suspension_stiffness", "front.suspension_damping",
                         "rear.suspension_stiffness", "rear.suspension_damping"};
    mlpv_error e;
    mlpv_controller k;
    mlpv_controller_init(&k);
    assert_int_equal(mlpv_controller_set_suspension(&k, open, MLPV_SUSP_PASSIVE, 1, 4, pas, 0, NULL, &e), 0);
    const double own[4] = {4.0e5, 1.0e4, 4.5e5, 1.2e4};
    for (int i = 0; i < 4; i++) assert_true(fabs(k.value[i] / own[i] - 1) < 1e-14);
    mlpv_plant *cl = NULL;
    assert_int_equal(mlpv_synth_close(open, &k, &cl, &e), 0);
    double d = vehicle_diff(v0, &cl->veh[0]);
    print_message("half car, passive at its own values: matrices differ by %.3g relative\n", d);
    assert_true(d < 1e-14);
    assert_true(fabs(cl->veh[0].static_share[0] - v0->static_share[0]) < 1e-14);
    mlpv_synth_closed_free(cl);
    /* the suspension strokes of a half car are two output channels */
    mlpv_lpv_channels ch;
    const char *in[] = {"road"}, *out[] = {"susp"};
    assert_int_equal(mlpv_lpv_channels_parse(open, in, 1, out, 1, &ch, &e), 0);
    assert_int_equal(ch.ny, 2);
    assert_string_equal(ch.yname[0], "susp1f");
    assert_string_equal(ch.yname[1], "susp1r");
    assert_int_equal(ch.out_index[1], open->veh_offset[0] + SR);
    mlpv_lpv_channels_clear(&ch);
    /* a key on both axles exists only when they are equal (its own value is then one
     * number): not on this car; on a symmetric one it does, and the two forms together are
     * refused */
    char names[40][MLPV_SYNTH_NAME];
    int nn = mlpv_susp_law_gains(MLPV_SUSP_PASSIVE, v0, names, 40, &e);
    for (int i = 0; i < nn; i++) assert_true(strncmp(names[i], "suspension_", 11) != 0);
    assert_int_equal(nn, 4);
    mlpv_vehicle *sym = calloc(1, sizeof *sym);
    half_car(sym, 1.0e4, 1.0e4);
    mlpv_plant *sp = plant_of(sym, 1);
    nn = mlpv_susp_law_gains(MLPV_SUSP_PASSIVE, &sp->veh[0], names, 40, &e);
    assert_int_equal(nn, 5);
    assert_string_equal(names[0], "suspension_damping");
    const char *both[] = {"suspension_damping", "front.suspension_damping"};
    mlpv_controller_init(&k);
    assert_int_equal(mlpv_controller_set_suspension(&k, sp, MLPV_SUSP_PASSIVE, 1, 2, both, 0, NULL, &e),
                     MLPV_EINVAL);
    assert_non_null(strstr(e.message, "same element"));
    mlpv_plant_free(sp);
    /* an overdamped sprung mass (zeta 1.25) offers stiffness and damping, not frequency */
    mlpv_vehicle od;
    assert_int_equal(mlpv_vehicle_sprung_mass(&od, 1e3, 1e5, 2.5e4, &e), 0);
    nn = mlpv_susp_law_gains(MLPV_SUSP_PASSIVE, &od, names, 40, &e);
    assert_int_equal(nn, 2);
    assert_string_equal(names[0], "stiffness");
    mlpv_vehicle_clear(&od);
    mlpv_plant_free(open);
}

/* Feedback laws against the half-car constructor. State feedback with gains
 * (v_b, omega, v_axle) = dc (1, arm, -1) on each actuator is a damper dc between the axle
 * and the body point above it: the half car built with suspension_damping + dc. Skyhook c
 * is the same without the axle term: state feedback (c, c arm). Tolerance 1e-14 relative
 * (sums of the same products in another order). */
static void test_half_car_laws_against_constructor(void **state)
{
    mlpv_plant *open = half_car_plant();
    const double dc = 3.0e3, a = CG, b = SPACING - CG;
    const char *g[] = {"front.k_v_b", "front.k_omega", "front.k_v_f",
                       "rear.k_v_b",  "rear.k_omega",  "rear.k_v_r"};
    const double damper[] = {dc, dc * a, -dc, dc, -dc * b, -dc};
    mlpv_plant *cl = closed_with(open, MLPV_SUSP_STATE_FEEDBACK, 6, g, damper);
    mlpv_vehicle ref;
    half_car(&ref, 1.0e4 + dc, 1.2e4 + dc);
    double d = vehicle_diff(&ref, &cl->veh[0]);
    print_message("state feedback as a damper: %.3g relative to the constructor's\n", d);
    assert_true(d < 1e-14);
    mlpv_vehicle_clear(&ref);

    const char *sky[] = {"c_sky"};
    const double c = 2.5e4, skyfb[] = {c, c * a, 0, c, -c * b, 0};
    mlpv_plant *s1 = closed_with(open, MLPV_SUSP_SKYHOOK, 1, sky, &c);
    mlpv_plant *s2 = closed_with(open, MLPV_SUSP_STATE_FEEDBACK, 6, g, skyfb);
    d = vehicle_diff(&s1->veh[0], &s2->veh[0]);
    assert_true(d < 1e-14);

    /* The actuator forces of the skyhook: one per axle, -c (v_b + arm omega) */
    mlpv_error e;
    mlpv_controller k;
    mlpv_controller_init(&k);
    assert_int_equal(mlpv_controller_set_suspension(&k, open, MLPV_SUSP_SKYHOOK, 1, 1, sky, 0, NULL, &e), 0);
    k.value[0] = c;
    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    double pts[1] = {10};
    o.points = pts, o.npoints = 1, o.duration = 1.0, o.output_step = 0.01;
    mlpv_sim_result r;
    assert_int_equal(mlpv_simulate(s1, &o, &r, &e), 0);
    double *f = NULL, worst = 0, big = 0;
    int na = 0;
    assert_int_equal(mlpv_synth_actuator_forces(open, &k, s1, &r, &f, &na, &e), 0);
    assert_int_equal(na, 2);
    for (int i = 0; i < r.nt; i++) {
        const double *x = r.x + (size_t)i * r.nx + s1->veh_offset[0];
        double want[2] = {-c * (x[VB] + a * x[OM]), -c * (x[VB] - b * x[OM])};
        for (int j = 0; j < 2; j++)
            worst = fmax(worst, fabs(f[i * 2 + j] - want[j])), big = fmax(big, fabs(want[j]));
    }
    print_message("skyhook actuator forces: peak %.4g N, recomputed to %.3g N\n", big, worst);
    assert_true(big > 10 && worst <= 1e-12 * big);
    free(f);
    mlpv_sim_result_clear(&r);
    mlpv_synth_closed_free(cl), mlpv_synth_closed_free(s1), mlpv_synth_closed_free(s2);
    mlpv_plant_free(open);
}

/* A quarter car whose suspension damper is bilinear: the passive law offers the law's
 * parameters (and no plain suspension_damping), reads them back, and with bump = rebound
 * = c it is the linear quarter car with damping c: the same linear model (tolerance 0:
 * the tangent (c + c)/2 is exact) and a zero correction, so the same crossing. */
static void test_bilinear_parameters(void **state)
{
    mlpv_error e;
    mlpv_law laws[4];
    mlpv_law_linear(&laws[0], 4e5);
    assert_int_equal(mlpv_law_bilinear(&laws[1], 1e4, 3e4, &e), 0);
    mlpv_law_linear(&laws[2], 1.75e6);
    mlpv_law_linear(&laws[3], 1e3);
    mlpv_vehicle *v = calloc(1, sizeof *v);
    assert_int_equal(mlpv_vehicle_quarter_car_laws(v, 4500, 600, laws, 9.81, &e), 0);
    assert_int_equal(mlpv_vehicle_set_motion(v, 0, 20, 0, &e), 0);
    mlpv_plant *open = plant_of(v, 1);
    char names[8][MLPV_SYNTH_NAME];
    int n = mlpv_susp_law_gains(MLPV_SUSP_PASSIVE, &open->veh[0], names, 8, &e);
    assert_int_equal(n, 3);
    assert_string_equal(names[0], "suspension_stiffness");
    assert_string_equal(names[1], "suspension_damping.bump");
    assert_string_equal(names[2], "suspension_damping.rebound");

    const char *g[] = {"suspension_damping.rebound", "suspension_damping.bump"};
    mlpv_controller k;
    mlpv_controller_init(&k);
    assert_int_equal(mlpv_controller_set_suspension(&k, open, MLPV_SUSP_PASSIVE, 1, 2, g, 0, NULL, &e), 0);
    assert_true(k.value[0] == 1e4 && k.value[1] == 3e4); /* law order: bump, rebound */
    const double c = 1.6e4;
    k.value[0] = k.value[1] = c;
    mlpv_plant *cl = NULL;
    assert_int_equal(mlpv_synth_close(open, &k, &cl, &e), 0);
    assert_int_equal(cl->veh[0].nelem, 1);
    mlpv_vehicle *lin = calloc(1, sizeof *lin);
    assert_int_equal(mlpv_vehicle_quarter_car(lin, 4500, 600, 4e5, c, 1.75e6, 1e3, &e), 0);
    assert_int_equal(mlpv_vehicle_set_motion(lin, 0, 20, 0, &e), 0);
    assert_true(vehicle_diff(lin, &cl->veh[0]) == 0);
    mlpv_plant *ref = plant_of(lin, 1);

    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    double pts[1] = {10};
    o.points = pts, o.npoints = 1, o.duration = 1.2, o.output_step = 0.002;
    mlpv_sim_result r1, r2;
    assert_int_equal(mlpv_simulate(cl, &o, &r1, &e), 0);
    assert_int_equal(mlpv_simulate(ref, &o, &r2, &e), 0);
    double worst = 0, peak = 0;
    for (int i = 0; i < r1.nt; i++) worst = fmax(worst, fabs(r1.w[i] - r2.w[i])), peak = fmax(peak, fabs(r2.w[i]));
    print_message("bilinear with equal rates vs linear: w@10 differs by %.3g of its peak\n", worst / peak);
    assert_true(worst <= 1e-6 * peak); /* the two runs step differently: integrator tolerance */

    /* a negative rate is refused with the parameter's name */
    k.value[1] = -5;
    mlpv_plant *bad = NULL;
    assert_int_equal(mlpv_synth_close(open, &k, &bad, &e), MLPV_EINVAL);
    assert_non_null(strstr(e.message, "suspension_damping.rebound"));
    assert_null(bad);
    /* and a law's parameter cannot be scheduled */
    double knots[2] = {0, 10};
    mlpv_controller_init(&k);
    assert_int_equal(mlpv_controller_set_suspension(&k, open, MLPV_SUSP_PASSIVE, 1, 2, g, 2, knots, &e),
                     MLPV_EINVAL);
    mlpv_sim_result_clear(&r1), mlpv_sim_result_clear(&r2);
    mlpv_synth_closed_free(cl);
    mlpv_plant_free(ref), mlpv_plant_free(open);
}

/* Tuning a bilinear damper's bump and rebound rates for the peak dynamic tyre force over
 * a pothole (time domain): the reported objective is a fresh evaluation's, it is no worse
 * than the damper as given, and no point of an independent 5 x 5 grid over the bounds
 * beats it by more than 0.5 % (the tuner has 60 evaluations against the grid's 25). */
static const char *SCENARIO =
    "{\"bridge\": {\"model\": \"simply_supported\", \"length\": 20, \"mass_per_length\": 1e4,\n"
    " \"first_frequency\": 2, \"damping_ratio\": 0.05, \"modes\": 8},\n"
    " \"vehicles\": [{\"model\": \"quarter_car\", \"body_mass\": 4500, \"axle_mass\": 600,\n"
    "   \"suspension_stiffness\": 4e5, \"tyre_stiffness\": 1.75e6, \"tyre_damping\": 1e3,\n"
    "   \"suspension_damping\": {\"law\": \"bilinear\", \"bump\": 1e4, \"rebound\": 3e4},\n"
    "   \"position\": 0, \"speed\": 20}],\n"
    " \"road\": {\"profile\": \"pothole\", \"at\": 10, \"length\": 0.6, \"height\": 0.02,\n"
    "   \"shape\": \"cosine\", \"patch\": 0.24},\n"
    " \"contact\": \"unilateral\",\n"
    " \"simulate\": {\"output_step\": 0.002, \"duration\": 1.3},\n"
    " \"tune\": {\"suspension\": {\"law\": \"passive\", \"bounds\": {\n"
    "     \"suspension_damping.bump\": [2e3, 4e4], \"suspension_damping.rebound\": [2e3, 4e4]}},\n"
    "   \"objective\": {\"type\": \"peak\", \"outputs\": [\"W\"]},\n"
    "   \"grid\": {\"from\": 0, \"to\": 20, \"count\": 3}, \"max_evals\": 60}}\n";

static void test_tune_bilinear_rates(void **state)
{
    mlpv_scenario *sc = NULL;
    mlpv_error e;
    mlpv_status st = mlpv_scenario_parse(SCENARIO, "<test>", NULL, 0, &sc, &e);
    if (st) print_error("%s (%s, line %d)\n", e.message, e.path, e.line);
    assert_int_equal(st, 0);
    mlpv_tune_spec *s = malloc(sizeof *s);
    mlpv_tune_result *r = malloc(sizeof *r);
    assert_int_equal(mlpv_scenario_tune_spec(sc, s, &e), 0);
    assert_int_equal(s->k.np, 2);
    assert_string_equal(s->k.name[1], "suspension_damping.rebound");
    assert_int_equal(mlpv_tune(sc->plant, s, NULL, r, &e), 0);
    mlpv_tune_value v;
    assert_int_equal(mlpv_tune_evaluate(sc->plant, s, r->k.value, &v, &e), 0);
    assert_true(v.objective == r->tuned.objective);
    assert_true(r->tuned.objective <= r->passive.objective);
    double best = INFINITY, bx[2] = {0, 0};
    for (int i = 0; i < 5; i++)
        for (int j = 0; j < 5; j++) {
            double x[2] = {2e3 + 3.8e4 * i / 4, 2e3 + 3.8e4 * j / 4};
            mlpv_tune_value g;
            assert_int_equal(mlpv_tune_evaluate(sc->plant, s, x, &g, &e), 0);
            if (g.objective < best) best = g.objective, bx[0] = x[0], bx[1] = x[1];
        }
    print_message("bilinear rates: peak force %.6g N (bump 1e4, rebound 3e4) -> %.6g N at bump %.4g, "
                  "rebound %.4g (%d evals); best of a 5x5 grid %.6g N at (%.3g, %.3g)\n",
                  r->passive.objective, r->tuned.objective, r->k.value[0], r->k.value[1], r->evals, best,
                  bx[0], bx[1]);
    assert_true(r->tuned.objective <= best * 1.005);
    free(s), free(r);
    mlpv_scenario_free(sc);
}

/* Bounds that cannot be built are refused when the scenario is read, with the line. */
static void test_bad_bounds(void **state)
{
    char *text = malloc(strlen(SCENARIO) + 16);
    const char *at = strstr(SCENARIO, "[2e3, 4e4], \"suspension_damping.rebound\"");
    assert_non_null(at);
    size_t pre = (size_t)(at - SCENARIO);
    memcpy(text, SCENARIO, pre);
    strcpy(text + pre, "[-2e3, 4e4]");
    strcat(text, at + strlen("[2e3, 4e4]"));
    mlpv_scenario *sc = NULL;
    mlpv_error e;
    assert_int_equal(mlpv_scenario_parse(text, "<test>", NULL, 0, &sc, &e), MLPV_ESCENARIO);
    print_message("%s (line %d)\n", e.message, e.line);
    assert_non_null(strstr(e.message, "its lower bound"));
    assert_non_null(strstr(e.message, "suspension_damping.bump"));
    assert_int_equal(e.line, 12);
    free(text);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_half_car_zero_gains),
        cmocka_unit_test(test_half_car_laws_against_constructor),
        cmocka_unit_test(test_bilinear_parameters),
        cmocka_unit_test(test_tune_bilinear_rates),
        cmocka_unit_test(test_bad_bounds),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
