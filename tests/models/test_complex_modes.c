/* complex_modes: the general complex-mode continuum read from a file (eigenvalues, right and
 * left eigenfunctions; seed paper Eqs. 3-8). A damped beam exported to a file and read back
 * reproduces the library's own damped model; a proportionally damped beam written as
 * complex modes reproduces the real-mode plant; a psi that breaks biorthogonality is
 * refused by the plant's algebraic-loop check; bad files are rejected with file, line and
 * column; the example file is what the library computes for damped_bridge.json. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "complex_modes.h"
#include "complex_modes_file.h"
#include "mlpv/dampers.h"
#include "mlpv/sim.h"

static const double L = 20, MU = 1e4, F1 = 2;
static char dir[64];

static int setup(void **state)
{
    snprintf(dir, sizeof dir, "/tmp/mlpv_cmodes_XXXXXX");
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

typedef struct {
    double zeta, EI; /* EI = 0: first frequency F1 */
} beam_ctx;

static mlpv_status make_ss(void *ctx, int nmodes, mlpv_continuum **out, mlpv_error *err)
{
    const beam_ctx *b = ctx;
    return mlpv_continuum_simply_supported(L, MU, b->EI, b->EI > 0 ? 0 : F1, &b->zeta, 1, nmodes,
                                           out, err);
}

/* n uniform points on [0, L]. */
static double *grid(int n)
{
    double *x = malloc(sizeof *x * (size_t)n);
    assert_non_null(x);
    for (int i = 0; i < n; i++)
        x[i] = L * i / (n - 1);
    return x;
}

static mlpv_continuum *read_file(const char *path)
{
    mlpv_complex_modes_csv t;
    mlpv_error e;
    mlpv_status st = mlpv__complex_modes_read_csv(path, &t, &e);
    if (st) print_error("%s\n", e.message);
    assert_int_equal(st, MLPV_OK);
    mlpv_continuum *c = NULL;
    st = mlpv_continuum_complex_modes(t.n, t.x, t.N, t.lre, t.lim, t.phi_re, t.phi_im, t.psi_re,
                                      t.psi_im, &c, &e);
    if (st) print_error("%s\n", e.message);
    assert_int_equal(st, MLPV_OK);
    mlpv__complex_modes_csv_clear(&t);
    return c;
}

/* The continuum through a file with n uniform rows (17 digits: exact round trip). */
static mlpv_continuum *through_file(const mlpv_continuum *c, int n, const char *name)
{
    char p[128];
    path_of(p, sizeof p, name);
    double *x = grid(n);
    assert_int_equal(write_complex_modes(c, n, x, p, "written by test_complex_modes", 17), 0);
    free(x);
    mlpv_continuum *r = read_file(p);
    unlink(p);
    return r;
}

/* The paper's vehicles: a hard sprung mass (contact damping 5.7e5 N s/m) and a quarter car. */
static mlpv_plant *plant_with(mlpv_continuum *c)
{
    mlpv_error e;
    mlpv_vehicle *v = calloc(2, sizeof *v);
    assert_int_equal(mlpv_vehicle_sprung_mass_freq(&v[0], 3e4, 15, 0.1, &e), 0);
    assert_int_equal(mlpv_vehicle_quarter_car(&v[1], 4000, 500, 3e5, 1.2e4, 2e6, 500, &e), 0);
    assert_int_equal(mlpv_vehicle_set_motion(&v[0], 0, 30, 0, &e), 0);
    assert_int_equal(mlpv_vehicle_set_motion(&v[1], -12, 30, 0, &e), 0);
    mlpv_plant *p = NULL;
    mlpv_status st = mlpv_plant_create(c, v, 2, NULL, 9.81, MLPV_CONTACT_BILATERAL, &p, &e);
    if (st) print_error("%s\n", e.message);
    assert_int_equal(st, 0);
    return p;
}

static int cmp_c(const void *a, const void *b)
{
    const double *x = a, *y = b;
    if (x[1] != y[1]) return (x[1] > y[1]) - (x[1] < y[1]);
    return (x[0] > y[0]) - (x[0] < y[0]);
}

