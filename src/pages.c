/* Large pages for large buffers (pages_): see pages.h. madvise and
 * MADV_HUGEPAGE are not POSIX: asked for here alone. */
#define _DEFAULT_SOURCE
#include <stdint.h>
#include <sys/mman.h>
#include <unistd.h>
#include "pages.h"

void pages_advise_large(void *p, size_t n)
{
#ifdef MADV_HUGEPAGE
    long ps = sysconf(_SC_PAGESIZE);
    uintptr_t a = (uintptr_t)p, lo, hi;
    if (!p || n < PAGES_LARGE || ps <= 0) return;
    lo = (a + (uintptr_t)ps - 1) / (uintptr_t)ps * (uintptr_t)ps;
    hi = (a + n) / (uintptr_t)ps * (uintptr_t)ps;
    if (hi > lo) (void)madvise((void *)lo, hi - lo, MADV_HUGEPAGE);
#else
    (void)p;
    (void)n;
#endif
}
