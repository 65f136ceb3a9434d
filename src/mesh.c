/* Meshes: allocation, validation, face normals, vertex normals with creases,
 * and choosing an importer for a file. */
#include <float.h>
#include <stdlib.h>
#include <string.h>
#include "error.h"
#include "file.h"
#include "mem.h"
#include "mesh.h"
#include "mesh_io.h"
#include "pages.h"
#include "pool.h"

#define NONE UINT32_MAX

void mesh_free(mesh *m)
{
    if (!m) return;
    mem_free(m->pos);
    mem_free(m->nrm);
    mem_free(m->uv);
    mem_free(m->face_start);
    mem_free(m->index);
    memset(m, 0, sizeof *m);
}

void mesh_pack(mesh *m)
{
    uint32_t f;
    if (!m->face_start) return;
    for (f = 0; f <= m->nfaces; f++)
        if (m->face_start[f] != 3 * f) return;
    mem_free(m->face_start);
    m->face_start = NULL;
}

/* malloc for n elements; an empty array still gets a block so that NULL
 * always means out of memory. */
static void *alloc_n(size_t n, size_t size)
{
    void *p;
    if (n > SIZE_MAX / size) return NULL;
    /* a large mesh's arrays are filled front to back as it loads */
    if ((p = mem_malloc((n ? n : 1) * size))) pages_advise_large(p, n * size);
    return p;
}

/* A vertex's position, normal and uv, a face's start and a corner's
 * index, and as much again for the reader's own arrays. */
int mesh_afford(const char *path, double nverts, double nfaces, double ncorners,
                sl_error *err)
{
    double bytes = 2 * (nverts * 8 * sizeof(float) + (nfaces + ncorners) * sizeof(uint32_t));
    return mem_afford(bytes, err, path, "the mesh of %.0f vertices and %.0f faces", nverts,
                      nfaces);
}

int mesh_alloc(mesh *m, uint32_t nverts, uint32_t nfaces, uint32_t ncorners,
               int with_normals, int with_uvs)
{
    memset(m, 0, sizeof *m);
    m->pos = alloc_n(nverts, sizeof *m->pos);
    m->nrm = with_normals ? alloc_n(nverts, sizeof *m->nrm) : NULL;
    m->uv = with_uvs ? alloc_n(nverts, sizeof *m->uv) : NULL;
    m->face_start = alloc_n((size_t)nfaces + 1, sizeof *m->face_start);
    m->index = alloc_n(ncorners, sizeof *m->index);
    if (!m->pos || (with_normals && !m->nrm) || (with_uvs && !m->uv) ||
        !m->face_start || !m->index)
        goto fail;
    m->nverts = nverts;
    m->nfaces = nfaces;
    m->face_start[0] = 0;
    m->face_start[nfaces] = ncorners;
    return 0;
fail:
    mesh_free(m);
    return -1;
}

static int finite3(vec3 a) { return isfinite(a.x) && isfinite(a.y) && isfinite(a.z); }

/* Faces and vertices are numbered from 0 in the messages, as in an inline
 * mesh's "faces" array. */
int mesh_validate(const mesh *m, const char *file, sl_error *err)
{
    uint32_t f, v, c;
    if (mesh_first(m, 0) != 0)
        return err_set(err, file, 0, 0, NULL, "face 0 does not start at corner 0");
    for (f = 0; f < m->nfaces; f++) {
        uint32_t s = mesh_first(m, f), e = mesh_first(m, f + 1);
        if (e < s || e - s < 3)
            return err_set(err, file, 0, 0, NULL, "face %u: %ld corners (a face needs at least 3)",
                           f, (long)e - (long)s);
        for (c = s; c < e; c++)
            if (m->index[c] >= m->nverts)
                return err_set(err, file, 0, 0, NULL,
                               "face %u: index %u out of range (mesh has %u vertices)", f,
                               m->index[c], m->nverts);
    }
    for (v = 0; v < m->nverts; v++) {
        const char *what = NULL;
        if (!finite3(m->pos[v])) what = "position";
        else if (m->nrm && !finite3(m->nrm[v])) what = "normal";
        else if (m->uv && !(isfinite(m->uv[v].u) && isfinite(m->uv[v].v))) what = "uv";
        if (what) return err_set(err, file, 0, 0, NULL, "vertex %u: %s is not finite", v, what);
    }
    return 0;
}

