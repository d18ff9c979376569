/* Structured Newton solver for the simulation (see sim_linsol.h). With M0 the block
 * diagonal part and J = J0 + U V^T:
 *     (M0 - gamma U V^T)^-1 b = y0 + gamma Z K^-1 V^T y0,
 *     y0 = M0^-1 b,  Z = M0^-1 U,  K = I - gamma V^T Z   (r x r, r <= 2 m).
 * Columns of U V^T: for each touching contact j, [bw_j; 0] [dy_j; c_j]^T (its force on
 * the continuum); for each contact k, [0; B~_k] [g_k; 0]^T (the contact velocity driving
 * the vehicle, B~_k = B_k - sum over its vehicle's flying contacts j of F_j D_jk). */
#include "sim_linsol.h"

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <nvector/nvector_serial.h>
#include <stdlib.h>
#include <string.h>

#include "lapack.h"

struct mlpv_woodbury {
    const mlpv_plant *p;
    mlpv_plant_work *w;
    int n, ns, nv, r, rmax;
    double gamma;
    double *pinv;  /* 4 N: inverse of each mode's 2x2 block of I - gamma A_c */
    double *Q;     /* nv x nv LU of I - gamma A_v (flight terms included) */
    int *qpiv;
    double *Z, *V; /* n x rmax */
    double *K;     /* rmax x rmax LU */
    int *kpiv;
    double *t;     /* rmax */
    /* CVODE glue */
    void *cv;
    const int *in_contact;
};

void mlpv__woodbury_free(mlpv_woodbury *wb)
{
    if (!wb) return;
    mlpv_plant_work_free(wb->w);
    free(wb->pinv), free(wb->Q), free(wb->qpiv), free(wb->Z), free(wb->V), free(wb->K);
    free(wb->kpiv), free(wb->t);
    free(wb);
}

mlpv_status mlpv__woodbury_create(const mlpv_plant *p, mlpv_woodbury **out, mlpv_error *err)
{
    if (!p || !out) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    *out = NULL;
    mlpv_woodbury *wb = calloc(1, sizeof *wb);
    if (!wb) return MLPV_FAIL(err, MLPV_ENOMEM, "structured solver");
    mlpv_status s = mlpv_plant_work_create(p, &wb->w, err);
    if (s) {
        free(wb);
        return s;
    }
    wb->p = p, wb->n = p->nx, wb->ns = p->ns, wb->nv = p->nx - p->ns;
    wb->rmax = 2 * p->ncontacts;
    size_t n = (size_t)wb->n, nv = (size_t)(wb->nv ? wb->nv : 1), r = (size_t)(wb->rmax ? wb->rmax : 1);
    wb->pinv = malloc(2 * (size_t)p->ns * sizeof(double));
    wb->Q = malloc(nv * nv * sizeof(double));
    wb->qpiv = malloc(nv * sizeof(int));
    wb->Z = malloc(n * r * sizeof(double));
    wb->V = malloc(n * r * sizeof(double));
    wb->K = malloc(r * r * sizeof(double));
    wb->kpiv = malloc(r * sizeof(int));
    wb->t = malloc(r * sizeof(double));
    if (!wb->pinv || !wb->Q || !wb->qpiv || !wb->Z || !wb->V || !wb->K || !wb->kpiv || !wb->t) {
        mlpv__woodbury_free(wb);
        return MLPV_FAIL(err, MLPV_ENOMEM, "structured solver");
    }
    *out = wb;
    return MLPV_OK;
}

/* y = M0^-1 y in place (continuum blocks, then the vehicle LU). */
static void apply_m0inv(const mlpv_woodbury *wb, double *y)
{
    int N = wb->ns / 2, one = 1, info = 0;
    for (int k = 0; k < N; k++) {
        const double *q = wb->pinv + 4 * k;
        double a = y[k], b = y[N + k];
        y[k] = q[0] * a + q[1] * b;
        y[N + k] = q[2] * a + q[3] * b;
    }
    if (wb->nv > 0) dgetrs_("N", &wb->nv, &one, wb->Q, &wb->nv, wb->qpiv, y + wb->ns, &wb->nv, &info);
}

static int touching(const int *in_contact, int j)
{
    return !in_contact || in_contact[j];
}

int mlpv__woodbury_setup(mlpv_woodbury *wb, double t, double gamma, const int *in_contact)
{
    return mlpv__woodbury_setup_at(wb, t, NULL, gamma, in_contact);
}

/* Nonlinear elements need no structure of their own: their tangents are rank-1 terms in
 * the vehicle block (A) and in the columns driven by u' (B) and the rows of the contact
 * forces (C, D), which mlpv__plant_tangent folds into the vehicle's matrices. */
