/* The LPV plant: interconnection of Eqs. (9)-(20) in the SPEC realization. */
#include "mlpv/plant.h"

#include "mlpv/element.h"
#include "plant_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>


void mlpv_plant_free(mlpv_plant *p)
{
    if (!p) return;
    mlpv_continuum_free(p->cont);
    for (int v = 0; v < p->nveh; v++) mlpv_vehicle_clear(&p->veh[v]);
    free(p->veh);
    mlpv_road_free(p->road);
    free(p->veh_offset);
    free(p->contact_veh);
    free(p->contact_local);
    free(p->d);
    free(p);
}

/* Largest velocity feed-through |cw(x).bw(x')| over 41 x 41 span positions, times the
 * largest contact damping |D_jj|: the gain of the loop u' -> y -> W -> u' that integral
 * causality needs to be absent. */
static mlpv_status check_loop(mlpv_plant *p, mlpv_error *err)
{
    enum { K = 41 };
    int ns = p->ns;
    double Dmax = 0, ft = 0;
    for (int v = 0; v < p->nveh; v++)
        for (int k = 0; k < p->veh[v].nc; k++)
            Dmax = fmax(Dmax, fabs(p->veh[v].D[k + k * p->veh[v].nc]));
    double *cw = malloc((size_t)K * ns * sizeof *cw), *bw = malloc((size_t)K * ns * sizeof *bw);
    if (!cw || !bw) {
        free(cw), free(bw);
        return MLPV_FAIL(err, MLPV_ENOMEM, "algebraic-loop check");
    }
    for (int i = 0; i < K; i++) {
        double x = p->cont->length * i / (K - 1);
        p->cont->eval(p->cont, x, bw + (size_t)i * ns, cw + (size_t)i * ns, NULL, NULL);
    }
    for (int i = 0; i < K; i++)
        for (int j = 0; j < K; j++) {
            double s = 0;
            for (int q = 0; q < ns; q++) s += cw[(size_t)i * ns + q] * bw[(size_t)j * ns + q];
            ft = fmax(ft, fabs(s));
        }
    free(cw), free(bw);
    p->loop_gain = Dmax * ft;
    if (!(p->loop_gain <= 1e-2))
        return MLPV_FAIL(err, MLPV_EINVAL,
                         "algebraic loop: the %s continuum's velocity has a feed-through of %.3g "
                         "m/s per N from the contact forces (Phi^T Omega^-1 conj(Psi) != 0, seed "
                         "paper Sec. 3), and velocity-driven vehicles with contact damping %.3g N s/m "
                         "close a loop of gain %.3g > 1e-2; keep more modes so the feed-through "
                         "cancels, or use contacts without damping",
                         p->cont->model, ft, Dmax, p->loop_gain);
    return MLPV_OK;
}

