/* Transform, cull, clip and project: from scene objects to raster input. */
#include <stdlib.h>
#include <string.h>
#include "array.h"
#include "attr.h"
#include "clip.h"
#include "clock.h"
#include "geometry.h"
#include "mem.h"
#include "pool.h"
#include "xform.h"

/* Each mesh vertex's key (xform.h) is all a face reads of its corners
 * before it is drawn or rejected, in an array of its own (geo_frame.hot),
 * so that the rejection of a face is a few bitwise operations on one word
 * per corner. The classifying pass sets its need bits: bit v on, a drawn
 * polygon uses the vertex in variant v. */

/* The rest of one mesh vertex of the object being set up, made only for
 * the vertices drawn faces use (light_range); its world position, clip
 * position and key are obj_ctx.P, clip and hot, arrays of their own that
 * the vertex pass writes for every vertex, so that it writes 36 bytes a
 * vertex rather than a cache line. */
struct gvert {
    vec3 N;             /* world space, unit */
    vec3 C;             /* Gouraud colour lit with N; textured, the part
                         * the texture multiplies */
    uint32_t rv[2];     /* its raster vertex per variant, NO_VERT until made */
    unsigned char lit;  /* bit v: colour v computed; NORMAL_MADE: N */
};
typedef struct gvert gvert;

/* What a vertex of a two-sided or textured object has besides its gvert,
 * in an array that exists only for batches holding such objects (most
 * meshes are neither, and their vertices then take half the room): the
 * colour lit with -N, and textured, the rest of each colour that the
 * texture does not multiply. */
struct gside {
    vec3 C1;
    vec3 R[2];
};
typedef struct gside gside;

#define NO_VERT UINT32_MAX
#define NORMAL_MADE 4u

/* What the classifying pass found of a face (geo_frame.fcode): left out,
 * and why (the counter it goes to), or drawn, and how. */
enum {
    FACE_SKIP = 0,      /* fewer than 3 corners, or covering no sample centre */
    FACE_OUTSIDE = 1,   /* beside the view or behind the camera */
    FACE_NEAR_FAR = 2,  /* nearer than near or beyond far */
    FACE_CULLED = 3,
    FACE_DRAW = 4,      /* drawn; with these bits: */
    FACE_FLIP = 8,      /* lit from its back (two-sided, seen from behind) */
    FACE_CUT = 16       /* needing clipping */
};

/* Objects are set up in batches of at most this many vertices (or one
 * larger object): a batch's per-vertex scratch (about 110 bytes a vertex)
 * is alive at once, so that its passes can run on threads across small
 * objects, and pieces of GEO_GRAIN vertices or faces keep two threads
 * busy on a batch. */
enum { GEO_BATCH_VERTS = 16384, GEO_GRAIN = 4096 };

/* The most per-vertex scratch kept from one frame for the next: a batch
 * of GEO_BATCH_VERTS takes under 2 MiB. Only an object larger than a
 * batch makes more, and then its scratch (tens of megabytes for a mesh
 * of a million faces) would sit unused beside the frame's raster input
 * while the bands fill, so it is freed once the faces are emitted; the
 * next frame allocates it again, a small cost beside such a mesh's. */
#define GEO_SCRATCH_KEEP ((size_t)4 << 20)

/* The object being set up; its scratch memory is the frame's (g->P, gv,
 * hot, fcode and cbuf), its part of the batch's, reused across batches
 * and frames. */
typedef struct obj_ctx {
    const geo_setup *s;
    const scn_object *o;
    geo_origin origin;  /* of the face being emitted */
    uint32_t face0;     /* its mesh's face 0 in the frame's object (a slice) */
    const material *mat;
    shade_mode mode;
    bool textured;      /* its material has a texture and its mesh uvs */
    attr_layout lay;    /* what its polygons carry */
    int64_t surf[2];    /* smooth surface per facing, -1 until made */
    vec3 *P;            /* g->P, clip, gv, gs and hot while the object is set
                         * up (gs NULL when the object needs none) */
    vec4 *clip;
    gvert *gv;
    gside *gs;
    uint64_t *hot;
    uint8_t *fcode;     /* per face, the classifying pass's FACE_* */
    geo_frame *g;
    double half_w, half_h; /* half the sample grid's size */
} obj_ctx;

/* Room for n vertices vstride bytes apart, and a whole ras_vert past
 * the last one's start (ras_input.verts); NULL when out of memory or
 * when the size does not fit. */
static unsigned char *verts_reserve(geo_frame *g, size_t n)
{
    unsigned char *v;
    if (n > (SIZE_MAX - sizeof(ras_vert)) / g->vstride) return NULL;
    v = arr_grow(g->verts, &g->cap_verts, n * g->vstride + sizeof(ras_vert), 1);
    if (v) g->verts = v;
    return v;
}

/* What a part or a batch holds: its faces, their corners, a bound on
 * the vertices they use and the objects they belong to. */
typedef struct geo_count {
    size_t faces, corners, verts, objects;
} geo_count;

/* Reserves the upper bounds a part of count c can reach without
 * clipping: one polygon per face, its corners, a vertex per mesh vertex,
 * two smooth surfaces per object. */
static int reserve_part(geo_frame *g, const geo_count *c)
{
    void *tmp;
    return !verts_reserve(g, c->verts + 1) ||
           ARR_RESERVE(g->index, g->cap_index, c->corners + 1, tmp) ||
           ARR_RESERVE(g->polys, g->cap_polys, c->faces + 1, tmp) ||
           ARR_RESERVE(g->rows, g->cap_rows, 2 * c->faces + 2, tmp) ||
           ARR_RESERVE(g->surfs, g->cap_surfs, 2 * c->objects + 1, tmp) ? -1 : 0;
}

/* Transforms vertices [lo, hi) of the object: world and clip position
 * and key (the rest of a vertex is set up by light_range, for the
 * vertices drawn faces use). */
