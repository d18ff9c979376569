/* The plots of a rail check (docs/rail.md). rail.gp -> rail.png: the largest deck
 * acceleration against speed, a curve per train, the limit as a line and the governing
 * case marked. rail_envelope.gp -> rail_envelope.png: along the span at the governing
 * case, the largest |acceleration| against the limit above, the largest and smallest
 * deflection below. The scripts read numbers only (rail.dat, rail_envelope.dat) and every
 * string in them goes through mlpv__gp_string. */
#include "rail_io.h"

#include "afile.h"
#include "gpbuf.h"
#include "util.h"

#include "mlpv/plot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Ten distinct colours for the trains (then dashed, so 20 trains stay apart). */
static const char TAB10[] =
    "set linetype 1 lc rgb '#1f77b4'\nset linetype 2 lc rgb '#ff7f0e'\n"
    "set linetype 3 lc rgb '#2ca02c'\nset linetype 4 lc rgb '#d62728'\n"
    "set linetype 5 lc rgb '#9467bd'\nset linetype 6 lc rgb '#8c564b'\n"
    "set linetype 7 lc rgb '#e377c2'\nset linetype 8 lc rgb '#7f7f7f'\n"
    "set linetype 9 lc rgb '#bcbd22'\nset linetype 10 lc rgb '#17becf'\n"
    "set linetype cycle 10\n";

static const char *cell(char *buf, double x)
{
    return isfinite(x) ? mlpv__fmt_double(buf, 40, x) : "";
}

/* rail.dat: a block per train (gnuplot's index i), rows speed_kmh,max_abs_a,refined. */
static mlpv_status write_data(const char *dir, const mlpv__rail_summary *r, mlpv_error *err)
{
    mlpv__afile f;
    mlpv_status st = mlpv__afile_open(&f, dir, "rail.dat", err);
    if (st) return st;
    for (int i = 0; i < r->rail->ntrains; i++) {
        fprintf(f.f, "%s# train %d: speed_kmh,max_abs_a,refined\n", i ? "\n\n" : "", i + 1);
        for (long k = 0; k < r->ncases; k++) {
            char a[40], b[40];
            if (r->train[k] == i)
                fprintf(f.f, "%s,%s,%d\n", cell(a, r->speed_kmh[k]), cell(b, r->max_a[k]),
                        r->refined[k]);
        }
    }
    return mlpv__afile_commit(&f, err);
}

static void title_line(mlpv_gpbuf *b, const mlpv__rail_summary *r, const char *what)
{
    mlpv__gp_string2(b, r->sc->name, what);
}

/* "A10 at 390 km/h: 14.15 m/s^2 at x = 7.5 m" */
static void governing_text(const mlpv__rail_summary *r, char *buf, size_t size)
{
    long g = r->governing;
    snprintf(buf, size, "%s at %.4g km/h: %.4g m/s^2 at x = %.4g m",
             r->rail->trains[r->train[g]].name, r->speed_kmh[g], r->max_a[g], r->x_a[g]);
}

static void limit_line(mlpv_gpbuf *b, const mlpv__rail_summary *r)
{
    mlpv__gp(b, "set arrow 1 from graph 0, first %.17g to graph 1, first %.17g nohead dt 2 lw 2 "
                "lc rgb 'red'\nset label 1 '%s limit %.4g m/s^2' at graph 0.01, first %.17g "
                "offset 0, 0.6 tc rgb 'red'\n",
             r->rail->limit_acceleration, r->rail->limit_acceleration,
             r->rail->direct_fastening ? "direct fastening" : "ballasted track",
             r->rail->limit_acceleration, r->rail->limit_acceleration);
}

static mlpv_status write_speed_plot(const char *dir, const mlpv__rail_summary *r, int run,
                                    mlpv_error *err)
{
    mlpv_gpbuf b = {0};
    mlpv__gp(&b, "# Drawn by mlpv sweep (rail section): the largest deck acceleration of each\n"
                 "# train against speed. Reads rail.dat (a block per train); rerun with:\n"
                 "# gnuplot rail.gp\n");
    mlpv__gp_preamble(&b, "rail.png", 1400, 800);
    mlpv__gp(&b, "set title ");
    title_line(&b, r, ": EN 1991-2 check, largest deck acceleration per crossing");
    mlpv__gp(&b, "\nset xlabel 'speed (km/h)'\nset ylabel 'max |deck acceleration| (m/s^2)'\n"
                 "set grid\nset key outside right top\nset yrange [0:*]\n"
                 "set offsets graph 0.01, graph 0.01, graph 0.08, 0\n");
    mlpv__gp(&b, "%s", TAB10);
    limit_line(&b, r);
    if (r->governing >= 0) {
        char g[160];
        governing_text(r, g, sizeof g);
        mlpv__gp(&b, "set label 2 ");
        mlpv__gp_string(&b, g);
        /* to the left of the point in the right part of the plot: clear of the legend */
        double v = r->speed_kmh[r->governing], mid = 0.5 * (r->rail->from_kmh + r->rail->to_kmh);
        mlpv__gp(&b, " at first %.17g, first %.17g %s point pt 6 ps 2.5 lc rgb 'black'\n", v,
                 r->max_a[r->governing], v > mid ? "right offset -1.5, 0.8" : "offset 1.5, 0.8");
    }
    mlpv__gp(&b, "plot ");
    for (int i = 0; i < r->rail->ntrains; i++) {
        mlpv__gp(&b, "%s'rail.dat' index %d using 1:2 with linespoints lt %d dt %d pt 7 ps 0.6 title ",
                 i ? ", \\\n     " : "", i, i % 10 + 1, i / 10 % 4 + 1);
        mlpv__gp_string(&b, r->rail->trains[i].name);
    }
    mlpv__gp(&b, "\n");
    mlpv_status st = b.bad ? MLPV_FAIL(err, MLPV_ENOMEM, "rail.gp")
                           : mlpv_plot_script(dir, "rail.gp", b.s, "rail.png", run, err);
    free(b.s);
    return st;
}

