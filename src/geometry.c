/* Transform, cull, clip and project: from scene objects to raster input. */
#include <stdlib.h>
#include <string.h>
#include "array.h"
#include "attr.h"
#include "clip.h"
#include "clock.h"
#include "geometry.h"

/* What every face reads of each of its corners before it is drawn or
 * rejected, in an array of its own so that the rejection of a face reads
 * only these 12 bytes per corner. */
struct ghot {
    uint32_t out;       /* clip outcode */
    int32_t cx, cy;     /* its first sample centre at or right of (below)
                         * its snapped screen position, clamped to the grid
                         * (ras_centre_in); 0 when out has a CLIP_CUT bit */
};
typedef struct ghot ghot;

/* The rest of one mesh vertex of the object being set up; its world
 * position is obj_ctx.P, an array of its own for the face normals. */
struct gvert {
    vec4 clip;
    vec3 N;             /* world space, unit */
    vec3 C[2];          /* Gouraud colour lit with N / -N; textured, the
                         * part the texture multiplies, and R[] the rest */
    vec3 R[2];
    uint32_t rv[2];     /* its raster vertex per variant, NO_VERT until made */
    unsigned char lit;  /* bit v: C[v] computed; NORMAL_MADE: N */
};
typedef struct gvert gvert;

#define NO_VERT UINT32_MAX
#define NORMAL_MADE 4u

/* The object being set up; its scratch memory is the frame's (g->P, gv
 * and cbuf), reused across objects and frames. */
typedef struct obj_ctx {
    const geo_setup *s;
    const scn_object *o;
    geo_origin origin;  /* of the face being emitted */
    const material *mat;
    shade_mode mode;
    bool textured;      /* its material has a texture and its mesh uvs */
    attr_layout lay;    /* what its polygons carry */
    int64_t surf[2];    /* smooth surface per facing, -1 until made */
    vec3 *P;            /* g->P, g->gv and g->hot while the object is set up */
    gvert *gv;
    ghot *hot;
    geo_frame *g;
    double half_w, half_h; /* half the sample grid's size */
} obj_ctx;

/* Reserves the upper bounds a frame can reach without clipping: one
 * polygon per face, its corners, a vertex per mesh vertex. */
static int reserve_frame(geo_frame *g, const scn_frame *f)
{
    size_t verts = 0, corners = 0, faces = 0;
    void *tmp;
    int i;
    for (i = 0; i < f->nobjects; i++) {
        const mesh *m = f->objects[i].mesh;
        if (!m) continue;
        verts += m->nverts;
        corners += m->face_start[m->nfaces];
        faces += m->nfaces;
    }
    g->faces_in = (long long)faces;
    return ARR_RESERVE(g->verts, g->cap_verts, verts + 1, tmp) ||
           ARR_RESERVE(g->index, g->cap_index, corners + 1, tmp) ||
           ARR_RESERVE(g->polys, g->cap_polys, faces + 1, tmp) ||
           ARR_RESERVE(g->surfs, g->cap_surfs, 2 * (size_t)f->nobjects + 1, tmp) ? -1 : 0;
}

/* Perspective divide and viewport mapping of c (pixel centres at +0.5,
 * NDC y = +1 on row 0), snapped to the raster's grid. Halving is exact,
 * so (t * 0.5) * width is t * half_w. */
static inline void screen_xy(const obj_ctx *oc, vec4 c, int32_t *x, int32_t *y)
{
    double iw = 1.0 / c.w;
    *x = ras_snap((c.x * iw + 1.0) * oc->half_w);
    *y = ras_snap((1.0 - c.y * iw) * oc->half_h);
}

/* Transforms every vertex of the object once: world and clip position,
 * outcode, and the sample centres of its screen position when it needs
 * no clipping. */
