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
 *  - headers with different prefixes (and one with the default names), each in its own
 *    translation unit, link into one program and each gives what the library gives for its
 *    controller (1e-15 as above); hostile prefixes are refused with nothing written;
 *  - controller.json read back by mlpv_lpvctrl_read (mlpv export --header) holds the
 *    controller bit for bit and gives the same header bytes as the library's controller;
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

/* One controller's part of the test program: run_I reads "rho rate .." lines from in and
 * prints the matrices, through the header written with prefix P (LPVCTRL_ and lpvctrl_ below
 * are replaced by P's spelling, @H@ by the header's name, @I@ by the index). */
static const char driver[] =
    "#include <stdio.h>\n#include \"@H@\"\n"
    "void run_@I@(FILE *in, FILE *out);\n"
    "void run_@I@(FILE *in, FILE *out)\n{\n"
    "    double rho[LPVCTRL_NPARAMS], rate[LPVCTRL_NPARAMS], A[LPVCTRL_NK * LPVCTRL_NK + 1];\n"
    "    double B[LPVCTRL_NK * LPVCTRL_NY + 1], C[LPVCTRL_NU * LPVCTRL_NK + 1], D[LPVCTRL_NU * LPVCTRL_NY + 1];\n"
    "    for (;;) {\n"
    "        for (int i = 0; i < LPVCTRL_NPARAMS; i++)\n"
    "            if (fscanf(in, \"%lf %lf\", &rho[i], &rate[i]) != 2) return;\n"
    "        lpvctrl_eval(rho, rate, A, B, C, D);\n"
    "        for (int e = 0; e < LPVCTRL_NK * LPVCTRL_NK; e++) fprintf(out, \"%.17g \", A[e]);\n"
    "        for (int e = 0; e < LPVCTRL_NK * LPVCTRL_NY; e++) fprintf(out, \"%.17g \", B[e]);\n"
    "        for (int e = 0; e < LPVCTRL_NU * LPVCTRL_NK; e++) fprintf(out, \"%.17g \", C[e]);\n"
    "        for (int e = 0; e < LPVCTRL_NU * LPVCTRL_NY; e++) fprintf(out, \"%.17g \", D[e]);\n"
    "        fprintf(out, \"\\n\");\n"
    "    }\n}\n";

/* The driver for controller i with prefix p (header h<i>.h) into dir/u<i>.c. */
static void write_driver(const char *dir, int i, const char *p)
{
    char path[300], up[64];
    size_t n = strlen(p);
    assert_true(n < sizeof up);
    for (size_t e = 0; e <= n; e++) up[e] = (char)(p[e] >= 'a' && p[e] <= 'z' ? p[e] - 'a' + 'A' : p[e]);
    snprintf(path, sizeof path, "%s/u%d.c", dir, i);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    for (const char *c = driver; *c;)
        if (!strncmp(c, "LPVCTRL_", 8)) fprintf(f, "%s_", up), c += 8;
        else if (!strncmp(c, "lpvctrl_", 8)) fprintf(f, "%s_", p), c += 8;
        else if (!strncmp(c, "@H@", 3)) fprintf(f, "h%d.h", i), c += 3;
        else if (!strncmp(c, "@I@", 3)) fprintf(f, "%d", i), c += 3;
        else fputc(*c++, f);
    fclose(f);
}

/* The values the program printed for controller c (values<i>.txt) against the library at
 * the same points: the worst difference relative to each matrix's largest entry. */
static double compare_values(const char *path, const mlpv_lpvctrl *c, const double *pts, int n)
{
    FILE *f = fopen(path, "r");
    assert_non_null(f);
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
    double extra;
    assert_int_equal(fscanf(f, "%lf", &extra), EOF); /* no more values than points */
    fclose(f);
    return worst;
}

/* The headers of nc controllers, written with prefixes pre[i] (each as h<i>.h, with its
 * driver in its own translation unit u<i>.c), compiled and linked into one program, run on
 * each controller's points, compared with the library: worst[i] as in compare_values. */