static void transform_range(obj_ctx *oc, uint32_t lo, uint32_t hi)
{
    xf_setup x;
    x.model = &oc->o->model;
    x.view_proj = &oc->s->cam->view_proj;
    x.width = oc->s->width;
    x.height = oc->s->height;
    xf_vertices(&x, XF_BEST, oc->o->mesh->pos + lo, hi - lo, oc->P + lo, oc->clip + lo,
                oc->hot + lo);
}

/* The unit world normal of vertex vi, made the first time a drawn
 * polygon needs it: at small sizes most vertices of a fine mesh are
 * never drawn. */
static inline vec3 vertex_normal(const obj_ctx *oc, uint32_t vi)
{
    gvert *v = &oc->gv[vi];
    const mesh *m = oc->o->mesh;
    if (!(v->lit & NORMAL_MADE)) {
        v->N = m->nrm ? v3_norm(m3_apply(&oc->o->normal, m->nrm[vi])) : v3(0, 0, 0);
        v->lit |= NORMAL_MADE;
    }
    return v->N;
}

/* Where vertex vi's colour lit with N (variant 0) or -N (1) is kept. */
static inline vec3 *colour_slot(const obj_ctx *oc, uint32_t vi, int variant)
{
    return variant ? &oc->gs[vi].C1 : &oc->gv[vi].C;
}

/* The Gouraud colour of vertex vi lit with N (variant 0) or -N (1),
 * evaluated the first time a drawn polygon needs it. */
static inline vec3 vertex_colour(const obj_ctx *oc, uint32_t vi, int variant)
{
    gvert *v = &oc->gv[vi];
    vec3 *c = colour_slot(oc, vi, variant);
    if (!(v->lit & (1u << variant))) {
        vec3 N = variant ? v3_neg(vertex_normal(oc, vi)) : vertex_normal(oc, vi);
        if (oc->textured)
            light_shade_split(oc->s->env, oc->mat, oc->P[vi], N, c, &oc->gs[vi].R[variant]);
        else
            *c = light_shade(oc->s->env, oc->mat, oc->P[vi], N);
        v->lit |= (unsigned char)(1u << variant);
    }
    return *c;
}

/* Stores v as the attribute at raster slot at into the carried floats a[]
 * (a[k] is slot ATTR_CARRIED + k, attr.h), unless the layout does not
 * carry it. */
static void carry3(float *a, int at, vec3 v)
{
    if (at == ATTR_NONE) return;
    a += at - ATTR_CARRIED;
    a[0] = v.x;
    a[1] = v.y;
    a[2] = v.z;
}

/* The attributes the object's layout carries for vertex vi lit with N
 * (variant 0) or -N (1), into a[]. */
static void carry(const obj_ctx *oc, uint32_t vi, int variant, float *a)
{
    const attr_layout *l = &oc->lay;
    vec3 N = vertex_normal(oc, vi);
    if (l->colour != ATTR_NONE) carry3(a, l->colour, vertex_colour(oc, vi, variant));
    if (l->rest != ATTR_NONE) carry3(a, l->rest, oc->gs[vi].R[variant]);
    carry3(a, l->pos, oc->P[vi]);
    carry3(a, l->normal, variant ? v3_neg(N) : N);
    if (l->uv != ATTR_NONE) {
        vec2 uv = oc->o->mesh->uv[vi];
        a[l->uv - ATTR_CARRIED] = uv.u;
        a[l->uv - ATTR_CARRIED + 1] = uv.v;
    }
}

/* Makes *r the raster vertex of clip position c: its screen position
 * snapped to the raster's grid, depth key, and the carried attributes
 * a[], weighted for perspective-correct interpolation. */
static void project(const obj_ctx *oc, vec4 c, const float *a, ras_vert *r)
{
    const geo_setup *s = oc->s;
    double iw = 1.0 / c.w, x, y;
    float q = s->perspective_correct ? (float)iw : 1.0f;
    int k;
    memset(r, 0, oc->g->vstride);
    xf_screen(c, iw, oc->half_w, oc->half_h, &x, &y);
    r->x = ras_snap(x);
    r->y = ras_snap(y);
    r->a[ATTR_DEPTH] = cam_depth_key(s->cam, c);
    r->a[ATTR_WEIGHT] = q;
    for (k = ATTR_CARRIED; k < oc->lay.count; k++) r->a[k] = a[k - ATTR_CARRIED] * q;
}

/* Appends the raster vertex of clip position c carrying a[] (project);
 * returns its index, or -1 when out of memory or when the index would
 * not fit the 32-bit corner indices. */
static int64_t push_vert(geo_frame *g, const obj_ctx *oc, vec4 c, const float *a)
{
    if (g->nverts >= NO_VERT || !verts_reserve(g, g->nverts + 1)) return -1;
    project(oc, c, a, (ras_vert *)(void *)(g->verts + g->nverts * g->vstride));
    return (int64_t)g->nverts++;
}

/* Which variant of its vertices a polygon lit flipped or not uses: only
 * Gouraud bakes the flip into them (colour and normal); flat and Phong
 * flip in their surface. */
static int variant(const obj_ctx *oc, int flip)
{
    return oc->mode == SHADE_GOURAUD ? flip : 0;
}

/* The raster vertex of mesh vertex vi in variant var, made on first use. */
static int64_t vertex_rv(geo_frame *g, obj_ctx *oc, uint32_t vi, int var)
{
    gvert *v = &oc->gv[vi];
    if (v->rv[var] == NO_VERT) {
        float a[ATTR_CLIP_MAX];
        int64_t r;
        carry(oc, vi, var, a);
        if ((r = push_vert(g, oc, oc->clip[vi], a)) < 0) return -1;
        v->rv[var] = (uint32_t)r;
    }
    return v->rv[var];
}

/* The surface of a polygon: its own for flat shading (lit once at the
 * centroid with unit normal n, negated when flipped), else the object's
 * shared one for this facing. Returns its index, or -1 (out of memory). */
