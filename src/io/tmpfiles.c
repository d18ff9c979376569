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

#define PATH_LEN 1200

/* The states apart from the paths: a scan of the states touches one page, not one per slot
 * (each page first touched costs a fault: 13 us on a VM). */
typedef struct {
    atomic_int *state;
    char (*path)[PATH_LEN];
} path_table;

static atomic_int slot_state[SLOTS], staged_state[STAGED], dir_state;
static char slot_path[SLOTS][PATH_LEN], staged_path[STAGED][PATH_LEN], dir_path[1][PATH_LEN];
static const path_table slot = {slot_state, slot_path}, staged = {staged_state, staged_path},
                        stage_dir = {&dir_state, dir_path};
static atomic_int child[CHILDREN]; /* pids, 0: free */

static int claim(const path_table *t, int n, const char *path)
{
    size_t len = strlen(path);
    if (len >= PATH_LEN) return -1;
    for (int i = 0; i < n; i++) {
        int expect = FREE;
        if (atomic_compare_exchange_strong(&t->state[i], &expect, CLAIMED)) {
            memcpy(t->path[i], path, len + 1);
            atomic_store(&t->state[i], READY);
            return i;
        }
    }
    return -1;
}

int mlpv__tmp_register(const char *path)
{
    return claim(&slot, SLOTS, path); /* -1: more than SLOTS at once, not removed on a signal */
}

void mlpv__tmp_release(int id)
{
    if (id >= 0 && id < SLOTS) atomic_store(&slot.state[id], FREE);
}

int mlpv__tmp_stage_begin(const char *path)
{
    return claim(&stage_dir, 1, path) == 0 ? 0 : -1;
}

int mlpv__tmp_stage_is(const char *path)
{
    return atomic_load(stage_dir.state) == READY && !strcmp(stage_dir.path[0], path);
}

void mlpv__tmp_stage_note(const char *path)
{
    if (atomic_load(stage_dir.state) != READY) return;
    size_t n = strlen(stage_dir.path[0]);
    if (strncmp(path, stage_dir.path[0], n) || path[n] != '/') return; /* not in the stage */
    for (int i = 0; i < STAGED; i++) /* once per name */
        if (atomic_load(&staged.state[i]) == READY && !strcmp(staged.path[i], path)) return;
    claim(&staged, STAGED, path);
}

void mlpv__tmp_stage_end(void)
{
    for (int i = 0; i < STAGED; i++) atomic_store(&staged.state[i], FREE);
    atomic_store(stage_dir.state, FREE);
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
        if (atomic_load(&slot.state[i]) == READY) unlink(slot.path[i]);
    if (atomic_load(stage_dir.state) != READY) return;
    for (int i = 0; i < STAGED; i++)
        if (atomic_load(&staged.state[i]) == READY) unlink(staged.path[i]);
    rmdir(stage_dir.path[0]);
}
