/* Where the time history's errors are: the paper's platoon (10 modes) at a tolerance against
 * BDF 5 at rtol 1e-11, row by row (the reference of tests/sim/test_tolerance.c). Prints, as
 * shares of the reference's peak dynamic contact force:
 *   - the peaks' errors, the worst row and the RMS over all rows and contacts;
 *   - the worst force row per 50 ms window and contact, beside the entry and exit times;
 *   - the force error split by the states it comes from (each mode, the vehicles' contact
 *     compressions, their velocities), from the row's state errors through the plant's
 *     right-hand side (the contact force is linear in the state);
 *   - the error at each contact's own peak beside that contact's worst row.
 * Usage: bench_history [rtol ...]   (none: the default, then 1e-5 and 1e-7) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "paper_platoon.h"

static const double points[3] = {5, 10, 15};

static void die(const char *what, const mlpv_error *e)
{
    fprintf(stderr, "bench_history: %s%s%s\n", what, e ? ": " : "", e ? e->message : "");
    exit(1);
}

static void crossing(const mlpv_plant *p, int tight, double rtol, mlpv_sim_result *r)
{
    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    o.points = points, o.npoints = 3, o.rtol = rtol;
    if (tight) o.method = MLPV_SIM_BDF, o.max_order = 5, o.rtol = 1e-11;
    mlpv_error e;
    if (mlpv_simulate(p, &o, r, &e)) die("simulate", &e);
}

/* The dynamic contact forces (W - d) of the state x at row k's time, into f[m]. */
static void forces(const mlpv_plant *p, mlpv_plant_work *w, double t, const double *x,
                   double *xdot, double *f)
{
    static const int all[PAPER_NVEH] = {1, 1, 1, 1, 1};
    mlpv_plant_rhs(p, w, t, x, all, xdot, f);
    for (int j = 0; j < p->ncontacts; j++) f[j] -= p->d[j];
}

/* The state group of x[i]: mode n (0..N-1, displacement and velocity), N the vehicles'
 * compressions, N + 1 their velocities (the sprung mass: e, vz). */
static int group(const mlpv_plant *p, int i)
{
    int N = p->cont->nmodes;
    return i < p->ns ? i % N : N + (i - p->ns) % 2;
}

static void report(const mlpv_plant *p, const mlpv_sim_result *a, const mlpv_sim_result *ref,
                   double rtol, int detail)
{
    int m = a->ncontacts, nx = a->nx, N = p->cont->nmodes, nt = a->nt;
    double fpk = 0, fa = 0, wpk = 0, wa = 0, ew = 0, ef = 0, ss = 0, t_ef = 0;
    for (int k = 0; k < nt; k++) {
        wpk = fmax(wpk, fabs(ref->w[k * 3 + 1])), wa = fmax(wa, fabs(a->w[k * 3 + 1]));
        ew = fmax(ew, fabs(a->w[k * 3 + 1] - ref->w[k * 3 + 1]));
        for (int j = 0; j < m; j++) {
            size_t at = (size_t)k * m + j;
            double d = a->W[at] - ref->W[at];
            fpk = fmax(fpk, fabs(ref->W[at] - p->d[j])), fa = fmax(fa, fabs(a->W[at] - p->d[j]));
            ss += d * d;
            if (fabs(d) > ef) ef = fabs(d), t_ef = a->t[k];
        }
    }
    double pk = fabs(fa / fpk - 1);
    printf("rtol %-8g %6ld steps: peak w %.2e, peak force %.2e; worst row w %.2e, force %.2e "
           "(t = %.3f s), RMS force %.2e; worst force row / peak force error %.1f\n",
           rtol, a->stats.steps, fabs(wa / wpk - 1), pk, ew / wpk, ef / fpk, t_ef,
           sqrt(ss / ((double)nt * m)) / fpk, ef / fpk / pk);
    if (!detail) return;

    printf("\nworst force row per 50 ms, per contact (contact j enters at 0.5 j s, leaves at "
           "0.5 j + 0.667 s):\n");
    for (int k0 = 0; k0 < nt; k0 += 50) {
        printf("  %.2f-%.2f s", a->t[k0], k0 + 50 < nt ? a->t[k0 + 50] : a->t[nt - 1]);
        for (int j = 0; j < m; j++) {
            double worst = 0;
            for (int k = k0; k < k0 + 50 && k < nt; k++)
                worst = fmax(worst, fabs(a->W[(size_t)k * m + j] - ref->W[(size_t)k * m + j]));
            printf(" %8.1e", worst / fpk);
        }
        printf("\n");
    }

    mlpv_plant_work *w = NULL;
    mlpv_error e;
    if (mlpv_plant_work_create(p, &w, &e)) die("plant work", &e);
    double *dx = malloc((size_t)nx * sizeof *dx), *xdot = malloc((size_t)nx * sizeof *xdot);
    double *share = calloc((size_t)N + 2, sizeof *share), f[PAPER_NVEH];
    if (!dx || !xdot || !share) die("out of memory", NULL);
    for (int k = 0; k < nt; k++)
        for (int g = 0; g < N + 2; g++) {
            for (int i = 0; i < nx; i++)
                dx[i] = group(p, i) == g ? a->x[(size_t)k * nx + i] - ref->x[(size_t)k * nx + i] : 0;
            forces(p, w, a->t[k], dx, xdot, f);
            for (int j = 0; j < m; j++) share[g] = fmax(share[g], fabs(f[j]) / fpk);
        }
    printf("\nforce error from each state group alone (max over rows and contacts):\n");
    for (int g = 0; g < N; g++) printf("  mode %2d %.2e\n", g + 1, share[g]);
    printf("  vehicles' compressions %.2e, velocities %.2e\n", share[N], share[N + 1]);
    free(dx), free(xdot), free(share);
    mlpv_plant_work_free(w);

    printf("\nerror at each contact's own peak, and its worst row:\n");
    for (int j = 0; j < m; j++) {
        int kp = 0;
        double best = 0, worst = 0;
        for (int k = 0; k < nt; k++) {
            size_t at = (size_t)k * m + j;
            if (fabs(ref->W[at] - p->d[j]) > best) best = fabs(ref->W[at] - p->d[j]), kp = k;
            worst = fmax(worst, fabs(a->W[at] - ref->W[at]));
        }
        size_t at = (size_t)kp * m + j;
        printf("  contact %d: peak at t = %.3f s, error there %.2e, worst row %.2e\n", j, a->t[kp],
               fabs(a->W[at] - ref->W[at]) / fpk, worst / fpk);
    }
    printf("\n");
}

int main(int argc, char **argv)
{
    mlpv_error e;
    mlpv_plant *p = paper_platoon(10, &e);
    if (!p) die("plant", &e);
    mlpv_sim_result ref, a;
    crossing(p, 1, 0, &ref);
    int n = argc > 1 ? argc - 1 : 3;
    for (int i = 0; i < n; i++) {
        double rtol = argc > 1 ? atof(argv[i + 1]) : (const double[]){0, 1e-5, 1e-7}[i];
        if (!(rtol >= 0 && rtol < 1)) die("rtol must be in [0, 1) (0: the default)", NULL);
        crossing(p, 0, rtol, &a);
        if (a.nt != ref.nt) die("rows differ from the reference's", NULL);
        report(p, &a, &ref, rtol, i == 0);
        mlpv_sim_result_clear(&a);
    }
    mlpv_sim_result_clear(&ref);
    mlpv_plant_free(p);
    return 0;
}
