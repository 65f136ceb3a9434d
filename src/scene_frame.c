/* A whole scene tree read into one frame: the top level, named materials,
 * lights, and objects with their meshes, materials and transforms. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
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
    const cJSON *v = scn_item(root, key);
    if (!v || (named ? cJSON_IsObject(v) : cJSON_IsArray(v))) return v;
    scn_err(c, key, 0, "'%s' must be %s", key,
            named ? "an object of named entries" : "an array");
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
    names = malloc((size_t)(n ? n : 1) * sizeof *names);
    if (!names) return NULL;
    i = 0;
    cJSON_ArrayForEach(e, map) names[i++] = e->string;
    near = js_suggest(name, names, (size_t)n);
    if (near) scn_err(c, path, 0, "no %s named '%s' (did you mean '%s'?)", what, name, near);
    else scn_err(c, path, 0, "no %s named '%s'", what, name);
    free(names);
    return NULL;
}

/* Every named mesh, loaded at load time whether objects use it or not. */
static void load_named_meshes(scn_ctx *c, const cJSON *root)
{
    char p[256];
    const cJSON *e;
    cJSON_ArrayForEach(e, scn_section(c, root, "meshes", true)) {
        scn_join(c, p, sizeof p, "meshes", e->string);
        if (scn_need_object(c, e, p, e->string) == 0) scn_mesh_spec(c, e, p);
    }
}

/* The object's mesh: a name or an inline spec. */
static int read_object_mesh(scn_ctx *c, const cJSON *root, const cJSON *v,
                            const char *path, scn_object *out)
{
    char p[256], sp[256];
    const cJSON *spec = scn_item(v, "mesh");
    const char *specpath = scn_join(c, p, sizeof p, path, "mesh");
    if (!spec) return scn_err(c, path, 0, "an object needs 'mesh'");
    if (cJSON_IsString(spec)) {
        spec = find_named(c, scn_item(root, "meshes"), spec->valuestring, p,
                          "mesh", NULL);
        if (!spec) return -1;
        specpath = scn_join(c, sp, sizeof sp, "meshes", spec->string);
    } else if (!cJSON_IsObject(spec)) {
        return scn_err(c, p, 0, "'mesh' must be a mesh name or a mesh object");
    }
    if (c->loading) return scn_mesh_spec(c, spec, specpath);
    out->mesh = scn_mesh_find(c->doc, spec);
    if (!out->mesh && !c->failure) c->failure = scn_mesh_failure(c->doc, spec);
    return 0;
}

/* The object's material: a name (index into the named ones), inline (the
 * next inline slot) or absent (the default, last slot). */
static int read_object_material(scn_ctx *c, const cJSON *root, const cJSON *v,
                                const char *path, scn_frame *f, int *next_inline,
                                scn_object *out)
{
    char p[256];
    const cJSON *m = scn_item(v, "material");
    int i = f->nmaterials - 1;
    scn_join(c, p, sizeof p, path, "material");
    if (cJSON_IsString(m)) {
        if (!find_named(c, scn_item(root, "materials"), m->valuestring, p,
                        "material", &i))
            return -1;
    } else if (cJSON_IsObject(m)) {
        i = (*next_inline)++;
        if (scn_read_material(c, m, p, &f->materials[i])) return -1;
    } else if (m) {
        return scn_err(c, p, 0, "'material' must be a material name or a material object");
    }
    out->mat = &f->materials[i];
    return 0;
}

/* M = T * Rz * Ry * Rx * S. */
static int read_transform(scn_ctx *c, const cJSON *v, const char *path,
                          scn_object *out)
{
    vec3 t = v3(0, 0, 0), r = v3(0, 0, 0), s = v3(1, 1, 1);
    int bad = 0;
    bad |= scn_get_vec3(c, v, path, "translate", &SCN_VEC3, NULL, &t);
    bad |= scn_get_vec3(c, v, path, "rotate", &SCN_VEC3, NULL, &r);
    bad |= scn_get_vec3(c, v, path, "scale", &SCN_SCALE, NULL, &s);
    out->model = m4_mul(m4_translate(t),
                        m4_mul(m4_rotate(2, r.z),
                               m4_mul(m4_rotate(1, r.y),
                                      m4_mul(m4_rotate(0, r.x), m4_scale(s)))));
    out->normal = m4_normal_matrix(&out->model);
    return bad;
}

/* One object: mesh, material, transform and shading into out. Returns 0
 * or -1 (reported; out keeps what was valid). */
