/* The gridded controller (mlpv/lpvctrl.h) and mlpv synthesize on a file, against independent
 * references:
 *  - mlpv_lpvctrl_eval reproduces a multilinear function exactly: a 2-parameter controller
 *    whose matrices at the grid points are M0 + a M1 + b M2 + a b M3 gives that function
 *    inside the grid and its value at the clamped point outside (to round-off, 1e-14
 *    relative: a handful of additions of O(1) terms);
 *  - controller.json read back by the mlpv-lpv reader (what mlpv analyze does) holds the
 *    library's A_K bit for bit, and its frozen eigenvalues (mlpv_lpvsys_frozen_analysis) are
 *    those of the library's A_K (mlpv_mat_eig) to round-off;
 *  - controller.h, compiled by the system's C compiler and run at grid points, between
 *    them, outside the grid and at NaN, gives what mlpv_lpvctrl_eval gives (the same
 *    operations in the same order, numbers with 17 digits: bit for bit is expected; the
 *    bound 1e-15 of the matrix's largest entry leaves room for a compiler that contracts
 *    w * m + out into one FMA), for a bilinear 2-parameter rate-dependent controller, the
 *    synthesised 5-point one and a static state feedback (no controller states);
 *  - mlpv synthesize on tests/cli/data/lpv_small_plant.json (the small plant of
 *    test_lpvsyn_of.c, read back and compared entry for entry), and on the same plant as a
 *    format 2 .mat file written here, finds the library call's
 *    gamma and gamma_opt to 1e-9 relative (the same computation: only the JSON digits
 *    could differ, and they are 17). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "mlpv/lpv_file.h"
#include "mlpv/lpvctrl.h"
#include "mat_out.h" /* lpv/io: the small plant as a .mat source */

/* q'' = -1.5 q - 0.2 q' + w1 + u, z = [q; u], y = q + w2 (test_lpvsyn_of.c small_plant). */
static void small_plant(mlpv_lpvsys *s)
{
    int c[1] = {1};
    mlpv_error err;
    assert_int_equal(mlpv_lpvsys_alloc(s, 1, c, 2, 3, 3, 0, &err), MLPV_OK);
    s->param[0].values[0] = 0.5;
    const double A[4] = {0, -1.5, 1, -0.2};
    memcpy(s->A, A, sizeof A);
    s->B[1] = 1, s->B[5] = 1;       /* B1 = [0 0; 1 0], B2 = [0; 1] */
    s->C[0] = 1, s->C[2] = 1;       /* C1 = [1 0; 0 0], C2 = [1 0] */
    s->D[1 + 3 * 2] = 1;            /* D12 = [0; 1] */
    s->D[2 + 3 * 1] = 1;            /* D21 = [0 1] */
    s->partition[0] = 2, s->partition[1] = 1, s->partition[2] = 2, s->partition[3] = 1;
}

/* The small plant on rho in [0, 1] (A21 = -(1 + rho)), 5 points, |rho'| <= 0.5, basis [1, rho]
 * (test_lpvsyn_of.c): a certified controller that depends on rho'. */
static void gridded_plant(mlpv_lpvsys *s)
{
    mlpv_lpvsys one;
    small_plant(&one);
    int c[1] = {5};
    mlpv_error err;
    assert_int_equal(mlpv_lpvsys_alloc(s, 1, c, 2, 3, 3, 2, &err), MLPV_OK);
    s->param[0].rate[0] = -0.5, s->param[0].rate[1] = 0.5;
    for (int k = 0; k < 5; k++) {
        double rho = k / 4.0;
        s->param[0].values[k] = rho;
        memcpy(s->A + 4 * k, one.A, 4 * sizeof *s->A), memcpy(s->B + 6 * k, one.B, 6 * sizeof *s->B);
        memcpy(s->C + 6 * k, one.C, 6 * sizeof *s->C), memcpy(s->D + 9 * k, one.D, 9 * sizeof *s->D);
        s->A[4 * k + 1] = -(1 + rho);
        s->basis[2 * k] = 1, s->basis[2 * k + 1] = rho, s->grad[2 * k] = 0, s->grad[2 * k + 1] = 1;
    }
    memcpy(s->partition, one.partition, sizeof s->partition);
    mlpv_lpvsys_clear(&one);
}

