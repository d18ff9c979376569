/* Synthesis: closing laws around the plant, and a tuning whose optimum is known in closed
 * form (Den Hartog's tuned-mass damper). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mlpv/synth.h"
#include "synth_plants.h"

static void frozen(const mlpv_plant *p, double t, mlpv_mat *A)
{
    double zeta[8], zd[8];
    mlpv_error e;
    mlpv_plant_contacts(p, t, zeta, zd);
    assert_int_equal(mlpv_plant_frozen(p, zeta, zd, A, NULL, NULL, &e), 0);
}

/* Zero gains (state feedback on every state, velocity feedback of the structure) close to
 * exactly the open loop: the law adds 0 / m to the matrices and the controller's -0 force
 * is skipped, so the frozen matrices are equal entry for entry (tolerance 0) and so are
 * the simulated histories (the same floating-point operations in the same order). */
static void test_zero_gains_are_open_loop(void **state)
{
    mlpv_plant *open = synth_test_quarter_cars();
    mlpv_error e;
    mlpv_controller k;
    mlpv_controller_init(&k);
    const char *g[] = {"k_e_t", "k_e_s", "k_v_b", "k_v_a"};
    assert_int_equal(mlpv_controller_set_suspension(&k, open, MLPV_SUSP_STATE_FEEDBACK, 0, 4, g, 0, NULL, &e), 0);
    assert_int_equal(k.np, 8);
    assert_string_equal(k.name[5], "k_e_s.2");
    assert_int_equal(mlpv_controller_set_structure(&k, open, MLPV_STRUCT_VELOCITY_FEEDBACK, 0, 10, 10, &e), 0);
    mlpv_plant *closed = NULL;
    assert_int_equal(mlpv_synth_close(open, &k, &closed, &e), 0);
    assert_int_equal(closed->nx, open->nx);
    for (double t = 0; t < 1.6; t += 0.37) {
        mlpv_mat Ao, Ac;
        frozen(open, t, &Ao);
        frozen(closed, t, &Ac);
        for (int j = 0; j < Ao.cols; j++)
            for (int i = 0; i < Ao.rows; i++) assert_true(MLPV_AT(&Ao, i, j) == MLPV_AT(&Ac, i, j));
        mlpv_mat_clear(&Ao), mlpv_mat_clear(&Ac);
    }
    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    double pts[1] = {10};
    o.points = pts, o.npoints = 1, o.duration = 1.5, o.output_step = 0.01;
    mlpv_sim_result ro, rc;
    assert_int_equal(mlpv_simulate(open, &o, &ro, &e), 0);
    assert_int_equal(mlpv_simulate(closed, &o, &rc, &e), 0);
    assert_int_equal(ro.nt, rc.nt);
    double worst = 0;
    for (int i = 0; i < ro.nt; i++) worst = fmax(worst, fabs(ro.w[i] - rc.w[i]));
    print_message("zero gains: simulated w@10 differs by %.3g m\n", worst);
    assert_true(worst == 0);
    mlpv_sim_result_clear(&ro), mlpv_sim_result_clear(&rc);
    mlpv_synth_closed_free(closed);
    mlpv_plant_free(open);
}

