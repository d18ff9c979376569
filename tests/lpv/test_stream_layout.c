/* Periodic streams: the layout (how many copies, which way), the linear dynamics the
 * integration takes from the plant, multi-contact vehicles against a long simulation, an
 * unstable stream, stream.csv and stream.gp, and bad input. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "mlpv/sim.h"
#include "mlpv/stream.h"

static const double L = 20, G = 9.81;
static const mlpv_axle FRONT = {700, 4e5, 1e4, 1.75e6, 500};
static const mlpv_axle REAR = {900, 6e5, 1.4e4, 2.2e6, 800};

/* kind 0: force, 1: half car (axles 4.5 m apart), 2: negative damper (state space, D > 0) */
static mlpv_plant *make_plant(int kind, double speed, double zeta, int modes)
{
    mlpv_error e;
    mlpv_continuum *c = NULL;
    assert_int_equal(mlpv_continuum_simply_supported(L, 1e4, 0, 2, &zeta, 1, modes, &c, &e), 0);
    mlpv_vehicle *v = calloc(1, sizeof *v);
    assert_non_null(v);
    if (kind == 0) {
        assert_int_equal(mlpv_vehicle_force(v, 3e4, &e), 0);
    } else if (kind == 1) {
        assert_int_equal(mlpv_vehicle_half_car(v, 1.2e4, 5e4, 4.5, 1.8, &FRONT, &REAR, &e), 0);
    } else {
        double D = 1e6, off = 0, share = 1; /* pushes with the bridge's velocity */
        assert_int_equal(
            mlpv_vehicle_state_space(v, 0, 1, NULL, NULL, NULL, &D, &off, 1e4, &share, &e), 0);
    }
    assert_int_equal(mlpv_vehicle_set_motion(v, speed > 0 ? 0 : L, speed, 0, &e), 0);
    mlpv_plant *p = NULL;
    assert_int_equal(mlpv_plant_create(c, v, 1, NULL, G, MLPV_CONTACT_BILATERAL, &p, &e), 0);
    return p;
}

/* K = ceil((L + a) / spacing): the copies that can touch the span within one period.
 * Integers: exact. */
static void test_vehicle_count(void **state)
{
    (void)state;
    mlpv_plant *f = make_plant(0, 30, 0.05, 2), *h = make_plant(1, 30, 0.05, 2);
    assert_int_equal(mlpv_stream_vehicles(f, 15), 2);
    assert_int_equal(mlpv_stream_vehicles(f, 10), 2); /* copy 2 would only arrive at L */
    assert_int_equal(mlpv_stream_vehicles(f, 5), 4);
    assert_int_equal(mlpv_stream_vehicles(f, 40), 1);
    assert_int_equal(mlpv_stream_vehicles(h, 10), 3); /* 24.5 m of road touch the span */
    assert_int_equal(mlpv_stream_vehicles(h, 24.5), 1);
    assert_int_equal(mlpv_stream_vehicles(h, 0), 0);
    mlpv_plant *q = NULL;
    mlpv_error e;
    assert_int_equal(mlpv_stream_plant(h, 10, 25, 3, 1, &q, &e), 0);
    assert_int_equal(q->nveh, 3);
    assert_int_equal(q->nx, 4 + 3 * 8);
    for (int k = 0; k < 3; k++) { /* ahead of the entry, all at 25 m/s, no road */
        assert_true(q->veh[k].position == 10.0 * k && q->veh[k].speed == 25);
    }
    assert_null(q->road);
    mlpv_plant_free(q);
    mlpv_plant_free(f), mlpv_plant_free(h);
}

/* The integration takes A(t) from mlpv_plant_jacobian and b(t) from the right-hand side
 * at x = 0: the stream plant must be exactly linear, rhs(x) = A x + b. Rounding only:
 * 1e-10 of the largest term. */
