/* Private: mlpv owns the threads of a process that uses it. The library's BLAS and LAPACK
 * calls are small (tens to a few hundred unknowns); OpenBLAS threads on them cost more than
 * they give, and beside the library's own worker threads (`threads` options) they
 * oversubscribe the cores. So when libmlpv is loaded (or, linked statically, when the
 * program uses a plant or a matrix) OpenBLAS is set to one thread and the thread pool it
 * started at load is ended, unless OPENBLAS_NUM_THREADS is set in the environment (the
 * user's own choice). With another BLAS nothing is done. docs/guide.md, "Threads". */
#ifndef MLPV_BLAS_THREADS_H
#define MLPV_BLAS_THREADS_H

/* Idempotent and thread-safe; the load-time constructor has normally done it already. The
 * calls from mlpv_mat_alloc and mlpv_plant_create also pull this file (and so its
 * constructor) out of the static library into any program that computes. */
void mlpv__blas_one_thread(void);

#endif
