/* Parametric studies (SPEC "Parametric studies"): many variants of one scenario, run in
 * one process on a pool of threads, or built with MPI (MLPV_HAVE_MPI, mlpv/config.h)
 * across the ranks of an MPI job.
 *
 * A sweep is a scenario with a sweep section (mlpv/scenario.h, mlpv_scenario_sweep).
 * Case k (from 0, grid order with the last axis fastest, then the Monte Carlo draw) is the
 * scenario with one override per axis and per varied key, applied after the caller's own
 * overrides exactly as --set applies them. Its draws depend only on the seed and k:
 * xoshiro256** (mlpv_rng) seeded by mlpv_rng_seed(splitmix64(seed) + k), the varied keys
 * drawing in their order: uniform [a, b): a + (b - a) u; normal (mean a, deviation b):
 * Box-Muller, a + b sqrt(-2 ln(1 - u1)) cos(2 pi u2), two numbers per draw; integers a..b:
 * a + floor(u (b - a + 1)). So results do not depend on the number of threads or ranks.
 *
 * Each case is computed from its own scenario, parsed afresh, in the thread that runs it:
 * the rows of a run are the same, bit for bit, for any number of threads. */
#ifndef MLPV_SWEEP_H
#define MLPV_SWEEP_H

/* The sweep layer's header: the library's lower layers must not include it (the build
 * defines MLPV_LAYER for each layer; docs/architecture.md). */
#if defined(MLPV_LAYER) && MLPV_LAYER < MLPV_LAYER_SWEEP
#error "mlpv/sweep.h belongs to a higher layer than the file that includes it"
#endif

#include "mlpv/api.h"
#include "mlpv/config.h"
#include "mlpv/scenario.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mlpv_sweep mlpv_sweep;

/* A sweep from scenario text (origin names it in messages and locates its relative files)
 * with the caller's overrides (as mlpv_scenario_parse). The scenario must have a sweep
 * section. The base scenario is checked here; the cases by mlpv_sweep_check. */
MLPV_API mlpv_status mlpv_sweep_create(const char *text, const char *origin,
                                       const char *const *sets, int nsets, mlpv_sweep **out,
                                       mlpv_error *err);
MLPV_API mlpv_status mlpv_sweep_load(const char *file, const char *const *sets, int nsets,
                                     mlpv_sweep **out, mlpv_error *err);
MLPV_API void mlpv_sweep_free(mlpv_sweep *sw);

/* The base scenario (its sweep section included). */
MLPV_API const mlpv_scenario *mlpv_sweep_scenario(const mlpv_sweep *sw);
MLPV_API long mlpv_sweep_ncases(const mlpv_sweep *sw);

/* Columns of a row: the values (one per axis, then one per varied key, named by the key)
 * and the metrics of the task (simulate: max_w@X, min_w@X, max_abs_a@X for each output
 * point X, DAF, max_dynamic_force, min_contact_force, liftoffs, max_contact_force; analyze: worst_abscissa,
 * min_damping, max_h2, max_hinf, stable_points). Names live as long as the sweep. */
MLPV_API int mlpv_sweep_nvalues(const mlpv_sweep *sw);
MLPV_API const char *mlpv_sweep_value_name(const mlpv_sweep *sw, int i);
MLPV_API int mlpv_sweep_nmetrics(const mlpv_sweep *sw);
MLPV_API const char *mlpv_sweep_metric_name(const mlpv_sweep *sw, int i);

/* Case k's values: text[i] as --set takes it (JSON: numbers exact, strings quoted), num[i]
 * the number (NAN for a value that is not one). Either array may be NULL. */
MLPV_API mlpv_status mlpv_sweep_case_values(const mlpv_sweep *sw, long k,
                                            char (*text)[MLPV_SWEEP_VALUE_SIZE], double *num,
                                            mlpv_error *err);

