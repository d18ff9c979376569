/* Structured Newton solver for the simulation (see sim_linsol.h). With M0 the block
 * diagonal part and J = J0 + U V^T:
 *     (M0 - gamma U V^T)^-1 b = y0 + gamma Z K^-1 V^T y0,
 *     y0 = M0^-1 b,  Z = M0^-1 U,  K = I - gamma V^T Z   (r x r).
 * Columns of U V^T: for each touching contact j, [bw_j; 0] [dy_j; c_j]^T (its force on
 * the continuum); for each contact k, [0; B~_k] [g_k; 0]^T (the contact velocity driving
 * the vehicle, B~_k = B_k - sum over its vehicle's flying contacts j of F_j D_jk).
 *
 * Linear in the number of vehicles: M0's vehicle part is one small LU per vehicle (not
 * one dense LU of all vehicle states), every column of U, V and Z is stored as what it is,
 * a continuum part and/or one vehicle's part, and a contact off the span, where the mode
 * shapes bw, g (hence its columns) are zero, gives no column: r <= 2 x the contacts on
 * the span, so K stays small however long the platoon. */
#include "sim_linsol.h"

#include <arkode/arkode_arkstep.h>
#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdlib.h>
#include <string.h>

#include "lapack.h"

/* A column of U, V or Z: a continuum part c (ns, if cont) and vehicle veh's part v (its
 * ns states, if veh >= 0, nonzero only in v[lo..hi): one axle of a train); zero elsewhere. */
typedef struct {
    int cont, veh, lo, hi;
    double *c, *v;
} column;

/* a->lo, a->hi: the range of a's vehicle part outside which it is zero. */
static void set_range(column *a, int n)
{
    int lo = 0, hi = n;
    while (lo < n && a->v[lo] == 0) lo++;
    while (hi > lo && a->v[hi - 1] == 0) hi--;
    a->lo = lo, a->hi = hi;
}

struct mlpv_woodbury {
    const mlpv_plant *p;
    mlpv_plant_work *w;
    int n, ns, nv, r, rmax;
    double gamma;
    double *pinv;  /* 4 N: inverse of each mode's 2x2 block of I - gamma A_c */
    double *Q;     /* each vehicle's I - gamma A_v (flight terms included), at qoff[v]: its LU,
                    * or with blocks the matrix as assembled */
    size_t *qoff;  /* nveh */
    int *qpiv;     /* nv: vehicle v's pivots at veh_offset[v] - ns */
    /* A vehicle whose block splits into independent diagonal blocks (a train's axles) is
     * factored block by block: nblk[v] > 0 blocks, the states in block order in bperm
     * (at veh_offset[v] - ns), block b's states bperm[bstart[b] .. bstart[b + 1]) (bstart
     * at boff[v]), its LU in Qb at qoff[v] + the squares of the blocks before it. */
    int *nblk, *bperm, *bstart, *boff;
    int *fixed; /* nveh: 1 if the blocks are found once (the vehicle's matrices are fixed) */
    double *Qb;
    int *uf, *flyl; /* scratch: union-find parents (nvv), flying contacts of a row (nc) */
    double *xb;     /* scratch: one block's part of a vector (nvv) */
    column *Z, *V; /* rmax each */
    double *buf;   /* their parts */
    double *K;     /* rmax x rmax LU */
    int *kpiv;
    double *t;     /* rmax */
    /* CVODE or ARKODE glue */
    void *cv;
    int ark;
    const int *in_contact;
    const double *window; /* the segment between stop times (sim.c) */
};

void mlpv__woodbury_free(mlpv_woodbury *wb)
{
    if (!wb) return;
    mlpv_plant_work_free(wb->w);
    free(wb->pinv), free(wb->Q), free(wb->qoff), free(wb->qpiv), free(wb->Z), free(wb->V);
    free(wb->nblk), free(wb->bperm), free(wb->bstart), free(wb->boff), free(wb->Qb);
    free(wb->uf), free(wb->flyl), free(wb->xb), free(wb->fixed);
    free(wb->buf), free(wb->K), free(wb->kpiv), free(wb->t);
    free(wb);
}