mlpv_status mlpv_plant_create(mlpv_continuum *cont, mlpv_vehicle *veh, int nveh, mlpv_road *road,
                              double gravity, mlpv_contact_law contact, mlpv_plant **out,
                              mlpv_error *err)
{
    if (!out) return MLPV_FAIL(err, MLPV_EINVAL, "output pointer is NULL");
    *out = NULL;
    if (!cont || !cont->eval || cont->nmodes < 1)
        return MLPV_FAIL(err, MLPV_EINVAL, "continuum is missing or has no modes");
    if (nveh < 0 || (nveh > 0 && !veh)) return MLPV_FAIL(err, MLPV_EINVAL, "vehicles are missing");
    if (!isfinite(gravity) || gravity < 0)
        return MLPV_FAIL(err, MLPV_EINVAL, "gravity must be >= 0 (got %g)", gravity);
    if (contact != MLPV_CONTACT_BILATERAL && contact != MLPV_CONTACT_UNILATERAL)
        return MLPV_FAIL(err, MLPV_EINVAL, "unknown contact law %d", (int)contact);
    int m = 0, nx = 2 * cont->nmodes;
    for (int v = 0; v < nveh; v++) {
        if (veh[v].nc < 1 || veh[v].nc > MLPV_MAX_CONTACTS || veh[v].ns < 0)
            return MLPV_FAIL(err, MLPV_EINVAL, "vehicle %d has %d contacts (1..%d allowed)", v + 1,
                             veh[v].nc, MLPV_MAX_CONTACTS);
        for (int e = 0; e < veh[v].nelem; e++) /* the preloads hold under one gravity only */
            if (veh[v].elem[e].ns != veh[v].ns ||
                !(fabs(veh[v].elem[e].gravity - gravity) <= 1e-12 * (1 + gravity)))
                return MLPV_FAIL(err, MLPV_EINVAL,
                                 "vehicle %d, element %s: built for gravity %g (the plant's is "
                                 "%g) or for another vehicle",
                                 v + 1, veh[v].elem[e].name, veh[v].elem[e].gravity, gravity);
        m += veh[v].nc;
        nx += veh[v].ns;
    }
    mlpv_plant *p = calloc(1, sizeof *p);
    if (!p) return MLPV_FAIL(err, MLPV_ENOMEM, "plant");
    p->veh_offset = calloc((size_t)(nveh ? nveh : 1), sizeof(int));
    p->contact_veh = calloc((size_t)(m ? m : 1), sizeof(int));
    p->contact_local = calloc((size_t)(m ? m : 1), sizeof(int));
    p->d = calloc((size_t)(m ? m : 1), sizeof(double));
    if (!p->veh_offset || !p->contact_veh || !p->contact_local || !p->d) {
        free(p->veh_offset), free(p->contact_veh), free(p->contact_local), free(p->d), free(p);
        return MLPV_FAIL(err, MLPV_ENOMEM, "plant");
    }
    p->cont = cont;
    p->veh = veh;
    p->nveh = nveh;
    p->road = road;
    p->gravity = gravity;
    p->contact = contact;
    p->ns = 2 * cont->nmodes;
    p->nx = nx;
    p->ncontacts = m;
    int off = p->ns, j = 0;
    for (int v = 0; v < nveh; v++) {
        p->veh_offset[v] = off;
        off += veh[v].ns;
        for (int k = 0; k < veh[v].nc; k++, j++) {
            p->contact_veh[j] = v;
            p->contact_local[j] = k;
            p->d[j] = veh[v].static_share[k] * veh[v].mass * gravity;
        }
    }
    mlpv_status s = check_loop(p, err);
    if (s) {
        p->cont = NULL, p->veh = NULL, p->road = NULL, p->nveh = 0; /* the caller keeps them */
        mlpv_plant_free(p);
        return s;
    }
    *out = p;
    return MLPV_OK;
}

void mlpv_plant_work_free(mlpv_plant_work *w)
{
    if (!w) return;
    free(w->zeta), free(w->zetadot), free(w->bw), free(w->cw), free(w->cv), free(w->cx);
    free(w->g), free(w->dy), free(w->u), free(w->y), free(w->on), free(w->xdot);
    free(w->mA), free(w->mB), free(w->mC), free(w->mD), free(w->mbuf), free(w->moff);
    free(w->tbuf), free(w->toff), free(w->eoff), free(w->edF), free(w->eka), free(w->eca);
    free(w->edelta), free(w->erate);
    for (int v = 0; w->sp && v < w->nveh; v++) free(w->sp[v]);
    free(w->sp);
    free(w);
}

/* The nonzero pattern of a rows x cols column-major M into idx: row starts at idx[0..rows]
 * (relative to idx + rows + 1), then the column indices, row by row; returns the count of
 * ints written. idx NULL: only counted. */
static int pattern(const double *M, int rows, int cols, int *idx)
{
    int n = 0;
    for (int i = 0; i < rows; i++) {
        if (idx) idx[i] = n;
        for (int k = 0; k < cols; k++)
            if (M[i + (size_t)k * rows] != 0) {
                if (idx) idx[rows + 1 + n] = k;
                n++;
            }
    }
    if (idx) idx[rows] = n;
    return rows + 1 + n;
}

/* Vehicle v's sparse index (plant_impl.h), or NULL where the dense loops are used. */
static int *sparse_index(const mlpv_vehicle *v, int *fail)
{
    int ns = v->ns, nc = v->nc;
    if (v->nknots || ns <= MLPV_PLANT_SPARSE_MIN) return NULL;
    int na = pattern(v->A, ns, ns, NULL), nb = pattern(v->B, ns, nc, NULL);
    int ncc = pattern(v->C, nc, ns, NULL), nd = pattern(v->D, nc, nc, NULL);
    int *idx = malloc((size_t)(na + nb + ncc + nd) * sizeof(int));
    if (!idx) {
        *fail = 1;
        return NULL;
    }
    pattern(v->A, ns, ns, idx);
    pattern(v->B, ns, nc, idx + na);
    pattern(v->C, nc, ns, idx + na + nb);
    pattern(v->D, nc, nc, idx + na + nb + ncc);
    return idx;
}

