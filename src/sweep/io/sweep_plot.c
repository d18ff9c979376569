/* The sweep's plots (SPEC "Parametric studies"). sweep.gp -> sweep.png: one panel per key
 * metric against the first axis, a line per value of the second (a legend up to
 * FEW_CURVES values, else coloured by the value); with Monte Carlo the draws as points and
 * their mean as a line; with no axis a histogram per metric. With two numeric axes in
 * product, sweep_map.gp -> sweep_map.png: the main metric over both (DAF; worst_abscissa
 * on a palette whose white is 0), each cell at its axis values.
 *
 * The scripts read numbers only, from sweep.dat and sweep_map.dat written beside them (a
 * string value holding a quote would shift gnuplot's columns of sweep.csv), and can be
 * restyled and rerun in DIR. Every string that reaches a script (name, keys, values) goes
 * through mlpv__gp_string. */
#include "sweep_io.h"

#include "afile.h"
#include "gpbuf.h"
#include "util.h"

#include "mlpv/plot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define FEW_CURVES 8 /* up to this many values of the second axis: a line each, a legend */
#define MAX_PANELS 6
#define MAX_TICS 24 /* labels of a text axis */
#define VIRIDIS "(0 '#440154', 0.25 '#3b528b', 0.5 '#21918c', 0.75 '#5ec962', 1 '#d8c21a')"

/* Where the cases sit: case k has index (k / stride[a]) % count on axis a. */
typedef struct {
    const mlpv__sweep_table *t;
    const mlpv_scenario *sc;
    const mlpv_scenario_sweep *sp;
    int naxes; /* axes that vary on their own: 0, 1 (one axis, or zip) or more */
    long mc;   /* draws per grid case (1: no Monte Carlo) */
    long stride[MLPV_SWEEP_MAX_AXES];
    int numeric[2], logs[2]; /* axes 0 and 1: every value a number; geometric spacing */
} shape;

/* Case k is drawn against the first two axes: the later ones are at their first value. */
static int drawn(const shape *s, long k)
{
    return s->naxes <= 2 || k % s->stride[1] < s->mc;
}

/* A panel: metric m (column col of sweep.dat) times scale. */
typedef struct {
    int m, col;
    double scale;
    char label[80];
    int log, zero; /* a log y axis (norms over more than a decade); a dashed line at 0 */
    int finite;    /* some computed case has a finite value */
} panel;

static int numeric_axis(const mlpv_sweep_axis *a)
{
    for (int i = 0; i < a->count; i++)
        if (!isfinite(a->num[i])) return 0;
    return 1;
}

/* A "spacing": "log" range, or values given as three or more positive numbers in a
 * constant ratio. */
static int log_axis(const mlpv_sweep_axis *a)
{
    if (a->log) return 1;
    if (a->count < 3 || !numeric_axis(a)) return 0;
    for (int i = 0; i < a->count; i++)
        if (!(a->num[i] > 0)) return 0;
    double r = a->num[1] / a->num[0];
    if (fabs(r - 1) < 1e-9) return 0;
    for (int i = 1; i + 1 < a->count; i++)
        if (fabs(a->num[i + 1] / a->num[i] / r - 1) > 1e-6) return 0;
    return 1;
}

/* A value as shown: a number's text, a JSON string's characters (escapes decoded, \\u as
 * '?'; gnuplot strings get no control character anyway). */
static const char *shown(const char *json, char *buf, size_t size)
{
    size_t n = strlen(json), o = 0;
    if (n < 2 || json[0] != '"') return json;
    for (size_t i = 1; i + 1 < n && o + 1 < size; i++) {
        char c = json[i];
        if (c == '\\' && i + 2 < n) {
            c = json[++i];
            if (c == 'u')
                c = '?', i = i + 4 < n - 1 ? i + 4 : n - 2;
            else if (strchr("bfnrt", c))
                c = ' ';
        }
        buf[o++] = c;
    }
    buf[o] = '\0';
    return buf;
}

static int metric_index(const mlpv_sweep *sw, const char *name)
{
    for (int i = 0; i < mlpv_sweep_nmetrics(sw); i++)
        if (!strcmp(mlpv_sweep_metric_name(sw, i), name)) return i;
    return -1;
}

