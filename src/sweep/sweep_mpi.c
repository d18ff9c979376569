/* A sweep across the ranks of MPI_COMM_WORLD (built with MLPV_HAVE_MPI only). Every rank
 * computes cases on its own worker threads; its calling thread alone talks MPI
 * (MPI_THREAD_FUNNELED). Rank 0 is the master: it owns the case counter, which its own
 * workers and the other ranks draw from, so the cases balance dynamically however their
 * costs differ. A rank asks for as many cases as it has idle threads, one request at a
 * time, and sends each row back as soon as it is computed; rank 0 passes every row, its
 * own and the others', to the row callback in the order they arrive, so a journal written
 * by the callback loses at most the cases in flight when a rank dies.
 *
 * Messages (tag: payload), all MPI_BYTE or MPI_LONG on one machine type:
 *   REQ  (rank r -> 0)  int: how many cases r can take
 *   WORK (0 -> r)       long[n]: the cases; n = 0: no more, r finishes
 *   ROW  (r -> 0)       one row, packed as in pack_row
 *   DONE (r -> 0)       int status + mlpv_error: r's last message
 * The rows are bytes of doubles, so rank 0 gets them bit for bit (ranks of one byte order
 * and floating point format: a homogeneous cluster). */
#include "lapack.h"
#include "sweep_impl.h"

#include "lazy_mpi.h" /* MPI loaded when a sweep runs under a launcher */
#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>


enum { TAG_REQ = 7301, TAG_WORK, TAG_ROW, TAG_DONE };

/* How long the calling thread sleeps when nothing happened: the latency it adds to a
 * request, against the cost of waking up (a few microseconds) that often. */
#define POLL_NS 250000L

typedef struct {
    long index;
    mlpv__sweep_worker w;
} slot;

/* One rank's side: its workers, their cases and their finished rows. */
typedef struct {
    const mlpv_sweep *sw;
    const mlpv_sweep_run_opts *o;
    int master;
    pthread_mutex_t mu;
    pthread_cond_t main_cv, work_cv, free_cv;
    /* rank 0: the case counter */
    long next, ncases;
    /* other ranks: the cases handed over, not yet taken (a ring of nthreads) */
    long *queue;
    int qhead, qcount, qcap;
    int no_more; /* rank 0 said there are no more */
    int stop, active, running;
    mlpv_status fail;
    mlpv_error ferr;
    int nslots;
    slot *slots;
    int *fifo, head, count;
    int *freelist, nfree;
} local;

typedef struct {
    local *l;
    mlpv__sweep_worker w;
    pthread_t tid;
    int started;
} worker;

static void set_fail(local *l, mlpv_status s, const mlpv_error *e)
{
    if (!l->fail) {
        l->fail = s;
        if (e) l->ferr = *e;
    }
    l->stop = 1;
}

/* The next case for a worker of this rank, or -1 when there is none (the lock is held;
 * a worker of another rank waits for rank 0's answer). */
static long take_case(local *l)
{
    for (;;) {
        if (l->stop) return -1;
        if (l->master) {
            while (l->next < l->ncases) {
                long k = l->next++;
                if (!l->o->skip || !l->o->skip[k]) return k;
            }
            return -1;
        }
        if (l->qcount) {
            long k = l->queue[l->qhead];
            l->qhead = (l->qhead + 1) % l->qcap, l->qcount--;
            return k;
        }
        if (l->no_more) return -1;
        pthread_cond_signal(&l->main_cv); /* an idle thread: time to ask for more */
        pthread_cond_wait(&l->work_cv, &l->mu);
    }
}

