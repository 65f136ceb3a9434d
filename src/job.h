/* Rendering jobs' frames (job_): one frame of a job into an image, and
 * the batch runner behind sl_run. The public API (api.c) is a thin layer
 * over these; they call the internals directly. */
#ifndef SL_JOB_H
#define SL_JOB_H

#include <stddef.h>
#include "image.h"
#include "model.h"
#include "render.h"
#include "scanlit.h"

/* What the public handles are. */
struct sl_scene {
    scn_doc *doc;
    size_t bytes;   /* sl_scene_memory */
};

struct sl_image {
    img im;
    img_format fmt;
};

/* When job_render may make the colour as 8-bit levels (render.h) rather
 * than floats: when the frame allows it (render_levels_ok) and the job's
 * PNG depth is 8, or of any depth with any_depth (the caller wants
 * bytes). to says where they go (its fmt is the job's, filled in). */
typedef struct job_levels {
    bool any_depth;
    render_levels to;
} job_levels;

/* Evaluates frame of job of doc and renders it into out, whose encoding
 * becomes the job's render settings, in the memory of rs (render.h; NULL:
 * memory of its own for this frame), as levels when levels (may be NULL)
 * allows: out->im.levels says which it made. opt and stats may be NULL.
 * Returns 0, or -1 with err filled (out of memory, cancelled, a mesh file
 * the job needs could not be loaded) and out empty. */
int job_render(const scn_doc *doc, size_t job, int frame,
               const sl_render_options *opt, render_scratch *rs, const job_levels *levels,
               struct sl_image *out, sl_stats *stats, sl_error *err);

#endif