int mlpv__woodbury_setup_at(mlpv_woodbury *wb, double t, const double *x, double gamma,
                           const int *in_contact)
{
    const mlpv_plant *p = wb->p;
    const mlpv_continuum *c = p->cont;
    mlpv_plant_work *w = wb->w;
    int N = c->nmodes, ns = wb->ns, nv = wb->nv, n = wb->n, info = 0;
    mlpv__plant_geometry(p, w, t);
    mlpv__plant_tangent(p, w, x, in_contact);
    wb->gamma = gamma;
    for (int k = 0; k < N; k++) { /* [1 - g a11, -g a12; -g a21, 1 - g a22]^-1 */
        double a = 1 - gamma * c->a11[k], b = -gamma * c->a12[k];
        double cc = -gamma * c->a21[k], d = 1 - gamma * c->a22[k], det = a * d - b * cc;
        if (det == 0) return 1;
        double *q = wb->pinv + 4 * k;
        q[0] = d / det, q[1] = -b / det, q[2] = -cc / det, q[3] = a / det;
    }
    memset(wb->Q, 0, (size_t)nv * (size_t)nv * sizeof(double));
    memset(wb->Z, 0, (size_t)n * (size_t)(wb->rmax ? wb->rmax : 1) * sizeof(double));
    memset(wb->V, 0, (size_t)n * (size_t)(wb->rmax ? wb->rmax : 1) * sizeof(double));
    int r = 0, j0 = 0;
    for (int v = 0; v < p->nveh; v++) {
        const mlpv_vehicle *veh = &p->veh[v];
        int nvv = veh->ns, nc = veh->nc, off = p->veh_offset[v] - ns;
#define QQ(i, k) wb->Q[(size_t)(off + (i)) + (size_t)(off + (k)) * (size_t)nv]
        for (int i = 0; i < nvv; i++) {
            for (int k = 0; k < nvv; k++) {
                double a = w->mA[v][i + k * nvv];
                for (int l = 0; l < nc; l++) /* flight: xv' -= F_l C_l xv */
                    if (!touching(in_contact, j0 + l)) a -= veh->F[i + l * nvv] * w->mC[v][l + k * nc];
                QQ(i, k) = (i == k) - gamma * a;
            }
        }
#undef QQ
        for (int k = 0; k < nc; k++) {
            int j = j0 + k;
            if (touching(in_contact, j)) { /* [bw_j; 0] [dy_j; c_j]^T */
                double *U = wb->Z + (size_t)r * n, *Vr = wb->V + (size_t)r * n;
                memcpy(U, w->bw + (size_t)j * ns, (size_t)ns * sizeof(double));
                memcpy(Vr, w->dy + (size_t)j * ns, (size_t)ns * sizeof(double));
                for (int q = 0; q < nvv; q++) Vr[ns + off + q] = w->mC[v][k + q * nc];
                r++;
            }
            double *U = wb->Z + (size_t)r * n, *Vr = wb->V + (size_t)r * n; /* [0; B~_k] [g_k; 0]^T */
            int nonzero = 0;
            for (int i = 0; i < nvv; i++) {
                double b = w->mB[v][i + k * nvv];
                for (int l = 0; l < nc; l++)
                    if (!touching(in_contact, j0 + l)) b -= veh->F[i + l * nvv] * w->mD[v][l + k * nc];
                U[ns + off + i] = b;
                nonzero |= b != 0;
            }
            if (nonzero) {
                memcpy(Vr, w->g + (size_t)j * ns, (size_t)ns * sizeof(double));
                r++;
            } else {
                memset(U, 0, (size_t)n * sizeof(double));
            }
        }
        j0 += nc;
    }
    wb->r = r;
    if (nv > 0) {
        dgetrf_(&nv, &nv, wb->Q, &nv, wb->qpiv, &info);
        if (info != 0) return 1;
    }
    for (int k = 0; k < r; k++) apply_m0inv(wb, wb->Z + (size_t)k * n); /* U -> Z = M0^-1 U */
    for (int b = 0; b < r; b++)
        for (int a = 0; a < r; a++) {
            const double *va = wb->V + (size_t)a * n, *zb = wb->Z + (size_t)b * n;
            double s = 0;
            for (int i = 0; i < n; i++) s += va[i] * zb[i];
            wb->K[a + (size_t)b * r] = (a == b) - gamma * s;
        }
    if (r > 0) {
        dgetrf_(&r, &r, wb->K, &r, wb->kpiv, &info);
        if (info != 0) return 1;
    }
    return 0;
}

