/* Per curve the smallest and largest sample of each time bin, for the plots
 * (plot_data.h). */
#include "plot_data.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

mlpv_status mlpv__plot_data_open(mlpv__plot_data *d, const char *dir, const char *name,
                                 mlpv_error *err)
{
    d->name = name, d->bytes = 0, d->bad = 0;
    return mlpv__afile_open(&d->f, dir, name, err);
}

static void put(mlpv__plot_data *d, double t, double y, long *count)
{
    double p[2] = {t, y * d->mul / d->div};
    if (fwrite(p, sizeof p[0], 2, d->f.f) != 2 && !d->bad) d->bad = errno ? errno : EIO;
    d->bytes += (long)sizeof p, (*count)++;
}

/* Emit samples i and j of a bin (its min and max) in time order, each once. */
static void put_pair(mlpv__plot_data *d, const double *t, const double *y, size_t stride,
                     long i, long j, long *last, long *count)
{
    long a = i < j ? i : j, b = i < j ? j : i;
    if (a >= 0 && a != *last) put(d, t[a], y[(size_t)a * stride], count), *last = a;
    if (b >= 0 && b != *last) put(d, t[b], y[(size_t)b * stride], count), *last = b;
}

void mlpv__plot_data_curve(mlpv__plot_data *d, mlpv_gpbuf *b, const double *t, const double *y,
                           size_t stride, long n, double mul, double div)
{
    long skip = d->bytes, count = 0, last = -1;
    d->mul = mul, d->div = div;
    if (n > 0 && n <= 2 * MLPV__PLOT_BINS + 2) { /* few enough: every sample */
        for (long k = 0; k < n; k++) put(d, t[k], y[(size_t)k * stride], &count);
    } else if (n > 0) {
        double t0 = t[0], span = t[n - 1] - t[0];
        long lo = -1, hi = -1, bin = -1;
        put_pair(d, t, y, stride, 0, 0, &last, &count); /* the first sample */
        for (long k = 0; k < n; k++) {
            double f = span > 0 ? (t[k] - t0) / span * MLPV__PLOT_BINS : 0;
            long bk = f >= MLPV__PLOT_BINS ? MLPV__PLOT_BINS - 1 : (long)f;
            if (bk != bin) { /* the previous bin is complete */
                put_pair(d, t, y, stride, lo, hi, &last, &count);
                bin = bk, lo = hi = -1;
            }
            double v = y[(size_t)k * stride];
            if (isnan(v)) continue; /* neither a minimum nor a maximum */
            if (lo < 0 || v < y[(size_t)lo * stride]) lo = k;
            if (hi < 0 || v > y[(size_t)hi * stride]) hi = k;
        }
        put_pair(d, t, y, stride, lo, hi, &last, &count);
        put_pair(d, t, y, stride, n - 1, n - 1, &last, &count); /* the last sample */
    }
    mlpv__gp_string(b, d->name);
    mlpv__gp(b, " binary skip=%ld record=%ld format='%%float64%%float64'", skip, count);
}

mlpv_status mlpv__plot_data_commit(mlpv__plot_data *d, mlpv_error *err)
{
    if (d->bad) {
        mlpv__afile_abort(&d->f);
        return MLPV_FAIL(err, MLPV_EIO, "cannot write %s: %s", d->name, strerror(d->bad));
    }
    return mlpv__afile_commit(&d->f, err);
}

void mlpv__plot_data_abort(mlpv__plot_data *d)
{
    mlpv__afile_abort(&d->f);
}
