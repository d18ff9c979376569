/* Private: the one reader of the scenario's CSV tables (modes table, complex modes, road
 * table). It opens the file as an input (input_file.h: bounded, no devices), skips blank
 * lines and '#' comments, and splits each row at its commas into trimmed fields with their
 * 1-based columns, so every table reports errors as FILE:LINE:COLUMN the same way. */
#ifndef MLPV_CSV_TABLE_H
#define MLPV_CSV_TABLE_H

#include "mlpv/status.h"

#include <stddef.h>
#include <stdio.h>

typedef struct {
    const char *path;
    FILE *f;
    char *line;
    size_t cap, total;
    int lineno;   /* of the current row */
    int nf;       /* fields of the current row */
    char **field; /* nf trimmed texts, inside line */
    int *col;     /* nf 1-based columns where they start */
    int endcol;   /* the column just past the row's text */
    int fcap;
} mlpv__csv;

/* Open path ("what" names it in errors: "road table"). */
mlpv_status mlpv__csv_open(mlpv__csv *r, const char *path, const char *what, mlpv_error *err);
/* The next row: 1 with its fields in r, 0 at the end of the file, or a negative status
 * with err set (too large, a NUL byte, a read error, out of memory). */
int mlpv__csv_next(mlpv__csv *r, mlpv_error *err);
/* 1 if the whole of s is one number (into *v). */
int mlpv__csv_number(const char *s, double *v);
void mlpv__csv_close(mlpv__csv *r);

#endif
