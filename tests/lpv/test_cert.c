/* Lyapunov certificates: known CQLF, a stable switched pair without one, the passive
 * bridge-vehicle system at rest (its energy is a CQLF), an unstable vehicle never certified,
 * l2gain of an LTI system = its H-infinity norm, the frozen H-infinity floor of l2gain on the
 * bridge. Every certificate accepted here is re-checked by this file's own eigenvalue test. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "lapack.h"
#include "mlpv/cert.h"
#include "mlpv/norms.h"

/* lambda_max of S M S, S = diag(|M_ii|)^-1/2 (scale-free; +1 if a diagonal entry is >= 0). */
static double scaled_max_eig(int n, const double *M)
{
    double *a = malloc((size_t)n * n * sizeof *a), *w = malloc((size_t)n * sizeof *w);
    int lw = 64 * n + 64, info;
    double *work = malloc((size_t)lw * sizeof *work), r = 1;
    for (int i = 0; i < n; i++)
        if (!(M[i + i * n] < 0)) goto done;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) a[i + j * n] = M[i + j * n] / sqrt(M[i + i * n] * M[j + j * n]);
    dsyev_("N", "U", &n, a, &n, w, work, &lw, &info);
    assert_int_equal(info, 0);
    r = w[n - 1];
done:
    free(a), free(w), free(work);
    return r;
}

/* Our own re-check of a result: P_j > 0 at the knots and every grid LMI negative definite,
 * P(theta) interpolated between the knots here, both one-sided slopes at a knot. */
static void recheck(const mlpv_cert_grid *g, const mlpv_cert_result *r)
{
    int n = g->nx, l2 = r->kind == MLPV_CERT_L2GAIN, N = n + (l2 ? g->nu + g->ny : 0);
    double *M = calloc((size_t)N * N, sizeof *M), *P = malloc((size_t)n * n * sizeof *P);
    double *S = malloc((size_t)n * n * sizeof *S), worst = -INFINITY;
    for (int j = 0; j < r->nknots; j++) {
        for (int c = 0; c < n; c++)
            for (int i = 0; i < n; i++) P[i + c * n] = -MLPV_AT(&r->P[j], i, c);
        worst = fmax(worst, scaled_max_eig(n, P)); /* -P < 0 */
    }
    for (int k = 0; k < g->ngrid; k++) {
        int lo = 0, hi = 0, sides = 1;
        double lam = 0, h = 1;
        if (r->nknots > 1) {
            h = (g->theta[g->ngrid - 1] - g->theta[0]) / (r->nknots - 1);
            for (lo = 0; lo < r->nknots - 2 && g->theta[k] >= r->knots[lo + 1] - 1e-9 * h; lo++) {}
            hi = lo + 1, lam = (g->theta[k] - r->knots[lo]) / h;
            if (fabs(lam) < 1e-9 && lo > 0) sides = 2; /* interior knot */
        }
        for (int side = 0; side < sides; side++) {
            int a = side ? lo - 1 : lo, b = side ? lo : hi;
            double l = side ? 1 : lam, dh = r->nknots > 1 ? 1 / h : 0;
            for (int rr = 0; rr < g->nrate; rr++) {
                const mlpv_mat *A = &g->A[k * g->nrate + rr];
                double rate = g->nrate == 2 ? g->rate[rr] : g->rate[0];
                for (int c = 0; c < n; c++)
                    for (int i = 0; i < n; i++) {
                        double pa = MLPV_AT(&r->P[a], i, c), pb = MLPV_AT(&r->P[b], i, c);
                        P[i + c * n] = (1 - l) * pa + l * pb, S[i + c * n] = (pb - pa) * dh;
                    }
                memset(M, 0, (size_t)N * N * sizeof *M);
                for (int c = 0; c < n; c++)
                    for (int i = 0; i < n; i++) {
                        double v = rate * S[i + c * n];
                        for (int q = 0; q < n; q++)
                            v += MLPV_AT(A, q, i) * P[q + c * n] + P[i + q * n] * MLPV_AT(A, q, c);
                        M[i + c * N] = v;
                    }
                if (l2) {
                    const mlpv_mat *B = &g->B[k * g->nrate + rr], *C = &g->C[k * g->nrate + rr];
                    for (int u = 0; u < g->nu; u++)
                        for (int i = 0; i < n; i++) {
                            double v = 0;
                            for (int q = 0; q < n; q++) v += P[i + q * n] * MLPV_AT(B, q, u);
                            M[i + (n + u) * N] = M[(n + u) + i * N] = v;
                        }
                    for (int y = 0; y < g->ny; y++) {
                        for (int i = 0; i < n; i++)
                            M[(n + g->nu + y) + i * N] = M[i + (n + g->nu + y) * N] = MLPV_AT(C, y, i);
                        for (int u = 0; u < g->nu; u++)
                            M[(n + g->nu + y) + (n + u) * N] = M[(n + u) + (n + g->nu + y) * N] =
                                MLPV_AT(&g->D, y, u);
                    }
                    for (int i = n; i < N; i++) M[i + i * N] = -r->gamma;
                }
                worst = fmax(worst, scaled_max_eig(N, M));
            }
        }
    }
    print_message("%s: own check lambda_max %.3g (library %.3g), margin %.4g 1/s\n",
                  mlpv_cert_kind_name(r->kind), worst, r->check, r->margin);
    assert_true(worst < 0);
    free(M), free(P), free(S);
}