static void fixed_blocks(mlpv_woodbury *wb);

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
    size_t nq = 0, nvmax = 0, ncmax = 1, nveh = (size_t)(p->nveh ? p->nveh : 1);
    wb->qoff = malloc(nveh * sizeof *wb->qoff);
    wb->boff = malloc(nveh * sizeof *wb->boff);
    for (int v = 0; v < p->nveh && wb->qoff && wb->boff; v++) {
        size_t nvv = (size_t)p->veh[v].ns;
        wb->qoff[v] = nq, nq += nvv * nvv;
        wb->boff[v] = p->veh_offset[v] - p->ns + v; /* nvv + 1 block starts at most */
        if (nvv > nvmax) nvmax = nvv;
        if ((size_t)p->veh[v].nc > ncmax) ncmax = (size_t)p->veh[v].nc;
    }
    size_t nv = (size_t)(wb->nv ? wb->nv : 1), r = (size_t)(wb->rmax ? wb->rmax : 1);
    wb->pinv = malloc(2 * (size_t)p->ns * sizeof(double));
    wb->Q = malloc((nq ? nq : 1) * sizeof(double));
    wb->qpiv = malloc(nv * sizeof(int));
    wb->nblk = calloc(nveh, sizeof(int));
    wb->bperm = malloc(nv * sizeof(int));
    wb->bstart = malloc((nv + nveh) * sizeof(int));
    wb->Qb = malloc((nq ? nq : 1) * sizeof(double));
    wb->uf = malloc((nvmax ? nvmax : 1) * sizeof(int));
    wb->flyl = malloc(2 * ncmax * sizeof(int));
    wb->fixed = calloc(nveh, sizeof(int));
    wb->xb = malloc((nvmax ? nvmax : 1) * sizeof(double));
    wb->Z = malloc(r * sizeof(column));
    wb->V = malloc(r * sizeof(column));
    wb->buf = malloc(2 * r * ((size_t)wb->ns + nvmax) * sizeof(double));
    wb->K = malloc(r * r * sizeof(double));
    wb->kpiv = malloc(r * sizeof(int));
    wb->t = malloc(r * sizeof(double));
    if (!wb->qoff || !wb->pinv || !wb->Q || !wb->qpiv || !wb->Z || !wb->V || !wb->buf || !wb->K ||
        !wb->kpiv || !wb->t || !wb->boff || !wb->nblk || !wb->bperm || !wb->bstart || !wb->Qb ||
        !wb->uf || !wb->flyl || !wb->xb || !wb->fixed) {
        mlpv__woodbury_free(wb);
        return MLPV_FAIL(err, MLPV_ENOMEM, "structured solver");
    }
    for (size_t a = 0; a < r; a++) { /* fixed parts: a column's storage never moves */
        double *z = wb->buf + 2 * a * ((size_t)wb->ns + nvmax), *v = z + wb->ns + nvmax;
        wb->Z[a] = (column){0, -1, 0, 0, z, z + wb->ns};
        wb->V[a] = (column){0, -1, 0, 0, v, v + wb->ns};
    }
    fixed_blocks(wb);
    *out = wb;
    return MLPV_OK;
}

/* A vehicle block up to this size is factored by the loops below (LAPACK's dgetf2 written
 * out): for a quarter car's 4 states a call into OpenBLAS costs more than the arithmetic,
 * and its dgetrf_/dgetrs_ take a global buffer lock on every call, which a sweep's threads
 * share (perf: 5.8 % of samples in the lock with 2 threads). Larger blocks (a train's
 * sprung axles) go to LAPACK. */
#define SMALL_LU 8

/* LU with partial pivoting of the n x n column-major a in place, 0-based pivots. Returns 1
 * if singular. */
static int small_lu_factor(int n, double *a, int *piv)
{
    for (int k = 0; k < n; k++) {
        int p = k;
        for (int i = k + 1; i < n; i++)
            if (fabs(a[i + (size_t)k * n]) > fabs(a[p + (size_t)k * n])) p = i;
        piv[k] = p;
        if (a[p + (size_t)k * n] == 0) return 1;
        if (p != k)
            for (int c = 0; c < n; c++) {
                double tmp = a[k + (size_t)c * n];
                a[k + (size_t)c * n] = a[p + (size_t)c * n], a[p + (size_t)c * n] = tmp;
            }
        double inv = 1 / a[k + (size_t)k * n];
        for (int i = k + 1; i < n; i++) a[i + (size_t)k * n] *= inv;
        for (int c = k + 1; c < n; c++) {
            double akc = a[k + (size_t)c * n];
            if (akc != 0)
                for (int i = k + 1; i < n; i++) a[i + (size_t)c * n] -= a[i + (size_t)k * n] * akc;
        }
    }
    return 0;
}

