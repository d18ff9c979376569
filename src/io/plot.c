/* gnuplot scripts for the simulation plots, run through a pipe. */
#include "mlpv/plot.h"

#include "mlpv/report.h"

#include "afile.h"
#include "gnuplot_run.h"
#include "gpbuf.h"
#include "plot_data.h"

#include <errno.h>
#include <math.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

int mlpv_plot_gnuplot_available(void)
{
    char buf[1024];
    return mlpv__gnuplot_find(buf, sizeof buf);
}

/* A name gnuplot gets inside 'outfile=...' and as its script argument: letters, digits, '.',
 * '_', '-', not starting with '.' or '-' (no quote to close the string, no option). */
static int plain_name(const char *s)
{
    if (!s[0] || s[0] == '.' || s[0] == '-') return 0;
    for (; *s; s++)
        if (!((*s >= 'a' && *s <= 'z') || (*s >= 'A' && *s <= 'Z') || (*s >= '0' && *s <= '9') ||
              *s == '.' || *s == '_' || *s == '-'))
            return 0;
    return 1;
}

mlpv_status mlpv_plot_script(const char *dir, const char *script_name, const char *text,
                             const char *png_name, int run, mlpv_error *err)
{
    if (!dir || !script_name || !text || !png_name)
        return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    if (!plain_name(script_name) || !plain_name(png_name))
        return MLPV_FAIL(err, MLPV_EINVAL,
                         "plot file names must be plain (letters, digits, '.', '_', '-'): %s, %s",
                         plain_name(script_name) ? "script ok" : "bad script name",
                         plain_name(png_name) ? "png ok" : "bad png name");
    mlpv_status s = mlpv_report_write_text(dir, script_name, text, err);
    if (s || !run) return s;
    int id = mlpv__gnuplot_start(dir, script_name, png_name, err);
    if (id < 0) return err && err->status ? err->status : MLPV_EIO;
    /* into a command's staging folder gnuplot draws while the command writes on; the
     * stage's commit waits for it (stage.h). Elsewhere the PNG is there on return. */
    return mlpv__tmp_stage_is(dir) ? MLPV_OK : mlpv__gnuplot_wait(id, err);
}

/* "W3: vehicle 2, rear axle": which vehicle and axle a contact is, for the legends (the
 * CSV columns keep SPEC's W1..Wm). Structural actuators are not contacts: not drawn. */
static void contact_legend(const mlpv_plant *p, int j, char *buf, size_t size)
{
    int v = p->contact_veh[j], k = p->contact_local[j], nc = p->veh[v].nc;
    const mlpv_vehicle *veh = &p->veh[v];
    if (nc == 1)
        snprintf(buf, size, "W%d: vehicle %d", j + 1, v + 1);
    else if (!strcmp(veh->model, "train")) /* a train's contacts are its axles */
        snprintf(buf, size, "W%d: vehicle %d, axle %d", j + 1, v + 1, k + 1);
    else if (nc == 2)
        snprintf(buf, size, "W%d: vehicle %d, %s axle", j + 1, v + 1, k == 0 ? "front" : "rear");
    else
        snprintf(buf, size, "W%d: vehicle %d, contact %d", j + 1, v + 1, k + 1);
}

/* One line per curve of the plot data: y[k * stride + first + c] * mul / div for c < n
 * (in the plot's unit, plot_data.h), titled by title(c). "plot 0" when there are none. */
typedef void (*title_fn)(const mlpv_plant *p, const mlpv_sim_result *res, int c, char *buf,
                         size_t size);

static void plot_curves(mlpv_gpbuf *b, mlpv__plot_data *d, const mlpv_plant *p,
                        const mlpv_sim_result *res, const double *y, int stride, int n,
                        double mul, double div, const char *style, title_fn title)
{
    if (n == 0) {
        mlpv__gp(b, "plot 0 notitle\n");
        return;
    }
    mlpv__gp(b, "plot ");
    int few = n <= MLPV_PLOT_MAX_KEY;
    for (int c = 0; c < n; c++) {
        char leg[80];
        title(p, res, c, leg, sizeof leg);
        mlpv__gp(b, "%s", c ? ", \\\n     " : "");
        mlpv__plot_data_curve(d, b, res->t, y + c, (size_t)stride, res->nt, mul, div);
        mlpv__gp(b, " using 1:2 with lines %s ", style);
        if (few || c == 0 || c == n - 1) {
            mlpv__gp(b, "title ");
            mlpv__gp_string(b, leg);
        } else
            mlpv__gp(b, "notitle");
        if (!few && c == 0) /* a key entry with no curve (NaN), its sample white on white */
            mlpv__gp(b, ", \\\n     NaN with lines lc rgb \"white\" title \"... %d more\"", n - 2);
    }
    mlpv__gp(b, "\n");
}

