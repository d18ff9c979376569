/* Private: a run's result files written together, for the commands (docs/guide.md,
 * "Output files").
 *
 * A command opens a stage in its output folder DIR (DIR/.mlpv-run.XXXXXX, on DIR's
 * filesystem so that rename(2) moves files without copying), writes every file of the
 * run with st.path as the folder (any writer of any layer: mlpv_report_*, mlpv_plot_*,
 * mlpv_tune_write_*, ...; gnuplot runs inside st.path, so the scripts name their data by
 * plain names and still work from DIR afterwards), then commits:
 *
 *     mlpv__stage st;
 *     if (mlpv__stage_open(&st, dir, err)) ...;        // nothing in DIR changes
 *     if (write_a(st.path, ..., err) || write_b(st.path, ..., err)) {
 *         mlpv__stage_name_dir(&st, err);              // the message names DIR
 *         mlpv__stage_abort(&st);                      // DIR as it was
 *     }
 *     else if (mlpv__stage_commit(&st, FILES, err))    // on failure: aborted, DIR as it was
 *     printf("wrote %s/a.csv\n", st.dir);              // never st.path
 *
 * Commit waits for the plots still being drawn into the stage (a failed plot fails the
 * commit), moves every file into DIR, then removes from DIR the names of FILES (the
 * command's whole family of result files, NULL-terminated) that this run did not write,
 * then the staging folder. A failure while moving puts back what was moved (each replaced
 * file is kept as a hard link, or moved aside, until the end). SIGINT, SIGTERM and SIGHUP
 * are held back during the move; before it they remove the staging folder
 * (mlpv_report_remove_temporaries). One stage at a time per process.
 *
 * For tests only: MLPV_TEST_STAGE_FAIL=N makes the commit fail as if moving its N-th file
 * had failed (files in name order), to show that the ones already moved are put back. */
#ifndef MLPV_STAGE_H
#define MLPV_STAGE_H

#include "mlpv/status.h"

typedef struct {
    char dir[1024];  /* DIR: the name to print and to put in messages */
    char path[1100]; /* DIR/.mlpv-run.XXXXXX: the folder the writers write into */
    int open;
} mlpv__stage;

/* Create the staging folder in dir (an existing folder, checked writable). */
mlpv_status mlpv__stage_open(mlpv__stage *st, const char *dir, mlpv_error *err);
/* Move the run's files into DIR together (see above); on failure the stage is aborted. */
mlpv_status mlpv__stage_commit(mlpv__stage *st, const char *const *files, mlpv_error *err);
/* Give up: stop the plots, remove the staging folder and everything in it (DIR as it
 * was). Safe on an unopened or committed stage. */
void mlpv__stage_abort(mlpv__stage *st);
/* Rewrite err's message so that it names DIR where it named the staging folder. */
void mlpv__stage_name_dir(const mlpv__stage *st, mlpv_error *err);

#endif