static void small_lu_solve(int n, const double *a, const int *piv, double *b)
{
    /* every interchange first (dlaswp): the factor swapped whole rows, the columns of L
     * included, so L's entries are in the final row order */
    for (int k = 0; k < n; k++)
        if (piv[k] != k) {
            double tmp = b[k];
            b[k] = b[piv[k]], b[piv[k]] = tmp;
        }
    for (int k = 0; k < n; k++) /* L y = P b, unit diagonal */
        for (int i = k + 1; i < n; i++) b[i] -= a[i + (size_t)k * n] * b[k];
    for (int k = n - 1; k >= 0; k--) { /* U x = y */
        b[k] /= a[k + (size_t)k * n];
        for (int i = 0; i < k; i++) b[i] -= a[i + (size_t)k * n] * b[k];
    }
}

/* a = P L U (pivots as the size's path writes them); 1 if singular. */
static int lu_factor(int n, double *a, int *piv)
{
    if (n <= SMALL_LU) return small_lu_factor(n, a, piv);
    int info = 0;
    dgetrf_(&n, &n, a, &n, piv, &info);
    return info != 0;
}

/* b = a^-1 b from lu_factor's factors. */
static void lu_solve(int n, const double *a, const int *piv, double *b)
{
    if (n <= SMALL_LU) {
        small_lu_solve(n, a, piv, b);
        return;
    }
    int one = 1, info = 0;
    dgetrs_("N", &n, &one, a, &n, piv, b, &n, &info);
}

/* s = (continuum part of M0)^-1 s in place: one 2x2 block per mode. */
static void apply_modes(const mlpv_woodbury *wb, double *s)
{
    int N = wb->ns / 2;
    for (int k = 0; k < N; k++) {
        const double *q = wb->pinv + 4 * k;
        double a = s[k], b = s[N + k];
        s[k] = q[0] * a + q[1] * b;
        s[N + k] = q[2] * a + q[3] * b;
    }
}

/* xv = (vehicle v's block of M0)^-1 xv in place, block by block. */
static void apply_blocks(const mlpv_woodbury *wb, int v, double *xv)
{
    int base = wb->p->veh_offset[v] - wb->ns;
    const int *perm = wb->bperm + base, *bs = wb->bstart + wb->boff[v];
    const double *f = wb->Qb + wb->qoff[v];
    for (int b = 0; b < wb->nblk[v]; b++) {
        int s0 = bs[b], nb = bs[b + 1] - s0;
        for (int r = 0; r < nb; r++) wb->xb[r] = xv[perm[s0 + r]];
        lu_solve(nb, f, wb->qpiv + base + s0, wb->xb);
        for (int r = 0; r < nb; r++) xv[perm[s0 + r]] = wb->xb[r];
        f += (size_t)nb * nb;
    }
}

/* xv = (vehicle v's block of M0)^-1 xv in place: one LU, or block by block. */
static inline void apply_vehicle(const mlpv_woodbury *wb, int v, double *xv)
{
    if (wb->nblk[v]) {
        apply_blocks(wb, v, xv);
        return;
    }
    const mlpv_plant *p = wb->p;
    lu_solve(p->veh[v].ns, wb->Q + wb->qoff[v], wb->qpiv + p->veh_offset[v] - wb->ns, xv);
}

static double dot(int n, const double *a, const double *b)
{
    double s = 0;
    for (int i = 0; i < n; i++) s += a[i] * b[i];
    return s;
}

/* a . x for a full state vector x. */
static double column_dot(const mlpv_woodbury *wb, const column *a, const double *x)
{
    double s = a->cont ? dot(wb->ns, a->c, x) : 0;
    if (a->veh >= 0) s += dot(a->hi - a->lo, a->v + a->lo, x + wb->p->veh_offset[a->veh] + a->lo);
    return s;
}

