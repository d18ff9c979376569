/* Private: the summary's per-row part and simulate.csv made while the crossing is
 * integrated (`mlpv simulate --threads N`, N >= 2): one thread takes the rows already
 * recorded, block by block in row order (the summary's blocks, then the CSV's whose rows
 * have their w_static_mid), so that after the integration only the last rows (on N
 * threads), the maxima over the rows and the commit remain. The files are byte for byte
 * those of mlpv__sim_summarize and mlpv__report_simulate_csv after the integration
 * (simulate_threads.h), which any split into blocks gives. */
#ifndef MLPV_SIMULATE_PIPELINE_H
#define MLPV_SIMULATE_PIPELINE_H

#include "mlpv/report.h"

typedef struct mlpv__pipeline mlpv__pipeline;

/* Start its thread, which waits for rows; simulate.csv will be written into dir. */
mlpv_status mlpv__pipeline_start(mlpv__pipeline **out, const char *dir, const mlpv_plant *p,
                                 int threads, mlpv_error *err);
/* On the integrating thread: rows 0 .. done-1 of res (its arrays allocated, nt set) are
 * recorded; the thread may read them once it has the lock after this. */
void mlpv__pipeline_rows(mlpv__pipeline *pl, const mlpv_sim_result *res, int done);
/* The same from the simulator's progress callback: rows 0..i are recorded when the
 * fraction is i / nt (sim_abandon.h). */
void mlpv__pipeline_progress(mlpv__pipeline *pl, const mlpv_sim_result *res, double fraction);
/* After a successful integration with every row handed over: the rest of the rows on up
 * to `threads` threads, the summary completed into *sum and simulate.csv committed in dir.
 * Frees pl, whatever the outcome (on failure sum is cleared, no simulate.csv is left). */
mlpv_status mlpv__pipeline_finish(mlpv__pipeline *pl, mlpv_sim_summary *sum, mlpv_error *err);
/* Stop and join its thread, remove the temporary simulate.csv, free pl (NULL: nothing).
 * Safe while the rows' arrays still exist: call it before they are freed. */
void mlpv__pipeline_abandon(mlpv__pipeline *pl);

#endif
