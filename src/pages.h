/* Memory pages (pages_): a hint that large buffers be backed by large
 * pages, where the system has them. */
#ifndef SL_PAGES_H
#define SL_PAGES_H

#include <stddef.h>

/* Buffers of at least this many bytes are worth the hint: a frame's
 * geometry, edge table and image at 1080p are tens of megabytes, first
 * touched page by page within the frame, and each small page is a fault. */
#define PAGES_LARGE ((size_t)4 << 20)

/* Asks that the whole pages inside the n bytes at p be backed by
 * transparent huge pages when they are first touched (Linux's
 * madvise(MADV_HUGEPAGE)); nothing on a system without them or for n
 * under PAGES_LARGE. Only a hint: contents and failure behaviour are
 * unchanged, and an error is ignored. */
void pages_advise_large(void *p, size_t n);

#endif
