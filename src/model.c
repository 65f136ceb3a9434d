/* The scene model at a frame: values off their curves, lights and
 * materials as the lighting equation takes them, object transforms as
 * matrices. Reads the model only. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "array.h"
#include "error.h"
#include "mem.h"
#include "model.h"

const char *const scn_shadings[SHADE_COUNT] = {"flat", "gouraud", "phong"};
const char *const scn_light_types[LIGHT_TYPE_COUNT] = {"point", "directional", "spot"};

/* t eased: 0 linear, 1 smoothstep. */
static float ease(int how, float t)
{
    return how == 1 ? t * t * (3.0f - 2.0f * t) : t;
}

/* The interval ending at the first key at or after frame (the last one
 * past the end) is interpolated; before the first key the first value
 * holds. */
void scn_value_at(const scn_value *v, int n, float frame, float *out)
{
    const scn_curve *c = v->curve;
    const float *cur, *prev;
    size_t k = 0;
    float t = 1.0f;
    int j;
    if (!c) {
        memcpy(out, v->v, (size_t)n * sizeof *out);
        return;
    }
    while (k + 1 < c->nkeys && frame > c->frames[k]) k++;
    cur = c->values + k * (size_t)c->n;
    if (k == 0) {
        memcpy(out, cur, (size_t)n * sizeof *out);
        return;
    }
    prev = cur - c->n;
    if (frame < c->frames[k])
        t = ease(c->ease, (float)((frame - c->frames[k - 1]) /
                                  (c->frames[k] - c->frames[k - 1])));
    for (j = 0; j < n; j++) out[j] = prev[j] + (cur[j] - prev[j]) * t;
}

static vec3 vec_at(const scn_value *v, float frame)
{
    float f[3];
    scn_value_at(v, 3, frame, f);
    return v3(f[0], f[1], f[2]);
}

static float num_at(const scn_value *v, float frame)
{
    float f;
    scn_value_at(v, 1, frame, &f);
    return f;
}

void scn_camera_at(const scn_camera_def *d, float frame, camera *out)
{
    out->ortho = d->ortho;
    out->position = vec_at(&d->position, frame);
    out->target = vec_at(&d->target, frame);
    out->up = vec_at(&d->up, frame);
    out->fov = num_at(&d->fov, frame);
    out->height = num_at(&d->height, frame);
    out->near = num_at(&d->near, frame);
    out->far = num_at(&d->far, frame);
}

void scn_light_at(const scn_light_def *d, float frame, light *out)
{
    float intensity = num_at(&d->intensity, frame);
    memset(out, 0, sizeof *out);
    out->type = d->type;
    out->position = vec_at(&d->position, frame);
    out->direction = v3_norm(vec_at(&d->direction, frame));
    scn_value_at(&d->attenuation, 3, frame, out->att);
    if (d->type == LIGHT_SPOT) {
        out->exponent = num_at(&d->exponent, frame);
        out->cos_cutoff = cosf(deg2rad(num_at(&d->cutoff, frame)));
        out->has_inner = d->has_inner;
        out->cos_inner = cosf(deg2rad(num_at(&d->inner, frame)));
    }
    out->ia = v3_scale(vec_at(&d->ambient, frame), intensity);
    out->id = v3_scale(vec_at(&d->diffuse, frame), intensity);
    out->is = v3_scale(vec_at(&d->specular, frame), intensity);
}

static void material_at(const scn_material_def *d, float frame, material *out)
{
    out->ka = vec_at(&d->ka, frame);
    out->kd = vec_at(&d->kd, frame);
    out->ks = vec_at(&d->ks, frame);
    out->emission = vec_at(&d->emission, frame);
    out->shininess = num_at(&d->shininess, frame);
    out->two_sided = d->two_sided;
    out->texture = d->texture;
    out->sampler = d->sampler;
}

static void object_at(const scn_doc *doc, const scn_view *v,
                      const scn_object_def *d, float frame, scn_frame *f,
                      scn_object *out)
{
    vec3 t = vec_at(&d->translate, frame), r = vec_at(&d->rotate, frame);
    vec3 s = vec_at(&d->scale, frame);
    out->mesh = d->mesh;
    out->mat = &f->materials[d->material];
    out->shading = (shade_mode)(doc->shading >= 0 ? doc->shading
                                : d->shading >= 0 ? d->shading
                                                  : (int)v->render.shading);
    out->name = d->name;
    out->model = m4_mul(m4_translate(t),
                        m4_mul(m4_rotate(2, r.z),
                               m4_mul(m4_rotate(1, r.y),
                                      m4_mul(m4_rotate(0, r.x), m4_scale(s)))));
    out->normal = m4_normal_matrix(&out->model);
}

/* Why the first object of v that needs a file which could not be loaded
 * (its mesh file, then its texture) cannot be drawn, or NULL. */
static const sl_error *view_failure(const scn_view *v)
{
    int i;
    for (i = 0; i < v->nobjects; i++) {
        const scn_object_def *o = &v->objects[i];
        if (o->failure) return o->failure;
        if (v->materials[o->material].tex_failure) return v->materials[o->material].tex_failure;
    }
    return NULL;
}

/* The bounding sphere of every object's world-space vertices in f: the
 * centre of their axis-aligned box and the largest distance from it. It
 * is deterministic and, unlike the smallest sphere, found in two plain
 * passes; its radius is at most sqrt(3) times the smallest one's. Returns
 * 0, or -1 when the vertices do not span a sphere (none, or one point). */