static void test_jacobian_is_the_rhs(void **state)
{
    (void)state;
    mlpv_plant *h = make_plant(1, 25, 0.05, 6), *q = NULL;
    mlpv_error e;
    assert_int_equal(mlpv_stream_plant(h, 10, 25, 3, 1, &q, &e), 0);
    int nx = q->nx;
    double *J = malloc((size_t)nx * nx * sizeof *J), *x = malloc(nx * sizeof *x);
    double *f = malloc(nx * sizeof *f), *b = calloc(nx, sizeof *b), *z = calloc(nx, sizeof *z);
    mlpv_plant_work *w = NULL;
    assert_int_equal(mlpv_plant_work_create(q, &w, &e), 0);
    srand(7);
    for (int i = 0; i < nx; i++)
        x[i] = (rand() / (double)RAND_MAX - 0.5) * (i < q->ns ? 1e-3 : 1e-2);
    for (int k = 0; k < 5; k++) {
        double t = 0.1 + 0.07 * k;
        mlpv_plant_jacobian(q, w, t, NULL, J, nx);
        mlpv_plant_rhs(q, w, t, z, NULL, b, NULL);
        mlpv_plant_rhs(q, w, t, x, NULL, f, NULL);
        for (int i = 0; i < nx; i++) {
            double s = b[i], big = fabs(b[i]);
            for (int j = 0; j < nx; j++)
                s += J[i + (size_t)j * nx] * x[j],
                    big = fmax(big, fabs(J[i + (size_t)j * nx] * x[j]));
            assert_true(fabs(s - f[i]) <= 1e-10 * big + 1e-300);
        }
    }
    mlpv_plant_work_free(w);
    free(J), free(x), free(f), free(b), free(z);
    mlpv_plant_free(q), mlpv_plant_free(h);
}

/* A stream towards -x is the mirror of one towards +x (phi_n(L - x) = +-phi_n(x)): the
 * peak at X going left is the peak at L - X going right, the multipliers the same. Both
 * runs take the same steps; they differ by rounding and by the acceptance level: 1e-8. */
static void test_direction_mirror(void **state)
{
    (void)state;
    mlpv_plant *r = make_plant(1, 25, 0.05, 6), *l = make_plant(1, -25, 0.05, 6);
    double pr[2] = {5, 12}, pl[2] = {15, 8};
    mlpv_stream_opts o;
    mlpv_stream_opts_default(&o);
    o.spacing = 10;
    mlpv_stream_period a, b;
    mlpv_error e;
    o.points = pr, o.npoints = 2;
    assert_int_equal(mlpv_stream_period_compute(r, 25, &o, &a, &e), 0);
    o.points = pl;
    assert_int_equal(mlpv_stream_period_compute(l, 25, &o, &b, &e), 0);
    assert_int_equal(a.nveh, 3);
    assert_true(a.speed == 25 && b.speed == -25);
    assert_true(fabs(a.max_multiplier - b.max_multiplier) <= 1e-8 * a.max_multiplier);
    for (int i = 0; i < 2; i++)
        assert_true(fabs(a.peak[i] - b.peak[i]) <= 1e-8 * a.peak[i]);
    mlpv_stream_period_clear(&a), mlpv_stream_period_clear(&b);
    mlpv_plant_free(r), mlpv_plant_free(l);
}

static double hermite_peak(const double *t, const double *f, const double *g, int i0, int i1)
{
    double best = -INFINITY;
    for (int i = i0; i < i1; i++) {
        double h = t[i + 1] - t[i], f0 = f[i], f1 = f[i + 1], g0 = g[i] * h, g1 = g[i + 1] * h;
        for (int k = 0; k <= 64; k++) {
            double u = k / 64.0, u2 = u * u, u3 = u2 * u;
            best = fmax(best, (2 * u3 - 3 * u2 + 1) * f0 + (u3 - 2 * u2 + u) * g0 +
                                  (-2 * u3 + 3 * u2) * f1 + (u3 - u2) * g1);
        }
    }
    return best;
}

