/* The thread pool of a sweep: workers take the next case, run it in their own scratch and
 * hand the row over through a ring of slots allocated once; the calling thread passes the
 * rows to the callback one at a time, so the callback needs no lock and a slow one (a
 * journal's fdatasync) does not stop the workers until the ring is full. */
#include "lapack.h"
#include "sweep_impl.h"

#include <pthread.h>
#include <stdlib.h>
#include <string.h>


typedef struct {
    long index;
    mlpv__sweep_worker w; /* the row's copy: values, metrics, message */
} slot;

typedef struct {
    const mlpv_sweep *sw;
    const mlpv_sweep_run_opts *o;
    pthread_mutex_t mu;
    pthread_cond_t full_cv, free_cv;
    long next, ncases;
    int stop, active;
    mlpv_status fail;
    mlpv_error ferr;
    int nslots;
    slot *slots;
    int *fifo, head, count; /* full slots, oldest first */
    int *freelist, nfree;
} pool;

typedef struct {
    pool *p;
    mlpv__sweep_worker w;
    pthread_t tid;
    int started;
} worker;

/* The next case to run, or -1 (the lock is held). */
static long take_case(pool *p)
{
    while (!p->stop && p->next < p->ncases) {
        long k = p->next++;
        if (!p->o->skip || !p->o->skip[k]) return k;
    }
    return -1;
}

static void *work(void *arg)
{
    worker *wk = arg;
    pool *p = wk->p;
    for (;;) {
        pthread_mutex_lock(&p->mu);
        long k = take_case(p);
        pthread_mutex_unlock(&p->mu);
        if (k < 0) break;
        mlpv_error e;
        mlpv_error_clear(&e);
        mlpv_status s = mlpv__sweep_case_run(&wk->w, k, p->o->keep_dir, &e);
        pthread_mutex_lock(&p->mu);
        if (s) {
            if (!p->fail) p->fail = s, p->ferr = e;
            p->stop = 1;
            pthread_cond_broadcast(&p->full_cv);
            pthread_mutex_unlock(&p->mu);
            break;
        }
        while (!p->nfree) pthread_cond_wait(&p->free_cv, &p->mu);
        int q = p->freelist[--p->nfree];
        p->slots[q].index = k;
        mlpv__sweep_worker_copy(&p->slots[q].w, &wk->w);
        p->fifo[(p->head + p->count++) % p->nslots] = q;
        pthread_cond_signal(&p->full_cv);
        pthread_mutex_unlock(&p->mu);
    }
    pthread_mutex_lock(&p->mu);
    p->active--;
    pthread_cond_broadcast(&p->full_cv);
    pthread_mutex_unlock(&p->mu);
    return NULL;
}

/* The calling thread: rows to the callback until every worker has finished. */
static void collect(pool *p)
{
    pthread_mutex_lock(&p->mu);
    for (;;) {
        while (!p->count && p->active) pthread_cond_wait(&p->full_cv, &p->mu);
        if (!p->count) break;
        int q = p->fifo[p->head];
        p->head = (p->head + 1) % p->nslots, p->count--;
        pthread_mutex_unlock(&p->mu);
        int halt = 0;
        if (p->o->row) {
            mlpv_sweep_row row;
            mlpv__sweep_worker_row(&p->slots[q].w, p->slots[q].index, &row);
            pthread_mutex_lock(&p->mu);
            row.queued = p->count;
            pthread_mutex_unlock(&p->mu);
            halt = p->o->row(p->o->row_ctx, &row);
        }
        pthread_mutex_lock(&p->mu);
        if (halt && !p->stop) p->stop = 1;
        if (halt && !p->fail)
            p->fail = MLPV_EINVAL,
            mlpv_error_set(&p->ferr, MLPV_EINVAL, __func__, "stopped by the row callback");
        p->freelist[p->nfree++] = q;
        pthread_cond_signal(&p->free_cv);
    }
    pthread_mutex_unlock(&p->mu);
}

