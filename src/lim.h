/* Every limit of the scene format and the pipeline, written once: the
 * loader validates against these, the CLI reads the public ones through
 * scanlit.h, and the raster's fixed-point budget is derived from them. */
#ifndef SL_LIM_H
#define SL_LIM_H

#include <stdint.h>
#include "scanlit.h"

/* The largest image side, in pixels (render.width, render.height). */
#define LIM_IMAGE_MAX SL_MAX_IMAGE_SIZE
/* The most samples per pixel along each axis (render.samples). */
#define LIM_SAMPLES_MAX SL_MAX_SAMPLES
/* The most threads a run or a frame uses. */
#define LIM_THREADS_MAX SL_MAX_THREADS
#define LIM_TEXTURE_MAX 16384 /* the largest texture side, in texels */

/* The most polygons a primitive mesh may have, and its counts
 * (segments, rings, divisions) at most. */
#define LIM_MESH_POLYGONS 4000000
/* The most polygons a frame may draw: its objects' meshes' polygons added
 * up, each object counting its mesh again. */
#define LIM_FRAME_POLYGONS 67108864
/* The most lights a scene may have: each is evaluated at every pixel. */
#define LIM_LIGHTS_MAX 1024
/* How deep includes may nest (a file, the file it includes, ...). */
#define LIM_INCLUDE_DEPTH 32
/* The most bytes deflate makes of one compressed byte (RFC 1951: a
 * 258-byte match in at most two bits, rounded up): a PNG's image data
 * can be no larger than its file times this. */
#define LIM_DEFLATE_RATIO 1032

/* The raster snaps vertices to a grid of 2^LIM_SUB_BITS steps per sample. */
#define LIM_SUB_BITS 8
#define LIM_SUB (1 << LIM_SUB_BITS)

/* Clipping keeps corners within the guard band |x|, |y| <= LIM_GUARD * w. */
#define LIM_GUARD 16

/* Snapped coordinates are clamped to +-LIM_COORD_MAX grid steps. */
#define LIM_COORD_MAX (1 << 29)

/* A C99 compile-time assertion: the array size is -1, an error, when cond
 * is false. */
#define LIM_ASSERT(name, cond) typedef char lim_assert_##name[(cond) ? 1 : -1]

/* The farthest a corner inside the guard band lands from the grid's origin,
 * in grid steps: NDC x in [-G, G] maps to sample (x + 1) / 2 * W on a grid
 * at most W = LIM_IMAGE_MAX * LIM_SAMPLES_MAX samples wide (or high), so to
 * at most (G + 1) / 2 * W; the half-sample offset to the centres and the
 * rounding of the snap add less than one more sample. So guard-band
 * clipped corners are never clamped, which would bend their edges; the
 * float plane test lets a corner overshoot by a few grid steps, far less
 * than the headroom left. */
#define LIM_GUARD_REACH                                                        \
    ((LIM_GUARD + 1LL) * LIM_IMAGE_MAX * LIM_SAMPLES_MAX * LIM_SUB / 2 + LIM_SUB)
LIM_ASSERT(guard_band_fits_snap_range, LIM_GUARD_REACH <= LIM_COORD_MAX);
/* ras_snap returns an int32_t. */
LIM_ASSERT(snap_range_fits_int32, LIM_COORD_MAX <= INT32_MAX);

/* The raster's int64_t edge arithmetic. With |x|, |y| <= C = LIM_COORD_MAX
 * an edge has dy in [0, 2C] and |dx| <= 2C, and the offset of its first
 * row from its upper end is 0 <= off < dy. The largest product is the
 * exact x numerator top.x * dy + off * dx of edge_init, at most
 * C * 2C + 2C * 2C = 6 C^2; its remainder is taken through ei * dy, which
 * is within dy of it, so every product is at most 6 C^2 + 2C as long as
 * the others are smaller: ef * dy < 4 C^2 (ef < dy, edge_less), and
 * dx * LIM_SUB and qi * dy at most 2C * LIM_SUB + 2C, less while
 * LIM_SUB < 3C. The second condition is 6 C^2 + 2C <= INT64_MAX, written
 * so that it cannot overflow itself. */
LIM_ASSERT(edge_products_fit_int64,
           LIM_SUB < 3LL * LIM_COORD_MAX &&
               LIM_COORD_MAX <= (INT64_MAX - 2LL * LIM_COORD_MAX) / 6 / LIM_COORD_MAX);

#endif
