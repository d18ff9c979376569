/* The gridded LPV system a certificate is computed on, and its construction from a plant
 * (frozen matrices at every grid point and rate vertex, optionally with fewer modes). */
#include "mlpv/cert.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void mlpv_cert_grid_clear(mlpv_cert_grid *g)
{
    if (!g) return;
    int nm = g->ngrid * g->nrate;
    for (int i = 0; i < nm; i++) {
        if (g->A) mlpv_mat_clear(&g->A[i]);
        if (g->B) mlpv_mat_clear(&g->B[i]);
        if (g->C) mlpv_mat_clear(&g->C[i]);
    }
    free(g->A), free(g->B), free(g->C), free(g->theta), free(g->xname);
    mlpv_mat_clear(&g->D);
    memset(g, 0, sizeof *g);
}

mlpv_status mlpv_cert_grid_alloc(mlpv_cert_grid *g, int nx, int nu, int ny, int ngrid, int nrate,
                                 mlpv_error *err)
{
    if (!g) return MLPV_FAIL(err, MLPV_EINVAL, "grid is NULL");
    memset(g, 0, sizeof *g);
    if (nx < 1 || nu < 0 || ny < 0 || (nu == 0) != (ny == 0) || ngrid < 1 || nrate < 1 ||
        nrate > 2)
        return MLPV_FAIL(err, MLPV_EINVAL, "bad grid sizes (nx %d, nu %d, ny %d, %d points, %d rates)",
                         nx, nu, ny, ngrid, nrate);
    mlpv_status s = MLPV_OK;
    int nm = ngrid * nrate;
    g->nx = nx, g->nu = nu, g->ny = ny, g->ngrid = ngrid, g->nrate = nrate;
    g->theta = calloc((size_t)ngrid, sizeof *g->theta);
    g->A = calloc((size_t)nm, sizeof *g->A);
    g->xname = calloc((size_t)nx, sizeof *g->xname);
    if (nu) g->B = calloc((size_t)nm, sizeof *g->B), g->C = calloc((size_t)nm, sizeof *g->C);
    if (!g->theta || !g->A || !g->xname || (nu && (!g->B || !g->C))) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "certificate grid");
        goto done;
    }
    for (int i = 0; i < nm && !s; i++) {
        s = mlpv_mat_alloc(&g->A[i], nx, nx, err);
        if (!s && nu) s = mlpv_mat_alloc(&g->B[i], nx, nu, err);
        if (!s && nu) s = mlpv_mat_alloc(&g->C[i], ny, nx, err);
    }
    if (!s) s = mlpv_mat_alloc(&g->D, ny, nu, err);
    for (int i = 0; i < nx; i++) snprintf(g->xname[i], MLPV_NAME_LEN, "x%d", i + 1);
done:
    if (s) {
        g->nrate = g->nrate ? g->nrate : 1;
        mlpv_cert_grid_clear(g);
    }
    return s;
}

mlpv_status mlpv_cert_keep_states(const mlpv_plant *p, int modes, int *keep, int *nkeep,
                                  mlpv_error *err)
{
    if (!p || !keep || !nkeep) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    int N = p->cont->nmodes, k = modes <= 0 || modes > N ? N : modes, n = 0;
    for (int i = 0; i < k; i++) keep[n++] = i;         /* q_1..q_k */
    for (int i = 0; i < k; i++) keep[n++] = N + i;     /* qdot_1..qdot_k */
    for (int i = p->ns; i < p->nx; i++) keep[n++] = i; /* vehicles */
    *nkeep = n;
    return MLPV_OK;
}

/* The same names as the LPV form: q1.., dq1.. (sR, sI for complex modes), "e.1". */
static void name_states(const mlpv_plant *p, char (*name)[MLPV_NAME_LEN])
{
    const mlpv_continuum *c = p->cont;
    int N = c->nmodes, real = 1;
    for (int n = 0; n < N; n++) real = real && c->a11[n] == 0 && c->a12[n] == 1;
    for (int n = 0; n < N; n++) {
        snprintf(name[n], MLPV_NAME_LEN, "%s%d", real ? "q" : "sR", n + 1);
        snprintf(name[N + n], MLPV_NAME_LEN, "%s%d", real ? "dq" : "sI", n + 1);
    }
    for (int v = 0; v < p->nveh; v++)
        for (int i = 0; i < p->veh[v].ns; i++)
            snprintf(name[p->veh_offset[v] + i], MLPV_NAME_LEN, "%.20s.%d",
                     p->veh[v].state_name[i], v + 1);
}

/* Contacts with vehicle 1's front at theta and every vehicle at its t = 0 offset from it. */
static void default_contacts(const mlpv_plant *p, double theta, double *zeta, double *zd)
{
    double shift = theta - p->veh[0].position;
    for (int j = 0; j < p->ncontacts; j++) {
        const mlpv_vehicle *v = &p->veh[p->contact_veh[j]];
        zeta[j] = mlpv_vehicle_contact_position(v, p->contact_local[j], v->position + shift);
        zd[j] = v->speed;
    }
}

static void take(const mlpv_mat *src, const int *ri, int nr, const int *ci, int nc, mlpv_mat *dst)
{
    for (int j = 0; j < nc; j++)
        for (int i = 0; i < nr; i++)
            MLPV_AT(dst, i, j) = MLPV_AT(src, ri ? ri[i] : i, ci ? ci[j] : j);
}

