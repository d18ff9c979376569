/* The frozen-parameter sweep: every grid point in blocks handed to worker threads, then
 * the eigenvalue curves matched serially along position (mlpv/analyze.h). */
#include "mlpv/analyze.h"

#include "mlpv/eigtrack.h"
#include "mlpv/lyap.h"
#include "mlpv/norms.h"
#include "util.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void mlpv_analyze_opts_default(mlpv_analyze_opts *o)
{
    memset(o, 0, sizeof *o);
    o->eig = o->h2 = o->hinf = o->lyap = 1;
    o->hinf_tol = 1e-7;
    o->warm = 2;
    o->block = 16;
    o->threads = 1;
}

void mlpv_analysis_clear(mlpv_analysis *r)
{
    if (!r) return;
    free(r->position), free(r->speed), free(r->time), free(r->zeta), free(r->zetadot);
    free(r->abscissa), free(r->min_damping), free(r->h2), free(r->hinf), free(r->hinf_freq);
    free(r->lyap), free(r->hinf_iterations), free(r->eig_re), free(r->eig_im), free(r->stable);
    memset(r, 0, sizeof *r);
}

/* Shared state of one sweep. Workers take blocks (speed s, positions [b B, (b+1) B)) in
 * order from `next`; everything else they write goes to the point's own entries. */
typedef struct {
    const mlpv_plant *p;
    const mlpv_lpv_channels *ch;
    const mlpv_analyze_opts *o;
    mlpv_analysis *r;
    int nsp, block, nblocks, nunits;
    pthread_mutex_t mu;
    int next, done, stop;
    mlpv_status status;
    mlpv_error err; /* the first fatal error */
} sweep;

static void note_failure(sweep *sw, int k, const mlpv_error *e, const char *what)
{
    pthread_mutex_lock(&sw->mu);
    if (sw->r->nfailed++ == 0)
        snprintf(sw->r->first_failure, sizeof sw->r->first_failure, "%s at position %g: %.400s",
                 what, sw->r->position[k], e->message);
    pthread_mutex_unlock(&sw->mu);
}

/* One grid point; warm (rad/s, <= 0 none) is the previous point's H-infinity peak. */
static mlpv_status compute_point(sweep *sw, int k, double warm, mlpv_error *err)
{
    mlpv_analysis *r = sw->r;
    const mlpv_analyze_opts *o = sw->o;
    int m = r->ncontacts, nx = r->nx;
    double *zeta = r->zeta + (size_t)k * m, *zd = r->zetadot + (size_t)k * m;
    double *re = r->eig_re + (size_t)k * nx, *im = r->eig_im + (size_t)k * nx;
    double V = isnan(r->speed[k]) ? 0 : r->speed[k];
    mlpv_ss sys = {0};
    mlpv_error e;
    mlpv_status s;
    if ((s = mlpv_analyze_contacts(sw->p, r->position[k], V, zeta, zd, &r->time[k], err)) ||
        (s = mlpv_lpv_frozen(sw->p, sw->ch, zeta, zd, &sys, err)))
        goto done;
    if (o->eig) {
        if ((s = mlpv_mat_eig(&sys.A, re, im, err))) goto done;
        r->abscissa[k] = mlpv_eig_abscissa(nx, re);
        r->min_damping[k] = mlpv_eig_min_damping(nx, re, im);
        double scale = 0, tol;
        for (int i = 0; i < nx; i++) scale = fmax(scale, hypot(re[i], im[i]));
        tol = MLPV_STABILITY_RTOL * scale;
        r->stable[k] = r->abscissa[k] < -tol ? MLPV_STABLE : r->abscissa[k] <= tol ? MLPV_MARGINAL : MLPV_UNSTABLE;
    }
    if (o->h2) {
        mlpv_error_clear(&e);
        if ((s = mlpv_h2_norm(&sys, &r->h2[k], &e))) {
            if (s != MLPV_ENUMERIC) goto fatal;
            r->h2[k] = NAN, note_failure(sw, k, &e, "H2 norm");
        }
    }
    if (o->hinf) {
        mlpv_hinf_result h;
        double sw_ = 0;
        mlpv_error_clear(&e);
        if (o->warm == 2 && warm > 0 && !(r->abscissa[k] >= 0) &&
            (s = mlpv_hinf_refine_peak(&sys, warm, &warm, &sw_, NULL, &e)))
            goto fatal;
        if ((s = mlpv_hinf_compute(&sys, o->hinf_tol, warm, &h, &e))) {
            if (s != MLPV_ENUMERIC) goto fatal;
            note_failure(sw, k, &e, "H-infinity norm");
        } else {
            r->hinf[k] = h.norm, r->hinf_freq[k] = h.peak_freq;
        }
        r->hinf_iterations[k] = h.iterations;
    }
    if (o->lyap) {
        int pd = 0;
        mlpv_error_clear(&e);
        if ((s = mlpv_lyap_check(&sys.A, &pd, NULL, &e))) {
            if (s != MLPV_ENUMERIC) goto fatal;
            note_failure(sw, k, &e, "Lyapunov test");
            pd = -1;
        }
        r->lyap[k] = pd;
    }
    if (o->eig && r->stable[k] != MLPV_STABLE) { /* unbounded, whatever rounding gave */
        if (o->h2) r->h2[k] = INFINITY;
        if (o->hinf) r->hinf[k] = INFINITY, r->hinf_freq[k] = NAN;
    }
    s = MLPV_OK;
    goto done;
fatal:
    *err = e;
done:
    mlpv_ss_clear(&sys);
    return s;
}

