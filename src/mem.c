/* The library's allocator (mem_): see mem.h. */
#define _XOPEN_SOURCE 700 /* realpath */
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include "mem.h"

void *mem_malloc(size_t n)
{
    return malloc(n);
}

void *mem_calloc(size_t n, size_t size)
{
    return calloc(n, size);
}

void *mem_realloc(void *p, size_t n)
{
    return realloc(p, n);
}

void mem_free(void *p)
{
    free(p);
}

char *mem_strdup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = mem_malloc(n);
    if (d) memcpy(d, s, n);
    return d;
}

/* realpath's own buffer is the C library's: the path is copied into one
 * of ours. */
char *mem_realpath(const char *path)
{
    char *r = realpath(path, NULL), *d;
    if (!r) return NULL;
    d = mem_strdup(r);
    free(r);
    if (!d) errno = ENOMEM;
    return d;
}