/* The max_w@X whose X is nearest midspan. */
static int midspan_metric(const shape *s)
{
    const mlpv_sweep *sw = s->t->sw;
    double half = s->sc->plant ? s->sc->plant->cont->length / 2 : 0, best = INFINITY;
    int k = -1;
    for (int i = 0; i < mlpv_sweep_nmetrics(sw); i++) {
        const char *n = mlpv_sweep_metric_name(sw, i);
        if (strncmp(n, "max_w@", 6)) continue;
        double d = fabs(strtod(n + 6, NULL) - half);
        if (d < best) best = d, k = i;
    }
    return k;
}

static int add_panel(const shape *s, panel *p, int np, int m, double scale, const char *unit)
{
    const mlpv__sweep_table *t = s->t;
    if (m < 0 || np >= MAX_PANELS) return np;
    panel *q = &p[np];
    memset(q, 0, sizeof *q);
    q->m = m, q->col = 6 + m, q->scale = scale; /* in sweep.dat */
    const char *name = mlpv_sweep_metric_name(t->sw, m);
    snprintf(q->label, sizeof q->label, "%s%s", name, unit);
    int computed = 0, infinite = 0;
    double lo = INFINITY, hi = -INFINITY;
    for (long k = 0; k < t->ncases; k++) {
        double v = t->metric[(size_t)k * t->nmetrics + m];
        if (!t->ok[k] || isnan(v)) continue;
        computed = 1;
        if (!drawn(s, k)) continue;
        if (!isfinite(v)) {
            infinite = 1;
            continue;
        }
        q->finite = 1, lo = fmin(lo, v), hi = fmax(hi, v);
    }
    if (!computed && t->nok > 0) return np; /* not computed (a norm not asked for) */
    if (infinite) snprintf(q->label, sizeof q->label, "%s%s (infinite: gaps)", name, unit);
    q->log = !strncmp(name, "max_h", 5) && lo > 0 && hi > 10 * lo; /* norms over decades */
    q->zero = !strcmp(name, "worst_abscissa");
    return np + 1;
}

static int panels(const shape *s, panel *p)
{
    const mlpv_sweep *sw = s->t->sw;
    int n = 0;
    if (s->sp->task == MLPV_SWEEP_ANALYZE) {
        n = add_panel(s, p, n, metric_index(sw, "worst_abscissa"), 1, " (1/s)");
        n = add_panel(s, p, n, metric_index(sw, "min_damping"), 1, "");
        n = add_panel(s, p, n, metric_index(sw, "max_h2"), 1, "");
        return add_panel(s, p, n, metric_index(sw, "max_hinf"), 1, "");
    }
    n = add_panel(s, p, n, midspan_metric(s), 1000, " (mm)");
    n = add_panel(s, p, n, metric_index(sw, "DAF"), 1, "");
    n = add_panel(s, p, n, metric_index(sw, "max_dynamic_force"), 1e-3, " (kN)");
    n = add_panel(s, p, n, metric_index(sw, "min_contact_force"), 1e-3, " (kN)");
    int lift = metric_index(sw, "liftoffs");
    for (long k = 0; lift >= 0 && k < s->t->ncases; k++)
        if (s->t->ok[k] && s->t->metric[(size_t)k * s->t->nmetrics + lift] > 0)
            return add_panel(s, p, n, lift, 1, "");
    return n;
}

static void set_shape(shape *s, const mlpv__sweep_table *t)
{
    memset(s, 0, sizeof *s);
    s->t = t, s->sc = mlpv_sweep_scenario(t->sw), s->sp = &s->sc->sweep;
    const mlpv_scenario_sweep *sp = s->sp;
    s->mc = sp->mc_count > 0 ? sp->mc_count : 1;
    s->naxes = sp->zip && sp->naxes > 1 ? 1 : sp->naxes;
    long stride = s->mc;
    for (int a = s->naxes - 1; a >= 0; a--)
        s->stride[a] = stride, stride *= sp->axes[a].count;
    for (int a = 0; a < 2 && a < s->naxes; a++)
        s->numeric[a] = numeric_axis(&sp->axes[a]), s->logs[a] = log_axis(&sp->axes[a]);
}

/* sweep.dat: a row per case in case order: case, x (the first axis's value, or its index
 * for text), c (the second's, likewise), j (its index), drawn, then every metric of
 * sweep.csv (empty: not computed, failed or infinite). */
