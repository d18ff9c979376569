/* The LMI layer and its CSDP adapter: known optima, infeasibility, bad problems, threads. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "lapack.h"
#include "mlpv/lmi.h"

static double max_eig(const mlpv_mat *M)
{
    int n = M->rows, lw = 64 * n, info;
    double *a = malloc((size_t)n * n * sizeof *a), *w = malloc((size_t)n * sizeof *w);
    double *work = malloc((size_t)lw * sizeof *work);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) a[i + j * n] = MLPV_AT(M, i, j);
    dsyev_("N", "U", &n, a, &n, w, work, &lw, &info);
    assert_int_equal(info, 0);
    double m = w[n - 1];
    free(a), free(w), free(work);
    return m;
}

/* min t s.t. t I - M >= 0 has optimum lambda_max(M). */
static void test_lambda_max(void **state)
{
    mlpv_error e;
    mlpv_lmi *L = NULL;
    mlpv_mat M = {0};
    assert_int_equal(mlpv_lmi_create(&L, &e), 0);
    assert_int_equal(mlpv_mat_alloc(&M, 3, 3, &e), 0);
    double v[9] = {2, 1, 0, 1, 3, -1, 0, -1, 1};
    memcpy(M.data, v, sizeof v);
    int t, b;
    assert_int_equal(mlpv_lmi_scalar(L, &t, &e), 0);
    assert_int_equal(mlpv_lmi_block(L, 3, MLPV_LMI_PSD, &b, &e), 0);
    assert_int_equal(mlpv_lmi_add_scalar(L, b, 0, 0, t, NULL, 3, 1.0, &e), 0);
    assert_int_equal(mlpv_lmi_add_const(L, b, 0, 0, &M, -1.0, &e), 0);
    assert_int_equal(mlpv_lmi_objective(L, t, 1.0, &e), 0);
    double y[1];
    mlpv_sdp_info info;
    assert_int_equal(mlpv_lmi_solve(L, NULL, y, &info, &e), 0);
    assert_int_equal(info.outcome, MLPV_SDP_SOLVED);
    double lm = max_eig(&M);
    print_message("t = %.12g, lambda_max = %.12g, %.3f ms\n", y[0], lm, 1e3 * info.seconds);
    assert_true(fabs(y[0] - lm) < 1e-6 * fabs(lm));
    mlpv_mat_clear(&M);
    mlpv_lmi_free(L);
}

/* A stable A: min t s.t. A'P + P A <= t I, I <= P <= 10 I; the answer must be a Lyapunov
 * matrix, checked with our own eigenvalues of the blocks rebuilt here. */
static void build_lyap(mlpv_lmi **out, mlpv_lmi_sym *P, int *t, const double *a4, double kappa)
{
    mlpv_error e;
    mlpv_lmi *L = NULL;
    mlpv_mat A = {0};
    assert_int_equal(mlpv_lmi_create(&L, &e), 0);
    assert_int_equal(mlpv_mat_alloc(&A, 2, 2, &e), 0);
    memcpy(A.data, a4, 4 * sizeof *a4);
    assert_int_equal(mlpv_lmi_symmetric(L, 2, P, &e), 0);
    assert_int_equal(mlpv_lmi_scalar(L, t, &e), 0);
    int b0, b1, b2;
    assert_int_equal(mlpv_lmi_block(L, 2, MLPV_LMI_NSD, &b0, &e), 0);
    mlpv_mat At = {0};
    assert_int_equal(mlpv_mat_alloc(&At, 2, 2, &e), 0);
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) MLPV_AT(&At, i, j) = MLPV_AT(&A, j, i);
    assert_int_equal(mlpv_lmi_add_sym(L, b0, 0, 0, *P, &At, NULL, 1.0, &e), 0);
    assert_int_equal(mlpv_lmi_add_scalar(L, b0, 0, 0, *t, NULL, 2, -1.0, &e), 0);
    mlpv_mat I = {0};
    assert_int_equal(mlpv_mat_alloc(&I, 2, 2, &e), 0);
    MLPV_AT(&I, 0, 0) = MLPV_AT(&I, 1, 1) = 1;
    assert_int_equal(mlpv_lmi_block(L, 2, MLPV_LMI_PSD, &b1, &e), 0);
    assert_int_equal(mlpv_lmi_add_var(L, b1, 0, *P, 1.0, &e), 0);
    assert_int_equal(mlpv_lmi_add_const(L, b1, 0, 0, &I, -1.0, &e), 0);
    assert_int_equal(mlpv_lmi_block(L, 2, MLPV_LMI_NSD, &b2, &e), 0);
    assert_int_equal(mlpv_lmi_add_var(L, b2, 0, *P, 1.0, &e), 0);
    assert_int_equal(mlpv_lmi_add_const(L, b2, 0, 0, &I, -kappa, &e), 0);
    assert_int_equal(mlpv_lmi_objective(L, *t, 1.0, &e), 0);
    mlpv_mat_clear(&A), mlpv_mat_clear(&At), mlpv_mat_clear(&I);
    *out = L;
}