static void *work(void *arg)
{
    worker *wk = arg;
    local *l = wk->l;
    pthread_mutex_lock(&l->mu);
    for (;;) {
        long k = take_case(l);
        if (k < 0) break;
        l->running++;
        pthread_mutex_unlock(&l->mu);
        mlpv_error e;
        mlpv_error_clear(&e);
        mlpv_status s = mlpv__sweep_case_run(&wk->w, k, l->o->keep_dir, &e);
        pthread_mutex_lock(&l->mu);
        if (s) {
            l->running--;
            set_fail(l, s, &e);
            pthread_cond_broadcast(&l->work_cv);
            break;
        }
        while (!l->nfree) pthread_cond_wait(&l->free_cv, &l->mu);
        int q = l->freelist[--l->nfree];
        l->slots[q].index = k;
        mlpv__sweep_worker_copy(&l->slots[q].w, &wk->w);
        l->fifo[(l->head + l->count++) % l->nslots] = q;
        l->running--;
        pthread_cond_signal(&l->main_cv);
    }
    l->active--;
    pthread_cond_signal(&l->main_cv);
    pthread_mutex_unlock(&l->mu);
    return NULL;
}

/* ---- rows as bytes -------------------------------------------------------------------- */

enum { ROW_HEAD = 8 + 4 * 4 + 8 }; /* index, ok, nvalues, nmetrics, message length, seconds */

static size_t row_size(const mlpv_sweep *sw)
{
    return ROW_HEAD + (size_t)sw->nvalues * (MLPV_SWEEP_VALUE_SIZE + sizeof(double)) +
           (size_t)sw->nmetrics * sizeof(double) + sizeof(((mlpv__sweep_worker *)0)->message);
}

static size_t pack_row(const mlpv__sweep_worker *w, long k, unsigned char *buf)
{
    const mlpv_sweep *sw = w->sw;
    int64_t index = k;
    int32_t head[4] = {w->ok, sw->nvalues, sw->nmetrics, (int32_t)strlen(w->message)};
    unsigned char *p = buf;
    memcpy(p, &index, 8), p += 8;
    memcpy(p, head, sizeof head), p += sizeof head;
    memcpy(p, &w->seconds, 8), p += 8;
    memcpy(p, w->text, (size_t)sw->nvalues * MLPV_SWEEP_VALUE_SIZE);
    p += (size_t)sw->nvalues * MLPV_SWEEP_VALUE_SIZE;
    memcpy(p, w->num, (size_t)sw->nvalues * sizeof(double)), p += sw->nvalues * sizeof(double);
    memcpy(p, w->metrics, (size_t)sw->nmetrics * sizeof(double));
    p += sw->nmetrics * sizeof(double);
    memcpy(p, w->message, (size_t)head[3]), p += head[3];
    return (size_t)(p - buf);
}

/* A row received into w; 0 if it is not one of this sweep. */
static int unpack_row(mlpv__sweep_worker *w, const unsigned char *buf, size_t n, long *k)
{
    const mlpv_sweep *sw = w->sw;
    int64_t index;
    int32_t head[4];
    if (n < ROW_HEAD) return 0;
    const unsigned char *p = buf;
    memcpy(&index, p, 8), p += 8;
    memcpy(head, p, sizeof head), p += sizeof head;
    size_t want = ROW_HEAD + (size_t)sw->nvalues * (MLPV_SWEEP_VALUE_SIZE + sizeof(double)) +
                  (size_t)sw->nmetrics * sizeof(double);
    if (index < 0 || index >= mlpv_sweep_ncases(sw) || head[1] != sw->nvalues ||
        head[2] != sw->nmetrics || head[3] < 0 || (size_t)head[3] >= sizeof w->message ||
        n != want + (size_t)head[3])
        return 0;
    *k = (long)index;
    w->ok = head[0] != 0;
    memcpy(&w->seconds, p, 8), p += 8;
    memcpy(w->text, p, (size_t)sw->nvalues * MLPV_SWEEP_VALUE_SIZE);
    p += (size_t)sw->nvalues * MLPV_SWEEP_VALUE_SIZE;
    for (int i = 0; i < sw->nvalues; i++) w->text[i][MLPV_SWEEP_VALUE_SIZE - 1] = '\0';
    memcpy(w->num, p, (size_t)sw->nvalues * sizeof(double)), p += sw->nvalues * sizeof(double);
    memcpy(w->metrics, p, (size_t)sw->nmetrics * sizeof(double));
    p += sw->nmetrics * sizeof(double);
    memcpy(w->message, p, (size_t)head[3]);
    w->message[head[3]] = '\0';
    return 1;
}

