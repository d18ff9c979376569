/* The mlpv command: shared pieces of the subcommands. Only src/cli/ prints. */
#ifndef MLPV_CLI_H
#define MLPV_CLI_H

#include "mlpv/report.h"
#include "mlpv/scenario.h"
#include "mlpv/sim.h"

#include "stage.h"

#include <stddef.h>

/* Exit statuses (SPEC "Command line"). */
enum { CLI_OK = 0, CLI_FAILED = 1, CLI_USAGE = 2 };

#define CLI_MAX_SETS 64

/* The flags every command shares. */
typedef struct {
    const char *outdir; /* -o DIR (NULL: the command's default) */
    int quiet;          /* -q */
    int large;          /* --large: run work above CLI_SIZE_LIMIT */
    int help;           /* --help */
    int nsets;
    const char *sets[CLI_MAX_SETS]; /* --set PATH=VALUE, in order */
    int npos;
    const char *pos[8]; /* positional arguments */
} cli_args;

/* A command-specific flag without a value (e.g. --print-scenario takes one: has_value). */
typedef struct {
    const char *name; /* "--lpv" */
    int has_value;
    const char **value; /* where the value goes (or "1" for a switch) */
} cli_extra_flag;

/* Parse argv[1..] of a command (argv[0] is its name). Prints the reason and returns
 * CLI_USAGE on a bad flag; extra (n entries, may be NULL) are the command's own flags. */
int cli_parse(const char *cmd, int argc, char **argv, const cli_extra_flag *extra, int nextra,
              cli_args *a);

/* "mlpv: " + message on stderr. */
void cli_error(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;
/* on = 1: cli_error (and so cli_report_error) print nothing from now on: a rank of an
 * MPI job but rank 0. */
void cli_set_silent(int on);
/* A library error, prefixed with the scenario file when there is one:
 * "mlpv: examples/x.json: vehicles[0].mass: must be > 0 (got -3), line 14". */
void cli_report_error(const char *file, const mlpv_error *e);
/* Exit status for a failed scenario load: 2 for a bad scenario or file, 1 otherwise. */
int cli_load_status(mlpv_status s);

/* A run's files are written into a staging folder and moved into DIR together
 * (src/io/stage.h): open (DIR created if missing) prints why not and returns CLI_FAILED; fail reports err (naming
 * DIR, not the staging folder), removes the staging folder and returns CLI_FAILED; commit
 * moves the files in, removes the names of files (the command's family, NULL-terminated)
 * that the run did not write, and returns CLI_OK, or reports and returns CLI_FAILED. */
int cli_stage_open(mlpv__stage *st, const char *dir);
int cli_stage_fail(mlpv__stage *st, mlpv_error *err);
int cli_stage_commit(mlpv__stage *st, const char *const *files);
/* Give up after a part of the run failed (its error already reported): DIR as it was, and
 * the user told so, since "wrote" lines may have been printed. */
void cli_stage_abandon(mlpv__stage *st);

/* Is gnuplot there? Asked once per process. */
int cli_gnuplot(void);

/* Default output folder: out/<name>, the name made safe as a folder name. */
void cli_default_outdir(char *buf, size_t size, const char *name);

/* Before any work: DIR's name fits every path written below it, DIR exists or can be
 * created, and a file can be written in it. Prints why not and returns CLI_USAGE. */
int cli_prepare_outdir(const char *dir, size_t size);

/* The commands' common start: load a->pos[0] with a's --set overrides (reporting errors)
 * and choose the output folder (-o, else out/<name>) into dir, checked and created by
 * cli_prepare_outdir. Returns an exit status. */
int cli_open_scenario(const cli_args *a, mlpv_scenario **sc, char *dir, size_t size);
/* Parse --threads VALUE (1..256) for cmd into *threads; CLI_USAGE with a message if bad. */
int cli_threads_flag(const char *cmd, const char *value, int *threads);

/* Progress on stderr, only when it is a terminal, not quiet, and the work has taken more
 * than a second: a line "label: 42%" (or the elapsed time when the fraction is unknown,
 * frac < 0), refreshed by a helper thread while the caller works. */
typedef struct cli_progress cli_progress;
cli_progress *cli_progress_start(const char *label, int quiet);
void cli_progress_set(cli_progress *p, double frac, const char *label);
void cli_progress_done(cli_progress *p); /* clears the line; NULL accepted */

/* Simulate a loaded scenario and write simulate.csv, simulate.json and the plots into
 * dir (created if missing), the summary and simulate.csv on `threads` threads (<= 0: the
 * default, 2). On success *sum (may be NULL) receives the summary, which the caller
 * frees. Prints a short report unless quiet. Returns an exit status. */
int cli_run_simulate(const mlpv_scenario *sc, const char *dir, int quiet, int threads,
                     const char *label, mlpv_sim_summary *sum);

/* Work above CLI_SIZE_LIMIT bytes of memory or of result files (estimated from the rows,
 * points and states) is refused with "needs N GB" and CLI_USAGE, unless large. */
#define CLI_SIZE_LIMIT 4e9
int cli_check_simulate_size(const mlpv_scenario *sc, int large);
int cli_check_analyze_size(const mlpv_scenario *sc, int large);

/* SIGINT/SIGTERM/SIGHUP: remove the run's temporary files, then end by the signal. */
void cli_cleanup_on_signals(void);

int cli_simulate(int argc, char **argv);
int cli_demo(int argc, char **argv);

#endif
