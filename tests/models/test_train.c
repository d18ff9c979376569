/* Trains (SPEC "Trains"): the HSLM-A geometry of all ten trains against the dimension
 * chain written out here (every axle of A1 by hand), the forces and sprung-axle models,
 * the scenario keys and their errors, and a moving-force HSLM-A1 crossing against the
 * closed-form damped modal superposition. */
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

/* EN 1991-2 HSLM-A table, as printed: N, D (m), d (m), P (kN). */
static const struct {
    int N;
    double D, d, P;
} TABLE[10] = {{18, 18, 2.0, 170}, {17, 19, 3.5, 200}, {16, 20, 2.0, 180}, {15, 21, 3.0, 190},
               {14, 22, 2.0, 170}, {13, 23, 2.0, 180}, {13, 24, 2.0, 190}, {12, 25, 2.5, 190},
               {11, 26, 2.0, 210}, {11, 27, 2.0, 210}};

/* Front axle to last axle, written independently of the library: the two power cars
 * (17 m each between their outer axles), one 3.525 m gap split between the two couplings
 * (1.7625 m at each end of the coach set), and N + 2 coaches of length D. */
static double hslm_length(int i)
{
    return 2 * 17 + 3.525 + (TABLE[i].N + 2) * TABLE[i].D;
}

/* HSLM-A1 against its drawing, axle by axle (TEST_HSLM_A1, tests/support/hslm_a1.h). */
static void test_hslm_a1_every_axle(void **state)
{
    (void)state;
    double off[MLPV_HSLM_MAX_AXLES], load[MLPV_HSLM_MAX_AXLES];
    assert_int_equal(mlpv_hslm_a(1, off, load), 50);
    for (int k = 0; k < 50; k++) {
        if (fabs(off[k] - TEST_HSLM_A1[k]) > 1e-12)
            print_error("A1 axle %d: %.6f, expected %.6f\n", k + 1, off[k], TEST_HSLM_A1[k]);
        assert_true(fabs(off[k] - TEST_HSLM_A1[k]) <= 1e-12);
        assert_true(load[k] == 170e3);
    }
    assert_true(fabs(off[49] - 397.525) <= 1e-12);
}

/* Every train: the axle count 2 N + 14 (8 power-car axles, 2 x 2 end-coach axles, N + 1
 * two-axle articulations), first and last offsets, the length, the symmetry of the
 * train, and the gap between consecutive axles as the standard's figure chains them:
 * 3, 11, 3 | 3.525 | d | D - 3d/2 - 3.525/2 | (d, D - d) x N, d | D - 3d/2 - 3.525/2 | d |
 * 3.525 | 3, 11, 3. */
static void test_hslm_all_trains(void **state)
{
    (void)state;
    for (int i = 0; i < 10; i++) {
        int N = TABLE[i].N;
        double D = TABLE[i].D, d = TABLE[i].d, P = TABLE[i].P * 1e3;
        double off[MLPV_HSLM_MAX_AXLES], load[MLPV_HSLM_MAX_AXLES];
        int n = mlpv_hslm_a(i + 1, off, load);
        assert_int_equal(n, 2 * N + 14);
        assert_true(n <= MLPV_HSLM_MAX_AXLES);
        int Nq;
        double Dq, dq, Pq;
        assert_int_equal(mlpv_hslm_a_params(i + 1, &Nq, &Dq, &dq, &Pq), n);
        assert_int_equal(Nq, N);
        assert_true(Dq == D && dq == d && Pq == P);
        assert_true(off[0] == 0);
        double L = hslm_length(i);
        assert_true(fabs(off[n - 1] - L) <= 1e-9);
        double gaps[MLPV_HSLM_MAX_AXLES];
        int g = 0;
        double e = D - 1.5 * d - 3.525 / 2;
        gaps[g++] = 3, gaps[g++] = 11, gaps[g++] = 3, gaps[g++] = 3.525, gaps[g++] = d,
        gaps[g++] = e;
        for (int j = 0; j < N; j++) gaps[g++] = d, gaps[g++] = D - d;
        gaps[g++] = d, gaps[g++] = e, gaps[g++] = d, gaps[g++] = 3.525;
        gaps[g++] = 3, gaps[g++] = 11, gaps[g++] = 3;
        assert_int_equal(g, n - 1);
        double sum = 0;
        for (int k = 0; k + 1 < n; k++) {
            assert_true(fabs(off[k + 1] - off[k] - gaps[k]) <= 1e-9);
            assert_true(gaps[k] > 0);
            sum += gaps[k];
            assert_true(fabs(off[k] + off[n - 1 - k] - L) <= 1e-9); /* symmetric */
            assert_true(load[k] == P);
        }
        assert_true(fabs(sum - L) <= 1e-9);
        /* N is the most coaches that keep the train within 400 m (docs/rail.md): true of
         * all ten rows with this geometry, of none of A1, A2, A3, A7 with 404.05 m for A1 */
        assert_true(L <= 400 && L + D > 400);
    }
    double off[MLPV_HSLM_MAX_AXLES];
    assert_int_equal(mlpv_hslm_a(0, off, NULL), -1);
    assert_int_equal(mlpv_hslm_a(11, off, NULL), -1);
    assert_int_equal(mlpv_hslm_a_params(11, NULL, NULL, NULL, NULL), -1);
}