static mlpv_status write_data(const char *dir, const shape *s, mlpv_error *err)
{
    const mlpv__sweep_table *t = s->t;
    const mlpv_sweep_axis *a = s->sp->axes;
    mlpv__afile f;
    mlpv_status st = mlpv__afile_open(&f, dir, "sweep.dat", err);
    if (st) return st;
    fprintf(f.f, "# case,x,c,j,drawn");
    for (int m = 0; m < t->nmetrics; m++)
        fprintf(f.f, ",%s", mlpv_sweep_metric_name(t->sw, m));
    fprintf(f.f, "\n");
    char num[40];
    for (long k = 0; k < t->ncases; k++) {
        long i = s->naxes ? (k / s->stride[0]) % a[0].count : 0;
        long j = s->naxes > 1 ? (k / s->stride[1]) % a[1].count : 0;
        double x = !s->naxes ? 0 : s->numeric[0] ? a[0].num[i] : (double)i;
        double c = s->naxes < 2 ? 0 : s->numeric[1] ? a[1].num[j] : (double)j;
        fprintf(f.f, "%ld,%s", k, mlpv__fmt_double(num, sizeof num, x));
        fprintf(f.f, ",%s,%ld,%d", mlpv__fmt_double(num, sizeof num, c), j, drawn(s, k));
        for (int m = 0; m < t->nmetrics; m++) {
            double v = t->metric[(size_t)k * t->nmetrics + m];
            fprintf(f.f, ",%s",
                    t->ok[k] && isfinite(v) ? mlpv__fmt_double(num, sizeof num, v) : "");
        }
        fputc('\n', f.f);
    }
    return mlpv__afile_commit(&f, err);
}

/* The multiplot's title: the name, and what is held fixed. */
static void title(mlpv_gpbuf *b, const shape *s, const char *what)
{
    const mlpv_scenario_sweep *sp = s->sp;
    char t[2048], v[MLPV_SWEEP_VALUE_SIZE];
    size_t n = (size_t)snprintf(t, sizeof t, "%s: %s, %ld case%s", s->sc->name, what, s->t->ncases,
                                s->t->ncases == 1 ? "" : "s");
    if (s->t->nfailed && n < sizeof t)
        n += (size_t)snprintf(t + n, sizeof t - n, " (%ld failed: gaps)", s->t->nfailed);
    if (sp->zip && sp->naxes > 1 && n < sizeof t)
        n += (size_t)snprintf(t + n, sizeof t - n, "; zip: the other axes step with %s",
                              sp->axes[0].key);
    for (int a = 2; a < s->naxes && n < sizeof t; a++)
        n += (size_t)snprintf(t + n, sizeof t - n, "%s%s = %s", a == 2 ? "; at " : ", ",
                              sp->axes[a].key, shown(sp->axes[a].text[0], v, sizeof v));
    if (s->mc > 1 && s->naxes > 0 && n < sizeof t)
        snprintf(t + n, sizeof t - n, "; %ld draws each", s->mc);
    mlpv__gp_string(b, t);
}

/* Value j of an axis as a label: shown, cut to 24 bytes (between UTF-8 characters). */
static const char *label(const mlpv_sweep_axis *a, int j, char *buf, size_t size)
{
    char v[MLPV_SWEEP_VALUE_SIZE];
    const char *t = shown(a->text[j], v, sizeof v);
    if (strlen(t) <= 24) {
        snprintf(buf, size, "%s", t);
        return buf;
    }
    int n = 21; /* t is longer: t[21] is inside it */
    while (n > 0 && ((unsigned char)t[n] & 0xc0) == 0x80)
        n--;
    snprintf(buf, size, "%.*s...", n, t);
    return buf;
}

/* Tics labelled by the values of a text axis (at most MAX_TICS), slanted when they would
 * not fit side by side. */
static void text_tics(mlpv_gpbuf *b, const char *axis, const mlpv_sweep_axis *a)
{
    char l[32];
    int step = (a->count + MAX_TICS - 1) / MAX_TICS, wide = 0;
    mlpv__gp(b, "set %stics (", axis);
    for (int i = 0; i < a->count; i += step) {
        mlpv__gp_string(b, label(a, i, l, sizeof l));
        mlpv__gp(b, " %d%s", i, i + step < a->count ? ", " : "");
        wide += (int)strlen(l) + 2;
    }
    mlpv__gp(b, ")%s\nset %srange [-0.5:%d.5]\n",
             axis[0] == 'x' && wide > 60 ? " rotate by 30 right" : "", axis, a->count - 1);
}