/* rail_envelope.dat: x,max_abs_a,max_w_mm,min_w_mm at the governing case. */
static mlpv_status write_envelope_data(const char *dir, const mlpv__rail_summary *r,
                                       mlpv_error *err)
{
    mlpv__afile f;
    mlpv_status st = mlpv__afile_open(&f, dir, "rail_envelope.dat", err);
    if (st) return st;
    const double *m = r->t->metric + r->governing * r->t->nmetrics;
    fprintf(f.f, "# x,max_abs_a,max_w_mm,min_w_mm\n");
    for (int i = 0; i < r->npoints; i++) {
        char b[4][40];
        fprintf(f.f, "%s,%s,%s,%s\n", cell(b[0], r->sc->points[i]), cell(b[1], m[r->col_a[i]]),
                cell(b[2], 1e3 * m[r->col_max_w[i]]), cell(b[3], 1e3 * m[r->col_min_w[i]]));
    }
    return mlpv__afile_commit(&f, err);
}

static mlpv_status write_envelope_plot(const char *dir, const mlpv__rail_summary *r, int run,
                                       mlpv_error *err)
{
    char g[160];
    governing_text(r, g, sizeof g);
    mlpv_gpbuf b = {0};
    mlpv__gp(&b, "# Drawn by mlpv sweep (rail section): the envelope along the span at the\n"
                 "# governing train and speed. Reads rail_envelope.dat; rerun with:\n"
                 "# gnuplot rail_envelope.gp\n");
    mlpv__gp_preamble(&b, "rail_envelope.png", 1200, 900);
    mlpv__gp(&b, "set multiplot layout 2,1 title ");
    title_line(&b, r, ": envelope along the span at the governing case");
    mlpv__gp(&b, "\nset grid\nset lmargin 12\nset xlabel 'x (m)'\nset xrange [%.17g:%.17g]\n",
             r->sc->points[0], r->sc->points[r->npoints - 1]);
    mlpv__gp(&b, "set title ");
    mlpv__gp_string(&b, g);
    mlpv__gp(&b, "\nset ylabel 'max |deck acceleration| (m/s^2)'\nset yrange [0:*]\n"
                 "set offsets 0, 0, graph 0.1, 0\n");
    limit_line(&b, r);
    mlpv__gp(&b, "plot 'rail_envelope.dat' using 1:2 with linespoints pt 7 lw 2 lc rgb '#1f77b4' "
                 "title 'max |a|'\n"
                 "unset arrow 1\nunset label 1\nunset title\nset yrange [*:*] reverse\n"
                 "set offsets 0, 0, 0, 0\n"
                 "set ylabel 'deflection (mm, downward)'\n"
                 "plot 'rail_envelope.dat' using 1:3 with linespoints pt 7 lw 2 lc rgb '#d62728' "
                 "title 'max w', '' using 1:4 with linespoints pt 7 lw 2 lc rgb '#2ca02c' "
                 "title 'min w'\n"
                 "unset multiplot\n");
    mlpv_status st = b.bad ? MLPV_FAIL(err, MLPV_ENOMEM, "rail_envelope.gp")
                           : mlpv_plot_script(dir, "rail_envelope.gp", b.s, "rail_envelope.png",
                                              run, err);
    free(b.s);
    return st;
}

mlpv_status mlpv__rail_plot(const char *dir, const mlpv__rail_summary *r, int run, mlpv_error *err)
{
    if (!dir || !r || !r->t) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    mlpv_status st = write_data(dir, r, err);
    if (!st) st = write_speed_plot(dir, r, run, err);
    if (st) return st;
    if (r->governing < 0) return MLPV_OK; /* no case computed: no envelope to draw */
    st = write_envelope_data(dir, r, err);
    if (!st) st = write_envelope_plot(dir, r, run, err);
    return st;
}