/* a . b, over the parts they share. */
static double column_dot_column(const mlpv_woodbury *wb, const column *a, const column *b)
{
    double s = a->cont && b->cont ? dot(wb->ns, a->c, b->c) : 0;
    if (a->veh >= 0 && a->veh == b->veh) { /* over the overlap of their nonzero ranges */
        int lo = a->lo > b->lo ? a->lo : b->lo, hi = a->hi < b->hi ? a->hi : b->hi;
        if (hi > lo) s += dot(hi - lo, a->v + lo, b->v + lo);
    }
    return s;
}

static int all_zero(int n, const double *a)
{
    for (int i = 0; i < n; i++)
        if (a[i] != 0) return 0;
    return 1;
}

static int touching(const int *in_contact, int j)
{
    return !in_contact || in_contact[j];
}

int mlpv__woodbury_setup(mlpv_woodbury *wb, double t, double gamma, const int *in_contact)
{
    return mlpv__woodbury_setup_at(wb, t, NULL, gamma, in_contact);
}

static int uf_root(int *uf, int i)
{
    while (uf[i] != i) i = uf[i] = uf[uf[i]];
    return i;
}

/* The independent diagonal blocks of vehicle v's nvv states from the pattern nz(i, k)
 * (nonzeros coupling two states join their blocks): 0 if it is one block, else their
 * count, the states in block order (each block in increasing state order, the blocks by
 * their first state). */
typedef int (*pattern_fn)(const void *ctx, int i, int k);

static int find_blocks(mlpv_woodbury *wb, int v, int nvv, pattern_fn nz, const void *ctx)
{
    int *uf = wb->uf, base = wb->p->veh_offset[v] - wb->ns;
    for (int i = 0; i < nvv; i++) uf[i] = i;
    for (int k = 0; k < nvv; k++)
        for (int i = 0; i < nvv; i++)
            if (i != k && nz(ctx, i, k)) {
                int a = uf_root(uf, i), b = uf_root(uf, k);
                if (a != b) uf[a > b ? a : b] = a < b ? a : b; /* the root: the first state */
            }
    int nb = 0;
    for (int i = 0; i < nvv; i++)
        if (uf_root(uf, i) == i) nb++;
    if (nb == 1) return 0;
    int *perm = wb->bperm + base, *bs = wb->bstart + wb->boff[v], n = 0, b = 0;
    for (int r = 0; r < nvv; r++) { /* roots in increasing order, each block's states after */
        if (uf_root(uf, r) != r) continue;
        bs[b++] = n;
        for (int i = r; i < nvv; i++)
            if (uf_root(uf, i) == r) perm[n++] = i;
    }
    bs[b] = n;
    return nb;
}

/* Q's own pattern (a vehicle whose matrices may change: its blocks found at each set-up). */
static int nz_assembled(const void *ctx, int i, int k)
{
    const double *Q = ((const double *const *)ctx)[0];
    int n = (int)(size_t)((const double *const *)ctx)[1];
    return Q[i + (size_t)k * n] != 0;
}

/* What any set-up of a vehicle with fixed matrices can make nonzero: A, and F_l C_l for
 * every contact l (in flight). */
static int nz_fixed(const void *ctx, int i, int k)
{
    const mlpv_vehicle *veh = ctx;
    int n = veh->ns;
    if (veh->A[i + (size_t)k * n] != 0) return 1;
    for (int l = 0; l < veh->nc; l++)
        if (veh->F[i + (size_t)l * n] != 0 && veh->C[l + (size_t)k * veh->nc] != 0) return 1;
    return 0;
}

/* Vehicles with fixed matrices (no schedule, no nonlinear element) larger than SMALL_LU:
 * their blocks once, from the pattern every set-up shares. */
static void fixed_blocks(mlpv_woodbury *wb)
{
    const mlpv_plant *p = wb->p;
    for (int v = 0; v < p->nveh; v++) {
        const mlpv_vehicle *veh = &p->veh[v];
        wb->fixed[v] = veh->ns > SMALL_LU && !veh->nknots && !veh->nelem;
        if (wb->fixed[v]) wb->nblk[v] = find_blocks(wb, v, veh->ns, nz_fixed, veh);
    }
}

