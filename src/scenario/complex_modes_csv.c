/* The complex-modes CSV reader (complex_modes.h): the eigenvalue table, then the
 * tabulated right and left eigenfunctions, with file:line:column errors. The continuum
 * itself (src/bridge/continuum_complex_modes.c) takes arrays. */
#include "complex_modes.h"
#include "csv_table.h"

#include "mlpv/continuum.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_MODES MLPV_COMPLEX_MODES_MAX

void mlpv__complex_modes_csv_clear(mlpv_complex_modes_csv *t)
{
    if (!t) return;
    free(t->lre), free(t->lim), free(t->x);
    free(t->phi_re), free(t->phi_im), free(t->psi_re), free(t->psi_im);
    memset(t, 0, sizeof *t);
}

/* Column k's name: the eigenvalue table (N = 0) or the function table of N modes. */
static void col_name(int N, int k, char *buf, size_t size)
{
    static const char *const EIG[3] = {"mode", "lambda_re", "lambda_im"};
    if (N == 0)
        snprintf(buf, size, "%s", k < 3 ? EIG[k] : "column");
    else if (k == 0)
        snprintf(buf, size, "x");
    else if (k <= 4 * N)
        snprintf(buf, size, "%s%d_%s", k <= 2 * N ? "phi" : "psi", ((k - 1) % (2 * N)) / 2 + 1,
                 (k - 1) % 2 ? "im" : "re");
    else
        snprintf(buf, size, "column");
}

/* A header: exactly the names col_name gives for ncol columns. */
/* A cell worth quoting back: a short word of letters, digits and '_' (a mistyped header
 * name), not a line of some other file. */
static int header_like(const char *t)
{
    size_t n = strlen(t);
    if (n == 0 || n > 24) return 0;
    for (; *t; t++)
        if (!((*t >= 'a' && *t <= 'z') || (*t >= 'A' && *t <= 'Z') || (*t >= '0' && *t <= '9') || *t == '_'))
            return 0;
    return 1;
}

static mlpv_status check_header(const char *path, int lineno, char *const *f, const int *col, int nf,
                                int endcol, int N, int ncol, mlpv_error *err)
{
    char want[32];
    const char *what = N ? "the eigenfunction header is x, phi1_re, phi1_im, .., phiN_re, "
                           "phiN_im, psi1_re, psi1_im, .., psiN_re, psiN_im"
                         : "the first header is mode, lambda_re, lambda_im";
    for (int k = 0; k < ncol && k < nf; k++) {
        col_name(N, k, want, sizeof want);
        if (strcmp(f[k], want) && header_like(f[k]))
            return MLPV_FAIL(err, MLPV_EINVAL,
                             "%s:%d:%d: column %d is '%s', expected '%s' (%s%s)", path, lineno,
                             col[k], k + 1, f[k], want, what,
                             N ? ", N the number of eigenvalue rows above" : "");
        if (strcmp(f[k], want)) /* not a header name: perhaps not a table at all, quote none of it */
            return MLPV_FAIL(err, MLPV_EINVAL, "%s:%d:%d: column %d is not '%s' (%s%s)", path,
                             lineno, col[k], k + 1, want, what,
                             N ? ", N the number of eigenvalue rows above" : "");
    }
    if (nf != ncol) {
        if (N)
            return MLPV_FAIL(err, MLPV_EINVAL,
                             "%s:%d:%d: the eigenfunction header has %d columns, expected %d (x, "
                             "then Re and Im of phi and of psi for each of the %d eigenvalues "
                             "above)",
                             path, lineno, nf > ncol ? col[ncol] : endcol, nf, ncol, N);
        return MLPV_FAIL(err, MLPV_EINVAL, "%s:%d:%d: %s (got %d columns)", path, lineno,
                         nf > ncol ? col[ncol] : endcol, what, nf);
    }
    return MLPV_OK;
}

