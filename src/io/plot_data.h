/* Private: plot-sized data for the time-history plots (plot.c).
 *
 * gnuplot reads a data file once per curve: a train's 100 curves over a 20 MB simulate.csv
 * took 24 s. A plot 1000 pixels wide cannot show more than two values per curve and pixel
 * column, so each curve is cut into MLPV__PLOT_BINS equal stretches of time and of each
 * the smallest and the largest sample are kept, in time order, with their own times, and
 * the first and the last sample of the curve: at most 2 bins + 2 points, among them the
 * curve's exact maximum and minimum (a curve of fewer samples is kept whole). The curves
 * go one after another into one file of native float64 pairs (t, y) that gnuplot reads as
 * `binary skip=OFFSET record=COUNT format='%float64%float64'`, each curve by itself.
 *
 * The values are in the plot's unit (mm, kN), scaled here as gnuplot would have scaled
 * them, y * mul / div in double (bit for bit its `using 1:(1000*$2)`): a `using` with an
 * expression costs gnuplot two signal-handler swaps (three system calls) per point, 38 of
 * simulate.gp's 166 ms for the paper's platoon; `using 1:2` costs none. The bins are
 * chosen on the unscaled samples, so the points are those of the unscaled data. */
#ifndef MLPV_PLOT_DATA_H
#define MLPV_PLOT_DATA_H

#include "afile.h"
#include "gpbuf.h"

#define MLPV__PLOT_BINS 1000

typedef struct {
    mlpv__afile f;
    const char *name; /* the file name, for the scripts */
    long bytes;       /* written so far: the next curve's offset */
    int bad;          /* a write failed: its errno (reported at commit), else 0 */
    double mul, div;  /* the current curve's scale */
} mlpv__plot_data;

/* Open DIR/name (atomic, mlpv__afile). */
mlpv_status mlpv__plot_data_open(mlpv__plot_data *d, const char *dir, const char *name,
                                 mlpv_error *err);
/* Append the curve y[k * stride] * mul / div (k < n) against t[k] and append to b its
 * data source for a plot command: 'NAME' binary skip=.. record=.. format='%float64%float64'. */
void mlpv__plot_data_curve(mlpv__plot_data *d, mlpv_gpbuf *b, const double *t, const double *y,
                           size_t stride, long n, double mul, double div);
mlpv_status mlpv__plot_data_commit(mlpv__plot_data *d, mlpv_error *err);
void mlpv__plot_data_abort(mlpv__plot_data *d);

#endif
