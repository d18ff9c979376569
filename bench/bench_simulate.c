/* Time per crossing of the paper's hard platoon (5 x 30 t sprung masses at 15 Hz, 30 m/s,
 * 15 m apart, on the 20 m, 2 Hz, 5 % damped span), 10 and 100 modes, against baselines
 * measured in the same run:
 *   (a) fixed-step RK4 on mlpv_plant_rhs, at the largest step (halved from a
 *       stability-safe start) that gives mlpv's peaks to 1e-4;
 *   (b) SciPy's solve_ivp DOP853 at rtol 1e-6 on an independent numpy model
 *       (simulate_scipy.py), when a python3 with SciPy is found.
 * Wall clock (CLOCK_MONOTONIC), best of several repetitions: other jobs share the cores.
 * Then a work-precision table per case: mlpv at rtol 1e-4..1e-8 and RK4 at 5 steps from
 * its stability limit down, CPU time against the errors of the peaks and of the worst
 * output row from a tight reference (BDF 5 at rtol 1e-11), and the time ratio at equal
 * achieved accuracy; with SciPy, its DOP853, LSODA and Radau (exact Jacobian) at several
 * rtol in the same table (the script writes its rows), and the ratios at equal accuracy:
 * peaks to 5e-7 (the perf issue's yardstick) and every error at least as small.
 * Usage: bench_simulate [--no-scipy] [--quick]   (MLPV_PYTHON: the interpreter to try first) */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "mlpv/sim.h"
#include "paper_platoon.h"

#define TOL_RK4 1e-4   /* RK4 peaks vs mlpv's */
#define TOL_SCIPY 1e-3 /* SciPy peaks vs mlpv's */

static const double points[3] = {5.0, 10.0, 15.0};

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void die(const char *what, const mlpv_error *e)
{
    fprintf(stderr, "bench_simulate: %s: %s\n", what, e ? e->message : "failed");
    exit(2);
}

static mlpv_plant *make_platoon(int modes)
{
    mlpv_error e;
    mlpv_plant *p = paper_platoon(modes, &e);
    if (!p) die("the platoon", &e);
    return p;
}

typedef struct {
    double wmax, fmax; /* peak midspan deflection, peak |dynamic contact force| */
} peaks;

/* Same definitions everywhere: over the output times, w(L/2) (down positive) and
 * max_j |W_j - d_j|. */
static void peaks_update(peaks *pk, double wmid, int m, const double *W, const double *d)
{
    pk->wmax = fmax(pk->wmax, wmid);
    for (int j = 0; j < m; j++)
        pk->fmax = fmax(pk->fmax, fabs(W[j] - d[j]));
}

static double rel(double a, double b)
{
    return fabs(a / b - 1);
}

/* One mlpv crossing with the defaults; returns its wall time. */
static double run_mlpv(const mlpv_plant *p, peaks *pk, mlpv_sim_stats *st)
{
    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    o.points = points;
    o.npoints = 3;
    mlpv_sim_result r;
    mlpv_error e;
    double t0 = now();
    if (mlpv_simulate(p, &o, &r, &e)) die("mlpv_simulate", &e);
    double el = now() - t0;
    if (pk) {
        *pk = (peaks){-INFINITY, 0};
        for (int i = 0; i < r.nt; i++)
            peaks_update(pk, r.w[(size_t)i * 3 + 1], r.ncontacts, r.W + (size_t)i * r.ncontacts,
                         p->d);
    }
    if (st) *st = r.stats;
    mlpv_sim_result_clear(&r);
    return el;
}

/* Plain fixed-step RK4 over the default duration with h = dt / nsub, recording what mlpv
 * records cheaply (deflection at the three points, the contact forces) every dt. Contacts
 * entering and leaving need nothing: the mode shapes are zero off the span. */
/* The rows of a run for the work-precision table: midspan deflection and contact forces. */
typedef struct {
    int nt, m;
    double *w, *W;
} trace;