static void title_w(const mlpv_plant *p, const mlpv_sim_result *res, int c, char *buf, size_t size)
{
    (void)p;
    mlpv__report_point_label(buf, size, "w", res->points[c]);
}

static void title_a(const mlpv_plant *p, const mlpv_sim_result *res, int c, char *buf, size_t size)
{
    (void)p;
    mlpv__report_point_label(buf, size, "a", res->points[c]);
}

static void title_contact(const mlpv_plant *p, const mlpv_sim_result *res, int c, char *buf,
                          size_t size)
{
    (void)res;
    contact_legend(p, c, buf, size);
}

/* Shaded bands over the times when some road contact is in the air (res->contact 0),
 * at most MLPV_PLOT_MAX_LIFTOFFS of them; returns how many. */
static int liftoff_bands(mlpv_gpbuf *b, const mlpv_plant *p, const mlpv_sim_result *res)
{
    int m = mlpv_plant_road_contacts(p), nm = res->ncontacts, n = 0;
    double t0 = NAN;
    for (int k = 0; k <= res->nt && n < MLPV_PLOT_MAX_LIFTOFFS; k++) {
        int air = 0;
        for (int j = 0; k < res->nt && j < m && !air; j++) air = !res->contact[(size_t)k * nm + j];
        if (air && isnan(t0)) t0 = res->t[k > 0 ? k - 1 : 0];
        if (!air && !isnan(t0)) {
            mlpv__gp(b, "set object %d rectangle from first %.10g, graph 0 to first %.10g, graph 1 "
                        "fillcolor rgb \"#f4cccc\" fillstyle solid 1.0 noborder behind\n",
                     100 + n, t0, res->t[k < res->nt ? k : res->nt - 1]);
            n++, t0 = NAN;
        }
    }
    return n;
}

/* Inner supports (piers) of the bridge: the interior points where every mode shape
 * vanishes, found from the modes themselves (any bridge model): local minima of
 * sum phi_n(x)^2 on a grid of PIER_GRID points, below 1e-3 of its largest value, refined by
 * golden-section search and kept when below 1e-12 of it. A simply supported span has
 * none; inside a span the first mode of that span does not vanish. Returns how many. */
#define PIER_GRID 4000
static double shape2(const mlpv_continuum *c, double x, double *cw) /* cw: 2N, [phi; 0] */
{
    c->eval(c, x, NULL, cw, NULL, NULL);
    double f = 0;
    for (int n = 0; n < c->nmodes; n++) f += cw[n] * cw[n];
    return f;
}

static int find_piers(const mlpv_continuum *c, double *pier, int max)
{
    int N = c->nmodes, np = 0;
    double L = c->length, *cw = malloc((size_t)(2 * N + 1) * sizeof *cw); /* a state row: 2N */
    double *f = malloc((PIER_GRID + 1) * sizeof *f), fmx = 0;
    if (!cw || !f || N < 2) return free(cw), free(f), 0;
    for (int i = 0; i <= PIER_GRID; i++) fmx = fmax(fmx, f[i] = shape2(c, L * i / PIER_GRID, cw));
    for (int i = 1; i < PIER_GRID && np < max; i++) {
        if (!(f[i] <= f[i - 1] && f[i] <= f[i + 1] && f[i] < 1e-3 * fmx)) continue;
        double a = L * (i - 1) / PIER_GRID, b = L * (i + 1) / PIER_GRID, g = 0.6180339887498949;
        for (int it = 0; it < 60; it++) { /* golden section on [a, b] */
            double x1 = b - g * (b - a), x2 = a + g * (b - a);
            if (shape2(c, x1, cw) < shape2(c, x2, cw)) b = x2; else a = x1;
        }
        double x = 0.5 * (a + b);
        if (shape2(c, x, cw) < 1e-12 * fmx && (np == 0 || x - pier[np - 1] > L / PIER_GRID)) pier[np++] = x;
    }
    free(cw), free(f);
    return np;
}

