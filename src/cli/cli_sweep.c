/* mlpv sweep SCENARIO [-o DIR] [--threads N] [--resume] [--set PATH=VALUE]... [-q] */
#include "cli.h"
#include "cli_sweep.h"
#include "input_file.h"
#include "rail_io.h"
#include "sweep_io.h"

#include "mlpv/plot.h"
#include "mlpv/sweep.h"
#include "util.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#ifdef MLPV_HAVE_MPI
#include "lazy_mpi.h" /* loaded only under a launcher */
#endif

static void usage(FILE *f)
{
    fputs("usage: mlpv sweep SCENARIO [-o DIR] [--threads N] [--resume] [--set PATH=VALUE]...\n"
          "                  [--no-plots] [-q]\n"
          "       mpirun -n R mlpv sweep SCENARIO ...   (built with MPI: cases over R ranks)\n"
          "\n"
          "A parametric study: the scenario's sweep section varies any of its keys over axes\n"
          "(values, linear or log ranges; product or zip) and Monte Carlo draws, and each case\n"
          "runs the section's task (simulate or analyze). Every case is checked before any\n"
          "runs. Writes into DIR:\n"
          "  sweep.csv       one row per case in case order: case, the values, the metrics,\n"
          "                  status (ok or failed), message\n"
          "  sweep.json      the study, counts, the extreme case and statistics of each metric\n"
          "  sweep.png       the key metrics against the first axis, a curve per value of the\n"
          "                  second (sweep.gp, data in sweep.dat); with two numeric axes\n"
          "                  sweep_map.png, a map over both (sweep_map.gp, sweep_map.dat)\n"
          "  sweep.journal   while it runs: the rows so far (removed once the files are written)\n"
          "  cases/          with sweep.keep_cases: each case's own result files\n"
          "A scenario with a rail section (docs/rail.md) is the EN 1991-2 check: its trains\n"
          "at its speeds, refined near the resonances v = n0 D / i, and besides sweep.csv\n"
          "and sweep.json (no sweep.png):\n"
          "  rail.csv        a row per train and speed: max |deck acceleration|, max\n"
          "                  deflection, DAF\n"
          "  rail.json       pass/fail and margin per limit, the governing train and speed,\n"
          "                  each train's resonances and worst case, the envelope\n"
          "  rail.png        max deck acceleration against speed per train, the limit\n"
          "  rail_envelope.png  along the span at the governing case\n"
          "\n"
          "flags:\n"
          "  -o, --output DIR      output folder (default out/<scenario name>)\n"
          "  --threads N           worker threads (default: the number of cores); under mpirun\n"
          "                        per rank (default: the cores over the ranks on the machine)\n"
          "  --resume              finish an interrupted sweep in DIR from its journal, without\n"
          "                        running the recorded cases again\n"
          "  --set PATH=VALUE      override a scenario key for every case (repeatable)\n"
          "  --no-plots            no PNGs and no .gp scripts (as simulate.plots: false)\n"
          "  -q, --quiet           print nothing but errors (no progress either)\n"
          "  -h, --help            this help\n"
          "\n"
          "Progress goes to stderr: a bar with cases, rate and time left on a terminal, a line\n"
          "every 10 s otherwise.\n"
          "Under mpirun (built with MPI) rank 0 hands out the cases as ranks ask for them,\n"
          "computes cases itself, and alone prints, keeps the journal and writes the files:\n"
          "the same sweep.csv as one process, sweep.json differing in seconds, threads (per\n"
          "rank) and ranks. A rank that dies ends the job; --resume (under mpirun or not)\n"
          "finishes it. mpirun binds each of 2 ranks to a core: with --threads above 1 give\n"
          "it --bind-to none, or --map-by slot:PE=N.\n"
          "exit status: 0 every case ran, 1 a case failed (recorded with its message, the\n"
          "             others complete) or the work failed, 2 bad usage, scenario or case\n",
          f);
}

/* What the row callback needs: the table, the journal, the progress. */
typedef struct {
    mlpv__sweep_table *t;
    mlpv__sweep_journal *j;
    mlpv_error err;
    mlpv_status fail;
    int quiet, tty;
    long todo, done;
    double t0, last;
} sweep_ctx;