mlpv_status mlpv_plant_work_create(const mlpv_plant *p, mlpv_plant_work **out, mlpv_error *err)
{
    if (!p || !out) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    *out = NULL;
    mlpv_plant_work *w = calloc(1, sizeof *w);
    if (!w) return MLPV_FAIL(err, MLPV_ENOMEM, "plant workspace");
    size_t m = (size_t)(p->ncontacts ? p->ncontacts : 1), mn = m * (size_t)p->ns;
    w->zeta = calloc(m, sizeof(double)), w->zetadot = calloc(m, sizeof(double));
    w->bw = calloc(mn, sizeof(double)), w->cw = calloc(mn, sizeof(double));
    w->cv = calloc(mn, sizeof(double)), w->cx = calloc(mn, sizeof(double));
    w->g = calloc(mn, sizeof(double)), w->dy = calloc(mn, sizeof(double));
    w->u = calloc(m, sizeof(double)), w->y = calloc(m, sizeof(double));
    w->on = calloc(m, sizeof(int)); /* off, with the shapes zero as calloc leaves them */
    w->xdot = calloc((size_t)p->nx, sizeof(double));
    size_t nv = (size_t)(p->nveh ? p->nveh : 1), msz = 0;
    w->mA = calloc(nv, sizeof *w->mA), w->mB = calloc(nv, sizeof *w->mB);
    w->mC = calloc(nv, sizeof *w->mC), w->mD = calloc(nv, sizeof *w->mD);
    w->moff = calloc(nv, sizeof *w->moff);
    for (int v = 0; v < p->nveh; v++)
        if (w->moff) w->moff[v] = msz, msz += p->veh[v].nknots ? (size_t)mlpv_vehicle_mats_size(&p->veh[v]) : 0;
    w->mbuf = calloc(msz ? msz : 1, sizeof(double));
    size_t tsz = 0, ne = 0;
    w->toff = calloc(nv, sizeof *w->toff), w->eoff = calloc(nv, sizeof *w->eoff);
    for (int v = 0; v < p->nveh && w->toff && w->eoff; v++) {
        w->toff[v] = tsz, w->eoff[v] = (int)ne;
        if (p->veh[v].nelem) tsz += (size_t)mlpv_vehicle_mats_size(&p->veh[v]);
        ne += (size_t)p->veh[v].nelem;
    }
    w->nelem = (int)ne;
    if (!ne) ne = 1;
    w->tbuf = calloc(tsz ? tsz : 1, sizeof(double));
    w->edF = calloc(ne, sizeof(double)), w->eka = calloc(ne, sizeof(double));
    w->eca = calloc(ne, sizeof(double)), w->edelta = calloc(ne, sizeof(double));
    w->erate = calloc(ne, sizeof(double));
    int spfail = 0;
    w->sp = calloc(nv, sizeof *w->sp);
    w->nveh = p->nveh;
    for (int v = 0; v < p->nveh && w->sp; v++) w->sp[v] = sparse_index(&p->veh[v], &spfail);
    if (spfail || !w->sp || !w->zeta || !w->zetadot || !w->bw || !w->cw || !w->cv || !w->cx || !w->g || !w->dy ||
        !w->u || !w->y || !w->on || !w->xdot || !w->mA || !w->mB || !w->mC || !w->mD ||
        !w->moff || !w->mbuf ||
        !w->toff || !w->eoff || !w->tbuf || !w->edF || !w->eka || !w->eca || !w->edelta ||
        !w->erate) {
        mlpv_plant_work_free(w);
        return MLPV_FAIL(err, MLPV_ENOMEM, "plant workspace");
    }
    *out = w;
    return MLPV_OK;
}


static int touching(const int *in_contact, int j)
{
    return !in_contact || in_contact[j];
}