static int64_t face_surface(geo_frame *g, obj_ctx *oc, int flip, vec3 cen, vec3 n)
{
    shade_surf sf, *all;
    if (oc->mode != SHADE_FLAT && oc->surf[flip] >= 0) return oc->surf[flip];
    all = arr_grow(g->surfs, &g->cap_surfs, g->nsurfs + 1, sizeof *all);
    if (!all) return -1;
    g->surfs = all;
    memset(&sf, 0, sizeof sf);
    sf.mat = oc->mat;
    sf.mode = oc->mode;
    sf.flip = flip != 0;
    sf.textured = oc->textured;
    if (oc->mode == SHADE_FLAT) {
        sf.normal = flip ? v3_neg(n) : n;
        sf.centroid = cen;
        if (oc->textured)
            light_shade_split(oc->s->env, oc->mat, cen, sf.normal, &sf.colour, &sf.rest);
        else
            sf.colour = light_shade(oc->s->env, oc->mat, cen, sf.normal);
    }
    g->surfs[g->nsurfs] = sf;
    if (oc->mode != SHADE_FLAT) oc->surf[flip] = (int64_t)g->nsurfs;
    return (int64_t)g->nsurfs++;
}

/* Makes room for need corner indices; -1 when out of memory. */
static int reserve_index(geo_frame *g, size_t need)
{
    uint32_t *ix = arr_grow(g->index, &g->cap_index, need, sizeof *ix);
    if (!ix) return -1;
    g->index = ix;
    return 0;
}

/* Appends the polygon of corners index[first .. first+n-1] of the face
 * being emitted, and its origin when asked; -1 when out of memory or past
 * the 32-bit corner offsets. Textured polygons ask for row gradients. Its
 * rows are the caller's to fill. */
static inline int push_poly(geo_frame *g, const obj_ctx *oc, size_t first, size_t n,
                            int64_t tag)
{
    ras_poly *p = arr_grow(g->polys, &g->cap_polys, g->npolys + 1, sizeof *p);
    void *tmp;
    if (!p || first + n > UINT32_MAX) return -1;
    g->polys = p;
    if (ARR_RESERVE(g->rows, g->cap_rows, 2 * g->npolys + 2, tmp)) return -1;
    if (oc->s->want_origin) {
        if (ARR_RESERVE(g->origin, g->cap_origin, g->npolys + 1, tmp)) return -1;
        g->origin[g->npolys] = oc->origin;
    }
    p = &g->polys[g->npolys++];
    p->first = (uint32_t)first;
    p->n = (uint32_t)n;
    p->tag = (uint32_t)tag;
    p->na = (uint16_t)oc->lay.count;
    p->dady = (uint16_t)oc->textured;
    return 0;
}

/* A polygon needing no clipping: its corners are the shared per-vertex
 * raster vertices. */
static int emit_direct(geo_frame *g, obj_ctx *oc, const uint32_t *idx, uint32_t n,
                       int flip, int64_t tag)
{
    size_t first = g->nindex;
    int var = variant(oc, flip);
    int32_t y0 = INT32_MAX, y1 = INT32_MIN, *rows;
    uint32_t i, *corner;
    if (reserve_index(g, first + n)) return -1;
    corner = g->index + first; /* making vertices does not move it */
    for (i = 0; i < n; i++) {
        int64_t r = vertex_rv(g, oc, idx[i], var);
        int32_t cy = xf_key_cy(oc->hot[idx[i]]);
        if (r < 0) return -1;
        corner[i] = (uint32_t)r;
        y0 = cy < y0 ? cy : y0;
        y1 = cy > y1 ? cy : y1;
    }
    g->nindex = first + n;
    if (push_poly(g, oc, first, n, tag)) return -1;
    /* the rows ras_poly_rows would find: its box holds a centre (the
     * face was classified drawn), and the corners' clamped centres bound
     * it as the box's do */
    rows = g->rows + 2 * (g->npolys - 1);
    rows[0] = y0;
    rows[1] = y1;
    return 0;
}

/* A polygon crossing the near or far plane or the guard band: clipped in
 * homogeneous space, its corners (all of them, for simplicity) appended as
 * new raster vertices. */
static int emit_clipped(geo_frame *g, obj_ctx *oc, const uint32_t *idx, uint32_t n,
                        int flip, int64_t tag)
{
    size_t cap = CLIP_CAP((size_t)n), first;
    clip_vert *in, *out;
    void *tmp;
    int var = variant(oc, flip), m, j;
    uint32_t i;
    ras_input rin;
    if (ARR_RESERVE(g->cbuf, g->cap_cbuf, 3 * cap, tmp)) return -1;
    in = g->cbuf;
    out = in + cap;
    for (i = 0; i < n; i++) {
        in[i].pos = oc->clip[idx[i]];
        carry(oc, idx[i], var, in[i].a);
    }
    m = clip_polygon(in, (int)n, attr_clip_count(&oc->lay), out, out + cap);
    if (m < 3) {
        g->clipped++;
        return 0;
    }
    first = g->nindex;
    if (reserve_index(g, first + (size_t)m)) return -1;
    memset(&rin, 0, sizeof rin);
    rin.width = oc->s->width;
    rin.height = oc->s->height;
    for (j = 0; j < m; j++) {
        int64_t r = push_vert(g, oc, out[j].pos, out[j].a);
        if (r < 0) return -1;
        g->index[g->nindex++] = (uint32_t)r;
    }
    rin.verts = (const ras_vert *)(const void *)g->verts;
    rin.vstride = g->vstride;
    rin.index = g->index;
    if (push_poly(g, oc, first, (size_t)m, tag)) return -1;
    ras_poly_rows(&rin, &g->polys[g->npolys - 1], g->rows + 2 * (g->npolys - 1));
    return 0;
}

/* The FACE_* of a face wholly outside one plane of the view (its
 * corners' common outcode bits all), by the reason a frame that shows
 * nothing gives: beside the view, or behind a perspective camera (every
 * corner at w <= 0, which also puts it outside the near plane), else
 * nearer than near or beyond far. */
