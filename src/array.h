/* Growable arrays (arr_): the one growth policy the pipeline's buffers, the
 * mesh readers and the diagnostic list share. */
#ifndef SL_ARRAY_H
#define SL_ARRAY_H

#include <stdint.h>
#include <stdlib.h>
#include "mem.h"
#include "pages.h"

/* Returns p with room for need items of size bytes: p itself when *cap is
 * enough, else p reallocated to twice *cap or to need, whichever is more
 * (at least 16 items), with *cap updated. Doubling keeps appending one
 * item at a time linear; taking need when it is more gives an array
 * reserved for a known count exactly that, rather than up to twice it.
 * An array not allocated yet (p NULL) is allocated even for need 0, so
 * that NULL always means failure: out of memory or a size that would
 * overflow, p and *cap then being untouched (p is still owned by the
 * caller). A large array is hinted to large pages (pages.h). */
static inline void *arr_grow(void *p, size_t *cap, size_t need, size_t size)
{
    size_t n = *cap <= SIZE_MAX / 2 ? 2 * *cap : need;
    void *q;
    if (p && need <= *cap) return p;
    if (n < need) n = need;
    if (n < 16) n = 16;
    if (n > SIZE_MAX / size) return NULL;
    q = mem_realloc(p, n * size);
    if (q) {
        *cap = n;
        pages_advise_large(q, n * size);
    }
    return q;
}

/* Grows the array p (capacity cap, both lvalues) to hold n items through
 * arr_grow, tmp being a void * to hold the result. Evaluates to 0, or to
 * -1 when out of memory, p and cap then unchanged. */
#define ARR_RESERVE(p, cap, n, tmp) \
    (((tmp) = arr_grow((p), &(cap), (n), sizeof *(p))) ? ((p) = (tmp), 0) : -1)

#endif
