/* gnuplot scripts for the simulation plots, run through a pipe. */
#include "mlpv/plot.h"

#include "mlpv/report.h"

#include <errno.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

int mlpv_plot_gnuplot_available(void)
{
    return system("command -v gnuplot >/dev/null 2>&1") == 0;
}

/* A growing string; on allocation failure `bad` is set and appends are ignored. */
typedef struct {
    char *s;
    size_t n, cap;
    int bad;
} sbuf;

static void sb_printf(sbuf *b, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

static void sb_printf(sbuf *b, const char *fmt, ...)
{
    if (b->bad) return;
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        int k = vsnprintf(b->s ? b->s + b->n : NULL, b->s ? b->cap - b->n : 0, fmt, ap);
        va_end(ap);
        if (k < 0) {
            b->bad = 1;
            return;
        }
        if (b->s && b->n + (size_t)k < b->cap) {
            b->n += (size_t)k;
            return;
        }
        size_t cap = b->cap ? b->cap : 4096;
        while (cap <= b->n + (size_t)k)
            cap *= 2;
        char *t = realloc(b->s, cap);
        if (!t) {
            b->bad = 1;
            return;
        }
        b->s = t, b->cap = cap;
    }
}

/* A gnuplot double-quoted string body: escape \ and ". */
static void sb_gpstring(sbuf *b, const char *text)
{
    sb_printf(b, "\"");
    for (const char *c = text ? text : ""; *c; c++) {
        if (*c == '"' || *c == '\\')
            sb_printf(b, "\\%c", *c);
        else if (*c == '\n')
            sb_printf(b, " ");
        else
            sb_printf(b, "%c", *c);
    }
    sb_printf(b, "\"");
}

void mlpv_plot_preamble(char *buf, size_t size, const char *png_name, int width, int height)
{
    snprintf(buf, size,
             "if (!exists(\"outfile\")) outfile = \"%s\"\n"
             "if (strstrt(GPVAL_TERMINALS, \"pngcairo\") > 0) {\n"
             "    set terminal pngcairo size %d,%d noenhanced font \",10\"\n"
             "} else {\n"
             "    set terminal png size %d,%d noenhanced\n"
             "}\n"
             "set output outfile\n"
             "set datafile separator \",\"\n",
             png_name, width, height, width, height);
}

/* Single-quote a word for /bin/sh. */
static void sb_shquote(sbuf *b, const char *w)
{
    sb_printf(b, "'");
    for (const char *c = w; *c; c++) {
        if (*c == '\'')
            sb_printf(b, "'\\''");
        else
            sb_printf(b, "%c", *c);
    }
    sb_printf(b, "'");
}

/* Run `gnuplot -e "outfile='TMP'" script` in dir; rename TMP onto png on success. */
static mlpv_status run_gnuplot(const char *dir, const char *script, const char *png,
                               mlpv_error *err)
{
    mlpv_status s = MLPV_OK;
    char tmp[1200], final[1200], out[400] = "";
    sbuf cmd = {0};
    FILE *pipe = NULL;
    int n1 = snprintf(tmp, sizeof tmp, "%s/.%s.tmp.XXXXXX", dir, png);
    int n2 = snprintf(final, sizeof final, "%s/%s", dir, png);
    if (n1 < 0 || n2 < 0 || (size_t)n1 >= sizeof tmp || (size_t)n2 >= sizeof final)
        return MLPV_FAIL(err, MLPV_EINVAL, "output path is too long");
    int fd = mkstemp(tmp);
    if (fd < 0) return MLPV_FAIL(err, MLPV_EIO, "cannot create %s: %s", final, strerror(errno));
    (void)fchmod(fd, 0644);
    close(fd);
    const char *base = strrchr(tmp, '/') + 1; /* mkstemp letters: safe inside quotes */
    sb_printf(&cmd, "cd ");
    sb_shquote(&cmd, dir);
    sb_printf(&cmd, " && gnuplot -e \"outfile='%s'\" ", base);
    sb_shquote(&cmd, script);
    sb_printf(&cmd, " 2>&1");
    if (cmd.bad) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "gnuplot command");
        goto done;
    }
    fflush(NULL);
    pipe = popen(cmd.s, "r");
    if (!pipe) {
        s = MLPV_FAIL(err, MLPV_EIO, "cannot run gnuplot: %s", strerror(errno));
        goto done;
    }
    size_t used = 0;
    char line[256];
    while (fgets(line, sizeof line, pipe)) { /* keep the first messages for the error */
        size_t k = strlen(line);
        if (used + k < sizeof out) memcpy(out + used, line, k + 1), used += k;
    }
    int rc = pclose(pipe);
    pipe = NULL;
    if (rc != 0) {
        while (used > 0 && (out[used - 1] == '\n' || out[used - 1] == ' '))
            out[--used] = '\0';
        for (char *c = out; *c; c++)
            if (*c == '\n') *c = ' ';
        s = MLPV_FAIL(err, MLPV_EIO, "gnuplot %s failed (status %d)%s%s", script,
                      WIFEXITED(rc) ? WEXITSTATUS(rc) : rc, out[0] ? ": " : "", out);
        goto done;
    }
    if (rename(tmp, final) != 0) {
        s = MLPV_FAIL(err, MLPV_EIO, "cannot rename onto %s: %s", final, strerror(errno));
        goto done;
    }
    tmp[0] = '\0';