/* Two axles, three copies on the span: the period's edges (each axle entering and leaving)
 * and the relabelling of 8 states per copy, against CVODE on a platoon of 17 half cars
 * (20 % bridge damping so the start-up transient, ~max|mu|^k, is < 1e-7 by period 14).
 * Tolerance 1e-6 as in test_stream's platoon (CVODE at rtol 1e-9, Hermite peaks). */
static void test_half_car_platoon(void **state)
{
    (void)state;
    const double v = 25, s = 10, T = s / v;
    const int count = 17, first = 14, last = 15;
    mlpv_plant *h = make_plant(1, v, 0.2, 4), *q = NULL;
    double mid = 10;
    mlpv_stream_opts o;
    mlpv_stream_opts_default(&o);
    o.spacing = s, o.points = &mid, o.npoints = 1;
    mlpv_stream_period r;
    mlpv_error e;
    assert_int_equal(mlpv_stream_period_compute(h, v, &o, &r, &e), 0);
    assert_true(pow(r.max_multiplier, first) < 1e-7);
    assert_int_equal(mlpv_stream_plant(h, s, v, count, 0, &q, &e), 0);
    mlpv_sim_options so;
    mlpv_sim_options_default(&so);
    so.points = &mid, so.npoints = 1, so.duration = (last + 1) * T, so.output_step = T / 500;
    so.rtol = 1e-9;
    mlpv_sim_result res;
    assert_int_equal(mlpv_simulate(q, &so, &res, &e), 0);
    double worst = 0;
    for (int k = first; k <= last; k++) {
        int i0 = (int)lround(k * T / so.output_step),
            i1 = (int)lround((k + 1) * T / so.output_step);
        worst =
            fmax(worst, fabs(hermite_peak(res.t, res.w, res.v, i0, i1) - r.peak[0]) / r.peak[0]);
    }
    printf("  half-car stream (K = %d, %d states): peak w@10 %.9g m, platoon within %.2e, max |mu| "
           "%.4f\n",
           r.nveh, r.nx, r.peak[0], worst, r.max_multiplier);
    assert_true(worst <= 1e-6);
    mlpv_sim_result_clear(&res);
    mlpv_stream_period_clear(&r);
    mlpv_plant_free(q), mlpv_plant_free(h);
}

/* A contact that pushes with the bridge's velocity (D = +1e6 N s/m, negative damping far
 * above the bridge's own 2 zeta w = 1.26 1/s per unit modal mass) makes the stream
 * parametrically unstable: max |mu| > 1, no steady state (peaks inf, x* nan). */
static void test_unstable_stream(void **state)
{
    (void)state;
    mlpv_plant *p = make_plant(2, 20, 0.05, 4);
    mlpv_stream_opts o;
    mlpv_stream_opts_default(&o);
    o.spacing = 15;
    mlpv_stream_period r;
    mlpv_error e;
    assert_int_equal(mlpv_stream_period_compute(p, 20, &o, &r, &e), 0);
    assert_true(r.max_multiplier > 1);
    assert_true(isinf(r.peak[0]) && isnan(r.xstar[0]));
    assert_true(r.points[0] == L / 2);
    mlpv_stream_period_clear(&r);
    mlpv_plant_free(p);
}