static void show_progress(sweep_ctx *c, int final)
{
    double now = mlpv__now(), el = now - c->t0;
    if (c->quiet || (!final && now - c->last < (c->tty ? 0.1 : 10.0))) return;
    if (!c->tty && (final || el < 10.0)) return; /* a log gets a line every 10 s, no more */
    c->last = now;
    double rate = el > 0 ? c->done / el : 0, left = rate > 0 ? (c->todo - c->done) / rate : 0;
    if (c->tty) {
        char bar[31];
        int n = c->todo ? (int)(30.0 * c->done / c->todo) : 30;
        for (int i = 0; i < 30; i++) bar[i] = i < n ? '#' : '.';
        bar[30] = '\0';
        fprintf(stderr, "\rsweep [%s] %ld/%ld cases, %.1f/s, %.0f s left\033[K", bar, c->done,
                c->todo, rate, left);
        if (final) fputs("\r\033[K", stderr);
    } else {
        fprintf(stderr, "sweep: %ld/%ld cases, %.1f/s, %.0f s elapsed, %.0f s left\n", c->done,
                c->todo, rate, el, left);
    }
    fflush(stderr);
}

static int on_row(void *ctx, const mlpv_sweep_row *row)
{
    sweep_ctx *c = ctx;
    const char *line = NULL;
    mlpv_status s = mlpv__sweep_table_add(c->t, row, &line, &c->err);
    if (!s) s = mlpv__sweep_journal_append(c->j, line, row->queued == 0, &c->err);
    if (s) {
        c->fail = s;
        return 1;
    }
    c->done++;
    show_progress(c, 0);
    return 0;
}

/* The MPI job this process is a rank of; size 0: not under mpirun (or built without MPI). */
typedef struct {
    int rank, size;
    int no_plots; /* --no-plots */
} sweep_job;

/* Started by an MPI launcher (mpirun, or srun with PMI/PMIx)? */
static int under_launcher(void)
{
    return getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMI_SIZE") || getenv("PMIX_RANK");
}

/* The cores, shared by the job's ranks on this machine. */
static long default_threads(const sweep_job *job)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    const char *local = job->size ? getenv("OMPI_COMM_WORLD_LOCAL_SIZE") : NULL;
    long ranks = local ? strtol(local, NULL, 10) : job->size;
    if (job->size && ranks >= 1) n /= ranks;
    return n < 1 ? 1 : n > 256 ? 256 : n;
}

#ifdef MLPV_HAVE_MPI
/* MPI_Wait without Open MPI's busy loop: a rank waiting for rank 0 (its files, its plots)
 * leaves the core to the ranks still computing. */
static void wait_sleeping(MPI_Request *req)
{
    int flag = 0;
    struct timespec t = {0, 1000000L};
    while (MPI_Test(req, &flag, MPI_STATUS_IGNORE), !flag) nanosleep(&t, NULL);
}
#endif

/* Every rank goes on only if all can: the worst exit status of the ranks (a job's ranks
 * must reach the same collective calls). Rank 0 says why when it was another rank. */
static int agree(const sweep_job *job, int rc, const char *what)
{
#ifdef MLPV_HAVE_MPI
    if (job->size) {
        int all = rc;
        MPI_Request req;
        MPI_Iallreduce(&rc, &all, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD, &req);
        wait_sleeping(&req);
        if (all != rc && job->rank == 0 && what)
            cli_error("sweep: another rank of the MPI job could not %s", what);
        return all;
    }
#endif
    (void)what;
    return rc;
}

/* The first failed case and its message, for the summary line. */
static long first_failure(const mlpv__sweep_table *t, char *msg, size_t size)
{
    for (long k = 0; k < t->ncases; k++)
        if (t->have[k] && !t->ok[k]) {
            mlpv__sweep_table_message(t, k, msg, size);
            return k;
        }
    return -1;
}

/* Every file a sweep may write (the journal and cases/ are not results: they live in DIR
 * while it runs): those this run does not write (the plots without plots, rail.* without
 * a rail section, sweep.png with one) are removed from DIR. */
static const char *const SWEEP_FILES[] = {
    "sweep.csv",         "sweep.json",       "sweep.png",         "sweep.gp",
    "sweep.dat",         "sweep_map.png",    "sweep_map.gp",      "sweep_map.dat",
    "rail.csv",          "rail.json",        "rail.png",          "rail.gp",
    "rail.dat",          "rail_envelope.png", "rail_envelope.gp", "rail_envelope.dat",
    NULL};

