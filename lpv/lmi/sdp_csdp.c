/* The CSDP adapter: our LMI problem -> CSDP's block structures -> sdp() -> y.
 *
 * CSDP solves  max tr(C X) s.t. tr(A_i X) = a_i, X >= 0  and its dual
 *              min a'y     s.t. sum_i y_i A_i - C = Z >= 0,
 * so a block s F(y) >= 0 (s = +1 for PSD, -1 for NSD) becomes A_i = s F_i, C = -s F0, a = c.
 *
 * What we contain here:
 * - easy_sdp() reads param.csdp from the working folder and prints: we never call it, nor
 *   initparams(); this file does easy_sdp's set-up itself with explicit parameters and
 *   printlevel 0 (every print in sdp() is guarded by printlevel), so stdout is never touched.
 * - 1-based indices: only this file sees them.
 * - exit() on a failed allocation or a malformed problem: problems are size-checked first
 *   (MLPV_LMI_MAX_VARS, MLPV_LMI_MAX_BYTES) and every constraint is non-empty by construction.
 * - not thread-safe (sdp.c keeps timing globals): every call runs under one static mutex, the
 *   only global state of the library. */
#include "lmi_impl.h"
#include "util.h"

#include <csdp/declarations.h>
#include <dlfcn.h>
#include <stdio.h>

#include "lapack.h" /* after CSDP's header, which declares BLAS routines itself */

#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

static pthread_mutex_t csdp_lock = PTHREAD_MUTEX_INITIALIZER;

#ifndef MLPV_CSDP_SONAME
#define MLPV_CSDP_SONAME "libsdp.so.0"
#endif

/* CSDP is loaded at the first solve, not linked: it needs LAPACK, which costs a process that
 * solves no SDP most of its start-up (src/base/lapack.c). LAPACK is loaded first, so OpenBLAS
 * is on one thread before CSDP uses it. The routines used, called through these pointers. */
#define CSDP_ROUTINES(X)                                                                    \
    X(initsoln) X(alloc_mat) X(alloc_mat_packed) X(makefill) X(sort_entries) X(sdp) \
    X(free_mat) X(free_mat_packed)
static struct {
#define CSDP_FIELD(name) __typeof__(name) *name;
    CSDP_ROUTINES(CSDP_FIELD)
#undef CSDP_FIELD
} csdp;
static char csdp_why[512];
static pthread_once_t csdp_once = PTHREAD_ONCE_INIT;

