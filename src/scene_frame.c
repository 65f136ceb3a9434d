/* A scene tree compiled into a view of the model: the top level, named
 * materials, lights, and objects with their meshes, materials and
 * transforms; a job's view shares what its overrides leave alone. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "mem.h"
#include "lim.h"
#include "scene_int.h"

#define COUNT(a) (sizeof(a) / sizeof(a)[0])

static const char *const top_keys[] = {"scanlit", "include", "render", "camera",
                                       "ambient", "materials", "meshes",
                                       "lights", "objects", "jobs"};
static const char *const not_included[] = {"render", "camera", "ambient", "jobs"};
static const char *const object_keys[] = {"mesh", "material", "translate",
                                          "rotate", "scale", "shading", "name"};

void scn_check_top(scn_ctx *c, const cJSON *root, bool included)
{
    size_t i;
    scn_check_keys(c, root, "", included ? "an included file" : "scene",
                   top_keys, COUNT(top_keys));
    for (i = 0; included && i < COUNT(not_included); i++)
        if (scn_item(root, not_included[i]))
            scn_err(c, not_included[i], 1, "'%s' is not allowed in an included "
                    "file (only materials, meshes, lights and objects)",
                    not_included[i]);
    scn_check_version(c, root);
}

void scn_check_version(scn_ctx *c, const cJSON *root)
{
    char ns[32];
    const cJSON *v = scn_item(root, "scanlit");
    if (v && !cJSON_IsNumber(v))
        scn_err(c, "scanlit", 0, "'scanlit' must be 1 (the format version)");
    else if (v && v->valuedouble != 1.0)
        scn_err(c, "scanlit", 0, "'scanlit' must be 1 (the format version), not %s",
                scn_fmt_num(ns, v->valuedouble));
}

const cJSON *scn_section(scn_ctx *c, const cJSON *root, const char *key,
                         bool named)
{
    char what[SCN_DESCRIBE];
    const cJSON *v = scn_item(root, key);
    if (!v || (named ? cJSON_IsObject(v) : cJSON_IsArray(v))) return v;
    scn_err(c, key, 0, "'%s' must be %s, not %s", key,
            named ? "an object of named entries" : "an array", scn_describe(what, v));
    return NULL;
}

/* The entry of the named section map called name, with its index; NULL
 * (reported: "no material named 'rde' (did you mean 'red'?)") if none. */
static const cJSON *find_named(scn_ctx *c, const cJSON *map, const char *name,
                               const char *path, const char *what, int *index)
{
    const cJSON *e;
    const char **names, *near = NULL;
    int i = 0, n;
    if (!cJSON_IsObject(map)) map = NULL;
    n = cJSON_GetArraySize(map);
    cJSON_ArrayForEach(e, map) {
        if (strcmp(e->string, name) == 0) {
            if (index) *index = i;
            return e;
        }
        i++;
    }
    if (!c->diag) return NULL;
    names = mem_malloc((size_t)(n ? n : 1) * sizeof *names);
    if (!names) return NULL;
    i = 0;
    cJSON_ArrayForEach(e, map) names[i++] = e->string;
    near = js_suggest(name, names, (size_t)n);
    if (near) scn_err(c, path, 0, "no %s named '%s' (did you mean '%s'?)", what, name, near);
    else scn_err(c, path, 0, "no %s named '%s'", what, name);
    mem_free(names);
    return NULL;
}

/* Every named mesh, loaded whether objects use it or not. */
static void load_named_meshes(scn_ctx *c, const cJSON *root)
{
    char p[256];
    const cJSON *e;
    const mesh *m;
    const sl_error *failure;
    cJSON_ArrayForEach(e, scn_section(c, root, "meshes", true)) {
        scn_join(c, p, sizeof p, "meshes", e->string);
        if (scn_need_object(c, e, p, e->string) == 0)
            scn_mesh_spec(c, e, p, &m, &failure);
    }
}

/* Loads the files root's meshes, materials and objects name side by
 * side, ahead of compiling them (ast_prefetch), which then finds them
 * loaded. */
