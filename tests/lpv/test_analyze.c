/* The frozen-parameter sweep: closed-form norms of a single-mode bridge, eigenvalues with the
 * vehicles off the span, an unstable vehicle (inf handling), results independent of the
 * thread count bit for bit, and the grid-to-contacts mapping. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mlpv/analyze.h"

static mlpv_plant *make_plant(int nmodes, double zeta_b, int kind, double speed)
{
    mlpv_error e;
    mlpv_continuum *c = NULL;
    assert_int_equal(mlpv_continuum_simply_supported(20, 1e4, 0, 2, &zeta_b, 1, nmodes, &c, &e), 0);
    int nveh = kind == 0 ? 1 : 3;
    mlpv_vehicle *v = calloc((size_t)nveh, sizeof *v);
    assert_non_null(v);
    if (kind == 0) { /* one moving force */
        assert_int_equal(mlpv_vehicle_force(&v[0], 1e4, &e), 0);
    } else { /* sprung mass, quarter car, sprung mass */
        assert_int_equal(mlpv_vehicle_sprung_mass_freq(&v[0], 3e4, 15, 0.1, &e), 0);
        assert_int_equal(mlpv_vehicle_quarter_car(&v[1], 4000, 500, 3e5, 1.2e4, 2e6, 500, &e), 0);
        assert_int_equal(mlpv_vehicle_sprung_mass_freq(&v[2], 2e4, 1.5, 0.1, &e), 0);
    }
    for (int i = 0; i < nveh; i++)
        assert_int_equal(mlpv_vehicle_set_motion(&v[i], -15.0 * i, speed, 0, &e), 0);
    mlpv_plant *p = NULL;
    assert_int_equal(mlpv_plant_create(c, v, nveh, NULL, 9.81, 0, &p, &e), 0);
    return p;
}

static void channels(const mlpv_plant *p, const char *in, const char *out, mlpv_lpv_channels *ch)
{
    const char *i1[] = {in}, *o1[] = {out};
    mlpv_error e;
    assert_int_equal(mlpv_lpv_channels_parse(p, i1, 1, o1, 1, ch, &e), 0);
}

/* Mode 1 alone, force d at zeta, output w@x: G(s) = k / (s^2 + 2 z w s + w^2) with
 * k = phi(x) phi(zeta). H2^2 = k^2 / (4 z w^3); |G| peaks at w sqrt(1 - 2 z^2) with
 * k / (2 z w^2 sqrt(1 - z^2)). H2 comes from a Lyapunov solve: 1e-10 relative is ~1e5
 * epsilons for a 2-state system. H-infinity is certified to [lower, lower (1 + 2 tol)] with
 * tol 1e-9, so 1e-8 relative; the peak frequency to sqrt(1e-8) relative (the peak is
 * quadratic in the frequency). The eigenvalues are -z w +- j w sqrt(1 - z^2). */
static void test_single_mode_closed_form(void **state)
{
    (void)state;
    double z = 0.05, x = 7.0;
    mlpv_plant *p = make_plant(1, z, 0, 10);
    mlpv_lpv_channels ch;
    channels(p, "d", "w@7", &ch);
    double pos[9] = {-3, 0.5, 2, 5, 7, 10, 13.3, 19.9, 24};
    mlpv_analyze_opts o;
    mlpv_analyze_opts_default(&o);
    o.npos = 9, o.position = pos, o.hinf_tol = 1e-9;
    mlpv_analysis r;
    mlpv_error e;
    assert_int_equal(mlpv_analyze(p, &ch, &o, &r, &e), 0);
    double w = 2 * M_PI * 2, amp = sqrt(2.0 / (1e4 * 20));
    for (int k = 0; k < 9; k++) {
        double zeta = pos[k];
        double kk =
            (zeta >= 0 && zeta <= 20) ? amp * sin(M_PI * x / 20) * amp * sin(M_PI * zeta / 20) : 0;
        double h2 = fabs(kk) / sqrt(4 * z * w * w * w);
        double hi = fabs(kk) / (2 * z * w * w * sqrt(1 - z * z)), wp = w * sqrt(1 - 2 * z * z);
        print_message("zeta %5.1f: h2 %.10e (%.10e), hinf %.10e (%.10e) at %.6f (%.6f)\n", zeta,
                      r.h2[k], h2, r.hinf[k], hi, r.hinf_freq[k], wp);
        assert_true(fabs(r.time[k] - zeta / 10) < 1e-14);
        assert_true(fabs(r.abscissa[k] + z * w) < 1e-12 * w);
        assert_true(fabs(r.min_damping[k] - z) < 1e-12);
        assert_int_equal(r.lyap[k], 1);
        if (kk == 0) {
            assert_true(r.h2[k] == 0 && r.hinf[k] == 0);
            continue;
        }
        assert_true(fabs(r.h2[k] / h2 - 1) < 1e-10);
        assert_true(fabs(r.hinf[k] / hi - 1) < 1e-8);
        assert_true(fabs(r.hinf_freq[k] / wp - 1) < 1e-4);
    }
    mlpv_analysis_clear(&r);
    mlpv_lpv_channels_clear(&ch);
    mlpv_plant_free(p);
}

