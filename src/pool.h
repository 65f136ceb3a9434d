/* Running one worker function on several threads at once (pool_). */
#ifndef SL_POOL_H
#define SL_POOL_H

#include <stddef.h>
#include "lim.h"

#define POOL_MAX_THREADS LIM_THREADS_MAX

/* Runs worker(arg) on up to threads threads (1..POOL_MAX_THREADS), the
 * calling thread among them, and returns when all have returned. The
 * workers share arg and take their work from it. A thread that cannot be
 * started only makes the run slower: the caller always works. The
 * threads charge the caller's memory budget (mem_current). */
void pool_run(int threads, void *(*worker)(void *), void *arg);

/* A piece [lo, hi) of a range of independent items. */
typedef void (*pool_range_fn)(void *ctx, size_t lo, size_t hi);

/* Calls fn on pieces of [0, n) of grain items (the last one shorter)
 * that together cover it once, on up to threads threads; returns when
 * all are done. With one thread, or n at most grain, it is one call
 * fn(ctx, 0, n) on the calling thread. fn must write nothing that
 * another piece reads or writes, so that what it makes does not depend
 * on the number of threads. */
void pool_for(int threads, size_t n, size_t grain, pool_range_fn fn, void *ctx);

#endif