/* Entry (i, k) of vehicle v's I - gamma A~ (A~ = A - sum over its flying contacts l of
 * F_l C_l; fly: those with F_il != 0, nf of them). */
static double m0_entry(const mlpv_woodbury *wb, int v, int i, int k, double gamma, const int *fly,
                       int nf)
{
    const mlpv_vehicle *veh = &wb->p->veh[v];
    int nvv = veh->ns, nc = veh->nc;
    const double *C = wb->w->mC[v];
    double a = wb->w->mA[v][i + k * nvv];
    for (int q = 0; q < nf; q++) a -= veh->F[i + fly[q] * nvv] * C[fly[q] + k * nc];
    return (i == k) - gamma * a;
}

/* fly: the flying contacts (of the nf0 in fly0) that drive state i; returns their count. */
static int row_flying(const mlpv_vehicle *veh, int i, const int *fly0, int nf0, int *fly)
{
    int nf = 0;
    for (int q = 0; q < nf0; q++)
        if (veh->F[i + fly0[q] * veh->ns] != 0) fly[nf++] = fly0[q];
    return nf;
}

/* Vehicle v's block I - gamma A~_v factored whole or, when larger than SMALL_LU and split
 * into independent blocks, block by block. Returns 1 if singular. */
static int factor_vehicle(mlpv_woodbury *wb, int v, int j0, double gamma, const int *in_contact)
{
    const mlpv_vehicle *veh = &wb->p->veh[v];
    int nvv = veh->ns, nc = veh->nc, base = wb->p->veh_offset[v] - wb->ns, nf0 = 0;
    int *fly0 = wb->flyl, *fly = wb->flyl + nc;
    for (int l = 0; l < nc; l++)
        if (!touching(in_contact, j0 + l)) fly0[nf0++] = l;
    double *Q = wb->Q + wb->qoff[v];
    if (!wb->fixed[v]) { /* assembled whole, its blocks found in it */
        for (int i = 0; i < nvv; i++) {
            int nf = row_flying(veh, i, fly0, nf0, fly);
            for (int k = 0; k < nvv; k++) Q[i + (size_t)k * nvv] = m0_entry(wb, v, i, k, gamma, fly, nf);
        }
        const void *ctx[2] = {Q, (const void *)(size_t)nvv};
        wb->nblk[v] = nvv > SMALL_LU ? find_blocks(wb, v, nvv, nz_assembled, ctx) : 0;
        if (!wb->nblk[v]) return nvv > 0 && lu_factor(nvv, Q, wb->qpiv + base);
    } else if (!wb->nblk[v]) { /* fixed, one block */
        for (int i = 0; i < nvv; i++) {
            int nf = row_flying(veh, i, fly0, nf0, fly);
            for (int k = 0; k < nvv; k++) Q[i + (size_t)k * nvv] = m0_entry(wb, v, i, k, gamma, fly, nf);
        }
        return lu_factor(nvv, Q, wb->qpiv + base);
    }
    const int *perm = wb->bperm + base, *bs = wb->bstart + wb->boff[v];
    double *f = wb->Qb + wb->qoff[v];
    for (int b = 0; b < wb->nblk[v]; b++) { /* each block from the matrices, then factored */
        int s0 = bs[b], nb = bs[b + 1] - s0;
        for (int r = 0; r < nb; r++) {
            int i = perm[s0 + r], nf = row_flying(veh, i, fly0, nf0, fly);
            for (int c = 0; c < nb; c++) f[r + (size_t)c * nb] = m0_entry(wb, v, i, perm[s0 + c], gamma, fly, nf);
        }
        if (lu_factor(nb, f, wb->qpiv + base + s0)) return 1;
        f += (size_t)nb * nb;
    }
    return 0;
}

