/* mlpv simulate SCENARIO [-o DIR] [--set PATH=VALUE]... [--threads N] [-q] */
#include "cli.h"

#include "gnuplot_run.h"
#include "mlpv/plot.h"
#include "sim_abandon.h"
#include "simulate_pipeline.h"
#include "simulate_threads.h"

#include <stdio.h>
#include <string.h>
#include <unistd.h>

/* as analyze and tune: the summary and simulate.csv during and after the integration, on 2 cores
 * (measured: bench/README.md, bench_plots) */
#define DEFAULT_THREADS 2

static void usage(FILE *f)
{
    fputs("usage: mlpv simulate SCENARIO [-o DIR] [--set PATH=VALUE]... [--no-plots] [--threads N]\n"
          "                     [--large] [-q]\n"
          "\n"
          "Time simulation of the scenario's plant from the unloaded bridge at t = 0.\n"
          "Writes into DIR:\n"
          "  simulate.csv    t, w@X per output point, W1..Wm contact forces, then v@X, a@X,\n"
          "                  pos1..posm (contact positions) and w_static@L/2\n"
          "  road.csv        x, h: the road the contacts ran over (not for a smooth road)\n"
          "  simulate.json   max_w, max_abs_a, envelope, max_dynamic_force, DAF, modes,\n"
          "                  max_body_acceleration, solver statistics\n"
          "  simulate.png    bridge deflection above, contact forces below (simulate.gp,\n"
          "                  reading simulate_plot.bin: per curve the min and max of each\n"
          "                  of 1000 time bins)\n"
          "  positions.png   contact positions against time (positions.gp)\n"
          "  envelope.png    with 5 or more points: max |deck acceleration| and max/min\n"
          "                  deflection along the span (envelope.gp)\n"
          "\n"
          "flags:\n"
          "  -o, --output DIR      output folder (default out/<scenario name>); created if\n"
          "                        missing, reused if it exists (files are replaced atomically)\n"
          "  --set PATH=VALUE      override a scenario key, e.g. --set vehicles[0].speed=25;\n"
          "                        repeatable, applied in order before the scenario is checked\n"
          "  --no-plots            no PNGs and no .gp scripts (as simulate.plots: false), for\n"
          "                        scripted runs; those of an earlier run in DIR are removed\n"
          "  --threads N           threads for the summary and simulate.csv (default 2: one\n"
          "                        makes them during the integration; 1: after it); the\n"
          "                        files do not depend on N\n"
          "  --large               run more than 4 GB of memory or of simulate.csv (refused without: \"needs N GB\")\n"
          "  -q, --quiet           print nothing but errors\n"
          "  -h, --help            this help\n"
          "\n"
          "exit status: 0 success, 1 the simulation or writing failed, 2 bad usage or scenario\n",
          f);
}

static const char *yes_no(int n)
{
    return n == 1 ? "" : "s";
}

/* Every file a simulate run may write: those this run does not write (plots, road.csv)
 * are removed from DIR, so none of an earlier run is left to contradict the new results. */
static const char *const SIMULATE_FILES[] = {
    "simulate.csv",  "simulate.json", "road.csv",     "simulate.png", "simulate.gp",
    "positions.png", "positions.gp",  "envelope.png", "envelope.gp",  MLPV_PLOT_DATA,
    NULL};

/* The integration's progress on the terminal, and its rows handed to the pipeline: rows
 * 0..i are recorded when the fraction is i / nt (sim_abandon.h). */
typedef struct {
    cli_progress *prog;
    mlpv__pipeline *pl;
    const mlpv_sim_result *res; /* the one being integrated */
} sim_watch;

static void progress_cb(void *ctx, double fraction)
{
    sim_watch *w = ctx;
    cli_progress_set(w->prog, fraction, NULL);
    if (w->pl) mlpv__pipeline_progress(w->pl, w->res, fraction);
}

/* Before a failed integration frees its rows, and before the staging folder goes. */
static void stop_pipeline(void *ctx)
{
    sim_watch *w = ctx;
    mlpv__pipeline_abandon(w->pl);
    w->pl = NULL;
}

