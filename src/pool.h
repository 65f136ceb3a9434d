/* Running one worker function on several threads at once (pool_). */
#ifndef SL_POOL_H
#define SL_POOL_H

#include "lim.h"

#define POOL_MAX_THREADS LIM_THREADS_MAX

/* Runs worker(arg) on up to threads threads (1..POOL_MAX_THREADS), the
 * calling thread among them, and returns when all have returned. The
 * workers share arg and take their work from it. A thread that cannot be
 * started only makes the run slower: the caller always works. The
 * threads charge the caller's memory budget (mem_current). */
void pool_run(int threads, void *(*worker)(void *), void *arg);

#endif