/* A grid of given A matrices (n x n column-major each), theta = 0, 1, .., rate 0. */
static void grid_of(mlpv_cert_grid *g, int n, int ng, const double *const *A)
{
    mlpv_error e;
    assert_int_equal(mlpv_cert_grid_alloc(g, n, 0, 0, ng, 1, &e), 0);
    for (int k = 0; k < ng; k++) {
        g->theta[k] = k;
        memcpy(g->A[k].data, A[k], (size_t)n * n * sizeof(double));
    }
}

/* Upper triangular Hurwitz matrices always share a quadratic Lyapunov function. */
static void test_cqlf_triangular(void **state)
{
    const double a1[4] = {-1, 0, 5, -2}, a2[4] = {-3, 0, -8, -0.5}, a3[4] = {-0.2, 0, 1, -4};
    const double *A[3] = {a1, a2, a3};
    mlpv_cert_grid g;
    grid_of(&g, 2, 3, A);
    mlpv_cert_result r;
    mlpv_error e;
    assert_int_equal(mlpv_cert_cqlf(&g, NULL, &r, &e), 0);
    print_message("%s: %s\n", mlpv_cert_status_name(r.status), r.message);
    assert_int_equal(r.status, MLPV_CERT_CERTIFIED);
    assert_true(r.margin > 0);
    recheck(&g, &r);
    mlpv_cert_result_clear(&r);
    mlpv_cert_grid_clear(&g);
}

/* A1, A2 are Hurwitz (eigenvalues -1 +- i) but (A1 + A2)/2 is not, so no common P exists:
 * it would be a Lyapunov function of every convex combination. */
static void test_cqlf_none(void **state)
{
    const double a1[4] = {-1, -0.1, 10, -1}, a2[4] = {-1, 10, -0.1, -1};
    const double *A[2] = {a1, a2};
    mlpv_error e;
    double re[2], im[2];
    mlpv_mat Am = {0};
    assert_int_equal(mlpv_mat_alloc(&Am, 2, 2, &e), 0);
    for (int s = 0; s < 3; s++) {
        double w = s == 2 ? 0.5 : s;
        for (int i = 0; i < 4; i++) Am.data[i] = (1 - w) * a1[i] + w * a2[i];
        assert_int_equal(mlpv_mat_eig(&Am, re, im, &e), 0);
        double ab = fmax(re[0], re[1]);
        print_message("weight %.1f: abscissa %g\n", w, ab);
        assert_true(s < 2 ? ab < 0 : ab > 0);
    }
    mlpv_mat_clear(&Am);
    mlpv_cert_grid g;
    grid_of(&g, 2, 2, A);
    mlpv_cert_result r;
    assert_int_equal(mlpv_cert_cqlf(&g, NULL, &r, &e), 0);
    print_message("%s: %s\n", mlpv_cert_status_name(r.status), r.message);
    assert_int_equal(r.status, MLPV_CERT_NOT_CERTIFIED);
    mlpv_cert_result_clear(&r);
    mlpv_cert_grid_clear(&g);
}