/* The certified rate-dependent output-feedback result on the gridded plant (s filled too). */
static void gridded_result(mlpv_lpvsys *s, mlpv_lpvsyn_of_result *r)
{
    gridded_plant(s);
    mlpv_lpvsyn_options o;
    mlpv_lpvsyn_options_default(&o);
    o.basis = o.ybasis = MLPV_LPVNORM_FILE_BASIS; /* X and Y on [1, rho] */
    mlpv_error err;
    assert_int_equal(mlpv_lpvsyn_output_feedback(s, &o, r, &err), MLPV_OK);
    assert_int_equal(r->status, MLPV_CERT_CERTIFIED);
}

/* Entry e of the multilinear test function at (a, b): M0 + a M1 + b M2 + a b M3 with
 * entries from e (any fixed numbers will do). */
static double bilinear(int which, int e, double a, double b)
{
    double m0 = 1 + which + 0.5 * e, m1 = 0.25 * (e + 1), m2 = -0.75 + 0.1 * e, m3 = 0.3 - 0.05 * which;
    return m0 + a * m1 + b * m2 + a * b * m3;
}

/* A 2-parameter rate-dependent controller (nk = 2, ny = 1, nu = 3) on a uneven 3 x 4 grid
 * (a: -1, 0.5, 2; b: 0, 1, 1.5, 4) whose matrices at the grid points are bilinear(m, e, a, b)
 * (m = 0..3: A, B, C, D; 4, 5: A_rate for a', b'). */
static void bilinear_controller(mlpv_lpvctrl *c)
{
    mlpv_lpvsys g;
    int cnt[2] = {3, 4};
    mlpv_error err;
    assert_int_equal(mlpv_lpvsys_alloc(&g, 2, cnt, 2, 4, 1, 0, &err), MLPV_OK);
    const double av[3] = {-1, 0.5, 2}, bv[4] = {0, 1, 1.5, 4};
    memcpy(g.param[0].values, av, sizeof av), memcpy(g.param[1].values, bv, sizeof bv);
    g.partition[0] = 1, g.partition[1] = 3, g.partition[2] = 0, g.partition[3] = 1;
    mlpv_lpvsyn_of_result r;
    memset(&r, 0, sizeof r);
    r.npoints = 12, r.nx = 2, r.ny = 1, r.nu = 3, r.nparams = 2, r.rate_dependent = 1;
    r.AK = calloc(12, sizeof *r.AK), r.BK = calloc(12, sizeof *r.BK), r.CK = calloc(12, sizeof *r.CK);
    r.DK = calloc(12, sizeof *r.DK), r.AK_rate = calloc(24, sizeof *r.AK_rate);
    for (int k = 0; k < 12; k++) {
        double a = av[k / 4], b = bv[k % 4];
        mlpv_mat *M[4] = {&r.AK[k], &r.BK[k], &r.CK[k], &r.DK[k]};
        int rows[4] = {2, 2, 3, 3}, cols[4] = {2, 1, 2, 1};
        for (int m = 0; m < 4; m++) {
            assert_int_equal(mlpv_mat_alloc(M[m], rows[m], cols[m], &err), MLPV_OK);
            for (int e = 0; e < rows[m] * cols[m]; e++) MLPV_AT(M[m], e % rows[m], e / rows[m]) = bilinear(m, e, a, b);
        }
        for (int i = 0; i < 2; i++) {
            mlpv_mat *R = &r.AK_rate[k * 2 + i];
            assert_int_equal(mlpv_mat_alloc(R, 2, 2, &err), MLPV_OK);
            for (int e = 0; e < 4; e++) MLPV_AT(R, e % 2, e / 2) = bilinear(4 + i, e, a, b);
        }
    }
    assert_int_equal(mlpv_lpvctrl_from_of(&g, &r, c, &err), MLPV_OK);
    mlpv_lpvsyn_of_result_clear(&r);
    mlpv_lpvsys_clear(&g);
}

