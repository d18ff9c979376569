/* Private: a sweep's results in memory (sweep_table.c), its journal (sweep_journal.c), and
 * its files sweep.csv, sweep.json (sweep_report.c) and plots (sweep_plot.c). The journal
 * lines and the rows of sweep.csv are the same text, so a resumed or distributed sweep
 * writes the same bytes as one that ran here at once. */
#ifndef MLPV_SWEEP_IO_H
#define MLPV_SWEEP_IO_H

#include "mlpv/sweep.h"

#include <stddef.h>

/* Every case's row, once recorded. */
typedef struct {
    const mlpv_sweep *sw;
    long ncases;
    int nvalues, nmetrics;
    unsigned char *have; /* ncases: recorded */
    unsigned char *ok;   /* ncases: computed (else failed) */
    char **line;         /* ncases: the row of sweep.csv, no newline */
    double *value;       /* ncases x nvalues (NAN: not a number) */
    double *metric;      /* ncases x nmetrics (NAN: failed or not computed) */
    long nhave, nok, nfailed;
} mlpv__sweep_table;

mlpv_status mlpv__sweep_table_init(mlpv__sweep_table *t, const mlpv_sweep *sw, mlpv_error *err);
void mlpv__sweep_table_clear(mlpv__sweep_table *t);
/* The header row of sweep.csv (no newline) into a malloc'd string. */
char *mlpv__sweep_header(const mlpv_sweep *sw);
/* Record a finished case; *line (may be NULL) gets its row. A case recorded already is
 * left as it was. */
mlpv_status mlpv__sweep_table_add(mlpv__sweep_table *t, const mlpv_sweep_row *row,
                                  const char **line, mlpv_error *err);
/* Record a row read back from a journal: 1 if taken, 0 if it is not a well-formed row of
 * this sweep (a torn last line), negative on no memory. */
int mlpv__sweep_table_add_line(mlpv__sweep_table *t, const char *line);

/* Case k's message ("" for an ok or unrecorded case), from its row. */
void mlpv__sweep_table_message(const mlpv__sweep_table *t, long k, char *buf, size_t size);

/* The journal DIR/sweep.journal: a fingerprint of the sweep (text, overrides, version),
 * the header, then one row per finished case in the order they finished, each synced to
 * disk before the next is counted as recorded. */
typedef struct {
    int fd;
    char path[1200];
    unsigned long long fingerprint;
} mlpv__sweep_journal;

/* Open the journal. resume = 0: a new one (an existing journal of this or another sweep
 * is an MLPV_EINVAL error naming it, so no recorded case is lost by a rerun); resume = 1:
 * read the rows it holds into t (a torn last line is dropped) and append after them; no
 * journal: a new one. *recovered: the rows read. */
mlpv_status mlpv__sweep_journal_open(mlpv__sweep_journal *j, const char *dir, const mlpv_sweep *sw,
                                     int resume, mlpv__sweep_table *t, long *recovered,
                                     mlpv_error *err);
/* Append one row; sync (fdatasync) when asked. */
mlpv_status mlpv__sweep_journal_append(mlpv__sweep_journal *j, const char *line, int sync,
                                       mlpv_error *err);
void mlpv__sweep_journal_close(mlpv__sweep_journal *j);
/* Close and delete it: the final files hold everything. */
void mlpv__sweep_journal_remove(mlpv__sweep_journal *j);

/* What sweep.json says of the run besides the rows. */
typedef struct {
    double seconds;
    int threads, ranks;
    long resumed; /* cases read back from the journal */
} mlpv__sweep_run_info;

/* DIR/sweep.csv and DIR/sweep.json, atomically, from a complete table. */
mlpv_status mlpv__sweep_write_csv(const char *dir, const mlpv__sweep_table *t, mlpv_error *err);
mlpv_status mlpv__sweep_write_json(const char *dir, const mlpv__sweep_table *t,
                                   const mlpv__sweep_run_info *info, mlpv_error *err);
/* DIR/sweep.png (the key metrics against the first axis, a curve per value of the second;
 * histograms with no axis) and with two numeric axes in product DIR/sweep_map.png, with
 * their .gp scripts and the numbers they read (sweep.dat, sweep_map.dat); run = 0 writes
 * the scripts and data only. (The command writes into a staging folder, which removes an
 * earlier run's files that this one did not write: src/io/stage.h.) */
mlpv_status mlpv__sweep_plot(const char *dir, const mlpv__sweep_table *t, int run,
                             mlpv_error *err);

/* 1 if mlpv__sweep_plot draws a map for this sweep. */
int mlpv__sweep_plot_has_map(const mlpv_sweep *sw);

#endif