/* Frozen eigenvalues (re, im pairs, sorted) with vehicle 1's contact at zeta1. */
static void sorted_eig(const mlpv_plant *p, double zeta1, double *out)
{
    double zeta[2] = {zeta1, zeta1 - 12}, zd[2] = {30, 30};
    mlpv_mat A;
    mlpv_error e;
    assert_int_equal(mlpv_plant_frozen(p, zeta, zd, &A, NULL, NULL, &e), 0);
    int n = p->nx;
    double *re = malloc((size_t)n * sizeof *re), *im = malloc((size_t)n * sizeof *im);
    assert_int_equal(mlpv_mat_eig(&A, re, im, &e), 0);
    for (int i = 0; i < n; i++)
        out[2 * i] = re[i], out[2 * i + 1] = im[i];
    qsort(out, (size_t)n, 2 * sizeof(double), cmp_c);
    free(re), free(im);
    mlpv_mat_clear(&A);
}

/* Largest relative difference of the frozen eigenvalues of two plants at the positions. */
static double frozen_difference(const mlpv_plant *a, const mlpv_plant *b, int np, const double *pos)
{
    assert_int_equal(a->nx, b->nx);
    int n = a->nx;
    double *ea = malloc(2 * (size_t)n * sizeof *ea), *eb = malloc(2 * (size_t)n * sizeof *eb);
    double worst = 0;
    for (int k = 0; k < np; k++) {
        sorted_eig(a, pos[k], ea);
        sorted_eig(b, pos[k], eb);
        for (int i = 0; i < n; i++)
            worst = fmax(worst, hypot(ea[2 * i] - eb[2 * i], ea[2 * i + 1] - eb[2 * i + 1]) /
                                    hypot(ea[2 * i], ea[2 * i + 1]));
    }
    free(ea), free(eb);
    return worst;
}

/* Largest |a - b| of each of bw, cw, cv, cx over np points, relative to that vector's
 * largest entry over the points (rel[4]). */
static void eval_difference(const mlpv_continuum *a, const mlpv_continuum *b, int np,
                            const double *xs, double rel[4])
{
    int ns = 2 * a->nmodes;
    double *va = malloc(sizeof *va * 4 * (size_t)ns), *vb = malloc(sizeof *vb * 4 * (size_t)ns);
    double dmax[4] = {0}, amax[4] = {0};
    for (int k = 0; k < np; k++) {
        a->eval(a, xs[k], va, va + ns, va + 2 * ns, va + 3 * ns);
        b->eval(b, xs[k], vb, vb + ns, vb + 2 * ns, vb + 3 * ns);
        for (int j = 0; j < 4; j++)
            for (int i = 0; i < ns; i++) {
                dmax[j] = fmax(dmax[j], fabs(va[j * ns + i] - vb[j * ns + i]));
                amax[j] = fmax(amax[j], fabs(va[j * ns + i]));
            }
    }
    for (int j = 0; j < 4; j++)
        rel[j] = dmax[j] / amax[j];
    free(va), free(vb);
}

/* The bridge of examples/damped_bridge.json: 2e5 N s/m at 5 m on the 20 m beam of EI =
 * 2.5938e9 N m^2 (2.0 Hz) with 1 % of its own damping; nkeep complex pairs, the basis
 * limit the scenario uses (400). */
static mlpv_continuum *damped_beam(int nkeep)
{
    beam_ctx b = {0.01, 2.5938e9};
    double xd = 5, cd = 2e5;
    mlpv_error e;
    mlpv_continuum *c = NULL;
    mlpv_status st =
        mlpv_continuum_with_dampers(make_ss, &b, 1, &xd, &cd, nkeep, 400, &c, NULL, &e);
    if (st) print_error("%s\n", e.message);
    assert_int_equal(st, 0);
    return c;
}

/* Writes the simply supported beam's first N modes with one damping ratio z as complex
 * modes at n uniform rows, by the normalisation docs/guide.md states for proportional
 * damping: lambda = -z w + i w sqrt(1 - z^2), phi = the real mass-normalised shape and
 * psi = phi (1 - i z / sqrt(1 - z^2)). good = 0 writes psi = phi instead (the natural
 * mistake of treating the modes as self-adjoint). */
