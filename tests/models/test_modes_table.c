/* modes_table: the spline reproduces cubics exactly, a table of the simply supported
 * beam's own modes reproduces its frequencies, its shapes at O(h^4) and a sprung-mass
 * crossing; bad tables are rejected with file, line and column. */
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
#include "modes_table.h"

static const double L = 20, MU = 1e4, F1 = 2, ZETA = 0.03;
static char dir[64];

static int setup(void **state)
{
    snprintf(dir, sizeof dir, "/tmp/mlpv_modes_XXXXXX");
    return mkdtemp(dir) ? 0 : -1;
}

static int teardown(void **state)
{
    return rmdir(dir);
}

static void path_of(char *buf, size_t size, const char *name)
{
    snprintf(buf, size, "%s/%s", dir, name);
}

/* The simply supported beam's first N modes sampled at n points (uniform), as a CSV. */
static void write_ss_table(const char *path, int n, int N)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "# simply supported, L = %g, m = %g\nx", L, MU);
    for (int m = 0; m < N; m++)
        fprintf(f, ",phi%d", m + 1);
    fprintf(f, "\n");
    double amp = sqrt(2 / (MU * L));
    for (int i = 0; i < n; i++) {
        double x = L * i / (n - 1);
        fprintf(f, "%.17g", x);
        for (int m = 0; m < N; m++)
            fprintf(f, ",%.17g", amp * sin((m + 1) * M_PI * x / L));
        fprintf(f, "\n");
    }
    assert_int_equal(fclose(f), 0);
}

static mlpv_continuum *from_csv(const char *path, const double *f_hz)
{
    mlpv_modes_csv t;
    mlpv_error e;
    mlpv_status st = mlpv__modes_table_read_csv(path, &t, &e);
    if (st) print_error("%s\n", e.message);
    assert_int_equal(st, MLPV_OK);
    mlpv_continuum *c = NULL;
    st = mlpv_continuum_modes_table(t.n, t.x, t.phi, t.N, f_hz, &ZETA, 1, MU, &c, &e);
    if (st) print_error("%s\n", e.message);
    assert_int_equal(st, MLPV_OK);
    mlpv__modes_csv_clear(&t);
    return c;
}

/* A not-a-knot spline is exact for cubics: phi = a x (L - x) (x + 7) on 9 uneven knots,
 * values and slopes to 1e-12 of their scale (rounding in the tridiagonal solve). */
static void test_cubic_exact(void **state)
{
    double x[9] = {0, 1.5, 2, 5, 8.25, 11, 15, 18.5, 20}, phi[9];
    /* a from int_0^L (x (L - x) (x + 7))^2 dx by Simpson on 600 panels (~1e-9 relative):
     * it only has to pass the 1 % mass check, the comparison uses the same a */
    double I = 0, h = L / 600;
    for (int i = 0; i <= 600; i++) {
        double t = i * h, p = t * (L - t) * (t + 7);
        I += (i == 0 || i == 600 ? 1 : (i % 2 ? 4 : 2)) * p * p * h / 3;
    }
    double a = 1 / sqrt(MU * I);
    for (int i = 0; i < 9; i++)
        phi[i] = a * x[i] * (L - x[i]) * (x[i] + 7);
    mlpv_continuum *c = NULL;
    mlpv_error e;
    double f = 1.7;
    assert_int_equal(mlpv_continuum_modes_table(9, x, phi, 1, &f, &ZETA, 1, MU, &c, &e), 0);
    assert_string_equal(c->model, "modes_table");
    double worst = 0, worstd = 0, scale = a * L * L * L;
    for (int i = 0; i <= 1000; i++) {
        double t = L * i / 1000, cw[2], cx[2];
        c->eval(c, t, NULL, cw, NULL, cx);
        double ex = a * t * (L - t) * (t + 7);
        double dex = a * (-3 * t * t + 2 * (L - 7) * t + 7 * L);
        worst = fmax(worst, fabs(cw[0] - ex) / scale);
        worstd = fmax(worstd, fabs(cx[0] - dex) / (scale / L));
    }
    print_message("cubic: value error %.2e, slope error %.2e (relative to the scale)\n", worst,
                  worstd);
    assert_true(worst < 1e-12 && worstd < 1e-12);
    assert_true(fabs(c->a21[0] + pow(2 * M_PI * f, 2)) < 1e-12 * pow(2 * M_PI * f, 2));
    mlpv_continuum_free(c);
}

