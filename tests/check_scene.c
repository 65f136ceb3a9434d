/* Unit tests of the scene loader (src/scene*.c): defaults, shorthands,
 * derived values, overrides, includes, jobs and animation. Each test
 * writes the scene files it needs into $BUILD/tests/tmp/scene and loads
 * them from there; expected values are worked by hand in the comments.
 * Run from the project root. */
#include <check.h>
#include <errno.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <cJSON.h>
#include "json.h"
#include "mem.h"
#include "lim.h"
#include "scene.h"
#include "testpng.h"
#include "testsuite.h"

#define TOL 1e-5f

/* $BUILD/tests/tmp/scene, where the scenes are written. */
static char tmp[256];

/* Writes text to tmp/name and returns that path in buf. */
static const char *write_file(char *buf, size_t size, const char *name,
                              const char *text)
{
    snprintf(buf, size, "%s/%s", tmp, name);
    ck_assert_msg(tp_write(buf, text) == 0, "cannot write %s", buf);
    return buf;
}

/* Loads tmp/name with opt (NULL: none); d receives the messages. */
static scn_doc *load_with(const char *name, const sl_load_options *opt,
                          sl_diag *d)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", tmp, name);
    return scn_load(path, opt, d);
}

/* Writes and loads a scene that must load without errors. */
static scn_doc *load_ok(const char *name, const char *text,
                        const sl_load_options *opt)
{
    char path[512], msg[2048] = "";
    sl_diag d;
    scn_doc *doc;
    write_file(path, sizeof path, name, text);
    sl_diag_init(&d);
    doc = load_with(name, opt, &d);
    if (sl_diag_errors(&d)) sl_error_format(&d.items[0], msg, sizeof msg);
    ck_assert_msg(doc != NULL && sl_diag_errors(&d) == 0, "%s: %s", name, msg);
    sl_diag_free(&d);
    return doc;
}

static void build(const scn_doc *doc, size_t job, int frame, scn_frame *f)
{
    sl_error e;
    ck_assert_int_eq(scn_frame_build(doc, job, frame, f, &e), 0);
}

static void assert_v3(vec3 v, float x, float y, float z)
{
    ck_assert_msg(fabsf(v.x - x) < TOL && fabsf(v.y - y) < TOL &&
                  fabsf(v.z - z) < TOL, "(%g, %g, %g) != (%g, %g, %g)",
                  v.x, v.y, v.z, x, y, z);
}

/* Checks a job's output pattern and frame range. */
static void assert_job(const sl_job_info *job, const char *output, int first,
                       int last)
{
    ck_assert_str_eq(job->output, output);
    ck_assert_int_eq(job->first, first);
    ck_assert_int_eq(job->last, last);
}

/* The first message of loading tmp/name, which must fail. */
static void first_error(const char *name, const sl_load_options *opt,
                        char *buf, size_t size)
{
    sl_diag d;
    scn_doc *doc;
    sl_diag_init(&d);
    doc = load_with(name, opt, &d);
    ck_assert_msg(doc == NULL, "%s loaded", name);
    ck_assert_uint_gt(sl_diag_errors(&d), 0);
    sl_error_format(&d.items[0], buf, size);
    sl_diag_free(&d);
}

static const char minimal[] = "{\"objects\": [{\"mesh\": {\"primitive\": \"cube\"}}]}";

/* Every section's defaults, from the tables of the scene format. */
START_TEST(minimal_scene_has_spec_defaults)
{
    scn_doc *doc = load_ok("minimal.json", minimal, NULL);
    sl_job_info job;
    scn_frame f;
    const scn_object *o;
    uint32_t i;
    build(doc, 0, 1, &f);
    ck_assert_int_eq(f.render.width, 640);
    ck_assert_int_eq(f.render.height, 480);
    ck_assert_int_eq(f.render.shading, SHADE_PHONG);
    ck_assert_int_eq(f.render.specular, SPEC_BLINN_PHONG);
    ck_assert_int_eq(f.render.samples, 1);
    ck_assert(f.render.perspective_correct);
    ck_assert(f.render.background[0] == 0 && f.render.background[1] == 0 &&
              f.render.background[2] == 0);
    ck_assert_int_eq(f.render.cull, CULL_BACK);
    ck_assert(f.render.srgb);
    ck_assert_int_eq(f.render.png_bits, 8);
    ck_assert(!f.render.alpha);
    ck_assert(!f.render.exr_float);
    ck_assert_uint_eq(f.render.aovs, 0);
    ck_assert(!f.camera.ortho);
    assert_v3(f.camera.position, 0, 0, 5);
    assert_v3(f.camera.target, 0, 0, 0);
    assert_v3(f.camera.up, 0, 1, 0);
    ck_assert_float_eq_tol(f.camera.fov, 45, TOL);
    ck_assert_float_eq_tol(f.camera.height, 2, TOL);
    ck_assert_float_eq_tol(f.camera.near, 0.1f, TOL);
    ck_assert_float_eq_tol(f.camera.far, 1000, TOL);
    assert_v3(f.ambient, 0.1f, 0.1f, 0.1f);
    ck_assert_int_eq(f.nlights, 0);
    ck_assert_int_eq(f.nobjects, 1);
    o = &f.objects[0];
    assert_v3(o->mat->kd, 0.8f, 0.8f, 0.8f);
    assert_v3(o->mat->ka, 0.8f, 0.8f, 0.8f);
    assert_v3(o->mat->ks, 0, 0, 0);
    assert_v3(o->mat->emission, 0, 0, 0);
    ck_assert_float_eq_tol(o->mat->shininess, 32, TOL);
    ck_assert(!o->mat->two_sided);
    ck_assert_int_eq(o->shading, SHADE_PHONG);
    ck_assert_ptr_null(o->name);
    /* identity model: (1, 2, 3) stays put */
    assert_v3(m4_point(&o->model, v3(1, 2, 3)), 1, 2, 3);
    /* the default cube is 2 wide: 6 quads, every coordinate +-1 */
    ck_assert_ptr_nonnull(o->mesh);
    ck_assert_uint_eq(o->mesh->nfaces, 6);
    for (i = 0; i < o->mesh->nverts; i++)
        ck_assert_float_eq_tol(fabsf(o->mesh->pos[i].x), 1, TOL);
    ck_assert_uint_eq(scn_job_count(doc), 1);
    ck_assert_int_eq(scn_job(doc, 0, &job), 0);
    assert_job(&job, "minimal.png", 1, 1);
    ck_assert_int_eq(scn_job(doc, 1, &job), -1);
    scn_frame_free(&f);
    scn_free(doc);
}
END_TEST

