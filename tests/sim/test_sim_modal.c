/* The exact modal solution of moving forces (src/sim/sim_modal.c) against a second
 * formulation: CVODE's Adams at rtol 1e-11 on the same plant (test_rail_validation.c checks
 * both against the closed form on a simply supported span). Here what the closed form
 * cannot reach:
 *   (a) a 3-span continuous beam (exact non-sine modes) under the first 8 axles of
 *       HSLM-A5 as forces, one force braking to rest on the span (a kink of the input),
 *       rows every 2 ms;
 *   (b) the same with rows every 50 ms, 21 modal steps per row (the step is cut so the
 *       train moves (L / N) / 16 in one);
 *   (c) mlpv_simulate_into reuses a result and gives the same rows bit for bit;
 *   (d) when it applies: vehicles with states or a contact feed-through (a velocity
 *       feedback actuator) go to CVODE under AUTO, and MODAL is refused for them.
 * Tolerances: the reference's own error is estimated by rtol 1e-10 against 1e-11 (printed:
 * 7e-10 in w, 6e-8 in a; it falls ~10x per decade, so the 1e-11 run is right to ~1e-9 and
 * ~1e-8). The modal solution must be within 1e-8 of the peak in w and 1e-6 in a over the
 * whole history: 100x below CVODE's default pointwise 1e-4 and 1e-3 (test_rail_validation),
 * and above what the input's interpolation leaves (degree 5 over steps in which the train
 * moves (L / N) / 16: measured w 7e-11, a 8e-9 with 2 ms rows, w 1.1e-9, a 8.9e-8 with 50
 * ms rows cut into 8.3 ms steps). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mlpv/sim.h"

static const double G = 9.81;

/* 3 x 15 m continuous beam, 12 t/m, EI 8e9 N m^2, 2 % damping, 6 modes (5.7 to 27 Hz);
 * HSLM-A5's power car and first coach (its first 8 axles) at v; a 100 kN force braking
 * from v to rest 30 m on (on the middle span) if brake. */
static mlpv_plant *plant(double v, int brake)
{
    mlpv_error e;
    mlpv_continuum *c = NULL;
    const double spans[3] = {15, 15, 15}, EI = 8e9, mu = 1.2e4, z = 0.02;
    assert_int_equal(mlpv_continuum_continuous(3, spans, &EI, 1, &mu, 1, &z, 1, 6, &c, &e), 0);
    mlpv_vehicle *veh = calloc(2, sizeof *veh);
    assert_non_null(veh);
    double off[MLPV_HSLM_MAX_AXLES], load[MLPV_HSLM_MAX_AXLES];
    int n = mlpv_hslm_a(5, off, load) > 8 ? 8 : 0;
    assert_int_equal(mlpv_vehicle_train(&veh[0], n, off, load, G, NULL, &e), 0);
    assert_int_equal(mlpv_vehicle_set_motion(&veh[0], 0, v, 0, &e), 0);
    int nv = 1;
    if (brake) {
        assert_int_equal(mlpv_vehicle_force(&veh[1], 1e5 / G, &e), 0);
        assert_int_equal(mlpv_vehicle_set_motion(&veh[1], 0, v, -v * v / (2 * 30.0), &e), 0);
        nv = 2;
    }
    mlpv_plant *p = NULL;
    mlpv_status st = mlpv_plant_create(c, veh, nv, NULL, G, MLPV_CONTACT_BILATERAL, &p, &e);
    if (st) print_error("plant: %s\n", e.message);
    assert_int_equal(st, 0);
    return p;
}

static void run(const mlpv_plant *p, double dur, double step, mlpv_sim_method m, double rtol,
                mlpv_sim_result *r)
{
    static const double pts[3] = {7.5, 22.5, 37.5};
    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    o.points = pts, o.npoints = 3, o.duration = dur, o.output_step = step;
    o.method = m, o.rtol = rtol;
    mlpv_error e;
    memset(r, 0, sizeof *r);
    mlpv_status st = mlpv_simulate(p, &o, r, &e);
    if (st) print_error("simulate: %s\n", e.message);
    assert_int_equal(st, 0);
}

/* The largest difference of w and of a over all rows and points, relative to the peaks of b. */
static void diff(const mlpv_sim_result *a, const mlpv_sim_result *b, double *ew, double *ea)
{
    assert_int_equal(a->nt, b->nt);
    double pw = 0, pa = 0, dw = 0, da = 0;
    for (size_t i = 0; i < (size_t)a->nt * a->npoints; i++) {
        assert_true(a->t[i / a->npoints] == b->t[i / a->npoints]);
        pw = fmax(pw, fabs(b->w[i])), pa = fmax(pa, fabs(b->a[i]));
        dw = fmax(dw, fabs(a->w[i] - b->w[i])), da = fmax(da, fabs(a->a[i] - b->a[i]));
    }
    *ew = dw / pw, *ea = da / pa;
}