/* Corner p of a Newell sum relative to corner o, in double (exact for
 * the coordinates of most meshes). */
static inline void newell_corner(double b[3], vec3 p, vec3 o)
{
    b[0] = (double)p.x - o.x;
    b[1] = (double)p.y - o.y;
    b[2] = (double)p.z - o.z;
}

/* Adds the term of the edge from corner a to corner b to the sum s. */
static inline void newell_edge(double s[3], const double a[3], const double b[3])
{
    s[0] += (a[1] - b[1]) * (a[2] + b[2]);
    s[1] += (a[2] - b[2]) * (a[0] + b[0]);
    s[2] += (a[0] - b[0]) * (a[1] + b[1]);
}

/* Newell's sum relative to the first corner, in double: the same exact
 * result without cancellation far from the origin. A normal too long for
 * a float (coordinates beyond about 1e19) is shortened to stay finite,
 * keeping its direction. A triangle, the usual face of a mesh file, has
 * its three edges spelt out: the geometry finds the facing of every face
 * it draws with this. */
vec3 mesh_newell(const vec3 *pos, const uint32_t *idx, uint32_t n)
{
    const double lim = FLT_MAX / 4;
    double s[3] = {0, 0, 0}, a[3] = {0, 0, 0}, b[3], c[3];
    vec3 o;
    uint32_t i;
    if (n == 0) return v3(0, 0, 0);
    o = pos[idx[0]];
    if (n == 3) {
        newell_corner(b, pos[idx[1]], o);
        newell_corner(c, pos[idx[2]], o);
        newell_edge(s, a, b);
        newell_edge(s, b, c);
        newell_corner(b, o, o);
        newell_edge(s, c, b);
    } else {
        for (i = 1; i <= n; i++) {
            newell_corner(b, i < n ? pos[idx[i]] : o, o);
            newell_edge(s, a, b);
            memcpy(a, b, sizeof a);
        }
    }
    /* the largest component beyond the limit when any is (fmax, which
     * passes over a NaN, only then) */
    if (fabs(s[0]) > lim || fabs(s[1]) > lim || fabs(s[2]) > lim) {
        double k = lim / fmax(fabs(s[0]), fmax(fabs(s[1]), fabs(s[2])));
        s[0] *= k, s[1] *= k, s[2] *= k;
    }
    return v3((float)s[0], (float)s[1], (float)s[2]);
}

vec3 mesh_face_normal(const mesh *m, uint32_t f)
{
    return mesh_newell(m->pos, m->index + mesh_first(m, f),
                       mesh_first(m, f + 1) - mesh_first(m, f));
}

/* Scratch for the crease computation. fn and flen are per face (Newell
 * normal and its length, 0 for a degenerate face); start/list give the
 * corners at each vertex (list[start[v] .. start[v+1]-1]); face is the face
 * of each corner; mark/who remember, per neighbour w of the vertex being
 * grouped, the last corner seen on an edge to w; parent/label are per
 * corner of that vertex. */
typedef struct crease_work {
    vec3 *fn;
    float *flen;
    uint32_t *start, *list, *face;
    uint32_t *mark, *who;
    uint32_t *parent, *label;
    uint32_t *newindex;
    float cos_max;
} crease_work;

static void crease_free(crease_work *w)
{
    mem_free(w->fn);
    mem_free(w->flen);
    mem_free(w->start);
    mem_free(w->list);
    mem_free(w->face);
    mem_free(w->mark);
    mem_free(w->who);
    mem_free(w->parent);
    mem_free(w->label);
    mem_free(w->newindex);
}

/* Fills fn (and flen when asked) for every face, all scaled by one factor
 * so that the longest is 1: area weights keep their ratios and sums of
 * them cannot overflow, however large the mesh's coordinates. */