/* ---- the calling thread ---------------------------------------------------------------- */

static void timed_wait(local *l)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    t.tv_nsec += POLL_NS;
    if (t.tv_nsec >= 1000000000L) t.tv_sec++, t.tv_nsec -= 1000000000L;
    pthread_cond_timedwait(&l->main_cv, &l->mu, &t);
}

/* One finished row of this rank, or -1 (the lock is held). */
static int pop_row(local *l)
{
    if (!l->count) return -1;
    int q = l->fifo[l->head];
    l->head = (l->head + 1) % l->nslots, l->count--;
    return q;
}

static void free_slot(local *l, int q)
{
    l->freelist[l->nfree++] = q;
    pthread_cond_signal(&l->free_cv);
}

/* Rank 0 passes a row to the callback; a request to stop stops every rank. */
static void deliver(local *l, const mlpv__sweep_worker *w, long k, int queued)
{
    if (!l->o->row) return;
    mlpv_sweep_row row;
    mlpv__sweep_worker_row(w, k, &row);
    row.queued = queued;
    if (l->o->row(l->o->row_ctx, &row)) {
        mlpv_error e;
        mlpv_error_set(&e, MLPV_EINVAL, "mlpv_sweep_run_mpi", "stopped by the row callback");
        pthread_mutex_lock(&l->mu);
        set_fail(l, MLPV_EINVAL, &e);
        pthread_mutex_unlock(&l->mu);
    }
}

/* Receive a probed message that has no place here (a row too long for any row of this
 * sweep, or a tag nobody sends) so it does not stay in the way. */
