/* Certificate options, results and their names. */
#include "cert_impl.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void mlpv_cert_options_default(mlpv_cert_options *o)
{
    if (!o) return;
    o->knots = 5;
    o->kappa = 1e6;
    o->eps = 1e-7;
    o->min_margin = 1e-10;
    o->gamma_backoff = 1e-5;
    o->balance = 1;
    mlpv_sdp_options_default(&o->sdp);
}

void mlpv_cert_result_clear(mlpv_cert_result *r)
{
    if (!r) return;
    for (int j = 0; r->P && j < r->nknots; j++) mlpv_mat_clear(&r->P[j]);
    free(r->P), free(r->knots);
    r->P = NULL, r->knots = NULL, r->nknots = 0;
}

const char *mlpv_cert_status_name(mlpv_cert_status s)
{
    switch (s) {
    case MLPV_CERT_CERTIFIED: return "certified";
    case MLPV_CERT_NOT_CERTIFIED: return "not_certified";
    case MLPV_CERT_FAILED: return "failed";
    }
    return "unknown";
}

const char *mlpv_cert_kind_name(mlpv_cert_kind k)
{
    switch (k) {
    case MLPV_CERT_CQLF: return "cqlf";
    case MLPV_CERT_PDLF: return "pdlf";
    case MLPV_CERT_L2GAIN: return "l2gain";
    }
    return "unknown";
}

void mlpv__cert_result_init(mlpv_cert_result *r, mlpv_cert_kind kind, const mlpv_cert_grid *g)
{
    memset(r, 0, sizeof *r);
    r->kind = kind;
    r->status = MLPV_CERT_FAILED;
    r->margin = r->check = r->sdp_objective = r->gamma = NAN;
    r->rate[0] = g ? g->rate[0] : NAN, r->rate[1] = g ? g->rate[1] : NAN;
    r->nx = g ? g->nx : 0;
    r->csdp_code = -1;
}

void mlpv__cert_result_msg(mlpv_cert_result *r, mlpv_cert_status s, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(r->message, sizeof r->message, fmt, ap);
    va_end(ap);
    r->status = s;
}

double mlpv__cert_rate(const mlpv_cert_grid *g, int r)
{
    return g->nrate == 2 ? g->rate[r] : g->rate[0];
}

int mlpv__cert_segments(double theta, double t0, double t1, int nknots, mlpv_cert_seg seg[2])
{
    if (nknots < 2 || !(t1 > t0)) {
        seg[0] = (mlpv_cert_seg){0, 0, 0, 0};
        return 1;
    }
    double h = (t1 - t0) / (nknots - 1), u = (theta - t0) / h, tol = 1e-9;
    int j = (int)floor(u + tol);
    if (j < 0) j = 0;
    if (j > nknots - 2) j = nknots - 2;
    double lam = u - j;
    if (lam < tol) lam = 0;
    if (lam > 1 - tol) lam = 1;
    seg[0] = (mlpv_cert_seg){j, j + 1, lam, 1 / h};
    if (lam == 0 && j > 0) { /* on interior knot j: the left slope too */
        seg[1] = (mlpv_cert_seg){j - 1, j, 1, 1 / h};
        return 2;
    }
    return 1;
}
