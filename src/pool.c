/* A few threads running one worker (pool_): see pool.h. */
#include <pthread.h>
#include "mem.h"
#include "pool.h"

/* What each started thread runs: the caller's worker, charging the
 * caller's memory budget. */
typedef struct pool_call {
    void *(*worker)(void *);
    void *arg;
    mem_budget *budget;
} pool_call;

static void *pool_thread(void *p)
{
    const pool_call *c = p;
    mem_enter(c->budget);
    return c->worker(c->arg);
}

void pool_run(int threads, void *(*worker)(void *), void *arg)
{
    pthread_t th[POOL_MAX_THREADS];
    pool_call call;
    int k, started = 0;
    call.worker = worker;
    call.arg = arg;
    call.budget = mem_current();
    if (threads > POOL_MAX_THREADS) threads = POOL_MAX_THREADS;
    for (k = 1; k < threads; k++)
        if (pthread_create(&th[started], NULL, pool_thread, &call) == 0) started++;
    worker(arg);
    for (k = 0; k < started; k++) pthread_join(th[k], NULL);
}
