/* The gridded LPV plant: sampling mlpv_lpv_frozen over a grid, the JSON writer and the
 * export entry point (the MAT writer is lpv_export_mat.c). */
#include "mlpv/lpv_export.h"

#include "mlpv/analyze.h"
#include "mlpv/report.h"
#include "afile.h"

#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

void mlpv_lpv_table_clear(mlpv_lpv_table *t)
{
    if (!t) return;
    free(t->positions), free(t->speeds), free(t->position), free(t->speed), free(t->time);
    free(t->zeta), free(t->zetadot), free(t->A), free(t->B), free(t->C), free(t->D);
    free(t->xname), free(t->uname), free(t->yname);
    memset(t, 0, sizeof *t);
}

/* n * size bytes, or NULL when that overflows; at least one byte so NULL means failure. */
static void *alloc_n(size_t n, size_t size)
{
    if (size && n > SIZE_MAX / size) return NULL;
    size_t bytes = n * size;
    return malloc(bytes ? bytes : 1);
}

static void copy_block(double *dst, const mlpv_mat *M)
{
    for (int j = 0; j < M->cols; j++)
        memcpy(dst + (size_t)j * M->rows, M->data + (size_t)j * M->ld,
               (size_t)M->rows * sizeof(double));
}

static mlpv_status check_grid(const mlpv_lpv_grid *g, mlpv_error *err)
{
    if (g->npos < 1 || !g->position) return MLPV_FAIL(err, MLPV_EINVAL, "the grid has no position");
    if (g->nspeeds < 0 || (g->nspeeds > 0 && !g->speeds))
        return MLPV_FAIL(err, MLPV_EINVAL, "bad speed axis (%d speeds)", g->nspeeds);
    for (int i = 0; i < g->npos; i++)
        if (!isfinite(g->position[i]))
            return MLPV_FAIL(err, MLPV_EINVAL, "grid position %d is not finite", i + 1);
    for (int s = 0; s < g->nspeeds; s++)
        if (!isfinite(g->speeds[s]) || g->speeds[s] <= 0)
            return MLPV_FAIL(err, MLPV_EINVAL, "grid speed %d: must be finite and > 0 (got %g)",
                             s + 1, g->speeds[s]);
    if (g->npos > INT_MAX / (g->nspeeds > 0 ? g->nspeeds : 1))
        return MLPV_FAIL(err, MLPV_EINVAL, "too many grid points");
    return MLPV_OK;
}

mlpv_status mlpv_lpv_sample(const mlpv_plant *p, const mlpv_lpv_channels *ch,
                            const mlpv_lpv_grid *g, mlpv_lpv_table *t, mlpv_error *err)
{
    if (t) memset(t, 0, sizeof *t);
    if (!p || !ch || !g || !t) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    mlpv_status s = check_grid(g, err);
    if (s) return s;
    int ns = g->nspeeds > 0 ? g->nspeeds : 1, m = p->ncontacts;
    int nx = p->nx, nu = ch->nu, ny = ch->ny;
    size_t np = (size_t)g->npos * (size_t)ns;
    t->npos = g->npos, t->nspeeds = g->nspeeds, t->npoints = (int)np;
    t->nx = nx, t->nu = nu, t->ny = ny, t->ncontacts = m;
    mlpv_ss sys;
    memset(&sys, 0, sizeof sys);
    t->positions = alloc_n((size_t)g->npos, sizeof(double));
    t->speeds = alloc_n((size_t)g->nspeeds, sizeof(double));
    t->position = alloc_n(np, sizeof(double)), t->speed = alloc_n(np, sizeof(double));
    t->time = alloc_n(np, sizeof(double));
    t->zeta = alloc_n(np, (size_t)m * sizeof(double));
    t->zetadot = alloc_n(np, (size_t)m * sizeof(double));
    t->A = alloc_n(np, (size_t)nx * nx * sizeof(double));
    t->B = alloc_n(np, (size_t)nx * nu * sizeof(double));
    t->C = alloc_n(np, (size_t)ny * nx * sizeof(double));
    t->D = alloc_n(np, (size_t)ny * nu * sizeof(double));
    t->xname = alloc_n((size_t)nx, sizeof *t->xname);
    t->uname = alloc_n((size_t)nu, sizeof *t->uname);
    t->yname = alloc_n((size_t)ny, sizeof *t->yname);
    if (!t->positions || !t->speeds || !t->position || !t->speed || !t->time || !t->zeta ||
        !t->zetadot || !t->A || !t->B || !t->C || !t->D || !t->xname || !t->uname || !t->yname) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "gridded plant of %zu points, %d states", np, nx);
        goto done;
    }
    memcpy(t->positions, g->position, (size_t)g->npos * sizeof(double));
    if (g->nspeeds) memcpy(t->speeds, g->speeds, (size_t)g->nspeeds * sizeof(double));
    for (size_t k = 0; k < np; k++) {
        int i = (int)(k / (size_t)ns), v = (int)(k % (size_t)ns);
        double X = g->position[i], V = g->nspeeds ? g->speeds[v] : 0;
        double *zeta = t->zeta + k * m, *zetadot = t->zetadot + k * m;
        t->position[k] = X, t->speed[k] = g->nspeeds ? V : NAN;
        if ((s = mlpv_analyze_contacts(p, X, V, zeta, zetadot, &t->time[k], err)) ||
            (s = mlpv_lpv_frozen(p, ch, zeta, zetadot, &sys, err)))
            goto done;
        if (sys.nx != nx || sys.nu != nu || sys.ny != ny) {
            s = MLPV_FAIL(err, MLPV_EINVAL, "the channels do not belong to this plant");
            goto done;
        }
        copy_block(t->A + k * nx * nx, &sys.A), copy_block(t->B + k * nx * nu, &sys.B);
        copy_block(t->C + k * ny * nx, &sys.C), copy_block(t->D + k * ny * nu, &sys.D);
        if (k == 0) { /* names do not depend on the point */
            memcpy(t->xname, sys.xname, (size_t)nx * sizeof *t->xname);
            memcpy(t->uname, sys.uname, (size_t)nu * sizeof *t->uname);
            memcpy(t->yname, sys.yname, (size_t)ny * sizeof *t->yname);
        }
        mlpv_ss_clear(&sys);
    }
