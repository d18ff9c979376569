/* The frozen generalized plant (A, B, C, D)(zeta, zetadot) for a choice of channels. */
#include "mlpv/lpv.h"

#include "lpv_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* State names: q1.., dq1.. for a real-mode continuum (s = [q; q']), sR1.., sI1.. otherwise;
 * then "name.v" for the states of vehicle v (1-based). */
void mlpv__lpv_name_states(const mlpv_plant *p, mlpv_ss *sys)
{
    const mlpv_continuum *c = p->cont;
    int N = c->nmodes, real = 1;
    for (int n = 0; n < N; n++)
        real = real && c->a11[n] == 0 && c->a12[n] == 1;
    for (int n = 0; n < N; n++) {
        snprintf(sys->xname[n], MLPV_NAME_LEN, "%s%d", real ? "q" : "sR", n + 1);
        snprintf(sys->xname[N + n], MLPV_NAME_LEN, "%s%d", real ? "dq" : "sI", n + 1);
    }
    for (int v = 0; v < p->nveh; v++)
        for (int i = 0; i < p->veh[v].ns; i++)
            snprintf(sys->xname[p->veh_offset[v] + i], MLPV_NAME_LEN, "%.20s.%d",
                     p->veh[v].state_name[i], v + 1);
}

/* Row r of C, D for the dynamic contact force y_j = C_v x_v + D_v u' of contact j, with
 * u'_l = g_l.s - hdot_l (g_l = cv(zeta_l) + zetadot_l cx(zeta_l), stored at g + l ns). */
static mlpv_status force_row(const mlpv_plant *p, const mlpv_lpv_channels *ch, const double *g,
                             const double *zeta, int j, int r, mlpv_ss *sys, mlpv_error *err)
{
    int ns = p->ns, v = p->contact_veh[j], k = p->contact_local[j];
    const mlpv_vehicle *veh = &p->veh[v];
    int nc = veh->nc, j0 = j - k, off = p->veh_offset[v];
    /* the vehicle's matrices where its front contact is (a gain schedule moves them) */
    double *mbuf = malloc((size_t)mlpv_vehicle_mats_size(veh) * sizeof *mbuf + sizeof(double));
    if (!mbuf) return MLPV_FAIL(err, MLPV_ENOMEM, "vehicle matrices");
    const double *A, *B, *C, *D;
    mlpv_vehicle_mats(veh, mlpv_plant_schedule_front(p, v, zeta), mbuf, &A, &B, &C, &D);
    for (int l = 0; l < nc; l++) {
        double Dkl = D[k + l * nc];
        if (Dkl == 0) continue;
        const double *gl = g + (size_t)(j0 + l) * ns;
        for (int i = 0; i < ns; i++)
            MLPV_AT(&sys->C, r, i) += Dkl * gl[i];
        for (int c = 0; c < ch->nu; c++)
            if (ch->in_kind[c] == MLPV_IN_ROAD && ch->in_contact[c] == j0 + l)
                MLPV_AT(&sys->D, r, c) -= Dkl;
    }
    for (int i = 0; i < veh->ns; i++)
        MLPV_AT(&sys->C, r, off + i) = C[k + i * nc];
    free(mbuf);
    return MLPV_OK;
}