/* A light's defaults: color 1 for diffuse and specular, no ambient, no
 * fall-off; a spot's cone 45 degrees (cos 45 = 0.7071068), exponent 0. */
START_TEST(light_defaults)
{
    scn_doc *doc = load_ok("light_defaults.json",
        "{\"lights\": [{\"type\": \"point\", \"position\": [1, 2, 3]},"
        "  {\"type\": \"spot\", \"position\": [0, 0, 0], \"direction\": [0, 0, -1]}],"
        " \"objects\": []}", NULL);
    scn_frame f;
    build(doc, 0, 1, &f);
    ck_assert_int_eq(f.nlights, 2);
    ck_assert_int_eq(f.lights[0].type, LIGHT_POINT);
    assert_v3(f.lights[0].ia, 0, 0, 0);
    assert_v3(f.lights[0].id, 1, 1, 1);
    assert_v3(f.lights[0].is, 1, 1, 1);
    assert_v3(f.lights[0].position, 1, 2, 3);
    ck_assert(f.lights[0].att[0] == 1 && f.lights[0].att[1] == 0 &&
              f.lights[0].att[2] == 0);
    ck_assert_int_eq(f.lights[1].type, LIGHT_SPOT);
    ck_assert_float_eq_tol(f.lights[1].cos_cutoff, 0.7071068f, TOL);
    ck_assert_float_eq_tol(f.lights[1].exponent, 0, TOL);
    ck_assert(!f.lights[1].has_inner);
    scn_frame_free(&f);
    scn_free(doc);
}
END_TEST

/* The primitives' defaults (the table in src/scene_mesh.c): a sphere of
 * radius 1 with 32 x 16 = 512 faces, an icosphere of 20 * 4^2 = 320, a
 * torus of 48 x 24 = 1152 reaching out to 0.75 + 0.25 = 1, a 2 x 2 plane
 * of one quad. */
START_TEST(primitive_defaults)
{
    scn_doc *doc = load_ok("primitives.json",
        "{\"objects\": [{\"mesh\": {\"primitive\": \"sphere\"}},"
        "  {\"mesh\": {\"primitive\": \"icosphere\"}}, {\"mesh\": {\"primitive\": \"torus\"}},"
        "  {\"mesh\": {\"primitive\": \"plane\"}}]}", NULL);
    scn_frame f;
    const mesh *m;
    float reach = 0;
    uint32_t i;
    build(doc, 0, 1, &f);
    m = f.objects[0].mesh;
    ck_assert_uint_eq(m->nfaces, 512);
    for (i = 0; i < m->nverts; i++) ck_assert_float_eq_tol(v3_len(m->pos[i]), 1, 1e-4f);
    ck_assert_uint_eq(f.objects[1].mesh->nfaces, 320);
    m = f.objects[2].mesh;
    ck_assert_uint_eq(m->nfaces, 1152);
    for (i = 0; i < m->nverts; i++)
        if (v3_len(m->pos[i]) > reach) reach = v3_len(m->pos[i]);
    ck_assert_float_eq_tol(reach, 1, 1e-4f);
    m = f.objects[3].mesh;
    ck_assert_uint_eq(m->nfaces, 1);
    for (i = 0; i < m->nverts; i++) {
        ck_assert_float_eq_tol(fabsf(m->pos[i].x), 1, TOL);
        ck_assert_float_eq_tol(fabsf(m->pos[i].z), 1, TOL);
    }
    scn_frame_free(&f);
    scn_free(doc);
}
END_TEST

/* A colour written as one number g is [g, g, g]. */
START_TEST(colour_shorthand)
{
    scn_doc *doc = load_ok("shorthand.json",
        "{\"ambient\": 0.25, \"render\": {\"background\": 0.5},"
        " \"objects\": [{\"mesh\": {\"primitive\": \"cube\"},"
        "  \"material\": {\"diffuse\": 0.5, \"specular\": 0.125}}]}", NULL);
    scn_frame f;
    build(doc, 0, 1, &f);
    assert_v3(f.ambient, 0.25f, 0.25f, 0.25f);
    ck_assert(f.render.background[0] == 0.5f && f.render.background[1] == 0.5f &&
              f.render.background[2] == 0.5f && f.render.background[3] == 1.0f);
    assert_v3(f.objects[0].mat->kd, 0.5f, 0.5f, 0.5f);
    assert_v3(f.objects[0].mat->ks, 0.125f, 0.125f, 0.125f);
    scn_frame_free(&f);
    scn_free(doc);
}
END_TEST

/* "#rrggbb" and "#rgb" are sRGB, decoded to linear by IEC 61966-2-1
 * (worked in double): 0xcc = 0.8 -> 0.6038273, 0x99 = 0.6 -> 0.3185468,
 * 0x66 = 0.4 -> 0.1328683, 0x88 -> 0.2462013, 0x33 -> 0.0331048, and
 * 0x01 on the linear segment: 1 / 255 / 12.92 = 0.000303527. Wherever a
 * colour goes: materials, lights, ambient, the background (opaque), keys
 * (interpolated in linear light) and overrides (bare words). */
START_TEST(hex_colours_are_srgb)
{
    static const char *const sets[] = {"materials.b.diffuse=#f00"};
    sl_load_options opt = {.sets = sets, .nsets = 1};
    scn_doc *doc = load_ok("hex.json",
        "{\"ambient\": \"#010101\", \"render\": {\"background\": \"#333\"},"
        " \"materials\": {\"a\": {\"color\": \"#cc9966\", \"specular\": \"#FFF\"},"
        "  \"b\": {\"emission\": {\"keys\": [[1, \"#000\"], [3, \"#8888Cc\"]]}}},"
        " \"lights\": [{\"type\": \"point\", \"position\": [0, 0, 5], \"color\": \"#08f\"}],"
        " \"objects\": [{\"mesh\": {\"primitive\": \"cube\"}, \"material\": \"a\"},"
        "  {\"mesh\": {\"primitive\": \"cube\"}, \"material\": \"b\"}]}", &opt);
    scn_frame f;
    build(doc, 0, 3, &f);
    assert_v3(f.objects[0].mat->kd, 0.6038273f, 0.3185468f, 0.1328683f);
    assert_v3(f.objects[0].mat->ks, 1, 1, 1);
    assert_v3(f.objects[1].mat->kd, 1, 0, 0);
    assert_v3(f.objects[1].mat->emission, 0.2462013f, 0.2462013f, 0.6038273f);
    assert_v3(f.lights[0].id, 0, 0.2462013f, 1);
    assert_v3(f.ambient, 0.000303527f, 0.000303527f, 0.000303527f);
    ck_assert(fabsf(f.render.background[0] - 0.0331048f) < TOL &&
              f.render.background[3] == 1.0f);
    scn_frame_free(&f);
    build(doc, 0, 2, &f);
    assert_v3(f.objects[1].mat->emission, 0.1231007f, 0.1231007f, 0.3019137f);
    scn_frame_free(&f);
    scn_free(doc);
}
END_TEST