static unsigned outside_code(const obj_ctx *oc, const uint32_t *idx, uint32_t n, unsigned all)
{
    uint32_t i;
    int behind = 1;
    for (i = 0; i < n && behind && !(all & CLIP_SIDES); i++)
        behind = oc->clip[idx[i]].w <= 0.0f;
    return behind ? FACE_OUTSIDE : FACE_NEAR_FAR;
}

/* The centroid *cen and the Newell normal *nrm of a face of n corners. The
 * normal is the mesh's (mesh_newell), summed in double from the first
 * corner because a float sum of world coordinates cancels far from the
 * origin: against such a float sum it decides the facing differently only
 * for faces seen almost exactly edge-on, and changes a flat normal in its
 * last bits. */
static inline void face_frame_n(const vec3 *P, const uint32_t *idx, uint32_t n, vec3 *cen,
                                vec3 *nrm)
{
    vec3 c = v3(0, 0, 0);
    uint32_t i;
    for (i = 0; i < n; i++) c = v3_add(c, P[idx[i]]);
    *nrm = mesh_newell(P, idx, n);
    *cen = v3_scale(c, 1.0f / (float)n);
}

/* face_frame_n, made for a constant 3 when the face is a triangle (most
 * faces of a mesh file are), which unrolls the centroid's sum. */
static void face_frame(const obj_ctx *oc, const uint32_t *idx, uint32_t n, vec3 *cen, vec3 *nrm)
{
    if (n == 3) face_frame_n(oc->P, idx, 3, cen, nrm);
    else face_frame_n(oc->P, idx, n, cen, nrm);
}

/* Classifies the face of n corners idx of the object, whose keys are
 * hot: rejected, culled or drawn (FACE_*).
 * The facing test is the sign of the world-space Newell normal against
 * the direction to the viewer, which stays right for faces crossing the
 * near plane. Reads only the object's vertices: faces can be classified
 * on threads. */
static unsigned classify_face(const obj_ctx *oc, const uint64_t *hot, const uint32_t *idx,
                              uint32_t n)
{
    uint64_t k0, k1, k2, all, any, diff;
    uint32_t i;
    vec3 nrm, cen;
    int front;
    if (n < 3) return FACE_SKIP;
    /* The outcodes, and whether the box of the corners' sample centres
     * is empty: the box of the corners holds a centre when this one is
     * not, which it is when every corner has the same column centre or
     * the same row centre. At small sizes most faces of a fine mesh are
     * rejected so, costing nothing more (the box of a face needing
     * clipping is not looked at). The first three corners are unrolled:
     * most faces are triangles or quadrilaterals. */
    k0 = hot[idx[0]];
    k1 = hot[idx[1]];
    k2 = hot[idx[2]];
    all = k0 & k1 & k2;
    any = k0 | k1 | k2;
    diff = (k1 ^ k0) | (k2 ^ k0);
    for (i = 3; i < n; i++) {
        uint64_t k = hot[idx[i]];
        all &= k;
        any |= k;
        diff |= k ^ k0;
    }
    if (xf_key_out(all) & CLIP_VIEW) return outside_code(oc, idx, n, xf_key_out(all));
    if (!(xf_key_out(any) & CLIP_CUT) && (!(diff & XF_KEY_XMASK) || !(diff & XF_KEY_YMASK)))
        return FACE_SKIP;
    face_frame(oc, idx, n, &cen, &nrm);
    front = v3_dot(nrm, cam_toward_viewer(oc->s->cam, cen)) > 0.0f;
    if ((oc->s->cull == CULL_BACK && !front) || (oc->s->cull == CULL_FRONT && front))
        return FACE_CULLED;
    return FACE_DRAW | (!front && oc->mat->two_sided ? FACE_FLIP : 0u) |
           (xf_key_out(any) & CLIP_CUT ? FACE_CUT : 0u);
}

/* Classifies faces [lo, hi) of the object into oc->fcode. */
static void classify_range(obj_ctx *oc, uint32_t lo, uint32_t hi)
{
    /* locals, which the stores of the codes (bytes, which may alias
     * anything) cannot change */
    const mesh *m = oc->o->mesh;
    const uint32_t *index = m->index;
    const uint64_t *hot = oc->hot;
    uint8_t *fcode = oc->fcode;
    uint32_t f, a = mesh_first(m, lo), b;
    for (f = lo; f < hi; f++, a = b) {
        b = mesh_first(m, f + 1);
        fcode[f] = (uint8_t)classify_face(oc, hot, index + a, b - a);
    }
}

/* The first face from f on, before n, that the classifying pass did not
 * skip: FACE_SKIP is 0, so a word of 8 skipped faces is passed over at
 * once (at small sizes most faces of a fine mesh are skipped). */
static uint32_t next_face(const uint8_t *fcode, uint32_t f, uint32_t n)
{
    uint64_t w;
    while (f < n && fcode[f] == FACE_SKIP) {
        if (f + 8 <= n && (memcpy(&w, fcode + f, sizeof w), w == 0)) f += 8;
        else f++;
    }
    return f;
}

/* Marks the corners of the object's drawn faces with the variant they
 * are drawn in, for light_range. */
static void mark_needed(obj_ctx *oc)
{
    const mesh *m = oc->o->mesh;
    const uint32_t *index = m->index;
    const uint8_t *fcode = oc->fcode;
    uint64_t *hot = oc->hot;
    uint32_t f, i, n = oc->o->mesh->nfaces;
    for (f = next_face(fcode, 0, n); f < n; f = next_face(fcode, f + 1, n)) {
        unsigned code = fcode[f];
        if (code & FACE_DRAW) {
            uint64_t bit = (uint64_t)1 << (XF_KEY_NEED + variant(oc, (code & FACE_FLIP) != 0));
            uint32_t end = mesh_first(m, f + 1);
            for (i = mesh_first(m, f); i < end; i++) hot[index[i]] |= bit;
        }
    }
}

/* Colours waiting to be lit four at a time (light_shade4): each one's
 * vertex, variant, point and normal. */
typedef struct colour_batch {
    int n;
    uint32_t vi[4];
    int var[4];
    vec3 P[4], N[4];
} colour_batch;

