/* What a linear value becomes on output (img_): the sRGB transfer
 * function, the exact 8-bit sRGB levels without a pow per sample, rows of
 * 8-bit levels, and OpenEXR's half values. */
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <string.h>
#include "image.h"

/* IEC 61966-2-1: a linear segment near black, a 1/2.4 power above it.
 * Negative input stays negative (the PNG writer clamps afterwards). */
float img_srgb_encode(float linear)
{
    if (linear <= 0.0031308f) return 12.92f * linear;
    return 1.055f * powf(linear, 1.0f / 2.4f) - 0.055f;
}

/* The inverse of img_srgb_encode, in double so that the result is the
 * formula's to the float's last bit. */
float img_srgb_decode(float encoded)
{
    double c = encoded;
    if (c <= 0.04045) return (float)(c / 12.92);
    return (float)pow((c + 0.055) / 1.055, 2.4);
}

/* Encoded, clamped and rounded to 8 bits: the definition the table follows. */
static unsigned srgb8_direct(float linear)
{
    float v = img_srgb_encode(linear);
    v = v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f;
    return (unsigned)(v * 255.0f + 0.5f);
}

/* Non-negative floats order like their bit patterns, so bisecting on the
 * bits finds the exact float where the level first reaches level. */
static float srgb8_first(unsigned level)
{
    uint32_t lo = 0, hi = 0x3f800000u; /* 0 and 1.0f: level 0 and 255 */
    while (lo < hi) {
        uint32_t mid = lo + (hi - lo) / 2;
        float v;
        memcpy(&v, &mid, sizeof v);
        if (srgb8_direct(v) >= level) hi = mid;
        else lo = mid + 1;
    }
    {
        float v;
        memcpy(&v, &lo, sizeof v);
        return v;
    }
}

/* The number of steps <= linear, by bisection. */
static unsigned srgb8_count(const img_srgb8 *t, float linear)
{
    unsigned lo = 0, hi = 255;
    while (lo < hi) {
        unsigned mid = (lo + hi) / 2;
        if (linear >= t->step[mid]) lo = mid + 1;
        else hi = mid;
    }
    return lo;
}

void img_srgb8_init(img_srgb8 *t)
{
    unsigned k, i;
    for (k = 0; k < 255; k++) t->step[k] = srgb8_first(k + 1);
    for (i = 0; i < IMG_SRGB8_BUCKETS; i++)
        t->start[i] = (unsigned char)srgb8_count(t, (float)i / IMG_SRGB8_BUCKETS);
}

/* The one table, made once for the process and never changed after: a
 * frame's encoding does not pay for its 4351 entries again. */
static img_srgb8 srgb8_table;
static pthread_once_t srgb8_once = PTHREAD_ONCE_INIT;

static void srgb8_make(void)
{
    img_srgb8_init(&srgb8_table);
}

const img_srgb8 *img_srgb8_for(const img_format *fmt)
{
    if (!fmt->srgb || fmt->png_bits != 8) return NULL;
    return pthread_once(&srgb8_once, srgb8_make) == 0 ? &srgb8_table : NULL;
}

/* A bucket holds at most a level or two (the curve's steepest slope is
 * 12.92 * 255 / 4096 levels per bucket), so the count from its start is
 * short; the level stays exact because only the steps decide it. */
unsigned img_srgb8_level(const img_srgb8 *t, float linear)
{
    unsigned level;
    if (!(linear > 0.0f)) return 0;
    if (linear >= 1.0f) return 255;
    level = t->start[(int)(linear * IMG_SRGB8_BUCKETS)];
    while (level < 255 && linear >= t->step[level]) level++;
    return level;
}

/* The half's precision is 11 significant bits: a value in
 * [2^(e-1), 2^e) is a multiple of 2^(e-11), and below the smallest normal
 * half (2^-14) every value is a multiple of 2^-24. Dividing by a power of
 * two is exact, and nearbyintf rounds ties to even in the default
 * rounding mode, which nothing in the library changes. */
float img_half_value(float v)
{
    float q;
    int e;
    if (!isfinite(v) || v == 0.0f) return v;
    frexpf(v, &e);
    if (e < -13) e = -13;
    q = ldexpf(1.0f, e - 11);
    v = nearbyintf(v / q) * q;
    return fabsf(v) > 65504.0f ? copysignf(INFINITY, v) : v;
}

void img_levels_row(const float *src, int width, const img_format *fmt, unsigned char *dst)
{
    img_format f8 = *fmt;
    const img_srgb8 *t;
    int x;
    f8.png_bits = 8;
    t = img_srgb8_for(&f8);
    for (x = 0; x < width; x++, src += 4, dst += 4) {
        /* a background or a flat area: the same pixel again (equal
         * values, -0 and +0 too, make equal levels) */
        if (x > 0 && src[0] == src[-4] && src[1] == src[-3] && src[2] == src[-2] &&
            src[3] == src[-1]) {
            memcpy(dst, dst - 4, 4);
            continue;
        }
        dst[0] = (unsigned char)img_png_level(src[0], &f8, t);
        dst[1] = (unsigned char)img_png_level(src[1], &f8, t);
        dst[2] = (unsigned char)img_png_level(src[2], &f8, t);
        dst[3] = (unsigned char)img_quantise(src[3], 255.0f);
    }
}
