/* Tests of the frame pipeline (src/render.c and what it calls) on frames
 * built by hand. Unless a test says otherwise the camera sits at the
 * origin looking down -Z with a 90 degree field of view on a 32 x 32
 * image, so at depth d the view is 2d wide and pixel centre (c, r) looks
 * along (x, y) = ((c + 0.5) / 16 - 1, 1 - (r + 0.5) / 16) * d. */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "mem.h"
#include "mesh.h"
#include "parts.h"
#include "render.h"
#include "shade.h"
#include "testsuite.h"

#define S 32
#define TOL 1e-4f

typedef struct fixture {
    scn_frame f;
    material mat[4];
    light lights[2];
    scn_object obj[4];
    mesh mesh[4];
    int nmesh;
    img im;
    sl_stats st;
} fixture;

/* An emissive white material (colour 1 whatever the lights) as mat[0]. */
static void fx_init(fixture *x)
{
    memset(x, 0, sizeof *x);
    x->f.render.width = x->f.render.height = S;
    x->f.render.shading = SHADE_FLAT;
    x->f.render.samples = 1;
    x->f.render.perspective_correct = true;
    x->f.render.cull = CULL_BACK;
    x->f.camera.position = v3(0, 0, 0);
    x->f.camera.target = v3(0, 0, -1);
    x->f.camera.up = v3(0, 1, 0);
    x->f.camera.fov = 90;
    x->f.camera.height = 2;
    x->f.camera.near = 0.1f;
    x->f.camera.far = 100;
    x->mat[0].emission = v3(1, 1, 1);
    x->f.materials = x->mat;
    x->f.nmaterials = 4;
    x->f.lights = x->lights;
    x->f.objects = x->obj;
}

static void fx_free(fixture *x)
{
    int i;
    for (i = 0; i < x->nmesh; i++) mesh_free(&x->mesh[i]);
    img_free(&x->im);
}

/* A one-face mesh of n corners at p (normals nrm, or the face normal
 * (0,0,1) repeated when nrm is NULL). */
static mesh *fx_face(fixture *x, int n, const vec3 *p, const vec3 *nrm)
{
    mesh *m = &x->mesh[x->nmesh++];
    int i;
    ck_assert_int_eq(mesh_alloc(m, (uint32_t)n, 1, (uint32_t)n, 1, 0), 0);
    for (i = 0; i < n; i++) {
        m->pos[i] = p[i];
        m->nrm[i] = nrm ? nrm[i] : v3(0, 0, 1);
        m->index[i] = (uint32_t)i;
    }
    return m;
}

/* A square of half-size h at depth z (facing +Z, CCW from the camera),
 * centred at (cx, cy). */
static mesh *fx_square(fixture *x, float cx, float cy, float h, float z)
{
    vec3 p[4];
    p[0] = v3(cx - h, cy - h, z);
    p[1] = v3(cx + h, cy - h, z);
    p[2] = v3(cx + h, cy + h, z);
    p[3] = v3(cx - h, cy + h, z);
    return fx_face(x, 4, p, NULL);
}

static void fx_object(fixture *x, const mesh *m, int mat, shade_mode mode)
{
    scn_object *o = &x->obj[x->f.nobjects++];
    o->mesh = m;
    o->mat = &x->mat[mat];
    o->shading = mode;
    o->model = m4_identity();
    o->normal = m4_normal_matrix(&o->model);
    o->name = NULL;
}

/* A white directional light travelling along -Z (L = +Z), the only one. */
static void fx_light_along_minus_z(fixture *x)
{
    x->lights[0].type = LIGHT_DIRECTIONAL;
    x->lights[0].direction = v3(0, 0, -1);
    x->lights[0].id = v3(1, 1, 1);
    x->f.nlights = 1;
}

static void fx_render(fixture *x)
{
    sl_error e;
    ck_assert_int_eq(render_frame(&x->f, NULL, &x->im, &x->st, &e), 0);
    ck_assert_int_eq(x->im.width, x->f.render.width);
}

static const float *px(const fixture *x, int c, int r)
{
    return x->im.rgba + 4 * ((size_t)r * (size_t)x->im.width + (size_t)c);
}

/* Checks the colour of pixel v, within TOL. */
static void assert_rgb(const float *v, vec3 want)
{
    ck_assert_float_eq_tol(v[0], want.x, TOL);
    ck_assert_float_eq_tol(v[1], want.y, TOL);
    ck_assert_float_eq_tol(v[2], want.z, TOL);
}

static int covered(const fixture *x, int c, int r) { return px(x, c, r)[3] > 0.5f; }

static int count_covered(const fixture *x)
{
    int c, r, n = 0;
    for (r = 0; r < x->im.height; r++)
        for (c = 0; c < x->im.width; c++) n += covered(x, c, r);
    return n;
}

START_TEST(triangle_crossing_near_plane_covers_floor_only)
{
    /* A floor triangle at y = -1 from z = +10 (behind the eye) to
     * z = -100. A row r looks down along y = 1 - (r + 0.5) / 16 and meets
     * the floor at depth d = 1 / -y: rows 16 (d = 32) to 31 (d = 1.03)
     * see it, across the whole width (the triangle is wider than 2d
     * there); rows 0-15 look at or above the horizon. Without near-plane
     * clipping, the corners behind the eye would project upside down into
     * the top half. Its normal is +Y, facing the eye, so back-face culling
     * must keep it although two corners are behind the camera. */
    fixture x;
    vec3 p[3];
    int c, r;
    fx_init(&x);
    p[0] = v3(-1000, -1, 10);
    p[1] = v3(1000, -1, 10);
    p[2] = v3(0, -1, -100);
    fx_object(&x, fx_face(&x, 3, p, NULL), 0, SHADE_FLAT);
    fx_render(&x);
    for (r = 0; r < S; r++)
        for (c = 0; c < S; c++) {
            const float *v = px(&x, c, r);
            float want = r >= 16 ? 1.0f : 0.0f;
            ck_assert_msg(v[3] == want && v[0] == want, "pixel (%d,%d): %g", c, r, v[3]);
        }
    ck_assert_int_eq(x.st.faces_in, 1);
    ck_assert_int_eq(x.st.polygons_drawn, 1);
    ck_assert_int_eq(x.st.samples, 16 * S);
    fx_free(&x);
}
END_TEST

START_TEST(camera_inside_box_covers_every_pixel)
{
    /* From the centre of a closed cube every ray hits a wall: with culling
     * off every pixel is covered exactly (alpha 1, emissive colour 1). The
     * walls face outwards, so seen from inside they are all back faces:
     * culling back faces leaves nothing, culling front faces everything. */
    static const cull_mode modes[3] = {CULL_NONE, CULL_FRONT, CULL_BACK};
    static const int want[3] = {S * S, S * S, 0};
    int k, c, r;
    for (k = 0; k < 3; k++) {
        fixture x;
        fx_init(&x);
        ck_assert_int_eq(mesh_cube(&x.mesh[x.nmesh++], v3(2, 2, 2)), 0);
        x.f.camera.target = v3(1, 0.3f, 0.2f); /* looking into a corner region */
        x.f.render.cull = modes[k];
        fx_object(&x, &x.mesh[0], 0, SHADE_FLAT);
        fx_render(&x);
        ck_assert_int_eq(count_covered(&x), want[k]);
        for (r = 0; r < S; r++)
            for (c = 0; c < S; c++)
                ck_assert_float_eq(px(&x, c, r)[0], want[k] ? 1.0f : 0.0f);
        fx_free(&x);
    }
}
END_TEST

