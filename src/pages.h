/* Memory pages (pages_): a hint that large buffers be backed by large
 * pages, where the system has them. */
#ifndef SL_PAGES_H
#define SL_PAGES_H

#include <stddef.h>

/* Buffers of at least this many bytes are worth the hint: a frame's
 * geometry, edge table and image at 1080p are tens of megabytes, first
 * touched page by page within the frame, and each small page is a fault.
 * One large page (2 MiB on x86-64) is the least that can gain; a buffer
 * of a few of them may end with one only partly used, the price in
 * resident memory for a fault per 2 MiB instead of per 4 KiB. */
#define PAGES_LARGE ((size_t)2 << 20)

/* A buffer that is filled whole and worth every fault saved (a texture's
 * levels) is allocated this much larger and starts at the first multiple
 * of it inside (pages_align): then none of it falls in a partial large
 * page at its head, which small pages back. The unused head is never
 * touched, so it takes no memory. */
#define PAGES_ALIGN PAGES_LARGE

/* Asks that the whole pages inside the n bytes at p be backed by
 * transparent huge pages when they are first touched (Linux's
 * madvise(MADV_HUGEPAGE)); nothing on a system without them or for n
 * under PAGES_LARGE. Only a hint: contents and failure behaviour are
 * unchanged, and an error is ignored. */
void pages_advise_large(void *p, size_t n);

/* The first multiple of PAGES_ALIGN at p or after it. */
void *pages_align(void *p);

#endif