/* Den Hartog (tests/support/synth_plants.c): the fixed-point bound and his tuning. */
#define MU SYNTH_TEST_MU
static void test_den_hartog(void **state)
{
    mlpv_plant *p = synth_test_den_hartog_plant();
    mlpv_error e;
    mlpv_tune_spec *s = malloc(sizeof *s);
    mlpv_tune_result *r = malloc(sizeof *r);
    const char *g[] = {"frequency", "damping_ratio"};
    synth_test_den_hartog_spec(s, p, 2, g);
    assert_int_equal(mlpv_tune(p, s, NULL, r, &e), 0);
    double bound = synth_test_den_hartog_bound();
    double f = r->k.value[0] / 2.0, z = r->k.value[1];
    double fdh = 1 / (1 + MU), zdh = sqrt(3 * MU / (8 * pow(1 + MU, 3)));
    print_message("Den Hartog mu=%.2f: Hinf %.6g = %.6f x fixed-point height; f %.5f (DH %.5f), "
                  "zeta %.5f (DH %.5f), %d evaluations, %s\n",
                  MU, r->tuned.objective, r->tuned.objective / bound, f, fdh, z, zdh, r->evals,
                  r->algorithm);
    assert_true(r->tuned.objective >= bound * (1 - 1e-6));
    assert_true(r->tuned.objective <= bound * 1.01);
    assert_true(fabs(f - fdh) < 0.01 * fdh);
    assert_true(fabs(z - zdh) < 0.15 * zdh);
    free(s), free(r);
    mlpv_plant_free(p);
}

/* Damping only, the frequency fixed at Den Hartog's f = 1/(1+mu): the two fixed points are
 * then equally high, every damping gives a norm at or above sqrt(1 + 2/mu) x static, and
 * the best damping reaches it to within the peaks' offset from the fixed points (measured
 * 0.1 %; 0.5 % allowed). The optimal ratio is compared with Den Hartog's formula with 10 %:
 * his value comes from equal slopes at the fixed points, an approximation (Brock's
 * sqrt(3 mu / (8 (1 + mu))) = 0.134 is the textbook refinement, ~5 % above). */
static void test_den_hartog_damping_only(void **state)
{
    mlpv_plant *p = synth_test_den_hartog_plant();
    mlpv_error e;
    mlpv_tune_spec *s = malloc(sizeof *s);
    mlpv_tune_result *r = malloc(sizeof *r);
    const char *g[] = {"damping_ratio"};
    synth_test_den_hartog_spec(s, p, 1, g);
    assert_int_equal(mlpv_tune(p, s, NULL, r, &e), 0);
    double bound = synth_test_den_hartog_bound();
    double z = r->k.value[0], zdh = sqrt(3 * MU / (8 * pow(1 + MU, 3)));
    print_message("damping only at f = 1/(1+mu): Hinf %.6f x fixed-point height, zeta %.5f (DH %.5f)\n",
                  r->tuned.objective / bound, z, zdh);
    assert_true(r->tuned.objective >= bound * (1 - 1e-6));
    assert_true(r->tuned.objective <= bound * 1.005);
    assert_true(fabs(z - zdh) < 0.10 * zdh);
    /* every damping is at or above the bound: the fixed points do not move */
    for (double zz = 0.03; zz < 0.5; zz *= 1.7) {
        mlpv_tune_value v;
        assert_int_equal(mlpv_tune_evaluate(p, s, &zz, &v, &e), 0);
        assert_true(v.objective >= bound * (1 - 1e-6));
    }
    free(s), free(r);
    mlpv_plant_free(p);
}

/* Skyhook on a quarter car moves c_sky / m_b onto the body-velocity diagonal and
 * c_sky / m_a into the axle row, nothing else (exact: the same division). A schedule at the
 * midpoint of two knots equals the unscheduled law at the mean gain, and before the first
 * knot its first value (the matrices are affine in c_sky; 1e-13 relative, as in
 * test_control.c). */
