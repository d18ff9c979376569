/* Nonlinear elements in the plant: each element's deflection, rate and correction at a
 * state (for the right-hand side and the root functions), and the vehicles' tangent
 * matrices with the elements linearised at a state (Jacobian, Newton solver) or at the
 * stated points of a frozen analysis. See mlpv/element.h for the model. */
#include "mlpv/element.h"
#include "element_impl.h"
#include "plant_impl.h"

#include <string.h>

static double dot(int n, const double *a, const double *b)
{
    double s = 0;
    for (int i = 0; i < n; i++)
        s += a[i] * b[i];
    return s;
}

/* Vehicle v's elements at its states xv and contact velocities u: deflections, rates, the
 * corrections dF and their derivatives. A contact element in flight carries nothing (the
 * flight terms remove its whole force), so its correction is 0 there. */
void mlpv__plant_eval_elements(const mlpv_plant *p, mlpv_plant_work *w, int v, const double *xv,
                              const double *u, const int *in_contact, int j0)
{
    const mlpv_vehicle *veh = &p->veh[v];
    for (int e = 0; e < veh->nelem; e++) {
        const mlpv_element *el = &veh->elem[e];
        int i = w->eoff[v] + e;
        double delta = dot(veh->ns, el->a, xv), rate = dot(veh->ns, el->r, xv);
        for (int k = 0; k < veh->nc; k++)
            rate += el->q[k] * u[k];
        w->edelta[i] = delta, w->erate[i] = rate;
        if (el->contact >= 0 && in_contact && !in_contact[j0 + el->contact])
            w->edF[i] = w->eka[i] = w->eca[i] = 0;
        else
            mlpv__element_correction(el, delta, rate, &w->edF[i], &w->eka[i], &w->eca[i]);
    }
}

void mlpv__plant_element_state(const mlpv_plant *p, mlpv_plant_work *w, double t, const double *x)
{
    mlpv__plant_geometry(p, w, t);
    mlpv__plant_eval_u(p, w, x);
    for (int v = 0, j0 = 0; v < p->nveh; j0 += p->veh[v].nc, v++)
        if (p->veh[v].nelem)
            mlpv__plant_eval_elements(p, w, v, x + p->veh_offset[v], w->u + j0, NULL, j0);
}

/* Vehicle v's matrices plus the elements' rank-1 tangents (their ka, ca in w):
 * A += F (ka a + ca r)^T, B += F ca q^T, C += h (ka a + ca r)^T, D += h ca q^T. */
static void add_tangents(const mlpv_plant *p, mlpv_plant_work *w, int v)
{
    const mlpv_vehicle *veh = &p->veh[v];
    int nv = veh->ns, nc = veh->nc;
    double *A = w->tbuf + w->toff[v], *B = A + nv * nv, *C = B + nv * nc, *D = C + nc * nv;
    memcpy(A, w->mA[v], (size_t)(nv * nv) * sizeof(double));
    memcpy(B, w->mB[v], (size_t)(nv * nc) * sizeof(double));
    memcpy(C, w->mC[v], (size_t)(nc * nv) * sizeof(double));
    memcpy(D, w->mD[v], (size_t)(nc * nc) * sizeof(double));
    for (int e = 0; e < veh->nelem; e++) {
        const mlpv_element *el = &veh->elem[e];
        double ka = w->eka[w->eoff[v] + e], ca = w->eca[w->eoff[v] + e];
        if (ka == 0 && ca == 0) continue;
        for (int q = 0; q < nv; q++) {
            double g = ka * el->a[q] + ca * el->r[q];
            if (g == 0) continue;
            for (int i = 0; i < nv; i++)
                A[i + q * nv] += el->F[i] * g;
            for (int k = 0; k < nc; k++)
                C[k + q * nc] += el->h[k] * g;
        }
        for (int l = 0; l < nc; l++) {
            double g = ca * el->q[l];
            if (g == 0) continue;
            for (int i = 0; i < nv; i++)
                B[i + l * nv] += el->F[i] * g;
            for (int k = 0; k < nc; k++)
                D[k + l * nc] += el->h[k] * g;
        }
    }
    w->mA[v] = A, w->mB[v] = B, w->mC[v] = C, w->mD[v] = D;
}

void mlpv__plant_tangent(const mlpv_plant *p, mlpv_plant_work *w, const double *x,
                        const int *in_contact)
{
    if (!x || w->nelem == 0) return;
    mlpv__plant_eval_u(p, w, x);
    for (int v = 0, j0 = 0; v < p->nveh; j0 += p->veh[v].nc, v++) {
        if (!p->veh[v].nelem) continue;
        mlpv__plant_eval_elements(p, w, v, x + p->veh_offset[v], w->u + j0, in_contact, j0);
        add_tangents(p, w, v);
    }
    mlpv__plant_eval_dy(p, w);
}

/* Frozen analysis: the tangents at the elements' stated points (lin_delta, lin_rate). */
void mlpv__plant_tangent_stated(const mlpv_plant *p, mlpv_plant_work *w)
{
    for (int v = 0; v < p->nveh; v++) {
        const mlpv_vehicle *veh = &p->veh[v];
        if (!veh->nelem) continue;
        for (int e = 0; e < veh->nelem; e++) {
            const mlpv_element *el = &veh->elem[e];
            int i = w->eoff[v] + e;
            w->eka[i] = w->eca[i] = 0;
            if (el->lin_set)
                mlpv__element_correction(el, el->lin_delta, el->lin_rate, NULL, &w->eka[i],
                                        &w->eca[i]);
        }
        add_tangents(p, w, v);
    }
    mlpv__plant_eval_dy(p, w);
}

const char *mlpv_plant_linearization(const mlpv_plant *p)
{
    for (int v = 0; p && v < p->nveh; v++)
        for (int e = 0; e < p->veh[v].nelem; e++)
            if (p->veh[v].elem[e].lin_set) return "linearize_at";
    return "static_equilibrium";
}
