/* The render, camera, material and light sections: defaults from the
 * scene format, every key's type and range, and the checks that tie keys
 * together (near < far, what applies to which light type). */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "lim.h"
#include "scene_int.h"

static const char *const render_keys[] = {
    "width", "height", "shading", "specular", "samples", "perspective_correct",
    "background", "cull", "encoding", "png_bits", "alpha", "exr_pixel", "aovs"};
static const char *const speculars[] = {"blinn-phong", "phong"};
static const char *const culls[] = {"back", "front", "none"};
static const char *const encodings[] = {"srgb", "linear"};
static const char *const exr_pixels[] = {"half", "float"};
static const char *const aov_names[] = {"depth", "normal"};

static const char *const camera_keys[] = {"type", "position", "target", "up",
                                          "fov", "height", "near", "far", "fit"};
static const char *const camera_types[] = {"perspective", "orthographic"};

static const char *const material_keys[] = {
    "diffuse", "ambient", "specular", "shininess", "emission", "color",
    "two_sided", "texture", "texture_wrap", "texture_filter",
    "texture_anisotropy", "texture_encoding"};
/* In the order of tex_wrap and tex_filter (texture.h). */
static const char *const wraps[] = {"repeat", "clamp"};
static const char *const filters[] = {"nearest", "bilinear", "trilinear", "anisotropic"};

static const char *const light_keys[] = {
    "type", "color", "intensity", "ambient", "diffuse", "specular",
    "position", "direction", "attenuation", "cutoff", "exponent", "inner"};

static const scn_range positive = {0.0, HUGE_VAL, 1};
static const scn_range non_negative = {0.0, HUGE_VAL, 0};

#define COUNT(a) (sizeof(a) / sizeof(a)[0])

/* The path of key in obj when it is there, else of obj: where a message
 * about key belongs. */
static const char *key_or_obj(const scn_ctx *c, char *buf, size_t size,
                              const cJSON *obj, const char *path,
                              const char *key)
{
    if (!scn_item(obj, key)) return scn_join(c, buf, size, "", path);
    return scn_join(c, buf, size, path, key);
}

void scn_default_render(render_settings *r)
{
    static const render_settings d = {
        640, 480, SHADE_PHONG, SPEC_BLINN_PHONG, 1, true, {0, 0, 0, 0},
        CULL_BACK, true, 8, false, false, 0};
    *r = d;
}

/* [r, g, b, a] or a colour (opaque). */
static int read_background(scn_ctx *c, const cJSON *obj, const char *path,
                           float *rgba)
{
    static const scn_kind rgba_kind = {
        3, true, "a colour: a number, [r, g, b], [r, g, b, a] or \"#rrggbb\"", true};
    char p[256], what[SCN_DESCRIBE];
    const cJSON *v = scn_item(obj, "background"), *e;
    float tmp[4];
    int i = 0;
    if (!v) return 0;
    scn_join(c, p, sizeof p, path, "background");
    if (!cJSON_IsArray(v) || cJSON_GetArraySize(v) != 4) {
        if (scn_get_const(c, obj, path, "background", &rgba_kind, NULL, rgba)) return -1;
        rgba[3] = 1.0f;
        return 0;
    }
    cJSON_ArrayForEach(e, v) {
        if (!cJSON_IsNumber(e) || !isfinite(e->valuedouble))
            return scn_err(c, p, 0, "'background' must be %s; entry %d is %s", rgba_kind.what,
                           i, scn_describe(what, e));
        tmp[i++] = (float)e->valuedouble;
    }
    memcpy(rgba, tmp, sizeof tmp);
    return 0;
}

