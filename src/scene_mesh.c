/* Mesh specs: primitives and their parameters, mesh files, inline meshes
 * with per-face messages; each distinct spec loaded once and shared by
 * every object (and every job) that names it.
 *
 * Primitive parameters (every primitive fits [-1, 1]^3 by default):
 *
 *   primitive  key           default   allowed
 *   sphere     radius        1         > 0
 *              segments      32        3 .. 4000000
 *              rings         16        2 .. 4000000
 *   icosphere  radius        1         > 0
 *              subdivisions  2         0 .. 10
 *   cube       size          2         > 0, a number or [x, y, z]
 *   plane      size          [2, 2]    > 0 each
 *              divisions     [1, 1]    1 .. 4000000 each
 *   cylinder,  radius        1         > 0
 *   cone       height        2         > 0
 *              segments      32        3 .. 4000000
 *              caps          true
 *   torus      major         0.75      > 0
 *              minor         0.25      > 0
 *              segments      48        3 .. 4000000
 *              rings         24        3 .. 4000000
 *
 * A primitive of more than MAX_POLYGONS polygons is refused before any
 * work is done. */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "scene_int.h"

#define MAX_POLYGONS 4000000.0
#define MAX_COUNT 4000000
#define COUNT(a) (sizeof(a) / sizeof(a)[0])

enum { P_SPHERE, P_ICOSPHERE, P_CUBE, P_PLANE, P_CYLINDER, P_CONE, P_TORUS };
static const char *const prim_names[] = {"sphere", "icosphere", "cube", "plane",
                                         "cylinder", "cone", "torus"};
/* Each primitive's keys besides "primitive" and "smooth_angle". */
static const char *const prim_keys[][4] = {
    {"radius", "segments", "rings"}, {"radius", "subdivisions"}, {"size"},
    {"size", "divisions"}, {"radius", "height", "segments", "caps"},
    {"radius", "height", "segments", "caps"},
    {"major", "minor", "segments", "rings"}};
static const char *const file_keys[] = {"file", "smooth_angle"};
static const char *const inline_keys[] = {"positions", "normals", "uvs",
                                          "faces", "smooth_angle"};
static const scn_range positive = {0.0, HUGE_VAL, 1};
static const scn_kind pair_kind = {2, false, "[w, d]"};

typedef enum { MK_PRIM, MK_FILE, MK_INLINE } mesh_kind;

/* A checked spec: what building the mesh needs. */
typedef struct mesh_params {
    mesh_kind kind;
    int prim;
    float radius, height, major, minor, smooth;
    float size[3];
    int segments, rings, subdiv, div[2];
    bool caps;
    const char *file;
    uint32_t nverts, nfaces, ncorners;
    bool has_nrm, has_uv;
} mesh_params;

/* The defaults of the table above for prim. */
static void default_params(mesh_params *p, int prim)
{
    static const mesh_params d = {
        MK_PRIM, 0, 1.0f, 2.0f, 0.75f, 0.25f, 180.0f, {2, 2, 2}, 32, 16, 2,
        {1, 1}, true, NULL, 0, 0, 0, false, false};
    *p = d;
    p->prim = prim;
    if (prim == P_TORUS) {
        p->segments = 48;
        p->rings = 24;
    }
}

/* [nx, nz]: two whole numbers >= 1. */
static int read_divisions(scn_ctx *c, const cJSON *spec, const char *path,
                          int *div)
{
    char p[256], ep[256];
    const cJSON *v = scn_item(spec, "divisions");
    int d[2], bad = 0;
    if (!v) return 0;
    scn_join(c, p, sizeof p, path, "divisions");
    if (!cJSON_IsArray(v) || cJSON_GetArraySize(v) != 2)
        return scn_err(c, p, 0, "'divisions' must be [nx, nz]");
    bad |= scn_rd_int(c, v->child, scn_joini(c, ep, sizeof ep, p, 0),
                      "divisions", 1, MAX_COUNT, &d[0]);
    bad |= scn_rd_int(c, v->child->next, scn_joini(c, ep, sizeof ep, p, 1),
                      "divisions", 1, MAX_COUNT, &d[1]);
    if (!bad) memcpy(div, d, sizeof d);
    return bad;
}

