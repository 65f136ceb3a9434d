/* Textures: the mip chain, its box filter, the samplers (trilinear and
 * the level of detail also on SSE2: tex_path), and tex_load's choice of
 * decoder (texture_png.c, texture_exr.c). Coordinates are worked in
 * double so that hand-worked values come out exact and a huge u cannot
 * reach an integer conversion. */
#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include "error.h"
#include "lim.h"
#include "mem.h"
#include "hot.h"
#include "pages.h"
#include "pool.h"
#include "texture_io.h"
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

/* A side of LIM_TEXTURE_MAX texels has at most TEX_LEVELS_MAX levels. */
LIM_ASSERT(levels_fit, LIM_TEXTURE_MAX < (1L << TEX_LEVELS_MAX));

/* ---- the chain ---- */

int tex_check_size(const char *path, long long width, long long height,
                   sl_error *err)
{
    if (width <= 0 || height <= 0)
        return err_set(err, path, 0, 0, "", "texture has no texels (%lld x %lld)",
                       width, height);
    if (width > LIM_TEXTURE_MAX || height > LIM_TEXTURE_MAX)
        return err_set(err, path, 0, 0, "",
                       "texture is %lld x %lld texels; the limit is %d per side",
                       width, height, LIM_TEXTURE_MAX);
    /* at most: the chain, 4/3 of level 0 in RGB floats (a PNG's level 0
     * is its codes, less), and a decoder's rows, 16-bit RGBA; a large
     * chain's alignment (tex_alloc) is charged when it is made */
    return mem_afford((double)width * (double)height * (4.0 / 3 * 3 * sizeof(float) + 8), err,
                      path, "the texture of %lld x %lld texels with its mip levels", width,
                      height);
}

/* Level sizes halve, rounding down, to 1 x 1: one level more than there
 * are halvings of the longer side. At the limit the chain holds 4/3 of
 * level 0, far from overflowing size_t. The one block is hinted to large
 * pages, and the levels start at a large page's start (pages_align), its
 * first touch being most of a texture's load. */
tex *tex_alloc(int width, int height, int code_bits)
{
    tex *t = mem_calloc(1, sizeof *t);
    size_t floats = 0, n0 = (size_t)width * (size_t)height * 3, values, bytes, pad;
    float *f;
    int k, first = code_bits ? 1 : 0;
    if (!t) return NULL;
    for (t->levels = 1; width >> t->levels || height >> t->levels; t->levels++)
        continue;
    for (k = 0; k < t->levels; k++) {
        t->level[k].width = width >> k > 1 ? width >> k : 1;
        t->level[k].height = height >> k > 1 ? height >> k : 1;
        if (k >= first) floats += (size_t)t->level[k].width * (size_t)t->level[k].height * 3;
    }
    /* the float levels, the codes' values, then level 0's codes (at a
     * multiple of a float, so aligned for any code), then a float of
     * padding, so that four floats read from any texel's first lie in
     * the block (texel4_as) */
    values = code_bits ? (size_t)1 << code_bits : 0;
    bytes = (floats + values) * sizeof(float) + n0 * (size_t)(code_bits / 8) + sizeof(float);
    pad = bytes >= PAGES_LARGE ? PAGES_ALIGN : 0;
    if (!(t->block = mem_calloc(1, bytes + pad))) {
        mem_free(t);
        return NULL;
    }
    pages_advise_large(t->block, bytes + pad);
    f = pad ? pages_align(t->block) : t->block;
    for (k = first; k < t->levels; k++) {
        t->level[k].rgb = f;
        f += (size_t)t->level[k].width * (size_t)t->level[k].height * 3;
    }
    if (code_bits) t->level[0].value = f;
    if (code_bits == 8) t->level[0].code8 = (uint8_t *)(f + values);
    if (code_bits == 16) t->level[0].code16 = (uint16_t *)(void *)(f + values);
    return t;
}

void tex_free(tex *t)
{
    if (!t) return;
    mem_free(t->block);
    mem_free(t);
}

/* The three forms a level's texels take (tex_level). */
enum { FORM_RGB, FORM_CODE8, FORM_CODE16 };

/* Channel value at of level l, held in form (a constant where this is
 * inlined, so that the choice is made once per row, not per texel). */
static HOT_INLINE float texel_as(const tex_level *l, size_t at, int form)
{
    return form == FORM_RGB     ? l->rgb[at]
           : form == FORM_CODE8 ? l->value[l->code8[at]]
                                : l->value[l->code16[at]];
}

/* The form level l holds. */
static inline int form_of(const tex_level *l)
{
    return l->rgb ? FORM_RGB : l->code8 ? FORM_CODE8 : FORM_CODE16;
}