static void write_sine_file(const char *path, int n, int N, double z, int good)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "# simply supported, L = %g, m = %g, f1 = %g Hz, zeta = %g\n", L, MU, F1, z);
    fprintf(f, "mode,lambda_re,lambda_im\n");
    for (int m = 0; m < N; m++) {
        double w = 2 * M_PI * F1 * (m + 1) * (m + 1);
        fprintf(f, "%d,%.17g,%.17g\n", m + 1, -z * w, w * sqrt(1 - z * z));
    }
    fprintf(f, "x");
    for (int k = 0; k < 2; k++)
        for (int m = 0; m < N; m++)
            fprintf(f, ",%s%d_re,%s%d_im", k ? "psi" : "phi", m + 1, k ? "psi" : "phi", m + 1);
    fprintf(f, "\n");
    double amp = sqrt(2 / (MU * L)), r = good ? -z / sqrt(1 - z * z) : 0;
    for (int i = 0; i < n; i++) {
        double x = L * i / (n - 1);
        fprintf(f, "%.17g", x);
        for (int m = 0; m < N; m++)
            fprintf(f, ",%.17g,0", amp * sin((m + 1) * M_PI * x / L));
        for (int m = 0; m < N; m++) {
            double ph = amp * sin((m + 1) * M_PI * x / L);
            fprintf(f, ",%.17g,%.17g", ph, r * ph);
        }
        fprintf(f, "\n");
    }
    assert_int_equal(fclose(f), 0);
}

/* A damped beam (mlpv_continuum_with_dampers, 5 pairs) exported to a file at h = 0.2, 0.1,
 * 0.05 m and read back. Its eigenvalues come back exactly (17 digits round-trip every
 * double; allowed: 1e-14 relative, a few ulps). bw, cw, cv, cx at 997 off-grid points
 * differ by the spline's interpolation error only: each halving of h must divide the
 * values' error by >= 12 (O(h^4): 16; measured 16-28) and the slopes' by >= 6 (O(h^3): 8;
 * measured 10-19), and at h = 0.1 they must be below 1e-6 (values; measured 1e-7) and 1e-5
 * (slopes; measured 1e-6) of each vector's largest entry. */
static void test_damped_round_trip(void **state)
{
    mlpv_continuum *cd = damped_beam(5);
    int N = cd->nmodes;
    double xs[997], prev[4] = {0};
    for (int k = 0; k < 997; k++)
        xs[k] = L * (k + 0.37) / 997;
    const int rows[3] = {101, 201, 401};
    for (int pass = 0; pass < 3; pass++) {
        int n = rows[pass];
        mlpv_continuum *cf = through_file(cd, n, "damped.csv");
        assert_string_equal(cf->model, "complex_modes");
        assert_int_equal(cf->nmodes, N);
        assert_true(cf->length == L);
        double rd[10], id[10], rf[10], imf[10], worst = 0;
        mlpv_error e;
        assert_int_equal(mlpv_continuum_eigenvalues(cd, rd, id, &e), 0);
        assert_int_equal(mlpv_continuum_eigenvalues(cf, rf, imf, &e), 0);
        for (int i = 0; i < 2 * N; i++)
            worst = fmax(worst, hypot(rd[i] - rf[i], id[i] - imf[i]) / hypot(rd[i], id[i]));
        double rel[4];
        eval_difference(cd, cf, 997, xs, rel);
        print_message("h = %g m: eigenvalues differ by %.1e; bw %.2e, cw %.2e, cv %.2e, cx %.2e "
                      "of their largest entries\n",
                      L / (n - 1), worst, rel[0], rel[1], rel[2], rel[3]);
        assert_true(worst <= 1e-14);
        if (pass > 0)
            for (int j = 0; j < 4; j++)
                assert_true(prev[j] / rel[j] >= (j == 3 ? 6 : 12));
        if (n == 201)
            for (int j = 0; j < 4; j++)
                assert_true(rel[j] < (j == 3 ? 1e-5 : 1e-6));
        memcpy(prev, rel, sizeof prev);
        mlpv_continuum_free(cf);
    }
    mlpv_continuum_free(cd);
}

/* The same at h = 0.1 m in a plant with the paper's hard vehicle and a quarter car: the
 * same velocity feed-through (it is cw . bw, the same product of the same functions:
 * 1e-6 relative, the interpolation error), frozen eigenvalues at 5 positions (off the grid)
 * to 1e-6 relative (measured 1.4e-8: the ~1e-7 interpolation error of bw, cv, cx enters
 * the coupling), and a crossing at rtol 1e-9: midspan and quarter-span deflection to 1e-6
 * of the peak and contact forces to 1e-6 of the largest (the interpolation error plus two
 * integrations at rtol 1e-9; measured 2e-9 and 2e-8). */
