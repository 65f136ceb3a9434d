/* Rendering one frame: transform, cull, clip, project, scanline fill and
 * shade (render_). */
#ifndef SL_RENDER_H
#define SL_RENDER_H

#include "image.h"
#include "frame.h"

/* Renders f into out, which it allocates at f->render.width x height with
 * the AOV planes f->render.aovs asks for, filling bands on opt->threads
 * threads (opt may be NULL: one), and fills opt->probe but for its stored
 * values when there is one (probe.h). The pixels depend neither on the
 * number of threads nor on the probe. stats may be NULL. Returns 0, or -1
 * with err filled (out of memory, cancelled through opt->cancel, a probe
 * pixel outside the image) and out empty. */
int render_frame(const scn_frame *f, const sl_render_options *opt, img *out,
                 sl_stats *stats, sl_error *err);

/* What a thread that renders frames one after another keeps between
 * them: the geometry, the edge table and one band filler's buffers, grown
 * to the largest frame seen, so that a frame after the first allocates
 * (and faults in) almost nothing; only an object too large for one batch
 * of the geometry has its per-vertex scratch made again each frame
 * (geometry.c, GEO_SCRATCH_KEEP). */
typedef struct render_scratch render_scratch;

/* A new, empty scratch; NULL when out of memory. */
render_scratch *render_scratch_new(void);
void render_scratch_free(render_scratch *rs);
/* Frames rendered in rs are made in parts (parts.h) only when their
 * polygons at once would take more than bytes (render.c's PART_MIN
 * unless set): a small frame's geometry costs little, and parts cost
 * time. Tests set it low to make small frames in parts. */
void render_scratch_parts_min(render_scratch *rs, double bytes);

/* Colour made as 8-bit levels rather than floats: in fmt's encoding
 * (img_levels_row), into buffer (stride bytes a row; the caller's) or,
 * when buffer is NULL, into a buffer of the image's own. For an 8-bit
 * output this needs a quarter of the memory, and the band threads do the
 * conversion. With rows set, the image holds no colour at all: each band
 * hands its n rows from y0 (stride bytes apart) to rows as soon as they
 * are made, band after band in order (so on one band thread), and rows
 * returns 0, or non-zero to stop the frame. */
typedef struct render_levels {
    img_format fmt;
    unsigned char *buffer;
    size_t stride;
    int (*rows)(void *ctx, const img_format *fmt, int width, int height, int y0, int n,
                const unsigned char *levels, size_t stride);
    void *rows_ctx;
} render_levels;

/* Whether frame f rendered with opt (may be NULL) can be made as levels:
 * nothing after the box filter needs its floats (no AOV plane, no probe,
 * no view finished over the whole image). */
bool render_levels_ok(const scn_frame *f, const sl_render_options *opt);

/* render_frame in the memory of rs, which it keeps and grows (NULL: in
 * memory of its own, as render_frame), the colour made as levels when
 * levels is not NULL (an error when render_levels_ok says no). The
 * pixels are the same either way. stats->ms_write is the time spent in
 * levels->rows, which ms_fill leaves out. A frame stopped by rows fails
 * with err saying so: the consumer has the reason. */
int render_frame_in(const scn_frame *f, const sl_render_options *opt, render_scratch *rs,
                    const render_levels *levels, img *out, sl_stats *stats, sl_error *err);

#endif
