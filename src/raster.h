/* The scanline polygon fill (ras_): an edge table that buckets polygons by
 * their first scanline, an active edge table stepped incrementally from
 * scanline to scanline, even-odd span pairing, the top-left fill rule on a
 * subpixel grid, and horizontal bands that can be filled independently.
 *
 * Coordinates: a vertex is snapped to a grid of RAS_SUB steps per pixel,
 * measured from pixel centres, so that the centre of pixel (col, row) is
 * the grid point (col * RAS_SUB, row * RAS_SUB). A centre is covered when
 * it is inside the polygon; a centre exactly on a left or top edge is
 * inside, on a right or bottom edge outside. Edge positions are exact
 * rationals stepped in integers, so a shared edge is the same for both of
 * its polygons and neighbours neither overlap nor leave gaps.
 *
 * The raster knows nothing about shading: it interpolates na attributes
 * linearly in screen space and hands each span to a callback. */
#ifndef SL_RASTER_H
#define SL_RASTER_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include "attr.h"
#include "lim.h"

#define RAS_SUB_BITS LIM_SUB_BITS
#define RAS_SUB LIM_SUB
/* Snapped coordinates are clamped to +-RAS_LIMIT grid steps; lim.h shows
 * that guard-band clipped corners fit and that no edge product overflows. */
#define RAS_LIMIT LIM_COORD_MAX

/* A projected vertex: snapped position and attributes (attr.h). In an
 * input's vertex array they lie ras_input.vstride bytes apart, which may
 * be less than the struct: only the attributes the frame's polygons
 * carry are stored (RAS_VSTRIDE). */
typedef struct ras_vert {
    int32_t x, y;
    float a[ATTR_MAX];
} ras_vert;

/* The bytes apart that vertices carrying na attributes may lie. */
#define RAS_VSTRIDE(na) (offsetof(ras_vert, a) + (size_t)(na) * sizeof(float))

/* A polygon: corners index[first .. first+n-1] into the vertex array, na
 * (at most ATTR_MAX) attributes to interpolate, and a tag handed back with
 * its spans. */
typedef struct ras_poly {
    uint32_t first, n;
    uint32_t tag;
    uint16_t na;
    uint16_t dady;  /* non-zero: its spans carry dady[] (a textured polygon) */
} ras_poly;

/* One frame's worth of polygons over a width x height grid of pixels
 * (samples), cut into bands of band_rows rows. The arrays stay owned by
 * the caller and must outlive the table. */
typedef struct ras_input {
    const ras_vert *verts;  /* vstride bytes apart; a whole ras_vert may be
                             * read at the last one */
    size_t vstride;
    const uint32_t *index;
    const ras_poly *polys;
    size_t npolys;
    int width, height;
    int band_rows;
    const int32_t *rows;    /* per polygon its rows, 2 each as ras_poly_rows
                             * finds them (known to the caller as it made
                             * the polygon), or NULL: the table finds them */
} ras_input;

/* Vertex i of in. */
static inline const ras_vert *ras_vert_at(const ras_input *in, uint32_t i)
{
    return (const ras_vert *)(const void *)((const char *)in->verts + (size_t)i * in->vstride);
}

/* The edge table: for each row the polygons whose first covered row it
 * is, and for each band the polygons that started in an earlier band and
 * reach into it (CSR arrays). Read-only once built. */
typedef struct ras_table {
    ras_input in;
    int nbands;
    size_t *row_start;      /* height + 1 */
    uint32_t *row_polys;
    size_t *carry_start;    /* nbands + 1 */
    uint32_t *carry_polys;
    const int32_t *rows;    /* [first, end) row of each polygon, 2 each:
                             * in.rows, or own_rows */
    int32_t *own_rows;
    int32_t *band_of;       /* the band of each row (height): filing a
                             * polygon divides nothing */
    size_t cap_row_start, cap_row_polys, cap_carry_start, cap_carry_polys, cap_own_rows;
    size_t cap_band_of;
} ras_table;

/* A run of covered pixels x0 <= x < x1 on row y of polygon poly (its
 * index in the input) with that polygon's tag: a[] are
 * the attributes at the centre of pixel x0, da[] their change per pixel
 * and, when the polygon asks (dady), dady[] per row (the polygon's
 * gradient, found from its left edge's step: exact for attributes that
 * are linear over the polygon, as every screen-linear one of a triangle
 * is), for shaders that need both derivatives, such as a texture's level
 * of detail. */
typedef struct ras_span {
    int y, x0, x1;
    uint32_t poly;
    uint32_t tag;
    int na;
    double a[ATTR_MAX];
    double da[ATTR_MAX];
    double dady[ATTR_MAX];
} ras_span;

typedef void (*ras_span_fn)(void *ctx, const ras_span *s);

/* Scratch memory of one band filler (the active edge table). One per
 * thread; it keeps its memory from band to band. */
typedef struct ras_work {
    struct ras_active *act;
    size_t nact, cap_act;
    struct ras_edge *edges;
    size_t nedges, cap_edges;
    uint32_t *order;
    size_t cap_order;
} ras_work;

/* Pixel coordinate p (pixel centres at +0.5) in grid steps from the
 * centre of pixel 0, plus the half step that makes the snap's floor round
 * halves up. */
