/* The LPV form: LFT of the outer plant and the Gamma blocks against mlpv_plant_frozen, the
 * Gamma blocks against the sine modes, the output rows against the time-varying
 * right-hand side, and bad channel choices. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mlpv/lpv.h"

#define L_SPAN 25.0
#define MU 8e3

/* 6-mode bridge; a quarter car (with tyre damping, so D_v != 0), a sprung mass, a force. */
static mlpv_plant *make_mixed(void)
{
    mlpv_error e;
    mlpv_continuum *c = NULL;
    double z = 0.03;
    assert_int_equal(mlpv_continuum_simply_supported(L_SPAN, MU, 0, 3, &z, 1, 6, &c, &e), 0);
    mlpv_vehicle *v = calloc(3, sizeof *v);
    assert_non_null(v);
    assert_int_equal(mlpv_vehicle_quarter_car(&v[0], 4000, 500, 3e5, 1.2e4, 2e6, 500, &e), 0);
    assert_int_equal(mlpv_vehicle_sprung_mass_freq(&v[1], 2e4, 3, 0.1, &e), 0);
    assert_int_equal(mlpv_vehicle_force(&v[2], 1e4, &e), 0);
    for (int i = 0; i < 3; i++)
        assert_int_equal(mlpv_vehicle_set_motion(&v[i], 14.0 - 7.0 * i, 20 + 3 * i, 0.3, &e), 0);
    mlpv_plant *p = NULL;
    assert_int_equal(mlpv_plant_create(c, v, 3, NULL, 9.81, MLPV_CONTACT_BILATERAL, &p, &e), 0);
    return p;
}

static const char *const IN_ALL[] = {"d", "road", "d2"};
static const char *const OUT_ALL[] = {"w@5", "v@7.5", "a@10", "W", "susp", "a@0"};

/* Largest |a - b| over the largest |a| (1 if a is all zero). */
static double mat_rel_diff(const mlpv_mat *a, const mlpv_mat *b)
{
    assert_int_equal(a->rows, b->rows);
    assert_int_equal(a->cols, b->cols);
    double d = 0, s = 0;
    for (int j = 0; j < a->cols; j++)
        for (int i = 0; i < a->rows; i++) {
            d = fmax(d, fabs(MLPV_AT(a, i, j) - MLPV_AT(b, i, j)));
            s = fmax(s, fabs(MLPV_AT(a, i, j)));
        }
    return d / (s > 0 ? s : 1);
}

static void test_channels_expand(void **state)
{
    (void)state;
    mlpv_plant *p = make_mixed();
    mlpv_lpv_channels ch;
    mlpv_error e;
    assert_int_equal(mlpv_lpv_channels_parse(p, IN_ALL, 3, OUT_ALL, 6, &ch, &e), 0);
    assert_int_equal(ch.nu, 3 + 3 + 1);
    assert_int_equal(ch.ny, 3 + 3 + 2 + 1); /* w v a, W1..W3, susp1 susp2, a@0 */
    assert_string_equal(ch.uname[3], "road1");
    assert_string_equal(ch.uname[6], "d2");
    assert_string_equal(ch.yname[3], "W1");
    assert_string_equal(ch.yname[6], "susp1");
    assert_string_equal(ch.yname[7], "susp2");
    /* quarter car: e_s is its state 1; sprung mass: e is its state 0 */
    assert_int_equal(ch.out_index[6], p->veh_offset[0] + 1);
    assert_int_equal(ch.out_index[7], p->veh_offset[1] + 0);
    mlpv_lpv_channels_clear(&ch);
    mlpv_plant_free(p);
}

/* Both sides sum the same products in a different order (the LFT adds one LU solve of
 * I - Delta D_qp, which is unit lower triangular up to a permutation: exact). Rounding is
 * then a few ulps of the largest term of each matrix: 1e-12 of its largest entry leaves a
 * margin of ~100 over double epsilon times the ~30 terms of a sum. */