static void load_ahead(scn_ctx *c, const cJSON *root)
{
    char p[256], q[256];
    const cJSON *meshes = scn_item(root, "meshes"), *mats = scn_item(root, "materials");
    const cJSON *objs = scn_item(root, "objects"), *e;
    scn_ahead a;
    int i = 0;
    memset(&a, 0, sizeof a);
    if (cJSON_IsObject(meshes))
        cJSON_ArrayForEach(e, meshes)
            scn_mesh_ahead(c, e, scn_join(c, p, sizeof p, "meshes", e->string), &a);
    if (cJSON_IsObject(mats))
        cJSON_ArrayForEach(e, mats)
            scn_material_ahead(c, e, scn_join(c, p, sizeof p, "materials", e->string), &a);
    if (cJSON_IsArray(objs))
        cJSON_ArrayForEach(e, objs) {
            scn_joini(c, p, sizeof p, "objects", i++);
            if (cJSON_IsObject(scn_item(e, "mesh")))
                scn_mesh_ahead(c, scn_item(e, "mesh"), scn_join(c, q, sizeof q, p, "mesh"), &a);
            if (cJSON_IsObject(scn_item(e, "material")))
                scn_material_ahead(c, scn_item(e, "material"),
                                   scn_join(c, q, sizeof q, p, "material"), &a);
        }
    scn_ahead_load(c, &a);
}

/* The object's mesh: a name or an inline spec. */
static int read_object_mesh(scn_ctx *c, const cJSON *root, const cJSON *v,
                            const char *path, scn_object_def *out)
{
    char p[256], sp[256], what[SCN_DESCRIBE];
    const cJSON *spec = scn_item(v, "mesh");
    const char *specpath = scn_join(c, p, sizeof p, path, "mesh");
    if (!spec) return scn_err(c, path, 0, "an object needs 'mesh'");
    if (cJSON_IsString(spec)) {
        spec = find_named(c, scn_item(root, "meshes"), spec->valuestring, p,
                          "mesh", NULL);
        if (!spec) return -1;
        specpath = scn_join(c, sp, sizeof sp, "meshes", spec->string);
    } else if (!cJSON_IsObject(spec)) {
        return scn_err(c, p, 0, "'mesh' must be a mesh name or a mesh object, not %s",
                       scn_describe(what, spec));
    }
    return scn_mesh_spec(c, spec, specpath, &out->mesh, &out->failure);
}

/* The materials being compiled: the slots, and where the inline ones go. */
typedef struct mat_slots {
    scn_material_def *defs;
    int n, next_inline;
} mat_slots;

/* The object's material: a name (index into the named ones), inline (the
 * next inline slot) or absent (the default, last slot). */
static int read_object_material(scn_ctx *c, const cJSON *root, const cJSON *v,
                                const char *path, mat_slots *ms,
                                scn_object_def *out)
{
    char p[256], what[SCN_DESCRIBE];
    const cJSON *m = scn_item(v, "material");
    int i = ms->n - 1;
    scn_join(c, p, sizeof p, path, "material");
    if (cJSON_IsString(m)) {
        if (!find_named(c, scn_item(root, "materials"), m->valuestring, p,
                        "material", &i))
            return -1;
    } else if (cJSON_IsObject(m)) {
        i = ms->next_inline++;
        if (scn_read_material(c, m, p, &ms->defs[i])) return -1;
    } else if (m) {
        return scn_err(c, p, 0, "'material' must be a material name or a material object, "
                       "not %s", scn_describe(what, m));
    }
    out->material = i;
    return 0;
}

/* How a message names the mesh of object v: 'name', or the file. */
static const char *mesh_name(const cJSON *v)
{
    static const char *const inline_mesh = "(inline)";
    const cJSON *m = scn_item(v, "mesh");
    if (cJSON_IsString(m)) return m->valuestring;
    if (cJSON_IsString(scn_item(m, "file"))) return scn_item(m, "file")->valuestring;
    return inline_mesh;
}