static void test_damped_plant_and_crossing(void **state)
{
    mlpv_continuum *cd = damped_beam(5), *cf = through_file(cd, 201, "damped.csv");
    mlpv_plant *pd = plant_with(cd), *pf = plant_with(cf);
    print_message("velocity feed-through loop gains: %.6e (dampers), %.6e (file)\n", pd->loop_gain,
                  pf->loop_gain);
    assert_true(pd->loop_gain > 0 && fabs(pf->loop_gain / pd->loop_gain - 1) < 1e-6);
    const double pos[] = {-3, 4.05, 11.53, 19, 27};
    double fd = frozen_difference(pd, pf, 5, pos);
    print_message("frozen eigenvalues differ by %.2e relative\n", fd);
    assert_true(fd < 1e-6);
    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    double pts[2] = {5, 10};
    o.points = pts, o.npoints = 2, o.rtol = 1e-9;
    mlpv_sim_result rd, rf;
    mlpv_error e;
    assert_int_equal(mlpv_simulate(pd, &o, &rd, &e), 0);
    assert_int_equal(mlpv_simulate(pf, &o, &rf, &e), 0);
    assert_int_equal(rd.nt, rf.nt);
    double peak = 0, dev = 0, Wpk = 0, Wdev = 0;
    for (int i = 0; i < rd.nt * 2; i++)
        peak = fmax(peak, fabs(rd.w[i])), dev = fmax(dev, fabs(rd.w[i] - rf.w[i]));
    for (int i = 0; i < rd.nt * rd.ncontacts; i++)
        Wpk = fmax(Wpk, fabs(rd.W[i])), Wdev = fmax(Wdev, fabs(rd.W[i] - rf.W[i]));
    print_message("crossing (%d steps): w differs by %.2e of its peak %.4g mm, W by %.2e of "
                  "%.4g kN\n",
                  rd.nt, dev / peak, 1e3 * peak, Wdev / Wpk, 1e-3 * Wpk);
    assert_true(rd.nt > 1000 && peak > 0.01);
    assert_true(dev < 1e-6 * peak);
    assert_true(Wdev < 1e-6 * Wpk);
    mlpv_sim_result_clear(&rd), mlpv_sim_result_clear(&rf);
    mlpv_plant_free(pd), mlpv_plant_free(pf);
}

/* Proportional damping written as complex modes (write_sine_file, 6 modes, 5 %, 1001 rows)
 * reproduces the simply_supported real-mode plant: frozen eigenvalues at 4 positions whose
 * contacts sit on table rows or off the bridge, to 1e-10 relative. At a row the spline
 * returns the tabulated shape exactly and its slope with the not-a-knot error (~1e-12 at
 * h = 0.02 m for mode 6), so what is left is LAPACK on two similar matrices of norm ~1e4
 * (measured 2e-12; 201 rows give 1e-9, from the slopes). The velocity feed-through
 * vanishes mode by mode (Re(phi conj(psi) / lambda) = 0): loop gain < 1e-15. */
static void test_proportional_matches_real_modes(void **state)
{
    beam_ctx b = {0.05, 0};
    mlpv_error e;
    char p[128];
    path_of(p, sizeof p, "prop.csv");
    write_sine_file(p, 1001, 6, b.zeta, 1);
    mlpv_continuum *cr = NULL, *cf = read_file(p);
    unlink(p);
    assert_int_equal(make_ss(&b, 6, &cr, &e), 0);
    mlpv_plant *pr = plant_with(cr), *pf = plant_with(cf);
    const double pos[] = {-3, 4, 11.5, 19}; /* and vehicle 2 at -15, -8, -0.5, 7 */
    double fd = frozen_difference(pr, pf, 4, pos);
    print_message("proportional: frozen eigenvalues differ by %.2e relative, loop gain %.1e\n", fd,
                  pf->loop_gain);
    assert_true(fd < 1e-10);
    assert_true(pf->loop_gain < 1e-15);
    mlpv_plant_free(pr), mlpv_plant_free(pf);
}

/* psi = phi (biorthogonality broken: the modes treated as self-adjoint) leaves a velocity
 * feed-through Re(phi^2 / lambda) = -zeta phi^2 / omega per mode (4.6e-8 m/s per N at
 * midspan for 5 %); with the hard vehicle's contact damping 5.7e5 N s/m the loop gain is
 * 0.026 > 1e-2, and the plant is refused with the algebraic-loop explanation. */