/* The paper's bridge (20 m, 2 Hz, 5 %, 1e4 kg/m, nmodes) with one sprung mass. */
static mlpv_plant *bridge(int nmodes, double speed)
{
    mlpv_error e;
    mlpv_continuum *c = NULL;
    double z = 0.05;
    assert_int_equal(mlpv_continuum_simply_supported(20, 1e4, 0, 2, &z, 1, nmodes, &c, &e), 0);
    mlpv_vehicle *v = calloc(1, sizeof *v);
    assert_non_null(v);
    assert_int_equal(mlpv_vehicle_sprung_mass_freq(v, 3e4, 15, 0.1, &e), 0);
    assert_int_equal(mlpv_vehicle_set_motion(v, 0, speed, 0, &e), 0);
    mlpv_plant *p = NULL;
    assert_int_equal(mlpv_plant_create(c, v, 1, NULL, 9.81, MLPV_CONTACT_BILATERAL, &p, &e), 0);
    return p;
}

/* Frozen A at ng positions over the span with zetadot = 0 (the vehicle at rest). */
static void bridge_at_rest(mlpv_plant *p, int ng, mlpv_cert_grid *g)
{
    mlpv_error e;
    assert_int_equal(mlpv_cert_grid_alloc(g, p->nx, 0, 0, ng, 1, &e), 0);
    for (int k = 0; k < ng; k++) {
        double zeta = 20.0 * k / (ng - 1), zd = 0;
        mlpv_mat A = {0};
        assert_int_equal(mlpv_plant_frozen(p, &zeta, &zd, &A, NULL, NULL, &e), 0);
        g->theta[k] = zeta;
        memcpy(g->A[k].data, A.data, (size_t)p->nx * p->nx * sizeof(double));
        mlpv_mat_clear(&A);
    }
}

/* At rest the system is passive: the mechanical energy E = sum (qdot^2 + w^2 q^2)/2
 * + k e^2/2 + m vz^2/2 gives A'E + E A <= 0 at every position (checked), so a strict CQLF
 * exists nearby and the solver must find one. */
static void test_bridge_at_rest(void **state)
{
    mlpv_plant *p = bridge(3, 0);
    mlpv_cert_grid g;
    bridge_at_rest(p, 9, &g);
    int n = p->nx, N = p->cont->nmodes, off = p->veh_offset[0];
    double *E = calloc((size_t)n * n, sizeof *E), *M = calloc((size_t)n * n, sizeof *M);
    for (int i = 0; i < N; i++) E[i + i * n] = -p->cont->a21[i], E[(N + i) * (n + 1)] = 1;
    E[off * (n + 1)] = p->veh[0].contact_k[0];
    E[(off + 1) * (n + 1)] = p->veh[0].mass;
    for (int k = 0; k < g.ngrid; k++) {
        double scale = 0, top = -INFINITY;
        for (int c = 0; c < n; c++)
            for (int i = 0; i < n; i++) {
                double v = MLPV_AT(&g.A[k], c, i) * E[c + c * n] + E[i + i * n] * MLPV_AT(&g.A[k], i, c);
                M[i + c * n] = v, scale = fmax(scale, fabs(v));
            }
        int lw = 64 * n, info;
        double *w = malloc((size_t)n * sizeof *w), *work = malloc((size_t)lw * sizeof *work);
        dsyev_("N", "U", &n, M, &n, w, work, &lw, &info);
        top = w[n - 1];
        free(w), free(work);
        assert_true(top <= 1e-12 * scale); /* semidefinite: energy never grows */
    }
    free(E), free(M);
    mlpv_cert_result r;
    mlpv_error e;
    assert_int_equal(mlpv_cert_cqlf(&g, NULL, &r, &e), 0);
    print_message("%s: %s (%.3f s)\n", mlpv_cert_status_name(r.status), r.message, r.seconds);
    assert_int_equal(r.status, MLPV_CERT_CERTIFIED);
    recheck(&g, &r);
    mlpv_cert_result_clear(&r);
    mlpv_cert_grid_clear(&g);
    mlpv_plant_free(p);
}

/* Negative damping in the suspension (A[vz][vz] = +c/m): a frozen eigenvalue in the right half
 * plane, so no certificate may be accepted. */
