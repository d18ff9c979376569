/* The fixed-structure comparison of `mlpv synthesize SCENARIO` (mlpv/synthesize.h): the law
 * that fits the section's channels tuned by mlpv_tune, the code `mlpv tune` runs (NLopt's
 * stages, the best point kept and re-evaluated), on the synthesis objective itself: the worst
 * frozen H-infinity norm of the weighted generalized plant (noises and effort included)
 * closed by the law as the static output feedback u = -g y, over the synthesis grid. */
#include "mlpv/synthesize.h"

#include "mlpv/synth.h"
#include "synthesize_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The static law u_iu = -g y_iy (other gains zero) as a controller of order 0. */
static mlpv_status static_law(const mlpv_lpvsys *sys, int iu, int iy, double g, mlpv_lpvsyn_of_result *r,
                              mlpv_error *err)
{
    memset(r, 0, sizeof *r);
    int n = sys->npoints, nu = sys->partition[1], ny = sys->partition[3];
    r->npoints = n, r->nu = nu, r->ny = ny, r->nx = 0, r->nparams = 1;
    r->AK = calloc((size_t)n, sizeof *r->AK), r->BK = calloc((size_t)n, sizeof *r->BK);
    r->CK = calloc((size_t)n, sizeof *r->CK), r->DK = calloc((size_t)n, sizeof *r->DK);
    if (!r->AK || !r->BK || !r->CK || !r->DK) return MLPV_FAIL(err, MLPV_ENOMEM, "static law");
    mlpv_status st = MLPV_OK;
    for (int k = 0; k < n && !st; k++)
        if (!(st = mlpv_mat_alloc(&r->AK[k], 0, 0, err)) && !(st = mlpv_mat_alloc(&r->BK[k], 0, ny, err)) &&
            !(st = mlpv_mat_alloc(&r->CK[k], nu, 0, err)) && !(st = mlpv_mat_alloc(&r->DK[k], nu, ny, err)))
            MLPV_AT(&r->DK[k], iu, iy) = -g;
    return st;
}

mlpv_status mlpv__synthesize_static_close(const mlpv_lpvsys *sys, int iu, int iy, double g, mlpv_lpvsys *cl,
                                         mlpv_error *err)
{
    mlpv_lpvsyn_of_result r;
    mlpv_status st = static_law(sys, iu, iy, g, &r, err);
    if (!st) st = mlpv_synthesize_close_frozen(sys, &r, 0, cl, err);
    mlpv_lpvsyn_of_result_clear(&r);
    return st;
}

typedef struct {
    const mlpv_lpvsys *sys;
    int iu, iy, ix; /* actuator, measurement, the gain's index among tune's parameters */
} law_ctx;

/* mlpv_tune_frozen_fn: the law at x closed on the generalized plant, each point's norm. */
static mlpv_status frozen_points(void *ctx, const double *x, double *fk, double *abscissa, mlpv_error *err)
{
    const law_ctx *c = ctx;
    mlpv_lpvsys cl;
    memset(&cl, 0, sizeof cl);
    mlpv_lpvsys_frozen_result fr;
    memset(&fr, 0, sizeof fr);
    mlpv_status st = mlpv__synthesize_static_close(c->sys, c->iu, c->iy, x ? x[c->ix] : 0, &cl, err);
    if (!st) st = mlpv_lpvsys_frozen_analysis(&cl, 0, cl.nu, 0, cl.ny, &fr, err);
    *abscissa = -INFINITY;
    for (int k = 0; !st && k < fr.npoints; k++) {
        fk[k] = fr.abscissa[k] < 0 && isfinite(fr.hinf[k]) ? fr.hinf[k] : INFINITY;
        *abscissa = fmax(*abscissa, fr.abscissa[k]);
    }
    mlpv_lpvsys_frozen_result_clear(&fr);
    mlpv_lpvsys_clear(&cl);
    return st;
}

/* The law of the channels into ts->k: velocity feedback (first f@X, first v@Y) or the
 * suspension state feedback on the stroke of vehicle V (its gain alone free). */