/* build_lyap on [-1 5; 0 -2] (column-major a), solved with the default options. */
static const double LYAP_A[4] = {-1, 0, 5, -2};

typedef struct {
    mlpv_lmi *L;
    mlpv_lmi_sym P;
    int t;
    double y[4];
    mlpv_sdp_info info;
} lyap_run;

static void solve_lyap(lyap_run *r)
{
    mlpv_error e;
    build_lyap(&r->L, &r->P, &r->t, LYAP_A, 10);
    assert_int_equal(mlpv_lmi_solve(r->L, NULL, r->y, &r->info, &e), 0);
    assert_int_equal(r->info.outcome, MLPV_SDP_SOLVED);
}

static void test_lyapunov(void **state)
{
    const double *a = LYAP_A;
    lyap_run r;
    solve_lyap(&r);
    mlpv_lmi *L = r.L;
    const double *y = r.y;
    int t = r.t;
    mlpv_error e;
    assert_true(y[t] < -0.1);
    /* our own check: A'P + P A < 0 and P > 0 from the returned P */
    mlpv_mat Pv = {0}, F = {0};
    assert_int_equal(mlpv_lmi_sym_value(r.P, y, &Pv, &e), 0);
    double m00 = 2 * (a[0] * MLPV_AT(&Pv, 0, 0) + a[1] * MLPV_AT(&Pv, 1, 0));
    double m11 = 2 * (a[2] * MLPV_AT(&Pv, 0, 1) + a[3] * MLPV_AT(&Pv, 1, 1));
    double m01 = a[0] * MLPV_AT(&Pv, 0, 1) + a[1] * MLPV_AT(&Pv, 1, 1) +
                 MLPV_AT(&Pv, 0, 0) * a[2] + MLPV_AT(&Pv, 0, 1) * a[3];
    mlpv_mat M = {0};
    assert_int_equal(mlpv_mat_alloc(&M, 2, 2, &e), 0);
    MLPV_AT(&M, 0, 0) = m00, MLPV_AT(&M, 1, 1) = m11, MLPV_AT(&M, 0, 1) = MLPV_AT(&M, 1, 0) = m01;
    print_message("t = %.6g, lambda_max(A'P+PA) = %.6g\n", y[t], max_eig(&M));
    assert_true(max_eig(&M) < 0);
    assert_true(fabs(max_eig(&M) - y[t]) < 1e-5 * fabs(y[t]));
    /* the block evaluated by the layer agrees with the hand-made one */
    assert_int_equal(mlpv_lmi_eval(L, 0, y, &F, &e), 0);
    for (int i = 0; i < 4; i++)
        assert_true(fabs(F.data[i] - (M.data[i] - (i % 3 == 0 ? y[t] : 0))) < 1e-9);
    mlpv_mat_clear(&Pv), mlpv_mat_clear(&F), mlpv_mat_clear(&M);
    mlpv_lmi_free(L);
}

/* CSDP's iteration count (counted through its user_exit hook): the same problem solved again
 * with maxiter set to that count is solved in as many iterations, and with one fewer CSDP stops
 * at its limit (code 4, or 3 when its best point has reduced accuracy) after that many. A count
 * that is not CSDP's iterations (0, a constant, every call of the hook: near the end CSDP calls
 * it twice per iteration) fails one of these. Checked once by hand against CSDP's own printout
 * (printlevel 1): "Iter: 11" on this problem, the count 11. */
static void test_iterations(void **state)
{
    lyap_run r;
    solve_lyap(&r);
    mlpv_lmi *L = r.L;
    double *y = r.y;
    mlpv_sdp_info info = r.info;
    mlpv_error e;
    int it = info.iterations;
    print_message("CSDP: %d iterations\n", it);
    assert_true(it >= 2 && it <= 100);
    mlpv_sdp_options o;
    mlpv_sdp_options_default(&o);
    o.max_iter = it;
    assert_int_equal(mlpv_lmi_solve(L, &o, y, &info, &e), 0);
    print_message("maxiter %d: code %d, %d iterations\n", o.max_iter, info.code, info.iterations);
    assert_int_equal(info.code, 0);
    assert_int_equal(info.iterations, it);
    o.max_iter = it - 1;
    assert_int_equal(mlpv_lmi_solve(L, &o, y, &info, &e), 0);
    print_message("maxiter %d: code %d, %d iterations\n", o.max_iter, info.code, info.iterations);
    assert_true(info.code == 3 || info.code == 4);
    assert_int_equal(info.iterations, it - 1);
    mlpv_lmi_free(L);
}