mlpv_status mlpv_plot_simulate(const char *dir, const char *title, const mlpv_plant *p,
                               const mlpv_sim_result *res, int run, mlpv_error *err)
{
    if (!dir || !p || !res) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    int np = res->npoints, m = mlpv_plant_road_contacts(p), nm = res->ncontacts;
    double T = res->t[res->nt - 1], L = p->cont->length;
    if (!(T > 0)) T = 1; /* one output row (a tiny duration): a range gnuplot accepts */
    mlpv_gpbuf b = {0}, q = {0};
    mlpv__plot_data d;
    mlpv_status s = mlpv__plot_data_open(&d, dir, MLPV_PLOT_DATA, err);
    if (s) return s;

    mlpv__gp(&b, "# Drawn by mlpv: bridge deflection above, deck acceleration in the middle,\n"
                "# contact forces below. Reads " MLPV_PLOT_DATA " in this directory (per curve\n"
                "# the smallest and largest value of each of %d time bins, peaks exact, in the\n"
                "# axes' units: mm, m/s^2, kN; all the rows are in simulate.csv, in SI units);\n"
                "# restyle and rerun with: gnuplot simulate.gp\n",
             MLPV__PLOT_BINS);
    mlpv__gp_preamble(&b, "simulate.png", 1000, 800);
    mlpv__gp(&b, "set multiplot layout %d,1 title ", np > 0 ? 3 : 2);
    mlpv__gp_string(&b, title);
    mlpv__gp(&b,
              "\nset grid\nset key outside right top\nset lmargin 12\nset rmargin 30\n"
              "set xrange [0:%.10g]\n",
              T);
    mlpv__gp(&b, "set ylabel \"deflection w (mm, down +)\"\nset format x \"\"\n");
    plot_curves(&b, &d, p, res, res->w, np, np, 1000, 1, "lw 1.5", title_w);
    if (np > 0) { /* the deck acceleration at the same points (the a@X columns) */
        mlpv__gp(&b, "set ylabel \"deck acceleration a (m/s^2, down +)\"\n");
        plot_curves(&b, &d, p, res, res->a, np, np, 1, 1, "lw 1.2", title_a);
    }
    mlpv__gp(&b,
              "set format x \"%%g\"\nset xlabel \"t (s)\"\nset ylabel \"contact force W (kN)\"\n");
    int nlift = liftoff_bands(&b, p, res);
    if (nlift) /* a legend entry for the shading */
        mlpv__gp(&b, "set key title 'shaded: lift-off'\n");
    plot_curves(&b, &d, p, res, res->W, nm, m, 1, 1000, "lw 1.2", title_contact);
    mlpv__gp(&b, "unset multiplot\n");

    mlpv__gp(&q, "# Drawn by mlpv: contact positions against time; the span 0..L is shaded,\n"
                "# the output points are dashed. Reads " MLPV_PLOT_DATA " (as simulate.gp);\n"
                "# rerun with: gnuplot positions.gp\n");
    mlpv__gp_preamble(&q, "positions.png", 900, 600);
    mlpv__gp(&q, "set title ");
    mlpv__gp_string(&q, title);
    mlpv__gp(&q,
              "\nset grid\nset key outside right top\nset xlabel \"t (s)\"\n"
              "set ylabel \"contact position x (m)\"\nset xrange [0:%.10g]\n"
              "set object 1 rectangle from graph 0, first 0 to graph 1, first %.10g "
              "fillcolor rgb \"#dde8f4\" fillstyle solid 1.0 noborder behind\n"
              "set label 1 \"span 0..%g m\" at graph 0.02, first %.10g offset 0,-1\n",
              T, L, L, L);
    for (int i = 0; i < np; i++)
        mlpv__gp(&q,
                  "set arrow from graph 0, first %.10g to graph 1, first %.10g nohead dashtype 2 "
                  "lc rgb \"#808080\"\n",
                  res->points[i], res->points[i]);
    double pier[16];
    int npier = find_piers(p->cont, pier, 16);
    for (int i = 0; i < npier; i++) /* piers: solid lines across the shaded span */
        mlpv__gp(&q,
                  "set arrow from graph 0, first %.10g to graph 1, first %.10g nohead lw 2 "
                  "lc rgb \"#404040\"\nset label \"pier\" at graph 0.02, first %.10g offset 0,0.6\n",
                  pier[i], pier[i], pier[i]);
    plot_curves(&q, &d, p, res, res->zeta, nm, m, 1, 1, "lw 1.5", title_contact);
    if (b.bad || q.bad) {
        mlpv__plot_data_abort(&d);
        s = MLPV_FAIL(err, MLPV_ENOMEM, "plot script");
    } else if (!(s = mlpv__plot_data_commit(&d, err)) && /* the data before gnuplot reads it */
               !(s = mlpv_plot_script(dir, "simulate.gp", b.s, "simulate.png", run, err)))
        s = mlpv_plot_script(dir, "positions.gp", q.s, "positions.png", run, err);
    free(b.s), free(q.s);
    return s;
}