mlpv_status mlpv_lpv_frozen(const mlpv_plant *p, const mlpv_lpv_channels *ch, const double *zeta,
                            const double *zetadot, mlpv_ss *sys, mlpv_error *err)
{
    if (!sys) return MLPV_FAIL(err, MLPV_EINVAL, "system is NULL");
    memset(sys, 0, sizeof *sys);
    if (!p || !ch || !zeta || !zetadot || ch->nu < 1 || ch->ny < 1)
        return MLPV_FAIL(err, MLPV_EINVAL, "plant, channels or contacts missing");
    int nx = p->nx, ns = p->ns, m = p->ncontacts, need_d = 0, need_r = 0;
    for (int c = 0; c < ch->nu; c++) {
        if (ch->in_contact[c] < 0 || ch->in_contact[c] >= m)
            return MLPV_FAIL(err, MLPV_EINVAL, "input %d: contact %d out of range", c + 1,
                             ch->in_contact[c] + 1);
        need_d |= ch->in_kind[c] == MLPV_IN_FORCE;
        need_r |= ch->in_kind[c] == MLPV_IN_ROAD;
    }
    mlpv_mat A = {0}, Bd = {0}, Br = {0};
    double *buf = NULL;
    mlpv_status s =
        mlpv_plant_frozen(p, zeta, zetadot, &A, need_d ? &Bd : NULL, need_r ? &Br : NULL, err);
    if (s) return s;
    if ((s = mlpv_ss_alloc(sys, nx, ch->nu, ch->ny, err))) goto done;
    /* cw, cv at a point (2 ns), then g_j for every contact (m ns) */
    buf = malloc(((size_t)2 + (size_t)m) * (size_t)ns * sizeof *buf);
    double *cx = malloc((size_t)ns * sizeof *cx);
    if (!buf || !cx) {
        free(cx);
        s = MLPV_FAIL(err, MLPV_ENOMEM, "frozen plant workspace");
        goto done;
    }
    double *cw = buf, *cv = buf + ns, *g = buf + 2 * ns;
    for (int j = 0; j < m; j++) {
        double *gj = g + (size_t)j * ns;
        const mlpv_vehicle *vj = &p->veh[p->contact_veh[j]]; /* velocity at the sensed point */
        p->cont->eval(p->cont, zeta[j] + vj->sense_offset[p->contact_local[j]], NULL, NULL, gj, cx);
        for (int i = 0; i < ns; i++)
            gj[i] += zetadot[j] * cx[i];
    }
    free(cx);
    for (int j = 0; j < nx; j++)
        memcpy(&MLPV_AT(&sys->A, 0, j), &MLPV_AT(&A, 0, j), (size_t)nx * sizeof(double));
    for (int c = 0; c < ch->nu; c++) {
        const mlpv_mat *Bsrc = ch->in_kind[c] == MLPV_IN_ROAD ? &Br : &Bd;
        for (int i = 0; i < nx; i++)
            MLPV_AT(&sys->B, i, c) = MLPV_AT(Bsrc, i, ch->in_contact[c]);
        memcpy(sys->uname[c], ch->uname[c], MLPV_NAME_LEN);
    }
    for (int r = 0; r < ch->ny; r++) {
        int k = ch->out_kind[r];
        memcpy(sys->yname[r], ch->yname[r], MLPV_NAME_LEN);
        if (k == MLPV_OUT_W || k == MLPV_OUT_V || k == MLPV_OUT_A) {
            p->cont->eval(p->cont, ch->out_x[r], NULL, cw, cv, NULL);
            const double *c0 = k == MLPV_OUT_W ? cw : cv;
            if (k != MLPV_OUT_A) {
                for (int i = 0; i < ns; i++)
                    MLPV_AT(&sys->C, r, i) = c0[i];
                continue;
            }
            /* a = cv.s' with s' the continuum rows of A x + B u */
            for (int j = 0; j < nx; j++) {
                double t = 0;
                for (int i = 0; i < ns; i++)
                    t += cv[i] * MLPV_AT(&A, i, j);
                MLPV_AT(&sys->C, r, j) = t;
            }
            for (int c = 0; c < ch->nu; c++) {
                double t = 0;
                for (int i = 0; i < ns; i++)
                    t += cv[i] * MLPV_AT(&sys->B, i, c);
                MLPV_AT(&sys->D, r, c) = t;
            }
        } else if (k == MLPV_OUT_FORCE) {
            if ((s = force_row(p, ch, g, zeta, ch->out_index[r], r, sys, err))) goto done;
        } else {
            MLPV_AT(&sys->C, r, ch->out_index[r]) = 1;
        }
    }
    mlpv__lpv_name_states(p, sys);
done:
    if (s) mlpv_ss_clear(sys);
    free(buf);
    mlpv_mat_clear(&A), mlpv_mat_clear(&Bd), mlpv_mat_clear(&Br);
    return s;
}