/* The polygons prim would have (an upper bound for caps). */
static double polygons(const mesh_params *p)
{
    switch (p->prim) {
    case P_SPHERE: case P_TORUS: return (double)p->segments * p->rings;
    case P_ICOSPHERE: return 20.0 * pow(4.0, p->subdiv);
    case P_CUBE: return 6.0;
    case P_PLANE: return (double)p->div[0] * p->div[1];
    default: return 3.0 * p->segments;
    }
}

/* The primitive's name, keys and parameters into p; refuses one that
 * would be too big. Returns 0 or -1 (reported). */
static int read_primitive(scn_ctx *c, const cJSON *spec, const char *path,
                          mesh_params *p)
{
    const char *keys[6] = {"primitive", "smooth_angle"};
    char noun[32], ns[32];
    int prim, bad = 0, rmin = 2;
    size_t n = 2;
    if (scn_get_enum(c, spec, path, "primitive", "primitive", prim_names,
                     COUNT(prim_names), &prim))
        return -1;
    default_params(p, prim);
    while (n < 6 && prim_keys[prim][n - 2]) {
        keys[n] = prim_keys[prim][n - 2];
        n++;
    }
    snprintf(noun, sizeof noun, "%s mesh", prim_names[prim]);
    bad |= scn_check_keys(c, spec, path, noun, keys, n) ? -1 : 0;
    bad |= scn_get_num(c, spec, path, "radius", &positive, &p->radius);
    bad |= scn_get_num(c, spec, path, "height", &positive, &p->height);
    bad |= scn_get_num(c, spec, path, "major", &positive, &p->major);
    bad |= scn_get_num(c, spec, path, "minor", &positive, &p->minor);
    bad |= scn_get_int(c, spec, path, "segments", 3, MAX_COUNT, &p->segments);
    if (prim == P_TORUS) rmin = 3;
    bad |= scn_get_int(c, spec, path, "rings", rmin, MAX_COUNT, &p->rings);
    bad |= scn_get_int(c, spec, path, "subdivisions", 0, 10, &p->subdiv);
    bad |= scn_get_bool(c, spec, path, "caps", &p->caps);
    bad |= scn_get_value(c, spec, path, "size",
                         prim == P_PLANE ? &pair_kind : &SCN_SCALE, &positive,
                         p->size);
    bad |= read_divisions(c, spec, path, p->div);
    if (!bad && polygons(p) > MAX_POLYGONS)
        return scn_err(c, path, 0, "this %s would have %s polygons; the limit "
                       "is 4000000", prim_names[prim], scn_fmt_num(ns, polygons(p)));
    return bad;
}

/* Walks the n-number vertex attribute at path: a flat array of numbers
 * or an array of n-number arrays. Without d3 and d2 it checks and returns
 * the count (-1 when bad, reported); with one of them it fills it. */
static long walk_attr(scn_ctx *c, const cJSON *a, const char *path,
                      const char *key, int n, vec3 *d3, vec2 *d2)
{
    const char *what = n == 3 ? "[x, y, z]" : "[u, v]";
    char ep[256];
    const cJSON *e, *x;
    float t[3] = {0, 0, 0};
    long count = 0, i = 0;
    int j = 0;
    bool flat = a->child && cJSON_IsNumber(a->child);
    for (e = a->child; e; e = e->next, i++) {
        if (flat) {
            if (!cJSON_IsNumber(e) || !isfinite(e->valuedouble))
                return scn_err(c, scn_joini(c, ep, sizeof ep, path, (int)i), 0,
                               "'%s' entry %ld must be a finite number", key, i);
            t[j++] = (float)e->valuedouble;
            if (j < n) continue;
            j = 0;
        } else {
            if (!cJSON_IsArray(e) || cJSON_GetArraySize(e) != n) x = NULL;
            else for (x = e->child, j = 0; x; x = x->next) {
                if (!cJSON_IsNumber(x) || !isfinite(x->valuedouble)) break;
                t[j++] = (float)x->valuedouble;
            }
            if (j != n || x)
                return scn_err(c, scn_joini(c, ep, sizeof ep, path, (int)i), 0,
                               "'%s' entry %ld must be %s", key, i, what);
            j = 0;
        }
        if (d3) d3[count] = v3(t[0], t[1], t[2]);
        if (d2) d2[count] = (vec2){t[0], t[1]};
        count++;
    }
    if (j)
        return scn_err(c, path, 0, "'%s' has %ld numbers, not a multiple of %d",
                       key, i, n);
    return count;
}