mlpv_status mlpv_cert_grid_from_plant(const mlpv_plant *p, const mlpv_lpv_channels *ch, int ngrid,
                                      const double *theta, const double *zeta,
                                      const double *zetadot, double rate_lo, double rate_hi,
                                      int modes, mlpv_cert_grid *g, mlpv_error *err)
{
    if (g) memset(g, 0, sizeof *g);
    if (!p || !theta || !g) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    if (p->nveh < 1 || p->ncontacts < 1) return MLPV_FAIL(err, MLPV_EINVAL, "the plant has no vehicle");
    if ((zeta == NULL) != (zetadot == NULL))
        return MLPV_FAIL(err, MLPV_EINVAL, "give both zeta and zetadot, or neither");
    int own = isnan(rate_lo) && isnan(rate_hi);
    if (!own && !(isfinite(rate_lo) && isfinite(rate_hi) && rate_lo <= rate_hi))
        return MLPV_FAIL(err, MLPV_EINVAL, "rate interval [%g, %g] is not finite and ordered",
                         rate_lo, rate_hi);
    for (int k = 0; k < ngrid; k++)
        if (!isfinite(theta[k]) || (k && theta[k] <= theta[k - 1]))
            return MLPV_FAIL(err, MLPV_EINVAL, "grid must be finite and strictly ascending (point %d)",
                             k + 1);
    int m = p->ncontacts, nx = p->nx, nr = own || rate_lo == rate_hi ? 1 : 2, n = 0;
    int *keep = malloc((size_t)nx * sizeof *keep);
    double *zt = malloc((size_t)m * sizeof *zt), *zd = malloc((size_t)m * sizeof *zd);
    double *zr = malloc((size_t)m * sizeof *zr);
    char(*names)[MLPV_NAME_LEN] = calloc((size_t)nx, sizeof *names);
    mlpv_mat A = {0};
    mlpv_ss sys = {0};
    mlpv_status s = MLPV_OK;
    if (!keep || !zt || !zd || !zr || !names) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "certificate grid");
        goto done;
    }
    if ((s = mlpv_cert_keep_states(p, modes, keep, &n, err))) goto done;
    int nu = ch ? ch->nu : 0, ny = ch ? ch->ny : 0;
    if ((s = mlpv_cert_grid_alloc(g, n, nu, ny, ngrid, nr, err))) goto done;
    memcpy(g->theta, theta, (size_t)ngrid * sizeof *theta);
    g->rate[0] = rate_lo, g->rate[1] = rate_hi;
    g->modes = (n - (nx - p->ns)) / 2;
    name_states(p, names);
    for (int i = 0; i < n; i++) memcpy(g->xname[i], names[keep[i]], MLPV_NAME_LEN);
    for (int k = 0; k < ngrid; k++) {
        if (zeta) memcpy(zt, zeta + (size_t)k * m, (size_t)m * sizeof *zt),
                  memcpy(zd, zetadot + (size_t)k * m, (size_t)m * sizeof *zd);
        else default_contacts(p, theta[k], zt, zd);
        double v1 = zd[0]; /* contact 0 is vehicle 1's front */
        if (own && k == 0) g->rate[0] = g->rate[1] = v1;
        for (int r = 0; r < nr; r++) {
            double rate = own ? v1 : g->rate[r];
            if (own && fabs(v1 - g->rate[0]) > 1e-12 * (1 + fabs(v1))) {
                s = MLPV_FAIL(err, MLPV_EINVAL, "vehicle 1's speed changes over the grid (%g "
                              "at point %d, %g at the first): give a rate interval", v1, k + 1,
                              g->rate[0]);
                goto done;
            }
            for (int j = 0; j < m; j++) zr[j] = v1 != 0 ? zd[j] * rate / v1 : rate;
            int idx = k * nr + r;
            if (ch) {
                if ((s = mlpv_lpv_frozen(p, ch, zt, zr, &sys, err))) goto done;
                take(&sys.A, keep, n, keep, n, &g->A[idx]);
                take(&sys.B, keep, n, NULL, nu, &g->B[idx]);
                take(&sys.C, NULL, ny, keep, n, &g->C[idx]);
                if (k == 0 && r == 0) take(&sys.D, NULL, ny, NULL, nu, &g->D);
                for (int e = 0; e < ny * nu; e++)
                    if (fabs(sys.D.data[e % ny + (size_t)(e / ny) * sys.D.ld] -
                             g->D.data[e % ny + (size_t)(e / ny) * g->D.ld]) >
                        1e-12 * (1 + mlpv_mat_maxabs(&g->D))) {
                        s = MLPV_FAIL(err, MLPV_EINVAL, "D varies over the grid: choose "
                                      "channels without feed-through changes");
                        goto done;
                    }
                mlpv_ss_clear(&sys);
            } else {
                if ((s = mlpv_plant_frozen(p, zt, zr, &A, NULL, NULL, err))) goto done;
                take(&A, keep, n, keep, n, &g->A[idx]);
                mlpv_mat_clear(&A);
            }
        }
    }
done:
    if (s) mlpv_cert_grid_clear(g);
    mlpv_mat_clear(&A);
    mlpv_ss_clear(&sys);
    free(keep), free(zt), free(zd), free(zr), free(names);
    return s;
}
