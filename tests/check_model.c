/* Unit tests of the scene model (src/model.c): curves evaluated at
 * frames, and jobs that share what their overrides leave alone — arrays
 * and meshes by handle. Scenes are written into build/tests/tmp/model.
 * Run from the project root. */
#include <check.h>
#include <stdio.h>
#include <string.h>
#include "scene.h"
#include "testpng.h"
#include "testsuite.h"

#define TOL 1e-6f

static char tmp[512];

/* Writes text as tmp/name and loads it, which must give no error. */
static scn_doc *load_text(const char *name, const char *text)
{
    char path[1024], msg[1024] = "";
    scn_doc *doc;
    sl_diag d;
    snprintf(path, sizeof path, "%s/%s", tmp, name);
    ck_assert_int_eq(tp_write(path, text), 0);
    sl_diag_init(&d);
    doc = scn_load(path, NULL, &d);
    if (d.count) sl_error_format(&d.items[0], msg, sizeof msg);
    ck_assert_msg(doc && sl_diag_errors(&d) == 0, "%s: %s", path, msg);
    sl_diag_free(&d);
    return doc;
}

/* Keys [1, 10], [3, 30], [5, 20]: held before the first and after the
 * last; linear between; smoothstep eases t = 0.25 to 0.15625. */
START_TEST(curves_hold_and_interpolate)
{
    double frames[] = {1, 3, 5};
    float values[] = {10, 30, 20}, out;
    scn_curve c = {1, 0, 3, frames, values};
    scn_value v = {{0, 0, 0, 0}, &c};
    scn_value_at(&v, 1, 0.0f, &out);
    ck_assert_float_eq_tol(out, 10, TOL);
    scn_value_at(&v, 1, 2.0f, &out);
    ck_assert_float_eq_tol(out, 20, TOL);
    scn_value_at(&v, 1, 3.0f, &out);
    ck_assert_float_eq_tol(out, 30, TOL);
    scn_value_at(&v, 1, 4.5f, &out);
    ck_assert_float_eq_tol(out, 22.5f, TOL);
    scn_value_at(&v, 1, 9.0f, &out);
    ck_assert_float_eq_tol(out, 20, TOL);
    c.ease = 1;
    scn_value_at(&v, 1, 1.5f, &out);
    ck_assert_float_eq_tol(out, 10 + 20 * 0.15625f, TOL);
}
END_TEST

START_TEST(constant_values_ignore_the_frame)
{
    scn_value v = {{1, 2, 3, 0}, NULL};
    float out[3];
    scn_value_at(&v, 3, 1e6f, out);
    ck_assert_float_eq(out[0], 1);
    ck_assert_float_eq(out[1], 2);
    ck_assert_float_eq(out[2], 3);
}
END_TEST

static const char two_meshes[] =
    "{\"meshes\": {\"tri\": {\"positions\": [0,0,0, 1,0,0, 0,1,0], \"faces\": [[0,1,2]]},"
    "            \"ball\": {\"primitive\": \"sphere\", \"segments\": 8, \"rings\": 4}},"
    " \"lights\": [{\"type\": \"point\", \"position\": [0, 0, 4]}],"
    " \"objects\": [{\"mesh\": \"tri\"}, {\"mesh\": \"ball\"}],"
    " \"jobs\": [{\"output\": \"a.png\"},"
    "          {\"output\": \"b.png\", \"set\": {\"render.samples\": 3}},"
    "          {\"output\": \"c.png\", \"camera\": {\"fov\": 20}, \"ambient\": 0.5},"
    "          {\"output\": \"d.png\", \"set\": {\"lights.0.intensity\": 2}},"
    "          {\"output\": \"e.png\", \"set\": {\"meshes.ball.segments\": 6}}]}";

/* Jobs that change only render, camera or ambient share the scene's
 * materials, lights and objects arrays, and so its meshes. */
START_TEST(jobs_share_what_they_do_not_override)
{
    scn_doc *doc = load_text("share.json", two_meshes);
    const scn_view *a = &doc->jobs[0].view, *b = &doc->jobs[1].view;
    const scn_view *c = &doc->jobs[2].view;
    ck_assert_int_eq(b->render.samples, 3);
    ck_assert_int_eq(a->render.samples, 1);
    ck_assert_ptr_eq(b->objects, a->objects);
    ck_assert_ptr_eq(b->materials, a->materials);
    ck_assert_ptr_eq(b->lights, a->lights);
    ck_assert_ptr_eq(c->objects, a->objects);
    ck_assert_ptr_eq(c->lights, a->lights);
    ck_assert_float_eq_tol(c->camera.fov.v[0], 20, TOL);
    ck_assert_float_eq_tol(c->ambient.v[0], 0.5f, TOL);
    scn_free(doc);
}
END_TEST