/* Checks one attribute of an inline mesh against the vertex count nv (or
 * sets it, for positions). Returns 0 or -1. */
static int check_attr(scn_ctx *c, const cJSON *spec, const char *path,
                      const char *key, int n, uint32_t *nv, bool *has)
{
    char p[256];
    const cJSON *a = scn_item(spec, key);
    long count;
    if (!a) return 0;
    scn_join(c, p, sizeof p, path, key);
    if (!cJSON_IsArray(a))
        return scn_err(c, p, 0, "'%s' must be an array of numbers or of %s",
                       key, n == 3 ? "[x, y, z]" : "[u, v]");
    if ((count = walk_attr(c, a, p, key, n, NULL, NULL)) < 0) return -1;
    if (has) *has = true;
    if (!has) *nv = (uint32_t)count;
    else if ((uint32_t)count != *nv)
        return scn_err(c, p, 0, "'%s' must have one entry per position (%lu), not %ld",
                       key, (unsigned long)*nv, count);
    return 0;
}

/* Reports what is wrong with corner k (value x) of face f. */
static int corner_error(scn_ctx *c, const char *path, uint32_t f, int k,
                        const cJSON *x, uint32_t nverts)
{
    char fp[256], ip[256];
    scn_joini(c, ip, sizeof ip, scn_joini(c, fp, sizeof fp, path, (int)f), k);
    if (!cJSON_IsNumber(x) || x->valuedouble != floor(x->valuedouble))
        return scn_err(c, ip, 0, "face %lu: corner %d is not a vertex index",
                       (unsigned long)f, k);
    return scn_err(c, ip, 0, "face %lu: index %.0f out of range (mesh has %lu "
                   "vertices)", (unsigned long)f, x->valuedouble,
                   (unsigned long)nverts);
}

/* Walks the faces; checks them (m NULL: counts into p) or fills m. */
static int walk_faces(scn_ctx *c, const cJSON *a, const char *path,
                      mesh_params *p, mesh *m)
{
    char fp[256];
    const cJSON *f, *x;
    uint32_t nf = 0, nc = 0;
    int k;
    for (f = a->child; f; f = f->next, nf++) {
        if (!m && !cJSON_IsArray(f))
            return scn_err(c, scn_joini(c, fp, sizeof fp, path, (int)nf), 0,
                           "face %lu must be an array of vertex indices",
                           (unsigned long)nf);
        if (!m && cJSON_GetArraySize(f) < 3)
            return scn_err(c, scn_joini(c, fp, sizeof fp, path, (int)nf), 0,
                           "face %lu has %d corners; a face needs at least 3",
                           (unsigned long)nf, cJSON_GetArraySize(f));
        if (m) m->face_start[nf] = nc;
        for (x = f->child, k = 0; x; x = x->next, k++, nc++) {
            double d = x->valuedouble;
            if (m) m->index[nc] = (uint32_t)d;
            else if (!cJSON_IsNumber(x) || d != floor(d) || d < 0 || d >= p->nverts)
                return corner_error(c, path, nf, k, x, p->nverts);
        }
    }
    p->nfaces = nf;
    p->ncorners = nc;
    return 0;
}

/* Checks an inline mesh, counting its vertices, faces and corners into p.
 * Returns 0 or -1 (reported). */
