/* The texture decoders behind tex_load (tex_), and what they share with
 * texture.c: the size check and the chain they fill. */
#ifndef SL_TEXTURE_IO_H
#define SL_TEXTURE_IO_H

#include "file.h"
#include "texture.h"

/* Returns 0 when a width x height image is a texture we take, else -1
 * with err saying why (no texels, a side over LIM_TEXTURE_MAX, or more
 * memory than the budget has room for: mem_afford). The
 * decoders call it before they allocate anything for the texels. */
int tex_check_size(const char *path, long long width, long long height,
                   sl_error *err);

/* A chain for a width x height image that passed tex_check_size, every
 * level sized and zeroed: level 0 floats when code_bits is 0, else codes
 * of code_bits (8 or 16) with room for their values (level 0's value,
 * not filled); NULL when out of memory. */
tex *tex_alloc(int width, int height, int code_bits);

/* Decode the file f, read from path, into level 0 of a new chain (the
 * other levels are left to tex_load). Return 0 with *out owned by the
 * caller, or -1 with *out NULL, err filled and nothing allocated. */
int tex_png_decode(const char *path, const file_buf *f, int srgb, tex **out,
                   sl_error *err);
int tex_exr_decode(const char *path, const file_buf *f, tex **out,
                   sl_error *err);

#endif