/* A line's legend: the value (the key is the legend's title). */
static void legend(mlpv_gpbuf *b, const mlpv_sweep_axis *a, int j)
{
    char l[32];
    mlpv__gp(b, "title ");
    mlpv__gp_string(b, label(a, j, l, sizeof l));
}

/* Tics of a numeric axis: at the values when there are few, else gnuplot's own, except
 * on a log axis spanning less than 3 decades: 1, 2, 5 times the powers of 10 (gnuplot's
 * would be one or two powers of 10). */
static void value_tics(mlpv_gpbuf *b, const char *axis, const mlpv_sweep_axis *a, int log)
{
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < a->count; i++)
        lo = fmin(lo, a->num[i]), hi = fmax(hi, a->num[i]);
    if (a->count <= 8) {
        mlpv__gp(b, "set %stics (", axis);
        for (int i = 0; i < a->count; i++)
            mlpv__gp(b, "%s%.17g", i ? ", " : "", a->num[i]);
        mlpv__gp(b, ")\n");
    } else if (log && hi < 1000 * lo) {
        const char *sep = "";
        mlpv__gp(b, "set %stics (", axis);
        for (double d = pow(10, floor(log10(lo))); d <= hi; d *= 10)
            for (int m = 1; m <= 5; m += m == 1 ? 1 : 3)
                if (m * d >= lo * (1 - 1e-9) && m * d <= hi * (1 + 1e-9))
                    mlpv__gp(b, "%s%.6g", sep, m * d), sep = ", ";
        mlpv__gp(b, ")\n");
    }
}

/* The colours of a family of more than FEW_CURVES: the second axis's value. */
static void colour_by_axis1(mlpv_gpbuf *b, const shape *s)
{
    const mlpv_sweep_axis *a = &s->sp->axes[1];
    mlpv__gp(b, "set palette defined " VIRIDIS "\nset cblabel ");
    mlpv__gp_string(b, a->key);
    mlpv__gp(b, "\n");
    if (s->logs[1]) mlpv__gp(b, "set logscale cb\n");
    if (s->numeric[1]) value_tics(b, "cb", a, s->logs[1]);
    if (!s->numeric[1]) text_tics(b, "cb", a);
}

/* Monte Carlo with a legend: the draws of each curve j of panel i, computed ones only, in a
 * datablock $Di_j (a mean through filtered-out rows would break at each of them). */
static int draw_tables(const shape *s)
{
    int n1 = s->naxes > 1 ? s->sp->axes[1].count : 1;
    return s->naxes > 0 && s->mc > 1 && n1 <= FEW_CURVES;
}

static void tables(mlpv_gpbuf *b, const shape *s, const panel *p, int np)
{
    int n1 = s->naxes > 1 ? s->sp->axes[1].count : 1;
    for (int i = 0; i < np; i++)
        for (int j = 0; p[i].finite && j < n1; j++) {
            mlpv__gp(b,
                     "set table $D%d_%d separator comma\nplot 'sweep.dat' using 2:"
                     "(%.17g*column(%d)) with table if (valid(%d) && $5 == 1 && $4 == %d)\n",
                     i, j, p[i].scale, p[i].col, p[i].col, j);
            mlpv__gp(b, "unset table\n");
        }
}