START_TEST(back_face_culling_modes)
{
    /* Two squares at z = -2: the left one counter-clockwise seen from the
     * camera (front), the right one clockwise (back). Pixel (8,16) sees
     * the left one (x = -0.97 at d = 2), pixel (24,16) the right one. */
    static const cull_mode modes[3] = {CULL_BACK, CULL_FRONT, CULL_NONE};
    static const int left[3] = {1, 0, 1}, right[3] = {0, 1, 1}, drawn[3] = {1, 1, 2};
    int k;
    for (k = 0; k < 3; k++) {
        fixture x;
        vec3 p[4];
        fx_init(&x);
        x.f.render.cull = modes[k];
        fx_object(&x, fx_square(&x, -1, 0, 0.8f, -2), 0, SHADE_FLAT);
        p[0] = v3(0.2f, -0.8f, -2);
        p[1] = v3(0.2f, 0.8f, -2);
        p[2] = v3(1.8f, 0.8f, -2);
        p[3] = v3(1.8f, -0.8f, -2);
        fx_object(&x, fx_face(&x, 4, p, NULL), 0, SHADE_FLAT);
        fx_render(&x);
        ck_assert_int_eq(covered(&x, 8, 16), left[k]);
        ck_assert_int_eq(covered(&x, 24, 16), right[k]);
        ck_assert_int_eq(x.st.faces_in, 2);
        ck_assert_int_eq(x.st.polygons_drawn, drawn[k]);
        fx_free(&x);
    }
}
END_TEST

/* Renders one square of half-size 0.5 at (cx, cy, z), facing the camera
 * unless flipped, and returns the frame's figures. The camera looks down
 * -Z from the origin with near 0.1 and far 100 (fx_init). */
static sl_stats left_out(float cx, float cy, float z, int flipped)
{
    fixture x;
    mesh *m;
    uint32_t t;
    fx_init(&x);
    m = fx_square(&x, cx, cy, 0.5f, z);
    if (flipped) {
        t = m->index[1];
        m->index[1] = m->index[3];
        m->index[3] = t;
    }
    fx_object(&x, m, 0, SHADE_FLAT);
    fx_render(&x);
    fx_free(&x);
    ck_assert_int_eq(x.st.faces_in, 1);
    ck_assert_int_eq(x.st.samples, 0);
    return x.st;
}

/* Beside the view (x = 50 at depth 2) or behind the eye (z = +2): both
 * are "outside", which camera.fit mends. */
START_TEST(stats_count_polygons_outside_the_view)
{
    sl_stats beside = left_out(50, 0, -2, 0), behind = left_out(0, 0, 2, 0);
    ck_assert_int_eq(beside.outside, 1);
    ck_assert_int_eq(behind.outside, 1);
    ck_assert_int_eq(beside.clipped + beside.culled + behind.clipped + behind.culled, 0);
}
END_TEST

/* Between the eye and near (z = -0.05) or beyond far (z = -200). */
START_TEST(stats_count_polygons_clipped_by_near_and_far)
{
    sl_stats close = left_out(0, 0, -0.05f, 0), far = left_out(0, 0, -200, 0);
    ck_assert_int_eq(close.clipped, 1);
    ck_assert_int_eq(far.clipped, 1);
    ck_assert_int_eq(close.outside + close.culled + far.outside + far.culled, 0);
}
END_TEST

/* In plain view but wound clockwise: a back face. */
START_TEST(stats_count_culled_polygons)
{
    sl_stats st = left_out(0, 0, -2, 1);
    ck_assert_int_eq(st.culled, 1);
    ck_assert_int_eq(st.outside + st.clipped, 0);
}
END_TEST

START_TEST(two_sided_back_face_lit_with_flipped_normal)
{
    /* A square at z = -2 wound clockwise seen from the camera (normal
     * -Z, away from the eye), lit by a directional light travelling along
     * -Z (L = +Z), kd = 0.5, cull none. With its own normal N.L = -1:
     * black. Two-sided, it is lit with -N = +Z: N.L = 1, colour 0.5. */
    int two, mode;
    for (two = 0; two < 2; two++)
        for (mode = SHADE_FLAT; mode <= SHADE_PHONG; mode++) {
            fixture x;
            vec3 p[4], n[4];
            int i;
            fx_init(&x);
            x.f.render.cull = CULL_NONE;
            x.mat[1].kd = v3(0.5f, 0.5f, 0.5f);
            x.mat[1].two_sided = two;
            fx_light_along_minus_z(&x);
            p[0] = v3(-1, -1, -2); p[1] = v3(-1, 1, -2);
            p[2] = v3(1, 1, -2);   p[3] = v3(1, -1, -2);
            for (i = 0; i < 4; i++) n[i] = v3(0, 0, -1);
            fx_object(&x, fx_face(&x, 4, p, n), 1, (shade_mode)mode);
            fx_render(&x);
            ck_assert_float_eq_tol(px(&x, 16, 16)[0], two ? 0.5f : 0.0f, TOL);
            ck_assert_float_eq(px(&x, 16, 16)[3], 1.0f);
            fx_free(&x);
        }
}
END_TEST

START_TEST(shading_modes_match_lighting_equation_under_directional_light)
{
    /* A square at z = -2 facing the camera, directional light along -Z so
     * N.L = 1 everywhere, kd = 0.5, no ambient or specular: every mode
     * gives exactly 0.5 at every covered pixel. */
    int mode, c, r;
    for (mode = SHADE_FLAT; mode <= SHADE_PHONG; mode++) {
        fixture x;
        fx_init(&x);
        x.mat[1].kd = v3(0.5f, 0.25f, 0.125f);
        fx_light_along_minus_z(&x);
        fx_object(&x, fx_square(&x, 0, 0, 1, -2), 1, (shade_mode)mode);
        fx_render(&x);
        /* the square spans x, y in [-1, 1] at d = 2: pixels 8..23 */
        ck_assert_int_eq(count_covered(&x), 16 * 16);
        for (r = 8; r < 24; r++)
            for (c = 8; c < 24; c++)
                assert_rgb(px(&x, c, r), v3(0.5f, 0.25f, 0.125f));
        fx_free(&x);
    }
}
END_TEST

/* A point light and a specular material over a square at z = -2 whose
 * top-left corner (-1.4375, 1.4375) projects exactly onto the centre of
 * pixel (4, 4): ((4 + 0.5) / 16 - 1) * 2 = -1.4375. It covers columns and
 * rows 4..26 (the centres 27.5 are on its right and bottom edges). */
