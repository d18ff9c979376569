/* mlpv analyze, periodic-stream part: stream.csv and the resonance curve. */
#include "cli_stream.h"
#include "cli.h"

#include "mlpv/stream.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void on_progress(void *ctx, double frac)
{
    cli_progress_set(ctx, frac, NULL);
}

/* What the run found, in a few lines. */
static void print_report(const mlpv_scenario *sc, const mlpv_stream_result *r,
                         const char *const *labels, const char *dir, int plotted)
{
    printf("%s: periodic stream of vehicle 1 every %g m (%d on the span at once, %d states), "
           "%d speed%s (%.3f s)\n",
           sc->name, r->spacing, r->nveh, r->nx, r->nspeeds, r->nspeeds == 1 ? "" : "s",
           r->seconds);
    if (sc->plant->nveh > 1)
        printf("  note: the platoon and any further vehicles are ignored: the stream repeats "
               "vehicle 1\n");
    for (int k = 0; k < r->npoints; k++) {
        int b = -1;
        for (int i = 0; i < r->nspeeds; i++) {
            double v = r->peak[(size_t)i * r->npoints + k];
            if (isfinite(v) && (b < 0 || v > r->peak[(size_t)b * r->npoints + k])) b = i;
        }
        char lab[64];
        if (labels[k])
            snprintf(lab, sizeof lab, "%s", labels[k]);
        else
            snprintf(lab, sizeof lab, "w@%g", r->points[k]);
        if (b >= 0)
            printf("  largest steady-state peak %s = %.4g mm at %g m/s (passing frequency v/s = "
                   "%.3g Hz; bridge f1 = %.3g Hz)\n",
                   lab, 1e3 * r->peak[(size_t)b * r->npoints + k], r->speed[b],
                   r->speed[b] / r->spacing, r->f1);
    }
    int worst = 0, unstable = 0;
    for (int i = 0; i < r->nspeeds; i++) {
        unstable += !(r->max_multiplier[i] < 1);
        if (r->max_multiplier[i] > r->max_multiplier[worst]) worst = i;
    }
    printf("  largest Floquet multiplier |mu| = %.6g at %g m/s: %s\n", r->max_multiplier[worst],
           r->speed[worst],
           unstable ? "parametrically unstable (no steady state: peaks inf)"
                    : "every speed settles to its periodic steady state");
    if (unstable) printf("  %d of %d speeds unstable\n", unstable, r->nspeeds);
    printf("  wrote %s/stream.csv%s\n", dir,
           plotted ? ", stream.png (and stream.gp)" : ", stream.gp");
    if (!plotted)
        printf("  note: gnuplot not found, stream.png not drawn; run gnuplot on stream.gp in %s "
               "once it is installed\n",
               dir);
}

int cli_write_stream(const mlpv_scenario *sc, const mlpv__stage *st, int quiet)
{
    if (!sc || !sc->plant || !st) {
        cli_error("stream: no scenario or output folder");
        return CLI_FAILED;
    }
    const mlpv_scenario_analyze *a = &sc->analyze;
    if (!(a->stream_spacing > 0)) {
        cli_error("%s: no analyze.stream.spacing: nothing to do for the stream analysis", sc->name);
        return CLI_FAILED;
    }
    double points[MLPV_MAX_CHANNELS];
    const char *labels[MLPV_MAX_CHANNELS] = {NULL};
    int np = 0;
    for (int i = 0; i < a->noutputs; i++) { /* displacement outputs only: w@X */
        char *end;
        if (strncmp(a->outputs[i], "w@", 2)) continue;
        double x = strtod(a->outputs[i] + 2, &end);
        if (end == a->outputs[i] + 2 || *end) continue;
        points[np] = x, labels[np] = a->outputs[i], np++;
    }
    if (np == 0) points[0] = 0.5 * sc->plant->cont->length, labels[0] = NULL, np = 1;
    mlpv_stream_opts o;
    mlpv_stream_opts_default(&o);
    o.spacing = a->stream_spacing;
    o.nspeeds = a->nspeeds, o.speeds = a->speeds;
    o.npoints = np, o.points = points;
    mlpv_error err;
    mlpv_error_clear(&err);
    mlpv_stream_result r;
    memset(&r, 0, sizeof r);
    cli_progress *prog = cli_progress_start("periodic stream", quiet);
    o.progress = prog ? on_progress : NULL, o.progress_ctx = prog;
    mlpv_status s = mlpv_stream_analyze(sc->plant, &o, &r, &err);
    cli_progress_done(prog);
    if (s) {
        cli_error("%s: stream analysis failed: %s", sc->name,
                  err.message[0] ? err.message : mlpv_status_string(s));
        return CLI_FAILED;
    }
    int rc = CLI_FAILED, plotted = cli_gnuplot();
    if ((s = mlpv_stream_write_csv(st->path, &r, labels, &err)) ||
        (s = mlpv_stream_plot(st->path, sc->name, &r, labels, plotted, &err))) {
        mlpv__stage_name_dir(st, &err);
        cli_report_error(NULL, &err);
        goto done;
    }
    if (!quiet) print_report(sc, &r, labels, st->dir, plotted);
    rc = CLI_OK;
done:
    mlpv_stream_result_clear(&r);
    return rc;
}
