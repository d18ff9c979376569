/* mlpv tune SCENARIO [-o DIR] [--set PATH=VALUE]... [--threads N] [-q] */
#include "lapack.h"
#include "cli.h"
#include "cli_certify.h"
#include "cli_tune.h"

#include "mlpv/synth.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DEFAULT_THREADS 2

/* see cli_analyze.c: OpenBLAS threads on top of ours oversubscribe the cores */
#if defined(__GNUC__)
#endif

static void usage(FILE *f)
{
    fputs("usage: mlpv tune SCENARIO [-o DIR] [--set PATH=VALUE]... [--threads N] [-q]\n"
          "\n"
          "Tunes the controller of the scenario's tune section (suspension laws [K_L], structure\n"
          "laws [K_c], gain schedules; see docs/controller.md) with NLopt, then verifies it by\n"
          "simulating the crossing with the passive and the tuned system. Writes into DIR:\n"
          "  tune.json     parameters, schedule, objective passive/tuned, constraints, algorithm,\n"
          "                evaluations, NLopt result\n"
          "  tuned.json    the scenario with the tuned controller (a `controller` section), which\n"
          "                `mlpv simulate` and `mlpv analyze` run unchanged\n"
          "  verify.csv    t, w@X:passive, w@X:tuned, W<i>:passive, W<i>:tuned, u<i>:tuned\n"
          "  verify.json   peaks and reductions;  verify.png (verify.gp) passive vs tuned\n"
          "\n"
          "flags:\n"
          "  -o, --output DIR      output folder (default out/<scenario name>)\n"
          "  --set PATH=VALUE      override a scenario key (repeatable), e.g.\n"
          "                        --set tune.max_evals=100\n"
          "  --threads N           analysis threads (default tune.threads, else 2)\n"
          "  -q, --quiet           print nothing but errors\n"
          "  -h, --help            this help\n"
          "\n"
          "exit status: 0 success, 1 the tuning or writing failed, 2 bad usage or scenario\n",
          f);
}

typedef struct {
    cli_progress *p;
    char label[96];
} tune_progress;

static void progress_cb(void *ctx, int evals, int max_evals, double best)
{
    tune_progress *t = ctx;
    if (!t->p) return;
    snprintf(t->label, sizeof t->label, "tuning (%d evaluations, best %.6g)", evals, best);
    cli_progress_set(t->p, max_evals > 0 ? fmin(1, (double)evals / max_evals) : -1, t->label);
}

static double pct(double passive, double tuned)
{
    return passive > 0 && isfinite(passive) && isfinite(tuned) ? 100 * (1 - tuned / passive) : NAN;
}

static void print_summary(const mlpv_scenario *sc, const mlpv_tune_spec *spec, const mlpv_tune_result *r,
                          const mlpv_tune_verification *v, const char *dir, int plotted)
{
    const mlpv_controller *k = &r->k;
    printf("%s: tuned %d parameter%s (%s%s%s) with %s, %d evaluations in %.2f s (best after %.2f s)\n",
           sc->name, k->np, k->np == 1 ? "" : "s", k->susp ? mlpv_susp_law_name(k->susp) : "",
           k->susp && k->structure ? " + " : "", k->structure ? mlpv_struct_law_name(k->structure) : "",
           r->algorithm, r->evals, r->seconds, r->seconds_to_best);
    double po = pct(r->passive.objective, r->tuned.objective);
    printf("  %s: passive %.6g%s, tuned %.6g", mlpv_objective_name(spec->objective), r->passive.objective,
           r->start_unstable ? " (frozen-unstable start: stabilised first)" : "", r->tuned.objective);
    if (isfinite(po)) printf(" (%.1f%% %s)", fabs(po), po >= 0 ? "lower" : "higher");
    printf("%s\n", r->tuned.feasible ? "" : "  [constraints NOT met]");
    for (int i = 0; i < k->np; i++) { /* every one, flagged when it ended on a bound */
        const char *w = mlpv_tune_bound_name(mlpv_tune_at_bound(spec, i, k->value[i]));
        printf("  %-24s %.6g", k->name[i], k->value[i]);
        if (w) printf(w[0] == 'f' ? "  (fixed: lo = hi)" : "  (at its %s bound)", w);
        printf("\n");
    }
    const mlpv_sim_result *a = &v->passive, *b = &v->tuned;
    for (int i = 0; i < a->npoints; i++) {
        double pa = 0, pb = 0;
        for (int t = 0; t < a->nt; t++)
            pa = fmax(pa, fabs(a->w[(size_t)t * a->npoints + i])), pb = fmax(pb, fabs(b->w[(size_t)t * b->npoints + i]));
        double pw = pct(pa, pb);
        printf("  crossing: peak w@%g %.4g mm -> %.4g mm (%.1f%% %s)\n", a->points[i], 1e3 * pa, 1e3 * pb,
               fabs(pw), pw >= 0 ? "lower" : "higher");
    }
    if (r->note[0]) printf("  note: %s\n", r->note);
    printf("  wrote %s/tune.json, tuned.json, verify.csv, verify.json%s\n", dir,
           plotted ? ", verify.png (and verify.gp)" : "");
    if (!plotted) printf("  note: gnuplot not found, plot not drawn; run gnuplot on %s/verify.gp\n", dir);
}

