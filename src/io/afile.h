/* Private: atomic result files for the writers of every layer (src/io, lpv/io, synth/io).
 * Every file is written to DIR/.NAME.tmp.XXXXXX and renamed onto DIR/NAME only once it is
 * complete (mlpv/report.h). */
#ifndef MLPV_AFILE_H
#define MLPV_AFILE_H

#include "mlpv/status.h"

#include <stddef.h>
#include <stdio.h>

/* A file being written atomically. */
typedef struct {
    FILE *f;          /* write through this */
    char tmp[1200];   /* DIR/.NAME.tmp.XXXXXX */
    char final[1200]; /* DIR/NAME */
    int slot;         /* in the registry of temporary files (tmpfiles.c), or -1 */
} mlpv__afile;

/* The registry of temporary files that mlpv_report_remove_temporaries removes: register
 * a path right after creating it (returns a slot, -1 when full), release it once it is
 * renamed or removed. */
int mlpv__tmp_register(const char *path);
void mlpv__tmp_release(int slot);
/* The staging folder of a run (stage.h): begin registers it (0, or -1 when one is
 * registered already), note records a file renamed into it (paths elsewhere are ignored;
 * mlpv__afile_commit and the gnuplot runner call it), end forgets both. A signal removes
 * the noted files and the folder. */
int mlpv__tmp_stage_begin(const char *path);
int mlpv__tmp_stage_is(const char *path); /* 1 if path is the registered staging folder */
void mlpv__tmp_stage_note(const char *path);
void mlpv__tmp_stage_end(void);
/* A gnuplot child that a signal kills (and reaps) before the files are removed: register
 * its pid (returns a slot, -1 when full), release it once reaped. */
int mlpv__tmp_child_register(int pid);
void mlpv__tmp_child_release(int slot);

/* Open DIR/.NAME.tmp.XXXXXX for writing (name: a plain file name, no '/'). */
mlpv_status mlpv__afile_open(mlpv__afile *a, const char *dir, const char *name, mlpv_error *err);
/* Flush, check every write succeeded, close and rename onto DIR/NAME. On failure the
 * temporary file is removed and DIR/NAME is left as it was. */
mlpv_status mlpv__afile_commit(mlpv__afile *a, mlpv_error *err);
/* Give up: close and remove the temporary file (safe on an unopened or committed file). */
void mlpv__afile_abort(mlpv__afile *a);

/* "w@10" style label of a point: X printed with %g. */
void mlpv__report_point_label(char *buf, size_t size, const char *prefix, double x);

#endif
