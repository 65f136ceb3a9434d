/* The pixel probe (probe_): what made one pixel of a frame, from what the
 * shaders kept of its sample (shade_probe) and the frame's geometry,
 * filled into the caller's sl_probe. Nothing here decides a pixel. */
#ifndef SL_PROBE_H
#define SL_PROBE_H

#include "frame.h"
#include "geometry.h"
#include "image.h"
#include "shade.h"

/* Aims h at the sample that pixel (p->x, p->y) of an image of r's size
 * with n x n samples a pixel is explained by, and fills p's size and
 * sample fields. Returns 0, or -1 with err naming the image's size when
 * the pixel is outside it (p and h then partly filled). */
int probe_aim(sl_probe *p, const render_settings *r, int n, shade_probe *h,
              sl_error *err);

/* Fills the rest of p but the stored values, once frame f is rendered
 * into out: what h kept, where it came from (g->origin, made with
 * s->want_origin) and the lighting equation's terms there (with s's
 * lights and camera). */
void probe_report(sl_probe *p, const shade_probe *h, const scn_frame *f,
                  const geo_setup *s, const geo_frame *g, const img *out);

/* Fills p's stored values: p->pixel as fmt stores it in PNG and OpenEXR. */
void probe_encode(sl_probe *p, const img_format *fmt);

#endif