done:
    if (tmp[0]) unlink(tmp);
    free(cmd.s);
    return s;
}

mlpv_status mlpv_plot_script(const char *dir, const char *script_name, const char *text,
                             const char *png_name, int run, mlpv_error *err)
{
    if (!dir || !script_name || !text || !png_name)
        return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    mlpv_status s = mlpv_report_write_text(dir, script_name, text, err);
    if (s || !run) return s;
    return run_gnuplot(dir, script_name, png_name, err);
}

/* Column numbers (1-based) of simulate.csv, as written by mlpv_report_simulate_csv. */
static int col_w(int i)
{
    return 2 + i;
}
static int col_W(int np, int j)
{
    return 2 + np + j;
}
static int col_pos(int np, int m, int j)
{
    return 2 + np + m + 2 * np + j;
}

mlpv_status mlpv_plot_simulate(const char *dir, const char *title, const mlpv_plant *p,
                               const mlpv_sim_result *res, int run, mlpv_error *err)
{
    if (!dir || !p || !res) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    int np = res->npoints, m = res->ncontacts;
    double T = res->t[res->nt - 1], L = p->cont->length;
    char pre[1024];
    sbuf b = {0};
    mlpv_status s = MLPV_OK;

    mlpv_plot_preamble(pre, sizeof pre, "simulate.png", 1000, 800);
    sb_printf(
        &b,
        "# Drawn by mlpv: bridge deflection above, contact forces below.\n"
        "# Reads simulate.csv in this directory; restyle and rerun with: gnuplot simulate.gp\n%s",
        pre);
    sb_printf(&b, "set multiplot layout 2,1 title ");
    sb_gpstring(&b, title);
    sb_printf(&b,
              "\nset grid\nset key outside right top\nset lmargin 12\nset rmargin 16\n"
              "set xrange [0:%.10g]\n",
              T);
    sb_printf(&b, "set ylabel \"deflection w (mm, down +)\"\nset format x \"\"\n");
    if (np > 0)
        sb_printf(&b,
                  "plot for [i=%d:%d] \"simulate.csv\" using 1:(1000*column(i)) with lines lw 1.5 "
                  "title columnhead(i)\n",
                  col_w(0), col_w(np - 1));
    else
        sb_printf(&b, "plot 0 notitle\n");
    sb_printf(&b,
              "set format x \"%%g\"\nset xlabel \"t (s)\"\nset ylabel \"contact force W (kN)\"\n");
    if (m > 0)
        sb_printf(&b,
                  "plot for [i=%d:%d] \"simulate.csv\" using 1:(column(i)/1000) with lines lw 1.2 "
                  "title columnhead(i)\n",
                  col_W(np, 0), col_W(np, m - 1));
    else
        sb_printf(&b, "plot 0 notitle\n");
    sb_printf(&b, "unset multiplot\n");
    if (b.bad) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "plot script");
        goto done;
    }
    if ((s = mlpv_plot_script(dir, "simulate.gp", b.s, "simulate.png", run, err))) goto done;

    b.n = 0;
    mlpv_plot_preamble(pre, sizeof pre, "positions.png", 900, 600);
    sb_printf(
        &b,
        "# Drawn by mlpv: contact positions against time; the span 0..L is shaded,\n"
        "# the output points are dashed. Reads simulate.csv; rerun with: gnuplot positions.gp\n%s",
        pre);
    sb_printf(&b, "set title ");
    sb_gpstring(&b, title);
    sb_printf(&b,
              "\nset grid\nset key outside right top\nset xlabel \"t (s)\"\n"
              "set ylabel \"contact position x (m)\"\nset xrange [0:%.10g]\n"
              "set object 1 rectangle from graph 0, first 0 to graph 1, first %.10g "
              "fillcolor rgb \"#dde8f4\" fillstyle solid 1.0 noborder behind\n"
              "set label 1 \"span 0..%g m\" at graph 0.02, first %.10g offset 0,-1\n",
              T, L, L, L);
    for (int i = 0; i < np; i++)
        sb_printf(&b,
                  "set arrow from graph 0, first %.10g to graph 1, first %.10g nohead dashtype 2 "
                  "lc rgb \"#808080\"\n",
                  res->points[i], res->points[i]);
    if (m > 0)
        sb_printf(
            &b,
            "plot for [i=%d:%d] \"simulate.csv\" using 1:i with lines lw 1.5 title columnhead(i)\n",
            col_pos(np, m, 0), col_pos(np, m, m - 1));
    else
        sb_printf(&b, "plot 0 notitle\n");
    if (b.bad) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "plot script");
        goto done;
    }
    s = mlpv_plot_script(dir, "positions.gp", b.s, "positions.png", run, err);
done:
    free(b.s);
    return s;
}
