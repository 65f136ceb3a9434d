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

/* The pieces of a pool_for handed out to its threads. */
typedef struct pool_range {
    size_t n, grain;
    pool_range_fn fn;
    void *ctx;
    pthread_mutex_t lock;   /* guards next */
    size_t next;
} pool_range;

/* Takes pieces until none is left. */
static void *range_worker(void *arg)
{
    pool_range *r = arg;
    for (;;) {
        size_t lo;
        pthread_mutex_lock(&r->lock);
        lo = r->next;
        if (lo < r->n) r->next += r->n - lo < r->grain ? r->n - lo : r->grain;
        pthread_mutex_unlock(&r->lock);
        if (lo >= r->n) return NULL;
        r->fn(r->ctx, lo, r->n - lo < r->grain ? r->n : lo + r->grain);
    }
}

void pool_for(int threads, size_t n, size_t grain, pool_range_fn fn, void *ctx)
{
    pool_range r;
    if (grain < 1) grain = 1;
    if (threads <= 1 || n <= grain || pthread_mutex_init(&r.lock, NULL) != 0) {
        fn(ctx, 0, n);
        return;
    }
    r.n = n;
    r.grain = grain;
    r.fn = fn;
    r.ctx = ctx;
    r.next = 0;
    pool_run(threads, range_worker, &r);
    pthread_mutex_destroy(&r.lock);
}