/* aovs: a list of "depth" and "normal" into AOV_* bits. */
static int read_aovs(scn_ctx *c, const cJSON *obj, const char *path,
                     unsigned *out)
{
    char p[256], ep[256], what[SCN_DESCRIBE];
    const cJSON *v = scn_item(obj, "aovs"), *e;
    unsigned bits = 0;
    int i = 0, a, bad = 0;
    if (!v) return 0;
    scn_join(c, p, sizeof p, path, "aovs");
    if (!cJSON_IsArray(v))
        return scn_err(c, p, 0, "'aovs' must be an array of \"depth\" and \"normal\", not %s",
                       scn_describe(what, v));
    cJSON_ArrayForEach(e, v) {
        scn_joini(c, ep, sizeof ep, p, i++);
        if (scn_rd_enum(c, e, ep, "aovs", "aov", aov_names, 2, &a)) bad = -1;
        else bits |= 1u << a;
    }
    if (!bad) *out = bits;
    return bad;
}

/* png_bits: 8 or 16. */
static int read_png_bits(scn_ctx *c, const cJSON *obj, const char *path,
                         int *out)
{
    char p[256];
    int bits;
    const cJSON *v = scn_item(obj, "png_bits");
    if (!v) return 0;
    scn_join(c, p, sizeof p, path, "png_bits");
    if (scn_rd_int(c, v, p, "png_bits", INT_MIN, INT_MAX, &bits)) return -1;
    if (bits != 8 && bits != 16)
        return scn_err(c, p, 0, "'png_bits' must be 8 or 16, not %d", bits);
    *out = bits;
    return 0;
}

/* Reads the enum key of obj into *field (an enum of the names' order). */
#define GET_ENUM(key, noun, names, field)                                   \
    do {                                                                    \
        int e_ = (int)(field);                                              \
        bad |= scn_get_enum(c, v, path, key, noun, names, COUNT(names), &e_); \
        (field) = e_;                                                       \
    } while (0)

int scn_read_render(scn_ctx *c, const cJSON *v, const char *path,
                    render_settings *out)
{
    const char *saved = c->no_anim;
    int bad = 0, enc = !out->srgb, exr = out->exr_float;
    if (!v) return 0;
    if (scn_need_object(c, v, path, "render")) return -1;
    c->no_anim = "render settings are the same for every frame";
    scn_check_keys(c, v, path, "render", render_keys, COUNT(render_keys));
    bad |= scn_get_int(c, v, path, "width", 1, LIM_IMAGE_MAX, &out->width);
    bad |= scn_get_int(c, v, path, "height", 1, LIM_IMAGE_MAX, &out->height);
    GET_ENUM("shading", "shading", scn_shadings, out->shading);
    GET_ENUM("specular", "specular model", speculars, out->specular);
    bad |= scn_get_int(c, v, path, "samples", 1, LIM_SAMPLES_MAX, &out->samples);
    bad |= scn_get_bool(c, v, path, "perspective_correct", &out->perspective_correct);
    bad |= read_background(c, v, path, out->background);
    GET_ENUM("cull", "cull mode", culls, out->cull);
    GET_ENUM("encoding", "encoding", encodings, enc);
    bad |= read_png_bits(c, v, path, &out->png_bits);
    bad |= scn_get_bool(c, v, path, "alpha", &out->alpha);
    GET_ENUM("exr_pixel", "exr_pixel", exr_pixels, exr);
    bad |= read_aovs(c, v, path, &out->aovs);
    out->srgb = enc == 0;
    out->exr_float = exr == 1;
    c->no_anim = saved;
    return bad;
}

/* A constant value of up to four numbers. */
static scn_value constant(float x, float y, float z)
{
    scn_value v;
    memset(&v, 0, sizeof v);
    v.v[0] = x;
    v.v[1] = y;
    v.v[2] = z;
    return v;
}

void scn_default_camera(scn_camera_def *cam)
{
    memset(cam, 0, sizeof *cam);
    cam->position = constant(0, 0, 5);
    cam->target = constant(0, 0, 0);
    cam->up = constant(0, 1, 0);
    cam->fov = constant(45, 0, 0);
    cam->height = constant(2, 0, 0);
    cam->near = constant(0.1f, 0, 0);
    cam->far = constant(1000, 0, 0);
}

