/* The LPV form as an LFT: an LTI outer plant closed by the memoryless blocks Gamma(zeta),
 * Gamma'(zeta) (the paper's Figure 2). Only the blocks depend on the contact positions. */
#include "mlpv/lpv.h"

#include "lpv_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A sub-matrix view (no copy) of rows i0.., columns j0.. */
static mlpv_mat view(const mlpv_mat *M, int i0, int j0, int rows, int cols)
{
    mlpv_mat v = {rows, cols, M->ld, M->data + (size_t)i0 + (size_t)j0 * (size_t)M->ld};
    return v;
}

/* Vehicle terms of the outer plant: x_v' += B_v u'_l and y_k += D_v,kl u'_l for the u' input
 * column cu of contact l, scaled by sign (-1 for the road input, which enters as -hdot). */
static void vehicle_input(const mlpv_plant *p, int l, int cu, double sign, const int *yrow,
                          int nyrow, mlpv_ss *P)
{
    int v = p->contact_veh[l], kl = p->contact_local[l];
    const mlpv_vehicle *veh = &p->veh[v];
    int nv = veh->ns, nc = veh->nc, off = p->veh_offset[v], j0 = l - kl;
    for (int i = 0; i < nv; i++)
        MLPV_AT(&P->B, off + i, cu) += sign * veh->B[i + kl * nv];
    for (int r = 0; r < nyrow; r++) { /* yrow[r]: contact of output row r, or -1 */
        int j = yrow[r];
        if (j >= j0 && j < j0 + nc) MLPV_AT(&P->D, r, cu) += sign * veh->D[(j - j0) + kl * nc];
    }
}

mlpv_status mlpv_lpv_outer(const mlpv_plant *p, const mlpv_lpv_channels *ch, mlpv_ss *P,
                           mlpv_error *err)
{
    if (!P) return MLPV_FAIL(err, MLPV_EINVAL, "system is NULL");
    memset(P, 0, sizeof *P);
    if (!p || !ch) return MLPV_FAIL(err, MLPV_EINVAL, "plant or channels missing");
    for (int v = 0; v < p->nveh; v++) { /* the outer plant must be time invariant */
        int moved = p->veh[v].nknots > 0;
        for (int k = 0; k < p->veh[v].nc; k++) moved |= p->veh[v].sense_offset[k] != 0;
        if (moved)
            return MLPV_FAIL(err, MLPV_EINVAL,
                             "vehicle %d is gain scheduled or senses away from its contact: the "
                             "Gamma-block split covers time-invariant vehicles at their contacts",
                             v + 1);
    }
    const mlpv_continuum *c = p->cont;
    int nx = p->nx, ns = p->ns, N = c->nmodes, m = p->ncontacts, nu = ch->nu, ny = ch->ny;
    int nin = nu + ns + m, nout = ny + m + ns;
    int *yrow = malloc((size_t)nout * sizeof *yrow);
    double *cw = malloc(2 * (size_t)ns * sizeof *cw), *cv = cw ? cw + ns : NULL;
    mlpv_status s = MLPV_OK;
    if (!yrow || !cw) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "outer plant workspace");
        goto done;
    }
    if ((s = mlpv_ss_alloc(P, nx, nin, nout, err))) goto done;
    for (int n = 0; n < N; n++) {
        MLPV_AT(&P->A, n, n) = c->a11[n], MLPV_AT(&P->A, n, N + n) = c->a12[n];
        MLPV_AT(&P->A, N + n, n) = c->a21[n], MLPV_AT(&P->A, N + n, N + n) = c->a22[n];
    }
    for (int v = 0; v < p->nveh; v++) {
        const mlpv_vehicle *veh = &p->veh[v];
        int nv = veh->ns, off = p->veh_offset[v];
        for (int i = 0; i < nv; i++)
            for (int k = 0; k < nv; k++)
                MLPV_AT(&P->A, off + i, off + k) = veh->A[i + k * nv];
    }
    /* Output rows carrying a vehicle force: W rows of the chosen outputs and the Wt rows. */
    for (int r = 0; r < nout; r++)
        yrow[r] = -1;
    for (int r = 0; r < ny; r++)
        if (ch->out_kind[r] == MLPV_OUT_FORCE) yrow[r] = ch->out_index[r];
    for (int j = 0; j < m; j++)
        yrow[ny + j] = j;
    for (int i = 0; i < ns; i++)
        MLPV_AT(&P->B, i, nu + i) = 1; /* s' = A_c s + F */
    for (int l = 0; l < m; l++)
        vehicle_input(p, l, nu + ns + l, 1.0, yrow, nout, P);
    for (int cu = 0; cu < nu; cu++) {
        int j = ch->in_contact[cu];
        if (ch->in_kind[cu] == MLPV_IN_ROAD)
            vehicle_input(p, j, cu, -1.0, yrow, nout, P); /* u'_j -= hdot_j */
        else
            MLPV_AT(&P->D, ny + j, cu) = 1; /* Wt_j = d_j + y_j: the vehicle does not feel d */
        snprintf(P->uname[cu], MLPV_NAME_LEN, "%s", ch->uname[cu]);
    }
    for (int r = 0; r < nout; r++) { /* y_j = C_v x_v + D_v u' (the D part is done above) */
        int j = yrow[r];
        if (j < 0) continue;
        const mlpv_vehicle *veh = &p->veh[p->contact_veh[j]];
        int k = p->contact_local[j], off = p->veh_offset[p->contact_veh[j]];
        for (int i = 0; i < veh->ns; i++)
            MLPV_AT(&P->C, r, off + i) = veh->C[k + i * veh->nc];
    }
    for (int r = 0; r < ny; r++) {
        int k = ch->out_kind[r];
        snprintf(P->yname[r], MLPV_NAME_LEN, "%s", ch->yname[r]);
        if (k == MLPV_OUT_SUSP) MLPV_AT(&P->C, r, ch->out_index[r]) = 1;
        if (k != MLPV_OUT_W && k != MLPV_OUT_V && k != MLPV_OUT_A) continue;
        c->eval(c, ch->out_x[r], NULL, cw, cv, NULL);
        if (k != MLPV_OUT_A) {
            for (int i = 0; i < ns; i++)
                MLPV_AT(&P->C, r, i) = (k == MLPV_OUT_W ? cw : cv)[i];
            continue;
        }
        for (int i = 0; i < ns; i++) { /* a = cv.(A_c s + F) */
            double t = 0;
            for (int q = 0; q < ns; q++)
                t += cv[q] * MLPV_AT(&P->A, q, i);
            MLPV_AT(&P->C, r, i) = t;
            MLPV_AT(&P->D, r, nu + i) = cv[i];
        }
    }
    mlpv__lpv_name_states(p, P);
    for (int i = 0; i < ns; i++) {
        MLPV_AT(&P->C, ny + m + i, i) = 1; /* s goes out to the block */
        snprintf(P->uname[nu + i], MLPV_NAME_LEN, "F%d", i + 1);
        snprintf(P->yname[ny + m + i], MLPV_NAME_LEN, "s%d", i + 1);
    }
    for (int j = 0; j < m; j++) {
        snprintf(P->uname[nu + ns + j], MLPV_NAME_LEN, "du%d", j + 1);
        snprintf(P->yname[ny + j], MLPV_NAME_LEN, "Wt%d", j + 1);
    }
