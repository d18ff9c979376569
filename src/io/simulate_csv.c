/* simulate.csv (mlpv/report.h): the rows formatted on several threads in blocks, each
 * into its own buffer, the buffers written in row order (simulate_threads.h). A long
 * run's file has millions of numbers (~35 ns each by mlpv__fmt_g, the bulk of a process
 * after its integration); a --large one gigabytes: never held whole. */
#include "afile.h"
#include "ordered_blocks.h"
#include "simulate_threads.h"
#include "util.h"

#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The longest text of a number as %.10g, "-1.234567891e-308", and its comma. The buffers
 * have room for MLPV_FMT_SIZE a number all the same (mlpv__fmt_g's contract). */
#define CSV_NUMBER_TEXT 18

/* A column's number in the row above, within the block: the same double has the same
 * text, copied instead of formatted again (a train's forces and positions off the span
 * repeat row after row: 45 % of the long train's numbers). */
typedef struct {
    uint64_t bits;
    size_t at, len; /* its text in the block's buffer */
} csv_prev;

struct mlpv__simcsv_stream {
    const mlpv_sim_result *res;
    const mlpv_sim_summary *sum;
    int rows; /* per block */
    int nblocks, slots, first, failed;
    int write_errno; /* the failed write's (errno is the writing thread's) */
    size_t cols;
    FILE *f;
    mlpv__afile a;
    char **buf; /* per slot: a block's text */
    size_t *len;
    csv_prev *prev; /* slots x cols */
};
typedef mlpv__simcsv_stream csv_job;

/* x's text at out + *n, then a comma: as printf's %.10g, by mlpv__fmt_g (no printf per
 * number), or copied from the row above when x is the same double (same = in the block). */
static void put_number(char *out, size_t *n, double x, csv_prev *pv, int same_block)
{
    uint64_t bits;
    memcpy(&bits, &x, sizeof bits);
    size_t at = *n, len;
    if (same_block && pv->bits == bits) {
        len = pv->len;
        memcpy(out + at, out + pv->at, len); /* earlier in the buffer: no overlap */
    } else {
        len = (size_t)mlpv__fmt_g(out + at, x, 10);
    }
    pv->bits = bits, pv->at = at, pv->len = len;
    out[at + len] = ',';
    *n = at + len + 1;
}

/* Rows [k0, k1) into out; returns the length. */
static size_t format_rows(const mlpv_sim_result *res, const mlpv_sim_summary *sum, int k0, int k1,
                          char *out, csv_prev *prev)
{
    int np = res->npoints, m = res->ncontacts, mr = sum->ncontacts;
    size_t n = 0;
    for (int k = k0; k < k1; k++) {
        size_t kp = (size_t)k * np, km = (size_t)k * m;
        csv_prev *pv = prev;
        int same = k > k0;
#define CSV_NUM(x) put_number(out, &n, (x), pv++, same)
        CSV_NUM(res->t[k]);
        for (int i = 0; i < np; i++) CSV_NUM(res->w[kp + i]);
        for (int j = 0; j < mr; j++) CSV_NUM(res->W[km + j]);
        for (int i = 0; i < np; i++) CSV_NUM(res->v[kp + i]);
        for (int i = 0; i < np; i++) CSV_NUM(res->a[kp + i]);
        for (int j = 0; j < mr; j++) CSV_NUM(res->zeta[km + j]);
        CSV_NUM(sum->w_static_mid[k]);
        for (int j = mr; j < m; j++) CSV_NUM(res->W[km + j]); /* the actuators' forces */
#undef CSV_NUM
        out[n - 1] = '\n';
    }
    return n;
}

static int make_block(void *ctx, int block, int slot)
{
    csv_job *j = ctx;
    block += j->first;
    int k0 = block * j->rows, k1 = k0 + j->rows < j->res->nt ? k0 + j->rows : j->res->nt;
    j->len[slot] = format_rows(j->res, j->sum, k0, k1, j->buf[slot], j->prev + (size_t)slot * j->cols);
    return 0;
}

/* A failed write stops the file: the commit reports it (ferror) and removes it. */
static int write_block(void *ctx, int block, int slot)
{
    csv_job *j = ctx;
    (void)block;
    if (fwrite(j->buf[slot], 1, j->len[slot], j->f) != j->len[slot])
        j->failed = 1, j->write_errno = errno;
    return j->failed;
}

static void write_header(FILE *f, const mlpv_sim_result *res, const mlpv_sim_summary *sum)
{
    int np = res->npoints, m = res->ncontacts, mr = sum->ncontacts;
    char lab[64];
    fputs("t", f);
    for (int i = 0; i < np; i++)
        mlpv__report_point_label(lab, sizeof lab, "w", res->points[i]), fprintf(f, ",%s", lab);
    for (int j = 0; j < mr; j++)
        fprintf(f, ",W%d", j + 1);
    for (int i = 0; i < np; i++)
        mlpv__report_point_label(lab, sizeof lab, "v", res->points[i]), fprintf(f, ",%s", lab);
    for (int i = 0; i < np; i++)
        mlpv__report_point_label(lab, sizeof lab, "a", res->points[i]), fprintf(f, ",%s", lab);
    for (int j = 0; j < mr; j++)
        fprintf(f, ",pos%d", j + 1);
    mlpv__report_point_label(lab, sizeof lab, "w_static", sum->mid);
    fprintf(f, ",%s", lab);
    for (int j = mr; j < m; j++)
        fprintf(f, ",actuator%d", j - mr + 1);
    fputc('\n', f);
}

static void csv_free(csv_job *j)
{
    for (int i = 0; j->buf && i < j->slots; i++) free(j->buf[i]);
    free(j->buf), free(j->len), free(j->prev);
    free(j);
}

mlpv_status mlpv__simcsv_open(const char *dir, const mlpv_plant *p, const mlpv_sim_result *res,
                           const mlpv_sim_summary *sum, int threads, int block_rows,
                           mlpv__simcsv_stream **out, mlpv_error *err)
{
    *out = NULL;
    if (!dir || !p || !res || !sum) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    if (threads < 1) threads = 1;
    if (threads > MLPV_BLOCKS_MAX_THREADS) threads = MLPV_BLOCKS_MAX_THREADS;
    /* blocks of at most MLPV_CSV_BLOCK_TEXT of text; their buffers with room for
     * MLPV_FMT_SIZE bytes a number as it is written (its NUL overwritten by the comma) */
    size_t cols = 2 + 3 * (size_t)res->npoints + 2 * (size_t)res->ncontacts;
    size_t row_max = cols * (MLPV_FMT_SIZE + 1), row_text = cols * CSV_NUMBER_TEXT;
    int nt = res->nt, rows = block_rows;
    if (rows <= 0) rows = row_text < MLPV_CSV_BLOCK_TEXT ? (int)(MLPV_CSV_BLOCK_TEXT / row_text) : 1;
    if (rows > nt) rows = nt > 0 ? nt : 1;
    int nblocks = nt > 0 ? (int)(((size_t)nt + (size_t)rows - 1) / (size_t)rows) : 0;
    int slots = threads == 1 ? 1 : 2 * threads; /* one made while one is written, a thread */
    if (slots > nblocks) slots = nblocks ? nblocks : 1;
    csv_job *j = calloc(1, sizeof *j);
    if (!j) return MLPV_FAIL(err, MLPV_ENOMEM, "simulate.csv");
    *j = (csv_job){.res = res, .sum = sum, .rows = rows, .cols = cols, .nblocks = nblocks,
                   .slots = slots};
    mlpv_status s = mlpv__afile_open(&j->a, dir, "simulate.csv", err);
    if (s) return free(j), s;
    j->f = j->a.f;
    write_header(j->f, res, sum);
    j->buf = calloc((size_t)slots, sizeof *j->buf), j->len = calloc((size_t)slots, sizeof *j->len);
    j->prev = malloc((size_t)slots * cols * sizeof *j->prev);
    int ok = j->buf && j->len && j->prev;
    for (int i = 0; ok && i < slots; i++) ok = (j->buf[i] = malloc((size_t)rows * row_max + 1)) != NULL;
    if (!ok) {
        mlpv__afile_abort(&j->a);
        csv_free(j);
        return MLPV_FAIL(err, MLPV_ENOMEM, "simulate.csv: %d buffers of %d rows", slots, rows);
    }
    *out = j;
    return MLPV_OK;
}

int mlpv__simcsv_blocks(const mlpv__simcsv_stream *j)
{
    return j->nblocks;
}

int mlpv__simcsv_block_end(const mlpv__simcsv_stream *j, int block)
{
    long k1 = (long)(block + 1) * j->rows;
    return k1 < j->res->nt ? (int)k1 : j->res->nt;
}

void mlpv__simcsv_block(mlpv__simcsv_stream *j, int block)
{
    if (j->failed) return; /* the commit reports it */
    j->first = 0;
    make_block(j, block, 0);
    write_block(j, block, 0);
}

mlpv_status mlpv__simcsv_close(mlpv__simcsv_stream *j, int first, int threads, mlpv_error *err)
{
    mlpv_status s = MLPV_OK;
    if (threads < 1) threads = 1;
    if (threads > MLPV_BLOCKS_MAX_THREADS) threads = MLPV_BLOCKS_MAX_THREADS;
    if (!j->failed) {
        j->first = first;
        mlpv__blocks b = {.nblocks = j->nblocks, .threads = threads,
                          .slots = j->slots, .make = make_block, .use = write_block, .ctx = j};
        if (mlpv__blocks_run_from(&b, first) < 0)
            s = MLPV_FAIL(err, MLPV_ENOMEM, "simulate.csv: cannot start its threads");
    }
    mlpv__afile a = j->a;
    int failed = j->failed, e = j->write_errno;
    csv_free(j);
    if (failed) errno = e; /* for the commit's message, whichever thread wrote */
    if (s) {
        mlpv__afile_abort(&a);
        return s;
    }
    return mlpv__afile_commit(&a, err); /* a failed write: the message, nothing in DIR */
}

void mlpv__simcsv_discard(mlpv__simcsv_stream *j)
{
    if (!j) return;
    mlpv__afile_abort(&j->a);
    csv_free(j);
}

mlpv_status mlpv__report_simulate_csv(const char *dir, const mlpv_plant *p,
                                      const mlpv_sim_result *res, const mlpv_sim_summary *sum,
                                      int threads, int block_rows, mlpv_error *err)
{
    mlpv__simcsv_stream *j;
    mlpv_status s = mlpv__simcsv_open(dir, p, res, sum, threads, block_rows, &j, err);
    return s ? s : mlpv__simcsv_close(j, 0, threads, err);
}

mlpv_status mlpv_report_simulate_csv(const char *dir, const mlpv_plant *p,
                                     const mlpv_sim_result *res, const mlpv_sim_summary *sum,
                                     mlpv_error *err)
{
    return mlpv__report_simulate_csv(dir, p, res, sum, 1, 0, err);
}