static int read_inline(scn_ctx *c, const cJSON *spec, const char *path,
                       mesh_params *p)
{
    char fp[256];
    const cJSON *faces = scn_item(spec, "faces");
    int bad = 0;
    scn_check_keys(c, spec, path, "inline mesh", inline_keys, COUNT(inline_keys));
    if (check_attr(c, spec, path, "positions", 3, &p->nverts, NULL)) return -1;
    bad |= check_attr(c, spec, path, "normals", 3, &p->nverts, &p->has_nrm);
    bad |= check_attr(c, spec, path, "uvs", 2, &p->nverts, &p->has_uv);
    if (!faces) return scn_err(c, path, 0, "an inline mesh needs 'faces'");
    scn_join(c, fp, sizeof fp, path, "faces");
    if (!cJSON_IsArray(faces))
        return scn_err(c, fp, 0, "'faces' must be an array of faces (arrays of vertex indices)");
    return walk_faces(c, faces, fp, p, NULL) | bad;
}

/* Checks spec into p. */
static int read_params(scn_ctx *c, const cJSON *spec, const char *path,
                       mesh_params *p)
{
    static const scn_range angle = {0.0, 180.0, 0};
    const char *saved = c->no_anim;
    int has = !!scn_item(spec, "primitive") + !!scn_item(spec, "file") +
              !!scn_item(spec, "positions");
    int r;
    float smooth = 180.0f;
    default_params(p, 0);
    if (has == 0)
        return scn_err(c, path, 0, "a mesh needs 'primitive', 'file' or 'positions'");
    if (has > 1)
        return scn_err(c, path, 0, "a mesh has one of 'primitive', 'file' or "
                       "'positions', not several");
    c->no_anim = "mesh parameters are the same for every frame";
    r = scn_get_num(c, spec, path, "smooth_angle", &angle, &smooth);
    if (scn_item(spec, "primitive")) {
        r |= read_primitive(c, spec, path, p);
    } else if (scn_item(spec, "file")) {
        p->kind = MK_FILE;
        scn_check_keys(c, spec, path, "mesh", file_keys, COUNT(file_keys));
        r |= scn_get_string(c, spec, path, "file", &p->file);
    } else {
        p->kind = MK_INLINE;
        r |= read_inline(c, spec, path, p);
    }
    p->smooth = smooth;
    c->no_anim = saved;
    return r;
}

/* Makes the primitive p describes. Returns 0 or -1 (out of memory). */
static int build_primitive(const mesh_params *p, mesh *m)
{
    switch (p->prim) {
    case P_SPHERE: return mesh_sphere(m, p->radius, p->segments, p->rings);
    case P_ICOSPHERE: return mesh_icosphere(m, p->radius, p->subdiv);
    case P_CUBE: return mesh_cube(m, v3(p->size[0], p->size[1], p->size[2]));
    case P_PLANE:
        return mesh_plane(m, p->size[0], p->size[1], p->div[0], p->div[1]);
    case P_CYLINDER: return mesh_cylinder(m, p->radius, p->height, p->segments, p->caps);
    case P_CONE: return mesh_cone(m, p->radius, p->height, p->segments, p->caps);
    default: return mesh_torus(m, p->major, p->minor, p->segments, p->rings);
    }
}

/* Fills a mesh from the checked inline spec (p holds its counts).
 * Returns 0 or -1 (out of memory). */
static int build_inline(scn_ctx *c, const cJSON *spec, mesh_params *p, mesh *m)
{
    if (mesh_alloc(m, p->nverts, p->nfaces, p->ncorners, p->has_nrm, p->has_uv))
        return -1;
    walk_attr(c, scn_item(spec, "positions"), "", "", 3, m->pos, NULL);
    if (p->has_nrm) walk_attr(c, scn_item(spec, "normals"), "", "", 3, m->nrm, NULL);
    if (p->has_uv) walk_attr(c, scn_item(spec, "uvs"), "", "", 2, NULL, m->uv);
    return walk_faces(c, scn_item(spec, "faces"), "", p, m);
}

/* Reads the mesh file of spec, resolved against dir. A file that cannot
 * be opened is placed at 'file' in the scene, one that cannot be read at
 * its own line; either fills fail and returns -1. */