static double run_rk4_rows(const mlpv_plant *p, int nsub, peaks *pk, long *nrhs, trace *keep);

static double run_rk4(const mlpv_plant *p, int nsub, peaks *pk, long *nrhs)
{
    return run_rk4_rows(p, nsub, pk, nrhs, NULL);
}

static double run_rk4_rows(const mlpv_plant *p, int nsub, peaks *pk, long *nrhs, trace *keep)
{
    const double dt = 0.001, h = dt / nsub;
    int nx = p->nx, m = p->ncontacts, ns = p->ns;
    double T = mlpv_sim_default_duration(p);
    int nt = (int)floor(T / dt + 1e-9) + 1;
    mlpv_error e;
    mlpv_plant_work *w = NULL;
    if (mlpv_plant_work_create(p, &w, &e)) die("plant work", &e);
    double *buf = calloc((size_t)nx * 6 + (size_t)ns * 3, sizeof *buf);
    double *out_w = malloc((size_t)nt * 3 * sizeof *out_w),
           *out_W = malloc((size_t)nt * m * sizeof *out_W);
    if (!buf || !out_w || !out_W) die("rk4 memory", NULL);
    double *x = buf, *xt = x + nx, *k1 = xt + nx, *k2 = k1 + nx, *k3 = k2 + nx, *k4 = k3 + nx;
    double *cw = k4 + nx; /* deflection vectors of the three points, ns each */
    for (int i = 0; i < 3; i++)
        p->cont->eval(p->cont, points[i], NULL, cw + (size_t)i * ns, NULL, NULL);

    double t0 = now();
    long nf = 0;
    for (int k = 0; k < nt; k++) {
        for (int i = 0; i < 3; i++) {
            double acc = 0;
            for (int q = 0; q < ns; q++)
                acc += cw[(size_t)i * ns + q] * x[q];
            out_w[(size_t)k * 3 + i] = acc;
        }
        for (int s = 0; s < nsub; s++) {
            double ts = k * dt + s * h;
            /* k1 at an output time also gives that row's contact forces */
            mlpv_plant_rhs(p, w, ts, x, NULL, k1, s == 0 ? out_W + (size_t)k * m : NULL);
            nf++;
            if (k == nt - 1) break; /* the last row is recorded */
            for (int i = 0; i < nx; i++)
                xt[i] = x[i] + 0.5 * h * k1[i];
            mlpv_plant_rhs(p, w, ts + 0.5 * h, xt, NULL, k2, NULL);
            for (int i = 0; i < nx; i++)
                xt[i] = x[i] + 0.5 * h * k2[i];
            mlpv_plant_rhs(p, w, ts + 0.5 * h, xt, NULL, k3, NULL);
            for (int i = 0; i < nx; i++)
                xt[i] = x[i] + h * k3[i];
            mlpv_plant_rhs(p, w, ts + h, xt, NULL, k4, NULL);
            nf += 3;
            for (int i = 0; i < nx; i++)
                x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
        }
    }
    double el = now() - t0;
    if (pk) {
        *pk = (peaks){-INFINITY, 0};
        for (int k = 0; k < nt; k++)
            peaks_update(pk, out_w[(size_t)k * 3 + 1], m, out_W + (size_t)k * m, p->d);
        if (!isfinite(pk->wmax) || !isfinite(pk->fmax)) pk->wmax = pk->fmax = NAN;
    }
    if (nrhs) *nrhs = nf;
    if (keep) {
        *keep = (trace){nt, m, malloc((size_t)nt * sizeof(double)), out_W};
        if (!keep->w) die("rk4 rows", NULL);
        for (int k = 0; k < nt; k++) keep->w[k] = out_w[(size_t)k * 3 + 1];
        out_W = NULL;
    }
    free(buf), free(out_w), free(out_W);
    mlpv_plant_work_free(w);
    return el;
}