static mlpv_status law(const mlpv_plant *p, const mlpv_synthesize_spec *s, mlpv_tune_spec *ts, law_ctx *c,
                       mlpv_error *err)
{
    mlpv_controller *k = &ts->k;
    c->iu = 0, c->iy = -1, c->ix = 0;
    if (s->susp_vehicle) {
        int v = s->susp_vehicle - 1, q, set = 0;
        double G[8], h[MLPV_MAX_CONTACTS];
        if (s->ny != 1 || !mlpv_lpv_susp_actuator(&p->veh[v], G, h, &q))
            return MLPV_FAIL(err, MLPV_EINVAL, "no stroke measurement: no suspension law to compare");
        char gain[MLPV_SYNTH_NAME];
        snprintf(gain, sizeof gain, "k_%s", p->veh[v].state_name[q]);
        const char *g[1] = {gain};
        /* shared when V is the only suspended vehicle (the gain is then "k_e", as a tune
         * section names it), else one set per vehicle */
        mlpv_status st = mlpv_controller_set_suspension(k, p, MLPV_SUSP_STATE_FEEDBACK, 1, 1, g, 0, NULL, err);
        int nsusp = 0;
        for (int w = 0; !st && w < p->nveh; w++) nsusp += mlpv_controller_vehicle_set(k, p, w, NULL) != 0;
        if (!st && nsusp > 1) {
            mlpv_controller_init(k);
            st = mlpv_controller_set_suspension(k, p, MLPV_SUSP_STATE_FEEDBACK, 0, 1, g, 0, NULL, err);
        }
        if (st) return st;
        if (!mlpv_controller_vehicle_set(k, p, v, &set))
            return MLPV_FAIL(err, MLPV_EINVAL, "vehicle %d is not under the suspension law", v + 1);
        c->iy = 0, c->ix = set; /* one gain per set: every other vehicle's fixed at 0 */
        for (int i = 0; i < k->np; i++) ts->lo[i] = ts->hi[i] = 0;
        return MLPV_OK;
    }
    for (int i = 0; i < s->ny && c->iy < 0; i++)
        if (s->y[i][0] == 'v') c->iy = i;
    if (c->iy < 0) return MLPV_FAIL(err, MLPV_EINVAL, "no velocity measurement: no velocity feedback to compare");
    return mlpv_controller_set_structure(k, p, MLPV_STRUCT_VELOCITY_FEEDBACK, 0, strtod(s->y[c->iy] + 2, NULL),
                                         s->actuator[0], err);
}

mlpv_status mlpv_synthesize_tune(const mlpv_plant *p, const mlpv_synthesize_spec *s, const mlpv_lpvsys *sys,
                                 mlpv_tune_spec *ts, mlpv_tune_result *res, int *iy, mlpv_error *err)
{
    if (!p || !s || !sys || !ts || !res || !iy) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    memset(res, 0, sizeof *res);
    *iy = -1;
    mlpv_tune_spec_default(ts, p);
    law_ctx *c = malloc(sizeof *c);
    if (!c) return MLPV_FAIL(err, MLPV_ENOMEM, "comparison");
    c->sys = sys;
    mlpv_status st = law(p, s, ts, c, err);
    *iy = c->iy;
    if (!st) {
        ts->lo[c->ix] = s->compare_bounds[0], ts->hi[c->ix] = s->compare_bounds[1];
        ts->k.value[c->ix] = s->compare_bounds[0];
        ts->ninputs = s->nw, ts->noutputs = s->nz; /* for the record: the objective is frozen() */
        for (int i = 0; i < s->nw; i++) snprintf(ts->inputs[i], sizeof ts->inputs[i], "%s", s->w[i]);
        for (int i = 0; i < s->nz; i++) snprintf(ts->outputs[i], sizeof ts->outputs[i], "%s", s->z[i]);
        ts->npos = sys->npoints, ts->from = s->from, ts->to = s->to;
        ts->grid_given = 1;
        ts->gradient = MLPV_GRADIENT_FD;
        ts->frozen = frozen_points, ts->frozen_ctx = c;
        st = mlpv_tune(p, ts, NULL, res, err);
        ts->frozen = NULL, ts->frozen_ctx = NULL;
    }
    free(c);
    return st;
}
