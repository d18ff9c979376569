/* The periodic stream as one plant: the vehicles that are on the span at once, each
 * spacing apart, on a view of the continuum (mlpv/stream.h). */
#include "mlpv/stream.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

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
