/* libpng's allocations through the library's allocator (mem_): the
 * functions png_create_read_struct_2 and png_create_write_struct_2 take. */
#ifndef SL_MEM_PNG_H
#define SL_MEM_PNG_H

#include <png.h>
#include "mem.h"

static inline png_voidp mem_png_malloc(png_structp png, png_alloc_size_t n)
{
    (void)png;
    return mem_malloc(n);
}

static inline void mem_png_free(png_structp png, png_voidp p)
{
    (void)png;
    mem_free(p);
}

#endif
