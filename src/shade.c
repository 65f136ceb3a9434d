/* Flat, Gouraud and Phong span shaders. */
#include "shade.h"

/* Gouraud lights the vertices, so its normal is only for the AOV; being
 * last in the layout it can be left off the end. */
attr_layout shade_layout(shade_mode m, bool want_normal)
{
    attr_layout l = *attr_layout_of(m);
    if (m == SHADE_GOURAUD && !want_normal) {
        l.count = l.normal;
        l.normal = ATTR_NONE;
    }
    return l;
}

/* Walks a span's attributes pixel by pixel: q[] at the current centre,
 * stepped by dq[] (in double, so long spans do not drift). */
typedef struct cursor {
    double q[ATTR_MAX], dq[ATTR_MAX];
    int na;
} cursor;

static void cur_init(cursor *c, const ras_span *s)
{
    int k;
    c->na = s->na;
    for (k = 0; k < s->na; k++) { c->q[k] = s->a[k]; c->dq[k] = s->da[k]; }
}

static void cur_step(cursor *c)
{
    int k;
    for (k = 0; k < c->na; k++) c->q[k] += c->dq[k];
}

/* The vec3 attribute at index k, divided by the perspective weight. */
static vec3 cur_vec(const cursor *c, int k)
{
    double r = 1.0 / c->q[ATTR_WEIGHT];
    return v3((float)(c->q[k] * r), (float)(c->q[k + 1] * r), (float)(c->q[k + 2] * r));
}

/* Stores one shaded sample at column x of row (absolute) y. */
static void put(shade_band *b, int x, int y, vec3 colour, const vec3 *normal)
{
    size_t i = (size_t)(y - b->y0) * (size_t)b->width + (size_t)x;
    float *p = b->rgba + 4 * i;
    p[0] = colour.x;
    p[1] = colour.y;
    p[2] = colour.z;
    p[3] = 1.0f;
    if (b->normal && normal) b->normal[i] = *normal;
    b->pixels++;
}

/* The depth test: passes (and records z) when z is nearer than what the
 * sample holds. */
static int depth_pass(shade_band *b, int x, int y, double z)
{
    float *d = b->depth + (size_t)(y - b->y0) * (size_t)b->width + (size_t)x;
    float zf = (float)z;
    if (!(zf < *d)) return 0;
    *d = zf;
    return 1;
}

/* One colour for the whole span; only depth is interpolated. */
static void shade_flat(shade_band *b, const shade_surf *sf, const ras_span *s)
{
    double z = s->a[ATTR_DEPTH], dz = s->da[ATTR_DEPTH];
    int x;
    for (x = s->x0; x < s->x1; x++, z += dz)
        if (depth_pass(b, x, s->y, z)) put(b, x, s->y, sf->colour, &sf->normal);
}

/* Interpolated vertex colours (and normals for the AOV). */
static void shade_gouraud(shade_band *b, const ras_span *s)
{
    const attr_layout *l = attr_layout_of(SHADE_GOURAUD);
    cursor c;
    int x;
    cur_init(&c, s);
    for (x = s->x0; x < s->x1; x++, cur_step(&c)) {
        vec3 n;
        if (!depth_pass(b, x, s->y, c.q[ATTR_DEPTH])) continue;
        if (b->normal) n = v3_norm(cur_vec(&c, l->normal));
        put(b, x, s->y, cur_vec(&c, l->colour), b->normal ? &n : NULL);
    }
}

/* The lighting equation per pixel with the renormalised, interpolated
 * normal at the interpolated world position. */
static void shade_phong(shade_band *b, const shade_surf *sf, const ras_span *s)
{
    const attr_layout *l = attr_layout_of(SHADE_PHONG);
    cursor c;
    int x;
    cur_init(&c, s);
    for (x = s->x0; x < s->x1; x++, cur_step(&c)) {
        vec3 n;
        if (!depth_pass(b, x, s->y, c.q[ATTR_DEPTH])) continue;
        n = v3_norm(cur_vec(&c, l->normal));
        if (sf->flip) n = v3_neg(n);
        put(b, x, s->y, light_shade(b->env, sf->mat, cur_vec(&c, l->pos), n), &n);
    }
}

void shade_span(void *ctx, const ras_span *s)
{
    shade_band *b = ctx;
    const shade_surf *sf = &b->surfs[s->tag];
    b->spans++;
    if (sf->mode == SHADE_FLAT) shade_flat(b, sf, s);
    else if (sf->mode == SHADE_GOURAUD) shade_gouraud(b, s);
    else shade_phong(b, sf, s);
}
