/* gnuplot scripts for the analysis: stability and norms against position, the position x
 * speed map of the abscissa, and root loci coloured by position (mlpv/report_analyze.h). */
#include "mlpv/report_analyze.h"

#include "mlpv/plot.h"

#include "gpbuf.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>


static int any_positive(const mlpv_analysis *r, const double *v)
{
    for (int k = 0; k < r->npoints; k++)
        if (isfinite(v[k]) && v[k] > 0) return 1;
    return 0;
}

/* One line per speed of column col of analyze.csv against position. */
static void per_speed(mlpv_gpbuf *b, const mlpv_analysis *r, int col, const char *label)
{
    int nsp = r->nspeeds > 0 ? r->nspeeds : 1;
    mlpv__gp(b, "plot ");
    for (int s = 0; s < nsp; s++) {
        mlpv__gp(b,
           "%s\"analyze.csv\" skip 1 every %d::%d using 1:%d with linespoints pt 7 ps 0.4 lw 1.5 ",
           s ? ", \\\n     " : "", nsp, s, col);
        if (r->nspeeds > 0)
            mlpv__gp(b, "title \"%g m/s\"", r->speed[s]);
        else
            mlpv__gp(b, "title "), mlpv__gp_string(b, label);
    }
    mlpv__gp(b, "\n");
}

static mlpv_status finish(const char *dir, mlpv_gpbuf *b, const char *gpname, const char *png, int run,
                          mlpv_error *err)
{
    mlpv_status s = b->bad ? MLPV_FAIL(err, MLPV_ENOMEM, "%s", gpname)
                           : mlpv_plot_script(dir, gpname, b->s, png, run, err);
    free(b->s);
    memset(b, 0, sizeof *b);
    return s;
}

static void head(mlpv_gpbuf *b, const char *png, int w, int h, const char *what)
{
    mlpv__gp(b, "# Drawn by mlpv analyze: %s. Restyle and rerun inside this folder with gnuplot.\n",
            what); /* what: a constant */
    mlpv__gp_preamble(b, png, w, h);
    mlpv__gp(b, "set grid\nset key outside right top\nset lmargin 12\nset rmargin 22\n");
}