static int transform_object(obj_ctx *oc)
{
    const mesh *m = oc->o->mesh;
    const geo_setup *s = oc->s;
    const mat4 *model = &oc->o->model, *vp = &s->cam->view_proj;
    geo_frame *g = oc->g;
    vec3 *P;
    void *tmp;
    uint32_t i;
    if (ARR_RESERVE(g->gv, g->cap_gv, (size_t)m->nverts + 1, tmp) ||
        ARR_RESERVE(g->hot, g->cap_hot, (size_t)m->nverts + 1, tmp) ||
        ARR_RESERVE(g->P, g->cap_P, (size_t)m->nverts + 1, tmp))
        return -1;
    oc->gv = g->gv;
    oc->hot = g->hot;
    oc->P = P = g->P;
    for (i = 0; i < m->nverts; i++) {
        gvert *v = &oc->gv[i];
        ghot *h = &oc->hot[i];
        vec4 p;
        P[i] = m4_point(model, m->pos[i]);
        p.x = P[i].x; p.y = P[i].y; p.z = P[i].z; p.w = 1.0f;
        v->clip = m4_apply(vp, p);
        h->out = clip_outcode(v->clip);
        h->cx = h->cy = 0;
        if (!(h->out & CLIP_CUT)) {
            int32_t x, y;
            screen_xy(oc, v->clip, &x, &y);
            h->cx = ras_centre_in(x, s->width);
            h->cy = ras_centre_in(y, s->height);
        }
        v->rv[0] = v->rv[1] = NO_VERT;
        v->lit = 0;
    }
    return 0;
}

/* The unit world normal of vertex vi, made the first time a drawn
 * polygon needs it: at small sizes most vertices of a fine mesh are
 * never drawn. */
static vec3 vertex_normal(const obj_ctx *oc, uint32_t vi)
{
    gvert *v = &oc->gv[vi];
    const mesh *m = oc->o->mesh;
    if (!(v->lit & NORMAL_MADE)) {
        v->N = m->nrm ? v3_norm(m3_apply(&oc->o->normal, m->nrm[vi])) : v3(0, 0, 0);
        v->lit |= NORMAL_MADE;
    }
    return v->N;
}

/* The Gouraud colour of vertex vi lit with N (variant 0) or -N (1),
 * evaluated the first time a drawn polygon needs it. */
static vec3 vertex_colour(const obj_ctx *oc, uint32_t vi, int variant)
{
    gvert *v = &oc->gv[vi];
    if (!(v->lit & (1u << variant))) {
        vec3 N = variant ? v3_neg(vertex_normal(oc, vi)) : vertex_normal(oc, vi);
        if (oc->textured)
            light_shade_split(oc->s->env, oc->mat, oc->P[vi], N, &v->C[variant], &v->R[variant]);
        else
            v->C[variant] = light_shade(oc->s->env, oc->mat, oc->P[vi], N);
        v->lit |= (unsigned char)(1u << variant);
    }
    return v->C[variant];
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
    if (l->rest != ATTR_NONE) carry3(a, l->rest, oc->gv[vi].R[variant]);
    carry3(a, l->pos, oc->P[vi]);
    carry3(a, l->normal, variant ? v3_neg(N) : N);
    if (l->uv != ATTR_NONE) {
        vec2 uv = oc->o->mesh->uv[vi];
        a[l->uv - ATTR_CARRIED] = uv.u;
        a[l->uv - ATTR_CARRIED + 1] = uv.v;
    }
}

/* The raster vertex of clip position c: its screen position, depth key,
 * and the carried attributes a[], weighted for perspective-correct
 * interpolation. */
static ras_vert project(const obj_ctx *oc, vec4 c, const float *a)
{
    const geo_setup *s = oc->s;
    float q = s->perspective_correct ? (float)(1.0 / c.w) : 1.0f;
    ras_vert r;
    int k;
    memset(&r, 0, sizeof r);
    screen_xy(oc, c, &r.x, &r.y);
    r.a[ATTR_DEPTH] = cam_depth_key(s->cam, c);
    r.a[ATTR_WEIGHT] = q;
    for (k = ATTR_CARRIED; k < oc->lay.count; k++) r.a[k] = a[k - ATTR_CARRIED] * q;
    return r;
}

/* Appends r; returns its index, or -1 when out of memory or when the
 * index would not fit the 32-bit corner indices. */
