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
 * A primitive of more than LIM_MESH_POLYGONS polygons is refused before any
 * work is done. */
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "array.h"
#include "mem.h"
#include "file.h"
#include "lim.h"
#include "scene_int.h"

/* smooth_angle: its default (every edge smooth) and its largest value. */
#define SMOOTH_DEFAULT 180.0f
#define SMOOTH_MAX 180.0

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
static const scn_kind pair_kind = {2, false, "[w, d]", false};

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
                      "divisions", 1, LIM_MESH_POLYGONS, &d[0]);
    bad |= scn_rd_int(c, v->child->next, scn_joini(c, ep, sizeof ep, p, 1),
                      "divisions", 1, LIM_MESH_POLYGONS, &d[1]);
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
    bad |= scn_get_const(c, spec, path, "radius", &SCN_NUMBER, &positive, &p->radius);
    bad |= scn_get_const(c, spec, path, "height", &SCN_NUMBER, &positive, &p->height);
    bad |= scn_get_const(c, spec, path, "major", &SCN_NUMBER, &positive, &p->major);
    bad |= scn_get_const(c, spec, path, "minor", &SCN_NUMBER, &positive, &p->minor);
    bad |= scn_get_int(c, spec, path, "segments", 3, LIM_MESH_POLYGONS, &p->segments);
    if (prim == P_TORUS) rmin = 3;
    bad |= scn_get_int(c, spec, path, "rings", rmin, LIM_MESH_POLYGONS, &p->rings);
    bad |= scn_get_int(c, spec, path, "subdivisions", 0, 10, &p->subdiv);
    bad |= scn_get_bool(c, spec, path, "caps", &p->caps);
    bad |= scn_get_const(c, spec, path, "size",
                         prim == P_PLANE ? &pair_kind : &SCN_SCALE, &positive,
                         p->size);
    bad |= read_divisions(c, spec, path, p->div);
    if (!bad && polygons(p) > LIM_MESH_POLYGONS)
        return scn_err(c, path, 0, "this %s would have %s polygons; the limit "
                       "is %d", prim_names[prim], scn_fmt_num(ns, polygons(p)),
                       LIM_MESH_POLYGONS);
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
            if (!scn_is_float(e))
                return scn_err(c, scn_joini(c, ep, sizeof ep, path, (int)i), 0,
                               "'%s' entry %ld must be a finite number, at most %g in size",
                               key, i, FLT_MAX);
            t[j++] = (float)e->valuedouble;
            if (j < n) continue;
            j = 0;
        } else {
            if (!cJSON_IsArray(e) || cJSON_GetArraySize(e) != n) x = NULL;
            else for (x = e->child, j = 0; x; x = x->next) {
                if (!scn_is_float(x)) break;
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
    static const scn_range angle = {0.0, SMOOTH_MAX, 0};
    const char *saved = c->no_anim;
    int has = !!scn_item(spec, "primitive") + !!scn_item(spec, "file") +
              !!scn_item(spec, "positions");
    int r;
    float smooth = SMOOTH_DEFAULT;
    default_params(p, 0);
    if (has == 0)
        return scn_err(c, path, 0, "a mesh needs 'primitive', 'file' or 'positions'");
    if (has > 1)
        return scn_err(c, path, 0, "a mesh has one of 'primitive', 'file' or "
                       "'positions', not several");
    c->no_anim = "mesh parameters are the same for every frame";
    r = scn_get_const(c, spec, path, "smooth_angle", &SCN_NUMBER, &angle, &smooth);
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

/* The registry's loader of mesh files: the mesh of e->path with vertex
 * normals, or NULL with e->failure filled (placed by the caller when the
 * file cannot even be opened). */
static void *load_mesh_file(ast_entry *e)
{
    FILE *f = fopen(e->path, "rb");
    char hint[512], msg[256];
    mesh *m;
    int why = errno;
    if (!f) {
        err_set(&e->failure, NULL, 0, 0, NULL, "cannot read mesh file '%s': %s%s", e->path,
                file_reason(why, msg, sizeof msg),
                scn_missing_hint(e->path, why, hint, sizeof hint));
        return NULL;
    }
    fclose(f);
    if (!(m = mem_calloc(1, sizeof *m))) {
        err_set(&e->failure, e->path, 0, 0, NULL, "out of memory");
        return NULL;
    }
    if (mesh_load_file(m, e->path, e->threads, &e->failure)) {
        mem_free(m);
        return NULL;
    }
    if (!m->nrm && mesh_compute_normals(m, e->opt.smooth_angle, e->threads)) {
        err_set(&e->failure, e->path, 0, 0, NULL, "out of memory");
        scn_free_asset(AST_MESH, m);
        return NULL;
    }
    mesh_pack(m);
    return m;
}


/* The key of a mesh file whose normals are made at smooth, and the key
 * path (into fp) of its name in the spec at path. */
static ast_options file_options(float smooth, const char *path, char *fp, size_t size)
{
    ast_options opt;
    memset(&opt, 0, sizeof opt);
    opt.smooth_angle = smooth;
    snprintf(fp, size, "%s.file", path);
    return opt;
}

/* The mesh file of the spec at path, through the registry (scn_asset).
 * Returns 0, or -1 when out of memory. */
static int file_mesh(scn_ctx *c, const mesh_params *p, const char *path,
                     scn_spec *sp)
{
    char fp[256];
    ast_options opt = file_options(p->smooth, path, fp, sizeof fp);
    const ast_entry *e;
    if (!(e = scn_asset(c, AST_MESH, fp, p->file, &opt, load_mesh_file, "mesh file")))
        return -1;
    sp->m = e->data;
    sp->failure = e->data ? NULL : &e->failure;
    return 0;
}

void scn_mesh_ahead(scn_ctx *c, const cJSON *spec, const char *path, scn_ahead *a)
{
    const cJSON *file = scn_item(spec, "file"), *angle = scn_item(spec, "smooth_angle");
    char fp[256];
    ast_options opt;
    if (!cJSON_IsString(file) ||
        (angle && !(cJSON_IsNumber(angle) && angle->valuedouble >= 0.0 &&
                    angle->valuedouble <= SMOOTH_MAX)))
        return;
    opt = file_options(angle ? (float)angle->valuedouble : SMOOTH_DEFAULT, path, fp, sizeof fp);
    scn_ahead_add(c, a, AST_MESH, fp, file->valuestring, &opt, load_mesh_file);
}

/* Builds the primitive or inline mesh p describes, with vertex normals,
 * into the model. Returns 0, or -1 when out of memory. */
static int own_mesh(scn_ctx *c, const cJSON *spec, mesh_params *p, scn_spec *sp)
{
    scn_doc *model = c->loading->model;
    mesh *m = mem_calloc(1, sizeof *m), **a;
    int r = !m || (p->kind == MK_PRIM ? build_primitive(p, m) : build_inline(c, spec, p, m));
    if (!r && !m->nrm) r = mesh_compute_normals(m, p->smooth, model->assets.threads);
    if (!r) mesh_pack(m);
    a = r ? NULL : arr_grow(model->meshes, &model->capmeshes, model->nmeshes + 1, sizeof *a);
    if (!a) {
        if (m && !r) mesh_free(m);
        mem_free(m);
        return -1;
    }
    model->meshes = a;
    model->meshes[model->nmeshes++] = m;
    sp->m = m;
    return 0;
}

/* The slot of content in ld's spec index (nslots > 0): the one holding
 * its spec, or the empty one where it goes. */
static size_t spec_slot(const scn_loader *ld, const cJSON *content)
{
    size_t mask = ld->nslots - 1;
    size_t i = (size_t)(((uintptr_t)content >> 4) * 2654435761u) & mask;
    while (ld->spec_slots[i] && ld->specs[ld->spec_slots[i] - 1].content != content)
        i = (i + 1) & mask;
    return i;
}

/* The spec already seen with this content, or NULL: a hash lookup, so
 * that a scene of many inline meshes loads in linear time. */
static const scn_spec *find_spec(const scn_loader *ld, const cJSON *content)
{
    size_t i;
    if (!ld->nslots) return NULL;
    i = spec_slot(ld, content);
    return ld->spec_slots[i] ? &ld->specs[ld->spec_slots[i] - 1] : NULL;
}

/* Indexes the last spec, doubling the index first when it would be more
 * than half full. Returns 0, or -1 when out of memory (the spec is then
 * not found again, only built again). */
static int index_spec(scn_loader *ld)
{
    size_t k;
    if (2 * ld->nspecs > ld->nslots) {
        size_t n = ld->nslots ? 2 * ld->nslots : 64;
        size_t *slots = mem_calloc(n, sizeof *slots);
        if (!slots) return -1;
        mem_free(ld->spec_slots);
        ld->spec_slots = slots;
        ld->nslots = n;
        for (k = 0; k + 1 < ld->nspecs; k++)
            ld->spec_slots[spec_slot(ld, ld->specs[k].content)] = k + 1;
    }
    ld->spec_slots[spec_slot(ld, ld->specs[ld->nspecs - 1].content)] = ld->nspecs;
    return 0;
}

int scn_mesh_spec(scn_ctx *c, const cJSON *spec, const char *path,
                  const mesh **m, const sl_error **failure)
{
    scn_loader *ld = c->loading;
    const scn_spec *seen = find_spec(ld, spec->child);
    scn_spec sp, *a;
    mesh_params p;
    int r;
    if (!seen) {
        memset(&sp, 0, sizeof sp);
        sp.content = spec->child;
        if (read_params(c, spec, path, &p) == 0 &&
            (p.kind == MK_FILE ? file_mesh(c, &p, path, &sp) : own_mesh(c, spec, &p, &sp)))
            return scn_err(c, path, 0, "out of memory");
        if (!(a = arr_grow(ld->specs, &ld->capspecs, ld->nspecs + 1, sizeof *a)))
            return scn_err(c, path, 0, "out of memory");
        ld->specs = a;
        ld->specs[ld->nspecs] = sp;
        seen = &ld->specs[ld->nspecs++];
        if (index_spec(ld)) return scn_err(c, path, 0, "out of memory");
    }
    *m = seen->m;
    *failure = seen->failure;
    r = seen->m || seen->failure ? 0 : -1;
    return r;
}
