/* Textures (tex_): an image read once from PNG or OpenEXR into a mip chain
 * of linear RGB levels, and the filters that sample it. Sampling follows
 * the scene format's convention: uv (0,0) is the bottom-left corner of the
 * image and (1,1) the top-right; texel (i, j), j counted from the bottom
 * row, has its centre at ((i + 1/2) / W, (j + 1/2) / H). */
#ifndef SL_TEXTURE_H
#define SL_TEXTURE_H

#include <stdint.h>
#include "scanlit.h"

/* The most levels a chain has: a side of LIM_TEXTURE_MAX = 2^14 texels
 * halves 14 times down to 1 (texture.c asserts that it fits). */
#define TEX_LEVELS_MAX 15

/* One level: width * height texels of three channels, linear R, G and B,
 * rows top-down as in the file (the samplers turn j from the bottom into
 * the row). Exactly one of rgb, code8 and code16 is set: the channels as
 * floats, or (level 0 of a PNG) the file's 8- or 16-bit sample codes,
 * channel code c standing for value[c]; a quarter or half the memory of
 * floats for the same values. */
typedef struct tex_level {
    int width, height;
    float *rgb;
    uint8_t *code8;
    uint16_t *code16;
    float *value;         /* with codes: 2^8 or 2^16 linear values */
} tex_level;

/* Level 0 is the image; level k is max(1, W >> k) x max(1, H >> k), each
 * texel the exact box-filtered average of the area it covers in level
 * k - 1 (odd sides weighted by overlap), down to 1 x 1, which is level
 * levels - 1. Read-only once loaded, so any number of threads may sample
 * it at once. The levels share one block of memory. */
typedef struct tex {
    int levels;
    tex_level level[TEX_LEVELS_MAX];
    void *block;          /* the memory of every level and table */
} tex;

/* What lies beyond [0, 1]: the image tiled, or the edge texels' centres
 * held (so clamp never blends in the far edge). */
typedef enum { TEX_REPEAT, TEX_CLAMP } tex_wrap;

typedef enum {
    TEX_NEAREST,      /* tex_nearest on level 0 */
    TEX_BILINEAR,     /* tex_bilinear on level 0 */
    TEX_TRILINEAR,    /* tex_trilinear at tex_lod */
    TEX_ANISOTROPIC   /* tex_anisotropic */
} tex_filter;

/* How a material samples its texture (texture_filter, texture_wrap,
 * texture_anisotropy). max_probes is read by TEX_ANISOTROPIC only. */
typedef struct tex_sampler {
    tex_filter filter;
    tex_wrap wrap;
    int max_probes;
} tex_sampler;

/* Reads the image at path, PNG or OpenEXR as its first bytes say (the
 * extension is not looked at), and builds its mip chain. PNG: 8 or 16
 * bits, grey, grey+alpha, RGB, RGBA or palette, any interlacing; samples
 * decoded from sRGB (IEC 61966-2-1) when srgb is non-zero, else read as
 * linear (v / 255 or v / 65535); the file's own gAMA, sRGB or iCCP chunks
 * are not consulted, the scene says. OpenEXR: part 0, scanline or tiled
 * (level 0 of a mip or rip map), channels R, G, B (a missing one is 0) or,
 * without those, Y as grey; half, float or uint; always linear. Alpha is
 * ignored. A PNG's level 0 is its sample codes and their values
 * (tex_level). A side over LIM_TEXTURE_MAX is refused before anything is
 * allocated for the texels. The mip levels that halve both sides are
 * built on up to threads threads (1: the caller's alone), the same
 * texels on any number.
 * Returns 0 with *out a texture the caller owns (tex_free), or -1 with
 * *out NULL, err filled (the file, and what is wrong: the system's,
 * libpng's or OpenEXR's reason, or the size, the format, the channels)
 * and nothing left allocated. */
int tex_load(const char *path, int srgb, int threads, tex **out, sl_error *err);