static int cmp_ev(const void *a, const void *b)
{
    const double *x = a, *y = b;
    if (x[0] != y[0]) return x[0] < y[0] ? -1 : 1;
    return (x[1] > y[1]) - (x[1] < y[1]);
}

/* Every vehicle off the span (grid positions well before and after): the frozen A is block
 * diagonal, so its eigenvalues are the bridge's and each vehicle's own. dgeev is backward
 * stable: errors ~ eps ||A|| (||A|| ~ k_t / m_a = 4e3 here); 1e-10 ||A|| is a wide margin. */
static void test_off_span_eigenvalues(void **state)
{
    (void)state;
    mlpv_plant *p = make_plant(5, 0.02, 1, 30);
    mlpv_lpv_channels ch;
    channels(p, "d", "w@10", &ch);
    int nx = p->nx, N = p->cont->nmodes;
    double pos[2] = {-1, 60.5}; /* everyone before the span / everyone past it */
    mlpv_analyze_opts o;
    mlpv_analyze_opts_default(&o);
    o.npos = 2, o.position = pos;
    mlpv_analysis r;
    mlpv_error e;
    assert_int_equal(mlpv_analyze(p, &ch, &o, &r, &e), 0);
    double *ref = calloc(2 * (size_t)nx, sizeof *ref), *got = calloc(2 * (size_t)nx, sizeof *got);
    double *re = calloc((size_t)nx, sizeof *re), *im = calloc((size_t)nx, sizeof *im);
    assert_int_equal(mlpv_continuum_eigenvalues(p->cont, re, im, &e), 0);
    int n = 0;
    for (int i = 0; i < 2 * N; i++)
        ref[2 * n] = re[i], ref[2 * n + 1] = im[i], n++;
    double anorm = 0;
    for (int v = 0; v < p->nveh; v++) {
        const mlpv_vehicle *veh = &p->veh[v];
        mlpv_mat A = {veh->ns, veh->ns, veh->ns, veh->A};
        assert_int_equal(mlpv_mat_eig(&A, re, im, &e), 0);
        for (int i = 0; i < veh->ns; i++)
            ref[2 * n] = re[i], ref[2 * n + 1] = im[i], n++;
        anorm = fmax(anorm, mlpv_mat_maxabs(&A));
    }
    assert_int_equal(n, nx);
    qsort(ref, (size_t)nx, 2 * sizeof *ref, cmp_ev);
    for (int k = 0; k < 2; k++) {
        for (int i = 0; i < nx; i++)
            got[2 * i] = r.eig_re[k * nx + i], got[2 * i + 1] = r.eig_im[k * nx + i];
        qsort(got, (size_t)nx, 2 * sizeof *got, cmp_ev);
        double worst = 0;
        for (int i = 0; i < 2 * nx; i++)
            worst = fmax(worst, fabs(got[i] - ref[i]));
        print_message("position %g: worst eigenvalue difference %.2e (||A|| ~ %.1e)\n", pos[k],
                      worst, anorm);
        assert_true(worst < 1e-10 * anorm);
        for (int j = 0; j < p->ncontacts; j++)
            assert_true(r.zeta[k * p->ncontacts + j] < 0 || r.zeta[k * p->ncontacts + j] > 20);
    }
    free(ref), free(got), free(re), free(im);
    mlpv_analysis_clear(&r);
    mlpv_lpv_channels_clear(&ch);
    mlpv_plant_free(p);
}