static void *worker(void *arg)
{
    sweep *sw = arg;
    mlpv_error err;
    for (;;) {
        pthread_mutex_lock(&sw->mu);
        int u = sw->stop ? sw->nunits : sw->next++;
        pthread_mutex_unlock(&sw->mu);
        if (u >= sw->nunits) break;
        int sp = u / sw->nblocks, b = u % sw->nblocks, npos = sw->r->npos;
        int i1 = (b + 1) * sw->block < npos ? (b + 1) * sw->block : npos;
        double warm = 0;
        for (int i = b * sw->block; i < i1; i++) {
            int k = i * sw->nsp + sp;
            mlpv_error_clear(&err);
            mlpv_status s = compute_point(sw, k, warm, &err);
            pthread_mutex_lock(&sw->mu);
            if (s && !sw->status) sw->status = s, sw->err = err;
            if (s) sw->stop = 1;
            int stop = sw->stop, done = ++sw->done;
            if (!stop && sw->o->progress)
                sw->o->progress(sw->o->progress_ctx, (double)done / sw->r->npoints);
            pthread_mutex_unlock(&sw->mu);
            if (stop) return NULL;
            double f = sw->r->hinf_freq[k];
            warm = (sw->o->warm > 0 && isfinite(f) && f > 0) ? f : 0;
        }
    }
    return NULL;
}

static mlpv_status alloc_results(mlpv_analysis *r, int npoints, int nx, int m, mlpv_error *err)
{
    size_t n = (size_t)npoints, nm = n * (size_t)(m ? m : 1), ne = n * (size_t)(nx ? nx : 1);
    r->position = malloc(n * sizeof(double)), r->speed = malloc(n * sizeof(double));
    r->time = malloc(n * sizeof(double));
    r->zeta = calloc(nm, sizeof(double)), r->zetadot = calloc(nm, sizeof(double));
    r->abscissa = malloc(n * sizeof(double)), r->min_damping = malloc(n * sizeof(double));
    r->h2 = malloc(n * sizeof(double)), r->hinf = malloc(n * sizeof(double));
    r->hinf_freq = malloc(n * sizeof(double)), r->lyap = malloc(n * sizeof(int));
    r->hinf_iterations = calloc(n, sizeof(int));
    r->eig_re = calloc(ne, sizeof(double)), r->eig_im = calloc(ne, sizeof(double));
    r->stable = malloc(n * sizeof(int));
    if (!r->position || !r->speed || !r->time || !r->zeta || !r->zetadot || !r->abscissa ||
        !r->min_damping || !r->h2 || !r->hinf || !r->hinf_freq || !r->lyap || !r->hinf_iterations ||
        !r->eig_re || !r->eig_im || !r->stable)
        return MLPV_FAIL(err, MLPV_ENOMEM, "results of %d grid points", npoints);
    for (size_t k = 0; k < n; k++) {
        r->time[k] = r->abscissa[k] = r->min_damping[k] = NAN;
        r->h2[k] = r->hinf[k] = r->hinf_freq[k] = NAN;
        r->lyap[k] = -1, r->stable[k] = -2;
    }
    return MLPV_OK;
}

/* Match the eigenvalues of each position to the previous one at the same speed. */
static mlpv_status track(mlpv_analysis *r, int nsp, mlpv_error *err)
{
    int nx = r->nx;
    for (int sp = 0; sp < nsp; sp++)
        for (int i = 1; i < r->npos; i++) {
            size_t k = (size_t)(i * nsp + sp) * nx, k1 = (size_t)((i - 1) * nsp + sp) * nx;
            size_t k2 = i >= 2 ? (size_t)((i - 2) * nsp + sp) * nx : 0;
            mlpv_status s =
                mlpv_eig_track(nx, r->eig_re + k1, r->eig_im + k1, i >= 2 ? r->eig_re + k2 : NULL,
                               i >= 2 ? r->eig_im + k2 : NULL, r->eig_re + k, r->eig_im + k, err);
            if (s) return s;
        }
    return MLPV_OK;
}