/* Vehicle v's columns (its first contact is j0) appended from wb->r on, U in Z. */
static void vehicle_columns(mlpv_woodbury *wb, int v, int j0, const int *in_contact)
{
    const mlpv_plant *p = wb->p;
    const mlpv_plant_work *w = wb->w;
    const mlpv_vehicle *veh = &p->veh[v];
    int ns = wb->ns, nvv = veh->ns, nc = veh->nc, nf = 0;
    for (int l = 0; l < nc; l++) /* the flying contacts, in order */
        if (!touching(in_contact, j0 + l)) wb->flyl[nf++] = l;
    for (int k = 0; k < nc; k++) {
        int j = j0 + k;
        const double *bw = w->bw + (size_t)j * ns, *g = w->g + (size_t)j * ns;
        if (touching(in_contact, j) && !all_zero(ns, bw)) { /* [bw_j; 0] [dy_j; c_j]^T */
            column *U = &wb->Z[wb->r], *Vr = &wb->V[wb->r];
            U->cont = 1, U->veh = -1;
            memcpy(U->c, bw, (size_t)ns * sizeof(double));
            Vr->cont = 1, Vr->veh = nvv > 0 ? v : -1;
            memcpy(Vr->c, w->dy + (size_t)j * ns, (size_t)ns * sizeof(double));
            for (int q = 0; q < nvv; q++) Vr->v[q] = w->mC[v][k + q * nc];
            set_range(Vr, nvv);
            wb->r++;
        }
        if (nvv == 0 || all_zero(ns, g)) continue;
        column *U = &wb->Z[wb->r], *Vr = &wb->V[wb->r]; /* [0; B~_k] [g_k; 0]^T */
        int nonzero = 0;
        for (int i = 0; i < nvv; i++) {
            double b = w->mB[v][i + k * nvv];
            for (int q = 0; q < nf; q++) {
                int l = wb->flyl[q];
                b -= veh->F[i + l * nvv] * w->mD[v][l + k * nc];
            }
            U->v[i] = b;
            nonzero |= b != 0;
        }
        if (!nonzero) continue;
        U->cont = 0, U->veh = v;
        Vr->cont = 1, Vr->veh = -1;
        memcpy(Vr->c, g, (size_t)ns * sizeof(double));
        wb->r++;
    }
}

/* Nonlinear elements need no structure of their own: their tangents are rank-1 terms in
 * the vehicle block (A) and in the columns driven by u' (B) and the rows of the contact
 * forces (C, D), which mlpv__plant_tangent folds into the vehicle's matrices. */
int mlpv__woodbury_setup_at(mlpv_woodbury *wb, double t, const double *x, double gamma,
                           const int *in_contact)
{
    const mlpv_plant *p = wb->p;
    const mlpv_continuum *c = p->cont;
    int N = c->nmodes;
    mlpv__plant_geometry(p, wb->w, t);
    mlpv__plant_tangent(p, wb->w, x, in_contact);
    wb->gamma = gamma;
    for (int k = 0; k < N; k++) { /* [1 - g a11, -g a12; -g a21, 1 - g a22]^-1 */
        double a = 1 - gamma * c->a11[k], b = -gamma * c->a12[k];
        double cc = -gamma * c->a21[k], d = 1 - gamma * c->a22[k], det = a * d - b * cc;
        if (det == 0) return 1;
        double *q = wb->pinv + 4 * k;
        q[0] = d / det, q[1] = -b / det, q[2] = -cc / det, q[3] = a / det;
    }
    wb->r = 0;
    for (int v = 0, j0 = 0; v < p->nveh; j0 += p->veh[v].nc, v++) {
        if (factor_vehicle(wb, v, j0, gamma, in_contact)) return 1;
        vehicle_columns(wb, v, j0, in_contact);
    }
    int r = wb->r;
    for (int k = 0; k < r; k++) { /* U -> Z = M0^-1 U, part by part */
        column *z = &wb->Z[k];
        if (z->cont) apply_modes(wb, z->c);
        if (z->veh >= 0) {
            apply_vehicle(wb, z->veh, z->v);
            set_range(z, p->veh[z->veh].ns);
        }
    }
    for (int b = 0; b < r; b++)
        for (int a = 0; a < r; a++)
            wb->K[a + (size_t)b * r] =
                (a == b) - gamma * column_dot_column(wb, &wb->V[a], &wb->Z[b]);
    return r > 0 && lu_factor(r, wb->K, wb->kpiv);
}

