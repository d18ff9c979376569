/* controller.h (mlpv/lpvctrl.h): the gridded controller as a self-contained C header whose
 * PREFIX_eval does what mlpv_lpvctrl_eval does, operation for operation. Everything from the
 * file (parameter, channel names, the source) appears only inside comments, filtered by
 * mlpv__c_comment_text; identifiers and numbers are the writer's own, and the one piece of
 * input that reaches code, the prefix, is checked by mlpv_lpvctrl_prefix_valid first. */
#include "mlpv/lpvctrl.h"

#include "afile.h"
#include "c_comment.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

/* Starts of names that C11 reserves for the library's future (7.31) once the prefix is
 * followed by "_eval" or, upper-cased, by "_NPARAMS": is/to/str/mem/wcs + a letter
 * (functions), E + a letter or digit, SIG + a letter or '_', LC_, FE_, PRI/SCN + a letter,
 * ATOMIC_, cnd_/mtx_/thrd_/tss_; and mlpv, the library's own. */
static int reserved_start(const char *p)
{
    static const char *const starts[] = {"is", "to", "str", "mem", "wcs", "sig", "pri", "scn", "mlpv", NULL};
    for (int i = 0; starts[i]; i++)
        if (!strncmp(p, starts[i], strlen(starts[i]))) return 1;
    /* alone or followed by '_': "lc_x" gives LC_X_NPARAMS, "cnd_x" gives cnd_x_eval */
    static const char *const word[] = {"lc", "fe", "atomic", "cnd", "mtx", "thrd", "tss", NULL};
    for (int i = 0; word[i]; i++) {
        size_t n = strlen(word[i]);
        if (!strncmp(p, word[i], n) && (p[n] == '\0' || p[n] == '_')) return 1;
    }
    return p[0] == 'e' && p[1] != '_' && p[1] != 0;
}

int mlpv_lpvctrl_prefix_valid(const char *prefix)
{
    size_t n = prefix ? strlen(prefix) : 0;
    if (n < 1 || n > MLPV_LPVCTRL_PREFIX_MAX || !(prefix[0] >= 'a' && prefix[0] <= 'z') || prefix[n - 1] == '_')
        return 0;
    for (size_t i = 0; i < n; i++) {
        char c = prefix[i];
        if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return 0;
        if (c == '_' && prefix[i + 1] == '_') return 0; /* "__" is reserved in C++ */
    }
    return !reserved_start(prefix);
}

/* The header's names: lower for functions and tables, upper for macros. */
typedef struct {
    char lo[MLPV_LPVCTRL_PREFIX_MAX + 1], up[MLPV_LPVCTRL_PREFIX_MAX + 1];
} header_names;

/* Code text with the tool's spelling "lpvctrl_" / "LPVCTRL_" written with the prefix. */
static void code(FILE *f, const header_names *nm, const char *text)
{
    for (const char *c = text; *c;) {
        if (!strncmp(c, "lpvctrl_", 8) || !strncmp(c, "LPVCTRL_", 8)) {
            fputs(*c == 'l' ? nm->lo : nm->up, f);
            fputc('_', f);
            c += 8;
        } else fputc(*c++, f);
    }
}

