/* Real modes from a table (x, phi_1..phi_N, as exported by finite-element programs),
 * interpolated by not-a-knot cubic splines (spline.h). The CSV reader, with file:line:column
 * errors, is here too. */
#include "modes_table.h"
#include "input_file.h"

#include "mlpv/continuum.h"
#include "spline.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define END_TOL 1e-3  /* |phi| at the ends (supports), relative to max |phi| of the mode */
#define MASS_TOL 0.01 /* | int m phi^2 - 1 | */

typedef struct {
    int n;
    double *x;     /* n knots */
    double *y, *s; /* n x N values and spline slopes, column-major */
} mt_table;

static void mt_free(void *p)
{
    mt_table *t = p;
    if (!t) return;
    free(t->x);
    free(t->y);
    free(t->s);
    free(t);
}

static void eval(const mlpv_continuum *c, double x, double *bw, double *cw, double *cv, double *cx)
{
    const mt_table *t = c->impl;
    int N = c->nmodes, n = t->n;
    int inside = (x >= 0 && x <= c->length);
    mlpv_spline_at a = mlpv_spline_locate(n, t->x, x);
    for (int m = 0; m < N; m++) {
        double phi = 0, dphi = 0;
        if (inside) {
            const double *y = &t->y[(size_t)m * n], *s = &t->s[(size_t)m * n];
            phi = mlpv_spline_value(&a, y, s);
            dphi = mlpv_spline_deriv(&a, y, s);
        }
        if (bw) bw[m] = 0, bw[N + m] = phi;
        if (cw) cw[m] = phi, cw[N + m] = 0;
        if (cv) cv[m] = 0, cv[N + m] = phi;
        if (cx) cx[m] = dphi, cx[N + m] = 0;
    }
}

/* int_0^L phi_m^2 of the spline: 4-point Gauss-Legendre per interval, exact for the
 * degree-6 integrand. */
static double spline_sq_integral(const mlpv_continuum *c, int m)
{
    static const double gx[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                                 0.8611363115940526};
    static const double gw[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                                 0.3478548451374538};
    const mt_table *t = c->impl;
    int N = c->nmodes;
    double *cw = malloc(sizeof(double) * 2 * (size_t)N), sum = 0;
    if (!cw) return NAN;
    for (int i = 0; i + 1 < t->n; i++) {
        double h = t->x[i + 1] - t->x[i];
        for (int q = 0; q < 4; q++) {
            c->eval(c, t->x[i] + 0.5 * h * (1 + gx[q]), NULL, cw, NULL, NULL);
            sum += 0.5 * h * gw[q] * cw[m] * cw[m];
        }
    }
    free(cw);
    return sum;
}

