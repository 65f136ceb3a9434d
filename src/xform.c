/* Vertex transform (xf_): see xform.h. */
#include "raster.h"
#include "xform.h"
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

/* The key of clip position c: outcode and, when it needs no clipping, its
 * sample centres. */
static uint64_t key_of(const xf_setup *s, vec4 c, double half_w, double half_h)
{
    unsigned out = clip_outcode(c);
    uint64_t key = (uint64_t)out << XF_KEY_OUT;
    if (!(out & CLIP_CUT)) {
        double x, y;
        xf_screen(c, 1.0 / c.w, half_w, half_h, &x, &y);
        key |= (uint64_t)ras_snap_centre(x, s->width) << XF_KEY_X |
               (uint64_t)ras_snap_centre(y, s->height) << XF_KEY_Y;
    }
    return key;
}

static void vertices_portable(const xf_setup *s, const vec3 *pos, uint32_t n, vec3 *P,
                              vec4 *clip, uint64_t *key)
{
    const double half_w = 0.5 * s->width, half_h = 0.5 * s->height;
    uint32_t i;
    for (i = 0; i < n; i++) {
        vec4 p;
        P[i] = m4_point(s->model, pos[i]);
        p.x = P[i].x; p.y = P[i].y; p.z = P[i].z; p.w = 1.0f;
        clip[i] = m4_apply(s->view_proj, p);
        key[i] = key_of(s, clip[i], half_w, half_h);
    }
}

#if defined(__SSE2__)
/* Column j of m, the coefficients of a point's coordinate j. */
static __m128 column(const mat4 *m, int j)
{
    return _mm_setr_ps(m->m[0][j], m->m[1][j], m->m[2][j], m->m[3][j]);
}

/* ras_snap_centre of lane 0 and lane 1 of pixel coordinates xy, the sample
 * grid's columns and rows: ras_grid, then 0 below 1, the grid's side at or
 * past lim, else the truncation (which fits, positive, in between) rounded
 * up to a centre. */
static void snap_centres(const xf_setup *s, __m128d xy, __m128d lim, int *cx, int *cy)
{
    const __m128d one = _mm_set1_pd(1.0), half = _mm_set1_pd(0.5);
    __m128d t = _mm_add_pd(_mm_mul_pd(_mm_sub_pd(xy, half), _mm_set1_pd(RAS_SUB)), half);
    int lo = _mm_movemask_pd(_mm_cmpge_pd(t, one));
    int hi = _mm_movemask_pd(_mm_cmpge_pd(t, lim));
    __m128i ti = _mm_cvttpd_epi32(t);
    uint32_t tx = (uint32_t)_mm_cvtsi128_si32(ti);
    uint32_t ty = (uint32_t)_mm_cvtsi128_si32(_mm_shuffle_epi32(ti, 1));
    *cx = !(lo & 1) ? 0 : hi & 1 ? s->width : (int)((tx + RAS_SUB - 1) / RAS_SUB);
    *cy = !(lo & 2) ? 0 : hi & 2 ? s->height : (int)((ty + RAS_SUB - 1) / RAS_SUB);
}

/* Each product of m4_apply is a lane of column * broadcast coordinate, and
 * its sum's order is kept: ((c0 x + c1 y) + c2 z) + c3 w. A w of 1 makes
 * c3 * w c3 itself. The common outcode, inside every plane, is tested on
 * all lanes at once; any other goes to clip_outcode. */
static void vertices_sse2(const xf_setup *s, const vec3 *pos, uint32_t n, vec3 *P,
                          vec4 *clip, uint64_t *key)
{
    const __m128 m0 = column(s->model, 0), m1 = column(s->model, 1),
                 m2 = column(s->model, 2), m3 = column(s->model, 3);
    const __m128 v0 = column(s->view_proj, 0), v1 = column(s->view_proj, 1),
                 v2 = column(s->view_proj, 2), v3 = column(s->view_proj, 3);
    const __m128 sign = _mm_set1_ps(-0.0f);
    const __m128d half_wh = _mm_setr_pd(0.5 * s->width, 0.5 * s->height);
    const __m128d lim = _mm_setr_pd((double)s->width * RAS_SUB + 1.0,
                                    (double)s->height * RAS_SUB + 1.0);
    const double half_w = 0.5 * s->width, half_h = 0.5 * s->height;
    uint32_t i;
    for (i = 0; i < n; i++) {
        __m128 w = _mm_add_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(m0, _mm_set1_ps(pos[i].x)),
                                                    _mm_mul_ps(m1, _mm_set1_ps(pos[i].y))),
                                         _mm_mul_ps(m2, _mm_set1_ps(pos[i].z))),
                              m3);
        __m128 c = _mm_add_ps(
            _mm_add_ps(_mm_add_ps(_mm_mul_ps(v0, _mm_shuffle_ps(w, w, 0x00)),
                                  _mm_mul_ps(v1, _mm_shuffle_ps(w, w, 0x55))),
                       _mm_mul_ps(v2, _mm_shuffle_ps(w, w, 0xaa))),
            v3);
        __m128 cw = _mm_shuffle_ps(c, c, 0xff);
        int inside = _mm_movemask_ps(_mm_cmple_ps(_mm_andnot_ps(sign, c), cw));
        float fw = _mm_cvtss_f32(cw);
        _mm_storel_pi((__m64 *)(void *)&P[i], w);
        _mm_store_ss(&P[i].z, _mm_movehl_ps(w, w));
        _mm_storeu_ps(&clip[i].x, c);
        if ((inside & 7) == 7 && fw <= FLT_MAX) {
            /* (x iw + 1) hw and (1 - y iw) hh, the second as
             * (y (-iw) + 1) hh, which is the same number */
            double iw = 1.0 / fw;
            __m128d t = _mm_mul_pd(_mm_cvtps_pd(c), _mm_setr_pd(iw, -iw));
            int cx, cy;
            snap_centres(s, _mm_mul_pd(_mm_add_pd(t, _mm_set1_pd(1.0)), half_wh), lim, &cx,
                         &cy);
            key[i] = (uint64_t)cx << XF_KEY_X | (uint64_t)cy << XF_KEY_Y;
        } else {
            key[i] = key_of(s, clip[i], half_w, half_h);
        }
    }
}
#endif

int xf_has(xf_path p)
{
#if defined(__SSE2__)
    if (p == XF_SSE2) return 1;
#endif
    return p == XF_BEST || p == XF_PORTABLE;
}

void xf_vertices(const xf_setup *s, xf_path p, const vec3 *pos, uint32_t n, vec3 *P,
                 vec4 *clip, uint64_t *key)
{
#if defined(__SSE2__)
    if (p == XF_BEST || p == XF_SSE2) {
        vertices_sse2(s, pos, n, P, clip, key);
        return;
    }
#endif
    (void)p;
    vertices_portable(s, pos, n, P, clip, key);
}