static int build_file(scn_ctx *c, const mesh_params *p, const char *dir,
                      const char *path, mesh *m, sl_error *fail)
{
    char fp[256];
    char *full = scn_path_join(dir, p->file);
    FILE *f;
    int r = -1;
    if (!full) return scn_err(c, path, 0, "out of memory");
    scn_join(c, fp, sizeof fp, path, "file");
    f = fopen(full, "rb");
    if (!f) {
        scn_place(c, fp, fail, "cannot read mesh file '%s': %s", full, strerror(errno));
        goto done;
    }
    fclose(f);
    if (mesh_load_file(m, full, fail)) {
        snprintf(fail->path, sizeof fail->path, "%s", fp);
        goto done;
    }
    r = 0;
done:
    free(full);
    return r;
}

/* Frees a mesh made by build (NULL is fine). */
static void free_mesh(mesh *m)
{
    if (m) mesh_free(m);
    free(m);
}

/* Builds the mesh p describes, with vertex normals; NULL when that failed:
 * reported, or for a mesh file that could not be loaded, in fail. */
static mesh *build(scn_ctx *c, const cJSON *spec, const char *path,
                   mesh_params *p, const char *dir, sl_error *fail)
{
    mesh *m = calloc(1, sizeof *m);
    int r;
    if (!m) {
        scn_err(c, path, 0, "out of memory");
        return NULL;
    }
    if (p->kind == MK_FILE) r = build_file(c, p, dir, path, m, fail);
    else if ((r = p->kind == MK_PRIM ? build_primitive(p, m)
                                     : build_inline(c, spec, p, m)))
        scn_err(c, path, 0, "out of memory");
    if (!r && !m->nrm && (r = mesh_compute_normals(m, p->smooth)))
        scn_err(c, path, 0, "out of memory");
    if (!r) return m;
    free_mesh(m);
    return NULL;
}

/* Registers that spec resolved to mesh i. Returns 0 or -1 (out of
 * memory). */
static int add_ref(scn_doc *doc, const cJSON *spec, size_t i)
{
    if (doc->nrefs == doc->caprefs) {
        size_t cap = doc->caprefs ? doc->caprefs * 2 : 16;
        scn_meshref *a = realloc(doc->refs, cap * sizeof *a);
        if (!a) return -1;
        doc->refs = a;
        doc->caprefs = cap;
    }
    doc->refs[doc->nrefs].spec = spec;
    doc->refs[doc->nrefs++].mesh = i;
    return 0;
}

/* Adds a loaded mesh (m may be NULL: it failed) made from spec in dir,
 * taking m and dir over. Returns its index, or -1 when out of memory
 * (both freed). */
static long add_mesh(scn_doc *doc, const cJSON *spec, char *dir, mesh *m)
{
    if (doc->nmeshes == doc->capmeshes) {
        size_t cap = doc->capmeshes ? doc->capmeshes * 2 : 8;
        scn_mesh *a = realloc(doc->meshes, cap * sizeof *a);
        if (!a) {
            free_mesh(m);
            free(dir);
            return -1;
        }
        doc->meshes = a;
        doc->capmeshes = cap;
    }
    doc->meshes[doc->nmeshes].spec = spec;
    doc->meshes[doc->nmeshes].dir = dir;
    doc->meshes[doc->nmeshes].file = NULL;
    doc->meshes[doc->nmeshes].failure = NULL;
    doc->meshes[doc->nmeshes].m = m;
    return (long)doc->nmeshes++;
}

/* The mesh already made from this very spec node, or from an equal spec
 * in the same directory (another job's copy of the tree); -1 if none. */
static long find_loaded(const scn_doc *doc, const cJSON *spec, const char *dir)
{
    size_t i;
    for (i = 0; i < doc->nrefs; i++)
        if (doc->refs[i].spec == spec) return (long)doc->refs[i].mesh;
    if (!dir) return -1;
    for (i = 0; i < doc->nmeshes; i++)
        if (strcmp(doc->meshes[i].dir, dir) == 0 &&
            cJSON_Compare(doc->meshes[i].spec, spec, true))
            return (long)i;
    return -1;
}

/* The directory of the file that named the mesh file of the spec at
 * path: an include's own, or the scene's for an override. */
static char *file_dir(const scn_ctx *c, const char *path)
{
    char p[256], buf[512];
    scn_origin o;
    snprintf(p, sizeof p, "%s.file", path);
    scn_origin_of(c->tree, p, &o, buf, sizeof buf);
    return scn_dirname(c->doc->files[o.kind == ORG_SET ? 0 : o.file].file);
}

