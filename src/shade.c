/* Flat, Gouraud and Phong span shaders, and the views (sl_view). */
#include <math.h>
#include <string.h>
#include "shade.h"

/* Gouraud lights the vertices, so its normal is only for the AOV; being
 * last in the layout it can be left off the end. */
attr_layout shade_layout(shade_mode m, bool want_normal, bool textured)
{
    attr_layout l = *attr_layout_of(m, textured);
    if (m == SHADE_GOURAUD && !want_normal) {
        l.count = l.normal;
        l.normal = ATTR_NONE;
    }
    return l;
}

/* Walks a span's attributes pixel by pixel: q[] at the current centre,
 * stepped by dq[] (in double, so long spans do not drift). */
typedef struct cursor {
    double q[ATTR_MAX + 1], dq[ATTR_MAX + 1];
    int n;                /* the span's attributes, rounded up to pairs */
} cursor;

/* An odd count's last pair is completed by a 0 stepped by 0, so that a
 * step adds whole pairs, which the compiler may do two at a time. */
static void cur_init(cursor *c, const ras_span *s)
{
    int k;
    c->n = s->na + s->na % 2;
    for (k = 0; k < s->na; k++) { c->q[k] = s->a[k]; c->dq[k] = s->da[k]; }
    c->q[s->na] = c->dq[s->na] = 0.0;
}

static void cur_step(cursor *c)
{
    int k;
    for (k = 0; k < c->n; k += 2) {
        c->q[k] += c->dq[k];
        c->q[k + 1] += c->dq[k + 1];
    }
}

/* The reciprocal of the perspective weight at the cursor's pixel, which
 * every attribute there is divided by. */
static double cur_recip(const cursor *c)
{
    return 1.0 / c->q[ATTR_WEIGHT];
}

/* The vec3 attribute at index k, divided by the perspective weight (r:
 * cur_recip). */
static vec3 cur_vec(const cursor *c, int k, double r)
{
    return v3((float)(c->q[k] * r), (float)(c->q[k + 1] * r), (float)(c->q[k + 2] * r));
}

/* What a shader found at one sample: the lit colour, and what the views
 * and the probe show. */
typedef struct frag {
    vec3 colour;
    const vec3 *normal;   /* world, unit; NULL: not made */
    const vec3 *pos;      /* world, where it was lit; NULL: at the vertices */
    float u, v, lod;      /* when textured */
    vec3 T;               /* when textured: the texture colour */
    bool textured;
    bool edge;            /* the first or last sample of its span */
} frag;

vec3 shade_lod_colour(float lod)
{
    static const float ramp[5][3] = {{0, 0, 1}, {0, 1, 1}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}};
    float t = lod > 0.0f ? lod : 0.0f;
    int k = t >= 4.0f ? 3 : (int)t;
    float f = t >= 4.0f ? 1.0f : t - (float)k;
    return v3(ramp[k][0] + (ramp[k + 1][0] - ramp[k][0]) * f,
              ramp[k][1] + (ramp[k + 1][1] - ramp[k][1]) * f,
              ramp[k][2] + (ramp[k + 1][2] - ramp[k][2]) * f);
}

/* What view b->view shows of f (written where the lit colour would be);
 * overdraw and depth are finished once the frame is done (render.c). */
static vec3 view_colour(const shade_band *b, const frag *f, const float *p, double z)
{
    switch (b->view) {
    case SL_VIEW_NORMAL:
        return f->normal ? v3_add(v3_scale(*f->normal, 0.5f), v3(0.5f, 0.5f, 0.5f)) : v3(0, 0, 0);
    case SL_VIEW_DEPTH: {
        float d = cam_depth_from_key(b->cam, (float)z);
        return v3(d, d, d);
    }
    case SL_VIEW_UV:
        return f->textured ? v3(f->u - floorf(f->u), f->v - floorf(f->v), 0) : v3(0, 0, 0);
    case SL_VIEW_LOD:
        return f->textured ? shade_lod_colour(f->lod) : v3(0, 0, 0);
    case SL_VIEW_OVERDRAW:
        return v3(p[0] + 1.0f, p[0] + 1.0f, p[0] + 1.0f); /* p[0] counts the writes so far */
    case SL_VIEW_EDGES:
        return f->edge ? v3(1, 1, 1) : v3(0.12f, 0.12f, 0.12f);
    default:
        return f->colour;
    }
}

