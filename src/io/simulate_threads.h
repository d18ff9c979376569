/* Private: mlpv_sim_summarize and mlpv_report_simulate_csv (mlpv/report.h) on several
 * threads, for `mlpv simulate --threads N`. The results do not depend on the number of
 * threads: the summary is bit for bit, simulate.csv byte for byte that of one thread (the
 * public functions are these with one thread). `mlpv sweep` runs its cases on its own
 * threads and keeps to the public ones. */
#ifndef MLPV_SIMULATE_THREADS_H
#define MLPV_SIMULATE_THREADS_H

#include "mlpv/report.h"

/* mlpv_sim_summarize with the per-row work (the static midspan deflection, the midspan
 * deflection off the output points, the right-hand side for the body accelerations) on
 * up to `threads` threads. */
mlpv_status mlpv__sim_summarize(const mlpv_plant *p, const mlpv_sim_result *res,
                                mlpv_sim_summary *sum, int threads, mlpv_error *err);

/* The same in steps, for rows that are still being computed (simulate_pipeline.h): open
 * (sum's arrays, the per-row job with workspaces for `threads`; reads no row), then the
 * blocks of SUMMARY rows in order, each on the calling thread once its rows exist, then
 * close with the blocks from `first` on up to `threads` threads and the maxima over every
 * row (sum complete; on failure cleared), or discard (sum cleared). The job is freed by
 * either. Blocks in any split give the same bits as mlpv__sim_summarize. */
typedef struct mlpv__sum_rows mlpv__sum_rows;
mlpv_status mlpv__summary_open(const mlpv_plant *p, const mlpv_sim_result *res,
                               mlpv_sim_summary *sum, int threads, mlpv__sum_rows **out,
                               mlpv_error *err);
int mlpv__summary_blocks(const mlpv__sum_rows *j);
int mlpv__summary_block_end(const mlpv__sum_rows *j, int block); /* one past its last row */
mlpv_status mlpv__summary_block(mlpv__sum_rows *j, int block, mlpv_error *err);
mlpv_status mlpv__summary_close(mlpv__sum_rows *j, int first, int threads, mlpv_error *err);
void mlpv__summary_discard(mlpv__sum_rows *j);

/* mlpv_report_simulate_csv with the rows formatted on up to `threads` threads, in blocks
 * of block_rows rows (0: blocks of at most MLPV_CSV_BLOCK_TEXT bytes of text), written in
 * row order by the calling thread while the next blocks are formatted: at most 2 x threads
 * blocks are held, whatever the file's size. */
#define MLPV_CSV_BLOCK_TEXT (128 * 1024) /* 64 kB to 512 kB: the same within the noise */
mlpv_status mlpv__report_simulate_csv(const char *dir, const mlpv_plant *p,
                                      const mlpv_sim_result *res, const mlpv_sim_summary *sum,
                                      int threads, int block_rows, mlpv_error *err);

/* The same in steps (simulate_pipeline.h): open (the temporary file, its header, the
 * buffers; reads no row), the blocks in order, each formatted and written on the calling
 * thread once its rows and their w_static_mid exist, then close with the blocks from
 * `first` on up to `threads` threads and the commit (a failed write: reported there), or
 * discard (the temporary file removed). The stream is freed by either. */
typedef struct mlpv__simcsv_stream mlpv__simcsv_stream;
mlpv_status mlpv__simcsv_open(const char *dir, const mlpv_plant *p, const mlpv_sim_result *res,
                           const mlpv_sim_summary *sum, int threads, int block_rows,
                           mlpv__simcsv_stream **out, mlpv_error *err);
int mlpv__simcsv_blocks(const mlpv__simcsv_stream *j);
int mlpv__simcsv_block_end(const mlpv__simcsv_stream *j, int block); /* one past its last row */
void mlpv__simcsv_block(mlpv__simcsv_stream *j, int block);
mlpv_status mlpv__simcsv_close(mlpv__simcsv_stream *j, int first, int threads, mlpv_error *err);
void mlpv__simcsv_discard(mlpv__simcsv_stream *j);

#endif
