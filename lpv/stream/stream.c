/* Periodic streams: the period map at every speed and its resonance curve (mlpv/stream.h). */
#include "mlpv/stream.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

void mlpv_stream_opts_default(mlpv_stream_opts *o)
{
    if (!o) return;
    memset(o, 0, sizeof *o);
    o->tol = 1e-8;
    o->min_steps = 256;
    o->max_steps = 1 << 20;
}

void mlpv_stream_result_clear(mlpv_stream_result *r)
{
    if (!r) return;
    free(r->speed), free(r->period), free(r->max_multiplier), free(r->change), free(r->steps);
    free(r->points), free(r->peak), free(r->t_peak);
    memset(r, 0, sizeof *r);
}

/* Lowest undamped frequency of the continuum (Hz): |lambda| = sqrt(det) of a mode's 2x2. */
static double lowest_frequency(const mlpv_continuum *c)
{
    double w = INFINITY;
    for (int n = 0; n < c->nmodes; n++)
        w = fmin(w, sqrt(fabs(c->a11[n] * c->a22[n] - c->a12[n] * c->a21[n])));
    return w / (2 * M_PI);
}

mlpv_status mlpv_stream_analyze(const mlpv_plant *p, const mlpv_stream_opts *o,
                                mlpv_stream_result *r, mlpv_error *err)
{
    if (!p || !o || !r) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    memset(r, 0, sizeof *r);
    if (p->nveh < 1) return MLPV_FAIL(err, MLPV_EINVAL, "the plant has no vehicle to repeat");
    if (o->nspeeds < 0 || (o->nspeeds > 0 && !o->speeds))
        return MLPV_FAIL(err, MLPV_EINVAL, "speeds are missing");
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    double own = fabs(p->veh[0].speed);
    int ns = o->nspeeds > 0 ? o->nspeeds : 1, np = o->npoints > 0 ? o->npoints : 1;
    mlpv_stream_period per;
    memset(&per, 0, sizeof per);
    mlpv_status s = MLPV_OK;
    r->nspeeds = ns, r->npoints = np, r->spacing = o->spacing;
    r->f1 = lowest_frequency(p->cont);
    r->speed = malloc((size_t)ns * sizeof(double));
    r->period = malloc((size_t)ns * sizeof(double));
    r->max_multiplier = malloc((size_t)ns * sizeof(double));
    r->change = malloc((size_t)ns * sizeof(double));
    r->steps = malloc((size_t)ns * sizeof(int));
    r->points = malloc((size_t)np * sizeof(double));
    r->peak = malloc((size_t)ns * np * sizeof(double));
    r->t_peak = malloc((size_t)ns * np * sizeof(double));
    if (!r->speed || !r->period || !r->max_multiplier || !r->change || !r->steps || !r->points ||
        !r->peak || !r->t_peak) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "stream results for %d speeds", ns);
        goto done;
    }
    for (int i = 0; i < ns; i++) {
        double v = o->nspeeds > 0 ? o->speeds[i] : own;
        if (!(v > 0 && isfinite(v))) {
            if (o->nspeeds > 0)
                s = MLPV_FAIL(err, MLPV_EINVAL, "speed %d must be > 0 (got %g)", i + 1, v);
            else
                s = MLPV_FAIL(err, MLPV_EINVAL,
                              "vehicle 1 has speed 0: a stream needs one (give analyze.speeds)");
            goto done;
        }
        if ((s = mlpv_stream_period_compute(p, v, o, &per, err))) goto done;
        r->nveh = per.nveh, r->nx = per.nx;
        r->speed[i] = v, r->period[i] = per.period, r->max_multiplier[i] = per.max_multiplier;
        r->change[i] = per.change, r->steps[i] = per.steps;
        for (int k = 0; k < np; k++) {
            r->peak[(size_t)i * np + k] = per.peak[k];
            r->t_peak[(size_t)i * np + k] = per.t_peak[k];
        }
        if (i == 0) memcpy(r->points, per.points, (size_t)np * sizeof(double));
        mlpv_stream_period_clear(&per);
        if (o->progress) o->progress(o->progress_ctx, (double)(i + 1) / ns);
    }
done:
    mlpv_stream_period_clear(&per);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    r->seconds = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    if (s) mlpv_stream_result_clear(r);
    return s;
}
