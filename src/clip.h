/* Homogeneous polygon clipping (clip_): against the near and far planes,
 * and against a guard band around the viewport rather than the viewport
 * itself, so a polygon straddling the image border is usually left whole
 * and the raster scissors its spans (which keeps screen-linear
 * interpolation independent of where the border cuts it). */
#ifndef SL_CLIP_H
#define SL_CLIP_H

#include <float.h>
#include <math.h>
#include "attr.h"
#include "lim.h"
#include "vec.h"

/* The guard band is |x|, |y| <= CLIP_GUARD * w: projected corners then
 * stay within 8.5 image sizes of the image's corner, inside the raster's
 * fixed-point range for the largest images (LIM_GUARD_REACH in lim.h). */
#define CLIP_GUARD ((float)LIM_GUARD)

/* Outcode bits: bits 0-5 are outside the view volume planes x >= -w,
 * x <= w, y >= -w, y <= w, z >= -w (near), z <= w (far); bits 6-9 outside
 * the guard band planes x >= -G w, x <= G w, y >= -G w, y <= G w. A
 * polygon is invisible when all its corners share a CLIP_VIEW bit, and
 * needs clipping when any corner has a CLIP_CUT bit. */
enum {
    CLIP_VIEW = 0x3f,
    CLIP_SIDES = 0x0f,  /* the view's left, right, bottom and top */
    CLIP_CUT = 0x30 | 0x3c0
};

/* A polygon corner in clip space with na attributes (na <= ATTR_CLIP_MAX)
 * that are interpolated linearly in clip space at intersections, which is
 * perspective-correct in the object. */
typedef struct clip_vert {
    vec4 pos;
    float a[ATTR_CLIP_MAX];
} clip_vert;

/* Room clipping an n-gon may need: each of the 6 planes cut multiplies
 * the corner count by at most 1.5 (a non-convex polygon may cross a plane
 * on every other edge), and 1.5^6 < 12; a convex polygon needs n + 6. */
#define CLIP_CAP(n) (12 * (n))

enum { CLIP_NPLANES = 10 };

/* Plane k of the outcode: j = k mod 6 picks the axis (j / 2) and side
 * (even: c >= -w, odd: c <= w); planes 6-9 scale w by the guard band. */
static inline float clip_plane_dist(vec4 p, int k)
{
    int j = k < 6 ? k : k - 6;
    float c = j < 2 ? p.x : j < 4 ? p.y : p.z;
    float w = k < 6 ? p.w : CLIP_GUARD * p.w;
    return j % 2 == 0 ? w + c : w - c;
}

static inline int clip_finite4(vec4 p)
{
    return isfinite(p.x) && isfinite(p.y) && isfinite(p.z) && isfinite(p.w);
}

/* The outcode of p; a non-finite p is outside every plane. Inline and
 * spelt out plane by plane (x < -w is w + x < 0 exactly, for finite
 * floats): every vertex of every frame goes through it. A sum of the
 * coordinates times zero is zero exactly when all four are finite. A
 * point inside the view's four sides has -w <= w, so w >= 0 and the
 * guard band, G w >= w, holds it too: its guard bits are looked at only
 * when a side bit is set, which few vertices of a frame have. Most are
 * inside every plane, |x|, |y|, |z| <= w with w finite (so all four are),
 * which is tested first. */
static inline unsigned clip_outcode(vec4 p)
{
    float g;
    unsigned out;
    if (fabsf(p.x) <= p.w && fabsf(p.y) <= p.w && fabsf(p.z) <= p.w && p.w <= FLT_MAX) return 0;
    if (!(p.x * 0.0f + p.y * 0.0f + p.z * 0.0f + p.w * 0.0f == 0.0f))
        return (1u << CLIP_NPLANES) - 1;
    out = (unsigned)(p.x < -p.w) | (unsigned)(p.x > p.w) << 1 |
          (unsigned)(p.y < -p.w) << 2 | (unsigned)(p.y > p.w) << 3 |
          (unsigned)(p.z < -p.w) << 4 | (unsigned)(p.z > p.w) << 5;
    if (!(out & CLIP_SIDES)) return out;
    g = CLIP_GUARD * p.w;
    return out | (unsigned)(p.x < -g) << 6 | (unsigned)(p.x > g) << 7 |
           (unsigned)(p.y < -g) << 8 | (unsigned)(p.y > g) << 9;
}

/* Clips the simple polygon in[0..n-1] against the near, far and guard
 * band planes (Sutherland-Hodgman, one plane after another) into out. out
 * and tmp must each hold CLIP_CAP(n) vertices. Intersections are always
 * computed from the inside corner towards the outside one, so two polygons
 * sharing an edge get bit-identical new corners, and the clipped
 * coordinate is set exactly onto the plane. Returns the number of corners
 * written to out, 0 when fewer than 3 remain or any corner is not finite. */
int clip_polygon(const clip_vert *in, int n, int na, clip_vert *out,
                 clip_vert *tmp);

#endif