/* fv = A xv + B u over the nonzeros in the index sp (plant_impl.h), in the dense order. */
__attribute__((noinline)) static void sparse_state_eq(const int *sp, int nv, int nc, const double *A, const double *B,
                            const double *xv, const double *u, double *fv)
{
    const int *ra = sp, *ca = ra + nv + 1, *rb = ca + ra[nv], *cb = rb + nv + 1;
    for (int i = 0; i < nv; i++) {
        double s = 0;
        for (int q = ra[i]; q < ra[i + 1]; q++) s += A[i + ca[q] * nv] * xv[ca[q]];
        for (int q = rb[i]; q < rb[i + 1]; q++) s += B[i + cb[q] * nv] * u[cb[q]];
        fv[i] = s;
    }
}

/* Row k of C xv + D u over the nonzeros in sp. */
__attribute__((noinline)) static double sparse_output(const int *sp, int nv, int nc, int k, const double *C, const double *D,
                            const double *xv, const double *u)
{
    const int *ra = sp, *rb = ra + nv + 1 + ra[nv], *rc = rb + nv + 1 + rb[nv];
    const int *cc = rc + nc + 1, *rd = cc + rc[nc], *cd = rd + nc + 1;
    double y = 0;
    for (int q = rc[k]; q < rc[k + 1]; q++) y += C[k + cc[q] * nc] * xv[cc[q]];
    for (int q = rd[k]; q < rd[k + 1]; q++) y += D[k + cd[q] * nc] * u[cd[q]];
    return y;
}

void mlpv_plant_rhs(const mlpv_plant *p, mlpv_plant_work *w, double t, const double *x,
                    const int *in_contact, double *xdot, double *W)
{
    int N = p->cont->nmodes, ns = p->ns;
    const mlpv_continuum *c = p->cont;
    mlpv_plant_contacts(p, t, w->zeta, w->zetadot);
    mlpv__plant_eval_contacts(p, w);
    mlpv__plant_eval_u(p, w, x);
    for (int n = 0; n < N; n++) {
        xdot[n] = c->a11[n] * x[n] + c->a12[n] * x[N + n];
        xdot[N + n] = c->a21[n] * x[n] + c->a22[n] * x[N + n];
    }
    int j0 = 0;
    for (int v = 0; v < p->nveh; v++) {
        const mlpv_vehicle *veh = &p->veh[v];
        int nv = veh->ns, nc = veh->nc, off = p->veh_offset[v];
        const double *xv = x + off, *u = w->u + j0;
        const double *A = w->mA[v], *B = w->mB[v], *C = w->mC[v], *D = w->mD[v];
        double *fv = xdot + off;
        /* fixed matrices with a sparse index (mlpv__plant_eval_contacts above made A..D the
         * vehicle's own): the sums without their zero terms */
        const int *sp = w->sp[v];
        if (sp) {
            sparse_state_eq(sp, nv, nc, A, B, xv, u, fv);
        } else {
            for (int i = 0; i < nv; i++) {
                double s = 0;
                for (int k = 0; k < nv; k++) s += A[i + k * nv] * xv[k];
                for (int k = 0; k < nc; k++) s += B[i + k * nv] * u[k];
                fv[i] = s;
            }
        }
        if (veh->nelem) { /* nonlinear corrections on top of the linear model */
            mlpv__plant_eval_elements(p, w, v, xv, u, in_contact, j0);
            for (int e = 0; e < veh->nelem; e++) {
                double dF = w->edF[w->eoff[v] + e];
                if (dF != 0)
                    for (int i = 0; i < nv; i++) fv[i] += veh->elem[e].F[i] * dF;
            }
        }
        for (int k = 0; k < nc; k++) {
            double y = 0;
            if (sp) {
                y = sparse_output(sp, nv, nc, k, C, D, xv, u);
            } else {
                for (int i = 0; i < nv; i++) y += C[k + i * nc] * xv[i];
                for (int l = 0; l < nc; l++) y += D[k + l * nc] * u[l];
            }
            for (int e = 0; e < veh->nelem; e++) y += veh->elem[e].h[k] * w->edF[w->eoff[v] + e];
            int j = j0 + k;
            double Wj;
            if (touching(in_contact, j)) {
                Wj = p->d[j] + y;
            } else { /* free flight: the contact element carries no force, y = -d */
                for (int i = 0; i < nv; i++) fv[i] += veh->F[i + k * nv] * (-p->d[j] - y);
                Wj = 0;
            }
            w->y[j] = y;
            if (W) W[j] = Wj;
            if (Wj != 0 && w->on[j]) {
                const double *bw = w->bw + (size_t)j * ns;
                for (int i = 0; i < ns; i++) xdot[i] += bw[i] * Wj;
            }
        }
        j0 += nc;
    }
}

