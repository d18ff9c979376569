/* Half car: the SPEC realization against an independent second-order model, the lever
 * rule, bounce-pitch decoupling when symmetric, lift-off of each tyre, bad input. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mlpv/sim.h"

static const double G = 9.81;
/* A 2-axle truck, deliberately unsymmetric (axles, springs and dampers differ). */
static const double MB = 1.2e4, IP = 5e4, LS = 4.5, A_CG = 1.8;
static const mlpv_axle FRONT = {700, 4e5, 1e4, 1.75e6, 500};
static const mlpv_axle REAR = {900, 6e5, 1.4e4, 2.2e6, 800};

static mlpv_plant *make_plant(const mlpv_vehicle *hc, double position, double speed,
                              mlpv_contact_law law, mlpv_road *road)
{
    mlpv_error e;
    mlpv_continuum *c = NULL;
    double z = 0.05;
    assert_int_equal(mlpv_continuum_simply_supported(20, 1e4, 0, 2, &z, 1, 10, &c, &e), 0);
    mlpv_vehicle *v = calloc(1, sizeof *v);
    assert_non_null(v);
    assert_int_equal(mlpv_vehicle_copy(v, hc, &e), 0);
    assert_int_equal(mlpv_vehicle_set_motion(v, position, speed, 0, &e), 0);
    mlpv_plant *p = NULL;
    assert_int_equal(mlpv_plant_create(c, v, 1, road, G, law, &p, &e), 0);
    return p;
}

/* Second-order model in (z, theta, z_f, z_r) on a rigid road, from the energies:
 * suspension stretch g_f . q = z + a theta - z_f, g_r . q = z - b theta - z_r, tyre
 * compressions z_f, z_r. K = sum k g g^T (C alike), M = diag(m_b, I, m_f, m_r). */
static void second_order(double mb, double I, double L, double a, const mlpv_axle *f,
                         const mlpv_axle *r, double M[16], double C[16], double K[16])
{
    double b = L - a, gf[4] = {1, a, -1, 0}, gr[4] = {1, -b, 0, -1};
    memset(M, 0, 16 * sizeof(double));
    M[0] = mb, M[5] = I, M[10] = f->axle_mass, M[15] = r->axle_mass;
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            K[i + 4 * j] =
                f->suspension_stiffness * gf[i] * gf[j] + r->suspension_stiffness * gr[i] * gr[j];
            C[i + 4 * j] =
                f->suspension_damping * gf[i] * gf[j] + r->suspension_damping * gr[i] * gr[j];
        }
    K[10] += f->tyre_stiffness, K[15] += r->tyre_stiffness;
    C[10] += f->tyre_damping, C[15] += r->tyre_damping;
}

/* Eigenvalues of [0 I; -M^-1 K -M^-1 C] for an n-DOF model with diagonal M. */
static void second_order_eig(int n, const double *M, const double *C, const double *K, double *re,
                             double *im)
{
    mlpv_mat A;
    mlpv_error e;
    assert_int_equal(mlpv_mat_alloc(&A, 2 * n, 2 * n, &e), 0);
    for (int i = 0; i < n; i++) {
        MLPV_AT(&A, i, n + i) = 1;
        for (int j = 0; j < n; j++) {
            MLPV_AT(&A, n + i, j) = -K[i + n * j] / M[i + n * i];
            MLPV_AT(&A, n + i, n + j) = -C[i + n * j] / M[i + n * i];
        }
    }
    assert_int_equal(mlpv_mat_eig(&A, re, im, &e), 0);
    mlpv_mat_clear(&A);
}

/* Worst relative distance from each wanted eigenvalue to its nearest unused one in got. */
static double match_eig(int n, const double *gre, const double *gim, const double *wre,
                        const double *wim)
{
    int *used = calloc((size_t)n, sizeof *used);
    assert_non_null(used);
    double worst = 0;
    for (int i = 0; i < n; i++) {
        int best = -1;
        double bd = INFINITY;
        for (int j = 0; j < n; j++) {
            double d = hypot(gre[j] - wre[i], gim[j] - wim[i]);
            if (!used[j] && d < bd) bd = d, best = j;
        }
        assert_true(best >= 0);
        used[best] = 1;
        worst = fmax(worst, bd / hypot(wre[i], wim[i]));
    }
    free(used);
    return worst;
}

/* With both contacts off the span the frozen plant is the bridge plus the half car on a
 * rigid road. The second-order model's eigenvalues are those of the same system in
 * other coordinates (an invertible, well-conditioned change: e = differences of
 * positions), so they agree to LAPACK's backward error times the eigenvalue condition,
 * ~1e-13 relative here; 1e-9 leaves the margin of test_plant's off-span test. */