/* Faces a piece of face_normals' work holds. */
enum { FACE_GRAIN = 1 << 16 };

/* The face normals on threads: fn and flen as the mesh's faces, and the
 * longest normal of each piece, then the scale they share. */
typedef struct face_job {
    const mesh *m;
    vec3 *fn;
    float *flen;
    double *longest;
    double k;
} face_job;

static void face_range(void *ctx, size_t lo, size_t hi)
{
    face_job *j = ctx;
    double longest = 0;
    size_t f;
    for (f = lo; f < hi; f++) {
        vec3 n = j->fn[f] = mesh_face_normal(j->m, (uint32_t)f);
        longest = fmax(longest, sqrt((double)n.x * n.x + (double)n.y * n.y + (double)n.z * n.z));
    }
    j->longest[lo / FACE_GRAIN] = longest;
}

static void scale_range(void *ctx, size_t lo, size_t hi)
{
    face_job *j = ctx;
    size_t f;
    for (f = lo; f < hi; f++) {
        vec3 *n = &j->fn[f];
        *n = v3((float)(n->x * j->k), (float)(n->y * j->k), (float)(n->z * j->k));
        if (j->flen) j->flen[f] = v3_len(*n);
    }
}

/* Face normals scaled by one factor so that the longest is a unit (a
 * maximum, so the same on any number of threads), on up to threads
 * threads; their lengths into flen when it is not NULL. Returns 0, or -1
 * (out of memory). */
static int face_normals(const mesh *m, vec3 *fn, float *flen, int threads)
{
    size_t pieces = ((size_t)m->nfaces + FACE_GRAIN - 1) / FACE_GRAIN, i;
    face_job j = {m, fn, flen, NULL, 0};
    double longest = 0;
    /* zeros: one call may do several pieces (one thread), filling one */
    if (!(j.longest = mem_calloc(pieces ? pieces : 1, sizeof *j.longest))) return -1;
    pool_for(threads, m->nfaces, FACE_GRAIN, face_range, &j);
    for (i = 0; i < pieces; i++) longest = fmax(longest, j.longest[i]);
    j.k = longest > 0 ? 1.0 / longest : 0.0;
    pool_for(threads, m->nfaces, FACE_GRAIN, scale_range, &j);
    mem_free(j.longest);
    return 0;
}

/* Adds each corner's face normal to its vertex in nrm[index[c]] and
 * normalises; vertices with no area around them keep a zero normal. */
static void sum_normals(const mesh *m, const uint32_t *index, const vec3 *fn, vec3 *nrm,
                        uint32_t nverts)
{
    uint32_t f, c, v;
    memset(nrm, 0, (size_t)nverts * sizeof *nrm);
    for (f = 0; f < m->nfaces; f++)
        for (c = mesh_first(m, f); c < mesh_first(m, f + 1); c++)
            nrm[index[c]] = v3_add(nrm[index[c]], fn[f]);
    for (v = 0; v < nverts; v++) nrm[v] = v3_norm(nrm[v]);
}

/* Allocates the scratch and builds the vertex-to-corner rows by counting
 * sort; the per-vertex arrays get room for the most corners at a vertex.
 * Returns 0, or -1 (out of memory) with w to be freed by the caller. */