/* A mesh file that could not be loaded is not the scene's fault alone: it
 * is an error in diag, but only the jobs that need the mesh fail, so that
 * one missing file does not stop a whole job list. Returns 0, or -1 when
 * out of memory. */
static int defer_failure(scn_ctx *c, scn_mesh *sm, const sl_error *fail)
{
    size_t before = sl_diag_errors(c->diag);
    if (!(sm->failure = malloc(sizeof *sm->failure))) return -1;
    *sm->failure = *fail;
    scn_push_unique(c->diag, fail);
    c->loading->deferred += sl_diag_errors(c->diag) - before;
    return 0;
}

/* Loads the mesh of spec in dir into a new entry of doc. Returns its
 * index, or -1 when out of memory. */
static long load_mesh(scn_ctx *c, const cJSON *spec, const char *path,
                      mesh_params *p, char *dir)
{
    scn_doc *doc = c->loading;
    sl_error fail;
    mesh *m;
    long i;
    fail.message[0] = 0;
    m = build(c, spec, path, p, dir, &fail);
    if ((i = add_mesh(doc, spec, dir, m)) < 0 || p->kind != MK_FILE) return i;
    if (!(doc->meshes[i].file = scn_path_join(doc->meshes[i].dir, p->file))) return -1;
    if (!m && fail.message[0] && defer_failure(c, &doc->meshes[i], &fail)) return -1;
    return i;
}

int scn_mesh_spec(scn_ctx *c, const cJSON *spec, const char *path)
{
    scn_doc *doc = c->loading;
    mesh_params p;
    char *dir;
    long i;
    if (doc && (i = find_loaded(doc, spec, NULL)) >= 0)
        return doc->meshes[i].m || doc->meshes[i].failure ? 0 : -1;
    if (read_params(c, spec, path, &p)) return -1;
    if (!doc) return 0;
    dir = p.kind == MK_FILE ? file_dir(c, path) : scn_path_join("", "");
    if (!dir) return scn_err(c, path, 0, "out of memory");
    if ((i = find_loaded(doc, spec, dir)) >= 0) free(dir);
    else i = load_mesh(c, spec, path, &p, dir);
    if (i < 0 || add_ref(doc, spec, (size_t)i))
        return scn_err(c, path, 0, "out of memory");
    return doc->meshes[i].m || doc->meshes[i].failure ? 0 : -1;
}

/* Orders registrations by spec address, for bsearch. */
static int cmp_ref(const void *a, const void *b)
{
    uintptr_t x = (uintptr_t)((const scn_meshref *)a)->spec;
    uintptr_t y = (uintptr_t)((const scn_meshref *)b)->spec;
    return x < y ? -1 : x > y;
}

void scn_mesh_sort_refs(scn_doc *doc)
{
    if (doc->nrefs) qsort(doc->refs, doc->nrefs, sizeof *doc->refs, cmp_ref);
}

/* The entry spec resolved to at load time, or NULL. */
static const scn_mesh *lookup(const scn_doc *doc, const cJSON *spec)
{
    scn_meshref key, *r;
    key.spec = spec;
    if (!doc->nrefs) return NULL;
    r = bsearch(&key, doc->refs, doc->nrefs, sizeof key, cmp_ref);
    return r ? &doc->meshes[r->mesh] : NULL;
}

const mesh *scn_mesh_find(const scn_doc *doc, const cJSON *spec)
{
    const scn_mesh *sm = lookup(doc, spec);
    return sm ? sm->m : NULL;
}

const sl_error *scn_mesh_failure(const scn_doc *doc, const cJSON *spec)
{
    const scn_mesh *sm = lookup(doc, spec);
    return sm ? sm->failure : NULL;
}

void scn_mesh_free_all(scn_doc *doc)
{
    size_t i;
    for (i = 0; i < doc->nmeshes; i++) {
        free_mesh(doc->meshes[i].m);
        free(doc->meshes[i].dir);
        free(doc->meshes[i].file);
        free(doc->meshes[i].failure);
    }
    free(doc->meshes);
    free(doc->refs);
}