void mlpv__woodbury_solve(mlpv_woodbury *wb, const double *b, double *x)
{
    int n = wb->n, r = wb->r, one = 1, info = 0;
    if (x != b) memcpy(x, b, (size_t)n * sizeof(double));
    apply_m0inv(wb, x);
    if (r == 0) return;
    for (int a = 0; a < r; a++) {
        const double *va = wb->V + (size_t)a * n;
        double s = 0;
        for (int i = 0; i < n; i++) s += va[i] * x[i];
        wb->t[a] = s;
    }
    dgetrs_("N", &r, &one, wb->K, &r, wb->kpiv, wb->t, &r, &info);
    for (int a = 0; a < r; a++) {
        const double *za = wb->Z + (size_t)a * n;
        double ca = wb->gamma * wb->t[a];
        for (int i = 0; i < n; i++) x[i] += ca * za[i];
    }
}

/* ---- SUNDIALS glue ----
 * CVODE 6 never calls the set-up of a matrix-embedded solver, and a matrix-based one
 * would make it build a dense I - gamma J. So the solver presents itself as an
 * iterative one whose solve happens to be exact: CVODE then calls its set-up when its
 * heuristics (every 20 steps, convergence failures, large gamma changes) ask for a new
 * Jacobian, as for a direct solver. As CVODE does for direct solvers, a solve made with
 * a factorisation at an older gamma is scaled by 2 / (1 + gamma / gamma_setup). */

static SUNLinearSolver_Type ls_type(SUNLinearSolver S)
{
    return SUNLINEARSOLVER_ITERATIVE;
}

static int ls_setatimes(SUNLinearSolver S, void *data, SUNATimesFn atimes)
{
    return 0;
}

static int ls_setup(SUNLinearSolver S, SUNMatrix A)
{
    mlpv_woodbury *wb = S->content;
    realtype tcur, gamma, rl1;
    N_Vector ypred, yn, fn, zn1;
    void *ud;
    if (CVodeGetNonlinearSystemData(wb->cv, &tcur, &ypred, &yn, &fn, &gamma, &rl1, &zn1, &ud))
        return -1;
    /* the Jacobian at the predicted state, as CVODE's own direct solvers do */
    return mlpv__woodbury_setup_at(wb, tcur, N_VGetArrayPointer(ypred), gamma, wb->in_contact);
}

static int ls_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, realtype tol)
{
    mlpv_woodbury *wb = S->content;
    realtype gamma = wb->gamma;
    mlpv__woodbury_solve(wb, N_VGetArrayPointer(b), N_VGetArrayPointer(x));
    if (CVodeGetCurrentGamma(wb->cv, &gamma) == 0 && gamma != wb->gamma && wb->gamma != 0)
        N_VScale(2.0 / (1.0 + gamma / wb->gamma), x, x);
    return 0;
}

/* CVODE calls a matrix-free solver's set-up only if a preconditioner set-up is
 * registered: register a no-op one (below) and ignore CVODE's preconditioner hooks. */
static int ls_setprec(SUNLinearSolver S, void *pdata, SUNPSetupFn pset, SUNPSolveFn psol)
{
    return 0;
}

static int noop_psetup(realtype t, N_Vector y, N_Vector fy, booleantype jok, booleantype *jcur,
                       realtype gamma, void *ud)
{
    *jcur = SUNTRUE;
    return 0;
}

static int noop_psolve(realtype t, N_Vector y, N_Vector fy, N_Vector r, N_Vector z, realtype gamma,
                       realtype delta, int lr, void *ud)
{
    N_VScale(1.0, r, z);
    return 0;
}

int mlpv__woodbury_attach(void *cvode_mem, SUNLinearSolver S, const char **failed)
{
    int flag = CVodeSetLinearSolver(cvode_mem, S, NULL);
    if (flag) {
        *failed = "CVodeSetLinearSolver";
        return flag;
    }
    flag = CVodeSetPreconditioner(cvode_mem, noop_psetup, noop_psolve);
    if (flag) *failed = "CVodeSetPreconditioner";
    return flag;
}

static int ls_free(SUNLinearSolver S)
{
    if (!S) return 0;
    S->content = NULL; /* the woodbury object belongs to the caller */
    SUNLinSolFreeEmpty(S);
    return 0;
}

SUNLinearSolver mlpv__woodbury_sunlinsol(mlpv_woodbury *wb, void *cvode_mem, const int *in_contact,
                                        SUNContext sun)
{
    SUNLinearSolver S = SUNLinSolNewEmpty(sun);
    if (!S) return NULL;
    wb->cv = cvode_mem;
    wb->in_contact = in_contact;
    S->content = wb;
    S->ops->gettype = ls_type;
    S->ops->setup = ls_setup;
    S->ops->setpreconditioner = ls_setprec;
    S->ops->setatimes = ls_setatimes;
    S->ops->solve = ls_solve;
    S->ops->free = ls_free;
    return S;
}