mlpv_status mlpv_continuum_modes_table(int n, const double *x, const double *phi, int N,
                                       const double *freq_hz, const double *damping, int ndamping,
                                       double mass_per_length, mlpv_continuum **out,
                                       mlpv_error *err)
{
    if (!out) return MLPV_FAIL(err, MLPV_EINVAL, "output pointer is NULL");
    *out = NULL;
    if (!x || !phi || !freq_hz) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    if (n < 4)
        return MLPV_FAIL(err, MLPV_EINVAL, "a modes table needs at least 4 rows (got %d)", n);
    if (N < 1)
        return MLPV_FAIL(err, MLPV_EINVAL, "a modes table needs at least 1 mode (got %d)", N);
    if (!(isfinite(mass_per_length) && mass_per_length > 0))
        return MLPV_FAIL(err, MLPV_EINVAL, "mass_per_length must be > 0 (got %g)", mass_per_length);
    if (x[0] != 0)
        return MLPV_FAIL(err, MLPV_EINVAL, "x must start at 0 (the left support), got %g", x[0]);
    for (int i = 1; i < n; i++)
        if (!isfinite(x[i]) || !(x[i] > x[i - 1]))
            return MLPV_FAIL(err, MLPV_EINVAL, "x must increase: x[%d] = %g after %g", i, x[i],
                             x[i - 1]);
    for (size_t i = 0; i < (size_t)n * (size_t)N; i++)
        if (!isfinite(phi[i]))
            return MLPV_FAIL(err, MLPV_EINVAL, "mode %d: phi at row %zu is not finite",
                             (int)(i / (size_t)n) + 1, i % (size_t)n + 1);
    for (int m = 0; m < N; m++)
        if (!(isfinite(freq_hz[m]) && freq_hz[m] > 0))
            return MLPV_FAIL(err, MLPV_EINVAL, "frequencies[%d] must be > 0 (got %g)", m,
                             freq_hz[m]);
    if (!damping || !(ndamping == 1 || ndamping == N))
        return MLPV_FAIL(err, MLPV_EINVAL, "damping_ratio needs 1 or %d values (got %d)", N,
                         damping ? ndamping : 0);
    for (int i = 0; i < ndamping; i++)
        if (!(damping[i] >= 0 && damping[i] < 1))
            return MLPV_FAIL(err, MLPV_EINVAL, "damping_ratio[%d] must be in [0, 1) (got %g)", i,
                             damping[i]);
    /* the ends are supports: a mode that does not vanish there is a wrong column or file */
    for (int m = 0; m < N; m++) {
        const double *p = &phi[(size_t)m * n];
        double pmax = 0;
        for (int i = 0; i < n; i++)
            pmax = fmax(pmax, fabs(p[i]));
        if (pmax == 0) return MLPV_FAIL(err, MLPV_EINVAL, "mode %d is zero everywhere", m + 1);
        if (fabs(p[0]) > END_TOL * pmax || fabs(p[n - 1]) > END_TOL * pmax)
            return MLPV_FAIL(err, MLPV_EINVAL,
                             "mode %d does not vanish at the supports: phi(0) = %g, phi(%g) = %g "
                             "(must be within %g of max |phi| = %g)",
                             m + 1, p[0], x[n - 1], p[n - 1], END_TOL, pmax);
    }

    mlpv_status st = MLPV_OK;
    mlpv_continuum *c = calloc(1, sizeof *c);
    mt_table *t = calloc(1, sizeof *t);
    size_t nN = (size_t)n * (size_t)N;
    if (!c || !t) goto nomem;
    t->n = n;
    t->x = malloc(sizeof(double) * (size_t)n);
    t->y = malloc(sizeof(double) * nN);
    t->s = malloc(sizeof(double) * nN);
    c->a11 = calloc((size_t)N, sizeof(double));
    c->a12 = calloc((size_t)N, sizeof(double));
    c->a21 = calloc((size_t)N, sizeof(double));
    c->a22 = calloc((size_t)N, sizeof(double));
    if (!t->x || !t->y || !t->s || !c->a11 || !c->a12 || !c->a21 || !c->a22) goto nomem;
    memcpy(t->x, x, sizeof(double) * (size_t)n);
    memcpy(t->y, phi, sizeof(double) * nN);
    strcpy(c->model, "modes_table");
    c->nmodes = N;
    c->length = x[n - 1];
    c->eval = eval;
    c->impl = t;
    c->free_impl = mt_free;
    int info = mlpv_spline_slopes(n, N, t->x, t->y, t->s);
    if (info == -100) goto nomem;
    if (info != 0) {
        st = MLPV_FAIL(err, MLPV_ENUMERIC, "spline system is singular (dgtsv info %d)", info);
        goto done;
    }
    for (int m = 0; m < N; m++) {
        double I = mass_per_length * spline_sq_integral(c, m);
        if (!(fabs(I - 1) <= MASS_TOL)) {
            st = MLPV_FAIL(err, MLPV_EINVAL,
                           "mode %d is not mass-normalised: integral m phi^2 = %.4g (must be 1 "
                           "within %g %%)",
                           m + 1, I, 100 * MASS_TOL);
            goto done;
        }
        double w = 2 * M_PI * freq_hz[m], z = damping[ndamping == 1 ? 0 : m];
        c->a12[m] = 1;
        c->a21[m] = -w * w;
        c->a22[m] = -2 * z * w;
    }
    *out = c;
    return MLPV_OK;
nomem:
    st = MLPV_FAIL(err, MLPV_ENOMEM, "cannot allocate a modes table of %d x %d", n, N);
done:
    if (c && !c->free_impl) mt_free(t);
    mlpv_continuum_free(c);
    return st;
}

/* ---- the CSV file -------------------------------------------------------------------- */

void mlpv_modes_csv_free(mlpv_modes_csv *t)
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

mlpv_status mlpv_modes_table_read_csv(const char *path, mlpv_modes_csv *out, mlpv_error *err)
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
    if (st) mlpv_modes_csv_free(out);
    fclose(f);
    free(line);
    free(x);
    free(rows);
    free(row);
    return st;
}