/* A job that changes a light has lights of its own and shares the
 * objects; one that changes a mesh has its own objects, a new mesh for
 * it, and the same handle for the mesh it left alone. */
START_TEST(jobs_own_what_they_override)
{
    scn_doc *doc = load_text("own.json", two_meshes);
    const scn_view *a = &doc->jobs[0].view, *d = &doc->jobs[3].view;
    const scn_view *e = &doc->jobs[4].view;
    ck_assert_ptr_ne(d->lights, a->lights);
    ck_assert_float_eq_tol(d->lights[0].intensity.v[0], 2, TOL);
    ck_assert_float_eq_tol(a->lights[0].intensity.v[0], 1, TOL);
    ck_assert_ptr_eq(d->objects, a->objects);
    ck_assert_ptr_ne(e->objects, a->objects);
    ck_assert_ptr_eq(e->objects[0].mesh, a->objects[0].mesh);
    ck_assert_ptr_ne(e->objects[1].mesh, a->objects[1].mesh);
    ck_assert_uint_eq(e->objects[1].mesh->nfaces, 6 * 4);
    ck_assert_uint_eq(a->objects[1].mesh->nfaces, 8 * 4);
    ck_assert_uint_eq(doc->nmeshes, 3);
    scn_free(doc);
}
END_TEST

/* Forty jobs over one inline mesh, each changing the sample count, make
 * one mesh, not forty. */
START_TEST(forty_jobs_make_one_mesh)
{
    char text[8192];
    size_t len;
    int i;
    scn_doc *doc;
    len = (size_t)snprintf(text, sizeof text,
        "{\"meshes\": {\"tri\": {\"positions\": [0,0,0, 1,0,0, 0,1,0], \"faces\": [[0,1,2]]}},"
        " \"objects\": [{\"mesh\": \"tri\"}], \"jobs\": [");
    for (i = 0; i < 40; i++)
        len += (size_t)snprintf(text + len, sizeof text - len,
                                "%s{\"output\": \"j%d.png\", \"set\": {\"render.samples\": %d}}",
                                i ? ", " : "", i, i % 4 + 1);
    snprintf(text + len, sizeof text - len, "]}");
    doc = load_text("forty.json", text);
    ck_assert_uint_eq(doc->njobs, 40);
    ck_assert_uint_eq(doc->nmeshes, 1);
    for (i = 1; i < 40; i++)
        ck_assert_ptr_eq(doc->jobs[i].view.objects, doc->jobs[0].view.objects);
    ck_assert_int_eq(doc->jobs[39].view.render.samples, 4);
    scn_free(doc);
}
END_TEST

/* A job that overrides an object by name, through an override path,
 * leaves the scene's object as it was for the other jobs. */
START_TEST(overrides_leave_the_scene_alone)
{
    scn_doc *doc = load_text("alone.json",
        "{\"objects\": [{\"name\": \"box\", \"mesh\": {\"primitive\": \"cube\"},"
        "   \"translate\": [1, 2, 3]}],"
        " \"jobs\": [{\"output\": \"a.png\", \"set\": {\"objects.box.translate\": [4, 5, 6]}},"
        "          {\"output\": \"b.png\"}]}");
    scn_frame f;
    sl_error e;
    ck_assert_int_eq(scn_frame_build(doc, 0, 1, &f, &e), 0);
    ck_assert_float_eq_tol(f.objects[0].model.m[0][3], 4, TOL);
    scn_frame_free(&f);
    ck_assert_int_eq(scn_frame_build(doc, 1, 1, &f, &e), 0);
    ck_assert_float_eq_tol(f.objects[0].model.m[0][3], 1, TOL);
    ck_assert_str_eq(f.objects[0].name, "box");
    ck_assert_ptr_eq(doc->jobs[0].view.objects[0].mesh, doc->jobs[1].view.objects[0].mesh);
    scn_frame_free(&f);
    scn_free(doc);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("model");
    ts_dir("tmp/model", tmp, sizeof tmp);
    ts_add(s, "curves_hold_and_interpolate", curves_hold_and_interpolate, 0);
    ts_add(s, "constant_values_ignore_the_frame", constant_values_ignore_the_frame, 0);
    ts_add(s, "jobs_share_what_they_do_not_override",
           jobs_share_what_they_do_not_override, 0);
    ts_add(s, "jobs_own_what_they_override", jobs_own_what_they_override, 0);
    ts_add(s, "forty_jobs_make_one_mesh", forty_jobs_make_one_mesh, 0);
    ts_add(s, "overrides_leave_the_scene_alone", overrides_leave_the_scene_alone, 0);
    return ts_run(s);
}