void mlpv__woodbury_solve(mlpv_woodbury *wb, const double *b, double *x)
{
    const mlpv_plant *p = wb->p;
    int n = wb->n, r = wb->r;
    if (x != b) memcpy(x, b, (size_t)n * sizeof(double));
    apply_modes(wb, x); /* y0 = M0^-1 b */
    for (int v = 0; v < p->nveh; v++)
        if (p->veh[v].ns > 0) apply_vehicle(wb, v, x + p->veh_offset[v]);
    if (r == 0) return;
    for (int a = 0; a < r; a++) wb->t[a] = column_dot(wb, &wb->V[a], x);
    lu_solve(r, wb->K, wb->kpiv, wb->t);
    for (int a = 0; a < r; a++) { /* x += gamma Z t */
        const column *z = &wb->Z[a];
        double ca = wb->gamma * wb->t[a];
        if (z->cont)
            for (int i = 0; i < wb->ns; i++) x[i] += ca * z->c[i];
        if (z->veh >= 0) {
            double *xv = x + p->veh_offset[z->veh];
            for (int i = z->lo; i < z->hi; i++) xv[i] += ca * z->v[i];
        }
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
    if (wb->ark ? ARKStepGetNonlinearSystemData(wb->cv, &tcur, &ypred, &yn, &fn, &gamma, &zn1, &ud)
                : CVodeGetNonlinearSystemData(wb->cv, &tcur, &ypred, &yn, &fn, &gamma, &rl1, &zn1, &ud))
        return -1;
    /* the Jacobian at the predicted state, as CVODE's own direct solvers do */
    return mlpv__woodbury_setup_at(wb, mlpv__sim_inside(tcur, wb->window), N_VGetArrayPointer(ypred),
                                   gamma, wb->in_contact);
}

static int ls_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, realtype tol)
{
    mlpv_woodbury *wb = S->content;
    realtype gamma = wb->gamma;
    mlpv__woodbury_solve(wb, N_VGetArrayPointer(b), N_VGetArrayPointer(x));
    int got = wb->ark ? ARKStepGetCurrentGamma(wb->cv, &gamma) : CVodeGetCurrentGamma(wb->cv, &gamma);
    if (got == 0 && gamma != wb->gamma && wb->gamma != 0)
        N_VScale(2.0 / (1.0 + gamma / wb->gamma), x, x);
    return 0;
}

/* The solve is exact and ignores CVODE's tolerance: accepting scaling vectors spares the
 * two vector operations per Newton iteration (a constant vector and its weighted norm)
 * with which CVODE otherwise rescales that tolerance for a solver without them. */
static int ls_setscaling(SUNLinearSolver S, N_Vector s1, N_Vector s2)
{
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

int mlpv__woodbury_attach_ark(void *arkode_mem, SUNLinearSolver S, const char **failed)
{
    int flag = ARKStepSetLinearSolver(arkode_mem, S, NULL);
    if (flag) {
        *failed = "ARKStepSetLinearSolver";
        return flag;
    }
    flag = ARKStepSetPreconditioner(arkode_mem, noop_psetup, noop_psolve);
    if (flag) *failed = "ARKStepSetPreconditioner";
    return flag;
}

static int ls_free(SUNLinearSolver S)
{
    if (!S) return 0;
    S->content = NULL; /* the woodbury object belongs to the caller */
    SUNLinSolFreeEmpty(S);
    return 0;
}

void mlpv__woodbury_window(mlpv_woodbury *wb, const double *window)
{
    wb->window = window;
}

SUNLinearSolver mlpv__woodbury_sunlinsol(mlpv_woodbury *wb, void *mem, int ark, const int *in_contact,
                                        SUNContext sun)
{
    SUNLinearSolver S = SUNLinSolNewEmpty(sun);
    if (!S) return NULL;
    wb->cv = mem;
    wb->ark = ark;
    wb->in_contact = in_contact;
    S->content = wb;
    S->ops->gettype = ls_type;
    S->ops->setup = ls_setup;
    S->ops->setpreconditioner = ls_setprec;
    S->ops->setatimes = ls_setatimes;
    S->ops->setscalingvectors = ls_setscaling;
    S->ops->solve = ls_solve;
    S->ops->free = ls_free;
    return S;
}