static void test_lft_equals_frozen(void **state)
{
    (void)state;
    mlpv_plant *p = make_mixed();
    mlpv_lpv_channels ch;
    mlpv_error e;
    assert_int_equal(mlpv_lpv_channels_parse(p, IN_ALL, 3, OUT_ALL, 6, &ch, &e), 0);
    mlpv_ss outer;
    assert_int_equal(mlpv_lpv_outer(p, &ch, &outer, &e), 0);
    /* contacts on the span, at its ends, and off it (the extended domain) */
    const double zs[4][3] = {{3.3, 11.0, 20.5}, {0.0, 25.0, 12.5}, {-4, 30, 7}, {24.9, 0.1, -1}};
    const double zd[4][3] = {{20, 23, 26}, {-15, 0, 31}, {20, 20, 20}, {5, 40, 0}};
    for (int k = 0; k < 4; k++) {
        mlpv_ss fz, cl;
        mlpv_lpv_gamma g;
        assert_int_equal(mlpv_lpv_frozen(p, &ch, zs[k], zd[k], &fz, &e), 0);
        assert_int_equal(mlpv_lpv_gamma_eval(p, zs[k], zd[k], &g, &e), 0);
        assert_int_equal(mlpv_ss_lft(&outer, &g.Delta, &cl, &e), 0);
        double dA = mat_rel_diff(&fz.A, &cl.A), dB = mat_rel_diff(&fz.B, &cl.B);
        double dC = mat_rel_diff(&fz.C, &cl.C), dD = mat_rel_diff(&fz.D, &cl.D);
        print_message("point %d: LFT vs frozen: A %.1e B %.1e C %.1e D %.1e\n", k, dA, dB, dC, dD);
        assert_true(dA < 1e-12 && dB < 1e-12 && dC < 1e-12 && dD < 1e-12);
        /* The road input reaches W through D_v (tyre damping): D has entries. */
        assert_true(mlpv_mat_maxabs(&fz.D) > 0);
        for (int i = 0; i < ch.ny; i++)
            assert_string_equal(fz.yname[i], cl.yname[i]);
        for (int i = 0; i < ch.nu; i++)
            assert_string_equal(fz.uname[i], cl.uname[i]);
        mlpv_ss_clear(&fz), mlpv_ss_clear(&cl), mlpv_lpv_gamma_clear(&g);
    }
    mlpv_ss_clear(&outer);
    mlpv_lpv_channels_clear(&ch);
    mlpv_plant_free(p);
}

/* Gamma_nj = sqrt(2/(mu L)) sin(n pi zeta_j / L), Gamma'_nj its x-derivative, zero off the
 * span. The beam evaluates the sines by a recurrence: agreement to 1e-12 of the amplitude. */
static void test_gamma_blocks(void **state)
{
    (void)state;
    mlpv_plant *p = make_mixed();
    mlpv_error e;
    const double zs[3] = {3.3, 26.0, 17.2}, zd[3] = {1, 2, 3};
    mlpv_lpv_gamma g;
    assert_int_equal(mlpv_lpv_gamma_eval(p, zs, zd, &g, &e), 0);
    assert_true(g.real_modes);
    double amp = sqrt(2.0 / (MU * L_SPAN));
    for (int j = 0; j < 3; j++)
        for (int n = 0; n < 6; n++) {
            int in = zs[j] >= 0 && zs[j] <= L_SPAN;
            double k = (n + 1) * M_PI / L_SPAN;
            double phi = in ? amp * sin(k * zs[j]) : 0, dphi = in ? amp * k * cos(k * zs[j]) : 0;
            assert_true(fabs(MLPV_AT(&g.Gamma, n, j) - phi) < 1e-12 * amp);
            assert_true(fabs(MLPV_AT(&g.Gammap, n, j) - dphi) < 1e-12 * amp * k);
            /* u' = Gamma' qdot + diag(zetadot) Gamma'' q: the block's rows */
            assert_true(fabs(MLPV_AT(&g.Delta, g.ns + j, 3 + 6 + n) - phi) < 1e-12 * amp);
            assert_true(fabs(MLPV_AT(&g.Delta, g.ns + j, 3 + n) - zd[j] * dphi) <
                        1e-12 * amp * k * zd[j]);
        }
    mlpv_lpv_gamma_clear(&g);
    mlpv_plant_free(p);
}

/* Output rows against the time-varying plant at the same instant (smooth road): with the
 * input d set to the static weights (gravity enters there, Eq. 14), y = C x + D d is what
 * the right-hand side computes: W_j - d_j for W, cv(X).x' for a@X. Same products in a
 * different order: 1e-12 of the sum of the terms' magnitudes. */