/* color sets diffuse; ambient defaults to diffuse unless given. */
START_TEST(color_sets_diffuse_and_ambient)
{
    scn_doc *doc = load_ok("color.json",
        "{\"materials\": {\"a\": {\"color\": [1, 0, 0]},"
        "  \"b\": {\"diffuse\": [0, 1, 0]},"
        "  \"c\": {\"color\": [0, 0, 1], \"ambient\": 0.1}},"
        " \"objects\": [{\"mesh\": {\"primitive\": \"cube\"}, \"material\": \"a\"},"
        "  {\"mesh\": {\"primitive\": \"cube\"}, \"material\": \"b\"},"
        "  {\"mesh\": {\"primitive\": \"cube\"}, \"material\": \"c\"}]}", NULL);
    scn_frame f;
    build(doc, 0, 1, &f);
    assert_v3(f.objects[0].mat->kd, 1, 0, 0);
    assert_v3(f.objects[0].mat->ka, 1, 0, 0);
    assert_v3(f.objects[1].mat->kd, 0, 1, 0);
    assert_v3(f.objects[1].mat->ka, 0, 1, 0);
    assert_v3(f.objects[2].mat->kd, 0, 0, 1);
    assert_v3(f.objects[2].mat->ka, 0.1f, 0.1f, 0.1f);
    scn_frame_free(&f);
    scn_free(doc);
}
END_TEST

/* intensity 2, color [1, 0.5, 0], ambient 0.25, specular 0.5:
 * I_pd = 2 * color = [2, 1, 0]; I_ps = 2 * 0.5 = [1, 1, 1];
 * I_pa = 2 * 0.25 = [0.5, 0.5, 0.5] (color does not apply to it). */
START_TEST(light_intensity_premultiplied)
{
    scn_doc *doc = load_ok("intensity.json",
        "{\"lights\": [{\"type\": \"directional\", \"direction\": [0, -3, 4],"
        "  \"color\": [1, 0.5, 0], \"intensity\": 2, \"ambient\": 0.25,"
        "  \"specular\": 0.5}], \"objects\": []}", NULL);
    scn_frame f;
    build(doc, 0, 1, &f);
    assert_v3(f.lights[0].id, 2, 1, 0);
    assert_v3(f.lights[0].is, 1, 1, 1);
    assert_v3(f.lights[0].ia, 0.5f, 0.5f, 0.5f);
    /* [0, -3, 4] / 5 */
    assert_v3(f.lights[0].direction, 0, -0.6f, 0.8f);
    scn_frame_free(&f);
    scn_free(doc);
}
END_TEST

/* cutoff 60 -> cos 0.5, inner 30 -> cos 0.8660254; the direction is
 * normalised. */
START_TEST(spot_angles_stored_as_cosines)
{
    scn_doc *doc = load_ok("spot.json",
        "{\"lights\": [{\"type\": \"spot\", \"position\": [0, 4, 0],"
        "  \"direction\": [0, -2, 0], \"cutoff\": 60, \"inner\": 30,"
        "  \"exponent\": 8, \"attenuation\": [1, 0.5, 0.25]}], \"objects\": []}", NULL);
    scn_frame f;
    build(doc, 0, 1, &f);
    ck_assert_float_eq_tol(f.lights[0].cos_cutoff, 0.5f, TOL);
    ck_assert(f.lights[0].has_inner);
    ck_assert_float_eq_tol(f.lights[0].cos_inner, 0.8660254f, TOL);
    ck_assert_float_eq_tol(f.lights[0].exponent, 8, TOL);
    assert_v3(f.lights[0].direction, 0, -1, 0);
    ck_assert(f.lights[0].att[0] == 1 && f.lights[0].att[1] == 0.5f &&
              f.lights[0].att[2] == 0.25f);
    scn_frame_free(&f);
    scn_free(doc);
}
END_TEST

/* M = T * Rz * Ry * Rx * S with scale 2, rotate [90, 90, 0], translate
 * [1, 2, 3]. The point (0, 1, 0): S -> (0, 2, 0); Rx 90 takes +Y to +Z:
 * (0, 0, 2); Ry 90 takes +Z to +X: (2, 0, 0); T: (3, 2, 3). (Ry first
 * would leave (0, 2, 0) alone and end at (1, 2, 5).) The normal matrix is
 * R * S^-1: the normal (0, 1, 0) becomes (0.5, 0, 0). */
START_TEST(rotate_order_is_x_then_y_then_z)
{
    scn_doc *doc = load_ok("rotate.json",
        "{\"objects\": [{\"mesh\": {\"primitive\": \"cube\"}, \"scale\": 2,"
        "  \"rotate\": [90, 90, 0], \"translate\": [1, 2, 3]},"
        "  {\"mesh\": {\"primitive\": \"cube\"}, \"rotate\": [0, 0, 90],"
        "   \"scale\": [1, 2, 3]}]}", NULL);
    scn_frame f;
    build(doc, 0, 1, &f);
    assert_v3(m4_point(&f.objects[0].model, v3(0, 1, 0)), 3, 2, 3);
    assert_v3(m3_apply(&f.objects[0].normal, v3(0, 1, 0)), 0.5f, 0, 0);
    /* (1, 1, 1) scaled to (1, 2, 3), then Rz 90: (x, y) -> (-y, x) */
    assert_v3(m4_point(&f.objects[1].model, v3(1, 1, 1)), -2, 1, 3);
    scn_frame_free(&f);
    scn_free(doc);
}
END_TEST

/* Objects naming one mesh share it; inline meshes and materials are
 * their own. The named sphere of 8 segments x 4 rings has 32 faces. The
 * inline quad has no normals, so it gets computed ones. */