done:
    mlpv_ss_clear(&sys);
    if (s) mlpv_lpv_table_clear(t);
    return s;
}

/* ---- JSON ------------------------------------------------------------------------------ */

static void put_string(FILE *f, const char *str)
{
    fputc('"', f);
    for (const unsigned char *c = (const unsigned char *)str; *c; c++) {
        if (*c == '"' || *c == '\\')
            fprintf(f, "\\%c", *c);
        else if (*c < 0x20)
            fprintf(f, "\\u%04x", *c);
        else
            fputc(*c, f);
    }
    fputc('"', f);
}

/* 17 significant digits: every double reads back exactly; JSON has no NaN or infinity. */
static void put_num(FILE *f, double x)
{
    if (isfinite(x))
        fprintf(f, "%.17g", x);
    else
        fputs("null", f);
}

static void put_vector(FILE *f, const double *v, size_t n, size_t stride)
{
    fputc('[', f);
    for (size_t i = 0; i < n; i++) {
        if (i) fputs(", ", f);
        put_num(f, v[i * stride]);
    }
    fputc(']', f);
}

static void put_names(FILE *f, const char *key, const char (*names)[MLPV_NAME_LEN], int n)
{
    fprintf(f, "  \"%s\": [", key);
    for (int i = 0; i < n; i++) {
        if (i) fputs(", ", f);
        put_string(f, names[i]);
    }
    fputs("],\n", f);
}

/* Per-point rows of a point-major array (n values per point): [[..], [..]]. */
static void put_rows(FILE *f, const char *key, const double *v, int npoints, int n, int last)
{
    fprintf(f, "  \"%s\": [", key);
    for (int k = 0; k < npoints; k++) {
        fputs(k ? ",\n    " : "\n    ", f);
        put_vector(f, v + (size_t)k * n, (size_t)n, 1);
    }
    fprintf(f, "\n  ]%s\n", last ? "" : ",");
}

/* A column-major stack (rows x cols per point) as [point][row][col]. */
static void put_stack(FILE *f, const char *key, const double *v, int npoints, int rows, int cols,
                      int last)
{
    fprintf(f, "  \"%s\": [", key);
    size_t block = (size_t)rows * cols;
    for (int k = 0; k < npoints; k++) {
        fputs(k ? ",\n    [" : "\n    [", f);
        for (int i = 0; i < rows; i++) {
            fputs(i ? ",\n     " : "", f);
            put_vector(f, v + k * block + i, (size_t)cols, (size_t)rows);
        }
        fputc(']', f);
    }
    fprintf(f, "\n  ]%s\n", last ? "" : ",");
}