static void test_eval_multilinear(void **state)
{
    (void)state;
    mlpv_lpvctrl c;
    bilinear_controller(&c);
    double worst = 0;
    const double ta[7] = {-3, -1, -0.2, 0.5, 1.7, 2, 9}, tb[7] = {-1, 0, 0.3, 1, 1.25, 3.9, 6};
    const double rate[2] = {0.7, -1.3};
    for (int i = 0; i < 7; i++)
        for (int j = 0; j < 7; j++) {
            double rho[2] = {ta[i], tb[j]}, A[4], B[2], C[6], D[3];
            mlpv_lpvctrl_eval(&c, rho, rate, A, B, C, D);
            double a = fmin(fmax(ta[i], -1), 2), b = fmin(fmax(tb[j], 0), 4); /* clamped */
            double *out[4] = {A, B, C, D};
            int n[4] = {4, 2, 6, 3};
            for (int m = 0; m < 4; m++)
                for (int e = 0; e < n[m]; e++) {
                    double want = bilinear(m, e, a, b);
                    if (m == 0) want += rate[0] * bilinear(4, e, a, b) + rate[1] * bilinear(5, e, a, b);
                    worst = fmax(worst, fabs(out[m][e] - want) / fmax(1, fabs(want)));
                }
        }
    printf("multilinear eval: worst relative error %.3g over 49 points (inside, on and outside the grid)\n", worst);
    assert_true(worst < 1e-14);
    mlpv_lpvctrl_clear(&c);
}

/* controller.json of the rate-dependent 5-point controller, read back by the reader. */
static void test_json_reads_back(void **state)
{
    (void)state;
    mlpv_lpvsys s;
    mlpv_lpvsyn_of_result r;
    gridded_result(&s, &r);
    mlpv_error err;
    mlpv_lpvctrl c;
    assert_int_equal(mlpv_lpvctrl_from_of(&s, &r, &c, &err), MLPV_OK);
    assert_non_null(c.A_rate);
    char dir[] = "/tmp/test_lpvctrl.XXXXXX", path[200];
    assert_non_null(mkdtemp(dir));
    assert_int_equal(mlpv_lpvctrl_write_json(dir, "gridded plant", &c, &err), MLPV_OK);
    assert_int_equal(mlpv_lpvctrl_write_mat(dir, "gridded plant", &c, &err), MLPV_OK);
    const char *files[2] = {"controller.json", "controller.mat"};
    for (int f = 0; f < 2; f++) {
        snprintf(path, sizeof path, "%s/%s", dir, files[f]);
        mlpv_lpvsys back;
        assert_int_equal(mlpv_lpv_file_read(path, &back, &err), MLPV_OK);
        assert_int_equal(back.npoints, 5), assert_int_equal(back.nx, 2);
        assert_int_equal(back.nu, 1), assert_int_equal(back.ny, 1);
        assert_true(back.param[0].rate[0] == -0.5 && back.param[0].rate[1] == 0.5);
        mlpv_lpvsys_frozen_result fr;
        assert_int_equal(mlpv_lpvsys_frozen_analysis(&back, 0, 1, 0, 1, &fr, &err), MLPV_OK);
        double worst = 0;
        for (int k = 0; k < 5; k++) {
            for (int e = 0; e < 4; e++) assert_true(back.A[4 * k + e] == MLPV_AT(&r.AK[k], e % 2, e / 2));
            assert_true(back.B[2 * k] == MLPV_AT(&r.BK[k], 0, 0) && back.D[k] == MLPV_AT(&r.DK[k], 0, 0));
            double re[2], im[2];
            assert_int_equal(mlpv_mat_eig(&r.AK[k], re, im, &err), MLPV_OK);
            for (int a = 0; a < 2; a++) { /* each library eigenvalue among the read-back ones */
                double best = INFINITY;
                for (int b = 0; b < 2; b++)
                    best = fmin(best, hypot(re[a] - fr.re[2 * k + b], im[a] - fr.im[2 * k + b]));
                worst = fmax(worst, best / hypot(re[a], im[a]));
            }
        }
        printf("%s: A_K read back bit for bit; eigenvalues agree to %.3g relative\n", files[f], worst);
        assert_true(worst <= 1e-13);
        mlpv_lpvsys_frozen_result_clear(&fr);
        mlpv_lpvsys_clear(&back);
        unlink(path);
    }
    rmdir(dir);
    mlpv_lpvctrl_clear(&c);
    mlpv_lpvsyn_of_result_clear(&r);
    mlpv_lpvsys_clear(&s);
}

/* Points to evaluate: per parameter its grid values, midpoints, quarter points, one below and
 * one above the grid (and NaN for the first parameter once), every combination for up to two
 * parameters; a rate per point. Written as "rho_0 rate_0 rho_1 rate_1 .." lines; returns n. */
