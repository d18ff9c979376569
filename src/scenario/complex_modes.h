/* Reading a complex-modes file (eigenvalues, then x and the right and left eigenfunctions)
 * for mlpv_continuum_complex_modes: private to the library (the scenario layer reads the
 * file, the constructor checks the physics). The format is in docs/guide.md (Bridge). */
#ifndef MLPV_COMPLEX_MODES_H
#define MLPV_COMPLEX_MODES_H

#include "mlpv/status.h"

typedef struct {
    int n, N;                /* rows of the function table, modes (eigenvalue rows) */
    double *lre, *lim;       /* N each: lambda_n */
    double *x;               /* n */
    double *phi_re, *phi_im; /* n x N each, column-major: phi_n */
    double *psi_re, *psi_im; /* n x N each, column-major: psi_n */
} mlpv_complex_modes_csv;

/* One CSV with two tables, '#' comment lines and blank lines skipped anywhere:
 *     mode,lambda_re,lambda_im                      then one row per mode: k, Re, Im
 *     x,phi1_re,phi1_im,..,phiN_re,phiN_im,psi1_re,psi1_im,..,psiN_re,psiN_im   then rows
 * The header names must be exactly these. Checked here, each error as "FILE:LINE:COL: ..."
 * (MLPV_EINVAL; MLPV_EIO when the file cannot be read): a wrong header name or column
 * count, a missing or extra column, a field that is not a number or not finite, modes not
 * numbered 1, 2, ... in order, lambda_re >= 0, lambda_im <= 0, x not strictly increasing,
 * the first x not 0, fewer than 4 rows. */
mlpv_status mlpv__complex_modes_read_csv(const char *path, mlpv_complex_modes_csv *out,
                                        mlpv_error *err);
void mlpv__complex_modes_csv_clear(mlpv_complex_modes_csv *t);

#endif
