/* Private: work cut into blocks, made on several threads and used in block order, in
 * bounded memory (the rows of simulate.csv formatted on threads and written in order; the
 * summary's per-row quantities, merged in order so the result is that of one thread).
 *
 * Block b is made into slot b % slots (the caller's buffer, workspace, partial result):
 * make(ctx, b, slot) on any of the threads, then use(ctx, b, slot) on the calling thread,
 * blocks 0, 1, 2, ... in order. Block b is made only once block b - slots has been used,
 * so at most `slots` blocks are held at a time, and a slot is never in two threads at
 * once: per-slot workspaces need no lock. The caller's thread makes blocks too while the
 * next one to use is not ready. With threads 1 every block is made and used in turn on the
 * calling thread (no thread is started). */
#ifndef MLPV_ORDERED_BLOCKS_H
#define MLPV_ORDERED_BLOCKS_H

#define MLPV_BLOCKS_MAX_THREADS 256 /* as --threads */
#define MLPV_BLOCKS_MAX_SLOTS 512

typedef struct {
    int nblocks;
    int threads; /* threads that make blocks at most, the caller's included (1..MAX_THREADS) */
    int slots;   /* blocks held at most (threads..MAX_SLOTS; 2 x threads keeps all busy) */
    int (*make)(void *ctx, int block, int slot); /* nonzero: failed, no later block is used */
    int (*use)(void *ctx, int block, int slot);  /* nonzero: stop, no later block is used */
    void *ctx;
} mlpv__blocks;

/* Make and use every block. Returns 0 when all were used, else the nonzero value of the
 * first block, in block order, whose make or use returned one (blocks before it were all
 * used; later ones may have been made, none is used), or -1 for bad arguments (or a mutex that cannot be made). Threads
 * that cannot be started: the work is done by those that were (the same blocks, the same
 * order of use). *started (may be NULL): the threads that made blocks, the caller's
 * included. */
int mlpv__blocks_run(const mlpv__blocks *b, int *started);

/* The blocks first..nblocks-1 of a job of nblocks (b's nblocks), the rest of it after some
 * were made and used one by one: make and use see them numbered from 0 (the caller adds
 * first), on at most b's threads and slots, both capped by the blocks left. Returns as
 * mlpv__blocks_run (0 when none is left). */
int mlpv__blocks_run_from(const mlpv__blocks *b, int first);

#endif