/* A python3 that imports SciPy: MLPV_PYTHON, then python3 on PATH, then Debian's. */
static const char *find_python(void)
{
    static char chosen[512];
    const char *cand[3] = {getenv("MLPV_PYTHON"), "python3", "/usr/bin/python3"};
    for (int i = 0; i < 3; i++) {
        if (!cand[i] || !cand[i][0] || strlen(cand[i]) > 400) continue;
        char cmd[600];
        snprintf(cmd, sizeof cmd, "'%s' -c 'import numpy, scipy.integrate' >/dev/null 2>&1",
                 cand[i]);
        if (system(cmd) == 0) {
            snprintf(chosen, sizeof chosen, "%s", cand[i]);
            return chosen;
        }
    }
    return NULL;
}

/* The script next to this source file (CMake compiles with absolute paths), or
 * MLPV_SCIPY_SCRIPT. */
static void script_path(char *buf, size_t n)
{
    const char *env = getenv("MLPV_SCIPY_SCRIPT");
    if (env && env[0]) {
        snprintf(buf, n, "%s", env);
        return;
    }
    snprintf(buf, n, "%s", __FILE__);
    char *slash = strrchr(buf, '/');
    if (slash)
        slash[1] = 0;
    else
        buf[0] = 0;
    strncat(buf, "simulate_scipy.py", n - strlen(buf) - 1);
}

/* Runs the SciPy baseline; 0 on success. */
static int run_scipy(const char *py, int modes, int repeat, double *secs, peaks *pk, long *nfev)
{
    char script[1024], cmd[2048], line[512];
    script_path(script, sizeof script);
    snprintf(cmd, sizeof cmd, "'%s' '%s' --modes %d --rtol 1e-6 --repeat %d", py, script, modes,
             repeat);
    FILE *f = popen(cmd, "r");
    if (!f) return -1;
    int ok = 0;
    while (fgets(line, sizeof line, f))
        if (sscanf(line, "result time_s=%lf cpu_s=%*f wmax=%lf fmax=%lf nfev=%ld", secs, &pk->wmax,
                   &pk->fmax, nfev) == 4)
            ok = 1;
    int rc = pclose(f);
    return ok && rc == 0 ? 0 : -1;
}

/* One SciPy crossing (method, rtol) with its rows read back into *keep (W = y + d, as
 * mlpv's); its CPU time in *cpu (the script's process_time over the crossing). 0 on
 * success. */
static int run_scipy_rows(const char *py, const mlpv_plant *p, const char *method, double rtol,
                          double *cpu, trace *keep)
{
    char script[1024], tmp[] = "/tmp/bench_simulate_rowsXXXXXX", cmd[2200], line[512];
    script_path(script, sizeof script);
    int fd = mkstemp(tmp);
    if (fd < 0) return -1;
    close(fd);
    snprintf(cmd, sizeof cmd, "'%s' '%s' --modes %d --rtol %.17g --method %s --rows '%s'", py,
             script, p->cont->nmodes, rtol, method, tmp);
    FILE *f = popen(cmd, "r");
    int ok = 0;
    if (f) {
        double secs, wmax, fmax;
        long nfev, njev;
        while (fgets(line, sizeof line, f))
            if (sscanf(line, "result time_s=%lf cpu_s=%lf wmax=%lf fmax=%lf nfev=%ld njev=%ld", &secs,
                       cpu, &wmax, &fmax, &nfev, &njev) == 6)
                ok = 1;
        ok = pclose(f) == 0 && ok;
    }
    int m = p->ncontacts, nt = 0;
    double *raw = NULL;
    FILE *rf = ok ? fopen(tmp, "rb") : NULL;
    if (rf) {
        fseek(rf, 0, SEEK_END);
        long bytes = ftell(rf);
        rewind(rf);
        nt = (int)(bytes / (long)((1 + m) * sizeof(double)));
        raw = malloc((size_t)bytes + 1);
        ok = raw && nt > 0 && fread(raw, 1, (size_t)bytes, rf) == (size_t)bytes;
        fclose(rf);
    } else
        ok = 0;
    remove(tmp);
    if (!ok) {
        free(raw);
        return -1;
    }
    *keep = (trace){nt, m, malloc((size_t)nt * sizeof(double)), malloc((size_t)nt * m * sizeof(double))};
    if (!keep->w || !keep->W) die("scipy rows", NULL);
    for (int k = 0; k < nt; k++) {
        keep->w[k] = raw[(size_t)k * (1 + m)];
        for (int j = 0; j < m; j++)
            keep->W[(size_t)k * m + j] = raw[(size_t)k * (1 + m) + 1 + j] + p->d[j];
    }
    free(raw);
    return 0;
}

