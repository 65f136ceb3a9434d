/* Atomic loads and stores of one sig_atomic_t (atom_): lock-free, so that
 * a signal handler may store and another thread may load. GCC and Clang
 * have builtins for it; elsewhere a volatile access is what C99 offers,
 * right for a signal handler and the best that can be done between
 * threads. */
#ifndef SL_ATOMIC_H
#define SL_ATOMIC_H

#include <signal.h>

#if defined(__GNUC__) || defined(__clang__)
static inline sig_atomic_t atom_load(const volatile sig_atomic_t *p)
{
    return __atomic_load_n(p, __ATOMIC_ACQUIRE);
}

static inline void atom_store(volatile sig_atomic_t *p, sig_atomic_t v)
{
    __atomic_store_n(p, v, __ATOMIC_RELEASE);
}
#else
static inline sig_atomic_t atom_load(const volatile sig_atomic_t *p)
{
    return *p;
}

static inline void atom_store(volatile sig_atomic_t *p, sig_atomic_t v)
{
    *p = v;
}
#endif

#endif