/* Frees t and its levels; NULL is fine. */
void tex_free(tex *t);

/* The samplers below write the linear RGB they find into rgb and allocate
 * nothing. A level outside 0 .. levels - 1 is clamped to that range. A u
 * or v that is NaN or infinite is read as 0. */

/* Texel (i, j) of level, j counted from the bottom row; i and j must be
 * within the level. */
void tex_texel(const tex *t, int level, int i, int j, float rgb[3]);

/* The texel of level whose area holds (u * W, v * H), W x H being that
 * level's size: with TEX_REPEAT u = 1 is the first column again, with
 * TEX_CLAMP the last. */
void tex_nearest(const tex *t, int level, float u, float v, tex_wrap wrap,
                 float rgb[3]);

/* The four texel centres of level nearest (u, v), weighted by distance:
 * at a centre exactly that texel, halfway between two their mean. */
void tex_bilinear(const tex *t, int level, float u, float v, tex_wrap wrap,
                  float rgb[3]);

/* lambda <= 0 (or NaN): tex_bilinear on level 0. Otherwise levels
 * floor(lambda) and floor(lambda) + 1, both clamped to the last, sampled
 * bilinearly and blended by lambda - floor(lambda). */
void tex_trilinear(const tex *t, float lambda, float u, float v,
                   tex_wrap wrap, float rgb[3]);

/* Trilinear filtering (what the trilinear and anisotropic filters come
 * down to) and the level of detail have two paths that give the same
 * bits: portable C, and SSE2 wherever the compiler targets it (every
 * x86-64 build, with no flags), which works u and v, both levels, and
 * the footprint's two sides at once. The SSE2 path
 * performs the portable path's floating-point operations one for one, in
 * the same order and the same types (the build does not contract a * b +
 * c), so the images do not depend on the path; tests/check_texture.c
 * runs both on the same samples. */
typedef enum {
    TEX_PATH_BEST = 0,    /* the fastest path the build has */
    TEX_PATH_PORTABLE,
    TEX_PATH_SSE2
} tex_path;

/* Whether this build has path p (TEX_PATH_BEST and TEX_PATH_PORTABLE
 * always). */
int tex_has(tex_path p);

/* The level of detail of a pixel whose uv changes by (dudx, dvdx) one
 * pixel right and (dudy, dvdy) one pixel up or down: log2 of the longer
 * of the two vectors measured in level-0 texels (OpenGL 2.1 §3.8.8).
 * -inf for a footprint of no size; NaN or inf come through from such
 * derivatives, and tex_trilinear accepts them. */
float tex_lod(const tex *t, float dudx, float dvdx, float dudy, float dvdy);

/* EXT_texture_filter_anisotropic: the longer of the two derivative
 * vectors (in texels) is the footprint's major axis, the shorter its
 * minor; N = min(ceil(major / minor), max_probes) trilinear probes at the
 * level of detail log2(major / N), evenly spaced along the major axis
 * over one pixel's step and centred on (u, v), are averaged. So the level
 * follows the minor axis while N is not clamped. N = 1 (max_probes <= 1,
 * or a round footprint) is exactly tex_trilinear at tex_lod. */
void tex_anisotropic(const tex *t, float dudx, float dvdx, float dudy,
                     float dvdy, int max_probes, float u, float v,
                     tex_wrap wrap, float rgb[3]);

/* The shader's one call: the filter, wrap and probes of s at (u, v) with
 * the pixel's derivatives (nearest and bilinear do not need them).
 * Returns their tex_lod, which the lod view and the probe show. */
float tex_sample(const tex *t, const tex_sampler *s, float u, float v,
                 float dudx, float dvdx, float dudy, float dvdy,
                 float rgb[3]);

/* tex_sample by path p, which must be one tex_has accepts (else the
 * portable one is taken). */
float tex_sample_by(const tex *t, tex_path p, const tex_sampler *s, float u, float v,
                    float dudx, float dvdx, float dudy, float dvdy, float rgb[3]);

#endif