/* The rows of the work-precision runs, reused (mlpv_simulate_into, as a sweep's worker runs
 * its crossings): what is timed is the crossing, not the first touch of 1.3 MB of fresh rows,
 * which this VM charges 11-14 us a page (~330 pages, ~4 ms; bench/README). The reference run
 * comes first and touches them. fresh: a result of its own instead, for the one line that
 * shows that cost. */
static mlpv_sim_result rows_res;

/* One mlpv crossing with the method and rtol given (0: the defaults), its rows kept;
 * returns the best CPU time of reps runs. */
static double mlpv_rows_as(const mlpv_plant *p, mlpv_sim_method method, int max_order,
                           double rtol, int reps, int fresh, trace *keep, long *steps)
{
    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    o.points = points, o.npoints = 3, o.method = method, o.max_order = max_order, o.rtol = rtol;
    double best = INFINITY;
    for (int r = 0; r < reps; r++) {
        mlpv_sim_result own, *rp = fresh ? &own : &rows_res;
        mlpv_error e;
        if (fresh ? mlpv_simulate(p, &o, &own, &e) : mlpv_simulate_into(p, &o, &rows_res, &e))
            die("mlpv_simulate", &e);
        const mlpv_sim_result res = *rp;
        best = fmin(best, res.stats.cpu_seconds);
        if (r == reps - 1) {
            int nt = res.nt, m = res.ncontacts;
            *keep = (trace){nt, m, malloc((size_t)nt * sizeof(double)),
                           malloc((size_t)nt * m * sizeof(double))};
            if (!keep->w || !keep->W) die("rows", NULL);
            for (int k = 0; k < nt; k++) keep->w[k] = res.w[(size_t)k * 3 + 1];
            memcpy(keep->W, res.W, (size_t)nt * m * sizeof(double));
            *steps = res.stats.steps;
        }
        if (fresh) mlpv_sim_result_clear(&own);
    }
    return best;
}

static double mlpv_rows(const mlpv_plant *p, mlpv_sim_method method, int max_order, double rtol,
                        int reps, trace *keep, long *steps)
{
    return mlpv_rows_as(p, method, max_order, rtol, reps, 0, keep, steps);
}

/* Errors of a run against the reference, relative to the reference's peaks: the peak
 * deflection and peak dynamic force (e[0], e[1]), the worst row of each (e[2], e[3]). */
static void errors(const mlpv_plant *p, const trace *a, const trace *ref, double e[4])
{
    double wp = 0, fp = 0, wa = 0, fa = 0, hw = 0, hf = 0;
    for (int k = 0; k < ref->nt && k < a->nt; k++) {
        wp = fmax(wp, fabs(ref->w[k])), wa = fmax(wa, fabs(a->w[k]));
        hw = fmax(hw, fabs(a->w[k] - ref->w[k]));
        for (int j = 0; j < ref->m; j++) {
            double f = a->W[(size_t)k * ref->m + j] - p->d[j], fr = ref->W[(size_t)k * ref->m + j] - p->d[j];
            fp = fmax(fp, fabs(fr)), fa = fmax(fa, fabs(f));
            hf = fmax(hf, fabs(f - fr));
        }
    }
    e[0] = fabs(wa / wp - 1), e[1] = fabs(fa / fp - 1), e[2] = hw / wp, e[3] = hf / fp;
    if (a->nt != ref->nt) e[0] = e[1] = e[2] = e[3] = NAN;
}

static void trace_free(trace *r)
{
    free(r->w), free(r->W);
}

