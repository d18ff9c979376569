/* The modes-table CSV reader (modes_table.h): x, phi_1..phi_N as exported by
 * finite-element programs, with file:line:column errors. Reading files is the scenario
 * layer's job; the continuum itself (src/bridge/modes_table.c) takes arrays. */
#include "modes_table.h"
#include "csv_table.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void mlpv__modes_csv_clear(mlpv_modes_csv *t)
{
    if (!t) return;
    free(t->x);
    free(t->phi);
    t->x = t->phi = NULL;
    t->n = t->N = 0;
}

mlpv_status mlpv__modes_table_read_csv(const char *path, mlpv_modes_csv *out, mlpv_error *err)
{
    if (!path || !out) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    memset(out, 0, sizeof *out);
    mlpv__csv r;
    mlpv_status st = mlpv__csv_open(&r, path, "modes table", err);
    if (st) return st;
    char names[64][24];
    size_t n = 0, alloc = 0;
    double *x = NULL, *rows = NULL, *row = NULL; /* rows: row-major while reading */
    int ncol = 0, got;
    while ((got = mlpv__csv_next(&r, err)) > 0) {
        int lineno = r.lineno, nf = r.nf;
        double v;
        if (!ncol) { /* the header: count and remember the names */
            char *e;
            (void)strtod(r.field[0], &e);
            if (e != r.field[0]) { /* it starts with a number */
                st = MLPV_FAIL(err, MLPV_EINVAL,
                               "%s:%d:%d: expected a header row (x,phi1,...,phiN)"
                               " before the numbers",
                               path, lineno, r.col[0]);
                goto done;
            }
            ncol = nf;
            for (int k = 0; k < nf && k < 64; k++)
                snprintf(names[k], sizeof names[k], "%.*s", (int)sizeof names[k] - 1, r.field[k]);
            if (ncol < 2) {
                st = MLPV_FAIL(err, MLPV_EINVAL,
                               "%s:%d:1: the header needs x and at least one "
                               "mode column (x,phi1,...)",
                               path, lineno);
                goto done;
            }
            if (!(row = malloc(sizeof(double) * (size_t)ncol))) goto nomem;
            continue;
        }
        if (nf > ncol) {
            st = MLPV_FAIL(err, MLPV_EINVAL, "%s:%d:%d: more than the %d columns of the header",
                           path, lineno, r.col[ncol], ncol);
            goto done;
        }
        for (int k = 0; k < nf; k++) {
            const char *nm = k < 64 ? names[k] : "column";
            if (!mlpv__csv_number(r.field[k], &v)) { /* not quoted: perhaps no table at all */
                st = MLPV_FAIL(err, MLPV_EINVAL, "%s:%d:%d: column %d (%s) is not a number", path,
                               lineno, r.col[k], k + 1, nm);
                goto done;
            }
            if (!isfinite(v)) {
                st = MLPV_FAIL(err, MLPV_EINVAL, "%s:%d:%d: column %d (%s) must be finite (got %g)",
                               path, lineno, r.col[k], k + 1, nm, v);
                goto done;
            }
            row[k] = v;
        }
        if (nf < ncol) {
            st = MLPV_FAIL(err, MLPV_EINVAL, "%s:%d:%d: %d columns, the header has %d (%s missing)",
                           path, lineno, r.endcol, nf, ncol, names[nf < 64 ? nf : 63]);
            goto done;
        }
        if (n == 0 && row[0] != 0) {
            st = MLPV_FAIL(err, MLPV_EINVAL,
                           "%s:%d:%d: the first x must be 0 (the left support), got %g", path,
                           lineno, r.col[0], row[0]);
            goto done;
        }
        if (n && !(row[0] > x[n - 1])) {
            st = MLPV_FAIL(err, MLPV_EINVAL, "%s:%d:%d: x must increase (got %g after %g)", path,
                           lineno, r.col[0], row[0], x[n - 1]);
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
    if (!ncol) {
        st = MLPV_FAIL(err, MLPV_EINVAL, "%s: empty (expected a header x,phi1,... and rows)", path);
        goto done;
    }
    if (n < 4 || n > INT_MAX / 2) {
        st = MLPV_FAIL(err, MLPV_EINVAL, "%s: needs at least 4 rows after the header (got %zu)",
                       path, n);
        goto done;
    }
    out->n = (int)n;
    out->N = ncol - 1;
    out->x = x;
    x = NULL;
    if (!(out->phi = malloc(sizeof(double) * n * (size_t)out->N))) goto nomem;
    for (size_t i = 0; i < n; i++)
        for (int m = 0; m < out->N; m++)
            out->phi[(size_t)m * n + i] = rows[i * (size_t)ncol + 1 + m];
    goto done;
nomem:
    st = MLPV_FAIL(err, MLPV_ENOMEM, "reading '%s'", path);
done:
    if (st) mlpv__modes_csv_clear(out);
    mlpv__csv_close(&r);
    free(x);
    free(rows);
    free(row);
    return st;
}
