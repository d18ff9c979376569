/* A gain schedule written as CSV, JSON or a self-contained C header (what an actuator's
 * firmware would run), atomically (mlpv/synth.h). */
#include "mlpv/report.h"
#include "afile.h"
#include "c_comment.h"
#include "mlpv/synth.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The table is written only when every name is a gain name and every number finite. */
static mlpv_status check_schedule(const mlpv_schedule *s, mlpv_error *err)
{
    if (s->nknots < 1 || s->nknots > MLPV_SYNTH_MAX_KNOTS || s->ngain < 1 ||
        s->ngain > MLPV_SYNTH_MAX_PARAMS)
        return MLPV_FAIL(err, MLPV_EINVAL, "schedule: %d knots and %d gains", s->nknots, s->ngain);
    for (int g = 0; g < s->ngain; g++)
        if (!mlpv_schedule_name_valid(s->gain[g]))
            return MLPV_FAIL(err, MLPV_EINVAL, "schedule: gain %d: not a gain name", g + 1);
    for (int j = 0; j < s->nknots; j++) {
        if (!isfinite(s->knots[j]) || (j > 0 && !(s->knots[j] > s->knots[j - 1])))
            return MLPV_FAIL(err, MLPV_EINVAL, "schedule: knot %d is not finite and ascending", j + 1);
        for (int g = 0; g < s->ngain; g++)
            if (!isfinite(s->values[(size_t)j * s->ngain + g]))
                return MLPV_FAIL(err, MLPV_EINVAL, "schedule: %s at knot %g is not finite", s->gain[g],
                                 s->knots[j]);
    }
    return MLPV_OK;
}

static const char *ext(const char *file)
{
    const char *dot = strrchr(file, '.'), *sl = strrchr(file, '/');
    return dot && (!sl || dot > sl) ? dot + 1 : "";
}

/* Each format escapes its strings itself, although check_schedule admits only gain names:
 * the writers stay safe if that rule is ever widened. */
static void csv_field(FILE *f, const char *t)
{
    if (!strpbrk(t, ",\"\r\n")) {
        fputs(t, f);
        return;
    }
    fputc('"', f);
    for (; *t; t++)
        if (*t == '"') fputs("\"\"", f);
        else fputc(*t, f);
    fputc('"', f);
}

static void json_string(FILE *f, const char *t)
{
    fputc('"', f);
    for (const unsigned char *c = (const unsigned char *)t; *c; c++)
        if (*c == '"' || *c == '\\') fprintf(f, "\\%c", *c);
        else if (*c < 0x20) fprintf(f, "\\u%04x", *c);
        else fputc(*c, f);
    fputc('"', f);
}

static void write_csv(FILE *f, const mlpv_schedule *s)
{
    fprintf(f, "position");
    for (int g = 0; g < s->ngain; g++) fputc(',', f), csv_field(f, s->gain[g]);
    fprintf(f, "\n");
    for (int j = 0; j < s->nknots; j++) {
        fprintf(f, "%.17g", s->knots[j]);
        for (int g = 0; g < s->ngain; g++) fprintf(f, ",%.17g", s->values[(size_t)j * s->ngain + g]);
        fprintf(f, "\n");
    }
}

static void write_json(FILE *f, const mlpv_schedule *s)
{
    fprintf(f, "{\n  \"knots\": [");
    for (int j = 0; j < s->nknots; j++) fprintf(f, "%s%.17g", j ? ", " : "", s->knots[j]);
    fprintf(f, "],\n  \"names\": [");
    for (int g = 0; g < s->ngain; g++) fputs(g ? ", " : "", f), json_string(f, s->gain[g]);
    fprintf(f, "],\n  \"values\": [");
    for (int j = 0; j < s->nknots; j++) {
        fprintf(f, "%s\n    [", j ? "," : "");
        for (int g = 0; g < s->ngain; g++) fprintf(f, "%s%.17g", g ? ", " : "", s->values[(size_t)j * s->ngain + g]);
        fprintf(f, "]");
    }
    fprintf(f, "\n  ]\n}\n");
}

static int lower_is(const char *t, const char *pre)
{
    for (; *pre; t++, pre++)
        if (!*t || (*t | 0x20) != *pre) return 0;
    return 1;
}