/* A finished case. Pointers are valid during the callback only. */
typedef struct {
    long index;
    int ok;              /* 1: computed; 0: failed (message says why, metrics are NAN) */
    const char *message; /* "" when ok */
    int nvalues;
    const char *const *value_text;
    const double *value;
    int nmetrics;
    const double *metrics; /* +INFINITY for an infinite norm */
    double seconds;        /* the case's wall time */
    int queued;            /* rows already waiting behind this one (a journal can sync
                            * once when it reaches 0) */
} mlpv_sweep_row;

/* Return 0 to go on, anything else to stop the run (the cases in flight finish first). */
typedef int (*mlpv_sweep_row_fn)(void *ctx, const mlpv_sweep_row *row);

typedef struct {
    int threads;               /* workers; <= 0: 1 */
    const unsigned char *skip; /* ncases flags, may be NULL: cases not to run (recorded) */
    mlpv_sweep_row_fn row;     /* each finished case, called from the thread that called
                                * mlpv_sweep_run, one at a time, in the order they finish */
    void *row_ctx;
    const char *keep_dir;      /* non-NULL: each case writes its result files into
                                * keep_dir/case_<k>/ (simulate.csv and .json; analyze.csv) */
} mlpv_sweep_run_opts;

/* Every case makes a good scenario (parsed and built, nothing run), on `threads` threads.
 * The first bad case (lowest index) is the error: MLPV_ESCENARIO, err->path the key, the
 * message "case K (key=value, ...): ...". */
MLPV_API mlpv_status mlpv_sweep_check(const mlpv_sweep *sw, int threads, mlpv_error *err);

/* Run every case not skipped. A case that fails is a row with ok = 0, and the run goes on.
 * Errors: MLPV_EINVAL (arguments), MLPV_ENOMEM, MLPV_ESOLVER (threads), MLPV_EIO (keep_dir),
 * and MLPV_EINVAL with "stopped" when the callback asked to stop. */
MLPV_API mlpv_status mlpv_sweep_run(const mlpv_sweep *sw, const mlpv_sweep_run_opts *o,
                                    mlpv_error *err);

#ifdef MLPV_HAVE_MPI
/* mlpv_sweep_run across the ranks of MPI_COMM_WORLD: collective, every rank calls it with
 * a sweep of the same scenario and overrides, from the thread that initialized MPI
 * (MPI_Init_thread with at least MPI_THREAD_FUNNELED: only that thread calls MPI; the
 * workers do not). Every rank runs cases on o->threads threads of its own, rank 0 as well;
 * rank 0 hands the cases out as the ranks ask for them (as many as a rank has idle
 * threads), so fast and slow cases balance. The rows of every rank come to rank 0: there
 * o->row is called for each, from the calling thread, one at a time, in the order they
 * arrive (row->queued counts rows already waiting), bit for bit the rows a local run
 * computes. o->skip and o->row are read on rank 0 only (the other ranks' may be NULL);
 * o->keep_dir is used on every rank (a folder every rank can write: on several machines, a
 * shared file system). A stop asked by the callback, or an error on any rank, stops every
 * rank once its cases in flight are done. Every rank returns the same status and error.
 * MPI errors abort the job (MPI's default handler on MPI_COMM_WORLD): a rank that dies
 * ends the run, and the rows delivered before are all the callback sees. The ranks
 * exchange rows as bytes: one byte order and floating-point format (a homogeneous
 * cluster). The library does not link MPI: it loads the MPI it was built with (dlopen of
 * its soname, e.g. libmpi.so.40) on this call, which is the caller's own, already loaded,
 * MPI; when it cannot be loaded the call fails (MLPV_EINVAL, the message names it). */
MLPV_API mlpv_status mlpv_sweep_run_mpi(const mlpv_sweep *sw, const mlpv_sweep_run_opts *o,
                                        mlpv_error *err);
#endif

#ifdef __cplusplus
}
#endif
#endif