static void test_off_span_eigenvalues(void **state)
{
    mlpv_vehicle hc;
    mlpv_error e;
    assert_int_equal(mlpv_vehicle_half_car(&hc, MB, IP, LS, A_CG, &FRONT, &REAR, &e), 0);
    assert_int_equal(hc.ns, 8);
    assert_int_equal(hc.nc, 2);
    assert_true(hc.offset[0] == 0 && hc.offset[1] == LS);
    mlpv_plant *p = make_plant(&hc, -3, 15, MLPV_CONTACT_BILATERAL, NULL);
    int n = p->nx, ns = p->ns;
    double zeta[2], zd[2];
    mlpv_plant_contacts(p, 0, zeta, zd);
    assert_true(zeta[0] < 0 && zeta[1] < 0);
    mlpv_mat A;
    assert_int_equal(mlpv_plant_frozen(p, zeta, zd, &A, NULL, NULL, &e), 0);
    double *gre = calloc((size_t)n, sizeof *gre), *gim = calloc((size_t)n, sizeof *gim);
    double *wre = calloc((size_t)n, sizeof *wre), *wim = calloc((size_t)n, sizeof *wim);
    assert_int_equal(mlpv_mat_eig(&A, gre, gim, &e), 0);
    assert_int_equal(mlpv_continuum_eigenvalues(p->cont, wre, wim, &e), 0);
    double M[16], C[16], K[16];
    second_order(MB, IP, LS, A_CG, &FRONT, &REAR, M, C, K);
    second_order_eig(4, M, C, K, wre + ns, wim + ns);
    double worst = match_eig(n, gre, gim, wre, wim);
    print_message("half car off the span: worst relative eigenvalue difference %.2e\n", worst);
    assert_true(worst < 1e-9);
    free(gre), free(gim), free(wre), free(wim);
    mlpv_mat_clear(&A);
    mlpv_plant_free(p);
    mlpv_vehicle_clear(&hc);
}

/* Static tyre forces: the plant's d against the static solution of the second-order
 * model under gravity (K q = g [m_b, 0, m_f, m_r], tyre force = k_t z_axle), which knows
 * nothing of the lever rule; and the force and moment balances. Linear solves of a
 * 4 x 4 system with condition ~1e3: 1e-12 relative. */
static void test_lever_rule(void **state)
{
    mlpv_vehicle hc;
    mlpv_error e;
    assert_int_equal(mlpv_vehicle_half_car(&hc, MB, IP, LS, A_CG, &FRONT, &REAR, &e), 0);
    mlpv_plant *p = make_plant(&hc, -3, 0, MLPV_CONTACT_BILATERAL, NULL);
    double M[16], C[16], K[16];
    second_order(MB, IP, LS, A_CG, &FRONT, &REAR, M, C, K);
    mlpv_mat Km = {4, 4, 4, K}, f;
    assert_int_equal(mlpv_mat_alloc(&f, 4, 1, &e), 0);
    f.data[0] = MB * G, f.data[2] = FRONT.axle_mass * G, f.data[3] = REAR.axle_mass * G;
    assert_int_equal(mlpv_mat_solve(&Km, &f, &e), 0);
    double Wf = FRONT.tyre_stiffness * f.data[2], Wr = REAR.tyre_stiffness * f.data[3];
    double Mt = MB + FRONT.axle_mass + REAR.axle_mass;
    print_message("static tyre forces: front %.6f N (d %.6f), rear %.6f N (d %.6f)\n", Wf, p->d[0],
                  Wr, p->d[1]);
    assert_true(fabs(p->d[0] / Wf - 1) < 1e-12);
    assert_true(fabs(p->d[1] / Wr - 1) < 1e-12);
    assert_true(fabs((p->d[0] + p->d[1]) / (Mt * G) - 1) < 1e-12);
    /* moments about the front contact: rear tyre x L = body at a + rear axle at L */
    assert_true(fabs(p->d[1] * LS / ((MB * A_CG + REAR.axle_mass * LS) * G) - 1) < 1e-12);
    assert_true(fabs(hc.static_share[0] + hc.static_share[1] - 1) < 1e-15);
    mlpv_mat_clear(&f);
    mlpv_plant_free(p);
    mlpv_vehicle_clear(&hc);
}

/* Parked on the rigid approach with gravity on: the vehicle states start at the static
 * equilibrium and stay there exactly (nothing drives them: the road is smooth and the
 * bridge is never touched), and W equals the lever-rule forces at every output. */
