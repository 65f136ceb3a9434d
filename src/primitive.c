/* Primitive meshes (mesh_), with unit outward normals and uvs. Faces are
 * counter-clockwise seen from outside; quads and n-gons stay polygons.
 * Y is up and every primitive is centred at the origin. Where uvs wrap
 * around (the seam at u = 0 = 1, the poles) vertices are duplicated so each
 * copy carries its own uv.
 *
 * The caller validates parameters; as a safety net, counts below the
 * smallest meaningful value are raised to it (3 segments, 2 rings of a
 * sphere, 3 rings of a torus, 1 division of a plane), and meshes too large
 * for 32-bit indices fail like an allocation. */
#include <stdlib.h>
#include <string.h>
#include "mem.h"
#include "mesh.h"

#define TAU (2.0 * SL_PI)

/* Fills a mesh allocated at its exact size, vertex by vertex and face by
 * face. */
typedef struct builder {
    mesh *m;
    uint32_t nv, nf, nc;
} builder;

/* Allocates m for nv vertices, nf faces, nc corners. Returns 0, or -1
 * when the counts do not fit 32 bits or memory runs out. */
static int begin(builder *b, mesh *m, uint64_t nv, uint64_t nf, uint64_t nc)
{
    b->m = m;
    b->nv = b->nf = b->nc = 0;
    memset(m, 0, sizeof *m);
    if (nv >= UINT32_MAX || nf >= UINT32_MAX || nc >= UINT32_MAX) return -1;
    return mesh_alloc(m, (uint32_t)nv, (uint32_t)nf, (uint32_t)nc, 1, 1);
}

/* Adds a vertex; returns its index. */
static uint32_t vert(builder *b, vec3 p, vec3 n, float u, float v)
{
    b->m->pos[b->nv] = p;
    b->m->nrm[b->nv] = n;
    b->m->uv[b->nv] = (vec2){u, v};
    return b->nv++;
}

/* Adds a face of n corners. */
static void face(builder *b, int n, const uint32_t *idx)
{
    int i;
    b->m->face_start[b->nf++] = b->nc;
    for (i = 0; i < n; i++) b->m->index[b->nc++] = idx[i];
}

static void tri(builder *b, uint32_t i0, uint32_t i1, uint32_t i2)
{
    uint32_t idx[3] = {i0, i1, i2};
    face(b, 3, idx);
}

static void quad(builder *b, uint32_t i0, uint32_t i1, uint32_t i2, uint32_t i3)
{
    uint32_t idx[4] = {i0, i1, i2, i3};
    face(b, 4, idx);
}

static int at_least(int x, int lo) { return x < lo ? lo : x; }

/* The horizontal unit vector at longitude phi: +Z at 0, +X at a quarter
 * turn, so u grows to the right seen from outside. */
static vec3 around(double phi) { return v3((float)sin(phi), 0.0f, (float)cos(phi)); }

/* Rings of latitude i = 1 .. rings-1 hold segments+1 vertices each (the
 * last repeats the first at u = 1); each pole has one vertex per segment
 * with u at the middle of its triangle. */
int mesh_sphere(mesh *m, float radius, int segments, int rings)
{
    builder b;
    uint32_t s = (uint32_t)at_least(segments, 3), r = (uint32_t)at_least(rings, 2), i, j;
    if (begin(&b, m, 2ull * s + (uint64_t)(r - 1) * (s + 1), 2ull * s + (uint64_t)(r - 2) * s,
              6ull * s + 4ull * (r - 2) * s) < 0)
        return -1;
    for (i = 1; i < r; i++) {
        double th = SL_PI * i / r;
        for (j = 0; j <= s; j++) {
            vec3 d = v3_scale(around(TAU * j / s), (float)sin(th));
            d.y = (float)cos(th);
            vert(&b, v3_scale(d, radius), d, (float)j / s, 1.0f - (float)i / r);
        }
    }
    /* grid vertex (i, j) is (i-1)*(s+1) + j */
    for (j = 0; j < s; j++) {
        uint32_t top = vert(&b, v3(0, radius, 0), v3(0, 1, 0), (j + 0.5f) / s, 1.0f);
        uint32_t bot = vert(&b, v3(0, -radius, 0), v3(0, -1, 0), (j + 0.5f) / s, 0.0f);
        tri(&b, top, j, j + 1);
        tri(&b, (r - 2) * (s + 1) + j, bot, (r - 2) * (s + 1) + j + 1);
    }
    for (i = 0; i + 2 < r; i++)
        for (j = 0; j < s; j++) {
            uint32_t a = i * (s + 1) + j, d = a + s + 1;
            quad(&b, a, d, d + 1, a + 1);
        }
    return 0;
}