static const mlpv_axle AXLE = {2000, 1.2e6, 3e4, 1.5e9, 0};

static void test_forces_model(void **state)
{
    (void)state;
    double off[3] = {0, 2.5, 2.5}, load[3] = {1e5, 2e5, 1.5e5};
    mlpv_vehicle v;
    mlpv_error e;
    assert_int_equal(mlpv_vehicle_train(&v, 3, off, load, G, NULL, &e), 0);
    assert_string_equal(v.model, "train");
    assert_int_equal(v.ns, 0);
    assert_int_equal(v.nc, 3);
    assert_true(fabs(v.mass - 4.5e5 / G) <= 1e-9 * v.mass);
    for (int k = 0; k < 3; k++) {
        assert_true(v.offset[k] == off[k]);
        assert_true(fabs(v.static_share[k] * v.mass * G - load[k]) <= 1e-9 * load[k]);
        assert_int_equal(v.contact_state[k], -1);
        for (int l = 0; l < 3; l++) assert_true(v.D[k + 3 * l] == 0);
    }
    assert_int_equal(mlpv_vehicle_set_motion(&v, 0, 50, 0, &e), 0);
    /* the plant's static contact forces are the loads */
    mlpv_continuum *c = NULL;
    double z = 0.02;
    assert_int_equal(mlpv_continuum_simply_supported(20, 1e4, 0, 4, &z, 1, 4, &c, &e), 0);
    mlpv_plant *p = NULL;
    assert_int_equal(mlpv_plant_create(c, &v, 1, NULL, G, MLPV_CONTACT_BILATERAL, &p, &e), 0);
    assert_int_equal(p->ncontacts, 3);
    for (int k = 0; k < 3; k++) assert_true(fabs(p->d[k] - load[k]) <= 1e-9 * load[k]);
    p->cont = NULL, p->veh = NULL, p->nveh = 0;
    mlpv_plant_free(p);
    mlpv_continuum_free(c);
    mlpv_vehicle_clear(&v);

    /* the largest built-in train */
    double o50[MLPV_HSLM_MAX_AXLES], l50[MLPV_HSLM_MAX_AXLES];
    int n = mlpv_hslm_a(1, o50, l50);
    assert_int_equal(mlpv_vehicle_train(&v, n, o50, l50, G, NULL, &e), 0);
    assert_int_equal(v.nc, 50);
    assert_true(fabs(v.mass * G - 50 * 170e3) <= 1e-6);
    mlpv_vehicle_clear(&v);
}

/* Each axle's block is the quarter car with the given unsprung mass and the rest of the
 * axle's load sprung; the blocks do not couple. */