static void headers_against_library(const mlpv_lpvctrl *const *cs, const char *const *pre, int nc, double *worst,
                                    int *npoints)
{
    char dir[] = "/tmp/test_lpvctrl_h.XXXXXX", path[300], cmd[1600], name[32];
    assert_non_null(mkdtemp(dir));
    mlpv_error err;
    snprintf(path, sizeof path, "%s/main.c", dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs("#include <stdio.h>\n", f);
    for (int i = 0; i < nc; i++) fprintf(f, "void run_%d(FILE *in, FILE *out);\n", i);
    fputs("int main(void)\n{\n    char p[32], v[32];\n", f);
    for (int i = 0; i < nc; i++)
        fprintf(f, "    {\n        snprintf(p, sizeof p, \"points%d.txt\"), snprintf(v, sizeof v, \"values%d.txt\");\n"
                   "        FILE *in = fopen(p, \"r\"), *out = fopen(v, \"w\");\n"
                   "        if (!in || !out) return 1;\n        run_%d(in, out);\n        fclose(in), fclose(out);\n    }\n",
                i, i, i);
    fputs("    return 0;\n}\n", f);
    fclose(f);
    size_t used = (size_t)snprintf(cmd, sizeof cmd, "cd '%s' && cc -std=c11 -O2 -Wall -Wextra -pedantic -Werror main.c", dir);
    static double pts[8][4096];
    for (int i = 0; i < nc; i++) {
        assert_true(i < 8);
        snprintf(name, sizeof name, "h%d.h", i);
        assert_int_equal(mlpv_lpvctrl_write_header_as(dir, name, "test", cs[i], pre[i], &err), MLPV_OK);
        write_driver(dir, i, pre[i]);
        used += (size_t)snprintf(cmd + used, sizeof cmd - used, " u%d.c", i);
        npoints[i] = make_points(cs[i], pts[i], (int)(sizeof pts[i] / sizeof pts[i][0]) / (2 * cs[i]->nparams));
        snprintf(path, sizeof path, "%s/points%d.txt", dir, i);
        assert_non_null(f = fopen(path, "w"));
        for (int m = 0; m < npoints[i]; m++) {
            for (int e = 0; e < 2 * cs[i]->nparams; e++) fprintf(f, "%.17g ", pts[i][(size_t)m * 2 * cs[i]->nparams + e]);
            fputc('\n', f);
        }
        fclose(f);
    }
    snprintf(cmd + used, sizeof cmd - used, " -o driver && ./driver");
    assert_int_equal(system(cmd), 0);
    for (int i = 0; i < nc; i++) {
        snprintf(path, sizeof path, "%s/values%d.txt", dir, i);
        worst[i] = compare_values(path, cs[i], pts[i], npoints[i]);
    }
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

/* One controller with the default prefix (the names users of controller.h have today). */
static double header_against_library(const mlpv_lpvctrl *c, int *npoints)
{
    const char *pre = MLPV_LPVCTRL_PREFIX;
    double w;
    headers_against_library(&c, &pre, 1, &w, npoints);
    return w;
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

/* Two controllers (and a third with the default names) in one program: their headers with
 * different prefixes, each in its own translation unit, link together (no symbol is defined
 * twice: before the prefix both defined lpvctrl_eval) and each gives what the library gives
 * for its own controller (bit for bit expected, 1e-15 as above). */
static void test_prefixes_link_together(void **state)
{
    (void)state;
    if (system("command -v cc >/dev/null 2>&1") != 0) skip();
    mlpv_lpvctrl c[3];
    mlpv_error err;
    bilinear_controller(&c[0]);
    mlpv_lpvsys s;
    mlpv_lpvsyn_of_result r;
    gridded_result(&s, &r);
    assert_int_equal(mlpv_lpvctrl_from_of(&s, &r, &c[1], &err), MLPV_OK);
    mlpv_lpvsyn_sf_result sf;
    mlpv_lpvsyn_options o;
    mlpv_lpvsyn_options_default(&o);
    assert_int_equal(mlpv_lpvsyn_state_feedback(&s, &o, &sf, &err), MLPV_OK);
    assert_int_equal(mlpv_lpvctrl_from_sf(&s, &sf, &c[2], &err), MLPV_OK);
    const mlpv_lpvctrl *cs[3] = {&c[0], &c[1], &c[2]};
    const char *pre[3] = {"ctrl_a", "span2_b", MLPV_LPVCTRL_PREFIX};
    double w[3];
    int n[3];
    headers_against_library(cs, pre, 3, w, n);
    for (int i = 0; i < 3; i++) {
        printf("prefix %s in one program with the others: %d points, worst difference %.3g\n", pre[i], n[i], w[i]);
        assert_true(w[i] <= 1e-15);
    }
    for (int i = 0; i < 3; i++) mlpv_lpvctrl_clear(&c[i]);
    mlpv_lpvsyn_sf_result_clear(&sf);
    mlpv_lpvsyn_of_result_clear(&r);
    mlpv_lpvsys_clear(&s);
}

/* The prefix reaches code: what the rule admits, and hostile or clashing ones refused by the
 * writer with nothing written. */
static void test_prefix_rule(void **state)
{
    (void)state;
    const char *good[] = {"lpvctrl", "a", "ctrl_a", "span2_b", "k0", "bridge_12", "e", "e_1", "lcd", "fen", "tssk", NULL};
    const char *bad[] = {"", "A", "Ctrl", "1a", "_a", "a_", "a__b", "a-b", "a b", "a;b", "a/*", "a\n#define",
                         "lpvctrl_eval(){}int x", "mlpv", "mlpvx", "is_k", "total", "strong", "memo", "sig", "signal",
                         "e1", "ex", "lc", "atomic", "mtx", "pri", "scn", "wcs_k", "thrd",
                         /* C11 7.31: LC_X_.., FE_.., ATOMIC_X_.. and cnd_x_eval, mtx_k_eval .. */
                         "lc_x", "fe", "fe_k", "atomic_k", "cnd_x", "mtx_k", "thrd_a", "tss_b",
                         "abcdefghijklmnopqrstuvwxyz0123456", NULL};
    for (int i = 0; good[i]; i++) assert_true(mlpv_lpvctrl_prefix_valid(good[i]));
    for (int i = 0; bad[i]; i++) {
        if (mlpv_lpvctrl_prefix_valid(bad[i])) fail_msg("prefix '%s' accepted", bad[i]);
    }
    assert_false(mlpv_lpvctrl_prefix_valid(NULL));
    assert_true(mlpv_lpvctrl_prefix_valid("abcdefghijklmnopqrstuvwxyz012345")); /* 32: the longest */
    mlpv_lpvctrl c;
    mlpv_error err;
    bilinear_controller(&c);
    char dir[] = "/tmp/test_lpvctrl_p.XXXXXX", path[300];
    assert_non_null(mkdtemp(dir));
    assert_int_equal(mlpv_lpvctrl_write_header_as(dir, "x.h", "test", &c, "x;system(\"id\");int y", &err), MLPV_EINVAL);
    assert_non_null(strstr(err.message, "prefix"));
    snprintf(path, sizeof path, "%s/x.h", dir);
    assert_int_equal(access(path, F_OK), -1);
    assert_int_equal(rmdir(dir), 0); /* nothing left behind, no temporary either */
    mlpv_lpvctrl_clear(&c);
}

/* controller.json read back by mlpv_lpvctrl_read (what mlpv export --header does) holds the
 * controller bit for bit, and the header written from it is the same bytes as the header
 * written from the library's controller (the same prefix): for the rate-dependent 5-point
 * controller and the static gain (no controller states). */
static void test_header_from_json(void **state)
{
    (void)state;
    mlpv_lpvsys s;
    mlpv_lpvsyn_of_result r;
    mlpv_lpvsyn_sf_result sf;
    mlpv_lpvsyn_options o;
    mlpv_error err;
    gridded_result(&s, &r);
    mlpv_lpvsyn_options_default(&o);
    assert_int_equal(mlpv_lpvsyn_state_feedback(&s, &o, &sf, &err), MLPV_OK);
    for (int which = 0; which < 2; which++) {
        mlpv_lpvctrl c, b;
        assert_int_equal(which ? mlpv_lpvctrl_from_sf(&s, &sf, &c, &err) : mlpv_lpvctrl_from_of(&s, &r, &c, &err),
                         MLPV_OK);
        char dir[] = "/tmp/test_lpvctrl_x.XXXXXX", path[300];
        assert_non_null(mkdtemp(dir));
        assert_int_equal(mlpv_lpvctrl_write_json(dir, "plant */ x", &c, &err), MLPV_OK);
        assert_int_equal(mlpv_lpvctrl_write_header_as(dir, "one.h", "plant */ x", &c, "beam", &err), MLPV_OK);
        char *source = NULL;
        snprintf(path, sizeof path, "%s/controller.json", dir);
        if (mlpv_lpvctrl_read(path, &b, &source, &err)) fail_msg("%s", err.message);
        assert_string_equal(source, "plant */ x");
        assert_int_equal(b.nk, c.nk), assert_int_equal(b.ny, c.ny), assert_int_equal(b.nu, c.nu);
        assert_int_equal(b.npoints, c.npoints), assert_int_equal(b.nparams, c.nparams);
        size_t N = (size_t)c.npoints;
        assert_memory_equal(b.A, c.A, N * c.nk * c.nk * sizeof *c.A + 0);
        assert_memory_equal(b.D, c.D, N * c.nu * c.ny * sizeof *c.D);
        assert_int_equal(!b.A_rate, !c.A_rate);
        if (c.A_rate) assert_memory_equal(b.A_rate, c.A_rate, N * c.nparams * c.nk * c.nk * sizeof *c.A_rate);
        assert_int_equal(mlpv_lpvctrl_write_header_as(dir, "two.h", source, &b, "beam", &err), MLPV_OK);
        char cmd[700];
        snprintf(cmd, sizeof cmd, "cmp -s '%s/one.h' '%s/two.h'", dir, dir);
        assert_int_equal(system(cmd), 0);
        printf("%s controller: read back exactly, header the same bytes\n", which ? "static-gain" : "rate-dependent");
        snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
        assert_int_equal(system(cmd), 0);
        free(source);
        mlpv_lpvctrl_clear(&b), mlpv_lpvctrl_clear(&c);
    }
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
        cmocka_unit_test(test_prefixes_link_together),
        cmocka_unit_test(test_prefix_rule),
        cmocka_unit_test(test_header_from_json),
        cmocka_unit_test(test_cli_equals_library),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