/* Texel at of level l (its first channel's index: 3 * (row * width +
 * column)) into rgb, l's texels being in form. */
static HOT_INLINE void texel_as3(const tex_level *l, size_t at, int form, float rgb[3])
{
    rgb[0] = texel_as(l, at, form);
    rgb[1] = texel_as(l, at + 1, form);
    rgb[2] = texel_as(l, at + 2, form);
}

/* texel_as3 in whichever form l holds. */
static inline void texel_at(const tex_level *l, size_t at, float rgb[3])
{
    texel_as3(l, at, form_of(l), rgb);
}

/* The source texels that dest texel i of n covers along a side of w, and
 * their weights. Scaled by n, dest i spans [i w, (i + 1) w) and source s
 * spans [s n, (s + 1) n), so the overlaps are exact integers and weight
 * overlap / w. As w is 2n, 2n + 1 or (w = n = 1) 1, a span is at most
 * 2 + 1/n long and starts a multiple of 1/n into a texel, so it ends
 * within the third texel it touches. Returns the count. */
static int box_taps(int i, int w, int n, int *first, double weight[3])
{
    long lo = (long)i * w, hi = lo + w;
    int s = (int)(lo / n), count = 0;
    *first = s;
    for (; (long)s * n < hi; s++) {
        long a = (long)s * n > lo ? (long)s * n : lo;
        long b = (long)(s + 1) * n < hi ? (long)(s + 1) * n : hi;
        weight[count++] = (double)(b - a) / w;
    }
    return count;
}

/* Fills dst from src, one level down, texel by texel. */
static void box_level(const tex_level *src, const tex_level *dst)
{
    int x, y, tx, ty, c, x0, y0, nx, ny;
    double wx[3], wy[3];
    for (y = 0; y < dst->height; y++) {
        ny = box_taps(y, src->height, dst->height, &y0, wy);
        for (x = 0; x < dst->width; x++) {
            double sum[3] = {0, 0, 0};
            float *out = dst->rgb + 3 * ((size_t)y * (size_t)dst->width + (size_t)x);
            nx = box_taps(x, src->width, dst->width, &x0, wx);
            for (ty = 0; ty < ny; ty++)
                for (tx = 0; tx < nx; tx++) {
                    float in[3];
                    texel_at(src, 3 * ((size_t)(y0 + ty) * (size_t)src->width + (size_t)(x0 + tx)),
                             in);
                    for (c = 0; c < 3; c++) sum[c] += wy[ty] * wx[tx] * in[c];
                }
            for (c = 0; c < 3; c++) out[c] = (float)sum[c];
        }
    }
}

/* Rows of a level halved per piece of work: a 1024-texel side's level 1
 * is 512 rows of 512, so pieces of 16 rows share it out in 32 parts. */
#define MIP_ROWS_GRAIN 16

/* Row y of dst from rows 2y and 2y + 1 of src, whose texels are in form
 * (box_half). */
static HOT_INLINE void half_row_as(const tex_level *src, const tex_level *dst, int y,
                                   int form)
{
    size_t row = 3 * (size_t)src->width, at = 2 * (size_t)y * row;
    float *out = dst->rgb + 3 * (size_t)y * (size_t)dst->width;
    int x, c;
    for (x = 0; x < dst->width; x++, at += 6, out += 3)
        for (c = 0; c < 3; c++) {
            double sum = 0.0 + texel_as(src, at + c, form);
            sum += texel_as(src, at + 3 + c, form);
            sum += texel_as(src, at + row + c, form);
            sum += texel_as(src, at + row + 3 + c, form);
            out[c] = (float)(0.25 * sum);
        }
}

/* A level halved, for pool_for: its source and destination. */
typedef struct half_job {
    const tex_level *src, *dst;
} half_job;

/* Rows [lo, hi) of a half_job. */
static void half_rows(void *ctx, size_t lo, size_t hi)
{
    const half_job *h = ctx;
    int y;
    for (y = (int)lo; y < (int)hi; y++) switch (form_of(h->src)) {
        case FORM_RGB: half_row_as(h->src, h->dst, y, FORM_RGB); break;
        case FORM_CODE8: half_row_as(h->src, h->dst, y, FORM_CODE8); break;
        default: half_row_as(h->src, h->dst, y, FORM_CODE16); break;
        }
}

/* box_level where both sides halve exactly: each texel is the mean of
 * its 2 x 2, summed in box_level's order. Every weight there is 1/4, and
 * scaling by a power of 2 commutes with each rounding (a texel is finite,
 * a float, so nothing underflows a double), so the sum of the texels
 * times 1/4 is box_level's sum bit for bit; the sum starts from +0 as
 * box_level's does, which makes -0 texels +0 as there. Rows are
 * independent, so any number of threads make the same level. */
