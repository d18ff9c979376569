/* mlpv analyze SCENARIO [-o DIR] [--set PATH=VALUE]... [--threads N] [-q] */
#include "lapack.h"
#include "cli_analyze.h"
#include "cli.h"
#include "cli_analyze_lpv.h"
#include "cli_certify.h"
#include "cli_stream.h"

#include "mlpv/element.h"
#include "mlpv/lpv_file.h"
#include "mlpv/report_analyze.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define DEFAULT_THREADS 2

/* OpenBLAS runs its own thread pool inside every call; with our worker threads on top the
 * two oversubscribe the cores (seen: 40x slower with 5 workers on 2 cores). The command owns
 * the process, so it asks OpenBLAS, when that is the BLAS, to stay on the calling thread. */
#if defined(__GNUC__)
#endif

static void usage(FILE *f)
{
    fputs("usage: mlpv analyze SCENARIO [-o DIR] [--set PATH=VALUE]... [--threads N] [--large] [-q]\n"
          "       mlpv analyze LPVFILE [-o DIR] [--compute eig,h2,hinf,lyap,cqlf,pdlf,l2gain] [-q]\n"
          "\n"
          "Frozen-parameter analysis of the scenario's LPV plant over a grid of positions of\n"
          "vehicle 1's front contact (analyze.grid; default: from the span entry until the last\n"
          "vehicle has left, 201 points), every vehicle where it is when vehicle 1 is there, and\n"
          "optionally over speeds (analyze.speeds: every vehicle at that speed). At each point:\n"
          "frozen eigenvalues, spectral abscissa, minimum damping ratio, H2 and H-infinity norms\n"
          "from analyze.inputs (d, dK, road) to analyze.outputs (w@X, v@X, a@X, W, susp), and\n"
          "whether the frozen Lyapunov equation has a positive definite solution.\n"
          "Writes into DIR:\n"
          "  analyze.csv     position,[speed,]time,abscissa,min_damping,h2,hinf,hinf_freq,lyap\n"
          "                  (inf where a norm is unbounded: D != 0 for H2, or an unstable point)\n"
          "  eig.csv         position,[speed,]re,im,branch: every frozen eigenvalue, matched\n"
          "                  from one position to the next (branch) so root loci are curves\n"
          "  analyze.json    grid, channels, worst abscissa and where, max H-infinity and where\n"
          "  stability.png, norms.png, rootloci.png, heatmap.png (speed axis only), with their\n"
          "                  .gp scripts\n"
          "Frozen results depend on the realization (see the SPEC and analyze.json).\n"
          "An mlpv-lpv file (.json, .mat) instead of a scenario: the same frozen analysis at its\n"
          "grid points (analyze.csv and eig.csv with the parameters as columns) and the\n"
          "certificates with its rate bounds and basis (certificate.json); see docs/guide.md.\n"
          "\n"
          "flags:\n"
          "  -o, --output DIR      output folder (default out/<scenario name>)\n"
          "  --set PATH=VALUE      override a scenario key, e.g. --set analyze.grid.count=401\n"
          "  --threads N           worker threads (default 2); results do not depend on N\n"
          "  --compute LIST        LPV file only: what to compute (default: all)\n"
          "  --large               run a grid of more than 4 GB of memory or files (refused without: \"needs N GB\")\n"
          "  -q, --quiet           print nothing but errors\n"
          "  -h, --help            this help\n"
          "\n"
          "exit status: 0 success, 1 the analysis or writing failed, 2 bad usage or scenario\n",
          f);
}

static void on_progress(void *ctx, double frac)
{
    cli_progress_set(ctx, frac, NULL);
}

static double speed_at(const mlpv_analysis *r, int k)
{
    return r->nspeeds > 0 && k >= 0 ? r->speed[k] : NAN;
}

