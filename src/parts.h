/* A frame made in parts (parts_): its geometry made PARTS_FACES faces at
 * a time (geo_part) and each part filled into the frame's depth and
 * levels (band.h) before its slot takes another, so that the geometry
 * alive at once is a few parts', not the frame's. A sample's depth test
 * sees the same fragments in the same order as in a frame made whole,
 * but for polygons of different parts at exactly the same depth, which
 * are taken in the order of their parts. */
#ifndef SL_PARTS_H
#define SL_PARTS_H

#include "band.h"

enum {
    PARTS_FACES = 8192,  /* faces a part holds at most */
    PARTS_SLOTS = 2      /* parts made and not yet wholly filled */
};

/* Makes fc's parts in the slots geo[k] and table[k] (built before or
 * zeroed, kept for the next frame) and fills them on up to threads
 * threads, then fills the bands no part reached with the background.
 * fc has its depth and filled marks; its counters and fc->geo end as a
 * whole frame's would. Returns as band_fill. */
int parts_fill(frame_ctx *fc, geo_frame geo[PARTS_SLOTS], ras_table table[PARTS_SLOTS],
               int threads, band_pool *p);

#endif
