/* Rendering one frame: transform, cull, clip, project, scanline fill and
 * shade (render_). */
#ifndef SL_RENDER_H
#define SL_RENDER_H

#include "image.h"
#include "frame.h"

/* Renders f into out, which it allocates at f->render.width x height with
 * the AOV planes f->render.aovs asks for, filling bands on opt->threads
 * threads (opt may be NULL: one). The pixels do not depend on the number
 * of threads. stats may be NULL. Returns 0, or -1 with err filled (out of
 * memory, cancelled through opt->cancel) and out empty. */
int render_frame(const scn_frame *f, const sl_render_options *opt, img *out,
                 sl_stats *stats, sl_error *err);

#endif
