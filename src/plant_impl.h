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
    double *xdot;              /* nx scratch */
    /* each vehicle's A, B, C, D at the current positions (its own, or its schedule's) */
    const double **mA, **mB, **mC, **mD; /* nveh */
    double *mbuf;                        /* scratch for scheduled vehicles */
    size_t *moff;                        /* nveh offsets into mbuf */
};

/* Contact positions, speeds and shapes at time t, with g, dy and the vehicles' matrices. */
void mlpv_plant_geometry(const mlpv_plant *p, mlpv_plant_work *w, double t);

#endif
