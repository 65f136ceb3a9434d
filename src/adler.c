/* The Adler-32 of the PNG writer's zlib stream (RFC 1950), which zlib's
 * adler32 finds a byte at a time: here sixteen at a time on SSE2, the
 * same sums. */
#include <zlib.h>
#include "image_io.h"
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

/* The modulus, and the 16-byte blocks summed between two reductions:
 * zlib's NMAX of 5552 bytes, rounded down, within which no 32-bit lane
 * of the sums can overflow. */
enum { ADLER_BASE = 65521, ADLER_BLOCKS = 5552 / 16 };

#if defined(__SSE2__)
/* The sum of the four 32-bit lanes of v. */
static uint32_t lanes_sum(__m128i v)
{
    v = _mm_add_epi32(v, _mm_shuffle_epi32(v, 0x4e));
    v = _mm_add_epi32(v, _mm_shuffle_epi32(v, 0xb1));
    return (uint32_t)_mm_cvtsi128_si32(v);
}

/* Adds k 16-byte blocks at p to s1 and s2 (each below ADLER_BASE on
 * entry, k at most ADLER_BLOCKS): a block's bytes b0..b15 add their sum
 * to s1, and 16 s1 plus 16 b0 + 15 b1 + ... + b15 to s2. */
static void blocks_sse2(const unsigned char *p, size_t k, uint32_t *s1, uint32_t *s2)
{
    const __m128i zero = _mm_setzero_si128();
    const __m128i w0 = _mm_set_epi16(9, 10, 11, 12, 13, 14, 15, 16);
    const __m128i w1 = _mm_set_epi16(1, 2, 3, 4, 5, 6, 7, 8);
    __m128i sum = zero, before = zero, weighted = zero;
    uint64_t a = *s1, b = *s2 + 16 * (uint64_t)k * *s1;
    size_t i;
    for (i = 0; i < k; i++, p += 16) {
        __m128i v = _mm_loadu_si128((const __m128i *)(const void *)p);
        before = _mm_add_epi32(before, sum);
        sum = _mm_add_epi32(sum, _mm_sad_epu8(v, zero));
        weighted = _mm_add_epi32(weighted, _mm_madd_epi16(_mm_unpacklo_epi8(v, zero), w0));
        weighted = _mm_add_epi32(weighted, _mm_madd_epi16(_mm_unpackhi_epi8(v, zero), w1));
    }
    a += lanes_sum(sum);
    b += 16 * (uint64_t)lanes_sum(before) + lanes_sum(weighted);
    *s1 = (uint32_t)(a % ADLER_BASE);
    *s2 = (uint32_t)(b % ADLER_BASE);
}

static unsigned long adler_sse2(unsigned long adler, const unsigned char *p, size_t n)
{
    uint32_t s1 = (uint32_t)(adler & 0xffff), s2 = (uint32_t)(adler >> 16);
    while (n >= 16) {
        size_t k = n / 16 < ADLER_BLOCKS ? n / 16 : ADLER_BLOCKS;
        blocks_sse2(p, k, &s1, &s2);
        p += 16 * k;
        n -= 16 * k;
    }
    for (; n > 0; n--, p++) {
        s1 += *p;
        s2 += s1;
    }
    return (unsigned long)(s2 % ADLER_BASE) << 16 | (s1 % ADLER_BASE);
}
#endif

int img_adler_has(img_adler_path p)
{
#if defined(__SSE2__)
    if (p == IMG_ADLER_SSE2) return 1;
#endif
    return p == IMG_ADLER_BEST || p == IMG_ADLER_PORTABLE;
}

unsigned long img_adler32(img_adler_path p, unsigned long adler, const unsigned char *buf,
                          size_t n)
{
#if defined(__SSE2__)
    if (p != IMG_ADLER_PORTABLE) return adler_sse2(adler, buf, n);
#endif
    while (n > 0) { /* adler32 takes a uInt */
        uInt k = n > 1u << 30 ? 1u << 30 : (uInt)n;
        adler = adler32(adler, buf, k);
        buf += k;
        n -= k;
    }
    return adler;
}
