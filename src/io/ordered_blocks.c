/* Blocks made on several threads and used in order (ordered_blocks.h). */
#include "ordered_blocks.h"

#include <pthread.h>

typedef struct {
    const mlpv__blocks *b;
    int slots;
    pthread_mutex_t mu;
    pthread_cond_t cv; /* a block made, a slot freed, the end */
    int next;          /* the next block to make */
    int end;           /* no block from here on is made: nblocks, or one past a failed make */
    int used;          /* blocks used, in order */
    int stop;
    int made[MLPV_BLOCKS_MAX_SLOTS]; /* the block made into each slot, or -1 */
    int rc[MLPV_BLOCKS_MAX_SLOTS];   /* its make's value */
} run;

/* Lock held: take the next block, make it without the lock, record it. */
static void make_next(run *r)
{
    int blk = r->next++, s = blk % r->slots;
    pthread_mutex_unlock(&r->mu);
    int rc = r->b->make(r->b->ctx, blk, s);
    pthread_mutex_lock(&r->mu);
    r->made[s] = blk, r->rc[s] = rc;
    if (rc && blk + 1 < r->end) r->end = blk + 1; /* what follows a failure is never used */
}

static int can_make(const run *r)
{
    return r->next < r->end && r->next < r->used + r->slots; /* its slot is free */
}

static void *worker(void *arg)
{
    run *r = arg;
    pthread_mutex_lock(&r->mu);
    while (!r->stop && r->next < r->end) {
        if (can_make(r)) {
            make_next(r);
            pthread_cond_broadcast(&r->cv);
        } else {
            pthread_cond_wait(&r->cv, &r->mu);
        }
    }
    pthread_mutex_unlock(&r->mu);
    return NULL;
}

int mlpv__blocks_run(const mlpv__blocks *b, int *started)
{
    if (started) *started = 0;
    if (!b || !b->make || !b->use || b->nblocks < 0 || b->threads < 1 ||
        b->threads > MLPV_BLOCKS_MAX_THREADS || b->slots < 1 || b->slots > MLPV_BLOCKS_MAX_SLOTS)
        return -1;
    if (b->nblocks == 0) return 0;
    run r = {.b = b, .slots = b->slots, .end = b->nblocks};
    for (int s = 0; s < r.slots; s++) r.made[s] = -1;
    int nw = b->threads; /* more threads than blocks or slots would only wait */
    if (nw > b->nblocks) nw = b->nblocks;
    if (nw > r.slots) nw = r.slots;
    nw--; /* the caller is one */
    pthread_t tid[MLPV_BLOCKS_MAX_THREADS];
    int nstarted = 0;
    if (pthread_mutex_init(&r.mu, NULL) != 0) return -1; /* not on Linux with no attributes */
    if (pthread_cond_init(&r.cv, NULL) != 0) return pthread_mutex_destroy(&r.mu), -1;
    pthread_mutex_lock(&r.mu);
    for (int i = 0; i < nw; i++) /* one that cannot start: the others do its share */
        if (pthread_create(&tid[nstarted], NULL, worker, &r) == 0) nstarted++;
    int result = 0;
    while (r.used < b->nblocks) {
        int s = r.used % r.slots;
        if (r.made[s] == r.used) {
            int rc = r.rc[s];
            pthread_mutex_unlock(&r.mu);
            if (!rc) rc = b->use(b->ctx, r.used, s);
            pthread_mutex_lock(&r.mu);
            r.made[s] = -1;
            if (rc) {
                result = rc;
                break;
            }
            r.used++;
            pthread_cond_broadcast(&r.cv); /* its slot is free */
        } else if (can_make(&r)) {
            make_next(&r); /* the next to use is not ready: make one meanwhile */
        } else {
            pthread_cond_wait(&r.cv, &r.mu);
        }
    }
    r.stop = 1;
    pthread_cond_broadcast(&r.cv);
    pthread_mutex_unlock(&r.mu);
    for (int i = 0; i < nstarted; i++) pthread_join(tid[i], NULL);
    pthread_cond_destroy(&r.cv);
    pthread_mutex_destroy(&r.mu);
    if (started) *started = nstarted + 1;
    return result;
}

int mlpv__blocks_run_from(const mlpv__blocks *b, int first)
{
    if (!b || first < 0) return -1;
    if (first >= b->nblocks) return 0;
    mlpv__blocks rest = *b;
    rest.nblocks = b->nblocks - first;
    if (rest.slots > rest.nblocks) rest.slots = rest.nblocks;
    if (rest.threads > rest.slots) rest.threads = rest.slots;
    return mlpv__blocks_run(&rest, NULL);
}