static void test_sprung_model(void **state)
{
    (void)state;
    double off[2] = {0, 3}, load[2] = {1.7e5, 1.2e5};
    mlpv_vehicle v, q;
    mlpv_error e;
    assert_int_equal(mlpv_vehicle_train(&v, 2, off, load, G, &AXLE, &e), 0);
    assert_int_equal(v.ns, 8);
    assert_int_equal(v.nc, 2);
    assert_string_equal(v.state_name[0], "e_t1");
    assert_string_equal(v.state_name[7], "v_a2");
    for (int k = 0; k < 2; k++) {
        double mb = load[k] / G - AXLE.axle_mass;
        assert_int_equal(mlpv_vehicle_quarter_car(&q, mb, AXLE.axle_mass, AXLE.suspension_stiffness,
                                                  AXLE.suspension_damping, AXLE.tyre_stiffness,
                                                  AXLE.tyre_damping, &e),
                         0);
        for (int i = 0; i < 8; i++) {
            for (int j = 0; j < 8; j++) {
                int in = i / 4 == k && j / 4 == k;
                double a = v.A[i + 8 * j], b = in ? q.A[i % 4 + 4 * (j % 4)] : 0;
                if (i / 4 == k || j / 4 == k) assert_true(a == b);
            }
            double bb = v.B[i + 8 * k], bq = i / 4 == k ? q.B[i % 4] : 0;
            assert_true(bb == bq);
            double cc = v.C[k + 2 * i], cq = i / 4 == k ? q.C[i % 4] : 0;
            assert_true(cc == cq);
            double ff = v.F[i + 8 * k], fq = i / 4 == k ? q.F[i % 4] : 0;
            assert_true(ff == fq);
        }
        assert_true(v.D[k + 2 * k] == q.D[0] && v.D[k + 2 * (1 - k)] == 0);
        assert_int_equal(v.contact_state[k], 4 * k);
        assert_true(v.contact_k[k] == AXLE.tyre_stiffness);
        assert_true(fabs(v.static_share[k] * v.mass * G - load[k]) <= 1e-9 * load[k]);
        mlpv_vehicle_clear(&q);
    }
    mlpv_vehicle_clear(&v);
}