/* Panel i's plot command. */
static void plot_panel(mlpv_gpbuf *b, const shape *s, const panel *p, int i)
{
    char y[160], yf[200];
    snprintf(y, sizeof y, "(valid(%d) ? %.17g*column(%d) : NaN)", p->col, p->scale, p->col);
    const char *x = "2", *cb = "3",
               *lp = s->sp->axes[0].count <= 30 ? "linespoints pt 7 ps 0.6" : "lines";
    int n1 = s->naxes > 1 ? s->sp->axes[1].count : 1, few = n1 <= FEW_CURVES;
    mlpv__gp(b, "plot ");
    if (s->mc == 1 && s->naxes == 1) {
        mlpv__gp(b, "'sweep.dat' using %s:%s with %s lw 1.5 notitle\n", x, y, lp);
    } else if (s->mc == 1 && few) {
        for (int j = 0; j < n1; j++) {
            mlpv__gp(b, "%s'sweep.dat' every %ld::%ld using %s:%s with %s lw 1.5 lc %d ",
                     j ? ", \\\n     " : "", s->stride[0], j * s->stride[1], x, y, lp, j + 1);
            legend(b, &s->sp->axes[1], j);
        }
        mlpv__gp(b, "\n");
    } else if (s->mc == 1) {
        mlpv__gp(b,
                 "for [j=0:%d] 'sweep.dat' every %ld::j*%ld using %s:%s:%s with lines "
                 "lw 1.2 lc palette notitle\n",
                 n1 - 1, s->stride[0], s->stride[1], x, y, cb);
    } else if (few) { /* the draws, and their mean through them */
        for (int j = 0; j < n1; j++) {
            mlpv__gp(b,
                     "%s$D%d_%d using 1:2 with points pt 7 ps 0.4 lc %d notitle, \\\n     "
                     "$D%d_%d using 1:2 smooth unique with lines lw 2 lc %d ",
                     j ? ", \\\n     " : "", i, j, j + 1, i, j, j + 1);
            if (s->naxes > 1)
                legend(b, &s->sp->axes[1], j);
            else
                mlpv__gp(b, "title 'mean of the draws'");
        }
        mlpv__gp(b, "\n");
    } else {
        snprintf(yf, sizeof yf, "($5 == 1 ? %s : NaN)", y);
        mlpv__gp(b, "'sweep.dat' using %s:%s:%s with points pt 7 ps 0.4 lc palette notitle\n", x,
                 yf, cb);
    }
}

/* A histogram of the panel's metric over every case (pure Monte Carlo). */
static void plot_histogram(mlpv_gpbuf *b, const shape *s, const panel *p)
{
    const mlpv__sweep_table *t = s->t;
    double lo = INFINITY, hi = -INFINITY;
    long n = 0;
    int integers = 1;
    for (long k = 0; k < t->ncases; k++) {
        double v = t->metric[(size_t)k * t->nmetrics + p->m] * p->scale;
        if (!t->ok[k] || !isfinite(v)) continue;
        lo = fmin(lo, v), hi = fmax(hi, v), n++;
        integers &= v == floor(v);
    }
    double w, start;
    long nb;
    if (integers) {
        w = fmax(1, ceil((hi - lo + 1) / 50)), start = lo - 0.5;
        nb = (long)ceil((hi - lo + 1) / w);
    } else if (hi > lo) {
        nb = (long)fmin(50, fmax(5, ceil(sqrt((double)n))));
        w = (hi - lo) / (double)nb, start = lo;
    } else {
        w = lo != 0 ? fabs(lo) * 0.02 : 1, start = lo - w / 2, nb = 1;
    }
    mlpv__gp(b, "set xlabel ");
    mlpv__gp_string(b, p->label);
    mlpv__gp(b,
             "\nset ylabel 'cases'\nset yrange [0:*]\nlo = %.17g; w = %.17g; nb = %ld\n"
             "plot 'sweep.dat' using (valid(%d) ? bin(%.17g*column(%d)) : NaN):(1) smooth "
             "frequency with boxes fs solid 0.6 lc rgb '#1f77b4' notitle\n",
             start, w, nb, p->col, p->scale, p->col);
}

