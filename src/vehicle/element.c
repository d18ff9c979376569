/* A vehicle's nonlinear elements: preload and tangents from the laws, the correction
 * the plant adds to the linear model, and the element list of a vehicle (mlpv/element.h). */
#include "mlpv/element.h"
#include "element_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

mlpv_status mlpv_element_prepare(mlpv_element *e, mlpv_error *err)
{
    if (!e) return MLPV_FAIL(err, MLPV_EINVAL, "element is NULL");
    if (e->damper.kind == MLPV_LAW_BUMP_STOP)
        return MLPV_FAIL(err, MLPV_EINVAL, "%s: a bump_stop is a spring law, not a damper's",
                         e->name);
    if (e->spring.kind == MLPV_LAW_BILINEAR || e->spring.kind == MLPV_LAW_COULOMB)
        return MLPV_FAIL(err, MLPV_EINVAL, "%s: %s is a damper law, not a spring's", e->name,
                         e->spring.kind == MLPV_LAW_BILINEAR ? "bilinear" : "coulomb");
    mlpv_status s = mlpv_law_solve(&e->spring, e->static_force, &e->delta0, err);
    if (s) return s;
    e->spring.origin = e->delta0;
    double f0;
    mlpv_law_eval(&e->spring, e->delta0, NULL, &e->k0);
    mlpv_law_eval(&e->damper, 0.0, &f0, &e->c0);
    if (!(e->k0 > 0))
        return MLPV_FAIL(err, MLPV_EINVAL,
                         "%s: the spring's stiffness at static equilibrium must be > 0 (got %g "
                         "at deflection %g)",
                         e->name, e->k0, e->delta0);
    if (!(e->c0 >= 0) || f0 != 0)
        return MLPV_FAIL(err, MLPV_EINVAL,
                         "%s: the damper must be passive at rest (force %g, rate %g)", e->name, f0,
                         e->c0);
    return MLPV_OK;
}

/* f(x0 + dx) - f(x0) - f'(x0) dx and its derivative; exactly 0 for a linear law. */
static void law_correction(const mlpv_law *l, double x0, double t0, double dx, double *c,
                           double *dc)
{
    if (l->kind == MLPV_LAW_LINEAR) {
        *c = 0, *dc = 0;
        return;
    }
    double f, d, f0;
    mlpv_law_eval(l, x0 + dx, &f, &d);
    mlpv_law_eval(l, x0, &f0, NULL);
    *c = f - f0 - t0 * dx, *dc = d - t0;
}

void mlpv__element_correction(const mlpv_element *e, double delta, double rate, double *dF,
                             double *ka, double *ca)
{
    double cs, dks, cd, dcd;
    law_correction(&e->spring, e->delta0, e->k0, delta, &cs, &dks);
    law_correction(&e->damper, 0.0, e->c0, rate, &cd, &dcd);
    if (dF) *dF = cs + cd;
    if (ka) *ka = dks;
    if (ca) *ca = dcd;
}

mlpv_status mlpv_vehicle_add_element(mlpv_vehicle *v, const mlpv_element *e, mlpv_error *err)
{
    if (!v || !e) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    if (e->ns != v->ns || v->ns > MLPV_ELEMENT_MAX_STATES)
        return MLPV_FAIL(err, MLPV_EINVAL,
                         "element %s: for %d states, the vehicle has %d (at most %d)", e->name,
                         e->ns, v->ns, MLPV_ELEMENT_MAX_STATES);
    if (e->contact >= v->nc)
        return MLPV_FAIL(err, MLPV_EINVAL, "element %s: no contact %d", e->name, e->contact);
    mlpv_element *n = realloc(v->elem, (size_t)(v->nelem + 1) * sizeof *n);
    if (!n) return MLPV_FAIL(err, MLPV_ENOMEM, "element");
    v->elem = n;
    mlpv_element *d = &n[v->nelem];
    *d = *e;
    memset(&d->spring, 0, sizeof d->spring);
    memset(&d->damper, 0, sizeof d->damper);
    mlpv_status s;
    if ((s = mlpv_law_copy(&d->spring, &e->spring, err))) return s;
    if ((s = mlpv_law_copy(&d->damper, &e->damper, err))) {
        mlpv_law_clear(&d->spring);
        return s;
    }
    v->nelem++;
    return MLPV_OK;
}

mlpv_element *mlpv_vehicle_element(mlpv_vehicle *v, const char *name)
{
    for (int e = 0; v && name && e < v->nelem; e++)
        if (!strcmp(v->elem[e].name, name)) return &v->elem[e];
    return NULL;
}