static void test_parked_off_span(void **state)
{
    mlpv_vehicle hc;
    mlpv_error e;
    assert_int_equal(mlpv_vehicle_half_car(&hc, MB, IP, LS, A_CG, &FRONT, &REAR, &e), 0);
    mlpv_plant *p = make_plant(&hc, -3, 0, MLPV_CONTACT_UNILATERAL, NULL);
    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    double pts[1] = {10};
    o.points = pts, o.npoints = 1, o.duration = 2, o.output_step = 0.1;
    mlpv_sim_result r;
    assert_int_equal(mlpv_simulate(p, &o, &r, &e), 0);
    double worst_x = 0, worst_W = 0;
    for (int i = 0; i < r.nt; i++) {
        for (int k = 0; k < r.nx; k++)
            worst_x = fmax(worst_x, fabs(r.x[(size_t)i * r.nx + k]));
        for (int j = 0; j < 2; j++)
            worst_W = fmax(worst_W, fabs(r.W[(size_t)i * 2 + j] - p->d[j]));
    }
    print_message("parked off the span: max |x| %.1e, max |W - d| %.1e N\n", worst_x, worst_W);
    assert_true(worst_x == 0);
    assert_true(worst_W == 0);
    assert_int_equal(r.stats.liftoffs, 0);
    mlpv_sim_result_clear(&r);
    mlpv_plant_free(p);
    mlpv_vehicle_clear(&hc);
}

/* Parked on the span (rear axle at 6 m, front at 10.5 m), the coupled system settles on
 * the static deflection of the two lever-rule loads. After 30 s the slowest transient
 * (bridge mode 1, 5 % at ~1.9 Hz) has decayed by ~1e-8; what remains is the integrator's
 * bias at rtol 1e-8, within 1e-6 (as in test_plant's parked sprung mass). */
static void test_parked_on_span(void **state)
{
    mlpv_vehicle hc;
    mlpv_error e;
    assert_int_equal(mlpv_vehicle_half_car(&hc, MB, IP, LS, A_CG, &FRONT, &REAR, &e), 0);
    mlpv_plant *p = make_plant(&hc, 6 + LS, 0, MLPV_CONTACT_BILATERAL, NULL);
    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    double pts[2] = {6, 10};
    o.points = pts, o.npoints = 2, o.duration = 30, o.output_step = 0.5, o.rtol = 1e-8;
    mlpv_sim_result r;
    assert_int_equal(mlpv_simulate(p, &o, &r, &e), 0);
    double pos[2] = {6 + LS, 6};
    for (int i = 0; i < 2; i++) {
        double ws;
        assert_int_equal(mlpv_continuum_static(p->cont, 2, pos, p->d, pts[i], &ws, &e), 0);
        double got = r.w[(size_t)(r.nt - 1) * 2 + i];
        print_message("half car parked: w(%g) = %.9g, static %.9g, rel %.1e\n", pts[i], got, ws,
                      got / ws - 1);
        assert_true(fabs(got / ws - 1) < 1e-6);
    }
    for (int j = 0; j < 2; j++)
        assert_true(fabs(r.W[(size_t)(r.nt - 1) * 2 + j] / p->d[j] - 1) < 1e-6);
    mlpv_sim_result_clear(&r);
    mlpv_plant_free(p);
    mlpv_vehicle_clear(&hc);
}

/* Equal axles and the centre of gravity midway: bounce (z, z_f = z_r) and pitch
 * (theta, z_f = -z_r) are separate 2-DOF systems; with q_a the common axle coordinate
 *   bounce: M = diag(m_b, 2 m_a), K = 2 k_s [1 -1; -1 1] + diag(0, 2 k_t)
 *   pitch:  M = diag(I, 2 m_a),   K = 2 k_s [a^2 -a; -a 1] + diag(0, 2 k_t)  (C alike).
 * The half car's 8 eigenvalues are the union of their 4 + 4, to the 1e-9 of the
 * off-span test (same arithmetic, different coordinates). */