done:
    if (s) mlpv_ss_clear(P);
    free(yrow);
    free(cw);
    return s;
}

void mlpv_lpv_gamma_clear(mlpv_lpv_gamma *g)
{
    if (!g) return;
    mlpv_mat_clear(&g->Gb), mlpv_mat_clear(&g->Gv), mlpv_mat_clear(&g->Gx);
    mlpv_mat_clear(&g->Delta), mlpv_mat_clear(&g->Gamma), mlpv_mat_clear(&g->Gammap);
    memset(g, 0, sizeof *g);
}

mlpv_status mlpv_lpv_gamma_eval(const mlpv_plant *p, const double *zeta, const double *zetadot,
                                mlpv_lpv_gamma *g, mlpv_error *err)
{
    if (!g) return MLPV_FAIL(err, MLPV_EINVAL, "blocks are NULL");
    memset(g, 0, sizeof *g);
    if (!p || !zeta || !zetadot) return MLPV_FAIL(err, MLPV_EINVAL, "plant or contacts missing");
    const mlpv_continuum *c = p->cont;
    int ns = p->ns, N = c->nmodes, m = p->ncontacts, real = 1;
    for (int j = 0; j < m; j++)
        if (!isfinite(zeta[j]) || !isfinite(zetadot[j]))
            return MLPV_FAIL(err, MLPV_EINVAL, "contact %d: position and speed must be finite",
                             j + 1);
    for (int n = 0; n < N; n++)
        real = real && c->a11[n] == 0 && c->a12[n] == 1;
    mlpv_status s;
    if ((s = mlpv_mat_alloc(&g->Gb, ns, m, err)) || (s = mlpv_mat_alloc(&g->Gv, ns, m, err)) ||
        (s = mlpv_mat_alloc(&g->Gx, ns, m, err)) ||
        (s = mlpv_mat_alloc(&g->Delta, ns + m, m + ns, err)) ||
        (s = mlpv_mat_alloc(&g->Gamma, real ? N : 0, real ? m : 0, err)) ||
        (s = mlpv_mat_alloc(&g->Gammap, real ? N : 0, real ? m : 0, err))) {
        mlpv_lpv_gamma_clear(g);
        return s;
    }
    g->ns = ns, g->m = m, g->real_modes = real;
    for (int j = 0; j < m; j++) {
        c->eval(c, zeta[j], &MLPV_AT(&g->Gb, 0, j), NULL, &MLPV_AT(&g->Gv, 0, j),
                &MLPV_AT(&g->Gx, 0, j));
        for (int i = 0; i < ns; i++) {
            MLPV_AT(&g->Delta, i, j) = MLPV_AT(&g->Gb, i, j); /* F = Gb Wt */
            MLPV_AT(&g->Delta, ns + j, m + i) =               /* u' = (Gv' + diag(zd) Gx') s */
                MLPV_AT(&g->Gv, i, j) + zetadot[j] * MLPV_AT(&g->Gx, i, j);
        }
        for (int n = 0; real && n < N; n++) {
            MLPV_AT(&g->Gamma, n, j) = MLPV_AT(&g->Gb, N + n, j);
            MLPV_AT(&g->Gammap, n, j) = MLPV_AT(&g->Gx, n, j);
        }
    }
    return MLPV_OK;
}