int scn_check_camera(scn_ctx *c, const cJSON *v, const char *path,
                     const scn_camera_def *d, float frame)
{
    char p[256], a[32], b[32];
    camera cam;
    vec3 dir;
    scn_camera_at(d, frame, &cam);
    dir = v3_sub(cam.target, cam.position);
    if (cam.near >= cam.far)
        return scn_err(c, key_or_obj(c, p, sizeof p, v, path, "far"), 0,
                       "'near' (%s) must be less than 'far' (%s)",
                       scn_fmt_num(a, cam.near), scn_fmt_num(b, cam.far));
    if (v3_len(dir) == 0.0f)
        return scn_err(c, key_or_obj(c, p, sizeof p, v, path, "target"), 0,
                       "'position' and 'target' are the same point");
    if (v3_len(v3_cross(cam.up, dir)) <= 1e-6f * v3_len(cam.up) * v3_len(dir))
        return scn_err(c, key_or_obj(c, p, sizeof p, v, path, "up"), 0,
                       "'up' is parallel to the view direction (target - position)");
    return 0;
}

int scn_read_camera(scn_ctx *c, const cJSON *v, const char *path,
                    scn_camera_def *out)
{
    static const scn_range fov = {0.0, 180.0, 3};
    int bad = 0, type = out->ortho;
    if (!v) return 0;
    if (scn_need_object(c, v, path, "camera")) return -1;
    scn_check_keys(c, v, path, "camera", camera_keys, COUNT(camera_keys));
    bad |= scn_get_enum(c, v, path, "type", "camera type", camera_types, 2, &type);
    bad |= scn_get_value(c, v, path, "position", &SCN_VEC3, NULL, &out->position);
    bad |= scn_get_value(c, v, path, "target", &SCN_VEC3, NULL, &out->target);
    bad |= scn_get_value(c, v, path, "up", &SCN_VEC3, NULL, &out->up);
    bad |= scn_get_num(c, v, path, "fov", &fov, &out->fov);
    bad |= scn_get_num(c, v, path, "height", &positive, &out->height);
    bad |= scn_get_num(c, v, path, "near", &positive, &out->near);
    bad |= scn_get_num(c, v, path, "far", &positive, &out->far);
    bad |= scn_get_bool(c, v, path, "fit", &out->fit);
    out->ortho = type == 1;
    return bad;
}

void scn_default_material(scn_material_def *m)
{
    memset(m, 0, sizeof *m);
    m->kd = m->ka = constant(0.8f, 0.8f, 0.8f);
    m->shininess = constant(32, 0, 0);
}

/* The texture and how it is sampled; the texture file is loaded once
 * through the registry. */
static int read_texture(scn_ctx *c, const cJSON *v, const char *path,
                        scn_material_def *out)
{
    char p[256];
    const char *file = NULL;
    const ast_entry *e;
    int bad = 0, wrap = TEX_REPEAT, filter = TEX_TRILINEAR, enc = 0;
    out->sampler.max_probes = 8;
    bad |= scn_get_string(c, v, path, "texture", &file);
    bad |= scn_get_enum(c, v, path, "texture_wrap", "texture_wrap", wraps, COUNT(wraps), &wrap);
    bad |= scn_get_enum(c, v, path, "texture_filter", "texture_filter", filters,
                        COUNT(filters), &filter);
    bad |= scn_get_int(c, v, path, "texture_anisotropy", 1, 16, &out->sampler.max_probes);
    bad |= scn_get_enum(c, v, path, "texture_encoding", "texture_encoding", encodings,
                        COUNT(encodings), &enc);
    out->sampler.wrap = (tex_wrap)wrap;
    out->sampler.filter = (tex_filter)filter;
    if (!file || bad || !c->loading) return bad;
    scn_join(c, p, sizeof p, path, "texture");
    if (!(e = scn_texture(c, p, file, enc == 0))) return scn_err(c, p, 0, "out of memory");
    out->texture = e->data;
    out->tex_failure = e->data ? NULL : &e->failure;
    return 0;
}