/* Every file a tune run may write: those this run does not write (certificate.json without
 * certificates, the plot without gnuplot) are removed from DIR. */
static const char *const TUNE_FILES[] = {"tune.json",  "tuned.json", "verify.csv",       "verify.json",
                                         "verify.png", "verify.gp",  "certificate.json", NULL};

/* The closed loop's certificates, when the scenario's analyze.compute asks for them
 * (cqlf, pdlf, l2gain): on the analysis grid, into DIR/certificate.json. */
static int certify_closed_loop(const mlpv_scenario *sc, const mlpv_controller *k,
                               const mlpv__stage *st, int quiet)
{
    const mlpv_scenario_analyze *a = &sc->analyze;
    if (!(a->cqlf || a->pdlf || a->l2gain)) return CLI_OK;
    mlpv_error err;
    mlpv_error_clear(&err);
    mlpv_plant *closed = NULL;
    mlpv_lpv_channels ch;
    memset(&ch, 0, sizeof ch);
    int rc = CLI_FAILED, n = a->count > 0 ? a->count : 1;
    double *pos = malloc((size_t)n * sizeof *pos);
    const char *in[MLPV_MAX_CHANNELS], *outc[MLPV_MAX_CHANNELS];
    for (int i = 0; i < a->ninputs; i++) in[i] = a->inputs[i];
    for (int i = 0; i < a->noutputs; i++) outc[i] = a->outputs[i];
    if (!pos) {
        cli_error("%s: out of memory", sc->name);
        goto done;
    }
    for (int i = 0; i < n; i++) pos[i] = n == 1 ? a->from : a->from + (a->to - a->from) * i / (n - 1.0);
    if (mlpv_synth_close(sc->plant, k, &closed, &err) ||
        (a->l2gain && mlpv_lpv_channels_parse(closed, in, a->ninputs, outc, a->noutputs, &ch, &err))) {
        cli_report_error(sc->name, &err);
        goto done;
    }
    mlpv_scenario csc = *sc; /* read-only copy on the closed loop */
    csc.plant = closed;
    if (!quiet) printf("closed loop:\n");
    rc = cli_run_certify(&csc, &ch, pos, n, st, quiet, NULL);
done:
    mlpv_lpv_channels_clear(&ch);
    mlpv_synth_closed_free(closed);
    free(pos);
    return rc;
}