static void test_feedthrough_refused(void **state)
{
    char p[128];
    path_of(p, sizeof p, "selfadj.csv");
    write_sine_file(p, 201, 6, 0.05, 0);
    mlpv_continuum *c = read_file(p);
    unlink(p);
    mlpv_error e;
    mlpv_vehicle *v = calloc(1, sizeof *v);
    assert_int_equal(mlpv_vehicle_sprung_mass_freq(v, 3e4, 15, 0.1, &e), 0);
    assert_int_equal(mlpv_vehicle_set_motion(v, 0, 30, 0, &e), 0);
    mlpv_plant *pl = NULL;
    mlpv_status st = mlpv_plant_create(c, v, 1, NULL, 9.81, MLPV_CONTACT_BILATERAL, &pl, &e);
    print_message("refused: %s\n", e.message);
    assert_int_equal(st, MLPV_EINVAL);
    assert_null(pl);
    assert_non_null(strstr(e.message, "algebraic loop: the complex_modes continuum"));
    assert_non_null(strstr(e.message, "Phi^T Omega^-1 conj(Psi) != 0"));
    /* a moving force has no contact damping: no loop, accepted */
    mlpv_vehicle_clear(v);
    assert_int_equal(mlpv_vehicle_force(v, 1e4, &e), 0);
    assert_int_equal(mlpv_vehicle_set_motion(v, 0, 30, 0, &e), 0);
    assert_int_equal(mlpv_plant_create(c, v, 1, NULL, 9.81, MLPV_CONTACT_BILATERAL, &pl, &e), 0);
    mlpv_plant_free(pl);
}

/* A small good file (1 mode, 5 rows: line 1 a comment, 2 the eigenvalue header, 3 the
 * eigenvalue, 4 the function header, 5-9 the rows); each case replaces or deletes one
 * line (the lines after a deleted one move up) or keeps only the lines before one. */
/* clang-format off */
static const char *const GOOD[9] = {
    "# one mode",
    "mode,lambda_re,lambda_im",
    "1,-0.5,12",
    "x,phi1_re,phi1_im,psi1_re,psi1_im",
    "0,0,0,0,0",
    "5,0.5,0.1,0.5,-0.1",
    "10,1,0.2,1,-0.2",
    "15,0.5,0.1,0.5,-0.1",
    "20,0,0,0,0",
};
/* clang-format on */

typedef struct {
    const char *what;
    int line;         /* 1-based line of GOOD to replace; -k: keep only lines 1..k-1 */
    const char *text; /* its replacement (NULL: delete the line) */
    mlpv_status status;
    const char *msg; /* expected in the message, after "<file>" */
} bad_file;

static const bad_file BAD[] = {
    {"unsorted x", 7, "4,1,0.2,1,-0.2", MLPV_EINVAL, ":7:1: x must increase (got 4 after 5)"},
    {"repeated x", 7, "5,1,0.2,1,-0.2", MLPV_EINVAL, ":7:1: x must increase (got 5 after 5)"},
    {"missing column", 6, "5,0.5,0.1,0.5", MLPV_EINVAL,
     ":6:14: 4 columns, the header has 5 (psi1_im missing)"},
    {"extra column", 6, "5,0.5,0.1,0.5,-0.1,7", MLPV_EINVAL,
     ":6:20: more than the 5 columns of the header"},
    {"NaN", 6, "5,0.5,nan,0.5,-0.1", MLPV_EINVAL,
     ":6:7: column 3 (phi1_im) must be finite (got nan)"},
    {"infinite", 6, "5,0.5,0.1,inf,-0.1", MLPV_EINVAL, ":6:11: column 4 (psi1_re) must be finite"},
    {"not a number", 6, "5,0.5,0.1,0.5,abc", MLPV_EINVAL,
     ":6:15: column 5 (psi1_im) is not a number"},
    {"Re lambda = 0", 3, "1,0,12", MLPV_EINVAL,
     ":3:3: mode 1: lambda_re must be < 0 (got 0): every mode of the free bridge must decay"},
    {"Re lambda > 0", 3, "1, 0.5,12", MLPV_EINVAL, ":3:4: mode 1: lambda_re must be < 0 (got 0.5)"},
    {"Im lambda < 0", 3, "1,-0.5,-12", MLPV_EINVAL,
     ":3:8: mode 1: lambda_im must be > 0 (got -12): give each complex-conjugate pair once"},
    {"real eigenvalue", 3, "1,-0.5,0", MLPV_EINVAL, ":3:8: mode 1: lambda_im must be > 0 (got 0)"},
    {"mode misnumbered", 3, "2,-0.5,12", MLPV_EINVAL, ":3:1: mode must be 1 (the eigenvalue rows"},
    {"eigenvalue column missing", 3, "1,-0.5", MLPV_EINVAL,
     ":3:7: 2 columns, the header has 3 (lambda_im missing)"},
    {"eigenvalue header wrong", 2, "mode,re,im", MLPV_EINVAL,
     ":2:6: column 2 is 're', expected 'lambda_re'"},
    {"no eigenvalue header", 2, NULL, MLPV_EINVAL,
     ":2:1: expected the header mode,lambda_re,lambda_im before the eigenvalues"},
    {"no eigenvalues", 3, NULL, MLPV_EINVAL, ":3:1: expected the eigenvalue rows"},
    {"function header name", 4, "x,phi1_re,phi1_im,psi1_im,psi1_re", MLPV_EINVAL,
     ":4:19: column 4 is 'psi1_im', expected 'psi1_re'"},
    {"function header short", 4, "x,phi1_re,phi1_im", MLPV_EINVAL,
     ":4:18: the eigenfunction header has 3 columns, expected 5 (x, then Re and Im of phi and of "
     "psi for each of the 1 eigenvalues above)"},
    {"function header long", 4, "x,phi1_re,phi1_im,psi1_re,psi1_im,phi2_re", MLPV_EINVAL,
     ":4:35: the eigenfunction header has 6 columns, expected 5"},
    {"first x not 0", 5, "0.5,0,0,0,0", MLPV_EINVAL, ":5:1: the first x must be 0"},
    {"no function table", -4, NULL, MLPV_EINVAL,
     ": no eigenfunction table after the 1 eigenvalues"},
    {"too few rows", -8, NULL, MLPV_EINVAL, ": the eigenfunction table needs at least 4 rows"},
    {"empty", -1, NULL, MLPV_EINVAL, ": empty (expected the eigenvalues"},
};