static void test_skyhook_and_schedule(void **state)
{
    mlpv_plant *open = synth_test_quarter_cars();
    mlpv_error e;
    const char *g[] = {"c_sky"};
    mlpv_controller k, ks;
    mlpv_controller_init(&k), mlpv_controller_init(&ks);
    assert_int_equal(mlpv_controller_set_suspension(&k, open, MLPV_SUSP_SKYHOOK, 0, 1, g, 0, NULL, &e), 0);
    k.value[0] = 8e3, k.value[1] = 4e3; /* vehicle 2, 12 m behind, sits before the knots */
    double knots[2] = {0, 20};
    assert_int_equal(mlpv_controller_set_suspension(&ks, open, MLPV_SUSP_SKYHOOK, 1, 1, g, 2, knots, &e), 0);
    assert_string_equal(ks.name[1], "c_sky@20");
    ks.value[0] = 4e3, ks.value[1] = 12e3;
    mlpv_plant *c1 = NULL, *c2 = NULL;
    assert_int_equal(mlpv_synth_close(open, &k, &c1, &e), 0);
    assert_int_equal(mlpv_synth_close(open, &ks, &c2, &e), 0);
    const mlpv_vehicle *vo = &open->veh[0], *vc = &c1->veh[0];
    for (int j = 0; j < 4; j++)
        for (int i = 0; i < 4; i++) {
            double want = vo->A[i + 4 * j] - (i == 2 && j == 2 ? 8e3 / 4000 : 0) + (i == 3 && j == 2 ? 8e3 / 500 : 0);
            assert_true(vc->A[i + 4 * j] == want);
        }
    /* t = 0.5 s: vehicle 1 at 10 m, midway between the knots; vehicle 2 at -2 m */
    mlpv_mat A1, A2;
    frozen(c1, 0.5, &A1);
    frozen(c2, 0.5, &A2);
    double worst = 0, scale = mlpv_mat_maxabs(&A1);
    for (int j = 0; j < A1.cols; j++)
        for (int i = 0; i < A1.rows; i++) worst = fmax(worst, fabs(MLPV_AT(&A1, i, j) - MLPV_AT(&A2, i, j)) / scale);
    print_message("skyhook schedule at the knots' midpoint: off the mean gain by %.2e\n", worst);
    assert_true(worst < 1e-13);
    double gm;
    mlpv_controller_gains_at(&ks, 0, 10, &gm);
    assert_true(fabs(gm - 8e3) < 1e-9);
    mlpv_mat_clear(&A1), mlpv_mat_clear(&A2);
    mlpv_synth_closed_free(c1), mlpv_synth_closed_free(c2);
    mlpv_plant_free(open);
}

/* A constrained tuning (skyhook per vehicle + velocity feedback, abscissa and force
 * limits): the reported objective and constraint values are a fresh evaluation at the
 * reported parameters (equal to the last bit: the evaluation is deterministic), and the
 * constraints hold there. */
static void test_reported_values_and_constraints(void **state)
{
    mlpv_plant *open = synth_test_quarter_cars();
    mlpv_error e;
    mlpv_tune_spec *s = malloc(sizeof *s);
    mlpv_tune_result *r = malloc(sizeof *r);
    mlpv_tune_spec_default(s, open);
    const char *g[] = {"c_sky"};
    assert_int_equal(mlpv_controller_set_suspension(&s->k, open, MLPV_SUSP_SKYHOOK, 0, 1, g, 0, NULL, &e), 0);
    assert_int_equal(mlpv_controller_set_structure(&s->k, open, MLPV_STRUCT_VELOCITY_FEEDBACK, 0, 10, 10, &e), 0);
    assert_int_equal(s->k.np, 3);
    s->lo[0] = s->lo[1] = s->lo[2] = 0;
    s->hi[0] = s->hi[1] = 4e4, s->hi[2] = 1e6;
    snprintf(s->inputs[0], 32, "road");
    s->npos = 5, s->from = 0, s->to = 30;
    s->has_abscissa = 1, s->abscissa_max = -0.3;
    s->has_force = 1, s->force_max = 2e4;
    s->max_evals = 40;
    double pts[1] = {10};
    s->sim.points = pts, s->sim.npoints = 1, s->sim.output_step = 0.005;
    assert_int_equal(mlpv_tune(open, s, NULL, r, &e), 0);
    mlpv_tune_value v;
    assert_int_equal(mlpv_tune_evaluate(open, s, r->k.value, &v, &e), 0);
    print_message("constrained: hinf %.6g -> %.6g, abscissa %.4f (<= -0.3), force %.4g N (<= 2e4), %d evals, %s\n",
                  r->passive.objective, v.objective, v.abscissa, v.force, r->evals, r->algorithm);
    assert_true(v.objective == r->tuned.objective);
    assert_true(v.abscissa == r->tuned.abscissa && v.force == r->tuned.force);
    assert_true(v.feasible && v.abscissa <= -0.3 && v.force <= 2e4);
    assert_true(r->evals <= 40);
    assert_true(v.objective <= r->passive.objective);
    free(s), free(r);
    mlpv_plant_free(open);
}