mlpv_status mlpv_analyze(const mlpv_plant *p, const mlpv_lpv_channels *ch,
                         const mlpv_analyze_opts *o, mlpv_analysis *r, mlpv_error *err)
{
    if (!r) return MLPV_FAIL(err, MLPV_EINVAL, "result is NULL");
    memset(r, 0, sizeof *r);
    if (!p || !ch || !o || !o->position) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    if (o->npos < 1 || o->nspeeds < 0 || (o->nspeeds > 0 && !o->speeds))
        return MLPV_FAIL(err, MLPV_EINVAL, "grid needs at least one position");
    for (int i = 0; i < o->npos; i++)
        if (!isfinite(o->position[i]))
            return MLPV_FAIL(err, MLPV_EINVAL, "grid position %d is not finite", i + 1);
    for (int i = 0; i < o->nspeeds; i++)
        if (!(o->speeds[i] > 0 && isfinite(o->speeds[i])))
            return MLPV_FAIL(err, MLPV_EINVAL, "speed %d must be > 0 (got %g)", i + 1,
                             o->speeds[i]);
    if (o->hinf && o->hinf_tol > 0.1)
        return MLPV_FAIL(err, MLPV_EINVAL, "hinf_tol must be <= 0.1 (got %g)", o->hinf_tol);
    mlpv_analyze_opts oo = *o;
    if (!(oo.hinf_tol > 0)) oo.hinf_tol = 1e-7;
    if (oo.block <= 0) oo.block = 16;
    if (oo.threads <= 0) oo.threads = 1;
    int nsp = o->nspeeds > 0 ? o->nspeeds : 1, npoints = o->npos * nsp;
    if ((long)o->npos * nsp > 100000000L)
        return MLPV_FAIL(err, MLPV_EINVAL, "grid of %ld points is too large", (long)o->npos * nsp);
    r->npos = o->npos, r->nspeeds = o->nspeeds, r->npoints = npoints;
    r->nx = p->nx, r->nu = ch->nu, r->ny = ch->ny, r->ncontacts = p->ncontacts;
    mlpv_status s = alloc_results(r, npoints, p->nx, p->ncontacts, err);
    if (s) return s;
    for (int i = 0; i < o->npos; i++)
        for (int sp = 0; sp < nsp; sp++) {
            r->position[i * nsp + sp] = o->position[i];
            r->speed[i * nsp + sp] = o->nspeeds > 0 ? o->speeds[sp] : NAN;
        }
    sweep sw = {0};
    sw.p = p, sw.ch = ch, sw.o = &oo, sw.r = r, sw.nsp = nsp, sw.block = oo.block;
    sw.nblocks = (o->npos + oo.block - 1) / oo.block;
    sw.nunits = sw.nblocks * nsp;
    int nthr = oo.threads < sw.nunits ? oo.threads : sw.nunits;
    if (pthread_mutex_init(&sw.mu, NULL) != 0)
        return MLPV_FAIL(err, MLPV_ESOLVER, "cannot create a mutex");
    double t0 = mlpv__now();
    pthread_t *th = nthr > 1 ? calloc((size_t)nthr, sizeof *th) : NULL;
    int started = 0;
    if (nthr > 1 && !th) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "thread table");
    } else if (nthr > 1) {
        for (; started < nthr; started++)
            if (pthread_create(&th[started], NULL, worker, &sw) != 0) break;
        if (started == 0) worker(&sw); /* no thread at all: run here */
        for (int t = 0; t < started; t++)
            pthread_join(th[t], NULL);
    } else {
        worker(&sw);
    }
    free(th);
    pthread_mutex_destroy(&sw.mu);
    if (!s && sw.status) {
        if (err) *err = sw.err;
        s = sw.status;
    }
    if (!s && oo.eig) s = track(r, nsp, err);
    r->seconds = mlpv__now() - t0;
    return s;
}

static int worst(const mlpv_analysis *r, const double *v)
{
    int best = -1;
    for (int k = 0; k < r->npoints; k++)
        if (!isnan(v[k]) && (best < 0 || v[k] > v[best])) best = k;
    return best;
}

int mlpv_analysis_worst_abscissa(const mlpv_analysis *r)
{
    return r && r->abscissa ? worst(r, r->abscissa) : -1;
}

int mlpv_analysis_max_hinf(const mlpv_analysis *r)
{
    return r && r->hinf ? worst(r, r->hinf) : -1;
}