/* Keeps what the probe reports of the write of f from span s. */
static void probe_keep(shade_probe *p, const shade_surf *sf, const ras_span *s,
                       const frag *f, double z)
{
    p->hit = true;
    p->poly = s->poly;
    p->surf = sf;
    p->colour = f->colour;
    if (f->normal) p->normal = *f->normal;
    p->has_pos = f->pos != NULL;
    if (f->pos) p->pos = *f->pos;
    p->textured = f->textured;
    p->u = f->u;
    p->v = f->v;
    p->lod = f->lod;
    p->T = f->T;
    p->z = z;
}

/* The index in the band's buffers of the sample at column x of row y. */
static size_t band_index(const shade_band *b, int y, int x)
{
    return (size_t)(y - b->y0) * (size_t)b->width + (size_t)x;
}

/* Stores one shaded sample of span s at column x, index i (band_index),
 * depth key z: its lit colour or the view's; the probe's sample is kept
 * for it too. */
static inline void put(shade_band *b, const ras_span *s, int x, size_t i, const frag *f, double z)
{
    int y = s->y;
    float *p = b->rgba + 4 * i;
    vec3 c = b->view == SL_VIEW_LIT ? f->colour : view_colour(b, f, p, z);
    p[0] = c.x;
    p[1] = c.y;
    p[2] = c.z;
    p[3] = 1.0f;
    if (b->normal && f->normal) b->normal[i] = *f->normal;
    if (b->probe && x == b->probe->x && y == b->probe->y)
        probe_keep(b->probe, &b->surfs[s->tag], s, f, z);
    b->pixels++;
}

/* The depth test of a fragment of polygon poly (shade_span): passes,
 * and records z and the polygon, when z is nearer than what sample i
 * (band_index) holds, or as near and poly comes first. */
static int depth_pass(shade_band *b, size_t i, double z, uint32_t poly)
{
    float *d = b->depth + i;
    float zf = (float)z;
    if (!(zf < *d) && !(zf == *d && poly + 1 < b->owner[i])) return 0;
    *d = zf;
    b->owner[i] = poly + 1;
    return 1;
}

/* The texture colour T at the cursor's pixel: uv divided by the weight
 * (r: cur_recip), and its derivatives across and down the sample grid
 * from the span's gradients of the weighted uv and of the weight (exact:
 * both are linear in screen space over the polygon). */
static inline vec3 texel(const shade_surf *sf, const ras_span *s, const cursor *c, int uv,
                         double r, frag *f)
{
    double u = c->q[uv] * r, v = c->q[uv + 1] * r;
    double dqx = s->da[ATTR_WEIGHT], dqy = s->dady[ATTR_WEIGHT];
    float d[4], rgb[3];
    d[0] = (float)((s->da[uv] - u * dqx) * r);
    d[1] = (float)((s->da[uv + 1] - v * dqx) * r);
    d[2] = (float)((s->dady[uv] - u * dqy) * r);
    d[3] = (float)((s->dady[uv + 1] - v * dqy) * r);
    f->lod = tex_sample(sf->mat->texture, &sf->mat->sampler, (float)u, (float)v, d[0], d[1],
                        d[2], d[3], rgb);
    f->textured = true;
    f->u = (float)u;
    f->v = (float)v;
    f->T = v3(rgb[0], rgb[1], rgb[2]);
    return f->T;
}

/* rest + T * colour: a textured colour put together. */
static vec3 textured(vec3 colour, vec3 rest, vec3 T)
{
    return v3_add(rest, v3_mul(T, colour));
}

/* f made a fragment at sample x of span s, edge marked, nothing else
 * found yet. */
static void frag_at(frag *f, const ras_span *s, int x)
{
    memset(f, 0, sizeof *f);
    f->edge = x == s->x0 || x == s->x1 - 1;
}

/* One colour for the whole span; only depth is interpolated, and with a
 * texture the uv. */
static void shade_flat(shade_band *b, const shade_surf *sf, const ras_span *s)
{
    const attr_layout *l = attr_layout_of(SHADE_FLAT, 1);
    cursor c;
    size_t i = band_index(b, s->y, s->x0);
    int x;
    cur_init(&c, s);
    for (x = s->x0; x < s->x1; x++, i++, cur_step(&c)) {
        frag f;
        if (!depth_pass(b, i, c.q[ATTR_DEPTH], s->poly)) continue;
        frag_at(&f, s, x);
        f.normal = &sf->normal;
        f.pos = &sf->centroid;
        f.colour = sf->textured ? textured(sf->colour, sf->rest,
                                           texel(sf, s, &c, l->uv, cur_recip(&c), &f))
                                : sf->colour;
        put(b, s, x, i, &f, c.q[ATTR_DEPTH]);
    }
}