static void drop(const MPI_Status *st)
{
    int n = 0;
    MPI_Get_count(st, MPI_BYTE, &n);
    unsigned char one, *tmp = n > 0 ? malloc((size_t)n) : NULL;
    MPI_Recv(tmp ? tmp : &one, tmp ? n : 0, MPI_BYTE, st->MPI_SOURCE, st->MPI_TAG, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    free(tmp);
}

static void master_loop(local *l, int size, mlpv__sweep_worker *rw, unsigned char *buf,
                        size_t bufsize)
{
    int done = 0; /* ranks that sent DONE */
    long *give = malloc((size_t)1024 * sizeof *give);
    pthread_mutex_lock(&l->mu);
    for (;;) {
        int progress = 0, flag;
        MPI_Status st;
        pthread_mutex_unlock(&l->mu);
        while (MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st), flag) {
            progress = 1;
            int src = st.MPI_SOURCE;
            if (st.MPI_TAG == TAG_REQ) {
                int want = 0, n = 0;
                MPI_Recv(&want, 1, MPI_INT, src, TAG_REQ, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
                if (want > 1024) want = 1024;
                if (!give) want = 1;
                long one;
                long *to = give ? give : &one;
                pthread_mutex_lock(&l->mu);
                while (n < want && !l->stop && l->next < l->ncases) {
                    long k = l->next++;
                    if (!l->o->skip || !l->o->skip[k]) to[n++] = k;
                }
                pthread_mutex_unlock(&l->mu);
                MPI_Send(to, n, MPI_LONG, src, TAG_WORK, MPI_COMM_WORLD);
            } else if (st.MPI_TAG == TAG_ROW) {
                int n = 0;
                long k = -1;
                MPI_Get_count(&st, MPI_BYTE, &n);
                int good = n >= 0 && (size_t)n <= bufsize;
                if (good) MPI_Recv(buf, n, MPI_BYTE, src, TAG_ROW, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
                else drop(&st);
                if (good) good = unpack_row(rw, buf, (size_t)n, &k);
                if (!good) {
                    mlpv_error e;
                    mlpv_error_set(&e, MLPV_EINVAL, "mlpv_sweep_run_mpi",
                                   "rank %d sent a row of another sweep (%d bytes): do all "
                                   "ranks read the same scenario?",
                                   src, n);
                    pthread_mutex_lock(&l->mu);
                    set_fail(l, MLPV_EINVAL, &e);
                    pthread_mutex_unlock(&l->mu);
                    continue;
                }
                int more = 0;
                MPI_Iprobe(MPI_ANY_SOURCE, TAG_ROW, MPI_COMM_WORLD, &more, MPI_STATUS_IGNORE);
                pthread_mutex_lock(&l->mu);
                int queued = l->count + (more != 0);
                pthread_mutex_unlock(&l->mu);
                deliver(l, rw, k, queued);
            } else if (st.MPI_TAG == TAG_DONE) {
                unsigned char msg[sizeof(int) + sizeof(mlpv_error)];
                MPI_Recv(msg, (int)sizeof msg, MPI_BYTE, src, TAG_DONE, MPI_COMM_WORLD,
                         MPI_STATUS_IGNORE);
                int s;
                mlpv_error e;
                memcpy(&s, msg, sizeof s);
                memcpy(&e, msg + sizeof s, sizeof e);
                e.message[sizeof e.message - 1] = '\0', e.path[sizeof e.path - 1] = '\0';
                e.func[sizeof e.func - 1] = '\0';
                done++;
                pthread_mutex_lock(&l->mu);
                if (s) set_fail(l, (mlpv_status)s, &e);
                pthread_mutex_unlock(&l->mu);
            } else { /* nothing else is sent on this communicator during the run */
                drop(&st);
            }
        }
        pthread_mutex_lock(&l->mu);
        int q;
        while ((q = pop_row(l)) >= 0) {
            progress = 1;
            int queued = l->count;
            pthread_mutex_unlock(&l->mu);
            deliver(l, &l->slots[q].w, l->slots[q].index, queued);
            pthread_mutex_lock(&l->mu);
            free_slot(l, q);
        }
        if (l->stop) pthread_cond_broadcast(&l->work_cv);
        if (!l->active && !l->count && done == size - 1) break;
        if (!progress) timed_wait(l);
    }
    pthread_mutex_unlock(&l->mu);
    free(give);
}

static void worker_loop(local *l, unsigned char *buf)
{
    int asked = 0; /* a request is out */
    long *got = malloc((size_t)l->qcap * sizeof *got);
    if (!got) { /* no room to receive: finish at once, rank 0 hands the cases to others */
        mlpv_error e;
        mlpv_error_set(&e, MLPV_ENOMEM, "mlpv_sweep_run_mpi", "the cases of a rank");
        set_fail(l, MLPV_ENOMEM, &e);
    }
    pthread_mutex_lock(&l->mu);
    for (;;) {
        int progress = 0, q;
        while ((q = pop_row(l)) >= 0) {
            progress = 1;
            pthread_mutex_unlock(&l->mu);
            size_t n = pack_row(&l->slots[q].w, l->slots[q].index, buf);
            MPI_Send(buf, (int)n, MPI_BYTE, 0, TAG_ROW, MPI_COMM_WORLD);
            pthread_mutex_lock(&l->mu);
            free_slot(l, q);
        }
        int idle = l->active - l->running - l->qcount;
        if (!asked && !l->no_more && !l->stop && idle > 0) {
            pthread_mutex_unlock(&l->mu);
            MPI_Send(&idle, 1, MPI_INT, 0, TAG_REQ, MPI_COMM_WORLD);
            pthread_mutex_lock(&l->mu);
            asked = 1, progress = 1;
        }
        if (asked) {
            int flag, n = 0;
            MPI_Status st;
            pthread_mutex_unlock(&l->mu);
            MPI_Iprobe(0, TAG_WORK, MPI_COMM_WORLD, &flag, &st);
            if (flag) {
                MPI_Get_count(&st, MPI_LONG, &n);
                if (n < 0 || n > l->qcap) n = l->qcap; /* never more than asked for */
                MPI_Recv(got, n, MPI_LONG, 0, TAG_WORK, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            }
            pthread_mutex_lock(&l->mu);
            if (flag) {
                asked = 0, progress = 1;
                if (!n) l->no_more = 1;
                for (int i = 0; i < n && !l->stop && l->qcount < l->qcap; i++)
                    l->queue[(l->qhead + l->qcount++) % l->qcap] = got[i];
                pthread_cond_broadcast(&l->work_cv);
            }
        }
        if (l->stop) {
            l->qcount = 0; /* not run: rank 0 records nothing for them */
            pthread_cond_broadcast(&l->work_cv);
        }
        if (!asked && !l->active && !l->count) break;
        if (!progress) timed_wait(l);
    }
    mlpv_status s = l->fail;
    mlpv_error e = l->ferr;
    pthread_mutex_unlock(&l->mu);
    unsigned char msg[sizeof(int) + sizeof(mlpv_error)];
    int si = s;
    memcpy(msg, &si, sizeof si);
    memcpy(msg + sizeof si, &e, sizeof e);
    MPI_Send(msg, (int)sizeof msg, MPI_BYTE, 0, TAG_DONE, MPI_COMM_WORLD);
    free(got);
}

/* MPI_Wait without its busy loop (Open MPI polls at full speed): test, then sleep. */
static void wait_sleeping(MPI_Request *req)
{
    int flag = 0;
    struct timespec t = {0, POLL_NS};
    while (MPI_Test(req, &flag, MPI_STATUS_IGNORE), !flag) nanosleep(&t, NULL);
}

/* Every rank must call this with sweeps of the same cases: compare their shapes. */
static int same_sweep(const mlpv_sweep *sw)
{
    long mine[3] = {mlpv_sweep_ncases(sw), sw->nvalues, sw->nmetrics}, lo[3], hi[3];
    MPI_Allreduce(mine, lo, 3, MPI_LONG, MPI_MIN, MPI_COMM_WORLD);
    MPI_Allreduce(mine, hi, 3, MPI_LONG, MPI_MAX, MPI_COMM_WORLD);
    return !memcmp(lo, hi, sizeof lo);
}

mlpv_status mlpv_sweep_run_mpi(const mlpv_sweep *sw, const mlpv_sweep_run_opts *o, mlpv_error *err)
{
    mlpv_error_clear(err);
    int inited = 0, level = 0, is_main = 0;
    const char *why = mlpv__mpi_load();
    if (why) return MLPV_FAIL(err, MLPV_EINVAL, "%s", why);
    MPI_Initialized(&inited);
    if (!inited) return MLPV_FAIL(err, MLPV_EINVAL, "MPI is not initialized (MPI_Init_thread)");
    MPI_Query_thread(&level);
    MPI_Is_thread_main(&is_main);
    if (level < MPI_THREAD_FUNNELED || !is_main)
        return MLPV_FAIL(err, MLPV_EINVAL, "call from the thread that initialized MPI, with at "
                                           "least MPI_THREAD_FUNNELED");
    int rank = 0, size = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    /* the arguments must be good on every rank before any waits for another */
    int bad = !sw || !o, anybad = 0;
    MPI_Allreduce(&bad, &anybad, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    if (anybad) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL (on some rank)");
    if (!same_sweep(sw))
        return MLPV_FAIL(err, MLPV_EINVAL, "the ranks hold different sweeps (cases, values or "
                                           "metrics differ): do all read the same scenario?");
    int nt = o->threads > 0 ? o->threads : 1;
    if (nt > 1024) nt = 1024;
    mlpv__blas_single(); /* the cases are the parallelism */
    local l = {.sw = sw, .o = o, .master = rank == 0, .ncases = mlpv_sweep_ncases(sw),
               .nslots = 2 * nt, .qcap = nt};
    mlpv_status s = MLPV_OK;
    mlpv__sweep_worker rw; /* rank 0: the row just received */
    memset(&rw, 0, sizeof rw);
    size_t bufsize = row_size(sw);
    unsigned char *buf = malloc(bufsize);
    worker *wk = calloc((size_t)nt, sizeof *wk);
    l.slots = calloc((size_t)l.nslots, sizeof *l.slots);
    l.fifo = calloc((size_t)l.nslots, sizeof *l.fifo);
    l.freelist = calloc((size_t)l.nslots, sizeof *l.freelist);
    l.queue = calloc((size_t)l.qcap, sizeof *l.queue);
    if (!buf || !wk || !l.slots || !l.fifo || !l.freelist || !l.queue)
        s = MLPV_FAIL(err, MLPV_ENOMEM, "sweep of %d threads", nt);
    for (int q = 0; !s && q < l.nslots; q++, l.nfree++) {
        s = mlpv__sweep_worker_init(&l.slots[q].w, sw, err);
        l.freelist[q] = q;
    }
    for (int i = 0; !s && i < nt; i++) s = mlpv__sweep_worker_init(&wk[i].w, sw, err);
    if (!s && rank == 0) s = mlpv__sweep_worker_init(&rw, sw, err);
    /* a rank without memory takes no part, but every rank reaches the same calls */
    int mine = s != MLPV_OK, any = 0;
    MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    if (any) {
        if (!s) s = MLPV_FAIL(err, MLPV_ENOMEM, "another rank ran out of memory");
        goto done;
    }
    pthread_condattr_t ca;
    pthread_condattr_init(&ca);
    pthread_condattr_setclock(&ca, CLOCK_MONOTONIC);
    pthread_mutex_init(&l.mu, NULL);
    pthread_cond_init(&l.main_cv, &ca);
    pthread_cond_init(&l.work_cv, NULL);
    pthread_cond_init(&l.free_cv, NULL);
    pthread_condattr_destroy(&ca);
    pthread_mutex_lock(&l.mu);
    for (int i = 0; i < nt; i++) {
        wk[i].l = &l;
        if (pthread_create(&wk[i].tid, NULL, work, &wk[i]) != 0) break;
        wk[i].started = 1, l.active++;
    }
    if (!l.active) {
        mlpv_error e;
        mlpv_error_set(&e, MLPV_ESOLVER, "mlpv_sweep_run_mpi", "cannot start a worker thread");
        set_fail(&l, MLPV_ESOLVER, &e);
    }
    pthread_mutex_unlock(&l.mu);
    if (rank == 0) master_loop(&l, size, &rw, buf, bufsize);
    else worker_loop(&l, buf);
    for (int i = 0; i < nt; i++)
        if (wk[i].started) pthread_join(wk[i].tid, NULL);
    pthread_cond_destroy(&l.free_cv);
    pthread_cond_destroy(&l.work_cv);
    pthread_cond_destroy(&l.main_cv);
    pthread_mutex_destroy(&l.mu);
    /* rank 0 knows how the run went (its own and every DONE): every rank returns that */
    unsigned char res[sizeof(int) + sizeof(mlpv_error)];
    int si = l.fail;
    memcpy(res, &si, sizeof si);
    memcpy(res + sizeof si, &l.ferr, sizeof l.ferr);
    MPI_Request req;
    MPI_Ibcast(res, (int)sizeof res, MPI_BYTE, 0, MPI_COMM_WORLD, &req);
    wait_sleeping(&req); /* a rank done early does not spin for the last cases of others */
    memcpy(&si, res, sizeof si);
    s = (mlpv_status)si;
    if (s && err) memcpy(err, res + sizeof si, sizeof *err);
done:
    for (int i = 0; wk && i < nt; i++) mlpv__sweep_worker_clear(&wk[i].w);
    for (int q = 0; l.slots && q < l.nslots; q++) mlpv__sweep_worker_clear(&l.slots[q].w);
    mlpv__sweep_worker_clear(&rw);
    free(wk), free(l.slots), free(l.fifo), free(l.freelist), free(l.queue), free(buf);
    return s;
}