void mlpv_schedule_symbol_from(const char *text, char *symbol)
{
    char buf[MLPV_SYNTH_NAME - 20]; /* room for "my_" before and "_schedule_knots" after */
    size_t n = 0, max = sizeof buf - 1;
    for (const char *c = text ? text : ""; *c && n < max; c++) {
        int ok = (*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9');
        buf[n++] = ok ? *c : '_';
    }
    buf[n] = '\0';
    const char *pre = !n ? "" : (buf[0] >= '0' && buf[0] <= '9') || buf[0] == '_' ? "s" : lower_is(buf, "mlpv") ? "my_" : "";
    snprintf(symbol, MLPV_SYNTH_NAME, "%s%s", pre, n ? buf : "gain");
}

int mlpv_schedule_symbol_valid(const char *symbol)
{
    size_t n = symbol ? strlen(symbol) : 0;
    if (n == 0 || n >= MLPV_SYNTH_NAME - 16 || lower_is(symbol, "mlpv")) return 0;
    if ((symbol[0] >= '0' && symbol[0] <= '9') || symbol[0] == '_') return 0;
    for (const char *c = symbol; *c; c++)
        if (!((*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') || *c == '_'))
            return 0;
    return 1;
}

/* A header with the table and the interpolation: include it in exactly one C file. Its
 * names carry the schedule's own prefix, so it links beside libmlpv and beside the header
 * of another schedule. */
static void write_header(FILE *f, const mlpv_schedule *s)
{
    char sym[MLPV_SYNTH_NAME], up[MLPV_SYNTH_NAME];
    if (mlpv_schedule_symbol_valid(s->symbol)) snprintf(sym, sizeof sym, "%s", s->symbol);
    else mlpv_schedule_symbol_from(s->symbol, sym);
    size_t i = 0;
    for (; sym[i]; i++) up[i] = (sym[i] >= 'a' && sym[i] <= 'z') ? (char)(sym[i] - 32) : sym[i];
    up[i] = '\0';
    fprintf(f, "/* Gain schedule exported by mlpv: gains at the vehicle's front-contact position\n"
               " * (m), linear between the knots, constant outside. Gains, in order:\n");
    for (int g = 0; g < s->ngain; g++) {
        fprintf(f, " *   gains[%d]  ", g);
        mlpv__c_comment_text(f, s->gain[g]);
        fputc('\n', f);
    }
    fprintf(f, " * Define the function in one translation unit: include this header once. */\n"
               "#ifndef %s_SCHEDULE_H\n#define %s_SCHEDULE_H\n\n"
               "#define %s_SCHEDULE_NKNOTS %d\n#define %s_SCHEDULE_NGAINS %d\n\n",
            up, up, up, s->nknots, up, s->ngain);
    fprintf(f, "static const double %s_schedule_knots[%s_SCHEDULE_NKNOTS] = {", sym, up);
    for (int j = 0; j < s->nknots; j++) fprintf(f, "%s%.17g", j ? ", " : "", s->knots[j]);
    fprintf(f, "};\n\nstatic const double %s_schedule_values[%s_SCHEDULE_NKNOTS][%s_SCHEDULE_NGAINS] = {",
            sym, up, up);
    for (int j = 0; j < s->nknots; j++) {
        fprintf(f, "%s\n    {", j ? "," : "");
        for (int g = 0; g < s->ngain; g++) fprintf(f, "%s%.17g", g ? ", " : "", s->values[(size_t)j * s->ngain + g]);
        fprintf(f, "}");
    }
    const char *tmpl = "\n};\n\n"
                       "void \001_schedule_eval(double position, double *gains);\n\n"
                       "void \001_schedule_eval(double position, double *gains)\n{\n"
                       "    int j = 0, n = \002_SCHEDULE_NKNOTS;\n"
                       "    double f = 0;\n"
                       "    if (!(position > \001_schedule_knots[0])) {\n"
                       "        j = 0; /* before the first knot (and NaN): the first row */\n"
                       "    } else if (position >= \001_schedule_knots[n - 1]) {\n"
                       "        j = n - 1;\n"
                       "    } else {\n"
                       "        while (position >= \001_schedule_knots[j + 1]) j++;\n"
                       "        f = (position - \001_schedule_knots[j]) /\n"
                       "            (\001_schedule_knots[j + 1] - \001_schedule_knots[j]);\n"
                       "    }\n"
                       "    for (int g = 0; g < \002_SCHEDULE_NGAINS; g++) {\n"
                       "        double a = \001_schedule_values[j][g];\n"
                       "        double b = f > 0 ? \001_schedule_values[j + 1][g] : a;\n"
                       "        gains[g] = a + f * (b - a);\n"
                       "    }\n"
                       "}\n\n#endif\n";
    for (const char *c = tmpl; *c; c++) /* \\1: the prefix, \\2: its upper case */
        if (*c == '\001') fputs(sym, f);
        else if (*c == '\002') fputs(up, f);
        else fputc(*c, f);
}

mlpv_status mlpv_schedule_write(const mlpv_schedule *s, const char *file, mlpv_error *err)
{
    if (!s || !file || s->nknots < 1) return MLPV_FAIL(err, MLPV_EINVAL, "no schedule or file");
    mlpv_status st = check_schedule(s, err);
    if (st) return st;
    const char *e = ext(file);
    int kind = !strcmp(e, "csv") ? 0 : !strcmp(e, "json") ? 1 : !strcmp(e, "h") ? 2 : -1;
    if (kind < 0)
        return MLPV_FAIL(err, MLPV_EINVAL, "'%s': the schedule file must end in .csv, .json or .h", file);
    char dir[1024], name[256];
    const char *sl = strrchr(file, '/');
    int nd = sl ? snprintf(dir, sizeof dir, "%.*s", (int)(sl - file) ? (int)(sl - file) : 1, file)
                : snprintf(dir, sizeof dir, ".");
    int nn = snprintf(name, sizeof name, "%s", sl ? sl + 1 : file);
    if (nd < 0 || nn < 0 || (size_t)nd >= sizeof dir || (size_t)nn >= sizeof name)
        return MLPV_FAIL(err, MLPV_EINVAL, "schedule file name is too long");
    if ((st = mlpv_report_mkdir(dir, err))) return st;
    mlpv__afile f;
    if ((st = mlpv__afile_open(&f, dir, name, err))) return st;
    if (kind == 0) write_csv(f.f, s);
    else if (kind == 1) write_json(f.f, s);
    else write_header(f.f, s);
    return mlpv__afile_commit(&f, err);
}