static int make_points(const mlpv_lpvctrl *c, double *pts, int max)
{
    double axis[2][64];
    int na[2] = {0, 0};
    for (int i = 0; i < c->nparams; i++) {
        const double *v = c->param[i].values;
        int n = c->param[i].count;
        for (int j = 0; j < n; j++) {
            axis[i][na[i]++] = v[j];
            if (j + 1 < n) axis[i][na[i]++] = 0.5 * (v[j] + v[j + 1]), axis[i][na[i]++] = 0.75 * v[j] + 0.25 * v[j + 1];
        }
        axis[i][na[i]++] = v[0] - 1, axis[i][na[i]++] = v[n - 1] + 1;
    }
    if (c->nparams == 1) na[1] = 1;
    int m = 0;
    for (int a = 0; a < na[0]; a++)
        for (int b = 0; b < na[1] && m < max; b++, m++) {
            double *p = pts + (size_t)m * 2 * c->nparams;
            p[0] = m == 3 ? NAN : axis[0][a], p[1] = 0.3 * (m % 5) - 0.6;
            if (c->nparams == 2) p[2] = axis[1][b], p[3] = 0.1 * (m % 7) - 0.3;
        }
    return m;
}

static const char driver[] =
    "#include <stdio.h>\n#include \"controller.h\"\n"
    "int main(void)\n{\n"
    "    double rho[LPVCTRL_NPARAMS], rate[LPVCTRL_NPARAMS], A[LPVCTRL_NK * LPVCTRL_NK + 1];\n"
    "    double B[LPVCTRL_NK * LPVCTRL_NY + 1], C[LPVCTRL_NU * LPVCTRL_NK + 1], D[LPVCTRL_NU * LPVCTRL_NY + 1];\n"
    "    for (;;) {\n"
    "        for (int i = 0; i < LPVCTRL_NPARAMS; i++)\n"
    "            if (scanf(\"%lf %lf\", &rho[i], &rate[i]) != 2) return 0;\n"
    "        lpvctrl_eval(rho, rate, A, B, C, D);\n"
    "        for (int e = 0; e < LPVCTRL_NK * LPVCTRL_NK; e++) printf(\"%.17g \", A[e]);\n"
    "        for (int e = 0; e < LPVCTRL_NK * LPVCTRL_NY; e++) printf(\"%.17g \", B[e]);\n"
    "        for (int e = 0; e < LPVCTRL_NU * LPVCTRL_NK; e++) printf(\"%.17g \", C[e]);\n"
    "        for (int e = 0; e < LPVCTRL_NU * LPVCTRL_NY; e++) printf(\"%.17g \", D[e]);\n"
    "        printf(\"\\n\");\n"
    "    }\n}\n";

/* Compile controller.h of c with the driver, run it on the points, compare with the library:
 * returns the worst difference relative to each matrix's largest entry over the grid. */