/* The cheapest of n runs (times t, errors e) whose four errors are all at most bound's;
 * -1 if none. */
static int cheapest_as_accurate(int n, const double *t, const double (*e)[4], const double bound[4])
{
    int best = -1;
    for (int k = 0; k < n; k++) {
        int ok = 1;
        for (int q = 0; q < 4; q++) ok &= e[k][q] <= bound[q];
        if (ok && (best < 0 || t[k] < t[best])) best = k;
    }
    return best;
}

/* Work-precision: mlpv at several rtol and fixed-step RK4 at several h, CPU time against
 * the errors of each (peaks and the worst row) from a tight reference (BDF 5 at rtol
 * 1e-11); then, for each mlpv run, the cheapest RK4 run at least as accurate in every
 * error, and the time ratio. */
static void work_precision(const mlpv_plant *p, const char *py, int quick)
{
    trace ref;
    long steps;
    mlpv_rows(p, MLPV_SIM_BDF, 5, 1e-11, 1, &ref, &steps);
    printf("\nwork-precision against BDF 5 at rtol 1e-11 (%ld steps); errors relative to the "
           "reference's peaks; CPU time, best of %d\n",
           steps, quick ? 1 : 3);
    printf("| run | CPU ms | steps | peak w | peak force | worst row w | worst row force |\n");
    printf("|:--|--:|--:|--:|--:|--:|--:|\n");
    enum { NR = 5, NK = 5 };
    const double rtols[NR] = {1e-4, 1e-5, 1e-6, 1e-7, 1e-8};
    double tm[NR], em[NR][4], tk[NK], ek[NK][4];
    for (int i = 0; i < NR; i++) {
        trace a;
        tm[i] = mlpv_rows(p, MLPV_SIM_AUTO, 0, rtols[i], quick ? 1 : 3, &a, &steps);
        errors(p, &a, &ref, em[i]);
        printf("| mlpv rtol %.0e | %.2f | %ld | %.1e | %.1e | %.1e | %.1e |\n", rtols[i], 1e3 * tm[i],
               steps, em[i][0], em[i][1], em[i][2], em[i][3]);
        trace_free(&a);
    }
    {
        trace a;
        double t = mlpv_rows_as(p, MLPV_SIM_AUTO, 0, 1e-6, 1, 1, &a, &steps);
        printf("| (mlpv rtol 1e-06 into fresh rows) | %.2f | %ld | | | | |\n", 1e3 * t, steps);
        trace_free(&a);
    }
    /* mlpv's other implicit family: ARKODE's SDIRK 5-3-4 (MLPV_SIM_SDIRK), not the default */
    for (int i = 0; i < NR - 1; i++) {
        trace a;
        double e[4], t = mlpv_rows(p, MLPV_SIM_SDIRK, 0, rtols[i], quick ? 1 : 3, &a, &steps);
        errors(p, &a, &ref, e);
        printf("| mlpv SDIRK rtol %.0e | %.2f | %ld | %.1e | %.1e | %.1e | %.1e |\n", rtols[i],
               1e3 * t, steps, e[0], e[1], e[2], e[3]);
        trace_free(&a);
    }
    const mlpv_continuum *c = p->cont;
    double wmax = sqrt(-c->a21[c->nmodes - 1]);
    int nsub = 1;
    while (0.001 / nsub * wmax >= 2.8) nsub *= 2; /* RK4's stability limit */
    int nk = 0;
    for (int i = 0; i < NK; i++, nsub *= 2, nk++) {
        if (i > 0 && tk[i - 1] > (quick ? 2 : 8)) break; /* the next would take twice as long */
        trace a;
        long nf;
        struct timespec c0, c1; /* CPU time of this thread, as mlpv's stats.cpu_seconds */
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
        run_rk4_rows(p, nsub, NULL, &nf, &a);
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);
        tk[i] = (double)(c1.tv_sec - c0.tv_sec) + 1e-9 * (double)(c1.tv_nsec - c0.tv_nsec);
        errors(p, &a, &ref, ek[i]);
        printf("| RK4 h = %.3g s | %.2f | %ld | %.1e | %.1e | %.1e | %.1e |\n", 0.001 / nsub,
               1e3 * tk[i], nf / 4, ek[i][0], ek[i][1], ek[i][2], ek[i][3]);
        trace_free(&a);
    }
    for (int i = 0; i < NR; i++) {
        int best = cheapest_as_accurate(nk, tk, (const double (*)[4])ek, em[i]);
        if (best < 0)
            printf("mlpv rtol %.0e: no RK4 run above is as accurate in all four errors: RK4 needs "
                   "more than %.1fx the time (its finest run)\n",
                   rtols[i], tk[nk - 1] / tm[i]);
        else
            printf("mlpv rtol %.0e: RK4 at h = %.3g s is as accurate, %.1fx the time\n", rtols[i],
                   0.001 / (nsub >> (nk - best)), tk[best] / tm[i]);
    }

    /* SciPy's methods in the same table. DOP853 at 100 modes is held to its stability
     * limit (max step 5 / omega_max), so its cost hardly depends on rtol: one run. */
    enum { NS = 16 };
    const char *sm[NS];
    double sr[NS], ts[NS], es[NS][4];
    int ns = 0;
    if (py) {
        int many = p->cont->nmodes > 10;
        const char *methods[3] = {"DOP853", "LSODA", "Radau"};
        for (int mi = 0; mi < 3; mi++) {
            double list[5];
            int nl = 0;
            if (!many) {
                const double full[5] = {1e-5, 1e-6, 1e-7, 1e-8, 1e-9}, q[2] = {1e-6, 1e-8};
                nl = quick ? 2 : 5;
                memcpy(list, quick ? q : full, (size_t)nl * sizeof *list);
            } else if (mi == 0) {
                if (quick) continue;
                list[nl++] = 1e-8;
            } else {
                const double full[3] = {1e-5, 1e-6, 1e-7}, q[2] = {1e-6, 1e-7};
                nl = quick ? 2 : 3;
                memcpy(list, quick ? q : full, (size_t)nl * sizeof *list);
            }
            for (int li = 0; li < nl && ns < NS; li++) {
                trace a;
                if (run_scipy_rows(py, p, methods[mi], list[li], &ts[ns], &a)) {
                    printf("| SciPy %s rtol %.0e | failed | | | | | |\n", methods[mi], list[li]);
                    continue;
                }
                errors(p, &a, &ref, es[ns]);
                sm[ns] = methods[mi], sr[ns] = list[li];
                printf("| SciPy %s rtol %.0e | %.2f | | %.1e | %.1e | %.1e | %.1e |\n", sm[ns], sr[ns],
                       1e3 * ts[ns], es[ns][0], es[ns][1], es[ns][2], es[ns][3]);
                trace_free(&a);
                ns++;
            }
        }
        for (int i = 0; i < NR; i++) {
            int best = cheapest_as_accurate(ns, ts, (const double (*)[4])es, em[i]);
            if (best < 0)
                printf("mlpv rtol %.0e: no SciPy run above is as accurate in all four errors\n", rtols[i]);
            else
                printf("mlpv rtol %.0e: SciPy %s at rtol %.0e is as accurate, %.0fx the time\n", rtols[i],
                       sm[best], sr[best], ts[best] / tm[i]);
        }
    }

    /* The perf issue's yardstick: the cheapest run of each whose two peak errors are both
     * within 5e-7. */
    const double PEAK = 5e-7, peaks_only[4] = {PEAK, PEAK, INFINITY, INFINITY};
    int bm = cheapest_as_accurate(NR, tm, (const double (*)[4])em, peaks_only);
    int bk = cheapest_as_accurate(nk, tk, (const double (*)[4])ek, peaks_only);
    int bs = cheapest_as_accurate(ns, ts, (const double (*)[4])es, peaks_only);
    if (bm < 0)
        printf("peaks to %.0e: no mlpv run reaches it\n", PEAK);
    else {
        printf("peaks to %.0e: mlpv %.2f ms (rtol %.0e)", PEAK, 1e3 * tm[bm], rtols[bm]);
        if (bk >= 0)
            printf("; RK4 %.2f ms, %.1fx", 1e3 * tk[bk], tk[bk] / tm[bm]);
        else if (nk > 0)
            printf("; no RK4 run reaches it (> %.1fx)", tk[nk - 1] / tm[bm]);
        if (bs >= 0)
            printf("; best SciPy %s rtol %.0e %.2f ms, %.0fx", sm[bs], sr[bs], 1e3 * ts[bs], ts[bs] / tm[bm]);
        else if (py)
            printf("; no SciPy run reaches it");
        printf("\n");
    }
    trace_free(&ref);
}

