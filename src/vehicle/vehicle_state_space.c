/* A general linear vehicle given by its matrices in the SPEC convention. */
#include "mlpv/vehicle.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Far above any lumped vehicle; keeps ns * ns inside an int. */
#define MAX_STATES 4096
/* Shares are fractions written by people (0.4, 0.6) or computed (lever rule): a sum off
 * by more than this is a mistake, not rounding. */
#define SHARE_TOL 1e-9

static mlpv_status check_finite(const double *M, int rows, int cols, const char *name,
                                mlpv_error *err)
{
    if (rows * cols > 0 && !M) return MLPV_FAIL(err, MLPV_EINVAL, "%s is NULL", name);
    for (int j = 0; j < cols; j++)
        for (int i = 0; i < rows; i++)
            if (!isfinite(M[i + (size_t)j * rows]))
                return MLPV_FAIL(err, MLPV_EINVAL, "%s[%d][%d] must be finite (got %g)", name, i, j,
                                 M[i + (size_t)j * rows]);
    return MLPV_OK;
}

static mlpv_status check_contacts(int nc, const double *off, double mass, const double *share,
                                  mlpv_error *err)
{
    if (!(isfinite(mass) && mass > 0))
        return MLPV_FAIL(err, MLPV_EINVAL, "mass must be > 0 (got %g)", mass);
    if (!off) return MLPV_FAIL(err, MLPV_EINVAL, "axle_offsets is NULL");
    if (!share) return MLPV_FAIL(err, MLPV_EINVAL, "static_share is NULL");
    if (off[0] != 0)
        return MLPV_FAIL(err, MLPV_EINVAL, "axle_offsets[0] must be 0 (got %g)", off[0]);
    for (int k = 1; k < nc; k++)
        if (!isfinite(off[k]) || off[k] < off[k - 1])
            return MLPV_FAIL(err, MLPV_EINVAL,
                             "axle_offsets[%d] must be finite and >= axle_offsets[%d] (got %g < "
                             "%g)",
                             k, k - 1, off[k], off[k - 1]);
    double sum = 0;
    for (int k = 0; k < nc; k++) {
        if (!(isfinite(share[k]) && share[k] >= 0))
            return MLPV_FAIL(err, MLPV_EINVAL, "static_share[%d] must be >= 0 (got %g)", k,
                             share[k]);
        sum += share[k];
    }
    if (!(fabs(sum - 1) <= SHARE_TOL))
        return MLPV_FAIL(err, MLPV_EINVAL, "static_share must sum to 1 (got %.12g)", sum);
    return MLPV_OK;
}

mlpv_status mlpv_vehicle_state_space(mlpv_vehicle *v, int ns, int nc, const double *A,
                                     const double *B, const double *C, const double *D,
                                     const double *axle_offsets, double mass,
                                     const double *static_share, mlpv_error *err)
{
    if (!v) return MLPV_FAIL(err, MLPV_EINVAL, "vehicle is NULL");
    if (nc < 1 || nc > MLPV_MAX_CONTACTS)
        return MLPV_FAIL(err, MLPV_EINVAL, "a vehicle has 1..%d contacts (got %d)",
                         MLPV_MAX_CONTACTS, nc);
    if (ns < 0 || ns > MAX_STATES)
        return MLPV_FAIL(err, MLPV_EINVAL, "the number of states must be in 0..%d (got %d)",
                         MAX_STATES, ns);
    mlpv_status s;
    if ((s = check_finite(A, ns, ns, "A", err)) || (s = check_finite(B, ns, nc, "B", err)) ||
        (s = check_finite(C, nc, ns, "C", err)) || (s = check_finite(D, nc, nc, "D", err)) ||
        (s = check_contacts(nc, axle_offsets, mass, static_share, err)))
        return s;
    memset(v, 0, sizeof *v);
    size_t a = (size_t)ns * (size_t)ns, b = (size_t)ns * (size_t)nc, d = (size_t)nc * (size_t)nc;
    v->A = calloc(a ? a : 1, sizeof(double));
    v->B = calloc(b ? b : 1, sizeof(double));
    v->C = calloc(b ? b : 1, sizeof(double));
    v->D = calloc(d, sizeof(double));
    v->F = calloc(b ? b : 1, sizeof(double)); /* zero: no contact element to lift off */
    v->state_name = calloc((size_t)(ns ? ns : 1), sizeof *v->state_name);
    if (!v->A || !v->B || !v->C || !v->D || !v->F || !v->state_name) {
        mlpv_vehicle_clear(v);
        return MLPV_FAIL(err, MLPV_ENOMEM, "cannot allocate a state_space vehicle (%d states)", ns);
    }
    snprintf(v->model, sizeof v->model, "state_space");
    v->ns = ns;
    v->nc = nc;
    if (a) memcpy(v->A, A, a * sizeof(double));
    if (b) memcpy(v->B, B, b * sizeof(double));
    if (b) memcpy(v->C, C, b * sizeof(double));
    memcpy(v->D, D, d * sizeof(double));
    for (int i = 0; i < ns; i++)
        snprintf(v->state_name[i], sizeof v->state_name[i], "x%d", i + 1);
    v->mass = mass;
    for (int k = 0; k < MLPV_MAX_CONTACTS; k++)
        v->contact_state[k] = -1;
    for (int k = 0; k < nc; k++) {
        v->offset[k] = axle_offsets[k];
        v->static_share[k] = static_share[k];
    }
    return MLPV_OK;
}
