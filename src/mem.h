/* The library's allocator (mem_): every allocation of the library, and
 * cJSON's, libpng's and OpenEXRCore's on its behalf, goes through these,
 * and a block is released only by mem_free. */
#ifndef SL_MEM_H
#define SL_MEM_H

#include <stddef.h>

/* As malloc, calloc, realloc and free of the C library. */
void *mem_malloc(size_t n);
void *mem_calloc(size_t n, size_t size);
void *mem_realloc(void *p, size_t n);
void mem_free(void *p);
/* A copy of s, or NULL. */
char *mem_strdup(const char *s);
/* The canonical absolute path of path (realpath), or NULL with errno
 * set. */
char *mem_realpath(const char *path);

#endif
