/* matio loaded on first use (matio_lazy.h says why). */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>

#include <matio.h> /* the real prototypes, for the pointers' types */

#ifndef MLPV_MATIO_SONAME
#define MLPV_MATIO_SONAME "libmatio.so"
#endif

static struct {
    __typeof__(Mat_Open) *Open;
    __typeof__(Mat_CreateVer) *CreateVer;
    __typeof__(Mat_Close) *Close;
    __typeof__(Mat_VarCreate) *VarCreate;
    __typeof__(Mat_VarFree) *VarFree;
    __typeof__(Mat_VarGetCell) *VarGetCell;
    __typeof__(Mat_VarRead) *VarRead;
    __typeof__(Mat_VarReadInfo) *VarReadInfo;
    __typeof__(Mat_VarReadNextInfo) *VarReadNextInfo;
    __typeof__(Mat_VarSetCell) *VarSetCell;
    __typeof__(Mat_VarWrite) *VarWrite;
} fn;
static char why[512];
static pthread_once_t once = PTHREAD_ONCE_INIT;

static void load(void)
{
    void *h = dlopen(MLPV_MATIO_SONAME, RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        const char *e = dlerror();
        snprintf(why, sizeof why, ".mat files need matio (%s, Debian package libmatio11): %s",
                 MLPV_MATIO_SONAME, e ? e : "cannot load it");
        return;
    }
    /* Mat_Open last: ready() reads it as "every one was found" */
#define GET(field, name)                                                    \
    if (!(*(void **)&fn.field = dlsym(h, name))) {                          \
        snprintf(why, sizeof why, "%s has no %s", MLPV_MATIO_SONAME, name); \
        dlclose(h); /* Mat_Open stays NULL: nothing of it is used */        \
        return;                                                             \
    }
    GET(Close, "Mat_Close")
    GET(VarCreate, "Mat_VarCreate")
    GET(VarFree, "Mat_VarFree")
    GET(VarGetCell, "Mat_VarGetCell")
    GET(VarRead, "Mat_VarRead")
    GET(VarReadInfo, "Mat_VarReadInfo")
    GET(VarReadNextInfo, "Mat_VarReadNextInfo")
    GET(VarSetCell, "Mat_VarSetCell")
    GET(VarWrite, "Mat_VarWrite")
    GET(CreateVer, "Mat_CreateVer")
    GET(Open, "Mat_Open")
#undef GET
}

static int ready(void)
{
    pthread_once(&once, load);
    return fn.Open != NULL;
}

const char *mlpv__matio_error(void)
{
    return ready() ? NULL : why;
}

/* Each wrapper loads matio if need be and fails as matio would when it cannot. */
mat_t *mlpv__Mat_Open(const char *matname, int mode)
{
    return ready() ? fn.Open(matname, mode) : NULL;
}

mat_t *mlpv__Mat_CreateVer(const char *matname, const char *hdr_str, enum mat_ft ver)
{
    return ready() ? fn.CreateVer(matname, hdr_str, ver) : NULL;
}

matvar_t *mlpv__Mat_VarCreate(const char *name, enum matio_classes class_type,
                              enum matio_types data_type, int rank, size_t *dims, void *data, int opt)
{
    return ready() ? fn.VarCreate(name, class_type, data_type, rank, dims, data, opt) : NULL;
}

int mlpv__Mat_Close(mat_t *mat)
{
    return ready() ? fn.Close(mat) : -1;
}

void mlpv__Mat_VarFree(matvar_t *matvar)
{
    if (matvar && ready()) fn.VarFree(matvar);
}

matvar_t *mlpv__Mat_VarGetCell(matvar_t *matvar, int index)
{
    return ready() ? fn.VarGetCell(matvar, index) : NULL;
}

matvar_t *mlpv__Mat_VarRead(mat_t *mat, const char *name)
{
    return ready() ? fn.VarRead(mat, name) : NULL;
}

matvar_t *mlpv__Mat_VarReadInfo(mat_t *mat, const char *name)
{
    return ready() ? fn.VarReadInfo(mat, name) : NULL;
}

matvar_t *mlpv__Mat_VarReadNextInfo(mat_t *mat)
{
    return ready() ? fn.VarReadNextInfo(mat) : NULL;
}

matvar_t *mlpv__Mat_VarSetCell(matvar_t *matvar, int index, matvar_t *cell)
{
    return ready() ? fn.VarSetCell(matvar, index, cell) : NULL;
}

int mlpv__Mat_VarWrite(mat_t *mat, matvar_t *matvar, enum matio_compression compress)
{
    return ready() ? fn.VarWrite(mat, matvar, compress) : -1;
}
