/* Span shaders (shade_): fill one span of a band's colour, depth and
 * normal buffers with flat, Gouraud or Phong shading behind a depth test.
 * A span's attributes are laid out as attr.h says for its mode. */
#ifndef SL_SHADE_H
#define SL_SHADE_H

#include <stdbool.h>
#include "attr.h"
#include "camera.h"
#include "light.h"
#include "raster.h"
#include "frame.h"
#include "vec.h"

/* How the polygons of one tag are shaded. Flat polygons each have their
 * own surface (colour and normal precomputed, flipped when lit as a
 * two-sided back face); smooth ones share one per object and facing.
 * With a texture (textured: the material's, and the polygons carry uv),
 * colour is the part the texture colour multiplies and rest the rest. */
typedef struct shade_surf {
    const material *mat;
    vec3 colour;          /* flat */
    vec3 rest;            /* flat, textured */
    vec3 normal;          /* flat: the unit normal the colour was lit with */
    vec3 centroid;        /* flat: the world point it was lit at */
    shade_mode mode;
    bool flip;            /* phong: light with -N (two-sided back face) */
    bool textured;
} shade_surf;

/* What a probe keeps of the last write to its sample (x, y) of the
 * sample grid: the polygon (its index in the raster input) and surface,
 * and what the shader found there. hit stays false while nothing was
 * drawn there. */
typedef struct shade_probe {
    int x, y;
    bool hit;
    uint32_t poly;
    const shade_surf *surf;
    vec3 colour;          /* the lit colour written */
    vec3 normal;          /* unit, world: what it was lit with (Gouraud:
                           * the interpolated one, which a probed frame
                           * carries) */
    vec3 pos;             /* world: where it was lit, when has_pos (not
                           * Gouraud, which is lit at its vertices) */
    bool has_pos;
    bool textured;
    float u, v, lod;      /* textured */
    vec3 T;               /* textured: the texture colour */
    double z;             /* the depth key */
} shade_probe;

/* The band being shaded: rows y0 .. y0 + rows - 1 of a width-wide sample
 * grid. rgba is RGBA per sample, depth the depth key (+inf where empty),
 * normal the normal AOV or NULL. spans and pixels count what was drawn. */
typedef struct shade_band {
    const shade_surf *surfs;
    const light_env *env;
    const cam_view *cam;  /* the depth view's distances */
    sl_view view;         /* what the samples get (put) */
    int width, y0;
    float *rgba;
    float *depth;
    uint32_t *owner;      /* per sample: 1 + the polygon (ras_span.poly)
                           * whose fragment it holds from this fill, or 0 */
    int *lo, *hi;         /* NULL, or per band row: the columns [lo, hi)
                           * the spans reached (lo >= hi: none) */
    vec3 *normal;
    shade_probe *probe;   /* NULL, or the probe whose sample is in the band */
    long long spans, pixels;
} shade_band;

/* The attributes a polygon of mode m carries, textured or not: its mode's
 * layout, less the normal when only the normal AOV would read it and
 * want_normal says the AOV is not being made. */
attr_layout shade_layout(shade_mode m, bool want_normal, bool textured);

/* The false colour of level of detail lod: blue at level 0 through cyan,
 * green, yellow to red at level 4 and beyond, blended between levels (the
 * lod view, and overdraw's writes - 1). */
vec3 shade_lod_colour(float lod);

/* A ras_span_fn: shades span s into the shade_band ctx with its surface
 * s->tag. Each pixel passing the depth test gets its colour, alpha 1, its
 * depth key and, when asked, its unit normal; the probe's sample, when
 * written, is kept in b->probe. The test passes a fragment nearer than
 * the sample's, or at exactly its depth from a polygon before the one
 * the sample holds from this fill (b->owner): a sample ends with the
 * nearest fragment and, of several at one depth, the first polygon's,
 * whatever order the spans come in. */
void shade_span(void *ctx, const ras_span *s);

#endif
