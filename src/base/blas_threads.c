/* One owner of threads (blas_threads.h): OpenBLAS kept on the calling thread. */
#include "blas_threads.h"

#include <pthread.h>
#include <stdlib.h>

/* OpenBLAS's own entry points, weak: with another BLAS they are NULL and nothing is done. */
extern void openblas_set_num_threads(int n) __attribute__((weak));
extern int blas_thread_shutdown_(void) __attribute__((weak));

static pthread_once_t once = PTHREAD_ONCE_INIT;

static void one_thread(void)
{
    /* the user said how many threads OpenBLAS should run: that is not behind the caller */
    if (getenv("OPENBLAS_NUM_THREADS")) return;
    if (openblas_set_num_threads) openblas_set_num_threads(1);
    /* the pool started when OpenBLAS was loaded spins (sched_yield) for ~0.1 s before it
     * sleeps: end it; a later openblas_set_num_threads(n > 1) makes OpenBLAS start a new one */
    if (blas_thread_shutdown_) blas_thread_shutdown_();
}

void mlpv__blas_one_thread(void)
{
    pthread_once(&once, one_thread);
}

/* At load time, so no pool spins beside the caller's first computation: OpenBLAS, a
 * dependency of this library, has been initialised before this runs. */
__attribute__((constructor)) static void at_load(void)
{
    mlpv__blas_one_thread();
}