static int read_object(scn_ctx *c, const cJSON *root, const cJSON *v,
                       const char *path, scn_frame *f, int *next_inline,
                       scn_object *out)
{
    int shading = (int)f->render.shading, bad = 0;
    memset(out, 0, sizeof *out);
    out->mat = &f->materials[f->nmaterials - 1];
    if (!cJSON_IsObject(v))
        return scn_err(c, path, 0, "an entry of 'objects' must be an object");
    scn_check_keys(c, v, path, "object", object_keys, COUNT(object_keys));
    bad |= scn_get_string(c, v, path, "name", &out->name);
    bad |= read_object_mesh(c, root, v, path, out);
    bad |= read_object_material(c, root, v, path, f, next_inline, out);
    bad |= read_transform(c, v, path, out);
    bad |= scn_get_enum(c, v, path, "shading", "shading", scn_shadings, 3, &shading);
    out->shading = (shade_mode)(c->doc->shading >= 0 ? c->doc->shading : shading);
    return bad;
}

/* Allocates the material slots: the named ones, one per inline material,
 * and the default; reads the named ones. *nnamed is where the inline ones
 * start. Returns 0 or -1 (out of memory). */
static int read_materials(scn_ctx *c, const cJSON *root, scn_frame *f,
                          int *nnamed)
{
    char p[256];
    const cJSON *mats = scn_section(c, root, "materials", true), *e;
    const cJSON *objs = scn_section(c, root, "objects", false);
    int i = 0, n = mats ? cJSON_GetArraySize(mats) : 0;
    *nnamed = n;
    cJSON_ArrayForEach(e, objs) n += cJSON_IsObject(scn_item(e, "material"));
    f->materials = calloc((size_t)n + 1, sizeof *f->materials);
    if (!f->materials) return -1;
    f->nmaterials = n + 1;
    scn_default_material(&f->materials[n]);
    cJSON_ArrayForEach(e, mats) {
        scn_join(c, p, sizeof p, "materials", e->string);
        scn_default_material(&f->materials[i]);
        if (scn_need_object(c, e, p, e->string) == 0)
            scn_read_material(c, e, p, &f->materials[i]);
        i++;
    }
    return 0;
}

/* Every light into f. Returns 0 or -1 (out of memory). */
static int read_lights(scn_ctx *c, const cJSON *root, scn_frame *f)
{
    char p[256];
    const cJSON *lights = scn_section(c, root, "lights", false), *e;
    int n = lights ? cJSON_GetArraySize(lights) : 0;
    if (n && !(f->lights = calloc((size_t)n, sizeof *f->lights))) return -1;
    cJSON_ArrayForEach(e, lights) {
        scn_joini(c, p, sizeof p, "lights", f->nlights);
        scn_read_light(c, e, p, &f->lights[f->nlights++]);
    }
    return 0;
}

/* Every object into f; inline materials take the slots from next_inline
 * on. Returns 0 or -1 (out of memory). */
static int read_objects(scn_ctx *c, const cJSON *root, scn_frame *f,
                        int next_inline)
{
    char p[256];
    const cJSON *objs = scn_item(root, "objects"), *e;
    int n = cJSON_IsArray(objs) ? cJSON_GetArraySize(objs) : 0;
    if (!n) return 0;
    if (!(f->objects = calloc((size_t)n, sizeof *f->objects))) return -1;
    cJSON_ArrayForEach(e, objs) {
        scn_joini(c, p, sizeof p, "objects", f->nobjects);
        read_object(c, root, e, p, f, &next_inline, &f->objects[f->nobjects++]);
    }
    return 0;
}

void scn_read_constrained(scn_ctx *c)
{
    char p[256];
    const cJSON *root = c->tree->root, *e;
    camera cam;
    light l;
    int i = 0;
    scn_default_camera(&cam);
    scn_read_camera(c, scn_item(root, "camera"), "camera", &cam);
    cJSON_ArrayForEach(e, scn_section(c, root, "lights", false))
        scn_read_light(c, e, scn_joini(c, p, sizeof p, "lights", i++), &l);
}

int scn_read_frame(scn_ctx *c, scn_frame *out, sl_error *err)
{
    const cJSON *root = c->tree->root;
    int nnamed = 0;
    memset(out, 0, sizeof *out);
    scn_default_render(&out->render);
    scn_default_camera(&out->camera);
    out->ambient = v3(0.1f, 0.1f, 0.1f);
    scn_check_top(c, root, false);
    scn_read_render(c, scn_item(root, "render"), "render", &out->render);
    scn_read_camera(c, scn_item(root, "camera"), "camera", &out->camera);
    scn_get_vec3(c, root, "", "ambient", &SCN_COLOUR, NULL, &out->ambient);
    if (c->loading) load_named_meshes(c, root);
    if (read_materials(c, root, out, &nnamed) || read_lights(c, root, out) ||
        read_objects(c, root, out, nnamed)) {
        scn_frame_free(out);
        return err_set(err, NULL, 0, 0, NULL, "out of memory");
    }
    if (c->failure) {
        scn_frame_free(out);
        *err = *c->failure;
        return -1;
    }
    return 0;
}