/* Lights the batch's colours into their vertices. */
static void colour_flush(const obj_ctx *oc, colour_batch *q)
{
    vec3 mul[4], rest[4];
    int k;
    if (q->n == 0) return;
    light_shade4(oc->s->env, oc->mat, q->n, q->P, q->N, mul, oc->textured ? rest : NULL);
    for (k = 0; k < q->n; k++) {
        uint32_t vi = q->vi[k];
        *colour_slot(oc, vi, q->var[k]) = mul[k];
        if (oc->textured) oc->gs[vi].R[q->var[k]] = rest[k];
        oc->gv[vi].lit |= (unsigned char)(1u << q->var[k]);
    }
    q->n = 0;
}

/* Sets up the vertices [lo, hi) of the object that drawn faces use: no
 * raster vertex yet, the unit normal and, when the object's polygons
 * carry a lit colour, the colours, four at a time. Each vertex's own, so
 * vertices can be lit on threads before the faces are emitted in order. */
static void light_range(obj_ctx *oc, uint32_t lo, uint32_t hi)
{
    colour_batch q;
    uint32_t i;
    int v;
    q.n = 0;
    for (i = lo; i < hi; i++) {
        unsigned need = (unsigned)(oc->hot[i] >> XF_KEY_NEED);
        gvert *gv = &oc->gv[i];
        vec3 N;
        if (!need) continue;
        gv->rv[0] = gv->rv[1] = NO_VERT;
        gv->lit = 0;
        N = vertex_normal(oc, i);
        for (v = 0; v < 2 && oc->lay.colour != ATTR_NONE; v++) {
            if (!(need & (1u << v))) continue;
            q.vi[q.n] = i;
            q.var[q.n] = v;
            q.P[q.n] = oc->P[i];
            q.N[q.n] = v ? v3_neg(N) : N;
            if (++q.n == 4) colour_flush(oc, &q);
        }
    }
    colour_flush(oc, &q);
}

/* Emits face f of the object as the classifying pass found it (not
 * skipped, next_face): counted
 * when left out, else lit (flat: its surface, at its centroid), clipped
 * when it must be and appended. */
static int emit_face(geo_frame *g, obj_ctx *oc, uint32_t f)
{
    const mesh *m = oc->o->mesh;
    const uint32_t *idx;
    unsigned code = oc->fcode[f];
    uint32_t n;
    vec3 nrm, cen;
    int flip;
    int64_t tag;
    if (!(code & FACE_DRAW)) {
        if (code == FACE_OUTSIDE) g->outside++;
        else if (code == FACE_NEAR_FAR) g->clipped++;
        else g->culled++;
        return 0;
    }
    idx = m->index + mesh_first(m, f);
    n = mesh_first(m, f + 1) - mesh_first(m, f);
    nrm = cen = v3(0, 0, 0);
    oc->origin.face = oc->face0 + f;
    flip = (code & FACE_FLIP) != 0;
    if (oc->mode == SHADE_FLAT) face_frame(oc, idx, n, &cen, &nrm);
    tag = face_surface(g, oc, flip, cen, v3_norm(nrm));
    if (tag < 0) return -1;
    return code & FACE_CUT ? emit_clipped(g, oc, idx, n, flip, tag)
                           : emit_direct(g, oc, idx, n, flip, tag);
}

/* The shading of object o: a mesh without normals is shaded flat, smooth
 * shading having nothing to interpolate. */
static shade_mode object_mode(const scn_object *o)
{
    return o->mesh->nrm ? o->shading : SHADE_FLAT;
}

/* Whether object o is textured: its material has a texture, its mesh uvs. */
static bool object_textured(const scn_object *o)
{
    return o->mat->texture && o->mesh->uv;
}

/* Whether object o's vertices need a gside: two-sided or textured. */
static bool object_sided(const scn_object *o)
{
    return o->mat->two_sided || object_textured(o);
}

/* What object o's polygons carry. */
static attr_layout object_layout(const scn_object *o, const geo_setup *s)
{
    return shade_layout(object_mode(o), s->want_normal, object_textured(o));
}

/* One object of a batch: the frame's own, or a slice of one (geo_slice),
 * and where its polygons come from. */
typedef struct geo_item {
    const scn_object *o;
    uint32_t object;    /* its index in the frame */
    uint32_t face0;     /* its mesh's face 0 in the frame object's mesh */
} geo_item;

/* A slice of an object with more faces than a part holds: faces [f0, f1)
 * of its mesh with the vertices they use, gathered into a mesh of their
 * own in the order the faces first use them, so that the slice's scratch
 * is as large as the slice however its mesh orders its vertices. The
 * arrays are kept for the next slice. */
typedef struct geo_slice {
    mesh m;
    scn_object o;           /* the object, with m as its mesh */
    uint32_t *map;          /* per vertex of the mesh from the slice's
                             * least: its slice vertex + 1, or 0 */
    size_t cap_map;
    uint32_t *from;         /* per slice vertex: its mesh vertex */
    vec3 *pos, *nrm;
    vec2 *uv;
    uint32_t *start, *index;
    size_t cap_from, cap_pos, cap_nrm, cap_uv, cap_start, cap_index;
} geo_slice;

/* Points oc at item it, the batch's scratch from vertex offset v and face
 * offset fo: its material, shading and layout. */
static void object_ctx(obj_ctx *oc, const geo_item *it, size_t v, size_t fo)
{
    const scn_object *o = it->o;
    geo_frame *g = oc->g;
    oc->o = o;
    oc->origin.object = it->object;
    oc->face0 = it->face0;
    oc->mat = o->mat;
    oc->mode = object_mode(o);
    oc->textured = object_textured(o);
    oc->lay = object_layout(o, oc->s);
    oc->surf[0] = oc->surf[1] = -1;
    oc->P = g->P + v;
    oc->clip = g->clip + v;
    oc->gv = g->gv + v;
    oc->gs = object_sided(o) ? g->gs + v : NULL;
    oc->hot = g->hot + v;
    oc->fcode = g->fcode + fo;
}