static void point_lit_square(fixture *x, shade_mode mode, light_env *env)
{
    fx_init(x);
    x->mat[1].kd = v3(0.8f, 0.6f, 0.4f);
    x->mat[1].ks = v3(0.5f, 0.5f, 0.5f);
    x->mat[1].shininess = 8;
    x->lights[0].type = LIGHT_POINT;
    x->lights[0].position = v3(0.5f, 0.3f, 0);
    x->lights[0].id = x->lights[0].is = v3(1, 1, 1);
    x->lights[0].att[0] = 1;
    x->f.nlights = 1;
    fx_object(x, fx_square(x, 0, 0, 1.4375f, -2), 1, mode);
    env->lights = x->lights;
    env->nlights = 1;
    env->ambient = v3(0, 0, 0);
    env->specular = SPEC_BLINN_PHONG;
    env->eye = v3(0, 0, 0);
}

/* The world point on the plane z = -2 seen through pixel centre (c, r). */
static vec3 on_plane(int c, int r)
{
    return v3(((c + 0.5f) / 16 - 1) * 2, (1 - (r + 0.5f) / 16) * 2, -2);
}

START_TEST(gouraud_pixel_at_vertex_has_vertex_colour)
{
    fixture x;
    light_env env;
    vec3 want;
    point_lit_square(&x, SHADE_GOURAUD, &env);
    fx_render(&x);
    want = light_shade(&env, &x.mat[1], v3(-1.4375f, 1.4375f, -2), v3(0, 0, 1));
    ck_assert(covered(&x, 4, 4) && !covered(&x, 3, 4) && !covered(&x, 4, 3));
    assert_rgb(px(&x, 4, 4), want);
    fx_free(&x);
}
END_TEST

START_TEST(phong_evaluates_lighting_at_each_pixel)
{
    /* Phong must give the lighting equation at the world point each pixel
     * centre sees (perspective-correct position, renormalised normal). */
    static const int at[4][2] = {{4, 4}, {10, 7}, {16, 16}, {26, 20}};
    fixture x;
    light_env env;
    int k;
    point_lit_square(&x, SHADE_PHONG, &env);
    fx_render(&x);
    for (k = 0; k < 4; k++) {
        vec3 want = light_shade(&env, &x.mat[1], on_plane(at[k][0], at[k][1]), v3(0, 0, 1));
        assert_rgb(px(&x, at[k][0], at[k][1]), want);
    }
    fx_free(&x);
}
END_TEST

START_TEST(flat_uses_centroid_and_face_normal)
{
    /* One colour over the polygon: the equation at its centroid (0,0,-2)
     * with its Newell normal +Z. */
    fixture x;
    light_env env;
    vec3 want;
    point_lit_square(&x, SHADE_FLAT, &env);
    fx_render(&x);
    want = light_shade(&env, &x.mat[1], v3(0, 0, -2), v3(0, 0, 1));
    ck_assert_float_eq_tol(px(&x, 4, 4)[0], want.x, TOL);
    ck_assert_float_eq_tol(px(&x, 26, 26)[1], want.y, TOL);
    ck_assert_float_eq_tol(px(&x, 16, 9)[2], want.z, TOL);
    fx_free(&x);
}
END_TEST

START_TEST(perspective_correct_differs_on_slanted_quad)
{
    /* A floor quad y = -1, x = -1.5 .. 1.5, from z = -1 to z = -3 (wider
     * than the view at its near edge, but inside the guard band, so it is
     * drawn whole and scissored), Gouraud, lit by a directional light with
     * L = +Z and kd = 1: the near corners' normals are +Z (colour 1), the
     * far ones' +Y (colour 0), so the colour is 1 - t with t the
     * object-space fraction from near to far.
     * Row 26 looks along y = 1 - 26.5/16 = -0.65625 and meets the floor at
     * d = 1/0.65625 = 1.523810: t = (d - 1)/2 = 0.261905, colour 0.738095.
     * Screen-linear: the near edge is at pixel y = 32, the far edge at
     * (1 + 1/3) * 16 = 21.3333, so row 26.5 is (32 - 26.5) / 10.6667 =
     * 0.515625 of the way: colour 0.484375 - darker, as expected of
     * interpolation that ignores foreshortening. */
    int pc;
    for (pc = 0; pc < 2; pc++) {
        fixture x;
        vec3 p[4], n[4];
        fx_init(&x);
        x.f.render.perspective_correct = pc;
        x.mat[1].kd = v3(1, 1, 1);
        fx_light_along_minus_z(&x);
        p[0] = v3(-1.5f, -1, -1); p[1] = v3(1.5f, -1, -1);
        p[2] = v3(1.5f, -1, -3);  p[3] = v3(-1.5f, -1, -3);
        n[0] = n[1] = v3(0, 0, 1);
        n[2] = n[3] = v3(0, 1, 0);
        fx_object(&x, fx_face(&x, 4, p, n), 1, SHADE_GOURAUD);
        fx_render(&x);
        ck_assert_float_eq_tol(px(&x, 16, 26)[0], pc ? 0.738095f : 0.484375f, TOL);
        fx_free(&x);
    }
}
END_TEST

START_TEST(depth_ties_go_to_the_first_polygon)
{
    /* Two squares at one depth: red, then green reaching higher, so that
     * the green one's spans come first on the rows they share. Where both
     * cover a sample the red one, first in the scene, is seen, on one
     * band and on several, and in either order of the objects the first
     * one wins. */
    int order, threads;
    for (order = 0; order < 2; order++)
        for (threads = 1; threads <= 3; threads += 2) {
            sl_render_options opt = {.threads = threads};
            fixture x;
            sl_error e;
            const float *c;
            fx_init(&x);
            x.f.render.height = 80;
            x.mat[1 + order].emission = v3(1, 0, 0);
            x.mat[2 - order].emission = v3(0, 1, 0);
            fx_object(&x, fx_square(&x, 0, -0.2f, 0.6f, -2), 1, SHADE_FLAT);
            fx_object(&x, fx_square(&x, 0, 0.2f, 0.6f, -2), 2, SHADE_FLAT);
            ck_assert_int_eq(render_frame(&x.f, &opt, &x.im, NULL, &e), 0);
            c = px(&x, 16, 40); /* in both */
            ck_assert_float_eq(c[0], order ? 0.0f : 1.0f);
            ck_assert_float_eq(c[1], order ? 1.0f : 0.0f);
            fx_free(&x);
        }
}
END_TEST

START_TEST(depth_test_keeps_nearer_quad)
{
    /* A red square at z = -2 and a green one at z = -3 overlapping at the
     * centre: red wins whichever is drawn first. */
    int order;
    for (order = 0; order < 2; order++) {
        fixture x;
        mesh *near, *far;
        fx_init(&x);
        x.mat[1].emission = v3(1, 0, 0);
        x.mat[2].emission = v3(0, 1, 0);
        near = fx_square(&x, 0, 0, 1, -2);
        far = fx_square(&x, 0, 0, 2, -3);
        if (order) {
            fx_object(&x, far, 2, SHADE_FLAT);
            fx_object(&x, near, 1, SHADE_FLAT);
        } else {
            fx_object(&x, near, 1, SHADE_FLAT);
            fx_object(&x, far, 2, SHADE_FLAT);
        }
        fx_render(&x);
        ck_assert_float_eq(px(&x, 16, 16)[0], 1.0f);
        ck_assert_float_eq(px(&x, 16, 16)[1], 0.0f);
        /* pixel 6 looks at x = (6.5/16 - 1) d: -1.1875 at d = 2 (outside
         * red), -1.78 at d = 3 (inside green) */
        ck_assert_float_eq(px(&x, 6, 16)[0], 0.0f);
        ck_assert_float_eq(px(&x, 6, 16)[1], 1.0f);
        fx_free(&x);
    }
}
END_TEST