static void fill_summary(const mlpv_analysis *r, cli_analyze_summary *s)
{
    memset(s, 0, sizeof *s);
    s->npoints = r->npoints;
    s->worst_abscissa = s->worst_position = s->min_damping = s->min_damping_position = NAN;
    s->max_hinf = s->max_hinf_position = s->max_hinf_freq = NAN;
    s->worst_speed = s->min_damping_speed = s->max_hinf_speed = NAN;
    s->max_finite_hinf = s->max_finite_hinf_position = s->max_finite_hinf_speed = NAN;
    for (int k = 0; k < r->npoints; k++) {
        s->stable += r->stable[k] == MLPV_STABLE, s->marginal += r->stable[k] == MLPV_MARGINAL;
        s->lyapunov += r->lyap[k] == 1;
        if (!isnan(r->min_damping[k]) && !(r->min_damping[k] >= s->min_damping))
            s->min_damping = r->min_damping[k], s->min_damping_position = r->position[k],
            s->min_damping_speed = speed_at(r, k);
        if (isinf(r->hinf[k])) s->ninf_hinf++;
        else if (isfinite(r->hinf[k]) && !(r->hinf[k] <= s->max_finite_hinf))
            s->max_finite_hinf = r->hinf[k], s->max_finite_hinf_position = r->position[k],
            s->max_finite_hinf_speed = speed_at(r, k);
    }
    int k = mlpv_analysis_worst_abscissa(r);
    if (k >= 0)
        s->worst_abscissa = r->abscissa[k], s->worst_position = r->position[k],
        s->worst_speed = speed_at(r, k);
    k = mlpv_analysis_max_hinf(r);
    if (k >= 0)
        s->max_hinf = r->hinf[k], s->max_hinf_position = r->position[k],
        s->max_hinf_freq = r->hinf_freq[k], s->max_hinf_speed = speed_at(r, k);
    s->seconds = r->seconds;
}

/* " and 25 m/s" after a position when there is a speed axis. */
static const char *at_speed(double v, char *buf, size_t size)
{
    if (isnan(v)) return "";
    snprintf(buf, size, ", speed %g m/s", v);
    return buf;
}

static void print_report(const mlpv_scenario *sc, const mlpv_analysis *r,
                         const mlpv_lpv_channels *ch, const cli_analyze_summary *s, int threads,
                         const char *dir, int plotted)
{
    const mlpv_scenario_analyze *a = &sc->analyze;
    printf("%s: analyzed %d position%s", sc->name, r->npos, r->npos == 1 ? "" : "s");
    if (r->nspeeds) printf(" x %d speed%s", r->nspeeds, r->nspeeds == 1 ? "" : "s");
    printf(" (%d states, %d input%s, %d output%s, %d thread%s, %.3f s)\n", r->nx, ch->nu,
           ch->nu == 1 ? "" : "s", ch->ny, ch->ny == 1 ? "" : "s", threads, threads == 1 ? "" : "s",
           r->seconds);
    char b1[48], b2[48];
    printf("  worst frozen spectral abscissa %.4g 1/s at position %g m%s; stable at %d of %d "
           "points",
           s->worst_abscissa, s->worst_position, at_speed(s->worst_speed, b1, sizeof b1),
           s->stable, s->npoints);
    if (s->marginal)
        printf(" (%d marginal: |abscissa| <= %g max|lambda|, not stable)", s->marginal, MLPV_STABILITY_RTOL);
    printf("\n");
    printf("  minimum damping ratio %.4g at position %g m%s\n", s->min_damping,
           s->min_damping_position, at_speed(s->min_damping_speed, b1, sizeof b1));
    if (a->hinf && s->ninf_hinf == 0 && !isnan(s->max_hinf))
        printf("  max H-infinity norm %.6g at %.4g rad/s, position %g m%s\n", s->max_hinf,
               s->max_hinf_freq, s->max_hinf_position, at_speed(s->max_hinf_speed, b1, sizeof b1));
    if (a->hinf && s->ninf_hinf > 0) { /* unstable points: say so, and what is finite */
        printf("  H-infinity norm infinite at %d of %d points (frozen unstable or marginal)", s->ninf_hinf,
               s->npoints);
        if (!isnan(s->max_finite_hinf))
            printf("; largest finite %.6g at position %g m%s", s->max_finite_hinf,
                   s->max_finite_hinf_position, at_speed(s->max_finite_hinf_speed, b2, sizeof b2));
        printf("\n");
    }
    if (a->lyap)
        printf("  frozen Lyapunov certificate at %d of %d points\n", s->lyapunov, s->npoints);
    if (r->nfailed)
        printf("  warning: %d point%s failed numerically (nan in analyze.csv): %s\n", r->nfailed,
               r->nfailed == 1 ? "" : "s", r->first_failure);
    printf("  wrote %s/analyze.csv, %sanalyze.json%s%s%s%s\n", dir, a->eig ? "eig.csv, " : "",
           plotted ? (a->h2 || a->hinf ? ", stability.png, norms.png" : ", stability.png") : "",
           plotted && r->nspeeds ? ", heatmap.png" : "", plotted && a->eig ? ", rootloci.png" : "",
           plotted ? " (and their .gp scripts)" : "");
    if (!plotted)
        printf("  note: gnuplot not found, plots not drawn; run gnuplot on the .gp scripts in %s "
               "once it is installed\n",
               dir);
}