/* P >= I and P <= -I cannot both hold. */
static void test_infeasible(void **state)
{
    mlpv_error e;
    mlpv_lmi *L = NULL;
    mlpv_lmi_sym P;
    int b1, b2;
    assert_int_equal(mlpv_lmi_create(&L, &e), 0);
    assert_int_equal(mlpv_lmi_symmetric(L, 2, &P, &e), 0);
    mlpv_mat I = {0};
    assert_int_equal(mlpv_mat_alloc(&I, 2, 2, &e), 0);
    MLPV_AT(&I, 0, 0) = MLPV_AT(&I, 1, 1) = 1;
    assert_int_equal(mlpv_lmi_block(L, 2, MLPV_LMI_PSD, &b1, &e), 0);
    assert_int_equal(mlpv_lmi_add_var(L, b1, 0, P, 1.0, &e), 0);
    assert_int_equal(mlpv_lmi_add_const(L, b1, 0, 0, &I, -1.0, &e), 0);
    assert_int_equal(mlpv_lmi_block(L, 2, MLPV_LMI_NSD, &b2, &e), 0);
    assert_int_equal(mlpv_lmi_add_var(L, b2, 0, P, 1.0, &e), 0);
    assert_int_equal(mlpv_lmi_add_const(L, b2, 0, 0, &I, 1.0, &e), 0);
    assert_int_equal(mlpv_lmi_objective(L, P.first, 1.0, &e), 0);
    double y[3];
    mlpv_sdp_info info;
    assert_int_equal(mlpv_lmi_solve(L, NULL, y, &info, &e), 0);
    print_message("outcome %s (CSDP %d)\n", mlpv_sdp_outcome_name(info.outcome), info.code);
    assert_int_equal(info.outcome, MLPV_SDP_INFEASIBLE);
    mlpv_mat_clear(&I);
    mlpv_lmi_free(L);
}

/* Bad problems are refused before CSDP sees them (it would exit()). */
static void test_refused(void **state)
{
    mlpv_error e;
    mlpv_lmi *L = NULL;
    int v1, v2, b;
    double y[2];
    assert_int_equal(mlpv_lmi_create(&L, &e), 0);
    assert_int_equal(mlpv_lmi_solve(L, NULL, y, NULL, &e), MLPV_EINVAL); /* empty */
    assert_int_equal(mlpv_lmi_scalar(L, &v1, &e), 0);
    assert_int_equal(mlpv_lmi_scalar(L, &v2, &e), 0);
    assert_int_equal(mlpv_lmi_block(L, 1, MLPV_LMI_PSD, &b, &e), 0);
    assert_int_equal(mlpv_lmi_add_scalar(L, b, 0, 0, v1, NULL, 1, 1.0, &e), 0);
    assert_int_equal(mlpv_lmi_solve(L, NULL, y, NULL, &e), MLPV_EINVAL); /* v2 unused */
    print_message("%s\n", e.message);
    assert_int_equal(mlpv_lmi_add_scalar(L, b, 0, 0, 7, NULL, 1, 1.0, &e), MLPV_EINVAL);
    assert_int_equal(mlpv_lmi_add_scalar(L, b, 0, 1, v1, NULL, 1, 1.0, &e), MLPV_EINVAL);
    assert_int_equal(mlpv_lmi_block(L, 0, MLPV_LMI_PSD, &b, &e), MLPV_EINVAL);
    mlpv_lmi_sym X;
    assert_int_equal(mlpv_lmi_symmetric(L, 200, &X, &e), MLPV_EINVAL); /* 20100 > limit */
    print_message("%s\n", e.message);
    mlpv_lmi_free(L);
    mlpv_lmi_free(NULL);
}

/* Concurrent solves are serialised and each gets its own right answer. */
static void *solve_thread(void *arg)
{
    double *res = arg, a[4] = {-1, 0, res[0], -2};
    mlpv_lmi *L;
    mlpv_lmi_sym P;
    int t;
    build_lyap(&L, &P, &t, a, 10);
    double y[4];
    mlpv_error e;
    mlpv_sdp_info info;
    res[1] = mlpv_lmi_solve(L, NULL, y, &info, &e) == 0 && info.outcome == MLPV_SDP_SOLVED
                 ? y[t]
                 : NAN;
    mlpv_lmi_free(L);
    return NULL;
}

static void test_threads(void **state)
{
    enum { NT = 4 };
    pthread_t th[NT];
    double res[NT][2], ref[NT][2];
    for (int i = 0; i < NT; i++) ref[i][0] = res[i][0] = 1.0 + i, solve_thread(ref[i]);
    for (int i = 0; i < NT; i++) assert_int_equal(pthread_create(&th[i], NULL, solve_thread, res[i]), 0);
    for (int i = 0; i < NT; i++) pthread_join(th[i], NULL);
    for (int i = 0; i < NT; i++) assert_true(res[i][1] == ref[i][1]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lambda_max), cmocka_unit_test(test_lyapunov), cmocka_unit_test(test_iterations),
        cmocka_unit_test(test_infeasible), cmocka_unit_test(test_refused),
        cmocka_unit_test(test_threads),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