mlpv_status mlpv_plot_envelope(const char *dir, const char *title, const mlpv_plant *p,
                               const mlpv_sim_result *res, const mlpv_sim_summary *sum,
                               int run, mlpv_error *err)
{
    if (!dir || !p || !res || !sum) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    int np = res->npoints;
    if (np < MLPV_PLOT_ENVELOPE_MIN_POINTS || sum->npoints != np) return MLPV_OK;
    double L = p->cont->length;
    mlpv_gpbuf b = {0};
    mlpv__gp(&b, "# Drawn by mlpv: the envelope along the span, max |deck acceleration| above,\n"
                "# max and min deflection below (simulate.json \"envelope\"). The data is in this\n"
                "# script; restyle and rerun with: gnuplot envelope.gp\n");
    mlpv__gp_preamble(&b, "envelope.png", 900, 750);
    mlpv__gp(&b, "$envelope << EOD\n");
    for (int i = 0; i < np; i++)
        mlpv__gp(&b, "%.10g,%.10g,%.10g,%.10g\n", res->points[i], sum->max_abs_a[i],
                 sum->max_w[i], sum->min_w[i]);
    mlpv__gp(&b, "EOD\n");
    mlpv__gp(&b, "set multiplot layout 2,1 title "); /* two panels: no empty third row */
    mlpv__gp_string(&b, title);
    mlpv__gp(&b, "\nset grid\nset key top right\nset lmargin 12\nset xrange [0:%.10g]\n"
                "set format x \"\"\nset ylabel \"max |deck acceleration| (m/s^2)\"\n"
                "set yrange [0:*]\nset offsets 0, 0, graph 0.12, 0\n", L);
    if (sum->i_max_a >= 0)
        mlpv__gp(&b, "set label 1 sprintf(\"%%.4g m/s^2 at x = %%g m\", %.10g, %.10g) at first "
                    "%.10g, first %.10g offset 1,0.6\n",
                 sum->max_a_deck, sum->x_max_a_deck, sum->x_max_a_deck, sum->max_a_deck);
    double pier[16];
    int npier = find_piers(p->cont, pier, 16);
    for (int i = 0; i < npier; i++) /* piers, in both panels */
        mlpv__gp(&b, "set arrow %d from first %.10g, graph 0 to first %.10g, graph 1 nohead lw 2 "
                    "lc rgb \"#404040\"\nset label %d \"pier\" at first %.10g, graph 0.95 offset 0.5,0\n",
                 10 + i, pier[i], pier[i], 10 + i, pier[i]);
    mlpv__gp(&b, "plot $envelope using 1:2 with linespoints lw 1.5 pt 7 ps 0.6 title "
                "\"max |a|\"\n");
    mlpv__gp(&b, "unset label 1\nset offsets 0, 0, graph 0.05, graph 0.05\nset yrange [*:*]\n"
                "set format x \"%%g\"\n"
                "set xlabel \"x along the span (m)\"\n"
                "set ylabel \"deflection w (mm, down +)\"\n"
                "plot $envelope using 1:(1000*$3) with linespoints lw 1.5 pt 7 ps 0.6 title "
                "\"max w\", \\\n     $envelope using 1:(1000*$4) with linespoints lw 1.5 pt 7 "
                "ps 0.6 title \"min w\"\n");
    mlpv__gp(&b, "unset multiplot\n");
    mlpv_status s = b.bad ? MLPV_FAIL(err, MLPV_ENOMEM, "plot script")
                          : mlpv_plot_script(dir, "envelope.gp", b.s, "envelope.png", run, err);
    free(b.s);
    return s;
}