void scn_material_ahead(scn_ctx *c, const cJSON *v, const char *path, scn_ahead *a)
{
    const cJSON *file = scn_item(v, "texture"), *enc = scn_item(v, "texture_encoding");
    char p[256];
    int srgb = 1;
    if (!cJSON_IsString(file)) return;
    if (enc) {
        if (!cJSON_IsString(enc)) return;
        if (strcmp(enc->valuestring, encodings[0]) == 0) srgb = 1;
        else if (strcmp(enc->valuestring, encodings[1]) == 0) srgb = 0;
        else return;
    }
    scn_texture_ahead(c, a, scn_join(c, p, sizeof p, path, "texture"), file->valuestring, srgb);
}

int scn_read_material(scn_ctx *c, const cJSON *v, const char *path,
                      scn_material_def *out)
{
    static const scn_range shininess = {0.0, 10000.0, 0};
    char p[256];
    int bad = 0;
    scn_default_material(out);
    scn_check_keys(c, v, path, "material", material_keys, COUNT(material_keys));
    if (scn_item(v, "color") && scn_item(v, "diffuse"))
        bad |= scn_err(c, scn_join(c, p, sizeof p, path, "color"), 1,
                       "'color' is shorthand for 'diffuse'; give only one");
    bad |= scn_get_value(c, v, path, "color", &SCN_COLOUR, NULL, &out->kd);
    bad |= scn_get_value(c, v, path, "diffuse", &SCN_COLOUR, NULL, &out->kd);
    out->ka = out->kd;
    bad |= scn_get_value(c, v, path, "ambient", &SCN_COLOUR, NULL, &out->ka);
    bad |= scn_get_value(c, v, path, "specular", &SCN_COLOUR, NULL, &out->ks);
    bad |= scn_get_num(c, v, path, "shininess", &shininess, &out->shininess);
    bad |= scn_get_value(c, v, path, "emission", &SCN_COLOUR, NULL, &out->emission);
    bad |= scn_get_bool(c, v, path, "two_sided", &out->two_sided);
    bad |= read_texture(c, v, path, out);
    return bad;
}

/* Which light types each type-specific key applies to (bits of
 * light_type), and how the message says it. */
static const struct {
    const char *key;
    unsigned types;
    const char *which;
} applies[] = {
    {"position", 1u << LIGHT_POINT | 1u << LIGHT_SPOT, "point and spot lights"},
    {"direction", 1u << LIGHT_DIRECTIONAL | 1u << LIGHT_SPOT, "directional and spot lights"},
    {"attenuation", 1u << LIGHT_POINT | 1u << LIGHT_SPOT, "point and spot lights"},
    {"cutoff", 1u << LIGHT_SPOT, "spot lights"},
    {"exponent", 1u << LIGHT_SPOT, "spot lights"},
    {"inner", 1u << LIGHT_SPOT, "spot lights"},
};

/* Keys that do not apply to type, and required keys that are missing. */
static int check_light_keys(scn_ctx *c, const cJSON *v, const char *path,
                            light_type type)
{
    char p[256];
    size_t i;
    int bad = 0;
    for (i = 0; i < COUNT(applies); i++) {
        bool fits = applies[i].types & 1u << type;
        if (scn_item(v, applies[i].key) && !fits)
            bad |= scn_err(c, scn_join(c, p, sizeof p, path, applies[i].key), 1,
                           "'%s' applies only to %s", applies[i].key,
                           applies[i].which);
        if (i < 2 && fits && !scn_item(v, applies[i].key))
            bad |= scn_err(c, path, 0, "a %s light needs '%s'",
                           scn_light_types[type], applies[i].key);
    }
    return bad;
}

/* The spot light's cone: cutoff, exponent, inner (whose bound is the
 * cutoff: scn_check_light). */