START_TEST(supersampling_box_filters_edge_pixel)
{
    /* Orthographic, view 2 units high: pixel column c spans
     * x = c/16 - 1 .. (c+1)/16 - 1. A square's left edge at x = -0.34375
     * is the middle of column 10 (10.5/16 - 1). With 2 x 2 samples at
     * 10.25 and 10.75 only the right half is in: alpha and colour 0.5 (on
     * a transparent black background). With 1 sample the centre lies on
     * the left edge and is in. */
    int n;
    for (n = 1; n <= 2; n++) {
        fixture x;
        vec3 p[4];
        int r;
        fx_init(&x);
        x.f.camera.ortho = true;
        x.f.render.samples = n;
        p[0] = v3(-0.34375f, -2, -2); p[1] = v3(2, -2, -2);
        p[2] = v3(2, 2, -2);          p[3] = v3(-0.34375f, 2, -2);
        fx_object(&x, fx_face(&x, 4, p, NULL), 0, SHADE_FLAT);
        fx_render(&x);
        for (r = 0; r < S; r++) {
            ck_assert_float_eq(px(&x, 9, r)[3], 0.0f);
            ck_assert_float_eq(px(&x, 10, r)[3], n == 2 ? 0.5f : 1.0f);
            ck_assert_float_eq(px(&x, 10, r)[0], n == 2 ? 0.5f : 1.0f);
            ck_assert_float_eq(px(&x, 11, r)[3], 1.0f);
        }
        fx_free(&x);
    }
}
END_TEST

START_TEST(depth_aov_is_view_axis_distance)
{
    /* A square at z = -4 filling the view: depth 4 at every pixel (the
     * distance along the view axis, not along the ray); normal +Z. The
     * same with an orthographic camera at z = -3. A half-size square
     * leaves the border as background: +inf, normal 0. */
    int ortho;
    for (ortho = 0; ortho < 2; ortho++) {
        fixture x;
        float d = ortho ? 3.0f : 4.0f;
        int c, r;
        fx_init(&x);
        x.f.camera.ortho = ortho;
        x.f.render.aovs = AOV_DEPTH | AOV_NORMAL;
        fx_object(&x, fx_square(&x, 0, 0, ortho ? 0.5f : 2.0f, -d), 0, SHADE_PHONG);
        fx_render(&x);
        ck_assert_ptr_nonnull(x.im.depth);
        ck_assert_ptr_nonnull(x.im.normal);
        for (r = 0; r < S; r++)
            for (c = 0; c < S; c++) {
                size_t i = (size_t)r * S + (size_t)c;
                int in = c >= 8 && c < 24 && r >= 8 && r < 24;
                if (in) {
                    ck_assert_float_eq_tol(x.im.depth[i], d, TOL);
                    ck_assert_float_eq_tol(x.im.normal[i].z, 1.0f, TOL);
                } else {
                    ck_assert(isinf(x.im.depth[i]) && x.im.depth[i] > 0);
                    ck_assert_float_eq(x.im.normal[i].z, 0.0f);
                }
            }
        fx_free(&x);
    }
}
END_TEST

START_TEST(degenerate_geometry_renders_safely)
{
    /* A triangle with a corner at the eye (w = 0) and one beside it, a
     * triangle with corners 1e30 away, a zero-area triangle and a
     * two-corner face: nothing may crash or produce NaN, and every pixel
     * is background (alpha 0) or covered (alpha 1). The huge triangle at
     * z = -2 is the wedge |x| <= -y below its apex (0, 0, -2), so each of
     * the rows 16-31 (below the view's centre) sees some of it. */
    fixture x;
    vec3 p[3];
    int c, r, covered_rows = 0;
    fx_init(&x);
    x.f.render.cull = CULL_NONE;
    x.f.render.aovs = AOV_DEPTH | AOV_NORMAL;
    p[0] = v3(0, 0, 0); p[1] = v3(1, 0, -1); p[2] = v3(0, 1, 0);
    fx_object(&x, fx_face(&x, 3, p, NULL), 0, SHADE_PHONG);
    p[0] = v3(-1e30f, -1e30f, -2); p[1] = v3(1e30f, -1e30f, -2); p[2] = v3(0, 0, -2);
    fx_object(&x, fx_face(&x, 3, p, NULL), 0, SHADE_GOURAUD);
    p[0] = v3(0.1f, 0.1f, -1); p[1] = v3(0.2f, 0.2f, -1); p[2] = v3(0.3f, 0.3f, -1);
    fx_object(&x, fx_face(&x, 3, p, NULL), 0, SHADE_FLAT);
    fx_object(&x, fx_face(&x, 2, p, NULL), 0, SHADE_FLAT);
    fx_render(&x);
    for (r = 0; r < S; r++) {
        int row_covered = 0;
        for (c = 0; c < S; c++) {
            const float *v = px(&x, c, r);
            ck_assert(v[3] == 0.0f || v[3] == 1.0f);
            ck_assert(isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]));
            ck_assert(!isnan(x.im.depth[r * S + c]));
            row_covered |= v[3] == 1.0f;
        }
        covered_rows += row_covered;
    }
    ck_assert_int_ge(covered_rows, 16);
    fx_free(&x);
}
END_TEST

/* A white directional light from the upper right front, the only one,
 * and a shiny orange as mat[1]. */
static void fx_shiny_under_white(fixture *x)
{
    x->lights[0].type = LIGHT_DIRECTIONAL;
    x->lights[0].id = x->lights[0].is = v3(1, 1, 1);
    x->lights[0].direction = v3_norm(v3(-1, -1, -1));
    x->f.nlights = 1;
    x->mat[1].kd = v3(0.8f, 0.5f, 0.2f);
    x->mat[1].ks = v3(0.5f, 0.5f, 0.5f);
    x->mat[1].shininess = 20;
}

START_TEST(bands_on_threads_give_identical_pixels)
{
    /* A Phong-lit sphere over several bands, on 1 and on 3 threads: the
     * bands are independent, so every float of the image is the same. */
    fixture x;
    sl_render_options opt = {.threads = 3};
    sl_error e;
    img one;
    mesh *m;
    fx_init(&x);
    x.f.render.width = 96;
    x.f.render.height = 200;
    fx_shiny_under_white(&x);
    m = &x.mesh[x.nmesh++];
    ck_assert_int_eq(mesh_sphere(m, 1, 24, 12), 0);
    fx_object(&x, m, 1, SHADE_PHONG);
    x.obj[0].model = m4_translate(v3(0, 0, -3));
    x.obj[0].normal = m4_normal_matrix(&x.obj[0].model);
    fx_render(&x);
    one = x.im;
    ck_assert_int_eq(render_frame(&x.f, &opt, &x.im, NULL, &e), 0);
    ck_assert_int_gt(count_covered(&x), 1000);
    ck_assert(memcmp(one.rgba, x.im.rgba, sizeof(float) * 4 * 96 * 200) == 0);
    img_free(&one);
    fx_free(&x);
}
END_TEST

