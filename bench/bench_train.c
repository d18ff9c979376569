/* Cost per step of a train of sprung axles (issue "rail": "a train of sprung axles is one
 * 200-state vehicle block factored as a dense 200 x 200 LU"): EN 1991-2 HSLM-A1 (50
 * axles, 200 states) as sprung axles (axle 2 t, suspension 1.2e6 N/m and 3e4 N s/m,
 * wheel-rail contact 1.5e9 N/m, as tests/sim/test_rail_validation.c) at 300 km/h over a
 * 20 m simply supported deck, 1e4 kg/m, 5 Hz, 2 % damping, 10 modes; bilateral contact.
 * The train starts with its front axle at x = 0 and the run lasts --duration seconds
 * (default 2 s: ~26 of the 50 axles are on the deck at the end), outputs at midspan
 * every 1 ms. Measured: the calling thread's CPU time (stats.cpu_seconds, the machine is
 * shared), best of --reps runs, divided by the CVODE steps, with the counters; and the
 * same run with an output row every 0.1 s (to tell the output's share).
 * Usage: bench_train [--duration S] [--reps R] [--hslm 1..10] */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mlpv/sim.h"

static void die(const char *what, const mlpv_error *e)
{
    fprintf(stderr, "bench_train: %s: %s\n", what, e ? e->message : "failed");
    exit(2);
}

static mlpv_plant *make_train(int which)
{
    mlpv_error e;
    mlpv_continuum *c = NULL;
    double z = 0.02, off[MLPV_HSLM_MAX_AXLES], load[MLPV_HSLM_MAX_AXLES];
    if (mlpv_continuum_simply_supported(20, 1e4, 0, 5, &z, 1, 10, &c, &e)) die("continuum", &e);
    int n = mlpv_hslm_a(which, off, load);
    if (n < 1) die("hslm", NULL);
    mlpv_axle ax = {.axle_mass = 2000, .suspension_stiffness = 1.2e6,
                    .suspension_damping = 3e4, .tyre_stiffness = 1.5e9};
    mlpv_vehicle *v = calloc(1, sizeof *v);
    if (!v) die("vehicle", NULL);
    if (mlpv_vehicle_train(v, n, off, load, 9.81, &ax, &e) ||
        mlpv_vehicle_set_motion(v, 0, 300 / 3.6, 0, &e))
        die("train", &e);
    mlpv_plant *p = NULL;
    if (mlpv_plant_create(c, v, 1, NULL, 9.81, MLPV_CONTACT_BILATERAL, &p, &e)) die("plant", &e);
    return p;
}

static void run(const mlpv_plant *p, double T, double dt, int reps, double *cpu, double *wmax,
                mlpv_sim_stats *st)
{
    double mid = 10;
    mlpv_sim_options o;
    mlpv_sim_options_default(&o);
    o.points = &mid, o.npoints = 1, o.duration = T, o.output_step = dt;
    *cpu = INFINITY;
    for (int r = 0; r < reps; r++) {
        mlpv_sim_result res;
        mlpv_error e;
        if (mlpv_simulate(p, &o, &res, &e)) die("mlpv_simulate", &e);
        *cpu = fmin(*cpu, res.stats.cpu_seconds);
        *wmax = -INFINITY;
        for (int i = 0; i < res.nt; i++) *wmax = fmax(*wmax, res.w[i]);
        *st = res.stats;
        mlpv_sim_result_clear(&res);
    }
}

int main(int argc, char **argv)
{
    double T = 2;
    int reps = 3, which = 1;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--duration") && i + 1 < argc) T = atof(argv[++i]);
        else if (!strcmp(argv[i], "--reps") && i + 1 < argc) reps = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--hslm") && i + 1 < argc) which = atoi(argv[++i]);
        else {
            fprintf(stderr, "usage: %s [--duration S] [--reps R] [--hslm 1..10]\n", argv[0]);
            return 2;
        }
    }
    if (!(T > 0) || reps < 1 || which < 1 || which > 10) {
        fprintf(stderr, "bench_train: bad arguments\n");
        return 2;
    }
    mlpv_plant *p = make_train(which);
    printf("bench_train: HSLM-A%d as sprung axles (%d axles, %d vehicle states, nx = %d), "
           "300 km/h, 20 m deck, 10 modes, %g s simulated, CPU time best of %d\n",
           which, p->ncontacts, p->veh[0].ns, p->nx, T, reps);
    const double steps_out[2] = {0.001, 0.1};
    for (int k = 0; k < 2; k++) {
        double cpu, wmax;
        mlpv_sim_stats st;
        run(p, T, steps_out[k], reps, &cpu, &wmax, &st);
        printf("rows every %5.3f s: %8.3f s CPU, %6ld steps, %6ld rhs, %4ld set-ups: %8.2f us/step"
               "  (peak w(L/2) %.9g m)\n",
               steps_out[k], cpu, st.steps, st.rhs_evals, st.lin_setups, 1e6 * cpu / st.steps, wmax);
    }
    mlpv_plant_free(p);
    return 0;
}
