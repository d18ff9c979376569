/* Where the contacts are and what the bridge is there: contact positions and speeds, the
 * mode shapes at the contacts, the vehicles' matrices at their positions, the contact
 * motions u and their rates (plant_impl.h). Split from plant.c so that the element
 * corrections (element_law_plant.c) and the right-hand side both build on it. */
#include "mlpv/plant.h"

#include "plant_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

double mlpv_plant_schedule_front(const mlpv_plant *p, int v, const double *zeta)
{
    int sv = p->veh[v].schedule_vehicle;
    int u = sv >= 1 && sv <= p->nveh ? sv - 1 : v, j0 = 0;
    while (j0 < p->ncontacts && p->contact_veh[j0] != u) j0++;
    if (j0 >= p->ncontacts) return 0;
    return zeta[j0] - mlpv_vehicle_contact_position(&p->veh[u], 0, 0.0);
}

void mlpv_plant_contacts(const mlpv_plant *p, double t, double *zeta, double *zetadot)
{
    for (int j = 0; j < p->ncontacts; j++) {
        const mlpv_vehicle *v = &p->veh[p->contact_veh[j]];
        double pos, vel;
        mlpv_vehicle_motion(v, t, &pos, &vel);
        zeta[j] = mlpv_vehicle_contact_position(v, p->contact_local[j], pos);
        zetadot[j] = vel;
    }
}

static int on_span(const mlpv_plant *p, double x)
{
    return x >= 0 && x <= p->cont->length;
}

/* Mode shapes at the current contact positions and du'/ds for each contact. Off the span
 * they are zero (continuum.h): written once when the contact leaves, then left alone. */
void mlpv__plant_eval_contacts(const mlpv_plant *p, mlpv_plant_work *w)
{
    int ns = p->ns;
    for (int j = 0; j < p->ncontacts; j++) {
        double *bw = w->bw + (size_t)j * ns, *cw = w->cw + (size_t)j * ns;
        double *cv = w->cv + (size_t)j * ns, *cx = w->cx + (size_t)j * ns, *g = w->g + (size_t)j * ns;
        double so = p->veh[p->contact_veh[j]].sense_offset[p->contact_local[j]];
        if (!on_span(p, w->zeta[j]) && !(so != 0 && on_span(p, w->zeta[j] + so))) {
            if (w->on[j])
                for (int i = 0; i < ns; i++) bw[i] = cw[i] = cv[i] = cx[i] = g[i] = 0;
            w->on[j] = 0;
            continue;
        }
        w->on[j] = 1;
        p->cont->eval(p->cont, w->zeta[j], bw, NULL, cv, cx); /* cw: nothing reads it here */
        if (so != 0) p->cont->eval(p->cont, w->zeta[j] + so, NULL, NULL, cv, cx); /* sensor */
        for (int i = 0; i < ns; i++) g[i] = cv[i] + w->zetadot[j] * cx[i];
    }
    int j0 = 0; /* each vehicle's matrices where its (or its scheduling) front contact is */
    for (int v = 0; v < p->nveh; v++) {
        const mlpv_vehicle *veh = &p->veh[v];
        double front = veh->schedule_vehicle ? mlpv_plant_schedule_front(p, v, w->zeta)
                                             : w->zeta[j0] - mlpv_vehicle_contact_position(veh, 0, 0.0);
        mlpv_vehicle_mats(veh, front, w->mbuf + w->moff[v], &w->mA[v], &w->mB[v], &w->mC[v],
                          &w->mD[v]);
        j0 += veh->nc;
    }
}

/* dy_k/ds = sum_l D_kl g_l over the contacts l of the same vehicle. */
void mlpv__plant_eval_dy(const mlpv_plant *p, mlpv_plant_work *w)
{
    int ns = p->ns, j0 = 0;
    for (int v = 0; v < p->nveh; v++) {
        const mlpv_vehicle *veh = &p->veh[v];
        int nc = veh->nc;
        for (int k = 0; k < nc; k++) {
            double *dy = w->dy + (size_t)(j0 + k) * ns;
            memset(dy, 0, (size_t)ns * sizeof(double));
            for (int l = 0; l < nc; l++) {
                double Dkl = w->mD[v][k + l * nc];
                const double *g = w->g + (size_t)(j0 + l) * ns;
                if (Dkl != 0 && w->on[j0 + l])
                    for (int i = 0; i < ns; i++) dy[i] += Dkl * g[i];
            }
        }
        j0 += nc;
    }
}

void mlpv__plant_geometry(const mlpv_plant *p, mlpv_plant_work *w, double t)
{
    mlpv_plant_contacts(p, t, w->zeta, w->zetadot);
    mlpv__plant_eval_contacts(p, w);
    mlpv__plant_eval_dy(p, w);
}

void mlpv__plant_eval_u(const mlpv_plant *p, mlpv_plant_work *w, const double *x)
{
    int ns = p->ns;
    for (int j = 0; j < p->ncontacts; j++) {
        double h = 0, dh = 0;
        if (p->road)
            mlpv_road_eval(p->road, w->zeta[j] + p->veh[p->contact_veh[j]].sense_offset[p->contact_local[j]],
                           &h, &dh);
        /* u' = w_t + zetadot w_x + r', r = -h (SPEC: w down, h up), at the sensed point */
        w->u[j] = (w->on[j] ? mlpv__dot(ns, w->g + (size_t)j * ns, x) : 0) - w->zetadot[j] * dh;
    }
}

int mlpv_plant_road_contacts(const mlpv_plant *p)
{
    int m = 0;
    while (m < p->ncontacts && strcmp(p->veh[p->contact_veh[m]].model, "controller") != 0)
        m++;
    return m;
}