/* A sprung mass with negative damping (not constructible from a scenario; through the C
 * API): unstable wherever it is, so abscissa > 0, min_damping < 0, h2 = hinf = inf, lyap 0. */
static void test_unstable_inf(void **state)
{
    (void)state;
    mlpv_plant *p = make_plant(3, 0.02, 0, 10);
    mlpv_error e;
    /* replace the force vehicle by a negatively damped sprung mass */
    mlpv_continuum *c = NULL;
    double zb = 0.02, m = 2e4, k = m * pow(2 * M_PI * 3, 2), cc = -2 * 0.05 * sqrt(k * m);
    mlpv_plant_free(p);
    assert_int_equal(mlpv_continuum_simply_supported(20, 1e4, 0, 2, &zb, 1, 3, &c, &e), 0);
    mlpv_vehicle *v = calloc(1, sizeof *v);
    assert_int_equal(mlpv_vehicle_sprung_mass(v, m, k, 0, &e), 0);
    v->A[1 + 2 * 1] = -cc / m, v->B[1] = cc / m, v->C[1] = cc, v->D[0] = -cc, v->contact_c[0] = cc;
    assert_int_equal(mlpv_vehicle_set_motion(v, 0, 10, 0, &e), 0);
    assert_int_equal(mlpv_plant_create(c, v, 1, NULL, 9.81, 0, &p, &e), 0);
    mlpv_lpv_channels ch;
    channels(p, "d", "w@10", &ch);
    double pos[3] = {-5, 10, 30};
    mlpv_analyze_opts o;
    mlpv_analyze_opts_default(&o);
    o.npos = 3, o.position = pos;
    mlpv_analysis r;
    assert_int_equal(mlpv_analyze(p, &ch, &o, &r, &e), 0);
    for (int i = 0; i < 3; i++) {
        print_message("position %g: abscissa %g, min damping %g, h2 %g, hinf %g, lyap %d\n", pos[i],
                      r.abscissa[i], r.min_damping[i], r.h2[i], r.hinf[i], r.lyap[i]);
        assert_true(r.abscissa[i] > 0);
        assert_true(r.min_damping[i] < 0);
        assert_true(isinf(r.h2[i]) && r.h2[i] > 0);
        assert_true(isinf(r.hinf[i]) && r.hinf[i] > 0);
        assert_int_equal(r.lyap[i], 0);
    }
    assert_int_equal(r.nfailed, 0);
    mlpv_analysis_clear(&r);
    mlpv_lpv_channels_clear(&ch);
    mlpv_plant_free(p);
}

#define SAME(field, n) assert_memory_equal(a->field, b->field, (size_t)(n) * sizeof *a->field)

static void same_results(const mlpv_analysis *a, const mlpv_analysis *b)
{
    int n = a->npoints;
    assert_int_equal(n, b->npoints);
    SAME(time, n), SAME(abscissa, n), SAME(min_damping, n), SAME(h2, n), SAME(hinf, n);
    SAME(hinf_freq, n), SAME(lyap, n), SAME(hinf_iterations, n);
    SAME(eig_re, n * a->nx), SAME(eig_im, n * a->nx), SAME(zeta, n * a->ncontacts);
}

/* 37 positions (not a multiple of the block) x 2 speeds, 1 to 5 threads: every number equal
 * bit for bit (memcmp), warm starts included. */
static void test_threads_identical(void **state)
{
    (void)state;
    mlpv_plant *p = make_plant(6, 0.05, 1, 30);
    mlpv_lpv_channels ch;
    const char *in[] = {"d", "road"}, *out[] = {"w@10", "W"};
    mlpv_error e;
    assert_int_equal(mlpv_lpv_channels_parse(p, in, 2, out, 2, &ch, &e), 0);
    double pos[37], speeds[2] = {20, 30};
    for (int i = 0; i < 37; i++)
        pos[i] = -5 + 2.0 * i;
    mlpv_analysis r[4];
    int thr[4] = {1, 2, 3, 5};
    for (int t = 0; t < 4; t++) {
        mlpv_analyze_opts o;
        mlpv_analyze_opts_default(&o);
        o.npos = 37, o.position = pos, o.nspeeds = 2, o.speeds = speeds, o.threads = thr[t];
        o.block = 5;
        assert_int_equal(mlpv_analyze(p, &ch, &o, &r[t], &e), 0);
        print_message("%d thread(s): %.3f s\n", thr[t], r[t].seconds);
        if (t) same_results(&r[0], &r[t]);
    }
    /* W has a road feedthrough (tyre damping): D != 0 so every H2 is inf */
    for (int k = 0; k < r[0].npoints; k++)
        assert_true(isinf(r[0].h2[k]));
    for (int t = 0; t < 4; t++)
        mlpv_analysis_clear(&r[t]);
    mlpv_lpv_channels_clear(&ch);
    mlpv_plant_free(p);
}