/* Whether object o is drawn: the frame builder always gives an object a
 * mesh and a material. */
static int drawn(const scn_object *o)
{
    return o->mesh && o->mat;
}

/* A pass over a batch of n items: run on pieces of the batch's vertices
 * (faces when faces is set), the offsets of its items' vertices and
 * faces in g->obj_v and g->obj_f. */
typedef struct geo_pass {
    obj_ctx base;
    const geo_item *items;
    int n;
    int faces;
    void (*run)(obj_ctx *oc, uint32_t lo, uint32_t hi);
} geo_pass;

/* Runs the pass on the batch's items [lo, hi), item by item. */
static void pass_piece(void *ctx, size_t lo, size_t hi)
{
    const geo_pass *p = ctx;
    const geo_frame *g = p->base.g;
    const size_t *off = p->faces ? g->obj_f : g->obj_v;
    obj_ctx oc = p->base;
    int i;
    for (i = 0; i < p->n && lo < hi; i++) {
        size_t a = off[i], b = off[i + 1];
        if (b <= lo || !drawn(p->items[i].o)) continue;
        if (b > hi) b = hi;
        object_ctx(&oc, &p->items[i], g->obj_v[i], g->obj_f[i]);
        p->run(&oc, (uint32_t)(lo - a), (uint32_t)(b - a));
        lo = b;
    }
}

/* Runs run over every vertex (faces: face) of the batch, on threads. */
static void run_pass(obj_ctx *oc, const geo_item *items, int n, int faces,
                     void (*run)(obj_ctx *, uint32_t, uint32_t))
{
    geo_pass p;
    const size_t *off = faces ? oc->g->obj_f : oc->g->obj_v;
    p.base = *oc;
    p.items = items;
    p.n = n;
    p.faces = faces;
    p.run = run;
    pool_for(oc->s->threads, off[n], GEO_GRAIN, pass_piece, &p);
}

/* Sets up the batch's n items: the offsets of their vertices and faces
 * in the batch's scratch, reserved. Returns 0, or -1 (out of memory). */
static int batch_reserve(geo_frame *g, const geo_item *items, int n)
{
    size_t v = 0, fo = 0;
    void *tmp;
    int i, side = 0;
    if (ARR_RESERVE(g->obj_v, g->cap_obj_v, (size_t)n + 1, tmp) ||
        ARR_RESERVE(g->obj_f, g->cap_obj_f, (size_t)n + 1, tmp))
        return -1;
    for (i = 0; i < n; i++) {
        const scn_object *o = items[i].o;
        g->obj_v[i] = v;
        g->obj_f[i] = fo;
        if (!drawn(o)) continue;
        v += o->mesh->nverts;
        fo += o->mesh->nfaces;
        side |= object_sided(o);
    }
    g->obj_v[n] = v;
    g->obj_f[n] = fo;
    if (side && ARR_RESERVE(g->gs, g->cap_gs, v + 1, tmp)) return -1;
    return ARR_RESERVE(g->gv, g->cap_gv, v + 1, tmp) ||
           ARR_RESERVE(g->clip, g->cap_clip, v + 1, tmp) ||
           ARR_RESERVE(g->hot, g->cap_hot, v + 1, tmp) ||
           ARR_RESERVE(g->P, g->cap_P, v + 1, tmp) ||
           ARR_RESERVE(g->fcode, g->cap_fcode, fo + 1, tmp) ? -1 : 0;
}

/* Sets up and emits the batch's n items: vertices transformed, faces
 * classified and the vertices they need lit, on threads; then, on this
 * thread and in order, every face emitted. */
static int emit_batch(geo_frame *g, obj_ctx *oc, const geo_item *items, int n)
{
    double t0 = clk_ms(), t1;
    uint32_t k, nf;
    int i;
    if (batch_reserve(g, items, n)) return -1;
    run_pass(oc, items, n, 0, transform_range);
    t1 = clk_ms();
    g->ms_vertices += t1 - t0;
    run_pass(oc, items, n, 1, classify_range);
    for (i = 0; i < n; i++)
        if (drawn(items[i].o)) {
            object_ctx(oc, &items[i], g->obj_v[i], g->obj_f[i]);
            mark_needed(oc);
        }
    run_pass(oc, items, n, 0, light_range);
    for (i = 0; i < n; i++) {
        if (!drawn(items[i].o)) continue;
        object_ctx(oc, &items[i], g->obj_v[i], g->obj_f[i]);
        nf = oc->o->mesh->nfaces;
        for (k = next_face(oc->fcode, 0, nf); k < nf; k = next_face(oc->fcode, k + 1, nf))
            if (emit_face(g, oc, k)) return -1;
    }
    g->ms_faces += clk_ms() - t1;
    return 0;
}

/* The least and one past the greatest vertex the nc corners idx use. */
static void corner_span(const uint32_t *idx, uint32_t nc, uint32_t *lo, uint32_t *hi)
{
    uint32_t a = UINT32_MAX, b = 0, c;
    for (c = 0; c < nc; c++) {
        a = idx[c] < a ? idx[c] : a;
        b = idx[c] > b ? idx[c] : b;
    }
    *lo = nc ? a : 0;
    *hi = nc ? b + 1 : 0;
}

/* Makes g's slice faces [f0, f1) of object o (geo_slice). Returns 0, or
 * -1 (out of memory) with the slice's arrays kept. */