/* The exported C header compiles on its own (cc -std=c11 -Wall -Wextra -Werror) and
 * evaluates to the knot values at the knots, their mean halfway, and the end values outside
 * (printed with %.17g: exact round trip, compared to 1e-15 relative). */
static void test_exported_header(void **state)
{
    if (system("command -v cc >/dev/null 2>&1") != 0) {
        print_message("no cc: the header is not compiled\n");
        skip();
    }
    mlpv_schedule *s = calloc(1, sizeof *s);
    s->nknots = 3, s->ngain = 2;
    double kn[3] = {0, 10, 20}, val[6] = {1e4, -3.5, 2e4, 0.25, 5e3, 7};
    memcpy(s->knots, kn, sizeof kn), memcpy(s->values, val, sizeof val);
    snprintf(s->gain[0], MLPV_SYNTH_NAME, "c_sky"), snprintf(s->gain[1], MLPV_SYNTH_NAME, "gain");
    mlpv_error e;
    assert_int_equal(mlpv_schedule_write(s, "synth_sched/schedule.h", &e), 0);
    FILE *f = fopen("synth_sched/main.c", "w");
    assert_non_null(f);
    fputs("#include \"schedule.h\"\n#include <stdio.h>\nint main(void)\n{\n"
          "    double x[] = {-1, 0, 5, 10, 20, 99}, g[2];\n"
          "    for (int i = 0; i < 6; i++) {\n        gain_schedule_eval(x[i], g);\n"
          "        printf(\"%.17g %.17g\\n\", g[0], g[1]);\n    }\n    return 0;\n}\n", f);
    fclose(f);
    int rc = system("cc -std=c11 -Wall -Wextra -Werror -o synth_sched/eval synth_sched/main.c 2>synth_sched/cc.err "
                    "&& synth_sched/eval >synth_sched/out.txt");
    assert_int_equal(rc, 0);
    f = fopen("synth_sched/out.txt", "r");
    assert_non_null(f);
    double x[6] = {-1, 0, 5, 10, 20, 99};
    for (int i = 0; i < 6; i++) {
        double a, b, want[2];
        assert_int_equal(fscanf(f, "%lf %lf", &a, &b), 2);
        mlpv_schedule_eval(s, x[i], want);
        assert_true(fabs(a - want[0]) <= 1e-15 * fabs(want[0]) && fabs(b - want[1]) <= 1e-15 * fabs(want[1]));
    }
    fclose(f);
    double mid[2];
    mlpv_schedule_eval(s, 5, mid);
    assert_true(fabs(mid[0] - 1.5e4) < 1e-9 && fabs(mid[1] - (-1.625)) < 1e-15);
    free(s);
    /* leave nothing behind (the test may be run from any directory) */
    const char *files[] = {"schedule.h", "main.c", "eval", "cc.err", "out.txt"};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        char path[64];
        snprintf(path, sizeof path, "synth_sched/%s", files[i]);
        remove(path);
    }
    remove("synth_sched");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_zero_gains_are_open_loop),
        cmocka_unit_test(test_den_hartog),
        cmocka_unit_test(test_den_hartog_damping_only),
        cmocka_unit_test(test_skyhook_and_schedule),
        cmocka_unit_test(test_reported_values_and_constraints),
        cmocka_unit_test(test_exported_header),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
