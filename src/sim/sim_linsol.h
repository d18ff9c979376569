/* Private: a linear solver for Newton's systems (I - gamma J) x = b that uses the plant's
 * structure: J = blockdiag(continuum 2x2 mode blocks, one block per vehicle) + U V^T with
 * rank r at most 2 x the contacts on the span, solved by the Woodbury identity. Set-up
 * O(N r^2 + r^3 + sum nv_v^3), solve O(N r + sum nv_v^2) (nv_v: vehicle v's states), so
 * linear in the number of vehicles, instead of O(n^3) and O(n^2) for a dense LU. */
#ifndef MLPV_SIM_LINSOL_H
#define MLPV_SIM_LINSOL_H

#include <math.h>
#include <sundials/sundials_linearsolver.h>

#include "plant_impl.h"

typedef struct mlpv_woodbury mlpv_woodbury;

mlpv_status mlpv__woodbury_create(const mlpv_plant *p, mlpv_woodbury **out, mlpv_error *err);
void mlpv__woodbury_free(mlpv_woodbury *wb);
/* Factor I - gamma J(t) with the contact flags (NULL: all touching). Returns 0, or 1 if a
 * factor is singular (CVODE then retries with a smaller step). */
int mlpv__woodbury_setup(mlpv_woodbury *wb, double t, double gamma, const int *in_contact);
/* The same at the state x (nonlinear elements linearised there; NULL: the linear model). */
int mlpv__woodbury_setup_at(mlpv_woodbury *wb, double t, const double *x, double gamma,
                           const int *in_contact);
/* x = (I - gamma J)^-1 b; x and b may be the same array. */
void mlpv__woodbury_solve(mlpv_woodbury *wb, const double *b, double *x);

/* A SUNDIALS linear solver around it for CVODE (ark = 0) or ARKODE's ARKStep (ark = 1);
 * `mem` gives the current time and gamma at each setup, `in_contact` the contact flags. */
SUNLinearSolver mlpv__woodbury_sunlinsol(mlpv_woodbury *wb, void *mem, int ark, const int *in_contact,
                                        SUNContext sun);

/* The time t at which to evaluate the plant for CVODE inside the segment window[0..1]
 * between two stop times, where the right-hand side jumps (a contact entering or leaving
 * the span, a road edge): at the segment's ends its one-sided limit from inside, so the
 * step that lands on a stop never sees the jump (a contact entering at x = 0 is on the
 * span there, and its slope would drive the vehicle during the step before it). */
static inline double mlpv__sim_inside(double t, const double *window)
{
    if (!window) return t;
    if (t >= window[1]) return nextafter(window[1], -INFINITY);
    if (t <= window[0] && window[0] > 0) return nextafter(window[0], INFINITY);
    return t;
}

/* The segment window the set-ups evaluate the plant in (NULL: the time as given). */
void mlpv__woodbury_window(mlpv_woodbury *wb, const double *window);

/* Give CVODE the solver (CVodeSetLinearSolver plus the hook that makes CVODE call its
 * setup). Returns 0, or the flag of the CVODE function that failed and its name in *failed. */
int mlpv__woodbury_attach(void *cvode_mem, SUNLinearSolver S, const char **failed);
/* The same for ARKStep. */
int mlpv__woodbury_attach_ark(void *arkode_mem, SUNLinearSolver S, const char **failed);

#endif
