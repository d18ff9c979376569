/* Small helpers shared by every layer, private to the library: a monotonic clock for the
 * seconds reported with results, the qsort comparator of doubles, exact number text. */
#ifndef MLPV_UTIL_H
#define MLPV_UTIL_H

/* Seconds on CLOCK_MONOTONIC (an arbitrary origin: only differences mean something). */
double mlpv__now(void);

/* qsort comparator of doubles, ascending: -1, 0 or 1. A NaN compares equal to everything
 * (not an ordering), so the callers sort finite values only. */
int mlpv__cmp_double(const void *a, const void *b);

/* Number text (number_text.c), without printf for almost every number. */
#define MLPV_FMT_SIZE 32 /* enough for any of them, with the terminating NUL */

/* x in the shortest of %.15g, %.16g, %.17g that reads back as x (so a number written and
 * read again is the same double); "inf", "-inf", "nan" for the others. Returns buf. */
char *mlpv__fmt_double(char *buf, unsigned long size, double x);

/* printf's "%.Pg" of x (P in 1..17), byte for byte, into buf (MLPV_FMT_SIZE bytes);
 * returns its length. */
int mlpv__fmt_g(char *buf, double x, int P);

/* Bytes of the control character at q: 1 for C0 and DEL, 2 for C1 (U+0080..U+009F in
 * UTF-8), 0 for anything else. Names from files show on terminals and in titles. */
int mlpv__control_bytes(const unsigned char *q);

/* 1 if name holds a control character (mlpv__control_bytes), else 0. */
int mlpv__has_control(const char *name);

/* malloc(n) for a block of output rows, written whole: one of 512 kB or more is put on
 * transparent huge pages where the kernel offers them (one fault per 2 MB instead of one
 * per 4 kB: 6 MB of rows 16 ms -> 0.4 ms on a VM where a fault costs 13 us). free() frees
 * it (rows_alloc.c). */
void *mlpv__malloc_rows(unsigned long n);

#endif