mlpv_status mlpv_ss_lft(const mlpv_ss *P, const mlpv_mat *Delta, mlpv_ss *cl, mlpv_error *err)
{
    if (!cl) return MLPV_FAIL(err, MLPV_EINVAL, "system is NULL");
    memset(cl, 0, sizeof *cl);
    if (!P || !Delta || !Delta->data) return MLPV_FAIL(err, MLPV_EINVAL, "plant or block missing");
    int np = Delta->rows, nq = Delta->cols, nx = P->nx, nw = P->nu - np, nz = P->ny - nq;
    if (nw < 0 || nz < 0)
        return MLPV_FAIL(err, MLPV_EINVAL,
                         "block %d x %d does not fit a plant with %d inputs, %d outputs", np, nq,
                         P->nu, P->ny);
    mlpv_mat E = {0}, M = {0}, MC = {0}, MD = {0};
    mlpv_status s;
    /* M = (I - Delta D_qp)^-1 Delta, so that p = M (C_q x + D_qw w). */
    mlpv_mat Dqp = view(&P->D, nz, nw, nq, np), Cq = view(&P->C, nz, 0, nq, nx);
    mlpv_mat Dqw = view(&P->D, nz, 0, nq, nw), Bp = view(&P->B, 0, nw, nx, np);
    mlpv_mat Dzp = view(&P->D, 0, nw, nz, np);
    if ((s = mlpv_mat_alloc(&E, np, np, err)) || (s = mlpv_mat_copy(&M, Delta, err)) ||
        (s = mlpv_mat_alloc(&MC, np, nx, err)) || (s = mlpv_mat_alloc(&MD, np, nw, err)) ||
        (s = mlpv_mat_gemm('N', 'N', -1.0, Delta, &Dqp, 0.0, &E, err)))
        goto done;
    for (int i = 0; i < np; i++)
        MLPV_AT(&E, i, i) += 1;
    if ((s = mlpv_mat_solve(&E, &M, err))) {
        s = MLPV_FAIL(err, MLPV_ENUMERIC, "ill-posed loop: I - Delta D is singular");
        goto done;
    }
    if ((s = mlpv_mat_gemm('N', 'N', 1.0, &M, &Cq, 0.0, &MC, err)) ||
        (s = mlpv_mat_gemm('N', 'N', 1.0, &M, &Dqw, 0.0, &MD, err)) ||
        (s = mlpv_ss_alloc(cl, nx, nw, nz, err)))
        goto done;
    for (int j = 0; j < nx; j++) {
        for (int i = 0; i < nx; i++)
            MLPV_AT(&cl->A, i, j) = MLPV_AT(&P->A, i, j);
        for (int i = 0; i < nz; i++)
            MLPV_AT(&cl->C, i, j) = MLPV_AT(&P->C, i, j);
    }
    for (int j = 0; j < nw; j++) {
        for (int i = 0; i < nx; i++)
            MLPV_AT(&cl->B, i, j) = MLPV_AT(&P->B, i, j);
        for (int i = 0; i < nz; i++)
            MLPV_AT(&cl->D, i, j) = MLPV_AT(&P->D, i, j);
    }
    if ((s = mlpv_mat_gemm('N', 'N', 1.0, &Bp, &MC, 1.0, &cl->A, err)) ||
        (s = mlpv_mat_gemm('N', 'N', 1.0, &Bp, &MD, 1.0, &cl->B, err)) ||
        (s = mlpv_mat_gemm('N', 'N', 1.0, &Dzp, &MC, 1.0, &cl->C, err)) ||
        (s = mlpv_mat_gemm('N', 'N', 1.0, &Dzp, &MD, 1.0, &cl->D, err)))
        goto done;
    memcpy(cl->xname, P->xname, (size_t)nx * MLPV_NAME_LEN);
    memcpy(cl->uname, P->uname, (size_t)nw * MLPV_NAME_LEN);
    memcpy(cl->yname, P->yname, (size_t)nz * MLPV_NAME_LEN);
done:
    if (s) mlpv_ss_clear(cl);
    mlpv_mat_clear(&E), mlpv_mat_clear(&M), mlpv_mat_clear(&MC), mlpv_mat_clear(&MD);
    return s;
}
