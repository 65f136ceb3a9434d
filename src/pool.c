/* A few threads running one worker (pool_): see pool.h. */
#include <pthread.h>
#include "pool.h"

void pool_run(int threads, void *(*worker)(void *), void *arg)
{
    pthread_t th[POOL_MAX_THREADS];
    int k, started = 0;
    if (threads > POOL_MAX_THREADS) threads = POOL_MAX_THREADS;
    for (k = 1; k < threads; k++)
        if (pthread_create(&th[started], NULL, worker, arg) == 0) started++;
    worker(arg);
    for (k = 0; k < started; k++) pthread_join(th[k], NULL);
}
