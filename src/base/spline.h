/* Not-a-knot cubic splines through tabulated columns, private to the library: the slopes at
 * the knots, then value and slope anywhere as a cubic Hermite interpolant. Shared by the
 * table continua (modes_table.c, continuum_complex_modes.c), whose columns are mode shapes. */
#ifndef MLPV_SPLINE_H
#define MLPV_SPLINE_H

/* Not-a-knot cubic spline slopes s (n x N, column-major) of the N columns of y (n x N,
 * column-major) on the n >= 4 strictly increasing knots x. Returns dgtsv's info (0 on
 * success), or -100 when out of memory. */
int mlpv__spline_slopes(int n, int N, const double *x, const double *y, double *s);

/* Where a point falls among the knots, and the cubic Hermite basis there: found once per
 * point, then applied to each column. */
typedef struct {
    int lo;                    /* interval [x_lo, x_lo+1] */
    double h;                  /* its width */
    double h00, h10, h01, h11; /* basis */
    double d00, d10, d11;      /* its derivative, times h (d01 = -d00) */
} mlpv_spline_at;

/* The interval of xq among the n >= 2 increasing knots x (binary search; the first or the
 * last interval when xq is outside, and the caller decides what that means). */
mlpv_spline_at mlpv__spline_locate(int n, const double *x, double xq);

/* Inline: called for every column in each evaluation of a continuum, the inner loop of a
 * simulation. y and s are one column's knot values and slopes. */
static inline double mlpv__spline_value(const mlpv_spline_at *a, const double *y, const double *s)
{
    int lo = a->lo;
    double h = a->h;
    return a->h00 * y[lo] + a->h10 * h * s[lo] + a->h01 * y[lo + 1] + a->h11 * h * s[lo + 1];
}

static inline double mlpv__spline_deriv(const mlpv_spline_at *a, const double *y, const double *s)
{
    int lo = a->lo;
    return (a->d00 * (y[lo] - y[lo + 1])) / a->h + a->d10 * s[lo] + a->d11 * s[lo + 1];
}

#endif