static void test_unstable_never(void **state)
{
    mlpv_plant *p = bridge(3, 0);
    mlpv_cert_grid g;
    bridge_at_rest(p, 5, &g);
    int n = p->nx, vz = p->veh_offset[0] + 1;
    mlpv_error e;
    double *re = malloc((size_t)n * sizeof *re), *im = malloc((size_t)n * sizeof *im);
    for (int k = 0; k < g.ngrid; k++) {
        MLPV_AT(&g.A[k], vz, vz) = fabs(MLPV_AT(&g.A[k], vz, vz));
        assert_int_equal(mlpv_mat_eig(&g.A[k], re, im, &e), 0);
        double ab = -INFINITY;
        for (int i = 0; i < n; i++) ab = fmax(ab, re[i]);
        assert_true(ab > 0);
    }
    free(re), free(im);
    g.rate[0] = g.rate[1] = 30; /* the rate term cannot help either */
    mlpv_cert_result r;
    assert_int_equal(mlpv_cert_cqlf(&g, NULL, &r, &e), 0);
    print_message("cqlf %s: %s\n", mlpv_cert_status_name(r.status), r.message);
    assert_int_not_equal(r.status, MLPV_CERT_CERTIFIED);
    mlpv_cert_result_clear(&r);
    assert_int_equal(mlpv_cert_pdlf(&g, NULL, &r, &e), 0);
    print_message("pdlf %s: %s\n", mlpv_cert_status_name(r.status), r.message);
    assert_int_not_equal(r.status, MLPV_CERT_CERTIFIED);
    mlpv_cert_result_clear(&r);
    mlpv_cert_grid_clear(&g);
    mlpv_plant_free(p);
}

/* An LTI system on a 3-point grid: the l2gain bound equals the H-infinity norm. */
static void test_l2gain_lti(void **state)
{
    const double A[9] = {-1, 2, 0, -3, -0.5, 1, 0, 0, -20}, B[3] = {1, 0, 100};
    const double C[3] = {1e-3, 1, 0.01};
    mlpv_cert_grid g;
    mlpv_error e;
    assert_int_equal(mlpv_cert_grid_alloc(&g, 3, 1, 1, 3, 1, &e), 0);
    for (int k = 0; k < 3; k++) {
        g.theta[k] = 2.0 * k;
        memcpy(g.A[k].data, A, sizeof A);
        memcpy(g.B[k].data, B, sizeof B), memcpy(g.C[k].data, C, sizeof C);
    }
    g.D.data[0] = 0.1;
    mlpv_ss sys;
    assert_int_equal(mlpv_ss_alloc(&sys, 3, 1, 1, &e), 0);
    memcpy(sys.A.data, A, sizeof A), memcpy(sys.B.data, B, sizeof B);
    memcpy(sys.C.data, C, sizeof C), sys.D.data[0] = 0.1;
    double hinf;
    assert_int_equal(mlpv_hinf_norm(&sys, 1e-10, 0, &hinf, NULL, &e), 0);
    mlpv_ss_clear(&sys);
    mlpv_cert_result r;
    assert_int_equal(mlpv_cert_l2gain(&g, NULL, &r, &e), 0);
    print_message("%s: %s; gamma %.10g, hinf %.10g (%.2e)\n", mlpv_cert_status_name(r.status),
                  r.message, r.gamma, hinf, r.gamma / hinf - 1);
    assert_int_equal(r.status, MLPV_CERT_CERTIFIED);
    assert_true(r.gamma >= hinf * (1 - 1e-9));
    assert_true(r.gamma <= hinf * (1 + 1e-4));
    recheck(&g, &r);
    mlpv_cert_result_clear(&r);
    mlpv_cert_grid_clear(&g);
}

/* The bridge at 30 m/s (3 modes), rate interval [0, 30] m/s, d -> w@10: thetadot = 0 is in the
 * interval, so the bound cannot be below the largest frozen H-infinity norm at rest. pdlf
 * holds on the same grid. */