START_TEST(named_and_inline_meshes_and_materials)
{
    scn_doc *doc = load_ok("named.json",
        "{\"meshes\": {\"ball\": {\"primitive\": \"sphere\", \"segments\": 8, \"rings\": 4}},"
        " \"materials\": {\"red\": {\"color\": [1, 0, 0]}},"
        " \"objects\": [{\"mesh\": \"ball\", \"material\": \"red\"},"
        "  {\"mesh\": \"ball\", \"material\": {\"color\": [0, 1, 0]}},"
        "  {\"mesh\": {\"positions\": [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]],"
        "             \"faces\": [[0, 1, 2, 3]]}, \"material\": \"red\"},"
        "  {\"mesh\": {\"positions\": [0, 0, 0, 2, 0, 0, 0, 2, 0],"
        "             \"uvs\": [0, 0, 1, 0, 0, 1], \"faces\": [[0, 1, 2]]}}]}", NULL);
    scn_frame f;
    const mesh *q, *t;
    build(doc, 0, 1, &f);
    ck_assert_ptr_eq(f.objects[0].mesh, f.objects[1].mesh);
    ck_assert_uint_eq(f.objects[0].mesh->nfaces, 32);
    ck_assert_ptr_eq(f.objects[0].mat, f.objects[2].mat);
    assert_v3(f.objects[0].mat->kd, 1, 0, 0);
    assert_v3(f.objects[1].mat->kd, 0, 1, 0);
    q = f.objects[2].mesh;
    ck_assert_uint_eq(q->nverts, 4);
    ck_assert_uint_eq(q->nfaces, 1);
    ck_assert_uint_eq(q->face_start[1], 4);
    assert_v3(q->pos[2], 1, 1, 0);
    ck_assert_ptr_nonnull(q->nrm);
    assert_v3(q->nrm[0], 0, 0, 1);
    t = f.objects[3].mesh;
    ck_assert_uint_eq(t->nverts, 3);
    assert_v3(t->pos[1], 2, 0, 0);
    ck_assert_ptr_nonnull(t->uv);
    ck_assert_float_eq_tol(t->uv[2].v, 1, TOL);
    /* no material: the defaults */
    assert_v3(f.objects[3].mat->kd, 0.8f, 0.8f, 0.8f);
    scn_frame_free(&f);
    scn_free(doc);
}
END_TEST

/* A mesh file is found next to the scene that names it, not in the
 * current directory. */