static int read_spot(scn_ctx *c, const cJSON *v, const char *path,
                     scn_light_def *out)
{
    static const scn_range cutoff_r = {0.0, 90.0, 0}, exponent_r = {0.0, 128.0, 0};
    int bad = 0;
    out->cutoff = constant(45, 0, 0);
    bad |= scn_get_num(c, v, path, "cutoff", &cutoff_r, &out->cutoff);
    bad |= scn_get_num(c, v, path, "exponent", &exponent_r, &out->exponent);
    bad |= scn_get_num(c, v, path, "inner", &cutoff_r, &out->inner);
    out->has_inner = scn_item(v, "inner") != NULL;
    return bad;
}

int scn_read_light(scn_ctx *c, const cJSON *v, const char *path,
                   scn_light_def *out)
{
    static const scn_kind att_kind = {3, false, "[c, l, q]", false};
    scn_value color = constant(1, 1, 1);
    int type = -1, bad = 0;
    memset(out, 0, sizeof *out);
    out->intensity = constant(1, 0, 0);
    out->attenuation = constant(1, 0, 0);
    if (scn_need_object(c, v, path, "light")) return -1;
    scn_check_keys(c, v, path, "light", light_keys, COUNT(light_keys));
    if (!scn_item(v, "type")) return scn_err(c, path, 0, "a light needs 'type'");
    if (scn_get_enum(c, v, path, "type", "light type", scn_light_types, LIGHT_TYPE_COUNT,
                     &type))
        return -1;
    out->type = (light_type)type;
    bad |= check_light_keys(c, v, path, out->type);
    bad |= scn_get_value(c, v, path, "color", &SCN_COLOUR, NULL, &color);
    bad |= scn_get_num(c, v, path, "intensity", NULL, &out->intensity);
    bad |= scn_get_value(c, v, path, "ambient", &SCN_COLOUR, NULL, &out->ambient);
    out->diffuse = out->specular = color;
    bad |= scn_get_value(c, v, path, "diffuse", &SCN_COLOUR, NULL, &out->diffuse);
    bad |= scn_get_value(c, v, path, "specular", &SCN_COLOUR, NULL, &out->specular);
    bad |= scn_get_value(c, v, path, "position", &SCN_VEC3, NULL, &out->position);
    bad |= scn_get_value(c, v, path, "direction", &SCN_VEC3, NULL, &out->direction);
    bad |= scn_get_value(c, v, path, "attenuation", &att_kind, &non_negative,
                         &out->attenuation);
    if (out->type == LIGHT_SPOT) bad |= read_spot(c, v, path, out);
    return bad;
}

int scn_check_light(scn_ctx *c, const cJSON *v, const char *path,
                    const scn_light_def *d, float frame)
{
    char p[256], rs[32], ns[32];
    float dir[3], att[3], cutoff, inner;
    int bad = 0;
    scn_value_at(&d->direction, 3, frame, dir);
    scn_value_at(&d->attenuation, 3, frame, att);
    if (scn_item(v, "direction") && v3_len(v3(dir[0], dir[1], dir[2])) == 0.0f)
        bad |= scn_err(c, scn_join(c, p, sizeof p, path, "direction"), 0,
                       "'direction' must not be zero");
    if (scn_item(v, "attenuation") && att[0] == 0.0f && att[1] == 0.0f && att[2] == 0.0f)
        bad |= scn_err(c, scn_join(c, p, sizeof p, path, "attenuation"), 0,
                       "'attenuation' must not be all zero");
    if (d->type != LIGHT_SPOT || !d->has_inner) return bad;
    scn_value_at(&d->cutoff, 1, frame, &cutoff);
    scn_value_at(&d->inner, 1, frame, &inner);
    if (inner > cutoff)
        bad |= scn_err(c, scn_join(c, p, sizeof p, path, "inner"), 0,
                       "'inner' must be 0..%s, not %s", scn_fmt_num(rs, cutoff),
                       scn_fmt_num(ns, inner));
    return bad;
}