/* Jacobian at the contact geometry in w (positions, speeds, shapes, dy evaluated). */
static void fill_jacobian(const mlpv_plant *p, mlpv_plant_work *w, const int *in_contact,
                          double *J, int ld)
{
    int N = p->cont->nmodes, ns = p->ns, nx = p->nx;
    const mlpv_continuum *c = p->cont;
    for (int jc = 0; jc < nx; jc++) memset(J + (size_t)jc * ld, 0, (size_t)nx * sizeof(double));
#define JJ(i, k) J[(size_t)(i) + (size_t)(k) * (size_t)ld]
    for (int n = 0; n < N; n++) {
        JJ(n, n) = c->a11[n];
        JJ(n, N + n) = c->a12[n];
        JJ(N + n, n) = c->a21[n];
        JJ(N + n, N + n) = c->a22[n];
    }
    int j0 = 0;
    for (int v = 0; v < p->nveh; v++) {
        const mlpv_vehicle *veh = &p->veh[v];
        int nv = veh->ns, nc = veh->nc, off = p->veh_offset[v];
        for (int i = 0; i < nv; i++)
            for (int k = 0; k < nv; k++) JJ(off + i, off + k) = w->mA[v][i + k * nv];
        for (int k = 0; k < nc; k++) {
            const double *g = w->g + (size_t)(j0 + k) * ns;
            for (int i = 0; i < nv; i++) { /* vehicle driven by u'_k */
                double b = w->mB[v][i + k * nv];
                if (b != 0)
                    for (int q = 0; q < ns; q++) JJ(off + i, q) += b * g[q];
            }
        }
        for (int k = 0; k < nc; k++) {
            int j = j0 + k;
            const double *dy = w->dy + (size_t)j * ns;
            if (touching(in_contact, j)) { /* s' += bw_j (d + C xv + D u') */
                const double *bw = w->bw + (size_t)j * ns;
                for (int q = 0; q < ns; q++) {
                    if (dy[q] != 0)
                        for (int i = 0; i < ns; i++) JJ(i, q) += bw[i] * dy[q];
                }
                for (int q = 0; q < nv; q++) {
                    double cq = w->mC[v][k + q * nc];
                    if (cq != 0)
                        for (int i = 0; i < ns; i++) JJ(i, off + q) += bw[i] * cq;
                }
            } else { /* xv' += F_k (-d - y_k) */
                for (int i = 0; i < nv; i++) {
                    double f = veh->F[i + k * nv];
                    if (f == 0) continue;
                    for (int q = 0; q < ns; q++) JJ(off + i, q) -= f * dy[q];
                    for (int q = 0; q < nv; q++) JJ(off + i, off + q) -= f * w->mC[v][k + q * nc];
                }
            }
        }
        j0 += nc;
    }
#undef JJ
}

void mlpv_plant_jacobian(const mlpv_plant *p, mlpv_plant_work *w, double t, const int *in_contact,
                         double *J, int ld)
{
    mlpv__plant_geometry(p, w, t);
    fill_jacobian(p, w, in_contact, J, ld);
}

void mlpv__plant_jacobian_at(const mlpv_plant *p, mlpv_plant_work *w, double t, const double *x,
                            const int *in_contact, double *J, int ld)
{
    mlpv__plant_geometry(p, w, t);
    mlpv__plant_tangent(p, w, x, in_contact);
    fill_jacobian(p, w, in_contact, J, ld);
}