static void write_lines(const char *path, const bad_file *b)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    for (int i = 0; i < 9; i++) {
        if (b->line < 0 && i + 1 >= -b->line) break;
        if (i + 1 == b->line) {
            if (b->text) fprintf(f, "%s\n", b->text);
        } else {
            fprintf(f, "%s\n", GOOD[i]);
        }
    }
    assert_int_equal(fclose(f), 0);
}

/* Each bad file is rejected by the reader with its status and "FILE:LINE:COL: message"
 * (or "FILE: message" for what concerns the whole file); the good one is read. */
static void test_bad_files(void **state)
{
    char p[128];
    path_of(p, sizeof p, "bad.csv");
    mlpv_complex_modes_csv t;
    mlpv_error e;
    write_lines(p, &(bad_file){"good", 0, NULL, MLPV_OK, NULL});
    assert_int_equal(mlpv__complex_modes_read_csv(p, &t, &e), MLPV_OK);
    assert_int_equal(t.n, 5);
    assert_int_equal(t.N, 1);
    assert_true(t.lre[0] == -0.5 && t.lim[0] == 12 && t.x[4] == 20);
    assert_true(t.phi_re[2] == 1 && t.phi_im[2] == 0.2 && t.psi_re[2] == 1 && t.psi_im[2] == -0.2);
    mlpv_continuum *c = NULL;
    assert_int_equal(mlpv_continuum_complex_modes(t.n, t.x, t.N, t.lre, t.lim, t.phi_re, t.phi_im,
                                                  t.psi_re, t.psi_im, &c, &e),
                     MLPV_OK);
    mlpv_continuum_free(c);
    mlpv__complex_modes_csv_clear(&t);
    int failures = 0;
    for (size_t i = 0; i < sizeof BAD / sizeof BAD[0]; i++) {
        const bad_file *b = &BAD[i];
        write_lines(p, b);
        mlpv_error_clear(&e);
        mlpv_status st = mlpv__complex_modes_read_csv(p, &t, &e);
        char want[512];
        snprintf(want, sizeof want, "%s%s", p, b->msg);
        if (st != b->status || !strstr(e.message, want)) {
            print_error("case %zu \"%s\": status %d, message \"%s\" (want %d, \"%s\")\n", i,
                        b->what, (int)st, e.message, (int)b->status, want);
            failures++;
        }
        assert_null(t.x); /* nothing is kept on failure */
    }
    assert_int_equal(failures, 0);
    unlink(p);
    assert_int_equal(mlpv__complex_modes_read_csv("/nonexistent/cmodes.csv", &t, &e), MLPV_EIO);
    print_message("missing file: %s\n", e.message);
    assert_non_null(strstr(e.message, "cannot open complex modes table '/nonexistent/cmodes.csv': No such file"));
}

