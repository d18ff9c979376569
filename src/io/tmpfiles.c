/* The temporary files being written (mlpv/report.h): every .NAME.tmp.XXXXXX between its
 * creation and its rename, the staging folder of a run (stage.c) with the files renamed
 * into it, and the gnuplot children drawing into it, so that a signal handler can stop
 * the children and remove the files and the folder. Slots are claimed and released with
 * atomics, never a lock: the handler may run at any point. */
#include "mlpv/report.h"
#include "afile.h"

#include <signal.h>
#include <stdatomic.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#define SLOTS 64
#define STAGED 64 /* files renamed into the staging folder (a run writes about 20) */
#define CHILDREN 16

enum { FREE = 0, CLAIMED, READY };

typedef struct {
    atomic_int state;
    char path[1200];
} path_slot;

static path_slot slot[SLOTS];
static path_slot stage_dir, staged[STAGED];
static atomic_int child[CHILDREN]; /* pids, 0: free */

static int claim(path_slot *s, int n, const char *path)
{
    size_t len = strlen(path);
    if (len >= sizeof s[0].path) return -1;
    for (int i = 0; i < n; i++) {
        int expect = FREE;
        if (atomic_compare_exchange_strong(&s[i].state, &expect, CLAIMED)) {
            memcpy(s[i].path, path, len + 1);
            atomic_store(&s[i].state, READY);
            return i;
        }
    }
    return -1;
}

int mlpv__tmp_register(const char *path)
{
    return claim(slot, SLOTS, path); /* -1: more than SLOTS at once, not removed on a signal */
}

void mlpv__tmp_release(int id)
{
    if (id >= 0 && id < SLOTS) atomic_store(&slot[id].state, FREE);
}

int mlpv__tmp_stage_begin(const char *path)
{
    return claim(&stage_dir, 1, path) == 0 ? 0 : -1;
}

int mlpv__tmp_stage_is(const char *path)
{
    return atomic_load(&stage_dir.state) == READY && !strcmp(stage_dir.path, path);
}

void mlpv__tmp_stage_note(const char *path)
{
    if (atomic_load(&stage_dir.state) != READY) return;
    size_t n = strlen(stage_dir.path);
    if (strncmp(path, stage_dir.path, n) || path[n] != '/') return; /* not in the stage */
    for (int i = 0; i < STAGED; i++) /* once per name */
        if (atomic_load(&staged[i].state) == READY && !strcmp(staged[i].path, path)) return;
    claim(staged, STAGED, path);
}

void mlpv__tmp_stage_end(void)
{
    for (int i = 0; i < STAGED; i++) atomic_store(&staged[i].state, FREE);
    atomic_store(&stage_dir.state, FREE);
}

int mlpv__tmp_child_register(int pid)
{
    for (int i = 0; i < CHILDREN; i++) {
        int expect = 0;
        if (atomic_compare_exchange_strong(&child[i], &expect, pid)) return i;
    }
    return -1;
}

void mlpv__tmp_child_release(int id)
{
    if (id >= 0 && id < CHILDREN) atomic_store(&child[id], 0);
}

void mlpv_report_remove_temporaries(void)
{
    /* async-signal-safe calls only: kill, waitpid, unlink, rmdir */
    for (int i = 0; i < CHILDREN; i++) { /* first the children: they could create files */
        pid_t pid = atomic_load(&child[i]);
        if (pid > 0 && kill(pid, SIGKILL) == 0) waitpid(pid, NULL, 0);
    }
    for (int i = 0; i < SLOTS; i++)
        if (atomic_load(&slot[i].state) == READY) unlink(slot[i].path);
    if (atomic_load(&stage_dir.state) != READY) return;
    for (int i = 0; i < STAGED; i++)
        if (atomic_load(&staged[i].state) == READY) unlink(staged[i].path);
    rmdir(stage_dir.path);
}
