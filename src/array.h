/* Growable arrays (arr_): the one growth policy the pipeline's per-frame
 * and per-band buffers share. */
#ifndef SL_ARRAY_H
#define SL_ARRAY_H

#include <stdint.h>
#include <stdlib.h>

/* Returns p with room for need items of size bytes: p itself when *cap is
 * enough, else p reallocated to the next doubling of *cap (at least 16)
 * with *cap updated. NULL when out of memory or the size would overflow,
 * p and *cap then being untouched (p is still owned by the caller). */
static inline void *arr_grow(void *p, size_t *cap, size_t need, size_t size)
{
    size_t n = *cap ? *cap : 16;
    void *q;
    if (need <= *cap) return p;
    while (n < need) {
        if (n > SIZE_MAX / 2) return NULL;
        n *= 2;
    }
    if (n > SIZE_MAX / size) return NULL;
    q = realloc(p, n * size);
    if (q) *cap = n;
    return q;
}

#endif
