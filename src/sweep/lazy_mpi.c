/* MPI loaded on first use (lazy_mpi.h says why). */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>

#include "lazy_mpi.h"

#ifndef MLPV_MPI_SONAME
#define MLPV_MPI_SONAME "libmpi.so"
#endif

mlpv__mpi_api mlpv__mpi;
static void *lib;
static char why[512];
static pthread_once_t once = PTHREAD_ONCE_INIT;

static void load(void)
{
    void *h = dlopen(MLPV_MPI_SONAME, RTLD_NOW | RTLD_GLOBAL);
    if (!h) {
        const char *e = dlerror();
        snprintf(why, sizeof why, "MPI cannot be loaded (%s, Debian package libopenmpi3): %s",
                 MLPV_MPI_SONAME, e ? e : "not found");
        return;
    }
    mlpv__mpi_api f;
#define GET(name)                                                                            \
    if (!(*(void **)&f.name = dlsym(h, "MPI_" #name))) {                                     \
        snprintf(why, sizeof why, "%s has no MPI_%s", MLPV_MPI_SONAME, #name);               \
        dlclose(h); /* nothing of it is used */                                              \
        return;                                                                              \
    }
    MLPV__MPI_FUNCTIONS(GET)
#undef GET
    mlpv__mpi = f, lib = h; /* all or nothing */
}

const char *mlpv__mpi_load(void)
{
    pthread_once(&once, load);
    return lib ? NULL : why;
}

void *mlpv__mpi_object(const char *name)
{
    /* the few handles of a sweep, each looked up once; unknown or unloaded: NULL (MPI then
     * reports an invalid handle) */
    static struct {
        const char *name;
        void *p;
    } seen[16];
    static int n;
    static pthread_mutex_t mu = PTHREAD_MUTEX_INITIALIZER;
    void *p = NULL;
    pthread_mutex_lock(&mu);
    for (int i = 0; i < n && !p; i++)
        if (!strcmp(seen[i].name, name)) p = seen[i].p;
    if (!p && lib && (p = dlsym(lib, name)) && n < 16) seen[n].name = name, seen[n++].p = p;
    pthread_mutex_unlock(&mu);
    return p;
}
