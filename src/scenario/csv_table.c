/* The scenario's CSV tables, read one row of fields at a time (csv_table.h). */
#include "csv_table.h"
#include "input_file.h"

#include <stdlib.h>
#include <string.h>

mlpv_status mlpv__csv_open(mlpv__csv *r, const char *path, const char *what, mlpv_error *err)
{
    memset(r, 0, sizeof *r);
    r->path = path;
    return mlpv__input_open(path, what, &r->f, err);
}

static int is_blank(int ch)
{
    return ch == ' ' || ch == '\t' || ch == '\r' || ch == '\n';
}

/* Split the line at its commas, in place. -1 when out of memory. */
static int split(mlpv__csv *r)
{
    char *line = r->line;
    size_t len = strcspn(line, "\r\n");
    line[len] = 0;
    r->endcol = (int)len + 1;
    int nf = 1;
    for (const char *p = line; *p; p++)
        nf += *p == ',';
    if (nf > r->fcap) {
        char **nfp = realloc(r->field, sizeof *r->field * (size_t)nf);
        if (nfp) r->field = nfp;
        int *nc = nfp ? realloc(r->col, sizeof *r->col * (size_t)nf) : NULL;
        if (nc) r->col = nc;
        if (!nfp || !nc) return -1;
        r->fcap = nf;
    }
    char *p = line;
    for (int k = 0; k < nf; k++) {
        char *end = strchr(p, ',');
        if (end) *end = 0;
        while (*p == ' ' || *p == '\t')
            p++;
        size_t l = strlen(p);
        while (l && is_blank(p[l - 1]))
            p[--l] = 0;
        r->field[k] = p, r->col[k] = (int)(p - line) + 1;
        if (end) p = end + 1;
    }
    return r->nf = nf;
}

int mlpv__csv_next(mlpv__csv *r, mlpv_error *err)
{
    for (;;) {
        long got = mlpv__input_getline(&r->line, &r->cap, r->f, &r->total, r->path, err);
        if (got == -1) return 0;
        if (got < 0) return err && err->status ? err->status : MLPV_EIO;
        r->lineno++;
        const char *q = r->line;
        while (*q == ' ' || *q == '\t')
            q++;
        if (!*q || *q == '\n' || *q == '\r' || *q == '#') continue;
        if (split(r) < 0) return MLPV_FAIL(err, MLPV_ENOMEM, "reading '%s'", r->path);
        return 1;
    }
}

int mlpv__csv_number(const char *s, double *v)
{
    char *e;
    *v = strtod(s, &e);
    return e != s && !*e;
}

void mlpv__csv_close(mlpv__csv *r)
{
    if (r->f) fclose(r->f);
    free(r->line), free(r->field), free(r->col);
    memset(r, 0, sizeof *r);
}