/* The constructor's own checks (for C callers; the reader has already checked what it can
 * locate): the ends are supports, every function is nonzero, the eigenvalues decay. */
static void test_bad_constructor(void **state)
{
    double x[5] = {0, 5, 10, 15, 20}, lr = -0.5, li = 12, bad;
    double pr[5] = {0, 0.5, 1, 0.5, 0}, pi[5] = {0, 0.1, 0.2, 0.1, 0};
    double sr[5] = {0, 0.5, 1, 0.5, 0}, si[5] = {0, -0.1, -0.2, -0.1, 0}, zero[5] = {0};
    double lifted[5] = {0, 0.5, 1, 0.5, 0.01}; /* |phi(L)| = 1e-2 of max */
    mlpv_continuum *c = NULL;
    mlpv_error e;
    assert_int_equal(mlpv_continuum_complex_modes(5, x, 1, &lr, &li, lifted, pi, sr, si, &c, &e),
                     MLPV_EINVAL);
    print_message("%s\n", e.message);
    assert_non_null(strstr(e.message, "mode 1: phi does not vanish at the supports: |phi(0)| = 0, "
                                      "|phi(20)| = 0.01"));
    assert_int_equal(mlpv_continuum_complex_modes(5, x, 1, &lr, &li, pr, pi, sr, lifted, &c, &e),
                     MLPV_EINVAL);
    assert_non_null(strstr(e.message, "mode 1: psi does not vanish"));
    assert_int_equal(mlpv_continuum_complex_modes(5, x, 1, &lr, &li, pr, pi, zero, zero, &c, &e),
                     MLPV_EINVAL);
    assert_non_null(strstr(e.message, "mode 1: psi is zero everywhere"));
    bad = 0;
    assert_int_equal(mlpv_continuum_complex_modes(5, x, 1, &bad, &li, pr, pi, sr, si, &c, &e),
                     MLPV_EINVAL);
    assert_non_null(strstr(e.message, "Re lambda must be < 0"));
    assert_int_equal(mlpv_continuum_complex_modes(5, x, 1, &lr, &bad, pr, pi, sr, si, &c, &e),
                     MLPV_EINVAL);
    assert_non_null(strstr(e.message, "Im lambda must be > 0"));
    bad = NAN;
    pi[2] = bad;
    assert_int_equal(mlpv_continuum_complex_modes(5, x, 1, &lr, &li, pr, pi, sr, si, &c, &e),
                     MLPV_EINVAL);
    assert_non_null(strstr(e.message, "mode 1: Im phi at row 3 is not finite"));
    pi[2] = 0.2;
    x[3] = 10;
    assert_int_equal(mlpv_continuum_complex_modes(5, x, 1, &lr, &li, pr, pi, sr, si, &c, &e),
                     MLPV_EINVAL);
    assert_non_null(strstr(e.message, "x must increase"));
    x[3] = 15;
    assert_int_equal(mlpv_continuum_complex_modes(3, x, 1, &lr, &li, pr, pi, sr, si, &c, &e),
                     MLPV_EINVAL);
    assert_int_equal(mlpv_continuum_complex_modes(5, x, 0, &lr, &li, pr, pi, sr, si, &c, &e),
                     MLPV_EINVAL);
    assert_int_equal(mlpv_continuum_complex_modes(5, x, 1, &lr, &li, pr, NULL, sr, si, &c, &e),
                     MLPV_EINVAL);
    assert_null(c);
    /* the good data build; off the structure every vector is zero */
    assert_int_equal(mlpv_continuum_complex_modes(5, x, 1, &lr, &li, pr, pi, sr, si, &c, &e), 0);
    double v[8];
    c->eval(c, 20.5, v, v + 2, v + 4, v + 6);
    for (int i = 0; i < 8; i++)
        assert_true(v[i] == 0);
    c->eval(c, 10, v, v + 2, v + 4, v + 6); /* at a row: the table's values exactly */
    double complex g = conj(1 - 0.2 * I) / (-0.5 + 12 * I), lp = (-0.5 + 12 * I) * (1 + 0.2 * I);
    assert_true(v[2] == 1 && v[3] == -0.2);
    assert_true(fabs(v[0] - creal(g)) < 1e-15 && fabs(v[1] - cimag(g)) < 1e-15);
    assert_true(fabs(v[4] - creal(lp)) < 1e-14 && fabs(v[5] + cimag(lp)) < 1e-14);
    mlpv_continuum_free(c);
}

