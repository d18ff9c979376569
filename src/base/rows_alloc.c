/* Large blocks that will be written whole, on transparent huge pages (util.h). */
#define _DEFAULT_SOURCE /* madvise */
#include "util.h"

#include <stdlib.h>
#include <sys/mman.h>

#define HUGE_PAGE ((size_t)2 << 20)
/* Below this the block takes fewer 4 kB pages than half a huge page would hold. */
#define HUGE_MIN (HUGE_PAGE / 4)

void *mlpv__malloc_rows(unsigned long n)
{
#ifdef MADV_HUGEPAGE
    if (n >= HUGE_MIN) {
        /* aligned and a whole number of huge pages, so each can be one: free() takes it */
        size_t whole = ((size_t)n + HUGE_PAGE - 1) & ~(HUGE_PAGE - 1);
        void *p = NULL;
        if (posix_memalign(&p, HUGE_PAGE, whole) == 0) {
            (void)madvise(p, whole, MADV_HUGEPAGE); /* THP off or absent: 4 kB pages, as malloc */
            return p;
        }
    }
#endif
    return malloc(n ? n : 1);
}
