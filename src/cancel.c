/* Cancelling (sl_cancel_): a request one atomic store makes and every
 * band and task of a render reads with an atomic load. */
#include "atomic.h"
#include "scanlit.h"

/* A store and nothing else, so that a signal handler may call it. */
void sl_cancel_request(sl_cancel *c, int reason)
{
    atom_store(&c->reason, reason ? (sig_atomic_t)reason : 1);
}

int sl_cancel_reason(const sl_cancel *c)
{
    return (int)atom_load(&c->reason);
}

void sl_cancel_clear(sl_cancel *c)
{
    atom_store(&c->reason, 0);
}