/* Every file an analyze run may write (a scenario's or an LPV file's): those this run
 * does not write (eig.csv and the root loci without "eig", the heat map without a speed
 * axis, ...) are removed from DIR, so DIR holds one run's results. */
const char *const CLI_ANALYZE_FILES[] = {
    "analyze.csv",   "eig.csv",      "analyze.json", "stability.png", "stability.gp",
    "norms.png",     "norms.gp",     "rootloci.png", "rootloci.gp",   "heatmap.png",
    "heatmap.gp",    "stream.csv",   "stream.png",   "stream.gp",     "certificate.json",
    NULL};

int cli_run_analyze(const mlpv_scenario *sc, const char *dir, int quiet, int threads,
                    const char *label, cli_analyze_summary *sum)
{
    const mlpv_scenario_analyze *a = &sc->analyze;
    const mlpv_plant *p = sc->plant;
    mlpv_error err;
    mlpv_error_clear(&err);
    mlpv_lpv_channels ch;
    mlpv_analysis r;
    memset(&ch, 0, sizeof ch);
    memset(&r, 0, sizeof r);
    int rc = CLI_FAILED;
    if (threads <= 0) threads = DEFAULT_THREADS;
    const char *in[MLPV_MAX_CHANNELS], *out[MLPV_MAX_CHANNELS];
    for (int i = 0; i < a->ninputs; i++)
        in[i] = a->inputs[i];
    for (int i = 0; i < a->noutputs; i++)
        out[i] = a->outputs[i];
    double *pos = malloc((size_t)a->count * sizeof *pos);
    if (!pos) {
        cli_error("%s: out of memory for %d grid points", sc->name, a->count);
        return CLI_FAILED;
    }
    for (int i = 0; i < a->count; i++) /* both ends exact */
        pos[i] = a->count == 1 ? a->from
                               : (i == a->count - 1
                                      ? a->to
                                      : a->from + (a->to - a->from) * i / (double)(a->count - 1));
    mlpv_status s = mlpv_lpv_channels_parse(p, in, a->ninputs, out, a->noutputs, &ch, &err);
    if (s) {
        cli_report_error(sc->name, &err);
        rc = CLI_USAGE; /* the scenario checks channels already: only the C API gets here */
        goto done;
    }
    mlpv_analyze_opts o;
    mlpv_analyze_opts_default(&o);
    o.npos = a->count, o.position = pos, o.nspeeds = a->nspeeds, o.speeds = a->speeds;
    /* eigenvalues always: the abscissa and damping columns are cheap and always wanted;
     * analyze.compute without "eig" only drops eig.csv and the root loci (skipping the
     * matching of the curves would save 0.14 % of a sweep: bench/README.md, bench_analyze_eig) */
    o.eig = 1, o.h2 = a->h2, o.hinf = a->hinf, o.lyap = a->lyap, o.threads = threads;
    if (threads > 1) mlpv__blas_single();
    cli_progress *prog = cli_progress_start(label ? label : "analyzing", quiet);
    o.progress = prog ? on_progress : NULL, o.progress_ctx = prog;
    s = mlpv_analyze(p, &ch, &o, &r, &err);
    cli_progress_done(prog);
    if (s) {
        cli_error("%s: analysis failed: %s", sc->name,
                  err.message[0] ? err.message : mlpv_status_string(s));
        goto done;
    }
    mlpv_analyze_info info = {sc->name, &ch,    in,   a->ninputs,
                              out,      a->noutputs, threads, 1e-7,
                              mlpv_plant_linearization(p)};
    mlpv__stage st;
    if (cli_stage_open(&st, dir)) goto done;
    const char *w = st.path; /* every file goes there first, then into dir together */
    int plotted = cli_gnuplot();
    if ((s = mlpv_report_analyze_csv(w, &r, &err)) ||
        (a->eig && (s = mlpv_report_eig_csv(w, &r, &err))) ||
        (s = mlpv_report_analyze_json(w, &r, &info, &err)) ||
        (s = mlpv_plot_analyze(w, sc->name, &r, a->eig, plotted, &err))) {
        cli_stage_fail(&st, &err);
        goto done;
    }
    cli_analyze_summary su;
    fill_summary(&r, &su);
    su.certified = -1;
    if (!quiet) print_report(sc, &r, &ch, &su, threads, dir, plotted);
    if (a->stream_spacing > 0 && (rc = cli_write_stream(sc, &st, quiet)) != CLI_OK) {
        cli_stage_abandon(&st);
        goto done;
    }
    if (a->cqlf || a->pdlf || a->l2gain) {
        cli_cert_summary cs;
        if ((rc = cli_run_certify(sc, &ch, pos, a->count, &st, quiet, &cs))) {
            cli_stage_abandon(&st);
            goto done;
        }
        su.certified = cs.computed[1] ? cs.certified[1] : cs.computed[0] ? cs.certified[0] : -1;
    }
    if ((rc = cli_stage_commit(&st, CLI_ANALYZE_FILES))) goto done;
    if (sum) *sum = su;
    rc = CLI_OK;
done:
    free(pos);
    mlpv_analysis_clear(&r);
    mlpv_lpv_channels_clear(&ch);
    return rc;
}

