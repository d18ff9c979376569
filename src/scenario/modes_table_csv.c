/* The modes-table CSV reader (modes_table.h): x, phi_1..phi_N as exported by
 * finite-element programs, with file:line:column errors. Reading files is the scenario
 * layer's job; the continuum itself (src/bridge/modes_table.c) takes arrays. */
#include "modes_table.h"
#include "input_file.h"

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

static int is_blank(int ch)
{
    return ch == ' ' || ch == '\t' || ch == '\r' || ch == '\n';
}

mlpv_status mlpv__modes_table_read_csv(const char *path, mlpv_modes_csv *out, mlpv_error *err)
{
    if (!path || !out) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    memset(out, 0, sizeof *out);
    FILE *f;
    mlpv_status ost = mlpv__input_open(path, "modes table", &f, err);
    if (ost) return ost;
    mlpv_status st = MLPV_OK;
    char *line = NULL, names[64][24];
    size_t cap = 0, n = 0, alloc = 0;
    double *x = NULL, *rows = NULL, *row = NULL; /* rows: row-major while reading */
    int lineno = 0, ncol = 0;
    size_t total = 0;
    long got;
    while ((got = mlpv__input_getline(&line, &cap, f, &total, path, err)) >= 0) {
        lineno++;
        char *q = line;
        while (*q == ' ' || *q == '\t')
            q++;
        if (!*q || *q == '\n' || *q == '\r' || *q == '#') continue;
        if (!ncol) { /* the header: count and remember the names */
            char *e;
            (void)strtod(q, &e);
            if (e != q) {
                st = MLPV_FAIL(err, MLPV_EINVAL,
                               "%s:%d:%d: expected a header row (x,phi1,...,phiN)"
                               " before the numbers",
                               path, lineno, (int)(q - line) + 1);
                goto done;
            }
            for (char *p = q;; ncol++) {
                char *end = strchr(p, ',');
                size_t len = end ? (size_t)(end - p) : strlen(p);
                while (len && is_blank(p[len - 1]))
                    len--;
                while (len && is_blank(*p))
                    p++, len--;
                if (ncol < 64) snprintf(names[ncol], sizeof names[ncol], "%.*s", (int)len, p);
                if (!end) break;
                p = end + 1;
            }
            ncol++;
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
        char *p = q;
        int k = 0;
        for (;; k++) {
            char *e;
            const char *nm = k < 64 ? names[k] : "column";
            int col = (int)(p - line) + 1;
            if (k >= ncol) {
                st = MLPV_FAIL(err, MLPV_EINVAL, "%s:%d:%d: more than the %d columns of the header",
                               path, lineno, col, ncol);
                goto done;
            }
            double v = strtod(p, &e);
            if (e == p) { /* the cell is not quoted: the file may not be a table at all */
                st = MLPV_FAIL(err, MLPV_EINVAL, "%s:%d:%d: column %d (%s) is not a number", path,
                               lineno, col, k + 1, nm);
                goto done;
            }
            if (!isfinite(v)) {
                st = MLPV_FAIL(err, MLPV_EINVAL, "%s:%d:%d: column %d (%s) must be finite (got %g)",
                               path, lineno, col, k + 1, nm, v);
                goto done;
            }
            row[k] = v;
            while (*e == ' ' || *e == '\t')
                e++;
            if (*e == ',') {
                p = e + 1;
                continue;
            }
            while (is_blank(*e))
                e++;
            if (*e) {
                st = MLPV_FAIL(err, MLPV_EINVAL, "%s:%d:%d: unexpected '%c' after column %d (%s)",
                               path, lineno, (int)(e - line) + 1, *e, k + 1, nm);
                goto done;
            }
            break;
        }
        if (k + 1 < ncol) {
            st = MLPV_FAIL(err, MLPV_EINVAL,
                           "%s:%d:%d: %d columns, the header has %d (%s "
                           "missing)",
                           path, lineno, (int)strcspn(line, "\r\n") + 1, k + 1, ncol,
                           names[k + 1 < 64 ? k + 1 : 63]);
            goto done;
        }
        if (n == 0 && row[0] != 0) {
            st = MLPV_FAIL(err, MLPV_EINVAL,
                           "%s:%d:%d: the first x must be 0 (the left "
                           "support), got %g",
                           path, lineno, (int)(q - line) + 1, row[0]);
            goto done;
        }
        if (n && !(row[0] > x[n - 1])) {
            st = MLPV_FAIL(err, MLPV_EINVAL, "%s:%d:%d: x must increase (got %g after %g)", path,
                           lineno, (int)(q - line) + 1, row[0], x[n - 1]);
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
    if (got == -2) {
        st = err && err->status ? err->status : MLPV_EIO;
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
    fclose(f);
    free(line);
    free(x);
    free(rows);
    free(row);
    return st;
}
