/* Private: the plant's workspace and its contact geometry, shared with the solvers. */
#ifndef MLPV_PLANT_IMPL_H
#define MLPV_PLANT_IMPL_H

#include <stddef.h>

#include "mlpv/plant.h"

struct mlpv_plant_work {
    double *zeta, *zetadot;    /* m */
    double *bw, *cw, *cv, *cx; /* m x ns, contact j at [j * ns] */
    double *g;                 /* m x ns: du'_j/ds = cv_j + zetadot_j cx_j */
    double *dy;                /* m x ns: dy_j/ds = sum_l D_jl g_l (same vehicle) */
    double *u, *y;             /* m */
    /* m: 1 if contact j or its sensed point is on [0, L]; 0: its bw, cw, cv, cx and g are
     * zero (the continuum's shapes vanish off the span), so the work on them is skipped
     * and vehicles off the span cost no work per mode */
    int *on;
    double *xdot;              /* nx scratch */
    /* each vehicle's A, B, C, D at the current positions (its own, or its schedule's) */
    const double **mA, **mB, **mC, **mD; /* nveh */
    double *mbuf;                        /* scratch for scheduled vehicles */
    /* per vehicle with fixed matrices (no schedule) and more than MLPV_PLANT_SPARSE_MIN
     * states, else NULL: where A, B (by row of the state equation) and C, D (by row of
     * the contact equation) are nonzero, so the right-hand side of a train of sprung
     * axles (block diagonal) skips its zeros; the products are the dense ones with the
     * zero terms left out, bit for bit the same. Layout: row starts of A (ns + 1), B
     * (ns + 1), C (nc + 1), D (nc + 1), each relative to the column indices after them. */
    int **sp, nveh;
    size_t *moff;                        /* nveh offsets into mbuf */
    /* nonlinear elements: each vehicle's tangent A, B, C, D (vehicles with elements) and
     * each element's correction and its derivatives, elements numbered over all vehicles */
    double *tbuf;
    size_t *toff;     /* nveh offsets into tbuf */
    int *eoff, nelem; /* first element of vehicle v; total */
    double *edF, *eka, *eca, *edelta, *erate; /* nelem */
};

#define MLPV_PLANT_SPARSE_MIN 8

/* Contact positions, speeds and shapes at time t, with g, dy and the vehicles' matrices. */
/* Mode shapes at the contacts in w (w->zeta, w->zetadot set) and the vehicles' matrices
 * at their positions (plant_geometry.c). */
void mlpv__plant_eval_contacts(const mlpv_plant *p, mlpv_plant_work *w);
void mlpv__plant_geometry(const mlpv_plant *p, mlpv_plant_work *w, double t);
/* Contact velocities u' at the state x into w->u (geometry in w evaluated). */
void mlpv__plant_eval_u(const mlpv_plant *p, mlpv_plant_work *w, const double *x);
/* w->dy from w->g and the vehicles' D in w. */
void mlpv__plant_eval_dy(const mlpv_plant *p, mlpv_plant_work *w);
/* element_law_plant.c: vehicle v's elements at its states xv and contact velocities u
 * (its first contact is j0): deflections, rates, corrections and their derivatives. */
void mlpv__plant_eval_elements(const mlpv_plant *p, mlpv_plant_work *w, int v, const double *xv,
                              const double *u, const int *in_contact, int j0);
/* The vehicles' matrices in w replaced by the tangents at the elements' stated points. */
void mlpv__plant_tangent_stated(const mlpv_plant *p, mlpv_plant_work *w);
/* After mlpv__plant_geometry: replace the vehicles' matrices in w by their tangents at the
 * state x (the elements' laws linearised there; x = NULL: the linear model). */
void mlpv__plant_tangent(const mlpv_plant *p, mlpv_plant_work *w, const double *x,
                        const int *in_contact);
/* Dense Jacobian at the state x (mlpv_plant_jacobian is the one at x = NULL). */
void mlpv__plant_jacobian_at(const mlpv_plant *p, mlpv_plant_work *w, double t, const double *x,
                            const int *in_contact, double *J, int ld);
/* Every element's dynamic deflection and rate at (t, x), in w->edelta and w->erate. */
void mlpv__plant_element_state(const mlpv_plant *p, mlpv_plant_work *w, double t, const double *x);

static inline double mlpv__dot(int n, const double *a, const double *b)
{
    double s = 0;
    for (int i = 0; i < n; i++) s += a[i] * b[i];
    return s;
}

/* Contact element state for lift-off: geometric compression delta_j (m, > 0 when pressed)
 * and the force k delta + c delta' the element would carry. Returns 0 if contact j has
 * no contact element (a force vehicle never lifts off). */
int mlpv__plant_contact_gap(const mlpv_plant *p, mlpv_plant_work *w, double t, const double *x, int j,
                            double *delta, double *force);

#endif