static void test_bridge_moving(void **state)
{
    mlpv_plant *p = bridge(6, 30);
    mlpv_error e;
    mlpv_lpv_channels ch = {0};
    const char *in[] = {"d"}, *out[] = {"w@10"};
    assert_int_equal(mlpv_lpv_channels_parse(p, in, 1, out, 1, &ch, &e), 0);
    enum { NG = 21 };
    double theta[NG];
    for (int k = 0; k < NG; k++) theta[k] = 20.0 * k / (NG - 1);
    mlpv_cert_grid g;
    assert_int_equal(mlpv_cert_grid_from_plant(p, &ch, NG, theta, NULL, NULL, 0, 30, 3, &g, &e), 0);
    assert_int_equal(g.nx, 8);
    assert_int_equal(g.nrate, 2);
    double floor = 0;
    for (int k = 0; k < NG; k++) { /* frozen at rest: the grid's vertex 0 */
        mlpv_ss sys;
        assert_int_equal(mlpv_ss_alloc(&sys, g.nx, 1, 1, &e), 0);
        mlpv_mat_clear(&sys.A), mlpv_mat_clear(&sys.B), mlpv_mat_clear(&sys.C), mlpv_mat_clear(&sys.D);
        assert_int_equal(mlpv_mat_copy(&sys.A, &g.A[2 * k], &e), 0);
        assert_int_equal(mlpv_mat_copy(&sys.B, &g.B[2 * k], &e), 0);
        assert_int_equal(mlpv_mat_copy(&sys.C, &g.C[2 * k], &e), 0);
        assert_int_equal(mlpv_mat_copy(&sys.D, &g.D, &e), 0);
        double h;
        assert_int_equal(mlpv_hinf_norm(&sys, 1e-9, 0, &h, NULL, &e), 0);
        floor = fmax(floor, h);
        mlpv_ss_clear(&sys);
    }
    mlpv_cert_result r;
    assert_int_equal(mlpv_cert_l2gain(&g, NULL, &r, &e), 0);
    print_message("l2gain %s: %s; gamma %.6g >= frozen max %.6g (%.3f s)\n",
                  mlpv_cert_status_name(r.status), r.message, r.gamma, floor, r.seconds);
    assert_int_equal(r.status, MLPV_CERT_CERTIFIED);
    assert_true(r.gamma >= floor * (1 - 1e-8));
    recheck(&g, &r);
    mlpv_cert_result_clear(&r);
    assert_int_equal(mlpv_cert_pdlf(&g, NULL, &r, &e), 0);
    print_message("pdlf %s: %s\n", mlpv_cert_status_name(r.status), r.message);
    assert_int_equal(r.status, MLPV_CERT_CERTIFIED);
    recheck(&g, &r);
    mlpv_cert_result_clear(&r);
    mlpv_cert_grid_clear(&g);
    mlpv_lpv_channels_clear(&ch);
    mlpv_plant_free(p);
}

/* Bad input is refused with a failed result; reduced models keep the right states. */
static void test_bad_input(void **state)
{
    const double a[4] = {-1, 0, 0, -1};
    const double *A[2] = {a, a};
    mlpv_cert_grid g;
    grid_of(&g, 2, 2, A);
    mlpv_cert_result r;
    mlpv_error e;
    assert_int_equal(mlpv_cert_l2gain(&g, NULL, &r, &e), MLPV_EINVAL); /* no B, C */
    assert_int_equal(r.status, MLPV_CERT_FAILED);
    mlpv_cert_result_clear(&r);
    g.theta[1] = g.theta[0];
    assert_int_equal(mlpv_cert_cqlf(&g, NULL, &r, &e), MLPV_EINVAL);
    mlpv_cert_result_clear(&r);
    g.theta[1] = 1;
    mlpv_cert_options o;
    mlpv_cert_options_default(&o);
    o.knots = 1;
    assert_int_equal(mlpv_cert_pdlf(&g, &o, &r, &e), MLPV_EINVAL);
    mlpv_cert_result_clear(&r);
    assert_int_equal(mlpv_cert_cqlf(NULL, NULL, &r, &e), MLPV_EINVAL);
    mlpv_cert_result_clear(&r);
    mlpv_cert_grid_clear(&g);
    mlpv_cert_grid_clear(NULL);
    mlpv_cert_result_clear(NULL);

    mlpv_plant *p = bridge(6, 30);
    int keep[32], nk;
    assert_int_equal(mlpv_cert_keep_states(p, 2, keep, &nk, &e), 0);
    int want[6] = {0, 1, 6, 7, 12, 13};
    assert_int_equal(nk, 6);
    for (int i = 0; i < 6; i++) assert_int_equal(keep[i], want[i]);
    mlpv_plant_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cqlf_triangular), cmocka_unit_test(test_cqlf_none),
        cmocka_unit_test(test_bridge_at_rest),  cmocka_unit_test(test_unstable_never),
        cmocka_unit_test(test_l2gain_lti),      cmocka_unit_test(test_bridge_moving),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