int cli_run_simulate(const mlpv_scenario *sc, const char *dir, int quiet, int threads,
                     const char *label, mlpv_sim_summary *sum_out)
{
    if (threads <= 0) threads = DEFAULT_THREADS;
    mlpv_error err;
    mlpv_error_clear(&err);
    mlpv_sim_result res;
    mlpv_sim_summary sum;
    memset(&res, 0, sizeof res);
    memset(&sum, 0, sizeof sum);
    sim_watch watch = {.res = &res};
    int rc = CLI_FAILED, have_sum = 0;
    const mlpv_plant *p = sc->plant;

    mlpv__stage st;
    if ((rc = cli_stage_open(&st, dir))) goto done;
    rc = CLI_FAILED;
    const char *w = st.path; /* every file goes there first, then into dir together */
    int plotted = sc->plots && cli_gnuplot();
    /* gnuplot loads its libraries while the crossing is computed and draws the scripts
     * once they are written (a failure to start it here: the plots start it themselves) */
    if (plotted) mlpv__gnuplot_prestart(w, &err), mlpv_error_clear(&err);

    /* on 2 threads or more the summary's per-row part and simulate.csv are made while the
     * crossing is integrated (simulate_pipeline.h); on 1, or if its thread cannot start,
     * after it: the same files */
    if (threads >= 2 && mlpv__pipeline_start(&watch.pl, w, p, threads, &err))
        watch.pl = NULL, mlpv_error_clear(&err);
    watch.prog = cli_progress_start(label ? label : "simulating", quiet);
    mlpv_sim_options opt = sc->sim;
    opt.progress = progress_cb;
    opt.progress_ctx = &watch;
    mlpv_status s = mlpv__simulate_abandoned(p, &opt, stop_pipeline, &watch, &res, &err);
    cli_progress_done(watch.prog);
    if (s) {
        stop_pipeline(&watch);
        mlpv__stage_abort(&st);
        cli_error("%s: simulation failed: %s", sc->name,
                  err.message[0] ? err.message : mlpv_status_string(s));
        goto done;
    }
    /* the plots first, simulate.png and positions.png before the summary (they need none):
     * gnuplot draws them from their own plot-sized data while the summary, simulate.csv and
     * the rest are computed and written; the commit waits for it */
    if (watch.pl) mlpv__pipeline_rows(watch.pl, &res, res.nt); /* all of them */
    if (sc->plots && (s = mlpv_plot_simulate(w, sc->name, p, &res, plotted, &err))) {
        stop_pipeline(&watch);
        cli_stage_fail(&st, &err);
        goto done;
    }
    int pipelined = watch.pl != NULL;
    if (pipelined) { /* simulate.csv is in the staging folder with the summary */
        s = mlpv__pipeline_finish(watch.pl, &sum, &err);
        watch.pl = NULL;
        if (s) {
            cli_stage_fail(&st, &err);
            goto done;
        }
    } else if ((s = mlpv__sim_summarize(p, &res, &sum, threads, &err))) {
        mlpv__stage_abort(&st);
        cli_report_error(sc->name, &err);
        goto done;
    }
    have_sum = 1;
    int envelope = res.npoints >= MLPV_PLOT_ENVELOPE_MIN_POINTS;
    if ((sc->plots && (s = mlpv_plot_envelope(w, sc->name, p, &res, &sum, plotted, &err))) ||
        (!pipelined && (s = mlpv__report_simulate_csv(w, p, &res, &sum, threads, 0, &err))) ||
        (s = mlpv_report_simulate_json(w, sc->name, p, &res, &sum, &err)) ||
        (mlpv_report_has_road(p) && (s = mlpv_report_road_csv(w, p, &res, &err)))) {
        cli_stage_fail(&st, &err);
        goto done;
    }
    if (cli_stage_commit(&st, SIMULATE_FILES)) goto done;
    if (!quiet) {
        printf("%s: simulated %.4g s (%d rows, %ld steps, %.2f s cpu", sc->name, res.t[res.nt - 1],
               res.nt, res.stats.steps, res.stats.cpu_seconds);
        if (res.stats.liftoffs || res.stats.touchdowns)
            printf(", %ld lift-off%s, %ld touchdown%s", res.stats.liftoffs,
                   yes_no((int)res.stats.liftoffs), res.stats.touchdowns,
                   yes_no((int)res.stats.touchdowns));
        printf(")\n");
        printf("  peak midspan deflection %.4g mm at t = %.4g s, static %.4g mm, DAF %.4f\n",
               1e3 * sum.max_w_mid, sum.t_max_w_mid, 1e3 * sum.max_w_static_mid, sum.DAF);
        double fmax = 0;
        int jmax = 0;
        for (int j = 0; j < sum.ncontacts; j++)
            if (sum.max_dynamic_force[j] > fmax) fmax = sum.max_dynamic_force[j], jmax = j;
        if (sum.ncontacts)
            printf("  peak dynamic contact force %.4g kN (W%d)\n", 1e-3 * fmax, jmax + 1);
        for (int q = 0; q < sum.nactuators; q++)
            printf("  actuator %d: peak force on the bridge %.4g kN\n", q + 1,
                   1e-3 * sum.max_actuator_force[q]);
        if (sum.i_max_a >= 0)
            printf("  peak deck acceleration %.4g m/s^2 at x = %g m (t = %.4g s) over %d point%s\n",
                   sum.max_a_deck, sum.x_max_a_deck, sum.t_max_a_deck, sum.npoints,
                   yes_no(sum.npoints));
        for (int v = 0; v < sum.nveh; v++)
            if (sum.body_state[v] >= 0)
                printf("  vehicle %d: peak body acceleration %.4g m/s^2 (%s, t = %.4g s)\n", v + 1,
                       sum.max_body_acc[v], p->veh[v].state_name[sum.body_state[v]],
                       sum.t_max_body_acc[v]);
        if (sc->additional_damping_given)
            printf("  additional damping EN 1991-2 for a %g m span: +%.4g %% on every mode\n",
                   sc->additional_damping_span, 100 * sc->additional_damping);
        if (sum.rail)
            printf("  modes: %d kept up to %.4g Hz, EN 1991-2 cut-off %.4g Hz (%s)\n", sum.modes.kept,
                   sum.modes.highest, sum.modes.cutoff, sum.modes.enough ? "enough" : "too few");
        for (int k = 0; k < sum.nwarnings; k++) printf("  warning: %s\n", sum.warnings[k]);
        printf("  wrote %s/simulate.csv, simulate.json%s\n", dir,
               !plotted   ? ""
               : envelope ? ", simulate.png, positions.png, envelope.png (and their .gp scripts)"
                          : ", simulate.png, positions.png (and their .gp scripts)");
        if (sc->plots && !plotted)
            printf("  note: gnuplot not found, plots not drawn; run gnuplot on %s/simulate.gp%s "
                   "positions.gp once it is installed\n",
                   dir, envelope ? ", envelope.gp and" : " and");
    }
    rc = CLI_OK;
done:
    stop_pipeline(&watch); /* (none left: every path stops it before the staging folder goes) */
    mlpv_sim_result_clear(&res);
    if (rc == CLI_OK && sum_out)
        *sum_out = sum;
    else if (have_sum)
        mlpv_sim_summary_clear(&sum);
    return rc;
}

int cli_simulate(int argc, char **argv)
{
    const char *no_plots = NULL, *threads_s = NULL;
    cli_extra_flag extra[] = {{"--no-plots", 0, &no_plots}, {"--threads", 1, &threads_s}};
    cli_args a;
    int rc = cli_parse("simulate", argc, argv, extra, 2, &a);
    if (rc) return rc;
    if (a.help) {
        usage(stdout);
        return CLI_OK;
    }
    if (a.npos != 1) {
        cli_error("simulate: %s (see mlpv simulate --help)",
                  a.npos ? "expected one scenario file" : "missing the SCENARIO file");
        return CLI_USAGE;
    }
    int threads = DEFAULT_THREADS;
    if (threads_s && (rc = cli_threads_flag("simulate", threads_s, &threads))) return rc;
    mlpv_scenario *sc = NULL;
    char dir[1024];
    if ((rc = cli_open_scenario(&a, &sc, dir, sizeof dir))) return rc;
    if (no_plots) sc->plots = 0;
    if (!(rc = cli_check_simulate_size(sc, a.large)))
        rc = cli_run_simulate(sc, dir, a.quiet, threads, "simulating", NULL);
    mlpv_scenario_free(sc);
    return rc;
}