START_TEST(geometry_on_threads_gives_identical_pixels)
{
    /* Two fine Gouraud spheres, one two-sided and cut by the near plane,
     * one a flat-shaded mesh without normals: more vertices and faces
     * than one piece of the geometry passes, so on 3 threads the pieces
     * are set up on several, some spanning both objects. Every float of
     * the image and every count is the same as on one. */
    fixture x;
    sl_render_options opt = {.threads = 3};
    sl_stats st;
    sl_error e;
    img one;
    mesh *a, *b;
    fx_init(&x);
    x.f.render.width = 120;
    x.f.render.height = 90;
    fx_shiny_under_white(&x);
    x.mat[1].two_sided = true;
    x.f.render.cull = CULL_NONE;
    a = &x.mesh[x.nmesh++];
    ck_assert_int_eq(mesh_sphere(a, 1, 96, 48), 0);
    b = &x.mesh[x.nmesh++];
    ck_assert_int_eq(mesh_sphere(b, 1, 64, 40), 0);
    mem_free(b->nrm);
    b->nrm = NULL;
    fx_object(&x, a, 1, SHADE_GOURAUD);
    x.obj[0].model = m4_translate(v3(-0.5f, 0, -1.0f));
    x.obj[0].normal = m4_normal_matrix(&x.obj[0].model);
    fx_object(&x, b, 1, SHADE_GOURAUD);
    x.obj[1].model = m4_translate(v3(1.5f, 0, -4));
    x.obj[1].normal = m4_normal_matrix(&x.obj[1].model);
    ck_assert_uint_gt(a->nfaces, 4096); /* the second piece spans both */
    fx_render(&x);
    one = x.im;
    ck_assert_int_eq(render_frame(&x.f, &opt, &x.im, &st, &e), 0);
    ck_assert_int_gt(count_covered(&x), 2000);
    ck_assert(memcmp(one.rgba, x.im.rgba, sizeof(float) * 4 * 120 * 90) == 0);
    ck_assert_int_eq(st.polygons_drawn, x.st.polygons_drawn);
    ck_assert_int_eq(st.clipped, x.st.clipped);
    ck_assert_int_eq(st.culled, x.st.culled);
    ck_assert_int_eq(st.outside, x.st.outside);
    img_free(&one);
    fx_free(&x);
}
END_TEST

/* A Phong-lit sphere at 2x2 samples on 2 threads, the fixture for the
 * levels tests. */
static void fx_levels_scene(fixture *x)
{
    mesh *m;
    fx_init(x);
    x->f.render.width = 50;
    x->f.render.height = 70;
    x->f.render.samples = 2;
    fx_shiny_under_white(x);
    m = &x->mesh[x->nmesh++];
    ck_assert_int_eq(mesh_sphere(m, 1, 24, 12), 0);
    fx_object(x, m, 1, SHADE_PHONG);
    x->obj[0].model = m4_translate(v3(0, 0, -3));
    x->obj[0].normal = m4_normal_matrix(&x->obj[0].model);
}

START_TEST(levels_are_the_floats_converted)
{
    /* Into a buffer of the image's own and into the caller's rows (a
     * stride with room to spare, which stays as it was): the bytes
     * img_levels_row makes of the float image, sRGB and linear. */
    static unsigned char mine[70][220];
    sl_render_options opt = {.threads = 2};
    render_levels lv;
    fixture x;
    sl_error e;
    img own, lent;
    unsigned char want[50 * 4];
    int k, y;
    fx_levels_scene(&x);
    ck_assert_int_eq(render_frame(&x.f, &opt, &x.im, NULL, &e), 0);
    ck_assert_int_gt(count_covered(&x), 400);
    for (k = 0; k < 2; k++) {
        memset(&lv, 0, sizeof lv);
        lv.fmt.srgb = k;
        lv.fmt.png_bits = 8;
        ck_assert_int_eq(render_frame_in(&x.f, &opt, NULL, &lv, &own, NULL, &e), 0);
        ck_assert_ptr_null(own.rgba);
        memset(mine, 0xab, sizeof mine);
        lv.buffer = &mine[0][0];
        lv.stride = sizeof mine[0];
        ck_assert_int_eq(render_frame_in(&x.f, &opt, NULL, &lv, &lent, NULL, &e), 0);
        ck_assert_ptr_eq(lent.levels, &mine[0][0]);
        for (y = 0; y < 70; y++) {
            img_levels_row(px(&x, 0, y), 50, &lv.fmt, want);
            ck_assert(memcmp(own.levels + (size_t)y * own.stride, want, sizeof want) == 0);
            ck_assert(memcmp(mine[y], want, sizeof want) == 0);
            ck_assert_int_eq(mine[y][200], 0xab);
            ck_assert_int_eq(mine[y][219], 0xab);
        }
        img_free(&own);
        img_free(&lent);
    }
    fx_free(&x);
}
END_TEST

/* What a consumer of rows of an image of width x height was given: the
 * rows in order, and when to stop. */
typedef struct taken {
    unsigned char rows[90][120 * 4];
    int width, height;
    int next, calls, stop_at;
} taken;

static int take_rows(void *ctx, const img_format *fmt, int width, int height, int y0, int n,
                     const unsigned char *levels, size_t stride)
{
    taken *t = ctx;
    int k;
    ck_assert(fmt->srgb);
    ck_assert_int_eq(width, t->width);
    ck_assert_int_eq(height, t->height);
    ck_assert_int_eq(y0, t->next);
    for (k = 0; k < n; k++) memcpy(t->rows[y0 + k], levels + (size_t)k * stride, 4 * (size_t)width);
    t->next += n;
    return ++t->calls == t->stop_at;
}

/* Empties t for a consumer of width x height rows that says stop at its
 * stop_at-th call (0: never). */
static void take_from(taken *t, int width, int height, int stop_at)
{
    memset(t, 0, sizeof *t);
    t->width = width;
    t->height = height;
    t->stop_at = stop_at;
}

/* Renders x in rs (may be NULL) into lv's consumer of t, which says stop
 * at its second call: the frame fails saying so, with no image. */
static void assert_stopped_by_rows(fixture *x, const sl_render_options *opt,
                                   render_scratch *rs, const render_levels *lv, taken *t)
{
    sl_error e;
    img im;
    take_from(t, x->f.render.width, x->f.render.height, 2);
    ck_assert_int_eq(render_frame_in(&x->f, opt, rs, lv, &im, NULL, &e), -1);
    ck_assert_int_eq(t->calls, 2);
    ck_assert_msg(strstr(e.message, "stopped"), "%s", e.message);
    ck_assert_ptr_null(im.levels);
}

START_TEST(levels_go_to_a_consumer_band_by_band_in_order)
{
    /* On two threads asked for, the bands go one after the other; the
     * image holds no colour; a consumer that says stop fails the frame. */
    static taken t;
    sl_render_options opt = {.threads = 2};
    render_levels lv;
    fixture x;
    sl_error e;
    img im, whole;
    int y;
    fx_levels_scene(&x);
    memset(&lv, 0, sizeof lv);
    lv.fmt.srgb = true;
    lv.fmt.png_bits = 8;
    ck_assert_int_eq(render_frame_in(&x.f, &opt, NULL, &lv, &whole, NULL, &e), 0);
    lv.rows = take_rows;
    lv.rows_ctx = &t;
    take_from(&t, 50, 70, 0);
    ck_assert_int_eq(render_frame_in(&x.f, &opt, NULL, &lv, &im, NULL, &e), 0);
    ck_assert_ptr_null(im.levels);
    ck_assert_ptr_null(im.rgba);
    ck_assert_int_eq(t.next, 70);
    ck_assert_int_gt(t.calls, 1);
    for (y = 0; y < 70; y++)
        ck_assert(memcmp(t.rows[y], whole.levels + (size_t)y * whole.stride, 200) == 0);
    assert_stopped_by_rows(&x, &opt, NULL, &lv, &t);
    img_free(&whole);
    img_free(&im);
    fx_free(&x);
}
END_TEST