/* The rail check's verdict (docs/rail.md), from its summary. */
static void print_rail(const char *dir, const mlpv__sweep_table *t, const mlpv__rail_summary *r,
                       int plotted)
{
    mlpv__rail_limit lim[3];
    int n = mlpv__rail_limits(r, lim), all = t->nok == t->ncases;
    for (int i = 0; i < n; i++) {
        int pass = lim[i].at >= 0 && lim[i].value <= lim[i].limit && all;
        printf("  %s: %s %.4g %s against %.4g", lim[i].quantity, pass ? "passes," : "FAILS,",
               lim[i].value, lim[i].unit, lim[i].limit);
        if (lim[i].at >= 0)
            printf(" (%s at %.4g km/h, %.0f %% of the limit)",
                   r->rail->trains[r->train[lim[i].at]].name, r->speed_kmh[lim[i].at],
                   100 * lim[i].value / lim[i].limit);
        printf("\n");
    }
    if (!all) printf("  the check is incomplete: %ld case%s failed\n", t->nfailed,
                     t->nfailed == 1 ? "" : "s");
    printf("  wrote %s/rail.csv, rail.json%s\n", dir,
           plotted ? ", rail.png, rail_envelope.png (and their .gp scripts)" : "");
}

/* Write the study's files (and a rail check's) into a stage, move them into dir (then
 * *written = 1), print. */
static int finish(const mlpv_sweep *sw, const char *dir, mlpv__sweep_table *t,
                  const mlpv__sweep_run_info *info, int quiet, int plots, int *written)
{
    mlpv_error err;
    mlpv_error_clear(&err);
    const mlpv_scenario *sc = mlpv_sweep_scenario(sw);
    int rail = sc->rail.present;
    int plotted = plots && cli_gnuplot(), map = !rail && mlpv__sweep_plot_has_map(sw);
    mlpv__rail_summary r;
    memset(&r, 0, sizeof r);
    if (rail && mlpv__rail_summary_init(&r, t, &err)) {
        cli_report_error(NULL, &err);
        return CLI_FAILED;
    }
    mlpv__stage st;
    int rc = cli_stage_open(&st, dir);
    const char *w = st.path; /* every file goes there first, then into dir together */
    /* a rail check draws its own plots: against speed per train, the envelope */
    if (!rc && (mlpv__sweep_write_csv(w, t, &err) || mlpv__sweep_write_json(w, t, info, &err) ||
                (plots && !rail && mlpv__sweep_plot(w, t, plotted, &err)) ||
                (rail && (mlpv__rail_write_csv(w, &r, &err) || mlpv__rail_write_json(w, &r, info, &err) ||
                          (plots && mlpv__rail_plot(w, &r, plotted, &err))))))
        rc = cli_stage_fail(&st, &err);
    if (!rc) rc = cli_stage_commit(&st, SWEEP_FILES);
    *written = !rc;
    if (!rc && !quiet) {
        printf("%s: %ld case%s (%ld ok, %ld failed) in %.2f s on ", sc->name, t->ncases,
               t->ncases == 1 ? "" : "s", t->nok, t->nfailed, info->seconds);
        if (info->ranks > 1) printf("%d ranks x ", info->ranks);
        printf("%d thread%s", info->threads, info->threads == 1 ? "" : "s");
        if (info->resumed) printf(", %ld read back from the journal", info->resumed);
        printf("\n  wrote %s/sweep.csv, sweep.json%s\n", dir,
               !plotted || rail ? ""
               : map            ? ", sweep.png, sweep_map.png (and their .gp scripts)"
                                : ", sweep.png (and its .gp script)");
        if (plots && !plotted)
            printf("  note: gnuplot not found, plots not drawn; run gnuplot on %s/%s once it is "
                   "installed\n",
                   dir, rail ? "rail.gp and rail_envelope.gp" : map ? "sweep.gp and sweep_map.gp" : "sweep.gp");
        if (rail) print_rail(dir, t, &r, plotted);
    }
    if (rail) mlpv__rail_summary_clear(&r);
    if (rc) return rc;
    if (t->nfailed) {
        char m[1024];
        long k = first_failure(t, m, sizeof m);
        cli_error("%s: %ld of %ld cases failed (recorded in sweep.csv); the first, case %ld: %s",
                  sc->name, t->nfailed, t->ncases, k, m);
        return CLI_FAILED;
    }
    return CLI_OK;
}

/* Check every case, run the sweep (across the job's ranks if under mpirun) and, on rank
 * 0, write the files. */