static mlpv_status write_lines(const char *dir, const shape *s, int run, mlpv_error *err)
{
    panel p[MAX_PANELS];
    int np = panels(s, p), rows = (np + 1) / 2, n1 = s->naxes > 1 ? s->sp->axes[1].count : 1;
    mlpv_gpbuf b = {0};
    mlpv__gp(&b, "# Drawn by mlpv sweep: the key metrics of each case against the first axis.\n"
                 "# Reads sweep.dat in this directory (its first line names the columns);\n"
                 "# restyle and rerun with: gnuplot sweep.gp\n");
    mlpv__gp_preamble(&b, "sweep.png", 1400, rows > 0 ? 420 * rows + 60 : 500);
    if (s->naxes == 0)
        mlpv__gp(&b, "bin(x) = lo + w*((floor((x - lo)/w) < nb ? floor((x - lo)/w) : nb - 1) "
                     "+ 0.5)  # lo, w, nb: set by each panel\n");
    if (draw_tables(s)) tables(&b, s, p, np);
    mlpv__gp(&b, "set multiplot layout %d,2 title ", rows > 0 ? rows : 1);
    title(&b, s, s->naxes ? "metrics against the first axis" : "Monte Carlo histograms");
    mlpv__gp(&b, "\nset grid\nset lmargin 12\nset format y '%%g'\n");
    if (s->naxes > 0) {
        mlpv__gp(&b, "set xlabel ");
        mlpv__gp_string(&b, s->sp->axes[0].key);
        mlpv__gp(&b, "\n");
        if (!s->numeric[0]) text_tics(&b, "x", &s->sp->axes[0]);
        mlpv__gp(&b, "set offsets %s, graph 0.04, graph 0.04\n",
                 s->numeric[0] ? "graph 0.02, graph 0.02" : "0, 0");
        if (s->logs[0]) value_tics(&b, "x", &s->sp->axes[0], 1);
        if (s->logs[0]) mlpv__gp(&b, "set logscale x\n");
        if (s->naxes > 1 && n1 > FEW_CURVES) colour_by_axis1(&b, s);
        if (s->naxes > 1 && n1 <= FEW_CURVES) {
            const mlpv_sweep_axis *a = &s->sp->axes[1];
            char l[32];
            size_t wide = 0; /* widen the legend to its title, which gnuplot does not */
            for (int j = 0; j < a->count; j++)
                if (strlen(label(a, j, l, sizeof l)) > wide) wide = strlen(l);
            wide = strlen(a->key) > wide + 6 ? (strlen(a->key) - wide - 6) / 2 : 0;
            mlpv__gp(&b, "set key outside right top width %d title ", (int)wide);
            mlpv__gp_string(&b, a->key);
            mlpv__gp(&b, "\n");
        } else {
            mlpv__gp(&b, "set key outside right top\n");
        }
    }
    if (np == 0)
        mlpv__gp(&b, "set label 1 'no metric to plot' at graph 0.5, 0.5 center\n"
                     "plot NaN notitle\n");
    for (int i = 0; i < np; i++) {
        mlpv__gp(&b, "%s",
                 p[i].log ? "set logscale y\nset autoscale yfix\n"
                          : "unset logscale y\nset autoscale y\n");
        mlpv__gp(&b, "%s",
                 p[i].zero ? "set arrow 1 from graph 0, first 0 to graph 1, first 0 "
                             "nohead dt 2 lc rgb 'red'\n"
                           : "unset arrow 1\n");
        if (!p[i].finite) {
            mlpv__gp(&b, "set ylabel ");
            mlpv__gp_string(&b, p[i].label);
            mlpv__gp(&b, "\nset label 1 'no finite value' at graph 0.5, 0.5 center\n"
                         "plot [0:1] [0:1] NaN notitle\nunset label 1\n");
        } else if (s->naxes == 0) {
            plot_histogram(&b, s, &p[i]);
        } else {
            mlpv__gp(&b, "set ylabel ");
            mlpv__gp_string(&b, p[i].label);
            mlpv__gp(&b, "\n");
            plot_panel(&b, s, &p[i], i);
        }
    }
    mlpv__gp(&b, "unset multiplot\n");
    mlpv_status st = b.bad ? MLPV_FAIL(err, MLPV_ENOMEM, "sweep.gp")
                           : mlpv_plot_script(dir, "sweep.gp", b.s, "sweep.png", run, err);
    free(b.s);
    return st;
}

/* Each value's cell on an axis: halfway to its neighbours in sorted order (geometrically
 * on a log axis), as far again beyond the outer ones. 0 on no memory. */