/* Vehicle 1 at 0 m at t = 0 with 30 m/s, the others 15 and 30 m behind: at X = 10 the time
 * is 1/3 s and the contacts are at 10, -5, -20. Speed axis 20 m/s: same positions, t = 0.5.
 * Behind the start (X = -6): the t = 0 offsets, t = -0.2. A braking vehicle (stops at 25 m)
 * at X = 40: offsets of the stop, speeds 0, time NAN. Exact arithmetic but for 1/3. */
static void test_grid_contacts(void **state)
{
    (void)state;
    mlpv_plant *p = make_plant(2, 0.02, 1, 30);
    mlpv_error e;
    double z[3], zd[3], t;
    assert_int_equal(mlpv_analyze_contacts(p, 10, 0, z, zd, &t, &e), 0);
    assert_true(fabs(t - 1.0 / 3) < 1e-15);
    assert_true(fabs(z[0] - 10) < 1e-13 && fabs(z[1] + 5) < 1e-13 && fabs(z[2] + 20) < 1e-13);
    assert_true(zd[0] == 30 && zd[1] == 30 && zd[2] == 30);
    assert_int_equal(mlpv_analyze_contacts(p, 10, 20, z, zd, &t, &e), 0);
    assert_true(t == 0.5 && z[0] == 10 && z[1] == -5 && z[2] == -20 && zd[2] == 20);
    assert_int_equal(mlpv_analyze_contacts(p, -6, 0, z, zd, &t, &e), 0);
    assert_true(fabs(t + 0.2) < 1e-15 && z[0] == -6 && z[1] == -21 && z[2] == -36);
    for (int i = 0; i < 3; i++) /* brake at 18 m/s^2 from 30 m/s: stops after 25 m */
        assert_int_equal(mlpv_vehicle_set_motion(&p->veh[i], -15.0 * i, 30, -18, &e), 0);
    assert_int_equal(mlpv_analyze_contacts(p, 40, 0, z, zd, &t, &e), 0);
    assert_true(isnan(t) && fabs(z[0] - 40) < 1e-12 && fabs(z[1] - 25) < 1e-12);
    assert_true(zd[0] == 0 && zd[1] == 0);
    assert_int_equal(mlpv_analyze_contacts(p, NAN, 0, z, zd, &t, &e), MLPV_EINVAL);
    mlpv_plant_free(p);
}

static void test_bad_options(void **state)
{
    (void)state;
    mlpv_plant *p = make_plant(2, 0.02, 0, 10);
    mlpv_lpv_channels ch;
    channels(p, "d", "w@10", &ch);
    mlpv_analyze_opts o;
    mlpv_analysis r;
    mlpv_error e;
    double pos[2] = {0, NAN}, sp[1] = {-3};
    mlpv_analyze_opts_default(&o);
    o.npos = 0, o.position = pos;
    assert_int_equal(mlpv_analyze(p, &ch, &o, &r, &e), MLPV_EINVAL);
    o.npos = 2;
    assert_int_equal(mlpv_analyze(p, &ch, &o, &r, &e), MLPV_EINVAL);
    o.npos = 1, o.nspeeds = 1, o.speeds = sp;
    assert_int_equal(mlpv_analyze(p, &ch, &o, &r, &e), MLPV_EINVAL);
    mlpv_analysis_clear(&r);
    mlpv_lpv_channels_clear(&ch);
    mlpv_plant_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_single_mode_closed_form),
        cmocka_unit_test(test_off_span_eigenvalues),
        cmocka_unit_test(test_unstable_inf),
        cmocka_unit_test(test_threads_identical),
        cmocka_unit_test(test_grid_contacts),
        cmocka_unit_test(test_bad_options),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