static void box_half(const tex_level *src, const tex_level *dst, int threads)
{
    half_job h;
    h.src = src;
    h.dst = dst;
    pool_for(threads, (size_t)dst->height, MIP_ROWS_GRAIN, half_rows, &h);
}

/* Rows are top-down, but splitting a side into n equal spans is the same
 * from either end, so the filter needs no flip. */
static void build_mips(tex *t, int threads)
{
    int k;
    for (k = 1; k < t->levels; k++) {
        const tex_level *src = &t->level[k - 1], *dst = &t->level[k];
        if (src->width == 2 * dst->width && src->height == 2 * dst->height)
            box_half(src, dst, threads);
        else
            box_level(src, dst);
    }
}

/* The PNG signature and the OpenEXR magic number 20000630, little-endian. */
static const unsigned char png_magic[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
static const unsigned char exr_magic[4] = {0x76, 0x2f, 0x31, 0x01};

int tex_load(const char *path, int srgb, int threads, tex **out, sl_error *err)
{
    file_buf f;
    int rc;
    *out = NULL;
    if (file_read(path, &f, err) != 0) return -1;
    if (f.len >= sizeof png_magic && !memcmp(f.data, png_magic, sizeof png_magic))
        rc = tex_png_decode(path, &f, srgb, out, err);
    else if (f.len >= sizeof exr_magic && !memcmp(f.data, exr_magic, sizeof exr_magic))
        rc = tex_exr_decode(path, &f, out, err);
    else
        rc = err_set(err, path, 0, 0, "", "not a PNG or OpenEXR image");
    file_free(&f);
    if (rc == 0) build_mips(*out, threads);
    return rc;
}

/* ---- sampling ---- */

/* The samplers take double coordinates: a probe offset from a float u may
 * leave float's range, and nothing here converts it back. */

static const tex_level *level_of(const tex *t, int level)
{
    return &t->level[level < 0 ? 0 : level >= t->levels ? t->levels - 1 : level];
}

/* The index (as texel_at takes it) of row j of l, j counted from the
 * bottom row. */
static size_t row_of(const tex_level *l, int j)
{
    return 3 * (size_t)(l->height - 1 - j) * (size_t)l->width;
}

/* u brought into [0, 1] (repeat: [0, 1), give or take a rounding to 1,
 * which wrap_index folds back), so that every product with a side is
 * small enough for an int. */
static double unit_coord(double u, tex_wrap wrap)
{
    double whole;
    if (!isfinite(u)) u = 0.0;
    if (wrap == TEX_CLAMP) return u < 0.0 ? 0.0 : u > 1.0 ? 1.0 : u;
    if (!(fabs(u) < 0x1p52)) return 0.0; /* from 2^52 on every double is whole */
    whole = (double)(long long)u; /* u's floor, or that plus 1 below 0 */
    return u - (whole > u ? whole - 1.0 : whole);
}

/* Index i of a side of n texels, tiled or held at the edges. A unit
 * coordinate's indices lie within -1 .. n, one step from the side at
 * most, so tiling needs no division. */
static int wrap_index(int i, int n, tex_wrap wrap)
{
    if (i < 0) return wrap == TEX_CLAMP ? 0 : n - 1;
    if (i >= n) return wrap == TEX_CLAMP ? n - 1 : 0;
    return i;
}

void tex_texel(const tex *t, int level, int i, int j, float rgb[3])
{
    const tex_level *l = level_of(t, level);
    texel_at(l, row_of(l, j) + 3 * (size_t)i, rgb);
}

void tex_nearest(const tex *t, int level, float u, float v, tex_wrap wrap,
                 float rgb[3])
{
    const tex_level *l = level_of(t, level);
    int i = wrap_index((int)(unit_coord(u, wrap) * l->width), l->width, wrap);
    int j = wrap_index((int)(unit_coord(v, wrap) * l->height), l->height, wrap);
    tex_texel(t, level, i, j, rgb);
}

/* The two texels around unit coordinate u along a side of n, and how far
 * u is from the first one's centre towards the second's. x is at least
 * -0.5, so its floor is -1 below 0 and its truncation from there on. */
static inline double lerp_pair(double u, int n, tex_wrap wrap, int pair[2])
{
    double x = u * n - 0.5;
    int i = x < 0.0 ? -1 : (int)x;
    pair[0] = wrap_index(i, n, wrap);
    pair[1] = wrap_index(i + 1, n, wrap);
    return x - i;
}

/* One channel of a bilinear blend: a to b across, d to e across, the two
 * rows blended up. */
static inline float blend4(float a, float b, float d, float e, double fx, double fy)
{
    double lo = a + fx * (b - a), hi = d + fx * (e - d);
    return (float)(lo + fy * (hi - lo));
}

/* Bilinear on level l, whose texels are in form, at unit coordinates
 * (u, v). */
static HOT_INLINE void bilinear_as(const tex_level *l, double u, double v, tex_wrap wrap,
                                   int form, float rgb[3])
{
    int ix[2], jy[2];
    double fx = lerp_pair(u, l->width, wrap, ix);
    double fy = lerp_pair(v, l->height, wrap, jy);
    size_t r0 = row_of(l, jy[0]), r1 = row_of(l, jy[1]);
    float a[3], b[3], d[3], e[3];
    texel_as3(l, r0 + 3 * (size_t)ix[0], form, a);
    texel_as3(l, r0 + 3 * (size_t)ix[1], form, b);
    texel_as3(l, r1 + 3 * (size_t)ix[0], form, d);
    texel_as3(l, r1 + 3 * (size_t)ix[1], form, e);
    rgb[0] = blend4(a[0], b[0], d[0], e[0], fx, fy);
    rgb[1] = blend4(a[1], b[1], d[1], e[1], fx, fy);
    rgb[2] = blend4(a[2], b[2], d[2], e[2], fx, fy);
}

/* Bilinear on level l at unit coordinates (u, v): the form chosen once
 * for the four texels. */
static void bilinear_at(const tex_level *l, double u, double v, tex_wrap wrap,
                        float rgb[3])
{
    switch (form_of(l)) {
    case FORM_RGB: bilinear_as(l, u, v, wrap, FORM_RGB, rgb); break;
    case FORM_CODE8: bilinear_as(l, u, v, wrap, FORM_CODE8, rgb); break;
    default: bilinear_as(l, u, v, wrap, FORM_CODE16, rgb); break;
    }
}

void tex_bilinear(const tex *t, int level, float u, float v, tex_wrap wrap,
                  float rgb[3])
{
    bilinear_at(level_of(t, level), unit_coord(u, wrap), unit_coord(v, wrap), wrap, rgb);
}

/* Trilinear at unit coordinates (u, v). */
static inline void trilinear_at(const tex *t, float lambda, double u, double v,
                                tex_wrap wrap, float rgb[3])
{
    int last = t->levels - 1, k;
    float below[3], above[3];
    double f;
    if (!(lambda > 0.0f) || lambda >= (float)last) {
        bilinear_at(&t->level[lambda > 0.0f ? last : 0], u, v, wrap, rgb);
        return;
    }
    k = (int)lambda;
    f = (double)lambda - k;
    bilinear_at(&t->level[k], u, v, wrap, below);
    bilinear_at(&t->level[k + 1], u, v, wrap, above);
    rgb[0] = (float)(below[0] + f * (above[0] - below[0]));
    rgb[1] = (float)(below[1] + f * (above[1] - below[1]));
    rgb[2] = (float)(below[2] + f * (above[2] - below[2]));
}

/* ---- the SSE2 path (tex_path) ---- */

#if defined(__SSE2__)
LIM_ASSERT(level_sides_adjacent,
           offsetof(tex_level, height) == offsetof(tex_level, width) + sizeof(int));

/* The width and height of l in lanes 0 and 1, read as one 64-bit pair. */
static inline __m128i sides(const tex_level *l)
{
    return _mm_loadl_epi64((const __m128i *)(const void *)&l->width);
}

/* unit_coord of u in lane 0 and of v in lane 1. Repeat takes the floor
 * by rounding to a whole number with copysign(2^52, u) added and taken
 * away (exact below 2^52, where doubles are 1 apart), less 1 where that
 * went up: the same whole number as unit_coord's, never -0, so u less it
 * is unit_coord's difference. */
static inline __m128d unit_pair(double u, double v, tex_wrap wrap)
{
    const __m128d sign = _mm_set1_pd(-0.0), one = _mm_set1_pd(1.0);
    __m128d x = _mm_setr_pd(u, v), mag = _mm_andnot_pd(sign, x), whole;
    if (wrap == TEX_CLAMP) {
        x = _mm_and_pd(x, _mm_cmplt_pd(mag, _mm_set1_pd(INFINITY)));
        return _mm_min_pd(one, _mm_max_pd(_mm_setzero_pd(), x));
    }
    x = _mm_and_pd(x, _mm_cmplt_pd(mag, _mm_set1_pd(0x1p52)));
    whole = _mm_or_pd(_mm_and_pd(sign, x), _mm_set1_pd(0x1p52));
    whole = _mm_sub_pd(_mm_add_pd(x, whole), whole);
    whole = _mm_sub_pd(whole, _mm_and_pd(_mm_cmpgt_pd(whole, x), one));
    return _mm_sub_pd(x, whole);
}

/* lerp_pair's floors and fractions for x and y of levels l0 and l1 at
 * unit coordinates uv, in the lanes of vectors: the floors ix of l0 and
 * l1, then jy of l0 and l1, returned; frac[0] the fx of both, frac[1]
 * the fy. x is at least -0.5, so its floor is its truncation less 1
 * where it is below 0. */
static HOT_INLINE __m128i floors(const tex_level *l0, const tex_level *l1, __m128d uv,
                                 __m128d frac[2])
{
    const __m128i n = _mm_unpacklo_epi32(sides(l0), sides(l1)); /* w0, w1, h0, h1 */
    const __m128d half = _mm_set1_pd(0.5), zero = _mm_setzero_pd();
    __m128d w = _mm_cvtepi32_pd(n), h = _mm_cvtepi32_pd(_mm_unpackhi_epi64(n, n));
    __m128d x = _mm_sub_pd(_mm_mul_pd(_mm_unpacklo_pd(uv, uv), w), half);
    __m128d y = _mm_sub_pd(_mm_mul_pd(_mm_unpackhi_pd(uv, uv), h), half);
    __m128i below = _mm_castps_si128(_mm_shuffle_ps(_mm_castpd_ps(_mm_cmplt_pd(x, zero)),
                                                    _mm_castpd_ps(_mm_cmplt_pd(y, zero)),
                                                    _MM_SHUFFLE(2, 0, 2, 0)));
    __m128i i = _mm_add_epi32(_mm_unpacklo_epi64(_mm_cvttpd_epi32(x), _mm_cvttpd_epi32(y)), below);
    frac[0] = _mm_sub_pd(x, _mm_cvtepi32_pd(i));
    frac[1] = _mm_sub_pd(y, _mm_cvtepi32_pd(_mm_unpackhi_epi64(i, i)));
    return i;
}

/* Lane k of v. */
static inline int lane(__m128i v, int k)
{
    return _mm_cvtsi128_si32(k == 0 ? v : k == 1 ? _mm_shuffle_epi32(v, 1)
                                      : k == 2 ? _mm_shuffle_epi32(v, 2)
                                               : _mm_shuffle_epi32(v, 3));
}

/* lerp_pair's pair from floor i along a side of n, wrapped as
 * wrap_index wraps it, times step, into p. Of a unit coordinate's pair
 * only the first can lie off the side, at -1, and only the second, at n,
 * so each takes one test. In scalar registers: the integer units are
 * idle while the vector ones blend. The products are under 2^30 (sides
 * of LIM_TEXTURE_MAX), unsigned so that no sign is extended. */
static inline void pair_at(int i, int n, tex_wrap wrap, unsigned step, unsigned p[2])
{
    int repeat = wrap == TEX_REPEAT;
    p[0] = step * (unsigned)(i < 0 ? (repeat ? n - 1 : 0) : i);
    p[1] = step * (unsigned)(i + 1 == n ? (repeat ? 0 : n - 1) : i + 1);
}

/* The indices (as texel_at takes them) of level l's corners a, b, d and e
 * (bilinear_as) for the floors ix and jy (lerp_pair), rows counted from
 * the top as row_of does. */
static HOT_INLINE void corners(const tex_level *l, int ix, int jy, tex_wrap wrap, size_t at[4])
{
    unsigned col[2], row[2], top = 3 * (unsigned)(l->height - 1) * (unsigned)l->width;
    pair_at(ix, l->width, wrap, 3, col);
    pair_at(jy, l->height, wrap, 3 * (unsigned)l->width, row);
    at[0] = top - row[0] + col[0];
    at[1] = top - row[0] + col[1];
    at[2] = top - row[1] + col[0];
    at[3] = top - row[1] + col[1];
}

/* Texel at of level l, held in form, in lanes 0 .. 2. Floats are read
 * four at a time, the fourth (another texel's, or the block's padding:
 * tex_alloc) never used. */
static HOT_INLINE __m128 texel4_as(const tex_level *l, size_t at, int form)
{
    if (form == FORM_RGB) return _mm_loadu_ps(l->rgb + at);
    return _mm_setr_ps(texel_as(l, at, form), texel_as(l, at + 1, form), texel_as(l, at + 2, form),
                       0.0f);
}

/* The four corners of level l at indices at (corners), whose texels are
 * in form. */
static HOT_INLINE void quad_as(const tex_level *l, const size_t at[4], int form, __m128 q[4])
{
    q[0] = texel4_as(l, at[0], form);
    q[1] = texel4_as(l, at[1], form);
    q[2] = texel4_as(l, at[2], form);
    q[3] = texel4_as(l, at[3], form);
}

/* quad_as in whichever form l holds, chosen once for the four. */
static HOT_INLINE void quad_at(const tex_level *l, const size_t at[4], __m128 q[4])
{
    switch (form_of(l)) {
    case FORM_RGB: quad_as(l, at, FORM_RGB, q); break;
    case FORM_CODE8: quad_as(l, at, FORM_CODE8, q); break;
    default: quad_as(l, at, FORM_CODE16, q); break;
    }
}

/* A colour of each of two levels, in the three vectors SSE2 blends them
 * in: rg0 channels 0 and 1 of the first, rg1 those of the second, b
 * channel 2 of the first (lane 0) and of the second (lane 1). */
typedef struct colour2 {
    __m128d rg0, rg1, b;
} colour2;

/* Texel q0 of one level and q1 of the other, widened to double. */
static inline colour2 widen(__m128 q0, __m128 q1)
{
    colour2 c;
    c.rg0 = _mm_cvtps_pd(q0);
    c.rg1 = _mm_cvtps_pd(q1);
    c.b = _mm_cvtps_pd(_mm_unpackhi_ps(q0, q1));
    return c;
}

/* blend4's a + fx * (b - a) on both levels, b - a in float: a0 and b0
 * the first level's texels, a1 and b1 the second's, f their fx. */
static inline colour2 along(__m128 a0, __m128 b0, __m128 a1, __m128 b1, colour2 f)
{
    colour2 a = widen(a0, a1), d = widen(_mm_sub_ps(b0, a0), _mm_sub_ps(b1, a1));
    a.rg0 = _mm_add_pd(a.rg0, _mm_mul_pd(f.rg0, d.rg0));
    a.rg1 = _mm_add_pd(a.rg1, _mm_mul_pd(f.rg1, d.rg1));
    a.b = _mm_add_pd(a.b, _mm_mul_pd(f.b, d.b));
    return a;
}

/* blend4's lo + fy * (hi - lo), in double, rounded to float. */
static inline __m128 up(__m128d lo, __m128d hi, __m128d fy)
{
    return _mm_cvtpd_ps(_mm_add_pd(lo, _mm_mul_pd(fy, _mm_sub_pd(hi, lo))));
}

/* The two levels' fractions f (level 0 in lane 0) in the vectors of
 * colour2. */
static inline colour2 spread(__m128d f)
{
    colour2 c;
    c.rg0 = _mm_unpacklo_pd(f, f);
    c.rg1 = _mm_unpackhi_pd(f, f);
    c.b = f;
    return c;
}

/* bilinear_as on levels l0 and l1 at unit coordinates uv, as floats in
 * the vectors of colour2: rgb[0] channels 0 and 1 of l0, rgb[1] those of
 * l1, rgb[2] channel 2 of both (lanes 0 and 1 of each). */
static HOT_INLINE void bilinear2(const tex_level *l0, const tex_level *l1, __m128d uv,
                                 tex_wrap wrap, __m128 rgb[3])
{
    size_t at0[4], at1[4];
    __m128d frac[2];
    __m128i i = floors(l0, l1, uv, frac);
    __m128 q0[4], q1[4];
    colour2 fx, fy, lo, hi;
    /* each level's texels read as soon as its corners are known, which
     * frees their registers */
    corners(l0, lane(i, 0), lane(i, 2), wrap, at0);
    quad_at(l0, at0, q0);
    corners(l1, lane(i, 1), lane(i, 3), wrap, at1);
    quad_at(l1, at1, q1);
    fx = spread(frac[0]);
    fy = spread(frac[1]);
    lo = along(q0[0], q0[1], q1[0], q1[1], fx);
    hi = along(q0[2], q0[3], q1[2], q1[3], fx);
    rgb[0] = up(lo.rg0, hi.rg0, fy.rg0);
    rgb[1] = up(lo.rg1, hi.rg1, fy.rg1);
    rgb[2] = up(lo.b, hi.b, fy.b);
}

/* Channels 0 and 1 from lanes 0 and 1 of rg, channel 2 from lane 0 of b,
 * into rgb. */
static inline void store_rgb(__m128 rg, __m128 b, float rgb[3])
{
    _mm_storel_pi((__m64 *)(void *)rgb, rg);
    _mm_store_ss(rgb + 2, b);
}

/* trilinear_at's blend of below (lanes 0 of bl) and above (lanes 1) by
 * f, above - below in float, into rgb. */
static inline void blend_levels(const __m128 bl[3], double f, float rgb[3])
{
    const __m128d ff = _mm_set1_pd(f);
    __m128 above_b = _mm_shuffle_ps(bl[2], bl[2], _MM_SHUFFLE(3, 2, 0, 1));
    __m128d d_rg = _mm_cvtps_pd(_mm_sub_ps(bl[1], bl[0]));
    __m128d d_b = _mm_cvtps_pd(_mm_sub_ps(above_b, bl[2]));
    __m128d rg = _mm_add_pd(_mm_cvtps_pd(bl[0]), _mm_mul_pd(ff, d_rg));
    __m128d b = _mm_add_pd(_mm_cvtps_pd(bl[2]), _mm_mul_pd(ff, d_b));
    store_rgb(_mm_cvtpd_ps(rg), _mm_cvtpd_ps(b), rgb);
}

/* trilinear_at at coordinates (u, v), on SSE2: where trilinear_at takes
 * one level, that level blended with itself and only its lanes kept. */
static HOT_INLINE void trilinear_sse2(const tex *t, float lambda, double u, double v,
                                      tex_wrap wrap, float rgb[3])
{
    int last = t->levels - 1, one = !(lambda > 0.0f) || lambda >= (float)last;
    int k = one ? (lambda > 0.0f ? last : 0) : (int)lambda;
    __m128 bl[3];
    bilinear2(&t->level[k], &t->level[k + !one], unit_pair(u, v, wrap), wrap, bl);
    if (one)
        store_rgb(bl[0], bl[2], rgb);
    else
        blend_levels(bl, (double)lambda - k, rgb);
}
#endif

int tex_has(tex_path p)
{
#if defined(__SSE2__)
    if (p == TEX_PATH_SSE2) return 1;
#endif
    return p == TEX_PATH_BEST || p == TEX_PATH_PORTABLE;
}

/* trilinear_at at coordinates (u, v) by path p (tex_path). */
static HOT_INLINE void trilinear_by(const tex *t, tex_path p, float lambda, double u, double v,
                                    tex_wrap wrap, float rgb[3])
{
#if defined(__SSE2__)
    if (p == TEX_PATH_BEST || p == TEX_PATH_SSE2) {
        trilinear_sse2(t, lambda, u, v, wrap, rgb);
        return;
    }
#endif
    (void)p;
    trilinear_at(t, lambda, unit_coord(u, wrap), unit_coord(v, wrap), wrap, rgb);
}

void tex_trilinear(const tex *t, float lambda, float u, float v,
                   tex_wrap wrap, float rgb[3])
{
    trilinear_by(t, TEX_PATH_BEST, lambda, u, v, wrap, rgb);
}

/* The lengths in level-0 texels of the footprint's two sides. */
static void footprint(const tex *t, float dudx, float dvdx, float dudy,
                      float dvdy, double *along_x, double *along_y)
{
    double w = t->level[0].width, h = t->level[0].height;
    *along_x = hypot(dudx * w, dvdx * h);
    *along_y = hypot(dudy * w, dvdy * h);
}

/* tex_lod as its definition has it. */
static float lod_exact(const tex *t, float dudx, float dvdx, float dudy, float dvdy)
{
    double lx, ly;
    footprint(t, dudx, dvdx, dudy, dvdy, &lx, &ly);
    return (float)log2(fmax(lx, ly));
}

/* How far (over 1 + |lod|) the two ways of working out a level of detail
 * may be apart: lod_exact's hypot and log2 are within an ulp or two of
 * the true values, and so is half log2 of the squared length; 1e-12 is a
 * thousand times what they add up to. */
static const double lod_slack = 1e-12;

/* The squared lengths in level-0 texels of the footprint's two sides
 * (footprint), by path p: on SSE2 both sides in the lanes of one vector,
 * with the same operations. */
static HOT_INLINE void squares(const tex *t, tex_path p, float dudx, float dvdx, float dudy,
                               float dvdy, double *sx, double *sy)
{
    double w, h, a, b, c, d;
#if defined(__SSE2__)
    if (p == TEX_PATH_BEST || p == TEX_PATH_SSE2) {
        __m128d wh = _mm_cvtepi32_pd(sides(&t->level[0]));
        __m128d x = _mm_mul_pd(_mm_setr_pd(dudx, dudy), _mm_unpacklo_pd(wh, wh));
        __m128d y = _mm_mul_pd(_mm_setr_pd(dvdx, dvdy), _mm_unpackhi_pd(wh, wh));
        __m128d sq = _mm_add_pd(_mm_mul_pd(x, x), _mm_mul_pd(y, y));
        _mm_storel_pd(sx, sq);
        _mm_storeh_pd(sy, sq);
        return;
    }
#endif
    (void)p;
    w = t->level[0].width;
    h = t->level[0].height;
    a = dudx * w, b = dvdx * h, c = dudy * w, d = dvdy * h;
    *sx = a * a + b * b;
    *sy = c * c + d * d;
}

/* Half log2 of the longer side's squared length, which is one log2 and no
 * hypot. The squares of a float times a side neither overflow nor
 * underflow a double, so with finite derivatives this is within
 * lod_slack of lod_exact's value, and where that whole interval rounds
 * to one float, that float is lod_exact's. Otherwise (a value near a
 * float's rounding boundary or near 0, or a non-finite or empty
 * footprint) lod_exact decides. */
static HOT_INLINE float lod_of(const tex *t, tex_path p, float dudx, float dvdx, float dudy,
                               float dvdy)
{
    double sx, sy, lod, slack;
    float near;
    squares(t, p, dudx, dvdx, dudy, dvdy, &sx, &sy);
    if (!(sx <= DBL_MAX && sy <= DBL_MAX && (sx > 0.0 || sy > 0.0)))
        return lod_exact(t, dudx, dvdx, dudy, dvdy);
    lod = 0.5 * log2(sx > sy ? sx : sy);
    slack = lod_slack * (1.0 + fabs(lod));
    near = (float)lod;
    if ((float)(lod - slack) != near || (float)(lod + slack) != near)
        return lod_exact(t, dudx, dvdx, dudy, dvdy);
    return near;
}

float tex_lod(const tex *t, float dudx, float dvdx, float dudy, float dvdy)
{
    return lod_of(t, TEX_PATH_BEST, dudx, dvdx, dudy, dvdy);
}

/* N = min(ceil(major / minor), max_probes): a footprint with no width
 * takes all it may, one with no size (or a non-finite one) just one. */
static int probe_count(double major, double minor, int max_probes)
{
    double ratio;
    if (max_probes <= 1 || !(major > 0.0) || !isfinite(major)) return 1;
    ratio = minor > 0.0 ? ceil(major / minor) : max_probes;
    return ratio < max_probes ? (int)ratio : max_probes;
}

/* tex_anisotropic by path p with its footprint's level of detail lod
 * (tex_lod) already known. */
static void anisotropic_at(const tex *t, tex_path p, float lod, float dudx, float dvdx,
                           float dudy, float dvdy, int max_probes, float u, float v,
                           tex_wrap wrap, float rgb[3])
{
    double lx, ly, du, dv, sum[3] = {0, 0, 0};
    float lambda, probe[3];
    int n, k, c;
    footprint(t, dudx, dvdx, dudy, dvdy, &lx, &ly);
    n = probe_count(fmax(lx, ly), fmin(lx, ly), max_probes);
    if (n == 1) {
        trilinear_by(t, p, lod, u, v, wrap, rgb);
        return;
    }
    du = lx >= ly ? dudx : dudy;
    dv = lx >= ly ? dvdx : dvdy;
    lambda = (float)log2(fmax(lx, ly) / n);
    for (k = 0; k < n; k++) {
        double at = (k + 0.5) / n - 0.5;
        trilinear_by(t, p, lambda, u + at * du, v + at * dv, wrap, probe);
        for (c = 0; c < 3; c++) sum[c] += probe[c];
    }
    for (c = 0; c < 3; c++) rgb[c] = (float)(sum[c] / n);
}

void tex_anisotropic(const tex *t, float dudx, float dvdx, float dudy,
                     float dvdy, int max_probes, float u, float v,
                     tex_wrap wrap, float rgb[3])
{
    anisotropic_at(t, TEX_PATH_BEST, tex_lod(t, dudx, dvdx, dudy, dvdy), dudx, dvdx, dudy, dvdy,
                   max_probes, u, v, wrap, rgb);
}

/* tex_sample by path p. */
static HOT_INLINE float sample_by(const tex *t, tex_path p, const tex_sampler *s, float u,
                                  float v, float dudx, float dvdx, float dudy, float dvdy,
                                  float rgb[3])
{
    float lod = lod_of(t, p, dudx, dvdx, dudy, dvdy);
    switch (s->filter) {
    case TEX_NEAREST:
        tex_nearest(t, 0, u, v, s->wrap, rgb);
        break;
    case TEX_BILINEAR:
        tex_bilinear(t, 0, u, v, s->wrap, rgb);
        break;
    case TEX_TRILINEAR:
        trilinear_by(t, p, lod, u, v, s->wrap, rgb);
        break;
    case TEX_ANISOTROPIC:
        anisotropic_at(t, p, lod, dudx, dvdx, dudy, dvdy, s->max_probes, u, v, s->wrap, rgb);
        break;
    }
    return lod;
}

float tex_sample(const tex *t, const tex_sampler *s, float u, float v,
                 float dudx, float dvdx, float dudy, float dvdy,
                 float rgb[3])
{
    return sample_by(t, TEX_PATH_BEST, s, u, v, dudx, dvdx, dudy, dvdy, rgb);
}

float tex_sample_by(const tex *t, tex_path p, const tex_sampler *s, float u, float v,
                    float dudx, float dvdx, float dudy, float dvdy, float rgb[3])
{
    return sample_by(t, p, s, u, v, dudx, dvdx, dudy, dvdy, rgb);
}
