/* The summary's per-row part and simulate.csv while the crossing is integrated
 * (simulate_pipeline.h). The hand-over: the integrating thread records rows, then under
 * the mutex raises `done`; the pipeline's thread reads rows below the `done` it saw under
 * the mutex, so its reads happen after the writes. */
#include "simulate_pipeline.h"
#include "simulate_threads.h"

#include <pthread.h>
#include <stdlib.h>
#include <string.h>

struct mlpv__pipeline {
    const mlpv_plant *p;
    char dir[1200];
    int threads;
    pthread_t tid;
    pthread_mutex_t mu;
    pthread_cond_t cv; /* rows handed over, or stop */
    /* under mu */
    mlpv_sim_result res; /* the rows' arrays (a copy of the pointers: the caller's struct
                          * is its own while it integrates) */
    int have_res, done, stop;
    /* the thread's own until it is joined */
    mlpv_sim_summary sum;
    mlpv__sum_rows *rows;
    mlpv__simcsv_stream *csv;
    int next_sum, next_csv; /* the next blocks to make */
    mlpv_status st;         /* the thread's first failure */
    mlpv_error err;
};

/* The summary's blocks whose rows are all below done, then the CSV's whose rows have their
 * summary part; one block at a time, stop checked between blocks. */
static void take_rows(mlpv__pipeline *pl, int done)
{
    int ns = mlpv__summary_blocks(pl->rows), nc = mlpv__simcsv_blocks(pl->csv);
    for (;;) {
        pthread_mutex_lock(&pl->mu);
        int stop = pl->stop;
        pthread_mutex_unlock(&pl->mu);
        if (stop) return;
        int summed = pl->next_sum ? mlpv__summary_block_end(pl->rows, pl->next_sum - 1) : 0;
        if (pl->next_csv < nc && mlpv__simcsv_block_end(pl->csv, pl->next_csv) <= summed) {
            mlpv__simcsv_block(pl->csv, pl->next_csv++);
        } else if (pl->next_sum < ns && mlpv__summary_block_end(pl->rows, pl->next_sum) <= done) {
            if ((pl->st = mlpv__summary_block(pl->rows, pl->next_sum, &pl->err))) return;
            pl->next_sum++;
        } else {
            return;
        }
    }
}

/* The summary's arrays and the temporary simulate.csv with its header, once the rows'
 * arrays exist (pl->st set on failure). */
static mlpv_status open_outputs(mlpv__pipeline *pl)
{
    if ((pl->st = mlpv__summary_open(pl->p, &pl->res, &pl->sum, pl->threads, &pl->rows, &pl->err)))
        return pl->st;
    if ((pl->st = mlpv__simcsv_open(pl->dir, pl->p, &pl->res, &pl->sum, pl->threads, 0, &pl->csv,
                                    &pl->err))) {
        mlpv__summary_discard(pl->rows);
        pl->rows = NULL;
    }
    return pl->st;
}

static void *pipeline_thread(void *arg)
{
    mlpv__pipeline *pl = arg;
    int seen = 0;
    pthread_mutex_lock(&pl->mu);
    for (;;) {
        while (!pl->stop && !(pl->have_res && pl->done > seen)) pthread_cond_wait(&pl->cv, &pl->mu);
        if (pl->stop) break;
        seen = pl->done;
        pthread_mutex_unlock(&pl->mu);
        if (!pl->rows && !pl->st) open_outputs(pl);
        if (!pl->st) take_rows(pl, seen);
        pthread_mutex_lock(&pl->mu);
        if (pl->st) break; /* reported by finish */
    }
    pthread_mutex_unlock(&pl->mu);
    return NULL;
}

mlpv_status mlpv__pipeline_start(mlpv__pipeline **out, const char *dir, const mlpv_plant *p,
                                 int threads, mlpv_error *err)
{
    *out = NULL;
    if (!dir || !p) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    if (strlen(dir) >= sizeof ((mlpv__pipeline *)0)->dir)
        return MLPV_FAIL(err, MLPV_EINVAL, "output folder name too long");
    mlpv__pipeline *pl = calloc(1, sizeof *pl);
    if (!pl) return MLPV_FAIL(err, MLPV_ENOMEM, "simulate pipeline");
    pl->p = p, pl->threads = threads;
    strcpy(pl->dir, dir);
    if (pthread_mutex_init(&pl->mu, NULL)) return free(pl), MLPV_FAIL(err, MLPV_ENOMEM, "simulate pipeline");
    if (pthread_cond_init(&pl->cv, NULL)) {
        pthread_mutex_destroy(&pl->mu), free(pl);
        return MLPV_FAIL(err, MLPV_ENOMEM, "simulate pipeline");
    }
    if (pthread_create(&pl->tid, NULL, pipeline_thread, pl)) {
        pthread_cond_destroy(&pl->cv), pthread_mutex_destroy(&pl->mu), free(pl);
        return MLPV_FAIL(err, MLPV_ENOMEM, "simulate pipeline: cannot start its thread");
    }
    *out = pl;
    return MLPV_OK;
}

void mlpv__pipeline_rows(mlpv__pipeline *pl, const mlpv_sim_result *res, int done)
{
    if (!pl) return;
    pthread_mutex_lock(&pl->mu);
    if (!pl->have_res) pl->res = *res, pl->have_res = 1;
    if (done > pl->done) pl->done = done;
    pthread_cond_signal(&pl->cv);
    pthread_mutex_unlock(&pl->mu);
}

void mlpv__pipeline_progress(mlpv__pipeline *pl, const mlpv_sim_result *res, double fraction)
{
    mlpv__pipeline_rows(pl, res, (int)(fraction * res->nt + 0.5) + 1);
}

/* Stop the thread after its block and join it; the rows and the CSV are the caller's. */
static void join(mlpv__pipeline *pl)
{
    pthread_mutex_lock(&pl->mu);
    pl->stop = 1;
    pthread_cond_signal(&pl->cv);
    pthread_mutex_unlock(&pl->mu);
    pthread_join(pl->tid, NULL);
    pthread_cond_destroy(&pl->cv);
    pthread_mutex_destroy(&pl->mu);
}

void mlpv__pipeline_abandon(mlpv__pipeline *pl)
{
    if (!pl) return;
    join(pl);
    mlpv__simcsv_discard(pl->csv);
    mlpv__summary_discard(pl->rows);
    free(pl);
}

mlpv_status mlpv__pipeline_finish(mlpv__pipeline *pl, mlpv_sim_summary *sum, mlpv_error *err)
{
    memset(sum, 0, sizeof *sum);
    if (!pl) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    join(pl);
    mlpv_status s = pl->st;
    if (s && err) *err = pl->err;
    if (!s && !pl->have_res) s = MLPV_FAIL(err, MLPV_EINVAL, "simulate pipeline: no rows handed over");
    if (!s && !pl->rows) /* the thread stopped before it saw the rows (a short run) */
        s = open_outputs(pl);
    if (s && pl->st && err) *err = pl->err;
    /* the rows the thread had not reached, on every thread: the summary's, then the CSV's */
    if (!s) s = mlpv__summary_close(pl->rows, pl->next_sum, pl->threads, err), pl->rows = NULL;
    if (!s) {
        s = mlpv__simcsv_close(pl->csv, pl->next_csv, pl->threads, err), pl->csv = NULL;
        if (s) mlpv_sim_summary_clear(&pl->sum);
        else *sum = pl->sum;
    }
    mlpv__simcsv_discard(pl->csv);
    mlpv__summary_discard(pl->rows);
    free(pl);
    return s;
}