/* A row of ncol finite numbers into row. */
static mlpv_status parse_row(const char *path, int lineno, char *const *f, const int *col, int nf,
                             int endcol, int N, int ncol, double *row, mlpv_error *err)
{
    char nm[32];
    if (nf > ncol)
        return MLPV_FAIL(err, MLPV_EINVAL, "%s:%d:%d: more than the %d columns of the header", path,
                         lineno, col[ncol], ncol);
    for (int k = 0; k < nf; k++) {
        col_name(N, k, nm, sizeof nm);
        if (!mlpv__csv_number(f[k], &row[k]))
            return MLPV_FAIL(err, MLPV_EINVAL, "%s:%d:%d: column %d (%s) is not a number", path,
                             lineno, col[k], k + 1, nm); /* unquoted: it may be no table */
        if (!isfinite(row[k]))
            return MLPV_FAIL(err, MLPV_EINVAL, "%s:%d:%d: column %d (%s) must be finite (got %g)",
                             path, lineno, col[k], k + 1, nm, row[k]);
    }
    if (nf < ncol) {
        col_name(N, nf, nm, sizeof nm);
        return MLPV_FAIL(err, MLPV_EINVAL, "%s:%d:%d: %d columns, the header has %d (%s missing)",
                         path, lineno, endcol, nf, ncol, nm);
    }
    return MLPV_OK;
}