/* A copy of s kept by the model; NULL when out of memory. */
static const char *keep_string(scn_ctx *c, const char *s)
{
    return scn_keep(c->loading->model, mem_strdup(s));
}

/* One object: mesh, material, transform and shading into out. Returns 0
 * or -1 (reported; out keeps what was valid). */
static int read_object(scn_ctx *c, const cJSON *root, const cJSON *v,
                       const char *path, mat_slots *ms, scn_object_def *out)
{
    const char *name = NULL;
    int bad = 0;
    memset(out, 0, sizeof *out);
    out->material = ms->n - 1;
    out->shading = -1;
    out->scale.v[0] = out->scale.v[1] = out->scale.v[2] = 1.0f;
    if (!cJSON_IsObject(v))
        return scn_err(c, path, 0, "an entry of 'objects' must be an object");
    scn_check_keys(c, v, path, "object", object_keys, COUNT(object_keys));
    bad |= scn_get_string(c, v, path, "name", &name);
    if (name && !(out->name = keep_string(c, name))) bad |= scn_err(c, path, 0, "out of memory");
    bad |= read_object_mesh(c, root, v, path, out);
    bad |= read_object_material(c, root, v, path, ms, out);
    if (!bad && out->mesh && !out->mesh->uv && ms->defs[out->material].texture)
        bad |= scn_err(c, path, 0, "object '%s' has a textured material, but its mesh '%s' "
                       "has no uvs (a mesh file needs vt or u v, an inline mesh 'uvs')",
                       name ? name : path, mesh_name(v));
    bad |= scn_get_value(c, v, path, "translate", &SCN_VEC3, NULL, &out->translate);
    bad |= scn_get_value(c, v, path, "rotate", &SCN_VEC3, NULL, &out->rotate);
    bad |= scn_get_value(c, v, path, "scale", &SCN_SCALE, NULL, &out->scale);
    bad |= scn_get_enum(c, v, path, "shading", "shading", scn_shadings, SHADE_COUNT, &out->shading);
    return bad;
}

/* An array of n entries of size bytes kept by the model (n may be 0). */
static void *keep_array(scn_ctx *c, size_t n, size_t size)
{
    return scn_keep(c->loading->model, mem_calloc(n ? n : 1, size));
}

/* The materials and objects of root into out: the material slots are the
 * named ones, one per inline material, and the default. Objects that
 * would draw more than LIM_FRAME_POLYGONS polygons in all are reported.
 * Returns 0 or -1 (out of memory). */
static int read_objects(scn_ctx *c, const cJSON *root, scn_view *out)
{
    char p[256];
    const cJSON *mats = scn_section(c, root, "materials", true), *e;
    const cJSON *objs = scn_section(c, root, "objects", false);
    mat_slots ms;
    scn_object_def *od;
    double polygons = 0;
    int i = 0, nobj = objs ? cJSON_GetArraySize(objs) : 0;
    ms.n = mats ? cJSON_GetArraySize(mats) : 0;
    ms.next_inline = ms.n;
    cJSON_ArrayForEach(e, objs) ms.n += cJSON_IsObject(scn_item(e, "material"));
    ms.n++;
    if (!(ms.defs = keep_array(c, (size_t)ms.n, sizeof *ms.defs)) ||
        !(od = keep_array(c, (size_t)nobj, sizeof *od)))
        return -1;
    cJSON_ArrayForEach(e, mats) {
        scn_join(c, p, sizeof p, "materials", e->string);
        scn_default_material(&ms.defs[i]);
        if (scn_need_object(c, e, p, e->string) == 0)
            scn_read_material(c, e, p, &ms.defs[i]);
        i++;
    }
    scn_default_material(&ms.defs[ms.n - 1]);
    i = 0;
    cJSON_ArrayForEach(e, objs) {
        scn_joini(c, p, sizeof p, "objects", i);
        read_object(c, root, e, p, &ms, &od[i]);
        if (od[i].mesh) polygons += od[i].mesh->nfaces;
        i++;
    }
    if (polygons > LIM_FRAME_POLYGONS)
        scn_err(c, "objects", 0, "the objects would draw %.0f polygons in all; the limit "
                "is %d", polygons, LIM_FRAME_POLYGONS);
    out->materials = ms.defs;
    out->nmaterials = ms.n;
    out->objects = od;
    out->nobjects = nobj;
    return 0;
}