int cli_analyze(int argc, char **argv)
{
    const char *threads_s = NULL, *compute_s = NULL;
    cli_extra_flag extra[] = {{"--threads", 1, &threads_s}, {"--compute", 1, &compute_s}};
    cli_args a;
    int rc = cli_parse("analyze", argc, argv, extra, 2, &a);
    if (rc) return rc;
    if (a.help) {
        usage(stdout);
        return CLI_OK;
    }
    if (a.npos != 1) {
        cli_error("analyze: %s (see mlpv analyze --help)",
                  a.npos ? "expected one scenario file" : "missing the SCENARIO file");
        return CLI_USAGE;
    }
    if (mlpv_lpv_file_detect(a.pos[0])) { /* SPEC "Generic LPV systems" */
        if (a.nsets) {
            cli_error("analyze: --set applies to scenarios, not to the LPV file %s", a.pos[0]);
            return CLI_USAGE;
        }
        return cli_analyze_lpv(a.pos[0], a.outdir, a.quiet, compute_s);
    }
    if (compute_s) {
        cli_error("analyze: --compute is for mlpv-lpv files (a scenario says analyze.compute)");
        return CLI_USAGE;
    }
    int threads = DEFAULT_THREADS;
    if (threads_s && (rc = cli_threads_flag("analyze", threads_s, &threads))) return rc;
    mlpv_scenario *sc = NULL;
    char dir[1024];
    if ((rc = cli_open_scenario(&a, &sc, dir, sizeof dir))) return rc;
    if (!(rc = cli_check_analyze_size(sc, a.large))) rc = cli_run_analyze(sc, dir, a.quiet, threads, "analyzing", NULL);
    mlpv_scenario_free(sc);
    return rc;
}
