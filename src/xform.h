/* Vertex transform (xf_): a mesh's vertices into world and clip space,
 * each with its key, the one word a face is classified by (geometry.c).
 *
 * Two paths give the same bits: portable C, and SSE2 wherever the
 * compiler targets it (every x86-64 build, with no flags), which does the
 * four coordinates of a point at once. The SSE2 path performs the
 * portable path's floating-point operations, one for one and in the same
 * order (C99 evaluates a + b + c as (a + b) + c, and the build does not
 * contract a * b + c), so the images do not depend on the path;
 * tests/check_xform.c runs both on the same vertices. */
#ifndef SL_XFORM_H
#define SL_XFORM_H

#include <stdint.h>
#include "clip.h"
#include "lim.h"
#include "vec.h"

/* A vertex's key: bits XF_KEY_X and XF_KEY_Y on are the first sample
 * centre at or right of (below) its snapped screen position, clamped to
 * the sample grid (ras_snap_centre), 0 when its outcode has a CLIP_CUT
 * bit; bits XF_KEY_OUT on its clip outcode; bits XF_KEY_NEED on are the
 * classifying pass's (geometry.c), 0 as the transform leaves them. */
enum { XF_KEY_X = 0, XF_KEY_Y = 20, XF_KEY_OUT = 40, XF_KEY_NEED = 56 };
#define XF_KEY_CELL_MASK ((1u << XF_KEY_Y) - 1u)
#define XF_KEY_XMASK ((uint64_t)XF_KEY_CELL_MASK << XF_KEY_X)
#define XF_KEY_YMASK ((uint64_t)XF_KEY_CELL_MASK << XF_KEY_Y)
/* A centre is at most the sample grid's side, and the outcode's planes
 * end below the need bits. */
LIM_ASSERT(xf_key_cells_fit, (long long)LIM_IMAGE_MAX * LIM_SAMPLES_MAX <= XF_KEY_CELL_MASK);
LIM_ASSERT(xf_key_outcode_fits, XF_KEY_OUT + CLIP_NPLANES <= XF_KEY_NEED);

/* The outcode in key k. */
static inline unsigned xf_key_out(uint64_t k)
{
    return (unsigned)(k >> XF_KEY_OUT) & ((1u << CLIP_NPLANES) - 1u);
}

/* The row centre in key k. */
static inline int32_t xf_key_cy(uint64_t k)
{
    return (int32_t)((k >> XF_KEY_Y) & XF_KEY_CELL_MASK);
}

/* Perspective divide, by iw = 1.0 / c.w, and viewport mapping of c into
 * pixel coordinates (pixel centres at +0.5, NDC y = +1 on row 0) of a grid
 * whose half sizes are half_w and half_h. Halving is exact, so
 * (t * 0.5) * width is t * half_w. */
static inline void xf_screen(vec4 c, double iw, double half_w, double half_h, double *x,
                             double *y)
{
    *x = (c.x * iw + 1.0) * half_w;
    *y = (1.0 - c.y * iw) * half_h;
}

/* What a transform applies: the object's model matrix, the camera's
 * world-to-clip matrix, and the sample grid's size in samples. */
typedef struct xf_setup {
    const mat4 *model;
    const mat4 *view_proj;
    int width, height;
} xf_setup;

typedef enum {
    XF_BEST = 0,    /* the fastest path the build has */
    XF_PORTABLE,
    XF_SSE2
} xf_path;

/* Whether this build has path p (XF_BEST and XF_PORTABLE always). */
int xf_has(xf_path p);

/* Transforms pos[0 .. n-1]: P[i] is model * pos[i], clip[i] view_proj *
 * P[i] (w = 1), key[i] the key of clip[i] (need bits 0), by path p, which
 * must be one xf_has accepts (else the portable one is taken). Writes only
 * those n entries of each array; allocates nothing. */
void xf_vertices(const xf_setup *s, xf_path p, const vec3 *pos, uint32_t n, vec3 *P,
                 vec4 *clip, uint64_t *key);

#endif