static int slice_make(geo_frame *g, const scn_object *o, uint32_t f0, uint32_t f1)
{
    const mesh *m = o->mesh;
    uint32_t c0 = mesh_first(m, f0), nc = mesh_first(m, f1) - c0, nv = 0, c, k, lo, hi;
    size_t most = nc < m->nverts ? nc : m->nverts;
    geo_slice *sl = g->slice;
    void *tmp;
    if (!sl && !(sl = g->slice = mem_calloc(1, sizeof *sl))) return -1;
    corner_span(m->index + c0, nc, &lo, &hi);
    if (ARR_RESERVE(sl->map, sl->cap_map, (size_t)(hi - lo), tmp) ||
        ARR_RESERVE(sl->from, sl->cap_from, most, tmp) ||
        ARR_RESERVE(sl->pos, sl->cap_pos, most, tmp) ||
        (m->nrm && ARR_RESERVE(sl->nrm, sl->cap_nrm, most, tmp)) ||
        (m->uv && ARR_RESERVE(sl->uv, sl->cap_uv, most, tmp)) ||
        (m->face_start && ARR_RESERVE(sl->start, sl->cap_start, (size_t)(f1 - f0) + 1, tmp)) ||
        ARR_RESERVE(sl->index, sl->cap_index, nc, tmp))
        return -1;
    memset(sl->map, 0, (size_t)(hi - lo) * sizeof *sl->map);
    for (c = 0; c < nc; c++) {
        uint32_t vi = m->index[c0 + c];
        if (!sl->map[vi - lo]) {
            sl->from[nv] = vi;
            sl->map[vi - lo] = ++nv;
        }
        sl->index[c] = sl->map[vi - lo] - 1;
    }
    for (k = 0; m->face_start && k <= f1 - f0; k++) sl->start[k] = m->face_start[f0 + k] - c0;
    for (k = 0; k < nv; k++) {
        uint32_t vi = sl->from[k];
        sl->pos[k] = m->pos[vi];
        if (m->nrm) sl->nrm[k] = m->nrm[vi];
        if (m->uv) sl->uv[k] = m->uv[vi];
    }
    sl->m.nverts = nv;
    sl->m.pos = sl->pos;
    sl->m.nrm = m->nrm ? sl->nrm : NULL;
    sl->m.uv = m->uv ? sl->uv : NULL;
    sl->m.nfaces = f1 - f0;
    sl->m.face_start = m->face_start ? sl->start : NULL;
    sl->m.index = sl->index;
    sl->o = *o;
    sl->o.mesh = &sl->m;
    return 0;
}

static void slice_free(geo_slice *sl)
{
    if (!sl) return;
    mem_free(sl->map);
    mem_free(sl->from);
    mem_free(sl->pos);
    mem_free(sl->nrm);
    mem_free(sl->uv);
    mem_free(sl->start);
    mem_free(sl->index);
    mem_free(sl);
}

/* The batch that starts at face f of object i of a frame in parts:
 * objects [i0, i1) whole, up to GEO_BATCH_VERTS vertices (at least one
 * object) and part_faces faces in all; or, when object i has more faces than
 * a part holds (i1 == i0), its faces [f0, f1) as a slice. What follows
 * it starts at face next_f of object next_i. */
typedef struct geo_step {
    int i0, i1;
    uint32_t f0, f1;
    geo_count n;
    int next_i;
    uint32_t next_f;
} geo_step;

/* The slice step of faces from f on of object i (mesh m). */
static void slice_step(const geo_parts *p, const mesh *m, int i, uint32_t f, geo_step *st)
{
    uint32_t room = m->nfaces - f;
    st->f1 = f + (room < p->part_faces ? room : (uint32_t)p->part_faces);
    st->n.faces = st->f1 - f;
    st->n.corners = mesh_first(m, st->f1) - mesh_first(m, f);
    st->n.verts = st->n.corners < m->nverts ? st->n.corners : m->nverts;
    st->n.objects = 1;
    st->next_i = st->f1 == m->nfaces ? i + 1 : i;
    st->next_f = st->f1 == m->nfaces ? 0 : st->f1;
}

/* The step at face f of object i of p's frame (geo_step). */
static void step_at(const geo_parts *p, int i, uint32_t f, geo_step *st)
{
    const scn_frame *fr = p->f;
    memset(st, 0, sizeof *st);
    st->i0 = st->i1 = i;
    st->f0 = f;
    if (drawn(&fr->objects[i]) && fr->objects[i].mesh->nfaces > p->part_faces) {
        slice_step(p, fr->objects[i].mesh, i, f, st);
        return;
    }
    for (; st->i1 < fr->nobjects; st->i1++) {
        const mesh *m = drawn(&fr->objects[st->i1]) ? fr->objects[st->i1].mesh : NULL;
        size_t nv = m ? m->nverts : 0, nf = m ? m->nfaces : 0;
        if (st->i1 > i && (st->n.verts + nv > GEO_BATCH_VERTS || st->n.faces + nf > p->part_faces))
            break;
        st->n.verts += nv;
        st->n.faces += nf;
        st->n.corners += m ? mesh_first(m, m->nfaces) : 0;
        st->n.objects++;
    }
    st->next_i = st->i1;
    st->next_f = 0;
}

/* Makes g->items the items of step st of p's frame. Returns their
 * count, or -1 (out of memory). */
static int step_items(geo_frame *g, const geo_parts *p, const geo_step *st)
{
    int i, n = st->i1 > st->i0 ? st->i1 - st->i0 : 1;
    void *tmp;
    if (ARR_RESERVE(g->items, g->cap_items, (size_t)n, tmp)) return -1;
    if (st->i1 == st->i0) {
        if (slice_make(g, &p->f->objects[st->i0], st->f0, st->f1)) return -1;
        g->items[0].o = &g->slice->o;
        g->items[0].object = (uint32_t)st->i0;
        g->items[0].face0 = st->f0;
        return 1;
    }
    for (i = st->i0; i < st->i1; i++) {
        g->items[i - st->i0].o = &p->f->objects[i];
        g->items[i - st->i0].object = (uint32_t)i;
        g->items[i - st->i0].face0 = 0;
    }
    return n;
}

/* The vertex stride of frame f: room for the most attributes one of its
 * objects carries (Gouraud's 5 take 28 bytes, a textured Phong
 * object's 13 all 60). */
static size_t frame_vstride(const scn_frame *f, const geo_setup *s)
{
    int i, na = ATTR_CARRIED;
    for (i = 0; i < f->nobjects; i++) {
        int n;
        if (!drawn(&f->objects[i])) continue;
        n = object_layout(&f->objects[i], s).count;
        if (n > na) na = n;
    }
    return RAS_VSTRIDE(na);
}