/* The lights of root into out; more than LIM_LIGHTS_MAX are reported and
 * none read. Returns 0 or -1 (out of memory). */
static int read_lights(scn_ctx *c, const cJSON *root, scn_view *out)
{
    char p[256];
    const cJSON *lights = scn_section(c, root, "lights", false), *e;
    scn_light_def *ld;
    int n = lights ? cJSON_GetArraySize(lights) : 0, i = 0;
    if (n > LIM_LIGHTS_MAX) {
        scn_err(c, "lights", 0, "the scene has %d lights; the limit is %d", n, LIM_LIGHTS_MAX);
        n = 0;
        lights = NULL;
    }
    if (!(ld = keep_array(c, (size_t)n, sizeof *ld))) return -1;
    cJSON_ArrayForEach(e, lights) {
        scn_joini(c, p, sizeof p, "lights", i);
        scn_read_light(c, e, p, &ld[i++]);
    }
    out->lights = ld;
    out->nlights = n;
    return 0;
}

/* Whether a job's view tree still shares the sections keys of its
 * scene's tree. */
static bool shares(const cJSON *root, const scn_scene *shared,
                   const char *const *keys, size_t n)
{
    size_t i;
    if (!shared) return false;
    for (i = 0; i < n; i++)
        if (!js_is_shared(scn_item(root, keys[i]), scn_item(shared->tree.root, keys[i])))
            return false;
    return true;
}

int scn_compile_view(scn_ctx *c, const scn_scene *shared, scn_view *out)
{
    static const char *const object_sections[] = {"materials", "objects", "meshes"};
    static const char *const light_sections[] = {"lights"};
    const cJSON *root = c->tree->root;
    memset(out, 0, sizeof *out);
    scn_default_render(&out->render);
    scn_default_camera(&out->camera);
    out->ambient.v[0] = out->ambient.v[1] = out->ambient.v[2] = 0.1f;
    scn_check_top(c, root, false);
    scn_read_render(c, scn_item(root, "render"), "render", &out->render);
    scn_read_camera(c, scn_item(root, "camera"), "camera", &out->camera);
    scn_get_value(c, root, "", "ambient", &SCN_COLOUR, NULL, &out->ambient);
    if (shares(root, shared, object_sections, COUNT(object_sections))) {
        out->materials = shared->view.materials;
        out->nmaterials = shared->view.nmaterials;
        out->objects = shared->view.objects;
        out->nobjects = shared->view.nobjects;
    } else {
        int failed;
        load_ahead(c, root);
        load_named_meshes(c, root);
        failed = read_objects(c, root, out);
        ast_drop_unclaimed(&c->loading->model->assets);
        if (failed) return -1;
    }
    if (shares(root, shared, light_sections, COUNT(light_sections))) {
        out->lights = shared->view.lights;
        out->nlights = shared->view.nlights;
    } else if (read_lights(c, root, out)) {
        return -1;
    }
    return 0;
}

int scn_check_view(scn_ctx *c, const scn_view *v, float frame)
{
    char p[256];
    const cJSON *root = c->tree->root, *e;
    int i = 0, before = c->errors;
    scn_check_camera(c, scn_item(root, "camera"), "camera", &v->camera, frame);
    cJSON_ArrayForEach(e, scn_section(c, root, "lights", false)) {
        if (i < v->nlights && cJSON_IsObject(e))
            scn_check_light(c, e, scn_joini(c, p, sizeof p, "lights", i), &v->lights[i], frame);
        i++;
    }
    return c->errors - before;
}