typedef struct {
    int modes;
    double t_mlpv, t_rk4, t_scipy; /* t_scipy < 0: not run */
    double h_rk4;
    int pass_scipy;
} row;

static int bench_case(int modes, const char *py, int quick, row *out)
{
    int fails = 0, reps = quick ? 2 : (modes <= 10 ? 15 : 7);
    mlpv_plant *p = make_platoon(modes);
    printf("\n== %d modes (nx = %d), default duration %.4f s, output step 1 ms ==\n", modes, p->nx,
           mlpv_sim_default_duration(p));

    peaks ref;
    mlpv_sim_stats st;
    double tm = INFINITY, cpu = INFINITY;
    run_mlpv(p, &ref, &st); /* warm-up, and the reference peaks */
    for (int r = 0; r < reps; r++) {
        mlpv_sim_stats sr;
        tm = fmin(tm, run_mlpv(p, NULL, &sr));
        cpu = fmin(cpu, sr.cpu_seconds); /* process CPU: shows how much of the wall is load */
    }
    printf(
        "mlpv:  %9.3f ms/crossing (best of %d; CPU %.3f ms)  peaks w(L/2) %.9g m, |W-d| %.9g N\n",
        1e3 * tm, reps, 1e3 * cpu, ref.wmax, ref.fmax);
    printf("       stats: %ld steps, %ld rhs evals, %ld jac evals, %ld lin setups, %ld nonlin "
           "iters, %ld err test fails, %ld conv fails\n",
           st.steps, st.rhs_evals, st.jac_evals, st.lin_setups, st.nonlin_iters, st.err_test_fails,
           st.conv_fails);

    /* (a) RK4: halve from the largest h = dt / 2^k with h omega_max < 2.8 */
    const mlpv_continuum *c = p->cont;
    double wmax_mode = sqrt(-c->a21[c->nmodes - 1]), dt = 0.001;
    int nsub = 1;
    while (dt / nsub * wmax_mode >= 2.8)
        nsub *= 2;
    peaks pr = {0, 0};
    long nrhs = 0;
    int found = 0;
    for (int it = 0; it < 12 && !found; it++, nsub *= 2) {
        run_rk4(p, nsub, &pr, &nrhs);
        double ew = rel(pr.wmax, ref.wmax), ef = rel(pr.fmax, ref.fmax);
        printf("rk4 search: h = %.4g s (h*omega_max = %.3f): peak errors w %.2e, force %.2e%s\n",
               dt / nsub, dt / nsub * wmax_mode, ew, ef,
               ew <= TOL_RK4 && ef <= TOL_RK4 ? "  <- ok" : "");
        if (ew <= TOL_RK4 && ef <= TOL_RK4) found = 1;
        if (found) break;
    }
    double tr = INFINITY;
    int rreps = quick ? 1 : (modes <= 10 ? 5 : 3);
    if (found) {
        for (int r = 0; r < rreps; r++)
            tr = fmin(tr, run_rk4(p, nsub, NULL, NULL));
        printf("rk4:   %9.3f ms/crossing (best of %d), h = %.4g s, %ld rhs evals   mlpv is %.1fx "
               "faster\n",
               1e3 * tr, rreps, dt / nsub, nrhs, tr / tm);
    } else {
        printf("rk4:   no step down to %.3g s matched mlpv's peaks to %.0e\n", dt / nsub, TOL_RK4);
        fails++;
    }

    /* (b) SciPy */
    double ts = -1;
    int pass = -1;
    if (py) {
        peaks ps;
        long nfev = 0;
        int srep = quick || modes > 10 ? 1 : 3;
        if (run_scipy(py, modes, srep, &ts, &ps, &nfev) == 0) {
            double ew = rel(ps.wmax, ref.wmax), ef = rel(ps.fmax, ref.fmax);
            pass = ew <= TOL_SCIPY && ef <= TOL_SCIPY;
            printf("scipy: %9.3f ms/crossing (best of %d), DOP853 rtol 1e-6, max step 5/omega_max, "
                   "%ld rhs evals   mlpv is "
                   "%.0fx faster\n",
                   1e3 * ts, srep, nfev, ts / tm);
            printf("       peaks w(L/2) %.9g m, |W-d| %.9g N: agree with mlpv to %.1e, %.1e (%s "
                   "%.0e)\n",
                   ps.wmax, ps.fmax, ew, ef, pass ? "within" : "NOT within", TOL_SCIPY);
            if (!pass) fails++;
        } else {
            printf("scipy: %s failed, skipped\n", py);
            ts = -1;
        }
    }
    *out = (row){modes, tm, found ? tr : NAN, ts, dt / nsub, pass};
    work_precision(p, py, quick);
    mlpv_plant_free(p);
    return fails;
}

