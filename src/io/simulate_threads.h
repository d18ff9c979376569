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

/* mlpv_report_simulate_csv with the rows formatted on up to `threads` threads, in blocks
 * of block_rows rows (0: blocks of at most MLPV_CSV_BLOCK_TEXT bytes of text), written in
 * row order by the calling thread while the next blocks are formatted: at most 2 x threads
 * blocks are held, whatever the file's size. */
#define MLPV_CSV_BLOCK_TEXT (128 * 1024) /* 64 kB to 512 kB: the same within the noise */
mlpv_status mlpv__report_simulate_csv(const char *dir, const mlpv_plant *p,
                                      const mlpv_sim_result *res, const mlpv_sim_summary *sum,
                                      int threads, int block_rows, mlpv_error *err);

#endif