/* stream.csv: the SPEC columns, then the extensions; stream.gp written (not run). */
static void test_csv_and_plot(void **state)
{
    (void)state;
    char dir[64];
    snprintf(dir, sizeof dir, "/tmp/mlpv_stream_XXXXXX");
    assert_non_null(mkdtemp(dir));
    mlpv_plant *p = make_plant(0, 30, 0.05, 3);
    double sp[2] = {25, 30}, pts[2] = {10, 5};
    const char *labels[2] = {"w@10.0", NULL};
    mlpv_stream_opts o;
    mlpv_stream_opts_default(&o);
    o.spacing = 15, o.speeds = sp, o.nspeeds = 2, o.points = pts, o.npoints = 2;
    mlpv_stream_result r;
    mlpv_error e;
    assert_int_equal(mlpv_stream_analyze(p, &o, &r, &e), 0);
    assert_int_equal(mlpv_stream_write_csv(dir, &r, labels, &e), 0);
    assert_int_equal(mlpv_stream_plot(dir, "t", &r, labels, 0, &e), 0);
    char path[128], line[512];
    snprintf(path, sizeof path, "%s/stream.csv", dir);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    assert_non_null(fgets(line, sizeof line, f));
    assert_string_equal(line, "speed,period,max_multiplier,peak_w@10.0,peak_w@5,vehicles,steps,"
                              "halving_change\n");
    int rows = 0;
    double v, T, mu, p1, p2;
    while (fgets(line, sizeof line, f)) {
        assert_int_equal(sscanf(line, "%lf,%lf,%lf,%lf,%lf", &v, &T, &mu, &p1, &p2), 5);
        assert_true(v == sp[rows] && fabs(T - 15 / v) < 1e-9 &&
                    fabs(p1 - r.peak[2 * rows]) <= 1e-9 * p1); /* %.10g */
        rows++;
    }
    fclose(f);
    assert_int_equal(rows, 2);
    assert_int_equal(remove(path), 0);
    snprintf(path, sizeof path, "%s/stream.gp", dir);
    assert_int_equal(remove(path), 0);
    assert_int_equal(rmdir(dir), 0);
    mlpv_stream_result_clear(&r);
    mlpv_plant_free(p);
}

static void test_bad_input(void **state)
{
    (void)state;
    mlpv_plant *p = make_plant(0, 30, 0.05, 2), *q = NULL;
    mlpv_stream_opts o;
    mlpv_stream_opts_default(&o);
    mlpv_stream_period r;
    mlpv_stream_result res;
    mlpv_error e;
    o.spacing = 0;
    assert_int_equal(mlpv_stream_period_compute(p, 30, &o, &r, &e), MLPV_EINVAL);
    o.spacing = 15;
    assert_int_equal(mlpv_stream_period_compute(p, 0, &o, &r, &e), MLPV_EINVAL);
    assert_int_equal(mlpv_stream_period_compute(p, NAN, &o, &r, &e), MLPV_EINVAL);
    double bad = 21;
    o.points = &bad, o.npoints = 1;
    assert_int_equal(mlpv_stream_period_compute(p, 30, &o, &r, &e), MLPV_EINVAL);
    assert_non_null(strstr(e.message, "outside the span"));
    o.npoints = 0;
    o.tol = 0;
    assert_int_equal(mlpv_stream_period_compute(p, 30, &o, &r, &e), MLPV_EINVAL);
    o.tol = 1e-8, o.max_steps = 300; /* the first halving needs 512 */
    assert_int_equal(mlpv_stream_period_compute(p, 30, &o, &r, &e), MLPV_ENUMERIC);
    assert_non_null(strstr(e.message, "did not settle"));
    mlpv_stream_opts_default(&o);
    o.spacing = 15;
    double sp = -3;
    o.speeds = &sp, o.nspeeds = 1;
    assert_int_equal(mlpv_stream_analyze(p, &o, &res, &e), MLPV_EINVAL);
    assert_null(res.speed);
    assert_int_equal(mlpv_stream_plant(p, 15, 30, 0, 1, &q, &e), MLPV_EINVAL);
    assert_null(q);
    assert_int_equal(mlpv_stream_analyze(NULL, &o, &res, &e), MLPV_EINVAL);
    mlpv_stream_period_clear(NULL);
    mlpv_stream_result_clear(NULL);
    mlpv_plant_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_vehicle_count),    cmocka_unit_test(test_jacobian_is_the_rhs),
        cmocka_unit_test(test_direction_mirror), cmocka_unit_test(test_half_car_platoon),
        cmocka_unit_test(test_unstable_stream),  cmocka_unit_test(test_csv_and_plot),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