/* Shape and slope errors of the table of the simply supported modes against the sines. */
static void shape_errors(int n, int N, double *ew, double *ex)
{
    char p[128];
    path_of(p, sizeof p, "ss.csv");
    write_ss_table(p, n, N);
    double fr[10];
    for (int m = 0; m < N; m++)
        fr[m] = F1 * (m + 1) * (m + 1);
    mlpv_continuum *c = from_csv(p, fr), *s = NULL;
    mlpv_error e;
    assert_int_equal(mlpv_continuum_simply_supported(L, MU, 0, F1, &ZETA, 1, N, &s, &e), 0);
    for (int m = 0; m < N; m++) { /* frequencies exactly (the same doubles, up to 2 pi f) */
        assert_true(fabs(c->a21[m] / s->a21[m] - 1) < 1e-14);
        assert_true(fabs(c->a22[m] / s->a22[m] - 1) < 1e-14);
    }
    double amp = sqrt(2 / (MU * L)), cw[20], cx[20], sw[20], sx[20];
    *ew = *ex = 0;
    for (int i = 0; i <= 4000; i++) {
        double x = L * i / 4000;
        c->eval(c, x, NULL, cw, NULL, cx);
        s->eval(s, x, NULL, sw, NULL, sx);
        for (int m = 0; m < N; m++) {
            *ew = fmax(*ew, fabs(cw[m] - sw[m]) / amp);
            *ex = fmax(*ex, fabs(cx[m] - sx[m]) / (amp * (m + 1) * M_PI / L));
        }
    }
    mlpv_continuum_free(c);
    mlpv_continuum_free(s);
    unlink(p);
}

/* 201 points (h = 0.1 m), 10 modes: frequencies identical; shapes within the cubic-spline
 * bound (5/384) h^4 max|phi''''| = (5/384) (h k_10)^4 amp = 7.9e-6 amp (k_10 = 10 pi / L;
 * the not-a-knot ends may add a little: tolerance 2x), and halving h divides the shape
 * error by ~16 (O(h^4): asserted > 12) and the slope error by ~8 (O(h^3): > 6). */
static void test_ss_modes_reproduced(void **state)
{
    double ew1, ex1, ew2, ex2;
    shape_errors(201, 10, &ew1, &ex1);
    shape_errors(401, 10, &ew2, &ex2);
    double bound = 5.0 / 384 * pow(0.1 * 10 * M_PI / L, 4);
    print_message("h = 0.1: shape %.2e (bound %.2e), slope %.2e; h = 0.05: shape %.2e, slope "
                  "%.2e; ratios %.1f, %.1f\n",
                  ew1, bound, ex1, ew2, ex2, ew1 / ew2, ex1 / ex2);
    assert_true(ew1 < 2 * bound);
    assert_true(ew1 / ew2 > 12 && ex1 / ex2 > 6);
}

static double peak_mid(mlpv_continuum *c)
{
    mlpv_error e;
    mlpv_vehicle *v = calloc(1, sizeof *v);
    assert_non_null(v);
    assert_int_equal(mlpv_vehicle_sprung_mass_freq(v, 3e4, 15, 0.1, &e), 0);
    assert_int_equal(mlpv_vehicle_set_motion(v, 0, 30, 0, &e), 0);
    mlpv_plant *p = NULL;
    assert_int_equal(mlpv_plant_create(c, v, 1, NULL, 9.81, MLPV_CONTACT_BILATERAL, &p, &e), 0);
    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    double mid = L / 2;
    o.points = &mid;
    o.npoints = 1;
    o.rtol = 1e-9;
    o.atol = 1e-14;
    mlpv_sim_result r;
    assert_int_equal(mlpv_simulate(p, &o, &r, &e), 0);
    double wmax = 0;
    for (int i = 0; i < r.nt; i++)
        wmax = fmax(wmax, r.w[i]);
    mlpv_sim_result_clear(&r);
    mlpv_plant_free(p);
    return wmax;
}

/* A 30 t sprung mass (15 Hz) crossing at 30 m/s: the table run's peak midspan deflection
 * equals the simply supported run's to 1e-4. Both integrate at rtol 1e-9 (integration
 * error ~1e-8), and the spline's shape error is below 1e-5 of the mode amplitudes, so
 * the difference left is far inside 1e-4. */
static void test_crossing(void **state)
{
    char p[128];
    path_of(p, sizeof p, "ss5.csv");
    write_ss_table(p, 201, 5);
    double fr[5];
    for (int m = 0; m < 5; m++)
        fr[m] = F1 * (m + 1) * (m + 1);
    mlpv_continuum *c = from_csv(p, fr), *s = NULL;
    mlpv_error e;
    assert_int_equal(mlpv_continuum_simply_supported(L, MU, 0, F1, &ZETA, 1, 5, &s, &e), 0);
    double wt = peak_mid(c), ws = peak_mid(s);
    print_message("crossing: peak midspan deflection table %.9e, simply supported %.9e, "
                  "relative difference %.2e\n",
                  wt, ws, fabs(wt / ws - 1));
    assert_true(fabs(wt / ws - 1) < 1e-4);
    unlink(p);
}