static int frame_sphere(const scn_frame *f, vec3 *centre, float *radius)
{
    vec3 lo = v3(INFINITY, INFINITY, INFINITY), hi = v3(-INFINITY, -INFINITY, -INFINITY), c;
    float r2 = 0.0f;
    uint32_t k;
    int i;
    for (i = 0; i < f->nobjects; i++)
        for (k = 0; k < f->objects[i].mesh->nverts; k++) {
            vec3 p = m4_point(&f->objects[i].model, f->objects[i].mesh->pos[k]);
            lo = v3(fminf(lo.x, p.x), fminf(lo.y, p.y), fminf(lo.z, p.z));
            hi = v3(fmaxf(hi.x, p.x), fmaxf(hi.y, p.y), fmaxf(hi.z, p.z));
        }
    c = v3_scale(v3_add(lo, hi), 0.5f);
    for (i = 0; i < f->nobjects; i++)
        for (k = 0; k < f->objects[i].mesh->nverts; k++) {
            vec3 d = v3_sub(m4_point(&f->objects[i].model, f->objects[i].mesh->pos[k]), c);
            r2 = fmaxf(r2, v3_dot(d, d));
        }
    *centre = c;
    *radius = sqrtf(r2);
    return *radius > 0.0f && isfinite(*radius) ? 0 : -1;
}

/* camera.fit, as the scene format defines it: the sphere seen whole from
 * along the camera's own view direction, with near and far around it. A
 * frame with nothing to frame keeps its camera. */
static void fit_camera(scn_frame *f)
{
    camera *cam = &f->camera;
    vec3 c, dir = v3_norm(v3_sub(cam->target, cam->position));
    float r, d, half_v, half_h;
    if (frame_sphere(f, &c, &r)) return;
    if (cam->ortho) {
        cam->height = 2.1f * r;
        d = 2.0f * r;
    } else {
        half_v = deg2rad(cam->fov) * 0.5f;
        half_h = atanf(tanf(half_v) * (float)f->render.width / (float)f->render.height);
        d = 1.05f * r / sinf(fminf(half_v, half_h));
    }
    cam->target = c;
    cam->position = v3_sub(c, v3_scale(dir, d));
    cam->near = fmaxf(d - 1.1f * r, d / 1000.0f);
    cam->far = d + 1.1f * r;
}

int scn_frame_build(const scn_doc *doc, size_t job, int frame, scn_frame *out,
                    sl_error *err)
{
    const scn_view *v;
    const sl_error *failed;
    float fr = (float)frame;
    int i;
    memset(out, 0, sizeof *out);
    if (job >= doc->njobs)
        return err_set(err, NULL, 0, 0, NULL, "no job %zu", job + 1);
    v = &doc->jobs[job].view;
    if ((failed = view_failure(v))) {
        *err = *failed;
        return -1;
    }
    out->render = v->render;
    scn_camera_at(&v->camera, fr, &out->camera);
    out->ambient = vec_at(&v->ambient, fr);
    out->materials = mem_calloc((size_t)v->nmaterials, sizeof *out->materials);
    out->lights = mem_calloc(v->nlights ? (size_t)v->nlights : 1, sizeof *out->lights);
    out->objects = mem_calloc(v->nobjects ? (size_t)v->nobjects : 1, sizeof *out->objects);
    if (!out->materials || !out->lights || !out->objects) {
        scn_frame_free(out);
        return err_set(err, NULL, 0, 0, NULL, "out of memory");
    }
    out->nmaterials = v->nmaterials;
    out->nlights = v->nlights;
    out->nobjects = v->nobjects;
    for (i = 0; i < v->nmaterials; i++) material_at(&v->materials[i], fr, &out->materials[i]);
    for (i = 0; i < v->nlights; i++) scn_light_at(&v->lights[i], fr, &out->lights[i]);
    for (i = 0; i < v->nobjects; i++)
        object_at(doc, v, &v->objects[i], fr, out, &out->objects[i]);
    if (v->camera.fit) fit_camera(out);
    return 0;
}

void scn_frame_free(scn_frame *f)
{
    mem_free(f->materials);
    mem_free(f->lights);
    mem_free(f->objects);
    memset(f, 0, sizeof *f);
}

void *scn_keep(scn_doc *doc, void *p)
{
    void **kept;
    if (!p) return NULL;
    kept = arr_grow(doc->kept, &doc->capkept, doc->nkept + 1, sizeof *kept);
    if (!kept) {
        mem_free(p);
        return NULL;
    }
    doc->kept = kept;
    doc->kept[doc->nkept++] = p;
    return p;
}

void scn_free(scn_doc *doc)
{
    size_t i;
    if (!doc) return;
    for (i = 0; i < doc->nkept; i++) mem_free(doc->kept[i]);
    for (i = 0; i < doc->nmeshes; i++) {
        mesh_free(doc->meshes[i]);
        mem_free(doc->meshes[i]);
    }
    for (i = 0; i < doc->nfiles; i++) mem_free(doc->files[i]);
    ast_free(&doc->assets);
    mem_free(doc->kept);
    mem_free(doc->meshes);
    mem_free(doc->files);
    mem_free(doc->jobs);
    mem_free(doc);
}

size_t scn_job_count(const scn_doc *doc)
{
    return doc->njobs;
}

int scn_job(const scn_doc *doc, size_t i, sl_job_info *info)
{
    if (i >= doc->njobs) return -1;
    info->output = doc->jobs[i].output;
    info->first = doc->jobs[i].first;
    info->last = doc->jobs[i].last;
    info->width = doc->jobs[i].view.render.width;
    info->height = doc->jobs[i].view.render.height;
    return 0;
}

const char *scn_dep(const scn_doc *doc, size_t i)
{
    if (i < doc->nfiles) return doc->files[i];
    return ast_file(&doc->assets, i - doc->nfiles);
}