static int run_sweep(const mlpv_sweep *sw, const char *dir, int threads, int resume, int quiet,
                     const sweep_job *job)
{
    mlpv_error err;
    mlpv_error_clear(&err);
    const mlpv_scenario *sc = mlpv_sweep_scenario(sw);
    mlpv__sweep_table t;
    mlpv__sweep_journal j = {.fd = -1};
    int rc = CLI_FAILED, root = job->rank == 0;
    double t0 = mlpv__now();
    memset(&t, 0, sizeof t);
    /* every rank checks (the same cases: no message to pass), rank 0 reports */
    rc = CLI_OK;
    if (mlpv_sweep_check(sw, threads, &err)) {
        cli_report_error(sc->path[0] ? sc->path : sc->name, &err);
        rc = err.status == MLPV_ENOMEM ? CLI_FAILED : CLI_USAGE;
    }
    if ((rc = agree(job, rc, "check the cases"))) return rc;
    /* rank 0 alone keeps the table and the journal */
    long recovered = 0;
    rc = CLI_OK;
    if (root && mlpv__sweep_table_init(&t, sw, &err)) {
        cli_report_error(NULL, &err);
        rc = CLI_FAILED;
    } else if (root && mlpv__sweep_journal_open(&j, dir, sw, resume, &t, &recovered, &err)) {
        cli_report_error(NULL, &err);
        rc = err.status == MLPV_EINVAL ? CLI_USAGE : CLI_FAILED;
    }
    char keep[1100];
    const char *keep_dir = NULL;
    if (!rc && sc->sweep.keep_cases) {
        snprintf(keep, sizeof keep, "%s/cases", dir);
        if (root && mlpv_report_mkdir(keep, &err)) {
            cli_report_error(NULL, &err);
            rc = CLI_FAILED;
        }
        keep_dir = keep;
    }
    if ((rc = agree(job, rc, NULL))) goto done;
    rc = CLI_FAILED;
    sweep_ctx c = {.t = &t, .j = &j, .quiet = quiet || !root, .tty = isatty(STDERR_FILENO),
                   .todo = t.ncases - t.nhave, .t0 = mlpv__now()};
    c.last = c.t0;
    if (!c.quiet && recovered)
        fprintf(stderr, "sweep: %ld of %ld cases read back from %s\n", recovered, t.ncases, j.path);
    mlpv_sweep_run_opts o = {.threads = threads, .skip = root ? t.have : NULL,
                             .row = root ? on_row : NULL, .row_ctx = &c, .keep_dir = keep_dir};
    mlpv_status s;
#ifdef MLPV_HAVE_MPI
    if (job->size) s = mlpv_sweep_run_mpi(sw, &o, &err);
    else
#endif
        s = mlpv_sweep_run(sw, &o, &err);
    if (!root) { /* rank 0 reports; every rank got its status */
        rc = s ? CLI_FAILED : CLI_OK;
        goto done;
    }
    show_progress(&c, 1);
    if (s || c.fail) {
        cli_report_error(NULL, c.fail ? &c.err : &err);
        cli_error("the sweep stopped with %ld of %ld cases recorded in %s; mlpv sweep --resume "
                  "finishes it",
                  t.nhave, t.ncases, j.path);
        goto done;
    }
    mlpv__sweep_run_info info = {.seconds = mlpv__now() - t0, .threads = threads,
                                 .ranks = job->size ? job->size : 1, .resumed = recovered};
    int written = 0;
    rc = finish(sw, dir, &t, &info, quiet, sc->plots && !job->no_plots, &written);
    if (written) mlpv__sweep_journal_remove(&j); /* all in the files (failed cases too) */
done:
    mlpv__sweep_journal_close(&j);
    mlpv__sweep_table_clear(&t);
    return rc;
}

int cli_run_sweep(const mlpv_sweep *sw, const char *dir, int threads, int resume, int quiet)
{
    sweep_job local = {0, 0, 0};
    return run_sweep(sw, dir, threads, resume, quiet, &local);
}

/* The sweep of the scenario file (or "-": standard input). Under mpirun rank 0 reads the
 * text and every rank parses it (standard input reaches rank 0 only). */