static double header_against_library(const mlpv_lpvctrl *c, int *npoints)
{
    char dir[] = "/tmp/test_lpvctrl_h.XXXXXX", path[300], cmd[1200];
    assert_non_null(mkdtemp(dir));
    mlpv_error err;
    assert_int_equal(mlpv_lpvctrl_write_header(dir, "test", c, &err), MLPV_OK);
    snprintf(path, sizeof path, "%s/driver.c", dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(driver, f);
    fclose(f);
    snprintf(cmd, sizeof cmd, "cd '%s' && cc -std=c11 -O2 -Wall -Wextra -pedantic -Werror driver.c -o driver", dir);
    assert_int_equal(system(cmd), 0);
    static double pts[4096];
    int n = make_points(c, pts, (int)(sizeof pts / sizeof pts[0]) / (2 * c->nparams));
    snprintf(path, sizeof path, "%s/points.txt", dir);
    assert_non_null(f = fopen(path, "w"));
    for (int m = 0; m < n; m++) {
        for (int i = 0; i < 2 * c->nparams; i++) fprintf(f, "%.17g ", pts[(size_t)m * 2 * c->nparams + i]);
        fputc('\n', f);
    }
    fclose(f);
    snprintf(cmd, sizeof cmd, "cd '%s' && ./driver <points.txt >values.txt", dir);
    assert_int_equal(system(cmd), 0);
    snprintf(path, sizeof path, "%s/values.txt", dir);
    assert_non_null(f = fopen(path, "r"));
    size_t size[4] = {(size_t)c->nk * c->nk, (size_t)c->nk * c->ny, (size_t)c->nu * c->nk, (size_t)c->nu * c->ny};
    const double *stack[4] = {c->A, c->B, c->C, c->D};
    double scale[4] = {0, 0, 0, 0}, worst = 0, out[4][64];
    for (int m = 0; m < 4; m++) {
        assert_true(size[m] <= 64);
        for (size_t e = 0; e < size[m] * c->npoints; e++) scale[m] = fmax(scale[m], fabs(stack[m][e]));
        if (m == 0 && c->A_rate) /* the rate term at |rate| <= 0.6 */
            for (size_t e = 0; e < size[0] * c->npoints * c->nparams; e++) scale[0] = fmax(scale[0], 0.6 * fabs(c->A_rate[e]));
    }
    for (int m = 0; m < n; m++) {
        double rho[MLPV_LPVSYS_MAX_PARAMS], rate[MLPV_LPVSYS_MAX_PARAMS];
        for (int i = 0; i < c->nparams; i++) rho[i] = pts[(size_t)m * 2 * c->nparams + 2 * i], rate[i] = pts[(size_t)m * 2 * c->nparams + 2 * i + 1];
        mlpv_lpvctrl_eval(c, rho, rate, out[0], out[1], out[2], out[3]);
        for (int k = 0; k < 4; k++)
            for (size_t e = 0; e < size[k]; e++) {
                double h;
                assert_int_equal(fscanf(f, "%lf", &h), 1);
                assert_true(isfinite(h));
                worst = fmax(worst, fabs(h - out[k][e]) / fmax(scale[k], 1e-300));
            }
    }
    fclose(f);
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
    *npoints = n;
    return worst;
}

static void test_header_against_library(void **state)
{
    (void)state;
    if (system("command -v cc >/dev/null 2>&1") != 0) skip();
    mlpv_lpvctrl c;
    mlpv_error err;
    int n;
    bilinear_controller(&c);
    double w = header_against_library(&c, &n);
    printf("controller.h, bilinear 2-parameter controller: %d points, worst difference %.3g (of the largest entry)\n", n, w);
    assert_true(w <= 1e-15);
    mlpv_lpvctrl_clear(&c);
    mlpv_lpvsys s;
    mlpv_lpvsyn_of_result r;
    gridded_result(&s, &r);
    assert_int_equal(mlpv_lpvctrl_from_of(&s, &r, &c, &err), MLPV_OK);
    w = header_against_library(&c, &n);
    printf("controller.h, synthesised 5-point rate-dependent controller: %d points, worst %.3g\n", n, w);
    assert_true(w <= 1e-15);
    mlpv_lpvctrl_clear(&c);
    mlpv_lpvsyn_sf_result sf;
    mlpv_lpvsyn_options o;
    mlpv_lpvsyn_options_default(&o);
    assert_int_equal(mlpv_lpvsyn_state_feedback(&s, &o, &sf, &err), MLPV_OK);
    assert_int_equal(mlpv_lpvctrl_from_sf(&s, &sf, &c, &err), MLPV_OK);
    assert_int_equal(c.nk, 0);
    w = header_against_library(&c, &n);
    printf("controller.h, state feedback (static gain): %d points, worst %.3g\n", n, w);
    assert_true(w <= 1e-15);
    mlpv_lpvctrl_clear(&c);
    mlpv_lpvsyn_sf_result_clear(&sf);
    mlpv_lpvsyn_of_result_clear(&r);
    mlpv_lpvsys_clear(&s);
}

/* The number after "key": in synthesize.json (cJSON prints "key":<TAB>value). */
static double json_number(const char *text, const char *key)
{
    char pat[64];
    snprintf(pat, sizeof pat, "\"%s\":", key);
    const char *p = strstr(text, pat);
    return p ? strtod(p + strlen(pat), NULL) : NAN;
}

/* The plant s as DIR/plant.mat in the format 2 layout (with its partition). */
static void write_plant_mat(const char *dir, const mlpv_lpvsys *s)
{
    mlpv__mat_file w;
    mlpv_error err;
    const double *values[1] = {s->param[0].values};
    int count[1] = {s->param[0].count};
    char pname[1][MLPV_NAME_LEN] = {"rho"};
    double part[4] = {s->partition[0], s->partition[1], s->partition[2], s->partition[3]};
    size_t n = (size_t)s->nx, nu = (size_t)s->nu, ny = (size_t)s->ny, N = (size_t)s->npoints;
    assert_int_equal(mlpv__mat_begin(&w, dir, "plant.mat", &err), MLPV_OK);
    mlpv_status st = mlpv__mat_put_string(&w, "format", "mlpv-lpv", &err);
    if (!st) st = mlpv__mat_put_names(&w, "parameter_names", (const char(*)[MLPV_NAME_LEN])pname, 1, &err);
    if (!st) st = mlpv__mat_put_vectors(&w, "parameter_values", values, count, 1, &err);
    if (!st) st = mlpv__mat_put_double(&w, "A", s->A, n, n, N, 0, &err);
    if (!st) st = mlpv__mat_put_double(&w, "B", s->B, n, nu, N, 0, &err);
    if (!st) st = mlpv__mat_put_double(&w, "C", s->C, ny, n, N, 0, &err);
    if (!st) st = mlpv__mat_put_double(&w, "D", s->D, ny, nu, N, 0, &err);
    if (!st) st = mlpv__mat_put_double(&w, "partition", part, 1, 4, 0, 0, &err);
    if (!st) st = mlpv__mat_put_scalar(&w, "format_version", 2, &err);
    assert_int_equal(mlpv__mat_end(&w, st, "format_version", 2, &err), MLPV_OK);
}

/* mlpv synthesize SOURCE -o DIR/run: gamma and gamma_opt from its synthesize.json. */
static void run_cli(const char *source, const char *dir, double *g, double *gopt)
{
    char cmd[3000], out[300];
    snprintf(out, sizeof out, "%s/run", dir);
    snprintf(cmd, sizeof cmd, "'%s/mlpv' synthesize '%s' -o '%s' -q", getenv("MLPV_BINARY_DIR"), source, out);
    assert_int_equal(system(cmd), 0);
    snprintf(cmd, sizeof cmd, "%s/synthesize.json", out);
    FILE *f = fopen(cmd, "r");
    assert_non_null(f);
    static char text[1 << 16];
    size_t n = fread(text, 1, sizeof text - 1, f);
    text[n] = 0;
    fclose(f);
    *g = json_number(text, "gamma"), *gopt = json_number(text, "gamma_opt");
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", out);
    assert_int_equal(system(cmd), 0);
}

static void test_cli_equals_library(void **state)
{
    (void)state;
    const char *src = getenv("MLPV_SOURCE_DIR"), *bin = getenv("MLPV_BINARY_DIR");
    if (!src || !bin) skip();
    char file[1024];
    snprintf(file, sizeof file, "%s/tests/cli/data/lpv_small_plant.json", src);
    mlpv_lpvsys s, ref;
    mlpv_error err;
    assert_int_equal(mlpv_lpv_file_read(file, &s, &err), MLPV_OK);
    small_plant(&ref); /* the file holds exactly the test's plant */
    assert_int_equal(s.nx, ref.nx), assert_int_equal(s.nu, ref.nu), assert_int_equal(s.ny, ref.ny);
    assert_memory_equal(s.partition, ref.partition, sizeof s.partition);
    assert_memory_equal(s.A, ref.A, 4 * sizeof *s.A), assert_memory_equal(s.B, ref.B, 6 * sizeof *s.B);
    assert_memory_equal(s.C, ref.C, 6 * sizeof *s.C), assert_memory_equal(s.D, ref.D, 9 * sizeof *s.D);
    mlpv_lpvsyn_options o;
    mlpv_lpvsyn_options_default(&o);
    mlpv_lpvsyn_of_result r;
    assert_int_equal(mlpv_lpvsyn_output_feedback(&ref, &o, &r, &err), MLPV_OK);
    assert_int_equal(r.status, MLPV_CERT_CERTIFIED);
    char dir[] = "/tmp/test_lpvctrl_cli.XXXXXX", mat[200];
    assert_non_null(mkdtemp(dir));
    write_plant_mat(dir, &ref);
    snprintf(mat, sizeof mat, "%s/plant.mat", dir);
    const char *sources[2] = {file, mat};
    for (int i = 0; i < 2; i++) {
        double g, gopt;
        run_cli(sources[i], dir, &g, &gopt);
        printf("mlpv synthesize %s: gamma %.10g gamma_opt %.10g; library: %.10g %.10g\n", i ? ".mat" : ".json", g,
               gopt, r.gamma, r.gamma_opt);
        assert_true(fabs(g / r.gamma - 1) <= 1e-9 && fabs(gopt / r.gamma_opt - 1) <= 1e-9);
    }
    unlink(mat);
    rmdir(dir);
    mlpv_lpvsyn_of_result_clear(&r);
    mlpv_lpvsys_clear(&ref);
    mlpv_lpvsys_clear(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_eval_multilinear),
        cmocka_unit_test(test_json_reads_back),
        cmocka_unit_test(test_header_against_library),
        cmocka_unit_test(test_cli_equals_library),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