int main(int argc, char **argv)
{
    int use_scipy = 1, quick = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--no-scipy"))
            use_scipy = 0;
        else if (!strcmp(argv[i], "--quick"))
            quick = 1;
        else {
            fprintf(stderr, "usage: %s [--no-scipy] [--quick]\n", argv[0]);
            return 2;
        }
    }
    const char *py = use_scipy ? find_python() : NULL;
    printf("bench_simulate: paper's hard platoon, wall clock, best of repetitions\n");
    if (use_scipy && !py)
        printf("scipy: no python3 with numpy and scipy (tried $MLPV_PYTHON, python3, "
               "/usr/bin/python3): skipped\n");
    else if (py)
        printf("scipy: using %s\n", py);

    const int modes[2] = {10, 100};
    const double target[2] = {0.020, 0.5};
    row rows[2];
    int fails = 0;
    for (int i = 0; i < 2; i++)
        fails += bench_case(modes[i], py, quick, &rows[i]);

    printf("\n| modes | mlpv ms | RK4 h (s) | RK4 ms | RK4/mlpv | SciPy ms | SciPy/mlpv | target "
           "met |\n");
    printf("|------:|--------:|----------:|-------:|---------:|---------:|-----------:|:-----------"
           "|\n");
    for (int i = 0; i < 2; i++) {
        const row *r = &rows[i];
        char sp[32] = "-", sr[32] = "-", tg[96];
        if (r->t_scipy > 0) {
            snprintf(sp, sizeof sp, "%.0f", 1e3 * r->t_scipy);
            snprintf(sr, sizeof sr, "%.0fx", r->t_scipy / r->t_mlpv);
        }
        snprintf(tg, sizeof tg, "< %g ms: %s; >= 100x SciPy: %s", 1e3 * target[i],
                 r->t_mlpv < target[i] ? "yes" : "NO",
                 r->t_scipy > 0 ? (r->t_scipy / r->t_mlpv >= 100 ? "yes" : "NO") : "n/a");
        printf("| %5d | %7.2f | %9.4g | %6.1f | %7.1fx | %8s | %10s | %s |\n", r->modes,
               1e3 * r->t_mlpv, r->h_rk4, 1e3 * r->t_rk4, r->t_rk4 / r->t_mlpv, sp, sr, tg);
    }
    mlpv_sim_result_clear(&rows_res);
    return fails ? 1 : 0;
}