static int cells(const mlpv_sweep_axis *a, int log, double *lo, double *hi)
{
    int n = a->count;
    double *v = malloc((size_t)n * sizeof *v);
    if (!v) return 0;
    for (int i = 0; i < n; i++)
        v[i] = log ? log10(a->num[i]) : a->num[i];
    qsort(v, (size_t)n, sizeof *v, mlpv__cmp_double);
    for (int i = 0; i < n; i++) {
        double x = log ? log10(a->num[i]) : a->num[i], below = NAN, above = NAN;
        for (int j = 0; j < n; j++) /* sorted: the last smaller, the first larger */
            if (v[j] < x)
                below = v[j];
            else if (v[j] > x && isnan(above))
                above = v[j];
        double l = isnan(below) ? NAN : (x - below) / 2, h = isnan(above) ? NAN : (above - x) / 2;
        if (isnan(l)) l = isnan(h) ? (log || x == 0 ? 0.5 : fabs(x) / 2) : h;
        if (isnan(h)) h = l;
        lo[i] = log ? pow(10, x - l) : x - l, hi[i] = log ? pow(10, x + h) : x + h;
    }
    free(v);
    return 1;
}

/* What the map script needs to know of its data. */
typedef struct {
    double lo, hi;   /* the range of the cells' values */
    double range[4]; /* x from, to, y from, to: the cells' extent */
    int gaps;        /* a cell without a computed case */
} map_info;

/* sweep_map.dat: a row per cell of the first two axes (the others at their first value):
 * x, y, the cell's bounds, the metric's mean over the cell's computed draws (empty: none). */
static mlpv_status write_map_data(const char *dir, const shape *s, int m, map_info *mi,
                                  mlpv_error *err)
{
    const mlpv__sweep_table *t = s->t;
    const mlpv_sweep_axis *ax = &s->sp->axes[0], *ay = &s->sp->axes[1];
    double *c = malloc(2 * (size_t)(ax->count + ay->count) * sizeof *c);
    if (!c || !cells(ax, s->logs[0], c, c + ax->count) ||
        !cells(ay, s->logs[1], c + 2 * ax->count, c + 2 * ax->count + ay->count)) {
        free(c);
        return MLPV_FAIL(err, MLPV_ENOMEM, "sweep_map.dat");
    }
    const double *xl = c, *xh = c + ax->count, *yl = c + 2 * ax->count, *yh = yl + ay->count;
    mlpv__afile f;
    mlpv_status st = mlpv__afile_open(&f, dir, "sweep_map.dat", err);
    if (st) {
        free(c);
        return st;
    }
    fprintf(f.f, "# x,y,x_lo,x_hi,y_lo,y_hi,mean over the draws (empty: no case computed)\n");
    *mi = (map_info){INFINITY, -INFINITY, {INFINITY, -INFINITY, INFINITY, -INFINITY}, 0};
    char b[7][40];
    for (int i = 0; i < ax->count; i++)
        for (int j = 0; j < ay->count; j++) {
            double sum = 0;
            long n = 0, k0 = i * s->stride[0] + j * s->stride[1];
            for (long k = k0; k < k0 + s->mc; k++) {
                double v = t->metric[(size_t)k * t->nmetrics + m];
                if (t->ok[k] && isfinite(v)) sum += v, n++;
            }
            double mean = n ? sum / (double)n : NAN;
            if (n)
                mi->lo = fmin(mi->lo, mean), mi->hi = fmax(mi->hi, mean);
            else
                mi->gaps = 1;
            double col[6] = {ax->num[i], ay->num[j], xl[i], xh[i], yl[j], yh[j]};
            for (int q = 0; q < 6; q++)
                mlpv__fmt_double(b[q], sizeof b[q], col[q]);
            fprintf(f.f, "%s,%s,%s,%s,%s,%s,%s\n", b[0], b[1], b[2], b[3], b[4], b[5],
                    n ? mlpv__fmt_double(b[6], sizeof b[6], mean) : "");
            mi->range[0] = fmin(mi->range[0], xl[i]), mi->range[1] = fmax(mi->range[1], xh[i]);
            mi->range[2] = fmin(mi->range[2], yl[j]), mi->range[3] = fmax(mi->range[3], yh[j]);
        }
    free(c);
    return mlpv__afile_commit(&f, err);
}

