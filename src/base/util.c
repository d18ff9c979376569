/* Small helpers shared by every layer (util.h). */
#include "util.h"

#include <time.h>

double mlpv__now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int mlpv__control_bytes(const unsigned char *q)
{
    if (*q < 0x20 || *q == 0x7f) return 1;
    return q[0] == 0xc2 && q[1] >= 0x80 && q[1] <= 0x9f ? 2 : 0;
}

int mlpv__has_control(const char *name)
{
    for (const unsigned char *q = (const unsigned char *)name; *q; q++)
        if (mlpv__control_bytes(q)) return 1;
    return 0;
}

int mlpv__cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}