static void check(double step)
{
    const double v = 200 / 3.6;
    mlpv_plant *p = plant(v, 1);
    double dur = mlpv_sim_default_duration(p);
    mlpv_sim_result ref, ref10, mod;
    run(p, dur, step, MLPV_SIM_ADAMS, 1e-11, &ref);
    run(p, dur, step, MLPV_SIM_ADAMS, 1e-10, &ref10);
    run(p, dur, step, MLPV_SIM_AUTO, 0, &mod);
    assert_int_equal(mod.stats.method, MLPV_SIM_MODAL);
    assert_int_equal(ref.stats.method, MLPV_SIM_ADAMS);
    double rw, ra, ew, ea;
    diff(&ref10, &ref, &rw, &ra);
    diff(&mod, &ref, &ew, &ea);
    print_message("rows every %g s (%d rows, %ld modal steps, %ld Adams steps at 1e-11): Adams "
                  "1e-10 vs 1e-11: w %.2e, a %.2e; modal vs Adams 1e-11: w %.2e, a %.2e\n",
                  step, mod.nt, mod.stats.steps, ref.stats.steps, rw, ra, ew, ea);
    assert_true(ew <= 1e-8);
    assert_true(ea <= 1e-6);
    /* the static forces and positions are the plant's, whichever solver ran */
    for (size_t i = 0; i < (size_t)mod.nt * mod.ncontacts; i++) {
        assert_true(mod.W[i] == ref.W[i]);
        assert_true(mod.zeta[i] == ref.zeta[i]);
        assert_int_equal(mod.contact[i], 1);
    }
    mlpv_sim_result_clear(&ref), mlpv_sim_result_clear(&ref10), mlpv_sim_result_clear(&mod);
    mlpv_plant_free(p);
}

static void test_continuous_beam_braking(void **state)
{
    (void)state;
    check(0.002);
}

static void test_coarse_rows(void **state)
{
    (void)state;
    check(0.05);
}

static void test_into_reuses(void **state)
{
    (void)state;
    mlpv_plant *p = plant(60, 0);
    mlpv_sim_result a, b;
    run(p, 3, 0.002, MLPV_SIM_AUTO, 0, &a);
    static const double pts[3] = {7.5, 22.5, 37.5};
    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    o.points = pts, o.npoints = 3, o.duration = 3, o.output_step = 0.002;
    mlpv_error e;
    memset(&b, 0, sizeof b);
    for (int k = 0; k < 2; k++) assert_int_equal(mlpv_simulate_into(p, &o, &b, &e), 0);
    assert_int_equal(a.nt, b.nt);
    assert_memory_equal(a.w, b.w, (size_t)a.nt * 3 * sizeof(double));
    assert_memory_equal(a.a, b.a, (size_t)a.nt * 3 * sizeof(double));
    assert_memory_equal(a.x, b.x, (size_t)a.nt * a.nx * sizeof(double));
    mlpv_sim_result_clear(&a), mlpv_sim_result_clear(&b);
    mlpv_plant_free(p);
}

static void test_when_it_applies(void **state)
{
    (void)state;
    mlpv_error e;
    /* a sprung mass has states */
    mlpv_continuum *c = NULL;
    double z = 0.02;
    assert_int_equal(mlpv_continuum_simply_supported(20, 1e4, 0, 3, &z, 1, 4, &c, &e), 0);
    mlpv_vehicle *veh = calloc(2, sizeof *veh);
    assert_non_null(veh);
    assert_int_equal(mlpv_vehicle_sprung_mass_freq(&veh[0], 2e4, 4, 0.1, &e), 0);
    assert_int_equal(mlpv_vehicle_set_motion(&veh[0], 0, 20, 0, &e), 0);
    mlpv_plant *p = NULL;
    assert_int_equal(mlpv_plant_create(c, veh, 1, NULL, G, MLPV_CONTACT_BILATERAL, &p, &e), 0);
    mlpv_sim_result r;
    run(p, 1.5, 0.01, MLPV_SIM_AUTO, 0, &r);
    assert_int_not_equal(r.stats.method, MLPV_SIM_MODAL);
    mlpv_sim_result_clear(&r);
    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    o.method = MLPV_SIM_MODAL;
    memset(&r, 0, sizeof r);
    assert_int_equal(mlpv_simulate(p, &o, &r, &e), MLPV_EINVAL);
    assert_non_null(strstr(e.message, "modal"));
    mlpv_plant_free(p);

    /* a force and a velocity-feedback actuator: no states, but a force from the motion */
    c = NULL;
    assert_int_equal(mlpv_continuum_simply_supported(20, 1e4, 0, 3, &z, 1, 4, &c, &e), 0);
    veh = calloc(2, sizeof *veh);
    assert_non_null(veh);
    assert_int_equal(mlpv_vehicle_force(&veh[0], 2e4, &e), 0);
    assert_int_equal(mlpv_vehicle_set_motion(&veh[0], 0, 20, 0, &e), 0);
    assert_int_equal(mlpv_vehicle_controller(&veh[1], 0, NULL, NULL, NULL, 1e5, 10, 10, &e), 0);
    p = NULL;
    assert_int_equal(mlpv_plant_create(c, veh, 2, NULL, G, MLPV_CONTACT_BILATERAL, &p, &e), 0);
    assert_int_equal(p->nx, p->ns);
    run(p, 1.5, 0.01, MLPV_SIM_AUTO, 0, &r);
    assert_int_not_equal(r.stats.method, MLPV_SIM_MODAL);
    mlpv_sim_result_clear(&r);
    mlpv_plant_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_continuous_beam_braking),
        cmocka_unit_test(test_coarse_rows),
        cmocka_unit_test(test_into_reuses),
        cmocka_unit_test(test_when_it_applies),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
