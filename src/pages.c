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
    uintptr_t a = (uintptr_t)p, skip, end;
    if (!p || n < PAGES_LARGE || ps <= 0) return;
    /* the whole pages inside [p, p + n), found by stepping p itself */
    skip = ((uintptr_t)ps - a % (uintptr_t)ps) % (uintptr_t)ps;
    end = (a + n) / (uintptr_t)ps * (uintptr_t)ps;
    if (end > a + skip) (void)madvise((char *)p + skip, end - (a + skip), MADV_HUGEPAGE);
#else
    (void)p;
    (void)n;
#endif
}

void *pages_align(void *p)
{
    uintptr_t a = (uintptr_t)p;
    return (char *)p + (PAGES_ALIGN - a % PAGES_ALIGN) % PAGES_ALIGN;
}