/* Frees the per-vertex scratch, leaving it empty. */
static void scratch_free(geo_frame *g)
{
    mem_free(g->P);
    mem_free(g->clip);
    mem_free(g->gv);
    mem_free(g->gs);
    mem_free(g->hot);
    mem_free(g->fcode);
    g->P = NULL;
    g->clip = NULL;
    g->gv = NULL;
    g->gs = NULL;
    g->hot = NULL;
    g->fcode = NULL;
    g->cap_P = g->cap_clip = g->cap_gv = g->cap_gs = g->cap_hot = g->cap_fcode = 0;
}

/* Frees the per-vertex scratch when it is larger than GEO_SCRATCH_KEEP. */
static void trim_scratch(geo_frame *g)
{
    size_t bytes = g->cap_P * sizeof *g->P + g->cap_clip * sizeof *g->clip +
                   g->cap_gv * sizeof *g->gv + g->cap_gs * sizeof *g->gs +
                   g->cap_hot * sizeof *g->hot + g->cap_fcode * sizeof *g->fcode;
    if (bytes > GEO_SCRATCH_KEEP) scratch_free(g);
}

void geo_begin(geo_parts *p, const scn_frame *f, const geo_setup *s, size_t part_faces)
{
    p->f = f;
    p->s = s;
    p->part_faces = part_faces ? part_faces : 1;
    p->vstride = frame_vstride(f, s);
    p->at_object = 0;
    p->at_face = 0;
}

void geo_reset_counts(geo_frame *g)
{
    g->outside = g->clipped = g->culled = 0;
    g->faces_in = 0;
    g->ms_vertices = g->ms_faces = 0;
}

/* The end of p's next part, into *i and *f, and what it holds, into c. */
static void part_extent(const geo_parts *p, int *i, uint32_t *f, geo_count *c)
{
    geo_step st;
    memset(c, 0, sizeof *c);
    *i = p->at_object;
    *f = p->at_face;
    while (*i < p->f->nobjects) {
        step_at(p, *i, *f, &st);
        if (c->faces && c->faces + st.n.faces > p->part_faces) break;
        c->faces += st.n.faces;
        c->corners += st.n.corners;
        c->verts += st.n.verts;
        c->objects += st.n.objects;
        *i = st.next_i;
        *f = st.next_f;
    }
}

int geo_part(geo_frame *g, geo_parts *p)
{
    obj_ctx oc;
    geo_step st;
    geo_count c;
    int end_i, n;
    uint32_t end_f;
    g->nverts = g->nindex = g->npolys = g->nsurfs = 0;
    g->vstride = p->vstride;
    part_extent(p, &end_i, &end_f, &c);
    if (end_i == p->at_object && end_f == p->at_face) {
        trim_scratch(g);
        return 0;
    }
    g->faces_in += (long long)c.faces;
    memset(&oc, 0, sizeof oc);
    oc.s = p->s;
    oc.g = g;
    oc.half_w = 0.5 * p->s->width;
    oc.half_h = 0.5 * p->s->height;
    if (reserve_part(g, &c)) goto fail;
    while (p->at_object != end_i || p->at_face != end_f) {
        step_at(p, p->at_object, p->at_face, &st);
        if ((n = step_items(g, p, &st)) < 0 || emit_batch(g, &oc, g->items, n)) goto fail;
        p->at_object = st.next_i;
        p->at_face = st.next_f;
    }
    return 1;
fail:
    g->nverts = g->nindex = g->npolys = g->nsurfs = 0;
    return -1;
}

double geo_whole_bytes(const scn_frame *f, const geo_setup *s, size_t *faces)
{
    const double per_vert = sizeof(gvert) + sizeof(vec3) + sizeof(vec4) + sizeof(uint64_t);
    const double per_face = sizeof(ras_poly) + 2 * sizeof(int32_t) + sizeof(uint8_t);
    double stride = (double)frame_vstride(f, s), bytes = 0, scratch = 0;
    int i;
    *faces = 0;
    for (i = 0; i < f->nobjects; i++) {
        const mesh *m = f->objects[i].mesh;
        if (!drawn(&f->objects[i])) continue;
        *faces += m->nfaces;
        bytes += m->nverts * stride + mesh_first(m, m->nfaces) * (double)sizeof(uint32_t) +
                 m->nfaces * per_face;
        if (m->nverts * per_vert > scratch) scratch = m->nverts * per_vert;
    }
    return bytes + scratch;
}

int geo_rebuild(geo_frame *g, const scn_frame *f, const geo_setup *s)
{
    geo_parts p;
    geo_reset_counts(g);
    geo_begin(&p, f, s, SIZE_MAX);
    if (geo_part(g, &p) < 0) return -1;
    trim_scratch(g);
    return 0;
}

int geo_build(geo_frame *g, const scn_frame *f, const geo_setup *s)
{
    memset(g, 0, sizeof *g);
    if (geo_rebuild(g, f, s) == 0) return 0;
    geo_free(g);
    return -1;
}

void geo_free(geo_frame *g)
{
    mem_free(g->verts);
    mem_free(g->index);
    mem_free(g->polys);
    mem_free(g->rows);
    mem_free(g->surfs);
    mem_free(g->origin);
    scratch_free(g);
    mem_free(g->obj_v);
    mem_free(g->obj_f);
    mem_free(g->cbuf);
    mem_free(g->items);
    slice_free(g->slice);
    memset(g, 0, sizeof *g);
}

ras_input geo_raster_input(const geo_frame *g, const geo_setup *s, int band_rows)
{
    ras_input in;
    in.verts = (const ras_vert *)(const void *)g->verts;
    in.vstride = g->vstride;
    in.index = g->index;
    in.polys = g->polys;
    in.npolys = g->npolys;
    in.width = s->width;
    in.height = s->height;
    in.band_rows = band_rows;
    in.rows = g->rows;
    return in;
}