static int64_t push_vert(geo_frame *g, ras_vert r)
{
    ras_vert *v = arr_grow(g->verts, &g->cap_verts, g->nverts + 1, sizeof *v);
    if (!v || g->nverts >= NO_VERT) return -1;
    g->verts = v;
    g->verts[g->nverts] = r;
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
        if ((r = push_vert(g, project(oc, v->clip, a))) < 0) return -1;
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
 * the 32-bit corner offsets. Textured polygons ask for row gradients. */
static int push_poly(geo_frame *g, const obj_ctx *oc, size_t first, size_t n, int64_t tag)
{
    ras_poly *p = arr_grow(g->polys, &g->cap_polys, g->npolys + 1, sizeof *p);
    void *tmp;
    if (!p || first + n > UINT32_MAX) return -1;
    g->polys = p;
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
    uint32_t i;
    if (reserve_index(g, first + n)) return -1;
    for (i = 0; i < n; i++) {
        int64_t r = vertex_rv(g, oc, idx[i], variant(oc, flip));
        if (r < 0) return -1;
        g->index[g->nindex++] = (uint32_t)r;
    }
    return push_poly(g, oc, first, n, tag);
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
    if (ARR_RESERVE(g->cbuf, g->cap_cbuf, 3 * cap, tmp)) return -1;
    in = g->cbuf;
    out = in + cap;
    for (i = 0; i < n; i++) {
        in[i].pos = oc->gv[idx[i]].clip;
        carry(oc, idx[i], var, in[i].a);
    }
    m = clip_polygon(in, (int)n, attr_clip_count(&oc->lay), out, out + cap);
    if (m < 3) {
        g->clipped++;
        return 0;
    }
    first = g->nindex;
    if (reserve_index(g, first + (size_t)m)) return -1;
    for (j = 0; j < m; j++) {
        int64_t r = push_vert(g, project(oc, out[j].pos, out[j].a));
        if (r < 0) return -1;
        g->index[g->nindex++] = (uint32_t)r;
    }
    return push_poly(g, oc, first, (size_t)m, tag);
}

/* Counts a face wholly outside one plane of the view (its corners'
 * common outcode bits all) under the reason a frame that shows nothing
 * gives: beside the view, or behind a perspective camera (every corner at
 * w <= 0, which also puts it outside the near plane), else nearer than
 * near or beyond far. */
static void count_outside(geo_frame *g, const obj_ctx *oc, const uint32_t *idx,
                          uint32_t n, unsigned all)
{
    uint32_t i;
    int behind = 1;
    for (i = 0; i < n && behind && !(all & CLIP_SIDES); i++)
        behind = oc->gv[idx[i]].clip.w <= 0.0f;
    if (behind) g->outside++;
    else g->clipped++;
}

/* Culls, rejects, clips and emits face f of the object. The facing test
 * is the sign of the world-space Newell normal against the direction to
 * the viewer, which stays right for faces crossing the near plane. The
 * normal is the mesh's (mesh_newell), summed in double from the first
 * corner because a float sum of world coordinates cancels far from the
 * origin: against such a float sum it decides differently only faces seen
 * almost exactly edge-on, and changes a flat normal in its last bits. */
static int emit_face(geo_frame *g, obj_ctx *oc, uint32_t f)
{
    const mesh *m = oc->o->mesh;
    const uint32_t *idx = m->index + m->face_start[f];
    uint32_t n = m->face_start[f + 1] - m->face_start[f], i;
    const ghot *h;
    vec3 nrm, cen = v3(0, 0, 0);
    unsigned all, any;
    int32_t x0, x1, y0, y1;
    int front, flip;
    int64_t tag;
    if (n < 3) return 0;
    oc->origin.face = f;
    /* The outcodes, and the box of the corners' sample centres: the box
     * of the corners holds a centre when this one is not empty, which at
     * small sizes most faces of a fine mesh are not, costing nothing more
     * once rejected here (the box of a face needing clipping is not
     * looked at). */
    h = &oc->hot[idx[0]];
    all = any = h->out;
    x0 = x1 = h->cx;
    y0 = y1 = h->cy;
    for (i = 1; i < n; i++) {
        h = &oc->hot[idx[i]];
        all &= h->out;
        any |= h->out;
        x0 = h->cx < x0 ? h->cx : x0;
        x1 = h->cx > x1 ? h->cx : x1;
        y0 = h->cy < y0 ? h->cy : y0;
        y1 = h->cy > y1 ? h->cy : y1;
    }
    if (all & CLIP_VIEW) { /* wholly outside one side of the view */
        count_outside(g, oc, idx, n, all);
        return 0;
    }
    if (!(any & CLIP_CUT) && !(x0 < x1 && y0 < y1)) return 0;
    for (i = 0; i < n; i++) cen = v3_add(cen, oc->P[idx[i]]);
    nrm = mesh_newell(oc->P, idx, n);
    cen = v3_scale(cen, 1.0f / (float)n);
    front = v3_dot(nrm, cam_toward_viewer(oc->s->cam, cen)) > 0.0f;
    if ((oc->s->cull == CULL_BACK && !front) || (oc->s->cull == CULL_FRONT && front)) {
        g->culled++;
        return 0;
    }
    flip = !front && oc->mat->two_sided;
    tag = face_surface(g, oc, flip, cen, v3_norm(nrm));
    if (tag < 0) return -1;
    return any & CLIP_CUT ? emit_clipped(g, oc, idx, n, flip, tag)
               : emit_direct(g, oc, idx, n, flip, tag);
}

/* Sets up and emits one object. A mesh without normals is shaded flat:
 * smooth shading has nothing to interpolate. */
static int emit_object(geo_frame *g, obj_ctx *oc, const scn_object *o)
{
    uint32_t f;
    double t0 = clk_ms(), t1;
    oc->o = o;
    oc->mat = o->mat;
    oc->mode = o->mesh->nrm ? o->shading : SHADE_FLAT;
    oc->textured = o->mat->texture && o->mesh->uv;
    oc->lay = shade_layout(oc->mode, oc->s->want_normal, oc->textured);
    oc->surf[0] = oc->surf[1] = -1;
    if (transform_object(oc)) return -1;
    t1 = clk_ms();
    g->ms_vertices += t1 - t0;
    for (f = 0; f < o->mesh->nfaces; f++)
        if (emit_face(g, oc, f)) return -1;
    g->ms_faces += clk_ms() - t1;
    return 0;
}

int geo_rebuild(geo_frame *g, const scn_frame *f, const geo_setup *s)
{
    obj_ctx oc;
    int i;
    g->nverts = g->nindex = g->npolys = g->nsurfs = 0;
    g->outside = g->clipped = g->culled = 0;
    g->ms_vertices = g->ms_faces = 0;
    memset(&oc, 0, sizeof oc);
    oc.s = s;
    oc.g = g;
    oc.half_w = 0.5 * s->width;
    oc.half_h = 0.5 * s->height;
    if (reserve_frame(g, f)) goto fail;
    for (i = 0; i < f->nobjects; i++) {
        const scn_object *o = &f->objects[i];
        oc.origin.object = (uint32_t)i;
        if (o->mesh && o->mat && emit_object(g, &oc, o)) goto fail;
    }
    return 0;
fail:
    g->nverts = g->nindex = g->npolys = g->nsurfs = 0;
    return -1;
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
    free(g->verts);
    free(g->index);
    free(g->polys);
    free(g->surfs);
    free(g->origin);
    free(g->P);
    free(g->gv);
    free(g->hot);
    free(g->cbuf);
    memset(g, 0, sizeof *g);
}

ras_input geo_raster_input(const geo_frame *g, const geo_setup *s, int band_rows)
{
    ras_input in;
    in.verts = g->verts;
    in.index = g->index;
    in.polys = g->polys;
    in.npolys = g->npolys;
    in.width = s->width;
    in.height = s->height;
    in.band_rows = band_rows;
    return in;
}