/* ---- bad tables ------------------------------------------------------------------ */

static void expect_bad_csv(const char *name, const char *text, const char *want)
{
    char p[128];
    path_of(p, sizeof p, name);
    FILE *f = fopen(p, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
    mlpv_modes_csv t;
    mlpv_error e;
    mlpv_status st = mlpv__modes_table_read_csv(p, &t, &e);
    char full[256];
    snprintf(full, sizeof full, "%s:%s", p, want);
    if (st == MLPV_OK || !strstr(e.message, full))
        print_error("%s: got status %d \"%s\", want \"%s\"\n", name, st, st ? e.message : "", full);
    assert_int_equal(st, MLPV_EINVAL);
    assert_non_null(strstr(e.message, full));
    assert_null(t.x);
    unlink(p);
}

#define ROWS "0,0,0\n5,0.004,0.004\n10,0.0056,0\n15,0.004,-0.004\n"
static void test_bad_tables(void **state)
{
    expect_bad_csv("unsorted.csv", "x,phi1,phi2\n" ROWS "12,0,0\n",
                   "6:1: x must increase (got 12 after 15)");
    expect_bad_csv("missing.csv", "x,phi1,phi2\n0,0,0\n5,0.004\n10,0,0\n15,0,0\n",
                   "3:8: 2 columns, the header has 3 (phi2 missing)");
    expect_bad_csv("extra.csv", "x,phi1,phi2\n0,0,0\n5,0.004,1,2\n10,0,0\n15,0,0\n",
                   "3:11: more than the 3 columns of the header");
    expect_bad_csv("nan.csv", "# a comment\nx, phi1, phi2\n0,0,0\n5, nan,0.004\n10,0,0\n15,0,0\n",
                   "4:4: column 2 (phi1) must be finite (got nan)"); /* the column of the cell, not of the blank before it */
    expect_bad_csv("word.csv", "x,phi1,phi2\n0,0,0\n5,0.004,abc\n10,0,0\n15,0,0\n",
                   "3:9: column 3 (phi2) is not a number");
    expect_bad_csv("noheader.csv", "0,0,0\n5,1,1\n", "1:1: expected a header row");
    expect_bad_csv("start.csv", "x,phi1\n\n  1,0\n5,0.004\n10,0\n15,0\n",
                   "3:3: the first x must be 0");
    expect_bad_csv("short.csv", "x,phi1\n0,0\n5,1\n10,0\n", " needs at least 4 rows");
    /* a file that does not exist: EIO */
    mlpv_modes_csv t;
    mlpv_error e;
    assert_int_equal(mlpv__modes_table_read_csv("/nonexistent/modes.csv", &t, &e), MLPV_EIO);
}

/* The constructor's physics checks: not mass-normalised (unit-amplitude sines: int m phi^2
 * = m L / 2 = 1e5) names the mode and the integral; non-zero ends; bad frequencies. */
static void test_bad_modes(void **state)
{
    enum { n = 101 };
    double x[n], phi[2 * n], f[2] = {2, 8};
    double amp = sqrt(2 / (MU * L));
    for (int i = 0; i < n; i++) {
        x[i] = L * i / (n - 1);
        phi[i] = amp * sin(M_PI * x[i] / L);
        phi[n + i] = 0.9 * amp * sin(2 * M_PI * x[i] / L); /* integral 0.81 */
    }
    mlpv_continuum *c = NULL;
    mlpv_error e;
    assert_int_equal(mlpv_continuum_modes_table(n, x, phi, 2, f, &ZETA, 1, MU, &c, &e),
                     MLPV_EINVAL);
    print_message("%s\n", e.message);
    assert_non_null(strstr(e.message, "mode 2 is not mass-normalised: integral m phi^2 = 0.81"));
    assert_null(c);
    for (int i = 0; i < n; i++)
        phi[n + i] = amp * cos(M_PI * x[i] / L);
    assert_int_equal(mlpv_continuum_modes_table(n, x, phi, 2, f, &ZETA, 1, MU, &c, &e),
                     MLPV_EINVAL);
    assert_non_null(strstr(e.message, "mode 2 does not vanish at the supports"));
    assert_int_equal(mlpv_continuum_modes_table(n, x, phi, 1, (double[]){-1}, &ZETA, 1, MU, &c, &e),
                     MLPV_EINVAL);
    assert_int_equal(mlpv_continuum_modes_table(3, x, phi, 1, f, &ZETA, 1, MU, &c, &e),
                     MLPV_EINVAL);
    assert_null(c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cubic_exact), cmocka_unit_test(test_ss_modes_reproduced),
        cmocka_unit_test(test_crossing),    cmocka_unit_test(test_bad_tables),
        cmocka_unit_test(test_bad_modes),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
