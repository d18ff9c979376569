/* BLAS and LAPACK loaded at their first call (lapack.h), on one thread.
 *
 * Why at first use: OpenBLAS is the costliest library of a process that does not need it.
 * Linked, it took 6.4 of the 9.7 ms that loading the command's libraries costs (relocating
 * its ~14000 symbols, its constructor), and `mlpv simulate` of the paper's crossing calls no
 * BLAS or LAPACK routine at all (bench/README, "The process at the speed of its crossing").
 *
 * One owner of threads: mlpv's BLAS and LAPACK calls are small (tens to a few hundred
 * unknowns), where OpenBLAS's threads cost more than they give and, beside mlpv's own worker
 * threads (`threads` options), oversubscribe the cores. So once loaded, OpenBLAS is set to
 * one thread and the pool it started at load is ended (it would spin ~0.1 s beside the
 * program), unless OPENBLAS_NUM_THREADS is set in the environment: the user's own choice (the
 * command sets it to 1 when unset, so that OpenBLAS never starts a pool). With another BLAS
 * nothing is done. docs/guide.md, "Threads". */
#define _GNU_SOURCE
#include "lapack.h"

#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>

#ifndef MLPV_LAPACK_SONAME
#define MLPV_LAPACK_SONAME "liblapack.so.3"
#endif
#ifndef MLPV_BLAS_SONAME
#define MLPV_BLAS_SONAME "libblas.so.3"
#endif

static mlpv__lapack_table table;
static pthread_once_t once = PTHREAD_ONCE_INIT;
/* OpenBLAS's thread count, once loaded; forced: mlpv__blas_single was called */
static pthread_mutex_t threads_lock = PTHREAD_MUTEX_INITIALIZER;
static void (*set_threads)(int);
static int loaded, forced;

/* As the dynamic loader ends a program whose library is missing (status 127): every caller
 * of a routine relies on it, as it relied on a linked library before. */
static _Noreturn void cannot(const char *what, const char *why)
{
    fprintf(stderr, "mlpv: cannot load %s: %s (Debian packages liblapack3 and libopenblas0)\n",
            what, why ? why : "unknown error");
    fflush(stderr);
    _Exit(127);
}

static void one_thread(void *blas)
{
    pthread_mutex_lock(&threads_lock);
    *(void **)&set_threads = dlsym(blas, "openblas_set_num_threads");
    loaded = 1;
    if (forced || !getenv("OPENBLAS_NUM_THREADS")) {
        int (*shutdown)(void) = (int (*)(void))dlsym(blas, "blas_thread_shutdown_");
        if (set_threads) set_threads(1);
        /* a later openblas_set_num_threads(n > 1) by the caller makes OpenBLAS start a new one */
        if (shutdown) shutdown();
    }
    pthread_mutex_unlock(&threads_lock);
}

static void load(void)
{
    void *blas = dlopen(MLPV_BLAS_SONAME, RTLD_NOW | RTLD_LOCAL);
    if (!blas) cannot(MLPV_BLAS_SONAME, dlerror());
    one_thread(blas);
    void *lapack = dlopen(MLPV_LAPACK_SONAME, RTLD_NOW | RTLD_LOCAL);
    if (!lapack) cannot(MLPV_LAPACK_SONAME, dlerror());
    /* LAPACK's handle first (it sees its own BLAS too), then BLAS's */
#define MLPV__LAPACK_GET(name)                                                        \
    if (!(*(void **)&table.name = dlsym(lapack, #name "_")) &&                        \
        !(*(void **)&table.name = dlsym(blas, #name "_")))                            \
        cannot(MLPV_LAPACK_SONAME, "it has no " #name "_");
    MLPV__LAPACK_ROUTINES(MLPV__LAPACK_GET)
#undef MLPV__LAPACK_GET
}

const mlpv__lapack_table *mlpv__lapack(void)
{
    pthread_once(&once, load);
    return &table;
}

void mlpv__blas_single(void)
{
    pthread_mutex_lock(&threads_lock);
    forced = 1;
    if (loaded && set_threads) set_threads(1);
    pthread_mutex_unlock(&threads_lock);
}
