/* Per-frame geometry (geo_): every object's vertices transformed once to
 * world and clip space, faces culled, clipped and projected into the flat
 * arrays the raster reads, with the shading surface of each polygon and,
 * for Gouraud, the lighting equation evaluated once per vertex. */
#ifndef SL_GEOMETRY_H
#define SL_GEOMETRY_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "camera.h"
#include "clip.h"
#include "light.h"
#include "raster.h"
#include "frame.h"
#include "shade.h"

/* What the frame setup needs besides the frame itself. */
typedef struct geo_setup {
    const cam_view *cam;
    const light_env *env;
    int width, height;         /* the sample grid */
    cull_mode cull;
    bool perspective_correct;
    bool want_normal;          /* the normal AOV is being made (or the probe
                                * shows Gouraud's interpolated normal) */
    bool want_origin;          /* fill geo_frame.origin (the probe) */
    int threads;               /* to set the geometry up on (0 or 1: this one) */
} geo_setup;

/* Where a polygon came from: the index of its object in the frame and of
 * its face in the object's mesh. */
typedef struct geo_origin {
    uint32_t object, face;
} geo_origin;

/* The frame's projected geometry: vertices once per mesh vertex that a
 * drawn polygon uses (once per facing for two-sided Gouraud), plus the
 * new corners of clipped polygons; polygon records index them and carry
 * a surface index as their tag. Owns its arrays. */
typedef struct geo_frame {
    unsigned char *verts;      /* ras_verts, vstride bytes apart */
    size_t nverts, cap_verts;  /* vertices; bytes */
    size_t vstride;            /* RAS_VSTRIDE of the most attributes an
                                * object of the frame carries */
    uint32_t *index;
    size_t nindex, cap_index;
    ras_poly *polys;
    size_t npolys, cap_polys;
    int32_t *rows;             /* per polygon its rows (ras_poly_rows), 2 each */
    size_t cap_rows;
    shade_surf *surfs;
    size_t nsurfs, cap_surfs;
    geo_origin *origin;        /* per polygon when want_origin, else unused */
    size_t cap_origin;
    long long faces_in;        /* faces submitted */
    /* scratch of the object being set up, kept for the next (and the
     * next frame, when it is small: GEO_SCRATCH_KEEP) */
    vec3 *P;                   /* world position of each mesh vertex */
    size_t cap_P;
    vec4 *clip;                /* per mesh vertex: clip position */
    size_t cap_clip;
    struct gvert *gv;          /* per mesh vertex drawn: normal, colours... */
    size_t cap_gv;
    struct gside *gs;          /* and the rest, for two-sided or textured
                                * objects (made for batches holding any) */
    size_t cap_gs;
    uint64_t *hot;             /* per mesh vertex: its key (xform.h) */
    size_t cap_hot;
    uint8_t *fcode;            /* per face: what the classifying pass found */
    size_t cap_fcode;
    size_t *obj_v, *obj_f;     /* per object of a batch: its first vertex and
                                * face in the scratch, and one past the last */
    size_t cap_obj_v, cap_obj_f;
    clip_vert *cbuf;           /* a polygon being clipped */
    size_t cap_cbuf;
    struct geo_item *items;    /* the objects of the batch being set up */
    size_t cap_items;
    struct geo_slice *slice;   /* a slice of an object cut into parts, or
                                * NULL until one is */
    long long outside, clipped, culled; /* faces left out, by reason (sl_stats) */
    double ms_vertices, ms_faces; /* the time the two passes took (sl_stats) */
} geo_frame;

/* Builds g from every object of f (an object without a mesh or material,
 * which the frame builder never makes, draws nothing). Returns 0, or -1
 * (out of memory, or more than 2^32 - 1 vertices or corners) leaving g
 * empty. */
int geo_build(geo_frame *g, const scn_frame *f, const geo_setup *s);
/* The same into a geo_frame built before (or zeroed), whose memory it
 * reuses and grows, so that frames rendered one after another allocate
 * nothing once the largest has been seen. On failure g holds no polygons
 * but keeps its memory (geo_free frees it). */
int geo_rebuild(geo_frame *g, const scn_frame *f, const geo_setup *s);
void geo_free(geo_frame *g);

/* A frame made in parts, so that the geometry alive at once is one
 * part's, not the frame's: the frame, its setup (both must outlive the
 * parts) and where the next part starts. The parts hold the frame's
 * polygons in the order geo_rebuild makes them, each from faces of at
 * most part_faces in all: whole objects, or slices of an object that has
 * more (its faces in order, with the vertices they use). */
typedef struct geo_parts {
    const scn_frame *f;
    const geo_setup *s;
    size_t part_faces;
    size_t vstride;
    int at_object;
    uint32_t at_face;
} geo_parts;

/* Starts p at the first part of frame f. */
void geo_begin(geo_parts *p, const scn_frame *f, const geo_setup *s, size_t part_faces);
/* Zeroes g's counters (faces_in, outside, clipped, culled, the times). */
void geo_reset_counts(geo_frame *g);
/* Replaces g's polygons and surfaces (g built before or zeroed) with
 * p's next part, which p then passes; adds to g's counters. Returns 1 (a
 * part made), 0 (none left; g's scratch trimmed as after geo_rebuild) or
 * -1 (out of memory, or past the 32-bit limits), g then holding no
 * polygons. Parts of one p may be made in several geo_frames, one after
 * another. */
int geo_part(geo_frame *g, geo_parts *p);
/* About the most memory geo_rebuild takes for frame f at once, clipping
 * aside: the raster input of every face and the per-vertex scratch of
 * its largest object; its faces into *faces. */
double geo_whole_bytes(const scn_frame *f, const geo_setup *s, size_t *faces);

/* The ras_input over g for a band height of band_rows sample rows. */
ras_input geo_raster_input(const geo_frame *g, const geo_setup *s, int band_rows);

#endif