mlpv_status mlpv_plant_frozen(const mlpv_plant *p, const double *zeta, const double *zetadot,
                              mlpv_mat *A, mlpv_mat *Bd, mlpv_mat *Br, mlpv_error *err)
{
    if (!p || !zeta || !zetadot || !A) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    int nx = p->nx, m = p->ncontacts, ns = p->ns;
    for (int j = 0; j < m; j++)
        if (!isfinite(zeta[j]) || !isfinite(zetadot[j]))
            return MLPV_FAIL(err, MLPV_EINVAL, "contact %d: position and speed must be finite", j + 1);
    mlpv_plant_work *w = NULL;
    mlpv_status s = mlpv_plant_work_create(p, &w, err);
    if (s) return s;
    if ((s = mlpv_mat_alloc(A, nx, nx, err))) goto done;
    if (Bd && (s = mlpv_mat_alloc(Bd, nx, m, err))) goto done;
    if (Br && (s = mlpv_mat_alloc(Br, nx, m, err))) goto done;
    memcpy(w->zeta, zeta, (size_t)m * sizeof(double));
    memcpy(w->zetadot, zetadot, (size_t)m * sizeof(double));
    mlpv__plant_eval_contacts(p, w);
    mlpv__plant_eval_dy(p, w);
    if (strcmp(mlpv_plant_linearization(p), "static_equilibrium")) mlpv__plant_tangent_stated(p, w);
    fill_jacobian(p, w, NULL, A->data, A->ld);
    if (Bd) /* d_j enters the continuum only: the vehicles do not feel it */
        for (int j = 0; j < m; j++)
            for (int i = 0; i < ns; i++) MLPV_AT(Bd, i, j) = w->bw[(size_t)j * ns + i];
    if (Br) { /* hdot_j: u'_j -= hdot_j, felt by the vehicle and through D by the continuum */
        int j0 = 0;
        for (int v = 0; v < p->nveh; v++) {
            const mlpv_vehicle *veh = &p->veh[v];
            int nv = veh->ns, nc = veh->nc, off = p->veh_offset[v];
            for (int l = 0; l < nc; l++) {
                for (int i = 0; i < nv; i++) MLPV_AT(Br, off + i, j0 + l) = -w->mB[v][i + l * nv];
                for (int k = 0; k < nc; k++) {
                    double Dkl = w->mD[v][k + l * nc];
                    const double *bw = w->bw + (size_t)(j0 + k) * ns;
                    for (int i = 0; i < ns; i++) MLPV_AT(Br, i, j0 + l) -= bw[i] * Dkl;
                }
            }
            j0 += nc;
        }
    }
done:
    if (s) {
        mlpv_mat_clear(A);
        if (Bd) mlpv_mat_clear(Bd);
        if (Br) mlpv_mat_clear(Br);
    }
    mlpv_plant_work_free(w);
    return s;
}

int mlpv__plant_contact_gap(const mlpv_plant *p, mlpv_plant_work *w, double t, const double *x,
                           int j, double *delta, double *force)
{
    const mlpv_vehicle *veh = &p->veh[p->contact_veh[j]];
    int k = p->contact_local[j], cs = veh->contact_state[k];
    if (cs < 0 || veh->contact_k[k] <= 0) return 0;
    int off = p->veh_offset[p->contact_veh[j]];
    /* delta' = e' is the same in contact and in flight (F has no entry in that row) */
    mlpv_plant_rhs(p, w, t, x, NULL, w->xdot, NULL);
    for (int e = 0; e < veh->nelem; e++) { /* a contact element with laws */
        const mlpv_element *el = &veh->elem[e];
        if (el->contact != k) continue;
        double fs, fd, rate = w->xdot[off + cs];
        *delta = el->delta0 + x[off + cs];
        mlpv_law_eval(&el->spring, *delta, &fs, NULL);
        mlpv_law_eval(&el->damper, rate, &fd, NULL);
        *force = fs + fd;
        return 1;
    }
    double kk = veh->contact_k[k], s0 = p->d[j] / kk;
    *delta = s0 + x[off + cs];
    *force = kk * *delta + veh->contact_c[k] * w->xdot[off + cs];
    return 1;
}

void mlpv_plant_bridge(const mlpv_plant *p, const double *x, const double *xdot, double pos,
                       double *w, double *v, double *a)
{
    int ns = p->ns;
    double buf[2 * 512], *cw = buf, *cv = buf + 512;
    double *heap = NULL;
    if (ns > 512) {
        heap = malloc(2 * (size_t)ns * sizeof(double));
        if (!heap) {
            if (w) *w = NAN;
            if (v) *v = NAN;
            if (a) *a = NAN;
            return;
        }
        cw = heap, cv = heap + ns;
    }
    p->cont->eval(p->cont, pos, NULL, cw, cv, NULL);
    if (w) *w = mlpv__dot(ns, cw, x);
    if (v) *v = mlpv__dot(ns, cv, x);
    if (a) *a = xdot ? mlpv__dot(ns, cv, xdot) : NAN;
    free(heap);
}