static void test_symmetric_decouples(void **state)
{
    const mlpv_axle ax = {800, 5e5, 1.2e4, 2e6, 600};
    const double L = 5, a = 2.5, mb = 1e4, I = 4e4;
    mlpv_vehicle hc;
    mlpv_error e;
    assert_int_equal(mlpv_vehicle_half_car(&hc, mb, I, L, a, &ax, &ax, &e), 0);
    assert_true(hc.static_share[0] == hc.static_share[1]);
    mlpv_mat A = {8, 8, 8, hc.A};
    double gre[8], gim[8], wre[8], wim[8];
    assert_int_equal(mlpv_mat_eig(&A, gre, gim, &e), 0);
    double ks = ax.suspension_stiffness, cs = ax.suspension_damping;
    double kt = ax.tyre_stiffness, ct = ax.tyre_damping, ma = ax.axle_mass;
    double Mb[4] = {mb, 0, 0, 2 * ma}, Kb[4] = {2 * ks, -2 * ks, -2 * ks, 2 * ks + 2 * kt};
    double Cb[4] = {2 * cs, -2 * cs, -2 * cs, 2 * cs + 2 * ct};
    double Mp[4] = {I, 0, 0, 2 * ma};
    double Kp[4] = {2 * ks * a * a, -2 * ks * a, -2 * ks * a, 2 * ks + 2 * kt};
    double Cp[4] = {2 * cs * a * a, -2 * cs * a, -2 * cs * a, 2 * cs + 2 * ct};
    second_order_eig(2, Mb, Cb, Kb, wre, wim);
    second_order_eig(2, Mp, Cp, Kp, wre + 4, wim + 4);
    double worst = match_eig(8, gre, gim, wre, wim);
    double fb = INFINITY, fp = INFINITY; /* body modes: the slowest of each set */
    for (int i = 0; i < 4; i++) {
        fb = fmin(fb, hypot(wre[i], wim[i]) / (2 * M_PI));
        fp = fmin(fp, hypot(wre[4 + i], wim[4 + i]) / (2 * M_PI));
    }
    print_message("symmetric half car: bounce %.4f Hz, pitch %.4f Hz, worst rel %.2e\n", fb, fp,
                  worst);
    assert_true(worst < 1e-9);
    assert_true(fabs(fb / fp - 1) > 1e-2); /* distinct, so the union is a real check */
    mlpv_vehicle_clear(&hc);
}

/* In flight the tyre carries nothing, so the axle feels its share of the static load
 * (d - suspension preload = its own weight) and the dynamic suspension force only:
 * m_f v_f' = S_f + d_f (the static d_f = m_f g + preload). The other rows do not change
 * and the bridge loses that contact's force. Same terms summed in another order: 1e-12. */
static void test_flight_rhs(void **state)
{
    mlpv_vehicle hc;
    mlpv_error e;
    assert_int_equal(mlpv_vehicle_half_car(&hc, MB, IP, LS, A_CG, &FRONT, &REAR, &e), 0);
    assert_int_equal(hc.contact_state[0], 0);
    assert_int_equal(hc.contact_state[1], 1);
    assert_true(hc.contact_k[1] == REAR.tyre_stiffness && hc.contact_c[1] == REAR.tyre_damping);
    mlpv_plant *p = make_plant(&hc, -3, 15, MLPV_CONTACT_UNILATERAL, NULL);
    mlpv_plant_work *w = NULL;
    assert_int_equal(mlpv_plant_work_create(p, &w, &e), 0);
    int n = p->nx, off = p->ns;
    double *x = calloc((size_t)n, sizeof *x), *f1 = calloc((size_t)n, sizeof *x);
    double *f0 = calloc((size_t)n, sizeof *x), W[2];
    for (int i = 0; i < n; i++)
        x[i] = 1e-3 * sin(1.0 + i);
    int flight[2][2] = {{0, 1}, {1, 0}};
    const mlpv_axle *ax[2] = {&FRONT, &REAR};
    double arm[2] = {A_CG, -(LS - A_CG)};
    mlpv_plant_rhs(p, w, 0, x, NULL, f1, NULL);
    for (int k = 0; k < 2; k++) {
        mlpv_plant_rhs(p, w, 0, x, flight[k], f0, W);
        const double *xv = x + off;
        double es = xv[2 + k], esd = xv[4] + arm[k] * xv[5] - xv[6 + k];
        double S = ax[k]->suspension_stiffness * es + ax[k]->suspension_damping * esd;
        double want = (S + p->d[k]) / ax[k]->axle_mass;
        print_message("axle %d in flight: v' %.9g, want %.9g\n", k, f0[off + 6 + k], want);
        assert_true(fabs(f0[off + 6 + k] - want) <= 1e-12 * fabs(want));
        assert_true(W[k] == 0 && W[1 - k] != 0);
        for (int i = off; i < n; i++)
            if (i != off + 6 + k) assert_true(f0[i] == f1[i]);
    }
    free(x), free(f0), free(f1);
    mlpv_plant_work_free(w);
    mlpv_plant_free(p);
    mlpv_vehicle_clear(&hc);
}