/* DIR and NAME of path for mlpv__afile_open. */
static mlpv_status split_path(const char *path, char *dir, size_t size, const char **base,
                              mlpv_error *err)
{
    const char *slash = strrchr(path, '/');
    *base = slash ? slash + 1 : path;
    if (!**base) return MLPV_FAIL(err, MLPV_EINVAL, "%s: names a folder, not a file", path);
    size_t n = slash ? (size_t)(slash - path) : 1;
    if (n >= size) return MLPV_FAIL(err, MLPV_EINVAL, "%s: path is too long", path);
    if (!slash)
        memcpy(dir, ".", 2);
    else if (n == 0)
        memcpy(dir, "/", 2);
    else
        memcpy(dir, path, n), dir[n] = '\0';
    return MLPV_OK;
}

mlpv_status mlpv_lpv_write_json(const mlpv_lpv_table *t, const char *name, const char *path,
                                mlpv_error *err)
{
    if (!t || !path || !path[0]) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL or empty");
    if (!t->A || t->npoints < 1) return MLPV_FAIL(err, MLPV_EINVAL, "the table is empty");
    char dir[1024];
    const char *base;
    mlpv__afile a;
    mlpv_status s = split_path(path, dir, sizeof dir, &base, err);
    if (s || (s = mlpv__afile_open(&a, dir, base, err))) return s;
    FILE *f = a.f;
    int np = t->npoints, m = t->ncontacts;
    fprintf(f, "{\n  \"format\": \"%s\",\n  \"format_version\": %d,\n  \"name\": ", MLPV_LPV_FORMAT,
            MLPV_LPV_FORMAT_VERSION);
    put_string(f, name ? name : "");
    fputs(",\n  \"realization\": ", f);
    put_string(f, MLPV_LPV_REALIZATION);
    fprintf(f,
            ",\n  \"npoints\": %d,\n  \"nx\": %d,\n  \"nu\": %d,\n  \"ny\": %d,\n"
            "  \"ncontacts\": %d,\n",
            np, t->nx, t->nu, t->ny, m);
    put_names(f, "states", (const char(*)[MLPV_NAME_LEN])t->xname, t->nx);
    put_names(f, "inputs", (const char(*)[MLPV_NAME_LEN])t->uname, t->nu);
    put_names(f, "outputs", (const char(*)[MLPV_NAME_LEN])t->yname, t->ny);
    fputs("  \"grid\": {\"positions\": ", f);
    put_vector(f, t->positions, (size_t)t->npos, 1);
    fputs(", \"speeds\": ", f);
    put_vector(f, t->speeds, (size_t)t->nspeeds, 1);
    fputs(", \"order\": \"position-major\"},\n  \"position\": ", f);
    put_vector(f, t->position, (size_t)np, 1);
    if (t->nspeeds) fputs(",\n  \"speed\": ", f), put_vector(f, t->speed, (size_t)np, 1);
    fputs(",\n  \"time\": ", f);
    put_vector(f, t->time, (size_t)np, 1);
    fputs(",\n", f);
    put_rows(f, "zeta", t->zeta, np, m, 0);
    put_rows(f, "zetadot", t->zetadot, np, m, 0);
    put_stack(f, "A", t->A, np, t->nx, t->nx, 0);
    put_stack(f, "B", t->B, np, t->nx, t->nu, 0);
    put_stack(f, "C", t->C, np, t->ny, t->nx, 0);
    put_stack(f, "D", t->D, np, t->ny, t->nu, 1);
    fputs("}\n", f);
    return mlpv__afile_commit(&a, err);
}

/* ---- entry point ----------------------------------------------------------------------- */

int mlpv_lpv_export_format(const char *path)
{
    const char *base = path ? strrchr(path, '/') : NULL;
    base = base ? base + 1 : path;
    const char *dot = base ? strrchr(base, '.') : NULL;
    if (!dot || dot == base) return 0; /* ".json" alone is a hidden file without a name */
    if (!strcasecmp(dot, ".json")) return 1;
    if (!strcasecmp(dot, ".mat")) return 2;
    return 0;
}

mlpv_status mlpv_lpv_export(const mlpv_plant *p, const mlpv_lpv_channels *ch,
                            const mlpv_lpv_grid *grid, const char *name, const char *path,
                            mlpv_error *err)
{
    if (!p || !ch || !grid || !path) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    if (!path[0]) return MLPV_FAIL(err, MLPV_EINVAL, "the file name is empty");
    int fmt = mlpv_lpv_export_format(path);
    if (!fmt)
        return MLPV_FAIL(err, MLPV_EINVAL, "%s: unknown file type (expected .json or .mat)", path);
    mlpv_lpv_table t;
    mlpv_status s = mlpv_lpv_sample(p, ch, grid, &t, err);
    if (!s)
        s = fmt == 1 ? mlpv_lpv_write_json(&t, name, path, err)
                     : mlpv_lpv_write_mat(&t, name, path, err);
    mlpv_lpv_table_clear(&t);
    return s;
}
