/* Unilateral contact: a hard, light quarter car over a pothole loses contact. The contact
 * force must never be negative and the vehicle's energy balance must close. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <stdlib.h>

#include "mlpv/sim.h"

static const double MB = 400, MA = 60, KS = 4e5, CS = 2e3, KT = 2e6, G = 9.81;

/* A cosine pothole (smooth slope, so the trapezoidal power sums below converge as dt^2)
 * on the rigid approach road (x = -20..-19), so the energy exchanged is
 * the road's work on the tyre alone, and the bridge is left out of the account. */
static mlpv_plant *make_plant(double depth, double patch)
{
    mlpv_error e;
    mlpv_continuum *c = NULL;
    double z = 0.05;
    assert_int_equal(mlpv_continuum_simply_supported(20, 1e4, 0, 2, &z, 1, 4, &c, &e), 0);
    mlpv_vehicle *v = calloc(1, sizeof *v);
    assert_non_null(v);
    assert_int_equal(mlpv_vehicle_quarter_car(v, MB, MA, KS, CS, KT, 0.0, &e), 0);
    assert_int_equal(mlpv_vehicle_set_motion(v, -25, 20, 0, &e), 0);
    mlpv_road *r = NULL;
    assert_int_equal(mlpv_road_create(patch, &r, &e), 0);
    assert_int_equal(mlpv_road_add_bump(r, -20, 1.0, depth, -1, MLPV_SHAPE_COSINE, &e), 0);
    mlpv_plant *p = NULL;
    assert_int_equal(mlpv_plant_create(c, v, 1, r, G, MLPV_CONTACT_UNILATERAL, &p, &e), 0);
    return p;
}

/* E = kinetic + gravity (z down) + spring energy of the suspension and, in contact, the
 * tyre (tyre damping is 0, so the tyre's compression is 0 at lift-off and touchdown:
 * the energy is continuous). dE/dt = -c_s (v_b - v_a)^2 - W u', u' the road's velocity
 * under the tyre (down). z_a = u + e_t, z_b = z_a + e_s with u = -h_p. */
static void test_pothole_liftoff_energy(void **state)
{
    mlpv_plant *p = make_plant(0.04, 0.24);
    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    o.duration = 1.0;
    o.output_step = 2e-5;
    o.rtol = 1e-9;
    mlpv_sim_result r;
    mlpv_error e;
    assert_int_equal(mlpv_simulate(p, &o, &r, &e), 0);
    print_message("lift-offs %ld, touchdowns %ld, steps %ld\n", r.stats.liftoffs, r.stats.touchdowns,
                  r.stats.steps);
    assert_true(r.stats.liftoffs >= 1);
    assert_true(r.stats.touchdowns >= 1);
    double s0t = (MB + MA) * G / KT, s0s = MB * G / KS;
    double E0 = 0, diss = 0, work = 0, scale = 0, prev_pw = 0, prev_pd = 0, Wmin = INFINITY;
    int flight_rows = 0;
    for (int i = 0; i < r.nt; i++) {
        const double *x = r.x + (size_t)i * r.nx;
        int ns = p->ns;
        double et = x[ns], es = x[ns + 1], vb = x[ns + 2], va = x[ns + 3];
        double W = r.W[i], zeta = r.zeta[i], h, dh;
        mlpv_road_eval(p->road, zeta, &h, &dh);
        double za = -h + et, zb = za + es;
        int in = r.contact[i];
        if (!in) flight_rows++, assert_true(W == 0.0);
        Wmin = fmin(Wmin, W);
        double dt = i ? r.t[i] - r.t[i - 1] : 0;
        double E = 0.5 * MB * vb * vb + 0.5 * MA * va * va - MB * G * zb - MA * G * za +
                   0.5 * KS * (s0s + es) * (s0s + es) + (in ? 0.5 * KT * (s0t + et) * (s0t + et) : 0);
        double udot = -20 * dh; /* u = -h_p(zeta), zeta' = 20 m/s */
        double pw = W * udot, pd = CS * (vb - va) * (vb - va);
        if (i == 0) E0 = E;
        else work += 0.5 * dt * (pw + prev_pw), diss += 0.5 * dt * (pd + prev_pd);
        scale += fabs(pw) * dt;
        prev_pw = pw, prev_pd = pd;
        if (i == r.nt - 1) {
            double imbalance = (E - E0) + diss + work;
            print_message("energy: change %.6g J, dissipated %.6g J, road work %.6g J, imbalance "
                          "%.3e of the work exchanged (%.6g J); min W %.3g N, %d rows in flight\n",
                          E - E0, diss, -work, imbalance / scale, scale, Wmin, flight_rows);
            /* trapezoidal sums over 2e-5 s steps: O(dt^2) on smooth stretches, and the
             * events (force kinks) cost O(dt^2) each too; measured 3e-7. 1e-4 leaves room
             * and still fails for any missing or doubled force term (those are O(1)). */
            assert_true(fabs(imbalance) < 1e-4 * scale);
        }
    }
    assert_true(Wmin >= 0.0);
    assert_true(flight_rows > 0);
    mlpv_sim_result_clear(&r);
    mlpv_plant_free(p);
}

/* A shallow pothole never unloads the tyre: unilateral and bilateral runs are identical. */
static void test_shallow_pothole_stays_in_contact(void **state)
{
    mlpv_plant *p = make_plant(0.002, 0.24);
    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    o.duration = 1.0;
    mlpv_sim_result r, rb;
    mlpv_error e;
    assert_int_equal(mlpv_simulate(p, &o, &r, &e), 0);
    assert_int_equal(r.stats.liftoffs, 0);
    p->contact = MLPV_CONTACT_BILATERAL;
    assert_int_equal(mlpv_simulate(p, &o, &rb, &e), 0);
    for (int i = 0; i < r.nt; i++) assert_true(r.W[i] == rb.W[i]);
    mlpv_sim_result_clear(&r);
    mlpv_sim_result_clear(&rb);
    mlpv_plant_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pothole_liftoff_energy),
        cmocka_unit_test(test_shallow_pothole_stays_in_contact),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