mlpv_status mlpv__complex_modes_read_csv(const char *path, mlpv_complex_modes_csv *out,
                                        mlpv_error *err)
{
    if (!path || !out) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    memset(out, 0, sizeof *out);
    mlpv__csv r;
    mlpv_status st = mlpv__csv_open(&r, path, "complex modes table", err);
    if (st) return st;
    enum { EIG_HEADER, EIG_ROWS, FUN_ROWS } stage = EIG_HEADER;
    size_t n = 0, alloc = 0;
    int N = 0, ncol = 3, got;
    double *lre = NULL, *lim = NULL, *x = NULL, *rows = NULL, *row = NULL, eig[3];
    while ((got = mlpv__csv_next(&r, err)) > 0) {
        char **f = r.field;
        const int *col = r.col;
        int nf = r.nf, endcol = r.endcol, lineno = r.lineno;
        double v;
        int numeric = mlpv__csv_number(f[0], &v);
        if (stage == EIG_HEADER) {
            if (numeric) {
                st = MLPV_FAIL(err, MLPV_EINVAL,
                               "%s:%d:%d: expected the header mode,lambda_re,lambda_im before "
                               "the eigenvalues",
                               path, lineno, col[0]);
                goto done;
            }
            if ((st = check_header(path, lineno, f, col, nf, endcol, 0, 3, err))) goto done;
            stage = EIG_ROWS;
            continue;
        }
        if (stage == EIG_ROWS && numeric) { /* mode k: k, Re lambda, Im lambda */
            if ((st = parse_row(path, lineno, f, col, nf, endcol, 0, 3, eig, err))) goto done;
            if (eig[0] != N + 1) {
                st = MLPV_FAIL(err, MLPV_EINVAL,
                               "%s:%d:%d: mode must be %d (the eigenvalue rows number the modes "
                               "1, 2, ... in order), got %g",
                               path, lineno, col[0], N + 1, eig[0]);
                goto done;
            }
            if (!(eig[1] < 0)) {
                st = MLPV_FAIL(err, MLPV_EINVAL,
                               "%s:%d:%d: mode %d: lambda_re must be < 0 (got %g): every mode of "
                               "the free bridge must decay",
                               path, lineno, col[1], N + 1, eig[1]);
                goto done;
            }
            if (!(eig[2] > 0)) {
                st = MLPV_FAIL(err, MLPV_EINVAL,
                               "%s:%d:%d: mode %d: lambda_im must be > 0 (got %g): give each "
                               "complex-conjugate pair once, with Im > 0 (real eigenvalues are "
                               "not supported)",
                               path, lineno, col[2], N + 1, eig[2]);
                goto done;
            }
            if (N == MAX_MODES) {
                st = MLPV_FAIL(err, MLPV_EINVAL, "%s:%d:%d: at most %d modes", path, lineno, col[0],
                               MAX_MODES);
                goto done;
            }
            double *a = realloc(lre, sizeof *a * (size_t)(N + 1));
            if (a) lre = a;
            double *b = a ? realloc(lim, sizeof *b * (size_t)(N + 1)) : NULL;
            if (b) lim = b;
            if (!a || !b) goto nomem;
            lre[N] = eig[1], lim[N] = eig[2], N++;
            continue;
        }
        if (stage == EIG_ROWS) { /* the eigenfunction header */
            if (!N) {
                st = MLPV_FAIL(err, MLPV_EINVAL,
                               "%s:%d:%d: expected the eigenvalue rows (mode, lambda_re, "
                               "lambda_im) after the first header",
                               path, lineno, col[0]);
                goto done;
            }
            ncol = 1 + 4 * N;
            if ((st = check_header(path, lineno, f, col, nf, endcol, N, ncol, err))) goto done;
            if (!(row = malloc(sizeof(double) * (size_t)ncol))) goto nomem;
            stage = FUN_ROWS;
            continue;
        }
        if ((st = parse_row(path, lineno, f, col, nf, endcol, N, ncol, row, err))) goto done;
        if (n == 0 && row[0] != 0) {
            st = MLPV_FAIL(err, MLPV_EINVAL,
                           "%s:%d:%d: the first x must be 0 (the left support), got %g", path,
                           lineno, col[0], row[0]);
            goto done;
        }
        if (n && !(row[0] > x[n - 1])) {
            st = MLPV_FAIL(err, MLPV_EINVAL, "%s:%d:%d: x must increase (got %g after %g)", path,
                           lineno, col[0], row[0], x[n - 1]);
            goto done;
        }
        if (n == alloc) {
            size_t na = alloc ? 2 * alloc : 256;
            double *nx = realloc(x, na * sizeof *nx);
            if (nx) x = nx;
            double *nr = nx ? realloc(rows, na * (size_t)ncol * sizeof *nr) : NULL;
            if (nr) rows = nr;
            if (!nx || !nr) goto nomem;
            alloc = na;
        }
        x[n] = row[0];
        memcpy(&rows[n * (size_t)ncol], row, sizeof(double) * (size_t)ncol);
        n++;
    }
    if (got < 0) {
        st = got;
        goto done;
    }
    if (stage == EIG_HEADER) {
        st = MLPV_FAIL(err, MLPV_EINVAL,
                       "%s: empty (expected the eigenvalues, header mode,lambda_re,lambda_im, "
                       "then the eigenfunctions, header x,phi1_re,...)",
                       path);
        goto done;
    }
    if (stage == EIG_ROWS) {
        st = MLPV_FAIL(err, MLPV_EINVAL,
                       "%s: no eigenfunction table after the %d eigenvalues (expected a header "
                       "x,phi1_re,phi1_im,...)",
                       path, N);
        goto done;
    }
    if (n < 4 || n > (size_t)1 << 28) {
        st = MLPV_FAIL(err, MLPV_EINVAL,
                       "%s: the eigenfunction table needs at least 4 rows after its header (got "
                       "%zu)",
                       path, n);
        goto done;
    }
    size_t nN = n * (size_t)N;
    out->phi_re = malloc(sizeof(double) * nN);
    out->phi_im = malloc(sizeof(double) * nN);
    out->psi_re = malloc(sizeof(double) * nN);
    out->psi_im = malloc(sizeof(double) * nN);
    if (!out->phi_re || !out->phi_im || !out->psi_re || !out->psi_im) goto nomem;
    double *dst[4] = {out->phi_re, out->phi_im, out->psi_re, out->psi_im};
    for (size_t i = 0; i < n; i++)
        for (int m = 0; m < N; m++)
            for (int k = 0; k < 4; k++) /* phi columns 1 + 2m (+1), psi 1 + 2N + 2m (+1) */
                dst[k][(size_t)m * n + i] =
                    rows[i * (size_t)ncol + 1 + (k / 2) * 2 * (size_t)N + 2 * (size_t)m + k % 2];
    out->n = (int)n, out->N = N;
    out->lre = lre, out->lim = lim, out->x = x;
    lre = lim = x = NULL;
    goto done;
nomem:
    st = MLPV_FAIL(err, MLPV_ENOMEM, "reading '%s'", path);
done:
    if (st) mlpv__complex_modes_csv_clear(out);
    mlpv__csv_close(&r);
    free(lre), free(lim), free(x), free(rows), free(row);
    return st;
}