static void test_rows_match_rhs(void **state)
{
    (void)state;
    mlpv_plant *p = make_mixed();
    mlpv_lpv_channels ch;
    mlpv_error e;
    assert_int_equal(mlpv_lpv_channels_parse(p, IN_ALL, 1, OUT_ALL, 6, &ch, &e), 0);
    int nx = p->nx, m = p->ncontacts;
    double t = 0.31, zeta[3], zetadot[3], W[3];
    double *x = calloc((size_t)nx, sizeof *x), *xd = calloc((size_t)nx, sizeof *x);
    for (int i = 0; i < nx; i++)
        x[i] = 1e-3 * cos(0.7 + 1.3 * i);
    mlpv_plant_contacts(p, t, zeta, zetadot);
    mlpv_plant_work *w = NULL;
    assert_int_equal(mlpv_plant_work_create(p, &w, &e), 0);
    mlpv_plant_rhs(p, w, t, x, NULL, xd, W);
    mlpv_ss fz;
    assert_int_equal(mlpv_lpv_frozen(p, &ch, zeta, zetadot, &fz, &e), 0);
    for (int r = 0; r < ch.ny; r++) {
        double y = 0, ref, scale = 0;
        for (int i = 0; i < nx; i++)
            y += MLPV_AT(&fz.C, r, i) * x[i];
        for (int i = 0; i < nx; i++)
            scale += fabs(MLPV_AT(&fz.C, r, i) * x[i]);
        for (int j = 0; j < m; j++) { /* inputs d1..dm */
            y += MLPV_AT(&fz.D, r, j) * p->d[j];
            scale += fabs(MLPV_AT(&fz.D, r, j) * p->d[j]);
        }
        if (ch.out_kind[r] == MLPV_OUT_FORCE) {
            ref = W[ch.out_index[r]] - p->d[ch.out_index[r]];
        } else if (ch.out_kind[r] == MLPV_OUT_A) {
            mlpv_plant_bridge(p, x, xd, ch.out_x[r], NULL, NULL, &ref);
        } else if (ch.out_kind[r] == MLPV_OUT_W) {
            mlpv_plant_bridge(p, x, NULL, ch.out_x[r], &ref, NULL, NULL);
        } else if (ch.out_kind[r] == MLPV_OUT_V) {
            mlpv_plant_bridge(p, x, NULL, ch.out_x[r], NULL, &ref, NULL);
        } else {
            ref = x[ch.out_index[r]];
        }
        print_message("%-6s C x = %+.6e, plant %+.6e\n", ch.yname[r], y, ref);
        assert_true(fabs(y - ref) <= 1e-12 * fmax(scale, 1e-300));
    }
    free(x), free(xd);
    mlpv_ss_clear(&fz);
    mlpv_plant_work_free(w);
    mlpv_lpv_channels_clear(&ch);
    mlpv_plant_free(p);
}

static void test_bad_channels(void **state)
{
    (void)state;
    mlpv_plant *p = make_mixed();
    mlpv_lpv_channels ch;
    mlpv_error e;
    const char *const out_ok[] = {"w@10"}, *const in_ok[] = {"d"};
    const struct {
        const char *in, *out, *msg;
    } bad[] = {
        {"x", "w@10", "unknown input"},      {"d0", "w@10", "not in 1..3"},
        {"d4", "w@10", "not in 1..3"},       {"dd", "w@10", "unknown input"},
        {"d", "w@30", "outside the span"},   {"d", "w@-1", "outside the span"},
        {"d", "q@1", "unknown output"},      {"d", "w@", "unknown output"},
        {"d", "w@1x", "unknown output"},     {"d", "Wx", "unknown output"},
        {"road", "w@nan", "unknown output"},
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        const char *in[] = {bad[k].in}, *out[] = {bad[k].out};
        mlpv_error_clear(&e);
        assert_int_equal(mlpv_lpv_channels_parse(p, in, 1, out, 1, &ch, &e), MLPV_EINVAL);
        print_message("%s / %s: %s\n", bad[k].in, bad[k].out, e.message);
        assert_non_null(strstr(e.message, bad[k].msg));
        assert_null(ch.in_kind);
    }
    assert_int_equal(mlpv_lpv_channels_parse(p, in_ok, 0, out_ok, 1, &ch, &e), MLPV_EINVAL);
    assert_int_equal(mlpv_lpv_channels_parse(p, in_ok, 1, out_ok, 0, &ch, &e), MLPV_EINVAL);
    mlpv_plant_free(p);

    /* susp with force vehicles only: no suspension anywhere */
    mlpv_continuum *c = NULL;
    double z = 0.02;
    assert_int_equal(mlpv_continuum_simply_supported(20, 1e4, 0, 2, &z, 1, 3, &c, &e), 0);
    mlpv_vehicle *v = calloc(1, sizeof *v);
    assert_int_equal(mlpv_vehicle_force(v, 1e4, &e), 0);
    assert_int_equal(mlpv_vehicle_set_motion(v, 0, 10, 0, &e), 0);
    assert_int_equal(mlpv_plant_create(c, v, 1, NULL, 9.81, 0, &p, &e), 0);
    const char *susp[] = {"susp"};
    assert_int_equal(mlpv_lpv_channels_parse(p, in_ok, 1, susp, 1, &ch, &e), MLPV_EINVAL);
    assert_non_null(strstr(e.message, "no vehicle has a suspension"));
    mlpv_plant_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_channels_expand), cmocka_unit_test(test_lft_equals_frozen),
        cmocka_unit_test(test_gamma_blocks),    cmocka_unit_test(test_rows_match_rhs),
        cmocka_unit_test(test_bad_channels),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