static int crease_setup(const mesh *m, crease_work *w, int threads)
{
    uint32_t nc = mesh_first(m, m->nfaces), f, c, v, maxdeg = 0;
    w->fn = alloc_n(m->nfaces, sizeof *w->fn);
    w->flen = alloc_n(m->nfaces, sizeof *w->flen);
    w->start = mem_calloc((size_t)m->nverts + 1, sizeof *w->start);
    w->list = alloc_n(nc, sizeof *w->list);
    w->face = alloc_n(nc, sizeof *w->face);
    w->mark = mem_calloc((size_t)m->nverts + 1, sizeof *w->mark);
    w->who = alloc_n(m->nverts, sizeof *w->who);
    w->newindex = alloc_n(nc, sizeof *w->newindex);
    if (!w->fn || !w->flen || !w->start || !w->list || !w->face || !w->mark || !w->who ||
        !w->newindex || face_normals(m, w->fn, w->flen, threads) < 0)
        return -1;
    for (f = 0; f < m->nfaces; f++)
        for (c = mesh_first(m, f); c < mesh_first(m, f + 1); c++) w->face[c] = f;
    for (c = 0; c < nc; c++) w->start[m->index[c] + 1]++;
    for (v = 0; v < m->nverts; v++) {
        if (w->start[v + 1] > maxdeg) maxdeg = w->start[v + 1];
        w->start[v + 1] += w->start[v];
    }
    /* fill with start[v] as the cursor, then shift the rows back */
    for (c = 0; c < nc; c++) w->list[w->start[m->index[c]]++] = c;
    for (v = m->nverts; v > 0; v--) w->start[v] = w->start[v - 1];
    w->start[0] = 0;
    w->parent = alloc_n(maxdeg, sizeof *w->parent);
    w->label = alloc_n(maxdeg, sizeof *w->label);
    return w->parent && w->label ? 0 : -1;
}

static uint32_t uf_find(uint32_t *parent, uint32_t i)
{
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
}

static int within_angle(const crease_work *w, uint32_t f, uint32_t g)
{
    vec3 a = w->fn[f], b = w->fn[g];
    double dot = (double)a.x * b.x + (double)a.y * b.y + (double)a.z * b.z;
    return w->flen[f] > 0 && w->flen[g] > 0 &&
           dot >= (double)w->cos_max * w->flen[f] * w->flen[g];
}

/* Corner i (local to vertex v) has an edge to vertex nb: join it with the
 * corner last seen on an edge from v to nb when their faces are within the
 * angle. At a non-manifold edge each face is compared with the one before. */
static void join_edge(crease_work *w, const uint32_t *row, uint32_t v, uint32_t i, uint32_t nb)
{
    if (nb == v) return;
    if (w->mark[nb] == v + 1 && within_angle(w, w->face[row[w->who[nb]]], w->face[row[i]])) {
        uint32_t a = uf_find(w->parent, i), b = uf_find(w->parent, w->who[nb]);
        w->parent[a] = b;
    }
    w->mark[nb] = v + 1;
    w->who[nb] = i;
}

/* Groups the corners at vertex v into fans of faces joined across edges
 * within the angle and writes each corner's new vertex: the first group
 * keeps v, the others get nverts + *extra onwards. Corners of degenerate
 * faces join the first group, so they never split a vertex. */
static void group_vertex(const mesh *m, crease_work *w, uint32_t v, uint32_t *extra)
{
    const uint32_t *row = w->list + w->start[v];
    uint32_t k = w->start[v + 1] - w->start[v], i, r0 = 0, ngroups = 0;
    for (i = 0; i < k; i++) w->parent[i] = i, w->label[i] = NONE;
    for (i = 0; i < k; i++) {
        uint32_t c = row[i], f = w->face[c], s = mesh_first(m, f);
        uint32_t n = mesh_first(m, f + 1) - s, at = c - s;
        join_edge(w, row, v, i, m->index[s + (at + n - 1) % n]);
        join_edge(w, row, v, i, m->index[s + (at + 1) % n]);
    }
    for (i = 0; i < k; i++)
        if (w->flen[w->face[row[i]]] > 0) {
            r0 = uf_find(w->parent, i);
            break;
        }
    for (i = 0; i < k; i++) {
        uint32_t r = w->flen[w->face[row[i]]] > 0 ? uf_find(w->parent, i) : r0;
        if (w->label[r] == NONE) w->label[r] = ngroups++;
        w->newindex[row[i]] = w->label[r] == 0 ? v : m->nverts + *extra + w->label[r] - 1;
    }
    if (ngroups > 1) *extra += ngroups - 1;
}

/* Grows the vertex arrays to n entries, copying each split vertex from the
 * one it was split from. Returns 0, or -1 with the arrays still valid for
 * the old count. */
