/* The attribute layout (attr_): the floats a polygon corner carries through
 * clipping and the raster to the span shaders, named once.
 *
 * A raster vertex, and so a span, holds
 *   a[ATTR_DEPTH]    the depth key (cam_depth_key; smaller is nearer);
 *   a[ATTR_WEIGHT]   the perspective weight q: 1/w when interpolation is
 *                    perspective-correct, else 1;
 *   a[ATTR_CARRIED]  onwards, the attributes of its shading mode, each
 *                    times q, where the mode's layout puts them;
 * so dividing by the interpolated q per pixel gives perspective-correct and
 * screen-linear values alike. Depth and weight are made by the projection:
 * clipping carries only the attributes, unweighted, raster slot
 * ATTR_CARRIED + k being a[k] of a clip vertex. */
#ifndef SL_ATTR_H
#define SL_ATTR_H

#include "frame.h"

enum {
    ATTR_DEPTH = 0,
    ATTR_WEIGHT = 1,
    ATTR_CARRIED = 2,
    /* The floats of each attribute. */
    ATTR_COLOUR_WIDTH = 3,
    ATTR_POS_WIDTH = 3,
    ATTR_NORMAL_WIDTH = 3,
    ATTR_UV_WIDTH = 2,
    /* The most floats a raster vertex carries: a textured Gouraud polygon's
     * depth, weight, the two parts of its colour, uv and normal. */
    ATTR_MAX = ATTR_CARRIED + 2 * ATTR_COLOUR_WIDTH + ATTR_UV_WIDTH + ATTR_NORMAL_WIDTH,
    /* The most floats a clip vertex carries. */
    ATTR_CLIP_MAX = ATTR_MAX - ATTR_CARRIED,
    /* The offset of an attribute a layout does not carry. */
    ATTR_NONE = -1
};

/* Where a shading mode puts each attribute in a raster vertex, and how
 * many floats it carries in all (count, one past the last). */
typedef struct attr_layout {
    int colour;  /* the lit vertex colour: with a texture, the part the
                  * texture colour multiplies (ambient and diffuse) */
    int rest;    /* with a texture, the rest (emission and specular) */
    int pos;     /* the world position */
    int normal;  /* the world normal */
    int uv;      /* texture coordinates, when the polygon is textured */
    int count;
} attr_layout;

/* The layout of mode m, textured or not. Gouraud's colour and Phong's
 * position share floats 2-4: a polygon is lit at its vertices or at its
 * pixels, never both. Flat polygons carry only their depth (their colour
 * and normal are their surface's), and with a texture the weight and uv.
 * Gouraud's normal comes last, so that a polygon may leave it off by
 * carrying only the floats before it. */
static inline const attr_layout *attr_layout_of(shade_mode m, int textured)
{
    static const attr_layout layouts[][2] = {
        /*                 colour     rest       pos        normal     uv         count */
        [SHADE_FLAT]    = {{ATTR_NONE, ATTR_NONE, ATTR_NONE, ATTR_NONE, ATTR_NONE, 1},
                           {ATTR_NONE, ATTR_NONE, ATTR_NONE, ATTR_NONE, 2,         4}},
        [SHADE_GOURAUD] = {{2,         ATTR_NONE, ATTR_NONE, 5,         ATTR_NONE, 8},
                           {2,         5,         ATTR_NONE, 10,        8,         13}},
        [SHADE_PHONG]   = {{ATTR_NONE, ATTR_NONE, 2,         5,         ATTR_NONE, 8},
                           {ATTR_NONE, ATTR_NONE, 2,         5,         8,         10}},
    };
    return &layouts[m][textured != 0];
}
/* The floats of l that clipping carries. */
static inline int attr_clip_count(const attr_layout *l)
{
    return l->count > ATTR_CARRIED ? l->count - ATTR_CARRIED : 0;
}

#endif