static void test_bad_models(void **state)
{
    (void)state;
    double off[3] = {0, 2, 1}, off0[2] = {1, 2}, ok[2] = {0, 2}, load[3] = {1e5, 1e5, 1e5};
    double zero[2] = {1e5, 0}, light[2] = {1e5, 1e4};
    mlpv_axle bad = AXLE;
    bad.suspension_stiffness = -1;
    const struct {
        int n;
        const double *off, *load;
        double g;
        const mlpv_axle *ax;
        const char *msg;
    } cases[] = {
        {0, ok, load, G, NULL, "1..128 axles (got 0)"},
        {MLPV_MAX_CONTACTS + 1, ok, load, G, NULL, "1..128 axles (got 129)"},
        {3, off, load, G, NULL, "axle 3: offset must be >= the offset before it (2; got 1)"},
        {2, off0, load, G, NULL, "axle 1: offset must be 0"},
        {2, ok, zero, G, NULL, "axle 2: load must be > 0"},
        {2, ok, load, 0, NULL, "gravity must be > 0"},
        {2, ok, load, G, &bad, "axle_model.suspension_stiffness must be > 0"},
        {2, ok, light, G, &AXLE, "axle 2: its load 10000 N"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        mlpv_vehicle v;
        mlpv_error e;
        memset(&e, 0, sizeof e);
        mlpv_status s = mlpv_vehicle_train(&v, cases[i].n, cases[i].off, cases[i].load, cases[i].g,
                                           cases[i].ax, &e);
        if (s == MLPV_OK || !strstr(e.message, cases[i].msg))
            print_error("case %zu: got \"%s\", expected \"%s\"\n", i, e.message, cases[i].msg);
        assert_int_not_equal(s, MLPV_OK);
        assert_non_null(strstr(e.message, cases[i].msg));
    }
}

/* ---- scenario keys ----------------------------------------------------------------- */

#define BR                                                                                         \
    "\"bridge\": {\"length\": 20, \"mass_per_length\": 1e4, \"first_frequency\": 4, \"modes\": 3},\n"
/* "{" line 1, bridge 2, the train's first line 3, its keys on line 4 */
#define TRAIN(KEYS) "{\n" BR "\"vehicles\": [{\"model\": \"train\", \"position\": 0, \"speed\": 80,\n" KEYS "}]\n}\n"
#define AXM                                                                                        \
    "\"axle_model\": {\"axle_mass\": 2000, \"suspension_stiffness\": 1.2e6, "                     \
    "\"suspension_damping\": 3e4, \"tyre_stiffness\": 1.5e9}"

static void test_scenario_trains(void **state)
{
    (void)state;
    mlpv_scenario *s = expect_scenario(TRAIN("\"hslm\": \"A1\""));
    const mlpv_plant *p = s->plant;
    assert_int_equal(p->nveh, 1);
    assert_int_equal(p->ncontacts, 50);
    assert_string_equal(p->veh[0].model, "train");
    assert_int_equal(p->veh[0].ns, 0);
    for (int k = 0; k < 50; k++) {
        assert_true(fabs(p->veh[0].offset[k] - TEST_HSLM_A1[k]) <= 1e-12);
        assert_true(fabs(p->d[k] - 170e3) <= 1e-9 * 170e3);
    }
    mlpv_scenario_free(s);

    s = expect_scenario(TRAIN("\"hslm\": \"A10\", \"representation\": \"sprung_axles\", " AXM));
    p = s->plant;
    assert_int_equal(p->ncontacts, 36);
    assert_int_equal(p->veh[0].ns, 4 * 36);
    mlpv_scenario_free(s);

    /* an axle list equals the constructor's train, bit for bit */
    s = expect_scenario(TRAIN("\"axles\": [[0, 1.7e5], [3, 1.7e5], [14, 1.2e5]], "
                       "\"representation\": \"sprung_axles\", " AXM));
    mlpv_vehicle v;
    mlpv_error e;
    double off[3] = {0, 3, 14}, load[3] = {1.7e5, 1.7e5, 1.2e5};
    assert_int_equal(mlpv_vehicle_train(&v, 3, off, load, G, &AXLE, &e), 0);
    const mlpv_vehicle *a = &s->plant->veh[0];
    assert_int_equal(a->ns, v.ns);
    assert_int_equal(a->nc, v.nc);
    assert_memory_equal(a->A, v.A, (size_t)v.ns * v.ns * sizeof(double));
    assert_memory_equal(a->B, v.B, (size_t)v.ns * v.nc * sizeof(double));
    assert_memory_equal(a->C, v.C, (size_t)v.ns * v.nc * sizeof(double));
    assert_memory_equal(a->F, v.F, (size_t)v.ns * v.nc * sizeof(double));
    assert_true(a->mass == v.mass && a->speed == 80);
    mlpv_vehicle_clear(&v);
    mlpv_scenario_free(s);
}

typedef struct {
    const char *what, *text, *path;
    int line;
    const char *msg;
} bad_case;

static const bad_case BAD[] = {
    {"neither axles nor hslm", TRAIN("\"representation\": \"forces\""), "vehicles[0].axles", 3,
     "is required: give the axles"},
    {"both", TRAIN("\"axles\": [[0, 1e5]], \"hslm\": \"A1\""), "vehicles[0].hslm", 4,
     "cannot be combined with axles"},
    {"unknown train", TRAIN("\"hslm\": \"A11\""), "vehicles[0].hslm", 4, "A10"},
    {"unknown key", TRAIN("\"hslm\": \"A1\", \"mass\": 1e5"), "vehicles[0].mass", 4,
     "unknown key (allowed in a train"},
    {"axles not an array", TRAIN("\"axles\": 3"), "vehicles[0].axles", 4, "must be an array"},
    {"no axles", TRAIN("\"axles\": []"), "vehicles[0].axles", 4, "1..128 entries"},
    {"axle not a pair", TRAIN("\"axles\": [[0, 1e5], [3]]"), "vehicles[0].axles[1]", 4,
     "must be [offset, load]"},
    {"first offset", TRAIN("\"axles\": [[1, 1e5]]"), "vehicles[0].axles[0][0]", 4, "must be 0"},
    {"offsets decreasing", TRAIN("\"axles\": [[0, 1e5], [3, 1e5], [2, 1e5]]"),
     "vehicles[0].axles[2][0]", 4, "must be >= the offset before it (3; got 2)"},
    {"load not positive", TRAIN("\"axles\": [[0, 1e5], [3, -1]]"), "vehicles[0].axles[1][1]", 4,
     "must be > 0"},
    {"offset a string", TRAIN("\"axles\": [[\"0\", 1e5]]"), "vehicles[0].axles[0][0]", 4,
     "must be a number"},
    {"bad representation", TRAIN("\"hslm\": \"A1\", \"representation\": \"springs\""),
     "vehicles[0].representation", 4, "forces"},
    {"axle_model with forces", TRAIN("\"hslm\": \"A1\", " AXM), "vehicles[0].axle_model", 4,
     "only used with"},
    {"sprung without axle_model", TRAIN("\"hslm\": \"A1\", \"representation\": \"sprung_axles\""),
     "vehicles[0].axle_model", 3, "is required with sprung_axles"},
    {"body_mass in axle_model",
     TRAIN("\"hslm\": \"A1\", \"representation\": \"sprung_axles\", \"axle_model\": "
           "{\"body_mass\": 1e4}"),
     "vehicles[0].axle_model.body_mass", 4, "follows from its load"},
    {"unknown axle_model key",
     TRAIN("\"hslm\": \"A1\", \"representation\": \"sprung_axles\", \"axle_model\": "
           "{\"mass\": 1e4}"),
     "vehicles[0].axle_model.mass", 4, "unknown key (allowed in a train's axle_model"},
    {"axle_model key missing",
     TRAIN("\"hslm\": \"A1\", \"representation\": \"sprung_axles\", \"axle_model\": "
           "{\"axle_mass\": 2000}"),
     "vehicles[0].axle_model.suspension_stiffness", 4, "is required"},
    {"axle heavier than its load",
     TRAIN("\"axles\": [[0, 1e4]], \"representation\": \"sprung_axles\", " AXM),
     "vehicles[0].axle_model.axle_mass", 4, "must be < the mass each axle carries (axle 1"},
    {"no gravity", "{\n\"gravity\": 0,\n" BR "\"vehicles\": [{\"model\": \"train\", \"position\": 0, \"speed\": 80,\n\"hslm\": \"A1\"}]\n}\n",
     "vehicles[0]", 4, "gravity must be > 0"},
};

static void test_bad_scenarios(void **state)
{
    (void)state;
    int failures = 0;
    for (size_t i = 0; i < sizeof BAD / sizeof BAD[0]; i++) {
        const bad_case *b = &BAD[i];
        failures += expect_bad_scenario(i, b->what, b->text, "<bad>", NULL, b->path, b->line, b->msg);
    }
    assert_int_equal(failures, 0);
}

/* ---- validation: HSLM-A1 as moving forces against the closed form ---------------- */

/* Mode n (mass normalised, phi = A sin(n pi x / L)) under one constant force P that
 * enters the span at t_in and crosses it at speed v:
 *     q'' + 2 zeta w q' + w^2 q = A P sin(Omega (t - t_in)),  Omega = n pi v / L,
 * from rest at t_in, then free vibration after the force leaves at t_in + L / v.
 * Exact: particular X sin + Y cos plus the damped homogeneous solution. */
static void modal_forced(double w, double zeta, double Omega, double AP, double tau, double *q,
                         double *qd)
{
    double wd = w * sqrt(1 - zeta * zeta), a = w * w - Omega * Omega, b = 2 * zeta * w * Omega;
    double den = a * a + b * b, X = AP * a / den, Y = -AP * b / den;
    double C1 = -Y, C2 = (zeta * w * C1 - X * Omega) / wd;
    double ex = exp(-zeta * w * tau), cs = cos(wd * tau), sn = sin(wd * tau);
    *q = X * sin(Omega * tau) + Y * cos(Omega * tau) + ex * (C1 * cs + C2 * sn);
    *qd = X * Omega * cos(Omega * tau) - Y * Omega * sin(Omega * tau) +
          ex * ((-zeta * w * C1 + wd * C2) * cs + (-zeta * w * C2 - wd * C1) * sn);
}

static double modal_response(double L, double w, double zeta, int n, double v, double AP,
                             double t_in, double t)
{
    double tau = t - t_in, T = L / v, Omega = n * M_PI * v / L, q, qd;
    if (tau <= 0) return 0;
    if (tau <= T) {
        modal_forced(w, zeta, Omega, AP, tau, &q, &qd);
        return q;
    }
    modal_forced(w, zeta, Omega, AP, T, &q, &qd);
    double s = tau - T, wd = w * sqrt(1 - zeta * zeta), ex = exp(-zeta * w * s);
    return ex * (q * cos(wd * s) + (qd + zeta * w * q) / wd * sin(wd * s));
}

/* HSLM-A1 at 300 km/h over a 20 m simply supported span (5 Hz, 2 % damping, 4 modes):
 * the midspan deflection at 600 times against the sum over 50 axles and 4 modes of the
 * exact modal responses (the same modes, so the difference is the integrator's alone).
 * With rtol 1e-8 / atol 1e-10: within 1e-7 of the peak (measured 5e-10). With the
 * defaults, documented as peaks right to 4 digits: within 1e-4 (measured 7e-6). */
static double crossing_error(double rtol, double atol, double *peak_out)
{
    const double L = 20, MU = 1e4, F1 = 5, ZETA = 0.02, V = 300 / 3.6, X0 = 0;
    const int MODES = 4;
    double off[MLPV_HSLM_MAX_AXLES], load[MLPV_HSLM_MAX_AXLES];
    int n = mlpv_hslm_a(1, off, load);
    mlpv_error e;
    mlpv_continuum *c = NULL;
    double z = ZETA;
    assert_int_equal(mlpv_continuum_simply_supported(L, MU, 0, F1, &z, 1, MODES, &c, &e), 0);
    mlpv_vehicle *v = calloc(1, sizeof *v);
    assert_non_null(v);
    assert_int_equal(mlpv_vehicle_train(v, n, off, load, G, NULL, &e), 0);
    assert_int_equal(mlpv_vehicle_set_motion(v, X0, V, 0, &e), 0);
    mlpv_plant *p = NULL;
    assert_int_equal(mlpv_plant_create(c, v, 1, NULL, G, MLPV_CONTACT_BILATERAL, &p, &e), 0);
    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    double mid = L / 2;
    o.points = &mid, o.npoints = 1;
    o.duration = (off[n - 1] + L) / V + 0.5;
    o.output_step = o.duration / 600;
    o.rtol = rtol, o.atol = atol;
    mlpv_sim_result r;
    assert_int_equal(mlpv_simulate(p, &o, &r, &e), 0);
    double A = sqrt(2 / (MU * L)), w1 = 2 * M_PI * F1, peak = 0, err = 0;
    for (int i = 0; i < r.nt; i++) {
        double ref = 0;
        for (int m = 1; m <= MODES; m++) {
            double wm = w1 * m * m, qm = 0;
            for (int k = 0; k < n; k++)
                qm += modal_response(L, wm, ZETA, m, V, A * load[k], (off[k] - X0) / V, r.t[i]);
            ref += A * sin(m * M_PI / 2) * qm;
        }
        peak = fmax(peak, fabs(ref));
        err = fmax(err, fabs(r.w[i] - ref));
    }
    mlpv_sim_result_clear(&r);
    mlpv_plant_free(p);
    *peak_out = peak;
    return err;
}

static void test_hslm_crossing_closed_form(void **state)
{
    (void)state;
    double peak, err = crossing_error(1e-8, 1e-10, &peak);
    print_message("HSLM-A1, 300 km/h, 20 m: peak %.6g m, tight tolerances: max error %.3g of "
                  "the peak\n",
                  peak, err / peak);
    assert_true(peak > 1e-3); /* a few mm: the reference is not trivially zero */
    assert_true(err <= 1e-7 * peak);
    err = crossing_error(0, 0, &peak);
    print_message("  default tolerances: max error %.3g of the peak\n", err / peak);
    assert_true(err <= 1e-4 * peak);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hslm_a1_every_axle),
        cmocka_unit_test(test_hslm_all_trains),
        cmocka_unit_test(test_forces_model),
        cmocka_unit_test(test_sprung_model),
        cmocka_unit_test(test_bad_models),
        cmocka_unit_test(test_scenario_trains),
        cmocka_unit_test(test_bad_scenarios),
        cmocka_unit_test(test_hslm_crossing_closed_form),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