static void csdp_load(void)
{
    mlpv__lapack();
    /* RTLD_LOCAL: its own user_exit stays behind ours (below), which binds first when this
     * program exports it (the command and libmlpv.so do) */
    void *h = dlopen(MLPV_CSDP_SONAME, RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        const char *e = dlerror();
        snprintf(csdp_why, sizeof csdp_why, "CSDP (%s, Debian package libsdp0) cannot be loaded: %s",
                 MLPV_CSDP_SONAME, e ? e : "unknown error");
        return;
    }
#define CSDP_GET(name)                                                                      \
    if (!(*(void **)&csdp.name = dlsym(h, #name))) {                                        \
        snprintf(csdp_why, sizeof csdp_why, "CSDP (%s) has no %s", MLPV_CSDP_SONAME, #name); \
        csdp.free_mat_packed = NULL; /* the last: csdp_error reads it */                  \
        dlclose(h);                                                                         \
        return;                                                                             \
    }
    CSDP_ROUTINES(CSDP_GET)
#undef CSDP_GET
}

/* NULL once CSDP is ready (every routine found: the last one is), else why not. */
static const char *csdp_error(void)
{
    pthread_once(&csdp_once, csdp_load);
    return csdp.free_mat_packed ? NULL : csdp_why;
}

/* CSDP's iteration count. sdp() does not return it, but calls user_exit() (CSDP's hook that a
 * program may replace to stop the solver; libsdp's own returns 0) at the start of every pass of
 * its main loop with the iterate's y, and near the end also once per pass with a trial point's
 * y (its affine step). Ours returns 0, as libsdp's does, so the solver runs unchanged, and
 * counts the calls made with our y: the iterations. It binds instead of libsdp's because it is
 * exported (default visibility) and libsdp calls it through its PLT. Written and read only
 * under csdp_lock. When another library's user_exit binds first, nothing is counted and the
 * count is reported as unknown (-1). */
static int csdp_iterations;
static const double *csdp_y;

__attribute__((visibility("default"))) int user_exit(int n, int k, struct blockmatrix C, double *a,
                                                     double dobj, double pobj, double constant_offset,
                                                     struct constraintmatrix *constraints,
                                                     struct blockmatrix X, double *y,
                                                     struct blockmatrix Z, struct paramstruc params)
{
    (void)n, (void)k, (void)C, (void)a, (void)dobj, (void)pobj, (void)constant_offset;
    (void)constraints, (void)X, (void)Z, (void)params;
    csdp_iterations += y == csdp_y;
    return 0;
}

void mlpv_sdp_options_default(mlpv_sdp_options *o)
{
    if (!o) return;
    o->max_iter = 100;
    o->tol = 1e-8;
}

const char *mlpv_sdp_outcome_name(mlpv_sdp_outcome o)
{
    switch (o) {
    case MLPV_SDP_SOLVED: return "solved";
    case MLPV_SDP_INFEASIBLE: return "infeasible";
    case MLPV_SDP_UNBOUNDED: return "unbounded";
    case MLPV_SDP_REDUCED: return "reduced accuracy";
    case MLPV_SDP_FAILED: return "failed";
    }
    return "unknown";
}

/* CSDP's constraint data, built by us and freed by us. */
typedef struct {
    int n, k, nb;
    struct blockmatrix C;
    double *a;
    struct constraintmatrix *cons;   /* 1..k */
    struct sparseblock **byblocks;   /* 1..nb */
} csdp_prob;

static void free_prob_data(csdp_prob *p)
{
    if (p->C.blocks)
        for (int b = 1; b <= p->nb; b++) free(p->C.blocks[b].data.mat);
    free(p->C.blocks);
    if (p->cons)
        for (int i = 1; i <= p->k; i++) {
            struct sparseblock *s = p->cons[i].blocks;
            while (s) {
                struct sparseblock *next = s->next;
                free(s->entries), free(s->iindices), free(s->jindices), free(s);
                s = next;
            }
        }
    free(p->cons), free(p->a), free(p->byblocks);
}

/* Sparse block of constraint i in block b from the upper triangle of s * M. */
static struct sparseblock *make_sparse(const double *M, int size, double sgn, int i, int b)
{
    int nnz = 0;
    for (int c = 0; c < size; c++)
        for (int r = 0; r <= c; r++) nnz += M[r + (size_t)c * size] != 0;
    if (nnz == 0) return NULL;
    struct sparseblock *s = calloc(1, sizeof *s);
    if (!s) return NULL;
    s->entries = malloc((size_t)(nnz + 1) * sizeof *s->entries);
    s->iindices = malloc((size_t)(nnz + 1) * sizeof *s->iindices);
    s->jindices = malloc((size_t)(nnz + 1) * sizeof *s->jindices);
    if (!s->entries || !s->iindices || !s->jindices) {
        free(s->entries), free(s->iindices), free(s->jindices), free(s);
        return NULL;
    }
    int e = 0;
    for (int c = 0; c < size; c++)
        for (int r = 0; r <= c; r++) {
            double v = M[r + (size_t)c * size];
            if (v == 0) continue;
            e++;
            s->entries[e] = sgn * v, s->iindices[e] = r + 1, s->jindices[e] = c + 1;
        }
    s->numentries = nnz, s->blocknum = b, s->blocksize = size, s->constraintnum = i;
    return s;
}

static mlpv_status build(const mlpv_lmi *lmi, csdp_prob *p, mlpv_error *err)
{
    p->k = lmi->nvars, p->nb = lmi->nblocks;
    p->C.nblocks = p->nb;
    p->C.blocks = calloc((size_t)p->nb + 1, sizeof *p->C.blocks);
    p->a = calloc((size_t)p->k + 1, sizeof *p->a);
    p->cons = calloc((size_t)p->k + 1, sizeof *p->cons);
    p->byblocks = calloc((size_t)p->nb + 1, sizeof *p->byblocks);
    struct sparseblock **tail = calloc((size_t)p->nb + 1, sizeof *tail);
    if (!p->C.blocks || !p->a || !p->cons || !p->byblocks || !tail) goto nomem;
    for (int i = 1; i <= p->k; i++) p->a[i] = lmi->c[i - 1];
    /* Blocks in reverse order and pushed at the head: each constraint's list ends up ascending
     * by block; the by-block chains (nextbyblock) run over the constraints ascending. */
    for (int b = p->nb; b >= 1; b--) {
        const mlpv_lmi_blk *B = &lmi->blk[b - 1];
        double sgn = B->sense == MLPV_LMI_PSD ? 1.0 : -1.0;
        size_t nn = (size_t)B->size * B->size;
        p->n += B->size;
        p->C.blocks[b].blockcategory = MATRIX;
        p->C.blocks[b].blocksize = B->size;
        p->C.blocks[b].data.mat = malloc(nn * sizeof(double));
        if (!p->C.blocks[b].data.mat) goto nomem;
        for (size_t e = 0; e < nn; e++) p->C.blocks[b].data.mat[e] = -sgn * B->F0[e];
        for (int c = 0; c < B->size; c++) /* exactly symmetric, as CSDP assumes */
            for (int r = 0; r < c; r++)
                p->C.blocks[b].data.mat[c + (size_t)r * B->size] =
                    p->C.blocks[b].data.mat[r + (size_t)c * B->size];
    }
    for (int b = p->nb; b >= 1; b--) {
        const mlpv_lmi_blk *B = &lmi->blk[b - 1];
        double sgn = B->sense == MLPV_LMI_PSD ? 1.0 : -1.0;
        for (int t = 0; t < B->nterms; t++) {
            int i = B->var[t] + 1;
            struct sparseblock *s = make_sparse(B->coef[t], B->size, sgn, i, b);
            if (!s) {
                int nnz = 0; /* all-zero coefficients leave no block; anything else is ENOMEM */
                for (size_t e = 0; e < (size_t)B->size * B->size; e++) nnz += B->coef[t][e] != 0;
                if (!nnz) continue;
                goto nomem;
            }
            s->next = p->cons[i].blocks;
            p->cons[i].blocks = s;
        }
    }
    for (int i = 1; i <= p->k; i++) {
        if (!p->cons[i].blocks) {
            free(tail);
            return MLPV_FAIL(err, MLPV_EINVAL, "variable %d appears in no LMI", i - 1);
        }
        for (struct sparseblock *s = p->cons[i].blocks; s; s = s->next) {
            /* dense or sparse handling of a constraint block, as CSDP's own driver decides */
            double kk = p->k, nz = s->numentries, bs = s->blocksize;
            s->issparse = !(kk * kk * nz * nz > 0.125 * kk * bs * bs * bs && nz > 5);
            s->nextbyblock = NULL;
            if (tail[s->blocknum]) tail[s->blocknum]->nextbyblock = s;
            else p->byblocks[s->blocknum] = s;
            tail[s->blocknum] = s;
        }
    }
    free(tail);
    return MLPV_OK;
nomem:
    free(tail);
    return MLPV_FAIL(err, MLPV_ENOMEM, "CSDP problem data");
}

/* Bytes CSDP will allocate, roughly: O (k^2), 14 block matrices, fill and constraints. */
static double csdp_bytes(const mlpv_lmi *lmi)
{
    double k = lmi->nvars, sq = 0, nnz = 0;
    for (int b = 0; b < lmi->nblocks; b++) {
        double s = lmi->blk[b].size;
        sq += s * s;
        nnz += lmi->blk[b].nterms * s * (s + 1) / 2;
    }
    return 8.0 * ((k + 2) * (k + 2) + 14 * sq + 3 * nnz + 12 * k);
}

static void free_fill(struct constraintmatrix fill)
{
    struct sparseblock *s = fill.blocks;
    while (s) {
        struct sparseblock *next = s->next;
        free(s->entries), free(s->iindices), free(s->jindices), free(s);
        s = next;
    }
}

/* Everything below runs under csdp_lock. CSDP's allocators exit() on failure: the size check
 * before makes that as unlikely as any malloc failure elsewhere. */
static int run_csdp(csdp_prob *p, const mlpv_sdp_options *o, double *y, double *pobj,
                    double *dobj, int *iterations)
{
    struct paramstruc par;
    par.axtol = o->tol, par.atytol = o->tol, par.objtol = o->tol;
    par.pinftol = 1e8, par.dinftol = 1e8, par.maxiter = o->max_iter;
    par.minstepfrac = 0.90, par.maxstepfrac = 0.97, par.minstepp = 1e-8, par.minstepd = 1e-8;
    par.usexzgap = 1, par.tweakgap = 0, par.affine = 0, par.perturbobj = 1, par.fastmode = 0;
    int printlevel = 0, n = p->n, k = p->k, ret = 9;
    int nv = (n > k ? n : k) + 1, ldam = k % 2 == 0 ? k + 1 : k;
    struct blockmatrix X, Z, work1, work2, work3, bestx, bestz, cholxinv, cholzinv, Zi, dZ, dX;
    struct constraintmatrix fill = {NULL};
    double *y0 = NULL;
    csdp.initsoln(n, k, p->C, p->a, p->cons, &X, &y0, &Z);
    csdp.alloc_mat(p->C, &work1), csdp.alloc_mat(p->C, &work2), csdp.alloc_mat(p->C, &work3);
    csdp.alloc_mat_packed(p->C, &bestx), csdp.alloc_mat_packed(p->C, &bestz);
    csdp.alloc_mat_packed(p->C, &cholxinv), csdp.alloc_mat_packed(p->C, &cholzinv);
    csdp.alloc_mat(p->C, &Zi), csdp.alloc_mat(p->C, &dZ), csdp.alloc_mat(p->C, &dX);
    double *wv = malloc((size_t)nv * 9 * sizeof *wv), *kv = malloc((size_t)(k + 1) * 5 * sizeof *kv);
    double *O = malloc((size_t)ldam * ldam * sizeof *O);
    if (wv && kv && O && y0) {
        csdp.makefill(k, p->C, p->cons, &fill, work1, printlevel);
        csdp.sort_entries(k, p->C, p->cons);
        csdp_iterations = 0, csdp_y = y0;
        ret = csdp.sdp(n, k, p->C, p->a, 0.0, p->cons, p->byblocks, fill, X, y0, Z, cholxinv,
                  cholzinv, pobj, dobj, work1, work2, work3, wv, wv + nv, wv + 2 * nv,
                  wv + 3 * nv, wv + 4 * nv, wv + 5 * nv, wv + 6 * nv, wv + 7 * nv, wv + 8 * nv,
                  bestx, kv, bestz, Zi, O, kv + (k + 1), dZ, dX, kv + 2 * (k + 1),
                  kv + 3 * (k + 1), kv + 4 * (k + 1), printlevel, par);
        for (int i = 0; i < k; i++) y[i] = y0[i + 1];
        *iterations = csdp_iterations > 0 ? csdp_iterations : -1;
    } else {
        ret = -1;
    }
    free_fill(fill);
    free(wv), free(kv), free(O), free(y0);
    csdp.free_mat(X), csdp.free_mat(Z), csdp.free_mat(work1), csdp.free_mat(work2), csdp.free_mat(work3);
    csdp.free_mat_packed(bestx), csdp.free_mat_packed(bestz);
    csdp.free_mat_packed(cholxinv), csdp.free_mat_packed(cholzinv);
    csdp.free_mat(Zi), csdp.free_mat(dZ), csdp.free_mat(dX);
    return ret;
}

mlpv_status mlpv_lmi_solve(mlpv_lmi *lmi, const mlpv_sdp_options *opts, double *y,
                           mlpv_sdp_info *info, mlpv_error *err)
{
    if (!lmi || !y) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    mlpv_sdp_options o;
    mlpv_sdp_options_default(&o);
    if (opts) o = *opts;
    if (o.max_iter < 1 || !(o.tol > 0 && o.tol < 1))
        return MLPV_FAIL(err, MLPV_EINVAL, "bad SDP options (max_iter %d, tol %g)", o.max_iter,
                         o.tol);
    mlpv_sdp_info inf = {MLPV_SDP_FAILED, -1, NAN, NAN, 0, lmi->nvars, lmi->nblocks,
                         mlpv_lmi_total_size(lmi), -1};
    if (info) *info = inf;
    if (lmi->nvars < 1 || lmi->nblocks < 1)
        return MLPV_FAIL(err, MLPV_EINVAL, "empty problem (%d variables, %d blocks)",
                         lmi->nvars, lmi->nblocks);
    double bytes = csdp_bytes(lmi);
    if (lmi->nvars > MLPV_LMI_MAX_VARS || bytes > (double)MLPV_LMI_MAX_BYTES)
        return MLPV_FAIL(err, MLPV_EINVAL,
                         "SDP too large for CSDP (%d variables, about %.0f MB; limits %d and "
                         "%.0f MB)",
                         lmi->nvars, bytes / 1e6, MLPV_LMI_MAX_VARS,
                         (double)MLPV_LMI_MAX_BYTES / 1e6);
    const char *why = csdp_error();
    if (why) return MLPV_FAIL(err, MLPV_ESOLVER, "%s", why);
    csdp_prob p;
    memset(&p, 0, sizeof p);
    mlpv_status s = build(lmi, &p, err);
    if (s) {
        free_prob_data(&p);
        return s;
    }
    double t0 = mlpv__now(), pobj = NAN, dobj = NAN;
    pthread_mutex_lock(&csdp_lock);
    int iterations = -1, ret = run_csdp(&p, &o, y, &pobj, &dobj, &iterations);
    pthread_mutex_unlock(&csdp_lock);
    inf.seconds = mlpv__now() - t0;
    free_prob_data(&p);
    if (ret < 0) return MLPV_FAIL(err, MLPV_ENOMEM, "CSDP workspace");
    inf.code = ret, inf.pobj = pobj, inf.dobj = dobj, inf.iterations = iterations;
    inf.outcome = ret == 0   ? MLPV_SDP_SOLVED
                  : ret == 1 ? MLPV_SDP_UNBOUNDED
                  : ret == 2 ? MLPV_SDP_INFEASIBLE
                  : ret == 3 ? MLPV_SDP_REDUCED
                             : MLPV_SDP_FAILED;
    for (int i = 0; i < lmi->nvars; i++)
        if (!isfinite(y[i])) inf.outcome = MLPV_SDP_FAILED;
    if (info) *info = inf;
    return MLPV_OK;
}