mlpv_status mlpv_sweep_run(const mlpv_sweep *sw, const mlpv_sweep_run_opts *o, mlpv_error *err)
{
    mlpv_error_clear(err);
    if (!sw || !o) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    int nt = o->threads > 0 ? o->threads : 1;
    if (nt > 1024) nt = 1024;
    mlpv__blas_single(); /* the cases are the parallelism */
    /* room for the rows that finish while the callback waits on a slow disk (an fdatasync
     * can take 50 ms), so the workers rarely wait for it */
    pool p = {.sw = sw, .o = o, .ncases = mlpv_sweep_ncases(sw), .nslots = 16 * nt + 64};
    mlpv_status s = MLPV_OK;
    worker *wk = calloc((size_t)nt, sizeof *wk);
    p.slots = calloc((size_t)p.nslots, sizeof *p.slots);
    p.fifo = calloc((size_t)p.nslots, sizeof *p.fifo);
    p.freelist = calloc((size_t)p.nslots, sizeof *p.freelist);
    if (!wk || !p.slots || !p.fifo || !p.freelist) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "sweep of %d threads", nt);
        goto done;
    }
    for (int q = 0; q < p.nslots; q++, p.nfree++) {
        if ((s = mlpv__sweep_worker_init(&p.slots[q].w, sw, err))) goto done;
        p.freelist[q] = q;
    }
    for (int i = 0; i < nt; i++)
        if ((s = mlpv__sweep_worker_init(&wk[i].w, sw, err))) goto done;
    pthread_mutex_init(&p.mu, NULL);
    pthread_cond_init(&p.full_cv, NULL);
    pthread_cond_init(&p.free_cv, NULL);
    for (int i = 0; i < nt; i++) {
        wk[i].p = &p;
        pthread_mutex_lock(&p.mu);
        p.active++;
        pthread_mutex_unlock(&p.mu);
        if (pthread_create(&wk[i].tid, NULL, work, &wk[i]) != 0) {
            pthread_mutex_lock(&p.mu);
            p.active--;
            pthread_mutex_unlock(&p.mu);
            break;
        }
        wk[i].started = 1;
    }
    if (!wk[0].started) {
        s = MLPV_FAIL(err, MLPV_ESOLVER, "cannot start a worker thread");
    } else {
        collect(&p);
        for (int i = 0; i < nt; i++)
            if (wk[i].started) pthread_join(wk[i].tid, NULL);
        if (p.fail) {
            s = p.fail;
            if (err) *err = p.ferr;
        }
    }
    pthread_cond_destroy(&p.free_cv);
    pthread_cond_destroy(&p.full_cv);
    pthread_mutex_destroy(&p.mu);
done:
    for (int i = 0; wk && i < nt; i++) mlpv__sweep_worker_clear(&wk[i].w);
    for (int q = 0; p.slots && q < p.nslots; q++) mlpv__sweep_worker_clear(&p.slots[q].w);
    free(wk), free(p.slots), free(p.fifo), free(p.freelist);
    return s;
}

/* ---- checking every case before any runs ------------------------------------------ */

typedef struct {
    const mlpv_sweep *sw;
    pthread_mutex_t mu;
    long next, ncases, bad; /* bad: the lowest failing case so far (ncases: none) */
    mlpv_status bad_status;
    mlpv_error bad_err;
} check_pool;

typedef struct {
    check_pool *c;
    mlpv__sweep_worker w;
    pthread_t tid;
    int started;
} checker;

static void *check_work(void *arg)
{
    checker *ck = arg;
    check_pool *c = ck->c;
    for (;;) {
        pthread_mutex_lock(&c->mu);
        long k = c->next < c->bad ? c->next++ : -1; /* none past a known bad case */
        pthread_mutex_unlock(&c->mu);
        if (k < 0) break;
        mlpv_scenario *sc = NULL;
        mlpv_error e;
        mlpv_error_clear(&e);
        mlpv_status s = mlpv__sweep_case_parse(&ck->w, k, &sc, &e);
        mlpv_scenario_free(sc);
        if (!s) continue;
        pthread_mutex_lock(&c->mu);
        if (k < c->bad) c->bad = k, c->bad_status = s, c->bad_err = e;
        pthread_mutex_unlock(&c->mu);
    }
    return NULL;
}

mlpv_status mlpv_sweep_check(const mlpv_sweep *sw, int threads, mlpv_error *err)
{
    mlpv_error_clear(err);
    if (!sw) return MLPV_FAIL(err, MLPV_EINVAL, "sweep is NULL");
    int nt = threads > 0 ? threads : 1;
    if (nt > 1024) nt = 1024;
    check_pool c = {.sw = sw, .ncases = mlpv_sweep_ncases(sw)};
    c.bad = c.ncases;
    checker *ck = calloc((size_t)nt, sizeof *ck);
    mlpv_status s = ck ? MLPV_OK : MLPV_FAIL(err, MLPV_ENOMEM, "sweep check");
    for (int i = 0; !s && i < nt; i++) s = mlpv__sweep_worker_init(&ck[i].w, sw, err);
    if (s) goto done;
    pthread_mutex_init(&c.mu, NULL);
    for (int i = 0; i < nt; i++) {
        ck[i].c = &c;
        ck[i].started = pthread_create(&ck[i].tid, NULL, check_work, &ck[i]) == 0;
    }
    if (!ck[0].started) check_work(&ck[0]); /* no thread: check here */
    for (int i = 0; i < nt; i++)
        if (ck[i].started) pthread_join(ck[i].tid, NULL);
    pthread_mutex_destroy(&c.mu);
    if (c.bad < c.ncases) {
        s = c.bad_status;
        if (err) *err = c.bad_err;
    }
done:
    for (int i = 0; ck && i < nt; i++) mlpv__sweep_worker_clear(&ck[i].w);
    free(ck);
    return s;
}