/* Each face has its own four vertices, so normals stay flat; (t, b, n)
 * is right-handed, which makes (-t-b, +t-b, +t+b, -t+b) counter-clockwise
 * seen from outside, with uvs (0,0) (1,0) (1,1) (0,1). size holds the full
 * edge lengths. */
int mesh_cube(mesh *m, vec3 size)
{
    static const float frame[6][2][3] = {
        {{1, 0, 0}, {0, 0, -1}}, {{-1, 0, 0}, {0, 0, 1}}, {{0, 1, 0}, {1, 0, 0}},
        {{0, -1, 0}, {1, 0, 0}}, {{0, 0, 1}, {1, 0, 0}},  {{0, 0, -1}, {-1, 0, 0}}};
    static const float corner[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    builder b;
    vec3 half = v3_scale(size, 0.5f);
    int f, k;
    if (begin(&b, m, 24, 6, 24) < 0) return -1;
    for (f = 0; f < 6; f++) {
        vec3 n = v3(frame[f][0][0], frame[f][0][1], frame[f][0][2]);
        vec3 t = v3(frame[f][1][0], frame[f][1][1], frame[f][1][2]);
        vec3 bt = v3_cross(n, t);
        uint32_t first = b.nv;
        for (k = 0; k < 4; k++) {
            vec3 p = v3_add(n, v3_add(v3_scale(t, corner[k][0]), v3_scale(bt, corner[k][1])));
            vert(&b, v3_mul(p, half), n, (corner[k][0] + 1) / 2, (corner[k][1] + 1) / 2);
        }
        quad(&b, first, first + 1, first + 2, first + 3);
    }
    return 0;
}

/* u runs along +X and v along -Z, so the texture reads upright from above
 * with -Z away from the viewer. */
int mesh_plane(mesh *m, float w, float d, int nx, int nz)
{
    builder b;
    uint32_t cx = (uint32_t)at_least(nx, 1), cz = (uint32_t)at_least(nz, 1), i, k;
    if (begin(&b, m, (uint64_t)(cx + 1) * (cz + 1), (uint64_t)cx * cz, 4ull * cx * cz) < 0)
        return -1;
    for (k = 0; k <= cz; k++)
        for (i = 0; i <= cx; i++) {
            float u = (float)i / cx, t = (float)k / cz;
            vert(&b, v3(w * (u - 0.5f), 0, d * (t - 0.5f)), v3(0, 1, 0), u, 1.0f - t);
        }
    for (k = 0; k < cz; k++)
        for (i = 0; i < cx; i++) {
            uint32_t a = k * (cx + 1) + i, c = a + cx + 1;
            quad(&b, a, c, c + 1, a + 1);
        }
    return 0;
}

/* A disc at height y facing up (+1) or down (-1): one n-gon of its own
 * vertices, uvs mapped from above (u along +X, v along -Z) or from below
 * (v along +Z). Increasing longitude is counter-clockwise seen from above. */
static void disc(builder *b, float radius, float y, float facing, uint32_t s)
{
    uint32_t j, first = b->nv, *idx = b->m->index + b->nc;
    for (j = 0; j < s; j++) {
        vec3 d = around(TAU * j / s);
        vert(b, v3(radius * d.x, y, radius * d.z), v3(0, facing, 0), 0.5f + 0.5f * d.x,
             0.5f - 0.5f * facing * d.z);
    }
    b->m->face_start[b->nf++] = b->nc;
    for (j = 0; j < s; j++) idx[j] = facing > 0 ? first + j : first + s - 1 - j;
    b->nc += s;
}

/* Height runs along Y from -height/2 to +height/2. The side is a ring of
 * quads over segments+1 columns (u = 0 repeated at 1), v from 0 at the
 * bottom to 1 at the top; caps != 0 adds both end discs. */
int mesh_cylinder(mesh *m, float radius, float height, int segments, int caps)
{
    builder b;
    uint32_t s = (uint32_t)at_least(segments, 3), nd = caps ? 2 : 0, j;
    float h = 0.5f * height;
    if (begin(&b, m, 2ull * (s + 1) + nd * s, s + nd, 4ull * s + nd * s) < 0) return -1;
    for (j = 0; j <= s; j++) {
        vec3 d = around(TAU * j / s);
        vert(&b, v3(radius * d.x, -h, radius * d.z), d, (float)j / s, 0.0f);
        vert(&b, v3(radius * d.x, h, radius * d.z), d, (float)j / s, 1.0f);
    }
    for (j = 0; j < s; j++) quad(&b, 2 * j, 2 * j + 2, 2 * j + 3, 2 * j + 1);
    if (caps) {
        disc(&b, radius, h, 1.0f, s);
        disc(&b, radius, -h, -1.0f, s);
    }
    return 0;
}

/* Base disc of the given radius at y = -height/2, apex at +height/2. Side
 * triangles share the base ring (segments+1 vertices, the seam repeated)
 * and each has its own apex vertex with the normal and u of its middle, so
 * the side shades smoothly; caps != 0 adds the base disc. */
int mesh_cone(mesh *m, float radius, float height, int segments, int caps)
{
    builder b;
    uint32_t s = (uint32_t)at_least(segments, 3), nd = caps ? 1 : 0, j;
    float h = 0.5f * height;
    /* the side's outward normal tilts up by the slope: (height * radial, radius) */
    float len = sqrtf(height * height + radius * radius), nr, ny;
    nr = len > 0 ? height / len : 1.0f;
    ny = len > 0 ? radius / len : 0.0f;
    if (begin(&b, m, (s + 1) + s + nd * s, s + nd, 3ull * s + nd * s) < 0) return -1;
    for (j = 0; j <= s; j++) {
        vec3 d = around(TAU * j / s);
        vert(&b, v3(radius * d.x, -h, radius * d.z), v3(nr * d.x, ny, nr * d.z), (float)j / s, 0.0f);
    }
    for (j = 0; j < s; j++) {
        vec3 d = around(TAU * (j + 0.5) / s);
        uint32_t apex = vert(&b, v3(0, h, 0), v3(nr * d.x, ny, nr * d.z), (j + 0.5f) / s, 1.0f);
        tri(&b, j, j + 1, apex);
    }
    if (caps) disc(&b, radius, -h, -1.0f, s);
    return 0;
}

/* Around the Y axis in the XZ plane: segments steps of the main ring
 * (u), rings steps around the tube (v, from the outer equator upwards).
 * Both seams are repeated: (segments+1) * (rings+1) vertices. */
int mesh_torus(mesh *m, float major, float minor, int segments, int rings)
{
    builder b;
    uint32_t s = (uint32_t)at_least(segments, 3), r = (uint32_t)at_least(rings, 3), i, k;
    if (begin(&b, m, (uint64_t)(s + 1) * (r + 1), (uint64_t)s * r, 4ull * s * r) < 0) return -1;
    for (i = 0; i <= s; i++) {
        vec3 e = around(TAU * i / s);
        for (k = 0; k <= r; k++) {
            double psi = TAU * k / r;
            vec3 n = v3_add(v3_scale(e, (float)cos(psi)), v3(0, (float)sin(psi), 0));
            vert(&b, v3_add(v3_scale(e, major), v3_scale(n, minor)), n, (float)i / s, (float)k / r);
        }
    }
    for (i = 0; i < s; i++)
        for (k = 0; k < r; k++) {
            uint32_t a = i * (r + 1) + k, c = a + r + 1;
            quad(&b, a, c, c + 1, a + 1);
        }
    return 0;
}

/* Unit-sphere triangles being subdivided: pos has room for the final
 * vertex count, tri for the final triangles; mid maps an edge (a < b) to
 * its midpoint through an open-addressing table of (a, b, mid) rows. */
typedef struct ico {
    vec3 *pos;
    uint32_t *tri, nv, nt;
    uint32_t *edge, mask;
} ico;

/* The midpoint vertex of edge (a, b), made on first use. */
static uint32_t midpoint(ico *g, uint32_t a, uint32_t b)
{
    uint32_t lo = a < b ? a : b, hi = a < b ? b : a;
    uint32_t h = (lo * 0x9E3779B1u ^ hi * 0x85EBCA77u) & g->mask, *e;
    for (e = g->edge + 3 * h; e[2] != UINT32_MAX; e = g->edge + 3 * h) {
        if (e[0] == lo && e[1] == hi) return e[2];
        h = (h + 1) & g->mask;
    }
    e[0] = lo;
    e[1] = hi;
    e[2] = g->nv;
    g->pos[g->nv] = v3_norm(v3_add(g->pos[a], g->pos[b]));
    return g->nv++;
}

/* Splits every triangle into four: the middle one takes its place, the
 * three at its corners are appended; all keep its orientation. */
static void subdivide(ico *g)
{
    uint32_t t, n = g->nt;
    memset(g->edge, 0xff, ((size_t)g->mask + 1) * 3 * sizeof *g->edge);
    for (t = 0; t < n; t++) {
        uint32_t *v = g->tri + 3 * (size_t)t, a = v[0], b = v[1], c = v[2];
        uint32_t ab = midpoint(g, a, b), bc = midpoint(g, b, c), ca = midpoint(g, c, a);
        uint32_t *o = g->tri + 3 * (size_t)g->nt;
        v[0] = ab, v[1] = bc, v[2] = ca;
        o[0] = a, o[1] = ab, o[2] = ca;
        o[3] = ab, o[4] = b, o[5] = bc;
        o[6] = ca, o[7] = bc, o[8] = c;
        g->nt += 3;
    }
}

/* The icosahedron with a vertex at each pole and two rings of five:
 * vertices 0 (top), 1..5 (upper), 6..10 (lower, turned half a step), 11. */
static void icosahedron(ico *g)
{
    uint32_t k;
    float y = 1.0f / sqrtf(5.0f), rr = 2.0f / sqrtf(5.0f);
    g->pos[0] = v3(0, 1, 0);
    g->pos[11] = v3(0, -1, 0);
    for (k = 0; k < 5; k++) {
        vec3 u = v3_scale(around(TAU * k / 5), rr), l = v3_scale(around(TAU * (k + 0.5) / 5), rr);
        uint32_t k1 = (k + 1) % 5, *t = g->tri + 12 * (size_t)k;
        u.y = y;
        l.y = -y;
        g->pos[1 + k] = u;
        g->pos[6 + k] = l;
        t[0] = 0, t[1] = 1 + k, t[2] = 1 + k1;
        t[3] = 1 + k, t[4] = 6 + k, t[5] = 1 + k1;
        t[6] = 1 + k1, t[7] = 6 + k, t[8] = 6 + k1;
        t[9] = 6 + k, t[10] = 11, t[11] = 6 + k1;
    }
    g->nv = 12;
    g->nt = 20;
}

/* The uv of a point on the unit sphere: u from the longitude as in
 * around(), v from 0 at the bottom to 1 at the top. */
static vec2 sphere_uv(vec3 p)
{
    float u = (float)(atan2(p.x, p.z) / TAU);
    vec2 uv = {u < 0 ? u + 1 : u, 1.0f - (float)(acos(p.y < -1 ? -1 : p.y > 1 ? 1 : p.y) / SL_PI)};
    return uv;
}

/* The uvs of triangle t's corners and which need another vertex: on a
 * triangle straddling the seam the corners left of it get u + 1
 * (extra = 1); a pole corner takes the mean u of the other two (extra = 2). */
static void corner_uvs(const ico *g, uint32_t t, vec2 uv[3], int extra[3])
{
    const uint32_t *v = g->tri + 3 * (size_t)t;
    float lo = 2, hi = -1;
    int k;
    for (k = 0; k < 3; k++) {
        vec3 p = g->pos[v[k]];
        uv[k] = sphere_uv(p);
        extra[k] = p.x == 0 && p.z == 0 ? 2 : 0;
        if (!extra[k]) {
            lo = uv[k].u < lo ? uv[k].u : lo;
            hi = uv[k].u > hi ? uv[k].u : hi;
        }
    }
    for (k = 0; k < 3; k++)
        if (!extra[k] && hi - lo > 0.5f && uv[k].u < 0.5f) uv[k].u += 1, extra[k] = 1;
    for (k = 0; k < 3; k++)
        if (extra[k] == 2) uv[k].u = 0.5f * (uv[(k + 1) % 3].u + uv[(k + 2) % 3].u);
}

/* A copy of vertex v with its own uv, or only counted when b is NULL. */
static uint32_t ico_copy(builder *b, const ico *g, float radius, uint32_t v, vec2 uv,
                         uint32_t *added)
{
    ++*added;
    return b ? vert(b, v3_scale(g->pos[v], radius), g->pos[v], uv.u, uv.v) : 0;
}

/* Gives every corner its vertex: shared, the vertex's one seam copy
 * (seam[v]), or at a pole its own copy (the first pole corner keeps the
 * pole vertex, marked in seam too). seam is all UINT32_MAX on entry. With
 * b NULL only counts; returns the number of copies. */
static uint32_t ico_corners(const ico *g, builder *b, float radius, uint32_t *seam)
{
    uint32_t t, added = 0;
    for (t = 0; t < g->nt; t++) {
        vec2 uv[3];
        int extra[3], k;
        uint32_t idx[3];
        corner_uvs(g, t, uv, extra);
        for (k = 0; k < 3; k++) {
            uint32_t v = idx[k] = g->tri[3 * (size_t)t + k];
            if (extra[k] == 1) {
                if (seam[v] == UINT32_MAX) seam[v] = ico_copy(b, g, radius, v, uv[k], &added);
                idx[k] = seam[v];
            } else if (extra[k] == 2 && seam[v] != UINT32_MAX) {
                idx[k] = ico_copy(b, g, radius, v, uv[k], &added);
            } else if (extra[k] == 2) {
                seam[v] = v;
                if (b) b->m->uv[v] = uv[k];
            }
        }
        if (b) face(b, 3, idx);
    }
    return added;
}

/* Subdivisions above 12 would overflow 32-bit corner indices. */
int mesh_icosphere(mesh *m, float radius, int subdivisions)
{
    ico g = {0};
    builder b;
    uint32_t *seam = NULL, i, extra, cap = 64;
    int s = subdivisions < 0 ? 0 : subdivisions, k, rc = -1;
    uint64_t nt = 20ull << (2 * (s > 12 ? 12 : s)), nv = nt / 2 + 2;
    memset(m, 0, sizeof *m);
    if (s > 12) return -1;
    while (cap < nt) cap *= 2; /* at least twice the edges of the last level subdivided */
    g.pos = mem_malloc(nv * sizeof *g.pos);
    g.tri = mem_malloc(nt * 3 * sizeof *g.tri);
    g.edge = mem_malloc((size_t)cap * 3 * sizeof *g.edge);
    seam = mem_malloc(nv * sizeof *seam);
    if (!g.pos || !g.tri || !g.edge || !seam) goto fail;
    g.mask = cap - 1;
    icosahedron(&g);
    for (k = 0; k < s; k++) subdivide(&g);
    memset(seam, 0xff, nv * sizeof *seam);
    extra = ico_corners(&g, NULL, radius, seam);
    if (begin(&b, m, nv + extra, nt, 3 * nt) < 0) goto fail;
    for (i = 0; i < g.nv; i++) {
        vec2 uv = sphere_uv(g.pos[i]);
        vert(&b, v3_scale(g.pos[i], radius), g.pos[i], uv.u, uv.v);
    }
    memset(seam, 0xff, nv * sizeof *seam);
    ico_corners(&g, &b, radius, seam);
    rc = 0;
fail:
    mem_free(g.pos);
    mem_free(g.tri);
    mem_free(g.edge);
    mem_free(seam);
    return rc;
}
