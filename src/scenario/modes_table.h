/* Reading a modes table (x,phi1..phiN CSV) for mlpv_continuum_modes_table: private to the
 * library (the scenario layer reads the file, the constructor checks the physics). */
#ifndef MLPV_MODES_TABLE_H
#define MLPV_MODES_TABLE_H

#include "mlpv/status.h"

typedef struct {
    int n, N;    /* rows, mode columns */
    double *x;   /* n */
    double *phi; /* n x N, column-major */
} mlpv_modes_csv;

/* CSV: '#' comment lines and blank lines skipped; the first other line is the header (its
 * field count fixes N = fields - 1 >= 1, names are free); then rows of N + 1 numbers.
 * Checked here, each error as "FILE:LINE:COL: ..." (MLPV_EINVAL; MLPV_EIO when the file
 * cannot be read): a missing or extra column, a field that is not a number or not
 * finite, x not strictly increasing, the first x not 0, fewer than 4 rows. */
mlpv_status mlpv__modes_table_read_csv(const char *path, mlpv_modes_csv *out, mlpv_error *err);
void mlpv__modes_csv_clear(mlpv_modes_csv *t);

#endif
