/* The temporary files being written (mlpv/report.h): every .NAME.tmp.XXXXXX between its
 * creation and its rename, so that a signal handler can remove them. Slots are claimed
 * and released with atomics, never a lock: the handler may run at any point. */
#include "mlpv/report.h"
#include "afile.h"

#include <stdatomic.h>
#include <string.h>
#include <unistd.h>

#define SLOTS 64

enum { FREE = 0, CLAIMED, READY };

static struct {
    atomic_int state;
    char path[1200];
} slot[SLOTS];

int mlpv__tmp_register(const char *path)
{
    size_t n = strlen(path);
    if (n >= sizeof slot[0].path) return -1;
    for (int i = 0; i < SLOTS; i++) {
        int expect = FREE;
        if (atomic_compare_exchange_strong(&slot[i].state, &expect, CLAIMED)) {
            memcpy(slot[i].path, path, n + 1);
            atomic_store(&slot[i].state, READY);
            return i;
        }
    }
    return -1; /* more than SLOTS at once: that file is not removed on a signal */
}

void mlpv__tmp_release(int id)
{
    if (id >= 0 && id < SLOTS) atomic_store(&slot[id].state, FREE);
}

void mlpv_report_remove_temporaries(void)
{
    for (int i = 0; i < SLOTS; i++)
        if (atomic_load(&slot[i].state) == READY) unlink(slot[i].path); /* async-signal-safe */
}