static int grow_vertices(mesh *m, const crease_work *w, uint32_t n)
{
    uint32_t c, nc = mesh_first(m, m->nfaces);
    vec3 *pos = mem_realloc(m->pos, (size_t)n * sizeof *pos);
    vec2 *uv;
    if (!pos) return -1;
    m->pos = pos;
    if (m->uv) {
        uv = mem_realloc(m->uv, (size_t)n * sizeof *uv);
        if (!uv) return -1;
        m->uv = uv;
    }
    for (c = 0; c < nc; c++) {
        m->pos[w->newindex[c]] = m->pos[m->index[c]];
        if (m->uv) m->uv[w->newindex[c]] = m->uv[m->index[c]];
    }
    return 0;
}

/* The crease case: split vertices by group, then sum per new vertex. */
static int crease_normals(mesh *m, float smooth_angle, int threads)
{
    crease_work w = {0};
    uint32_t v, extra = 0, *old;
    uint64_t n;
    vec3 *nrm = NULL;
    w.cos_max = cosf(deg2rad(smooth_angle));
    if (crease_setup(m, &w, threads) < 0) goto fail;
    for (v = 0; v < m->nverts; v++) group_vertex(m, &w, v, &extra);
    n = (uint64_t)m->nverts + extra;
    if (n > UINT32_MAX) goto fail;
    nrm = alloc_n(n, sizeof *nrm);
    if (!nrm || (extra && grow_vertices(m, &w, (uint32_t)n) < 0)) goto fail;
    sum_normals(m, w.newindex, w.fn, nrm, (uint32_t)n);
    old = m->index;
    m->index = w.newindex;
    w.newindex = old;
    m->nverts = (uint32_t)n;
    m->nrm = nrm;
    crease_free(&w);
    return 0;
fail:
    mem_free(nrm);
    crease_free(&w);
    return -1;
}

/* Without a crease angle every vertex keeps its index: one sum per corner. */
int mesh_compute_normals(mesh *m, float smooth_angle, int threads)
{
    vec3 *fn;
    if (m->nrm) return 0;
    if (smooth_angle < 180.0f) return crease_normals(m, smooth_angle, threads);
    fn = alloc_n(m->nfaces, sizeof *fn);
    m->nrm = alloc_n(m->nverts, sizeof *m->nrm);
    if (!fn || !m->nrm || face_normals(m, fn, NULL, threads) < 0) {
        mem_free(fn);
        mem_free(m->nrm);
        m->nrm = NULL;
        return -1;
    }
    sum_normals(m, m->index, fn, m->nrm, m->nverts);
    mem_free(fn);
    return 0;
}

static int has_obj_extension(const char *path)
{
    size_t n = strlen(path);
    const char *e = n >= 4 ? path + n - 4 : "";
    return e[0] == '.' && (e[1] | 32) == 'o' && (e[2] | 32) == 'b' && (e[3] | 32) == 'j';
}

/* A file of points (or lines) alone draws nothing, which would look like
 * a camera looking the wrong way: an error, m emptied. */
static int no_faces(mesh *m, const char *path, sl_error *err)
{
    uint32_t n = m->nverts;
    mesh_free(m);
    return err_set(err, path, 0, 0, NULL, "no faces (%u vertices): nothing to draw; a mesh "
                   "file needs faces ('f' lines in OBJ, a face element in PLY)", n);
}

int mesh_load_file(mesh *m, const char *path, int threads, sl_error *err)
{
    mesh_src src;
    const char *d;
    int rc;
    memset(m, 0, sizeof *m);
    if (file_read(path, &src, err) < 0) return -1;
    d = src.data;
    if (src.len >= 4 && memcmp(d, "ply", 3) == 0 && (d[3] == '\n' || d[3] == '\r'))
        rc = mesh_load_ply(m, path, &src, err);
    else if (has_obj_extension(path))
        rc = mesh_load_obj(m, path, &src, threads, err);
    else
        rc = err_set(err, path, 0, 0, NULL,
                     "unknown mesh format (expected a PLY file or a .obj file)");
    file_free(&src);
    if (rc == 0 && m->nfaces == 0) rc = no_faces(m, path, err);
    return rc;
}