/* A 120 x 90 frame of more faces than a part holds, whose polygons at
 * once would take far more memory than its depth: a two-sided Gouraud
 * sphere of 20,000 faces cut by the near plane (sliced in three), a
 * flat-shaded one without normals and a Phong one, lit. */
static void fx_parts_scene(fixture *x)
{
    mesh *a, *b, *c;
    fx_init(x);
    x->f.render.width = 120;
    x->f.render.height = 90;
    x->f.render.cull = CULL_NONE;
    fx_shiny_under_white(x);
    x->mat[1].two_sided = true;
    a = &x->mesh[x->nmesh++];
    ck_assert_int_eq(mesh_sphere(a, 1, 200, 100), 0);
    b = &x->mesh[x->nmesh++];
    ck_assert_int_eq(mesh_sphere(b, 1, 64, 40), 0);
    mem_free(b->nrm);
    b->nrm = NULL;
    c = &x->mesh[x->nmesh++];
    ck_assert_int_eq(mesh_sphere(c, 0.5f, 24, 12), 0);
    fx_object(x, a, 1, SHADE_GOURAUD);
    x->obj[0].model = m4_translate(v3(-0.5f, 0, -1.0f));
    fx_object(x, b, 1, SHADE_GOURAUD);
    x->obj[1].model = m4_translate(v3(1.5f, 0, -4));
    fx_object(x, c, 1, SHADE_PHONG);
    x->obj[2].model = m4_translate(v3(0.3f, -0.6f, -2.5f));
    for (int i = 0; i < 3; i++) x->obj[i].normal = m4_normal_matrix(&x->obj[i].model);
    ck_assert_uint_gt(a->nfaces, 2 * PARTS_FACES);
    ck_assert_uint_lt(a->nfaces, 3 * PARTS_FACES);
}

/* A scratch in which any frame that can be is made in parts. */
static render_scratch *parts_scratch(void)
{
    render_scratch *rs = render_scratch_new();
    ck_assert_ptr_nonnull(rs);
    render_scratch_parts_min(rs, 0);
    return rs;
}

/* Checks that levels (stride bytes a row) are those of x's float image,
 * and that the counts of st are x's (but for the samples shaded: which
 * fragments pass the depth test on the way to the same pixels depends on
 * the order the bands take the polygons in, part by part). */
static void assert_levels_of_floats(const fixture *x, const img_format *fmt,
                                    const unsigned char *levels, size_t stride, const sl_stats *st)
{
    unsigned char want[120 * 4];
    int y, w = x->im.width;
    for (y = 0; y < x->im.height; y++) {
        img_levels_row(px(x, 0, y), w, fmt, want);
        ck_assert_msg(memcmp(levels + (size_t)y * stride, want, 4 * (size_t)w) == 0, "row %d", y);
    }
    ck_assert_int_eq(st->faces_in, x->st.faces_in);
    ck_assert_int_eq(st->polygons_drawn, x->st.polygons_drawn);
    ck_assert_int_eq(st->clipped, x->st.clipped);
    ck_assert_int_eq(st->culled, x->st.culled);
    ck_assert_int_eq(st->outside, x->st.outside);
}

START_TEST(levels_of_one_sample_are_the_floats_converted_frame_after_frame)
{
    /* At one sample a pixel the bands are resolved only where spans
     * reached and kept clean between bands: frames in one scratch, on 1
     * and 3 threads, with other backgrounds, a sphere moving above two
     * that leave a gap between them and a view, give the bytes
     * img_levels_row makes of their float images. */
    render_scratch *rs = render_scratch_new();
    render_levels lv;
    fixture x;
    sl_stats st;
    sl_error e;
    img im;
    int k;
    fx_levels_scene(&x);
    x.f.render.samples = 1;
    for (k = 0; k < 2; k++) { /* two small ones lower down, a gap between */
        mesh *m = &x.mesh[x.nmesh++];
        ck_assert_int_eq(mesh_sphere(m, 0.45f, 16, 8), 0);
        fx_object(&x, m, 1, SHADE_GOURAUD);
        x.obj[1 + k].model = m4_translate(v3(k ? 0.8f : -0.8f, -1.1f, -3));
        x.obj[1 + k].normal = m4_normal_matrix(&x.obj[1 + k].model);
    }
    memset(&lv, 0, sizeof lv);
    lv.fmt.srgb = true;
    lv.fmt.png_bits = 8;
    for (k = 0; k < 4; k++) {
        sl_render_options opt = {.threads = k % 2 ? 3 : 1, .view = k == 3 ? SL_VIEW_NORMAL : SL_VIEW_LIT};
        x.f.render.background[0] = 0.2f * (float)k;
        x.f.render.background[3] = 1.0f;
        x.obj[0].model = m4_translate(v3(0.3f * (float)k - 0.5f, 0, -3));
        ck_assert_int_eq(render_frame(&x.f, &opt, &x.im, &x.st, &e), 0);
        ck_assert_int_eq(render_frame_in(&x.f, &opt, rs, &lv, &im, &st, &e), 0);
        assert_levels_of_floats(&x, &lv.fmt, im.levels, im.stride, &st);
        img_free(&im);
        img_free(&x.im);
    }
    render_scratch_free(rs);
    fx_free(&x);
}
END_TEST

START_TEST(levels_keep_nothing_of_the_band_before)
{
    /* On one thread the bands of a 64 x 64 frame take one buffer in
     * turn: a square fills the first band's middle, two the second's
     * sides, whose span reach spans that middle. The gap shows the
     * background, as in the float image, not the square above. */
    render_levels lv;
    fixture x;
    sl_stats st;
    sl_error e;
    img im;
    fx_init(&x);
    x.f.render.width = x.f.render.height = 64;
    x.f.render.background[2] = 0.5f;
    x.mat[1].emission = v3(1, 0, 0);
    fx_object(&x, fx_square(&x, 0, 1, 0.8f, -2), 1, SHADE_FLAT);
    fx_object(&x, fx_square(&x, -1.4f, -1, 0.4f, -2), 0, SHADE_FLAT);
    fx_object(&x, fx_square(&x, 1.4f, -1, 0.4f, -2), 0, SHADE_FLAT);
    fx_render(&x);
    assert_rgb(px(&x, 32, 16), v3(1, 0, 0));
    assert_rgb(px(&x, 32, 48), v3(0, 0, 0.5f));
    assert_rgb(px(&x, 4, 48), v3(1, 1, 1));
    memset(&lv, 0, sizeof lv);
    lv.fmt.png_bits = 8;
    ck_assert_int_eq(render_frame_in(&x.f, NULL, NULL, &lv, &im, &st, &e), 0);
    assert_levels_of_floats(&x, &lv.fmt, im.levels, im.stride, &st);
    img_free(&im);
    fx_free(&x);
}
END_TEST

