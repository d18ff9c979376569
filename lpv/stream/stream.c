/* Periodic streams: the K-copy plant, and the period map at every speed (mlpv/stream.h). */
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

/* Offset of the vehicle's last contact behind its front one (m). */
static double last_offset(const mlpv_vehicle *v)
{
    double a = 0;
    for (int k = 0; k < v->nc; k++)
        a = fmax(a, v->offset[k]);
    return a;
}

int mlpv_stream_vehicles(const mlpv_plant *p, double spacing)
{
    if (!p || p->nveh < 1 || !(spacing > 0)) return 0;
    /* copy k touches the span during [0, T) iff k * spacing < L + a; the 1e-9 keeps an
     * exact multiple from adding a copy that only arrives at the exit */
    double n = (p->cont->length + last_offset(&p->veh[0])) / spacing;
    return (int)fmax(1, ceil(n - 1e-9));
}

/* The continuum's data shared, its arrays copied: mlpv_continuum_free releases the copy
 * only (no free_impl), so the view must go before the original. */
static mlpv_status continuum_view(const mlpv_continuum *c, mlpv_continuum **out, mlpv_error *err)
{
    int N = c->nmodes;
    mlpv_continuum *v = calloc(1, sizeof *v);
    if (!v) return MLPV_FAIL(err, MLPV_ENOMEM, "continuum view");
    *v = *c;
    v->free_impl = NULL;
    v->a11 = malloc((size_t)N * sizeof(double)), v->a12 = malloc((size_t)N * sizeof(double));
    v->a21 = malloc((size_t)N * sizeof(double)), v->a22 = malloc((size_t)N * sizeof(double));
    if (!v->a11 || !v->a12 || !v->a21 || !v->a22) {
        mlpv_continuum_free(v);
        return MLPV_FAIL(err, MLPV_ENOMEM, "continuum view");
    }
    memcpy(v->a11, c->a11, (size_t)N * sizeof(double));
    memcpy(v->a12, c->a12, (size_t)N * sizeof(double));
    memcpy(v->a21, c->a21, (size_t)N * sizeof(double));
    memcpy(v->a22, c->a22, (size_t)N * sizeof(double));
    *out = v;
    return MLPV_OK;
}

mlpv_status mlpv_stream_plant(const mlpv_plant *p, double spacing, double speed, int count,
                              int ahead, mlpv_plant **out, mlpv_error *err)
{
    if (!p || !out) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    *out = NULL;
    if (p->nveh < 1) return MLPV_FAIL(err, MLPV_EINVAL, "the plant has no vehicle to repeat");
    if (!(spacing > 0 && isfinite(spacing)))
        return MLPV_FAIL(err, MLPV_EINVAL, "stream spacing must be > 0 (got %g)", spacing);
    if (!(speed > 0 && isfinite(speed)))
        return MLPV_FAIL(err, MLPV_EINVAL, "stream speed must be > 0 (got %g)", speed);
    if (count < 1 || count > 100000)
        return MLPV_FAIL(err, MLPV_EINVAL, "stream of %d vehicles (1..100000)", count);
    const mlpv_vehicle *v0 = &p->veh[0];
    double dir = v0->speed != 0 ? (v0->speed > 0 ? 1 : -1) : (v0->acceleration < 0 ? -1 : 1);
    double entry = dir > 0 ? 0 : p->cont->length;
    mlpv_continuum *cv = NULL;
    mlpv_vehicle *veh = calloc((size_t)count, sizeof *veh);
    int made = 0;
    mlpv_status s = MLPV_OK;
    if (!veh) return MLPV_FAIL(err, MLPV_ENOMEM, "%d stream vehicles", count);
    for (; made < count; made++) {
        double front = entry + dir * (ahead ? 1 : -1) * made * spacing;
        if ((s = mlpv_vehicle_copy(&veh[made], v0, err))) goto done;
        if ((s = mlpv_vehicle_set_motion(&veh[made], front, dir * speed, 0, err))) {
            made++;
            goto done;
        }
    }
    if ((s = continuum_view(p->cont, &cv, err))) goto done;
    s = mlpv_plant_create(cv, veh, count, NULL, p->gravity, MLPV_CONTACT_BILATERAL, out, err);
done:
    if (s) {
        mlpv_continuum_free(cv);
        for (int k = 0; k < made; k++)
            mlpv_vehicle_clear(&veh[k]);
        free(veh);
    }
    return s;
}

void mlpv_stream_result_free(mlpv_stream_result *r)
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
        mlpv_stream_period_free(&per);
        if (o->progress) o->progress(o->progress_ctx, (double)(i + 1) / ns);
    }
done:
    mlpv_stream_period_free(&per);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    r->seconds = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    if (s) mlpv_stream_result_free(r);
    return s;
}