int cli_run_tune(const mlpv_scenario *sc, const char *dir, int quiet, int threads, mlpv_tune_result *out)
{
    mlpv_error err;
    mlpv_error_clear(&err);
    mlpv_tune_spec *spec = malloc(sizeof *spec);
    mlpv_tune_result *r = malloc(sizeof *r);
    mlpv_tune_verification v;
    memset(&v, 0, sizeof v);
    int rc = CLI_FAILED;
    mlpv_status s;
    if (!spec || !r) {
        cli_error("%s: out of memory", sc->name);
        goto done;
    }
    if ((s = mlpv_scenario_tune_spec(sc, spec, &err))) {
        cli_report_error(sc->name, &err);
        rc = CLI_USAGE;
        goto done;
    }
    if (threads > 0) spec->threads = threads;
    else if (spec->threads <= 0) spec->threads = DEFAULT_THREADS;
    mlpv__blas_single();
    tune_progress tp = {cli_progress_start("tuning", quiet), ""};
    mlpv_tune_opts o = {progress_cb, &tp};
    s = mlpv_tune(sc->plant, spec, &o, r, &err);
    if (!s && !r->stable) { /* the least unstable point is no tuned controller: write nothing */
        cli_progress_done(tp.p);
        char at[256] = "";
        for (int i = 0, n = 0; i < r->k.np && n >= 0 && (size_t)n < sizeof at; i++)
            n += snprintf(at + n, sizeof at - (size_t)n, "%s%s = %g", i ? ", " : "", r->k.name[i], r->k.value[i]);
        cli_error("%s: tune: no stabilising point found: the closed loop was frozen-unstable at "
                  "every one of the %d evaluations; the least unstable (%s) has a worst frozen "
                  "abscissa of %.4g 1/s. Widen the bounds, change the law or give more "
                  "tune.max_evals. Nothing written.", sc->name, r->evals, at, r->tuned.abscissa);
        goto done;
    }
    if (!s) {
        cli_progress_set(tp.p, -1, "verifying (simulating passive and tuned)");
        s = mlpv_tune_verify(sc->plant, &r->k, &spec->sim, &v, &err);
    }
    cli_progress_done(tp.p);
    if (s) {
        cli_error("%s: tuning failed: %s", sc->name, err.message[0] ? err.message : mlpv_status_string(s));
        goto done;
    }
    int plotted = cli_gnuplot();
    mlpv__stage st;
    if (cli_stage_open(&st, dir)) goto done;
    const char *w = st.path; /* every file goes there first, then into dir together */
    if ((s = mlpv_tune_write_json(w, sc->name, spec, r, &err)) ||
        (s = mlpv_tune_write_scenario(w, sc, spec, &r->k, &err)) || (s = mlpv_tune_write_verify(w, &v, &err)) ||
        (s = mlpv_tune_plot_verify(w, sc->name, &v, plotted, &err))) {
        cli_stage_fail(&st, &err);
        goto done;
    }
    if (!quiet) print_summary(sc, spec, r, &v, dir, plotted);
    if ((rc = certify_closed_loop(sc, &r->k, &st, quiet)) != CLI_OK) {
        cli_stage_abandon(&st);
        goto done;
    }
    if ((rc = cli_stage_commit(&st, TUNE_FILES))) goto done;
    if (out) *out = *r;
    rc = CLI_OK;
done:
    mlpv_tune_verification_clear(&v);
    free(spec), free(r);
    return rc;
}

int cli_tune(int argc, char **argv)
{
    const char *threads_s = NULL;
    cli_extra_flag extra[] = {{"--threads", 1, &threads_s}};
    cli_args a;
    int rc = cli_parse("tune", argc, argv, extra, 1, &a);
    if (rc) return rc;
    if (a.help) {
        usage(stdout);
        return CLI_OK;
    }
    if (a.npos != 1) {
        cli_error("tune: %s (see mlpv tune --help)", a.npos ? "expected one scenario file" : "missing the SCENARIO file");
        return CLI_USAGE;
    }
    int threads = 0;
    if (threads_s && (rc = cli_threads_flag("tune", threads_s, &threads))) return rc;
    mlpv_scenario *sc = NULL;
    char dir[1024];
    if ((rc = cli_open_scenario(&a, &sc, dir, sizeof dir))) return rc;
    if (!sc->has_tune) {
        cli_error("%s: tune: the scenario has no tune section (see docs/controller.md)", a.pos[0]);
        mlpv_scenario_free(sc);
        return CLI_USAGE;
    }
    rc = cli_run_tune(sc, dir, a.quiet, threads, NULL);
    mlpv_scenario_free(sc);
    return rc;
}