static inline double ras_grid(double p)
{
    return (p - 0.5) * RAS_SUB + 0.5;
}

/* Snaps pixel coordinate p (pixel centres at +0.5) to the grid, halves
 * rounded up; NaN and out-of-range values are clamped to +-RAS_LIMIT.
 * Inline: every vertex of every frame goes through it. */
static inline int32_t ras_snap(double p)
{
    double t = ras_grid(p);
    int32_t s;
    /* floor(t) <= -RAS_LIMIT exactly when t < 1 - RAS_LIMIT, and floor(t)
     * > RAS_LIMIT when t >= RAS_LIMIT + 1; between them the truncation
     * fits, and is the floor less one below a negative non-integer. */
    if (!(t >= 1.0 - RAS_LIMIT)) return -RAS_LIMIT; /* NaN too */
    if (t >= RAS_LIMIT + 1.0) return RAS_LIMIT;
    s = (int32_t)t;
    return s - ((double)s > t);
}

/* The first pixel centre at or after grid coordinate a: ceil(a / RAS_SUB)
 * for |a| <= RAS_LIMIT (C division truncates towards zero, which is the
 * ceiling for negative a; the divisor is a constant power of two, so this
 * costs shifts). Inline: every face of every frame goes through it. */
static inline int32_t ras_ceil_centre(int32_t a)
{
    return a >= 0 ? (a + RAS_SUB - 1) / RAS_SUB : -(-a / RAS_SUB);
}

/* The first pixel centre at or after grid coordinate a, clamped to
 * [0, n]. Monotonic in a, so the clamped centre of the least (greatest)
 * of several coordinates is the least (greatest) of their clamped
 * centres: a polygon's box can be tested from its corners' centres. */
static inline int ras_centre_in(int32_t a, int n)
{
    int32_t r = ras_ceil_centre(a);
    return r < 0 ? 0 : r > n ? n : (int)r;
}

/* ras_centre_in(ras_snap(p), n) for 0 <= n <= LIM_IMAGE_MAX *
 * LIM_SAMPLES_MAX, found without the snap's clamping and negative path:
 * with t = ras_grid(p) the snap is floor(t), at most 0 (a centre of at
 * most 0) when t < 1 (or NaN), and past the centre n exactly when
 * floor(t) > n * RAS_SUB, t >= n * RAS_SUB + 1, which is within the
 * snap's range; between them it is the truncation of t, positive. Inline:
 * every vertex of every frame goes through it, twice. */
static inline int ras_snap_centre(double p, int n)
{
    double t = ras_grid(p);
    if (!(t >= 1.0)) return 0;
    if (t >= (double)n * RAS_SUB + 1.0) return n;
    return (int)(((uint32_t)t + RAS_SUB - 1) / RAS_SUB);
}

/* The centres c * RAS_SUB with lo <= c * RAS_SUB < hi, clamped to
 * [0, n): the half-open fill rule, so [*c0, *c1) is empty when none is. */
static inline void ras_centres(int32_t lo, int32_t hi, int n, int *c0, int *c1)
{
    *c0 = ras_centre_in(lo, n);
    *c1 = ras_centre_in(hi, n);
}

/* Whether the box of snapped corners [xlo, xhi] x [ylo, yhi] holds a
 * pixel centre of a width x height image under the fill rule (left and
 * top inclusive): a polygon whose box holds none covers nothing. */
static inline int ras_box_holds_centre(int32_t xlo, int32_t xhi, int32_t ylo, int32_t yhi,
                                       int width, int height)
{
    int x0, x1, y0, y1;
    ras_centres(xlo, xhi, width, &x0, &x1);
    ras_centres(ylo, yhi, height, &y0, &y1);
    return x0 < x1 && y0 < y1;
}

/* The rows [rows[0], rows[1]) whose centres lie within polygon p's
 * vertical extent, clamped to the image; empty for fewer than 3 corners,
 * and when no column centre lies within its horizontal extent either:
 * such a polygon covers no pixel centre, so it never enters the edge
 * table (at small sizes most polygons of a fine mesh are like that). */
void ras_poly_rows(const ras_input *in, const ras_poly *p, int32_t *rows);

/* Builds the edge table of in (at most UINT32_MAX polygons). Returns 0,
 * or -1 (out of memory, too many polygons) leaving t empty. */
int ras_table_build(ras_table *t, const ras_input *in);
/* The same into a table built before (or zeroed), whose memory it reuses
 * and grows: frames rendered one after another allocate nothing once the
 * largest has been seen. On failure t holds no polygons but keeps its
 * memory (ras_table_free frees it). */
int ras_table_rebuild(ras_table *t, const ras_input *in);
void ras_table_free(ras_table *t);

void ras_work_init(ras_work *w);
void ras_work_free(ras_work *w);

/* Fills band b (rows b * band_rows up to the next band) and calls fn for
 * every non-empty span in row order. It only reads t, so several bands may
 * be filled at once with one ras_work each. Returns 0, or -1 when w could
 * not grow (out of memory), the band then being incomplete. */
int ras_band(const ras_table *t, int b, ras_work *w, ras_span_fn fn, void *ctx);

/* Whether band b of t has no polygon to fill (none starts in it, none
 * reaches into it from above). */
int ras_band_empty(const ras_table *t, int b);

#endif