/* Interpolated vertex colours (and normals for the AOV); with a texture
 * the two parts of the colour, put together with T per pixel. */
static void shade_gouraud(shade_band *b, const shade_surf *sf, const ras_span *s)
{
    const attr_layout *l = attr_layout_of(SHADE_GOURAUD, sf->textured);
    cursor c;
    size_t i = band_index(b, s->y, s->x0);
    int x;
    cur_init(&c, s);
    for (x = s->x0; x < s->x1; x++, i++, cur_step(&c)) {
        frag f;
        vec3 n;
        double r;
        if (!depth_pass(b, i, c.q[ATTR_DEPTH], s->poly)) continue;
        frag_at(&f, s, x);
        r = cur_recip(&c);
        if (l->normal < s->na && l->normal != ATTR_NONE) {
            n = v3_norm(cur_vec(&c, l->normal, r));
            f.normal = &n;
        }
        f.colour = cur_vec(&c, l->colour, r);
        if (sf->textured)
            f.colour = textured(f.colour, cur_vec(&c, l->rest, r),
                                texel(sf, s, &c, l->uv, r, &f));
        put(b, s, x, i, &f, c.q[ATTR_DEPTH]);
    }
}

/* Samples of a Phong span that passed the depth test and wait to be lit
 * four at a time (light_shade4): each one's fragment, normal, point,
 * column and depth key. */
typedef struct phong_batch {
    int n;
    frag f[4];
    vec3 N[4], P[4];
    int x[4];
    double z[4];
} phong_batch;

/* Lights the batch's samples and stores them. */
static void phong_flush(shade_band *b, const shade_surf *sf, const ras_span *s, phong_batch *q)
{
    vec3 mul[4], rest[4];
    int k;
    if (q->n == 0) return;
    light_shade4(b->env, sf->mat, q->n, q->P, q->N, mul, sf->textured ? rest : NULL);
    for (k = 0; k < q->n; k++) {
        frag *f = &q->f[k];
        f->normal = &q->N[k];
        f->pos = &q->P[k];
        f->colour = sf->textured ? textured(mul[k], rest[k], f->T) : mul[k];
        put(b, s, q->x[k], band_index(b, s->y, q->x[k]), f, q->z[k]);
    }
    q->n = 0;
}

/* The lighting equation per sample with the renormalised, interpolated
 * normal at the interpolated world position (textured: split into the
 * two parts T joins). Normal, point and texture are found where the
 * cursor is; the lighting is done four samples at a time. */
static void shade_phong(shade_band *b, const shade_surf *sf, const ras_span *s)
{
    const attr_layout *l = attr_layout_of(SHADE_PHONG, sf->textured);
    cursor c;
    phong_batch q;
    size_t i = band_index(b, s->y, s->x0);
    int x;
    q.n = 0;
    cur_init(&c, s);
    for (x = s->x0; x < s->x1; x++, i++, cur_step(&c)) {
        frag *f = &q.f[q.n];
        double r;
        vec3 n;
        if (!depth_pass(b, i, c.q[ATTR_DEPTH], s->poly)) continue;
        frag_at(f, s, x);
        r = cur_recip(&c);
        n = v3_norm(cur_vec(&c, l->normal, r));
        q.N[q.n] = sf->flip ? v3_neg(n) : n;
        q.P[q.n] = cur_vec(&c, l->pos, r);
        if (sf->textured) texel(sf, s, &c, l->uv, r, f);
        q.x[q.n] = x;
        q.z[q.n] = c.q[ATTR_DEPTH];
        if (++q.n == 4) phong_flush(b, sf, s, &q);
    }
    phong_flush(b, sf, s, &q);
}

void shade_span(void *ctx, const ras_span *s)
{
    shade_band *b = ctx;
    const shade_surf *sf = &b->surfs[s->tag];
    b->spans++;
    if (b->lo) {
        int r = s->y - b->y0;
        if (s->x0 < b->lo[r]) b->lo[r] = s->x0;
        if (s->x1 > b->hi[r]) b->hi[r] = s->x1;
    }
    if (sf->mode == SHADE_FLAT) shade_flat(b, sf, s);
    else if (sf->mode == SHADE_GOURAUD) shade_gouraud(b, sf, s);
    else shade_phong(b, sf, s);
}
