/* Sutherland-Hodgman clipping in homogeneous coordinates. */
#include <math.h>
#include <string.h>
#include "clip.h"

/* Puts p exactly on plane k, so later planes and the perspective divide
 * see the boundary value rather than an interpolation residue. */
static void snap_to_plane(vec4 *p, int k)
{
    int j = k < 6 ? k : k - 6;
    float w = k < 6 ? p->w : CLIP_GUARD * p->w;
    float c = j % 2 == 0 ? -w : w;
    if (j < 2) p->x = c;
    else if (j < 4) p->y = c;
    else p->z = c;
}


/* The point where segment in -> out crosses plane k (din >= 0 > dout). */
static clip_vert intersect(const clip_vert *in, float din, const clip_vert *out,
                           float dout, int na, int k)
{
    clip_vert r;
    float t = din / (din - dout);
    int i;
    r.pos.x = in->pos.x + (out->pos.x - in->pos.x) * t;
    r.pos.y = in->pos.y + (out->pos.y - in->pos.y) * t;
    r.pos.z = in->pos.z + (out->pos.z - in->pos.z) * t;
    r.pos.w = in->pos.w + (out->pos.w - in->pos.w) * t;
    for (i = 0; i < na; i++) r.a[i] = in->a[i] + (out->a[i] - in->a[i]) * t;
    for (; i < ATTR_CLIP_MAX; i++) r.a[i] = 0.0f;
    snap_to_plane(&r.pos, k);
    return r;
}

/* Clips src[0..n-1] against plane k into dst; returns the new count. */
static int clip_plane(const clip_vert *src, int n, int na, int k, clip_vert *dst)
{
    int i, m = 0;
    for (i = 0; i < n; i++) {
        const clip_vert *a = &src[i], *b = &src[(i + 1) % n];
        float da = clip_plane_dist(a->pos, k), db = clip_plane_dist(b->pos, k);
        if (da >= 0.0f) {
            dst[m++] = *a;
            if (db < 0.0f) dst[m++] = intersect(a, da, b, db, na, k);
        } else if (db >= 0.0f) {
            dst[m++] = intersect(b, db, a, da, na, k);
        }
    }
    return m;
}

int clip_polygon(const clip_vert *in, int n, int na, clip_vert *out,
                 clip_vert *tmp)
{
    /* near first: afterwards w > 0 for the planes that scale it */
    static const int cut[6] = {4, 5, 6, 7, 8, 9};
    const clip_vert *src = in;
    clip_vert *dst = tmp;
    unsigned any = 0;
    int i, k;
    for (i = 0; i < n; i++) {
        if (!clip_finite4(in[i].pos)) return 0;
        any |= clip_outcode(in[i].pos);
    }
    for (k = 0; k < 6 && n >= 3; k++) {
        if (!(any & (1u << cut[k]))) continue; /* nothing outside this plane */
        n = clip_plane(src, n, na, cut[k], dst);
        src = dst;
        dst = dst == tmp ? out : tmp;
    }
    if (n < 3) return 0;
    if (src != out) memcpy(out, src, (size_t)n * sizeof *out);
    return n;
}