mlpv_status mlpv_plot_analyze(const char *dir, const char *title, const mlpv_analysis *r,
                              int with_eig, int run, mlpv_error *err)
{
    if (!dir || !r || r->npoints < 1) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    int o = r->nspeeds > 0 ? 1 : 0; /* the speed column shifts the rest */
    int c_abs = 3 + o, c_damp = 4 + o, c_h2 = 5 + o, c_hinf = 6 + o;
    mlpv_gpbuf b = {0};
    mlpv_status s;

    head(&b, "stability.png", 1000, 800, "frozen spectral abscissa and minimum damping");
    mlpv__gp(&b, "set multiplot layout 2,1 title ");
    mlpv__gp_string(&b, title);
    mlpv__gp(&b, "\nset xlabel \"\"\nset format x \"\"\nset ylabel \"spectral abscissa (1/s)\"\n"
           "set arrow 1 from graph 0, first 0 to graph 1, first 0 nohead dt 2 lc rgb \"red\"\n");
    per_speed(&b, r, c_abs, "abscissa");
    mlpv__gp(&b, "unset arrow 1\nset format x \"%%g\"\nset xlabel \"position of vehicle 1's front "
           "contact (m)\"\nset ylabel \"minimum damping ratio\"\n");
    per_speed(&b, r, c_damp, "min damping");
    mlpv__gp(&b, "unset multiplot\n");
    if ((s = finish(dir, &b, "stability.gp", "stability.png", run, err))) return s;

    int any_norm = 0; /* no norm computed (compute without h2 and hinf): no norms plot */
    for (int k = 0; k < r->npoints; k++)
        any_norm |= !isnan(r->h2[k]) || !isnan(r->hinf[k]);
    if (any_norm) {
        head(&b, "norms.png", 1000, 800, "frozen H2 and H-infinity norms");
        mlpv__gp(&b, "set multiplot layout 2,1 title ");
        mlpv__gp_string(&b, title);
        mlpv__gp(&b, "\nset logscale y\nset format x \"\"\nset ylabel \"H2 norm\"\n");
        if (any_positive(r, r->h2))
            per_speed(&b, r, c_h2, "H2");
        else /* D != 0 or unstable everywhere: nothing finite to draw */
            mlpv__gp(&b, "unset logscale y\nset yrange [0:1]\nset label 1 \"H2 norm infinite (or not "
                   "computed) at every point\" at graph 0.5, 0.5 center\nplot NaN notitle\n"
                   "unset label 1\nset yrange [*:*]\nset logscale y\n");
        mlpv__gp(&b, "set format x \"%%g\"\nset xlabel \"position of vehicle 1's front contact (m)\"\n"
               "set ylabel \"H-infinity norm\"\n");
        if (any_positive(r, r->hinf))
            per_speed(&b, r, c_hinf, "H-infinity");
        else
            mlpv__gp(&b, "unset logscale y\nset yrange [0:1]\nset label 1 \"H-infinity norm infinite, zero "
                   "or not computed at every point\" at graph 0.5, 0.5 center\nplot NaN notitle\n");
        mlpv__gp(&b, "unset multiplot\n");
        if ((s = finish(dir, &b, "norms.gp", "norms.png", run, err))) return s;
    }

    if (r->nspeeds > 0) {
        /* Cells at the real speeds: each speed's band reaches halfway to its neighbours
         * (the end bands as far out as in), so uneven speeds leave no gap; positions
         * are evenly spaced. A diverging scale centred on 0: stable blue, unstable red. */
        int nsp = r->nspeeds;
        double dx = r->npos > 1 ? fabs(r->position[nsp] - r->position[0]) : 1, amax = 0;
        for (int k = 0; k < r->npoints; k++)
            if (isfinite(r->abscissa[k])) amax = fmax(amax, fabs(r->abscissa[k]));
        if (!(amax > 0)) amax = 1;
        head(&b, "heatmap.png", 1000, 700, "frozen spectral abscissa over position and speed");
        mlpv__gp(&b, "set title ");
        mlpv__gp_string(&b, title);
        mlpv__gp(&b, "\n# the band of each speed: [ylo, yhi]\n");
        for (int side = 0; side < 2; side++) {
            mlpv__gp(&b, "%s(v) = ", side ? "yhi" : "ylo");
            for (int i = 0; i < nsp; i++) {
                double v = r->speed[i], lo, hi;
                double gl = i > 0 ? v - r->speed[i - 1] : nsp > 1 ? r->speed[1] - v : 1;
                double gh = i + 1 < nsp ? r->speed[i + 1] - v : nsp > 1 ? v - r->speed[i - 1] : 1;
                lo = v - gl / 2, hi = v + gh / 2;
                mlpv__gp(&b, "v == %.10g ? %.10g : ", v, side ? hi : lo);
            }
            mlpv__gp(&b, "NaN\n");
        }
        mlpv__gp(&b,
           "set xlabel \"position of vehicle 1's front contact (m)\"\nset ylabel \"speed "
           "(m/s)\"\nset cblabel \"spectral abscissa (1/s): < 0 stable, > 0 unstable\"\n"
           "set cbrange [%.10g:%.10g]\nset palette defined (0 \"#2166ac\", 0.5 \"#f7f7f7\", 1 "
           "\"#b2182b\")\nunset key\n"
           "plot \"analyze.csv\" skip 1 using 1:2:($1-%.10g):($1+%.10g):(ylo($2)):(yhi($2)):%d "
           "with boxxyerror fs solid noborder lc palette\n",
           -amax, amax, dx / 2, dx / 2, c_abs);
        if ((s = finish(dir, &b, "heatmap.gp", "heatmap.png", run, err))) return s;
    }

    if (!with_eig) return MLPV_OK;
    int nsp = r->nspeeds > 0 ? r->nspeeds : 1, nx = r->nx, c_re = 2 + o, c_im = 3 + o, upper = 0;
    for (size_t k = 0; k < (size_t)r->npoints * nx; k++)
        upper |= r->eig_im[k] > 0;
    head(&b, "rootloci.png", 1000, 800, "root loci of the frozen eigenvalues over position");
    mlpv__gp(&b, "set title ");
    if (r->nspeeds > 0) {
        char t[64];
        snprintf(t, sizeof t, ": root loci at %g m/s", r->speed[0]);
        mlpv__gp_string2(&b, title, t);
    } else {
        mlpv__gp_string(&b, title);
    }
    char yexpr[96];
    if (upper)
        snprintf(yexpr, sizeof yexpr, "column(%d) > 0 ? column(%d) : NaN", c_im, c_im);
    else
        snprintf(yexpr, sizeof yexpr, "column(%d)", c_im);
    mlpv__gp(&b,
       "\nset xlabel \"Re (1/s)\"\nset ylabel \"Im (rad/s)%s\"\nset cblabel \"position of "
       "vehicle 1 (m)\"\nunset key\n%s"
       "plot for [b=0:%d] \"eig.csv\" skip 1 every %d::b using %d:(%s):1 with lines lw 1.5 "
       "lc palette\n",
       upper ? ", upper half plane, log scale" : "", upper ? "set logscale y\n" : "", nx - 1,
       nsp * nx, c_re, yexpr);
    return finish(dir, &b, "rootloci.gp", "rootloci.png", run, err);
}