static void codef(FILE *f, const header_names *nm, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
static void codef(FILE *f, const header_names *nm, const char *fmt, ...)
{
    char buf[1024]; /* the longest use, the #define block, is under 400 bytes */
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    code(f, nm, buf);
}

/* 17 digits: each double reads back exactly. n = 0: one 0 (C has no empty arrays). */
static void put_array(FILE *f, const header_names *nm, const char *type, const char *name, const double *v, size_t n)
{
    codef(f, nm, "static const %s lpvctrl_%s[%zu] = {", type, name, n ? n : 1);
    for (size_t e = 0; e < n; e++) fprintf(f, "%s%s%.17g", e ? "," : "", e % 4 ? " " : "\n    ", v[e]);
    fprintf(f, "%s};\n", n ? "\n" : "0");
}

static int all_finite(const double *v, size_t n)
{
    for (size_t e = 0; e < n; e++)
        if (!isfinite(v[e])) return 0;
    return 1;
}

static void names(FILE *f, const char *what, char (*n)[MLPV_NAME_LEN], int count)
{
    fprintf(f, " * %s:", what);
    for (int i = 0; i < count; i++) fprintf(f, "%s[%d] ", i ? ", " : " ", i), mlpv__c_comment_text(f, n[i]);
    fputs(count ? "\n" : " none\n", f);
}

static const char body[] =
    "void lpvctrl_eval(const double *rho, const double *rate, double *A, double *B, double *C,\n"
    "                  double *D);\n\n"
    "static void lpvctrl_add(double *out, const double *M, int k, int n, double w)\n"
    "{\n"
    "    if (!out || !n) return;\n"
    "    const double *m = M + (long)k * n;\n"
    "    for (int e = 0; e < n; e++) out[e] += w * m[e];\n"
    "}\n\n"
    "void lpvctrl_eval(const double *rho, const double *rate, double *A, double *B, double *C,\n"
    "                  double *D)\n"
    "{\n"
    "    const int np = LPVCTRL_NPARAMS, na = LPVCTRL_NK * LPVCTRL_NK, nb = LPVCTRL_NK * LPVCTRL_NY;\n"
    "    const int nc = LPVCTRL_NU * LPVCTRL_NK, nd = LPVCTRL_NU * LPVCTRL_NY;\n"
    "    int lo[LPVCTRL_NPARAMS];\n"
    "    double t[LPVCTRL_NPARAMS];\n"
    "    for (int i = 0; i < np; i++) {\n"
    "        const double *v = lpvctrl_values + lpvctrl_offset[i];\n"
    "        int n = lpvctrl_count[i], j = 0;\n"
    "        double x = rho[i], f = 0;\n"
    "        if (n == 1 || !(x > v[0])) {\n"
    "            j = 0, f = 0; /* below the grid (and NaN): its first value */\n"
    "        } else if (x >= v[n - 1]) {\n"
    "            j = n - 2, f = 1;\n"
    "        } else {\n"
    "            while (x >= v[j + 1]) j++;\n"
    "            f = (x - v[j]) / (v[j + 1] - v[j]);\n"
    "        }\n"
    "        lo[i] = j, t[i] = f;\n"
    "    }\n"
    "    for (int e = 0; A && e < na; e++) A[e] = 0;\n"
    "    for (int e = 0; B && e < nb; e++) B[e] = 0;\n"
    "    for (int e = 0; C && e < nc; e++) C[e] = 0;\n"
    "    for (int e = 0; D && e < nd; e++) D[e] = 0;\n"
    "    for (int corner = 0; corner < 1 << np; corner++) {\n"
    "        double w = 1;\n"
    "        int k = 0;\n"
    "        for (int i = 0; i < np; i++) { /* first parameter slowest */\n"
    "            int up = (corner >> i) & 1;\n"
    "            w *= up ? t[i] : 1 - t[i];\n"
    "            k = k * lpvctrl_count[i] + lo[i] + up;\n"
    "        }\n"
    "        if (w == 0) continue;\n"
    "        lpvctrl_add(A, lpvctrl_A, k, na, w), lpvctrl_add(B, lpvctrl_B, k, nb, w);\n"
    "        lpvctrl_add(C, lpvctrl_C, k, nc, w), lpvctrl_add(D, lpvctrl_D, k, nd, w);\n"
    "        for (int i = 0; rate && LPVCTRL_RATE_DEPENDENT && i < np; i++)\n"
    "            lpvctrl_add(A, lpvctrl_A_rate, k * np + i, na, w * rate[i]);\n"
    "    }\n"
    "}\n\n"
    "#endif\n";

mlpv_status mlpv_lpvctrl_write_header(const char *dir, const char *source, const mlpv_lpvctrl *c,
                                      mlpv_error *err)
{
    return mlpv_lpvctrl_write_header_as(dir, "controller.h", source, c, MLPV_LPVCTRL_PREFIX, err);
}

mlpv_status mlpv_lpvctrl_write_header_as(const char *dir, const char *name, const char *source,
                                         const mlpv_lpvctrl *c, const char *prefix, mlpv_error *err)
{
    if (!dir || !name || !c || !c->param || c->nparams < 1 || c->nparams > MLPV_LPVSYS_MAX_PARAMS)
        return MLPV_FAIL(err, MLPV_EINVAL, "controller.h: bad arguments");
    if (!mlpv_lpvctrl_prefix_valid(prefix))
        return MLPV_FAIL(err, MLPV_EINVAL, "controller.h: the prefix is not a valid name (%s)", MLPV_LPVCTRL_PREFIX_RULE);
    header_names nm;
    size_t len = strlen(prefix);
    for (size_t i = 0; i <= len; i++)
        nm.lo[i] = prefix[i], nm.up[i] = (char)(prefix[i] >= 'a' && prefix[i] <= 'z' ? prefix[i] - 'a' + 'A' : prefix[i]);
    size_t N = (size_t)c->npoints, na = (size_t)c->nk * c->nk, nb = (size_t)c->nk * c->ny;
    size_t nc = (size_t)c->nu * c->nk, nd = (size_t)c->nu * c->ny, nr = c->A_rate ? N * c->nparams * na : 0;
    if (!all_finite(c->A, N * na) || !all_finite(c->B, N * nb) || !all_finite(c->C, N * nc) ||
        !all_finite(c->D, N * nd) || (nr && !all_finite(c->A_rate, nr)))
        return MLPV_FAIL(err, MLPV_EINVAL, "controller.h: the controller has an entry that is not finite");
    mlpv__afile a;
    mlpv_status st = mlpv__afile_open(&a, dir, name, err);
    if (st) return st;
    FILE *f = a.f;
    fputs("/* LPV controller written by mlpv synthesize (mlpv/lpvctrl.h) for the plant in\n * ", f);
    mlpv__c_comment_text(f, source ? source : "");
    code(f, &nm, "\n *   x_K' = (A + sum_i rate[i] A_rate_i) x_K + B y,   u = C x_K + D y\n"
          " * lpvctrl_eval(rho, rate, A, B, C, D) fills the column-major matrices at rho (and rho' =\n"
          " * rate, NULL: 0): multilinear between the grid values, clamped outside the grid. Any\n"
          " * output may be NULL. Parameters (rho[i], first slowest in the tables):\n");
    for (int i = 0; i < c->nparams; i++) {
        fprintf(f, " *   rho[%d] ", i);
        mlpv__c_comment_text(f, c->param[i].name);
        fprintf(f, ": %d values from %.17g to %.17g\n", c->param[i].count, c->param[i].values[0],
                c->param[i].values[c->param[i].count - 1]);
    }
    names(f, "inputs y", c->yname, c->ny);
    names(f, "outputs u", c->uname, c->nu);
    code(f, &nm, " * Define the function in one translation unit: include this header once. */\n"
          "#ifndef LPVCTRL_CONTROLLER_H\n#define LPVCTRL_CONTROLLER_H\n\n");
    codef(f, &nm, "#define LPVCTRL_NPARAMS %d\n#define LPVCTRL_NPOINTS %d\n#define LPVCTRL_NK %d\n"
               "#define LPVCTRL_NY %d\n#define LPVCTRL_NU %d\n#define LPVCTRL_RATE_DEPENDENT %d\n\n",
            c->nparams, c->npoints, c->nk, c->ny, c->nu, c->A_rate ? 1 : 0);
    code(f, &nm, "static const int lpvctrl_count[LPVCTRL_NPARAMS] = {");
    for (int i = 0; i < c->nparams; i++) fprintf(f, "%s%d", i ? ", " : "", c->param[i].count);
    code(f, &nm, "};\nstatic const int lpvctrl_offset[LPVCTRL_NPARAMS] = {");
    for (int i = 0, off = 0; i < c->nparams; off += c->param[i].count, i++) fprintf(f, "%s%d", i ? ", " : "", off);
    fputs("};\n", f);
    code(f, &nm, "static const double lpvctrl_values[] = {");
    for (int i = 0, e = 0; i < c->nparams; i++)
        for (int j = 0; j < c->param[i].count; j++, e++)
            fprintf(f, "%s%s%.17g", e ? "," : "", e % 4 ? " " : "\n    ", c->param[i].values[j]);
    fputs("\n};\n/* per point k, column-major: A + k nk nk, B + k nk ny, C + k nu nk, D + k nu ny,\n"
          " * A_rate + (k nparams + i) nk nk */\n", f);
    put_array(f, &nm, "double", "A", c->A, N * na);
    put_array(f, &nm, "double", "B", c->B, N * nb);
    put_array(f, &nm, "double", "C", c->C, N * nc);
    put_array(f, &nm, "double", "D", c->D, N * nd);
    put_array(f, &nm, "double", "A_rate", c->A_rate, nr);
    fputc('\n', f);
    code(f, &nm, body);
    return mlpv__afile_commit(&a, err);
}