/* A 6 cm deep pothole on the span, deeper than both static tyre deflections (front
 * 77.5 kN / 1.75e6 N/m = 4.4 cm, rear 55.9 kN / 2.2e6 N/m = 2.5 cm), at 20 m/s: each
 * tyre leaves the road and lands again; the contact force is never negative. */
static void test_pothole_liftoff(void **state)
{
    mlpv_vehicle hc;
    mlpv_error e;
    assert_int_equal(mlpv_vehicle_half_car(&hc, MB, IP, LS, A_CG, &FRONT, &REAR, &e), 0);
    mlpv_road *r = NULL;
    assert_int_equal(mlpv_road_create(0.24, &r, &e), 0);
    assert_int_equal(mlpv_road_add_bump(r, 10, 0.6, 0.06, -1, MLPV_SHAPE_RECTANGULAR, &e), 0);
    mlpv_plant *p = make_plant(&hc, 0, 20, MLPV_CONTACT_UNILATERAL, r);
    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    o.output_step = 1e-3;
    mlpv_sim_result res;
    assert_int_equal(mlpv_simulate(p, &o, &res, &e), 0);
    double Wmin = INFINITY;
    int flown[2] = {0, 0};
    for (int i = 0; i < res.nt; i++)
        for (int j = 0; j < 2; j++) {
            Wmin = fmin(Wmin, res.W[(size_t)i * 2 + j]);
            if (!res.contact[(size_t)i * 2 + j]) flown[j] = 1;
        }
    print_message("pothole: lift-offs %ld, touchdowns %ld, min W %g N, flew %d %d\n",
                  res.stats.liftoffs, res.stats.touchdowns, Wmin, flown[0], flown[1]);
    assert_true(res.stats.liftoffs >= 2 && res.stats.touchdowns >= 2);
    assert_true(flown[0] && flown[1]);
    assert_true(Wmin >= 0);
    mlpv_sim_result_clear(&res);
    mlpv_plant_free(p);
    mlpv_vehicle_clear(&hc);
}

/* Every bad input is refused with EINVAL and a message naming the key. */
static void test_bad_input(void **state)
{
    mlpv_axle bad_f = FRONT, bad_r = REAR;
    bad_f.axle_mass = 0;
    bad_r.tyre_damping = -1;
    mlpv_axle nan_f = FRONT;
    nan_f.suspension_stiffness = NAN;
    const struct {
        double mb, I, L, a;
        const mlpv_axle *f, *r;
        const char *msg;
    } cases[] = {
        {0, IP, LS, A_CG, &FRONT, &REAR, "body_mass"},
        {MB, -5, LS, A_CG, &FRONT, &REAR, "pitch_inertia"},
        {MB, IP, 0, A_CG, &FRONT, &REAR, "axle_spacing"},
        {MB, IP, LS, 0, &FRONT, &REAR, "cg_to_front"},
        {MB, IP, LS, LS, &FRONT, &REAR, "cg_to_front"},
        {MB, IP, LS, 5, &FRONT, &REAR, "cg_to_front"},
        {MB, IP, LS, NAN, &FRONT, &REAR, "cg_to_front"},
        {MB, IP, LS, A_CG, &bad_f, &REAR, "front.axle_mass must be > 0"},
        {MB, IP, LS, A_CG, &nan_f, &REAR, "front.suspension_stiffness"},
        {MB, IP, LS, A_CG, &FRONT, &bad_r, "rear.tyre_damping must be >= 0"},
        {MB, IP, LS, A_CG, NULL, &REAR, "front"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        mlpv_vehicle v;
        mlpv_error e;
        memset(&e, 0, sizeof e);
        mlpv_status s = mlpv_vehicle_half_car(&v, cases[i].mb, cases[i].I, cases[i].L, cases[i].a,
                                              cases[i].f, cases[i].r, &e);
        if (s != MLPV_EINVAL || !strstr(e.message, cases[i].msg))
            print_error("case %zu: status %d, message \"%s\"\n", i, s, e.message);
        assert_int_equal(s, MLPV_EINVAL);
        assert_non_null(strstr(e.message, cases[i].msg));
    }
    assert_int_equal(mlpv_vehicle_half_car(NULL, MB, IP, LS, A_CG, &FRONT, &REAR, NULL),
                     MLPV_EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_off_span_eigenvalues), cmocka_unit_test(test_lever_rule),
        cmocka_unit_test(test_parked_off_span),      cmocka_unit_test(test_parked_on_span),
        cmocka_unit_test(test_symmetric_decouples),  cmocka_unit_test(test_flight_rhs),
        cmocka_unit_test(test_pothole_liftoff),      cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
