/* Blocks made on several threads and used in order (src/io/ordered_blocks.c), against
 * what one thread does, block after block:
 *   - every block is made once and used once, in block order, with what its make put in
 *     its slot, for 1..8 threads, 1..2 x threads slots and 1..300 blocks;
 *   - a slot is never held by two blocks at once (each make finds its slot free, each use
 *     frees it), so at most `slots` blocks are held: the bounded memory of simulate.csv;
 *   - the first failing make or use in block order is the value returned, no block after
 *     it is used, every block before it is;
 *   - bad arguments are refused (-1).
 * Makes take a few microseconds of work so the threads overlap; nothing asserts on time. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <stdatomic.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "io/ordered_blocks.h"

#define MAXB 300

typedef struct {
    int slots;
    long value[MLPV_BLOCKS_MAX_SLOTS]; /* what make put in the slot */
    atomic_int busy[MLPV_BLOCKS_MAX_SLOTS];
    atomic_int made[MAXB];
    int used[MAXB], nused, order_ok;
    atomic_int slot_ok; /* cleared by a make, on any thread */
    int fail_make, fail_use; /* the block whose make / use fails (-1: none) */
} job;

static long work(int block) /* a few microseconds, the block's own result */
{
    volatile unsigned long x = (unsigned long)block;
    for (int i = 0; i < 2000 + 37 * (block % 11); i++) x = x * 31 + (unsigned long)i;
    return (long)block * 1000003 + (long)(x & 1);
}

static int make(void *ctx, int block, int slot)
{
    job *j = ctx;
    if (atomic_exchange(&j->busy[slot], 1) != 0) atomic_store(&j->slot_ok, 0); /* held by another block */
    if (slot != block % j->slots) atomic_store(&j->slot_ok, 0);
    atomic_fetch_add(&j->made[block], 1);
    j->value[slot] = work(block);
    return block == j->fail_make ? 100 + block : 0;
}

static int use(void *ctx, int block, int slot)
{
    job *j = ctx;
    if (block != j->nused || j->value[slot] != work(block)) j->order_ok = 0;
    j->used[j->nused++] = block;
    atomic_store(&j->busy[slot], 0);
    return block == j->fail_use ? 200 + block : 0;
}

static void reset(job *j, int slots)
{
    memset(j, 0, sizeof *j);
    j->slots = slots, j->order_ok = 1, j->fail_make = j->fail_use = -1;
    atomic_store(&j->slot_ok, 1);
}

static int go(job *j, int nblocks, int threads, int *started)
{
    mlpv__blocks b = {.nblocks = nblocks, .threads = threads, .slots = j->slots,
                      .make = make, .use = use, .ctx = j};
    return mlpv__blocks_run(&b, started);
}

static void test_order_and_slots(void **state)
{
    (void)state;
    static job j;
    const int nbs[] = {1, 2, 7, 64, 300}, ths[] = {1, 2, 3, 8};
    for (unsigned a = 0; a < sizeof nbs / sizeof *nbs; a++)
        for (unsigned c = 0; c < sizeof ths / sizeof *ths; c++)
            for (int d = 0; d < 3; d++) {
                int n = nbs[a], t = ths[c], started = 0, slots = d == 0 ? 1 : d * t;
                reset(&j, slots);
                assert_int_equal(go(&j, n, t, &started), 0);
                assert_int_equal(j.nused, n);
                assert_true(j.order_ok);
                assert_true(atomic_load(&j.slot_ok));
                for (int k = 0; k < n; k++) assert_int_equal(atomic_load(&j.made[k]), 1);
                int want = t < n ? t : n; /* no more threads than blocks or slots */
                if (want > slots) want = slots;
                assert_int_equal(started, want);
            }
}

/* The first failure in block order wins, whatever the thread that met it. */
static void test_failures(void **state)
{
    (void)state;
    static job j;
    for (int t = 1; t <= 4; t++) {
        for (int f = 0; f < 40; f += 13) {
            reset(&j, 2 * t);
            j.fail_make = f;
            assert_int_equal(go(&j, 40, t, NULL), 100 + f);
            assert_int_equal(j.nused, f); /* 0 .. f-1, in order; not f */
            assert_true(j.order_ok && atomic_load(&j.slot_ok));
            reset(&j, 2 * t);
            j.fail_use = f;
            assert_int_equal(go(&j, 40, t, NULL), 200 + f);
            assert_int_equal(j.nused, f + 1); /* f was used, and failed */
            assert_true(j.order_ok && atomic_load(&j.slot_ok));
            reset(&j, 2 * t); /* a use failing before a later make fails */
            j.fail_use = f, j.fail_make = f + 1;
            assert_int_equal(go(&j, 40, t, NULL), 200 + f);
            reset(&j, 2 * t); /* and a make failing before a later use */
            j.fail_make = f, j.fail_use = f + 1;
            assert_int_equal(go(&j, 40, t, NULL), 100 + f);
        }
    }
}

static void test_bad_arguments(void **state)
{
    (void)state;
    static job j;
    reset(&j, 1);
    mlpv__blocks ok = {.nblocks = 3, .threads = 2, .slots = 4, .make = make, .use = use, .ctx = &j};
    mlpv__blocks b = ok;
    b.threads = 0;
    assert_int_equal(mlpv__blocks_run(&b, NULL), -1);
    b = ok, b.threads = MLPV_BLOCKS_MAX_THREADS + 1;
    assert_int_equal(mlpv__blocks_run(&b, NULL), -1);
    b = ok, b.slots = 0;
    assert_int_equal(mlpv__blocks_run(&b, NULL), -1);
    b = ok, b.slots = MLPV_BLOCKS_MAX_SLOTS + 1;
    assert_int_equal(mlpv__blocks_run(&b, NULL), -1);
    b = ok, b.make = NULL;
    assert_int_equal(mlpv__blocks_run(&b, NULL), -1);
    b = ok, b.nblocks = -1;
    assert_int_equal(mlpv__blocks_run(&b, NULL), -1);
    assert_int_equal(mlpv__blocks_run(NULL, NULL), -1);
    b = ok, b.nblocks = 0; /* nothing to do */
    int started = -1;
    assert_int_equal(mlpv__blocks_run(&b, &started), 0);
    assert_int_equal(j.nused, 0);
}

int main(void)
{
    alarm(120); /* a deadlock (a block waiting on a slot never freed) fails, not hangs */
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_order_and_slots),
        cmocka_unit_test(test_failures),
        cmocka_unit_test(test_bad_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