START_TEST(frame_in_parts_gives_the_levels_of_the_floats)
{
    /* As levels the frame is made in parts, on 1 and on 3 threads, into
     * its own buffer and handed to a consumer of rows: the same bytes as
     * the float image (made whole) converted, and the same counts. */
    static taken t;
    render_scratch *rs = parts_scratch();
    render_levels lv;
    fixture x;
    sl_stats st;
    sl_error e;
    img im;
    int threads;
    fx_parts_scene(&x);
    fx_render(&x);
    ck_assert_int_eq(x.st.parts, 1);
    ck_assert_int_gt(count_covered(&x), 4000);
    ck_assert_int_gt(x.st.clipped, 0);
    memset(&lv, 0, sizeof lv);
    lv.fmt.srgb = true;
    lv.fmt.png_bits = 8;
    ck_assert_int_eq(render_frame_in(&x.f, NULL, NULL, &lv, &im, &st, &e), 0);
    ck_assert_int_eq(st.parts, 1); /* small: made whole unless asked */
    assert_levels_of_floats(&x, &lv.fmt, im.levels, im.stride, &st);
    img_free(&im);
    for (threads = 1; threads <= 3; threads += 2) {
        sl_render_options opt = {.threads = threads};
        lv.rows = NULL;
        ck_assert_int_eq(render_frame_in(&x.f, &opt, rs, &lv, &im, &st, &e), 0);
        ck_assert_int_eq(st.parts, 3);
        assert_levels_of_floats(&x, &lv.fmt, im.levels, im.stride, &st);
        img_free(&im);
        lv.rows = take_rows;
        lv.rows_ctx = &t;
        take_from(&t, 120, 90, 0);
        ck_assert_int_eq(render_frame_in(&x.f, &opt, rs, &lv, &im, &st, &e), 0);
        ck_assert_ptr_null(im.levels);
        ck_assert_int_eq(t.next, 90);
        assert_levels_of_floats(&x, &lv.fmt, &t.rows[0][0], sizeof t.rows[0], &st);
    }
    render_scratch_free(rs);
    fx_free(&x);
}
END_TEST

START_TEST(parts_take_polygons_at_one_depth_in_their_order)
{
    /* Two equal squares, red then green, at one depth, with a sphere of
     * 8,190 faces and a small square between them far behind: the first
     * part holds the red square and those, the second the green one. Made whole the
     * square first in the scene keeps the samples (depth ties go to the
     * first polygon); in parts too, the parts reaching each band in
     * order. */
    sl_render_options opt = {.threads = 3};
    render_scratch *rs = parts_scratch();
    render_levels lv;
    fixture x;
    sl_stats st;
    sl_error e;
    img im;
    mesh *ball;
    fx_init(&x);
    x.f.render.width = x.f.render.height = 64;
    x.mat[2].emission = v3(1, 0, 0);
    x.mat[3].emission = v3(0, 1, 0);
    fx_object(&x, fx_square(&x, 0, 0, 0.5f, -2), 2, SHADE_FLAT);
    ball = &x.mesh[x.nmesh++];
    ck_assert_int_eq(mesh_sphere(ball, 1, 91, 90), 0);
    ck_assert_uint_eq(ball->nfaces + 2, PARTS_FACES);
    fx_object(&x, ball, 0, SHADE_GOURAUD);
    x.obj[1].model = m4_translate(v3(0, 0, -20));
    x.obj[1].normal = m4_normal_matrix(&x.obj[1].model);
    fx_object(&x, fx_square(&x, 3, 3, 0.5f, -30), 0, SHADE_FLAT);
    fx_object(&x, fx_square(&x, 0, 0, 0.5f, -2), 3, SHADE_FLAT);
    fx_render(&x);
    assert_rgb(px(&x, 32, 32), v3(1, 0, 0));
    memset(&lv, 0, sizeof lv);
    lv.fmt.png_bits = 8;
    ck_assert_int_eq(render_frame_in(&x.f, &opt, rs, &lv, &im, &st, &e), 0);
    ck_assert_int_eq(st.parts, 2);
    assert_levels_of_floats(&x, &lv.fmt, im.levels, im.stride, &st);
    img_free(&im);
    render_scratch_free(rs);
    fx_free(&x);
}
END_TEST

START_TEST(frame_in_parts_stops_when_cancelled_or_its_rows_are_refused)
{
    static taken t;
    sl_cancel stop = {0};
    sl_render_options opt = {.threads = 2, .cancel = &stop};
    render_scratch *rs = parts_scratch();
    render_levels lv;
    fixture x;
    sl_error e;
    img im;
    fx_parts_scene(&x);
    memset(&lv, 0, sizeof lv);
    lv.fmt.png_bits = 8;
    lv.fmt.srgb = true;
    sl_cancel_request(&stop, 1);
    ck_assert_int_eq(render_frame_in(&x.f, &opt, rs, &lv, &im, NULL, &e), -1);
    ck_assert_str_eq(e.message, "cancelled");
    ck_assert_ptr_null(im.levels);
    opt.cancel = NULL;
    lv.rows = take_rows;
    lv.rows_ctx = &t;
    assert_stopped_by_rows(&x, &opt, rs, &lv, &t);
    render_scratch_free(rs);
    fx_free(&x);
}
END_TEST

START_TEST(levels_are_refused_where_the_floats_are_needed)
{
    /* AOV planes, a probe and the views finished over the whole image
     * need the floats: asking for levels is an error, not other pixels. */
    static const sl_view views[] = {SL_VIEW_DEPTH, SL_VIEW_OVERDRAW};
    sl_render_options opt = {.threads = 1};
    render_levels lv;
    sl_probe probe;
    fixture x;
    sl_error e;
    img im;
    int k;
    memset(&lv, 0, sizeof lv);
    memset(&probe, 0, sizeof probe);
    lv.fmt.png_bits = 8;
    fx_levels_scene(&x);
    ck_assert(render_levels_ok(&x.f, &opt));
    for (k = 0; k < 2; k++) {
        opt.view = views[k];
        ck_assert(!render_levels_ok(&x.f, &opt));
        ck_assert_int_eq(render_frame_in(&x.f, &opt, NULL, &lv, &im, NULL, &e), -1);
        ck_assert_ptr_null(im.levels);
    }
    opt.view = SL_VIEW_LIT;
    opt.probe = &probe;
    ck_assert(!render_levels_ok(&x.f, &opt));
    opt.probe = NULL;
    x.f.render.aovs = AOV_DEPTH;
    ck_assert(!render_levels_ok(&x.f, &opt));
    ck_assert_int_eq(render_frame_in(&x.f, &opt, NULL, &lv, &im, NULL, &e), -1);
    ck_assert_msg(strstr(e.message, "8-bit levels"), "%s", e.message);
    fx_free(&x);
}
END_TEST