static mlpv_status write_map(const char *dir, const shape *s, int run, mlpv_error *err)
{
    int analyze = s->sp->task == MLPV_SWEEP_ANALYZE;
    const char *name = analyze ? "worst_abscissa" : "DAF";
    int m = metric_index(s->t->sw, name);
    map_info mi;
    mlpv_status st = write_map_data(dir, s, m, &mi, err);
    if (st) return st;
    mlpv_gpbuf b = {0};
    char what[160];
    snprintf(what, sizeof what, "%s over the first two axes%s", name,
             s->mc > 1 ? " (mean of the draws)" : "");
    mlpv__gp(&b,
             "# Drawn by mlpv sweep: the map of %s over the first two axes.\n"
             "# Reads sweep_map.dat in this directory; rerun with: gnuplot sweep_map.gp\n",
             name);
    mlpv__gp_preamble(&b, "sweep_map.png", 1000, 760);
    mlpv__gp(&b, "set title ");
    title(&b, s, what);
    mlpv__gp(&b, "\nset xlabel ");
    mlpv__gp_string(&b, s->sp->axes[0].key);
    mlpv__gp(&b, "\nset ylabel ");
    mlpv__gp_string(&b, s->sp->axes[1].key);
    mlpv__gp(&b,
             "\nset cblabel '%s'\nunset key\nset tics out\n"
             "set xrange [%.17g:%.17g]\nset yrange [%.17g:%.17g]\n",
             analyze ? "worst spectral abscissa (1/s): blue stable, red unstable" : "DAF",
             mi.range[0], mi.range[1], mi.range[2], mi.range[3]);
    if (s->logs[0]) mlpv__gp(&b, "set logscale x\n");
    if (s->logs[1]) mlpv__gp(&b, "set logscale y\n");
    value_tics(&b, "x", &s->sp->axes[0], s->logs[0]);
    value_tics(&b, "y", &s->sp->axes[1], s->logs[1]);
    if (mi.gaps)
        mlpv__gp(&b, "set object 1 rectangle from graph 0, 0 to graph 1, 1 behind fillcolor rgb "
                     "'#c8c8c8' fillstyle solid 1.0 noborder  # grey: no case computed\n");
    if (!(mi.lo <= mi.hi)) mi.lo = mi.hi = 0;
    if (analyze) { /* white at 0: blue stable, red unstable */
        double l = fmin(mi.lo, 0), h = fmax(mi.hi, 0);
        if (l == h) l = -1, h = 1;
        mlpv__gp(&b, "set cbrange [%.17g:%.17g]\nset palette defined (", l, h);
        if (l < 0) mlpv__gp(&b, "%.17g '#2c7bb6', ", l);
        mlpv__gp(&b, "0 '#f7f7f7'");
        if (h > 0) mlpv__gp(&b, ", %.17g '#d7191c'", h);
        mlpv__gp(&b, ")\n");
    } else {
        mlpv__gp(&b, "set palette defined " VIRIDIS "\n");
        if (mi.lo < mi.hi) mlpv__gp(&b, "set cbrange [%.17g:%.17g]\n", mi.lo, mi.hi);
    }
    const char *cell = "'sweep_map.dat' using (valid(7) ? $1 : NaN):2:3:4:5:6:7 with "
                       "boxxyerror fillstyle";
    mlpv__gp(&b,
             "# each computed cell filled, then outlined in its own colour (no antialiasing "
             "seams)\n"
             "plot %s solid 1.0 noborder lc palette, \\\n     %s empty lc palette lw 1\n",
             cell, cell);
    st = b.bad ? MLPV_FAIL(err, MLPV_ENOMEM, "sweep_map.gp")
               : mlpv_plot_script(dir, "sweep_map.gp", b.s, "sweep_map.png", run, err);
    free(b.s);
    return st;
}

static int has_map(const shape *s)
{
    const char *main = s->sp->task == MLPV_SWEEP_ANALYZE ? "worst_abscissa" : "DAF";
    return s->naxes > 1 && s->numeric[0] && s->numeric[1] && s->sp->axes[0].count > 1 &&
           s->sp->axes[1].count > 1 && metric_index(s->t->sw, main) >= 0;
}

int mlpv__sweep_plot_has_map(const mlpv_sweep *sw)
{
    mlpv__sweep_table t = {.sw = sw};
    shape s;
    set_shape(&s, &t);
    return has_map(&s);
}

mlpv_status mlpv__sweep_plot(const char *dir, const mlpv__sweep_table *t, int run, mlpv_error *err)
{
    if (!dir || !t || !t->sw) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    shape s;
    set_shape(&s, t);
    int map = has_map(&s);
    mlpv_status st = write_data(dir, &s, err);
    if (!st) st = write_lines(dir, &s, run, err);
    if (!st && map) st = write_map(dir, &s, run, err);
    return st;
}