static mlpv_status load_sweep(const cli_args *a, const sweep_job *job, mlpv_sweep **sw,
                              mlpv_error *err)
{
    const char *file = a->pos[0];
    int is_stdin = !strcmp(file, "-");
    char *text = NULL;
    size_t len = 0;
    mlpv_status s = MLPV_OK;
    if (job->rank == 0)
        s = is_stdin ? mlpv__input_read_stream(stdin, "-", "scenario", &text, &len, err)
                     : mlpv__input_read(file, "scenario", &text, &len, err);
#ifdef MLPV_HAVE_MPI
    if (job->size) {
        long head[2] = {s, (long)len};
        MPI_Bcast(head, 2, MPI_LONG, 0, MPI_COMM_WORLD);
        if (head[0]) {
            if (job->rank) s = MLPV_FAIL(err, (mlpv_status)head[0], "rank 0 could not read %s", file);
            goto done;
        }
        len = (size_t)head[1];
        if (job->rank && !(text = malloc(len + 1))) /* no way to take part: end the job */
            MPI_Abort(MPI_COMM_WORLD, CLI_FAILED);
        MPI_Bcast(text, (int)len + 1, MPI_CHAR, 0, MPI_COMM_WORLD);
        text[len] = '\0';
    }
#endif
    if (!s) s = mlpv_sweep_create(text, is_stdin ? "<stdin>" : file, a->sets, a->nsets, sw, err);
#ifdef MLPV_HAVE_MPI
done:
#endif
    free(text);
    return s;
}

static int sweep_main(int argc, char **argv, const sweep_job *job)
{
    const char *threads_s = NULL, *resume_s = NULL, *no_plots = NULL;
    cli_extra_flag extra[] = {{"--threads", 1, &threads_s},
                              {"--resume", 0, &resume_s},
                              {"--no-plots", 0, &no_plots}};
    cli_args a;
    int rc = cli_parse("sweep", argc, argv, extra, 3, &a);
    if (rc) return rc;
    if (a.help) {
        if (job->rank == 0) usage(stdout);
        return CLI_OK;
    }
    if (a.npos != 1) {
        cli_error("sweep: %s (see mlpv sweep --help)",
                  a.npos ? "expected one scenario file" : "missing the SCENARIO file");
        return CLI_USAGE;
    }
    int threads = (int)default_threads(job);
    if (threads_s && (rc = cli_threads_flag("sweep", threads_s, &threads))) return rc;
    mlpv_error err;
    mlpv_error_clear(&err);
    mlpv_sweep *sw = NULL;
    mlpv_status s = load_sweep(&a, job, &sw, &err);
    rc = CLI_OK;
    if (s) {
        cli_report_error(a.pos[0], &err);
        rc = cli_load_status(s);
    }
    if ((rc = agree(job, rc, "read the scenario (every rank reads the files it names)")))
        goto done;
    char dir[1024];
    if (a.outdir) snprintf(dir, sizeof dir, "%s", a.outdir);
    else cli_default_outdir(dir, sizeof dir, mlpv_sweep_scenario(sw)->name);
    if (job->rank == 0) rc = cli_prepare_outdir(dir, sizeof dir);
    if ((rc = agree(job, rc, NULL)) == CLI_OK)
        rc = run_sweep(sw, dir, threads, resume_s != NULL, a.quiet,
                       &(sweep_job){job->rank, job->size, no_plots != NULL});
done:
    mlpv_sweep_free(sw);
    return rc;
}

int cli_sweep(int argc, char **argv)
{
    sweep_job job = {0, 0, 0};
    if (!under_launcher()) return sweep_main(argc, argv, &job);
#ifdef MLPV_HAVE_MPI
    const char *why = mlpv__mpi_load();
    if (why) {
        cli_error("sweep: started by an MPI launcher, but %s: install it, or run mlpv sweep "
                  "without mpirun", why);
        return CLI_USAGE;
    }
    int provided = 0;
    MPI_Init_thread(NULL, NULL, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &job.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &job.size);
    if (job.rank) cli_set_silent(1);
    int rc = sweep_main(argc, argv, &job);
    MPI_Request req;
    MPI_Ibcast(&rc, 1, MPI_INT, 0, MPI_COMM_WORLD, &req); /* every rank exits as rank 0 */
    wait_sleeping(&req);
    fflush(stdout);
    MPI_Finalize();
    return rc;
#else
    const char *n = getenv("OMPI_COMM_WORLD_SIZE");
    if (!n) n = getenv("PMI_SIZE");
    if (n && !strcmp(n, "1")) return sweep_main(argc, argv, &job);
    const char *r = getenv("OMPI_COMM_WORLD_RANK");
    if (!r) r = getenv("PMI_RANK");
    if (!r || !strcmp(r, "0"))
        cli_error("sweep: started by mpirun, but this mlpv was built without MPI (every rank "
                  "would run the whole sweep): rebuild with libopenmpi-dev installed, or run "
                  "mlpv sweep without mpirun");
    return CLI_USAGE;
#endif
}