START_TEST(cancel_flag_stops_the_frame)
{
    fixture x;
    sl_cancel stop = {0};
    sl_render_options opt = {.threads = 2, .cancel = &stop};
    sl_cancel_request(&stop, 1);
    sl_error e;
    fx_init(&x);
    fx_object(&x, fx_square(&x, 0, 0, 1, -2), 0, SHADE_FLAT);
    ck_assert_int_eq(render_frame(&x.f, &opt, &x.im, NULL, &e), -1);
    ck_assert_str_eq(e.message, "cancelled");
    ck_assert_ptr_null(x.im.rgba);
    fx_free(&x);
}
END_TEST

/* Marks floats at .. at + width - 1 of a layout of count floats as used:
 * they must be past depth and weight, within the count and not used yet. */
static void claim(int *used, int count, int at, int width)
{
    int k;
    if (at == ATTR_NONE) return;
    ck_assert_int_ge(at, ATTR_CARRIED);
    for (k = at; k < at + width; k++) {
        ck_assert_int_lt(k, count);
        ck_assert_int_eq(used[k]++, 0);
    }
}

START_TEST(attribute_layouts_tile_their_floats)
{
    static const shade_mode modes[] = {SHADE_FLAT, SHADE_GOURAUD, SHADE_PHONG};
    int i, want_normal, textured, k;
    for (i = 0; i < 3; i++)
        for (want_normal = 0; want_normal < 2; want_normal++)
            for (textured = 0; textured < 2; textured++) {
                attr_layout l = shade_layout(modes[i], want_normal, textured);
                int used[ATTR_MAX] = {0};
                ck_assert_int_ge(l.count, 1);
                ck_assert_int_le(l.count, ATTR_MAX);
                ck_assert_int_eq(l.uv != ATTR_NONE, textured);
                used[ATTR_DEPTH] = 1;
                if (l.count > ATTR_WEIGHT) used[ATTR_WEIGHT] = 1;
                claim(used, l.count, l.colour, ATTR_COLOUR_WIDTH);
                claim(used, l.count, l.rest, ATTR_COLOUR_WIDTH);
                claim(used, l.count, l.pos, ATTR_POS_WIDTH);
                claim(used, l.count, l.normal, ATTR_NORMAL_WIDTH);
                claim(used, l.count, l.uv, ATTR_UV_WIDTH);
                for (k = 0; k < l.count; k++) ck_assert_int_eq(used[k], 1); /* no gap */
                ck_assert_int_le(attr_clip_count(&l), ATTR_CLIP_MAX);
            }
}
END_TEST

/* The shaders read spans at the offsets of their mode's table layout. */
static void assert_at(int at, int table_at)
{
    if (at != ATTR_NONE) ck_assert_int_eq(at, table_at);
}

START_TEST(attribute_layouts_carry_what_each_shader_reads)
{
    attr_layout flat = shade_layout(SHADE_FLAT, true, 0);
    attr_layout gouraud = shade_layout(SHADE_GOURAUD, false, 0);
    attr_layout gouraud_aov = shade_layout(SHADE_GOURAUD, true, 0);
    attr_layout phong = shade_layout(SHADE_PHONG, false, 0);
    const attr_layout *t[3];
    const attr_layout *l[3] = {&gouraud, &gouraud_aov, &phong};
    int i;
    ck_assert_int_eq(flat.count, 1); /* the depth: colour and normal are per polygon */
    ck_assert_int_eq(attr_clip_count(&flat), 0);
    ck_assert_int_ne(gouraud.colour, ATTR_NONE);
    ck_assert_int_eq(gouraud.normal, ATTR_NONE);
    ck_assert_int_ne(gouraud_aov.normal, ATTR_NONE);
    ck_assert_int_ne(phong.pos, ATTR_NONE);
    ck_assert_int_ne(phong.normal, ATTR_NONE);
    t[0] = t[1] = attr_layout_of(SHADE_GOURAUD, 0);
    t[2] = attr_layout_of(SHADE_PHONG, 0);
    for (i = 0; i < 3; i++) {
        assert_at(l[i]->colour, t[i]->colour);
        assert_at(l[i]->pos, t[i]->pos);
        assert_at(l[i]->normal, t[i]->normal);
        assert_at(l[i]->uv, t[i]->uv);
    }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("render");
    ts_add(s, "near_plane", triangle_crossing_near_plane_covers_floor_only, 0);
    ts_add(s, "inside_box", camera_inside_box_covers_every_pixel, 0);
    ts_add(s, "culling", back_face_culling_modes, 0);
    ts_add(s, "stats_outside", stats_count_polygons_outside_the_view, 0);
    ts_add(s, "stats_clipped", stats_count_polygons_clipped_by_near_and_far, 0);
    ts_add(s, "stats_culled", stats_count_culled_polygons, 0);
    ts_add(s, "two_sided", two_sided_back_face_lit_with_flipped_normal, 0);
    ts_add(s, "directional",
           shading_modes_match_lighting_equation_under_directional_light, 0);
    ts_add(s, "gouraud_vertex", gouraud_pixel_at_vertex_has_vertex_colour, 0);
    ts_add(s, "phong_pixels", phong_evaluates_lighting_at_each_pixel, 0);
    ts_add(s, "flat_centroid", flat_uses_centroid_and_face_normal, 0);
    ts_add(s, "perspective", perspective_correct_differs_on_slanted_quad, 0);
    ts_add(s, "depth_test", depth_test_keeps_nearer_quad, 0);
    ts_add(s, "depth_ties", depth_ties_go_to_the_first_polygon, 0);
    ts_add(s, "samples", supersampling_box_filters_edge_pixel, 0);
    ts_add(s, "depth_aov", depth_aov_is_view_axis_distance, 0);
    ts_add(s, "degenerate", degenerate_geometry_renders_safely, 0);
    ts_add(s, "threads", bands_on_threads_give_identical_pixels, 0);
    ts_add(s, "threads", geometry_on_threads_gives_identical_pixels, 0);
    ts_add(s, "levels_are_the_floats_converted", levels_are_the_floats_converted, 0);
    ts_add(s, "levels_go_to_a_consumer_band_by_band_in_order",
           levels_go_to_a_consumer_band_by_band_in_order, 0);
    ts_add(s, "levels_of_one_sample_are_the_floats_converted_frame_after_frame",
           levels_of_one_sample_are_the_floats_converted_frame_after_frame, 0);
    ts_add(s, "levels_keep_nothing_of_the_band_before", levels_keep_nothing_of_the_band_before, 0);
    ts_add(s, "frame_in_parts_gives_the_levels_of_the_floats",
           frame_in_parts_gives_the_levels_of_the_floats, 0);
    ts_add(s, "parts_take_polygons_at_one_depth_in_their_order",
           parts_take_polygons_at_one_depth_in_their_order, 0);
    ts_add(s, "frame_in_parts_stops_when_cancelled_or_its_rows_are_refused",
           frame_in_parts_stops_when_cancelled_or_its_rows_are_refused, 0);
    ts_add(s, "levels_are_refused_where_the_floats_are_needed",
           levels_are_refused_where_the_floats_are_needed, 0);
    ts_add(s, "cancel", cancel_flag_stops_the_frame, 0);
    ts_add(s, "layout_tiles", attribute_layouts_tile_their_floats, 0);
    ts_add(s, "layout_reads", attribute_layouts_carry_what_each_shader_reads, 0);
    return ts_run(s);
}