/* examples/damped_bridge_complex_modes.csv is damped_bridge.json's bridge (the damper of
 * damped_beam, 6 pairs, basis as the scenario grows it) at 201 rows, 12 digits. Compared
 * with what the library computes now: eigenvalues to 1e-10 relative (12 digits: 5e-13,
 * plus the 1e-6-converged basis being the same one), and the products
 * phi_n(x) conj(psi_n(x')) (independent of the eigenvectors' arbitrary phase, which
 * LAPACK builds may choose differently) at every row x and 3 points x' to 1e-9 of their
 * largest. MLPV_WRITE_EXAMPLE=1 rewrites the file instead. */
static void test_example_file(void **state)
{
    const char *src = getenv("MLPV_SOURCE_DIR");
    if (!src) src = "..";
    char p[1024];
    snprintf(p, sizeof p, "%s/examples/damped_bridge_complex_modes.csv", src);
    mlpv_continuum *cd = damped_beam(6);
    int N = cd->nmodes;
    if (getenv("MLPV_WRITE_EXAMPLE")) {
        double *x = grid(201);
        assert_int_equal(
            write_complex_modes(
                cd, 201, x, p,
                "Complex modes of examples/damped_bridge.json's bridge: a 20 m simply supported "
                "beam\n(m = 1e4 kg/m, EI = 2.5938e9 N m^2, 1 % modal damping) with a viscous "
                "damper to ground\nof 2e5 N s/m at x = 5 m. Computed by mlpv "
                "(mlpv_continuum_with_dampers, 6 pairs,\nGalerkin basis grown to 1e-6) and "
                "written by tests/models/test_complex_modes.c\n(MLPV_WRITE_EXAMPLE=1). Normalised as "
                "the seed paper's Eqs. (3)-(5):\nq_n' = lambda_n q_n + conj(psi_n(zeta)) W / "
                "lambda_n, w = sum_n Re(phi_n q_n).\nUnits: lambda 1/s, x m, phi_n conj(psi_n) "
                "1/kg.",
                12),
            0);
        free(x);
        print_message("wrote %s\n", p);
    }
    mlpv_continuum *cf = read_file(p);
    assert_int_equal(cf->nmodes, N);
    double rd[12], id[12], rf[12], imf[12], worst = 0;
    mlpv_error e;
    assert_int_equal(mlpv_continuum_eigenvalues(cd, rd, id, &e), 0);
    assert_int_equal(mlpv_continuum_eigenvalues(cf, rf, imf, &e), 0);
    for (int i = 0; i < 2 * N; i++)
        worst = fmax(worst, hypot(rd[i] - rf[i], id[i] - imf[i]) / hypot(rd[i], id[i]));
    double bd[3][12], bf[3][12], cwd[12], cwf[12], dmax = 0, amax = 0;
    const double xp[3] = {3.3, 10, 16.1};
    for (int j = 0; j < 3; j++) {
        cd->eval(cd, xp[j], bd[j], NULL, NULL, NULL);
        cf->eval(cf, xp[j], bf[j], NULL, NULL, NULL);
    }
    for (int i = 0; i <= 200; i++) {
        double x = L * i / 200;
        cd->eval(cd, x, NULL, cwd, NULL, NULL);
        cf->eval(cf, x, NULL, cwf, NULL, NULL);
        for (int m = 0; m < N; m++)
            for (int j = 0; j < 3; j++) { /* phi conj(psi) / lambda, up to the constant lambda */
                double complex pd = (cwd[m] - I * cwd[N + m]) * (bd[j][m] + I * bd[j][N + m]);
                double complex pf = (cwf[m] - I * cwf[N + m]) * (bf[j][m] + I * bf[j][N + m]);
                dmax = fmax(dmax, cabs(pd - pf)), amax = fmax(amax, cabs(pd));
            }
    }
    print_message("example file: eigenvalues %.1e, phi conj(psi) %.1e of the largest\n", worst,
                  dmax / amax);
    assert_true(worst < 1e-10);
    assert_true(dmax < 1e-9 * amax);
    mlpv_continuum_free(cd), mlpv_continuum_free(cf);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_damped_round_trip),
        cmocka_unit_test(test_damped_plant_and_crossing),
        cmocka_unit_test(test_proportional_matches_real_modes),
        cmocka_unit_test(test_feedthrough_refused),
        cmocka_unit_test(test_bad_files),
        cmocka_unit_test(test_bad_constructor),
        cmocka_unit_test(test_example_file),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
