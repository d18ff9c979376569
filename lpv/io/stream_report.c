/* stream.csv and the resonance-curve plot (mlpv/stream.h). */
#include "mlpv/stream.h"

#include "mlpv/plot.h"
#include "mlpv/report.h"
#include "afile.h"

#include "gpbuf.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* %.10g, with inf / -inf / nan spelled the same on every C library (as analyze.csv). */
static void put(FILE *f, const char *sep, double x)
{
    if (isnan(x))
        fprintf(f, "%snan", sep);
    else if (isinf(x))
        fprintf(f, "%s%s", sep, x > 0 ? "inf" : "-inf");
    else
        fprintf(f, "%s%.10g", sep, x);
}

static void label(char *buf, size_t size, const mlpv_stream_result *r, const char *const *labels,
                  int k)
{
    if (labels && labels[k])
        snprintf(buf, size, "%s", labels[k]);
    else
        mlpv__report_point_label(buf, size, "w", r->points[k]);
}

mlpv_status mlpv_stream_write_csv(const char *dir, const mlpv_stream_result *r,
                                  const char *const *labels, mlpv_error *err)
{
    if (!dir || !r || r->nspeeds < 1) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    mlpv__afile a;
    mlpv_status s = mlpv__afile_open(&a, dir, "stream.csv", err);
    if (s) return s;
    fprintf(a.f, "speed,period,max_multiplier");
    for (int k = 0; k < r->npoints; k++) {
        char lab[64];
        label(lab, sizeof lab, r, labels, k);
        fprintf(a.f, ",peak_%s", lab);
    }
    fprintf(a.f, ",vehicles,steps,halving_change\n");
    for (int i = 0; i < r->nspeeds; i++) {
        put(a.f, "", r->speed[i]);
        put(a.f, ",", r->period[i]);
        put(a.f, ",", r->max_multiplier[i]);
        for (int k = 0; k < r->npoints; k++)
            put(a.f, ",", r->peak[(size_t)i * r->npoints + k]);
        fprintf(a.f, ",%d,%d", r->nveh, r->steps[i]);
        put(a.f, ",", r->change[i]);
        fputc('\n', a.f);
    }
    return mlpv__afile_commit(&a, err);
}


mlpv_status mlpv_stream_plot(const char *dir, const char *title, const mlpv_stream_result *r,
                             const char *const *labels, int run, mlpv_error *err)
{
    if (!dir || !r || r->nspeeds < 1) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < r->nspeeds; i++)
        lo = fmin(lo, r->speed[i]), hi = fmax(hi, r->speed[i]);
    if (!(hi > lo)) lo *= 0.9, hi *= 1.1; /* one speed: a window around it */
    char t[160];
    mlpv_gpbuf b = {0};
    mlpv__gp(&b,
       "# Drawn by mlpv: the periodic stream's resonance curve (peak deflection of the periodic\n"
       "# steady state against speed) and its largest Floquet multiplier. Reads stream.csv;\n"
       "# restyle and rerun inside this folder with: gnuplot stream.gp\n");
    mlpv__gp_preamble(&b, "stream.png", 1000, 650);
    snprintf(t, sizeof t, "%sstream every %g m: K = %d vehicles on the span at once",
             title && title[0] ? ": " : "", r->spacing, r->nveh);
    mlpv__gp(&b, "set title ");
    mlpv__gp_string2(&b, title, t);
    mlpv__gp(&b,
       "\nset grid\nset key outside right top\nset lmargin 12\nset rmargin 30\n"
       "set xrange [%.10g:%.10g]\nset xlabel \"speed v (m/s)\"\n"
       "set x2range [%.10g:%.10g]\nset x2tics\nset x2label \"passing frequency v / spacing (Hz)\"\n"
       "set ylabel \"peak deflection of the steady state (mm, down +)\"\n"
       "set y2label \"largest Floquet multiplier |mu|\"\nset y2tics\nset ytics nomirror\n",
       lo, hi, lo / r->spacing, hi / r->spacing);
    /* quasi-resonance: v / spacing = f1 / j */
    for (int j = 1, a = 1; j <= 3; j++) {
        double v = r->spacing * r->f1 / j;
        if (!(v >= lo && v <= hi)) continue;
        mlpv__gp(&b,
           "set arrow %d from first %.10g, graph 0 to first %.10g, graph 1 nohead dt 2 lc rgb "
           "\"gray40\"\nset label %d \"v/s = f1%s\" at first %.10g, graph 0.96 left offset "
           "0.5,0 tc rgb \"gray40\"\n",
           a, v, v, a, j == 1 ? "" : (j == 2 ? "/2" : "/3"), v);
        a++;
    }
    mlpv__gp(&b, "plot ");
    for (int k = 0; k < r->npoints; k++) {
        char lab[64];
        label(lab, sizeof lab, r, labels, k);
        mlpv__gp(&b,
           "\"stream.csv\" skip 1 using 1:($%d*1000) axes x1y1 with linespoints pt 7 ps 0.6 lw 2 "
           "title ",
           4 + k);
        char peak[80];
        snprintf(peak, sizeof peak, "peak %s", lab);
        mlpv__gp_string(&b, peak);
        mlpv__gp(&b, ", \\\n     ");
    }
    mlpv__gp(&b, "\"stream.csv\" skip 1 using 1:3 axes x1y2 with lines dt 3 lw 2 lc rgb \"black\" title "
           "\"max |multiplier|\"\n");
    mlpv_status s = b.bad ? MLPV_FAIL(err, MLPV_ENOMEM, "stream.gp")
                          : mlpv_plot_script(dir, "stream.gp", b.s, "stream.png", run, err);
    free(b.s);
    return s;
}