START_TEST(mesh_file_relative_to_scene)
{
    char path[512];
    scn_doc *doc;
    scn_frame f;
    write_file(path, sizeof path, "rel/tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    doc = load_ok("rel/scene.json", "{\"objects\": [{\"mesh\": {\"file\": \"tri.obj\"}}]}", NULL);
    build(doc, 0, 1, &f);
    ck_assert_uint_eq(f.objects[0].mesh->nverts, 3);
    assert_v3(f.objects[0].mesh->pos[1], 1, 0, 0);
    scn_frame_free(&f);
    scn_free(doc);
}
END_TEST

START_TEST(comments_allowed)
{
    scn_doc *doc = load_ok("comments.json",
        "// a scene\n{\n  /* the size\n     of the image */\n"
        "  \"render\": {\"width\": 32 /* px */, \"height\": 16}, // small\n"
        "  \"objects\": [] // \"no\": objects\n}\n", NULL);
    scn_frame f;
    build(doc, 0, 1, &f);
    ck_assert_int_eq(f.render.width, 32);
    ck_assert_int_eq(f.render.height, 16);
    scn_frame_free(&f);
    scn_free(doc);
}
END_TEST

/* Overrides of each path form, and one that creates a key the file left
 * out (render.samples; camera is absent altogether). */
START_TEST(overrides_apply)
{
    static const char *const sets[] = {
        "render.width=100", "camera.fov=30", "materials.red.shininess=5",
        "lights.0.color=[0, 1, 0]", "objects.box.rotate=[0, 90, 0]",
        "render.samples=2", "render.shading=flat"};
    sl_load_options opt = {.sets = sets, .nsets = 7};
    scn_doc *doc = load_ok("overrides.json",
        "{\"render\": {\"width\": 64},"
        " \"materials\": {\"red\": {\"color\": [1, 0, 0], \"shininess\": 50}},"
        " \"lights\": [{\"type\": \"point\", \"position\": [0, 1, 0]}],"
        " \"objects\": [{\"name\": \"box\", \"mesh\": {\"primitive\": \"cube\"},"
        "  \"material\": \"red\"}]}", &opt);
    scn_frame f;
    build(doc, 0, 1, &f);
    ck_assert_int_eq(f.render.width, 100);
    ck_assert_int_eq(f.render.samples, 2);
    ck_assert_int_eq(f.render.shading, SHADE_FLAT);
    ck_assert_int_eq(f.objects[0].shading, SHADE_FLAT);
    ck_assert_float_eq_tol(f.camera.fov, 30, TOL);
    ck_assert_float_eq_tol(f.objects[0].mat->shininess, 5, TOL);
    assert_v3(f.lights[0].id, 0, 1, 0);
    /* Ry 90 takes +X to -Z */
    assert_v3(m4_point(&f.objects[0].model, v3(1, 0, 0)), 0, 0, -1);
    scn_frame_free(&f);
    scn_free(doc);
}
END_TEST

/* An overridden value that is wrong is reported as the override. */
START_TEST(bad_override_reported_as_override)
{
    static const char *const sets[] = {"camera.fov=200"};
    sl_load_options opt = {.sets = sets, .nsets = 1};
    char path[512], msg[2048];
    write_file(path, sizeof path, "bad_override.json", minimal);
    first_error("bad_override.json", &opt, msg, sizeof msg);
    ck_assert_str_eq(msg, "--set camera.fov=200: error: 'fov' must be > 0 and < 180, not 200");
}
END_TEST

/* --shading wins over the render default and each object's own. */
START_TEST(shading_override)
{
    sl_load_options opt = {.shading = "gouraud"};
    scn_doc *doc = load_ok("shading.json",
        "{\"render\": {\"shading\": \"flat\"},"
        " \"objects\": [{\"mesh\": {\"primitive\": \"cube\"}, \"shading\": \"phong\"},"
        "  {\"mesh\": {\"primitive\": \"cube\"}}]}", &opt);
    scn_frame f;
    char msg[2048];
    build(doc, 0, 1, &f);
    ck_assert_int_eq(f.objects[0].shading, SHADE_GOURAUD);
    ck_assert_int_eq(f.objects[1].shading, SHADE_GOURAUD);
    scn_frame_free(&f);
    scn_free(doc);
    opt.shading = "gourad";
    first_error("shading.json", &opt, msg, sizeof msg);
    ck_assert_str_eq(msg, "--shading gourad: error: unknown shading 'gourad' "
                     "(did you mean 'gouraud'?); expected flat, gouraud or phong");
}
END_TEST

/* main includes a then b. Lights and objects: a's, b's, then main's own.
 * Names: main's "red" wins over a's; b's "blue" (later) over a's. A mesh
 * file named in a is found next to a. */
START_TEST(includes_merge_in_order)
{
    char path[512];
    scn_doc *doc;
    scn_frame f;
    write_file(path, sizeof path, "inc/lib/tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    write_file(path, sizeof path, "inc/lib/a.json",
        "{\"materials\": {\"red\": {\"color\": [0.5, 0, 0]}, \"blue\": {\"color\": [0, 0, 0.5]}},"
        " \"meshes\": {\"tri\": {\"file\": \"tri.obj\"}},"
        " \"lights\": [{\"type\": \"point\", \"position\": [1, 0, 0]}],"
        " \"objects\": [{\"name\": \"a\", \"mesh\": \"tri\", \"material\": \"red\"}]}");
    write_file(path, sizeof path, "inc/b.json",
        "{\"scanlit\": 1, \"materials\": {\"blue\": {\"color\": [0, 0, 1]}},"
        " \"lights\": [{\"type\": \"point\", \"position\": [2, 0, 0]}],"
        " \"objects\": [{\"name\": \"b\", \"mesh\": \"tri\", \"material\": \"blue\"}]}");
    doc = load_ok("inc/main.json",
        "{\"include\": [\"lib/a.json\", \"b.json\"],"
        " \"materials\": {\"red\": {\"color\": [1, 0, 0]}},"
        " \"lights\": [{\"type\": \"point\", \"position\": [3, 0, 0]}],"
        " \"objects\": [{\"name\": \"main\", \"mesh\": \"tri\", \"material\": \"red\"}]}", NULL);
    build(doc, 0, 1, &f);
    ck_assert_int_eq(f.nlights, 3);
    assert_v3(f.lights[0].position, 1, 0, 0);
    assert_v3(f.lights[1].position, 2, 0, 0);
    assert_v3(f.lights[2].position, 3, 0, 0);
    ck_assert_int_eq(f.nobjects, 3);
    ck_assert_str_eq(f.objects[0].name, "a");
    ck_assert_str_eq(f.objects[1].name, "b");
    ck_assert_str_eq(f.objects[2].name, "main");
    assert_v3(f.objects[0].mat->kd, 1, 0, 0);
    assert_v3(f.objects[1].mat->kd, 0, 0, 1);
    ck_assert_uint_eq(f.objects[2].mesh->nverts, 3);
    scn_frame_free(&f);
    scn_free(doc);
}
END_TEST

START_TEST(include_cycle_refused)
{
    char path[512], msg[2048], want[2560];
    write_file(path, sizeof path, "cycle/a.json", "{\"include\": [\"b.json\"], \"objects\": []}");
    write_file(path, sizeof path, "cycle/b.json", "{\"include\": [\"a.json\"]}");
    first_error("cycle/a.json", NULL, msg, sizeof msg);
    snprintf(want, sizeof want, "%s/cycle/b.json:1:14: error: include cycle: "
             "%s/cycle/a.json -> %s/cycle/b.json -> %s/cycle/a.json", tmp, tmp, tmp, tmp);
    ck_assert_str_eq(msg, want);
}
END_TEST

/* Writes the chain deep/N-0.json -> deep/N-1.json -> ... of n files, the
 * last with an object; path gets the first. */
static void write_include_chain(char *path, size_t size, int n)
{
    char name[64], text[128];
    int i;
    for (i = n - 1; i >= 0; i--) {
        snprintf(name, sizeof name, "deep/%d-%d.json", n, i);
        if (i == n - 1) snprintf(text, sizeof text, "%s", minimal);
        else snprintf(text, sizeof text, "{\"include\": [\"%d-%d.json\"]}", n, i + 1);
        write_file(path, size, name, text);
    }
}

/* Includes nest LIM_INCLUDE_DEPTH files deep, the scene file counting;
 * the include that would go one deeper is refused at its place. */
START_TEST(includes_nest_at_most_the_limit_deep)
{
    char path[512], name[64], msg[2048], want[1024];
    scn_doc *doc;
    sl_diag d;
    snprintf(path, sizeof path, "%s/deep", tmp);
    ck_assert_int_eq(mkdir(path, 0777) == 0 || errno == EEXIST, 1);
    write_include_chain(path, sizeof path, LIM_INCLUDE_DEPTH);
    snprintf(name, sizeof name, "deep/%d-0.json", LIM_INCLUDE_DEPTH);
    sl_diag_init(&d);
    doc = load_with(name, NULL, &d);
    ck_assert_ptr_nonnull(doc);
    ck_assert_uint_eq(sl_diag_errors(&d), 0);
    scn_free(doc);
    sl_diag_free(&d);
    write_include_chain(path, sizeof path, LIM_INCLUDE_DEPTH + 1);
    snprintf(name, sizeof name, "deep/%d-0.json", LIM_INCLUDE_DEPTH + 1);
    first_error(name, NULL, msg, sizeof msg);
    snprintf(want, sizeof want, "%s/deep/%d-%d.json:1:14: error: includes nest more than %d "
             "files deep", tmp, LIM_INCLUDE_DEPTH + 1, LIM_INCLUDE_DEPTH - 1, LIM_INCLUDE_DEPTH);
    ck_assert_str_eq(msg, want);
}
END_TEST

/* A line of megabytes is read in one go, and what the messages quote of
 * it is short: a syntax error at its end, a key megabytes long. */
START_TEST(a_line_of_megabytes_is_reported_briefly)
{
    size_t n = 4u << 20, i;
    char *text = malloc(n + 128), path[512], msg[2048], want[1024];
    ck_assert_ptr_nonnull(text);
    i = (size_t)sprintf(text, "{\"objects\": [], \"");
    memset(text + i, 'k', n);
    i += n;
    sprintf(text + i, "\": 1 2}");
    write_file(path, sizeof path, "long_line.json", text);
    first_error("long_line.json", NULL, msg, sizeof msg);
    snprintf(want, sizeof want, "%s:1:%zu: error: syntax error: missing ',' before '2'", path,
             i + 6);
    ck_assert_str_eq(msg, want);
    sprintf(text + i, "\": 1}");
    write_file(path, sizeof path, "long_line.json", text);
    first_error("long_line.json", NULL, msg, sizeof msg);
    ck_assert_msg(strstr(msg, "error: unknown key 'kkkkkkkkkk") && strlen(msg) < 200, "%s", msg);
    free(text);
}
END_TEST

/* A mistake in an included file is reported at its place in that file,
 * also when the including file uses it. */
START_TEST(include_error_at_its_own_position)
{
    char path[512], msg[2048], want[1024];
    write_file(path, sizeof path, "incerr/lib.json",
        "{\n  \"materials\": {\n    \"wood\": {\"diffuse\": [0.5, 0.3], \"specular\": 0}\n  }\n}\n");
    write_file(path, sizeof path, "incerr/main.json",
        "{\"include\": [\"lib.json\"],\n"
        " \"objects\": [{\"mesh\": {\"primitive\": \"cube\"}, \"material\": \"wood\"}]}");
    first_error("incerr/main.json", NULL, msg, sizeof msg);
    snprintf(want, sizeof want, "%s/incerr/lib.json:3:25: error: 'diffuse' must be "
             "a colour: a number, [r, g, b] or \"#rrggbb\", not an array of 2 values", tmp);
    ck_assert_str_eq(msg, want);
}
END_TEST

/* Writes text as name; its first error must be PATH followed by want. */
static void assert_first_error(const char *name, const char *text, const char *want)
{
    char path[512], msg[2048], full[1024];
    write_file(path, sizeof path, name, text);
    first_error(name, NULL, msg, sizeof msg);
    snprintf(full, sizeof full, "%s%s", path, want);
    ck_assert_str_eq(msg, full);
}

/* cJSON skips a UTF-8 byte-order mark; a repeated key of the top-level
 * object is still reported at itself, and the first one at its own line. */
START_TEST(duplicate_key_after_byte_order_mark_at_its_key)
{
    assert_first_error("dup_bom.json",
                       "\xEF\xBB\xBF{\n  \"objects\": [],\n  \"objects\": []\n}\n",
                       ":3:3: error: duplicate key 'objects' (first at line 2)");
}
END_TEST

/* A multi-byte character in a comment before an object is one column, and
 * a repeated key of that object is reported at the key, not at the brace
 * (column 21). */
START_TEST(duplicate_key_after_multibyte_comment_at_its_key)
{
    assert_first_error("dup_comment.json",
                       "{\n  \"render\": /* \xC3\xA9 */ {\"width\": 64, \"width\": 32},\n"
                       "  \"objects\": []\n}\n",
                       ":2:35: error: duplicate key 'width' (first at line 2)");
}
END_TEST

/* Jobs: output and frames as given; render, camera and ambient merged
 * over the scene's; set applied to that job only. */
START_TEST(jobs_override_per_job)
{
    scn_doc *doc = load_ok("jobs.json",
        "{\"render\": {\"width\": 64, \"height\": 32},"
        " \"camera\": {\"position\": [0, 0, 10]},"
        " \"lights\": [{\"type\": \"point\", \"position\": [0, 1, 0]}],"
        " \"objects\": [{\"mesh\": {\"primitive\": \"cube\"}}],"
        " \"jobs\": [{\"output\": \"out/a-###.exr\", \"frames\": [5, 7],"
        "   \"render\": {\"width\": 128}, \"camera\": {\"fov\": 20}, \"ambient\": 0.5,"
        "   \"set\": {\"lights.0.intensity\": 3}},"
        "  {\"output\": \"out/b.png\"}, {\"frames\": 3}]}", NULL);
    sl_job_info job;
    scn_frame f;
    ck_assert_uint_eq(scn_job_count(doc), 3);
    scn_job(doc, 0, &job);
    assert_job(&job, "out/a-###.exr", 5, 7);
    build(doc, 0, 5, &f);
    ck_assert_int_eq(f.render.width, 128);
    ck_assert_int_eq(f.render.height, 32);
    ck_assert_float_eq_tol(f.camera.fov, 20, TOL);
    assert_v3(f.camera.position, 0, 0, 10);
    assert_v3(f.ambient, 0.5f, 0.5f, 0.5f);
    assert_v3(f.lights[0].id, 3, 3, 3);
    scn_frame_free(&f);
    scn_job(doc, 1, &job);
    assert_job(&job, "out/b.png", 1, 1);
    build(doc, 1, 1, &f);
    ck_assert_int_eq(f.render.width, 64);
    ck_assert_float_eq_tol(f.camera.fov, 45, TOL);
    assert_v3(f.ambient, 0.1f, 0.1f, 0.1f);
    assert_v3(f.lights[0].id, 1, 1, 1);
    scn_frame_free(&f);
    /* frames 1..3 without an output: the base name and a '#' run */
    scn_job(doc, 2, &job);
    assert_job(&job, "jobs-####.png", 1, 3);
    scn_free(doc);
}
END_TEST

/* A job list: each job names a scene (next to the list), loaded once;
 * the job's frames, output and overrides apply, the scene's own jobs
 * do not; --set overrides reach every scene. */
START_TEST(job_list_jobs_name_scenes)
{
    static const char *const sets[] = {"render.height=10"};
    sl_load_options opt = {.sets = sets, .nsets = 1};
    char path[512];
    sl_job_info job;
    scn_doc *doc;
    scn_frame f;
    write_file(path, sizeof path, "list/scenes/box.json",
        "{\"render\": {\"width\": 64}, \"jobs\": [{\"output\": \"not-this.png\"}],"
        " \"objects\": [{\"name\": \"box\", \"mesh\": {\"primitive\": \"cube\"}}]}");
    doc = load_ok("list/list.json",
        "{\"scanlit\": 1, \"jobs\": ["
        "  {\"scene\": \"scenes/box.json\", \"output\": \"a.png\", \"render\": {\"width\": 32}},"
        "  {\"scene\": \"scenes/box.json\", \"frames\": [2, 3],"
        "   \"set\": {\"objects.box.translate\": [1, 0, 0]}}]}", &opt);
    ck_assert_uint_eq(scn_job_count(doc), 2);
    scn_job(doc, 0, &job);
    ck_assert_str_eq(job.output, "a.png");
    build(doc, 0, 1, &f);
    ck_assert_int_eq(f.render.width, 32);
    ck_assert_int_eq(f.render.height, 10);
    assert_v3(m4_point(&f.objects[0].model, v3(0, 0, 0)), 0, 0, 0);
    scn_frame_free(&f);
    scn_job(doc, 1, &job);
    assert_job(&job, "box-####.png", 2, 3);
    build(doc, 1, 2, &f);
    ck_assert_int_eq(f.render.width, 64);
    assert_v3(m4_point(&f.objects[0].model, v3(0, 0, 0)), 1, 0, 0);
    scn_frame_free(&f);
    scn_free(doc);
}
END_TEST

START_TEST(job_list_reads_a_scene_and_its_meshes_once)
{
    /* Three jobs of one scene with a mesh file: the files read are the
     * list, the scene and the mesh, once each, and every job's frame draws
     * the very same mesh. */
    char path[512];
    scn_doc *doc;
    scn_frame f;
    const mesh *first;
    size_t j;
    write_file(path, sizeof path, "once/tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    write_file(path, sizeof path, "once/scene.json",
        "{\"meshes\": {\"t\": {\"file\": \"tri.obj\"}}, \"objects\": [{\"mesh\": \"t\"}]}");
    doc = load_ok("once/list.json",
        "{\"jobs\": [{\"scene\": \"scene.json\", \"output\": \"a.png\"},"
        "  {\"scene\": \"scene.json\", \"output\": \"b.png\", \"render\": {\"width\": 8}},"
        "  {\"scene\": \"./scene.json\", \"output\": \"c.png\"}]}", NULL);
    ck_assert_uint_eq(scn_job_count(doc), 3);
    ck_assert_ptr_nonnull(strstr(scn_dep(doc, 0), "once/list.json"));
    ck_assert_ptr_nonnull(strstr(scn_dep(doc, 1), "once/scene.json"));
    ck_assert_ptr_nonnull(strstr(scn_dep(doc, 2), "once/tri.obj"));
    ck_assert_ptr_null(scn_dep(doc, 3));
    build(doc, 0, 1, &f);
    first = f.objects[0].mesh;
    ck_assert_ptr_nonnull(first);
    scn_frame_free(&f);
    for (j = 1; j < 3; j++) {
        build(doc, j, 1, &f);
        ck_assert_ptr_eq(f.objects[0].mesh, first);
        scn_frame_free(&f);
    }
    scn_free(doc);
}
END_TEST

/* translate keys [1, 0] .. [11, 10] on x, linear and smooth:
 * frame 3: t = 0.2; linear 2; smooth 0.2^2 * (3 - 0.4) * 10 = 1.04.
 * frame 0 holds the first key (0), frame 20 the last (10).
 * Three keys [1, 0], [5, 4], [9, 0]: frame 7 is halfway down: 2. */
START_TEST(animation_linear_and_smooth)
{
    scn_doc *doc = load_ok("anim.json",
        "{\"objects\": ["
        "  {\"mesh\": {\"primitive\": \"cube\"}, \"translate\": {\"keys\": [[1, [0, 0, 0]], [11, [10, 0, 0]]]}},"
        "  {\"mesh\": {\"primitive\": \"cube\"}, \"translate\": {\"keys\": [[1, [0, 0, 0]], [11, [10, 0, 0]]], \"ease\": \"smooth\"},"
        "   \"material\": {\"diffuse\": {\"keys\": [[1, 0], [5, 4], [9, 0]]}}}],"
        " \"jobs\": [{\"output\": \"a-##.png\", \"frames\": [0, 20]}]}", NULL);
    scn_frame f;
    build(doc, 0, 3, &f);
    assert_v3(m4_point(&f.objects[0].model, v3(0, 0, 0)), 2, 0, 0);
    ck_assert_float_eq_tol(m4_point(&f.objects[1].model, v3(0, 0, 0)).x, 1.04f, 1e-4f);
    scn_frame_free(&f);
    build(doc, 0, 0, &f);
    assert_v3(m4_point(&f.objects[0].model, v3(0, 0, 0)), 0, 0, 0);
    scn_frame_free(&f);
    build(doc, 0, 20, &f);
    assert_v3(m4_point(&f.objects[0].model, v3(0, 0, 0)), 10, 0, 0);
    scn_frame_free(&f);
    build(doc, 0, 7, &f);
    assert_v3(f.objects[1].mat->kd, 2, 2, 2);
    scn_frame_free(&f);
    scn_free(doc);
}
END_TEST

/* Values that are each in range may combine badly at some frame: the
 * camera moving onto its up axis is caught at load, with the frame. */
START_TEST(animation_checked_at_every_frame)
{
    char path[512], msg[2048], want[1024];
    write_file(path, sizeof path, "anim_bad.json",
        "{\"camera\": {\"position\": {\"keys\": [[1, [0, 0, 5]], [5, [0, 5, 0]]]}},\n"
        " \"objects\": [], \"jobs\": [{\"output\": \"a-#.png\", \"frames\": 9}]}");
    first_error("anim_bad.json", NULL, msg, sizeof msg);
    snprintf(want, sizeof want, "%s/anim_bad.json:1:12: error: 'up' is parallel to the "
             "view direction (target - position) (at frame 5)", tmp);
    ck_assert_str_eq(msg, want);
}
END_TEST

/* A scene without lights loads, with one warning however many jobs it
 * has, at the place lights would be; a scene that has errors gets none. */
START_TEST(scene_without_lights_warns_once)
{
    char path[512];
    sl_diag d;
    write_file(path, sizeof path, "unlit.json",
        "{\"objects\": [{\"mesh\": {\"primitive\": \"cube\"}}],\n"
        " \"jobs\": [{\"output\": \"a.png\"}, {\"output\": \"b.png\", \"render\": {\"width\": 9}}]}");
    sl_diag_init(&d);
    scn_free(load_with("unlit.json", NULL, &d));
    ck_assert_uint_eq(d.count, 1);
    ck_assert_uint_eq(sl_diag_errors(&d), 0);
    ck_assert_str_eq(d.items[0].file, path);
    ck_assert(d.items[0].line == 1 && d.items[0].column == 1);
    ck_assert_str_eq(d.items[0].message, "no lights: only 'ambient' and the materials' "
                                         "'emission' light the scene, so its objects look flat");
    sl_diag_free(&d);
    write_file(path, sizeof path, "unlit_bad.json",
        "{\"render\": {\"width\": 0}, \"objects\": [{\"mesh\": {\"primitive\": \"cube\"}}]}");
    sl_diag_init(&d);
    ck_assert_ptr_null(load_with("unlit_bad.json", NULL, &d));
    ck_assert_uint_eq(d.count, 1);
    ck_assert_int_eq(d.items[0].severity, SL_ERROR);
    sl_diag_free(&d);
}
END_TEST

typedef struct {
    const scn_doc *doc;
    int frame;
    float x;
    int rc;
} build_job;

static void *build_on_thread(void *arg)
{
    build_job *j = arg;
    scn_frame f;
    sl_error e;
    j->rc = scn_frame_build(j->doc, 0, j->frame, &f, &e);
    if (j->rc == 0) j->x = m4_point(&f.objects[0].model, v3(0, 0, 0)).x;
    scn_frame_free(&f);
    return NULL;
}

/* Frames are built from the loaded scene on several threads at once;
 * frame k of the keys [1, 0] .. [9, 8] puts x at k - 1. */
START_TEST(frames_build_on_threads_at_once)
{
    scn_doc *doc = load_ok("threads.json",
        "{\"objects\": [{\"mesh\": {\"primitive\": \"cube\"},"
        "  \"translate\": {\"keys\": [[1, [0, 0, 0]], [9, [8, 0, 0]]]}}],"
        " \"jobs\": [{\"output\": \"t-#.png\", \"frames\": 8}]}", NULL);
    pthread_t th[8];
    build_job jobs[8];
    int i;
    for (i = 0; i < 8; i++) {
        jobs[i].doc = doc;
        jobs[i].frame = i + 1;
        ck_assert_int_eq(pthread_create(&th[i], NULL, build_on_thread, &jobs[i]), 0);
    }
    for (i = 0; i < 8; i++) {
        pthread_join(th[i], NULL);
        ck_assert_int_eq(jobs[i].rc, 0);
        ck_assert_float_eq_tol(jobs[i].x, (float)i, TOL);
    }
    scn_free(doc);
}
END_TEST

/* cJSON's allocations, counted through its hooks. */
static long json_blocks;

static void *counting_malloc(size_t n)
{
    json_blocks++;
    return mem_plain_malloc(n);
}

static void counting_free(void *p)
{
    if (p) json_blocks--;
    mem_plain_free(p);
}

/* Loading compiles the trees into the model and frees them: with an
 * include, a job whose overrides give it a view tree, an animated value
 * and an inline mesh, no cJSON block is alive once scn_load returns. */
START_TEST(no_json_tree_outlives_loading)
{
    cJSON_Hooks hooks = {counting_malloc, counting_free}, mem = {mem_plain_malloc, mem_plain_free};
    char buf[512];
    scn_doc *doc;
    sl_diag d;
    long before;
    scn_frame f;
    write_file(buf, sizeof buf, "alive/parts.json",
               "{\"materials\": {\"red\": {\"diffuse\": [1, 0, 0]}}}");
    write_file(buf, sizeof buf, "alive/scene.json",
        "{\"include\": [\"parts.json\"],"
        " \"meshes\": {\"tri\": {\"positions\": [0,0,0, 1,0,0, 0,1,0], \"faces\": [[0,1,2]]}},"
        " \"lights\": [{\"type\": \"point\", \"position\": [0, 0, 4]}],"
        " \"objects\": [{\"mesh\": \"tri\", \"material\": \"red\","
        "   \"rotate\": {\"keys\": [[1, [0, 0, 0]], [4, [0, 90, 0]]]}}],"
        " \"jobs\": [{\"frames\": 4, \"output\": \"a-#.png\","
        "   \"set\": {\"render.samples\": 2, \"lights.0.intensity\": 2}}]}");
    js_init(); /* before the counting hooks, so that they stay */
    cJSON_InitHooks(&hooks);
    before = json_blocks;
    sl_diag_init(&d);
    doc = load_with("alive/scene.json", NULL, &d);
    ck_assert_ptr_nonnull(doc);
    ck_assert_uint_eq(sl_diag_errors(&d), 0);
    ck_assert_int_eq(json_blocks, before);
    build(doc, 0, 4, &f);
    ck_assert_int_eq(f.render.samples, 2);
    scn_frame_free(&f);
    scn_free(doc);
    sl_diag_free(&d);
    cJSON_InitHooks(&mem);
    ck_assert_int_eq(json_blocks, before);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("scene");
    ts_dir("tmp/scene", tmp, sizeof tmp);
    ts_add(s, "minimal_scene_has_spec_defaults",
           minimal_scene_has_spec_defaults, 0);
    ts_add(s, "light_defaults", light_defaults, 0);
    ts_add(s, "primitive_defaults", primitive_defaults, 0);
    ts_add(s, "colour_shorthand", colour_shorthand, 0);
    ts_add(s, "color_sets_diffuse_and_ambient",
           color_sets_diffuse_and_ambient, 0);
    ts_add(s, "light_intensity_premultiplied",
           light_intensity_premultiplied, 0);
    ts_add(s, "spot_angles_stored_as_cosines",
           spot_angles_stored_as_cosines, 0);
    ts_add(s, "rotate_order_is_x_then_y_then_z",
           rotate_order_is_x_then_y_then_z, 0);
    ts_add(s, "named_and_inline_meshes_and_materials",
           named_and_inline_meshes_and_materials, 0);
    ts_add(s, "mesh_file_relative_to_scene", mesh_file_relative_to_scene, 0);
    ts_add(s, "comments_allowed", comments_allowed, 0);
    ts_add(s, "overrides_apply", overrides_apply, 0);
    ts_add(s, "bad_override_reported_as_override",
           bad_override_reported_as_override, 0);
    ts_add(s, "shading_override", shading_override, 0);
    ts_add(s, "includes_merge_in_order", includes_merge_in_order, 0);
    ts_add(s, "include_cycle_refused", include_cycle_refused, 0);
    ts_add(s, "includes_nest_at_most_the_limit_deep", includes_nest_at_most_the_limit_deep, 0);
    ts_add(s, "a_line_of_megabytes_is_reported_briefly",
           a_line_of_megabytes_is_reported_briefly, 0);
    ts_add(s, "include_error_at_its_own_position",
           include_error_at_its_own_position, 0);
    ts_add(s, "duplicate_key_after_byte_order_mark_at_its_key",
           duplicate_key_after_byte_order_mark_at_its_key, 0);
    ts_add(s, "duplicate_key_after_multibyte_comment_at_its_key",
           duplicate_key_after_multibyte_comment_at_its_key, 0);
    ts_add(s, "jobs_override_per_job", jobs_override_per_job, 0);
    ts_add(s, "job_list_jobs_name_scenes", job_list_jobs_name_scenes, 0);
    ts_add(s, "job_list_reads_once", job_list_reads_a_scene_and_its_meshes_once, 0);
    ts_add(s, "animation_linear_and_smooth", animation_linear_and_smooth, 0);
    ts_add(s, "animation_checked_at_every_frame",
           animation_checked_at_every_frame, 0);
    ts_add(s, "scene_without_lights_warns_once", scene_without_lights_warns_once, 0);
    ts_add(s, "hex_colours_are_srgb", hex_colours_are_srgb, 0);
    ts_add(s, "frames_build_on_threads_at_once",
           frames_build_on_threads_at_once, 0);
    ts_add(s, "no_json_tree_outlives_loading", no_json_tree_outlives_loading, 0);
    return ts_run(s);
}
